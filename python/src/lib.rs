//! The native part of the `quadgait` Python package: thin pyo3 bindings over the harness, experiments
//! and record crates.
//! Python-side conveniences (pandas frames, Dask) live in `python/quadgait/__init__.py`; every
//! computation is here, in Rust, with the GIL released.

use pyo3::prelude::*;

mod arrays;
mod batch;
mod errors;
mod estimation;
mod gaits;
mod interrupt;
mod settings;
mod sim;
mod trial;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // numpy is imported lazily on the first array; an interrupt pending at that moment would make the
    // import fail inside a call, so import it now.
    let _ = numpy::PyArray1::<f64>::zeros(m.py(), 1, false);
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_function(wrap_pyfunction!(gaits::gaits, m)?)?;
    m.add_function(wrap_pyfunction!(gaits::fsm_path, m)?)?;
    m.add_class::<gaits::GaitMap>()?;
    m.add_function(wrap_pyfunction!(trial::run_trial, m)?)?;
    m.add_class::<sim::Sim>()?;
    m.add_class::<estimation::Estimator>()?;
    m.add_function(wrap_pyfunction!(batch::sweep_trials, m)?)?;
    m.add_function(wrap_pyfunction!(batch::run_sweep_trial, m)?)?;
    m.add_function(wrap_pyfunction!(batch::run_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(batch::build_map, m)?)?;
    m.add_function(wrap_pyfunction!(batch::build_incline_map, m)?)?;
    m.add_function(wrap_pyfunction!(batch::run_strategy, m)?)?;
    m.add_function(wrap_pyfunction!(settings::resolve_settings, m)?)?;
    Ok(())
}
