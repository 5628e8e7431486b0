//! `quadgait run`, `quadgait transition`, `quadgait matrix`: the controller in the simulator.

use std::path::PathBuf;

use clap::Args;
use quadgait_experiments::acceptance;
use quadgait_experiments::transition::{run_transition_observed, TransitionConfig};
use quadgait_gait_core::GaitId;
use quadgait_harness::{ActuatorConfig, Actuators, Behaviour, Settings, StateSource, StudySettings, TrialConfig, TrialRun};
use quadgait_model::{RobotModel, TerrainSpec};
use quadgait_record::{LiveServer, Pacer, Recorder, RecorderOptions};

use super::introspect::parse_gait;
use super::print_json;
use crate::errors::{experiment_error, trial_error};
use crate::CliError;

#[derive(Args, Debug)]
pub struct RunArgs {
    /// The gait (walk, trot, bound, run, trot-run).
    #[arg(long, value_parser = parse_gait, default_value = "trot")]
    gait: GaitId,
    /// Commanded forward speed (m/s).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    speed: f64,
    /// Terrain: flat, slope:DEG, flat-slope, continuous-slope, up-down, friction-change[:at=3,mu=0.4].
    #[arg(long, default_value = "flat")]
    terrain: TerrainSpec,
    /// Length of the evaluation window at steady speed (s).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    duration: f64,
    /// Seed of the trial's perturbations (and of the sensor noise).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The robot's actuators: ideal torque sources, or the Go2's motors (torque–speed envelope, rotor
    /// inertia, friction, 2 ms command delay, electrical power; docs/actuators.md).
    #[arg(long, default_value = "go2")]
    actuators: Actuators,
    /// With --actuators go2: time from a command to its action (ms, whole 1 ms steps; default 2, the
    /// Go2's 500 Hz command loop).
    #[arg(long, allow_negative_numbers = true)]
    command_delay: Option<f64>,
    #[command(flatten)]
    engine: EngineArgs,
    /// Age of the state the controller reads (ms, whole 1 ms steps; default 0).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    sensor_delay: f64,
    /// Where the controller's state comes from: estimated (the Go2's simulated IMU and encoders through
    /// the state estimator, and its ground plane under the feet) or ground-truth (the simulator's state
    /// and terrain); docs/estimation.md.
    #[arg(long, default_value = "estimated")]
    state: StateSource,
    /// With --state estimated: the robot has foot force sensors (the Go2 EDU), and the estimator's
    /// contact trust comes from them instead of the gait schedule.
    #[arg(long)]
    foot_forces: bool,
    /// With --state ground-truth: add seeded noise to the true state (joint angles 0.002 rad, joint
    /// velocities 0.05 rad/s, roll and pitch 0.003 rad, angular velocity 0.02 rad/s, linear velocity
    /// 0.02 m/s; standard deviations). On estimated state the simulated sensors have their own noise.
    #[arg(long)]
    noise: bool,
    /// The runtime's behaviour: study (the studies' own), daemon (the daemon's), or
    /// study+ELEMENT[+ELEMENT...] with the elements over-feet, height-by-speed, walk-as-trot,
    /// swing-on-motors; docs/decisions/0004-the-studies-keep-their-own-behaviour.md.
    #[arg(long, default_value = "study")]
    behaviour: Behaviour,
    /// A settings document (TOML): its [controller], [estimator], [plant] and [sensors] laid over the
    /// defaults, before the options above (docs/settings.md).
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Record every channel to this MCAP file (open it in Foxglove; see the README).
    #[arg(long)]
    record: Option<PathBuf>,
    /// Serve the channels live over the Foxglove WebSocket protocol on 127.0.0.1 while the run is paced
    /// to real time (or --time-scale).
    #[arg(long)]
    live: bool,
    /// Port of the live server.
    #[arg(long, default_value_t = 8765, requires = "live")]
    port: u16,
    /// Pace of the live run: simulated seconds per wall second.
    #[arg(long, default_value_t = 1.0, requires = "live", allow_negative_numbers = true)]
    time_scale: f64,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

/// A recorder for --record FILE (and/or --live), ready before the run starts.
pub fn recorder_for(record: Option<&std::path::Path>, live: bool, model: &RobotModel) -> Result<Option<Recorder>, CliError> {
    let options = RecorderOptions::default();
    match record {
        Some(path) => Recorder::to_file(path, model, options).map(Some).map_err(|e| CliError::Input(format!("--record: {e}"))),
        None if live => {
            // Live only: stamp with the wall clock, as Foxglove expects of a live source (a file is
            // stamped with simulated time from 0, also when it is served live at the same time).
            let now = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_nanos() as u64);
            Recorder::new(foxglove::Context::new(), model, options, now).map(Some).map_err(|e| CliError::Input(format!("--live: {e}")))
        }
        None => Ok(None),
    }
}

