//! The state estimator's update, timed on the readings of a trotting robot.

use std::time::Instant;

use quadgait_estimation::{EstimatorConfig, EstimatorInput, StartPose, StateEstimator};
use quadgait_gait_core::GaitId;
use quadgait_harness::{SensorConfig, SimulatedSensors, StateSource, TrialConfig, TrialRun};
use quadgait_model::RobotModel;
use serde::Serialize;

use crate::BenchError;

/// Per-update times of the estimator (µs) over a trot's readings.
#[derive(Clone, Debug, Serialize)]
pub struct EstimatorBench {
    /// Updates timed.
    pub updates: usize,
    /// Median update time (µs).
    pub median_us: f64,
    /// 99th-percentile update time (µs).
    pub p99_us: f64,
    /// Slowest update (µs).
    pub max_us: f64,
}

/// Times `updates` estimator updates on the simulated sensors of a 1 m/s trot (on ground-truth state,
/// so that the trot is the same whatever the estimator does; the schedule's contact trust as in a
/// trial). Each update is timed alone.
pub fn bench_estimator(model: &RobotModel, updates: usize) -> Result<EstimatorBench, BenchError> {
    let mut config = TrialConfig::new(GaitId::Trot, 1.0, quadgait_model::TerrainSpec::Flat).with_state(StateSource::GroundTruth);
    config.duration = 1.0 + updates as f64 * config.sim.dt;
    let estimator_config = EstimatorConfig::default();
    let mut run = TrialRun::new(model, config.clone())?;
    let mut sensors = SimulatedSensors::new(SensorConfig::default(), 0, estimator_config.imu_offset());
    let forces = |run: &TrialRun| run.sim().foot_contacts().map(|c| c.normal_force);
    let first = sensors.read(run.sim().state(), &forces(&run), config.sim.gravity);
    let imu = first.imu.expect("a first IMU sample");
    let start = StartPose { position: run.sim().state().base_position, imu, joints: first.joints };
    let mut estimator = StateEstimator::new(model, estimator_config, &start).map_err(|e| BenchError::Fell(e.to_string()))?;
    let mut times = Vec::with_capacity(updates);
    while times.len() < updates {
        if !run.step()? {
            return Err(BenchError::Fell(run.fall().unwrap_or("fell").to_string()));
        }
        let frame = sensors.read(run.sim().state(), &forces(&run), config.sim.gravity);
        let trust = run.controller().schedule_contact_trust();
        let input = EstimatorInput { dt: config.sim.dt, imu: frame.imu, joints: frame.joints, contact_trust: trust };
        let t0 = Instant::now();
        std::hint::black_box(estimator.update(&input).map_err(|e| BenchError::Fell(e.to_string()))?);
        times.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    times.sort_by(f64::total_cmp);
    let at = |q: f64| times[((times.len() - 1) as f64 * q).round() as usize];
    Ok(EstimatorBench { updates: times.len(), median_us: at(0.5), p99_us: at(0.99), max_us: times[times.len() - 1] })
}
