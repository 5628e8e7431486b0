//! The Go2's sensors, simulated from the simulator's true state: its IMU (the attitude of its own
//! filter, gyroscope, accelerometer, at its rate), its joint encoders and motor velocities, and the EDU
//! model's foot force sensors. Deterministic from the seed. docs/estimation.md has every value with its
//! source.

use nalgebra::{UnitQuaternion, Vector3};
use quadgait_estimation::{FootForces, ImuReading, JointReading};
use quadgait_model::{RobotState, JOINT_COUNT, LEG_COUNT};
use serde::{Deserialize, Serialize};

use crate::error::TrialError;
use crate::rng::SeededRng;

/// What the simulated sensors report and how badly. Noise levels are standard deviations per sample.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensorConfig {
    /// IMU output rate (Hz); between samples the last one is held. Default 500: the Go2's `LowState`
    /// rate (Unitree SDK2 documentation).
    pub imu_rate: f64,
    /// Roll and pitch noise of the IMU's attitude output (rad). Default 0.002 (an assumption: an
    /// AHRS-class MEMS attitude filter, about 0.1°).
    pub orientation_noise: f64,
    /// Largest yaw drift rate of the IMU's attitude output (rad/s); each seed draws a rate uniform in
    /// ±this. Default 1e-4 (0.34°/min, an assumption: a 6-axis filter without magnetometer, its gyroscope
    /// bias calibrated at start).
    pub yaw_drift: f64,
    /// Gyroscope noise (rad/s). Default 0.004: the Bosch BMI088's noise density 0.014 °/s/√Hz over its
    /// 230 Hz output bandwidth (the Go2's IMU part is not published; the BMI088 is a representative
    /// MEMS IMU of this class).
    pub gyroscope_noise: f64,
    /// Gyroscope bias per axis, drawn once per seed with this standard deviation (rad/s). Default 0.002
    /// (an assumption: after a start-up calibration).
    pub gyroscope_bias: f64,
    /// Accelerometer noise (m/s²). Default 0.02: the BMI088's 175 µg/√Hz over a 145 Hz bandwidth.
    pub accelerometer_noise: f64,
    /// Accelerometer bias per axis, drawn once per seed (m/s²). Default 0.02 (an assumption: after
    /// calibration; the BMI088's uncalibrated offset is up to ±20 mg).
    pub accelerometer_bias: f64,
    /// Accelerometer range (m/s²): readings saturate there. Default 235 (±24 g, the BMI088's widest).
    pub accelerometer_range: f64,
    /// Joint encoder resolution at the joint (rad). Default 3e-5 (an assumption: a 15-bit rotor encoder,
    /// 2π/2¹⁵, through the 6.33 reduction).
    pub encoder_resolution: f64,
    /// Joint angle noise beyond the resolution (rad). Default 0.
    pub joint_position_noise: f64,
    /// Joint velocity noise as the motors report it (rad/s). Default 0.05 (an assumption: the motors'
    /// differentiated and filtered encoder; quadgait's earlier typical level).
    pub joint_velocity_noise: f64,
    /// Whether the robot has foot force sensors (the Go2 EDU); if so, contact trust comes from them.
    /// Default false (the Go2 Air and Pro have none).
    pub foot_forces: bool,
    /// Foot force noise (N). Default 5 (an assumption: the EDU's uncalibrated pressure sensors).
    pub foot_force_noise: f64,
    /// Foot force gain error: each foot's sensor reads (1 + e)·F with e uniform in ±this, drawn per seed.
    /// Default 0.1 (an assumption).
    pub foot_force_gain_error: f64,
    /// Contact trust from a foot force: 0 below this (N). Default 15.
    pub contact_force_low: f64,
    /// Contact trust from a foot force: 1 above this (N). Default 40.
    pub contact_force_high: f64,
}

