//! Fuzzing of everything quadgait reads from a user's files: the URDF loader, the sweep TOML parser,
//! the map file loader and the results-file reader (with the map built from it). Each target starts
//! from a valid file and applies random edits (deletions, insertions of hostile tokens, numbers turned
//! into NaN, infinities, negatives or huge values, lines duplicated, the file cut short), plus plain
//! random text. The property: a clear `Err` or a valid value, never a panic, a hang or a huge
//! allocation. CI runs a bounded number of cases; a long run:
//! `PROPTEST_CASES=20000 cargo test --profile ci -p quadgait-tests --test fuzz_inputs`.
//! Any failure found becomes a case in `regressions` below.

use std::path::{Path, PathBuf};

use quadgait_gait_core::GaitMap;
use quadgait_experiments::sweep_maps::maps_of_sweep;
use quadgait_experiments::sweep::{read_results, SweepConfig, SweepHeader, SweepRow, RESULTS_FILE};
use proptest::prelude::*;
use quadgait_model::RobotModel;

/// One random edit of a text.
#[derive(Clone, Debug)]
enum Edit {
    /// Delete `len` characters at a fraction of the text.
    Delete(f64, usize),
    /// Insert a token at a fraction of the text.
    Insert(f64, String),
    /// Replace the n-th number of the text.
    Number(usize, String),
    /// Duplicate the line at a fraction of the text.
    DuplicateLine(f64),
    /// Cut the text at a fraction.
    Truncate(f64),
}

const HOSTILE: &[&str] = &[
    "<", ">", "/>", "\"", "'", "=", "<link name=\"base\"/>", "<joint name=\"x\" type=\"revolute\">", "</robot>", "<!--",
    "&amp;", "&bogus;", "[", "]", "{", "}", ",", ":", "\n", "=\"\"", "[[", "]]", "#", "\\u0000", "\u{0}", "é", "∞",
    "NaN", "inf", "-inf", "1e309", "-0", "null", "true", "\"trot\"", "\"gallop\"", "\"slope:90\"", "speeds = []",
];
const NUMBERS: &[&str] = &["NaN", "nan", "inf", "-inf", "-1", "0", "-0", "1e308", "1e-308", "4294967296", "18446744073709551616", "1e400", "0.0000001", "-1e-300", "abc", ""];

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (0.0..1.0, 1usize..40).prop_map(|(at, n)| Edit::Delete(at, n)),
        (0.0..1.0, prop::sample::select(HOSTILE)).prop_map(|(at, t)| Edit::Insert(at, t.to_string())),
        (0.0..1.0, any::<char>()).prop_map(|(at, c)| Edit::Insert(at, c.to_string())),
        (0usize..400, prop::sample::select(NUMBERS)).prop_map(|(n, v)| Edit::Number(n, v.to_string())),
        (0usize..400, any::<f64>()).prop_map(|(n, v)| Edit::Number(n, format!("{v:e}"))),
        (0.0..1.0f64).prop_map(Edit::DuplicateLine),
        (0.0..1.0f64).prop_map(Edit::Truncate),
    ]
}

fn char_index(text: &str, at: f64) -> usize {
    let n = text.chars().count();
    let i = ((n as f64) * at) as usize;
    text.char_indices().nth(i.min(n)).map_or(text.len(), |(b, _)| b)
}

