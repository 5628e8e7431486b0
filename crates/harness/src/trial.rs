//! One trial: the robot spawned standing at the start of a terrain, standing for a while, then
//! accelerating to the commanded speed in its gait, settling, and an evaluation window at steady speed.

use std::time::Instant;

use nalgebra::Vector3;
use quadgait_control::{ControllerConfig, InlineMpc, LocomotionController};
use quadgait_estimation::EstimatorConfig;
use quadgait_gait_core::GaitId;
use quadgait_metrics::{MeterSample, MotorMetrics, MotorSample, TrialMeter, TrialMetrics};
use quadgait_model::{home_pose, Ground, RobotModel, Terrain, TerrainSpec, JOINT_COUNT};
use quadgait_runtime::{CommandLimits, DriveCommand, GaitPolicy, HeightBySpeed, Motion, Perception, Runtime, RuntimeConfig, RuntimeState};
use quadgait_sim_rapier::{ActuatorConfig, Actuators, SimConfig, SimError};
use serde::Serialize;

use crate::behaviour::Behaviour;
use crate::closed_loop::ClosedLoop;
use crate::error::TrialError;
use crate::estimated::{EstimationErrors, EstimationReferee, FaultySensors, Faults, LateContactFault, StateSource};
use crate::falls::{fall_check, FallThresholds};
use crate::physics::{Engine, Physics};
use crate::plant::{RapierPlant, RapierPlantConfig, Spawn};
use crate::study_plant::StudyPlant;
use crate::rng::SeededRng;
use crate::robot_sensors::SensorConfig;
use crate::sensors::SensorNoise;

/// Seeded perturbations that make repetitions differ (SPEC §6). Defaults: joint angles ±0.02 rad, base
/// position ±0.01 m in x and y, yaw ±0.02 rad, ground friction uniform in μ ± 0.05.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Perturbations {
    /// Half-width of the uniform joint-angle perturbation (rad).
    pub joint_angle: f64,
    /// Half-width of the base x and y perturbation (m).
    pub position: f64,
    /// Half-width of the yaw perturbation (rad).
    pub yaw: f64,
    /// Half-width of the friction band around the nominal μ.
    pub friction: f64,
}

impl Default for Perturbations {
    fn default() -> Self {
        Perturbations { joint_angle: 0.02, position: 0.01, yaw: 0.02, friction: 0.05 }
    }
}

/// The timeline and setup of a trial.
#[derive(Clone, Debug)]
pub struct TrialConfig {
    /// The gait.
    pub gait: GaitId,
    /// Commanded forward speed (m/s).
    pub speed: f64,
    /// The terrain.
    pub terrain: TerrainSpec,
    /// Length of the evaluation window at steady speed (s). Default 10.
    pub duration: f64,
    /// Standing time before the gait starts (s). Default 0.5.
    pub stand_time: f64,
    /// Time after the speed ramp before the evaluation window opens (s). Default 1.0.
    pub settle_time: f64,
    /// Seed of the perturbations and the sensor noise.
    pub seed: u64,
    /// Simulator settings; `friction` is the nominal μ the seed perturbs, `actuators` the world (default
    /// go2: the Go2's motors; see [`TrialConfig::with_actuators`]).
    pub sim: SimConfig,
    /// Controller settings. The controller is the same in both worlds: it is not told of the motors'
    /// armature, friction or delay (feed-forwards of them were tried and did not help; docs/actuators.md).
    pub controller: ControllerConfig,
    /// Where the controller's state comes from. Default [`StateSource::Estimated`]: the simulated
    /// sensors ([`TrialConfig::sensors`]) through the state estimator ([`TrialConfig::estimator`]), and
    /// the estimator's ground plane instead of the terrain.
    pub state: StateSource,
    /// The simulated Go2 sensors (estimated state only).
    pub sensors: SensorConfig,
    /// The state estimator's settings (estimated state only).
    pub estimator: EstimatorConfig,
    /// Faults injected into the sensors and the ground (estimated state only). Default none.
    pub faults: Faults,
    /// Noise added to the true state the controller reads (ground-truth state only). Default none.
    pub noise: SensorNoise,
    /// Age of what the controller reads (s), a whole number of simulator steps: at time t it is given
    /// the readings (estimated state) or the state (ground truth) of t − sensor_delay (the spawn's
    /// before that). Default 0.
    pub sensor_delay: f64,
    /// Fall thresholds.
    pub falls: FallThresholds,
    /// Perturbations.
    pub perturbations: Perturbations,
    /// The gait the robot starts stepping in when the stand ends; the trial's gait is then requested and
    /// the FSM leads there. Default trot: a run or a trot-run begins with a flight phase, which a
    /// standing robot cannot enter, and a bound from rest drops the unsupported end.
    pub start_gait: GaitId,
    /// A shove of the base during the trial, if any.
    pub push: Option<Push>,
    /// The runtime's behaviour: the studies' own, or the daemon's.
    pub behaviour: Behaviour,
    /// The physics engine of the plant. Default Rapier. With MuJoCo, `sim.dt` is its physics step (and
    /// the runtime's period), `sim.friction` the feet's and the ground's μ, `sim.actuators` only the
    /// command delay and the motor model that costs the torques in watts (MuJoCo's motors are the
    /// MJCF's, ideal within their control ranges). [`TrialConfig::on_engine`] sets the engine's defaults.
    pub engine: Engine,
}

