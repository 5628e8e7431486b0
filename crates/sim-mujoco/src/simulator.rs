//! [`MujocoSim`]: Unitree's Go2 in MuJoCo, driven through the Go2's motor-driver law.

use mujoco_rs::prelude::*;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use quadgait_model::{FootContact, Ground, MotorCommand, RobotState, Terrain, JOINT_COUNT, LEG_COUNT, LEG_NAMES};

use crate::scene::scene_xml;
use crate::MujocoError;

/// The joints of a leg, as the MJCF names them after the leg (`FR_hip_joint`, …).
const LEG_JOINTS: [&str; 3] = ["hip", "thigh", "calf"];
/// The largest command delay (physics steps).
const MAX_DELAY: usize = 64;

/// How the MuJoCo Go2 is simulated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MujocoConfig {
    /// Physics step (s). Default 0.002: unitree_mujoco's C++ simulator and the MJCF's own.
    pub dt: f64,
    /// Sliding friction μ of the feet and the ground alike; `None`: the model's (the feet's 0.4, which
    /// decides every contact through their priority 1).
    pub friction: Option<f64>,
    /// Delay from a command to the motors (s): a whole number of physics steps, up to 64. Default 0.
    pub command_delay: f64,
}

impl Default for MujocoConfig {
    fn default() -> Self {
        MujocoConfig { dt: 0.002, friction: None, command_delay: 0.0 }
    }
}

impl MujocoConfig {
    /// Checks every value; the error names the field.
    pub fn validate(&self) -> Result<(), MujocoError> {
        if !(self.dt.is_finite() && self.dt > 0.0 && self.dt <= 0.01) {
            return Err(MujocoError::Config { field: "dt", reason: format!("{} s is outside (0, 0.01]", self.dt) });
        }
        if let Some(mu) = self.friction
            && !(mu.is_finite() && (0.0..=2.0).contains(&mu))
        {
            return Err(MujocoError::Config { field: "friction", reason: format!("{mu} is outside [0, 2]") });
        }
        self.delay_steps()?;
        Ok(())
    }

    /// The command delay in physics steps.
    fn delay_steps(&self) -> Result<usize, MujocoError> {
        let steps = self.command_delay / self.dt;
        if !(self.command_delay.is_finite() && self.command_delay >= 0.0 && (steps - steps.round()).abs() < 1e-6 && steps.round() as usize <= MAX_DELAY) {
            return Err(MujocoError::Config { field: "command_delay", reason: format!("{} s is not a whole number of {} s steps from 0 to {MAX_DELAY}", self.command_delay, self.dt) });
        }
        Ok(steps.round() as usize)
    }
}

/// What the Go2's IMU and joint sensors of the MJCF read (`imu_quat`, `imu_gyro`, `imu_acc` at the
/// `imu` site; `*_pos`, `*_vel` of each joint), as MuJoCo computed them in the last step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorData {
    /// The IMU site's orientation in the world (the base's).
    pub orientation: UnitQuaternion<f64>,
    /// Angular velocity, IMU frame (rad/s).
    pub gyroscope: Vector3<f64>,
    /// Specific force, IMU frame (m/s²).
    pub accelerometer: Vector3<f64>,
    /// Joint angles, canonical order (rad).
    pub q: [f64; JOINT_COUNT],
    /// Joint velocities, canonical order (rad/s).
    pub qd: [f64; JOINT_COUNT],
}

/// What one step did with the commands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// The joints whose torque the actuators' control range limited (bit i: joint i).
    pub clamped: u16,
}

