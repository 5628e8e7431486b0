//! gait-core never allocates: a counting global allocator sees zero allocations while the scheduler
//! steps through transitions, computes horizons and the map answers queries.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

use quadgait_gait_core::{Contact, GaitId, GaitMap, GaitScheduler, SchedulerConfig, TerrainClass};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Counting on this thread only: the measured loop's allocations, not the test harness's own
    /// threads' (one of those allocated 4 times during the loop in a CI run on a loaded machine).
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

// SAFETY: forwards to the system allocator unchanged; only counts calls.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.try_with(Cell::get).unwrap_or(false) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn scheduler_fsm_horizon_and_map_do_not_allocate() {
    let mut map = GaitMap::new(&[0.3, 0.5, 0.7, 0.9, 1.1]).unwrap();
    map.insert(TerrainClass::Flat, 0.5, &[GaitId::Trot, GaitId::Trot, GaitId::Trot, GaitId::Run, GaitId::Run]).unwrap();
    let mut s = GaitScheduler::new(SchedulerConfig::default(), GaitId::Walk).unwrap();
    let mut horizon = [[Contact::Stance; 4]; 20];
    let targets = [GaitId::Run, GaitId::TrotRun, GaitId::Walk, GaitId::Bound];

    let before = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(true));
    let mut checksum = 0usize;
    for tick in 0..20_000 {
        if tick % 2500 == 0 {
            s.request(targets[(tick / 2500) % targets.len()]).unwrap();
        }
        s.step(0.001).unwrap();
        if tick % 25 == 0 {
            s.contact_horizon(0.025, &mut horizon).unwrap();
            checksum += horizon.iter().flatten().filter(|c| c.is_stance()).count();
        }
        let speed = (tick % 1200) as f64 / 1000.0;
        checksum += map.lookup(TerrainClass::Flat, 0.5, speed).unwrap().index();
        checksum += s.legs().iter().filter(|l| l.progress > 0.5).count();
    }
    COUNTING.with(|c| c.set(false));
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert!(checksum > 0);
    assert_eq!(after - before, 0, "gait-core allocated {} times", after - before);
}
