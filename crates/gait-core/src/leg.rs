//! Legs and contact states.

/// Number of legs of a quadruped.
pub const LEG_COUNT: usize = 4;

/// A leg, in the canonical order used for every array, log and file: FR, FL, RR, RL (index 0..3).
///
/// The paper's names map as RF = FR, LF = FL, RH = RR, LH = RL.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Leg {
    /// Front right.
    FR = 0,
    /// Front left.
    FL = 1,
    /// Rear right.
    RR = 2,
    /// Rear left.
    RL = 3,
}

impl Leg {
    /// All legs in canonical order.
    pub const ALL: [Leg; LEG_COUNT] = [Leg::FR, Leg::FL, Leg::RR, Leg::RL];

    /// Index in canonical order (0..3).
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The leg's name as used in URDF joint prefixes and logs ("FR", "FL", "RR", "RL").
    pub const fn name(self) -> &'static str {
        match self {
            Leg::FR => "FR",
            Leg::FL => "FL",
            Leg::RR => "RR",
            Leg::RL => "RL",
        }
    }

    /// True for the two front legs.
    pub const fn is_front(self) -> bool {
        matches!(self, Leg::FR | Leg::FL)
    }

    /// True for the two right legs.
    pub const fn is_right(self) -> bool {
        matches!(self, Leg::FR | Leg::RR)
    }
}

/// Whether a foot is meant to be on the ground (stance) or in the air (swing).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(rename_all = "lowercase"))]
pub enum Contact {
    /// The foot is on the ground and carries load.
    Stance,
    /// The foot is in the air, travelling to its next foothold.
    Swing,
}

impl Contact {
    /// True for [`Contact::Stance`].
    pub const fn is_stance(self) -> bool {
        matches!(self, Contact::Stance)
    }
}

/// The contact state of all four legs, in canonical order.
pub type LegContacts = [Contact; LEG_COUNT];
