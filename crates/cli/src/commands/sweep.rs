//! `quadgait sweep` and `quadgait map`: the paper's Fig. 6 and 7.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use clap::Args;
use quadgait_experiments::sweep_maps::{incline_map_json, incline_map_of_folders, maps_of_sweep, Energy, MapsError};
use quadgait_model::RobotModel;
use quadgait_experiments::sweep::{run_sweep, SweepConfig, SweepError, SweepOptions};

use super::print_json;
use crate::CliError;

/// A flag set by the first SIGINT or SIGTERM; a second one exits at once (status 130).
pub fn stop_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let handler_flag = flag.clone();
    // A handler can only be installed once per process; later calls keep the first flag.
    let _ = ctrlc::set_handler(move || {
        if handler_flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
        eprintln!("\nstopping: what is finished is saved (again to quit at once)");
    });
    flag
}

fn sweep_error(e: SweepError) -> CliError {
    // Every sweep error is about its input: the configuration, the output folder or its results file.
    match e {
        SweepError::Output { .. } => CliError::Input(format!("--out: {e}").replace("resume it", "continue it with --resume")),
        SweepError::Threads(reason) => CliError::Input(format!("--jobs: {reason}")),
        other => CliError::Input(other.to_string()),
    }
}

#[derive(Args, Debug)]
pub struct SweepArgs {
    /// A TOML file with the grid (speeds, gaits, terrains, repetitions, duration, seed) and, in
    /// sections, the settings laid over every trial's defaults ([controller], [estimator], [plant],
    /// [sensors]; docs/settings.md).
    #[arg(long, conflicts_with = "quick")]
    config: Option<PathBuf>,
    /// The small CI subset (trot and trot-run at 0.5 and 1.5 m/s on flat, 1 repetition, 2 s).
    #[arg(long)]
    quick: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Continue the sweep in --out, running only the trials it lacks.
    #[arg(long)]
    resume: bool,
    /// Folder for the results (results.jsonl).
    #[arg(long)]
    out: PathBuf,
    /// Where the controller's state comes from, overriding the configuration's `state` (estimated, the
    /// default, or ground-truth; docs/estimation.md).
    #[arg(long)]
    state: Option<quadgait_harness::StateSource>,
    /// The physics engine, overriding the configuration's `engine`: rapier or mujoco (a build with
    /// `--features mujoco`; docs/engines.md).
    #[arg(long)]
    engine: Option<quadgait_harness::Engine>,
    /// Friction μ of the world, overriding the configuration's `friction` (Rapier: the ground's;
    /// MuJoCo: the feet's and the ground's; default the engine's model: 0.8, 0.4).
    #[arg(long, allow_negative_numbers = true)]
    friction: Option<f64>,
    /// Print the report as JSON.
    #[arg(long)]
    json: bool,
}

pub fn sweep(args: &SweepArgs) -> Result<(), CliError> {
    let mut config = match (&args.config, args.quick) {
        (Some(path), _) => {
            let config = SweepConfig::from_toml_file(path).map_err(|e| CliError::Input(e.to_string()))?;
            if let Some(note) = config.settings.unused_note("quadgait sweep", &quadgait_harness::Settings::STUDY) {
                eprintln!("{note}");
            }
            config
        }
        (None, true) => SweepConfig::quick(),
        (None, false) => SweepConfig::default(),
    };
    if let Some(state) = args.state {
        config.state = state;
    }
    config.settings = config.settings.with_engine(args.engine, args.friction).map_err(super::settings_error)?;
    config.validate().map_err(|e| CliError::Input(format!("quadgait sweep: {e}")))?;
    let jobs = args.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(CliError::Input("--jobs: must be at least 1".into()));
    }
    let options = SweepOptions { jobs, resume: args.resume, progress: !args.json, stop: stop_flag() };
    let report = run_sweep(&RobotModel::go2(), &config, &args.out, &options).map_err(sweep_error)?;
    if args.json {
        print_json(&report)?;
    } else {
        outln!(
            "{} of {} trials done ({} this run, {} before), {} failed, {:.1} s; results in {}",
            report.already_done + report.ran,
            report.total,
            report.ran,
            report.already_done,
            report.failures,
            report.wall_time,
            report.results.display()
        );
    }
    if report.interrupted {
        return Err(CliError::Interrupted(format!("interrupted: continue with --resume --out {}", args.out.display())));
    }
    Ok(())
}

