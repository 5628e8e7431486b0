//! A height profile of the ground ahead, as the Go2's LiDAR would give it.
//!
//! The Go2 carries a Unitree 4D LiDAR L1 under its head (the URDF's `radar` link, 0.289 m ahead of the
//! base origin and 0.047 m below it). The L1 measures 21 600 points/s over a 360° × 90° field of view
//! with a 0.05 m blind zone (Unitree, *4D LiDAR L1 user manual*, 2023); Unitree states its ranging
//! accuracy as ±2 cm. A [`TerrainScanner`] samples the ground along the robot's heading every
//! `spacing` from `start` to `range` ahead of the base, as an elevation map fused from those points
//! would hold it: each visible sample's height with Gaussian noise of `height_noise` (the stated ±2 cm
//! taken as one standard deviation, no fusion credited), and `None` where the ground is hidden from the
//! sensor behind an edge (the line from the sensor to the sample passes under the terrain). A descent
//! beyond a convex corner is hidden at the Go2's height (the sensor is about 0.25 m above the ground);
//! it shows as a gap.
//!
//! The rays start from the true pose; [`TerrainScanner::scan_seen_from`] places their hits by the
//! robot's own (estimated) pose, as an elevation map built on the robot's odometry would. What it
//! leaves out: the robot's own legs never block a ray, and the terrain is sampled on the line of the
//! heading only.

use nalgebra::{UnitQuaternion, Vector3};
use quadgait_model::{RobotState, Terrain};
use quadgait_runtime::HeightScan;

use crate::rng::SeededRng;

/// Where and how finely a [`TerrainScanner`] samples the ground ahead.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct ScanConfig {
    /// The sensor in the base frame (m): the Go2's `radar` link.
    pub mount: [f64; 3],
    /// The first sample's horizontal distance ahead of the base origin (m).
    pub start: f64,
    /// The distance between two samples (m).
    pub spacing: f64,
    /// The last sample's distance ahead (m).
    pub range: f64,
    /// The standard deviation of a sample's height (m).
    pub height_noise: f64,
}

impl Default for ScanConfig {
    /// The `radar` link of the Go2's URDF; samples every 0.1 m from 0.3 m (just ahead of the front feet)
    /// to 8 m (2.5 s at 2.7 m/s, well inside the L1's range); 0.02 m of height noise.
    fn default() -> Self {
        ScanConfig { mount: [0.28945, 0.0, -0.046825], start: 0.3, spacing: 0.1, range: 8.0, height_noise: 0.02 }
    }
}

impl ScanConfig {
    /// Checks the settings; the error names the field and why.
    pub fn validate(&self) -> Result<(), String> {
        if !self.mount.iter().all(|v| v.is_finite()) {
            return Err(format!("scan.mount: {:?} is not finite", self.mount));
        }
        for (field, v) in [("scan.start", self.start), ("scan.height_noise", self.height_noise)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("{field}: {v} is not a finite, non-negative number"));
            }
        }
        if !(self.spacing.is_finite() && self.spacing > 0.0) {
            return Err(format!("scan.spacing: {} m is not positive", self.spacing));
        }
        if !(self.range.is_finite() && self.range >= self.start) || (self.range - self.start) / self.spacing > 10_000.0 {
            return Err(format!("scan.range: {} m must be at least scan.start ({} m) and within 10 000 samples", self.range, self.start));
        }
        Ok(())
    }

    /// The samples' distances ahead of the base (m).
    pub fn distances(&self) -> impl Iterator<Item = f64> + '_ {
        let n = ((self.range - self.start) / self.spacing + 1e-9).floor() as usize;
        (0..=n).map(move |i| self.start + i as f64 * self.spacing)
    }
}

/// Scans the ground ahead of a robot (see the module).
#[derive(Clone, Debug)]
pub struct TerrainScanner {
    config: ScanConfig,
    rng: SeededRng,
}

impl TerrainScanner {
    /// A scanner with its own noise stream for `seed`; an error naming the field if `config` is bad.
    pub fn new(config: ScanConfig, seed: u64) -> Result<TerrainScanner, String> {
        config.validate()?;
        Ok(TerrainScanner { config, rng: SeededRng::new(seed ^ 0x7e55_a11e_5ca7) })
    }

    /// The settings.
    pub fn config(&self) -> &ScanConfig {
        &self.config
    }

    /// The ground ahead of the robot in `state` on `terrain`, into `scan` (its vectors reused).
    pub fn scan(&mut self, terrain: &Terrain, state: &RobotState, scan: &mut HeightScan) {
        self.scan_from(terrain, &state.base_position, &state.base_orientation, scan);
    }

