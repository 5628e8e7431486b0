//! Terrain specifications: what a user writes (`slope:12`, `up-down:deg=10`), parsed once into a
//! [`TerrainSpec`] and printed back by `Display` in one canonical form (parameters at their defaults
//! left out, the rest in a fixed order), which is also its serde form. `parse(display(s)) == s` for
//! every valid spec (tested), so results files, seeds and maps key terrains by that text.

use std::fmt;
use std::str::FromStr;

/// A terrain that cannot be built from its description.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TerrainError {
    /// The name is not one of the terrains.
    #[error("unknown terrain '{0}'; valid: flat, slope:DEG, flat-slope, continuous-slope, up-down, friction-change, sections:LEN/DEG[/MU],…")]
    Unknown(String),
    /// A parameter is malformed, unknown or out of range.
    #[error("terrain '{terrain}': {reason}")]
    Parameter {
        /// The terrain spec.
        terrain: String,
        /// Why.
        reason: String,
    },
}

/// A named terrain with its parameters (lengths in metres, angles in degrees); see the
/// [`Terrain`](crate::Terrain) docs for the profiles. Built into a profile by [`Terrain::new`](crate::Terrain::new).
// A `sections:` spec holds its sections inline (about 260 bytes) so that every spec stays `Copy`, a
// value keyed by its text in results files and maps; specs are copied per trial, not per tick.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TerrainSpec {
    /// `flat`: level ground.
    Flat,
    /// `slope:DEG`: a uniform incline through x = 0 (uphill along +x; negative is downhill).
    Slope {
        /// Incline (deg).
        deg: f64,
    },
    /// `flat-slope[:flat=8,length=8,deg=12]`.
    FlatSlope {
        /// Level ground before the incline (m).
        flat: f64,
        /// Length of the incline along x (m).
        length: f64,
        /// Incline (deg).
        deg: f64,
    },
    /// `continuous-slope[:flat=2,length=4]`: 8°, 12° and 18° inclines of `length` each.
    ContinuousSlope {
        /// Level ground before the inclines (m).
        flat: f64,
        /// Length of each incline along x (m).
        length: f64,
    },
    /// `up-down[:flat=2,up=5,down=5,deg=12]`.
    UpDown {
        /// Level ground before the climb (m).
        flat: f64,
        /// Length of the climb along x (m).
        up: f64,
        /// Length of the descent along x (m).
        down: f64,
        /// Incline of both (deg).
        deg: f64,
    },
    /// `friction-change[:at=3,mu=0.4]`: level; the simulator's μ up to x = `at`, then `mu`.
    FrictionChange {
        /// Where the friction changes (m).
        at: f64,
        /// Friction coefficient after it.
        mu: f64,
    },
    /// `sections:LEN/DEG[/MU],…`: from x = 0, straight sections of `LEN` m along x at `DEG` degrees
    /// (positive uphill), each with friction `MU` or the simulator's; level ground before and after.
    /// A user's course (a TOML course file becomes one).
    Sections(Sections),
}

/// Most sections a `sections:` terrain holds.
pub const MAX_SECTIONS: usize = 8;

/// One straight section of a `sections:` terrain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    /// Length along x (m), in [0.5, 100].
    pub length: f64,
    /// Incline (deg, positive uphill), within (−45°, 45°).
    pub deg: f64,
    /// Friction coefficient μ in [0, 2]; `None`: the simulator's.
    pub mu: Option<f64>,
}

/// The sections of a `sections:` terrain (1 to [`MAX_SECTIONS`], each checked), in order along x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sections {
    len: u8,
    items: [Section; MAX_SECTIONS],
}

impl Sections {
    /// The sections, checked: an error naming the section (`sections[1].incline: …`) and the reason.
    pub fn new(sections: &[Section]) -> Result<Sections, String> {
        if sections.is_empty() || sections.len() > MAX_SECTIONS {
            return Err(format!("sections: {} sections, 1 to {MAX_SECTIONS} allowed", sections.len()));
        }
        for (i, s) in sections.iter().enumerate() {
            if !(s.length.is_finite() && (0.5..=100.0).contains(&s.length)) {
                return Err(format!("sections[{i}].length: {} m is outside [0.5, 100]", s.length));
            }
            if !(s.deg.is_finite() && s.deg.abs() < 45.0) {
                return Err(format!("sections[{i}].incline: {}° is outside (−45°, 45°)", s.deg));
            }
            if let Some(mu) = s.mu
                && !(mu.is_finite() && (0.0..=2.0).contains(&mu))
            {
                return Err(format!("sections[{i}].friction: {mu} is outside [0, 2]"));
            }
        }
        // Unused slots hold one fixed value, so that the derived equality compares the used ones.
        let mut items = [Section { length: 0.0, deg: 0.0, mu: None }; MAX_SECTIONS];
        items[..sections.len()].copy_from_slice(sections);
        Ok(Sections { len: sections.len() as u8, items })
    }

