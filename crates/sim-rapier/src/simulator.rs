//! The simulator: spawn, step with joint torques, read the state.

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use quadgait_model::{Ground, MotorCommand, RobotModel, RobotState, Terrain, JOINT_COUNT, LEG_COUNT};
use std::f64::consts::PI;

use rapier3d_f64::dynamics::JointAxesMask;

use crate::actuator::{Actuators, CommandDelay, MotorPower};
use crate::armature::ArmatureTree;
use crate::build::{build, World};
use crate::config::SimConfig;
use crate::error::SimError;
use crate::convert::{pose_from_rapier, pose_to_rapier, rot_from_rapier, vec_from_rapier, vec_to_rapier};

pub use quadgait_model::FootContact;

/// What one step did with the commanded torques.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// The motor torques applied, after the limits (N·m).
    pub applied: [f64; JOINT_COUNT],
    /// Bit i is set if joint i's torque was limited: by its effort limit (ideal actuators) or by the
    /// motor's torque–speed envelope (go2 actuators).
    pub clamped: u16,
}

impl StepReport {
    /// Number of joints clamped this step.
    pub fn clamped_count(&self) -> u32 {
        self.clamped.count_ones()
    }
}

/// Per-joint data the step needs, taken from the model once.
#[derive(Clone, Debug)]
struct JointData {
    parent: usize,
    child: usize,
    /// Rotation of the joint frame in the parent body frame.
    origin_rotation: UnitQuaternion<f64>,
    /// Axis in the child frame.
    axis: Vector3<f64>,
    effort: f64,
    damping: f64,
    /// Velocity limit (rad/s), bounding how far the joint can travel in one step.
    velocity: f64,
}

/// A quadruped in Rapier on a terrain.
pub struct Simulator {
    config: SimConfig,
    world: World,
    joints: Vec<JointData>,
    joint_names: Vec<String>,
    body_names: Vec<String>,
    model: RobotModel,
    terrain: Terrain,
    state: RobotState,
    applied: [f64; JOINT_COUNT],
    clamp_count: u64,
    steps: u64,
    /// Bit i is set while Rapier enforces joint i's position limit.
    limits_active: u16,
    /// Commands on their way to the motors.
    delay: CommandDelay,
    /// The armature's solver, with go2 actuators that have an armature.
    armature: Option<ArmatureTree>,
    /// The leg each body belongs to (`None` for the base).
    body_legs: Vec<Option<usize>>,
    /// The bodies' poses for the armature correction (a buffer reused every step).
    poses: Vec<Isometry3<f64>>,
    /// Each motor's power in the last step.
    power: [MotorPower; JOINT_COUNT],
    /// Power each joint's friction (viscous and Coulomb) dissipated in the last step (W, ≥ 0).
    friction_power: [f64; JOINT_COUNT],
    /// Coulomb friction torque of each joint in the last step (N·m).
    coulomb: [f64; JOINT_COUNT],
}

/// A joint's position limit is handed to Rapier while the joint is within this distance of it (rad).
/// It must exceed the largest travel in one step (30 rad/s × 1 ms = 0.03 rad for the Go2 hips and
/// thighs at dt = 1 ms; twice the velocity limit's travel is used where that is larger). Inactive
/// limits are left out of Rapier because each one costs a constraint row (≈30 % of a step).
const LIMIT_ACTIVATION: f64 = 0.15;

