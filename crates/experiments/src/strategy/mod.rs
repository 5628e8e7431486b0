//! The multi-gait strategies and their baselines on courses of changing terrain and speed: the
//! paper's (SPEC §7, its Table I and Fig. 8) and quadgait's own (issue 20: an incline map over eligible
//! gaits, selected with hysteresis and a dwell; courses with speed profiles).

use quadgait_gait_core::{GaitId, TerrainClass};
use quadgait_harness::{Actuators, SeededRng, StateSource};
use quadgait_metrics::{cell_means, CellMean};
use quadgait_model::{RobotModel, TerrainSpec};
use serde::Serialize;

use crate::error::ExperimentError;

mod course;
mod journal;
mod maps;
mod method;
mod preview;
mod run;
mod seeds;
mod statistics;
pub use course::{course_end, Course, SpeedPlan, SpeedStep, COURSE_SPEEDS};
pub use journal::RunJournal;
pub use maps::{wang_map, StrategyMaps};
pub use method::{Method, UnknownMethod};
pub use preview::SCAN_PERIOD;
pub use run::{run_course, run_course_observed};
pub use seeds::{evaluation_family, SeedSet, EVALUATION_FAMILY_COURSES, EVALUATION_FAMILY_RUNS, EVALUATION_SEED, EVALUATION_SEEDS};
pub use statistics::{comparison_statistics, BaselineComparison, ComparisonStatistics, Estimate, MethodStatistics, RESAMPLES};

/// The paper's courses: the terrains a strategy run crosses, from x = 0 to their course end.
pub const COURSES: [TerrainSpec; 3] = [TerrainSpec::FLAT_SLOPE, TerrainSpec::CONTINUOUS_SLOPE, TerrainSpec::UP_DOWN];

/// Where the terrain class under the robot comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum TerrainSensing {
    /// The simulator's ground truth under the base.
    GroundTruth,
    /// The ground plane estimated under the stance feet, its incline along the heading with
    /// hysteresis (slope above 5°, flat again below 3°): the runtime's gait policies read the state
    /// estimator's plane (it runs on the simulated sensors on ground-truth state too); the lookahead
    /// study and the course samples, on ground-truth state, a `GroundEstimator` on the controller's
    /// foot positions.
    StanceFeet,
}

impl TerrainSensing {
    /// The sensing that goes with `state`: a robot on estimated state senses the ground under its
    /// feet; on ground-truth state, the simulator's terrain unless `estimate` asks for the feet.
    pub fn for_state(state: StateSource, estimate: bool) -> TerrainSensing {
        if state == StateSource::Estimated || estimate { TerrainSensing::StanceFeet } else { TerrainSensing::GroundTruth }
    }
}

/// One course run.
#[derive(Clone, Debug)]
pub struct CourseConfig {
    /// The method.
    pub method: Method,
    /// The course.
    pub course: Course,
    /// The run's drawn forward speed (m/s); a course with a speed profile commands its own.
    pub speed: f64,
    /// Seed.
    pub seed: u64,
    /// Terrain sensing.
    pub sensing: TerrainSensing,
    /// The robot's actuators.
    pub actuators: Actuators,
    /// Where the controller's state comes from.
    pub state: StateSource,
    /// The settings document laid over the trial's defaults.
    pub settings: quadgait_harness::Settings,
}

/// A sample of a course run, every 20 ms.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct CourseSample {
    /// Time (s).
    pub t: f64,
    /// Base x (m).
    pub x: f64,
    /// The gait the scheduler is in (the last reached).
    pub gait: GaitId,
    /// The terrain class the method sees.
    pub terrain: TerrainClass,
    /// CoT from the start of the metrics window to now.
    pub cot: f64,
    /// STB averaged from the start of the metrics window to now.
    pub stb: f64,
    /// The ramped forward speed command (m/s).
    #[serde(default)]
    pub command: f64,
}

