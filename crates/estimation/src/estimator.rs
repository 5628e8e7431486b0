//! The state estimator: orientation and angular velocity from the IMU, base position and velocity and
//! the feet from the Kalman filter, the ground plane from the stance feet.

use nalgebra::{SVector, UnitQuaternion, Vector3};
use quadgait_model::{GroundPlane, RobotModel, RobotState, LEG_COUNT};
use serde::Serialize;

use crate::config::{EstimatorConfig, EstimatorConfigError};
use crate::filter::{foot, Correction, KalmanFilter, N};
use crate::ground::GroundEstimator;
use crate::readings::{ImuReading, JointReading};

/// Initial standard deviations: the start position is the origin of the estimate (known exactly up to
/// the kinematics), the robot is at rest, the feet where the kinematics put them.
const INITIAL_SIGMA: (f64, f64, f64) = (1e-3, 0.05, 3e-3);

/// One update's input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EstimatorInput {
    /// Time since the last update (s): the measured period on a robot.
    pub dt: f64,
    /// The IMU sample, or `None` if it was lost (the last one is held, its gyroscope integrated).
    pub imu: Option<ImuReading>,
    /// The joint encoders.
    pub joints: JointReading,
    /// Trust in each foot's contact, FR FL RR RL, in [0, 1] (see [`schedule_trust`](crate::schedule_trust)
    /// and [`force_trust`](crate::force_trust)).
    pub contact_trust: [f64; LEG_COUNT],
}

/// Why an update was refused (the estimate is left as it was).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EstimatorError {
    /// A setting is invalid.
    #[error(transparent)]
    Config(#[from] EstimatorConfigError),
    /// The period is not a finite positive number below 1 s.
    #[error("estimator: the period {0} s is not in (0, 1)")]
    Period(f64),
    /// A reading holds NaN or infinity.
    #[error("estimator: a {0} reading is not finite")]
    NonFinite(&'static str),
}

/// What the estimator knows after an update (world frame: the frame of the start pose, with the IMU's
/// yaw drift).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Time since the start (s), the sum of the periods.
    pub time: f64,
    /// Base position (m).
    pub position: Vector3<f64>,
    /// Base velocity (m/s).
    pub velocity: Vector3<f64>,
    /// Base orientation (the IMU's).
    pub orientation: UnitQuaternion<f64>,
    /// Base angular velocity, world frame (rad/s).
    pub angular_velocity: Vector3<f64>,
    /// Foot centres (m).
    pub feet: [Vector3<f64>; LEG_COUNT],
    /// The trust each foot was given.
    pub contact_trust: [f64; LEG_COUNT],
    /// The ground plane under the stance feet.
    pub ground: GroundPlane,
}

/// Counts of what the estimator did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct EstimatorStats {
    /// Updates made.
    pub updates: u64,
    /// Updates without an IMU sample.
    pub imu_missing: u64,
    /// Foot velocity measurements rejected by the gate.
    pub velocity_rejected: u64,
    /// Foot position measurements rejected by the gate (the foot re-anchored: slipped, or not down).
    pub position_rejected: u64,
    /// Foot measurements applied (position and velocity counted apart).
    pub applied: u64,
    /// Feet the schedule (or a force) trusted that the kinematic contact check found moving.
    pub contact_vetoed: u64,
    /// Recoveries: runs of updates in which every trusted foot's velocity was rejected.
    pub recoveries: u64,
}

/// Where the estimate starts: the base position in the world frame of the estimate (on a robot, e.g.
/// (0, 0, height above the feet)), the IMU's first sample and the joints.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StartPose {
    /// Base position (m).
    pub position: Vector3<f64>,
    /// The first IMU sample.
    pub imu: ImuReading,
    /// The first encoder reading.
    pub joints: JointReading,
}

/// The state estimator. Allocation-free per update (every matrix is fixed-size); usable by a robot
/// daemon: it depends on the model's kinematics and nothing of a simulator.
#[derive(Clone, Debug)]
pub struct StateEstimator {
    model: RobotModel,
    config: EstimatorConfig,
    filter: KalmanFilter,
    ground: GroundEstimator,
    imu: ImuReading,
    estimate: Estimate,
    stats: EstimatorStats,
    /// Updates in a row in which every trusted foot's velocity was rejected.
    rejection_streak: u32,
    /// Velocity of the IMU relative to the base origin at the last update, ω × R r_imu (world).
    lever_velocity: Vector3<f64>,
}

