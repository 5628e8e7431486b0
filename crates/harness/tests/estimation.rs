//! The controller on estimated state: what the estimator's numbers are on a standing, a trotting and a
//! climbing Go2, what the simulated IMU reads where the answer is known, and how the estimate and the
//! robot bear the faults a real robot meets. Trials here use the Go2's motors and simulated sensors.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use quadgait_gait_core::GaitId;
use quadgait_harness::{EncoderSpike, FootSlip, ImuDropout, LateContact, SensorConfig, SimulatedSensors, StateSource, TrialConfig, TrialRun};
use quadgait_model::{home_pose, Ground, RobotModel, Terrain, TerrainSpec};
use quadgait_sim_rapier::{SimConfig, Simulator};

/// Runs `config`, returning the outcome and the largest velocity error after `from` (s).
fn run_with_max_error(model: &RobotModel, config: TrialConfig, from: f64) -> (quadgait_harness::TrialOutcome, f64) {
    let run = TrialRun::new(model, config).unwrap();
    let mut worst: f64 = 0.0;
    let never = std::sync::atomic::AtomicBool::new(false);
    let (outcome, _) = run
        .run_observed(&never, &mut |r, _| {
            let e = r.estimate().expect("estimated state");
            if r.sim().state().time > from {
                worst = worst.max((e.velocity - r.sim().state().base_linear_velocity).norm());
            }
        })
        .unwrap();
    (outcome, worst)
}

#[test]
fn the_accelerometer_reads_gravity_at_rest_and_nothing_in_free_fall() {
    // An independent reference: a body at rest reads +g up, one in free fall reads 0 (the specific
    // force), both in the IMU frame; the robot dropped from 1 m with its joints limp falls freely.
    let model = RobotModel::go2();
    let mut sim = Simulator::new(&model, &Terrain::flat(), SimConfig::default()).unwrap();
    let tilted = UnitQuaternion::from_euler_angles(0.2, -0.1, 0.7);
    sim.spawn(&Isometry3::from_parts(Translation3::new(0.0, 0.0, 1.5), tilted), &home_pose()).unwrap();
    let mut sensors = SimulatedSensors::new(SensorConfig::PERFECT, 0, Vector3::new(-0.02557, 0.0, 0.04232));
    let mut last = None;
    for _ in 0..100 {
        sim.step(&[0.0; 12]).unwrap();
        last = sensors.read(sim.state(), &[0.0; 4], 9.81).imu;
    }
    let imu = last.unwrap();
    assert!(imu.accelerometer.norm() < 0.05, "free fall reads {}", imu.accelerometer);
    let rotation = sim.state().base_orientation;
    assert!(rotation.angle_to(&imu.orientation) < 1e-9, "perfect attitude");

    let mut sim = Simulator::new(&model, &Terrain::flat(), SimConfig::default()).unwrap();
    sim.spawn_standing(&home_pose(), 0.0, 0.0).unwrap();
    let mut sensors = SimulatedSensors::new(SensorConfig::PERFECT, 0, Vector3::new(-0.02557, 0.0, 0.04232));
    // A still base: two reads of the same state.
    sensors.read(sim.state(), &[0.0; 4], 9.81);
    let imu = sensors.read(sim.state(), &[0.0; 4], 9.81).imu.unwrap();
    let up = sim.state().base_orientation.inverse() * Vector3::new(0.0, 0.0, 9.81);
    assert!((imu.accelerometer - up).norm() < 1e-9, "{} against {up}", imu.accelerometer);
}

#[test]
fn standing_for_a_minute_the_estimate_stays_put() {
    // Target: |v| within 0.02 m/s of zero and the position within 5 cm over 60 s of standing (from
    // 1 s on: the spawn drops the robot onto its feet, and it settles, truly moving, in the first).
    let model = RobotModel::go2();
    let mut config = TrialConfig::new(GaitId::Trot, 0.0, TerrainSpec::Flat);
    config.stand_time = 60.0;
    config.duration = 0.1;
    let mut run = TrialRun::new(&model, config).unwrap();
    let start = run.sim().state().base_position;
    let (mut v_max, mut p_max): (f64, f64) = (0.0, 0.0);
    while run.sim().state().time < 60.0 {
        assert!(run.step().unwrap(), "{:?}", run.fall());
        let e = run.estimate().unwrap();
        if run.sim().state().time < 1.0 {
            continue;
        }
        v_max = v_max.max(e.velocity.norm());
        p_max = p_max.max((e.position - run.sim().state().base_position).norm()).max((e.position - start).xy().norm());
    }
    println!("standing 60 s: |v| ≤ {v_max:.4} m/s, position error ≤ {:.1} mm", 1e3 * p_max);
    assert!(v_max < 0.02, "velocity estimate reached {v_max} m/s");
    assert!(p_max < 0.05, "position estimate strayed {p_max} m");
}

