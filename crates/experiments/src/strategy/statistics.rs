//! The statistics of a strategy comparison (issue 20): per method, 95 % bootstrap intervals of the mean
//! CoT, STB and J_e over runs and a Wilson interval of the success rate; per baseline, the paired
//! comparison of J_e with the strategy (run i of both on the same speed and seed): the share of runs
//! the strategy wins, the interval of the mean difference, an exact sign test and whether the
//! difference is significant (the interval excludes zero).
//!
//! Each bootstrap draws from a stream of its own, keyed by the run's seed and the method's name (or
//! the pair's names), so that a method's intervals do not change with the other methods of a table.

use quadgait_metrics::{bootstrap_mean, combined_index, compare_paired, wilson, Interval, IntervalError, PairedComparison};
use serde::{Deserialize, Serialize};

use super::{CourseOutcome, Method};

/// Bootstrap resamples per interval.
pub const RESAMPLES: usize = 2000;

/// The bootstrap seed of the intervals named `key` in a comparison seeded by `seed`: `seed` mixed
/// with the FNV-1a hash of `key` (stable across platforms and builds).
fn stream(seed: u64, key: &str) -> u64 {
    let hash = key.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3));
    seed ^ hash
}

/// A mean over runs and its 95 % interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// The mean.
    pub mean: f64,
    /// Lower end of the 95 % interval.
    pub low: f64,
    /// Upper end of the 95 % interval.
    pub high: f64,
}

impl Estimate {
    fn of((mean, i): (f64, Interval)) -> Estimate {
        Estimate { mean, low: i.low, high: i.high }
    }
}

/// One method's runs on a course, summarised with intervals.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MethodStatistics {
    /// The method.
    pub method: Method,
    /// Runs.
    pub runs: usize,
    /// Runs that succeeded.
    pub successes: usize,
    /// The success rate and its Wilson interval.
    pub success: Estimate,
    /// CoT (failures at 1.25).
    pub cot: Estimate,
    /// STB (failures at 1.36).
    pub stb: Estimate,
    /// J_e = c·STB + (1 − c)·CoT with the comparison's c.
    pub j_e: Estimate,
}

/// The strategy against one baseline over the same runs, on J_e (lower is better).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BaselineComparison {
    /// The baseline.
    pub baseline: Method,
    /// Pairs compared.
    pub runs: usize,
    /// Mean of J_e(strategy) − J_e(baseline) and its 95 % bootstrap interval.
    pub difference: Estimate,
    /// Runs in which the strategy's J_e was lower.
    pub strategy_wins: usize,
    /// Runs in which the baseline's was lower.
    pub baseline_wins: usize,
    /// Equal runs.
    pub ties: usize,
    /// Two-sided exact sign test over the runs that are not ties.
    pub sign_test_p: f64,
    /// The interval of the difference excludes zero.
    pub significant: bool,
}

/// The statistics of a comparison on one course.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ComparisonStatistics {
    /// The c of J_e.
    pub c: f64,
    /// Per method, in the comparison's order.
    pub methods: Vec<MethodStatistics>,
    /// The strategy compared (the last method of the comparison), if paired comparisons were made.
    pub strategy: Option<Method>,
    /// The strategy against every other method.
    pub baselines: Vec<BaselineComparison>,
}

/// A method's outcomes ordered by seed (the run index).
fn runs_of(method: Method, outcomes: &[CourseOutcome]) -> Vec<&CourseOutcome> {
    let mut mine: Vec<&CourseOutcome> = outcomes.iter().filter(|o| o.method == method).collect();
    mine.sort_by_key(|o| o.seed);
    mine
}

/// The J_e of each run of `method`, by seed.
fn j_e(method: Method, outcomes: &[CourseOutcome], c: f64) -> Vec<(u64, f64)> {
    runs_of(method, outcomes).into_iter().map(|o| (o.seed, combined_index(c, o.stb, o.cot))).collect()
}

