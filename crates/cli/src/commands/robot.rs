//! `quadgait daemon`, `quadgait sim-serve` and `quadgait drive`: the controller on a Go2 (or a
//! simulator serving one) over Unitree SDK2's low-level DDS interface, and its command client.

use std::io::IsTerminal;
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use clap::Args;
use quadgait_gait_core::GaitId;
use quadgait_model::{RobotModel, TerrainSpec};
use quadgait_robot::daemon::{Daemon, DaemonConfig};
use quadgait_robot::dds::DdsNetwork;
use quadgait_sim_serve::{serve, Pacing, ServeConfig, SimServer};
use quadgait_harness::Settings;
use quadgait_runtime::{Action, AdaptiveMap, CommandMessage, GaitPolicy, PaperMap, RuntimeConfig};

use super::introspect::parse_gait;
use super::print_json;
use crate::CliError;

/// The gait policy of `--strategy path --method method`; an error names the option and why.
fn gait_policy(path: &std::path::Path, method: quadgait_experiments::strategy::Method, selector: quadgait_gait_core::SelectorConfig) -> Result<Box<dyn GaitPolicy>, CliError> {
    use quadgait_experiments::strategy::Method;
    let input = |e: String| CliError::Input(format!("--strategy {e}"));
    match method {
        // At most one switch a second on the robot (the hysteresis aside).
        Method::MultiGait { c } => Ok(Box::new(PaperMap::load(path, c).and_then(|p| p.with_dwell(1.0)).map_err(input)?)),
        Method::Adaptive { c } => Ok(Box::new(AdaptiveMap::load(path, c, selector).map_err(input)?)),
        Method::Fixed(g) => Err(CliError::Input(format!("--method {g}: a fixed gait is --gait {g}, without --strategy"))),
        Method::Wang { .. } => Err(CliError::Input(format!("--method {method}: Wang's list is built from a sweep's cells (`quadgait strategy --sweep`), not read from a map file; on the robot: multi-gait c=C or adaptive c=C"))),
        Method::Lookahead { .. } => Err(CliError::Input(format!("--method {method}: needs a height scan of the ground ahead, which the daemon has no sensor for; on the robot: multi-gait c=C or adaptive c=C"))),
    }
}

/// Where DDS runs.
#[derive(Args, Debug, Clone)]
pub struct NetworkArgs {
    /// The network interface DDS uses: `lo` for a simulator on this machine (inside a private network
    /// namespace: `unshare -n`), the Ethernet interface wired to the robot for a Go2.
    #[arg(long, default_value = "lo")]
    network: String,
    /// The DDS domain: 1 for unitree_mujoco and `quadgait sim-serve`, 0 for a Go2.
    #[arg(long, default_value_t = 1)]
    domain: u16,
}

