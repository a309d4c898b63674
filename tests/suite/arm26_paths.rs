//! arm26's six muscles with their wrap cylinders and ellipsoids, in a
//! hand-written sinew mirror of the model (`tests/fixtures/arm26_mirror/`),
//! against OpenSim 4.6's own numbers (`tests/fixtures/opensim/arm26/`,
//! written by `tools/opensim_reference.py`):
//! - body poses at the 100 poses of `poses.json`;
//! - path lengths where OpenSim's path does not wrap (exact geometry, so to
//!   round-off) and where it does (to the documented differences between
//!   sinew's wrap, the shortest path, and OpenSim's wrap methods: see
//!   `crates/sinew-wrap/README.md`);
//! - moment arms from the path's generalized force per newton of tension
//!   against OpenSim's `computeMomentArm`, except at the pairs OpenSim's
//!   fixture lists as excluded (a wrap whose moment arm is not −dL/dq, a jump
//!   or a path change within ±1 mrad);
//! - across OpenSim's length jumps in `wrap_scans.json`, sinew's length is
//!   continuous: every step of the scan is bounded by the largest moment arm
//!   times the step.

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use sinew_dynamics::Dynamics;
use sinew_model::Model;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn arm26() -> Model {
    sinew_model::load(&root().join("tests/fixtures/arm26_mirror/arm26_mirror.yaml")).unwrap_or_else(|e| panic!("{e}"))
}

fn json(path: &str) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(root().join(path)).unwrap()).unwrap()
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

/// sinew's q from the fixture's coordinate values (by name).
fn q_of(model: &Model, names: &[String], values: &[f64]) -> Vec<f64> {
    let mut q = vec![0.0; model.n_coords];
    for (n, v) in names.iter().zip(values) {
        q[model.coord_index(n).unwrap()] = *v;
    }
    q
}

/// Lengths and moment arms (per coordinate) of every muscle at `q`.
fn paths(d: &mut Dynamics<'_>, q: &[f64]) -> Vec<(f64, Vec<f64>, bool)> {
    let u = vec![0.0; q.len()];
    d.fwd_kinematics(q, &u);
    d.fwd_paths(q, &u).unwrap();
    (0..d.model().muscles.len())
        .map(|i| (d.current_path(i).length, d.path_moment_arms(i), d.current_path(i).segments.iter().any(|s| s.is_some())))
        .collect()
}

