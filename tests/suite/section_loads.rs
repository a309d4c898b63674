//! A bone's internal loads by force summation (`Dynamics::section_loads`)
//! against cantilever closed forms.
//!
//! A beam along x (length L, bending toward y, `e_n = z`) is clamped to the
//! ground by a fixed joint and brought to its static deflection
//! (`static_flex`). At rest the d'Alembert loads vanish, so the internal
//! loads at a section are statics alone (Gere & Timoshenko, *Mechanics of
//! Materials*, cantilever shear and moment diagrams): under gravity g along
//! −y, for the distal part's load on the proximal part,
//! `V_b(x) = −g [ρ (L − x) + Σ m_k]` and
//! `M_n(x) = −g [ρ (L − x)²/2 + Σ m_k (x_k − x)]`, the sums over the point
//! masses beyond x (a tip mass with its centre at `x_k = L + d` is a tip force
//! and a tip moment `m g d`; a body fixed at mid-span is a mid-span force).
//! An off-axis muscle insertion at mid-span, pulling along the axis, is a
//! concentrated moment: `M_n` jumps there by the tendon force times the
//! offset.
//!
//! Tolerance 1e-9 of the largest load. The closed forms are those of the
//! undeformed beam, and the recovered loads are in the deformed section's
//! axes, rotated by the slope θ: that mixes axial force and shear by θ, so
//! the beam is made rigid-like (`I = 1 m⁴`, slopes ~5e-11) to keep the
//! deflected geometry below the tolerance. Force summation does not depend
//! on the stiffness; the static solve leaves accelerations whose inertia is
//! below the tolerance too. The
//! closed forms are exact for any element count, and so must the recovered
//! loads be: each case runs at 1, 2 and 4 elements.

use std::path::Path;

use sinew_dynamics::linearize::static_flex;
use sinew_dynamics::{Dynamics, Inputs, SectionLoads};
use sinew_model::Model;

const L: f64 = 0.3;
const G: f64 = 9.81;
const RHO: f64 = 1.2; // kg/m

/// Mass of the body fixed at mid-span in [`urdf`]`(true)` [kg].
const MID_MASS: f64 = 0.8;

/// The clamped beam, with a body of [`MID_MASS`] fixed at mid-span if `mid`.
fn urdf(mid: bool) -> String {
    let mid = if mid {
        r#"  <link name="mid"><inertial><mass value="0.8"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="mid_fix" type="fixed"><parent link="beam"/><child link="mid"/><origin xyz="0.15 0 0"/></joint>
"#
    } else {
        ""
    };
    format!(
        r#"<?xml version="1.0"?>
<robot name="cantilever">
  <link name="ground"/>
  <link name="beam"><inertial><mass value="0.36"/><inertia ixx="1e-5" iyy="1e-3" izz="1e-3" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="clamp" type="fixed"><parent link="ground"/><child link="beam"/><origin xyz="0 0 0"/></joint>
{mid}</robot>
"#
    )
}

/// The model with `elements`, gravity `g_y` along y, an optional tip body
/// `(mass, com offset along the axis)` and extra YAML (muscles).
fn model(elements: usize, g_y: f64, tip: Option<(f64, f64)>, mid: bool, extra: &str) -> Model {
    let tip = tip.map(|(m, d)| format!("    tip_body: {{ mass: {m}, inertia: {{ ixx: 1.0e-4, iyy: 9.0e-4, izz: 9.0e-4 }}, com_offset: [{d}, 0, 0] }}")).unwrap_or_default();
    let yaml = [
        "name: cantilever".to_string(),
        "urdf: cantilever.urdf".into(),
        format!("gravity: [0.0, {g_y}, 0.0]"),
        "joint_limits: { enforce: false }".into(),
        "flexible_links:".into(),
        "  - link: beam".into(),
        format!("    length: {L}"),
        "    axis: [1, 0, 0]".into(),
        "    bending_direction: [0, 1, 0]".into(),
        "    youngs_modulus: 17.0e9".into(),
        "    second_moment_of_area: 1.0".into(),
        format!("    mass_per_length: {RHO}"),
        "    surface_distance: 0.01".into(),
        format!("    elements: {elements}"),
        "    damping: 1.0".into(),
        tip,
        extra.to_string(),
    ]
    .join("\n");
    sinew_model::load_from_strs(&yaml, Path::new("cantilever.yaml"), &urdf(mid), Path::new("cantilever.urdf")).expect("test model")
}

