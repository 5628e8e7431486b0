//! Velocity-gait maps (SPEC §6): for each terrain class and each stability weight c, the gait chosen
//! at each swept speed; queries answer the gait of the nearest swept speed.

use core::fmt;
use core::str::FromStr;

use heapless::Vec;

use crate::gait::GaitId;

/// Most swept speeds a map holds.
pub const MAX_MAP_SPEEDS: usize = 64;
/// Most values of c a map holds per terrain class.
pub const MAX_MAP_C_VALUES: usize = 16;
/// Most terrain classes a map holds.
pub const MAX_MAP_TERRAINS: usize = 4;

/// Two values of c closer than this are the same row of the map.
const C_TOLERANCE: f64 = 1e-9;

/// The class of terrain a map row applies to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "lowercase"))]
pub enum TerrainClass {
    /// Level ground.
    Flat,
    /// An incline (the sweep's 12° slope).
    Slope,
}

impl TerrainClass {
    /// Both classes.
    pub const ALL: [TerrainClass; 2] = [TerrainClass::Flat, TerrainClass::Slope];

    /// The incline (rad, either sign) above which ground is a slope: 0.05 rad ≈ 2.9°, between the
    /// flat ground and the 8° gentlest incline of the paper's courses.
    pub const SLOPE_THRESHOLD: f64 = 0.05;

    /// The class of ground inclined by `incline` rad (uphill or downhill): the one rule quadgait
    /// classifies terrain by, for a sweep's terrain (its steepest incline) and for the ground under a
    /// robot alike.
    pub fn of_incline(incline: f64) -> TerrainClass {
        if libm::fabs(incline) > Self::SLOPE_THRESHOLD { TerrainClass::Slope } else { TerrainClass::Flat }
    }

    /// The incline (rad, either sign) above which the ground under a walking robot turns from flat to
    /// a slope: 5°.
    pub const SLOPE_ENTER: f64 = 5.0 * (core::f64::consts::PI / 180.0);

    /// The incline (rad, either sign) below which the ground under a walking robot turns from a slope
    /// back to flat: 3° (the 2° between the two keep an incline near either from switching the class
    /// back and forth).
    pub const SLOPE_LEAVE: f64 = 3.0 * (core::f64::consts::PI / 180.0);

    /// The class of the ground under a walking robot once it has seen `incline` (rad, either sign),
    /// coming from `self`: a slope above [`SLOPE_ENTER`](Self::SLOPE_ENTER), flat again below
    /// [`SLOPE_LEAVE`](Self::SLOPE_LEAVE), else unchanged. The one such rule: the strategies' runs and
    /// the robot's gait policy classify the estimated ground by it.
    pub fn with_hysteresis(self, incline: f64) -> TerrainClass {
        let angle = libm::fabs(incline);
        match self {
            TerrainClass::Flat if angle > Self::SLOPE_ENTER => TerrainClass::Slope,
            TerrainClass::Slope if angle < Self::SLOPE_LEAVE => TerrainClass::Flat,
            c => c,
        }
    }

    /// "flat" or "slope".
    pub const fn name(self) -> &'static str {
        match self {
            TerrainClass::Flat => "flat",
            TerrainClass::Slope => "slope",
        }
    }
}

