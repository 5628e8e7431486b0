//! [`StudyPlant`]: the plant a study drives, on one of the engines.

use nalgebra::Vector3;
use quadgait_model::{MotorCommand, RobotState, JOINT_COUNT};
use quadgait_runtime::SensorFrame;
use quadgait_sim_rapier::SimError;

use crate::plant::{Plant, RapierPlant};

/// The plant of a study: the Go2 on one of the engines.
// One plant per trial, held in place: the variants' sizes do not matter.
#[allow(clippy::large_enum_variant)]
pub enum StudyPlant {
    /// quadgait's Rapier Go2.
    Rapier(RapierPlant),
    /// Unitree's MuJoCo Go2.
    #[cfg(feature = "mujoco")]
    Mujoco(Box<crate::mujoco_plant::MujocoPlant>),
}

impl StudyPlant {
    /// The engine's truth.
    pub fn physics(&self) -> &dyn crate::physics::Physics {
        match self {
            StudyPlant::Rapier(p) => p.simulator(),
            #[cfg(feature = "mujoco")]
            StudyPlant::Mujoco(p) => p.as_ref(),
        }
    }

    /// The joints whose torque the motors limited in the last physics step (bit i: joint i).
    pub fn clamped(&self) -> u16 {
        match self {
            StudyPlant::Rapier(p) => p.clamped(),
            #[cfg(feature = "mujoco")]
            StudyPlant::Mujoco(p) => p.clamped(),
        }
    }

    /// Pushes the base with `impulse` (N·s, world frame).
    pub fn apply_base_impulse(&mut self, impulse: &Vector3<f64>) -> Result<(), SimError> {
        match self {
            StudyPlant::Rapier(p) => p.simulator_mut().apply_base_impulse(impulse),
            #[cfg(feature = "mujoco")]
            StudyPlant::Mujoco(p) => p.apply_base_impulse(impulse),
        }
    }

    /// Sets one foot's friction (`None`: back to the world's); the Rapier engine only.
    pub fn set_foot_friction(&mut self, leg: usize, friction: Option<f64>) -> Result<(), SimError> {
        match self {
            StudyPlant::Rapier(p) => p.simulator_mut().set_foot_friction(leg, friction),
            #[cfg(feature = "mujoco")]
            StudyPlant::Mujoco(_) => Err(SimError::Config { field: "faults.foot_slip", reason: "a foot slip is injected on the Rapier engine only".into() }),
        }
    }
}

impl Plant for StudyPlant {
    fn read(&mut self) -> SensorFrame {
        match self {
            StudyPlant::Rapier(p) => p.read(),
            #[cfg(feature = "mujoco")]
            StudyPlant::Mujoco(p) => p.read(),
        }
    }
    fn actuate(&mut self, commands: &[MotorCommand; JOINT_COUNT]) {
        match self {
            StudyPlant::Rapier(p) => p.actuate(commands),
            #[cfg(feature = "mujoco")]
            StudyPlant::Mujoco(p) => p.actuate(commands),
        }
    }
    fn step(&mut self) -> Result<(), SimError> {
        match self {
            StudyPlant::Rapier(p) => p.step(),
            #[cfg(feature = "mujoco")]
            StudyPlant::Mujoco(p) => p.step(),
        }
    }
    fn dt(&self) -> f64 {
        match self {
            StudyPlant::Rapier(p) => p.dt(),
            #[cfg(feature = "mujoco")]
            StudyPlant::Mujoco(p) => Plant::dt(p.as_ref()),
        }
    }
    fn truth(&self) -> &RobotState {
        match self {
            StudyPlant::Rapier(p) => p.truth(),
            #[cfg(feature = "mujoco")]
            StudyPlant::Mujoco(p) => p.truth(),
        }
    }
}
