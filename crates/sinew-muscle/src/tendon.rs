//! Series elastic tendon, eq. 1.2 of the paper, `dF_t/dt = K_t(F_t) dl_t/dt` with
//! `K_t = k_te F_t + k_tl` for `0 ≤ F_t < F_tc` and `K_t = k_s` above.
//!
//! Eq. 1.2 is integrated here in closed form as a function of tendon length, so a
//! simulation carries no tendon-force state that could drift from the length. With
//! the stretch `Δ = l_t - l_ts`:
//! - `Δ ≤ 0`: `F_t = 0` (slack; a tendon never pushes),
//! - `0 < Δ < Δ_c`: `F_t = (k_tl/k_te)(exp(k_te Δ) - 1)` (solves `dF/dΔ = k_te F + k_tl`, `F(0) = 0`),
//! - `Δ ≥ Δ_c`: `F_t = F_tc + k_s (Δ - Δ_c)`,
//!
//! where `Δ_c = ln(1 + k_te F_tc / k_tl) / k_te` is where the toe reaches `F_tc`.
//! The linear stiffness is fixed by continuity of `K_t` at `F_tc`:
//! `k_s = k_te F_tc + k_tl`.

use serde::{Deserialize, Serialize};

use crate::error::{MuscleError, finite, positive};

/// Tendon of eq. 1.2, parameterized by its toe region.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Tendon {
    /// Tendon slack length `l_ts` \[m\] (length at which `F_t` becomes positive).
    pub slack_length: f64,
    /// Exponential toe coefficient `k_te` \[1/m\] (eq. 1.2).
    pub k_te: f64,
    /// Toe stiffness at zero force `k_tl` \[N/m\] (eq. 1.2).
    pub k_tl: f64,
    /// Force `F_tc` \[N\] at which the tendon becomes linear (eq. 1.2).
    pub f_tc: f64,
}

/// Constants of a [`Tendon`] derived from its parameters ([`Tendon::constants`]),
/// for [`Tendon::force_with`]: `k_te F_tc/k_tl`, `k_tl/k_te`, `k_s = k_te F_tc + k_tl`
/// and `Δ_c = ln(1 + k_te F_tc/k_tl)/k_te` (eq. 1.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TendonConstants {
    toe_ratio: f64,
    toe_scale: f64,
    linear_stiffness: f64,
    toe_stretch: f64,
}

/// Thelen 2003 toe shape factor `k_toe` \[-\].
const THELEN_K_TOE: f64 = 3.0;
/// Thelen 2003 normalized force at the end of the toe region \[-\].
const THELEN_F_TOE: f64 = 0.33;
/// Thelen 2003 toe strain as a fraction of the strain at `F_o` \[-\].
const THELEN_TOE_STRAIN_RATIO: f64 = 0.609;

impl Tendon {
    /// Builds and validates.
    pub fn new(slack_length: f64, k_te: f64, k_tl: f64, f_tc: f64) -> Result<Self, MuscleError> {
        let t = Self {
            slack_length,
            k_te,
            k_tl,
            f_tc,
        };
        t.validate()?;
        Ok(t)
    }

    /// As [`Tendon::new`], also given the linear stiffness `k_s` \[N/m\], which must equal
    /// `k_te F_tc + k_tl` within 1e-6 relative (continuity of `K_t` in eq. 1.2).
    pub fn with_linear_stiffness(
        slack_length: f64,
        k_te: f64,
        k_tl: f64,
        f_tc: f64,
        k_s: f64,
    ) -> Result<Self, MuscleError> {
        let t = Self::new(slack_length, k_te, k_tl, f_tc)?;
        finite("tendon.k_s", k_s)?;
        let expected = t.linear_stiffness();
        if (k_s - expected).abs() > 1e-6 * expected.abs() {
            return Err(MuscleError::InconsistentTendonStiffness {
                expected,
                found: k_s,
            });
        }
        Ok(t)
    }

    /// Thelen 2003 tendon for a muscle of maximum isometric force `f_o` \[N\], slack length
    /// `slack_length` \[m\] and tendon strain at `F_o` `strain_at_f0` \[-\] (0.04, or 0.033 in
    /// arm26): exponential toe `F/F_o = 0.33 (e^{k_toe ε/ε_toe} - 1)/(e^{k_toe} - 1)` with
    /// `k_toe = 3`, `ε_toe = 0.609 ε_0`, linear above `0.33 F_o`. Hence
    /// `k_te = k_toe/(ε_toe l_ts)`, `F_tc = 0.33 F_o`, `k_tl = k_te F_tc/(e^{k_toe} - 1)`.
    /// The resulting `k_s` is within 0.1 % of Thelen's published `1.712 F_o/(ε_0 l_ts)`.
    pub fn thelen(f_o: f64, slack_length: f64, strain_at_f0: f64) -> Result<Self, MuscleError> {
        positive("tendon.f_o", f_o)?;
        positive("tendon.slack_length", slack_length)?;
        positive("tendon.strain_at_f0", strain_at_f0)?;
        let eps_toe = THELEN_TOE_STRAIN_RATIO * strain_at_f0;
        let k_te = THELEN_K_TOE / (eps_toe * slack_length);
        let f_tc = THELEN_F_TOE * f_o;
        let k_tl = k_te * f_tc / THELEN_K_TOE.exp_m1();
        Self::new(slack_length, k_te, k_tl, f_tc)
    }

