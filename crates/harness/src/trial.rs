//! One trial: the robot spawned standing at the start of a terrain, standing for a while, then
//! accelerating to the commanded speed in its gait, settling, and an evaluation window at steady speed.

use std::time::Instant;

use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use quadgait_control::{Command, ControllerConfig, LocomotionController, Mode};
use quadgait_gait_core::GaitId;
use quadgait_metrics::{MeterSample, MotorMetrics, MotorSample, TrialMeter, TrialMetrics};
use quadgait_model::{home_pose, Ground, RobotModel, Terrain, TerrainSpec, JOINT_COUNT};
use quadgait_sim_rapier::{ActuatorConfig, Actuators, SimConfig, SimError, Simulator};
use serde::Serialize;

use crate::error::TrialError;
use crate::estimated::{EstimationErrors, Estimation, Faults, StateSource};
use crate::falls::{fall_check, FallThresholds};
use crate::robot_sensors::SensorConfig;
use quadgait_estimation::EstimatorConfig;
use crate::rng::SeededRng;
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
        }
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
    /// from the start gait (whichever is longer), and the settling time.
    pub fn window_start(&self) -> f64 {
        let ramp = self.speed.abs() / self.controller.max_acceleration;
        let transitions = quadgait_gait_core::ActionPlan::between(self.start_gait, self.gait).len() as f64 * self.controller.transition_duration;
        self.stand_time + ramp.max(transitions) + self.settle_time
    }

    /// Total simulated time (s).
    pub fn total_time(&self) -> f64 {
        self.window_start() + self.duration
    }

    /// Checks the trial's own settings (the simulator and controller check theirs when built); the
    /// error names the field.
    pub fn validate(&self) -> Result<(), TrialError> {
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
    /// The actuators of the simulated robot (the world the numbers come from).
    pub actuators: Actuators,
    /// Where the controller's state came from.
    pub state: StateSource,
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
fn meter_sample(sim: &Simulator, stride_start: bool, limited: u16) -> MeterSample<'_> {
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
        dt: sim.config().dt,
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
pub fn forward_speed(sim: &Simulator) -> f64 {
    let s = sim.state();
    let p = s.base_position;
    let along = sim.terrain().along_heading(p.x, p.y, s.roll_pitch_yaw().2);
    s.base_linear_velocity.dot(&along)
}

/// Everything a running trial holds, so that callers (recorders, transitions, strategies) can step it.
pub struct TrialRun {
    /// The simulator.
    pub sim: Simulator,
    /// The controller.
    pub controller: LocomotionController,
    /// The configuration.
    pub config: TrialConfig,
    /// The sensors' noise source (`None` without noise).
    sensor_rng: Option<SeededRng>,
    /// The last states, newest last, for the sensor delay (empty without one).
    history: std::collections::VecDeque<quadgait_model::RobotState>,
    /// The state the controller read in the last tick.
    measured: quadgait_model::RobotState,
    /// The sensors and the estimator (estimated state only).
    estimation: Option<Box<Estimation>>,
    started: Instant,
    distance: f64,
    window_distance: f64,
    fall: Option<String>,
    meter: TrialMeter,
    last_clock: f64,
    pushed: bool,
    /// A speed commanded during the run ([`TrialRun::set_forward_speed`]), instead of the trial's.
    commanded: Option<f64>,
}

impl TrialRun {
    /// Builds the simulator and controller of `config`, with the seed's perturbations, robot standing.
    pub fn new(model: &RobotModel, config: TrialConfig) -> Result<TrialRun, TrialError> {
        config.validate()?;
        let terrain = Terrain::new(&config.terrain);
        let mut rng = SeededRng::new(config.seed);
        let p = config.perturbations;
        let mut sim_config = config.sim;
        sim_config.friction = (config.sim.friction + rng.uniform(-p.friction, p.friction)).max(0.0);
        let mut sim = Simulator::new(model, &terrain, sim_config)?;
        let mut q: [f64; JOINT_COUNT] = home_pose();
        for v in &mut q {
            *v += rng.uniform(-p.joint_angle, p.joint_angle);
        }
        let (x, y) = (rng.uniform(-p.position, p.position), rng.uniform(-p.position, p.position));
        sim.spawn_standing(&q, x, y)?;
        let yaw = rng.uniform(-p.yaw, p.yaw);
        if yaw != 0.0 {
            let mut base: Isometry3<f64> = sim.state().base_pose();
            base.rotation = UnitQuaternion::from_euler_angles(0.0, 0.0, yaw) * base.rotation;
            sim.spawn(&base, &q)?;
        }
        let controller = LocomotionController::new(model, config.controller, config.start_gait)?;
        let sensor_rng = (!config.noise.is_none()).then(|| SeededRng::new(config.seed ^ 0x5eed));
        let meter = TrialMeter::new(model.total_mass(), config.sim.gravity);
        let history = std::collections::VecDeque::with_capacity((config.sensor_delay / config.sim.dt).round() as usize + 1);
        let measured = *sim.state();
        let estimation = match config.state {
            StateSource::Estimated => {
                let delay = (config.sensor_delay / config.sim.dt).round() as usize;
                Some(Box::new(Estimation::new(model, config.sensors, config.estimator, config.faults, config.seed, delay, &sim)?))
            }
            StateSource::GroundTruth => None,
        };
        Ok(TrialRun { sim, controller, config, sensor_rng, history, measured, estimation, started: Instant::now(), distance: 0.0, window_distance: 0.0, fall: None, meter, last_clock: 0.0, pushed: false, commanded: None })
    }

    /// Advances one tick: stand, then locomote at the ramped speed. Returns false once the robot fell.
    pub fn step(&mut self) -> Result<bool, TrialError> {
        if self.fall.is_some() {
            return Ok(false);
        }
        let t = self.sim.state().time;
        if t >= self.config.stand_time && self.controller.mode() == Mode::Stand {
            self.controller.set_mode(Mode::Locomote);
            self.controller.set_command(Command::forward(self.commanded.unwrap_or(self.config.speed)));
            self.controller.request_gait(self.config.gait)?;
        }
        if let Some(push) = self.config.push
            && !self.pushed
            && t >= push.time - 1e-9
        {
            self.sim.apply_base_impulse(&Vector3::from(push.impulse))?;
            self.pushed = true;
        }
        let tau = match self.estimation.as_mut() {
            Some(estimation) => {
                estimation.apply_slip(&mut self.sim)?;
                let dt = self.sim.config().dt;
                self.measured = estimation.measure(&self.sim, &self.controller, self.config.sim.gravity, dt)?;
                let in_window = t > self.config.window_start();
                estimation.record(self.sim.state(), self.sim.terrain(), in_window);
                // The ground the controller is given: the estimator's plane under the feet.
                let ground = *estimation.ground();
                self.controller.tick(&self.measured, &ground)?
            }
            None => {
                self.measured = self.ground_truth_measurement();
                // The ground the controller is given: the terrain's ground truth.
                self.controller.tick(&self.measured, self.sim.terrain())?
            }
        };
        let limited = match self.sim.step(&tau) {
            Ok(report) => report.clamped,
            Err(SimError::Diverged { time }) => {
                self.fall = Some(format!("the simulation diverged at t = {time:.2} s"));
                return Ok(false);
            }
            Err(e) => return Err(e.into()),
        };
        let v = forward_speed(&self.sim);
        let dt = self.sim.config().dt;
        let d = v * dt;
        self.distance += d;
        let clock = self.controller.scheduler().clock();
        let stride_start = clock < self.last_clock;
        self.last_clock = clock;
        if self.sim.state().time > self.config.window_start() {
            self.window_distance += d;
            let sample = meter_sample(&self.sim, stride_start, limited);
            self.meter.add(&sample);
        }
        self.fall = fall_check(&self.sim, &self.config.falls);
        Ok(self.fall.is_none())
    }

    /// The true state through the sensor delay and the additive noise (ground-truth state).
    fn ground_truth_measurement(&mut self) -> quadgait_model::RobotState {
        let delay = (self.config.sensor_delay / self.sim.config().dt).round() as usize;
        let sensed = if delay == 0 {
            *self.sim.state()
        } else {
            self.history.push_back(*self.sim.state());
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

    /// The state the controller read in the last tick: the estimate, or the true state with the sensor
    /// delay and noise.
    pub fn measured(&self) -> &quadgait_model::RobotState {
        &self.measured
    }

    /// The estimator's ground plane under the feet (estimated state only).
    pub fn ground_estimate(&self) -> Option<&quadgait_model::GroundPlane> {
        self.estimation.as_ref().map(|e| e.ground())
    }

    /// The estimator's last estimate (estimated state only).
    pub fn estimate(&self) -> Option<&quadgait_estimation::Estimate> {
        self.estimation.as_ref().map(|e| e.estimator.estimate())
    }

    /// The estimate's errors so far (estimated state only).
    pub fn estimation_errors(&self) -> Option<EstimationErrors> {
        self.estimation.as_ref().map(|e| e.errors())
    }

    /// The instantaneous STB of the current state (SPEC §5).
    pub fn stability(&self) -> f64 {
        meter_sample(&self.sim, false, 0).stability()
    }

    /// Commands a new forward speed (m/s) from the next tick on, ramped at the controller's acceleration
    /// limit (given during the stand, it is commanded when the stand ends). The evaluation window still
    /// opens after the ramp to the trial's own speed.
    pub fn set_forward_speed(&mut self, speed: f64) {
        self.commanded = Some(speed);
        if self.controller.mode() == Mode::Locomote {
            self.controller.set_command(Command::forward(speed));
        }
    }

    /// The fall, if the robot fell.
    pub fn fall(&self) -> Option<&str> {
        self.fall.as_deref()
    }

    /// Runs to the end of the trial (or the fall) and summarises it.
    pub fn run_to_end(self) -> Result<TrialOutcome, TrialError> {
        let never = std::sync::atomic::AtomicBool::new(false);
        Ok(self.run_until_stopped(&never)?.expect("never stopped"))
    }

    /// Runs to the end of the trial (or the fall), checking `stop` every 50 ticks; `None` if stopped.
    pub fn run_until_stopped(self, stop: &std::sync::atomic::AtomicBool) -> Result<Option<TrialOutcome>, TrialError> {
        let (outcome, stopped) = self.run_observed(stop, &mut |_, _| {})?;
        Ok((!stopped).then_some(outcome))
    }

    /// Runs to the end (or the fall, or `stop`), calling `observe(run, last)` after every tick, with
    /// `last` true on the final one. Returns the outcome so far and whether `stop` ended it.
    pub fn run_observed(mut self, stop: &std::sync::atomic::AtomicBool, observe: &mut dyn FnMut(&TrialRun, bool)) -> Result<(TrialOutcome, bool), TrialError> {
        let end = self.config.total_time();
        let mut ticks = 0u64;
        if stop.load(std::sync::atomic::Ordering::Relaxed) {
            return Ok((self.outcome(), true));
        }
        while self.sim.state().time < end - 1e-9 {
            ticks += 1;
            let alive = self.step()?;
            let stopped = ticks.is_multiple_of(50) && stop.load(std::sync::atomic::Ordering::Relaxed);
            let over = !alive || self.sim.state().time >= end - 1e-9;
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
        self.meter.finish(self.fall.is_some())
    }

    /// The window's metrics so far, with the caps applied if `failed` (for runs that fail otherwise
    /// than by falling, such as a timeout).
    pub fn meter_metrics(&self, failed: bool) -> TrialMetrics {
        self.meter.finish(failed)
    }

    /// The summary so far.
    pub fn outcome(&self) -> TrialOutcome {
        let metrics = self.metrics();
        let mut strides = metrics.stride_cot.clone();
        let stride_cot_median = quadgait_metrics::median(&mut strides);
        let sim_time = self.sim.state().time;
        let wall_time = self.started.elapsed().as_secs_f64();
        let window = (sim_time - self.config.window_start()).max(0.0);
        let stats = self.controller.stats();
        TrialOutcome {
            success: self.fall.is_none(),
            fall_reason: self.fall.clone(),
            mean_speed: if window > 0.0 { self.window_distance / window } else { 0.0 },
            distance: self.window_distance,
            total_distance: self.distance,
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
            actuators: self.config.sim.actuators.kind,
            state: self.config.state,
            estimation: self.estimation_errors(),
            cot_electrical: metrics.cot_electrical,
            motors: metrics.motors,
            stride_cot_median,
            strides: metrics.stride_cot.len(),
            final_position: self.sim.state().base_position.into(),
        }
    }
}

/// Runs one trial of `config` on `model`.
pub fn run_trial(model: &RobotModel, config: TrialConfig) -> Result<TrialOutcome, TrialError> {
    TrialRun::new(model, config)?.run_to_end()
}
