//! The multi-gait strategy and its baselines on courses of changing terrain (SPEC §7, the paper's
//! Table I and Fig. 8).

use gait_core::{GaitId, GaitMap, TerrainClass};
use metrics::{cell_means, combined_index, CellMean};
use quadgait_model::RobotModel;
use serde::Serialize;

use crate::trial::{TrialConfig, TrialError, TrialRun};

mod journal;
pub use journal::RunJournal;

/// The courses: the terrains a strategy run crosses, from x = 0 to their course end.
pub const COURSES: [&str; 3] = ["flat-slope", "continuous-slope", "up-down"];

/// How a method picks its gait.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Method {
    /// The multi-gait strategy with stability weight c: map[terrain under the robot][c](speed), switched
    /// through the FSM whenever the selection changes.
    Ours(f64),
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
    pub fn all() -> Vec<Method> {
        vec![Method::FixedTrot, Method::FixedTrotRun, Method::Wang, Method::Ours(0.1), Method::Ours(0.3), Method::Ours(0.5), Method::Ours(0.7), Method::Ours(0.9)]
    }

    /// The method's name as in Table I.
    pub fn name(&self) -> String {
        match self {
            Method::Ours(c) => format!("ours c={c}"),
            Method::FixedTrot => "trot".into(),
            Method::FixedTrotRun => "trot-run".into(),
            Method::Wang => "Wang's method".into(),
        }
    }

    /// The method of a Table I name ("trot", "trot-run", "wang", "ours c=0.5"; case and spaces aside).
    pub fn parse(name: &str) -> Result<Method, String> {
        let key: String = name.chars().filter(|c| !c.is_whitespace()).collect::<String>().to_lowercase();
        match key.as_str() {
            "trot" => return Ok(Method::FixedTrot),
            "trot-run" => return Ok(Method::FixedTrotRun),
            "wang" | "wang'smethod" => return Ok(Method::Wang),
            _ => {}
        }
        Method::all()
            .into_iter()
            .find(|m| m.name().replace(' ', "") == key)
            .ok_or_else(|| format!("'{name}' is not a method; valid: {}", Method::all().iter().map(Method::name).collect::<Vec<_>>().join(", ")))
    }
}

/// Where the terrain class under the robot comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum TerrainSensing {
    /// The simulator's ground truth under the base.
    GroundTruth,
    /// Estimated from the stance feet: the incline of the line through the front and rear stance feet,
    /// low-passed (τ = 0.2 s), with hysteresis (slope above 5°, flat again below 3°).
    StanceFeet,
}

/// The inclination (rad) above which the ground counts as a slope for the ground-truth class.
const SLOPE_CLASS_THRESHOLD: f64 = 0.05;

/// The terrain-agnostic map of Wang's method: for each speed, the gait of lowest J_e (c = 0.5) averaged
/// over the terrain classes.
pub fn wang_map(cells: &[CellMean]) -> Vec<(f64, GaitId)> {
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
                    let js: Vec<f64> = cells.iter().filter(|c| c.gait == g && (c.speed - v).abs() < 1e-6).map(|c| combined_index(0.5, c.stb, c.cot)).collect();
                    (!js.is_empty()).then(|| (g, js.iter().sum::<f64>() / js.len() as f64))
                })
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map_or(GaitId::Trot, |(g, _)| g);
            (v, best)
        })
        .collect()
}

/// The gait of the nearest swept speed in a speed → gait list (ties to the lower speed).
fn nearest(list: &[(f64, GaitId)], speed: f64) -> GaitId {
    let mut best = list[0];
    for &(v, g) in list {
        if (v - speed).abs() < (best.0 - speed).abs() - 1e-9 {
            best = (v, g);
        }
    }
    best.1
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
        StrategyMaps { map, wang: wang_map(cells) }
    }

    /// The maps from a map alone (Wang's list then uses the map's c = 0.5 rows, averaged by voting the
    /// terrain classes' choices in gait-id order); prefer [`StrategyMaps::from_cells`].
    pub fn from_map(map: GaitMap) -> StrategyMaps {
        let wang = map
            .speeds()
            .iter()
            .enumerate()
            .map(|(i, &v)| {
                let picks: Vec<GaitId> = map.terrains().filter_map(|t| map.row(t, 0.5).ok().map(|r| r[i])).collect();
                (v, picks.iter().copied().min().unwrap_or(GaitId::Trot))
            })
            .collect();
        StrategyMaps { map, wang }
    }
}

