//! A plant: a simulated robot behind the interface the runtime drives a real one through. It takes one
//! motor command per joint (Unitree's MotorCmd: tau, q, dq, kp, kd, applied by the motor drivers at
//! every physics step) and gives the robot's sensor frame (Unitree's LowState: IMU, encoders, foot
//! forces). [`RapierPlant`] is quadgait's Rapier Go2 with its motors and its simulated sensors.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use quadgait_model::{MotorCommand, RobotModel, RobotState, Terrain, TerrainSpec, JOINT_COUNT, LEG_COUNT};
use quadgait_runtime::SensorFrame;
use quadgait_sim_rapier::{SimConfig, SimError, Simulator};

use crate::robot_sensors::{SensorConfig, SensorReadings, SimulatedSensors};

/// A simulated robot: physics, actuators and sensors.
pub trait Plant {
    /// The sensors' frame now. Each call is one reading (it draws the sensors' noise once).
    fn read(&mut self) -> SensorFrame;
    /// Hands the motors their commands; the drivers hold them until the next.
    fn actuate(&mut self, commands: &[MotorCommand; JOINT_COUNT]);
    /// One physics step with the commands held.
    fn step(&mut self) -> Result<(), SimError>;
    /// The physics step (s).
    fn dt(&self) -> f64;
    /// The true state, for the referee (never the runtime's).
    fn truth(&self) -> &RobotState;
}

/// How the robot is placed at the start.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Spawn {
    /// Lying on its belly, legs folded (unitree_mujoco's `stand_go2.py` stand-down pose), as a Go2 is
    /// switched on.
    Lying,
    /// Standing on its feet in the joint pose `q`, the base at (x, y) turned by `yaw` (rad).
    Standing {
        /// Joint angles (rad, canonical order).
        q: [f64; JOINT_COUNT],
        /// Base position on the ground (m).
        x: f64,
        /// Base position on the ground (m).
        y: f64,
        /// Heading (rad).
        yaw: f64,
    },
}

/// The lying pose's leg (hip, thigh, calf; rad): unitree_mujoco's `stand_go2.py` stand-down pose.
const LYING_LEG: [f64; 3] = [0.0473455, 1.22187, -2.44375];

/// The lying pose of all four legs (the right legs' hips mirrored).
pub fn lying_pose() -> [f64; JOINT_COUNT] {
    std::array::from_fn(|i| if (i / 3) % 2 == 0 && i % 3 == 0 { -LYING_LEG[0] } else { LYING_LEG[i % 3] })
}

/// What a [`RapierPlant`] simulates.
#[derive(Clone, Copy, Debug)]
pub struct RapierPlantConfig {
    /// The simulator (its actuators: the Go2's motors or ideal ones).
    pub sim: SimConfig,
    /// The robot's sensors.
    pub sensors: SensorConfig,
    /// Seed of the sensors' noise.
    pub seed: u64,
    /// Where the IMU sits in the base frame (m).
    pub imu_position: [f64; 3],
}

/// quadgait's Rapier Go2: the simulator, its motors, and the Go2's simulated sensors. Its frames carry
/// what a Go2's LowState does, at LowState's precision (f32, the foot forces in whole units), and the
/// commands reach the motors at MotorCmd's (f32): a run in process and a run through LowState and
/// LowCmd ([`quadgait-sim-serve`]) see and do the same, bit for bit.
///
/// [`quadgait-sim-serve`]: https://docs.rs/quadgait-sim-serve
pub struct RapierPlant {
    sim: Simulator,
    sensors: SimulatedSensors,
    commands: [MotorCommand; JOINT_COUNT],
    clamped: u16,
}

