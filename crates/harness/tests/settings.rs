//! The settings document: laid over a command's defaults, refused with file, line and field.

use quadgait_control::SwingLaw;
use quadgait_gait_core::GaitId;
use quadgait_harness::{Actuators, Settings, SettingsError, StudySettings, TrialConfig};
use quadgait_model::TerrainSpec;
use quadgait_runtime::RuntimeConfig;

fn trial() -> TrialConfig {
    TrialConfig::new(GaitId::Trot, 1.0, TerrainSpec::Flat).with_actuators(Actuators::Go2)
}

fn parse(text: &str) -> Result<Settings, SettingsError> {
    Settings::parse(text, "settings.toml")
}

#[test]
fn a_document_changes_what_it_names_and_nothing_else() {
    let doc = parse(
        "[controller]\nmu = 0.5\n\n[controller.swing.laws]\ntrot = { joint = { stiffness = 0.7, damping = 1.0 } }\n\n\
         [plant.actuators.motors.calf]\narmature = 0.03\n\n[sensors]\nimu_rate = 250\n",
    )
    .unwrap();
    let mut changed = trial();
    doc.apply_to_trial(&mut changed).unwrap();
    let mut expected = trial();
    expected.controller.mu = 0.5;
    expected.controller.swing.laws[GaitId::Trot.index()] = SwingLaw::Joint { stiffness: 0.7, damping: 1.0 };
    expected.sim.actuators.motors[2].armature = 0.03;
    expected.sensors.imu_rate = 250.0;
    assert_eq!(StudySettings::of(&changed), StudySettings::of(&expected));
    assert_ne!(StudySettings::of(&changed), StudySettings::of(&trial()), "the document changed something");
}

#[test]
fn empty_sections_leave_every_setting_bit_identical() {
    let doc = parse("[runtime]\n[controller]\n[estimator]\n[policy]\n[plant]\n[sensors]\n").unwrap();
    let mut t = trial();
    doc.apply_to_trial(&mut t).unwrap();
    assert_eq!(StudySettings::of(&t), StudySettings::of(&trial()));
    // The daemon's defaults, with the optional settings set, through TOML and back.
    let mut base = RuntimeConfig::at_loop_hz(500.0);
    base.walk_duration = Some(8.0);
    base.foot_force_trust = Some([12.0, 30.0]);
    base.sequence = vec![(0.0, GaitId::Trot), (4.0, GaitId::Walk)];
    base.start.gait = None;
    base.start.forward = 0.7;
    assert_eq!(doc.runtime(&base).unwrap(), base);
}

#[test]
fn the_daemon_keeps_its_own_defaults_under_a_document() {
    let doc = parse("[controller]\nmu = 0.5\n[controller.swing]\napex_height = 0.09\n[runtime]\nwalk_after = 0.5\n").unwrap();
    let base = RuntimeConfig::at_loop_hz(500.0);
    let runtime = doc.runtime(&base).unwrap();
    assert_eq!(runtime.controller.mu, 0.5);
    assert_eq!(runtime.walk_after, 0.5);
    // What the daemon's defaults set and a study's do not: kept, not reset to the controller's defaults.
    assert!(runtime.controller.stand_over_feet && runtime.controller.swing.on_motors);
    assert_eq!(runtime.controller.swing.laws, base.controller.swing.laws);
    let swing = quadgait_control::SwingConfig { apex_height: 0.09, ..base.controller.swing };
    assert_eq!(runtime, RuntimeConfig { walk_after: 0.5, controller: quadgait_control::ControllerConfig { mu: 0.5, swing, ..base.controller }, ..base.clone() });
    // The same document over a study's trial keeps the study's.
    let mut t = trial();
    doc.apply_to_trial(&mut t).unwrap();
    assert!(!t.controller.stand_over_feet && !t.controller.swing.on_motors);
}