/// Every method's statistics, and (when `strategy` is given) its paired comparison with each of the
/// other `methods` on J_e with weight `c`; the bootstrap is seeded by `seed`. An error if a method has
/// no runs or the runs of two methods do not pair up by seed.
pub fn comparison_statistics(methods: &[Method], strategy: Option<Method>, outcomes: &[CourseOutcome], c: f64, seed: u64) -> Result<ComparisonStatistics, IntervalError> {
    let mut stats = Vec::with_capacity(methods.len());
    for &method in methods {
        let runs = runs_of(method, outcomes);
        let s = stream(seed, &method.to_string());
        let values = |f: &dyn Fn(&CourseOutcome) -> f64| runs.iter().map(|o| f(o)).collect::<Vec<f64>>();
        let successes = runs.iter().filter(|o| o.success).count();
        let rate = successes as f64 / runs.len().max(1) as f64;
        let interval = wilson(successes as u32, runs.len() as u32)?;
        stats.push(MethodStatistics {
            method,
            runs: runs.len(),
            successes,
            success: Estimate { mean: rate, low: interval.low, high: interval.high },
            cot: Estimate::of(bootstrap_mean(&values(&|o| o.cot), RESAMPLES, s)?),
            stb: Estimate::of(bootstrap_mean(&values(&|o| o.stb), RESAMPLES, s.wrapping_add(1))?),
            j_e: Estimate::of(bootstrap_mean(&values(&|o| combined_index(c, o.stb, o.cot)), RESAMPLES, s.wrapping_add(2))?),
        });
    }
    let mut baselines = Vec::new();
    if let Some(strategy) = strategy {
        let mine = j_e(strategy, outcomes, c);
        for &baseline in methods.iter().filter(|m| **m != strategy) {
            let theirs = j_e(baseline, outcomes, c);
            if mine.len() != theirs.len() || mine.iter().zip(&theirs).any(|(a, b)| a.0 != b.0) {
                return Err(IntervalError::Unpaired(mine.len(), theirs.len()));
            }
            let a: Vec<f64> = mine.iter().map(|x| x.1).collect();
            let b: Vec<f64> = theirs.iter().map(|x| x.1).collect();
            let p: PairedComparison = compare_paired(&a, &b, RESAMPLES, stream(seed, &format!("{strategy} against {baseline}")))?;
            baselines.push(BaselineComparison {
                baseline,
                runs: p.runs,
                difference: Estimate { mean: p.mean_difference, low: p.interval.low, high: p.interval.high },
                strategy_wins: p.a_wins,
                baseline_wins: p.b_wins,
                ties: p.ties,
                sign_test_p: p.sign_test_p,
                significant: p.significant,
            });
        }
    }
    Ok(ComparisonStatistics { c, methods: stats, strategy, baselines })
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadgait_gait_core::GaitId;
    use quadgait_model::TerrainSpec;

    fn outcome(method: Method, seed: u64, cot: f64, stb: f64, success: bool) -> CourseOutcome {
        CourseOutcome {
            method,
            course: TerrainSpec::FLAT_SLOPE,
            speed: 1.0,
            seed,
            success,
            fall_reason: None,
            cot,
            cot_electrical: 0.0,
            stb,
            sim_time: 10.0,
            switches: 0,
            mean_speed: 1.0,
            reference_speed: 1.0,
            transition_time: 0.0,
            selector: Default::default(),
            samples: Vec::new(),
        }
    }

    #[test]
    fn a_strategy_better_in_every_run_wins_them_all_significantly() {
        let (ours, trot) = (Method::Adaptive { c: 0.5 }, Method::Fixed(GaitId::Trot));
        let mut outcomes = Vec::new();
        for seed in 0..20 {
            // J_e(0.5): ours 0.5·(0.2 + 0.3) = 0.25 (±0.01), trot 0.5·(0.4 + 0.3) = 0.35.
            let wobble = if seed % 2 == 0 { 0.02 } else { -0.02 };
            outcomes.push(outcome(ours, seed, 0.3 + wobble, 0.2, true));
            outcomes.push(outcome(trot, seed, 0.3, 0.4, seed != 3));
        }
        let s = comparison_statistics(&[trot, ours], Some(ours), &outcomes, 0.5, 1).unwrap();
        assert_eq!(s.methods[1].successes, 20);
        assert_eq!((s.methods[0].successes, s.methods[0].success.mean), (19, 0.95));
        assert!((s.methods[1].j_e.mean - 0.25).abs() < 1e-12 && s.methods[1].j_e.low <= 0.25 && s.methods[1].j_e.high >= 0.25);
        let b = &s.baselines[0];
        assert_eq!((b.baseline, b.strategy_wins, b.baseline_wins, b.ties), (trot, 20, 0, 0));
        assert!((b.difference.mean + 0.1).abs() < 1e-12 && b.difference.high < 0.0 && b.significant);
        assert!(b.sign_test_p < 1e-5, "2·0.5²⁰ ≈ 1.9e-6: {}", b.sign_test_p);
    }

    #[test]
    fn a_coin_flip_difference_is_not_significant_and_unpaired_runs_are_refused() {
        let (a, b) = (Method::Adaptive { c: 0.5 }, Method::Wang { c: 0.5 });
        let mut outcomes = Vec::new();
        for seed in 0..10 {
            let d = if seed % 2 == 0 { 0.1 } else { -0.1 };
            outcomes.push(outcome(a, seed, 0.5 + d, 0.5, true));
            outcomes.push(outcome(b, seed, 0.5, 0.5, true));
        }
        let s = comparison_statistics(&[b, a], Some(a), &outcomes, 0.5, 1).unwrap();
        let c = &s.baselines[0];
        assert_eq!((c.strategy_wins, c.baseline_wins), (5, 5));
        assert!(!c.significant && c.sign_test_p == 1.0);
        outcomes.retain(|o| !(o.method == b && o.seed == 4));
        assert!(comparison_statistics(&[b, a], Some(a), &outcomes, 0.5, 1).is_err());
    }

    #[test]
    fn a_methods_intervals_do_not_depend_on_the_other_methods_of_the_table() {
        // Three methods with spread in every run; a and its comparison with c come out the same in a
        // table of two and of three methods, in any order, and change with the seed.
        let (a, b, c) = (Method::Lookahead { c: 0.5 }, Method::Fixed(GaitId::Bound), Method::Fixed(GaitId::Trot));
        let mut outcomes = Vec::new();
        for seed in 0..12u64 {
            let x = seed as f64;
            outcomes.push(outcome(a, seed, 0.4 + 0.03 * (x * 1.7).sin(), 0.2 + 0.02 * (x * 0.9).cos(), true));
            outcomes.push(outcome(b, seed, 0.8 + 0.05 * (x * 1.3).sin(), 0.6, seed % 5 != 0));
            outcomes.push(outcome(c, seed, 0.6 + 0.04 * (x * 2.1).cos(), 0.3 + 0.01 * x, true));
        }
        let of = |methods: &[Method], seed: u64| comparison_statistics(methods, Some(a), &outcomes, 0.5, seed).unwrap();
        let (two, three) = (of(&[c, a], 0), of(&[b, c, a], 0));
        let stats = |s: &ComparisonStatistics| s.methods.iter().find(|m| m.method == a).cloned().unwrap();
        let against_c = |s: &ComparisonStatistics| s.baselines.iter().find(|x| x.baseline == c).cloned().unwrap();
        assert_eq!(stats(&two), stats(&three));
        assert_eq!(against_c(&two), against_c(&three));
        assert!(stats(&two).j_e.low < stats(&two).j_e.mean && stats(&two).j_e.high > stats(&two).j_e.mean);
        assert_ne!(stats(&of(&[c, a], 1)).j_e, stats(&two).j_e, "another seed, another resampling");
    }
}
