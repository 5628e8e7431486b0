//! The locomotion controller: its public face, and one tick as a sequence of named stages.

use std::time::Duration;

use nalgebra::Vector3;
use quadgait_gait_core::{Contact, GaitId, GaitScheduler, LegContacts};
use quadgait_model::{Ground, MotorCommand, RobotModel, RobotState, JOINT_COUNT, LEG_COUNT};
use quadgait_estimation::schedule_trust;
use quadgait_mpc::{ConvexMpc, MpcError};

use crate::executor::{InlineMpc, MpcExecutor};
use crate::motor::SwingCommand;

use crate::config::{ConfigError, ControllerConfig};
use crate::model::ControllerModel;
use crate::workspace::PlanWorkspace;
use crate::state::{Command, ControllerSnapshot, ControllerState, ControllerStats, Mode};

/// Why the controller refused to act.
#[derive(Debug, thiserror::Error)]
pub enum ControlError {
    /// A setting is invalid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The measured state holds NaN or infinity.
    #[error("the measured state is not finite at t = {0:.3} s")]
    NonFiniteMeasurement(f64),
    /// The gait scheduler refused a request or a setting.
    #[error("gait scheduler: {0}")]
    Schedule(#[from] quadgait_gait_core::ScheduleError),
    /// The MPC refused its settings or its input (a malformed problem, not a solve that failed: those
    /// are statuses, and the controller falls back on them).
    #[error("MPC: {0}")]
    Mpc(#[from] MpcError),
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
    /// Whether the last MPC solve gave a usable plan.
    pub mpc_ok: bool,
    /// Wall time of the last MPC solve.
    pub mpc_time: Duration,
    /// Bit i set if joint i's torque was clamped to its limit on the last tick.
    pub saturated: u16,
}

/// The locomotion controller: gait schedule + MPC stance forces + swing legs → joint torques.
///
/// Runs at the simulator's rate ([`ControllerConfig::dt`]); the MPC runs every
/// [`ControllerConfig::ticks_per_mpc`] ticks. It is a [`ControllerModel`] (fixed) and a
/// [`ControllerState`] (changing; [`snapshot`](Self::snapshot) / [`restore`](Self::restore)). A tick
/// reads the robot's state and the [`Ground`] (a terrain's ground truth, or an estimate) and runs five
/// stages: **schedule** (speed ramp, contacts, the position reference, footholds), **plan** (the MPC,
/// or the fallback), **stance** (τ = Jᵀ(−Rᵀf) − d·q̇ on stance legs), **swing** (a Cartesian or a
/// joint PD, [`SwingLaw`](crate::SwingLaw), along smooth trajectories to Raibert footholds),
/// **limits** (torques clamped to the effort limits), then
/// the scheduler advances. If an MPC solve gives no usable plan (its status says why) the last valid
/// plan's forces are kept for one MPC period, then a balance controller (PD on height, attitude and
/// velocity, its wrench shared by the stance feet within their friction cones) takes over until a
/// solve succeeds; every tick without a valid plan is counted in [`ControllerStats::fallback_ticks`],
/// every failed solve in [`ControllerStats::mpc_failures`].
pub struct LocomotionController {
    pub(crate) model: ControllerModel,
    pub(crate) state: ControllerState,
    /// The inline MPC (taken out of its place only inside `tick`).
    pub(crate) mpc: Option<InlineMpc>,
    pub(crate) plan: PlanWorkspace,
}

const INLINE: &str = "the inline MPC is in place outside a tick";

/// Fraction of a stance over which [`LocomotionController::schedule_contact_trust`] ramps the trust in
/// and out (the MIT Cheetah software's 0.2).
pub const CONTACT_TRUST_WINDOW: f64 = 0.2;

impl LocomotionController {
    fn inline(&self) -> &InlineMpc {
        self.mpc.as_ref().expect(INLINE)
    }

    /// A controller for `robot` that starts standing, with `gait` ready to start.
    pub fn new(robot: &RobotModel, config: ControllerConfig, gait: GaitId) -> Result<Self, ControlError> {
        LocomotionController::from_model(ControllerModel::new(robot, config)?, gait)
    }

    /// A controller on a model built before (several controllers may share one).
    pub fn from_model(model: ControllerModel, gait: GaitId) -> Result<Self, ControlError> {
        let config = &model.config;
        let scheduler = GaitScheduler::new(config.scheduler(), gait)?;
        let mpc = ConvexMpc::new(config.mpc)?;
        let plan = PlanWorkspace::new(config.mpc.horizon);
        let state = ControllerState::initial(scheduler, model.mass * config.gravity);
        Ok(LocomotionController { model, state, mpc: Some(InlineMpc::of(mpc)), plan })
    }

    /// The settings.
    pub fn config(&self) -> &ControllerConfig {
        &self.model.config
    }

    /// The model (robot, MPC body, limits).
    pub fn model(&self) -> &ControllerModel {
        &self.model
    }

    /// The gait scheduler (gait, transition in progress, clock).
    pub fn scheduler(&self) -> &GaitScheduler {
        &self.state.scheduler
    }

    /// Stand or locomote. Switching to [`Mode::Locomote`] starts the gait clock where it is.
    pub fn set_mode(&mut self, mode: Mode) {
        self.state.mode = mode;
    }

    /// The current mode.
    pub fn mode(&self) -> Mode {
        self.state.mode
    }

    /// Sets the command; the forward speed is approached at the acceleration limit.
    pub fn set_command(&mut self, command: Command) {
        self.state.command = command;
    }

    /// Requests a gait; the FSM orders the transitions.
    pub fn request_gait(&mut self, gait: GaitId) -> Result<(), ControlError> {
        self.state.scheduler.request(gait)?;
        Ok(())
    }

    /// Running statistics.
    pub fn stats(&self) -> &ControllerStats {
        &self.state.stats
    }

    /// Everything that changes from tick to tick.
    pub fn state(&self) -> &ControllerState {
        &self.state
    }

    /// A copy of everything that changes from tick to tick: the state, and the MPC's solver cache as
    /// data (which problems its cached solvers were built from: Clarabel's answers depend on that in
    /// the last bits).
    pub fn snapshot(&self) -> ControllerSnapshot {
        ControllerSnapshot { state: self.state.clone(), mpc: self.inline().mpc.cache_state() }
    }

    /// Puts back a [`snapshot`](Self::snapshot) of a controller with the same model (this one or
    /// another); the ticks that follow are those that followed the snapshot, bit for bit. Rebuilds the
    /// MPC's cached solvers, so it allocates: not for a real-time loop.
    pub fn restore(&mut self, snapshot: &ControllerSnapshot) -> Result<(), ControlError> {
        self.mpc.as_mut().expect(INLINE).mpc.restore_cache(&snapshot.mpc)?;
        self.state = snapshot.state.clone();
        Ok(())
    }

    /// What the last tick did.
    pub fn telemetry(&self) -> Telemetry {
        let s = &self.state;
        Telemetry {
            contacts: s.last_contacts,
            forces: s.forces,
            feet: s.feet_world,
            foot_targets: s.targets,
            speed_command: s.speed,
            mpc_ok: s.mpc_ok,
            mpc_time: s.last_mpc_time,
            saturated: s.saturated,
        }
    }

    /// The ramped forward speed command (m/s).
    pub fn speed_command(&self) -> f64 {
        self.state.speed
    }

    /// The state estimator's contact trust from the gait schedule: 1 on every foot while standing,
    /// else each stance ramped in and out over [`CONTACT_TRUST_WINDOW`] of its length, 0 in swing.
    pub fn schedule_contact_trust(&self) -> [f64; LEG_COUNT] {
        match self.state.mode {
            Mode::Stand => [1.0; LEG_COUNT],
            Mode::Locomote => self.state.scheduler.legs().map(|l| schedule_trust(l.contact.is_stance(), l.progress, CONTACT_TRUST_WINDOW)),
        }
    }

    /// One control tick: the torques (canonical order, clamped to the effort limits) for the measured
    /// state `m` on `ground`.
    pub fn tick(&mut self, m: &RobotState, ground: &dyn Ground) -> Result<[f64; JOINT_COUNT], ControlError> {
        let mut inline = self.mpc.take().expect(INLINE);
        let result = self.tick_with(m, ground, &mut inline);
        self.mpc = Some(inline);
        result
    }

    /// [`tick`](Self::tick) as motor commands ([`tick_motors_with`](Self::tick_motors_with), the MPC
    /// inline).
    pub fn tick_motors(&mut self, m: &RobotState, ground: &dyn Ground) -> Result<[MotorCommand; JOINT_COUNT], ControlError> {
        let mut inline = self.mpc.take().expect(INLINE);
        let result = self.tick_motors_with(m, ground, &mut inline);
        self.mpc = Some(inline);
        result
    }

    /// [`tick`](Self::tick) with the MPC solved by `executor` instead of inline. A solution that is not
    /// ready when the tick polls is applied on the tick it arrives (counted in
    /// [`ControllerStats::mpc_late`]); meanwhile the forces of the last plan are kept and no new solve
    /// starts ([`ControllerStats::mpc_skipped`]). An executor that always has the solution at the first
    /// poll gives exactly [`tick`](Self::tick)'s torques.
    pub fn tick_with(&mut self, m: &RobotState, ground: &dyn Ground, executor: &mut dyn MpcExecutor) -> Result<[f64; JOINT_COUNT], ControlError> {
        let commands = self.tick_motors_with(m, ground, executor)?;
        Ok(std::array::from_fn(|i| commands[i].torque_at(m.q[i], m.qd[i])))
    }

    /// [`tick_with`](Self::tick_with) as motor commands: torques, and for a swing leg under
    /// [`SwingConfig::on_motors`](crate::SwingConfig::on_motors) its joint PD with the leg's gravity hold
    /// as feed-forward. Each command applies at most its effort limit at the measured joint state; the
    /// drivers bound what it asks elsewhere. [`tick_with`](Self::tick_with)'s torques are these commands
    /// at the measured state.
    pub fn tick_motors_with(&mut self, m: &RobotState, ground: &dyn Ground, executor: &mut dyn MpcExecutor) -> Result<[MotorCommand; JOINT_COUNT], ControlError> {
        if !m.is_finite() {
            return Err(ControlError::NonFiniteMeasurement(m.time));
        }
        let (body, contacts, previous) = self.schedule(m, ground);
        self.plan_forces(m, &body, ground, &contacts, &previous, executor)?;
        let mut commands = [MotorCommand::default(); JOINT_COUNT];
        let gravity_base = body.r.transpose() * Vector3::new(0.0, 0.0, -self.model.config.gravity);
        for leg in 0..LEG_COUNT {
            // Each leg also holds its own links against gravity (the MPC's forces carry the whole robot).
            let hold = self.model.robot.leg_gravity_torques(leg, m.leg_q(leg), &gravity_base);
            let leg_commands: [MotorCommand; 3] = match contacts[leg] {
                Contact::Stance => {
                    let tau = hold + self.stance_torques(leg, m, &body);
                    std::array::from_fn(|k| MotorCommand::torque(tau[k]))
                }
                Contact::Swing => match self.swing_command(leg, m, &body) {
                    SwingCommand::Torque(t) => {
                        let tau = hold + t;
                        std::array::from_fn(|k| MotorCommand::torque(tau[k]))
                    }
                    SwingCommand::Joint { q, qd, kp, kd } => std::array::from_fn(|k| MotorCommand { tau: hold[k], q: q[k], qd: qd[k], kp: kp[k], kd: kd[k] }),
                },
            };
            commands[3 * leg..3 * leg + 3].copy_from_slice(&leg_commands);
        }
        self.limit(&mut commands, m);
        self.advance()?;
        Ok(commands)
    }

    /// Stage **limits**: bounds each command's torque at the measured state to its effort limit and
    /// notes which were bounded.
    fn limit(&mut self, commands: &mut [MotorCommand; JOINT_COUNT], m: &RobotState) {
        let s = &mut self.state;
        s.saturated = 0;
        for (i, (c, limit)) in commands.iter_mut().zip(self.model.effort).enumerate() {
            if c.bound(m.q[i], m.qd[i], limit) {
                s.saturated |= 1 << i;
            }
        }
        s.stats.saturated_ticks += u64::from(s.saturated != 0);
    }

    /// After the stages: the tick count, the gait periods for the current speed, the scheduler's clock.
    fn advance(&mut self) -> Result<(), ControlError> {
        self.state.tick += 1;
        if self.state.mode == Mode::Locomote {
            self.update_periods()?;
            self.state.scheduler.step(self.model.config.dt)?;
        }
        Ok(())
    }

    fn update_periods(&mut self) -> Result<(), ControlError> {
        let config = &self.model.config;
        if !self.state.tick.is_multiple_of(config.ticks_per_mpc() as u64) {
            return Ok(());
        }
        for gait in GaitId::ALL {
            let period = config.periods.period(gait, self.state.speed);
            if (self.state.scheduler.config().periods.get(gait) - period).abs() > 1e-4 {
                self.state.scheduler.set_period(gait, period)?;
            }
        }
        Ok(())
    }
}
