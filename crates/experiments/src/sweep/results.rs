//! The results file of a sweep: JSON Lines, a header line with the sweep's configuration, then one line
//! per finished trial, appended (and flushed) the moment the trial ends.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::config::{SweepConfig, TrialKey};
use crate::jsonl::{read_jsonl, JsonlError, JsonlWriter};

/// The results file's name inside a sweep folder.
pub const RESULTS_FILE: &str = "results.jsonl";
const FORMAT: &str = "quadgait-sweep";
const VERSION: u32 = 1;

/// The first line of a results file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepHeader {
    /// Always "quadgait-sweep".
    pub format: String,
    /// Format version.
    pub version: u32,
    /// The sweep's configuration.
    pub config: SweepConfig,
    /// The settings its trials ran with, resolved (absent in files written before they were recorded).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settings: Option<quadgait_harness::StudySettings>,
}

impl SweepHeader {
    /// The header of a sweep of `config`.
    pub fn new(config: &SweepConfig) -> SweepHeader {
        SweepHeader { format: FORMAT.into(), version: VERSION, config: config.clone(), settings: config.resolved_settings().ok() }
    }
}

/// One finished trial: its key, its outcome and its metrics.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepRow {
    /// Which trial.
    #[serde(flatten)]
    pub key: TrialKey,
    /// No fall.
    pub success: bool,
    /// Why it fell (or the error or panic that ended it).
    pub fall_reason: Option<String>,
    /// Mean forward speed over the window (m/s).
    pub mean_speed: f64,
    /// Distance along the ground over the window (m).
    pub distance: f64,
    /// CoT (1.25 if it fell).
    pub cot: f64,
    /// Mean STB (1.36 if it fell).
    pub stb: f64,
    /// Positive mechanical energy over the window (J).
    pub energy: f64,
    /// Electrical CoT (8 if it fell; absent from results written before it existed).
    #[serde(default)]
    pub cot_electrical: Option<f64>,
    /// Electrical energy over the window (J).
    #[serde(default)]
    pub electrical_energy: Option<f64>,
    /// Largest |q̇| of the hip, thigh and knee joints over the window, any leg (rad/s).
    #[serde(default)]
    pub joint_speed_peak: Option<[f64; 3]>,
    /// RMS error of the base velocity estimate over the window (m/s; trials on estimated state).
    #[serde(default)]
    pub velocity_rmse: Option<f64>,
    /// Median CoT of the window's strides.
    pub stride_cot_median: Option<f64>,
    /// Complete strides in the window.
    pub strides: usize,
    /// Simulated time (s).
    pub sim_time: f64,
    /// Wall time (s).
    pub wall_time: f64,
    /// MPC solves that failed.
    pub mpc_failures: u64,
    /// Ticks with a torque at its limit.
    pub saturated_ticks: u64,
}

/// A results file that cannot be used.
pub type ResultsError = JsonlError;

/// What a results file holds.
#[derive(Clone, Debug)]
pub struct ResultsFile {
    /// The header.
    pub header: SweepHeader,
    /// The finished trials.
    pub rows: Vec<SweepRow>,
    /// Bytes of complete lines: a last line cut short (an interrupted write) lies beyond this.
    pub valid_len: u64,
}

/// Reads a results file. A last line without its newline (a write cut short by a kill) is ignored;
/// a damaged line anywhere else is an error naming it.
pub fn read_results(path: &Path) -> Result<ResultsFile, ResultsError> {
    let file = read_jsonl::<SweepHeader, SweepRow>(path, "quadgait sweep results file", |h| {
        if h.format != FORMAT {
            Err(format!("format '{}'", h.format))
        } else if h.version != VERSION {
            Err(format!("version {} (this quadgait reads {VERSION})", h.version))
        } else {
            Ok(())
        }
    })?;
    Ok(ResultsFile { header: file.header, rows: file.records, valid_len: file.valid_len })
}

/// Appends rows to a results file.
pub(crate) type ResultsWriter = JsonlWriter;