impl fmt::Display for TerrainClass {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for TerrainClass {
    type Err = MapError;
    fn from_str(s: &str) -> Result<Self, MapError> {
        match s {
            "flat" => Ok(TerrainClass::Flat),
            "slope" => Ok(TerrainClass::Slope),
            _ => Err(MapError::UnknownTerrainName),
        }
    }
}

/// Why a map could not be built, loaded or queried.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum MapError {
    /// The speed grid is empty.
    NoSpeeds,
    /// More than [`MAX_MAP_SPEEDS`] speeds.
    TooManySpeeds(usize),
    /// A swept speed that is negative or not finite.
    InvalidSpeed {
        /// Position in the grid.
        index: usize,
        /// The rejected value.
        value: f64,
    },
    /// Swept speeds must be strictly increasing.
    SpeedsNotIncreasing {
        /// Position of the first speed not above its predecessor.
        index: usize,
    },
    /// c is not in [0, 1].
    CoefficientOutOfRange(f64),
    /// A row's gait count differs from the number of swept speeds.
    RowLength {
        /// Number of swept speeds.
        expected: usize,
        /// Number of gaits given.
        got: usize,
    },
    /// More than [`MAX_MAP_C_VALUES`] values of c for one terrain.
    TooManyCoefficients,
    /// More than [`MAX_MAP_TERRAINS`] terrain classes.
    TooManyTerrains,
    /// A terrain name that is not "flat" or "slope".
    UnknownTerrainName,
    /// The map has no rows for this terrain class.
    TerrainNotInMap(TerrainClass),
    /// The map has no row for this c on this terrain.
    CoefficientNotInMap {
        /// The terrain queried.
        terrain: TerrainClass,
        /// The c queried.
        c: f64,
    },
    /// A queried speed that is negative or not finite.
    InvalidQuerySpeed(f64),
    /// An incline map's incline grid is empty.
    NoInclines,
    /// More than [`MAX_MAP_INCLINES`](crate::MAX_MAP_INCLINES) swept inclines.
    TooManyInclines(usize),
    /// A swept incline that is not finite or beyond ±90°.
    InvalidIncline {
        /// Position in the grid.
        index: usize,
        /// The rejected value (deg).
        value: f64,
    },
    /// Swept inclines must be strictly increasing.
    InclinesNotIncreasing {
        /// Position of the first incline not above its predecessor.
        index: usize,
    },
    /// More than [`MAX_INCLINE_MAP_C_VALUES`](crate::MAX_INCLINE_MAP_C_VALUES) values of c in an incline map.
    TooManyInclineMapCoefficients(usize),
    /// A value of c given twice.
    DuplicateCoefficient(f64),
    /// An incline map has no rows for this c.
    CoefficientNotInInclineMap(f64),
    /// An incline that is not one of the map's swept inclines.
    InclineNotInMap(f64),
    /// The row (c, incline) of an incline map was never set.
    RowMissing {
        /// The c.
        c: f64,
        /// The swept incline (deg).
        incline: f64,
    },
    /// A queried incline that is not finite.
    InvalidQueryIncline(f64),
    /// A swept-incline index beyond the grid.
    InclineIndex(usize),
    /// A swept-speed index beyond the grid.
    SpeedIndex(usize),
    /// A gait selector's margin or dwell that is negative or not finite.
    InvalidSelectorSetting(f64),
    /// The layers of a [`PreviewMaps`](crate::PreviewMaps) differ in their inclines, c or speeds.
    PreviewGridsDiffer,
    /// More than [`MAX_INCLINE_MAP_CELLS`](crate::MAX_INCLINE_MAP_CELLS) cells (inclines × c × speeds).
    TooManyInclineMapCells(usize),
}

impl fmt::Display for MapError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MapError::NoSpeeds => write!(f, "speeds: the speed grid is empty"),
            MapError::TooManySpeeds(n) => write!(f, "speeds: {n} speeds, at most {MAX_MAP_SPEEDS}"),
            MapError::InvalidSpeed { index, value } => {
                write!(f, "speeds[{index}]: {value} m/s is negative or not finite")
            }
            MapError::SpeedsNotIncreasing { index } => {
                write!(f, "speeds[{index}]: swept speeds must be strictly increasing")
            }
            MapError::CoefficientOutOfRange(c) => write!(f, "c: {c} is outside [0, 1]"),
            MapError::RowLength { expected, got } => {
                write!(f, "gaits: {got} gaits for {expected} swept speeds")
            }
            MapError::TooManyCoefficients => write!(f, "c: more than {MAX_MAP_C_VALUES} values for one terrain"),
            MapError::TooManyTerrains => write!(f, "terrain: more than {MAX_MAP_TERRAINS} terrain classes"),
            MapError::UnknownTerrainName => write!(f, "terrain: unknown terrain class; valid: flat, slope"),
            MapError::TerrainNotInMap(t) => write!(f, "terrain: the map has no rows for '{t}'"),
            MapError::CoefficientNotInMap { terrain, c } => {
                write!(f, "c: the map has no row for c = {c} on '{terrain}'")
            }
            MapError::InvalidQuerySpeed(v) => write!(f, "speed: {v} m/s is negative or not finite"),
            MapError::NoInclines => write!(f, "inclines: the incline grid is empty"),
            MapError::TooManyInclines(n) => write!(f, "inclines: {n} inclines, at most {}", crate::MAX_MAP_INCLINES),
            MapError::InvalidIncline { index, value } => write!(f, "inclines[{index}]: {value}° is not finite or beyond ±90°"),
            MapError::InclinesNotIncreasing { index } => write!(f, "inclines[{index}]: swept inclines must be strictly increasing"),
            MapError::TooManyInclineMapCoefficients(n) => write!(f, "coefficients: {n} values of c, at most {}", crate::MAX_INCLINE_MAP_C_VALUES),
            MapError::DuplicateCoefficient(c) => write!(f, "coefficients: c = {c} is given twice"),
            MapError::CoefficientNotInInclineMap(c) => write!(f, "c: the map has no rows for c = {c}"),
            MapError::InclineNotInMap(i) => write!(f, "incline: {i}° is not one of the map's swept inclines"),
            MapError::RowMissing { c, incline } => write!(f, "rows: the row for c = {c} on {incline}° was never set"),
            MapError::InvalidQueryIncline(i) => write!(f, "incline: {i}° is not finite"),
            MapError::InclineIndex(i) => write!(f, "incline index {i} is beyond the grid"),
            MapError::SpeedIndex(i) => write!(f, "speed index {i} is beyond the grid"),
            MapError::InvalidSelectorSetting(v) => write!(f, "selector: {v} is not a finite, non-negative margin or dwell"),
            MapError::PreviewGridsDiffer => write!(f, "the layers of a preview map must share one grid of inclines, c and speeds"),
            MapError::TooManyInclineMapCells(n) => write!(f, "{n} cells (inclines × c × speeds) exceed an incline map's {}", crate::MAX_INCLINE_MAP_CELLS),
        }
    }
}

