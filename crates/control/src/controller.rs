//! The locomotion controller: one tick per simulator step.

use std::time::Duration;

use gait_core::{Contact, GaitId, GaitScheduler, LegContacts};
use mpc::{BodyState, ConvexMpc, MpcError, MpcInput};
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use quadgait_model::{LegKinematics, RobotModel, Terrain, JOINT_COUNT, LEG_COUNT};

use crate::balance::{balance_forces, BalanceInput};
use crate::config::ControllerConfig;
use crate::noise::SeededRng;
use crate::state::{Command, Measurement};
use crate::swing::{foothold, swing_point, FootholdInput};

/// Why the controller refused to act.
#[derive(Debug, thiserror::Error)]
pub enum ControlError {
    /// A setting is invalid.
    #[error("controller setting {field}: {reason}")]
    Config {
        /// The field.
        field: &'static str,
        /// Why.
        reason: String,
    },
    /// The measured state holds NaN or infinity.
    #[error("the measured state is not finite at t = {0:.3} s")]
    NonFiniteMeasurement(f64),
    /// The gait scheduler refused a request or a setting.
    #[error("gait scheduler: {0}")]
    Schedule(#[from] gait_core::ScheduleError),
    /// The MPC could not be built.
    #[error("MPC: {0}")]
    Mpc(#[from] MpcError),
}

/// Whether the robot stands on four feet or follows its gait.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// All four feet in stance, the MPC holding the body.
    Stand,
    /// Feet follow the gait scheduler.
    Locomote,
}

/// Running statistics of the controller.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControllerStats {
    /// MPC solves attempted.
    pub mpc_solves: u64,
    /// Solves that failed (not converged, infeasible or refused input).
    pub mpc_failures: u64,
    /// Solves that converged only to reduced accuracy.
    pub mpc_almost_solved: u64,
    /// Ticks that ran on the fallback forces (the last valid plan, then the balance controller).
    pub fallback_ticks: u64,
    /// Total wall time spent in the MPC.
    pub mpc_time: Duration,
    /// Slowest MPC solve.
    pub mpc_max_time: Duration,
    /// Ticks on which at least one torque hit its limit.
    pub saturated_ticks: u64,
}

/// What the controller did on its last tick, for logs and plots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Telemetry {
    /// Contact state the schedule asks for, FR FL RR RL.
    pub contacts: LegContacts,
    /// Ground reaction forces in use (world, N).
    pub forces: [Vector3<f64>; LEG_COUNT],
    /// Foot positions (world, m).
    pub feet: [Vector3<f64>; LEG_COUNT],
    /// Swing targets (world, m); the foot itself for stance legs.
    pub foot_targets: [Vector3<f64>; LEG_COUNT],
    /// The ramped forward speed command (m/s).
    pub speed_command: f64,
    /// Whether the last MPC solve succeeded.
    pub mpc_ok: bool,
    /// Wall time of the last MPC solve.
    pub mpc_time: Duration,
    /// Bit i set if joint i's torque was clamped to its limit on the last tick.
    pub saturated: u16,
}

