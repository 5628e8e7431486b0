//! # quadgait-report
//!
//! The presentation of quadgait's studies: figures ([`plot`], PNG or SVG through plotters), the strategy
//! comparison's tables and files ([`strategy_files`]), and [`reproduce`]: the whole paper — transitions,
//! sweep, maps, strategy tables — run (or resumed) into one folder with a report that sets every figure
//! and table beside the paper's values and says which findings hold.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod plot;
pub mod reproduce;
mod reproduce_setup;
mod reproduce_strategy;
pub mod strategy_files;
