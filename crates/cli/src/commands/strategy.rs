//! `quadgait strategy`: the multi-gait strategy against its baselines (the paper's Table I, Fig. 8).

use std::path::PathBuf;

use clap::Args;
use quadgait_experiments::strategy::{course_config, figure_run, run_course_observed, Course, Method, SeedSet, StrategyMaps, StrategyPlan, TerrainSensing};
use quadgait_experiments::sweep_maps::Energy;
use quadgait_gait_core::GaitMap;
use quadgait_harness::{Actuators, StateSource};
use quadgait_model::RobotModel;
use quadgait_report::strategy_files::{paper_table, strategy_experiment, table_markdown};

use super::print_json;
use super::sweep::stop_flag;
use crate::errors::experiment_error;
use crate::CliError;

#[derive(Args, Debug)]
pub struct StrategyArgs {
    /// The velocity-gait map (from `quadgait map`).
    #[arg(long)]
    map: PathBuf,
    /// The sweep the map came from, for Wang's terrain-agnostic map (default: the map's c = 0.5 rows).
    #[arg(long)]
    sweep: Option<PathBuf>,
    /// The course: flat-slope, continuous-slope, up-down (the paper's), speed-profile, downhill-first,
    /// friction-change, random:SEED (a course drawn from the seed: level ground, then 2–5 sections of
    /// 2–8 m at −12°…+12°, some on a lower friction, and a speed profile of 1–3 steps), any terrain
    /// spec with a course end, or a course file (`.toml`: sections and a speed profile; docs/strategy.md).
    #[arg(long, default_value = "flat-slope")]
    course: String,
    /// quadgait's incline map (from `quadgait map --inclines`, or `reproduce`'s map-inclines.json), for the adaptive and lookahead strategies (lookahead needs the map's layers per view of the ground ahead, written since 2026-12-22).
    #[arg(long)]
    incline_map: Option<PathBuf>,
    /// The methods, comma-separated (default: the paper's Table I; with --incline-map, the comparison
    /// of "lookahead c=0.5" with fixed trot, trot-run and bound, Wang's method, the paper's strategy and
    /// "adaptive c=0.5", lookahead left out for a map without its layers).
    #[arg(long, value_delimiter = ',')]
    methods: Vec<Method>,
    /// Runs per method.
    #[arg(long, default_value_t = 30)]
    runs: usize,
    /// Seed of the speeds and perturbations (run i has SEED + i): a development seed; the held-out evaluation seeds are `quadgait reproduce`'s alone and refused (docs/strategy.md).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The robot's actuators: ideal or go2 (docs/actuators.md).
    #[arg(long, default_value = "go2")]
    actuators: Actuators,
    /// Which CoT the Wang map is built from with --sweep: mechanical (the paper's) or electrical.
    #[arg(long, default_value = "mechanical")]
    energy: Energy,
    /// Where the controller's state comes from: estimated (the Go2's simulated IMU and encoders through
    /// the state estimator, and its ground plane under the feet, which also gives the terrain class) or ground-truth (the simulator's state
    /// and terrain); docs/estimation.md.
    #[arg(long, default_value = "estimated")]
    state: StateSource,
    /// With --state ground-truth: take the terrain class from a ground plane fitted to the stance feet
    /// instead of the simulator's terrain (on estimated state it always comes from the feet).
    #[arg(long)]
    estimate_terrain: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Folder for the table (Markdown, CSV, JSON) and the figure.
    #[arg(long, default_value = "out/strategy")]
    out: PathBuf,
    /// Record the figure run (the speed nearest 1.5 m/s) of --record-method to this MCAP file.
    #[arg(long)]
    record: Option<PathBuf>,
    /// The method whose figure run --record records: trot, trot-run, wang, "multi-gait c=0.5" (or the
    /// paper's "ours c=0.5").
    #[arg(long, default_value = "multi-gait c=0.5", requires = "record")]
    record_method: Method,
    /// A settings document (TOML): its [controller], [estimator], [plant] and [sensors] laid over every
    /// run's defaults, and [policy] (the selector, lookahead's scan reading) for the maps' methods
    /// (docs/settings.md).
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Print the result as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    engine: super::locomotion::EngineArgs,
}

