//! The checks every period makes before it commands the motors, and the commands of the safe modes:
//! joint PD (standing up, lying down) with the torque limit enforced, and damping.

use std::fmt;

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use quadgait_control::MotorCommand;
use quadgait_estimation::{ImuReading, JointReading};
use quadgait_model::{RobotModel, JOINT_COUNT};

use crate::msg::{LowCmd, LowState, GO2_MOTORS, MOTOR_SERVO};

/// Why the robot went into damping.
#[derive(Clone, Debug, PartialEq)]
pub enum Fault {
    /// No LowState for longer than the timeout.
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
    /// A LowState value is not finite.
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
pub const JOINT_NAMES: [&str; GO2_MOTORS] = ["FR_hip", "FR_thigh", "FR_calf", "FL_hip", "FL_thigh", "FL_calf", "RR_hip", "RR_thigh", "RR_calf", "RL_hip", "RL_thigh", "RL_calf"];

/// The IMU and the encoders of a LowState as the estimator takes them.
pub fn readings(state: &LowState) -> (ImuReading, JointReading) {
    let imu = &state.imu_state;
    let [w, x, y, z] = imu.quaternion.map(f64::from);
    let orientation = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
    let v = |a: [f32; 3]| Vector3::new(f64::from(a[0]), f64::from(a[1]), f64::from(a[2]));
    let reading = ImuReading { orientation, gyroscope: v(imu.gyroscope), accelerometer: v(imu.accelerometer) };
    let joints = JointReading { q: std::array::from_fn(|i| f64::from(state.motor_state[i].q)), qd: std::array::from_fn(|i| f64::from(state.motor_state[i].dq)) };
    (reading, joints)
}

/// The limits the checks use.
#[derive(Clone, Copy, Debug)]
pub struct SafetyLimits {
    /// Largest tilt from upright (rad).
    pub max_tilt: f64,
    /// Joint ranges (rad), widened by the margin.
    pub joint_range: [[f64; 2]; JOINT_COUNT],
    /// Torque limits (N·m).
    pub effort: [f64; JOINT_COUNT],
    /// Longest time without a LowState (s).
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

    /// The first fault of `state` (`age`: seconds since it arrived), if any; joint ranges only if
    /// `joint_ranges` (not while standing up from wherever the joints lay).
    pub fn check(&self, state: &LowState, imu: &ImuReading, joints: &JointReading, age: f64, joint_ranges: bool) -> Option<Fault> {
        if age > self.state_timeout {
            return Some(Fault::StateLost { age });
        }
        let finite = state.imu_state.quaternion.iter().chain(&state.imu_state.gyroscope).chain(&state.imu_state.accelerometer).all(|v| v.is_finite())
            && state.motor_state[..GO2_MOTORS].iter().all(|m| m.q.is_finite() && m.dq.is_finite());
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

/// Fills `cmd`'s twelve motors with joint PD to `target` (`kp`, `kd`) plus the torques `feedforward`,
/// each target moved towards the measured angle where the torque it asks for now would exceed the
/// effort limit. Returns the torques predicted from the measurement and how many targets were limited.
pub fn joint_pd(cmd: &mut LowCmd, target: &[f64; JOINT_COUNT], feedforward: &[f64; JOINT_COUNT], joints: &JointReading, kp: f64, kd: f64, effort: &[f64; JOINT_COUNT]) -> ([f64; JOINT_COUNT], u32) {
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
        cmd.motor_cmd[i] = crate::msg::MotorCmd { mode: MOTOR_SERVO, q: q_des as f32, dq: 0.0, tau: ff as f32, kp: kp as f32, kd: kd as f32, reserve: [0; 3] };
    }
    (tau, limited)
}

/// Fills `cmd`'s twelve motors with the controller's commands (already within the limits).
pub fn motor_commands(cmd: &mut LowCmd, commands: &[MotorCommand; JOINT_COUNT]) {
    for (m, c) in cmd.motor_cmd.iter_mut().zip(commands) {
        *m = crate::msg::MotorCmd { mode: MOTOR_SERVO, q: c.q as f32, dq: c.qd as f32, tau: c.tau as f32, kp: c.kp as f32, kd: c.kd as f32, reserve: [0; 3] };
    }
}

/// Fills `cmd`'s twelve motors with damping: kp = 0, kd = `kd`, no torque.
pub fn damping(cmd: &mut LowCmd, kd: f64) {
    for m in &mut cmd.motor_cmd[..GO2_MOTORS] {
        *m = crate::msg::MotorCmd { mode: MOTOR_SERVO, q: 0.0, dq: 0.0, tau: 0.0, kp: 0.0, kd: kd as f32, reserve: [0; 3] };
    }
}
