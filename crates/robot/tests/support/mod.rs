//! What the robot crate's tests share: where Unitree's SDK and simulator are, and the Python that runs them.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::Command;

#[path = "../../../../tests/support/skip.rs"]
pub mod skip;
use skip::{skip, Cause};

/// The workspace root.
pub fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `../shared/third_party` (or `$QUADGAIT_SHARED/third_party`), or `None` with a message that `test` is skipped.
pub fn third_party(test: &str) -> Option<PathBuf> {
    let shared = std::env::var_os("QUADGAIT_SHARED").map(PathBuf::from).unwrap_or_else(|| workspace().join("../shared"));
    let dir = shared.join("third_party");
    if dir.join("unitree_sdk2_python").is_dir() {
        Some(dir)
    } else {
        skip(test, &format!("Unitree's SDK is absent ({} not found; set QUADGAIT_SHARED)", dir.display()), Cause::MissingDependency);
        None
    }
}

/// The Python with mujoco and cyclonedds (`.ci/run` makes `target/unitree-env`; override with
/// `QUADGAIT_UNITREE_PYTHON`), or `None` with a message that `test` is skipped.
pub fn unitree_python(test: &str) -> Option<PathBuf> {
    let python = std::env::var_os("QUADGAIT_UNITREE_PYTHON").map(PathBuf::from).unwrap_or_else(|| workspace().join("target/unitree-env/bin/python"));
    let ok = Command::new(&python).args(["-c", "import cyclonedds, mujoco, numpy"]).output().map(|o| o.status.success()).unwrap_or(false);
    if ok {
        Some(python)
    } else {
        skip(test, &format!("{} cannot import cyclonedds, mujoco and numpy (.ci/run installs them; set QUADGAIT_UNITREE_PYTHON)", python.display()), Cause::MissingDependency);
        None
    }
}
