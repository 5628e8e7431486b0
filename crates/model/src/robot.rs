//! The robot model: bodies (URDF links after fixed-joint merging), the twelve actuated joints, the legs.

use std::path::PathBuf;

use nalgebra::{Isometry3, Matrix3, Point3, Unit, Vector3};

/// Number of legs.
pub const LEG_COUNT: usize = 4;
/// Number of actuated joints (three per leg).
pub const JOINT_COUNT: usize = 12;
/// Leg names in the canonical order used for every array: FR, FL, RR, RL (the Unitree SDK order).
pub const LEG_NAMES: [&str; LEG_COUNT] = ["FR", "FL", "RR", "RL"];

/// A collision shape, in the frame of its [`Collider`].
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A box with the given half extents along x, y, z.
    Box {
        /// Half extents in metres.
        half_extents: Vector3<f64>,
    },
    /// A cylinder along z.
    Cylinder {
        /// Radius in metres.
        radius: f64,
        /// Half of the length in metres.
        half_length: f64,
    },
    /// A capsule along z (a cylinder of `half_length` capped by hemispheres).
    Capsule {
        /// Radius in metres.
        radius: f64,
        /// Half of the cylinder part's length in metres.
        half_length: f64,
    },
    /// A sphere.
    Sphere {
        /// Radius in metres.
        radius: f64,
    },
    /// The convex hull of a mesh's vertices.
    ConvexHull {
        /// Vertices, scaled as the URDF asks.
        points: Vec<Point3<f64>>,
    },
}

/// A collision shape attached to a body.
#[derive(Clone, Debug, PartialEq)]
pub struct Collider {
    /// The shape.
    pub shape: Shape,
    /// Pose of the shape in the body frame.
    pub pose: Isometry3<f64>,
    /// The URDF link the shape came from.
    pub link: String,
    /// Leg index (0..3) if this is that leg's foot.
    pub foot_of: Option<usize>,
}

/// A URDF link merged into a body through fixed joints (the body's own link included).
#[derive(Clone, Debug, PartialEq)]
pub struct MergedLink {
    /// The URDF link name.
    pub name: String,
    /// Pose of the link frame in the body frame (identity for the body's own link).
    pub pose: Isometry3<f64>,
}

/// A rigid body: one moving URDF link with every link fixed to it merged in.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// The name of the moving link.
    pub name: String,
    /// The parent body (`None` for the floating base).
    pub parent: Option<usize>,
    /// The actuated joint that connects this body to its parent (index into [`RobotModel::joints`]).
    pub joint: Option<usize>,
    /// Mass in kg.
    pub mass: f64,
    /// Centre of mass in the body frame.
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass, in body-frame axes (kg·m²).
    pub inertia: Matrix3<f64>,
    /// Collision shapes.
    pub colliders: Vec<Collider>,
    /// The URDF links this body stands for, with their poses in the body frame.
    pub links: Vec<MergedLink>,
}

/// The role of an actuated joint within its leg.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointRole {
    /// Hip abduction/adduction (the first joint from the base).
    Hip = 0,
    /// Hip flexion (thigh).
    Thigh = 1,
    /// Knee (calf).
    Calf = 2,
}

/// A revolute joint driven by a motor.
#[derive(Clone, Debug, PartialEq)]
pub struct ActuatedJoint {
    /// The URDF joint name.
    pub name: String,
    /// Leg index (0..3, FR FL RR RL).
    pub leg: usize,
    /// Role within the leg.
    pub role: JointRole,
    /// Parent body index.
    pub parent: usize,
    /// Child body index.
    pub child: usize,
    /// Pose of the child body frame at q = 0, in the parent body frame.
    pub origin: Isometry3<f64>,
    /// Rotation axis in the child (and joint) frame, unit length.
    pub axis: Unit<Vector3<f64>>,
    /// Lower position limit in rad (−∞ for a continuous joint).
    pub lower: f64,
    /// Upper position limit in rad (+∞ for a continuous joint).
    pub upper: f64,
    /// Torque limit in N·m.
    pub effort: f64,
    /// Velocity limit in rad/s.
    pub velocity: f64,
    /// Viscous damping in N·m·s/rad (URDF `<dynamics damping>`, 0 if absent).
    pub damping: f64,
    /// Coulomb friction in N·m (URDF `<dynamics friction>`, 0 if absent).
    pub friction: f64,
}

/// One leg: its three joints and its foot.
#[derive(Clone, Debug, PartialEq)]
pub struct LegChain {
    /// "FR", "FL", "RR" or "RL".
    pub name: &'static str,
    /// Indices into [`RobotModel::joints`] of the hip, thigh and calf joints.
    pub joints: [usize; 3],
    /// The body that carries the foot (the calf).
    pub foot_body: usize,
    /// Index of the foot sphere among that body's colliders.
    pub foot_collider: usize,
    /// Centre of the foot sphere in the foot body's frame.
    pub foot_center: Vector3<f64>,
    /// Radius of the foot sphere in metres.
    pub foot_radius: f64,
}

/// A quadruped robot model.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotModel {
    /// The URDF robot name.
    pub name: String,
    /// The file the model was loaded from (`<string>` for text).
    pub source: PathBuf,
    /// Bodies, parents before children; `bodies[0]` is the floating base.
    pub bodies: Vec<Body>,
    /// The twelve actuated joints in canonical order: FR hip, thigh, calf, FL …, RR …, RL ….
    pub joints: Vec<ActuatedJoint>,
    /// The four legs in canonical order FR, FL, RR, RL.
    pub legs: [LegChain; LEG_COUNT],
}

impl RobotModel {
    /// Every URDF link but the base link itself: its name, the body it is merged into, and its pose in
    /// that body's frame (what a recording's `/tf` publishes below the base).
    pub fn links_below_base(&self) -> Vec<(String, usize, Isometry3<f64>)> {
        let mut links = Vec::new();
        for (bi, body) in self.bodies.iter().enumerate() {
            for link in &body.links {
                if !(bi == 0 && link.name == body.name) {
                    links.push((link.name.clone(), bi, link.pose));
                }
            }
        }
        links
    }

    /// Total mass in kg.
    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }

    /// The joint names in canonical order.
    pub fn joint_names(&self) -> Vec<&str> {
        self.joints.iter().map(|j| j.name.as_str()).collect()
    }

    /// Torque limits in canonical joint order.
    pub fn effort_limits(&self) -> [f64; JOINT_COUNT] {
        std::array::from_fn(|i| self.joints[i].effort)
    }

    /// Index of the body named `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }
}
