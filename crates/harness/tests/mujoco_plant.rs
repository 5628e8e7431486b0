//! The MuJoCo plant behind the runtime, beside the Rapier one: the Go2 stands 20 s and trots 1 m/s for
//! 20 s on both engines; a MuJoCo trial names its engine and friction and is the same bit for bit
//! from the same seed.
#![cfg(feature = "mujoco")]

use quadgait_gait_core::GaitId;
use quadgait_harness::{Engine, TrialConfig, TrialRun};
use quadgait_model::{RobotModel, TerrainSpec};

const ENGINES: [Engine; 2] = [Engine::Rapier, Engine::Mujoco];

#[test]
fn the_go2_stands_20_s_on_both_engines() {
    let model = RobotModel::go2();
    for engine in ENGINES {
        let mut config = TrialConfig::new(GaitId::Trot, 0.0, TerrainSpec::Flat).on_engine(engine);
        config.stand_time = 25.0;
        let mut run = TrialRun::new(&model, config).unwrap();
        let start = run.sim().state().base_position;
        while run.sim().state().time < 20.0 {
            assert!(run.step().unwrap(), "{engine}: fell standing at t = {:.2} s", run.sim().state().time);
        }
        let s = *run.sim().state();
        let (roll, pitch, _) = s.roll_pitch_yaw();
        // The controller holds its body height (0.34 m) at the centre of mass, about 1–2 cm below the
        // base's origin on either model.
        let height = run.config.controller.body_height;
        assert!((s.base_position.z - height - 0.015).abs() < 0.015, "{engine}: the base at {:.3} m for a body height of {height} m", s.base_position.z);
        assert!(roll.abs() < 0.03 && pitch.abs() < 0.05, "{engine}: roll {roll:.3}, pitch {pitch:.3}");
        let drift = (s.base_position - start).xy().norm();
        assert!(drift < 0.05, "{engine}: drifted {drift:.3} m standing");
        assert!(run.sim().foot_contacts().iter().all(|c| c.in_contact), "{engine}: a foot off the ground");
    }
}

#[test]
fn the_go2_trots_1_m_s_for_20_s_on_both_engines_and_the_outcome_names_the_engine() {
    let model = RobotModel::go2();
    for engine in ENGINES {
        let mut config = TrialConfig::new(GaitId::Trot, 1.0, TerrainSpec::Flat).on_engine(engine);
        config.seed = 3;
        config.duration = 20.0;
        let outcome = quadgait_harness::run_trial(&model, config.clone()).unwrap();
        assert!(outcome.success, "{engine}: {:?}", outcome.fall_reason);
        assert!((outcome.mean_speed - 1.0).abs() < 0.1, "{engine}: {:.3} m/s", outcome.mean_speed);
        assert_eq!(outcome.engine, engine);
        assert_eq!(outcome.friction, engine.default_friction());
        assert!(outcome.cot > 0.2 && outcome.cot < 1.5 && outcome.cot_electrical > outcome.cot, "{engine}: CoT {} / {}", outcome.cot, outcome.cot_electrical);
        if engine == Engine::Mujoco {
            let again = quadgait_harness::run_trial(&model, config).unwrap();
            assert_eq!((again.cot.to_bits(), again.final_position), (outcome.cot.to_bits(), outcome.final_position), "the same seed, the same trial");
        }
    }
}

#[test]
fn a_mujoco_trial_steps_2_ms_in_its_model_s_friction_or_the_one_given() {
    let model = RobotModel::go2();
    let mut config = TrialConfig::new(GaitId::Trot, 1.0, TerrainSpec::Flat).on_engine(Engine::Mujoco);
    config.duration = 1.0;
    assert_eq!((config.sim.dt, config.sim.friction), (0.002, 0.4));
    config.sim.friction = 0.8;
    let outcome = quadgait_harness::run_trial(&model, config).unwrap();
    assert_eq!(outcome.friction, 0.8);
}
