//! Where the runtime is, and what one period did.

use quadgait_gait_core::GaitId;
use quadgait_model::{JOINT_COUNT, LEG_COUNT};
use serde::Serialize;

/// Where the runtime is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    /// Waiting for a reading that can be used (a unit IMU quaternion, finite values) of a robot at
    /// rest for 0.3 s: damping.
    Wait,
    /// Joint PD from wherever the joints are to the stand pose.
    StandUp,
    /// The controller standing on four feet.
    Balance,
    /// Walking.
    Walk,
    /// Slowing to a stop before lying down.
    Stopping,
    /// The controller lowering the body on four feet to the crouch, then the motors holding it.
    LieDown,
    /// Lying, done: the crouch held by the motors' PD.
    Done,
    /// A fault: damping.
    Damping,
}

impl Phase {
    /// The name in status lines.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Wait => "wait",
            Phase::StandUp => "stand-up",
            Phase::Balance => "balance",
            Phase::Walk => "walk",
            Phase::Stopping => "stopping",
            Phase::LieDown => "lie-down",
            Phase::Done => "done",
            Phase::Damping => "damping",
        }
    }
}

/// What one period did, for the status line and the records.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Telemetry {
    /// Time since the first reading (s).
    pub time: f64,
    /// Estimated base position (world, m).
    pub position: [f64; 3],
    /// Estimated base velocity (world, m/s).
    pub velocity: [f64; 3],
    /// Forward speed along the heading (estimated, m/s).
    pub forward_speed: f64,
    /// The ramped speed command (m/s).
    pub speed_command: f64,
    /// The gait now.
    pub gait: Option<GaitId>,
    /// The estimated incline along the heading (deg).
    pub incline_deg: f64,
    /// Distance walked (estimated, m).
    pub distance: f64,
    /// Positive mechanical work of the motors (J).
    pub energy: f64,
    /// Battery energy (J; from the frame's battery power, zero where the robot does not report it).
    pub battery_energy: f64,
    /// Torques that hit a limit this period.
    pub saturated: u32,
    /// The gaits walked so far, in order (in the daemon's summary, not in each period's record).
    #[serde(skip)]
    pub gaits_walked: GaitsWalked,
    /// Estimated base orientation (w, x, y, z).
    pub orientation: [f64; 4],
    /// Joint angles as read (rad).
    pub q: [f64; JOINT_COUNT],
    /// Joint velocities as read (rad/s).
    pub qd: [f64; JOINT_COUNT],
    /// The torques commanded, or predicted from the PD gains (N·m).
    pub tau: [f64; JOINT_COUNT],
    /// The estimator's contact trust per foot.
    pub contact_trust: [f64; LEG_COUNT],
    /// The last MPC solve's time (ms).
    pub mpc_ms: f64,
    /// The IMU's specific force as read (m/s², IMU frame).
    pub accelerometer: [f64; 3],
    /// The IMU's angular velocity as read (rad/s, IMU frame).
    pub gyroscope: [f64; 3],
}

/// The gaits walked, in the order they were walked: a gait is entered once it is held outside a
/// transition for a period, and again only after another gait. Fixed-size (the loop does not
/// allocate): past [`GaitsWalked::CAPACITY`] entries, further gaits are counted, not kept.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GaitsWalked {
    entries: [Option<(GaitId, f64)>; GaitsWalked::CAPACITY],
    len: usize,
    current: Option<GaitId>,
    dropped: u32,
}

impl GaitsWalked {
    /// The entries kept.
    pub const CAPACITY: usize = 16;

    /// Notes that `gait` is walked at walk time `at` (s); a gait already last in the list is not repeated.
    pub fn note(&mut self, gait: GaitId, at: f64) {
        if self.current == Some(gait) {
            return;
        }
        self.current = Some(gait);
        if self.len < Self::CAPACITY {
            self.entries[self.len] = Some((gait, at));
            self.len += 1;
        } else {
            self.dropped += 1;
        }
    }

    /// The gaits in order, each with the walk time (s) it began.
    pub fn iter(&self) -> impl Iterator<Item = (GaitId, f64)> + '_ {
        self.entries[..self.len].iter().flatten().copied()
    }

    /// Gaits entered after the list was full.
    pub fn dropped(&self) -> u32 {
        self.dropped
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaits_are_kept_in_order_a_repeat_only_after_another_gait() {
        let mut w = GaitsWalked::default();
        for (g, t) in [(GaitId::Trot, 0.0), (GaitId::Trot, 0.1), (GaitId::Walk, 4.2), (GaitId::Trot, 8.3), (GaitId::TrotRun, 12.1)] {
            w.note(g, t);
        }
        let got: Vec<_> = w.iter().collect();
        assert_eq!(got, [(GaitId::Trot, 0.0), (GaitId::Walk, 4.2), (GaitId::Trot, 8.3), (GaitId::TrotRun, 12.1)]);
        for i in 0..40 {
            w.note(if i % 2 == 0 { GaitId::Bound } else { GaitId::Trot }, 20.0 + i as f64);
        }
        assert_eq!(w.iter().count(), GaitsWalked::CAPACITY);
        assert_eq!(w.dropped(), 40 - (GaitsWalked::CAPACITY as u32 - 4));
    }
}
