//! `quadgait bench`: every stage timed (see BENCHMARKS.md for the numbers and what limits them).

use clap::{Args, ValueEnum};
use quadgait_bench as bench;
use quadgait_bench::{ControlBench, EstimatorBench, LoopBench, MpcBench, SimBench, SweepBench};
use quadgait_model::RobotModel;
use quadgait_sim_rapier::SimConfig;
use serde::Serialize;

use super::print_json;
use crate::CliError;

#[derive(Clone, Copy, Debug, PartialEq, ValueEnum)]
pub enum BenchTarget {
    /// Physics steps per second of the standing robot (one thread).
    Sim,
    /// MPC solve times over a 200-solve receding-horizon trot at N = 10, 16, 20, and N = 10 with a fixed structure.
    Mpc,
    /// Controller tick time without and with the MPC, and physics steps while trotting.
    Control,
    /// Closed-loop real-time factor of a 1 m/s trot (simulator + sensors + estimator + controller + MPC
    /// + metrics); on estimated state, beside the same trial on ground truth, repeats interleaved.
    Loop,
    /// The state estimator's update time over a trot's simulated sensor readings.
    Estimator,
    /// Sweep throughput: the quick reproduction's 24 trials on --jobs threads.
    Sweep,
    /// How late a sleeping SCHED_FIFO thread wakes on this machine (--ticks deadlines 3 ms apart, as
    /// cyclictest): the daemon's loop timing cannot beat it. Not part of `all`.
    Wake,
    /// All of the above.
    All,
}

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// What to measure.
    #[arg(value_enum)]
    target: BenchTarget,
    /// sim: steps per timed repeat.
    #[arg(long, default_value_t = 5000)]
    steps: usize,
    /// sim, loop: timed repeats (the median is reported).
    #[arg(long, default_value_t = 7)]
    repeats: usize,
    /// control: ticks timed.
    #[arg(long, default_value_t = 5000)]
    ticks: usize,
    /// sim, loop: time step of the simulator (and the controller) (s; default the engine's: Rapier
    /// 0.001, MuJoCo 0.002).
    #[arg(long, allow_negative_numbers = true)]
    dt: Option<f64>,
    /// loop: the physics engine, rapier or mujoco (a build with `--features mujoco`; docs/engines.md).
    #[arg(long, default_value = "rapier")]
    engine: quadgait_harness::Engine,
    /// sim, loop: Rapier solver substeps per step (default: the simulator's, 2).
    #[arg(long)]
    substeps: Option<usize>,
    /// sim, loop: Gauss–Seidel passes per substep (default: the simulator's, 3).
    #[arg(long)]
    pgs_iterations: Option<usize>,
    /// loop: evaluation window of the trot (s; the trial adds 2.5 s of stand, ramp and settling).
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    duration: f64,
    /// sim, loop: the robot's actuators, go2 or ideal (docs/actuators.md).
    #[arg(long, default_value = "go2")]
    actuators: quadgait_harness::Actuators,
    /// loop: where the controller's state comes from (estimated: also times ground truth, interleaved).
    #[arg(long, default_value = "estimated")]
    state: quadgait_harness::StateSource,
    /// estimator: updates timed.
    #[arg(long, default_value_t = 20000)]
    updates: usize,
    /// sweep: worker threads.
    #[arg(long, default_value_t = 2)]
    jobs: usize,
    /// Print one JSON object (for mpc, an array; for all, an object with one key per stage).
    #[arg(long)]
    json: bool,
}

/// Every stage, for `bench all`.
#[derive(Serialize)]
struct AllBench {
    sim: SimBench,
    mpc: Vec<MpcBench>,
    control: ControlBench,
    #[serde(rename = "loop")]
    closed_loop: LoopBench,
    estimator: EstimatorBench,
    sweep: SweepBench,
}

