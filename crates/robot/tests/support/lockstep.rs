//! The runtime against quadgait's simulator in lock-step, without a network or threads.
#![allow(dead_code)]

use quadgait_robot::mpc_thread::ThreadedMpc;
use quadgait_sim_serve::SimServer;
use quadgait_robot::{SdkRuntime, WirelessRemote};

/// The control period of these runs (s): 500 Hz, two 1 ms physics steps.
pub const PERIOD: f64 = 0.002;

/// One lock-step period: the robot's command for the server's LowState (with `remote` pressed in it,
/// if any), then two physics steps.
pub fn period(robot: &mut SdkRuntime, server: &mut SimServer, mpc: &mut ThreadedMpc, remote: Option<&WirelessRemote>) {
    let mut state = server.low_state();
    if let Some(r) = remote {
        state.wireless_remote = r.encode();
    }
    let cmd = *robot.step(&state, PERIOD, 0.0, Some(PERIOD), mpc);
    server.apply(&cmd);
    server.step().unwrap();
    server.step().unwrap();
}