/// A shove of the base: an impulse at its centre of mass at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Push {
    /// Simulated time of the push (s).
    pub time: f64,
    /// The impulse (N·s, world frame); e.g. (0, 10, 0) shoves a Go2 of 16 kg sideways at 0.6 m/s.
    pub impulse: [f64; 3],
}

impl TrialConfig {
    /// A trial of `gait` at `speed` on `terrain` with the defaults.
    pub fn new(gait: GaitId, speed: f64, terrain: TerrainSpec) -> TrialConfig {
        TrialConfig {
            gait,
            speed,
            terrain,
            duration: 10.0,
            stand_time: 0.5,
            settle_time: 1.0,
            seed: 0,
            sim: SimConfig { actuators: ActuatorConfig::default(), ..SimConfig::default() },
            controller: ControllerConfig::default(),
            state: StateSource::Estimated,
            sensors: SensorConfig::default(),
            estimator: EstimatorConfig::default(),
            faults: Faults::default(),
            noise: SensorNoise::NONE,
            sensor_delay: 0.0,
            falls: FallThresholds::default(),
            perturbations: Perturbations::default(),
            start_gait: GaitId::Trot,
            push: None,
            behaviour: Behaviour::STUDY,
            engine: Engine::Rapier,
        }
    }

    /// This trial on `engine` with the engine's own physics step and friction
    /// ([`Engine::default_dt`], [`Engine::default_friction`]).
    pub fn on_engine(mut self, engine: Engine) -> TrialConfig {
        self.engine = engine;
        self.sim.dt = engine.default_dt();
        self.sim.friction = engine.default_friction();
        self
    }

    /// This trial with the default actuators of `kind` (ideal, or the Go2's motors).
    pub fn with_actuators(mut self, kind: Actuators) -> TrialConfig {
        self.sim.actuators = ActuatorConfig::of(kind);
        self
    }

    /// This trial on the state from `state` (estimated, or the simulator's ground truth).
    pub fn with_state(mut self, state: StateSource) -> TrialConfig {
        self.state = state;
        self
    }

    /// Time at which the evaluation window opens (s): after the stand, the speed ramp or the transitions
    /// from the start gait (whichever is longer; a walk the daemon's behaviour steps in the start gait
    /// first begins its transitions after that), and the settling time.
    pub fn window_start(&self) -> f64 {
        let ramp = self.speed.abs() / self.controller.max_acceleration;
        let delay = if self.gait == GaitId::Walk { self.behaviour.walk_delay() } else { 0.0 };
        let transitions = delay + quadgait_gait_core::ActionPlan::between(self.start_gait, self.gait).len() as f64 * self.controller.transition_duration;
        self.stand_time + ramp.max(transitions) + self.settle_time
    }

