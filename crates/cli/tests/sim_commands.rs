//! `quadgait stand` and `quadgait bench sim` as a user runs them.

use std::process::{Command, Output};

fn quadgait(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadgait")).args(args).output().expect("run quadgait")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = quadgait(args);
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

#[test]
fn stand_json_reports_height_tilt_and_forces() {
    let v = json(&["stand", "--duration", "2", "--json"]);
    assert!((v["total_mass"].as_f64().unwrap() - 16.087).abs() < 1e-6);
    let h = v["base_height"].as_f64().unwrap();
    assert!((0.25..0.30).contains(&h), "base height {h}");
    assert!(v["tilt_deg"].as_f64().unwrap() < 1.0);
    assert_eq!(v["foot_forces"].as_array().unwrap().len(), 4);
    assert!((v["force_sum_over_weight"].as_f64().unwrap() - 1.0).abs() < 0.02);
    let slope = json(&["stand", "--terrain", "slope:12", "--duration", "2", "--json"]);
    let expected = 12f64.to_radians().cos();
    assert!((slope["force_sum_over_weight"].as_f64().unwrap() - expected).abs() < 0.02);
}

#[test]
fn stand_reports_bad_input_with_status_2() {
    let out = quadgait(&["stand", "--urdf", "/no/such/robot.urdf"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/robot.urdf"));
    let out = quadgait(&["stand", "--terrain", "slope:abc"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--terrain"));
    let out = quadgait(&["stand", "--duration", "-3"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--duration"));
}

#[test]
fn bench_sim_json_has_steps_per_second_and_dt() {
    let v = json(&["bench", "sim", "--steps", "300", "--repeats", "3", "--json"]);
    assert!(v["steps_per_s"].as_f64().unwrap() > 0.0);
    assert_eq!(v["dt"], 0.001);
    assert_eq!(v["repeats"], 3);
    assert_eq!((v["substeps"].as_u64(), v["pgs_iterations"].as_u64()), (Some(2), Some(3)), "the simulator's defaults");
    // The accuracy the default buys: the joints hold the feet to 0.1 mm, a stop hit at speed holds to 0.25 rad.
    let (drift, overshoot) = (v["foot_drift_mm"].as_f64().unwrap(), v["stop_overshoot_rad"].as_f64().unwrap());
    assert!(drift > 0.0 && drift < 0.1, "foot drift {drift} mm");
    assert!(overshoot > 0.0 && overshoot < 0.25, "stop overshoot {overshoot} rad");
    // One substep of one pass is cheaper and looser, and the report says so.
    let coarse = json(&["bench", "sim", "--steps", "300", "--repeats", "1", "--substeps", "1", "--pgs-iterations", "1", "--json"]);
    assert_eq!((coarse["substeps"].as_u64(), coarse["pgs_iterations"].as_u64()), (Some(1), Some(1)));
    assert!(coarse["foot_drift_mm"].as_f64().unwrap() > 2.0 * drift, "{coarse}");
    assert!(coarse["stop_overshoot_rad"].as_f64().unwrap() > overshoot, "{coarse}");
}

#[test]
fn bench_mpc_json_has_one_object_per_horizon() {
    let v = json(&["bench", "mpc", "--json"]);
    let rows = v.as_array().unwrap();
    let horizons: Vec<(u64, bool)> = rows.iter().map(|r| (r["horizon"].as_u64().unwrap(), r["fixed_structure"].as_bool().unwrap())).collect();
    assert_eq!(horizons, [(10, false), (16, false), (20, false), (10, true)]);
    for r in rows {
        for key in ["median_ms", "p95_ms", "p99_ms", "max_ms"] {
            assert!(r[key].as_f64().unwrap() > 0.0, "{key}");
        }
        assert!(r["median_ms"].as_f64() <= r["p99_ms"].as_f64());
        assert!(r["p99_ms"].as_f64() <= r["max_ms"].as_f64());
    }
}

#[test]
fn bench_loop_and_control_json_report_the_closed_loop() {
    let v = json(&["bench", "loop", "--json", "--repeats", "1", "--duration", "1"]);
    assert!(v["rtf"].as_f64().unwrap() > 1.0, "{v}");
    assert_eq!(v["dt"].as_f64(), Some(0.001));
    assert_eq!(v["success"].as_bool(), Some(true), "the benchmarked trot does not fall");
    assert!((v["mean_speed"].as_f64().unwrap() - 1.0).abs() < 0.1);
    let share = v["mpc_share"].as_f64().unwrap();
    assert!(share > 0.0 && share < 1.0, "the MPC takes part of the loop's time: {share}");
    assert!(v["mpc_solves_per_s"].as_f64().unwrap() >= 1.0 / 0.03, "an MPC solve every 30 ms or sooner");
    let c = json(&["bench", "control", "--json", "--ticks", "300"]);
    assert_eq!(c["ticks"].as_u64(), Some(300));
    assert!(c["mpc_ticks"].as_u64().unwrap() >= 5, "an MPC solve every 30 ticks or sooner");
    let (without, with) = (c["tick_excluding_mpc"]["median_us"].as_f64().unwrap(), c["tick_with_mpc"]["median_us"].as_f64().unwrap());
    assert!(without > 0.0 && without < with, "the MPC is the expensive part of a tick: {without} vs {with} µs");
    let bad = quadgait(&["bench", "loop", "--dt", "0"]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn bench_sweep_json_reports_the_throughput_of_the_quick_sweep() {
    let v = json(&["bench", "sweep", "--jobs", "2", "--json"]);
    assert_eq!((v["trials"].as_u64(), v["jobs"].as_u64()), (Some(24), Some(2)), "{v}");
    let (wall, per_minute) = (v["wall_time"].as_f64().unwrap(), v["trials_per_minute"].as_f64().unwrap());
    assert!(wall > 0.0 && (per_minute - 24.0 * 60.0 / wall).abs() < 1e-6 * per_minute, "{v}");
    assert!(v["failures"].as_u64().unwrap() <= 12, "most quick-sweep trials succeed: {v}");
}

#[test]
fn run_names_its_state_and_reports_estimation_errors_and_bench_times_the_estimator() {
    let est = json(&["run", "--duration", "1", "--json"]);
    assert_eq!(est["state"], "estimated");
    assert!(est["estimation"]["velocity_rmse"].as_f64().unwrap() < 0.08, "{}", est["estimation"]);
    let truth = json(&["run", "--duration", "1", "--state", "ground-truth", "--json"]);
    assert_eq!(truth["state"], "ground-truth");
    assert!(truth["estimation"].is_null());
    let edu = json(&["run", "--duration", "1", "--foot-forces", "--json"]);
    assert!(edu["success"].as_bool().unwrap());
    for (args, words) in [
        (&["run", "--noise"][..], ["--noise", "ground-truth"]),
        (&["run", "--state", "ground-truth", "--foot-forces"][..], ["--foot-forces", "estimated"]),
        (&["run", "--state", "oracle"][..], ["--state", "oracle"]),
    ] {
        let out = quadgait(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(words.iter().all(|w| err.contains(w)), "{args:?}: {err}");
    }
    let b = json(&["bench", "estimator", "--updates", "500", "--json"]);
    assert_eq!(b["updates"].as_u64(), Some(500));
    assert!(b["median_us"].as_f64().unwrap() <= b["p99_us"].as_f64().unwrap());
}
