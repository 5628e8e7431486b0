//! The strategy stages of `reproduce`: a comparison on one course (kept when finished), the incline
//! sweep and map of quadgait's strategy, and the report's section on it with the acceptance checks of
//! issue 20.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use quadgait_experiments::strategy::{comparison_statistics, evaluation_family, strategy_of, ComparisonStatistics, Course, CourseOutcome, Method, SeedSet, StrategyMaps, StrategyPlan, StrategyResult, TableRow, TerrainSensing, EVALUATION_FAMILY_COURSES, EVALUATION_FAMILY_RUNS, EVALUATION_SEED};
use quadgait_experiments::incline_sweeps::{run_incline_sweeps, InclineSweeps, InclineSweepsReport};
use quadgait_experiments::sweep::{SweepConfig, SweepOptions, CROSSING_REPEATED_FROM, CROSSING_REPETITIONS};
use quadgait_experiments::sweep_maps::{incline_map_json, incline_map_of_folders};
use quadgait_gait_core::Ahead;
use quadgait_metrics::InclineMapBuild;
use quadgait_model::RobotModel;

use crate::reproduce_setup::{set_aside_other_sweep, ReproduceConfig, ReproduceError};
use crate::strategy_files::{statistics_markdown, strategy_experiment};

fn stage(stage: &'static str) -> impl Fn(String) -> ReproduceError {
    move |reason| ReproduceError::Stage { stage, reason }
}

/// How many runs a course stage makes, and the first run's seed (in the reproduction's seed set).
#[derive(Clone, Copy, Debug)]
pub(crate) struct CourseRuns {
    /// Runs per method.
    pub runs: usize,
    /// The first run's seed; run i has `first + i`.
    pub first: u64,
}

/// Runs the comparison of `methods` on `course` into `out/strategy` (its `runs`), resuming from its journal (which holds every finished run with
/// the maps, speeds, seeds and world they came from, and is replaced if any differs: runs of another
/// map are never reused).
pub(crate) fn course_stage(model: &RobotModel, maps: &StrategyMaps, course: Course, methods: &[Method], runs: CourseRuns, config: &ReproduceConfig, stop: &AtomicBool) -> Result<StrategyResult, ReproduceError> {
    let plan = StrategyPlan { course, runs: runs.runs, seed: runs.first, seeds: config.seeds, sensing: TerrainSensing::for_state(config.state, false), actuators: config.actuators, state: config.state, jobs: config.jobs, settings: config.settings.clone() };
    strategy_experiment(model, maps, methods, &plan, &config.out.join("strategy"), stop).map_err(|e| if stop.load(Ordering::Relaxed) { ReproduceError::Interrupted } else { stage("strategy")(e.to_string()) })
}

/// The held-out family of random courses ([`evaluation_family`]; two of them with one run each in
/// the quick variant), each compared like the built-in courses, and the comparison over the whole
/// family (its runs pooled, paired by seed). `None` on the development seeds, which have no family.
pub(crate) fn family_stage(model: &RobotModel, maps: &StrategyMaps, methods: &[Method], config: &ReproduceConfig, stop: &AtomicBool, say: &dyn Fn(&str)) -> Result<Option<FamilyResult>, ReproduceError> {
    if config.seeds != SeedSet::Evaluation {
        return Ok(None);
    }
    let (courses, runs) = if config.quick { (2, 1) } else { (EVALUATION_FAMILY_COURSES as usize, EVALUATION_FAMILY_RUNS) };
    let mut results = Vec::with_capacity(courses);
    for (k, (course, first)) in evaluation_family().into_iter().take(courses).enumerate() {
        if stop.load(Ordering::Relaxed) {
            return Err(ReproduceError::Interrupted);
        }
        say(&format!("strategy on {} (held-out family, {} of {courses})", course.name, k + 1));
        results.push(course_stage(model, maps, course, methods, CourseRuns { runs, first }, config, stop)?);
    }
    let pooled: Vec<CourseOutcome> = results.iter().flat_map(|r| r.runs.iter().cloned()).collect();
    let statistics = comparison_statistics(methods, strategy_of(methods), &pooled, 0.5, EVALUATION_SEED).map_err(|e| stage("held-out family")(e.to_string()))?;
    Ok(Some(FamilyResult { courses: results, statistics }))
}

