//! The actuators: what stands between a controller's joint command and the torque on the links.
//!
//! Two worlds, chosen by [`Actuators`]:
//! - **ideal**: the torque commanded is the torque applied, clamped to the URDF effort limit, in the
//!   same step, at any speed; no rotor inertia, no friction (the world of the paper's reproduction
//!   before issue 17, kept bit for bit).
//! - **go2**: the Go2's GO-M8010-6 joint motors ([`MotorParameters::GO2`], every value cited in
//!   `docs/actuators.md`):
//!   1. the motor driver's law `τ + kp(q* − q) + kd(q̇* − q̇)` evaluated every simulator step on the
//!      true joint state ([`MotorCommand`]);
//!   2. a command delay: a command given at step k acts from step k + d ([`ActuatorConfig::command_delay`]);
//!   3. the torque–speed envelope of a current- and voltage-limited motor ([`MotorParameters::available_torque`]);
//!   4. reflected rotor inertia (armature), a velocity correction after each Rapier step (an
//!      articulated-body solve, in the simulator); viscous damping; stiction-aware Coulomb friction
//!      ([`MotorParameters::coulomb_torque`]: it holds a joint still below the friction torque);
//!   5. electrical power `P = τ_m ω_m + I²R` per motor ([`MotorParameters::electrical_power`]).

mod command;
mod motor;

pub use command::CommandDelay;
pub use motor::{MotorParameters, MotorPower};

use serde::{Deserialize, Serialize};

use crate::error::SimError;

/// Which actuators the simulated robot has.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Actuators {
    /// Ideal torque sources: any torque up to the effort limit at any speed, at once.
    Ideal,
    /// The Go2's motors: envelope, armature, friction, driver law, delay, electrical power.
    #[default]
    Go2,
}

impl Actuators {
    /// Both, ideal first.
    pub const ALL: [Actuators; 2] = [Actuators::Ideal, Actuators::Go2];

    /// The name used in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Actuators::Ideal => "ideal",
            Actuators::Go2 => "go2",
        }
    }
}

impl std::fmt::Display for Actuators {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Actuators {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "ideal" => Ok(Actuators::Ideal),
            "go2" => Ok(Actuators::Go2),
            other => Err(format!("unknown actuators '{other}' (expected ideal or go2)")),
        }
    }
}

/// The actuator settings of a simulation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ActuatorConfig {
    /// The world: ideal or the Go2's motors.
    pub kind: Actuators,
    /// Motor of each joint of a leg: hip (abduction), thigh (hip pitch), calf (knee). Used by the go2
    /// world for everything, and by both worlds for the electrical power (so an ideal run can be
    /// costed in watts too). In a settings file: a table keyed by joint (`hip`, `thigh`, `calf`).
    #[serde(with = "motor::per_joint")]
    pub motors: [MotorParameters; 3],
    /// Time from a command to its action (s), a whole number of simulator steps. The go2 default,
    /// 2 ms, is one period of the Go2's 500 Hz low-level command loop (docs/actuators.md); the ideal
    /// world has none.
    pub command_delay: f64,
    /// Share of negative electrical power (a motor braking harder than its copper loss) returned to the
    /// battery, in [0, 1]. Default 0: the Go2's drivers are assumed to burn it (docs/actuators.md).
    pub regeneration: f64,
}

impl ActuatorConfig {
    /// The ideal world.
    pub const fn ideal() -> ActuatorConfig {
        ActuatorConfig { kind: Actuators::Ideal, motors: MotorParameters::GO2, command_delay: 0.0, regeneration: 0.0 }
    }

    /// The Go2's motors with the cited defaults.
    pub const fn go2() -> ActuatorConfig {
        ActuatorConfig { kind: Actuators::Go2, motors: MotorParameters::GO2, command_delay: 0.002, regeneration: 0.0 }
    }

    /// The defaults of `kind`.
    pub const fn of(kind: Actuators) -> ActuatorConfig {
        match kind {
            Actuators::Ideal => ActuatorConfig::ideal(),
            Actuators::Go2 => ActuatorConfig::go2(),
        }
    }

    /// The motor of joint `joint` (canonical order: hip, thigh, calf of FR, FL, RR, RL).
    pub fn motor(&self, joint: usize) -> &MotorParameters {
        &self.motors[joint % 3]
    }

    /// The command delay in whole steps of `dt`, or an error if it is not a whole number of steps.
    pub fn delay_steps(&self, dt: f64) -> Result<usize, SimError> {
        let bad = |reason: String| Err(SimError::Config { field: "actuators.command_delay", reason });
        if !(self.command_delay.is_finite() && (0.0..=0.1).contains(&self.command_delay)) {
            return bad(format!("{} s is outside [0, 0.1]", self.command_delay));
        }
        let steps = self.command_delay / dt;
        if (steps - steps.round()).abs() > 1e-6 {
            return bad(format!("{} s is not a whole number of {} s steps", self.command_delay, dt));
        }
        Ok(steps.round() as usize)
    }

    /// Checks every field against the step `dt`; the error names the field and the reason.
    pub fn validate(&self, dt: f64) -> Result<(), SimError> {
        self.delay_steps(dt)?;
        if !(self.regeneration.is_finite() && (0.0..=1.0).contains(&self.regeneration)) {
            return Err(SimError::Config { field: "actuators.regeneration", reason: format!("{} is not an efficiency in [0, 1]", self.regeneration) });
        }
        for (name, m) in ["hip", "thigh", "calf"].iter().zip(&self.motors) {
            m.validate().map_err(|(field, reason)| SimError::Config { field: motor_field(name, field), reason })?;
        }
        Ok(())
    }
}

impl Default for ActuatorConfig {
    fn default() -> Self {
        ActuatorConfig::of(Actuators::default())
    }
}

/// `actuators.<joint>.<field>` as a static string.
fn motor_field(joint: &str, field: &'static str) -> &'static str {
    const FIELDS: [&str; 8] = ["peak_torque", "no_load_speed", "gear_ratio", "armature", "viscous", "coulomb", "torque_constant", "resistance"];
    const NAMES: [[&str; 8]; 3] = [
        ["actuators.hip.peak_torque", "actuators.hip.no_load_speed", "actuators.hip.gear_ratio", "actuators.hip.armature", "actuators.hip.viscous", "actuators.hip.coulomb", "actuators.hip.torque_constant", "actuators.hip.resistance"],
        ["actuators.thigh.peak_torque", "actuators.thigh.no_load_speed", "actuators.thigh.gear_ratio", "actuators.thigh.armature", "actuators.thigh.viscous", "actuators.thigh.coulomb", "actuators.thigh.torque_constant", "actuators.thigh.resistance"],
        ["actuators.calf.peak_torque", "actuators.calf.no_load_speed", "actuators.calf.gear_ratio", "actuators.calf.armature", "actuators.calf.viscous", "actuators.calf.coulomb", "actuators.calf.torque_constant", "actuators.calf.resistance"],
    ];
    let row = ["hip", "thigh", "calf"].iter().position(|j| *j == joint).unwrap_or(0);
    let col = FIELDS.iter().position(|f| *f == field).unwrap_or(0);
    NAMES[row][col]
}
