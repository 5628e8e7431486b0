//! `quadgait reproduce`: the whole paper into one folder with a report.

use std::path::PathBuf;

use clap::Args;
use quadgait_experiments::sweep_maps::Energy;
use quadgait_harness::{Actuators, StateSource};
use quadgait_experiments::strategy::SeedSet;
use quadgait_model::RobotModel;
use quadgait_report::reproduce::{reproduce as run, ReproduceConfig, ReproduceError};

use super::print_json;
use super::sweep::stop_flag;
use crate::CliError;

#[derive(Args, Debug, Default)]
pub struct ReproduceArgs {
    /// The small variant: a 24-trial sweep, 3 runs per method and course, two courses of the held-out family once.
    #[arg(long)]
    quick: bool,
    /// The output folder (default out/reproduce, out/reproduce-quick with --quick, with -development after it with --development).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// The robot's actuators: go2 (the Go2's motors) or ideal (the world of quadgait before issue 17).
    #[arg(long, default_value = "go2")]
    actuators: Actuators,
    /// Which CoT the maps trade against STB: mechanical (the paper's) or electrical.
    #[arg(long, default_value = "mechanical")]
    energy: Energy,
    /// Where the controller's state comes from: estimated (the Go2's simulated IMU and encoders through
    /// the state estimator, and its ground plane under the feet) or ground-truth (the simulator's state
    /// and terrain); docs/estimation.md.
    #[arg(long, default_value = "estimated")]
    state: StateSource,

    /// Run the courses on the development seeds (seed 0: the runs the strategy is tuned on), without
    /// the held-out family of random courses; the default is the held-out evaluation seeds and family,
    /// on which the report's acceptance is judged (docs/strategy.md).
    #[arg(long)]
    development: bool,
    /// Finished reproductions (folders) to compare with in the report's ablation table.
    #[arg(long, value_delimiter = ',')]
    compare: Vec<PathBuf>,
    /// A settings document (TOML): its [controller], [estimator], [plant] and [sensors] laid over every
    /// trial's defaults, its [policy] over the maps' methods' (docs/settings.md). Every results file
    /// records the settings its trials ran with.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Print the summary as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    engine: super::locomotion::EngineArgs,
}

pub fn reproduce(args: &ReproduceArgs) -> Result<(), CliError> {
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from(format!("out/reproduce{}{}", if args.quick { "-quick" } else { "" }, if args.development { "-development" } else { "" })));
    let jobs = args.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(CliError::Input("--jobs: must be at least 1".into()));
    }
    let settings = args.engine.settings(super::load_settings(args.config.as_deref(), "quadgait reproduce", &quadgait_harness::Settings::STRATEGY)?)?;
    settings.policy().map_err(super::settings_error)?;
    settings.study(args.actuators, args.state).map_err(super::settings_error)?;
    // An unusable output folder is the user's input, found before any work.
    super::check_output_dir("--out", &out)?;
    let config = ReproduceConfig { quick: args.quick, out: out.clone(), jobs, progress: !args.json, actuators: args.actuators, energy: args.energy, state: args.state, seeds: if args.development { SeedSet::Development } else { SeedSet::Evaluation }, compare: args.compare.clone(), settings };
    let stop = stop_flag();
    let report = run(&RobotModel::go2(), &config, &stop).map_err(|e| match e {
        ReproduceError::Interrupted => CliError::Interrupted(format!("interrupted: run the same command again to resume into {}", out.display())),
        other => CliError::Run(other.to_string()),
    })?;
    if args.json {
        return print_json(&report);
    }
    outln!("{} of {} findings hold; report in {} ({:.0} s)", report.findings_holding, report.findings, report.report.display(), report.wall_time);
    Ok(())
}