/// The engine a study runs on, and the friction of its world.
#[derive(Args, Debug, Clone, Copy, Default)]
pub struct EngineArgs {
    /// The physics engine: rapier (quadgait's Go2; the default) or mujoco (Unitree's MJCF in MuJoCo
    /// 3.17, stepping 2 ms; a build with `--features mujoco`, through scripts/mujoco; docs/engines.md).
    /// Over a settings document's `[engine] name`.
    #[arg(long)]
    pub engine: Option<quadgait_harness::Engine>,
    /// Friction μ of the world: Rapier's ground; MuJoCo's feet and ground alike. Default: the engine's
    /// model (Rapier 0.8, Unitree's MJCF 0.4).
    #[arg(long, allow_negative_numbers = true)]
    pub friction: Option<f64>,
}

impl EngineArgs {
    /// `settings` with `--engine` and `--friction` laid over it.
    pub fn settings(&self, settings: Settings) -> Result<Settings, CliError> {
        if let Some(mu) = self.friction
            && !(mu.is_finite() && (0.0..=2.0).contains(&mu))
        {
            return Err(CliError::Input(format!("--friction: {mu} is outside [0, 2]")));
        }
        settings.with_engine(self.engine, self.friction).map_err(super::settings_error)
    }
}

/// A result with the settings it ran with beside its fields.
#[derive(serde::Serialize)]
pub struct WithSettings<'a, T: serde::Serialize> {
    /// The result.
    #[serde(flatten)]
    pub outcome: &'a T,
    /// The resolved settings.
    pub settings: StudySettings,
}

