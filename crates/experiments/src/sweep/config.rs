//! What a sweep covers, read from TOML (unknown fields are rejected, not ignored).

use quadgait_gait_core::{GaitId, TerrainClass};
use quadgait_harness::{Actuators, Settings, StateSource, TrialConfig};
use quadgait_model::{Section, Sections, Terrain, TerrainSpec};
use serde::{Deserialize, Serialize};

/// The most trials one sweep may hold (the paper's sweep has 650; a million runs for days).
pub const MAX_TRIALS: usize = 1_000_000;

/// The slowest swept speed (m/s) whose crossing trials are repeated [`CROSSING_REPETITIONS`] times
/// ([`SweepConfig::crossings`]): from there on every gait falls at some corner trial, so a cell's
/// fallback is chosen on the counts of bad trials, and one trial per speed is too few to count.
pub const CROSSING_REPEATED_FROM: f64 = 1.5;

/// How often each crossing trial runs from [`CROSSING_REPEATED_FROM`] on (once below it).
pub const CROSSING_REPETITIONS: u32 = 3;

/// A sweep's grid and trial settings.
///
/// ```toml
/// speeds = [0.3, 0.5, 0.7]           # m/s, or: speed_min = 0.3, speed_max = 2.7, speed_step = 0.2
/// gaits = ["walk", "trot", "bound", "run", "trot-run"]
/// terrains = ["flat", "slope:12"]
/// repetitions = 5
/// duration = 5.0                     # evaluation window per trial (s)
/// seed = 0                           # base seed; each trial's seed derives from it and its key
/// actuators = "go2"                  # or "ideal" (docs/actuators.md)
/// state = "estimated"                # or "ground-truth" (docs/estimation.md)
///
/// [engine]                           # any section of a settings document (docs/settings.md),
/// name = "mujoco"                    # laid over every trial's defaults; "rapier" by default
///
/// [controller]
/// mu = 0.5
/// ```
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepConfig {
    /// Swept forward speeds (m/s). Default 0.3, 0.5, …, 2.7.
    #[serde(default = "default_speeds")]
    pub speeds: Vec<f64>,
    /// Gaits. Default all five.
    #[serde(default = "default_gaits")]
    pub gaits: Vec<GaitId>,
    /// Terrains. Default flat and slope:12.
    #[serde(default = "default_terrains", deserialize_with = "terrain_list")]
    pub terrains: Vec<TerrainSpec>,
    /// Repetitions per cell. Default 5.
    #[serde(default = "default_repetitions")]
    pub repetitions: u32,
    /// Evaluation window per trial (s). Default 5.
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// Base seed. Default 0.
    #[serde(default)]
    pub seed: u64,
    /// The robot's actuators. Default go2 in a TOML file; a results file written before the choice
    /// existed holds ideal-actuator trials and reads as ideal.
    #[serde(default = "results_before_actuators")]
    pub actuators: Actuators,
    /// Where the controller's state comes from. Default estimated in a TOML file; a results file
    /// written before the choice existed holds ground-truth trials and reads as ground truth.
    #[serde(default = "results_before_estimation")]
    pub state: StateSource,
    /// The settings document laid over every trial's defaults (`--config`; docs/settings.md). Default
    /// none; a results header records it when it sets anything.
    #[serde(default, skip_serializing_if = "Settings::is_empty")]
    pub settings: Settings,
}

/// What a results header without `state` was run with.
fn results_before_estimation() -> StateSource {
    StateSource::GroundTruth
}

/// What a results header without `actuators` was run with.
fn results_before_actuators() -> Actuators {
    Actuators::Ideal
}

fn default_speeds() -> Vec<f64> {
    (0..13).map(|i| ((3 + 2 * i) as f64) / 10.0).collect()
}
fn default_gaits() -> Vec<GaitId> {
    GaitId::ALL.to_vec()
}
fn default_terrains() -> Vec<TerrainSpec> {
    vec![TerrainSpec::Flat, TerrainSpec::slope(12.0)]
}
/// The terrains' texts, parsed one by one so that an error names the entry (`terrains[1]: …`).
fn parse_terrains(texts: &[String]) -> Result<Vec<TerrainSpec>, String> {
    texts.iter().enumerate().map(|(i, t)| t.parse().map_err(|e| format!("terrains[{i}]: {e}"))).collect()
}

fn terrain_list<'de, D: serde::Deserializer<'de>>(deserializer: D) -> Result<Vec<TerrainSpec>, D::Error> {
    parse_terrains(&Vec::<String>::deserialize(deserializer)?).map_err(serde::de::Error::custom)
}

