//! From a sweep's results to the velocity-gait maps (SPEC §6) and the paper's Fig. 6 and 7.

use std::path::Path;

use quadgait_gait_core::{Ahead, GaitMap, InclineMap, PreviewMaps};
use quadgait_metrics::{build_incline_map, build_map, build_preview_maps, cell_means, CellMean, InclineMapBuild, InclineTrial, PreviewBuild, TrialRecord, MAP_COEFFICIENTS};

use crate::sweep::{read_results, terrain_crossing, terrain_incline, ResultsError, SweepRow, RESULTS_FILE};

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

/// The incline-map trials of a sweep's rows, with the CoT of `energy`: uniform ones on `flat` and
/// `slope:DEG`, crossing ones from one incline onto another ([`crate::sweep::crossing_terrain`]); an
/// error naming the trial's terrain for any other.
pub fn incline_trials(rows: &[SweepRow], energy: Energy) -> Result<Vec<InclineTrial>, String> {
    rows.iter()
        .map(|r| {
            let (incline, crossing) = match (terrain_incline(&r.key.terrain), terrain_crossing(&r.key.terrain)) {
                (Some(i), _) => (i, None),
                (None, Some((from, onto))) => (onto, Some(from)),
                (None, None) => return Err(format!("terrain '{}': an incline map is swept on flat, slope:DEG and incline-onto-incline (sections:D/FROM,L/DEG) terrains only", r.key.terrain)),
            };
            Ok(InclineTrial { incline, gait: r.key.gait, speed: r.key.speed, mean_speed: r.mean_speed, cot: row_cot(r, energy)?, stb: r.stb, failed: !r.success, crossing })
        })
        .collect()
}

/// Whether a sweep row enters an incline map over the swept `speeds`: a uniform trial at one of them,
/// or any crossing trial (those are meant to lie off the grid; they count for the nearest speed).
pub(crate) fn on_grid(row: &SweepRow, speeds: Option<&[f64]>) -> bool {
    terrain_crossing(&row.key.terrain).is_some() || speeds.is_none_or(|grid| grid.iter().any(|v| (v - row.key.speed).abs() < 1e-6))
}

/// The incline maps of a sweep: the blind map (the strategy without a preview of the ground ahead)
/// with its cells, and the maps of each view of the ground ahead (quadgait's `lookahead` strategy).
#[derive(Clone, Debug)]
pub struct InclineMaps {
    /// The blind map ([`Ahead::Unseen`](quadgait_gait_core::Ahead::Unseen)), its cells and fallbacks.
    pub blind: InclineMapBuild,
    /// One map per view of the ground ahead, the blind one among them.
    pub preview: PreviewBuild,
}

/// The incline maps of the sweeps in `dirs` (their trials together: the paper's flat and 12° sweep and
/// an incline sweep, say) for c ∈ {0.1, 0.3, 0.5, 0.7, 0.9}, over eligible gaits, with their cells and
/// fallbacks; with `speeds`, only the uniform trials at those speeds (the grid every incline was swept
/// at) and every crossing trial.
pub fn incline_map_of_sweeps(dirs: &[&Path], speeds: Option<&[f64]>, energy: Energy) -> Result<InclineMaps, MapsError> {
    let mut trials = Vec::new();
    for dir in dirs {
        let rows = load_sweep(dir)?;
        let kept: Vec<SweepRow> = rows.into_iter().filter(|r| on_grid(r, speeds)).collect();
        trials.extend(incline_trials(&kept, energy).map_err(|reason| MapsError::Sweep { path: dir.join(RESULTS_FILE).display().to_string(), reason })?);
    }
    let names: Vec<String> = dirs.iter().map(|d| d.join(RESULTS_FILE).display().to_string()).collect();
    incline_maps_of_trials(&trials, &MAP_COEFFICIENTS).map_err(|e| MapsError::Sweep { path: names.join(" + "), reason: e.to_string() })
}

