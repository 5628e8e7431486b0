//! One settings document for everything that runs a robot or a study: the runtime, the controller,
//! the estimator, the gait policy, and the plant with its sensors. A TOML file (`--config FILE`) or,
//! from Python, keyword arguments, with one section per part:
//!
//! | section        | type                                   | read by                           |
//! |----------------|----------------------------------------|-----------------------------------|
//! | `[runtime]`    | [`RuntimeConfig`] (without its controller and estimator) | the daemon       |
//! | `[controller]` | [`ControllerConfig`]                   | the daemon and every study        |
//! | `[estimator]`  | [`EstimatorConfig`]                    | the daemon and every study        |
//! | `[policy]`     | [`PolicySettings`]                     | the daemon and the strategy runs  |
//! | `[plant]`      | [`SimConfig`]                          | every study and sim-serve         |
//! | `[sensors]`    | [`SensorConfig`]                       | every study and sim-serve         |
//! | `[engine]`     | [`EngineSettings`]                     | every study                       |
//!
//! A document is laid over the defaults of the command that reads it (the daemon's controller is not a
//! study's): every field it leaves out keeps the command's value, which comes from Rust (nothing is
//! copied into the file). Values per gait are tables keyed by gait name (`[controller.swing.laws]`),
//! the motors tables keyed by joint (`[plant.actuators.motors.calf]`). An unknown section or field, or
//! a value of the wrong type, is refused with the file, line and field; a value that cannot work is
//! refused by the section's `validate` with the field. The command-line options a command has for a
//! setting apply after the document. A section that the command reading the document does not use is
//! named on the command's standard error (a daemon's document may carry its sim-serve's plant).

use std::path::Path;

use quadgait_control::ControllerConfig;
use quadgait_estimation::EstimatorConfig;
use quadgait_gait_core::SelectorConfig;
use quadgait_runtime::{PreviewConfig, RuntimeConfig};
use quadgait_sim_rapier::SimConfig;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

pub use crate::error::SettingsError;
use crate::physics::Engine;
use crate::robot_sensors::SensorConfig;
use crate::trial::TrialConfig;

/// How a gait policy that reads maps chooses: its selector's hysteresis and dwell, and how the
/// `lookahead` policy reads a height scan.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PolicySettings {
    /// The selector of the `adaptive` and `lookahead` policies.
    pub selector: SelectorConfig,
    /// How `lookahead` reads the scan.
    pub preview: PreviewConfig,
}

impl PolicySettings {
    /// Checks every value; the error names the field (`policy.…`).
    pub fn validate(&self) -> Result<(), String> {
        let s = &self.selector;
        for (name, v) in [("incline_margin", s.incline_margin), ("speed_margin", s.speed_margin), ("min_dwell", s.min_dwell)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("policy.selector.{name}: {v} is not a finite non-negative number"));
            }
        }
        self.preview.validate().map_err(|e| format!("policy.{e}"))
    }
}

/// The physics engine a study's plant runs on. Laid over a trial first: the engine's own step and
/// friction ([`TrialConfig::on_engine`]) are then the base that `[plant]` and the command line adjust
/// (`[plant] friction` is the world's μ on either engine).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EngineSettings {
    /// `rapier` (default) or `mujoco`.
    pub name: Engine,
}

/// The sections a document may have, in the order of the table above.
pub const SECTIONS: [&str; 7] = ["runtime", "controller", "estimator", "policy", "plant", "sensors", "engine"];

/// A document's sections, read once strictly (each section type refuses a field it does not have),
/// so that an unknown field or a wrong type is refused with its line. A key that is not a section is
/// refused by [`unknown_section`] (a sweep file's grid keys are its reader's).
#[derive(Deserialize)]
#[allow(dead_code)] // read for the errors it gives; the values come from `Settings::section`
struct Shape {
    runtime: Option<RuntimeConfig>,
    controller: Option<ControllerConfig>,
    estimator: Option<EstimatorConfig>,
    policy: Option<PolicySettings>,
    plant: Option<SimConfig>,
    sensors: Option<SensorConfig>,
    engine: Option<EngineSettings>,
}

/// The document `text` as a table, its sections checked against their types (an error with its
/// line and table).
fn checked_sections(text: &str, source: &str) -> Result<toml::Table, SettingsError> {
    toml::from_str::<Shape>(text).map_err(|e| located(e, text, source))?;
    toml::from_str(text).map_err(|e| located(e, text, source))
}

