//! # quadgait-gait-core
//!
//! The gait layer of quadgait, small enough to embed in a robot daemon: `no_std`, allocation-free and
//! free of `unsafe`. It implements the method of `SPEC.md` §1–4 and §6:
//!
//! - [`Leg`]: the canonical leg order FR, FL, RR, RL (the Unitree SDK order).
//! - [`GaitId`] and [`Gait`]: the five gaits (walk, trot, bound, run, trot-run) as duty factor β and
//!   per-leg lift-off phase φ, plus a stride period T; any user gait with β ∈ (0,1), φ ∈ [0,1), T > 0.
//! - [`Transition`]: the eight directed transitions of the paper's Eq. 2–5, linear in time over T_s.
//! - [`GaitFsm`] and [`ActionPlan`]: the gait state machine of the paper's Fig. 3 and its table of actions.
//! - [`GaitScheduler`]: advances the gait clock, drives the FSM and transitions, answers per-leg contact
//!   state and phase, and the contact schedule over an MPC horizon.
//! - [`GaitMap`]: the velocity-gait map (terrain class × c × speed → gait) with nearest-speed lookup.
//! - [`InclineMap`]: the map indexed by incline (swept inclines, downhill included × c × speed → gait
//!   and whether it was eligible), and [`GaitSelector`]: selection from it with hysteresis and a dwell;
//!   [`PreviewMaps`]: one such map per view of the ground ahead ([`Ahead`]: unseen, same, rise, drop).
//!
//! Conventions: SI units; a leg is in swing while `(p − φ) mod 1 < 1 − β` for the gait clock `p ∈ [0,1)`.
//!
//! ```
//! use quadgait_gait_core::{Contact, GaitId, GaitScheduler, SchedulerConfig};
//!
//! let mut s = GaitScheduler::new(SchedulerConfig::default(), GaitId::Trot)?;
//! s.request(GaitId::Bound)?; // the FSM orders the actions; each transition runs over T_s
//! for _ in 0..1000 {
//!     s.step(0.001)?; // advance the gait clock by 1 ms
//! }
//! assert_eq!(s.gait(), GaitId::Bound);
//! let mut horizon = [[Contact::Stance; 4]; 10];
//! s.contact_horizon(0.025, &mut horizon)?; // the contact schedule for the MPC
//! # Ok::<(), quadgait_gait_core::ScheduleError>(())
//! ```
//!
//! Features: `std` (default) adds nothing but `std` availability for downstream conveniences; `serde`
//! derives (de)serialisation for gait ids, gaits and maps (maps are validated when deserialised).
#![cfg_attr(not(any(test, feature = "std")), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod fsm;
mod gait;
mod leg;
#[cfg(feature = "serde")]
pub mod per_gait;
mod gait_map;
mod incline_map;
mod phase;
mod preview;
mod scheduler;
mod selector;
mod transition;

pub use fsm::{Action, ActionPlan, GaitFsm};
pub use gait::{Gait, GaitError, GaitId, GaitPeriods, GaitSet, UnknownGait, GAIT_NAMES};
pub use leg::{Contact, Leg, LegContacts, LEG_COUNT};
pub use gait_map::{GaitMap, MapError, TerrainClass, MAX_MAP_C_VALUES, MAX_MAP_SPEEDS, MAX_MAP_TERRAINS};
pub use incline_map::{InclineMap, MapCell, Selection, MAX_INCLINE_MAP_CELLS, MAX_INCLINE_MAP_C_VALUES, MAX_INCLINE_MAP_SPEEDS, MAX_MAP_INCLINES};
pub use preview::{Ahead, PreviewMaps};
pub use scheduler::{GaitScheduler, LegPhase, ScheduleError, SchedulerConfig, DEFAULT_TRANSITION_DURATION};
pub use selector::{GaitSelector, SelectorConfig, SelectorCounts, SelectorStep};
pub use transition::{Transition, TransitionError};