    /// Total simulated time (s).
    pub fn total_time(&self) -> f64 {
        self.window_start() + self.duration
    }

    /// Checks the trial's own settings (the simulator and controller check theirs when built); the
    /// error names the field.
    pub fn validate(&self) -> Result<(), TrialError> {
        if !self.engine.available() {
            return Err(TrialError::config("engine", format!("this build has no {} engine: build with the `mujoco` feature (scripts/mujoco cargo build --release --features mujoco)", self.engine)));
        }
        if self.engine == Engine::Mujoco && self.faults.foot_slip.is_some() {
            return Err(TrialError::config("faults.foot_slip", "a foot slip is injected on the Rapier engine only".into()));
        }
        if !(self.speed.is_finite() && self.speed >= 0.0 && self.speed <= 5.0) {
            return Err(TrialError::config("speed", format!("{} m/s is outside [0, 5]", self.speed)));
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(TrialError::config("duration", format!("{} s is not a finite positive number", self.duration)));
        }
        for (field, v) in [("stand_time", self.stand_time), ("settle_time", self.settle_time)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(TrialError::config(field, format!("{v} s is not a finite non-negative number")));
            }
        }
        let ticks = self.sensor_delay / self.sim.dt;
        if !(self.sensor_delay.is_finite() && (0.0..=0.1).contains(&self.sensor_delay)) || (ticks - ticks.round()).abs() > 1e-6 {
            return Err(TrialError::config("sensor_delay", format!("{} s is not a whole number of {} s steps in [0, 0.1]", self.sensor_delay, self.sim.dt)));
        }
        self.sensors.validate()?;
        self.estimator.validate().map_err(|e| TrialError::config(e.field, e.reason))?;
        self.faults.validate(self.total_time())?;
        if let Err((field, v)) = self.noise.validate() {
            return Err(TrialError::config(field, format!("{v} is not a finite non-negative standard deviation")));
        }
        if let Some(push) = &self.push {
            if !(push.time.is_finite() && push.time >= 0.0 && push.time < self.total_time()) {
                return Err(TrialError::config("push.time", format!("{} s is outside the trial [0, {:.2}) s", push.time, self.total_time())));
            }
            if !push.impulse.iter().all(|v| v.is_finite()) {
                return Err(TrialError::config("push.impulse", format!("{:?} N·s is not finite", push.impulse)));
            }
        }
        Ok(())
    }
}

/// What happened in a trial.
#[derive(Clone, Debug, Serialize)]
pub struct TrialOutcome {
    /// True if the robot did not fall.
    pub success: bool,
    /// Why it fell, with the time.
    pub fall_reason: Option<String>,
    /// Mean forward speed along the ground over the evaluation window (m/s).
    pub mean_speed: f64,
    /// Distance travelled along the ground over the evaluation window (m).
    pub distance: f64,
    /// Distance travelled along the ground over the whole trial (m).
    pub total_distance: f64,
    /// Simulated time (s).
    pub sim_time: f64,
    /// Wall time (s).
    pub wall_time: f64,
    /// Real-time factor: simulated over wall seconds.
    pub rtf: f64,
    /// MPC solves and failures.
    pub mpc_solves: u64,
    /// MPC solves that failed.
    pub mpc_failures: u64,
    /// Control ticks without a valid MPC plan (the last plan, then the balance controller; see control).
    pub fallback_ticks: u64,
    /// Median-free mean MPC solve time (ms).
    pub mpc_mean_ms: f64,
    /// Ticks with a torque at its limit.
    pub saturated_ticks: u64,
    /// Cost of transport over the window (1.25 for a fall).
    pub cot: f64,
    /// Mean stability index over the window (1.36 for a fall).
    pub stb: f64,
    /// Positive mechanical energy over the window (J).
    pub energy: f64,
    /// The physics engine the numbers come from.
    pub engine: Engine,
    /// The ground's friction μ (nominal; each seed perturbs it): Rapier's ground, MuJoCo's feet and
    /// ground alike.
    pub friction: f64,
    /// The actuators of the simulated robot (the world the numbers come from).
    pub actuators: Actuators,
    /// Where the controller's state came from.
    pub state: StateSource,
    /// The runtime's behaviour (the studies', the daemon's, or some of its elements).
    pub behaviour: Behaviour,
    /// How far the estimate was from the truth (estimated state only).
    pub estimation: Option<EstimationErrors>,
    /// Electrical CoT over the window, E_el / (m g Δs) (8 for a fall).
    pub cot_electrical: f64,
    /// What the motors did over the window: electrical energy, copper loss, friction loss, share of
    /// joint-ticks on the torque–speed envelope, peak and 99th-percentile |q̇| per joint.
    pub motors: MotorMetrics,
    /// Median CoT of the window's complete strides (NaN if none completed).
    pub stride_cot_median: f64,
    /// Complete strides in the window.
    pub strides: usize,
    /// Base position at the end (m).
    pub final_position: [f64; 3],
}

