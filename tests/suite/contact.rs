//! Contact in the coupled equations: the links' URDF
//! `<collision>` shapes against a static environment, through
//! `Dynamics::with_environment` and an adaptive integrator, checked against
//! closed forms of the Hunt–Crossley / Hollars laws that owe nothing to the
//! assembly code:
//!
//! 1. a sphere dropped on a plane comes to rest at `r − (m g/k)^{1/n}` and
//!    stays there (20 s);
//! 2. the measured exit/entry speed ratio is the restitution `e` set at the
//!    environment's `impact_speed`, and at twice the speed it is the lower
//!    `restitution_for_dissipation(c, 2v, n)` (weightless impacts); dropped
//!    under gravity it matches an independent 1-D integration with weight,
//!    which is lower than the set e by O(g X/v²) — large for soft contacts;
//!    a rotating arm, whose penetration rate is all `ω × (p − o)`, rebounds
//!    with the set e too;
//! 3. a block on a slope (plane rotated by the object pose's pitch), a
//!    sphere (one point) and a box (its bottom points): below the friction angle
//!    it creeps at the root of `μ(v) = tan θ` (< v_t), above it accelerates
//!    at `g (sin θ − μ_d cos θ)`;
//! 4. a flexible link (2 elements) swinging its tip sphere onto a plane:
//!    deflection and strain jump at the impact, and with elastic contact
//!    (c = 0, μ = 0, no beam damping) `energy.total` — including
//!    `Energy.contact = Σ k δ^{n+1}/(n+1)` — is conserved through it; the
//!    sphere on a tip child link, on the beam at station L, and against a
//!    box top give the same motion;
//! 5. the `sinew` runner: `contacts.csv` and `summary.json` `contacts` hold
//!    one episode for a single bounce with the peak force of the law at the
//!    deepest sample;
//! 6. flat contacts: a box dropped tilted on a plane or a table top rests
//!    level on its bottom material points at `hz − (W/(W_p k))^{1/n}`, a
//!    capsule (the arm's hand) laid along a plane on its ends and side at
//!    `r − (W/(W_p k))^{1/n}`, `W_p` the closed-form weight of the points;
//! 7. edge contacts, one potential per pair: a swinging bar's edge striking
//!    a table edge crosswise conserves energy when elastic (drift shrinking
//!    with rtol), never gains energy when damped and comes to rest; a capsule
//!    and a box edge rest across a ridge at the height computed by hand from
//!    the distance to the ridge; a capsule with one end on a table top and
//!    its side on the edge conserves energy elastic and comes to rest damped.
//!
//! Run with `--nocapture` to see the measured numbers.

use std::path::Path;

use nalgebra::Vector3;
use sinew_contact::{ContactParams, ContactSpec, EnvObject, Shape, pose_from_xyz_rpy};
use sinew_dynamics::contact::ContactRecord;
use sinew_dynamics::{Dynamics, Energy, Inputs};
use sinew_integrate::{Method, OdeSystem, RhsError, SolverOptions, Stats, Tolerances};
use sinew_model::Model;

const G: f64 = 9.81;

// ---------------------------------------------------------------- harness

struct Sys<'m> {
    d: Dynamics<'m>,
}

impl OdeSystem for Sys<'_> {
    fn dim(&self) -> usize {
        self.d.model().n_states()
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
        self.d.derivatives(y, Inputs::default(), dy).map_err(|e| RhsError::new(e.to_string()))
    }
}

/// One output sample, re-evaluated by a separate probe `Dynamics` (so the
/// output never disturbs the integration).
#[derive(Debug, Clone)]
struct Sample {
    t: f64,
    y: Vec<f64>,
    udot: Vec<f64>,
    contacts: Vec<ContactRecord>,
    energy: Energy,
}

/// Integrate from `y0` and sample at `times` (BDF; `max_step` keeps the step
/// from growing through a whole contact in ballistic flight, where BDF's error
/// estimate of a parabola is zero).
fn simulate(model: &Model, env: &[EnvObject], y0: &[f64], times: &[f64], rtol: f64, atol: f64, max_step: f64) -> Vec<Sample> {
    simulate_with_stats(model, env, y0, times, rtol, atol, max_step).0
}

/// [`simulate`], also returning the integrator's step counts.
fn simulate_with_stats(model: &Model, env: &[EnvObject], y0: &[f64], times: &[f64], rtol: f64, atol: f64, max_step: f64) -> (Vec<Sample>, Stats) {
    let mut sys = Sys { d: Dynamics::with_environment(model, env.to_vec()).expect("contact world") };
    let mut probe = Dynamics::with_environment(model, env.to_vec()).expect("contact world");
    let mut dy = vec![0.0; model.n_states()];
    let mut out = Vec::with_capacity(times.len());
    let tol = Tolerances { rtol, atol, max_step: Some(max_step), initial_step: Some(1e-6) };
    let opts = SolverOptions::default();
    let stats = sinew_integrate::integrate_with_options(&mut sys, Method::Bdf, &tol, &opts, 0.0, y0, times, |t, y| -> Result<(), String> {
        probe.derivatives(y, Inputs::default(), &mut dy).map_err(|e| e.to_string())?;
        let energy = probe.energy_after_evaluation(y).map_err(|e| e.to_string())?;
        out.push(Sample { t, y: y.to_vec(), udot: probe.ws.udot.as_slice().to_vec(), contacts: probe.ws.contacts.clone(), energy });
        Ok(())
    })
    .expect("integrates");
    (out, stats)
}

fn grid(t_end: f64, dt: f64) -> Vec<f64> {
    let n = (t_end / dt).round() as usize;
    (0..=n).map(|k| k as f64 * dt).collect()
}

fn plane(name: &str, xyz: [f64; 3], rpy: [f64; 3], params: ContactParams) -> EnvObject {
    EnvObject { name: name.into(), pose: pose_from_xyz_rpy(xyz, rpy), shape: Shape::Plane, params }
}

/// Contact material through the scenario spec (restitution at an impact speed).
fn material(k: f64, n: f64, e: f64, v_ref: f64, mu_s: f64, mu_d: f64, v_t: f64) -> ContactParams {
    ContactSpec {
        stiffness: Some(k),
        exponent: Some(n),
        restitution: Some(e),
        impact_speed: Some(v_ref),
        dissipation: None,
        static_friction: Some(mu_s),
        dynamic_friction: Some(mu_d),
        transition_velocity: Some(v_t),
    }
    .compile("test material")
    .expect("valid material")
}

fn load(yaml: &str, urdf: &str) -> Model {
    sinew_model::load_from_strs(yaml, Path::new("contact_test.yaml"), urdf, Path::new("contact_test.urdf"))
        .unwrap_or_else(|e| panic!("model: {e}\n{yaml}\n{urdf}"))
}

