//! The gait policy: which gait the robot walks, period by period, from what it perceives (the ground
//! plane under its feet, its heading) and the speed it is asked for. One trait, [`GaitPolicy`], and one
//! implementation per method: a scripted sequence ([`GaitSequence`]), the paper's two-class
//! velocity-gait map ([`PaperMap`], the paper's multi-gait strategy), Wang et al.'s terrain-agnostic
//! speed list ([`WangList`]), quadgait's incline map through its selector ([`AdaptiveMap`]) and its
//! maps of the views ahead from a height scan ([`LookaheadMap`](crate::LookaheadMap)). The
//! studies and the daemon run the same ones.

use std::path::Path;

use quadgait_gait_core::{GaitId, GaitMap, GaitSelector, InclineMap, SelectorConfig, SelectorCounts, TerrainClass};
use quadgait_model::GroundPlane;

use crate::scan::HeightScan;

/// What a gait policy sees in a period of walking.
#[derive(Clone, Copy, Debug)]
pub struct PolicyInput<'a> {
    /// The runtime's time (s).
    pub time: f64,
    /// Time since walking began (s).
    pub walking: f64,
    /// The speed to choose the gait for (m/s): the faster of the speed asked for and the ramped
    /// command, so that a slowing robot keeps its gait until it has slowed.
    pub speed: f64,
    /// The ground under the feet (the estimator's plane, or a study's given ground under the base).
    pub ground: &'a GroundPlane,
    /// The heading (rad).
    pub yaw: f64,
    /// The forward speed the robot moves at (m/s, along the heading; the estimator's, or a study's
    /// given state's).
    pub moving: f64,
}

impl PolicyInput<'_> {
    /// The incline the ground meets along the heading (rad, positive uphill).
    pub fn incline(&self) -> f64 {
        self.ground.incline_along(self.yaw)
    }
}

/// A policy's lookup failed (its map has no cell there); the message says where.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("gait policy {policy}: {reason}")]
pub struct PolicyError {
    /// The policy's name.
    pub policy: String,
    /// Why.
    pub reason: String,
}

/// Picks the gait. Allocation-free after construction.
pub trait GaitPolicy: Send {
    /// The policy's name (`adaptive c=0.5`, ...).
    fn name(&self) -> String;
    /// The gait for this period; `None`: none of its own (the commanded gait holds).
    fn pick(&mut self, input: &PolicyInput<'_>) -> Result<Option<GaitId>, PolicyError>;
    /// Takes a height scan of the ground ahead, the robot asked for `speed` m/s (the policies that
    /// look ahead; the others ignore it).
    fn see(&mut self, scan: &HeightScan, speed: f64) {
        let _ = (scan, speed);
    }
    /// Changes of its gait so far (its first pick is not one).
    fn switches(&self) -> u32;
    /// The terrain class it sees, for the policies that classify the ground.
    fn terrain_class(&self) -> Option<TerrainClass> {
        None
    }
    /// The selector's counts, for the policies that select through one.
    fn selector_counts(&self) -> Option<SelectorCounts> {
        None
    }
    /// A copy of the policy with its state (a runtime's snapshot holds one).
    fn clone_box(&self) -> Box<dyn GaitPolicy>;
}

/// Counts the changes of a policy's gait.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Switches {
    last: Option<GaitId>,
    pub(crate) count: u32,
}

impl Switches {
    pub(crate) fn note(&mut self, gait: GaitId) -> GaitId {
        if self.last.is_some_and(|g| g != gait) {
            self.count += 1;
        }
        self.last = Some(gait);
        gait
    }
}

/// A scripted sequence: each gait from its start time (s after walking began), in order; before the
/// first, the commanded gait.
#[derive(Clone, Debug)]
pub struct GaitSequence {
    steps: Vec<(f64, GaitId)>,
    switches: Switches,
}

impl GaitSequence {
    /// The sequence of `steps`; an error if the times are not finite, non-negative and increasing.
    pub fn new(steps: Vec<(f64, GaitId)>) -> Result<GaitSequence, String> {
        for (i, (t, g)) in steps.iter().enumerate() {
            if !(t.is_finite() && *t >= 0.0) || (i > 0 && *t <= steps[i - 1].0) {
                return Err(format!("sequence: {g} at {t} s is not a finite time after the one before"));
            }
        }
        Ok(GaitSequence { steps, switches: Switches::default() })
    }
}

impl GaitPolicy for GaitSequence {
    fn clone_box(&self) -> Box<dyn GaitPolicy> {
        Box::new(self.clone())
    }

