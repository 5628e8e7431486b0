//! Terrains: a ground profile z(x) made of straight sections (constant across y), with height, normal
//! and slope queries. The simulator builds its static colliders from the same sections, so the
//! controller, the metrics and the physics agree on the ground.
//!
//! Named terrains ([`TerrainSpec`], parsed by `str::parse` and printed back by `Display`), with their documented defaults (lengths in metres, angles in degrees):
//!
//! | spec | profile |
//! |---|---|
//! | `flat` | level ground |
//! | `slope:DEG` | a uniform incline of DEG (uphill along +x; negative is downhill), through x = 0 |
//! | `flat-slope[:flat=8,length=8,deg=12]` | level to x = flat, then the incline for `length`, then level |
//! | `continuous-slope[:flat=2,length=4]` | level, then 8°, 12° and 18° inclines of `length` each, then level |
//! | `up-down[:flat=2,up=5,down=5,deg=12]` | level, up `deg` for `up`, down `deg` for `down`, then level |
//! | `friction-change[:at=3,mu=0.4]` | level; the simulator's μ up to x = at, then μ = mu (slippery ground) |
//! | `sections:LEN/DEG[/MU],…` | from x = 0, sections of LEN m at DEG° (friction MU, else the simulator's), then level |
//!
//! Every terrain runs from x = −10 m to x = 200 m and is 20 m wide (y ∈ [−10, 10]); a robot starts at
//! x = 0. The *course* of a terrain ends where its last incline ends ([`Terrain::course_end`]).

use std::fmt;

use crate::ground::Ground;
use crate::terrain_spec::{TerrainError, TerrainSpec};

/// Where every terrain starts along x (m).
const X_MIN: f64 = -10.0;
/// Where every terrain ends along x (m).
const X_MAX: f64 = 200.0;
/// Terrain width across y (m).
const WIDTH: f64 = 20.0;

/// One straight section of the ground profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TerrainSegment {
    /// Start along x (m).
    pub x0: f64,
    /// End along x (m).
    pub x1: f64,
    /// Height at `x0` (m).
    pub z0: f64,
    /// Inclination in rad: positive rises along +x.
    pub angle: f64,
    /// Friction coefficient μ of this section, overriding the simulator's; `None`: the simulator's μ.
    pub friction: Option<f64>,
}

impl TerrainSegment {
    /// Height at the section's end (m).
    pub fn z1(&self) -> f64 {
        self.z0 + (self.x1 - self.x0) * self.angle.tan()
    }
}

/// Level ground up to x = `flat`, then the sections `(length, angle)` in order, then level ground; the
/// course ends where the last section does.
fn profile(flat: f64, sections: &[(f64, f64)]) -> (Vec<TerrainSegment>, Option<f64>) {
    let mut segments = vec![TerrainSegment { x0: X_MIN, x1: flat, z0: 0.0, angle: 0.0, friction: None }];
    let (mut x, mut z) = (flat, 0.0);
    for &(length, angle) in sections {
        let s = TerrainSegment { x0: x, x1: x + length, z0: z, angle, friction: None };
        z = s.z1();
        x = s.x1;
        segments.push(s);
    }
    segments.push(TerrainSegment { x0: x, x1: X_MAX, z0: z, angle: 0.0, friction: None });
    (segments, Some(x))
}

/// A ground profile z(x), constant across y.
#[derive(Clone, Debug, PartialEq)]
pub struct Terrain {
    spec: TerrainSpec,
    segments: Vec<TerrainSegment>,
    course_end: Option<f64>,
}

impl fmt::Display for Terrain {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.spec.fmt(f)
    }
}

impl Terrain {
    /// Builds a terrain from its spec string (see the module docs): [`TerrainSpec`]'s parser, then
    /// [`Terrain::new`].
    pub fn parse(spec: &str) -> Result<Terrain, TerrainError> {
        Ok(Terrain::new(&spec.parse::<TerrainSpec>()?))
    }

