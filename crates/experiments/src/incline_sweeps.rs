//! The incline and crossing sweeps behind quadgait's incline map, run only as far as the map needs
//! them (issue 20: "sweep only what the maps need").
//!
//! A gait is eligible in a cell of the map only if every one of its trials there, uniform and
//! crossing, stayed up and held the commanded speed ([`quadgait_metrics::build_incline_map`]). One bad
//! trial settles that: the gait's other trials in the cell can change the map only where no gait is
//! eligible, whose fallback ranks every gait by its bad trials. So the sweeps run in stages, each
//! decided by the trials of the stages before it alone (the same trials run however often the work is
//! interrupted and resumed):
//! 1. the first repetition of every uniform trial;
//! 2. the other repetitions of each gait, incline and speed whose first was good;
//! 3. the crossing trials of each gait at each swept speed whose uniform trials at that speed on the
//!    incline the crossing starts from (level ground and +12°: the paper's sweep) were all good;
//! 4. every trial left out of a swept column (incline, speed) where the map of any view of the ground
//!    ahead falls back, and of both columns beside a midpoint column that does.
//!
//! The maps of the trials run are those of every trial, to the bit (tested on outcomes drawn at random,
//! fallbacks included); what differs is the trial counts of the cells where a gait was already out.

use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;

use quadgait_metrics::{crossing_column, tracks_speed, InclineTrial, MAP_COEFFICIENTS};
use quadgait_model::RobotModel;

use crate::sweep::{read_results, run_sweep_of, terrain_crossing, terrain_incline, SweepConfig, SweepError, SweepOptions, SweepRow, TrialKey, RESULTS_FILE};
use crate::sweep_maps::{incline_maps_of_trials, incline_trials, on_grid, Energy};

/// The sweeps of an incline map beside the paper's: the uniform incline sweep first (its speeds are
/// the map's), then the crossing sweeps, each with its folder.
#[derive(Clone, Debug)]
pub struct InclineSweeps {
    /// The folder of the paper's sweep (finished): the level and +12° rows.
    pub paper: PathBuf,
    /// The uniform incline sweep and its folder.
    pub uniform: (SweepConfig, PathBuf),
    /// The crossing sweeps and their folders.
    pub crossings: Vec<(SweepConfig, PathBuf)>,
    /// The energy the map's CoT counts (for the fallbacks' J_e).
    pub energy: Energy,
}

/// What [`run_incline_sweeps`] did.
#[derive(Clone, Debug, PartialEq)]
pub struct InclineSweepsReport {
    /// Trials the sweeps' configurations hold.
    pub configured: usize,
    /// Trials the map needed (run now or before).
    pub needed: usize,
    /// Their simulated time (s).
    pub sim_seconds: f64,
    /// Their wall time on one core (s).
    pub core_seconds: f64,
    /// True if stopped before every needed trial finished.
    pub interrupted: bool,
    /// The folders holding trials the map needs, the uniform sweep's first (a crossing sweep the
    /// map needed none of has no folder): what the map is built from beside the paper's sweep.
    pub folders: Vec<PathBuf>,
}

/// The finished trials of each sweep: index 0 the uniform sweep, then the crossing sweeps in order.
type Done = Vec<Vec<SweepRow>>;

/// A trial that stayed up and held its commanded speed.
fn good(row: &SweepRow) -> bool {
    row.success && tracks_speed(row.key.speed, row.mean_speed)
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-6
}

/// The swept speed (of `speeds`) a trial at `speed` counts for, as the map counts it.
fn column(speeds: &[f64], speed: f64) -> f64 {
    crossing_column(speeds, speed).unwrap_or(speed)
}

/// True if every uniform trial of `gait` at `incline` and `speed` among `rows` was good (and there is
/// one); uniform trials only.
fn all_good(rows: &[&SweepRow], incline: f64, gait: quadgait_gait_core::GaitId, speed: f64) -> bool {
    let mut there = rows.iter().filter(|r| r.key.gait == gait && same(r.key.speed, speed) && terrain_incline(&r.key.terrain).is_some_and(|i| same(i, incline))).peekable();
    there.peek().is_some() && there.all(|r| good(r))
}