/// The metrics' view of the simulator's last step; `limited` has bit i set if joint i's torque was
/// limited in it.
fn meter_sample(sim: &dyn Physics, stride_start: bool, limited: u16) -> MeterSample<'_> {
    let s = sim.state();
    let ground = sim.terrain();
    let power = sim.motor_power();
    let motors = MotorSample {
        electrical: power.iter().map(|p| p.electrical).sum(),
        copper: power.iter().map(|p| p.copper).sum(),
        friction: sim.friction_power().iter().sum(),
        limited_joints: limited.count_ones(),
    };
    MeterSample {
        dt: sim.dt(),
        torques: sim.applied_torques(),
        joint_velocities: &s.qd,
        velocity: s.base_linear_velocity,
        angular_velocity: s.base_angular_velocity,
        orientation: s.roll_pitch_yaw(),
        ground_normal: ground.normal(s.base_position.x, s.base_position.y),
        ground_pitch: ground.ground_pitch(s.base_position.x, s.base_position.y),
        stride_start,
        motors,
    }
}

/// Velocity along the ground in the heading direction (m/s).
pub fn forward_speed(sim: &dyn Physics) -> f64 {
    let s = sim.state();
    let p = s.base_position;
    let along = sim.terrain().along_heading(p.x, p.y, s.roll_pitch_yaw().2);
    s.base_linear_velocity.dot(&along)
}

/// The runtime's settings for a study of `config`: the robot starts on its feet (the robot spawned
/// standing) and balances for the stand time, then walks at the trial's speed in its gait from the
/// start gait; one control period per physics step, the study's controller and estimator.
pub fn study_runtime(config: &TrialConfig) -> RuntimeConfig {
    let mut runtime = RuntimeConfig::at_loop_hz(1.0 / config.sim.dt);
    runtime.period = config.sim.dt;
    runtime.standing_start = true;
    runtime.start_gait = config.start_gait;
    runtime.walk_after = 0.0;
    runtime.balance_time = config.stand_time;
    runtime.walk_at_start = true;
    runtime.start = Motion { forward: config.speed, lateral: 0.0, yaw_rate: 0.0, gait: Some(config.gait) };
    runtime.limits = CommandLimits { forward: [0.0, MAX_SPEED], ..CommandLimits::default() };
    runtime.remote = false;
    runtime.body_height = HeightBySpeed::fixed(config.controller.body_height);
    runtime.controller = config.controller;
    runtime.estimator = config.estimator;
    runtime.foot_force_trust = config.sensors.foot_forces.then_some([config.sensors.contact_force_low, config.sensors.contact_force_high]);
    config.behaviour.apply(&mut runtime);
    runtime
}

/// The fastest speed a trial may command (m/s).
const MAX_SPEED: f64 = 5.0;

