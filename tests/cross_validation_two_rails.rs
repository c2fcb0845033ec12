//! Issue 8, "Done when": a hammer blow on the left rail of the two-rail Table 1 track
//! (Timoshenko rails, 201 sleepers, 10 elements per span, step 2e-5 s: the one-rail
//! cross-check's discretisation, `src/validation/cross.rs`), the FFT receptance of the loaded
//! and of the other rail against the Floquet two-rail receptance (`TrackReceptance`, the
//! decomposition into the symmetric and antisymmetric families) within the one-rail
//! tolerances, 0.5 dB and 5 degrees at every FFT frequency in 30-2500 Hz. The other rail is
//! about 30 dB below the loaded one.

mod common;

use std::path::Path;

use num_complex::Complex64 as C64;
use trackdyn::floquet::{RailLoad, TrackReceptance};
use trackdyn::scenario::Scenario;
use trackdyn::signal::{fft_receptance, FftOptions};
use trackdyn::validation::cross::Tolerances;

#[test]
fn hammer_on_the_left_rail_matches_the_floquet_two_rail_receptance() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/impulse_one_rail.toml");
    let text = std::fs::read_to_string(&path)
        .unwrap()
        .replace("duration = 0.25 ", "duration = 0.4 ")
        .replace(
            "snapshots = [2.0e-4, 1.0e-3, 2.0e-3, 5.0e-3]",
            "snapshots = []",
        )
        .replace("probes = [0.0, 0.3, 1.2, 3.0]", "probes = [0.0]");
    let scenario = Scenario::from_str(&text, &path).unwrap();
    let run = common::run(&scenario);
    let dt = scenario.run.as_ref().unwrap().time.step;
    let fft = fft_receptance(
        dt,
        &run.total_force_history(),
        &[&run.rail_history_on(0, 0), &run.rail_history_on(0, 1)],
        &FftOptions::default(),
    )
    .unwrap();
    let [lo, hi] = Tolerances::IMPULSE_BAND_HZ;
    assert!(fft.usable_band_hz[1] >= hi, "{:?}", fft.usable_band_hz);
    let floquet = TrackReceptance::new(&scenario.track).unwrap();
    let mut worst = [(0.0f64, 0.0f64, 0.0f64); 2];
    for (k, &f) in fft.frequency_hz.iter().enumerate() {
        if !(lo..=hi).contains(&f) {
            continue;
        }
        let r = floquet.at(f, 0.0, 0.0, 0, RailLoad::Left).unwrap();
        let want = [r.rail, r.other_rail.unwrap()];
        for which in 0..2 {
            let ratio: C64 = fft.receptance[which][k] / want[which];
            let db = 20.0 * ratio.norm().log10();
            let deg = ratio.arg().to_degrees();
            if db.abs() > worst[which].0.abs() {
                worst[which].0 = db;
                worst[which].2 = f;
            }
            if deg.abs() > worst[which].1.abs() {
                worst[which].1 = deg;
            }
        }
    }
    for (which, name) in ["loaded rail", "other rail"].iter().enumerate() {
        let (db, deg, f) = worst[which];
        println!("{name}: worst {db:+.3} dB (at {f} Hz), {deg:+.2} deg");
        assert!(
            db.abs() <= Tolerances::IMPULSE_DB,
            "{name}: {db} dB at {f} Hz"
        );
        assert!(deg.abs() <= Tolerances::IMPULSE_DEG, "{name}: {deg} deg");
    }
}
