//! The study's height scanner for the `lookahead` policy: the simulated LiDAR profile of the true
//! terrain ([`TerrainScanner`]), every [`SCAN_PERIOD`], read no further than the course's end (the
//! ground beyond it is not walked). The policy that reads it is the runtime's
//! ([`quadgait_runtime::LookaheadMap`]).

use nalgebra::{UnitQuaternion, Vector3};
use quadgait_harness::{ScanConfig, TerrainScanner};
use quadgait_model::Terrain;
use quadgait_runtime::HeightScan;

use crate::error::ExperimentError;

/// The time between two scans (s): the L1 turns at about 10 Hz.
pub const SCAN_PERIOD: f64 = 0.1;

/// A run's scanner and its last scan.
pub(crate) struct StudyScanner {
    scanner: TerrainScanner,
    scan: HeightScan,
    next: f64,
}

impl StudyScanner {
    /// The scanner of a run with `seed` (the scanner's noise has its own stream).
    pub(crate) fn new(config: ScanConfig, seed: u64) -> Result<StudyScanner, ExperimentError> {
        let scanner = TerrainScanner::new(config, seed).map_err(|e| ExperimentError::config("preview", e))?;
        Ok(StudyScanner { scanner, scan: HeightScan::default(), next: 0.0 })
    }

