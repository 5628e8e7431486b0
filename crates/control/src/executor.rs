//! Where the controller's MPC problems are solved: inline (the default, [`LocomotionController::tick`]
//! solves in the tick) or elsewhere through an [`MpcExecutor`]
//! ([`LocomotionController::tick_with`]), e.g. a solver thread of a robot's real-time loop.
//!
//! [`LocomotionController::tick`]: crate::LocomotionController::tick
//! [`LocomotionController::tick_with`]: crate::LocomotionController::tick_with

use quadgait_mpc::{ConvexMpc, MpcError, MpcInput, MpcSolution};

/// Solves the controller's MPC problems. A tick submits a problem and polls at once; a solution that is
/// not ready is polled again on later ticks (the controller keeps its forces meanwhile, and starts no
/// new solve while one is pending).
pub trait MpcExecutor {
    /// Starts solving `input` (or solves it now).
    fn submit(&mut self, input: &MpcInput<'_>) -> Result<(), MpcError>;
    /// The solution of the submitted problem once it is ready; `None` while it is being solved.
    fn poll(&mut self) -> Option<Result<MpcSolution, MpcError>>;
}

/// Solves in the calling thread: `submit` solves, `poll` returns the solution (the tick's own).
pub struct InlineMpc {
    pub(crate) mpc: ConvexMpc,
    result: Option<Result<MpcSolution, MpcError>>,
}

impl InlineMpc {
    /// An inline executor of its own solver of `config`.
    pub fn new(config: quadgait_mpc::MpcConfig) -> Result<InlineMpc, MpcError> {
        Ok(InlineMpc::of(ConvexMpc::new(config)?))
    }

    pub(crate) fn of(mpc: ConvexMpc) -> InlineMpc {
        InlineMpc { mpc, result: None }
    }
}

impl MpcExecutor for InlineMpc {
    fn submit(&mut self, input: &MpcInput<'_>) -> Result<(), MpcError> {
        self.result = Some(self.mpc.solve(input));
        Ok(())
    }
    fn poll(&mut self) -> Option<Result<MpcSolution, MpcError>> {
        self.result.take()
    }
}

/// Solves in the calling thread, and hands each solution over one poll later: at the tick after the
/// submitting one, as a solver thread does whose answer the next tick waits for (the robot daemon's
/// in lock-step). A closed loop run in process with it gives the daemon's forces bit for bit.
pub struct DelayedMpc {
    mpc: ConvexMpc,
    result: Option<Result<MpcSolution, MpcError>>,
    polls: u32,
}

impl DelayedMpc {
    /// A delayed executor of its own solver of `config`.
    pub fn new(config: quadgait_mpc::MpcConfig) -> Result<DelayedMpc, MpcError> {
        Ok(DelayedMpc { mpc: ConvexMpc::new(config)?, result: None, polls: 0 })
    }
}

impl MpcExecutor for DelayedMpc {
    fn submit(&mut self, input: &MpcInput<'_>) -> Result<(), MpcError> {
        self.result = Some(self.mpc.solve(input));
        self.polls = 0;
        Ok(())
    }

    fn poll(&mut self) -> Option<Result<MpcSolution, MpcError>> {
        self.polls += 1;
        // The submitting tick's own poll: the solution is taken from the next tick on.
        if self.polls == 1 { None } else { self.result.take() }
    }
}