    /// The sections, in order along x.
    pub fn as_slice(&self) -> &[Section] {
        &self.items[..usize::from(self.len)]
    }
}

impl TerrainSpec {
    /// The paper's flat-slope course with its defaults.
    pub const FLAT_SLOPE: TerrainSpec = TerrainSpec::FlatSlope { flat: 8.0, length: 8.0, deg: 12.0 };
    /// The continuous-slope course with its defaults.
    pub const CONTINUOUS_SLOPE: TerrainSpec = TerrainSpec::ContinuousSlope { flat: 2.0, length: 4.0 };
    /// The up-down course with its defaults.
    pub const UP_DOWN: TerrainSpec = TerrainSpec::UpDown { flat: 2.0, up: 5.0, down: 5.0, deg: 12.0 };
    /// The friction-change terrain with its defaults.
    pub const FRICTION_CHANGE: TerrainSpec = TerrainSpec::FrictionChange { at: 3.0, mu: 0.4 };

    /// A uniform incline of `deg` degrees.
    pub fn slope(deg: f64) -> TerrainSpec {
        TerrainSpec::Slope { deg }
    }

    /// The name before any parameters.
    pub fn kind(&self) -> &'static str {
        match self {
            TerrainSpec::Flat => "flat",
            TerrainSpec::Slope { .. } => "slope",
            TerrainSpec::FlatSlope { .. } => "flat-slope",
            TerrainSpec::ContinuousSlope { .. } => "continuous-slope",
            TerrainSpec::UpDown { .. } => "up-down",
            TerrainSpec::FrictionChange { .. } => "friction-change",
            TerrainSpec::Sections(_) => "sections",
        }
    }

    /// The defaults of the kind's parameters, in the order `Display` writes them.
    fn defaults(&self) -> &'static [(&'static str, f64)] {
        match self {
            TerrainSpec::Flat | TerrainSpec::Slope { .. } | TerrainSpec::Sections(_) => &[],
            TerrainSpec::FlatSlope { .. } => &[("flat", 8.0), ("length", 8.0), ("deg", 12.0)],
            TerrainSpec::ContinuousSlope { .. } => &[("flat", 2.0), ("length", 4.0)],
            TerrainSpec::UpDown { .. } => &[("flat", 2.0), ("up", 5.0), ("down", 5.0), ("deg", 12.0)],
            TerrainSpec::FrictionChange { .. } => &[("at", 3.0), ("mu", 0.4)],
        }
    }

    /// The parameter values, in the order of [`TerrainSpec::defaults`].
    fn values(&self) -> Vec<f64> {
        match *self {
            TerrainSpec::Flat | TerrainSpec::Sections(_) => vec![],
            TerrainSpec::Slope { deg } => vec![deg],
            TerrainSpec::FlatSlope { flat, length, deg } => vec![flat, length, deg],
            TerrainSpec::ContinuousSlope { flat, length } => vec![flat, length],
            TerrainSpec::UpDown { flat, up, down, deg } => vec![flat, up, down, deg],
            TerrainSpec::FrictionChange { at, mu } => vec![at, mu],
        }
    }
}

impl fmt::Display for TerrainSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.kind())?;
        if let TerrainSpec::Slope { deg } = self {
            return write!(f, ":{deg}");
        }
        if let TerrainSpec::Sections(sections) = self {
            for (i, s) in sections.as_slice().iter().enumerate() {
                write!(f, "{}{}/{}", if i == 0 { ':' } else { ',' }, s.length, s.deg)?;
                if let Some(mu) = s.mu {
                    write!(f, "/{mu}")?;
                }
            }
            return Ok(());
        }
        let mut separator = ':';
        for ((key, default), value) in self.defaults().iter().zip(self.values()) {
            if value != *default {
                write!(f, "{separator}{key}={value}")?;
                separator = ',';
            }
        }
        Ok(())
    }
}