fn check(args: &BenchArgs) -> Result<(), CliError> {
    let bad = |m: String| Err(CliError::Input(m));
    if args.steps == 0 || args.repeats == 0 {
        return bad("--steps and --repeats must be at least 1".into());
    }
    if args.ticks == 0 {
        return bad("--ticks: must be at least 1".into());
    }
    if let Some(dt) = args.dt
        && !(dt.is_finite() && dt > 0.0 && dt <= 0.005)
    {
        return bad(format!("--dt: {dt} s is outside (0, 0.005]"));
    }
    if args.engine != quadgait_harness::Engine::Rapier && !matches!(args.target, BenchTarget::Loop) {
        return bad(format!("--engine {}: only `bench loop` runs on another engine than Rapier", args.engine));
    }
    for (name, value) in [("--substeps", args.substeps), ("--pgs-iterations", args.pgs_iterations)] {
        if let Some(n) = value
            && !(1..=100).contains(&n)
        {
            return bad(format!("{name}: {n} is outside 1..=100"));
        }
    }
    if !(args.duration.is_finite() && args.duration > 0.0) {
        return bad(format!("--duration: {} s is not a finite positive number", args.duration));
    }
    if args.jobs == 0 {
        return bad("--jobs: must be at least 1".into());
    }
    Ok(())
}

fn run_err(e: impl std::fmt::Display) -> CliError {
    CliError::Run(e.to_string())
}

/// The simulator settings of `--dt`, `--substeps` and `--pgs-iterations` (the simulator's defaults otherwise).
fn sim_config(args: &BenchArgs) -> SimConfig {
    let defaults = SimConfig::default();
    SimConfig {
        dt: args.dt.unwrap_or(args.engine.default_dt()),
        friction: args.engine.default_friction(),
        substeps: args.substeps.unwrap_or(defaults.substeps),
        pgs_iterations: args.pgs_iterations.unwrap_or(defaults.pgs_iterations),
        actuators: quadgait_harness::ActuatorConfig::of(args.actuators),
        ..defaults
    }
}

fn sim(args: &BenchArgs, model: &RobotModel) -> Result<SimBench, CliError> {
    let b = bench::bench_sim(model, sim_config(args), args.steps, args.repeats).map_err(run_err)?;
    if !args.json {
        outln!(
            "sim: {:.0} steps/s median over {} × {} steps (min {:.0}, max {:.0}), dt {} s, {} substeps × {} PGS iterations → real-time factor {:.1}",
            b.steps_per_s, b.repeats, b.steps, b.min_steps_per_s, b.max_steps_per_s, b.dt, b.substeps, b.pgs_iterations, b.rtf
        );
        outln!("  joints: feet {:.3} mm from their kinematic positions standing, stops overshot by {:.3} rad at full torque", b.foot_drift_mm, b.stop_overshoot_rad);
    }
    Ok(b)
}

fn mpc(args: &BenchArgs, model: &RobotModel) -> Result<Vec<MpcBench>, CliError> {
    let cases = [(10, false), (16, false), (20, false), (10, true)];
    let results = cases.into_iter().map(|(n, fixed)| bench::bench_mpc(model, n, 0.03, fixed, 50, 200)).collect::<Result<Vec<_>, _>>().map_err(run_err)?;
    if !args.json {
        outln!("mpc: solve time over a 200-solve receding-horizon trot (dt_mpc 0.03 s, data update included):");
        for r in &results {
            outln!(
                "  N = {:>2}{}: median {:.3} ms, p95 {:.3} ms, p99 {:.3} ms, max {:.3} ms ({} iterations median, {} solvers set up)",
                r.horizon, if r.fixed_structure { " (fixed structure)" } else { "" }, r.median_ms, r.p95_ms, r.p99_ms, r.max_ms, r.median_iterations, r.setups
            );
        }
    }
    Ok(results)
}

fn control(args: &BenchArgs, model: &RobotModel) -> Result<ControlBench, CliError> {
    let b = bench::bench_control(model, args.ticks).map_err(run_err)?;
    if !args.json {
        let t = |s: &bench::TimeStats| format!("median {:.1} µs, p95 {:.1}, p99 {:.1}, max {:.1}", s.median_us, s.p95_us, s.p99_us, s.max_us);
        outln!("control: {} ticks of a 1 m/s trot ({} with an MPC solve)", b.ticks, b.mpc_ticks);
        outln!("  tick excluding the MPC   {}", t(&b.tick_excluding_mpc));
        outln!("  tick with an MPC solve   {}", t(&b.tick_with_mpc));
        outln!("  physics step             {} ({:.0} steps/s trotting)", t(&b.sim_step), b.sim_steps_per_s_trotting);
    }
    Ok(b)
}

