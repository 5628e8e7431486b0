//! The go2 actuator model against independent references: the analytic knee with an armature,
//! Pinocchio's articulated-body algorithm with `model.armature`, the envelope's no-load speed, friction
//! that holds and breaks away, I²R by hand, the command delay, determinism and bad parameters.

use nalgebra::Isometry3;
use quadgait_model::{home_pose, MotorCommand, RobotModel, Terrain, JOINT_COUNT};
use quadgait_sim_rapier::{ActuatorConfig, Actuators, MotorParameters, SimConfig, SimError, Simulator};

fn go2() -> RobotModel {
    RobotModel::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/go2/go2.urdf")).unwrap()
}

/// Go2 actuators without friction or delay: only the envelope and the armature act.
fn frictionless() -> ActuatorConfig {
    let mut a = ActuatorConfig { command_delay: 0.0, ..ActuatorConfig::go2() };
    for m in &mut a.motors {
        m.viscous = 0.0;
        m.coulomb = 0.0;
    }
    a
}

/// The robot floating 1 m up in zero gravity at `q`, at rest.
fn floating(model: &RobotModel, actuators: ActuatorConfig, q: &[f64; JOINT_COUNT]) -> Simulator {
    let config = SimConfig { gravity: 0.0, actuators, ..SimConfig::default() };
    let mut sim = Simulator::new(model, &Terrain::flat(), config).unwrap();
    sim.spawn(&Isometry3::translation(0.0, 0.0, 1.0), q).unwrap();
    sim
}

#[test]
fn an_armature_adds_to_the_analytic_knee_inertia() {
    // The heavy test quadruped: base, hips and thighs of 10 t, so a knee torque only turns the calf.
    // I_link = 0.001 + 0.2 · 0.1² = 0.003 kg·m².
    let model = heavy();
    for armature in [0.0, 0.003, 0.0165] {
        let mut actuators = frictionless();
        actuators.motors[0].armature = 0.0;
        actuators.motors[1].armature = 0.0;
        actuators.motors[2].armature = armature;
        let mut sim = floating(&model, actuators, &[0.0; 12]);
        let mut cmd = [0.0; 12];
        cmd[2] = 0.3;
        let steps = 20;
        for _ in 0..steps {
            sim.step(&cmd).unwrap();
        }
        let alpha = sim.state().qd[2] / (steps as f64 * 0.001);
        let expected = 0.3 / (0.003 + armature);
        // Measured within 2e-5 of the analytic value.
        assert!((alpha - expected).abs() / expected < 1e-3, "armature {armature}: α = {alpha:.2}, analytic {expected:.2}");
    }
}

/// The Pinocchio reference of scripts/armature_reference.py: FR joint angles every 10 ms.
struct Reference {
    torques: Vec<(String, f64)>,
    with: Vec<(String, Vec<f64>)>,
    without: Vec<(String, Vec<f64>)>,
}

fn reference() -> Reference {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/armature_reference.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let series = |case: &str| v[case].as_object().unwrap().iter().map(|(k, s)| (k.clone(), s.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect())).collect();
    Reference {
        torques: v["torque"].as_object().unwrap().iter().map(|(k, t)| (k.clone(), t.as_f64().unwrap())).collect(),
        with: series("with_armature"),
        without: series("without_armature"),
    }
}

/// Runs the reference's torques for 0.1 s and returns, per reference joint (hip, thigh, calf), the
/// largest error of the joint's travel from its start against the reference's, relative to the
/// reference's final travel.
fn relative_errors(actuators: ActuatorConfig, against: &[(String, Vec<f64>)], torques: &[(String, f64)]) -> [f64; 3] {
    let model = go2();
    let mut sim = floating(&model, actuators, &home_pose());
    let names = sim.joint_names().to_vec();
    let index = |name: &str| names.iter().position(|n| n == name).unwrap();
    let mut tau = [0.0; JOINT_COUNT];
    for (name, t) in torques {
        tau[index(name)] = *t;
    }
    let mut worst = [0.0f64; 3];
    let start = *sim.state();
    for k in 1..=100 {
        sim.step(&tau).unwrap();
        if k % 10 == 0 {
            for (name, series) in against {
                let i = index(name);
                let travel = sim.state().q[i] - start.q[i];
                let expected = series[k / 10] - series[0];
                let scale = (series.last().unwrap() - series[0]).abs();
                worst[i % 3] = worst[i % 3].max((travel - expected).abs() / scale);
            }
        }
    }
    worst
}