/// The filter, the ground, the IMU lever velocity and the estimate of an estimator starting at `start`.
fn initial(model: &RobotModel, config: &EstimatorConfig, start: &StartPose) -> Result<(KalmanFilter, GroundEstimator, Vector3<f64>, Estimate), EstimatorError> {
    check_imu(&start.imu)?;
    check_joints(&start.joints)?;
    let r = start.imu.orientation.to_rotation_matrix();
    let feet: [Vector3<f64>; LEG_COUNT] = std::array::from_fn(|leg| start.position + r * model.leg_kinematics(leg, leg_q(&start.joints, leg)).foot);
    let (sp, sv, sf) = INITIAL_SIGMA;
    let filter = KalmanFilter::new(&start.position, &feet, sp, sv, sf);
    let mut ground = GroundEstimator::new(GroundPlane::LEVEL, config.ground_time_constant, config.ground_step.to_radians());
    let points: [Vector3<f64>; LEG_COUNT] = std::array::from_fn(|leg| feet[leg] - Vector3::new(0.0, 0.0, model.legs[leg].foot_radius));
    // An infinite step takes the fit through the standing feet at once.
    ground.update(&points, &[true; LEG_COUNT], f64::INFINITY);
    let lever_velocity = (r * start.imu.gyroscope).cross(&(r * config.imu_offset()));
    let estimate = Estimate {
        time: 0.0,
        position: start.position,
        velocity: Vector3::zeros(),
        orientation: start.imu.orientation,
        angular_velocity: r * start.imu.gyroscope,
        feet,
        contact_trust: [1.0; LEG_COUNT],
        ground: *ground.plane(),
    };
    Ok((filter, ground, lever_velocity, estimate))
}

impl StateEstimator {
    /// An estimator for `model` starting at `start`; the ground starts as the plane through the feet.
    pub fn new(model: &RobotModel, config: EstimatorConfig, start: &StartPose) -> Result<StateEstimator, EstimatorError> {
        config.validate()?;
        let (filter, ground, lever_velocity, estimate) = initial(model, &config, start)?;
        Ok(StateEstimator { model: model.clone(), config, filter, ground, imu: start.imu, estimate, stats: EstimatorStats::default(), rejection_streak: 0, lever_velocity })
    }

    /// Starts again at `start`, as [`new`](Self::new) would, without allocating (a robot's real-time
    /// loop builds its estimator before it runs and restarts it when the robot stands).
    pub fn restart(&mut self, start: &StartPose) -> Result<(), EstimatorError> {
        let (filter, ground, lever_velocity, estimate) = initial(&self.model, &self.config, start)?;
        (self.filter, self.ground, self.lever_velocity, self.estimate) = (filter, ground, lever_velocity, estimate);
        self.imu = start.imu;
        self.stats = EstimatorStats::default();
        self.rejection_streak = 0;
        Ok(())
    }

    /// The settings.
    pub fn config(&self) -> &EstimatorConfig {
        &self.config
    }

    /// The last estimate.
    pub fn estimate(&self) -> &Estimate {
        &self.estimate
    }

    /// Counts of what the estimator did.
    pub fn stats(&self) -> &EstimatorStats {
        &self.stats
    }

    /// Standard deviation of the velocity estimate, the largest axis (m/s): a robot daemon's divergence
    /// check compares it with a bound.
    pub fn velocity_sigma(&self) -> f64 {
        (3..6).map(|i| self.filter.p[(i, i)]).fold(0.0, f64::max).sqrt()
    }

    /// True if the estimate is no longer finite or its velocity uncertainty exceeds 1 m/s.
    pub fn diverged(&self) -> bool {
        !(self.filter.x.iter().all(|v| v.is_finite()) && self.velocity_sigma() < 1.0)
    }

