//! OpenSim path features in the coupled equations: conditional path points,
//! moving path points and wrapping over cylinders, spheres and ellipsoids, on
//! rigid and flexible links.
//!
//! Independent checks (the code under test computes forces from point and
//! surface loads through partial velocities; the references below use only
//! path lengths):
//! - the path's generalized force per newton of tension, `Q_r / F_t`, equals
//!   `−∂l/∂q_r` by a central finite difference of the length, for every
//!   coordinate: the joint coordinates and the flex coordinates of the
//!   flexible link that carries a path point, a moving point and a wrap
//!   cylinder (whose frame turns with the bent bone);
//! - the lengthening speed equals `Σ_r (∂l/∂q_r) u_r` by the same differences;
//! - a conditional point is in the path exactly on its range (± OpenSim's 1e-5),
//!   and the path length is then the polyline through the active points;
//! - a wrapped path's length is continuous as it touches down and lifts off:
//!   a fine scan's largest step is bounded by `max |dl/dq| Δq`;
//! - a relaxed, undamped muscle over the cylinder on the bending bone, swinging
//!   through lift-off and touch-down, conserves the total energy (the path
//!   force and the reaction do exactly the work `−F_t dl`).
//!
//! Finite differences: five-point stencil, h = 1e-4 (rad, or m for
//! deflections). Truncation ≈ h⁴ l⁽⁵⁾/30 with l⁽⁵⁾ ≲ 1/ρ⁴ for the smallest
//! radius of curvature in the path (the 10 mm sphere: 1e8 m⁻³), ≈ 3e-10; the
//! ellipsoid's geodesic is converged to a residual of 1e-13 m, which the
//! stencil divides by 12h/18 ≈ 7e-5, ≈ 2e-9. Tolerance 1e-8 m per unit of q
//! (a wrong partial velocity or a missing reaction changes moment arms by
//! millimetres).

use std::path::Path;

use sinew_dynamics::{Dynamics, Inputs};
use sinew_model::Model;

/// `upper` (flexible, axis −z, length 0.3 m, two bending planes) hangs from
/// `base` by a revolute joint about y; `lower` (rigid) from the beam tip by a
/// revolute joint about x.
const URDF: &str = r#"<?xml version="1.0"?>
<robot name="paths">
  <link name="base">
    <inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="upper">
    <inertial><origin xyz="0 0 -0.15"/><mass value="1.5"/><inertia ixx="0.01" iyy="0.01" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="lower">
    <inertial><origin xyz="0.01 0 -0.12"/><mass value="1.0"/><inertia ixx="0.005" iyy="0.006" izz="0.0015" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base"/><child link="upper"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <origin xyz="0.005 -0.004 -0.3" rpy="0 0 0"/>
    <parent link="upper"/><child link="lower"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
</robot>
"#;

const HEAD: &str = r#"name: paths
urdf: unused.urdf
joint_limits: { enforce: false }
flexible_links:
  - link: upper
    length: 0.3
    axis: [0, 0, -1]
    bending_direction: [1, 0, 0]
    youngs_modulus: 17.0e9
    second_moment_of_area: 2.6e-9
    bending_planes: 2
    mass_per_length: 5.0
    surface_distance: 0.007
    elements: 2
    rotary_inertia_per_length: 0.005
    torsion: { shear_modulus: 3.3e9, torsion_constant: 5.2e-9 }
wrap_surfaces:
  - { name: elbow_cyl, body: upper, shape: cylinder, radius: 0.015, length: 0.05,
      translation: [0.005, -0.004, -0.295], orientation: [0, 1.5707963267948966, 0], quadrant: "-y" }
  - { name: lower_ball, body: lower, shape: sphere, radius: 0.01, translation: [0.006, 0.004, -0.02] }
  - { name: head, body: base, shape: ellipsoid, semi_axes: [0.03, 0.02, 0.025],
      orientation: [0.2, -0.1, 0.3] }
muscles:
"#;

/// One muscle (sinew's model) with the given path body.
fn muscle(name: &str, path: &str) -> String {
    format!(
        r#"  - name: {name}
    max_isometric_force: 400.0
    optimal_fiber_length: 0.05
    tendon_slack_length: 0.05
    mass: 0.1
    damping: 0.0
    activation: {{ tau_act: 0.01, tau_deact: 0.04 }}
    tendon: {{ model: thelen2003, strain_at_max_force: 0.033 }}
    active_force_length: {{ model: thelen2003, gamma: 0.5 }}
    passive_force_length: {{ model: thelen2003, k_pe: 4.0, e0: 0.6 }}
    force_velocity: {{ model: thelen2003, af: 0.3, flen: 1.8 }}
    path:
{path}"#
    )
}

