//! Rank correlation and its bootstrap interval.

use crate::design::Prng;

/// Ranks 1…n of `x`, ties given their average rank (fractional ranking).
pub fn ranks(x: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && x[order[j + 1]] == x[order[i]] {
            j += 1;
        }
        let average = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            r[k] = average;
        }
        i = j + 1;
    }
    r
}

/// Pearson's correlation of two equally long samples; NaN when either is constant or n < 2.
pub fn pearson(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    if x.len() < 2 || x.len() != y.len() {
        return f64::NAN;
    }
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    if sxx == 0.0 || syy == 0.0 { f64::NAN } else { sxy / (sxx * syy).sqrt() }
}

/// Spearman's rank correlation ρ: Pearson's correlation of the ranks
/// (Spearman 1904, *Am. J. Psychol.* 15:72–101), ties at average ranks.
pub fn spearman(x: &[f64], y: &[f64]) -> f64 {
    pearson(&ranks(x), &ranks(y))
}

/// Value at probability `p` of sorted `v` (linear interpolation between order
/// statistics, Hyndman & Fan 1996 type 7).
pub fn quantile_sorted(v: &[f64], p: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    let h = (v.len() - 1) as f64 * p;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    v[lo] + (h - lo as f64) * (v[hi] - v[lo])
}

/// Spearman's ρ with a percentile bootstrap interval (Efron & Tibshirani
/// 1993, *An Introduction to the Bootstrap*, ch. 13).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correlation {
    /// ρ of the whole sample.
    pub rho: f64,
    /// Lower end of the interval.
    pub low: f64,
    /// Upper end of the interval.
    pub high: f64,
    /// Number of pairs.
    pub n: usize,
}

/// ρ of `x` and `y` and its `level` (e.g. 0.95) percentile bootstrap
/// interval from `resamples` resamples of the pairs drawn with `Prng::new(seed)`;
/// resamples in which x or y is constant (ρ undefined) are left out.
pub fn spearman_bootstrap(x: &[f64], y: &[f64], resamples: usize, level: f64, seed: u64) -> Correlation {
    let n = x.len();
    let rho = spearman(x, y);
    let mut rng = Prng::new(seed);
    let mut rhos = Vec::with_capacity(resamples);
    let (mut bx, mut by) = (vec![0.0; n], vec![0.0; n]);
    for _ in 0..resamples {
        for k in 0..n {
            let i = rng.below(n);
            bx[k] = x[i];
            by[k] = y[i];
        }
        let r = spearman(&bx, &by);
        if r.is_finite() {
            rhos.push(r);
        }
    }
    rhos.sort_by(f64::total_cmp);
    let tail = (1.0 - level) / 2.0;
    Correlation { rho, low: quantile_sorted(&rhos, tail), high: quantile_sorted(&rhos, 1.0 - tail), n }
}
