//! The strategy comparison as files: its table beside the paper's Table I (Markdown, CSV), every run
//! (JSON), its journal (resumable), and the course figure; and the orderings of Table I checked on a table.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use quadgait_experiments::findings::Finding;
use quadgait_experiments::strategy::{figure_run, strategy_result, ComparisonStatistics, CourseOutcome, Estimate, Method, StrategyMaps, StrategyPlan, StrategyResult, TableRow};
use quadgait_experiments::ExperimentError;
use quadgait_gait_core::GaitId;
use quadgait_model::{RobotModel, TerrainSpec};

/// One row of the paper's Table I: method, CoT, STB, successes of 30.
pub type PaperRow = (Method, f64, f64, u32);

/// The paper's Table I (SPEC §8), on its flat-slope course.
pub const PAPER_TABLE: [PaperRow; 8] = [
    (Method::Fixed(GaitId::Trot), 0.383, 0.145, 29),
    (Method::Fixed(GaitId::TrotRun), 0.532, 0.512, 23),
    (Method::Wang { c: 0.5 }, 0.331, 0.220, 29),
    (Method::MultiGait { c: 0.1 }, 0.299, 0.355, 29),
    (Method::MultiGait { c: 0.3 }, 0.316, 0.283, 29),
    (Method::MultiGait { c: 0.5 }, 0.330, 0.118, 30),
    (Method::MultiGait { c: 0.7 }, 0.340, 0.117, 30),
    (Method::MultiGait { c: 0.9 }, 0.344, 0.109, 30),
];

/// The paper's values for a course: Table I on flat-slope, none elsewhere.
pub fn paper_table(course: &TerrainSpec) -> Option<&'static [PaperRow]> {
    (*course == TerrainSpec::FLAT_SLOPE).then_some(&PAPER_TABLE[..])
}

/// The table as Markdown, next to the paper's values where given.
pub fn table_markdown(rows: &[TableRow], paper: Option<&[PaperRow]>) -> String {
    let mut out = String::from("| method | CoT | electrical CoT | STB | success |");
    if paper.is_some() {
        out.push_str(" paper CoT | paper STB | paper success |");
    }
    out.push_str("\n|---|---|---|---|---|");
    if paper.is_some() {
        out.push_str("---|---|---|");
    }
    out.push('\n');
    for r in rows {
        out.push_str(&format!("| {} | {:.3} | {:.3} | {:.3} | {}/{} |", r.method, r.cot, r.cot_electrical, r.stb, r.successes, r.runs));
        if let Some(p) = paper {
            match p.iter().find(|(method, ..)| *method == r.method) {
                Some((_, cot, stb, succ)) => out.push_str(&format!(" {cot:.3} | {stb:.3} | {succ}/30 |")),
                None => out.push_str(" | | |"),
            }
        }
        out.push('\n');
    }
    out
}

fn ci(e: &Estimate, digits: usize) -> String {
    format!("{:.d$} [{:.d$}, {:.d$}]", e.mean, e.low, e.high, d = digits)
}

/// The statistics as Markdown: each method's means with their 95 % intervals (bootstrap over runs;
/// Wilson for the success rate), then the strategy against each baseline on J_e over the same runs.
pub fn statistics_markdown(s: &ComparisonStatistics) -> String {
    let mut out = format!("| method | success [95 % CI] | CoT [95 % CI] | STB [95 % CI] | J_e (c = {}) [95 % CI] |\n|---|---|---|---|---|\n", s.c);
    for m in &s.methods {
        out.push_str(&format!("| {} | {}/{} [{:.2}, {:.2}] | {} | {} | {} |\n", m.method, m.successes, m.runs, m.success.low, m.success.high, ci(&m.cot, 3), ci(&m.stb, 3), ci(&m.j_e, 3)));
    }
    if let Some(strategy) = s.strategy {
        out.push_str(&format!(
            "\n{strategy} against each baseline, run by run on the same speeds and seeds (J_e, c = {}; lower is better; significant: the 95 % bootstrap interval of the mean difference excludes 0):\n\n| baseline | {strategy} wins | ties | baseline wins | mean ΔJ_e [95 % CI] | sign test p | significant |\n|---|---|---|---|---|---|---|\n",
            s.c
        ));
        for b in &s.baselines {
            out.push_str(&format!(
                "| {} | {}/{} | {} | {} | {:+.3} [{:+.3}, {:+.3}] | {} | {} |\n",
                b.baseline,
                b.strategy_wins,
                b.runs,
                b.ties,
                b.baseline_wins,
                b.difference.mean,
                b.difference.low,
                b.difference.high,
                if b.sign_test_p < 1e-3 { format!("{:.1e}", b.sign_test_p) } else { format!("{:.3}", b.sign_test_p) },
                match (b.significant, b.difference.mean < 0.0) {
                    (true, true) => "yes, lower",
                    (true, false) => "yes, higher",
                    (false, _) => "no",
                }
            ));
        }
    }
    out
}

