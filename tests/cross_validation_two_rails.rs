//! Issue 8, "Done when": a hammer blow on the left rail of the two-rail Table 1 track
//! (Timoshenko rails, 201 sleepers, 10 elements per span, step 2e-5 s: the one-rail
//! cross-check's discretisation, `src/validation/cross.rs`), the FFT receptance of the loaded
//! and of the other rail against the Floquet two-rail receptance (`TrackReceptance`, the
//! decomposition into the symmetric and antisymmetric families) within the one-rail
//! tolerances, 0.5 dB and 5 degrees at every FFT frequency in 30-2500 Hz. The other rail is
//! about 30 dB below the loaded one. The computation is the library's
//! (`two_rails_fe::hammer_comparison`), the one `trackdyn validate` reports; the scenario
//! `scenarios/impulse_one_rail.toml` is that track.

use std::path::Path;

use trackdyn::scenario::Scenario;
use trackdyn::track::BeamTheory;
use trackdyn::validation::cross::Tolerances;
use trackdyn::validation::floquet_two_rails::table1_two_rails;
use trackdyn::validation::two_rails_fe;

#[test]
fn hammer_on_the_left_rail_matches_the_floquet_two_rail_receptance() {
    let comparisons = two_rails_fe::hammer_comparison(true).unwrap();
    for c in &comparisons {
        println!(
            "{}: worst {:+.3} dB (at {} Hz), {:+.2} deg (at {} Hz), {} frequencies",
            c.label,
            c.worst_db.0,
            c.worst_db.1,
            c.worst_deg.0,
            c.worst_deg.1,
            c.frequency_hz.len()
        );
        assert!(c.frequency_hz.len() > 900, "{}", c.frequency_hz.len());
        assert!(c.worst_db.0.abs() <= Tolerances::IMPULSE_DB, "{}", c.label);
        assert!(
            c.worst_deg.0.abs() <= Tolerances::IMPULSE_DEG,
            "{}",
            c.label
        );
    }
    // The other rail is some 30 dB below the loaded one (docs/models/two_rails.md): the check holds
    // there.
    let k = comparisons[0]
        .frequency_hz
        .iter()
        .position(|&f| f >= 100.0)
        .unwrap();
    let below =
        20.0 * (comparisons[1].floquet[k].norm() / comparisons[0].floquet[k].norm()).log10();
    assert!((-40.0..=-25.0).contains(&below), "{below} dB");
}

#[test]
fn impulse_one_rail_scenario_is_the_validated_two_rail_track() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/impulse_one_rail.toml");
    let mut track = Scenario::from_file(&path).unwrap().track;
    let validated = table1_two_rails(true);
    // The scenario prints the area A = mu / 7850 to seven digits; everything else is exact.
    match (&mut track.rail.beam, &validated.rail.beam) {
        (BeamTheory::Timoshenko { area, .. }, BeamTheory::Timoshenko { area: exact, .. }) => {
            assert!((*area / exact - 1.0).abs() <= 1e-7, "{area} vs {exact}");
            *area = *exact;
        }
        other => panic!("not Timoshenko rails: {other:?}"),
    }
    assert_eq!(track, validated);
}
