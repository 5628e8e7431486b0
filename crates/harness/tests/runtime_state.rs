//! The runtime's state is a value: a snapshot taken while walking and put back into the same state
//! (or a fresh one of the same runtime) gives the periods that followed it, bit for bit, on the
//! same readings, through a gait transition and a gait policy's choice.

use quadgait_control::InlineMpc;
use quadgait_gait_core::{GaitId, GaitMap, TerrainClass};
use quadgait_harness::{study_runtime, Plant, RapierPlant, RapierPlantConfig, Spawn, TrialConfig};
use quadgait_model::{home_pose, MotorCommand, RobotModel, JOINT_COUNT};
use quadgait_runtime::{DriveCommand, GaitPolicy, PaperMap, Runtime, RuntimeState, SensorFrame};

fn policy() -> Box<dyn GaitPolicy> {
    let mut map = GaitMap::new(&[0.5, 1.0, 2.0]).unwrap();
    map.insert(TerrainClass::Flat, 0.5, &[GaitId::Trot, GaitId::Trot, GaitId::TrotRun]).unwrap();
    Box::new(PaperMap::new(map, 0.5).unwrap())
}

#[test]
fn a_snapshot_of_the_runtime_gives_the_same_periods_again() {
    let model = RobotModel::go2();
    let config = TrialConfig::new(GaitId::Trot, 1.0, "flat".parse().unwrap());
    let plant_config = RapierPlantConfig { sim: config.sim, sensors: config.sensors, seed: 1, imu_position: config.estimator.imu_position };
    let mut plant = RapierPlant::new(&model, &config.terrain, &plant_config, Spawn::Standing { q: home_pose(), x: 0.0, y: 0.0, yaw: 0.0 }).unwrap();
    let runtime = Runtime::new(&model, study_runtime(&config)).unwrap();
    let dt = runtime.config().period;
    let mpc_config = runtime.config().controller.mpc;
    let mut mpc = InlineMpc::new(mpc_config).unwrap();
    let mut state = RuntimeState::new(&runtime, Some(policy())).unwrap();
    let period = |state: &mut RuntimeState, mpc: &mut InlineMpc, frame: &SensorFrame, first: bool| -> [MotorCommand; JOINT_COUNT] { *runtime.step(state, frame, dt, 0.0, (!first).then_some(dt), mpc) };
    let mut first = true;
    while plant.truth().time < 2.0 {
        let frame = plant.read();
        let c = period(&mut state, &mut mpc, &frame, first);
        first = false;
        plant.actuate(&c);
        plant.step().unwrap();
    }
    // Walking the trot at 1 m/s; from here 2 m/s, where the policy picks the trot-run.
    runtime.drive(&mut state, &DriveCommand { forward: Some(2.0), ..DriveCommand::default() }).unwrap();
    let snapshot = state.snapshot();
    let mpc_after = InlineMpc::new(mpc_config).unwrap();
    let (mut frames, mut commands) = (Vec::new(), Vec::new());
    while plant.truth().time < 4.0 {
        let frame = plant.read();
        let c = period(&mut state, &mut mpc, &frame, false);
        frames.push(frame);
        commands.push(c);
        plant.actuate(&c);
        plant.step().unwrap();
    }
    assert_eq!(state.strategy_switches(), 1, "the policy switched to the trot-run after the snapshot");
    assert_eq!(state.controller().scheduler().gait(), GaitId::TrotRun);
    // The same state put back, and a fresh one restored: the same commands on the same readings.
    let mut fresh = RuntimeState::new(&runtime, Some(policy())).unwrap();
    for (name, p, mut m) in [("restored", &mut state, InlineMpc::new(mpc_config).unwrap()), ("fresh", &mut fresh, mpc_after)] {
        p.restore(&snapshot).unwrap();
        for (k, (frame, c)) in frames.iter().zip(&commands).enumerate() {
            let again = period(p, &mut m, frame, false);
            assert!(again.iter().zip(c).all(|(a, b)| a.tau.to_bits() == b.tau.to_bits() && a.q.to_bits() == b.q.to_bits() && a.kp.to_bits() == b.kp.to_bits()), "{name}: period {k} after the snapshot differs");
        }
        assert_eq!(p.strategy_switches(), 1, "{name}: the policy's state came back with it");
    }
}
