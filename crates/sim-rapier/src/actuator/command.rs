//! The delay of joint commands ([`MotorCommand`]: the Go2's motor drivers' form) on their way to the drivers.

use quadgait_model::{MotorCommand, JOINT_COUNT};

/// A fixed delay line of whole-robot commands: what goes in at step k comes out at step k + d. Before
/// the first command has come through, the motors hold zero torque.
#[derive(Clone, Debug)]
pub struct CommandDelay {
    slots: Vec<[MotorCommand; JOINT_COUNT]>,
    next: usize,
}

impl CommandDelay {
    /// A delay of `steps` steps (0: a command acts in the step it is given).
    pub fn new(steps: usize) -> CommandDelay {
        CommandDelay { slots: vec![[MotorCommand::default(); JOINT_COUNT]; steps], next: 0 }
    }

    /// The delay in steps.
    pub fn steps(&self) -> usize {
        self.slots.len()
    }

    /// Puts `command` in and returns the one that acts now.
    pub fn push(&mut self, command: [MotorCommand; JOINT_COUNT]) -> [MotorCommand; JOINT_COUNT] {
        if self.slots.is_empty() {
            return command;
        }
        let out = std::mem::replace(&mut self.slots[self.next], command);
        self.next = (self.next + 1) % self.slots.len();
        out
    }

    /// Forgets every command in flight.
    pub fn clear(&mut self) {
        self.slots.fill([MotorCommand::default(); JOINT_COUNT]);
        self.next = 0;
    }
}