#[test]
fn an_unknown_field_or_a_wrong_type_is_refused_with_file_line_and_field() {
    let e = parse("[controller]\nmu = 0.5\n\n[controller.swing]\napex_hieght = 0.1\n").unwrap_err();
    assert_eq!((e.file.as_str(), e.line), ("settings.toml", Some(5)), "{e}");
    assert!(e.reason.contains("[controller.swing]") && e.reason.contains("apex_hieght") && e.reason.contains("apex_height"), "{e}");
    let e = parse("[controller.mpc]\nhorizon = \"ten\"\n").unwrap_err();
    assert_eq!(e.line, Some(2), "{e}");
    assert!(e.reason.contains("[controller.mpc]") && e.reason.contains("ten"), "{e}");
    let e = parse("[contoller]\nmu = 0.5\n").unwrap_err();
    assert_eq!(e.line, Some(1), "{e}");
    assert!(e.reason.contains("contoller") && e.reason.contains("controller"), "{e}");
    let e = parse("[plant]\nfriction = 0.6\n\nmu = 0.5\n").unwrap_err();
    assert!(e.reason.contains("[plant]") && e.reason.contains("`mu`"), "a key in the wrong table: {e}");
    let e = parse("# settings\nseed = 3\n").unwrap_err();
    assert_eq!(e.line, Some(2), "{e}");
    assert!(e.reason.contains("unknown section `seed`"), "{e}");
    let kwargs: toml::Table = toml::from_str("[sensor]\nimu_rate = 250\n").unwrap();
    let e = Settings::from_table(kwargs, "keyword arguments").unwrap_err();
    assert!(e.reason.contains("unknown section `sensor`") && e.reason.contains("`sensors`"), "{e}");
    let e = parse("[controller.swing.laws]\ngallop = \"cartesian\"\n").unwrap_err();
    assert!(e.reason.contains("gallop"), "{e}");
    let e = parse("[runtime]\ncontroller = { mu = 0.5 }\n").unwrap_err();
    assert!(e.reason.contains("unknown field `controller`"), "the controller has its own section: {e}");
    assert!(e.to_string().starts_with("settings.toml:"), "{e}");
}

#[test]
fn a_value_that_cannot_work_is_refused_naming_its_field() {
    let refused = |text: &str| {
        let doc = parse(text).unwrap();
        doc.apply_to_trial(&mut trial()).map(|_| panic!("{text} is accepted")).unwrap_err().reason
    };
    assert!(refused("[controller]\nmu = -1.0\n").starts_with("controller.mu:"));
    assert!(refused("[controller.mpc]\nhorizon = 40\n").starts_with("controller.mpc.horizon:"));
    assert!(refused("[plant]\ndt = 0.5\n").starts_with("plant.dt:"));
    assert!(refused("[plant.actuators]\ncommand_delay = 0.0015\n").starts_with("plant.actuators.command_delay:"));
    assert!(refused("[sensors]\nimu_rate = -1.0\n").starts_with("sensors.imu_rate:"));
    assert!(refused("[estimator]\nposition_noise = -1.0\n").starts_with("estimator.position_noise:"));
    assert!(refused("[plant.actuators]\nkind = \"ideal\"\n").starts_with("plant.actuators.kind:"), "the world is --actuators'");
    let doc = parse("[runtime.start]\nforward = 9.0\n").unwrap();
    let e = doc.runtime(&RuntimeConfig::at_loop_hz(500.0)).unwrap_err();
    assert!(e.reason.starts_with("start.forward:"), "{e}");
    let e = parse("[policy.selector]\nmin_dwell = -1.0\n").unwrap().policy().unwrap_err();
    assert!(e.reason.starts_with("policy.selector.min_dwell:"), "{e}");
}

