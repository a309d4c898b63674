//! Compliant contact laws: Hunt–Crossley normal force, Hollars regularized
//! Coulomb friction, compliant joint stops, and the restitution ↔ dissipation
//! map of the Hunt–Crossley law.
//!
//! All functions here are pure: they read a parameter struct and the
//! kinematic state and return a force. They assume validated parameters
//! ([`ContactParams::validate`], [`LimitParams::validate`]); they never panic,
//! and non-finite inputs propagate as NaN rather than aborting.

use nalgebra::Vector3;

use crate::error::{non_negative, positive, ContactError};

/// Default Hunt–Crossley stiffness `k` [N/m^1.5] (MODELLING CHOICE).
///
/// Hertz: `k = (4/3) E* √R` (Johnson, *Contact Mechanics*, 1985, eq. 4.22;
/// the same `k` as Simbody's `HuntCrossleyForce`). With a soft-tissue
/// effective modulus `E* ≈ 0.87 MPa` over a bony prominence of radius
/// `R ≈ 3 cm` (olecranon, heel), `k ≈ 2e5 N/m^1.5`; a 700 N load on one
/// such contact then compresses it by `(700/2e5)^(2/3) ≈ 23 mm`, a 20 N
/// forearm by `≈ 2.2 mm`.
pub const DEFAULT_STIFFNESS: f64 = 2.0e5;
/// Default exponent `n` (Hertz sphere/plane contact: 3/2).
pub const DEFAULT_EXPONENT: f64 = 1.5;
/// Default coefficient of restitution at [`DEFAULT_IMPACT_SPEED`]
/// (MODELLING CHOICE: soft tissue over bone is strongly dissipative).
pub const DEFAULT_RESTITUTION: f64 = 0.5;
/// Default reference impact speed [m/s] for the restitution.
pub const DEFAULT_IMPACT_SPEED: f64 = 1.0;
/// Hunt–Crossley dissipation [s/m] that gives [`DEFAULT_RESTITUTION`] at
/// [`DEFAULT_IMPACT_SPEED`] with [`DEFAULT_EXPONENT`]; equal to
/// `dissipation_for_restitution(0.5, 1.0, 1.5)` (checked by a unit test).
pub const DEFAULT_DISSIPATION: f64 = 0.955_167_022_148_5;
/// Default static friction coefficient μ_s (skin on dry hard surfaces
/// spans ≈ 0.4–1.0: Derler & Gerhardt 2012, *Tribol. Lett.* 45:1–27;
/// MODELLING CHOICE within that range).
pub const DEFAULT_STATIC_FRICTION: f64 = 0.8;
/// Default dynamic friction coefficient μ_d (MODELLING CHOICE, μ_d < μ_s).
pub const DEFAULT_DYNAMIC_FRICTION: f64 = 0.6;
/// Default friction transition velocity v_t [m/s]: the default of Simbody's
/// `HuntCrossleyForce` and OpenSim's `HuntCrossleyForce.transition_velocity`
/// (both 0.01 m/s). It bounds the creep speed of a load held by friction.
pub const DEFAULT_TRANSITION_VELOCITY: f64 = 0.01;

/// Contact material of an environment object (SI units).
///
/// | field | unit | default | bounds |
/// |---|---|---|---|
/// | `stiffness` k | N/m^n | 2e5 | (0, ∞) |
/// | `exponent` n | – | 1.5 | [1, ∞) |
/// | `dissipation` c | s/m | 0.9552 (e = 0.5 at 1 m/s) | [0, ∞) |
/// | `static_friction` μ_s | – | 0.8 | [0, ∞) |
/// | `dynamic_friction` μ_d | – | 0.6 | [0, μ_s] |
/// | `transition_velocity` v_t | m/s | 0.01 | (0, ∞) |
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactParams {
    /// Stiffness k [N/m^n] of `F = k δ^n (1 + 3/2 c δ̇)`.
    pub stiffness: f64,
    /// Exponent n (1.5 = Hertz sphere on plane).
    pub exponent: f64,
    /// Hunt–Crossley dissipation c [s/m].
    pub dissipation: f64,
    /// Static friction coefficient μ_s (peak, reached at slip speed v_t).
    pub static_friction: f64,
    /// Dynamic friction coefficient μ_d (approached at slip speeds ≫ v_t).
    pub dynamic_friction: f64,
    /// Transition velocity v_t [m/s] of the regularized friction law.
    pub transition_velocity: f64,
}

