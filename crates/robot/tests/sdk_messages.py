"""Builds a LowCmd and a LowState with Unitree's SDK for Python and prints, as JSON, their serialized
bytes (Cyclone DDS's CDR, hex) and the SDK's CRC of each. Used by sdk_messages.rs; the values here and
there are the same by construction (see `fill_*`)."""
import json

from unitree_sdk2py.idl.default import unitree_go_msg_dds__LowCmd_, unitree_go_msg_dds__LowState_
from unitree_sdk2py.utils.crc import CRC


def fill_cmd(c):
    c.head = [0xFE, 0xEF]
    c.level_flag = 0xFF
    c.frame_reserve = 0
    c.sn = [1, 2]
    c.version = [3, 4]
    c.bandwidth = 5
    for i in range(20):
        m = c.motor_cmd[i]
        m.mode = 1
        m.q, m.dq, m.tau, m.kp, m.kd = 0.1 * i, -0.2 * i, 0.3 * i, 20.0 + i, 0.5 + 0.1 * i
        m.reserve = [i, 2 * i, 3 * i]
    c.bms_cmd.off = 1
    c.bms_cmd.reserve = [1, 2, 3]
    c.wireless_remote = [k for k in range(40)]
    c.led = [k + 1 for k in range(12)]
    c.fan = [7, 8]
    c.gpio = 9
    c.reserve = 10
    c.crc = 0


def fill_state(s):
    s.head = [0xFE, 0xEF]
    s.level_flag = 0
    s.frame_reserve = 0
    s.sn = [11, 12]
    s.version = [13, 14]
    s.bandwidth = 15
    s.imu_state.quaternion = [0.9, 0.1, 0.2, 0.3]
    s.imu_state.gyroscope = [0.4, 0.5, 0.6]
    s.imu_state.accelerometer = [0.7, 0.8, 9.81]
    s.imu_state.rpy = [0.01, 0.02, 0.03]
    s.imu_state.temperature = 33
    for i in range(20):
        m = s.motor_state[i]
        m.mode = 1
        m.q, m.dq, m.ddq, m.tau_est = 0.1 * i, -0.2 * i, 0.05 * i, 1.5 * i
        m.q_raw, m.dq_raw, m.ddq_raw = 0.01 * i, 0.02 * i, 0.03 * i
        m.temperature = 40 + i
        m.lost = i
        m.reserve = [i, i + 1]
    b = s.bms_state
    b.version_high, b.version_low, b.status, b.soc = 1, 2, 3, 90
    b.current = -1500
    b.cycle = 12
    b.bq_ntc = [25, 26]
    b.mcu_ntc = [27, 28]
    b.cell_vol = [3700 + k for k in range(15)]
    s.foot_force = [10, 20, 30, 40]
    s.foot_force_est = [-1, -2, -3, -4]
    s.tick = 123456
    s.wireless_remote = [(3 * k) % 256 for k in range(40)]
    s.bit_flag = 1
    s.adc_reel = 0.5
    s.temperature_ntc1 = 30
    s.temperature_ntc2 = 31
    s.power_v = 28.5
    s.power_a = 3.25
    s.fan_frequency = [100, 200, 300, 400]
    s.reserve = 77
    s.crc = 0


cmd = unitree_go_msg_dds__LowCmd_()
fill_cmd(cmd)
state = unitree_go_msg_dds__LowState_()
fill_state(state)
crc = CRC()
print(json.dumps({
    "cmd": cmd.serialize().hex(), "cmd_crc": crc.Crc(cmd),
    "state": state.serialize().hex(), "state_crc": crc.Crc(state),
    "default_cmd_crc": crc.Crc(unitree_go_msg_dds__LowCmd_()),
}))