#[test]
fn arm26_poses_lengths_and_moment_arms_match_opensim() {
    let model = arm26();
    let fx = json("tests/fixtures/opensim/arm26/poses.json");
    let names: Vec<String> = fx["coordinates"].as_array().unwrap().iter().map(|c| c["name"].as_str().unwrap().to_string()).collect();
    let mut d = Dynamics::new(&model);
    let (mut ep, mut er) = (0.0f64, 0.0f64);
    let (mut n_straight, mut e_straight) = (0usize, 0.0f64);
    let (mut n_wrap, mut e_wrap_longer, mut e_wrap_shorter) = (0usize, 0.0f64, 0.0f64);
    let (mut n_arm, mut e_arm, mut n_excluded, mut n_arm_differ) = (0usize, 0.0f64, 0usize, 0usize);
    let mut n_differ = std::collections::BTreeMap::<&str, usize>::new();
    let (mut n_arm_wrap, mut e_arm_wrap) = (0usize, 0.0f64);
    for pose in fx["poses"].as_array().unwrap() {
        let qv: Vec<f64> = pose["q"].as_array().unwrap().iter().map(f).collect();
        let q = q_of(&model, &names, &qv);
        let res = paths(&mut d, &q);
        // Body poses: x_ground = p + R x_body (README conventions).
        for (name, b) in pose["bodies"].as_object().unwrap() {
            let id = model.body_id(name).unwrap();
            let fr = &d.ws.frames[id];
            let p = Vector3::from_iterator(b["p"].as_array().unwrap().iter().map(f));
            let rows: Vec<Vec<f64>> = b["R"].as_array().unwrap().iter().map(|r| r.as_array().unwrap().iter().map(f).collect()).collect();
            let r = Matrix3::from_fn(|i, j| rows[i][j]);
            ep = ep.max((fr.pos - p).amax());
            er = er.max((fr.rot - r).amax());
        }
        for (i, mu) in model.muscles.iter().enumerate() {
            let o = &pose["muscles"][&mu.name];
            let os: Vec<&str> = o["wrap_active"].as_array().unwrap().iter().map(|w| w.as_str().unwrap()).collect();
            let path = d.current_path(i);
            let mine: Vec<&str> = path.segments.iter().flatten().map(|w| model.wrap_surfaces[w.surface].name.as_str()).collect();
            let (l, arms) = (&res[i].0, &res[i].1);
            let l_os = f(&o["length"]);
            let same = mine == os;
            if os.is_empty() && mine.is_empty() {
                n_straight += 1;
                e_straight = e_straight.max((l - l_os).abs());
            } else if same {
                n_wrap += 1;
                e_wrap_longer = e_wrap_longer.max(l - l_os);
                e_wrap_shorter = e_wrap_shorter.max(l_os - l);
            } else {
                // Explained differences only: sinew wraps a cylinder whose contact lies past
                // its ends (OpenSim drops that wrap; sinew's cylinder is infinite), or
                // OpenSim wraps a surface that sinew leaves straight because a path point
                // is inside it, or sinew keeps the longer of two surfaces on one segment.
                let past_ends = path.segments.iter().flatten().any(|w| !w.ground.local.within_length && !os.contains(&model.wrap_surfaces[w.surface].name.as_str()));
                let inside = !path.skipped.is_empty();
                let shared = os.len() > 1;
                assert!(past_ends || inside || shared, "{} at q = {qv:?}: sinew wraps {mine:?}, OpenSim {os:?}", mu.name);
                *n_differ.entry(if past_ends { "a cylinder past its ends" } else if inside { "a point inside" } else { "two surfaces on one segment" }).or_insert(0) += 1;
            }
            if o["excluded"].as_bool().unwrap() {
                n_excluded += 1;
                continue;
            }
            if !same {
                n_arm_differ += 1;
                continue;
            }
            for (c, r_os) in o["moment_arms"].as_object().unwrap() {
                let e = (arms[model.coord_index(c).unwrap()] - f(r_os)).abs();
                if mine.is_empty() {
                    n_arm += 1;
                    e_arm = e_arm.max(e);
                } else {
                    n_arm_wrap += 1;
                    e_arm_wrap = e_arm_wrap.max(e);
                }
            }
        }
    }
    println!("arm26: body poses max |dp| = {ep:.2e} m, max |dR| = {er:.2e}");
    println!("arm26: {n_straight} straight paths, max |dL| = {e_straight:.2e} m");
    println!("arm26: {n_wrap} paths over the same surfaces as OpenSim: sinew longer by at most {e_wrap_longer:.2e} m, shorter by at most {e_wrap_shorter:.2e} m");
    println!("arm26: paths over other surfaces than OpenSim's, by reason: {n_differ:?}");
    println!("arm26: moment arms compared: {n_arm} on straight paths, max |dr| = {e_arm:.2e} m; {n_arm_wrap} on wrapped paths, max |dr| = {e_arm_wrap:.2e} m (OpenSim excludes {n_excluded} muscle-poses; {n_arm_differ} others over other surfaces)");
    // Poses: the same rotations and offsets composed in another order; round-off of a few operations on numbers ≤ 1 m.
    assert!(ep < 1e-9 && er < 1e-9, "body poses {ep:e} m, {er:e}");
    // Straight paths: the same points in the same frames, round-off only.
    assert!(n_straight > 250 && e_straight < 1e-9, "{n_straight} straight paths, {e_straight:e} m");
    // One wrap: sinew's is the shortest path, so never longer than OpenSim's
    // beyond OpenSim's chord deficit on ellipsoids (measured 2.8e-6 m in
    // sinew-wrap's own OpenSim comparison); shorter by OpenSim's non-taut
    // cylinder paths and plane-section ellipsoid paths.
    assert!(n_wrap > 150 && e_wrap_longer < 3e-6, "{n_wrap} wrapped paths: sinew longer by {e_wrap_longer:e} m");
    // Shorter: by OpenSim's non-taut cylinder paths and plane-section ellipsoid
    // paths (sinew-wrap measured up to 1.9e-4 m for BIClong at the shoulder
    // over wrap_scans.json); 4.8e-5 m at these poses.
    assert!(e_wrap_shorter < 2e-4, "wrapped paths: sinew shorter by {e_wrap_shorter:e} m");
    // Paths over other surfaces only for the explained reasons above, and few.
    assert!(n_differ.values().sum::<usize>() < 60, "{n_differ:?}");
    // Moment arms where OpenSim's are −dL/dq (not excluded): on straight paths
    // the same geometry (round-off); on wrapped ones the slope of the length
    // difference between the two wrap methods, which is ≤ 4.8e-5 m over the
    // poses: its derivative over ~1 rad is of that order, and OpenSim's own
    // computeMomentArm is only checked to 1e-6 m against its −dL/dq.
    assert!(n_arm > 300 && e_arm < 1e-9, "{n_arm} moment arms on straight paths, max difference {e_arm:e} m");
    assert!(n_arm_wrap > 50 && e_arm_wrap < 1e-5, "{n_arm_wrap} moment arms on wrapped paths, max difference {e_arm_wrap:e} m");
}