/// Byte ranges of the numbers in `text`.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts = bytes[i].is_ascii_digit() || (bytes[i] == b'-' && bytes.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts && (i == 0 || !bytes[i - 1].is_ascii_alphanumeric()) {
            let s = i;
            i += 1;
            while i < bytes.len() && (bytes[i].is_ascii_digit() || matches!(bytes[i], b'.' | b'e' | b'E' | b'-' | b'+')) {
                i += 1;
            }
            out.push((s, i));
        } else {
            i += 1;
        }
    }
    out
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut t = text.to_string();
    for e in edits {
        match e {
            Edit::Delete(at, n) => {
                let s = char_index(&t, *at);
                let end = t[s..].char_indices().nth(*n).map_or(t.len(), |(b, _)| s + b);
                t.replace_range(s..end, "");
            }
            Edit::Insert(at, token) => {
                let s = char_index(&t, *at);
                t.insert_str(s, token);
            }
            Edit::Number(n, value) => {
                let found = numbers(&t);
                if !found.is_empty() {
                    let (s, e) = found[n % found.len()];
                    t.replace_range(s..e, value);
                }
            }
            Edit::DuplicateLine(at) => {
                let s = char_index(&t, *at);
                let start = t[..s].rfind('\n').map_or(0, |i| i + 1);
                let end = t[s..].find('\n').map_or(t.len(), |i| s + i + 1);
                let line = t[start..end].to_string();
                t.insert_str(start, &line);
            }
            Edit::Truncate(at) => {
                let s = char_index(&t, *at);
                t.truncate(s);
            }
        }
    }
    t
}

fn cases(default: u32) -> ProptestConfig {
    let cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(default);
    ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() }
}

fn go2_urdf() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/models/go2/go2.urdf")).unwrap()
}

fn load_urdf(text: &str) {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/models/go2"));
    if let Ok(model) = RobotModel::from_urdf_str(text, dir, Path::new("fuzz.urdf")) {
        let m = model.total_mass();
        assert!(m.is_finite() && m > 0.0, "an accepted model has a finite positive mass, not {m}");
        assert!(model.effort_limits().iter().all(|e| e.is_finite() && *e > 0.0), "accepted effort limits are finite and positive");
    }
}

fn sweep_toml() -> &'static str {
    "speeds = [0.5, 1.0, 1.5]\ngaits = [\"walk\", \"trot\", \"trot-run\"]\nterrains = [\"flat\", \"slope:12\"]\nrepetitions = 2\nduration = 4.0\nseed = 7\n"
}

/// The other form of the speeds: a range.
fn sweep_range_toml() -> &'static str {
    "speed_min = 0.5\nspeed_max = 2.5\nspeed_step = 0.1\ngaits = [\"bound\", \"run\"]\nterrains = [\"flat-slope:flat=3\"]\n"
}

fn parse_toml(text: &str) {
    if let Ok(config) = SweepConfig::from_toml_str(text, "fuzz.toml") {
        assert!(config.validate().is_ok());
        assert!(config.speeds.iter().all(|v| v.is_finite()));
        assert!(config.duration.is_finite() && config.duration > 0.0);
        let _ = config.trials();
    }
}

fn map_json() -> String {
    r#"{"speeds":[0.5,1.0,1.5],"entries":[{"terrain":"flat","c":0.5,"gaits":["walk","trot","trot-run"]},{"terrain":"slope","c":0.5,"gaits":["trot","trot","trot"]}]}"#.into()
}

fn load_map(text: &str) {
    if let Ok(map) = serde_json::from_str::<GaitMap>(text) {
        // An accepted map answers every lookup of its own rows.
        for terrain in map.terrains().collect::<Vec<_>>() {
            for c in map.coefficients(terrain).collect::<Vec<_>>() {
                for v in [0.0, 0.7, 9.0, f64::NAN] {
                    let _ = map.lookup(terrain, c, v);
                }
            }
        }
    }
}

fn results_text() -> String {
    let config = SweepConfig { speeds: vec![0.5, 1.5], gaits: vec![quadgait_gait_core::GaitId::Trot], terrains: vec![quadgait_model::TerrainSpec::Flat], repetitions: 1, duration: 2.0, seed: 0, actuators: quadgait_sim_rapier::Actuators::Go2, state: quadgait_experiments::StateSource::Estimated, settings: Default::default() };
    let mut text = serde_json::to_string(&SweepHeader::new(&config)).unwrap() + "\n";
    for key in config.trials() {
        let row = SweepRow {
            key,
            success: true,
            fall_reason: None,
            mean_speed: 0.9,
            distance: 1.8,
            cot: 0.42,
            stb: 0.31,
            energy: 120.0,
            cot_electrical: Some(0.9),
            electrical_energy: Some(260.0),
            joint_speed_peak: Some([1.0, 10.0, 12.0]),
            velocity_rmse: Some(0.02),
            stride_cot_median: Some(0.4),
            strides: 4,
            sim_time: 2.0,
            wall_time: 0.1,
            mpc_failures: 0,
            saturated_ticks: 3,
        };
        text += &(serde_json::to_string(&row).unwrap() + "\n");
    }
    text
}

