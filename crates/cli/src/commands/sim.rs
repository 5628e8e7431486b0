//! `quadgait stand` and `quadgait bench`: the simulator on its own.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use experiments::bench;
use experiments::stand::{self, StandError, StandRequest};

use super::print_json;
use crate::CliError;

#[derive(Args, Debug)]
pub struct StandArgs {
    /// A quadruped URDF (default: the embedded Go2 of models/go2/go2.urdf).
    #[arg(long)]
    urdf: Option<PathBuf>,
    /// Terrain: flat, slope:DEG, flat-slope, continuous-slope, up-down, friction-change[:at=3,mu=0.4].
    #[arg(long, default_value = "flat")]
    terrain: String,
    /// Seconds to hold the stand.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    duration: f64,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

pub fn stand(args: &StandArgs) -> Result<(), CliError> {
    let request = StandRequest { urdf: args.urdf.clone(), terrain: args.terrain.clone(), duration: args.duration, ..StandRequest::default() };
    let report = stand::run_stand(&request).map_err(|e| match e {
        StandError::Sim(sim) => CliError::Run(sim.to_string()),
        other => CliError::Input(other.to_string()),
    })?;
    if args.json {
        return print_json(&report);
    }
    println!("model        {} ({:.3} kg)", report.model, report.total_mass);
    println!("terrain      {}", report.terrain);
    println!("stood        {:.2} s under joint PD (Kp {}, Kd {}) at the home pose", report.duration, stand::STAND_KP, stand::STAND_KD);
    println!("base height  {:.4} m above the ground", report.base_height);
    println!("tilt         {:.3}° (largest after 1 s: {:.3}°), drift {:.4} m", report.tilt_deg, report.max_tilt_deg, report.drift);
    let f = report.foot_forces;
    println!("foot forces  FR {:.1}  FL {:.1}  RR {:.1}  RL {:.1} N", f[0], f[1], f[2], f[3]);
    println!(
        "sum / weight {:.4} (at rest on this ground: {:.4})",
        report.force_sum_over_weight, report.expected_force_ratio
    );
    if let Some(body) = &report.body_contact {
        println!("warning      '{body}' touched the ground");
    }
    Ok(())
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum BenchTarget {
    /// Physics steps per second of the standing robot (one thread).
    Sim,
    /// MPC solve times over a 200-solve receding-horizon trot at N = 10, 16, 20.
    Mpc,
}

#[derive(Args, Debug)]
pub struct BenchArgs {
    /// What to measure.
    #[arg(value_enum)]
    target: BenchTarget,
    /// Steps per timed repeat.
    #[arg(long, default_value_t = 5000)]
    steps: usize,
    /// Timed repeats (the median is reported).
    #[arg(long, default_value_t = 7)]
    repeats: usize,
    /// Print one JSON object.
    #[arg(long)]
    json: bool,
}

pub fn bench(args: &BenchArgs) -> Result<(), CliError> {
    if args.steps == 0 || args.repeats == 0 {
        return Err(CliError::Input("--steps and --repeats must be at least 1".into()));
    }
    match args.target {
        BenchTarget::Sim => {
            let model = experiments::quadgait_model::RobotModel::go2();
            let b = bench::bench_sim(&model, Default::default(), args.steps, args.repeats).map_err(|e| CliError::Run(e.to_string()))?;
            if args.json {
                return print_json(&b);
            }
            println!(
                "sim: {:.0} steps/s median over {} × {} steps (min {:.0}, max {:.0}), dt {} s → real-time factor {:.1}",
                b.steps_per_s, b.repeats, b.steps, b.min_steps_per_s, b.max_steps_per_s, b.dt, b.rtf
            );
        }
        BenchTarget::Mpc => {
            let model = experiments::quadgait_model::RobotModel::go2();
            let results = [10, 16, 20]
                .into_iter()
                .map(|n| bench::bench_mpc(&model, n, 0.03, 50, 200))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| CliError::Run(e.to_string()))?;
            if args.json {
                return print_json(&results);
            }
            println!("MPC solve time over a 200-solve receding-horizon trot (dt_mpc 0.03 s, data update included):");
            for r in results {
                println!(
                    "  N = {:>2}: median {:.3} ms, p95 {:.3} ms, p99 {:.3} ms, max {:.3} ms ({} iterations median, {} solvers set up)",
                    r.horizon, r.median_ms, r.p95_ms, r.p99_ms, r.max_ms, r.median_iterations, r.setups
                );
            }
        }
    }
    Ok(())
}
