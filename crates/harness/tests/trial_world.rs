//! A trial's world: the actuators it names, the sensors' age, repeatability on the Go2's motors.

use quadgait_gait_core::GaitId;
use quadgait_harness::{Actuators, StateSource, TrialConfig, TrialError, TrialRun};
use quadgait_model::{RobotModel, TerrainSpec};

fn short(gait: GaitId, speed: f64) -> TrialConfig {
    let mut c = TrialConfig::new(gait, speed, TerrainSpec::Flat);
    c.duration = 1.0;
    c
}

#[test]
fn the_controller_reads_the_state_as_old_as_configured() {
    let model = RobotModel::go2();
    for delay in [0.0, 0.001, 0.005] {
        // On the true state: the state the controller is given is the simulator's of (the period's
        // start − delay).
        let mut config = short(GaitId::Trot, 1.0).with_state(StateSource::GroundTruth);
        config.sensor_delay = delay;
        let mut run = TrialRun::new(&model, config).unwrap();
        for _ in 0..20 {
            run.step().unwrap();
        }
        let expected = run.sim().state().time - 0.001 - delay;
        assert!((run.measured().time - expected).abs() < 1e-12, "delay {delay}: read t = {}, expected {expected}", run.measured().time);
        // On estimated state: the encoders the runtime reads are those of the same moment (to their
        // resolution and LowState's precision), while the joints move millimetres of a radian a period.
        let mut config = short(GaitId::Trot, 1.0);
        config.sensor_delay = delay;
        let mut run = TrialRun::new(&model, config).unwrap();
        let mut truth = Vec::new();
        while run.sim().state().time < 1.5 {
            truth.push(run.sim().state().q);
            run.step().unwrap();
        }
        let steps = (delay / 0.001_f64).round() as usize;
        let read = truth[truth.len() - 1 - steps];
        let off = run.measured().q.iter().zip(&read).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let moved = truth[truth.len() - 1].iter().zip(&truth[truth.len() - 2]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        assert!(off < 5e-5 && moved > 5e-4, "delay {delay}: the encoders read {off:.1e} rad from the truth {steps} steps back (the joints moved {moved:.1e} rad in the last step)");
    }
    let mut bad = short(GaitId::Trot, 1.0);
    bad.sensor_delay = 0.0015;
    match TrialRun::new(&model, bad) {
        Err(TrialError::Config(e)) => assert_eq!(e.field, "sensor_delay"),
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("a delay of 1.5 steps was accepted"),
    }
}

#[test]
fn trials_name_their_world_and_repeat_bit_for_bit_on_the_go2_motors() {
    let model = RobotModel::go2();
    let go2 = || TrialRun::new(&model, short(GaitId::TrotRun, 1.5)).unwrap().run_to_end().unwrap();
    let (a, b) = (go2(), go2());
    assert_eq!(a.actuators, Actuators::Go2, "go2 is the default world");
    assert!(a.success);
    assert_eq!(a.cot.to_bits(), b.cot.to_bits());
    assert_eq!(a.cot_electrical.to_bits(), b.cot_electrical.to_bits());
    assert_eq!(a.final_position, b.final_position);
    let ideal = TrialRun::new(&model, short(GaitId::TrotRun, 1.5).with_actuators(Actuators::Ideal)).unwrap().run_to_end().unwrap();
    assert_eq!(ideal.actuators, Actuators::Ideal);
    assert_ne!(ideal.final_position, a.final_position);
    // The Go2's motors lose energy to friction; ideal ones do not.
    assert!(a.motors.friction_energy > 0.0 && ideal.motors.friction_energy == 0.0);
}