#[derive(Args, Debug)]
pub struct DaemonArgs {
    #[command(flatten)]
    net: NetworkArgs,
    /// Control loop frequency (Hz); its period divides the MPC's 30 ms step: 500, 333.33333, 200, ...
    /// (against unitree_mujoco on a 2-core machine: 333.33333, see docs/daemon.md).
    /// Default 500 (or the settings document's `runtime.period`).
    #[arg(long)]
    loop_hz: Option<f64>,
    /// The gait to walk in (without --strategy; a remote's or a client's command changes it).
    #[arg(long, value_parser = parse_gait)]
    gait: Option<GaitId>,
    /// Walk at this forward speed once standing (m/s); without it the robot stands until told to walk.
    #[arg(long)]
    speed: Option<f64>,
    /// Lateral speed (m/s, positive left). Default 0.
    #[arg(long, allow_negative_numbers = true)]
    lateral: Option<f64>,
    /// Yaw rate (rad/s, positive left). Default 0.
    #[arg(long, allow_negative_numbers = true)]
    yaw_rate: Option<f64>,
    /// Stop, lie down and exit after walking this long (s).
    #[arg(long)]
    duration: Option<f64>,
    /// After lying down, hold the crouch this long before exiting (s); a second SIGINT ends it sooner.
    /// Default 1.
    #[arg(long)]
    rest: Option<f64>,
    /// A scripted gait sequence while walking, GAIT:START (s after walking began), e.g. trot:0,walk:4,trot:8.
    #[arg(long, value_delimiter = ',', value_parser = parse_step)]
    sequence: Vec<(f64, GaitId)>,
    /// Pick the gait from this map and the estimated ground: the paper's velocity-gait map
    /// (`quadgait map`'s map.json) for `--method multi-gait c=C`, quadgait's incline map
    /// (`reproduce`'s map-inclines.json, `quadgait map --inclines`) for `--method adaptive c=C`.
    #[arg(long)]
    strategy: Option<PathBuf>,
    /// How --strategy's map picks the gait: `multi-gait c=C` (the paper's strategy, switching at most
    /// once a second) or `adaptive c=C` (quadgait's incline map through its selector).
    #[arg(long, default_value = "multi-gait c=0.5", requires = "strategy")]
    method: quadgait_experiments::strategy::Method,
    /// The JSON-lines command socket (`quadgait drive`), on 127.0.0.1 only.
    #[arg(long)]
    listen: Option<SocketAddr>,
    /// Lock-step with `sim-serve --lockstep` (or unitree_mujoco's `headless.py --lockstep`): each
    /// period waits for the answer to the last command.
    #[arg(long)]
    lockstep: bool,
    /// With --lockstep: take a LowState only once two copies of its tick agree, for a simulator that
    /// can publish a torn copy (unitree_mujoco's headless.py fills one LowState from two threads).
    #[arg(long, requires = "lockstep")]
    confirm_readings: bool,
    /// Do not ask for SCHED_FIFO and locked memory.
    #[arg(long)]
    no_realtime: bool,
    /// Robot seconds per wall-clock second, in (0, 1]: below 1 against a simulator paced slower than
    /// real time (unitree_mujoco's `headless.py --rate`, the same factor), for a machine that cannot
    /// run both in real time. The loop's period, the timeouts and the walk's duration are robot time.
    #[arg(long, default_value_t = 1.0)]
    time_scale: f64,
    /// Damping and exit when no LowState came for this long (ms). Default 50.
    #[arg(long)]
    state_timeout: Option<f64>,
    /// How long to wait for the first LowState (s).
    #[arg(long, default_value_t = 10.0)]
    wait: f64,
    /// Contact trust from the foot force sensors (Go2 EDU): 0 below LOW, 1 above HIGH (LowState units).
    #[arg(long, value_delimiter = ',', num_args = 2)]
    foot_force_trust: Option<Vec<f64>>,
    /// Carry the COM this high over the ground while balancing and walking (m, on level ground; lower
    /// on inclines, as in simulation), 0.25–0.34. Default: by the speed command, 0.31 at and below
    /// 0.5 m/s rising to 0.34 at 1.0 m/s and above: against unitree_mujoco 0.31 keeps the knees off
    /// their stops at 0.5 m/s, but a 1.0 m/s trot needs 0.34 (docs/daemon.md).
    #[arg(long)]
    body_height: Option<f64>,
    /// Ignore the wireless remote.
    #[arg(long)]
    no_remote: bool,
    /// Record every loop period to this file: `.mcap` (the channels of a simulated run's recording and
    /// the loop's timing) or `.jsonl`.
    #[arg(long)]
    record: Option<PathBuf>,
    /// Write the run summary as JSON to this file too.
    #[arg(long)]
    summary: Option<PathBuf>,
    /// A settings document (TOML): its [runtime], [controller], [estimator] and [policy] laid over the
    /// daemon's defaults, before the options above (docs/settings.md). The summary records the
    /// settings the daemon ran with.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
}

/// The COM heights `--body-height` takes (m): from 0.25 (the lie-down, which the controller carries
/// out, goes to 0.22) to the controller's default 0.34, above which the knees would walk at their
/// extension stops (at 0.34 a 0.5 m/s walk on unitree_mujoco already rides them, docs/daemon.md).
const BODY_HEIGHT_RANGE: [f64; 2] = [0.25, 0.34];

fn parse_step(s: &str) -> Result<(f64, GaitId), String> {
    let (gait, at) = s.split_once(':').ok_or_else(|| format!("'{s}' is not GAIT:START"))?;
    let at: f64 = at.parse().map_err(|_| format!("'{at}' in '{s}' is not a time in seconds"))?;
    if !(at.is_finite() && at >= 0.0) {
        return Err(format!("'{s}': the start must be a non-negative time"));
    }
    Ok((at, parse_gait(gait)?))
}

fn input(e: impl std::fmt::Display) -> CliError {
    CliError::Input(e.to_string())
}

