//! The controller's tick time and the closed loop's real-time factor, on a trot at 1 m/s on flat ground.

use std::time::Instant;

use quadgait_control::{Command, LocomotionController, Mode};
use quadgait_gait_core::GaitId;
use quadgait_model::{home_pose, RobotModel};
use quadgait_sim_rapier::{SimConfig, Simulator};
use serde::Serialize;

use quadgait_harness::{run_trial, StateSource, TrialConfig, TrialError};
use quadgait_metrics::{median, quantile};

use crate::BenchError;

/// Median, tail and worst of a set of durations (µs).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct TimeStats {
    /// Median (µs).
    pub median_us: f64,
    /// 95th percentile (µs).
    pub p95_us: f64,
    /// 99th percentile (µs).
    pub p99_us: f64,
    /// Slowest (µs).
    pub max_us: f64,
}

impl TimeStats {
    /// The statistics of `values` (µs; sorted here).
    pub fn of(values: &mut [f64]) -> TimeStats {
        values.sort_by(f64::total_cmp);
        TimeStats { median_us: median(values), p95_us: quantile(values, 0.95), p99_us: quantile(values, 0.99), max_us: values.last().copied().unwrap_or(f64::NAN) }
    }
}

/// Where the time of one closed-loop tick goes, over a steady trot.
#[derive(Clone, Debug, Serialize)]
pub struct ControlBench {
    /// Ticks timed.
    pub ticks: usize,
    /// Of which with an MPC solve.
    pub mpc_ticks: usize,
    /// A controller tick without its MPC solve (the solve's own time, data update included, taken out).
    pub tick_excluding_mpc: TimeStats,
    /// A whole controller tick, on ticks with an MPC solve.
    pub tick_with_mpc: TimeStats,
    /// One physics step while trotting.
    pub sim_step: TimeStats,
    /// Physics steps per second while trotting (from the median step).
    pub sim_steps_per_s_trotting: f64,
}

/// Times `ticks` ticks of a 1 m/s trot after a 3 s start (stand, speed ramp, settling).
pub fn bench_control(model: &RobotModel, ticks: usize) -> Result<ControlBench, BenchError> {
    // The controller alone on the simulator's true state and terrain (no estimator, no runtime).
    let config = TrialConfig::new(GaitId::Trot, 1.0, quadgait_model::TerrainSpec::Flat);
    let terrain = quadgait_model::Terrain::new(&config.terrain);
    let mut sim = Simulator::new(model, &terrain, config.sim).map_err(TrialError::from)?;
    sim.spawn_standing(&home_pose(), 0.0, 0.0).map_err(TrialError::from)?;
    let mut controller = LocomotionController::new(model, config.controller, GaitId::Trot).map_err(TrialError::from)?;
    let tick = |sim: &mut Simulator, controller: &mut LocomotionController| -> Result<(std::time::Duration, std::time::Duration), BenchError> {
        let m = *sim.state();
        let t0 = Instant::now();
        let tau = controller.tick(&m, &terrain).map_err(TrialError::from)?;
        let tick = t0.elapsed();
        let t1 = Instant::now();
        sim.step(&tau).map_err(TrialError::from)?;
        Ok((tick, t1.elapsed()))
    };
    while sim.state().time < 3.0 {
        if sim.state().time >= config.stand_time && controller.mode() == Mode::Stand {
            controller.set_mode(Mode::Locomote);
            controller.set_command(Command::forward(config.speed));
        }
        tick(&mut sim, &mut controller)?;
    }
    if sim.state().base_position.z < 0.2 {
        return Err(BenchError::Fell("the trot fell during the benchmark's start".into()));
    }
    let (mut without, mut with, mut steps) = (Vec::with_capacity(ticks), Vec::new(), Vec::with_capacity(ticks));
    for _ in 0..ticks {
        let (solves, mpc_time) = (controller.stats().mpc_solves, controller.stats().mpc_time);
        let (tick, step) = tick(&mut sim, &mut controller)?;
        let stats = controller.stats();
        if stats.mpc_solves > solves {
            with.push(tick.as_secs_f64() * 1e6);
        }
        without.push((tick.saturating_sub(stats.mpc_time - mpc_time)).as_secs_f64() * 1e6);
        steps.push(step.as_secs_f64() * 1e6);
    }
    let sim_step = TimeStats::of(&mut steps);
    Ok(ControlBench {
        ticks,
        mpc_ticks: with.len(),
        tick_excluding_mpc: TimeStats::of(&mut without),
        tick_with_mpc: TimeStats::of(&mut with),
        sim_step,
        sim_steps_per_s_trotting: 1e6 / sim_step.median_us,
    })
}