#[derive(Args, Debug)]
pub struct MapArgs {
    /// The sweep folder (with results.jsonl).
    #[arg(long)]
    sweep: PathBuf,
    /// Where to write the map (JSON, loadable by gait-core).
    #[arg(long)]
    out: PathBuf,
    /// Folder for the figures: fig6 (CoT, STB against speed) and fig7 (the maps), PNG and SVG.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Which CoT the map trades against STB: mechanical (the paper's positive joint work, the
    /// default, comparable with the paper's maps) or electrical (what the battery pays).
    #[arg(long, default_value = "mechanical")]
    energy: Energy,
    /// Build quadgait's incline map instead (docs/strategy.md): the trials of --sweep (the paper's,
    /// 0° and 12°) and of these sweep folders, comma-separated: first a sweep over uniform inclines,
    /// whose speeds are the map's, then any crossing sweeps (`out/reproduce/sweep-inclines`, then
    /// `out/reproduce/sweep-crossings/*`).
    #[arg(long, value_delimiter = ',', num_args = 1..)]
    inclines: Vec<PathBuf>,
}

pub fn map(args: &MapArgs) -> Result<(), CliError> {
    if !args.inclines.is_empty() {
        return incline_map(args);
    }
    let (map, cells) = maps_of_sweep(&args.sweep, args.energy).map_err(|e: MapsError| CliError::Input(e.to_string()))?;
    let text = quadgait_experiments::sweep_maps::map_json(&map, &args.sweep, args.energy).map_err(|e: MapsError| CliError::Input(e.to_string()))?;
    std::fs::write(&args.out, text).map_err(|e| CliError::Input(format!("--out: {}: {e}", args.out.display())))?;
    outln!("map of {} cells ({} energy) written to {}", cells.len(), args.energy, args.out.display());
    for terrain in map.terrains() {
        for c in map.coefficients(terrain) {
            let row = map.row(terrain, c).map_err(|e| CliError::Run(e.to_string()))?;
            let names: Vec<&str> = row.iter().map(|g| g.name()).collect();
            outln!("  {terrain:<5} c = {c:.1}: {}", names.join(" "));
        }
    }
    outln!("the paper's findings (SPEC §8) in this sweep:");
    out!("{}", quadgait_experiments::findings::findings_markdown(&quadgait_experiments::findings::sweep_findings(&cells, &map)));
    if let Some(dir) = &args.plot {
        let written = quadgait_report::plot::sweep_figures(&cells, &map, dir).map_err(|e| CliError::Input(format!("--plot: {e}")))?;
        for p in written {
            outln!("figure       {}", p.display());
        }
    }
    Ok(())
}

/// `quadgait map --inclines`: the incline map of the sweeps, written as JSON, its rows printed.
fn incline_map(args: &MapArgs) -> Result<(), CliError> {
    if args.plot.is_some() {
        return Err(CliError::Input("--plot: draws the paper's maps (Fig. 6 and 7), not an incline map; leave out --inclines or --plot".into()));
    }
    let folders: Vec<&std::path::Path> = args.inclines.iter().map(PathBuf::as_path).collect();
    let maps = incline_map_of_folders(&args.sweep, &folders, args.energy).map_err(|e| CliError::Input(e.to_string()))?;
    let dirs: Vec<&std::path::Path> = std::iter::once(args.sweep.as_path()).chain(folders.iter().copied()).collect();
    let text = incline_map_json(&maps, &dirs, args.energy).map_err(|e| CliError::Input(e.to_string()))?;
    let build = &maps.blind;
    std::fs::write(&args.out, text).map_err(|e| CliError::Input(format!("--out: {}: {e}", args.out.display())))?;
    let map = &build.map;
    outln!("incline map of {} cells ({} energy, {} inclines × {} speeds with the midpoints) written to {}", build.cells.len(), args.energy, map.inclines().len(), map.speeds().len(), args.out.display());
    let speeds: Vec<String> = map.speeds().iter().map(|v| v.to_string()).collect();
    outln!("  speeds (m/s): {}", speeds.join(" "));
    for &c in map.coefficients() {
        for &incline in map.inclines().iter().rev() {
            let row = map.row(c, incline).map_err(|e| CliError::Run(e.to_string()))?;
            let names: Vec<String> = row.iter().map(|x| format!("{}{}", x.gait.name(), if x.eligible { "" } else { "*" })).collect();
            outln!("  {incline:+5.1}° c = {c:.1}: {}", names.join(" "));
        }
    }
    outln!("{} of {} cells × c have no eligible gait (starred: the fallback, the gait with the fewest trials that fell or missed the speed)", build.fallbacks.len(), map.inclines().len() * map.speeds().len() * map.coefficients().len());
    Ok(())
}