fn network(net: &NetworkArgs) -> Result<DdsNetwork, CliError> {
    DdsNetwork::join(net.domain, &net.network).map_err(|e| CliError::Input(format!("--network {} --domain {}: {e}", net.network, net.domain)))
}

fn interrupt_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let set = flag.clone();
    let _ = ctrlc::set_handler(move || set.store(true, Ordering::SeqCst));
    flag
}

pub fn daemon(args: &DaemonArgs) -> Result<(), CliError> {
    if let Some(hz) = args.loop_hz
        && !(hz.is_finite() && (50.0..=2000.0).contains(&hz))
    {
        return Err(input(format!("--loop-hz: {hz} Hz is outside [50, 2000] Hz")));
    }
    if args.duration.is_some_and(|d| !(d.is_finite() && d > 0.0)) {
        return Err(input("--duration: must be a positive number of seconds"));
    }
    // The daemon's defaults, the settings document over them, then the options given.
    let settings = super::load_settings(args.config.as_deref(), "quadgait daemon", &Settings::DAEMON)?;
    let mut runtime = settings.runtime(&RuntimeConfig::at_loop_hz(args.loop_hz.unwrap_or(500.0))).map_err(super::settings_error)?;
    if let Some(hz) = args.loop_hz {
        runtime.period = 1.0 / hz;
        runtime.controller.dt = 1.0 / hz;
    }
    let start = &mut runtime.start;
    start.forward = args.speed.unwrap_or(start.forward);
    start.lateral = args.lateral.unwrap_or(start.lateral);
    start.yaw_rate = args.yaw_rate.unwrap_or(start.yaw_rate);
    // A strategy picks the gait unless one is given.
    start.gait = args.gait.or(if args.strategy.is_some() { None } else { start.gait });
    runtime.walk_at_start |= args.speed.is_some();
    runtime.walk_duration = args.duration.or(runtime.walk_duration);
    if let Some(rest) = args.rest {
        if !(rest.is_finite() && rest >= 0.0) {
            return Err(input(format!("--rest: {rest} s is not a non-negative time")));
        }
        runtime.rest_time = rest;
    }
    if !args.sequence.is_empty() {
        runtime.sequence = args.sequence.clone();
    }
    if let Some(ms) = args.state_timeout {
        runtime.state_timeout = ms / 1e3;
    }
    runtime.remote &= !args.no_remote;
    if let Some(v) = &args.foot_force_trust {
        runtime.foot_force_trust = Some([v[0], v[1]]);
    }
    if let Some(h) = args.body_height {
        if !(h.is_finite() && (BODY_HEIGHT_RANGE[0]..=BODY_HEIGHT_RANGE[1]).contains(&h)) {
            return Err(input(format!("--body-height: {h} m is outside [{}, {}] m (refused, not clamped)", BODY_HEIGHT_RANGE[0], BODY_HEIGHT_RANGE[1])));
        }
        runtime.body_height = quadgait_runtime::HeightBySpeed::fixed(h);
    }
    // Refused before anything joins a network: the settings and the rules between them (the start
    // command within the command limits, the sequence) are the runtime's to check.
    runtime.validate().map_err(|e| input(format!("the runtime's settings: {e}")))?;
    let policy = settings.policy().map_err(super::settings_error)?;
    let strategy = match &args.strategy {
        Some(path) => Some(gait_policy(path, args.method, policy.selector)?),
        None => None,
    };
    let resolved = serde_json::json!({ "runtime": runtime, "controller": runtime.controller, "estimator": runtime.estimator, "policy": policy });
    let mut config = DaemonConfig::new(runtime);
    config.settings = resolved.clone();
    config.lockstep = args.lockstep;
    config.confirm_readings = args.confirm_readings;
    config.real_time_priority = (!args.no_realtime).then_some(80);
    config.clock = quadgait_robot::rt::RobotClock::scaled(args.time_scale).ok_or_else(|| input(format!("--time-scale: {} is not in (0, 1]", args.time_scale)))?;
    if args.lockstep && args.time_scale != 1.0 {
        return Err(input("--time-scale: lock-step runs take the simulator's time; give one or the other"));
    }
    config.wait_for_state = Duration::from_secs_f64(args.wait.max(0.0));
    config.listen = args.listen;
    if let Some(p) = &args.record {
        quadgait_robot::record::check_path(p).map_err(|e| CliError::Input(format!("--record {e}")))?;
        super::check_output_file("--record", p)?;
    }
    config.record = args.record.clone();
    if let Some(a) = args.listen
        && !a.ip().is_loopback()
    {
        return Err(input(format!("--listen {a}: the command socket listens on 127.0.0.1 only")));
    }
    if let Some(p) = &args.summary {
        super::check_output_file("--summary", p)?;
    }
    let model = RobotModel::go2();
    let dds = network(&args.net)?;
    let link = dds.robot_link().map_err(|e| CliError::Run(e.to_string()))?;
    let stop = interrupt_flag();
    eprintln!("quadgait daemon: waiting for LowState on {} (domain {}) …", args.net.network, args.net.domain);
    let mut daemon = Daemon::start(&model, config, link, strategy, stop).map_err(|e| match e {
        quadgait_robot::daemon::DaemonError::Config(m) => CliError::Input(m),
        other => CliError::Run(other.to_string()),
    })?;
    let tty = std::io::stderr().is_terminal();
    let mut last = Instant::now() - Duration::from_secs(10);
    while !daemon.is_finished() {
        std::thread::sleep(Duration::from_millis(100));
        let every = if tty { Duration::from_millis(200) } else { Duration::from_secs(2) };
        if last.elapsed() >= every {
            last = Instant::now();
            let s = daemon.status();
            let t = s.telemetry;
            let line = format!(
                "{:<8} t {:6.1} s  v {:5.2} m/s (cmd {:4.2})  gait {:<8} incline {:5.1}°  period p99 {:.2} ms  overruns {}",
                s.phase.map_or("-", |p| p.name()),
                t.time,
                t.forward_speed,
                t.speed_command,
                t.gait.map_or("-".to_string(), |g| g.to_string()),
                t.incline_deg,
                s.period_p99,
                s.overruns
            );
            if tty { eprint!("\r{line}") } else { eprintln!("{line}") }
        }
    }
    if tty {
        eprintln!();
    }
    let summary = daemon.join().map_err(|e| CliError::Run(e.to_string()))?;
    eprintln!(
        "quadgait daemon: {} — loop period p50 {:.3} / p99 {:.3} / max {:.3} ms, jitter p99 {:.3} ms, {} overruns; MPC {} solves, mean {:.2} ms, max {:.2} ms; {:.1} m in {:.1} s walking; {:.0} J",
        summary.exit, summary.period.p50, summary.period.p99, summary.period.max, summary.jitter.p99, summary.overruns, summary.mpc_solves, summary.mpc_mean_ms, summary.mpc_max_ms, summary.distance, summary.walk_time, summary.energy
    );
    let (fault, exit) = (summary.fault, summary.exit.clone());
    let mut summary = serde_json::to_value(&summary).expect("serialisable");
    summary["settings"] = resolved;
    if let Some(p) = &args.summary {
        std::fs::write(p, serde_json::to_string_pretty(&summary).expect("serialisable") + "\n").map_err(|e| CliError::Run(format!("--summary {}: {e}", p.display())))?;
    }
    print_json(&summary)?;
    if fault { Err(CliError::Run(format!("damping: {exit}"))) } else { Ok(()) }
}

