//! What a reproduction runs with, and why it stops (shared by `reproduce` and its strategy stages).

use std::path::{Path, PathBuf};

use quadgait_experiments::strategy::SeedSet;
use quadgait_experiments::sweep::{read_results, SweepConfig, RESULTS_FILE};
use quadgait_experiments::sweep_maps::Energy;
use quadgait_harness::{Actuators, StateSource};

/// What to reproduce and where.
#[derive(Clone, Debug)]
pub struct ReproduceConfig {
    /// The small variant (a 24-trial sweep, 3 runs per method and course, short holds, two courses of
    /// the held-out family with one run each).
    pub quick: bool,
    /// The output folder.
    pub out: PathBuf,
    /// Worker threads.
    pub jobs: usize,
    /// Show progress on stderr.
    pub progress: bool,
    /// The robot's actuators.
    pub actuators: Actuators,
    /// Which CoT the maps (and the findings and orderings) use.
    pub energy: Energy,
    /// Where the controller's state comes from.
    pub state: StateSource,
    /// The seeds of the course runs: [`SeedSet::Evaluation`] (the held-out ones, and the held-out
    /// family of random courses: the acceptance) or [`SeedSet::Development`] (seed 0, the runs the
    /// strategy is tuned on; no family).
    pub seeds: SeedSet,
    /// Finished reproductions whose findings the report's ablation table sets beside this one's.
    pub compare: Vec<PathBuf>,
    /// The settings document laid over every trial's defaults, and the policy settings of the maps'
    /// methods.
    pub settings: quadgait_harness::Settings,
}

/// Why the reproduction stopped.
#[derive(Debug, thiserror::Error)]
pub enum ReproduceError {
    /// Stopped by a signal; what finished is kept.
    #[error("interrupted: run the same command again to resume")]
    Interrupted,
    /// A stage failed.
    #[error("{stage}: {reason}")]
    Stage {
        /// The stage.
        stage: &'static str,
        /// Why.
        reason: String,
    },
}

/// Before a stage resumes the sweep in `dir`: a sweep there of another configuration than `config`
/// (one run by an earlier quadgait, whose reproduction swept other trials) is moved to
/// `<dir>.previous` (replacing an older one there), so that the stage starts afresh instead of
/// refusing to resume; nothing is deleted but an older `.previous`. `Some(new place)` if moved.
pub(crate) fn set_aside_other_sweep(dir: &Path, config: &SweepConfig, stage: &'static str) -> Result<Option<PathBuf>, ReproduceError> {
    let results = dir.join(RESULTS_FILE);
    if !results.exists() {
        return Ok(None);
    }
    if read_results(&results).is_ok_and(|file| file.header.config == *config) {
        return Ok(None);
    }
    let fail = |reason: String| ReproduceError::Stage { stage, reason };
    let mut name = dir.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".previous");
    let aside = dir.with_file_name(name);
    if aside.exists() {
        std::fs::remove_dir_all(&aside).map_err(|e| fail(format!("{}: cannot remove the older set-aside sweep: {e}", aside.display())))?;
    }
    std::fs::rename(dir, &aside).map_err(|e| fail(format!("{}: holds a sweep of another configuration and cannot be moved to {}: {e}", dir.display(), aside.display())))?;
    eprintln!("note: {} held a sweep of another configuration (an earlier quadgait's): moved to {}; sweeping afresh", dir.display(), aside.display());
    Ok(Some(aside))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sweep_of_another_configuration_is_set_aside_and_one_of_this_is_kept() {
        let root = std::env::temp_dir().join(format!("quadgait-set-aside-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&root);
        let dir = root.join("sweep-crossings").join("1.5");
        std::fs::create_dir_all(&dir).unwrap();
        let old = SweepConfig::crossings(1.5, true);
        let header = serde_json::json!({"format": "quadgait-sweep", "version": 1, "config": old});
        std::fs::write(dir.join(RESULTS_FILE), format!("{header}\n")).unwrap();
        assert_eq!(set_aside_other_sweep(&dir, &old, "incline sweep").unwrap(), None, "the same configuration resumes");
        assert!(dir.join(RESULTS_FILE).exists());
        let aside = set_aside_other_sweep(&dir, &SweepConfig::crossings(1.5, false), "incline sweep").unwrap().unwrap();
        assert_eq!(aside, root.join("sweep-crossings").join("1.5.previous"));
        assert!(!dir.exists() && aside.join(RESULTS_FILE).exists(), "moved, not deleted");
        assert_eq!(set_aside_other_sweep(&dir, &old, "incline sweep").unwrap(), None, "nothing there now");
        std::fs::remove_dir_all(&root).unwrap();
    }
}
