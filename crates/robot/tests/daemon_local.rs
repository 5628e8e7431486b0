//! The daemon (real-time loop, hand-offs, MPC thread, runtime) against quadgait's own simulator over the
//! in-process link: it stands the Go2 up, trots and runs a gait-transition sequence without falling,
//! is bit-identical in lock-step, and goes into damping with a non-zero exit when LowState stops.

#[path = "support/local.rs"]
mod local;

use quadgait_gait_core::{GaitId, GaitSet, InclineMap, MapCell, SelectorConfig};
use quadgait_harness::Plant;
use quadgait_runtime::{AdaptiveMap, GaitPolicy};
use quadgait_sim_serve::{Pacing, ServeConfig};

/// Stand-up (2 s), settle (0.5 s) and balance (1 s) before walking starts.
const WALK_STARTS: f64 = 3.5;

#[test]
fn trots_at_1_m_s_for_20_s_and_is_bit_identical_in_lock_step() {
    let (daemon, served) = local::run(local::scripted(GaitId::Trot, 1.0, 20.0), ServeConfig::default());
    assert!(!daemon.fault, "{}", daemon.exit);
    assert_eq!(daemon.phase, "done");
    assert!(!served.fell, "{:?}", served.fall);
    let v = local::mean_speed(&served.log, WALK_STARTS + 3.0, WALK_STARTS + 20.0);
    eprintln!("trot 1.0 m/s: true mean speed {v:.3} m/s, {:.1} m; loop {:?}", served.distance_x, daemon.period);
    assert!((v - 1.0).abs() <= 0.1, "true mean speed {v:.3} m/s for a 1.0 m/s command");
    assert!((daemon.walk_time - 20.0).abs() < 0.01, "walked for {:.3} s", daemon.walk_time);
    // The estimate's distance against the truth (the stand-up and the stop move the base by centimetres).
    assert!((daemon.distance - served.distance_x).abs() < 0.05 * served.distance_x, "estimated {:.2} m, walked {:.2} m", daemon.distance, served.distance_x);
    assert_eq!(served.crc_rejected, 0);
    // The same run again: the same physics, bit for bit.
    let (_, again) = local::run(local::scripted(GaitId::Trot, 1.0, 20.0), ServeConfig::default());
    assert_eq!(again.log, served.log, "lock-step runs are bit-identical");
}

/// One robot: the daemon in lock-step against sim-serve, and beside it the same runtime driving the
/// same plant in process (a study's closed loop), with the same seed and script, send the motors the
/// same commands in every period, bit for bit.
#[test]
fn the_daemon_and_a_study_on_the_same_plant_command_the_motors_bit_for_bit() {
    let mut config = local::scripted(GaitId::Trot, 1.0, 6.0);
    config.runtime.sequence = vec![(0.0, GaitId::Trot), (3.0, GaitId::TrotRun)];
    let serve = ServeConfig::default();
    let (daemon, served, sent) = local::run_keeping_commands(config.clone(), serve.clone(), None);
    assert!(!daemon.fault, "{}", daemon.exit);
    assert!(!served.fell, "{:?}", served.fall);
    let gaits: Vec<&str> = daemon.gaits_walked.iter().map(|w| w.gait.as_str()).collect();
    assert_eq!(gaits, ["trot", "trot-run"], "a trot, then the trot-run");
    let period = config.runtime.period;
    assert!(sent.len() as f64 * period >= 10.0, "{} periods compared", sent.len());
    let study = local::study_beside(&config, &serve, None, &sent, &mut |_| {});
    assert!(study.state().finished(), "the study ends with the daemon, in {:?}", study.state().phase());
    eprintln!("{} periods ({:.1} s) bit-identical; gaits {gaits:?}", sent.len(), sent.len() as f64 * period);
}

/// An incline map as `reproduce` writes map-inclines.json: for c = 0.5 at 1.0 m/s, the trot-run on
/// level ground and the trot on ±12°.
fn incline_map_file(dir: &std::path::Path) -> std::path::PathBuf {
    let cell = |gait| MapCell::eligible(gait, GaitSet::EMPTY);
    let mut map = InclineMap::new(&[-12.0, 0.0, 12.0], &[0.5], &[1.0]).unwrap();
    map.insert(0.5, -12.0, &[cell(GaitId::Trot)]).unwrap();
    map.insert(0.5, 0.0, &[cell(GaitId::TrotRun)]).unwrap();
    map.insert(0.5, 12.0, &[cell(GaitId::Trot)]).unwrap();
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join("map-inclines.json");
    std::fs::write(&path, serde_json::to_string_pretty(&map).unwrap()).unwrap();
    path
}

