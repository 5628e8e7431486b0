//! The daemon: the runtime in a real-time loop, with the transport, the command socket and the records
//! on threads of their own. The loop thread runs at the configured rate to absolute deadlines
//! (`SCHED_FIFO` and locked memory when permitted), counts overruns and skips missed periods instead
//! of bunching them, and feeds the measured period to the estimator. Between it and every other
//! thread there are only lock-free hand-offs (triple buffers, SPSC rings): it never allocates, takes
//! a blocking lock or does I/O. The MPC solves on a thread of its own ([`crate::mpc_thread`]).

use std::net::SocketAddr;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::thread;
use std::time::Duration;

use quadgait_model::RobotModel;
use serde::Serialize;
use triple_buffer::triple_buffer;

use crate::mpc_thread::ThreadedMpc;
use crate::msg::{LowCmd, LowState};
use crate::sdk_runtime::SdkRuntime;
use quadgait_runtime::{Action, CommandMessage, GaitPolicy, Phase, RuntimeConfig, Telemetry};
use crate::rt::{now_ns, request_real_time, Histogram, RealTimeGrant, RobotClock};
use crate::samples::{Confirmation, SampleClock};
use crate::transport::RobotLink;

/// How the daemon runs.
#[derive(Clone, Debug)]
pub struct DaemonConfig {
    /// The runtime's settings (its period is the loop's).
    pub runtime: RuntimeConfig,
    /// Lock-step: each period waits for the LowState that answers the last LowCmd (against
    /// `sim-serve --lockstep`: bit-identical runs); the estimator gets the nominal period.
    pub lockstep: bool,
    /// Lock-step: take a LowState only once two copies of its tick agree ([`crate::samples`]'s
    /// `Confirmation`), for a server that can publish a torn copy (unitree_mujoco's `headless.py`).
    /// Against a server that sends each tick once (`sim-serve`, which repeats its state after 5 ms without
    /// a command) every period waits for that repeat.
    pub confirm_readings: bool,
    /// Ask for `SCHED_FIFO` at this priority (and locked memory); `None`: normal scheduling.
    pub real_time_priority: Option<i32>,
    /// How long to wait for the first LowState.
    pub wait_for_state: Duration,
    /// The JSON-lines command socket (127.0.0.1 only).
    pub listen: Option<SocketAddr>,
    /// How long damping is held before the daemon exits after a fault (s).
    pub damping_hold: f64,
    /// The robot's LowState period (s): the interval between samples the estimator takes when
    /// LowState's tick does not advance (unitree_mujoco leaves it 0). The Go2: 0.002.
    pub state_period: f64,
    /// The loop's clock ([`RobotClock`]): real time, or slower for a simulator paced slower than real
    /// time. The loop's period, the state timeout and the LowStates' arrival intervals are robot time.
    pub clock: RobotClock,
    /// Record every period to this `.mcap` or `.jsonl` file ([`crate::record`]).
    pub record: Option<std::path::PathBuf>,
    /// The settings the daemon runs with, resolved, as the recording holds them (its `/settings`
    /// message, or the first line of a `.jsonl`); `Null` records none.
    pub settings: serde_json::Value,
    /// Called by the loop thread around each period's work (not around its wait): for tests that
    /// count what the loop does (e.g. its heap allocations), and for profilers.
    pub period_hook: Option<fn(PeriodEvent)>,
}

/// What the loop tells [`DaemonConfig::period_hook`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PeriodEvent {
    /// A period's work begins: its index (from 0) and the phase the runtime is in.
    Begin {
        /// Periods before this one.
        index: u64,
        /// The runtime's phase.
        phase: Phase,
    },
    /// The period's work is done.
    End,
}

impl DaemonConfig {
    /// The defaults around `runtime`.
    pub fn new(runtime: RuntimeConfig) -> DaemonConfig {
        DaemonConfig { runtime, lockstep: false, confirm_readings: false, real_time_priority: Some(80), wait_for_state: Duration::from_secs(10), listen: None, damping_hold: 0.5, state_period: 0.002, clock: RobotClock::REAL_TIME, record: None, settings: serde_json::Value::Null, period_hook: None }
    }
}

