//! Stage **plan** of a tick: the stance forces, from the MPC every MPC period (and at once when a foot
//! lifts off or touches down), or from the fallback when the MPC has no usable plan.

use nalgebra::Vector3;
use quadgait_gait_core::{Contact, LegContacts};
use quadgait_model::{Ground, RobotState, LEG_COUNT};
use quadgait_mpc::{BodyState, MpcInput, SolveStatus};

use crate::balance::{balance_forces, BalanceInput};
use crate::body::BodyFrame;
use crate::controller::{ControlError, LocomotionController};
use crate::executor::MpcExecutor;
use crate::schedule::ground_velocity;
use crate::state::Mode;

impl LocomotionController {
    /// Runs the stage: after it, `state.forces` hold the forces of this tick.
    pub(crate) fn plan_forces(&mut self, m: &RobotState, body: &BodyFrame, ground: &dyn Ground, contacts: &LegContacts, previous: &LegContacts, executor: &mut dyn MpcExecutor) -> Result<(), ControlError> {
        // A solution that was not ready when its solve was submitted.
        self.collect_mpc(executor)?;
        let ticks_per_mpc = self.model.config.ticks_per_mpc();
        // A stance never starts on forces planned for another contact pattern.
        let contact_changed = contacts != previous;
        if self.state.forces_age + 1 >= ticks_per_mpc || contact_changed || self.state.tick == 0 {
            self.run_mpc(m, body, ground, contacts, executor)?;
        } else {
            self.state.forces_age += 1;
        }
        if !self.state.mpc_ok && self.state.forces_age >= ticks_per_mpc {
            // The last valid plan is older than one MPC period: the balance controller takes over.
            self.state.forces = self.balance(m, body, ground, contacts);
        }
        if !self.state.mpc_ok {
            self.state.stats.fallback_ticks += 1;
        }
        Ok(())
    }

    /// The fallback forces without an MPC plan: hold the reference height and pitch, track the velocity.
    fn balance(&self, m: &RobotState, body: &BodyFrame, ground: &dyn Ground, contacts: &LegContacts) -> [Vector3<f64>; LEG_COUNT] {
        let (config, s) = (&self.model.config, &self.state);
        let com = &body.com;
        let rpy = body.rpy;
        let slope = ground.incline(com.x, com.y);
        let carried = s.command.body_height.unwrap_or(config.body_height) - config.slope_height_drop * slope.abs();
        let stance = contacts.map(|c| c.is_stance());
        let normals: [Vector3<f64>; LEG_COUNT] = std::array::from_fn(|leg| ground.normal(s.feet_world[leg].x, s.feet_world[leg].y));
        balance_forces(&BalanceInput {
            mass: self.model.mass,
            gravity: config.gravity,
            inertia: &self.model.inertia,
            rotation: body.r.matrix(),
            rpy,
            omega: &m.base_angular_velocity,
            com,
            com_velocity: &body.com_velocity,
            height: ground.height(com.x, com.y) + carried / slope.cos(),
            pitch: ground.ground_pitch(com.x, com.y) * rpy.2.cos(),
            velocity: &body.velocity_command,
            feet: &s.feet_world,
            stance: &stance,
            normals: &normals,
            mu: config.mu,
            f_max: config.f_max,
        })
    }

    /// One MPC solve: the contact schedule, the reference and the lever arms over the horizon, the
    /// solve, and what its status means for the forces.
    fn run_mpc(&mut self, m: &RobotState, body: &BodyFrame, ground: &dyn Ground, contacts: &LegContacts, executor: &mut dyn MpcExecutor) -> Result<(), ControlError> {
        if self.state.mpc_pending.is_some() {
            // The last solve is still running: keep its predecessor's forces.
            self.state.stats.mpc_skipped += 1;
            self.state.forces_age += 1;
            return Ok(());
        }
        self.contact_schedule(contacts);
        self.reference_trajectory(body, ground);
        let normals = self.lever_arms(body, ground);
        let config = &self.model.config;
        let s = &mut self.state;
        let w = &self.plan;
        let (roll, pitch, yaw) = body.rpy;
        let input = MpcInput {
            state: BodyState { orientation: Vector3::new(roll, pitch, yaw), position: body.com, angular_velocity: m.base_angular_velocity, linear_velocity: body.com_velocity },
            reference: &w.reference,
            feet: &w.feet_rel,
            contacts: &w.contacts,
            normals,
            mass: self.model.mass,
            inertia: self.model.inertia,
            mu: config.mu,
            f_min: 0.0,
            f_max: config.f_max,
            weights: config.weights_for(s.scheduler.gait(), s.scheduler.action()),
            gravity: config.gravity,
        };
        s.stats.mpc_solves += 1;
        executor.submit(&input)?;
        s.mpc_pending = Some(s.tick);
        self.collect_mpc(executor)
    }

