//! What the controller measures, and what it derives from it.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use quadgait_model::JOINT_COUNT;

/// The robot's measured state, as a robot's estimator (or a simulator's ground truth) gives it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement {
    /// Time of the measurement (s).
    pub time: f64,
    /// Base link origin in the world (m).
    pub base_position: Vector3<f64>,
    /// Base orientation in the world.
    pub base_orientation: UnitQuaternion<f64>,
    /// Velocity of the base origin, world frame (m/s).
    pub base_linear_velocity: Vector3<f64>,
    /// Angular velocity of the base, world frame (rad/s).
    pub base_angular_velocity: Vector3<f64>,
    /// Joint angles, canonical order (rad).
    pub q: [f64; JOINT_COUNT],
    /// Joint velocities, canonical order (rad/s).
    pub qd: [f64; JOINT_COUNT],
}

impl Measurement {
    /// The base pose.
    pub fn base_pose(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.base_position), self.base_orientation)
    }

    /// The joint angles of one leg (hip, thigh, calf).
    pub fn leg_q(&self, leg: usize) -> [f64; 3] {
        [self.q[3 * leg], self.q[3 * leg + 1], self.q[3 * leg + 2]]
    }

    /// The joint velocities of one leg.
    pub fn leg_qd(&self, leg: usize) -> Vector3<f64> {
        Vector3::new(self.qd[3 * leg], self.qd[3 * leg + 1], self.qd[3 * leg + 2])
    }

    /// True if every number is finite.
    pub fn is_finite(&self) -> bool {
        self.base_position.iter().chain(self.base_linear_velocity.iter()).chain(self.base_angular_velocity.iter()).all(|v| v.is_finite())
            && self.base_orientation.coords.iter().all(|v| v.is_finite())
            && self.q.iter().chain(self.qd.iter()).all(|v| v.is_finite())
    }
}

/// A command to the controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command {
    /// Forward speed along the ground, in the heading direction (m/s). Ramped at the configured
    /// acceleration limit.
    pub forward_speed: f64,
    /// Lateral speed (m/s, positive to the left).
    pub lateral_speed: f64,
    /// Yaw rate (rad/s, positive turns left).
    pub yaw_rate: f64,
    /// Height of the COM above the ground along its normal (m); `None` keeps the configured height.
    pub body_height: Option<f64>,
}

impl Command {
    /// Standing still.
    pub const STAND: Command = Command { forward_speed: 0.0, lateral_speed: 0.0, yaw_rate: 0.0, body_height: None };

    /// Forward at `speed`.
    pub fn forward(speed: f64) -> Command {
        Command { forward_speed: speed, ..Command::STAND }
    }
}
