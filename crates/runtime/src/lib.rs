//! # quadgait-runtime
//!
//! The robot's software: one call per control period, a [`SensorFrame`] (IMU, joint encoders, foot
//! forces, battery) in and twelve [`MotorCommand`](quadgait_model::MotorCommand)s (Unitree's
//! MotorCmd: tau, q, dq, kp, kd) out. A [`Runtime`] (settings, validated) advances a [`RuntimeState`]
//! (everything a period changes) by one [`Runtime::step`]; it owns the phases (wait, stand up, balance, walk,
//! stop, lie down, damping), the state estimator, the locomotion controller, the gait choice (a
//! [`GaitPolicy`]: a scripted sequence, the paper's velocity-gait map, Wang's list, quadgait's incline
//! map, its maps of the views ahead from a [`HeightScan`]; or the commanded gait) and the safety checks
//! ([`SafetyLimits`], [`Fault`]). Operator commands come as [`DriveCommand`]s and [`Action`]s.
//!
//! It knows nothing of a simulator, of DDS or of threads: the daemon (`quadgait-robot`) puts it behind
//! Unitree SDK2's LowState and LowCmd and its real-time loop; the MPC runs behind the controller's
//! executor seam (inline, or on the daemon's solver thread). Allocation-free after start-up.
#![warn(missing_docs)]
// Per-joint index loops mirror the motor slots (joint i of the frame and of the model).
#![allow(clippy::needless_range_loop)]

mod command;
mod frame;
mod lookahead;
mod policy;
mod runtime;
mod safety;
mod scan;

pub use command::{Action, CommandLimits, CommandMessage, CommandRefused, DriveCommand, Motion};
pub use frame::SensorFrame;
pub use lookahead::{ahead_of_scan, LookaheadMap, PreviewConfig, View};
pub use scan::HeightScan;
pub use runtime::{GaitsWalked, HeightBySpeed, Perception, Phase, Runtime, RuntimeConfig, RuntimeSnapshot, RuntimeState, Telemetry, LIE_DOWN_HEIGHT};
pub use safety::{damping, joint_pd, Fault, SafetyLimits, JOINT_NAMES};
pub use policy::{AdaptiveMap, GaitPolicy, GaitSequence, PaperMap, PolicyError, PolicyInput, WangList};
