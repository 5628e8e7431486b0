//! Stages **stance** and **swing** of a tick: each leg's joint torques (before its gravity hold, which
//! the tick adds, and the limits).

use nalgebra::Vector3;
use quadgait_gait_core::Leg;
use quadgait_model::{damped_least_squares, RobotState};

use crate::body::BodyFrame;
use crate::config::SwingLaw;
use crate::controller::LocomotionController;
use crate::motor::SwingCommand;
use crate::swing::swing_point;

impl LocomotionController {
    /// A stance leg pushes the planned ground force back on the ground: τ = Jᵀ(−Rᵀf) − d·q̇.
    pub(crate) fn stance_torques(&self, leg: usize, m: &RobotState, body: &BodyFrame) -> Vector3<f64> {
        let qd = m.leg_qd(leg);
        let j = &body.kin[leg].jacobian;
        let f_base = body.r.transpose() * self.state.forces[leg];
        j.transpose() * (-f_base) - qd * self.model.config.stance_damping
    }

    /// A swing leg follows its trajectory from lift-off to the foothold under its gait's [`SwingLaw`]: a
    /// Cartesian PD in the base frame, τ = Jᵀ(Kp·e + Kd·ė), or a joint PD about the trajectory's inverse
    /// kinematics, evaluated here or (with [`SwingConfig::on_motors`](crate::SwingConfig::on_motors))
    /// left to the motor drivers.
    pub(crate) fn swing_command(&self, leg: usize, m: &RobotState, body: &BodyFrame) -> SwingCommand {
        let q = m.leg_q(leg);
        let qd = m.leg_qd(leg);
        let j = &body.kin[leg].jacobian;
        let s = &self.model.config.swing;
        let phase = self.state.scheduler.leg(Leg::ALL[leg]);
        let target = self.state.targets[leg];
        let p = swing_point(&self.state.liftoff[leg], &target, s.apex_height, phase.progress, phase.swing_duration);
        // Desired foot position and velocity relative to the base, in the base frame.
        let r = &body.r;
        let p_des = r.transpose() * (p.position - m.base_position);
        let v_des = r.transpose() * (p.velocity - m.base_linear_velocity - body.omega.cross(&(p.position - m.base_position)));
        match s.law(self.state.scheduler.gait()) {
            SwingLaw::Cartesian => {
                let e = p_des - body.kin[leg].foot;
                let ev = v_des - j * qd;
                let f = Vector3::new(s.kp[0] * e.x + s.kd[0] * ev.x, s.kp[1] * e.y + s.kd[1] * ev.y, s.kp[2] * e.z + s.kd[2] * ev.z);
                SwingCommand::Torque(j.transpose() * f)
            }
            SwingLaw::Joint { stiffness, damping } => {
                let robot = &self.model.robot;
                let inverse = robot.leg_inverse_kinematics(leg, &p_des, q);
                let q_des = inverse.q;
                // q̇* = J⁻¹v* by damped least squares (bounded at a straight leg).
                let qd_des = damped_least_squares(&inverse.kinematics.jacobian, &v_des, VELOCITY_DAMPING);
                let (kp, kd) = &self.model.swing_joint_gains[leg];
                if s.on_motors {
                    SwingCommand::Joint { q: q_des, qd: qd_des, kp: kp.map(|k| stiffness * k), kd: kd.map(|k| damping * k) }
                } else {
                    SwingCommand::Torque(Vector3::from_fn(|k, _| stiffness * kp[k] * (q_des[k] - q[k]) + damping * kd[k] * (qd_des[k] - qd[k])))
                }
            }
        }
    }
}

/// Damping λ² (m²) of the least-squares joint velocity of a swing trajectory.
const VELOCITY_DAMPING: f64 = 1e-4;
