//! Unitree SDK2's low-level messages of the Go2 (`unitree_go::msg::dds_`), field by field in the
//! order and with the types of their IDL, so that serde's CDR encoding of them is the wire format
//! Unitree's own DDS peers read and write.
//!
//! Layout source: the IDL-generated types of Unitree's SDK for Python
//! (`unitree_sdk2py/idl/unitree_go/msg/dds_/_LowState_.py`, `_LowCmd_.py`, `_MotorState_.py`,
//! `_MotorCmd_.py`, `_IMUState_.py`, `_BmsState_.py`, `_BmsCmd_.py`).

use serde::{Deserialize, Serialize};
use serde_big_array::BigArray;

/// Motor slots in a message (the Go2 uses the first twelve).
pub const MOTOR_SLOTS: usize = 20;
/// Motors of the Go2, in the SDK's order FR, FL, RR, RL × hip, thigh, calf (quadgait's canonical order).
pub const GO2_MOTORS: usize = 12;
/// The DDS type name of [`LowState`].
pub const LOW_STATE_TYPE: &str = "unitree_go::msg::dds_::LowState_";
/// The DDS type name of [`LowCmd`].
pub const LOW_CMD_TYPE: &str = "unitree_go::msg::dds_::LowCmd_";
/// The topic the robot publishes its state on.
pub const LOW_STATE_TOPIC: &str = "rt/lowstate";
/// The topic the robot takes its commands from.
pub const LOW_CMD_TOPIC: &str = "rt/lowcmd";
/// `head` of a Go2 LowCmd (Unitree's examples: 0xFE, 0xEF).
pub const LOW_CMD_HEAD: [u8; 2] = [0xFE, 0xEF];
/// `level_flag` of a low-level command (Unitree's `LOWLEVEL`).
pub const LOW_LEVEL: u8 = 0xFF;
/// Motor `mode` that enables a motor's servo (Unitree's examples: 0x01; 0 = off).
pub const MOTOR_SERVO: u8 = 0x01;

/// `IMUState_`: the body IMU as the robot's own filter reports it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ImuState {
    /// Orientation (w, x, y, z), base frame to world.
    pub quaternion: [f32; 4],
    /// Angular velocity in the IMU frame (rad/s).
    pub gyroscope: [f32; 3],
    /// Specific force in the IMU frame (m/s²; +g up at rest).
    pub accelerometer: [f32; 3],
    /// Roll, pitch, yaw (rad).
    pub rpy: [f32; 3],
    /// Temperature (°C).
    pub temperature: u8,
}

/// `MotorState_`: one motor's measured state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MotorState {
    /// Mode the driver is in.
    pub mode: u8,
    /// Joint angle (rad).
    pub q: f32,
    /// Joint velocity (rad/s).
    pub dq: f32,
    /// Joint acceleration (rad/s²).
    pub ddq: f32,
    /// Estimated joint torque (N·m).
    pub tau_est: f32,
    /// Raw angle.
    pub q_raw: f32,
    /// Raw velocity.
    pub dq_raw: f32,
    /// Raw acceleration.
    pub ddq_raw: f32,
    /// Winding temperature (°C).
    pub temperature: u8,
    /// Lost-frame counter.
    pub lost: u32,
    /// Reserved.
    pub reserve: [u32; 2],
}

/// `BmsState_`: the battery.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BmsState {
    /// Firmware version, high byte.
    pub version_high: u8,
    /// Firmware version, low byte.
    pub version_low: u8,
    /// Status.
    pub status: u8,
    /// State of charge (%).
    pub soc: u8,
    /// Current (mA; negative discharging).
    pub current: i32,
    /// Charge cycles.
    pub cycle: u16,
    /// Battery temperatures.
    pub bq_ntc: [u8; 2],
    /// Board temperatures.
    pub mcu_ntc: [u8; 2],
    /// Cell voltages (mV).
    pub cell_vol: [u16; 15],
}