    /// The terrain of a spec.
    pub fn new(spec: &TerrainSpec) -> Terrain {
        let (segments, course_end) = match *spec {
            TerrainSpec::Flat => (vec![TerrainSegment { x0: X_MIN, x1: X_MAX, z0: 0.0, angle: 0.0, friction: None }], None),
            TerrainSpec::Slope { deg } => {
                let angle = deg.to_radians();
                (vec![TerrainSegment { x0: X_MIN, x1: X_MAX, z0: X_MIN * angle.tan(), angle, friction: None }], None)
            }
            TerrainSpec::FlatSlope { flat, length, deg } => profile(flat, &[(length, deg.to_radians())]),
            TerrainSpec::ContinuousSlope { flat, length } => profile(flat, &[(length, 8f64.to_radians()), (length, 12f64.to_radians()), (length, 18f64.to_radians())]),
            TerrainSpec::UpDown { flat, up, down, deg } => {
                let a = deg.to_radians();
                profile(flat, &[(up, a), (down, -a)])
            }
            TerrainSpec::FrictionChange { at, mu } => (
                vec![
                    TerrainSegment { x0: X_MIN, x1: at, z0: 0.0, angle: 0.0, friction: None },
                    TerrainSegment { x0: at, x1: X_MAX, z0: 0.0, angle: 0.0, friction: Some(mu) },
                ],
                None,
            ),
            TerrainSpec::Sections(sections) => {
                let mut segments = vec![TerrainSegment { x0: X_MIN, x1: 0.0, z0: 0.0, angle: 0.0, friction: None }];
                let (mut x, mut z) = (0.0, 0.0);
                for s in sections.as_slice() {
                    let segment = TerrainSegment { x0: x, x1: x + s.length, z0: z, angle: s.deg.to_radians(), friction: s.mu };
                    (x, z) = (segment.x1, segment.z1());
                    segments.push(segment);
                }
                segments.push(TerrainSegment { x0: x, x1: X_MAX, z0: z, angle: 0.0, friction: None });
                (segments, Some(x))
            }
        };
        Terrain { spec: *spec, segments, course_end }
    }

    /// Level ground at z = 0.
    pub fn flat() -> Terrain {
        Terrain::new(&TerrainSpec::Flat)
    }

    /// The spec this terrain was built from.
    pub fn spec(&self) -> &TerrainSpec {
        &self.spec
    }


    /// The straight sections, in order along x.
    pub fn segments(&self) -> &[TerrainSegment] {
        &self.segments
    }

    /// Width across y (m), centred on y = 0.
    pub fn width(&self) -> f64 {
        WIDTH
    }

    /// Where the course ends along x (the end of the last incline), for terrains that are courses.
    pub fn course_end(&self) -> Option<f64> {
        self.course_end
    }

    /// The section under x (the first or last section beyond the ends).
    pub fn segment_at(&self, x: f64) -> &TerrainSegment {
        let i = self.segments.partition_point(|s| s.x1 <= x).min(self.segments.len() - 1);
        &self.segments[i]
    }

    /// Ground height at (x, y), m.
    pub fn height(&self, x: f64, _y: f64) -> f64 {
        let s = self.segment_at(x);
        s.z0 + (x - s.x0) * s.angle.tan()
    }

    /// Inclination of the ground along +x at (x, y), rad (positive uphill).
    pub fn slope_angle(&self, x: f64, _y: f64) -> f64 {
        self.segment_at(x).angle
    }



    /// Lowest ground height anywhere (m).
    pub fn min_height(&self) -> f64 {
        self.segments.iter().map(|s| s.z0.min(s.z1())).fold(f64::INFINITY, f64::min)
    }
}

impl Terrain {
    /// The steepest incline anywhere on the terrain (rad, absolute).
    pub fn steepest_incline(&self) -> f64 {
        self.segments.iter().map(|s| s.angle.abs()).fold(0.0, f64::max)
    }
}

/// The true profile, as the ground a controller may be given (a simulation's ground truth); its
/// `normal` and `ground_pitch` are the trait's, from the incline.
impl Ground for Terrain {
    fn height(&self, x: f64, y: f64) -> f64 {
        Terrain::height(self, x, y)
    }

