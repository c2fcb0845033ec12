//! A vehicle–track step allocates nothing: a counting global allocator sees no allocation
//! during 3,000 steps of a four-wheel car on a random profile with a wheel flat, over a
//! hanging sleeper with a damped ballast contact (wheels crossing elements included).

#[path = "common/contact.rs"]
mod contact_common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use contact_common::*;
use trackdyn::contact::ContactLaw;
use trackdyn::irregularity::{FlatShape, RailIrregularity, RailProfile, Spectrum, WheelFlat};
use trackdyn::timedomain::interaction::{SupportSetup, VehicleSetup};
use trackdyn::track::Track;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn vehicle_track_steps_allocate_nothing() {
    let mut model = track_model(&Track::paper_table1_timoshenko(), 41, 4, 6.0);
    let s = 22;
    let (k, c) = remove_ballast(&mut model, s);
    let support = SupportSetup {
        dof: model.mesh.sleeper_dof(s),
        gap: 0.2e-3,
        law: ContactLaw::Linear {
            stiffness: k,
            damping: c,
            tension: false,
        },
        label: "hanging sleeper".into(),
    };
    let profile = RailProfile {
        parts: vec![RailIrregularity::Random(
            Spectrum::Iso3095Limit
                .synthesise(0.01, 0.4, model.mesh.start(), model.mesh.length(), 1, "t")
                .unwrap(),
        )],
    };
    let setup = VehicleSetup {
        vehicle: short_car(30.0, 4.0),
        contact: ContactLaw::hertz_from_wheel_radius(0.46).unwrap(),
        defects: vec![(
            1,
            WheelFlat {
                length: 0.05,
                shape: FlatShape::New,
                wheel_radius: 0.46,
                angle: 0.3,
            },
        )],
    };
    let mut run = MechanismRun::new(model, 2e-5, &[setup], &[support], profile, true);
    run.step(1);
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for k in 2..=3000 {
        run.step(k);
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    assert_eq!(
        after - before,
        0,
        "{} allocations in 2999 steps",
        after - before
    );
}
