//! Many trials: sweeps (locally on threads, or one trial at a time for a Dask task), maps built from a
//! sweep's rows, and the strategy comparison.

use std::path::PathBuf;

use quadgait_gait_core::GaitId;
use quadgait_metrics::{build_map as build_gait_map, cell_means, InclineTrial, TrialRecord, MAP_COEFFICIENTS};
use quadgait_model::{RobotModel, TerrainSpec};
use quadgait_experiments::strategy::{strategy_result, Course, Method, SeedSet, StrategyMaps, StrategyPlan, TerrainSensing};
use quadgait_experiments::sweep::{read_results, run_sweep_trial as sweep_trial, sweep_rows, SweepConfig, SweepError, SweepOptions, TrialKey, RESULTS_FILE};
use pyo3::prelude::*;
use serde::Deserialize;

use crate::errors::{experiment_error, file_error, value_error};
use crate::gaits::GaitMap;
use crate::interrupt::interruptible;

fn config_of(config_json: &str) -> PyResult<SweepConfig> {
    let config: SweepConfig = serde_json::from_str(config_json).map_err(|e| value_error(format!("sweep: {e}")))?;
    config.validate().map_err(|e| value_error(format!("sweep: {e}")))?;
    Ok(config)
}

fn default_jobs(jobs: Option<usize>) -> PyResult<usize> {
    match jobs {
        Some(0) => Err(value_error("jobs: must be at least 1")),
        Some(n) => Ok(n),
        None => Ok(std::thread::available_parallelism().map_or(1, |n| n.get())),
    }
}

/// Every trial of the sweep `config_json` (a JSON `SweepConfig`), as JSON keys in a fixed order.
#[pyfunction]
pub fn sweep_trials(config_json: &str) -> PyResult<Vec<String>> {
    Ok(config_of(config_json)?.trials().iter().map(|k| serde_json::to_string(k).expect("a key serialises")).collect())
}

/// Runs one trial of a sweep (a key from `sweep_trials`) on this thread and returns its row as JSON.
#[pyfunction]
pub fn run_sweep_trial(py: Python<'_>, config_json: &str, key_json: &str) -> PyResult<String> {
    let config = config_of(config_json)?;
    let key: TrialKey = serde_json::from_str(key_json).map_err(|e| value_error(format!("key: {e}")))?;
    if !config.trials().contains(&key) {
        return Err(value_error(format!("key: {key_json} is not a trial of this sweep")));
    }
    let model = RobotModel::go2();
    let (row, signal) = interruptible(py, |stop| sweep_trial(&model, &config, &key, stop))?;
    if let Some(signal) = signal {
        return Err(signal);
    }
    Ok(serde_json::to_string(&row.expect("a trial not stopped has a row")).expect("a row serialises"))
}

/// Runs the sweep on `jobs` threads and returns its rows as JSON, in the order of `sweep_trials`. With
/// `out`, finished trials are appended to `out/results.jsonl` as they finish (an interrupted sweep keeps
/// them, and `resume=True` runs only the rest), as `quadgait sweep --out` does.
#[pyfunction]
#[pyo3(signature = (config_json, jobs=None, out=None, resume=false))]
pub fn run_sweep(py: Python<'_>, config_json: &str, jobs: Option<usize>, out: Option<PathBuf>, resume: bool) -> PyResult<Vec<String>> {
    let config = config_of(config_json)?;
    let jobs = default_jobs(jobs)?;
    let model = RobotModel::go2();
    let sweep_error = |e: SweepError| match e {
        SweepError::Config(m) => value_error(format!("sweep: {}", m.reason)),
        SweepError::Threads(reason) => value_error(format!("jobs: {reason}")),
        other => file_error(other.to_string(), std::io::ErrorKind::Other),
    };
    let rows = match out {
        None => {
            let (rows, signal) = interruptible(py, |stop| sweep_rows(&model, &config, jobs, stop))?;
            if let Some(signal) = signal {
                return Err(signal);
            }
            rows.map_err(sweep_error)?.expect("a sweep not stopped has every row")
        }
        Some(dir) => {
            let (report, signal) = interruptible(py, |stop| {
                let options = SweepOptions { jobs, resume, progress: false, stop: stop.clone() };
                quadgait_experiments::sweep::run_sweep(&model, &config, &dir, &options)
            })?;
            report.map_err(sweep_error)?;
            if let Some(signal) = signal {
                return Err(signal);
            }
            let file = read_results(&dir.join(RESULTS_FILE)).map_err(|e| file_error(e.to_string(), std::io::ErrorKind::InvalidData))?;
            // The file's order is that of finishing; give the sweep's order.
            let order = config.trials();
            let mut rows = file.rows;
            rows.sort_by_key(|r| order.iter().position(|k| r.key.same(k)).unwrap_or(usize::MAX));
            rows
        }
    };
    Ok(rows.iter().map(|r| serde_json::to_string(r).expect("a row serialises")).collect())
}

