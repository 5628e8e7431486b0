//! When a trial counts as a fall (SPEC §5).

use quadgait_model::Ground;
use crate::physics::Physics;
use serde::Serialize;

/// Fall thresholds. Defaults: base origin below 0.12 m above the ground, roll or pitch relative to the
/// ground beyond 45°; a body other than a foot on the ground and a non-finite state are falls too.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FallThresholds {
    /// Lowest allowed height of the base origin above the ground (m).
    pub min_height: f64,
    /// Largest allowed |roll| and |pitch − ground pitch| (rad).
    pub max_tilt: f64,
}

impl Default for FallThresholds {
    fn default() -> Self {
        FallThresholds { min_height: 0.12, max_tilt: 45f64.to_radians() }
    }
}

/// A fall, if the robot's state says so, with its reason and time.
pub fn fall_check(sim: &dyn Physics, falls: &FallThresholds) -> Option<String> {
    let s = sim.state();
    let t = sim.terrain();
    let p = s.base_position;
    let height = p.z - t.height(p.x, p.y);
    if height < falls.min_height {
        return Some(format!("base {height:.3} m above the ground at t = {:.2} s", s.time));
    }
    let (roll, pitch, _) = s.roll_pitch_yaw();
    let relative_pitch = pitch - t.ground_pitch(p.x, p.y);
    if roll.abs() > falls.max_tilt || relative_pitch.abs() > falls.max_tilt {
        return Some(format!("tilted (roll {:.0}°, pitch {:.0}° from the ground) at t = {:.2} s", roll.to_degrees(), relative_pitch.to_degrees(), s.time));
    }
    sim.non_foot_ground_contact().map(|body| format!("'{body}' touched the ground at t = {:.2} s", s.time))
}