impl Simulator {
    /// Builds the simulator for `model` on `terrain`. The robot starts 1 m above the origin at q = 0;
    /// call [`Simulator::spawn`] or [`Simulator::spawn_standing`].
    pub fn new(model: &RobotModel, terrain: &Terrain, config: SimConfig) -> Result<Simulator, SimError> {
        config.validate()?;
        let world = build(model, terrain, &config)?;
        let joints = model
            .joints
            .iter()
            .map(|j| JointData {
                parent: j.parent,
                child: j.child,
                origin_rotation: j.origin.rotation,
                axis: j.axis.into_inner(),
                effort: j.effort,
                damping: j.damping + config.joint_damping,
                velocity: j.velocity,
            })
            .collect();
        let zero = RobotState {
            time: 0.0,
            base_position: Vector3::zeros(),
            base_orientation: UnitQuaternion::identity(),
            base_linear_velocity: Vector3::zeros(),
            base_angular_velocity: Vector3::zeros(),
            q: [0.0; JOINT_COUNT],
            qd: [0.0; JOINT_COUNT],
        };
        let mut sim = Simulator {
            config,
            world,
            joints,
            joint_names: model.joints.iter().map(|j| j.name.clone()).collect(),
            body_names: model.bodies.iter().map(|b| b.name.clone()).collect(),
            model: model.clone(),
            terrain: terrain.clone(),
            state: zero,
            applied: [0.0; JOINT_COUNT],
            clamp_count: 0,
            steps: 0,
            limits_active: 0,
            delay: CommandDelay::new(config.actuators.delay_steps(config.dt)?),
            poses: Vec::with_capacity(model.bodies.len()),
            body_legs: (0..model.bodies.len()).map(|b| model.legs.iter().position(|l| l.joints.iter().any(|j| model.joints[*j].child == b))).collect(),
            armature: (config.actuators.kind == Actuators::Go2 && config.actuators.motors.iter().any(|m| m.armature > 0.0)).then(|| ArmatureTree::new(model)),
            power: [MotorPower::default(); JOINT_COUNT],
            friction_power: [0.0; JOINT_COUNT],
            coulomb: [0.0; JOINT_COUNT],
        };
        sim.spawn(&Isometry3::translation(0.0, 0.0, 1.0), &[0.0; JOINT_COUNT])?;
        Ok(sim)
    }

    /// The settings in use.
    pub fn config(&self) -> &SimConfig {
        &self.config
    }

    /// The robot model simulated.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// The terrain simulated.
    pub fn terrain(&self) -> &Terrain {
        &self.terrain
    }

    /// Joint names in canonical order.
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// Places the robot at `base` (pose of the base link in the world) with joint angles `q`, at rest,
    /// and resets the clock to 0. The physics world is rebuilt, so nothing of an earlier run (contact
    /// caches, warm starts) carries over: the same spawn and torques give the same run, bit for bit.
    pub fn spawn(&mut self, base: &Isometry3<f64>, q: &[f64; JOINT_COUNT]) -> Result<(), SimError> {
        if !q.iter().all(|v| v.is_finite()) || !base.translation.vector.iter().all(|v| v.is_finite()) {
            return Err(SimError::Spawn("the base pose and the joint angles must be finite".into()));
        }
        if self.steps > 0 {
            self.world = build(&self.model, &self.terrain, &self.config)?;
            self.limits_active = 0;
        }
        let mut poses = vec![Isometry3::identity(); self.model.bodies.len()];
        self.model.body_poses(base, q, &mut poses);
        for (h, pose) in self.world.bodies.iter().zip(&poses) {
            let rb = &mut self.world.physics.bodies[*h];
            rb.set_position(pose_to_rapier(pose), true);
            rb.set_linvel(vec_to_rapier(&Vector3::zeros()), true);
            rb.set_angvel(vec_to_rapier(&Vector3::zeros()), true);
            rb.reset_torques(true);
        }
        self.state.q = *q;
        self.state.time = 0.0;
        self.applied = [0.0; JOINT_COUNT];
        self.clamp_count = 0;
        self.steps = 0;
        self.delay.clear();
        self.power = [MotorPower::default(); JOINT_COUNT];
        self.friction_power = [0.0; JOINT_COUNT];
        self.coulomb = [0.0; JOINT_COUNT];
        self.refresh_state();
        self.update_limits();
        Ok(())
    }