/// Parses `key=value,key=value` parameters, allowing only `allowed` keys; a key given twice keeps the last.
fn parse_params<'a>(spec: &str, params: Option<&'a str>, allowed: &[&str]) -> Result<Vec<(&'a str, f64)>, TerrainError> {
    let err = |reason: String| TerrainError::Parameter { terrain: spec.to_string(), reason };
    let Some(params) = params else { return Ok(Vec::new()) };
    let mut out = Vec::new();
    for item in params.split(',') {
        let (key, value) = item.split_once('=').ok_or_else(|| err(format!("parameter '{item}' is not key=value")))?;
        let key = key.trim();
        if !allowed.contains(&key) {
            return Err(err(format!("unknown parameter '{key}' (allowed: {})", allowed.join(", "))));
        }
        let v: f64 = value.trim().parse().map_err(|_| err(format!("{key}: '{value}' is not a number")))?;
        if !v.is_finite() {
            return Err(err(format!("{key}: {v} is not finite")));
        }
        out.push((key, v));
    }
    Ok(out)
}

impl FromStr for TerrainSpec {
    type Err = TerrainError;

    fn from_str(spec: &str) -> Result<TerrainSpec, TerrainError> {
        let (name, params) = match spec.split_once(':') {
            Some((n, p)) => (n, Some(p)),
            None => (spec, None),
        };
        let err = |reason: String| TerrainError::Parameter { terrain: spec.to_string(), reason };
        let get = |list: &[(&str, f64)], key: &str, default: f64| list.iter().rev().find(|(k, _)| *k == key).map_or(default, |(_, v)| *v);
        let length = |list: &[(&str, f64)], key: &str, default: f64, min: f64| {
            let v = get(list, key, default);
            if v >= min && v <= 100.0 { Ok(v) } else { Err(err(format!("{key} = {v} m is outside [{min}, 100]"))) }
        };
        let angle = |deg: f64| if deg.abs() < 45.0 { Ok(deg) } else { Err(err(format!("deg = {deg}° is outside (−45°, 45°)"))) };
        match name {
            "flat" => {
                if params.is_some() {
                    return Err(err("flat takes no parameters".into()));
                }
                Ok(TerrainSpec::Flat)
            }
            "slope" => {
                let deg_text = params.ok_or_else(|| err("give the angle as slope:DEG, e.g. slope:12".into()))?;
                let deg: f64 = deg_text.trim().parse().map_err(|_| err(format!("angle '{deg_text}' is not a number of degrees")))?;
                if !deg.is_finite() {
                    return Err(err(format!("angle {deg} is not finite")));
                }
                Ok(TerrainSpec::Slope { deg: angle(deg)? })
            }
            "flat-slope" => {
                let p = parse_params(spec, params, &["flat", "length", "deg"])?;
                Ok(TerrainSpec::FlatSlope { flat: length(&p, "flat", 8.0, 0.0)?, length: length(&p, "length", 8.0, 0.5)?, deg: angle(get(&p, "deg", 12.0))? })
            }
            "continuous-slope" => {
                let p = parse_params(spec, params, &["flat", "length"])?;
                Ok(TerrainSpec::ContinuousSlope { flat: length(&p, "flat", 2.0, 0.0)?, length: length(&p, "length", 4.0, 0.5)? })
            }
            "up-down" => {
                let p = parse_params(spec, params, &["flat", "up", "down", "deg"])?;
                let deg = angle(get(&p, "deg", 12.0))?;
                Ok(TerrainSpec::UpDown { flat: length(&p, "flat", 2.0, 0.0)?, up: length(&p, "up", 5.0, 0.5)?, down: length(&p, "down", 5.0, 0.5)?, deg })
            }
            "friction-change" => {
                let p = parse_params(spec, params, &["at", "mu"])?;
                let at = length(&p, "at", 3.0, 0.0)?;
                let mu = get(&p, "mu", 0.4);
                if !(mu.is_finite() && (0.0..=2.0).contains(&mu)) {
                    return Err(err(format!("mu = {mu} is outside [0, 2]")));
                }
                Ok(TerrainSpec::FrictionChange { at, mu })
            }
            "sections" => {
                let text = params.ok_or_else(|| err("give the sections as sections:LEN/DEG[/MU],…, e.g. sections:4/0,6/10,6/-10/0.4".into()))?;
                let mut list = Vec::new();
                for (i, item) in text.split(',').enumerate() {
                    let parts: Vec<&str> = item.split('/').map(str::trim).collect();
                    if !(2..=3).contains(&parts.len()) {
                        return Err(err(format!("sections[{i}]: '{item}' is not LEN/DEG or LEN/DEG/MU")));
                    }
                    let number = |k: &str, t: &str| t.parse::<f64>().map_err(|_| err(format!("sections[{i}].{k}: '{t}' is not a number")));
                    list.push(Section { length: number("length", parts[0])?, deg: number("incline", parts[1])?, mu: parts.get(2).map(|t| number("friction", t)).transpose()? });
                }
                Ok(TerrainSpec::Sections(Sections::new(&list).map_err(err)?))
            }
            _ => Err(TerrainError::Unknown(spec.to_string())),
        }
    }
}

