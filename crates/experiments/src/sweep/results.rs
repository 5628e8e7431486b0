//! The results file of a sweep: JSON Lines, a header line with the sweep's configuration, then one line
//! per finished trial, appended (and flushed) the moment the trial ends.

use std::fs::{File, OpenOptions};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::config::{SweepConfig, TrialKey};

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
}

impl SweepHeader {
    /// The header of a sweep of `config`.
    pub fn new(config: &SweepConfig) -> SweepHeader {
        SweepHeader { format: FORMAT.into(), version: VERSION, config: config.clone() }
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
#[derive(Debug, thiserror::Error)]
pub enum ResultsError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not a quadgait sweep's results.
    #[error("{path}: not a quadgait sweep results file ({reason})")]
    Foreign {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
    /// A line in the middle of the file is damaged.
    #[error("{path}: line {line} is corrupted ({reason})")]
    Corrupted {
        /// The file.
        path: String,
        /// 1-based line number.
        line: usize,
        /// Why.
        reason: String,
    },
}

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
    let name = path.display().to_string();
    let io = |source| ResultsError::Io { path: name.clone(), source };
    let file = File::open(path).map_err(io)?;
    let mut reader = BufReader::new(file);
    let mut header: Option<SweepHeader> = None;
    let mut rows = Vec::new();
    let mut valid_len = 0u64;
    let mut line = String::new();
    let mut number = 0;
    loop {
        line.clear();
        let n = reader.read_line(&mut line).map_err(io)?;
        if n == 0 {
            break;
        }
        number += 1;
        if !line.ends_with('\n') {
            break; // an interrupted last write
        }
        let text = line.trim_end();
        match &header {
            None => {
                let h: SweepHeader = serde_json::from_str(text)
                    .map_err(|e| ResultsError::Foreign { path: name.clone(), reason: format!("first line: {e}") })?;
                if h.format != FORMAT {
                    return Err(ResultsError::Foreign { path: name.clone(), reason: format!("format '{}'", h.format) });
                }
                if h.version != VERSION {
                    return Err(ResultsError::Foreign { path: name.clone(), reason: format!("version {} (this quadgait reads {VERSION})", h.version) });
                }
                header = Some(h);
            }
            Some(_) => {
                let row: SweepRow = serde_json::from_str(text)
                    .map_err(|e| ResultsError::Corrupted { path: name.clone(), line: number, reason: e.to_string() })?;
                rows.push(row);
            }
        }
        valid_len += n as u64;
    }
    let header = header.ok_or_else(|| ResultsError::Foreign { path: name.clone(), reason: "the file is empty".into() })?;
    Ok(ResultsFile { header, rows, valid_len })
}

/// Appends rows to a results file.
pub(crate) struct ResultsWriter {
    file: File,
    path: PathBuf,
}

impl ResultsWriter {
    /// Creates a new results file with `header`; refuses to overwrite one.
    pub fn create(path: &Path, header: &SweepHeader) -> Result<ResultsWriter, ResultsError> {
        let name = path.display().to_string();
        let mut file = OpenOptions::new().write(true).create_new(true).open(path).map_err(|source| ResultsError::Io { path: name, source })?;
        let mut text = serde_json::to_string(header).expect("a header serialises");
        text.push('\n');
        file.write_all(text.as_bytes()).map_err(|source| ResultsError::Io { path: path.display().to_string(), source })?;
        Ok(ResultsWriter { file, path: path.to_path_buf() })
    }

    /// Opens an existing file for appending after its last complete line.
    pub fn append_to(path: &Path, valid_len: u64) -> Result<ResultsWriter, ResultsError> {
        let io = |source| ResultsError::Io { path: path.display().to_string(), source };
        let file = OpenOptions::new().write(true).open(path).map_err(io)?;
        file.set_len(valid_len).map_err(io)?;
        drop(file);
        let file = OpenOptions::new().append(true).open(path).map_err(io)?;
        Ok(ResultsWriter { file, path: path.to_path_buf() })
    }

    /// Appends one row as a single write, then flushes it to the OS.
    pub fn append(&mut self, row: &SweepRow) -> Result<(), ResultsError> {
        let mut text = serde_json::to_string(row).expect("a row serialises");
        text.push('\n');
        let io = |source| ResultsError::Io { path: self.path.display().to_string(), source };
        self.file.write_all(text.as_bytes()).map_err(io)?;
        self.file.flush().map_err(io)
    }
}
