//! The gait from a velocity-gait map (`quadgait maps`' `map.json`) and the estimated ground, as the
//! strategy runs in simulation: the terrain class of the ground plane under the feet (with hysteresis:
//! slope above 5°, flat again below 3°, as `quadgait strategy` classifies), the map's gait for that
//! class, the chosen c and the commanded speed, and a minimum dwell between switches.

use std::path::Path;

use quadgait_gait_core::{GaitId, GaitMap, TerrainClass};
use quadgait_model::GroundPlane;

/// The gait strategy of `--strategy map.json`.
#[derive(Clone, Debug)]
pub struct MapStrategy {
    map: GaitMap,
    c: f64,
    class: TerrainClass,
    dwell: f64,
    last_switch: f64,
    chosen: Option<GaitId>,
    /// Gait switches it asked for (the first choice is not one).
    pub switches: u32,
}

impl MapStrategy {
    /// The map in `path` (the JSON `quadgait maps` writes), for `c`; an error names the file and why.
    pub fn load(path: &Path, c: f64, dwell: f64) -> Result<MapStrategy, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let map: GaitMap = serde_json::from_str(&text).map_err(|e| format!("{}: not a velocity-gait map: {e}", path.display()))?;
        MapStrategy::new(map, c, dwell).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// A strategy on `map` for `c` (the map must have a flat row for it).
    pub fn new(map: GaitMap, c: f64, dwell: f64) -> Result<MapStrategy, String> {
        map.row(TerrainClass::Flat, c).map_err(|e| format!("c = {c}: {e}"))?;
        Ok(MapStrategy { map, c, class: TerrainClass::Flat, dwell, last_switch: f64::NEG_INFINITY, chosen: None, switches: 0 })
    }

    /// The terrain class it sees now.
    pub fn class(&self) -> TerrainClass {
        self.class
    }

    /// The gait for `speed` on `ground` (heading `yaw`) at time `t`: a new gait only after the dwell.
    /// Allocation-free.
    pub fn pick(&mut self, ground: &GroundPlane, yaw: f64, speed: f64, t: f64) -> Option<GaitId> {
        self.class = self.class.with_hysteresis(ground.incline_along(yaw));
        let class = if self.map.row(self.class, self.c).is_ok() { self.class } else { TerrainClass::Flat };
        let gait = self.map.lookup(class, self.c, speed).ok()?;
        if self.chosen != Some(gait) && t - self.last_switch >= self.dwell {
            self.switches += u32::from(self.chosen.is_some());
            self.chosen = Some(gait);
            self.last_switch = t;
        }
        self.chosen
    }
}