/// The daemon failed to start or run.
#[derive(Debug, thiserror::Error)]
pub enum DaemonError {
    /// Bad settings.
    #[error("{0}")]
    Config(String),
    /// No LowState came.
    #[error("no LowState arrived within {0:?} (is the robot or the simulator up, on this interface and domain?)")]
    NoState(Duration),
    /// A thread could not start or failed.
    #[error("{0}")]
    Thread(String),
}

/// A duration summary in milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Timing {
    /// Median (ms).
    pub p50: f64,
    /// 99th percentile (ms).
    pub p99: f64,
    /// Largest (ms).
    pub max: f64,
    /// Samples.
    pub count: u64,
}

impl Timing {
    fn of(h: &Histogram) -> Timing {
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        Timing { p50: ms(h.quantile(0.5)), p99: ms(h.quantile(0.99)), max: ms(h.max()), count: h.count() }
    }
}

/// What a daemon run did.
#[derive(Clone, Debug, Default, Serialize)]
pub struct DaemonSummary {
    /// How it ended: "finished" or the fault.
    pub exit: String,
    /// Whether it ended on a fault (the daemon exits non-zero).
    pub fault: bool,
    /// The phase it ended in.
    pub phase: String,
    /// Real-time scheduling: `SCHED_FIFO` granted.
    pub sched_fifo: bool,
    /// Memory locked.
    pub memory_locked: bool,
    /// Warnings about real-time scheduling.
    pub warnings: Vec<String>,
    /// Wake-to-wake loop periods.
    pub period: Timing,
    /// |period − nominal| (ms), the jitter.
    pub jitter: Timing,
    /// Work per period (read, runtime, hand-off).
    pub compute: Timing,
    /// Age of the reading each period acted on, from its arrival to the period's wake-up (ms; zero in
    /// lock-step), once the robot is no longer waiting (discovery may pause the stream while it waits):
    /// how late the robot's sensors reach the loop. The Go2 publishes every 2 ms.
    pub state_age: Timing,
    /// Periods that ended after the next deadline.
    pub overruns: u64,
    /// Periods skipped after overruns.
    pub skipped_periods: u64,
    /// MPC solves.
    pub mpc_solves: u64,
    /// Mean MPC solve time (ms).
    pub mpc_mean_ms: f64,
    /// Longest MPC solve (ms).
    pub mpc_max_ms: f64,
    /// MPC periods that started no solve because the last one was still running (each solution is
    /// taken one period after its submission by design; these are the ones later than that).
    pub mpc_skipped: u64,
    /// LowStates received.
    pub states_received: u64,
    /// Distance walked (estimated, m).
    pub distance: f64,
    /// Positive mechanical work of the motors (J).
    pub energy: f64,
    /// Battery energy (J; zero where the robot does not report power).
    pub battery_energy: f64,
    /// Time walking (s).
    pub walk_time: f64,
    /// Mean estimated forward speed while walking (m/s).
    pub mean_speed: f64,
    /// Gait switches by the strategy.
    pub strategy_switches: u32,
    /// PD targets moved to keep their torque within the limits.
    pub pd_limited: u64,
    /// The gaits walked, in order, each from the walk time it was first held outside a transition.
    pub gaits_walked: Vec<WalkedGait>,
    /// Gaits walked after `gaits_walked` was full (it keeps the first [`crate::GaitsWalked::CAPACITY`]).
    pub gaits_not_listed: u32,
    /// The recording: samples written and dropped (`None` without `--record`).
    pub record: Option<crate::record::RecordStats>,
}

/// One gait of [`DaemonSummary::gaits_walked`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WalkedGait {
    /// The gait's name.
    pub gait: String,
    /// Walk time (s) from which it was held outside a transition.
    pub from: f64,
}

/// The loop's status, handed to the status line.
#[derive(Clone, Copy, Debug, Default)]
pub struct LoopStatus {
    /// The phase.
    pub phase: Option<Phase>,
    /// The runtime's telemetry.
    pub telemetry: Telemetry,
    /// Period p99 so far (ms).
    pub period_p99: f64,
    /// Overruns so far.
    pub overruns: u64,
}

#[derive(Clone, Copy)]
struct Stamped {
    at_ns: u64,
    state: LowState,
}

