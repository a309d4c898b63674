//! Designs: grids, seeded random and Latin-hypercube samples.
//!
//! The generator is xoshiro256** (Blackman & Vigna 2021, *ACM Trans. Math.
//! Softw.* 47(4):36) seeded by SplitMix64 (Steele, Lea & Flood 2014, OOPSLA),
//! written here so a study's samples are the same bits on every platform and
//! in every version. Normal samples are the inverse normal CDF of uniform
//! ones (Wichura 1988, Algorithm AS 241, *Applied Statistics* 37:477–484),
//! which keeps Latin-hypercube strata intact under every distribution.

use serde::Deserialize;

/// xoshiro256** seeded by SplitMix64: a small, fast, reproducible generator.
#[derive(Debug, Clone)]
pub struct Prng {
    s: [u64; 4],
}

impl Prng {
    /// The generator for `seed` (any value, 0 included).
    pub fn new(seed: u64) -> Self {
        let mut x = seed;
        let mut next = || {
            x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        Prng { s: [next(), next(), next(), next()] }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform on the open interval (0, 1): 53 random bits, offset by half a unit.
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform integer in `0..n` (Lemire's multiply-shift; the bias is below 2⁻⁶⁴·n).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }

    /// A uniformly random permutation of `0..n` (Fisher–Yates).
    pub fn permutation(&mut self, n: usize) -> Vec<usize> {
        let mut p: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            let j = self.below(i + 1);
            p.swap(i, j);
        }
        p
    }
}

/// Inverse of the standard normal CDF, Φ⁻¹(p) for 0 < p < 1 (Wichura's
/// AS 241 PPND16, relative error about 1e-16).
pub fn normal_quantile(p: f64) -> f64 {
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180625 - q * q;
        return q * poly(&A, r) / poly(&B, r);
    }
    let r = if q < 0.0 { p } else { 1.0 - p };
    let r = (-r.ln()).sqrt();
    let x = if r <= 5.0 { poly(&C, r - 1.6) / poly(&D, r - 1.6) } else { poly(&E, r - 5.0) / poly(&F, r - 5.0) };
    if q < 0.0 { -x } else { x }
}

/// Σ c[k] x^k by Horner's rule.
fn poly(c: &[f64; 8], x: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &ck| acc * x + ck)
}

const A: [f64; 8] = [3.387_132_872_796_366_5, 133.141_667_891_784_38, 1_971.590_950_306_551_3, 13_731.693_765_509_461, 45_921.953_931_549_87, 67_265.770_927_008_7, 33_430.575_583_588_13, 2_509.080_928_730_122_7];
const B: [f64; 8] = [1.0, 42.313_330_701_600_91, 687.187_007_492_057_9, 5_394.196_021_424_751, 21_213.794_301_586_597, 39_307.895_800_092_71, 28_729.085_735_721_943, 5_226.495_278_852_545];
const C: [f64; 8] = [1.423_437_110_749_683_5, 4.630_337_846_156_546, 5.769_497_221_460_691, 3.647_848_324_763_204_5, 1.270_458_252_452_368_4, 0.241_780_725_177_450_6, 0.022_723_844_989_269_184, 7.745_450_142_783_414e-4];
const D: [f64; 8] = [1.0, 2.053_191_626_637_759, 1.676_384_830_183_803_8, 0.689_767_334_985_100_1, 0.148_103_976_427_480_08, 0.015_198_666_563_616_457, 5.475_938_084_995_345e-4, 1.050_750_071_644_416_9e-9];
const E: [f64; 8] = [6.657_904_643_501_103, 5.463_784_911_164_114, 1.784_826_539_917_291_3, 0.296_560_571_828_504_9, 0.026_532_189_526_576_124, 0.001_242_660_947_388_078_4, 2.711_555_568_743_487_6e-5, 2.010_334_399_292_288e-7];
const F: [f64; 8] = [1.0, 0.599_832_206_555_888, 0.136_929_880_922_735_8, 0.014_875_361_290_850_615, 7.868_691_311_456_133e-4, 1.846_318_317_510_054_8e-5, 1.421_511_758_316_446e-7, 2.044_263_103_389_939_8e-15];

