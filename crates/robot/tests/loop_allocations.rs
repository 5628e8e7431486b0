//! The daemon's real-time loop allocates nothing on the heap after start-up: counted by a global
//! allocator on the loop thread only, around each period's work (the runtime: estimator, controller,
//! safety checks; the hand-offs), through stand-up, balance, a gait-transition sequence, stopping and
//! lying down. The MPC solves on its own thread (Clarabel allocates in every solve), the transport
//! and the command socket on theirs.

#[path = "support/local.rs"]
mod local;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};

use quadgait_gait_core::GaitId;
use quadgait_robot::daemon::PeriodEvent;
use quadgait_sim_serve::ServeConfig;

struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}
static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);
static COUNTED_PERIODS: AtomicU64 = AtomicU64::new(0);

fn note() {
    if COUNTING.try_with(|c| c.get()).unwrap_or(false) {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    }
}

// SAFETY: forwards to the system allocator unchanged; only counts calls on a counting thread.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        unsafe { System.alloc(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Start-up: the first periods (the estimator's and the loop's first use of everything).
const START_UP_PERIODS: u64 = 10;

fn hook(event: PeriodEvent) {
    match event {
        PeriodEvent::Begin { index, .. } if index >= START_UP_PERIODS => {
            COUNTED_PERIODS.fetch_add(1, Ordering::Relaxed);
            COUNTING.with(|c| c.set(true));
        }
        PeriodEvent::Begin { .. } => {}
        PeriodEvent::End => COUNTING.with(|c| c.set(false)),
    }
}

#[test]
fn the_loop_allocates_nothing_after_start_up() {
    let mut config = local::scripted(GaitId::Trot, 1.2, 12.0);
    config.runtime.sequence = vec![(0.0, GaitId::Trot), (3.0, GaitId::Bound), (6.0, GaitId::Trot), (9.0, GaitId::TrotRun)];
    config.period_hook = Some(hook);
    let (daemon, served) = local::run(config, ServeConfig::default());
    assert!(!daemon.fault, "{}", daemon.exit);
    assert!(!served.fell, "{:?}", served.fall);
    let periods = COUNTED_PERIODS.load(Ordering::SeqCst);
    assert!(periods > 8000, "counted {periods} periods");
    assert_eq!(ALLOCATIONS.load(Ordering::SeqCst), 0, "heap allocations in {periods} loop periods");
    let walked: Vec<&str> = daemon.gaits_walked.iter().map(|w| w.gait.as_str()).collect();
    assert_eq!(walked, ["trot", "bound", "trot", "trot-run"], "the sequence's gaits in its order");
}
