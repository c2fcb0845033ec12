//! The critical speed of the Table 1 track (`docs/models/moving_loads.md`: about 402 m/s
//! Euler-Bernoulli, 382 m/s Timoshenko, dynamic amplification about 1.11) does not move by more
//! than 0.5 m/s when the quadrature is refined (window and cut-off doubled: four times the
//! points).

use trackdyn::floquet::moving::{speed_grid, MovingSolver, Quadrature};
use trackdyn::track::Track;

#[test]
fn critical_speed_of_both_beams_is_stable_under_quadrature_refinement() {
    for (track, expected) in [
        (Track::paper_table1(), 402.0),
        (Track::paper_table1_timoshenko(), 382.0),
    ] {
        let solver = MovingSolver::new(&track).unwrap();
        let speeds = speed_grid(300.0, 500.0, 10.0).unwrap();
        let q = Quadrature::under_load(solver.is_timoshenko());
        let coarse = solver.critical_speed(1.0, &speeds, &q).unwrap();
        let fine = solver
            .critical_speed(1.0, &speeds, &q.refined(2.0))
            .unwrap();
        println!(
            "{expected}: {} and {} m/s, DAF {:.5} and {:.5}",
            coarse.critical_speed,
            fine.critical_speed,
            coarse.critical_max_rail / coarse.static_max_rail,
            fine.critical_max_rail / fine.static_max_rail
        );
        assert!((coarse.critical_speed - fine.critical_speed).abs() <= 0.5);
        assert!((fine.critical_speed - expected).abs() < 2.0);
        let daf = fine.critical_max_rail / fine.static_max_rail;
        assert!((daf - 1.11).abs() < 0.01, "{daf}");
        assert!(!fine.peak_at_range_end);
    }
}