impl Default for ContactParams {
    fn default() -> Self {
        ContactParams {
            stiffness: DEFAULT_STIFFNESS,
            exponent: DEFAULT_EXPONENT,
            dissipation: DEFAULT_DISSIPATION,
            static_friction: DEFAULT_STATIC_FRICTION,
            dynamic_friction: DEFAULT_DYNAMIC_FRICTION,
            transition_velocity: DEFAULT_TRANSITION_VELOCITY,
        }
    }
}

impl ContactParams {
    /// Checks every bound of the table above; `context` names the owner in
    /// the error (e.g. `environment object "table"`). Fields are reported as
    /// `contact.<name>`.
    pub fn validate(&self, context: &str) -> Result<(), ContactError> {
        positive(context, "contact.stiffness", self.stiffness)?;
        exponent_ok(context, "contact.exponent", self.exponent)?;
        non_negative(context, "contact.dissipation", self.dissipation)?;
        non_negative(context, "contact.static_friction", self.static_friction)?;
        non_negative(context, "contact.dynamic_friction", self.dynamic_friction)?;
        if self.dynamic_friction > self.static_friction {
            return Err(ContactError::invalid(
                context,
                "contact.dynamic_friction",
                format!("<= static_friction ({})", self.static_friction),
                self.dynamic_friction,
            ));
        }
        positive(context, "contact.transition_velocity", self.transition_velocity)?;
        Ok(())
    }
}

pub(crate) fn exponent_ok(ctx: &str, field: &str, n: f64) -> Result<(), ContactError> {
    if n.is_finite() && n >= 1.0 {
        Ok(())
    } else {
        Err(ContactError::invalid(ctx, field, "a finite number >= 1", n))
    }
}

/// Contact force on the body at the contact point (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactForce {
    /// Normal force magnitude F_n ≥ 0 [N], along the contact normal.
    pub normal: f64,
    /// Friction force [N], tangent to the surface, opposite the slip.
    pub friction: Vector3<f64>,
    /// `normal · n̂ + friction` [N].
    pub total: Vector3<f64>,
}

/// Hunt–Crossley normal force magnitude `F_n = max(0, k δ^n (1 + 3/2 c δ̇))`
/// for depth `δ` [m] and penetration rate `δ̇` [m/s] (positive while
/// penetrating). Zero for `δ <= 0`.
///
/// Hunt & Crossley, "Coefficient of restitution interpreted as damping in
/// vibroimpact", *J. Appl. Mech.* 42:440–445 (1975); exactly the form
/// `f = k x^n (1 + 3/2 c v)` of Simbody's `HuntCrossleyForce`
/// (`Simbody/include/simbody/internal/HuntCrossleyForce.h`, which uses
/// n = 3/2 and `k = (4/3) √R E`) that OpenSim's `HuntCrossleyForce` wraps.
/// The clamp at zero forbids adhesion (the damping term would otherwise pull
/// during fast rebound).
pub fn normal_force(p: &ContactParams, depth: f64, depth_rate: f64) -> f64 {
    hunt_crossley(p.stiffness, p.exponent, p.dissipation, depth, depth_rate)
}

#[inline]
fn hunt_crossley(k: f64, n: f64, c: f64, depth: f64, rate: f64) -> f64 {
    if depth > 0.0 {
        let f = k * depth.powf(n) * (1.0 + 1.5 * c * rate);
        if f > 0.0 { f } else { 0.0 }
    } else if depth.is_nan() {
        f64::NAN
    } else {
        0.0
    }
}

/// Friction coefficient μ(v_s) of the Hollars regularized Coulomb law, as a
/// function of slip speed `v_s >= 0` [m/s] (Simbody `HuntCrossleyForce.h`,
/// model by Michael Hollars; no viscous term here):
///
/// ```text
/// s = v_s / v_t
/// μ(s) = min(s, 1) · ( μ_d + 2 (μ_s − μ_d) / (1 + s²) )
/// ```
///
/// It rises linearly from 0 (slope `(2 μ_s − μ_d)/v_t`), monotonically, to
/// its peak μ_s at `s = 1`, then falls towards μ_d (`μ(10 v_t)` exceeds μ_d
/// by `2(μ_s − μ_d)/101`).
///
/// **Creep bound.** A load held by friction needs μ(s) = F_t/F_n. If
/// `F_t/F_n < μ_s` (e.g. a block on a slope with `tan θ < μ_s`), the only
/// stable solution lies on the rising branch `s < 1` (where dμ/ds > 0), so
/// the steady creep speed is below v_t; for `F_t/F_n ≪ μ_s` it is
/// `≈ v_t (F_t/F_n)/(2 μ_s − μ_d)`. There is no true stiction: any
/// tangential load causes some creep (Simbody's documentation says the same).
pub fn friction_coefficient(p: &ContactParams, slip_speed: f64) -> f64 {
    let s = slip_speed / p.transition_velocity;
    s.min(1.0) * mu_shape(p, s)
}

