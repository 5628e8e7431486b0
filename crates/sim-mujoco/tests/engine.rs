//! The MuJoCo engine against MuJoCo itself and against physics: the Python `mujoco` package (the same
//! library, 3.17.0) stepping the scene the engine compiled with the torques the engine applied gives
//! the same trajectory bit for bit; a Go2 held by joint PD stands on its four feet carrying its weight;
//! the terrain's geometry is where quadgait's terrain says.

#[path = "../../../tests/support/skip.rs"]
mod skip;

use quadgait_model::{home_pose, Ground, MotorCommand, Terrain, JOINT_COUNT};
use quadgait_sim_mujoco::{MujocoConfig, MujocoSim};

/// The home pose held by joint PD (Unitree's stand gains, `stand_go2.py`: kp 50, kd 3.5).
fn hold(q: &[f64; JOINT_COUNT]) -> [MotorCommand; JOINT_COUNT] {
    q.map(|q| MotorCommand { tau: 0.0, q, qd: 0.0, kp: 50.0, kd: 3.5 })
}

/// The Go2's mass in Unitree's MJCF (kg): the sum of its bodies.
const MJCF_MASS: f64 = 15.206408;

#[test]
fn a_go2_held_by_joint_pd_stands_on_its_four_feet_carrying_its_weight() {
    let mut sim = MujocoSim::new(&Terrain::flat(), MujocoConfig::default()).unwrap();
    let q = home_pose();
    sim.spawn_standing(&q, 0.0, 0.0, 0.0).unwrap();
    for _ in 0..1000 {
        sim.step_commands(&hold(&q)).unwrap();
    }
    let s = *sim.state();
    assert!((s.time - 2.0).abs() < 1e-9, "{}", s.time);
    assert!((0.25..0.35).contains(&s.base_position.z), "base height {}", s.base_position.z);
    assert!(s.base_linear_velocity.norm() < 1e-3, "at rest: {}", s.base_linear_velocity);
    let (roll, pitch, _) = s.roll_pitch_yaw();
    assert!(roll.abs() < 0.02 && pitch.abs() < 0.05, "level: roll {roll}, pitch {pitch}");
    let feet = sim.foot_contacts();
    assert!(feet.iter().all(|f| f.in_contact && f.normal.z > 0.99), "{feet:?}");
    let carried: f64 = feet.iter().map(|f| f.normal_force).sum();
    let weight = MJCF_MASS * 9.81;
    assert!((carried - weight).abs() < 0.02 * weight, "the feet carry {carried:.1} N of {weight:.1} N");
    assert_eq!(sim.non_foot_ground_contact(), None);
    // The MJCF's IMU at rest: gravity's reaction, no rotation.
    let imu = sim.sensors();
    assert!((imu.accelerometer.z - 9.81).abs() < 0.05 && imu.gyroscope.norm() < 1e-3, "{imu:?}");
    // The joint sensors are MuJoCo's of the step's start (mj_step computes them before integrating):
    // at rest within a step's creep of the state.
    for i in 0..JOINT_COUNT {
        assert!((imu.q[i] - s.q[i]).abs() < 1e-4, "joint {i}: the sensor {} against the state {}", imu.q[i], s.q[i]);
    }
}

#[test]
fn the_ground_is_where_the_terrain_says_on_a_slope_and_a_course() {
    for spec in ["slope:12", "up-down:flat=2,up=3,down=3,deg=12", "slope:-12"] {
        let terrain = Terrain::parse(spec).unwrap();
        let mut sim = MujocoSim::new(&terrain, MujocoConfig::default()).unwrap();
        let q = home_pose();
        for x in [0.5, 3.0, 4.5, 6.5] {
            sim.spawn_standing(&q, x, 0.0, 0.0).unwrap();
            for _ in 0..250 {
                sim.step_commands(&hold(&q)).unwrap();
            }
            let s = sim.state();
            let p = s.base_position;
            let above = (p.z - terrain.height(p.x, p.y)) * terrain.normal(p.x, p.y).z;
            assert!((0.22..0.36).contains(&above), "{spec} at x = {x}: the base {above:.3} m above the ground");
            assert!(sim.foot_contacts().iter().all(|f| f.in_contact), "{spec} at x = {x}: {:?}", sim.foot_contacts());
            let normal = terrain.normal(p.x, p.y);
            for f in sim.foot_contacts() {
                assert!(f.normal.dot(&normal) > 0.95 || (x - 5.0).abs() < 0.6, "{spec} at x = {x}: contact normal {} against the ground's {normal}", f.normal);
            }
        }
    }
}

#[test]
fn settings_out_of_range_are_refused_naming_the_field() {
    for (config, field) in [
        (MujocoConfig { dt: 0.0, ..MujocoConfig::default() }, "dt"),
        (MujocoConfig { friction: Some(-0.1), ..MujocoConfig::default() }, "friction"),
        (MujocoConfig { command_delay: 0.003, ..MujocoConfig::default() }, "command_delay"),
    ] {
        let e = MujocoSim::new(&Terrain::flat(), config).err().unwrap().to_string();
        assert!(e.contains(field), "{e}");
    }
    let mut sim = MujocoSim::new(&Terrain::flat(), MujocoConfig::default()).unwrap();
    let mut bad = hold(&home_pose());
    bad[4].q = f64::NAN;
    assert!(sim.step_commands(&bad).unwrap_err().to_string().contains("joint 4: q = NaN"));
}

