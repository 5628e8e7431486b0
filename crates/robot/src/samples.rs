//! Which LowStates the estimator integrates, and over which interval.
//!
//! The Go2 stamps every LowState with its millisecond `tick`: the interval is the tick's step. A
//! publisher that leaves `tick` at zero (unitree_mujoco's bridge) publishes from its own thread, apart
//! from the physics: measured there, 45 % of the LowStates of a trot repeated the one before bit for bit
//! (no physics step between two publications) while others skipped steps. Integrated every time at
//! the nominal period, the repeats weight some accelerations twice; so a repeat is skipped and the next
//! new reading is integrated over the time since the last new one arrived.

use crate::msg::LowState;

/// The choice of samples.
#[derive(Clone, Debug)]
pub(crate) struct SampleClock {
    lockstep: bool,
    period: f64,
    last_tick: Option<u32>,
    last_at_ns: Option<u64>,
    last: Option<LowState>,
}

impl SampleClock {
    /// `period`: the robot's nominal LowState period (s), the interval where neither the tick nor the
    /// arrival times tell. `lockstep`: the server repeats a LowState (same tick) while it waits for the
    /// command, and one reading is one step.
    pub(crate) fn new(lockstep: bool, period: f64) -> SampleClock {
        SampleClock { lockstep, period, last_tick: None, last_at_ns: None, last: None }
    }

    /// Takes `state` (arrived at `at_ns`) as the reading before the first one counted.
    pub(crate) fn start(&mut self, state: &LowState, at_ns: u64) {
        self.last_tick = Some(state.tick);
        self.last_at_ns = Some(at_ns);
        self.last = Some(*state);
    }

    /// The interval to integrate `state` over (s), or `None` where it repeats the reading before.
    pub(crate) fn accept(&mut self, state: &LowState, at_ns: u64) -> Option<f64> {
        if let Some(last) = &self.last
            && (if self.lockstep { last.tick == state.tick } else { same_reading(last, state) })
        {
            return None;
        }
        let interval = match (self.last_tick, self.last_at_ns) {
            (Some(t), _) if state.tick > t => f64::from(state.tick - t) * 1e-3,
            (_, Some(at)) if !self.lockstep && state.tick == 0 && at_ns > at => (at_ns - at) as f64 * 1e-9,
            _ => self.period,
        };
        self.start(state, at_ns);
        Some(interval)
    }
}

/// Whether two LowStates carry the same measurements (joints and IMU), bit for bit.
fn same_reading(a: &LowState, b: &LowState) -> bool {
    let motors = a.motor_state.iter().zip(&b.motor_state).all(|(x, y)| x.q.to_bits() == y.q.to_bits() && x.dq.to_bits() == y.dq.to_bits());
    let (i, j) = (&a.imu_state, &b.imu_state);
    let bits = |x: &[f32], y: &[f32]| x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits());
    motors && bits(&i.quaternion, &j.quaternion) && bits(&i.accelerometer, &j.accelerometer) && bits(&i.gyroscope, &j.gyroscope)
}

/// In lock-step, the newest tick's reading once two copies of it agree (the joints and the IMU, bit
/// for bit), for a server that may publish a torn copy: unitree_mujoco's bridge fills one shared
/// LowState from two threads (its own timer and the lock-step loop), and a copy serialised while the
/// other thread fills it mixes two moments (seen: a quaternion that was not a unit one, joint speeds
/// that jumped for one period). Copies of a tick other than the first that agree are repeats.
#[derive(Clone, Debug, Default)]
pub(crate) struct Confirmation {
    tick: Option<u32>,
    /// The distinct readings of `tick` so far, their arrival, and how many copies of each came.
    candidates: [Option<(LowState, u64, u8)>; CANDIDATES],
    confirmed: Option<usize>,
}

/// The distinct readings of one tick kept (a torn copy is rare: two in a row would be rarer still).
const CANDIDATES: usize = 4;