fn default_repetitions() -> u32 {
    5
}
fn default_duration() -> f64 {
    5.0
}

impl Default for SweepConfig {
    /// SPEC §6: 13 speeds × 5 gaits × {flat, slope 12°} × 5 repetitions = 650 trials.
    fn default() -> Self {
        SweepConfig {
            speeds: default_speeds(),
            gaits: default_gaits(),
            terrains: default_terrains(),
            repetitions: default_repetitions(),
            duration: default_duration(),
            seed: 0,
            actuators: Actuators::default(),
            state: StateSource::default(),
            settings: Settings::default(),
        }
    }
}

/// A bad sweep configuration: the file, the field and the reason.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {reason}")]
pub struct SweepConfigError {
    /// The file (or "--quick" / "defaults").
    pub file: String,
    /// What is wrong, naming the field.
    pub reason: String,
}

/// Raw form accepting either a speed list or a range.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)] // the sections are read by `Settings::parse_sections`
struct RawSweepConfig {
    speeds: Option<Vec<f64>>,
    speed_min: Option<f64>,
    speed_max: Option<f64>,
    speed_step: Option<f64>,
    gaits: Option<Vec<GaitId>>,
    terrains: Option<Vec<String>>,
    repetitions: Option<u32>,
    duration: Option<f64>,
    seed: Option<u64>,
    actuators: Option<Actuators>,
    state: Option<StateSource>,
    // The settings document's sections, read by `Settings::parse_sections`.
    runtime: Option<toml::Value>,
    controller: Option<toml::Value>,
    estimator: Option<toml::Value>,
    policy: Option<toml::Value>,
    plant: Option<toml::Value>,
    sensors: Option<toml::Value>,
    engine: Option<toml::Value>,
}

impl SweepConfig {
    /// The settings every trial runs with: a trial's defaults in this sweep's world with the settings
    /// document laid over them.
    pub fn resolved_settings(&self) -> Result<quadgait_harness::StudySettings, quadgait_harness::SettingsError> {
        Ok(quadgait_harness::StudySettings::of(&self.trial(GaitId::Trot, 1.0, TerrainSpec::Flat, 0)?))
    }

    /// One trial of this sweep: the sweep's actuators, state and duration, the settings document
    /// (its engine first) over them.
    pub fn trial(&self, gait: GaitId, speed: f64, terrain: TerrainSpec, seed: u64) -> Result<TrialConfig, quadgait_harness::SettingsError> {
        let mut trial = TrialConfig::new(gait, speed, terrain).with_actuators(self.actuators).with_state(self.state);
        trial.duration = self.duration;
        trial.seed = seed;
        self.settings.apply_to_trial(&mut trial)?;
        Ok(trial)
    }

    /// The CI subset: trot and trot-run at 0.5 and 1.5 m/s on flat ground, one repetition, 2 s windows.
    pub fn quick() -> SweepConfig {
        SweepConfig {
            speeds: vec![0.5, 1.5],
            gaits: vec![GaitId::Trot, GaitId::TrotRun],
            terrains: vec![TerrainSpec::Flat],
            repetitions: 1,
            duration: 2.0,
            seed: 0,
            actuators: Actuators::default(),
            state: StateSource::default(),
            settings: Settings::default(),
        }
    }

    /// The sweep of `reproduce --quick`: walk, trot, run and trot-run at 0.5, 1.3 and 2.1 m/s on both
    /// terrains, one repetition, 2 s windows (24 trials).
    pub fn reproduce_quick() -> SweepConfig {
        SweepConfig {
            speeds: vec![0.5, 1.3, 2.1],
            gaits: vec![GaitId::Walk, GaitId::Trot, GaitId::Run, GaitId::TrotRun],
            terrains: default_terrains(),
            repetitions: 1,
            duration: 2.0,
            seed: 0,
            actuators: Actuators::default(),
            state: StateSource::default(),
            settings: Settings::default(),
        }
    }

