//! Intervals over repeated runs, for comparing methods: Wilson intervals of success counts, percentile
//! bootstrap intervals of means, and paired comparisons (same speeds, same seeds) with the share of
//! runs each side wins, an exact sign test and whether the difference is significant.
//!
//! Every interval is at 95 %. The bootstrap is seeded: the same values and seed give the same interval.

use rand_chacha::ChaCha8Rng;
use rand_core::{Rng, SeedableRng};
use serde::Serialize;

use crate::stats::quantile;

/// The standard normal's 97.5 % point: the half-width of a 95 % interval in standard errors.
const Z95: f64 = 1.959_963_984_540_054;

/// A closed interval [low, high].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Interval {
    /// Lower end.
    pub low: f64,
    /// Upper end.
    pub high: f64,
}

impl Interval {
    /// Whether `x` lies in the interval.
    pub fn contains(&self, x: f64) -> bool {
        self.low <= x && x <= self.high
    }
}

/// Why an interval could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IntervalError {
    /// No values (or no runs).
    #[error("no runs to compute an interval over")]
    Empty,
    /// More successes than runs.
    #[error("{successes} successes out of {runs} runs")]
    Count {
        /// Successes.
        successes: u32,
        /// Runs.
        runs: u32,
    },
    /// A value that is NaN or infinite, by index.
    #[error("value {index} is {value}, not a finite number")]
    NonFinite {
        /// Index of the value.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The two sides of a paired comparison differ in length.
    #[error("a paired comparison needs as many runs on each side ({0} and {1})")]
    Unpaired(usize, usize),
}

/// The 95 % Wilson score interval of a success rate from `successes` of `runs`.
pub fn wilson(successes: u32, runs: u32) -> Result<Interval, IntervalError> {
    if runs == 0 {
        return Err(IntervalError::Empty);
    }
    if successes > runs {
        return Err(IntervalError::Count { successes, runs });
    }
    let n = f64::from(runs);
    let p = f64::from(successes) / n;
    let z2 = Z95 * Z95;
    let centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
    let half = Z95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt() / (1.0 + z2 / n);
    // The ends are exactly 0 with no success and 1 with no failure (the formula's rounding aside).
    let low = if successes == 0 { 0.0 } else { (centre - half).max(0.0) };
    let high = if successes == runs { 1.0 } else { (centre + half).min(1.0) };
    Ok(Interval { low, high })
}

fn check(values: &[f64]) -> Result<(), IntervalError> {
    if values.is_empty() {
        return Err(IntervalError::Empty);
    }
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(IntervalError::NonFinite { index, value: values[index] }),
        None => Ok(()),
    }
}

/// The mean of `values` and its 95 % percentile bootstrap interval from `resamples` resamples drawn
/// with the seed `seed`.
pub fn bootstrap_mean(values: &[f64], resamples: usize, seed: u64) -> Result<(f64, Interval), IntervalError> {
    check(values)?;
    let n = values.len();
    let mean = values.iter().sum::<f64>() / n as f64;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut means: Vec<f64> = (0..resamples.max(1))
        .map(|_| (0..n).map(|_| values[(rng.next_u64() % n as u64) as usize]).sum::<f64>() / n as f64)
        .collect();
    means.sort_by(f64::total_cmp);
    Ok((mean, Interval { low: quantile(&means, 0.025), high: quantile(&means, 0.975) }))
}

/// Method A against method B over the same runs (run i of each on the same speed and seed), for a
/// quantity where lower is better (J_e, CoT, STB).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PairedComparison {
    /// Pairs compared.
    pub runs: usize,
    /// Mean of A − B.
    pub mean_difference: f64,
    /// 95 % bootstrap interval of the mean of A − B.
    pub interval: Interval,
    /// Runs in which A was lower.
    pub a_wins: usize,
    /// Runs in which B was lower.
    pub b_wins: usize,
    /// Runs with equal values.
    pub ties: usize,
    /// Two-sided exact sign test over the runs that are not ties (1 with none).
    pub sign_test_p: f64,
    /// Whether the interval of the mean difference excludes zero.
    pub significant: bool,
}

/// Compares `a` with `b` run by run (lower is better), with `resamples` bootstrap resamples seeded by
/// `seed`.
pub fn compare_paired(a: &[f64], b: &[f64], resamples: usize, seed: u64) -> Result<PairedComparison, IntervalError> {
    if a.len() != b.len() {
        return Err(IntervalError::Unpaired(a.len(), b.len()));
    }
    check(a)?;
    check(b)?;
    let differences: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let (mean_difference, interval) = bootstrap_mean(&differences, resamples, seed)?;
    let a_wins = differences.iter().filter(|d| **d < 0.0).count();
    let b_wins = differences.iter().filter(|d| **d > 0.0).count();
    let ties = differences.len() - a_wins - b_wins;
    Ok(PairedComparison {
        runs: differences.len(),
        mean_difference,
        interval,
        a_wins,
        b_wins,
        ties,
        sign_test_p: sign_test(a_wins, b_wins),
        significant: !interval.contains(0.0),
    })
}

