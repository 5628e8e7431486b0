//! Criterion benchmarks of the Go2 loop: one physics step of the joint-PD stand, and one closed-loop
//! tick (controller with its MPC solves as they fall, physics step, metrics) of a 1 m/s trot.
//! `cargo bench -p quadgait-bench`; the MPC alone: `cargo bench -p quadgait-mpc`; the split of a tick into its
//! stages: `quadgait bench control`.

use criterion::{criterion_group, criterion_main, Criterion};
use quadgait_gait_core::GaitId;
use quadgait_model::{home_pose, RobotModel, Terrain, TerrainSpec};
use quadgait_sim_rapier::{SimConfig, Simulator};
use quadgait_harness::pd_torques;
use quadgait_harness::{TrialConfig, TrialRun};

/// A trot at 1 m/s, 3 s in (stand, ramp and settling done), with a long horizon left to run.
fn trotting(model: &RobotModel) -> TrialRun {
    let mut config = TrialConfig::new(GaitId::Trot, 1.0, TerrainSpec::Flat);
    config.duration = 1000.0;
    let mut run = TrialRun::new(model, config).unwrap();
    while run.sim().state().time < 3.0 {
        assert!(run.step().unwrap());
    }
    run
}

fn stages(c: &mut Criterion) {
    let model = RobotModel::go2();
    let mut group = c.benchmark_group("go2");

    let mut sim = Simulator::new(&model, &Terrain::flat(), SimConfig::default()).unwrap();
    let home = home_pose();
    sim.spawn_standing(&home, 0.0, 0.0).unwrap();
    group.bench_function("sim_step_standing", |b| {
        b.iter(|| {
            let s = *sim.state();
            sim.step(&pd_torques(&home, &s.q, &s.qd)).unwrap();
        })
    });

    // The flat terrain ends 200 m out: a fresh trot (set up untimed) replaces one that has gone 150 s.
    let mut run = trotting(&model);
    group.bench_function("closed_loop_tick_trotting", |b| {
        b.iter_custom(|ticks| {
            let mut timed = std::time::Duration::ZERO;
            let mut left = ticks;
            while left > 0 {
                if run.sim().state().time > 150.0 {
                    run = trotting(&model);
                }
                let batch = left.min(10_000);
                let started = std::time::Instant::now();
                for _ in 0..batch {
                    assert!(run.step().unwrap(), "the benchmarked trot fell: {:?}", run.fall());
                }
                timed += started.elapsed();
                left -= batch;
            }
            timed
        })
    });

    group.finish();
}

criterion_group!(benches, stages);
criterion_main!(benches);
