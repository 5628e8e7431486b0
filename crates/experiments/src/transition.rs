//! The gait-transition experiment (the paper's Fig. 5): a sequence of gaits at constant speed, each
//! held for a while, with the foot heights and the body's roll and pitch recorded through every
//! transition.

use quadgait_gait_core::GaitId;
use quadgait_harness::{forward_speed, TrialConfig, TrialRun};
use quadgait_model::{Ground, RobotModel, TerrainSpec};
use serde::Serialize;

use crate::error::ExperimentError;

/// A transition experiment.
#[derive(Clone, Debug)]
pub struct TransitionConfig {
    /// The gaits in order; the first is held from the start.
    pub sequence: Vec<GaitId>,
    /// Forward speed (m/s).
    pub speed: f64,
    /// Transition duration T_s (s). Default 0.5.
    pub ts: f64,
    /// How long each gait is held once reached (s). Default 3.
    pub hold: f64,
    /// The trial setup (terrain, seed, simulator and controller settings); its gait, speed and
    /// duration are set from the fields above.
    pub trial: TrialConfig,
}

impl TransitionConfig {
    /// The experiment of the paper's Fig. 5 for `sequence` at `speed` on flat ground.
    pub fn new(sequence: Vec<GaitId>, speed: f64) -> TransitionConfig {
        let first = sequence.first().copied().unwrap_or(GaitId::Trot);
        TransitionConfig { sequence, speed, ts: 0.5, hold: 3.0, trial: TrialConfig::new(first, speed, TerrainSpec::Flat) }
    }
}

/// One sample of the recording (every 5 ms).
#[derive(Clone, Debug, Serialize)]
pub struct TransitionSample {
    /// Time (s).
    pub t: f64,
    /// Height of each foot's lowest point above the ground, FR FL RR RL (m).
    pub foot_height: [f64; 4],
    /// Base roll (rad).
    pub roll: f64,
    /// Base pitch (rad), positive nose down.
    pub pitch: f64,
    /// The last gait reached.
    pub gait: &'static str,
    /// True during a transition.
    pub transition: bool,
    /// Forward speed along the ground (m/s).
    pub speed: f64,
}

/// One transition as it happened.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct TransitionInterval {
    /// Start (s).
    pub start: f64,
    /// End (s).
    pub end: f64,
    /// "trot→walk".
    pub action: String,
}

/// The outcome of a transition experiment (the recording is not serialised).
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct TransitionOutcome {
    /// The robot's actuators (the world the run comes from; absent from files before it existed).
    #[serde(default)]
    pub actuators: Option<quadgait_harness::Actuators>,
    /// Where the controller's state came from (absent from files before it existed: ground truth).
    #[serde(default)]
    pub state: Option<quadgait_harness::StateSource>,
    /// The settings the trial ran with (`None` in files written before they were recorded).
    #[serde(default)]
    pub settings: Option<quadgait_harness::StudySettings>,
    /// True if the robot reached every gait of the sequence without falling.
    pub success: bool,
    /// Why it fell, if it did.
    pub fall_reason: Option<String>,
    /// The gaits reached, in order.
    pub reached: Vec<String>,
    /// Every transition action with its interval.
    pub intervals: Vec<TransitionInterval>,
    /// Mean forward speed over the whole run after the ramp (m/s).
    pub mean_speed: f64,
    /// Simulated time (s).
    pub sim_time: f64,
    /// Wall time (s).
    pub wall_time: f64,
    /// The recording.
    #[serde(skip, default)]
    pub samples: Vec<TransitionSample>,
}

/// Samples are recorded every this many control ticks.
const SAMPLE_EVERY: u64 = 5;

/// Runs the experiment of `config` on `model`.
pub fn run_transition(model: &RobotModel, config: &TransitionConfig) -> Result<TransitionOutcome, ExperimentError> {
    run_transition_observed(model, config, &mut |_, _| {})
}