impl Default for SensorConfig {
    fn default() -> Self {
        SensorConfig {
            imu_rate: 500.0,
            orientation_noise: 0.002,
            yaw_drift: 1e-4,
            gyroscope_noise: 0.004,
            gyroscope_bias: 0.002,
            accelerometer_noise: 0.02,
            accelerometer_bias: 0.02,
            accelerometer_range: 235.0,
            encoder_resolution: 3e-5,
            joint_position_noise: 0.0,
            joint_velocity_noise: 0.05,
            foot_forces: false,
            foot_force_noise: 5.0,
            foot_force_gain_error: 0.1,
            contact_force_low: 15.0,
            contact_force_high: 40.0,
        }
    }
}

impl SensorConfig {
    /// Perfect sensors: the truth at every tick (for checks of the estimator alone).
    pub const PERFECT: SensorConfig = SensorConfig {
        imu_rate: 1e6,
        orientation_noise: 0.0,
        yaw_drift: 0.0,
        gyroscope_noise: 0.0,
        gyroscope_bias: 0.0,
        accelerometer_noise: 0.0,
        accelerometer_bias: 0.0,
        accelerometer_range: 1e9,
        encoder_resolution: 0.0,
        joint_position_noise: 0.0,
        joint_velocity_noise: 0.0,
        foot_forces: false,
        foot_force_noise: 0.0,
        foot_force_gain_error: 0.0,
        contact_force_low: 15.0,
        contact_force_high: 40.0,
    };

    /// Checks every value; the error names the field (`sensors.…`).
    pub fn validate(&self) -> Result<(), TrialError> {
        let non_negative = [
            ("sensors.orientation_noise", self.orientation_noise),
            ("sensors.yaw_drift", self.yaw_drift),
            ("sensors.gyroscope_noise", self.gyroscope_noise),
            ("sensors.gyroscope_bias", self.gyroscope_bias),
            ("sensors.accelerometer_noise", self.accelerometer_noise),
            ("sensors.accelerometer_bias", self.accelerometer_bias),
            ("sensors.encoder_resolution", self.encoder_resolution),
            ("sensors.joint_position_noise", self.joint_position_noise),
            ("sensors.joint_velocity_noise", self.joint_velocity_noise),
            ("sensors.foot_force_noise", self.foot_force_noise),
            ("sensors.foot_force_gain_error", self.foot_force_gain_error),
        ];
        for (field, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(TrialError::config(field, format!("{v} is not a finite non-negative number")));
            }
        }
        for (field, v) in [("sensors.imu_rate", self.imu_rate), ("sensors.accelerometer_range", self.accelerometer_range)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(TrialError::config(field, format!("{v} is not a finite positive number")));
            }
        }
        if !(self.contact_force_low.is_finite() && self.contact_force_high.is_finite() && 0.0 <= self.contact_force_low && self.contact_force_low < self.contact_force_high) {
            return Err(TrialError::config("sensors.contact_force_low", format!("[{}, {}] N is not an increasing pair of forces", self.contact_force_low, self.contact_force_high)));
        }
        Ok(())
    }
}

/// One tick's readings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorReadings {
    /// Simulated time of the readings (s).
    pub time: f64,
    /// The IMU sample (`None`: lost).
    pub imu: Option<ImuReading>,
    /// The encoders.
    pub joints: JointReading,
    /// The foot forces, on a robot that has them.
    pub foot_forces: Option<FootForces>,
}

/// The simulated sensors of one trial.
#[derive(Clone, Debug)]
pub struct SimulatedSensors {
    config: SensorConfig,
    rng: SeededRng,
    imu_offset: Vector3<f64>,
    gyroscope_bias: Vector3<f64>,
    accelerometer_bias: Vector3<f64>,
    yaw_rate: f64,
    force_gain: [f64; LEG_COUNT],
    /// Velocity of the IMU point and the time at the last sample (world), for the accelerometer.
    last_sample: Option<(f64, Vector3<f64>)>,
    held: Option<ImuReading>,
    next_sample: f64,
}

