//! # quadgait-sim-rapier
//!
//! The physics of quadgait: a quadruped [`RobotModel`](quadgait_model::RobotModel) as an articulated
//! body in Rapier (rapier3d-f64, impulse joints, one rigid body per merged URDF body), standing on a
//! [`Terrain`](quadgait_model::Terrain) of static colliders. It knows nothing of gaits or controllers:
//! each step takes twelve joint torques and answers the robot's state.
//!
//! ```no_run
//! use quadgait_model::{RobotModel, Terrain};
//! use quadgait_sim_rapier::{SimConfig, Simulator};
//!
//! let model = RobotModel::from_urdf_file("models/go2/go2.urdf")?;
//! let mut sim = Simulator::new(&model, &Terrain::flat(), SimConfig::default())?;
//! sim.spawn_standing(&[0.0, 0.9, -1.8].repeat(4).try_into().unwrap(), 0.0, 0.0)?;
//! let report = sim.step(&[0.0; 12])?;
//! let state = sim.state();
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Modelling choices (see [`SimConfig`] for the numbers):
//! - Torques are clamped to the URDF effort limits; each step reports which joints were clamped.
//! - Joint position limits are enforced by Rapier within (−π, π) (a range wider than that, such as the
//!   Go2 thigh's 3.49 rad upper limit, is capped just inside π: Rapier measures angles in (−π, π]). A
//!   limit is handed to Rapier only while its joint is within 0.15 rad of it (each limit row costs
//!   ≈30 % of a step). Rapier engages a limit once it is passed: a joint that hits its stop at speed
//!   overshoots briefly (≈0.17 rad for a free Go2 hip arriving at 44 rad/s) and is pushed back at a
//!   capped velocity (≈1.5 rad/s); at rest against a stop it holds within 1 mrad.
//! - Coulomb friction (one friction constraint per contact point), restitution 0, friction μ of the
//!   terrain; robot bodies collide with the terrain only (no self-collision).
//! - The actuators are a choice ([`Actuators`], in [`SimConfig::actuators`]): ideal torque sources
//!   clamped to the effort limits, or the Go2's motors ([`actuator`]: driver law, command delay,
//!   torque–speed envelope, armature, viscous and Coulomb friction, electrical power; the parameters
//!   and their sources are in `docs/actuators.md`). The armature is a velocity correction after each
//!   Rapier step (an articulated-body solve, `src/armature.rs`): the analytic
//!   knee to 2e-5, Pinocchio's floating Go2 within 2 % (tests/actuators.rs).
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod actuator;
mod armature;
mod build;
mod config;
mod convert;
mod error;
mod simulator;

pub use actuator::{ActuatorConfig, Actuators, MotorParameters, MotorPower};
pub use config::SimConfig;
pub use error::SimError;
pub use simulator::{FootContact, Simulator, StepReport};
