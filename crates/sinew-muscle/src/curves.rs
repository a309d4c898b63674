//! Normalized Hill-muscle curves of section 1 of the paper: active force-length
//! `f_l(l~)`, passive force-length `f_pe(l~)` and force-velocity `f_v(v~)`, each
//! either Thelen's (2003) analytic form or a tabulated natural cubic spline.
//!
//! Arguments: `l~ = l_m / l_o` \[-\]; `v~ = l̇_m / (v_max l_o)` \[-\], negative when the
//! fiber shortens. Values are forces normalized by `F_o` \[-\].
//!
//! Thelen, D.G. (2003) "Adjustment of muscle mechanics model parameters to simulate
//! dynamic contractions in older adults", J. Biomech. Eng. 125:70-77 (as coded in
//! OpenSim's `Thelen2003Muscle`).

use serde::{Deserialize, Serialize};

use crate::error::{MuscleError, finite, positive};
use crate::spline::NaturalCubicSpline;

/// Thelen 2003 active force-length Gaussian, `f_l(l~) = exp(-(l~ - 1)² / γ)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThelenActiveForceLength {
    /// Shape factor γ \[-\] (Thelen 2003 eq. 3; `KshapeActive`: 0.45 default, 0.5 in arm26).
    pub gamma: f64,
}

impl Default for ThelenActiveForceLength {
    /// γ = 0.45 (Thelen 2003).
    fn default() -> Self {
        Self { gamma: 0.45 }
    }
}

impl ThelenActiveForceLength {
    /// γ = 0.5, as in OpenSim's arm26 model.
    pub const ARM26: Self = Self { gamma: 0.5 };

    /// Requires γ finite and > 0.
    pub fn validate(&self) -> Result<(), MuscleError> {
        positive("active_force_length.gamma", self.gamma).map(|_| ())
    }
}

/// Active force-length relation `f_l(l~)` \[-\].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActiveForceLength {
    /// Thelen 2003 Gaussian.
    Thelen(ThelenActiveForceLength),
    /// Natural cubic spline through tabulated `(l~, f_l)`.
    Spline(NaturalCubicSpline),
}

impl Default for ActiveForceLength {
    fn default() -> Self {
        Self::Thelen(ThelenActiveForceLength::default())
    }
}

impl ActiveForceLength {
    /// Checks the parameters (splines are validated when built).
    pub fn validate(&self) -> Result<(), MuscleError> {
        match self {
            Self::Thelen(p) => p.validate(),
            Self::Spline(_) => Ok(()),
        }
    }

    /// `f_l(l~)` \[-\], `l~ = l_m / l_o`.
    pub fn eval(&self, l: f64) -> f64 {
        match self {
            Self::Thelen(p) => (-(l - 1.0).powi(2) / p.gamma).exp(),
            Self::Spline(s) => s.eval(l),
        }
    }
}

/// Thelen 2003 passive fiber force-length exponential,
/// `f_pe(l~) = (exp(k_pe (l~ - 1)/e0) - 1) / (exp(k_pe) - 1)` for `l~ > 1`, 0 otherwise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThelenPassiveForceLength {
    /// Exponential shape factor `k_pe` \[-\] (Thelen 2003 eq. 2; `KshapePassive`: 5, arm26 4).
    pub k_pe: f64,
    /// Passive fiber strain at `F_pe = F_o`, `e0` \[-\] (Thelen 2003 eq. 2; `FmaxMuscleStrain` 0.6).
    pub e0: f64,
}

impl Default for ThelenPassiveForceLength {
    /// `k_pe = 5`, `e0 = 0.6` (Thelen 2003 young adults).
    fn default() -> Self {
        Self { k_pe: 5.0, e0: 0.6 }
    }
}

impl ThelenPassiveForceLength {
    /// `k_pe = 4`, `e0 = 0.6`, as in OpenSim's arm26 model.
    pub const ARM26: Self = Self { k_pe: 4.0, e0: 0.6 };

    /// Requires `k_pe` and `e0` finite and > 0.
    pub fn validate(&self) -> Result<(), MuscleError> {
        positive("passive_force_length.k_pe", self.k_pe)?;
        positive("passive_force_length.e0", self.e0)?;
        Ok(())
    }
}

