//! `quadgait reproduce --quick` end to end, resumed, interrupted by signals and killed; `quadgait
//! strategy` input errors.

use std::path::Path;
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

#[path = "../../../tests/support/figure.rs"]
mod figure;

fn quadgait(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadgait")).args(args).output().expect("run quadgait")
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
    // The held-out evaluation seeds and courses are reproduce's alone.
    for (args, field) in [(&["strategy", "--map", "m.json", "--seed", "7340000"][..], "--seed"), (&["strategy", "--map", "m.json", "--seed", "7339990", "--runs", "30"][..], "--seed"), (&["strategy", "--map", "m.json", "--course", "random:7345003"][..], "--course")] {
        let out = quadgait(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(field) && err.contains("held-out evaluation seed"), "{args:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Complete lines of a JSON Lines file (a last line cut short is not counted), each checked to be JSON.
fn complete_lines(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let complete = text.rfind('\n').map_or("", |i| &text[..i]);
    let lines: Vec<String> = complete.lines().map(str::to_string).collect();
    for (i, l) in lines.iter().enumerate() {
        assert!(serde_json::from_str::<serde_json::Value>(l).is_ok(), "{}: line {} is not JSON", path.display(), i + 1);
    }
    lines
}

/// Starts `reproduce --quick` into `out` and waits until `file` holds at least `lines` complete lines.
fn start_and_wait(out: &Path, file: &Path, lines: usize) -> Child {
    let log = std::fs::File::create(out.with_extension("log")).unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(["reproduce", "--quick", "--jobs", "2", "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(log)
        .spawn()
        .unwrap();
    let deadline = Instant::now() + Duration::from_secs(300);
    while complete_lines(file).len() < lines {
        assert!(Instant::now() < deadline, "{} did not reach {lines} lines", file.display());
        std::thread::sleep(Duration::from_millis(20));
    }
    child
}

fn signal(child: &Child, sig: &str) {
    assert!(Command::new("kill").args([sig, &child.id().to_string()]).status().unwrap().success());
}

/// Waits for the child to exit (at most a minute: "promptly" means within the trials that are running).
fn exit_code(mut child: Child) -> Option<i32> {
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            return status.code();
        }
        assert!(Instant::now() < deadline, "quadgait did not stop after the signal");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Every JSON Lines file of finished trials and runs under `dir`, with its contents (each trial's line
/// holds the wall time it took: a trial run again differs there).
fn results_files(dir: &Path) -> Vec<(std::path::PathBuf, String)> {
    let mut found = Vec::new();
    let mut folders = vec![dir.to_path_buf()];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                folders.push(path);
            } else if path.extension().is_some_and(|e| e == "jsonl") {
                let text = std::fs::read_to_string(&path).unwrap();
                found.push((path, text));
            }
        }
    }
    found.sort();
    found
}

/// What a finished `reproduce --quick` in `out` must hold, on the held-out evaluation seeds; then a second
/// run that only rewrites the report, and the development variant on the same sweeps.
fn check_quick_reproduction(out: &Path) {
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    for needle in ["Fig. 5", "Fig. 6", "Fig. 7", "Table I", "paper CoT", "continuous-slope", "up-down", "holds", "95 % CI", "speed-profile", "Acceptance on every course"] {
        assert!(report.contains(needle), "report.md lacks '{needle}'");
    }
    for f in ["fig5a.png", "fig5b.png", "fig6.png", "fig7.png", "strategy/flat-slope.png", "strategy/friction-change.png"] {
        figure::assert_figure(&out.join(f));
    }
    for f in ["map.json", "map-inclines.json", "strategy/up-down.json", "strategy/speed-profile.json"] {
        let text = std::fs::read_to_string(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        serde_json::from_str::<serde_json::Value>(&text).unwrap_or_else(|e| panic!("{f}: {e}"));
    }
    // The sweeps: a header naming the format, then every line a finished trial with its CoT and STB.
    for f in ["sweep/results.jsonl", "sweep-inclines/results.jsonl"] {
        let text = std::fs::read_to_string(out.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"));
        let mut lines = text.lines().map(|l| serde_json::from_str::<serde_json::Value>(l).unwrap_or_else(|e| panic!("{f}: {e}: {l}")));
        assert_eq!(lines.next().map(|h| h["format"].clone()), Some(serde_json::json!("quadgait-sweep")), "{f}: its header");
        let trials: Vec<serde_json::Value> = lines.collect();
        assert!(trials.len() >= 10, "{f}: {} trials", trials.len());
        for t in &trials {
            assert!(t["cot"].as_f64().is_some_and(|c| c > 0.0) && t["stb"].as_f64().is_some_and(|s| s > 0.0), "{f}: {t}");
        }
    }
    // The default world, named in every file: the Go2's motors on estimated state, on Rapier.
    let findings: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("findings.json")).unwrap()).unwrap();
    assert_eq!(findings["world"], "rapier / go2 / mechanical / estimated");
    let strategy: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("strategy/up-down.json")).unwrap()).unwrap();
    assert_eq!(strategy["state"], "estimated");
    let map: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("map.json")).unwrap()).unwrap();
    assert_eq!(map["source"]["state"], "estimated");
    assert!(report.contains("on estimated state"), "report.md does not say its state");
    // Every course run is on held-out evaluation seeds, the held-out family among them.
    assert!(report.contains("held-out evaluation seeds") && report.contains("The held-out family of random courses") && report.contains("| held-out family (2 random courses) |"), "report.md lacks the held-out runs");
    for name in ["flat-slope", "up-down", "speed-profile", "friction-change", "random-7345000", "random-7345001"] {
        let runs: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join(format!("strategy/{name}.json"))).unwrap()).unwrap();
        let seeds: Vec<u64> = runs["runs"].as_array().unwrap().iter().map(|r| r["seed"].as_u64().unwrap()).collect();
        assert!(!seeds.is_empty() && seeds.iter().all(|s| (7_340_000..7_350_000).contains(s)), "{name}: run seeds {seeds:?}");
    }
    // `quadgait map --inclines` on the same sweeps builds the same incline map.
    let mut crossings: Vec<String> = std::fs::read_dir(out.join("sweep-crossings")).unwrap().map(|e| e.unwrap().path().display().to_string()).collect();
    crossings.sort();
    let inclines = std::iter::once(out.join("sweep-inclines").display().to_string()).chain(crossings).collect::<Vec<_>>().join(",");
    let rebuilt = out.join("rebuilt-map-inclines.json");
    let built = quadgait(&["map", "--sweep", out.join("sweep").to_str().unwrap(), "--inclines", &inclines, "--out", rebuilt.to_str().unwrap()]);
    assert!(built.status.success(), "{}", String::from_utf8_lossy(&built.stderr));
    assert!(String::from_utf8_lossy(&built.stdout).contains("+12.0° c = 0.5: "), "{}", String::from_utf8_lossy(&built.stdout));
    let read = |f: &str| -> serde_json::Value { serde_json::from_str(&std::fs::read_to_string(out.join(f)).unwrap()).unwrap() };
    let (theirs, ours) = (read("map-inclines.json"), read("rebuilt-map-inclines.json"));
    for key in ["inclines", "speeds", "coefficients", "rows"] {
        assert_eq!(theirs[key], ours[key], "map --inclines differs from reproduce's map in {key}");
    }
    assert_eq!(theirs["source"]["fallbacks"], ours["source"]["fallbacks"]);
    let csv = std::fs::read_to_string(out.join("strategy/flat-slope.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 10, "a header, Table I's eight methods, fixed bound and quadgait's strategy");
    // Everything is kept: the second run only rewrites the report, and runs no trial again.
    let results = results_files(out);
    assert!(results.len() >= 10, "{} results files", results.len());
    let second = quadgait(&["reproduce", "--quick", "--out", out.to_str().unwrap(), "--json"]);
    assert!(second.status.success());
    let v: serde_json::Value = serde_json::from_slice(&second.stdout).unwrap();
    assert!(v["findings"].as_u64().unwrap() >= 10);
    assert!(results_files(out) == results, "the resumed run changed finished results (ran trials again)");
    // On the development seeds (the same sweeps, resumed): the courses on run seeds from 0, no family.
    let development = quadgait(&["reproduce", "--quick", "--development", "--out", out.to_str().unwrap(), "--json"]);
    assert!(development.status.success(), "{}", String::from_utf8_lossy(&development.stderr));
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(report.contains("on the development seeds") && !report.contains("The held-out family of random courses") && report.contains("reproduce --quick --development"), "report.md of --development");
    let runs: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("strategy/flat-slope.json")).unwrap()).unwrap();
    let seeds: Vec<u64> = runs["runs"].as_array().unwrap().iter().map(|r| r["seed"].as_u64().unwrap()).collect();
    assert!(!seeds.is_empty() && seeds.iter().all(|s| *s < 3), "development run seeds {seeds:?}");
}