/// Addresses into MuJoCo's arrays, found by name once.
#[derive(Clone, Debug)]
struct Layout {
    /// qpos / qvel address of each joint, canonical order.
    qpos: [usize; JOINT_COUNT],
    qvel: [usize; JOINT_COUNT],
    /// The actuator of each joint and its control range (N·m).
    actuator: [usize; JOINT_COUNT],
    range: [[f64; 2]; JOINT_COUNT],
    /// sensordata addresses: joint angle and speed of each joint, the IMU's three.
    joint_pos: [usize; JOINT_COUNT],
    joint_vel: [usize; JOINT_COUNT],
    imu_quat: usize,
    imu_gyro: usize,
    imu_acc: usize,
    /// The feet's geoms, FR FL RR RL.
    feet: [usize; LEG_COUNT],
    /// Each geom's body (0: the world, i.e. the ground).
    geom_body: Vec<usize>,
    /// The bodies' names.
    body_names: Vec<String>,
    /// The base body.
    base: usize,
}

/// Unitree's Go2 in MuJoCo on a quadgait terrain. Each step applies the motor-driver law of the held
/// commands (tau + kp (q* − q) + kd (dq* − dq) on the MJCF's joint sensors, as Unitree's bridge does),
/// clipped to the actuators' control ranges, then one `mj_step`.
pub struct MujocoSim {
    data: MjData<Box<MjModel>>,
    xml: String,
    config: MujocoConfig,
    terrain: Terrain,
    layout: Layout,
    state: RobotState,
    applied: [f64; JOINT_COUNT],
    /// The commands on their way to the motors, oldest first (the delay's ring).
    delay: Vec<[MotorCommand; JOINT_COUNT]>,
    delay_head: usize,
    /// A push waiting for the next step (N, on the base for one step).
    push: Option<Vector3<f64>>,
}

fn id(model: &MjModel, kind: MjtObjBase, name: &str) -> Result<usize, MujocoError> {
    model.name_to_id(kind, name).ok_or_else(|| MujocoError::Model(format!("the Go2's MJCF has no {kind:?} named '{name}'")))
}

impl Layout {
    fn of(model: &MjModel) -> Result<Layout, MujocoError> {
        let names: Vec<String> = LEG_NAMES.iter().flat_map(|leg| LEG_JOINTS.iter().map(move |j| format!("{leg}_{j}"))).collect();
        let mut layout = Layout {
            qpos: [0; JOINT_COUNT],
            qvel: [0; JOINT_COUNT],
            actuator: [0; JOINT_COUNT],
            range: [[0.0; 2]; JOINT_COUNT],
            joint_pos: [0; JOINT_COUNT],
            joint_vel: [0; JOINT_COUNT],
            imu_quat: 0,
            imu_gyro: 0,
            imu_acc: 0,
            feet: [0; LEG_COUNT],
            geom_body: model.geom_bodyid().iter().map(|&b| b as usize).collect(),
            body_names: (0..model.ffi().nbody as usize).map(|b| model.id_to_name(MjtObjBase::mjOBJ_BODY, b).unwrap_or("").to_string()).collect(),
            base: id(model, MjtObjBase::mjOBJ_BODY, "base_link")?,
        };
        let sensor = |name: &str| id(model, MjtObjBase::mjOBJ_SENSOR, name).map(|s| model.sensor_adr()[s] as usize);
        for (i, name) in names.iter().enumerate() {
            let joint = id(model, MjtObjBase::mjOBJ_JOINT, &format!("{name}_joint"))?;
            layout.qpos[i] = model.jnt_qposadr()[joint] as usize;
            layout.qvel[i] = model.jnt_dofadr()[joint] as usize;
            layout.actuator[i] = id(model, MjtObjBase::mjOBJ_ACTUATOR, name)?;
            layout.range[i] = model.actuator_ctrlrange()[layout.actuator[i]];
            layout.joint_pos[i] = sensor(&format!("{name}_pos"))?;
            layout.joint_vel[i] = sensor(&format!("{name}_vel"))?;
        }
        layout.imu_quat = sensor("imu_quat")?;
        layout.imu_gyro = sensor("imu_gyro")?;
        layout.imu_acc = sensor("imu_acc")?;
        for (leg, name) in LEG_NAMES.iter().enumerate() {
            layout.feet[leg] = id(model, MjtObjBase::mjOBJ_GEOM, name)?;
        }
        if model.jnt_qposadr()[0] != 0 || model.jnt_type()[0] != MjtJoint::mjJNT_FREE {
            return Err(MujocoError::Model("the Go2's first joint is not the base's free joint".into()));
        }
        Ok(layout)
    }
}