pub fn run(args: &RunArgs) -> Result<(), CliError> {
    let mut config = TrialConfig::new(args.gait, args.speed, args.terrain);
    config.duration = args.duration;
    config.seed = args.seed;
    config.sim.actuators = ActuatorConfig::of(args.actuators);
    let settings = args.engine.settings(super::load_settings(args.config.as_deref(), "quadgait run", &Settings::STUDY)?)?;
    settings.apply_to_trial(&mut config).map_err(super::settings_error)?;
    if let Some(ms) = args.command_delay {
        config.sim.actuators.command_delay = ms * 1e-3;
    }
    config.sensor_delay = args.sensor_delay * 1e-3;
    config.state = args.state;
    config.behaviour = args.behaviour;
    if args.noise {
        if args.state == StateSource::Estimated {
            return Err(CliError::Input("--noise: adds noise to the true state, so it needs --state ground-truth (the estimated state's simulated sensors have their own noise; docs/estimation.md)".into()));
        }
        config.noise = quadgait_harness::SensorNoise::TYPICAL;
    }
    if args.foot_forces {
        if args.state == StateSource::GroundTruth {
            return Err(CliError::Input("--foot-forces: the foot force sensors feed the state estimator, so they need --state estimated".into()));
        }
        config.sensors.foot_forces = true;
    }
    if args.live && !(args.time_scale.is_finite() && args.time_scale > 0.0) {
        return Err(CliError::Input(format!("--time-scale: {} is not a positive number", args.time_scale)));
    }
    let model = RobotModel::go2();
    let mut recorder = recorder_for(args.record.as_deref(), args.live, &model)?;
    let server = match (&recorder, args.live) {
        (Some(r), true) => Some(LiveServer::start(r.context(), args.port).map_err(|e| CliError::Input(format!("--live: {e}")))?),
        _ => None,
    };
    if let Some(s) = &server {
        eprintln!("live: ws://127.0.0.1:{} (Foxglove: Open connection → Foxglove WebSocket)", s.port());
    }
    let pacer = args.live.then(|| Pacer::new(args.time_scale));
    let stop = super::sweep::stop_flag();
    let resolved = StudySettings::of(&config);
    let run = TrialRun::new(&model, config).map_err(trial_error)?;
    let (outcome, stopped) = run
        .run_observed(&stop, &mut |r, last| {
            if let Some(rec) = recorder.as_mut() {
                rec.tick(r, last);
            }
            if let Some(p) = &pacer {
                p.wait(r.sim().state().time);
            }
        })
        .map_err(trial_error)?;
    let result = WithSettings { outcome: &outcome, settings: resolved };
    if let Some(rec) = recorder {
        rec.finish(outcome.sim_time, &result).map_err(|e| CliError::Run(e.to_string()))?;
    }
    drop(server);
    if stopped {
        return Err(CliError::Interrupted(format!("interrupted at t = {:.2} s{}", outcome.sim_time, args.record.as_ref().map(|p| format!("; {} is complete up to there", p.display())).unwrap_or_default())));
    }
    if args.json {
        return print_json(&result);
    }
    outln!("{} at {:.2} m/s on {} (seed {}; {}, friction {})", args.gait, args.speed, args.terrain, args.seed, outcome.engine, outcome.friction);
    match &outcome.fall_reason {
        None => outln!("success      yes"),
        Some(reason) => outln!("success      no: {reason}"),
    }
    outln!("mean speed   {:.3} m/s over the {:.1} s window", outcome.mean_speed, args.duration);
    outln!("distance     {:.2} m in the window ({:.2} m in all)", outcome.distance, outcome.total_distance);
    outln!("time         {:.1} s simulated in {:.2} s: real-time factor {:.1}", outcome.sim_time, outcome.wall_time, outcome.rtf);
    outln!("MPC          {} solves, {} failed, {:.3} ms mean", outcome.mpc_solves, outcome.mpc_failures, outcome.mpc_mean_ms);
    let m = &outcome.motors;
    outln!("actuators    {}; state {}", outcome.actuators, outcome.state);
    if let Some(e) = &outcome.estimation {
        outln!(
            "estimation   velocity RMSE {:.3} m/s (max {:.3}), position drift {:.3} m ({:.2} % of the distance), height RMSE {:.1} mm, attitude RMSE {:.2}°, incline RMSE {:.2}°; gated: {} velocity, {} position, {} contacts vetoed",
            e.velocity_rmse, e.velocity_max, e.position_drift, e.position_drift_percent, 1e3 * e.height_rmse, e.attitude_rmse, e.incline_rmse, e.stats.velocity_rejected, e.stats.position_rejected, e.stats.contact_vetoed
        );
    }
    outln!("CoT          {:.3} mechanical (positive work), {:.3} electrical", outcome.cot, outcome.cot_electrical);
    outln!("energy       {:.0} J positive work, {:.0} J electrical: {:.0} J copper loss, {:.0} J friction", outcome.energy, m.electrical_energy, m.copper_energy, m.friction_energy);
    let peak = |j: usize| (0..4).map(|leg| m.joint_speed_peak.get(3 * leg + j).copied().unwrap_or(0.0)).fold(0.0, f64::max);
    let p99 = |j: usize| (0..4).map(|leg| m.joint_speed_p99.get(3 * leg + j).copied().unwrap_or(0.0)).fold(0.0, f64::max);
    outln!("joint speed  peak / p99 (rad/s): hip {:.1} / {:.1}, thigh {:.1} / {:.1}, knee {:.1} / {:.1} (limits 30.1, 30.1, 15.7)", peak(0), p99(0), peak(1), p99(1), peak(2), p99(2));
    outln!("envelope     {:.2} % of joint-ticks torque-limited", 100.0 * m.envelope_share);
    Ok(())
}

