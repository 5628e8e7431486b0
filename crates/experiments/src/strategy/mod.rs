//! The multi-gait strategy and its baselines on courses of changing terrain (SPEC §7, the paper's
//! Table I and Fig. 8).

use std::fmt;
use std::str::FromStr;

use quadgait_gait_core::{GaitId, GaitMap, TerrainClass};
use quadgait_harness::{Actuators, GroundEstimator, SeededRng, StateSource, TrialConfig, TrialRun};
use quadgait_metrics::{cell_means, combined_index, CellMean};
use quadgait_model::{GroundPlane, RobotModel, Terrain, TerrainSpec};
use serde::Serialize;

use crate::error::ExperimentError;

mod course;
mod journal;
pub use course::{course_end, Course, SpeedPlan, SpeedStep, COURSE_SPEEDS};
pub use journal::RunJournal;

/// The paper's courses: the terrains a strategy run crosses, from x = 0 to their course end.
pub const COURSES: [TerrainSpec; 3] = [TerrainSpec::FLAT_SLOPE, TerrainSpec::CONTINUOUS_SLOPE, TerrainSpec::UP_DOWN];


/// How a method picks its gait.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// The multi-gait strategy with stability weight `c` (the paper's "ours"): map[terrain under the
    /// robot][c](speed), switched through the FSM whenever the selection changes.
    MultiGait {
        /// The stability weight c of J_e = c·STB + (1 − c)·CoT.
        c: f64,
    },
    /// Trot for the whole run.
    FixedTrot,
    /// Trot-run for the whole run.
    FixedTrotRun,
    /// Wang et al. (IROS 2020): the gait for the speed from a terrain-agnostic map (c = 0.5, J_e averaged
    /// over both swept terrains), chosen at the start and never switched.
    Wang,
}

impl Method {
    /// The eight methods of the paper's Table I, in its order.
    pub const TABLE_I: [Method; 8] = [
        Method::FixedTrot,
        Method::FixedTrotRun,
        Method::Wang,
        Method::MultiGait { c: 0.1 },
        Method::MultiGait { c: 0.3 },
        Method::MultiGait { c: 0.5 },
        Method::MultiGait { c: 0.7 },
        Method::MultiGait { c: 0.9 },
    ];

    /// The method's name in the paper's Table I ("ours c=0.5" for the multi-gait strategy).
    pub fn paper_name(&self) -> String {
        match self {
            Method::MultiGait { c } => format!("ours c={c}"),
            other => other.to_string(),
        }
    }
}

/// `multi-gait c=0.5`, `trot`, `trot-run`, `Wang's method`.
impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Method::MultiGait { c } => write!(f, "multi-gait c={c}"),
            Method::FixedTrot => f.write_str("trot"),
            Method::FixedTrotRun => f.write_str("trot-run"),
            Method::Wang => f.write_str("Wang's method"),
        }
    }
}

/// A method that is not one of the names.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("'{0}' is not a method; valid: trot, trot-run, wang, multi-gait c=C (the paper's \"ours c=C\", 0 ≤ C ≤ 1)")]
pub struct UnknownMethod(pub String);

/// Parses the `Display` names and the paper's: `trot`, `trot-run`, `wang` / `Wang's method`,
/// `multi-gait c=0.5` / `ours c=0.5` (case and spaces aside).
impl FromStr for Method {
    type Err = UnknownMethod;

    fn from_str(name: &str) -> Result<Method, UnknownMethod> {
        let key: String = name.chars().filter(|c| !c.is_whitespace()).collect::<String>().to_lowercase();
        let unknown = || UnknownMethod(name.to_string());
        match key.as_str() {
            "trot" => Ok(Method::FixedTrot),
            "trot-run" => Ok(Method::FixedTrotRun),
            "wang" | "wang'smethod" => Ok(Method::Wang),
            _ => {
                let c = key.strip_prefix("multi-gaitc=").or_else(|| key.strip_prefix("oursc=")).ok_or_else(unknown)?;
                let c: f64 = c.parse().map_err(|_| unknown())?;
                if (0.0..=1.0).contains(&c) { Ok(Method::MultiGait { c }) } else { Err(unknown()) }
            }
        }
    }
}