/// The trials each sweep needs after `stage` stages (1–4), decided by `paper` (the paper's sweep's
/// trials) and `done` (the trials of the stages before it): a list of keys per sweep, cumulative.
fn wanted(sweeps: &InclineSweeps, stage: usize, paper: &[SweepRow], done: &Done) -> Result<Vec<Vec<TrialKey>>, String> {
    let uniform = &sweeps.uniform.0;
    let speeds = &uniform.speeds;
    let first_good = |k: &TrialKey| done[0].iter().any(|r| r.key.gait == k.gait && r.key.terrain == k.terrain && r.key.speed_index == k.speed_index && r.key.rep == 0 && good(r));
    let mut keys: Vec<Vec<TrialKey>> = vec![uniform.trials().into_iter().filter(|k| k.rep == 0 || (stage >= 2 && first_good(k))).collect()];
    let rows: Vec<&SweepRow> = paper.iter().chain(&done[0]).collect();
    for (config, _) in &sweeps.crossings {
        keys.push(if stage >= 3 {
            let from = |k: &TrialKey| terrain_crossing(&k.terrain).map_or(f64::NAN, |(from, _)| from);
            config.trials().into_iter().filter(|k| all_good(&rows, from(k), k.gait, column(speeds, k.speed))).collect()
        } else {
            Vec::new()
        });
    }
    if stage < 4 {
        return Ok(keys);
    }
    // Every column where a map falls back, with every trial in it.
    let maps = incline_maps_of_trials(&map_trials(sweeps, paper, done)?, &MAP_COEFFICIENTS).map_err(|e| e.to_string())?;
    let mut columns: Vec<(f64, f64)> = Vec::new();
    for f in maps.blind.fallbacks.iter().chain(maps.preview.fallbacks.iter().flat_map(|(_, f)| f)) {
        let beside = speeds.windows(2).find(|w| f.speed > w[0] && f.speed < w[1]).map_or(vec![f.speed], |w| vec![w[0], w[1]]);
        columns.extend(beside.into_iter().map(|v| (f.incline, v)));
    }
    let in_fallback = |incline: f64, speed: f64| columns.iter().any(|&(i, v)| same(i, incline) && same(v, column(speeds, speed)));
    for k in uniform.trials() {
        if !keys[0].iter().any(|w| w.same(&k)) && terrain_incline(&k.terrain).is_some_and(|i| in_fallback(i, k.speed)) {
            keys[0].push(k);
        }
    }
    for (j, (config, _)) in sweeps.crossings.iter().enumerate() {
        for k in config.trials() {
            if !keys[j + 1].iter().any(|w| w.same(&k)) && terrain_crossing(&k.terrain).is_some_and(|(from, _)| in_fallback(from, k.speed)) {
                keys[j + 1].push(k);
            }
        }
    }
    Ok(keys)
}

/// The incline-map trials of `paper` (at the uniform sweep's speeds, as
/// [`incline_map_of_folders`](crate::sweep_maps::incline_map_of_folders) takes them) and of `done`.
fn map_trials(sweeps: &InclineSweeps, paper: &[SweepRow], done: &Done) -> Result<Vec<InclineTrial>, String> {
    let speeds = Some(sweeps.uniform.0.speeds.as_slice());
    let mut trials = incline_trials(&paper.iter().filter(|r| on_grid(r, speeds)).cloned().collect::<Vec<_>>(), sweeps.energy)?;
    for rows in done {
        trials.extend(incline_trials(rows, sweeps.energy)?);
    }
    Ok(trials)
}

/// The four stages: `run(stage, keys)` brings, per sweep, the finished trials of `keys` (the trials
/// wanted so far), or `None` if the work was stopped. The trials of every stage, or `None`.
fn staged<E>(sweeps: &InclineSweeps, paper: &[SweepRow], mut run: impl FnMut(usize, &[Vec<TrialKey>]) -> Result<Option<Done>, E>, plan_error: impl Fn(usize, String) -> E) -> Result<Option<Done>, E> {
    let mut done: Done = vec![Vec::new(); 1 + sweeps.crossings.len()];
    for stage in 1..=4 {
        let keys = wanted(sweeps, stage, paper, &done).map_err(|reason| plan_error(stage, reason))?;
        match run(stage, &keys)? {
            Some(rows) => done = among(&rows, &keys),
            None => return Ok(None),
        }
    }
    Ok(Some(done))
}

/// The rows of `done` among `keys`, per sweep.
fn among(done: &Done, keys: &[Vec<TrialKey>]) -> Done {
    done.iter().zip(keys).map(|(rows, keys)| rows.iter().filter(|r| keys.iter().any(|k| k.same(&r.key))).cloned().collect()).collect()
}

