//! # quadgait-robot
//!
//! The robot side of quadgait: the Go2 driven at the lowest level over Unitree SDK2's DDS interface.
//!
//! - [`LowState`], [`LowCmd`]: the SDK's messages with their exact IDL layout; [`crc32_of_cmd`] the
//!   CRC the robot checks; [`WirelessRemote`] the remote's sticks and keys inside LowState.
//! - [`transport`]: a receiver and a sender per direction, over DDS ([`dds::DdsNetwork`]) or in
//!   process ([`local_link`]) for tests without a network.
#![warn(missing_docs)]
// Per-joint index loops mirror the motor slots (joint i of LowCmd and of the model).
#![allow(clippy::needless_range_loop)]

mod crc;
pub mod daemon;
pub mod dds;
pub mod mpc_thread;
mod msg;
pub mod record;
mod remote;
pub mod rt;
mod samples;
mod sdk_runtime;
pub mod socket;
pub mod transport;

pub use crc::{crc32_core, crc32_of_cmd, crc32_of_state, pack_cmd, pack_state, LOW_CMD_PACKED, LOW_STATE_PACKED};
pub use msg::*;
pub use remote::{Key, WirelessRemote};
pub use transport::{local_link, Link, Receiver, RobotLink, Sender, ServerLink, TransportError};
pub use sdk_runtime::{sensor_frame, SdkRuntime};
