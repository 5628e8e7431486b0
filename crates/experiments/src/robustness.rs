//! Robustness of the locomotion: recovering from pushes, crossing a change of friction.

use quadgait_gait_core::GaitId;
use quadgait_harness::{run_trial, Push, TrialConfig, TrialOutcome};
use quadgait_model::{RobotModel, TerrainSpec};
use serde::Serialize;

use crate::error::ExperimentError;

/// Which way a push shoves the robot (it heads +x).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum PushDirection {
    /// Sideways, toward +y (the robot's left).
    Lateral,
    /// Forward, along +x.
    Forward,
    /// Backward, along −x.
    Backward,
}

impl PushDirection {
    /// The unit vector of the direction (world frame).
    pub fn unit(self) -> [f64; 3] {
        match self {
            PushDirection::Lateral => [0.0, 1.0, 0.0],
            PushDirection::Forward => [1.0, 0.0, 0.0],
            PushDirection::Backward => [-1.0, 0.0, 0.0],
        }
    }
}

/// A trial pushed once.
#[derive(Clone, Debug)]
pub struct PushTrial {
    /// The gait.
    pub gait: GaitId,
    /// Commanded speed (m/s).
    pub speed: f64,
    /// The terrain.
    pub terrain: TerrainSpec,
    /// Direction of the push.
    pub direction: PushDirection,
    /// Seconds after the evaluation window opens (steady gait) when the push comes. Default 1.
    pub after: f64,
    /// Seconds of walking after the push for the robot to recover. Default 3.
    pub recovery: f64,
    /// Seed.
    pub seed: u64,
    /// The settings document laid over the trial's defaults.
    pub settings: quadgait_harness::Settings,
}

impl PushTrial {
    /// A push trial with the defaults: lateral, 1 s into the steady gait, 3 s to recover, seed 0.
    pub fn new(gait: GaitId, speed: f64, terrain: TerrainSpec) -> PushTrial {
        PushTrial { gait, speed, terrain, direction: PushDirection::Lateral, after: 1.0, recovery: 3.0, seed: 0, settings: quadgait_harness::Settings::default() }
    }

    /// The trial's configuration for a push of `impulse` N·s; an error if the settings document
    /// cannot be laid over it.
    pub fn config(&self, impulse: f64) -> Result<TrialConfig, ExperimentError> {
        let mut config = TrialConfig::new(self.gait, self.speed, self.terrain);
        self.settings.apply_to_trial(&mut config).map_err(|e| ExperimentError::Trial(e.into()))?;
        config.seed = self.seed;
        config.duration = self.after + self.recovery;
        let time = config.window_start() + self.after;
        config.push = Some(Push { time, impulse: self.direction.unit().map(|u| u * impulse) });
        Ok(config)
    }

    /// Runs the trial with a push of `impulse` N·s.
    pub fn run(&self, model: &RobotModel, impulse: f64) -> Result<TrialOutcome, ExperimentError> {
        if !(impulse.is_finite() && impulse >= 0.0) {
            return Err(ExperimentError::config("impulse", format!("{impulse} N·s is not a non-negative number")));
        }
        Ok(run_trial(model, self.config(impulse)?)?)
    }
}

/// What a search for the largest recovered push found.
#[derive(Clone, Debug, Serialize)]
pub struct PushSearch {
    /// The largest impulse (N·s) the robot recovered from.
    pub largest_recovered: f64,
    /// The smallest impulse it fell after (the search's upper bracket), if it fell at all below the cap.
    pub smallest_failed: Option<f64>,
    /// Every impulse tried, with whether the robot recovered, in order.
    pub tried: Vec<(f64, bool)>,
}

/// Bisects the push impulse between 0 and `max` N·s down to `tolerance` for the largest the robot
/// recovers from (recovery is not strictly monotone in the impulse; this finds one edge).
pub fn largest_recovered_push(model: &RobotModel, trial: &PushTrial, max: f64, tolerance: f64) -> Result<PushSearch, ExperimentError> {
    if !(max.is_finite() && max > 0.0) {
        return Err(ExperimentError::config("max", format!("{max} N·s is not a finite positive number")));
    }
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(ExperimentError::config("tolerance", format!("{tolerance} N·s is not a finite positive number")));
    }
    let mut tried = Vec::new();
    let mut recovers = |impulse: f64| -> Result<bool, ExperimentError> {
        let ok = trial.run(model, impulse)?.success;
        tried.push((impulse, ok));
        Ok(ok)
    };
    if !recovers(0.0)? {
        return Err(ExperimentError::config("gait", format!("{} at {} m/s on {} falls without a push", trial.gait, trial.speed, trial.terrain)));
    }
    if recovers(max)? {
        return Ok(PushSearch { largest_recovered: max, smallest_failed: None, tried });
    }
    let (mut low, mut high) = (0.0, max);
    while high - low > tolerance {
        let mid = 0.5 * (low + high);
        if recovers(mid)? {
            low = mid;
        } else {
            high = mid;
        }
    }
    Ok(PushSearch { largest_recovered: low, smallest_failed: Some(high), tried })
}