/// Runs (or resumes) the incline and crossing sweeps of `sweeps` into their folders, only as far as
/// the incline map needs them (see the module), `options.resume` applying to the first stage.
pub fn run_incline_sweeps(model: &RobotModel, sweeps: &InclineSweeps, options: &SweepOptions) -> Result<InclineSweepsReport, SweepError> {
    let paper = read_results(&sweeps.paper.join(RESULTS_FILE))?.rows;
    let all: Vec<(&SweepConfig, &Path)> = std::iter::once((&sweeps.uniform.0, sweeps.uniform.1.as_path())).chain(sweeps.crossings.iter().map(|(c, d)| (c, d.as_path()))).collect();
    let run = |stage: usize, keys: &[Vec<TrialKey>]| -> Result<Option<Done>, SweepError> {
        let mut done = Vec::with_capacity(all.len());
        for (&(config, dir), keys) in all.iter().zip(keys) {
            let results = dir.join(RESULTS_FILE);
            // A sweep none of whose trials is wanted yet gets no folder.
            if !keys.is_empty() || results.exists() {
                let stage_options = SweepOptions { resume: options.resume || stage > 1, ..options.clone() };
                let report = run_sweep_of(model, config, dir, &stage_options, &|k| keys.iter().any(|w| w.same(k)))?;
                if report.interrupted || options.stop.load(Ordering::Relaxed) {
                    return Ok(None);
                }
            }
            done.push(if results.exists() { read_results(&results)?.rows } else { Vec::new() });
        }
        Ok(Some(done))
    };
    let plan_error = |stage: usize, reason: String| SweepError::Output { path: sweeps.uniform.1.clone(), reason: format!("planning stage {stage} of the incline map's sweeps: {reason}") };
    let Some(rows) = staged(sweeps, &paper, run, plan_error)? else {
        return Ok(InclineSweepsReport { configured: 0, needed: 0, sim_seconds: 0.0, core_seconds: 0.0, interrupted: true, folders: Vec::new() });
    };
    Ok(InclineSweepsReport {
        configured: all.iter().map(|(c, _)| c.trials().len()).sum(),
        needed: rows.iter().map(Vec::len).sum(),
        sim_seconds: rows.iter().flatten().map(|r| r.sim_time).sum(),
        core_seconds: rows.iter().flatten().map(|r| r.wall_time).sum(),
        interrupted: false,
        folders: all.iter().zip(&rows).filter(|(_, rows)| !rows.is_empty()).map(|((_, dir), _)| dir.to_path_buf()).collect(),
    })
}


#[cfg(test)]
mod tests {
    use super::*;

    /// A trial's made-up outcome, from its seed: it falls or misses its speed more often the faster it
    /// goes, the steeper its ground and the higher its gait's id, scaled by `risk`; CoT and STB drawn.
    fn outcome(key: &TrialKey, risk: f64) -> SweepRow {
        let mut h = key.seed;
        let mut draw = || {
            h = h.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = h;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        };
        let steep = terrain_incline(&key.terrain).or(terrain_crossing(&key.terrain).map(|(_, onto)| onto)).unwrap_or(0.0).abs() / 12.0;
        let p = risk * (0.05 + 0.2 * key.speed / 2.7 + 0.1 * steep + 0.05 * key.gait.index() as f64);
        let (fell, missed) = (draw() < p, draw() < p);
        let (cot, stb) = (0.2 + 0.6 * draw(), 0.1 + 0.5 * draw());
        SweepRow {
            key: key.clone(),
            success: !fell,
            fall_reason: fell.then(|| "made up".into()),
            mean_speed: if missed { 0.5 * key.speed } else { key.speed },
            distance: 1.0,
            cot: if fell { quadgait_metrics::FAILED_COT } else { cot },
            stb: if fell { quadgait_metrics::FAILED_STB } else { stb },
            energy: 1.0,
            cot_electrical: Some(1.0),
            electrical_energy: Some(1.0),
            joint_speed_peak: None,
            velocity_rmse: None,
            stride_cot_median: None,
            strides: 1,
            sim_time: 7.0,
            wall_time: 1.0,
            mpc_failures: 0,
            saturated_ticks: 0,
        }
    }

    fn sweeps(seed: u64) -> InclineSweeps {
        let uniform = SweepConfig { seed, ..SweepConfig::inclines() };
        let crossings = uniform.speeds.iter().map(|&v| (SweepConfig { seed, ..SweepConfig::crossings(v, false) }, PathBuf::new())).collect();
        InclineSweeps { paper: PathBuf::new(), uniform: (uniform, PathBuf::new()), crossings, energy: Energy::Mechanical }
    }

