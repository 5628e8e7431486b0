//! The strategy comparison: every method runs on the same speeds; the table has one row per method.

use quadgait_harness::{Actuators, StateSource};
use std::sync::atomic::AtomicBool;

use quadgait_experiments::strategy::{run_course, run_strategy, strategy_result, strategy_speeds, table, Course, CourseConfig, Method, SpeedPlan, SeedSet, SpeedStep, StrategyMaps, EVALUATION_SEED, StrategyPlan, TerrainSensing};
use quadgait_gait_core::{GaitId, GaitMap, GaitSet, InclineMap, MapCell, PreviewMaps, TerrainClass};
use quadgait_model::{RobotModel, TerrainSpec};

/// A hand-made map: on flat, trot below 1 m/s and trot-run above; on slopes, trot.
fn maps() -> StrategyMaps {
    let mut map = GaitMap::new(&[0.5, 1.5]).unwrap();
    for c in [0.1, 0.3, 0.5, 0.7, 0.9] {
        map.insert(TerrainClass::Flat, c, &[GaitId::Trot, GaitId::TrotRun]).unwrap();
        map.insert(TerrainClass::Slope, c, &[GaitId::Trot, GaitId::Trot]).unwrap();
    }
    StrategyMaps::from_map(map).unwrap()
}

const SHORT: TerrainSpec = TerrainSpec::FlatSlope { flat: 2.0, length: 1.5, deg: 12.0 };

fn short_course() -> Course {
    Course::drawn(SHORT).unwrap()
}

#[test]
fn every_method_runs_on_the_same_speeds_and_the_table_has_one_row_each() {
    let model = RobotModel::go2();
    let methods = Method::TABLE_I;
    let speeds = strategy_speeds(2, 7);
    assert_eq!(speeds, strategy_speeds(2, 7), "the speeds are seeded");
    assert!(speeds.iter().all(|v| (0.3..=2.7).contains(v)));
    let plan = StrategyPlan { course: short_course(), runs: 2, seed: 7, seeds: SeedSet::Development, sensing: TerrainSensing::StanceFeet, actuators: Actuators::Go2, state: StateSource::Estimated, jobs: 2, settings: Default::default() };
    assert_eq!(plan.speeds(), speeds);
    let runs = run_strategy(&model, &maps(), &methods, &plan, &AtomicBool::new(false), None).unwrap();
    assert_eq!(runs.len(), methods.len() * speeds.len());
    // A development study is refused the held-out evaluation seeds, and the evaluation those outside them.
    let held_out = StrategyPlan { seed: EVALUATION_SEED, ..plan.clone() };
    let Err(err) = run_strategy(&model, &maps(), &methods, &held_out, &AtomicBool::new(false), None) else { panic!("a development plan ran on held-out seeds") };
    let err = err.to_string();
    assert!(err.contains("seed") && err.contains("held-out evaluation seeds"), "{err}");
    let mislabelled = StrategyPlan { seeds: SeedSet::Evaluation, ..plan.clone() };
    assert!(run_strategy(&model, &maps(), &methods, &mislabelled, &AtomicBool::new(false), None).is_err());
    for m in &methods {
        let mine: Vec<f64> = runs.iter().filter(|r| r.method == *m).map(|r| r.speed).collect();
        assert_eq!(mine, speeds, "{m} ran on other speeds");
    }
    let rows = table(&methods, &runs);
    let names: Vec<String> = rows.iter().map(|r| r.method.to_string()).collect();
    assert_eq!(names, ["trot", "trot-run", "Wang's method", "multi-gait c=0.1", "multi-gait c=0.3", "multi-gait c=0.5", "multi-gait c=0.7", "multi-gait c=0.9"]);
    for r in &rows {
        assert_eq!(r.runs, 2);
        assert!(r.cot > 0.0 && r.cot <= 1.25 + 1e-9 && r.stb >= 0.0 && r.stb <= 1.36 + 1e-9, "{r:?}");
    }
}