impl RapierPlant {
    /// The robot of `model` on `terrain`, placed as `spawn`, the motors without a command.
    pub fn new(model: &RobotModel, terrain: &TerrainSpec, config: &RapierPlantConfig, spawn: Spawn) -> Result<RapierPlant, SimError> {
        let mut sim = Simulator::new(model, &Terrain::new(terrain), config.sim)?;
        match spawn {
            Spawn::Lying => sim.spawn_standing(&lying_pose(), 0.0, 0.0)?,
            Spawn::Standing { q, x, y, yaw } => {
                sim.spawn_standing(&q, x, y)?;
                if yaw != 0.0 {
                    let mut base: Isometry3<f64> = sim.state().base_pose();
                    base.rotation = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw) * base.rotation;
                    sim.spawn(&base, &q)?;
                }
            }
        }
        let sensors = SimulatedSensors::new(config.sensors, config.seed, Vector3::from(config.imu_position));
        Ok(RapierPlant { sim, sensors, commands: [MotorCommand::torque(0.0); JOINT_COUNT], clamped: 0 })
    }

    /// The simulator (the referee's truth, contacts, motor power).
    pub fn simulator(&self) -> &Simulator {
        &self.sim
    }

    /// The simulator, for what happens to the robot from outside (pushes, slippery patches).
    pub fn simulator_mut(&mut self) -> &mut Simulator {
        &mut self.sim
    }

    /// The joints whose torque the motors limited in the last physics step (bit i: joint i).
    pub fn clamped(&self) -> u16 {
        self.clamped
    }

    /// The commands the motors hold.
    pub fn commands(&self) -> &[MotorCommand; JOINT_COUNT] {
        &self.commands
    }
}

/// `v` at f32's precision.
fn f32_precision(v: f64) -> f64 {
    f64::from(v as f32)
}

/// The commands as MotorCmd carries them (f32).
pub(crate) fn at_motor_precision(commands: &[MotorCommand; JOINT_COUNT]) -> [MotorCommand; JOINT_COUNT] {
    commands.map(|c| MotorCommand { tau: f32_precision(c.tau), q: f32_precision(c.q), qd: f32_precision(c.qd), kp: f32_precision(c.kp), kd: f32_precision(c.kd) })
}

/// The sensor frame LowState carries of `readings`: f32's precision, the foot forces in whole units.
pub(crate) fn frame_of(readings: &SensorReadings) -> SensorFrame {
    let mut frame = SensorFrame::default();
    // The IMU holds its last sample between samples: a reading always has one.
    if let Some(imu) = readings.imu {
        let q = imu.orientation.quaternion();
        frame.quaternion = [q.w, q.i, q.j, q.k].map(f32_precision);
        frame.gyroscope = [imu.gyroscope.x, imu.gyroscope.y, imu.gyroscope.z].map(f32_precision);
        frame.accelerometer = [imu.accelerometer.x, imu.accelerometer.y, imu.accelerometer.z].map(f32_precision);
    }
    frame.q = readings.joints.q.map(f32_precision);
    frame.qd = readings.joints.qd.map(f32_precision);
    if let Some(f) = readings.foot_forces {
        frame.foot_force = f.map(|n| n.round().clamp(0.0, f64::from(i16::MAX)));
    }
    frame
}

impl Plant for RapierPlant {
    fn read(&mut self) -> SensorFrame {
        let truth = *self.sim.state();
        let forces = if self.sensors.config().foot_forces { self.sim.foot_contacts().map(|c| c.normal_force) } else { [0.0; LEG_COUNT] };
        let readings = self.sensors.read(&truth, &forces, self.sim.config().gravity);
        frame_of(&readings)
    }

    fn actuate(&mut self, commands: &[MotorCommand; JOINT_COUNT]) {
        self.commands = at_motor_precision(commands);
    }

    fn step(&mut self) -> Result<(), SimError> {
        self.clamped = self.sim.step_commands(&self.commands)?.clamped;
        Ok(())
    }

    fn dt(&self) -> f64 {
        self.sim.config().dt
    }

    fn truth(&self) -> &RobotState {
        self.sim.state()
    }
}
