//! Gait selection from an [`InclineMap`] without chatter (issue 20): hysteresis on the incline and the
//! speed, and a minimum dwell between two gait changes.
//!
//! The map's row changes only when the incline estimate has gone past the midpoint between the current
//! swept incline and its neighbour by `incline_margin`, and its column only when the speed command has
//! gone past the midpoint by `speed_margin`; a new cell's gait is requested only once `min_dwell` has
//! passed since the last change (the first selection is immediate). Noise in the ground estimate or
//! the speed command smaller than the margins changes nothing.
//!
//! **A change of incline keeps the gait while it stays eligible.** When only the row changes (the
//! ground's incline, at the same speed column), the gait wanted stays the one wanted before if it is
//! among the new cell's eligible gaits ([`MapCell::eligible_gaits`](crate::MapCell::eligible_gaits)),
//! and becomes the cell's gait only if it is not. A change of speed column always wants the cell's
//! gait (its lowest J_e). A switch at a corner of the terrain is a risk no sweep trial measured (every
//! trial holds one gait), and the corners are where the strategy's falls were: switching there only to
//! stay eligible trades some J_e on the incline for not changing gait on the corner.
//!
//! **With a preview of the ground ahead** ([`GaitSelector::update_previewed`]) the cell is looked up in
//! the layer of [`PreviewMaps`] for the view ([`Ahead`]); a change of view is a change of row: the gait
//! stays if it is eligible in the new view's cell. A corner that comes into view therefore switches the
//! gait (after the dwell) before the robot reaches it, while the ground under the feet is still uniform,
//! and only if the gait walked is not eligible for that corner.

use crate::gait::GaitId;
use crate::gait_map::MapError;
use crate::incline_map::{InclineMap, Selection};
use crate::preview::{Ahead, PreviewMaps};

/// How a [`GaitSelector`] keeps gaits from chattering.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct SelectorConfig {
    /// How far past the midpoint between two swept inclines the estimate must go to change row (deg).
    pub incline_margin: f64,
    /// How far past the midpoint between two swept speeds the command must go to change column (m/s).
    pub speed_margin: f64,
    /// The least time between two gait changes (s).
    pub min_dwell: f64,
}

impl Default for SelectorConfig {
    /// 1.5°, 0.05 m/s and 1.0 s: the incline margin is the half-width of the two-class classifier's
    /// 3°–5° band rounded up, the speed margin an eighth of the incline sweep's 0.4 m/s speed step; the
    /// dwell is two transitions of T_s = 0.5 s, two to three trot strides.
    fn default() -> Self {
        SelectorConfig { incline_margin: 1.5, speed_margin: 0.05, min_dwell: 1.0 }
    }
}

/// What a [`GaitSelector`] has done so far.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SelectorCounts {
    /// Gait changes after the first selection.
    pub switches: u32,
    /// Changes the dwell held back (counted once per held cell).
    pub held: u32,
    /// Times the selection entered a fallback cell (no gait eligible there), the first included.
    pub fallback_entries: u32,
    /// Times a query went beyond the swept inclines or speeds, the first included.
    pub outside_entries: u32,
    /// Changes of incline row that kept the gait (still eligible) where the new cell's gait differs.
    pub kept: u32,
    /// Changes dropped because a corner in view was too near to finish them before it
    /// ([`GaitSelector::update_previewed`]): the gait is walked through the corner.
    pub late: u32,
}

/// One update's answer.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SelectorStep {
    /// The gait to be in.
    pub gait: GaitId,
    /// True if `gait` differs from the previous update's (false on the first).
    pub changed: bool,
    /// The map cell the hysteresis settled on (its gait may be held back by the dwell).
    pub selection: Selection,
}

/// Picks the gait for a stability weight c from an [`InclineMap`], update by update.
#[derive(Clone, Debug)]
pub struct GaitSelector {
    config: SelectorConfig,
    c: f64,
    state: Option<Held>,
    counts: SelectorCounts,
}

#[derive(Clone, Copy, Debug)]
struct Held {
    incline_index: usize,
    speed_index: usize,
    /// The gait being walked.
    gait: GaitId,
    /// The gait wanted in the current cell (the cell's, or the one kept across a change of incline).
    want: GaitId,
    since: f64,
    selection: Selection,
    held: bool,
    /// The view of the ground ahead the cell was looked up in.
    ahead: Ahead,
}

