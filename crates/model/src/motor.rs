//! What a joint's motor driver is asked to do: Unitree's `MotorCmd` (the controller's output, a
//! simulator's input).

/// One joint's command in the form the Go2's motor drivers take (Unitree's `MotorCmd`): the driver
/// applies `tau + kp (q − q_joint) + kd (qd − qd_joint)` on its own encoder, at its own rate.
///
/// A command without gains (`kp` = `kd` = 0) is a torque.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotorCommand {
    /// Feed-forward torque (N·m).
    pub tau: f64,
    /// Target angle (rad); unused with `kp` 0.
    pub q: f64,
    /// Target speed (rad/s); unused with `kd` 0.
    pub qd: f64,
    /// Position gain (N·m/rad), ≥ 0.
    pub kp: f64,
    /// Velocity gain (N·m·s/rad), ≥ 0.
    pub kd: f64,
}

impl MotorCommand {
    /// A torque, no gains.
    pub const fn torque(tau: f64) -> MotorCommand {
        MotorCommand { tau, q: 0.0, qd: 0.0, kp: 0.0, kd: 0.0 }
    }

    /// The torque the driver applies at joint angle `q` and speed `qd` (exactly `tau` without gains).
    pub fn torque_at(&self, q: f64, qd: f64) -> f64 {
        let mut tau = self.tau;
        if self.kp != 0.0 {
            tau += self.kp * (self.q - q);
        }
        if self.kd != 0.0 {
            tau += self.kd * (self.qd - qd);
        }
        tau
    }

    /// The first field that is not finite, or a negative gain, with its value.
    pub fn invalid_field(&self) -> Option<(&'static str, f64)> {
        [("tau", self.tau), ("q", self.q), ("qd", self.qd)]
            .into_iter()
            .find(|(_, v)| !v.is_finite())
            .or_else(|| [("kp", self.kp), ("kd", self.kd)].into_iter().find(|(_, v)| !(v.is_finite() && *v >= 0.0)))
    }

    /// Bounds the torque this command applies at (`q`, `qd`) to ±`limit`: the feed-forward is clamped,
    /// and where the gains still ask for more the target angle moves towards `q` (the target speed where
    /// there is no position gain). Returns whether anything was bounded.
    pub fn bound(&mut self, q: f64, qd: f64, limit: f64) -> bool {
        let asked = self.torque_at(q, qd);
        if asked.abs() <= limit {
            return false;
        }
        self.tau = self.tau.clamp(-limit, limit);
        let goal = asked.clamp(-limit, limit);
        let wanted = goal - self.tau;
        if self.kp > 0.0 {
            // kp (q* − q) + kd (q̇* − q̇) = wanted.
            let damping = if self.kd != 0.0 { self.kd * (self.qd - qd) } else { 0.0 };
            self.q = q + (wanted - damping) / self.kp;
        } else if self.kd > 0.0 {
            self.qd = qd + wanted / self.kd;
        } else {
            self.tau = goal;
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_torque_command_applies_its_torque_everywhere() {
        let c = MotorCommand::torque(-3.5);
        assert_eq!(c.torque_at(1.0, -20.0), -3.5);
        assert_eq!(c.torque_at(-2.0, 5.0), -3.5);
    }

    #[test]
    fn the_driver_law_is_feedforward_plus_pd_about_the_targets() {
        let c = MotorCommand { tau: 1.0, q: 0.5, qd: 2.0, kp: 20.0, kd: 0.8 };
        assert!((c.torque_at(0.4, 1.0) - (1.0 + 20.0 * 0.1 + 0.8 * 1.0)).abs() < 1e-12);
    }

    #[test]
    fn bounding_keeps_the_law_and_meets_the_limit_exactly() {
        for (q, qd) in [(0.0, 0.0), (-0.3, 8.0), (0.9, -15.0)] {
            let mut c = MotorCommand { tau: 30.0, q: 1.5, qd: 10.0, kp: 40.0, kd: 1.0 };
            assert!(c.bound(q, qd, 23.7));
            assert!(c.tau <= 23.7 && c.kp == 40.0 && c.kd == 1.0);
            let at = c.torque_at(q, qd);
            assert!((at.abs() - 23.7).abs() < 1e-9, "{at} at q {q}, qd {qd}");
        }
        let mut within = MotorCommand { tau: 1.0, q: 0.1, qd: 0.0, kp: 10.0, kd: 0.5 };
        let before = within;
        assert!(!within.bound(0.0, 0.0, 23.7));
        assert_eq!(within, before);
        let mut torque = MotorCommand::torque(-50.0);
        assert!(torque.bound(0.0, 0.0, 45.4));
        assert_eq!(torque, MotorCommand::torque(-45.4));
    }
}
