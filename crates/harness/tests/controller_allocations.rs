//! The runtime is real-time safe: after start-up, a period of a study's runtime (the estimator, the
//! scheduler, swing legs, torques, the MPC's data update) allocates nothing on the heap. With the default solver per contact pattern this
//! holds in steady locomotion once the cache holds the gait's patterns (a gait transition meets new
//! patterns, and setting up a solver allocates); with the MPC's fixed structure it holds through gait
//! transitions too. The one exception is inside Clarabel 0.11.1: its
//! profiling timers rebuild a small nested map (404 B, freed in the same call) in every `solve`, which
//! cannot be switched off from outside; a period with an MPC solve therefore makes exactly one
//! allocation, a period without makes none. Counted by a global allocator around each `Runtime::step`
//! only (the plant between periods is not the robot's software). One test in this binary: the counter is global.

use std::sync::atomic::Ordering;

use quadgait_control::InlineMpc;
use quadgait_gait_core::GaitId;
use quadgait_harness::{study_runtime, Plant, RapierPlant, RapierPlantConfig, Spawn, TrialConfig};
use quadgait_model::{home_pose, RobotModel};
use quadgait_runtime::{DriveCommand, Runtime, RuntimeState};

#[path = "support/counting.rs"]
mod counting;
use counting::{Counting, ALLOCATIONS, COUNTING};

#[global_allocator]
static GLOBAL: Counting = Counting;

/// A study's robot: the plant spawned standing and the runtime of the trial `config`, its MPC inline.
struct Robot {
    plant: RapierPlant,
    runtime: Runtime,
    state: RuntimeState,
    mpc: InlineMpc,
    periods: u64,
}

impl Robot {
    fn new(model: &RobotModel, config: &TrialConfig) -> Robot {
        let plant_config = RapierPlantConfig { sim: config.sim, sensors: config.sensors, seed: 0, imu_position: config.estimator.imu_position };
        let plant = RapierPlant::new(model, &config.terrain, &plant_config, Spawn::Standing { q: home_pose(), x: 0.0, y: 0.0, yaw: 0.0 }).unwrap();
        let runtime = Runtime::new(model, study_runtime(config)).unwrap();
        let state = RuntimeState::new(&runtime, None).unwrap();
        let mpc = InlineMpc::new(runtime.config().controller.mpc).unwrap();
        Robot { plant, runtime, state, mpc, periods: 0 }
    }

    /// One period; the allocations inside the runtime's step, and whether it solved the MPC.
    fn period(&mut self) -> (usize, bool) {
        let frame = self.plant.read();
        let solves = self.state.controller().stats().mpc_solves;
        let dt = self.runtime.config().period;
        let sample = (self.periods > 0).then_some(dt);
        ALLOCATIONS.store(0, Ordering::SeqCst);
        COUNTING.store(true, Ordering::SeqCst);
        let commands = *self.runtime.step(&mut self.state, &frame, dt, 0.0, sample, &mut self.mpc);
        COUNTING.store(false, Ordering::SeqCst);
        let n = ALLOCATIONS.load(Ordering::SeqCst);
        self.plant.actuate(&commands);
        self.plant.step().expect("a step");
        self.periods += 1;
        assert!(self.state.fault().is_none(), "{:?}", self.state.fault());
        (n, self.state.controller().stats().mpc_solves > solves)
    }

    fn time(&self) -> f64 {
        self.plant.truth().time
    }

    fn request_gait(&mut self, gait: GaitId) {
        self.runtime.drive(&mut self.state, &DriveCommand { gait: Some(gait), ..DriveCommand::default() }).unwrap();
    }
}

/// Allocations inside the runtime's periods over `periods` periods: (on periods without an MPC
/// solve, the most on any period with one).
fn allocations_in_periods(robot: &mut Robot, periods: usize) -> (usize, usize) {
    let (mut without_solve, mut most_with_solve) = (0, 0);
    for _ in 0..periods {
        let (n, solved) = robot.period();
        if solved {
            most_with_solve = most_with_solve.max(n);
        } else {
            without_solve += n;
        }
    }
    (without_solve, most_with_solve)
}

/// Clarabel 0.11.1's allocations per `solve` (its timers; see the module docs).
const CLARABEL_TIMER_ALLOCATIONS: usize = 1;

#[test]
fn a_runtime_period_allocates_nothing_after_start_up() {
    let model = RobotModel::go2();
    let mut config = TrialConfig::new(GaitId::Trot, 1.0, "flat".parse().unwrap());
    config.duration = 1.0;
    let mut robot = Robot::new(&model, &config);
    // Start-up: stand, start trotting, trot for a second (the trot's patterns fill the solver cache).
    while robot.time() < 3.0 {
        robot.period();
    }
    let budget = (0, CLARABEL_TIMER_ALLOCATIONS);
    assert_eq!(allocations_in_periods(&mut robot, 2000), budget, "steady trot");
    robot.request_gait(GaitId::Bound);
    allocations_in_periods(&mut robot, 2000);
    assert_eq!(allocations_in_periods(&mut robot, 2000), budget, "steady bound");
    assert!(robot.plant.truth().base_position.z > 0.2, "still up");

    // The fixed structure: one solver, set up on the first solve; every transition is free.
    let mut config = TrialConfig::new(GaitId::Trot, 1.0, "flat".parse().unwrap());
    config.duration = 1.0;
    config.controller.mpc.fixed_structure = true;
    let mut robot = Robot::new(&model, &config);
    // The first period sets the solver up; by 1 s the stand is over and the trot has started.
    while robot.time() < 1.0 {
        robot.period();
    }
    assert_eq!(allocations_in_periods(&mut robot, 2000), budget, "the speed ramp and the first trot strides");
    for gait in [GaitId::Bound, GaitId::Trot, GaitId::TrotRun, GaitId::Trot, GaitId::Bound, GaitId::Trot] {
        robot.request_gait(gait);
        assert_eq!(allocations_in_periods(&mut robot, 1500), budget, "the transition to {gait} and its gait");
    }
    assert!(robot.plant.truth().base_position.z > 0.2, "still up");
}
