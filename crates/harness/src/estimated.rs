//! The controller on estimated state: where its state comes from, the faults a trial injects into the
//! sensors ([`Faults`]: their latency, lost IMU samples, an encoder spike) and into the runtime's
//! contact detector (a late contact), and the referee's account of the estimate against the
//! simulator's truth.

use std::collections::VecDeque;
use std::fmt;
use std::str::FromStr;

use quadgait_control::{LocomotionController, Mode};
use quadgait_estimation::{EstimatorStats, StateEstimator};
use quadgait_model::{Ground, MotorCommand, RobotState, Terrain, JOINT_COUNT, LEG_COUNT};
use quadgait_runtime::SensorFrame;
use quadgait_sim_rapier::SimError;
use serde::{Deserialize, Serialize};

use crate::error::TrialError;
use crate::plant::Plant;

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

/// A plant whose sensor frames come `delay` reads late and carry the sensor faults of [`Faults`]: lost
/// IMU samples and an encoder spike (the foot slip and the late contact are not the sensors': the
/// trial applies them to the simulator and to the runtime's contact detector).
pub(crate) struct FaultySensors<P: Plant> {
    inner: P,
    faults: Faults,
    history: VecDeque<SensorFrame>,
    delay: usize,
    imu_lost_left: u32,
    spiked: bool,
}

impl<P: Plant> FaultySensors<P> {
    /// `inner`'s sensors `delay` reads late, with `faults`.
    pub(crate) fn new(inner: P, faults: Faults, delay: usize) -> FaultySensors<P> {
        FaultySensors { inner, faults, history: VecDeque::with_capacity(delay + 2), delay, imu_lost_left: 0, spiked: false }
    }

    /// The plant behind the sensors.
    pub(crate) fn inner(&self) -> &P {
        &self.inner
    }

    /// The plant behind the sensors.
    pub(crate) fn inner_mut(&mut self) -> &mut P {
        &mut self.inner
    }
}

impl<P: Plant> Plant for FaultySensors<P> {
    fn read(&mut self) -> SensorFrame {
        let t = self.inner.truth().time;
        let mut frame = self.inner.read();
        if let Some(d) = self.faults.imu_dropout
            && t >= d.time - 1e-9
            && self.imu_lost_left == 0
            && d.samples > 0
        {
            self.imu_lost_left = d.samples;
            self.faults.imu_dropout = None;
        }
        if self.imu_lost_left > 0 {
            frame.imu_lost = true;
            self.imu_lost_left -= 1;
        }
        if let Some(s) = self.faults.encoder_spike
            && !self.spiked
            && t >= s.time - 1e-9
        {
            frame.q[s.joint] += s.size;
            self.spiked = true;
        }
        if self.delay == 0 {
            return frame;
        }
        self.history.push_back(frame);
        while self.history.len() > self.delay + 1 {
            self.history.pop_front();
        }
        self.history[0]
    }

    fn actuate(&mut self, commands: &[MotorCommand; JOINT_COUNT]) {
        self.inner.actuate(commands);
    }

    fn step(&mut self) -> Result<(), SimError> {
        self.inner.step()
    }

    fn dt(&self) -> f64 {
        self.inner.dt()
    }

    fn truth(&self) -> &RobotState {
        self.inner.truth()
    }
}

/// The late contact of [`Faults::late_contact`]: the contact detector's trust in one leg's contact
/// put at 1 from `lead` seconds before that foot lands, at one swing after the fault's time.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LateContactFault {
    fault: Option<LateContact>,
    active: Option<bool>,
}

impl LateContactFault {
    pub(crate) fn new(fault: Option<LateContact>) -> LateContactFault {
        LateContactFault { fault, active: None }
    }

    /// The trust to put in place of the detector's at time `t`, given the controller's schedule.
    pub(crate) fn trust_override(&mut self, controller: &LocomotionController, t: f64) -> [Option<f64>; LEG_COUNT] {
        let mut out = [None; LEG_COUNT];
        let Some(late) = self.fault else { return out };
        if t >= late.time && controller.mode() == Mode::Locomote {
            let leg = controller.scheduler().legs()[late.leg];
            let remaining = (1.0 - leg.progress) * leg.swing_duration;
            match (self.active, leg.contact.is_stance()) {
                (None, false) if remaining <= late.lead => self.active = Some(true),
                (Some(true), true) => self.active = Some(false),
                _ => {}
            }
            if self.active == Some(true) {
                out[late.leg] = Some(1.0);
            }
        }
        out
    }
}

/// The referee's account of the estimate against the simulator's truth. The estimator starts where
/// the robot stands, at its own origin in x and y: positions are compared from there.
#[derive(Clone, Debug, Default)]
pub(crate) struct EstimationReferee {
    /// The truth's x, y less the estimate's at the first record.
    offset: Option<[f64; 2]>,
    n: f64,
    sum_v2: f64,
    sum_h2: f64,
    sum_att2: f64,
    sum_incl2: f64,
    v_max: f64,
    travelled: f64,
    last_true_xy: Option<[f64; 2]>,
    drift: f64,
    stats: EstimatorStats,
}

impl EstimationReferee {
    /// Adds a period's errors (the estimate `e` after the period's reading against the truth at the
    /// reading), counting the window's only when `in_window`.
    pub(crate) fn record(&mut self, truth: &RobotState, terrain: &Terrain, estimator: &StateEstimator, in_window: bool) {
        let e = estimator.estimate();
        self.stats = *estimator.stats();
        let p = truth.base_position;
        let [ox, oy] = *self.offset.get_or_insert([p.x - e.position.x, p.y - e.position.y]);
        if let Some([x, y]) = self.last_true_xy {
            self.travelled += (p.x - x).hypot(p.y - y);
        }
        self.last_true_xy = Some([p.x, p.y]);
        self.drift = (e.position.x + ox - p.x).hypot(e.position.y + oy - p.y);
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
            stats: self.stats,
        }
    }
}