/// Static deflection, then the loads at `stations`; also returns the tendon forces.
fn static_loads(model: &Model, activations: &[f64], stations: &[f64]) -> (Vec<SectionLoads>, Vec<f64>) {
    let n = model.n_coords;
    let y0 = sinew_dynamics::initial_state(model, &vec![0.0; n], &vec![0.0; n], activations).expect("initial state");
    let inputs = Inputs { excitations: activations, joint_torques: &[], prescribed: &[] };
    let y = static_flex(model, &y0, inputs).expect("static deflection");
    let mut d = Dynamics::new(model);
    let mut dy = vec![0.0; y.len()];
    d.derivatives(&y, inputs, &mut dy).expect("evaluation");
    let tendon = d.ws.muscles.iter().map(|m| m.tendon_force).collect();
    (d.section_loads(&y, 0, stations), tendon)
}

fn stations() -> Vec<f64> {
    let mut s: Vec<f64> = (0..=12).map(|i| L * i as f64 / 12.0).collect();
    s.extend([L / 2.0 - 1e-9, L / 2.0 + 1e-9, 0.0371, 0.2113]);
    s
}

/// Every component of `got` equals `(V_b, M_n)` from `expected(x)` (the rest 0) to `tol`.
fn check(case: &str, got: &[SectionLoads], expected: impl Fn(f64) -> (f64, f64, f64), tol: f64) {
    for s in got {
        let (n, vb, mn) = expected(s.x);
        let want_f = [n, vb, 0.0];
        let want_m = [0.0, 0.0, mn];
        for i in 0..3 {
            assert!((s.force[i] - want_f[i]).abs() <= tol, "{case}: force[{i}] at x = {}: {} N, closed form {} N", s.x, s.force[i], want_f[i]);
            assert!((s.moment[i] - want_m[i]).abs() <= tol, "{case}: moment[{i}] at x = {}: {} N m, closed form {} N m", s.x, s.moment[i], want_m[i]);
        }
    }
}

#[test]
fn distributed_load_tip_force_and_tip_moment_match_the_cantilever_closed_form() {
    let (mt, d) = (0.5, 0.04);
    for elements in [1, 2, 4] {
        // Distributed load alone (the beam's weight), then with the tip mass.
        let m = model(elements, -G, None, false, "");
        let (loads, _) = static_loads(&m, &[], &stations());
        let scale = RHO * G * L * L / 2.0;
        check(&format!("distributed, {elements} el."), &loads, |x| (0.0, -RHO * G * (L - x), -RHO * G * (L - x).powi(2) / 2.0), 1e-9 * scale);

        let m = model(elements, -G, Some((mt, d)), false, "");
        let (loads, _) = static_loads(&m, &[], &stations());
        let scale = scale + mt * G * (L + d);
        let tip = |x: f64| (0.0, -RHO * G * (L - x) - mt * G, -RHO * G * (L - x).powi(2) / 2.0 - mt * G * (L - x) - mt * G * d);
        check(&format!("tip force + tip moment, {elements} el."), &loads, tip, 1e-9 * scale);
    }
}

#[test]
fn a_mid_span_force_steps_the_shear_and_kinks_the_moment_at_its_point() {
    // The URDF's `mid` body (0.8 kg at x = L/2) hangs from the beam: a mid-span force.
    for elements in [1, 2, 4] {
        let m = model(elements, -G, None, true, "");
        let (loads, _) = static_loads(&m, &[], &stations());
        let expected = |x: f64| {
            let (mut v, mut mo) = (-RHO * G * (L - x), -RHO * G * (L - x).powi(2) / 2.0);
            if x <= L / 2.0 {
                v -= MID_MASS * G;
                mo -= MID_MASS * G * (L / 2.0 - x);
            }
            (0.0, v, mo)
        };
        let scale = RHO * G * L * L / 2.0 + MID_MASS * G * L / 2.0;
        check(&format!("mid-span force, {elements} el."), &loads, expected, 1e-9 * scale);
        // Across 2 nm around the point the shear steps by the weight (plus the
        // beam's own weight over those 2 nm).
        let at = |x: f64| loads.iter().find(|s| s.x == x).expect("station");
        let step = at(L / 2.0 + 1e-9).force[1] - at(L / 2.0 - 1e-9).force[1];
        let weight = MID_MASS * G + RHO * G * 2e-9;
        assert!((step - weight).abs() < 1e-9 * scale, "shear step {step} N, weight {weight} N");
    }
}

