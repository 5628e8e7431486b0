//! What the robot is told to do: a [`DriveCommand`] (speeds, yaw rate, gait) or an [`Action`], from the
//! command line, a local JSON-lines socket, the wireless remote or the gait strategy. A command out of
//! range is refused with a message naming the field and the range, never clamped.

use std::fmt;

use quadgait_gait_core::GaitId;
use serde::{Deserialize, Serialize};

/// The ranges a command must lie in.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CommandLimits {
    /// Forward speed range (m/s): the speeds the acceptance matrix covers on the Go2 in simulation.
    pub forward: [f64; 2],
    /// Largest lateral speed either way (m/s).
    pub lateral: f64,
    /// Largest yaw rate either way (rad/s).
    pub yaw_rate: f64,
}

impl Default for CommandLimits {
    fn default() -> Self {
        CommandLimits { forward: [0.0, 2.7], lateral: 0.3, yaw_rate: 1.0 }
    }
}

/// A motion command: each field set replaces the current value, each `None` keeps it.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DriveCommand {
    /// Forward speed (m/s).
    pub forward: Option<f64>,
    /// Lateral speed (m/s, positive to the left).
    pub lateral: Option<f64>,
    /// Yaw rate (rad/s, positive turns left).
    pub yaw_rate: Option<f64>,
    /// The gait (overrides the strategy's choice).
    pub gait: Option<GaitId>,
}

/// A change of what the robot does.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Action {
    /// Leave standing and walk (at the commanded speed and gait).
    Walk,
    /// Stop walking, lie down and exit (code 0).
    Stop,
    /// Damping at once and exit with an error (an emergency stop).
    Damp,
}

/// One message of the JSON-lines command protocol: a drive command, an action, or both
/// (`{"forward": 1.0, "gait": "trot"}`, `{"action": "walk"}`, `{"action": "stop"}`). Unknown fields
/// are refused.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CommandMessage {
    /// Forward speed (m/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub forward: Option<f64>,
    /// Lateral speed (m/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lateral: Option<f64>,
    /// Yaw rate (rad/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub yaw_rate: Option<f64>,
    /// The gait.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gait: Option<GaitId>,
    /// The action.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub action: Option<Action>,
}

impl CommandMessage {
    /// The motion part.
    pub fn drive(&self) -> DriveCommand {
        DriveCommand { forward: self.forward, lateral: self.lateral, yaw_rate: self.yaw_rate, gait: self.gait }
    }
}

/// A command refused: which field, its value, the range.
#[derive(Clone, Debug, PartialEq)]
pub struct CommandRefused {
    /// The field.
    pub field: &'static str,
    /// Why.
    pub reason: String,
}

impl fmt::Display for CommandRefused {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.reason)
    }
}

impl std::error::Error for CommandRefused {}

impl CommandLimits {
    /// Checks every field `command` sets.
    pub fn check(&self, command: &DriveCommand) -> Result<(), CommandRefused> {
        let within = |field: &'static str, v: Option<f64>, lo: f64, hi: f64, unit: &str| match v {
            Some(v) if !(v.is_finite() && (lo..=hi).contains(&v)) => Err(CommandRefused { field, reason: format!("{v} {unit} is outside [{lo}, {hi}] {unit} (refused, not clamped)") }),
            _ => Ok(()),
        };
        within("forward", command.forward, self.forward[0], self.forward[1], "m/s")?;
        within("lateral", command.lateral, -self.lateral, self.lateral, "m/s")?;
        within("yaw_rate", command.yaw_rate, -self.yaw_rate, self.yaw_rate, "rad/s")
    }
}

/// The motion the robot is to follow: speeds, yaw rate, and the gait (`None`: the strategy's choice).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Motion {
    /// Forward speed (m/s).
    pub forward: f64,
    /// Lateral speed (m/s).
    pub lateral: f64,
    /// Yaw rate (rad/s).
    pub yaw_rate: f64,
    /// The gait asked for.
    pub gait: Option<GaitId>,
}

impl Motion {
    /// This motion with the fields of `command` applied.
    pub fn with(mut self, command: &DriveCommand) -> Motion {
        self.forward = command.forward.unwrap_or(self.forward);
        self.lateral = command.lateral.unwrap_or(self.lateral);
        self.yaw_rate = command.yaw_rate.unwrap_or(self.yaw_rate);
        self.gait = command.gait.or(self.gait);
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_the_protocol_and_refuses_out_of_range() {
        let m: CommandMessage = serde_json::from_str(r#"{"forward": 1.0, "gait": "trot-run"}"#).unwrap();
        assert_eq!(m.drive().forward, Some(1.0));
        assert_eq!(m.drive().gait, Some(GaitId::TrotRun));
        assert_eq!(m.action, None);
        let m: CommandMessage = serde_json::from_str(r#"{"action": "stop"}"#).unwrap();
        assert_eq!(m.action, Some(Action::Stop));
        assert!(serde_json::from_str::<CommandMessage>(r#"{"fast": 1}"#).is_err(), "unknown fields are refused");
        let limits = CommandLimits::default();
        let refused = limits.check(&DriveCommand { forward: Some(4.0), ..DriveCommand::default() }).unwrap_err();
        assert_eq!(refused.field, "forward");
        assert!(refused.to_string().contains("4 m/s is outside [0, 2.7]"), "{refused}");
        assert!(limits.check(&DriveCommand { yaw_rate: Some(f64::NAN), ..DriveCommand::default() }).is_err());
        assert!(limits.check(&DriveCommand { forward: Some(2.7), lateral: Some(-0.3), ..DriveCommand::default() }).is_ok());
    }
}