/// What a course run did.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct CourseOutcome {
    /// The method.
    pub method: Method,
    /// The course.
    pub course: TerrainSpec,
    /// The run's drawn speed (m/s; on a course with a speed profile, not what was commanded).
    pub speed: f64,
    /// Seed.
    pub seed: u64,
    /// Reached the course end without falling, in time and at the commanded pace (see [`run_course_observed`]).
    pub success: bool,
    /// Why not.
    pub fall_reason: Option<String>,
    /// CoT from the end of the ramp to the end (1.25 on failure).
    pub cot: f64,
    /// Electrical CoT over the same window (8 on failure; 0 in journals written before it existed).
    #[serde(default)]
    pub cot_electrical: f64,
    /// Mean STB over the same window (1.36 on failure).
    pub stb: f64,
    /// Simulated time (s).
    pub sim_time: f64,
    /// Gait switches requested.
    pub switches: usize,
    /// Mean forward speed from the start of walking to the end (m/s).
    #[serde(default)]
    pub mean_speed: f64,
    /// Mean of the ramped command over the same time (m/s).
    #[serde(default)]
    pub reference_speed: f64,
    /// Time spent in gait transitions (s).
    #[serde(default)]
    pub transition_time: f64,
    /// What quadgait's strategy's gait selector did on the run (0 for the other methods).
    #[serde(flatten)]
    pub selector: SelectorTally,
    /// Samples every 20 ms, for the figure (not serialised).
    #[serde(skip)]
    pub samples: Vec<CourseSample>,
}

/// What quadgait's strategy's gait selector did over a run, or summed over runs
/// ([`SelectorCounts`](quadgait_gait_core::SelectorCounts); 0 for methods without one).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
pub struct SelectorTally {
    /// Entries into map cells with no eligible gait.
    #[serde(default)]
    pub fallbacks: u32,
    /// Lookups beyond the swept inclines or speeds.
    #[serde(default)]
    pub outside: u32,
    /// Changes of incline on which the gait was kept (still eligible) where the new cell's gait differed.
    #[serde(default)]
    pub kept: u32,
    /// Changes of gait dropped because a corner in view was too near to finish them before it
    /// (the preview's strategy).
    #[serde(default)]
    pub late: u32,
}

impl From<quadgait_gait_core::SelectorCounts> for SelectorTally {
    fn from(c: quadgait_gait_core::SelectorCounts) -> SelectorTally {
        SelectorTally { fallbacks: c.fallback_entries, outside: c.outside_entries, kept: c.kept, late: c.late }
    }
}

impl std::iter::Sum for SelectorTally {
    fn sum<I: Iterator<Item = SelectorTally>>(runs: I) -> SelectorTally {
        runs.fold(SelectorTally::default(), |a, b| SelectorTally { fallbacks: a.fallbacks + b.fallbacks, outside: a.outside + b.outside, kept: a.kept + b.kept, late: a.late + b.late })
    }
}

/// One row of the comparison table.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct TableRow {
    /// The method.
    pub method: Method,
    /// Mean CoT over the runs (failures at 1.25).
    pub cot: f64,
    /// Mean electrical CoT over the runs (failures at 8).
    #[serde(default)]
    pub cot_electrical: f64,
    /// Mean STB over the runs (failures at 1.36).
    pub stb: f64,
    /// Runs that succeeded (the end reached, no fall, at the commanded pace).
    pub successes: usize,
    /// Runs.
    pub runs: usize,
    /// Mean gait switches per run.
    #[serde(default)]
    pub switches: f64,
    /// Mean time in gait transitions per run (s).
    #[serde(default)]
    pub transition_time: f64,
    /// What quadgait's strategy's gait selector did, summed over the runs.
    #[serde(flatten)]
    pub selector: SelectorTally,
}

/// What a strategy experiment runs: every method on `course` at `runs` seeded speeds, on `jobs` threads.
#[derive(Clone, Debug)]
pub struct StrategyPlan {
    /// The course.
    pub course: Course,
    /// Runs per method.
    pub runs: usize,
    /// Seed of the speeds and of each run's perturbations (run i has `seed + i`).
    pub seed: u64,
    /// The seed set the runs' seeds must lie in: [`SeedSet::Development`] for every study but
    /// `quadgait reproduce`'s report.
    pub seeds: SeedSet,
    /// How the methods sense the terrain.
    pub sensing: TerrainSensing,
    /// The robot's actuators.
    pub actuators: Actuators,
    /// Where the controller's state comes from.
    pub state: StateSource,
    /// Worker threads.
    pub jobs: usize,
    /// The settings document laid over every run's defaults.
    pub settings: quadgait_harness::Settings,
}

impl StrategyPlan {
    /// The settings every run's trial has: a trial's defaults in the plan's world with the settings
    /// document laid over them.
    pub fn resolved_settings(&self) -> Result<quadgait_harness::StudySettings, quadgait_harness::SettingsError> {
        self.settings.study(self.actuators, self.state)
    }

