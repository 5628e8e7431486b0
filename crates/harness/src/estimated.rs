//! The controller on estimated state: the simulated sensors' readings (with their latency and any
//! injected faults) through the state estimator, its estimate and its ground plane given to the
//! controller, and the estimate's errors against the simulator's truth.

use std::collections::VecDeque;
use std::fmt;
use std::str::FromStr;

use quadgait_control::{LocomotionController, Mode};
use quadgait_estimation::{force_trust, EstimatorInput, EstimatorStats, StartPose, StateEstimator};
use quadgait_model::{Ground, GroundPlane, RobotModel, RobotState, Terrain, LEG_COUNT};
use quadgait_sim_rapier::Simulator;
use serde::{Deserialize, Serialize};

use crate::error::TrialError;
use crate::robot_sensors::{SensorConfig, SensorReadings, SimulatedSensors};

/// Where the controller's state comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum StateSource {
    /// The state estimator on the simulated sensors, and its ground plane (what a Go2 knows).
    #[default]
    Estimated,
    /// The simulator's true state (with [`SensorNoise`](crate::SensorNoise) if set) and the true terrain.
    GroundTruth,
}

impl StateSource {
    /// Both, estimated first.
    pub const ALL: [StateSource; 2] = [StateSource::Estimated, StateSource::GroundTruth];

    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            StateSource::Estimated => "estimated",
            StateSource::GroundTruth => "ground-truth",
        }
    }
}

impl fmt::Display for StateSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for StateSource {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        StateSource::ALL.into_iter().find(|v| v.name() == s).ok_or_else(|| format!("unknown state source '{s}'; valid: estimated, ground-truth"))
    }
}

/// A lost run of IMU samples.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImuDropout {
    /// When the first sample is lost (s).
    pub time: f64,
    /// How many ticks get no IMU sample.
    pub samples: u32,
}

/// A one-sample spike in one encoder.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct EncoderSpike {
    /// When (s).
    pub time: f64,
    /// The joint (canonical index 0..12).
    pub joint: usize,
    /// The spike added to its angle (rad).
    pub size: f64,
}

/// A patch of low friction under one foot.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FootSlip {
    /// When it starts (s).
    pub time: f64,
    /// How long it lasts (s).
    pub duration: f64,
    /// The leg (0..4, FR FL RR RL).
    pub leg: usize,
    /// The friction coefficient under that foot meanwhile.
    pub friction: f64,
}

/// A contact that comes late: at one swing of one leg after `time`, the estimator is told the foot is
/// down (full trust) `lead` seconds before it touches.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LateContact {
    /// From when (s).
    pub time: f64,
    /// The leg (0..4).
    pub leg: usize,
    /// How early the trust comes (s).
    pub lead: f64,
}

/// Faults injected into a trial on estimated state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Faults {
    /// Lost IMU samples.
    pub imu_dropout: Option<ImuDropout>,
    /// An encoder spike.
    pub encoder_spike: Option<EncoderSpike>,
    /// A foot slip.
    pub foot_slip: Option<FootSlip>,
    /// A late contact.
    pub late_contact: Option<LateContact>,
}

impl Faults {
    /// Checks every fault; the error names the field.
    pub fn validate(&self, total_time: f64) -> Result<(), TrialError> {
        let in_trial = |field: &'static str, t: f64| {
            if t.is_finite() && (0.0..total_time).contains(&t) { Ok(()) } else { Err(TrialError::config(field, format!("{t} s is outside the trial [0, {total_time:.2}) s"))) }
        };
        if let Some(f) = self.imu_dropout {
            in_trial("faults.imu_dropout.time", f.time)?;
        }
        if let Some(f) = self.encoder_spike {
            in_trial("faults.encoder_spike.time", f.time)?;
            if f.joint >= quadgait_model::JOINT_COUNT || !f.size.is_finite() {
                return Err(TrialError::config("faults.encoder_spike", format!("joint {} / size {} rad is not a joint 0..12 and a finite angle", f.joint, f.size)));
            }
        }
        if let Some(f) = self.foot_slip {
            in_trial("faults.foot_slip.time", f.time)?;
            if f.leg >= LEG_COUNT || !(f.duration.is_finite() && f.duration > 0.0) || !(f.friction.is_finite() && f.friction >= 0.0) {
                return Err(TrialError::config("faults.foot_slip", format!("leg {} / duration {} s / μ {} is not a leg 0..4, a positive time and a non-negative μ", f.leg, f.duration, f.friction)));
            }
        }
        if let Some(f) = self.late_contact {
            in_trial("faults.late_contact.time", f.time)?;
            if f.leg >= LEG_COUNT || !(f.lead.is_finite() && f.lead > 0.0 && f.lead < 0.5) {
                return Err(TrialError::config("faults.late_contact", format!("leg {} / lead {} s is not a leg 0..4 and a lead in (0, 0.5) s", f.leg, f.lead)));
            }
        }
        Ok(())
    }
}