#[derive(Args, Debug)]
pub struct SimServeArgs {
    #[command(flatten)]
    net: NetworkArgs,
    /// One LowState period of physics per LowCmd (deterministic, for tests), instead of the wall clock.
    #[arg(long)]
    lockstep: bool,
    /// Simulated seconds per wall-clock second of the wall-clock pacing (1: real time).
    #[arg(long, default_value_t = 1.0)]
    time_scale: f64,
    /// Terrain: flat, slope:DEG, flat-slope, continuous-slope, up-down, friction-change[:at=3,mu=0.4].
    #[arg(long, default_value = "flat")]
    terrain: TerrainSpec,
    /// Simulated seconds to serve (default: until SIGINT).
    #[arg(long)]
    duration: Option<f64>,
    /// Seed of the sensor noise.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Simulate foot force sensors (the Go2 EDU's), reported in newtons in LowState.foot_force.
    #[arg(long)]
    foot_forces: bool,
    /// Stop publishing LowState at this simulated time (s), for --pause-for seconds (a loss test).
    #[arg(long)]
    pause_at: Option<f64>,
    /// Length of the pause (s).
    #[arg(long, default_value_t = 1.0)]
    pause_for: f64,
    /// Falls count after this simulated time (s).
    #[arg(long, default_value_t = 5.0)]
    grace: f64,
    /// Write the true base state at 50 Hz as JSON lines (t, pos, vel).
    #[arg(long)]
    log: Option<PathBuf>,
    /// A settings document (TOML): its [plant] and [sensors] laid over the server's defaults, before
    /// the options above (docs/settings.md).
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
}

