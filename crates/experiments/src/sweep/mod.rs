//! Sweeps (SPEC §6): every gait at every speed on every terrain, repeated, in parallel, each trial
//! deterministic from its own seed; results appended to a file trial by trial so that an interrupted
//! sweep keeps everything it finished and `--resume` runs only the rest.

mod config;
mod results;
mod runner;

pub use config::{crossing_terrain, terrain_class, terrain_crossing, terrain_incline, SweepConfig, SweepConfigError, TrialKey, CROSSING_REPEATED_FROM, CROSSING_REPETITIONS};
pub use results::{read_results, ResultsError, SweepHeader, SweepRow, RESULTS_FILE};
pub use runner::{run_sweep, run_sweep_of, run_sweep_trial, sweep_rows, SweepError, SweepOptions, SweepReport};
