//! How the robot stands up, walks and stops: its settings, and the body's height by speed.

use quadgait_control::{ControllerConfig, SwingConfig, SwingLaw};
use quadgait_estimation::EstimatorConfig;
use quadgait_gait_core::GaitId;

use crate::command::{CommandLimits, DriveCommand, Motion};
use crate::policy::GaitSequence;

/// How the robot stands up, walks and stops. In a settings file (the `[runtime]` section) the
/// controller's and the estimator's settings are sections of their own (`[controller]`,
/// `[estimator]`), so they are not read or written with the rest.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RuntimeConfig {
    /// The control period (s).
    pub period: f64,
    /// Time to move the joints from where they are to the stand pose (s).
    pub stand_up_time: f64,
    /// Time held in the stand pose before the controller takes over (s).
    pub settle_time: f64,
    /// Time the controller balances standing before walking (s).
    pub balance_time: f64,
    /// Time to lie down (s).
    pub lie_down_time: f64,
    /// Time the crouch is held after lying down, before damping (s).
    pub rest_time: f64,
    /// Joint PD gains while standing up and lying down (unitree_mujoco's `stand_go2.py`: Kp 50, Kd 3.5).
    pub stand_gains: [f64; 2],
    /// kd of damping mode (N·m·s/rad).
    pub damping_kd: f64,
    /// The robot is standing on its feet at the first reading (a simulated robot spawned standing):
    /// the controller takes over at once, without waiting or standing up.
    pub standing_start: bool,
    /// The gait the controller steps in first, whatever gait is commanded; the commanded one is
    /// requested as walking starts (the FSM leads there). A run or a trot-run begins with a flight
    /// phase, which a standing robot cannot enter, and a bound from rest drops its unsupported end.
    pub start_gait: GaitId,
    /// A walk commanded at the start is walked as the start gait for this long first (s, from the
    /// start of walking). Against unitree_mujoco a walk's first strides from standing let the body fall
    /// sideways towards the corner whose leg is lifted second (0.2 m/s by the simulator's own log);
    /// that leg then landed far out and straightened to its knee's stop in every run, and every walk
    /// fault came there, 0.3–0.4 s after the start (docs/daemon.md).
    pub walk_after: f64,
    /// The first motion, and whether to walk as soon as the robot stands.
    pub start: Motion,
    /// Walk at once after balancing (scripted runs); otherwise wait for `walk`.
    pub walk_at_start: bool,
    /// Stop and lie down after walking this long (s).
    pub walk_duration: Option<f64>,
    /// A scripted gait sequence while walking: each gait from its start time (s after walking began),
    /// in order (e.g. the paper's Fig. 5 sequences): the gait policy, where none other is given.
    pub sequence: Vec<(f64, GaitId)>,
    /// Command ranges.
    pub limits: CommandLimits,
    /// Largest tilt from upright before damping (deg).
    pub max_tilt_deg: f64,
    /// Joint range margin (rad).
    pub joint_margin: f64,
    /// Longest time without a sensor reading before damping (s).
    pub state_timeout: f64,
    /// Foot force thresholds (the sensors' units) for contact trust from the foot sensors; `None`: from the schedule.
    pub foot_force_trust: Option<[f64; 2]>,
    /// Commands from the wireless remote (read by the robot's adapter, which hands them over as actions and drive commands).
    pub remote: bool,
    /// The COM height carried while balancing and walking, by speed command (the controller's
    /// `body_height` is not used once the runtime has taken over).
    pub body_height: HeightBySpeed,
    /// The controller's settings (its `dt` is set to `period`).
    #[serde(skip)]
    pub controller: ControllerConfig,
    /// The estimator's settings.
    #[serde(skip)]
    pub estimator: EstimatorConfig,
}

impl Default for RuntimeConfig {
    /// The defaults at the Go2's 500 Hz low-level loop.
    fn default() -> Self {
        RuntimeConfig::at_loop_hz(500.0)
    }
}

