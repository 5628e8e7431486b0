//! The gait scheduler: the gait clock, the FSM and transitions, per-leg contact state and phase, and
//! the contact schedule over an MPC horizon.

use core::fmt;

use crate::fsm::{Action, GaitFsm};
use crate::gait::{Gait, GaitError, GaitId, GaitPeriods};
use crate::leg::{Contact, Leg, LegContacts, LEG_COUNT};
use crate::phase::{circular_delta, wrap01};
use crate::transition::{Transition, TransitionError};

/// Default transition duration T_s in seconds (SPEC §3).
pub const DEFAULT_TRANSITION_DURATION: f64 = 0.5;

/// Scheduler configuration: the transition duration and the stride period of each gait.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize), serde(deny_unknown_fields))]
pub struct SchedulerConfig {
    /// Duration T_s of one transition action in seconds. Default 0.5 s.
    pub transition_duration: f64,
    /// Stride period of each gait. Defaults: see [`GaitPeriods`].
    pub periods: GaitPeriods,
}

impl Default for SchedulerConfig {
    fn default() -> Self {
        SchedulerConfig { transition_duration: DEFAULT_TRANSITION_DURATION, periods: GaitPeriods::default() }
    }
}

impl SchedulerConfig {
    /// Checks the configuration: T_s finite and positive, and every transition slow enough that no
    /// leg's phase runs backwards (which would make contacts chatter or cut swings short).
    ///
    /// A transition moves a leg's lift-off phase by Δφ and the duty factor by Δβ over T_s; the leg's
    /// stride phase and its touch-down boundary keep moving forward while
    /// `max(T_from, T_to) · max(|Δφ|, |Δφ − Δβ|) < T_s`. For the SPEC §3 transitions this means
    /// T < 2·T_s for trot and bound, T < 4·T_s for walk and T < 5·T_s for run and trot-run.
    pub fn validate(&self) -> Result<(), ScheduleError> {
        let ts = self.transition_duration;
        if !(ts.is_finite() && ts > 0.0) {
            return Err(ScheduleError::Transition(TransitionError::DurationNotPositive(ts)));
        }
        for action in Action::ALL {
            let tr = Transition::for_action(action, &self.periods, ts).map_err(ScheduleError::Transition)?;
            let t_max = tr.start().period().max(tr.end().period());
            let d_beta = tr.end().duty_factor() - tr.start().duty_factor();
            let rate = tr.phase_delta().iter().map(|&d| d.abs().max((d - d_beta).abs())).fold(0.0, f64::max);
            if t_max * rate >= ts {
                return Err(ScheduleError::TransitionTooFast { action, period: t_max, duration: ts, min_duration: t_max * rate });
            }
        }
        Ok(())
    }
}

/// Why a scheduler call was rejected.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ScheduleError {
    /// A time step that is not finite and positive.
    StepNotPositive(f64),
    /// An initial gait clock outside [0, 1).
    ClockOutOfRange(f64),
    /// A time step longer than a quarter of the current stride period (a swing could be skipped).
    StepTooLarge {
        /// The rejected step in seconds.
        dt: f64,
        /// The largest accepted step in seconds.
        limit: f64,
    },
    /// A stride period too long for the transition duration (see [`SchedulerConfig::validate`]).
    TransitionTooFast {
        /// The transition concerned.
        action: Action,
        /// The longer of the two gaits' periods, in seconds.
        period: f64,
        /// The configured transition duration, in seconds.
        duration: f64,
        /// The shortest transition duration these periods allow (exclusive), in seconds.
        min_duration: f64,
    },
    /// An invalid gait parameter.
    Gait(GaitError),
    /// An invalid transition parameter.
    Transition(TransitionError),
}

impl fmt::Display for ScheduleError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ScheduleError::StepNotPositive(dt) => write!(f, "time step {dt} s is not a finite positive number"),
            ScheduleError::ClockOutOfRange(p) => write!(f, "gait clock {p} is outside [0, 1)"),
            ScheduleError::StepTooLarge { dt, limit } => {
                write!(f, "time step {dt} s is longer than a quarter stride ({limit} s)")
            }
            ScheduleError::TransitionTooFast { action, period, duration, min_duration } => write!(
                f,
                "transition {action} with a stride period of {period} s needs a transition duration above \
                 {min_duration} s (got {duration} s): the legs' phases would run backwards"
            ),
            ScheduleError::Gait(e) => write!(f, "{e}"),
            ScheduleError::Transition(e) => write!(f, "{e}"),
        }
    }
}

impl core::error::Error for ScheduleError {}

/// What the scheduler says about one leg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegPhase {
    /// Stance or swing.
    pub contact: Contact,
    /// Progress through the current stance or swing, in [0, 1].
    pub progress: f64,
    /// Time spent in the current contact state so far, in seconds.
    pub elapsed: f64,
    /// Nominal swing duration (1 − β)·T of the instantaneous gait, in seconds.
    pub swing_duration: f64,
    /// Nominal stance duration β·T of the instantaneous gait, in seconds.
    pub stance_duration: f64,
}