impl SimulatedSensors {
    /// The sensors of `config` for `seed`, the IMU at `imu_offset` in the base frame.
    pub fn new(config: SensorConfig, seed: u64, imu_offset: Vector3<f64>) -> SimulatedSensors {
        let mut rng = SeededRng::new(seed ^ 0x1a2b_3c4d_5e6f);
        let gyroscope_bias = Vector3::from_fn(|_, _| config.gyroscope_bias * rng.normal());
        let accelerometer_bias = Vector3::from_fn(|_, _| config.accelerometer_bias * rng.normal());
        let yaw_rate = rng.uniform(-config.yaw_drift, config.yaw_drift);
        let force_gain = std::array::from_fn(|_| 1.0 + rng.uniform(-config.foot_force_gain_error, config.foot_force_gain_error));
        SimulatedSensors { config, rng, imu_offset, gyroscope_bias, accelerometer_bias, yaw_rate, force_gain, last_sample: None, held: None, next_sample: 0.0 }
    }

    /// The settings.
    pub fn config(&self) -> &SensorConfig {
        &self.config
    }

    /// The readings of the true state `truth`, with the true normal forces under the feet `forces`. The
    /// IMU samples at its rate and holds its sample in between; its accelerometer reads the mean
    /// acceleration of the IMU point since its last sample (the velocity change over the sample period:
    /// an ideal anti-aliasing filter; the first reading is at rest).
    pub fn read(&mut self, truth: &RobotState, forces: &[f64; LEG_COUNT], gravity: f64) -> SensorReadings {
        let r = truth.base_orientation;
        let omega = truth.base_angular_velocity;
        let imu = self.sampling(truth.time).then(|| {
            let v_imu = truth.base_linear_velocity + omega.cross(&(r * self.imu_offset));
            let a_imu = match self.last_sample {
                Some((t0, v0)) if truth.time > t0 => (v_imu - v0) / (truth.time - t0),
                _ => Vector3::zeros(),
            };
            self.last_sample = Some((truth.time, v_imu));
            IdealImu { orientation: r, gyroscope: r.inverse() * omega, accelerometer: r.inverse() * (a_imu + Vector3::new(0.0, 0.0, gravity)) }
        });
        self.measure(truth.time, imu, &JointReading { q: truth.q, qd: truth.qd }, forces)
    }

    /// The readings of an engine's own ideal sensors (`imu`, what the IMU would read at `time` without
    /// error; `joints`; the normal forces under the feet `forces`), through the same errors, rate and
    /// hold as [`SimulatedSensors::read`].
    pub fn read_ideal(&mut self, time: f64, imu: &IdealImu, joints: &JointReading, forces: &[f64; LEG_COUNT]) -> SensorReadings {
        let imu = self.sampling(time).then_some(*imu);
        self.measure(time, imu, joints, forces)
    }

    /// Whether the IMU takes a new sample at `time` (and when the next is due).
    fn sampling(&mut self, time: f64) -> bool {
        let due = self.held.is_none() || time >= self.next_sample - 1e-9;
        if due {
            self.next_sample = time + 1.0 / self.config.imu_rate;
        }
        due
    }

    /// The sensors' errors on the ideal readings: a new IMU sample where `imu` is one (else the held
    /// one), the encoders, the foot forces.
    fn measure(&mut self, time: f64, imu: Option<IdealImu>, ideal: &JointReading, forces: &[f64; LEG_COUNT]) -> SensorReadings {
        let c = self.config;
        if let Some(imu) = imu {
            let noise = |rng: &mut SeededRng, s: f64| Vector3::from_fn(|_, _| s * rng.normal());
            let accelerometer = (imu.accelerometer + self.accelerometer_bias + noise(&mut self.rng, c.accelerometer_noise)).map(|v| v.clamp(-c.accelerometer_range, c.accelerometer_range));
            let gyroscope = imu.gyroscope + self.gyroscope_bias + noise(&mut self.rng, c.gyroscope_noise);
            let tilt = UnitQuaternion::from_euler_angles(c.orientation_noise * self.rng.normal(), c.orientation_noise * self.rng.normal(), 0.0);
            let drift = UnitQuaternion::from_euler_angles(0.0, 0.0, self.yaw_rate * time);
            self.held = Some(ImuReading { orientation: drift * imu.orientation * tilt, gyroscope, accelerometer });
        }
        let mut joints = *ideal;
        for i in 0..JOINT_COUNT {
            if c.encoder_resolution > 0.0 {
                joints.q[i] = (ideal.q[i] / c.encoder_resolution).round() * c.encoder_resolution;
            }
            joints.q[i] += c.joint_position_noise * self.rng.normal();
            joints.qd[i] += c.joint_velocity_noise * self.rng.normal();
        }
        let foot_forces = c.foot_forces.then(|| std::array::from_fn(|leg| (forces[leg] * self.force_gain[leg] + c.foot_force_noise * self.rng.normal()).max(0.0)));
        SensorReadings { time, imu: self.held, joints, foot_forces }
    }
}

