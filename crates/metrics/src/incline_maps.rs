//! From a sweep over inclines to an [`InclineMap`] (issue 20), choosing only among eligible gaits.
//!
//! **Eligibility.** A gait is eligible in a cell (incline, speed) if every one of its repetitions there
//! stayed up and tracked the commanded speed: a mean speed within 10 % or 0.1 m/s of the command,
//! whichever is larger ([`tracks_speed`], the acceptance matrix's rule), and if it also crossed, in
//! every repetition, from the incline onto the next at that speed (a *crossing* trial from one incline
//! onto another counts for the cell it starts from: the gait walked there is the one that meets the
//! corner, and a [`GaitSelector`](quadgait_gait_core::GaitSelector) keeps it past the corner while it
//! is eligible; level ground onto each incline, so that a level cell answers for whatever incline comes
//! next, and the crest of a ridge, +12° onto −12°, for the climb). Uniform inclines alone hide the corners where the courses' falls happen (trot-run at
//! 2.6 m/s into the 12° slope). The map picks, for each c, the eligible gait of lowest mean
//! J_e = c·STB + (1 − c)·CoT over the uniform trials (ties to the lower gait id), and lists every eligible
//! gait of the cell ([`MapCell::eligible_gaits`]: the gaits a selector may keep on a change of incline).
//!
//! **Between two swept speeds.** The map has a column at each swept speed and one at the midpoint of
//! each neighbouring pair. A nearest-speed lookup sends a query to a swept column only within a quarter
//! of the speed step of it, the range its own trials cover (the crossing trials lie 0.1 m/s either side
//! of a swept speed 0.4 m/s apart); a query between those ranges goes to the midpoint, where a gait is
//! eligible only if it is eligible at both neighbours (its J_e their mean). No trial ran there, so the
//! map claims no more than both sides support: trot-run passed level onto −12° at 1.8–2.0 m/s and fell
//! at 2.2, and a course run at 2.08 m/s in trot-run fell where trot passed.
//!
//! **The ground ahead in view** ([`build_incline_map_ahead`]). A robot that previews the ground ahead
//! needs a cell to insure only against the corner it sees: with the same incline ahead, the uniform
//! trials alone decide; with a rise (a drop) in view, the crossings from the cell's incline onto a
//! higher (lower) one; a kind of corner the sweep has no crossing of from that incline counts every
//! crossing from it, as the blind map does. The blind map is the view [`Ahead::Unseen`].
//!
//! **Fallback.** A cell where no gait is eligible gets the gait with the fewest trials, uniform and
//! crossing, that fell or missed the speed, ties to the lowest mean J_e; the cell is marked not eligible in the map and listed in
//! [`InclineMapBuild::fallbacks`], so that the strategy can count and log every use of it.

use quadgait_gait_core::{Ahead, GaitId, GaitSet, InclineMap, MapCell, PreviewMaps};
use serde::Serialize;

use crate::indices::combined_index;
use crate::map_building::MapBuildError;

/// True if a trial's `achieved` mean speed tracked the `commanded` speed (m/s): within 10 % or 0.1 m/s,
/// whichever is larger.
pub fn tracks_speed(commanded: f64, achieved: f64) -> bool {
    (achieved - commanded).abs() <= 0.1f64.max(0.1 * commanded)
}

/// One trial of an incline sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct InclineTrial {
    /// The incline of the trial's ground along the heading (deg, positive uphill).
    pub incline: f64,
    /// Gait.
    pub gait: GaitId,
    /// Commanded forward speed (m/s).
    pub speed: f64,
    /// Mean forward speed over the window (m/s).
    pub mean_speed: f64,
    /// CoT (capped if it fell).
    pub cot: f64,
    /// STB (capped if it fell).
    pub stb: f64,
    /// True if the trial fell.
    pub failed: bool,
    /// A crossing trial from ground of this incline (deg; 0 for level ground) onto `incline` inside its
    /// window. It counts toward the eligibility of the cell at the incline it comes from, of the nearest
    /// swept speed (so that trials a little off the grid speeds cover the speeds between them), not
    /// toward its means. `None` for a uniform trial.
    pub crossing: Option<f64>,
}