/// What the referee keeps: the distance, the window's metrics, the fall.
struct Referee {
    window_start: f64,
    falls: FallThresholds,
    distance: f64,
    window_distance: f64,
    fall: Option<String>,
    meter: TrialMeter,
    last_clock: f64,
}

impl Referee {
    /// After a physics step of `plant` under the runtime in `state`.
    fn after_physics_step(&mut self, plant: &StudyPlant, state: &RuntimeState) {
        if self.fall.is_some() {
            return;
        }
        let sim = plant.physics();
        let dt = sim.dt();
        let d = forward_speed(sim) * dt;
        self.distance += d;
        let clock = state.controller().scheduler().clock();
        let stride_start = clock < self.last_clock;
        self.last_clock = clock;
        if sim.state().time > self.window_start {
            self.window_distance += d;
            self.meter.add(&meter_sample(sim, stride_start, plant.clamped()));
        }
        self.fall = fall_check(sim, &self.falls);
    }
}

/// Everything a running trial holds, so that callers (recorders, transitions, strategies) can step
/// it: the plant (the simulator, the Go2's sensors, the injected faults) driven by the runtime
/// ([`Runtime`]) in a [`ClosedLoop`], and the referee (falls, metrics, estimation errors) on the
/// plant's truth.
pub struct TrialRun {
    /// The configuration.
    pub config: TrialConfig,
    closed: ClosedLoop<FaultySensors<StudyPlant>>,
    terrain: Terrain,
    /// The noise source of the ground-truth state (`None` without noise).
    sensor_rng: Option<SeededRng>,
    /// The last true states, newest last, for the ground-truth state's delay (empty without one).
    history: std::collections::VecDeque<quadgait_model::RobotState>,
    late_contact: LateContactFault,
    estimation: Option<EstimationReferee>,
    referee: Referee,
    started: Instant,
    pushed: bool,
    slipping: Option<bool>,
    gaits_on_estimated_ground: bool,
}

impl TrialRun {
    /// Builds the plant and the runtime of `config`, with the seed's perturbations, robot standing.
    pub fn new(model: &RobotModel, config: TrialConfig) -> Result<TrialRun, TrialError> {
        TrialRun::with_policy(model, config, None)
    }

    /// [`TrialRun::new`] with `policy` picking the gaits while walking (the trial's gait is the
    /// commanded one where it has none).
    pub fn with_policy(model: &RobotModel, config: TrialConfig, policy: Option<Box<dyn GaitPolicy>>) -> Result<TrialRun, TrialError> {
        config.validate()?;
        let mut rng = SeededRng::new(config.seed);
        let p = config.perturbations;
        let mut sim_config = config.sim;
        sim_config.friction = (config.sim.friction + rng.uniform(-p.friction, p.friction)).max(0.0);
        let mut q: [f64; JOINT_COUNT] = home_pose();
        for v in &mut q {
            *v += rng.uniform(-p.joint_angle, p.joint_angle);
        }
        let (x, y) = (rng.uniform(-p.position, p.position), rng.uniform(-p.position, p.position));
        let yaw = rng.uniform(-p.yaw, p.yaw);
        let spawn = Spawn::Standing { q, x, y, yaw };
        let plant = match config.engine {
            Engine::Rapier => {
                let plant_config = RapierPlantConfig { sim: sim_config, sensors: config.sensors, seed: config.seed, imu_position: config.estimator.imu_position };
                StudyPlant::Rapier(RapierPlant::new(model, &config.terrain, &plant_config, spawn)?)
            }
            #[cfg(feature = "mujoco")]
            Engine::Mujoco => StudyPlant::Mujoco(Box::new(crate::mujoco_plant::MujocoPlant::new(model, &Terrain::new(&config.terrain), &sim_config, config.sensors, config.seed, spawn)?)),
            #[cfg(not(feature = "mujoco"))]
            Engine::Mujoco => unreachable!("validate refuses an engine the build lacks"),
        };
        let delay = (config.sensor_delay / config.sim.dt).round() as usize;
        let estimated = config.state == StateSource::Estimated;
        let plant = FaultySensors::new(plant, config.faults, if estimated { delay } else { 0 });
        let runtime_config = study_runtime(&config);
        let mpc = InlineMpc::new(runtime_config.controller.mpc).map_err(|e| TrialError::config("controller.mpc", e.to_string()))?;
        let runtime = Runtime::new(model, runtime_config).map_err(|e| TrialError::config("runtime", e))?;
        let state = RuntimeState::new(&runtime, policy).map_err(|e| TrialError::config("runtime", e))?;
        let closed = ClosedLoop::new(plant, runtime, state, Box::new(mpc)).map_err(|e| TrialError::config("sim.dt", e))?;
        let sensor_rng = (!config.noise.is_none()).then(|| SeededRng::new(config.seed ^ 0x5eed));
        let referee = Referee { window_start: config.window_start(), falls: config.falls, distance: 0.0, window_distance: 0.0, fall: None, meter: TrialMeter::new(model.total_mass(), config.sim.gravity), last_clock: 0.0 };
        let history = std::collections::VecDeque::with_capacity(delay + 1);
        Ok(TrialRun {
            terrain: Terrain::new(&config.terrain),
            late_contact: LateContactFault::new(config.faults.late_contact),
            estimation: estimated.then(EstimationReferee::default),
            config,
            closed,
            sensor_rng,
            history,
            referee,
            started: Instant::now(),
            pushed: false,
            slipping: None,
            gaits_on_estimated_ground: false,
        })
    }