impl LegPhase {
    /// Nominal time left in the current stance or swing, in seconds.
    pub fn remaining(&self) -> f64 {
        let total = if self.contact.is_stance() { self.stance_duration } else { self.swing_duration };
        (1.0 - self.progress) * total
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct LegLatch {
    contact: Contact,
    /// The leg's stride phase (p − φ) mod 1 at the last update.
    stride_phase: f64,
    /// Scheduler time of the last contact change.
    since: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
struct ActiveTransition {
    action: Action,
    transition: Transition,
    elapsed: f64,
}

/// Advances the gait clock by `dt`, drives the [`GaitFsm`] and the transitions it orders, and answers
/// per-leg contact states and phases, and the contact schedule over a horizon.
///
/// Contact states are latched: a leg lifts off only when its stride phase wraps forward through its
/// lift-off phase, and touches down only when its stride phase moves forward past 1 − β. With a valid
/// configuration this equals the SPEC §2 rule at every instant; the latch guarantees that contacts never
/// chatter even where the rule alone would. Copy-able and allocation-free.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitScheduler {
    config: SchedulerConfig,
    fsm: GaitFsm,
    active: Option<ActiveTransition>,
    params: Gait,
    clock: f64,
    time: f64,
    legs: [LegLatch; LEG_COUNT],
}

impl GaitScheduler {
    /// A scheduler in steady `gait` with the gait clock at 0.
    pub fn new(config: SchedulerConfig, gait: GaitId) -> Result<GaitScheduler, ScheduleError> {
        GaitScheduler::with_clock(config, gait, 0.0)
    }

    /// A scheduler in steady `gait` with the gait clock at `clock` ∈ [0, 1).
    pub fn with_clock(config: SchedulerConfig, gait: GaitId, clock: f64) -> Result<GaitScheduler, ScheduleError> {
        config.validate()?;
        if !(0.0..1.0).contains(&clock) {
            return Err(ScheduleError::ClockOutOfRange(clock));
        }
        let params = config.periods.gait(gait);
        let legs = Leg::ALL.map(|leg| LegLatch {
            contact: params.contacts_at(clock)[leg.index()],
            stride_phase: params.leg_phase(leg, clock),
            since: 0.0,
        });
        Ok(GaitScheduler { config, fsm: GaitFsm::new(gait), active: None, params, clock, time: 0.0, legs })
    }

    /// The configuration in use.
    pub fn config(&self) -> &SchedulerConfig {
        &self.config
    }

    /// The state machine (state, action in progress, target).
    pub fn fsm(&self) -> &GaitFsm {
        &self.fsm
    }

    /// The last gait reached; during a transition, the gait it started from.
    pub fn gait(&self) -> GaitId {
        self.fsm.state()
    }

    /// The transition action in progress, if any.
    pub fn action(&self) -> Option<Action> {
        self.active.map(|a| a.action)
    }

    /// Fraction of the transition in progress already done, in [0, 1].
    pub fn transition_progress(&self) -> Option<f64> {
        self.active.map(|a| a.elapsed / a.transition.duration())
    }

    /// The instantaneous gait parameters β(t), φ(t), T(t).
    pub fn params(&self) -> Gait {
        self.params
    }

    /// The gait clock p ∈ [0, 1).
    pub fn clock(&self) -> f64 {
        self.clock
    }

    /// Time since the scheduler started, in seconds.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The contact state of every leg.
    pub fn contacts(&self) -> LegContacts {
        self.legs.map(|l| l.contact)
    }

    /// Contact state and phase of one leg.
    pub fn leg(&self, leg: Leg) -> LegPhase {
        let latch = self.legs[leg.index()];
        let beta = self.params.duty_factor();
        let swing_fraction = 1.0 - beta;
        let psi = latch.stride_phase;
        let progress = match latch.contact {
            Contact::Swing => (psi / swing_fraction).min(1.0),
            Contact::Stance => ((psi - swing_fraction) / beta).max(0.0),
        };
        LegPhase {
            contact: latch.contact,
            progress,
            elapsed: self.time - latch.since,
            swing_duration: self.params.swing_duration(),
            stance_duration: self.params.stance_duration(),
        }
    }

    /// Contact state and phase of every leg.
    pub fn legs(&self) -> [LegPhase; LEG_COUNT] {
        Leg::ALL.map(|leg| self.leg(leg))
    }

    /// Event E_`gait`: request a gait. The FSM plans the actions; if none is in progress the first one
    /// starts now. Returns the action that started, if any.
    pub fn request(&mut self, gait: GaitId) -> Result<Option<Action>, ScheduleError> {
        let started = self.fsm.request(gait);
        if let Some(action) = started {
            self.begin(action)?;
        }
        Ok(started)
    }

    /// Sets the stride period of `gait` (for example from a speed-dependent rule). The clock stays
    /// continuous; a transition in progress continues with the new period at the same elapsed time.
    pub fn set_period(&mut self, gait: GaitId, period: f64) -> Result<(), ScheduleError> {
        let mut config = self.config;
        config.periods.set(gait, period).map_err(ScheduleError::Gait)?;
        config.validate()?;
        self.config = config;
        match self.active {
            Some(mut a) => {
                a.transition = Transition::for_action(a.action, &config.periods, config.transition_duration)
                    .map_err(ScheduleError::Transition)?;
                self.params = a.transition.at(a.elapsed);
                self.active = Some(a);
            }
            None => self.params = config.periods.gait(self.fsm.state()),
        }
        Ok(())
    }

    /// The largest time step [`GaitScheduler::step`] accepts now: a quarter of the shortest stride
    /// period the current gait or transition can reach.
    pub fn max_step(&self) -> f64 {
        let period = match &self.active {
            Some(a) => a.transition.start().period().min(a.transition.end().period()),
            None => self.params.period(),
        };
        0.25 * period
    }

    /// Advances the scheduler by `dt` seconds. A transition that ends within the step hands over to
    /// the next planned action at the exact instant it ends, so results do not depend on the step size.
    pub fn step(&mut self, dt: f64) -> Result<(), ScheduleError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(ScheduleError::StepNotPositive(dt));
        }
        let limit = self.max_step();
        if dt > limit {
            return Err(ScheduleError::StepTooLarge { dt, limit });
        }
        let mut remaining = dt;
        while remaining > 0.0 {
            let until_end = self.active.map(|a| a.transition.duration() - a.elapsed);
            match until_end {
                Some(left) if left <= remaining => {
                    self.advance(left, true);
                    remaining -= left;
                    self.finish_transition()?;
                }
                _ => {
                    self.advance(remaining, false);
                    remaining = 0.0;
                }
            }
        }
        Ok(())
    }