impl core::error::Error for MapError {}

#[derive(Clone, Debug, PartialEq)]
struct MapRow {
    c: f64,
    gaits: Vec<GaitId, MAX_MAP_SPEEDS>,
}

#[derive(Clone, Debug, PartialEq)]
struct TerrainRows {
    terrain: TerrainClass,
    rows: Vec<MapRow, MAX_MAP_C_VALUES>,
}

/// A velocity-gait map: terrain class × c × swept speed → gait.
///
/// Built by the sweep (the lowest mean J_e per cell), loaded by the embedded runtime. Fixed capacity:
/// [`MAX_MAP_SPEEDS`] speeds, [`MAX_MAP_C_VALUES`] values of c per terrain, [`MAX_MAP_TERRAINS`] terrains.
///
/// With the `serde` feature it (de)serialises as
/// `{"speeds": [0.3, …], "entries": [{"terrain": "flat", "c": 0.1, "gaits": ["trot", …]}, …]}`
/// and is validated while loading.
#[derive(Clone, Debug, PartialEq)]
pub struct GaitMap {
    speeds: Vec<f64, MAX_MAP_SPEEDS>,
    terrains: Vec<TerrainRows, MAX_MAP_TERRAINS>,
}

impl GaitMap {
    /// An empty map over the swept `speeds` (m/s, finite, ≥ 0, strictly increasing).
    pub fn new(speeds: &[f64]) -> Result<GaitMap, MapError> {
        if speeds.is_empty() {
            return Err(MapError::NoSpeeds);
        }
        let mut grid = Vec::new();
        for (index, &value) in speeds.iter().enumerate() {
            if !(value.is_finite() && value >= 0.0) {
                return Err(MapError::InvalidSpeed { index, value });
            }
            if index > 0 && value <= speeds[index - 1] {
                return Err(MapError::SpeedsNotIncreasing { index });
            }
            grid.push(value).map_err(|_| MapError::TooManySpeeds(speeds.len()))?;
        }
        Ok(GaitMap { speeds: grid, terrains: Vec::new() })
    }

    /// Sets the row for (`terrain`, `c`): one gait per swept speed. Replaces an existing row.
    pub fn insert(&mut self, terrain: TerrainClass, c: f64, gaits: &[GaitId]) -> Result<(), MapError> {
        if !(0.0..=1.0).contains(&c) {
            return Err(MapError::CoefficientOutOfRange(c));
        }
        if gaits.len() != self.speeds.len() {
            return Err(MapError::RowLength { expected: self.speeds.len(), got: gaits.len() });
        }
        let mut row_gaits = Vec::new();
        for &g in gaits {
            // Cannot fail: the length equals the speed count, which fits.
            let _ = row_gaits.push(g);
        }
        let row = MapRow { c, gaits: row_gaits };
        let slot = match self.terrains.iter().position(|t| t.terrain == terrain) {
            Some(i) => i,
            None => {
                self.terrains
                    .push(TerrainRows { terrain, rows: Vec::new() })
                    .map_err(|_| MapError::TooManyTerrains)?;
                self.terrains.len() - 1
            }
        };
        let rows = &mut self.terrains[slot].rows;
        match rows.iter().position(|r| (r.c - c).abs() < C_TOLERANCE) {
            Some(i) => rows[i] = row,
            None => rows.push(row).map_err(|_| MapError::TooManyCoefficients)?,
        }
        Ok(())
    }

