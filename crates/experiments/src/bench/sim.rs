//! Physics throughput of the joint-PD stand.

use std::time::Instant;

use quadgait_model::{RobotModel, Terrain};
use serde::Serialize;
use sim_rapier::{SimConfig, Simulator};

use super::median;
use crate::stand::{home_pose, pd_torques};

/// Physics throughput of the standing robot.
#[derive(Clone, Debug, Serialize)]
pub struct SimBench {
    /// Median physics steps per second over the repeats (one thread).
    pub steps_per_s: f64,
    /// Slowest and fastest repeat.
    pub min_steps_per_s: f64,
    /// See `min_steps_per_s`.
    pub max_steps_per_s: f64,
    /// Time step (s).
    pub dt: f64,
    /// Steps per repeat.
    pub steps: usize,
    /// Number of repeats.
    pub repeats: usize,
    /// Real-time factor at the median: simulated seconds per wall second.
    pub rtf: f64,
}

/// Times the joint-PD stand of `model` on flat ground: `repeats` runs of `steps` steps after a warm-up.
pub fn bench_sim(model: &RobotModel, config: SimConfig, steps: usize, repeats: usize) -> Result<SimBench, sim_rapier::SimError> {
    let mut sim = Simulator::new(model, &Terrain::flat(), config)?;
    let home = home_pose();
    sim.spawn_standing(&home, 0.0, 0.0)?;
    let mut run = |n: usize| -> Result<f64, sim_rapier::SimError> {
        let t0 = Instant::now();
        for _ in 0..n {
            let s = *sim.state();
            sim.step(&pd_torques(&home, &s.q, &s.qd))?;
        }
        Ok(n as f64 / t0.elapsed().as_secs_f64())
    };
    run(1000)?; // settle into the stand and warm the caches
    let mut rates = (0..repeats).map(|_| run(steps)).collect::<Result<Vec<_>, _>>()?;
    let steps_per_s = median(&mut rates);
    Ok(SimBench {
        steps_per_s,
        min_steps_per_s: rates[0],
        max_steps_per_s: rates[rates.len() - 1],
        dt: config.dt,
        steps,
        repeats,
        rtf: steps_per_s * config.dt,
    })
}
