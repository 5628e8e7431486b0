//! The CRC-32 that Unitree's SDK puts in `LowCmd.crc` (and the robot in `LowState.crc`).
//!
//! As `unitree_sdk2py/utils/crc.py` computes it: the message packed as its C struct (natural
//! alignment, little-endian: 812 bytes for LowCmd, 1180 for LowState), read as little-endian 32-bit
//! words without the last one (the CRC itself), through the MSB-first CRC-32 with polynomial
//! 0x04C11DB7, initial value 0xFFFFFFFF, no reflection and no final XOR, 32 bits per word.

use crate::msg::{LowCmd, LowState};

/// Size of the packed C struct of a LowCmd.
pub const LOW_CMD_PACKED: usize = 812;
/// Size of the packed C struct of a LowState.
pub const LOW_STATE_PACKED: usize = 1180;

/// A fixed buffer written as a C struct: each field at the next multiple of its own size.
struct Packer<const N: usize> {
    buf: [u8; N],
    at: usize,
}

impl<const N: usize> Packer<N> {
    fn new() -> Self {
        Packer { buf: [0; N], at: 0 }
    }
    fn align(&mut self, a: usize) {
        self.at = self.at.div_ceil(a) * a;
    }
    fn put(&mut self, bytes: &[u8]) {
        self.align(bytes.len());
        self.buf[self.at..self.at + bytes.len()].copy_from_slice(bytes);
        self.at += bytes.len();
    }
    fn u8s(&mut self, v: &[u8]) {
        for b in v {
            self.put(&[*b]);
        }
    }
    fn u16(&mut self, v: u16) {
        self.put(&v.to_le_bytes());
    }
    fn i16(&mut self, v: i16) {
        self.put(&v.to_le_bytes());
    }
    fn u32(&mut self, v: u32) {
        self.put(&v.to_le_bytes());
    }
    fn i32(&mut self, v: i32) {
        self.put(&v.to_le_bytes());
    }
    fn f32(&mut self, v: f32) {
        self.put(&v.to_le_bytes());
    }
    fn finish(mut self) -> [u8; N] {
        self.align(4);
        debug_assert_eq!(self.at, N, "packed struct size");
        self.buf
    }
}

/// The CRC over `words` as the SDK's `crc32_core` computes it.
pub fn crc32_core(words: impl IntoIterator<Item = u32>) -> u32 {
    const POLY: u32 = 0x04C1_1DB7;
    let mut crc = 0xFFFF_FFFFu32;
    for word in words {
        let mut bit = 1u32 << 31;
        for _ in 0..32 {
            crc = if crc & 0x8000_0000 != 0 { (crc << 1) ^ POLY } else { crc << 1 };
            if word & bit != 0 {
                crc ^= POLY;
            }
            bit >>= 1;
        }
    }
    crc
}

fn crc_of_packed(bytes: &[u8]) -> u32 {
    let words = bytes.len() / 4 - 1;
    crc32_core((0..words).map(|i| u32::from_le_bytes([bytes[4 * i], bytes[4 * i + 1], bytes[4 * i + 2], bytes[4 * i + 3]])))
}

/// The LowCmd packed as the SDK packs it for its CRC.
pub fn pack_cmd(cmd: &LowCmd) -> [u8; LOW_CMD_PACKED] {
    let mut p = Packer::<LOW_CMD_PACKED>::new();
    p.u8s(&cmd.head);
    p.u8s(&[cmd.level_flag, cmd.frame_reserve]);
    cmd.sn.iter().chain(&cmd.version).for_each(|v| p.u32(*v));
    p.u16(cmd.bandwidth);
    p.align(4);
    for m in &cmd.motor_cmd {
        p.u8s(&[m.mode]);
        for v in [m.q, m.dq, m.tau, m.kp, m.kd] {
            p.f32(v);
        }
        m.reserve.iter().for_each(|v| p.u32(*v));
    }
    p.u8s(&[cmd.bms_cmd.off]);
    p.u8s(&cmd.bms_cmd.reserve);
    p.u8s(&cmd.wireless_remote);
    p.u8s(&cmd.led);
    p.u8s(&cmd.fan);
    p.u8s(&[cmd.gpio]);
    p.u32(cmd.reserve);
    p.u32(cmd.crc);
    p.finish()
}

/// The LowState packed as the SDK packs it for its CRC.
pub fn pack_state(s: &LowState) -> [u8; LOW_STATE_PACKED] {
    let mut p = Packer::<LOW_STATE_PACKED>::new();
    p.u8s(&s.head);
    p.u8s(&[s.level_flag, s.frame_reserve]);
    s.sn.iter().chain(&s.version).for_each(|v| p.u32(*v));
    p.u16(s.bandwidth);
    p.align(4);
    let imu = &s.imu_state;
    imu.quaternion.iter().chain(&imu.gyroscope).chain(&imu.accelerometer).chain(&imu.rpy).for_each(|v| p.f32(*v));
    p.u8s(&[imu.temperature]);
    p.align(4);
    for m in &s.motor_state {
        p.u8s(&[m.mode]);
        for v in [m.q, m.dq, m.ddq, m.tau_est, m.q_raw, m.dq_raw, m.ddq_raw] {
            p.f32(v);
        }
        p.u8s(&[m.temperature]);
        p.u32(m.lost);
        m.reserve.iter().for_each(|v| p.u32(*v));
    }
    let b = &s.bms_state;
    p.u8s(&[b.version_high, b.version_low, b.status, b.soc]);
    p.i32(b.current);
    p.u16(b.cycle);
    p.u8s(&b.bq_ntc);
    p.u8s(&b.mcu_ntc);
    b.cell_vol.iter().for_each(|v| p.u16(*v));
    p.align(4);
    s.foot_force.iter().chain(&s.foot_force_est).for_each(|v| p.i16(*v));
    p.u32(s.tick);
    p.u8s(&s.wireless_remote);
    p.u8s(&[s.bit_flag]);
    p.f32(s.adc_reel);
    p.u8s(&[s.temperature_ntc1, s.temperature_ntc2]);
    p.f32(s.power_v);
    p.f32(s.power_a);
    s.fan_frequency.iter().for_each(|v| p.u16(*v));
    p.u32(s.reserve);
    p.u32(s.crc);
    p.finish()
}

/// The CRC of a LowCmd as Unitree's SDK computes it (the `crc` field itself excluded).
pub fn crc32_of_cmd(cmd: &LowCmd) -> u32 {
    crc_of_packed(&pack_cmd(cmd))
}

/// The CRC of a LowState as Unitree's SDK computes it (the `crc` field itself excluded).
pub fn crc32_of_state(state: &LowState) -> u32 {
    crc_of_packed(&pack_state(state))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn packed_sizes_are_the_sdk_struct_sizes() {
        // The SDK's struct formats are 812 and 1180 bytes; `finish` checks the walk ends there.
        assert_eq!(pack_cmd(&LowCmd::default()).len(), 812);
        assert_eq!(pack_state(&LowState::default()).len(), 1180);
    }

    #[test]
    fn the_crc_excludes_its_own_field_and_sees_every_other() {
        let mut cmd = LowCmd::default();
        let base = crc32_of_cmd(&cmd);
        cmd.crc = 0xDEAD_BEEF;
        assert_eq!(crc32_of_cmd(&cmd), base);
        cmd.motor_cmd[11].kd = 0.5;
        assert_ne!(crc32_of_cmd(&cmd), base);
    }
}
