//! The [`Runtime`] on Unitree SDK2's messages: a LowState becomes a [`SensorFrame`], the
//! wireless remote in it becomes actions and drive commands, and the twelve motor commands become a
//! LowCmd with its CRC.

use std::ops::{Deref, DerefMut};

use quadgait_control::MpcExecutor;
use quadgait_gait_core::GaitId;
use quadgait_model::{MotorCommand, RobotModel, JOINT_COUNT};
use quadgait_runtime::{Action, DriveCommand, GaitPolicy, Runtime, RuntimeConfig, RuntimeState, SensorFrame};

use crate::crc::crc32_of_cmd;
use crate::msg::{LowCmd, LowState, MotorCmd, MOTOR_SERVO};
use crate::remote::{Key, WirelessRemote};

/// The runtime and its state behind LowState and LowCmd. It derefs to the [`RuntimeState`] for
/// everything else.
pub struct SdkRuntime {
    runtime: Runtime,
    state: RuntimeState,
    remote: WirelessRemote,
    cmd: LowCmd,
}

impl SdkRuntime {
    /// The runtime of `model` with `config` at power-on, with `policy` picking the gaits while walking.
    pub fn new(model: &RobotModel, config: RuntimeConfig, policy: Option<Box<dyn GaitPolicy>>) -> Result<SdkRuntime, String> {
        let runtime = Runtime::new(model, config)?;
        let state = RuntimeState::new(&runtime, policy)?;
        Ok(SdkRuntime { runtime, state, remote: WirelessRemote::default(), cmd: LowCmd::default() })
    }

    /// The runtime's settings and model.
    pub fn runtime(&self) -> &Runtime {
        &self.runtime
    }

    /// A motion command (refused, the motion unchanged, outside the command limits).
    pub fn drive(&mut self, command: &DriveCommand) -> Result<(), quadgait_runtime::CommandRefused> {
        self.runtime.drive(&mut self.state, command)
    }

    /// One period of [`Runtime::step`] on `state`; the remote's keys and sticks first (with
    /// [`RuntimeConfig::remote`]). Returns the command to send (CRC set).
    pub fn step(&mut self, state: &LowState, dt: f64, age: f64, sample: Option<f64>, mpc: &mut dyn MpcExecutor) -> &LowCmd {
        if self.runtime.config().remote && !self.state.finished() {
            self.read_remote(state);
        }
        let commands = self.runtime.step(&mut self.state, &sensor_frame(state), dt, age, sample, mpc);
        fill_motor_cmds(&mut self.cmd, commands);
        self.cmd.crc = crc32_of_cmd(&self.cmd);
        &self.cmd
    }

    /// [`Runtime::absorb`] of a LowState that came between two periods.
    pub fn absorb(&mut self, state: &LowState, interval: f64) {
        self.runtime.absorb(&mut self.state, &sensor_frame(state), interval);
    }

    /// The remote's sticks and keys: Start walks, Select stops, L2 + B damps; A trot, B bound, X walk,
    /// Y run, up trot-run; the left stick forward/sideways, the right stick turns. Sticks take over
    /// only when they move.
    fn read_remote(&mut self, state: &LowState) {
        let r = WirelessRemote::decode(&state.wireless_remote);
        let before = self.remote;
        let pressed = |k: Key| r.pressed(k) && !before.pressed(k);
        if r.pressed(Key::L2) && pressed(Key::B) {
            self.state.act(Action::Damp);
        } else {
            if pressed(Key::Start) {
                self.state.act(Action::Walk);
            }
            if pressed(Key::Select) {
                self.state.act(Action::Stop);
            }
            let gait = [(Key::A, GaitId::Trot), (Key::B, GaitId::Bound), (Key::X, GaitId::Walk), (Key::Y, GaitId::Run), (Key::Up, GaitId::TrotRun)].into_iter().find(|(k, _)| pressed(*k)).map(|(_, g)| g);
            if gait.is_some() {
                // A gait alone is always within the limits.
                let _ = self.drive(&DriveCommand { gait, ..DriveCommand::default() });
            }
        }
        let moved = (r.ly - before.ly).abs() > 0.02 || (r.lx - before.lx).abs() > 0.02 || (r.rx - before.rx).abs() > 0.02;
        if moved {
            let l = self.runtime.config().limits;
            let ly = f64::from(r.ly).clamp(0.0, 1.0);
            // The sticks span the limits: within them by construction.
            let command = DriveCommand { forward: Some(l.forward[0] + ly * (l.forward[1] - l.forward[0])), lateral: Some(-f64::from(r.lx).clamp(-1.0, 1.0) * l.lateral), yaw_rate: Some(-f64::from(r.rx).clamp(-1.0, 1.0) * l.yaw_rate), gait: None };
            let _ = self.drive(&command);
        }
        self.remote = r;
    }
}

impl Deref for SdkRuntime {
    type Target = RuntimeState;
    fn deref(&self) -> &RuntimeState {
        &self.state
    }
}

impl DerefMut for SdkRuntime {
    fn deref_mut(&mut self) -> &mut RuntimeState {
        &mut self.state
    }
}

/// A LowState's IMU, encoders, foot forces and battery as the runtime takes them.
pub fn sensor_frame(state: &LowState) -> SensorFrame {
    let imu = &state.imu_state;
    let v = |a: [f32; 3]| a.map(f64::from);
    SensorFrame {
        quaternion: imu.quaternion.map(f64::from),
        gyroscope: v(imu.gyroscope),
        accelerometer: v(imu.accelerometer),
        q: std::array::from_fn(|i| f64::from(state.motor_state[i].q)),
        qd: std::array::from_fn(|i| f64::from(state.motor_state[i].dq)),
        foot_force: state.foot_force.map(f64::from),
        battery_power: f64::from(state.power_v) * f64::from(state.power_a),
        imu_lost: false,
    }
}

/// The twelve motors of `cmd` from the runtime's commands (servo mode).
fn fill_motor_cmds(cmd: &mut LowCmd, commands: &[MotorCommand; JOINT_COUNT]) {
    for (m, c) in cmd.motor_cmd.iter_mut().zip(commands) {
        *m = MotorCmd { mode: MOTOR_SERVO, q: c.q as f32, dq: c.qd as f32, tau: c.tau as f32, kp: c.kp as f32, kd: c.kd as f32, reserve: [0; 3] };
    }
}