/// The locomotion controller: gait schedule + MPC stance forces + swing legs → joint torques.
///
/// Runs at the simulator's rate ([`ControllerConfig::dt`]); the MPC runs every
/// [`ControllerConfig::ticks_per_mpc`] ticks. Stance legs apply τ = Jᵀ(−Rᵀf) − d·q̇; swing legs track
/// smooth trajectories to Raibert footholds placed on the terrain with a Cartesian PD. The leg
/// kinematics and Jacobians come from the loaded model. If an MPC solve fails (or returns non-finite
/// forces) the last valid plan's forces are kept for one MPC period, then a balance controller (PD on
/// height, attitude and velocity, its wrench shared by the stance feet within their friction cones)
/// takes over until a solve succeeds; every tick without a valid plan is counted in
/// [`ControllerStats::fallback_ticks`], every failed solve in [`ControllerStats::mpc_failures`].
pub struct LocomotionController {
    config: ControllerConfig,
    model: RobotModel,
    terrain: Terrain,
    scheduler: GaitScheduler,
    mpc: ConvexMpc,
    mode: Mode,
    mass: f64,
    inertia: Matrix3<f64>,
    com_in_base: Vector3<f64>,
    /// Foot positions of the home pose in the base frame: the "hips" footholds are measured from.
    nominal_feet: [Vector3<f64>; LEG_COUNT],
    effort: [f64; JOINT_COUNT],
    command: Command,
    speed: f64,
    /// Where the COM should be in the ground plane: integrated from the command, kept within
    /// `MAX_POSITION_LAG` of the COM. It gives the MPC's position weights integral action on speed.
    desired_xy: Option<[f64; 2]>,
    /// ∫(θ − θ_ref) dt, bounded so that k times it stays within the configured limit.
    pitch_error_integral: f64,
    liftoff: [Vector3<f64>; LEG_COUNT],
    targets: [Vector3<f64>; LEG_COUNT],
    last_contacts: LegContacts,
    forces: [Vector3<f64>; LEG_COUNT],
    forces_age: usize,
    mpc_ok: bool,
    last_mpc_time: Duration,
    tick: u64,
    horizon: Vec<LegContacts>,
    contacts: Vec<[bool; 4]>,
    reference: Vec<[f64; 12]>,
    feet_rel: Vec<[Vector3<f64>; 4]>,
    noise: Option<SeededRng>,
    stats: ControllerStats,
    feet_world: [Vector3<f64>; LEG_COUNT],
    saturated: u16,
}

/// How far the integrated desired position may run ahead of (or behind) the COM (m).
const MAX_POSITION_LAG: f64 = 0.25;

/// The Go2 home pose per leg (hip, thigh, calf): the nominal stance the footholds are measured from.
pub const NOMINAL_LEG: [f64; 3] = [0.0, 0.9, -1.8];

impl LocomotionController {
    /// A controller for `model` on `terrain` that starts standing, with `gait` ready to start.
    /// `seed` drives the sensor noise (if enabled).
    pub fn new(model: &RobotModel, terrain: &Terrain, config: ControllerConfig, gait: GaitId, seed: u64) -> Result<Self, ControlError> {
        let bad = |field, reason: String| Err(ControlError::Config { field, reason });
        if !(config.dt.is_finite() && config.dt > 0.0) {
            return bad("dt", format!("{} s is not positive", config.dt));
        }
        if ((config.mpc.dt / config.dt) - config.ticks_per_mpc() as f64).abs() > 1e-6 {
            return bad("mpc.dt", format!("{} s is not a whole number of {} s ticks", config.mpc.dt, config.dt));
        }
        if !(config.slope_height_drop.is_finite() && config.slope_height_drop >= 0.0) {
            return bad("slope_height_drop", format!("{} m/rad is not a non-negative number", config.slope_height_drop));
        }
        for (field, v) in [("mu", config.mu), ("f_max", config.f_max), ("body_height", config.body_height), ("max_acceleration", config.max_acceleration)] {
            if !(v.is_finite() && v > 0.0) {
                return bad(field, format!("{v} is not a positive number"));
            }
        }
        let home: [f64; JOINT_COUNT] = std::array::from_fn(|i| NOMINAL_LEG[i % 3]);
        let body = model.composite_inertia(&home);
        let inertia = config.inertia.inertia_about(model, &body);
        let nominal_feet = std::array::from_fn(|leg| model.leg_kinematics(leg, NOMINAL_LEG).foot);
        let scheduler = GaitScheduler::new(config.scheduler(), gait)?;
        let mpc = ConvexMpc::new(config.mpc)?;
        let n = config.mpc.horizon;
        let noise = (!config.noise.is_none()).then(|| SeededRng::new(seed));
        Ok(LocomotionController {
            config,
            model: model.clone(),
            terrain: terrain.clone(),
            scheduler,
            mpc,
            mode: Mode::Stand,
            mass: body.mass,
            inertia,
            com_in_base: body.com,
            nominal_feet,
            effort: model.effort_limits(),
            command: Command::STAND,
            speed: 0.0,
            desired_xy: None,
            pitch_error_integral: 0.0,
            liftoff: [Vector3::zeros(); LEG_COUNT],
            targets: [Vector3::zeros(); LEG_COUNT],
            last_contacts: [Contact::Stance; LEG_COUNT],
            forces: [Vector3::new(0.0, 0.0, body.mass * config.gravity / 4.0); LEG_COUNT],
            forces_age: 0,
            mpc_ok: true,
            last_mpc_time: Duration::ZERO,
            tick: 0,
            horizon: vec![[Contact::Stance; 4]; n],
            contacts: vec![[true; 4]; n],
            reference: vec![[0.0; 12]; n],
            feet_rel: vec![[Vector3::zeros(); 4]; n],
            noise,
            stats: ControllerStats::default(),
            feet_world: [Vector3::zeros(); LEG_COUNT],
            saturated: 0,
        })
    }

