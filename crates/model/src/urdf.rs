//! URDF loading: visuals stripped, links and joints validated, fixed joints merged, legs identified.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};
use quick_xml::events::Event;

use crate::error::{ModelError, ModelErrorKind as K};
use crate::mesh;
use crate::robot::{
    ActuatedJoint, Body, Collider, JointRole, LegChain, MergedLink, RobotModel, Shape, LEG_COUNT, LEG_NAMES,
};

impl RobotModel {
    /// Loads a quadruped from a URDF file. Mesh files of collisions are resolved next to the file.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<RobotModel, ModelError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| ModelError::new(path, K::Io(e)))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        RobotModel::from_urdf_str(&text, dir, path)
    }

    /// Loads a quadruped from URDF text; `base_dir` resolves relative mesh paths, `source` names the
    /// text in errors.
    pub fn from_urdf_str(text: &str, base_dir: &Path, source: &Path) -> Result<RobotModel, ModelError> {
        load(text, base_dir).map_err(|kind| ModelError::new(source, kind)).map(|mut m| {
            m.source = source.to_path_buf();
            m
        })
    }
}

/// Removes every `<visual>` element (visuals play no part in physics, and the official Go2 file holds
/// several `<material>` tags per visual, which urdf-rs rejects). Checks the text is XML with a
/// `<robot>` root.
fn strip_visuals(text: &str) -> Result<String, K> {
    let mut reader = quick_xml::Reader::from_str(text);
    let mut writer = quick_xml::Writer::new(Vec::with_capacity(text.len()));
    let mut skip_depth = 0usize;
    let mut depth = 0usize;
    let mut saw_root = false;
    loop {
        let event = reader.read_event().map_err(|e| K::Xml(format!("{e} (at byte {})", reader.error_position())))?;
        match &event {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                if depth == 0 {
                    if saw_root {
                        return Err(K::Xml("more than one root element".into()));
                    }
                    saw_root = true;
                    if e.local_name().as_ref() != b"robot" {
                        let name = String::from_utf8_lossy(e.local_name().as_ref()).into_owned();
                        return Err(K::Urdf(format!("the root element is <{name}>, expected <robot>")));
                    }
                }
                let is_start = matches!(event, Event::Start(_));
                if skip_depth > 0 || e.local_name().as_ref() == b"visual" {
                    if is_start {
                        skip_depth += 1;
                        depth += 1;
                    }
                    continue;
                }
                if is_start {
                    depth += 1;
                }
            }
            Event::End(_) => {
                depth = depth.saturating_sub(1);
                if skip_depth > 0 {
                    skip_depth -= 1;
                    continue;
                }
            }
            _ if skip_depth > 0 => continue,
            _ => {}
        }
        writer.write_event(event).map_err(|e| K::Xml(e.to_string()))?;
    }
    if !saw_root {
        return Err(K::Xml("no root element".into()));
    }
    String::from_utf8(writer.into_inner()).map_err(|e| K::Xml(e.to_string()))
}

fn vec3(v: &urdf_rs::Vec3) -> Vector3<f64> {
    Vector3::new(v.0[0], v.0[1], v.0[2])
}

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [r, pi, y] = p.rpy.0;
    Isometry3::from_parts(Translation3::from(vec3(&p.xyz)), UnitQuaternion::from_euler_angles(r, pi, y))
}

fn all_finite(xs: &[f64]) -> bool {
    xs.iter().all(|x| x.is_finite())
}

/// A link's validated inertial: mass, COM and inertia in the link frame.
struct LinkInertial {
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
}