fn inertial(m: f64, i: f64) -> String {
    format!(r#"<inertial><mass value="{m}"/><inertia ixx="{i}" iyy="{i}" izz="{i}" ixy="0" ixz="0" iyz="0"/></inertial>"#)
}

/// A ball of mass `m` and radius `r` on three prismatic joints x → y → z
/// (the two carriers weigh `m_c` each and move horizontally only, so the
/// plane carries the ball's weight alone).
fn ball_xyz(m: f64, r: f64, m_c: f64, gravity: f64) -> Model {
    let urdf = format!(
        r#"<?xml version="1.0"?>
<robot name="ball_xyz">
  <link name="ground"/>
  <link name="cx">{cx}</link>
  <link name="cy">{cx}</link>
  <link name="ball">{ball}<collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><sphere radius="{r}"/></geometry></collision></link>
  <joint name="x" type="prismatic"><parent link="ground"/><child link="cx"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="y" type="prismatic"><parent link="cx"/><child link="cy"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="z" type="prismatic"><parent link="cy"/><child link="ball"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
</robot>
"#,
        cx = inertial(m_c, 1e-4),
        ball = inertial(m, 0.4 * m * r * r),
    );
    let yaml = format!("name: ball_xyz\nurdf: ball_xyz.urdf\ngravity: [0.0, 0.0, {}]\njoint_limits: {{ enforce: false }}\n", -gravity);
    load(&yaml, &urdf)
}

/// The state `[q, u]` of a model without muscles.
fn state(q: &[f64], u: &[f64]) -> Vec<f64> {
    let mut y = q.to_vec();
    y.extend_from_slice(u);
    y
}

// ---------------------------------------------------------------- 1. rest height

/// A ball dropped (with some horizontal speed, which friction takes out)
/// settles at `z = r − δ_s`, `δ_s = (m g/k)^{1/n}`: the static equilibrium
/// `k δ^n = m g` of the Hunt–Crossley law. Two (m, k, n, e) sets.
#[test]
fn dropped_sphere_rests_at_static_depth_and_does_not_sink() {
    for &(m, k, n, e) in &[(2.0, 2.0e5, 1.5, 0.5), (5.0, 1.0e6, 1.0, 0.3)] {
        let r = 0.05;
        let model = ball_xyz(m, r, 0.1, G);
        let floor = plane("floor", [0.0; 3], [0.0; 3], material(k, n, e, 1.0, 0.8, 0.6, 0.01));
        let y0 = state(&[0.0, 0.0, r + 0.03], &[0.05, -0.03, 0.0]);
        let times = grid(20.0, 0.01);
        let s = simulate(&model, &[floor], &y0, &times, 1e-10, 1e-13, 1e-2);
        let delta = (m * G / k).powf(1.0 / n);
        let z_rest = r - delta;
        let at = |t: f64| s.iter().find(|x| (x.t - t).abs() < 1e-9).expect("sample");
        let s5 = at(5.0);
        let err5 = s5.y[2] - z_rest;
        let drift = s.iter().filter(|x| x.t >= 5.0).map(|x| (x.y[2] - s5.y[2]).abs()).fold(0.0, f64::max);
        let slide = s.iter().filter(|x| x.t >= 5.0).map(|x| (x.y[0] - s5.y[0]).abs().max((x.y[1] - s5.y[1]).abs())).fold(0.0, f64::max);
        let last = s.last().unwrap();
        println!(
            "m {m} k {k:e} n {n} e {e}: δ_s {delta:.9e} m; z(5 s) − z_rest = {err5:.3e} m; max |z − z(5 s)| over [5, 20] s = {drift:.3e} m; \
             horizontal drift {slide:.3e} m; F_n(20 s) = {:.12} N (m g = {:.12})",
            last.contacts.first().map_or(f64::NAN, |c| c.normal_force),
            m * G
        );
        // Settling: the contact oscillation (ω = √(n k δ^{n−1}/m)) decays at
        // ζω = (3/4) c g (from the damping term 3/2 c k δⁿ δ̇ = 3/2 c m g δ̇),
        // 1/(ζω) ≈ 0.5 s or less here, so after 5 s the residual is < e^{−10}
        // of a sub-mm post-bounce oscillation; what is left is the integrator's
        // absolute error (atol 1e-13 on q, rtol 1e-10): 1e-11 m (2e-7 of δ_s
        // for the stiffer set) leaves a factor ~400 over the measured 2.5e-14 m.
        assert!(err5.abs() < 1e-11, "m {m} k {k} n {n}: rests at {} m, closed form {z_rest} m (err {err5:e})", s5.y[2]);
        // Sinking: at equilibrium the right-hand side is zero up to round-off;
        // any drift would be a leak in the contact force. 1e-12 m over 15 s
        // (measured ≤ 5e-14 m: the residual decay and round-off).
        assert!(drift < 1e-12, "m {m} k {k} n {n}: height drifted {drift:e} m after settling");
        assert!(slide < 1e-12, "m {m}: slid {slide:e} m horizontally at rest");
        // The record at rest: one contact, normal +z, depth δ_s, F_n = m g.
        assert_eq!(last.contacts.len(), 1);
        let c = &last.contacts[0];
        assert!((c.normal - Vector3::z()).norm() < 1e-12, "normal {:?}", c.normal);
        assert!((c.depth - delta).abs() < 1e-11, "depth {} vs {delta}", c.depth);
        // F_n error = n × relative depth error (≤ 1e-11 m / δ_s ≥ 5e-5 m): 1e-6.
        assert!((c.normal_force - m * G).abs() < 1e-6 * m * G, "F_n {} vs m g {}", c.normal_force, m * G);
        assert!((c.point - Vector3::new(last.y[0], last.y[1], last.y[2] - r)).norm() < 1e-12, "contact point {:?}", c.point);
        // Joint reactions net the contact force out: the ball's weight is the
        // plane's, so the z slider carries nothing and the x, y sliders only
        // their carriers (2 m_c g, m_c g). 1e-6 N (the F_n error above).
        let mut d = Dynamics::with_environment(&model, vec![plane("floor", [0.0; 3], [0.0; 3], material(k, n, e, 1.0, 0.8, 0.6, 0.01))]).unwrap();
        let mut dy = vec![0.0; last.y.len()];
        d.derivatives(&last.y, Inputs::default(), &mut dy).unwrap();
        let reactions = d.joint_reactions(&last.y);
        for (j, expected) in [(0usize, 2.0 * 0.1 * G), (1, 0.1 * G), (2, 0.0)] {
            let f = reactions[j].0;
            assert!((f - Vector3::new(0.0, 0.0, expected)).norm() < 1e-6, "m {m}: joint {j} reaction {f:?}, expected {expected} N up");
        }
        // Its stored energy is k δ^{n+1}/(n+1).
        let ec = k * c.depth.powf(n + 1.0) / (n + 1.0);
        assert!((last.energy.contact - ec).abs() < 1e-12 * ec.max(1e-300), "Energy.contact {} vs {ec}", last.energy.contact);
    }
}

// ---------------------------------------------------------------- 2. restitution

/// Exit/entry speed ratio of the first impact of a ball of mass `m` and radius
/// `r` dropped from rest at `h = v²/2g` (or, with `gravity = 0`, launched at
/// −v from 1 mm above the plane). Entry and exit speeds are taken from the
/// last sample before the first contact and the first after separation,
/// carried to the contact height `z = r` by the free-flight energy balance
/// `v_c² = v² + 2 g (z − r)` (exact in ballistic flight), so the sampling grid
/// does not enter.
fn measured_restitution(m: f64, r: f64, params: ContactParams, v: f64, gravity: f64) -> f64 {
    let model = ball_xyz(m, r, 0.1, gravity);
    let floor = plane("floor", [0.0; 3], [0.0; 3], params);
    let (z0, u0) = if gravity > 0.0 { (r + v * v / (2.0 * gravity), 0.0) } else { (r + 1e-3, -v) };
    let t_fall = if gravity > 0.0 { v / gravity } else { 1e-3 / v };
    // Undamped contact time scale X/v, X = ((n+1) m v²/2k)^{1/(n+1)}; an
    // impact lasts ~3 X/v. The window ends before a second impact.
    let t_end = t_fall + 6.0 * undamped_depth(m, params.stiffness, params.exponent, v) / v;
    let dt = t_end / 4000.0;
    let s = simulate(&model, &[floor], &state(&[0.0, 0.0, z0], &[0.0, 0.0, u0]), &grid(t_end, dt), 1e-11, 1e-14, dt);
    let first = s.iter().position(|x| !x.contacts.is_empty()).expect("the ball reaches the plane");
    let last = first + s[first..].iter().position(|x| x.contacts.is_empty()).expect("the ball leaves the plane") - 1;
    assert!(s[last + 1..].iter().all(|x| x.contacts.is_empty()), "a second contact within the window");
    let speed_at_plane = |x: &Sample| (x.y[5] * x.y[5] + 2.0 * gravity * (x.y[2] - r)).sqrt();
    let (before, after) = (&s[first - 1], &s[last + 1]);
    assert!(before.y[5] < 0.0 && after.y[5] > 0.0);
    speed_at_plane(after) / speed_at_plane(before)
}

/// `X = ((n+1) m v²/2k)^{1/(n+1)}`, the undamped, weightless maximum depth.
fn undamped_depth(m: f64, k: f64, n: f64, v: f64) -> f64 {
    ((n + 1.0) * m * v * v / (2.0 * k)).powf(1.0 / (n + 1.0))
}

/// Independent reference for an impact *with weight*: the 1-D problem
/// `m δ̈ = m g − max(0, k δⁿ (1 + 3/2 c δ̇))`, `δ(0) = 0`, `δ̇(0) = v`, by
/// fixed-step RK4 (Δt = X/v / 20000), exit located by linear interpolation
/// on the last step; returns `−δ̇(exit)/v`.
fn reference_restitution_with_weight(m: f64, k: f64, n: f64, c: f64, v: f64, g: f64) -> f64 {
    let h = undamped_depth(m, k, n, v) / v / 20000.0;
    let acc = |d: f64, dd: f64| g - if d > 0.0 { (k * d.powf(n) * (1.0 + 1.5 * c * dd)).max(0.0) / m } else { 0.0 };
    let (mut d, mut dd) = (0.0f64, v);
    loop {
        let k1 = acc(d, dd);
        let (d2, v2) = (d + 0.5 * h * dd, dd + 0.5 * h * k1);
        let k2 = acc(d2, v2);
        let (d3, v3) = (d + 0.5 * h * v2, dd + 0.5 * h * k2);
        let k3 = acc(d3, v3);
        let (d4, v4) = (d + h * v3, dd + h * k3);
        let k4 = acc(d4, v4);
        let dn = d + h / 6.0 * (dd + 2.0 * v2 + 2.0 * v3 + v4);
        let vn = dd + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        if dn <= 0.0 && vn < 0.0 {
            let f = d / (d - dn);
            return -(dd + f * (vn - dd)) / v;
        }
        (d, dd) = (dn, vn);
    }
}

/// e measured against the e the material was made with (`restitution` at
/// `impact_speed`, through the scenario spec), and at twice that speed
/// against the law's own map `restitution_for_dissipation(c, 2v, n)`.
///
/// The map (like the README's derivation) is the weightless impact. A drop
/// adds the weight during contact, and with it one more dimensionless group,
/// `g X / v²` (the potential `m g X` over the contact against `m v²`): the
/// rebound climbs against gravity while damped, so e falls by ≈ 1.4 g X/v²
/// (e = 0.3) or ≈ 0.7 g X/v² (e = 0.7). With the default-like k = 2e5,
/// m = 1 kg, v = 1 m/s, g X/v² = 0.08 and a drop rebounds with e ≈ 0.153
/// where 0.3 was set — physics, not a fault: the coupled run matches an
/// independent 1-D integration with weight to 1e-5. So the drop is checked
/// against that reference, and, stiff (k = 1e9, g X/v² = 2.7e-3), against
/// the set e within 2 g X/v².
#[test]
fn measured_restitution_matches_the_set_coefficient() {
    let (m, r, n, v) = (1.0, 0.05, 1.5, 1.0);
    for &e in &[0.3, 0.7] {
        for &k in &[2.0e5, 1.0e9] {
            let p = material(k, n, e, v, 0.8, 0.6, 0.01);
            let c = p.dissipation;
            let e2_law = sinew_contact::restitution_for_dissipation(c, 2.0 * v, n);
            // Weightless impact: exactly the law's 1-D impact problem.
            let e0 = measured_restitution(m, r, p, v, 0.0);
            let e0_2 = measured_restitution(m, r, p, 2.0 * v, 0.0);
            // Dropped under gravity from h = v²/2g.
            let eg = measured_restitution(m, r, p, v, G);
            let eg_2 = measured_restitution(m, r, p, 2.0 * v, G);
            let (ref_g, ref_g2) = (reference_restitution_with_weight(m, k, n, c, v, G), reference_restitution_with_weight(m, k, n, c, 2.0 * v, G));
            let (gx, gx2) = (G * undamped_depth(m, k, n, v) / (v * v), G * undamped_depth(m, k, n, 2.0 * v) / (4.0 * v * v));
            println!(
                "e {e}, k {k:e} (c = {c:.6} s/m): weightless e(v) = {e0:.8}, e(2v) = {e0_2:.8} (law {e2_law:.8}); \
                 dropped e(v) = {eg:.7} (1-D ref {ref_g:.7}, gX/v² {gx:.2e}), e(2v) = {eg_2:.7} (ref {ref_g2:.7}, gX/v² {gx2:.2e})"
            );
            // The map is accurate to ~1e-9 (RK4, Δτ = 5e-4; its round trip is
            // tested in sinew-contact), the coupled integration to ~1e-8
            // (rtol 1e-11); entry/exit carry no sampling error. Bound 1e-6.
            assert!((e0 - e).abs() < 1e-6, "e {e} k {k}: measured {e0} at the reference speed");
            assert!((e0_2 - e2_law).abs() < 1e-6, "e {e} k {k}: measured {e0_2} at 2v, law {e2_law}");
            assert!(e0_2 < e - 0.05, "e {e}: e at twice the speed ({e0_2}) is not clearly lower");
            // Dropped: the 1-D reference with weight (its own RK4 + linear exit
            // interpolation error ~1e-8); 1e-6.
            assert!((eg - ref_g).abs() < 1e-6, "e {e} k {k}: dropped, measured {eg}, 1-D reference {ref_g}");
            assert!((eg_2 - ref_g2).abs() < 1e-6, "e {e} k {k}: dropped at 2v, measured {eg_2}, 1-D reference {ref_g2}");
            // Weight only lowers e, by O(g X/v²): within 2 g X/v² of the weightless value.
            assert!(eg < e && e - eg < 2.0 * gx, "e {e} k {k}: dropped {eg}, gX/v² {gx}");
            assert!(eg_2 < e2_law, "e {e} k {k}: dropped at 2v {eg_2}, law {e2_law}, gX/v² {gx2}");
            assert!(eg_2 < eg, "e falls with impact speed");
        }
    }
}

// ---------------------------------------------------------------- 3. friction on a slope

/// A block on two prismatic joints: first along the normal of a plane
/// pitched by θ (a carrier of mass `m_c`), then along the plane's downhill
/// tangent. Both joint frames are pitched by θ like the plane, so joint z is
/// the plane normal `(sin θ, 0, cos θ)` and joint x the downhill direction
/// `(cos θ, 0, −sin θ)`. Its collision is a sphere of radius `r` (one contact
/// point) or, with `box_half = Some(h)`, a box (its bottom face parallel to
/// the slope: four corner points).
fn slope_block(m: f64, r: f64, m_c: f64, theta: f64, box_half: Option<Vector3<f64>>) -> Model {
    let geometry = match box_half {
        None => format!(r#"<sphere radius="{r}"/>"#),
        Some(h) => format!(r#"<box size="{} {} {}"/>"#, 2.0 * h.x, 2.0 * h.y, 2.0 * h.z),
    };
    let urdf = format!(
        r#"<?xml version="1.0"?>
<robot name="slope_block">
  <link name="ground"/>
  <link name="carrier">{carrier}</link>
  <link name="block">{block}<collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry>{geometry}</geometry></collision></link>
  <joint name="normal" type="prismatic"><parent link="ground"/><child link="carrier"/><origin xyz="0 0 0" rpy="0 {theta} 0"/><axis xyz="0 0 1"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="along" type="prismatic"><parent link="carrier"/><child link="block"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
</robot>
"#,
        carrier = inertial(m_c, 1e-9),
        block = inertial(m, 0.4 * m * r * r),
    );
    load("name: slope_block\nurdf: slope_block.urdf\ngravity: [0.0, 0.0, -9.81]\njoint_limits: { enforce: false }\n", &urdf)
}

/// Root of the Hollars law's rising branch `μ(s) = target`, `s < 1`.
fn creep_root(p: &ContactParams, target: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, p.transition_velocity);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if sinew_contact::friction_coefficient(p, mid) < target { lo = mid } else { hi = mid }
    }
    0.5 * (lo + hi)
}

/// The sphere block (one point) and a box block (its bottom material points:
/// four core corners and four edge chains, total weight
/// `W_p = 4 + 2 ((hx − r_b) + (hy − r_b))/r_b`, each point `w F_n/W_p`: the
/// box cannot rotate, so its bottom sinks evenly). The closed
/// forms are the same for both: the block translates, so every corner slips
/// at the same speed v and has the same μ(v), and the total friction is
/// `μ(v) Σ F_n = μ(v) F_n` however the normal load is shared — creep at the
/// root of `μ(v) = m g sin θ / F_n`, sliding at `g (sin θ − μ_d cos θ)`.
#[test]
fn block_on_slope_creeps_below_friction_angle_and_slides_above() {
    let (m, r, m_c, k, n) = (1.0, 0.05, 1e-6, 1.0e6, 1.5);
    let p = material(k, n, 0.5, 1.0, 0.8, 0.6, 0.01);
    let hb = Vector3::new(0.06, 0.04, 0.03);
    let rb = sinew_contact::ROUNDING * hb.min();
    for (label, box_half, w_p) in [("sphere", None, 1.0), ("box", Some(hb), 4.0 + 2.0 * ((hb.x - rb) + (hb.y - rb)) / rb)] {
    for &tan_theta in &[0.5, 1.0] {
        let theta: f64 = f64::atan(tan_theta);
        let model = slope_block(m, r, m_c, theta, box_half);
        let slope = plane("slope", [0.0; 3], [0.0, theta, 0.0], p);
        // The plane presses on the block with the normal weight of block and
        // carrier (the carrier moves along the normal only); the downhill
        // weight is the block's alone. Shared equally by the contact points.
        let f_n = (m + m_c) * G * theta.cos();
        let delta = (f_n / (w_p * k)).powf(1.0 / n);
        let half_height = box_half.map_or(r, |h| h.z);
        let y0 = state(&[half_height - delta, 0.0], &[0.0, 0.0]);
        let t_end = if tan_theta < p.static_friction { 2.0 } else { 1.0 };
        let s = simulate(&model, std::slice::from_ref(&slope), &y0, &grid(t_end, 1e-3), 1e-9, 1e-12, 1e-3);
        let last = s.last().unwrap();
        let total_fn = |x: &Sample| x.contacts.iter().map(|c| c.normal_force).sum::<f64>();
        let weight: f64 = last.contacts.iter().map(|c| c.weight).sum();
        assert!((weight - w_p).abs() < 1e-9, "{label}: weight in contact {weight} vs {w_p}");
        let normal = Vector3::new(theta.sin(), 0.0, theta.cos());
        for c in &last.contacts {
            assert!((c.normal - normal).norm() < 1e-12, "normal of the pitched plane {:?}", c.normal);
            // Each point carries its share (the box does not rotate): 1e-6 as below.
            assert!((c.normal_force - c.weight * f_n / w_p).abs() < 1e-6 * f_n, "{label}: point force {} vs {}", c.normal_force, c.weight * f_n / w_p);
        }
        if tan_theta < p.static_friction {
            // Below the friction angle: the load sits on the rising branch,
            // creep speed = root of μ(v) = m g sin θ / F_n < v_t.
            let v_star = creep_root(&p, m * G * theta.sin() / f_n);
            let vmax = s.iter().map(|x| x.y[3].abs()).fold(0.0, f64::max);
            let creep = last.y[1] - s[0].y[1];
            println!(
                "{label}, tan θ {tan_theta}: peak slip {vmax:.6e} m/s (v_t {}), creep over 2 s {creep:.6e} m (bound {}), final {:.9e} m/s vs root {v_star:.9e}",
                p.transition_velocity,
                2.0 * p.transition_velocity,
                last.y[3]
            );
            assert!(vmax < p.transition_velocity, "{label}: slip {vmax} m/s reached v_t");
            assert!(creep.abs() < p.transition_velocity * 2.0, "{label}: crept {creep} m in 2 s");
            // Steady state long before 2 s (slip rate ~ g cos θ (2μ_s−μ_d)/v_t ≈ 900/s):
            // the creep speed is the root of the law, 1e-6 relative (rtol 1e-9).
            assert!((last.y[3] - v_star).abs() < 1e-6 * v_star, "{label}: creep {} m/s, root {v_star}", last.y[3]);
            assert!((total_fn(last) - f_n).abs() < 1e-6 * f_n, "{label}: F_n {} vs {f_n}", total_fn(last));
        } else {
            // Above: sliding; far above v_t, μ → μ_d + 2(μ_s − μ_d)/(1+s²).
            let a_closed = G * (theta.sin() - p.dynamic_friction * theta.cos() * (m + m_c) / m);
            let at = |t: f64| s.iter().find(|x| (x.t - t).abs() < 1e-9).expect("sample");
            let (s1, s2) = (at(0.5), at(1.0));
            let a_meas = (s2.y[3] - s1.y[3]) / (s2.t - s1.t);
            println!(
                "{label}, tan θ {tan_theta}: a = {a_meas:.9} m/s² over [0.5, 1] s, g (sin θ − μ_d cos θ) = {a_closed:.9} (rel {:.2e}); slip at 0.5 s {:.4} m/s",
                (a_meas - a_closed) / a_closed,
                s1.y[3]
            );
            // As asked: 2 %. (The residual 2(μ_s − μ_d)/(1+s²) at s > 100 is < 4e-5 of μ_d.)
            assert!((a_meas - a_closed).abs() < 0.02 * a_closed, "{label}: a {a_meas} vs {a_closed}");
            // Tighter, pointwise: u̇ equals the Hollars law at each sample's slip speed.
            for x in s.iter().filter(|x| x.t >= 0.5) {
                let mu = sinew_contact::friction_coefficient(&p, x.y[3]);
                let a_law = G * theta.sin() - mu * total_fn(x) / m;
                assert!((x.udot[1] - a_law).abs() < 1e-9 * G, "{label}, t {}: u̇ {} vs law {a_law}", x.t, x.udot[1]);
                assert!((total_fn(x) - f_n).abs() < 1e-6 * f_n, "{label}, t {}: F_n {}", x.t, total_fn(x));
            }
        }
    }
    }
}

// ---------------------------------------------------------------- 4. impact excites the bone

const BONE_L: f64 = 0.3;
const SPHERE_R: f64 = 0.02;

/// A beam along x (EI = 44 N m², ρ = 1 kg/m, 2 elements, bending in z, no
/// damping) on a revolute joint about y at the origin (q > 0 swings the tip
/// down), with a 0.5 kg head at the tip. `on_tip_body`: the sphere is a
/// `<collision>` of the head, a URDF child link on a fixed joint at x = L;
/// otherwise it is a `<collision>` of the beam itself at station L.
fn swinging_bone(on_tip_body: bool) -> Model {
    let sphere = format!(r#"<geometry><sphere radius="{SPHERE_R}"/></geometry>"#);
    let (bone_col, head_col) = if on_tip_body {
        (String::new(), format!(r#"<collision><origin xyz="0 0 0" rpy="0 0 0"/>{sphere}</collision>"#))
    } else {
        (format!(r#"<collision><origin xyz="{BONE_L} 0 0" rpy="0 0 0"/>{sphere}</collision>"#), String::new())
    };
    let urdf = format!(
        r#"<?xml version="1.0"?>
<robot name="swinging_bone">
  <link name="ground"/>
  <link name="bone">{bone_in}{bone_col}</link>
  <link name="head">{head_in}{head_col}</link>
  <joint name="pivot" type="revolute"><parent link="ground"/><child link="bone"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
  <joint name="neck" type="fixed"><parent link="bone"/><child link="head"/><origin xyz="{BONE_L} 0 0" rpy="0 0 0"/></joint>
</robot>
"#,
        bone_in = inertial(0.3, 1e-3),
        head_in = inertial(0.5, 1e-4),
    );
    let yaml = format!(
        "name: swinging_bone\nurdf: swinging_bone.urdf\ngravity: [0.0, 0.0, -9.81]\njoint_limits: {{ enforce: false }}\n\
         flexible_links:\n  - link: bone\n    length: {BONE_L}\n    axis: [1, 0, 0]\n    bending_direction: [0, 0, 1]\n    \
         youngs_modulus: 1.0e10\n    second_moment_of_area: 4.4e-9\n    mass_per_length: 1.0\n    surface_distance: 0.01\n    \
         elements: 2\n    damping: 0.0\n"
    );
    load(&yaml, &urdf)
}

/// Three set-ups that must give the same motion: the sphere on the tip body
/// against the plane; the same sphere as a collision of the beam itself at
/// station L (its section frame there is the tip body's frame); and the tip
/// body's sphere against the top face of a box at the plane's height (the
/// sphere–box pair of parry instead of sphere–half-space). Each: the impact
/// makes deflection and strain jump, and total energy is conserved.
#[test]
fn impact_excites_the_bone_and_elastic_contact_conserves_energy() {
    // The plane is hit when the rigid tip reaches q = 0.4 rad.
    let z_plane = -BONE_L * 0.4f64.sin() - SPHERE_R;
    let elastic = ContactParams { stiffness: 2.0e5, exponent: 1.5, dissipation: 0.0, static_friction: 0.0, dynamic_friction: 0.0, transition_velocity: 0.01 };
    let box_top = EnvObject {
        name: "table".into(),
        pose: pose_from_xyz_rpy([0.25, 0.0, z_plane - 0.1], [0.0; 3]),
        shape: Shape::Box { half_extents: Vector3::new(0.5, 0.5, 0.1) },
        params: elastic,
    };
    let cases = [
        ("tip-body sphere on a plane", true, plane("floor", [0.0, 0.0, z_plane], [0.0; 3], elastic)),
        ("beam sphere at station L on a plane", false, plane("floor", [0.0, 0.0, z_plane], [0.0; 3], elastic)),
        ("tip-body sphere on a box top", true, box_top),
    ];
    let mut histories: Vec<Vec<Sample>> = Vec::new();
    for (label, on_tip_body, object) in cases {
        let model = swinging_bone(on_tip_body);
        assert_eq!(model.n_coords, 5, "pivot + 2 × 2 flex coordinates");
        let y0 = vec![0.0; 2 * model.n_coords]; // horizontal, at rest, undeformed
        let s = simulate(&model, &[object], &y0, &grid(0.4, 1e-4), 1e-10, 1e-13, 1e-3);
        let link = &model.flexible[0];
        let o = link.coord_offset;
        let tip_w = |x: &Sample| x.y[o + 2];
        // Largest surface strain along the bone (21 stations). (The root
        // section carries almost no moment: the pivot is free and the carrier
        // massless, so the strain peaks inside the span.)
        let strain = |x: &Sample| (0..=20).map(|i| link.surface_strain(&x.y[o..o + 4], BONE_L * i as f64 / 20.0).abs()).fold(0.0, f64::max);
        let first = s.iter().position(|x| !x.contacts.is_empty()).expect("the tip reaches the plane");
        let t_c = s[first].t;
        let pre = &s[..first];
        let episode_end = first + s[first..].iter().position(|x| x.contacts.is_empty()).unwrap_or(s.len() - first);
        let during = &s[first..episode_end];
        let max_abs = |xs: &[Sample], f: &dyn Fn(&Sample) -> f64| xs.iter().map(|x| f(x).abs()).fold(0.0, f64::max);
        let (w_pre, w_imp) = (max_abs(pre, &tip_w), max_abs(during, &tip_w));
        let (e_pre, e_imp) = (max_abs(pre, &strain), max_abs(during, &strain));
        let early = &s[first..(first + 50).min(s.len())];
        let (w_early, e_early) = (max_abs(early, &tip_w), max_abs(early, &strain));
        let peak_f = during.iter().map(|x| x.contacts[0].normal_force).fold(0.0, f64::max);
        let energies: Vec<f64> = s.iter().map(|x| x.energy.total()).collect();
        let scale = s.iter().map(|x| x.energy.kinetic).fold(0.0, f64::max);
        let drift = energies.iter().map(|e| (e - energies[0]).abs()).fold(0.0, f64::max);
        let ec_max = s.iter().map(|x| x.energy.contact).fold(0.0, f64::max);
        let eb_max = during.iter().map(|x| x.energy.bone_strain).fold(0.0, f64::max);
        let eb_pre = pre.iter().map(|x| x.energy.bone_strain).fold(0.0, f64::max);
        println!(
            "{label}: contact at t = {t_c:.4} s for {:.4} s, peak F_n {peak_f:.2} N; tip deflection {w_pre:.3e} m before, {w_early:.3e} in the first 5 ms, {w_imp:.3e} during; \
             max strain {e_pre:.3e} before, {e_early:.3e} in 5 ms, {e_imp:.3e} during; energy: max kinetic {scale:.5} J, max contact {ec_max:.5} J, \
             bone strain {eb_pre:.3e} J before, {eb_max:.3e} J during; |ΔE_total| max {drift:.3e} J ({:.2e} relative)",
            during.len() as f64 * 1e-4,
            drift / scale
        );
        // The impact (peak ~200 N, 25× the weight of the head) loads the tip far
        // beyond the swing's inertial loading: deflection and strain jump by
        // more than 5× (measured ≈ 16× and ≈ 6–8×; printed above) ...
        assert!(w_imp > 5.0 * w_pre, "{label}: tip deflection {w_imp} during impact vs {w_pre} before");
        assert!(e_imp > 5.0 * e_pre, "{label}: strain {e_imp} during impact vs {e_pre} before");
        // ... and sharply: more than 3× the pre-impact peak within 5 ms of first contact.
        assert!(w_early > 3.0 * w_pre && e_early > 3.0 * e_pre, "{label}: deflection/strain rise slowly after contact");
        // Both the contact potential and the bone strain take a real share of
        // the energy during the impact, so the balance below tests them.
        assert!(ec_max > 0.1 * scale && eb_max > 10.0 * eb_pre, "{label}: contact {ec_max} J, bone {eb_max} J (before {eb_pre}) of {scale} J");
        // Conservative system (no beam damping, c = 0, μ = 0): total energy
        // (kinetic + gravity + bone strain + contact) is constant. BDF at
        // rtol 1e-10 keeps it to ~1e-10 of the kinetic energy; the bound is
        // 1e-7 (the brief's ~1e-4 would not catch a small inconsistency: a
        // contact force applied with wrong partial velocities or a depth that
        // disagrees with Energy.contact breaks it by O(1) of the contact energy).
        assert!(drift < 1e-7 * scale, "{label}: energy drift {drift:e} J of {scale} J");
        histories.push(s);
    }
    // The three set-ups describe the same mechanics: same histories to the
    // integrator's error (rtol 1e-10; histories of a lightly damped contact
    // problem separate by the local-error level times the number of steps).
    for (i, s) in histories.iter().enumerate().skip(1) {
        let d = s.iter().zip(&histories[0]).map(|(a, b)| a.y.iter().zip(&b.y).map(|(p, q)| (p - q).abs()).fold(0.0, f64::max)).fold(0.0, f64::max);
        println!("case {i} vs case 0: max |Δy| = {d:.3e}");
        assert!(d < 1e-6, "case {i} differs from case 0 by {d}");
    }
}

// ---------------------------------------------------------------- rotating contact point

/// The contact point's velocity must include the body's rotation,
/// `v_p = v_o + ω × (p − o)`: a rigid arm (no flexible link) on a revolute
/// joint at its frame origin carries a sphere at x = L, so the frame origin
/// never moves and the whole penetration rate comes from `ω × (p − o)`.
/// Weightless, it sweeps through q = 0, where the sphere meets a plane at
/// z = −r: depth `δ = L sin q`, so the impact is the 1-D impact of the
/// effective mass `I/L²` at `v = ω L` up to O((X/L)²) (X/L = 2.3e-3 here).
/// Expected `ω_out/ω_in = e` set at `v`; a point velocity without the
/// rotation term would see no penetration rate, no damping, and `e = 1`.
#[test]
fn rotating_arm_impact_has_the_set_restitution() {
    let (l, r, v, k, n) = (0.3, 0.02, 1.0, 1.0e8, 1.5);
    let sphere = format!(r#"<collision><origin xyz="{l} 0 0" rpy="0 0 0"/><geometry><sphere radius="{r}"/></geometry></collision>"#);
    let model = pivot_body("arm", 0.0, l, 1.0, [1e-4; 3], &sphere);
    for &e in &[0.3, 0.7] {
        let p = material(k, n, e, v, 0.0, 0.0, 0.01);
        let floor = plane("floor", [0.0, 0.0, -r], [0.0; 3], p);
        let omega = v / l;
        let (q0, t_end) = (-0.01, 0.01 / omega * 2.0 + 0.01);
        let dt = t_end / 4000.0;
        let s = simulate(&model, &[floor], &state(&[q0], &[omega]), &grid(t_end, dt), 1e-11, 1e-14, dt);
        let first = s.iter().position(|x| !x.contacts.is_empty()).expect("contact");
        let last = first + s[first..].iter().position(|x| x.contacts.is_empty()).expect("separation") - 1;
        let (w_in, w_out) = (s[first - 1].y[1], -s[last + 1].y[1]);
        let measured = w_out / w_in;
        println!("rotating arm, e {e}: ω_out/ω_in = {measured:.8} (contact {:.2} ms)", (last - first + 1) as f64 * dt * 1e3);
        // Corrections O((X/L)²) ≈ 5e-6 and the integration (rtol 1e-11): 1e-4.
        assert!((measured - e).abs() < 1e-4, "e {e}: measured {measured}");
    }
}

// ---------------------------------------------------------------- 5. runner end to end

/// `tests/fixtures/contact_bounce.yaml`: a 1 kg ball (r = 0.05 m) on a
/// vertical prismatic joint dropped 5 cm onto an elastic plane (k = 2e5,
/// n = 1.5, restitution 1); 0.25 s covers the first bounce only (the second
/// impact would be at ≈ 0.33 s).
#[test]
fn runner_writes_one_contact_episode_per_bounce() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let opts = sinew::run::RunOptions { out_dir: dir.path().to_path_buf(), plots: false, progress: false };
    let report = sinew::run::run_scenario(&root.join("tests/fixtures/contact_bounce.yaml"), &opts).expect("runs");
    assert_eq!(report.summary.status, "completed");
    let (m, h, k, n): (f64, f64, f64, f64) = (1.0, 0.05, 2.0e5, 1.5);
    let dt = 1e-4;
    // Closed forms: impact at t_i = √(2h/g) with v_i = √(2 g h); deepest point
    // from ½ m v_i² + m g δ = k δ^{n+1}/(n+1) (undamped, weight included).
    let t_i = (2.0 * h / G).sqrt();
    let v_i = (2.0 * G * h).sqrt();
    let (mut lo, mut hi) = (0.0f64, 0.1f64);
    for _ in 0..200 {
        let d = 0.5 * (lo + hi);
        if k * d.powf(n + 1.0) / (n + 1.0) < 0.5 * m * v_i * v_i + m * G * d { lo = d } else { hi = d }
    }
    let d_max = 0.5 * (lo + hi);

    // contacts.csv
    let mut rdr = csv::Reader::from_path(dir.path().join("contacts.csv")).expect("contacts.csv");
    let header: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    let rows: Vec<csv::StringRecord> = rdr.records().map(|r| r.unwrap()).collect();
    assert_eq!(rows.len(), 1, "one episode for one bounce");
    let get = |name: &str| -> String { rows[0][header.iter().position(|h| h == name).unwrap_or_else(|| panic!("column {name}"))].to_string() };
    let num = |name: &str| -> f64 { get(name).parse().unwrap() };
    assert_eq!(get("shape"), "ball.0");
    assert_eq!(get("object"), "floor");
    assert_eq!(get("ongoing"), "false");
    let (start, end, peak_t, peak_f, depth, impulse) = (num("start"), num("end"), num("peak_time"), num("peak_normal_force"), num("max_depth"), num("impulse"));
    println!(
        "episode: start {start} (t_i {t_i:.6}), end {end}, peak {peak_f:.6} N at {peak_t}, max depth {depth:.9e} (closed form {d_max:.9e}), impulse {impulse:.6} N s"
    );
    assert!(start < peak_t && peak_t < end, "start {start} < peak {peak_t} < end {end}");
    // Events are resolved at the output interval: the first sample in contact is within dt after t_i.
    assert!(start >= t_i - 1e-9 && start <= t_i + dt + 1e-9, "start {start}, impact at {t_i}");
    // Undamped: F = k δⁿ is monotone in δ, so the peak-force sample is the deepest one.
    assert!((peak_f - k * depth.powf(n)).abs() < 1e-9 * peak_f, "peak {peak_f} N vs k δ_maxⁿ {}", k * depth.powf(n));
    // Sampling misses the true maximum by at most ½ (F/m)(dt/2)² ≈ 2e-7 m (2.5e-5 relative).
    assert!(depth <= d_max * (1.0 + 1e-6) && depth > d_max * (1.0 - 1e-4), "max depth {depth} vs {d_max}");
    // Symmetric (elastic) pulse: the peak is mid-episode within two samples.
    assert!((peak_t - 0.5 * (start + end)).abs() <= 2.0 * dt + 1e-9);
    // Impulse: m (v_in + v_out) + m g t_contact = 2 m v_i + m g (end − start);
    // trapezoid over ~270 samples, episode ends resolved to a sample: 1e-3.
    let j = 2.0 * m * v_i + m * G * (end - start);
    assert!((impulse - j).abs() < 1e-3 * j, "impulse {impulse} vs {j}");

    // summary.json holds the same episode.
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap()).unwrap();
    let list = summary["contacts"].as_array().expect("summary.json contacts");
    assert_eq!(list.len(), 1);
    let e = &list[0];
    assert_eq!(e["shape"], "ball.0");
    assert_eq!(e["object"], "floor");
    assert_eq!(e["ongoing"], false);
    for (key, v) in [("start", start), ("end", end), ("peak_time", peak_t), ("peak_normal_force", peak_f), ("max_depth", depth), ("impulse", impulse)] {
        assert_eq!(e[key].as_f64().unwrap(), v, "summary.json {key}");
    }
    let pp = e["peak_point"].as_array().unwrap();
    // The deepest point of the sphere, at z = −δ on the deepest sample.
    assert!((pp[2].as_f64().unwrap() + depth).abs() < 1e-12 && pp[0] == 0.0 && pp[1] == 0.0, "peak point {pp:?} (sphere bottom at −δ)");

    // timeseries.csv: the contact force column peaks at the same value, and
    // energy.total (kinetic + gravity + contact) is conserved.
    let mut rdr = csv::Reader::from_path(dir.path().join("timeseries.csv")).unwrap();
    let th: Vec<String> = rdr.headers().unwrap().iter().map(String::from).collect();
    let col = |name: &str| th.iter().position(|x| x == name).unwrap_or_else(|| panic!("timeseries column {name} in {th:?}"));
    let (cf, et, ec, tc) = (col("contact.ball.0.normal_force"), col("energy.total"), col("energy.contact"), col("time"));
    let data: Vec<Vec<f64>> = rdr.records().map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect()).collect();
    let f_max = data.iter().map(|r| r[cf]).fold(0.0, f64::max);
    assert!((f_max - peak_f).abs() <= 1e-12 * peak_f, "timeseries peak {f_max} vs contacts.csv {peak_f}");
    let in_contact: Vec<f64> = data.iter().filter(|r| r[cf] > 0.0).map(|r| r[tc]).collect();
    assert_eq!((in_contact[0], *in_contact.last().unwrap()), (start, end));
    let e0 = data[0][et];
    let drift = data.iter().map(|r| (r[et] - e0).abs()).fold(0.0, f64::max);
    let ec_max = data.iter().map(|r| r[ec]).fold(0.0, f64::max);
    println!("runner: energy.total drift {drift:.3e} J (m g h = {:.4} J), max energy.contact {ec_max:.5} J", m * G * h);
    assert!(ec_max > 0.5 * m * G * h, "energy.contact should hold the impact energy at the deepest point");
    // Scenario rtol 1e-9: 1e-6 of m g h.
    assert!(drift < 1e-6 * m * G * h, "energy drift {drift} J");
}

// ---------------------------------------------------------------- 6. flat contacts: the manifold

/// URDF `<inertial>` with a diagonal inertia.
fn inertial3(m: f64, i: [f64; 3]) -> String {
    format!(r#"<inertial><mass value="{m}"/><inertia ixx="{}" iyy="{}" izz="{}" ixy="0" ixz="0" iyz="0"/></inertial>"#, i[0], i[1], i[2])
}

/// A body of mass `m` (inertia `i`, COM at its origin) carrying `collision`,
/// on the chain of joints `joints` (each `(type, axis)`, all at the origin):
/// the intermediate links weigh `m_c` (inertia 1e-6 kg m²) each.
fn carried_body(name: &str, joints: &[(&str, &str)], m: f64, i: [f64; 3], m_c: f64, collision: &str) -> Model {
    let mut links = String::from("<link name=\"ground\"/>\n");
    let mut js = String::new();
    for (k, (kind, axis)) in joints.iter().enumerate() {
        let parent = if k == 0 { "ground".to_string() } else { format!("c{}", k - 1) };
        let child = if k + 1 == joints.len() { "body".to_string() } else { format!("c{k}") };
        if k + 1 < joints.len() {
            links.push_str(&format!("  <link name=\"{child}\">{}</link>\n", inertial3(m_c, [1e-6; 3])));
        }
        js.push_str(&format!(
            "  <joint name=\"j{k}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><axis xyz=\"{axis}\"/><limit lower=\"-10\" upper=\"10\" effort=\"1\" velocity=\"1\"/></joint>\n"
        ));
    }
    links.push_str(&format!("  <link name=\"body\">{}{collision}</link>\n", inertial3(m, i)));
    let urdf = format!("<?xml version=\"1.0\"?>\n<robot name=\"{name}\">\n{links}{js}</robot>\n");
    load(&format!("name: {name}\nurdf: {name}.urdf\ngravity: [0.0, 0.0, -9.81]\njoint_limits: {{ enforce: false }}\n"), &urdf)
}

/// A body `name` of mass `m` (inertia `i` about its COM, which is at `x = com_x` of its
/// frame) carrying `collision`, on a revolute joint about y at the origin, with gravity
/// `g_z` along z [m/s²] and the joint limits off.
fn pivot_body(name: &str, g_z: f64, com_x: f64, m: f64, i: [f64; 3], collision: &str) -> Model {
    let urdf = format!(
        r#"<?xml version="1.0"?>
<robot name="{name}">
  <link name="ground"/>
  <link name="{name}"><inertial><origin xyz="{com_x} 0 0" rpy="0 0 0"/><mass value="{m}"/><inertia ixx="{}" iyy="{}" izz="{}" ixy="0" ixz="0" iyz="0"/></inertial>
    {collision}</link>
  <joint name="pivot" type="revolute"><parent link="ground"/><child link="{name}"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-10" upper="10" effort="1" velocity="1"/></joint>
</robot>
"#,
        i[0], i[1], i[2]
    );
    load(&format!("name: {name}\nurdf: {name}.urdf\ngravity: [0.0, 0.0, {g_z:?}]\njoint_limits: {{ enforce: false }}\n"), &urdf)
}

/// A box (2 kg, 0.2 × 0.1 × 0.04 m) dropped tilted (0.05, −0.03 rad) from
/// 1 cm onto a plane or a table top, on x, y, z sliders and roll and pitch
/// hinges. It must come to rest level, every material point of its bottom
/// equally deep: the four core corners (weight 1) and the four bottom edges
/// as chains of balls of the rounding radius `r_b = ROUNDING × hz`
/// (`1/(2 r_b)` per metre of core edge), a total weight
/// `W_p = 4 + 2 ((hx − r_b) + (hy − r_b))/r_b` = 60, so that the centre rests
/// at `hz − (W/(W_p k))^{1/n}` with `W = (m + 2 m_c) g` (the z slider's and
/// the roll hinge's carriers move vertically with it). The depth, 0.14 mm,
/// is below half a cell of the vertical edges (0.31 mm), so no other point
/// is in.
#[test]
fn box_dropped_on_a_plane_or_table_rests_level_on_its_bottom_points() {
    let (m, m_c, k, n) = (2.0, 0.01, 2.0e5, 1.5);
    let h = Vector3::new(0.1, 0.05, 0.02);
    let inertia = [m / 3.0 * (h.y * h.y + h.z * h.z), m / 3.0 * (h.x * h.x + h.z * h.z), m / 3.0 * (h.x * h.x + h.y * h.y)];
    let collision = format!(r#"<collision><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="{} {} {}"/></geometry></collision>"#, 2.0 * h.x, 2.0 * h.y, 2.0 * h.z);
    let joints = [("prismatic", "1 0 0"), ("prismatic", "0 1 0"), ("prismatic", "0 0 1"), ("revolute", "1 0 0"), ("revolute", "0 1 0")];
    let model = carried_body("box5", &joints, m, inertia, m_c, &collision);
    let p = material(k, n, 0.5, 1.0, 0.8, 0.6, 0.01);
    let table = EnvObject { name: "table".into(), pose: pose_from_xyz_rpy([0.0, 0.0, -0.1], [0.0; 3]), shape: Shape::Box { half_extents: Vector3::new(1.0, 1.0, 0.1) }, params: p };
    let w = (m + 2.0 * m_c) * G;
    let rb = sinew_contact::ROUNDING * h.min();
    let w_p = 4.0 + 2.0 * ((h.x - rb) + (h.y - rb)) / rb;
    let delta = (w / (w_p * k)).powf(1.0 / n);
    let z_rest = h.z - delta;
    for (label, object) in [("plane", plane("floor", [0.0; 3], [0.0; 3], p)), ("table top", table)] {
        let y0 = state(&[0.0, 0.0, h.z + 0.01, 0.05, -0.03], &[0.02, -0.01, 0.0, 0.0, 0.0]);
        let s = simulate(&model, std::slice::from_ref(&object), &y0, &grid(4.5, 0.01), 1e-10, 1e-13, 1e-2);
        let at = |t: f64| s.iter().find(|x| (x.t - t).abs() < 1e-9).expect("sample");
        let s5 = at(3.5);
        let late = || s.iter().filter(|x| x.t >= 3.5);
        let tilt = late().map(|x| x.y[3].abs().max(x.y[4].abs())).fold(0.0, f64::max);
        let sink = late().map(|x| (x.y[2] - s5.y[2]).abs()).fold(0.0, f64::max);
        let rock = late().map(|x| x.y[8].abs().max(x.y[9].abs())).fold(0.0, f64::max);
        let last = s.last().unwrap();
        let total: f64 = last.contacts.iter().map(|c| c.normal_force).sum();
        println!(
            "box on {label}: z(3.5 s) − z_rest = {:.3e} m (δ = {delta:.9e}, W_p = {w_p}); max tilt over [3.5, 4.5] s {tilt:.3e} rad, max tilt rate {rock:.3e} rad/s, \
             max |z − z(3.5 s)| {sink:.3e} m; {} contact points at 4.5 s, Σ F_n {total:.9} N (W {w:.9} N)",
            s5.y[2] - z_rest,
            last.contacts.len(),
        );
        // Rocking modes: the bottom's stiffness n k W_p δ^{n−1} ≈ 2e5 N/m
        // spread over the face, damping 3/2 c W ≈ 28 N s/m: decay rates of
        // tens per second and heave at ≈ 7 1/s (`3/2 c W/(2m)`), so by 3.5 s the drop (1 cm, 5e-2 rad) is
        // below e^{−24} and
        // what is left is the integrator's error (atol 1e-13 on q, i.e.
        // 1e-13 m over the 0.05 m lever: ~1e-12 rad). The equilibrium is
        // exactly level (every bottom point equally deep, the COM over their
        // centroid). Bound 1e-9 rad.
        assert!(tilt < 1e-9, "{label}: tilt {tilt:e} rad after settling");
        assert!(rock < 1e-9, "{label}: still rocking at {rock:e} rad/s");
        // Height: as the sphere's (same tolerances and reasons): 1e-11 m.
        assert!((s5.y[2] - z_rest).abs() < 1e-11, "{label}: rests at {} m, closed form {z_rest} m", s5.y[2]);
        assert!(sink < 1e-12, "{label}: sank {sink:e} m after settling");
        let corners = last.contacts.iter().filter(|c| c.weight == 1.0).count();
        assert_eq!(corners, 4, "{label}: {corners} corners in contact");
        let weight: f64 = last.contacts.iter().map(|c| c.weight).sum();
        assert!((weight - w_p).abs() < 1e-9, "{label}: weight in contact {weight} vs {w_p}");
        for c in &last.contacts {
            assert!((c.normal - Vector3::z()).norm() < 1e-12);
            assert!((c.depth - delta).abs() < 1e-11, "{label}: point depth {} vs {delta}", c.depth);
        }
        // F_n = W to n × the relative depth error (≤ 1e-11/1.4e-4 ≈ 7e-8): 1e-6.
        assert!((total - w).abs() < 1e-6 * w, "{label}: Σ F_n {total} vs W {w}");
        // Energy.contact sums the points: W_p k δ^{n+1}/(n+1).
        let ec = w_p * k * delta.powf(n + 1.0) / (n + 1.0);
        assert!((last.energy.contact - ec).abs() < 1e-6 * ec, "{label}: Energy.contact {} vs {ec}", last.energy.contact);
    }
}

/// The arm model's hand is a capsule (r 0.025 m, cylindrical length 0.13 m).
/// Laid along a plane (axis along x, on x and z sliders and a pitch hinge),
/// dropped from 5 mm with a 0.1 rad pitch, it comes to rest level on its two
/// ends (weight 1 each) and its cylindrical part, a chain of balls of its
/// radius (`1/(2r)` per metre): total weight `W_p = 2 + L/(2r)` = 4.6, axis
/// at `r − (W/(W_p k))^{1/n}`, `W = (m + m_c) g`.
#[test]
fn capsule_laid_on_a_plane_rests_level_on_its_ends_and_side() {
    let (m, m_c, k, n, r, len) = (0.42, 0.01, 2.0e5, 1.5, 0.025, 0.13);
    let iyy = m * (len * len / 12.0 + r * r / 4.0);
    let collision = format!(r#"<collision><origin xyz="0 0 0" rpy="0 {} 0"/><geometry><capsule radius="{r}" length="{len}"/></geometry></collision>"#, std::f64::consts::FRAC_PI_2);
    let joints = [("prismatic", "1 0 0"), ("prismatic", "0 0 1"), ("revolute", "0 1 0")];
    let model = carried_body("capsule3", &joints, m, [0.5 * m * r * r, iyy, iyy], m_c, &collision);
    let p = material(k, n, 0.5, 1.0, 0.8, 0.6, 0.01);
    let w = (m + m_c) * G;
    let w_p = 2.0 + len / (2.0 * r);
    let delta = (w / (w_p * k)).powf(1.0 / n);
    let z_rest = r - delta;
    let y0 = state(&[0.0, r + 0.005, 0.1], &[0.01, 0.0, 0.0]);
    let s = simulate(&model, &[plane("ground", [0.0; 3], [0.0; 3], p)], &y0, &grid(4.5, 0.01), 1e-10, 1e-13, 1e-2);
    let at = |t: f64| s.iter().find(|x| (x.t - t).abs() < 1e-9).expect("sample");
    let s5 = at(3.5);
    let late = || s.iter().filter(|x| x.t >= 3.5);
    let tilt = late().map(|x| x.y[2].abs()).fold(0.0, f64::max);
    let sink = late().map(|x| (x.y[1] - s5.y[1]).abs()).fold(0.0, f64::max);
    let last = s.last().unwrap();
    let total: f64 = last.contacts.iter().map(|c| c.normal_force).sum();
    println!(
        "capsule: z(3.5 s) − z_rest = {:.3e} m (δ = {delta:.9e}); max tilt over [3.5, 4.5] s {tilt:.3e} rad; max |z − z(3.5 s)| {sink:.3e} m; {} points, Σ F_n {total:.9} N",
        s5.y[1] - z_rest,
        last.contacts.len()
    );
    // Pitch and heave modes decay at 7 1/s and more (as the box): by 3.5 s the
    // residual is the integrator's (~1e-13 m / 0.065 m). Bound 1e-9 rad.
    assert!(tilt < 1e-9, "tilt {tilt:e} rad after settling");
    assert!((s5.y[1] - z_rest).abs() < 1e-11, "rests at {} m, closed form {z_rest} m", s5.y[1]);
    assert!(sink < 1e-12, "sank {sink:e} m");
    let weight: f64 = last.contacts.iter().map(|c| c.weight).sum();
    assert!((weight - w_p).abs() < 1e-9, "weight in contact {weight} vs {w_p}");
    for c in &last.contacts {
        assert!((c.depth - delta).abs() < 1e-11, "point depth {} vs {delta}", c.depth);
        // Every point is on the capsule's lowest line, within ±len/2 of the centre.
        assert!((c.point.x - last.y[0]).abs() < 0.5 * len + 1e-9 && (c.point.z - (last.y[1] - r)).abs() < 1e-9, "point {:?}", c.point);
    }
    assert!((total - w).abs() < 1e-6 * w, "Σ F_n {total} vs W {w}");
}

// ---------------------------------------------------------------- 7. edge contacts: one potential per pair

/// Half side of the bar's square section [m] and its length [m]: a box of
/// sides `BAR_L × 2 BAR_H × 2 BAR_H`, rolled 45° about its long axis, so its
/// lowest edge runs along the bar.
const BAR_L: f64 = 0.4;
const BAR_H: f64 = 0.015;

/// A rigid bar of mass `m` on a revolute joint about y at its end (the
/// origin): local x along the bar, `q > 0` swings it down. Its collision is
/// the rolled box, centred at `x = L/2`, like its centre of mass.
fn swinging_bar(m: f64) -> Model {
    let (l, a) = (BAR_L, 2.0 * BAR_H);
    let (ixx, iyy) = (m * a * a / 6.0, m * (l * l + a * a) / 12.0);
    let collision = format!(
        r#"<collision><origin xyz="{c} 0 0" rpy="{roll} 0 0"/><geometry><box size="{l} {a} {a}"/></geometry></collision>"#,
        c = 0.5 * l,
        roll = std::f64::consts::FRAC_PI_4,
    );
    pivot_body("bar", -9.81, 0.5 * l, m, [ixx, iyy, iyy], &collision)
}

/// The pitch `R_y(q)` in the xz plane: `(x, z) ↦ (x cos q + z sin q, −x sin q + z cos q)`.
fn pitch(q: f64, x: f64, z: f64) -> (f64, f64) {
    (x * q.cos() + z * q.sin(), -x * q.sin() + z * q.cos())
}

/// The table for the swinging bar: a box (half extents 0.5, 0.5, 0.1) whose
/// +x top edge, along y, is the line `x = e.0, z = e.1`; the table is
/// `x < e.0, z < e.1`.
fn bar_table(e: (f64, f64), params: ContactParams) -> EnvObject {
    EnvObject {
        name: "table".into(),
        pose: pose_from_xyz_rpy([e.0 - 0.5, 0.0, e.1 - 0.1], [0.0; 3]),
        shape: Shape::Box { half_extents: Vector3::new(0.5, 0.5, 0.1) },
        params,
    }
}

/// Largest rise of a sequence over any earlier value.
fn largest_rise(v: &[f64]) -> f64 {
    let mut running_min = f64::INFINITY;
    let mut rise = f64::NEG_INFINITY;
    for x in v {
        rise = rise.max(x - running_min);
        running_min = running_min.min(*x);
    }
    rise
}

/// The swinging bar's lowest edge strikes the table's edge crosswise at
/// `s = 0.3 m` (three quarters along the bar) when `q = 0.3 rad`, both
/// ends' corners clear of the table: edge on edge, carried by the chain of
/// the bar's rounded edge.
///
/// Elastic (c = 0, μ = 0): the force is the gradient of `Energy.contact`
/// (`sinew-contact`'s finite-difference test), so total energy (kinetic +
/// gravity + `Energy.contact`) must be conserved through the impacts of 1 s
/// to the integrator's error: below 1e-7 of the kinetic scale at rtol 1e-10,
/// and clearly more at rtol 1e-8 (a force that were not a gradient would
/// leave an rtol-independent residual). Dissipative (restitution 0.5,
/// friction): energy never rises beyond the integrator's error and the bar
/// comes to rest on the edge.
#[test]
fn bar_edge_across_table_edge_conserves_energy_and_comes_to_rest() {
    let m = 1.0;
    let model = swinging_bar(m);
    let (s_c, q_c) = (0.3, 0.3);
    let e = pitch(q_c, s_c, -std::f64::consts::SQRT_2 * BAR_H);
    let k = 1.0e6;
    let elastic = ContactParams { stiffness: k, exponent: 1.5, dissipation: 0.0, static_friction: 0.0, dynamic_friction: 0.0, transition_velocity: 0.01 };
    // Released horizontal, at rest.
    let y0 = state(&[0.0], &[0.0]);

    // Elastic.
    let (s, stats) = simulate_with_stats(&model, &[bar_table(e, elastic)], &y0, &grid(1.0, 1e-4), 1e-10, 1e-13, 1e-3);
    assert!(s.iter().all(|x| x.y.iter().all(|v| v.is_finite()) && x.energy.total().is_finite()), "NaN in the elastic run");
    let episodes = s.windows(2).filter(|w| w[0].contacts.is_empty() && !w[1].contacts.is_empty()).count();
    let energies: Vec<f64> = s.iter().map(|x| x.energy.total()).collect();
    let scale = s.iter().map(|x| x.energy.kinetic).fold(0.0, f64::max);
    let ec_max = s.iter().map(|x| x.energy.contact).fold(0.0, f64::max);
    let drift = energies.iter().map(|v| (v - energies[0]).abs()).fold(0.0, f64::max);
    let f_max = s.iter().map(|x| x.contacts.iter().map(|c| c.normal_force).sum::<f64>()).fold(0.0, f64::max);
    // No corner of the bar's core (weight 1) ever touches: edge on edge only.
    assert!(s.iter().all(|x| x.contacts.iter().all(|c| c.weight < 1.0)), "a corner touched");
    println!(
        "bar, elastic: {episodes} impacts, peak F_n {f_max:.2} N; max kinetic {scale:.6} J, max contact energy {ec_max:.6} J; \
         |ΔE_total| max {drift:.3e} J ({:.2e} relative); {} steps, {} rejected",
        drift / scale,
        stats.accepted_steps,
        stats.rejected_steps
    );
    assert!(episodes >= 2, "expected repeated impacts in 1 s, saw {episodes}");
    // The contact stores a real share of the energy at the deepest point.
    assert!(ec_max > 0.5 * scale, "contact energy {ec_max} J of {scale} J");
    // Conservative: the drift is the integrator's (bound 1e-7 of the kinetic
    // scale, as section 4), and at rtol 1e-8 clearly more (bound 5× for
    // 100× the rtol; each of the chain's points entering at δ = 0, where
    // `δ^{1.5}` is not smooth, keeps BDF's error from scaling with rtol).
    assert!(drift < 1e-7 * scale, "energy drift {drift:e} J of {scale} J");
    let s_coarse = simulate(&model, &[bar_table(e, elastic)], &y0, &grid(1.0, 1e-4), 1e-8, 1e-11, 1e-3);
    let e_coarse: Vec<f64> = s_coarse.iter().map(|x| x.energy.total()).collect();
    let drift_coarse = e_coarse.iter().map(|v| (v - e_coarse[0]).abs()).fold(0.0, f64::max);
    println!("bar, elastic at rtol 1e-8: |ΔE_total| max {drift_coarse:.3e} J ({:.1}× more than at 1e-10)", drift_coarse / drift);
    assert!(drift < drift_coarse / 5.0, "energy drift {drift:e} J at rtol 1e-10 vs {drift_coarse:e} J at 1e-8: not the integrator's");

    // Dissipative: restitution 0.5 at 1 m/s, friction on.
    let p = material(k, 1.5, 0.5, 1.0, 0.8, 0.6, 0.01);
    let (s, stats) = simulate_with_stats(&model, &[bar_table(e, p)], &y0, &grid(3.0, 1e-3), 1e-10, 1e-13, 1e-3);
    assert!(s.iter().all(|x| x.y.iter().all(|v| v.is_finite()) && x.energy.total().is_finite()), "NaN in the dissipative run");
    let energies: Vec<f64> = s.iter().map(|x| x.energy.total()).collect();
    let rise = largest_rise(&energies);
    let scale = s.iter().map(|x| x.energy.kinetic).fold(0.0, f64::max);
    let lost = energies[0] - energies.last().unwrap();
    let late = || s.iter().filter(|x| x.t >= 2.0);
    let rate = late().map(|x| x.y[1].abs()).fold(0.0, f64::max);
    let q_span = late().map(|x| x.y[0]).fold(f64::NEG_INFINITY, f64::max) - late().map(|x| x.y[0]).fold(f64::INFINITY, f64::min);
    println!(
        "bar, dissipative: energy lost {lost:.6} J of {scale:.6} J, largest rise {rise:.3e} J; over [2, 3] s max |q̇| {rate:.3e} rad/s, q span {q_span:.3e} rad; {} steps, {} rejected",
        stats.accepted_steps, stats.rejected_steps
    );
    // Hunt–Crossley damping and friction only remove energy: no rise beyond
    // the integrator's error, 1e-9 of the energy scale (10× the rtol).
    assert!(rise < 1e-9 * scale, "energy rose by {rise:e} J");
    assert!(lost > 0.5 * scale, "the bar should have lost most of its energy, lost {lost} J of {scale}");
    // At rest: the rocking mode decays at ≈ 8 1/s, so by 2 s the bounce
    // (1e-2 rad) is below e^{−16}; bounds 1e-8 rad/s and 1e-9 rad.
    assert!(rate < 1e-8 && q_span < 1e-9, "still moving: |q̇| {rate:e} rad/s, q span {q_span:e} rad");
}

/// A ridge: a box (half extents 0.1, 0.3, 0.1) pitched 45° about y, so its
/// top is an edge along y, the line `x = 0, z = 0`, between faces at 45°.
fn ridge(params: ContactParams) -> EnvObject {
    EnvObject {
        name: "ridge".into(),
        pose: pose_from_xyz_rpy([0.0, 0.0, -0.1 * std::f64::consts::SQRT_2], [0.0, std::f64::consts::FRAC_PI_4, 0.0]),
        shape: Shape::Box { half_extents: Vector3::new(0.1, 0.3, 0.1) },
        params,
    }
}

/// Vertical force `Σ w k δⁿ n̂_z` of a chain of balls of radius `rho` along
/// x over `[−c, c]` (`cells` midpoints, weight `cell/(2 rho)` each) whose
/// line is at height `z` over the ridge: the distance of a point `(x, z)` to
/// the ridge is `√(x² + z²)` (normal along it) where it projects onto the
/// edge (`|x| ≤ z`), else `(|x| + z)/√2` to a face (normal 45° up).
fn ridge_chain_force(z: f64, c: f64, cells: usize, rho: f64, k: f64, n: f64) -> f64 {
    let cell = 2.0 * c / cells as f64;
    (0..cells)
        .map(|j| {
            let x = -c + (j as f64 + 0.5) * cell;
            let (d, nz) = if x.abs() <= z { let d = x.hypot(z); (d, z / d) } else { ((x.abs() + z) / std::f64::consts::SQRT_2, std::f64::consts::FRAC_1_SQRT_2) };
            let delta = rho - d;
            if delta > 0.0 { cell / (2.0 * rho) * k * delta.powf(n) * nz } else { 0.0 }
        })
        .sum()
}

/// Static edge contacts by hand: on a vertical slider (held from rotating),
/// a capsule lying along x across the ridge (its side on the edge) and the
/// rolled box (its lowest edge along x, crossing the ridge's edge at right
/// angles), each centred over the ridge. Both ends of the capsule and all
/// corners of the box are clear of the ridge, so the chain of the capsule's
/// axis (radius r) or of the box's rounded lowest edge (radius
/// `r_b = ROUNDING × h`, core half length `hx − r_b`) carries the whole
/// weight. The rest height solves `ridge_chain_force(z) = m g` (bisection,
/// from the closed-form distance to the ridge and the documented point
/// layout: `⌈2c/(SAMPLE_SPACING ρ)⌉` cells).
#[test]
fn capsule_and_box_edge_rest_on_a_ridge_at_the_hand_computed_height() {
    let (m, k, n) = (0.42, 2.0e5, 1.5);
    let (r, len) = (0.025, 0.13);
    let h = Vector3::new(0.1, 0.03, 0.03);
    let rb = sinew_contact::ROUNDING * h.min();
    let iyy = m * (len * len / 12.0 + r * r / 4.0);
    let capsule = format!(r#"<collision><origin xyz="0 0 0" rpy="0 {} 0"/><geometry><capsule radius="{r}" length="{len}"/></geometry></collision>"#, std::f64::consts::FRAC_PI_2);
    let bar = format!(
        r#"<collision><origin xyz="0 0 0" rpy="{} 0 0"/><geometry><box size="{} {} {}"/></geometry></collision>"#,
        std::f64::consts::FRAC_PI_4,
        2.0 * h.x,
        2.0 * h.y,
        2.0 * h.z
    );
    let p = material(k, n, 0.5, 1.0, 0.8, 0.6, 0.01);
    let w = m * G;
    let cells = |c: f64, rho: f64| (2.0 * c / (sinew_contact::SAMPLE_SPACING * rho)).ceil() as usize;
    // (label, collision, chain half length, chain radius, height of the chain's line below the body origin)
    let cases = [
        ("capsule across the ridge", capsule, 0.5 * len, r, 0.0),
        ("box edge across the ridge", bar, h.x - rb, rb, std::f64::consts::SQRT_2 * (h.z - rb)),
    ];
    for (label, collision, c, rho, below) in cases {
        let model = carried_body("on_ridge", &[("prismatic", "0 0 1")], m, [0.5 * m * r * r, iyy, iyy], 0.0, &collision);
        let nc = cells(c, rho);
        let (mut lo, mut hi) = (0.0, rho);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if ridge_chain_force(mid, c, nc, rho, k, n) > w { lo = mid } else { hi = mid }
        }
        let z_rest = 0.5 * (lo + hi) + below;
        let y0 = state(&[below + rho + 2e-3], &[0.0]);
        let (s, stats) = simulate_with_stats(&model, &[ridge(p)], &y0, &grid(4.0, 1e-3), 1e-10, 1e-13, 1e-3);
        let late = || s.iter().filter(|x| x.t >= 3.0);
        let z_err = late().map(|x| (x.y[0] - z_rest).abs()).fold(0.0, f64::max);
        let last = s.last().unwrap();
        let energies: Vec<f64> = s.iter().map(|x| x.energy.total()).collect();
        let rise = largest_rise(&energies);
        let f: f64 = last.contacts.iter().map(|c| c.force.z).sum();
        println!(
            "{label}: rests at z − z_rest = {z_err:.3e} m over [3, 4] s (z_rest {z_rest:.12} m, {} points in contact); Σ F_z {f:.12} N (m g {w:.12}); \
             largest energy rise {rise:.3e} J; {} steps",
            last.contacts.len(),
            stats.accepted_steps
        );
        // Settled (heave decay ≈ (3/4) c g ≈ 7 1/s: e^{−21} of a mm by 3 s)
        // to the integrator's error; 1e-11 m as the sphere's rest height in
        // section 1.
        assert!(z_err < 1e-11, "{label}: rest height off by {z_err:e} m (hand-computed {z_rest})");
        assert!(last.contacts.iter().all(|c| c.weight < 1.0), "{label}: an end or a corner touched");
        assert!((f - w).abs() < 1e-7 * w, "{label}: Σ F_z {f} vs m g {w}");
        // Damped: energy never rises beyond the integrator's error.
        assert!(rise < 1e-11, "{label}: energy rose by {rise:e} J");
    }
}

/// A capsule lying across the table's edge, its centre of mass over the top
/// (a see-saw on a vertical slider and a pitch hinge): it rests with its −x
/// end on the top and its side on the edge, the case where the old vertex
/// points plus one deepest point were not conservative (they gained up to
/// 3.6× the drop energy elastic, and with friction kept rocking at up to
/// 1.35e-3 J of kinetic energy). Elastic and frictionless, total energy must
/// be conserved to the integrator's error, less at a tighter rtol; with
/// restitution 0.5, with and without friction, it must never rise and the
/// capsule must come to rest.
#[test]
fn capsule_end_on_top_and_side_on_edge_conserves_energy_and_comes_to_rest() {
    let (m, m_c, k, n, r, len) = (0.42, 0.01, 2.0e5, 1.5, 0.025, 0.2);
    let iyy = m * (len * len / 12.0 + r * r / 4.0);
    let collision = format!(r#"<collision><origin xyz="0 0 0" rpy="0 {} 0"/><geometry><capsule radius="{r}" length="{len}"/></geometry></collision>"#, std::f64::consts::FRAC_PI_2);
    let model = carried_body("seesaw", &[("prismatic", "0 0 1"), ("revolute", "0 1 0")], m, [0.5 * m * r * r, iyy, iyy], m_c, &collision);
    // Table top z = 0, edge x = 0.05: the centre (x = 0) and the −x end are over the top, the +x end 0.05 m beyond the edge.
    let table = |params: ContactParams| EnvObject {
        name: "table".into(),
        pose: pose_from_xyz_rpy([0.05 - 0.5, 0.0, -0.02], [0.0; 3]),
        shape: Shape::Box { half_extents: Vector3::new(0.5, 0.4, 0.02) },
        params,
    };
    let elastic = ContactParams { stiffness: k, exponent: n, dissipation: 0.0, static_friction: 0.0, dynamic_friction: 0.0, transition_velocity: 0.01 };
    // Dropped level from 2 mm: E_drop = (m + m_c) g 2 mm.
    let e_drop = (m + m_c) * G * 2e-3;
    let y0 = state(&[r + 2e-3, 0.0], &[0.0, 0.0]);
    let drift = |rtol: f64| {
        let s = simulate(&model, &[table(elastic)], &y0, &grid(1.0, 1e-4), rtol, rtol * 1e-3, 1e-3);
        let e0 = s[0].energy.total();
        let mixed = s.iter().filter(|x| x.contacts.iter().any(|c| c.point.x > 0.04) && x.contacts.iter().any(|c| c.point.x < -0.05)).count();
        (s.iter().map(|x| (x.energy.total() - e0).abs()).fold(0.0, f64::max), mixed)
    };
    let ((d8, mixed), (d10, _)) = (drift(1e-8), drift(1e-10));
    println!("see-saw, elastic: {mixed} samples on the top and the edge at once; |ΔE_total| max {d8:.3e} J at rtol 1e-8, {d10:.3e} J at 1e-10 (drop energy {e_drop:.3e} J)");
    assert!(mixed > 1000, "the run should spend time on the top and the edge at once ({mixed} samples)");
    // The integrator's error: 100× tighter rtol must shrink the drift (bound
    // 3×, measured 4.8×: the chain's points entering at δ = 0, where
    // `δ^{1.5}` is not smooth, keep BDF's error from scaling with rtol), and
    // at 1e-10 it must be below 1e-6 of the drop energy (the old detection
    // gained 3.6× the drop energy here).
    assert!(d10 < 1e-6 * e_drop && d10 < d8 / 3.0, "energy drift {d8:e} J (rtol 1e-8) → {d10:e} J (1e-10)");
    for (label, params) in [("restitution 0.5, friction", material(k, n, 0.5, 1.0, 0.8, 0.6, 0.01)), ("restitution 0.5, no friction", material(k, n, 0.5, 1.0, 0.0, 0.0, 0.01))] {
        let s = simulate(&model, &[table(params)], &y0, &grid(3.0, 1e-3), 1e-10, 1e-13, 1e-3);
        let energies: Vec<f64> = s.iter().map(|x| x.energy.total()).collect();
        let rise = largest_rise(&energies);
        let late = || s.iter().filter(|x| x.t >= 2.5);
        let ke_late = late().map(|x| x.energy.kinetic).fold(0.0, f64::max);
        println!("see-saw, {label}: largest energy rise {rise:.3e} J; max kinetic energy over [2.5, 3] s {ke_late:.3e} J");
        // Damping and friction only take energy: rise below 1e-9 of the drop energy.
        assert!(rise < 1e-9 * e_drop, "{label}: energy rose by {rise:e} J");
        // At rest (the old detection kept 1.35e-3 J rocking): 1e-9 of the drop energy.
        assert!(ke_late < 1e-9 * e_drop, "{label}: still moving, kinetic energy {ke_late:e} J");
    }
}
