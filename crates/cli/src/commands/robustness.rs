//! `quadgait push`: how hard a shove the gait recovers from.

use clap::{Args, ValueEnum};
use quadgait_gait_core::GaitId;
use quadgait_model::{RobotModel, TerrainSpec};
use quadgait_experiments::robustness::{largest_recovered_push, PushDirection, PushTrial};

use super::introspect::parse_gait;
use crate::errors::experiment_error;
use super::print_json;
use crate::CliError;

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Direction {
    Lateral,
    Forward,
    Backward,
}

#[derive(Args, Debug)]
pub struct PushArgs {
    /// The gait.
    #[arg(long, value_parser = parse_gait, default_value = "trot")]
    gait: GaitId,
    /// Commanded forward speed (m/s).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    speed: f64,
    /// Terrain spec.
    #[arg(long, default_value = "flat")]
    terrain: TerrainSpec,
    /// Direction of the push.
    #[arg(long, value_enum, default_value = "lateral")]
    direction: Direction,
    /// One push of this impulse (N·s) instead of the search for the largest recovered.
    #[arg(long, allow_negative_numbers = true)]
    impulse: Option<f64>,
    /// Upper end of the search (N·s).
    #[arg(long, default_value_t = 40.0, allow_negative_numbers = true)]
    max: f64,
    /// Resolution of the search (N·s).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    tolerance: f64,
    /// Seed.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// A settings document (TOML): its [controller], [estimator], [plant] and [sensors] laid over the
    /// trial's defaults (docs/settings.md).
    #[arg(long, value_name = "FILE")]
    config: Option<std::path::PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

pub fn push(args: &PushArgs) -> Result<(), CliError> {
    let mut trial = PushTrial::new(args.gait, args.speed, args.terrain);
    trial.seed = args.seed;
    trial.settings = super::load_settings(args.config.as_deref(), "quadgait push", &quadgait_harness::Settings::STUDY)?;
    trial.settings.study(quadgait_harness::Actuators::Go2, quadgait_harness::StateSource::Estimated).map_err(super::settings_error)?;
    trial.direction = match args.direction {
        Direction::Lateral => PushDirection::Lateral,
        Direction::Forward => PushDirection::Forward,
        Direction::Backward => PushDirection::Backward,
    };
    let model = RobotModel::go2();
    if let Some(impulse) = args.impulse {
        let outcome = trial.run(&model, impulse).map_err(experiment_error)?;
        if args.json {
            return print_json(&outcome);
        }
        match &outcome.fall_reason {
            None => outln!("recovered from {impulse} N·s ({:?}): mean speed {:.3} m/s", trial.direction, outcome.mean_speed),
            Some(reason) => outln!("fell after {impulse} N·s ({:?}): {reason}", trial.direction),
        }
        return Ok(());
    }
    let search = largest_recovered_push(&model, &trial, args.max, args.tolerance).map_err(experiment_error)?;
    if args.json {
        return print_json(&search);
    }
    let mass = model.total_mass();
    outln!(
        "{} at {} m/s on {}, {:?} push 1 s into the steady gait: recovers from {:.1} N·s (Δv {:.2} m/s){}",
        args.gait,
        args.speed,
        args.terrain,
        trial.direction,
        search.largest_recovered,
        search.largest_recovered / mass,
        search.smallest_failed.map(|f| format!(", falls after {f:.1} N·s")).unwrap_or_else(|| format!(" (the search's maximum, {} N·s)", args.max)),
    );
    Ok(())
}
