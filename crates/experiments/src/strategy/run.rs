//! One run of a method on a course: the gait each method picks as the robot goes, the speed the course
//! commands, and what the run did (success, keeping pace, CoT, STB, switches, time in transitions).

use nalgebra::{UnitQuaternion, Vector3};
use quadgait_gait_core::{GaitId, TerrainClass};
use quadgait_runtime::PolicyInput;
use quadgait_harness::{GroundEstimator, StateSource, TrialConfig, TrialRun};
use quadgait_metrics::tracks_speed;
use quadgait_model::{GroundPlane, RobotModel, Terrain};

use super::preview::StudyScanner;
use super::{CourseConfig, CourseOutcome, CourseSample, Method, SpeedPlan, StrategyMaps, TerrainSensing};
use crate::error::ExperimentError;

/// The ground under the feet: its signed incline along the heading and its class with hysteresis (slope
/// above 5°, flat again below 3°), from the estimator's plane on estimated state, else from a plane
/// fitted here to the controller's foot positions.
struct GroundSensor {
    own: Option<GroundEstimator>,
    class: TerrainClass,
    incline: f64,
}

impl GroundSensor {
    fn new(run: &TrialRun, class: TerrainClass) -> GroundSensor {
        let defaults = quadgait_harness::EstimatorConfig::default();
        let own = run.ground_estimate().is_none().then(|| GroundEstimator::new(GroundPlane::LEVEL, defaults.ground_time_constant, defaults.ground_step.to_radians()));
        GroundSensor { own, class, incline: 0.0 }
    }

    /// The class after this tick.
    fn update(&mut self, run: &TrialRun, dt: f64) -> TerrainClass {
        let plane = match (&mut self.own, run.ground_estimate()) {
            (_, Some(plane)) => *plane,
            (Some(own), None) => {
                let tel = run.controller().telemetry();
                *own.update(&tel.feet, &tel.contacts.map(|c| c.is_stance()), dt)
            }
            (None, None) => return self.class,
        };
        let yaw = run.measured().roll_pitch_yaw().2;
        self.incline = plane.incline_along(yaw);
        self.class = self.class.with_hysteresis(self.incline);
        self.class
    }
}

/// The time (s) a robot exactly at the command takes from x = 0 to `end` under `plan` (`drawn` on a
/// course that draws its speed), the ramps aside.
fn nominal_time(plan: &SpeedPlan, end: f64, drawn: f64) -> f64 {
    match plan {
        SpeedPlan::Drawn => end / drawn,
        SpeedPlan::Profile(steps) => steps
            .iter()
            .enumerate()
            .map(|(i, s)| {
                let to = steps.get(i + 1).map_or(end, |n| n.from.min(end));
                (to - s.from.min(end)).max(0.0) / s.speed
            })
            .sum(),
    }
}

/// Runs one course run.
pub fn run_course(model: &RobotModel, maps: &StrategyMaps, config: &CourseConfig) -> Result<CourseOutcome, ExperimentError> {
    run_course_observed(model, maps, config, &mut |_, _| {})
}

