//! The paper's findings (SPEC §8) checked against a sweep's data, each with the numbers behind it.

use quadgait_gait_core::{GaitId, GaitMap, TerrainClass};
use quadgait_metrics::{CellMean, MAP_COEFFICIENTS};
use serde::Serialize;

/// One finding of the paper, as quadgait's data answers it.
#[derive(Clone, Debug, Serialize)]
pub struct Finding {
    /// The paper's claim.
    pub claim: &'static str,
    /// True if it holds at (at least three quarters of) the speeds it is about.
    pub holds: bool,
    /// The numbers.
    pub evidence: String,
}

/// A claim holds where at least this share of its speeds agree.
const AGREEMENT: f64 = 0.75;

fn best_at(cells: &[CellMean], terrain: TerrainClass, speed: f64, of: impl Fn(&CellMean) -> f64) -> Option<(GaitId, f64)> {
    cells
        .iter()
        .filter(|c| c.terrain == terrain && (c.speed - speed).abs() < 1e-6)
        .map(|c| (c.gait, of(c)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

fn speeds(cells: &[CellMean], terrain: TerrainClass, keep: impl Fn(f64) -> bool) -> Vec<f64> {
    let mut v: Vec<f64> = cells.iter().filter(|c| c.terrain == terrain && keep(c.speed)).map(|c| c.speed).collect();
    v.sort_by(f64::total_cmp);
    v.dedup_by(|a, b| (*a - *b).abs() < 1e-6);
    v
}

/// "Gait g is best by `metric` at these speeds": the share that agree and the winners listed.
fn winner_claim(cells: &[CellMean], terrain: TerrainClass, gait: GaitId, keep: impl Fn(f64) -> bool, metric: &str, of: impl Fn(&CellMean) -> f64 + Copy) -> (bool, String) {
    let vs = speeds(cells, terrain, keep);
    if vs.is_empty() {
        return (false, "no swept speeds in range".into());
    }
    let mut agree = 0;
    let mut parts = Vec::new();
    for v in &vs {
        if let Some((g, value)) = best_at(cells, terrain, *v, of) {
            agree += usize::from(g == gait);
            parts.push(format!("{v:.1}: {g} {value:.3}"));
        }
    }
    let share = agree as f64 / vs.len() as f64;
    (share >= AGREEMENT, format!("{gait} has the lowest {metric} at {agree} of {} speeds (lowest per speed — {})", vs.len(), parts.join(", ")))
}

/// "The map picks gait g for these c at these speeds".
fn map_claim(map: &GaitMap, terrain: TerrainClass, cs: &[f64], gait: GaitId, keep: impl Fn(f64) -> bool) -> (bool, String) {
    let mut total = 0;
    let mut agree = 0;
    let mut parts = Vec::new();
    for &c in cs {
        let Ok(row) = map.row(terrain, c) else { continue };
        let picked: Vec<String> = map.speeds().iter().zip(row).filter(|(v, _)| keep(**v)).map(|(v, g)| {
            total += 1;
            agree += usize::from(*g == gait);
            format!("{v:.1} {g}")
        }).collect();
        parts.push(format!("c = {c}: {}", picked.join(", ")));
    }
    if total == 0 {
        return (false, "the map has no such rows".into());
    }
    (agree as f64 / total as f64 >= AGREEMENT, format!("{gait} picked in {agree} of {total} cells ({})", parts.join("; ")))
}

/// Every finding of SPEC §8 about the sweep and the maps.
pub fn sweep_findings(cells: &[CellMean], map: &GaitMap) -> Vec<Finding> {
    use GaitId::*;
    use TerrainClass::*;
    let stb = |c: &CellMean| c.stb;
    let cot = |c: &CellMean| c.cot;
    let mut out = Vec::new();
    let mut push = |claim, (holds, evidence): (bool, String)| out.push(Finding { claim, holds, evidence });
    push("trot has the lowest STB on flat", winner_claim(cells, Flat, Trot, |_| true, "STB", stb));
    push("run has the lowest CoT on flat above ~0.7 m/s", winner_claim(cells, Flat, Run, |v| v > 0.7 + 1e-6, "CoT", cot));
    push("on the 12° slope trot is the most stable below ~2.3 m/s", winner_claim(cells, Slope, Trot, |v| v < 2.3 - 1e-6, "STB", stb));
    // "trot-run saves energy at high speed on the slope": against trot, at 1.7 m/s and above.
    let high: Vec<f64> = speeds(cells, Slope, |v| v >= 1.7 - 1e-6);
    let mut saves = 0;
    let mut parts = Vec::new();
    for v in &high {
        let get = |g: GaitId| cells.iter().find(|c| c.terrain == Slope && c.gait == g && (c.speed - v).abs() < 1e-6).map(|c| c.cot);
        if let (Some(tr), Some(t)) = (get(TrotRun), get(Trot)) {
            saves += usize::from(tr < t);
            parts.push(format!("{v:.1}: trot-run {tr:.3} vs trot {t:.3}"));
        }
    }
    let n = parts.len().max(1);
    push(
        "on the slope trot-run saves energy at high speed",
        (saves as f64 / n as f64 >= AGREEMENT, format!("trot-run's CoT is below trot's at {saves} of {} speeds ≥ 1.7 m/s ({})", parts.len(), parts.join(", "))),
    );
    let low = |v: f64| v <= 0.9 + 1e-6;
    let (flat_ok, flat_ev) = map_claim(map, Flat, &MAP_COEFFICIENTS, Trot, low);
    let (slope_ok, slope_ev) = map_claim(map, Slope, &MAP_COEFFICIENTS, Trot, low);
    push("the map picks trot at low speed (≤ 0.9 m/s) for every c", (flat_ok && slope_ok, format!("flat: {flat_ev}. slope: {slope_ev}")));
    push("the map picks run on flat at ≥ 1.1 m/s for c ≤ 0.3", map_claim(map, Flat, &[0.1, 0.3], Run, |v| v >= 1.1 - 1e-6));
    push("the map picks trot-run on the slope at high speed", map_claim(map, Slope, &MAP_COEFFICIENTS, TrotRun, |v| v >= 1.7 - 1e-6));
    out
}

/// The findings as a Markdown list.
pub fn findings_markdown(findings: &[Finding]) -> String {
    findings
        .iter()
        .map(|f| format!("- **{}** — {}: {}\n", f.claim, if f.holds { "holds" } else { "does not hold" }, f.evidence))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(terrain: TerrainClass, gait: GaitId, speed: f64, cot: f64, stb: f64) -> CellMean {
        CellMean { terrain, gait, speed, cot, stb, trials: 1, failures: 0 }
    }

    #[test]
    fn a_claim_holds_where_the_data_agrees() {
        use GaitId::*;
        use TerrainClass::*;
        let cells = vec![
            cell(Flat, Trot, 0.5, 0.3, 0.1),
            cell(Flat, Run, 0.5, 0.6, 0.5),
            cell(Flat, Trot, 1.5, 0.5, 0.2),
            cell(Flat, Run, 1.5, 0.2, 0.5),
        ];
        let (holds, evidence) = winner_claim(&cells, Flat, Trot, |_| true, "STB", |c| c.stb);
        assert!(holds, "{evidence}");
        let (holds, _) = winner_claim(&cells, Flat, Run, |v| v > 0.7, "CoT", |c| c.cot);
        assert!(holds);
        let (holds, evidence) = winner_claim(&cells, Flat, Run, |_| true, "STB", |c| c.stb);
        assert!(!holds);
        assert!(evidence.contains("0 of 2"), "{evidence}");
    }

    #[test]
    fn every_sweep_finding_on_a_sweep_built_to_answer_each() {
        use GaitId::*;
        use TerrainClass::*;
        let mut cells = Vec::new();
        for (speed, run_cot, trot_run_cot) in [(0.5, 0.6, 0.7), (1.5, 0.2, 0.3), (2.5, 0.4, 0.3)] {
            // Flat: trot the most stable everywhere; the lowest CoT above 0.7 m/s is run's at 1.5 but
            // trot-run's at 2.5, one of two speeds: that finding does not hold.
            cells.push(cell(Flat, Trot, speed, 0.5, 0.1));
            cells.push(cell(Flat, Run, speed, run_cot, 0.4));
            cells.push(cell(Flat, TrotRun, speed, trot_run_cot, 0.3));
            // Slope: trot the most stable below 2.3 m/s; trot-run cheaper than trot at 2.5.
            cells.push(cell(Slope, Trot, speed, 0.6, 0.2));
            cells.push(cell(Slope, Run, speed, 0.9, 0.9));
            cells.push(cell(Slope, TrotRun, speed, if speed > 2.0 { 0.5 } else { 0.7 }, if speed > 2.0 { 0.1 } else { 0.5 }));
        }
        let mut map = GaitMap::new(&[0.5, 1.5, 2.5]).unwrap();
        for c in MAP_COEFFICIENTS {
            map.insert(Flat, c, if c <= 0.3 { &[Trot, Run, Run] } else { &[Trot, Trot, TrotRun] }).unwrap();
            map.insert(Slope, c, &[Trot, Trot, TrotRun]).unwrap();
        }
        let findings = sweep_findings(&cells, &map);
        let holds: Vec<bool> = findings.iter().map(|f| f.holds).collect();
        assert_eq!(holds, [true, false, true, true, true, true, true], "{findings:#?}");
        assert!(findings[1].evidence.contains("run has the lowest CoT at 1 of 2 speeds"), "{}", findings[1].evidence);
        assert!(findings[3].evidence.contains("1 of 1 speeds"), "{}", findings[3].evidence);
        assert!(findings[5].evidence.contains("run picked in 4 of 4 cells"), "{}", findings[5].evidence);
        // A map that trots at 2.5 m/s on the slope for c = 0.9 still picks trot-run in 4 of 5 cells (≥ ¾).
        map.insert(Slope, 0.9, &[Trot, Trot, Trot]).unwrap();
        assert!(sweep_findings(&cells, &map)[6].holds);
        map.insert(Slope, 0.7, &[Trot, Trot, Trot]).unwrap();
        assert!(!sweep_findings(&cells, &map)[6].holds, "3 of 5 is below three quarters");
    }
}
