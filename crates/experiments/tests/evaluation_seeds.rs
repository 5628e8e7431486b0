//! The held-out evaluation seeds are `quadgait reproduce`'s report's alone: no other study names them.
//! Every source file of the workspace (Rust and Python) is read; the evaluation set's names, and
//! numbers inside its range, may appear only where the set is defined and enforced and in
//! `reproduce`'s own files. (At run time `run_strategy` refuses a development plan that reaches the
//! set, and `Course::named` its random courses: tested beside them.)

use std::path::{Path, PathBuf};

use quadgait_experiments::strategy::EVALUATION_SEEDS;

/// Where the evaluation set may be named: its definition, the checks that refuse it and their tests,
/// the re-export, and `reproduce` (its stages, its configuration, its command and their tests).
const ALLOWED: [&str; 11] = [
    "crates/experiments/src/strategy/seeds.rs",
    "crates/experiments/src/strategy/mod.rs",
    "crates/experiments/src/strategy/course.rs",
    "crates/experiments/tests/evaluation_seeds.rs",
    "crates/experiments/tests/strategy.rs",
    "python/tests/test_sweep.py",
    "crates/report/src/reproduce.rs",
    "crates/report/src/reproduce_strategy.rs",
    "crates/report/src/reproduce_setup.rs",
    "crates/cli/src/commands/reproduce.rs",
    "crates/cli/tests/reproduce_commands.rs",
];

/// The names that select the evaluation set.
const NAMES: [&str; 5] = ["SeedSet::Evaluation", "EVALUATION_SEED", "evaluation_family", "EVALUATION_FAMILY", "Evaluation =>"];

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().unwrap()
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        if path.is_dir() {
            if !matches!(name.as_str(), "target" | ".git" | "out" | "__pycache__" | ".venv") && !name.starts_with('.') {
                sources(&path, out);
            }
        } else if name.ends_with(".rs") || name.ends_with(".py") {
            out.push(path);
        }
    }
}

/// Whole numbers (digits, `_` allowed inside) in `line`.
fn numbers(line: &str) -> Vec<u64> {
    let mut found = Vec::new();
    let mut digits = String::new();
    let mut previous = ' ';
    for c in line.chars().chain([' ']) {
        if c.is_ascii_digit() || (c == '_' && !digits.is_empty()) {
            if digits.is_empty() && (previous.is_alphanumeric() || previous == '.') {
                previous = c;
                continue;
            }
            if c != '_' {
                digits.push(c);
            }
        } else {
            if !digits.is_empty() && c != '.' {
                found.extend(digits.parse::<u64>().ok());
            }
            digits.clear();
        }
        previous = c;
    }
    found
}

/// Every use of the evaluation set outside [`ALLOWED`]: `file:line: text`.
fn uses_outside(root: &Path) -> Vec<String> {
    let mut files = Vec::new();
    for dir in ["crates", "python", "scripts", "tests"] {
        if root.join(dir).is_dir() {
            sources(&root.join(dir), &mut files);
        }
    }
    let mut found = Vec::new();
    for file in files {
        let relative = file.strip_prefix(root).unwrap().to_string_lossy().replace('\\', "/");
        if ALLOWED.contains(&relative.as_str()) {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap_or_default();
        for (i, line) in text.lines().enumerate() {
            let named = NAMES.iter().any(|n| line.contains(n));
            let seeded = numbers(line).into_iter().any(|n| EVALUATION_SEEDS.contains(&n));
            if named || seeded {
                found.push(format!("{relative}:{}: {}", i + 1, line.trim()));
            }
        }
    }
    found
}

#[test]
fn only_reproduce_names_the_held_out_evaluation_seeds() {
    let root = workspace();
    let found = uses_outside(&root);
    assert!(found.is_empty(), "the held-out evaluation seeds are used outside `quadgait reproduce`'s report:\n{}", found.join("\n"));
}

#[test]
fn the_scan_finds_a_study_that_uses_them() {
    // A study elsewhere that took the evaluation set, by name or by number, is found.
    let root = std::env::temp_dir().join(format!("quadgait-seed-scan-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(root.join("crates/experiments/src")).unwrap();
    std::fs::write(root.join("crates/experiments/src/tuning.rs"), "let plan = StrategyPlan { seed: 0, seeds: SeedSet::Evaluation, ..base };\n").unwrap();
    std::fs::create_dir_all(root.join("python/tests")).unwrap();
    std::fs::write(root.join("python/tests/test_tune.py"), "run_strategy(m, seed=7_340_007)\nx = 0.7340000\n").unwrap();
    let found = uses_outside(&root);
    let _ = std::fs::remove_dir_all(&root);
    assert_eq!(found.len(), 2, "{found:?}");
    assert!(found[0].contains("tuning.rs:1") || found[1].contains("tuning.rs:1"), "{found:?}");
    assert!(found.iter().any(|f| f.contains("test_tune.py:1")), "{found:?}");
    assert_eq!(numbers("a 7_345_000, b7340000 and 0.7340000 or 42"), vec![7_345_000, 42]);
}