    /// Requires all parameters finite and > 0.
    pub fn validate(&self) -> Result<(), MuscleError> {
        positive("tendon.slack_length", self.slack_length)?;
        positive("tendon.k_te", self.k_te)?;
        positive("tendon.k_tl", self.k_tl)?;
        positive("tendon.f_tc", self.f_tc)?;
        Ok(())
    }

    /// Linear-region stiffness `k_s = k_te F_tc + k_tl` \[N/m\] (continuity of `K_t`, eq. 1.2).
    pub fn linear_stiffness(&self) -> f64 {
        self.k_te * self.f_tc + self.k_tl
    }

    /// Stretch at the end of the toe, `Δ_c = ln(1 + k_te F_tc/k_tl)/k_te` \[m\].
    pub fn toe_stretch(&self) -> f64 {
        (self.k_te * self.f_tc / self.k_tl).ln_1p() / self.k_te
    }

    /// Tendon force `F_t(l_t)` \[N\], eq. 1.2 integrated; 0 when slack, never negative
    /// ([`Tendon::force_with`] with fresh constants).
    pub fn force(&self, l_t: f64) -> f64 {
        self.force_with(&self.constants(), l_t)
    }

    /// The constants [`Tendon::force_with`] needs, derived once from the parameters.
    pub fn constants(&self) -> TendonConstants {
        TendonConstants {
            toe_ratio: self.k_te * self.f_tc / self.k_tl,
            toe_scale: self.k_tl / self.k_te,
            linear_stiffness: self.linear_stiffness(),
            toe_stretch: self.toe_stretch(),
        }
    }

    /// [`Tendon::force`] with its derived constants `c` from [`Tendon::constants`].
    ///
    /// The toe test `Δ < Δ_c` is made as `e^{k_te Δ} - 1 < k_te F_tc/k_tl` (the same
    /// inequality, `ln` being increasing) on the exponential the toe force needs anyway.
    #[inline]
    pub fn force_with(&self, c: &TendonConstants, l_t: f64) -> f64 {
        let d = l_t - self.slack_length;
        if d <= 0.0 {
            return 0.0;
        }
        let y = self.k_te * d;
        if y < c.toe_ratio {
            let e = y.exp_m1();
            if e < c.toe_ratio {
                return c.toe_scale * e;
            }
        }
        self.f_tc + c.linear_stiffness * (d - c.toe_stretch)
    }

    /// Tendon stiffness `dF_t/dl_t` \[N/m\] = `K_t(F_t)` of eq. 1.2 while taut; 0 when
    /// slack (`Δ ≤ 0`; the stiffness jumps to `k_tl` as the tendon becomes taut).
    pub fn stiffness(&self, l_t: f64) -> f64 {
        let d = l_t - self.slack_length;
        if d <= 0.0 {
            return 0.0;
        }
        let dc = self.toe_stretch();
        if d < dc {
            self.k_tl * (self.k_te * d).exp()
        } else {
            self.linear_stiffness()
        }
    }

    /// Tendon strain `(l_t - l_ts)/l_ts` \[-\] (negative when slack).
    pub fn strain(&self, l_t: f64) -> f64 {
        (l_t - self.slack_length) / self.slack_length
    }

