//! # quadgait-harness
//!
//! Plants and the study loop. A [`Plant`] is a simulated robot behind the robot's own interface:
//! motor commands in, a sensor frame out; [`RapierPlant`] is the Rapier Go2 with its motors and the
//! Go2's simulated sensors ([`SimulatedSensors`]), at LowState's precision. A [`ClosedLoop`] is a
//! plant driven by the runtime (`quadgait_runtime::Runtime`, the robot's own software, as the daemon
//! runs it). A trial ([`TrialRun`]) is a plant, the runtime, a script (speed, gait, course, pushes,
//! injected faults) and the referee (falls, metrics, estimation errors) on the plant's truth: the
//! API the studies (quadgait-experiments), the Python package and recordings use. It holds no
//! plotting, recording, thread pool or CLI.
//!
//! ```no_run
//! use quadgait_gait_core::GaitId;
//! use quadgait_harness::{run_trial, TrialConfig};
//! use quadgait_model::{RobotModel, TerrainSpec};
//!
//! let outcome = run_trial(&RobotModel::go2(), TrialConfig::new(GaitId::Trot, 1.0, TerrainSpec::Flat))?;
//! println!("CoT {:.3}, STB {:.3}, fell: {}", outcome.cot, outcome.stb, !outcome.success);
//! # Ok::<(), quadgait_harness::TrialError>(())
//! ```
//!
//! A trial runs one control period per physics step: the plant's sensor frame goes to the runtime
//! (its estimator, controller and gait policy; or, on ground-truth state, the simulator's state and
//! terrain given instead of the estimate), its motor commands drive the next step. Observers
//! (`FnMut(&TrialRun, bool)`) see every period, the last one flagged, for recordings and time series
//! ([`TimeseriesCollector`]). The runtime runs the studies' behaviour unless the trial's
//! [`Behaviour`] asks for the daemon's, or some of its elements.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod behaviour;
mod closed_loop;
mod error;
mod estimated;
mod falls;
mod physics;
mod plant;
#[cfg(feature = "mujoco")]
mod mujoco_plant;
mod rng;
mod robot_sensors;
mod sensors;
mod settings;
mod stand;
mod study_plant;
mod terrain_scan;
mod timeseries;
mod trial;

pub use closed_loop::ClosedLoop;
pub use error::{TrialConfigError, TrialError};
pub use plant::{lying_pose, Plant, RapierPlant, RapierPlantConfig, Spawn};
pub use study_plant::StudyPlant;
pub use physics::{Engine, Physics};
#[cfg(feature = "mujoco")]
pub use mujoco_plant::MujocoPlant;
pub use estimated::{EncoderSpike, EstimationErrors, Faults, FootSlip, ImuDropout, LateContact, StateSource};
pub use robot_sensors::{IdealImu, SensorConfig, SensorReadings, SimulatedSensors};
/// The state estimator's settings and its types (from quadgait-estimation), for studies and front ends.
pub use quadgait_estimation::{Estimate, EstimatorConfig, EstimatorStats, GroundEstimator};
pub use falls::{fall_check, FallThresholds};
pub use rng::SeededRng;
pub use sensors::SensorNoise;
pub use settings::{EngineSettings, PolicySettings, Settings, SettingsError, StudySettings, SECTIONS};
pub use stand::{pd_torques, run_stand, StandError, StandReport, StandRequest, STAND_KD, STAND_KP};
pub use terrain_scan::{ScanConfig, TerrainScanner};
pub use timeseries::{TimeseriesCollector, TrialTimeseries};
/// The actuator worlds and their settings (from the simulator), so that studies can choose one.
pub use quadgait_sim_rapier::{ActuatorConfig, Actuators};
pub use behaviour::Behaviour;
pub use trial::{forward_speed, run_trial, study_runtime, Perturbations, Push, TrialConfig, TrialOutcome, TrialRun};