    /// The swept speeds, increasing.
    pub fn speeds(&self) -> &[f64] {
        &self.speeds
    }

    /// The terrain classes that have rows.
    pub fn terrains(&self) -> impl Iterator<Item = TerrainClass> + '_ {
        self.terrains.iter().map(|t| t.terrain)
    }

    /// The values of c that have rows for `terrain`, in insertion order.
    pub fn coefficients(&self, terrain: TerrainClass) -> impl Iterator<Item = f64> + '_ {
        self.terrains.iter().filter(move |t| t.terrain == terrain).flat_map(|t| t.rows.iter().map(|r| r.c))
    }

    /// The gaits of the row (`terrain`, `c`), one per swept speed.
    pub fn row(&self, terrain: TerrainClass, c: f64) -> Result<&[GaitId], MapError> {
        let rows = self
            .terrains
            .iter()
            .find(|t| t.terrain == terrain)
            .ok_or(MapError::TerrainNotInMap(terrain))?;
        rows.rows
            .iter()
            .find(|r| (r.c - c).abs() < C_TOLERANCE)
            .map(|r| &r.gaits[..])
            .ok_or(MapError::CoefficientNotInMap { terrain, c })
    }

    /// The gait for `terrain`, `c` and forward `speed` (m/s): that of the nearest swept speed; a speed
    /// exactly between two swept speeds takes the lower one.
    pub fn lookup(&self, terrain: TerrainClass, c: f64, speed: f64) -> Result<GaitId, MapError> {
        if !(speed.is_finite() && speed >= 0.0) {
            return Err(MapError::InvalidQuerySpeed(speed));
        }
        let gaits = self.row(terrain, c)?;
        Ok(gaits[self.nearest_speed_index(speed)])
    }

    /// Index of the swept speed nearest to `speed`. Distances within 1e-9 m/s of each other are a tie,
    /// which goes to the lower speed (so 0.4 between 0.3 and 0.5 answers 0.3 despite rounding).
    pub fn nearest_speed_index(&self, speed: f64) -> usize {
        let mut best = 0;
        let mut best_distance = (self.speeds[0] - speed).abs();
        for (i, &s) in self.speeds.iter().enumerate().skip(1) {
            let distance = (s - speed).abs();
            if distance < best_distance - 1e-9 {
                best = i;
                best_distance = distance;
            }
        }
        best
    }
}

#[cfg(feature = "serde")]
mod serde_impl {
    use super::*;
    use serde::ser::{SerializeSeq, SerializeStruct};
    use serde::{Deserialize, Serialize, Serializer};

