//! The errors of the crates below, as the CLI reports them: a setting's field becomes the flag that
//! sets it, bad input exits with status 2, a failed run with 1, an interruption with 130.

use quadgait_experiments::ExperimentError;
use quadgait_harness::TrialError;

use crate::CliError;

/// The flag that sets a configuration field of a trial or study (`push.time` → `--push-at`).
pub fn flag_of(field: &str) -> String {
    let flag = match field {
        "push.time" => "push-at",
        "push.impulse" => "impulse",
        "sensor_delay" => "sensor-delay",
        "actuators.command_delay" => "command-delay",
        "sequence" | "ts" | "hold" | "speed" | "duration" | "course" | "impulse" | "max" | "tolerance" | "gait" | "seed" => field,
        other => return format!("setting {other}"),
    };
    format!("--{flag}")
}

/// A trial error: a bad setting names its flag.
pub fn trial_error(e: TrialError) -> CliError {
    match e {
        TrialError::Config(c) => CliError::Input(format!("{}: {}", flag_of(c.field), c.reason)),
        TrialError::Sim(quadgait_sim_rapier::SimError::Config { field, reason }) => CliError::Input(format!("{}: {reason}", flag_of(field))),
        other => CliError::Run(other.to_string()),
    }
}

/// A study's error: a bad setting names its flag, an interruption keeps what finished.
pub fn experiment_error(e: ExperimentError) -> CliError {
    match e {
        ExperimentError::Config { field, reason } => CliError::Input(format!("{}: {reason}", flag_of(field))),
        ExperimentError::Trial(t) => trial_error(t),
        ExperimentError::Interrupted => CliError::Interrupted("interrupted: finished runs are kept; run the same command again to resume".into()),
        ExperimentError::MapLookup { .. } => CliError::Input(format!("--map: {e}")),
        ExperimentError::Journal(_) | ExperimentError::Io { .. } | ExperimentError::File { .. } => CliError::Input(e.to_string()),
        ExperimentError::Threads(reason) => CliError::Input(format!("--jobs: {reason}")),
    }
}
