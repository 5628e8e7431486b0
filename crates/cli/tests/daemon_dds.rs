//! `quadgait daemon` over DDS (RustDDS), each test inside a private network namespace of its own
//! (`unshare -n`, loopback with multicast; no packet reaches the machine's interfaces).
//!
//! Against `quadgait sim-serve`: a lock-step trot at 1 m/s for 10 s (no fall, the distance, two runs
//! bit-identical); LowState loss → damping and a non-zero exit (wall clock); commands from `quadgait
//! drive` walk and stop the daemon, out-of-range ones are refused, and its `--record` MCAP holds
//! every channel at its rate.
//!
//! Against Unitree's own simulator, unitree_mujoco (`headless.py`, MuJoCo), in lock-step, so that the
//! machine's timing is out of the verdict: stand up and lie down on SIGINT; trot 0.5 and 1.0 m/s and
//! walk 0.5 m/s for 20 s, each with no fall, no fault, the true mean speed within 10 % of the command
//! and the estimated distance within 10 % of the true one. One real-time run (stand, trot 0.5 m/s,
//! the simulator and the daemon on a core each) checks the loop itself: LowCmds delivered, period and
//! jitter percentiles. It is skipped, with the measurement, where `quadgait bench wake` finds that the
//! machine does not wake a thread on time, `bench mpc` that its cores are slow, or a short run that
//! the simulator's readings reach the loop late; never passed.
//!
//! Where `unshare -n`, Unitree's SDK or the Python with mujoco and cyclonedds are absent, a test is
//! skipped (a failure under `CI=true`: `.ci/run` installs them; `tests/support/skip.rs`).
//!
//! To see the unitree_mujoco tests fail on a broken daemon: `QUADGAIT_TEST_DAEMON_ARGS` adds daemon
//! arguments to their runs (e.g. `--foot-force-trust 1000,2000`: unitree_mujoco reports no foot
//! forces, so no contact is trusted; `--body-height 0.25`), and `QUADGAIT_TEST_SPEED_FACTOR` scales
//! the speed the daemon is told (the test still judges the speed it means).

use std::path::{Path, PathBuf};
use std::process::Command;

#[path = "../../../tests/support/skip.rs"]
mod skip;
use skip::{Cause, skip};

const QUADGAIT: &str = env!("CARGO_BIN_EXE_quadgait");

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn private_network(test: &str) -> bool {
    let ok = Command::new("unshare").args(["-n", "true"]).output().map(|o| o.status.success()).unwrap_or(false);
    if !ok {
        skip(test, "`unshare -n` is not permitted here (DDS runs only inside a private network namespace)", Cause::MissingDependency);
    }
    ok
}

/// The LowState timeout of the runs that test something else than its loss (ms): RustDDS on a loaded
/// 2-core machine pauses the stream for 50–70 ms now and then (docs/daemon.md), which the default
/// 50 ms would take for a lost robot.
const TIMEOUT: u32 = 200;

/// The LowState timeout of the loss test (ms): above the stream's pauses on a loaded machine.
const LOSS_TIMEOUT: u32 = 150;

