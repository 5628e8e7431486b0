//! The runtime driving a plant in process: each control period the plant's sensor frame goes to the
//! [`Runtime`], which advances its [`RuntimeState`], its twelve motor commands to the plant's motors, and the plant steps one
//! period of physics. It is the robot daemon's lock-step loop without the transport: the frame of
//! each period is the one the last period's commands led to, every reading is new and one LowState
//! period after the one before, and the MPC's solution comes one period after its submission (as
//! the daemon's solver thread gives it in lock-step). The same plant, seed and script give the
//! daemon's commands bit for bit.

use quadgait_control::MpcExecutor;
use quadgait_model::{MotorCommand, JOINT_COUNT};
use quadgait_runtime::{CommandRefused, DriveCommand, HeightScan, Perception, Runtime, RuntimeState};
use quadgait_sim_rapier::SimError;

use crate::plant::Plant;

/// A plant and the runtime driving it.
pub struct ClosedLoop<P: Plant> {
    plant: P,
    runtime: Runtime,
    state: RuntimeState,
    mpc: Box<dyn MpcExecutor + Send>,
    steps_per_period: usize,
    periods: u64,
}

impl<P: Plant> ClosedLoop<P> {
    /// `runtime` driving `plant` from `state`, its MPC solved by `mpc`. The runtime's period must be a
    /// whole number of the plant's physics steps.
    pub fn new(plant: P, runtime: Runtime, state: RuntimeState, mpc: Box<dyn MpcExecutor + Send>) -> Result<ClosedLoop<P>, String> {
        let period = runtime.config().period;
        let steps = (period / plant.dt()).round();
        if !(steps >= 1.0 && (steps * plant.dt() - period).abs() < 1e-9) {
            return Err(format!("period: {period} s is not a whole number of the plant's {} s physics steps", plant.dt()));
        }
        Ok(ClosedLoop { plant, runtime, state, mpc, steps_per_period: steps as usize, periods: 0 })
    }

    /// One control period: the frame, the runtime's commands, a period of physics under them. Returns
    /// the commands the motors were given.
    pub fn step(&mut self) -> Result<[MotorCommand; JOINT_COUNT], SimError> {
        self.step_observed(Perception::Estimated, &mut |_, _| {})
    }

    /// [`ClosedLoop::step`], the controller's state and ground from `perception` (the estimator's, or
    /// given: e.g. the plant's truth), and `observe` called after
    /// every physics step of the period with the plant and the runtime.
    pub fn step_observed(&mut self, perception: Perception<'_>, observe: &mut dyn FnMut(&P, &RuntimeState)) -> Result<[MotorCommand; JOINT_COUNT], SimError> {
        let frame = self.plant.read();
        let period = self.runtime.config().period;
        // The first reading is the one before the first counted (as the daemon's): no interval yet.
        let sample = (self.periods > 0).then_some(period);
        let commands = *self.runtime.step_perceiving(&mut self.state, &frame, period, 0.0, sample, self.mpc.as_mut(), perception);
        self.plant.actuate(&commands);
        for _ in 0..self.steps_per_period {
            self.plant.step()?;
            observe(&self.plant, &self.state);
        }
        self.periods += 1;
        Ok(commands)
    }

    /// The plant.
    pub fn plant(&self) -> &P {
        &self.plant
    }

    /// The plant, for what happens to the robot from outside.
    pub fn plant_mut(&mut self) -> &mut P {
        &mut self.plant
    }

    /// The runtime.
    pub fn runtime(&self) -> &Runtime {
        &self.runtime
    }

    /// The runtime's state.
    pub fn state(&self) -> &RuntimeState {
        &self.state
    }

    /// The runtime's state, for actions and fault injection.
    pub fn state_mut(&mut self) -> &mut RuntimeState {
        &mut self.state
    }

    /// A height scan of the ground ahead to the runtime (its gait policy).
    pub fn see_ahead(&mut self, scan: &HeightScan) {
        self.runtime.see_ahead(&mut self.state, scan);
    }

    /// A motion command to the runtime (refused, the motion unchanged, outside its command limits).
    pub fn drive(&mut self, command: &DriveCommand) -> Result<(), CommandRefused> {
        self.runtime.drive(&mut self.state, command)
    }

    /// Control periods run.
    pub fn periods(&self) -> u64 {
        self.periods
    }
}