impl Serialize for Method {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> serde::Deserialize<'de> for Method {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Method, D::Error> {
        String::deserialize(deserializer)?.parse().map_err(serde::de::Error::custom)
    }
}

/// Where the terrain class under the robot comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum TerrainSensing {
    /// The simulator's ground truth under the base.
    GroundTruth,
    /// The ground plane estimated under the stance feet (the state estimator's on estimated state; on
    /// ground-truth state, a `GroundEstimator` on the
    /// controller's foot positions), its incline along the heading with hysteresis (slope above 5°,
    /// flat again below 3°).
    StanceFeet,
}

impl TerrainSensing {
    /// The sensing that goes with `state`: a robot on estimated state senses the ground under its
    /// feet; on ground-truth state, the simulator's terrain unless `estimate` asks for the feet.
    pub fn for_state(state: StateSource, estimate: bool) -> TerrainSensing {
        if state == StateSource::Estimated || estimate { TerrainSensing::StanceFeet } else { TerrainSensing::GroundTruth }
    }
}

/// The terrain-agnostic map of Wang's method: for each speed, the gait of lowest J_e (stability weight
/// `c`; Wang et al. use 0.5) averaged over the terrain classes; ties go to the lower gait id.
pub fn wang_map(cells: &[CellMean], c: f64) -> Vec<(f64, GaitId)> {
    let mut speeds: Vec<f64> = cells.iter().map(|c| c.speed).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    let mut gaits: Vec<GaitId> = cells.iter().map(|c| c.gait).collect();
    gaits.sort();
    gaits.dedup();
    speeds
        .iter()
        .map(|&v| {
            let best = gaits
                .iter()
                .filter_map(|&g| {
                    let js: Vec<f64> = cells.iter().filter(|c| c.gait == g && (c.speed - v).abs() < 1e-6).map(|x| combined_index(c, x.stb, x.cot)).collect();
                    (!js.is_empty()).then(|| (g, js.iter().sum::<f64>() / js.len() as f64))
                })
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(g, _)| g);
            // Every speed comes from a cell, so some gait has cells at it.
            (v, best.expect("a swept speed has a cell"))
        })
        .collect()
}

/// The gait of the nearest swept speed in a speed → gait list (ties to the lower speed); `None` for an
/// empty list.
fn nearest(list: &[(f64, GaitId)], speed: f64) -> Option<GaitId> {
    let mut best = *list.first()?;
    for &(v, g) in list {
        if (v - speed).abs() < (best.0 - speed).abs() - 1e-9 {
            best = (v, g);
        }
    }
    Some(best.1)
}

/// Everything a strategy experiment needs besides the method: the maps.
#[derive(Clone, Debug)]
pub struct StrategyMaps {
    /// The velocity-gait map (per terrain class and c).
    pub map: GaitMap,
    /// Wang's terrain-agnostic speed → gait list.
    pub wang: Vec<(f64, GaitId)>,
}

impl StrategyMaps {
    /// The maps from a sweep's cell means.
    pub fn from_cells(map: GaitMap, cells: &[CellMean]) -> StrategyMaps {
        StrategyMaps { map, wang: wang_map(cells, 0.5) }
    }

    /// The maps from a map alone (Wang's list then uses the map's c = 0.5 rows, averaged by voting the
    /// terrain classes' choices in gait-id order); prefer [`StrategyMaps::from_cells`]. An error if the
    /// map has no c = 0.5 row.
    pub fn from_map(map: GaitMap) -> Result<StrategyMaps, ExperimentError> {
        let mut wang = Vec::new();
        for (i, &v) in map.speeds().iter().enumerate() {
            let picks: Vec<GaitId> = map.terrains().filter_map(|t| map.row(t, 0.5).ok().map(|r| r[i])).collect();
            let pick = picks.iter().copied().min().ok_or_else(|| ExperimentError::MapLookup {
                terrain: TerrainClass::Flat,
                c: 0.5,
                speed: v,
                reason: "the map has no c = 0.5 row on any terrain, which Wang's method needs".into(),
            })?;
            wang.push((v, pick));
        }
        Ok(StrategyMaps { map, wang })
    }

