//! The Hill-type musculotendon actuator: eq. 1.3 of the paper with pennation
//! (ERRATA: `cos α` multiplies the whole fiber-force bracket),
//!
//! `M_m d²(l_m cos α)/dt² = F_t - [F_act + F_pe + B_m l̇_m] cos α`,
//! `F_act = a F_o f_l(l_m/l_o) f_v(l̇_m/(v_max l_o))`, `F_pe = F_o f_pe(l_m/l_o)`,
//!
//! coupled with activation (eq. 1.1) and the tendon (eq. 1.2, integrated in closed form,
//! see [`crate::tendon`]).
//!
//! **State** per muscle: `[a, x, ẋ]`, with `x = l_m cos α` the fiber length projected
//! on the tendon line \[m\] and `ẋ` its rate \[m/s\]. The fiber keeps constant thickness,
//! `l_m sin α = l_o sin α_o = h`, so `l_m = √(x² + h²)`, `cos α = x/l_m`,
//! `l̇_m = x ẋ / l_m`, and the tendon length is `l_t = l_mt - x`. (The paper's state
//! `(F_t, l̇_m)` is replaced by `(x, ẋ)` because the tendon is integrated in closed form.)
//!
//! **Power balance.** With `U_t(l_t)` the tendon energy and `U_pe(l_m) = F_o l_o E(l_m/l_o)`
//! the passive fiber energy, `dU_t/dl_t = F_t`, `dU_pe/dl_m = F_pe` and
//! `d l_m/dt = cos α ẋ`, so along solutions of eq. 1.3
//! `d/dt(½ M_m ẋ² + U_t + U_pe) = F_t l̇_mt - (F_act + B_m l̇_m) l̇_m`;
//! with `a = 0` and `B_m = 0` the actuator is conservative and the only power is the
//! skeleton's, `F_t l̇_mt`.

use serde::{Deserialize, Serialize};

use crate::activation::Activation;
use crate::curves::{
    ActiveForceLength, ForceVelocity, PassiveForceLength, ThelenActiveForceLength,
    ThelenForceVelocity, ThelenPassiveForceLength,
};
use crate::error::{MuscleError, finite, non_negative, positive};
use crate::tendon::{Tendon, TendonConstants};

/// Density of mammalian skeletal muscle \[kg/m³\] (Méndez & Keys 1960, 1.0597 g/cm³;
/// Ward & Lieber 2005 report 1.112 g/cm³ for fixed tissue).
pub const MUSCLE_DENSITY: f64 = 1060.0;

/// A commonly used specific tension of skeletal muscle \[Pa\] (0.3 MPa; published values
/// span roughly 0.2 to 0.6 MPa, so treat the resulting mass as an estimate).
pub const DEFAULT_SPECIFIC_TENSION: f64 = 0.3e6;

/// Fiber mass estimate `M_m = ρ V = ρ (F_o/σ) l_o` \[kg\]: the physiological cross-section
/// `PCSA = F_o/σ` \[m²\] times the optimal fiber length gives the fiber volume
/// (PCSA = V/l_o by definition, Sacks & Roy 1982). `f_o` \[N\], `l_o` \[m\],
/// `specific_tension` σ \[Pa\] (e.g. [`DEFAULT_SPECIFIC_TENSION`]), `density` ρ \[kg/m³\]
/// (e.g. [`MUSCLE_DENSITY`]).
pub fn mass_from_pcsa(
    f_o: f64,
    l_o: f64,
    specific_tension: f64,
    density: f64,
) -> Result<f64, MuscleError> {
    positive("max_isometric_force", f_o)?;
    positive("optimal_fiber_length", l_o)?;
    positive("specific_tension", specific_tension)?;
    positive("density", density)?;
    Ok(density * f_o / specific_tension * l_o)
}

/// Parameters of one musculotendon actuator (eqs. 1.1 to 1.3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Musculotendon {
    /// Maximum isometric fiber force `F_o` \[N\] (section 1, `F_act = a F_o f_l f_v`).
    pub max_isometric_force: f64,
    /// Optimal fiber length `l_o` \[m\] (section 1, `l~_m = l_m/l_o`).
    pub optimal_fiber_length: f64,
    /// Pennation angle at optimal fiber length `α_o` \[rad\], in `[0, π/2)` (eq. 1.3;
    /// thickness `h = l_o sin α_o` held constant).
    pub pennation_at_optimal: f64,
    /// Maximum contraction velocity `v_max` \[optimal lengths per second, 1/s\]
    /// (velocity scale `v_max l_o` of `f_v`).
    pub max_contraction_velocity: f64,
    /// Moving mass `M_m` \[kg\] of eq. 1.3 (see [`mass_from_pcsa`]).
    pub mass: f64,
    /// Fiber viscous damping `B_m` \[N s/m\] of eq. 1.3.
    pub damping: f64,
    /// Series elastic tendon (eq. 1.2).
    pub tendon: Tendon,
    /// Activation dynamics (eq. 1.1).
    pub activation: Activation,
    /// Active force-length curve `f_l` \[-\] (section 1).
    pub active_fl: ActiveForceLength,
    /// Passive force-length curve `f_pe = F_pe/F_o` \[-\] (section 1).
    pub passive_fl: PassiveForceLength,
    /// Force-velocity curve `f_v` \[-\] (section 1).
    pub fv: ForceVelocity,
}

