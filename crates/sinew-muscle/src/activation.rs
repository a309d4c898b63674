//! Activation (contraction) dynamics, eq. 1.1 of the paper in Zajac's (1989) form:
//! `da/dt = (u - [β + (1 - β) u] a) / τ_act`, `β = τ_act / τ_deact`, `0 < β < 1`.
//!
//! For constant `u` this is linear in `a` with rate `k/τ_act`, `k = β + (1-β) u`:
//! the time constant is `τ_act` when `u = 1` and `τ_deact` when `u = 0`.

use serde::{Deserialize, Serialize};

use crate::error::{MuscleError, positive};

/// Activation time constants of eq. 1.1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Activation {
    /// Activation time constant `τ_act` \[s\] (eq. 1.1).
    pub tau_act: f64,
    /// Deactivation time constant `τ_deact` \[s\] (eq. 1.1); must exceed `τ_act`.
    pub tau_deact: f64,
}

impl Activation {
    /// Thelen 2003 values: `τ_act = 0.015 s`, `τ_deact = 0.050 s`.
    pub const THELEN_2003: Self = Self {
        tau_act: 0.015,
        tau_deact: 0.050,
    };
    /// OpenSim arm26 values: `τ_act = 0.01 s`, `τ_deact = 0.04 s`.
    pub const ARM26: Self = Self {
        tau_act: 0.01,
        tau_deact: 0.04,
    };

    /// Builds and validates.
    pub fn new(tau_act: f64, tau_deact: f64) -> Result<Self, MuscleError> {
        let a = Self { tau_act, tau_deact };
        a.validate()?;
        Ok(a)
    }

    /// Requires finite positive time constants with `0 < β = τ_act/τ_deact < 1`.
    pub fn validate(&self) -> Result<(), MuscleError> {
        positive("activation.tau_act", self.tau_act)?;
        positive("activation.tau_deact", self.tau_deact)?;
        let beta = self.beta();
        if !(beta > 0.0 && beta < 1.0) {
            return Err(MuscleError::OutOfRange {
                parameter: "activation.beta = tau_act / tau_deact",
                expected: "in (0, 1), i.e. tau_act < tau_deact",
                found: beta,
            });
        }
        Ok(())
    }

    /// `β = τ_act / τ_deact` \[-\] (eq. 1.1).
    pub fn beta(&self) -> f64 {
        self.tau_act / self.tau_deact
    }

    /// `da/dt` \[1/s\] from eq. 1.1. The excitation `u` is clamped to `[0, 1]` (neural
    /// excitation is a normalized firing level; outside that range eq. 1.1 would let
    /// `a` leave `[0, 1]`). A NaN `u` propagates as NaN; [`crate::Musculotendon::derivatives`]
    /// rejects non-finite inputs before calling this.
    pub fn derivative(&self, u: f64, a: f64) -> f64 {
        self.derivative_with_beta(u, a, self.beta())
    }

    /// [`Activation::derivative`] given `beta` = [`Activation::beta`] (bitwise the same value).
    #[inline]
    pub fn derivative_with_beta(&self, u: f64, a: f64, beta: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        (u - (beta + (1.0 - beta) * u) * a) / self.tau_act
    }

    /// `∂(da/dt)/∂u` \[1/s\] of eq. 1.1: `(1 − (1 − β) a) / τ_act` for `0 < u < 1`, and 0
    /// where [`Activation::derivative`]'s clamp of `u` is active (`u ≤ 0` or `u ≥ 1`).
    /// (`da/dt` is linear in `u` between the clamps.)
    pub fn excitation_derivative(&self, u: f64, a: f64) -> f64 {
        if u > 0.0 && u < 1.0 {
            (1.0 - (1.0 - self.beta()) * a) / self.tau_act
        } else {
            0.0
        }
    }