    fn incline(&self, x: f64, y: f64) -> f64 {
        self.slope_angle(x, y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn named_terrains_and_their_geometry() {
        let f = Terrain::parse("flat").unwrap();
        assert_eq!(f.height(3.0, 1.0), 0.0);
        assert_eq!(f.normal(3.0, 0.0), Vector3::new(0.0, 0.0, 1.0));
        let s = Terrain::parse("slope:12").unwrap();
        let t = 12f64.to_radians();
        assert!((s.height(1.0, 0.0) - t.tan()).abs() < 1e-12);
        assert!((s.ground_pitch(5.0, 0.0) + t).abs() < 1e-12, "uphill along +x pitches the nose up (negative)");
        let fs = Terrain::parse("flat-slope").unwrap();
        assert_eq!(fs.height(7.9, 0.0), 0.0, "8 m of level ground first");
        assert!((fs.height(12.0, 0.0) - 4.0 * t.tan()).abs() < 1e-12);
        assert!((fs.height(50.0, 0.0) - 8.0 * t.tan()).abs() < 1e-12, "level on top");
        assert_eq!(fs.course_end(), Some(16.0));
        let cs = Terrain::parse("continuous-slope").unwrap();
        assert_eq!(cs.segments().len(), 5);
        assert!((cs.slope_angle(11.0, 0.0) - 18f64.to_radians()).abs() < 1e-12);
        let ud = Terrain::parse("up-down:deg=10,up=3,down=3").unwrap();
        assert!((ud.height(5.0, 0.0) - 3.0 * 10f64.to_radians().tan()).abs() < 1e-12, "the ridge");
        assert!(ud.slope_angle(6.0, 0.0) < 0.0);
        assert!(ud.height(8.0, 0.0).abs() < 1e-12, "back down");
        assert_eq!(ud.course_end(), Some(8.0));
    }

    #[test]
    fn heights_are_continuous_at_every_kink() {
        for spec in ["flat-slope", "continuous-slope", "up-down", "sections:2/5,3/-8,1/20"] {
            let t = Terrain::parse(spec).unwrap();
            for w in t.segments().windows(2) {
                assert!((w[0].z1() - w[1].z0).abs() < 1e-12, "{spec}");
                assert_eq!(w[0].x1, w[1].x0);
            }
        }
    }

    #[test]
    fn sections_run_from_the_start_with_their_inclines_and_friction() {
        // 4 m level, 6 m up 10°, 5 m down 10° on μ = 0.4: the course ends at 15 m, back at the height
        // of 1 m of climb.
        let t = Terrain::parse("sections:4/0,6/10,5/-10/0.4").unwrap();
        assert_eq!(t.course_end(), Some(15.0));
        assert_eq!(t.height(-1.0, 0.0), 0.0);
        let top = 6.0 * 10f64.to_radians().tan();
        assert!((t.height(10.0, 0.0) - top).abs() < 1e-12);
        assert!((t.height(15.0, 0.0) - top / 6.0).abs() < 1e-12);
        assert!((t.height(40.0, 0.0) - top / 6.0).abs() < 1e-12, "level after the course");
        assert_eq!((t.segment_at(12.0).friction, t.segment_at(5.0).friction, t.segment_at(20.0).friction), (Some(0.4), None, None));
        assert!((t.slope_angle(12.0, 0.0) + 10f64.to_radians()).abs() < 1e-12);
        assert_eq!(t.to_string(), "sections:4/0,6/10,5/-10/0.4");
    }

    #[test]
    fn bad_specs_are_errors_naming_the_part() {
        assert_eq!(Terrain::parse("mud"), Err(TerrainError::Unknown("mud".into())));
        assert!(Terrain::parse("slope").unwrap_err().to_string().contains("slope:DEG"));
        assert!(Terrain::parse("slope:abc").unwrap_err().to_string().contains("'abc'"));
        assert!(Terrain::parse("slope:60").unwrap_err().to_string().contains("60"));
        assert!(Terrain::parse("flat-slope:lenght=3").unwrap_err().to_string().contains("unknown parameter 'lenght'"));
        assert!(Terrain::parse("up-down:up=-1").unwrap_err().to_string().contains("up = -1"));
        assert!(Terrain::parse("flat:1").is_err());
    }
}