    /// Writes the contact states over a horizon: `out[k]` is the contact state at `time() + k·dt_mpc`,
    /// found by stepping a copy of the scheduler (so a transition in progress, and the actions planned
    /// after it, are followed exactly as [`GaitScheduler::step`] would follow them).
    pub fn contact_horizon(&self, dt_mpc: f64, out: &mut [LegContacts]) -> Result<(), ScheduleError> {
        let mut ahead = *self;
        let n = out.len();
        for (k, slot) in out.iter_mut().enumerate() {
            *slot = ahead.contacts();
            if k + 1 < n {
                ahead.step(dt_mpc)?;
            }
        }
        Ok(())
    }

    fn begin(&mut self, action: Action) -> Result<(), ScheduleError> {
        let transition = Transition::for_action(action, &self.config.periods, self.config.transition_duration)
            .map_err(ScheduleError::Transition)?;
        self.params = transition.at(0.0);
        self.active = Some(ActiveTransition { action, transition, elapsed: 0.0 });
        Ok(())
    }

    fn finish_transition(&mut self) -> Result<(), ScheduleError> {
        self.active = None;
        match self.fsm.complete() {
            Some(next) => self.begin(next),
            None => {
                self.params = self.config.periods.gait(self.fsm.state());
                Ok(())
            }
        }
    }

    /// Advances time by `h`; `to_end` marks the sub-step that ends the transition in progress exactly.
    fn advance(&mut self, h: f64, to_end: bool) {
        let clock_travel = match &mut self.active {
            Some(a) => {
                let tr = a.transition;
                let period_at_start = tr.at(a.elapsed).period();
                a.elapsed = if to_end { tr.duration() } else { a.elapsed + h };
                self.params = tr.at(a.elapsed);
                // ∫ dt / T(t) with T linear in t: exact, so the clock does not depend on the step size.
                let k = tr.period_rate();
                if k == 0.0 { h / period_at_start } else { libm::log1p(k * h / period_at_start) / k }
            }
            None => h / self.params.period(),
        };
        self.clock = wrap01(self.clock + clock_travel);
        self.time += h;
        self.update_legs();
    }

    fn update_legs(&mut self) {
        let swing_fraction = 1.0 - self.params.duty_factor();
        for leg in Leg::ALL {
            let latch = &mut self.legs[leg.index()];
            let psi = self.params.leg_phase(leg, self.clock);
            let forward = circular_delta(latch.stride_phase, psi) > 0.0;
            let wrapped = forward && psi < latch.stride_phase;
            let rule_says_swing = psi < swing_fraction;
            let next = match latch.contact {
                Contact::Stance if wrapped && rule_says_swing => Contact::Swing,
                Contact::Swing if forward && !wrapped && !rule_says_swing => Contact::Stance,
                unchanged => unchanged,
            };
            if next != latch.contact {
                latch.contact = next;
                latch.since = self.time;
            }
            latch.stride_phase = psi;
        }
    }
}
