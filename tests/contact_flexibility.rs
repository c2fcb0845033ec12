//! The track's response to a local load from selected columns of `K_eff^-1`
//! (`trackdyn::newmark::flexibility`): truncated where the columns fall below round-off of
//! their peak, it equals a full faer Cholesky solve of the whole track to round-off, for loads
//! on rail nodes, between nodes, on sleepers, near the ends and in the absorbing zones, for
//! several time steps and for the static stiffness (where the columns run to the ends).

use nalgebra_sparse::CscMatrix;
use trackdyn::fe::loads::consistent_load;
use trackdyn::fe::{AbsorbingZone, Mesh, TrackModel};
use trackdyn::newmark::flexibility::{ChainInverse, ChainLayout, Coupling};
use trackdyn::newmark::{effective_stiffness, FaerCholesky, NewmarkParameters, SystemMatrix};
use trackdyn::track::Track;

struct Case {
    name: &'static str,
    matrix: CscMatrix<f64>,
    model: TrackModel,
}

fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for track in [Track::paper_table1_timoshenko(), Track::paper_table1()] {
        let mesh = Mesh::new(41, 4, track.sleeper_spacing()).unwrap();
        let absorbing = AbsorbingZone {
            length: 6.0,
            ..AbsorbingZone::default()
        };
        let model = TrackModel::new(&track, mesh.clone(), absorbing).unwrap();
        for dt in [1.0e-5, 2.0e-5, 1.0e-4] {
            let [a0, a1, ..] = NewmarkParameters::average_acceleration(dt).coefficients();
            out.push(Case {
                name: if dt == 1.0e-5 {
                    "dt 1e-5"
                } else if dt == 2.0e-5 {
                    "dt 2e-5"
                } else {
                    "dt 1e-4"
                },
                matrix: effective_stiffness(&model.mass, &model.damping, &model.stiffness, a0, a1),
                model: model.clone(),
            });
        }
        out.push(Case {
            name: "static",
            matrix: model.stiffness.csc().clone(),
            model,
        });
    }
    out
}

/// Max |a - b| relative to max |b|, separately over deflections, rotations and sleepers.
fn relative_difference(mesh: &Mesh, a: &[f64], b: &[f64]) -> f64 {
    let groups: [Vec<usize>; 3] = [
        (0..mesh.node_count())
            .map(|i| mesh.deflection_dof(i))
            .collect(),
        (0..mesh.node_count())
            .map(|i| mesh.rotation_dof(i))
            .collect(),
        (0..mesh.sleepers).map(|s| mesh.sleeper_dof(s)).collect(),
    ];
    groups
        .iter()
        .map(|g| {
            let peak = g.iter().map(|&i| b[i].abs()).fold(0.0, f64::max);
            let diff = g.iter().map(|&i| (a[i] - b[i]).abs()).fold(0.0, f64::max);
            if peak == 0.0 {
                diff
            } else {
                diff / peak
            }
        })
        .fold(0.0, f64::max)
}

