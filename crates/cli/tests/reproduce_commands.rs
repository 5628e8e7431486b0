//! `quadgait reproduce --quick` end to end, resumed; `quadgait strategy` input errors.

use std::process::{Command, Output};

fn quadgait(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadgait")).args(args).output().expect("run quadgait")
}

#[test]
fn reproduce_quick_writes_every_figure_and_table_and_a_second_run_resumes() {
    let out = std::env::temp_dir().join(format!("quadgait-reproduce-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let first = quadgait(&["reproduce", "--quick", "--out", out.to_str().unwrap(), "--json"]);
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for needle in ["Fig. 5", "Fig. 6", "Fig. 7", "Table I", "paper CoT", "continuous-slope", "up-down", "holds"] {
        assert!(report.contains(needle), "report.md lacks '{needle}'");
    }
    for f in ["fig5a.png", "fig5b.png", "fig6.png", "fig7.png", "map.json", "strategy/flat-slope.png", "strategy/flat-slope.csv", "strategy/up-down.json", "sweep/results.jsonl"] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let csv = std::fs::read_to_string(out.join("strategy/flat-slope.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 8, "a header and eight methods");
    // Everything is kept: the second run only rewrites the report.
    let t0 = std::time::Instant::now();
    let second = quadgait(&["reproduce", "--quick", "--out", out.to_str().unwrap(), "--json"]);
    assert!(second.status.success());
    let v: serde_json::Value = serde_json::from_slice(&second.stdout).unwrap();
    assert!(v["findings"].as_u64().unwrap() >= 10);
    assert!(t0.elapsed().as_secs_f64() < 10.0, "the resumed run redid work: {:?}", t0.elapsed());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn strategy_refuses_bad_input_with_status_2() {
    let out = quadgait(&["strategy", "--map", "/no/such/map.json"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/map.json"));
    let dir = std::env::temp_dir().join(format!("quadgait-strategy-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let map = dir.join("map.json");
    std::fs::write(&map, r#"{"speeds":[0.5],"entries":[{"terrain":"flat","c":0.5,"gaits":["gallop"]}]}"#).unwrap();
    let out = quadgait(&["strategy", "--map", map.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("gallop"));
    let out = quadgait(&["strategy", "--map", map.to_str().unwrap(), "--course", "flat"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--course"));
    let _ = std::fs::remove_dir_all(&dir);
}