impl serde::Serialize for TerrainSpec {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> serde::Deserialize<'de> for TerrainSpec {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<TerrainSpec, D::Error> {
        let text = String::deserialize(deserializer)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_is_canonical_and_parses_back() {
        for (text, canonical) in [
            ("flat", "flat"),
            ("slope:12", "slope:12"),
            ("slope: -7.5", "slope:-7.5"),
            ("flat-slope", "flat-slope"),
            ("flat-slope:deg=12,flat=8", "flat-slope"),
            ("flat-slope:deg=10,flat=6", "flat-slope:flat=6,deg=10"),
            ("continuous-slope:length=3", "continuous-slope:length=3"),
            ("up-down:down=4,up=3,deg=10", "up-down:up=3,down=4,deg=10"),
            ("friction-change:mu=0.2", "friction-change:mu=0.2"),
            ("friction-change:at=3,mu=0.4", "friction-change"),
            ("sections: 4/0, 6/-10/0.4", "sections:4/0,6/-10/0.4"),
        ] {
            let spec: TerrainSpec = text.parse().unwrap();
            assert_eq!(spec.to_string(), canonical, "{text}");
            assert_eq!(canonical.parse::<TerrainSpec>().unwrap(), spec, "{canonical} parses back");
        }
    }

    #[test]
    fn malformed_sections_name_the_section_and_the_reason() {
        let err = |t: &str| t.parse::<TerrainSpec>().unwrap_err().to_string();
        assert!(err("sections:4/0,6/50").contains("sections[1].incline: 50° is outside"), "{}", err("sections:4/0,6/50"));
        assert!(err("sections:4/0,0.1/5").contains("sections[1].length: 0.1 m"), "{}", err("sections:4/0,0.1/5"));
        assert!(err("sections:4/0/3").contains("sections[0].friction: 3 is outside [0, 2]"));
        assert!(err("sections:4").contains("sections[0]: '4' is not LEN/DEG"));
        assert!(err("sections:4/x").contains("sections[0].incline: 'x' is not a number"));
        assert!(err("sections").contains("give the sections"));
        assert!(err(&format!("sections:{}", ["1/0"; 9].join(","))).contains("9 sections, 1 to 8"));
    }

    #[test]
    fn serde_is_the_same_string() {
        let spec = TerrainSpec::UpDown { flat: 2.0, up: 3.0, down: 5.0, deg: 10.0 };
        let json = serde_json::to_string(&spec).unwrap();
        assert_eq!(json, "\"up-down:up=3,deg=10\"");
        assert_eq!(serde_json::from_str::<TerrainSpec>(&json).unwrap(), spec);
        let bad = serde_json::from_str::<TerrainSpec>("\"mud\"").unwrap_err().to_string();
        assert!(bad.contains("unknown terrain 'mud'"), "{bad}");
    }
}

#[cfg(test)]
mod round_trip {
    use super::*;
    use proptest::prelude::*;

    fn specs() -> impl Strategy<Value = TerrainSpec> {
        let len = || 0.5f64..100.0;
        let deg = || -44.9f64..44.9;
        prop_oneof![
            Just(TerrainSpec::Flat),
            deg().prop_map(|deg| TerrainSpec::Slope { deg }),
            (0.0f64..100.0, len(), deg()).prop_map(|(flat, length, deg)| TerrainSpec::FlatSlope { flat, length, deg }),
            (0.0f64..100.0, len()).prop_map(|(flat, length)| TerrainSpec::ContinuousSlope { flat, length }),
            (0.0f64..100.0, len(), len(), deg()).prop_map(|(flat, up, down, deg)| TerrainSpec::UpDown { flat, up, down, deg }),
            (0.0f64..100.0, 0.0f64..2.0).prop_map(|(at, mu)| TerrainSpec::FrictionChange { at, mu }),
            proptest::collection::vec((len(), deg(), proptest::option::of(0.0f64..2.0)), 1..=MAX_SECTIONS)
                .prop_map(|v| TerrainSpec::Sections(Sections::new(&v.iter().map(|&(length, deg, mu)| Section { length, deg, mu }).collect::<Vec<_>>()).unwrap())),
        ]
    }

    proptest! {
        #[test]
        fn every_spec_prints_and_parses_back_exactly(spec in specs()) {
            let text = spec.to_string();
            prop_assert_eq!(text.parse::<TerrainSpec>().unwrap(), spec);
        }
    }
}
