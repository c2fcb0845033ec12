//! The two solvers check each other (issue 4, reduced set): the time-domain finite-element
//! simulator of a finite track against the Floquet solver of the infinite track. Tolerances
//! and their reasons are fixed in `trackdyn::validation::cross::Tolerances`.

use trackdyn::track::Track;
use trackdyn::validation::cross::{self, RunSettings};
use trackdyn::validation::CheckRow;

fn assert_all_pass(rows: &[CheckRow]) {
    for r in rows {
        println!(
            "{} | {} | {} | {} | {}",
            r.name, r.expected, r.computed, r.deviation, r.tolerance
        );
    }
    for r in rows {
        assert!(r.passed, "{r:#?}");
    }
}

/// Impulse above a sleeper, Timoshenko rail, Table 1 damping: FFT receptance of the rail and
/// of the sleeper within 0.5 dB and 5 degrees of the Floquet receptance, 30-2500 Hz.
#[test]
fn impulse_fft_receptance_matches_floquet_timoshenko_above_sleeper() {
    let track = Track::paper_table1_timoshenko();
    let c = cross::impulse_comparison(
        &track,
        "Timoshenko, above a sleeper",
        0.0,
        &RunSettings::default(),
    )
    .unwrap();
    let rows: Vec<CheckRow> = c.iter().flat_map(cross::impulse_rows).collect();
    assert_all_pass(&rows);
}

/// Static deflection of the meshed track equals the Floquet static receptance within 0.5 %.
#[test]
fn static_deflection_matches_floquet() {
    let rows = cross::static_rows(
        &Track::paper_table1_timoshenko(),
        "Timoshenko",
        &RunSettings::default(),
    )
    .unwrap();
    assert_all_pass(&rows);
}

/// Harmonic load at 500 Hz: steady-state rail amplitude and phase at 0 and 1.2 m within 1 %
/// and 2 degrees of the Floquet transfer receptance.
#[test]
fn harmonic_steady_state_matches_floquet_transfer_receptance() {
    let rows = cross::harmonic_rows(
        &Track::paper_table1_timoshenko(),
        "Timoshenko",
        500.0,
        &[0.0, 1.2],
        &RunSettings::default(),
    )
    .unwrap();
    assert_all_pass(&rows);
}

/// A load moving at 1 m/s: deflection history at a probe within 1 % of the peak of the
/// static influence line from the Floquet static transfer receptance.
#[test]
fn slow_moving_load_follows_floquet_static_influence_line() {
    let rows = cross::moving_rows(
        &Track::paper_table1_timoshenko(),
        "Timoshenko",
        &RunSettings::default(),
    )
    .unwrap();
    assert_all_pass(&rows);
}
