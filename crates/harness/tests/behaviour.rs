//! A study runs the runtime's behaviour it is given: the studies' own, or the daemon's (a walk begun
//! as a trot, the body carried lower at a walk's speed).

use quadgait_gait_core::GaitId;
use quadgait_harness::{Behaviour, TrialConfig, TrialRun};
use quadgait_model::{RobotModel, TerrainSpec};

/// A walk at 0.5 m/s for 3 s after the stand under `behaviour`: the gaits walked (gait, walk time)
/// and the mean true base height over the last second.
fn walk(behaviour: Behaviour) -> (Vec<(GaitId, f64)>, f64) {
    let model = RobotModel::go2();
    let mut config = TrialConfig::new(GaitId::Walk, 0.5, TerrainSpec::Flat);
    config.behaviour = behaviour;
    let end = config.stand_time + 3.0;
    let mut run = TrialRun::new(&model, config).unwrap();
    let (mut heights, mut n) = (0.0, 0);
    while run.sim().state().time < end {
        assert!(run.step().unwrap(), "{behaviour}: {:?}", run.fall());
        let s = run.sim().state();
        if s.time > end - 1.0 {
            heights += s.base_position.z;
            n += 1;
        }
    }
    (run.runtime_state().telemetry().gaits_walked.iter().collect(), heights / f64::from(n))
}

#[test]
fn the_daemons_behaviour_begins_a_walk_as_a_trot_and_carries_the_body_lower() {
    let (study, study_height) = walk(Behaviour::STUDY);
    let (daemon, daemon_height) = walk(Behaviour::DAEMON);
    // The studies' own: the walk from the start (after the transition from the start gait).
    assert_eq!(study.iter().map(|g| g.0).collect::<Vec<_>>(), [GaitId::Walk], "{study:?}");
    assert!(study[0].1 < 1.0, "{study:?}");
    // The daemon's: trotted for the first second of walking, then walked.
    assert_eq!(daemon.iter().map(|g| g.0).collect::<Vec<_>>(), [GaitId::Trot, GaitId::Walk], "{daemon:?}");
    assert!(daemon[0].1 < 0.1 && daemon[1].1 >= 1.0, "{daemon:?}");
    // At 0.5 m/s the daemon carries the COM at 0.31 m, the studies at the controller's 0.34 m.
    let lower = study_height - daemon_height;
    assert!((0.02..0.04).contains(&lower), "the body {lower:.3} m lower ({study_height:.3} against {daemon_height:.3} m)");
}
