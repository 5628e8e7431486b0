//! `daemon --record`: what the loop did, period by period, written by a thread of its own from a
//! lock-free ring the loop fills (a full ring drops samples, counted, and never stalls the loop).
//! A `.mcap` file gets the channels of a simulated run's recording (`/tf` of the estimated base and
//! every link, `/joint_states`, `/base`, `/estimate`, `/gait`, `/mpc`, at 100 Hz) and the loop's timing
//! (`/loop`, every period), and the settings the daemon runs with (`/settings`, once, at the start);
//! a `.jsonl` file the settings as its first line (`{"settings": …}`), then one JSON object per
//! period with the same fields.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use foxglove::messages::{FrameTransform, FrameTransforms, Quaternion, Timestamp, Vector3 as FoxVector3};
use foxglove::{Context, McapWriteOptions, PartialMetadata, RawChannel, Schema};
use nalgebra::{Isometry3, Quaternion as NaQuaternion, Translation3, UnitQuaternion};
use quadgait_model::RobotModel;
use serde::Serialize;
use serde_json::json;

use quadgait_runtime::{Phase, Telemetry, JOINT_NAMES};

/// One loop period, as recorded.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct LoopSample {
    /// The runtime's phase.
    pub phase: Phase,
    /// Wake-to-wake period (ms).
    pub period_ms: f64,
    /// The period's work (ms).
    pub compute_ms: f64,
    /// Overruns so far.
    pub overruns: u64,
    /// Age of the LowState used (ms).
    pub state_age_ms: f64,
    /// The runtime's telemetry.
    pub telemetry: Telemetry,
}

/// Samples the ring holds (8 s at 500 Hz).
pub const RING: usize = 4096;

/// How a recording went.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct RecordStats {
    /// Samples written.
    pub written: u64,
    /// Samples the loop could not hand over (the ring was full).
    pub dropped: u64,
}

enum Sink {
    Json(BufWriter<File>),
    Mcap(Box<McapSink>),
}

struct McapSink {
    /// The context the channels log into: kept for the sink's life, since a dropped context closes
    /// its channels (they would log nothing, and the file would hold a header and a footer only).
    _context: Arc<Context>,
    writer: foxglove::McapWriterHandle<BufWriter<File>>,
    tf: foxglove::Channel<FrameTransforms>,
    joints: Arc<RawChannel>,
    base: Arc<RawChannel>,
    estimate: Arc<RawChannel>,
    gait: Arc<RawChannel>,
    mpc: Arc<RawChannel>,
    timing: Arc<RawChannel>,
    settings: Arc<RawChannel>,
    model: RobotModel,
    poses: Vec<Isometry3<f64>>,
    links: Vec<(String, usize, Isometry3<f64>)>,
    base_link: String,
    count: u64,
}

/// The robot's channels are written every this many periods (100 Hz at 500 Hz).
const STATE_EVERY: u64 = 5;

fn schema(name: &str) -> Schema {
    Schema::new(name, "jsonschema", format!(r#"{{"title":"{name}","type":"object"}}"#).into_bytes())
}

impl McapSink {
    fn new(path: &Path, model: &RobotModel) -> Result<McapSink, String> {
        let ctx = Context::new();
        let writer = ctx.mcap_writer_with_options(McapWriteOptions::default().compression(Some(foxglove::McapCompression::Zstd))).create_new_buffered_file(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let raw = |topic: &str, name: &str| ctx.channel_builder(topic).message_encoding("json").schema(schema(name)).build_raw().map_err(|e| e.to_string());
        let links = model.links_below_base();
        Ok(McapSink {
            tf: ctx.channel_builder("/tf").build::<FrameTransforms>(),
            joints: raw("/joint_states", "quadgait.JointStates")?,
            base: raw("/base", "quadgait.BaseState")?,
            estimate: raw("/estimate", "quadgait.Estimate")?,
            gait: raw("/gait", "quadgait.Gait")?,
            mpc: raw("/mpc", "quadgait.Mpc")?,
            timing: raw("/loop", "quadgait.LoopTiming")?,
            settings: raw("/settings", "quadgait.Settings")?,
            writer,
            _context: ctx,
            poses: vec![Isometry3::identity(); model.bodies.len()],
            base_link: model.bodies[0].name.clone(),
            model: model.clone(),
            links,
            count: 0,
        })
    }

    fn write(&mut self, s: &LoopSample, ns: u64) {
        let meta = || PartialMetadata::with_log_time(ns);
        let log = |c: &RawChannel, v: serde_json::Value| c.log_with_meta(v.to_string().as_bytes(), meta());
        log(&self.timing, json!({"period_ms": s.period_ms, "compute_ms": s.compute_ms, "overruns": s.overruns, "state_age_ms": s.state_age_ms}));
        // The robot's channels at 100 Hz (every period's timing above).
        self.count += 1;
        if (self.count - 1) % STATE_EVERY != 0 {
            return;
        }
        let t = &s.telemetry;
        let [w, x, y, z] = t.orientation;
        let rotation = UnitQuaternion::from_quaternion(NaQuaternion::new(w, x, y, z));
        let base = Isometry3::from_parts(Translation3::new(t.position[0], t.position[1], t.position[2]), rotation);
        self.model.body_poses(&base, &t.q, &mut self.poses);
        let stamp = Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32);
        let frame = |parent: &str, child: &str, p: &Isometry3<f64>| FrameTransform {
            timestamp: Some(stamp),
            parent_frame_id: parent.into(),
            child_frame_id: child.into(),
            translation: Some(FoxVector3 { x: p.translation.x, y: p.translation.y, z: p.translation.z }),
            rotation: Some(Quaternion { x: p.rotation.i, y: p.rotation.j, z: p.rotation.k, w: p.rotation.w }),
        };
        let mut transforms = vec![frame("world", &self.base_link, &base)];
        let inverse = base.inverse();
        for (name, body, in_body) in &self.links {
            transforms.push(frame(&self.base_link, name, &(inverse * self.poses[*body] * in_body)));
        }
        self.tf.log_with_meta(&FrameTransforms { transforms }, meta());
        log(&self.joints, json!({"name": JOINT_NAMES, "position": t.q, "velocity": t.qd, "effort": t.tau}));
        log(&self.base, json!({"position": t.position, "velocity": t.velocity, "orientation": t.orientation, "forward_speed": t.forward_speed, "source": "estimate"}));
        log(&self.estimate, json!({"position": t.position, "velocity": t.velocity, "contact_trust": t.contact_trust, "incline_deg": t.incline_deg}));
        log(&self.gait, json!({"phase": s.phase, "gait": t.gait, "speed_command": t.speed_command}));
        log(&self.mpc, json!({"solve_time_ms": t.mpc_ms}));
    }
}

/// Checks that `path` can be recorded to: a new `.mcap` or `.jsonl` file.
pub fn check_path(path: &Path) -> Result<(), String> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("mcap") | Some("jsonl") => {}
        _ => return Err(format!("{}: a recording is a .mcap or .jsonl file", path.display())),
    }
    if path.exists() {
        return Err(format!("{}: the file exists; choose another name", path.display()));
    }
    Ok(())
}