/// The first key of `table` that is not a section, and why it is refused.
fn unknown_section(table: &toml::Table) -> Option<(String, String)> {
    let key = table.keys().find(|k| !SECTIONS.contains(&k.as_ref()))?;
    let expected: Vec<String> = SECTIONS.iter().map(|s| format!("`{s}`")).collect();
    Some((key.clone(), format!("unknown section `{key}`, expected one of {}", expected.join(", "))))
}

/// The line of `text` on which top-level `key` is set or its table begins.
fn line_of_key(text: &str, key: &str) -> Option<usize> {
    text.lines().position(|l| {
        let l = l.trim_start();
        let rest = l.strip_prefix("[[").or_else(|| l.strip_prefix('[')).unwrap_or(l).trim_start();
        rest.strip_prefix(key).is_some_and(|r| r.trim_start().starts_with(['=', '.', ']']))
    }).map(|i| i + 1)
}

/// A settings document, as written: the sections and fields it sets. [`Settings::default`] sets none.
/// Two documents are equal when they set the same (wherever they came from).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(into = "toml::Table", try_from = "toml::Table")]
pub struct Settings {
    table: toml::Table,
    source: String,
}

impl PartialEq for Settings {
    fn eq(&self, other: &Settings) -> bool {
        self.table == other.table
    }
}

impl From<Settings> for toml::Table {
    fn from(s: Settings) -> toml::Table {
        s.table
    }
}

impl TryFrom<toml::Table> for Settings {
    type Error = SettingsError;
    /// Checks a document embedded in another file (a results file's header, a study's JSON).
    fn try_from(table: toml::Table) -> Result<Settings, SettingsError> {
        Settings::from_table(table, "settings")
    }
}

impl Settings {
    /// Reads and checks the document in `path`.
    pub fn load(path: &Path) -> Result<Settings, SettingsError> {
        let text = std::fs::read_to_string(path).map_err(|e| SettingsError { file: path.display().to_string(), line: None, reason: e.to_string() })?;
        Settings::parse(&text, &path.display().to_string())
    }

    /// Checks the document `text`, read from `source` (the name errors give).
    pub fn parse(text: &str, source: &str) -> Result<Settings, SettingsError> {
        let table = checked_sections(text, source)?;
        if let Some((key, reason)) = unknown_section(&table) {
            return Err(SettingsError { file: source.into(), line: line_of_key(text, &key), reason });
        }
        Ok(Settings { table, source: source.into() })
    }

    /// The sections of a document that has keys of its own besides them (a sweep file's grid, which
    /// its reader checks), checked; the other keys are left to that reader.
    pub fn parse_sections(text: &str, source: &str) -> Result<Settings, SettingsError> {
        let mut table = checked_sections(text, source)?;
        table.retain(|k, _| SECTIONS.contains(&k));
        Ok(Settings { table, source: source.into() })
    }

    /// Checks the sections of `table` (e.g. from Python's keyword arguments), from `source`.
    pub fn from_table(table: toml::Table, source: &str) -> Result<Settings, SettingsError> {
        let settings = Settings { table, source: source.into() };
        if let Some((_, reason)) = unknown_section(&settings.table) {
            return Err(settings.error(reason));
        }
        Shape::deserialize(toml::Value::Table(settings.table.clone())).map_err(|e| settings.error(table_error(&e)))?;
        Ok(settings)
    }

    /// This document with the sections of `over` laid over it (tables merge key by key, anything
    /// else replaces), checked; errors name `source`.
    pub fn laid_under(&self, over: &toml::Table, source: &str) -> Result<Settings, SettingsError> {
        let mut table = self.table.clone();
        merge(&mut table, over);
        Settings::from_table(table, source)
    }

    /// What the settings came from.
    pub fn source(&self) -> &str {
        &self.source
    }

    /// Whether the document sets nothing.
    pub fn is_empty(&self) -> bool {
        self.table.is_empty()
    }

