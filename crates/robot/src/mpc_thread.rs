//! The MPC on its own thread. Clarabel allocates in every solve (its timers; see the control crate's
//! allocation test), and a solve's worst case (≈ 1.5 ms under load, of a 2 ms period) does not fit
//! beside the rest of a period, so the real-time loop hands each problem to a solver thread through a
//! lock-free triple buffer and takes the solution back through another, one period later: the loop
//! never waits for the solver. A solution that is not back by then is taken when it comes (counted as
//! late); meanwhile the controller keeps its forces. In lock-step the next period waits for the
//! solution instead, so runs are bit-identical.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::{self, JoinHandle, Thread};
use std::time::Duration;

use quadgait_control::MpcExecutor;
use quadgait_mpc::{ConvexMpc, MpcConfig, MpcError, MpcInput, MpcProblem, MpcSolution};
use triple_buffer::{triple_buffer, Input, Output};


type Answer = (u64, Option<Result<MpcSolution, MpcError>>);

/// The loop's side: an [`MpcExecutor`] that solves on the solver thread.
pub struct ThreadedMpc {
    problems: Input<(u64, MpcProblem)>,
    answers: Output<Answer>,
    solver: Thread,
    handle: Option<JoinHandle<()>>,
    stop: Arc<AtomicBool>,
    submitted: u64,
    /// Lock-step: a poll after the submitting period waits for the solution.
    wait: bool,
    /// Polls since the last submit (the submitting period's own poll is the first).
    polls: u32,
}

impl ThreadedMpc {
    /// Starts the solver thread with its own solver of `config` (at `SCHED_FIFO` `priority` if given
    /// and permitted); `wait`: the period after a submit waits for the solution (lock-step runs).
    pub fn start(config: MpcConfig, wait: bool, priority: Option<i32>) -> Result<ThreadedMpc, MpcError> {
        let mut mpc = ConvexMpc::new(config)?;
        let (problems, mut problems_out) = triple_buffer(&(0u64, MpcProblem::new(config.horizon)));
        let (mut answers_in, answers) = triple_buffer(&(0u64, None));
        let stop = Arc::new(AtomicBool::new(false));
        let stopping = stop.clone();
        let handle = thread::Builder::new()
            .name("quadgait-mpc".into())
            .spawn(move || {
                if let Some(p) = priority {
                    // SAFETY: sets this thread's own scheduling; refused silently without the permission
                    // (the loop's grant reports it).
                    unsafe {
                        let param = libc::sched_param { sched_priority: p };
                        libc::pthread_setschedparam(libc::pthread_self(), libc::SCHED_FIFO, &param);
                    }
                }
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
        Ok(ThreadedMpc { problems, answers, solver: handle.thread().clone(), handle: Some(handle), stop, submitted: 0, wait, polls: 0 })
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
        self.polls = 0;
        Ok(())
    }

    fn poll(&mut self) -> Option<Result<MpcSolution, MpcError>> {
        self.polls += 1;
        // The submitting period's own poll: the solution is taken from the next period on.
        if self.polls == 1 {
            return None;
        }
        loop {
            self.answers.update();
            let answer = self.answers.output_buffer_mut();
            if answer.0 == self.submitted
                && let Some(result) = answer.1.take()
            {
                return Some(result);
            }
            if !self.wait {
                return None;
            }
            // Lock-step: not real time; let the solver have the core.
            std::thread::yield_now();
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
