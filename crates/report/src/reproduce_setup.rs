//! What a reproduction runs with, and why it stops (shared by `reproduce` and its strategy stages).

use std::path::PathBuf;

use quadgait_experiments::sweep_maps::Energy;
use quadgait_harness::{Actuators, StateSource};

/// What to reproduce and where.
#[derive(Clone, Debug)]
pub struct ReproduceConfig {
    /// The small variant (a 24-trial sweep, 3 runs per method and course, short holds).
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
    /// Finished reproductions whose findings the report's ablation table sets beside this one's.
    pub compare: Vec<PathBuf>,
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