pub fn sim_serve(args: &SimServeArgs) -> Result<(), CliError> {
    if !(args.time_scale.is_finite() && args.time_scale > 0.0) {
        return Err(input(format!("--time-scale: {} is not a positive number of simulated seconds per second", args.time_scale)));
    }
    if let Some(p) = &args.log {
        super::check_output_file("--log", p)?;
    }
    let mut config = ServeConfig { pacing: if args.lockstep { Pacing::LockStep } else { Pacing::WallClock { time_scale: args.time_scale } }, terrain: args.terrain, seed: args.seed, duration: args.duration, pause_at: args.pause_at, pause_for: args.pause_for, fall_grace: args.grace, ..ServeConfig::default() };
    // The server's defaults (the LowCmd's way over DDS is the command's delay: the motors' own 2 ms
    // is not added again), the settings document over them, then the options given.
    let settings = super::load_settings(args.config.as_deref(), "quadgait sim-serve", &Settings::PLANT)?;
    config.sim = settings.plant(&config.sim).map_err(super::settings_error)?;
    config.sensors = settings.sensors(&config.sensors).map_err(super::settings_error)?;
    config.sensors.foot_forces |= args.foot_forces;
    let model = RobotModel::go2();
    let server = SimServer::new(&model, config).map_err(input)?;
    let dds = network(&args.net)?;
    let link = dds.server_link().map_err(|e| CliError::Run(e.to_string()))?;
    let stop = interrupt_flag();
    eprintln!("quadgait sim-serve: the Go2 on {} (domain {}), {}", args.net.network, args.net.domain, if args.lockstep { "lock-step" } else { "wall clock" });
    let summary = serve(server, link, &stop).map_err(CliError::Run)?;
    if let Some(p) = &args.log {
        let text: String = summary.log.iter().map(|s| serde_json::to_string(s).expect("serialisable") + "\n").collect();
        std::fs::write(p, text).map_err(|e| CliError::Run(format!("--log {}: {e}", p.display())))?;
    }
    print_json(&summary)
}

#[derive(Args, Debug)]
pub struct DriveArgs {
    /// The daemon's command socket (its --listen).
    #[arg(long, default_value = "127.0.0.1:7447")]
    to: SocketAddr,
    /// Forward speed (m/s).
    #[arg(long, allow_negative_numbers = true)]
    speed: Option<f64>,
    /// Lateral speed (m/s).
    #[arg(long, allow_negative_numbers = true)]
    lateral: Option<f64>,
    /// Yaw rate (rad/s).
    #[arg(long, allow_negative_numbers = true)]
    yaw_rate: Option<f64>,
    /// Gait.
    #[arg(long, value_parser = parse_gait)]
    gait: Option<GaitId>,
    /// Start walking.
    #[arg(long)]
    walk: bool,
    /// Stop, lie down and exit.
    #[arg(long)]
    stop: bool,
    /// Damping now (emergency stop).
    #[arg(long)]
    damp: bool,
}

pub fn drive(args: &DriveArgs) -> Result<(), CliError> {
    let action = match (args.walk, args.stop, args.damp) {
        (false, false, false) => None,
        (true, false, false) => Some(Action::Walk),
        (false, true, false) => Some(Action::Stop),
        (false, false, true) => Some(Action::Damp),
        _ => return Err(input("--walk, --stop and --damp: give at most one")),
    };
    if !args.to.ip().is_loopback() {
        return Err(input(format!("--to {}: the daemon's command socket is on 127.0.0.1 only", args.to)));
    }
    let message = CommandMessage { forward: args.speed, lateral: args.lateral, yaw_rate: args.yaw_rate, gait: args.gait, action };
    let reply = quadgait_robot::socket::send(args.to, &message).map_err(CliError::Run)?;
    outln!("{reply}");
    let value: serde_json::Value = serde_json::from_str(&reply).map_err(|e| CliError::Run(format!("reply {reply}: {e}")))?;
    if value["ok"].as_bool() == Some(true) { Ok(()) } else { Err(CliError::Input(format!("refused: {}", value["error"].as_str().unwrap_or("?")))) }
}