/// One course run.
#[derive(Clone, Debug)]
pub struct CourseConfig {
    /// The method.
    pub method: Method,
    /// The course (a terrain spec).
    pub course: String,
    /// Commanded forward speed (m/s).
    pub speed: f64,
    /// Seed.
    pub seed: u64,
    /// Terrain sensing.
    pub sensing: TerrainSensing,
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
    /// Method name.
    pub method: String,
    /// Course.
    pub course: String,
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

/// Low-passed, hysteretic terrain class from the stance feet.
struct FootSlopeEstimator {
    angle: f64,
    class: TerrainClass,
}

impl FootSlopeEstimator {
    fn update(&mut self, feet: &[nalgebra::Vector3<f64>; 4], stance: &[bool; 4], dt: f64) -> TerrainClass {
        let front: Vec<_> = (0..2).filter(|&l| stance[l]).map(|l| feet[l]).collect();
        let rear: Vec<_> = (2..4).filter(|&l| stance[l]).map(|l| feet[l]).collect();
        if let (Some(f), Some(r)) = (front.first(), rear.first()) {
            let dx = f.x - r.x;
            if dx.abs() > 0.2 {
                let raw = ((f.z - r.z) / dx).atan();
                self.angle += (raw - self.angle) * (dt / 0.2).min(1.0);
            }
        }
        self.class = match self.class {
            TerrainClass::Flat if self.angle.abs() > 5f64.to_radians() => TerrainClass::Slope,
            TerrainClass::Slope if self.angle.abs() < 3f64.to_radians() => TerrainClass::Flat,
            c => c,
        };
        self.class
    }
}

/// Runs one course run.
pub fn run_course(model: &RobotModel, maps: &StrategyMaps, config: &CourseConfig) -> Result<CourseOutcome, TrialError> {
    run_course_observed(model, maps, config, &mut |_, _| {})
}

/// Runs one course run, calling `observe(run, last)` after every tick (for a recording), with `last`
/// true on the final one.
pub fn run_course_observed(model: &RobotModel, maps: &StrategyMaps, config: &CourseConfig, observe: &mut dyn FnMut(&TrialRun, bool)) -> Result<CourseOutcome, TrialError> {
    let terrain = quadgait_model::Terrain::parse(&config.course).map_err(|e| TrialError::Input(format!("--course: {e}")))?;
    let end = terrain.course_end().ok_or_else(|| TrialError::Input(format!("--course: '{}' is not a course (it has no end)", config.course)))?;
    if !(config.speed.is_finite() && config.speed > 0.0) {
        return Err(TrialError::Input(format!("speed {} m/s is not positive", config.speed)));
    }
    let select = |class: TerrainClass| -> GaitId {
        match config.method {
            Method::Ours(c) => maps.map.lookup(class, c, config.speed).unwrap_or(GaitId::Trot),
            Method::FixedTrot => GaitId::Trot,
            Method::FixedTrotRun => GaitId::TrotRun,
            Method::Wang => nearest(&maps.wang, config.speed),
        }
    };
    let start_class = if terrain.slope_angle(0.0, 0.0).abs() > SLOPE_CLASS_THRESHOLD { TerrainClass::Slope } else { TerrainClass::Flat };
    let mut trial = TrialConfig::new(select(start_class), config.speed, &config.course);
    trial.seed = config.seed;
    trial.settle_time = 0.0;
    let timeout = trial.window_start() + 2.0 * end / config.speed + 5.0;
    trial.duration = timeout;
    let mut run = TrialRun::new(model, trial.clone())?;
    let mut requested = trial.gait;
    let mut switches = 0;
    let mut estimator = FootSlopeEstimator { angle: 0.0, class: start_class };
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
        let tel = run.controller.telemetry();
        let class = match config.sensing {
            TerrainSensing::GroundTruth => {
                if run.sim.terrain().slope_angle(s.base_position.x, s.base_position.y).abs() > SLOPE_CLASS_THRESHOLD { TerrainClass::Slope } else { TerrainClass::Flat }
            }
            TerrainSensing::StanceFeet => estimator.update(&tel.feet, &tel.contacts.map(|c| c.is_stance()), dt),
        };
        // Only ours switches during the run; Wang's and the fixed gaits hold their first choice.
        if matches!(config.method, Method::Ours(_)) && s.time > trial.stand_time {
            let want = select(class);
            if want != requested {
                run.controller.request_gait(want)?;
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
        method: config.method.name(),
        course: config.course.clone(),
        speed: config.speed,
        seed: config.seed,
        success,
        fall_reason,
        cot: m.cot,
        stb: m.stb,
        sim_time: run.sim.state().time,
        switches,
        samples,
    })
}

/// One row of the comparison table.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct TableRow {
    /// Method.
    pub method: String,
    /// Mean CoT over the runs (failures at 1.25).
    pub cot: f64,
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
    /// The course (a terrain spec with an end).
    pub course: String,
    /// Runs per method.
    pub runs: usize,
    /// Seed of the speeds and of each run's perturbations.
    pub seed: u64,
    /// How the methods sense the terrain.
    pub sensing: TerrainSensing,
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
    let mut rng = control::SeededRng::new(seed ^ 0x57a7_e91e);
    (0..runs).map(|_| (rng.uniform(0.3, 2.7) * 1000.0).round() / 1000.0).collect()
}

