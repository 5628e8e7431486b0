//! Why a trial could not run (as opposed to a robot that fell, which is a result).

use quadgait_control::ControlError;
use quadgait_sim_rapier::SimError;

/// A trial setting that cannot work: the field of [`TrialConfig`](crate::TrialConfig) (dotted for
/// nested ones, e.g. `push.time`) and why. Front ends map the field to their own names (a CLI flag, a
/// Python argument).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct TrialConfigError {
    /// The field.
    pub field: &'static str,
    /// Why.
    pub reason: String,
}

/// A settings document that cannot be used: where (the file, and the line when the reason is the
/// document's syntax or shape) and why (naming the field).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}{}: {reason}", line.map(|l| format!(":{l}")).unwrap_or_default())]
pub struct SettingsError {
    /// The file, or what else the settings came from (e.g. "keyword arguments").
    pub file: String,
    /// The line (1-based) the reason is found on, where the document's text is known.
    pub line: Option<usize>,
    /// Why, naming the field.
    pub reason: String,
}

/// Why a trial could not run.
#[derive(Debug, thiserror::Error)]
pub enum TrialError {
    /// A trial setting is invalid.
    #[error(transparent)]
    Config(#[from] TrialConfigError),
    /// The simulator refused.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The controller refused.
    #[error(transparent)]
    Control(#[from] ControlError),
    /// The settings document cannot be laid over the trial.
    #[error(transparent)]
    Settings(#[from] SettingsError),
}

impl TrialError {
    /// A config error for `field`.
    pub(crate) fn config(field: &'static str, reason: String) -> TrialError {
        TrialError::Config(TrialConfigError { field, reason })
    }
}