/// Everything computed on the way to the state derivative, all SI.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct MuscleOutputs {
    /// The activation the forces use \[-\], always in its admissible range: sinew's own
    /// muscles `â = clamp(a, 0, 1)` of the activation state `a` (eq. 1.1 keeps the exact
    /// `a` in `[0, 1]`; an integrator's error can carry it a round-off outside);
    /// Thelen and Millard `clamp(a, a_min, 1)` as OpenSim's `getActivation`; DeGroote
    /// the state as given (OpenSim does not clamp it).
    pub activation: f64,
    /// Tendon force `F_t` \[N\] (eq. 1.2); the force the actuator applies to the skeleton.
    pub tendon_force: f64,
    /// Tendon length `l_t = l_mt - x` \[m\].
    pub tendon_length: f64,
    /// Tendon strain `(l_t - l_ts)/l_ts` \[-\].
    pub tendon_strain: f64,
    /// Fiber length `l_m = √(x² + h²)` \[m\].
    pub fiber_length: f64,
    /// Fiber lengthening velocity `l̇_m = x ẋ/l_m` \[m/s\] (negative when shortening).
    pub fiber_velocity: f64,
    /// Pennation angle `α` \[rad\], `cos α = x/l_m`.
    pub pennation_angle: f64,
    /// Active fiber force `F_act = a F_o f_l f_v` \[N\].
    pub active_force: f64,
    /// Passive fiber force `F_pe = F_o f_pe` \[N\].
    pub passive_force: f64,
    /// Fiber damping force `B_m l̇_m` \[N\].
    pub damping_force: f64,
    /// Fiber force projected on the tendon line, `(F_act + F_pe + B_m l̇_m) cos α` \[N\].
    pub fiber_force_along_tendon: f64,
}

/// Constants of one [`Musculotendon`] derived from its parameters, for
/// [`Musculotendon::derivatives_with`] ([`Musculotendon::constants`]): the fiber
/// thickness `h = l_o sin α_o`, the velocity scale `v_max l_o`, the passive curve's
/// normalization `exp(k_pe) - 1`, the activation's `β = τ_act/τ_deact` and the
/// tendon's constants. They belong to the parameters they were derived from: whoever
/// changes a parameter makes new ones (a simulation derives them once per model,
/// which it borrows immutably).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleConstants {
    thickness: f64,
    velocity_scale: f64,
    passive_norm: f64,
    beta: f64,
    tendon: TendonConstants,
}

/// Named inputs for [`Musculotendon::thelen2003`]: a Thelen 2003 muscle as OpenSim
/// parameterizes it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThelenMuscleSpec {
    /// Maximum isometric force `F_o` \[N\].
    pub max_isometric_force: f64,
    /// Optimal fiber length `l_o` \[m\].
    pub optimal_fiber_length: f64,
    /// Tendon slack length `l_ts` \[m\].
    pub tendon_slack_length: f64,
    /// Pennation at optimal fiber length `α_o` \[rad\].
    pub pennation_at_optimal: f64,
    /// Maximum contraction velocity \[l_o/s\] (10 in Thelen 2003 and arm26).
    pub max_contraction_velocity: f64,
    /// Tendon strain at `F_o` \[-\] (0.04 Thelen 2003; 0.033 arm26).
    pub tendon_strain_at_f0: f64,
    /// Active force-length parameters.
    pub active_fl: ThelenActiveForceLength,
    /// Passive force-length parameters.
    pub passive_fl: ThelenPassiveForceLength,
    /// Force-velocity parameters.
    pub fv: ThelenForceVelocity,
    /// Activation time constants.
    pub activation: Activation,
    /// Moving mass `M_m` \[kg\].
    pub mass: f64,
    /// Fiber damping `B_m` \[N s/m\].
    pub damping: f64,
}

impl ThelenMuscleSpec {
    /// The shared parameters of OpenSim's arm26 muscles (v_max 10 l_o/s, tendon strain
    /// 0.033, γ 0.5, k_pe 4, e0 0.6, A_f 0.3, F_len 1.8, τ 0.01/0.04 s), with the given
    /// per-muscle values; mass from [`mass_from_pcsa`] with the default constants, and
    /// no damping (arm26 has none).
    pub fn arm26(
        max_isometric_force: f64,
        optimal_fiber_length: f64,
        tendon_slack_length: f64,
        pennation_at_optimal: f64,
    ) -> Result<Self, MuscleError> {
        Ok(Self {
            max_isometric_force,
            optimal_fiber_length,
            tendon_slack_length,
            pennation_at_optimal,
            max_contraction_velocity: 10.0,
            tendon_strain_at_f0: 0.033,
            active_fl: ThelenActiveForceLength::ARM26,
            passive_fl: ThelenPassiveForceLength::ARM26,
            fv: ThelenForceVelocity::ARM26,
            activation: Activation::ARM26,
            mass: mass_from_pcsa(
                max_isometric_force,
                optimal_fiber_length,
                DEFAULT_SPECIFIC_TENSION,
                MUSCLE_DENSITY,
            )?,
            damping: 0.0,
        })
    }
}

/// Constant-thickness pennation geometry (see the module doc): `l_m = √(x² + h²)` \[m\]
/// and `cos α = x/l_m` for projected length `x` and thickness `h` \[m\]. With `h = 0`
/// this is `(|x|, x/|x|)` exactly.
fn fiber_geometry(x: f64, h: f64) -> (f64, f64) {
    let l_m = if h == 0.0 {
        x.abs()
    } else {
        (x * x + h * h).sqrt()
    };
    (l_m, x / l_m)
}

impl Musculotendon {
    /// A validated Thelen 2003 musculotendon (tendon from [`Tendon::thelen`]).
    pub fn thelen2003(spec: &ThelenMuscleSpec) -> Result<Self, MuscleError> {
        let m = Self {
            max_isometric_force: spec.max_isometric_force,
            optimal_fiber_length: spec.optimal_fiber_length,
            pennation_at_optimal: spec.pennation_at_optimal,
            max_contraction_velocity: spec.max_contraction_velocity,
            mass: spec.mass,
            damping: spec.damping,
            tendon: Tendon::thelen(
                spec.max_isometric_force,
                spec.tendon_slack_length,
                spec.tendon_strain_at_f0,
            )?,
            activation: spec.activation,
            active_fl: ActiveForceLength::Thelen(spec.active_fl),
            passive_fl: PassiveForceLength::Thelen(spec.passive_fl),
            fv: ForceVelocity::Thelen(spec.fv),
        };
        m.validate()?;
        Ok(m)
    }