    /// The sweep that completes the paper's (flat and 12°) into quadgait's incline map (issue 20): every
    /// gait at 0.3, 0.7, …, 2.7 m/s on −12°, −6° and +6°, 3 repetitions, 5 s windows (315 trials).
    ///
    /// With the paper's 0° and 12° the map's inclines are −12, −6, 0, 6 and 12°: the courses climb 8°
    /// to 18° and descend 10° to 12°, so ±12° spans every incline of the courses but the 18° of
    /// continuous-slope (a lookup beyond the grid, counted); 6° steps put every course incline within
    /// 3° of a swept one. The speed step is twice the paper's (0.4 m/s) and there are 3 repetitions
    /// instead of 5 to keep `reproduce` within 10 minutes on 2 cores (about 70 s for these trials).
    pub fn inclines() -> SweepConfig {
        SweepConfig {
            speeds: (0..7).map(|i| ((3 + 4 * i) as f64) / 10.0).collect(),
            gaits: default_gaits(),
            terrains: vec![TerrainSpec::slope(-12.0), TerrainSpec::slope(-6.0), TerrainSpec::slope(6.0)],
            repetitions: 3,
            ..SweepConfig::default()
        }
    }

    /// The quick variant of [`SweepConfig::inclines`]: the quick sweep's speeds and gaits on −12°, once.
    pub fn inclines_quick() -> SweepConfig {
        SweepConfig { terrains: vec![TerrainSpec::slope(-12.0)], ..SweepConfig::reproduce_quick() }
    }

    /// The crossing trials of the incline map's speed `speed` (m/s): every gait walks level ground onto
    /// −12° and onto +12°, and over the crest of a 12° ridge (+12° onto −12°), the corner about 1 s
    /// into its window ([`crossing_terrain`]), at three speeds: `speed` and 0.1 m/s either side, within
    /// the swept speeds (at the slowest and fastest swept speed, that speed and 0.05 and 0.1 m/s inward:
    /// no trial beyond the speeds the map answers for), each once below [`CROSSING_REPEATED_FROM`] and
    /// [`CROSSING_REPETITIONS`] times from it. With the quick variant's settings when `quick`: no crest, each once.
    ///
    /// Uniform inclines hide the corners where the courses' falls happen, and those falls come and go
    /// with the speed and the corner's place in the stride (trot-run over the crest failed at 1.16 and
    /// 1.25 m/s on the up-down course and passed the crest trials at 1.0 and 1.2): three speeds put the
    /// corner at three places. The up-down course's falls are all just past its crest, a corner no
    /// level-onto-incline trial has. The ±6° corners of earlier sweeps are left out: in 140 of them
    /// (2026-12-17) no gait failed one at a speed where it passed the ±12° corner of the same sign.
    /// Each speed needs its own terrains, hence a sweep per speed (3 × 45 + 4 × 135 = 675 trials over
    /// [`SweepConfig::inclines`]' speeds).
    ///
    /// From 1.5 m/s one trial per speed left each fallback cell's gait (the gait with the fewest bad
    /// trials where none is eligible) to a coin toss: in 36 more crest trials per gait at 1.8–2.7 m/s
    /// (2026-12-22) bound passed 21, trot 15, trot-run 0, and at 2.3 m/s bound 0 of 4 where its one
    /// sweep trial had passed. Three repetitions there cost about 2400 simulated seconds (12 % of
    /// `reproduce`) and moved the downhill-first course from 27 to 29 of 30 runs (docs/strategy.md).
    pub fn crossings(speed: f64, quick: bool) -> SweepConfig {
        let base = if quick { SweepConfig::inclines_quick() } else { SweepConfig::inclines() };
        let (lo, hi) = (base.speeds[0], base.speeds[base.speeds.len() - 1]);
        let twentieth = |v: f64| (v * 20.0).round() / 20.0;
        let around: Vec<f64> = if speed - 0.1 < lo - 1e-9 {
            vec![speed, speed + 0.05, speed + 0.1]
        } else if speed + 0.1 > hi + 1e-9 {
            vec![speed - 0.1, speed - 0.05, speed]
        } else {
            vec![speed - 0.1, speed, speed + 0.1]
        };
        let mut terrains = vec![crossing_terrain(speed, 0.0, -12.0), crossing_terrain(speed, 0.0, 12.0)];
        if !quick {
            terrains.push(crossing_terrain(speed, 12.0, -12.0));
        }
        let repetitions = if !quick && speed >= CROSSING_REPEATED_FROM - 1e-9 { CROSSING_REPETITIONS } else { 1 };
        SweepConfig { speeds: around.into_iter().map(twentieth).collect(), terrains, repetitions, ..base }
    }