/// A running daemon: its loop and helper threads.
pub struct Daemon {
    stop: Arc<AtomicBool>,
    status: triple_buffer::Output<LoopStatus>,
    loop_thread: thread::JoinHandle<Result<DaemonSummary, DaemonError>>,
    helpers: Vec<thread::JoinHandle<()>>,
    helpers_stop: Arc<AtomicBool>,
    recorder: Option<thread::JoinHandle<Result<u64, String>>>,
}

/// Lock-step: the server's silence (ns) after which LowState counts as lost (its answers may be slow).
const LOCKSTEP_TIMEOUT_NS: u64 = 2_000_000_000;

/// Lock-step: a command is sent again when its answer has not come within this (ns). The LowCmd
/// writer is reliable, so a resend is for a lost answer; sent every 5 ms against headless.py (whose
/// Python takes about 10 ms a step), the resends queued up in its reader as stale commands (more
/// than half of the steps had one), and its steps slowed to seconds once the daemon waited for two
/// copies of each reading.
const LOCKSTEP_RESEND_NS: u64 = 50_000_000;

/// Periods between two updates of the status line's p99.
const STATUS_P99_EVERY: u64 = 250;

/// LowStates the loop can take per period (more are taken as the latest only).
const SAMPLE_RING: usize = 64;

/// The command socket's hand-off capacity.
const COMMAND_QUEUE: usize = 64;

