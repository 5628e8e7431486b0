//! `quadgait reproduce`: the whole paper in one folder: the transitions (Fig. 5), the sweep (Fig. 6),
//! the maps (Fig. 7), the strategy table (Table I) and the other courses (Fig. 8), and a report that
//! sets every figure and table next to the paper's values and says which findings hold. Each stage
//! keeps its outputs, so an interrupted run resumes where it stopped.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use quadgait_experiments::findings::{findings_markdown, sweep_findings};
use quadgait_experiments::strategy::{Course, Method, SeedSet, StrategyMaps, StrategyResult, TableRow, COURSES};
use quadgait_experiments::sweep::{run_sweep, SweepConfig, SweepOptions};
use quadgait_experiments::sweep_maps::{maps_of_sweep, Energy};
use quadgait_experiments::transition::{run_transition, TransitionConfig, TransitionOutcome};
use quadgait_gait_core::GaitId;
use quadgait_harness::{Actuators, StateSource};
use quadgait_model::{RobotModel, TerrainSpec};

pub use crate::reproduce_setup::{ReproduceConfig, ReproduceError};
use crate::reproduce_setup::set_aside_other_sweep;
use crate::reproduce_strategy::CourseRuns;
use crate::strategy_files::{paper_table, statistics_markdown, table_markdown, table_orderings};

/// The findings file of a reproduction (`findings.json`), read by another's ablation table.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct FindingsFile {
    /// The engine, world, energy and state: "rapier / go2 / mechanical / estimated", "mujoco / go2 /
    /// mechanical / estimated", … (files written before the engine existed leave it out: Rapier; those
    /// written before the state existed say only the world and the energy: ground truth).
    pub world: String,
    /// Quick or full.
    pub quick: bool,
    /// Each finding: the claim and whether it holds.
    pub findings: Vec<(String, bool)>,
}

fn stage(stage: &'static str) -> impl Fn(String) -> ReproduceError {
    move |reason| ReproduceError::Stage { stage, reason }
}

/// What the reproduction produced.
#[derive(Clone, Debug, serde::Serialize)]
pub struct ReproduceReport {
    /// The report's path.
    pub report: PathBuf,
    /// Wall time of this invocation (s).
    pub wall_time: f64,
    /// Findings that hold, of all checked.
    pub findings_holding: usize,
    /// Findings checked.
    pub findings: usize,
}

fn transitions(model: &RobotModel, out: &Path, quick: bool, actuators: Actuators, state: StateSource, settings: &quadgait_harness::Settings, stop: &AtomicBool) -> Result<Vec<(String, TransitionOutcome)>, ReproduceError> {
    let cases = [("fig5a", vec![GaitId::Trot, GaitId::Walk, GaitId::Trot, GaitId::TrotRun], 1.2), ("fig5b", vec![GaitId::Trot, GaitId::Bound, GaitId::Trot, GaitId::Run], 1.9)];
    let mut done = Vec::new();
    for (name, sequence, speed) in cases {
        if stop.load(Ordering::Relaxed) {
            return Err(ReproduceError::Interrupted);
        }
        let json = out.join(format!("{name}.json"));
        let mut config = TransitionConfig::new(sequence.clone(), speed);
        config.trial = config.trial.with_actuators(actuators).with_state(state);
        settings.apply_to_trial(&mut config.trial).map_err(|e| stage("transitions")(e.to_string()))?;
        let resolved = quadgait_harness::StudySettings::of(&config.trial);
        if quick {
            config.hold = 1.5;
        }
        // A finished stage is kept: its figure and summary are already on disk.
        // A finished stage is kept when it is of this world (its figure and summary are on disk).
        let kept = std::fs::read_to_string(&json)
            .ok()
            .and_then(|t| serde_json::from_str::<TransitionOutcome>(&t).ok())
            .filter(|o| o.actuators == Some(actuators) && o.state.unwrap_or(StateSource::GroundTruth) == state)
            .filter(|o| o.settings.as_ref().map_or(settings.is_empty(), |s| *s == resolved))
            .filter(|_| out.join(format!("{name}.png")).exists());
        let outcome = match kept {
            Some(o) => o,
            None => {
                let o = run_transition(model, &config).map_err(|e| stage("transitions")(e.to_string()))?;
                let names: Vec<&str> = sequence.iter().map(|g| g.name()).collect();
                let title = format!("{} at {speed} m/s, T_s = {} s", names.join(" → "), config.ts);
                for ext in ["png", "svg"] {
                    crate::plot::transition_figure(&o, &out.join(format!("{name}.{ext}")), &title).map_err(|e| stage("transitions")(e.to_string()))?;
                }
                std::fs::write(&json, serde_json::to_string_pretty(&o).expect("serialisable")).map_err(|e| stage("transitions")(e.to_string()))?;
                o
            }
        };
        done.push((name.to_string(), outcome));
    }
    Ok(done)
}

