//! Which of the runtime's behaviours a study runs: the studies' own, the daemon's, or the studies'
//! with some of the daemon's elements (an ablation).

use std::fmt;
use std::str::FromStr;

use quadgait_runtime::{HeightBySpeed, RuntimeConfig};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The runtime's behaviour in a study: which of the daemon's elements (what it learned against
/// unitree_mujoco; docs/daemon.md) it runs on top of the studies' own. Timing stays the study's
/// (one control period per physics step, the MPC solved in the period that asks): what differs is
/// what the robot does.
///
/// Written `study` (none), `daemon` (all), or `study+ELEMENT[+ELEMENT…]` with the elements
/// `over-feet`, `height-by-speed`, `walk-as-trot`, `swing-on-motors`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Behaviour {
    /// Standing, the COM held over the centre of the feet (`stand_over_feet`); the studies' own:
    /// over the nominal stance.
    pub over_feet: bool,
    /// The body's height by speed ([`HeightBySpeed::GO2`]: 0.31 m to 0.5 m/s, 0.34 m from 1 m/s);
    /// the studies' own: the controller's fixed `body_height`.
    pub height_by_speed: bool,
    /// A walk stepped in the start gait for its first second (`walk_after`); the studies' own: the
    /// walk requested at once.
    pub walk_as_trot: bool,
    /// Every swing leg under the joint law with its PD on the motors (the daemon's swing settings);
    /// the studies' own: the controller's swing laws, their PD in the control loop.
    pub swing_on_motors: bool,
}

const ELEMENTS: [&str; 4] = ["over-feet", "height-by-speed", "walk-as-trot", "swing-on-motors"];

impl Behaviour {
    /// The studies' own.
    pub const STUDY: Behaviour = Behaviour { over_feet: false, height_by_speed: false, walk_as_trot: false, swing_on_motors: false };
    /// The daemon's ([`RuntimeConfig::at_loop_hz`]'s).
    pub const DAEMON: Behaviour = Behaviour { over_feet: true, height_by_speed: true, walk_as_trot: true, swing_on_motors: true };

    fn elements(self) -> [bool; 4] {
        [self.over_feet, self.height_by_speed, self.walk_as_trot, self.swing_on_motors]
    }

    /// Puts this behaviour into `runtime` (a study's settings, whose controller, height and walk
    /// delay are the studies' own).
    pub fn apply(self, runtime: &mut RuntimeConfig) {
        let daemon = RuntimeConfig::at_loop_hz(1.0 / runtime.period);
        if self.over_feet {
            runtime.controller.stand_over_feet = daemon.controller.stand_over_feet;
        }
        if self.height_by_speed {
            runtime.body_height = HeightBySpeed::GO2;
        }
        if self.walk_as_trot {
            runtime.walk_after = daemon.walk_after;
        }
        if self.swing_on_motors {
            runtime.controller.swing.laws = daemon.controller.swing.laws;
            runtime.controller.swing.on_motors = daemon.controller.swing.on_motors;
        }
    }

    /// How long a commanded walk is stepped in the start gait first (s).
    pub fn walk_delay(self) -> f64 {
        if self.walk_as_trot { RuntimeConfig::at_loop_hz(1000.0).walk_after } else { 0.0 }
    }
}

impl fmt::Display for Behaviour {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Behaviour::STUDY => f.write_str("study"),
            Behaviour::DAEMON => f.write_str("daemon"),
            b => {
                f.write_str("study")?;
                for (name, on) in ELEMENTS.iter().zip(b.elements()) {
                    if on {
                        write!(f, "+{name}")?;
                    }
                }
                Ok(())
            }
        }
    }
}

impl FromStr for Behaviour {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s == "daemon" {
            return Ok(Behaviour::DAEMON);
        }
        let mut parts = s.split('+');
        if parts.next() != Some("study") {
            return Err(format!("unknown behaviour '{s}'; valid: study, daemon, or study+ELEMENT[+ELEMENT...] with the elements {}", ELEMENTS.join(", ")));
        }
        let mut b = Behaviour::STUDY;
        for part in parts {
            let flag = match part {
                "over-feet" => &mut b.over_feet,
                "height-by-speed" => &mut b.height_by_speed,
                "walk-as-trot" => &mut b.walk_as_trot,
                "swing-on-motors" => &mut b.swing_on_motors,
                _ => return Err(format!("behaviour '{s}': unknown element '{part}'; valid: {}", ELEMENTS.join(", "))),
            };
            if *flag {
                return Err(format!("behaviour '{s}': '{part}' is given twice"));
            }
            *flag = true;
        }
        Ok(b)
    }
}

impl Serialize for Behaviour {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Behaviour {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let s = String::deserialize(deserializer)?;
        s.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_behaviour_is_written_and_read_back_and_a_bad_one_is_refused_naming_the_part() {
        for s in ["study", "daemon", "study+height-by-speed", "study+over-feet+swing-on-motors"] {
            assert_eq!(s.parse::<Behaviour>().unwrap().to_string(), s);
        }
        assert_eq!("study+over-feet+height-by-speed+walk-as-trot+swing-on-motors".parse::<Behaviour>(), Ok(Behaviour::DAEMON));
        assert!("robot".parse::<Behaviour>().unwrap_err().contains("unknown behaviour 'robot'"));
        assert!("study+fast".parse::<Behaviour>().unwrap_err().contains("unknown element 'fast'"));
        assert!("study+over-feet+over-feet".parse::<Behaviour>().unwrap_err().contains("given twice"));
    }
}
