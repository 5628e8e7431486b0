//! What the robot sees of the ground ahead, and incline maps for each view of it (issue 20).
//!
//! A robot that cannot see ahead must walk, on every cell of the map, a gait that survives whatever
//! corner of the terrain comes next: a level cell insures against a climb and a descent, a climb against
//! its crest. A robot that previews the ground ahead (the Go2 carries a LiDAR) needs that insurance only
//! when a corner is in view. [`Ahead`] names the four views; [`PreviewMaps`] holds one
//! [`InclineMap`] per view on one grid, built from the same sweep: the blind map
//! ([`Ahead::Unseen`]) counts every corner swept from a cell, the others only the corners of the kind
//! in view.

use crate::gait_map::MapError;
use crate::incline_map::InclineMap;

/// The ground ahead of the robot, within its preview horizon, as the map's incline rows see it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
pub enum Ahead {
    /// Nothing is known ahead (no preview, or a view that shows a rise and a drop): insure against
    /// every corner.
    Unseen,
    /// The ground ahead stays in the current incline row.
    Same,
    /// The ground ahead rises into a steeper uphill row (or a gentler downhill one).
    Rise,
    /// The ground ahead drops into a lower row, or falls out of sight behind an edge.
    Drop,
}

impl Ahead {
    /// The four views, in this order.
    pub const ALL: [Ahead; 4] = [Ahead::Unseen, Ahead::Same, Ahead::Rise, Ahead::Drop];

    /// The view's name, as in files: "unseen", "same", "rise", "drop".
    pub fn name(self) -> &'static str {
        match self {
            Ahead::Unseen => "unseen",
            Ahead::Same => "same",
            Ahead::Rise => "rise",
            Ahead::Drop => "drop",
        }
    }

    fn index(self) -> usize {
        self as usize
    }
}

impl core::fmt::Display for Ahead {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(self.name())
    }
}

/// One [`InclineMap`] per [`Ahead`] view, all on the same grid (inclines, c, speeds), so that a
/// [`GaitSelector`](crate::GaitSelector) can move between them without changing cell.
#[derive(Clone, Debug, PartialEq)]
pub struct PreviewMaps {
    layers: [InclineMap; 4],
}

impl PreviewMaps {
    /// The maps for views `unseen`, `same`, `rise` and `drop`; an error if their grids differ.
    pub fn new(unseen: InclineMap, same: InclineMap, rise: InclineMap, drop: InclineMap) -> Result<PreviewMaps, MapError> {
        let layers = [unseen, same, rise, drop];
        let same_grid = |m: &InclineMap| m.inclines() == layers[0].inclines() && m.coefficients() == layers[0].coefficients() && m.speeds() == layers[0].speeds();
        if !layers.iter().all(same_grid) {
            return Err(MapError::PreviewGridsDiffer);
        }
        Ok(PreviewMaps { layers })
    }

    /// The map of view `ahead`.
    pub fn layer(&self, ahead: Ahead) -> &InclineMap {
        &self.layers[ahead.index()]
    }

    /// The blind map (view [`Ahead::Unseen`]).
    pub fn blind(&self) -> &InclineMap {
        self.layer(Ahead::Unseen)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gait::{GaitId, GaitSet};
    use crate::incline_map::MapCell;

    fn map(speeds: &[f64], gait: GaitId) -> InclineMap {
        let mut m = InclineMap::new(&[0.0], &[0.5], speeds).unwrap();
        let row: heapless::Vec<MapCell, 4> = speeds.iter().map(|_| MapCell::eligible(gait, GaitSet::EMPTY)).collect();
        m.insert(0.5, 0.0, &row).unwrap();
        m
    }

    #[test]
    fn each_view_answers_from_its_layer_and_the_layers_share_a_grid() {
        let maps = PreviewMaps::new(map(&[1.0], GaitId::Trot), map(&[1.0], GaitId::TrotRun), map(&[1.0], GaitId::Bound), map(&[1.0], GaitId::Walk)).unwrap();
        let gaits: [GaitId; 4] = Ahead::ALL.map(|a| maps.layer(a).lookup(0.5, 0.0, 1.0).unwrap().gait);
        assert_eq!(gaits, [GaitId::Trot, GaitId::TrotRun, GaitId::Bound, GaitId::Walk]);
        assert_eq!(maps.blind().lookup(0.5, 0.0, 1.0).unwrap().gait, GaitId::Trot);
        let err = PreviewMaps::new(map(&[1.0], GaitId::Trot), map(&[1.0, 2.0], GaitId::Trot), map(&[1.0], GaitId::Trot), map(&[1.0], GaitId::Trot));
        assert_eq!(err, Err(MapError::PreviewGridsDiffer));
    }
}
