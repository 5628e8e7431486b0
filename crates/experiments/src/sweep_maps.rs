//! From a sweep's results to the velocity-gait maps (SPEC §6) and the paper's Fig. 6 and 7.

use std::path::Path;

use quadgait_gait_core::GaitMap;
use quadgait_metrics::{build_incline_map, build_map, cell_means, CellMean, InclineMapBuild, InclineTrial, TrialRecord, MAP_COEFFICIENTS};

use crate::sweep::{read_results, terrain_incline, ResultsError, SweepRow, RESULTS_FILE};

/// Why maps could not be built.
#[derive(Debug, thiserror::Error)]
pub enum MapsError {
    /// The sweep's results cannot be read.
    #[error("{0}")]
    Results(#[from] ResultsError),
    /// The sweep cannot make a map.
    #[error("{path}: {reason}")]
    Sweep {
        /// The results file.
        path: String,
        /// Why.
        reason: String,
    },
}

/// Which energy a map's CoT counts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Energy {
    /// The paper's: positive mechanical work of the joints (the default, so that maps compare with the
    /// paper's Fig. 7 and with the ideal world).
    #[default]
    Mechanical,
    /// Electrical energy drawn by the motors (τ_m ω_m + I²R), what a battery pays.
    Electrical,
}

impl std::fmt::Display for Energy {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Energy::Mechanical => "mechanical",
            Energy::Electrical => "electrical",
        })
    }
}

impl std::str::FromStr for Energy {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "mechanical" => Ok(Energy::Mechanical),
            "electrical" => Ok(Energy::Electrical),
            other => Err(format!("unknown energy '{other}' (expected mechanical or electrical)")),
        }
    }
}

/// The map records of a sweep's rows, with the CoT of `energy`.
pub fn records(rows: &[SweepRow], energy: Energy) -> Result<Vec<TrialRecord>, String> {
    rows.iter()
        .map(|r| {
            Ok(TrialRecord { terrain: r.key.terrain_class(), gait: r.key.gait, speed: r.key.speed, cot: row_cot(r, energy)?, stb: r.stb, failed: !r.success })
        })
        .collect()
}

fn row_cot(r: &SweepRow, energy: Energy) -> Result<f64, String> {
    match energy {
        Energy::Mechanical => Ok(r.cot),
        Energy::Electrical => r.cot_electrical.ok_or_else(|| format!("{} {} m/s seed {}: no electrical CoT (a results file from before quadgait measured it)", r.key.gait, r.key.speed, r.key.seed)),
    }
}

/// The incline-map trials of a sweep's rows, with the CoT of `energy`; an error naming the trial if
/// its terrain is not one uniform incline (`flat` or `slope:DEG`).
pub fn incline_trials(rows: &[SweepRow], energy: Energy) -> Result<Vec<InclineTrial>, String> {
    rows.iter()
        .map(|r| {
            let incline = terrain_incline(&r.key.terrain).ok_or_else(|| format!("terrain '{}': an incline map is swept on flat and slope:DEG terrains only", r.key.terrain))?;
            Ok(InclineTrial { incline, gait: r.key.gait, speed: r.key.speed, mean_speed: r.mean_speed, cot: row_cot(r, energy)?, stb: r.stb, failed: !r.success })
        })
        .collect()
}

/// The incline map of the sweeps in `dirs` (their trials together: the paper's flat and 12° sweep and
/// an incline sweep, say) for c ∈ {0.1, 0.3, 0.5, 0.7, 0.9}, over eligible gaits, with its cells and
/// fallbacks; with `speeds`, only the trials at those speeds (the grid every incline was swept at).
pub fn incline_map_of_sweeps(dirs: &[&Path], speeds: Option<&[f64]>, energy: Energy) -> Result<InclineMapBuild, MapsError> {
    let mut trials = Vec::new();
    for dir in dirs {
        let rows = load_sweep(dir)?;
        let kept: Vec<SweepRow> = rows.into_iter().filter(|r| speeds.is_none_or(|grid| grid.iter().any(|v| (v - r.key.speed).abs() < 1e-6))).collect();
        trials.extend(incline_trials(&kept, energy).map_err(|reason| MapsError::Sweep { path: dir.join(RESULTS_FILE).display().to_string(), reason })?);
    }
    let names: Vec<String> = dirs.iter().map(|d| d.join(RESULTS_FILE).display().to_string()).collect();
    build_incline_map(&trials, &MAP_COEFFICIENTS).map_err(|e| MapsError::Sweep { path: names.join(" + "), reason: e.to_string() })
}

/// An incline map as JSON with its provenance (the world and energy of the sweep in `dirs[0]`, the
/// sweeps) and its fallbacks under `"source"` (readers of the map ignore it).
pub fn incline_map_json(build: &InclineMapBuild, dirs: &[&Path], energy: Energy) -> Result<String, MapsError> {
    let header = read_results(&dirs[0].join(RESULTS_FILE))?.header;
    let mut value = serde_json::to_value(&build.map).expect("a map serialises");
    let sweeps: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
    value["source"] = serde_json::json!({"actuators": header.config.actuators, "state": header.config.state, "energy": energy, "sweeps": sweeps, "fallbacks": build.fallbacks});
    Ok(serde_json::to_string_pretty(&value).expect("serialisable") + "\n")
}

/// The finished trials of the sweep in `dir`.
pub fn load_sweep(dir: &Path) -> Result<Vec<SweepRow>, MapsError> {
    let path = dir.join(RESULTS_FILE);
    let file = read_results(&path)?;
    if file.rows.is_empty() {
        return Err(MapsError::Sweep { path: path.display().to_string(), reason: "no finished trials".into() });
    }
    Ok(file.rows)
}

/// `map` as JSON with its provenance: `"source": {"actuators", "state", "energy", "sweep"}` beside the map's own
/// fields (readers of the map ignore it).
pub fn map_json(map: &GaitMap, dir: &Path, energy: Energy) -> Result<String, MapsError> {
    let header = read_results(&dir.join(RESULTS_FILE))?.header;
    let mut value = serde_json::to_value(map).expect("a map serialises");
    value["source"] = serde_json::json!({"actuators": header.config.actuators, "state": header.config.state, "energy": energy, "sweep": dir.display().to_string()});
    Ok(serde_json::to_string_pretty(&value).expect("serialisable") + "\n")
}

/// The maps of the sweep in `dir` for c ∈ {0.1, 0.3, 0.5, 0.7, 0.9}, and the cell means they come from.
pub fn maps_of_sweep(dir: &Path, energy: Energy) -> Result<(GaitMap, Vec<CellMean>), MapsError> {
    let rows = load_sweep(dir)?;
    let recs = records(&rows, energy).map_err(|reason| MapsError::Sweep { path: dir.join(RESULTS_FILE).display().to_string(), reason })?;
    let map = build_map(&recs, &MAP_COEFFICIENTS).map_err(|e| MapsError::Sweep { path: dir.join(RESULTS_FILE).display().to_string(), reason: e.to_string() })?;
    Ok((map, cell_means(&recs)))
}