/// `μ_d + 2(μ_s − μ_d)/(1 + s²)`.
#[inline]
fn mu_shape(p: &ContactParams, s: f64) -> f64 {
    p.dynamic_friction + 2.0 * (p.static_friction - p.dynamic_friction) / (1.0 + s * s)
}

/// Force on the body at the contact point, world frame [N].
///
/// * `depth` δ [m] (≤ 0 gives zero force),
/// * `velocity`: velocity of the body's contact point relative to the
///   (static) environment [m/s],
/// * `normal` n̂: unit normal, the direction the environment pushes the body.
///
/// Normal: `δ̇ = −v·n̂`, `F_n = max(0, k δ^n (1 + 3/2 c δ̇))`
/// ([`normal_force`], Hunt & Crossley 1975 as in Simbody/OpenSim).
///
/// Friction: slip `v_t = v − (v·n̂) n̂`, `v_s = |v_t|`,
/// `F_f = −F_n μ(v_s) v_t / v_s` with μ from [`friction_coefficient`]
/// (Hollars, Simbody). It is evaluated as
/// `−F_n (μ(s)/s) v_t / v_t_trans`, which is smooth through `v_s = 0`
/// (`μ(s)/s → 2μ_s − μ_d`), so there is no division by zero.
pub fn contact_force(
    p: &ContactParams,
    depth: f64,
    velocity: &Vector3<f64>,
    normal: &Vector3<f64>,
) -> ContactForce {
    let vn = velocity.dot(normal);
    let fn_ = normal_force(p, depth, -vn);
    let vt = velocity - normal * vn;
    let s = vt.norm() / p.transition_velocity;
    // μ(s)/s, finite at s = 0.
    let mu_over_s = if s < 1.0 { mu_shape(p, s) } else { mu_shape(p, s) / s };
    let friction = vt * (-fn_ * mu_over_s / p.transition_velocity);
    ContactForce {
        normal: fn_,
        friction,
        total: normal * fn_ + friction,
    }
}

/// Compliant joint stop (SI: rad and N·m for a revolute coordinate, m and N
/// for a prismatic one).
///
/// | field | unit | bounds |
/// |---|---|---|
/// | `stiffness` k | N·m/rad^n (or N/m^n) | (0, ∞) |
/// | `exponent` n | – | [1, ∞) |
/// | `dissipation` c | s/rad (or s/m) | [0, ∞) |
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitParams {
    /// Stiffness k of `τ = k δ^n (1 + 3/2 c δ̇)`.
    pub stiffness: f64,
    /// Exponent n.
    pub exponent: f64,
    /// Hunt–Crossley dissipation c [s/rad]; [`dissipation_for_restitution`]
    /// applies unchanged with the impact speed in rad/s.
    pub dissipation: f64,
}

impl LimitParams {
    /// Checks the bounds in the table above.
    pub fn validate(&self, context: &str) -> Result<(), ContactError> {
        positive(context, "limit.stiffness", self.stiffness)?;
        exponent_ok(context, "limit.exponent", self.exponent)?;
        non_negative(context, "limit.dissipation", self.dissipation)
    }
}

/// Generalized force of a compliant joint stop for coordinate `q` with rate
/// `qd`, range `[lower, upper]`: zero inside, Hunt–Crossley outside,
/// restoring only (never pulls the coordinate out of the range):
///
/// ```text
/// q > upper:  δ = q − upper,  δ̇ =  q̇,  τ = −max(0, k δ^n (1 + 3/2 c δ̇))
/// q < lower:  δ = lower − q,  δ̇ = −q̇,  τ = +max(0, k δ^n (1 + 3/2 c δ̇))
/// ```
///
/// Same law as [`normal_force`] (Hunt & Crossley 1975) applied to the joint
/// coordinate. Undamped, a rotor of inertia I reaching the stop at speed ω
/// penetrates to `δ_max = ((n+1) I ω² / (2k))^{1/(n+1)}` (energy
/// `½ I ω² = k δ^{n+1}/(n+1)`). If `lower > upper` the result is
/// meaningless; validate ranges where they are read.
pub fn limit_force(p: &LimitParams, q: f64, qd: f64, lower: f64, upper: f64) -> f64 {
    if q > upper {
        -hunt_crossley(p.stiffness, p.exponent, p.dissipation, q - upper, qd)
    } else if q < lower {
        hunt_crossley(p.stiffness, p.exponent, p.dissipation, lower - q, -qd)
    } else if q.is_nan() {
        f64::NAN
    } else {
        0.0
    }
}