/// The two-sided exact sign test's p-value for `k` successes against `m` failures (ties dropped):
/// twice the binomial(k + m, ½) tail of the rarer side, at most 1.
pub fn sign_test(k: usize, m: usize) -> f64 {
    let n = k + m;
    if n == 0 {
        return 1.0;
    }
    let rare = k.min(m);
    // Σ_{i ≤ rare} C(n, i) / 2ⁿ, with the binomial coefficients built up in floating point.
    let (mut term, mut tail) = (0.5f64.powi(n as i32), 0.0);
    for i in 0..=rare {
        tail += term;
        term *= (n - i) as f64 / (i + 1) as f64;
    }
    (2.0 * tail).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(x: f64, y: f64, tol: f64) -> bool {
        (x - y).abs() <= tol
    }

    /// Values worked out by hand from the formula (z = 1.96).
    #[test]
    fn wilson_intervals_by_hand() {
        let none = wilson(0, 10).unwrap();
        assert_eq!(none.low, 0.0);
        assert!(close(none.high, 0.2775, 1e-4), "{none:?}"); // z²/(n + z²)
        let half = wilson(5, 10).unwrap();
        assert!(close(half.low, 0.2366, 1e-4) && close(half.high, 0.7634, 1e-4), "{half:?}");
        let all = wilson(30, 30).unwrap();
        assert!(close(all.low, 0.8865, 1e-4) && all.high == 1.0, "{all:?}"); // n/(n + z²)
        assert_eq!(wilson(3, 0), Err(IntervalError::Empty));
        assert_eq!(wilson(4, 3), Err(IntervalError::Count { successes: 4, runs: 3 }));
    }

    #[test]
    fn a_constant_has_a_point_interval_and_the_bootstrap_is_reproducible() {
        let (mean, i) = bootstrap_mean(&[0.3; 12], 500, 1).unwrap();
        assert!(close(mean, 0.3, 1e-12) && close(i.low, 0.3, 1e-12) && close(i.high, 0.3, 1e-12));
        let values: Vec<f64> = (0..30).map(|i| (i * 7 % 11) as f64).collect();
        assert_eq!(bootstrap_mean(&values, 1000, 5).unwrap(), bootstrap_mean(&values, 1000, 5).unwrap());
        assert!(matches!(bootstrap_mean(&[1.0, f64::NAN], 10, 0), Err(IntervalError::NonFinite { index: 1, .. })));
        assert_eq!(bootstrap_mean(&[], 10, 0), Err(IntervalError::Empty));
    }

    /// 400 evenly spread values on [0, 1]: mean 0.5, standard error 0.2887/√400 = 0.0144, so the
    /// 95 % interval is about 0.5 ± 0.0283.
    #[test]
    fn the_bootstrap_interval_matches_the_normal_one_on_a_large_sample() {
        let values: Vec<f64> = (0..400).map(|i| i as f64 / 399.0).collect();
        let (mean, i) = bootstrap_mean(&values, 4000, 7).unwrap();
        assert!(close(mean, 0.5, 1e-12));
        let half = 0.5 * (i.high - i.low);
        assert!(close(half, 0.0283, 0.003), "{i:?}");
        assert!(close(0.5 * (i.high + i.low), 0.5, 0.003), "{i:?}");
    }

    #[test]
    fn sign_tests_by_hand() {
        assert!(close(sign_test(10, 0), 2.0 / 1024.0, 1e-12));
        assert!(close(sign_test(0, 10), 2.0 / 1024.0, 1e-12));
        // 8 of 10: 2·(1 + 10 + 45)/1024.
        assert!(close(sign_test(8, 2), 112.0 / 1024.0, 1e-12));
        assert_eq!(sign_test(5, 5), 1.0);
        assert_eq!(sign_test(0, 0), 1.0);
    }

    #[test]
    fn a_method_lower_in_every_run_wins_significantly_and_equal_ones_do_not() {
        let b: Vec<f64> = (0..10).map(|i| 0.5 + 0.05 * (i as f64).sin()).collect();
        let a: Vec<f64> = b.iter().enumerate().map(|(i, x)| x - 0.1 + 0.01 * (i as f64).cos()).collect();
        let c = compare_paired(&a, &b, 2000, 3).unwrap();
        assert_eq!((c.runs, c.a_wins, c.b_wins, c.ties), (10, 10, 0, 0));
        assert!(c.significant && c.interval.high < 0.0, "{c:?}");
        assert!(close(c.sign_test_p, 2.0 / 1024.0, 1e-12));
        let same = compare_paired(&b, &b, 2000, 3).unwrap();
        assert_eq!((same.ties, same.a_wins, same.b_wins), (10, 0, 0));
        assert!(!same.significant && same.sign_test_p == 1.0);
        // Differences of ±0.1 alternating: mean 0, not significant.
        let d: Vec<f64> = b.iter().enumerate().map(|(i, x)| x + if i % 2 == 0 { 0.1 } else { -0.1 }).collect();
        assert!(!compare_paired(&d, &b, 2000, 3).unwrap().significant);
        assert_eq!(compare_paired(&a[..3], &b, 10, 0), Err(IntervalError::Unpaired(3, 10)));
    }
}
