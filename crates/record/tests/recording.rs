//! A recorded trot read back with the Rust mcap reader: schemas and topics as documented, counts that
//! match the duration and the rate, monotonic times, one transform per URDF link, and values equal to
//! the trial's summary.

use std::collections::BTreeMap;
use std::sync::atomic::AtomicBool;

use foxglove::messages::FrameTransforms;
use foxglove::Decode;
use quadgait_gait_core::GaitId;
use quadgait_model::RobotModel;
use quadgait_record::{Recorder, RecorderOptions};
use quadgait_harness::{TrialConfig, TrialRun};

#[test]
fn a_recorded_trot_reads_back_as_documented() {
    let path = std::env::temp_dir().join(format!("quadgait-recording-{}.mcap", std::process::id()));
    let _ = std::fs::remove_file(&path);
    let model = RobotModel::go2();
    let mut config = TrialConfig::new(GaitId::Trot, 1.0, "flat".parse().unwrap());
    config.duration = 1.0;
    let mut recorder = Recorder::to_file(&path, &model, RecorderOptions { sample_hz: 100.0 }).unwrap();
    assert!(Recorder::to_file(&path, &model, RecorderOptions::default()).is_err(), "an existing file is never overwritten");
    let run = TrialRun::new(&model, config).unwrap();
    let (outcome, stopped) = run.run_observed(&AtomicBool::new(false), &mut |r, last| recorder.tick(r, last)).unwrap();
    assert!(!stopped && outcome.success);
    recorder.finish(outcome.sim_time, &outcome).unwrap();

    let bytes = std::fs::read(&path).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary section");
    assert!(!summary.chunk_indexes.is_empty(), "chunked, with a chunk index");
    assert!(summary.chunk_indexes.iter().all(|c| c.compression == "zstd"));
    let mut topics: BTreeMap<String, (String, String)> = BTreeMap::new();
    for c in summary.channels.values() {
        topics.insert(c.topic.clone(), (c.message_encoding.clone(), c.schema.as_ref().map(|s| s.name.clone()).unwrap_or_default()));
    }
    assert_eq!(topics["/tf"], ("protobuf".into(), "foxglove.FrameTransforms".into()));
    assert_eq!(topics["/terrain"].1, "foxglove.SceneUpdate");
    assert_eq!(topics["/contact_forces"].1, "foxglove.SceneUpdate");
    assert_eq!(topics["/events"].1, "foxglove.Log");
    for t in ["/joint_states", "/base", "/feet", "/gait", "/mpc", "/metrics", "/summary"] {
        assert_eq!(topics[t].0, "json", "{t}");
    }

    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut last_time: BTreeMap<String, u64> = BTreeMap::new();
    let mut last_tf = None;
    let mut summary_json = None;
    let mut events = Vec::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let topic = m.channel.topic.clone();
        let previous = last_time.insert(topic.clone(), m.log_time);
        assert!(previous.is_none_or(|p| p <= m.log_time), "{topic}: times go backwards");
        *counts.entry(topic.clone()).or_default() += 1;
        match topic.as_str() {
            "/tf" => last_tf = Some(FrameTransforms::decode(&m.data[..]).unwrap()),
            "/summary" => summary_json = Some(serde_json::from_slice::<serde_json::Value>(&m.data).unwrap()),
            "/events" => events.push(foxglove::messages::Log::decode(&m.data[..]).unwrap().message),
            _ => {}
        }
    }
    // 100 Hz over the simulated time, one terrain, one summary.
    let samples = (outcome.sim_time * 100.0).round() as usize;
    for t in ["/tf", "/joint_states", "/base", "/feet", "/gait", "/metrics", "/contact_forces"] {
        assert!(counts[t].abs_diff(samples) <= 1, "{t}: {} messages for {samples} samples", counts[t]);
    }
    assert_eq!(counts["/terrain"], 1);
    assert_eq!(counts["/summary"], 1);
    assert_eq!(counts["/mpc"] as u64, outcome.mpc_solves);
    assert!(events.iter().any(|e| e.contains("end of run")));

    // One transform per URDF link: world → base, base → the other 30 links of models/go2/go2.urdf.
    let tf = last_tf.unwrap();
    let urdf = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/go2/go2.urdf")).unwrap();
    let links = urdf.matches("<link name=").count();
    assert_eq!(tf.transforms.len(), links);
    assert_eq!(tf.transforms[0].parent_frame_id, "world");
    assert_eq!(tf.transforms[0].child_frame_id, "base");
    for name in ["FR_foot", "RL_calf", "Head_lower", "FL_thigh_rotor"] {
        assert!(tf.transforms.iter().any(|t| t.child_frame_id == name), "{name}");
    }
    // The last base transform is the final pose of the summary, which says the distance.
    let s = summary_json.unwrap();
    let p = tf.transforms[0].translation.unwrap();
    let end: Vec<f64> = s["final_position"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert!((p.x - end[0]).abs() < 1e-9 && (p.y - end[1]).abs() < 1e-9 && (p.z - end[2]).abs() < 1e-9, "{p:?} vs {end:?}");
    assert_eq!(s["distance"].as_f64().unwrap(), outcome.distance);
    let _ = std::fs::remove_file(&path);
}
