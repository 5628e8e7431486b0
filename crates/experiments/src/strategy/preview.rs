//! The `lookahead` strategy's view of the ground ahead: a height scan ([`TerrainScanner`]) read as
//! one of the incline map's views ([`Ahead`]).
//!
//! Within the horizon (the distance the speed command covers in [`PreviewConfig::time`], ending at
//! the goal), the scan is cut into windows of [`PreviewConfig::window`] metres, half a window apart,
//! the last ending at the horizon, and each window's incline is the least-squares slope of its visible
//! heights. A corner is a change of incline against the ground under the feet (the state estimator's
//! plane, the incline the map's row comes from) of more than [`PreviewConfig::corner`] onto ground of
//! another map row (the nearest swept incline): a window that climbs more steeply is a rise, one that
//! climbs less or descends more steeply a drop, and a sample hidden from the sensor (the ground falls
//! away behind an edge) a drop too. (18° after 12° is no corner for a map swept to 12°, nor is a 10°
//! climb walked in the 6° row because the row's hysteresis held it there.) A rise and a drop in view
//! at once is [`Ahead::Unseen`] (insure against both); neither is [`Ahead::Same`]. A horizon shorter
//! than a window (near the goal) fits no window: only a hidden sample shows there. The nearest
//! corner's distance ([`View::corner`]) decides whether a change of gait can still be made before it
//! ([`PreviewConfig::lead`]); nearer, the gait walked is kept through the corner.

use nalgebra::{UnitQuaternion, Vector3};
use quadgait_gait_core::{Ahead, InclineMap};
use quadgait_harness::{ScanConfig, TerrainScan, TerrainScanner};
use quadgait_model::Terrain;

use crate::error::ExperimentError;

/// How the `lookahead` strategy looks ahead.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct PreviewConfig {
    /// The horizon in time: the scan is read to the distance the speed command covers in it (s).
    pub time: f64,
    /// The least horizon (m).
    pub min_distance: f64,
    /// The length of a window whose slope is fitted (m).
    pub window: f64,
    /// The least change of incline that is a corner (deg).
    pub corner: f64,
    /// The least time before a corner in which a change of gait is begun (s); nearer, the gait is
    /// walked through it.
    pub lead: f64,
    /// The time between two scans (s).
    pub period: f64,
    /// The scanner.
    pub scan: ScanConfig,
}

impl Default for PreviewConfig {
    /// A 2.5 s horizon, at least 2 m (a window from the first sample at 0.3 m fits): the selector's dwell (1 s) and a transition (0.5 s) before
    /// the corner, and a second in the new gait, as the crossing trials walk their gait before theirs;
    /// 1.5 m windows (a slope's noise of 0.7° from 2 cm of height noise at 0.1 m spacing, a tenth of
    /// the distance between two swept inclines); a corner from 4.5° (what moves the selector's row:
    /// half the 6° step between swept inclines and its 1.5° margin; the difference of two windows'
    /// noise is 1°); no change of gait begun within 1.5 s of a corner (a transition of 0.5 s and a
    /// second walked in the new gait); a scan every 0.1 s (the L1 turns at about 10 Hz).
    fn default() -> Self {
        PreviewConfig { time: 2.5, min_distance: 2.0, window: 1.5, corner: 4.5, lead: 1.5, period: 0.1, scan: ScanConfig::default() }
    }
}

/// The least-squares slope (rad) of the visible samples in `[from, to]` m, if at least five are.
fn window_incline(scan: &TerrainScan, from: f64, to: f64) -> Option<f64> {
    let points: Vec<(f64, f64)> = scan.distances.iter().zip(&scan.heights).filter(|(d, _)| **d >= from - 1e-9 && **d <= to + 1e-9).filter_map(|(d, h)| h.map(|h| (*d, h))).collect();
    if points.len() < 5 {
        return None;
    }
    let n = points.len() as f64;
    let (md, mh) = (points.iter().map(|p| p.0).sum::<f64>() / n, points.iter().map(|p| p.1).sum::<f64>() / n);
    let sdd: f64 = points.iter().map(|p| (p.0 - md).powi(2)).sum();
    let sdh: f64 = points.iter().map(|p| (p.0 - md) * (p.1 - mh)).sum();
    (sdd > 0.0).then(|| (sdh / sdd).atan())
}

