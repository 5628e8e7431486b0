//! The introspection subcommands as a user calls them: output formats and exit statuses.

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
fn gaits_json_lists_the_five_gaits_with_their_parameters() {
    let v = json(&["gaits", "--json"]);
    let rows = v.as_array().unwrap();
    assert_eq!(rows.len(), 5);
    let names: Vec<&str> = rows.iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["walk", "trot", "bound", "run", "trot-run"]);
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(r["id"], i);
        assert_eq!(r["phase"].as_array().unwrap().len(), 4);
        assert!(r["period"].as_f64().unwrap() > 0.0);
        assert!(r["duty_factor"].as_f64().is_some());
    }
    assert_eq!(rows[0]["phase"], serde_json::json!([0.75, 0.0, 0.25, 0.5]));
    assert_eq!(rows[4]["duty_factor"], 0.3);
}

#[test]
fn fsm_prints_the_action_sequence() {
    assert_eq!(json(&["fsm", "--from", "trot-run", "--to", "run", "--json"]), serde_json::json!({"actions": [[4, 1], [1, 2], [2, 3]]}));
    let out = quadgait(&["fsm", "--from", "trot-run", "--to", "run"]);
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), r#"["trot-run→trot","trot→bound","bound→run"]"#);
    assert_eq!(json(&["fsm", "--from", "walk", "--to", "walk", "--json"]), serde_json::json!({"actions": []}));
}

#[test]
fn an_unknown_gait_exits_2_with_one_line_listing_the_valid_names() {
    for args in [&["fsm", "--from", "gallop", "--to", "run"][..], &["schedule", "--gait", "pronk"][..]] {
        let out = quadgait(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
        assert!(err.contains("walk, trot, bound, run, trot-run"), "{err}");
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn schedule_json_gives_the_contact_matrix_through_a_transition() {
    let v = json(&["schedule", "--gait", "trot", "--duration", "1.0", "--dt", "0.05", "--to", "bound", "--at", "0.4", "--json"]);
    assert_eq!(v["legs"], serde_json::json!(["FR", "FL", "RR", "RL"]));
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 21);
    // Trot pairs the diagonals at the start.
    assert_eq!(rows[0]["stance"][0], rows[0]["stance"][3]);
    assert_eq!(rows[0]["stance"][1], rows[0]["stance"][2]);
    assert!(rows.iter().any(|r| r["action"] == serde_json::json!([1, 2])));
    let text = quadgait(&["schedule", "--gait", "trot", "--duration", "0.2", "--dt", "0.05"]);
    assert!(text.status.success());
    assert_eq!(String::from_utf8_lossy(&text.stdout).lines().count(), 2 + 5);
}

#[test]
fn bad_numbers_exit_2_naming_the_argument() {
    let out = quadgait(&["schedule", "--gait", "trot", "--duration", "-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--duration"));
    let out = quadgait(&["schedule", "--gait", "trot", "--dt", "nan"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--dt"));
}

#[test]
fn a_reader_that_stops_early_ends_the_output_quietly() {
    use std::io::Read;
    // `quadgait schedule … | head -c 100`: 3.9 MB of rows, the reader gone after 100 bytes.
    let mut child = Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(["schedule", "--gait", "trot", "--duration", "100", "--dt", "0.001"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("run quadgait");
    let mut head = [0u8; 100];
    child.stdout.take().expect("piped").read_exact(&mut head).expect("the first rows");
    let out = child.wait_with_output().expect("quadgait ends");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(stderr.is_empty(), "nothing to say about a closed pipe: {stderr}");
    assert_eq!(out.status.code(), Some(141), "the status of a command a closed pipe ended");
}