    /// One update: predict over `input.dt` with the IMU's acceleration, correct with each trusted foot.
    pub fn update(&mut self, input: &EstimatorInput) -> Result<&Estimate, EstimatorError> {
        let dt = input.dt;
        if !(dt.is_finite() && dt > 0.0 && dt < 1.0) {
            return Err(EstimatorError::Period(dt));
        }
        check_joints(&input.joints)?;
        if !input.contact_trust.iter().all(|t| t.is_finite()) {
            return Err(EstimatorError::NonFinite("contact trust"));
        }
        match input.imu {
            Some(imu) => {
                check_imu(&imu)?;
                self.imu = imu;
            }
            None => {
                // A lost sample: hold the rates, carry the orientation on with the gyroscope.
                self.stats.imu_missing += 1;
                let w = self.imu.gyroscope * dt;
                self.imu.orientation *= UnitQuaternion::from_scaled_axis(w);
            }
        }
        let c = self.config;
        let mut trust = input.contact_trust.map(|t| t.clamp(0.0, 1.0));
        let r = self.imu.orientation.to_rotation_matrix();
        let omega = r * self.imu.gyroscope;
        // The accelerometer's specific force at the IMU, to the base origin's acceleration: the base
        // moves at the IMU's velocity minus ω × R r, so its velocity changes by the IMU's change minus
        // that term's (centripetal and angular-acceleration terms both; on a running Go2 the pitch rate
        // swings by several rad/s a stride, 0.2 m/s at the IMU's 4 cm lever).
        let lever_velocity = omega.cross(&(r * c.imu_offset()));
        let a_imu = r * self.imu.accelerometer + Vector3::new(0.0, 0.0, -c.gravity);
        let a = a_imu - (lever_velocity - self.lever_velocity) / dt;
        self.lever_velocity = lever_velocity;

        // Each leg's kinematics in the world's axes: the foot relative to the base, its velocity
        // relative to the base, and the velocity of its centre rolling on its sphere about the contact
        // point (the calf's angular velocity × r n): a still contact point, not a still centre.
        let normal = quadgait_model::Ground::normal(self.ground.plane(), 0.0, 0.0);
        let mut relative = [Vector3::zeros(); LEG_COUNT];
        let mut relative_velocity = [Vector3::zeros(); LEG_COUNT];
        let mut rolling = [Vector3::zeros(); LEG_COUNT];
        for leg in 0..LEG_COUNT {
            let kin = self.model.leg_kinematics(leg, leg_q(&input.joints, leg));
            let qd = Vector3::new(input.joints.qd[3 * leg], input.joints.qd[3 * leg + 1], input.joints.qd[3 * leg + 2]);
            relative[leg] = r * kin.foot;
            relative_velocity[leg] = r * (kin.jacobian * qd) + omega.cross(&relative[leg]);
            if trust[leg] >= c.min_trust {
                let calf = omega + r * (kin.angular_jacobian * qd);
                rolling[leg] = calf.cross(&(normal * self.model.legs[leg].foot_radius));
            }
        }

        // The kinematic contact check: a trusted foot that moves in the world is not (yet) planted.
        let velocity = self.filter.velocity();
        let speed_bound = c.contact_speed + 3.0 * self.velocity_sigma();
        for leg in 0..LEG_COUNT {
            if trust[leg] < c.min_trust {
                continue;
            }
            let foot_speed = (velocity + relative_velocity[leg] - rolling[leg]).norm();
            let planted = ((2.0 * speed_bound - foot_speed) / speed_bound).clamp(0.0, 1.0);
            trust[leg] *= planted;
            if trust[leg] < c.min_trust {
                self.stats.contact_vetoed += 1;
                rolling[leg] = Vector3::zeros();
            }
        }

        let mut q = SVector::<f64, N>::zeros();
        for i in 0..3 {
            q[i] = c.position_noise.powi(2) * dt;
            q[3 + i] = c.velocity_noise.powi(2) * dt;
        }
        for leg in 0..LEG_COUNT {
            let var = c.foot_noise.powi(2) * dt * (1.0 + (1.0 - trust[leg]) * c.untrusted_gain);
            for k in 0..3 {
                q[foot(leg) + k] = var;
            }
        }
        self.filter.predict(&a, &rolling, dt, &q);

        let untrusted_var = c.foot_position_noise.powi(2) * (1.0 + c.untrusted_gain_measurement);
        let (h, v) = (c.foot_velocity_noise.powi(2), c.foot_velocity_noise_vertical.powi(2));
        let odometry_variance = Vector3::new(h, h, v);
        let (mut heard, mut rejected) = (0, 0);
        for leg in 0..LEG_COUNT {
            if trust[leg] < c.min_trust {
                // In the air: the foot is where the leg puts it, and says nothing of the base.
                let at = self.filter.position() + relative[leg];
                self.filter.reanchor(leg, &at, untrusted_var);
                continue;
            }
            let scale = 1.0 + (1.0 - trust[leg]) * c.untrusted_gain_measurement;
            match self.filter.correct(foot(leg), Some(0), &relative[leg], &Vector3::repeat(c.foot_position_noise.powi(2) * scale), c.gate) {
                Correction::Applied => self.stats.applied += 1,
                Correction::Rejected => {
                    self.stats.position_rejected += 1;
                    let at = self.filter.position() + relative[leg];
                    self.filter.reanchor(leg, &at, untrusted_var);
                }
            }
            // The foot's centre moves at its rolling velocity: the base at that minus the foot's
            // velocity relative to it.
            let odometry = rolling[leg] - relative_velocity[leg];
            match self.filter.correct(KalmanFilter::VELOCITY, None, &odometry, &odometry_variance.scale(scale), c.gate) {
                Correction::Applied => {
                    self.stats.applied += 1;
                    heard += 1;
                }
                Correction::Rejected => {
                    self.stats.velocity_rejected += 1;
                    rejected += 1;
                }
            }
        }
        self.filter.symmetrize();
        self.rejection_streak = if rejected > 0 && heard == 0 { self.rejection_streak + 1 } else { 0 };
        if self.rejection_streak >= c.recovery_updates {
            self.filter.widen_velocity(c.recovery_velocity.powi(2));
            self.stats.recoveries += 1;
            self.rejection_streak = 0;
        }

        let feet: [Vector3<f64>; LEG_COUNT] = std::array::from_fn(|leg| self.filter.foot(leg));
        let points: [Vector3<f64>; LEG_COUNT] = std::array::from_fn(|leg| feet[leg] - normal * self.model.legs[leg].foot_radius);
        let stance = trust.map(|t| t >= c.ground_trust);
        self.ground.update(&points, &stance, dt);

        self.stats.updates += 1;
        self.estimate = Estimate {
            time: self.estimate.time + dt,
            position: self.filter.position(),
            velocity: self.filter.velocity(),
            orientation: self.imu.orientation,
            angular_velocity: omega,
            feet,
            contact_trust: trust,
            ground: *self.ground.plane(),
        };
        Ok(&self.estimate)
    }

