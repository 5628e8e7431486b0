//! A swing leg's command inside a tick.

use nalgebra::Vector3;

/// A swing leg's command: torques, or a joint PD for its motor drivers.
pub(crate) enum SwingCommand {
    /// Joint torques (hip, thigh, calf; N·m).
    Torque(Vector3<f64>),
    /// Target angles (rad) and speeds (rad/s) with their gains (N·m/rad, N·m·s/rad).
    Joint { q: [f64; 3], qd: Vector3<f64>, kp: [f64; 3], kd: [f64; 3] },
}