    /// Reads and checks a TOML file.
    pub fn from_toml_file(path: &std::path::Path) -> Result<SweepConfig, SweepConfigError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SweepConfigError { file: file.clone(), reason: format!("cannot read: {e}") })?;
        SweepConfig::from_toml_str(&text, &file)
    }

    /// Parses and checks TOML text; `file` names it in errors.
    pub fn from_toml_str(text: &str, file: &str) -> Result<SweepConfig, SweepConfigError> {
        let err = |reason: String| SweepConfigError { file: file.to_string(), reason };
        let raw: RawSweepConfig = toml::from_str(text).map_err(|e| err(e.to_string().trim().replace('\n', " ")))?;
        let speeds = match (raw.speeds, raw.speed_min, raw.speed_max, raw.speed_step) {
            (Some(list), None, None, None) => list,
            (None, Some(lo), Some(hi), Some(step)) => {
                if !(step.is_finite() && step > 0.0 && lo.is_finite() && hi.is_finite() && hi >= lo) {
                    return Err(err(format!("speed_min/speed_max/speed_step: {lo} … {hi} by {step} is not a range")));
                }
                let count = (hi - lo) / step + 1e-9;
                if count >= quadgait_gait_core::MAX_MAP_SPEEDS as f64 {
                    return Err(err(format!("speed_min/speed_max/speed_step: {lo} … {hi} by {step} gives more than the {} speeds a map holds", quadgait_gait_core::MAX_MAP_SPEEDS)));
                }
                let n = count.floor() as usize;
                (0..=n).map(|i| ((lo + step * i as f64) * 1e9).round() / 1e9).collect()
            }
            (None, None, None, None) => default_speeds(),
            _ => return Err(err("give either speeds = [...] or all of speed_min, speed_max, speed_step".into())),
        };
        let config = SweepConfig {
            speeds,
            gaits: raw.gaits.unwrap_or_else(default_gaits),
            terrains: match raw.terrains {
                Some(texts) => parse_terrains(&texts).map_err(err)?,
                None => default_terrains(),
            },
            repetitions: raw.repetitions.unwrap_or_else(default_repetitions),
            duration: raw.duration.unwrap_or_else(default_duration),
            seed: raw.seed.unwrap_or(0),
            actuators: raw.actuators.unwrap_or_default(),
            state: raw.state.unwrap_or_default(),
            settings: Settings::parse_sections(text, file).map_err(|e| err(e.line.map_or(e.reason.clone(), |l| format!("line {l}: {}", e.reason))))?,
        };
        config.validate().map_err(err)?;
        Ok(config)
    }

    /// Checks every field; the message names it.
    pub fn validate(&self) -> Result<(), String> {
        self.resolved_settings().map_err(|e| e.to_string())?;
        if self.speeds.is_empty() {
            return Err("speeds: the list is empty".into());
        }
        if self.speeds.len() > quadgait_gait_core::MAX_MAP_SPEEDS {
            return Err(format!("speeds: {} speeds, more than the {} a map holds", self.speeds.len(), quadgait_gait_core::MAX_MAP_SPEEDS));
        }
        for (i, v) in self.speeds.iter().enumerate() {
            if !(v.is_finite() && *v > 0.0 && *v <= 5.0) {
                return Err(format!("speeds[{i}]: {v} m/s is outside (0, 5]"));
            }
        }
        if self.gaits.is_empty() {
            return Err("gaits: the list is empty".into());
        }
        if self.terrains.is_empty() {
            return Err("terrains: the list is empty".into());
        }
        if self.repetitions == 0 {
            return Err("repetitions: must be at least 1".into());
        }
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(format!("duration: {} s is not a finite positive number", self.duration));
        }
        let trials = self.speeds.len() as f64 * self.gaits.len() as f64 * self.terrains.len() as f64 * f64::from(self.repetitions);
        if trials > MAX_TRIALS as f64 {
            return Err(format!("repetitions: {} repetitions make {trials} trials, more than {MAX_TRIALS}", self.repetitions));
        }
        Ok(())
    }

    /// Every trial of the sweep, in a fixed order.
    pub fn trials(&self) -> Vec<TrialKey> {
        let mut keys = Vec::new();
        for terrain in &self.terrains {
            for &gait in &self.gaits {
                for (speed_index, &speed) in self.speeds.iter().enumerate() {
                    for rep in 0..self.repetitions {
                        keys.push(TrialKey { gait, terrain: *terrain, speed, speed_index, rep, seed: self.trial_seed(gait, terrain, speed_index, rep) });
                    }
                }
            }
        }
        keys
    }

    /// The seed of one trial: the base seed mixed with the trial's key (splitmix64), so it does not
    /// depend on the order trials run in or on how many run at once. The terrain enters as its text.
    pub fn trial_seed(&self, gait: GaitId, terrain: &TerrainSpec, speed_index: usize, rep: u32) -> u64 {
        let mut h = self.seed ^ 0x9e37_79b9_7f4a_7c15;
        let mut mix = |v: u64| {
            h = h.wrapping_add(v).wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = h;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            h = z ^ (z >> 31);
        };
        mix(gait.index() as u64);
        for b in terrain.to_string().bytes() {
            mix(u64::from(b));
        }
        mix(speed_index as u64);
        mix(u64::from(rep));
        h
    }
}