#[test]
fn the_floating_go2_moves_as_pinocchio_says_with_and_without_armature() {
    let r = reference();
    let ideal = ActuatorConfig::ideal();
    // Rapier's maximal coordinates against Pinocchio's reduced ones, the same model both ways.
    let without = relative_errors(ideal, &r.without, &r.torques);
    assert!(without.iter().all(|e| *e < 0.02), "ideal actuators vs Pinocchio without armature: errors {without:?}");
    // Ignoring the armature is far off the reference with it (hip, thigh, calf)...
    let ignored = relative_errors(ideal, &r.with, &r.torques);
    assert!(ignored.iter().all(|e| *e > 1.0), "without the armature the errors are only {ignored:?}");
    // ...and the go2 actuators' armature correction comes within 3 % (measured 0.04 % at the hip,
    // 0.09 % at the thigh, 2.0 % at the knee).
    let with = relative_errors(frictionless(), &r.with, &r.torques);
    assert!(with.iter().all(|e| *e < 0.03), "go2 actuators vs Pinocchio with armature: errors {with:?}");
}

fn heavy() -> RobotModel {
    RobotModel::from_urdf_file(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/heavy_quadruped.urdf")).unwrap()
}

/// The knee of the heavy test quadruped (its thigh 10 t, so the knee is a free joint) with the Go2's
/// knee motor under a constant full torque from −2.5 rad: its largest speed, and at every step the
/// applied torque against the envelope at the step's starting speed.
#[test]
fn a_free_joint_under_full_torque_reaches_and_never_exceeds_the_no_load_speed() {
    let actuators = ActuatorConfig { command_delay: 0.0, ..ActuatorConfig::go2() };
    let m = actuators.motors[2];
    let mut q = [0.0; JOINT_COUNT];
    q[2] = -2.5;
    let mut sim = floating(&heavy(), actuators, &q);
    let mut tau = [0.0; JOINT_COUNT];
    tau[2] = 100.0;
    let mut peak: f64 = 0.0;
    let mut half_speed_checked = false;
    for _ in 0..150 {
        let qd0 = sim.state().qd[2];
        let report = sim.step(&tau).unwrap();
        let expected = m.available_torque(1.0, qd0);
        assert_eq!(report.applied[2], expected, "at {qd0:.2} rad/s");
        assert!(report.clamped & 0b100 != 0);
        if qd0 > 0.5 * m.no_load_speed && !half_speed_checked {
            // At half speed the Go2 motor still has its full torque (the voltage line crosses the current
            // limit at 79 % of the no-load speed).
            assert_eq!(report.applied[2], m.peak_torque);
            half_speed_checked = true;
        }
        peak = peak.max(sim.state().qd[2]);
    }
    // Steady state where the envelope meets the friction: stall (1 − ω/ω₀) = b ω + F_c.
    let steady = (m.stall_torque() - m.coulomb) / (m.stall_torque() / m.no_load_speed + m.viscous);
    assert!(half_speed_checked);
    assert!(peak <= m.no_load_speed, "peak {peak} rad/s beyond the no-load speed");
    assert!((peak - steady).abs() / steady < 0.01, "peak {peak:.3} rad/s, steady state {steady:.3}");
    // The envelope itself: full torque to the crossing, then the voltage line, nothing beyond ω₀, and
    // braking always at the current limit.
    let crossing = m.no_load_speed * (1.0 - m.peak_torque / m.stall_torque());
    assert_eq!(m.available_torque(1.0, 0.5 * crossing), m.peak_torque);
    let between = 0.5 * (crossing + m.no_load_speed);
    assert!((m.available_torque(1.0, between) - m.stall_torque() * (1.0 - between / m.no_load_speed)).abs() < 1e-12);
    assert_eq!(m.available_torque(1.0, 1.1 * m.no_load_speed), 0.0);
    assert_eq!(m.available_torque(-1.0, 1.1 * m.no_load_speed), m.peak_torque);
    // A torque held at the envelope and sent as LowCmd's f32 is at the envelope, not limited; asked
    // for beyond it, it is.
    let at = m.available_torque(1.0, between);
    let sent = f64::from((at * (1.0 + 1e-7)) as f32).max(f64::from(at as f32));
    assert!(sent > at, "{sent} rounds above {at}");
    assert_eq!(m.limit(sent, between), (sent.min(at), false), "{sent} against the envelope's {at}");
    assert_eq!(m.limit(1.01 * at, between), (at, true));
    assert_eq!(m.limit(-1.01 * m.peak_torque, 0.0), (-m.peak_torque, true));
}

/// The knee of the floating robot under a constant torque for 0.5 s: how far it moved.
fn knee_travel_under(torque: f64) -> f64 {
    let model = go2();
    let mut sim = floating(&model, ActuatorConfig { command_delay: 0.0, ..ActuatorConfig::go2() }, &home_pose());
    let mut tau = [0.0; JOINT_COUNT];
    tau[2] = torque;
    let start = sim.state().q[2];
    for _ in 0..500 {
        sim.step(&tau).unwrap();
    }
    sim.state().q[2] - start
}

#[test]
fn a_joint_loaded_below_its_friction_does_not_creep_and_breaks_away_above_it() {
    let coulomb = MotorParameters::GO2[2].coulomb;
    let held = knee_travel_under(0.75 * coulomb);
    assert!(held.abs() < 1e-4, "{:.2} N·m below friction moved the knee {held:e} rad", 0.75 * coulomb);
    let free = knee_travel_under(1.5 * coulomb);
    assert!(free > 0.05, "{:.2} N·m above friction moved the knee only {free:e} rad", 1.5 * coulomb);
}

#[test]
fn a_static_stand_draws_the_copper_loss_computed_by_hand() {
    let model = go2();
    let config = SimConfig { actuators: ActuatorConfig::go2(), ..SimConfig::default() };
    let mut sim = Simulator::new(&model, &Terrain::flat(), config).unwrap();
    sim.spawn_standing(&home_pose(), 0.0, 0.0).unwrap();
    let hold: [MotorCommand; JOINT_COUNT] = std::array::from_fn(|i| MotorCommand { tau: 0.0, q: home_pose()[i], qd: 0.0, kp: 60.0, kd: 5.0 });
    for _ in 0..3000 {
        sim.step_commands(&hold).unwrap();
    }
    // By hand: I = τ / (N K_t) with K_t = 28.8 V / (30.1 rad/s · 6.33) and N = 6.33, 6.33, 12.13;
    // R = K_t² / 0.307².
    let kt = 28.8 / (30.1 * 6.33);
    let r = kt * kt / (0.307 * 0.307);
    let gear = [6.33, 6.33, 6.33 * 45.43 / 23.7];
    let by_hand: f64 = sim.applied_torques().iter().enumerate().map(|(i, t)| (t / (gear[i % 3] * kt)).powi(2) * r).sum();
    let electrical: f64 = sim.motor_power().iter().map(|p| p.electrical).sum();
    let mechanical: f64 = sim.motor_power().iter().map(|p| p.mechanical.abs()).sum();
    let net_mechanical: f64 = sim.motor_power().iter().map(|p| p.mechanical).sum();
    // Measured: 17.8 W of copper loss (the knees hold 6.6–7.9 N·m), 5e-5 W of motion.
    assert!(by_hand > 5.0, "a standing Go2 dissipates only {by_hand} W");
    assert!(mechanical < 1e-3 * by_hand, "standing still, yet {mechanical} W of mechanical power");
    assert!((electrical - net_mechanical - by_hand).abs() < 1e-9 * by_hand, "electrical {electrical} W − mechanical {net_mechanical} W ≠ Σ I²R by hand {by_hand} W");
}

#[test]
fn a_command_step_acts_after_the_configured_delay() {
    let model = go2();
    for (delay, steps) in [(0.0, 0usize), (0.002, 2), (0.005, 5)] {
        let mut sim = floating(&model, ActuatorConfig { command_delay: delay, ..ActuatorConfig::go2() }, &home_pose());
        let mut tau = [0.0; JOINT_COUNT];
        for k in 0..10 {
            tau[2] = if k >= 3 { 1.0 } else { 0.0 };
            let report = sim.step(&tau).unwrap();
            let expected = if k >= 3 + steps { 1.0 } else { 0.0 };
            assert_eq!(report.applied[2], expected, "delay {delay} s, step {k}");
        }
    }
}

#[test]
fn go2_runs_repeat_bit_for_bit() {
    let model = go2();
    let run = || {
        let config = SimConfig { actuators: ActuatorConfig::go2(), ..SimConfig::default() };
        let mut sim = Simulator::new(&model, &Terrain::parse("slope:12").unwrap(), config).unwrap();
        sim.spawn_standing(&home_pose(), 0.0, 0.0).unwrap();
        let mut energy = 0.0;
        for k in 0..1500 {
            let s = *sim.state();
            let cmd: [MotorCommand; JOINT_COUNT] = std::array::from_fn(|i| MotorCommand { tau: (k as f64 * 0.01).sin(), q: home_pose()[i], qd: 0.0, kp: 40.0, kd: 2.0 });
            sim.step_commands(&cmd).unwrap();
            energy += sim.motor_power().iter().map(|p| p.electrical).sum::<f64>() * 0.001;
            assert!(s.is_finite());
        }
        (*sim.state(), energy)
    };
    let (a, ea) = run();
    let (b, eb) = run();
    assert_eq!(a.q, b.q);
    assert_eq!(a.base_position, b.base_position);
    assert_eq!(ea.to_bits(), eb.to_bits());
}

#[test]
fn bad_actuator_parameters_are_named_errors() {
    let model = go2();
    let field_of = |actuators: ActuatorConfig| match Simulator::new(&model, &Terrain::flat(), SimConfig { actuators, ..SimConfig::default() }) {
        Err(SimError::Config { field, .. }) => field,
        Err(e) => panic!("unexpected error {e}"),
        Ok(_) => panic!("accepted"),
    };
    let mut a = ActuatorConfig::go2();
    a.motors[2].armature = -0.01;
    assert_eq!(field_of(a), "actuators.calf.armature");
    let mut a = ActuatorConfig::go2();
    a.motors[0].coulomb = -0.2;
    assert_eq!(field_of(a), "actuators.hip.coulomb");
    let mut a = ActuatorConfig::go2();
    a.motors[1].viscous = f64::NAN;
    assert_eq!(field_of(a), "actuators.thigh.viscous");
    assert_eq!(field_of(ActuatorConfig { regeneration: 1.2, ..ActuatorConfig::go2() }), "actuators.regeneration");
    assert_eq!(field_of(ActuatorConfig { command_delay: 0.0015, ..ActuatorConfig::go2() }), "actuators.command_delay");
    assert_eq!(field_of(ActuatorConfig { command_delay: -0.001, ..ActuatorConfig::go2() }), "actuators.command_delay");
    let message = Simulator::new(&model, &Terrain::flat(), SimConfig { actuators: ActuatorConfig { command_delay: 0.0015, ..ActuatorConfig::go2() }, ..SimConfig::default() }).err().unwrap().to_string();
    assert!(message.contains("not a whole number of 0.001 s steps"), "{message}");
    // A negative gain in a command is refused by name.
    let mut sim = Simulator::new(&model, &Terrain::flat(), SimConfig { actuators: ActuatorConfig::go2(), ..SimConfig::default() }).unwrap();
    let mut cmd = [MotorCommand::default(); JOINT_COUNT];
    cmd[4].kd = -1.0;
    match sim.step_commands(&cmd) {
        Err(SimError::InvalidCommand { joint, field, .. }) => assert_eq!((joint.as_str(), field), ("FL_thigh_joint", "kd")),
        other => panic!("{other:?}"),
    }
    assert_eq!("go2".parse::<Actuators>().unwrap(), Actuators::Go2);
    assert!("real".parse::<Actuators>().unwrap_err().contains("expected ideal or go2"));
}
