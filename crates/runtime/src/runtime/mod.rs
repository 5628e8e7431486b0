//! The runtime: one control period from a sensor frame to twelve motor commands, with no thread,
//! clock or I/O of its own (the daemon's real-time loop calls it, behind its LowState/LowCmd adapter;
//! the studies call it in process, on a simulated plant). It stands the robot up with joint PD, hands
//! over to the estimator and the locomotion controller, walks as commanded, stops and lies down, and
//! goes into damping on any fault. Allocation-free after start-up.
//!
//! As MuJoCo splits `mjModel` from `mjData` (and Pinocchio `Model` from `Data`), the settings are a
//! [`Runtime`], immutable and validated once, and everything a period changes is a [`RuntimeState`],
//! which [`RuntimeState::snapshot`] takes and [`RuntimeState::restore`] puts back; one
//! [`Runtime::step`] per period advances a state.

use nalgebra::Vector3;
use quadgait_control::{Command, ControllerModel, ControllerSnapshot, LocomotionController, Mode, MpcExecutor};
use quadgait_model::MotorCommand;
use quadgait_estimation::{force_trust, EstimatorInput, ImuReading, JointReading, StartPose, StateEstimator};
use quadgait_gait_core::{Contact, GaitId};
use quadgait_model::{home_pose, Ground, GroundPlane, RobotModel, RobotState, JOINT_COUNT, LEG_COUNT};

use crate::command::{Action, CommandRefused, DriveCommand, Motion};
use crate::frame::SensorFrame;
use crate::safety::{damping, joint_pd, Fault, SafetyLimits};
use crate::scan::HeightScan;
use crate::policy::{GaitPolicy, GaitSequence, PolicyInput};

mod config;
mod phase;

pub use config::{HeightBySpeed, RuntimeConfig};
pub use phase::{GaitsWalked, Phase, Telemetry};

/// The height the body is lowered to when the robot lies down (m, COM over the ground): knees bent
/// to about thigh 1.05 / calf −2.1 rad, the body clear of the ground. (unitree_mujoco's
/// `stand_go2.py` stands down further, to 1.22 / −2.44 rad, where the body nearly touches.)
pub const LIE_DOWN_HEIGHT: f64 = 0.22;

/// The robot's software, its settings fixed: the model (joints, limits), the [`RuntimeConfig`]
/// (phases, controller, estimator, safety limits), validated once by [`Runtime::new`]. One runtime
/// serves any number of [`RuntimeState`]s.
#[derive(Clone, Debug)]
pub struct Runtime {
    config: RuntimeConfig,
    model: RobotModel,
    /// The controller's model of the robot at the runtime's period (each state's controller starts
    /// from a copy).
    controller: ControllerModel,
    limits: SafetyLimits,
}

/// Everything one period changes: the phase and its timers, the estimator, the controller's state,
/// the gait policy's state and the last commands. Made by [`RuntimeState::new`] for a [`Runtime`],
/// advanced by [`Runtime::step`].
pub struct RuntimeState {
    controller: LocomotionController,
    estimator: StateEstimator,
    policy: Option<Box<dyn GaitPolicy>>,
    s: Scalars,
}

/// The state beside the estimator, controller and policy: the phase and its timers, the commands.
#[derive(Clone, Debug)]
struct Scalars {
    /// Whether the estimator runs (from the take-over on).
    estimating: bool,
    phase: Phase,
    phase_start: f64,
    time: f64,
    from: [f64; JOINT_COUNT],
    /// The height command where the lie-down started (m).
    lie_from: f64,
    /// The pose held once lying (joint angles and the controller's last torques as feedforward).
    hold: Option<Hold>,
    /// The body height commanded (m, COM over the ground): from where the stand-up left it towards
    /// [`RuntimeConfig::body_height`] at [`HEIGHT_RATE`]; `None` before the take-over.
    height_command: Option<f64>,
    motion: Motion,
    walk_requested: bool,
    stop_requested: bool,
    stop_again: bool,
    fault: Option<Fault>,
    cmd: [MotorCommand; JOINT_COUNT],
    telemetry: Telemetry,
    walk_start: f64,
    last_xy: [f64; 2],
    last_q: [f64; JOINT_COUNT],
    foot_forces: [f64; LEG_COUNT],
    requested: Option<GaitId>,
    pd_limited: u64,
    sample: Option<f64>,
    imu_lost: bool,
    rest_since: Option<f64>,
    /// Contact trust put in place of the contact detector's, per leg (fault studies).
    trust_override: [Option<f64>; LEG_COUNT],
    /// The state the controller was given in the last period.
    measured: Option<RobotState>,
}

