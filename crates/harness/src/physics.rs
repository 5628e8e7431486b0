//! What the referee, the recordings and the time series read of a simulated robot: the truth of the
//! plant's engine (never the runtime's), the same for each engine.

use nalgebra::{Isometry3, Vector3};
use quadgait_model::{FootContact, RobotModel, RobotState, Terrain, JOINT_COUNT, LEG_COUNT};
use quadgait_sim_rapier::actuator::MotorPower;
use quadgait_sim_rapier::Simulator;
use serde::{Deserialize, Serialize};

/// The physics engine a plant runs on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Engine {
    /// quadgait's own Go2 in Rapier (rapier3d-f64): the URDF's bodies, the Go2's motors.
    #[default]
    Rapier,
    /// Unitree's own Go2 MJCF in MuJoCo 3.17 (crates/sim-mujoco; builds with the `mujoco` feature).
    Mujoco,
}

impl Engine {
    /// Its name (`rapier`, `mujoco`).
    pub fn name(self) -> &'static str {
        match self {
            Engine::Rapier => "rapier",
            Engine::Mujoco => "mujoco",
        }
    }

    /// The friction μ of the engine's own model where no one sets it: Rapier's world 0.8 (quadgait's
    /// ground), Unitree's MJCF 0.4 (its feet's, which decide every contact).
    pub fn default_friction(self) -> f64 {
        match self {
            Engine::Rapier => quadgait_sim_rapier::SimConfig::default().friction,
            Engine::Mujoco => 0.4,
        }
    }

    /// The engine's physics step (s): Rapier's 0.001 (the studies' 1 kHz), MuJoCo's 0.002 (Unitree's
    /// MJCF and unitree_mujoco's C++ simulator).
    pub fn default_dt(self) -> f64 {
        match self {
            Engine::Rapier => quadgait_sim_rapier::SimConfig::default().dt,
            Engine::Mujoco => 0.002,
        }
    }

    /// Whether this is the default engine, Rapier.
    pub fn is_rapier(&self) -> bool {
        *self == Engine::Rapier
    }

    /// Whether this build has the engine (MuJoCo needs the `mujoco` feature).
    pub fn available(self) -> bool {
        match self {
            Engine::Rapier => true,
            Engine::Mujoco => cfg!(feature = "mujoco"),
        }
    }
}

impl std::fmt::Display for Engine {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Engine {
    type Err = String;
    fn from_str(s: &str) -> Result<Engine, String> {
        match s {
            "rapier" => Ok(Engine::Rapier),
            "mujoco" => Ok(Engine::Mujoco),
            other => Err(format!("'{other}' is not an engine (rapier, mujoco)")),
        }
    }
}

/// The truth of a simulated robot, as the referee reads it.
pub trait Physics {
    /// The engine.
    fn engine(&self) -> Engine;
    /// The true state after the last step.
    fn state(&self) -> &RobotState;
    /// The terrain.
    fn terrain(&self) -> &Terrain;
    /// quadgait's model of the robot (its kinematics draw the recordings' links).
    fn model(&self) -> &RobotModel;
    /// The physics step (s).
    fn dt(&self) -> f64;
    /// Gravity's magnitude (m/s²).
    fn gravity(&self) -> f64;
    /// The feet's centres, world frame (FR FL RR RL).
    fn foot_positions(&self) -> [Vector3<f64>; LEG_COUNT];
    /// Each foot's contact with the ground in the last step.
    fn foot_contacts(&self) -> [FootContact; LEG_COUNT];
    /// The pose of each body of [`Physics::model`].
    fn body_poses(&self) -> Vec<Isometry3<f64>>;
    /// The joint torques the motors applied in the last step (N·m).
    fn applied_torques(&self) -> &[f64; JOINT_COUNT];
    /// Each motor's mechanical, copper and electrical power in the last step (W).
    fn motor_power(&self) -> [MotorPower; JOINT_COUNT];
    /// Power each joint's friction dissipated in the last step (W).
    fn friction_power(&self) -> [f64; JOINT_COUNT];
    /// A body other than a foot that touches the ground (a fall), if any.
    fn non_foot_ground_contact(&self) -> Option<&str>;
}

impl Physics for Simulator {
    fn engine(&self) -> Engine {
        Engine::Rapier
    }
    fn state(&self) -> &RobotState {
        Simulator::state(self)
    }
    fn terrain(&self) -> &Terrain {
        Simulator::terrain(self)
    }
    fn model(&self) -> &RobotModel {
        Simulator::model(self)
    }
    fn dt(&self) -> f64 {
        self.config().dt
    }
    fn gravity(&self) -> f64 {
        self.config().gravity
    }
    fn foot_positions(&self) -> [Vector3<f64>; LEG_COUNT] {
        Simulator::foot_positions(self)
    }
    fn foot_contacts(&self) -> [FootContact; LEG_COUNT] {
        Simulator::foot_contacts(self)
    }
    fn body_poses(&self) -> Vec<Isometry3<f64>> {
        Simulator::body_poses(self)
    }
    fn applied_torques(&self) -> &[f64; JOINT_COUNT] {
        Simulator::applied_torques(self)
    }
    fn motor_power(&self) -> [MotorPower; JOINT_COUNT] {
        *Simulator::motor_power(self)
    }
    fn friction_power(&self) -> [f64; JOINT_COUNT] {
        *Simulator::friction_power(self)
    }
    fn non_foot_ground_contact(&self) -> Option<&str> {
        Simulator::non_foot_ground_contact(self)
    }
}
