//! Running a sweep: in parallel, appending each finished trial, resumable, interruptible.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::sync::Arc;
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use quadgait_model::RobotModel;
use rayon::prelude::*;

use super::config::{SweepConfig, TrialKey};
use super::results::{read_results, ResultsError, ResultsWriter, SweepHeader, SweepRow, RESULTS_FILE};
use quadgait_harness::{TrialError, TrialOutcome, TrialRun};

use super::config::SweepConfigError;

/// How to run a sweep.
#[derive(Clone, Debug)]
pub struct SweepOptions {
    /// Worker threads.
    pub jobs: usize,
    /// Continue the sweep already in the folder (run only its missing trials).
    pub resume: bool,
    /// Show a progress bar on stderr.
    pub progress: bool,
    /// Set to stop: running trials are abandoned, finished ones are already saved.
    pub stop: Arc<AtomicBool>,
}

impl Default for SweepOptions {
    fn default() -> Self {
        SweepOptions { jobs: 1, resume: false, progress: false, stop: Arc::new(AtomicBool::new(false)) }
    }
}

/// What a sweep run did.
#[derive(Clone, Debug, serde::Serialize)]
pub struct SweepReport {
    /// Trials in the sweep.
    pub total: usize,
    /// Trials already in the results file before this run.
    pub already_done: usize,
    /// Trials finished by this run.
    pub ran: usize,
    /// Trials (of all finished) that fell or ended in an error.
    pub failures: usize,
    /// True if the run was stopped before every trial finished.
    pub interrupted: bool,
    /// Wall time of this run (s).
    pub wall_time: f64,
    /// The results file.
    pub results: PathBuf,
}

/// Why a sweep could not run.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A bad configuration.
    #[error(transparent)]
    Config(#[from] SweepConfigError),
    /// The output folder cannot be used.
    #[error("{path}: {reason}")]
    Output {
        /// The folder.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The worker threads could not start.
    #[error("worker threads: {0}")]
    Threads(String),
    /// The results file cannot be used.
    #[error("{0}")]
    Results(#[from] ResultsError),
}

/// Runs one trial of a sweep (`key` from [`SweepConfig::trials`]), turning errors and panics into failed
/// rows; `None` if `stop` ended it. The row depends only on the configuration and the key, so trials can
/// run anywhere (other threads, other processes, other machines) and give the same rows.
pub fn run_sweep_trial(model: &RobotModel, config: &SweepConfig, key: &TrialKey, stop: &AtomicBool) -> Option<SweepRow> {
    sweep_row(key, || {
        let trial = config.trial(key.gait, key.speed, key.terrain, key.seed)?;
        TrialRun::new(model, trial)?.run_until_stopped(stop)
    })
}

/// The row of trial `key` run by `trial`: its outcome, or a failed row with the error or the panic.
fn sweep_row(key: &TrialKey, trial: impl FnOnce() -> Result<Option<TrialOutcome>, TrialError>) -> Option<SweepRow> {
    let started = Instant::now();
    let failed_row = |reason: String| SweepRow {
        key: key.clone(),
        success: false,
        fall_reason: Some(reason),
        mean_speed: 0.0,
        distance: 0.0,
        cot: quadgait_metrics::FAILED_COT,
        stb: quadgait_metrics::FAILED_STB,
        energy: 0.0,
        cot_electrical: Some(quadgait_metrics::FAILED_ELECTRICAL_COT),
        electrical_energy: Some(0.0),
        joint_speed_peak: None,
        velocity_rmse: None,
        stride_cot_median: None,
        strides: 0,
        sim_time: 0.0,
        wall_time: started.elapsed().as_secs_f64(),
        mpc_failures: 0,
        saturated_ticks: 0,
    };
    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(trial));
    match run {
        Ok(Ok(Some(o))) => Some(SweepRow {
            key: key.clone(),
            success: o.success,
            fall_reason: o.fall_reason,
            mean_speed: o.mean_speed,
            distance: o.distance,
            cot: o.cot,
            stb: o.stb,
            energy: o.energy,
            cot_electrical: Some(o.cot_electrical),
            electrical_energy: Some(o.motors.electrical_energy),
            joint_speed_peak: Some(std::array::from_fn(|k| (0..4).map(|leg| o.motors.joint_speed_peak.get(3 * leg + k).copied().unwrap_or(0.0)).fold(0.0, f64::max))),
            velocity_rmse: o.estimation.map(|e| e.velocity_rmse).filter(|v| v.is_finite()),
            stride_cot_median: o.stride_cot_median.is_finite().then_some(o.stride_cot_median),
            strides: o.strides,
            sim_time: o.sim_time,
            wall_time: o.wall_time,
            mpc_failures: o.mpc_failures,
            saturated_ticks: o.saturated_ticks,
        }),
        Ok(Ok(None)) => None,
        Ok(Err(e)) => Some(failed_row(format!("error: {e}"))),
        Err(panic) => {
            let message = panic.downcast_ref::<String>().cloned().or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string())).unwrap_or_else(|| "unknown".into());
            Some(failed_row(format!("panic: {message}")))
        }
    }
}

/// Runs the sweep of `config` into folder `out` (results in `out/results.jsonl`).
pub fn run_sweep(model: &RobotModel, config: &SweepConfig, out: &Path, options: &SweepOptions) -> Result<SweepReport, SweepError> {
    run_sweep_of(model, config, out, options, &|_| true)
}