    /// The settings.
    pub fn config(&self) -> &ControllerConfig {
        &self.config
    }

    /// The gait scheduler (gait, transition in progress, clock).
    pub fn scheduler(&self) -> &GaitScheduler {
        &self.scheduler
    }

    /// Stand or locomote. Switching to [`Mode::Locomote`] starts the gait clock where it is.
    pub fn set_mode(&mut self, mode: Mode) {
        self.mode = mode;
    }

    /// The current mode.
    pub fn mode(&self) -> Mode {
        self.mode
    }

    /// Sets the command; the forward speed is approached at the acceleration limit.
    pub fn set_command(&mut self, command: Command) {
        self.command = command;
    }

    /// Requests a gait; the FSM orders the transitions.
    pub fn request_gait(&mut self, gait: GaitId) -> Result<(), ControlError> {
        self.scheduler.request(gait)?;
        Ok(())
    }

    /// Running statistics.
    pub fn stats(&self) -> &ControllerStats {
        &self.stats
    }

    /// What the last tick did.
    pub fn telemetry(&self) -> Telemetry {
        Telemetry {
            contacts: self.last_contacts,
            forces: self.forces,
            feet: self.feet_world,
            foot_targets: self.targets,
            speed_command: self.speed,
            mpc_ok: self.mpc_ok,
            mpc_time: self.last_mpc_time,
            saturated: self.saturated,
        }
    }

    /// The ramped forward speed command (m/s).
    pub fn speed_command(&self) -> f64 {
        self.speed
    }

    fn noisy(&mut self, m: &Measurement) -> Measurement {
        let Some(rng) = self.noise.as_mut() else { return *m };
        let n = self.config.noise;
        let mut out = *m;
        for i in 0..JOINT_COUNT {
            out.q[i] += n.joint_position * rng.normal();
            out.qd[i] += n.joint_velocity * rng.normal();
        }
        let tilt = UnitQuaternion::from_euler_angles(n.orientation * rng.normal(), n.orientation * rng.normal(), 0.0);
        out.base_orientation = m.base_orientation * tilt;
        for i in 0..3 {
            out.base_angular_velocity[i] += n.angular_velocity * rng.normal();
            out.base_linear_velocity[i] += n.linear_velocity * rng.normal();
        }
        out
    }

