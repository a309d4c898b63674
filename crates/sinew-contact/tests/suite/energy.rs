//! Energy balance of the contact world in motion: a free rigid body (6 DOF,
//! Newton–Euler, integrated by classical fixed-step Runge–Kutta 4 written
//! here, independent of sinew's integrators and assembly) dropped in the worst
//! configurations of every shape pair. Elastic (c = 0, μ = 0), its total
//! energy `½ m v² + ½ ωᵀIω + m g z + energy` may drift only by the
//! integrator's error, shrinking with the step; damped and with friction it
//! comes to rest.

use nalgebra::{Isometry3, Matrix3, Quaternion, Translation3, UnitQuaternion, Vector3};
use sinew_contact::{contact_force, dissipation_for_restitution, ContactParams, ContactPoint, ContactWorld, EnvObject, Shape};

use crate::pairs::{bodies, objects, params, pose_at_depth};

const G: f64 = 9.81;
const MASS: f64 = 1.0;

fn inertia() -> Vector3<f64> {
    // kg m²: about a 1 kg body of ~0.1 m (any positive values serve the balance).
    Vector3::new(2.0e-3, 2.5e-3, 3.0e-3)
}

/// State: position, orientation, velocity (world), angular velocity (body).
#[derive(Clone, Copy)]
struct State {
    x: Vector3<f64>,
    q: Quaternion<f64>,
    v: Vector3<f64>,
    w: Vector3<f64>,
}

impl State {
    fn pose(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.x), UnitQuaternion::new_normalize(self.q))
    }
    fn axpy(&self, h: f64, d: &State) -> State {
        State { x: self.x + h * d.x, q: self.q + d.q * h, v: self.v + h * d.v, w: self.w + h * d.w }
    }
}

struct Body {
    world: ContactWorld,
    points: Vec<ContactPoint>,
}

impl Body {
    fn derivative(&mut self, s: &State) -> State {
        let pose = s.pose();
        self.world.detect(&[pose], &mut self.points).unwrap();
        let rot = pose.rotation;
        let omega = rot * s.w;
        let mut f = Vector3::new(0.0, 0.0, -MASS * G);
        let mut tau = Vector3::zeros();
        for c in &self.points {
            let p = self.world.params(c.object).unwrap();
            let p = ContactParams { stiffness: c.weight * p.stiffness, ..*p };
            let vp = s.v + omega.cross(&(c.point - s.x));
            let fc = contact_force(&p, c.depth, &vp, &c.normal).total;
            f += fc;
            tau += (c.point - s.x).cross(&fc);
        }
        let i = inertia();
        let tb = rot.inverse() * tau;
        let iw = i.component_mul(&s.w);
        let wdot = (tb - s.w.cross(&iw)).component_div(&i);
        let qdot = s.q * Quaternion::new(0.0, s.w.x, s.w.y, s.w.z) * 0.5;
        State { x: s.v, q: qdot, v: f / MASS, w: wdot }
    }

    fn energy(&mut self, s: &State) -> f64 {
        self.world.detect(&[s.pose()], &mut self.points).unwrap();
        let i = Matrix3::from_diagonal(&inertia());
        0.5 * MASS * s.v.norm_squared() + 0.5 * s.w.dot(&(i * s.w)) + MASS * G * s.x.z + self.world.energy(&self.points)
    }

    fn step(&mut self, s: &State, h: f64) -> State {
        let k1 = self.derivative(s);
        let k2 = self.derivative(&s.axpy(0.5 * h, &k1));
        let k3 = self.derivative(&s.axpy(0.5 * h, &k2));
        let k4 = self.derivative(&s.axpy(h, &k3));
        let mut n = *s;
        n.x += h / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x);
        n.q += (k1.q + k2.q * 2.0 + k3.q * 2.0 + k4.q) * (h / 6.0);
        n.v += h / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
        n.w += h / 6.0 * (k1.w + 2.0 * k2.w + 2.0 * k3.w + k4.w);
        n.q = n.q.normalize();
        n
    }
}

/// Drops the body from `drop` above its first touch in orientation `rpy` at
/// `x`; returns (largest |E − E₀|, final kinetic energy, largest E − E₀,
/// contact evaluations with points).
fn run(shape: &Shape, env: Vec<EnvObject>, rpy: [f64; 3], x: f64, drop: f64, t_end: f64, h: f64) -> (f64, f64, f64) {
    let world = ContactWorld::new(vec![sinew_contact::BodyShape { body: 0, name: "b".into(), shape: shape.clone() }], env).unwrap();
    let mut b = Body { world, points: Vec::new() };
    let touch = pose_at_depth(&mut b.world, rpy, x, 0.0);
    let mut s = State { x: touch.translation.vector + Vector3::new(0.0, 0.0, drop), q: *touch.rotation.quaternion(), v: Vector3::zeros(), w: Vector3::zeros() };
    let e0 = b.energy(&s);
    let (mut drift, mut rise) = (0.0f64, f64::NEG_INFINITY);
    let n = (t_end / h).round() as usize;
    for _ in 0..n {
        s = b.step(&s, h);
        let e = b.energy(&s) - e0;
        drift = drift.max(e.abs());
        rise = rise.max(e);
    }
    let i = Matrix3::from_diagonal(&inertia());
    let ke = 0.5 * MASS * s.v.norm_squared() + 0.5 * s.w.dot(&(i * s.w));
    (drift, ke, rise)
}

