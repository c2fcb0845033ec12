//! The paper's numbers (Tables 2 and 3, 277.2 Hz, 1422.4 Hz) from the shipped scenario
//! `scenarios/paper_table1.toml`, with the values and tolerances fixed in
//! `validation/paper.toml` (physics notes, "Numbers to reproduce").

use std::path::Path;

use trackdyn::floquet::{self, Phase};
use trackdyn::scenario::Scenario;

fn paper_track() -> trackdyn::track::Track {
    Scenario::from_file(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/paper_table1.toml"
    )))
    .unwrap()
    .track
}

/// Table 2: passing (156.2, 263.9), (481.4, 1422.4), (1547.1, 5690.0) Hz; stopping bands
/// between them; every edge within 0.2 Hz.
#[test]
fn table2_band_edges_within_0_2_hz() {
    let bands = floquet::bands(&paper_track(), 5700.0).unwrap();
    println!("{bands:#?}");
    let expected_passing = [[156.2, 263.9], [481.4, 1422.4], [1547.1, 5690.0]];
    assert_eq!(
        bands.passing_bands_hz.len(),
        3,
        "{:?}",
        bands.passing_bands_hz
    );
    for (got, want) in bands.passing_bands_hz.iter().zip(expected_passing) {
        assert!((got[0] - want[0]).abs() < 0.2, "{got:?} vs {want:?}");
        assert!((got[1] - want[1]).abs() < 0.2, "{got:?} vs {want:?}");
    }
    let expected_stopping = [[0.0, 156.2], [263.9, 481.4], [1422.4, 1547.1]];
    for (got, want) in bands.stopping_bands_hz.iter().zip(expected_stopping) {
        assert!((got[0] - want[0]).abs() < 0.2, "{got:?} vs {want:?}");
        assert!((got[1] - want[1]).abs() < 0.2, "{got:?} vs {want:?}");
    }
}

/// Table 3: 156.2 in/in, 263.9 in/out, 481.4 out/in, 1547.1 out/out.
#[test]
fn table3_band_edge_modes() {
    let bands = floquet::bands(&paper_track(), 2000.0).unwrap();
    let expected = [
        (156.2, Phase::InPhase, Phase::InPhase),
        (263.9, Phase::InPhase, Phase::OutOfPhase),
        (481.4, Phase::OutOfPhase, Phase::InPhase),
        (1547.1, Phase::OutOfPhase, Phase::OutOfPhase),
    ];
    for (f, sleeper, adjacent) in expected {
        let edge = bands
            .band_edges
            .iter()
            .find(|e| (e.frequency_hz - f).abs() < 0.2)
            .unwrap_or_else(|| panic!("no band edge near {f} Hz: {:?}", bands.band_edges));
        assert_eq!(edge.sleeper_vs_rail, sleeper, "{f} Hz");
        assert_eq!(edge.adjacent_rail_points, adjacent, "{f} Hz");
        assert!(!edge.rail_node_at_sleeper, "{f} Hz");
    }
}

/// 1422.4 Hz: the pinned-pinned mode, (pi/l)^2 sqrt(EI/mu)/2pi, nodes at the sleepers.
#[test]
fn pinned_pinned_band_edge_has_rail_nodes_at_sleepers() {
    let track = paper_track();
    let bands = floquet::bands(&track, 2000.0).unwrap();
    let closed = track.rail.euler_pinned_pinned_hz(track.sleeper_spacing());
    assert!((closed - 1422.4).abs() < 0.05, "{closed}");
    let edge = bands
        .band_edges
        .iter()
        .find(|e| (e.frequency_hz - 1422.4).abs() < 0.2)
        .expect("edge near 1422.4 Hz");
    assert!(
        (edge.frequency_hz - closed).abs() < 1e-3,
        "{} vs {closed}",
        edge.frequency_hz
    );
    assert!(edge.rail_node_at_sleeper);
    assert_eq!(edge.adjacent_rail_points, Phase::OutOfPhase);
}
