//! The state estimator for users of the bare simulator: the Go2's simulated sensors in (from
//! `Sim.read_sensors()`, or a robot's own readings in the same form), the estimate out.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use quadgait_estimation::{ImuReading, JointReading};
use quadgait_harness::{EstimatorConfig, SensorReadings};
use quadgait_model::{Ground, RobotModel, JOINT_COUNT, LEG_COUNT};

use crate::arrays::{column, rows};
use crate::errors::{model_error, value_error};

/// Readings as a dict: `time`, `imu_orientation` (qx, qy, qz, qw; None for a lost sample), `gyroscope`
/// (3, rad/s, IMU frame), `accelerometer` (3, m/s², specific force), `q` and `qd` (12), `foot_force`
/// (4, N; None without foot sensors).
pub fn readings_dict<'py>(py: Python<'py>, frame: &SensorReadings) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time", frame.time)?;
    match &frame.imu {
        Some(imu) => {
            let q = imu.orientation;
            d.set_item("imu_orientation", column(py, &[q.i, q.j, q.k, q.w]))?;
            d.set_item("gyroscope", column(py, imu.gyroscope.as_slice()))?;
            d.set_item("accelerometer", column(py, imu.accelerometer.as_slice()))?;
        }
        None => {
            d.set_item("imu_orientation", py.None())?;
            d.set_item("gyroscope", py.None())?;
            d.set_item("accelerometer", py.None())?;
        }
    }
    d.set_item("q", column(py, &frame.joints.q))?;
    d.set_item("qd", column(py, &frame.joints.qd))?;
    match &frame.foot_forces {
        Some(f) => d.set_item("foot_force", column(py, f))?,
        None => d.set_item("foot_force", py.None())?,
    }
    Ok(d)
}

fn vector<const N: usize>(d: &Bound<'_, PyDict>, key: &str) -> PyResult<Option<[f64; N]>> {
    let Some(item) = d.get_item(key)? else { return Err(value_error(format!("readings: '{key}' is missing"))) };
    if item.is_none() {
        return Ok(None);
    }
    let v: Vec<f64> = item.extract().map_err(|_| value_error(format!("readings: '{key}' is not a sequence of numbers")))?;
    <[f64; N]>::try_from(v.as_slice()).map(Some).map_err(|_| value_error(format!("readings: '{key}' has {} values, {N} needed", v.len())))
}

/// The readings of a dict (see [`readings_dict`]).
fn frame_of(d: &Bound<'_, PyDict>) -> PyResult<SensorReadings> {
    let q = vector::<JOINT_COUNT>(d, "q")?.ok_or_else(|| value_error("readings: 'q' is None"))?;
    let qd = vector::<JOINT_COUNT>(d, "qd")?.ok_or_else(|| value_error("readings: 'qd' is None"))?;
    let imu = match (vector::<4>(d, "imu_orientation")?, vector::<3>(d, "gyroscope")?, vector::<3>(d, "accelerometer")?) {
        (Some(o), Some(g), Some(a)) => {
            let raw = Quaternion::new(o[3], o[0], o[1], o[2]);
            if !(raw.norm().is_finite() && raw.norm() > 1e-9) {
                return Err(value_error("readings: 'imu_orientation' (qx, qy, qz, qw) is zero or not finite"));
            }
            Some(ImuReading { orientation: UnitQuaternion::from_quaternion(raw), gyroscope: Vector3::from(g), accelerometer: Vector3::from(a) })
        }
        (None, None, None) => None,
        _ => return Err(value_error("readings: imu_orientation, gyroscope and accelerometer are all given or all None (a lost sample)")),
    };
    let time = d.get_item("time")?.map(|t| t.extract::<f64>()).transpose()?.unwrap_or(0.0);
    let foot_forces = if d.contains("foot_force")? { vector::<LEG_COUNT>(d, "foot_force")? } else { None };
    Ok(SensorReadings { time, imu, joints: JointReading { q, qd }, foot_forces })
}

/// The Go2's state estimator (docs/estimation.md): a linear Kalman filter of base position, velocity
/// and the feet on IMU acceleration and leg kinematics, and the ground plane under the stance feet.
#[pyclass(module = "quadgait._native")]
pub struct Estimator {
    model: RobotModel,
    config: EstimatorConfig,
    inner: Option<quadgait_estimation::StateEstimator>,
}

#[pymethods]
impl Estimator {
    /// An estimator for `urdf` (default: the embedded Go2) with the default settings, not yet started.
    #[new]
    #[pyo3(signature = (urdf=None))]
    fn new(urdf: Option<std::path::PathBuf>) -> PyResult<Estimator> {
        let model = RobotModel::load(urdf.as_deref()).map_err(|e| model_error(&e))?;
        Ok(Estimator { model, config: EstimatorConfig::default(), inner: None })
    }

