//! The Unitree wireless remote as `LowState.wireless_remote` carries it.
//!
//! Layout (Unitree SDK2's `xRockerBtnDataStruct`, and unitree_mujoco's bridge, which packs a gamepad
//! into it): bytes 0–1 head; bytes 2–3 the keys as a little-endian bit field (bit 0 R1, 1 L1,
//! 2 start, 3 select, 4 R2, 5 L2, 6 F1, 7 F2, 8 A, 9 B, 10 X, 11 Y, 12 up, 13 right, 14 down, 15 left);
//! f32 little-endian sticks: lx at byte 4, rx at 8, ry at 12, L2 (analog) at 16, ly at 20, each in
//! [−1, 1] (ly and ry positive pushed forward).

/// One key of the remote.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Key {
    R1 = 0,
    L1 = 1,
    Start = 2,
    Select = 3,
    R2 = 4,
    L2 = 5,
    F1 = 6,
    F2 = 7,
    A = 8,
    B = 9,
    X = 10,
    Y = 11,
    Up = 12,
    Right = 13,
    Down = 14,
    Left = 15,
}

/// The remote's sticks and keys, decoded.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WirelessRemote {
    /// The key bit field (bit `Key as u16`).
    pub keys: u16,
    /// Left stick, right (+) / left (−).
    pub lx: f32,
    /// Left stick, forward (+) / back (−).
    pub ly: f32,
    /// Right stick, right (+) / left (−).
    pub rx: f32,
    /// Right stick, forward (+) / back (−).
    pub ry: f32,
}

fn f32_at(bytes: &[u8; 40], at: usize) -> f32 {
    f32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
}

impl WirelessRemote {
    /// Decodes the 40 bytes of `LowState.wireless_remote`.
    pub fn decode(bytes: &[u8; 40]) -> WirelessRemote {
        WirelessRemote {
            keys: u16::from_le_bytes([bytes[2], bytes[3]]),
            lx: f32_at(bytes, 4),
            rx: f32_at(bytes, 8),
            ry: f32_at(bytes, 12),
            ly: f32_at(bytes, 20),
        }
    }

    /// Encodes into the 40 bytes (head and the analog L2 zero).
    pub fn encode(&self) -> [u8; 40] {
        let mut b = [0u8; 40];
        b[2..4].copy_from_slice(&self.keys.to_le_bytes());
        b[4..8].copy_from_slice(&self.lx.to_le_bytes());
        b[8..12].copy_from_slice(&self.rx.to_le_bytes());
        b[12..16].copy_from_slice(&self.ry.to_le_bytes());
        b[20..24].copy_from_slice(&self.ly.to_le_bytes());
        b
    }

    /// Whether `key` is pressed.
    pub fn pressed(&self, key: Key) -> bool {
        self.keys & (1 << key as u16) != 0
    }

    /// This remote with `key` pressed too.
    pub fn with(mut self, key: Key) -> WirelessRemote {
        self.keys |= 1 << key as u16;
        self
    }

    /// Whether any stick is off centre or any key pressed (a remote that is in use).
    pub fn active(&self) -> bool {
        self.keys != 0 || [self.lx, self.ly, self.rx, self.ry].iter().any(|v| v.abs() > 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decodes_the_bridge_layout() {
        // unitree_mujoco's bridge writes byte 2 as the bits (0, 0, LT, RT, SELECT, START, LB, RB) read
        // MSB first and byte 3 as (left, down, right, up, Y, X, B, A): START and A pressed are
        // 0b0000_0100 and 0b0000_0001; its sticks go to bytes 4 (lx), 8 (rx), 12 (ry), 20 (ly).
        let mut b = [0u8; 40];
        b[2] = 0b0000_0100;
        b[3] = 0b0000_0001;
        b[4..8].copy_from_slice(&0.25f32.to_le_bytes());
        b[20..24].copy_from_slice(&(-0.5f32).to_le_bytes());
        let r = WirelessRemote::decode(&b);
        assert!(r.pressed(Key::Start) && r.pressed(Key::A));
        assert!(!r.pressed(Key::Select) && !r.pressed(Key::B));
        assert_eq!((r.lx, r.ly, r.rx, r.ry), (0.25, -0.5, 0.0, 0.0));
        assert_eq!(r.encode(), b);
    }
}
