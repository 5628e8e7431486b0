//! Which of the runtime's behaviours a study runs: the studies' own, or the daemon's.

use std::fmt;
use std::str::FromStr;

use quadgait_runtime::{HeightBySpeed, RuntimeConfig};
use serde::{Deserialize, Serialize};

/// The runtime's behaviour in a study. Timing stays the study's in both (one control period per
/// physics step, the MPC solved in the period that asks): what differs is what the robot does.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Behaviour {
    /// The studies' own: the body carried at the controller's fixed `body_height`, standing over the
    /// nominal stance, every gait stepped from the start gait at once, the swing legs' laws of the
    /// controller's settings with their PD in the control loop.
    #[default]
    Study,
    /// The daemon's ([`RuntimeConfig::at_loop_hz`]'s, learned against unitree_mujoco; docs/daemon.md):
    /// standing over the feet (`stand_over_feet`), the body's height by speed
    /// ([`HeightBySpeed::GO2`]), a walk started as the start gait for its first second
    /// (`walk_after`), every swing leg under the joint law with its PD on the motors.
    Daemon,
}

impl Behaviour {
    /// Both, the studies' first.
    pub const ALL: [Behaviour; 2] = [Behaviour::Study, Behaviour::Daemon];

    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Behaviour::Study => "study",
            Behaviour::Daemon => "daemon",
        }
    }

    /// Puts this behaviour into `runtime` (a study's settings, whose controller, height and walk
    /// delay are the studies' own).
    pub fn apply(self, runtime: &mut RuntimeConfig) {
        if self == Behaviour::Daemon {
            let daemon = RuntimeConfig::at_loop_hz(1.0 / runtime.period);
            runtime.body_height = HeightBySpeed::GO2;
            runtime.walk_after = daemon.walk_after;
            runtime.controller.stand_over_feet = daemon.controller.stand_over_feet;
            runtime.controller.swing.laws = daemon.controller.swing.laws;
            runtime.controller.swing.on_motors = daemon.controller.swing.on_motors;
        }
    }

    /// How long a commanded walk is stepped in the start gait first (s).
    pub fn walk_delay(self) -> f64 {
        match self {
            Behaviour::Study => 0.0,
            Behaviour::Daemon => RuntimeConfig::at_loop_hz(1000.0).walk_after,
        }
    }
}

impl fmt::Display for Behaviour {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Behaviour {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Behaviour::ALL.into_iter().find(|v| v.name() == s).ok_or_else(|| format!("unknown behaviour '{s}'; valid: study, daemon"))
    }
}