    /// The plant's physics: the engine's truth (state, terrain, contacts, torques, power).
    pub fn sim(&self) -> &dyn Physics {
        self.closed.plant().inner().physics()
    }

    /// The plant.
    pub fn plant(&self) -> &StudyPlant {
        self.closed.plant().inner()
    }

    /// The runtime's state.
    pub fn runtime_state(&self) -> &RuntimeState {
        self.closed.state()
    }

    /// The runtime's controller.
    pub fn controller(&self) -> &LocomotionController {
        self.closed.state().controller()
    }

    /// Advances one control period: stand, then locomote at the ramped speed. Returns false once the
    /// robot fell (or the runtime went into damping).
    pub fn step(&mut self) -> Result<bool, TrialError> {
        if self.referee.fall.is_some() {
            return Ok(false);
        }
        let t = self.sim().state().time;
        if let Some(push) = self.config.push
            && !self.pushed
            && t >= push.time - 1e-9
        {
            self.closed.plant_mut().inner_mut().apply_base_impulse(&Vector3::from(push.impulse))?;
            self.pushed = true;
        }
        if let Some(slip) = self.config.faults.foot_slip {
            let on = t >= slip.time - 1e-9 && t < slip.time + slip.duration - 1e-9;
            if self.slipping != Some(on) {
                self.closed.plant_mut().inner_mut().set_foot_friction(slip.leg, on.then_some(slip.friction))?;
                self.slipping = Some(on);
            }
        }
        let trust = self.late_contact.trust_override(self.closed.state().controller(), t);
        self.closed.state_mut().override_contact_trust(trust);
        let truth = *self.sim().state();
        let given = (self.config.state == StateSource::GroundTruth).then(|| self.ground_truth_measurement());
        let referee = &mut self.referee;
        let perception = match &given {
            None => Perception::Estimated,
            Some(m) if self.gaits_on_estimated_ground => Perception::GivenOnEstimatedGround(m, &self.terrain),
            Some(m) => Perception::Given(m, &self.terrain),
        };
        let result = self.closed.step_observed(perception, &mut |plant, state| referee.after_physics_step(plant.inner(), state));
        match result {
            Ok(_) => {}
            Err(SimError::Diverged { time }) => {
                self.referee.fall = Some(format!("the simulation diverged at t = {time:.2} s"));
                return Ok(false);
            }
            Err(e) => return Err(e.into()),
        }
        if let (Some(estimation), Some(estimator)) = (self.estimation.as_mut(), self.closed.state().estimator()) {
            estimation.record(&truth, &self.terrain, estimator, t > self.referee.window_start);
        }
        if self.referee.fall.is_none()
            && let Some(fault) = self.closed.state().fault()
        {
            self.referee.fall = Some(format!("the runtime went into damping ({fault}) at t = {:.2} s", self.sim().state().time));
        }
        Ok(self.referee.fall.is_none())
    }

