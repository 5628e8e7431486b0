//! [`MujocoPlant`]: Unitree's MuJoCo Go2 as a plant. The motor commands go through Unitree's driver law
//! on the MJCF's joint sensors (crates/sim-mujoco); the sensor frame is the MJCF's own IMU and joint
//! sensors through the Go2's sensor errors ([`SimulatedSensors::read_ideal`], the same models as the
//! Rapier plant's), at LowState's precision. The referee reads MuJoCo's state; the motors' electrical
//! power is the Go2 motor model's ([`MotorParameters::electrical_power`]) of MuJoCo's torques and joint
//! speeds, so that both engines' electrical CoT are costed alike.

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use quadgait_estimation::JointReading;
use quadgait_model::{FootContact, MotorCommand, RobotModel, RobotState, Terrain, JOINT_COUNT, LEG_COUNT};
use quadgait_runtime::SensorFrame;
use quadgait_sim_mujoco::{MujocoConfig, MujocoError, MujocoSim};
use quadgait_sim_rapier::actuator::MotorPower;
use quadgait_sim_rapier::{SimConfig, SimError};

use crate::physics::{Engine, Physics};
use crate::plant::{frame_of, lying_pose, Plant, Spawn};
use crate::robot_sensors::{IdealImu, SensorConfig, SimulatedSensors};

/// Unitree's MuJoCo Go2 with the Go2's simulated sensor errors.
pub struct MujocoPlant {
    sim: MujocoSim,
    model: RobotModel,
    sensors: SimulatedSensors,
    commands: [MotorCommand; JOINT_COUNT],
    clamped: u16,
    /// The motor model that costs the torques (hip, thigh, calf) and its regeneration share.
    motors: [quadgait_sim_rapier::MotorParameters; 3],
    regeneration: f64,
    friction: [(f64, f64); JOINT_COUNT],
}

/// An engine error as the plant seam reports it.
fn sim_error(e: MujocoError) -> SimError {
    match e {
        MujocoError::Diverged { time } => SimError::Diverged { time },
        MujocoError::InvalidCommand { joint, field, value } => SimError::InvalidCommand { joint: joint_name(joint), field, value },
        MujocoError::Config { field, reason } => SimError::Config { field, reason },
        other => SimError::Terrain(other.to_string()),
    }
}

/// The Go2's name of joint `i` (canonical order: `FR_hip`, …).
fn joint_name(i: usize) -> String {
    quadgait_runtime::JOINT_NAMES.get(i).map_or_else(|| format!("joint {i}"), |n| (*n).to_string())
}

impl MujocoPlant {
    /// The MuJoCo Go2 on `terrain`, placed as `spawn`: the physics step `sim.dt`, the friction of feet
    /// and ground `sim.friction`, the command delay `sim.actuators.command_delay`; `sim.actuators.motors`
    /// cost the torques. quadgait's `model` draws its links in recordings.
    pub fn new(model: &RobotModel, terrain: &Terrain, sim: &SimConfig, sensors: SensorConfig, seed: u64, spawn: Spawn) -> Result<MujocoPlant, SimError> {
        let config = MujocoConfig { dt: sim.dt, friction: Some(sim.friction), command_delay: sim.actuators.command_delay };
        let mut engine = MujocoSim::new(terrain, config).map_err(sim_error)?;
        match spawn {
            Spawn::Lying => engine.spawn_standing(&lying_pose(), 0.0, 0.0, 0.0),
            Spawn::Standing { q, x, y, yaw } => engine.spawn_standing(&q, x, y, yaw),
        }
        .map_err(sim_error)?;
        // The IMU reads at the MJCF's own `imu` site: no offset to add.
        let sensors = SimulatedSensors::new(sensors, seed, Vector3::zeros());
        let friction = engine.joint_friction();
        Ok(MujocoPlant { sim: engine, model: model.clone(), sensors, commands: [MotorCommand::torque(0.0); JOINT_COUNT], clamped: 0, motors: sim.actuators.motors, regeneration: sim.actuators.regeneration, friction })
    }

