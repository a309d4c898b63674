//! Spearman's ρ and its bootstrap against hand-computed cases.

use sinew_study::stats::{pearson, ranks, spearman, spearman_bootstrap, quantile_sorted};

/// ρ = 1 − 6 Σd² / (n(n² − 1)) without ties: x = 1…5, y = 2 1 4 3 5 gives
/// Σd² = 4, ρ = 1 − 24/120 = 0.8.
#[test]
fn spearman_hand_computed_without_ties() {
    let rho = spearman(&[1.0, 2.0, 3.0, 4.0, 5.0], &[2.0, 1.0, 4.0, 3.0, 5.0]);
    assert!((rho - 0.8).abs() < 1e-15, "{rho}");
}

/// With ties: x = 1 2 2 3 has ranks 1 2.5 2.5 4; y = 1 3 2 4. The Pearson
/// correlation of the ranks by hand: Σ dx dy = 4.5, Σ dx² = 4.5, Σ dy² = 5,
/// ρ = 4.5 / √22.5.
#[test]
fn spearman_hand_computed_with_ties() {
    assert_eq!(ranks(&[1.0, 2.0, 2.0, 3.0]), vec![1.0, 2.5, 2.5, 4.0]);
    let rho = spearman(&[1.0, 2.0, 2.0, 3.0], &[1.0, 3.0, 2.0, 4.0]);
    assert!((rho - 4.5 / 22.5f64.sqrt()).abs() < 1e-15, "{rho}");
    assert!(pearson(&[1.0, 1.0], &[1.0, 2.0]).is_nan(), "constant x: undefined");
}

/// A strictly monotone relation has ρ = ±1 exactly, whatever its shape, and
/// every bootstrap resample too (where defined): the interval is the point.
#[test]
fn monotone_relations_have_unit_rho() {
    let x: Vec<f64> = (0..30).map(|i| (i as f64 * 0.37).sin() * 10.0 + i as f64).collect();
    let up: Vec<f64> = x.iter().map(|v| v.exp()).collect();
    let down: Vec<f64> = x.iter().map(|v| -v.powi(3)).collect();
    let c = spearman_bootstrap(&x, &up, 500, 0.95, 1);
    assert_eq!((c.rho, c.low, c.high), (1.0, 1.0, 1.0));
    let c = spearman_bootstrap(&x, &down, 500, 0.95, 1);
    assert_eq!((c.rho, c.low, c.high), (-1.0, -1.0, -1.0));
}

/// Three pairs x = 1 2 3, y = 1 3 2: all 27 resamples enumerated by hand
/// give the exact bootstrap distribution of ρ; the seeded Monte-Carlo
/// bootstrap's 2.5 % and 97.5 % points must be its atoms there.
#[test]
fn bootstrap_matches_the_enumerated_distribution() {
    let (x, y) = ([1.0, 2.0, 3.0], [1.0, 3.0, 2.0]);
    let mut exact = Vec::new();
    for a in 0..3 {
        for b in 0..3 {
            for c in 0..3 {
                let idx = [a, b, c];
                let r = spearman(&idx.map(|i| x[i]), &idx.map(|i| y[i]));
                if r.is_finite() {
                    exact.push(r);
                }
            }
        }
    }
    exact.sort_by(f64::total_cmp);
    // 3 resamples are one point repeated (undefined); of the 24 others 18
    // hold two distinct points (ρ = +1 for the pairs 1–2 and 1–3, 12 of them;
    // −1 for the pair 2–3, 6) and 6 are permutations (ρ = 0.5).
    assert_eq!(exact.len(), 24);
    assert_eq!(exact.iter().filter(|&&r| r == -1.0).count(), 6);
    assert_eq!(exact.iter().filter(|&&r| r == 0.5).count(), 6);
    let (lo, hi) = (quantile_sorted(&exact, 0.025), quantile_sorted(&exact, 0.975));
    let c = spearman_bootstrap(&x, &y, 20_000, 0.95, 3);
    assert!((c.rho - 0.5).abs() < 1e-15);
    assert_eq!((c.low, c.high), (lo, hi), "exact distribution {exact:?}");
    // A 40 % interval: the 30 % and 70 % points, inside the 0.5 block
    // (probabilities 0.25–0.5) and the 1 block (0.5–1) of the exact
    // distribution; 20 000 resamples put the block edges within ±0.01
    // (3 standard errors), so the points cannot leave their blocks.
    let c40 = spearman_bootstrap(&x, &y, 20_000, 0.4, 3);
    assert_eq!((c40.low, c40.high), (quantile_sorted(&exact, 0.3), quantile_sorted(&exact, 0.7)));
    assert_eq!((c40.low, c40.high), (0.5, 1.0));
    // Seeded: the same interval again, bit for bit.
    let again = spearman_bootstrap(&x, &y, 20_000, 0.95, 3);
    assert_eq!((c.low.to_bits(), c.high.to_bits()), (again.low.to_bits(), again.high.to_bits()));
}

/// Independent noise: the interval covers 0; a noisy increasing relation: it
/// lies above 0. (Fixed seeds make these deterministic; the margins are wide:
/// with n = 200 the interval half-width is about 0.14.)
#[test]
fn intervals_separate_signal_from_noise() {
    let mut g = sinew_study::design::Prng::new(7);
    let x: Vec<f64> = (0..200).map(|_| g.uniform()).collect();
    let noise: Vec<f64> = (0..200).map(|_| g.uniform()).collect();
    let c = spearman_bootstrap(&x, &noise, 1000, 0.95, 1);
    assert!(c.low < 0.0 && c.high > 0.0, "{c:?}");
    let y: Vec<f64> = x.iter().zip(&noise).map(|(a, n)| a + 0.5 * n).collect();
    let c = spearman_bootstrap(&x, &y, 1000, 0.95, 1);
    assert!(c.low > 0.6 && c.low <= c.rho && c.rho <= c.high, "{c:?}");
}