/// Dimensionless time step of the impact integration.
const IMPACT_STEP: f64 = 5.0e-4;
/// Step budget of one impact integration (dimensionless time 1e4).
const IMPACT_MAX_STEPS: usize = 20_000_000;

/// Right-hand side of the dimensionless impact `x'' = −((n+1)/2) x^n (1 + 3/2 β x')⁺`.
#[inline]
fn impact_rhs(x: f64, v: f64, n: f64, beta: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    let g = 1.0 + 1.5 * beta * v;
    if g <= 0.0 {
        0.0
    } else {
        -0.5 * (n + 1.0) * x.powf(n) * g
    }
}

#[inline]
fn rk4(x: f64, v: f64, h: f64, n: f64, beta: f64) -> (f64, f64) {
    let a1 = impact_rhs(x, v, n, beta);
    let (x2, v2) = (x + 0.5 * h * v, v + 0.5 * h * a1);
    let a2 = impact_rhs(x2, v2, n, beta);
    let (x3, v3) = (x + 0.5 * h * v2, v + 0.5 * h * a2);
    let a3 = impact_rhs(x3, v3, n, beta);
    let (x4, v4) = (x + h * v3, v + h * a3);
    let a4 = impact_rhs(x4, v4, n, beta);
    (
        x + h / 6.0 * (v + 2.0 * v2 + 2.0 * v3 + v4),
        v + h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4),
    )
}

/// Restitution of the dimensionless impact with `β = c v`; NaN if the
/// integration budget runs out.
fn restitution_dimensionless(beta: f64, n: f64) -> f64 {
    if beta == 0.0 {
        return 1.0;
    }
    let (mut x, mut v) = (0.0_f64, 1.0_f64);
    for _ in 0..IMPACT_MAX_STEPS {
        let (x1, v1) = rk4(x, v, IMPACT_STEP, n, beta);
        if x1 <= 0.0 && v1 < 0.0 {
            // Exit within this step: find the sub-step h* with x(h*) = 0 by
            // secant iterations on RK4 partial steps, then read v(h*).
            let (mut ha, mut xa) = (0.0, x);
            let (mut hb, mut xb) = (IMPACT_STEP, x1);
            let mut vb = v1;
            for _ in 0..40 {
                if (xb - xa).abs() < 1e-300 {
                    break;
                }
                let h = (hb - xb * (hb - ha) / (xb - xa)).clamp(0.0, IMPACT_STEP);
                let (xh, vh) = rk4(x, v, h, n, beta);
                ha = hb;
                xa = xb;
                hb = h;
                xb = xh;
                vb = vh;
                if xh.abs() < 1e-15 {
                    break;
                }
            }
            return -vb;
        }
        x = x1;
        v = v1;
    }
    f64::NAN
}

/// Coefficient of restitution `e = v_out / v_in` of a Hunt–Crossley impact
/// with dissipation `c` [s/m] at normal impact speed `v` [m/s] and exponent
/// `n`, computed by integrating the dimensionless impact (see
/// [`dissipation_for_restitution`] for why only `c·v` and `n` matter).
///
/// Small-damping limit: `e = 1 − c v + O((c v)²)`, whatever n.
///
/// Returns NaN for invalid input (`c < 0`, `v < 0`, `n < 1`, non-finite).
pub fn restitution_for_dissipation(c: f64, impact_speed: f64, exponent: f64) -> f64 {
    let beta = c * impact_speed;
    if !(c >= 0.0 && impact_speed >= 0.0 && beta.is_finite() && exponent.is_finite() && exponent >= 1.0) {
        return f64::NAN;
    }
    restitution_dimensionless(beta, exponent)
}

