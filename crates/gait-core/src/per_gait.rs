//! Serde for a value per gait (`[T; 5]`, index: gait id) as a table keyed by gait name, so that a
//! settings file reads `[swing.laws] trot = …` rather than a list whose order must be remembered:
//! `#[serde(with = "quadgait_gait_core::per_gait")]`. A gait the table leaves out takes `T::default()`;
//! a settings file laid over a base (quadgait's settings documents) keeps the base's value instead, as
//! the base's table names every gait.

use core::fmt;
use core::marker::PhantomData;

use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::gait::{GaitId, GAIT_NAMES};

/// Writes the five values as a table keyed by gait name, in id order.
pub fn serialize<S: Serializer, T: Serialize>(values: &[T; 5], s: S) -> Result<S::Ok, S::Error> {
    let mut map = s.serialize_map(Some(5))?;
    for gait in GaitId::ALL {
        map.serialize_entry(gait.name(), &values[gait.index()])?;
    }
    map.end()
}

/// Reads a table keyed by gait name; a gait named twice is refused, one left out takes `T::default()`.
pub fn deserialize<'de, D: Deserializer<'de>, T: Deserialize<'de> + Default>(d: D) -> Result<[T; 5], D::Error> {
    struct PerGait<T>(PhantomData<T>);
    impl<'de, T: Deserialize<'de> + Default> Visitor<'de> for PerGait<T> {
        type Value = [T; 5];
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "a table keyed by gait name ({GAIT_NAMES})")
        }
        fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<[T; 5], A::Error> {
            let mut values: [Option<T>; 5] = Default::default();
            while let Some(gait) = map.next_key::<GaitId>()? {
                if values[gait.index()].is_some() {
                    return Err(serde::de::Error::custom(format_args!("{} is given twice", gait.name())));
                }
                values[gait.index()] = Some(map.next_value()?);
            }
            Ok(values.map(Option::unwrap_or_default))
        }
    }
    d.deserialize_map(PerGait(PhantomData))
}

#[cfg(test)]
mod tests {
    #[derive(serde::Serialize, serde::Deserialize, Debug, PartialEq)]
    struct Periods {
        #[serde(with = "super")]
        longest: [f64; 5],
    }

    #[test]
    fn values_per_gait_read_and_write_by_gait_name() {
        let p = Periods { longest: [0.6, 0.4, 0.26, 0.3, 0.25] };
        let text = serde_json::to_string(&p).unwrap();
        assert_eq!(text, r#"{"longest":{"walk":0.6,"trot":0.4,"bound":0.26,"run":0.3,"trot-run":0.25}}"#);
        assert_eq!(serde_json::from_str::<Periods>(&text).unwrap(), p);
        let partial: Periods = serde_json::from_str(r#"{"longest":{"trot":0.5}}"#).unwrap();
        assert_eq!(partial.longest, [0.0, 0.5, 0.0, 0.0, 0.0]);
        let twice = serde_json::from_str::<Periods>(r#"{"longest":{"trot":0.5,"trot":0.4}}"#).unwrap_err();
        assert!(twice.to_string().contains("trot is given twice"), "{twice}");
        let unknown = serde_json::from_str::<Periods>(r#"{"longest":{"gallop":0.5}}"#).unwrap_err();
        assert!(unknown.to_string().contains("gallop"), "{unknown}");
    }
}