    /// Steady state of eq. 1.1 for constant `u` (clamped to `[0, 1]`):
    /// `a_ss = u / (β + (1 - β) u)` \[-\]. Not equal to `u` for `0 < u < 1`.
    pub fn steady_state(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        let beta = self.beta();
        u / (beta + (1.0 - beta) * u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Closed form of eq. 1.1 for constant u: a(t) = u/k + (a0 - u/k) e^{-k t/τ_act}.
    fn closed_form(act: &Activation, u: f64, a0: f64, t: f64) -> f64 {
        let beta = act.tau_act / act.tau_deact;
        let k = beta + (1.0 - beta) * u;
        u / k + (a0 - u / k) * (-k * t / act.tau_act).exp()
    }

    fn rk4(act: &Activation, u: f64, a0: f64, t_end: f64, n: usize) -> f64 {
        let h = t_end / n as f64;
        let mut a = a0;
        for _ in 0..n {
            let k1 = act.derivative(u, a);
            let k2 = act.derivative(u, a + 0.5 * h * k1);
            let k3 = act.derivative(u, a + 0.5 * h * k2);
            let k4 = act.derivative(u, a + h * k3);
            a += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        a
    }

    /// RK4 with step 1e-5 s on a time constant ≥ 0.01 s: global error ~ (h/τ)⁴ ≈ 1e-12,
    /// so 1e-9 absolute on a ∈ \[0, 1\] leaves ample margin while catching any wrong
    /// coefficient (a wrong β would shift a(t) by > 1e-2).
    #[test]
    fn step_responses_match_closed_form() {
        let act = Activation::ARM26;
        // rising step u = 1 from rest: time constant τ_act
        for t in [0.005, 0.01, 0.03] {
            let a = rk4(&act, 1.0, 0.0, t, (t / 1e-5) as usize);
            assert!((a - closed_form(&act, 1.0, 0.0, t)).abs() < 1e-9);
        }
        // with u = 1, k = 1: after one τ_act, a = 1 - e^{-1}
        assert!((closed_form(&act, 1.0, 0.0, 0.01) - (1.0 - (-1.0f64).exp())).abs() < 1e-15);
        // falling step u = 0 from full activation: time constant τ_deact
        for t in [0.02, 0.04, 0.1] {
            let a = rk4(&act, 0.0, 1.0, t, (t / 1e-5) as usize);
            assert!((a - closed_form(&act, 0.0, 1.0, t)).abs() < 1e-9);
            assert!((a - (-t / 0.04f64).exp()).abs() < 1e-9);
        }
        // partial excitation converges to u / (β + (1-β) u)
        let a = rk4(&act, 0.3, 0.0, 1.0, 100_000);
        let beta = 0.25;
        assert!((a - 0.3 / (beta + 0.75 * 0.3)).abs() < 1e-9);
        assert!((act.steady_state(0.3) - 0.3 / (beta + 0.75 * 0.3)).abs() < 1e-15);
    }

    /// ∂ȧ/∂u against central differences of `derivative` in u. ȧ is linear in u between
    /// the clamps, so the difference is exact up to round-off: ȧ ~ 1e2 1/s, ε ≈ 2e-16, h = 1e-6
    /// gives |error| ≲ 1e2 · 2e-16 / 1e-6 = 2e-8; 1e-6 relative to ∂ȧ/∂u ≥ 25 1/s is ample
    /// while a wrong coefficient (β instead of 1 − β, or τ_deact) is off by > 10 %.
    #[test]
    fn excitation_derivative_matches_finite_differences() {
        for act in [Activation::ARM26, Activation::THELEN_2003] {
            for &u in &[0.01, 0.2, 0.5, 0.93] {
                for &a in &[0.0, 0.3, 0.77, 1.0] {
                    let h = 1e-6;
                    let fd = (act.derivative(u + h, a) - act.derivative(u - h, a)) / (2.0 * h);
                    let an = act.excitation_derivative(u, a);
                    assert!((an - fd).abs() <= 1e-6 * an.abs(), "u {u} a {a}: {an} vs {fd}");
                }
            }
            // Clamped: ȧ does not change with u outside (0, 1).
            for &u in &[-0.3, 0.0, 1.0, 1.4] {
                assert_eq!(act.excitation_derivative(u, 0.4), 0.0);
            }
            assert_eq!(act.derivative(1.0 + 1e-3, 0.4), act.derivative(1.0 + 2e-3, 0.4));
        }
    }

    #[test]
    fn excitation_is_clamped() {
        let act = Activation::THELEN_2003;
        assert_eq!(act.derivative(1.7, 0.4), act.derivative(1.0, 0.4));
        assert_eq!(act.derivative(-0.2, 0.4), act.derivative(0.0, 0.4));
    }

    #[test]
    fn rejects_bad_time_constants() {
        assert!(Activation::new(0.04, 0.01).is_err());
        assert!(Activation::new(0.01, 0.01).is_err());
        assert!(Activation::new(0.0, 0.01).is_err());
        assert!(matches!(
            Activation::new(f64::NAN, 0.04),
            Err(MuscleError::NonFinite {
                parameter: "activation.tau_act",
                ..
            })
        ));
        assert!(Activation::new(0.01, f64::INFINITY).is_err());
        assert!(Activation::new(0.01, 0.04).is_ok());
    }
}
