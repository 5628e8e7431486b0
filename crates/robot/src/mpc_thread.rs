//! The MPC on its own thread. Clarabel allocates in every solve (its timers; see the control crate's
//! allocation test), so the real-time loop hands each problem to a solver thread through a lock-free
//! triple buffer and takes the solution back through another. The loop waits for the solution up to a
//! budget within its period: when it comes in time (the usual case: a solve takes ≈ 0.4 ms of a 2 ms
//! period) the forces apply in the same tick, as inline; when not, the controller keeps its forces and
//! takes the solution on a later tick. In lock-step the wait has no budget, so runs are bit-identical.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::{self, JoinHandle, Thread};
use std::time::Duration;

use quadgait_control::MpcExecutor;
use quadgait_mpc::{ConvexMpc, MpcConfig, MpcError, MpcInput, MpcProblem, MpcSolution};
use triple_buffer::{triple_buffer, Input, Output};

use crate::rt::now_ns;

type Answer = (u64, Option<Result<MpcSolution, MpcError>>);

/// The loop's side: an [`MpcExecutor`] that solves on the solver thread.
pub struct ThreadedMpc {
    problems: Input<(u64, MpcProblem)>,
    answers: Output<Answer>,
    solver: Thread,
    handle: Option<JoinHandle<()>>,
    stop: Arc<AtomicBool>,
    submitted: u64,
    /// How long `poll` right after `submit` waits (`None`: until the solution comes).
    budget: Option<Duration>,
    waiting_since: u64,
}

impl ThreadedMpc {
    /// Starts the solver thread with its own solver of `config`; `budget` is the longest wait for a
    /// solution in the tick that submitted it (`None`: wait for it, for lock-step runs).
    pub fn start(config: MpcConfig, budget: Option<Duration>) -> Result<ThreadedMpc, MpcError> {
        let mut mpc = ConvexMpc::new(config)?;
        let (problems, mut problems_out) = triple_buffer(&(0u64, MpcProblem::new(config.horizon)));
        let (mut answers_in, answers) = triple_buffer(&(0u64, None));
        let stop = Arc::new(AtomicBool::new(false));
        let stopping = stop.clone();
        let handle = thread::Builder::new()
            .name("quadgait-mpc".into())
            .spawn(move || {
                let mut done = 0u64;
                while !stopping.load(Ordering::Acquire) {
                    let (id, problem) = problems_out.read();
                    if *id > done {
                        let solution = mpc.solve(&problem.input());
                        done = *id;
                        answers_in.write((done, Some(solution)));
                    } else {
                        thread::park_timeout(Duration::from_millis(5));
                    }
                }
            })
            .map_err(|e| MpcError::Config { field: "solver thread", reason: e.to_string() })?;
        Ok(ThreadedMpc { problems, answers, solver: handle.thread().clone(), handle: Some(handle), stop, submitted: 0, budget, waiting_since: 0 })
    }
}

impl MpcExecutor for ThreadedMpc {
    fn submit(&mut self, input: &MpcInput<'_>) -> Result<(), MpcError> {
        self.submitted += 1;
        let slot = self.problems.input_buffer_mut();
        slot.0 = self.submitted;
        slot.1.copy_from(input);
        self.problems.publish();
        self.solver.unpark();
        self.waiting_since = now_ns();
        Ok(())
    }

    fn poll(&mut self) -> Option<Result<MpcSolution, MpcError>> {
        loop {
            self.answers.update();
            let answer = self.answers.output_buffer_mut();
            if answer.0 == self.submitted
                && let Some(result) = answer.1.take()
            {
                return Some(result);
            }
            match self.budget {
                Some(b) if now_ns().saturating_sub(self.waiting_since) >= b.as_nanos() as u64 => return None,
                _ => std::hint::spin_loop(),
            }
        }
    }
}

impl Drop for ThreadedMpc {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Release);
        self.solver.unpark();
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}