    struct Entry<'a> {
        terrain: TerrainClass,
        row: &'a MapRow,
    }

    impl Serialize for Entry<'_> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut st = s.serialize_struct("MapEntry", 3)?;
            st.serialize_field("terrain", &self.terrain)?;
            st.serialize_field("c", &self.row.c)?;
            st.serialize_field("gaits", &self.row.gaits[..])?;
            st.end()
        }
    }

    struct Entries<'a>(&'a GaitMap);

    impl Serialize for Entries<'_> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let count = self.0.terrains.iter().map(|t| t.rows.len()).sum();
            let mut seq = s.serialize_seq(Some(count))?;
            for t in &self.0.terrains {
                for row in &t.rows {
                    seq.serialize_element(&Entry { terrain: t.terrain, row })?;
                }
            }
            seq.end()
        }
    }

    impl Serialize for GaitMap {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            let mut st = s.serialize_struct("GaitMap", 2)?;
            st.serialize_field("speeds", &self.speeds[..])?;
            st.serialize_field("entries", &Entries(self))?;
            st.end()
        }
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct RawEntry {
        terrain: TerrainClass,
        c: f64,
        gaits: Vec<GaitId, MAX_MAP_SPEEDS>,
    }

    #[derive(Deserialize)]
    #[serde(deny_unknown_fields)]
    struct RawMap {
        speeds: Vec<f64, MAX_MAP_SPEEDS>,
        entries: Vec<RawEntry, { MAX_MAP_TERRAINS * MAX_MAP_C_VALUES }>,
        /// Where the map came from (the world, the energy, the sweep), written by the tools that
        /// build maps; not part of the map.
        #[serde(default)]
        #[allow(dead_code)]
        source: Option<serde::de::IgnoredAny>,
    }

    impl<'de> Deserialize<'de> for GaitMap {
        fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            let raw = RawMap::deserialize(d)?;
            let mut map = GaitMap::new(&raw.speeds).map_err(serde::de::Error::custom)?;
            for (i, e) in raw.entries.iter().enumerate() {
                map.insert(e.terrain, e.c, &e.gaits)
                    .map_err(|err| serde::de::Error::custom(format_args!("entries[{i}].{err}")))?;
            }
            Ok(map)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ground_class_turns_to_slope_above_5_degrees_and_back_to_flat_below_3() {
        let deg = |d: f64| d.to_radians();
        assert_eq!(TerrainClass::Flat.with_hysteresis(deg(4.9)), TerrainClass::Flat);
        assert_eq!(TerrainClass::Flat.with_hysteresis(deg(5.1)), TerrainClass::Slope);
        assert_eq!(TerrainClass::Flat.with_hysteresis(deg(-5.1)), TerrainClass::Slope, "downhill too");
        assert_eq!(TerrainClass::Slope.with_hysteresis(deg(4.0)), TerrainClass::Slope, "between the two it stays");
        assert_eq!(TerrainClass::Slope.with_hysteresis(deg(3.1)), TerrainClass::Slope);
        assert_eq!(TerrainClass::Slope.with_hysteresis(deg(2.9)), TerrainClass::Flat);
        assert_eq!(TerrainClass::Flat.with_hysteresis(deg(4.0)), TerrainClass::Flat, "between the two it stays");
        assert_eq!(TerrainClass::SLOPE_ENTER, 5f64.to_radians());
        assert_eq!(TerrainClass::SLOPE_LEAVE, 3f64.to_radians());
    }

    #[test]
    fn inclines_classify_by_one_threshold_either_way() {
        assert_eq!(TerrainClass::of_incline(0.0), TerrainClass::Flat);
        assert_eq!(TerrainClass::of_incline(0.04), TerrainClass::Flat);
        assert_eq!(TerrainClass::of_incline(12f64.to_radians()), TerrainClass::Slope);
        assert_eq!(TerrainClass::of_incline(-12f64.to_radians()), TerrainClass::Slope, "a descent is a slope too");
    }

    fn sample() -> GaitMap {
        let mut m = GaitMap::new(&[0.3, 0.5, 0.7]).unwrap();
        m.insert(TerrainClass::Flat, 0.1, &[GaitId::Trot, GaitId::Run, GaitId::Run]).unwrap();
        m.insert(TerrainClass::Slope, 0.1, &[GaitId::Trot, GaitId::Trot, GaitId::TrotRun]).unwrap();
        m
    }

    #[test]
    fn nearest_speed_lookup() {
        let m = sample();
        assert_eq!(m.lookup(TerrainClass::Flat, 0.1, 0.0), Ok(GaitId::Trot));
        assert_eq!(m.lookup(TerrainClass::Flat, 0.1, 0.39), Ok(GaitId::Trot));
        assert_eq!(m.lookup(TerrainClass::Flat, 0.1, 0.4), Ok(GaitId::Trot), "a tie takes the lower speed");
        assert_eq!(m.lookup(TerrainClass::Flat, 0.1, 0.41), Ok(GaitId::Run));
        assert_eq!(m.lookup(TerrainClass::Slope, 0.1, 9.0), Ok(GaitId::TrotRun));
        assert_eq!(m.lookup(TerrainClass::Slope, 0.3, 1.0), Err(MapError::CoefficientNotInMap { terrain: TerrainClass::Slope, c: 0.3 }));
        assert!(matches!(m.lookup(TerrainClass::Flat, 0.1, f64::NAN), Err(MapError::InvalidQuerySpeed(_))));
        assert_eq!(m.lookup(TerrainClass::Flat, 0.1, -0.1), Err(MapError::InvalidQuerySpeed(-0.1)));
    }

    #[test]
    fn bad_grids_and_rows_are_rejected() {
        assert_eq!(GaitMap::new(&[]), Err(MapError::NoSpeeds));
        assert_eq!(GaitMap::new(&[0.3, 0.3]), Err(MapError::SpeedsNotIncreasing { index: 1 }));
        assert!(matches!(GaitMap::new(&[f64::NAN]), Err(MapError::InvalidSpeed { index: 0, .. })));
        let mut m = sample();
        assert_eq!(m.insert(TerrainClass::Flat, 1.5, &[GaitId::Trot; 3]), Err(MapError::CoefficientOutOfRange(1.5)));
        assert_eq!(m.insert(TerrainClass::Flat, 0.5, &[GaitId::Trot; 2]), Err(MapError::RowLength { expected: 3, got: 2 }));
    }
}
