//! The counting global allocator of the allocation tests. It counts the allocations of the
//! threads that switched counting on, so the test harness's own threads (which may allocate
//! while a test waits, seen on a loaded machine) are not counted. A test file installs it with
//! `#[global_allocator] static GLOBAL: counting_alloc::Counting = counting_alloc::Counting;`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The system allocator, counting the allocations of counting threads.
pub struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    static COUNTED: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTED.with(|c| c.get()) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// The number of allocations this thread makes while `work` runs.
pub fn allocations_during(work: impl FnOnce()) -> usize {
    COUNTED.with(|c| c.set(true));
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    work();
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTED.with(|c| c.set(false));
    after - before
}

/// The allocations of `steps` time steps of `simulation`, each sampling the rail at `x` [m] as
/// the probes do, after one first step outside the count.
pub fn step_allocations(
    simulation: &mut trackdyn::timedomain::Simulation,
    steps: usize,
    x: f64,
) -> usize {
    simulation.advance().unwrap();
    allocations_during(|| {
        for _ in 0..steps {
            simulation.advance().unwrap();
            std::hint::black_box(simulation.rail_displacement_at(x).unwrap());
        }
    })
}
