//! Parameter-interpolated gait transitions (the paper's Eq. 2–5, SPEC §3).

use core::fmt;

use crate::fsm::Action;
use crate::gait::{Gait, GaitId, GaitPeriods};
use crate::leg::{Leg, LEG_COUNT};
use crate::phase::{circular_delta, wrap01};

/// Why a transition could not be built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TransitionError {
    /// The transition duration T_s is not a finite positive number of seconds.
    DurationNotPositive(f64),
}

impl fmt::Display for TransitionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            TransitionError::DurationNotPositive(v) => {
                write!(f, "transition duration {v} s is not a finite positive number")
            }
        }
    }
}

impl core::error::Error for TransitionError {}

/// A transition from one gait to another over a duration T_s: β, every φ and the stride period T
/// move linearly in time from the first gait's values (t = 0) to the second's (t = T_s).
///
/// For the eight actions of the gait graph the direction each phase moves is that of SPEC §3:
///
/// | transition | β(t) | φ(t) |
/// |---|---|---|
/// | trot → walk | 0.5 + t/(4T_s) | FL 0, RL 0.5, FR = β(t), RR = β(t) + 0.5 (mod 1) |
/// | walk → trot | 0.75 − t/(4T_s) | FL 0, RL 0.5, FR = β(t), RR = β(t) − 0.5 (mod 1) |
/// | trot → bound | 0.5 | FL 0, RL 0.5, FR = 0.5 − t/(2T_s), RR = t/(2T_s) |
/// | bound → trot | 0.5 | FL 0, RL 0.5, FR = t/(2T_s), RR = 0.5 − t/(2T_s) |
/// | trot ↔ trot-run, bound ↔ run | 0.5 ∓ t/(5T_s) | unchanged |
///
/// Between arbitrary user gaits ([`Transition::linear`]) each phase takes the shorter way round.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transition {
    start: Gait,
    end: Gait,
    phase_delta: [f64; LEG_COUNT],
    duration: f64,
}

impl Transition {
    /// The SPEC §3 transition for `action`, with the two gaits' periods from `periods`.
    pub fn for_action(action: Action, periods: &GaitPeriods, duration: f64) -> Result<Transition, TransitionError> {
        use GaitId::*;
        check_duration(duration)?;
        let start = periods.gait(action.from());
        let end = periods.gait(action.to());
        // Phase travel per leg (FR, FL, RR, RL) over the transition, as the paper's formulas give it.
        let phase_delta = match (action.from(), action.to()) {
            (Trot, Walk) => [0.25, 0.0, 0.25, 0.0],
            (Walk, Trot) => [-0.25, 0.0, -0.25, 0.0],
            (Trot, Bound) => [-0.5, 0.0, 0.5, 0.0],
            (Bound, Trot) => [0.5, 0.0, -0.5, 0.0],
            _ => [0.0; LEG_COUNT],
        };
        Ok(Transition { start, end, phase_delta, duration })
    }

    /// A linear transition between two arbitrary gaits; each phase moves the shorter way round the
    /// stride (half a stride goes forward).
    pub fn linear(start: Gait, end: Gait, duration: f64) -> Result<Transition, TransitionError> {
        check_duration(duration)?;
        let (a, b) = (start.phase(), end.phase());
        let phase_delta = [0, 1, 2, 3].map(|i| circular_delta(a[i], b[i]));
        Ok(Transition { start, end, phase_delta, duration })
    }

    /// The gait at t = 0.
    pub fn start(&self) -> Gait {
        self.start
    }

    /// The gait at t = T_s.
    pub fn end(&self) -> Gait {
        self.end
    }

    /// The duration T_s in seconds.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Phase travel of each leg over the whole transition (fraction of a stride, signed).
    pub fn phase_delta(&self) -> [f64; LEG_COUNT] {
        self.phase_delta
    }

    /// The instantaneous gait parameters at time `t` since the transition started. `t` outside
    /// [0, T_s] is taken at the nearer end (the transition has not started, or is over).
    pub fn at(&self, t: f64) -> Gait {
        if t.is_nan() || t <= 0.0 {
            return self.start;
        }
        if t >= self.duration {
            return self.end;
        }
        let s = t / self.duration;
        let lerp = |a: f64, b: f64| a + (b - a) * s;
        let start_phase = self.start.phase();
        let phase = Leg::ALL.map(|leg| wrap01(start_phase[leg.index()] + self.phase_delta[leg.index()] * s));
        Gait::from_valid(
            lerp(self.start.duty_factor(), self.end.duty_factor()),
            phase,
            lerp(self.start.period(), self.end.period()),
        )
    }

    /// Rate of change of the stride period over the transition, dT/dt.
    pub(crate) fn period_rate(&self) -> f64 {
        (self.end.period() - self.start.period()) / self.duration
    }
}

fn check_duration(duration: f64) -> Result<(), TransitionError> {
    if duration.is_finite() && duration > 0.0 { Ok(()) } else { Err(TransitionError::DurationNotPositive(duration)) }
}