/// One trial of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialKey {
    /// Gait.
    pub gait: GaitId,
    /// The terrain.
    pub terrain: TerrainSpec,
    /// Commanded speed (m/s).
    pub speed: f64,
    /// Index of the speed in the grid.
    pub speed_index: usize,
    /// Repetition number.
    pub rep: u32,
    /// The trial's seed.
    pub seed: u64,
}

impl TrialKey {
    /// The map's terrain class of this trial's terrain (by its steepest incline).
    pub fn terrain_class(&self) -> TerrainClass {
        terrain_class(&self.terrain)
    }

    /// True if `other` is the same trial.
    pub fn same(&self, other: &TrialKey) -> bool {
        self.gait == other.gait && self.terrain == other.terrain && self.speed_index == other.speed_index && self.rep == other.rep
    }
}

/// The class a sweep's terrain fills in a map: that of its steepest incline
/// ([`TerrainClass::of_incline`], the one rule).
pub fn terrain_class(spec: &TerrainSpec) -> TerrainClass {
    TerrainClass::of_incline(Terrain::new(spec).steepest_incline())
}

/// Ground of incline `from` onto an incline of `deg`, the corner where a trial at `speed` (m/s) is
/// about 1 s into its window: the ramp at 1 m/s² covers v²/2, the 1 s settle v, and 1 s more v:
/// `sections:D/from,40/deg` with D = v²/2 + 2v (at least 0.5 m). With `from` = 0, level ground onto
/// the incline; with `from` = 12 and `deg` = −12, the crest of a 12° ridge (the trial starts at the
/// foot of the climb).
pub fn crossing_terrain(speed: f64, from: f64, deg: f64) -> TerrainSpec {
    let d = ((0.5 * speed * speed + 2.0 * speed) * 10.0).round() / 10.0;
    let sections = [Section { length: d.max(0.5), deg: from, mu: None }, Section { length: 40.0, deg, mu: None }];
    TerrainSpec::Sections(Sections::new(&sections).expect("a crossing terrain is valid"))
}

/// The inclines a crossing terrain ([`crossing_terrain`]: one incline, then another) leads from and
/// onto (deg); `None` for any other terrain.
pub fn terrain_crossing(spec: &TerrainSpec) -> Option<(f64, f64)> {
    match spec {
        TerrainSpec::Sections(s) => match s.as_slice() {
            [first, second] if first.mu.is_none() && second.mu.is_none() && second.deg != first.deg => Some((first.deg, second.deg)),
            _ => None,
        },
        _ => None,
    }
}

