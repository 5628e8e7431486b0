//! # quadgait-sim-serve
//!
//! `quadgait sim-serve`: quadgait's own simulator (Rapier, the Go2's motors, its simulated sensors)
//! behind the robot's low-level interface: it publishes LowState and applies each LowCmd's motor
//! law τ = tau + kp (q − q_meas) + kd (dq − dq_meas) at every physics step, as the Go2's motor drivers
//! do (they run the law far faster than the command rate). Lock-step (one LowState period of physics
//! per LowCmd: deterministic) or paced by the wall clock. It knows nothing of the controller; the
//! robot's side (`quadgait-robot`) knows nothing of it.
#![warn(missing_docs)]
// Per-joint index loops mirror the motor slots (joint i of LowCmd and of the model).
#![allow(clippy::needless_range_loop)]

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use quadgait_harness::{fall_check, FallThresholds, Plant, RapierPlant, RapierPlantConfig, SensorConfig, Spawn};
use quadgait_model::{MotorCommand, RobotModel, RobotState, TerrainSpec, JOINT_COUNT};
use quadgait_sim_rapier::{ActuatorConfig, SimConfig};
use serde::Serialize;

use quadgait_robot::rt::{now_ns, sleep_until};
use quadgait_robot::transport::{ServerLink, TransportError};
use quadgait_robot::{crc32_of_cmd, crc32_of_state, LowCmd, LowState, GO2_MOTORS, MOTOR_SERVO};

/// How the server advances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pacing {
    /// One LowState period of physics per LowCmd received, then the new LowState: bit-identical runs.
    LockStep,
    /// Physics paced by the wall clock, `time_scale` simulated seconds per wall second; the latest
    /// LowCmd holds.
    WallClock {
        /// Real-time factor.
        time_scale: f64,
    },
}

/// What the server simulates and how.
#[derive(Clone, Debug)]
pub struct ServeConfig {
    /// Lock-step or wall clock.
    pub pacing: Pacing,
    /// The terrain.
    pub terrain: TerrainSpec,
    /// The simulator (the Go2's motors by default).
    pub sim: SimConfig,
    /// The robot's sensors.
    pub sensors: SensorConfig,
    /// Seed of the sensor noise.
    pub seed: u64,
    /// LowState period (s): 0.002, the Go2's 500 Hz.
    pub state_period: f64,
    /// Simulated seconds to serve (`None`: until stopped).
    pub duration: Option<f64>,
    /// Stop publishing LowState at this simulated time for `pause_for` wall seconds (a loss test).
    pub pause_at: Option<f64>,
    /// How long the pause lasts (s).
    pub pause_for: f64,
    /// Falls count after this simulated time (s), once the robot had time to stand.
    pub fall_grace: f64,
}

impl Default for ServeConfig {
    fn default() -> Self {
        ServeConfig {
            pacing: Pacing::LockStep,
            terrain: "flat".parse().expect("flat terrain"),
            // The Go2's motors; the LowCmd's way to the server is the command's delay, so the motors' own
            // 2 ms delay is not added again.
            sim: SimConfig { actuators: ActuatorConfig { command_delay: 0.0, ..ActuatorConfig::default() }, ..SimConfig::default() },
            sensors: SensorConfig::default(),
            seed: 0,
            state_period: 0.002,
            duration: None,
            pause_at: None,
            pause_for: 0.0,
            fall_grace: 5.0,
        }
    }
}

impl ServeConfig {
    /// The plant it serves: its simulator, sensors and seed, the IMU where the Go2 has it.
    pub fn plant(&self) -> RapierPlantConfig {
        RapierPlantConfig { sim: self.sim, sensors: self.sensors, seed: self.seed, imu_position: quadgait_harness::EstimatorConfig::default().imu_position }
    }
}

/// One line of the server's state log (50 Hz): the true base state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TruthSample {
    /// Simulated time (s).
    pub t: f64,
    /// Base position (m).
    pub pos: [f64; 3],
    /// Base velocity (m/s).
    pub vel: [f64; 3],
}

/// What a served run did (the fields of unitree_mujoco's `headless.py` summary, and more).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ServeSummary {
    /// Simulated time (s).
    pub sim_time: f64,
    /// Whether the robot fell after the grace time.
    pub fell: bool,
    /// Why, and when (s).
    pub fall: Option<String>,
    /// Base displacement along x (m).
    pub distance_x: f64,
    /// Mean forward velocity over the last half (m/s).
    pub mean_vx_last_half: f64,
    /// LowCmd messages received.
    pub lowcmd_received: u64,
    /// LowCmd messages dropped for a wrong CRC (as the robot drops them).
    pub crc_rejected: u64,
    /// Lock-step: commands that did not answer the current LowState (repeats), not applied.
    pub stale_commands: u64,
    /// After `pause_at`: wall time from the last LowState published to the first damping command
    /// (every motor kp = 0, kd > 0) received (ms).
    pub pause_to_damping_ms: Option<f64>,
    /// Wall clock: the longest time between two LowStates published, pauses aside (ms).
    pub max_publish_gap_ms: f64,
    /// The true base state at 50 Hz.
    #[serde(skip)]
    pub log: Vec<TruthSample>,
}