    /// Starts (or restarts) the estimate at `base_position` (x, y, z; the origin of its world frame)
    /// from the first readings (a dict as `Sim.read_sensors()` gives; the IMU sample must be there).
    fn start(&mut self, readings: &Bound<'_, PyDict>, base_position: Vec<f64>) -> PyResult<()> {
        let frame = frame_of(readings)?;
        let p = <[f64; 3]>::try_from(base_position.as_slice()).map_err(|_| value_error(format!("base_position: {} values given, 3 needed", base_position.len())))?;
        let imu = frame.imu.ok_or_else(|| value_error("readings: the first readings need an IMU sample"))?;
        let start = quadgait_estimation::StartPose { position: Vector3::from(p), imu, joints: frame.joints };
        self.inner = Some(quadgait_estimation::StateEstimator::new(&self.model, self.config, &start).map_err(|e| value_error(e.to_string()))?);
        Ok(())
    }

    /// One update over `dt` seconds with `readings`; `contact_trust` (4 values in [0, 1], FR FL RR RL)
    /// says how surely each foot is planted (default all 1: standing). Returns the estimate (see
    /// `estimate`).
    #[pyo3(signature = (readings, dt, contact_trust=None))]
    fn update<'py>(&mut self, py: Python<'py>, readings: &Bound<'py, PyDict>, dt: f64, contact_trust: Option<Vec<f64>>) -> PyResult<Bound<'py, PyDict>> {
        let frame = frame_of(readings)?;
        let trust = match contact_trust {
            None => [1.0; LEG_COUNT],
            Some(v) => <[f64; LEG_COUNT]>::try_from(v.as_slice()).map_err(|_| value_error(format!("contact_trust: {} values given, 4 needed (FR FL RR RL)", v.len())))?,
        };
        if trust.iter().any(|t| !(t.is_finite() && (0.0..=1.0).contains(t))) {
            return Err(value_error(format!("contact_trust: {trust:?} is not four numbers in [0, 1]")));
        }
        let inner = self.inner.as_mut().ok_or_else(|| value_error("update: call start(readings, base_position) first"))?;
        let input = quadgait_estimation::EstimatorInput { dt, imu: frame.imu, joints: frame.joints, contact_trust: trust };
        inner.update(&input).map_err(|e| value_error(e.to_string()))?;
        self.estimate(py)
    }

    /// The last estimate: `position`, `velocity` (3, world), `orientation` (qx, qy, qz, qw),
    /// `angular_velocity` (3, world), `feet` (4, 3), `contact_trust` (4), and the ground plane under the
    /// feet: `ground_height` (at the base), `incline` (along +x), `cross_incline` (along +y), `slope` and
    /// `slope_direction` (rad).
    fn estimate<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let inner = self.inner.as_ref().ok_or_else(|| value_error("estimate: call start(readings, base_position) first"))?;
        let e = inner.estimate();
        let d = PyDict::new(py);
        let q = e.orientation;
        d.set_item("time", e.time)?;
        d.set_item("position", column(py, e.position.as_slice()))?;
        d.set_item("velocity", column(py, e.velocity.as_slice()))?;
        d.set_item("orientation", column(py, &[q.i, q.j, q.k, q.w]))?;
        d.set_item("angular_velocity", column(py, e.angular_velocity.as_slice()))?;
        let feet: Vec<[f64; 3]> = e.feet.iter().map(|f| [f.x, f.y, f.z]).collect();
        d.set_item("feet", rows(py, &feet))?;
        d.set_item("contact_trust", column(py, &e.contact_trust))?;
        d.set_item("ground_height", e.ground.height(e.position.x, e.position.y))?;
        d.set_item("incline", e.ground.incline)?;
        d.set_item("cross_incline", e.ground.cross_incline)?;
        d.set_item("slope", e.ground.slope())?;
        d.set_item("slope_direction", e.ground.slope_direction())?;
        Ok(d)
    }

    /// What the estimator counted: updates, lost IMU samples, gated velocity and position
    /// measurements, vetoed contacts, recoveries.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        if let Some(inner) = &self.inner {
            let s = inner.stats();
            d.set_item("updates", s.updates)?;
            d.set_item("imu_missing", s.imu_missing)?;
            d.set_item("velocity_rejected", s.velocity_rejected)?;
            d.set_item("position_rejected", s.position_rejected)?;
            d.set_item("contact_vetoed", s.contact_vetoed)?;
            d.set_item("recoveries", s.recoveries)?;
        }
        Ok(d)
    }

    fn __repr__(&self) -> String {
        match &self.inner {
            None => "Estimator(not started)".into(),
            Some(e) => format!("Estimator(t={:.3}, {} updates)", e.estimate().time, e.stats().updates),
        }
    }
}
