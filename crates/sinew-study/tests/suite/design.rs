//! Designs: the generator against an independent implementation, the normal
//! quantile against published values, grids, factorial counts and the
//! Latin-hypercube stratification.

use sinew_study::design::{self, Distribution, Prng, Sampling, normal_quantile};

/// The first outputs of xoshiro256** seeded by SplitMix64, from an
/// independent Python transcription of the reference C code of Blackman &
/// Vigna (prng.di.unimi.it, `xoshiro256starstar.c`, `splitmix64.c`).
#[test]
fn generator_matches_reference_outputs() {
    let mut g = Prng::new(0);
    assert_eq!([g.next_u64(), g.next_u64(), g.next_u64()], [0x99ec5f36cb75f2b4, 0xbf6e1f784956452a, 0x1a5f849d4933e6e0]);
    let mut g = Prng::new(42);
    assert_eq!([g.next_u64(), g.next_u64(), g.next_u64()], [0x15780b2e0c2ec716, 0x6104d9866d113a7e, 0xae17533239e499a1]);
}

/// Φ⁻¹ at published quantiles (standard normal tables; the values to 16
/// digits as Python's `statistics.NormalDist().inv_cdf` gives them). AS 241
/// claims about 1e-16 relative accuracy: 4e-15 relative allows a few ulps of
/// round-off in the rational functions.
#[test]
fn normal_quantile_matches_tables() {
    let cases: [(f64, f64); 7] = [
        (0.975, 1.959_963_984_540_053_6),
        (0.995, 2.575_829_303_548_9),
        (1e-10, -6.361_340_902_404_056),
        (0.3, -0.524_400_512_708_040_7),
        (0.02, -2.053_748_910_631_822_5),
        (1.0 - 1e-12, 7.034_486_910_047_835_6),
        (0.5, 0.0),
    ];
    for (p, z) in cases {
        let got = normal_quantile(p);
        assert!((got - z).abs() <= 4e-15 * z.abs().max(1.0), "Φ⁻¹({p}) = {got}, expected {z}");
    }
}

#[test]
fn grids_include_both_ends() {
    assert_eq!(design::grid(1.0, 2.0, 5, false), vec![1.0, 1.25, 1.5, 1.75, 2.0]);
    let g = design::grid(1.0, 1000.0, 4, true);
    assert_eq!(g.len(), 4);
    assert_eq!((g[0], g[3]), (1.0, 1000.0));
    // Equal ratios: 10 each, to round-off of exp/ln (a few ulps).
    assert!((g[1] - 10.0).abs() < 1e-12 && (g[2] - 100.0).abs() < 1e-10, "{g:?}");
    assert_eq!(design::grid(3.0, 7.0, 1, false), vec![3.0]);
}

#[test]
fn factorial_counts_and_order() {
    let rows = design::factorial(&[vec![1.0, 2.0, 3.0], vec![10.0, 20.0], vec![5.0, 6.0, 7.0, 8.0]]);
    assert_eq!(rows.len(), 3 * 2 * 4);
    assert_eq!(rows[0], vec![1.0, 10.0, 5.0]);
    assert_eq!(rows[1], vec![1.0, 10.0, 6.0], "the last parameter varies fastest");
    assert_eq!(rows[4], vec![1.0, 20.0, 5.0]);
    assert_eq!(rows[23], vec![3.0, 20.0, 8.0]);
    let mut unique = rows.clone();
    unique.sort_by(|a, b| a.partial_cmp(b).unwrap());
    unique.dedup();
    assert_eq!(unique.len(), 24, "every combination once");
}

/// McKay et al.'s defining property: in every dimension, the n samples fall
/// one into each of the n equal-probability strata.
#[test]
fn latin_hypercube_has_one_sample_per_stratum() {
    for (n, dims, seed) in [(1, 1, 0), (7, 3, 1), (64, 4, 2), (500, 2, 99)] {
        let p = design::probabilities(&mut Prng::new(seed), Sampling::LatinHypercube, dims, n);
        assert_eq!(p.len(), dims);
        for dim in &p {
            let mut strata: Vec<usize> = dim.iter().map(|&u| (u * n as f64).floor() as usize).collect();
            assert!(dim.iter().all(|&u| u > 0.0 && u < 1.0));
            strata.sort_unstable();
            assert_eq!(strata, (0..n).collect::<Vec<_>>(), "n = {n}");
        }
        // Through a distribution's quantile the strata stay (the quantile is monotone):
        let d = Distribution::Normal { mean: 3.0, sd: 0.5 };
        for dim in &p {
            let x: Vec<f64> = dim.iter().map(|&u| d.quantile(u)).collect();
            let mut edges: Vec<f64> = (1..n).map(|k| d.quantile(k as f64 / n as f64)).collect();
            edges.push(f64::INFINITY);
            let mut strata: Vec<usize> = x.iter().map(|&v| edges.iter().position(|&e| v < e).unwrap()).collect();
            strata.sort_unstable();
            assert_eq!(strata, (0..n).collect::<Vec<_>>());
        }
    }
}

#[test]
fn samples_are_reproducible_and_seed_dependent() {
    let a = design::probabilities(&mut Prng::new(5), Sampling::LatinHypercube, 3, 20);
    let b = design::probabilities(&mut Prng::new(5), Sampling::LatinHypercube, 3, 20);
    let c = design::probabilities(&mut Prng::new(6), Sampling::LatinHypercube, 3, 20);
    let bits = |v: &Vec<Vec<f64>>| v.iter().flatten().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a), bits(&b));
    assert_ne!(bits(&a), bits(&c));
    let r = design::probabilities(&mut Prng::new(5), Sampling::Random, 1, 20);
    assert_ne!(bits(&r), bits(&a[..1].to_vec()));
}

/// Random uniform samples: mean 1/2 and variance 1/12; 100 000 samples give a
/// standard error of 0.0009 on the mean, so 0.005 is > 5 standard errors.
#[test]
fn uniform_samples_have_the_uniform_moments() {
    let mut g = Prng::new(11);
    let n = 100_000;
    let u: Vec<f64> = (0..n).map(|_| g.uniform()).collect();
    let mean = u.iter().sum::<f64>() / n as f64;
    let var = u.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n as f64;
    assert!((mean - 0.5).abs() < 0.005 && (var - 1.0 / 12.0).abs() < 0.002, "mean {mean}, variance {var}");
}

/// Log-normal: the median and σ of ln X (exact at the quantiles).
#[test]
fn log_normal_quantiles() {
    let d = Distribution::LogNormal { median: 2.0, sigma: 0.3 };
    assert_eq!(d.quantile(0.5), 2.0);
    let z: f64 = 1.959_963_984_540_053_6;
    assert!((d.quantile(0.975) - 2.0 * (0.3 * z).exp()).abs() < 1e-14);
    assert!(Distribution::Normal { mean: 0.0, sd: 0.0 }.check().is_err());
}