/// A distribution to sample a parameter from (study file `distribution:`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Distribution {
    /// Uniform on [`low`, `high`].
    Uniform {
        /// Lower end.
        low: f64,
        /// Upper end.
        high: f64,
    },
    /// Normal with mean `mean` and standard deviation `sd`.
    Normal {
        /// Mean.
        mean: f64,
        /// Standard deviation, > 0.
        sd: f64,
    },
    /// Log-normal: `median · exp(sigma · Z)`, Z standard normal (so ln X has
    /// mean ln(median) and standard deviation `sigma`).
    LogNormal {
        /// Median, > 0.
        median: f64,
        /// Standard deviation of ln X, > 0.
        sigma: f64,
    },
}

impl Distribution {
    /// The quantile at probability `p` ∈ (0, 1).
    pub fn quantile(&self, p: f64) -> f64 {
        match *self {
            Distribution::Uniform { low, high } => low + (high - low) * p,
            Distribution::Normal { mean, sd } => mean + sd * normal_quantile(p),
            Distribution::LogNormal { median, sigma } => median * (sigma * normal_quantile(p)).exp(),
        }
    }

    /// Why the parameters are unusable, if they are.
    pub fn check(&self) -> Result<(), String> {
        let finite = |xs: &[f64]| xs.iter().all(|x| x.is_finite());
        match *self {
            Distribution::Uniform { low, high } if !finite(&[low, high]) || low > high => Err(format!("uniform low {low} ≤ high {high}, both finite")),
            Distribution::Normal { mean, sd } if !finite(&[mean, sd]) || sd <= 0.0 => Err(format!("normal with finite mean {mean} and sd {sd} > 0")),
            Distribution::LogNormal { median, sigma } if !finite(&[median, sigma]) || median <= 0.0 || sigma <= 0.0 => {
                Err(format!("log_normal with median {median} > 0 and sigma {sigma} > 0"))
            }
            _ => Ok(()),
        }
    }
}

/// How samples are drawn (study file `sampling:`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sampling {
    /// Independent uniform probabilities.
    Random,
    /// Latin hypercube (McKay, Beckman & Conover 1979, *Technometrics*
    /// 21:239–245): in every dimension each of the `n` equal-probability
    /// strata holds exactly one sample.
    #[default]
    LatinHypercube,
}

/// `n` probabilities per dimension for `dims` dimensions, `p[d][i]` ∈ (0, 1).
/// Dimensions are drawn one after the other from `rng`.
pub fn probabilities(rng: &mut Prng, sampling: Sampling, dims: usize, n: usize) -> Vec<Vec<f64>> {
    (0..dims)
        .map(|_| match sampling {
            Sampling::Random => (0..n).map(|_| rng.uniform()).collect(),
            Sampling::LatinHypercube => {
                let perm = rng.permutation(n);
                perm.iter().map(|&k| (k as f64 + rng.uniform()) / n as f64).collect()
            }
        })
        .collect()
}

/// `steps` equally spaced values from `from` to `to` (both included); on a
/// log scale when `log` (then both ends must be > 0).
pub fn grid(from: f64, to: f64, steps: usize, log: bool) -> Vec<f64> {
    if steps == 1 {
        return vec![from];
    }
    (0..steps)
        .map(|k| {
            let f = k as f64 / (steps - 1) as f64;
            if k == steps - 1 {
                to
            } else if log {
                (from.ln() + (to.ln() - from.ln()) * f).exp()
            } else {
                from + (to - from) * f
            }
        })
        .collect()
}

/// The rows of a full-factorial design over per-parameter value lists: the
/// last parameter varies fastest.
pub fn factorial(levels: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let mut rows = vec![Vec::new()];
    for values in levels {
        rows = rows.into_iter().flat_map(|r| values.iter().map(move |&v| [r.clone(), vec![v]].concat())).collect();
    }
    rows
}