/// A runtime state at one period ([`RuntimeState::snapshot`]): the periods after a
/// [`RuntimeState::restore`] of it are those that followed it, bit for bit, given the same readings
/// and MPC solutions.
pub struct RuntimeSnapshot {
    s: Scalars,
    controller: ControllerSnapshot,
    estimator: StateEstimator,
    policy: Option<Box<dyn GaitPolicy>>,
}

/// Where the controller's state and ground come from in a period.
#[derive(Clone, Copy)]
pub enum Perception<'a> {
    /// The estimator's state and its ground plane under the feet (a robot's).
    Estimated,
    /// Given from outside: a simulator's truth, for studies of the controller without the estimator.
    /// The estimator still runs; phases, checks and gait choice are the same; the gait policy reads
    /// the given ground under the base.
    Given(&'a RobotState, &'a dyn Ground),
    /// As [`Perception::Given`], the gait policy reading the estimator's ground plane under the feet
    /// instead (a study of the terrain sensing without the state estimate).
    GivenOnEstimatedGround(&'a RobotState, &'a dyn Ground),
}

/// How fast the body's height follows its target: from the stand-up's height after the take-over, and
/// as the speed command changes (m/s).
const HEIGHT_RATE: f64 = 0.1;
/// The longest stop before lying down (s): a gait with a flight phase never has all feet down.
const STOPPING_LIMIT: f64 = 2.0;
/// How long the lowered body settles under the controller before the motors hold it (s).
const LIE_DOWN_SETTLE: f64 = 0.3;
/// How long the runtime waits for a usable reading of a robot at rest (s).
const WAIT_LIMIT: f64 = 10.0;
/// How long the robot must have been at rest before it stands up (s).
const REST_BEFORE_STANDING: f64 = 0.3;

/// A pose the motors hold.
#[derive(Clone, Copy, Debug)]
struct Hold {
    q: [f64; JOINT_COUNT],
    tau: [f64; JOINT_COUNT],
}

fn smoothstep(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * (3.0 - 2.0 * s)
}

impl Runtime {
    /// The runtime of `model` with `config`, every setting checked ([`RuntimeConfig::validate`], and
    /// the controller's model of this robot).
    pub fn new(model: &RobotModel, config: RuntimeConfig) -> Result<Runtime, String> {
        config.validate()?;
        let controller = ControllerModel::new(model, config.controller_settings()).map_err(|e| format!("controller.{}: {}", e.field, e.reason))?;
        let limits = SafetyLimits::new(model, config.joint_margin, config.max_tilt_deg.to_radians(), config.state_timeout);
        Ok(Runtime { config, model: model.clone(), controller, limits })
    }

    /// Its settings.
    pub fn config(&self) -> &RuntimeConfig {
        &self.config
    }

    /// The robot it runs.
    pub fn model(&self) -> &RobotModel {
        &self.model
    }

    /// Takes a motion command into `state`; refuses it (the motion unchanged) when a field is out of
    /// the command limits.
    pub fn drive(&self, state: &mut RuntimeState, command: &DriveCommand) -> Result<(), CommandRefused> {
        self.config.limits.check(command)?;
        state.s.motion = state.s.motion.with(command);
        Ok(())
    }

    /// A reading that came between two periods (the robot publishes at its own rate): the estimator
    /// takes it, `interval` seconds after the one before, so that every sample is integrated once.
    pub fn absorb(&self, state: &mut RuntimeState, frame: &SensorFrame, interval: f64) {
        Period { rt: self, st: state }.absorb(frame, interval);
    }

    /// A height scan of the ground ahead, as it comes (a scanner runs at its own rate), to the gait
    /// policy of `state` (the policies that look ahead keep their view of it until the next).
    pub fn see_ahead(&self, state: &mut RuntimeState, scan: &HeightScan) {
        let forward = if state.s.phase == Phase::Stopping { 0.0 } else { state.s.motion.forward };
        let speed = forward.max(state.controller.speed_command());
        if let Some(policy) = state.policy.as_mut() {
            policy.see(scan, speed);
        }
    }

