//! Why a study could not run (as opposed to a robot that fell or a run that failed, which are results).

use std::path::PathBuf;

use quadgait_gait_core::TerrainClass;
use quadgait_harness::TrialError;

use crate::jsonl::JsonlError;

/// Why a study (a transition experiment, a strategy run, the acceptance matrix, a push search) could
/// not run.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// A setting of the study is invalid: the field (as the study's configuration names it) and why.
    #[error("{field}: {reason}")]
    Config {
        /// The field.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// An input file (a course file) is unreadable or malformed: the file, and where and why.
    #[error("{file}: {reason}")]
    File {
        /// The file.
        file: String,
        /// Where (line, field) and why.
        reason: String,
    },
    /// A trial of the study could not run.
    #[error(transparent)]
    Trial(#[from] TrialError),
    /// The velocity-gait map has no answer for a lookup.
    #[error("the velocity-gait map has no gait for {terrain} ground at c = {c} (speed {speed} m/s): {reason}")]
    MapLookup {
        /// The terrain class looked up.
        terrain: TerrainClass,
        /// The stability weight looked up.
        c: f64,
        /// The speed looked up (m/s).
        speed: f64,
        /// What the map said.
        reason: String,
    },
    /// A journal or results file cannot be read or written.
    #[error(transparent)]
    Journal(#[from] JsonlError),
    /// An output file cannot be written.
    #[error("{path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
    /// The worker threads could not start.
    #[error("worker threads: {0}")]
    Threads(String),
    /// Stopped by a signal; what finished is kept where the study keeps it.
    #[error("interrupted")]
    Interrupted,
}

impl ExperimentError {
    /// A config error for `field`.
    pub(crate) fn config(field: &'static str, reason: String) -> ExperimentError {
        ExperimentError::Config { field, reason }
    }
}
