//! What the robot's sensors give each period, as the runtime takes it.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use quadgait_estimation::{ImuReading, JointReading};
use quadgait_model::{JOINT_COUNT, LEG_COUNT};

/// One reading of the robot's sensors, raw (Unitree's LowState carries the same: the IMU, the twelve
/// encoders, the foot force sensors and the battery).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SensorFrame {
    /// The IMU's orientation quaternion (w, x, y, z), as the IMU reports it (not normalised: a
    /// quaternion that is not a unit one is a bad reading).
    pub quaternion: [f64; 4],
    /// Angular rate (rad/s, IMU frame).
    pub gyroscope: [f64; 3],
    /// Specific force (m/s², IMU frame).
    pub accelerometer: [f64; 3],
    /// Joint angles, canonical order (rad).
    pub q: [f64; JOINT_COUNT],
    /// Joint speeds, canonical order (rad/s).
    pub qd: [f64; JOINT_COUNT],
    /// Foot force sensors, FR FL RR RL (the robot's units; zero where it has none).
    pub foot_force: [f64; LEG_COUNT],
    /// Battery power drawn (W; zero where the robot does not report it).
    pub battery_power: f64,
    /// The IMU's sample of this period was lost (its fields hold the last one): the estimator goes on
    /// on the legs alone. A Go2's LowState always carries one; a fault study may lose some.
    pub imu_lost: bool,
}

impl SensorFrame {
    /// The IMU and the encoders as the estimator takes them.
    pub fn readings(&self) -> (ImuReading, JointReading) {
        let [w, x, y, z] = self.quaternion;
        let orientation = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
        let v = |a: [f64; 3]| Vector3::new(a[0], a[1], a[2]);
        let imu = ImuReading { orientation, gyroscope: v(self.gyroscope), accelerometer: v(self.accelerometer) };
        (imu, JointReading { q: self.q, qd: self.qd })
    }

    /// The norm of the IMU's quaternion.
    pub fn quaternion_norm(&self) -> f64 {
        self.quaternion.iter().map(|v| v * v).sum::<f64>().sqrt()
    }
}