    /// Elastic energy `U_t = ∫_{l_ts}^{l_t} F_t dl` \[J\], closed form: 0 when slack;
    /// `(k_tl/k_te)[(e^{k_te Δ} - 1)/k_te - Δ]` in the toe; above it
    /// `U_t(Δ_c) + F_tc (Δ - Δ_c) + k_s (Δ - Δ_c)²/2`.
    pub fn energy(&self, l_t: f64) -> f64 {
        let d = l_t - self.slack_length;
        if d <= 0.0 {
            return 0.0;
        }
        let dc = self.toe_stretch();
        let toe = |d: f64| (self.k_tl / self.k_te) * ((self.k_te * d).exp_m1() / self.k_te - d);
        if d < dc {
            toe(d)
        } else {
            let e = d - dc;
            toe(dc) + self.f_tc * e + 0.5 * self.linear_stiffness() * e * e
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arm26_biclong() -> Tendon {
        // BIClong: F_o 624.3 N, l_ts 0.2723 m, strain at F_o 0.033
        Tendon::thelen(624.3, 0.2723, 0.033).unwrap()
    }

    /// Thelen's published linear slope is 1.712/ε_0 (normalized force per unit strain);
    /// k_te F_tc + k_tl = (3·0.33/0.609)·e³/(e³-1)/ε_0 = 1.7108/ε_0, so 0.1 % relative
    /// covers Thelen's 4-digit rounding. Also F_t(ε_0) ≈ F_o: 0.33 + 1.712·0.391 = 0.9994.
    #[test]
    fn thelen_tendon_matches_published_slope() {
        let t = arm26_biclong();
        let published = 1.712 / 0.033 * 624.3 / 0.2723;
        assert!((t.linear_stiffness() / published - 1.0).abs() < 1e-3);
        let f = t.force(0.2723 * (1.0 + 0.033));
        assert!(
            (f / 624.3 - 1.0).abs() < 2e-3,
            "F(eps0)/F_o = {}",
            f / 624.3
        );
        // toe ends at 0.609 ε_0 with force 0.33 F_o
        assert!((t.toe_stretch() - 0.609 * 0.033 * 0.2723).abs() < 1e-15);
        assert!((t.force(0.2723 + t.toe_stretch()) - 0.33 * 624.3).abs() < 1e-9);
    }

    /// Continuity at F_tc: force and stiffness limits from both sides agree to
    /// O(step·stiffness) with step 1e-12 m (1e-6 relative is generous for round-off).
    #[test]
    fn force_and_stiffness_continuous_at_f_tc() {
        let t = arm26_biclong();
        let lc = t.slack_length + t.toe_stretch();
        let e = 1e-12;
        assert!((t.force(lc - e) - t.force(lc + e)).abs() < 1e-6 * t.f_tc);
        assert!((t.force(lc) - t.f_tc).abs() < 1e-9 * t.f_tc);
        let (k_lo, k_hi) = (t.stiffness(lc - e), t.stiffness(lc + e));
        assert!((k_lo / k_hi - 1.0).abs() < 1e-6);
        // the toe obeys eq. 1.2 directly: K_t = k_te F + k_tl
        for s in [0.1, 0.5, 0.9] {
            let l = t.slack_length + s * t.toe_stretch();
            let k_eq12 = t.k_te * t.force(l) + t.k_tl;
            assert!((t.stiffness(l) / k_eq12 - 1.0).abs() < 1e-12);
        }
    }

    /// Central differences of force (step 1e-8 m: truncation ~ k' h² ≲ 1e-6 relative of
    /// k, round-off ~ 1e-16 F/h ≲ 1e-6 relative) match `stiffness`; and of energy match force.
    #[test]
    fn stiffness_and_energy_match_finite_differences() {
        let t = arm26_biclong();
        let h = 1e-8;
        for s in [0.2, 0.6, 0.95, 1.3, 3.0] {
            let l = t.slack_length + s * t.toe_stretch();
            let fd = (t.force(l + h) - t.force(l - h)) / (2.0 * h);
            assert!((fd / t.stiffness(l) - 1.0).abs() < 1e-5, "s={s}");
            let fde = (t.energy(l + h) - t.energy(l - h)) / (2.0 * h);
            assert!(
                (fde - t.force(l)).abs() < 1e-5 * t.force(l).max(1.0),
                "s={s}"
            );
        }
    }

    #[test]
    fn slack_tendon_carries_no_force_and_never_pushes() {
        let t = arm26_biclong();
        for l in [0.0, 0.1, 0.2723, 0.2723 - 1e-12] {
            assert_eq!(t.force(l), 0.0);
            assert_eq!(t.energy(l), 0.0);
            assert_eq!(t.stiffness(l), 0.0);
        }
        for k in 0..1000 {
            let l = 0.25 + 0.05 * k as f64 / 1000.0;
            assert!(t.force(l) >= 0.0);
        }
        assert!((t.strain(0.2723 * 1.02) - 0.02).abs() < 1e-14);
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(Tendon::new(0.2, -1.0, 1.0, 1.0).is_err());
        assert!(Tendon::new(f64::NAN, 1.0, 1.0, 1.0).is_err());
        assert!(Tendon::thelen(624.3, 0.27, 0.0).is_err());
        let t = arm26_biclong();
        let ks = t.linear_stiffness();
        assert!(
            Tendon::with_linear_stiffness(
                t.slack_length,
                t.k_te,
                t.k_tl,
                t.f_tc,
                ks * (1.0 + 1e-7)
            )
            .is_ok()
        );
        assert!(matches!(
            Tendon::with_linear_stiffness(t.slack_length, t.k_te, t.k_tl, t.f_tc, ks * 1.01),
            Err(MuscleError::InconsistentTendonStiffness { .. })
        ));
    }
}
