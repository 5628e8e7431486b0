//! `--record` and `--live` as a user runs them: recordings of a run, a transition and a strategy's
//! figure run; a run interrupted by SIGINT leaves a readable file; the live server streams transforms to
//! a WebSocket client on 127.0.0.1.

use std::collections::BTreeMap;
use std::io::{BufRead, BufReader};
use std::path::PathBuf;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

use foxglove::messages::FrameTransforms;
use foxglove::Decode;

fn quadgait(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_quadgait")).args(args).output().expect("run quadgait")
}

fn temp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("quadgait-cli-record-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Messages per topic of a recording, after checking it has a summary section (a complete file).
fn topic_counts(path: &std::path::Path) -> (BTreeMap<String, usize>, Option<serde_json::Value>) {
    let bytes = std::fs::read(path).unwrap();
    assert!(mcap::Summary::read(&bytes).unwrap().is_some(), "{}: no summary section", path.display());
    let mut counts = BTreeMap::new();
    let mut summary = None;
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        if m.channel.topic == "/summary" {
            summary = Some(serde_json::from_slice(&m.data).unwrap());
        }
        *counts.entry(m.channel.topic.clone()).or_default() += 1;
    }
    (counts, summary)
}

/// The messages of `/events`.
fn log_messages(path: &std::path::Path) -> Vec<String> {
    let bytes = std::fs::read(path).unwrap();
    mcap::MessageStream::new(&bytes)
        .unwrap()
        .map(Result::unwrap)
        .filter(|m| m.channel.topic == "/events")
        .map(|m| foxglove::messages::Log::decode(&m.data[..]).unwrap().message)
        .collect()
}

