//! Pad laws in the frequency-domain solver (`docs/models/pads.md`): the EVA pad anchored at Table 1
//! (set A) on the paper's Table 1 track, its band edges at the reference temperature and their
//! shifts with temperature, the pad checks of `trackdyn validate`, and pad studies against
//! temperature and preload.

use trackdyn::floquet::{self, PadVariable};
use trackdyn::pad::{Pad, ShiftLaw, Temperature};
use trackdyn::track::Track;
use trackdyn::validation::pads;

/// Table 1 track (Euler-Bernoulli rail) with set A, WLF constants of EVA at 20 °C.
fn eva_track(celsius: f64) -> Track {
    let mut track = Track::paper_table1();
    let mut pad = Pad::eva_set_a();
    pad.temperature = Some(Temperature {
        value: celsius,
        reference: 20.0,
        shift: ShiftLaw::Wlf {
            c1: 8.86,
            c2: 101.6,
        },
    });
    track.pad = pad;
    track
}

fn edges(track: &Track) -> Vec<f64> {
    pads::band_edges(track).unwrap()
}

/// `docs/models/pads.md`: set A gives a storage stiffness of 2.60e8 N/m and a loss factor of 0.152
/// at 100 Hz.
#[test]
fn set_a_at_100_hz_is_table_1_stiffness_with_loss_factor_0_152() {
    let k = eva_track(20.0)
        .pad
        .stiffness(2.0 * std::f64::consts::PI * 100.0);
    assert!((k.re / 2.60e8 - 1.0).abs() < 5e-4, "{}", k.re);
    assert!((k.im / k.re - 0.152).abs() < 5e-4, "{}", k.im / k.re);
}

/// `docs/models/pads.md`: band edges of the elastic Table 1 track with set A (storage stiffness
/// only): 156.3, 268.8, 517.4, 1422.4, 1583.6 Hz at the reference temperature.
#[test]
fn set_a_band_edges_at_the_reference_temperature_match_the_documented_values() {
    let found = edges(&eva_track(20.0));
    let expected = [156.3, 268.8, 517.4, 1422.4, 1583.6];
    assert_eq!(found.len(), expected.len(), "{found:?}");
    for (f, e) in found.iter().zip(expected) {
        assert!((f - e).abs() < 0.05, "{f} vs {e}");
    }
}

/// `docs/models/pads.md`: the third band edge (481.4 Hz in Table 2) with set A at +40 / +30 / +20 /
/// +10 °C is 439.7 / 475.2 / 517.4 / 583.4 Hz; at 0 °C and below set A saturates near 621 Hz.
#[test]
fn set_a_third_band_edge_follows_temperature_as_documented() {
    for (t, expected) in [(40.0, 439.7), (30.0, 475.2), (20.0, 517.4), (10.0, 583.4)] {
        let found = edges(&eva_track(t));
        assert!(
            (found[2] - expected).abs() < 0.05,
            "{t} °C: {} vs {expected}",
            found[2]
        );
    }
    for t in [0.0, -20.0] {
        let found = edges(&eva_track(t));
        assert!((found[2] - 621.0).abs() < 1.0, "{t} °C: {}", found[2]);
    }
}

/// Every pad check of `trackdyn validate` passes (closed forms, reference numbers, fit error,
/// identities).
#[test]
fn validate_pad_checks_all_pass() {
    let rows = pads::pad_checks().unwrap();
    assert!(rows.len() >= 25);
    for r in &rows {
        assert!(
            r.passed,
            "{}: expected {}, computed {}",
            r.name, r.expected, r.computed
        );
    }
}

/// A preload study of the studded pad: at the reference preload (20 kN) the track is the
/// Table 1 track (Table 2's third edge 481.4 Hz); stiffer at 80 kN (tangent ratio 3.0), softer
/// unloaded (ratio 1/3).
#[test]
fn preload_study_of_the_studded_pad_moves_the_band_edges() {
    let scenario = trackdyn::scenario::Scenario::from_str(
        pads::STUDDED_SCENARIO,
        std::path::Path::new("studded.toml"),
    )
    .unwrap();
    let grid = floquet::frequency_grid(10.0, 2000.0, 10.0).unwrap();
    let study = floquet::pad_study_of(
        &scenario.track,
        PadVariable::Preload,
        &[0.0, 20e3, 80e3],
        &grid,
        0.0,
        floquet::RailLoad::Both,
    )
    .unwrap();
    let third: Vec<f64> = study.band_edges_hz.iter().map(|e| e[0].1[2]).collect();
    assert!((third[1] - 481.4).abs() < 0.05, "{third:?}");
    assert!(third[0] < third[1] && third[1] < third[2], "{third:?}");
    // Frequency index 9 is 100 Hz.
    let ratio = (study.pad_stiffness[2][9] / study.pad_stiffness[1][9]).re;
    assert!((ratio - 3.0).abs() < 1e-12, "{ratio}");
    assert!((study.pad_stiffness[0][9].re - 2.6e8 / 3.0).abs() < 1.0);
}
