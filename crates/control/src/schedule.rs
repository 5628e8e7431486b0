//! Stage **schedule** of a tick: the speed ramp, the body as the tick sees it, the contact states the
//! gait asks for, the position reference the MPC tracks, the pitch integral, and the swing footholds.

use nalgebra::{UnitQuaternion, Vector3};
use quadgait_gait_core::{Contact, Leg, LegContacts};
use quadgait_model::{Ground, LegKinematics, RobotState, LEG_COUNT};

use crate::body::BodyFrame;
use crate::controller::LocomotionController;
use crate::state::Mode;
use crate::swing::{foothold, FootholdInput};

/// How far the integrated desired position may run ahead of (or behind) the COM (m).
const MAX_POSITION_LAG: f64 = 0.25;

/// The commanded velocity in the world at (x, y) for heading `yaw`: `forward` along the ground in the
/// heading direction plus `lateral` across it.
pub(crate) fn ground_velocity(ground: &dyn Ground, x: f64, y: f64, yaw: f64, forward: f64, lateral: f64) -> Vector3<f64> {
    let (s, c) = yaw.sin_cos();
    let along = ground.along_heading(x, y, yaw);
    let side = Vector3::new(-s, c, 0.0);
    along * forward + side * lateral
}

impl LocomotionController {
    /// Runs the stage; returns the body frame, the contacts of this tick and those of the last.
    pub(crate) fn schedule(&mut self, m: &RobotState, ground: &dyn Ground) -> (BodyFrame, LegContacts, LegContacts) {
        let model = &self.model;
        let config = &model.config;
        let s = &mut self.state;
        let dt = config.dt;
        // The speed command, ramped.
        let step = config.max_acceleration * dt;
        s.speed += (s.command.forward_speed - s.speed).clamp(-step, step);

        let r = m.base_orientation.to_rotation_matrix();
        let rpy = m.base_orientation.euler_angles();
        let omega = m.base_angular_velocity;
        let com_offset = r * model.com_in_base;
        let com = m.base_position + com_offset;
        let com_velocity = m.base_linear_velocity + omega.cross(&com_offset);
        let kin: [LegKinematics; LEG_COUNT] = std::array::from_fn(|leg| model.robot.leg_kinematics(leg, m.leg_q(leg)));
        for leg in 0..LEG_COUNT {
            s.feet_world[leg] = m.base_position + r * kin[leg].foot;
        }

        let contacts: LegContacts = match s.mode {
            Mode::Stand => [Contact::Stance; LEG_COUNT],
            Mode::Locomote => s.scheduler.contacts(),
        };
        for leg in 0..LEG_COUNT {
            if contacts[leg] == Contact::Swing && s.last_contacts[leg] == Contact::Stance {
                s.liftoff[leg] = s.feet_world[leg];
            }
        }
        let previous = s.last_contacts;
        s.last_contacts = contacts;

        let velocity_command = ground_velocity(ground, com.x, com.y, rpy.2, s.speed, s.command.lateral_speed);
        if s.mode == Mode::Stand && config.stand_over_feet {
            let centre = s.feet_world.iter().sum::<Vector3<f64>>() / LEG_COUNT as f64;
            s.desired_xy = Some([centre.x, centre.y]);
        }
        let [mut dx, mut dy] = s.desired_xy.unwrap_or([com.x, com.y]);
        dx += velocity_command.x * dt;
        dy += velocity_command.y * dt;
        let (ex, ey) = (dx - com.x, dy - com.y);
        let lag = ex.hypot(ey);
        if lag > MAX_POSITION_LAG {
            dx = com.x + ex * MAX_POSITION_LAG / lag;
            dy = com.y + ey * MAX_POSITION_LAG / lag;
        }
        s.desired_xy = Some([dx, dy]);
        if s.mode == Mode::Locomote && config.pitch_integral_gain > 0.0 {
            let (_, pitch, yaw) = rpy;
            let pitch_ref = ground.ground_pitch(com.x, com.y) * yaw.cos();
            let bound = config.pitch_integral_limit / config.pitch_integral_gain;
            s.pitch_error_integral = (s.pitch_error_integral + (pitch - pitch_ref) * dt).clamp(-bound, bound);
        }
        let body = BodyFrame { r, rpy, omega, com, com_velocity, kin, velocity_command };
        // Footholds of the swing legs (updated every tick from the latest velocity).
        for leg in 0..LEG_COUNT {
            let target = match contacts[leg] {
                Contact::Stance => self.state.feet_world[leg],
                Contact::Swing => self.foothold(leg, m, &body, ground),
            };
            self.state.targets[leg] = target;
        }
        (body, contacts, previous)
    }

    /// Where swing leg `leg` should touch down, on the ground.
    fn foothold(&self, leg: usize, m: &RobotState, body: &BodyFrame, ground: &dyn Ground) -> Vector3<f64> {
        let config = &self.model.config;
        let phase = self.state.scheduler.leg(Leg::ALL[leg]);
        let yaw_only = UnitQuaternion::from_euler_angles(0.0, 0.0, body.rpy.2);
        let nominal = self.model.nominal_feet[leg];
        let hip = m.base_position + yaw_only * Vector3::new(nominal.x, nominal.y, 0.0);
        let com = body.com;
        let input = FootholdInput {
            hip,
            velocity: body.com_velocity,
            velocity_command: body.velocity_command,
            yaw_rate_command: self.state.command.yaw_rate,
            swing_left: phase.remaining(),
            stance_duration: phase.stance_duration,
            height: com.z - ground.height(com.x, com.y),
            gravity: config.gravity,
        };
        let mut p = foothold(&input, config.swing.velocity_feedback, config.swing.max_offset);
        p.z = ground.height(p.x, p.y) + self.model.robot.legs[leg].foot_radius;
        p
    }
}