/// The trials of one (incline, gait, speed) cell, summarised.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InclineCell {
    /// Incline (deg).
    pub incline: f64,
    /// Gait.
    pub gait: GaitId,
    /// Commanded speed (m/s).
    pub speed: f64,
    /// Mean CoT (failures at the cap).
    pub cot: f64,
    /// Mean STB (failures at the cap).
    pub stb: f64,
    /// Trials.
    pub trials: usize,
    /// Trials that fell.
    pub failures: usize,
    /// Trials that stayed up but missed the speed.
    pub untracked: usize,
    /// Crossing trials counted here (from this incline onto another).
    pub crossings: usize,
    /// Of those, the ones that fell or missed the speed.
    pub crossing_failures: usize,
}

impl InclineCell {
    /// Every repetition, uniform and crossing, stayed up and tracked the speed.
    pub fn eligible(&self) -> bool {
        self.failures == 0 && self.untracked == 0 && self.crossing_failures == 0
    }

    /// Uniform repetitions that stayed up and tracked the speed.
    pub fn good(&self) -> usize {
        self.trials - self.failures - self.untracked
    }

    /// Trials, uniform and crossing, that fell or missed the speed.
    pub fn bad(&self) -> usize {
        self.failures + self.untracked + self.crossing_failures
    }
}

/// A cell of the map where no gait was eligible, and what it fell back to.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Fallback {
    /// Incline (deg).
    pub incline: f64,
    /// Commanded speed (m/s).
    pub speed: f64,
    /// The stability weight.
    pub c: f64,
    /// The fallback gait.
    pub gait: GaitId,
    /// Its uniform repetitions that stayed up and tracked, of its repetitions.
    pub good: usize,
    /// Its uniform repetitions.
    pub trials: usize,
    /// Its crossing trials counted for the cell (from its incline onto another).
    pub crossings: usize,
    /// Its trials, uniform and crossing, that fell or missed the speed: what ranked it first, and
    /// why a fallback whose uniform repetitions were all good is one.
    pub bad: usize,
}

/// An incline map with what it was built from.
#[derive(Clone, Debug)]
pub struct InclineMapBuild {
    /// The map.
    pub map: InclineMap,
    /// The cells, ordered by incline, gait and speed.
    pub cells: Vec<InclineCell>,
    /// Every (incline, speed, c) where no gait was eligible.
    pub fallbacks: Vec<Fallback>,
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-6
}

/// The cells of `trials`, ordered by incline, gait and speed (crossing trials counted on the cells of
/// the incline they start from that uniform trials made; [`build_incline_map`] refuses one without them).
pub fn incline_cells(trials: &[InclineTrial]) -> Vec<InclineCell> {
    incline_cells_ahead(trials, Ahead::Unseen)
}

/// Whether a crossing from `from` onto `onto` counts for a cell at `from` when the ground `ahead` is
/// in view: every crossing if unseen, none if the ground ahead is the same, else the crossings of the
/// kind in view (onto a higher incline for a rise, a lower for a drop), or every crossing from `from`
/// if the sweep has none of that kind from there (a corner not swept is insured against as if unseen).
fn counts_ahead(trials: &[InclineTrial], ahead: Ahead, from: f64, onto: f64) -> bool {
    let rising = |o: f64, f: f64| o > f + 1e-6;
    let falling = |o: f64, f: f64| o < f - 1e-6;
    let kind: fn(f64, f64) -> bool = match ahead {
        Ahead::Unseen => return true,
        Ahead::Same => return false,
        Ahead::Rise => rising,
        Ahead::Drop => falling,
    };
    let swept = trials.iter().any(|t| t.crossing.is_some_and(|f| same(f, from) && kind(t.incline, f)));
    !swept || kind(onto, from)
}

/// The swept speed (of `speeds`) whose cells a crossing trial at `speed` counts for: the nearest
/// (`None` without swept speeds).
pub fn crossing_column(speeds: &[f64], speed: f64) -> Option<f64> {
    speeds.iter().copied().min_by(|a, b| (a - speed).abs().total_cmp(&(b - speed).abs()))
}

