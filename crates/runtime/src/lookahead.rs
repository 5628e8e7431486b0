//! The `lookahead` gait policy ([`LookaheadMap`]): quadgait's incline map chosen through the view of
//! the ground ahead that a height scan ([`HeightScan`]) gives (one of the maps' views, [`Ahead`]).
//!
//! Within the horizon (the distance the speed covers in [`PreviewConfig::time`], at most the scan's
//! reach), the scan is cut into windows of [`PreviewConfig::window`] metres, half a window apart, the
//! last ending at the horizon, and each window's incline is the least-squares slope of its visible
//! heights. A corner is a change of incline against the ground under the feet (the state estimator's
//! plane, the incline the map's row comes from) of more than [`PreviewConfig::corner`] onto ground of
//! another map row (the nearest swept incline): a window that climbs more steeply is a rise, one that
//! climbs less or descends more steeply a drop, and a sample hidden from the sensor (the ground falls
//! away behind an edge) a drop too. (18° after 12° is no corner for a map swept to 12°, nor is a 10°
//! climb walked in the 6° row because the row's hysteresis held it there.) A rise and a drop in view
//! at once is [`Ahead::Unseen`] (insure against both); neither is [`Ahead::Same`]. A horizon shorter
//! than a window (near the end of the path) fits no window: only a hidden sample shows there. The
//! nearest corner's distance ([`View::corner`]) decides whether a change of gait can still be made
//! before it ([`PreviewConfig::lead`]); nearer, the gait walked is kept through the corner. Before the
//! first scan, the view is [`Ahead::Unseen`].

use quadgait_gait_core::{Ahead, GaitId, GaitSelector, InclineMap, PreviewMaps, SelectorConfig, SelectorCounts};

use crate::policy::{GaitPolicy, PolicyError, PolicyInput, Switches};
use crate::scan::HeightScan;

/// How the `lookahead` policy reads a scan.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PreviewConfig {
    /// The horizon in time: the scan is read to the distance the speed covers in it (s).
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
}

impl Default for PreviewConfig {
    /// A 2.5 s horizon, at least 2 m (a window from the first sample at 0.3 m fits): the selector's
    /// dwell (1 s) and a transition (0.5 s) before the corner, and a second in the new gait, as the
    /// crossing trials walk their gait before theirs; 1.5 m windows (a slope's noise of 0.7° from 2 cm
    /// of height noise at 0.1 m spacing, a tenth of the distance between two swept inclines); a corner
    /// from 4.5° (what moves the selector's row: half the 6° step between swept inclines and its 1.5°
    /// margin; the difference of two windows' noise is 1°); no change of gait begun within 1.5 s of a
    /// corner (a transition of 0.5 s and a second walked in the new gait).
    fn default() -> Self {
        PreviewConfig { time: 2.5, min_distance: 2.0, window: 1.5, corner: 4.5, lead: 1.5 }
    }
}

impl PreviewConfig {
    /// An error naming the field if a setting is not a finite positive number (`corner` and `lead`
    /// may be zero).
    pub fn validate(&self) -> Result<(), String> {
        for (name, v, zero) in [("time", self.time, false), ("min_distance", self.min_distance, false), ("window", self.window, false), ("corner", self.corner, true), ("lead", self.lead, true)] {
            if !(v.is_finite() && (v > 0.0 || (zero && v == 0.0))) {
                return Err(format!("preview.{name}: {v} is not a finite {} number", if zero { "non-negative" } else { "positive" }));
            }
        }
        Ok(())
    }
}

