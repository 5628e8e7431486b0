//! Real-time plumbing for the control loop: the monotonic clock, sleeping to an absolute deadline,
//! `SCHED_FIFO` and locked memory when the system permits them, and an allocation-free histogram for
//! loop periods and solve times.

use std::time::Duration;

/// Nanoseconds on `CLOCK_MONOTONIC`.
pub fn now_ns() -> u64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes the timespec it is given.
    unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// Sleeps until `deadline_ns` on `CLOCK_MONOTONIC` (an absolute deadline: no drift from wake-up
/// latency accumulates), resuming after signals.
pub fn sleep_until(deadline_ns: u64) {
    let ts = libc::timespec { tv_sec: (deadline_ns / 1_000_000_000) as libc::time_t, tv_nsec: (deadline_ns % 1_000_000_000) as libc::c_long };
    loop {
        // SAFETY: clock_nanosleep reads the timespec; the remainder pointer may be null with TIMER_ABSTIME.
        let r = unsafe { libc::clock_nanosleep(libc::CLOCK_MONOTONIC, libc::TIMER_ABSTIME, &ts, std::ptr::null_mut()) };
        if r != libc::EINTR {
            return;
        }
    }
}

/// The loop's clock: the robot's time, which is the wall clock's scaled by `scale` (robot seconds per
/// wall second). 1 for a robot or a simulator paced in real time; below 1 for a simulator paced
/// slower than real time (unitree_mujoco's `headless.py --rate 0.5`), so that the loop's periods, the
/// LowState stamps and the intervals the estimator integrates are the simulator's seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RobotClock {
    scale: f64,
}

impl RobotClock {
    /// The real-time clock.
    pub const REAL_TIME: RobotClock = RobotClock { scale: 1.0 };

    /// A clock running `scale` robot seconds per wall second; `None` unless 0 < scale ≤ 1 (a loop
    /// paced faster than real time would only add to the machine's load).
    pub fn scaled(scale: f64) -> Option<RobotClock> {
        (scale > 0.0 && scale <= 1.0).then_some(RobotClock { scale })
    }

    /// Robot nanoseconds (from `CLOCK_MONOTONIC`'s origin).
    pub fn now_ns(&self) -> u64 {
        if self.scale == 1.0 { now_ns() } else { (now_ns() as f64 * self.scale) as u64 }
    }

    /// Sleeps until the robot time `deadline_ns`.
    pub fn sleep_until(&self, deadline_ns: u64) {
        sleep_until(if self.scale == 1.0 { deadline_ns } else { (deadline_ns as f64 / self.scale).ceil() as u64 });
    }
}

/// How late a sleeping thread wakes on this machine: what the control loop's timing cannot beat.
#[derive(Clone, Debug, PartialEq)]
pub struct WakeLateness {
    /// `SCHED_FIFO` granted to the measuring thread (the daemon's loop asks for it too).
    pub fifo: bool,
    /// Wake-ups measured.
    pub count: u64,
    /// Median, 99th percentile and largest lateness past the deadline (ms).
    pub p50_ms: f64,
    /// See `p50_ms`.
    pub p99_ms: f64,
    /// See `p50_ms`.
    pub max_ms: f64,
    /// The share of wake-ups more than 1 ms late.
    pub late_over_1_ms: f64,
}

/// Measures [`WakeLateness`] as cyclictest does: the calling thread, at `SCHED_FIFO` `priority` where
/// permitted, sleeps to `count` absolute deadlines `period` apart and records how late each wake-up
/// comes. On a machine fit for the daemon it is tens of microseconds; a virtual machine whose host
/// takes its cores away wakes the thread milliseconds late.
pub fn wake_lateness(period: Duration, count: u64, priority: Option<i32>) -> WakeLateness {
    let fifo = priority.map(|p| request_real_time(p).fifo).unwrap_or(false);
    let mut late = Histogram::new(Duration::from_micros(5), Duration::from_millis(50));
    let mut over = 0u64;
    let mut deadline = now_ns();
    for _ in 0..count {
        deadline += period.as_nanos() as u64;
        sleep_until(deadline);
        let ns = now_ns().saturating_sub(deadline);
        late.add(ns);
        over += u64::from(ns > 1_000_000);
    }
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    WakeLateness { fifo, count, p50_ms: ms(late.quantile(0.5)), p99_ms: ms(late.quantile(0.99)), max_ms: ms(late.max()), late_over_1_ms: over as f64 / count.max(1) as f64 }
}

/// What real-time scheduling the loop thread got.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct RealTimeGrant {
    /// `SCHED_FIFO` at the requested priority.
    pub fifo: bool,
    /// All memory locked (`mlockall`), so that no page fault stalls the loop.
    pub locked: bool,
    /// Why what was not granted was not (one line each).
    pub warnings: Vec<String>,
}