pub fn strategy(args: &StrategyArgs) -> Result<(), CliError> {
    // The held-out evaluation seeds are `reproduce`'s alone: refused before anything is loaded.
    SeedSet::Development.check("--seed", args.seed, args.runs).map_err(experiment_error)?;
    if args.runs == 0 {
        return Err(CliError::Input("--runs: must be at least 1".into()));
    }
    let settings = args.engine.settings(super::load_settings(args.config.as_deref(), "quadgait strategy", &quadgait_harness::Settings::STRATEGY)?)?;
    let policy = settings.policy().map_err(super::settings_error)?;
    settings.study(args.actuators, args.state).map_err(super::settings_error)?;
    let course = if args.course.ends_with(".toml") { Course::from_toml_file(std::path::Path::new(&args.course)) } else { Course::named(&args.course) }.map_err(|e| CliError::Input(format!("--course: {e}")))?;
    super::check_output_dir("--out", &args.out)?;
    let text = std::fs::read_to_string(&args.map).map_err(|e| CliError::Input(format!("--map: {}: {e}", args.map.display())))?;
    let map: GaitMap = serde_json::from_str(&text).map_err(|e| CliError::Input(format!("--map: {}: {e}", args.map.display())))?;
    let maps = match &args.sweep {
        Some(dir) => {
            let (_, cells) = quadgait_experiments::sweep_maps::maps_of_sweep(dir, args.energy).map_err(|e| CliError::Input(format!("--sweep: {e}")))?;
            StrategyMaps::from_cells(map, &cells)
        }
        None => StrategyMaps::from_map(map).map_err(|e| CliError::Input(format!("--map: {}: {e}", args.map.display())))?,
    };
    let maps = match &args.incline_map {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| CliError::Input(format!("--incline-map: {}: {e}", path.display())))?;
            match quadgait_experiments::sweep_maps::read_incline_maps(&text).map_err(|e| CliError::Input(format!("--incline-map: {}: {e}", path.display())))? {
                (_, Some(preview)) => maps.with_preview(preview),
                (blind, None) => maps.with_incline(blind),
            }
        }
        None => maps,
    };
    let maps = StrategyMaps { policy, ..maps };
    let methods = match (args.methods.is_empty(), maps.incline.is_some()) {
        (false, _) => args.methods.clone(),
        // An incline-map file from before the views of the ground ahead: the comparison without lookahead.
        (true, true) => Method::comparison(0.5).into_iter().filter(|m| maps.preview.is_some() || !matches!(m, Method::Lookahead { .. })).collect(),
        (true, false) => Method::TABLE_I.to_vec(),
    };
    let record_method = args.record_method;
    let model = RobotModel::go2();
    // Refuse a bad --record before the long experiment, not after it.
    let recorder = super::locomotion::recorder_for(args.record.as_deref(), false, &model)?;
    let jobs = args.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let sensing = TerrainSensing::for_state(args.state, args.estimate_terrain);
    let stop = stop_flag();
    let plan = StrategyPlan { course: course.clone(), runs: args.runs, seed: args.seed, seeds: SeedSet::Development, sensing, actuators: args.actuators, state: args.state, jobs, settings };
    let engine = plan.resolved_settings().map_err(super::settings_error)?.engine;
    let result = strategy_experiment(&model, &maps, &methods, &plan, &args.out, &stop).map_err(|e| {
        if stop.load(std::sync::atomic::Ordering::Relaxed) { CliError::Interrupted("interrupted: finished runs are kept; run the same command again to resume".into()) } else { experiment_error(e) }
    })?;
    if let Some(mut rec) = recorder {
        // Runs are deterministic: this is the very run of the table and the figure.
        let config = course_config(record_method, &plan, &result.speeds, figure_run(&result.speeds));
        let outcome = run_course_observed(&model, &maps, &config, &mut |r, last| rec.tick(r, last)).map_err(|e| CliError::Run(e.to_string()))?;
        let settings = plan.resolved_settings().map_err(super::settings_error)?;
        rec.finish(outcome.sim_time, &super::locomotion::WithSettings { outcome: &outcome, settings }).map_err(|e| CliError::Run(e.to_string()))?;
        eprintln!("recorded {} at {:.2} m/s to {}", outcome.method, outcome.speed, args.record.as_ref().expect("recording").display());
    }
    if args.json {
        return print_json(&result);
    }
    let speeds = if course.draws_speeds() { "speeds from [0.3, 2.7] m/s".to_string() } else { "the course's speed profile".to_string() };
    outln!("{} runs per method on {} ({} engine) with {} actuators on {} state, {speeds} (seed {}):", args.runs, course.name, engine, args.actuators, args.state, args.seed);
    let paper = if methods == Method::TABLE_I { paper_table(&course.terrain) } else { None };
    out!("{}", table_markdown(&result.table, paper));
    outln!("written to {}", args.out.display());
    Ok(())
}