    /// Checks every parameter: `F_o, l_o, v_max, M_m > 0`, `B_m ≥ 0`,
    /// `0 ≤ α_o < π/2`, all finite, and the tendon, activation and curves.
    pub fn validate(&self) -> Result<(), MuscleError> {
        positive("max_isometric_force", self.max_isometric_force)?;
        positive("optimal_fiber_length", self.optimal_fiber_length)?;
        finite("pennation_at_optimal", self.pennation_at_optimal)?;
        if !(0.0..std::f64::consts::FRAC_PI_2).contains(&self.pennation_at_optimal) {
            return Err(MuscleError::OutOfRange {
                parameter: "pennation_at_optimal",
                expected: "in [0, pi/2) rad",
                found: self.pennation_at_optimal,
            });
        }
        positive("max_contraction_velocity", self.max_contraction_velocity)?;
        positive("mass", self.mass)?;
        non_negative("damping", self.damping)?;
        self.tendon.validate()?;
        self.activation.validate()?;
        self.active_fl.validate()?;
        self.passive_fl.validate()?;
        self.fv.validate()?;
        Ok(())
    }

    /// Fiber thickness `h = l_o sin α_o` \[m\], constant (exactly 0 for an unpennated
    /// fiber, without evaluating the sine).
    pub fn thickness(&self) -> f64 {
        if self.pennation_at_optimal == 0.0 {
            0.0
        } else {
            self.optimal_fiber_length * self.pennation_at_optimal.sin()
        }
    }

    /// Fiber length `l_m = √(x² + h²)` \[m\] and `cos α = x/l_m` for projected length `x` \[m\].
    pub fn fiber_geometry(&self, x: f64) -> (f64, f64) {
        fiber_geometry(x, self.thickness())
    }

    /// The derived constants of these parameters, for [`Musculotendon::derivatives_with`].
    pub fn constants(&self) -> MuscleConstants {
        MuscleConstants {
            thickness: self.thickness(),
            velocity_scale: self.max_contraction_velocity * self.optimal_fiber_length,
            passive_norm: self.passive_fl.normalization(),
            beta: self.activation.beta(),
            tendon: self.tendon.constants(),
        }
    }

    /// Fiber forces `(F_act, F_pe, B_m l̇_m)` \[N\] at activation `a`, fiber length `l_m`
    /// and fiber velocity `v_m` \[m/s\].
    fn fiber_forces(&self, a: f64, l_m: f64, v_m: f64) -> (f64, f64, f64) {
        let l = l_m / self.optimal_fiber_length;
        let v = v_m / (self.max_contraction_velocity * self.optimal_fiber_length);
        let f_act = a * self.max_isometric_force * self.active_fl.eval(l) * self.fv.eval(v);
        let f_pe = self.max_isometric_force * self.passive_fl.eval(l);
        (f_act, f_pe, self.damping * v_m)
    }

    /// State derivative `[da/dt, dx/dt, d²x/dt²]` for excitation `u` \[-\] (clamped to
    /// `[0, 1]`), state `[a, x, ẋ]` (\[-\], \[m\], \[m/s\]) and musculotendon length `l_mt` \[m\]:
    /// eq. 1.1, `dx/dt = ẋ`, and eq. 1.3, `ẍ = (F_t - [F_act + F_pe + B_m l̇_m] cos α)/M_m`.
    ///
    /// Errors: any non-finite input ([`MuscleError::NonFinite`]); `x ≤ 0`
    /// ([`MuscleError::FiberCollapsed`]: the fiber would be at or past 90° pennation,
    /// where eq. 1.3 loses meaning). The force uses `â = clamp(a, 0, 1)`
    /// ([`MuscleOutputs::activation`]); eq. 1.1's rate uses the state `a` as it is, so a
    /// round-off excursion outside `[0, 1]` decays back (at `a < 0`, `u ≥ 0`:
    /// `da/dt = (u − [β + (1 − β)u] a)/τ_act > 0`; at `a > 1`, `u ≤ 1`: `da/dt < 0`).
    pub fn derivatives(
        &self,
        u: f64,
        state: [f64; 3],
        l_mt: f64,
    ) -> Result<([f64; 3], MuscleOutputs), MuscleError> {
        self.derivatives_with(&self.constants(), u, state, l_mt)
    }

    /// [`Musculotendon::derivatives`] with the derived constants `c` of these parameters
    /// ([`Musculotendon::constants`], made once): bitwise the same result, without
    /// recomputing `exp(k_pe) - 1`, `sin α_o`, the tendon's toe constants (a logarithm)
    /// and the rest on every call.
    pub fn derivatives_with(
        &self,
        c: &MuscleConstants,
        u: f64,
        state: [f64; 3],
        l_mt: f64,
    ) -> Result<([f64; 3], MuscleOutputs), MuscleError> {
        finite("excitation", u)?;
        let [a, x, xd] = state;
        finite("state.activation", a)?;
        finite("state.projected_fiber_length", x)?;
        finite("state.projected_fiber_velocity", xd)?;
        finite("musculotendon_length", l_mt)?;
        if x <= 0.0 {
            return Err(MuscleError::FiberCollapsed { length: x });
        }
        let h = c.thickness;
        let (l_m, cos_a) = fiber_geometry(x, h);
        let v_m = x * xd / l_m;
        let l_t = l_mt - x;
        let f_t = self.tendon.force_with(&c.tendon, l_t);
        // As `fiber_forces`, with the constants.
        let l = l_m / self.optimal_fiber_length;
        let v = v_m / c.velocity_scale;
        let a_hat = a.clamp(0.0, 1.0);
        let f_act = a_hat * self.max_isometric_force * self.active_fl.eval(l) * self.fv.eval(v);
        let f_pe = self.max_isometric_force * self.passive_fl.eval_normalized(l, c.passive_norm);
        let f_d = self.damping * v_m;
        let along = (f_act + f_pe + f_d) * cos_a;
        let xdd = (f_t - along) / self.mass;
        let out = MuscleOutputs {
            activation: a_hat,
            tendon_force: f_t,
            tendon_length: l_t,
            tendon_strain: self.tendon.strain(l_t),
            fiber_length: l_m,
            fiber_velocity: v_m,
            // tan α = h/x with h ≥ 0, x > 0, so α = atan(h/x) ∈ [0, π/2) (exactly 0 for
            // h = 0); the one-argument arctangent is cheaper than atan2.
            pennation_angle: if h == 0.0 { 0.0 } else { (h / x).atan() },
            active_force: f_act,
            passive_force: f_pe,
            damping_force: f_d,
            fiber_force_along_tendon: along,
        };
        Ok((
            [self.activation.derivative_with_beta(u, a, c.beta), xd, xdd],
            out,
        ))
    }