/// What the course runs' seeds are, for the report.
fn seeds_text(seeds: SeedSet) -> String {
    match seeds {
        SeedSet::Evaluation => format!("On the **held-out evaluation seeds** (run seeds from {EVALUATION_SEED}, with their own speeds and perturbations) and the held-out family of random courses: nothing in the strategy was tuned on them (docs/strategy.md); `quadgait reproduce --development` gives the same tables on the development seeds, on which changes of the strategy are judged."),
        SeedSet::Development => "On the **development seeds** (run seeds from 0, the runs the strategy is tuned on: this is not the acceptance; `quadgait reproduce` without `--development` judges it on held-out seeds and courses).".into(),
    }
}

/// The held-out family's comparisons: each course's, and that over the family.
pub(crate) struct FamilyResult {
    /// Each random course's comparison.
    pub courses: Vec<StrategyResult>,
    /// Every method over the family's runs, and the strategy's paired comparisons with the others.
    pub statistics: ComparisonStatistics,
}

/// What the incline stage produced.
pub(crate) struct InclineStage {
    /// The blind map, its cells and fallbacks.
    pub build: InclineMapBuild,
    /// The maps of the views of the ground ahead (the blind one among them).
    pub preview: quadgait_gait_core::PreviewMaps,
    /// Per view, the cells × c where no gait was eligible.
    pub preview_fallbacks: Vec<(Ahead, Vec<quadgait_metrics::Fallback>)>,
    /// The incline and crossing sweeps: trials configured and needed, their cost.
    pub sweeps: InclineSweepsReport,
    /// Their terrains.
    pub terrains: Vec<String>,
}

/// Runs (or resumes) the incline sweep into `out/sweep-inclines` and the crossing sweeps into
/// `out/sweep-crossings/<speed>`, as far as the map needs them
/// ([`run_incline_sweeps`](quadgait_experiments::incline_sweeps::run_incline_sweeps); a folder of
/// another configuration is set aside first), and builds quadgait's incline map from them and the
/// paper's sweep in `paper_sweep` (at the incline sweep's speeds) into `out/map-inclines.json`.
pub(crate) fn incline_stage(model: &RobotModel, config: &ReproduceConfig, paper_sweep: &Path, options: &SweepOptions) -> Result<InclineStage, ReproduceError> {
    let world = |c: SweepConfig| SweepConfig { actuators: config.actuators, state: config.state, settings: config.settings.clone(), ..c };
    let uniform = world(if config.quick { SweepConfig::inclines_quick() } else { SweepConfig::inclines() });
    let crossings: Vec<(SweepConfig, PathBuf)> = uniform.speeds.iter().map(|&speed| (world(SweepConfig::crossings(speed, config.quick)), config.out.join("sweep-crossings").join(format!("{speed}")))).collect();
    let sweeps = InclineSweeps { paper: paper_sweep.to_path_buf(), uniform: (uniform, config.out.join("sweep-inclines")), crossings, energy: config.energy };
    for (sweep, dir) in std::iter::once(&sweeps.uniform).chain(&sweeps.crossings) {
        set_aside_other_sweep(dir, sweep, "incline sweep")?;
    }
    let report = run_incline_sweeps(model, &sweeps, options).map_err(|e| stage("incline sweep")(e.to_string()))?;
    if report.interrupted || options.stop.load(Ordering::Relaxed) {
        return Err(ReproduceError::Interrupted);
    }
    let mut terrains: Vec<String> = sweeps.uniform.0.terrains.iter().map(|t| t.to_string()).collect();
    terrains.push(if config.quick {
        "level onto −12° and +12° (one sweep per speed, three speeds around it, the corner 1 s into the window)".into()
    } else {
        format!("level onto −12° and +12°, and the crest of a 12° ridge (+12° onto −12°) (one sweep per speed, three speeds around it, each once below {CROSSING_REPEATED_FROM} m/s and {CROSSING_REPETITIONS} times from it, the corner 1 s into the window)")
    });
    let dirs: Vec<&Path> = std::iter::once(paper_sweep).chain(report.folders.iter().map(PathBuf::as_path)).collect();
    let maps = incline_map_of_folders(dirs[0], &dirs[1..], config.energy).map_err(|e| stage("incline map")(e.to_string()))?;
    let text = incline_map_json(&maps, &dirs, config.energy).map_err(|e| stage("incline map")(e.to_string()))?;
    std::fs::write(config.out.join("map-inclines.json"), text).map_err(|e| stage("incline map")(e.to_string()))?;
    Ok(InclineStage { build: maps.blind, preview: maps.preview.maps, preview_fallbacks: maps.preview.fallbacks, sweeps: report, terrains })
}