    /// One control tick: the torques (canonical order, clamped to the effort limits) for measurement `m`.
    pub fn tick(&mut self, measurement: &Measurement) -> Result<[f64; JOINT_COUNT], ControlError> {
        if !measurement.is_finite() {
            return Err(ControlError::NonFiniteMeasurement(measurement.time));
        }
        let m = self.noisy(measurement);
        let dt = self.config.dt;
        // The speed command, ramped.
        let step = self.config.max_acceleration * dt;
        self.speed += (self.command.forward_speed - self.speed).clamp(-step, step);

        let rotation = m.base_orientation;
        let r = rotation.to_rotation_matrix();
        let omega = m.base_angular_velocity;
        let com_offset = r * self.com_in_base;
        let com = m.base_position + com_offset;
        let com_velocity = m.base_linear_velocity + omega.cross(&com_offset);
        let kin: [LegKinematics; LEG_COUNT] = std::array::from_fn(|leg| self.model.leg_kinematics(leg, m.leg_q(leg)));
        for leg in 0..LEG_COUNT {
            self.feet_world[leg] = m.base_position + r * kin[leg].foot;
        }

        let contacts: LegContacts = match self.mode {
            Mode::Stand => [Contact::Stance; LEG_COUNT],
            Mode::Locomote => self.scheduler.contacts(),
        };
        for leg in 0..LEG_COUNT {
            if contacts[leg] == Contact::Swing && self.last_contacts[leg] == Contact::Stance {
                self.liftoff[leg] = self.feet_world[leg];
            }
        }
        let previous_contacts = self.last_contacts;
        self.last_contacts = contacts;

        let velocity_command = self.velocity_command(&com, rotation.euler_angles().2);
        let [mut dx, mut dy] = self.desired_xy.unwrap_or([com.x, com.y]);
        dx += velocity_command.x * dt;
        dy += velocity_command.y * dt;
        let (ex, ey) = (dx - com.x, dy - com.y);
        let lag = ex.hypot(ey);
        if lag > MAX_POSITION_LAG {
            dx = com.x + ex * MAX_POSITION_LAG / lag;
            dy = com.y + ey * MAX_POSITION_LAG / lag;
        }
        self.desired_xy = Some([dx, dy]);
        if self.mode == Mode::Locomote && self.config.pitch_integral_gain > 0.0 {
            let (_, pitch, yaw) = rotation.euler_angles();
            let pitch_ref = self.terrain.slope_pitch(com.x, com.y) * yaw.cos();
            let bound = self.config.pitch_integral_limit / self.config.pitch_integral_gain;
            self.pitch_error_integral = (self.pitch_error_integral + (pitch - pitch_ref) * dt).clamp(-bound, bound);
        }
        // Footholds of the swing legs (updated every tick from the latest velocity).
        for leg in 0..LEG_COUNT {
            self.targets[leg] = match contacts[leg] {
                Contact::Stance => self.feet_world[leg],
                Contact::Swing => self.foothold(leg, &m, &com, &com_velocity, &velocity_command),
            };
        }

        // The MPC runs every dt_mpc, and at once whenever a foot lifts off or touches down, so that a
        // stance never starts on forces planned for another contact pattern.
        let contact_changed = contacts != previous_contacts;
        if self.forces_age + 1 >= self.config.ticks_per_mpc() || contact_changed || self.tick == 0 {
            self.run_mpc(&m, &com, &com_velocity, &contacts, &velocity_command);
        } else {
            self.forces_age += 1;
        }
        if !self.mpc_ok && self.forces_age >= self.config.ticks_per_mpc() {
            // The last valid plan is older than one MPC period: the balance controller takes over.
            self.forces = self.balance(&m, &com, &com_velocity, &contacts, &velocity_command);
        }
        if !self.mpc_ok {
            self.stats.fallback_ticks += 1;
        }

        let mut tau = [0.0; JOINT_COUNT];
        let gravity_base = r.transpose() * Vector3::new(0.0, 0.0, -self.config.gravity);
        for leg in 0..LEG_COUNT {
            let qd = m.leg_qd(leg);
            let j = &kin[leg].jacobian;
            // Each leg also holds its own links against gravity (the MPC's forces carry the whole robot).
            let hold = self.model.leg_gravity_torques(leg, m.leg_q(leg), &gravity_base);
            let leg_tau = hold + match contacts[leg] {
                Contact::Stance => {
                    let f_base = r.transpose() * self.forces[leg];
                    j.transpose() * (-f_base) - qd * self.config.stance_damping
                }
                Contact::Swing => {
                    let phase = self.scheduler.leg(gait_core::Leg::ALL[leg]);
                    let target = self.targets[leg];
                    let p = swing_point(&self.liftoff[leg], &target, self.config.swing.apex_height, phase.progress, phase.swing_duration);
                    // Desired foot position and velocity relative to the base, in the base frame.
                    let p_des = r.transpose() * (p.position - m.base_position);
                    let v_des = r.transpose() * (p.velocity - m.base_linear_velocity - omega.cross(&(p.position - m.base_position)));
                    let v = j * qd;
                    let s = &self.config.swing;
                    let e = p_des - kin[leg].foot;
                    let ev = v_des - v;
                    let f = Vector3::new(s.kp[0] * e.x + s.kd[0] * ev.x, s.kp[1] * e.y + s.kd[1] * ev.y, s.kp[2] * e.z + s.kd[2] * ev.z);
                    j.transpose() * f
                }
            };
            for k in 0..3 {
                tau[3 * leg + k] = leg_tau[k];
            }
        }
        self.saturated = 0;
        for (i, (t, limit)) in tau.iter_mut().zip(self.effort).enumerate() {
            if t.abs() > limit {
                self.saturated |= 1 << i;
                *t = t.clamp(-limit, limit);
            }
        }
        self.stats.saturated_ticks += u64::from(self.saturated != 0);

        self.tick += 1;
        if self.mode == Mode::Locomote {
            self.update_periods()?;
            self.scheduler.step(dt)?;
        }
        Ok(tau)
    }