/// How far the estimate was from the truth in a trial.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EstimationErrors {
    /// RMS of the base velocity error over the evaluation window (m/s, 3-D).
    pub velocity_rmse: f64,
    /// Horizontal distance between the estimated and the true base position at the end (m).
    pub position_drift: f64,
    /// `position_drift` as a percentage of the distance the base travelled (NaN if it stood).
    pub position_drift_percent: f64,
    /// RMS of the error in the base height above the ground over the window (m).
    pub height_rmse: f64,
    /// RMS of the roll and pitch error over the window (deg).
    pub attitude_rmse: f64,
    /// RMS of the error of the ground's incline along the heading under the base over the window (deg).
    pub incline_rmse: f64,
    /// Largest velocity error over the window (m/s).
    pub velocity_max: f64,
    /// What the estimator counted (gated measurements, lost IMU samples).
    pub stats: EstimatorStats,
}

/// The estimated-state side of a trial.
#[derive(Clone, Debug)]
pub(crate) struct Estimation {
    sensors: SimulatedSensors,
    pub(crate) estimator: StateEstimator,
    history: VecDeque<SensorReadings>,
    delay: usize,
    faults: Faults,
    imu_lost_left: u32,
    spiked: bool,
    slipping: Option<bool>,
    late_active: Option<bool>,
    // Error accumulators over the window.
    n: f64,
    sum_v2: f64,
    sum_h2: f64,
    sum_att2: f64,
    sum_incl2: f64,
    v_max: f64,
    travelled: f64,
    last_true_xy: [f64; 2],
    drift: f64,
}

/// The true normal forces under the feet, for robots with foot sensors (zeros without: the contact
/// query is not free).
fn foot_forces(sim: &Simulator, sensors: &SimulatedSensors) -> [f64; LEG_COUNT] {
    if sensors.config().foot_forces { sim.foot_contacts().map(|c| c.normal_force) } else { [0.0; LEG_COUNT] }
}

impl Estimation {
    /// The sensors of `sensors` (noise from `seed`) and the estimator of `estimator` on `sim`'s robot
    /// as it stands now, the readings `delay` ticks old, with `faults` (all validated by the trial).
    pub(crate) fn new(model: &RobotModel, sensors: SensorConfig, estimator: quadgait_estimation::EstimatorConfig, faults: Faults, seed: u64, delay: usize, sim: &Simulator) -> Result<Estimation, TrialError> {
        let mut sensors = SimulatedSensors::new(sensors, seed, estimator.imu_offset());
        let truth = *sim.state();
        let first = sensors.read(&truth, &foot_forces(sim, &sensors), sim.config().gravity);
        let imu = first.imu.expect("the first sample is taken");
        let start = StartPose { position: truth.base_position, imu, joints: first.joints };
        let estimator = StateEstimator::new(model, estimator, &start).map_err(|e| TrialError::config("estimator", e.to_string()))?;
        let mut history = VecDeque::with_capacity(delay + 2);
        history.push_back(first);
        let p = truth.base_position;
        Ok(Estimation {
            sensors,
            estimator,
            history,
            delay,
            faults,
            imu_lost_left: 0,
            spiked: false,
            slipping: None,
            late_active: None,
            n: 0.0,
            sum_v2: 0.0,
            sum_h2: 0.0,
            sum_att2: 0.0,
            sum_incl2: 0.0,
            v_max: 0.0,
            travelled: 0.0,
            last_true_xy: [p.x, p.y],
            drift: 0.0,
        })
    }

    /// The foot slip's friction changes due at the simulator's time.
    pub(crate) fn apply_slip(&mut self, sim: &mut Simulator) -> Result<(), TrialError> {
        let Some(slip) = self.faults.foot_slip else { return Ok(()) };
        let t = sim.state().time;
        let on = t >= slip.time - 1e-9 && t < slip.time + slip.duration - 1e-9;
        if self.slipping != Some(on) {
            sim.set_foot_friction(slip.leg, on.then_some(slip.friction))?;
            self.slipping = Some(on);
        }
        Ok(())
    }

