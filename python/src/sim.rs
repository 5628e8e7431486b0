//! The bare simulator, for users who bring their own controller (or learn one).

use std::path::PathBuf;

use quadgait_model::{home_pose, RobotModel, Terrain, JOINT_COUNT, LEG_NAMES};
use quadgait_sim_rapier::{SimConfig, Simulator};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::arrays::{column, rows};
use crate::errors::{model_error, sim_error, value_error};

/// The Go2 (or any quadruped URDF) in Rapier on a terrain.
#[pyclass(module = "quadgait._native")]
pub struct Sim {
    sim: Simulator,
    model: RobotModel,
    sensors: quadgait_harness::SimulatedSensors,
    sensor_config: quadgait_harness::SensorConfig,
    sensor_seed: u64,
}

fn sensors_of(config: quadgait_harness::SensorConfig, seed: u64) -> quadgait_harness::SimulatedSensors {
    quadgait_harness::SimulatedSensors::new(config, seed, quadgait_harness::EstimatorConfig::default().imu_offset())
}

fn twelve(argument: &str, values: &[f64]) -> PyResult<[f64; JOINT_COUNT]> {
    <[f64; JOINT_COUNT]>::try_from(values).map_err(|_| value_error(format!("{argument}: {} values given, 12 needed (one per joint, in joint_names order)", values.len())))
}

#[pymethods]
impl Sim {
    /// A simulator of `urdf` (default: the embedded Go2) on `terrain`, with time step `dt` (s) and
    /// friction coefficient `mu`; `substeps` and `pgs_iterations` set Rapier's solver (default: the
    /// simulator's, 2 substeps of 3 passes); `actuators` is "go2" (the Go2's motors: torque–speed
    /// envelope, rotor inertia, friction, 2 ms command delay) or "ideal". The robot starts standing in
    /// its home pose at the origin. `read_sensors()` gives the Go2's simulated sensors, their noise
    /// seeded by `sensor_seed`; `foot_forces` gives it the EDU's foot force sensors.
    #[new]
    #[pyo3(signature = (urdf=None, terrain="flat", dt=0.001, mu=0.8, substeps=None, pgs_iterations=None, actuators="go2", sensor_seed=0, foot_forces=false))]
    #[allow(clippy::too_many_arguments)]
    fn new(urdf: Option<PathBuf>, terrain: &str, dt: f64, mu: f64, substeps: Option<usize>, pgs_iterations: Option<usize>, actuators: &str, sensor_seed: u64, foot_forces: bool) -> PyResult<Sim> {
        let kind: quadgait_sim_rapier::Actuators = actuators.parse().map_err(|e| value_error(format!("actuators: {e}")))?;
        let model = RobotModel::load(urdf.as_deref()).map_err(|e| model_error(&e))?;
        let ground = Terrain::parse(terrain).map_err(|e| value_error(format!("terrain: {e}")))?;
        let defaults = SimConfig::default();
        let config = SimConfig {
            dt,
            friction: mu,
            substeps: substeps.unwrap_or(defaults.substeps),
            pgs_iterations: pgs_iterations.unwrap_or(defaults.pgs_iterations),
            actuators: quadgait_sim_rapier::ActuatorConfig::of(kind),
            ..defaults
        };
        let mut sim = Simulator::new(&model, &ground, config).map_err(|e| sim_error(&e))?;
        sim.spawn_standing(&home_pose(), 0.0, 0.0).map_err(|e| sim_error(&e))?;
        let sensor_config = quadgait_harness::SensorConfig { foot_forces, ..Default::default() };
        Ok(Sim { sim, model, sensors: sensors_of(sensor_config, sensor_seed), sensor_config, sensor_seed })
    }

