//! The locomotion acceptance matrix: for each gait, speed and terrain, how many of the seeded trials
//! succeed (no fall, and a mean speed within 10 % or 0.1 m/s of the command), against the envelope of
//! cells the controller is required to hold.

use quadgait_gait_core::GaitId;
use quadgait_harness::{run_trial, TrialConfig, TrialOutcome};
use quadgait_model::{RobotModel, TerrainSpec};
use quadgait_harness::{ActuatorConfig, Actuators};
use rayon::prelude::*;
use serde::Serialize;

use crate::error::ExperimentError;

/// The terrains of the matrix: flat ground and the sweep's 12° slope.
pub const MATRIX_TERRAINS: [TerrainSpec; 2] = [TerrainSpec::Flat, TerrainSpec::Slope { deg: 12.0 }];

/// The swept speeds, 0.3 … 2.7 m/s in steps of 0.2.
pub fn swept_speeds() -> Vec<f64> {
    (0..13).map(|i| ((3 + 2 * i) as f64) / 10.0).collect()
}

/// The speed range each gait must cover on each terrain of [`MATRIX_TERRAINS`] (the locomotion
/// envelope), `None` where nothing is required.
pub fn required_range(gait: GaitId, terrain: &TerrainSpec) -> Option<(f64, f64)> {
    let slope = match terrain {
        TerrainSpec::Flat => false,
        TerrainSpec::Slope { deg } if *deg == 12.0 => true,
        _ => return None,
    };
    match (slope, gait) {
        (false, GaitId::Trot) => Some((0.3, 2.7)),
        (false, GaitId::Walk) => Some((0.3, 0.9)),
        (false, GaitId::Bound) => Some((0.5, 2.1)),
        (false, GaitId::Run) => Some((1.1, 2.7)),
        (false, GaitId::TrotRun) => Some((0.9, 2.7)),
        (true, GaitId::Trot) => Some((0.3, 2.3)),
        (true, GaitId::TrotRun) => Some((1.1, 2.7)),
        _ => None,
    }
}

/// True if a trial counts as a success for the matrix: no fall and the speed tracked.
pub fn tracked(outcome: &TrialOutcome, speed: f64) -> bool {
    outcome.success && quadgait_metrics::tracks_speed(speed, outcome.mean_speed)
}

/// One cell: a gait at a speed on a terrain, over the seeds.
#[derive(Clone, Debug, Serialize)]
pub struct Cell {
    /// The gait.
    pub gait: GaitId,
    /// The terrain.
    pub terrain: TerrainSpec,
    /// Commanded speed (m/s).
    pub speed: f64,
    /// Trials that succeeded and tracked the speed.
    pub successes: usize,
    /// Trials run.
    pub trials: usize,
    /// Mean of the trials' mean speeds (m/s).
    pub mean_speed: f64,
    /// True if the envelope requires this cell.
    pub required: bool,
    /// The first failure's reason, if any.
    pub first_failure: Option<String>,
    /// The physics engine the cell was run on.
    pub engine: quadgait_harness::Engine,
    /// The world's nominal friction μ.
    pub friction: f64,
    /// The actuators (the world the cell was run in).
    pub actuators: Actuators,
    /// Where the controller's state came from.
    pub state: quadgait_harness::StateSource,
    /// The runtime's behaviour.
    pub behaviour: quadgait_harness::Behaviour,
    /// Largest |q̇| over the seeds' windows of the hip, thigh and knee joints (any leg, rad/s).
    pub joint_speed_peak: [f64; 3],
    /// Mean share of joint-ticks on the torque–speed envelope (or the effort limit).
    pub envelope_share: f64,
    /// Largest 99th-percentile |q̇| over the seeds of the hip, thigh and knee joints (any leg, rad/s).
    pub joint_speed_p99: [f64; 3],
    /// Mean electrical CoT over the seeds' windows (failures at their cap).
    pub cot_electrical: f64,
    /// Shares of the electrical energy lost to copper and to joint friction (means over the seeds).
    pub copper_share: f64,
    /// See `copper_share`.
    pub friction_share: f64,
}

/// How a matrix is run.
#[derive(Clone, Debug)]
pub struct MatrixPlan {
    /// Seeds per cell.
    pub seeds: u64,
    /// Evaluation window per trial (s).
    pub duration: f64,
    /// Worker threads.
    pub jobs: usize,
    /// Keep to the cells the envelope requires.
    pub required_only: bool,
    /// The robot's actuators.
    pub actuators: ActuatorConfig,
    /// Where the controller's state comes from (estimated, or the simulator's ground truth).
    pub state: quadgait_harness::StateSource,
    /// The runtime's behaviour (the studies' own, or the daemon's).
    pub behaviour: quadgait_harness::Behaviour,
    /// The settings document laid over every trial's defaults.
    pub settings: quadgait_harness::Settings,
}

