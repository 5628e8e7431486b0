//! Gait definitions: the five gaits of SPEC §2 and user-defined gaits.

use core::fmt;
use core::str::FromStr;

use crate::leg::{Contact, Leg, LegContacts, LEG_COUNT};
use crate::phase::wrap01;

/// The valid gait names, as listed in error messages.
pub const GAIT_NAMES: &str = "walk, trot, bound, run, trot-run";

/// One of the five gaits of the paper, numbered as the FSM states (0 walk … 4 trot-run).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[repr(u8)]
pub enum GaitId {
    /// Static walk, β = 0.75, one foot in the air at a time.
    Walk = 0,
    /// Trot, β = 0.5, diagonal pairs.
    Trot = 1,
    /// Bound, β = 0.5, front pair then rear pair.
    Bound = 2,
    /// Run (bounding with a flight phase), β = 0.3.
    Run = 3,
    /// Trot-run (trotting with a flight phase), β = 0.3.
    TrotRun = 4,
}

impl GaitId {
    /// All five gaits in id order.
    pub const ALL: [GaitId; 5] = [GaitId::Walk, GaitId::Trot, GaitId::Bound, GaitId::Run, GaitId::TrotRun];

    /// The FSM state number (0..4).
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The gait with FSM state number `index`, if any.
    pub const fn from_index(index: usize) -> Option<GaitId> {
        match index {
            0 => Some(GaitId::Walk),
            1 => Some(GaitId::Trot),
            2 => Some(GaitId::Bound),
            3 => Some(GaitId::Run),
            4 => Some(GaitId::TrotRun),
            _ => None,
        }
    }

    /// The gait's name: "walk", "trot", "bound", "run" or "trot-run".
    pub const fn name(self) -> &'static str {
        match self {
            GaitId::Walk => "walk",
            GaitId::Trot => "trot",
            GaitId::Bound => "bound",
            GaitId::Run => "run",
            GaitId::TrotRun => "trot-run",
        }
    }

    /// Duty factor β of the SPEC §2 table.
    pub const fn duty_factor(self) -> f64 {
        match self {
            GaitId::Walk => 0.75,
            GaitId::Trot | GaitId::Bound => 0.5,
            GaitId::Run | GaitId::TrotRun => 0.3,
        }
    }

    /// Lift-off phases φ (FR, FL, RR, RL) of the SPEC §2 table.
    pub const fn lift_off_phases(self) -> [f64; LEG_COUNT] {
        match self {
            GaitId::Walk => [0.75, 0.0, 0.25, 0.5],
            GaitId::Trot | GaitId::TrotRun => [0.5, 0.0, 0.0, 0.5],
            GaitId::Bound | GaitId::Run => [0.0, 0.0, 0.5, 0.5],
        }
    }

    /// True if the gait has a flight phase (all four feet in the air at some moment).
    pub const fn has_flight_phase(self) -> bool {
        matches!(self, GaitId::Run | GaitId::TrotRun)
    }
}