/// An incline map for c = 0.5 as a Markdown table: a row per swept incline, a column per speed, the
/// fallback cells (no gait eligible) starred.
fn incline_map_markdown(map: &quadgait_gait_core::InclineMap, c: f64) -> String {
    let mut out = String::from("| incline \\ speed (m/s) |");
    for v in map.speeds() {
        let _ = write!(out, " {v} |");
    }
    out.push_str("\n|---|");
    out.push_str(&"---|".repeat(map.speeds().len()));
    out.push('\n');
    for &incline in map.inclines().iter().rev() {
        let _ = write!(out, "| {incline:+}° |");
        for cell in map.row(c, incline).unwrap_or(&[]) {
            let _ = write!(out, " {}{} |", cell.gait, if cell.eligible { "" } else { "*" });
        }
        out.push('\n');
    }
    out
}

/// The acceptance check for the strategy `ours` on `name` (a course, or the family): its successes
/// against the most reliable fixed baseline's, its mean J_e against every fixed baseline's, Wang's and
/// the paper's multi-gait strategy's (c = 0.5) where they ran, and whether each of those differences
/// is significant.
fn acceptance_row(name: &str, statistics: &ComparisonStatistics, ours: Method) -> String {
    let get = |m: Method| statistics.methods.iter().find(|x| x.method == m);
    let Some(mine) = get(ours) else { return format!("| {name} | (no runs of {ours}) | | | | |\n") };
    let fixed = Method::FIXED_BASELINES.iter().filter_map(|&m| get(m)).max_by_key(|x| x.successes);
    let rivals: Vec<Method> = Method::FIXED_BASELINES.iter().copied().chain([Method::Wang { c: 0.5 }, Method::MultiGait { c: 0.5 }]).filter(|m| get(*m).is_some()).collect();
    let worst_gap = rivals.iter().filter_map(|&m| get(m)).map(|x| x.j_e.mean - mine.j_e.mean).fold(f64::INFINITY, f64::min);
    let significant = rivals.iter().all(|&m| statistics.baselines.iter().any(|b| b.baseline == m && b.significant && b.difference.mean < 0.0));
    let reliable = fixed.is_none_or(|f| mine.successes >= f.successes);
    format!(
        "| {} | {}/{} | {} | {} | {:.3} | {} | {} |\n",
        name,
        mine.successes,
        mine.runs,
        fixed.map_or("—".into(), |f| format!("{} {}/{}", f.method, f.successes, f.runs)),
        if reliable { "yes" } else { "**no**" },
        mine.j_e.mean,
        if worst_gap > 0.0 { format!("yes (by {worst_gap:.3} at least)") } else { format!("**no** ({:+.3} against the best of them)", -worst_gap) },
        if significant { "yes, against each" } else { "**not against each**" },
    )
}

