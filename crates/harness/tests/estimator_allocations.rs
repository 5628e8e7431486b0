//! The state estimator is real-time safe: an update allocates nothing on the heap, in stance, in
//! swing, with a lost IMU sample and with a rejected measurement. Counted by a global allocator
//! around each `update` only, on the simulated sensors of a trotting Go2. One test in this binary: the
//! counter is global.

use std::sync::atomic::Ordering;

use quadgait_estimation::{EstimatorConfig, EstimatorInput, StartPose, StateEstimator};
use quadgait_gait_core::GaitId;
use quadgait_harness::{SensorConfig, SimulatedSensors, StateSource, TrialConfig, TrialRun};
use quadgait_model::{RobotModel, TerrainSpec};

#[path = "support/counting.rs"]
mod counting;
use counting::{Counting, ALLOCATIONS, COUNTING};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn an_estimator_update_allocates_nothing() {
    let model = RobotModel::go2();
    let mut config = TrialConfig::new(GaitId::Trot, 1.0, TerrainSpec::Flat).with_state(StateSource::GroundTruth);
    config.duration = 1.0;
    let mut run = TrialRun::new(&model, config.clone()).unwrap();
    let estimator_config = EstimatorConfig::default();
    let mut sensors = SimulatedSensors::new(SensorConfig::default(), 0, estimator_config.imu_offset());
    let forces = |run: &TrialRun| run.sim().foot_contacts().map(|c| c.normal_force);
    let first = sensors.read(run.sim().state(), &forces(&run), 9.81);
    let start = StartPose { position: run.sim().state().base_position, imu: first.imu.unwrap(), joints: first.joints };
    let mut estimator = StateEstimator::new(&model, estimator_config, &start).unwrap();
    let (mut updates, mut allocations) = (0, 0);
    for tick in 0..2500 {
        assert!(run.step().unwrap());
        let mut frame = sensors.read(run.sim().state(), &forces(&run), 9.81);
        if tick % 500 == 7 {
            frame.imu = None; // a lost sample
        }
        if tick % 500 == 11 {
            frame.joints.q[5] += 0.3; // an encoder spike: a gated measurement
        }
        let trust = run.controller().schedule_contact_trust();
        let input = EstimatorInput { dt: 0.001, imu: frame.imu, joints: frame.joints, contact_trust: trust };
        ALLOCATIONS.store(0, Ordering::SeqCst);
        COUNTING.store(true, Ordering::SeqCst);
        let result = estimator.update(&input).map(|e| e.velocity);
        COUNTING.store(false, Ordering::SeqCst);
        result.unwrap();
        allocations += ALLOCATIONS.load(Ordering::SeqCst);
        updates += 1;
    }
    let stats = estimator.stats();
    assert!(stats.imu_missing == 5 && stats.position_rejected + stats.velocity_rejected + stats.contact_vetoed > 0, "{stats:?}");
    assert_eq!(allocations, 0, "{allocations} allocations in {updates} updates");
}