    fn name(&self) -> String {
        let steps: Vec<String> = self.steps.iter().map(|(t, g)| format!("{g}:{t}")).collect();
        format!("sequence {}", steps.join(","))
    }

    fn pick(&mut self, input: &PolicyInput<'_>) -> Result<Option<GaitId>, PolicyError> {
        Ok(self.steps.iter().rev().find(|(at, _)| input.walking >= *at).map(|(_, g)| self.switches.note(*g)))
    }

    fn switches(&self) -> u32 {
        self.switches.count
    }
}

/// The paper's multi-gait strategy: the map's gait for the terrain class under the feet (slope above
/// 5°, flat again below 3°: [`TerrainClass::with_hysteresis`]), the chosen c and the speed, switched
/// whenever the selection changes (optionally no sooner than a dwell after the last switch). A class
/// the map has no row for is looked up as flat.
#[derive(Clone, Debug)]
pub struct PaperMap {
    map: GaitMap,
    c: f64,
    class: TerrainClass,
    dwell: f64,
    last_switch: f64,
    chosen: Option<GaitId>,
    switches: Switches,
}

impl PaperMap {
    /// The policy on `map` for `c` (the map must have a flat row for it), without a dwell (the paper's).
    pub fn new(map: GaitMap, c: f64) -> Result<PaperMap, String> {
        map.row(TerrainClass::Flat, c).map_err(|e| format!("c = {c}: {e}"))?;
        Ok(PaperMap { map, c, class: TerrainClass::Flat, dwell: 0.0, last_switch: f64::NEG_INFINITY, chosen: None, switches: Switches::default() })
    }

    /// This policy switching no sooner than `dwell` seconds after its last switch.
    pub fn with_dwell(mut self, dwell: f64) -> Result<PaperMap, String> {
        if !(dwell.is_finite() && dwell >= 0.0) {
            return Err(format!("dwell: {dwell} s is not a finite non-negative time"));
        }
        self.dwell = dwell;
        Ok(self)
    }

    /// The map in `path` (`quadgait map`'s map.json), for `c`; an error names the file and why.
    pub fn load(path: &Path, c: f64) -> Result<PaperMap, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let map: GaitMap = serde_json::from_str(&text).map_err(|e| format!("{}: not a velocity-gait map: {e}", path.display()))?;
        PaperMap::new(map, c).map_err(|e| format!("{}: {e}", path.display()))
    }
}

impl GaitPolicy for PaperMap {
    fn clone_box(&self) -> Box<dyn GaitPolicy> {
        Box::new(self.clone())
    }

    fn name(&self) -> String {
        format!("multi-gait c={}", self.c)
    }

    fn pick(&mut self, input: &PolicyInput<'_>) -> Result<Option<GaitId>, PolicyError> {
        self.class = self.class.with_hysteresis(input.incline());
        let class = if self.map.row(self.class, self.c).is_ok() { self.class } else { TerrainClass::Flat };
        let gait = self.map.lookup(class, self.c, input.speed).map_err(|e| PolicyError { policy: self.name(), reason: format!("{class} at {:.2} m/s: {e}", input.speed) })?;
        if self.chosen != Some(gait) && input.time - self.last_switch >= self.dwell {
            self.chosen = Some(gait);
            self.last_switch = input.time;
        }
        Ok(self.chosen.map(|g| self.switches.note(g)))
    }

    fn switches(&self) -> u32 {
        self.switches.count
    }

    fn terrain_class(&self) -> Option<TerrainClass> {
        Some(self.class)
    }
}

/// Wang et al. (IROS 2020): the gait for the speed from a terrain-agnostic list (speed → gait, the
/// nearest speed's), chosen at the first pick and never switched. The list is built from a sweep's
/// cells (J_e averaged over both swept terrains) by the studies.
#[derive(Clone, Debug)]
pub struct WangList {
    list: Vec<(f64, GaitId)>,
    c: f64,
    chosen: Option<GaitId>,
}

impl WangList {
    /// The policy on `list` (built for weight `c`); an error if it is empty.
    pub fn new(list: Vec<(f64, GaitId)>, c: f64) -> Result<WangList, String> {
        if list.is_empty() {
            return Err(format!("Wang's list for c = {c} is empty"));
        }
        Ok(WangList { list, c, chosen: None })
    }
}

impl GaitPolicy for WangList {
    fn clone_box(&self) -> Box<dyn GaitPolicy> {
        Box::new(self.clone())
    }