/// Asks for `SCHED_FIFO` at `priority` for the calling thread and locked memory for the process;
/// what the system refuses becomes a warning and the loop runs with normal scheduling.
pub fn request_real_time(priority: i32) -> RealTimeGrant {
    let mut grant = RealTimeGrant::default();
    // SAFETY: plain system calls on this process and thread.
    unsafe {
        if libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) == 0 {
            grant.locked = true;
        } else {
            grant.warnings.push(format!("memory not locked (mlockall: {}); page faults may delay the loop", std::io::Error::last_os_error()));
        }
        let param = libc::sched_param { sched_priority: priority };
        let r = libc::pthread_setschedparam(libc::pthread_self(), libc::SCHED_FIFO, &param);
        if r == 0 {
            grant.fifo = true;
        } else {
            grant.warnings.push(format!("SCHED_FIFO {priority} refused ({}); the loop runs with normal scheduling", std::io::Error::from_raw_os_error(r)));
        }
    }
    grant
}

/// A histogram of durations in fixed bins (allocated once): percentiles without storing samples.
#[derive(Clone, Debug)]
pub struct Histogram {
    bin_ns: u64,
    bins: Vec<u64>,
    count: u64,
    max_ns: u64,
    sum_ns: u128,
}

impl Histogram {
    /// Bins of `bin` up to `range` (longer samples land in the last bin; the maximum is exact).
    pub fn new(bin: Duration, range: Duration) -> Histogram {
        let bin_ns = bin.as_nanos().max(1) as u64;
        let n = (range.as_nanos() as u64).div_ceil(bin_ns) as usize + 1;
        Histogram { bin_ns, bins: vec![0; n], count: 0, max_ns: 0, sum_ns: 0 }
    }

    /// Adds one sample.
    pub fn add(&mut self, ns: u64) {
        let i = ((ns / self.bin_ns) as usize).min(self.bins.len() - 1);
        self.bins[i] += 1;
        self.count += 1;
        self.max_ns = self.max_ns.max(ns);
        self.sum_ns += u128::from(ns);
    }

    /// Samples added.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// The `q` quantile (0..=1), to the upper edge of its bin (the maximum if that is smaller).
    pub fn quantile(&self, q: f64) -> Duration {
        if self.count == 0 {
            return Duration::ZERO;
        }
        let rank = ((q.clamp(0.0, 1.0) * self.count as f64).ceil() as u64).max(1);
        let mut seen = 0;
        for (i, n) in self.bins.iter().enumerate() {
            seen += n;
            if seen >= rank {
                return Duration::from_nanos(((i as u64 + 1) * self.bin_ns).min(self.max_ns));
            }
        }
        Duration::from_nanos(self.max_ns)
    }

    /// The largest sample.
    pub fn max(&self) -> Duration {
        Duration::from_nanos(self.max_ns)
    }

    /// The mean sample.
    pub fn mean(&self) -> Duration {
        if self.count == 0 { Duration::ZERO } else { Duration::from_nanos((self.sum_ns / u128::from(self.count)) as u64) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histogram_quantiles_of_known_samples() {
        let mut h = Histogram::new(Duration::from_micros(1), Duration::from_millis(10));
        for us in 1..=100u64 {
            h.add(us * 1000 - 500);
        }
        assert_eq!(h.count(), 100);
        assert_eq!(h.quantile(0.5), Duration::from_micros(50));
        assert_eq!(h.quantile(0.99), Duration::from_micros(99));
        assert_eq!(h.max(), Duration::from_nanos(99_500));
        h.add(50_000_000);
        assert_eq!(h.max(), Duration::from_millis(50));
    }

    #[test]
    fn sleeping_to_a_deadline_never_wakes_early() {
        let start = now_ns();
        let deadline = start + 3_000_000;
        sleep_until(deadline);
        assert!(now_ns() >= deadline);
    }

    #[test]
    fn wake_lateness_counts_every_wake_up_and_is_never_negative() {
        let w = wake_lateness(Duration::from_millis(1), 50, None);
        assert_eq!(w.count, 50);
        assert!(!w.fifo);
        assert!(0.0 <= w.p50_ms && w.p50_ms <= w.p99_ms && w.p99_ms <= w.max_ms + 0.005);
        assert!((0.0..=1.0).contains(&w.late_over_1_ms));
    }

    #[test]
    fn a_clock_at_half_speed_sleeps_twice_as_long_in_wall_time() {
        assert!(RobotClock::scaled(0.0).is_none() && RobotClock::scaled(1.5).is_none() && RobotClock::scaled(f64::NAN).is_none());
        let clock = RobotClock::scaled(0.5).unwrap();
        let (wall, robot) = (now_ns(), clock.now_ns());
        assert!(robot.abs_diff(wall / 2) < 1_000_000, "robot time is half the wall time");
        clock.sleep_until(robot + 3_000_000);
        assert!(now_ns() - wall >= 6_000_000, "3 ms of robot time are 6 ms of wall time");
        assert!(clock.now_ns() >= robot + 3_000_000);
    }
}