/// The part of a sweep row a map needs (other fields are ignored).
#[derive(Deserialize)]
struct MapInput {
    terrain: String,
    gait: GaitId,
    speed: f64,
    cot: f64,
    stb: f64,
    success: bool,
    #[serde(default)]
    mean_speed: Option<f64>,
}

fn trial_records(records_json: &str) -> PyResult<Vec<TrialRecord>> {
    let inputs: Vec<MapInput> = serde_json::from_str(records_json).map_err(|e| value_error(format!("sweep rows: {e} (columns terrain, gait, speed, cot, stb and success are needed)")))?;
    let mut out = Vec::with_capacity(inputs.len());
    for (i, r) in inputs.iter().enumerate() {
        if !(r.speed.is_finite() && r.cot.is_finite() && r.stb.is_finite()) {
            return Err(value_error(format!("sweep rows: row {i}: speed, cot and stb must be finite numbers")));
        }
        let terrain: TerrainSpec = r.terrain.parse().map_err(|e| value_error(format!("sweep rows: row {i}: terrain: {e}")))?;
        out.push(TrialRecord { terrain: quadgait_experiments::sweep::terrain_class(&terrain), gait: r.gait, speed: r.speed, cot: r.cot, stb: r.stb, failed: !r.success });
    }
    Ok(out)
}

/// quadgait's incline map of sweep rows (terrain, gait, speed, mean_speed, cot, stb, success; terrains
/// `flat` and `slope:DEG` only) for `coefficients` (default 0.1, …, 0.9): the map file's JSON, with the
/// maps of the views of the ground ahead under `ahead` and the fallbacks under `source`.
#[pyfunction]
#[pyo3(signature = (records_json, coefficients=None))]
pub fn build_incline_map(records_json: &str, coefficients: Option<Vec<f64>>) -> PyResult<String> {
    let inputs: Vec<MapInput> = serde_json::from_str(records_json).map_err(|e| value_error(format!("sweep rows: {e}")))?;
    let mut trials = Vec::with_capacity(inputs.len());
    for (i, r) in inputs.iter().enumerate() {
        let terrain: TerrainSpec = r.terrain.parse().map_err(|e| value_error(format!("sweep rows: row {i}: terrain: {e}")))?;
        let (incline, crossing) = match (quadgait_experiments::sweep::terrain_incline(&terrain), quadgait_experiments::sweep::terrain_crossing(&terrain)) {
            (Some(i), _) => (i, None),
            (None, Some((from, onto))) => (onto, Some(from)),
            (None, None) => return Err(value_error(format!("sweep rows: row {i}: terrain '{terrain}': an incline map is swept on flat, slope:DEG and incline-onto-incline (sections:D/FROM,L/DEG) terrains only"))),
        };
        let mean_speed = r.mean_speed.filter(|v| v.is_finite()).ok_or_else(|| value_error(format!("sweep rows: row {i}: mean_speed is needed (eligibility checks the speed held)")))?;
        trials.push(InclineTrial { incline, gait: r.gait, speed: r.speed, mean_speed, cot: r.cot, stb: r.stb, failed: !r.success, crossing });
    }
    let cs = coefficients.unwrap_or_else(|| MAP_COEFFICIENTS.to_vec());
    let maps = quadgait_experiments::sweep_maps::incline_maps_of_trials(&trials, &cs).map_err(|e| value_error(format!("build_incline_map: {e}")))?;
    Ok(quadgait_experiments::sweep_maps::incline_maps_value(&maps).to_string())
}