#[test]
fn run_and_transition_record_and_refuse_to_overwrite() {
    let dir = temp("run");
    let file = dir.join("trot.mcap");
    let out = quadgait(&["run", "--gait", "trot", "--speed", "0.8", "--duration", "1", "--record", file.to_str().unwrap(), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let printed: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let (counts, summary) = topic_counts(&file);
    let summary = summary.unwrap();
    assert_eq!(summary["distance"], printed["distance"]);
    assert_eq!(summary["settings"], printed["settings"], "the recording holds the settings the run ran with");
    assert_eq!(summary["settings"]["controller"]["body_height"], 0.34);
    // The robot's transforms at 100 Hz over the simulated time, and the last tick's.
    let tf_expected = printed["sim_time"].as_f64().unwrap() * 100.0;
    assert!((counts["/tf"] as f64 - tf_expected).abs() <= 2.0, "{} /tf messages over {} s", counts["/tf"], printed["sim_time"]);

    let again = quadgait(&["run", "--duration", "1", "--record", file.to_str().unwrap()]);
    assert_eq!(again.status.code(), Some(2));
    let err = String::from_utf8_lossy(&again.stderr);
    assert!(err.contains("--record") && err.contains("trot.mcap") && err.contains("exists"), "{err}");
    let not_mcap = quadgait(&["run", "--duration", "1", "--record", dir.join("x.bag").to_str().unwrap()]);
    assert_eq!(not_mcap.status.code(), Some(2));

    // A fall is an event, and the recording ends on the fallen state.
    let file = dir.join("fall.mcap");
    let out = quadgait(&["run", "--gait", "walk", "--speed", "2.7", "--duration", "5", "--record", file.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(log_messages(&file).iter().any(|e| e.starts_with("fall: ")), "{:?}", log_messages(&file));
    assert_eq!(topic_counts(&file).1.unwrap()["success"], false);

    let file = dir.join("transition.mcap");
    let out = quadgait(&["transition", "--sequence", "trot,trot-run", "--speed", "1.2", "--hold", "1", "--record", file.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let events = log_messages(&file);
    assert!(events.iter().any(|e| e.contains("started")) && events.iter().any(|e| e.contains("finished: trot-run")), "{events:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn sigint_leaves_a_complete_recording() {
    let dir = temp("sigint");
    let file = dir.join("long.mcap");
    let mut child = Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(["run", "--duration", "600", "--record", file.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Let it record a while (the file exists from the start; chunks arrive as it runs).
    let deadline = Instant::now() + Duration::from_secs(60);
    while std::fs::metadata(&file).map_or(0, |m| m.len()) < 200_000 {
        assert!(Instant::now() < deadline, "nothing recorded in 60 s");
        std::thread::sleep(Duration::from_millis(20));
    }
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let status = child.wait().unwrap();
    let mut err = String::new();
    std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
    assert_eq!(status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted at t =") && err.contains("long.mcap"), "{err}");
    let (counts, summary) = topic_counts(&file);
    let summary = summary.expect("the summary of the run so far");
    let sim_time = summary["sim_time"].as_f64().unwrap();
    assert!(sim_time < 600.0 && (counts["/tf"] as f64 - sim_time * 100.0).abs() <= 2.0, "{} /tf messages over {sim_time} s", counts["/tf"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A minimal Foxglove WebSocket client: subscribe to /tf, return the first `n` transform messages.
fn live_transforms(port: u16, n: usize) -> Vec<(u64, FrameTransforms)> {
    use tungstenite::client::IntoClientRequest;
    let mut request = format!("ws://127.0.0.1:{port}").into_client_request().unwrap();
    request.headers_mut().insert("Sec-WebSocket-Protocol", "foxglove.sdk.v1".parse().unwrap());
    let stream = std::net::TcpStream::connect(("127.0.0.1", port)).unwrap();
    stream.set_read_timeout(Some(Duration::from_secs(30))).unwrap();
    let (mut socket, response) = tungstenite::client(request, stream).unwrap();
    assert_eq!(response.headers()["Sec-WebSocket-Protocol"], "foxglove.sdk.v1");
    let mut out = Vec::new();
    let mut subscribed = false;
    while out.len() < n {
        match socket.read().unwrap() {
            tungstenite::Message::Text(text) => {
                let v: serde_json::Value = serde_json::from_str(&text).unwrap();
                if v["op"] == "advertise" && !subscribed {
                    let tf = v["channels"].as_array().unwrap().iter().find(|c| c["topic"] == "/tf");
                    if let Some(tf) = tf {
                        assert_eq!(tf["schemaName"], "foxglove.FrameTransforms");
                        let subscribe = serde_json::json!({"op": "subscribe", "subscriptions": [{"id": 7, "channelId": tf["id"]}]});
                        socket.send(tungstenite::Message::Text(subscribe.to_string().into())).unwrap();
                        subscribed = true;
                    }
                }
            }
            // Opcode 1 (message data): subscription id (u32 LE), log time (u64 LE), payload.
            tungstenite::Message::Binary(data) if data[0] == 1 => {
                assert_eq!(u32::from_le_bytes(data[1..5].try_into().unwrap()), 7);
                let time = u64::from_le_bytes(data[5..13].try_into().unwrap());
                out.push((time, FrameTransforms::decode(&data[13..]).unwrap()));
            }
            _ => {}
        }
    }
    out
}

#[test]
fn the_live_server_streams_transforms_on_localhost() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_quadgait"))
        .args(["run", "--duration", "5", "--live", "--port", "0", "--time-scale", "2"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(child.stderr.take().unwrap()).lines();
    let line = lines.next().expect("a line naming the server").unwrap();
    let port: u16 = line.strip_prefix("live: ws://127.0.0.1:").and_then(|r| r.split_whitespace().next()).unwrap_or_else(|| panic!("{line}")).parse().unwrap();
    let transforms = live_transforms(port, 20);
    for pair in transforms.windows(2) {
        assert!(pair[0].0 < pair[1].0, "log times increase");
    }
    let names: Vec<&str> = transforms[0].1.transforms.iter().map(|t| t.child_frame_id.as_str()).collect();
    assert!(names.contains(&"base") && names.contains(&"FR_foot") && names.contains(&"RL_calf"), "{names:?}");
    // Paced: 20 samples at 100 Hz of simulated time are 0.1 s of wall time at rate 2; the run goes on.
    assert!(child.try_wait().unwrap().is_none(), "the live run is paced, not finished");
    let status = child.wait().unwrap();
    assert!(status.success());
}

#[test]
fn strategy_records_the_figure_run_of_a_method() {
    let dir = temp("strategy");
    // A map: trot everywhere except trot-run on the slope at speed.
    let map = dir.join("map.json");
    let mut entries = Vec::new();
    for terrain in ["flat", "slope"] {
        for c in [0.1, 0.3, 0.5, 0.7, 0.9] {
            let gaits = if terrain == "slope" { ["trot", "trot", "trot-run", "trot-run"] } else { ["trot"; 4] };
            entries.push(serde_json::json!({"terrain": terrain, "c": c, "gaits": gaits}));
        }
    }
    std::fs::write(&map, serde_json::json!({"speeds": [0.5, 1.0, 1.5, 2.0], "entries": entries}).to_string()).unwrap();
    let file = dir.join("ours.mcap");
    let out = quadgait(&["strategy", "--map", map.to_str().unwrap(), "--runs", "1", "--out", dir.join("out").to_str().unwrap(), "--record", file.to_str().unwrap(), "--record-method", "ours c=0.5", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let result: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let ours = result["runs"].as_array().unwrap().iter().find(|r| r["method"] == "multi-gait c=0.5").unwrap();
    let (_, summary) = topic_counts(&file);
    let summary = summary.unwrap();
    // The recorded run is the table's run, bit for bit.
    for field in ["speed", "cot", "stb", "sim_time", "switches", "success"] {
        assert_eq!(summary[field], ours[field], "{field}");
    }
    assert_eq!(summary["settings"]["controller"]["mu"], 0.6, "the recording holds the settings the run ran with");
    let bad = quadgait(&["strategy", "--map", map.to_str().unwrap(), "--record", dir.join("b.mcap").to_str().unwrap(), "--record-method", "gallop"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--record-method"));
    let _ = std::fs::remove_dir_all(&dir);
}