    /// A new scan at time `t` (s), once per [`SCAN_PERIOD`] (else `None`), for a base at the true pose
    /// `truth` (position, orientation) on `terrain` that places what it sees by its own pose `own`
    /// (the estimator's; `None`: the true one), `goal` m from the end of its path by its own account.
    pub(crate) fn scan(&mut self, terrain: &Terrain, truth: (&Vector3<f64>, &UnitQuaternion<f64>), own: Option<(&Vector3<f64>, &UnitQuaternion<f64>)>, t: f64, goal: f64) -> Option<&HeightScan> {
        if t < self.next - 1e-9 {
            return None;
        }
        self.scanner.scan_seen_from(terrain, truth, own, &mut self.scan);
        self.scan.reach = self.scan.reach.min(goal);
        self.next = t + SCAN_PERIOD;
        Some(&self.scan)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadgait_gait_core::{Ahead, GaitId, GaitSet, InclineMap, MapCell, PreviewMaps, SelectorConfig};
    use quadgait_runtime::{ahead_of_scan, GaitPolicy, LookaheadMap, PreviewConfig};

    const INCLINES: [f64; 5] = [-12.0, -6.0, 0.0, 6.0, 12.0];

    /// A map on the swept inclines (its cells are not asked).
    fn grid() -> InclineMap {
        InclineMap::new(&INCLINES, &[0.5], &[1.0]).unwrap()
    }

    /// The row the selector would hold on ground of `under` deg, with no hysteresis.
    fn row(under: f64) -> usize {
        INCLINES.iter().enumerate().min_by(|a, b| (a.1 - under).abs().total_cmp(&(b.1 - under).abs())).unwrap().0
    }

    fn view(spec: &str, x: f64, under: f64, horizon: f64, noise: f64, seed: u64) -> Ahead {
        let terrain = Terrain::parse(spec).unwrap();
        let mut scanner = TerrainScanner::new(ScanConfig { height_noise: noise, ..ScanConfig::default() }, seed).unwrap();
        let mut scan = HeightScan::default();
        let base = Vector3::new(x, 0.0, terrain.height(x, 0.0) + 0.3);
        scanner.scan_from(&terrain, &base, &UnitQuaternion::identity(), &mut scan);
        ahead_of_scan(&scan, under, &grid(), row(under), horizon, 1.5, 4.5).ahead
    }

    #[test]
    fn a_climb_in_the_horizon_is_a_rise_a_descent_a_drop_and_level_ground_the_same() {
        let level = 0.0;
        assert_eq!(view("flat", 0.0, level, 6.0, 0.0, 1), Ahead::Same);
        // A 12° climb 5 m ahead: beyond a 4 m horizon it is not in view; within 6 m it is a rise.
        assert_eq!(view("sections:5/0,10/12", 0.0, level, 4.0, 0.0, 1), Ahead::Same);
        assert_eq!(view("sections:5/0,10/12", 0.0, level, 6.0, 0.0, 1), Ahead::Rise);
        // A 12° descent 5 m ahead is hidden behind its edge: a drop, as soon as the edge is in the horizon.
        assert_eq!(view("sections:5/0,10/-12", 0.0, level, 5.3, 0.0, 1), Ahead::Drop);
        assert_eq!(view("sections:5/0,10/-12", 0.0, level, 4.8, 0.0, 1), Ahead::Same);
        // A 3° rise is no corner (4.5° is), nor is a 10° climb seen from a 10° climb.
        assert_eq!(view("sections:1/0,20/3", 0.0, level, 6.0, 0.0, 1), Ahead::Same);
        assert_eq!(view("sections:1/0,20/6", 0.0, level, 6.0, 0.0, 1), Ahead::Rise);
        assert_eq!(view("sections:0.5/0,30/10", 5.0, 10.0, 6.0, 0.0, 1), Ahead::Same);
        // 18° after 12°: steeper by 6°, but in the same row of a map swept to 12°.
        assert_eq!(view("sections:0.5/0,4/12,20/18", 0.0, 12.0, 6.0, 0.0, 1), Ahead::Same);
        // A 10° climb walked in the 6° row (the hysteresis held it): seen from there, no corner.
        let terrain = Terrain::parse("sections:0.5/0,30/10").unwrap();
        let mut scan = HeightScan::default();
        TerrainScanner::new(ScanConfig { height_noise: 0.0, ..ScanConfig::default() }, 1).unwrap().scan_from(&terrain, &Vector3::new(5.0, 0.0, terrain.height(5.0, 0.0) + 0.3), &UnitQuaternion::identity(), &mut scan);
        assert_eq!(ahead_of_scan(&scan, 10.0, &grid(), 3, 6.0, 1.5, 4.5).ahead, Ahead::Same);
        // On a 12° climb: more climb is the same row; the crest (onto −12°) is a drop, and level
        // ground after the climb too.
        assert_eq!(view("sections:0.5/0,30/12", 5.0, 12.0, 6.0, 0.0, 1), Ahead::Same);
        assert_eq!(view("sections:0.5/0,8/12,10/-12", 5.0, 12.0, 6.0, 0.0, 1), Ahead::Drop);
        assert_eq!(view("sections:0.5/0,8/12,10/0", 5.0, 12.0, 6.0, 0.0, 1), Ahead::Drop);
        // Down a 12° slope towards level ground: a rise; a short climb and a descent after it: both.
        assert_eq!(view("sections:0.5/0,8/-12,10/0", 5.0, -12.0, 6.0, 0.0, 1), Ahead::Rise);
        assert_eq!(view("sections:2/0,2/12,10/-12", 0.0, level, 6.0, 0.0, 1), Ahead::Unseen);
        // A horizon shorter than a window fits none: only a hidden sample shows.
        assert_eq!(view("sections:0.5/0,3/12", 0.0, level, 1.7, 0.0, 1), Ahead::Same);
        assert_eq!(view("sections:1.6/0,3/-12", 0.0, level, 1.7, 0.0, 1), Ahead::Drop);
    }

    /// The lookahead policy on maps of the swept inclines, every cell the trot.
    fn policy() -> LookaheadMap {
        let mut map = grid();
        for i in INCLINES {
            map.insert(0.5, i, &[MapCell::eligible(GaitId::Trot, GaitSet::EMPTY)]).unwrap();
        }
        let maps = PreviewMaps::new(map.clone(), map.clone(), map.clone(), map).unwrap();
        LookaheadMap::new(maps, 0.5, SelectorConfig::default(), PreviewConfig::default()).unwrap()
    }

    #[test]
    fn the_horizon_is_the_speeds_preview_time_and_ends_at_the_goal() {
        // A 12° climb 4 m ahead, seen at 2 m/s (5 m horizon: the last window, 3.5–5 m, fits 8.8°) but
        // not at 1 m/s (2.5 m) nor with the goal 4 m ahead; the view is kept between two scans.
        let terrain = Terrain::parse("sections:4/0,10/12").unwrap();
        let base = Vector3::new(0.0, 0.0, 0.3);
        let pose = (&base, &UnitQuaternion::identity());
        let look = |speed: f64, goal: f64| {
            let mut scanner = StudyScanner::new(ScanConfig::default(), 1).unwrap();
            let mut p = policy();
            p.see(scanner.scan(&terrain, pose, None, 0.0, goal).unwrap(), speed);
            p.view(0.0, 2).ahead
        };
        assert_eq!([look(2.0, 20.0), look(1.0, 20.0), look(2.0, 4.0)], [Ahead::Rise, Ahead::Same, Ahead::Same]);
        assert_eq!(policy().view(0.0, 2).ahead, Ahead::Unseen, "before the first scan");
        let mut scanner = StudyScanner::new(ScanConfig::default(), 1).unwrap();
        let mut p = policy();
        p.see(scanner.scan(&terrain, pose, None, 0.0, 20.0).unwrap(), 1.0);
        assert_eq!(p.view(0.0, 2).ahead, Ahead::Same);
        assert!(scanner.scan(&terrain, pose, None, 0.05, 20.0).is_none(), "no new scan within the period");
        p.see(scanner.scan(&terrain, pose, None, 0.1, 20.0).unwrap(), 2.0);
        assert_eq!(p.view(0.0, 2).ahead, Ahead::Rise);
        // The corner at 4 m is placed by the middle of the first window that shows it (3.3–4.8 m, half
        // on the climb: 4.05 m), far enough for a change of gait at 2 m/s (1.5 s: 3 m), not at 3 m/s
        // (4.5 m).
        let v = p.view(0.0, 2);
        assert!((v.corner.unwrap() - 4.05).abs() < 1e-9, "{v:?}");
        assert!(!p.too_near(&v, 2.0) && p.too_near(&v, 3.0));
        assert_eq!(p.view(12.0, 4).corner.map(|d| d < 1.1), Some(true), "from +12°, the level ground is a drop from the first window");
        // The same scan seen from 12° ground: the level ground ahead is lower, a drop.
        assert_eq!(p.view(12.0, 4).ahead, Ahead::Drop, "from +12°, level ground ahead is lower");
    }
}