    /// The commanded COM velocity in the world: the ramped forward speed along the ground in the heading
    /// direction, plus the lateral speed.
    fn velocity_command(&self, com: &Vector3<f64>, yaw: f64) -> Vector3<f64> {
        self.ground_velocity(com.x, com.y, yaw, self.speed, self.command.lateral_speed)
    }

    fn ground_velocity(&self, x: f64, y: f64, yaw: f64, forward: f64, lateral: f64) -> Vector3<f64> {
        let (s, c) = yaw.sin_cos();
        let grade = self.terrain.slope_angle(x, y).tan() * c; // rise per unit of horizontal travel along the heading
        let along = Vector3::new(c, s, grade).normalize();
        let side = Vector3::new(-s, c, 0.0);
        along * forward + side * lateral
    }

    fn foothold(&self, leg: usize, m: &Measurement, com: &Vector3<f64>, com_velocity: &Vector3<f64>, velocity_command: &Vector3<f64>) -> Vector3<f64> {
        let phase = self.scheduler.leg(gait_core::Leg::ALL[leg]);
        let yaw_only = UnitQuaternion::from_euler_angles(0.0, 0.0, m.base_orientation.euler_angles().2);
        let hip = m.base_position + yaw_only * Vector3::new(self.nominal_feet[leg].x, self.nominal_feet[leg].y, 0.0);
        let input = FootholdInput {
            hip,
            velocity: *com_velocity,
            velocity_command: *velocity_command,
            yaw_rate_command: self.command.yaw_rate,
            swing_left: phase.remaining(),
            stance_duration: phase.stance_duration,
            height: com.z - self.terrain.height(com.x, com.y),
            gravity: self.config.gravity,
        };
        let mut p = foothold(&input, self.config.swing.velocity_feedback, self.config.swing.max_offset);
        p.z = self.terrain.height(p.x, p.y) + self.model.legs[leg].foot_radius;
        p
    }

    fn update_periods(&mut self) -> Result<(), ControlError> {
        if !self.tick.is_multiple_of(self.config.ticks_per_mpc() as u64) {
            return Ok(());
        }
        for gait in GaitId::ALL {
            let period = self.config.periods.period(gait, self.speed);
            if (self.scheduler.config().periods.get(gait) - period).abs() > 1e-4 {
                self.scheduler.set_period(gait, period)?;
            }
        }
        Ok(())
    }

    /// The fallback forces without an MPC plan: hold the reference height and pitch, track the velocity.
    fn balance(&self, m: &Measurement, com: &Vector3<f64>, com_velocity: &Vector3<f64>, contacts: &LegContacts, velocity_command: &Vector3<f64>) -> [Vector3<f64>; LEG_COUNT] {
        let rpy = m.base_orientation.euler_angles();
        let slope = self.terrain.slope_angle(com.x, com.y);
        let carried = self.command.body_height.unwrap_or(self.config.body_height) - self.config.slope_height_drop * slope.abs();
        let stance = contacts.map(|c| c.is_stance());
        let normals: [Vector3<f64>; LEG_COUNT] = std::array::from_fn(|leg| self.terrain.normal(self.feet_world[leg].x, self.feet_world[leg].y));
        balance_forces(&BalanceInput {
            mass: self.mass,
            gravity: self.config.gravity,
            inertia: &self.inertia,
            rotation: m.base_orientation.to_rotation_matrix().matrix(),
            rpy,
            omega: &m.base_angular_velocity,
            com,
            com_velocity,
            height: self.terrain.height(com.x, com.y) + carried / slope.cos(),
            pitch: self.terrain.slope_pitch(com.x, com.y) * rpy.2.cos(),
            velocity: velocity_command,
            feet: &self.feet_world,
            stance: &stance,
            normals: &normals,
            mu: self.config.mu,
            f_max: self.config.f_max,
        })
    }