    /// The gait `method` picks at `speed` on ground of class `class`.
    pub fn select(&self, method: Method, class: TerrainClass, speed: f64) -> Result<GaitId, ExperimentError> {
        match method {
            Method::MultiGait { c } => self.map.lookup(class, c, speed).map_err(|e| ExperimentError::MapLookup { terrain: class, c, speed, reason: e.to_string() }),
            Method::FixedTrot => Ok(GaitId::Trot),
            Method::FixedTrotRun => Ok(GaitId::TrotRun),
            Method::Wang => nearest(&self.wang, speed).ok_or_else(|| ExperimentError::MapLookup { terrain: class, c: 0.5, speed, reason: "Wang's speed list is empty".into() }),
        }
    }
}

/// One course run.
#[derive(Clone, Debug)]
pub struct CourseConfig {
    /// The method.
    pub method: Method,
    /// The course (a terrain with a course end).
    pub course: TerrainSpec,
    /// Commanded forward speed (m/s).
    pub speed: f64,
    /// Seed.
    pub seed: u64,
    /// Terrain sensing.
    pub sensing: TerrainSensing,
    /// The robot's actuators.
    pub actuators: Actuators,
    /// Where the controller's state comes from.
    pub state: StateSource,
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
}

/// What a course run did.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct CourseOutcome {
    /// The method.
    pub method: Method,
    /// The course.
    pub course: TerrainSpec,
    /// Commanded speed (m/s).
    pub speed: f64,
    /// Seed.
    pub seed: u64,
    /// Reached the course end without falling, in time.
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
    /// Samples every 20 ms, for the figure (not serialised).
    #[serde(skip)]
    pub samples: Vec<CourseSample>,
}

/// The terrain class from a ground plane under the feet, with hysteresis: the estimator's plane on
/// estimated state, else a plane fitted here to the controller's foot positions.
struct GroundClassifier {
    own: Option<GroundEstimator>,
    class: TerrainClass,
}

impl GroundClassifier {
    fn new(run: &TrialRun, class: TerrainClass) -> GroundClassifier {
        let defaults = quadgait_harness::EstimatorConfig::default();
        let own = run.ground_estimate().is_none().then(|| GroundEstimator::new(GroundPlane::LEVEL, defaults.ground_time_constant, defaults.ground_step.to_radians()));
        GroundClassifier { own, class }
    }

    fn update(&mut self, run: &TrialRun, dt: f64) -> TerrainClass {
        let plane = match (&mut self.own, run.ground_estimate()) {
            (_, Some(plane)) => *plane,
            (Some(own), None) => {
                let tel = run.controller.telemetry();
                *own.update(&tel.feet, &tel.contacts.map(|c| c.is_stance()), dt)
            }
            (None, None) => return self.class,
        };
        let yaw = run.measured().roll_pitch_yaw().2;
        let angle = plane.incline_along(yaw).abs();
        self.class = match self.class {
            TerrainClass::Flat if angle > 5f64.to_radians() => TerrainClass::Slope,
            TerrainClass::Slope if angle < 3f64.to_radians() => TerrainClass::Flat,
            c => c,
        };
        self.class
    }
}

/// Runs one course run.
pub fn run_course(model: &RobotModel, maps: &StrategyMaps, config: &CourseConfig) -> Result<CourseOutcome, ExperimentError> {
    run_course_observed(model, maps, config, &mut |_, _| {})
}