/// Runs (or resumes) the whole reproduction.
pub fn reproduce(model: &RobotModel, config: &ReproduceConfig, stop: &std::sync::Arc<AtomicBool>) -> Result<ReproduceReport, ReproduceError> {
    let started = Instant::now();
    let out = &config.out;
    std::fs::create_dir_all(out).map_err(|e| stage("output")(format!("{}: {e}", out.display())))?;
    let say = |msg: &str| {
        if config.progress {
            eprintln!("[{:6.1} s] {msg}", started.elapsed().as_secs_f64());
        }
    };

    say("transitions (Fig. 5)");
    let fig5 = transitions(model, out, config.quick, config.actuators, config.state, &config.settings, stop)?;

    say("sweep (Fig. 6)");
    let sweep_config = SweepConfig { actuators: config.actuators, state: config.state, settings: config.settings.clone(), ..if config.quick { SweepConfig::reproduce_quick() } else { SweepConfig::default() } };
    let sweep_dir = out.join("sweep");
    let options = SweepOptions { jobs: config.jobs, resume: true, progress: config.progress, stop: stop.clone() };
    set_aside_other_sweep(&sweep_dir, &sweep_config, "sweep")?;
    let sweep = run_sweep(model, &sweep_config, &sweep_dir, &options).map_err(|e| stage("sweep")(e.to_string()))?;
    if sweep.interrupted || stop.load(Ordering::Relaxed) {
        return Err(ReproduceError::Interrupted);
    }

    say("maps (Fig. 7)");
    let (map, cells) = maps_of_sweep(&sweep_dir, config.energy).map_err(|e| stage("maps")(e.to_string()))?;
    let text = quadgait_experiments::sweep_maps::map_json(&map, &sweep_dir, config.energy).map_err(|e| stage("maps")(e.to_string()))?;
    std::fs::write(out.join("map.json"), text).map_err(|e| stage("maps")(e.to_string()))?;
    crate::plot::sweep_figures(&cells, &map, out).map_err(|e| stage("maps")(e.to_string()))?;
    let findings = sweep_findings(&cells, &map);
    let maps = StrategyMaps { policy: config.settings.policy().map_err(|e| stage("maps")(e.to_string()))?, ..StrategyMaps::from_cells(map, &cells) };

    say("sweep over inclines and the incline map (quadgait's strategy)");
    let inclines = crate::reproduce_strategy::incline_stage(model, config, &sweep_dir, &options)?;
    let maps = maps.with_preview(inclines.preview.clone());
    // quadgait's strategy with a preview of the ground ahead; the blind one ("adaptive c=0.5") is left
    // out of the reproduction to keep its time (`quadgait strategy --methods` runs it).
    let ours = Method::Lookahead { c: 0.5 };

    let runs = if config.quick { 3 } else { 30 };
    let mut strategies: Vec<StrategyResult> = Vec::new();
    // The paper's courses: its Table I, the fixed baselines it lacks (bound) and quadgait's strategy,
    // on the same runs.
    let paper_methods: Vec<Method> = Method::TABLE_I.iter().copied().chain(Method::FIXED_BASELINES.into_iter().filter(|m| !Method::TABLE_I.contains(m))).chain([ours]).collect();
    for terrain in COURSES {
        let course = Course::drawn(terrain).map_err(|e| stage("strategy")(e.to_string()))?;
        if stop.load(Ordering::Relaxed) {
            return Err(ReproduceError::Interrupted);
        }
        say(&format!("strategy on {} (Table I / Fig. 8)", course.name));
        strategies.push(crate::reproduce_strategy::course_stage(model, &maps, course, &paper_methods, CourseRuns { runs, first: config.seeds.first_seed() }, config, stop)?);
    }
    let mut new_courses: Vec<StrategyResult> = Vec::new();
    let methods: Vec<Method> = Method::comparison(0.5).into_iter().filter(|m| !matches!(m, Method::Adaptive { .. })).collect();
    for course in [Course::speed_profile(), Course::downhill_first(), Course::friction_change()] {
        if stop.load(Ordering::Relaxed) {
            return Err(ReproduceError::Interrupted);
        }
        say(&format!("strategy on {} (quadgait's strategy)", course.name));
        new_courses.push(crate::reproduce_strategy::course_stage(model, &maps, course, &methods, CourseRuns { runs, first: config.seeds.first_seed() }, config, stop)?);
    }
    let family = crate::reproduce_strategy::family_stage(model, &maps, &methods, config, stop, &say)?;

    say("report");
    let mut report = String::new();
    let resolved = config.settings.study(config.actuators, config.state).map_err(|e| stage("report")(e.to_string()))?;
    let (engine, friction) = (resolved.engine, resolved.plant.friction);
    let _ = writeln!(report, "# quadgait reproduces \"A Novel Multi-Gait Strategy for Stable and Efficient Quadruped Robot Locomotion\"\n");
    let _ = writeln!(
        report,
        "{} run in the {} world (actuators {}, maps from {} CoT; docs/actuators.md) on {} state (docs/estimation.md; the terrain class from {}): the sweep holds {} trials; {} runs per method and course on the {} (run seeds from {}). Generated by `quadgait reproduce{}`. Values are quadgait's (the {} engine: {}; its own controller); the paper's (ROS + Gazebo) are beside them where it gives numbers. \"multi-gait c=C\" is the paper's \"ours\" with stability weight C. SPEC §8: absolute values depend on the simulator and controller; the orderings are what a faithful reproduction should show.\n",
        if config.quick { "Quick" } else { "Full" },
        config.actuators,
        config.actuators,
        config.energy,
        config.state,
        if config.state == StateSource::Estimated { "the ground plane under the feet" } else { "the simulator's terrain" },
        sweep.total,
        runs,
        if config.seeds == SeedSet::Evaluation { "held-out evaluation seeds, with a held-out family of random courses (nothing in the strategy was tuned on them)" } else { "development seeds (the runs the strategy is tuned on; not the acceptance)" },
        config.seeds.first_seed(),
        args_text(config),
        engine,
        match engine {
            quadgait_harness::Engine::Rapier => "quadgait's Go2 in Rapier",
            quadgait_harness::Engine::Mujoco => "Unitree's Go2 MJCF in MuJoCo 3.17",
        }
    );
    if config.settings.document().is_none() {
        let _ = writeln!(report, "Settings: quadgait's defaults (no `--config`). Every results file's header holds the settings its trials ran with, resolved.\n");
    } else {
        let text = toml::to_string(&config.settings).unwrap_or_default();
        let _ = writeln!(report, "Settings: the document `{}` laid over quadgait's defaults (docs/settings.md); every results file's header holds the settings its trials ran with, resolved.\n\n```toml\n{text}```\n", config.settings.source());
    }
    let _ = writeln!(report, "## Gait transitions (Fig. 5)\n");
    for (name, o) in &fig5 {
        let _ = writeln!(report, "![{name}]({name}.png)\n");
        let _ = writeln!(
            report,
            "{}: {} (mean speed {:.2} m/s){}\n",
            o.reached.join(" → "),
            if o.success { "completed without a fall" } else { "did not complete" },
            o.mean_speed,
            o.fall_reason.as_ref().map(|r| format!(", {r}")).unwrap_or_default()
        );
    }
    let _ = writeln!(report, "The paper: trot → walk → trot → trot-run at 1.2 m/s and trot → bound → trot → run at 1.9 m/s, T_s = 0.5 s, smooth switching.\n");
    let _ = writeln!(report, "## CoT and STB against speed (Fig. 6)\n\n![fig6](fig6.png)\n\nFailures are marked with crosses and counted at the caps (CoT 1.25, STB 1.36).\n");
    let _ = writeln!(report, "## Velocity-gait maps (Fig. 7)\n\n![fig7](fig7.png)\n\n### The paper's findings about the sweep and the maps\n\n{}", findings_markdown(&findings));
    let mut all_findings = findings.clone();
    for s in &strategies {
        let name = &s.course.name;
        let title = if s.course.terrain == TerrainSpec::FLAT_SLOPE { "Strategy comparison on flat-slope (Table I)".to_string() } else { format!("Strategy comparison on {name} (Fig. 8)") };
        // The paper's table and orderings hold its methods only.
        let table_i: Vec<TableRow> = s.table.iter().filter(|r| Method::TABLE_I.contains(&r.method)).cloned().collect();
        let _ = writeln!(report, "## {title}\n\n{}\n![{name}](strategy/{name}.png)\n", table_markdown(&table_i, paper_table(&s.course.terrain)));
        let _ = writeln!(report, "The same runs with their 95 % intervals, with quadgait's strategy ({ours}, on the same speeds and seeds), and it against each other method:\n\n{}", statistics_markdown(&s.statistics));
        // The orderings compare the CoT the maps were built from.
        let rows: Vec<TableRow> = match config.energy {
            Energy::Mechanical => table_i,
            Energy::Electrical => table_i.iter().map(|r| TableRow { cot: r.cot_electrical, ..r.clone() }).collect(),
        };
        let orderings = table_orderings(&rows);
        let _ = writeln!(report, "Orderings of the paper's Table I on this course:\n\n{}", findings_markdown(&orderings));
        if s.course.terrain == TerrainSpec::FLAT_SLOPE {
            all_findings.extend(orderings);
        }
    }
    let _ = writeln!(report, "{}", crate::reproduce_strategy::adaptive_section(&inclines, &strategies, &new_courses, family.as_ref(), config.seeds, ours));
    let mut world = format!("{} / {} / {} / {}", engine, config.actuators, config.energy, config.state);
    if friction != engine.default_friction() {
        world.push_str(&format!(" / μ {friction}"));
    }
    if let Some(document) = config.settings.document() {
        world.push_str(&format!(" / {document}"));
    }
    let file = FindingsFile { world: world.clone(), quick: config.quick, findings: all_findings.iter().map(|f| (f.claim.to_string(), f.holds)).collect() };
    std::fs::write(out.join("findings.json"), serde_json::to_string_pretty(&file).expect("serialisable") + "\n").map_err(|e| stage("report")(e.to_string()))?;
    if !config.compare.is_empty() {
        let _ = writeln!(report, "{}", ablation_table(&file, &config.compare).map_err(stage("report"))?);
    }
    let holding = all_findings.iter().filter(|f| f.holds).count();
    let _ = writeln!(report, "## Summary\n\n{holding} of {} findings hold (sweep, maps and the Table I orderings on flat-slope). Wall time of this invocation: {:.0} s.", all_findings.len(), started.elapsed().as_secs_f64());
    let path = out.join("report.md");
    std::fs::write(&path, report).map_err(|e| stage("report")(e.to_string()))?;
    Ok(ReproduceReport { report: path, wall_time: started.elapsed().as_secs_f64(), findings_holding: holding, findings: all_findings.len() })
}