    fn run_mpc(&mut self, m: &Measurement, com: &Vector3<f64>, com_velocity: &Vector3<f64>, contacts: &LegContacts, velocity_command: &Vector3<f64>) {
        let n = self.config.mpc.horizon;
        let dt = self.config.mpc.dt;
        match self.mode {
            Mode::Stand => self.horizon.iter_mut().for_each(|h| *h = [Contact::Stance; 4]),
            Mode::Locomote => {
                // Step 0 uses the contacts now; later steps the contacts at their midpoints, so a step
                // that a touch-down or lift-off splits gets the pattern of most of it.
                let mut ahead = self.scheduler;
                let sampled = ahead.step(0.5 * dt).and_then(|_| ahead.contact_horizon(dt, &mut self.horizon));
                if sampled.is_err() {
                    self.horizon.iter_mut().for_each(|h| *h = *contacts);
                }
                self.horizon[0] = *contacts;
            }
        }
        for k in 0..n {
            self.contacts[k] = self.horizon[k].map(|c| c.is_stance());
        }
        let (roll, pitch, yaw) = m.base_orientation.euler_angles();
        let yaw_rate = self.command.yaw_rate;
        let height = self.command.body_height.unwrap_or(self.config.body_height);
        let [mut x, mut y] = self.desired_xy.unwrap_or([com.x, com.y]);
        let mut yaw_k = yaw;
        for k in 0..n {
            let v = self.ground_velocity(x, y, yaw_k, self.speed, self.command.lateral_speed);
            x += v.x * dt;
            y += v.y * dt;
            yaw_k += yaw_rate * dt;
            let slope = self.terrain.slope_angle(x, y);
            let carried = height - self.config.slope_height_drop * slope.abs();
            let z = self.terrain.height(x, y) + carried / slope.cos();
            let pitch_ref = self.terrain.slope_pitch(x, y) * yaw_k.cos() - self.config.pitch_integral_gain * self.pitch_error_integral;
            self.reference[k] = [0.0, pitch_ref, yaw_k, x, y, z, 0.0, 0.0, yaw_rate, v.x, v.y, v.z];
        }
        // Lever arms: the feet (stance feet where they are, swing feet at their footholds) from where the
        // COM will be if it moves at the commanded velocity from where it is now. (Not from the position
        // reference, which may lead the COM: that would misplace every foot by the lead.)
        let mut normals = [Vector3::z(); 4];
        for leg in 0..LEG_COUNT {
            let anchor = self.targets[leg];
            normals[leg] = self.terrain.normal(anchor.x, anchor.y);
            for k in 0..n {
                let c = *com + *velocity_command * (k as f64 * dt);
                self.feet_rel[k][leg] = anchor - c;
            }
        }
        let input = MpcInput {
            state: BodyState {
                orientation: Vector3::new(roll, pitch, yaw),
                position: *com,
                angular_velocity: m.base_angular_velocity,
                linear_velocity: *com_velocity,
            },
            reference: &self.reference,
            feet: &self.feet_rel,
            contacts: &self.contacts,
            normals,
            mass: self.mass,
            inertia: self.inertia,
            mu: self.config.mu,
            f_min: 0.0,
            f_max: self.config.f_max,
            weights: self.config.weights_for(self.scheduler.gait(), self.scheduler.action()),
            gravity: self.config.gravity,
        };
        self.stats.mpc_solves += 1;
        match self.mpc.solve(&input) {
            Ok(solution) => {
                self.forces = solution.forces;
                self.forces_age = 0;
                self.mpc_ok = true;
                self.last_mpc_time = solution.solve_time;
                self.stats.mpc_time += solution.solve_time;
                self.stats.mpc_max_time = self.stats.mpc_max_time.max(solution.solve_time);
                if solution.status == mpc::SolveStatus::AlmostSolved {
                    self.stats.mpc_almost_solved += 1;
                }
            }
            Err(_) => {
                self.stats.mpc_failures += 1;
                self.mpc_ok = false;
                self.forces_age += 1;
                // Swing feet never get force, whatever plan is kept.
                for leg in 0..LEG_COUNT {
                    if !self.contacts[0][leg] {
                        self.forces[leg] = Vector3::zeros();
                    }
                }
            }
        }
    }
}
