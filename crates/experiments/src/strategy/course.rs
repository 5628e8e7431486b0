//! Courses: a terrain with an end, and the speed the robot is commanded along it (issue 20). The
//! paper's three courses draw one speed per run; the speed-profile course changes the command along
//! the way; users write their own in TOML ([`Course::from_toml_str`]).

use quadgait_model::{Section, Sections, Terrain, TerrainSpec};
use serde::{Deserialize, Serialize};

use crate::error::ExperimentError;

/// The slowest and fastest commands of a course (m/s): the sweep's speed range.
pub const COURSE_SPEEDS: (f64, f64) = (0.3, 2.7);

/// One step of a speed profile: the command from `from` (m along x) on.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpeedStep {
    /// Where the command starts (m along x).
    pub from: f64,
    /// The forward speed commanded (m/s).
    pub speed: f64,
}

/// What a course commands.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedPlan {
    /// Each run draws one speed, uniform in [`COURSE_SPEEDS`] (the paper's courses).
    Drawn,
    /// The command changes along the course, step by step (the first from x = 0).
    Profile(Vec<SpeedStep>),
}

/// A course: a terrain with an end and the speed plan along it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Course {
    /// Its name (a file's stem for a user course).
    pub name: String,
    /// The terrain (one with a course end).
    pub terrain: TerrainSpec,
    /// The commanded speed.
    pub speeds: SpeedPlan,
}

fn sections(list: &[(f64, f64, Option<f64>)]) -> TerrainSpec {
    let list: Vec<Section> = list.iter().map(|&(length, deg, mu)| Section { length, deg, mu }).collect();
    TerrainSpec::Sections(Sections::new(&list).expect("a built-in course is valid"))
}

impl Course {
    /// A paper course (`flat-slope`, `continuous-slope`, `up-down`), or any terrain with an end, with
    /// drawn speeds.
    pub fn drawn(terrain: TerrainSpec) -> Result<Course, ExperimentError> {
        course_end(&terrain)?;
        Ok(Course { name: terrain.to_string(), terrain, speeds: SpeedPlan::Drawn })
    }

    /// The speed-profile course: 0.5 → 2.5 → 1.0 m/s over level ground, a 10° climb, level ground and
    /// a 10° descent (24 m): the command changes twice, once on the climb.
    pub fn speed_profile() -> Course {
        Course {
            name: "speed-profile".into(),
            terrain: sections(&[(5.0, 0.0, None), (8.0, 10.0, None), (5.0, 0.0, None), (6.0, -10.0, None)]),
            speeds: SpeedPlan::Profile(vec![SpeedStep { from: 0.0, speed: 0.5 }, SpeedStep { from: 3.0, speed: 2.5 }, SpeedStep { from: 15.0, speed: 1.0 }]),
        }
    }

    /// The downhill-first course: 2 m level, 6 m down 12°, 3 m level, 6 m up 12° (17 m), drawn speeds.
    pub fn downhill_first() -> Course {
        Course { name: "downhill-first".into(), terrain: sections(&[(2.0, 0.0, None), (6.0, -12.0, None), (3.0, 0.0, None), (6.0, 12.0, None)]), speeds: SpeedPlan::Drawn }
    }

    /// The friction-change course: 3 m level on the simulator's μ (0.8), 8 m level on μ = 0.35, 5 m
    /// up 8° on μ = 0.35 (16 m), drawn speeds.
    pub fn friction_change() -> Course {
        Course { name: "friction-change".into(), terrain: sections(&[(3.0, 0.0, None), (8.0, 0.0, Some(0.35)), (5.0, 8.0, Some(0.35))]), speeds: SpeedPlan::Drawn }
    }

    /// The paper's three courses and the three of issue 20, in that order.
    pub fn built_in() -> Vec<Course> {
        let mut all: Vec<Course> = [TerrainSpec::FLAT_SLOPE, TerrainSpec::CONTINUOUS_SLOPE, TerrainSpec::UP_DOWN].into_iter().map(|t| Course::drawn(t).expect("a paper course has an end")).collect();
        all.extend([Course::speed_profile(), Course::downhill_first(), Course::friction_change()]);
        all
    }

