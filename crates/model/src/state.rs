//! The robot's state as a simulator reports it or an estimator gives it: one type for both, so that
//! the controller cannot tell (and need not care) where its state came from.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

use crate::robot::JOINT_COUNT;

/// The floating base and the twelve joints at one instant. Velocities are in the world frame; the base
/// linear velocity is that of the base link's origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotState {
    /// Time of the state (s).
    pub time: f64,
    /// Base link origin in the world (m).
    pub base_position: Vector3<f64>,
    /// Base orientation in the world.
    pub base_orientation: UnitQuaternion<f64>,
    /// Velocity of the base origin, world frame (m/s).
    pub base_linear_velocity: Vector3<f64>,
    /// Angular velocity of the base, world frame (rad/s).
    pub base_angular_velocity: Vector3<f64>,
    /// Joint angles in canonical order (rad).
    pub q: [f64; JOINT_COUNT],
    /// Joint velocities in canonical order (rad/s).
    pub qd: [f64; JOINT_COUNT],
}

impl RobotState {
    /// Base orientation as (roll, pitch, yaw), ZYX convention; pitch positive = nose down.
    pub fn roll_pitch_yaw(&self) -> (f64, f64, f64) {
        self.base_orientation.euler_angles()
    }

    /// The base pose as an isometry.
    pub fn base_pose(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::from(self.base_position), self.base_orientation)
    }

    /// The joint angles of one leg (hip, thigh, calf).
    pub fn leg_q(&self, leg: usize) -> [f64; 3] {
        [self.q[3 * leg], self.q[3 * leg + 1], self.q[3 * leg + 2]]
    }

    /// The joint velocities of one leg (hip, thigh, calf).
    pub fn leg_qd(&self, leg: usize) -> Vector3<f64> {
        Vector3::new(self.qd[3 * leg], self.qd[3 * leg + 1], self.qd[3 * leg + 2])
    }

    /// True if every number is finite.
    pub fn is_finite(&self) -> bool {
        self.time.is_finite()
            && self.base_position.iter().chain(self.base_linear_velocity.iter()).chain(self.base_angular_velocity.iter()).all(|v| v.is_finite())
            && self.base_orientation.coords.iter().all(|v| v.is_finite())
            && self.q.iter().chain(self.qd.iter()).all(|v| v.is_finite())
    }
}

/// One foot's contact with the ground during the last physics step, as a simulator reports it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FootContact {
    /// True if the ground pushed on the foot.
    pub in_contact: bool,
    /// Normal contact force (N).
    pub normal_force: f64,
    /// Direction of the normal force on the foot (unit, world frame, from the ground into the foot);
    /// zero when not in contact. Friction forces are not reported.
    pub normal: Vector3<f64>,
}