impl Daemon {
    /// Starts the daemon on `link`: waits for the first LowState, then the loop runs until the runtime
    /// finishes. `stop` (e.g. set by SIGINT) asks it to stop and lie down.
    pub fn start(model: &RobotModel, config: DaemonConfig, link: RobotLink, policy: Option<Box<dyn GaitPolicy>>, stop: Arc<AtomicBool>) -> Result<Daemon, DaemonError> {
        let robot = SdkRuntime::new(model, config.runtime.clone(), policy).map_err(DaemonError::Config)?;
        let mut mpc = ThreadedMpc::start(config.runtime.controller.mpc, config.lockstep, config.real_time_priority.filter(|_| !config.lockstep).map(|p| p - 1)).map_err(|e| DaemonError::Config(format!("mpc: {e}")))?;
        let helpers_stop = Arc::new(AtomicBool::new(false));
        let mut helpers = Vec::new();
        let RobotLink { mut receiver, mut sender } = link;

        // The transport's reader: every LowState into the triple buffer, stamped on arrival.
        let (mut state_in, mut state_out) = triple_buffer(&Stamped { at_ns: 0, state: LowState::default() });
        // Every LowState also goes through a ring, so that the estimator integrates each sample once.
        let (mut samples_ring_in, mut samples_ring) = rtrb::RingBuffer::<Stamped>::new(SAMPLE_RING);
        let received = Arc::new(AtomicU64::new(0));
        let clock = config.clock;
        {
            let (stop, received) = (helpers_stop.clone(), received.clone());
            helpers.push(spawn("quadgait-lowstate", move || {
                let mut seq = 0;
                while !stop.load(Ordering::Relaxed) {
                    match receiver.recv(Duration::from_millis(5)) {
                        Ok(Some(state)) => {
                            seq += 1;
                            let stamped = Stamped { at_ns: clock.now_ns(), state };
                            let _ = samples_ring_in.push(stamped);
                            state_in.write(stamped);
                            received.store(seq, Ordering::Release);
                        }
                        Ok(None) => {}
                        Err(e) => {
                            eprintln!("quadgait daemon: LowState reader stopped: {e}");
                            return;
                        }
                    }
                }
            })?);
        }
        // The transport's writer: woken by the loop for each LowCmd.
        let (mut cmd_in, mut cmd_out) = triple_buffer(&LowCmd::default());
        let writer = {
            let stop = helpers_stop.clone();
            spawn("quadgait-lowcmd", move || {
                while !stop.load(Ordering::Relaxed) {
                    if cmd_out.update() {
                        if let Err(e) = sender.send(cmd_out.output_buffer_mut()) {
                            eprintln!("quadgait daemon: LowCmd writer stopped: {e}");
                            return;
                        }
                    } else {
                        thread::park_timeout(Duration::from_millis(5));
                    }
                }
            })?
        };
        let writer_thread = writer.thread().clone();
        helpers.push(writer);
        // The command socket.
        let (mut commands_in, mut commands_out) = rtrb::RingBuffer::<CommandMessage>::new(COMMAND_QUEUE);
        if let Some(addr) = config.listen {
            let listener = crate::socket::bind(addr).map_err(DaemonError::Config)?;
            let (stop, limits) = (helpers_stop.clone(), config.runtime.limits);
            helpers.push(spawn("quadgait-commands", move || crate::socket::serve(listener, limits, &mut commands_in, &stop))?);
        }

        // The recorder.
        let (mut samples_in, samples_out) = rtrb::RingBuffer::<crate::record::LoopSample>::new(crate::record::RING);
        let recorder = match &config.record {
            Some(path) => Some(crate::record::start(path.clone(), model, &config.settings, samples_out, helpers_stop.clone()).map_err(DaemonError::Config)?),
            None => None,
        };
        let recording = recorder.is_some();

        // Wait for the first LowState.
        let waited = now_ns();
        while received.load(Ordering::Acquire) == 0 {
            if now_ns() - waited > config.wait_for_state.as_nanos() as u64 {
                helpers_stop.store(true, Ordering::Relaxed);
                return Err(DaemonError::NoState(config.wait_for_state));
            }
            thread::sleep(Duration::from_millis(1));
        }

        let (mut status_in, status) = triple_buffer(&LoopStatus::default());
        let loop_stop = stop.clone();
        let lockstep = config.lockstep;
        let confirm = config.lockstep && config.confirm_readings;
        let period = config.runtime.period;
        let hold = config.damping_hold;
        let timeout_ns = (config.runtime.state_timeout * 1e9) as u64;
        // Lock-step runs are not real time (the server steps when the command comes).
        let priority = if config.lockstep { None } else { config.real_time_priority };
        let hook = config.period_hook;
        let state_period = config.state_period;
        let mut robot = robot;
        let received_in_loop = received.clone();
        let loop_thread = thread::Builder::new()
            .name("quadgait-loop".into())
            .spawn(move || {
                let grant = priority.map(request_real_time).unwrap_or_else(|| RealTimeGrant { warnings: vec!["real-time scheduling not requested".into()], ..RealTimeGrant::default() });
                for w in &grant.warnings {
                    eprintln!("quadgait daemon: warning: {w}");
                }
                let period_ns = (period * 1e9) as u64;
                let mut periods = Histogram::new(Duration::from_micros(5), Duration::from_millis(50));
                let mut jitter = Histogram::new(Duration::from_micros(1), Duration::from_millis(20));
                let mut compute = Histogram::new(Duration::from_micros(5), Duration::from_millis(20));
                let mut state_age = Histogram::new(Duration::from_micros(20), Duration::from_millis(250));
                let (mut overruns, mut skipped) = (0u64, 0u64);
                let mut deadline = clock.now_ns();
                let mut last_wake = 0u64;
                let mut last_tick: Option<u32> = None;
                let mut last_cmd = LowCmd::default();
                let mut dropped = 0u64;
                let mut period_p99 = 0.0;
                let mut arrivals = SampleClock::new(lockstep, state_period);
                let mut current = Stamped { at_ns: clock.now_ns(), state: LowState::default() };
                while let Ok(first) = samples_ring.pop() {
                    current = first;
                }
                arrivals.start(&current.state, current.at_ns);
                let mut confirmation = Confirmation::default();
                let mut finished_at: Option<f64> = None;
                let (mut walk_time, mut walk_distance) = (0.0, 0.0);
                let mut server_silent = false;
                loop {
                    // Wait: for the deadline, or in lock-step for the LowState of the last command.
                    let mut waited_out = false;
                    if lockstep {
                        let waiting = now_ns();
                        let mut resent = waiting;
                        loop {
                            if confirm {
                                while let Ok(next) = samples_ring.pop() {
                                    confirmation.offer(&next.state, next.at_ns, last_tick);
                                }
                                if confirmation.confirmed(last_tick).is_some() {
                                    break;
                                }
                            } else {
                                state_out.update();
                                let s = state_out.peek_output_buffer();
                                if Some(s.state.tick) != last_tick {
                                    break;
                                }
                            }
                            // Lock-step counts the server's silence, not its speed: a busy machine may
                            // answer late, a server that is gone does not answer at all. Once it has
                            // been silent that long, each further period waits only its own length, so
                            // that the fault's damping runs out in wall time too.
                            let patience = if server_silent { period_ns } else { timeout_ns.max(LOCKSTEP_TIMEOUT_NS) };
                            if now_ns() - waiting > patience {
                                waited_out = true;
                                break;
                            }
                            // Lock-step is not real time: wait without holding a core from the transport.
                            std::thread::sleep(Duration::from_micros(20));
                            if now_ns() - resent > LOCKSTEP_RESEND_NS {
                                // The command or its answer was lost: the same command again (the
                                // server applies it only once, by its tick stamp).
                                resent = now_ns();
                                *cmd_in.input_buffer_mut() = last_cmd;
                                cmd_in.publish();
                                writer_thread.unpark();
                            }
                        }
                        server_silent = waited_out;
                    } else {
                        clock.sleep_until(deadline);
                    }
                    let wake = clock.now_ns();
                    if let Some(h) = hook {
                        h(PeriodEvent::Begin { index: periods.count(), phase: robot.phase() });
                    }
                    let dt = if lockstep || last_wake == 0 { period } else { (wake - last_wake) as f64 * 1e-9 };
                    if last_wake != 0 {
                        periods.add(wake - last_wake);
                        jitter.add((wake - last_wake).abs_diff(period_ns));
                    }
                    last_wake = wake;
                    // The samples that came since the last period: all but the newest to the estimator
                    // alone, the newest to this period; none: the last one again, not re-estimated.
                    let mut sample: Option<f64> = None;
                    if confirm {
                        // The confirmed reading (the wait above took every copy from the ring).
                        if let Some((state, at_ns)) = confirmation.confirmed(last_tick)
                            && let Some(interval) = arrivals.accept(state, at_ns)
                        {
                            current = Stamped { at_ns, state: *state };
                            sample = Some(interval);
                        }
                    }
                    while !confirm && let Ok(next) = samples_ring.pop() {
                        // A repeat of the reading before (lock-step: the same tick) is integrated once.
                        let Some(interval) = arrivals.accept(&next.state, next.at_ns) else { continue };
                        if let Some(earlier) = sample {
                            robot.absorb(&current.state, earlier);
                        }
                        current = next;
                        sample = Some(interval);
                    }
                    let stamped = current;
                    last_tick = Some(stamped.state.tick);
                    let age = if lockstep && !waited_out { 0.0 } else { (wake.saturating_sub(stamped.at_ns)) as f64 * 1e-9 };
                    if robot.phase() != Phase::Wait {
                        state_age.add((age * 1e9) as u64);
                    }
                    while let Ok(message) = commands_out.pop() {
                        let _ = robot.drive(&message.drive());
                        if let Some(a) = message.action {
                            robot.act(a);
                        }
                    }
                    // Each stop request (SIGINT) once: the first stops and lies down, a second ends the rest.
                    if loop_stop.swap(false, Ordering::Relaxed) {
                        robot.act(Action::Stop);
                    }
                    let cmd = robot.step(&stamped.state, dt, age, sample, &mut mpc);
                    *cmd_in.input_buffer_mut() = *cmd;
                    if lockstep {
                        // The tick this command answers, for the lock-step server (CRC over it too).
                        let c = cmd_in.input_buffer_mut();
                        c.reserve = stamped.state.tick;
                        c.crc = crate::crc::crc32_of_cmd(c);
                    }
                    last_cmd = *cmd_in.input_buffer_mut();
                    cmd_in.publish();
                    writer_thread.unpark();
                    let t = robot.telemetry();
                    if matches!(robot.phase(), Phase::Walk) {
                        walk_time += dt;
                        walk_distance = t.distance;
                    }
                    // The p99 walks the whole histogram: twice a second, not every period.
                    if periods.count() % STATUS_P99_EVERY == 0 {
                        period_p99 = periods.quantile(0.99).as_secs_f64() * 1e3;
                    }
                    *status_in.input_buffer_mut() = LoopStatus { phase: Some(robot.phase()), telemetry: *t, period_p99, overruns };
                    status_in.publish();
                    let done = clock.now_ns();
                    compute.add(done - wake);
                    if recording {
                        let sample = crate::record::LoopSample { phase: robot.phase(), period_ms: dt * 1e3, compute_ms: (done - wake) as f64 * 1e-6, overruns, state_age_ms: age * 1e3, telemetry: *t };
                        if samples_in.push(sample).is_err() {
                            dropped += 1;
                        }
                    }
                    if let Some(h) = hook {
                        h(PeriodEvent::End);
                    }
                    if robot.finished() {
                        let since = *finished_at.get_or_insert(t.time);
                        if t.time - since >= hold {
                            break;
                        }
                    }
                    // The next deadline; periods already missed are skipped, not bunched.
                    deadline += period_ns;
                    if !lockstep && done > deadline {
                        overruns += 1;
                        let behind = (done - deadline) / period_ns + 1;
                        skipped += behind;
                        deadline += behind * period_ns;
                    }
                }
                let stats = robot.controller().stats();
                let t = robot.telemetry();
                let fault = robot.fault().map(|f| f.to_string());
                Ok(DaemonSummary {
                    exit: fault.clone().unwrap_or_else(|| "finished".into()),
                    fault: fault.is_some(),
                    phase: robot.phase().name().into(),
                    sched_fifo: grant.fifo,
                    memory_locked: grant.locked,
                    warnings: grant.warnings,
                    period: Timing::of(&periods),
                    jitter: Timing::of(&jitter),
                    compute: Timing::of(&compute),
                    state_age: Timing::of(&state_age),
                    overruns,
                    skipped_periods: skipped,
                    mpc_solves: stats.mpc_solves,
                    mpc_mean_ms: if stats.mpc_solves > 0 { stats.mpc_time.as_secs_f64() * 1e3 / stats.mpc_solves as f64 } else { 0.0 },
                    mpc_max_ms: stats.mpc_max_time.as_secs_f64() * 1e3,
                    mpc_skipped: stats.mpc_skipped,
                    states_received: received_in_loop.load(Ordering::Acquire),
                    distance: t.distance,
                    energy: t.energy,
                    battery_energy: t.battery_energy,
                    walk_time,
                    mean_speed: if walk_time > 0.0 { walk_distance / walk_time } else { 0.0 },
                    strategy_switches: robot.strategy_switches(),
                    pd_limited: robot.pd_limited(),
                    record: recording.then_some(crate::record::RecordStats { written: 0, dropped }),
                    gaits_walked: t.gaits_walked.iter().map(|(gait, from)| WalkedGait { gait: gait.to_string(), from }).collect(),
                    gaits_not_listed: t.gaits_walked.dropped(),
                })
            })
            .map_err(|e| DaemonError::Thread(format!("loop thread: {e}")))?;
        Ok(Daemon { stop, status, loop_thread, helpers, helpers_stop, recorder })
    }

