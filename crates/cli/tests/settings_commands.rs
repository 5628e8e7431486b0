//! `--config FILE`, the settings document, as a user meets it on the commands that run a robot or a
//! study: refused with file, line and field before any work; laid over the command's defaults; and
//! recorded in what the command writes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn quadgait(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadgait")).args(args).output().expect("run quadgait")
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("quadgait-cli-settings-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn a_bad_document_is_refused_by_every_command_with_its_file_line_and_field() {
    let dir = temp("bad");
    let typo = write(&dir, "typo.toml", "[controller]\nmu = 0.5\n\n[controller.swing]\napex_hieght = 0.1\n");
    let value = write(&dir, "value.toml", "[controller.mpc]\nhorizon = 40\n");
    let out = dir.join("out");
    let out = out.to_str().unwrap();
    let commands: &[&[&str]] = &[
        &["run", "--duration", "1"],
        &["transition", "--hold", "1"],
        &["push", "--impulse", "1"],
        &["matrix", "--seeds", "1", "--duration", "1"],
        &["strategy", "--map", "no-map.json", "--out", out],
        &["reproduce", "--quick", "--out", out],
        &["daemon", "--speed", "0.5"],
        &["sim-serve", "--lockstep"],
    ];
    for args in commands {
        for (file, expected) in [(&typo, vec![":5: [controller.swing]: unknown field `apex_hieght`", "expected one of"]), (&value, vec!["controller.mpc.horizon: 40 is outside 1..=32"])] {
            if args[0] == "sim-serve" && file == &value {
                continue; // the controller's section is not the simulator's: named as unused, not read
            }
            let mut full: Vec<&str> = args.to_vec();
            full.extend(["--config", file.as_str()]);
            let o = quadgait(&full);
            let err = String::from_utf8_lossy(&o.stderr);
            assert_eq!(o.status.code(), Some(2), "{full:?}: {err}");
            assert!(err.contains(&format!("--config {file}")), "{full:?}: {err}");
            for e in &expected {
                assert!(err.contains(e), "{full:?}: '{e}' not in {err}");
            }
            assert!(!err.contains("panicked"), "{full:?}: {err}");
        }
    }
    assert!(!Path::new(out).exists(), "nothing written before the settings were checked");
    // A sweep file's sections are checked with the grid.
    let sweep = write(&dir, "sweep.toml", "speeds = [0.5]\ngaits = [\"trot\"]\nterrains = [\"flat\"]\nrepetitions = 1\n\n[sensors]\nimu_rat = 250\n");
    let o = quadgait(&["sweep", "--config", &sweep, "--out", out]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("sweep.toml") && err.contains("line 7") && err.contains("imu_rat"), "{err}");
}

#[test]
fn a_document_reaches_the_robot_and_the_result_says_what_it_ran_with() {
    let dir = temp("run");
    let low = write(&dir, "low.toml", "[controller]\nbody_height = 0.30\n\n[runtime]\nwalk_after = 0.5\n");
    let run = |extra: &[&str]| {
        let mut args = vec!["run", "--speed", "0.8", "--duration", "1", "--json"];
        args.extend(extra);
        let o = quadgait(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap(), String::from_utf8_lossy(&o.stderr).to_string())
    };
    let (default, _) = run(&[]);
    let (lowered, note) = run(&["--config", &low]);
    assert_eq!(default["settings"]["controller"]["body_height"], 0.34);
    assert_eq!(lowered["settings"]["controller"]["body_height"], 0.30);
    assert_eq!(lowered["settings"]["controller"]["mu"], default["settings"]["controller"]["mu"], "the rest are the defaults");
    assert_ne!(lowered["energy"], default["energy"], "the lower body changed the run");
    assert!(note.contains("[runtime] not used by quadgait run"), "{note}");
    // The options given on the command line apply after the document.
    let delay = write(&dir, "delay.toml", "[plant.actuators]\ncommand_delay = 0.004\n");
    let (file_only, _) = run(&["--config", &delay]);
    let (flag_too, _) = run(&["--config", &delay, "--command-delay", "1"]);
    assert_eq!(file_only["settings"]["plant"]["actuators"]["command_delay"], 0.004);
    assert_eq!(flag_too["settings"]["plant"]["actuators"]["command_delay"], 0.001);
}

#[test]
fn a_sweep_records_its_settings_and_refuses_to_resume_under_others() {
    let dir = temp("sweep");
    let grid = "speeds = [0.5]\ngaits = [\"trot\"]\nterrains = [\"flat\"]\nrepetitions = 1\nduration = 0.5\n";
    let first = write(&dir, "a.toml", &format!("{grid}\n[controller]\nmu = 0.5\n"));
    let out = dir.join("out");
    let o = quadgait(&["sweep", "--config", &first, "--out", out.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("results.jsonl")).unwrap();
    let header: serde_json::Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
    assert_eq!(header["config"]["settings"]["controller"]["mu"], 0.5, "the document as written");
    assert_eq!(header["settings"]["controller"]["mu"], 0.5, "resolved");
    assert_eq!(header["settings"]["controller"]["f_max"], 220.0, "resolved: the defaults too");
    let second = write(&dir, "b.toml", &format!("{grid}\n[controller]\nmu = 0.55\n"));
    let o = quadgait(&["sweep", "--config", &second, "--out", out.to_str().unwrap(), "--resume"]);
    assert_eq!(o.status.code(), Some(2), "other settings: not the same sweep");
}