/// Starts the recorder thread on `path`, reading `samples` until `stop` is set and the ring is empty.
pub fn start(path: PathBuf, model: &RobotModel, settings: &serde_json::Value, mut samples: rtrb::Consumer<LoopSample>, stop: Arc<AtomicBool>) -> Result<JoinHandle<Result<u64, String>>, String> {
    check_path(&path)?;
    let settings = json!({ "settings": settings });
    let mut sink = if path.extension().and_then(|e| e.to_str()) == Some("mcap") {
        let mcap = McapSink::new(&path, model)?;
        mcap.settings.log_with_meta(settings.to_string().as_bytes(), PartialMetadata::with_log_time(0));
        Sink::Mcap(Box::new(mcap))
    } else {
        let mut w = BufWriter::new(File::create_new(&path).map_err(|e| format!("{}: {e}", path.display()))?);
        writeln!(w, "{settings}").map_err(|e| format!("{}: {e}", path.display()))?;
        Sink::Json(w)
    };
    std::thread::Builder::new()
        .name("quadgait-record".into())
        .spawn(move || {
            let mut written = 0u64;
            loop {
                let mut any = false;
                while let Ok(sample) = samples.pop() {
                    any = true;
                    written += 1;
                    let ns = (sample.telemetry.time * 1e9) as u64;
                    match &mut sink {
                        Sink::Json(w) => {
                            serde_json::to_writer(&mut *w, &sample).map_err(|e| format!("{}: {e}", path.display()))?;
                            w.write_all(b"\n").map_err(|e| format!("{}: {e}", path.display()))?;
                        }
                        Sink::Mcap(m) => m.write(&sample, ns),
                    }
                }
                if !any {
                    if stop.load(Ordering::Acquire) {
                        break;
                    }
                    std::thread::sleep(Duration::from_millis(10));
                }
            }
            match sink {
                Sink::Json(mut w) => w.flush().map_err(|e| format!("{}: {e}", path.display()))?,
                Sink::Mcap(m) => m.writer.close().map(|_| ()).map_err(|e| format!("{}: {e}", path.display()))?,
            }
            Ok(written)
        })
        .map_err(|e| format!("recorder thread: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A `.jsonl` recording: the settings first, then every sample the ring held, in order.
    #[test]
    fn a_jsonl_recording_holds_the_settings_then_every_period() {
        let path = std::env::temp_dir().join(format!("quadgait-record-{}.jsonl", std::process::id()));
        let _ = std::fs::remove_file(&path);
        let (mut ring, samples) = rtrb::RingBuffer::<LoopSample>::new(16);
        let stop = Arc::new(AtomicBool::new(false));
        let settings = json!({"runtime": {"period": 0.002}});
        let recorder = start(path.clone(), &RobotModel::go2(), &settings, samples, stop.clone()).unwrap();
        for i in 0..3 {
            let telemetry = Telemetry { time: f64::from(i) * 0.002, ..Telemetry::default() };
            ring.push(LoopSample { phase: Phase::Balance, period_ms: 2.0, compute_ms: 0.1, overruns: 0, state_age_ms: 0.5, telemetry }).unwrap();
        }
        stop.store(true, Ordering::Release);
        assert_eq!(recorder.join().unwrap().unwrap(), 3);
        let text = std::fs::read_to_string(&path).unwrap();
        let lines: Vec<serde_json::Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(lines.len(), 4, "{text}");
        assert_eq!(lines[0], json!({"settings": settings}));
        let times: Vec<f64> = lines[1..].iter().map(|l| l["telemetry"]["time"].as_f64().unwrap()).collect();
        assert_eq!(times, [0.0, 0.002, 0.004]);
        let _ = std::fs::remove_file(&path);
    }
}
