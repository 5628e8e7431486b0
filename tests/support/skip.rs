//! How a test that cannot run says so, where a reader sees it.
//!
//! `cargo test` swallows the stderr of a passing test, so a skip printed there reads as a pass. A
//! skipped test here also appends `test: reason` to the file `$QUADGAIT_SKIP_LOG` (`./scripts/test`
//! sets it, and prints and counts its lines at the end). A skip for a missing dependency that
//! `.ci/run` installs (Unitree's simulator, Pinocchio, `unshare -n`, the reference folder) is a
//! failure under `CI=true`: there the dependency is part of the test. A skip for what the machine
//! measurably cannot do (hold real time) stays a skip everywhere, with its measurement.
//!
//! Included by path (`#[path = ".../tests/support/skip.rs"] mod skip;`) in every test crate.
#![allow(dead_code)]

use std::io::Write as _;

/// Why a test does not run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cause {
    /// Something `.ci/run` installs is missing: a failure on CI, a skip elsewhere.
    MissingDependency,
    /// The machine measurably cannot do what the test needs (e.g. wake a thread on time): a skip
    /// everywhere, given with the measurement.
    Machine,
}

/// Whether this is a CI run (`CI=true`, as CI sets it).
pub fn on_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true" || v == "1")
}

/// Records that `test` is skipped for `reason`; panics instead where `cause` is a missing
/// dependency and this is a CI run.
pub fn skip(test: &str, reason: &str, cause: Cause) {
    if cause == Cause::MissingDependency && on_ci() {
        panic!("{test}: {reason}; on CI this is a failure, not a skip (.ci/run installs it)");
    }
    let line = format!("{test}: {reason}");
    let _ = writeln!(std::io::stderr(), "skipped {line}");
    if let Some(path) = std::env::var_os("QUADGAIT_SKIP_LOG") {
        // One short line per append: whole lines from concurrent tests.
        if let Ok(mut f) = std::fs::OpenOptions::new().create(true).append(true).open(path) {
            let _ = f.write_all(format!("{}\n", line.replace('\n', " ")).as_bytes());
        }
    }
}