const CONDITIONAL: &str = r#"      points:
        - { body: base, position: [0.04, 0.01, -0.02] }
        - { body: upper, position: [0.03, -0.01, -0.15], active_when: { coordinate: elbow, range: [0.0, 0.8] } }
        - { body: lower, position: [0.02, 0.02, -0.05] }
"#;

const MOVING: &str = r#"      points:
        - { body: base, position: [0.04, 0.01, -0.02] }
        - { body: upper, moving: { x: { coordinate: shoulder, function: { linear: { slope: 0.02, intercept: 0.03 } } },
                                   y: { coordinate: elbow, function: { simm_spline: { x: [-1, 0, 1, 2], y: [-0.02, -0.01, 0.005, 0.01] } } },
                                   z: { function: { constant: -0.15 } } } }
        - { body: lower, moving: { x: { coordinate: elbow, function: { polynomial: [0.004, 0.01, 0.02] } },
                                   y: { function: { constant: 0.02 } },
                                   z: { coordinate: shoulder, function: { linear: { slope: -0.01, intercept: -0.05 } } } } }
"#;

/// Over the elbow cylinder (on the flexible link), behind the joint.
const CYLINDER: &str = r#"      points:
        - { body: upper, position: [0.0, -0.02, -0.15] }
        - { body: lower, position: [0.0, -0.02, -0.06] }
      wraps:
        - { surface: elbow_cyl }
"#;

const SPHERE: &str = r#"      points:
        - { body: upper, position: [0.002, 0.004, -0.2] }
        - { body: lower, position: [0.0, 0.004, -0.06] }
      wraps:
        - { surface: lower_ball, range: [-1, -1] }
"#;

/// Over the ellipsoid at the shoulder, then over the elbow cylinder.
const TWO_WRAPS: &str = r#"      points:
        - { body: base, position: [0.0, 0.0, 0.05] }
        - { body: upper, position: [0.03, -0.02, -0.1] }
        - { body: lower, position: [0.0, -0.02, -0.06] }
      wraps:
        - { surface: head, range: [1, 2] }
        - { surface: elbow_cyl }
"#;

fn load(muscles: &[(&str, &str)]) -> Model {
    let mut y = HEAD.to_string();
    for (name, path) in muscles {
        y.push_str(&muscle(name, path));
    }
    sinew_model::load_from_strs(&y, Path::new("paths.yaml"), URDF, Path::new("paths.urdf")).unwrap_or_else(|e| panic!("model does not load: {e}"))
}

/// A state with a bent, twisted bone (larger than physiological, so that every
/// term of the section kinematics matters).
fn pose(model: &Model, shoulder: f64, elbow: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut s = seed;
    let mut rnd = || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    let n = model.n_coords;
    let mut q = vec![0.0; n];
    q[0] = shoulder;
    q[1] = elbow;
    let link = &model.flexible[0];
    for i in 0..link.n_dof() {
        q[link.coord_offset + i] = match link.field_of(i) {
            (sinew_model::FlexField::Bending(_), k) if k % 2 == 0 => 0.003 * rnd(),
            (sinew_model::FlexField::Bending(_), _) => 0.02 * rnd(),
            _ => 0.02 * rnd(),
        };
    }
    let u = (0..n).map(|_| 0.7 * rnd()).collect();
    (q, u)
}

fn length(model: &Model, q: &[f64]) -> f64 {
    sinew_dynamics::try_muscle_lengths(model, q).expect("path wraps")[0]
}

/// `∂l/∂q_r` by the five-point stencil, every coordinate.
fn fd_gradient(model: &Model, q: &[f64], h: f64) -> Vec<f64> {
    let at = |r: usize, s: f64| {
        let mut qs = q.to_vec();
        qs[r] += s;
        length(model, &qs)
    };
    (0..q.len()).map(|r| (-at(r, 2.0 * h) + 8.0 * at(r, h) - 8.0 * at(r, -h) + at(r, -2.0 * h)) / (12.0 * h)).collect()
}

/// `(Q / F_t, speed, the path)` of the model's one muscle at `(q, u)`, from a
/// full evaluation of the equations with the tendon taut.
fn evaluate(model: &Model, q: &[f64], u: &[f64]) -> (Vec<f64>, f64, sinew_dynamics::path::CurrentPath) {
    let l = length(model, q);
    let lts = model.muscles[0].mtu.tendon_slack_length();
    let mut y = [q, u].concat();
    y.extend_from_slice(&[0.5, (l - 1.02 * lts).max(1e-3), 0.0]);
    let mut d = Dynamics::new(model);
    d.mass_and_forcing(&y, Inputs { excitations: &[0.0], joint_torques: &[], prescribed: &[] }).expect("evaluates");
    let ft = d.ws.muscles[0].tendon_force;
    assert!(ft > 1.0, "tendon force {ft} N: the test needs a taut tendon");
    let q_per_n = d.ws.gen_force.iter().map(|g| g / ft).collect();
    let path = d.current_path(0).clone();
    (q_per_n, path.speed, path)
}