/// Passive fiber force-length relation `f_pe(l~) = F_pe / F_o` \[-\].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PassiveForceLength {
    /// Thelen 2003 exponential (zero below optimal length).
    Thelen(ThelenPassiveForceLength),
    /// Natural cubic spline through tabulated `(l~, f_pe)`, used as given (including
    /// below `l~ = 1` and in the linear extension).
    Spline(NaturalCubicSpline),
}

impl Default for PassiveForceLength {
    fn default() -> Self {
        Self::Thelen(ThelenPassiveForceLength::default())
    }
}

impl PassiveForceLength {
    /// Checks the parameters (splines are validated when built).
    pub fn validate(&self) -> Result<(), MuscleError> {
        match self {
            Self::Thelen(p) => p.validate(),
            Self::Spline(_) => Ok(()),
        }
    }

    /// `f_pe(l~)` \[-\].
    pub fn eval(&self, l: f64) -> f64 {
        self.eval_normalized(l, self.normalization())
    }

    /// The normalization [`PassiveForceLength::eval_normalized`] divides by:
    /// `exp(k_pe) - 1` (Thelen), 1 (spline, unused).
    pub fn normalization(&self) -> f64 {
        match self {
            Self::Thelen(p) => p.k_pe.exp_m1(),
            Self::Spline(_) => 1.0,
        }
    }

    /// [`PassiveForceLength::eval`] given `norm` = [`PassiveForceLength::normalization`]
    /// (bitwise the same value), so that the constant `exp(k_pe) - 1` of Thelen's
    /// `f_pe = (exp(k_pe (l~ - 1)/e0) - 1)/(exp(k_pe) - 1)` is taken once per model.
    #[inline]
    pub fn eval_normalized(&self, l: f64, norm: f64) -> f64 {
        match self {
            Self::Thelen(p) => {
                if l > 1.0 {
                    (p.k_pe * (l - 1.0) / p.e0).exp_m1() / norm
                } else {
                    0.0
                }
            }
            Self::Spline(s) => s.eval(l),
        }
    }

    /// Normalized elastic energy `E(l~) = ∫_1^{l~} f_pe(s) ds` \[-\]; the passive fiber
    /// energy is `U_pe = F_o l_o E(l_m/l_o)` \[J\], so that `dU_pe/dl_m = F_pe`.
    ///
    /// Thelen: `E = [(e0/k_pe)(exp(k_pe(l~-1)/e0) - 1) - (l~ - 1)] / (exp(k_pe) - 1)`
    /// for `l~ > 1`, 0 otherwise. Spline: exact integral of the cubic pieces.
    pub fn energy(&self, l: f64) -> f64 {
        match self {
            Self::Thelen(p) => {
                if l > 1.0 {
                    let z = p.k_pe * (l - 1.0) / p.e0;
                    ((p.e0 / p.k_pe) * z.exp_m1() - (l - 1.0)) / p.k_pe.exp_m1()
                } else {
                    0.0
                }
            }
            Self::Spline(s) => s.integral(1.0, l),
        }
    }
}

/// Thelen 2003 force-velocity relation, inverted to give force from velocity.
///
/// Concentric (`-1 ≤ v~ ≤ 0`): `f_v = (1 + v~) / (1 - v~/A_f)`; `f_v = 0` for `v~ < -1`.
/// Eccentric (`v~ > 0`): `f_v = (c F_len v~ + F_len - 1) / (c v~ + F_len - 1)`,
/// `c = 2 + 2/A_f`. Both give `f_v(0) = 1`; `f_v → F_len` as `v~ → ∞`. As in Thelen,
/// the slope at `v~ = 0` jumps from `1 + 1/A_f` (concentric) to `2 + 2/A_f`.
///
/// Thelen scales `v_max` by `(0.25 + 0.75 a)`; that activation dependence is dropped
/// here because the paper's `F_act = a F_o f_l f_v` is separable in `a`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ThelenForceVelocity {
    /// Hill curvature constant `A_f` \[-\] (Thelen 2003 eq. 6; 0.25 default, 0.3 arm26).
    pub af: f64,
    /// Maximum normalized eccentric force `F_len` \[-\] (Thelen 2003 eq. 7; 1.4 default, 1.8 arm26).
    pub flen: f64,
}

