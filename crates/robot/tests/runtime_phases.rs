//! The runtime's own motions on quadgait's simulated Go2, without a network or threads: the take-over
//! raises the body from where the stand-up left it without a jump, and lying down lowers it under the
//! controller to the crouch and holds it there.

#[path = "support/lockstep.rs"]
mod lockstep;

use quadgait_model::RobotModel;
use quadgait_robot::mpc_thread::ThreadedMpc;
use quadgait_sim_serve::{ServeConfig, SimServer};
use quadgait_robot::SdkRuntime;
use quadgait_runtime::{Action, Phase, RuntimeConfig, LIE_DOWN_HEIGHT};

use lockstep::PERIOD as DT;

#[test]
fn the_body_rises_smoothly_after_the_take_over_and_lies_down_to_the_crouch_under_the_controller() {
    let model = RobotModel::go2();
    let config = RuntimeConfig::at_loop_hz(1.0 / DT);
    // The controller's heights are the COM's; the base sits com_in_base.z lower.
    let com_in_base = quadgait_control::ControllerModel::new(&model, config.controller).unwrap().com_in_base.z;
    let stand_base = config.body_height.at(0.0) - com_in_base;
    let mut mpc = ThreadedMpc::start(config.controller.mpc, true, None).unwrap();
    let mut robot = SdkRuntime::new(&model, config, None).unwrap();
    let mut server = SimServer::new(&model, ServeConfig::default()).unwrap();
    while robot.phase() != Phase::Balance {
        lockstep::period(&mut robot, &mut server, &mut mpc, None);
        assert!(!matches!(robot.phase(), Phase::Damping), "{:?}", robot.fault());
    }
    // The take-over: over the next 2 s the true base never rises faster than the height ramp
    // (0.1 m/s) allows, with slack for the controller's tracking (measured over 50 ms windows).
    let start = server.truth().base_position.z;
    let mut heights = vec![start];
    for _ in 0..1000 {
        lockstep::period(&mut robot, &mut server, &mut mpc, None);
        heights.push(server.truth().base_position.z);
    }
    let fastest = heights.windows(26).map(|w| (w[25] - w[0]) / (25.0 * DT)).fold(f64::MIN, f64::max);
    assert!(fastest < 0.2, "the body rose at up to {fastest:.2} m/s after the take-over");
    let standing = *heights.last().unwrap();
    eprintln!("took over at {start:.3} m, standing at {standing:.3} m (expected {stand_base:.3} m)");
    assert!((standing - stand_base).abs() <= 0.01, "the body rose from {start:.3} m to {standing:.3} m; standing puts the base at {stand_base:.3} m");
    // Lying down: the controller lowers the body to the crouch, then the motors hold it.
    robot.act(Action::Stop);
    let mut lowest = f64::MAX;
    while robot.phase() != Phase::Done {
        lockstep::period(&mut robot, &mut server, &mut mpc, None);
        assert_ne!(robot.phase(), Phase::Damping, "{:?}", robot.fault());
        lowest = lowest.min(server.truth().base_position.z);
    }
    for _ in 0..500 {
        lockstep::period(&mut robot, &mut server, &mut mpc, None);
    }
    let lying = server.truth().base_position.z;
    assert!(!server.summary().fell, "{:?}", server.summary().fall);
    // The base sits where the crouch's COM height puts it, and stays there (held).
    let lying_base = LIE_DOWN_HEIGHT - com_in_base;
    eprintln!("lying at {lying:.3} m (expected {lying_base:.3} m), lowest {lowest:.3} m");
    assert!((lying - lying_base).abs() <= 0.01, "lying at {lying:.3} m; a crouch of {LIE_DOWN_HEIGHT} m (COM) puts the base at {lying_base:.3} m");
    assert!(lying - lowest < 0.01, "sagged to {lowest:.3} m and came back to {lying:.3} m");
}
