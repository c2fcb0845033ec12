//! The direct frequency-domain solve of the assembled two-rail FE model (both rails meshed,
//! sleepers with bounce and roll; faer sparse LU of `K - w^2 M + i w C`, no decomposition)
//! against the two one-rail FE solves of its wave families combined as in `two_rails.md`
//! (`left = (H_s + H_a) / 2`, `right = (H_s - H_a) / 2`, bounce `U_s / 2`, roll `U_a / (2 a)`).
//! Both solve the same discretisation, so they must agree to round-off of the LU (1e-9
//! relative), Euler-Bernoulli and Timoshenko, above a sleeper and at mid-span, 5-2500 Hz. (The
//! FE model against the continuous Floquet rail differs by the mesh's dispersion error, some
//! 1e-3 at 2.5 kHz with 6 elements per span, so 1e-6 can only be asked of two solves of the
//! same model.)

use num_complex::Complex64 as C64;
use trackdyn::fe::{AbsorbingZone, FrequencyResponse, Mesh, TrackModel};
use trackdyn::track::{Rails, Track};

#[test]
fn direct_two_rail_fe_solve_equals_the_family_fe_solves() {
    for timoshenko in [false, true] {
        let mut track = if timoshenko {
            Track::paper_table1_timoshenko()
        } else {
            Track::paper_table1()
        };
        track.rails = Rails::Two;
        let mesh = Mesh::new(61, 6, 0.6).unwrap();
        let absorbing = AbsorbingZone {
            length: 9.0,
            ..AbsorbingZone::default()
        };
        let model = TrackModel::new(&track, mesh.clone(), absorbing).unwrap();
        let two = model.two_rails.as_ref().unwrap();
        let a = two.half_seat_distance;
        let mut one_rail = track.clone();
        one_rail.rails = Rails::One;
        let family = |m: &trackdyn::fe::two_rails::Matrices| {
            let mut f = TrackModel::new(&one_rail, mesh.clone(), absorbing).unwrap();
            f.mass = m.mass.clone().into();
            f.damping = m.damping.clone().into();
            f.stiffness = m.stiffness.clone().into();
            f
        };
        let (sym, anti) = (
            family(&two.families.symmetric),
            family(&two.families.antisymmetric),
        );
        let mut direct = FrequencyResponse::new(&model);
        let mut fs = FrequencyResponse::new(&sym);
        let mut fa = FrequencyResponse::new(&anti);
        let right = model.rail_offset(1);
        let mut worst = 0.0f64;
        for x in [0.0, 0.3] {
            let sleeper = mesh.nearest_sleeper(x);
            let (dofs, w) = trackdyn::fe::loads::consistent_load(&mesh, &model.section, x).unwrap();
            let at = |u: &[C64], offset: usize| -> C64 {
                (0..4).map(|k| u[offset + dofs[k]] * w[k]).sum()
            };
            for f in [5.0, 100.0, 155.0, 300.0, 487.0, 1000.0, 1547.0, 2500.0] {
                let u = direct.response(f, x).unwrap();
                let us = fs.response(f, x).unwrap();
                let ua = fa.response(f, x).unwrap();
                let (hs, ha) = (at(&us, 0), at(&ua, 0));
                let z = mesh.sleeper_dof(sleeper);
                let pairs = [
                    (at(&u, 0), 0.5 * (hs + ha)),
                    (at(&u, right), 0.5 * (hs - ha)),
                    (u[model.bounce_dof(sleeper)], 0.5 * us[z]),
                    (u[model.roll_dof(sleeper).unwrap()], ua[z] / (2.0 * a)),
                ];
                for (k, (got, want)) in pairs.iter().enumerate() {
                    let rel = (got - want).norm() / want.norm();
                    worst = worst.max(rel);
                    assert!(
                        rel <= 1e-9,
                        "timoshenko {timoshenko}, x = {x}, {f} Hz, quantity {k}: {got} vs {want} ({rel:e})"
                    );
                }
            }
        }
        println!("timoshenko {timoshenko}: worst relative difference {worst:e}");
    }
}