/// `reproduce --quick` interrupted three ways (SIGINT in the sweep, SIGTERM in the strategy's first course,
/// kill -9 in a later one), then run to its end: every finished trial and run kept, none redone; then
/// everything the finished reproduction must hold ([`check_quick_reproduction`]).
#[test]
fn reproduce_quick_survives_sigint_sigterm_and_kill_9_and_writes_every_figure_and_table() {
    let out = std::env::temp_dir().join(format!("quadgait-reproduce-signals-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let sweep = out.join("sweep/results.jsonl");
    let flat_slope = out.join("strategy/flat-slope.runs.jsonl");
    let up_down = out.join("strategy/up-down.runs.jsonl");

    // SIGINT during the sweep: exit 130, a valid results file with the finished trials.
    let child = start_and_wait(&out, &sweep, 1 + 3);
    signal(&child, "-INT");
    assert_eq!(exit_code(child), Some(130));
    let after_int = complete_lines(&sweep);
    assert!(after_int.len() >= 4 && std::fs::read_to_string(&sweep).unwrap().ends_with('\n'), "a clean stop leaves whole lines");
    assert!(!out.join("report.md").exists(), "no report for an unfinished reproduction");

    // SIGTERM during the strategy comparison: the same, for its runs.
    let child = start_and_wait(&out, &flat_slope, 1 + 5);
    signal(&child, "-TERM");
    assert_eq!(exit_code(child), Some(130));
    let sweep_done = complete_lines(&sweep);
    assert_eq!(sweep_done.len(), 1 + 24, "the sweep finished on the second run");
    assert_eq!(&sweep_done[..after_int.len()], &after_int[..], "the sweep resumed without redoing a trial");
    let after_term = complete_lines(&flat_slope);
    assert!(after_term.len() >= 6);

    // kill -9 in a later course: only the runs in flight are lost.
    let child = start_and_wait(&out, &up_down, 1 + 4);
    signal(&child, "-KILL");
    let _ = exit_code(child);
    let after_kill = complete_lines(&up_down);

    let last = quadgait(&["reproduce", "--quick", "--jobs", "2", "--out", out.to_str().unwrap(), "--json"]);
    assert!(last.status.success(), "{}", String::from_utf8_lossy(&last.stderr));
    for (file, kept) in [(&flat_slope, &after_term), (&up_down, &after_kill)] {
        let done = complete_lines(file);
        // Table I's eight methods, fixed bound and quadgait's strategy, three runs each.
        assert_eq!(done.len(), 1 + 10 * 3, "{}: every run once", file.display());
        assert_eq!(&done[..kept.len()], &kept[..], "{}: finished runs kept, not redone", file.display());
    }
    check_quick_reproduction(&out);
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_file(out.with_extension("log"));
}