#[test]
fn a_trot_at_1_m_s_over_20_m_is_estimated_within_the_targets() {
    // Targets: velocity RMSE ≤ 0.08 m/s, position drift ≤ 3 % of the distance over 20 m.
    let model = RobotModel::go2();
    let mut config = TrialConfig::new(GaitId::Trot, 1.0, TerrainSpec::Flat);
    config.duration = 19.0;
    let outcome = TrialRun::new(&model, config).unwrap().run_to_end().unwrap();
    assert!(outcome.success, "{:?}", outcome.fall_reason);
    assert_eq!(outcome.state, StateSource::Estimated);
    let e = outcome.estimation.unwrap();
    println!("trot 1 m/s, {:.1} m: {e:?}", outcome.total_distance);
    assert!(outcome.total_distance > 20.0);
    assert!(e.velocity_rmse <= 0.08, "velocity RMSE {}", e.velocity_rmse);
    assert!(e.position_drift_percent <= 3.0, "drift {} %", e.position_drift_percent);
    assert!(e.height_rmse < 0.01 && e.attitude_rmse < 0.5 && e.incline_rmse < 1.0, "{e:?}");
    assert!((outcome.mean_speed - 1.0).abs() < 0.05, "the robot tracks its command on the estimate: {}", outcome.mean_speed);
}

#[test]
fn the_incline_estimate_settles_within_1_5_degrees_a_second_after_the_feet_reach_the_slope() {
    // A 12° slope from x = 2 m; the rear feet (0.19 m behind the base) reach it when the base is at
    // x ≈ 2.25 m; from a second later the incline along the heading is within 1.5° of 12°.
    let model = RobotModel::go2();
    let course = TerrainSpec::FlatSlope { flat: 2.0, length: 6.0, deg: 12.0 };
    let mut config = TrialConfig::new(GaitId::Trot, 0.8, course);
    config.duration = 8.0;
    let mut run = TrialRun::new(&model, config).unwrap();
    let mut reached: Option<f64> = None;
    let mut checked = 0;
    let mut worst: f64 = 0.0;
    while run.sim().state().base_position.x < 7.0 {
        assert!(run.step().unwrap(), "{:?}", run.fall());
        let s = *run.sim().state();
        let feet = run.sim().foot_positions();
        if reached.is_none() && feet.iter().all(|f| f.x > 2.0) {
            reached = Some(s.time);
        }
        if let Some(t) = reached
            && s.time > t + 1.0
        {
            let yaw = s.roll_pitch_yaw().2;
            let incline = run.ground_estimate().unwrap().incline_along(yaw);
            let truth = (run.sim().terrain().incline(s.base_position.x, 0.0).tan() * yaw.cos()).atan();
            worst = worst.max((incline - truth).abs().to_degrees());
            checked += 1;
        }
    }
    println!("12° slope: incline within {worst:.2}° from 1 s after all feet reached it ({checked} ticks)");
    assert!(checked > 2000);
    assert!(worst < 1.5, "incline error {worst}°");
}

/// A trot at 1 m/s with `faults` applied; asserts it walks on with a bounded velocity error.
fn fault_trial(name: &str, apply: impl FnOnce(&mut TrialConfig), bound: f64) -> quadgait_harness::EstimationErrors {
    let model = RobotModel::go2();
    let mut config = TrialConfig::new(GaitId::Trot, 1.0, TerrainSpec::Flat);
    config.duration = 5.0;
    apply(&mut config);
    let (outcome, worst) = run_with_max_error(&model, config, 3.0);
    let e = outcome.estimation.unwrap();
    println!("{name}: worst velocity error {worst:.3} m/s after the fault; {e:?}");
    assert!(outcome.success, "{name}: {:?}", outcome.fall_reason);
    assert!((outcome.mean_speed - 1.0).abs() < 0.1, "{name}: mean speed {}", outcome.mean_speed);
    assert!(worst < bound, "{name}: velocity error reached {worst} m/s");
    assert!(e.velocity_rmse < 0.08, "{name}: {e:?}");
    e
}