/// Runs one course run, calling `observe(run, last)` after every tick (for a recording), with `last`
/// true on the final one.
pub fn run_course_observed(model: &RobotModel, maps: &StrategyMaps, config: &CourseConfig, observe: &mut dyn FnMut(&TrialRun, bool)) -> Result<CourseOutcome, ExperimentError> {
    let terrain = Terrain::new(&config.course);
    let end = course_end(&config.course)?;
    if !(config.speed.is_finite() && config.speed > 0.0) {
        return Err(ExperimentError::config("speed", format!("{} m/s is not positive", config.speed)));
    }
    let select = |class: TerrainClass| maps.select(config.method, class, config.speed);
    let start_class = TerrainClass::of_incline(terrain.slope_angle(0.0, 0.0));
    let mut trial = TrialConfig::new(select(start_class)?, config.speed, config.course).with_actuators(config.actuators).with_state(config.state);
    trial.seed = config.seed;
    trial.settle_time = 0.0;
    let timeout = trial.window_start() + 2.0 * end / config.speed + 5.0;
    trial.duration = timeout;
    let mut run = TrialRun::new(model, trial.clone())?;
    let mut requested = trial.gait;
    let mut switches = 0;
    let mut classifier = GroundClassifier::new(&run, start_class);
    let mut samples = Vec::new();
    let mut ticks = 0u64;
    let dt = trial.sim.dt;
    let mut reached = false;
    loop {
        let alive = run.step()?;
        ticks += 1;
        let s = *run.sim.state();
        observe(&run, !alive || s.base_position.x >= end || s.time > timeout);
        if !alive {
            break;
        }
        if s.base_position.x >= end {
            reached = true;
            break;
        }
        if s.time > timeout {
            break;
        }
        let class = match config.sensing {
            TerrainSensing::GroundTruth => TerrainClass::of_incline(run.sim.terrain().slope_angle(s.base_position.x, s.base_position.y)),
            TerrainSensing::StanceFeet => classifier.update(&run, dt),
        };
        // Only ours switches during the run; Wang's and the fixed gaits hold their first choice.
        if matches!(config.method, Method::MultiGait { .. }) && s.time > trial.stand_time {
            let want = select(class)?;
            if want != requested {
                run.controller.request_gait(want).map_err(quadgait_harness::TrialError::from)?;
                requested = want;
                switches += 1;
            }
        }
        if ticks.is_multiple_of(20) {
            let m = run.metrics();
            samples.push(CourseSample {
                t: s.time,
                x: s.base_position.x,
                gait: run.controller.scheduler().gait(),
                terrain: class,
                cot: if m.distance > 0.0 { m.cot } else { 0.0 },
                stb: m.stb,
            });
        }
    }
    let fall_reason = run.fall().map(str::to_string).or_else(|| (!reached).then(|| format!("timeout: x = {:.2} m of {end:.2} m after {:.1} s", run.sim.state().base_position.x, run.sim.state().time)));
    let success = fall_reason.is_none();
    let m = run.meter_metrics(!success);
    Ok(CourseOutcome {
        method: config.method,
        course: config.course,
        speed: config.speed,
        seed: config.seed,
        success,
        fall_reason,
        cot: m.cot,
        cot_electrical: m.cot_electrical,
        stb: m.stb,
        sim_time: run.sim.state().time,
        switches,
        samples,
    })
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
    /// Runs that reached the end.
    pub successes: usize,
    /// Runs.
    pub runs: usize,
}

/// What a strategy experiment runs: every method on `course` at `runs` seeded speeds, on `jobs` threads.
#[derive(Clone, Debug)]
pub struct StrategyPlan {
    /// The course (a terrain with a course end).
    pub course: TerrainSpec,
    /// Runs per method.
    pub runs: usize,
    /// Seed of the speeds and of each run's perturbations.
    pub seed: u64,
    /// How the methods sense the terrain.
    pub sensing: TerrainSensing,
    /// The robot's actuators.
    pub actuators: Actuators,
    /// Where the controller's state comes from.
    pub state: StateSource,
    /// Worker threads.
    pub jobs: usize,
}