    /// The sections the document has, in [`SECTIONS`] order.
    pub fn sections(&self) -> Vec<&'static str> {
        SECTIONS.into_iter().filter(|s| self.table.contains_key(*s)).collect()
    }

    /// The sections the document has that a command reading only `used` leaves alone.
    pub fn unused(&self, used: &[&str]) -> Vec<&'static str> {
        self.sections().into_iter().filter(|s| !used.contains(s)).collect()
    }

    /// A line for a command's standard error naming the sections it does not use, if any.
    pub fn unused_note(&self, command: &str, used: &[&str]) -> Option<String> {
        let unused = self.unused(used);
        (!unused.is_empty()).then(|| {
            let list: Vec<String> = unused.iter().map(|s| format!("[{s}]")).collect();
            format!("note: {}: {} not used by {command} (it reads {})", self.source, list.join(", "), used.iter().map(|s| format!("[{s}]")).collect::<Vec<_>>().join(", "))
        })
    }

    /// `base` with the document's `section` laid over it.
    fn section<T: Serialize + DeserializeOwned + Clone>(&self, section: &str, base: &T) -> Result<T, SettingsError> {
        let Some(over) = self.table.get(section) else {
            return Ok(base.clone());
        };
        let mut merged = toml::Table::try_from(base).map_err(|e| self.error(format!("[{section}]: the defaults do not serialise: {e}")))?;
        match over {
            toml::Value::Table(over) => merge(&mut merged, over),
            _ => return Err(self.error(format!("{section}: is not a table"))),
        }
        toml::Value::Table(merged).try_into().map_err(|e: toml::de::Error| self.error(format!("[{section}]: {}", e.message().trim())))
    }

    fn error(&self, reason: String) -> SettingsError {
        SettingsError { file: self.source.clone(), line: None, reason }
    }

    /// The runtime a daemon runs: `base` (the command's defaults, its controller and estimator
    /// included) with `[runtime]`, `[controller]` and `[estimator]` laid over it, validated.
    pub fn runtime(&self, base: &RuntimeConfig) -> Result<RuntimeConfig, SettingsError> {
        let mut runtime = self.section("runtime", base)?;
        runtime.controller = self.section("controller", &base.controller)?;
        runtime.estimator = self.section("estimator", &base.estimator)?;
        runtime.validate().map_err(|e| self.error(e))?;
        Ok(runtime)
    }

    /// The gait policy's settings: the defaults with `[policy]` laid over them, validated.
    pub fn policy(&self) -> Result<PolicySettings, SettingsError> {
        let policy = self.section("policy", &PolicySettings::default())?;
        policy.validate().map_err(|e| self.error(e))?;
        Ok(policy)
    }

    /// The simulator of a plant: `base` with `[plant]` laid over it, validated.
    pub fn plant(&self, base: &SimConfig) -> Result<SimConfig, SettingsError> {
        let plant = self.section("plant", base)?;
        plant.validate().map_err(|e| self.error(format!("plant.{}", strip(&e.to_string(), "simulator setting "))))?;
        if plant.actuators.kind != base.actuators.kind {
            return Err(self.error(format!(
                "plant.actuators.kind: `{}` is not the world this run is in (`{}`): the world is chosen by the command's --actuators (Python: actuators=), and this section tunes it",
                plant.actuators.kind, base.actuators.kind
            )));
        }
        Ok(plant)
    }

    /// A plant's sensors: `base` with `[sensors]` laid over it, validated.
    pub fn sensors(&self, base: &SensorConfig) -> Result<SensorConfig, SettingsError> {
        let sensors = self.section("sensors", base)?;
        sensors.validate().map_err(|e| self.error(e.to_string()))?;
        Ok(sensors)
    }

    /// This document with the command line's engine and friction laid over it (`[engine] name`,
    /// `[plant] friction`), where given.
    pub fn with_engine(&self, engine: Option<Engine>, friction: Option<f64>) -> Result<Settings, SettingsError> {
        let mut over = toml::Table::new();
        if let Some(engine) = engine {
            over.insert("engine".into(), toml::Value::Table(toml::Table::from_iter([("name".to_string(), toml::Value::String(engine.name().into()))])));
        }
        if let Some(mu) = friction {
            over.insert("plant".into(), toml::Value::Table(toml::Table::from_iter([("friction".to_string(), toml::Value::Float(mu))])));
        }
        let source = if self.source.is_empty() { Settings::COMMAND_LINE.to_string() } else { self.source.clone() };
        self.laid_under(&over, &source)
    }

    /// The source of settings given on the command line only ([`Settings::with_engine`] over none).
    pub const COMMAND_LINE: &'static str = "the command line";

    /// The file the settings came from, if they came from one (not only from the command line).
    pub fn document(&self) -> Option<&str> {
        (!self.source.is_empty() && self.source != Settings::COMMAND_LINE && !self.is_empty()).then_some(self.source.as_str())
    }

    /// Lays the document over a study's trial: `[engine]` first (the engine's step and friction), then
    /// `[controller]`, `[estimator]`, `[plant]` and `[sensors]` over its controller, estimator,
    /// simulator and sensors, each validated.
    pub fn apply_to_trial(&self, trial: &mut TrialConfig) -> Result<(), SettingsError> {
        if self.table.contains_key("engine") {
            let engine = self.section("engine", &EngineSettings { name: trial.engine })?;
            if !engine.name.available() {
                return Err(self.error(format!("engine.name: this build has no {} engine: build with the `mujoco` feature (scripts/mujoco cargo build --release --features mujoco)", engine.name)));
            }
            *trial = trial.clone().on_engine(engine.name);
        }
        trial.controller = self.section("controller", &trial.controller)?;
        trial.controller.validate().map_err(|e| self.error(format!("controller.{}: {}", e.field, e.reason)))?;
        trial.estimator = self.section("estimator", &trial.estimator)?;
        trial.estimator.validate().map_err(|e| self.error(e.to_string()))?;
        trial.sim = self.plant(&trial.sim)?;
        trial.sensors = self.sensors(&trial.sensors)?;
        Ok(())
    }

    /// The settings a study's trials run with in the world of `actuators` on `state`: a trial's
    /// defaults with `[controller]`, `[estimator]`, `[plant]` and `[sensors]` laid over them; an error
    /// before any trial runs if one cannot work.
    pub fn study(&self, actuators: quadgait_sim_rapier::Actuators, state: crate::StateSource) -> Result<StudySettings, SettingsError> {
        let mut trial = TrialConfig::new(quadgait_gait_core::GaitId::Trot, 1.0, quadgait_model::TerrainSpec::Flat).with_actuators(actuators).with_state(state);
        self.apply_to_trial(&mut trial)?;
        Ok(StudySettings::of(&trial))
    }

    /// The sections a study reads.
    pub const STUDY: [&'static str; 5] = ["controller", "estimator", "plant", "sensors", "engine"];
    /// The sections a strategy run (a study that chooses its gaits) reads.
    pub const STRATEGY: [&'static str; 6] = ["controller", "estimator", "policy", "plant", "sensors", "engine"];
    /// The sections the daemon reads.
    pub const DAEMON: [&'static str; 4] = ["runtime", "controller", "estimator", "policy"];
    /// The sections a simulator serving the robot's interface reads.
    pub const PLANT: [&'static str; 2] = ["plant", "sensors"];
}

/// The settings a study's trials run with, resolved (the command's defaults with the document laid
/// over them): what a result file embeds so that it says what produced it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySettings {
    /// The physics engine of the plant (left out of files for Rapier, so that a result written before
    /// the choice existed reads, and resumes, as Rapier's).
    #[serde(default, skip_serializing_if = "crate::physics::Engine::is_rapier")]
    pub engine: crate::physics::Engine,
    /// The controller.
    pub controller: ControllerConfig,
    /// The estimator.
    pub estimator: EstimatorConfig,
    /// The plant's simulator and motors.
    pub plant: SimConfig,
    /// The plant's sensors.
    pub sensors: SensorConfig,
}

impl StudySettings {
    /// The settings of `trial`.
    pub fn of(trial: &TrialConfig) -> StudySettings {
        StudySettings { engine: trial.engine, controller: trial.controller, estimator: trial.estimator, plant: trial.sim, sensors: trial.sensors }
    }
}

fn strip<'a>(text: &'a str, prefix: &str) -> &'a str {
    text.strip_prefix(prefix).unwrap_or(text)
}