/// What an IMU reads without error at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdealImu {
    /// Its orientation in the world (the base's).
    pub orientation: UnitQuaternion<f64>,
    /// Angular velocity, IMU frame (rad/s).
    pub gyroscope: Vector3<f64>,
    /// Specific force, IMU frame (m/s²).
    pub accelerometer: Vector3<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadgait_model::home_pose;

    fn at_rest(t: f64) -> RobotState {
        RobotState {
            time: t,
            base_position: Vector3::new(0.0, 0.0, 0.3),
            base_orientation: UnitQuaternion::from_euler_angles(0.0, 0.1, 0.0),
            base_linear_velocity: Vector3::zeros(),
            base_angular_velocity: Vector3::zeros(),
            q: home_pose(),
            qd: [0.0; JOINT_COUNT],
        }
    }

    #[test]
    fn perfect_sensors_at_rest_read_gravity_and_the_true_joints() {
        let mut s = SimulatedSensors::new(SensorConfig::PERFECT, 1, Vector3::new(-0.02557, 0.0, 0.04232));
        let mut frame = s.read(&at_rest(0.0), &[40.0; 4], 9.81);
        for k in 1..10 {
            frame = s.read(&at_rest(k as f64 * 1e-3), &[40.0; 4], 9.81);
        }
        let imu = frame.imu.unwrap();
        // Pitched 0.1 rad nose down: gravity's reaction seen in the body frame.
        let expected = UnitQuaternion::from_euler_angles(0.0, 0.1, 0.0).inverse() * Vector3::new(0.0, 0.0, 9.81);
        assert!((imu.accelerometer - expected).norm() < 1e-9);
        assert!(imu.gyroscope.norm() < 1e-12);
        assert_eq!(frame.joints.q, home_pose());
        assert!(frame.foot_forces.is_none());
    }

    #[test]
    fn the_default_sensors_hold_their_imu_sample_between_500_hz_ticks_and_quantise_the_encoders() {
        let mut s = SimulatedSensors::new(SensorConfig::default(), 1, Vector3::zeros());
        let a = s.read(&at_rest(0.0), &[0.0; 4], 9.81);
        let b = s.read(&at_rest(0.001), &[0.0; 4], 9.81);
        let c = s.read(&at_rest(0.002), &[0.0; 4], 9.81);
        assert_eq!(a.imu, b.imu, "held between samples");
        assert_ne!(b.imu, c.imu, "a new sample every 2 ms");
        for q in c.joints.q {
            let counts = q / 3e-5;
            assert!((counts - counts.round()).abs() < 1e-6);
        }
    }

    #[test]
    fn the_noise_levels_are_what_the_config_says() {
        // Gyroscope noise over many samples (bias removed by the sample mean) matches its σ.
        let config = SensorConfig { imu_rate: 1000.0, ..SensorConfig::default() };
        let mut s = SimulatedSensors::new(config, 7, Vector3::zeros());
        let xs: Vec<f64> = (0..20000).map(|k| s.read(&at_rest(k as f64 * 1e-3), &[0.0; 4], 9.81).imu.unwrap().gyroscope.x).collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let sd = (xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / xs.len() as f64).sqrt();
        assert!((sd - 0.004).abs() < 0.0002, "σ {sd}");
        assert!(mean.abs() < 4.0 * 0.002, "the bias is of its σ: {mean}");
    }
}