/// Checks `Q/F_t = −∂l/∂q` and the speed at a pose; returns the path.
fn check_pose(model: &Model, q: &[f64], u: &[f64]) -> sinew_dynamics::path::CurrentPath {
    // See the module comment for the tolerance.
    const TOL: f64 = 1e-8;
    let (qf, speed, path) = evaluate(model, q, u);
    let g = fd_gradient(model, q, 1e-4);
    let names: Vec<String> = model.coordinate_names().map(str::to_string).chain((0..model.flexible[0].n_dof()).map(|i| model.flexible[0].coord_name(i))).collect();
    for r in 0..q.len() {
        assert!((qf[r] + g[r]).abs() < TOL, "{}: Q/F_t = {} but -dl/dq = {} at {} (q = {q:?})", model.muscles[0].name, qf[r], -g[r], names[r]);
    }
    let fd_speed: f64 = g.iter().zip(u).map(|(a, b)| a * b).sum();
    assert!((speed - fd_speed).abs() < TOL, "{}: speed {speed} vs Σ dl/dq u = {fd_speed}", model.muscles[0].name);
    // The flex coordinates must matter (else the flexible part of the check is empty).
    let o = model.flexible[0].coord_offset;
    assert!(g[o..].iter().any(|x| x.abs() > 1e-3), "{}: no flex coordinate moves the path", model.muscles[0].name);
    path
}

#[test]
fn conditional_point_generalized_force_and_activity() {
    let m = load(&[("cond", CONDITIONAL)]);
    let pts = &m.muscles[0].path_points;
    for (elbow, active) in [(0.4, true), (1.2, false), (-0.3, false)] {
        let (q, u) = pose(&m, 0.3, elbow, 3);
        let path = check_pose(&m, &q, &u);
        assert_eq!(path.nodes.len(), if active { 3 } else { 2 }, "elbow {elbow}");
        // The length is the polyline through the active nodes.
        let poly: f64 = path.nodes.windows(2).map(|w| (w[1].pos - w[0].pos).norm()).sum();
        assert!((poly - path.length).abs() < 1e-15, "length {} vs polyline {poly}", path.length);
    }
    // OpenSim's tolerance: active at hi + 0.9e-5, inactive at hi + 1.1e-5.
    let c = pts[1].active_when.as_ref().unwrap();
    let mut q = vec![0.0; m.n_coords];
    q[1] = 0.8 + 0.9e-5;
    assert!(c.is_active(&q, &m.couplers));
    q[1] = 0.8 + 1.1e-5;
    assert!(!c.is_active(&q, &m.couplers));
    q[1] = -0.9e-5;
    assert!(c.is_active(&q, &m.couplers));
}

#[test]
fn moving_points_generalized_force_on_rigid_and_flexible_links() {
    let m = load(&[("moving", MOVING)]);
    for (k, (s, e)) in [(0.3, 0.5), (-0.5, 1.4), (0.1, -0.7)].into_iter().enumerate() {
        let (q, u) = pose(&m, s, e, 11 + k as u64);
        let path = check_pose(&m, &q, &u);
        // The moving components do move: the path depends on the functions.
        assert!(path.nodes[1].moving.iter().any(|(c, e)| c.is_some() && e.norm() > 1e-3));
    }
}

#[test]
fn moving_point_clamps_its_coordinate_to_the_range() {
    // The URDF limits of `elbow` are [-3, 3]: past 3 rad the lower moving point stops.
    let m = load(&[("moving", MOVING)]);
    let comp = &m.muscles[0].path_points[2].moving.as_ref().unwrap()[0];
    let mut q = vec![0.0; m.n_coords];
    q[1] = 3.5;
    let (v, d, _) = comp.eval(&q, &m.couplers);
    // polynomial 0.004 x² + 0.01 x + 0.02 at the clamp x = 3.
    assert!((v - (0.004 * 9.0 + 0.03 + 0.02)).abs() < 1e-15 && d == 0.0, "{v} {d}");
    q[1] = 1.0;
    let (v, d, _) = comp.eval(&q, &m.couplers);
    assert!((v - 0.034).abs() < 1e-15 && (d - 0.018).abs() < 1e-15, "{v} {d}");
}