/// Runs the trials of `config` that `wanted` accepts into folder `out`, as [`run_sweep`] runs them all:
/// the report counts only those, a trial already in the results file is not run again, and a results
/// file of the same configuration is resumed only with [`SweepOptions::resume`].
pub fn run_sweep_of(model: &RobotModel, config: &SweepConfig, out: &Path, options: &SweepOptions, wanted: &dyn Fn(&TrialKey) -> bool) -> Result<SweepReport, SweepError> {
    config.validate().map_err(|reason| SweepConfigError { file: "the sweep configuration".into(), reason })?;
    let started = Instant::now();
    std::fs::create_dir_all(out).map_err(|e| SweepError::Output { path: out.to_path_buf(), reason: format!("cannot create the folder: {e}") })?;
    let path = out.join(RESULTS_FILE);
    let header = SweepHeader::new(config);
    let (mut writer, done) = if path.exists() {
        if !options.resume {
            return Err(SweepError::Output { path: out.to_path_buf(), reason: format!("already holds a sweep ({RESULTS_FILE}); resume it or choose another folder") });
        }
        let existing = read_results(&path)?;
        if existing.header.config != *config {
            return Err(SweepError::Output { path: out.to_path_buf(), reason: "holds a sweep run with a different configuration; it cannot be resumed with this one".into() });
        }
        (ResultsWriter::append_to(&path, existing.valid_len)?, existing.rows)
    } else {
        (ResultsWriter::create(&path, &header)?, Vec::new())
    };
    let all: Vec<TrialKey> = config.trials().into_iter().filter(|k| wanted(k)).collect();
    let done: Vec<SweepRow> = done.into_iter().filter(|r| all.iter().any(|k| r.key.same(k))).collect();
    let pending: Vec<TrialKey> = all.iter().filter(|k| !done.iter().any(|r| r.key.same(k))).cloned().collect();
    let mut failures = done.iter().filter(|r| !r.success).count();

    let bar = ProgressBar::with_draw_target(Some(all.len() as u64), if options.progress { ProgressDrawTarget::stderr() } else { ProgressDrawTarget::hidden() });
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} trials, {msg}, {elapsed} elapsed, ETA {eta}")
            .expect("a valid template")
            .progress_chars("█▉ "),
    );
    bar.set_position(done.len() as u64);
    bar.set_message(format!("{failures} failed"));

    let pool = rayon::ThreadPoolBuilder::new().num_threads(options.jobs.max(1)).build().map_err(|e| SweepError::Threads(e.to_string()))?;
    let (sender, receiver) = mpsc::channel::<SweepRow>();
    let stop = &options.stop;
    let mut ran = 0;
    let mut write_error = None;
    std::thread::scope(|scope| {
        let pending = &pending;
        scope.spawn(move || {
            pool.install(|| {
                pending.par_iter().for_each_with(sender, |tx, key| {
                    if stop.load(Ordering::Relaxed) {
                        return;
                    }
                    if let Some(row) = run_sweep_trial(model, config, key, stop) {
                        let _ = tx.send(row);
                    }
                });
            });
        });
        for row in receiver {
            if let Err(e) = writer.append(&row) {
                // Keep draining so the workers end; report the first write failure.
                stop.store(true, Ordering::Relaxed);
                write_error.get_or_insert(e);
                continue;
            }
            ran += 1;
            failures += usize::from(!row.success);
            bar.inc(1);
            bar.set_message(format!("{failures} failed"));
        }
    });
    bar.finish_and_clear();
    if let Some(e) = write_error {
        return Err(e.into());
    }
    Ok(SweepReport {
        total: all.len(),
        already_done: done.len(),
        ran,
        failures,
        interrupted: done.len() + ran < all.len(),
        wall_time: started.elapsed().as_secs_f64(),
        results: path,
    })
}

/// Runs every trial of `config` on `jobs` threads and returns the rows in the order of
/// [`SweepConfig::trials`], without a results file; `None` if `stop` was set before all finished.
pub fn sweep_rows(model: &RobotModel, config: &SweepConfig, jobs: usize, stop: &AtomicBool) -> Result<Option<Vec<SweepRow>>, SweepError> {
    config.validate().map_err(|reason| SweepConfigError { file: "the sweep configuration".into(), reason })?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).build().map_err(|e| SweepError::Threads(e.to_string()))?;
    let keys = config.trials();
    let rows: Vec<Option<SweepRow>> = pool.install(|| keys.par_iter().map(|key| if stop.load(Ordering::Relaxed) { None } else { run_sweep_trial(model, config, key, stop) }).collect());
    Ok(rows.into_iter().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key() -> TrialKey {
        SweepConfig::quick().trials().remove(0)
    }

    #[test]
    fn a_panic_inside_a_trial_is_that_trials_failure_with_its_message() {
        let row = sweep_row(&key(), || panic!("index 13 out of range")).expect("a row");
        assert!(!row.success);
        assert_eq!(row.fall_reason.as_deref(), Some("panic: index 13 out of range"));
        assert_eq!((row.cot, row.stb), (quadgait_metrics::FAILED_COT, quadgait_metrics::FAILED_STB), "counted at the failure caps");
        let row = sweep_row(&key(), || Err(TrialError::Config(quadgait_harness::TrialConfigError { field: "speed", reason: "bad".into() }))).expect("a row");
        assert_eq!(row.fall_reason.as_deref(), Some("error: speed: bad"));
        assert!(sweep_row(&key(), || Ok(None)).is_none(), "a stopped trial has no row");
    }
}
