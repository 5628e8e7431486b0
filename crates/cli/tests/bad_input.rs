//! Bad input, as a user meets it: every case exits with status 2, names the argument, file or field and
//! the reason, prints nothing on stdout, never panics, and leaves no output behind.

use std::path::{Path, PathBuf};
use std::process::Command;

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("quadgait-cli-bad-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs quadgait with `args` and checks the failure; returns stderr.
fn refused(args: &[&str], expected: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_quadgait")).args(args).env("RUST_BACKTRACE", "1").output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{args:?}: exit {:?}, stderr {err}", out.status.code());
    assert!(out.stdout.is_empty(), "{args:?}: printed {:?}", String::from_utf8_lossy(&out.stdout));
    assert!(err.starts_with("error: "), "{args:?}: {err}");
    assert!(!err.contains("panicked") && !err.contains("stack backtrace") && !err.contains("RUST_BACKTRACE"), "{args:?}: {err}");
    for e in expected {
        assert!(err.contains(e), "{args:?}: '{e}' not in: {err}");
    }
    err
}

#[test]
fn bad_names_numbers_and_gait_parameters() {
    let cases: &[(&[&str], &[&str])] = &[
        (&["run", "--gait", "gallop"], &["--gait", "gallop", "walk, trot, bound, run, trot-run"]),
        (&["run", "--terrain", "lava"], &["--terrain", "unknown terrain 'lava'", "flat-slope"]),
        (&["run", "--terrain", "slope:90"], &["--terrain", "90°"]),
        (&["run", "--terrain", "flat-slope:lenght=3"], &["--terrain", "unknown parameter 'lenght'"]),
        (&["run", "--speed", "-1"], &["--speed", "-1 m/s is outside [0, 5]"]),
        (&["run", "--speed", "NaN"], &["--speed", "NaN"]),
        (&["run", "--speed", "99"], &["--speed", "99 m/s"]),
        (&["run", "--duration", "0"], &["--duration", "not a finite positive number"]),
        (&["run", "--duration", "-2"], &["--duration", "-2 s"]),
        (&["run", "--command-delay", "1.5"], &["--command-delay", "not a whole number of 0.001 s steps"]),
        (&["run", "--sensor-delay", "-1"], &["--sensor-delay", "-0.001 s"]),
        (&["run", "--actuators", "real"], &["--actuators", "expected ideal or go2"]),
        (&["transition", "--sequence", "trot,gallop"], &["--sequence", "gallop"]),
        (&["transition", "--ts", "0"], &["--ts", "0 s"]),
        (&["transition", "--hold", "-1"], &["--hold", "-1 s"]),
        (&["fsm", "--from", "trot", "--to", "canter"], &["--to", "canter"]),
        (&["schedule", "--gait", "trot", "--dt", "0"], &["--dt"]),
        (&["schedule", "--custom", "beta=1.2,phase=0.5/0/0/0.5,period=0.4"], &["--custom", "duty_factor 1.2 is outside (0, 1)"]),
        (&["schedule", "--custom", "beta=0,phase=0.5/0/0/0.5,period=0.4"], &["--custom", "duty_factor 0 is outside (0, 1)"]),
        (&["schedule", "--custom", "beta=0.5,phase=0.5/0/1/0.5,period=0.4"], &["--custom", "phase of leg RR is 1, outside [0, 1)"]),
        (&["schedule", "--custom", "beta=0.5,phase=0.5/-0.1/0/0.5,period=0.4"], &["--custom", "phase of leg FL"]),
        (&["schedule", "--custom", "beta=0.5,phase=0.5/0/0/0.5,period=0"], &["--custom", "period 0 s is not a finite positive number"]),
        (&["schedule", "--custom", "beta=0.5,phase=0.5/0/0,period=0.4"], &["--custom", "3 values given, 4 needed"]),
        (&["schedule", "--custom", "beta=0.5,period=0.4"], &["--custom", "missing phase"]),
        (&["gaits", "--periods", "trot=-0.3"], &["--periods", "trot", "period -0.3 s"]),
        (&["gaits", "--periods", "gallop=0.3"], &["--periods", "gallop"]),
        (&["stand", "--terrain", "moon"], &["--terrain", "moon"]),
        (&["stand", "--duration", "-1"], &["--duration"]),
        (&["push", "--impulse", "-1"], &["--impulse", "-1 N·s"]),
        (&["push", "--max", "0"], &["--max"]),
        (&["bench", "sim", "--steps", "0"], &["--steps"]),
        (&["bench", "loop", "--substeps", "0"], &["--substeps", "0 is outside 1..=100"]),
        (&["bench", "sim", "--pgs-iterations", "101"], &["--pgs-iterations", "101"]),
        (&["strategy", "--map", "/no/such/map.json"], &["--map", "/no/such/map.json"]),
    ];
    for (args, expected) in cases {
        refused(args, expected);
    }
}