/// As [`incline_cells`], with only the crossings that count for the view `ahead` ([`build_incline_map_ahead`]).
pub fn incline_cells_ahead(trials: &[InclineTrial], ahead: Ahead) -> Vec<InclineCell> {
    let mut cells: Vec<InclineCell> = Vec::new();
    for t in trials.iter().filter(|t| t.crossing.is_none()) {
        let untracked = usize::from(!t.failed && !tracks_speed(t.speed, t.mean_speed));
        match cells.iter_mut().find(|c| same(c.incline, t.incline) && c.gait == t.gait && same(c.speed, t.speed)) {
            Some(c) => {
                c.cot += t.cot;
                c.stb += t.stb;
                c.trials += 1;
                c.failures += usize::from(t.failed);
                c.untracked += untracked;
            }
            None => cells.push(InclineCell { incline: t.incline, gait: t.gait, speed: t.speed, cot: t.cot, stb: t.stb, trials: 1, failures: usize::from(t.failed), untracked, crossings: 0, crossing_failures: 0 }),
        }
    }
    let speeds = grid(cells.iter().map(|c| c.speed));
    for t in trials.iter() {
        let Some(from) = t.crossing else { continue };
        if !counts_ahead(trials, ahead, from, t.incline) {
            continue;
        }
        let bad = usize::from(t.failed || !tracks_speed(t.speed, t.mean_speed));
        let Some(speed) = crossing_column(&speeds, t.speed) else { continue };
        for c in cells.iter_mut().filter(|c| same(c.incline, from) && c.gait == t.gait && same(c.speed, speed)) {
            c.crossings += 1;
            c.crossing_failures += bad;
        }
    }
    for c in &mut cells {
        c.cot /= c.trials as f64;
        c.stb /= c.trials as f64;
    }
    cells.sort_by(|a, b| a.incline.total_cmp(&b.incline).then(a.gait.cmp(&b.gait)).then(a.speed.total_cmp(&b.speed)));
    cells
}

fn grid(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| same(*a, *b));
    v
}

/// The incline map of `trials` for each c of `coefficients` (see the module's eligibility and fallback
/// rules). Every gait must have trials at every swept incline and speed.
pub fn build_incline_map(trials: &[InclineTrial], coefficients: &[f64]) -> Result<InclineMapBuild, MapBuildError> {
    build_incline_map_ahead(trials, coefficients, Ahead::Unseen)
}

