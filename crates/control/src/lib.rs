//! # control
//!
//! The locomotion controller of quadgait: gait-core's scheduler gives the contact states and the
//! horizon schedule, the convex MPC gives stance forces, swing legs follow smooth trajectories to
//! Raibert-style footholds on the terrain, and everything becomes twelve joint torques clamped to the
//! robot's limits. It knows nothing of any simulator: it reads a [`Measurement`] and returns torques.
#![forbid(unsafe_code)]
#![warn(missing_docs)]
// Per-leg and per-row index loops mirror the equations (leg i, row r of A_k); iterators would hide them.
#![allow(clippy::needless_range_loop)]

mod balance;
mod config;
mod controller;
mod noise;
mod state;
mod swing;

pub use config::{ControllerConfig, InertiaModel, PeriodRule, SensorNoise, SwingConfig};
pub use controller::{ControlError, ControllerStats, LocomotionController, Mode, Telemetry, NOMINAL_LEG};
pub use noise::SeededRng;
pub use state::{Command, Measurement};
pub use swing::{foothold, swing_point, FootholdInput, SwingPoint};