    /// One period of `state`: `frame` (arrived `age` seconds ago), `dt` the measured period (s),
    /// `sample` the interval since the reading before it if it is new (`None`: no new reading came
    /// this period, and the estimator is not run on it again). Returns the twelve motors' commands.
    pub fn step<'s>(&self, state: &'s mut RuntimeState, frame: &SensorFrame, dt: f64, age: f64, sample: Option<f64>, mpc: &mut dyn MpcExecutor) -> &'s [MotorCommand; JOINT_COUNT] {
        self.step_perceiving(state, frame, dt, age, sample, mpc, Perception::Estimated)
    }

    /// [`Runtime::step`] with the controller's state and ground from `perception`.
    #[allow(clippy::too_many_arguments)]
    pub fn step_perceiving<'s>(&self, state: &'s mut RuntimeState, frame: &SensorFrame, dt: f64, age: f64, sample: Option<f64>, mpc: &mut dyn MpcExecutor, perception: Perception<'_>) -> &'s [MotorCommand; JOINT_COUNT] {
        Period { rt: self, st: state }.step(frame, dt, age, sample, mpc, perception);
        &state.s.cmd
    }
}

impl RuntimeState {
    /// The state at power-on of a robot run by `runtime` (waiting for a usable reading), with `policy`
    /// picking the gaits while walking (where there is none, the commanded gait);
    /// [`RuntimeConfig::sequence`], if set, is the policy otherwise.
    pub fn new(runtime: &Runtime, policy: Option<Box<dyn GaitPolicy>>) -> Result<RuntimeState, String> {
        let config = &runtime.config;
        let policy = match (policy, config.sequence.is_empty()) {
            (Some(_), false) => return Err("sequence: a gait policy is given too; give one or the other".into()),
            (Some(p), true) => Some(p),
            (None, false) => Some(Box::new(GaitSequence::new(config.sequence.clone())?) as Box<dyn GaitPolicy>),
            (None, true) => None,
        };
        let gait = config.start_gait;
        let controller = LocomotionController::from_model(runtime.controller.clone(), gait).map_err(|e| format!("controller: {e}"))?;
        // Built now, restarted where the robot stands at the take-over (the loop allocates nothing).
        let imu = ImuReading { orientation: nalgebra::UnitQuaternion::identity(), gyroscope: Vector3::zeros(), accelerometer: Vector3::new(0.0, 0.0, 9.81) };
        let placeholder = StartPose { position: Vector3::new(0.0, 0.0, 0.3), imu, joints: JointReading { q: home_pose(), qd: [0.0; JOINT_COUNT] } };
        let estimator = StateEstimator::new(&runtime.model, config.estimator, &placeholder).map_err(|e| format!("estimator: {e}"))?;
        let s = Scalars {
            motion: config.start,
            walk_requested: config.walk_at_start,
            estimating: false,
            phase: Phase::Wait,
            phase_start: 0.0,
            time: 0.0,
            from: [0.0; JOINT_COUNT],
            lie_from: 0.0,
            hold: None,
            height_command: None,
            stop_requested: false,
            stop_again: false,
            fault: None,
            cmd: [MotorCommand::default(); JOINT_COUNT],
            telemetry: Telemetry::default(),
            walk_start: 0.0,
            last_xy: [0.0; 2],
            last_q: [0.0; JOINT_COUNT],
            foot_forces: [0.0; LEG_COUNT],
            requested: Some(gait),
            pd_limited: 0,
            sample: None,
            imu_lost: false,
            rest_since: None,
            trust_override: [None; LEG_COUNT],
            measured: None,
        };
        Ok(RuntimeState { controller, estimator, policy, s })
    }

    /// The state now, as a value. Clones the estimator, the controller's state and the policy: not for
    /// a real-time loop.
    pub fn snapshot(&self) -> RuntimeSnapshot {
        RuntimeSnapshot { s: self.s.clone(), controller: self.controller.snapshot(), estimator: self.estimator.clone(), policy: self.policy.as_ref().map(|p| p.clone_box()) }
    }

