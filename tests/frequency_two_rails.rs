//! Issue 8, "Done when": the two-rail receptance (the decomposition into wave families)
//! against a direct solve of the assembled two-rail FE model (both rails meshed, sleepers
//! with bounce and roll; faer sparse LU of `K - w^2 M + i w C`, no decomposition), the two
//! family FE solves combined as in `docs/models/two_rails.md` (`left = (H_s + H_a) / 2`,
//! `right = (H_s - H_a) / 2`, bounce `U_s / 2`, roll `U_a / (2 a)`). Both solve the same
//! discretisation, so they must agree to the round-off of the LU
//! ([`two_rails_fe::DIRECT_TOLERANCE`], 1e-9 relative), Euler-Bernoulli and Timoshenko, above a
//! sleeper and at mid-span (0.3 m), 5-2500 Hz. The computation is the library's
//! ([`two_rails_fe::direct_solve_comparison`]), the one `trackdyn validate` reports. (The FE
//! model against the continuous Floquet rail differs by the mesh's dispersion error, some 1e-3
//! at 2.5 kHz with 6 elements per span, so 1e-6 can only be asked of two solves of the same
//! model.)

use trackdyn::validation::two_rails_fe::{self, DIRECT_QUANTITIES, DIRECT_TOLERANCE};

#[test]
fn direct_two_rail_fe_solve_equals_the_family_fe_solves() {
    for timoshenko in [false, true] {
        let c = two_rails_fe::direct_solve_comparison(
            timoshenko,
            &two_rails_fe::DIRECT_QUICK_HZ,
            &[0.0, 0.3],
        )
        .unwrap();
        for (name, (rel, f, x)) in DIRECT_QUANTITIES.iter().zip(&c.worst) {
            println!("{}: {name}: worst {rel:.2e} at {f} Hz, x = {x} m", c.beam);
            assert!(
                *rel <= DIRECT_TOLERANCE,
                "{}: {name}: {rel:e} at {f} Hz, x = {x} m",
                c.beam
            );
        }
        assert!(two_rails_fe::direct_row(&c).passed);
    }
}