/// Lays `over` over `base`: tables merge key by key, anything else replaces.
fn merge(base: &mut toml::Table, over: &toml::Table) {
    for (key, value) in over {
        match (base.get_mut(key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(o)) => merge(b, o),
            _ => {
                base.insert(key.clone(), value.clone());
            }
        }
    }
}

/// A TOML error in a table without its text (keyword arguments): the message, after the table it
/// is in (`[controller.swing]: unknown field …`).
fn table_error(e: &toml::de::Error) -> String {
    let text = e.to_string();
    let message = text.lines().next().unwrap_or_default().trim().to_string();
    match text.lines().find_map(|l| l.trim().strip_prefix("in `").and_then(|r| r.strip_suffix('`'))) {
        Some(path) => format!("[{path}]: {message}"),
        None => message,
    }
}

/// A TOML error in `text` from `source`: its line, and the table it is in.
fn located(e: toml::de::Error, text: &str, source: &str) -> SettingsError {
    let line = e.span().map(|s| text[..s.start.min(text.len())].matches('\n').count() + 1);
    let section = line.and_then(|l| section_of_line(text, l));
    let message = e.message().trim().to_string();
    SettingsError { file: source.into(), line, reason: section.map(|s| format!("[{s}]: {message}")).unwrap_or(message) }
}

/// The table header (`[a.b]`) in force at `line` of `text`, if any.
fn section_of_line(text: &str, line: usize) -> Option<String> {
    text.lines().take(line).filter_map(|l| {
        let l = l.trim();
        let inner = l.strip_prefix("[[").and_then(|r| r.split("]]").next()).or_else(|| l.strip_prefix('[').and_then(|r| r.split(']').next()))?;
        Some(inner.trim().to_string())
    }).last()
}
