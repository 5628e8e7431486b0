//! `--engine` and `--friction` as a user meets them: a run, a sweep and a matrix on MuJoCo name their
//! engine and friction in what they write, a sweep does not resume on another engine, and a friction
//! out of range is refused. A build without the `mujoco` feature refuses the engine with the reason.

use std::path::PathBuf;
use std::process::{Command, Output};

#[path = "../../../tests/support/skip.rs"]
mod skip;

/// Whether this build has the MuJoCo engine; a test that needs it says it is skipped otherwise (a
/// failure on CI, whose suite builds every feature).
fn with_mujoco(test: &str) -> bool {
    if !cfg!(feature = "mujoco") {
        skip::skip(test, "built without the `mujoco` feature (scripts/mujoco cargo test --features mujoco)", skip::Cause::MissingDependency);
    }
    cfg!(feature = "mujoco")
}

fn quadgait(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadgait")).args(args).output().expect("run quadgait")
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("quadgait-cli-engine-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_slice(&o.stdout).unwrap()
}

#[test]
fn a_run_names_its_engine_and_friction_and_a_bad_friction_is_refused() {
    let o = quadgait(&["run", "--duration", "1", "--friction", "3"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--friction: 3 is outside [0, 2]"), "{}", String::from_utf8_lossy(&o.stderr));
    let rapier = json(&quadgait(&["run", "--duration", "1", "--json"]));
    assert_eq!((rapier["engine"].as_str(), rapier["friction"].as_f64()), (Some("rapier"), Some(0.8)));
    let o = quadgait(&["run", "--engine", "mujoco", "--duration", "1", "--json"]);
    if !cfg!(feature = "mujoco") {
        assert_eq!(o.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&o.stderr).contains("this build has no mujoco engine"), "{}", String::from_utf8_lossy(&o.stderr));
        return;
    }
    let mujoco = json(&o);
    assert_eq!((mujoco["engine"].as_str(), mujoco["friction"].as_f64(), mujoco["success"].as_bool()), (Some("mujoco"), Some(0.4), Some(true)), "{mujoco}");
    assert_eq!(mujoco["settings"]["engine"], "mujoco");
    assert_eq!(mujoco["settings"]["plant"]["dt"], 0.002);
    assert_ne!(mujoco["cot"], rapier["cot"]);
    let grippy = json(&quadgait(&["run", "--engine", "mujoco", "--friction", "0.8", "--duration", "1", "--json"]));
    assert_eq!(grippy["friction"].as_f64(), Some(0.8));
    assert_ne!(grippy["cot"], mujoco["cot"], "the friction reaches MuJoCo's contacts");
    // A transition on MuJoCo records it in its settings.
    let transition = json(&quadgait(&["transition", "--engine", "mujoco", "--sequence", "trot,walk", "--speed", "0.5", "--hold", "1", "--json"]));
    assert_eq!(transition["settings"]["engine"], "mujoco", "{transition}");
    // A recording's summary names the engine too.
    let dir = temp("record");
    let file = dir.join("run.mcap");
    let recorded = json(&quadgait(&["run", "--engine", "mujoco", "--duration", "1", "--record", file.to_str().unwrap(), "--json"]));
    assert_eq!(recorded["cot"], mujoco["cot"], "a recorded run is the same run");
    let bytes = std::fs::read(&file).unwrap();
    let summary = mcap::MessageStream::new(&bytes).unwrap().map(|m| m.unwrap()).find(|m| m.channel.topic == "/summary").expect("a /summary message");
    let summary: serde_json::Value = serde_json::from_slice(&summary.data).unwrap();
    assert_eq!((summary["engine"].as_str(), summary["settings"]["engine"].as_str()), (Some("mujoco"), Some("mujoco")));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_sweep_on_mujoco_records_its_engine_and_does_not_resume_on_another() {
    if !with_mujoco("a_sweep_on_mujoco_records_its_engine_and_does_not_resume_on_another") {
        return;
    }
    let dir = temp("sweep");
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let o = quadgait(&["sweep", "--quick", "--engine", "mujoco", "--friction", "0.8", "--jobs", "2", "--out", out, "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(dir.join("out/results.jsonl")).unwrap();
    let header: serde_json::Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
    assert_eq!(header["settings"]["engine"], "mujoco", "{header}");
    assert_eq!(header["settings"]["plant"]["friction"], 0.8, "{header}");
    assert_eq!(header["config"]["settings"]["engine"]["name"], "mujoco", "{header}");
    assert_eq!(text.lines().count(), 5, "the header and the quick sweep's 4 trials");
    let again = quadgait(&["sweep", "--quick", "--friction", "0.8", "--jobs", "2", "--out", out, "--resume"]);
    assert_eq!(again.status.code(), Some(2), "{}", String::from_utf8_lossy(&again.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_matrix_on_mujoco_says_so_above_its_tables() {
    if !with_mujoco("a_matrix_on_mujoco_says_so_above_its_tables") {
        return;
    }
    let dir = temp("matrix");
    let md = dir.join("m.md");
    let o = quadgait(&["matrix", "--engine", "mujoco", "--seeds", "1", "--duration", "0.5", "--jobs", "2", "--out", md.to_str().unwrap(), "--json"]);
    let cells = json(&o);
    let cells = cells.as_array().unwrap();
    assert_eq!(cells.len(), 65, "the required cells");
    assert!(cells.iter().all(|c| c["engine"] == "mujoco" && c["friction"] == 0.4));
    let text = std::fs::read_to_string(&md).unwrap();
    assert!(text.starts_with("Engine: **mujoco**, friction μ = 0.4."), "{}", &text[..200.min(text.len())]);
    let _ = std::fs::remove_dir_all(&dir);
}
