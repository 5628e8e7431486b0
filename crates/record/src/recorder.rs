//! The recorder itself.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::sync::Arc;

use foxglove::messages::{ArrowPrimitive, Color, CubePrimitive, FrameTransform, FrameTransforms, Log, Pose, Quaternion, SceneEntity, SceneUpdate, Timestamp, Vector3 as FoxVector3};
use foxglove::{Channel, Context, McapWriteOptions, McapWriterHandle, PartialMetadata, RawChannel, Schema};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use quadgait_model::{Ground, RobotModel, Terrain};
use serde_json::json;

use quadgait_harness::TrialRun;

/// How a recording samples.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecorderOptions {
    /// Samples per second of simulated time (Hz; the MPC and events are logged as they happen).
    /// Default 100.
    pub sample_hz: f64,
}

impl Default for RecorderOptions {
    fn default() -> Self {
        RecorderOptions { sample_hz: 100.0 }
    }
}

/// Why a recording could not be made.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file cannot be created.
    #[error("{path}: {reason}")]
    File {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
    /// The recording's settings are invalid.
    #[error("recording settings: {0}")]
    Options(String),
    /// The live server could not start.
    #[error("live server: {0}")]
    Live(String),
}

fn schema_for(name: &str) -> Schema {
    // A permissive JSON schema: Foxglove needs one to type a JSON channel's fields; the fields are in the docs.
    Schema::new(name, "jsonschema", format!(r#"{{"title":"{name}","type":"object"}}"#).into_bytes())
}

fn fox_vec(v: &Vector3<f64>) -> FoxVector3 {
    FoxVector3 { x: v.x, y: v.y, z: v.z }
}

fn fox_quat(q: &UnitQuaternion<f64>) -> Quaternion {
    Quaternion { x: q.i, y: q.j, z: q.k, w: q.w }
}

fn fox_pose(p: &Isometry3<f64>) -> Pose {
    Pose { position: Some(fox_vec(&p.translation.vector)), orientation: Some(fox_quat(&p.rotation)) }
}

/// Logs a run's channels to the sinks of a Foxglove context (an MCAP file and/or a live server).
pub struct Recorder {
    ctx: Arc<Context>,
    writer: Option<McapWriterHandle<BufWriter<File>>>,
    path: Option<std::path::PathBuf>,
    tf: Channel<FrameTransforms>,
    terrain: Channel<SceneUpdate>,
    contacts: Channel<SceneUpdate>,
    events: Channel<Log>,
    joints: Arc<RawChannel>,
    base: Arc<RawChannel>,
    feet: Arc<RawChannel>,
    gait: Arc<RawChannel>,
    mpc: Arc<RawChannel>,
    metrics: Arc<RawChannel>,
    estimate: Arc<RawChannel>,
    summary: Arc<RawChannel>,
    /// Every URDF link but the base: (name, body index, pose in that body's frame).
    links: Vec<(String, usize, Isometry3<f64>)>,
    base_link: String,
    joint_names: Vec<String>,
    every: u64,
    ticks: u64,
    /// Added to every log time (ns): 0 for files, the wall clock at the start for the live view.
    time_offset: u64,
    last_action: Option<String>,
    mpc_solves: u64,
    terrain_logged: bool,
    fall_logged: bool,
}

impl Recorder {
    /// A recorder on `ctx` (whose sinks receive everything) for `model` on `terrain`.
    pub fn new(ctx: Arc<Context>, model: &RobotModel, options: RecorderOptions, time_offset: u64) -> Result<Recorder, RecordError> {
        if !(options.sample_hz.is_finite() && options.sample_hz > 0.0 && options.sample_hz <= 1000.0) {
            return Err(RecordError::Options(format!("sample_hz: {} Hz is outside (0, 1000]", options.sample_hz)));
        }
        let raw = |topic: &str, name: &str| {
            ctx.channel_builder(topic).message_encoding("json").schema(schema_for(name)).build_raw().map_err(|e| RecordError::Options(e.to_string()))
        };
        let links = model.links_below_base();
        Ok(Recorder {
            tf: ctx.channel_builder("/tf").build::<FrameTransforms>(),
            terrain: ctx.channel_builder("/terrain").build::<SceneUpdate>(),
            contacts: ctx.channel_builder("/contact_forces").build::<SceneUpdate>(),
            events: ctx.channel_builder("/events").build::<Log>(),
            joints: raw("/joint_states", "quadgait.JointStates")?,
            base: raw("/base", "quadgait.BaseState")?,
            feet: raw("/feet", "quadgait.Feet")?,
            gait: raw("/gait", "quadgait.Gait")?,
            mpc: raw("/mpc", "quadgait.Mpc")?,
            metrics: raw("/metrics", "quadgait.Metrics")?,
            estimate: raw("/estimate", "quadgait.Estimate")?,
            summary: raw("/summary", "quadgait.Summary")?,
            ctx,
            writer: None,
            path: None,
            links,
            base_link: model.bodies[0].name.clone(),
            joint_names: model.joints.iter().map(|j| j.name.clone()).collect(),
            every: ((1.0 / options.sample_hz) / 0.001).round().max(1.0) as u64,
            ticks: 0,
            time_offset,
            last_action: None,
            mpc_solves: 0,
            terrain_logged: false,
            fall_logged: false,
        })
    }

    /// A recorder writing to a new MCAP file at `path` (it refuses to overwrite one).
    pub fn to_file(path: &Path, model: &RobotModel, options: RecorderOptions) -> Result<Recorder, RecordError> {
        let file_error = |reason: String| RecordError::File { path: path.display().to_string(), reason };
        if path.extension().and_then(|e| e.to_str()) != Some("mcap") {
            return Err(file_error("a recording must be a .mcap file".into()));
        }
        if path.exists() {
            return Err(file_error("the file exists; choose another name".into()));
        }
        let ctx = Context::new();
        let writer = ctx
            .mcap_writer_with_options(McapWriteOptions::default().compression(Some(foxglove::McapCompression::Zstd)))
            .create_new_buffered_file(path)
            .map_err(|e| file_error(e.to_string()))?;
        let mut recorder = Recorder::new(ctx, model, options, 0)?;
        recorder.writer = Some(writer);
        recorder.path = Some(path.to_path_buf());
        Ok(recorder)
    }

    /// The context, for adding sinks (a live server).
    pub fn context(&self) -> &Arc<Context> {
        &self.ctx
    }

    fn meta(&self, t: f64) -> PartialMetadata {
        PartialMetadata::with_log_time(self.time_offset + (t.max(0.0) * 1e9).round() as u64)
    }

    fn stamp(&self, t: f64) -> Timestamp {
        let ns = self.time_offset + (t.max(0.0) * 1e9).round() as u64;
        Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
    }

    fn json(&self, channel: &RawChannel, t: f64, value: serde_json::Value) {
        channel.log_with_meta(value.to_string().as_bytes(), self.meta(t));
    }

    /// Logs an event on `/events`.
    pub fn event(&self, t: f64, message: &str) {
        let log = Log { timestamp: Some(self.stamp(t)), level: 2, message: message.to_string(), name: "quadgait".into(), file: String::new(), line: 0 };
        self.events.log_with_meta(&log, self.meta(t));
    }

    fn log_terrain(&mut self, terrain: &Terrain) {
        let cubes = terrain
            .segments()
            .iter()
            .map(|s| {
                let (dx, dz) = (s.x1 - s.x0, s.z1() - s.z0);
                let rotation = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -s.angle);
                let centre = Vector3::new(s.x0 + 0.5 * dx, 0.0, s.z0 + 0.5 * dz) + rotation * Vector3::new(0.0, 0.0, -0.05);
                CubePrimitive {
                    pose: Some(fox_pose(&Isometry3::from_parts(centre.into(), rotation))),
                    size: Some(FoxVector3 { x: dx.hypot(dz), y: terrain.width(), z: 0.1 }),
                    color: Some(Color { r: 0.6, g: 0.55, b: 0.45, a: 1.0 }),
                }
            })
            .collect();
        let entity = SceneEntity { timestamp: Some(self.stamp(0.0)), frame_id: "world".into(), id: "terrain".into(), frame_locked: true, cubes, ..Default::default() };
        self.terrain.log_with_meta(&SceneUpdate { deletions: Vec::new(), entities: vec![entity] }, self.meta(0.0));
        self.terrain_logged = true;
    }

    /// Records the run's state after a tick: offer every tick; samples are kept at the rate, and always
    /// on the `last` tick, so a recording ends on the run's final state.
    pub fn tick(&mut self, run: &TrialRun, last: bool) {
        let t = run.sim().state().time;
        if !self.terrain_logged {
            self.log_terrain(run.sim().terrain());
        }
        self.log_events(run, t);
        self.ticks += 1;
        if !(self.ticks - 1).is_multiple_of(self.every) && !last {
            return;
        }
        self.log_transforms(run, t);
        self.log_contact_forces(run, t);
        self.log_state(run, t);
    }

    /// What is logged as it happens: transitions started and finished, the fall, each MPC solve.
    fn log_events(&mut self, run: &TrialRun, t: f64) {
        let scheduler = run.controller().scheduler();
        let action = scheduler.action().map(|a| a.to_string());
        if action != self.last_action {
            match (&self.last_action, &action) {
                (Some(done), None) => self.event(t, &format!("transition {done} finished: {}", scheduler.gait())),
                (Some(done), Some(next)) => self.event(t, &format!("transition {done} finished, {next} started")),
                (None, Some(next)) => self.event(t, &format!("transition {next} started")),
                (None, None) => {}
            }
            self.last_action = action;
        }
        if let (Some(fall), false) = (run.fall(), self.fall_logged) {
            self.event(t, &format!("fall: {fall}"));
            self.fall_logged = true;
        }
        let stats = run.controller().stats();
        if stats.mpc_solves != self.mpc_solves {
            self.mpc_solves = stats.mpc_solves;
            let tel = run.controller().telemetry();
            self.json(&self.mpc, t, json!({"solve_time_ms": tel.mpc_time.as_secs_f64() * 1e3, "ok": tel.mpc_ok, "solves": stats.mpc_solves, "failures": stats.mpc_failures}));
        }
    }

    /// `/tf`: world → base, then base → every other link.
    fn log_transforms(&self, run: &TrialRun, t: f64) {
        let poses = run.sim().body_poses();
        let base_pose = poses[0];
        let stamp = self.stamp(t);
        let mut transforms = Vec::with_capacity(self.links.len() + 1);
        transforms.push(FrameTransform {
            timestamp: Some(stamp),
            parent_frame_id: "world".into(),
            child_frame_id: self.base_link.clone(),
            translation: Some(fox_vec(&base_pose.translation.vector)),
            rotation: Some(fox_quat(&base_pose.rotation)),
        });
        let base_inverse = base_pose.inverse();
        for (name, body, in_body) in &self.links {
            let relative = base_inverse * poses[*body] * in_body;
            transforms.push(FrameTransform {
                timestamp: Some(stamp),
                parent_frame_id: self.base_link.clone(),
                child_frame_id: name.clone(),
                translation: Some(fox_vec(&relative.translation.vector)),
                rotation: Some(fox_quat(&relative.rotation)),
            });
        }
        self.tf.log_with_meta(&FrameTransforms { transforms }, self.meta(t));
    }

    /// `/contact_forces`: an arrow per foot in contact, along its normal force.
    fn log_contact_forces(&self, run: &TrialRun, t: f64) {
        let contacts = run.sim().foot_contacts();
        let feet = run.sim().foot_positions();
        let model = run.sim().model();
        let arrows = (0..4)
            .filter(|&leg| contacts[leg].in_contact)
            .map(|leg| {
                let c = contacts[leg];
                let foot = feet[leg] - c.normal * model.legs[leg].foot_radius;
                let rotation = UnitQuaternion::rotation_between(&Vector3::x(), &c.normal).unwrap_or_else(UnitQuaternion::identity);
                ArrowPrimitive {
                    pose: Some(fox_pose(&Isometry3::from_parts(foot.into(), rotation))),
                    shaft_length: c.normal_force / 1000.0,
                    shaft_diameter: 0.01,
                    head_length: 0.02,
                    head_diameter: 0.025,
                    color: Some(Color { r: 0.9, g: 0.2, b: 0.2, a: 1.0 }),
                }
            })
            .collect();
        let entity = SceneEntity { timestamp: Some(self.stamp(t)), frame_id: "world".into(), id: "contact_forces".into(), arrows, ..Default::default() };
        self.contacts.log_with_meta(&SceneUpdate { deletions: Vec::new(), entities: vec![entity] }, self.meta(t));
    }

    /// The JSON channels: joints, base, feet, gait, metrics.
    fn log_state(&self, run: &TrialRun, t: f64) {
        let s = run.sim().state();
        let contacts = run.sim().foot_contacts();
        let feet = run.sim().foot_positions();
        let tel = run.controller().telemetry();
        let model = run.sim().model();
        let terrain = run.sim().terrain();
        let power = run.sim().motor_power();
        self.json(&self.joints, t, json!({
            "name": self.joint_names, "position": s.q, "velocity": s.qd, "effort": run.sim().applied_torques(),
            "electrical_power": power.map(|p| p.electrical), "copper_loss": power.map(|p| p.copper), "friction_loss": run.sim().friction_power(),
        }));
        let (roll, pitch, yaw) = s.roll_pitch_yaw();
        let rates = quadgait_metrics::euler_rates(roll, pitch, yaw, &s.base_angular_velocity);
        let q = s.base_orientation;
        self.json(&self.base, t, json!({
            "position": [s.base_position.x, s.base_position.y, s.base_position.z],
            "orientation": [q.i, q.j, q.k, q.w],
            "linear_velocity": [s.base_linear_velocity.x, s.base_linear_velocity.y, s.base_linear_velocity.z],
            "angular_velocity": [s.base_angular_velocity.x, s.base_angular_velocity.y, s.base_angular_velocity.z],
            "roll": roll, "pitch": pitch, "yaw": yaw, "roll_rate": rates.x, "pitch_rate": rates.y,
        }));
        let heights: Vec<f64> = (0..4).map(|l| terrain.foot_clearance(&feet[l], model.legs[l].foot_radius)).collect();
        self.json(&self.feet, t, json!({
            "height": heights,
            "scheduled_stance": tel.contacts.map(|c| c.is_stance()),
            "in_contact": contacts.map(|c| c.in_contact),
            "normal_force": contacts.map(|c| c.normal_force),
        }));
        let scheduler = run.controller().scheduler();
        let params = scheduler.params();
        let action = scheduler.action().map(|a| a.to_string());
        self.json(&self.gait, t, json!({
            "gait": scheduler.gait().name(), "gait_id": scheduler.gait().index(), "clock": scheduler.clock(),
            "duty_factor": params.duty_factor(), "phase": params.phase(),
            "fsm_state": scheduler.fsm().state().name(), "target": scheduler.fsm().target().name(),
            "action": action, "transition_progress": scheduler.transition_progress(),
        }));
        if let Some(e) = run.estimate() {
            let ground = e.ground;
            let truth_height = s.base_position.z - terrain.height(s.base_position.x, s.base_position.y);
            let (er, ep, ey) = e.orientation.euler_angles();
            self.json(&self.estimate, t, json!({
                "position": [e.position.x, e.position.y, e.position.z],
                "velocity": [e.velocity.x, e.velocity.y, e.velocity.z],
                "roll": er, "pitch": ep, "yaw": ey,
                "velocity_error": [e.velocity.x - s.base_linear_velocity.x, e.velocity.y - s.base_linear_velocity.y, e.velocity.z - s.base_linear_velocity.z],
                "height": e.position.z - quadgait_model::Ground::height(&ground, e.position.x, e.position.y), "true_height": truth_height,
                "incline": ground.incline, "cross_incline": ground.cross_incline, "slope": ground.slope(),
                "true_incline": terrain.incline(s.base_position.x, s.base_position.y),
                "contact_trust": e.contact_trust,
            }));
        }
        let m = run.metrics();
        let moved = m.distance > 0.0;
        self.json(&self.metrics, t, json!({
            "actuators": run.config.sim.actuators.kind.name(), "state": run.config.state.name(),
            "cot": if moved { m.cot } else { 0.0 }, "cot_electrical": if moved { m.cot_electrical } else { 0.0 }, "stb": m.stb,
            "energy": m.energy, "electrical_energy": m.motors.electrical_energy, "copper_energy": m.motors.copper_energy,
            "friction_energy": m.motors.friction_energy, "envelope_share": m.motors.envelope_share, "distance": m.distance,
            "joint_speed_peak": m.motors.joint_speed_peak, "joint_speed_p99": m.motors.joint_speed_p99,
        }));
    }

    /// Logs the summary and closes the file (the summary section and index are written then).
    pub fn finish(mut self, t: f64, summary: &impl serde::Serialize) -> Result<(), RecordError> {
        self.event(t, "end of run");
        self.json(&self.summary, t, serde_json::to_value(summary).unwrap_or(serde_json::Value::Null));
        if let Some(writer) = self.writer.take() {
            let path = self.path.as_ref().map_or_else(|| "recording".to_string(), |p| p.display().to_string());
            writer.close().map_err(|e| RecordError::File { path, reason: e.to_string() })?;
        }
        Ok(())
    }
}