/// The incline map of the paper's sweep in `paper` and the incline and crossing sweeps in `inclines`
/// (see [`incline_map_of_sweeps`]), at the speeds of the first of `inclines`, which must sweep uniform
/// inclines (a crossing sweep's speeds lie off the grid on purpose).
pub fn incline_map_of_folders(paper: &Path, inclines: &[&Path], energy: Energy) -> Result<InclineMaps, MapsError> {
    let Some(first) = inclines.first() else {
        return Err(MapsError::Sweep { path: paper.join(RESULTS_FILE).display().to_string(), reason: "an incline map needs at least one sweep over inclines beside it".into() });
    };
    let path = first.join(RESULTS_FILE);
    let config = read_results(&path)?.header.config;
    if let Some(t) = config.terrains.iter().find(|t| terrain_crossing(t).is_some()) {
        return Err(MapsError::Sweep { path: path.display().to_string(), reason: format!("terrains: {t} is a crossing; the first incline sweep must sweep uniform inclines, its speeds are the map's") });
    }
    let dirs: Vec<&Path> = std::iter::once(paper).chain(inclines.iter().copied()).collect();
    incline_map_of_sweeps(&dirs, Some(&config.speeds), energy)
}

/// The incline maps as JSON: the blind map, its provenance (the world and energy of the sweep in
/// `dirs[0]`, the sweeps) and its fallbacks under `"source"`, and the maps of the views of the ground
/// ahead under `"ahead"` (`{"same": map, "rise": map, "drop": map}`, their fallbacks in
/// `source.ahead_fallbacks`). A reader of an [`InclineMap`](quadgait_gait_core::InclineMap) reads the
/// blind map and ignores the rest; [`read_incline_maps`] reads both.
pub fn incline_map_json(maps: &InclineMaps, dirs: &[&Path], energy: Energy) -> Result<String, MapsError> {
    let header = read_results(&dirs[0].join(RESULTS_FILE))?.header;
    let mut value = incline_maps_value(maps);
    let sweeps: Vec<String> = dirs.iter().map(|d| d.display().to_string()).collect();
    for (key, v) in [("actuators", serde_json::json!(header.config.actuators)), ("state", serde_json::json!(header.config.state)), ("energy", serde_json::json!(energy)), ("sweeps", serde_json::json!(sweeps))] {
        value["source"][key] = v;
    }
    Ok(serde_json::to_string_pretty(&value).expect("serialisable") + "\n")
}

/// The incline maps as a JSON value: the blind map, the maps of the views of the ground ahead under
/// `"ahead"`, and the fallbacks of each under `"source"` (`fallbacks`, `ahead_fallbacks`); the layout
/// of [`incline_map_json`] without the provenance.
pub fn incline_maps_value(maps: &InclineMaps) -> serde_json::Value {
    let mut value = serde_json::to_value(&maps.blind.map).expect("a map serialises");
    let ahead_fallbacks: serde_json::Map<String, serde_json::Value> = maps.preview.fallbacks.iter().filter(|(a, _)| *a != Ahead::Unseen).map(|(a, f)| (a.name().to_string(), serde_json::to_value(f).expect("serialisable"))).collect();
    value["source"] = serde_json::json!({"fallbacks": maps.blind.fallbacks, "ahead_fallbacks": ahead_fallbacks});
    let layers: serde_json::Map<String, serde_json::Value> = [Ahead::Same, Ahead::Rise, Ahead::Drop].iter().map(|&a| (a.name().to_string(), serde_json::to_value(maps.preview.maps.layer(a)).expect("a map serialises"))).collect();
    value["ahead"] = serde_json::Value::Object(layers);
    value
}

/// The incline maps of `trials` for each c of `coefficients`: the blind map and the maps of the views
/// of the ground ahead.
pub fn incline_maps_of_trials(trials: &[InclineTrial], coefficients: &[f64]) -> Result<InclineMaps, quadgait_metrics::MapBuildError> {
    Ok(InclineMaps { blind: build_incline_map(trials, coefficients)?, preview: build_preview_maps(trials, coefficients)? })
}