/// quadgait's adaptive strategy on the robot: the daemon picks its gait from an incline-map file and
/// the estimated ground. On 4 m of level ground and then a 12° climb it walks the trot-run on the
/// level and the trot up the climb, switching once its estimate of the ground has risen; the study
/// of the same plant, seed and policy in process switches in the same period (its commands are the
/// daemon's, bit for bit).
#[test]
fn the_daemon_runs_the_adaptive_strategy_from_an_incline_map_and_switches_where_the_study_does() {
    let path = incline_map_file(&std::env::temp_dir().join(format!("quadgait-adaptive-{}", std::process::id())));
    let policy = || -> Box<dyn GaitPolicy> { Box::new(AdaptiveMap::load(&path, 0.5, SelectorConfig::default()).expect("the map file")) };
    let mut config = local::scripted(GaitId::Trot, 1.0, 9.0);
    config.runtime.start.gait = None;
    let serve = ServeConfig { terrain: "flat-slope:flat=4,length=8,deg=12".parse().unwrap(), ..ServeConfig::default() };
    let (daemon, served, sent) = local::run_keeping_commands(config.clone(), serve.clone(), Some(policy()));
    let walked: Vec<(&str, f64)> = daemon.gaits_walked.iter().map(|w| (w.gait.as_str(), w.from)).collect();
    assert!(!daemon.fault, "{}: {walked:?}", daemon.exit);
    assert!(!served.fell, "{:?}: {walked:?}", served.fall);
    assert_eq!(daemon.strategy_switches, 1, "trot-run on the level, trot up the climb: {walked:?}");
    assert_eq!(walked.iter().map(|w| w.0).collect::<Vec<_>>(), ["trot-run", "trot"], "{walked:?}");
    // The study beside it, and where its runtime's policy switched (the plant's truth).
    let mut switched_at: Option<f64> = None;
    let study = local::study_beside(&config, &serve, Some(policy()), &sent, &mut |s| {
        if switched_at.is_none() && s.state().strategy_switches() == 1 {
            switched_at = Some(s.plant().truth().base_position.x);
        }
    });
    assert_eq!(study.state().strategy_switches(), daemon.strategy_switches);
    let x = switched_at.expect("the study switched");
    eprintln!("adaptive c=0.5: gaits {walked:?}, the switch to trot at x = {x:.2} m (the climb from 4.00 m), {} periods bit-identical", sent.len());
    assert!((4.0..5.5).contains(&x), "switched at x = {x:.2} m: the climb starts at 4.00 m");
}

#[test]
fn runs_the_gait_transition_sequence_of_fig_5a() {
    let mut config = local::scripted(GaitId::Trot, 1.2, 16.0);
    config.runtime.sequence = vec![(0.0, GaitId::Trot), (4.0, GaitId::Walk), (8.0, GaitId::Trot), (12.0, GaitId::TrotRun)];
    let (daemon, served) = local::run(config, ServeConfig::default());
    let walked = || format!("after {:.2} s of walking, the gaits {:?}", daemon.walk_time, daemon.gaits_walked.iter().map(|w| (w.gait.as_str(), w.from)).collect::<Vec<_>>());
    assert!(!daemon.fault, "{}: {}", daemon.exit, walked());
    assert!(!served.fell, "{:?}: {}", served.fall, walked());
    // Each gait of the sequence in its order, from its switch time plus the transition (the switch waits
    // for the phase to line up, then blends over at most a gait cycle).
    let walked: Vec<(&str, f64)> = daemon.gaits_walked.iter().map(|w| (w.gait.as_str(), w.from)).collect();
    eprintln!("gaits walked: {walked:?}");
    let names: Vec<&str> = walked.iter().map(|w| w.0).collect();
    assert_eq!(names, ["trot", "walk", "trot", "trot-run"], "the sequence's gaits in its order");
    for ((_, from), at) in walked.iter().zip([0.0, 4.0, 8.0, 12.0]) {
        assert!(*from >= at && *from <= at + 1.0, "{walked:?}: a gait held from {from:.2} s for a switch at {at} s");
    }
}

#[test]
fn lost_low_state_means_damping_within_50_ms_and_a_fault_exit() {
    let mut config = local::scripted(GaitId::Trot, 0.5, 30.0);
    config.lockstep = false;
    let serve = ServeConfig { pacing: Pacing::WallClock { time_scale: 1.0 }, pause_at: Some(6.0), pause_for: 1.0, ..ServeConfig::default() };
    let (daemon, served) = local::run(config, serve);
    assert!(daemon.fault, "the daemon reports a fault");
    assert!(daemon.exit.starts_with("no LowState for"), "{}", daemon.exit);
    let ms = served.pause_to_damping_ms.expect("a damping command came during the pause");
    eprintln!("last LowState → damping command: {ms:.1} ms");
    // The timeout (50 ms), one loop period (2 ms) for the loop to see it, the way back, and slack for a
    // loaded 2-core machine (measured here: 51.9 ms).
    assert!(ms <= 50.0 + 15.0, "damping {ms:.1} ms after the last LowState");
    assert!(ms >= 50.0, "damping {ms:.1} ms after the last LowState: not before the timeout");
}

