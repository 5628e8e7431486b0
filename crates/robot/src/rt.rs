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
}