/// The Hunt–Crossley dissipation c [s/m] that gives coefficient of
/// restitution `e` (0 < e ≤ 1) for an impact at normal speed `v` [m/s].
///
/// **Why only c·v matters.** A mass m meets the surface at speed v:
/// `m δ̈ = −k δ^n (1 + 3/2 c δ̇)⁺`, `δ(0) = 0`, `δ̇(0) = v`. Scale depth by the
/// undamped maximum `X = ((n+1) m v² / (2k))^{1/(n+1)}` (from
/// `½ m v² = k X^{n+1}/(n+1)`) and time by `T = X / v`; with `x = δ/X`,
/// `τ = t/T`:
///
/// ```text
/// x'' = −((n+1)/2) x^n (1 + 3/2 β x')⁺,   x(0) = 0, x'(0) = 1,   β = c v
/// ```
///
/// m and k are gone: `e = −x'(τ_exit)` depends on β and n only, so a c fitted
/// at one speed holds for every mass and stiffness (but e still falls with
/// impact speed, as Hunt & Crossley intended).
///
/// **Small-damping limit.** To first order in c, the energy lost is
/// `ΔE = ∫ (3/2) c k δ^n δ̇² dt` along the undamped path, where
/// `δ̇² = v² − 2k δ^{n+1}/((n+1)m)`. Both half-cycles give the same integral;
/// substituting `u = δ^{n+1}` gives `ΔE = c m v³` for every n. Hence
/// `e² = 1 − 2 c v + O(c²)`, i.e. `e = 1 − c v + O((c v)²)` (the coefficient
/// of c v is exactly −1, which is why the law carries the 3/2; Hunt &
/// Crossley 1975; Simbody's doc: "e = (1 − cv) for (small) impact velocity").
///
/// **Method.** The dimensionless impact is integrated with fixed-step RK4
/// (Δτ = 5e-4, exit located by secant iteration on partial steps), and β is
/// found by bisection (e decreases monotonically with β) to a relative
/// tolerance of 1e-12; then `c = β / v`.
///
/// Errors: `e` outside (0, 1], `impact_speed` not finite and > 0,
/// `exponent` not finite and ≥ 1, or e so small that no β ≤ 1e4 reaches it.
pub fn dissipation_for_restitution(e: f64, impact_speed: f64, exponent: f64) -> Result<f64, ContactError> {
    const CTX: &str = "dissipation_for_restitution";
    if !(e > 0.0 && e <= 1.0) {
        return Err(ContactError::invalid(CTX, "restitution", "a number in (0, 1]", e));
    }
    positive(CTX, "impact_speed", impact_speed)?;
    exponent_ok(CTX, "exponent", exponent)?;
    if e == 1.0 {
        return Ok(0.0);
    }
    const MAX_BETA: f64 = 1.0e4;
    // Bracket: e(lo) > target >= e(hi).
    let mut lo = 0.0;
    let mut hi = (1.0 - e).max(1e-6);
    loop {
        let eh = restitution_dimensionless(hi, exponent);
        if eh.is_nan() || hi > MAX_BETA {
            return Err(ContactError::NoDissipation {
                restitution: e,
                exponent,
                max_cv: hi,
                reached: eh,
            });
        }
        if eh <= e {
            break;
        }
        lo = hi;
        hi *= 2.0;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if restitution_dimensionless(mid, exponent) > e {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-12 * hi {
            break;
        }
    }
    Ok(0.5 * (lo + hi) / impact_speed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_dissipation_constant_matches_solver() {
        let c = dissipation_for_restitution(DEFAULT_RESTITUTION, DEFAULT_IMPACT_SPEED, DEFAULT_EXPONENT).unwrap();
        assert!((c - DEFAULT_DISSIPATION).abs() < 1e-9 * c, "solver gives {c:.13}");
        ContactParams::default().validate("default").unwrap();
    }

    #[test]
    fn friction_coefficient_shape() {
        let p = ContactParams::default();
        let vt = p.transition_velocity;
        assert_eq!(friction_coefficient(&p, 0.0), 0.0);
        assert!((friction_coefficient(&p, vt) - p.static_friction).abs() < 1e-15);
        // Rising branch is monotone and below μ_s, falling branch tends to μ_d.
        let mut last = 0.0;
        for i in 1..100 {
            let m = friction_coefficient(&p, vt * i as f64 / 100.0);
            assert!(m > last && m < p.static_friction);
            last = m;
        }
        assert!((friction_coefficient(&p, 1e4 * vt) - p.dynamic_friction).abs() < 1e-8);
    }
}
