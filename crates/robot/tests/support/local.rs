//! The daemon against quadgait's simulator in the same process, over the in-process link (no network).
#![allow(dead_code)]

use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use quadgait_gait_core::GaitId;
use quadgait_model::RobotModel;
use quadgait_robot::daemon::{Daemon, DaemonConfig, DaemonSummary};
use quadgait_robot::transport::{Receiver, ServerLink, TransportError};
use quadgait_robot::{local_link, LowCmd};
use quadgait_control::DelayedMpc;
use quadgait_harness::{ClosedLoop, RapierPlant, Spawn};
use quadgait_runtime::{GaitPolicy, Motion, Runtime, RuntimeConfig, RuntimeState};
use quadgait_sim_serve::{serve, ServeConfig, ServeSummary, SimServer, TruthSample};

/// A scripted daemon: `gait` at `speed` for `walk` seconds, lock-step unless `config` says otherwise.
pub fn scripted(gait: GaitId, speed: f64, walk: f64) -> DaemonConfig {
    let mut runtime = RuntimeConfig::at_loop_hz(500.0);
    runtime.start = Motion { forward: speed, lateral: 0.0, yaw_rate: 0.0, gait: Some(gait) };
    runtime.walk_at_start = true;
    runtime.walk_duration = Some(walk);
    runtime.remote = false;
    let mut config = DaemonConfig::new(runtime);
    config.lockstep = true;
    config.real_time_priority = None;
    config
}

/// The runs here go one at a time: real-time ones must not share the two cores with each other.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Runs `daemon` against a server of `serve` until the daemon exits; both summaries.
pub fn run(daemon: DaemonConfig, serve_config: ServeConfig) -> (DaemonSummary, ServeSummary) {
    let (summary, served, _) = run_keeping_commands(daemon, serve_config, None);
    (summary, served)
}

/// The server's side of `link`, every LowCmd it receives also kept in `kept`.
pub fn keeping_commands(link: ServerLink, kept: Arc<Mutex<Vec<LowCmd>>>) -> ServerLink {
    struct Keeping(Box<dyn Receiver<LowCmd>>, Arc<Mutex<Vec<LowCmd>>>);
    impl Receiver<LowCmd> for Keeping {
        fn recv(&mut self, timeout: Duration) -> Result<Option<LowCmd>, TransportError> {
            let cmd = self.0.recv(timeout)?;
            if let Some(c) = &cmd {
                self.1.lock().unwrap_or_else(|e| e.into_inner()).push(*c);
            }
            Ok(cmd)
        }
    }
    ServerLink { receiver: Box::new(Keeping(link.receiver, kept)), sender: link.sender }
}

/// Runs `daemon` against a server of `serve_config` until the daemon exits; both summaries and the
/// commands the server received, one per LowState answered (resent copies left out), in order.
pub fn run_keeping_commands(daemon: DaemonConfig, serve_config: ServeConfig, policy: Option<Box<dyn GaitPolicy>>) -> (DaemonSummary, ServeSummary, Vec<LowCmd>) {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let model = RobotModel::go2();
    let (robot, server_link) = local_link();
    let kept = Arc::new(Mutex::new(Vec::new()));
    let server_link = keeping_commands(server_link, kept.clone());
    let server = SimServer::new(&model, serve_config).expect("a server");
    let server_stop = Arc::new(AtomicBool::new(false));
    let stop = server_stop.clone();
    let server_thread = std::thread::spawn(move || serve(server, server_link, &stop));
    let daemon = Daemon::start(&model, daemon, robot, policy, Arc::new(AtomicBool::new(false))).expect("the daemon starts");
    let summary = daemon.join().expect("the daemon runs");
    server_stop.store(true, std::sync::atomic::Ordering::SeqCst);
    let served = server_thread.join().expect("the server thread").expect("the server runs");
    let mut commands: Vec<LowCmd> = std::mem::take(&mut *kept.lock().unwrap_or_else(|e| e.into_inner()));
    // A resend repeats the command of the same LowState (its tick in `reserve`): the first is the one.
    commands.dedup_by_key(|c| c.reserve);
    (summary, served, commands)
}

/// The same runtime as the daemon's (`daemon.runtime`, `policy`) driving the plant of `serve` in
/// process, a study's closed loop, for as many periods as `sent` holds; asserts that it commands the
/// motors as the daemon did (`sent`), bit for bit, period by period. Returns the loop at its end.
pub fn study_beside(daemon: &DaemonConfig, serve: &ServeConfig, policy: Option<Box<dyn GaitPolicy>>, sent: &[LowCmd], each: &mut dyn FnMut(&ClosedLoop<RapierPlant>)) -> ClosedLoop<RapierPlant> {
    let model = RobotModel::go2();
    let plant = RapierPlant::new(&model, &serve.terrain, &serve.plant(), Spawn::Lying).expect("the plant");
    let runtime = Runtime::new(&model, daemon.runtime.clone()).expect("the runtime");
    let state = RuntimeState::new(&runtime, policy).expect("the runtime's state");
    let mpc = DelayedMpc::new(daemon.runtime.controller.mpc).expect("the MPC");
    let mut study = ClosedLoop::new(plant, runtime, state, Box::new(mpc)).expect("the closed loop");
    let period = daemon.runtime.period;
    for (k, cmd) in sent.iter().enumerate() {
        let commands = study.step().expect("a period");
        for (i, (m, c)) in cmd.motor_cmd.iter().zip(&commands).enumerate() {
            let same = [(m.tau, c.tau), (m.q, c.q), (m.dq, c.qd), (m.kp, c.kp), (m.kd, c.kd)].iter().all(|(a, b)| a.to_bits() == (*b as f32).to_bits());
            assert!(same, "period {k} (t = {:.3} s, {:?}), motor {i}: the daemon sent {m:?}, the study {c:?}", k as f64 * period, study.state().phase());
        }
        each(&study);
    }
    study
}

/// Mean of `value` over the samples in [from, to] (s) of the server's log.
pub fn mean_of(log: &[TruthSample], from: f64, to: f64, value: impl Fn(&TruthSample) -> f64) -> f64 {
    let window: Vec<f64> = log.iter().filter(|s| s.t >= from && s.t <= to).map(value).collect();
    window.iter().sum::<f64>() / window.len() as f64
}

/// Mean true forward speed over [from, to] (s) of the server's log.
pub fn mean_speed(log: &[TruthSample], from: f64, to: f64) -> f64 {
    mean_of(log, from, to, |s| s.vel[0])
}