impl MujocoSim {
    /// Unitree's Go2 on `terrain`, placed as the MJCF places it (its `home` height, the legs at zero).
    pub fn new(terrain: &Terrain, config: MujocoConfig) -> Result<MujocoSim, MujocoError> {
        config.validate()?;
        let xml = scene_xml(terrain, config.dt, config.friction)?;
        let model = MjModel::from_xml_string(&xml).map_err(|e| MujocoError::Model(e.to_string()))?;
        let layout = Layout::of(&model)?;
        let data = MjData::new(Box::new(model));
        let delay = vec![[MotorCommand::torque(0.0); JOINT_COUNT]; config.delay_steps()? + 1];
        let mut sim = MujocoSim {
            data,
            xml,
            config,
            terrain: terrain.clone(),
            layout,
            state: RobotState {
                time: 0.0,
                base_position: Vector3::zeros(),
                base_orientation: UnitQuaternion::identity(),
                base_linear_velocity: Vector3::zeros(),
                base_angular_velocity: Vector3::zeros(),
                q: [0.0; JOINT_COUNT],
                qd: [0.0; JOINT_COUNT],
            },
            applied: [0.0; JOINT_COUNT],
            delay,
            delay_head: 0,
            push: None,
        };
        sim.data.forward();
        sim.refresh_state();
        Ok(sim)
    }

    /// The scene's MJCF text (the model MuJoCo compiled).
    pub fn xml(&self) -> &str {
        &self.xml
    }

    /// The settings.
    pub fn config(&self) -> &MujocoConfig {
        &self.config
    }

    /// The terrain.
    pub fn terrain(&self) -> &Terrain {
        &self.terrain
    }

    /// The true state after the last step (the base body's frame, velocities in the world frame).
    pub fn state(&self) -> &RobotState {
        &self.state
    }

    /// MuJoCo's full position and velocity (`qpos`, `qvel`), for comparisons with MuJoCo itself.
    pub fn qpos_qvel(&self) -> (&[f64], &[f64]) {
        (self.data.qpos(), self.data.qvel())
    }

    /// The torques the motors applied in the last step (N·m, canonical order).
    pub fn applied_torques(&self) -> &[f64; JOINT_COUNT] {
        &self.applied
    }

    /// Mechanical power of each joint in the last step, τ·q̇ (W).
    pub fn joint_power(&self) -> [f64; JOINT_COUNT] {
        std::array::from_fn(|i| self.applied[i] * self.state.qd[i])
    }

    /// The MJCF's joint damping and friction loss of each joint (N·m·s/rad, N·m), canonical order.
    pub fn joint_friction(&self) -> [(f64, f64); JOINT_COUNT] {
        let m = self.data.model();
        std::array::from_fn(|i| (m.dof_damping()[self.layout.qvel[i]], m.dof_frictionloss()[self.layout.qvel[i]]))
    }

    /// Gravity's magnitude (m/s²): the model's.
    pub fn gravity(&self) -> f64 {
        let g = self.data.model().opt().gravity;
        Vector3::new(g[0], g[1], g[2]).norm()
    }

    /// The feet's centres, world frame (FR FL RR RL).
    pub fn foot_positions(&self) -> [Vector3<f64>; LEG_COUNT] {
        self.layout.feet.map(|g| Vector3::from(self.data.geom_xpos()[g]))
    }

