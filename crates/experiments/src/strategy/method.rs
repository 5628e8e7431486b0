//! How a method picks its gait, and the methods' names.

use std::fmt;
use std::str::FromStr;

use quadgait_gait_core::GaitId;

/// How a method picks its gait.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// The paper's multi-gait strategy with stability weight `c` (its "ours"): map[terrain class under
    /// the robot][c](speed) from the two-class map, switched through the FSM whenever the selection
    /// changes.
    MultiGait {
        /// The stability weight c of J_e = c·STB + (1 − c)·CoT.
        c: f64,
    },
    /// quadgait's strategy (issue 20): the incline map over eligible gaits, looked up with the signed
    /// incline of the ground under the feet and the current speed command, through a
    /// [`GaitSelector`](quadgait_gait_core::GaitSelector) (hysteresis, minimum dwell).
    Adaptive {
        /// The stability weight c.
        c: f64,
    },
    /// quadgait's strategy with a preview of the ground ahead: as [`Method::Adaptive`], with the
    /// cell looked up in the incline map of the view of the ground ahead (a height scan along the
    /// heading, [`TerrainScanner`](quadgait_harness::TerrainScanner)): insuring only against the
    /// corner in view, and switching for it before the robot reaches it.
    Lookahead {
        /// The stability weight c.
        c: f64,
    },
    /// One gait for the whole run.
    Fixed(GaitId),
    /// Wang et al. (IROS 2020): the gait for the speed from a terrain-agnostic map (J_e with weight
    /// `c` averaged over both swept terrains; theirs is c = 0.5), chosen at the start and never
    /// switched. With the c of the strategy it is compared with, c is not what wins.
    Wang {
        /// The stability weight c.
        c: f64,
    },
}

impl Method {
    /// The eight methods of the paper's Table I, in its order.
    pub const TABLE_I: [Method; 8] = [
        Method::Fixed(GaitId::Trot),
        Method::Fixed(GaitId::TrotRun),
        Method::Wang { c: 0.5 },
        Method::MultiGait { c: 0.1 },
        Method::MultiGait { c: 0.3 },
        Method::MultiGait { c: 0.5 },
        Method::MultiGait { c: 0.7 },
        Method::MultiGait { c: 0.9 },
    ];

    /// The fixed gaits a course is compared against: those that stay up at the courses' speeds
    /// (0.3–2.7 m/s) on level ground and on every swept incline, trot, the paper's trot-run and bound
    /// (the sweeps, docs/locomotion_matrix.md). Walk (it cannot hold more than about 1.9 m/s) and run
    /// (it falls on −12° at every speed) fall on every course, more often than bound and with a higher
    /// J_e (docs/strategy.md, "The other fixed gaits"); `--methods walk,run,…` runs them anyway.
    pub const FIXED_BASELINES: [Method; 3] = [Method::Fixed(GaitId::Trot), Method::Fixed(GaitId::TrotRun), Method::Fixed(GaitId::Bound)];

    /// The comparison of quadgait's strategy with weight `c`: the fixed baselines
    /// ([`Method::FIXED_BASELINES`]), Wang's method as published (c = 0.5) and with the same c (when
    /// c ≠ 0.5), the paper's strategy with the same c, and quadgait's strategy without and with a
    /// preview of the ground ahead, last.
    pub fn comparison(c: f64) -> Vec<Method> {
        let mut methods: Vec<Method> = Method::FIXED_BASELINES.to_vec();
        methods.push(Method::Wang { c: 0.5 });
        if (c - 0.5).abs() > 1e-9 {
            methods.push(Method::Wang { c });
        }
        methods.push(Method::MultiGait { c });
        methods.push(Method::Adaptive { c });
        methods.push(Method::Lookahead { c });
        methods
    }

    /// The method's name in the paper's Table I ("ours c=0.5" for the paper's strategy).
    pub fn paper_name(&self) -> String {
        match self {
            Method::MultiGait { c } => format!("ours c={c}"),
            other => other.to_string(),
        }
    }

    /// True if the method may change gait during a run.
    pub fn switches(&self) -> bool {
        matches!(self, Method::MultiGait { .. } | Method::Adaptive { .. } | Method::Lookahead { .. })
    }

    /// The stability weight of a method that has one in its name (multi-gait, adaptive, lookahead).
    pub fn strategy_c(&self) -> Option<f64> {
        match self {
            Method::MultiGait { c } | Method::Adaptive { c } | Method::Lookahead { c } => Some(*c),
            _ => None,
        }
    }
}