/// The grid index `current` kept unless `value` has gone past the midpoint toward `nearest` by `margin`.
fn hysteresis(grid: &[f64], current: usize, nearest: usize, value: f64, margin: f64) -> usize {
    let up = nearest > current && value > 0.5 * (grid[current] + grid[current + 1]) + margin;
    let down = nearest < current && value < 0.5 * (grid[current - 1] + grid[current]) - margin;
    if up || down { nearest } else { current }
}

impl GaitSelector {
    /// A selector for stability weight `c`; an error if a margin or the dwell is negative or not finite.
    pub fn new(config: SelectorConfig, c: f64) -> Result<GaitSelector, MapError> {
        for v in [config.incline_margin, config.speed_margin, config.min_dwell] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(MapError::InvalidSelectorSetting(v));
            }
        }
        if !(0.0..=1.0).contains(&c) {
            return Err(MapError::CoefficientOutOfRange(c));
        }
        Ok(GaitSelector { config, c, state: None, counts: SelectorCounts::default() })
    }

    /// The stability weight c.
    pub fn c(&self) -> f64 {
        self.c
    }

    /// What the selector has done so far.
    pub fn counts(&self) -> SelectorCounts {
        self.counts
    }

    /// The index of the swept incline (the map's row) the selector holds; `None` before the first update.
    pub fn incline_index(&self) -> Option<usize> {
        self.state.map(|h| h.incline_index)
    }

    /// The gait for time `t` (s), the incline estimate under the robot (deg, positive uphill) and the
    /// speed command (m/s), from a map with no preview of the ground ahead.
    pub fn update(&mut self, map: &InclineMap, t: f64, incline: f64, speed: f64) -> Result<SelectorStep, MapError> {
        self.step(map, &|_| (map, Ahead::Unseen), false, t, incline, speed)
    }

    /// As [`GaitSelector::update`], with a preview of the ground ahead: `ahead(row)` is the view of it
    /// from the map's incline row `row` (the row the selector settles on this update, so that a view
    /// is always judged against the row it is looked up in); the cell is looked up in that view's
    /// layer of `maps`, and a change of view keeps the gait while it is eligible in the new cell. With
    /// `corner_near` (a corner in view too near to finish a transition and walk the new gait before
    /// it), a change of gait is not begun: it is dropped (counted in [`SelectorCounts::late`]) and the
    /// gait walked is kept through the corner, to be judged by the usual rule at the next change of
    /// cell (a switch on a corner is what no sweep trial measured). Use one `maps` for the whole run.
    pub fn update_previewed(&mut self, maps: &PreviewMaps, ahead: &dyn Fn(usize) -> Ahead, corner_near: bool, t: f64, incline: f64, speed: f64) -> Result<SelectorStep, MapError> {
        self.step(maps.blind(), &|row| {
            let view = ahead(row);
            (maps.layer(view), view)
        }, corner_near, t, incline, speed)
    }

    /// One update on the grid of `grid`, the cell of row `row` looked up in the map `layer(row)` names;
    /// with `corner_near` no change of gait is begun.
    fn step<'m>(&mut self, grid: &InclineMap, layer: &dyn Fn(usize) -> (&'m InclineMap, Ahead), corner_near: bool, t: f64, incline: f64, speed: f64) -> Result<SelectorStep, MapError> {
        let nearest = grid.lookup(self.c, incline, speed)?;
        let Some(mut held) = self.state else {
            let (map, ahead) = layer(nearest.incline_index);
            let query = map.select(self.c, incline, speed, nearest.incline_index, nearest.speed_index)?;
            self.counts.fallback_entries += u32::from(!query.eligible);
            self.counts.outside_entries += u32::from(query.outside);
            let held = Held { incline_index: query.incline_index, speed_index: query.speed_index, gait: query.gait, want: query.gait, since: t, selection: query, held: false, ahead };
            self.state = Some(held);
            return Ok(SelectorStep { gait: query.gait, changed: false, selection: query });
        };
        let ii = hysteresis(grid.inclines(), held.incline_index, nearest.incline_index, incline, self.config.incline_margin);
        let si = hysteresis(grid.speeds(), held.speed_index, nearest.speed_index, speed, self.config.speed_margin);
        let (map, ahead) = layer(ii);
        let selection = map.select(self.c, incline, speed, ii, si)?;
        if (ii, si, ahead) != (held.incline_index, held.speed_index, held.ahead) {
            self.counts.fallback_entries += u32::from(!selection.eligible && held.selection.eligible);
            held.held = false;
            let keep = si == held.speed_index && selection.eligible_gaits.contains(held.want);
            self.counts.kept += u32::from(keep && held.want != selection.gait);
            held.want = if keep { held.want } else { selection.gait };
        }
        self.counts.outside_entries += u32::from(selection.outside && !held.selection.outside);
        held.incline_index = ii;
        held.speed_index = si;
        held.ahead = ahead;
        held.selection = selection;
        let mut changed = false;
        if held.want != held.gait && corner_near {
            held.want = held.gait;
            self.counts.late += 1;
        }
        if held.want != held.gait {
            if t - held.since >= self.config.min_dwell {
                held.gait = held.want;
                held.since = t;
                self.counts.switches += 1;
                changed = true;
            } else if !held.held {
                self.counts.held += 1;
                held.held = true;
            }
        }
        self.state = Some(held);
        Ok(SelectorStep { gait: held.gait, changed, selection })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::GaitSet;
    use crate::incline_map::MapCell;
    use crate::preview::{Ahead, PreviewMaps};
    use GaitId::*;

    /// Inclines −10, 0, 10°; speeds 0.5, 1.5 m/s: walk/trot downhill, trot/trot-run level, trot/trot uphill.
    fn map() -> InclineMap {
        let e = |gait| MapCell::eligible(gait, GaitSet::EMPTY);
        let mut m = InclineMap::new(&[-10.0, 0.0, 10.0], &[0.5], &[0.5, 1.5]).unwrap();
        m.insert(0.5, -10.0, &[e(Walk), e(Trot)]).unwrap();
        m.insert(0.5, 0.0, &[e(Trot), e(TrotRun)]).unwrap();
        m.insert(0.5, 10.0, &[e(Trot), MapCell::fallback(Trot)]).unwrap();
        m
    }

    #[test]
    fn noise_inside_the_margin_never_switches() {
        let (m, mut s) = (map(), GaitSelector::new(SelectorConfig::default(), 0.5).unwrap());
        // Level ground read as −4° … −6.4° (the midpoint is −5°, the margin 1.5°) at 1.39–1.49 m/s for 20 s.
        for i in 0..2000 {
            let noise = if i % 2 == 0 { 1.0 } else { -1.4 };
            let step = s.update(&m, i as f64 * 0.01, -5.0 + noise, 1.45 + 0.04 * noise).unwrap();
            assert_eq!(step.gait, TrotRun, "tick {i}");
        }
        assert_eq!(s.counts(), SelectorCounts::default());
    }

    #[test]
    fn a_real_change_switches_once_after_the_dwell() {
        let (m, mut s) = (map(), GaitSelector::new(SelectorConfig::default(), 0.5).unwrap());
        assert_eq!(s.update(&m, 0.0, 0.0, 1.5).unwrap().gait, TrotRun);
        // Onto the descent at t = 0.5 s: trot is wanted there, but the dwell holds trot-run to t = 1.0 s.
        let held = s.update(&m, 0.5, -8.0, 1.5).unwrap();
        assert_eq!((held.gait, held.selection.gait, held.changed), (TrotRun, Trot, false));
        assert_eq!(s.update(&m, 0.9, -8.0, 1.5).unwrap().gait, TrotRun);
        let switched = s.update(&m, 1.0, -8.0, 1.5).unwrap();
        assert_eq!((switched.gait, switched.changed), (Trot, true));
        // Back toward level: −4° is past the −5° midpoint but not by the margin: still the descent row.
        assert_eq!(s.update(&m, 3.0, -4.0, 1.5).unwrap().selection.incline_index, 0);
        let level = s.update(&m, 3.1, -3.4, 1.5).unwrap();
        assert_eq!((level.selection.incline_index, level.gait, level.changed), (1, TrotRun, true));
        assert_eq!(s.counts(), SelectorCounts { switches: 2, held: 1, fallback_entries: 0, outside_entries: 0, kept: 0, late: 0 });
    }

    #[test]
    fn a_change_of_incline_keeps_a_gait_that_stays_eligible_and_a_change_of_speed_does_not() {
        // As `map()`, but on the descent at 1.5 m/s trot-run is eligible too (trot has the lower J_e).
        let mut m = map();
        m.insert(0.5, -10.0, &[MapCell::eligible(Walk, GaitSet::of(Trot)), MapCell::eligible(Trot, GaitSet::of(TrotRun))]).unwrap();
        let mut s = GaitSelector::new(SelectorConfig::default(), 0.5).unwrap();
        assert_eq!(s.update(&m, 0.0, 0.0, 1.5).unwrap().gait, TrotRun);
        // Onto the descent: trot-run stays (no switch on the corner), though the cell's gait is trot.
        for i in 1..50 {
            let step = s.update(&m, 0.1 * f64::from(i), -9.0, 1.5).unwrap();
            assert_eq!((step.gait, step.selection.gait, step.changed), (TrotRun, Trot, false), "tick {i}");
        }
        // The command drops to 0.5 m/s on the descent: a new column, its gait walk (trot-run is not
        // eligible there, and a speed change takes the cell's gait whatever is eligible).
        let slow = s.update(&m, 5.0, -9.0, 0.5).unwrap();
        assert_eq!((slow.gait, slow.changed), (Walk, true));
        // Back onto level ground at 0.5 m/s: walk is not eligible there (trot is, alone): trot.
        assert_eq!(s.update(&m, 7.0, 0.0, 0.5).unwrap().gait, Trot);
        // Up onto the 10° climb at 0.5 m/s: trot is eligible there, the cell's gait too: nothing kept.
        assert_eq!(s.update(&m, 9.0, 9.0, 0.5).unwrap().gait, Trot);
        assert_eq!(s.counts(), SelectorCounts { switches: 2, held: 0, fallback_entries: 0, outside_entries: 0, kept: 1, late: 0 });
        // A gait kept across a change of incline is dropped for a fallback cell: up at 1.5 m/s the
        // cell holds no eligible gait, and the fallback (trot) is wanted.
        let mut s = GaitSelector::new(SelectorConfig { min_dwell: 0.0, ..SelectorConfig::default() }, 0.5).unwrap();
        s.update(&m, 0.0, 0.0, 1.5).unwrap();
        assert_eq!(s.update(&m, 1.0, 9.0, 1.5).unwrap().gait, Trot);
    }

    #[test]
    fn a_corner_in_view_switches_before_the_corner_and_only_when_the_gait_is_not_eligible_for_it() {
        // Level ground at 1.5 m/s: with nothing ahead trot-run is cheapest and eligible (trot too);
        // with a rise in view only trot is (trot-run fell onto the climb); a drop in view keeps both;
        // the blind map insures against either corner: trot.
        let layer = |level: MapCell| {
            let mut m = map();
            m.insert(0.5, 0.0, &[MapCell::eligible(Trot, GaitSet::EMPTY), level]).unwrap();
            m
        };
        let both = MapCell::eligible(TrotRun, GaitSet::of(Trot));
        let maps = PreviewMaps::new(layer(MapCell::eligible(Trot, GaitSet::EMPTY)), layer(both), layer(MapCell::eligible(Trot, GaitSet::EMPTY)), layer(both)).unwrap();
        let mut s = GaitSelector::new(SelectorConfig::default(), 0.5).unwrap();
        assert_eq!(s.update_previewed(&maps, &|_| Ahead::Same, false, 0.0, 0.0, 1.5).unwrap().gait, TrotRun);
        // A drop comes into view: trot-run is eligible for it, nothing changes.
        assert_eq!(s.update_previewed(&maps, &|_| Ahead::Drop, false, 2.0, 0.0, 1.5).unwrap().gait, TrotRun);
        // Then a rise: trot-run is not eligible for it, trot is wanted and taken at once (dwell passed).
        let rise = s.update_previewed(&maps, &|_| Ahead::Rise, false, 3.0, 0.0, 1.5).unwrap();
        assert_eq!((rise.gait, rise.changed, rise.selection.gait), (Trot, true, Trot));
        // The rise passes out of view on level ground: trot is eligible there too and is kept.
        let same = s.update_previewed(&maps, &|_| Ahead::Same, false, 4.5, 0.0, 1.5).unwrap();
        assert_eq!((same.gait, same.changed, same.selection.gait), (Trot, false, TrotRun));
        assert_eq!(s.counts(), SelectorCounts { switches: 1, held: 0, fallback_entries: 0, outside_entries: 0, kept: 1, late: 0 });
        // A change of view within the dwell is held back like any other change.
        let mut s = GaitSelector::new(SelectorConfig::default(), 0.5).unwrap();
        s.update_previewed(&maps, &|_| Ahead::Same, false, 0.0, 0.0, 1.5).unwrap();
        assert_eq!(s.update_previewed(&maps, &|_| Ahead::Rise, false, 0.5, 0.0, 1.5).unwrap().gait, TrotRun);
        assert_eq!(s.update_previewed(&maps, &|_| Ahead::Rise, false, 1.0, 0.0, 1.5).unwrap().gait, Trot);
        // A rise seen too late to switch before it: the change is dropped and trot-run walked through
        // the corner; once the rise is behind (the same ground ahead), trot-run is the cell's gait.
        let mut s = GaitSelector::new(SelectorConfig::default(), 0.5).unwrap();
        s.update_previewed(&maps, &|_| Ahead::Same, false, 0.0, 0.0, 1.5).unwrap();
        for i in 0..5 {
            let late = s.update_previewed(&maps, &|_| Ahead::Rise, true, 2.0 + 0.1 * f64::from(i), 0.0, 1.5).unwrap();
            assert_eq!((late.gait, late.changed, late.selection.gait), (TrotRun, false, Trot));
        }
        assert_eq!(s.update_previewed(&maps, &|_| Ahead::Rise, false, 3.0, 0.0, 1.5).unwrap().gait, TrotRun, "dropped, not deferred");
        assert_eq!(s.counts().late, 1);
        assert_eq!(s.update_previewed(&maps, &|_| Ahead::Same, false, 4.0, 0.0, 1.5).unwrap().gait, TrotRun);
        // The view is asked of the row the selector settles on in this update: onto the climb (6.6°,
        // past the 5° midpoint by more than the margin), the climb's row.
        let asked = core::cell::Cell::new(usize::MAX);
        let mut s = GaitSelector::new(SelectorConfig::default(), 0.5).unwrap();
        s.update_previewed(&maps, &|row| { asked.set(row); Ahead::Same }, false, 0.0, 0.0, 1.5).unwrap();
        assert_eq!(asked.get(), 1);
        s.update_previewed(&maps, &|row| { asked.set(row); Ahead::Same }, false, 2.0, 6.4, 1.5).unwrap();
        assert_eq!(asked.get(), 1, "within the margin: still level");
        s.update_previewed(&maps, &|row| { asked.set(row); Ahead::Same }, false, 2.1, 6.6, 1.5).unwrap();
        assert_eq!((asked.get(), s.incline_index()), (2, Some(2)));
        // `update` is the blind layer's view.
        let mut blind = GaitSelector::new(SelectorConfig::default(), 0.5).unwrap();
        assert_eq!(blind.update(maps.blind(), 0.0, 0.0, 1.5).unwrap().gait, Trot);
    }

    #[test]
    fn fallbacks_and_outside_queries_are_counted_on_entry() {
        let (m, mut s) = (map(), GaitSelector::new(SelectorConfig { min_dwell: 0.0, ..SelectorConfig::default() }, 0.5).unwrap());
        s.update(&m, 0.0, 10.0, 0.5).unwrap();
        for i in 1..10 {
            // Uphill at 1.5 m/s: the fallback cell, entered once; 12° is beyond the swept inclines.
            let step = s.update(&m, f64::from(i), 12.0, 1.5).unwrap();
            assert!(!step.selection.eligible && step.selection.outside);
        }
        assert_eq!(s.counts(), SelectorCounts { switches: 0, held: 0, fallback_entries: 1, outside_entries: 1, kept: 0, late: 0 });
        assert!(GaitSelector::new(SelectorConfig { min_dwell: -1.0, ..SelectorConfig::default() }, 0.5).is_err());
    }
}