/// What a scan shows ahead: the view, and how far ahead the nearest corner is.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// The view of the ground ahead.
    pub ahead: Ahead,
    /// The distance to the nearest corner (m): the middle of the first window that shows one, or the
    /// first hidden sample; `None` with the same ground ahead.
    pub corner: Option<f64>,
}

/// The windows of a scan within a horizon: each window's middle (m) and incline (deg), and the first
/// hidden sample's distance. Fitted once per scan; a view of them for any row is cheap.
#[derive(Clone, Debug, Default)]
struct Windows {
    slopes: Vec<(f64, f64)>,
    hidden: Option<f64>,
}

impl Windows {
    /// Windows of `window` m over `scan` within `horizon` m: the full length, half a window apart, the
    /// last one ending at the horizon (a short window's slope would be noisy); none if the horizon is
    /// shorter than a window.
    fn of(scan: &TerrainScan, horizon: f64, window: f64) -> Windows {
        let first = scan.distances.first().copied().unwrap_or(0.0);
        let hidden = scan.distances.iter().zip(&scan.heights).find(|(d, h)| **d <= horizon + 1e-9 && h.is_none()).map(|(d, _)| *d);
        let mut starts: Vec<f64> = (0..).map(|k| first + 0.5 * window * f64::from(k)).take_while(|s| s + window < horizon - 1e-9).collect();
        if horizon - window >= first - 1e-9 {
            starts.push(horizon - window);
        }
        let slopes = starts.into_iter().filter_map(|from| window_incline(scan, from, from + window).map(|a| (from + 0.5 * window, a.to_degrees()))).collect();
        Windows { slopes, hidden }
    }

    /// The view for a robot on ground inclined by `under` deg walked in row `row` of `map`'s swept
    /// inclines, a corner a change of more than `corner` deg onto another row.
    fn view(&self, under: f64, map: &InclineMap, row: usize, corner: f64) -> View {
        let (mut rise, mut drop, mut near) = (false, self.hidden.is_some(), self.hidden);
        for &(middle, angle) in &self.slopes {
            let other = map.nearest_incline_index(angle);
            let (up, down) = (angle > under + corner && other > row, angle < under - corner && other < row);
            if up || down {
                near = Some(near.map_or(middle, |d: f64| d.min(middle)));
            }
            rise |= up;
            drop |= down;
        }
        let ahead = match (rise, drop) {
            (true, true) => Ahead::Unseen,
            (true, false) => Ahead::Rise,
            (false, true) => Ahead::Drop,
            (false, false) => Ahead::Same,
        };
        View { ahead, corner: near }
    }
}

/// The view of the ground ahead in `scan` for a robot on ground inclined by `under` deg (along the
/// heading) walked in row `row` of `map`'s swept inclines, within `horizon` m, in windows of `window`
/// m, a corner a change of more than `corner` deg onto another row (see the module).
#[allow(clippy::too_many_arguments)]
pub fn ahead_of_scan(scan: &TerrainScan, under: f64, map: &InclineMap, row: usize, horizon: f64, window: f64, corner: f64) -> View {
    Windows::of(scan, horizon, window).view(under, map, row, corner)
}

/// A run's look ahead: the scanner, its last scan and that scan's windows.
pub(crate) struct Lookahead {
    config: PreviewConfig,
    scanner: TerrainScanner,
    scan: TerrainScan,
    windows: Windows,
    next: f64,
}

impl Lookahead {
    /// The look ahead of a run with `seed` (the scanner's noise has its own stream).
    pub(crate) fn new(config: PreviewConfig, seed: u64) -> Result<Lookahead, ExperimentError> {
        let scanner = TerrainScanner::new(config.scan, seed).map_err(|e| ExperimentError::config("preview", e))?;
        Ok(Lookahead { config, scanner, scan: TerrainScan::default(), windows: Windows::default(), next: 0.0 })
    }

