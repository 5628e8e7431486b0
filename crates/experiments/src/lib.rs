//! # quadgait-experiments
//!
//! The studies of quadgait, each on the closed-loop harness ([`quadgait_harness`]): the gait-transition
//! experiment (the paper's Fig. 5), sweeps (Fig. 6) and velocity-gait maps (Fig. 7), the multi-gait
//! strategy and its baselines on courses (Table I, Fig. 8), the acceptance matrix, push recovery, the
//! paper's findings checked against the data, and the gait layer's introspection. Results are data
//! (and resumable JSON Lines files); their presentation (figures, reports) is quadgait-report's, their
//! recording quadgait-record's.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod acceptance;
mod error;
pub mod findings;
pub mod introspect;
pub mod incline_sweeps;
pub mod jsonl;
pub mod robustness;
pub mod strategy;
pub mod sweep;
pub mod sweep_maps;
pub mod transition;

pub use error::ExperimentError;
/// Where a study's trials take their state from (the harness's choice), for the front ends.
pub use quadgait_harness::StateSource;