#[derive(Args, Debug)]
pub struct TransitionArgs {
    /// Forward speed (m/s).
    #[arg(long, default_value_t = 1.2, allow_negative_numbers = true)]
    speed: f64,
    /// The gaits in order, comma-separated.
    #[arg(long, value_parser = parse_gait, value_delimiter = ',', default_value = "trot,walk,trot,trot-run")]
    sequence: Vec<GaitId>,
    /// Transition duration T_s (s).
    #[arg(long, default_value_t = 0.5, allow_negative_numbers = true)]
    ts: f64,
    /// How long each gait is held once reached (s).
    #[arg(long, default_value_t = 3.0, allow_negative_numbers = true)]
    hold: f64,
    /// Seed of the perturbations.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// The robot's actuators: ideal or go2 (docs/actuators.md).
    #[arg(long, default_value = "go2")]
    actuators: Actuators,
    #[command(flatten)]
    engine: EngineArgs,
    /// Where the controller's state comes from: estimated (the Go2's simulated IMU and encoders through
    /// the state estimator, and its ground plane under the feet) or ground-truth (the simulator's state
    /// and terrain); docs/estimation.md.
    #[arg(long, default_value = "estimated")]
    state: StateSource,
    /// Write the figure (foot heights and body roll/pitch, transitions shaded) to this .png or .svg.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Record every channel to this MCAP file.
    #[arg(long)]
    record: Option<PathBuf>,
    /// A settings document (TOML): its [controller], [estimator], [plant] and [sensors] laid over the
    /// defaults (docs/settings.md); the JSON records the settings the trial ran with.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

pub fn transition(args: &TransitionArgs) -> Result<(), CliError> {
    if let Some(path) = &args.plot {
        quadgait_report::plot::check_output(path).map_err(|e| CliError::Input(format!("--plot: {e}")))?;
    }
    let mut config = TransitionConfig::new(args.sequence.clone(), args.speed);
    config.trial = config.trial.with_actuators(args.actuators).with_state(args.state);
    args.engine.settings(super::load_settings(args.config.as_deref(), "quadgait transition", &Settings::STUDY)?)?.apply_to_trial(&mut config.trial).map_err(super::settings_error)?;
    config.ts = args.ts;
    config.hold = args.hold;
    config.trial.seed = args.seed;
    let model = RobotModel::go2();
    let mut recorder = recorder_for(args.record.as_deref(), false, &model)?;
    let outcome = run_transition_observed(&model, &config, &mut |r, last| {
        if let Some(rec) = recorder.as_mut() {
            rec.tick(r, last);
        }
    })
    .map_err(experiment_error)?;
    if let Some(rec) = recorder {
        rec.finish(outcome.sim_time, &outcome).map_err(|e| CliError::Run(e.to_string()))?;
    }
    if let Some(path) = &args.plot {
        let names: Vec<&str> = args.sequence.iter().map(|g| g.name()).collect();
        let title = format!("{} at {:.1} m/s, T_s = {} s", names.join(" → "), args.speed, args.ts);
        quadgait_report::plot::transition_figure(&outcome, path, &title).map_err(|e| CliError::Run(e.to_string()))?;
    }
    if args.json {
        return print_json(&outcome);
    }
    outln!("sequence     {} at {:.2} m/s ({}, friction {})", outcome.reached.join(" → "), args.speed, config.trial.engine, config.trial.sim.friction);
    match &outcome.fall_reason {
        None if outcome.success => outln!("success      yes"),
        None => outln!("success      no: the sequence was not completed"),
        Some(reason) => outln!("success      no: {reason}"),
    }
    for i in &outcome.intervals {
        outln!("  {:>6.2} – {:>6.2} s  {}", i.start, i.end, i.action);
    }
    outln!("mean speed   {:.3} m/s after the ramp; {:.1} s simulated in {:.2} s", outcome.mean_speed, outcome.sim_time, outcome.wall_time);
    if let Some(path) = &args.plot {
        outln!("figure       {}", path.display());
    }
    Ok(())
}

#[derive(Args, Debug)]
pub struct MatrixArgs {
    /// Seeds per cell.
    #[arg(long, default_value_t = 5)]
    seeds: u64,
    /// Evaluation window per trial (s).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    duration: f64,
    /// Worker threads (default: all cores).
    #[arg(long)]
    jobs: Option<usize>,
    /// Run every gait at every speed on both terrains, not only the cells the envelope requires.
    #[arg(long)]
    all: bool,
    /// Write the Markdown tables to this file as well.
    #[arg(long)]
    out: Option<PathBuf>,
    /// The robot's actuators: ideal or go2 (docs/actuators.md).
    #[arg(long, default_value = "go2")]
    actuators: Actuators,
    #[command(flatten)]
    engine: EngineArgs,
    /// Where the controller's state comes from: estimated (the Go2's simulated IMU and encoders through
    /// the state estimator, and its ground plane under the feet) or ground-truth (the simulator's state
    /// and terrain); docs/estimation.md.
    #[arg(long, default_value = "estimated")]
    state: StateSource,
    /// The runtime's behaviour: study (the studies' own), daemon (the daemon's: standing over the
    /// feet, the body's height by speed, a walk begun as a trot, the swing PD on the motors), or
    /// study+ELEMENT[+ELEMENT...] with the elements over-feet, height-by-speed, walk-as-trot,
    /// swing-on-motors; docs/decisions/0004-the-studies-keep-their-own-behaviour.md.
    #[arg(long, default_value = "study")]
    behaviour: Behaviour,
    /// A settings document (TOML): its [controller], [estimator], [plant] and [sensors] laid over every
    /// trial's defaults (docs/settings.md). The Markdown ends with the settings the trials ran with.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Print the cells as JSON.
    #[arg(long)]
    json: bool,
}

pub fn matrix(args: &MatrixArgs) -> Result<(), CliError> {
    if !(args.duration.is_finite() && args.duration > 0.0) {
        return Err(CliError::Input(format!("--duration: {} s is not a finite positive number", args.duration)));
    }
    if args.seeds == 0 {
        return Err(CliError::Input("--seeds: must be at least 1".into()));
    }
    if let Some(path) = &args.out {
        super::check_output_file("--out", path)?;
    }
    let jobs = args.jobs.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let settings = args.engine.settings(super::load_settings(args.config.as_deref(), "quadgait matrix", &Settings::STUDY)?)?;
    let plan = acceptance::MatrixPlan { seeds: args.seeds, duration: args.duration, jobs, required_only: !args.all, actuators: ActuatorConfig::of(args.actuators), state: args.state, behaviour: args.behaviour, settings };
    let resolved = plan.resolved_settings().map_err(super::settings_error)?;
    let cells = acceptance::run_matrix(&RobotModel::go2(), &GaitId::ALL, &acceptance::MATRIX_TERRAINS, &plan).map_err(experiment_error)?;
    let text = acceptance::markdown(&cells, args.seeds, args.duration, &resolved);
    if let Some(path) = &args.out {
        std::fs::write(path, &text).map_err(|e| CliError::Input(format!("--out: {}: {e}", path.display())))?;
    }
    if args.json {
        return print_json(&cells);
    }
    outln!("{text}");
    let required: Vec<_> = cells.iter().filter(|c| c.required).collect();
    let full = required.iter().filter(|c| c.successes == c.trials).count();
    outln!("engine: {}, friction {}; actuators: {}; state: {}; behaviour: {}", resolved.engine, resolved.plant.friction, args.actuators, args.state, args.behaviour);
    outln!("required cells with every trial successful: {full} of {}", required.len());
    for c in required.iter().filter(|c| c.successes < c.trials) {
        outln!("  {} {:.1} m/s on {}: {}/{} ({})", c.gait, c.speed, c.terrain, c.successes, c.trials, c.first_failure.as_deref().unwrap_or(""));
    }
    Ok(())
}