fn link_inertial(link: &urdf_rs::Link) -> Result<LinkInertial, K> {
    let i = &link.inertial;
    let mass = i.mass.value;
    if !(mass.is_finite() && mass >= 0.0) {
        return Err(K::Mass { link: link.name.clone(), mass });
    }
    let t = &i.inertia;
    let values = [t.ixx, t.ixy, t.ixz, t.iyy, t.iyz, t.izz];
    if !all_finite(&values) || !all_finite(&i.origin.xyz.0) || !all_finite(&i.origin.rpy.0) {
        return Err(K::Inertia { link: link.name.clone(), reason: "a value is not finite".into() });
    }
    let local = Matrix3::new(t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz);
    check_inertia(&link.name, mass, &local)?;
    let frame = pose(&i.origin);
    let r = frame.rotation.to_rotation_matrix();
    Ok(LinkInertial { mass, com: frame.translation.vector, inertia: r.matrix() * local * r.matrix().transpose() })
}

/// A massive link needs a positive definite inertia whose principal moments obey the triangle
/// inequality; a massless one may have none (all zeros).
fn check_inertia(link: &str, mass: f64, inertia: &Matrix3<f64>) -> Result<(), K> {
    let eig = inertia.symmetric_eigen().eigenvalues;
    let scale = eig.iter().fold(0.0f64, |a, &e| a.max(e.abs())).max(f64::MIN_POSITIVE);
    let bad = |reason: String| Err(K::Inertia { link: link.to_string(), reason });
    if mass == 0.0 {
        if eig.iter().any(|&e| e < -1e-12 * scale) {
            return bad(format!("principal moments {:.3e}, {:.3e}, {:.3e}", eig[0], eig[1], eig[2]));
        }
        return Ok(());
    }
    if eig.iter().any(|&e| e <= 0.0) {
        return bad(format!("principal moments {:.3e}, {:.3e}, {:.3e} must all be positive", eig[0], eig[1], eig[2]));
    }
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    let tol = 1e-9 * scale;
    if a + b < c - tol || a + c < b - tol || b + c < a - tol {
        return bad(format!("principal moments {a:.3e}, {b:.3e}, {c:.3e} violate the triangle inequality"));
    }
    Ok(())
}

fn collider_shape(link: &str, geometry: &urdf_rs::Geometry, base_dir: &Path) -> Result<Shape, K> {
    let positive = |what: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(K::Geometry { link: link.to_string(), reason: format!("{what} {v} is not a positive number") })
        }
    };
    Ok(match geometry {
        urdf_rs::Geometry::Box { size } => Shape::Box {
            half_extents: Vector3::new(
                positive("box size x", size.0[0])?,
                positive("box size y", size.0[1])?,
                positive("box size z", size.0[2])?,
            ) * 0.5,
        },
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
            radius: positive("cylinder radius", *radius)?,
            half_length: positive("cylinder length", *length)? * 0.5,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
            radius: positive("capsule radius", *radius)?,
            half_length: positive("capsule length", *length)? * 0.5,
        },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius: positive("sphere radius", *radius)? },
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.as_ref().map_or(Vector3::new(1.0, 1.0, 1.0), vec3);
            let points = mesh::convex_hull_points(filename, base_dir, scale)
                .map_err(|reason| K::Mesh { link: link.to_string(), mesh: filename.clone(), reason })?;
            Shape::ConvexHull { points }
        }
    })
}

/// The leg a joint name or a hip position belongs to: a name prefix FR/FL/RR/RL (or the paper's
/// RF/LF/RH/LH) wins; otherwise the hip's side of the base (x > 0 front, y < 0 right).
fn leg_of(first_joint: &str, hip_position: &Vector3<f64>) -> usize {
    let upper = first_joint.to_ascii_uppercase();
    let prefixes = [("FR", 0), ("FL", 1), ("RR", 2), ("RL", 3), ("RF", 0), ("LF", 1), ("RH", 2), ("LH", 3)];
    for (p, leg) in prefixes {
        if upper.starts_with(p) && upper[p.len()..].starts_with(|c: char| !c.is_ascii_alphabetic()) {
            return leg;
        }
    }
    match (hip_position.x > 0.0, hip_position.y < 0.0) {
        (true, true) => 0,
        (true, false) => 1,
        (false, true) => 2,
        (false, false) => 3,
    }
}

