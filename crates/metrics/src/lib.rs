//! # quadgait-metrics
//!
//! The indices of SPEC §5 and the map building of SPEC §6, from plain signals (no simulator):
//!
//! - [`TrialMeter`]: accumulates, tick by tick, the positive mechanical energy W = ∫ Σ max(τ_i ω_i, 0) dt,
//!   the distance along the ground Δs (the base velocity projected on the ground's tangent plane,
//!   integrated as a path length), the cost of transport CoT = W / (m g Δs) over the window and per stride,
//!   and the stability index STB averaged over time.
//! - [`stability_index`]: the instantaneous STB = 0.7·|v_n|/max(|v_b|, 0.05) + |θ_b − θ_t| + |φ_b| +
//!   0.3·(|θ̇_b| + |φ̇_b|).
//! - [`combined_index`]: J_e = c·STB + (1 − c)·CoT, and [`FAILED_COT`], [`FAILED_STB`]: the caps a fallen
//!   trial scores.
//! - [`median`], [`quantile`]: order statistics of samples.
//! - [`build_map`]: per terrain class and c, the gait of lowest mean J_e at each swept speed, as gait-core's
//!   [`GaitMap`](quadgait_gait_core::GaitMap) (the paper's two-class map).
//! - [`build_incline_map`]: per swept incline and c, the eligible gait (every repetition up and at the
//!   commanded speed, [`tracks_speed`]) of lowest mean J_e, with explicit fallbacks, as gait-core's
//!   [`InclineMap`](quadgait_gait_core::InclineMap).
//! - [`wilson`], [`bootstrap_mean`], [`compare_paired`]: intervals and paired comparisons between methods.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod incline_maps;
mod indices;
mod intervals;
mod map_building;
mod meter;
mod motors;
mod stats;

pub use incline_maps::{build_incline_map, build_incline_map_ahead, build_preview_maps, crossing_column, incline_cells, incline_cells_ahead, PreviewBuild, tracks_speed, Fallback, InclineCell, InclineMapBuild, InclineTrial};
pub use indices::{combined_index, euler_rates, stability_index, FAILED_COT, FAILED_ELECTRICAL_COT, FAILED_STB, STB_SPEED_FLOOR};
pub use intervals::{bootstrap_mean, compare_paired, sign_test, wilson, Interval, IntervalError, PairedComparison};
pub use map_building::{build_map, cell_means, CellMean, MapBuildError, TrialRecord, MAP_COEFFICIENTS};
pub use meter::{MeterSample, TrialMeter, TrialMetrics};
pub use motors::{JointSpeedStats, MotorMetrics, MotorSample};
pub use stats::{median, quantile};
