//! A time step with viscoelastic pads allocates nothing: a counting global allocator sees no
//! allocation during 2,000 steps of a moving-load run on the EVA pad of set A (4 Maxwell
//! branches per pad, `scenarios/pads/paper_table1_eva_pad.toml`) and on the fitted
//! fractional-Zener EVA pad, block solver and faer reference (allocations counted on the
//! stepping thread only).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use trackdyn::newmark::SolverKind;
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::Simulation;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    /// Set on the stepping thread only: the test harness's own threads may allocate meanwhile.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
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

const RUN: &str = r#"
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 6.0
[time]
step = 2.0e-5
duration = 0.04
[[load]]
kind = "moving"
force = 1.0e5
speed = 80.0
start = -2.0
frequency = 100.0
[output]
probes = [0.0, 0.3]
"#;

#[test]
fn time_steps_with_maxwell_branches_allocate_nothing() {
    for file in [
        "paper_table1_eva_pad.toml",
        "paper_table1_eva_fractional_zener.toml",
    ] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios/pads")
            .join(file);
        let text = std::fs::read_to_string(&path).unwrap() + RUN;
        let scenario = Scenario::from_str(&text, &path).unwrap();
        let spec = scenario.run.as_ref().unwrap();
        for solver in [SolverKind::BlockChain, SolverKind::FaerCholesky] {
            let mut simulation = Simulation::with_solver(&scenario.track, spec, solver).unwrap();
            assert!(!simulation.model().pad.series().branches.is_empty());
            simulation.advance().unwrap();
            let before = ALLOCATIONS.load(Ordering::SeqCst);
            COUNTING.with(|c| c.set(true));
            for _ in 0..2000 {
                simulation.advance().unwrap();
                std::hint::black_box(simulation.rail_displacement_at(0.3).unwrap());
            }
            COUNTING.with(|c| c.set(false));
            let after = ALLOCATIONS.load(Ordering::SeqCst);
            assert_eq!(after - before, 0, "{file}, {solver:?}");
        }
    }
}