    /// Puts back a [`snapshot`](Self::snapshot) of a state of a runtime with the same settings and
    /// model (this state or another). Allocates: not for a real-time loop.
    pub fn restore(&mut self, snapshot: &RuntimeSnapshot) -> Result<(), String> {
        self.controller.restore(&snapshot.controller).map_err(|e| format!("controller: {e}"))?;
        self.s = snapshot.s.clone();
        self.estimator = snapshot.estimator.clone();
        self.policy = snapshot.policy.as_ref().map(|p| p.clone_box());
        Ok(())
    }

    /// Where it is.
    pub fn phase(&self) -> Phase {
        self.s.phase
    }

    /// The fault that put it into damping.
    pub fn fault(&self) -> Option<&Fault> {
        self.s.fault.as_ref()
    }

    /// What the last period did.
    pub fn telemetry(&self) -> &Telemetry {
        &self.s.telemetry
    }

    /// The controller (its statistics: MPC solves, solve times).
    pub fn controller(&self) -> &LocomotionController {
        &self.controller
    }

    /// The estimator, once the controller has taken over.
    pub fn estimator(&self) -> Option<&StateEstimator> {
        self.s.estimating.then_some(&self.estimator)
    }

    /// The motion commanded now.
    pub fn motion(&self) -> Motion {
        self.s.motion
    }

    /// The gait policy, if one picks the gaits.
    pub fn policy(&self) -> Option<&dyn GaitPolicy> {
        self.policy.as_deref()
    }

    /// The gait policy's switches.
    pub fn strategy_switches(&self) -> u32 {
        self.policy.as_ref().map_or(0, |p| p.switches())
    }

    /// PD targets moved to keep their torque within the limits.
    pub fn pd_limited(&self) -> u64 {
        self.s.pd_limited
    }

    /// The last period's motor commands.
    pub fn commands(&self) -> &[MotorCommand; JOINT_COUNT] {
        &self.s.cmd
    }

    /// The state the controller was given in the last period (the estimate, or the state given to
    /// [`Perception::Given`]); `None` before the take-over.
    pub fn measured(&self) -> Option<&RobotState> {
        self.s.measured.as_ref()
    }

    /// Takes an action.
    pub fn act(&mut self, action: Action) {
        match action {
            Action::Walk => self.s.walk_requested = true,
            Action::Stop => {
                // A second stop while resting ends the rest.
                self.s.stop_again = self.s.stop_requested && self.s.phase == Phase::LieDown;
                self.s.stop_requested = true;
            }
            Action::Damp => self.s.enter_fault(Fault::Commanded),
        }
    }

    /// Puts `trust` in place of the contact detector's trust in each leg's contact (`None`: the
    /// detector's own), from the next period on: a contact detector's fault, for fault studies.
    pub fn override_contact_trust(&mut self, trust: [Option<f64>; LEG_COUNT]) {
        self.s.trust_override = trust;
    }

    /// True once it has finished (lying down) or is in damping after a fault.
    pub fn finished(&self) -> bool {
        matches!(self.s.phase, Phase::Done | Phase::Damping)
    }
}

impl Scalars {
    fn enter(&mut self, phase: Phase) {
        self.phase = phase;
        self.phase_start = self.time;
    }

    fn enter_fault(&mut self, fault: Fault) {
        if self.fault.is_none() {
            self.fault = Some(fault);
        }
        self.enter(Phase::Damping);
    }
}

/// One period of a runtime on one state: the settings and the state, borrowed together.
struct Period<'a> {
    rt: &'a Runtime,
    st: &'a mut RuntimeState,
}