    /// The readings of this tick through the estimator: the state the controller is given.
    pub(crate) fn measure(&mut self, sim: &Simulator, controller: &LocomotionController, gravity: f64, dt: f64) -> Result<RobotState, TrialError> {
        let truth = *sim.state();
        let t = truth.time;
        let forces = foot_forces(sim, &self.sensors);
        let mut frame = self.sensors.read(&truth, &forces, gravity);
        if let Some(d) = self.faults.imu_dropout
            && t >= d.time - 1e-9
            && self.imu_lost_left == 0
            && d.samples > 0
        {
            self.imu_lost_left = d.samples;
            self.faults.imu_dropout = None;
        }
        if self.imu_lost_left > 0 {
            frame.imu = None;
            self.imu_lost_left -= 1;
        }
        if let Some(s) = self.faults.encoder_spike
            && !self.spiked
            && t >= s.time - 1e-9
        {
            frame.joints.q[s.joint] += s.size;
            self.spiked = true;
        }
        self.history.push_back(frame);
        while self.history.len() > self.delay + 1 {
            self.history.pop_front();
        }
        let frame = self.history[0];
        let trust = self.trust(&frame, controller, t);
        let input = EstimatorInput { dt, imu: frame.imu, joints: frame.joints, contact_trust: trust };
        self.estimator.update(&input).map_err(|e| TrialError::config("estimator", e.to_string()))?;
        Ok(self.estimator.robot_state(frame.time, &frame.joints))
    }

    fn trust(&mut self, frame: &SensorReadings, controller: &LocomotionController, t: f64) -> [f64; LEG_COUNT] {
        let c = self.sensors.config();
        let mut trust = match frame.foot_forces {
            Some(f) => f.map(|f| force_trust(f, c.contact_force_low, c.contact_force_high)),
            None => controller.schedule_contact_trust(),
        };
        if let Some(late) = self.faults.late_contact
            && t >= late.time
            && controller.mode() == Mode::Locomote
        {
            let leg = controller.scheduler().legs()[late.leg];
            let remaining = (1.0 - leg.progress) * leg.swing_duration;
            match (self.late_active, leg.contact.is_stance()) {
                (None, false) if remaining <= late.lead => self.late_active = Some(true),
                (Some(true), true) => self.late_active = Some(false),
                _ => {}
            }
            if self.late_active == Some(true) {
                trust[late.leg] = 1.0;
            }
        }
        trust
    }

    /// The ground plane the estimator has under the feet.
    pub(crate) fn ground(&self) -> &GroundPlane {
        &self.estimator.estimate().ground
    }

    /// Adds this tick's errors (the estimate against the truth before the step), counting the window's
    /// only when `in_window`.
    pub(crate) fn record(&mut self, truth: &RobotState, terrain: &Terrain, in_window: bool) {
        let e = self.estimator.estimate();
        let p = truth.base_position;
        self.travelled += (p.x - self.last_true_xy[0]).hypot(p.y - self.last_true_xy[1]);
        self.last_true_xy = [p.x, p.y];
        self.drift = (e.position.x - p.x).hypot(e.position.y - p.y);
        if !in_window {
            return;
        }
        let dv = (e.velocity - truth.base_linear_velocity).norm();
        self.v_max = self.v_max.max(dv);
        let h_true = p.z - terrain.height(p.x, p.y);
        let h_est = e.position.z - e.ground.height(e.position.x, e.position.y);
        let (roll, pitch, yaw) = truth.roll_pitch_yaw();
        let (er, ep, _) = e.orientation.euler_angles();
        let incline_true = (terrain.incline(p.x, p.y).tan() * yaw.cos()).atan();
        let incline_est = e.ground.incline_along(yaw);
        self.n += 1.0;
        self.sum_v2 += dv * dv;
        self.sum_h2 += (h_est - h_true).powi(2);
        self.sum_att2 += (er - roll).powi(2) + (ep - pitch).powi(2);
        self.sum_incl2 += (incline_est - incline_true).powi(2);
    }

    /// The errors so far.
    pub(crate) fn errors(&self) -> EstimationErrors {
        let rms = |s: f64| if self.n > 0.0 { (s / self.n).sqrt() } else { f64::NAN };
        EstimationErrors {
            velocity_rmse: rms(self.sum_v2),
            position_drift: self.drift,
            position_drift_percent: if self.travelled > 0.05 { 100.0 * self.drift / self.travelled } else { f64::NAN },
            height_rmse: rms(self.sum_h2),
            attitude_rmse: rms(self.sum_att2 / 2.0).to_degrees(),
            incline_rmse: rms(self.sum_incl2).to_degrees(),
            velocity_max: self.v_max,
            stats: *self.estimator.stats(),
        }
    }
}