/// The orderings of Table I (SPEC §8), as they come out in `rows`.
pub fn table_orderings(rows: &[TableRow]) -> Vec<Finding> {
    let get = |method: Method| rows.iter().find(|r| r.method == method);
    let ours: Vec<&TableRow> = [0.1, 0.3, 0.5, 0.7, 0.9].iter().filter_map(|&c| get(Method::MultiGait { c })).collect();
    let mut out = Vec::new();
    if ours.len() == 5 {
        let cots: Vec<String> = ours.iter().map(|r| format!("{:.3}", r.cot)).collect();
        let stbs: Vec<String> = ours.iter().map(|r| format!("{:.3}", r.stb)).collect();
        out.push(Finding { claim: "CoT rises with c", holds: ours.windows(2).all(|w| w[1].cot >= w[0].cot - 1e-9), evidence: format!("multi-gait c = 0.1 … 0.9: {}", cots.join(", ")) });
        out.push(Finding { claim: "STB falls with c", holds: ours.windows(2).all(|w| w[1].stb <= w[0].stb + 1e-9), evidence: format!("multi-gait c = 0.1 … 0.9: {}", stbs.join(", ")) });
    }
    if let (Some(best), Some(c1)) = (rows.iter().min_by(|a, b| a.cot.total_cmp(&b.cot)), get(Method::MultiGait { c: 0.1 })) {
        // Ties count: the claim holds if nothing is strictly more efficient.
        out.push(Finding { claim: "multi-gait c=0.1 is the most efficient", holds: c1.cot <= best.cot + 1e-9, evidence: format!("lowest CoT: {} {:.3}; multi-gait c=0.1 {:.3}", best.method, best.cot, c1.cot) });
    }
    let high: Vec<&TableRow> = rows.iter().filter(|r| matches!(r.method, Method::MultiGait { c } if c >= 0.5)).collect();
    if let Some(most_stable) = rows.iter().min_by(|a, b| a.stb.total_cmp(&b.stb)) {
        let never_fail = high.iter().all(|r| r.successes == r.runs);
        let stable = high.iter().any(|r| r.stb <= most_stable.stb + 1e-9);
        let succ: Vec<String> = high.iter().map(|r| format!("{} {}/{}", r.method, r.successes, r.runs)).collect();
        out.push(Finding {
            claim: "multi-gait with c ≥ 0.5 is the most stable and never fails",
            holds: never_fail && stable,
            evidence: format!("lowest STB: {} {:.3}; {}", most_stable.method, most_stable.stb, succ.join(", ")),
        });
    }
    if let Some(worst) = rows.iter().min_by_key(|r| r.successes) {
        let tied: Vec<Method> = rows.iter().filter(|r| r.successes == worst.successes).map(|r| r.method).collect();
        let any_failed = worst.successes < worst.runs;
        let names: Vec<String> = tied.iter().map(Method::to_string).collect();
        out.push(Finding {
            claim: "fixed trot-run fails most",
            holds: any_failed && tied.contains(&Method::Fixed(GaitId::TrotRun)),
            evidence: if any_failed {
                format!("fewest successes ({}/{}): {}", worst.successes, worst.runs, names.join(", "))
            } else {
                format!("no method failed ({}/{} each)", worst.successes, worst.runs)
            },
        });
    }
    out
}