/// `multi-gait c=0.5`, `adaptive c=0.5`, `lookahead c=0.5`, `trot`, `walk`, `Wang's method` (c = 0.5), `Wang's method c=0.3`.
impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Method::MultiGait { c } => write!(f, "multi-gait c={c}"),
            Method::Adaptive { c } => write!(f, "adaptive c={c}"),
            Method::Lookahead { c } => write!(f, "lookahead c={c}"),
            Method::Fixed(g) => f.write_str(g.name()),
            Method::Wang { c } if (c - 0.5).abs() < 1e-12 => f.write_str("Wang's method"),
            Method::Wang { c } => write!(f, "Wang's method c={c}"),
        }
    }
}

/// A method that is not one of the names.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("'{0}' is not a method; valid: walk, trot, bound, run, trot-run, wang (c = 0.5) or wang c=C, multi-gait c=C (the paper's \"ours c=C\"), adaptive c=C, lookahead c=C (0 ≤ C ≤ 1)")]
pub struct UnknownMethod(pub String);

/// Parses the `Display` names and the paper's: a gait name, `wang` / `Wang's method` [`c=C`],
/// `multi-gait c=0.5` / `ours c=0.5`, `adaptive c=0.5`, `lookahead c=0.5` (case and spaces aside).
impl FromStr for Method {
    type Err = UnknownMethod;

    fn from_str(name: &str) -> Result<Method, UnknownMethod> {
        let key: String = name.chars().filter(|c| !c.is_whitespace()).collect::<String>().to_lowercase();
        let unknown = || UnknownMethod(name.to_string());
        let weight = |text: &str| -> Result<f64, UnknownMethod> {
            let c: f64 = text.parse().map_err(|_| unknown())?;
            if (0.0..=1.0).contains(&c) { Ok(c) } else { Err(unknown()) }
        };
        if let Ok(g) = key.parse::<GaitId>() {
            return Ok(Method::Fixed(g));
        }
        if key == "wang" || key == "wang'smethod" {
            return Ok(Method::Wang { c: 0.5 });
        }
        for (prefix, make) in [
            ("wang'smethodc=", (|c| Method::Wang { c }) as fn(f64) -> Method),
            ("wangc=", |c| Method::Wang { c }),
            ("multi-gaitc=", |c| Method::MultiGait { c }),
            ("oursc=", |c| Method::MultiGait { c }),
            ("adaptivec=", |c| Method::Adaptive { c }),
            ("lookaheadc=", |c| Method::Lookahead { c }),
        ] {
            if let Some(c) = key.strip_prefix(prefix) {
                return Ok(make(weight(c)?));
            }
        }
        Err(unknown())
    }
}

impl serde::Serialize for Method {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_str(self)
    }
}

impl<'de> serde::Deserialize<'de> for Method {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Method, D::Error> {
        String::deserialize(deserializer)?.parse().map_err(serde::de::Error::custom)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn methods_print_and_parse_back_and_take_the_paper_names() {
        for m in Method::TABLE_I.into_iter().chain(Method::comparison(0.3)) {
            assert_eq!(m.to_string().parse::<Method>().unwrap(), m);
            assert_eq!(m.paper_name().parse::<Method>().unwrap(), m);
        }
        assert_eq!("ours c=0.5".parse::<Method>().unwrap(), Method::MultiGait { c: 0.5 });
        assert_eq!("Multi-Gait c = 0.3".parse::<Method>().unwrap(), Method::MultiGait { c: 0.3 });
        assert_eq!("adaptive c=0.5".parse::<Method>().unwrap(), Method::Adaptive { c: 0.5 });
        assert_eq!("Lookahead c=0.7".parse::<Method>().unwrap(), Method::Lookahead { c: 0.7 });
        assert_eq!("wang c=0.3".parse::<Method>().unwrap().to_string(), "Wang's method c=0.3");
        assert_eq!(Method::MultiGait { c: 0.5 }.to_string(), "multi-gait c=0.5");
        assert_eq!(Method::MultiGait { c: 0.5 }.paper_name(), "ours c=0.5");
        assert_eq!("trot_run".parse::<Method>().unwrap(), Method::Fixed(GaitId::TrotRun));
        assert!("multi-gait c=1.5".parse::<Method>().is_err());
        assert!("gallop".parse::<Method>().unwrap_err().to_string().contains("'gallop'"));
        assert_eq!(serde_json::to_string(&Method::Wang { c: 0.5 }).unwrap(), "\"Wang's method\"");
    }

    #[test]
    fn the_comparison_holds_the_fixed_baselines_and_both_wangs() {
        let names: Vec<String> = Method::comparison(0.3).iter().map(Method::to_string).collect();
        assert_eq!(names, ["trot", "trot-run", "bound", "Wang's method", "Wang's method c=0.3", "multi-gait c=0.3", "adaptive c=0.3", "lookahead c=0.3"]);
        assert_eq!(Method::comparison(0.5).len(), 7, "Wang's own c is the strategy's: one Wang");
    }
}