    fn name(&self) -> String {
        if (self.c - 0.5).abs() < 1e-12 { "Wang's method".into() } else { format!("Wang's method c={}", self.c) }
    }

    fn pick(&mut self, input: &PolicyInput<'_>) -> Result<Option<GaitId>, PolicyError> {
        if self.chosen.is_none() {
            // The nearest speed's gait; of two as near, the first listed.
            let mut best = self.list[0];
            for &(v, g) in &self.list {
                if (v - input.speed).abs() < (best.0 - input.speed).abs() - 1e-9 {
                    best = (v, g);
                }
            }
            self.chosen = Some(best.1);
        }
        Ok(self.chosen)
    }

    fn switches(&self) -> u32 {
        0
    }
}

/// quadgait's adaptive strategy: the incline map's cell for the signed incline under the feet and
/// the speed, through a [`GaitSelector`] (hysteresis between incline rows, a minimum dwell).
#[derive(Clone, Debug)]
pub struct AdaptiveMap {
    map: InclineMap,
    selector: GaitSelector,
    switches: Switches,
}

impl AdaptiveMap {
    /// The policy on `map` for `c`, selecting with `selector`.
    pub fn new(map: InclineMap, c: f64, selector: SelectorConfig) -> Result<AdaptiveMap, String> {
        let selector = GaitSelector::new(selector, c).map_err(|e| format!("selector: {e}"))?;
        map.row(c, 0.0).map_err(|e| format!("c = {c}: {e}"))?;
        Ok(AdaptiveMap { map, selector, switches: Switches::default() })
    }

    /// The blind incline map in `path` (`quadgait map --inclines`' file, or `reproduce`'s
    /// map-inclines.json), for `c`; an error names the file and why.
    pub fn load(path: &Path, c: f64, selector: SelectorConfig) -> Result<AdaptiveMap, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let map: InclineMap = serde_json::from_str(&text).map_err(|e| format!("{}: not an incline map: {e}", path.display()))?;
        AdaptiveMap::new(map, c, selector).map_err(|e| format!("{}: {e}", path.display()))
    }
}

impl GaitPolicy for AdaptiveMap {
    fn clone_box(&self) -> Box<dyn GaitPolicy> {
        Box::new(self.clone())
    }

    fn name(&self) -> String {
        format!("adaptive c={}", self.selector.c())
    }

    fn pick(&mut self, input: &PolicyInput<'_>) -> Result<Option<GaitId>, PolicyError> {
        let deg = input.incline().to_degrees();
        let step = self.selector.update(&self.map, input.time, deg, input.speed).map_err(|e| PolicyError { policy: format!("adaptive c={}", self.selector.c()), reason: format!("incline {deg:.1}° at {:.2} m/s: {e}", input.speed) })?;
        Ok(Some(self.switches.note(step.gait)))
    }

    fn switches(&self) -> u32 {
        self.switches.count
    }

    fn selector_counts(&self) -> Option<SelectorCounts> {
        Some(self.selector.counts())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadgait_gait_core::{GaitSet, MapCell};

    fn input(ground: &GroundPlane, yaw: f64, speed: f64, time: f64) -> PolicyInput<'_> {
        PolicyInput { time, walking: time, speed, ground, yaw, moving: speed }
    }

    const FLAT: GroundPlane = GroundPlane::LEVEL;

    fn inclined(deg: f64) -> GroundPlane {
        GroundPlane { incline: deg.to_radians(), ..GroundPlane::LEVEL }
    }