    /// Static equilibrium state `[a, x, 0]` at activation `activation` ∈ \[0, 1\] and
    /// musculotendon length `l_mt` \[m\]: the `x ∈ (0, l_mt)` solving
    /// `g(x) = F_t(l_mt - x) - (a F_o f_l f_v(0) + F_pe) cos α = 0`.
    ///
    /// `g > 0` as `x → 0⁺` whenever the tendon is taut there, and `g ≤ 0` at `x = l_mt`
    /// (tendon slack). The interval is scanned in 512 steps from the `x → 0` end and the
    /// first `+ → -` sign change (a stable equilibrium: `dg/dx < 0`) is refined by
    /// bisection to round-off.
    ///
    /// Errors: non-finite or out-of-range inputs; [`MuscleError::NoEquilibrium`] when
    /// `l_mt ≤ l_ts` or the tendon cannot balance the fiber (g ≤ 0 near `x = 0`).
    pub fn equilibrium_state(&self, activation: f64, l_mt: f64) -> Result<[f64; 3], MuscleError> {
        self.check_equilibrium_inputs(activation, l_mt)?;
        let g = |x: f64| self.force_balance(activation, l_mt, x);
        let n = 512;
        let x_min = l_mt * 1e-9;
        let mut lo = x_min;
        let mut g_lo = g(lo);
        if g_lo.is_nan() || g_lo <= 0.0 {
            return Err(no_equilibrium(
                activation,
                l_mt,
                "fiber force exceeds tendon force even at the shortest fiber",
            ));
        }
        let mut hi = None;
        for k in 1..=n {
            let x = x_min + (l_mt - x_min) * k as f64 / n as f64;
            let gx = g(x);
            if gx <= 0.0 {
                hi = Some(x);
                break;
            }
            lo = x;
            g_lo = gx;
        }
        let mut hi = hi.ok_or_else(|| no_equilibrium(activation, l_mt, "no sign change of the force balance found"))?;
        debug_assert!(g_lo > 0.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            if g(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok([activation, 0.5 * (lo + hi), 0.0])
    }

    /// [`Musculotendon::equilibrium_state`] warm-started at a projected fiber length `hint`
    /// \[m\] (a nearby equilibrium, e.g. the fiber's state before a small change of `l_mt`):
    /// the `+ → −` sign change of the same force balance `g(x)` nearest `hint`, bracketed by
    /// steps from `hint` of `10⁻⁶ l_mt`, doubling, then refined by the Illinois variant of
    /// regula falsi (Dahlquist & Björck, *Numerical Methods*, 1974, §6.2) with a bisection
    /// whenever a step fails to halve the bracket, to round-off (the bracket is then two
    /// adjacent floats; like the cold scan, `g = 0` counts as the upper end, so where `g`
    /// vanishes on an interval, a slack tendon and fiber, both find its lower end). About ten
    /// evaluations of `g` for a hint within
    /// `10⁻⁴ l_mt`, against up to 512 + 55 for the cold scan.
    ///
    /// The bracket is a stable equilibrium (`g` falls through zero) like the cold scan's; it is
    /// the same one whenever no other equilibrium lies between it and `hint`. The result agrees
    /// with the cold scan's to round-off, not bitwise. Falls back to the cold scan if `hint` is
    /// not in `(0, l_mt)` or the bracket search leaves that interval.
    pub fn equilibrium_state_near(&self, activation: f64, l_mt: f64, hint: f64) -> Result<[f64; 3], MuscleError> {
        self.check_equilibrium_inputs(activation, l_mt)?;
        let x_min = l_mt * 1e-9;
        if !(hint > x_min && hint < l_mt) {
            return self.equilibrium_state(activation, l_mt);
        }
        let g = |x: f64| self.force_balance(activation, l_mt, x);
        let g_hint = g(hint);
        if g_hint.is_nan() {
            return self.equilibrium_state(activation, l_mt);
        }
        // Bracket [lo, hi] with g(lo) > 0 ≥ g(hi): walk from the hint, up if g(hint) > 0, down
        // otherwise, with doubling steps until g changes sign. `(near, g_near)` is the last
        // point on the hint's side of the sign change.
        let up = g_hint > 0.0;
        let (mut near, mut g_near) = (hint, g_hint);
        let mut step = 1e-6 * l_mt;
        let (far, g_far) = loop {
            let x = if up { near + step } else { near - step };
            if !(x > x_min && x < l_mt) {
                return self.equilibrium_state(activation, l_mt);
            }
            let gx = g(x);
            if gx.is_nan() {
                return self.equilibrium_state(activation, l_mt);
            }
            if (gx > 0.0) != up {
                break (x, gx);
            }
            (near, g_near) = (x, gx);
            step *= 2.0;
        };
        let (mut lo, mut g_lo, mut hi, mut g_hi) =
            if up { (near, g_near, far, g_far) } else { (far, g_far, near, g_near) };
        // Illinois: the false-position point, halving the retained end's value when the
        // same end is kept twice; bisect when the bracket did not halve.
        let mut kept = 0i8; // +1: lo kept last, −1: hi kept last
        for _ in 0..200 {
            let width = hi - lo;
            let mid = 0.5 * (lo + hi);
            if mid <= lo || mid >= hi {
                break;
            }
            // g(hi) = 0 (a slack tendon and fiber: g vanishes on a whole interval, whose lower
            // end the cold scan finds) leaves only bisection.
            let mut x = if g_hi == 0.0 { mid } else { hi - g_hi * (hi - lo) / (g_hi - g_lo) };
            if !(x > lo && x < hi) {
                x = mid;
            }
            let gx = g(x);
            if gx > 0.0 {
                (lo, g_lo) = (x, gx);
                if kept == -1 {
                    g_hi *= 0.5;
                }
                kept = -1;
            } else {
                (hi, g_hi) = (x, gx);
                if kept == 1 {
                    g_lo *= 0.5;
                }
                kept = 1;
            }
            if hi - lo > 0.5 * width {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                let gm = g(mid);
                if gm > 0.0 {
                    (lo, g_lo) = (mid, gm);
                } else {
                    (hi, g_hi) = (mid, gm);
                }
                kept = 0;
            }
        }
        Ok([activation, 0.5 * (lo + hi), 0.0])
    }

    /// The static force balance along the tendon at projected fiber length `x`:
    /// `g(x) = F_t(l_mt − x) − (a F_o f_l f_v(0) + F_pe) cos α`.
    fn force_balance(&self, activation: f64, l_mt: f64, x: f64) -> f64 {
        let (l_m, cos_a) = self.fiber_geometry(x);
        let (f_act, f_pe, _) = self.fiber_forces(activation, l_m, 0.0);
        self.tendon.force(l_mt - x) - (f_act + f_pe) * cos_a
    }

    fn check_equilibrium_inputs(&self, activation: f64, l_mt: f64) -> Result<(), MuscleError> {
        finite("activation", activation)?;
        if !(0.0..=1.0).contains(&activation) {
            return Err(MuscleError::OutOfRange {
                parameter: "activation",
                expected: "in [0, 1]",
                found: activation,
            });
        }
        positive("musculotendon_length", l_mt)?;
        if l_mt <= self.tendon.slack_length {
            return Err(no_equilibrium(
                activation,
                l_mt,
                "musculotendon length is not longer than the tendon slack length",
            ));
        }
        Ok(())
    }

    /// Elastic energies `(U_t, U_pe)` \[J\] at state `[a, x, ẋ]` and length `l_mt` \[m\]:
    /// tendon `U_t = ∫ F_t dl_t` (see [`Tendon::energy`]) and passive fiber
    /// `U_pe = F_o l_o ∫_1^{l_m/l_o} f_pe` (see [`PassiveForceLength::energy`]).
    pub fn elastic_energy(&self, state: [f64; 3], l_mt: f64) -> Result<(f64, f64), MuscleError> {
        let x = finite("state.projected_fiber_length", state[1])?;
        finite("musculotendon_length", l_mt)?;
        let (l_m, _) = self.fiber_geometry(x);
        let u_t = self.tendon.energy(l_mt - x);
        let u_pe = self.max_isometric_force
            * self.optimal_fiber_length
            * self.passive_fl.energy(l_m / self.optimal_fiber_length);
        Ok((u_t, u_pe))
    }

    /// Kinetic energy of the muscle mass, `½ M_m ẋ²` \[J\] (eq. 1.3's moving mass).
    pub fn kinetic_energy(&self, state: [f64; 3]) -> f64 {
        0.5 * self.mass * state[2] * state[2]
    }
}

fn no_equilibrium(activation: f64, musculotendon_length: f64, reason: &'static str) -> MuscleError {
    MuscleError::NoEquilibrium { activation, musculotendon_length, reason }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// arm26 TRIlong: the most pennate arm26 muscle (α_o = 0.2094 rad).
    fn trilong() -> Musculotendon {
        Musculotendon::thelen2003(&ThelenMuscleSpec::arm26(798.52, 0.134, 0.143, 0.2094).unwrap())
            .unwrap()
    }

    /// arm26 BIClong: no pennation (h = 0, cos α = 1).
    fn biclong() -> Musculotendon {
        Musculotendon::thelen2003(&ThelenMuscleSpec::arm26(624.3, 0.1157, 0.2723, 0.0).unwrap())
            .unwrap()
    }

    /// Tendon length at which a Thelen tendon (arm26 strain 0.033) carries `f > F_tc`,
    /// written from Thelen 2003's toe definition (k_toe = 3, toe strain 0.609 ε0, toe
    /// force 0.33 F_o) and the stiffness continuity of eq. 1.2, not from `Tendon`.
    fn tendon_length_for(m: &Musculotendon, f: f64) -> f64 {
        let t = &m.tendon;
        let eps0 = 0.033;
        let k_te = 3.0 / (0.609 * eps0 * t.slack_length);
        let f_tc = 0.33 * m.max_isometric_force;
        let k_tl = k_te * f_tc / (3.0f64.exp() - 1.0);
        let d_c = 0.609 * eps0 * t.slack_length;
        assert!(f > f_tc);
        t.slack_length + d_c + (f - f_tc) / (k_te * f_tc + k_tl)
    }

    /// An activation state an integrator carried out of `[0, 1]`: explicit Euler on eq. 1.1
    /// with `u = 0` and a step `h = 1.5 τ_deact` multiplies `a` by `1 − h/τ_deact = −0.5`,
    /// so `a = 1e-3` becomes `−5e-4`. The force and the reported activation use
    /// `clamp(a, 0, 1)`: exactly 0 (and exactly the `a = 0` fiber acceleration) below,
    /// exactly the `a = 1` force above; in range `F_act ∝ a` (ratio to round-off, 1e-14
    /// relative: two products of the same factors). The rate uses the state itself, so the
    /// excursion decays back: `da/dt = −a/τ_deact` for `u = 0` (closed form of eq. 1.1,
    /// 1e-15 relative: one division), never stuck at a wrong value.
    #[test]
    fn activation_outside_its_range_is_clamped_in_force_and_output() {
        let m = biclong();
        let x = 0.1157; // l_m = l_o (no pennation)
        let l_mt = x + m.tendon.slack_length * 1.02;
        let (tau_act, tau_deact) = (m.activation.tau_act, m.activation.tau_deact);
        let h = 1.5 * tau_deact;
        let mut a = 1e-3;
        let (d, _) = m.derivatives(0.0, [a, x, 0.0], l_mt).unwrap();
        a += h * d[0];
        assert!((a + 5e-4).abs() < 1e-15, "Euler overshoot {a}");
        let (d_neg, out_neg) = m.derivatives(0.0, [a, x, 0.0], l_mt).unwrap();
        let (d_zero, out_zero) = m.derivatives(0.0, [0.0, x, 0.0], l_mt).unwrap();
        assert_eq!(out_neg.activation, 0.0);
        assert_eq!(out_neg.active_force, 0.0);
        assert_eq!(d_neg[2].to_bits(), d_zero[2].to_bits());
        assert_eq!(out_neg.tendon_force.to_bits(), out_zero.tendon_force.to_bits());
        assert!((d_neg[0] - (-a / tau_deact)).abs() <= 1e-15 * (a / tau_deact).abs(), "rate {}", d_neg[0]);
        // Stable steps from there: |a| shrinks every step, the output stays exactly 0.
        let mut prev = a.abs();
        for _ in 0..100 {
            let (d, out) = m.derivatives(0.0, [a, x, 0.0], l_mt).unwrap();
            assert_eq!(out.activation, 0.0);
            a += 1e-3 * d[0];
            assert!(a.abs() < prev && a < 0.0, "a {a}");
            prev = a.abs();
        }
        // Above 1 with u = 1: the force of a = 1, the rate pulls back (−(a − 1)/τ_act).
        let (d_hi, out_hi) = m.derivatives(1.0, [1.0 + 1e-3, x, 0.0], l_mt).unwrap();
        let (_, out_one) = m.derivatives(1.0, [1.0, x, 0.0], l_mt).unwrap();
        assert_eq!(out_hi.activation, 1.0);
        assert_eq!(out_hi.active_force.to_bits(), out_one.active_force.to_bits());
        assert!((d_hi[0] + 1e-3 / tau_act).abs() < 1e-9, "rate {}", d_hi[0]);
        // In range: as given, force proportional.
        let (_, out_mid) = m.derivatives(0.5, [0.4, x, 0.0], l_mt).unwrap();
        assert_eq!(out_mid.activation, 0.4);
        assert!((out_mid.active_force / out_one.active_force - 0.4).abs() < 1e-14);
    }

    /// At l_m = l_o, ẋ = 0, a = 1: f_l = f_v = 1, f_pe = 0, so the fiber force along the
    /// tendon is F_o cos α_o. Build l_mt = l_o cos α_o + l_t(F_o cos α_o) and check the
    /// equilibrium returns l_m = l_o. Forces agree to round-off (1e-9 relative); the
    /// root is bisected to round-off in x, and 1e-10 m on l_m allows for the force
    /// round-off (~1e-12 N) divided by the balance slope dg/dx (~k_s ≈ 3e5 N/m) many times over.
    #[test]
    fn isometric_optimal_length_gives_f_o_cos_alpha_o() {
        let m = trilong();
        let f_expected = 798.52 * 0.2094f64.cos();
        let x_opt = 0.134 * 0.2094f64.cos();
        let l_mt = x_opt + tendon_length_for(&m, f_expected);
        let (d, out) = m.derivatives(1.0, [1.0, x_opt, 0.0], l_mt).unwrap();
        assert!((out.fiber_length - 0.134).abs() < 1e-15);
        assert!((out.pennation_angle - 0.2094).abs() < 1e-12);
        assert!((out.fiber_force_along_tendon - f_expected).abs() < 1e-9 * f_expected);
        assert!((out.tendon_force - f_expected).abs() < 1e-9 * f_expected);
        assert!((out.active_force - 798.52).abs() < 1e-9);
        assert_eq!(out.passive_force, 0.0);
        assert!(d[2].abs() < 1e-6, "x accel {}", d[2]);
        assert_eq!(d[1], 0.0);
        assert_eq!(d[0], 0.0); // u = 1, a = 1 is the activation steady state

        let s = m.equilibrium_state(1.0, l_mt).unwrap();
        let (l_m, _) = m.fiber_geometry(s[1]);
        assert!((l_m - 0.134).abs() < 1e-10, "l_m = {l_m}");
        assert_eq!(s[2], 0.0);
    }

    /// Equilibrium at other activations balances forces: ẍ = 0 at the returned state
    /// (to 1e-6 of F_o/M_m, bisection to round-off leaves ~k_s·1e-16 m of force error).
    #[test]
    fn equilibrium_balances_forces() {
        let m = trilong();
        for (a, l_mt) in [(0.0, 0.30), (0.2, 0.28), (0.7, 0.27), (1.0, 0.33)] {
            let s = m.equilibrium_state(a, l_mt).unwrap();
            let (d, out) = m.derivatives(a, s, l_mt).unwrap();
            assert!(
                (out.tendon_force - out.fiber_force_along_tendon).abs() < 1e-6 * 798.52,
                "a={a} l_mt={l_mt}: {out:?}"
            );
            assert!(d[2].abs() * m.mass < 1e-6 * 798.52);
        }
        assert!(matches!(
            m.equilibrium_state(0.5, 0.1),
            Err(MuscleError::NoEquilibrium { .. })
        ));
        assert!(m.equilibrium_state(1.5, 0.3).is_err());
        // no pennation (h = 0, cos α = 1): arm26 BIClong
        let b = biclong();
        for a in [0.0, 0.5, 1.0] {
            let s = b.equilibrium_state(a, 0.40).unwrap();
            let (_, out) = b.derivatives(a, s, 0.40).unwrap();
            assert_eq!(out.pennation_angle, 0.0);
            assert!((out.tendon_force - out.fiber_force_along_tendon).abs() < 1e-6 * 624.3);
            assert!(out.tendon_force > 0.0);
        }
        assert!(m.equilibrium_state(f64::NAN, 0.3).is_err());
    }

    /// The warm start finds the cold scan's equilibrium to round-off from hints on either side
    /// of it (1e-9 … 1e-2 of l_mt away) and from the equilibrium of a nearby length (the
    /// re-equilibration after a small path change), and falls back to the cold scan, bitwise,
    /// for a hint outside (0, l_mt). Tolerance: the bisection and the Illinois iteration both
    /// end with a bracket of adjacent floats around the sign change of g, and g is flat over a
    /// few ulps of x near it (its round-off ~1e-13 F_o against a slope ~k_t), so the two agree
    /// to within a few ulps: 1e-14 relative.
    #[test]
    fn warm_started_equilibrium_matches_the_cold_scan() {
        let b = biclong();
        for m in [trilong(), b] {
            for (a, l_mt) in [(0.0, 0.30), (0.7, 0.29), (0.0, 0.40), (0.2, 0.39), (0.7, 0.41), (1.0, 0.43), (0.05, 0.42)] {
                let cold = m.equilibrium_state(a, l_mt).unwrap();
                let x = cold[1];
                for d in [1e-9, 1e-6, 1e-4, 1e-2] {
                    for sgn in [-1.0, 1.0] {
                        let hint = x + sgn * d * l_mt;
                        let warm = m.equilibrium_state_near(a, l_mt, hint).unwrap();
                        assert!(
                            (warm[1] - x).abs() <= 1e-14 * x,
                            "a={a} l_mt={l_mt} hint {hint}: {} vs {x}",
                            warm[1]
                        );
                        assert_eq!((warm[0], warm[2]), (a, 0.0));
                    }
                }
                let near = m.equilibrium_state(a, l_mt * (1.0 + 1e-4)).unwrap()[1];
                let warm = m.equilibrium_state_near(a, l_mt, near).unwrap();
                assert!((warm[1] - x).abs() <= 1e-14 * x, "{} vs {x}", warm[1]);
                for hint in [-1.0, 0.0, l_mt, 2.0 * l_mt, f64::NAN] {
                    let fb = m.equilibrium_state_near(a, l_mt, hint).unwrap();
                    assert_eq!(fb[1].to_bits(), x.to_bits());
                }
            }
        }
        let m = trilong();
        assert!(matches!(
            m.equilibrium_state_near(0.5, 0.1, 0.05),
            Err(MuscleError::NoEquilibrium { .. })
        ));
        assert!(m.equilibrium_state_near(f64::NAN, 0.3, 0.1).is_err());
    }

    /// Power balance with a = 0, B_m = 0: the rate of ½Mẋ² + U_t + U_pe along the flow,
    /// by a central difference along the state derivative (step 1e-7 s: truncation
    /// O(h²·d³E/dt³) and round-off ~1e-16·E/h are both < 1e-7 of the power), equals
    /// F_t l̇_mt. Checked in the fiber's passive range, where U_pe matters.
    #[test]
    fn power_balance_finite_difference() {
        let m = trilong();
        let v_mt = 0.3; // m/s, lengthening
        for (x, xd, l_mt) in [(0.16, 0.05, 0.325), (0.17, -0.2, 0.335), (0.15, 0.1, 0.31)] {
            let s = [0.0, x, xd];
            let (d, out) = m.derivatives(0.0, s, l_mt).unwrap();
            assert!(out.passive_force > 0.0 && out.tendon_force > 0.0);
            let energy = |sign: f64, h: f64| {
                let st = [0.0, x + sign * h * d[1], xd + sign * h * d[2]];
                let l = l_mt + sign * h * v_mt;
                let (ut, upe) = m.elastic_energy(st, l).unwrap();
                ut + upe + m.kinetic_energy(st)
            };
            let h = 1e-7;
            let de_dt = (energy(1.0, h) - energy(-1.0, h)) / (2.0 * h);
            let power = out.tendon_force * v_mt;
            assert!(
                (de_dt - power).abs() < 1e-6 * power.abs(),
                "{de_dt} vs {power}"
            );
        }
    }

    /// Over a whole trajectory (RK4, 20 µs steps for 50 ms, l_mt ramping), energy
    /// change equals the work ∫F_t l̇_mt dt (Simpson on the step endpoints and
    /// midpoints); the tolerance 1e-6 relative covers RK4's O(h⁴) error on a
    /// ~700 rad/s oscillation (ωh ≈ 0.014, (ωh)⁴ ≈ 4e-8).
    #[test]
    fn power_balance_over_trajectory() {
        let m = trilong();
        let v_mt = 0.2;
        let l0 = 0.325;
        let mut s = m.equilibrium_state(0.0, l0).unwrap();
        let f = |t: f64, s: [f64; 3]| m.derivatives(0.0, s, l0 + v_mt * t).unwrap();
        let h = 2e-5;
        let n = 2500;
        let e = |t: f64, s: [f64; 3]| {
            let (ut, upe) = m.elastic_energy(s, l0 + v_mt * t).unwrap();
            ut + upe + m.kinetic_energy(s)
        };
        let e0 = e(0.0, s);
        let mut work = 0.0;
        let add =
            |a: [f64; 3], k: [f64; 3], c: f64| [a[0] + c * k[0], a[1] + c * k[1], a[2] + c * k[2]];
        for i in 0..n {
            let t = i as f64 * h;
            let (k1, o1) = f(t, s);
            let (k2, o2) = f(t + 0.5 * h, add(s, k1, 0.5 * h));
            let (k3, o3) = f(t + 0.5 * h, add(s, k2, 0.5 * h));
            let (k4, o4) = f(t + h, add(s, k3, h));
            // RK4 stage forces give Simpson's rule for ∫ F_t v dt over the step
            work += h / 6.0
                * v_mt
                * (o1.tendon_force
                    + 2.0 * o2.tendon_force
                    + 2.0 * o3.tendon_force
                    + o4.tendon_force);
            for j in 0..3 {
                s[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
            }
        }
        let e1 = e(n as f64 * h, s);
        assert!(work > 1.0, "work {work}");
        assert!(
            ((e1 - e0) - work).abs() < 1e-6 * work,
            "ΔE {} vs W {work}",
            e1 - e0
        );
    }

    /// The pennation geometry against its defining formulas evaluated with `hypot` and
    /// `atan2`: `l_m = hypot(x, h)`, `α = atan2(h, x)`, to round-off (4e-16 relative,
    /// two ulps), and exactly `l_m = x`, `α = 0` without pennation.
    #[test]
    fn pennation_geometry_matches_hypot_and_atan2() {
        let m = trilong();
        let h = 0.134 * 0.2094f64.sin();
        for k in 1..=50 {
            let x = 0.134 * 0.04 * k as f64;
            let (l_m, cos_a) = m.fiber_geometry(x);
            assert!((l_m / x.hypot(h) - 1.0).abs() < 4e-16, "x={x}");
            assert!((cos_a / (x / x.hypot(h)) - 1.0).abs() < 4e-16, "x={x}");
            let (_, out) = m.derivatives(0.0, [0.0, x, 0.0], x + 0.143).unwrap();
            assert!(
                (out.pennation_angle / h.atan2(x) - 1.0).abs() < 4e-16,
                "x={x}"
            );
        }
        let b = biclong();
        let (_, out) = b.derivatives(0.0, [0.0, 0.1, 0.0], 0.4).unwrap();
        assert_eq!((out.fiber_length, out.pennation_angle), (0.1, 0.0));
    }

    /// `derivatives_with` (constants made once) against the per-call formulas written
    /// with the public pieces (`Tendon::force`, the curves' `eval`, `Activation::derivative`):
    /// bitwise equal, pennated or not, tendon slack, in the toe and linear, fiber short of
    /// and past `l_o`, shortening and lengthening.
    #[test]
    fn constants_give_bitwise_the_per_call_values() {
        let b = biclong();
        for m in [trilong(), b] {
            let c = m.constants();
            for (k, &l_mt) in [0.25, 0.29, 0.30, 0.31, 0.33, 0.36, 0.45].iter().enumerate() {
                for &x in &[0.06, 0.1, 0.13, 0.16, 0.2] {
                    for &xd in &[-2.0, -0.3, 0.0, 0.4, 3.0] {
                        let (u, a) = (0.1 * k as f64, 0.7 - 0.05 * k as f64);
                        let (r, out) = m.derivatives_with(&c, u, [a, x, xd], l_mt).unwrap();
                        assert_eq!((r, out), m.derivatives(u, [a, x, xd], l_mt).unwrap());
                        let (l_m, cos_a) = m.fiber_geometry(x);
                        let v_m = x * xd / l_m;
                        let f_t = m.tendon.force(l_mt - x);
                        let l = l_m / m.optimal_fiber_length;
                        let v = v_m / (m.max_contraction_velocity * m.optimal_fiber_length);
                        let f_act = a * m.max_isometric_force * m.active_fl.eval(l) * m.fv.eval(v);
                        let f_pe = m.max_isometric_force * m.passive_fl.eval(l);
                        let along = (f_act + f_pe + m.damping * v_m) * cos_a;
                        assert_eq!(out.tendon_force.to_bits(), f_t.to_bits());
                        assert_eq!(out.active_force.to_bits(), f_act.to_bits());
                        assert_eq!(out.passive_force.to_bits(), f_pe.to_bits());
                        assert_eq!(out.fiber_force_along_tendon.to_bits(), along.to_bits());
                        assert_eq!(r[0].to_bits(), m.activation.derivative(u, a).to_bits());
                        assert_eq!(r[2].to_bits(), ((f_t - along) / m.mass).to_bits());
                    }
                }
            }
        }
    }

    #[test]
    fn collapsed_fiber_and_non_finite_inputs_are_errors() {
        let m = trilong();
        assert!(matches!(
            m.derivatives(0.5, [0.5, 0.0, 0.0], 0.3),
            Err(MuscleError::FiberCollapsed { .. })
        ));
        assert!(matches!(
            m.derivatives(0.5, [0.5, -0.01, 0.0], 0.3),
            Err(MuscleError::FiberCollapsed { .. })
        ));
        assert!(m.derivatives(f64::NAN, [0.5, 0.1, 0.0], 0.3).is_err());
        assert!(m.derivatives(0.5, [0.5, 0.1, f64::INFINITY], 0.3).is_err());
        assert!(m.derivatives(0.5, [0.5, 0.1, 0.0], f64::NAN).is_err());
        assert!(m.elastic_energy([0.0, f64::NAN, 0.0], 0.3).is_err());
    }

    #[test]
    fn validation_rejects_bad_parameters() {
        let good = trilong();
        assert!(good.validate().is_ok());
        let mut m = good.clone();
        m.pennation_at_optimal = std::f64::consts::FRAC_PI_2;
        assert!(matches!(
            m.validate(),
            Err(MuscleError::OutOfRange {
                parameter: "pennation_at_optimal",
                ..
            })
        ));
        let mut m = good.clone();
        m.mass = 0.0;
        assert!(m.validate().is_err());
        let mut m = good.clone();
        m.damping = -1.0;
        assert!(m.validate().is_err());
        let mut m = good.clone();
        m.max_isometric_force = f64::NAN;
        assert!(matches!(m.validate(), Err(MuscleError::NonFinite { .. })));
        let mut m = good;
        m.activation.tau_deact = 0.001;
        assert!(m.validate().is_err());
        assert!(mass_from_pcsa(-1.0, 0.1, DEFAULT_SPECIFIC_TENSION, MUSCLE_DENSITY).is_err());
    }

    /// M = ρ F_o l_o/σ typed directly: BIClong 1060·624.3·0.1157/0.3e6 kg.
    #[test]
    fn pcsa_mass() {
        let mass = mass_from_pcsa(624.3, 0.1157, 0.3e6, 1060.0).unwrap();
        assert!((mass - 1060.0 * 624.3 / 0.3e6 * 0.1157).abs() < 1e-15);
        assert!((mass - 0.2552).abs() < 1e-4);
    }
}