impl RuntimeConfig {
    /// Checks every setting and the rules between them (the start command within the command
    /// limits, a scripted sequence's times, the controller's and estimator's settings at this
    /// period); the error names the field, as `field: reason`.
    pub fn validate(&self) -> Result<(), String> {
        let positive = |field: &str, v: f64| if v.is_finite() && v > 0.0 { Ok(()) } else { Err(format!("{field}: {v} is not a finite positive number")) };
        let non_negative = |field: &str, v: f64| if v.is_finite() && v >= 0.0 { Ok(()) } else { Err(format!("{field}: {v} is not a finite non-negative number")) };
        positive("period", self.period)?;
        for (field, v) in [("stand_up_time", self.stand_up_time), ("settle_time", self.settle_time), ("balance_time", self.balance_time), ("rest_time", self.rest_time), ("walk_after", self.walk_after), ("damping_kd", self.damping_kd), ("joint_margin", self.joint_margin)] {
            non_negative(field, v)?;
        }
        positive("lie_down_time", self.lie_down_time)?;
        positive("stand_gains.kp", self.stand_gains[0])?;
        non_negative("stand_gains.kd", self.stand_gains[1])?;
        positive("state_timeout", self.state_timeout)?;
        if !(self.max_tilt_deg.is_finite() && self.max_tilt_deg > 0.0 && self.max_tilt_deg <= 90.0) {
            return Err(format!("max_tilt_deg: {} is not in (0, 90] deg", self.max_tilt_deg));
        }
        if let Some(d) = self.walk_duration {
            positive("walk_duration", d)?;
        }
        if let Some([low, high]) = self.foot_force_trust
            && !(low.is_finite() && high.is_finite() && 0.0 <= low && low < high)
        {
            return Err(format!("foot_force_trust: [{low}, {high}] is not 0 <= low < high"));
        }
        self.body_height.validate().map_err(|e| format!("body_height.{e}"))?;
        let start = DriveCommand { forward: Some(self.start.forward), lateral: Some(self.start.lateral), yaw_rate: Some(self.start.yaw_rate), gait: None };
        self.limits.check(&start).map_err(|e| format!("start.{e}"))?;
        if !self.sequence.is_empty() {
            GaitSequence::new(self.sequence.clone())?;
        }
        self.controller_settings().validate().map_err(|e| format!("controller.{}: {}", e.field, e.reason))?;
        self.estimator.validate().map_err(|e| e.to_string())?;
        Ok(())
    }

    /// The controller's settings as the runtime runs them: its `dt` is the period.
    pub fn controller_settings(&self) -> ControllerConfig {
        ControllerConfig { dt: self.period, ..self.controller }
    }

    /// The defaults at a loop of `loop_hz` Hz.
    pub fn at_loop_hz(loop_hz: f64) -> RuntimeConfig {
        // The MPC solves on its own thread (see `mpc_thread`), so it keeps the faster solver cache per
        // contact pattern (its setups allocate, off the loop).
        // Every swing leg under the joint law, closed in the motor drivers: the loop's reading may be a
        // few periods old (docs/daemon.md), the drivers' encoders are not. The walk at the full
        // stiffness of the Cartesian gains: at half of it (`SwingLaw::JOINT`) the Fig. 5a sequence's
        // walk at 1.2 m/s tipped over on Rapier's Go2 1.9 s after the switch.
        let defaults = ControllerConfig::default();
        let mut laws = [SwingLaw::JOINT; 5];
        laws[quadgait_gait_core::GaitId::Walk.index()] = SwingLaw::Joint { stiffness: 1.0, damping: 1.0 };
        let swing = SwingConfig { laws, on_motors: true, ..defaults.swing };
        let controller = ControllerConfig { dt: 1.0 / loop_hz, stand_over_feet: true, swing, ..defaults };
        RuntimeConfig {
            period: 1.0 / loop_hz,
            stand_up_time: 2.0,
            settle_time: 0.5,
            balance_time: 1.0,
            lie_down_time: 2.0,
            rest_time: 1.0,
            stand_gains: [50.0, 3.5],
            damping_kd: 2.0,
            standing_start: false,
            start_gait: GaitId::Trot,
            walk_after: 1.0,
            start: Motion { forward: 0.0, lateral: 0.0, yaw_rate: 0.0, gait: Some(GaitId::Trot) },
            walk_at_start: false,
            walk_duration: None,
            sequence: Vec::new(),
            limits: CommandLimits::default(),
            max_tilt_deg: 45.0,
            joint_margin: 0.1,
            state_timeout: 0.05,
            foot_force_trust: None,
            remote: true,
            body_height: HeightBySpeed::GO2,
            controller,
            estimator: EstimatorConfig::default(),
        }
    }
}

/// The COM height over the ground (m, level ground; the controller lowers it on inclines) as a
/// function of the speed command's magnitude: `slow[1]` at and below `slow[0]` m/s, `fast[1]` at and
/// above `fast[0]` m/s, linear between.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HeightBySpeed {
    /// Speed (m/s) and height (m) at and below it.
    pub slow: [f64; 2],
    /// Speed (m/s) and height (m) at and above it.
    pub fast: [f64; 2],
}