#[test]
fn wrapped_paths_generalized_force_with_the_reaction_on_the_bent_bone() {
    for (name, path, elbows) in [("cyl", CYLINDER, [0.6, 1.2]), ("ball", SPHERE, [0.0, -0.08]), ("two", TWO_WRAPS, [0.7, 1.1])] {
        let m = load(&[(name, path)]);
        for (k, e) in elbows.into_iter().enumerate() {
            let (q, u) = pose(&m, 0.2, e, 21 + k as u64);
            let p = check_pose(&m, &q, &u);
            let wrapped = p.segments.iter().filter(|s| s.is_some()).count();
            let expect = if name == "two" { 2 } else { 1 };
            assert_eq!(wrapped, expect, "{name} at elbow {e}: {wrapped} wrapped segments");
            let l_straight: f64 = p.nodes.windows(2).map(|w| (w[1].pos - w[0].pos).norm()).sum();
            assert!(p.length > l_straight, "{name}: a wrapped path is longer than the straight one");
        }
    }
}

#[test]
fn wrapped_length_is_continuous_through_touch_down_and_lift_off() {
    // Elbow scan over [−0.5, 1.5] rad: the cylinder path touches down within it.
    let m = load(&[("cyl", CYLINDER)]);
    let n = 4001;
    let dq = 2.0 / (n - 1) as f64;
    let mut q = vec![0.0; m.n_coords];
    let mut lengths = Vec::with_capacity(n);
    let mut wrapped = Vec::with_capacity(n);
    let mut d = Dynamics::new(&m);
    let u = vec![0.0; m.n_coords];
    for k in 0..n {
        q[1] = -0.5 + k as f64 * dq;
        d.fwd_kinematics(&q, &u);
        d.fwd_paths(&q, &u).unwrap();
        lengths.push(d.current_path(0).length);
        wrapped.push(d.current_path(0).segments[0].is_some());
    }
    assert!(wrapped.iter().any(|w| *w) && wrapped.iter().any(|w| !*w), "the scan must cross a touch-down");
    // |dl/dq| ≤ the distance from the elbow axis to the far point, < 0.1 m; a
    // step of the scan can change the length by at most that times dq, and the
    // second difference of a C¹ length by O(dq²/ρ) (ρ = 15 mm: 1.7e-5 m).
    let max_step = lengths.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max);
    assert!(max_step < 0.1 * dq, "largest step {max_step} m over {dq} rad");
    let max_second = lengths.windows(3).map(|w| (w[2] - 2.0 * w[1] + w[0]).abs()).fold(0.0, f64::max);
    assert!(max_second < 1.0 * dq * dq / 0.015 * 0.1 + 1e-12, "largest second difference {max_second} m");
}

struct Sys<'m> {
    d: Dynamics<'m>,
}

impl sinew_integrate::OdeSystem for Sys<'_> {
    fn dim(&self) -> usize {
        self.d.model().n_states()
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), sinew_integrate::RhsError> {
        self.d.derivatives(y, Inputs { excitations: &[0.0], joint_torques: &[], prescribed: &[] }, dy).map_err(|e| sinew_integrate::RhsError::new(e.to_string()))
    }
}

