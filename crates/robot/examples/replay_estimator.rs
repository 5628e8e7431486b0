//! Replays a `quadgait daemon --record run.jsonl` through the state estimator, with settings from the
//! environment, against a truth log of the same run (unitree_mujoco's `headless.py --log`), and prints
//! the vertical and forward velocity errors over the walk. For tuning the estimator on a simulator's
//! data without running it:
//!
//! `cargo run --release -p quadgait-robot --example replay_estimator -- run.jsonl truth.jsonl`
//! (variables: FOOT_VELOCITY_NOISE, FOOT_VELOCITY_NOISE_VERTICAL, VELOCITY_NOISE, TRUST_POWER, OFFSET).

use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use quadgait_estimation::{EstimatorConfig, EstimatorInput, ImuReading, JointReading, StartPose, StateEstimator};
use quadgait_model::{RobotModel, LEG_COUNT};

fn arr<const N: usize>(v: &serde_json::Value) -> [f64; N] {
    std::array::from_fn(|i| v[i].as_f64().unwrap())
}

fn env(name: &str) -> Option<f64> {
    std::env::var(name).ok().and_then(|v| v.parse().ok())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let recs: Vec<serde_json::Value> = std::fs::read_to_string(&args[1]).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let truth: Vec<serde_json::Value> = std::fs::read_to_string(&args[2]).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let mut config = EstimatorConfig::default();
    if let Some(v) = env("FOOT_VELOCITY_NOISE") {
        config.foot_velocity_noise = v;
    }
    if let Some(v) = env("FOOT_VELOCITY_NOISE_VERTICAL") {
        config.foot_velocity_noise_vertical = v;
    }
    if let Some(v) = env("VELOCITY_NOISE") {
        config.velocity_noise = v;
    }
    let power = env("TRUST_POWER").unwrap_or(1.0);
    // Align: the first sample whose estimated (recorded) / true forward speed passes 0.2 m/s.
    let t_rec = recs.iter().find(|r| r["telemetry"]["velocity"][0].as_f64().unwrap() > 0.2).unwrap()["telemetry"]["time"].as_f64().unwrap();
    let t_true = truth.iter().find(|d| d["vel"][0].as_f64().unwrap() > 0.2).unwrap()["t"].as_f64().unwrap();
    // OFFSET (s): the truth's time minus the record's, where the speed test above misaligns them.
    let offset = env("OFFSET").unwrap_or(t_true - t_rec);
    let model = RobotModel::go2();
    let mut estimator: Option<StateEstimator> = None;
    let (mut n, mut sz, mut sx, mut bias) = (0.0, 0.0, 0.0, 0.0);
    let mut last_err = 0.0;
    let mut first_err: Option<f64> = None;
    let mut last_time: Option<f64> = None;
    for r in &recs {
        let phase = r["phase"].as_str().unwrap();
        if !matches!(phase, "balance" | "walk" | "stopping") {
            continue;
        }
        let t = &r["telemetry"];
        let [w, x, y, z] = arr::<4>(&t["orientation"]);
        let imu = ImuReading { orientation: UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z)), gyroscope: Vector3::from(arr::<3>(&t["gyroscope"])), accelerometer: Vector3::from(arr::<3>(&t["accelerometer"])) };
        let joints = JointReading { q: arr::<12>(&t["q"]), qd: arr::<12>(&t["qd"]) };
        let trust: [f64; LEG_COUNT] = arr::<4>(&t["contact_trust"]).map(|v: f64| v.powf(power));
        let e = estimator.get_or_insert_with(|| StateEstimator::new(&model, config, &StartPose { position: Vector3::from(arr::<3>(&t["position"])), imu, joints }).unwrap());
        // Each recorded period once, over the time since the one before (the loop's rate).
        let now = t["time"].as_f64().unwrap();
        let dt = last_time.map_or(0.002, |l| now - l);
        last_time = Some(now);
        e.update(&EstimatorInput { dt, imu: Some(imu), joints, contact_trust: trust }).unwrap();
        let time = now + offset;
        if phase != "walk" {
            continue;
        }
        let Some(d) = truth.iter().find(|d| d["t"].as_f64().unwrap() >= time) else { break };
        let est = e.estimate();
        let dz = est.velocity.z - d["vel"][2].as_f64().unwrap();
        let dx = est.velocity.x - d["vel"][0].as_f64().unwrap();
        n += 1.0;
        sz += dz * dz;
        sx += dx * dx;
        bias += dz;
        last_err = est.position.z - d["pos"][2].as_f64().unwrap();
        first_err.get_or_insert(last_err);
    }
    println!("walk samples {n}: vz RMSE {:.3} bias {:+.3} m/s, vx RMSE {:.3} m/s, height drift over the walk {:+.3} m", (sz / n).sqrt(), bias / n, (sx / n).sqrt(), last_err - first_err.unwrap_or(0.0));
}
