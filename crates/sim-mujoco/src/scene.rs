//! The MJCF scene: Unitree's Go2 (`models/go2/unitree_mujoco/go2.xml`, its physics untouched) with
//! quadgait's terrain as MuJoCo geometry and the timestep.

use std::fmt::Write;

use quadgait_model::Terrain;

use crate::MujocoError;

/// Unitree's MJCF of the Go2, its visual meshes left out (`models/go2/unitree_mujoco/README.md`).
pub const GO2_MJCF: &str = include_str!("../../../models/go2/unitree_mujoco/go2.xml");

/// The feet's friction in [`GO2_MJCF`] (slide, spin, roll), as Unitree sets it.
const FOOT_FRICTION: &str = r#"friction="0.4 0.02 0.01""#;
/// The model's option element, as Unitree sets it.
const OPTION: &str = r#"<option cone="elliptic" impratio="100" />"#;
/// Thickness of the terrain slabs (m): as quadgait's Rapier world.
const SLAB_THICKNESS: f64 = 1.0;

/// The scene's MJCF text: the Go2 on `terrain`, the physics step `dt`, and `friction` (when given) on
/// the feet and the ground alike. Without it the feet's 0.4 decides every contact (their priority 1);
/// a terrain section with a friction of its own decides its contacts (priority 2).
pub fn scene_xml(terrain: &Terrain, dt: f64, friction: Option<f64>) -> Result<String, MujocoError> {
    let mut xml = GO2_MJCF.to_string();
    replace_once(&mut xml, OPTION, &format!(r#"<option cone="elliptic" impratio="100" timestep="{dt:?}" />"#))?;
    if let Some(mu) = friction {
        replace_once(&mut xml, FOOT_FRICTION, &format!(r#"friction="{mu:?} 0.02 0.01""#))?;
    }
    let mut ground = String::new();
    for (i, s) in terrain.segments().iter().enumerate() {
        let (dx, dz) = (s.x1 - s.x0, s.z1() - s.z0);
        let length = dx.hypot(dz);
        if length.is_nan() || length <= 0.0 {
            return Err(MujocoError::Terrain(format!("section from x = {} to {} has no length", s.x0, s.x1)));
        }
        // The slab's top face is the section's surface: its centre half a thickness below the surface's
        // middle, along the surface's normal; rotated about +y by −angle (its x axis up the incline).
        let (sin, cos) = (-s.angle).sin_cos();
        let (cx, cz) = (s.x0 + 0.5 * dx - 0.5 * SLAB_THICKNESS * sin, 0.5 * (s.z0 + s.z1()) - 0.5 * SLAB_THICKNESS * cos);
        let (half_sin, half_cos) = (-0.5 * s.angle).sin_cos();
        let contact = match (s.friction, friction) {
            (Some(mu), _) => format!(r#" priority="2" condim="6" friction="{mu:?} 0.02 0.01""#),
            (None, Some(mu)) => format!(r#" friction="{mu:?} 0.005 0.0001""#),
            (None, None) => String::new(),
        };
        writeln!(
            ground,
            r#"    <geom name="ground{i}" type="box" size="{:?} {:?} {:?}" pos="{cx:?} 0 {cz:?}" quat="{half_cos:?} 0 {half_sin:?} 0"{contact} />"#,
            0.5 * length,
            0.5 * terrain.width(),
            0.5 * SLAB_THICKNESS
        )
        .expect("a String takes every write");
    }
    replace_once(&mut xml, "<worldbody>", &format!("<worldbody>\n{ground}"))?;
    Ok(xml)
}

/// Replaces the one occurrence of `what` in `xml`; an error if the model does not hold it once.
fn replace_once(xml: &mut String, what: &str, with: &str) -> Result<(), MujocoError> {
    match xml.matches(what).count() {
        1 => {
            *xml = xml.replacen(what, with, 1);
            Ok(())
        }
        n => Err(MujocoError::Model(format!("the Go2's MJCF holds `{what}` {n} times, not once"))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn geoms(xml: &str) -> Vec<&str> {
        xml.lines().filter(|l| l.trim_start().starts_with("<geom name=\"ground")).collect()
    }

    #[test]
    fn each_section_is_a_box_and_one_with_its_own_friction_decides_its_contacts() {
        let terrain = Terrain::parse("friction-change:at=3,mu=0.2").unwrap();
        let xml = scene_xml(&terrain, 0.002, None).unwrap();
        let ground = geoms(&xml);
        assert_eq!(ground.len(), terrain.segments().len());
        let own: Vec<_> = ground.iter().filter(|g| g.contains("priority=\"2\"")).collect();
        assert_eq!(own.len(), 1, "{ground:?}");
        assert!(own[0].contains("friction=\"0.2 0.02 0.01\""), "{}", own[0]);
        // Without a friction given the feet's decide the rest: the model's own, untouched.
        assert!(xml.contains(FOOT_FRICTION) && xml.contains("timestep=\"0.002\""));
        // With one, the feet and the other sections take it.
        let given = scene_xml(&terrain, 0.002, Some(0.8)).unwrap();
        assert!(given.contains("friction=\"0.8 0.02 0.01\"") && !given.contains(FOOT_FRICTION));
        assert_eq!(geoms(&given).iter().filter(|g| g.contains("friction=\"0.8 0.005 0.0001\"")).count(), ground.len() - 1);
    }
}