/// Runs the comparison of `methods` on the plan's course and writes, into `out`, `<name>.runs.jsonl`
/// (each run as it ends; an interrupted experiment resumes from it), `<name>.md`, `.csv`, `.json` (the
/// table and every run) and `<name>.png`/`.svg` (one run per method at the speed nearest 1.5 m/s),
/// `<name>` being the course's name.
pub fn strategy_experiment(model: &RobotModel, maps: &StrategyMaps, methods: &[Method], plan: &StrategyPlan, out: &Path, stop: &AtomicBool) -> Result<StrategyResult, ExperimentError> {
    let course = plan.course.name.clone();
    let io = |source: std::io::Error| ExperimentError::Io { path: out.to_path_buf(), source };
    std::fs::create_dir_all(out).map_err(io)?;
    let journal = out.join(format!("{course}.runs.jsonl"));
    let result = strategy_result(model, maps, methods, plan, stop, Some(journal.as_path()))?;
    let paper = if methods == Method::TABLE_I { paper_table(&plan.course.terrain) } else { None };
    std::fs::write(out.join(format!("{course}.md")), table_markdown(&result.table, paper) + "\n" + &statistics_markdown(&result.statistics)).map_err(io)?;
    let mut csv = String::from("method,cot,stb,successes,runs\n");
    for r in &result.table {
        csv.push_str(&format!("{},{:.6},{:.6},{},{}\n", r.method, r.cot, r.stb, r.successes, r.runs));
    }
    std::fs::write(out.join(format!("{course}.csv")), csv).map_err(io)?;
    std::fs::write(out.join(format!("{course}.json")), serde_json::to_string_pretty(&result).expect("serialisable") + "\n").map_err(io)?;
    // The figure: every method's run at the speed nearest 1.5 m/s (runs are ordered by method, then speed).
    let pick = figure_run(&result.speeds);
    let methods = result.table.len();
    let chosen: Vec<&CourseOutcome> = (0..methods).map(|m| &result.runs[m * result.speeds.len() + pick]).collect();
    for ext in ["png", "svg"] {
        let title = format!("{course} at {:.2} m/s", result.speeds[pick]);
        let path = out.join(format!("{course}.{ext}"));
        crate::plot::course_figure(&plan.course.terrain, &chosen, &path, &title).map_err(|e| ExperimentError::Io { path: path.clone(), source: std::io::Error::other(e.reason) })?;
    }
    Ok(result)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(method: Method, cot: f64, stb: f64, successes: usize) -> TableRow {
        TableRow { method, cot, cot_electrical: 0.0, stb, successes, runs: 30, switches: 0.0, transition_time: 0.0, selector: Default::default() }
    }

    /// Table I as the paper has it in spirit: CoT rising and STB falling with c, c = 0.1 the cheapest,
    /// c ≥ 0.5 the most stable and never failing, trot-run failing most.
    fn paper_like() -> Vec<TableRow> {
        let mut rows = vec![row(Method::Fixed(GaitId::Trot), 0.40, 0.12, 29), row(Method::Fixed(GaitId::TrotRun), 0.50, 0.50, 20), row(Method::Wang { c: 0.5 }, 0.32, 0.22, 29)];
        for (c, cot, stb) in [(0.1, 0.30, 0.30), (0.3, 0.31, 0.25), (0.5, 0.32, 0.20), (0.7, 0.33, 0.15), (0.9, 0.34, 0.10)] {
            rows.push(row(Method::MultiGait { c }, cot, stb, if c < 0.5 { 29 } else { 30 }));
        }
        rows
    }

    #[test]
    fn the_table_i_orderings_on_tables_built_to_answer_each() {
        let holds = |rows: &[TableRow]| table_orderings(rows).iter().map(|f| f.holds).collect::<Vec<bool>>();
        assert_eq!(holds(&paper_like()), [true, true, true, true, true]);
        // c = 0.9 cheaper than c = 0.7, trot the cheapest method, c = 0.7 failing once, trot failing most.
        let mut rows = paper_like();
        rows[7].cot = 0.325;
        rows[0].cot = 0.25;
        rows[6].successes = 29;
        rows[0].successes = 15;
        let found = table_orderings(&rows);
        assert_eq!(found.iter().map(|f| f.holds).collect::<Vec<bool>>(), [false, true, false, false, false]);
        assert!(found[2].evidence.contains("lowest CoT: trot 0.250"), "{}", found[2].evidence);
        assert!(found[4].evidence.contains("fewest successes (15/30): trot"), "{}", found[4].evidence);
        // Nobody failing: "trot-run fails most" cannot hold, and says why.
        let all_up: Vec<TableRow> = paper_like().into_iter().map(|r| TableRow { successes: 30, ..r }).collect();
        let found = table_orderings(&all_up);
        assert!(!found[4].holds && found[4].evidence.contains("no method failed"), "{}", found[4].evidence);
    }
}