#[test]
fn ours_switches_gait_where_the_terrain_changes_and_the_others_do_not() {
    let model = RobotModel::go2();
    let run = |method| run_course(&model, &maps(), &CourseConfig { method, course: short_course(), speed: 1.5, seed: 1, sensing: TerrainSensing::GroundTruth, actuators: Actuators::Go2, state: StateSource::GroundTruth, settings: Default::default() }).unwrap();
    let ours = run(Method::MultiGait { c: 0.5 });
    assert!(ours.success, "{:?}", ours.fall_reason);
    assert_eq!(ours.switches, 1, "trot-run on flat, trot on the slope");
    let on_slope: Vec<_> = ours.samples.iter().filter(|s| s.x > 3.0).collect();
    assert!(on_slope.last().is_some_and(|s| s.gait == GaitId::Trot));
    assert!(ours.samples.iter().any(|s| s.gait == GaitId::TrotRun && s.x < 2.0));
    let fixed = run(Method::Fixed(GaitId::TrotRun));
    assert_eq!(fixed.switches, 0);
    let estimated = run_course(&model, &maps(), &CourseConfig { method: Method::MultiGait { c: 0.5 }, course: short_course(), speed: 1.5, seed: 1, sensing: TerrainSensing::for_state(StateSource::Estimated, false), actuators: Actuators::Go2, state: StateSource::Estimated, settings: Default::default() }).unwrap();
    assert!(estimated.success, "{:?}", estimated.fall_reason);
    assert_eq!(estimated.switches, 1, "on estimated state the ground plane under the feet sees the slope too");
}