impl Default for ThelenForceVelocity {
    /// `A_f = 0.25`, `F_len = 1.4` (Thelen 2003).
    fn default() -> Self {
        Self {
            af: 0.25,
            flen: 1.4,
        }
    }
}

impl ThelenForceVelocity {
    /// `A_f = 0.3`, `F_len = 1.8`, as in OpenSim's arm26 model.
    pub const ARM26: Self = Self { af: 0.3, flen: 1.8 };

    /// Requires `A_f > 0` and `F_len > 1` (the eccentric branch needs `F_len - 1 > 0`).
    pub fn validate(&self) -> Result<(), MuscleError> {
        positive("force_velocity.af", self.af)?;
        finite("force_velocity.flen", self.flen)?;
        if self.flen <= 1.0 {
            return Err(MuscleError::OutOfRange {
                parameter: "force_velocity.flen",
                expected: "> 1",
                found: self.flen,
            });
        }
        Ok(())
    }
}

/// Force-velocity relation `f_v(v~)` \[-\], `v~ = l̇_m / (v_max l_o)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ForceVelocity {
    /// Thelen 2003, inverted for force.
    Thelen(ThelenForceVelocity),
    /// Natural cubic spline through tabulated `(v~, f_v)`.
    Spline(NaturalCubicSpline),
}

impl Default for ForceVelocity {
    fn default() -> Self {
        Self::Thelen(ThelenForceVelocity::default())
    }
}

impl ForceVelocity {
    /// Checks the parameters (splines are validated when built).
    pub fn validate(&self) -> Result<(), MuscleError> {
        match self {
            Self::Thelen(p) => p.validate(),
            Self::Spline(_) => Ok(()),
        }
    }

