//! The two-rail track in the frequency domain, from its symmetric and antisymmetric families
//! (`docs/models/two_rails.md`): the receptances of the loaded and of the other rail
//! against the independent reference numbers there, and the special cases (`--rail both`
//! is the one-rail model, `roll = false` is the antisymmetric motion on fixed seats).

use trackdyn::floquet::{RailLoad, Receptance, TrackReceptance};
use trackdyn::support::{Seat, Support};
use trackdyn::track::{PeriodicRail, Rails, Track};

fn timoshenko_two_rails() -> Track {
    let mut t = Track::paper_table1_timoshenko();
    t.rails = Rails::Two;
    t
}

/// `docs/models/two_rails.md`, "Numbers" (an independent computation, reproduced by the
/// script there): a unit force above a sleeper on the left rail at 100 Hz, Table 1 damping:
/// |left| = 5.67e-9, |right| = 1.63e-10 m/N (Euler-Bernoulli), 6.02e-9 and 1.69e-10 m/N
/// (Timoshenko). The reference gives three digits: within 0.5 % (half a unit of the last digit
/// is 0.1-0.3 %).
#[test]
fn left_rail_force_at_100_hz_matches_the_independent_reference() {
    for (track, left, right) in [
        (Track::paper_table1_two_rails(), 5.67e-9, 1.63e-10),
        (timoshenko_two_rails(), 6.02e-9, 1.69e-10),
    ] {
        let r = TrackReceptance::new(&track)
            .unwrap()
            .at(100.0, 0.0, 0.0, 0, RailLoad::Left)
            .unwrap();
        let (l, o) = (r.rail.norm(), r.other_rail.unwrap().norm());
        println!("{:?}: |left| {l:.4e}, |right| {o:.4e} m/N", track.rail.beam);
        assert!((l / left - 1.0).abs() < 5e-3, "{l:e} vs {left:e}");
        assert!((o / right - 1.0).abs() < 5e-3, "{o:e} vs {right:e}");
        // the other rail is about 30 dB below the loaded one (docs/models/two_rails.md)
        let db = 20.0 * (l / o).log10();
        assert!((29.0..32.0).contains(&db), "{db} dB");
    }
}

/// `--rail both` (the same force on both rails) on the two-rail track is the one-rail model
/// (half-track) to round-off, for every receptance, both beams, 5-2500 Hz, above a sleeper and
/// at mid-span; the roll is zero and both rails move alike.
#[test]
fn same_force_on_both_rails_equals_one_rail_model() {
    let grid: Vec<f64> = (0..50).map(|k| 5.0 + 50.0 * k as f64).collect();
    for one in [Track::paper_table1(), Track::paper_table1_timoshenko()] {
        let mut two = one.clone();
        two.rails = Rails::Two;
        for force_x in [0.0, 0.3] {
            let a = TrackReceptance::new(&one)
                .unwrap()
                .sweep(&grid, force_x, force_x, None, RailLoad::Both)
                .unwrap();
            let b = TrackReceptance::new(&two)
                .unwrap()
                .sweep(&grid, force_x, force_x, None, RailLoad::Both)
                .unwrap();
            let reference = Receptance::new(&one.periodic_rail())
                .sweep(&grid, force_x, force_x)
                .unwrap();
            for (i, f) in grid.iter().enumerate() {
                let close = |x: trackdyn::C64, y: trackdyn::C64| (x - y).norm() <= 1e-14 * y.norm();
                assert!(close(a.rail[i], reference.rail[i]));
                assert!(close(b.rail[i], reference.rail[i]), "{f} Hz");
                assert!(close(b.other_rail.as_ref().unwrap()[i], reference.rail[i]));
                assert!(close(b.sleeper[i], reference.sleeper[i]));
                assert!(close(
                    b.sleeper_bounce.as_ref().unwrap()[i],
                    reference.sleeper[i]
                ));
                assert_eq!(b.sleeper_roll.as_ref().unwrap()[i].norm(), 0.0);
            }
            assert!(a.other_rail.is_none() && a.sleeper_roll.is_none());
        }
    }
}

/// `roll = false`: the antisymmetric family is the pad on a fixed seat (docs/models/two_rails.md),
/// so a left-rail force gives `left - right = H_a` of that one-rail problem, the roll is zero and
/// the sleeper seat is half the symmetric seat (bounce only).
#[test]
fn sleeper_without_roll_gives_fixed_seat_antisymmetric_support() {
    let mut track = Track::paper_table1_two_rails();
    track.sleeper.roll = false;
    let fixed = PeriodicRail {
        rail: track.rail,
        spacing: track.sleeper.spacing,
        support: Support {
            pad: track.pad.clone(),
            seat: Seat::Fixed,
        },
    };
    let grid: Vec<f64> = (0..26).map(|k| 5.0 + 100.0 * k as f64).collect();
    let two = TrackReceptance::new(&track)
        .unwrap()
        .sweep(&grid, 0.0, 0.0, None, RailLoad::Left)
        .unwrap();
    let h_a = Receptance::new(&fixed).sweep(&grid, 0.0, 0.0).unwrap();
    let h_s = Receptance::new(&track.periodic_rail())
        .sweep(&grid, 0.0, 0.0)
        .unwrap();
    for i in 0..grid.len() {
        let diff = two.rail[i] - two.other_rail.as_ref().unwrap()[i];
        assert!((diff - h_a.rail[i]).norm() < 1e-12 * h_a.rail[i].norm());
        let sum = two.rail[i] + two.other_rail.as_ref().unwrap()[i];
        assert!((sum - h_s.rail[i]).norm() < 1e-12 * h_s.rail[i].norm());
        assert_eq!(two.sleeper_roll.as_ref().unwrap()[i].norm(), 0.0);
        assert!((two.sleeper[i] - 0.5 * h_s.sleeper[i]).norm() < 1e-14 * h_s.sleeper[i].norm());
    }
}