/// The table of `outcomes` per method, in the methods' order.
pub fn table(methods: &[Method], outcomes: &[CourseOutcome]) -> Vec<TableRow> {
    methods
        .iter()
        .map(|m| {
            let name = m.name();
            let mine: Vec<&CourseOutcome> = outcomes.iter().filter(|o| o.method == name).collect();
            let n = mine.len().max(1) as f64;
            TableRow {
                method: name,
                cot: mine.iter().map(|o| o.cot).sum::<f64>() / n,
                stb: mine.iter().map(|o| o.stb).sum::<f64>() / n,
                successes: mine.iter().filter(|o| o.success).count(),
                runs: mine.len(),
            }
        })
        .collect()
}

/// The table as Markdown, next to the paper's values where given.
pub fn table_markdown(rows: &[TableRow], paper: Option<&[(&str, f64, f64, u32)]>) -> String {
    let mut out = String::from("| method | CoT | STB | success |");
    if paper.is_some() {
        out.push_str(" paper CoT | paper STB | paper success |");
    }
    out.push_str("\n|---|---|---|---|");
    if paper.is_some() {
        out.push_str("---|---|---|");
    }
    out.push('\n');
    for r in rows {
        out.push_str(&format!("| {} | {:.3} | {:.3} | {}/{} |", r.method, r.cot, r.stb, r.successes, r.runs));
        if let Some(p) = paper {
            match p.iter().find(|(name, ..)| *name == r.method) {
                Some((_, cot, stb, succ)) => out.push_str(&format!(" {cot:.3} | {stb:.3} | {succ}/30 |")),
                None => out.push_str(" | | |"),
            }
        }
        out.push('\n');
    }
    out
}

/// The paper's Table I (SPEC §8): method, CoT, STB, successes of 30.
pub const PAPER_TABLE: [(&str, f64, f64, u32); 8] = [
    ("trot", 0.383, 0.145, 29),
    ("trot-run", 0.532, 0.512, 23),
    ("Wang's method", 0.331, 0.220, 29),
    ("ours c=0.1", 0.299, 0.355, 29),
    ("ours c=0.3", 0.316, 0.283, 29),
    ("ours c=0.5", 0.330, 0.118, 30),
    ("ours c=0.7", 0.340, 0.117, 30),
    ("ours c=0.9", 0.344, 0.109, 30),
];

