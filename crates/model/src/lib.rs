//! # quadgait-model
//!
//! The immutable models quadgait simulates and controls, with no simulator in them:
//!
//! - [`RobotModel`]: a quadruped loaded from URDF ([`RobotModel::from_urdf_file`]). Visuals are ignored,
//!   links without `<inertial>` are massless, fixed joints are merged into their parent body (mass,
//!   COM, inertia by the parallel-axis rule, colliders moved along), and the twelve actuated joints are
//!   found by leg (FR, FL, RR, RL) and role (hip, thigh, calf). Every value is validated; an error names
//!   the file, the element and the reason.
//! - Leg kinematics ([`RobotModel::leg_kinematics`]): foot position and Jacobian in the base frame, from
//!   the loaded joint origins and axes; their inverse ([`RobotModel::leg_inverse_kinematics`]); the
//!   whole-body composite inertia ([`RobotModel::composite_inertia`]).
//! - [`TerrainSpec`] (what a user writes, parsed once) and [`Terrain`] (its profile: flat, uniform
//!   slopes and piecewise courses, with height, normal and slope-pitch queries); [`Ground`], the queries
//!   a controller makes of the ground, answered by a terrain or by a [`GroundPlane`] estimate.
//! - [`RobotState`]: the base and joint state, as a simulator or an estimator gives it; [`home_pose`].
//!
//! Conventions (SPEC.md): SI units, world x forward, y left, z up; leg order FR, FL, RR, RL; joint
//! order per leg hip, thigh, calf.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod error;
mod ground;
mod home;
mod inverse_kinematics;
mod kinematics;
mod mesh;
mod motor;
mod robot;
mod state;
mod terrain;
mod terrain_spec;
mod urdf;

pub use error::{ModelError, ModelErrorKind};
pub use inverse_kinematics::{damped_least_squares, LegInverse};
pub use kinematics::{CompositeInertia, LegKinematics};
pub use motor::MotorCommand;
pub use robot::{
    ActuatedJoint, Body, Collider, JointRole, LegChain, RobotModel, Shape, JOINT_COUNT, LEG_COUNT, LEG_NAMES,
};
pub use ground::{Ground, GroundPlane};
pub use home::{home_pose, HOME_LEG};
pub use state::{FootContact, RobotState};
pub use terrain::{Terrain, TerrainSegment};
pub use terrain_spec::{Section, Sections, TerrainError, TerrainSpec, MAX_SECTIONS};

/// The project's Unitree Go2 model (`models/go2/go2.urdf`), embedded so the tools work from any folder.
pub const GO2_URDF: &str = include_str!("../../../models/go2/go2.urdf");

impl RobotModel {
    /// The project's Go2 model, from the embedded [`GO2_URDF`].
    pub fn go2() -> RobotModel {
        RobotModel::from_urdf_str(GO2_URDF, std::path::Path::new("."), std::path::Path::new("models/go2/go2.urdf (embedded)"))
            .expect("the embedded Go2 model is valid (tested)")
    }

    /// The model of the URDF file `urdf`, or the embedded Go2 for `None`.
    pub fn load(urdf: Option<&std::path::Path>) -> Result<RobotModel, ModelError> {
        match urdf {
            Some(path) => RobotModel::from_urdf_file(path),
            None => Ok(RobotModel::go2()),
        }
    }
}

/// Poses, vectors and matrices used throughout (nalgebra, f64).
pub mod math {
    pub use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
}
