//! The controller's state: everything a tick reads and writes besides its model, so that a controller
//! can be snapshotted and restored (a restored controller continues bit-identically), and the commands
//! it takes.

use std::time::Duration;

use nalgebra::Vector3;
use quadgait_gait_core::{Contact, GaitScheduler, LegContacts};
use quadgait_model::LEG_COUNT;

/// A command to the controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command {
    /// Forward speed along the ground, in the heading direction (m/s). Ramped at the configured
    /// acceleration limit.
    pub forward_speed: f64,
    /// Lateral speed (m/s, positive to the left).
    pub lateral_speed: f64,
    /// Yaw rate (rad/s, positive turns left).
    pub yaw_rate: f64,
    /// Height of the COM above the ground along its normal (m); `None` keeps the configured height.
    pub body_height: Option<f64>,
}

impl Command {
    /// Standing still.
    pub const STAND: Command = Command { forward_speed: 0.0, lateral_speed: 0.0, yaw_rate: 0.0, body_height: None };

    /// Forward at `speed`.
    pub fn forward(speed: f64) -> Command {
        Command { forward_speed: speed, ..Command::STAND }
    }
}

/// Whether the robot stands on four feet or follows its gait.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// All four feet in stance, the MPC holding the body.
    Stand,
    /// Feet follow the gait scheduler.
    Locomote,
}

/// Running statistics of the controller.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ControllerStats {
    /// MPC solves attempted.
    pub mpc_solves: u64,
    /// Solves that gave no usable plan (iteration limit, infeasible, numerical failure).
    pub mpc_failures: u64,
    /// Solves that converged only to reduced accuracy (their plan is used).
    pub mpc_almost_solved: u64,
    /// Ticks that ran on the fallback forces (the last valid plan, then the balance controller).
    pub fallback_ticks: u64,
    /// Total wall time spent in the MPC.
    pub mpc_time: Duration,
    /// Slowest MPC solve.
    pub mpc_max_time: Duration,
    /// Ticks on which at least one torque hit its limit.
    pub saturated_ticks: u64,
    /// Solutions that arrived after the tick that submitted their problem ([`MpcExecutor`](crate::MpcExecutor) off the loop).
    pub mpc_late: u64,
    /// MPC periods without a new solve because the last one was still running.
    pub mpc_skipped: u64,
}

/// Everything that changes from tick to tick, but the MPC's solver cache (see [`ControllerSnapshot`]).
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerState {
    pub(crate) scheduler: GaitScheduler,
    pub(crate) mode: Mode,
    pub(crate) command: Command,
    /// The ramped forward speed command (m/s).
    pub(crate) speed: f64,
    /// Where the COM should be in the ground plane: integrated from the command, kept within
    /// `MAX_POSITION_LAG` of the COM. It gives the MPC's position weights integral action on speed.
    pub(crate) desired_xy: Option<[f64; 2]>,
    /// ∫(θ − θ_ref) dt, bounded so that k times it stays within the configured limit.
    pub(crate) pitch_error_integral: f64,
    /// Where each swing foot lifted off (world).
    pub(crate) liftoff: [Vector3<f64>; LEG_COUNT],
    /// Footholds of swing feet; the foot itself for stance feet (world).
    pub(crate) targets: [Vector3<f64>; LEG_COUNT],
    pub(crate) last_contacts: LegContacts,
    /// The stance forces in use (world, N).
    pub(crate) forces: [Vector3<f64>; LEG_COUNT],
    /// Control ticks since `forces` were planned.
    pub(crate) forces_age: usize,
    pub(crate) mpc_ok: bool,
    /// The tick whose MPC solve has not come back yet.
    pub(crate) mpc_pending: Option<u64>,
    pub(crate) last_mpc_time: Duration,
    pub(crate) tick: u64,
    pub(crate) stats: ControllerStats,
    pub(crate) feet_world: [Vector3<f64>; LEG_COUNT],
    pub(crate) saturated: u16,
}

/// A controller's state with its MPC solver cache: taken with
/// [`LocomotionController::snapshot`](crate::LocomotionController::snapshot), put back with
/// [`LocomotionController::restore`](crate::LocomotionController::restore).
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerSnapshot {
    /// The state.
    pub state: ControllerState,
    /// The MPC's solver cache.
    pub mpc: quadgait_mpc::MpcCacheState,
}

impl ControllerState {
    /// The state of a controller that has not ticked yet: standing, `forces` sharing `weight` (N).
    pub(crate) fn initial(scheduler: GaitScheduler, weight: f64) -> ControllerState {
        ControllerState {
            scheduler,
            mode: Mode::Stand,
            command: Command::STAND,
            speed: 0.0,
            desired_xy: None,
            pitch_error_integral: 0.0,
            liftoff: [Vector3::zeros(); LEG_COUNT],
            targets: [Vector3::zeros(); LEG_COUNT],
            last_contacts: [Contact::Stance; LEG_COUNT],
            forces: [Vector3::new(0.0, 0.0, weight / 4.0); LEG_COUNT],
            forces_age: 0,
            mpc_ok: true,
            mpc_pending: None,
            last_mpc_time: Duration::ZERO,
            tick: 0,
            stats: ControllerStats::default(),
            feet_world: [Vector3::zeros(); LEG_COUNT],
            saturated: 0,
        }
    }
}
