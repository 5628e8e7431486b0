//! The MuJoCo plant is real-time safe: reading its sensors, handing it commands and stepping it
//! allocate nothing on the heap (MuJoCo itself steps in its preallocated arena). Counted by a global
//! allocator around each period only. One test in this binary: the counter is global.
#![cfg(feature = "mujoco")]

use std::sync::atomic::Ordering;

use quadgait_harness::{Plant, Spawn};
use quadgait_model::{home_pose, MotorCommand, RobotModel, Terrain, JOINT_COUNT};

#[path = "support/counting.rs"]
mod counting;
use counting::{Counting, ALLOCATIONS, COUNTING};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn the_mujoco_plant_steps_without_a_heap_allocation() {
    let model = RobotModel::go2();
    let sim = quadgait_harness::ActuatorConfig::go2();
    let mut config = quadgait_sim_rapier::SimConfig { dt: 0.002, friction: 0.4, actuators: sim, ..Default::default() };
    config.actuators.command_delay = 0.002;
    let spawn = Spawn::Standing { q: home_pose(), x: 0.0, y: 0.0, yaw: 0.0 };
    let mut plant = quadgait_harness::MujocoPlant::new(&model, &Terrain::flat(), &config, quadgait_harness::SensorConfig::default(), 1, spawn).unwrap();
    let hold = home_pose().map(|q| MotorCommand { tau: 0.0, q, qd: 0.0, kp: 50.0, kd: 3.5 });
    let mut allocations = 0;
    for tick in 0..2000 {
        let mut commands: [MotorCommand; JOINT_COUNT] = hold;
        commands[1].q += 0.2 * (tick as f64 * 0.01).sin();
        ALLOCATIONS.store(0, Ordering::SeqCst);
        COUNTING.store(true, Ordering::SeqCst);
        let frame = plant.read();
        plant.actuate(&commands);
        let stepped = plant.step();
        COUNTING.store(false, Ordering::SeqCst);
        stepped.unwrap();
        assert!(frame.q.iter().all(|q| q.is_finite()));
        allocations += ALLOCATIONS.load(Ordering::SeqCst);
    }
    assert_eq!(allocations, 0, "{allocations} allocations in 2000 read + actuate + step");
}