impl StrategyPlan {
    /// The plan's speeds ([`strategy_speeds`]).
    pub fn speeds(&self) -> Vec<f64> {
        strategy_speeds(self.runs, self.seed)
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
pub fn run_strategy(
    model: &RobotModel,
    maps: &StrategyMaps,
    methods: &[Method],
    plan: &StrategyPlan,
    stop: &std::sync::atomic::AtomicBool,
    journal: Option<&RunJournal>,
) -> Result<Vec<CourseOutcome>, ExperimentError> {
    use rayon::prelude::*;
    let (speeds, jobs) = (&plan.speeds(), plan.jobs);
    let work: Vec<(usize, usize)> = (0..methods.len()).flat_map(|m| (0..speeds.len()).map(move |s| (m, s))).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).build().map_err(|e| ExperimentError::Threads(e.to_string()))?;
    let results: Vec<Option<Result<CourseOutcome, ExperimentError>>> = pool.install(|| {
        work.par_iter()
            .map(|&(m, s)| {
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
    if results.iter().any(Option::is_none) {
        return Err(ExperimentError::Interrupted);
    }
    results.into_iter().map(|r| r.expect("checked")).collect()
}

/// The run (index into the speeds) the figure shows: the speed nearest 1.5 m/s.
pub fn figure_run(speeds: &[f64]) -> usize {
    (0..speeds.len()).min_by(|&a, &b| (speeds[a] - 1.5).abs().total_cmp(&(speeds[b] - 1.5).abs())).unwrap_or(0)
}

/// The configuration of run `index` of a method in [`run_strategy`] (the same speed and seed for every method).
pub fn course_config(method: Method, plan: &StrategyPlan, speeds: &[f64], index: usize) -> CourseConfig {
    CourseConfig { method, course: plan.course, speed: speeds[index], seed: plan.seed.wrapping_add(index as u64), sensing: plan.sensing, actuators: plan.actuators, state: plan.state }
}

/// A strategy experiment's results on one course.
#[derive(Clone, Debug, Serialize)]
pub struct StrategyResult {
    /// The course.
    pub course: TerrainSpec,
    /// The robot's actuators (the world the runs come from).
    pub actuators: Actuators,
    /// Where the controller's state came from.
    pub state: StateSource,
    /// The speeds every method ran at.
    pub speeds: Vec<f64>,
    /// The table, one row per method.
    pub table: Vec<TableRow>,
    /// Every run.
    pub runs: Vec<CourseOutcome>,
}

/// Runs the comparison of every method of Table I as `plan` says; with a `journal` file, resumes from
/// the runs it holds and appends each run that finishes (see [`RunJournal`]).
pub fn strategy_result(
    model: &RobotModel,
    maps: &StrategyMaps,
    plan: &StrategyPlan,
    stop: &std::sync::atomic::AtomicBool,
    journal: Option<&std::path::Path>,
) -> Result<StrategyResult, ExperimentError> {
    let methods = Method::TABLE_I;
    let journal = journal.map(|path| RunJournal::open(path, maps, &methods, plan)).transpose()?;
    let outcomes = run_strategy(model, maps, &methods, plan, stop, journal.as_ref())?;
    Ok(StrategyResult { course: plan.course, actuators: plan.actuators, state: plan.state, speeds: plan.speeds(), table: table(&methods, &outcomes), runs: outcomes })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn methods_print_and_parse_back_and_take_the_paper_names() {
        for m in Method::TABLE_I {
            assert_eq!(m.to_string().parse::<Method>().unwrap(), m);
            assert_eq!(m.paper_name().parse::<Method>().unwrap(), m);
        }
        assert_eq!("ours c=0.5".parse::<Method>().unwrap(), Method::MultiGait { c: 0.5 });
        assert_eq!("Multi-Gait c = 0.3".parse::<Method>().unwrap(), Method::MultiGait { c: 0.3 });
        assert_eq!(Method::MultiGait { c: 0.5 }.to_string(), "multi-gait c=0.5");
        assert_eq!(Method::MultiGait { c: 0.5 }.paper_name(), "ours c=0.5");
        assert!("multi-gait c=1.5".parse::<Method>().is_err());
        assert!("gallop".parse::<Method>().unwrap_err().to_string().contains("'gallop'"));
        assert_eq!(serde_json::to_string(&Method::Wang).unwrap(), "\"Wang's method\"");
    }

    fn cell(terrain: TerrainClass, gait: GaitId, speed: f64, cot: f64, stb: f64) -> CellMean {
        CellMean { terrain, gait, speed, cot, stb, trials: 5, failures: 0 }
    }

    #[test]
    fn wang_averages_j_e_over_the_terrains_and_ignores_which_it_is_on() {
        use GaitId::*;
        use TerrainClass::*;
        // At 1.0 m/s, c = 0.5: trot-run J_e 0.2 on flat and 0.8 on the slope (mean 0.5); trot 0.4 on
        // both (mean 0.4): trot, although trot-run is better on flat. At 2.0 m/s trot-run wins both.
        let cells = [
            cell(Flat, Trot, 1.0, 0.4, 0.4),
            cell(Slope, Trot, 1.0, 0.4, 0.4),
            cell(Flat, TrotRun, 1.0, 0.2, 0.2),
            cell(Slope, TrotRun, 1.0, 0.8, 0.8),
            cell(Flat, Trot, 2.0, 0.6, 0.6),
            cell(Slope, Trot, 2.0, 0.6, 0.6),
            cell(Flat, TrotRun, 2.0, 0.3, 0.3),
            cell(Slope, TrotRun, 2.0, 0.5, 0.5),
        ];
        assert_eq!(wang_map(&cells, 0.5), vec![(1.0, Trot), (2.0, TrotRun)]);
        // With c = 0.9 the STB decides: make trot-run's STB low and its CoT high at 1.0 m/s.
        let mut by_c = cells.to_vec();
        by_c[2] = cell(Flat, TrotRun, 1.0, 1.0, 0.1);
        by_c[3] = cell(Slope, TrotRun, 1.0, 1.0, 0.1);
        assert_eq!(wang_map(&by_c, 0.9)[0], (1.0, TrotRun), "J_e(0.9) = 0.19 against trot's 0.4");
        assert_eq!(wang_map(&by_c, 0.1)[0], (1.0, Trot), "J_e(0.1) = 0.91 against 0.4");
        let maps = StrategyMaps { map: GaitMap::new(&[1.0, 2.0]).unwrap(), wang: wang_map(&cells, 0.5) };
        for class in TerrainClass::ALL {
            assert_eq!(maps.select(Method::Wang, class, 1.4).unwrap(), Trot, "the nearest swept speed, either terrain");
            assert_eq!(maps.select(Method::Wang, class, 1.6).unwrap(), TrotRun);
        }
    }

    #[test]
    fn a_map_without_the_row_is_an_error_not_a_trot() {
        let speeds = [0.5, 1.0];
        let mut map = GaitMap::new(&speeds).unwrap();
        map.insert(TerrainClass::Flat, 0.5, &[GaitId::Walk, GaitId::TrotRun]).unwrap();
        let maps = StrategyMaps::from_map(map).unwrap();
        assert_eq!(maps.select(Method::MultiGait { c: 0.5 }, TerrainClass::Flat, 0.9).unwrap(), GaitId::TrotRun);
        assert_eq!(maps.select(Method::Wang, TerrainClass::Slope, 0.6).unwrap(), GaitId::Walk, "Wang's ignores the terrain");
        let missing = maps.select(Method::MultiGait { c: 0.5 }, TerrainClass::Slope, 0.9).unwrap_err();
        assert!(matches!(missing, ExperimentError::MapLookup { terrain: TerrainClass::Slope, .. }), "{missing}");
        let no_c = maps.select(Method::MultiGait { c: 0.7 }, TerrainClass::Flat, 0.9).unwrap_err();
        assert!(no_c.to_string().contains("c = 0.7"), "{no_c}");
    }
}