    /// Scans at time `t` (s), once per period (else keeps the last scan), for a base at the true pose
    /// `truth` (position, orientation) on `terrain` that places what it sees by its own pose `own`
    /// (the estimator's; `None`: the true one), commanded `speed` m/s, `goal` m from the end of its
    /// path by its own account. The ground beyond the goal is not walked, so the horizon ends there:
    /// within a window of the goal only a hidden sample changes the view.
    pub(crate) fn scan(&mut self, terrain: &Terrain, truth: (&Vector3<f64>, &UnitQuaternion<f64>), own: Option<(&Vector3<f64>, &UnitQuaternion<f64>)>, t: f64, speed: f64, goal: f64) {
        if t >= self.next - 1e-9 {
            self.scanner.scan_seen_from(terrain, truth, own, &mut self.scan);
            let horizon = (self.config.time * speed).max(self.config.min_distance).min(goal).min(self.config.scan.range);
            self.windows = Windows::of(&self.scan, horizon, self.config.window);
            self.next = t + self.config.period;
        }
    }

    /// The view of the last scan for a robot on ground inclined by `under` deg, walked in row `row`
    /// of `map`'s swept inclines.
    pub(crate) fn view(&self, under: f64, map: &InclineMap, row: usize) -> View {
        self.windows.view(under, map, row, self.config.corner)
    }

    /// True if the corner in `view` is nearer than the lead (the distance the robot, walking forward
    /// at `speed` m/s, covers in [`PreviewConfig::lead`]): too near to finish a change of gait and walk
    /// the new gait before it.
    pub(crate) fn too_near(&self, view: &View, speed: f64) -> bool {
        view.corner.is_some_and(|d| d < self.config.lead * speed.max(0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let mut scan = TerrainScan::default();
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
        let mut scan = TerrainScan::default();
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

    #[test]
    fn the_horizon_is_the_speeds_preview_time_and_ends_at_the_goal() {
        // A 12° climb 4 m ahead, seen at 2 m/s (5 m horizon: the last window, 3.5–5 m, fits 8.8°) but
        // not at 1 m/s (2.5 m) nor with the goal 4 m ahead; the view is kept between two scans.
        let terrain = Terrain::parse("sections:4/0,10/12").unwrap();
        let base = Vector3::new(0.0, 0.0, 0.3);
        let look = |speed: f64, goal: f64| {
            let mut l = Lookahead::new(PreviewConfig::default(), 1).unwrap();
            l.scan(&terrain, (&base, &UnitQuaternion::identity()), None, 0.0, speed, goal);
            l.view(0.0, &grid(), 2).ahead
        };
        assert_eq!([look(2.0, 20.0), look(1.0, 20.0), look(2.0, 4.0)], [Ahead::Rise, Ahead::Same, Ahead::Same]);
        let mut l = Lookahead::new(PreviewConfig::default(), 1).unwrap();
        l.scan(&terrain, (&base, &UnitQuaternion::identity()), None, 0.0, 1.0, 20.0);
        assert_eq!(l.view(0.0, &grid(), 2).ahead, Ahead::Same);
        l.scan(&terrain, (&base, &UnitQuaternion::identity()), None, 0.05, 2.0, 20.0);
        assert_eq!(l.view(0.0, &grid(), 2).ahead, Ahead::Same, "no new scan within the period");
        l.scan(&terrain, (&base, &UnitQuaternion::identity()), None, 0.1, 2.0, 20.0);
        assert_eq!(l.view(0.0, &grid(), 2).ahead, Ahead::Rise);
        // The corner at 4 m is placed by the middle of the first window that shows it (3.3–4.8 m, half
        // on the climb: 4.05 m), far enough for a change of gait at 2 m/s (1.5 s: 3 m), not at 3 m/s
        // (4.5 m).
        let v = l.view(0.0, &grid(), 2);
        assert!((v.corner.unwrap() - 4.05).abs() < 1e-9, "{v:?}");
        assert!(!l.too_near(&v, 2.0) && l.too_near(&v, 3.0));
        assert_eq!(l.view(12.0, &grid(), 4).corner.map(|d| d < 1.1), Some(true), "from +12°, the level ground is a drop from the first window");
        // The same scan seen from 12° ground: the level ground ahead is lower, a drop.
        assert_eq!(l.view(12.0, &grid(), 4).ahead, Ahead::Drop, "from +12°, level ground ahead is lower");
    }
}