    /// The true state through the sensor delay and the additive noise (ground-truth state).
    fn ground_truth_measurement(&mut self) -> quadgait_model::RobotState {
        let delay = (self.config.sensor_delay / self.config.sim.dt).round() as usize;
        let now = *self.sim().state();
        let sensed = if delay == 0 {
            now
        } else {
            self.history.push_back(now);
            if self.history.len() > delay + 1 {
                self.history.pop_front();
            }
            self.history[0]
        };
        match self.sensor_rng.as_mut() {
            Some(rng) => self.config.noise.measure(&sensed, rng),
            None => sensed,
        }
    }

    /// The state the controller read in the last period: the estimate, or the true state with the
    /// sensor delay and noise (the true state before the first period).
    pub fn measured(&self) -> &quadgait_model::RobotState {
        self.closed.state().measured().unwrap_or_else(|| self.sim().state())
    }

    /// The estimator's ground plane under the feet (estimated state only).
    pub fn ground_estimate(&self) -> Option<&quadgait_model::GroundPlane> {
        self.estimate().map(|e| &e.ground)
    }

    /// The estimator's last estimate (estimated state only).
    pub fn estimate(&self) -> Option<&quadgait_estimation::Estimate> {
        self.estimation.as_ref().and(self.closed.state().estimator()).map(|e| e.estimate())
    }

    /// The estimate's errors so far (estimated state only).
    pub fn estimation_errors(&self) -> Option<EstimationErrors> {
        self.estimation.as_ref().map(|e| e.errors())
    }

    /// The instantaneous STB of the current state (SPEC §5).
    pub fn stability(&self) -> f64 {
        meter_sample(self.sim(), false, 0).stability()
    }

    /// Commands a new forward speed (m/s) from the next period on, ramped at the controller's
    /// acceleration limit (given during the stand, it is commanded when the stand ends). The
    /// evaluation window still opens after the ramp to the trial's own speed.
    pub fn set_forward_speed(&mut self, speed: f64) -> Result<(), TrialError> {
        self.closed.drive(&DriveCommand { forward: Some(speed), ..DriveCommand::default() }).map_err(|e| TrialError::config("speed", e.to_string()))
    }

    /// A height scan of the ground ahead to the runtime's gait policy.
    pub fn see_ahead(&mut self, scan: &quadgait_runtime::HeightScan) {
        self.closed.see_ahead(scan);
    }

    /// Asks for `gait` from the next period on (the FSM leads there).
    pub fn request_gait(&mut self, gait: GaitId) {
        // A gait alone is within any limits.
        let _ = self.closed.drive(&DriveCommand { gait: Some(gait), ..DriveCommand::default() });
    }

    /// On ground-truth state, the runtime's gait policy reads the estimator's ground plane under the
    /// feet instead of the true terrain under the base (a study of the terrain sensing alone).
    pub fn gaits_on_estimated_ground(&mut self) {
        self.gaits_on_estimated_ground = true;
    }

    /// Makes `gait` the trial's gait before the trial starts walking: the gait commanded at the
    /// stand's end, and the evaluation window opens after the transitions to it.
    pub fn set_trial_gait(&mut self, gait: GaitId) {
        self.config.gait = gait;
        self.referee.window_start = self.config.window_start();
        self.request_gait(gait);
    }

    /// The fall, if the robot fell.
    pub fn fall(&self) -> Option<&str> {
        self.referee.fall.as_deref()
    }

    /// Runs to the end of the trial (or the fall) and summarises it.
    pub fn run_to_end(self) -> Result<TrialOutcome, TrialError> {
        let never = std::sync::atomic::AtomicBool::new(false);
        Ok(self.run_until_stopped(&never)?.expect("never stopped"))
    }

