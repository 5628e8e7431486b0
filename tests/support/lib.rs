//! Helpers shared by the cross-crate tests in `tests/`.

use std::path::PathBuf;

#[path = "skip.rs"]
pub mod skip;
use skip::{skip, Cause};

/// The reference data folder `../shared` next to the checkout (the official Go2 files, the paper), or
/// `None` with a message saying the test is skipped. Override with `QUADGAIT_SHARED`.
pub fn shared_dir(test: &str) -> Option<PathBuf> {
    let dir = std::env::var_os("QUADGAIT_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared"));
    if dir.join("go2").is_dir() {
        Some(dir)
    } else {
        skip(test, &format!("reference folder {} is absent (set QUADGAIT_SHARED to point at it)", dir.display()), Cause::MissingDependency);
        None
    }
}