/// The incline along +x (deg, positive uphill) of a sweep terrain that is one uniform incline (`flat`,
/// `slope:DEG`); `None` for any other terrain (a course has no single incline).
pub fn terrain_incline(spec: &TerrainSpec) -> Option<f64> {
    match *spec {
        TerrainSpec::Flat => Some(0.0),
        TerrainSpec::Slope { deg } => Some(deg),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_sweep_is_650_trials() {
        assert_eq!(SweepConfig::default().trials().len(), 650);
    }

    #[test]
    fn crossing_terrains_put_the_corner_inside_the_window_and_are_recognised() {
        let t = crossing_terrain(2.7, 0.0, 12.0);
        assert_eq!(t.to_string(), "sections:9/0,40/12");
        assert_eq!(terrain_crossing(&t), Some((0.0, 12.0)));
        assert_eq!(crossing_terrain(0.3, 0.0, -6.0).to_string(), "sections:0.6/0,40/-6");
        let crest = crossing_terrain(1.5, 12.0, -12.0);
        assert_eq!((crest.to_string(), terrain_crossing(&crest)), ("sections:4.1/12,40/-12".to_string(), Some((12.0, -12.0))));
        assert_eq!(terrain_crossing(&TerrainSpec::FLAT_SLOPE), None);
        assert_eq!(terrain_crossing(&"sections:3/0,40/0".parse().unwrap()), None);
        assert_eq!(SweepConfig::crossings(1.1, false).trials().len(), 45, "5 gaits × 3 speeds × (±12° + the crest)");
        assert_eq!(SweepConfig::crossings(1.5, false).trials().len(), 135, "three repetitions from 1.5 m/s");
        assert_eq!(SweepConfig::crossings(1.5, true).repetitions, 1, "quick: once");
        assert_eq!(SweepConfig::crossings(1.3, true).trials().len(), 24, "quick: 4 gaits, ±12° only, no crest");
        assert_eq!(SweepConfig::crossings(1.5, false).speeds, [1.4, 1.5, 1.6]);
        assert_eq!(SweepConfig::crossings(0.3, false).speeds, [0.3, 0.35, 0.4], "never below the slowest swept speed");
        assert_eq!(SweepConfig::crossings(2.7, false).speeds, [2.6, 2.65, 2.7], "never above the fastest");
        assert_eq!(terrain_incline(&t), None, "a crossing is not a uniform incline");
    }

    #[test]
    fn the_incline_sweep_completes_the_papers_on_a_subset_of_its_speeds() {
        let (inclines, paper) = (SweepConfig::inclines(), SweepConfig::default());
        assert_eq!(inclines.trials().len(), 315);
        assert!(inclines.speeds.iter().all(|v| paper.speeds.iter().any(|p| (p - v).abs() < 1e-9)), "{:?}", inclines.speeds);
        let quick = SweepConfig::inclines_quick();
        assert_eq!(quick.speeds, SweepConfig::reproduce_quick().speeds);
    }

    #[test]
    fn toml_with_an_unknown_field_is_rejected() {
        let e = SweepConfig::from_toml_str("speeds = [0.5]\nrepetitons = 3\n", "s.toml").unwrap_err().to_string();
        assert!(e.starts_with("s.toml: ") && e.contains("repetitons"), "{e}");
    }

    #[test]
    fn bad_values_name_their_field() {
        let bad = |t: &str| SweepConfig::from_toml_str(t, "s.toml").unwrap_err().to_string();
        assert!(bad("speeds = [0.5, -1.0]").contains("speeds[1]"));
        assert!(bad("gaits = [\"gallop\"]").contains("gallop"));
        assert!(bad("terrains = [\"flat\", \"mud\"]").contains("terrains[1]: unknown terrain 'mud'"));
        assert!(bad("duration = 0.0").contains("duration"));
        assert!(bad("repetitions = 0").contains("repetitions"));
        assert!(bad("speeds = [0.5]\nspeed_min = 0.3").contains("either"));
    }

    #[test]
    fn a_speed_range_expands() {
        let c = SweepConfig::from_toml_str("speed_min = 0.3\nspeed_max = 0.9\nspeed_step = 0.2\ngaits = [\"trot\"]", "s.toml").unwrap();
        assert_eq!(c.speeds, vec![0.3, 0.5, 0.7, 0.9]);
    }

    #[test]
    fn a_terrain_fills_the_map_row_of_its_steepest_incline() {
        let class = |t: &str| terrain_class(&t.parse().unwrap());
        assert_eq!(class("flat"), TerrainClass::Flat);
        assert_eq!(class("friction-change"), TerrainClass::Flat, "slippery but level");
        assert_eq!(class("slope:12"), TerrainClass::Slope);
        assert_eq!(class("slope:-12"), TerrainClass::Slope, "a descent is a slope");
        assert_eq!(class("up-down"), TerrainClass::Slope);
        assert_eq!(class("slope:2"), TerrainClass::Flat, "below the 0.05 rad threshold");
    }

    #[test]
    fn seeds_depend_on_the_key_only() {
        let c = SweepConfig::default();
        let flat = TerrainSpec::Flat;
        let a = c.trial_seed(GaitId::Trot, &flat, 3, 1);
        assert_eq!(a, c.trial_seed(GaitId::Trot, &flat, 3, 1));
        assert_ne!(a, c.trial_seed(GaitId::Trot, &flat, 3, 2));
        assert_ne!(a, c.trial_seed(GaitId::Run, &flat, 3, 1));
        assert_ne!(a, c.trial_seed(GaitId::Trot, &TerrainSpec::slope(12.0), 3, 1));
        assert_ne!(a, SweepConfig { seed: 1, ..c.clone() }.trial_seed(GaitId::Trot, &flat, 3, 1));
    }
}
