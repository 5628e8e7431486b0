//! # quadgait-control
//!
//! The locomotion controller of quadgait: gait-core's scheduler gives the contact states and the
//! horizon schedule, the convex MPC gives stance forces, swing legs follow smooth trajectories to
//! Raibert-style footholds on the ground, and everything becomes twelve joint torques within the
//! robot's limits, or twelve [`MotorCommand`](quadgait_model::MotorCommand)s where a swing leg's joint PD is left to the motor
//! drivers.
//!
//! It knows nothing of any simulator and nothing of the true terrain: a tick reads a
//! [`RobotState`](quadgait_model::RobotState) (ground truth or an estimate) and a
//! [`Ground`](quadgait_model::Ground) (a terrain, or a [`GroundPlane`](quadgait_model::GroundPlane)
//! estimated under the feet) and returns torques or motor commands. A controller is a [`ControllerModel`], built once
//! from a validated [`ControllerConfig`], and a [`ControllerState`] that can be snapshotted and restored.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// Per-leg and per-row index loops mirror the equations (leg i, row r of A_k); iterators would hide them.
#![allow(clippy::needless_range_loop)]

mod balance;
mod body;
mod config;
mod controller;
mod executor;
mod legs;
mod model;
mod motor;
mod plan;
mod schedule;
mod state;
mod swing;
mod workspace;

pub use config::{ConfigError, ControllerConfig, InertiaModel, PeriodRule, SwingConfig, SwingLaw};
pub use controller::{ControlError, LocomotionController, Telemetry, CONTACT_TRUST_WINDOW};
pub use executor::{DelayedMpc, InlineMpc, MpcExecutor};
pub use model::ControllerModel;
pub use state::{Command, ControllerSnapshot, ControllerState, ControllerStats, Mode};
pub use swing::{foothold, swing_point, FootholdInput, SwingPoint};