/// The incline map of `trials` for a robot that sees the ground `ahead`: as [`build_incline_map`]
/// (the map of [`Ahead::Unseen`]), with only the crossing trials of the corner in view counting for
/// eligibility (none for [`Ahead::Same`]; for a rise, those onto a higher incline from the cell's, for
/// a drop those onto a lower one, and all from the cell's incline if the sweep has none of the kind).
pub fn build_incline_map_ahead(trials: &[InclineTrial], coefficients: &[f64], ahead: Ahead) -> Result<InclineMapBuild, MapBuildError> {
    if trials.is_empty() {
        return Err(MapBuildError::Empty);
    }
    for t in trials.iter() {
        let Some(from) = t.crossing else { continue };
        for incline in [t.incline, from] {
            if !trials.iter().any(|u| u.crossing.is_none() && same(u.incline, incline) && u.gait == t.gait) {
                return Err(MapBuildError::MissingInclineCell { incline, gait: t.gait, speed: t.speed });
            }
        }
    }
    let cells = incline_cells_ahead(trials, ahead);
    let inclines = grid(cells.iter().map(|c| c.incline));
    let speeds = grid(cells.iter().map(|c| c.speed));
    let mut gaits: Vec<GaitId> = cells.iter().map(|c| c.gait).collect();
    gaits.sort();
    gaits.dedup();
    let map_speeds = with_midpoints(&speeds);
    let mut map = InclineMap::new(&inclines, coefficients, &map_speeds)?;
    let mut fallbacks = Vec::new();
    for &incline in &inclines {
        // The cells of each speed, every gait present.
        let mut columns: Vec<Vec<&InclineCell>> = Vec::with_capacity(speeds.len());
        for &speed in &speeds {
            let mut column = Vec::with_capacity(gaits.len());
            for &gait in &gaits {
                let cell = cells.iter().find(|x| same(x.incline, incline) && x.gait == gait && same(x.speed, speed)).ok_or(MapBuildError::MissingInclineCell { incline, gait, speed })?;
                column.push(cell);
            }
            columns.push(column);
        }
        for &c in coefficients {
            let evidence = |x: &InclineCell| Evidence { gait: x.gait, eligible: x.eligible(), j: combined_index(c, x.stb, x.cot), bad: x.bad(), good: x.good(), trials: x.trials, crossings: x.crossings };
            let mut row = Vec::with_capacity(map_speeds.len());
            for (k, column) in columns.iter().enumerate() {
                if k > 0 {
                    // Between two swept speeds: both neighbours' evidence, gait by gait; with no gait
                    // eligible at both, the fallback is one eligible at either (if any is).
                    let between: Vec<Evidence> = columns[k - 1].iter().zip(column).map(|(a, b)| evidence(a).and(&evidence(b))).collect();
                    let either: GaitSet = columns[k - 1].iter().chain(column).filter(|x| x.eligible()).map(|x| x.gait).collect();
                    row.push(choose(&between, either, incline, midpoint(speeds[k - 1], speeds[k]), c, &mut fallbacks));
                }
                let here: Vec<Evidence> = column.iter().map(|x| evidence(x)).collect();
                row.push(choose(&here, GaitSet::EMPTY, incline, speeds[k], c, &mut fallbacks));
            }
            map.insert(c, incline, &row)?;
        }
    }
    Ok(InclineMapBuild { map, cells, fallbacks })
}

/// The incline maps of a robot that previews the ground ahead: one per [`Ahead`] view, on one grid.
#[derive(Clone, Debug)]
pub struct PreviewBuild {
    /// The maps.
    pub maps: PreviewMaps,
    /// Per view, the cells where no gait was eligible.
    pub fallbacks: Vec<(Ahead, Vec<Fallback>)>,
}

/// The maps of [`build_incline_map_ahead`] for every view of the ground ahead.
pub fn build_preview_maps(trials: &[InclineTrial], coefficients: &[f64]) -> Result<PreviewBuild, MapBuildError> {
    let mut builds = Vec::with_capacity(Ahead::ALL.len());
    for ahead in Ahead::ALL {
        builds.push((ahead, build_incline_map_ahead(trials, coefficients, ahead)?));
    }
    let fallbacks = builds.iter().map(|(a, b)| (*a, b.fallbacks.clone())).collect();
    let mut layers = builds.into_iter().map(|(_, b)| b.map);
    let mut next = || layers.next().expect("four views");
    let maps = PreviewMaps::new(next(), next(), next(), next())?;
    Ok(PreviewBuild { maps, fallbacks })
}

/// The swept `speeds` with the midpoint of each neighbouring pair between them.
fn with_midpoints(speeds: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(2 * speeds.len());
    for (k, &v) in speeds.iter().enumerate() {
        if k > 0 {
            out.push(midpoint(speeds[k - 1], v));
        }
        out.push(v);
    }
    out
}

/// The speed midway between `a` and `b` to a micrometre per second, so that the map's file says 2.1
/// where the sum's rounding gives 2.0999999999999996.
fn midpoint(a: f64, b: f64) -> f64 {
    (0.5 * (a + b) * 1e6).round() / 1e6
}

/// What a map column knows of one gait: from one swept speed's cell, or two ([`Evidence::and`]).
#[derive(Clone, Copy)]
struct Evidence {
    gait: GaitId,
    eligible: bool,
    /// Mean J_e.
    j: f64,
    bad: usize,
    good: usize,
    trials: usize,
    crossings: usize,
}

impl Evidence {
    /// The evidence of two swept speeds together: eligible only if eligible at both, J_e their mean.
    fn and(self, other: &Evidence) -> Evidence {
        Evidence { gait: self.gait, eligible: self.eligible && other.eligible, j: 0.5 * (self.j + other.j), bad: self.bad + other.bad, good: self.good + other.good, trials: self.trials + other.trials, crossings: self.crossings + other.crossings }
    }
}

