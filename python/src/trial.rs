//! One trial: its summary and its time series as numpy arrays, optionally recorded to MCAP.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use quadgait_harness::{SensorNoise, TimeseriesCollector, TrialConfig, TrialRun, TrialTimeseries};
use quadgait_model::{RobotModel, TerrainSpec};
use quadgait_record::{Recorder, RecorderOptions};

use crate::arrays::{column, rows};
use crate::errors::{file_error, trial_error, value_error};
use crate::gaits::parse_gait;
use crate::interrupt::interruptible;

/// The series as a dict of numpy arrays.
fn timeseries_dict<'py>(py: Python<'py>, ts: &TrialTimeseries) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time", column(py, &ts.time))?;
    d.set_item("base_position", rows(py, &ts.base_position))?;
    d.set_item("base_orientation", rows(py, &ts.base_orientation))?;
    d.set_item("base_linear_velocity", rows(py, &ts.base_linear_velocity))?;
    d.set_item("base_angular_velocity", rows(py, &ts.base_angular_velocity))?;
    d.set_item("rpy", rows(py, &ts.rpy))?;
    d.set_item("forward_speed", column(py, &ts.forward_speed))?;
    d.set_item("q", rows(py, &ts.q))?;
    d.set_item("qd", rows(py, &ts.qd))?;
    d.set_item("tau", rows(py, &ts.tau))?;
    d.set_item("foot_height", rows(py, &ts.foot_height))?;
    d.set_item("contact", rows(py, &ts.contact))?;
    d.set_item("scheduled_stance", rows(py, &ts.scheduled_stance))?;
    d.set_item("foot_force", rows(py, &ts.foot_force))?;
    d.set_item("gait_id", column(py, &ts.gait_id))?;
    d.set_item("transition", column(py, &ts.transition))?;
    d.set_item("stb", column(py, &ts.stb))?;
    Ok(d)
}

/// Runs one trial and returns `(summary_json, timeseries)`; see `quadgait.run_trial`.
#[pyfunction]
#[pyo3(signature = (gait="trot", speed=1.0, terrain="flat", duration=10.0, seed=0, record=None, noise=false, sample_hz=None, actuators="go2", state="estimated", config=None, sections_json=None))]
#[allow(clippy::too_many_arguments)]
pub fn run_trial<'py>(
    py: Python<'py>,
    gait: &str,
    speed: f64,
    terrain: &str,
    duration: f64,
    seed: u64,
    record: Option<PathBuf>,
    noise: bool,
    sample_hz: Option<f64>,
    actuators: &str,
    state: &str,
    config: Option<PathBuf>,
    sections_json: Option<&str>,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    let state: quadgait_harness::StateSource = state.parse().map_err(|e| value_error(format!("state: {e}")))?;
    let actuators: quadgait_harness::Actuators = actuators.parse().map_err(|e| value_error(format!("actuators: {e}")))?;
    let gait = parse_gait("gait", gait)?;
    let terrain: TerrainSpec = terrain.parse().map_err(|e| value_error(format!("terrain: {e}")))?;
    let settings_file = config;
    let mut config = TrialConfig::new(gait, speed, terrain).with_actuators(actuators).with_state(state);
    config.duration = duration;
    config.seed = seed;
    let settings = crate::settings::settings(settings_file, sections_json)?;
    settings.apply_to_trial(&mut config).map_err(|e| value_error(e.to_string()))?;
    let resolved = quadgait_harness::StudySettings::of(&config);
    if noise && state == quadgait_harness::StateSource::Estimated {
        return Err(value_error("noise: adds noise to the true state, so it needs state=\"ground-truth\" (on estimated state the simulated sensors have their own noise)"));
    }
    if noise {
        config.noise = SensorNoise::TYPICAL;
    }
    let dt = config.sim.dt;
    let every = match sample_hz {
        None => 1,
        Some(r) if r.is_finite() && r > 0.0 && r <= 1.0 / dt + 1e-9 => ((1.0 / (r * dt)).round() as u64).max(1),
        Some(r) => return Err(value_error(format!("sample_hz: {r} Hz is outside (0, {}] (the control loop's frequency)", 1.0 / dt))),
    };
    let model = RobotModel::go2();
    let mut recorder = match &record {
        Some(path) => Some(Recorder::to_file(path, &model, RecorderOptions::default()).map_err(|e| {
            if path.exists() { file_error(format!("record: {e}"), std::io::ErrorKind::AlreadyExists) } else { value_error(format!("record: {e}")) }
        })?),
        None => None,
    };
    let run = TrialRun::new(&model, config).map_err(|e| trial_error(&e))?;
    let (result, signal) = interruptible(py, |stop| {
        let mut collector = TimeseriesCollector::new(every);
        let result = run.run_observed(stop, &mut |r, last| {
            collector.tick(r, last);
            if let Some(rec) = recorder.as_mut() {
                rec.tick(r, last);
            }
        });
        result.map(|(outcome, _)| (outcome, collector.finish()))
    })?;
    let (outcome, series) = result.map_err(|e| trial_error(&e))?;
    // The summary with the settings the trial ran with: returned, and the recording's last message.
    let mut summary = serde_json::to_value(&outcome).expect("an outcome serialises");
    summary["settings"] = serde_json::to_value(&resolved).expect("settings serialise");
    if let Some(rec) = recorder {
        // Also when interrupted: the recording ends where the run stopped, complete and readable.
        rec.finish(outcome.sim_time, &summary).map_err(|e| file_error(format!("record: {e}"), std::io::ErrorKind::Other))?;
    }
    if let Some(signal) = signal {
        return Err(signal);
    }
    Ok((summary.to_string(), timeseries_dict(py, &series)?))
}