/// In lock-step a server that goes silent (here: it stops serving 6 s in) is a lost robot too: after
/// the lock-step wait (2 s of wall time) the daemon faults, damps for its hold and exits, without
/// waiting that long again for each period of the hold (250 periods: over 8 minutes).
#[test]
fn in_lock_step_a_silent_server_means_a_fault_exit_after_the_damping_hold() {
    let config = local::scripted(GaitId::Trot, 0.5, 30.0);
    let started = std::time::Instant::now();
    let (daemon, served) = local::run(config, ServeConfig { duration: Some(6.0), ..ServeConfig::default() });
    let took = started.elapsed().as_secs_f64();
    eprintln!("silent after {:.1} s of simulation: {} after {took:.1} s of wall time", served.log.last().map_or(0.0, |s| s.t), daemon.exit);
    assert!(daemon.fault, "the daemon reports a fault: {}", daemon.exit);
    assert!(daemon.exit.starts_with("no LowState for"), "{}", daemon.exit);
    assert!(took < 60.0, "the daemon took {took:.0} s to end after its server went silent");
}

/// A walk commanded from standing: it starts as a trot (the runtime's first second of walking) and
/// turns into the walk, and at 0.5 m/s the body is carried at the Go2's slow height (COM 0.31 m).
#[test]
fn walks_at_0_5_m_s_from_a_trot_start_with_the_body_carried_at_the_slow_height() {
    let (daemon, served) = local::run(local::scripted(GaitId::Walk, 0.5, 10.0), ServeConfig::default());
    assert!(!daemon.fault, "{}", daemon.exit);
    assert!(!served.fell, "{:?}", served.fall);
    let walked: Vec<(&str, f64)> = daemon.gaits_walked.iter().map(|w| (w.gait.as_str(), w.from)).collect();
    assert_eq!(walked.iter().map(|w| w.0).collect::<Vec<_>>(), ["trot", "walk"], "a trot first, then the walk: {walked:?}");
    assert!(walked[1].1 >= 1.0 && walked[1].1 <= 2.5, "the walk from {:.2} s: the trot holds the first second", walked[1].1);
    let v = local::mean_speed(&served.log, WALK_STARTS + 4.0, WALK_STARTS + 10.0);
    assert!((v - 0.5).abs() <= 0.05, "true mean speed {v:.3} m/s for a 0.5 m/s walk");
    let model = quadgait_control::ControllerModel::new(&quadgait_model::RobotModel::go2(), quadgait_control::ControllerConfig::default()).unwrap();
    let expected = quadgait_runtime::HeightBySpeed::GO2.at(0.5) - model.com_in_base.z;
    let height = local::mean_of(&served.log, WALK_STARTS + 4.0, WALK_STARTS + 10.0, |s| s.pos[2]);
    eprintln!("walk 0.5 m/s: true mean speed {v:.3} m/s, base {height:.3} m (expected {expected:.3} m)");
    assert!((height - expected).abs() <= 0.01, "base at {height:.3} m, the slow height puts it at {expected:.3} m");
}

/// Standing, the runtime holds the COM over the centre of the feet, so a trot's first stance on one
/// diagonal does not throw the body sideways: in quadgait's simulator the true sideways speed in the
/// first seconds of a 1.0 m/s trot stays under 0.15 m/s; held where the stand-up left it (the
/// controller's default), the same start reaches 0.2 m/s (docs/daemon.md, "The first step").
#[test]
fn a_trot_from_standing_starts_without_a_sideways_lurch() {
    let largest_sideways = |over_feet: bool| {
        let mut config = local::scripted(GaitId::Trot, 1.0, 3.0);
        config.runtime.controller.stand_over_feet = over_feet;
        let (daemon, served) = local::run(config, ServeConfig::default());
        assert!(!daemon.fault, "{}", daemon.exit);
        served.log.iter().filter(|s| s.t >= 3.0 && s.t <= 6.0).map(|s| s.vel[1].abs()).fold(0.0, f64::max)
    };
    let (centred, left) = (largest_sideways(true), largest_sideways(false));
    eprintln!("largest sideways speed in the trot's start: {centred:.3} m/s over the feet, {left:.3} m/s where the stand-up left it");
    assert!(centred < 0.15, "{centred:.3} m/s sideways with the COM over the feet");
    assert!(left > 0.15, "{left:.3} m/s sideways where the stand-up left it (the case the setting is for)");
}