#[test]
fn sections_a_command_does_not_read_are_named() {
    let doc = parse("[runtime]\nwalk_after = 0.5\n[plant]\nfriction = 0.6\n").unwrap();
    assert_eq!(doc.unused(&Settings::STUDY), vec!["runtime"]);
    assert_eq!(doc.unused(&Settings::DAEMON), vec!["plant"]);
    let note = doc.unused_note("quadgait daemon", &Settings::DAEMON).unwrap();
    assert!(note.contains("settings.toml") && note.contains("[plant]"), "{note}");
    assert!(Settings::default().unused_note("quadgait run", &Settings::STUDY).is_none());
}

#[test]
fn keyword_sections_lay_over_a_file_and_are_checked_alike() {
    let file = parse("[controller]\nmu = 0.5\nf_max = 200.0\n").unwrap();
    let over: toml::Table = toml::from_str("[controller]\nmu = 0.4\n").unwrap();
    let both = file.laid_under(&over, "keyword arguments").unwrap();
    let mut t = trial();
    both.apply_to_trial(&mut t).unwrap();
    assert_eq!((t.controller.mu, t.controller.f_max), (0.4, 200.0));
    let bad: toml::Table = toml::from_str("[controller]\nmew = 0.4\n").unwrap();
    let e = file.laid_under(&bad, "keyword arguments").unwrap_err();
    assert!(e.file == "keyword arguments" && e.reason.starts_with("[controller]: unknown field `mew`"), "{e}");
}

#[test]
fn the_documented_example_is_a_valid_document() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/settings.md")).unwrap();
    let example = doc.split("## An example").nth(1).and_then(|s| s.split("```toml\n").nth(1)).and_then(|s| s.split("```").next()).expect("the example");
    let settings = Settings::parse(example, "docs/settings.md").unwrap();
    let runtime = settings.runtime(&RuntimeConfig::at_loop_hz(500.0)).unwrap();
    assert_eq!((runtime.walk_after, runtime.limits.forward, runtime.controller.mu), (0.6, [0.0, 2.0], 0.5));
    assert_eq!(runtime.controller.swing.laws[GaitId::Walk.index()], SwingLaw::Joint { stiffness: 1.0, damping: 1.0 });
    assert_eq!(settings.policy().unwrap().selector.min_dwell, 1.5);
    let mut t = trial();
    settings.apply_to_trial(&mut t).unwrap();
    assert!(t.sensors.foot_forces && t.sim.friction == 0.6);
}

#[test]
fn an_engine_section_comes_first_and_the_plant_and_command_line_adjust_it() {
    let doc = parse("[engine]\nname = \"mujoco\"\n").unwrap();
    let mut t = trial();
    let applied = doc.apply_to_trial(&mut t);
    if !cfg!(feature = "mujoco") {
        assert!(applied.unwrap_err().reason.contains("this build has no mujoco engine"));
        return;
    }
    applied.unwrap();
    assert_eq!((t.engine, t.sim.dt, t.sim.friction), (quadgait_harness::Engine::Mujoco, 0.002, 0.4));
    // `[plant]` is laid over the engine's step and friction; the command line's friction over both.
    let finer = parse("[engine]\nname = \"mujoco\"\n\n[plant]\ndt = 0.001\nfriction = 0.6\n").unwrap();
    let mut t = trial();
    finer.apply_to_trial(&mut t).unwrap();
    assert_eq!((t.sim.dt, t.sim.friction), (0.001, 0.6));
    let mut t = trial();
    finer.with_engine(None, Some(0.9)).unwrap().apply_to_trial(&mut t).unwrap();
    assert_eq!((t.engine, t.sim.friction), (quadgait_harness::Engine::Mujoco, 0.9));
    let mut t = trial();
    Settings::default().with_engine(Some(quadgait_harness::Engine::Mujoco), None).unwrap().apply_to_trial(&mut t).unwrap();
    assert_eq!(StudySettings::of(&t).engine, quadgait_harness::Engine::Mujoco);
    let e = parse("[engine]\nname = \"bullet\"\n").unwrap_err();
    assert!(e.to_string().contains("settings.toml:2") && e.to_string().contains("unknown variant `bullet`"), "{e}");
}