    /// The plan's speeds: [`strategy_speeds`] on a course that draws them; on one with a speed profile,
    /// its first step's for every run (the runs differ by their seeds).
    pub fn speeds(&self) -> Vec<f64> {
        match &self.course.speeds {
            SpeedPlan::Drawn => strategy_speeds(self.runs, self.seed),
            SpeedPlan::Profile(steps) => vec![steps[0].speed; self.runs],
        }
    }
}

/// The speeds of a strategy experiment: `runs` draws, uniform in [0.3, 2.7] m/s, from `seed`.
pub fn strategy_speeds(runs: usize, seed: u64) -> Vec<f64> {
    let mut rng = SeededRng::new(seed ^ 0x57a7_e91e);
    (0..runs).map(|_| (rng.uniform(0.3, 2.7) * 1000.0).round() / 1000.0).collect()
}

/// The table of `outcomes` per method, in the methods' order.
pub fn table(methods: &[Method], outcomes: &[CourseOutcome]) -> Vec<TableRow> {
    methods
        .iter()
        .map(|&method| {
            let mine: Vec<&CourseOutcome> = outcomes.iter().filter(|o| o.method == method).collect();
            let n = mine.len().max(1) as f64;
            TableRow {
                method,
                cot: mine.iter().map(|o| o.cot).sum::<f64>() / n,
                cot_electrical: mine.iter().map(|o| o.cot_electrical).sum::<f64>() / n,
                stb: mine.iter().map(|o| o.stb).sum::<f64>() / n,
                successes: mine.iter().filter(|o| o.success).count(),
                runs: mine.len(),
                switches: mine.iter().map(|o| o.switches as f64).sum::<f64>() / n,
                transition_time: mine.iter().map(|o| o.transition_time).sum::<f64>() / n,
                selector: mine.iter().map(|o| o.selector).sum(),
            }
        })
        .collect()
}

/// The cell means a strategy needs (re-exported for callers holding sweep rows).
pub fn cells_of(records: &[quadgait_metrics::TrialRecord]) -> Vec<CellMean> {
    cell_means(records)
}

/// Runs every method of `methods` on the plan's course at the same seeded speeds, on its threads.
/// Outcomes come back ordered by method, then speed. With a `journal`, runs it holds are not run again
/// and every run that finishes is appended to it at once.
///
/// A run is deterministic from its seed and the gait requests, so methods with the same
/// [`StrategyMaps::policy`] on a run (Wang's and the paper's strategy often choose alike; a map row of
/// one gait is that fixed gait) make the same run bit for bit: it is simulated once and shared.
pub fn run_strategy(
    model: &RobotModel,
    maps: &StrategyMaps,
    methods: &[Method],
    plan: &StrategyPlan,
    stop: &std::sync::atomic::AtomicBool,
    journal: Option<&RunJournal>,
) -> Result<Vec<CourseOutcome>, ExperimentError> {
    use rayon::prelude::*;
    plan.seeds.check("seed", plan.seed, plan.runs)?;
    let (speeds, jobs) = (&plan.speeds(), plan.jobs);
    let work: Vec<(usize, usize)> = (0..methods.len()).flat_map(|m| (0..speeds.len()).map(move |s| (m, s))).collect();
    let policies: Vec<Option<Vec<GaitId>>> = work.iter().map(|&(m, s)| maps.policy(methods[m], &plan.course, speeds[s])).collect();
    // The first work item of the same run and policy: the one that is simulated.
    let leader: Vec<usize> = (0..work.len()).map(|i| (0..i).find(|&j| work[j].1 == work[i].1 && policies[i].is_some() && policies[j] == policies[i]).unwrap_or(i)).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).build().map_err(|e| ExperimentError::Threads(e.to_string()))?;
    let leaders: Vec<usize> = (0..work.len()).filter(|&i| leader[i] == i).collect();
    let simulated: Vec<Option<Result<CourseOutcome, ExperimentError>>> = pool.install(|| {
        leaders
            .par_iter()
            .map(|&i| {
                let (m, s) = work[i];
                if stop.load(std::sync::atomic::Ordering::Relaxed) {
                    return None;
                }
                if let Some(done) = journal.and_then(|j| j.finished(m, s)) {
                    return Some(Ok(done.clone()));
                }
                // Every method meets the same speed and the same perturbations at run s.
                let config = course_config(methods[m], plan, speeds, s);
                let outcome = run_course(model, maps, &config);
                if let (Some(journal), Ok(o)) = (journal, &outcome)
                    && let Err(e) = journal.record(m, s, o)
                {
                    return Some(Err(e));
                }
                Some(outcome)
            })
            .collect()
    });
    if simulated.iter().any(Option::is_none) {
        return Err(ExperimentError::Interrupted);
    }
    let mut by_leader: std::collections::HashMap<usize, CourseOutcome> = std::collections::HashMap::new();
    for (&i, r) in leaders.iter().zip(simulated) {
        by_leader.insert(i, r.expect("checked")?);
    }
    (0..work.len())
        .map(|i| {
            let (m, s) = work[i];
            if let Some(done) = by_leader.get(&i) {
                return Ok(done.clone());
            }
            if let Some(done) = journal.and_then(|j| j.finished(m, s)) {
                return Ok(done.clone());
            }
            let shared = CourseOutcome { method: methods[m], ..by_leader[&leader[i]].clone() };
            if let Some(journal) = journal {
                journal.record(m, s, &shared)?;
            }
            Ok(shared)
        })
        .collect()
}

