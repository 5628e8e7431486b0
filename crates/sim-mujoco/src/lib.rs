//! # quadgait-sim-mujoco
//!
//! quadgait's second engine: Unitree's own MuJoCo Go2 (`models/go2/unitree_mujoco/go2.xml`, BSD-3, its
//! physics untouched) in MuJoCo 3.17 through mujoco-rs, on quadgait's terrains. It knows nothing of
//! gaits or controllers: each step takes a motor command per joint and answers the robot's state, its
//! sensors and its contacts.
//!
//! ```no_run
//! use quadgait_model::{home_pose, Terrain};
//! use quadgait_sim_mujoco::{MujocoConfig, MujocoSim};
//!
//! let mut sim = MujocoSim::new(&Terrain::flat(), MujocoConfig::default())?;
//! sim.spawn_standing(&home_pose(), 0.0, 0.0, 0.0)?;
//! let report = sim.step_commands(&[quadgait_model::MotorCommand::torque(0.0); 12])?;
//! let height = sim.state().base_position.z;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! - **Model**: Unitree's MJCF as unitree_mujoco runs it: the feet's friction 0.4 with priority 1 (the
//!   feet decide every contact's friction), armature 0.01, damping 0.1, frictionloss 0.2, elliptic
//!   cones, impratio 100, MuJoCo's soft joint limits, timestep 0.002 s ([`MujocoConfig`]).
//! - **Terrain**: each straight section of a [`Terrain`](quadgait_model::Terrain) as a box whose top
//!   face is the section's surface, as in quadgait's Rapier world; a section with its own friction
//!   decides its contacts (priority 2).
//! - **Actuation**: Unitree's motor-driver law, tau + kp (q* − q) + kd (dq* − dq), on the MJCF's joint
//!   sensors (as Unitree's bridge computes it), clipped to the actuators' control ranges (±23.7 N·m hip
//!   and thigh, ±45.43 N·m knee), an optional command delay.
//! - **Sensing**: the MJCF's own IMU (framequat, gyro, accelerometer at the `imu` site) and joint
//!   sensors ([`SensorData`]).
//!
//! Building needs MuJoCo's C library: `scripts/mujoco` installs the `mujoco==3.17.0` wheel and runs a
//! command with the library found.
#![warn(missing_docs)]

mod scene;
mod simulator;

pub use scene::{scene_xml, GO2_MJCF};
pub use quadgait_model::FootContact;
pub use simulator::{MujocoConfig, MujocoSim, SensorData, StepReport};

/// What can go wrong in the MuJoCo engine.
#[derive(Debug, thiserror::Error)]
pub enum MujocoError {
    /// An invalid setting.
    #[error("mujoco setting {field}: {reason}")]
    Config {
        /// The field.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// The model does not compile, or lacks what the engine reads.
    #[error("the MuJoCo model: {0}")]
    Model(String),
    /// A terrain the engine cannot build.
    #[error("terrain: {0}")]
    Terrain(String),
    /// An invalid spawn request.
    #[error("spawn: {0}")]
    Spawn(String),
    /// An invalid push.
    #[error("push: {0}")]
    Push(String),
    /// A joint command with a field that is not finite.
    #[error("command for joint {joint}: {field} = {value} is not a finite number")]
    InvalidCommand {
        /// The joint (canonical index).
        joint: usize,
        /// The field of the command.
        field: &'static str,
        /// The value.
        value: f64,
    },
    /// The state blew up (MuJoCo reset it).
    #[error("the MuJoCo simulation diverged at t = {time:.3} s")]
    Diverged {
        /// Time of the last good state (s).
        time: f64,
    },
}