    /// A course drawn from `seed`, one the strategy was never tuned on: 2 m of level ground, then
    /// two to five sections of 2–8 m inclined −12° to +12° (in steps of 0.5°), a quarter of them on
    /// a lower friction (μ 0.35–0.6), and a speed profile of one to three steps within
    /// [`COURSE_SPEEDS`] (0.05 m/s steps), the later ones starting between x = 2 m and 3 m before the end.
    /// Named `random-SEED`.
    pub fn random(seed: u64) -> Course {
        let mut rng = quadgait_harness::SeededRng::new(seed ^ 0xc0_75e5);
        // A draw rounded to 1/`per` (per unit): n / per is the double nearest the decimal, as written.
        let pick = |rng: &mut quadgait_harness::SeededRng, lo: f64, hi: f64, per: f64| (rng.uniform(lo, hi) * per).round() / per;
        let count = 2 + (rng.uniform(0.0, 4.0).floor() as usize).min(3);
        let mut list = vec![(2.0, 0.0, None)];
        for _ in 0..count {
            let length = pick(&mut rng, 2.0, 8.0, 10.0);
            let deg = pick(&mut rng, -12.0, 12.0, 2.0);
            let slippery = rng.uniform(0.0, 1.0) < 0.25;
            let mu = pick(&mut rng, 0.35, 0.6, 20.0);
            list.push((length, deg, slippery.then_some(mu)));
        }
        let end: f64 = list.iter().map(|(l, _, _)| l).sum();
        let steps = 1 + (rng.uniform(0.0, 3.0).floor() as usize).min(2);
        let mut starts: Vec<f64> = (1..steps).map(|_| pick(&mut rng, 2.0, end - 3.0, 10.0)).collect();
        starts.sort_by(f64::total_cmp);
        starts.dedup();
        let mut speeds = vec![SpeedStep { from: 0.0, speed: pick(&mut rng, COURSE_SPEEDS.0, COURSE_SPEEDS.1, 20.0) }];
        speeds.extend(starts.into_iter().map(|from| SpeedStep { from, speed: pick(&mut rng, COURSE_SPEEDS.0, COURSE_SPEEDS.1, 20.0) }));
        Course { name: format!("random-{seed}"), terrain: sections(&list), speeds: SpeedPlan::Profile(speeds) }
    }

    /// A built-in course by name, `random:SEED` ([`Course::random`]), or a terrain with an end (drawn
    /// speeds); the error lists the names.
    pub fn named(name: &str) -> Result<Course, ExperimentError> {
        if let Some(c) = Course::built_in().into_iter().find(|c| c.name == name) {
            return Ok(c);
        }
        if let Some(seed) = name.strip_prefix("random:") {
            let seed: u64 = seed.parse().map_err(|_| ExperimentError::config("course", format!("'{name}': random:SEED takes a non-negative whole number, not '{seed}'")))?;
            if super::SeedSet::of(seed) == super::SeedSet::Evaluation {
                return Err(ExperimentError::config(
                    "course",
                    format!("'{name}': {seed} is a held-out evaluation seed ({}..{}), whose courses only `quadgait reproduce`'s report runs; pick another", super::EVALUATION_SEEDS.start, super::EVALUATION_SEEDS.end),
                ));
            }
            return Ok(Course::random(seed));
        }
        let names: Vec<String> = Course::built_in().into_iter().map(|c| c.name).collect();
        let terrain: TerrainSpec = name.parse().map_err(|e| ExperimentError::config("course", format!("'{name}' is not a course ({e}); built in: {}, or random:SEED", names.join(", "))))?;
        Course::drawn(terrain)
    }

    /// Where the course ends along x (m): an error if its terrain has no end ([`course_end`]).
    pub fn end(&self) -> Result<f64, ExperimentError> {
        course_end(&self.terrain)
    }

    /// The command at `x` (m along x), `drawn` being the run's speed on a course that draws one.
    pub fn speed_at(&self, x: f64, drawn: f64) -> f64 {
        match &self.speeds {
            SpeedPlan::Drawn => drawn,
            SpeedPlan::Profile(steps) => steps.iter().take_while(|s| s.from <= x).last().map_or(steps[0].speed, |s| s.speed),
        }
    }

    /// True if the course draws a speed per run.
    pub fn draws_speeds(&self) -> bool {
        self.speeds == SpeedPlan::Drawn
    }

