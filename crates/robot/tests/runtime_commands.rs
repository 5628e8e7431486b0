//! The runtime's commands without a network or threads: the wireless remote's keys and sticks as
//! unitree_mujoco's bridge packs them into LowState, refused out-of-range commands, and the
//! gait policy picking the gait from the estimated ground (crates/runtime's policy tests).

#[path = "support/lockstep.rs"]
mod lockstep;

use quadgait_gait_core::GaitId;
use quadgait_model::RobotModel;
use quadgait_robot::mpc_thread::ThreadedMpc;
use quadgait_sim_serve::{ServeConfig, SimServer};
use quadgait_robot::{Key, SdkRuntime, WirelessRemote};
use quadgait_runtime::{DriveCommand, Phase, RuntimeConfig};

/// Steps `robot` against `server` in lock-step for `seconds`, with `remote` pressed in the LowState.
fn drive(robot: &mut SdkRuntime, server: &mut SimServer, mpc: &mut ThreadedMpc, seconds: f64, remote: WirelessRemote) {
    for _ in 0..(seconds / lockstep::PERIOD).round() as usize {
        lockstep::period(robot, server, mpc, Some(&remote));
    }
}

#[test]
fn the_remote_starts_steers_and_stops_the_robot() {
    let model = RobotModel::go2();
    let config = RuntimeConfig::at_loop_hz(500.0);
    let mut mpc = ThreadedMpc::start(config.controller.mpc, true, None).unwrap();
    let mut robot = SdkRuntime::new(&model, config, None).unwrap();
    let mut server = SimServer::new(&model, ServeConfig::default()).unwrap();
    let idle = WirelessRemote::default();
    drive(&mut robot, &mut server, &mut mpc, 4.0, idle);
    assert_eq!(robot.phase(), Phase::Balance, "standing, waiting to be told to walk");
    // Start, the left stick a third forward (of 0 … 2.7 m/s): 0.9 m/s.
    let go = WirelessRemote { ly: 1.0 / 3.0, ..idle }.with(Key::Start);
    drive(&mut robot, &mut server, &mut mpc, 0.1, go);
    drive(&mut robot, &mut server, &mut mpc, 4.0, WirelessRemote { ly: 1.0 / 3.0, ..idle });
    let x = server.truth().base_position.x;
    drive(&mut robot, &mut server, &mut mpc, 1.0, WirelessRemote { ly: 1.0 / 3.0, ..idle });
    assert_eq!(robot.phase(), Phase::Walk);
    assert!((robot.motion().forward - 0.9).abs() < 1e-6, "{:?}", robot.motion());
    // The true mean speed over the last second (the ramp to 0.9 m/s takes 1.8 s).
    let v = server.truth().base_position.x - x;
    assert!((v - 0.9).abs() < 0.09, "walking at {v:.2} m/s");
    // Y: run … is not asked for here; X: walk.
    drive(&mut robot, &mut server, &mut mpc, 0.1, WirelessRemote { ly: 1.0 / 3.0, ..idle }.with(Key::X));
    assert_eq!(robot.motion().gait, Some(GaitId::Walk));
    // Select: stop and lie down.
    drive(&mut robot, &mut server, &mut mpc, 0.1, WirelessRemote { ly: 1.0 / 3.0, ..idle }.with(Key::Select));
    drive(&mut robot, &mut server, &mut mpc, 6.0, idle);
    assert_eq!(robot.phase(), Phase::Done);
    assert!(robot.fault().is_none());
}

#[test]
fn l2_and_b_on_the_remote_is_damping_and_out_of_range_commands_are_refused() {
    let model = RobotModel::go2();
    let config = RuntimeConfig::at_loop_hz(500.0);
    let mut mpc = ThreadedMpc::start(config.controller.mpc, true, None).unwrap();
    let mut robot = SdkRuntime::new(&model, config, None).unwrap();
    let mut server = SimServer::new(&model, ServeConfig::default()).unwrap();
    let refused = robot.drive(&DriveCommand { forward: Some(3.0), ..DriveCommand::default() }).unwrap_err();
    assert_eq!(refused.field, "forward");
    assert_eq!(robot.motion().forward, 0.0, "a refused command changes nothing");
    drive(&mut robot, &mut server, &mut mpc, 3.0, WirelessRemote::default());
    drive(&mut robot, &mut server, &mut mpc, 0.1, WirelessRemote::default().with(Key::L2).with(Key::B));
    assert_eq!(robot.phase(), Phase::Damping);
    assert!(robot.fault().unwrap().to_string().contains("damping commanded"));
}