#[test]
fn an_off_axis_insertion_makes_the_moment_jump_by_the_applied_moment_at_its_point() {
    // A muscle from the ground at (−0.13, c, 0) to the beam at (L/2, c, 0), pulling along
    // −x at the offset c off the neutral axis: axial force −F_t and a concentrated moment
    // c F_t about e_n at mid-span; no gravity. The recovered loads are
    // N = −F_t, M_n = c F_t for x ≤ L/2 and zero beyond, at every element count.
    let c = 0.01;
    let muscle = format!(
        "muscles:
  - name: pull
    max_isometric_force: 800.0
    optimal_fiber_length: 0.134
    tendon_slack_length: 0.143
    pennation_at_optimal: 0.0
    max_contraction_velocity: 10.0
    activation: {{ tau_act: 0.01, tau_deact: 0.04 }}
    tendon: {{ model: thelen2003, strain_at_max_force: 0.033 }}
    active_force_length: {{ model: thelen2003, gamma: 0.5 }}
    passive_force_length: {{ model: thelen2003, k_pe: 4.0, e0: 0.6 }}
    force_velocity: {{ model: thelen2003, af: 0.3, flen: 1.8 }}
    path:
      points:
        - {{ body: ground, position: [-0.13, {c}, 0.0] }}
        - {{ body: beam, position: [0.15, {c}, 0.0] }}"
    );
    for elements in [1, 2, 4] {
        let m = model(elements, 0.0, None, false, &muscle);
        let (loads, tendon) = static_loads(&m, &[0.5], &stations());
        let ft = tendon[0];
        assert!(ft > 100.0, "a real pull: {ft} N");
        let expected = |x: f64| if x <= L / 2.0 { (-ft, 0.0, c * ft) } else { (0.0, 0.0, 0.0) };
        check(&format!("off-axis insertion, {elements} el."), &loads, expected, 1e-9 * ft);
        let at = |x: f64| loads.iter().find(|s| s.x == x).expect("station");
        let jump = at(L / 2.0 - 1e-9).moment[2] - at(L / 2.0 + 1e-9).moment[2];
        assert!((jump - c * ft).abs() <= 1e-9 * c * ft, "moment jump {jump} N m at the insertion, applied {} N m", c * ft);
    }
}

/// Regression of the output's shortcuts against the straightforward evaluation,
/// bit for bit (the physics is the closed forms above): on the arm (8 bodies,
/// both bones flexible, 12 muscles on paths), in motion, the section loads from
/// the reactions of only the joints a bone carries
/// ([`Dynamics::section_loads_planned`]) equal those from every joint's reaction
/// ([`Dynamics::joint_reactions`]), and the carried joints' reactions are those
/// of the full computation.
#[test]
fn loads_from_the_carried_joints_reactions_equal_those_from_all_reactions() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let model = sinew_model::load(&root.join("models/arm_shoulder/arm_shoulder.yaml")).expect("arm model");
    let n = model.n_coords;
    // A moving, flexed state: every coordinate and speed nonzero.
    let q: Vec<f64> = (0..n).map(|i| 0.05 * (1.0 + i as f64).sin() * if i < model.n_joint_coords { 5.0 } else { 1e-2 }).collect();
    let u: Vec<f64> = (0..n).map(|i| 0.3 * (2.0 + i as f64).cos() * if i < model.n_joint_coords { 1.0 } else { 1e-2 }).collect();
    let y = sinew_dynamics::initial_state(&model, &q, &u, &vec![0.3; model.muscles.len()]).expect("initial state");
    let mut d = Dynamics::new(&model);
    let mut dy = vec![0.0; y.len()];
    let exc = vec![0.5; model.muscles.len()];
    let jt = vec![0.0; model.n_joint_coords];
    d.derivatives(&y, Inputs { excitations: &exc, joint_torques: &jt, prescribed: &[] }, &mut dy).expect("derivatives");
    let all = d.joint_reactions(&y);
    for f in 0..model.flexible.len() {
        let l = model.flexible[f].beam.length();
        let stations = d.stress_stations(f, &(0..21).map(|i| l * i as f64 / 20.0).collect::<Vec<_>>());
        let plan = d.section_plan(f, &stations);
        let mut carried = Vec::new();
        d.joint_reactions_into(&y, Some(plan.carried()), &mut carried);
        assert!(plan.carried().iter().any(|&c| c), "link {f} carries a joint");
        for (j, _) in plan.carried().iter().enumerate().filter(|(_, c)| **c) {
            assert!(carried[j] == all[j], "link {f}, joint {j}: {:?} vs {:?}", carried[j], all[j]);
        }
        let mut from_all = Vec::new();
        d.section_loads_into(&y, &plan, &all, &mut from_all);
        let planned = d.section_loads_planned(&y, &plan);
        assert_eq!(planned.len(), stations.len());
        for (a, b) in planned.iter().zip(&from_all) {
            assert!(a == b, "link {f} at x = {}: {a:?} vs {b:?}", a.x);
        }
        assert!(planned.iter().any(|s| s.moment.norm() > 0.0), "link {f}: loads all zero");
    }
}