    /// Reads a course file ([`Course::from_toml_str`]); the course is named by the file's stem.
    pub fn from_toml_file(path: &std::path::Path) -> Result<Course, ExperimentError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| ExperimentError::File { file: file.clone(), reason: format!("cannot read: {e}") })?;
        let name = path.file_stem().map_or_else(|| "course".into(), |s| s.to_string_lossy().into_owned());
        Course::from_toml_str(&text, &file, &name)
    }

    /// Parses a course from TOML; errors name `file`, the line and the field.
    ///
    /// ```toml
    /// [[section]]          # in order along x from the start; level ground before and after
    /// length = 4.0         # m along x, 0.5 to 100
    /// incline = 0.0        # deg, positive uphill, within ±45 (default 0)
    /// friction = 0.4       # optional: μ of this section (else the simulator's, 0.8)
    ///
    /// [[section]]
    /// length = 6.0
    /// incline = 10.0
    ///
    /// [[speed]]            # optional: the command along the course, from x = 0 on; without
    /// from = 0.0           # any, each run draws its speed (0.3 to 2.7 m/s)
    /// speed = 0.5
    ///
    /// [[speed]]
    /// from = 4.0
    /// speed = 2.0
    /// ```
    pub fn from_toml_str(text: &str, file: &str, name: &str) -> Result<Course, ExperimentError> {
        let raw: RawCourse = toml::from_str(text).map_err(|e| ExperimentError::File { file: file.into(), reason: e.to_string().trim().replace('\n', " ") })?;
        let line = |span: std::ops::Range<usize>| text[..span.start.min(text.len())].matches('\n').count() + 1;
        let at = |span: std::ops::Range<usize>, field: String, reason: String| ExperimentError::File { file: file.into(), reason: format!("line {}: {field}: {reason}", line(span)) };
        if raw.section.is_empty() {
            return Err(ExperimentError::File { file: file.into(), reason: "section: a course needs at least one [[section]]".into() });
        }
        let mut list = Vec::new();
        for (i, s) in raw.section.iter().enumerate() {
            let section = Section { length: *s.length.get_ref(), deg: s.incline.as_ref().map_or(0.0, |v| *v.get_ref()), mu: s.friction.as_ref().map(|v| *v.get_ref()) };
            // Check one section at a time, so that the error points at its line.
            Sections::new(&[section]).map_err(|reason| {
                let field = reason.split(':').next().unwrap_or("").replace("sections[0].", "");
                let span = match field.as_str() {
                    "incline" => s.incline.as_ref().map_or(s.length.span(), |v| v.span()),
                    "friction" => s.friction.as_ref().map_or(s.length.span(), |v| v.span()),
                    _ => s.length.span(),
                };
                at(span, format!("section[{i}].{field}"), reason.split_once(": ").map_or(reason.clone(), |(_, r)| r.to_string()))
            })?;
            list.push(section);
        }
        let terrain = TerrainSpec::Sections(Sections::new(&list).map_err(|reason| ExperimentError::File { file: file.into(), reason })?);
        let speeds = if raw.speed.is_empty() {
            SpeedPlan::Drawn
        } else {
            let mut steps: Vec<SpeedStep> = Vec::new();
            for (i, s) in raw.speed.iter().enumerate() {
                let (from, speed) = (*s.from.get_ref(), *s.speed.get_ref());
                if !(speed.is_finite() && (COURSE_SPEEDS.0..=COURSE_SPEEDS.1).contains(&speed)) {
                    return Err(at(s.speed.span(), format!("speed[{i}].speed"), format!("{speed} m/s is outside [{}, {}] (the speeds a map is swept over)", COURSE_SPEEDS.0, COURSE_SPEEDS.1)));
                }
                let first = i == 0 && from != 0.0;
                if first || !from.is_finite() || steps.last().is_some_and(|p| from <= p.from) {
                    let reason = if first { format!("the first step starts at {from} m, not 0") } else { format!("{from} m does not come after the previous step's start") };
                    return Err(at(s.from.span(), format!("speed[{i}].from"), reason));
                }
                steps.push(SpeedStep { from, speed });
            }
            SpeedPlan::Profile(steps)
        };
        Ok(Course { name: name.to_string(), terrain, speeds })
    }
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSection {
    length: toml::Spanned<f64>,
    incline: Option<toml::Spanned<f64>>,
    friction: Option<toml::Spanned<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStep {
    from: toml::Spanned<f64>,
    speed: toml::Spanned<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCourse {
    #[serde(default)]
    section: Vec<RawSection>,
    #[serde(default)]
    speed: Vec<RawStep>,
}

/// Where `course` ends along x (m): an error naming the field if the terrain has no end (is not a course).
pub fn course_end(course: &TerrainSpec) -> Result<f64, ExperimentError> {
    Terrain::new(course).course_end().ok_or_else(|| {
        let valid: Vec<String> = Course::built_in().into_iter().map(|c| c.name).collect();
        ExperimentError::config("course", format!("'{course}' is not a course (it has no end); valid: {}, or sections:LEN/DEG[/MU],…", valid.join(", ")))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_built_in_courses_have_ends_and_the_profile_steps_along_x() {
        let names: Vec<String> = Course::built_in().into_iter().map(|c| c.name).collect();
        assert_eq!(names, ["flat-slope", "continuous-slope", "up-down", "speed-profile", "downhill-first", "friction-change"]);
        let p = Course::speed_profile();
        assert_eq!(p.end().unwrap(), 24.0);
        assert_eq!((p.speed_at(0.0, 9.0), p.speed_at(2.99, 9.0), p.speed_at(3.0, 9.0), p.speed_at(20.0, 9.0)), (0.5, 0.5, 2.5, 1.0));
        assert_eq!(Course::downhill_first().speed_at(5.0, 1.3), 1.3, "a drawn course commands the run's speed");
        assert_eq!(Course::named("up-down").unwrap().terrain, TerrainSpec::UP_DOWN);
        assert_eq!(Course::named("sections:4/0,5/8").unwrap().end().unwrap(), 9.0);
        let err = Course::named("slope:10").unwrap_err().to_string();
        assert!(err.contains("no end") && err.contains("speed-profile"), "{err}");
        assert!(Course::named("mud").unwrap_err().to_string().contains("built in: flat-slope"));
    }

    const GOOD: &str = "[[section]]\nlength = 4.0\n\n[[section]]\nlength = 6.0\nincline = -10.0\nfriction = 0.4\n\n[[speed]]\nfrom = 0.0\nspeed = 0.5\n\n[[speed]]\nfrom = 4.0\nspeed = 2.0\n";

    #[test]
    fn a_course_file_gives_its_sections_and_profile() {
        let c = Course::from_toml_str(GOOD, "hill.toml", "hill").unwrap();
        assert_eq!(c.terrain.to_string(), "sections:4/0,6/-10/0.4");
        assert_eq!(c.speeds, SpeedPlan::Profile(vec![SpeedStep { from: 0.0, speed: 0.5 }, SpeedStep { from: 4.0, speed: 2.0 }]));
        let drawn = Course::from_toml_str("[[section]]\nlength = 5\nincline = 3\n", "f.toml", "f").unwrap();
        assert!(drawn.draws_speeds());
    }

    #[test]
    fn a_malformed_course_file_is_refused_with_its_line_and_field() {
        let err = |text: &str| Course::from_toml_str(text, "c.toml", "c").unwrap_err().to_string();
        let e = err(&GOOD.replace("incline = -10.0", "incline = -60.0"));
        assert!(e.contains("c.toml") && e.contains("line 6") && e.contains("section[1].incline") && e.contains("-60°"), "{e}");
        let e = err(&GOOD.replace("speed = 2.0", "speed = 3.5"));
        assert!(e.contains("line 15") && e.contains("speed[1].speed: 3.5 m/s is outside [0.3, 2.7]"), "{e}");
        let e = err(&GOOD.replace("from = 4.0", "from = 0.0"));
        assert!(e.contains("line 14") && e.contains("speed[1].from"), "{e}");
        let e = err(&GOOD.replace("from = 0.0", "from = 1.0"));
        assert!(e.contains("the first step starts at 1 m"), "{e}");
        let e = err(&GOOD.replace("friction", "grip"));
        assert!(e.contains("c.toml") && e.contains("line 7") && e.contains("grip"), "{e}");
        let e = err("[[speed]]\nfrom = 0.0\nspeed = 1.0\n");
        assert!(e.contains("at least one [[section]]"), "{e}");
        let e = err("[[section]]\nlength = 0.1\n");
        assert!(e.contains("line 2") && e.contains("section[0].length: 0.1 m is outside [0.5, 100]"), "{e}");
    }

    #[test]
    fn a_random_course_is_a_valid_course_its_seed_repeats() {
        let mut profiles = std::collections::BTreeSet::new();
        for seed in 0..200 {
            let c = Course::random(seed);
            assert_eq!(c, Course::random(seed), "a seed gives its course again");
            assert_eq!(Course::named(&format!("random:{seed}")).unwrap(), c);
            let end = c.end().unwrap();
            let TerrainSpec::Sections(ref list) = c.terrain else { panic!("{:?}", c.terrain) };
            let list = list.as_slice();
            assert!((3..=6).contains(&list.len()), "{list:?}");
            assert_eq!((list[0].length, list[0].deg), (2.0, 0.0));
            for s in &list[1..] {
                assert!((2.0..=8.0).contains(&s.length) && s.deg.abs() <= 12.0 && s.mu.is_none_or(|mu| (0.35..=0.6).contains(&mu)), "{s:?}");
            }
            let SpeedPlan::Profile(ref steps) = c.speeds else { panic!() };
            assert!((1..=3).contains(&steps.len()) && steps[0].from == 0.0);
            assert!(steps.windows(2).all(|w| w[0].from < w[1].from) && steps.iter().all(|s| s.from <= end - 3.0 + 1e-9));
            assert!(steps.iter().all(|s| (COURSE_SPEEDS.0..=COURSE_SPEEDS.1).contains(&s.speed)));
            profiles.insert(format!("{:?}", c.terrain));
        }
        assert!(profiles.len() > 190, "seeds give different courses");
        let err = Course::named("random:x").unwrap_err().to_string();
        assert!(err.contains("random:SEED"), "{err}");
        let held_out = super::super::EVALUATION_SEEDS.start + 7;
        let err = Course::named(&format!("random:{held_out}")).unwrap_err().to_string();
        assert!(err.contains("course") && err.contains("held-out evaluation seed"), "{err}");
    }
}