    /// The estimate as the controller's [`RobotState`] at `time`, with the joints as read.
    pub fn robot_state(&self, time: f64, joints: &JointReading) -> RobotState {
        let e = &self.estimate;
        RobotState {
            time,
            base_position: e.position,
            base_orientation: e.orientation,
            base_linear_velocity: e.velocity,
            base_angular_velocity: e.angular_velocity,
            q: joints.q,
            qd: joints.qd,
        }
    }
}

fn leg_q(joints: &JointReading, leg: usize) -> [f64; 3] {
    [joints.q[3 * leg], joints.q[3 * leg + 1], joints.q[3 * leg + 2]]
}

fn check_imu(imu: &ImuReading) -> Result<(), EstimatorError> {
    let finite = imu.orientation.coords.iter().chain(imu.gyroscope.iter()).chain(imu.accelerometer.iter()).all(|v| v.is_finite());
    if finite { Ok(()) } else { Err(EstimatorError::NonFinite("IMU")) }
}

fn check_joints(joints: &JointReading) -> Result<(), EstimatorError> {
    if joints.q.iter().chain(joints.qd.iter()).all(|v| v.is_finite()) { Ok(()) } else { Err(EstimatorError::NonFinite("joint")) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::UnitQuaternion;
    use quadgait_model::{home_pose, JOINT_COUNT};

    fn start(z: f64, pitch: f64) -> StartPose {
        let imu = ImuReading { orientation: UnitQuaternion::from_euler_angles(0.0, pitch, 0.0), gyroscope: Vector3::zeros(), accelerometer: Vector3::new(0.0, 0.0, 9.81) };
        StartPose { position: Vector3::new(0.0, 0.0, z), imu, joints: JointReading { q: home_pose(), qd: [0.0; JOINT_COUNT] } }
    }

    #[test]
    fn a_restart_is_a_new_estimator() {
        let model = RobotModel::go2();
        let mut used = StateEstimator::new(&model, EstimatorConfig::default(), &start(0.3, 0.0)).unwrap();
        let input = EstimatorInput { dt: 0.002, imu: Some(start(0.3, 0.0).imu), joints: start(0.3, 0.0).joints, contact_trust: [1.0; LEG_COUNT] };
        for _ in 0..100 {
            used.update(&input).unwrap();
        }
        used.restart(&start(0.28, 0.05)).unwrap();
        let fresh = StateEstimator::new(&model, EstimatorConfig::default(), &start(0.28, 0.05)).unwrap();
        assert_eq!(used.estimate(), fresh.estimate());
        assert_eq!(used.stats(), fresh.stats());
        let (mut a, mut b) = (used, fresh);
        assert_eq!(a.update(&input).unwrap(), b.update(&input).unwrap(), "and it goes on the same");
    }
}