    /// Runs to the end of the trial (or the fall), checking `stop` every 50 periods; `None` if stopped.
    pub fn run_until_stopped(self, stop: &std::sync::atomic::AtomicBool) -> Result<Option<TrialOutcome>, TrialError> {
        let (outcome, stopped) = self.run_observed(stop, &mut |_, _| {})?;
        Ok((!stopped).then_some(outcome))
    }

    /// Runs to the end (or the fall, or `stop`), calling `observe(run, last)` after every period, with
    /// `last` true on the final one. Returns the outcome so far and whether `stop` ended it.
    pub fn run_observed(mut self, stop: &std::sync::atomic::AtomicBool, observe: &mut dyn FnMut(&TrialRun, bool)) -> Result<(TrialOutcome, bool), TrialError> {
        let end = self.config.total_time();
        let mut ticks = 0u64;
        if stop.load(std::sync::atomic::Ordering::Relaxed) {
            return Ok((self.outcome(), true));
        }
        while self.sim().state().time < end - 1e-9 {
            ticks += 1;
            let alive = self.step()?;
            let stopped = ticks.is_multiple_of(50) && stop.load(std::sync::atomic::Ordering::Relaxed);
            let over = !alive || self.sim().state().time >= end - 1e-9;
            observe(&self, over || stopped);
            if over {
                break;
            }
            if stopped {
                return Ok((self.outcome(), true));
            }
        }
        Ok((self.outcome(), false))
    }

    /// The window's metrics so far (with the caps if the robot fell).
    pub fn metrics(&self) -> TrialMetrics {
        self.referee.meter.finish(self.referee.fall.is_some())
    }

    /// The window's metrics so far, with the caps applied if `failed` (for runs that fail otherwise
    /// than by falling, such as a timeout).
    pub fn meter_metrics(&self, failed: bool) -> TrialMetrics {
        self.referee.meter.finish(failed)
    }

    /// The summary so far.
    pub fn outcome(&self) -> TrialOutcome {
        let metrics = self.metrics();
        let mut strides = metrics.stride_cot.clone();
        let stride_cot_median = quadgait_metrics::median(&mut strides);
        let sim_time = self.sim().state().time;
        let wall_time = self.started.elapsed().as_secs_f64();
        let window = (sim_time - self.config.window_start()).max(0.0);
        let stats = self.controller().stats();
        TrialOutcome {
            success: self.referee.fall.is_none(),
            fall_reason: self.referee.fall.clone(),
            mean_speed: if window > 0.0 { self.referee.window_distance / window } else { 0.0 },
            distance: self.referee.window_distance,
            total_distance: self.referee.distance,
            sim_time,
            wall_time,
            rtf: sim_time / wall_time.max(1e-9),
            mpc_solves: stats.mpc_solves,
            mpc_failures: stats.mpc_failures,
            fallback_ticks: stats.fallback_ticks,
            mpc_mean_ms: if stats.mpc_solves > 0 { stats.mpc_time.as_secs_f64() * 1e3 / stats.mpc_solves as f64 } else { 0.0 },
            saturated_ticks: stats.saturated_ticks,
            cot: metrics.cot,
            stb: metrics.stb,
            energy: metrics.energy,
            engine: self.config.engine,
            friction: self.config.sim.friction,
            actuators: self.config.sim.actuators.kind,
            state: self.config.state,
            behaviour: self.config.behaviour,
            estimation: self.estimation_errors(),
            cot_electrical: metrics.cot_electrical,
            motors: metrics.motors,
            stride_cot_median,
            strides: metrics.stride_cot.len(),
            final_position: self.sim().state().base_position.into(),
        }
    }
}

/// Runs one trial of `config` on `model`.
pub fn run_trial(model: &RobotModel, config: TrialConfig) -> Result<TrialOutcome, TrialError> {
    TrialRun::new(model, config)?.run_to_end()
}