#[test]
fn relaxed_muscle_over_a_cylinder_on_a_bending_bone_conserves_energy() {
    // No dissipation: beam damping 0, fiber damping 0, joint limits off,
    // activation 0 at excitation 0 (passive fiber and tendon only). The path
    // wraps the elbow cylinder fixed in the flexible link, which bends and
    // twists: the path force and the cylinder's reaction are conservative only
    // if they are exactly −F_t ∂l/∂q.
    let m0 = load(&[("cyl", CYLINDER)]);
    let n = m0.n_coords;
    let mut q = vec![0.0; n];
    q[0] = 0.3;
    q[1] = 0.9;
    q[m0.flexible[0].coord_offset] = 0.002;
    let l0 = length(&m0, &q);
    // Tendon slack so the passive fiber starts at 1.3 l_o.
    let yaml = HEAD.to_string() + &muscle("cyl", CYLINDER).replace("tendon_slack_length: 0.05", &format!("tendon_slack_length: {}", l0 - 1.3 * 0.05));
    let model = sinew_model::load_from_strs(&yaml, Path::new("paths.yaml"), URDF, Path::new("paths.urdf")).unwrap();
    let mut u = vec![0.0; n];
    u[1] = -6.0;
    u[0] = -1.0;
    let y0 = sinew_dynamics::initial_state(&model, &q, &u, &[0.0]).unwrap();
    let mut probe = Dynamics::new(&model);
    let e0 = probe.energy(&y0).unwrap();
    let times: Vec<f64> = (1..=100).map(|k| 0.2 * k as f64 / 100.0).collect();
    let mut es = vec![e0];
    let mut wrapped = 0usize;
    let mut sys = Sys { d: Dynamics::new(&model) };
    let tol = sinew_integrate::Tolerances { rtol: 1e-10, atol: 1e-12, max_step: None, initial_step: None };
    sinew_integrate::integrate(&mut sys, sinew_integrate::Method::Bdf, &tol, 0.0, &y0, &times, |_, y| -> Result<(), String> {
        es.push(probe.energy(y).map_err(|e| e.to_string())?);
        let (q, u) = (&y[..n], &y[n..2 * n]);
        probe.fwd_kinematics(q, u);
        probe.fwd_paths(q, u).map_err(|e| e.to_string())?;
        wrapped += usize::from(probe.current_path(0).segments[0].is_some());
        Ok(())
    })
    .expect("integrates");
    let kmax = es.iter().map(|e| e.kinetic + e.muscle_kinetic).fold(0.0, f64::max);
    let (tmin, tmax) = es.iter().map(|e| e.tendon + e.fiber).fold((f64::MAX, f64::MIN), |(a, b), v| (a.min(v), b.max(v)));
    let scale = kmax + (tmax - tmin);
    let drift = es.iter().map(|e| (e.total() - e0.total()).abs()).fold(0.0, f64::max);
    println!("cylinder path: wrapped at {wrapped} of 100 samples; scale {scale:.4} J, muscle elastic {tmin:.4}..{tmax:.4} J, drift {drift:.3e} J ({:.2e} relative)", drift / scale);
    assert!(wrapped > 10 && wrapped < 90, "the path must touch down or lift off during the run: wrapped at {wrapped} of 100 samples");
    assert!(tmax - tmin > 1e-3 * scale, "the muscle hardly exchanges energy: {tmin}..{tmax} J");
    // BDF at rtol 1e-10: the integrator's own drift is ~1e-8 relative (the
    // geometric-path energy test in muscle_paths measures 1.5e-8); a missing
    // reaction or a wrong partial velocity drifts at the percent level.
    assert!(drift < 1e-6 * scale, "energy drift {drift:.3e} J out of {scale:.3} J");
}

#[test]
fn hostile_numbers_in_paths_and_surfaces_never_panic() {
    // Every number of the surfaces and of the wrapped, conditional and moving
    // paths replaced in turn by a hostile value: the model is refused with an
    // error, or it loads and its paths evaluate (or return an error) without a
    // panic, at a bent pose.
    let mut yaml = HEAD.to_string();
    for (name, path) in [("cond", CONDITIONAL), ("moving", MOVING), ("two", TWO_WRAPS)] {
        yaml.push_str(&muscle(name, path));
    }
    let start = yaml.find("wrap_surfaces:").unwrap();
    let spans: Vec<(usize, usize)> = {
        let b = yaml.as_bytes();
        let mut out = Vec::new();
        let mut i = start;
        while i < b.len() {
            let num_start = (b[i].is_ascii_digit() || b[i] == b'-') && (i == 0 || matches!(b[i - 1], b' ' | b'[' | b','));
            if num_start {
                let mut j = i + 1;
                while j < b.len() && (b[j].is_ascii_digit() || matches!(b[j], b'.' | b'e' | b'-')) {
                    j += 1;
                }
                if j > i + 1 || b[i].is_ascii_digit() {
                    out.push((i, j));
                }
                i = j;
            } else {
                i += 1;
            }
        }
        out
    };
    assert!(spans.len() > 60, "{} numbers", spans.len());
    let (mut refused, mut loaded) = (0usize, 0usize);
    for &(a, b) in &spans {
        for bad in [".nan", ".inf", "-1", "0", "1e300", "1e-300"] {
            let text = format!("{}{bad}{}", &yaml[..a], &yaml[b..]);
            match sinew_model::load_from_strs(&text, Path::new("paths.yaml"), URDF, Path::new("paths.urdf")) {
                Err(e) => {
                    refused += 1;
                    assert!(e.location().line.is_some(), "no line in {e}");
                }
                Ok(m) => {
                    loaded += 1;
                    let (q, u) = pose(&m, 0.3, 0.9, 5);
                    let mut d = Dynamics::new(&m);
                    d.fwd_kinematics(&q, &u);
                    let _ = d.fwd_paths(&q, &u);
                }
            }
        }
    }
    println!("{} hostile edits: {refused} refused, {loaded} loaded and evaluated", 6 * spans.len());
}