#[test]
fn a_command_delay_holds_the_commands_back_by_whole_steps() {
    let mut plain = MujocoSim::new(&Terrain::flat(), MujocoConfig::default()).unwrap();
    let mut late = MujocoSim::new(&Terrain::flat(), MujocoConfig { command_delay: 0.004, ..MujocoConfig::default() }).unwrap();
    let q = home_pose();
    for sim in [&mut plain, &mut late] {
        sim.spawn_standing(&q, 0.0, 0.0, 0.0).unwrap();
    }
    let commands: Vec<_> = (0..20).map(|k| [MotorCommand::torque(0.5 * k as f64); JOINT_COUNT]).collect();
    let mut applied = (vec![], vec![]);
    for c in &commands {
        plain.step_commands(c).unwrap();
        late.step_commands(c).unwrap();
        applied.0.push(plain.applied_torques()[0]);
        applied.1.push(late.applied_torques()[0]);
    }
    assert_eq!(&applied.1[..2], &[0.0, 0.0]);
    assert_eq!(&applied.1[2..], &applied.0[..18]);
}

/// Python's MuJoCo steps `xml` from `qpos0` with `ctrl` (one row per step) and prints qpos and qvel
/// after every step.
const REFERENCE: &str = r#"
import json, sys
import mujoco
case = json.load(open(sys.argv[1]))
assert mujoco.__version__ == "3.17.0", mujoco.__version__
model = mujoco.MjModel.from_xml_string(case["xml"])
data = mujoco.MjData(model)
data.qpos[:] = case["qpos0"]
mujoco.mj_forward(model, data)
out = []
for ctrl in case["ctrl"]:
    data.ctrl[:] = ctrl
    mujoco.mj_step(model, data)
    out.append([data.qpos.tolist(), data.qvel.tolist()])
json.dump(out, open(sys.argv[2], "w"))
"#;

#[test]
fn the_engine_steps_the_go2_as_mujoco_itself_does() {
    let test = "the_engine_steps_the_go2_as_mujoco_itself_does";
    let Some(python) = std::env::var_os("QUADGAIT_MUJOCO_PYTHON") else {
        skip::skip(test, "QUADGAIT_MUJOCO_PYTHON is not set (run through scripts/mujoco)", skip::Cause::MissingDependency);
        return;
    };
    // A trot-like joint motion on a 12° slope: contacts made and broken, the motors at their limits.
    let terrain = Terrain::parse("slope:12").unwrap();
    let mut sim = MujocoSim::new(&terrain, MujocoConfig::default()).unwrap();
    let home = home_pose();
    sim.spawn_standing(&home, 1.0, 0.0, 0.3).unwrap();
    let qpos0 = sim.qpos_qvel().0.to_vec();
    let mut ctrl = Vec::new();
    let mut ours = Vec::new();
    for k in 0..1500 {
        let t = k as f64 * 0.002;
        let q: [f64; JOINT_COUNT] = std::array::from_fn(|i| {
            let leg = i / 3;
            let phase = if leg == 0 || leg == 3 { 0.0 } else { std::f64::consts::PI };
            home[i] + if i % 3 == 0 { 0.0 } else { 0.4 * (2.0 * std::f64::consts::PI * 2.5 * t + phase).sin() }
        });
        let commands = q.map(|q| MotorCommand { tau: 0.0, q, qd: 0.0, kp: 80.0, kd: 2.0 });
        sim.step_commands(&commands).unwrap();
        // The MJCF lists its actuators in canonical order (FR, FL, RR, RL; hip, thigh, calf).
        ctrl.push(sim.applied_torques().to_vec());
        let (p, v) = sim.qpos_qvel();
        ours.push((p.to_vec(), v.to_vec()));
    }
    let dir = std::env::temp_dir().join(format!("quadgait-mujoco-reference-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let case = serde_json::json!({ "xml": sim.xml(), "qpos0": qpos0, "ctrl": ctrl });
    std::fs::write(dir.join("case.json"), case.to_string()).unwrap();
    std::fs::write(dir.join("reference.py"), REFERENCE).unwrap();
    let out = std::process::Command::new(python).arg(dir.join("reference.py")).arg(dir.join("case.json")).arg(dir.join("out.json")).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let theirs: Vec<(Vec<f64>, Vec<f64>)> = serde_json::from_str(&std::fs::read_to_string(dir.join("out.json")).unwrap()).unwrap();
    assert_eq!(theirs.len(), ours.len());
    for (k, (a, b)) in ours.iter().zip(&theirs).enumerate() {
        assert_eq!(a, b, "step {k}: qpos and qvel differ from MuJoCo's own");
    }
    // The motion did something: the robot moved.
    assert!(ours.last().unwrap().0[..3].iter().zip(&qpos0[..3]).any(|(a, b)| (a - b).abs() > 0.01));
    let _ = std::fs::remove_dir_all(&dir);
}