    #[test]
    fn the_staged_sweeps_give_the_maps_of_every_trial() {
        let (mut saved, mut completed, mut fallbacks) = (0, 0, 0);
        for (seed, risk) in (0..12u64).map(|s| (s, 0.1 + 0.1 * s as f64)) {
            let sweeps = sweeps(seed);
            let paper: Vec<SweepRow> = SweepConfig { seed, ..SweepConfig::default() }.trials().iter().map(|k| outcome(k, risk)).collect();
            let every: Done = std::iter::once(&sweeps.uniform.0).chain(sweeps.crossings.iter().map(|(c, _)| c)).map(|c| c.trials().iter().map(|k| outcome(k, risk)).collect()).collect();
            let mut asked = Vec::new();
            let run = |_: usize, keys: &[Vec<TrialKey>]| -> Result<Option<Done>, String> {
                asked.push(keys.iter().map(Vec::len).sum::<usize>());
                Ok(Some(keys.iter().map(|ks| ks.iter().map(|k| outcome(k, risk)).collect()).collect()))
            };
            let staged = staged(&sweeps, &paper, run, |stage, reason| format!("stage {stage}: {reason}")).unwrap().unwrap();
            let full = incline_maps_of_trials(&map_trials(&sweeps, &paper, &every).unwrap(), &MAP_COEFFICIENTS).unwrap();
            let part = incline_maps_of_trials(&map_trials(&sweeps, &paper, &staged).unwrap(), &MAP_COEFFICIENTS).unwrap();
            assert_eq!(part.blind.map, full.blind.map, "seed {seed}");
            assert_eq!(part.blind.fallbacks, full.blind.fallbacks, "seed {seed}");
            assert_eq!(part.preview.maps, full.preview.maps, "seed {seed}");
            assert_eq!(part.preview.fallbacks, full.preview.fallbacks, "seed {seed}");
            let (ran, all) = (staged.iter().map(Vec::len).sum::<usize>(), every.iter().map(Vec::len).sum::<usize>());
            assert!(ran <= all && asked.windows(2).all(|w| w[0] <= w[1]), "each stage adds to the last: {asked:?}");
            saved += usize::from(ran < all);
            completed += usize::from(asked[3] > asked[2]);
            fallbacks += usize::from(!full.blind.fallbacks.is_empty());
        }
        // The cases cover maps with fallbacks (stage 4 at work) and sweeps that needed fewer trials.
        assert!(saved >= 10 && completed >= 3 && fallbacks >= 3, "saved {saved}, completed {completed}, fallbacks {fallbacks}");
    }

    #[test]
    fn a_bad_first_repetition_leaves_the_others_out_and_a_good_one_keeps_them() {
        let sweeps = sweeps(1);
        let paper: Vec<SweepRow> = SweepConfig { seed: 1, ..SweepConfig::default() }.trials().iter().map(|k| outcome(k, 0.0)).collect();
        let n = 1 + sweeps.crossings.len();
        let first = wanted(&sweeps, 1, &paper, &vec![Vec::new(); n]).unwrap();
        assert_eq!(first[0].len(), 105, "one repetition of 5 gaits × 3 inclines × 7 speeds");
        assert!(first[1..].iter().all(Vec::is_empty));
        // Every first repetition good except trot at −12° and 1.1 m/s, which fell.
        let mut rows: Vec<SweepRow> = first[0].iter().map(|k| outcome(k, 0.0)).collect();
        let fell = rows.iter_mut().find(|r| r.key.gait == quadgait_gait_core::GaitId::Trot && r.key.speed_index == 2 && terrain_incline(&r.key.terrain) == Some(-12.0)).unwrap();
        fell.success = false;
        let mut done = vec![Vec::new(); n];
        done[0] = rows;
        let second = wanted(&sweeps, 2, &paper, &done).unwrap();
        assert_eq!(second[0].len(), 315 - 2, "the two other repetitions of the fallen cell left out");
        // With every paper trial good, every crossing runs at stage 3.
        let third = wanted(&sweeps, 3, &paper, &done).unwrap();
        assert_eq!(third[1..].iter().map(Vec::len).sum::<usize>(), 3 * 45 + 4 * 135, "three repetitions from 1.5 m/s");
    }
}