/// The roll is the difference of the seats over the rail-seat distance, the bounce their
/// mean (docs/models/two_rails.md: `u_left = z + a theta`, `u_right = z - a theta`); the seat under
/// the right rail is found from the reversed load (the right rail loaded is the mirror image).
#[test]
fn roll_and_bounce_are_the_seat_kinematics() {
    let track = Track::paper_table1_two_rails();
    let a = 0.5 * track.sleeper.rail_seat_distance;
    let t = TrackReceptance::new(&track).unwrap();
    for f in [20.0, 150.0, 700.0, 2000.0] {
        let r = t.at(f, 0.0, 0.0, 0, RailLoad::Left).unwrap();
        let (z, theta) = (r.sleeper_bounce.unwrap(), r.sleeper_roll.unwrap());
        // the seat under the right rail: z - a theta
        let right_seat = z - theta * a;
        assert!((z + theta * a - r.sleeper).norm() < 1e-14 * r.sleeper.norm());
        // reciprocity and symmetry: bounce is the mean of both seats
        assert!(((r.sleeper + right_seat) * 0.5 - z).norm() < 1e-14 * z.norm());
        // the loaded rail's seat moves more than the other's below the first band edge
        if f < 100.0 {
            assert!(r.sleeper.norm() > right_seat.norm());
            assert!(
                theta.re > 0.0,
                "{f} Hz: roll {theta} should push the left seat down"
            );
        }
    }
}

/// The sweep runs in parallel and does not depend on the thread count (bit for bit).
#[test]
fn two_rail_sweep_is_independent_of_thread_count() {
    let track = timoshenko_two_rails();
    let t = TrackReceptance::new(&track).unwrap();
    let grid: Vec<f64> = (0..400).map(|k| 1.0 + 6.0 * k as f64).collect();
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| t.sweep(&grid, 0.3, 0.0, Some(1), RailLoad::Left).unwrap())
    };
    assert_eq!(run(1), run(3));
}

/// A rolling sleeper without its roll data is refused, naming the key.
#[test]
fn two_rail_track_without_roll_data_is_refused() {
    let mut track = Track::paper_table1_two_rails();
    track.sleeper.rotational_inertia = None;
    let e = TrackReceptance::new(&track).unwrap_err();
    assert!(e.to_string().contains("sleeper.rotational_inertia"), "{e}");
}

/// The antisymmetric band edges of the two-rail Table 1 track: every check of
/// `validation/two_rails.toml` (the paper's bracketed Table 3 values within 0.1 Hz, with
/// Table 3's mode classification) passes, and the edges are the independent reference values to
/// 0.01 Hz (`docs/models/two_rails.md`, "Numbers": 154.37, 271.65, 487.00, 1422.41, 1547.31 Hz).
#[test]
fn antisymmetric_band_edges_match_table3_brackets_and_the_independent_reference() {
    use trackdyn::validation::floquet_two_rails as checks;
    let track = checks::table1_two_rails(false);
    for row in checks::antisymmetric_band_checks(&track).unwrap() {
        println!(
            "{} | {} | {} | {}",
            row.name, row.expected, row.computed, row.note
        );
        assert!(row.passed, "{row:#?}");
    }
    let problem = checks::family(&track, trackdyn::track::Motion::Antisymmetric).unwrap();
    let bands = trackdyn::floquet::bands(&problem, 2000.0).unwrap();
    let found: Vec<f64> = bands.band_edges.iter().map(|e| e.frequency_hz).collect();
    let reference = [154.37, 271.65, 487.00, 1422.41, 1547.31];
    assert_eq!(found.len(), reference.len(), "{found:?}");
    for (f, n) in found.iter().zip(reference) {
        assert!((f - n).abs() < 0.01, "{f} vs {n}");
    }
}

/// The band checks can fail: with the roll inertia doubled the antisymmetric edges move off
/// the paper's brackets.
#[test]
fn antisymmetric_checks_fail_with_a_wrong_roll_inertia() {
    use trackdyn::validation::floquet_two_rails as checks;
    let mut track = checks::table1_two_rails(false);
    track.sleeper.rotational_inertia = track.sleeper.rotational_inertia.map(|j| 2.0 * j);
    let failed = checks::antisymmetric_band_checks(&track)
        .unwrap()
        .iter()
        .filter(|r| !r.passed)
        .count();
    assert!(failed >= 2, "{failed}");
}

/// The receptance checks of `trackdyn validate` (the reference numbers and the identities) pass
/// on a coarse grid.
#[test]
fn two_rail_receptance_checks_pass() {
    let rows =
        trackdyn::validation::floquet_two_rails::receptance_checks(&[5.0, 100.0, 1500.0]).unwrap();
    assert_eq!(rows.len(), 6);
    for row in rows {
        assert!(row.passed, "{row:#?}");
    }
}