/// The simulated Go2 behind the interface.
pub struct SimServer {
    plant: RapierPlant,
    config: ServeConfig,
    summary: ServeSummary,
    start_x: f64,
    half_sum: f64,
    half_n: u64,
    tick_ms: u32,
    last_published_ns: u64,
    pause_started_ns: Option<u64>,
}

impl SimServer {
    /// The Go2 of `model` lying on the ground (the crouch of unitree_mujoco's stand-down pose).
    pub fn new(model: &RobotModel, config: ServeConfig) -> Result<SimServer, String> {
        if !(config.state_period > 0.0 && ((config.state_period / config.sim.dt).round() * config.sim.dt - config.state_period).abs() < 1e-9) {
            return Err(format!("state_period: {} s is not a whole number of physics steps of {} s", config.state_period, config.sim.dt));
        }
        let plant = RapierPlant::new(model, &config.terrain, &config.plant(), Spawn::Lying).map_err(|e| format!("simulator: {e}"))?;
        let start_x = plant.truth().base_position.x;
        Ok(SimServer { plant, config, summary: ServeSummary::default(), start_x, half_sum: 0.0, half_n: 0, tick_ms: 0, last_published_ns: 0, pause_started_ns: None })
    }

    /// The true state.
    pub fn truth(&self) -> &RobotState {
        self.plant.truth()
    }

    /// What the run did so far.
    pub fn summary(&self) -> &ServeSummary {
        &self.summary
    }

    /// The LowState of now: the plant's sensor frame, and the torques the motors applied.
    pub fn low_state(&mut self) -> LowState {
        let frame = self.plant.read();
        let mut s = LowState { head: [0xFE, 0xEF], tick: self.tick_ms, ..LowState::default() };
        let f32s = |a: [f64; 3]| a.map(|v| v as f32);
        s.imu_state.quaternion = frame.quaternion.map(|v| v as f32);
        s.imu_state.gyroscope = f32s(frame.gyroscope);
        s.imu_state.accelerometer = f32s(frame.accelerometer);
        if frame.quaternion_norm() > 0.0 {
            let (imu, _) = frame.readings();
            let (r, p, y) = imu.orientation.euler_angles();
            s.imu_state.rpy = f32s([r, p, y]);
        }
        let applied = self.plant.simulator().applied_torques();
        for i in 0..GO2_MOTORS {
            let m = &mut s.motor_state[i];
            m.mode = MOTOR_SERVO;
            m.q = frame.q[i] as f32;
            m.dq = frame.qd[i] as f32;
            m.tau_est = applied[i] as f32;
        }
        // The plant's forces are whole and within i16's range.
        s.foot_force = frame.foot_force.map(|n| n as i16);
        s.crc = crc32_of_state(&s);
        s
    }

    /// Takes a LowCmd (dropped, and counted, if its CRC is wrong).
    pub fn apply(&mut self, cmd: &LowCmd) {
        self.summary.lowcmd_received += 1;
        if crc32_of_cmd(cmd) != cmd.crc {
            self.summary.crc_rejected += 1;
            return;
        }
        let damping = cmd.motor_cmd[..GO2_MOTORS].iter().all(|m| m.kp == 0.0 && m.kd > 0.0 && m.tau == 0.0);
        if let Some(paused) = self.pause_started_ns
            && damping
            && self.summary.pause_to_damping_ms.is_none()
        {
            self.summary.pause_to_damping_ms = Some((now_ns() - paused) as f64 * 1e-6);
        }
        let commands: [MotorCommand; JOINT_COUNT] = std::array::from_fn(|i| {
            let m = &cmd.motor_cmd[i];
            if m.mode == MOTOR_SERVO {
                MotorCommand { tau: f64::from(m.tau), q: f64::from(m.q), qd: f64::from(m.dq), kp: f64::from(m.kp).max(0.0), kd: f64::from(m.kd).max(0.0) }
            } else {
                MotorCommand::torque(0.0)
            }
        });
        self.plant.actuate(&commands);
    }