impl fmt::Display for GaitId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A gait name that is not one of [`GAIT_NAMES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownGait;

impl fmt::Display for UnknownGait {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown gait; valid names: {GAIT_NAMES}")
    }
}

impl core::error::Error for UnknownGait {}

impl FromStr for GaitId {
    type Err = UnknownGait;

    /// Parses a gait name; `trot_run` and `trotrun` are accepted for `trot-run`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "walk" => Ok(GaitId::Walk),
            "trot" => Ok(GaitId::Trot),
            "bound" => Ok(GaitId::Bound),
            "run" => Ok(GaitId::Run),
            "trot-run" | "trot_run" | "trotrun" => Ok(GaitId::TrotRun),
            _ => Err(UnknownGait),
        }
    }
}

/// A set of gaits (at most the five), allocation-free: the gaits eligible in a map cell, say.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct GaitSet(u8);

impl GaitSet {
    /// The empty set.
    pub const EMPTY: GaitSet = GaitSet(0);

    /// The set holding `gait` alone.
    pub const fn of(gait: GaitId) -> GaitSet {
        GaitSet(1 << gait as u8)
    }

    /// This set with `gait` added.
    pub const fn with(self, gait: GaitId) -> GaitSet {
        GaitSet(self.0 | 1 << gait as u8)
    }

    /// True if `gait` is in the set.
    pub const fn contains(self, gait: GaitId) -> bool {
        self.0 & (1 << gait as u8) != 0
    }

    /// True if the set holds no gait.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The gaits of the set in id order.
    pub fn iter(self) -> impl Iterator<Item = GaitId> {
        GaitId::ALL.into_iter().filter(move |&g| self.contains(g))
    }
}

impl FromIterator<GaitId> for GaitSet {
    fn from_iter<I: IntoIterator<Item = GaitId>>(gaits: I) -> GaitSet {
        gaits.into_iter().fold(GaitSet::EMPTY, GaitSet::with)
    }
}

/// A list of gait names, in id order.
#[cfg(feature = "serde")]
impl serde::Serialize for GaitSet {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(self.iter())
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for GaitSet {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let gaits: heapless::Vec<GaitId, 5> = heapless::Vec::deserialize(d)?;
        Ok(gaits.into_iter().collect())
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for GaitId {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for GaitId {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = GaitId;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "a gait name ({GAIT_NAMES}) or id 0..4")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<GaitId, E> {
                v.parse().map_err(|_| E::invalid_value(serde::de::Unexpected::Str(v), &self))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<GaitId, E> {
                GaitId::from_index(v as usize)
                    .ok_or_else(|| E::invalid_value(serde::de::Unexpected::Unsigned(v), &self))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<GaitId, E> {
                if v < 0 {
                    return Err(E::invalid_value(serde::de::Unexpected::Signed(v), &self));
                }
                self.visit_u64(v as u64)
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// Why a gait's parameters were rejected. Values are never clamped.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GaitError {
    /// The duty factor is not in the open interval (0, 1).
    DutyFactorOutOfRange(f64),
    /// A lift-off phase is not in [0, 1).
    PhaseOutOfRange {
        /// The leg whose phase is invalid.
        leg: Leg,
        /// The rejected value.
        value: f64,
    },
    /// The stride period is not a finite positive number of seconds.
    PeriodNotPositive(f64),
}

impl fmt::Display for GaitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            GaitError::DutyFactorOutOfRange(v) => {
                write!(f, "duty_factor {v} is outside (0, 1)")
            }
            GaitError::PhaseOutOfRange { leg, value } => {
                write!(f, "phase of leg {} is {value}, outside [0, 1)", leg.name())
            }
            GaitError::PeriodNotPositive(v) => write!(f, "period {v} s is not a finite positive number"),
        }
    }
}

impl core::error::Error for GaitError {}

/// A gait: duty factor β, one lift-off phase φ per leg (FR, FL, RR, RL), and a stride period T in seconds.
///
/// Leg `i` is in swing while `(p − φ_i) mod 1 < 1 − β`, in stance otherwise, where `p ∈ [0,1)` is the
/// gait clock. Construction validates every value.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawGait", deny_unknown_fields))]
pub struct Gait {
    duty_factor: f64,
    phase: [f64; LEG_COUNT],
    period: f64,
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGait {
    duty_factor: f64,
    phase: [f64; LEG_COUNT],
    period: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<RawGait> for Gait {
    type Error = GaitError;
    fn try_from(r: RawGait) -> Result<Self, GaitError> {
        Gait::new(r.duty_factor, r.phase, r.period)
    }
}

impl Gait {
    /// A gait from its parameters; every value is checked (β ∈ (0,1), φ ∈ [0,1), T finite and > 0).
    pub fn new(duty_factor: f64, phase: [f64; LEG_COUNT], period: f64) -> Result<Gait, GaitError> {
        if !(duty_factor > 0.0 && duty_factor < 1.0) {
            return Err(GaitError::DutyFactorOutOfRange(duty_factor));
        }
        for leg in Leg::ALL {
            let value = phase[leg.index()];
            if !(0.0..1.0).contains(&value) {
                return Err(GaitError::PhaseOutOfRange { leg, value });
            }
        }
        check_period(period)?;
        Ok(Gait { duty_factor, phase, period })
    }

    /// The SPEC §2 gait `id` with stride period `period`.
    pub fn canonical(id: GaitId, period: f64) -> Result<Gait, GaitError> {
        Gait::new(id.duty_factor(), id.lift_off_phases(), period)
    }

    /// Builds a gait from values already known to be valid (interpolations of valid gaits).
    pub(crate) fn from_valid(duty_factor: f64, phase: [f64; LEG_COUNT], period: f64) -> Gait {
        debug_assert!(Gait::new(duty_factor, phase, period).is_ok());
        Gait { duty_factor, phase, period }
    }

    /// Duty factor β: stance time over stride period.
    pub fn duty_factor(&self) -> f64 {
        self.duty_factor
    }

    /// Lift-off phases φ in canonical leg order.
    pub fn phase(&self) -> [f64; LEG_COUNT] {
        self.phase
    }

    /// Stride period T in seconds.
    pub fn period(&self) -> f64 {
        self.period
    }

    /// The same pattern with another stride period.
    pub fn with_period(self, period: f64) -> Result<Gait, GaitError> {
        check_period(period)?;
        Ok(Gait { period, ..self })
    }

    /// Swing duration (1 − β)·T in seconds.
    pub fn swing_duration(&self) -> f64 {
        (1.0 - self.duty_factor) * self.period
    }

    /// Stance duration β·T in seconds.
    pub fn stance_duration(&self) -> f64 {
        self.duty_factor * self.period
    }

    /// The phase of `leg` within its stride at gait clock `clock`: `(p − φ) mod 1`.
    /// Values below `1 − β` are swing, the rest stance.
    pub fn leg_phase(&self, leg: Leg, clock: f64) -> f64 {
        wrap01(clock - self.phase[leg.index()])
    }

    /// The contact state of every leg at gait clock `clock`, by the SPEC §2 rule.
    pub fn contacts_at(&self, clock: f64) -> LegContacts {
        Leg::ALL.map(|leg| {
            if self.leg_phase(leg, clock) < 1.0 - self.duty_factor {
                Contact::Swing
            } else {
                Contact::Stance
            }
        })
    }
}

fn check_period(period: f64) -> Result<(), GaitError> {
    if period.is_finite() && period > 0.0 { Ok(()) } else { Err(GaitError::PeriodNotPositive(period)) }
}

/// The stride period of each of the five gaits, in seconds (configuration; SPEC §2 leaves it open).
///
/// Defaults (chosen for the Go2 and tuned with the controller; see the control crate's docs for the
/// speed-dependent rule that may shorten them): walk 0.5 s, trot 0.36 s, bound 0.36 s, run 0.36 s,
/// trot-run 0.36 s.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(try_from = "RawPeriods", deny_unknown_fields))]
pub struct GaitPeriods {
    walk: f64,
    trot: f64,
    bound: f64,
    run: f64,
    trot_run: f64,
}

#[cfg(feature = "serde")]
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPeriods {
    walk: f64,
    trot: f64,
    bound: f64,
    run: f64,
    trot_run: f64,
}

#[cfg(feature = "serde")]
impl TryFrom<RawPeriods> for GaitPeriods {
    type Error = GaitError;
    fn try_from(r: RawPeriods) -> Result<Self, GaitError> {
        GaitPeriods::new([r.walk, r.trot, r.bound, r.run, r.trot_run])
    }
}

impl Default for GaitPeriods {
    fn default() -> Self {
        GaitPeriods { walk: 0.5, trot: 0.36, bound: 0.36, run: 0.36, trot_run: 0.36 }
    }
}

impl GaitPeriods {
    /// Periods in gait id order (walk, trot, bound, run, trot-run); each must be finite and positive.
    pub fn new(periods: [f64; 5]) -> Result<GaitPeriods, GaitError> {
        for p in periods {
            check_period(p)?;
        }
        let [walk, trot, bound, run, trot_run] = periods;
        Ok(GaitPeriods { walk, trot, bound, run, trot_run })
    }

    /// The stride period of `gait`.
    pub fn get(&self, gait: GaitId) -> f64 {
        match gait {
            GaitId::Walk => self.walk,
            GaitId::Trot => self.trot,
            GaitId::Bound => self.bound,
            GaitId::Run => self.run,
            GaitId::TrotRun => self.trot_run,
        }
    }

    /// Sets the stride period of `gait` (finite, positive).
    pub fn set(&mut self, gait: GaitId, period: f64) -> Result<(), GaitError> {
        check_period(period)?;
        let slot = match gait {
            GaitId::Walk => &mut self.walk,
            GaitId::Trot => &mut self.trot,
            GaitId::Bound => &mut self.bound,
            GaitId::Run => &mut self.run,
            GaitId::TrotRun => &mut self.trot_run,
        };
        *slot = period;
        Ok(())
    }

    /// The SPEC §2 gait `id` with its configured period.
    pub fn gait(&self, id: GaitId) -> Gait {
        Gait::from_valid(id.duty_factor(), id.lift_off_phases(), self.get(id))
    }

    /// The longest of the five periods.
    pub fn max(&self) -> f64 {
        GaitId::ALL.iter().map(|&g| self.get(g)).fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for g in GaitId::ALL {
            assert_eq!(g.name().parse::<GaitId>(), Ok(g));
            assert_eq!(GaitId::from_index(g.index()), Some(g));
        }
        assert_eq!("gallop".parse::<GaitId>(), Err(UnknownGait));
        assert_eq!(GaitId::from_index(5), None);
    }

    #[test]
    fn invalid_gaits_are_errors_not_clamps() {
        assert_eq!(Gait::new(1.0, [0.0; 4], 0.4), Err(GaitError::DutyFactorOutOfRange(1.0)));
        assert_eq!(Gait::new(0.0, [0.0; 4], 0.4), Err(GaitError::DutyFactorOutOfRange(0.0)));
        assert!(matches!(Gait::new(f64::NAN, [0.0; 4], 0.4), Err(GaitError::DutyFactorOutOfRange(_))));
        assert_eq!(
            Gait::new(0.5, [0.0, 1.0, 0.0, 0.0], 0.4),
            Err(GaitError::PhaseOutOfRange { leg: Leg::FL, value: 1.0 })
        );
        assert_eq!(
            Gait::new(0.5, [0.0, 0.0, -0.1, 0.0], 0.4),
            Err(GaitError::PhaseOutOfRange { leg: Leg::RR, value: -0.1 })
        );
        assert!(matches!(Gait::new(0.5, [0.0, 0.0, 0.0, f64::NAN], 0.4), Err(GaitError::PhaseOutOfRange { .. })));
        assert_eq!(Gait::new(0.5, [0.0; 4], 0.0), Err(GaitError::PeriodNotPositive(0.0)));
        assert_eq!(Gait::new(0.5, [0.0; 4], -1.0), Err(GaitError::PeriodNotPositive(-1.0)));
        assert!(Gait::new(0.5, [0.0; 4], f64::INFINITY).is_err());
        assert!(GaitPeriods::new([0.5, 0.4, 0.0, 0.4, 0.4]).is_err());
    }

    #[test]
    fn trot_contacts_are_diagonal() {
        let trot = Gait::canonical(GaitId::Trot, 0.4).unwrap();
        // Clock 0: FL and RR lift off (φ = 0), FR and RL are in stance.
        assert_eq!(trot.contacts_at(0.0), [Contact::Stance, Contact::Swing, Contact::Swing, Contact::Stance]);
        assert_eq!(trot.contacts_at(0.6), [Contact::Swing, Contact::Stance, Contact::Stance, Contact::Swing]);
    }

    #[test]
    fn walk_has_exactly_one_foot_in_the_air() {
        let walk = Gait::canonical(GaitId::Walk, 0.5).unwrap();
        for k in 0..1000 {
            let c = walk.contacts_at(k as f64 / 1000.0);
            assert_eq!(c.iter().filter(|c| !c.is_stance()).count(), 1, "clock {}", k as f64 / 1000.0);
        }
    }
}
