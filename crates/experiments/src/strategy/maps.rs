//! The maps the methods look their gaits up in: the paper's two-class map, Wang's terrain-agnostic
//! lists, and quadgait's incline map.

use quadgait_gait_core::{GaitId, GaitMap, InclineMap, PreviewMaps, TerrainClass};
use quadgait_harness::PolicySettings;
use quadgait_runtime::{AdaptiveMap, GaitPolicy, LookaheadMap, PaperMap, WangList};
use quadgait_metrics::{combined_index, CellMean};

use super::{Course, Method, SpeedPlan};
use crate::error::ExperimentError;

/// The terrain-agnostic map of Wang's method: for each speed, the gait of lowest J_e (stability weight
/// `c`; Wang et al. use 0.5) averaged over the terrain classes; ties go to the lower gait id.
pub fn wang_map(cells: &[CellMean], c: f64) -> Vec<(f64, GaitId)> {
    let mut speeds: Vec<f64> = cells.iter().map(|c| c.speed).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    let mut gaits: Vec<GaitId> = cells.iter().map(|c| c.gait).collect();
    gaits.sort();
    gaits.dedup();
    speeds
        .iter()
        .map(|&v| {
            let best = gaits
                .iter()
                .filter_map(|&g| {
                    let js: Vec<f64> = cells.iter().filter(|x| x.gait == g && (x.speed - v).abs() < 1e-6).map(|x| combined_index(c, x.stb, x.cot)).collect();
                    (!js.is_empty()).then(|| (g, js.iter().sum::<f64>() / js.len() as f64))
                })
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(g, _)| g);
            // Every speed comes from a cell, so some gait has cells at it.
            (v, best.expect("a swept speed has a cell"))
        })
        .collect()
}

/// The gait of the nearest swept speed in a speed → gait list (ties to the lower speed); `None` for an
/// empty list.
fn nearest(list: &[(f64, GaitId)], speed: f64) -> Option<GaitId> {
    let mut best = *list.first()?;
    for &(v, g) in list {
        if (v - speed).abs() < (best.0 - speed).abs() - 1e-9 {
            best = (v, g);
        }
    }
    Some(best.1)
}

/// Everything a strategy experiment needs besides the method: the maps.
#[derive(Clone, Debug)]
pub struct StrategyMaps {
    /// The paper's velocity-gait map (per terrain class and c).
    pub map: GaitMap,
    /// Wang's terrain-agnostic speed → gait lists, per c.
    pub wang: Vec<(f64, Vec<(f64, GaitId)>)>,
    /// quadgait's incline map (for [`Method::Adaptive`]); `None` without an incline sweep.
    pub incline: Option<InclineMap>,
    /// quadgait's incline maps per view of the ground ahead (for [`Method::Lookahead`]); `None`
    /// without them.
    pub preview: Option<Box<PreviewMaps>>,
    /// How [`Method::Adaptive`] and [`Method::Lookahead`] keep from chattering, and how lookahead
    /// reads its scans.
    pub policy: PolicySettings,
}

impl StrategyMaps {
    /// The maps from a sweep's cell means: Wang's lists for every c of the map.
    pub fn from_cells(map: GaitMap, cells: &[CellMean]) -> StrategyMaps {
        let mut cs: Vec<f64> = map.terrains().flat_map(|t| map.coefficients(t).collect::<Vec<_>>()).collect();
        cs.push(0.5);
        cs.sort_by(f64::total_cmp);
        cs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let wang = cs.into_iter().map(|c| (c, wang_map(cells, c))).collect();
        StrategyMaps { map, wang, incline: None, preview: None, policy: PolicySettings::default() }
    }

    /// The maps from a map alone (Wang's list for c = 0.5 then uses the map's c = 0.5 rows, the
    /// terrain classes' choices voted in gait-id order); prefer [`StrategyMaps::from_cells`]. An error
    /// if the map has no c = 0.5 row.
    pub fn from_map(map: GaitMap) -> Result<StrategyMaps, ExperimentError> {
        let mut wang = Vec::new();
        for (i, &v) in map.speeds().iter().enumerate() {
            let picks: Vec<GaitId> = map.terrains().filter_map(|t| map.row(t, 0.5).ok().map(|r| r[i])).collect();
            let pick = picks.iter().copied().min().ok_or_else(|| ExperimentError::MapLookup {
                terrain: TerrainClass::Flat,
                c: 0.5,
                speed: v,
                reason: "the map has no c = 0.5 row on any terrain, which Wang's method needs".into(),
            })?;
            wang.push((v, pick));
        }
        Ok(StrategyMaps { map, wang: vec![(0.5, wang)], incline: None, preview: None, policy: PolicySettings::default() })
    }