/// The run (index into the speeds) the figure shows: the speed nearest 1.5 m/s.
pub fn figure_run(speeds: &[f64]) -> usize {
    (0..speeds.len()).min_by(|&a, &b| (speeds[a] - 1.5).abs().total_cmp(&(speeds[b] - 1.5).abs())).unwrap_or(0)
}

/// The configuration of run `index` of a method in [`run_strategy`] (the same speed and seed for every method).
pub fn course_config(method: Method, plan: &StrategyPlan, speeds: &[f64], index: usize) -> CourseConfig {
    CourseConfig { method, course: plan.course.clone(), speed: speeds[index], seed: plan.seed.wrapping_add(index as u64), sensing: plan.sensing, actuators: plan.actuators, state: plan.state, settings: plan.settings.clone() }
}

/// A strategy experiment's results on one course.
#[derive(Clone, Debug, Serialize)]
pub struct StrategyResult {
    /// The course.
    pub course: Course,
    /// The robot's actuators (the world the runs come from).
    pub actuators: Actuators,
    /// Where the controller's state came from.
    pub state: StateSource,
    /// The speeds every method ran at.
    pub speeds: Vec<f64>,
    /// The table, one row per method.
    pub table: Vec<TableRow>,
    /// The table's intervals and the strategy's paired comparisons ([`strategy_of`]).
    pub statistics: ComparisonStatistics,
    /// Every run.
    pub runs: Vec<CourseOutcome>,
}

/// The strategy a comparison of `methods` is about, compared with every other method: quadgait's
/// strategy with a preview of the ground ahead if present, else its blind (adaptive) strategy, else
/// the paper's with c = 0.5 (Table I's "ours c=0.5"), else none.
pub fn strategy_of(methods: &[Method]) -> Option<Method> {
    let find = |f: &dyn Fn(&Method) -> bool| methods.iter().copied().find(|m| f(m));
    find(&|m| matches!(m, Method::Lookahead { .. })).or_else(|| find(&|m| matches!(m, Method::Adaptive { .. }))).or_else(|| find(&|m| *m == Method::MultiGait { c: 0.5 }))
}

/// Runs the comparison of `methods` (the paper's Table I: [`Method::TABLE_I`]) as `plan` says; with a
/// `journal` file, resumes from the runs it holds and appends each run that finishes (see [`RunJournal`]).
pub fn strategy_result(
    model: &RobotModel,
    maps: &StrategyMaps,
    methods: &[Method],
    plan: &StrategyPlan,
    stop: &std::sync::atomic::AtomicBool,
    journal: Option<&std::path::Path>,
) -> Result<StrategyResult, ExperimentError> {
    let journal = journal.map(|path| RunJournal::open(path, maps, methods, plan)).transpose()?;
    let outcomes = run_strategy(model, maps, methods, plan, stop, journal.as_ref())?;
    let strategy = strategy_of(methods);
    let c = strategy.and_then(|m| m.strategy_c()).unwrap_or(0.5);
    let statistics = comparison_statistics(methods, strategy, &outcomes, c, plan.seed).map_err(|e| ExperimentError::config("runs", e.to_string()))?;
    Ok(StrategyResult { course: plan.course.clone(), actuators: plan.actuators, state: plan.state, speeds: plan.speeds(), table: table(methods, &outcomes), statistics, runs: outcomes })
}
