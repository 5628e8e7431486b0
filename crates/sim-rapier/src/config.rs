//! The simulator's settings, validated.

use crate::actuator::ActuatorConfig;
use crate::error::SimError;

/// Simulation settings. Defaults: dt 1 ms, μ 0.8, 2 solver substeps of 3 PGS iterations each, no extra
/// joint damping, g 9.81.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimConfig {
    /// Time step in seconds (default 0.001).
    pub dt: f64,
    /// Coulomb friction coefficient between the robot and the terrain (default 0.8).
    pub friction: f64,
    /// Rapier solver substeps per step (`num_solver_iterations`): each one re-linearises the joint and
    /// contact constraints, solves them and integrates over dt / substeps (default 2).
    pub substeps: usize,
    /// Projected Gauss–Seidel passes over the constraints in each substep (`num_internal_pgs_iterations`,
    /// default 3). Two substeps of three passes hold the joints as tightly as four of one (foot drift
    /// 0.06 mm standing, a hip stop overshoot of 0.19 rad at 44 rad/s) for a quarter less physics time.
    pub pgs_iterations: usize,
    /// Viscous joint damping in N·m·s/rad added to the URDF's `<dynamics damping>` (default 0).
    pub joint_damping: f64,
    /// Gravitational acceleration in m/s², acting along −z (default 9.81).
    pub gravity: f64,
    /// The joint actuators (default: ideal).
    pub actuators: ActuatorConfig,
}

impl Default for SimConfig {
    fn default() -> Self {
        SimConfig { dt: 0.001, friction: 0.8, substeps: 2, pgs_iterations: 3, joint_damping: 0.0, gravity: 9.81, actuators: ActuatorConfig::ideal() }
    }
}

impl SimConfig {
    /// Checks every field; the error names the field and the reason.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |field: &'static str, reason: String| Err(SimError::Config { field, reason });
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 0.01) {
            return bad("dt", format!("{} s is outside (0, 0.01]", self.dt));
        }
        if !(self.friction.is_finite() && self.friction >= 0.0) {
            return bad("friction", format!("{} is not a non-negative number", self.friction));
        }
        if !(1..=100).contains(&self.substeps) {
            return bad("substeps", format!("{} is outside 1..=100", self.substeps));
        }
        if !(1..=100).contains(&self.pgs_iterations) {
            return bad("pgs_iterations", format!("{} is outside 1..=100", self.pgs_iterations));
        }
        if !(self.joint_damping.is_finite() && self.joint_damping >= 0.0) {
            return bad("joint_damping", format!("{} is not a non-negative number", self.joint_damping));
        }
        if !(self.gravity.is_finite() && self.gravity >= 0.0) {
            return bad("gravity", format!("{} is not a non-negative number", self.gravity));
        }
        self.actuators.validate(self.dt)
    }
}
