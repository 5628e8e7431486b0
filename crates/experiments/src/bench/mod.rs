//! Benchmarks behind `quadgait bench`: medians over repeated timed runs on one thread (the sweep
//! benchmark excepted), each as a serialisable report.

mod control;
mod solver;
mod sim;
mod sweep;

pub use control::{bench_control, bench_loop, ControlBench, LoopBench, TimeStats};
pub use solver::{bench_mpc, MpcBench};
pub use sim::{bench_sim, SimBench};
pub use sweep::{bench_sweep, SweepBench};

/// The median of `values` (which it sorts).
pub fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 { values[n / 2] } else { 0.5 * (values[n / 2 - 1] + values[n / 2]) }
}

/// The `q`-quantile (0..1) of sorted `values`, by nearest rank.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}