/// The report's part on the held-out family: how it is drawn, a line per course, and the comparison
/// over the family.
fn family_markdown(family: &FamilyResult, ours: Method) -> String {
    let mut out = String::new();
    let runs = family.courses.first().map_or(0, |c| c.speeds.len());
    let _ = writeln!(
        out,
        "### The held-out family of random courses\n\n{} courses drawn from held-out seeds by `--course random:SEED` (2 m of level ground, then 2–5 sections of 2–8 m at −12° to +12°, a quarter of them on a lower friction, and a speed profile of one to three steps within 0.3–2.7 m/s), {runs} {} each on held-out run seeds: courses nothing in the strategy was chosen or tuned on. Per course (success, J_e with c = 0.5, failures at the caps):\n",
        family.courses.len(),
        if runs == 1 { "run" } else { "runs" }
    );
    let methods: Vec<Method> = family.statistics.methods.iter().map(|m| m.method).collect();
    out.push_str("| course | terrain | speeds (from x m: m/s) |");
    for m in &methods {
        let _ = write!(out, " {m} |");
    }
    out.push_str("\n|---|---|---|");
    out.push_str(&"---|".repeat(methods.len()));
    out.push('\n');
    for c in &family.courses {
        let speeds = match &c.course.speeds {
            quadgait_experiments::strategy::SpeedPlan::Profile(steps) => steps.iter().map(|s| format!("{}: {}", s.from, s.speed)).collect::<Vec<_>>().join(", "),
            quadgait_experiments::strategy::SpeedPlan::Drawn => "drawn".into(),
        };
        let _ = write!(out, "| {} | `{}` | {speeds} |", c.course.name, c.course.terrain);
        for m in &methods {
            match c.statistics.methods.iter().find(|x| x.method == *m) {
                Some(x) => {
                    let _ = write!(out, " {}/{}, {:.3} |", x.successes, x.runs, x.j_e.mean);
                }
                None => out.push_str(" — |"),
            }
        }
        out.push('\n');
    }
    let _ = writeln!(out, "\nOver the family ({ours} against each other method, paired by run):\n\n{}", statistics_markdown(&family.statistics));
    out
}

