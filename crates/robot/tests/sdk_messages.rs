//! The messages against Unitree's SDK for Python: the bytes Cyclone DDS serializes for a LowCmd and
//! a LowState built with the SDK decode to the same values quadgait builds, quadgait's encoding is
//! byte for byte the same, and its CRC equals the SDK's (which calls Unitree's compiled crc32_core).

mod support;

use std::process::Command;

use quadgait_robot::dds::{from_cdr, to_cdr};
use quadgait_robot::{crc32_of_cmd, crc32_of_state, LowCmd, LowState};

fn f(v: f64) -> f32 {
    v as f32
}

/// The LowCmd of `sdk_messages.py`'s `fill_cmd`.
fn cmd() -> LowCmd {
    let mut c = LowCmd { sn: [1, 2], version: [3, 4], bandwidth: 5, ..LowCmd::default() };
    for (i, m) in c.motor_cmd.iter_mut().enumerate() {
        let k = i as f64;
        m.mode = 1;
        (m.q, m.dq, m.tau, m.kp, m.kd) = (f(0.1 * k), f(-0.2 * k), f(0.3 * k), f(20.0 + k), f(0.5 + 0.1 * k));
        m.reserve = [i as u32, 2 * i as u32, 3 * i as u32];
    }
    c.bms_cmd.off = 1;
    c.bms_cmd.reserve = [1, 2, 3];
    c.wireless_remote = std::array::from_fn(|k| k as u8);
    c.led = std::array::from_fn(|k| k as u8 + 1);
    c.fan = [7, 8];
    c.gpio = 9;
    c.reserve = 10;
    c
}

/// The LowState of `sdk_messages.py`'s `fill_state`.
fn state() -> LowState {
    let mut s = LowState { head: [0xFE, 0xEF], sn: [11, 12], version: [13, 14], bandwidth: 15, ..LowState::default() };
    s.imu_state.quaternion = [f(0.9), f(0.1), f(0.2), f(0.3)];
    s.imu_state.gyroscope = [f(0.4), f(0.5), f(0.6)];
    s.imu_state.accelerometer = [f(0.7), f(0.8), f(9.81)];
    s.imu_state.rpy = [f(0.01), f(0.02), f(0.03)];
    s.imu_state.temperature = 33;
    for (i, m) in s.motor_state.iter_mut().enumerate() {
        let k = i as f64;
        m.mode = 1;
        (m.q, m.dq, m.ddq, m.tau_est) = (f(0.1 * k), f(-0.2 * k), f(0.05 * k), f(1.5 * k));
        (m.q_raw, m.dq_raw, m.ddq_raw) = (f(0.01 * k), f(0.02 * k), f(0.03 * k));
        m.temperature = 40 + i as u8;
        m.lost = i as u32;
        m.reserve = [i as u32, i as u32 + 1];
    }
    let b = &mut s.bms_state;
    (b.version_high, b.version_low, b.status, b.soc) = (1, 2, 3, 90);
    b.current = -1500;
    b.cycle = 12;
    b.bq_ntc = [25, 26];
    b.mcu_ntc = [27, 28];
    b.cell_vol = std::array::from_fn(|k| 3700 + k as u16);
    s.foot_force = [10, 20, 30, 40];
    s.foot_force_est = [-1, -2, -3, -4];
    s.tick = 123456;
    s.wireless_remote = std::array::from_fn(|k| ((3 * k) % 256) as u8);
    s.bit_flag = 1;
    s.adc_reel = 0.5;
    (s.temperature_ntc1, s.temperature_ntc2) = (30, 31);
    (s.power_v, s.power_a) = (28.5, 3.25);
    s.fan_frequency = [100, 200, 300, 400];
    s.reserve = 77;
    s
}

fn hex(s: &str) -> Vec<u8> {
    (0..s.len()).step_by(2).map(|i| u8::from_str_radix(&s[i..i + 2], 16).unwrap()).collect()
}

#[test]
fn messages_and_crc_match_unitrees_sdk() {
    let (Some(third_party), Some(python)) = (support::third_party("messages_and_crc_match_unitrees_sdk"), support::unitree_python("messages_and_crc_match_unitrees_sdk")) else { return };
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/sdk_messages.py");
    let out = Command::new(python).arg(script).env("PYTHONPATH", third_party.join("unitree_sdk2_python")).output().expect("python runs");
    assert!(out.status.success(), "sdk_messages.py failed: {}", String::from_utf8_lossy(&out.stderr));
    let sdk: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON from sdk_messages.py");

    let sdk_cmd = hex(sdk["cmd"].as_str().unwrap());
    assert_eq!(from_cdr::<LowCmd>(&sdk_cmd).expect("the SDK's LowCmd decodes"), cmd());
    assert_eq!(to_cdr(&cmd()).unwrap(), sdk_cmd, "LowCmd bytes");
    assert_eq!(u64::from(crc32_of_cmd(&cmd())), sdk["cmd_crc"].as_u64().unwrap(), "LowCmd CRC");
    assert_eq!(u64::from(crc32_of_cmd(&LowCmd { head: [0, 0], level_flag: 0, ..LowCmd::default() })), sdk["default_cmd_crc"].as_u64().unwrap(), "CRC of the SDK's default LowCmd");

    let sdk_state = hex(sdk["state"].as_str().unwrap());
    assert_eq!(from_cdr::<LowState>(&sdk_state).expect("the SDK's LowState decodes"), state());
    assert_eq!(to_cdr(&state()).unwrap(), sdk_state, "LowState bytes");
    assert_eq!(u64::from(crc32_of_state(&state())), sdk["state_crc"].as_u64().unwrap(), "LowState CRC");
}