    #[test]
    fn the_paper_map_picks_by_speed_and_incline_class_with_hysteresis_and_a_dwell() {
        let mut map = GaitMap::new(&[0.5, 1.0, 2.0]).unwrap();
        map.insert(TerrainClass::Flat, 0.5, &[GaitId::Walk, GaitId::Trot, GaitId::TrotRun]).unwrap();
        map.insert(TerrainClass::Slope, 0.5, &[GaitId::Trot, GaitId::Trot, GaitId::Trot]).unwrap();
        let mut p = PaperMap::new(map, 0.5).unwrap().with_dwell(1.0).unwrap();
        let (slope, gentle) = (inclined(12.0), inclined(4.0));
        let mut pick = |g: &GroundPlane, yaw: f64, v: f64, t: f64| p.pick(&input(g, yaw, v, t)).unwrap();
        assert_eq!(pick(&FLAT, 0.0, 2.0, 0.0), Some(GaitId::TrotRun));
        assert_eq!(pick(&slope, 0.0, 2.0, 0.5), Some(GaitId::TrotRun), "no switch within the dwell");
        assert_eq!(pick(&slope, 0.0, 2.0, 1.0), Some(GaitId::Trot), "the slope's gait after it");
        assert_eq!(pick(&gentle, 0.0, 2.0, 3.0), Some(GaitId::Trot), "4° stays a slope (hysteresis: flat below 3°)");
        assert_eq!(pick(&FLAT, 0.0, 0.5, 5.0), Some(GaitId::Walk));
        // Heading across the slope: no incline along it.
        assert_eq!(pick(&slope, std::f64::consts::FRAC_PI_2, 1.0, 7.0), Some(GaitId::Trot), "flat row at 1.0 m/s is trot");
        assert_eq!(p.terrain_class(), Some(TerrainClass::Flat));
        assert_eq!(p.switches(), 3);
        assert!(PaperMap::new(GaitMap::new(&[1.0]).unwrap(), 0.5).is_err(), "a map without the c refused");
        assert!(PaperMap::new(GaitMap::new(&[1.0]).unwrap(), 0.5).is_err() && PaperMap::new(GaitMap::new(&[1.0]).unwrap(), 0.5).err().unwrap().contains("c = 0.5"));
    }

    #[test]
    fn the_adaptive_map_switches_on_a_climb_and_keeps_an_eligible_gait() {
        let mut map = InclineMap::new(&[-12.0, 0.0, 12.0], &[0.5], &[1.0]).unwrap();
        map.insert(0.5, -12.0, &[MapCell::eligible(GaitId::Trot, GaitSet::EMPTY)]).unwrap();
        map.insert(0.5, 0.0, &[MapCell::eligible(GaitId::TrotRun, GaitSet::of(GaitId::Trot))]).unwrap();
        map.insert(0.5, 12.0, &[MapCell::eligible(GaitId::Trot, GaitSet::EMPTY)]).unwrap();
        let mut p = AdaptiveMap::new(map.clone(), 0.5, SelectorConfig::default()).unwrap();
        assert_eq!(p.pick(&input(&FLAT, 0.0, 1.0, 0.0)).unwrap(), Some(GaitId::TrotRun));
        assert_eq!(p.pick(&input(&inclined(3.0), 0.0, 1.0, 2.0)).unwrap(), Some(GaitId::TrotRun), "3°: still the level row");
        assert_eq!(p.pick(&input(&inclined(12.0), 0.0, 1.0, 4.0)).unwrap(), Some(GaitId::Trot), "the climb's gait");
        assert_eq!(p.pick(&input(&FLAT, 0.0, 1.0, 6.0)).unwrap(), Some(GaitId::Trot), "trot is eligible on level ground too: kept");
        assert_eq!(p.switches(), 1);
        assert_eq!(p.name(), "adaptive c=0.5");
        assert!(p.selector_counts().is_some());
        assert!(AdaptiveMap::new(map, 0.3, SelectorConfig::default()).is_err(), "a map without the c refused");
    }

    #[test]
    fn a_sequence_follows_its_times_and_wang_keeps_its_first_choice() {
        let mut s = GaitSequence::new(vec![(1.0, GaitId::Trot), (4.0, GaitId::Walk)]).unwrap();
        assert_eq!(s.pick(&input(&FLAT, 0.0, 1.0, 0.5)).unwrap(), None, "before the first: the commanded gait");
        assert_eq!(s.pick(&input(&FLAT, 0.0, 1.0, 1.0)).unwrap(), Some(GaitId::Trot));
        assert_eq!(s.pick(&input(&FLAT, 0.0, 1.0, 4.5)).unwrap(), Some(GaitId::Walk));
        assert_eq!(s.switches(), 1);
        assert!(GaitSequence::new(vec![(2.0, GaitId::Trot), (1.0, GaitId::Walk)]).is_err(), "times out of order refused");
        let mut w = WangList::new(vec![(0.5, GaitId::Walk), (1.0, GaitId::Trot), (2.0, GaitId::TrotRun)], 0.5).unwrap();
        assert_eq!(w.pick(&input(&FLAT, 0.0, 1.9, 0.0)).unwrap(), Some(GaitId::TrotRun));
        assert_eq!(w.pick(&input(&inclined(12.0), 0.0, 0.5, 5.0)).unwrap(), Some(GaitId::TrotRun), "chosen at the start, never switched");
        assert_eq!(w.name(), "Wang's method");
        assert!(WangList::new(Vec::new(), 0.5).is_err());
    }
}
