//! `quadgait sweep` and `quadgait map` as a user runs them: bad input, real interruptions of a child
//! process (SIGINT, SIGTERM, SIGKILL) and resuming.

#[path = "../../../tests/support/figure.rs"]
mod figure;

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn quadgait(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadgait")).args(args).output().expect("run quadgait")
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("quadgait-cli-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A sweep of 12 short trials, written as TOML into `dir`.
fn small_config(dir: &Path) -> PathBuf {
    let path = dir.join("sweep.toml");
    std::fs::write(&path, "speeds = [0.5, 0.9, 1.3]\ngaits = [\"trot\", \"trot-run\"]\nterrains = [\"flat\"]\nrepetitions = 2\nduration = 1.0\nseed = 4\n").unwrap();
    path
}

fn finished_rows(results: &Path) -> usize {
    std::fs::read_to_string(results).map_or(0, |t| t.lines().count().saturating_sub(1))
}

/// Starts a sweep and waits until at least one trial is in its results file.
fn start_and_wait(config: &Path, out: &Path) -> Child {
    let child = Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(["sweep", "--config", config.to_str().unwrap(), "--out", out.to_str().unwrap(), "--jobs", "1"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let results = out.join("results.jsonl");
    let deadline = Instant::now() + Duration::from_secs(60);
    while finished_rows(&results) < 1 {
        assert!(Instant::now() < deadline, "no trial finished in 60 s");
        std::thread::sleep(Duration::from_millis(20));
    }
    child
}

fn signal(child: &Child, sig: &str) {
    let status = Command::new("kill").args([sig, &child.id().to_string()]).status().unwrap();
    assert!(status.success());
}

#[test]
fn sigint_and_sigterm_stop_a_sweep_with_its_trials_saved_and_resume_finishes_it() {
    for sig in ["-INT", "-TERM"] {
        let dir = temp(&format!("signal{sig}"));
        let config = small_config(&dir);
        let out = dir.join("out");
        let child = start_and_wait(&config, &out);
        signal(&child, sig);
        let started = Instant::now();
        let output = child.wait_with_output().unwrap();
        assert!(started.elapsed() < Duration::from_secs(10), "{sig}: the sweep did not stop promptly");
        assert_eq!(output.status.code(), Some(130), "{sig}: {}", String::from_utf8_lossy(&output.stderr));
        assert!(String::from_utf8_lossy(&output.stderr).contains("--resume"));
        let saved = finished_rows(&out.join("results.jsonl"));
        assert!((1..12).contains(&saved), "{sig}: {saved} trials saved");
        let resumed = quadgait(&["sweep", "--config", config.to_str().unwrap(), "--out", out.to_str().unwrap(), "--resume", "--json"]);
        assert!(resumed.status.success(), "{}", String::from_utf8_lossy(&resumed.stderr));
        let report: serde_json::Value = serde_json::from_slice(&resumed.stdout).unwrap();
        assert_eq!(report["already_done"], saved);
        assert_eq!(finished_rows(&out.join("results.jsonl")), 12);
    }
}

#[test]
fn after_kill_9_resume_loses_at_most_the_running_trials() {
    let dir = temp("kill9");
    let config = small_config(&dir);
    let out = dir.join("out");
    let child = start_and_wait(&config, &out);
    signal(&child, "-KILL");
    let _ = child.wait_with_output().unwrap();
    let saved = finished_rows(&out.join("results.jsonl"));
    let resumed = quadgait(&["sweep", "--config", config.to_str().unwrap(), "--out", out.to_str().unwrap(), "--resume", "--json"]);
    assert!(resumed.status.success(), "{}", String::from_utf8_lossy(&resumed.stderr));
    let report: serde_json::Value = serde_json::from_slice(&resumed.stdout).unwrap();
    assert!(report["already_done"].as_u64().unwrap() as usize >= saved.saturating_sub(1), "complete lines survive a kill");
    assert_eq!(finished_rows(&out.join("results.jsonl")), 12);
}

#[test]
fn bad_sweep_input_exits_2_naming_the_file_and_field() {
    let dir = temp("bad");
    let toml = dir.join("typo.toml");
    std::fs::write(&toml, "speeds = [0.5]\nrepetitons = 2\n").unwrap();
    let out = quadgait(&["sweep", "--config", toml.to_str().unwrap(), "--out", dir.join("o").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("typo.toml") && err.contains("repetitons"), "{err}");
    let out = quadgait(&["sweep", "--quick", "--out", "/proc/quadgait-cannot-write-here"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--out"));
    let out = quadgait(&["map", "--sweep", dir.to_str().unwrap(), "--out", dir.join("m.json").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("results.jsonl"));
}

#[test]
fn a_quick_sweep_makes_a_map_and_its_figures() {
    let dir = temp("quick");
    let out = dir.join("sweep");
    let s = quadgait(&["sweep", "--quick", "--out", out.to_str().unwrap()]);
    assert!(s.status.success(), "{}", String::from_utf8_lossy(&s.stderr));
    let map = dir.join("map.json");
    let figs = dir.join("figs");
    let m = quadgait(&["map", "--sweep", out.to_str().unwrap(), "--out", map.to_str().unwrap(), "--plot", figs.to_str().unwrap()]);
    assert!(m.status.success(), "{}", String::from_utf8_lossy(&m.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&map).unwrap()).unwrap();
    assert_eq!(v["speeds"], serde_json::json!([0.5, 1.5]));
    assert_eq!(v["entries"].as_array().unwrap().len(), 5, "one row per c on flat");
    for f in ["fig6.png", "fig6.svg", "fig7.png", "fig7.svg"] {
        figure::assert_figure(&figs.join(f));
    }
}

#[test]
fn the_figure_check_refuses_a_blank_or_small_image_and_an_svg_with_nothing_drawn() {
    let dir = temp("figure-check");
    std::fs::create_dir_all(&dir).unwrap();
    let blank = dir.join("blank.png");
    image::RgbImage::from_pixel(800, 600, image::Rgb([255, 255, 255])).save(&blank).unwrap();
    let small = dir.join("small.png");
    image::RgbImage::from_fn(100, 80, |x, y| image::Rgb([(x * 2) as u8, (y * 3) as u8, 7])).save(&small).unwrap();
    let empty = dir.join("empty.svg");
    std::fs::write(&empty, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"800\" height=\"600\"><rect width=\"800\" height=\"600\" fill=\"white\"/></svg>").unwrap();
    for path in [&blank, &small, &empty] {
        assert!(std::panic::catch_unwind(|| figure::assert_figure(path)).is_err(), "{} passed the figure check", path.display());
    }
    let _ = std::fs::remove_dir_all(&dir);
}