/// The tests here run one at a time: each is a simulation (or two) beside the daemon on a 2-core machine.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// Runs `script` (bash) in a new network namespace with multicast on its loopback; its output.
fn in_namespace(script: &str, dir: &Path) -> std::process::Output {
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let full = format!("set -u\nip link set lo up\nip link set lo multicast on\nip route add 224.0.0.0/4 dev lo\nQ={QUADGAIT}\ncd {}\n{script}", dir.display());
    let path = dir.join("run.sh");
    std::fs::write(&path, full).unwrap();
    // headless.py in lock-step, on a core of its own, takes about 9 ms of wall time a step with the
    // daemon waiting for two copies of each reading (docs/daemon.md): a 20 s walk takes about 2 minutes.
    Command::new("timeout").args(["1500", "unshare", "-n", "bash"]).arg(&path).output().expect("unshare runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("quadgait-dds-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn json(path: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).or_else(|_| serde_json::from_str(text.lines().last().unwrap_or(""))).unwrap_or_else(|e| panic!("{}: {e}: {text}", path.display()))
}

fn show(out: &std::process::Output, dir: &Path) -> String {
    let mut s = format!("status {:?}\n{}\n{}", out.status, String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    for f in ["daemon.err", "serve.err", "headless.err"] {
        if let Ok(t) = std::fs::read_to_string(dir.join(f)) {
            s += &format!("\n--- {f}\n{}", t.lines().rev().take(8).collect::<Vec<_>>().join("\n"));
        }
    }
    s
}

/// `actual` within `share` of `expected` (both positive), else why not.
fn within(what: &str, actual: f64, expected: f64, share: f64) -> Result<(), String> {
    if (actual - expected).abs() <= share * expected.abs() {
        Ok(())
    } else {
        Err(format!("{what} {actual:.3}, expected {expected:.3} within {:.0} %", 100.0 * share))
    }
}

#[test]
fn trots_at_1_m_s_against_sim_serve_bit_identically_in_lock_step() {
    if !private_network("trots_at_1_m_s_against_sim_serve_bit_identically_in_lock_step") {
        return;
    }
    let dir = scratch("lockstep");
    let run = |n: u32| {
        let script = format!(
            "$Q sim-serve --lockstep --log state{n}.jsonl > serve{n}.json 2> serve.err &\nSP=$!\n\
             $Q daemon --lockstep --speed 1.0 --gait trot --duration 10 --state-timeout {TIMEOUT} > daemon{n}.json 2> daemon.err; echo \"daemon $?\" > daemon{n}.code\n\
             kill -INT $SP; wait $SP"
        );
        let out = in_namespace(&script, &dir);
        let code = std::fs::read_to_string(dir.join(format!("daemon{n}.code"))).unwrap_or_default();
        assert_eq!(code.trim(), "daemon 0", "{}", show(&out, &dir));
        (json(&dir.join(format!("daemon{n}.json"))), json(&dir.join(format!("serve{n}.json"))), std::fs::read_to_string(dir.join(format!("state{n}.jsonl"))).unwrap())
    };
    let (daemon, served, log) = run(1);
    assert_eq!(daemon["phase"], "done");
    assert_eq!(daemon["fault"], false);
    assert_eq!(served["fell"], false, "{served}");
    assert_eq!(served["crc_rejected"], 0);
    let distance = served["distance_x"].as_f64().unwrap();
    within("walked (m) in 10 s at 1 m/s", distance, 10.0, 0.1).unwrap();
    within("estimated distance (m)", daemon["distance"].as_f64().unwrap(), distance, 0.1).unwrap();
    let (_, _, again) = run(2);
    assert!(log == again, "two lock-step runs over DDS give the same true states, bit for bit");
    let _ = std::fs::remove_dir_all(&dir);
}
#[test]
fn one_settings_document_serves_the_daemon_and_its_simulator() {
    if !private_network("one_settings_document_serves_the_daemon_and_its_simulator") {
        return;
    }
    let dir = scratch("settings");
    std::fs::write(dir.join("go2.toml"), "[runtime]\nmax_tilt_deg = 40.0\n\n[controller]\nmu = 0.55\n\n[plant]\nfriction = 0.7\n\n[sensors]\nimu_rate = 500.0\n").unwrap();
    let script = format!(
        "$Q sim-serve --lockstep --config go2.toml > serve.json 2> serve.err &\nSP=$!\n\
         $Q daemon --lockstep --speed 0.5 --gait trot --duration 2 --state-timeout {TIMEOUT} --config go2.toml --summary summary.json > daemon.json 2> daemon.err; echo \"daemon $?\" > daemon.code\n\
         kill -INT $SP; wait $SP"
    );
    let out = in_namespace(&script, &dir);
    let code = std::fs::read_to_string(dir.join("daemon.code")).unwrap_or_default();
    assert_eq!(code.trim(), "daemon 0", "{}", show(&out, &dir));
    let summary = json(&dir.join("summary.json"));
    let settings = &summary["settings"];
    assert_eq!(settings["runtime"]["max_tilt_deg"], 40.0, "{settings}");
    assert_eq!(settings["controller"]["mu"], 0.55);
    assert_eq!(settings["controller"]["stand_over_feet"], true, "the daemon's own defaults under the document");
    let daemon_err = std::fs::read_to_string(dir.join("daemon.err")).unwrap();
    assert!(daemon_err.contains("[plant], [sensors] not used by quadgait daemon"), "{daemon_err}");
    let serve_err = std::fs::read_to_string(dir.join("serve.err")).unwrap();
    assert!(serve_err.contains("[runtime], [controller] not used by quadgait sim-serve"), "{serve_err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn lost_low_state_over_dds_means_damping_and_a_fault_exit() {
    if !private_network("lost_low_state_over_dds_means_damping_and_a_fault_exit") {
        return;
    }
    let dir = scratch("loss");
    // A core each, and a timeout above the 50–70 ms pauses a loaded 2-core VM puts in the stream now
    // and then: a fault before the pause would be the machine's, not the one this test makes.
    let script = format!(
        "{pin}\n$SIM_PIN $Q sim-serve --duration 12 --pause-at 7 --pause-for 2 > serve.json 2> serve.err &\nSP=$!\nsleep 0.5\n\
         $DAEMON_PIN $Q daemon --speed 0.5 --gait trot --state-timeout {LOSS_TIMEOUT} > daemon.json 2> daemon.err; echo \"daemon $?\" > daemon.code\nwait $SP",
        pin = pin_cores(Path::new("python3"))
    );
    let out = in_namespace(&script, &dir);
    let code = std::fs::read_to_string(dir.join("daemon.code")).unwrap_or_default();
    assert_eq!(code.trim(), "daemon 1", "a fault is a non-zero exit: {}", show(&out, &dir));
    let daemon = json(&dir.join("daemon.json"));
    assert_eq!(daemon["fault"], true);
    assert!(daemon["exit"].as_str().unwrap().starts_with("no LowState for"), "{daemon}");
    let served = json(&dir.join("serve.json"));
    let ms = served["pause_to_damping_ms"]
        .as_f64()
        .unwrap_or_else(|| panic!("no damping command while LowState was paused (the daemon faulted before the pause?): daemon {daemon}, simulator {served}"));
    eprintln!("over DDS: last LowState → damping command {ms:.1} ms");
    // The timeout, a loop period, DDS both ways, and slack for a loaded 2-core machine.
    let timeout = f64::from(LOSS_TIMEOUT);
    assert!((timeout..=timeout + 25.0).contains(&ms), "damping {ms:.1} ms after the last LowState ({LOSS_TIMEOUT} ms timeout)");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The robot's channels of a daemon's MCAP recording at 100 Hz, and `/loop` every period.
const RECORDED_CHANNELS: [(&str, f64); 7] = [("/tf", 100.0), ("/joint_states", 100.0), ("/base", 100.0), ("/estimate", 100.0), ("/gait", 100.0), ("/mpc", 100.0), ("/loop", 500.0)];

/// Reads a daemon's MCAP recording back: every channel of [`RECORDED_CHANNELS`] with about the messages
/// its rate gives over the recording's span (5 %), and `/joint_states` decoding to the Go2's twelve
/// joints and their positions; the `/loop` count and the `/settings` message.
fn check_daemon_recording(path: &Path) -> (u64, serde_json::Value) {
    use std::collections::BTreeMap;
    let bytes = std::fs::read(path).unwrap();
    assert!(mcap::Summary::read(&bytes).unwrap().is_some(), "{}: no summary section", path.display());
    let mut per_topic: BTreeMap<String, (u64, u64, u64)> = BTreeMap::new();
    let mut joints = None;
    let mut settings = None;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let e = per_topic.entry(m.channel.topic.clone()).or_insert((0, u64::MAX, 0));
        e.0 += 1;
        e.1 = e.1.min(m.log_time);
        e.2 = e.2.max(m.log_time);
        if m.channel.topic == "/joint_states" && joints.is_none() {
            joints = Some(serde_json::from_slice::<serde_json::Value>(&m.data).unwrap());
        }
        if m.channel.topic == "/settings" {
            assert!(settings.is_none(), "{}: /settings more than once", path.display());
            settings = Some(serde_json::from_slice::<serde_json::Value>(&m.data).unwrap());
        }
    }
    for (topic, rate) in RECORDED_CHANNELS {
        let &(count, first, last) = per_topic.get(topic).unwrap_or_else(|| panic!("{}: no {topic} channel; it has {per_topic:?}", path.display()));
        let span = (last - first) as f64 * 1e-9;
        assert!(span > 5.0, "{topic}: {count} messages over {span:.2} s");
        within(&format!("{topic} messages"), count as f64, span * rate, 0.05).unwrap();
    }
    let joints = joints.unwrap();
    let names: Vec<&str> = joints["name"].as_array().unwrap().iter().map(|n| n.as_str().unwrap()).collect();
    assert_eq!(names, ["FR_hip", "FR_thigh", "FR_calf", "FL_hip", "FL_thigh", "FL_calf", "RR_hip", "RR_thigh", "RR_calf", "RL_hip", "RL_thigh", "RL_calf"]);
    let positions: Vec<f64> = joints["position"].as_array().unwrap().iter().map(|q| q.as_f64().unwrap()).collect();
    assert_eq!(positions.len(), 12);
    // The Go2 at rest: a calf folded (about −2.7 rad lying, −1.5 standing), never zero.
    assert!(positions[2] < -1.0 && positions.iter().all(|q| q.abs() < 3.0), "{joints}");
    (per_topic["/loop"].0, settings.unwrap_or_else(|| panic!("{}: no /settings message", path.display())))
}

#[test]
fn drive_commands_walk_and_stop_the_daemon_and_out_of_range_ones_are_refused() {
    if !private_network("drive_commands_walk_and_stop_the_daemon_and_out_of_range_ones_are_refused") {
        return;
    }
    let dir = scratch("drive");
    let script = "$Q sim-serve --duration 40 > serve.json 2> serve.err &\nSP=$!\nsleep 0.5\n\
                  $Q daemon --listen 127.0.0.1:7447 --record run.mcap --state-timeout 200 > daemon.json 2> daemon.err &\nDP=$!\nsleep 5\n\
                  $Q drive --to 127.0.0.1:7447 --speed 3.5 > refused.out 2> refused.err; echo \"refused $?\" > refused.code\n\
                  $Q drive --to 127.0.0.1:7447 --walk --speed 0.6 --gait trot > walk.out 2>&1\nsleep 6\n\
                  $Q drive --to 127.0.0.1:7447 --stop > stop.out 2>&1\n\
                  wait $DP; echo \"daemon $?\" > daemon.code\nkill -INT $SP; wait $SP";
    let out = in_namespace(script, &dir);
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap_or_default();
    assert_eq!(read("refused.code").trim(), "refused 2", "{}", show(&out, &dir));
    assert!(read("refused.out").contains("forward: 3.5 m/s is outside [0, 2.7] m/s"), "{}", read("refused.out"));
    assert!(read("walk.out").contains(r#""ok":true"#), "{}", read("walk.out"));
    assert_eq!(read("daemon.code").trim(), "daemon 0", "{}", show(&out, &dir));
    let daemon = json(&dir.join("daemon.json"));
    assert_eq!(daemon["phase"], "done");
    // About 6 s of walking between `--walk` and `--stop` (wall clock: the commands' own latency aside).
    let walk_time = daemon["walk_time"].as_f64().unwrap();
    within("walk time (s) between --walk and --stop", walk_time, 6.0, 0.15).unwrap();
    let walked = daemon["distance"].as_f64().unwrap();
    within("estimated distance (m) at 0.6 m/s", walked, 0.6 * walk_time, 0.15).unwrap();
    let served = json(&dir.join("serve.json"));
    assert_eq!(served["fell"], false);
    within("estimated distance (m) against sim-serve's true one", walked, served["distance_x"].as_f64().unwrap(), 0.1).unwrap();
    assert_eq!(daemon["record"]["dropped"], 0, "{daemon}");
    let (periods, settings) = check_daemon_recording(&dir.join("run.mcap"));
    assert_eq!(daemon["record"]["written"].as_u64(), Some(periods), "every period the summary counts is in the file");
    assert_eq!(settings["settings"], daemon["settings"], "the recording holds the settings the summary reports");
    assert!(settings["settings"]["controller"]["mpc"].is_object() && settings["settings"]["policy"].is_object(), "{settings}");
    let _ = std::fs::remove_dir_all(&dir);
}
/// Unitree's SDK and simulator, and a Python that runs them, or `None` (skipped: a failure on CI).
fn unitree(test: &str) -> Option<(PathBuf, PathBuf)> {
    let shared = std::env::var_os("QUADGAIT_SHARED").map(PathBuf::from).unwrap_or_else(|| workspace().join("../shared"));
    let third_party = shared.join("third_party");
    if !third_party.join("unitree_mujoco/headless.py").is_file() {
        skip(test, &format!("unitree_mujoco is absent ({} not found; set QUADGAIT_SHARED)", third_party.display()), Cause::MissingDependency);
        return None;
    }
    let python = std::env::var_os("QUADGAIT_UNITREE_PYTHON").map(PathBuf::from).unwrap_or_else(|| workspace().join("target/unitree-env/bin/python"));
    let ok = Command::new(&python).args(["-c", "import cyclonedds, mujoco, numpy"]).output().map(|o| o.status.success()).unwrap_or(false);
    if !ok {
        skip(test, &format!("{} cannot import cyclonedds, mujoco and numpy (.ci/run installs them; set QUADGAIT_UNITREE_PYTHON)", python.display()), Cause::MissingDependency);
        return None;
    }
    Some((third_party, python))
}

/// Bash that sets `SIM_PIN` and `DAEMON_PIN` to `taskset` prefixes giving the simulator (unitree_mujoco
/// or `sim-serve`) the first core this process may use and the daemon the last (both empty on one
/// core); `python` finds the cores. Sharing a 2-core machine in real time, the daemon's threads and
/// the bridge's Python threads preempt each other and the bridge's physics stalls in bursts, holding
/// the last torques (docs/daemon.md). A Go2's motor drivers likewise run on processors of their own.
fn pin_cores(python: &Path) -> String {
    format!(
        "read FIRST LAST < <({} -c 'import os; c = sorted(os.sched_getaffinity(0)); print(*(c[0], c[-1]) if len(c) > 1 else (\"\", \"\"))' || echo)\n\
         if [ -n \"${{FIRST:-}}\" ] && command -v taskset > /dev/null; then SIM_PIN=\"taskset -c $FIRST\"; DAEMON_PIN=\"taskset -c $LAST\"; else SIM_PIN=; DAEMON_PIN=; fi",
        python.display()
    )
}

/// The extra daemon arguments and the factor on the speed the daemon is told, for seeing these tests
/// fail on a broken daemon (the module's documentation).
fn breakage() -> (String, f64) {
    let args = std::env::var("QUADGAIT_TEST_DAEMON_ARGS").unwrap_or_default();
    let factor = std::env::var("QUADGAIT_TEST_SPEED_FACTOR").ok().map(|f| f.parse::<f64>().expect("QUADGAIT_TEST_SPEED_FACTOR: a number")).unwrap_or(1.0);
    (args, factor)
}

/// What a run against unitree_mujoco gave: headless.py's summary, the daemon's, its exit, the true
/// base states (50 Hz: `t`, `pos`, `quat`, `vel`) and what to show on a failure.
struct UnitreeRun {
    headless: serde_json::Value,
    daemon: serde_json::Value,
    code: String,
    truth: Vec<serde_json::Value>,
    detail: String,
}

impl UnitreeRun {
    /// The true base height at the first logged time at or after `t` (s of simulation).
    fn height_at(&self, t: f64) -> Option<f64> {
        self.truth.iter().find(|s| s["t"].as_f64().unwrap_or(0.0) >= t).and_then(|s| s["pos"][2].as_f64())
    }

    /// The daemon exited on its own with 0, in its last phase, and the simulator saw no fall.
    fn ended_well(&self) -> Result<(), String> {
        if !self.code.starts_with("daemon 0") {
            return Err(format!("the daemon's exit: {}", self.code));
        }
        if self.daemon["fault"] != false || self.daemon["phase"] != "done" {
            return Err(format!("the daemon ended in {} ({})", self.daemon["phase"], self.daemon["exit"]));
        }
        if self.headless["fell"] != false {
            return Err(format!("fell at {} s", self.headless["first_fall_time"]));
        }
        Ok(())
    }
}

/// The daemon (`daemon_args`, plus [`breakage`]'s) against headless.py (`sim_args`) in a private
/// network namespace; `script` (bash, after both are started as `$HP` and `$DP`) waits for and ends them.
fn against_unitree_mujoco(test: &str, sim_args: &str, daemon_args: &str, script: &str, pin: bool) -> Option<UnitreeRun> {
    if !private_network(test) {
        return None;
    }
    let (third_party, python) = unitree(test)?;
    let dir = scratch(test);
    let (extra, _) = breakage();
    let pins = if pin { pin_cores(&python) } else { "SIM_PIN=; DAEMON_PIN=".to_string() };
    let full = format!(
        "export PYTHONPATH={tp}/unitree_sdk2_python\n{pins}\n\
         $SIM_PIN {py} {tp}/unitree_mujoco/headless.py {sim_args} --log truth.jsonl > headless.out 2> headless.err &\nHP=$!\nsleep 1\n\
         $DAEMON_PIN $Q daemon {daemon_args} {extra} --state-timeout {TIMEOUT} --summary summary.json > daemon.json 2> daemon.err &\nDP=$!\n{script}",
        tp = third_party.display(),
        py = python.display(),
    );
    let out = in_namespace(&full, &dir);
    let detail = show(&out, &dir);
    let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap_or_else(|e| panic!("{test}: {f}: {e}\n{detail}"));
    let run = UnitreeRun {
        headless: json(&dir.join("headless.out")),
        daemon: json(&dir.join("summary.json")),
        code: read("daemon.code").trim().to_string(),
        truth: read("truth.jsonl").lines().map(|l| serde_json::from_str(l).unwrap()).collect(),
        detail: detail.clone(),
    };
    let _ = std::fs::remove_dir_all(&dir);
    Some(run)
}

/// The bash that ends a lock-step run: the daemon ends by itself (`--duration`), or, once the simulation
/// has reached `sigint_at` seconds (the state log's last line; it is written in blocks of about a
/// second), it is told to stop and lie down; headless.py then ends after `--idle` seconds without a
/// command.
fn lockstep_ending(sigint_at: Option<f64>) -> String {
    let stop = sigint_at.map_or(String::new(), |t| {
        format!(
            "while kill -0 $DP 2> /dev/null; do\n\
             T=$(tail -n 1 truth.jsonl 2> /dev/null | sed -n 's/^{{\"t\": \\([0-9.]*\\).*/\\1/p')\n\
             if [ -n \"$T\" ] && awk -v t=\"$T\" 'BEGIN {{ exit !(t >= {t}) }}'; then kill -INT $DP; break; fi\n\
             sleep 0.2\n\
             done\n"
        )
    });
    format!("{stop}wait $DP; echo \"daemon $?\" > daemon.code\nwait $HP")
}

/// headless.py in lock-step: the robot's time is the simulator's, stepped when the daemon's answer to
/// the last LowState comes; 60 s of simulation at most, ended 5 s (wall) after the daemon's last command.
const LOCKSTEP_SIM: &str = "--lockstep --duration 60 --idle 5";

/// The daemon in lock-step with headless.py: its bridge fills one LowState from two threads and now
/// and then publishes a copy that mixes two moments (seen in this test: a quaternion that was not a
/// unit one, ending the run in a fault before the stand-up), so the daemon takes a tick's reading
/// once two copies agree.
const LOCKSTEP_DAEMON: &str = "--lockstep --confirm-readings";

/// The base height of the Go2 standing under the daemon's default body height at rest (m, unitree_mujoco's
/// account of the trunk), and that after the lie-down; measured in lock-step.
const STANDING_HEIGHT: f64 = 0.325;
const LYING_HEIGHT: f64 = 0.245;

/// When the stand-up test sends SIGINT (s of simulation).
const SIGINT_AT: f64 = 9.0;

#[test]
fn stands_the_unitree_mujoco_go2_up_and_lies_it_down_on_sigint_in_lock_step() {
    let test = "stands_the_unitree_mujoco_go2_up_and_lies_it_down_on_sigint_in_lock_step";
    let Some(run) = against_unitree_mujoco(test, LOCKSTEP_SIM, LOCKSTEP_DAEMON, &lockstep_ending(Some(SIGINT_AT)), true) else { return };
    run.ended_well().unwrap_or_else(|why| panic!("{why}\n{}", run.detail));
    // Standing 4 s after the first command, and still at the SIGINT; lying at the end.
    let stop_t = run.truth.last().unwrap()["t"].as_f64().unwrap();
    assert!(stop_t > 8.0, "the run lasted {stop_t:.1} s of simulation\n{}", run.detail);
    for t in [5.0, 7.0] {
        let z = run.height_at(t).unwrap();
        assert!((z - STANDING_HEIGHT).abs() < 0.02, "base at {z:.3} m at t = {t} s; standing is {STANDING_HEIGHT} m\n{}", run.detail);
    }
    let end = run.truth.last().unwrap()["pos"][2].as_f64().unwrap();
    assert!((end - LYING_HEIGHT).abs() < 0.02, "base at {end:.3} m after the lie-down; lying is {LYING_HEIGHT} m\n{}", run.detail);
    eprintln!("unitree_mujoco, lock-step: standing at {:.3} m (t = 5 s), {:.3} m (t = 7 s), lying at {end:.3} m", run.height_at(5.0).unwrap(), run.height_at(7.0).unwrap());
}

/// A 20 s walk of `gait` at `speed` against unitree_mujoco in lock-step at the daemon's defaults: no
/// fall, no fault, it stops and lies down, the true mean speed while walking within 10 % of the
/// command and the estimated distance within 10 % of the true one. The true mean speed (m/s), or
/// `None` where the test could not run.
fn walks_the_unitree_mujoco_go2_for_20_s_in_lock_step(test: &str, gait: &str, speed: f64) -> Option<f64> {
    let told = speed * breakage().1;
    let args = format!("{LOCKSTEP_DAEMON} --speed {told} --gait {gait} --duration 20");
    let run = against_unitree_mujoco(test, LOCKSTEP_SIM, &args, &lockstep_ending(None), true)?;
    let verdict = || -> Result<(String, f64), String> {
        run.ended_well()?;
        let walk_time = run.daemon["walk_time"].as_f64().ok_or("no walk_time in the daemon's summary")?;
        within("walking time (s)", walk_time, 20.0, 0.02)?;
        // unitree_mujoco's own account of the base: the stand-up and the stop move it by centimetres.
        let walked = run.headless["distance_x"].as_f64().ok_or("no distance_x from headless.py")?;
        within("true mean speed (m/s)", walked / walk_time, speed, 0.1)?;
        let estimated = run.daemon["distance"].as_f64().ok_or("no distance in the daemon's summary")?;
        within("estimated distance (m)", estimated, walked, 0.1)?;
        Ok((format!("{gait} {speed} m/s: walked {walked:.2} m (estimated {estimated:.2} m) in {walk_time:.2} s"), walked / walk_time))
    };
    match verdict() {
        Ok((line, mean)) => {
            eprintln!("unitree_mujoco, lock-step: {line}");
            Some(mean)
        }
        Err(why) => panic!("{test}: {why}\n{}", run.detail),
    }
}

#[test]
fn trots_the_unitree_mujoco_go2_at_0_5_m_s_for_20_s_in_lock_step() {
    walks_the_unitree_mujoco_go2_for_20_s_in_lock_step("trots_the_unitree_mujoco_go2_at_0_5_m_s_for_20_s_in_lock_step", "trot", 0.5);
}

/// Beside the run over DDS, the same Go2 in process (`run --engine mujoco`, the MuJoCo plant: the same
/// MJCF and library, quadgait's own driver law and sensor path) under the daemon's behaviour: the two
/// true mean speeds agree within 3 %. What differs is the DDS path's: the stand-up from lying, the MPC
/// a period late, headless.py's sensors without noise.
#[test]
fn trots_the_unitree_mujoco_go2_at_1_0_m_s_for_20_s_in_lock_step() {
    let Some(over_dds) = walks_the_unitree_mujoco_go2_for_20_s_in_lock_step("trots_the_unitree_mujoco_go2_at_1_0_m_s_for_20_s_in_lock_step", "trot", 1.0) else { return };
    if !cfg!(feature = "mujoco") {
        skip("trots_the_unitree_mujoco_go2_at_1_0_m_s_for_20_s_in_lock_step: the in-process comparison", "built without the `mujoco` feature", Cause::MissingDependency);
        return;
    }
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_quadgait")).args(["run", "--engine", "mujoco", "--behaviour", "daemon", "--gait", "trot", "--speed", "1.0", "--duration", "20", "--json"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let in_process: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(in_process["success"], true, "{in_process}");
    let mean = in_process["mean_speed"].as_f64().unwrap();
    within("in-process MuJoCo mean speed (m/s) against unitree_mujoco's over DDS", mean, over_dds, 0.03).unwrap();
    eprintln!("trot 1.0 m/s: {over_dds:.3} m/s over DDS, {mean:.3} m/s in process");
}

/// The walk starts as a trot for its first second (the runtime's rule, docs/daemon.md).
#[test]
fn walks_the_unitree_mujoco_go2_at_0_5_m_s_for_20_s_in_lock_step() {
    walks_the_unitree_mujoco_go2_for_20_s_in_lock_step("walks_the_unitree_mujoco_go2_at_0_5_m_s_for_20_s_in_lock_step", "walk", 0.5);
}

/// The share of a sleeping `SCHED_FIFO` thread's wake-ups more than 1 ms late (`quadgait bench wake` on
/// the daemon's core, just before the run) above which the machine does not hold the real-time pair
/// and the real-time test is skipped with that measurement: a walk faults where 3.5 % of wake-ups come
/// over 1 ms late (docs/daemon.md), and 1 ms is a third of the loop's period here.
const UNFIT_LATE_SHARE: f64 = 0.01;

/// The median MPC solve at N = 10 (`quadgait bench mpc` on the daemon's core, just before the run,
/// ms) above which the machine's cores are too slow for the real-time pair, and the real-time test
/// is skipped with that measurement: the walks lasted in real time where it was 0.25–0.78 ms, and
/// faulted where it was 1.2–1.55 ms (the daemon's solves then take most of the 3 ms period, and
/// unitree_mujoco's Python bridge falls behind: docs/daemon.md).
const UNFIT_MPC_MEDIAN_MS: f64 = 1.0;

/// The 99th percentile of the readings' age in the daemon's loop (its summary's `state_age`, ms) over
/// 4 s of headless.py and the daemon waiting and standing up, just before the real-time run, above which
/// the simulator does not serve the robot's rate, and the real-time test is skipped with that
/// measurement. The Go2 publishes a LowState every 2 ms, so a reading is at most about 2 ms old;
/// twice that is allowed. unitree_mujoco's bridge publishes from Python threads that wait
/// for the interpreter's lock while the physics holds it: on a 2-core VM where `bench mpc` gave 0.85
/// ms, a new reading came in 40–72 % of the periods of a trot, p99 8–23 ms old (5.9–6.8 ms over this
/// measurement's stand-up), and the daemon's trot faulted in 6 of 16 real-time runs (a calf out of its
/// range, the estimate off by up to 0.15 m in height), where in lock-step, a new reading every period,
/// it trots (docs/daemon.md).
const UNFIT_STATE_AGE_P99_MS: f64 = 4.0;

/// The loop rate of the real-time run (Hz): unitree_mujoco's bridge decodes every LowCmd in Python
/// (about 0.5 ms each); at 500 Hz it takes most of a core and its physics stalls, at 333 Hz about
/// two thirds (docs/daemon.md).
const REAL_TIME_LOOP_HZ: f64 = 333.33333;

/// What the real-time run must show of the loop: the share of the daemon's LowCmds the simulator
/// took, the loop period's 99th percentile over the nominal period and the jitter's 99th percentile
/// (ms), and the share of periods that overran.
const MIN_DELIVERED: f64 = 0.9;
const MAX_PERIOD_P99_OVER_MS: f64 = 1.0;
const MAX_JITTER_P99_MS: f64 = 1.0;
const MAX_OVERRUN_SHARE: f64 = 0.01;

/// The daemon against unitree_mujoco in real time, a core each: it stands, trots 0.5 m/s for 10 s,
/// stops and lies down with no fall and no fault, and its loop holds the bounds above. Skipped, with
/// the measurement, where `bench wake` finds the machine waking threads late ([`UNFIT_LATE_SHARE`]),
/// `bench mpc` finds its cores slow ([`UNFIT_MPC_MEDIAN_MS`]) or the simulator's readings reach the
/// loop late ([`UNFIT_STATE_AGE_P99_MS`]), all measured first.
#[test]
fn holds_its_loop_in_real_time_against_unitree_mujoco_trotting_0_5_m_s() {
    let test = "holds_its_loop_in_real_time_against_unitree_mujoco_trotting_0_5_m_s";
    if !private_network(test) {
        return;
    }
    let Some((third_party, python)) = unitree(test) else { return };
    let dir = scratch("wake");
    let out = in_namespace(&format!("{}\n$DAEMON_PIN $Q bench wake --ticks 1000 --json > wake.json\n$DAEMON_PIN $Q bench mpc --json > mpc.json", pin_cores(&python)), &dir);
    let wake = std::fs::read_to_string(dir.join("wake.json")).unwrap_or_else(|e| panic!("bench wake: {e}: {}", show(&out, &dir)));
    let wake: serde_json::Value = serde_json::from_str(wake.lines().last().unwrap()).unwrap();
    let mpc = std::fs::read_to_string(dir.join("mpc.json")).unwrap_or_else(|e| panic!("bench mpc: {e}: {}", show(&out, &dir)));
    let mpc: serde_json::Value = serde_json::from_str(mpc.lines().last().unwrap()).unwrap();
    let mpc_median = mpc.as_array().and_then(|rows| rows.iter().find(|r| r["horizon"] == 10 && r["fixed_structure"] == false)).and_then(|r| r["median_ms"].as_f64()).expect("bench mpc gives N = 10");
    let _ = std::fs::remove_dir_all(&dir);
    let late = wake["late_over_1_ms"].as_f64().unwrap();
    if late > UNFIT_LATE_SHARE {
        skip(test, &format!("the machine does not wake a thread on time: {:.1} % of bench wake's wake-ups on the daemon's core came over 1 ms late (at most {:.0} % to hold real time): {wake}", 100.0 * late, 100.0 * UNFIT_LATE_SHARE), Cause::Machine);
        return;
    }
    if mpc_median > UNFIT_MPC_MEDIAN_MS {
        skip(test, &format!("the machine's cores are too slow to hold real time: bench mpc's N = 10 median on the daemon's core is {mpc_median:.2} ms (at most {UNFIT_MPC_MEDIAN_MS} ms)"), Cause::Machine);
        return;
    }
    // The simulator's pace: headless.py with the daemon waiting and standing up for 4 s, then told to
    // stop (the summary covers only periods with the simulator publishing).
    let dir = scratch("serve");
    let pre = format!(
        "export PYTHONPATH={tp}/unitree_sdk2_python\n{pins}\n\
         $SIM_PIN {py} {tp}/unitree_mujoco/headless.py --duration 20 > headless.out 2> headless.err &\nHP=$!\nsleep 1\n\
         $DAEMON_PIN $Q daemon --loop-hz {REAL_TIME_LOOP_HZ} --state-timeout {TIMEOUT} --summary pre.json > /dev/null 2> daemon.err &\nDP=$!\n\
         sleep 4\nkill -INT $DP\nwait $DP\nkill $HP\nwait $HP",
        tp = third_party.display(),
        pins = pin_cores(&python),
        py = python.display(),
    );
    let out = in_namespace(&pre, &dir);
    let pre = std::fs::read_to_string(dir.join("pre.json")).unwrap_or_else(|e| panic!("the simulator's pace: {e}: {}", show(&out, &dir)));
    let pre: serde_json::Value = serde_json::from_str(&pre).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let age_p99 = pre["state_age"]["p99"].as_f64().expect("the daemon's summary has state_age");
    if age_p99 > UNFIT_STATE_AGE_P99_MS {
        skip(test, &format!("the simulator does not serve the Go2's rate: over 4 s of headless.py serving the daemon, its readings were {age_p99:.1} ms old at p99 (at most {UNFIT_STATE_AGE_P99_MS} ms; {} LowStates in {} periods)", pre["states_received"], pre["period"]["count"]), Cause::Machine);
        return;
    }
    let told = 0.5 * breakage().1;
    let args = format!("--loop-hz {REAL_TIME_LOOP_HZ} --speed {told} --gait trot --duration 10 --rest 60");
    // headless.py for 24 s of real time (stand-up, 10 s of trot, the stop and lie-down by 19 s); the
    // daemon holds the crouch until then: a SIGINT at 21 s (a stop, when lying already) and one when
    // headless.py is done end its rest.
    let ending = "sleep 20\nkill -INT $DP\nwait $HP\nkill -INT $DP\nwait $DP; echo \"daemon $?\" > daemon.code";
    let Some(run) = against_unitree_mujoco(test, "--duration 24", &args, ending, true) else { return };
    let verdict = || -> Result<String, String> {
        run.ended_well()?;
        let d = &run.daemon;
        let sent = d["period"]["count"].as_f64().ok_or("no period count")?;
        let delivered = run.headless["lowcmd_received"].as_f64().ok_or("no lowcmd_received")? / sent;
        if delivered < MIN_DELIVERED {
            return Err(format!("the simulator took {:.1} % of the LowCmds (at least {:.0} %)", 100.0 * delivered, 100.0 * MIN_DELIVERED));
        }
        let nominal = 1e3 / REAL_TIME_LOOP_HZ;
        let (p99, jitter) = (d["period"]["p99"].as_f64().unwrap(), d["jitter"]["p99"].as_f64().unwrap());
        if p99 > nominal + MAX_PERIOD_P99_OVER_MS || jitter > MAX_JITTER_P99_MS {
            return Err(format!("loop period p99 {p99:.3} ms (nominal {nominal:.3}), jitter p99 {jitter:.3} ms"));
        }
        let overruns = d["overruns"].as_f64().unwrap() / sent;
        if overruns > MAX_OVERRUN_SHARE {
            return Err(format!("{:.2} % of the periods overran", 100.0 * overruns));
        }
        let walked = run.headless["distance_x"].as_f64().ok_or("no distance_x")?;
        let walk_time = d["walk_time"].as_f64().ok_or("no walk_time")?;
        within("true mean speed (m/s)", walked / walk_time, 0.5, 0.1)?;
        Ok(format!("delivered {:.1} %, period p99 {p99:.3} ms, jitter p99 {jitter:.3} ms, overruns {}, readings p99 {} ms old, {walked:.2} m in {walk_time:.2} s; bench wake {wake}; before the run, readings p99 {age_p99:.1} ms old", 100.0 * delivered, d["overruns"], d["state_age"]["p99"]))
    };
    match verdict() {
        Ok(line) => eprintln!("unitree_mujoco, real time: {line}"),
        Err(why) => panic!("{test}: {why} (bench wake on the daemon's core: {wake})\n{}", run.detail),
    }
}