/// The least-squares slope (rad) of the visible samples in `[from, to]` m, if at least five are.
fn window_incline(scan: &HeightScan, from: f64, to: f64) -> Option<f64> {
    let points = || scan.distances.iter().zip(&scan.heights).filter(move |(d, _)| **d >= from - 1e-9 && **d <= to + 1e-9).filter_map(|(d, h)| h.map(|h| (*d, h)));
    let (n, sd, sh) = points().fold((0usize, 0.0, 0.0), |(n, sd, sh), (d, h)| (n + 1, sd + d, sh + h));
    if n < 5 {
        return None;
    }
    let (md, mh) = (sd / n as f64, sh / n as f64);
    let (sdd, sdh) = points().fold((0.0, 0.0), |(sdd, sdh), (d, h)| (sdd + (d - md).powi(2), sdh + (d - md) * (h - mh)));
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
/// hidden sample's distance. Fitted once per scan (into the same storage); a view of them for any row
/// is cheap.
#[derive(Clone, Debug, Default)]
struct Windows {
    slopes: Vec<(f64, f64)>,
    hidden: Option<f64>,
}

impl Windows {
    /// Windows of `window` m over `scan` within `horizon` m: the full length, half a window apart, the
    /// last one ending at the horizon (a short window's slope would be noisy); none if the horizon is
    /// shorter than a window.
    fn fit(&mut self, scan: &HeightScan, horizon: f64, window: f64) {
        let first = scan.distances.first().copied().unwrap_or(0.0);
        self.hidden = scan.distances.iter().zip(&scan.heights).find(|(d, h)| **d <= horizon + 1e-9 && h.is_none()).map(|(d, _)| *d);
        self.slopes.clear();
        let mut push = |from: f64| {
            if let Some(a) = window_incline(scan, from, from + window) {
                self.slopes.push((from + 0.5 * window, a.to_degrees()));
            }
        };
        for from in (0..).map(|k| first + 0.5 * window * f64::from(k)).take_while(|s| s + window < horizon - 1e-9) {
            push(from);
        }
        if horizon - window >= first - 1e-9 {
            push(horizon - window);
        }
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
pub fn ahead_of_scan(scan: &HeightScan, under: f64, map: &InclineMap, row: usize, horizon: f64, window: f64, corner: f64) -> View {
    let mut w = Windows::default();
    w.fit(scan, horizon, window);
    w.view(under, map, row, corner)
}

/// quadgait's `lookahead c`: the incline maps of the views of the ground ahead, through the gait
/// selector, the view from the last height scan (see the module).
#[derive(Clone, Debug)]
pub struct LookaheadMap {
    maps: PreviewMaps,
    selector: GaitSelector,
    config: PreviewConfig,
    windows: Windows,
    scanned: bool,
    switches: Switches,
}

impl LookaheadMap {
    /// The policy on `maps` for `c`, selecting with `selector`, reading scans by `config`.
    pub fn new(maps: PreviewMaps, c: f64, selector: SelectorConfig, config: PreviewConfig) -> Result<LookaheadMap, String> {
        let selector = GaitSelector::new(selector, c).map_err(|e| format!("selector: {e}"))?;
        maps.blind().row(c, 0.0).map_err(|e| format!("c = {c}: {e}"))?;
        config.validate()?;
        Ok(LookaheadMap { maps, selector, config, windows: Windows::default(), scanned: false, switches: Switches::default() })
    }

    /// The view of the last scan for a robot on ground inclined by `under` deg, walked in row `row` of
    /// the maps' swept inclines; before the first scan, unseen.
    pub fn view(&self, under: f64, row: usize) -> View {
        if self.scanned {
            self.windows.view(under, self.maps.blind(), row, self.config.corner)
        } else {
            View { ahead: Ahead::Unseen, corner: None }
        }
    }

    /// True if the corner in `view` is nearer than the lead (the distance the robot, walking forward
    /// at `speed` m/s, covers in [`PreviewConfig::lead`]): too near to finish a change of gait and walk
    /// the new gait before it.
    pub fn too_near(&self, view: &View, speed: f64) -> bool {
        view.corner.is_some_and(|d| d < self.config.lead * speed.max(0.0))
    }
}

impl GaitPolicy for LookaheadMap {
    fn clone_box(&self) -> Box<dyn GaitPolicy> {
        Box::new(self.clone())
    }

    fn name(&self) -> String {
        format!("lookahead c={}", self.selector.c())
    }

    fn see(&mut self, scan: &HeightScan, speed: f64) {
        let horizon = (self.config.time * speed).max(self.config.min_distance).min(scan.reach);
        self.windows.fit(scan, horizon, self.config.window);
        self.scanned = true;
    }

    fn pick(&mut self, input: &PolicyInput<'_>) -> Result<Option<GaitId>, PolicyError> {
        let deg = input.incline().to_degrees();
        let c = self.selector.c();
        let LookaheadMap { maps, selector, config, windows, scanned, switches } = self;
        let view = |row: usize| if *scanned { windows.view(deg, maps.blind(), row, config.corner) } else { View { ahead: Ahead::Unseen, corner: None } };
        // The view from the row the selector holds decides whether a change can still be made before
        // the corner (the row rarely moves in the update that asks), at the speed the robot walks (it
        // ramps to the command).
        let held = selector.incline_index().unwrap_or_else(|| maps.blind().nearest_incline_index(deg));
        let near = view(held).corner.is_some_and(|d| d < config.lead * input.moving.max(0.0));
        let step = selector.update_previewed(maps, &|row| view(row).ahead, near, input.time, deg, input.speed).map_err(|e| PolicyError { policy: format!("lookahead c={c}"), reason: format!("incline {deg:.1}° at {:.2} m/s: {e}", input.speed) })?;
        Ok(Some(switches.note(step.gait)))
    }

    fn switches(&self) -> u32 {
        self.switches.count
    }

    fn selector_counts(&self) -> Option<SelectorCounts> {
        Some(self.selector.counts())
    }
}