    /// The MJCF's sensors as MuJoCo computed them in the last step.
    pub fn sensors(&self) -> SensorData {
        let s = self.data.sensordata();
        let l = &self.layout;
        let v3 = |a: usize| Vector3::new(s[a], s[a + 1], s[a + 2]);
        SensorData {
            orientation: UnitQuaternion::from_quaternion(Quaternion::new(s[l.imu_quat], s[l.imu_quat + 1], s[l.imu_quat + 2], s[l.imu_quat + 3])),
            gyroscope: v3(l.imu_gyro),
            accelerometer: v3(l.imu_acc),
            q: l.joint_pos.map(|a| s[a]),
            qd: l.joint_vel.map(|a| s[a]),
        }
    }

    /// Places the base at `base` (its frame) with the joints at `q`, at rest.
    pub fn spawn(&mut self, base: &Isometry3<f64>, q: &[f64; JOINT_COUNT]) -> Result<(), MujocoError> {
        if !(base.translation.vector.iter().chain(base.rotation.coords.iter()).chain(q.iter()).all(|v| v.is_finite())) {
            return Err(MujocoError::Spawn("the pose is not finite".into()));
        }
        self.data.reset();
        let r = base.rotation;
        let t = base.translation.vector;
        let qpos = self.data.qpos_mut();
        qpos[..7].copy_from_slice(&[t.x, t.y, t.z, r.w, r.i, r.j, r.k]);
        for (i, &a) in self.layout.qpos.iter().enumerate() {
            qpos[a] = q[i];
        }
        self.applied = [0.0; JOINT_COUNT];
        self.delay.fill([MotorCommand::torque(0.0); JOINT_COUNT]);
        self.push = None;
        self.data.forward();
        self.refresh_state();
        Ok(())
    }