fn load(text: &str, base_dir: &Path) -> Result<RobotModel, K> {
    let stripped = strip_visuals(text)?;
    let robot = urdf_rs::read_from_string(&stripped).map_err(|e| K::Urdf(e.to_string()))?;

    // Names: unique links, unique joints, every joint between existing links.
    let mut link_index = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if link_index.insert(l.name.as_str(), i).is_some() {
            return Err(K::Duplicate { element: "link", name: l.name.clone() });
        }
    }
    if robot.links.is_empty() {
        return Err(K::Tree("the robot has no links".into()));
    }
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut joint_names = HashMap::new();
    for (ji, j) in robot.joints.iter().enumerate() {
        if joint_names.insert(j.name.as_str(), ji).is_some() {
            return Err(K::Duplicate { element: "joint", name: j.name.clone() });
        }
        let find = |role: &'static str, link: &str| {
            link_index.get(link).copied().ok_or_else(|| K::MissingLink { joint: j.name.clone(), role, link: link.to_string() })
        };
        find("parent", &j.parent.link)?;
        let child = find("child", &j.child.link)?;
        if let Some(other) = parent_joint[child] {
            return Err(K::Tree(format!(
                "link '{}' is the child of two joints ('{}' and '{}')",
                j.child.link, robot.joints[other].name, j.name
            )));
        }
        parent_joint[child] = Some(ji);
    }
    let roots: Vec<usize> = (0..robot.links.len()).filter(|&i| parent_joint[i].is_none()).collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => return Err(K::Tree("the joints form a cycle: no link is without a parent".into())),
        many => {
            let names: Vec<&str> = many.iter().map(|&i| robot.links[i].name.as_str()).collect();
            return Err(K::Tree(format!("{} links have no parent joint ({}); a robot is one tree", many.len(), names.join(", "))));
        }
    };

    // Movable joints: revolute or continuous, with a usable axis and limits.
    for j in &robot.joints {
        let check = |reason: String| Err(K::Joint { joint: j.name.clone(), reason });
        if !all_finite(&j.origin.xyz.0) || !all_finite(&j.origin.rpy.0) {
            return check("origin is not finite".into());
        }
        match j.joint_type {
            urdf_rs::JointType::Fixed => continue,
            urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {}
            ref other => return check(format!("type {other:?} is not supported (revolute, continuous or fixed)")),
        }
        let axis = vec3(&j.axis.xyz);
        if !all_finite(axis.as_slice()) || axis.norm() < 1e-9 {
            return check(format!("axis {:?} is not a direction", j.axis.xyz.0));
        }
        let l = &j.limit;
        if j.joint_type == urdf_rs::JointType::Revolute {
            if !(l.lower.is_finite() && l.upper.is_finite()) {
                return check("a revolute joint needs finite lower and upper limits".into());
            }
            if l.lower > l.upper {
                return check(format!("limit lower {} is above upper {}", l.lower, l.upper));
            }
        }
        if !(l.effort.is_finite() && l.effort > 0.0) {
            return check(format!("effort limit {} must be a positive torque (N·m)", l.effort));
        }
        if !(l.velocity.is_finite() && l.velocity > 0.0) {
            return check(format!("velocity limit {} must be positive (rad/s)", l.velocity));
        }
        if let Some(d) = &j.dynamics
            && !(d.damping.is_finite() && d.damping >= 0.0 && d.friction.is_finite() && d.friction >= 0.0) {
                return check("dynamics damping and friction must be finite and non-negative".into());
            }
    }

    // Children of each link, for a depth-first walk that puts parents before children.
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for (ji, j) in robot.joints.iter().enumerate() {
        children[link_index[j.parent.link.as_str()]].push(ji);
    }
    // Each link's body and its pose in that body's frame.
    let mut link_body = vec![usize::MAX; robot.links.len()];
    let mut link_pose = vec![Isometry3::identity(); robot.links.len()];
    let mut body_link: Vec<usize> = Vec::new();
    let mut body_parent: Vec<Option<usize>> = Vec::new();
    let mut body_joint: Vec<Option<usize>> = Vec::new(); // URDF joint index
    let mut stack = vec![root];
    link_body[root] = 0;
    body_link.push(root);
    body_parent.push(None);
    body_joint.push(None);
    let mut visited = 0;
    while let Some(link) = stack.pop() {
        visited += 1;
        for &ji in children[link].iter().rev() {
            let j = &robot.joints[ji];
            let child = link_index[j.child.link.as_str()];
            if j.joint_type == urdf_rs::JointType::Fixed {
                link_body[child] = link_body[link];
                link_pose[child] = link_pose[link] * pose(&j.origin);
            } else {
                link_body[child] = body_link.len();
                body_link.push(child);
                body_parent.push(Some(link_body[link]));
                body_joint.push(Some(ji));
            }
            stack.push(child);
        }
    }
    if visited != robot.links.len() {
        return Err(K::Tree("some links are not connected to the root".into()));
    }
    // Bodies were numbered in discovery order, which puts every parent before its children.

    // Mass properties and colliders of every body.
    let n_bodies = body_link.len();
    let mut bodies: Vec<Body> = (0..n_bodies)
        .map(|b| Body {
            name: robot.links[body_link[b]].name.clone(),
            parent: body_parent[b],
            joint: None,
            mass: 0.0,
            com: Vector3::zeros(),
            inertia: Matrix3::zeros(),
            colliders: Vec::new(),
            links: Vec::new(),
        })
        .collect();
    let mut inertials = Vec::with_capacity(robot.links.len());
    for (li, link) in robot.links.iter().enumerate() {
        let inertial = link_inertial(link)?;
        let body = &mut bodies[link_body[li]];
        let p = link_pose[li];
        body.links.push(MergedLink { name: link.name.clone(), pose: p });
        let com = p.transform_point(&inertial.com.into()).coords;
        body.mass += inertial.mass;
        body.com += inertial.mass * com;
        let r = p.rotation.to_rotation_matrix();
        inertials.push((link_body[li], inertial.mass, com, r.matrix() * inertial.inertia * r.matrix().transpose()));
        for c in &link.collision {
            if !all_finite(&c.origin.xyz.0) || !all_finite(&c.origin.rpy.0) {
                return Err(K::Geometry { link: link.name.clone(), reason: "origin is not finite".into() });
            }
            let shape = collider_shape(&link.name, &c.geometry, base_dir)?;
            body.colliders.push(Collider { shape, pose: p * pose(&c.origin), link: link.name.clone(), foot_of: None });
        }
    }
    for b in &mut bodies {
        if b.mass > 0.0 {
            b.com /= b.mass;
        }
    }
    for (b, m, com, inertia) in inertials {
        let d = com - bodies[b].com;
        bodies[b].inertia += inertia + m * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
    }
    for b in &bodies {
        if b.mass <= 0.0 {
            return Err(K::Mass { link: b.name.clone(), mass: b.mass });
        }
    }

    // Legs: the chains of movable joints hanging from the base.
    let mut chains: Vec<Vec<usize>> = Vec::new(); // body indices, hip first
    for b in 1..n_bodies {
        if body_parent[b] == Some(0) {
            let mut chain = vec![b];
            loop {
                let last = *chain.last().unwrap();
                let next: Vec<usize> = (1..n_bodies).filter(|&c| body_parent[c] == Some(last)).collect();
                match next.as_slice() {
                    [] => break,
                    [one] => chain.push(*one),
                    _ => {
                        return Err(K::Legs(format!(
                            "body '{}' has {} moving children; a leg is a single chain",
                            bodies[last].name,
                            next.len()
                        )))
                    }
                }
            }
            chains.push(chain);
        } else if body_parent[b].is_none() {
            unreachable!("only the root has no parent");
        }
    }
    let mut legs: [Option<Vec<usize>>; LEG_COUNT] = Default::default();
    for chain in &chains {
        let first_joint = &robot.joints[body_joint[chain[0]].unwrap()];
        let hip_origin = link_pose[link_index[first_joint.parent.link.as_str()]] * pose(&first_joint.origin);
        let leg = leg_of(&first_joint.name, &hip_origin.translation.vector);
        let names: Vec<&str> = chain.iter().map(|&b| robot.joints[body_joint[b].unwrap()].name.as_str()).collect();
        if chain.len() != 3 {
            return Err(K::Legs(format!(
                "leg {} has {} actuated joints ({}), expected 3 (hip, thigh, calf)",
                LEG_NAMES[leg],
                chain.len(),
                names.join(", ")
            )));
        }
        if legs[leg].is_some() {
            return Err(K::Legs(format!("two chains claim leg {} (the second starts at joint '{}')", LEG_NAMES[leg], names[0])));
        }
        legs[leg] = Some(chain.clone());
    }
    if let Some(missing) = (0..LEG_COUNT).find(|&l| legs[l].is_none()) {
        return Err(K::Legs(format!("no leg {} found ({} jointed chains hang from '{}')", LEG_NAMES[missing], chains.len(), bodies[0].name)));
    }

    // Actuated joints in canonical order, and the leg chains with their feet.
    let mut joints = Vec::with_capacity(12);
    let mut leg_chains = Vec::with_capacity(LEG_COUNT);
    for (leg, slot) in legs.iter().enumerate() {
        let chain = slot.as_ref().expect("every leg was found");
        let mut indices = [0usize; 3];
        for (k, &b) in chain.iter().enumerate() {
            let j = &robot.joints[body_joint[b].unwrap()];
            let parent_link = link_index[j.parent.link.as_str()];
            let (lower, upper) = match j.joint_type {
                urdf_rs::JointType::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
                _ => (j.limit.lower, j.limit.upper),
            };
            let dynamics = j.dynamics.clone().unwrap_or_default();
            indices[k] = joints.len();
            bodies[b].joint = Some(joints.len());
            joints.push(ActuatedJoint {
                name: j.name.clone(),
                leg,
                role: [JointRole::Hip, JointRole::Thigh, JointRole::Calf][k],
                parent: link_body[parent_link],
                child: b,
                origin: link_pose[parent_link] * pose(&j.origin),
                axis: Unit::new_normalize(vec3(&j.axis.xyz)),
                lower,
                upper,
                effort: j.limit.effort,
                velocity: j.limit.velocity,
                damping: dynamics.damping,
                friction: dynamics.friction,
            });
        }
        let foot_body = chain[2];
        let (foot_collider, center, radius) = find_foot(&bodies[foot_body]).ok_or_else(|| {
            K::Legs(format!("leg {}: no sphere collider on '{}' (or a link fixed to it) to serve as the foot", LEG_NAMES[leg], bodies[foot_body].name))
        })?;
        bodies[foot_body].colliders[foot_collider].foot_of = Some(leg);
        leg_chains.push(LegChain { name: LEG_NAMES[leg], joints: indices, foot_body, foot_collider, foot_center: center, foot_radius: radius });
    }
    let legs: [LegChain; LEG_COUNT] = leg_chains.try_into().expect("four legs");
    Ok(RobotModel { name: robot.name.clone(), source: PathBuf::from("<string>"), bodies, joints, legs })
}

/// The foot: a sphere on the calf body, preferring one from a link named like a foot, then the one
/// farthest from the knee.
fn find_foot(body: &Body) -> Option<(usize, Vector3<f64>, f64)> {
    let spheres = body.colliders.iter().enumerate().filter_map(|(i, c)| match c.shape {
        Shape::Sphere { radius } => Some((i, c.pose.translation.vector, radius, c.link.to_ascii_lowercase().contains("foot"))),
        _ => None,
    });
    spheres
        .max_by(|a, b| (a.3, a.1.norm()).partial_cmp(&(b.3, b.1.norm())).unwrap_or(std::cmp::Ordering::Equal))
        .map(|(i, c, r, _)| (i, c, r))
}