    /// The loop's latest status.
    pub fn status(&mut self) -> LoopStatus {
        *self.status.read()
    }

    /// Asks the daemon to stop walking and lie down.
    pub fn request_stop(&self) {
        self.stop.store(true, Ordering::Relaxed);
    }

    /// Whether the loop has ended.
    pub fn is_finished(&self) -> bool {
        self.loop_thread.is_finished()
    }

    /// Waits for the loop to end and the helpers to stop; the run's summary.
    pub fn join(self) -> Result<DaemonSummary, DaemonError> {
        let result = self.loop_thread.join().map_err(|_| DaemonError::Thread("the loop thread panicked".into()))?;
        self.helpers_stop.store(true, Ordering::Release);
        for h in self.helpers {
            h.thread().unpark();
            let _ = h.join();
        }
        let mut summary = result?;
        if let Some(r) = self.recorder {
            let written = r.join().map_err(|_| DaemonError::Thread("the recorder thread panicked".into()))?.map_err(DaemonError::Thread)?;
            if let Some(stats) = summary.record.as_mut() {
                stats.written = written;
            }
        }
        Ok(summary)
    }
}

fn spawn(name: &str, f: impl FnOnce() + Send + 'static) -> Result<thread::JoinHandle<()>, DaemonError> {
    thread::Builder::new().name(name.into()).spawn(f).map_err(|e| DaemonError::Thread(format!("{name}: {e}")))
}
