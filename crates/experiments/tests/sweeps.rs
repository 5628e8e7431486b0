//! Sweeps: deterministic whatever the job count, resumable after an interruption to the same results,
//! and careful with files that are not theirs.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use quadgait_gait_core::{GaitId, GaitMap, TerrainClass};
use quadgait_experiments::sweep_maps::maps_of_sweep;
use quadgait_model::RobotModel;
use quadgait_experiments::sweep_maps::Energy;
use quadgait_experiments::sweep::{read_results, run_sweep, SweepConfig, SweepOptions, SweepRow, RESULTS_FILE};

fn tiny() -> SweepConfig {
    SweepConfig { speeds: vec![0.5, 1.1], gaits: vec![GaitId::Trot, GaitId::TrotRun], terrains: vec![quadgait_model::TerrainSpec::Flat], repetitions: 2, duration: 1.0, seed: 9, actuators: quadgait_harness::Actuators::Go2, state: quadgait_harness::StateSource::Estimated, settings: Default::default() }
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("quadgait-sweep-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Rows sorted by key, with the wall time (the one field that may differ) blanked.
fn comparable(mut rows: Vec<SweepRow>) -> Vec<SweepRow> {
    for r in &mut rows {
        r.wall_time = 0.0;
    }
    rows.sort_by_key(|a| (a.key.gait, a.key.speed_index, a.key.rep));
    rows
}

fn rows_of(d: &std::path::Path) -> Vec<SweepRow> {
    read_results(&d.join(RESULTS_FILE)).unwrap().rows
}

fn options(jobs: usize, resume: bool) -> SweepOptions {
    SweepOptions { jobs, resume, ..SweepOptions::default() }
}

#[test]
fn the_job_count_does_not_change_the_results() {
    let model = RobotModel::go2();
    let (a, b) = (dir("jobs1"), dir("jobs2"));
    let ra = run_sweep(&model, &tiny(), &a, &options(1, false)).unwrap();
    run_sweep(&model, &tiny(), &b, &options(2, false)).unwrap();
    assert_eq!(ra.total, 8);
    assert_eq!(ra.ran, 8);
    assert_eq!(comparable(rows_of(&a)), comparable(rows_of(&b)));
}

#[test]
fn an_interrupted_sweep_resumes_to_the_same_results() {
    let model = RobotModel::go2();
    let whole = dir("whole");
    run_sweep(&model, &tiny(), &whole, &options(2, false)).unwrap();

    // A real interruption: stop the sweep from another thread shortly after it starts.
    let cut = dir("cut");
    let stop = Arc::new(AtomicBool::new(false));
    let stopper = {
        let stop = stop.clone();
        std::thread::spawn(move || {
            std::thread::sleep(std::time::Duration::from_millis(400));
            stop.store(true, Ordering::SeqCst);
        })
    };
    let first = run_sweep(&model, &tiny(), &cut, &SweepOptions { jobs: 2, resume: false, progress: false, stop }).unwrap();
    stopper.join().unwrap();
    assert!(first.ran < 8, "the stop came too late to test anything: {} trials ran", first.ran);
    assert!(first.interrupted);
    assert_eq!(rows_of(&cut).len(), first.ran, "every finished trial is in the file");

    // Then a write cut short by a kill: half a line at the end.
    let path = cut.join(RESULTS_FILE);
    let mut text = std::fs::read_to_string(&path).unwrap();
    text.push_str(r#"{"gait":"trot","terrain":"fl"#);
    std::fs::write(&path, text).unwrap();

    let resumed = run_sweep(&model, &tiny(), &cut, &options(2, true)).unwrap();
    assert_eq!(resumed.already_done, first.ran);
    assert_eq!(resumed.ran, 8 - first.ran);
    assert!(!resumed.interrupted);
    assert_eq!(comparable(rows_of(&cut)), comparable(rows_of(&whole)));
}

#[test]
fn results_are_never_overwritten_and_foreign_files_are_refused() {
    let model = RobotModel::go2();
    let d = dir("guard");
    let quick = SweepConfig { repetitions: 1, speeds: vec![0.5], gaits: vec![GaitId::Trot], ..tiny() };
    run_sweep(&model, &quick, &d, &options(1, false)).unwrap();
    let e = run_sweep(&model, &quick, &d, &options(1, false)).unwrap_err().to_string();
    assert!(e.contains("already holds a sweep") && e.contains("resume it"), "{e}");
    let other = SweepConfig { seed: 1, ..quick.clone() };
    let e = run_sweep(&model, &other, &d, &options(1, true)).unwrap_err().to_string();
    assert!(e.contains("different configuration"), "{e}");
    // Nothing was lost.
    assert_eq!(rows_of(&d).len(), 1);

    let foreign = dir("foreign");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join(RESULTS_FILE), "gait,speed\ntrot,1.0\n").unwrap();
    let e = run_sweep(&model, &quick, &foreign, &options(1, true)).unwrap_err().to_string();
    assert!(e.contains("not a quadgait sweep results file"), "{e}");

    let corrupted = dir("corrupted");
    run_sweep(&model, &SweepConfig { speeds: vec![0.5, 1.1], ..quick.clone() }, &corrupted, &options(1, false)).unwrap();
    let path = corrupted.join(RESULTS_FILE);
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    lines[1] = "{ this is not json";
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    let e = read_results(&path).unwrap_err().to_string();
    assert!(e.contains("line 2 is corrupted"), "{e}");
}

#[test]
fn a_sweep_makes_a_map_gait_core_can_load() {
    let model = RobotModel::go2();
    let d = dir("map");
    run_sweep(&model, &SweepConfig { repetitions: 1, ..tiny() }, &d, &options(2, false)).unwrap();
    let (map, cells) = maps_of_sweep(&d, Energy::Mechanical).unwrap();
    assert_eq!(cells.len(), 4);
    // The electrical map's cells: the motors draw at least the positive work they deliver (per motor and
    // tick, τq̇ + I²R ≥ max(τq̇, 0)), so every electrical CoT is at least its mechanical one.
    let (_, electrical) = maps_of_sweep(&d, Energy::Electrical).unwrap();
    for (m, e) in cells.iter().zip(&electrical) {
        assert!(e.cot >= m.cot, "{} {} m/s: electrical CoT {} below mechanical {}", m.gait, m.speed, e.cot, m.cot);
    }
    let rows = read_results(&d.join(RESULTS_FILE)).unwrap();
    assert_eq!(rows.header.config.actuators, quadgait_harness::Actuators::Go2);
    // A results header written before the choice existed reads as the ideal world.
    let text = std::fs::read_to_string(d.join(RESULTS_FILE)).unwrap();
    let old = text.replacen(",\"actuators\":\"go2\"", "", 1);
    assert_ne!(old, text);
    std::fs::write(d.join(RESULTS_FILE), old).unwrap();
    assert_eq!(read_results(&d.join(RESULTS_FILE)).unwrap().header.config.actuators, quadgait_harness::Actuators::Ideal);
    assert_eq!(map.speeds(), &[0.5, 1.1]);
    let json = serde_json::to_string(&map).unwrap();
    let back: GaitMap = serde_json::from_str(&json).unwrap();
    for c in [0.1, 0.3, 0.5, 0.7, 0.9] {
        let row = back.row(TerrainClass::Flat, c).unwrap();
        assert!(row.iter().all(|g| [GaitId::Trot, GaitId::TrotRun].contains(g)));
    }
}