    /// These maps with quadgait's incline map.
    pub fn with_incline(self, incline: InclineMap) -> StrategyMaps {
        StrategyMaps { incline: Some(incline), ..self }
    }

    /// These maps with quadgait's incline maps per view of the ground ahead, the blind one of them as
    /// the incline map.
    pub fn with_preview(self, preview: PreviewMaps) -> StrategyMaps {
        StrategyMaps { incline: Some(preview.blind().clone()), preview: Some(Box::new(preview)), ..self }
    }

    /// The maps per view of the ground ahead: an error naming the method if there are none.
    pub fn preview_maps(&self, method: Method) -> Result<&PreviewMaps, ExperimentError> {
        self.preview.as_deref().ok_or_else(|| ExperimentError::config("maps", format!("{method} needs the incline maps of the views of the ground ahead (an incline-map file written since 2026-12-22 by `quadgait map --inclines` or `reproduce`)")))
    }

    /// Wang's list for `c`: an error if none was built for it.
    pub fn wang_for(&self, c: f64) -> Result<&[(f64, GaitId)], ExperimentError> {
        self.wang.iter().find(|(d, _)| (d - c).abs() < 1e-9).map(|(_, l)| &l[..]).ok_or_else(|| ExperimentError::MapLookup {
            terrain: TerrainClass::Flat,
            c,
            speed: 0.0,
            reason: format!("Wang's method has no list for c = {c} (built from the sweep's cells for the map's values of c)"),
        })
    }

    /// The incline map: an error naming the method if there is none.
    pub fn incline_map(&self, method: Method) -> Result<&InclineMap, ExperimentError> {
        self.incline.as_ref().ok_or_else(|| ExperimentError::config("maps", format!("{method} needs an incline map (a sweep over inclines; `quadgait reproduce` builds one)")))
    }

    /// Every gait `method` would pick on `course` for the run's drawn `speed`: one per terrain class and
    /// commanded speed, or the one it keeps for the whole run; `None` for [`Method::Adaptive`] (its
    /// choice has a state) and when a lookup fails. Two methods with the same policy make the same run.
    pub fn policy(&self, method: Method, course: &Course, speed: f64) -> Option<Vec<GaitId>> {
        let speeds: Vec<f64> = match &course.speeds {
            SpeedPlan::Drawn => vec![speed],
            SpeedPlan::Profile(steps) => steps.iter().map(|s| s.speed).collect(),
        };
        match method {
            Method::Adaptive { .. } | Method::Lookahead { .. } => None,
            Method::Fixed(_) | Method::Wang { .. } => {
                let g = self.select(method, TerrainClass::Flat, speeds[0]).ok()?;
                Some(vec![g; TerrainClass::ALL.len() * speeds.len()])
            }
            Method::MultiGait { .. } => TerrainClass::ALL.iter().flat_map(|&class| speeds.iter().map(move |&v| (class, v))).map(|(class, v)| self.select(method, class, v).ok()).collect(),
        }
    }

    /// The runtime's gait policy of `method` on these maps: the paper's map, Wang's list, the incline
    /// map through the selector, the maps of the views ahead (it needs height scans); `None` for a
    /// fixed gait (the commanded gait).
    pub fn gait_policy(&self, method: Method) -> Result<Option<Box<dyn GaitPolicy>>, ExperimentError> {
        let config = |e: String| ExperimentError::config("method", format!("{method}: {e}"));
        Ok(match method {
            Method::MultiGait { c } => Some(Box::new(PaperMap::new(self.map.clone(), c).map_err(config)?)),
            Method::Adaptive { c } => Some(Box::new(AdaptiveMap::new(self.incline_map(method)?.clone(), c, self.policy.selector).map_err(config)?)),
            Method::Wang { c } => Some(Box::new(WangList::new(self.wang_for(c)?.to_vec(), c).map_err(config)?)),
            Method::Lookahead { c } => Some(Box::new(LookaheadMap::new(self.preview_maps(method)?.clone(), c, self.policy.selector, self.policy.preview).map_err(config)?)),
            Method::Fixed(_) => None,
        })
    }