    /// Applies the pending solve's solution if the executor has it: what its status means for the forces.
    fn collect_mpc(&mut self, executor: &mut dyn MpcExecutor) -> Result<(), ControlError> {
        let Some(submitted) = self.state.mpc_pending else { return Ok(()) };
        let Some(result) = executor.poll() else { return Ok(()) };
        let s = &mut self.state;
        s.mpc_pending = None;
        let solution = result?;
        let late = (s.tick - submitted) as usize;
        if late > 0 {
            s.stats.mpc_late += 1;
        }
        s.last_mpc_time = solution.solve_time;
        s.stats.mpc_time += solution.solve_time;
        s.stats.mpc_max_time = s.stats.mpc_max_time.max(solution.solve_time);
        if solution.status.has_plan() {
            s.forces = solution.forces;
            s.forces_age = late;
            s.mpc_ok = true;
            if solution.status == SolveStatus::SolvedInaccurately {
                s.stats.mpc_almost_solved += 1;
            }
        } else {
            s.stats.mpc_failures += 1;
            s.mpc_ok = false;
            s.forces_age += 1;
            // Swing feet never get force, whatever plan is kept.
            let contacts = self.plan.contacts[0];
            for leg in 0..LEG_COUNT {
                if !contacts[leg] {
                    s.forces[leg] = Vector3::zeros();
                }
            }
        }
        Ok(())
    }

    /// The stance pattern of every step of the horizon: step 0 the contacts now; later steps the
    /// contacts at their midpoints, so a step that a touch-down or lift-off splits gets the pattern of
    /// most of it. Standing: all four feet throughout.
    fn contact_schedule(&mut self, contacts: &LegContacts) {
        let dt = self.model.config.mpc.dt;
        let w = &mut self.plan;
        match self.state.mode {
            Mode::Stand => w.horizon.iter_mut().for_each(|h| *h = [Contact::Stance; 4]),
            Mode::Locomote => {
                let mut ahead = self.state.scheduler;
                let sampled = ahead.step(0.5 * dt).and_then(|_| ahead.contact_horizon(dt, &mut w.horizon));
                if sampled.is_err() {
                    w.horizon.iter_mut().for_each(|h| *h = *contacts);
                }
                w.horizon[0] = *contacts;
            }
        }
        for (stance, pattern) in w.contacts.iter_mut().zip(&w.horizon) {
            *stance = pattern.map(|c| c.is_stance());
        }
    }

    /// The reference state of every step: the integrated position reference moving at the commanded
    /// velocity along the ground, the height carried over the ground (lower on inclines), the pitch of
    /// the ground (offset by the pitch integral), the heading turning at the commanded yaw rate.
    fn reference_trajectory(&mut self, body: &BodyFrame, ground: &dyn Ground) {
        let config = &self.model.config;
        let s = &self.state;
        let dt = config.mpc.dt;
        let yaw_rate = s.command.yaw_rate;
        let height = s.command.body_height.unwrap_or(config.body_height);
        let [mut x, mut y] = s.desired_xy.unwrap_or([body.com.x, body.com.y]);
        let mut yaw_k = body.rpy.2;
        for reference in self.plan.reference.iter_mut() {
            let v = ground_velocity(ground, x, y, yaw_k, s.speed, s.command.lateral_speed);
            x += v.x * dt;
            y += v.y * dt;
            yaw_k += yaw_rate * dt;
            let slope = ground.incline(x, y);
            let carried = height - config.slope_height_drop * slope.abs();
            let z = ground.height(x, y) + carried / slope.cos();
            let pitch_ref = ground.ground_pitch(x, y) * yaw_k.cos() - config.pitch_integral_gain * s.pitch_error_integral;
            *reference = [0.0, pitch_ref, yaw_k, x, y, z, 0.0, 0.0, yaw_rate, v.x, v.y, v.z];
        }
    }

    /// Lever arms of every step: the feet (stance feet where they are, swing feet at their footholds)
    /// from where the COM will be if it moves at the commanded velocity from where it is now. (Not from
    /// the position reference, which may lead the COM: that would misplace every foot by the lead.)
    /// Returns the ground normals under the feet.
    fn lever_arms(&mut self, body: &BodyFrame, ground: &dyn Ground) -> [Vector3<f64>; LEG_COUNT] {
        let dt = self.model.config.mpc.dt;
        let mut normals = [Vector3::z(); 4];
        for leg in 0..LEG_COUNT {
            let anchor = self.state.targets[leg];
            normals[leg] = ground.normal(anchor.x, anchor.y);
            for (k, feet) in self.plan.feet_rel.iter_mut().enumerate() {
                let c = body.com + body.velocity_command * (k as f64 * dt);
                feet[leg] = anchor - c;
            }
        }
        normals
    }
}
