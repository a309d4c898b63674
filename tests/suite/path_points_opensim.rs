//! Conditional and moving path points against OpenSim 4.6: a hand-written
//! mirror of gait10dof18musc's right leg (`tests/fixtures/gait10dof18musc_knee/`)
//! with the four right-leg muscles whose paths have ConditionalPathPoints
//! (iliopsoas_r at the hip; rect_fem_r, vasti_r and gastroc_r at the knee) and
//! MovingPathPoints (rect_fem_r, vasti_r on the tibia, SimmSplines of the knee
//! angle), at the 100 poses of `tests/fixtures/opensim/gait10dof18musc/poses.json`
//! (`tools/opensim_reference.py`): body poses, path lengths and moment arms
//! (the path's generalized force per newton of tension against OpenSim's
//! `computeMomentArm`, except at the pairs the fixture excludes: a jump or a
//! path change within ±1 mrad).

use std::path::Path;

use nalgebra::{Matrix3, Vector3};
use sinew_dynamics::Dynamics;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

#[test]
fn conditional_and_moving_points_match_opensim() {
    let model = sinew_model::load(&root().join("tests/fixtures/gait10dof18musc_knee/gait10dof18musc_knee.yaml")).unwrap_or_else(|e| panic!("{e}"));
    let fx: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(root().join("tests/fixtures/opensim/gait10dof18musc/poses.json")).unwrap()).unwrap();
    let names: Vec<&str> = fx["coordinates"].as_array().unwrap().iter().map(|c| c["name"].as_str().unwrap()).collect();
    let mut d = Dynamics::new(&model);
    let u = vec![0.0; model.n_coords];
    let (mut ep, mut er, mut el, mut ea) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let (mut n_len, mut n_arm, mut n_excl) = (0usize, 0usize, 0usize);
    // Coverage: poses with each conditional point active / inactive, and with the
    // moving points' knee angle clamped at its range.
    let (mut active, mut inactive, mut clamped) = (0usize, 0usize, 0usize);
    for pose in fx["poses"].as_array().unwrap() {
        let qv: Vec<f64> = pose["q"].as_array().unwrap().iter().map(f).collect();
        let mut q = vec![0.0; model.n_coords];
        for (n, v) in names.iter().zip(&qv) {
            if let Some(c) = model.coord_index(n) {
                q[c] = *v;
            }
        }
        d.fwd_kinematics(&q, &u);
        d.fwd_paths(&q, &u).unwrap();
        for (name, b) in pose["bodies"].as_object().unwrap() {
            let Some(id) = model.body_id(name) else { continue };
            let fr = &d.ws.frames[id];
            let p = Vector3::from_iterator(b["p"].as_array().unwrap().iter().map(f));
            let rows: Vec<Vec<f64>> = b["R"].as_array().unwrap().iter().map(|r| r.as_array().unwrap().iter().map(f).collect()).collect();
            ep = ep.max((fr.pos - p).amax());
            er = er.max((fr.rot - Matrix3::from_fn(|i, j| rows[i][j])).amax());
        }
        let knee = q[model.coord_index("knee_angle_r").unwrap()];
        let range = model.coordinate("knee_angle_r").unwrap().range.unwrap();
        clamped += usize::from(knee < range.0 || knee > range.1);
        for (i, mu) in model.muscles.iter().enumerate() {
            let o = &pose["muscles"][&mu.name];
            let path = d.current_path(i);
            let conditional = mu.path_points.iter().filter(|p| p.active_when.is_some()).count();
            let on = path.nodes.iter().filter(|n| mu.path_points[n.point].active_when.is_some()).count();
            active += on;
            inactive += conditional - on;
            n_len += 1;
            el = el.max((path.length - f(&o["length"])).abs());
            if o["excluded"].as_bool().unwrap() {
                n_excl += 1;
                continue;
            }
            let arms = d.path_moment_arms(i);
            for (c, r_os) in o["moment_arms"].as_object().unwrap() {
                n_arm += 1;
                ea = ea.max((arms[model.coord_index(c).unwrap()] - f(r_os)).abs());
            }
        }
    }
    println!("gait10dof18musc right leg: poses max |dp| = {ep:.2e} m, |dR| = {er:.2e}; {n_len} lengths, max |dL| = {el:.2e} m; {n_arm} moment arms, max |dr| = {ea:.2e} m ({n_excl} muscle-poses excluded by the fixture)");
    println!("  conditional points active {active} times, inactive {inactive} times; knee past its range (moving points clamped) at {clamped} poses");
    // Same kinematics and the same point functions (SimmSpline bit-identical to
    // OpenSim's, crate sinew-function): round-off of a few operations on values ≤ 1 m.
    assert!(ep < 1e-9 && er < 1e-9, "body poses {ep:e} m, {er:e}");
    assert!(n_len == 400 && el < 1e-9, "lengths {el:e} m");
    assert!(n_arm > 500 && ea < 1e-9, "moment arms {ea:e} m");
    assert!(active > 20 && inactive > 20, "both activities must be exercised: {active} active, {inactive} inactive");
}