/// The report's section on quadgait's strategy: the map, the sweep's cost, each new course's
/// comparison, and the acceptance checks on every course.
pub(crate) fn adaptive_section(stage: &InclineStage, paper_courses: &[StrategyResult], new_courses: &[StrategyResult], family: Option<&FamilyResult>, seeds: SeedSet, ours: Method) -> String {
    let mut out = String::from("## quadgait's strategy: inclines both ways, eligible gaits, no chatter (issue 20)\n\n");
    let b = &stage.build;
    let _ = writeln!(
        out,
        "\"{ours}\" looks its gait up in a map indexed by the incline under the feet (signed along the heading: + uphill) and the commanded speed, built from the paper's sweep (0° and 12°) and incline sweeps on {} of which the map needed {} trials of {} configured (they cost {:.0} simulated seconds, {:.0} core-seconds, about {:.0} s on 2 cores): one repetition of each gait, incline and speed first, the others only where it stayed up and held the speed, the crossings only of gaits good on the ground they start from, and every trial left out of a column where no gait is eligible, since a gait with one bad trial in a cell is out of it and its other trials there can change only a fallback; the map is that of every trial. Between swept inclines the nearest answers (midway: the steeper); the map has a column at each swept speed, answering within 0.1 m/s of it (the range its crossing trials cover), and one at each midpoint between two, answering the speeds between, where a gait is eligible only if it is eligible at both neighbours (its J_e their mean); a gait is eligible in a cell only if every repetition there stayed up and held the commanded speed (within 10 % or 0.1 m/s) and every crossing from that incline at that speed did too (the gait walked there meets the corner: level ground onto ±12°, so a level cell answers for whatever comes next, and the crest from +12° onto −12°; the crossings at the speed and 0.1 m/s either side, within the swept speeds), and J_e is minimised over the eligible gaits; a cell with none falls back to the gait with the fewest trials that fell or missed the speed (starred below; {} of {} cells × c). A gait selector holds the row until the incline is 1.5° past the midpoint, the column until the speed is 0.05 m/s past it, and a gait for at least 1 s; a change of incline keeps the gait while it is eligible in the new cell (a switch on a terrain's corner is what no sweep trial measured), a change of speed takes the new cell's gait. Methods: fixed trot, trot-run and bound (the gaits that stay up at the courses' speeds on every swept incline; walk and run fall on every course, docs/strategy.md), Wang's method (c = 0.5, terrain-agnostic, chosen at the start), the paper's strategy (two-class map) and {ours}; every method runs on the same speeds and seeds.\n",
        stage.terrains.join(", "),
        stage.sweeps.needed,
        stage.sweeps.configured,
        stage.sweeps.sim_seconds,
        stage.sweeps.core_seconds,
        stage.sweeps.core_seconds / 2.0,
        b.fallbacks.len(),
        b.map.inclines().len() * b.map.speeds().len() * b.map.coefficients().len(),
    );
    let layer = |a| stage.preview.layer(a);
    let fallbacks = |a| stage.preview_fallbacks.iter().find(|(v, _)| *v == a).map_or(0, |(_, f)| f.len());
    let _ = writeln!(
        out,
        "With a preview of the ground ahead (\"lookahead c=C\"; the Go2's LiDAR as a height scan along the heading, samples every 0.1 m to 8 m with 2 cm of noise, ground hidden behind an edge missing), the map has a layer per view of the ground within 2.5 s of the command (at least 2 m, never past the course's end): the same incline (no corner in view: the uniform trials alone decide), a rise or a drop of more than 4.5° onto another swept incline, or a hidden stretch (a drop), where the crossings of that kind from the cell's incline decide (a kind not swept from there counts every crossing from it, as the blind map does), and both at once, where the blind map answers. The selector moves between the layers as between rows (a change of view keeps the gait while it is eligible), so a corner that comes into view switches the gait on the level ground before it; within 1.5 s of a corner (at the robot's own forward speed) no change is begun, and the gait walked is kept through the corner. Fallback cells × c: {} with the same ground ahead, {} with a rise, {} with a drop (blind: {}).\n",
        fallbacks(Ahead::Same),
        fallbacks(Ahead::Rise),
        fallbacks(Ahead::Drop),
        b.fallbacks.len(),
    );
    let _ = writeln!(out, "The blind map for c = 0.5 (`map-inclines.json` holds every c and every view):\n\n{}", incline_map_markdown(&b.map, 0.5));
    let _ = writeln!(out, "With the same ground ahead:\n\n{}", incline_map_markdown(layer(Ahead::Same), 0.5));
    for s in new_courses {
        let _ = writeln!(out, "### {} (`{}`)\n\n![{}](strategy/{}.png)\n\n{}", s.course.name, s.course.terrain, s.course.name, s.course.name, statistics_markdown(&s.statistics));
        let mean = |f: &dyn Fn(&TableRow) -> f64| s.table.iter().find(|r| r.method == ours).map_or(0.0, f);
        let _ = writeln!(out, "{ours}: {:.1} gait switches and {:.2} s in transitions per run on average; {} fallback-cell entries, {} lookups beyond the map, {} gaits kept across a change of incline and {} changes dropped as too near a corner in view over all runs.\n", mean(&|r| r.switches), mean(&|r| r.transition_time), mean(&|r| f64::from(r.selector.fallbacks)), mean(&|r| f64::from(r.selector.outside)), mean(&|r| f64::from(r.selector.kept)), mean(&|r| f64::from(r.selector.late)));
    }
    let _ = writeln!(
        out,
        "### Acceptance on every course ({ours})\n\n{}\n\nSuccess: the end reached without a fall, in time and at the commanded pace. J_e with c = 0.5 (failures at the caps), mean over runs; significance from the paired comparisons above (95 % bootstrap interval of the mean difference below 0).\n\n| course | {ours} success | most reliable fixed gait | as reliable? | {ours} J_e | J_e below every fixed gait's, Wang's and multi-gait c=0.5's? | significantly? |\n|---|---|---|---|---|---|---|",
        seeds_text(seeds)
    );
    for s in paper_courses.iter().chain(new_courses) {
        out.push_str(&acceptance_row(&s.course.name, &s.statistics, ours));
    }
    if let Some(family) = family {
        out.push_str(&acceptance_row(&format!("held-out family ({} random courses)", family.courses.len()), &family.statistics, ours));
    }
    out.push('\n');
    if let Some(family) = family {
        out.push_str(&family_markdown(family, ours));
    }
    out
}
