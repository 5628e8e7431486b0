//! The controller's model: what it knows of the robot, computed once from the robot model and a
//! validated configuration, and never changed by a tick.

use nalgebra::{Matrix3, Vector3};
use quadgait_model::{home_pose, RobotModel, HOME_LEG, JOINT_COUNT, LEG_COUNT};

use crate::config::{ConfigError, ControllerConfig};

/// The immutable part of a controller: its settings, the robot model, and the single rigid body the
/// MPC plans for (mass, inertia, COM), the nominal foot positions footholds are measured from, and the
/// joint torque limits.
#[derive(Clone, Debug)]
pub struct ControllerModel {
    /// The settings (validated).
    pub config: ControllerConfig,
    /// The robot.
    pub robot: RobotModel,
    /// Total mass (kg).
    pub mass: f64,
    /// The MPC body's rotational inertia about the COM, base axes (kg·m²).
    pub inertia: Matrix3<f64>,
    /// The COM in the base frame, home pose (m).
    pub com_in_base: Vector3<f64>,
    /// Foot positions of the home pose in the base frame: the "hips" footholds are measured from.
    pub nominal_feet: [Vector3<f64>; LEG_COUNT],
    /// Joint torque limits, canonical order (N·m).
    pub effort: [f64; JOINT_COUNT],
    /// The swing's Cartesian stiffness and damping seen from the joints (per leg: hip, thigh, calf;
    /// N·m/rad and N·m·s/rad): the diagonals of JᵀKpJ and JᵀKdJ at the home pose, which
    /// [`SwingLaw::Joint`](crate::SwingLaw::Joint)'s factors scale.
    pub swing_joint_gains: [([f64; 3], [f64; 3]); LEG_COUNT],
}

impl ControllerModel {
    /// The model of `robot` under `config`, after [`ControllerConfig::validate`].
    pub fn new(robot: &RobotModel, config: ControllerConfig) -> Result<ControllerModel, ConfigError> {
        config.validate()?;
        let body = robot.composite_inertia(&home_pose());
        let inertia = config.inertia.inertia_about(robot, &body);
        Ok(ControllerModel {
            config,
            robot: robot.clone(),
            mass: body.mass,
            inertia,
            com_in_base: body.com,
            nominal_feet: std::array::from_fn(|leg| robot.leg_kinematics(leg, HOME_LEG).foot),
            effort: robot.effort_limits(),
            swing_joint_gains: std::array::from_fn(|leg| {
                let j = robot.leg_kinematics(leg, HOME_LEG).jacobian;
                let seen = |gains: [f64; 3]| {
                    let k = j.transpose() * Matrix3::from_diagonal(&Vector3::from(gains)) * j;
                    [k[(0, 0)], k[(1, 1)], k[(2, 2)]]
                };
                (seen(config.swing.kp), seen(config.swing.kd))
            }),
        })
    }
}