#[test]
fn truncated_responses_equal_full_solves_to_round_off() {
    for case in cases() {
        let mesh = case.model.mesh;
        let layout = ChainLayout::of_mesh(&mesh);
        let mut inverse = ChainInverse::new(&case.matrix, &layout, 4).unwrap();
        let mut full = FaerCholesky::new(&case.matrix).unwrap();
        let h = mesh.element_length(0);
        let mut couplings: Vec<(String, Coupling)> = Vec::new();
        for x in [
            0.0,
            0.3,
            0.0375,
            mesh.start() + 0.4 * h,
            mesh.end() - 0.1,
            -9.7,
            11.02,
        ] {
            let (dofs, w) = consistent_load(&mesh, &case.model.section, x).unwrap();
            couplings.push((format!("rail at {x} m"), Coupling::new(&dofs, &w)));
        }
        for s in [0, 3, 20, 40] {
            couplings.push((
                format!("sleeper {s}"),
                Coupling::single(mesh.sleeper_dof(s), 1.0),
            ));
        }
        couplings.push((
            "rotation at node 17".into(),
            Coupling::single(mesh.rotation_dof(17), 1.0),
        ));
        let mut worst = 0.0f64;
        let mut widest = 0usize;
        for (label, c) in &couplings {
            let mut response = inverse.new_response();
            inverse.response(c, &mut response);
            let mut truncated = vec![0.0; mesh.dof_count()];
            inverse.add_response(&response, 1.0, &mut truncated);
            let mut exact = vec![0.0; mesh.dof_count()];
            c.scatter(1.0, &mut exact);
            full.solve_in_place(&mut exact);
            let d = relative_difference(&mesh, &truncated, &exact);
            worst = worst.max(d);
            // The static stiffness (no mass term) is the ill-conditioned one: about 1e4 between
            // its stiffest bending entries and the support stiffness, so any two exact
            // solvers differ by some 1e-13 there; the effective stiffness of a step is
            // dominated by the mass term and well conditioned.
            let tolerance = if case.name == "static" { 1e-12 } else { 1e-13 };
            assert!(d < tolerance, "{} {label}: {d:e}", case.name);
            // The condensed flexibility equals N^T x of the full solve.
            let w = inverse.value(&response, c);
            let w_exact = c.dot(&exact);
            assert!(
                (w - w_exact).abs() < tolerance * w_exact.abs(),
                "{label}: {w} {w_exact}"
            );
            // Beyond the window the full solve is below the truncation threshold (plus the
            // full solve's own round-off).
            let (first, last) = response.window();
            widest = widest.max(last - first + 1);
            let peak = (0..mesh.node_count())
                .map(|i| exact[mesh.deflection_dof(i)].abs())
                .fold(0.0, f64::max);
            for i in (0..first).chain(last + 1..mesh.node_count()) {
                let v = exact[mesh.deflection_dof(i)].abs();
                assert!(
                    v <= 1e-15 * peak,
                    "{} {label}: node {i} {v:e} of {peak:e}",
                    case.name
                );
            }
        }
        println!(
            "{:>24} {}: worst difference {worst:.1e}, widest window {widest} of {} nodes ({:.1} m)",
            format!(
                "{:?}",
                case.model.section.shear_stiffness.map(|_| "Timoshenko")
            ),
            case.name,
            mesh.node_count(),
            (widest - 1) as f64 * h
        );
    }
}

/// On the effective stiffness of a time step the columns decay: the window is a few metres,
/// not the 120 m track (which is what makes a contact cheap). As dt falls the reach does not
/// shrink below some 25 elements: the effective stiffness tends to `a0 M`, and the inverse of
/// the consistent mass matrix decays by a fixed factor per element. Figures printed for the
/// record.
#[test]
fn effective_stiffness_columns_reach_a_few_metres() {
    let track = Track::paper_table1_timoshenko();
    let mesh = Mesh::new(201, 4, track.sleeper_spacing()).unwrap();
    let model = TrackModel::new(&track, mesh.clone(), AbsorbingZone::default()).unwrap();
    for (dt, reach) in [(1.0e-5, 6.0), (2.0e-5, 6.0), (1.0e-4, 10.0)] {
        let [a0, a1, ..] = NewmarkParameters::average_acceleration(dt).coefficients();
        let k = effective_stiffness(&model.mass, &model.damping, &model.stiffness, a0, a1);
        let mut inverse = ChainInverse::new(&k, &ChainLayout::of_mesh(&mesh), 4).unwrap();
        let (dofs, w) = consistent_load(&mesh, &model.section, 0.1).unwrap();
        let mut response = inverse.new_response();
        inverse.response(&Coupling::new(&dofs, &w), &mut response);
        let (first, last) = response.window();
        let half = 0.5 * (last - first) as f64 * mesh.element_length(0);
        println!("dt {dt:e} s: the response reaches {half:.2} m on each side");
        assert!(half < reach, "{dt}: {half} m");
    }
}