/// The command line that produced `config`'s run.
fn args_text(config: &ReproduceConfig) -> String {
    let mut s = String::new();
    if config.quick {
        s.push_str(" --quick");
    }
    if config.seeds == SeedSet::Development {
        s.push_str(" --development");
    }
    let _ = write!(s, " --actuators {} --energy {} --state {}", config.actuators, config.energy, config.state);
    if let Some(document) = config.settings.document() {
        let _ = write!(s, " --config {document}");
    }
    if let Ok(settings) = config.settings.study(config.actuators, config.state) {
        if settings.engine != quadgait_harness::Engine::Rapier {
            let _ = write!(s, " --engine {}", settings.engine);
        }
        if settings.plant.friction != settings.engine.default_friction() {
            let _ = write!(s, " --friction {}", settings.plant.friction);
        }
    }
    s
}

/// The ablation table: each finding of `this` run, holding (✓) or not (✗), beside the same finding in
/// the reproductions in `others` (folders with a `findings.json`).
fn ablation_table(this: &FindingsFile, others: &[PathBuf]) -> Result<String, String> {
    let mut files = vec![this.clone()];
    for dir in others {
        let path = dir.join("findings.json");
        let text = std::fs::read_to_string(&path).map_err(|e| format!("--compare: {}: {e}", path.display()))?;
        let f: FindingsFile = serde_json::from_str(&text).map_err(|e| format!("--compare: {}: {e}", path.display()))?;
        if f.quick != this.quick {
            return Err(format!("--compare: {} is a {} run, this one is {}", dir.display(), if f.quick { "quick" } else { "full" }, if this.quick { "quick" } else { "full" }));
        }
        files.push(f);
    }
    let mut out = String::from("## Which findings survive another engine, real motors and estimated state (ablation)\n\nEach of the paper's findings and Table I orderings on flat-slope, in each world (engine / actuators / the CoT the maps and orderings use / the controller's state; files without an engine are Rapier's, files without a state are ground truth): ✓ holds, ✗ does not, · not checked there.\n\n| finding |");
    for f in &files {
        let _ = write!(out, " {} |", f.world);
    }
    out.push_str("\n|---|");
    out.push_str(&"---|".repeat(files.len()));
    out.push('\n');
    for (claim, _) in &this.findings {
        let _ = write!(out, "| {claim} |");
        for f in &files {
            let mark = match f.findings.iter().find(|(c, _)| c == claim) {
                Some((_, true)) => "✓",
                Some((_, false)) => "✗",
                None => "·",
            };
            let _ = write!(out, " {mark} |");
        }
        out.push('\n');
    }
    out.push_str("| **holding** |");
    for f in &files {
        let _ = write!(out, " {} of {} |", f.findings.iter().filter(|(_, h)| *h).count(), f.findings.len());
    }
    out.push('\n');
    Ok(out)
}