    /// The engine.
    pub fn engine(&self) -> &MujocoSim {
        &self.sim
    }

    /// The joints whose torque the control ranges limited in the last step (bit i: joint i).
    pub fn clamped(&self) -> u16 {
        self.clamped
    }

    /// Pushes the base with `impulse` (N·s, world frame) over the next step.
    pub fn apply_base_impulse(&mut self, impulse: &Vector3<f64>) -> Result<(), SimError> {
        self.sim.apply_base_impulse(impulse).map_err(|e| SimError::Push(e.to_string()))
    }
}

impl Plant for MujocoPlant {
    fn read(&mut self) -> SensorFrame {
        let s = self.sim.sensors();
        let forces = if self.sensors.config().foot_forces { self.sim.foot_contacts().map(|c| c.normal_force) } else { [0.0; LEG_COUNT] };
        let imu = IdealImu { orientation: s.orientation, gyroscope: s.gyroscope, accelerometer: s.accelerometer };
        let readings = self.sensors.read_ideal(self.sim.state().time, &imu, &JointReading { q: s.q, qd: s.qd }, &forces);
        frame_of(&readings)
    }

    fn actuate(&mut self, commands: &[MotorCommand; JOINT_COUNT]) {
        self.commands = crate::plant::at_motor_precision(commands);
    }

    fn step(&mut self) -> Result<(), SimError> {
        self.clamped = self.sim.step_commands(&self.commands).map_err(sim_error)?.clamped;
        Ok(())
    }

    fn dt(&self) -> f64 {
        self.sim.config().dt
    }

    fn truth(&self) -> &RobotState {
        self.sim.state()
    }
}

impl Physics for MujocoPlant {
    fn engine(&self) -> Engine {
        Engine::Mujoco
    }
    fn state(&self) -> &RobotState {
        self.sim.state()
    }
    fn terrain(&self) -> &Terrain {
        self.sim.terrain()
    }
    fn model(&self) -> &RobotModel {
        &self.model
    }
    fn dt(&self) -> f64 {
        self.sim.config().dt
    }
    fn gravity(&self) -> f64 {
        self.sim.gravity()
    }
    fn foot_positions(&self) -> [Vector3<f64>; LEG_COUNT] {
        self.sim.foot_positions()
    }
    fn foot_contacts(&self) -> [FootContact; LEG_COUNT] {
        self.sim.foot_contacts()
    }
    /// quadgait's model posed at MuJoCo's base pose and joint angles (MuJoCo's own bodies are Unitree's).
    fn body_poses(&self) -> Vec<Isometry3<f64>> {
        let s = self.sim.state();
        let mut poses = vec![Isometry3::identity(); self.model.bodies.len()];
        self.model.body_poses(&Isometry3::from_parts(s.base_position.into(), UnitQuaternion::from(s.base_orientation)), &s.q, &mut poses);
        poses
    }
    fn applied_torques(&self) -> &[f64; JOINT_COUNT] {
        self.sim.applied_torques()
    }
    fn motor_power(&self) -> [MotorPower; JOINT_COUNT] {
        let (tau, qd) = (self.sim.applied_torques(), self.sim.state().qd);
        std::array::from_fn(|i| self.motors[i % 3].electrical_power(tau[i], qd[i], self.regeneration))
    }
    /// The MJCF's joint damping and friction loss at the joint speed: d q̇² + f |q̇|.
    fn friction_power(&self) -> [f64; JOINT_COUNT] {
        let qd = self.sim.state().qd;
        std::array::from_fn(|i| self.friction[i].0 * qd[i] * qd[i] + self.friction[i].1 * qd[i].abs())
    }
    fn non_foot_ground_contact(&self) -> Option<&str> {
        self.sim.non_foot_ground_contact()
    }
}