/// The velocity-gait map of sweep rows (a JSON list of objects with terrain, gait, speed, cot, stb,
/// success) for stability weights `coefficients` (default 0.1, 0.3, 0.5, 0.7, 0.9).
#[pyfunction]
#[pyo3(signature = (records_json, coefficients=None))]
pub fn build_map(records_json: &str, coefficients: Option<Vec<f64>>) -> PyResult<GaitMap> {
    let recs = trial_records(records_json)?;
    let cs = coefficients.unwrap_or_else(|| MAP_COEFFICIENTS.to_vec());
    build_gait_map(&recs, &cs).map(|inner| GaitMap { inner }).map_err(|e| value_error(format!("build_map: {e}")))
}

/// The strategy comparison on `course`; returns `(table_json, result_json)`. `sweep_json` (sweep rows)
/// gives Wang's terrain-agnostic map; without it, the map's c = 0.5 rows stand in.
/// `seed` is a development seed (run i has `seed + i`); the held-out evaluation seeds (docs/strategy.md)
/// are `quadgait reproduce`'s alone and raise ValueError.
#[pyfunction]
#[pyo3(signature = (map, course="flat-slope", runs=30, seed=0, sweep_json=None, estimate_terrain=false, jobs=None, actuators="go2", state="estimated", incline_map_json=None, methods=None, config=None, sections_json=None))]
#[allow(clippy::too_many_arguments)]
pub fn run_strategy(
    py: Python<'_>,
    map: &GaitMap,
    course: &str,
    runs: usize,
    seed: u64,
    sweep_json: Option<&str>,
    estimate_terrain: bool,
    jobs: Option<usize>,
    actuators: &str,
    state: &str,
    incline_map_json: Option<&str>,
    methods: Option<Vec<String>>,
    config: Option<std::path::PathBuf>,
    sections_json: Option<&str>,
) -> PyResult<(String, String)> {
    let settings = crate::settings::settings(config, sections_json)?;
    let policy = settings.policy().map_err(|e| value_error(e.to_string()))?;
    let state: quadgait_harness::StateSource = state.parse().map_err(|e| value_error(format!("state: {e}")))?;
    let actuators: quadgait_harness::Actuators = actuators.parse().map_err(|e| value_error(format!("actuators: {e}")))?;
    if runs == 0 {
        return Err(value_error("runs: must be at least 1"));
    }
    let course = if course.ends_with(".toml") { Course::from_toml_file(std::path::Path::new(course)) } else { Course::named(course) }.map_err(|e| experiment_error(&e))?;
    let maps = match sweep_json {
        Some(rows) => StrategyMaps::from_cells(map.inner.clone(), &cell_means(&trial_records(rows)?)),
        None => StrategyMaps::from_map(map.inner.clone()).map_err(|e| experiment_error(&e))?,
    };
    let maps = match incline_map_json {
        Some(text) => match quadgait_experiments::sweep_maps::read_incline_maps(text).map_err(|e| value_error(format!("incline_map: {e}")))? {
            (_, Some(preview)) => maps.with_preview(preview),
            (blind, None) => maps.with_incline(blind),
        },
        None => maps,
    };
    let maps = StrategyMaps { policy, ..maps };
    let methods: Vec<Method> = match methods {
        Some(names) => names.iter().map(|n| n.parse::<Method>().map_err(|e| value_error(format!("methods: {e}")))).collect::<PyResult<_>>()?,
        None if maps.incline.is_some() => Method::comparison(0.5).into_iter().filter(|m| maps.preview.is_some() || !matches!(m, Method::Lookahead { .. })).collect(),
        None => Method::TABLE_I.to_vec(),
    };
    if methods.is_empty() {
        return Err(value_error("methods: give at least one"));
    }
    let jobs = default_jobs(jobs)?;
    let sensing = TerrainSensing::for_state(state, estimate_terrain);
    let model = RobotModel::go2();
    let (result, signal) = interruptible(py, |stop| strategy_result(&model, &maps, &methods, &StrategyPlan { course, runs, seed, seeds: SeedSet::Development, sensing, actuators, state, jobs, settings: settings.clone() }, stop, None))?;
    if let Some(signal) = signal {
        return Err(signal);
    }
    let result = result.map_err(|e| experiment_error(&e))?;
    Ok((serde_json::to_string(&result.table).expect("a table serialises"), serde_json::to_string(&result).expect("a result serialises")))
}