impl Confirmation {
    /// Takes a copy of a LowState that arrived at `at_ns`; copies of ticks up to `last` (the tick
    /// already used) are ignored.
    pub(crate) fn offer(&mut self, state: &LowState, at_ns: u64, last: Option<u32>) {
        if last.is_some_and(|t| state.tick <= t) || self.tick.is_some_and(|t| state.tick < t) {
            return;
        }
        if self.tick != Some(state.tick) {
            *self = Confirmation { tick: Some(state.tick), ..Confirmation::default() };
        }
        if self.confirmed.is_some() {
            return;
        }
        for (i, slot) in self.candidates.iter_mut().enumerate() {
            match slot {
                Some((reading, _, copies)) if same_reading(reading, state) => {
                    *copies += 1;
                    self.confirmed = Some(i);
                    return;
                }
                Some(_) => {}
                None => {
                    *slot = Some((*state, at_ns, 1));
                    return;
                }
            }
        }
    }

    /// The confirmed reading of a tick after `last` and when its first copy arrived, if there is one.
    pub(crate) fn confirmed(&self, last: Option<u32>) -> Option<(&LowState, u64)> {
        let tick = self.tick?;
        if last.is_some_and(|t| tick <= t) {
            return None;
        }
        let (state, at_ns, _) = self.candidates[self.confirmed?].as_ref()?;
        Some((state, *at_ns))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reading(q: f32, tick: u32) -> LowState {
        let mut s = LowState { tick, ..LowState::default() };
        s.motor_state[2].q = q;
        s.imu_state.accelerometer = [0.0, 0.0, 9.8];
        s
    }

    const MS: u64 = 1_000_000;

    #[test]
    fn without_a_tick_repeats_are_skipped_and_a_new_reading_covers_the_time_since_the_last_new_one() {
        let mut clock = SampleClock::new(false, 0.002);
        clock.start(&reading(0.0, 0), 0);
        assert_eq!(clock.accept(&reading(0.1, 0), 2 * MS), Some(0.002));
        assert_eq!(clock.accept(&reading(0.1, 0), 4 * MS), None, "a repeat, bit for bit");
        assert_eq!(clock.accept(&reading(0.1, 0), 6 * MS), None);
        let interval = clock.accept(&reading(0.2, 0), 8 * MS).unwrap();
        assert!((interval - 0.006).abs() < 1e-12, "{interval}");
        // The IMU alone changing is a new reading too.
        let mut imu = reading(0.2, 0);
        imu.imu_state.gyroscope[1] = 0.01;
        assert!(clock.accept(&imu, 10 * MS).is_some());
    }

    #[test]
    fn the_robots_tick_gives_the_interval() {
        let mut clock = SampleClock::new(false, 0.002);
        clock.start(&reading(0.0, 100), 0);
        assert_eq!(clock.accept(&reading(0.1, 102), 7 * MS), Some(0.002), "the tick, not the arrival");
        assert_eq!(clock.accept(&reading(0.2, 106), 9 * MS), Some(0.004));
    }

    #[test]
    fn lock_step_counts_a_tick_once() {
        let mut clock = SampleClock::new(true, 0.002);
        clock.start(&reading(0.0, 2), 0);
        assert_eq!(clock.accept(&reading(0.0, 2), MS), None, "the server repeats while it waits");
        assert_eq!(clock.accept(&reading(0.0, 4), 30 * MS), Some(0.002), "a robot at rest still steps");
    }

    #[test]
    fn in_lock_step_a_tick_is_taken_once_two_copies_agree_and_a_torn_copy_is_passed_over() {
        let mut c = Confirmation::default();
        c.offer(&reading(-1.0, 4), 10, Some(2));
        assert!(c.confirmed(Some(2)).is_none(), "one copy is not yet a reading");
        // A torn copy of the same tick (another calf angle), then the first one again.
        c.offer(&reading(-1.3, 4), 11, Some(2));
        assert!(c.confirmed(Some(2)).is_none());
        c.offer(&reading(-1.0, 4), 12, Some(2));
        let (state, at) = c.confirmed(Some(2)).unwrap();
        assert_eq!((state.motor_state[2].q, state.tick, at), (-1.0, 4, 10));
        // Older ticks, and the tick once used, are ignored; the next tick starts afresh.
        c.offer(&reading(-2.0, 2), 13, Some(2));
        assert!(c.confirmed(Some(4)).is_none(), "tick 4 was used");
        c.offer(&reading(-0.9, 6), 14, Some(4));
        c.offer(&reading(-0.9, 6), 15, Some(4));
        assert_eq!(c.confirmed(Some(4)).unwrap().0.motor_state[2].q, -0.9);
    }
}