impl MatrixPlan {
    /// The settings every trial runs with: a trial's defaults with the plan's actuators, state and
    /// settings document.
    pub fn resolved_settings(&self) -> Result<quadgait_harness::StudySettings, quadgait_harness::SettingsError> {
        Ok(quadgait_harness::StudySettings::of(&self.trial(GaitId::Trot, 1.0, TerrainSpec::Flat, 0)?))
    }

    /// The trial of one seed of a cell: the plan's actuators, state and behaviour, the settings
    /// document (its engine first) over them.
    pub fn trial(&self, gait: GaitId, speed: f64, terrain: TerrainSpec, seed: u64) -> Result<TrialConfig, quadgait_harness::SettingsError> {
        let mut config = TrialConfig::new(gait, speed, terrain);
        config.duration = self.duration;
        config.seed = seed;
        config.sim.actuators = self.actuators;
        config.state = self.state;
        config.behaviour = self.behaviour;
        self.settings.apply_to_trial(&mut config)?;
        Ok(config)
    }
}

/// Runs every (gait, speed, terrain) of `gaits` × [`swept_speeds`] × `terrains` as `plan` says.
pub fn run_matrix(model: &RobotModel, gaits: &[GaitId], terrains: &[TerrainSpec], plan: &MatrixPlan) -> Result<Vec<Cell>, ExperimentError> {
    let MatrixPlan { seeds, jobs, required_only, actuators, state, behaviour, .. } = *plan;
    let resolved = plan.resolved_settings().map_err(|e| ExperimentError::Trial(e.into()))?;
    let (engine, friction) = (resolved.engine, resolved.plant.friction);
    plan.resolved_settings().map_err(|e| ExperimentError::Trial(e.into()))?;
    let mut cells = Vec::new();
    for terrain in terrains {
        for &gait in gaits {
            for speed in swept_speeds() {
                let required = required_range(gait, terrain).is_some_and(|(lo, hi)| speed >= lo - 1e-9 && speed <= hi + 1e-9);
                if required_only && !required {
                    continue;
                }
                cells.push((gait, *terrain, speed, required));
            }
        }
    }
    let work: Vec<(usize, u64)> = (0..cells.len()).flat_map(|c| (0..seeds).map(move |s| (c, s))).collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).build().map_err(|e| ExperimentError::Threads(e.to_string()))?;
    let outcomes: Vec<Result<TrialOutcome, quadgait_harness::TrialError>> = pool.install(|| {
        work.par_iter()
            .map(|&(c, seed)| {
                let (gait, terrain, speed, _) = &cells[c];
                run_trial(model, plan.trial(*gait, *speed, *terrain, seed)?)
            })
            .collect()
    });
    let mut results: Vec<Cell> = cells
        .iter()
        .map(|(gait, terrain, speed, required)| Cell {
            gait: *gait,
            terrain: *terrain,
            speed: *speed,
            successes: 0,
            trials: 0,
            mean_speed: 0.0,
            required: *required,
            first_failure: None,
            engine,
            friction,
            actuators: actuators.kind,
            state,
            behaviour,
            joint_speed_peak: [0.0; 3],
            envelope_share: 0.0,
            joint_speed_p99: [0.0; 3],
            cot_electrical: 0.0,
            copper_share: 0.0,
            friction_share: 0.0,
        })
        .collect();
    for (&(c, _), outcome) in work.iter().zip(outcomes) {
        let outcome = outcome?;
        let cell = &mut results[c];
        cell.trials += 1;
        cell.mean_speed += outcome.mean_speed;
        cell.envelope_share += outcome.motors.envelope_share;
        for (j, v) in outcome.motors.joint_speed_peak.iter().enumerate() {
            cell.joint_speed_peak[j % 3] = cell.joint_speed_peak[j % 3].max(*v);
        }
        for (j, v) in outcome.motors.joint_speed_p99.iter().enumerate() {
            cell.joint_speed_p99[j % 3] = cell.joint_speed_p99[j % 3].max(*v);
        }
        cell.cot_electrical += outcome.cot_electrical;
        let e = outcome.motors.electrical_energy;
        if e > 0.0 {
            cell.copper_share += outcome.motors.copper_energy / e;
            cell.friction_share += outcome.motors.friction_energy / e;
        }
        if tracked(&outcome, cell.speed) {
            cell.successes += 1;
        } else if cell.first_failure.is_none() {
            cell.first_failure = Some(outcome.fall_reason.unwrap_or_else(|| format!("mean speed {:.2} m/s", outcome.mean_speed)));
        }
    }
    for cell in &mut results {
        cell.mean_speed /= cell.trials.max(1) as f64;
        cell.envelope_share /= cell.trials.max(1) as f64;
        cell.cot_electrical /= cell.trials.max(1) as f64;
        cell.copper_share /= cell.trials.max(1) as f64;
        cell.friction_share /= cell.trials.max(1) as f64;
    }
    Ok(results)
}

