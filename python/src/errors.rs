//! Rust errors as Python exceptions: ValueError for bad arguments, OSError (or a subclass) for files,
//! RuntimeError for a run that could not go on. The message is the Rust one.

use experiments::quadgait_model::{ModelError, ModelErrorKind};
use experiments::sim_rapier::SimError;
use experiments::trial::TrialError;
use pyo3::exceptions::{PyFileExistsError, PyFileNotFoundError, PyOSError, PyRuntimeError, PyValueError};
use pyo3::PyErr;

/// A bad argument.
pub fn value_error(message: impl Into<String>) -> PyErr {
    PyValueError::new_err(message.into())
}

/// A file that cannot be read or written.
pub fn io_error(path: &std::path::Path, e: &std::io::Error) -> PyErr {
    let message = format!("{}: {e}", path.display());
    match e.kind() {
        std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err(message),
        std::io::ErrorKind::AlreadyExists => PyFileExistsError::new_err(message),
        _ => PyOSError::new_err(message),
    }
}

/// A robot model that cannot be loaded: OSError if the file cannot be read, ValueError if its content is bad.
pub fn model_error(e: &ModelError) -> PyErr {
    match &e.kind {
        ModelErrorKind::Io(io) => io_error(&e.file, io),
        _ => value_error(e.to_string()),
    }
}

/// A simulator error: ValueError for bad settings and inputs, RuntimeError for a diverged simulation.
pub fn sim_error(e: &SimError) -> PyErr {
    match e {
        SimError::Diverged { .. } => PyRuntimeError::new_err(e.to_string()),
        _ => value_error(e.to_string()),
    }
}

/// A trial error.
pub fn trial_error(e: &TrialError) -> PyErr {
    match e {
        TrialError::Input(_) => value_error(e.to_string()),
        TrialError::Sim(s) => sim_error(s),
        TrialError::Control(_) => PyRuntimeError::new_err(e.to_string()),
    }
}