/// The map cell of one column's `column` (every gait, in id order): the eligible gait of lowest J_e
/// (ties to the lower id), or the fallback (fewest bad trials, then lowest J_e) among the gaits of
/// `candidates` (every gait if none is), recorded in `fallbacks`.
fn choose(column: &[Evidence], candidates: GaitSet, incline: f64, speed: f64, c: f64, fallbacks: &mut Vec<Fallback>) -> MapCell {
    let best = column.iter().filter(|x| x.eligible).fold(None::<&Evidence>, |b, x| if b.is_none_or(|b| x.j < b.j) { Some(x) } else { b });
    match best {
        Some(x) => MapCell::eligible(x.gait, column.iter().filter(|x| x.eligible).map(|x| x.gait).collect()),
        None => {
            let pool: Vec<&Evidence> = column.iter().filter(|x| candidates.is_empty() || candidates.contains(x.gait)).collect();
            let x = pool.iter().fold(pool[0], |b, x| if x.bad < b.bad || (x.bad == b.bad && x.j < b.j) { x } else { b });
            fallbacks.push(Fallback { incline, speed, c, gait: x.gait, good: x.good, trials: x.trials, crossings: x.crossings, bad: x.bad });
            MapCell::fallback(x.gait)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use GaitId::*;

    fn trial(incline: f64, gait: GaitId, speed: f64, cot: f64, stb: f64) -> InclineTrial {
        InclineTrial { incline, gait, speed, mean_speed: speed, cot, stb, failed: false, crossing: None }
    }

    #[test]
    fn the_speed_rule_is_ten_percent_or_a_tenth() {
        assert!(tracks_speed(0.5, 0.6) && !tracks_speed(0.5, 0.61), "0.1 m/s below 1 m/s");
        assert!(tracks_speed(2.0, 1.8) && !tracks_speed(2.0, 1.79), "10 % above 1 m/s");
    }

    #[test]
    fn only_gaits_that_tracked_and_stayed_up_in_every_repetition_are_chosen() {
        // At 12° and 1.5 m/s: run has the lowest J_e but once reached only 1.2 m/s; trot-run fell once
        // of two; trot is slowest and costliest, yet the only eligible gait: it is chosen.
        let mut trials = vec![
            trial(12.0, Run, 1.5, 0.2, 0.2),
            InclineTrial { mean_speed: 1.2, ..trial(12.0, Run, 1.5, 0.2, 0.2) },
            trial(12.0, TrotRun, 1.5, 0.3, 0.3),
            InclineTrial { failed: true, ..trial(12.0, TrotRun, 1.5, 1.25, 1.36) },
            trial(12.0, Trot, 1.5, 0.6, 0.5),
            trial(12.0, Trot, 1.5, 0.6, 0.5),
        ];
        // Level ground: run wins (0.2 against trot's 0.6 at any c).
        for g in [Run, TrotRun, Trot] {
            trials.push(trial(0.0, g, 1.5, if g == Run { 0.2 } else { 0.6 }, 0.3));
        }
        let build = build_incline_map(&trials, &[0.5]).unwrap();
        assert_eq!(build.map.lookup(0.5, 12.0, 1.5).unwrap().gait, Trot);
        assert_eq!(build.map.lookup(0.5, 12.0, 1.5).unwrap().eligible_gaits, GaitSet::of(Trot));
        assert_eq!(build.map.lookup(0.5, 0.0, 1.5).unwrap().gait, Run);
        assert_eq!(build.map.lookup(0.5, 0.0, 1.5).unwrap().eligible_gaits.iter().collect::<Vec<_>>(), [Trot, Run, TrotRun]);
        assert!(build.fallbacks.is_empty());
        let run = build.cells.iter().find(|c| c.incline == 12.0 && c.gait == Run).unwrap();
        assert_eq!((run.trials, run.failures, run.untracked, run.eligible()), (2, 0, 1, false));
    }

    #[test]
    fn a_cell_with_no_eligible_gait_falls_back_to_the_most_reliable_and_says_so() {
        // At −15° and 2.5 m/s every gait fails a repetition: bound stays up in 2 of 3, trot in 1 of 3.
        let bad = |gait, failed: bool| InclineTrial { failed, ..trial(-15.0, gait, 2.5, if failed { 1.25 } else { 0.3 }, if failed { 1.36 } else { 0.4 }) };
        let trials = vec![bad(Trot, false), bad(Trot, true), bad(Trot, true), bad(Bound, false), bad(Bound, false), bad(Bound, true)];
        let build = build_incline_map(&trials, &[0.1, 0.9]).unwrap();
        let s = build.map.lookup(0.9, -15.0, 2.5).unwrap();
        assert_eq!((s.gait, s.eligible, s.eligible_gaits), (Bound, false, GaitSet::EMPTY));
        assert_eq!(build.fallbacks.len(), 2, "one per c");
        assert_eq!(build.fallbacks[0], Fallback { incline: -15.0, speed: 2.5, c: 0.1, gait: Bound, good: 2, trials: 3, crossings: 0, bad: 1 });
        // A climb where every uniform repetition was good and every gait fell crossing its crest:
        // bound (one fall of two crossings) against trot (two of two); the record says so.
        let crest = |gait, failed: bool| InclineTrial { failed, crossing: Some(12.0), ..trial(-12.0, gait, 2.5, 0.5, 0.4) };
        let mut trials = Vec::new();
        for incline in [-12.0, 12.0] {
            for gait in [Trot, Bound] {
                trials.extend((0..3).map(|_| trial(incline, gait, 2.5, if gait == Trot { 0.3 } else { 0.6 }, 0.3)));
            }
        }
        trials.extend([crest(Trot, true), crest(Trot, true), crest(Bound, true), crest(Bound, false)]);
        let build = build_incline_map(&trials, &[0.5]).unwrap();
        assert_eq!(build.fallbacks, [Fallback { incline: 12.0, speed: 2.5, c: 0.5, gait: Bound, good: 3, trials: 3, crossings: 2, bad: 1 }]);
    }

    #[test]
    fn a_gait_that_falls_on_a_corner_is_ineligible_where_the_corner_starts() {
        // At 2.7 m/s trot-run is cheaper than trot on level ground and on ±12° and never fell on any,
        // but fell once of two crossing from level onto 12°: trot is chosen on level ground, where the
        // corner is met; on ±12° (walked after the corner, or started on) trot-run stays.
        let mut trials = Vec::new();
        for incline in [-12.0, 0.0, 12.0] {
            trials.push(trial(incline, Trot, 2.7, 0.6, 0.3));
            trials.push(trial(incline, TrotRun, 2.7, 0.4, 0.3));
        }
        let crossing = |failed| InclineTrial { failed, crossing: Some(0.0), ..trial(12.0, TrotRun, 2.7, 1.25, 1.36) };
        trials.extend([crossing(false), crossing(true), InclineTrial { crossing: Some(0.0), ..trial(12.0, Trot, 2.7, 0.6, 0.3) }]);
        let build = build_incline_map(&trials, &[0.5]).unwrap();
        let gait = |incline| build.map.lookup(0.5, incline, 2.7).unwrap().gait;
        assert_eq!((gait(-12.0), gait(0.0), gait(12.0)), (TrotRun, Trot, TrotRun));
        let level = build.cells.iter().find(|c| c.incline == 0.0 && c.gait == TrotRun).unwrap();
        assert_eq!((level.trials, level.crossings, level.crossing_failures, level.eligible()), (1, 2, 1, false));
        assert!((level.cot - 0.4).abs() < 1e-12, "crossings do not enter the means");
        // A crest, 12° onto −12°, where trot-run falls: it counts for the climb alone.
        let mut crest = trials.clone();
        crest.push(InclineTrial { failed: true, crossing: Some(12.0), ..trial(-12.0, TrotRun, 2.7, 1.25, 1.36) });
        let build = build_incline_map(&crest, &[0.5]).unwrap();
        let gait = |incline| build.map.lookup(0.5, incline, 2.7).unwrap().gait;
        assert_eq!((gait(-12.0), gait(0.0), gait(12.0)), (TrotRun, Trot, Trot));
        let cell = |incline| build.cells.iter().find(|c| c.incline == incline && c.gait == TrotRun).unwrap();
        assert_eq!([cell(-12.0).crossing_failures, cell(0.0).crossing_failures, cell(12.0).crossing_failures], [0, 1, 1]);
        // A crossing onto an incline that was never swept uniformly is refused, and one from it.
        trials.push(InclineTrial { crossing: Some(0.0), ..trial(6.0, Trot, 2.7, 0.6, 0.3) });
        assert!(build_incline_map(&trials, &[0.5]).unwrap_err().to_string().contains("on 6°"));
        crest.push(InclineTrial { crossing: Some(6.0), ..trial(-12.0, Trot, 2.7, 0.6, 0.3) });
        assert!(build_incline_map(&crest, &[0.5]).unwrap_err().to_string().contains("on 6°"));
    }

    #[test]
    fn a_view_of_the_ground_ahead_counts_only_the_corners_of_its_kind() {
        // Level ground and ±12° at 2.5 m/s: trot-run is cheaper than trot everywhere and never fell on
        // uniform ground; it fell onto +12° and passed onto −12°; trot passed both. On the climb
        // trot-run fell over the crest (+12° onto −12°), and nothing was swept from −12°.
        let mut trials = Vec::new();
        for incline in [-12.0, 0.0, 12.0] {
            trials.push(trial(incline, Trot, 2.5, 0.6, 0.3));
            trials.push(trial(incline, TrotRun, 2.5, 0.4, 0.3));
        }
        let crossing = |gait, from, onto, failed| InclineTrial { failed, crossing: Some(from), ..trial(onto, gait, 2.5, 0.5, 0.3) };
        trials.extend([crossing(TrotRun, 0.0, 12.0, true), crossing(TrotRun, 0.0, -12.0, false), crossing(Trot, 0.0, 12.0, false), crossing(Trot, 0.0, -12.0, false)]);
        trials.extend([crossing(TrotRun, 12.0, -12.0, true), crossing(Trot, 12.0, -12.0, false)]);
        let gaits = |ahead| {
            let build = build_incline_map_ahead(&trials, &[0.5], ahead).unwrap();
            [-12.0, 0.0, 12.0].map(|incline| build.map.lookup(0.5, incline, 2.5).unwrap().gait)
        };
        assert_eq!(gaits(Ahead::Unseen), [TrotRun, Trot, Trot], "blind: level insures against the climb, the climb against its crest");
        assert_eq!(gaits(Ahead::Same), [TrotRun, TrotRun, TrotRun], "no corner in view: the uniform trials decide");
        assert_eq!(gaits(Ahead::Drop), [TrotRun, TrotRun, Trot], "a drop: level onto −12° (passed), the crest from +12° (fell)");
        // A rise from +12° was never swept: every crossing from +12° counts (the crest), as if unseen.
        assert_eq!(gaits(Ahead::Rise), [TrotRun, Trot, Trot], "a rise: level onto +12° (fell)");
        assert_eq!(build_incline_map(&trials, &[0.5]).unwrap().map, build_incline_map_ahead(&trials, &[0.5], Ahead::Unseen).unwrap().map);
        let level = |ahead| incline_cells_ahead(&trials, ahead).into_iter().find(|c| c.incline == 0.0 && c.gait == TrotRun).unwrap();
        assert_eq!([Ahead::Unseen, Ahead::Same, Ahead::Rise, Ahead::Drop].map(|a| (level(a).crossings, level(a).crossing_failures)), [(2, 1), (0, 0), (1, 1), (1, 0)]);
    }

    #[test]
    fn between_two_swept_speeds_a_gait_is_eligible_only_where_it_is_at_both() {
        // Level ground at 1.9 and 2.3 m/s: trot-run is cheaper than trot at both, and passed its
        // crossing onto −12° at 2.0 but fell on the one at 2.2 (the 2.3 cell's). 1.9 answers for
        // 1.8–2.0 (trot-run), 2.3 for 2.2–2.4 (trot), and the midpoint 2.1 for the speeds between,
        // where trot-run is not eligible on one side: trot, with both gaits' J_e the mean of the two.
        let mut trials = Vec::new();
        for incline in [-12.0, 0.0] {
            for speed in [1.9, 2.3] {
                trials.push(trial(incline, Trot, speed, 0.6, 0.3));
                trials.push(trial(incline, TrotRun, speed, 0.4, 0.3));
            }
        }
        trials.push(InclineTrial { crossing: Some(0.0), ..trial(-12.0, TrotRun, 2.0, 0.4, 0.3) });
        trials.push(InclineTrial { failed: true, crossing: Some(0.0), ..trial(-12.0, TrotRun, 2.2, 1.25, 1.36) });
        let build = build_incline_map(&trials, &[0.5]).unwrap();
        assert_eq!(build.map.speeds(), &[1.9, 2.1, 2.3]);
        let level = |speed| build.map.lookup(0.5, 0.0, speed).unwrap();
        assert_eq!([level(1.85).gait, level(1.99).gait, level(2.01).gait, level(2.08).gait, level(2.19).gait, level(2.3).gait], [TrotRun, TrotRun, Trot, Trot, Trot, Trot]);
        assert_eq!(level(2.08).eligible_gaits, GaitSet::of(Trot));
        // Downhill both gaits are eligible at both speeds: trot-run at the midpoint too.
        assert_eq!(build.map.lookup(0.5, -12.0, 2.08).unwrap().eligible_gaits, GaitSet::of(Trot).with(TrotRun));
        assert_eq!(build.map.lookup(0.5, -12.0, 2.08).unwrap().gait, TrotRun);
        // A midpoint with no gait eligible on both sides falls back, and is listed.
        let mut unsafe_sides = trials.clone();
        unsafe_sides.push(InclineTrial { failed: true, crossing: Some(0.0), ..trial(-12.0, Trot, 1.8, 1.25, 1.36) });
        let build = build_incline_map(&unsafe_sides, &[0.5]).unwrap();
        assert!(!build.map.lookup(0.5, 0.0, 2.1).unwrap().eligible);
        assert!(build.fallbacks.iter().any(|f| f.incline == 0.0 && (f.speed - 2.1).abs() < 1e-12 && f.trials == 2), "{:?}", build.fallbacks);
        // That fallback is a gait eligible on one side: bound, cheapest and with no more bad trials
        // (one missed speed each side against trot's and trot-run's two falls) but eligible on
        // neither side, is not taken there.
        for t in [InclineTrial { failed: true, crossing: Some(0.0), ..trial(-12.0, Trot, 1.8, 1.25, 1.36) }, InclineTrial { failed: true, crossing: Some(0.0), ..trial(-12.0, TrotRun, 2.2, 1.25, 1.36) }] {
            unsafe_sides.push(t);
        }
        for incline in [-12.0, 0.0] {
            for speed in [1.9, 2.3] {
                unsafe_sides.push(InclineTrial { mean_speed: if incline == 0.0 { 0.5 * speed } else { speed }, ..trial(incline, Bound, speed, 0.3, 0.3) });
            }
        }
        let build = build_incline_map(&unsafe_sides, &[0.5]).unwrap();
        let between = build.map.lookup(0.5, 0.0, 2.1).unwrap();
        assert!(!between.eligible && [Trot, TrotRun].contains(&between.gait), "{between:?}");
        assert_eq!(build.map.lookup(0.5, 0.0, 2.3).unwrap().gait, Trot, "trot is eligible at 2.3");
    }

    #[test]
    fn a_sweep_missing_a_gait_at_one_incline_is_refused() {
        let trials = vec![trial(0.0, Trot, 1.0, 0.5, 0.2), trial(0.0, Walk, 1.0, 0.5, 0.2), trial(10.0, Trot, 1.0, 0.5, 0.2)];
        let err = build_incline_map(&trials, &[0.5]).unwrap_err().to_string();
        assert!(err.contains("walk") && err.contains("10°"), "{err}");
    }
}
