//! The swing law per gait: trot-run, whose legs lift off stretched far behind, swings them by the joint
//! law, and keeps its feet where the Cartesian law trips it: a 2.5 m/s trot-run from level ground onto
//! a 12° climb, the corner at three places in the stride (Go2 motors, estimated state: the default
//! world; the ground estimate knows the climb only once a foot stands on it).

use quadgait_control::SwingLaw;
use quadgait_gait_core::GaitId;
use quadgait_harness::{TrialConfig, TrialRun};
use quadgait_model::RobotModel;

/// Whether trot-run at 2.5 m/s stays up over the corner `corner` m ahead with swing law `law`.
fn crosses(model: &RobotModel, corner: f64, law: SwingLaw) -> bool {
    let mut config = TrialConfig::new(GaitId::TrotRun, 2.5, format!("sections:{corner}/0,40/12").parse().unwrap());
    config.duration = 6.0;
    config.seed = 1;
    config.controller.swing.laws[GaitId::TrotRun.index()] = law;
    TrialRun::new(model, config).unwrap().run_to_end().unwrap().success
}

#[test]
fn trot_run_climbs_onto_a_slope_at_speed_with_the_joint_law_where_the_cartesian_law_trips() {
    let model = RobotModel::go2();
    let corners = [8.0, 8.6, 9.2];
    let default = quadgait_control::ControllerConfig::default().swing.law(GaitId::TrotRun);
    assert_eq!(default, SwingLaw::JOINT, "trot-run swings by the joint law by default");
    for corner in corners {
        assert!(crosses(&model, corner, default), "trot-run fell at the corner {corner} m ahead with the joint law");
    }
    // Why: the Cartesian law falls at most of these corners (all three when this was written).
    let cartesian = corners.iter().filter(|&&c| crosses(&model, c, SwingLaw::Cartesian)).count();
    assert!(cartesian < 2, "the Cartesian law crossed {cartesian} of 3 corners: the joint law's reason is gone (docs/locomotion.md)");
}