#[test]
fn arm26_length_is_continuous_where_opensim_jumps() {
    let model = arm26();
    let fx = json("tests/fixtures/opensim/arm26/wrap_scans.json");
    let mut d = Dynamics::new(&model);
    for scan in fx["scans"].as_array().unwrap() {
        let mu = scan["muscle"].as_str().unwrap();
        let i = model.muscle_id(mu).unwrap();
        let c = model.coord_index(scan["coordinate"].as_str().unwrap()).unwrap();
        let qs: Vec<f64> = scan["q"].as_array().unwrap().iter().map(f).collect();
        let jumps = scan["discontinuities"].as_array().unwrap().iter().filter(|j| j["kind"] == "length" && j["type"] == "jump").count();
        let mut q = vec![0.0; model.n_coords];
        for (name, v) in scan["fixed"].as_object().unwrap() {
            q[model.coord_index(name).unwrap()] = f(v);
        }
        let mut prev: Option<(f64, f64)> = None;
        let (mut worst, mut inside) = (0.0f64, 0usize);
        for &x in &qs {
            q[c] = x;
            let r = paths(&mut d, &q);
            let (l, arms, _) = &r[i];
            inside += usize::from(!d.current_path(i).skipped.is_empty());
            if let Some((l0, a0)) = prev {
                // |ΔL| ≤ max |dL/dq| Δq (mean-value theorem) with the larger of the
                // two end moment arms plus a curvature margin of 10 %.
                let step = (qs[1] - qs[0]).abs();
                let bound = 1.1 * a0.abs().max(arms[c].abs()) * step + 1e-12;
                if d.current_path(i).skipped.is_empty() {
                    worst = worst.max((l - l0).abs() / bound);
                }
                if d.current_path(i).skipped.is_empty() {
                    assert!((l - l0).abs() <= bound, "{mu} over {}: step {} m at q = {x} > {bound} m", scan["coordinate"], (l - l0).abs());
                }
            }
            prev = if d.current_path(i).skipped.is_empty() { Some((*l, arms[c])) } else { None };
        }
        println!("{mu} over {}: OpenSim has {jumps} length jumps; sinew's largest step / bound = {worst:.3}; {inside} of {} points with a path point inside a surface (straight there, as OpenSim)", scan["coordinate"], qs.len());
    }
}

#[test]
fn check_lists_surfaces_and_draw_follows_the_wrapped_path() {
    let yaml = root().join("tests/fixtures/arm26_mirror/arm26_mirror.yaml");
    let text = sinew::check::check_model(&yaml).unwrap();
    for s in ["wrap surface TRI on r_humerus: cylinder r = 0.016 m", "wrap surface BIClonghh on r_humerus: ellipsoid", "quadrant -y", "wrapping over BIClonghh (points 2-3)"] {
        assert!(text.contains(s), "`sinew check` lacks {s:?}:\n{text}");
    }
    // The drawn polyline of TRIlat at elbow 1.8 rad (wrapped over TRI) has the
    // path's length up to the arc's chords (13 points on a ≤ 90° helix arc of
    // radius 16 mm: chord deficit ≤ r θ³/(24 n²) ≈ 1e-6 m), and is never longer.
    let model = arm26();
    let mut q = vec![0.0; model.n_coords];
    q[model.coord_index("r_elbow_flex").unwrap()] = 1.8;
    let scene = sinew::draw::scene(&model, &q);
    let (_, pts) = scene.muscles.iter().find(|(n, _)| n == "TRIlat").unwrap();
    let drawn: f64 = pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    let mut d = Dynamics::new(&model);
    let (l, _, wrapped) = paths(&mut d, &q)[model.muscle_id("TRIlat").unwrap()].clone();
    assert!(wrapped, "TRIlat wraps TRI at elbow 1.8");
    assert!(pts.len() > 4 && drawn <= l + 1e-12 && l - drawn < 1e-5, "drawn {drawn} m vs path {l} m");
}
