//! From sweep results to velocity-gait maps (SPEC §6).

use quadgait_gait_core::{GaitId, GaitMap, MapError, TerrainClass};
use serde::Serialize;

use crate::indices::combined_index;

/// The values of c the paper's maps are built for.
pub const MAP_COEFFICIENTS: [f64; 5] = [0.1, 0.3, 0.5, 0.7, 0.9];

/// One trial of a sweep, as the map needs it.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialRecord {
    /// Terrain class of the trial's ground.
    pub terrain: TerrainClass,
    /// Gait.
    pub gait: GaitId,
    /// Commanded speed (m/s).
    pub speed: f64,
    /// CoT (capped if failed).
    pub cot: f64,
    /// STB (capped if failed).
    pub stb: f64,
    /// True if the trial fell.
    pub failed: bool,
}

/// Mean metrics of one (terrain, gait, speed) cell.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CellMean {
    /// Terrain class.
    pub terrain: TerrainClass,
    /// Gait.
    pub gait: GaitId,
    /// Commanded speed (m/s).
    pub speed: f64,
    /// Mean CoT with the failure caps.
    pub cot: f64,
    /// Mean STB with the failure caps.
    pub stb: f64,
    /// Trials in the cell.
    pub trials: usize,
    /// Trials that fell.
    pub failures: usize,
}

/// Why a map could not be built.
#[derive(Debug, thiserror::Error)]
pub enum MapBuildError {
    /// No trials.
    #[error("the sweep holds no trials")]
    Empty,
    /// A cell of the grid has no trials (every gait must be swept at every speed).
    #[error("no trials of {gait} at {speed} m/s on {terrain}: every gait needs every swept speed")]
    MissingCell {
        /// Terrain.
        terrain: TerrainClass,
        /// Gait.
        gait: GaitId,
        /// Speed.
        speed: f64,
    },
    /// An incline sweep lacks a cell (every gait must be swept at every incline and speed).
    #[error("no trials of {gait} at {speed} m/s on {incline}°: every gait needs every swept incline and speed")]
    MissingInclineCell {
        /// Incline (deg).
        incline: f64,
        /// Gait.
        gait: GaitId,
        /// Speed.
        speed: f64,
    },
    /// The map type refused the grid.
    #[error("{0}")]
    Map(#[from] MapError),
}

fn same_speed(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-6
}

/// Per-cell means (with the failure caps) of `records`, ordered by terrain, gait and speed.
pub fn cell_means(records: &[TrialRecord]) -> Vec<CellMean> {
    let mut cells: Vec<CellMean> = Vec::new();
    for r in records {
        match cells.iter_mut().find(|c| c.terrain == r.terrain && c.gait == r.gait && same_speed(c.speed, r.speed)) {
            Some(c) => {
                c.cot += r.cot;
                c.stb += r.stb;
                c.trials += 1;
                c.failures += usize::from(r.failed);
            }
            None => cells.push(CellMean { terrain: r.terrain, gait: r.gait, speed: r.speed, cot: r.cot, stb: r.stb, trials: 1, failures: usize::from(r.failed) }),
        }
    }
    for c in &mut cells {
        c.cot /= c.trials as f64;
        c.stb /= c.trials as f64;
    }
    cells.sort_by(|a, b| {
        (a.terrain as u8, a.gait, a.speed).partial_cmp(&(b.terrain as u8, b.gait, b.speed)).unwrap_or(std::cmp::Ordering::Equal)
    });
    cells
}

/// The velocity-gait map of `records` for each c of `coefficients`: per terrain class and swept speed,
/// the gait with the lowest mean J_e = c·STB + (1 − c)·CoT (ties go to the lower gait id).
pub fn build_map(records: &[TrialRecord], coefficients: &[f64]) -> Result<GaitMap, MapBuildError> {
    if records.is_empty() {
        return Err(MapBuildError::Empty);
    }
    let cells = cell_means(records);
    let mut speeds: Vec<f64> = Vec::new();
    for c in &cells {
        if !speeds.iter().any(|s| same_speed(*s, c.speed)) {
            speeds.push(c.speed);
        }
    }
    speeds.sort_by(f64::total_cmp);
    let mut gaits: Vec<GaitId> = cells.iter().map(|c| c.gait).collect();
    gaits.sort();
    gaits.dedup();
    let mut terrains: Vec<TerrainClass> = Vec::new();
    for c in &cells {
        if !terrains.contains(&c.terrain) {
            terrains.push(c.terrain);
        }
    }
    let mut map = GaitMap::new(&speeds)?;
    for &terrain in &terrains {
        for &c in coefficients {
            let mut row = Vec::with_capacity(speeds.len());
            for &speed in &speeds {
                let mut best: Option<(f64, GaitId)> = None;
                for &gait in &gaits {
                    let cell = cells
                        .iter()
                        .find(|x| x.terrain == terrain && x.gait == gait && same_speed(x.speed, speed))
                        .ok_or(MapBuildError::MissingCell { terrain, gait, speed })?;
                    let j = combined_index(c, cell.stb, cell.cot);
                    if best.is_none_or(|(b, _)| j < b) {
                        best = Some((j, gait));
                    }
                }
                row.push(best.expect("at least one gait").1);
            }
            map.insert(terrain, c, &row)?;
        }
    }
    Ok(map)
}