    /// Places the robot with joint angles `q` standing on the terrain at (x, y): the base aligned with
    /// the ground's slope, heading +x, the lowest foot touching the ground.
    pub fn spawn_standing(&mut self, q: &[f64; JOINT_COUNT], x: f64, y: f64) -> Result<(), SimError> {
        let pitch = self.terrain.ground_pitch(x, y);
        let rotation = UnitQuaternion::from_euler_angles(0.0, pitch, 0.0);
        let mut base = Isometry3::from_parts(Translation3::new(x, y, 0.0), rotation);
        // Lower the base by the smallest clearance between a foot sphere and the ground along the
        // ground's normal (converted to a vertical drop), so that foot touches without penetrating.
        let drop = (0..LEG_COUNT)
            .map(|leg| {
                let k = self.model.leg_kinematics(leg, [q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]]);
                let foot = base.transform_point(&k.foot.into());
                let n = self.terrain.normal(foot.x, foot.y);
                let clearance = (foot.z - self.terrain.height(foot.x, foot.y)) * n.z - self.model.legs[leg].foot_radius;
                clearance / n.z
            })
            .fold(f64::INFINITY, f64::min);
        base.translation.vector.z -= drop;
        self.spawn(&base, q)
    }

    /// Advances the simulation by one step with the commanded joint torques `tau` (canonical order,
    /// N·m): [`Simulator::step_commands`] with torque commands.
    pub fn step(&mut self, tau: &[f64; JOINT_COUNT]) -> Result<StepReport, SimError> {
        self.step_commands(&tau.map(MotorCommand::torque))
    }

    /// Advances the simulation by one step with a command for each joint (canonical order). The
    /// actuators (see [`crate::actuator`]) turn the commands that act now into torques: the driver law on
    /// the joint state at the start of the step, then the effort limit (ideal) or the torque–speed
    /// envelope (go2); the report says which joints were limited.
    pub fn step_commands(&mut self, commands: &[MotorCommand; JOINT_COUNT]) -> Result<StepReport, SimError> {
        for (i, c) in commands.iter().enumerate() {
            if let Some((field, value)) = c.invalid_field() {
                return Err(SimError::InvalidCommand { joint: self.joint_names[i].clone(), field, value });
            }
        }
        let acting = self.delay.push(*commands);
        let go2 = self.config.actuators.kind == Actuators::Go2;
        let mut clamped = 0u16;
        for (i, (c, j)) in acting.iter().zip(&self.joints).enumerate() {
            let (q, qd) = (self.state.q[i], self.state.qd[i]);
            let t = c.torque_at(q, qd);
            let (limited, hit) = if go2 {
                self.config.actuators.motor(i).limit(t, qd)
            } else {
                let c = t.clamp(-j.effort, j.effort);
                (c, c != t)
            };
            if hit {
                clamped |= 1 << i;
            }
            self.applied[i] = limited;
            if go2 {
                self.coulomb[i] = self.config.actuators.motor(i).coulomb_torque(limited, qd, self.config.dt);
            }
        }
        self.clamp_count += u64::from(clamped.count_ones());
        let bodies = &mut self.world.physics.bodies;
        for h in &self.world.bodies {
            bodies[*h].reset_torques(false);
        }
        for (i, j) in self.joints.iter().enumerate() {
            let parent_rotation = rot_from_rapier(*bodies[self.world.bodies[j.parent]].rotation());
            let axis = parent_rotation * (j.origin_rotation * j.axis);
            let viscous = if go2 { self.config.actuators.motor(i).viscous } else { 0.0 };
            let torque = vec_to_rapier(&(axis * (self.applied[i] + self.coulomb[i] - (j.damping + viscous) * self.state.qd[i])));
            bodies[self.world.bodies[j.child]].add_torque(torque, false);
            bodies[self.world.bodies[j.parent]].add_torque(-torque, false);
        }
        let before = self.state.qd;
        self.world.physics.step();
        self.steps += 1;
        self.state.time = self.steps as f64 * self.config.dt;
        self.refresh_state();
        self.correct_for_armature(&before);
        // Rapier quarantines a body whose state went non-finite: it rolls it back, zeroes its velocity
        // and disables it, so the state stays finite but frozen. Either way the simulation has diverged.
        if !self.world.physics.quarantine().is_empty() || !self.state.is_finite() {
            return Err(SimError::Diverged { time: self.state.time });
        }
        self.update_limits();
        self.account_power();
        Ok(StepReport { applied: self.applied, clamped })
    }

    /// The Coulomb friction torque of each joint in the last step (N·m; zero in the ideal world).
    pub fn coulomb_torques(&self) -> &[f64; JOINT_COUNT] {
        &self.coulomb
    }

    /// The armature's velocity correction after a step (see [`crate::armature`]): `before` are the joint
    /// velocities at the start of the step.
    fn correct_for_armature(&mut self, before: &[f64; JOINT_COUNT]) {
        let Some(tree) = self.armature.as_mut() else { return };
        let bodies = &mut self.world.physics.bodies;
        // The bodies' poses, into a buffer kept across steps (this runs every step).
        let poses = &mut self.poses;
        poses.clear();
        poses.extend(self.world.bodies.iter().map(|h| pose_from_rapier(bodies[*h].position())));
        let poses = &*poses;
        let mut axes = [Vector3::zeros(); JOINT_COUNT];
        let mut armature = [0.0; JOINT_COUNT];
        for (i, j) in self.joints.iter().enumerate() {
            axes[i] = poses[j.parent].rotation * (j.origin_rotation * j.axis);
            armature[i] = self.config.actuators.motor(i).armature;
        }
        let dqd: [f64; JOINT_COUNT] = std::array::from_fn(|i| self.state.qd[i] - before[i]);
        let np = &self.world.physics.narrow_phase;
        let mut touching_legs = 0u8;
        for (leg, foot) in self.world.feet.iter().enumerate() {
            if np.contact_pairs_with(*foot).any(|pair| pair.total_impulse_magnitude() > 0.0) {
                touching_legs |= 1 << leg;
            }
        }
        tree.correction(poses, &axes, &armature, &dqd);
        // The step moved the bodies with the uncorrected velocities: move them back by dt times the
        // correction (about each body's COM), as if they had moved with the corrected ones. With feet on
        // the ground only the legs in the air are moved, relative to the base: moving the base and the
        // stance legs would push feet into the ground Rapier has just kept them out of (1.5 cm at
        // touch-down).
        let origin = poses[0].translation.vector;
        let dt = self.config.dt;
        let base_change = tree.change[0];
        for (b, h) in self.world.bodies.iter().enumerate() {
            let rb = &mut bodies[*h];
            let change = tree.change[b];
            let dw = Vector3::new(change[0], change[1], change[2]);
            let dv = Vector3::new(change[3], change[4], change[5]);
            let com_world = vec_from_rapier(rb.center_of_mass());
            let dv_com = dv + dw.cross(&(com_world - origin));
            let w = vec_from_rapier(rb.angvel()) - dw;
            let v = vec_from_rapier(rb.linvel()) - dv_com;
            rb.set_angvel(vec_to_rapier(&w), false);
            rb.set_linvel(vec_to_rapier(&v), false);
            let moved = match self.body_legs[b] {
                _ if touching_legs == 0 => Some(change),
                Some(leg) if touching_legs & (1 << leg) == 0 => Some(change - base_change),
                _ => None,
            };
            if let Some(m) = moved {
                let mw = Vector3::new(m[0], m[1], m[2]);
                let mv = Vector3::new(m[3], m[4], m[5]) + mw.cross(&(com_world - origin));
                let rotation = UnitQuaternion::from_scaled_axis(-dt * mw) * poses[b].rotation;
                let translation = com_world - dt * mv - rotation * self.model.bodies[b].com;
                rb.set_position(pose_to_rapier(&Isometry3::from_parts(translation.into(), rotation)), false);
            }
        }
        self.refresh_state();
    }

    /// Each motor's electrical power and each joint's friction loss over the last step.
    fn account_power(&mut self) {
        let actuators = &self.config.actuators;
        let go2 = actuators.kind == Actuators::Go2;
        for i in 0..JOINT_COUNT {
            let qd = self.state.qd[i];
            let m = actuators.motor(i);
            self.power[i] = m.electrical_power(self.applied[i], qd, actuators.regeneration);
            let viscous = if go2 { m.viscous } else { 0.0 } + self.joints[i].damping;
            self.friction_power[i] = viscous * qd * qd + (self.coulomb[i] * qd).abs();
        }
    }

    /// Pushes the base: adds `impulse` (N·s, world frame) at the base's centre of mass, effective from the
    /// next step (a lateral shove, a kick).
    pub fn apply_base_impulse(&mut self, impulse: &Vector3<f64>) -> Result<(), SimError> {
        if !impulse.iter().all(|v| v.is_finite()) {
            return Err(SimError::Push(format!("impulse ({}, {}, {}) N·s is not finite", impulse.x, impulse.y, impulse.z)));
        }
        // As a velocity change of the base from the model's mass: Rapier's own impulse uses mass
        // properties it computes in the next step, so a push right after a spawn would be lost.
        let base = &mut self.world.physics.bodies[self.world.bodies[0]];
        let dv = impulse / self.model.bodies[0].mass;
        base.set_linvel(base.linvel() + vec_to_rapier(&dv), true);
        self.refresh_state();
        Ok(())
    }

    /// Sets the friction coefficient under foot `leg` (FR FL RR RL) to `mu`, or back to the terrain's
    /// own with `None` (a foot slip: a patch of ice under one foot). The pair takes the lower of the
    /// foot's and the terrain's μ.
    pub fn set_foot_friction(&mut self, leg: usize, mu: Option<f64>) -> Result<(), SimError> {
        if leg >= LEG_COUNT {
            return Err(SimError::FootFriction(format!("leg {leg} is not one of 0..{LEG_COUNT} (FR FL RR RL)")));
        }
        if let Some(mu) = mu
            && !(mu.is_finite() && mu >= 0.0)
        {
            return Err(SimError::FootFriction(format!("μ = {mu} is not a finite non-negative number")));
        }
        let collider = &mut self.world.physics.colliders[self.world.feet[leg]];
        collider.set_friction(mu.unwrap_or(crate::build::ROBOT_FRICTION));
        Ok(())
    }

    /// The state after the last step (or spawn).
    pub fn state(&self) -> &RobotState {
        &self.state
    }

    /// The torques applied in the last step, after clamping (N·m).
    pub fn applied_torques(&self) -> &[f64; JOINT_COUNT] {
        &self.applied
    }

    /// Mechanical power of each joint motor in the last step, τ·q̇ (W); negative when braking.
    pub fn joint_power(&self) -> [f64; JOINT_COUNT] {
        std::array::from_fn(|i| self.applied[i] * self.state.qd[i])
    }

    /// Each motor's mechanical, copper and electrical power in the last step (W), from the configured
    /// motor parameters (in the ideal world too, so that its runs can be costed in watts).
    pub fn motor_power(&self) -> &[MotorPower; JOINT_COUNT] {
        &self.power
    }

    /// Power each joint's friction dissipated in the last step (W): viscous and Coulomb with go2
    /// actuators, the URDF's damping in the ideal world.
    pub fn friction_power(&self) -> &[f64; JOINT_COUNT] {
        &self.friction_power
    }

    /// How many joint torques were clamped since the last spawn (one per joint per step).
    pub fn clamp_count(&self) -> u64 {
        self.clamp_count
    }

    /// Contact of each foot (FR FL RR RL) with the terrain in the last step.
    pub fn foot_contacts(&self) -> [FootContact; LEG_COUNT] {
        let np = &self.world.physics.narrow_phase;
        let inv_dt = 1.0 / self.config.dt;
        self.world.feet.map(|foot| {
            let mut weighted = Vector3::zeros();
            let mut normal_force = 0.0;
            for pair in np.contact_pairs_with(foot) {
                // Manifold normals point from collider1 to collider2; the ground pushes the foot away
                // from itself.
                let sign = if pair.collider1 == foot { -1.0 } else { 1.0 };
                normal_force += pair.total_impulse_magnitude() * inv_dt;
                weighted += sign * vec_from_rapier(pair.total_impulse()) * inv_dt;
            }
            let normal = if normal_force > 0.0 { weighted.normalize() } else { Vector3::zeros() };
            FootContact { in_contact: normal_force > 0.0, normal_force, normal }
        })
    }

    /// World position of each foot's centre (FR FL RR RL): the centre of its contact sphere.
    pub fn foot_positions(&self) -> [Vector3<f64>; LEG_COUNT] {
        // From the parent body's pose (a collider's own pose is only refreshed by a step, not by a spawn).
        let physics = &self.world.physics;
        self.world.feet.map(|foot| {
            let collider = &physics.colliders[foot];
            let body = collider.parent().map_or_else(Isometry3::identity, |h| pose_from_rapier(physics.bodies[h].position()));
            let local = collider.position_wrt_parent().map_or_else(Isometry3::identity, pose_from_rapier);
            (body * local).translation.vector
        })
    }

    /// The first non-foot body touching the terrain (penetrating or in contact), if any, by name.
    pub fn non_foot_ground_contact(&self) -> Option<&str> {
        let np = &self.world.physics.narrow_phase;
        for &(collider, body) in &self.world.others {
            for pair in np.contact_pairs_with(collider) {
                let touching = pair.manifolds().iter().any(|m| m.points.iter().any(|p| p.dist <= 1e-4));
                if touching {
                    return Some(&self.body_names[body]);
                }
            }
        }
        None
    }

    /// World pose of every body, in model order (base first).
    pub fn body_poses(&self) -> Vec<Isometry3<f64>> {
        self.world.bodies.iter().map(|h| pose_from_rapier(self.world.physics.bodies[*h].position())).collect()
    }

    /// Hands Rapier the position limits of the joints that are near them, and takes the others away.
    fn update_limits(&mut self) {
        for (i, (handle, limits)) in self.world.joints.iter().enumerate() {
            let Some([lo, hi]) = limits else { continue };
            let q = self.state.q[i];
            let margin = LIMIT_ACTIVATION.max(2.0 * self.joints[i].velocity * self.config.dt);
            let near = q < lo + margin || q > hi - margin;
            let bit = 1u16 << i;
            if near != (self.limits_active & bit != 0) {
                self.limits_active ^= bit;
                if let Some(joint) = self.world.physics.impulse_joints.get_mut(*handle, false) {
                    joint.data.limit_axes = if near { JointAxesMask::ANG_X } else { JointAxesMask::empty() };
                }
            }
        }
    }

    fn refresh_state(&mut self) {
        let bodies = &self.world.physics.bodies;
        let base = &bodies[self.world.bodies[0]];
        let pose = pose_from_rapier(base.position());
        let com = vec_from_rapier(base.center_of_mass());
        let omega = vec_from_rapier(base.angvel());
        self.state.base_position = pose.translation.vector;
        self.state.base_orientation = pose.rotation;
        self.state.base_angular_velocity = omega;
        self.state.base_linear_velocity = vec_from_rapier(base.linvel()) + omega.cross(&(pose.translation.vector - com));
        for (i, j) in self.joints.iter().enumerate() {
            let parent = &bodies[self.world.bodies[j.parent]];
            let child = &bodies[self.world.bodies[j.child]];
            let pr = rot_from_rapier(*parent.rotation());
            let cr = rot_from_rapier(*child.rotation());
            // child = parent · origin · R(axis, q): the remaining rotation is about the axis.
            let rel = (pr * j.origin_rotation).inverse() * cr;
            let s = rel.imag().dot(&j.axis);
            let raw = 2.0 * s.atan2(rel.w);
            // Unwrap to the angle nearest the previous one (the Go2 thigh may pass ±π).
            let prev = self.state.q[i];
            let turns = ((prev - raw) / (2.0 * PI)).round();
            self.state.q[i] = raw + turns * 2.0 * PI;
            let axis_world = pr * (j.origin_rotation * j.axis);
            self.state.qd[i] = (vec_from_rapier(child.angvel()) - vec_from_rapier(parent.angvel())).dot(&axis_world);
        }
    }
}