/// The cell means a strategy needs (re-exported for callers holding sweep rows).
pub fn cells_of(records: &[metrics::TrialRecord]) -> Vec<CellMean> {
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
) -> Result<Vec<CourseOutcome>, TrialError> {
    use rayon::prelude::*;
    let (speeds, jobs) = (&plan.speeds(), plan.jobs);
    let work: Vec<(usize, usize)> = (0..methods.len()).flat_map(|m| (0..speeds.len()).map(move |s| (m, s))).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).build().map_err(|e| TrialError::Input(format!("--jobs: {e}")))?;
    let results: Vec<Option<Result<CourseOutcome, TrialError>>> = pool.install(|| {
        work.par_iter()
            .map(|&(m, s)| {
                if stop.load(std::sync::atomic::Ordering::Relaxed) {
                    return None;
                }
                if let Some(done) = journal.and_then(|j| j.finished(m, s)) {
                    return Some(Ok(done.clone()));
                }
                // Every method meets the same speed and the same perturbations at run s.
                let config = course_config(methods[m], &plan.course, speeds, s, plan.seed, plan.sensing);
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
        return Err(TrialError::Input("interrupted".into()));
    }
    results.into_iter().map(|r| r.expect("checked")).collect()
}

/// The run (index into the speeds) the figure shows: the speed nearest 1.5 m/s.
pub fn figure_run(speeds: &[f64]) -> usize {
    (0..speeds.len()).min_by(|&a, &b| (speeds[a] - 1.5).abs().total_cmp(&(speeds[b] - 1.5).abs())).unwrap_or(0)
}

/// The configuration of run `index` of a method in [`run_strategy`] (the same speed and seed for every method).
pub fn course_config(method: Method, course: &str, speeds: &[f64], index: usize, seed: u64, sensing: TerrainSensing) -> CourseConfig {
    CourseConfig { method, course: course.to_string(), speed: speeds[index], seed: seed.wrapping_add(index as u64), sensing }
}

/// A strategy experiment's results on one course.
#[derive(Clone, Debug, Serialize)]
pub struct StrategyResult {
    /// The course.
    pub course: String,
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
) -> Result<StrategyResult, TrialError> {
    let methods = Method::all();
    let journal = journal.map(|path| RunJournal::open(path, maps, &methods, plan)).transpose()?;
    let outcomes = run_strategy(model, maps, &methods, plan, stop, journal.as_ref())?;
    Ok(StrategyResult { course: plan.course.clone(), speeds: plan.speeds(), table: table(&methods, &outcomes), runs: outcomes })
}

/// Runs the comparison on `course` and writes, into `out`, `<course>.runs.jsonl` (each run as it ends;
/// an interrupted experiment resumes from it), `<course>.md`, `.csv`, `.json` (the table and every run) and `<course>.png`/`.svg` (one run per method at the speed nearest 1.5 m/s).
pub fn strategy_experiment(
    model: &RobotModel,
    maps: &StrategyMaps,
    plan: &StrategyPlan,
    out: &std::path::Path,
    stop: &std::sync::atomic::AtomicBool,
) -> Result<StrategyResult, TrialError> {
    let course = plan.course.as_str();
    let io = |e: std::io::Error| TrialError::Input(format!("--out: {}: {e}", out.display()));
    std::fs::create_dir_all(out).map_err(io)?;
    let journal = out.join(format!("{course}.runs.jsonl"));
    let result = strategy_result(model, maps, plan, stop, Some(&journal))?;
    let paper = (course == "flat-slope").then_some(&PAPER_TABLE[..]);
    std::fs::write(out.join(format!("{course}.md")), table_markdown(&result.table, paper)).map_err(io)?;
    let mut csv = String::from("method,cot,stb,successes,runs\n");
    for r in &result.table {
        csv.push_str(&format!("{},{:.6},{:.6},{},{}\n", r.method, r.cot, r.stb, r.successes, r.runs));
    }
    std::fs::write(out.join(format!("{course}.csv")), csv).map_err(io)?;
    std::fs::write(out.join(format!("{course}.json")), serde_json::to_string_pretty(&result).expect("serialisable") + "\n").map_err(io)?;
    // The figure: every method's run at the speed nearest 1.5 m/s (runs are ordered by method, then speed).
    let pick = figure_run(&result.speeds);
    let chosen: Vec<&CourseOutcome> = (0..Method::all().len()).map(|m| &result.runs[m * result.speeds.len() + pick]).collect();
    for ext in ["png", "svg"] {
        let title = format!("{course} at {:.2} m/s", result.speeds[pick]);
        crate::plot::course_figure(course, &chosen, &out.join(format!("{course}.{ext}")), &title).map_err(|e| TrialError::Input(e.to_string()))?;
    }
    Ok(result)
}