    /// What the Go2's sensors report of the current state (docs/estimation.md): `time`,
    /// `imu_orientation` (qx, qy, qz, qw: the IMU's own attitude, with noise and slow yaw drift),
    /// `gyroscope` and `accelerometer` (3, IMU frame; the IMU samples at 500 Hz and holds its sample in
    /// between), `q` and `qd` (12: encoders and motor velocities), `foot_force` (4, N, with
    /// `foot_forces=True`; else None). Call it once per step: the accelerometer differentiates the
    /// velocity since its last sample. Feed it to `quadgait.Estimator`.
    fn read_sensors<'py>(&mut self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let forces = self.sim.foot_contacts().map(|c| c.normal_force);
        let frame = self.sensors.read(self.sim.state(), &forces, self.sim.config().gravity);
        crate::estimation::readings_dict(py, &frame)
    }

    /// Puts the robot back at rest and the clock at 0: joint angles `q` (default: the home pose), and
    /// the base at `base_pose` — (x, y, z) or (x, y, z, qx, qy, qz, qw) — or, by default, standing on
    /// the ground at the origin.
    #[pyo3(signature = (base_pose=None, q=None))]
    fn reset(&mut self, base_pose: Option<Vec<f64>>, q: Option<Vec<f64>>) -> PyResult<()> {
        self.sensors = sensors_of(self.sensor_config, self.sensor_seed);
        let q = match q {
            Some(v) => twelve("q", &v)?,
            None => home_pose(),
        };
        match base_pose {
            None => self.sim.spawn_standing(&q, 0.0, 0.0),
            Some(p) => {
                let rotation = match p.len() {
                    3 => UnitQuaternion::identity(),
                    7 => {
                        let raw = Quaternion::new(p[6], p[3], p[4], p[5]);
                        if !(raw.norm().is_finite() && raw.norm() > 1e-9) {
                            return Err(value_error("base_pose: the quaternion (qx, qy, qz, qw) is zero or not finite"));
                        }
                        UnitQuaternion::from_quaternion(raw)
                    }
                    n => return Err(value_error(format!("base_pose: {n} values given; give (x, y, z) or (x, y, z, qx, qy, qz, qw)"))),
                };
                self.sim.spawn(&Isometry3::from_parts(Translation3::new(p[0], p[1], p[2]), rotation), &q)
            }
        }
        .map_err(|e| sim_error(&e))
    }

    /// Advances one time step with joint torques `tau` (12 values, N·m, joint_names order) and,
    /// optionally, the motor drivers' targets and gains as Unitree's LowCmd gives them: each joint then
    /// applies tau + kp (q − q_joint) + kd (qd − qd_joint) every step (12 values each; defaults 0).
    /// Torques beyond a joint's limit (the effort limit, or with go2 actuators the torque–speed
    /// envelope) are limited: returns a (12,) bool array, True where limited.
    #[pyo3(signature = (tau, q=None, qd=None, kp=None, kd=None))]
    fn step<'py>(&mut self, py: Python<'py>, tau: Vec<f64>, q: Option<Vec<f64>>, qd: Option<Vec<f64>>, kp: Option<Vec<f64>>, kd: Option<Vec<f64>>) -> PyResult<Bound<'py, numpy::PyArray1<bool>>> {
        let tau = twelve("tau", &tau)?;
        let or_zero = |name: &str, v: Option<Vec<f64>>| v.map_or(Ok([0.0; JOINT_COUNT]), |v| twelve(name, &v));
        let (q, qd, kp, kd) = (or_zero("q", q)?, or_zero("qd", qd)?, or_zero("kp", kp)?, or_zero("kd", kd)?);
        let commands: [quadgait_model::MotorCommand; JOINT_COUNT] = std::array::from_fn(|i| quadgait_model::MotorCommand { tau: tau[i], q: q[i], qd: qd[i], kp: kp[i], kd: kd[i] });
        let sim = &mut self.sim;
        let report = py.detach(move || sim.step_commands(&commands)).map_err(|e| sim_error(&e))?;
        let clamped: Vec<bool> = (0..JOINT_COUNT).map(|i| report.clamped & (1 << i) != 0).collect();
        Ok(numpy::PyArray1::from_vec(py, clamped))
    }

    /// The state after the last step: `time` (s), `base_position` (3), `base_orientation` (4: qx, qy, qz,
    /// qw), `base_linear_velocity` and `base_angular_velocity` (3, world frame), `q`, `qd`, `tau` (12:
    /// the torques applied), `foot_position` (4, 3: foot centres, world), `foot_contact` (4, bool),
    /// `foot_force` (4: normal force, N) and `foot_normal` (4, 3).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.sim.state();
        let d = PyDict::new(py);
        let q = s.base_orientation;
        d.set_item("time", s.time)?;
        d.set_item("base_position", column(py, s.base_position.as_slice()))?;
        d.set_item("base_orientation", column(py, &[q.i, q.j, q.k, q.w]))?;
        d.set_item("base_linear_velocity", column(py, s.base_linear_velocity.as_slice()))?;
        d.set_item("base_angular_velocity", column(py, s.base_angular_velocity.as_slice()))?;
        d.set_item("q", column(py, &s.q))?;
        d.set_item("qd", column(py, &s.qd))?;
        d.set_item("tau", column(py, self.sim.applied_torques()))?;
        let feet: Vec<[f64; 3]> = self.sim.foot_positions().iter().map(|p| [p.x, p.y, p.z]).collect();
        d.set_item("foot_position", rows(py, &feet))?;
        let contacts = self.sim.foot_contacts();
        d.set_item("foot_contact", column(py, &contacts.map(|c| c.in_contact)))?;
        d.set_item("foot_force", column(py, &contacts.map(|c| c.normal_force)))?;
        let normals: Vec<[f64; 3]> = contacts.iter().map(|c| [c.normal.x, c.normal.y, c.normal.z]).collect();
        d.set_item("foot_normal", rows(py, &normals))?;
        Ok(d)
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.sim.state().time
    }

    /// The time step (s).
    #[getter]
    fn dt(&self) -> f64 {
        self.sim.config().dt
    }

    /// Joint names in the order of `q`, `qd` and `tau`.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.sim.joint_names().to_vec()
    }

    /// Foot names in the order of the foot arrays: FR, FL, RR, RL.
    #[getter]
    fn foot_names(&self) -> Vec<&'static str> {
        LEG_NAMES.to_vec()
    }

    /// The home (standing) joint angles (rad).
    #[getter]
    fn home_pose<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        column(py, &home_pose())
    }

    /// Each joint's effort limit (N·m).
    #[getter]
    fn effort_limits<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        column(py, &self.model.effort_limits())
    }

    /// The robot's total mass (kg).
    #[getter]
    fn mass(&self) -> f64 {
        self.model.total_mass()
    }

    /// The ground height (m) at (x, y).
    fn ground_height(&self, x: f64, y: f64) -> f64 {
        self.sim.terrain().height(x, y)
    }

    fn __repr__(&self) -> String {
        format!("Sim(terrain='{}', dt={}, mu={}, t={:.3})", self.sim.terrain(), self.sim.config().dt, self.sim.config().friction, self.sim.state().time)
    }
}