/// A temporary sweep folder per test thread.
fn sweep_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("quadgait-fuzz-{}-{name}-{:?}", std::process::id(), std::thread::current().id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn read_results_and_map(dir: &Path, text: &str) {
    let path = dir.join(RESULTS_FILE);
    std::fs::write(&path, text).unwrap();
    if let Ok(file) = read_results(&path) {
        assert!(file.valid_len <= text.len() as u64);
    }
    let _ = maps_of_sweep(dir, quadgait_experiments::sweep_maps::Energy::Mechanical);
}

proptest! {
    #![proptest_config(cases(400))]

    #[test]
    fn urdf_loader_never_panics(edits in prop::collection::vec(edit(), 1..8)) {
        load_urdf(&apply(&go2_urdf(), &edits));
    }

    #[test]
    fn sweep_toml_parser_never_panics(range in any::<bool>(), edits in prop::collection::vec(edit(), 1..6)) {
        parse_toml(&apply(if range { sweep_range_toml() } else { sweep_toml() }, &edits));
    }

    #[test]
    fn map_loader_never_panics(edits in prop::collection::vec(edit(), 1..6)) {
        load_map(&apply(&map_json(), &edits));
    }

    #[test]
    fn results_reader_never_panics(edits in prop::collection::vec(edit(), 1..6)) {
        let dir = sweep_dir("results");
        read_results_and_map(&dir, &apply(&results_text(), &edits));
    }

    #[test]
    fn random_text_is_refused_cleanly(text in "\\PC{0,200}") {
        load_urdf(&text);
        parse_toml(&text);
        load_map(&text);
        read_results_and_map(&sweep_dir("random"), &text);
    }
}

/// Inputs the fuzzers found, kept as plain tests.
mod regressions {
    use super::*;

    #[test]
    fn the_seed_files_themselves_are_accepted() {
        assert!(RobotModel::from_urdf_str(&go2_urdf(), Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/models/go2")), Path::new("go2.urdf")).is_ok());
        assert!(SweepConfig::from_toml_str(sweep_toml(), "fuzz.toml").is_ok());
        assert_eq!(SweepConfig::from_toml_str(sweep_range_toml(), "fuzz.toml").unwrap().speeds.len(), 21);
        assert!(serde_json::from_str::<GaitMap>(&map_json()).is_ok());
        let dir = sweep_dir("seed");
        std::fs::write(dir.join(RESULTS_FILE), results_text()).unwrap();
        assert_eq!(read_results(&dir.join(RESULTS_FILE)).unwrap().rows.len(), 2);
        assert!(maps_of_sweep(&dir, quadgait_experiments::sweep_maps::Energy::Electrical).is_ok());
    }

    /// Found by `sweep_toml_parser_never_panics`: a speed range of 10^122 steps overflowed the speed list.
    #[test]
    fn a_speed_range_too_long_for_a_map_is_refused() {
        let text = "speed_min = -7.656111686010085e121\nspeed_max = 2.5\nspeed_step = 0.1\n";
        let e = SweepConfig::from_toml_str(text, "fuzz.toml").unwrap_err().to_string();
        assert!(e.contains("speed_min/speed_max/speed_step") && e.contains("more than the 64 speeds"), "{e}");
        let e = SweepConfig::from_toml_str("speeds = [1.0]\nrepetitions = 4294967295\n", "fuzz.toml").unwrap_err().to_string();
        assert!(e.contains("repetitions") && e.contains("more than 1000000"), "{e}");
    }
}