#[test]
fn bad_urdf_files_name_the_file_and_the_element() {
    let dir = temp("urdf");
    let go2 = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/go2/go2.urdf")).unwrap();
    let edit = |from: &str, to: &str| {
        assert!(go2.contains(from), "test setup: '{from}' not in the URDF");
        go2.replacen(from, to, 1)
    };
    let cases: Vec<(&str, String, &str)> = vec![
        ("not-xml", "this is not <xml".into(), "not valid XML"),
        ("missing-link", edit(r#"<child link="FL_calf"/>"#, r#"<child link="FL_shin"/>"#), "child link 'FL_shin' does not exist"),
        ("missing-joint", edit(r#"<joint name="FR_calf_joint" type="revolute">"#, r#"<joint name="FR_calf_joint" type="fixed">"#), "leg FR has 2 actuated joints"),
        ("duplicate-link", edit(r#"<link name="FL_calf_rotor">"#, r#"<link name="FL_calf">"#), "duplicate link name 'FL_calf'"),
        ("duplicate-joint", edit(r#"<joint name="RR_calf_rotor_joint""#, r#"<joint name="RR_calf_joint""#), "duplicate joint name 'RR_calf_joint'"),
        ("negative-mass", edit(r#"<mass value="1.152"/>"#, r#"<mass value="-1.152"/>"#), "mass -1.152 is negative"),
        ("nan-mass", edit(r#"<mass value="0.678"/>"#, r#"<mass value="NaN"/>"#), "mass NaN"),
        ("inertia", edit(r#"ixx="0.02448""#, r#"ixx="-0.02448""#), "inertia is not positive definite"),
        ("mesh", edit("<collision>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <geometry><box size=\"0.3762 0.0935 0.114\"/></geometry>", "<collision>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <geometry><mesh filename=\"meshes/trunk.stl\"/></geometry>"), "collision mesh 'meshes/trunk.stl' is missing"),
        ("limit", edit(r#"lower="-2.7227" upper="-0.83776""#, r#"lower="-0.83776" upper="-2.7227""#), "limit lower -0.83776 is above upper -2.7227"),
    ];
    for (name, text, reason) in &cases {
        let path = dir.join(format!("{name}.urdf"));
        std::fs::write(&path, text).unwrap();
        let p = path.to_str().unwrap();
        refused(&["stand", "--urdf", p, "--duration", "0.1"], &[p, reason]);
    }
    refused(&["stand", "--urdf", "/no/such/robot.urdf"], &["/no/such/robot.urdf", "cannot read the file"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn unwritable_outputs_are_refused_before_any_work() {
    let dir = temp("outputs");
    let file = dir.join("a-file");
    std::fs::write(&file, "not a folder").unwrap();
    let under_file = |name: &str| file.join(name).to_str().unwrap().to_string();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec!["run".into(), "--record".into(), under_file("x.mcap")], "--record"),
        (vec!["transition".into(), "--plot".into(), under_file("x.png")], "--plot"),
        (vec!["transition".into(), "--record".into(), under_file("x.mcap")], "--record"),
        (vec!["matrix".into(), "--out".into(), under_file("m.md")], "--out"),
        (vec!["sweep".into(), "--quick".into(), "--out".into(), under_file("sweep")], "--out"),
        (vec!["reproduce".into(), "--quick".into(), "--out".into(), under_file("r")], "--out"),
        (vec!["strategy".into(), "--map".into(), "/no/map.json".into(), "--out".into(), under_file("s")], "--out"),
    ];
    for (args, argument) in &cases {
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        refused(&args, &[argument, "a-file"]);
    }
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "nothing was written");
    let _ = std::fs::remove_dir_all(&dir);
}

fn write(path: &Path, text: &str) {
    std::fs::create_dir_all(path.parent().unwrap()).unwrap();
    std::fs::write(path, text).unwrap();
}

#[test]
fn corrupted_or_foreign_results_and_configs_are_refused() {
    let dir = temp("results");
    let config = dir.join("sweep.toml");
    write(&config, "speeds = [1.0]\ngaits = [\"trot\"]\nterrains = [\"flat\"]\nrepetitions = 1\nduration = 0.5\n");
    // Foreign: another program's JSON lines; corrupted: a header, then garbage in the middle.
    write(&dir.join("foreign/results.jsonl"), "{\"format\":\"rosbag\",\"version\":3}\n");
    write(&dir.join("garbage/results.jsonl"), "\u{0}\u{1}binary\n");
    for name in ["foreign", "garbage"] {
        let sweep = dir.join(name);
        let results = sweep.join("results.jsonl");
        let r = results.to_str().unwrap();
        refused(&["sweep", "--config", config.to_str().unwrap(), "--out", sweep.to_str().unwrap(), "--resume"], &[r, "not a quadgait sweep results file"]);
        refused(&["map", "--sweep", sweep.to_str().unwrap(), "--out", dir.join("map.json").to_str().unwrap()], &[r]);
        assert!(!dir.join("map.json").exists());
    }
    // An incline map's first incline sweep must sweep uniform inclines (its speeds are the map's); it
    // draws no figures.
    let crossing = dir.join("crossing/results.jsonl");
    write(&crossing, "{\"format\":\"quadgait-sweep\",\"version\":1,\"config\":{\"speeds\":[2.2],\"gaits\":[\"trot\"],\"terrains\":[\"sections:7.2/0,40/-12\"],\"repetitions\":1,\"duration\":5.0,\"seed\":0}}\n");
    let map = dir.join("map-inclines.json");
    let (paper, crossings) = (dir.join("foreign"), dir.join("crossing"));
    refused(&["map", "--sweep", paper.to_str().unwrap(), "--inclines", crossings.to_str().unwrap(), "--out", map.to_str().unwrap()], &[crossing.to_str().unwrap(), "terrains", "is a crossing", "uniform inclines"]);
    refused(&["map", "--sweep", paper.to_str().unwrap(), "--inclines", crossings.to_str().unwrap(), "--plot", dir.to_str().unwrap(), "--out", map.to_str().unwrap()], &["--plot", "not an incline map"]);
    assert!(!map.exists());
    // A TOML field that does not exist is an error, not ignored; so are bad values, by field.
    for (text, expected) in [
        ("speeds = [1.0]\nrepetitons = 2\n", "unknown field `repetitons`"),
        ("speeds = [-1.0]\n", "speeds[0]"),
        ("speeds = [1.0]\ngaits = [\"canter\"]\n", "canter"),
        ("speeds = [1.0]\nterrains = [\"ice\"]\n", "terrains[0]"),
        ("speeds = [1.0]\nduration = 0.0\n", "duration"),
        ("speeds = [1.0]\nrepetitions = 0\n", "repetitions"),
        ("speeds = [1.0\n", "TOML parse error at line 1"),
    ] {
        let bad = dir.join("bad.toml");
        write(&bad, text);
        refused(&["sweep", "--config", bad.to_str().unwrap(), "--out", dir.join("never").to_str().unwrap()], &["bad.toml", expected]);
        assert!(!dir.join("never").exists(), "no output folder for a refused config");
    }
    // A course file: a bad value by its line and field; an unknown field; an unknown course name.
    for (text, expected) in [
        ("[[section]]\nlength = 4.0\nincline = 60.0\n", &["line 3", "section[0].incline: 60° is outside"][..]),
        ("[[section]]\nlength = 4.0\n\n[[speed]]\nfrom = 0.0\nspeed = 9.0\n", &["line 6", "speed[0].speed: 9 m/s is outside [0.3, 2.7]"][..]),
        ("[[section]]\nlenght = 4.0\n", &["line 2", "lenght"][..]),
    ] {
        let bad = dir.join("bad_course.toml");
        write(&bad, text);
        let out = dir.join("never");
        let mut want = vec!["--course", "bad_course.toml"];
        want.extend_from_slice(expected);
        refused(&["strategy", "--map", "/no/map.json", "--course", bad.to_str().unwrap(), "--out", out.to_str().unwrap()], &want);
        assert!(!out.exists());
    }
    refused(&["strategy", "--map", "/no/map.json", "--course", "moon"], &["--course", "'moon' is not a course", "speed-profile"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_robot_commands_refuse_bad_input_before_joining_a_network() {
    let d = temp("robot");
    let missing = d.join("missing.json");
    let cases: &[(&[&str], &[&str])] = &[
        (&["daemon", "--speed", "3.5"], &["forward", "3.5 m/s is outside [0, 2.7] m/s"]),
        (&["daemon", "--speed", "1", "--yaw-rate", "4"], &["yaw_rate", "4 rad/s is outside [-1, 1]"]),
        (&["daemon", "--loop-hz", "5"], &["--loop-hz", "5 Hz is outside [50, 2000]"]),
        (&["daemon", "--body-height", "0.4"], &["--body-height", "0.4 m is outside [0.25, 0.34] m (refused, not clamped)"]),
        (&["daemon", "--network", "nosuch0"], &["--network nosuch0", "no IPv4 address"]),
        (&["daemon", "--listen", "10.1.2.3:7447"], &["--listen 10.1.2.3:7447", "127.0.0.1 only"]),
        (&["daemon", "--record", "run.txt"], &["--record", ".mcap or .jsonl"]),
        (&["daemon", "--time-scale", "2"], &["--time-scale", "2 is not in (0, 1]"]),
        (&["daemon", "--lockstep", "--time-scale", "0.5"], &["--time-scale", "lock-step runs take the simulator's time"]),
        (&["daemon", "--sequence", "trot:soon"], &["--sequence", "'soon' in 'trot:soon' is not a time"]),
        (&["daemon", "--strategy", missing.to_str().unwrap()], &["--strategy", "missing.json"]),
        (&["daemon", "--strategy", missing.to_str().unwrap(), "--method", "adaptive c=0.5"], &["--strategy", "missing.json"]),
        (&["daemon", "--strategy", missing.to_str().unwrap(), "--method", "lookahead c=0.5"], &["--method lookahead c=0.5", "height scan"]),
        (&["daemon", "--strategy", missing.to_str().unwrap(), "--method", "wang"], &["--method Wang's method", "sweep's cells"]),
        (&["daemon", "--strategy", missing.to_str().unwrap(), "--method", "gallop"], &["--method", "'gallop' is not a method"]),
        (&["sim-serve", "--time-scale", "0"], &["--time-scale", "0 is not a positive number of simulated seconds per second"]),
        (&["drive", "--to", "10.0.0.1:7447", "--stop"], &["--to 10.0.0.1:7447", "127.0.0.1 only"]),
        (&["drive", "--walk", "--stop"], &["at most one"]),
    ];
    for (args, expected) in cases {
        refused(args, expected);
    }
    assert!(!Path::new("run.txt").exists());
}