/// An incline-map file (from [`incline_map_json`]): the blind map, and the maps of the views of the
/// ground ahead if the file has them (a file written before 2026-12-22 has not). The error says which
/// part is malformed and why.
pub fn read_incline_maps(text: &str) -> Result<(InclineMap, Option<PreviewMaps>), String> {
    let blind: InclineMap = serde_json::from_str(text).map_err(|e| e.to_string())?;
    let value: serde_json::Value = serde_json::from_str(text).map_err(|e| e.to_string())?;
    let Some(ahead) = value.get("ahead") else { return Ok((blind, None)) };
    let layer = |a: Ahead| -> Result<InclineMap, String> {
        let v = ahead.get(a.name()).ok_or_else(|| format!("ahead.{a}: missing (the views same, rise and drop are needed)"))?;
        serde_json::from_value(v.clone()).map_err(|e| format!("ahead.{a}: {e}"))
    };
    let preview = PreviewMaps::new(blind.clone(), layer(Ahead::Same)?, layer(Ahead::Rise)?, layer(Ahead::Drop)?).map_err(|e| format!("ahead: {e}"))?;
    Ok((blind, Some(preview)))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_trials_off_the_speed_grid_enter_the_map_and_uniform_ones_do_not() {
        let row = |terrain: &str, speed: f64| -> SweepRow {
            let text = format!(r#"{{"gait":"trot","terrain":"{terrain}","speed":{speed},"speed_index":0,"rep":0,"seed":1,"success":true,"fall_reason":null,"mean_speed":{speed},"distance":1.0,"cot":0.5,"stb":0.2,"energy":1.0,"stride_cot_median":null,"strides":3,"sim_time":7.0,"wall_time":0.4,"mpc_failures":0,"saturated_ticks":0}}"#);
            serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"))
        };
        let grid = [2.3, 2.7];
        assert!(on_grid(&row("slope:6", 2.7), Some(&grid)));
        assert!(!on_grid(&row("slope:6", 2.5), Some(&grid)), "a uniform trial off the grid stays out");
        assert!(on_grid(&row("sections:9/0,40/12", 2.6), Some(&grid)), "a crossing at 2.6 m/s counts for 2.7");
        assert!(on_grid(&row("slope:6", 2.5), None));
    }

    #[test]
    fn the_views_of_the_ground_ahead_are_written_beside_the_blind_map_and_read_back() {
        use quadgait_gait_core::GaitId::{Trot, TrotRun};
        // Level and 12° at 2.5 m/s; trot-run, the cheaper, fell crossing onto 12°: with the same ground
        // ahead trot-run on level ground, else trot (no drop was swept from level: a drop in view
        // counts every crossing from there, as the blind map does).
        let t = |incline: f64, gait, cot: f64, failed: bool, crossing: Option<f64>| InclineTrial { incline, gait, speed: 2.5, mean_speed: 2.5, cot, stb: 0.3, failed, crossing };
        let trials = [t(0.0, Trot, 0.6, false, None), t(0.0, TrotRun, 0.4, false, None), t(12.0, Trot, 0.6, false, None), t(12.0, TrotRun, 0.4, false, None), t(12.0, TrotRun, 1.25, true, Some(0.0)), t(12.0, Trot, 0.6, false, Some(0.0))];
        let maps = incline_maps_of_trials(&trials, &[0.5]).unwrap();
        let text = incline_maps_value(&maps).to_string();
        let (blind, preview) = read_incline_maps(&text).unwrap();
        let preview = preview.expect("the views are in the file");
        assert_eq!(blind, maps.blind.map);
        assert_eq!(preview, maps.preview.maps);
        let level = |a: Ahead| preview.layer(a).lookup(0.5, 0.0, 2.5).unwrap().gait;
        assert_eq!(Ahead::ALL.map(level), [Trot, TrotRun, Trot, Trot]);
        // A file without the views reads as the blind map alone; one with a view missing or malformed
        // is refused, naming it.
        let mut value: serde_json::Value = serde_json::from_str(&text).unwrap();
        let old = { let mut v = value.clone(); v.as_object_mut().unwrap().remove("ahead"); v.to_string() };
        assert!(read_incline_maps(&old).unwrap().1.is_none());
        value["ahead"].as_object_mut().unwrap().remove("rise");
        assert!(read_incline_maps(&value.to_string()).unwrap_err().contains("ahead.rise: missing"));
        value["ahead"]["rise"] = serde_json::json!({"inclines": [0.0]});
        assert!(read_incline_maps(&value.to_string()).unwrap_err().starts_with("ahead.rise:"));
    }
}

