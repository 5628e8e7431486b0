//! The checks every period makes before it commands the motors, and the commands of the safe modes:
//! joint PD (standing up, lying down) with the torque limit enforced, and damping.

use std::fmt;

use nalgebra::Vector3;
use quadgait_model::MotorCommand;
use quadgait_estimation::{ImuReading, JointReading};
use quadgait_model::{RobotModel, JOINT_COUNT};

use crate::frame::SensorFrame;

/// Why the robot went into damping.
#[derive(Clone, Debug, PartialEq)]
pub enum Fault {
    /// No sensor reading for longer than the timeout.
    StateLost {
        /// How long the last one is old (s).
        age: f64,
    },
    /// Roll or pitch beyond the limit.
    Tilt {
        /// The base's tilt from upright (deg).
        degrees: f64,
    },
    /// A joint outside its range.
    JointLimit {
        /// The joint's name.
        joint: &'static str,
        /// Its angle (rad).
        q: f64,
        /// Its range (rad).
        range: [f64; 2],
    },
    /// The state estimate diverged.
    EstimatorDiverged,
    /// A sensor value is not finite.
    NonFinite,
    /// The controller or the estimator failed.
    Controller(String),
    /// Damping was commanded (`{"action": "damp"}`, or L2 + B on the remote).
    Commanded,
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Fault::StateLost { age } => write!(f, "no LowState for {:.0} ms", age * 1e3),
            Fault::Tilt { degrees } => write!(f, "tilt {degrees:.0}° beyond the limit"),
            Fault::JointLimit { joint, q, range } => write!(f, "joint {joint} at {q:.3} rad is outside [{:.3}, {:.3}] rad", range[0], range[1]),
            Fault::EstimatorDiverged => f.write_str("the state estimate diverged"),
            Fault::NonFinite => f.write_str("a LowState value is not finite (or its IMU quaternion is not a unit quaternion)"),
            Fault::Controller(e) => write!(f, "controller: {e}"),
            Fault::Commanded => f.write_str("damping commanded"),
        }
    }
}

/// The joint names in SDK order (for messages).
pub const JOINT_NAMES: [&str; JOINT_COUNT] = ["FR_hip", "FR_thigh", "FR_calf", "FL_hip", "FL_thigh", "FL_calf", "RR_hip", "RR_thigh", "RR_calf", "RL_hip", "RL_thigh", "RL_calf"];

/// The limits the checks use.
#[derive(Clone, Copy, Debug)]
pub struct SafetyLimits {
    /// Largest tilt from upright (rad).
    pub max_tilt: f64,
    /// Joint ranges (rad), widened by the margin.
    pub joint_range: [[f64; 2]; JOINT_COUNT],
    /// Torque limits (N·m).
    pub effort: [f64; JOINT_COUNT],
    /// Longest time without a sensor reading (s).
    pub state_timeout: f64,
}

impl SafetyLimits {
    /// The model's joint ranges widened by `margin` (rad), its effort limits, `max_tilt` (rad) and
    /// `state_timeout` (s).
    pub fn new(model: &RobotModel, margin: f64, max_tilt: f64, state_timeout: f64) -> SafetyLimits {
        SafetyLimits {
            max_tilt,
            joint_range: std::array::from_fn(|i| [model.joints[i].lower - margin, model.joints[i].upper + margin]),
            effort: std::array::from_fn(|i| model.joints[i].effort),
            state_timeout,
        }
    }

    /// The first fault of `frame` (`age`: seconds since it arrived; `imu`, `joints`: its readings), if any; joint ranges only if
    /// `joint_ranges` (not while standing up from wherever the joints lay).
    pub fn check(&self, frame: &SensorFrame, imu: &ImuReading, joints: &JointReading, age: f64, joint_ranges: bool) -> Option<Fault> {
        if age > self.state_timeout {
            return Some(Fault::StateLost { age });
        }
        let finite = frame.quaternion.iter().chain(&frame.gyroscope).chain(&frame.accelerometer).chain(&frame.q).chain(&frame.qd).all(|v| v.is_finite());
        if !finite {
            return Some(Fault::NonFinite);
        }
        let up = imu.orientation * Vector3::z();
        let tilt = up.z.clamp(-1.0, 1.0).acos();
        if tilt > self.max_tilt {
            return Some(Fault::Tilt { degrees: tilt.to_degrees() });
        }
        for (i, q) in joints.q.iter().enumerate().filter(|_| joint_ranges) {
            let r = self.joint_range[i];
            if *q < r[0] || *q > r[1] {
                return Some(Fault::JointLimit { joint: JOINT_NAMES[i], q: *q, range: r });
            }
        }
        None
    }
}

/// Joint PD to `target` (`kp`, `kd`) plus the torques `feedforward` as twelve motor commands, each
/// target moved towards the measured angle where the torque it asks for now would exceed the effort
/// limit. Returns the torques predicted from the measurement and how many targets were limited.
pub fn joint_pd(cmd: &mut [MotorCommand; JOINT_COUNT], target: &[f64; JOINT_COUNT], feedforward: &[f64; JOINT_COUNT], joints: &JointReading, kp: f64, kd: f64, effort: &[f64; JOINT_COUNT]) -> ([f64; JOINT_COUNT], u32) {
    let mut tau = [0.0; JOINT_COUNT];
    let mut limited = 0;
    for i in 0..JOINT_COUNT {
        let (q, qd) = (joints.q[i], joints.qd[i]);
        let ff = feedforward[i].clamp(-effort[i], effort[i]);
        let mut t = ff + kp * (target[i] - q) - kd * qd;
        let mut q_des = target[i];
        if t.abs() > effort[i] && kp > 0.0 {
            t = t.clamp(-effort[i], effort[i]);
            q_des = q + (t - ff + kd * qd) / kp;
            limited += 1;
        }
        tau[i] = t;
        cmd[i] = MotorCommand { tau: ff, q: q_des, qd: 0.0, kp, kd };
    }
    (tau, limited)
}

/// Damping on every motor: kp = 0, kd = `kd`, no torque.
pub fn damping(cmd: &mut [MotorCommand; JOINT_COUNT], kd: f64) {
    *cmd = [MotorCommand { tau: 0.0, q: 0.0, qd: 0.0, kp: 0.0, kd }; JOINT_COUNT];
}