impl Default for HeightBySpeed {
    fn default() -> Self {
        HeightBySpeed::GO2
    }
}

impl HeightBySpeed {
    /// The Go2's, measured against unitree_mujoco (docs/daemon.md, "The body's height"): at 0.34 m a
    /// 0.5 m/s walk rides the knees' extension stops (a leg's reach grows with its stride) and a
    /// calf passed its stop in a 0.5 m/s trot; at 0.31 m a 1.0 m/s trot sinks, at 0.34 m it holds.
    pub const GO2: HeightBySpeed = HeightBySpeed { slow: [0.5, 0.31], fast: [1.0, 0.34] };

    /// Checks that the speeds are finite, non-negative and in order and the heights finite and
    /// positive; the error names the field.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.slow[0].is_finite() && self.fast[0].is_finite() && 0.0 <= self.slow[0] && self.slow[0] <= self.fast[0]) {
            return Err(format!("slow, fast: speeds {} and {} m/s are not 0 <= slow <= fast", self.slow[0], self.fast[0]));
        }
        for (field, h) in [("slow", self.slow[1]), ("fast", self.fast[1])] {
            if !(h.is_finite() && h > 0.0) {
                return Err(format!("{field}: height {h} m is not a finite positive number"));
            }
        }
        Ok(())
    }

    /// One height at every speed.
    pub const fn fixed(height: f64) -> HeightBySpeed {
        HeightBySpeed { slow: [0.0, height], fast: [0.0, height] }
    }

    /// The height at `speed` (m/s, either sign).
    pub fn at(&self, speed: f64) -> f64 {
        let v = speed.abs();
        if v <= self.slow[0] {
            self.slow[1]
        } else if v >= self.fast[0] {
            self.fast[1]
        } else {
            self.slow[1] + (v - self.slow[0]) / (self.fast[0] - self.slow[0]) * (self.fast[1] - self.slow[1])
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_setting_or_a_rule_between_settings_is_refused_naming_the_field() {
        assert_eq!(RuntimeConfig::at_loop_hz(500.0).validate(), Ok(()));
        let refused = |edit: &dyn Fn(&mut RuntimeConfig), field: &str| {
            let mut c = RuntimeConfig::at_loop_hz(500.0);
            edit(&mut c);
            let e = c.validate().expect_err(field);
            assert!(e.starts_with(field), "{field}: {e}");
        };
        refused(&|c| c.start.forward = 3.5, "start.forward: 3.5 m/s is outside [0, 2.7]");
        refused(&|c| c.start.yaw_rate = f64::NAN, "start.yaw_rate");
        refused(&|c| c.walk_after = -1.0, "walk_after");
        refused(&|c| c.period = 0.0, "period");
        refused(&|c| c.max_tilt_deg = 120.0, "max_tilt_deg");
        refused(&|c| c.foot_force_trust = Some([30.0, 10.0]), "foot_force_trust");
        refused(&|c| c.body_height = HeightBySpeed { slow: [1.0, 0.31], fast: [0.5, 0.34] }, "body_height.slow, fast");
        refused(&|c| c.body_height = HeightBySpeed::fixed(-0.3), "body_height.slow: height -0.3 m");
        refused(&|c| c.sequence = vec![(2.0, GaitId::Trot), (1.0, GaitId::Walk)], "sequence");
        // The controller's MPC step must be a whole number of the runtime's periods.
        refused(&|c| c.period = 0.0045, "controller.mpc.dt");
        refused(&|c| c.estimator.position_noise = -1.0, "estimator.position_noise");
    }

    #[test]
    fn the_body_height_follows_the_speed_between_its_two_points() {
        let h = HeightBySpeed::GO2;
        assert_eq!(h.at(0.0), 0.31);
        assert_eq!(h.at(0.5), 0.31);
        assert!((h.at(0.75) - 0.325).abs() < 1e-12);
        assert!((h.at(-0.75) - 0.325).abs() < 1e-12, "backwards as forwards");
        assert_eq!(h.at(1.0), 0.34);
        assert_eq!(h.at(3.0), 0.34);
        let fixed = HeightBySpeed::fixed(0.3);
        assert!([0.0, 0.4, 2.0].iter().all(|v| fixed.at(*v) == 0.3));
    }
}
