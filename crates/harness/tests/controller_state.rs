//! The controller as model + state: a restored controller continues bit-identically, and what it knows
//! of the ground is only what it is given (a level plane and flat terrain give the same torques).

use quadgait_control::{Command, LocomotionController, Mode};
use quadgait_gait_core::GaitId;
use quadgait_harness::{TrialConfig, TrialRun};
use quadgait_model::{Ground, GroundPlane, RobotModel, RobotState, Terrain, TerrainSpec};

/// The states of a simulated 1 m/s trot that starts at 0.2 s, tick by tick for `ticks` ticks.
fn trot_states(ticks: usize) -> Vec<RobotState> {
    let mut config = TrialConfig::new(GaitId::Trot, 1.0, TerrainSpec::Flat);
    config.stand_time = 0.2;
    let mut run = TrialRun::new(&RobotModel::go2(), config).unwrap();
    let mut states = Vec::new();
    for _ in 0..ticks {
        states.push(*run.sim().state());
        assert!(run.step().unwrap(), "the trot fell");
    }
    states
}

fn walking_controller(model: &RobotModel) -> LocomotionController {
    let mut c = LocomotionController::new(model, Default::default(), GaitId::Trot).unwrap();
    c.set_mode(Mode::Locomote);
    c.set_command(Command::forward(1.0));
    c
}

#[test]
fn a_restored_controller_continues_bit_identically() {
    let model = RobotModel::go2();
    let states = trot_states(1500);
    let ground = Terrain::flat();
    let mut c = walking_controller(&model);
    for s in &states[..700] {
        c.tick(s, &ground).unwrap();
    }
    c.request_gait(GaitId::TrotRun).unwrap(); // a transition in flight at the snapshot
    let snapshot = c.snapshot();
    let first: Vec<[f64; 12]> = states[700..].iter().map(|s| c.tick(s, &ground).unwrap()).collect();
    assert_ne!(c.snapshot(), snapshot, "the ticks changed the state");
    c.restore(&snapshot).unwrap();
    let again: Vec<[f64; 12]> = states[700..].iter().map(|s| c.tick(s, &ground).unwrap()).collect();
    assert_eq!(first, again, "the same controller, restored");
    // Another controller of the same model, given the snapshot, continues the same way too.
    let mut other = LocomotionController::from_model(c.model().clone(), GaitId::Walk).unwrap();
    other.restore(&snapshot).unwrap();
    let elsewhere: Vec<[f64; 12]> = states[700..].iter().map(|s| other.tick(s, &ground).unwrap()).collect();
    assert_eq!(first, elsewhere, "a fresh controller, restored");
    assert_eq!(other.scheduler().gait(), c.scheduler().gait());
}

#[test]
fn the_controller_knows_the_ground_only_from_its_input() {
    let model = RobotModel::go2();
    let states = trot_states(800);
    let (mut on_terrain, mut on_plane) = (walking_controller(&model), walking_controller(&model));
    for s in &states {
        assert_eq!(on_terrain.tick(s, &Terrain::flat()).unwrap(), on_plane.tick(s, &GroundPlane::LEVEL).unwrap());
    }
    // A ground given as a 10° incline changes where the swing feet are placed and what the body is held at.
    let incline = GroundPlane { incline: 10f64.to_radians(), ..GroundPlane::LEVEL };
    let (mut on_incline, mut on_flat) = (walking_controller(&model), walking_controller(&model));
    let differs = states.iter().any(|s| on_incline.tick(s, &incline).unwrap() != on_flat.tick(s, &Terrain::flat()).unwrap());
    assert!(differs);
    assert!(incline.height(1.0, 0.0) > 0.17);
}
