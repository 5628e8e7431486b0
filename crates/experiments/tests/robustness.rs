//! The locomotion under faults a real robot meets: a shove from the side, slippery ground.
//! (Simulation-heavy: run in an optimised profile, as scripts/test does.)

use std::sync::atomic::AtomicBool;

use quadgait_gait_core::GaitId;
use quadgait_model::RobotModel;
use quadgait_experiments::robustness::{largest_recovered_push, PushTrial};
use quadgait_harness::{Actuators, run_trial, TrialConfig, TrialRun};

#[test]
fn a_trot_at_1_m_s_recovers_from_a_10_n_s_lateral_push() {
    let model = RobotModel::go2();
    let trial = PushTrial::new(GaitId::Trot, 1.0, "flat".parse().unwrap());
    let config = trial.config(10.0).unwrap();
    let push_time = config.push.unwrap().time;
    // Watch the lateral velocity around the push: it jumps, then the controller brings it back.
    let mut peak: f64 = 0.0;
    let mut at_end = f64::NAN;
    let run = TrialRun::new(&model, config).unwrap();
    let (outcome, _) = run
        .run_observed(&AtomicBool::new(false), &mut |r, last| {
            let s = r.sim().state();
            if s.time >= push_time && s.time < push_time + 0.1 {
                peak = peak.max(s.base_linear_velocity.y);
            }
            if last {
                at_end = s.base_linear_velocity.y;
            }
        })
        .unwrap();
    assert!(outcome.success, "fell: {:?}", outcome.fall_reason);
    assert!(peak > 0.4, "the push shoves the robot sideways (peak {peak:.2} m/s)");
    assert!(at_end.abs() < 0.15, "3 s later it walks straight again (lateral {at_end:.2} m/s)");
    assert!((outcome.mean_speed - 1.0).abs() < 0.1, "mean speed {:.3}", outcome.mean_speed);
}

#[test]
fn the_largest_recovered_lateral_push_is_found_and_a_harder_one_fells_the_robot() {
    let model = RobotModel::go2();
    let trial = PushTrial::new(GaitId::Trot, 1.0, "flat".parse().unwrap());
    let search = largest_recovered_push(&model, &trial, 40.0, 2.0).unwrap();
    eprintln!("largest recovered lateral push at 1 m/s: {:.1} N·s ({:?})", search.largest_recovered, search.tried);
    assert!(search.largest_recovered >= 10.0, "recovers from at least 10 N·s");
    let failed = search.smallest_failed.expect("40 N·s (2.5 m/s sideways) is too much");
    assert!(failed - search.largest_recovered <= 2.0 + 1e-9);
    assert!(!trial.run(&model, failed).unwrap().success);
    assert!(trial.run(&model, f64::NAN).is_err());
}

#[test]
fn a_trot_crosses_from_mu_0_8_to_mu_0_4_at_its_speed() {
    let model = RobotModel::go2();
    for (gait, speed) in [(GaitId::Trot, 1.0), (GaitId::Walk, 0.5), (GaitId::TrotRun, 1.6)] {
        let mut config = TrialConfig::new(gait, speed, "friction-change:at=3,mu=0.4".parse().unwrap());
        config.duration = 8.0;
        let o = run_trial(&model, config).unwrap();
        assert!(o.success, "{gait} at {speed}: {:?}", o.fall_reason);
        assert!(o.final_position[0] > 4.0, "{gait} walked well onto the slippery ground from x = 3 m (x = {:.1} m)", o.final_position[0]);
        assert!((o.mean_speed - speed).abs() < 0.05 * speed, "{gait}: mean speed {:.3}", o.mean_speed);
    }
}

#[test]
fn when_every_mpc_solve_fails_the_balance_fallback_keeps_trotting_and_every_failure_is_counted() {
    let model = RobotModel::go2();
    // The ideal world holds the speed within 0.1 m/s on the fallback; the Go2's motors (friction, the
    // 2 ms delay) slow it to 0.884 m/s (measured), held here within 0.15 m/s.
    for (actuators, tolerance) in [(Actuators::Ideal, 0.1), (Actuators::Go2, 0.15)] {
        let mut config = TrialConfig::new(GaitId::Trot, 1.0, "flat".parse().unwrap()).with_actuators(actuators);
        config.duration = 4.0;
        // One interior-point iteration never converges: every solve fails.
        config.controller.mpc.max_iterations = 1;
        let o = run_trial(&model, config).unwrap();
        assert!(o.success, "{actuators}: fell on the fallback: {:?}", o.fall_reason);
        assert!(o.mpc_solves > 0 && o.mpc_failures == o.mpc_solves, "{} of {} solves failed", o.mpc_failures, o.mpc_solves);
        let ticks = (o.sim_time / 0.001).round() as u64;
        assert_eq!(o.fallback_ticks, ticks, "every tick ran without a plan");
        assert!((o.mean_speed - 1.0).abs() < tolerance, "{actuators}: mean speed {:.3} on the fallback", o.mean_speed);
    }
    // With the MPC working, nothing falls back.
    let mut normal = TrialConfig::new(GaitId::Trot, 1.0, "flat".parse().unwrap());
    normal.duration = 1.0;
    let o = run_trial(&model, normal).unwrap();
    assert_eq!((o.mpc_failures, o.fallback_ticks), (0, 0));
}

#[test]
fn a_simulation_that_diverges_ends_the_trial_as_failed_with_the_reason() {
    let model = RobotModel::go2();
    let mut config = PushTrial::new(GaitId::Trot, 1.0, "flat".parse().unwrap()).config(0.0).unwrap();
    // An absurd shove: the state leaves the finite numbers within a few ticks.
    config.push = Some(quadgait_harness::Push { time: config.push.unwrap().time, impulse: [0.0, 1e300, -1e300] });
    let outcome = run_trial(&model, config).expect("a failed trial, not an error");
    assert!(!outcome.success);
    let reason = outcome.fall_reason.unwrap();
    assert!(reason.contains("diverged") || reason.contains("non-finite"), "{reason}");
    assert_eq!((outcome.cot, outcome.stb), (quadgait_metrics::FAILED_COT, quadgait_metrics::FAILED_STB));
}
