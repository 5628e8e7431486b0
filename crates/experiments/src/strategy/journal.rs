//! The finished runs of a strategy experiment on one course, one JSON line each, appended the moment a
//! run ends (`<course>.runs.jsonl` beside the table), so that an interrupted experiment resumes with
//! every finished run kept. The header holds everything the runs depend on (course, speeds, seed,
//! sensing, methods, maps); a journal of another experiment is replaced, never mixed in. Only the
//! figure's runs keep their 20 ms samples.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use super::{CourseOutcome, CourseSample, Method, StrategyMaps, StrategyPlan};
use crate::error::ExperimentError;
use crate::jsonl::{read_jsonl, JsonlWriter};

const FORMAT: &str = "quadgait-strategy-runs";
// 3: runs carry `late` (changes dropped before a corner); a journal of 2 lacks it and is replaced.
const VERSION: u32 = 3;
const KIND: &str = "quadgait strategy runs file";

/// What the runs of one experiment depend on.
#[derive(Serialize)]
struct Header<'a> {
    format: &'static str,
    version: u32,
    course: &'a super::Course,
    speeds: &'a [f64],
    seed: u64,
    sensing: String,
    actuators: quadgait_harness::Actuators,
    state: quadgait_harness::StateSource,
    methods: Vec<String>,
    map: &'a quadgait_gait_core::GaitMap,
    wang: &'a [(f64, Vec<(f64, quadgait_gait_core::GaitId)>)],
    incline: Option<&'a quadgait_gait_core::InclineMap>,
    policy: &'a quadgait_harness::PolicySettings,
    settings: quadgait_harness::StudySettings,
}

/// One finished run: method and run index, its outcome and (for the figure's run) its samples.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct Line {
    method: usize,
    run: usize,
    outcome: CourseOutcome,
    samples: Vec<CourseSample>,
}

#[derive(Serialize)]
struct LineRef<'a> {
    method: usize,
    run: usize,
    outcome: &'a CourseOutcome,
    samples: &'a [CourseSample],
}

/// An open journal: the runs it already holds and the file that takes new ones.
pub struct RunJournal {
    done: HashMap<(usize, usize), CourseOutcome>,
    writer: Mutex<JsonlWriter>,
    figure_run: usize,
    path: PathBuf,
}

impl RunJournal {
    /// Opens (resuming) or starts the journal at `path` for the runs of `methods` under `plan`.
    pub fn open(path: &Path, maps: &StrategyMaps, methods: &[Method], plan: &StrategyPlan) -> Result<RunJournal, ExperimentError> {
        let speeds = plan.speeds();
        let header = Header {
            format: FORMAT,
            version: VERSION,
            course: &plan.course,
            speeds: &speeds,
            seed: plan.seed,
            sensing: format!("{:?}", plan.sensing),
            actuators: plan.actuators,
            state: plan.state,
            methods: methods.iter().map(Method::to_string).collect(),
            map: &maps.map,
            wang: &maps.wang,
            incline: maps.incline.as_ref(),
            policy: &maps.policy,
            settings: plan.resolved_settings().map_err(|e| ExperimentError::Trial(e.into()))?,
        };
        let expected = serde_json::to_value(&header).expect("a header serialises");
        let figure_run = super::figure_run(&speeds);
        let check = |h: &serde_json::Value| match (h["format"].as_str(), h["version"].as_u64()) {
            (Some(FORMAT), Some(v)) if v == u64::from(VERSION) => Ok(()),
            (Some(FORMAT), v) => Err(format!("version {v:?} (this quadgait reads {VERSION})")),
            _ => Err(format!("format {}", h["format"])),
        };
        if path.exists() {
            let file = read_jsonl::<serde_json::Value, Line>(path, KIND, check)?;
            if file.header == expected {
                let done = file.records.into_iter().map(|l| ((l.method, l.run), CourseOutcome { samples: l.samples, ..l.outcome })).collect();
                let writer = JsonlWriter::append_to(path, file.valid_len)?;
                return Ok(RunJournal { done, writer: Mutex::new(writer), figure_run, path: path.to_path_buf() });
            }
            // The runs of another experiment (another map, seed or speeds): start again.
            std::fs::remove_file(path).map_err(|source| ExperimentError::Io { path: path.to_path_buf(), source })?;
        }
        let writer = JsonlWriter::create(path, &header)?;
        Ok(RunJournal { done: HashMap::new(), writer: Mutex::new(writer), figure_run, path: path.to_path_buf() })
    }

    /// The outcome of run `run` of method `method`, if it finished before.
    pub fn finished(&self, method: usize, run: usize) -> Option<&CourseOutcome> {
        self.done.get(&(method, run))
    }

    /// Appends a run that just finished.
    pub fn record(&self, method: usize, run: usize, outcome: &CourseOutcome) -> Result<(), ExperimentError> {
        // The outcome serialises without its samples; the figure's run writes them beside it.
        let samples: &[CourseSample] = if run == self.figure_run { &outcome.samples } else { &[] };
        let line = LineRef { method, run, outcome, samples };
        let mut writer = self.writer.lock().map_err(|_| ExperimentError::Io { path: self.path.clone(), source: std::io::Error::other("a writer panicked") })?;
        Ok(writer.append(&line)?)
    }
}
