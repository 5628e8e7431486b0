//! Settings from Python: a TOML file (`config=`) and keyword arguments per section (`controller=`,
//! `estimator=`, `plant=`, `sensors=`, `policy=`), laid over the same Rust structs and defaults as
//! the command line's `--config`.

use std::path::PathBuf;

use pyo3::prelude::*;
use quadgait_harness::Settings;

use crate::errors::{file_error, value_error};

/// The settings of `config` (a TOML file) with the sections of `sections_json` (a JSON object of
/// section → table, from keyword arguments) laid over it.
pub fn settings(config: Option<PathBuf>, sections_json: Option<&str>) -> PyResult<Settings> {
    let file = match &config {
        Some(path) if !path.exists() => return Err(file_error(format!("config: {}: no such file", path.display()), std::io::ErrorKind::NotFound)),
        Some(path) => Settings::load(path).map_err(|e| value_error(format!("config: {e}")))?,
        None => Settings::default(),
    };
    let Some(text) = sections_json else {
        return Ok(file);
    };
    let json: serde_json::Value = serde_json::from_str(text).map_err(|e| value_error(format!("settings: {e}")))?;
    let table = match toml::Value::try_from(&json) {
        Ok(toml::Value::Table(t)) => t,
        Ok(_) => return Err(value_error("settings: not a table of sections")),
        Err(e) => return Err(value_error(format!("keyword arguments: {e} (None is not a setting: leave the key out for the default)"))),
    };
    if table.is_empty() {
        return Ok(file);
    }
    let source = match &config {
        Some(path) => format!("{} and keyword arguments", path.display()),
        None => "keyword arguments".to_string(),
    };
    file.laid_under(&table, &source).map_err(|e| value_error(e.to_string()))
}

/// The settings document of `config` and `sections_json` as JSON (a sweep's `settings`).
#[pyfunction]
#[pyo3(signature = (config=None, sections_json=None))]
pub fn resolve_settings(config: Option<PathBuf>, sections_json: Option<&str>) -> PyResult<String> {
    let settings = settings(config, sections_json)?;
    serde_json::to_string(&settings).map_err(|e| value_error(format!("settings: {e}")))
}