#[test]
fn an_interrupted_experiment_resumes_from_its_journal_with_the_same_result() {
    let plan = |seed| StrategyPlan { course: short_course(), runs: 2, seed, seeds: SeedSet::Development, sensing: TerrainSensing::GroundTruth, actuators: Actuators::Go2, state: StateSource::GroundTruth, jobs: 2, settings: Default::default() };
    let model = RobotModel::go2();
    let dir = std::env::temp_dir().join(format!("quadgait-strategy-journal-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let journal = dir.join("course.runs.jsonl");
    let run = |seed| strategy_result(&model, &maps(), &Method::TABLE_I, &plan(seed), &AtomicBool::new(false), Some(journal.as_path()));
    let first = run(7).unwrap();
    let text = std::fs::read_to_string(&journal).unwrap();
    assert_eq!(text.lines().count(), 1 + 16, "a header and one line per run");
    // As a kill leaves it: the header, five finished runs and a sixth cut short.
    let lines: Vec<&str> = text.lines().collect();
    let cut = lines[..6].join("\n") + "\n" + &lines[6][..lines[6].len() / 2];
    std::fs::write(&journal, cut).unwrap();
    let second = run(7).unwrap();
    assert_eq!(std::fs::read_to_string(&journal).unwrap().lines().count(), 1 + 16, "the five kept runs are not run again");
    assert_eq!(serde_json::to_string(&first).unwrap(), serde_json::to_string(&second).unwrap(), "bit-identical table and runs");
    // The figure's runs keep their samples through the journal.
    let pick = quadgait_experiments::strategy::figure_run(&second.speeds);
    assert!(second.runs[pick].samples.len() > 10);
    // Another experiment's journal (another seed) is replaced, not mixed in.
    run(8).unwrap();
    let text = std::fs::read_to_string(&journal).unwrap();
    assert_eq!(text.lines().count(), 1 + 16);
    assert!(text.lines().next().unwrap().contains("\"seed\":8"));
    // A foreign file in its place is refused, naming it.
    std::fs::write(&journal, "{\"format\":\"rosbag\"}\n").unwrap();
    let e = run(8).unwrap_err().to_string();
    assert!(e.contains("runs.jsonl") && e.contains("not a quadgait strategy runs file"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A hand-made incline map (c = 0.5): level ground trot at 0.5 m/s and trot-run at 1.5; on 10° either
/// way, trot at both speeds.
fn incline_maps() -> StrategyMaps {
    let e = |gait| MapCell::eligible(gait, GaitSet::EMPTY);
    let mut m = InclineMap::new(&[-10.0, 0.0, 10.0], &[0.5], &[0.5, 1.5]).unwrap();
    m.insert(0.5, -10.0, &[e(GaitId::Trot), e(GaitId::Trot)]).unwrap();
    m.insert(0.5, 0.0, &[e(GaitId::Trot), e(GaitId::TrotRun)]).unwrap();
    m.insert(0.5, 10.0, &[e(GaitId::Trot), e(GaitId::Trot)]).unwrap();
    maps().with_incline(m)
}

#[test]
fn the_adaptive_strategy_follows_the_speed_profile_and_the_incline_with_one_switch_each() {
    let model = RobotModel::go2();
    // 4 m level then 3 m up 10°; 0.5 m/s to x = 1 m, then 1.5 m/s: trot → trot-run as the speed rises,
    // trot-run → trot on the climb.
    let course = Course {
        name: "profile".into(),
        terrain: "sections:4/0,3/10".parse().unwrap(),
        speeds: SpeedPlan::Profile(vec![SpeedStep { from: 0.0, speed: 0.5 }, SpeedStep { from: 1.0, speed: 1.5 }]),
    };
    let config = CourseConfig { method: Method::Adaptive { c: 0.5 }, course, speed: 0.5, seed: 3, sensing: TerrainSensing::GroundTruth, actuators: Actuators::Go2, state: StateSource::GroundTruth, settings: Default::default() };
    let o = run_course(&model, &incline_maps(), &config).unwrap();
    assert!(o.success, "{:?}", o.fall_reason);
    assert_eq!(o.switches, 2, "up to trot-run, back to trot on the climb");
    assert_eq!((o.selector.fallbacks, o.selector.outside, o.selector.kept), (0, 0, 0), "trot-run is not eligible on the climb: not kept");
    let gaits: Vec<GaitId> = o.samples.iter().map(|s| s.gait).collect();
    let first_fast = gaits.iter().position(|&g| g == GaitId::TrotRun).expect("trot-run was reached");
    assert!(o.samples[first_fast].command > 1.0 && o.samples[first_fast].x < 4.0, "trot-run once the command passed 1 m/s, on the level");
    assert_eq!(*gaits.last().unwrap(), GaitId::Trot, "trot on the climb");
    assert!((0.5..=2.0).contains(&o.transition_time), "two transitions of T_s = 0.5 s: {:.2} s", o.transition_time);
    assert!((o.mean_speed - o.reference_speed).abs() < 0.1 * o.reference_speed.max(1.0), "kept pace: {:.2} against {:.2} m/s", o.mean_speed, o.reference_speed);
    // Without an incline map the method is refused, naming what it needs.
    let err = run_course(&model, &maps(), &config).unwrap_err().to_string();
    assert!(err.contains("needs an incline map"), "{err}");
}

/// The maps of `incline_maps()` per view of the ground ahead: on level ground at 1.5 m/s trot-run is
/// eligible (and cheapest) with nothing or a drop ahead, trot alone with a rise ahead, and the blind
/// map insures against the rise: trot.
fn preview_maps() -> StrategyMaps {
    let level = |fast: MapCell| {
        let e = |gait| MapCell::eligible(gait, GaitSet::EMPTY);
        let mut m = InclineMap::new(&[-10.0, 0.0, 10.0], &[0.5], &[0.5, 1.5]).unwrap();
        m.insert(0.5, -10.0, &[e(GaitId::Trot), e(GaitId::Trot)]).unwrap();
        m.insert(0.5, 0.0, &[e(GaitId::Trot), fast]).unwrap();
        m.insert(0.5, 10.0, &[e(GaitId::Trot), e(GaitId::Trot)]).unwrap();
        m
    };
    let (trot, both) = (MapCell::eligible(GaitId::Trot, GaitSet::EMPTY), MapCell::eligible(GaitId::TrotRun, GaitSet::of(GaitId::Trot)));
    maps().with_preview(PreviewMaps::new(level(trot), level(both), level(trot), level(both)).unwrap())
}

#[test]
fn the_lookahead_strategy_switches_for_a_climb_it_sees_before_reaching_it() {
    let model = RobotModel::go2();
    // 6 m level then 4 m up 10° at 1.5 m/s: the 3.75 m horizon (2.5 s) shows level ground at the start
    // (trot-run), then the climb: trot, switched on the level ground before the corner.
    let course = Course { name: "climb".into(), terrain: "sections:6/0,4/10".parse().unwrap(), speeds: SpeedPlan::Profile(vec![SpeedStep { from: 0.0, speed: 1.5 }]) };
    let config = CourseConfig { method: Method::Lookahead { c: 0.5 }, course, speed: 1.5, seed: 3, sensing: TerrainSensing::GroundTruth, actuators: Actuators::Go2, state: StateSource::GroundTruth, settings: Default::default() };
    let maps = preview_maps();
    let o = run_course(&model, &maps, &config).unwrap();
    assert!(o.success, "{:?}", o.fall_reason);
    assert_eq!(o.switches, 1, "trot-run, then trot for the climb");
    // The gaits walked (from the end of the stand) and where each began.
    let walked: Vec<&quadgait_experiments::strategy::CourseSample> = o.samples.iter().filter(|s| s.t >= 1.0).collect();
    let changes: Vec<(f64, GaitId)> = walked.iter().enumerate().filter(|(i, s)| *i == 0 || walked[i - 1].gait != s.gait).map(|(_, s)| (s.x, s.gait)).collect();
    assert_eq!(changes.iter().map(|c| c.1).collect::<Vec<_>>(), [GaitId::TrotRun, GaitId::Trot], "level ground ahead at the start, then the climb: {changes:?}");
    assert!((2.0..5.0).contains(&changes[1].0), "trot from x = {:.2} m: at least a metre before the corner at 6 m", changes[1].0);
    assert_eq!(o.selector.late, 0, "begun early enough: no change dropped as too near the corner");
    // Blind, the same maps' blind layer insures against the climb from the start: trot all the way.
    let blind = run_course(&model, &maps, &CourseConfig { method: Method::Adaptive { c: 0.5 }, ..config.clone() }).unwrap();
    assert!(blind.success && blind.switches == 0 && blind.samples.iter().all(|s| s.gait == GaitId::Trot));
    // Without the views' maps the method is refused, naming what it needs.
    let err = run_course(&model, &incline_maps(), &config).unwrap_err().to_string();
    assert!(err.contains("lookahead c=0.5 needs the incline maps of the views"), "{err}");
}

#[test]
fn methods_that_choose_alike_share_one_run_and_it_is_the_run_each_would_make() {
    let model = RobotModel::go2();
    // Below 1 m/s the hand-made map trots on both terrains: the paper's strategy is fixed trot there.
    let course = short_course();
    let plan = StrategyPlan { course: course.clone(), runs: 1, seed: 5, seeds: SeedSet::Development, sensing: TerrainSensing::GroundTruth, actuators: Actuators::Go2, state: StateSource::GroundTruth, jobs: 2, settings: Default::default() };
    let maps = maps();
    let speed = plan.speeds()[0];
    let (ours, trot) = (Method::MultiGait { c: 0.5 }, Method::Fixed(GaitId::Trot));
    assert!(speed < 1.0, "the seed's speed is below 1 m/s: {speed}");
    assert_eq!(maps.policy(ours, &course, speed), maps.policy(trot, &course, speed), "one policy: trot on both terrains");
    let runs = run_strategy(&model, &maps, &[trot, ours], &plan, &AtomicBool::new(false), None).unwrap();
    let alone = run_course(&model, &maps, &quadgait_experiments::strategy::course_config(ours, &plan, &plan.speeds(), 0)).unwrap();
    let json = |o: &quadgait_experiments::strategy::CourseOutcome| serde_json::to_string(o).unwrap();
    assert_eq!(json(&runs[1]), json(&alone), "the shared run is the one the method makes by itself");
    assert_eq!(runs[1].method, ours);
    // On a run above 1 m/s the policies differ and each method has its own run.
    let fast = StrategyPlan { course: Course { speeds: SpeedPlan::Profile(vec![SpeedStep { from: 0.0, speed: 1.5 }]), ..course }, ..plan };
    assert_ne!(maps.policy(ours, &fast.course, 1.5), maps.policy(trot, &fast.course, 1.5));
}