    /// One physics step with the commands held.
    pub fn step(&mut self) -> Result<(), String> {
        self.plant.step().map_err(|e| format!("simulator: {e}"))?;
        let s = *self.plant.truth();
        let t = s.time;
        self.tick_ms = (t * 1000.0).round() as u32;
        let dt = self.plant.dt();
        let steps_per_log = (0.02 / dt).round().max(1.0) as u64;
        if ((t / dt).round() as u64) % steps_per_log == 0 {
            self.summary.log.push(TruthSample { t, pos: s.base_position.into(), vel: s.base_linear_velocity.into() });
        }
        self.summary.sim_time = t;
        self.summary.distance_x = s.base_position.x - self.start_x;
        if let Some(d) = self.config.duration
            && t >= d / 2.0
        {
            self.half_sum += s.base_linear_velocity.x;
            self.half_n += 1;
            self.summary.mean_vx_last_half = self.half_sum / self.half_n as f64;
        }
        if t > self.config.fall_grace
            && !self.summary.fell
            && let Some(why) = fall_check(self.plant.simulator(), &FallThresholds::default())
        {
            self.summary.fell = true;
            self.summary.fall = Some(format!("{why} at t = {t:.2} s"));
        }
        Ok(())
    }

    fn steps_per_state(&self) -> usize {
        (self.config.state_period / self.plant.dt()).round() as usize
    }

    fn done(&self) -> bool {
        self.config.duration.is_some_and(|d| self.plant.truth().time >= d - 1e-9)
    }

    fn paused(&self) -> bool {
        self.config.pause_at.is_some_and(|t| self.plant.truth().time >= t)
    }
}

/// Serves `server` over `link` until its duration is over, `stop` is set or the other end closes.
pub fn serve(server: SimServer, link: ServerLink, stop: &AtomicBool) -> Result<ServeSummary, String> {
    let mut server = server;
    match serve_until(&mut server, link, stop) {
        Ok(()) | Err(TransportError::Closed) => Ok(server.summary.clone()),
        Err(TransportError::Endpoint(e)) => Err(e),
        Err(e) => Err(format!("transport: {e}")),
    }
}

fn serve_until(server: &mut SimServer, mut link: ServerLink, stop: &AtomicBool) -> Result<(), TransportError> {
    let sim = TransportError::Endpoint;
    let per_state = server.steps_per_state();
    match server.config.pacing {
        Pacing::LockStep => {
            let mut state = server.low_state();
            link.sender.send(&state)?;
            while !stop.load(Ordering::Relaxed) && !server.done() {
                match link.receiver.recv(Duration::from_millis(5))? {
                    // A command answers the LowState whose tick it carries in `reserve` (the daemon's
                    // lock-step stamp); a repeat of an older one is dropped, so each step happens once.
                    Some(cmd) if cmd.reserve != state.tick => server.summary.stale_commands += 1,
                    Some(cmd) => {
                        server.apply(&cmd);
                        if server.paused() {
                            server.pause_started_ns = Some(server.last_published_ns);
                            let until = now_ns() + (server.config.pause_for * 1e9) as u64;
                            // Paused: no LowState, but the commands still come in (and are timed).
                            while now_ns() < until {
                                if let Some(cmd) = link.receiver.recv(Duration::from_millis(1))? {
                                    server.apply(&cmd);
                                }
                            }
                            server.config.pause_at = None;
                        }
                        for _ in 0..per_state {
                            server.step().map_err(sim)?;
                        }
                        state = server.low_state();
                        link.sender.send(&state)?;
                        server.last_published_ns = now_ns();
                    }
                    // Nothing came: the state again (same tick), in case it was lost on the way.
                    None => link.sender.send(&state)?,
                }
            }
        }
        Pacing::WallClock { time_scale } => {
            let dt_ns = (server.plant.dt() / time_scale * 1e9) as u64;
            let start = now_ns();
            let mut k = 0u64;
            let mut pause_until = None;
            while !stop.load(Ordering::Relaxed) && !server.done() {
                while let Some(cmd) = link.receiver.recv(Duration::ZERO)? {
                    server.apply(&cmd);
                }
                server.step().map_err(sim)?;
                k += 1;
                if server.paused() && pause_until.is_none() {
                    pause_until = Some(now_ns() + (server.config.pause_for * 1e9) as u64);
                    server.pause_started_ns = Some(server.last_published_ns);
                }
                let publishing = pause_until.is_none_or(|u| now_ns() >= u);
                if (k as usize) % per_state == 0 && publishing {
                    let state = server.low_state();
                    link.sender.send(&state)?;
                    let now = now_ns();
                    if server.last_published_ns > 0 && server.pause_started_ns.is_none() {
                        server.summary.max_publish_gap_ms = server.summary.max_publish_gap_ms.max((now - server.last_published_ns) as f64 * 1e-6);
                    }
                    server.last_published_ns = now;
                }
                sleep_until(start + k * dt_ns);
            }
        }
    }
    Ok(())
}