    /// The gait `method` picks at `speed` on ground of class `class` (every method but
    /// [`Method::Adaptive`], whose gait comes from its selector).
    pub fn select(&self, method: Method, class: TerrainClass, speed: f64) -> Result<GaitId, ExperimentError> {
        match method {
            Method::MultiGait { c } => self.map.lookup(class, c, speed).map_err(|e| ExperimentError::MapLookup { terrain: class, c, speed, reason: e.to_string() }),
            Method::Fixed(g) => Ok(g),
            Method::Wang { c } => nearest(self.wang_for(c)?, speed).ok_or_else(|| ExperimentError::MapLookup { terrain: class, c, speed, reason: "Wang's speed list is empty".into() }),
            Method::Adaptive { .. } | Method::Lookahead { .. } => Err(ExperimentError::config("method", format!("{method} selects through its gait selector, not a class lookup"))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(terrain: TerrainClass, gait: GaitId, speed: f64, cot: f64, stb: f64) -> CellMean {
        CellMean { terrain, gait, speed, cot, stb, trials: 5, failures: 0 }
    }

    #[test]
    fn wang_averages_j_e_over_the_terrains_and_ignores_which_it_is_on() {
        use GaitId::*;
        use TerrainClass::*;
        // At 1.0 m/s, c = 0.5: trot-run J_e 0.2 on flat and 0.8 on the slope (mean 0.5); trot 0.4 on
        // both (mean 0.4): trot, although trot-run is better on flat. At 2.0 m/s trot-run wins both.
        let cells = [
            cell(Flat, Trot, 1.0, 0.4, 0.4),
            cell(Slope, Trot, 1.0, 0.4, 0.4),
            cell(Flat, TrotRun, 1.0, 0.2, 0.2),
            cell(Slope, TrotRun, 1.0, 0.8, 0.8),
            cell(Flat, Trot, 2.0, 0.6, 0.6),
            cell(Slope, Trot, 2.0, 0.6, 0.6),
            cell(Flat, TrotRun, 2.0, 0.3, 0.3),
            cell(Slope, TrotRun, 2.0, 0.5, 0.5),
        ];
        assert_eq!(wang_map(&cells, 0.5), vec![(1.0, Trot), (2.0, TrotRun)]);
        // With c = 0.9 the STB decides: make trot-run's STB low and its CoT high at 1.0 m/s.
        let mut by_c = cells.to_vec();
        by_c[2] = cell(Flat, TrotRun, 1.0, 1.0, 0.1);
        by_c[3] = cell(Slope, TrotRun, 1.0, 1.0, 0.1);
        assert_eq!(wang_map(&by_c, 0.9)[0], (1.0, TrotRun), "J_e(0.9) = 0.19 against trot's 0.4");
        assert_eq!(wang_map(&by_c, 0.1)[0], (1.0, Trot), "J_e(0.1) = 0.91 against 0.4");
        let mut map = GaitMap::new(&[1.0, 2.0]).unwrap();
        map.insert(Flat, 0.9, &[Trot, Trot]).unwrap();
        let maps = StrategyMaps::from_cells(map, &by_c);
        assert_eq!(maps.wang.iter().map(|(c, _)| *c).collect::<Vec<_>>(), [0.5, 0.9], "Wang's own c and the map's");
        for class in TerrainClass::ALL {
            assert_eq!(maps.select(Method::Wang { c: 0.9 }, class, 1.4).unwrap(), TrotRun, "the nearest swept speed, either terrain");
            assert_eq!(maps.select(Method::Wang { c: 0.5 }, class, 1.4).unwrap(), Trot);
        }
        assert!(maps.select(Method::Wang { c: 0.3 }, Flat, 1.0).unwrap_err().to_string().contains("no list for c = 0.3"));
        assert!(maps.incline_map(Method::Adaptive { c: 0.5 }).unwrap_err().to_string().contains("needs an incline map"));
        assert!(maps.preview_maps(Method::Lookahead { c: 0.5 }).unwrap_err().to_string().contains("lookahead c=0.5 needs the incline maps of the views"));
    }

    #[test]
    fn a_map_without_the_row_is_an_error_not_a_trot() {
        let speeds = [0.5, 1.0];
        let mut map = GaitMap::new(&speeds).unwrap();
        map.insert(TerrainClass::Flat, 0.5, &[GaitId::Walk, GaitId::TrotRun]).unwrap();
        let maps = StrategyMaps::from_map(map).unwrap();
        assert_eq!(maps.select(Method::MultiGait { c: 0.5 }, TerrainClass::Flat, 0.9).unwrap(), GaitId::TrotRun);
        assert_eq!(maps.select(Method::Wang { c: 0.5 }, TerrainClass::Slope, 0.6).unwrap(), GaitId::Walk, "Wang's ignores the terrain");
        let missing = maps.select(Method::MultiGait { c: 0.5 }, TerrainClass::Slope, 0.9).unwrap_err();
        assert!(matches!(missing, ExperimentError::MapLookup { terrain: TerrainClass::Slope, .. }), "{missing}");
        let no_c = maps.select(Method::MultiGait { c: 0.7 }, TerrainClass::Flat, 0.9).unwrap_err();
        assert!(no_c.to_string().contains("c = 0.7"), "{no_c}");
    }
}
