//! # experiments
//!
//! Composes quadgait's crates into what a user runs: introspection of the gait layer, trials, sweeps,
//! the multi-gait strategy and its baselines, recordings and plots. The `quadgait` binary is a thin
//! argument layer over this crate; the Python package is a thin layer over it too.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod acceptance;
pub mod bench;
pub mod findings;
pub mod introspect;
pub mod jsonl;
pub mod maps;
pub mod plot;
pub mod record;
pub mod reproduce;
pub mod robustness;
pub mod timeseries;
pub mod stand;
pub mod strategy;
pub mod sweep;
pub mod transition;
pub mod trial;

pub use gait_core;
pub use quadgait_model;
pub use sim_rapier;
pub use control;
pub use foxglove;
pub use metrics;