impl Period<'_> {
    fn enter(&mut self, phase: Phase) {
        self.st.s.enter(phase);
    }

    fn enter_fault(&mut self, fault: Fault) {
        self.st.s.enter_fault(fault);
    }

    /// A reading that came between two periods (the robot publishes at its own rate): the estimator
    /// takes it, `interval` seconds after the one before, so that every sample is integrated once.
    fn absorb(&mut self, frame: &SensorFrame, interval: f64) {
        if !self.st.s.estimating || !matches!(self.st.s.phase, Phase::Balance | Phase::Walk | Phase::Stopping) {
            return;
        }
        let (imu, joints) = frame.readings();
        let trust = self.contact_trust();
        if let Err(e) = self.st.estimator.update(&EstimatorInput { dt: interval, imu: (!frame.imu_lost).then_some(imu), joints, contact_trust: trust }) {
            self.enter_fault(Fault::Controller(e.to_string()));
        }
    }

    fn contact_trust(&self) -> [f64; LEG_COUNT] {
        let mut trust = match self.rt.config.foot_force_trust {
            Some([low, high]) => self.st.s.foot_forces.map(|f| force_trust(f, low, high)),
            None => self.st.controller.schedule_contact_trust(),
        };
        for (t, o) in trust.iter_mut().zip(&self.st.s.trust_override) {
            if let Some(o) = o {
                *t = *o;
            }
        }
        trust
    }

    fn step(&mut self, frame: &SensorFrame, dt: f64, age: f64, sample: Option<f64>, mpc: &mut dyn MpcExecutor, perception: Perception<'_>) {
        self.st.s.sample = sample;
        self.st.s.imu_lost = frame.imu_lost;
        let (imu, joints) = frame.readings();
        self.st.s.foot_forces = frame.foot_force;
        if self.st.s.phase == Phase::Wait && self.rt.config.standing_start {
            // On its feet already: the controller takes over at the first reading.
            match self.take_over(&imu, &joints) {
                Ok(()) => self.enter(Phase::Balance),
                Err(f) => self.enter_fault(f),
            }
        }
        if self.st.s.phase == Phase::Wait {
            // A simulator may publish before its first step (a zero quaternion): wait for a real state.
            let norm = frame.quaternion_norm();
            // … and for the robot to be at rest (a simulator may drop it onto the floor first).
            let resting = imu.gyroscope.norm() < 0.2 && (imu.accelerometer.norm() - 9.81).abs() < 1.0;
            // (No timeout while waiting: nothing is commanded but damping, and discovery may pause the stream.)
            let usable = (norm - 1.0).abs() < 0.01 && self.rt.limits.check(frame, &imu, &joints, 0.0, false).is_none();
            self.st.s.rest_since = if usable && resting { self.st.s.rest_since.or(Some(self.st.s.time)) } else { None };
            if self.st.s.rest_since.is_some_and(|t0| self.st.s.time - t0 >= REST_BEFORE_STANDING) {
                self.st.s.from = joints.q;
                self.enter(Phase::StandUp);
            } else if self.st.s.time > WAIT_LIMIT {
                self.enter_fault(Fault::NonFinite);
            }
        } else if !self.st.finished()
            && let Some(fault) = self.rt.limits.check(frame, &imu, &joints, age, self.st.s.phase != Phase::StandUp)
        {
            self.enter_fault(fault);
        }
        let tau = self.command(&imu, &joints, mpc, perception);
        self.st.s.telemetry.accelerometer = imu.accelerometer.into();
        self.st.s.telemetry.gyroscope = imu.gyroscope.into();
        self.account(frame, &joints, &tau, dt);
        // The clock: the time of the next reading.
        self.st.s.time += dt;
    }

    /// Joint PD to `target` with the torques `feedforward` (the held pose: the controller's last ones,
    /// so that the motors take over the weight it carried without a jolt).
    fn pd(&mut self, target: &[f64; JOINT_COUNT], feedforward: &[f64; JOINT_COUNT], joints: &JointReading) -> [f64; JOINT_COUNT] {
        let [kp, kd] = self.rt.config.stand_gains;
        let (tau, limited) = joint_pd(&mut self.st.s.cmd, target, feedforward, joints, kp, kd, &self.rt.limits.effort);
        self.st.s.pd_limited += u64::from(limited);
        tau
    }

    fn interpolated(&self, target: &[f64; JOINT_COUNT], duration: f64) -> [f64; JOINT_COUNT] {
        let s = smoothstep((self.st.s.time - self.st.s.phase_start) / duration);
        std::array::from_fn(|i| self.st.s.from[i] + s * (target[i] - self.st.s.from[i]))
    }

    fn command(&mut self, imu: &ImuReading, joints: &JointReading, mpc: &mut dyn MpcExecutor, perception: Perception<'_>) -> [f64; JOINT_COUNT] {
        let in_phase = self.st.s.time - self.st.s.phase_start;
        match self.st.s.phase {
            Phase::StandUp => {
                let target = self.interpolated(&home_pose(), self.rt.config.stand_up_time);
                let tau = self.pd(&target, &[0.0; JOINT_COUNT], joints);
                if in_phase >= self.rt.config.stand_up_time + self.rt.config.settle_time {
                    match self.take_over(imu, joints) {
                        Ok(()) => self.enter(Phase::Balance),
                        Err(f) => self.enter_fault(f),
                    }
                }
                tau
            }
            Phase::Balance | Phase::Walk | Phase::Stopping => self.locomote(imu, joints, mpc, perception),
            Phase::LieDown => match self.st.s.hold {
                None => {
                    let tau = self.locomote(imu, joints, mpc, perception);
                    if self.st.s.phase == Phase::LieDown && in_phase >= self.rt.config.lie_down_time + LIE_DOWN_SETTLE {
                        self.st.s.hold = Some(Hold { q: joints.q, tau });
                    }
                    tau
                }
                Some(hold) => {
                    let tau = self.pd(&hold.q, &hold.tau, joints);
                    let held = in_phase - self.rt.config.lie_down_time - LIE_DOWN_SETTLE;
                    if held >= self.rt.config.rest_time || self.st.s.stop_again {
                        self.enter(Phase::Done);
                    }
                    tau
                }
            },
            // Done: the crouch stays held by the motors' PD (the drivers keep the last command).
            Phase::Done => match self.st.s.hold {
                Some(hold) => self.pd(&hold.q, &hold.tau, joints),
                None => self.command_damping(joints),
            },
            Phase::Wait | Phase::Damping => self.command_damping(joints),
        }
    }

    /// The estimator starts where the robot stands (its height from the leg kinematics, feet on the
    /// ground) and the controller takes over standing.
    fn take_over(&mut self, imu: &ImuReading, joints: &JointReading) -> Result<(), Fault> {
        let r = imu.orientation;
        let mut depth = 0.0;
        for leg in 0..LEG_COUNT {
            let k = self.rt.model.leg_kinematics(leg, [joints.q[3 * leg], joints.q[3 * leg + 1], joints.q[3 * leg + 2]]);
            depth += (r * k.foot).z / LEG_COUNT as f64;
        }
        let height = -depth + self.rt.model.legs[0].foot_radius;
        let start = StartPose { position: Vector3::new(0.0, 0.0, height), imu: *imu, joints: *joints };
        self.st.estimator.restart(&start).map_err(|e| Fault::Controller(e.to_string()))?;
        self.st.s.estimating = true;
        // Bumpless: the controller holds the body where it stands and raises it at HEIGHT_RATE. (Asked
        // for its own 0.34 m at once from the stand-up's 0.26, it pushed 2.4 times the stand-up's calf
        // torque; unitree_mujoco's Go2 shot up and a calf left its range.)
        // A robot spawned standing ([`RuntimeConfig::standing_start`]) stands in the stand pose, not in
        // the stand-up's crouch: the controller carries it at its height from the first period (the
        // studies' timeline: walking starts when the balance time is over).
        let standing = height + (r * self.st.controller.model().com_in_base).z;
        self.st.s.height_command = Some(if self.rt.config.standing_start { self.height_target() } else { standing });
        self.st.s.last_xy = [0.0, 0.0];
        self.st.controller.set_mode(Mode::Stand);
        Ok(())
    }

    fn locomote(&mut self, imu: &ImuReading, joints: &JointReading, mpc: &mut dyn MpcExecutor, perception: Perception<'_>) -> [f64; JOINT_COUNT] {
        let trust = self.contact_trust();
        let estimator = &mut self.st.estimator;
        if let Some(interval) = self.st.s.sample {
            let input = EstimatorInput { dt: interval, imu: (!self.st.s.imu_lost).then_some(*imu), joints: *joints, contact_trust: trust };
            if let Err(e) = estimator.update(&input) {
                self.enter_fault(Fault::Controller(e.to_string()));
                return self.command_damping(joints);
            }
        }
        if estimator.diverged() {
            self.enter_fault(Fault::EstimatorDiverged);
            return self.command_damping(joints);
        }
        let (measured, plane, given): (RobotState, GroundPlane, Option<&dyn Ground>) = match perception {
            Perception::Estimated => (estimator.robot_state(self.st.s.time, joints), estimator.estimate().ground, None),
            Perception::Given(state, ground) => {
                // The gait choice reads the plane under the base.
                let p = state.base_position;
                let plane = GroundPlane { x0: p.x, y0: p.y, height: ground.height(p.x, p.y), incline: ground.incline(p.x, p.y), cross_incline: 0.0 };
                (*state, plane, Some(ground))
            }
            Perception::GivenOnEstimatedGround(state, ground) => (*state, estimator.estimate().ground, Some(ground)),
        };
        let ground = given.unwrap_or(&plane);
        self.st.s.measured = Some(measured);
        self.update_height_command();
        let yaw = measured.base_orientation.euler_angles().2;
        let moving = measured.base_linear_velocity.x * yaw.cos() + measured.base_linear_velocity.y * yaw.sin();
        self.transitions(&plane, yaw, moving);
        match self.st.controller.tick_motors_with(&measured, ground, mpc) {
            Ok(commands) => {
                self.st.s.cmd = commands;
                std::array::from_fn(|i| commands[i].torque_at(joints.q[i], joints.qd[i]))
            }
            Err(e) => {
                self.enter_fault(Fault::Controller(e.to_string()));
                self.command_damping(joints)
            }
        }
    }

    fn command_damping(&mut self, joints: &JointReading) -> [f64; JOINT_COUNT] {
        damping(&mut self.st.s.cmd, self.rt.config.damping_kd);
        joints.qd.map(|qd| -self.rt.config.damping_kd * qd)
    }

    /// The height command: lowered to [`LIE_DOWN_HEIGHT`] over the lie-down's time while lying down,
    /// otherwise one period nearer the target at the speed command.
    fn update_height_command(&mut self) {
        if self.st.s.phase == Phase::LieDown {
            let s = smoothstep((self.st.s.time - self.st.s.phase_start) / self.rt.config.lie_down_time);
            self.st.s.height_command = Some(self.st.s.lie_from + s * (LIE_DOWN_HEIGHT - self.st.s.lie_from));
        } else if let Some(h) = self.st.s.height_command {
            let target = self.height_target();
            let step = HEIGHT_RATE * self.rt.config.period;
            self.st.s.height_command = Some(if (target - h).abs() > step { h + step * (target - h).signum() } else { target });
        }
    }

    /// The height the body is carried at: that of the faster of the speed asked for and the ramped
    /// speed command, so that the body is up before it speeds up and comes down only once it has
    /// slowed. (Rising with the ramped speed, from 0.31 to 0.34 m between 0.5 and 1.0 m/s,
    /// unitree_mujoco's Go2 sank instead in 2 of 7 trots at 1.0 m/s; docs/daemon.md.)
    fn height_target(&self) -> f64 {
        let asked = if self.st.s.phase == Phase::Stopping { 0.0 } else { self.st.s.motion.forward };
        self.rt.config.body_height.at(asked.abs().max(self.st.controller.speed_command().abs()))
    }

    /// Balance → walk → stopping → lie down, and the motion and gait handed to the controller.
    fn transitions(&mut self, ground: &quadgait_model::GroundPlane, yaw: f64, moving: f64) {
        let in_phase = self.st.s.time - self.st.s.phase_start;
        match self.st.s.phase {
            Phase::Balance if self.st.s.stop_requested => {
                self.lie_down();
            }
            Phase::Balance if in_phase >= self.rt.config.balance_time && self.st.s.walk_requested && self.st.s.height_command == Some(self.height_target()) => {
                self.st.controller.set_mode(Mode::Locomote);
                self.st.s.walk_start = self.st.s.time;
                self.enter(Phase::Walk);
            }
            Phase::Walk => {
                let over = self.rt.config.walk_duration.is_some_and(|d| self.st.s.time - self.st.s.walk_start >= d);
                if over || self.st.s.stop_requested {
                    self.enter(Phase::Stopping);
                }
            }
            Phase::Stopping if in_phase >= 0.5 && self.st.controller.speed_command().abs() < 0.02 && (self.feet_down() || in_phase >= STOPPING_LIMIT) => {
                self.lie_down();
                return;
            }
            _ => {}
        }
        if matches!(self.st.s.phase, Phase::Balance | Phase::LieDown) {
            self.st.controller.set_command(Command { body_height: self.st.s.height_command, ..Command::STAND });
        }
        if matches!(self.st.s.phase, Phase::Walk | Phase::Stopping) {
            let forward = if self.st.s.phase == Phase::Stopping { 0.0 } else { self.st.s.motion.forward };
            let (lateral, yaw_rate) = if self.st.s.phase == Phase::Stopping { (0.0, 0.0) } else { (self.st.s.motion.lateral, self.st.s.motion.yaw_rate) };
            self.st.controller.set_command(Command { forward_speed: forward, lateral_speed: lateral, yaw_rate, body_height: self.st.s.height_command });
            let input = PolicyInput { time: self.st.s.time, walking: self.st.s.time - self.st.s.walk_start, speed: forward.max(self.st.controller.speed_command()), ground, yaw, moving };
            let chosen = match self.st.policy.as_mut().map(|p| p.pick(&input)) {
                Some(Ok(g)) => g,
                Some(Err(e)) => {
                    self.enter_fault(Fault::Controller(e.to_string()));
                    return;
                }
                None => None,
            };
            let picked = chosen.or(self.st.s.motion.gait);
            let picked = picked.map(|g| if g == GaitId::Walk && self.st.s.time - self.st.s.walk_start < self.rt.config.walk_after { self.rt.config.start_gait } else { g });
            if let Some(g) = picked
                && Some(g) != self.st.s.requested
            {
                self.st.s.requested = Some(g);
                if let Err(e) = self.st.controller.request_gait(g) {
                    self.enter_fault(Fault::Controller(e.to_string()));
                }
            }
        }
    }

    /// Whether every foot is on the ground or about to land (the last tenth of its swing): the moment
    /// the controller may stand on four feet. (Standing mid-swing, Rapier's Go2 landed its swing foot
    /// under the body and touched the ground with a calf while lowering.)
    fn feet_down(&self) -> bool {
        self.st.controller.scheduler().legs().iter().all(|l| l.contact == Contact::Stance || l.progress >= 0.9)
    }

    /// The controller stands on all four feet and lowers the body (see [`Self::update_height_command`]).
    fn lie_down(&mut self) {
        self.st.s.lie_from = self.st.s.height_command.unwrap_or_else(|| self.height_target());
        self.st.s.hold = None;
        self.st.controller.set_mode(Mode::Stand);
        self.enter(Phase::LieDown);
    }

    fn account(&mut self, frame: &SensorFrame, joints: &JointReading, tau: &[f64; JOINT_COUNT], dt: f64) {
        self.st.s.last_q = joints.q;
        let t = &mut self.st.s.telemetry;
        t.q = joints.q;
        t.qd = joints.qd;
        t.tau = *tau;
        t.mpc_ms = self.st.controller.telemetry().mpc_time.as_secs_f64() * 1e3;
        t.time = self.st.s.time;
        t.energy += tau.iter().zip(&joints.qd).map(|(t, qd)| (t * qd).max(0.0)).sum::<f64>() * dt;
        t.battery_energy += frame.battery_power * dt;
        t.speed_command = self.st.controller.speed_command();
        t.gait = self.st.s.estimating.then(|| self.st.controller.scheduler().gait());
        if self.st.s.phase == Phase::Walk && self.st.controller.scheduler().action().is_none() {
            t.gaits_walked.note(self.st.controller.scheduler().gait(), self.st.s.time - self.st.s.walk_start);
        }
        t.saturated = self.st.controller.telemetry().saturated.count_ones();
        if self.st.s.estimating {
            let e = self.st.estimator.estimate();
            let p = e.position;
            let yaw = e.orientation.euler_angles().2;
            t.position = [p.x, p.y, p.z];
            let o = e.orientation.quaternion();
            t.orientation = [o.w, o.i, o.j, o.k];
            t.contact_trust = e.contact_trust;
            t.velocity = [e.velocity.x, e.velocity.y, e.velocity.z];
            t.forward_speed = e.velocity.x * yaw.cos() + e.velocity.y * yaw.sin();
            t.incline_deg = e.ground.incline_along(yaw).to_degrees();
            if matches!(self.st.s.phase, Phase::Walk | Phase::Stopping) {
                t.distance += (p.x - self.st.s.last_xy[0]).hypot(p.y - self.st.s.last_xy[1]);
            }
            self.st.s.last_xy = [p.x, p.y];
        }
    }
}