    /// The ground ahead of a base at `position` with `orientation` on `terrain`, into `scan`.
    pub fn scan_from(&mut self, terrain: &Terrain, position: &Vector3<f64>, orientation: &UnitQuaternion<f64>, scan: &mut HeightScan) {
        self.scan_seen_from(terrain, (position, orientation), None, scan);
    }

    /// The ground ahead of a base whose true pose is `truth` (where the rays start and which way they
    /// point), as the robot places it from its own pose `own` (the estimator's position and attitude):
    /// each ray's hit, measured in the sensor's frame, is put into the world from the sensor's pose
    /// that `own` gives. An attitude error so tilts the profile (a pitch error δ adds δ to every slope
    /// seen), a height error shifts it; the distances along the heading are the rays', the sensor's
    /// own. `None`: the robot knows its true pose (the heights are the terrain's).
    pub fn scan_seen_from(&mut self, terrain: &Terrain, truth: (&Vector3<f64>, &UnitQuaternion<f64>), own: Option<(&Vector3<f64>, &UnitQuaternion<f64>)>, scan: &mut HeightScan) {
        let (position, orientation) = truth;
        let mount = Vector3::from(self.config.mount);
        let sensor = position + orientation * mount;
        // The map from a point in the world to where the robot places it: through the sensor's frame.
        let placed = own.map(|(p, q)| (p + q * mount, q * orientation.inverse()));
        let yaw = orientation.euler_angles().2;
        let (dir_x, dir_y) = (yaw.cos(), yaw.sin());
        let (x0, y0) = (position.x, position.y);
        scan.distances.clear();
        scan.heights.clear();
        scan.reach = self.config.range;
        for d in self.config.distances() {
            let (x, y) = (x0 + d * dir_x, y0 + d * dir_y);
            let ground = terrain.height(x, y);
            let hit = Vector3::new(x, y, ground);
            let visible = line_of_sight(terrain, &sensor, &hit, 0.5 * self.config.spacing);
            let seen = match &placed {
                None => ground,
                Some((own_sensor, rotation)) => (own_sensor + rotation * (hit - sensor)).z,
            };
            scan.distances.push(d);
            scan.heights.push(visible.then(|| seen + self.config.height_noise * self.rng.normal()));
        }
    }
}