#[test]
fn a_foot_slipping_on_ice_is_gated_and_the_robot_walks_on() {
    // 0.3 s of μ = 0.05 under the front-right foot.
    let e = fault_trial("foot slip", |c| c.faults.foot_slip = Some(FootSlip { time: 4.0, duration: 0.3, leg: 0, friction: 0.05 }), 0.3);
    assert!(e.stats.velocity_rejected + e.stats.position_rejected + e.stats.contact_vetoed > 0, "the slip was not seen");
}

#[test]
fn lost_imu_samples_are_bridged() {
    // 20 ms without the IMU (10 of its 500 Hz samples).
    let e = fault_trial("IMU dropout", |c| c.faults.imu_dropout = Some(ImuDropout { time: 4.0, samples: 20 }), 0.2);
    assert_eq!(e.stats.imu_missing, 20);
}

#[test]
fn an_encoder_spike_is_gated() {
    // The front-left knee reads 0.3 rad off for one sample.
    let e = fault_trial("encoder spike", |c| c.faults.encoder_spike = Some(EncoderSpike { time: 4.0, joint: 5, size: 0.3 }), 0.2);
    assert!(e.stats.position_rejected + e.stats.velocity_rejected + e.stats.contact_vetoed > 0, "the spike went through");
}

#[test]
fn a_contact_declared_before_the_foot_lands_is_caught() {
    // The schedule trusts the rear-left foot 60 ms before it lands (a late contact).
    let e = fault_trial("late contact", |c| c.faults.late_contact = Some(LateContact { time: 4.0, leg: 3, lead: 0.06 }), 0.2);
    assert!(e.stats.contact_vetoed + e.stats.velocity_rejected > 0, "the moving foot was trusted");
}

#[test]
fn estimated_trials_repeat_bit_for_bit_and_refuse_bad_sensor_settings() {
    let model = RobotModel::go2();
    let short = || {
        let mut c = TrialConfig::new(GaitId::Trot, 1.0, TerrainSpec::Flat);
        c.duration = 1.0;
        c
    };
    let a = TrialRun::new(&model, short()).unwrap().run_to_end().unwrap();
    let b = TrialRun::new(&model, short()).unwrap().run_to_end().unwrap();
    assert_eq!(a.final_position, b.final_position);
    assert_eq!(a.estimation.unwrap().velocity_rmse.to_bits(), b.estimation.unwrap().velocity_rmse.to_bits());
    let mut bad = short();
    bad.sensors.gyroscope_noise = -1.0;
    match TrialRun::new(&model, bad) {
        Err(quadgait_harness::TrialError::Config(e)) => assert_eq!(e.field, "sensors.gyroscope_noise"),
        other => panic!("accepted: {:?}", other.err()),
    }
    let mut bad = short();
    bad.estimator.foot_velocity_noise = 0.0;
    match TrialRun::new(&model, bad) {
        Err(quadgait_harness::TrialError::Config(e)) => assert_eq!(e.field, "foot_velocity_noise"),
        other => panic!("accepted: {:?}", other.err()),
    }
    let mut bad = short();
    bad.faults.foot_slip = Some(FootSlip { time: 1.0, duration: 0.1, leg: 7, friction: 0.1 });
    assert!(TrialRun::new(&model, bad).is_err());
}

#[test]
fn on_ground_truth_the_controller_is_given_the_true_state_and_terrain() {
    let model = RobotModel::go2();
    let mut c = TrialConfig::new(GaitId::Trot, 1.0, TerrainSpec::Slope { deg: 12.0 }).with_state(StateSource::GroundTruth);
    c.duration = 0.5;
    let mut run = TrialRun::new(&model, c).unwrap();
    for _ in 0..100 {
        run.step().unwrap();
    }
    assert!(run.estimate().is_none() && run.ground_estimate().is_none());
    let outcome = run.run_to_end().unwrap();
    assert!(outcome.estimation.is_none());
    assert_eq!(outcome.state, StateSource::GroundTruth);
}