fn closed_loop(args: &BenchArgs, model: &RobotModel) -> Result<LoopBench, CliError> {
    let b = bench::bench_loop(model, sim_config(args), args.engine, args.duration, args.repeats, args.state).map_err(run_err)?;
    if !args.json {
        if let (Some(g), Some(r)) = (b.ground_truth_rtf, b.rtf_ratio) {
            outln!("loop on estimated state: real-time factor {:.1} against {:.1} on ground truth (medians, repeats interleaved): ratio {:.2}", b.rtf, g, r);
        }
        outln!(
            "loop ({} engine, {} actuators): real-time factor {:.1} median over {} runs (min {:.1}, max {:.1}) of a {:.1} s trial, dt {} s{}; trot at {:.3} m/s, CoT {:.4}, STB {:.4}{}; MPC {:.1} solves per simulated s, {:.3} ms each, {:.0} % of the wall time",
            b.engine, b.actuators, b.rtf, b.repeats, b.rtf_min, b.rtf_max, b.sim_time, b.dt, if b.engine == quadgait_harness::Engine::Rapier { format!(", {} substeps × {} PGS iterations", b.substeps, b.pgs_iterations) } else { String::new() }, b.mean_speed, b.cot, b.stb,
            if b.success { "" } else { " (fell)" },
            b.mpc_solves_per_s, b.mpc_mean_ms, 100.0 * b.mpc_share
        );
    }
    Ok(b)
}

fn estimator(args: &BenchArgs, model: &RobotModel) -> Result<EstimatorBench, CliError> {
    if args.updates == 0 {
        return Err(CliError::Input("--updates: must be at least 1".into()));
    }
    let b = bench::bench_estimator(model, args.updates).map_err(run_err)?;
    if !args.json {
        outln!("estimator: update median {:.2} µs, p99 {:.2} µs, max {:.1} µs over {} updates of a 1 m/s trot's readings", b.median_us, b.p99_us, b.max_us, b.updates);
    }
    Ok(b)
}

fn sweep(args: &BenchArgs, model: &RobotModel) -> Result<SweepBench, CliError> {
    let b = bench::bench_sweep(model, args.jobs).map_err(run_err)?;
    if !args.json {
        outln!(
            "sweep: {} trials in {:.1} s on {} threads → {:.1} trials/min ({:.1} simulated s per s; {} fell)",
            b.trials, b.wall_time, b.jobs, b.trials_per_minute, b.sim_seconds_per_second, b.failures
        );
    }
    Ok(b)
}

pub fn bench(args: &BenchArgs) -> Result<(), CliError> {
    check(args)?;
    let model = RobotModel::go2();
    let m = &model;
    // Each stage prints its text as it finishes; --json prints the report once at the end.
    let report: serde_json::Value = match args.target {
        BenchTarget::Sim => json(sim(args, m)?),
        BenchTarget::Mpc => json(mpc(args, m)?),
        BenchTarget::Control => json(control(args, m)?),
        BenchTarget::Loop => json(closed_loop(args, m)?),
        BenchTarget::Estimator => json(estimator(args, m)?),
        BenchTarget::Sweep => json(sweep(args, m)?),
        BenchTarget::Wake => wake(args),
        BenchTarget::All => json(AllBench { sim: sim(args, m)?, mpc: mpc(args, m)?, control: control(args, m)?, closed_loop: closed_loop(args, m)?, estimator: estimator(args, m)?, sweep: sweep(args, m)? }),
    };
    if args.json { print_json(&report) } else { Ok(()) }
}

fn wake(args: &BenchArgs) -> serde_json::Value {
    let w = quadgait_robot::rt::wake_lateness(std::time::Duration::from_millis(3), args.ticks as u64, Some(80));
    outln!(
        "wake: {} wake-ups 3 ms apart{}: lateness median {:.3} ms, p99 {:.3} ms, max {:.3} ms; {:.1} % over 1 ms",
        w.count,
        if w.fifo { " (SCHED_FIFO 80)" } else { " (SCHED_FIFO refused: normal scheduling)" },
        w.p50_ms,
        w.p99_ms,
        w.max_ms,
        100.0 * w.late_over_1_ms
    );
    serde_json::json!({"fifo": w.fifo, "count": w.count, "p50_ms": w.p50_ms, "p99_ms": w.p99_ms, "max_ms": w.max_ms, "late_over_1_ms": w.late_over_1_ms})
}

fn json(report: impl Serialize) -> serde_json::Value {
    serde_json::to_value(report).expect("bench reports serialise")
}