/// True if the segment from `from` to the ground point `to` nowhere passes under the terrain, checked
/// at every step of about `step` along its horizontal run, the end excluded.
fn line_of_sight(terrain: &Terrain, from: &Vector3<f64>, to: &Vector3<f64>, step: f64) -> bool {
    let run = ((to.x - from.x).powi(2) + (to.y - from.y).powi(2)).sqrt();
    let n = (run / step).ceil().max(1.0) as usize;
    (1..n).all(|i| {
        let p = from + (to - from) * (i as f64 / n as f64);
        p.z > terrain.height(p.x, p.y) - 1e-9
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn standing(x: f64, z: f64, pitch: f64) -> RobotState {
        RobotState { time: 0.0, base_position: Vector3::new(x, 0.0, z), base_orientation: UnitQuaternion::from_euler_angles(0.0, pitch, 0.0), base_linear_velocity: Vector3::zeros(), base_angular_velocity: Vector3::zeros(), q: [0.0; 12], qd: [0.0; 12] }
    }

    fn exact() -> ScanConfig {
        ScanConfig { height_noise: 0.0, ..ScanConfig::default() }
    }

    fn scan(spec: &str, state: &RobotState, config: ScanConfig) -> HeightScan {
        let terrain = Terrain::parse(spec).unwrap();
        let mut out = HeightScan::default();
        TerrainScanner::new(config, 1).unwrap().scan(&terrain, state, &mut out);
        out
    }

    #[test]
    fn a_climb_ahead_is_seen_and_a_descent_beyond_an_edge_is_hidden() {
        // Level ground, a 12° climb from x = 3 m: every sample visible, heights tan(12°)·(x − 3) past it.
        let up = scan("sections:3/0,10/12", &standing(0.0, 0.3, 0.0), exact());
        assert_eq!(up.distances.len(), 78);
        assert!(up.heights.iter().all(Option::is_some));
        let at = |s: &HeightScan, d: f64| s.heights[s.distances.iter().position(|&x| (x - d).abs() < 1e-9).unwrap()];
        assert!((at(&up, 5.0).unwrap() - 2.0 * 12f64.to_radians().tan()).abs() < 1e-12);
        assert_eq!(at(&up, 2.0), Some(0.0));
        // A 12° descent from x = 3 m, seen from 0.25 m up: the ground beyond the edge is out of sight,
        // every sample to the edge visible. (Geometry: a ray over the edge from height h at distance D
        // meets the descent only if h/D > tan 12°, and h/D here is under 0.1.)
        let down = scan("sections:3/0,10/-12", &standing(0.0, 0.3, 0.0), exact());
        let first_hidden = down.heights.iter().position(Option::is_none).unwrap();
        assert!((down.distances[first_hidden] - 3.1).abs() < 1e-9, "hidden from {} m", down.distances[first_hidden]);
        assert!(down.heights[..first_hidden].iter().all(|h| *h == Some(0.0)));
        // Close to the edge (the sensor 0.2 m before it) the descent shows: h/D = 0.25/0.2 > tan 12°.
        let near = scan("sections:3/0,10/-12", &standing(2.5, 0.3, 0.0), exact());
        assert!(at(&near, 0.8).is_some(), "0.3 m past the edge, seen from 0.2 m before it");
        // The sensor's place follows the body: pitched nose-up by 0.2 rad, it rises by 0.289·sin(0.2).
        let pitched = scan("sections:3/0,10/-12", &standing(0.0, 0.3, -0.2), exact());
        assert!(pitched.heights.iter().filter(|h| h.is_some()).count() >= down.heights.iter().filter(|h| h.is_some()).count());
    }

    #[test]
    fn the_height_noise_has_its_standard_deviation_and_a_seed_repeats_it() {
        let config = ScanConfig { range: 60.0, ..ScanConfig::default() };
        let a = scan("flat", &standing(0.0, 0.3, 0.0), config);
        let hs: Vec<f64> = a.heights.iter().flatten().copied().collect();
        assert_eq!(hs.len(), 598, "level ground is visible to 60 m");
        let sd = (hs.iter().map(|h| h * h).sum::<f64>() / hs.len() as f64).sqrt();
        assert!((sd - 0.02).abs() < 0.002, "sd {sd}");
        assert_eq!(a, scan("flat", &standing(0.0, 0.3, 0.0), config));
        assert!(TerrainScanner::new(ScanConfig { spacing: 0.0, ..ScanConfig::default() }, 1).unwrap_err().contains("scan.spacing"));
        assert!(TerrainScanner::new(ScanConfig { range: 0.1, ..ScanConfig::default() }, 1).unwrap_err().contains("scan.range"));
    }

    #[test]
    fn a_scan_placed_by_an_estimated_pose_carries_its_errors() {
        let terrain = Terrain::parse("sections:3/0,10/12").unwrap();
        let truth = standing(0.0, 0.3, 0.0);
        let seen = |own: &RobotState| {
            let mut out = HeightScan::default();
            TerrainScanner::new(exact(), 1).unwrap().scan_seen_from(&terrain, (&truth.base_position, &truth.base_orientation), Some((&own.base_position, &own.base_orientation)), &mut out);
            out
        };
        let slope = |s: &HeightScan, from: f64, to: f64| {
            let at = |d: f64| s.heights[s.distances.iter().position(|&x| (x - d).abs() < 1e-9).unwrap()].unwrap();
            ((at(to) - at(from)) / (to - from)).atan().to_degrees()
        };
        // The true pose as its own: the terrain's heights, as the plain scan (to rounding: the hits go
        // through the sensor's frame and back).
        let mut plain = HeightScan::default();
        TerrainScanner::new(exact(), 1).unwrap().scan(&terrain, &truth, &mut plain);
        let same = seen(&truth);
        assert_eq!(same.distances, plain.distances);
        for (a, b) in same.heights.iter().zip(&plain.heights) {
            assert!((a.unwrap() - b.unwrap()).abs() < 1e-12);
        }
        // An estimate 0.05 m too high and 0.4 m ahead: every height 0.05 m up, the slopes unchanged.
        let shifted = seen(&standing(0.4, 0.35, 0.0));
        for (a, b) in shifted.heights.iter().zip(&plain.heights) {
            assert!((a.unwrap() - b.unwrap() - 0.05).abs() < 1e-12);
        }
        // An estimated pitch 2° nose-down of the truth: the level ground seen falling by 2°, the 12°
        // climb at atan(tan 12° cos 2° − sin 2°) = 10.07° over the rays' distances.
        let tilted = seen(&standing(0.0, 0.3, 2f64.to_radians()));
        assert!((slope(&tilted, 0.5, 2.5) + 2.0).abs() < 0.01, "{}", slope(&tilted, 0.5, 2.5));
        let expected = (12f64.to_radians().tan() * 2f64.to_radians().cos() - 2f64.to_radians().sin()).atan().to_degrees();
        assert!((slope(&tilted, 4.0, 7.0) - expected).abs() < 1e-9, "{} against {expected}", slope(&tilted, 4.0, 7.0));
    }
}
