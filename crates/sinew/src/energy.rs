//! How the elastic strain energy of a run splits between the skeleton and the musculotendon
//! units, the paper's closing point: from the `energy.bone_strain` (bones, `½ q_fᵀ K q_f`),
//! `energy.tendon` (`∫ F_t dl_t`) and `energy.fiber` (passive fiber, `F_o l_o ∫ f_pe`)
//! columns of the output samples (`docs/outputs.md`). One definition for `summary.json`
//! (`energy_split`) and the live `sinew-strain-monitor`, so both report the same numbers for
//! the same samples.

use serde::{Deserialize, Serialize};

/// Elastic strain energy, skeleton against musculotendon units (tendon + passive fiber), over
/// a sequence of samples fed to [`EnergySplit::observe`] in time order.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergySplit {
    /// Bone strain energy at the last sample [J].
    pub bone: f64,
    /// Tendon strain energy at the last sample [J].
    pub tendon: f64,
    /// Passive fiber energy at the last sample [J].
    pub fiber: f64,
    /// Share of the skeleton in the elastic energy at the last sample,
    /// `bone / (bone + tendon + fiber)` (0 when all three are 0) [-].
    pub bone_share: f64,
    /// Largest bone strain energy over the samples [J].
    pub peak_bone: f64,
    /// Largest tendon strain energy [J].
    pub peak_tendon: f64,
    /// Largest passive fiber energy [J].
    pub peak_fiber: f64,
    /// `∫ bone dt` over the samples, trapezoidal rule [J s].
    pub integral_bone: f64,
    /// `∫ (tendon + fiber) dt`, trapezoidal rule [J s].
    pub integral_musculotendon: f64,
    /// The skeleton's share of the time integrals,
    /// `integral_bone / (integral_bone + integral_musculotendon)` [-].
    pub bone_share_of_integral: f64,
    /// Time of the last sample observed [s].
    #[serde(skip)]
    last_time: Option<f64>,
}

/// `bone / (bone + mtu)`, 0 when both are 0.
fn share(bone: f64, mtu: f64) -> f64 {
    if bone + mtu > 0.0 { bone / (bone + mtu) } else { 0.0 }
}

impl EnergySplit {
    /// Take in the sample at time `t` [s]: bone, tendon and passive fiber energies [J].
    pub fn observe(&mut self, t: f64, bone: f64, tendon: f64, fiber: f64) {
        if let Some(t0) = self.last_time {
            // Trapezoid with the previous sample.
            let dt = t - t0;
            self.integral_bone += 0.5 * dt * (bone + self.bone);
            self.integral_musculotendon += 0.5 * dt * (tendon + fiber + self.tendon + self.fiber);
        }
        self.bone = bone;
        self.tendon = tendon;
        self.fiber = fiber;
        self.peak_bone = self.peak_bone.max(bone);
        self.peak_tendon = self.peak_tendon.max(tendon);
        self.peak_fiber = self.peak_fiber.max(fiber);
        self.bone_share = share(bone, tendon + fiber);
        self.bone_share_of_integral = share(self.integral_bone, self.integral_musculotendon);
        self.last_time = Some(t);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Linear energies sampled at uneven times: the trapezoidal rule integrates them exactly.
    #[test]
    fn trapezoid_is_exact_for_linear_energies_and_shares_add_up() {
        let mut e = EnergySplit::default();
        let ts = [0.0, 0.1, 0.25, 0.7, 1.0];
        for &t in &ts {
            e.observe(t, 2.0 * t, 1.0 + t, 3.0);
        }
        // ∫₀¹ 2t dt = 1, ∫₀¹ (1 + t + 3) dt = 4.5
        assert!((e.integral_bone - 1.0).abs() < 1e-15);
        assert!((e.integral_musculotendon - 4.5).abs() < 1e-14);
        assert!((e.bone_share_of_integral - 1.0 / 5.5).abs() < 1e-15);
        assert_eq!((e.bone, e.tendon, e.fiber), (2.0, 2.0, 3.0));
        assert!((e.bone_share - 2.0 / 7.0).abs() < 1e-15);
        assert_eq!((e.peak_bone, e.peak_tendon, e.peak_fiber), (2.0, 2.0, 3.0));
        // No energy at all: shares are 0, not NaN.
        let mut z = EnergySplit::default();
        z.observe(0.0, 0.0, 0.0, 0.0);
        z.observe(1.0, 0.0, 0.0, 0.0);
        assert_eq!((z.bone_share, z.bone_share_of_integral), (0.0, 0.0));
    }
}