/// Runs the experiment, calling `observe(run, last)` after every tick (for a recording), with `last`
/// true on the final one.
pub fn run_transition_observed(model: &RobotModel, config: &TransitionConfig, observe: &mut dyn FnMut(&TrialRun, bool)) -> Result<TransitionOutcome, ExperimentError> {
    if config.sequence.is_empty() {
        return Err(ExperimentError::config("sequence", "give at least one gait".into()));
    }
    if !(config.ts.is_finite() && config.ts > 0.0) {
        return Err(ExperimentError::config("ts", format!("{} s is not a finite positive number", config.ts)));
    }
    if !(config.hold.is_finite() && config.hold > 0.0) {
        return Err(ExperimentError::config("hold", format!("{} s is not a finite positive number", config.hold)));
    }
    let mut trial = config.trial.clone();
    trial.gait = config.sequence[0];
    trial.start_gait = config.sequence[0];
    trial.speed = config.speed;
    trial.controller.transition_duration = config.ts;
    let started = std::time::Instant::now();
    let mut run = TrialRun::new(model, trial.clone())?;
    let ramp_end = trial.stand_time + config.speed / trial.controller.max_acceleration;
    let mut next = 1; // index of the next gait to request
    let mut hold_from = ramp_end; // the current gait is held from this time
    let mut samples = Vec::new();
    let mut intervals: Vec<TransitionInterval> = Vec::new();
    let mut reached = vec![config.sequence[0].name().to_string()];
    let mut open: Option<(f64, String)> = None;
    let (mut distance, mut moving_time) = (0.0, 0.0);
    let dt = trial.sim.dt;
    let mut ticks = 0u64;
    loop {
        let t = run.sim().state().time;
        let scheduler = run.controller().scheduler();
        let idle = scheduler.action().is_none();
        if idle && t >= hold_from + config.hold {
            if next == config.sequence.len() {
                break;
            }
            run.request_gait(config.sequence[next]);
            next += 1;
            hold_from = f64::INFINITY;
        }
        if !run.step()? {
            observe(&run, true);
            break;
        }
        ticks += 1;
        let scheduler = run.controller().scheduler();
        let t = run.sim().state().time;
        // Transition intervals and the gaits reached.
        match (scheduler.action(), &open) {
            (Some(a), None) => open = Some((t, a.to_string())),
            (Some(a), Some((_, label))) if *label != a.to_string() => {
                let (start, label) = open.take().expect("open interval");
                intervals.push(TransitionInterval { start, end: t, action: label });
                open = Some((t, a.to_string()));
            }
            (None, Some(_)) => {
                let (start, label) = open.take().expect("open interval");
                intervals.push(TransitionInterval { start, end: t, action: label });
                reached.push(scheduler.gait().name().to_string());
                if scheduler.gait() == config.sequence[next - 1] {
                    hold_from = t;
                }
            }
            _ => {}
        }
        if t > ramp_end {
            distance += forward_speed(run.sim()) * dt;
            moving_time += dt;
        }
        if ticks.is_multiple_of(SAMPLE_EVERY) {
            let s = run.sim().state();
            let (roll, pitch, _) = s.roll_pitch_yaw();
            let feet = run.sim().foot_positions();
            let terrain = run.sim().terrain();
            let foot_height = std::array::from_fn(|leg| terrain.foot_clearance(&feet[leg], model.legs[leg].foot_radius));
            samples.push(TransitionSample {
                t,
                foot_height,
                roll,
                pitch,
                gait: scheduler.gait().name(),
                transition: scheduler.action().is_some(),
                speed: forward_speed(run.sim()),
            });
        }
        // The loop ends at the top of the next pass exactly when this holds.
        let finished = next == config.sequence.len() && run.controller().scheduler().action().is_none() && t >= hold_from + config.hold;
        observe(&run, finished);
    }
    let fall_reason = run.fall().map(str::to_string);
    let all_reached = next == config.sequence.len() && run.controller().scheduler().gait() == *config.sequence.last().expect("non-empty");
    Ok(TransitionOutcome {
        actuators: Some(config.trial.sim.actuators.kind),
        state: Some(config.trial.state),
        settings: Some(quadgait_harness::StudySettings::of(&config.trial)),
        success: fall_reason.is_none() && all_reached,
        fall_reason,
        reached,
        intervals,
        mean_speed: if moving_time > 0.0 { distance / moving_time } else { 0.0 },
        sim_time: run.sim().state().time,
        wall_time: started.elapsed().as_secs_f64(),
        samples,
    })
}