/// Runs one course run, calling `observe(run, last)` after every tick (for a recording), with `last`
/// true on the final one.
///
/// Success: the course end reached without a fall, in time (twice the nominal time plus 5 s), and at
/// the commanded pace: the mean speed from the start of walking to the end within 10 % or 0.1 m/s of
/// the mean of the (ramped) command over the same time ([`tracks_speed`]).
pub fn run_course_observed(model: &RobotModel, maps: &StrategyMaps, config: &CourseConfig, observe: &mut dyn FnMut(&TrialRun, bool)) -> Result<CourseOutcome, ExperimentError> {
    let course = &config.course;
    let terrain = Terrain::new(&course.terrain);
    let end = course.end()?;
    if !(config.speed.is_finite() && config.speed > 0.0) {
        return Err(ExperimentError::config("speed", format!("{} m/s is not positive", config.speed)));
    }
    let method = config.method;
    let start_speed = course.speed_at(0.0, config.speed);
    // The robot's own view of where it is: the estimator's pose on estimated state (with its drift),
    // the truth on ground-truth state.
    let estimated = config.state == StateSource::Estimated;
    // Every method is a runtime gait policy (or a fixed gait): the robot's own software picks the
    // gait as it walks. Lookahead reads height scans of the true terrain, placed by the robot's own
    // pose, which the study's scanner hands the runtime as they come.
    let mut scanner = match method {
        Method::Lookahead { .. } => Some(StudyScanner::new(quadgait_harness::ScanConfig::default(), config.seed)?),
        _ => None,
    };
    // The robot spawned standing; its gait, taken at the stand's end, chosen from its view of the start.
    let mut trial = TrialConfig::new(GaitId::Trot, start_speed, course.terrain).with_actuators(config.actuators).with_state(config.state);
    trial.seed = config.seed;
    trial.settle_time = 0.0;
    config.settings.apply_to_trial(&mut trial).map_err(|e| ExperimentError::Trial(e.into()))?;
    let mut run = TrialRun::with_policy(model, trial.clone(), maps.gait_policy(method)?)?;
    // The terrain class from the stance feet on ground-truth state: the runtime's policy reads the
    // estimator's plane (on estimated state it does anyway).
    if config.sensing == TerrainSensing::StanceFeet && !estimated {
        run.gaits_on_estimated_ground();
    }
    // The gait at the start (the window opens after the transitions to it): the first pick of a copy
    // of the runtime's policy on its view of the start, or the fixed gait.
    // `truth`: where the scanner's rays start; `own`: the robot's own pose (`None`: the true one),
    // which places what the scan sees and measures the distance left to the goal.
    let (start_incline, truth, own) = if estimated {
        // The estimator's ground under the feet and its pose (at the start, the spawn pose). (The
        // estimator starts at the first period: before it, the plane through the spawned feet is the
        // terrain's under them.)
        let own = *run.measured();
        let incline = run.ground_estimate().map_or_else(|| terrain.slope_angle(0.0, 0.0), |g| g.incline_along(own.roll_pitch_yaw().2));
        let truth = *run.sim().state();
        (incline, (truth.base_position, truth.base_orientation), Some((own.base_position, own.base_orientation)))
    } else {
        // The true ground at x = 0, the first view from the nominal stand pose (0.3 m over x = 0).
        (terrain.slope_angle(0.0, 0.0), (Vector3::new(0.0, 0.0, terrain.height(0.0, 0.0) + 0.3), UnitQuaternion::identity()), None)
    };
    let start_class = TerrainClass::of_incline(start_incline);
    let first_gait = match (run.runtime_state().policy().map(|p| p.clone_box()), method) {
        (Some(mut policy), _) => {
            let own_ref = own.as_ref().map(|(p, q)| (p, q));
            if let Some(scan) = scanner.as_mut().and_then(|s| s.scan(&terrain, (&truth.0, &truth.1), own_ref, 0.0, end - own_ref.map_or(truth.0.x, |o| o.0.x))) {
                policy.see(scan, start_speed);
            }
            let ground = GroundPlane { incline: start_incline, ..GroundPlane::LEVEL };
            let input = PolicyInput { time: 0.0, walking: 0.0, speed: start_speed, ground: &ground, yaw: 0.0, moving: 0.0 };
            let picked = policy.pick(&input).map_err(|e| ExperimentError::MapLookup { terrain: start_class, c: method.strategy_c().unwrap_or(0.5), speed: start_speed, reason: e.to_string() })?;
            picked.unwrap_or(GaitId::Trot)
        }
        (None, Method::Fixed(g)) => g,
        (None, _) => return Err(ExperimentError::config("method", format!("{method} has no gait policy"))),
    };
    trial.gait = first_gait;
    run.set_trial_gait(first_gait);
    let timeout = trial.window_start() + 2.0 * nominal_time(&course.speeds, end, config.speed) + 5.0;
    trial.duration = timeout;
    run.config.duration = timeout;
    let mut sensor = GroundSensor::new(&run, start_class);
    let mut samples = Vec::new();
    let (mut ticks, mut command, mut transition_time, mut reference, mut walked_from) = (0u64, start_speed, 0.0, 0.0, None::<(f64, f64)>);
    let dt = trial.sim.dt;
    let mut reached = false;
    loop {
        let alive = run.step()?;
        ticks += 1;
        let s = *run.sim().state();
        observe(&run, !alive || s.base_position.x >= end || s.time > timeout);
        if s.time > trial.stand_time {
            walked_from.get_or_insert((s.time, s.base_position.x));
            reference += run.controller().speed_command() * dt;
            if run.controller().scheduler().transition_progress().is_some() {
                transition_time += dt;
            }
        }
        if !alive {
            break;
        }
        if s.base_position.x >= end {
            reached = true;
            break;
        }
        if s.time > timeout {
            break;
        }
        // The class of the ground under the robot, for the samples.
        let class = match config.sensing {
            TerrainSensing::GroundTruth => TerrainClass::of_incline(run.sim().terrain().slope_angle(s.base_position.x, s.base_position.y)),
            TerrainSensing::StanceFeet => sensor.update(&run, dt),
        };
        // The speed profile by the distance the robot's own state says it walked.
        let own_x = if estimated { run.measured().base_position.x } else { s.base_position.x };
        let want_command = course.speed_at(own_x, config.speed);
        if want_command != command {
            run.set_forward_speed(want_command)?;
            command = want_command;
        }
        if let Some(scanner) = scanner.as_mut() {
            let measured = run.measured();
            let own = estimated.then_some((&measured.base_position, &measured.base_orientation));
            let goal = end - own.map_or(s.base_position.x, |o| o.0.x);
            if let Some(scan) = scanner.scan(&terrain, (&s.base_position, &s.base_orientation), own, s.time, goal) {
                run.see_ahead(scan);
            }
        }
        if ticks.is_multiple_of(20) {
            let m = run.metrics();
            samples.push(CourseSample { t: s.time, x: s.base_position.x, gait: run.controller().scheduler().gait(), terrain: class, cot: if m.distance > 0.0 { m.cot } else { 0.0 }, stb: m.stb, command: run.controller().speed_command() });
        }
    }
    let state = *run.sim().state();
    let (mean_speed, reference_speed) = match walked_from {
        Some((t0, x0)) if state.time > t0 => ((state.base_position.x - x0) / (state.time - t0), reference / (state.time - t0)),
        _ => (0.0, 0.0),
    };
    let kept_pace = tracks_speed(reference_speed, mean_speed);
    let fall_reason = run.fall().map(str::to_string).or_else(|| (!reached).then(|| format!("timeout: x = {:.2} m of {end:.2} m after {:.1} s", state.base_position.x, state.time))).or_else(|| {
        (!kept_pace).then(|| format!("too slow: {mean_speed:.2} m/s against the command's mean {reference_speed:.2} m/s"))
    });
    let success = fall_reason.is_none();
    let m = run.meter_metrics(!success);
    let counts = run.runtime_state().policy().and_then(|p| p.selector_counts()).unwrap_or_default();
    let switches = run.runtime_state().strategy_switches() as usize;
    Ok(CourseOutcome {
        method,
        course: course.terrain,
        speed: config.speed,
        seed: config.seed,
        success,
        fall_reason,
        cot: m.cot,
        cot_electrical: m.cot_electrical,
        stb: m.stb,
        sim_time: state.time,
        switches,
        mean_speed,
        reference_speed,
        transition_time,
        selector: counts.into(),
        samples,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::strategy::SpeedStep;

    #[test]
    fn the_nominal_time_sums_each_step_over_its_stretch() {
        let plan = SpeedPlan::Profile(vec![SpeedStep { from: 0.0, speed: 0.5 }, SpeedStep { from: 3.0, speed: 2.5 }, SpeedStep { from: 15.0, speed: 1.0 }]);
        assert!((nominal_time(&plan, 24.0, 9.0) - (6.0 + 4.8 + 9.0)).abs() < 1e-12);
        assert!((nominal_time(&plan, 10.0, 9.0) - (6.0 + 2.8)).abs() < 1e-12, "steps beyond the end count nothing");
        assert_eq!(nominal_time(&SpeedPlan::Drawn, 16.0, 2.0), 8.0);
    }
}