    /// `f_v(v~)` \[-\].
    pub fn eval(&self, v: f64) -> f64 {
        match self {
            Self::Thelen(p) => {
                if v < -1.0 {
                    0.0
                } else if v <= 0.0 {
                    (1.0 + v) / (1.0 - v / p.af)
                } else {
                    let c = 2.0 + 2.0 / p.af;
                    (c * p.flen * v + p.flen - 1.0) / (c * v + p.flen - 1.0)
                }
            }
            Self::Spline(s) => s.eval(v),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values typed from Thelen's formulas; only round-off separates them (1e-14).
    #[test]
    fn active_force_length_is_thelen_gaussian() {
        let f = ActiveForceLength::Thelen(ThelenActiveForceLength::ARM26);
        assert!((f.eval(1.0) - 1.0).abs() < 1e-15);
        assert!((f.eval(1.5) - (-0.5f64).exp()).abs() < 1e-14); // 0.25/0.5
        assert!((f.eval(0.5) - (-0.5f64).exp()).abs() < 1e-14);
        let d = ActiveForceLength::default();
        assert!((d.eval(1.3) - (-0.09f64 / 0.45).exp()).abs() < 1e-14);
    }

    /// `f_pe(1 + e0) = 1` by construction of Thelen's normalisation; `f_pe = 0` at and
    /// below optimal length; typed values at l~ = 1.3 with k_pe = 4: (e² - 1)/(e⁴ - 1).
    #[test]
    fn passive_force_length_is_thelen_exponential() {
        let f = PassiveForceLength::Thelen(ThelenPassiveForceLength::ARM26);
        assert_eq!(f.eval(0.8), 0.0);
        assert_eq!(f.eval(1.0), 0.0);
        assert!((f.eval(1.6) - 1.0).abs() < 1e-14);
        let e = std::f64::consts::E;
        assert!((f.eval(1.3) - (e * e - 1.0) / (e.powi(4) - 1.0)).abs() < 1e-14);
    }

    /// Passive energy: the closed form against its definition ∫_1^l f_pe, by composite
    /// Simpson with 2000 panels (error ~ h⁴ f'''' ≲ 1e-12 here), and its derivative
    /// equals f_pe (central difference, step 1e-6: truncation ~1e-12, round-off ~1e-10).
    #[test]
    fn passive_energy_is_integral_of_force() {
        for f in [
            PassiveForceLength::Thelen(ThelenPassiveForceLength::ARM26),
            PassiveForceLength::Thelen(ThelenPassiveForceLength::default()),
            PassiveForceLength::Spline(
                NaturalCubicSpline::new(vec![1.0, 1.2, 1.4, 1.6], vec![0.0, 0.1, 0.4, 1.0])
                    .unwrap(),
            ),
        ] {
            let l = 1.55;
            let n = 2000;
            let h = (l - 1.0) / n as f64;
            let mut acc = f.eval(1.0) + f.eval(l);
            for k in 1..n {
                acc += if k % 2 == 1 { 4.0 } else { 2.0 } * f.eval(1.0 + k as f64 * h);
            }
            assert!((f.energy(l) - acc * h / 3.0).abs() < 1e-11, "{f:?}");
            let e = 1e-6;
            let fd = (f.energy(1.3 + e) - f.energy(1.3 - e)) / (2.0 * e);
            assert!((fd - f.eval(1.3)).abs() < 1e-8);
        }
        let t = PassiveForceLength::default();
        assert_eq!(t.energy(0.9), 0.0);
    }

    /// f_v(0) = 1, f_v(-1) = 0, f_v(v~ < -1) = 0, f_v → F_len as v~ → ∞ (error
    /// (F_len-1)²/(c v~) ~ 1e-9 at v~ = 1e8), and typed interior values.
    #[test]
    fn force_velocity_is_thelen() {
        let p = ThelenForceVelocity::ARM26;
        let f = ForceVelocity::Thelen(p);
        assert!((f.eval(0.0) - 1.0).abs() < 1e-15);
        assert!((f.eval(1e-12) - 1.0).abs() < 1e-10);
        assert!(f.eval(-1.0).abs() < 1e-15);
        assert_eq!(f.eval(-2.0), 0.0);
        assert!((f.eval(1e8) - 1.8).abs() < 1e-7);
        // concentric, v~ = -0.5: 0.5 / (1 + 0.5/0.3)
        assert!((f.eval(-0.5) - 0.5 / (1.0 + 0.5 / 0.3)).abs() < 1e-14);
        // eccentric, v~ = 0.1: c = 2 + 2/0.3
        let c = 2.0 + 2.0 / 0.3;
        assert!((f.eval(0.1) - (c * 1.8 * 0.1 + 0.8) / (c * 0.1 + 0.8)).abs() < 1e-14);
        // Thelen's eccentric law, solved for velocity: v~ = (F-1)(Flen-1)/(c (Flen - F)).
        let force = f.eval(0.37);
        let v_back = (force - 1.0) * 0.8 / (c * (1.8 - force));
        assert!((v_back - 0.37).abs() < 1e-12);
        // and the concentric law v~ = (F - 1)/(1 + F/Af)
        let force = f.eval(-0.37);
        assert!(((force - 1.0) / (1.0 + force / 0.3) + 0.37).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_parameters() {
        assert!(ThelenActiveForceLength { gamma: 0.0 }.validate().is_err());
        assert!(
            ThelenActiveForceLength { gamma: f64::NAN }
                .validate()
                .is_err()
        );
        assert!(
            ThelenPassiveForceLength {
                k_pe: 4.0,
                e0: -0.1
            }
            .validate()
            .is_err()
        );
        assert!(matches!(
            ThelenForceVelocity { af: 0.3, flen: 1.0 }.validate(),
            Err(MuscleError::OutOfRange {
                parameter: "force_velocity.flen",
                ..
            })
        ));
        assert!(
            ThelenForceVelocity {
                af: f64::INFINITY,
                flen: 1.8
            }
            .validate()
            .is_err()
        );
    }

    #[test]
    fn curves_deserialize() {
        let f: ForceVelocity = serde_json::from_str(r#"{"thelen":{"af":0.3,"flen":1.8}}"#).unwrap();
        assert_eq!(f, ForceVelocity::Thelen(ThelenForceVelocity::ARM26));
        let s: ActiveForceLength =
            serde_json::from_str(r#"{"spline":{"x":[0.5,1.0,1.5],"y":[0.0,1.0,0.0]}}"#).unwrap();
        assert!((s.eval(1.0) - 1.0).abs() < 1e-15);
    }
}
