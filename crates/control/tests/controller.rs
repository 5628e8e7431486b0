//! The controller on its own, without a simulator: bad input, torque limits, and stance torques that
//! carry the robot's weight.

use nalgebra::{UnitQuaternion, Vector3};
use quadgait_control::{ControlError, ControllerConfig, LocomotionController};
use quadgait_gait_core::GaitId;
use quadgait_model::{home_pose, RobotModel, RobotState, Terrain};

fn standing() -> RobotState {
    let q: [f64; 12] = home_pose();
    RobotState {
        time: 0.0,
        base_position: Vector3::new(0.0, 0.0, 0.29),
        base_orientation: UnitQuaternion::identity(),
        base_linear_velocity: Vector3::zeros(),
        base_angular_velocity: Vector3::zeros(),
        q,
        qd: [0.0; 12],
    }
}

#[test]
fn a_non_finite_measurement_is_refused() {
    let model = RobotModel::go2();
    let mut c = LocomotionController::new(&model, ControllerConfig::default(), GaitId::Trot).unwrap();
    let mut m = standing();
    m.qd[4] = f64::NAN;
    assert!(matches!(c.tick(&m, &Terrain::flat()), Err(ControlError::NonFiniteMeasurement(_))));
}

#[test]
fn settings_that_cannot_work_are_refused() {
    let model = RobotModel::go2();
    let mut config = ControllerConfig::default();
    config.mpc.dt = 0.0255; // not a whole number of 1 ms ticks
    assert!(matches!(LocomotionController::new(&model, config, GaitId::Trot), Err(ControlError::Config(e)) if e.field == "mpc.dt"));
    let config = ControllerConfig { f_max: -1.0, ..ControllerConfig::default() };
    assert!(matches!(LocomotionController::new(&model, config, GaitId::Trot), Err(ControlError::Config(e)) if e.field == "f_max"));
    let mut config = ControllerConfig::default();
    config.swing.laws[GaitId::Run.index()] = quadgait_control::SwingLaw::Joint { stiffness: 0.5, damping: f64::NAN };
    assert!(matches!(LocomotionController::new(&model, config, GaitId::Trot), Err(ControlError::Config(e)) if e.field == "swing.laws.damping"));
}

#[test]
fn standing_torques_carry_the_weight_within_the_limits() {
    let model = RobotModel::go2();
    let m = standing();
    // Ask for the height the robot stands at, so the MPC only has to hold it.
    let com_height = m.base_position.z + model.composite_inertia(&m.q).com.z;
    let config = ControllerConfig { body_height: com_height, ..ControllerConfig::default() };
    let mut c = LocomotionController::new(&model, config, GaitId::Trot).unwrap();
    let tau = c.tick(&m, &Terrain::flat()).unwrap();
    for (t, limit) in tau.iter().zip(model.effort_limits()) {
        assert!(t.abs() <= limit);
    }
    // Recover each foot's force from its torques: τ − τ_gravity = −Jᵀ f.
    let g = Vector3::new(0.0, 0.0, -9.81);
    let mut total = Vector3::zeros();
    for leg in 0..4 {
        let k = model.leg_kinematics(leg, m.leg_q(leg));
        let t = Vector3::new(tau[3 * leg], tau[3 * leg + 1], tau[3 * leg + 2]) - model.leg_gravity_torques(leg, m.leg_q(leg), &g);
        let f = -(k.jacobian.transpose().try_inverse().unwrap() * t);
        assert!(f.z > 10.0, "leg {leg} pushes down on the ground: {f}");
        total += f;
    }
    let weight = model.total_mass() * 9.81;
    assert!((total.z - weight).abs() / weight < 0.05, "the feet carry {:.1} N of {:.1} N", total.z, weight);
}

/// A trot's swing legs under the joint law, closed in the tick or left to the motor drivers: at the
/// measured state the drivers apply exactly the tick's torques; stance legs stay torques; the swing
/// legs' commands carry their targets and gains, and away from the measurement they pull back
/// towards the target (the feedback the drivers close on their own encoders).
#[test]
fn a_swing_pd_on_the_motors_applies_the_ticks_torques_at_the_measured_state() {
    use quadgait_control::{Mode, SwingConfig, SwingLaw};
    use quadgait_model::MotorCommand;
    let model = RobotModel::go2();
    let m = standing();
    let controller = |on_motors: bool| {
        let swing = SwingConfig { laws: [SwingLaw::JOINT; 5], on_motors, ..SwingConfig::default() };
        let mut c = LocomotionController::new(&model, ControllerConfig { swing, ..ControllerConfig::default() }, GaitId::Trot).unwrap();
        c.set_mode(Mode::Locomote);
        c
    };
    let (mut in_tick, mut on_motors) = (controller(false), controller(true));
    let mut swung = 0;
    for k in 0..150 {
        let mut s = m;
        s.time = k as f64 * 0.001;
        let tau = in_tick.tick(&s, &Terrain::flat()).unwrap();
        let commands: [MotorCommand; 12] = on_motors.tick_motors(&s, &Terrain::flat()).unwrap();
        let contacts = on_motors.telemetry().contacts;
        for i in 0..12 {
            let at = commands[i].torque_at(s.q[i], s.qd[i]);
            assert!((at - tau[i]).abs() < 1e-9, "tick {k}, joint {i}: {at} on the motors, {} in the tick", tau[i]);
            let swing = contacts[i / 3] == quadgait_gait_core::Contact::Swing;
            assert_eq!(commands[i].kp > 0.0, swing, "tick {k}, joint {i}: gains only on swing legs");
            if swing && commands[i].kp > 0.0 {
                swung += 1;
                assert!(commands[i].torque_at(s.q[i] + 0.05, s.qd[i]) < at, "a joint ahead of the measurement is pulled back");
            }
        }
    }
    assert!(swung > 100, "the trot swung legs in 150 ticks ({swung} joint-ticks)");
}
