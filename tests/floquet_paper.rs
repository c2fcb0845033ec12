//! The paper's numbers (Tables 2 and 3, 277.2 Hz, 1422.4 Hz) from the shipped scenario
//! `scenarios/paper_table1.toml`. Expected values, tolerances and their reasons are in
//! `validation/paper.toml` (`docs/models/physics.md`, "Numbers to reproduce"); `trackdyn validate`
//! runs the same checks.

use std::path::Path;

use trackdyn::floquet;
use trackdyn::scenario::Scenario;
use trackdyn::validation::{paper_checks, CheckRow};

fn paper_track() -> trackdyn::track::Track {
    Scenario::from_file(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/paper_table1.toml"
    )))
    .unwrap()
    .track
}

fn assert_rows(filter: &str) {
    let rows: Vec<CheckRow> = paper_checks(&paper_track())
        .unwrap()
        .into_iter()
        .filter(|r| r.name.contains(filter))
        .collect();
    assert!(!rows.is_empty(), "no check matches {filter}");
    for r in &rows {
        println!(
            "{} | {} | {} | {} | {}",
            r.name, r.expected, r.computed, r.deviation, r.note
        );
    }
    for r in &rows {
        assert!(r.passed, "{r:#?}");
    }
}

/// Table 2 and Table 3: every band edge within 0.2 Hz, and each band-edge mode.
#[test]
fn table2_and_table3_band_edges_and_modes() {
    assert_rows("Table 2");
}

/// 1422.4 Hz is the pinned-pinned mode with nodes at the sleepers.
#[test]
fn pinned_pinned_band_edge_is_closed_form_with_rail_nodes() {
    assert_rows("1422.4");
}

/// 277.2 Hz: the pole of Delta (paper prints 277.0).
#[test]
fn sleeper_resonance_at_277_2_hz() {
    assert_rows("277.2");
}

/// The band structure itself: three passing bands below 5.7 kHz, stopping bands between them
/// starting at 0 Hz, band lists contiguous.
#[test]
fn bands_alternate_and_cover_the_range() {
    let bands = floquet::bands(&paper_track().periodic_rail(), 5700.0).unwrap();
    assert_eq!(bands.passing_bands_hz.len(), 3, "{bands:?}");
    assert_eq!(bands.stopping_bands_hz.len(), 4, "{bands:?}");
    assert_eq!(bands.stopping_bands_hz[0][0], 0.0);
    for (p, s) in bands.passing_bands_hz.iter().zip(&bands.stopping_bands_hz) {
        assert_eq!(p[0], s[1]);
    }
    assert_eq!(bands.band_edges.len(), 6);
}

/// The checks can fail: with the whole sleeper and its whole ballast under one rail (the
/// paper's printed m_S = mu_S l_S, q = q_B l_S), Table 2 is not reproduced
/// (`docs/models/physics.md`, "Misprints in the paper").
#[test]
fn whole_sleeper_model_fails_table2() {
    let mut track = paper_track();
    track.sleeper.mass *= 2.0;
    track.ballast.stiffness *= 2.0;
    track.ballast.damping *= 2.0;
    let rows = paper_checks(&track).unwrap();
    let failed = rows
        .iter()
        .filter(|r| r.name.contains("Table 2") && !r.passed)
        .count();
    assert!(failed >= 3, "{rows:#?}");
}