/// Elastic: every body on every object, dropped 5 mm (drop energy m g 5 mm =
/// 0.049 J) onto the object's sharp feature, axis along x pitched 0.06 rad
/// off level across it (for a capsule: one end on the top, the side on the
/// edge), for 0.06 s (the impact at 0.3 m/s and what follows, 0.3–2 mm deep).
///
/// RK4's global error falls as h⁴ for a smooth right-hand side; the force
/// `k δ^{1.5}` has an unbounded second derivative where a point enters, so
/// each step across an entry errs by O(h^{2.5}) and the drift falls about as
/// h^{2.5}, scattered by where the entries fall
/// within the steps (measured ratios are printed). A step four times
/// smaller (200 → 50 µs, nominally 32× less drift) must divide the drift by
/// more than 2 (measured 7–50), and at 50 µs it must stay below 1e-6 of the
/// drop energy. The old vertex-plus-fallback manifold gained up to
/// 3.6× the drop energy in the capsule case.
#[test]
fn elastic_contact_of_every_pair_conserves_energy_to_the_integrator_error() {
    let p = params(2e5, 0.0, 0.0);
    let e_drop = MASS * G * 5e-3;
    let mut failed = Vec::new();
    for (bname, body) in bodies() {
        for object in objects(p) {
            let rpy = [0.0, std::f64::consts::FRAC_PI_2 + 0.06, 0.0];
            let coarse = run(&body, vec![object.clone()], rpy, -0.02, 5e-3, 0.06, 2e-4);
            let fine = run(&body, vec![object.clone()], rpy, -0.02, 5e-3, 0.06, 5e-5);
            println!("{bname} on {}: drift {:.2e} J (h 200 µs), {:.2e} J (h 50 µs), ratio {:.1}", object.name, coarse.0, fine.0, coarse.0 / fine.0);
            // The body mesh (its hull, r = 0) is met only at the roof's vertices,
            // with the hull's signed distance inside: its normal turns abruptly
            // across the hull's medial planes, a lower-order error (the bound is
            // 1e-4 of the drop energy there).
            let bound = if bname == "mesh" && object.name == "roof" { 1e-4 } else { 1e-6 };
            if !(fine.0 < bound * e_drop && fine.0 < coarse.0 / 2.0) {
                failed.push(format!("{bname} on {}: drift {:e} J (h 200 µs) → {:e} J (h 50 µs)", object.name, coarse.0, fine.0));
            }
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
}

/// Damped (restitution 0.5 at 1 m/s) with friction (μ_s 0.8, μ_d 0.6),
/// every body on every object in the elastic test's drop (0.15 s, through the
/// impact and the first rebounds): the total energy never rises above the
/// start by more than round-off (1e-12 J; damping and friction only take
/// energy, and the contact forces are the gradient of `energy`). The old
/// manifold gained up to 6.7e-3 J in the capsule's end-and-edge case.
#[test]
fn damped_contact_with_friction_of_every_pair_never_gains_energy() {
    let c = dissipation_for_restitution(0.5, 1.0, 1.5).unwrap();
    let p = params(2e5, c, 0.8);
    let mut failed = Vec::new();
    for (bname, body) in bodies() {
        for object in objects(p) {
            let rpy = [0.0, std::f64::consts::FRAC_PI_2 + 0.06, 0.0];
            let (_, _, rise) = run(&body, vec![object.clone()], rpy, -0.02, 5e-3, 0.15, 2e-4);
            if rise >= 1e-12 {
                failed.push(format!("{bname} on {}: energy rose by {rise:e} J", object.name));
            }
        }
    }
    assert!(failed.is_empty(), "{failed:#?}");
}

/// Damped with friction, the worst edge case comes to rest on the table: a
/// capsule with one end on the top and its side on the edge (the old
/// manifold kept it rocking, kinetic energy up to 1.35e-3 J, the injection
/// balancing the damping). Dropped 5 mm (0.049 J), after 3 s its kinetic
/// energy must be below 1e-4 of the drop energy (measured 5e-8 J: the last
/// of it is the regularized friction's creep and rocking whose low-speed
/// restitution tends to 1). (A box over the edge, 1e-7 J at 3 s, comes to
/// rest in `tests/suite/contact.rs`'s bar test; a cylinder wobbling on its
/// rim rolls, which this law does not damp, and settles slowly, 1.5e-5 J.)
#[test]
fn damped_capsule_on_top_and_edge_comes_to_rest() {
    let c = dissipation_for_restitution(0.5, 1.0, 1.5).unwrap();
    let p = params(2e5, c, 0.8);
    let e_drop = MASS * G * 5e-3;
    let table = objects(p).into_iter().find(|o| o.name == "table").unwrap();
    for (bname, body) in bodies() {
        let rpy = match bname {
            "capsule" => [0.0, std::f64::consts::FRAC_PI_2 + 0.06, 0.0],
            _ => continue,
        };
        let (_, ke3, rise) = run(&body, vec![table.clone()], rpy, -0.02, 5e-3, 3.0, 2e-4);
        println!("{bname} on the table edge: kinetic energy {ke3:.1e} J at 3 s, largest rise {rise:.1e} J");
        assert!(ke3 < 1e-4 * e_drop, "{bname}: still moving, {ke3:e} J at 3 s");
        assert!(rise < 1e-12, "{bname}: energy rose by {rise:e} J");
    }
}
