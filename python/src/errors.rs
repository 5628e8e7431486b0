//! Rust errors as Python exceptions, all under `quadgait.Error`, each also a subclass of the built-in
//! exception a caller of the earlier versions caught (kept for compatibility):
//!
//! | exception | bases | raised for |
//! |---|---|---|
//! | `quadgait.Error` | `Exception` | the base of everything below |
//! | `quadgait.ConfigError` | `Error`, `ValueError` | a bad argument or setting (the message names it) |
//! | `quadgait.FileError` | `Error`, `OSError` | a file that cannot be read or written |
//! | `quadgait.FileNotFound` | `FileError`, `FileNotFoundError` | a file that does not exist |
//! | `quadgait.FileExists` | `FileError`, `FileExistsError` | an output that would be overwritten |
//! | `quadgait.SimulationError` | `Error`, `RuntimeError` | a run that could not go on (diverged, refused) |
//!
//! A field of a Rust configuration is named as is: the Python arguments carry the same names.

use pyo3::exceptions::{PyException, PyFileExistsError, PyFileNotFoundError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};
use pyo3::PyErr;
use quadgait_experiments::ExperimentError;
use quadgait_harness::TrialError;
use quadgait_model::{ModelError, ModelErrorKind};
use quadgait_sim_rapier::SimError;

/// The exception classes, made once per interpreter.
struct Classes {
    error: Py<PyType>,
    config: Py<PyType>,
    file: Py<PyType>,
    not_found: Py<PyType>,
    exists: Py<PyType>,
    simulation: Py<PyType>,
}

static CLASSES: PyOnceLock<Classes> = PyOnceLock::new();

fn class(py: Python<'_>, name: &str, doc: &str, bases: &[&Bound<'_, PyType>]) -> PyResult<Py<PyType>> {
    let dict = PyDict::new(py);
    dict.set_item("__module__", "quadgait")?;
    dict.set_item("__doc__", doc)?;
    let bases = PyTuple::new(py, bases)?;
    let made = py.import("builtins")?.getattr("type")?.call1((name, bases, dict))?;
    Ok(made.cast_into::<PyType>()?.unbind())
}

fn classes(py: Python<'_>) -> PyResult<&Classes> {
    CLASSES.get_or_try_init(py, || {
        let error = class(py, "Error", "The base of every quadgait error.", &[&py.get_type::<PyException>()])?;
        let e = error.bind(py);
        let config = class(py, "ConfigError", "A bad argument or setting; the message names it.", &[e, &py.get_type::<PyValueError>()])?;
        let file = class(py, "FileError", "A file that cannot be read or written.", &[e, &py.get_type::<PyOSError>()])?;
        let f = file.bind(py);
        let not_found = class(py, "FileNotFound", "A file that does not exist.", &[f, &py.get_type::<PyFileNotFoundError>()])?;
        let exists = class(py, "FileExists", "An output that would overwrite a file.", &[f, &py.get_type::<PyFileExistsError>()])?;
        let simulation = class(py, "SimulationError", "A run that could not go on (a diverged simulation, a refused controller).", &[e, &py.get_type::<PyRuntimeError>()])?;
        Ok(Classes { error, config, file, not_found, exists, simulation })
    })
}

/// Adds the classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let c = classes(py)?;
    for (name, cls) in [("Error", &c.error), ("ConfigError", &c.config), ("FileError", &c.file), ("FileNotFound", &c.not_found), ("FileExists", &c.exists), ("SimulationError", &c.simulation)] {
        m.add(name, cls.clone_ref(py))?;
    }
    Ok(())
}

fn raise(pick: fn(&Classes) -> &Py<PyType>, message: String) -> PyErr {
    Python::attach(|py| match classes(py) {
        Ok(c) => PyErr::from_type(pick(c).bind(py).clone(), message),
        Err(e) => e,
    })
}

/// A bad argument.
pub fn value_error(message: impl Into<String>) -> PyErr {
    raise(|c| &c.config, message.into())
}

/// A run that could not go on.
pub fn runtime_error(message: impl Into<String>) -> PyErr {
    raise(|c| &c.simulation, message.into())
}

/// A file error without an io::Error at hand (e.g. an output that exists).
pub fn file_error(message: impl Into<String>, kind: std::io::ErrorKind) -> PyErr {
    match kind {
        std::io::ErrorKind::NotFound => raise(|c| &c.not_found, message.into()),
        std::io::ErrorKind::AlreadyExists => raise(|c| &c.exists, message.into()),
        _ => raise(|c| &c.file, message.into()),
    }
}

/// A file that cannot be read or written.
pub fn io_error(path: &std::path::Path, e: &std::io::Error) -> PyErr {
    file_error(format!("{}: {e}", path.display()), e.kind())
}

/// A robot model that cannot be loaded: a file error if the file cannot be read, a config error if its
/// content is bad.
pub fn model_error(e: &ModelError) -> PyErr {
    match &e.kind {
        ModelErrorKind::Io(io) => io_error(&e.file, io),
        _ => value_error(e.to_string()),
    }
}

/// A simulator error: a config error for bad settings and inputs, a simulation error for a diverged run.
pub fn sim_error(e: &SimError) -> PyErr {
    match e {
        SimError::Diverged { .. } => runtime_error(e.to_string()),
        _ => value_error(e.to_string()),
    }
}

/// A trial error.
pub fn trial_error(e: &TrialError) -> PyErr {
    match e {
        TrialError::Config(c) => value_error(format!("{}: {}", c.field, c.reason)),
        TrialError::Sim(s) => sim_error(s),
        TrialError::Control(_) => runtime_error(e.to_string()),
        TrialError::Settings(_) => value_error(e.to_string()),
    }
}

/// A study's error.
pub fn experiment_error(e: &ExperimentError) -> PyErr {
    match e {
        ExperimentError::Config { field, reason } => value_error(format!("{field}: {reason}")),
        ExperimentError::Trial(t) => trial_error(t),
        ExperimentError::MapLookup { .. } => value_error(format!("map: {e}")),
        ExperimentError::Io { path, source } => io_error(path, source),
        ExperimentError::File { .. } => file_error(e.to_string(), std::io::ErrorKind::InvalidData),
        ExperimentError::Journal(_) => file_error(e.to_string(), std::io::ErrorKind::InvalidData),
        ExperimentError::Threads(_) => value_error(format!("jobs: {e}")),
        ExperimentError::Interrupted => runtime_error("interrupted"),
    }
}