    /// Places the robot with the joints at `q`, the base at (x, y) turned by `yaw`, pitched with the
    /// ground, and lowered until the lowest foot touches it (MuJoCo's own kinematics of the feet).
    pub fn spawn_standing(&mut self, q: &[f64; JOINT_COUNT], x: f64, y: f64, yaw: f64) -> Result<(), MujocoError> {
        let pitch = self.terrain.ground_pitch(x, y);
        let rotation = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw) * UnitQuaternion::from_euler_angles(0.0, pitch, 0.0);
        let mut base = Isometry3::from_parts(Translation3::new(x, y, 1.0), rotation);
        self.spawn(&base, q)?;
        let m = self.data.model();
        let drop = self
            .layout
            .feet
            .iter()
            .map(|&g| {
                let p = self.data.geom_xpos()[g];
                let n = self.terrain.normal(p[0], p[1]);
                let clearance = (p[2] - self.terrain.height(p[0], p[1])) * n.z - m.geom_size()[g][0];
                clearance / n.z
            })
            .fold(f64::INFINITY, f64::min);
        base.translation.vector.z -= drop;
        self.spawn(&base, q)
    }

    /// Pushes the base with `impulse` (N·s, world frame), spread over the next step.
    pub fn apply_base_impulse(&mut self, impulse: &Vector3<f64>) -> Result<(), MujocoError> {
        if !impulse.iter().all(|v| v.is_finite()) {
            return Err(MujocoError::Push(format!("impulse ({}, {}, {}) N·s is not finite", impulse.x, impulse.y, impulse.z)));
        }
        self.push = Some(impulse / self.config.dt);
        Ok(())
    }

    /// One physics step with a command for each joint (canonical order), after the command delay.
    pub fn step_commands(&mut self, commands: &[MotorCommand; JOINT_COUNT]) -> Result<StepReport, MujocoError> {
        for (i, c) in commands.iter().enumerate() {
            if let Some((field, value)) = c.invalid_field() {
                return Err(MujocoError::InvalidCommand { joint: i, field, value });
            }
        }
        self.delay[self.delay_head] = *commands;
        self.delay_head = (self.delay_head + 1) % self.delay.len();
        let acting = self.delay[self.delay_head];
        let sensed = self.sensors();
        let mut clamped = 0u16;
        for (i, command) in acting.iter().enumerate() {
            let tau = command.torque_at(sensed.q[i], sensed.qd[i]);
            let [lo, hi] = self.layout.range[i];
            let applied = tau.clamp(lo, hi);
            if applied != tau {
                clamped |= 1 << i;
            }
            self.applied[i] = applied;
        }
        let ctrl = self.data.ctrl_mut();
        for (i, &a) in self.layout.actuator.iter().enumerate() {
            ctrl[a] = self.applied[i];
        }
        let base = self.layout.base;
        let force = self.push.take().unwrap_or_else(Vector3::zeros);
        self.data.xfrc_applied_mut()[base] = [force.x, force.y, force.z, 0.0, 0.0, 0.0];
        let before = self.state.time;
        self.data.step();
        let time = self.data.ffi().time;
        // MuJoCo resets the data (time back to 0) when the state blows up.
        if time.is_nan() || time <= before || !self.data.qpos().iter().chain(self.data.qvel().iter()).all(|v| v.is_finite()) {
            return Err(MujocoError::Diverged { time: before });
        }
        self.refresh_state();
        Ok(StepReport { clamped })
    }

    /// Contact of each foot (FR FL RR RL) with the ground in the last step.
    pub fn foot_contacts(&self) -> [FootContact; LEG_COUNT] {
        let mut feet = [FootContact::default(); LEG_COUNT];
        for (i, c) in self.data.contact().iter().enumerate() {
            let (g1, g2) = (c.geom1 as usize, c.geom2 as usize);
            for (leg, &foot) in self.layout.feet.iter().enumerate() {
                let sign = if g2 == foot && self.layout.geom_body[g1] == 0 {
                    1.0
                } else if g1 == foot && self.layout.geom_body[g2] == 0 {
                    -1.0
                } else {
                    continue;
                };
                let f = self.data.contact_force(i)[0];
                if f > 0.0 {
                    let n = Vector3::new(c.frame[0], c.frame[1], c.frame[2]) * sign;
                    let contact = &mut feet[leg];
                    contact.in_contact = true;
                    contact.normal_force += f;
                    contact.normal += n * f;
                }
            }
        }
        for c in &mut feet {
            if c.in_contact {
                c.normal = c.normal.normalize();
            }
        }
        feet
    }

    /// The first body other than a foot that touches the ground, if any (a fall).
    pub fn non_foot_ground_contact(&self) -> Option<&str> {
        let l = &self.layout;
        self.data.contact().iter().find_map(|c| {
            let (g1, g2) = (c.geom1 as usize, c.geom2 as usize);
            let robot = match (l.geom_body[g1], l.geom_body[g2]) {
                (0, b) if b != 0 => g2,
                (b, 0) if b != 0 => g1,
                _ => return None,
            };
            (c.dist <= 1e-4 && !l.feet.contains(&robot)).then(|| l.body_names[l.geom_body[robot]].as_str())
        })
    }

    fn refresh_state(&mut self) {
        let (qpos, qvel) = (self.data.qpos(), self.data.qvel());
        let rotation = UnitQuaternion::from_quaternion(Quaternion::new(qpos[3], qpos[4], qpos[5], qpos[6]));
        self.state = RobotState {
            time: self.data.ffi().time,
            base_position: Vector3::new(qpos[0], qpos[1], qpos[2]),
            base_orientation: rotation,
            // The free joint's linear velocity is in the world frame, its angular velocity in the body's.
            base_linear_velocity: Vector3::new(qvel[0], qvel[1], qvel[2]),
            base_angular_velocity: rotation * Vector3::new(qvel[3], qvel[4], qvel[5]),
            q: self.layout.qpos.map(|a| qpos[a]),
            qd: self.layout.qvel.map(|a| qvel[a]),
        };
    }
}