/// The closed loop (simulator + controller + MPC + metrics) of a 1 m/s trot on flat ground.
#[derive(Clone, Debug, Serialize)]
pub struct LoopBench {
    /// The physics engine.
    pub engine: quadgait_harness::Engine,
    /// Time step of the simulator and the controller (s).
    pub dt: f64,
    /// Rapier solver substeps per step.
    pub substeps: usize,
    /// Gauss–Seidel passes per substep.
    pub pgs_iterations: usize,
    /// The robot's actuators.
    pub actuators: quadgait_sim_rapier::Actuators,
    /// Where the controller's state came from.
    pub state: StateSource,
    /// On estimated state: the median real-time factor of the same trial on ground-truth state, its
    /// repeats interleaved with these (one sitting).
    pub ground_truth_rtf: Option<f64>,
    /// On estimated state: `rtf` / `ground_truth_rtf`, the cost of the sensors and the estimator.
    pub rtf_ratio: Option<f64>,
    /// Simulated seconds per repeat (stand, ramp, settling and window).
    pub sim_time: f64,
    /// Repeats (the same seeded trial each time).
    pub repeats: usize,
    /// Real-time factor at the median repeat: simulated seconds per wall second, one thread.
    pub rtf: f64,
    /// Slowest repeat's real-time factor.
    pub rtf_min: f64,
    /// Fastest repeat's real-time factor.
    pub rtf_max: f64,
    /// MPC solves per simulated second.
    pub mpc_solves_per_s: f64,
    /// Mean wall time of an MPC solve inside the loop (ms), in the median repeat.
    pub mpc_mean_ms: f64,
    /// Share of the median repeat's wall time spent in MPC solves.
    pub mpc_share: f64,
    /// What the trial measured, to compare accuracy across dt and iterations: no fall.
    pub success: bool,
    /// Mean forward speed over the window (m/s).
    pub mean_speed: f64,
    /// Cost of transport over the window.
    pub cot: f64,
    /// Mean stability index over the window.
    pub stb: f64,
}

/// Runs the 1 m/s trot (window `duration` s) `repeats` times on the simulator settings `sim` and the
/// state from `state`; the controller runs at the simulator's time step. On estimated state each repeat
/// is followed by the same trial on ground-truth state, for the ratio of their real-time factors.
pub fn bench_loop(model: &RobotModel, sim: SimConfig, engine: quadgait_harness::Engine, duration: f64, repeats: usize, state: StateSource) -> Result<LoopBench, BenchError> {
    let mut config = TrialConfig::new(GaitId::Trot, 1.0, quadgait_model::TerrainSpec::Flat).with_state(state).on_engine(engine);
    config.duration = duration;
    config.sim = sim;
    config.controller.dt = sim.dt;
    let reference = config.clone().with_state(StateSource::GroundTruth);
    let mut outcomes = Vec::with_capacity(repeats);
    let mut reference_rtfs = Vec::new();
    for _ in 0..repeats.max(1) {
        outcomes.push(run_trial(model, config.clone())?);
        if state == StateSource::Estimated {
            reference_rtfs.push(run_trial(model, reference.clone())?.rtf);
        }
    }
    let ground_truth_rtf = (!reference_rtfs.is_empty()).then(|| median(&mut reference_rtfs));
    outcomes.sort_by(|a, b| a.rtf.total_cmp(&b.rtf));
    let mut rtfs: Vec<f64> = outcomes.iter().map(|o| o.rtf).collect();
    let rtf = median(&mut rtfs);
    let o = &outcomes[outcomes.len() / 2];
    Ok(LoopBench {
        engine,
        dt: sim.dt,
        substeps: sim.substeps,
        pgs_iterations: sim.pgs_iterations,
        actuators: sim.actuators.kind,
        state,
        ground_truth_rtf,
        rtf_ratio: ground_truth_rtf.map(|g| rtf / g),
        sim_time: o.sim_time,
        repeats: rtfs.len(),
        rtf,
        rtf_min: rtfs[0],
        rtf_max: rtfs[rtfs.len() - 1],
        mpc_solves_per_s: o.mpc_solves as f64 / o.sim_time,
        mpc_mean_ms: o.mpc_mean_ms,
        mpc_share: o.mpc_solves as f64 * o.mpc_mean_ms * 1e-3 / o.wall_time,
        success: o.success,
        mean_speed: o.mean_speed,
        cot: o.cot,
        stb: o.stb,
    })
}