/// The matrix as Markdown: one table per terrain, gaits by speed, each cell "successes/trials";
/// required cells in bold, cells not run as "·".
/// The matrix as Markdown, the resolved `settings` its trials ran with at the end.
pub fn markdown(cells: &[Cell], seeds: u64, duration: f64, settings: &quadgait_harness::StudySettings) -> String {
    let speeds = swept_speeds();
    let mut out = String::new();
    if let Some(c) = cells.first() {
        out.push_str(&format!("Engine: **{}**, friction μ = {}. ", c.engine, c.friction));
        out.push_str(&format!("Actuators: **{}** (docs/actuators.md). State: **{}** (docs/estimation.md). Behaviour: **{}** (docs/decisions/0004-the-studies-keep-their-own-behaviour.md).\n", c.actuators, c.state, c.behaviour));
    }
    let mut terrains: Vec<TerrainSpec> = Vec::new();
    for c in cells {
        if !terrains.contains(&c.terrain) {
            terrains.push(c.terrain);
        }
    }
    for terrain in terrains {
        out.push_str(&format!("\n**{terrain}** — successes of {seeds} seeds, {duration} s windows (bold: required by the envelope)\n\n"));
        out.push_str("| gait |");
        for v in &speeds {
            out.push_str(&format!(" {v:.1} |"));
        }
        out.push_str("\n|---|");
        out.push_str(&"---|".repeat(speeds.len()));
        out.push('\n');
        for gait in GaitId::ALL {
            let row: Vec<&Cell> = cells.iter().filter(|c| c.terrain == terrain && c.gait == gait).collect();
            if row.is_empty() {
                continue;
            }
            out.push_str(&format!("| {} |", gait.name()));
            for v in &speeds {
                match row.iter().find(|c| (c.speed - v).abs() < 1e-9) {
                    Some(c) if c.required => out.push_str(&format!(" **{}/{}** |", c.successes, c.trials)),
                    Some(c) => out.push_str(&format!(" {}/{} |", c.successes, c.trials)),
                    None => out.push_str(" · |"),
                }
            }
            out.push('\n');
        }
        out.push_str(&joint_speed_table(cells, &terrain, &speeds));
        out.push_str(&energy_table(cells, &terrain, &speeds));
    }
    let toml = toml::to_string(settings).unwrap_or_else(|e| format!("# the settings do not serialise: {e}\n"));
    out.push_str(&format!("\n<details><summary>The settings every trial ran with (docs/settings.md)</summary>\n\n```toml\n{toml}```\n\n</details>\n"));
    out
}

/// The energy split of each cell of `terrain`: the electrical CoT and the % of the electrical energy
/// lost to copper and to friction.
fn energy_table(cells: &[Cell], terrain: &TerrainSpec, speeds: &[f64]) -> String {
    grid(cells, terrain, speeds, &format!("\nElectrical CoT, then the % of the electrical energy lost to copper / to joint friction, **{terrain}** (means over the seeds; a fall counts at the cap 8)\n\n"), |c| {
        format!("{:.2} \\| {:.0} / {:.0}", c.cot_electrical, 100.0 * c.copper_share, 100.0 * c.friction_share)
    })
}

/// A gait-by-speed grid of `cells` on `terrain` under `title`, each cell as `show` writes it.
fn grid(cells: &[Cell], terrain: &TerrainSpec, speeds: &[f64], title: &str, show: impl Fn(&Cell) -> String) -> String {
    let mut out = format!("{title}| gait |");
    for v in speeds {
        out.push_str(&format!(" {v:.1} |"));
    }
    out.push_str("\n|---|");
    out.push_str(&"---|".repeat(speeds.len()));
    out.push('\n');
    for gait in GaitId::ALL {
        let row: Vec<&Cell> = cells.iter().filter(|c| c.terrain == *terrain && c.gait == gait).collect();
        if row.is_empty() {
            continue;
        }
        out.push_str(&format!("| {} |", gait.name()));
        for v in speeds {
            match row.iter().find(|c| (c.speed - v).abs() < 1e-9) {
                Some(c) => out.push_str(&format!(" {} |", show(c))),
                None => out.push_str(" · |"),
            }
        }
        out.push('\n');
    }
    out
}

/// What the motors did in each cell of `terrain`: the largest knee and thigh |q̇| over the seeds
/// against the limits (15.7 and 30.1 rad/s on the Go2), and the share of joint-ticks on the torque–speed
/// envelope.
fn joint_speed_table(cells: &[Cell], terrain: &TerrainSpec, speeds: &[f64]) -> String {
    let title = format!("\nKnee |q̇| peak / p99, thigh peak (rad/s; Go2 limits 15.7 and 30.1) and, after the bar, the % of joint-ticks on the torque–speed envelope, **{terrain}** (0.0 where no trial reached its window)\n\n");
    grid(cells, terrain, speeds, &title, |c| format!("{:.1} / {:.1}, {:.1} \\| {:.1}", c.joint_speed_peak[2], c.joint_speed_p99[2], c.joint_speed_peak[1], 100.0 * c.envelope_share))
}