/// `LowState_` (`rt/lowstate`): what the robot senses, published at 500 Hz.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LowState {
    /// Frame head.
    pub head: [u8; 2],
    /// Level flag.
    pub level_flag: u8,
    /// Reserved.
    pub frame_reserve: u8,
    /// Serial number.
    pub sn: [u32; 2],
    /// Version.
    pub version: [u32; 2],
    /// Bandwidth.
    pub bandwidth: u16,
    /// The IMU.
    pub imu_state: ImuState,
    /// The motors (the Go2's first twelve in SDK order).
    pub motor_state: [MotorState; MOTOR_SLOTS],
    /// The battery.
    pub bms_state: BmsState,
    /// Foot contact forces (raw sensor units; zero on robots without foot sensors and in unitree_mujoco).
    pub foot_force: [i16; 4],
    /// Estimated foot forces.
    pub foot_force_est: [i16; 4],
    /// Millisecond tick of the robot's clock.
    pub tick: u32,
    /// The wireless remote's sticks and buttons (see [`WirelessRemote`](crate::WirelessRemote)).
    #[serde(with = "BigArray")]
    pub wireless_remote: [u8; 40],
    /// Flags.
    pub bit_flag: u8,
    /// Reel ADC.
    pub adc_reel: f32,
    /// Temperature 1 (°C).
    pub temperature_ntc1: u8,
    /// Temperature 2 (°C).
    pub temperature_ntc2: u8,
    /// Supply voltage (V).
    pub power_v: f32,
    /// Supply current (A).
    pub power_a: f32,
    /// Fan speeds.
    pub fan_frequency: [u16; 4],
    /// Reserved.
    pub reserve: u32,
    /// CRC-32 of the message ([`crc32_of_state`](crate::crc32_of_state); 0 from unitree_mujoco).
    pub crc: u32,
}

impl Default for LowState {
    fn default() -> Self {
        LowState {
            head: [0; 2],
            level_flag: 0,
            frame_reserve: 0,
            sn: [0; 2],
            version: [0; 2],
            bandwidth: 0,
            imu_state: ImuState::default(),
            motor_state: [MotorState::default(); MOTOR_SLOTS],
            bms_state: BmsState::default(),
            foot_force: [0; 4],
            foot_force_est: [0; 4],
            tick: 0,
            wireless_remote: [0; 40],
            bit_flag: 0,
            adc_reel: 0.0,
            temperature_ntc1: 0,
            temperature_ntc2: 0,
            power_v: 0.0,
            power_a: 0.0,
            fan_frequency: [0; 4],
            reserve: 0,
            crc: 0,
        }
    }
}

/// `MotorCmd_`: one motor's command. The driver applies τ = tau + kp (q − q_meas) + kd (dq − dq_meas).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct MotorCmd {
    /// 0x01 servo, 0x00 off.
    pub mode: u8,
    /// Target angle (rad).
    pub q: f32,
    /// Target velocity (rad/s).
    pub dq: f32,
    /// Feed-forward torque (N·m).
    pub tau: f32,
    /// Position gain (N·m/rad).
    pub kp: f32,
    /// Velocity gain (N·m·s/rad).
    pub kd: f32,
    /// Reserved.
    pub reserve: [u32; 3],
}

/// `BmsCmd_`: the battery command.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct BmsCmd {
    /// Power off.
    pub off: u8,
    /// Reserved.
    pub reserve: [u8; 3],
}

/// `LowCmd_` (`rt/lowcmd`): the motor commands.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LowCmd {
    /// Frame head ([`LOW_CMD_HEAD`]).
    pub head: [u8; 2],
    /// Level flag ([`LOW_LEVEL`]).
    pub level_flag: u8,
    /// Reserved.
    pub frame_reserve: u8,
    /// Serial number.
    pub sn: [u32; 2],
    /// Version.
    pub version: [u32; 2],
    /// Bandwidth.
    pub bandwidth: u16,
    /// The motors (the Go2's first twelve in SDK order).
    pub motor_cmd: [MotorCmd; MOTOR_SLOTS],
    /// The battery.
    pub bms_cmd: BmsCmd,
    /// Remote pass-through.
    #[serde(with = "BigArray")]
    pub wireless_remote: [u8; 40],
    /// LEDs.
    pub led: [u8; 12],
    /// Fans.
    pub fan: [u8; 2],
    /// GPIO.
    pub gpio: u8,
    /// Reserved.
    pub reserve: u32,
    /// CRC-32 of the message ([`crc32_of_cmd`](crate::crc32_of_cmd)); the robot drops a command whose CRC is wrong.
    pub crc: u32,
}

impl Default for LowCmd {
    /// A low-level command with every motor off, as Unitree's examples initialise one (head, level
    /// flag; motors in servo mode at the "stop" targets are set by the user).
    fn default() -> Self {
        LowCmd {
            head: LOW_CMD_HEAD,
            level_flag: LOW_LEVEL,
            frame_reserve: 0,
            sn: [0; 2],
            version: [0; 2],
            bandwidth: 0,
            motor_cmd: [MotorCmd::default(); MOTOR_SLOTS],
            bms_cmd: BmsCmd::default(),
            wireless_remote: [0; 40],
            led: [0; 12],
            fan: [0; 2],
            gpio: 0,
            reserve: 0,
            crc: 0,
        }
    }
}
