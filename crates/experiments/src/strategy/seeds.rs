//! The two seed sets of the strategy studies. The **development** set is every seed outside
//! [`EVALUATION_SEEDS`]: the strategy (the lookahead's corner threshold, lead and window, the repeated
//! crossings, …) is tuned and its changes are judged on it, with `quadgait strategy` (default seed 0),
//! the Python module and course files. The **held-out evaluation** set is [`EVALUATION_SEEDS`]: other
//! speeds, other perturbations and courses drawn by [`Course::random`] that nothing was tuned on, used
//! by `quadgait reproduce`'s report alone ([`SeedSet::Evaluation`]); every other study is refused them.

use core::ops::Range;

use super::Course;
use crate::error::ExperimentError;

/// The held-out seeds: run seeds (and with them the drawn speeds) and random-course seeds.
pub const EVALUATION_SEEDS: Range<u64> = 7_340_000..7_350_000;

/// The first run seed of the evaluation set's runs on the built-in courses (the development set's is 0).
pub const EVALUATION_SEED: u64 = 7_340_000;

/// How many random courses the held-out family has.
pub const EVALUATION_FAMILY_COURSES: u64 = 20;

/// The runs on each course of the held-out family.
pub const EVALUATION_FAMILY_RUNS: usize = 5;

/// The seed of the family's first random course ([`Course::random`]); the others follow it.
const EVALUATION_FAMILY_COURSE_SEED: u64 = 7_345_000;

/// Which seed set a strategy study runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SeedSet {
    /// Outside [`EVALUATION_SEEDS`]: tuning, comparisons of changes, every study but `reproduce`'s report.
    Development,
    /// Inside [`EVALUATION_SEEDS`]: `quadgait reproduce`'s acceptance and comparisons only.
    Evaluation,
}

impl SeedSet {
    /// The set `seed` belongs to.
    pub fn of(seed: u64) -> SeedSet {
        if EVALUATION_SEEDS.contains(&seed) { SeedSet::Evaluation } else { SeedSet::Development }
    }

    /// The first run seed of the built-in courses in this set (run i has it + i).
    pub fn first_seed(self) -> u64 {
        match self {
            SeedSet::Evaluation => EVALUATION_SEED,
            SeedSet::Development => 0,
        }
    }

    /// An error naming `field` unless the run seeds `first .. first + runs` all lie in this set.
    pub fn check(self, field: &'static str, first: u64, runs: usize) -> Result<(), ExperimentError> {
        let last = first.wrapping_add(runs.saturating_sub(1) as u64);
        let (start, end) = (EVALUATION_SEEDS.start, EVALUATION_SEEDS.end);
        let fits = last >= first
            && match self {
                SeedSet::Development => last < start || first >= end,
                SeedSet::Evaluation => first >= start && last < end,
            };
        if fits {
            return Ok(());
        }
        Err(ExperimentError::config(
            field,
            match self {
                SeedSet::Development => format!(
                    "run seeds {first}..={last} reach the held-out evaluation seeds {}..{}, which only `quadgait reproduce`'s report uses (the strategy is never judged on them while it is changed): pick seeds below {} or from {}",
                    EVALUATION_SEEDS.start, EVALUATION_SEEDS.end, EVALUATION_SEEDS.start, EVALUATION_SEEDS.end
                ),
                SeedSet::Evaluation => format!("run seeds {first}..={last} are not all held-out evaluation seeds ({}..{})", EVALUATION_SEEDS.start, EVALUATION_SEEDS.end),
            },
        ))
    }
}

/// The held-out family of random courses: [`EVALUATION_FAMILY_COURSES`] courses drawn by
/// [`Course::random`] from evaluation seeds, each with the first seed of its
/// [`EVALUATION_FAMILY_RUNS`] runs (its own, so that the family's runs pair up by seed across methods).
pub fn evaluation_family() -> Vec<(Course, u64)> {
    (0..EVALUATION_FAMILY_COURSES)
        .map(|k| (Course::random(EVALUATION_FAMILY_COURSE_SEED + k), EVALUATION_SEED + 100 * (k + 1)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sets_split_at_the_evaluation_range() {
        assert_eq!(SeedSet::of(0), SeedSet::Development);
        assert_eq!(SeedSet::of(EVALUATION_SEEDS.start - 1), SeedSet::Development);
        assert_eq!(SeedSet::of(EVALUATION_SEED), SeedSet::Evaluation);
        assert_eq!(SeedSet::of(EVALUATION_SEEDS.end), SeedSet::Development);
        assert!(SeedSet::Development.check("seed", 0, 30).is_ok());
        assert!(SeedSet::Development.check("seed", EVALUATION_SEEDS.end, 30).is_ok());
        let err = SeedSet::Development.check("seed", EVALUATION_SEEDS.start - 10, 30).unwrap_err().to_string();
        assert!(err.contains("seed") && err.contains("held-out"), "{err}");
        assert!(SeedSet::Development.check("seed", EVALUATION_SEED, 1).is_err());
        assert!(SeedSet::Development.check("seed", u64::MAX - 2, 5).is_err(), "a range that wraps reaches the evaluation seeds");
        assert!(SeedSet::Evaluation.check("seed", EVALUATION_SEED, 30).is_ok());
        assert!(SeedSet::Evaluation.check("seed", 0, 30).is_err());
    }

    #[test]
    fn the_family_lies_in_the_evaluation_set_and_its_runs_do_not_overlap() {
        let family = evaluation_family();
        assert_eq!(family.len() as u64, EVALUATION_FAMILY_COURSES);
        let mut seeds: Vec<u64> = Vec::new();
        for (course, first) in &family {
            let seed: u64 = course.name.strip_prefix("random-").unwrap().parse().unwrap();
            assert_eq!(SeedSet::of(seed), SeedSet::Evaluation);
            assert!(SeedSet::Evaluation.check("seed", *first, EVALUATION_FAMILY_RUNS).is_ok());
            seeds.extend((0..EVALUATION_FAMILY_RUNS as u64).map(|i| first + i));
        }
        seeds.extend((0..30).map(|i| EVALUATION_SEED + i));
        let n = seeds.len();
        seeds.sort_unstable();
        seeds.dedup();
        assert_eq!(seeds.len(), n, "every evaluation run has a seed of its own");
    }
}
