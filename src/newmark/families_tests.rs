//! Kernel tests of the family solver: [`FamilySolver`] against dense solves and products of
//! the full physical two-rail matrices it represents, `K = T^T diag(K_s, K_a) T` (module
//! docs), on random SPD family chains of every node count 3 to 40, with and without roll,
//! scalar and FMA kernels.

use nalgebra::DMatrix;

use super::{FamilySolver, FamilyTransform};
use crate::fe::two_rails::{FamilyModels, Matrices};
use crate::linalg::kernel_tests::{
    condition_number, dense, dense_solve, gamma, max_difference, max_norm, random_spd_chain,
    sleeper_layouts, Rng, NODE_COUNTS, SOLVE_TOLERANCE,
};
use crate::linalg::kernels::has_fma;
use crate::linalg::{ChainMatrix, ChainPairProduct, ChainSolver};
use crate::mesh::Mesh;

/// Half the rail-seat distance `a` [m] of the test models.
const HALF_SEAT_DISTANCE: f64 = 0.75;
/// `a0` [1/s^2] of the effective stiffness `K + a1 C + a0 M`.
const MASS_FACTOR: f64 = 3.0;
/// `a1` [1/s] of the effective stiffness.
const DAMPING_FACTOR: f64 = 0.7;

/// One family's mass, damping and stiffness chains.
struct Family {
    mass: ChainMatrix,
    damping: ChainMatrix,
    stiffness: ChainMatrix,
}

impl Family {
    /// Random SPD chains ([`random_spd_chain`]) with sleepers on `layout`; `placeholder`: the
    /// antisymmetric family of sleepers that cannot roll, whose sleeper DOFs are inert (unit
    /// stiffness, no mass, no damping, no coupling; [`crate::fe::two_rails`]).
    fn random(rng: &mut Rng, nodes: usize, layout: &[usize], placeholder: bool) -> Self {
        let mut family = Family {
            mass: random_spd_chain(rng, nodes, layout),
            damping: random_spd_chain(rng, nodes, layout),
            stiffness: random_spd_chain(rng, nodes, layout),
        };
        if placeholder {
            for m in [&mut family.mass, &mut family.damping] {
                m.sleeper_diagonal.fill(0.0);
                m.sleeper_coupling.fill(0.0);
            }
            family.stiffness.sleeper_diagonal.fill(1.0);
            family.stiffness.sleeper_coupling.fill(0.0);
        }
        family
    }

    /// The matrices as the two-rail assembly hands them over.
    fn matrices(&self) -> Matrices {
        Matrices {
            mass: self.mass.to_csc(),
            damping: self.damping.to_csc(),
            stiffness: self.stiffness.to_csc(),
        }
    }

    /// `K + a1 C + a0 M`, entry by entry.
    fn effective(&self) -> ChainMatrix {
        ChainMatrix::combination(
            &self.stiffness,
            DAMPING_FACTOR,
            &self.damping,
            MASS_FACTOR,
            &self.mass,
        )
    }
}

/// The dense `T` of `x' = T x` as the module docs define it: rows the symmetric family's
/// `2 N + S` DOFs then the antisymmetric one's, columns the physical DOFs (left rail, right
/// rail, bounces, rolls); rails `w_s = (w_l + w_r) / sqrt 2`, `w_a = (w_l - w_r) / sqrt 2`,
/// bounce `z' = sqrt 2 z`, roll `theta' = sqrt 2 a theta` (without roll the antisymmetric
/// family's sleeper rows are zero).
fn dense_transform(nodes: usize, sleepers: usize, roll: bool) -> DMatrix<f64> {
    let rail = 2 * nodes;
    let family = rail + sleepers;
    let physical = 2 * rail + sleepers * if roll { 2 } else { 1 };
    let (h, sqrt2) = (std::f64::consts::FRAC_1_SQRT_2, std::f64::consts::SQRT_2);
    let mut t = DMatrix::zeros(2 * family, physical);
    for d in 0..rail {
        t[(d, d)] = h;
        t[(d, rail + d)] = h;
        t[(family + d, d)] = h;
        t[(family + d, rail + d)] = -h;
    }
    for s in 0..sleepers {
        t[(rail + s, 2 * rail + s)] = sqrt2;
        if roll {
            t[(family + rail + s, 2 * rail + sleepers + s)] = sqrt2 * HALF_SEAT_DISTANCE;
        }
    }
    t
}

/// `diag(a, b)`.
fn block_diagonal(a: &DMatrix<f64>, b: &DMatrix<f64>) -> DMatrix<f64> {
    let n = a.nrows();
    let mut d = DMatrix::zeros(2 * n, 2 * n);
    d.view_mut((0, 0), (n, n)).copy_from(a);
    d.view_mut((n, n), (n, n)).copy_from(b);
    d
}

/// Checks `solver` (scalar and FMA kernels) against the physical matrices of the families
/// `[symmetric, antisymmetric]`: `solve_in_place` against the dense Cholesky solve of
/// `T^T diag(K_eff,s, K_eff,a) T`, and `T^T family_product(T p, T q)` against the dense
/// `M p + C q`, `M = T^T diag(M_s, M_a) T` and likewise `C`. Returns whether the two
/// kernels' bits differ.
fn check_family_solver(
    rng: &mut Rng,
    solver: &mut FamilySolver,
    families: [&Family; 2],
    roll: bool,
    what: &str,
) -> bool {
    let [symmetric, antisymmetric] = families;
    let nodes = symmetric.mass.diagonal.len();
    let sleepers = symmetric.mass.sleeper_node.len();
    let t = dense_transform(nodes, sleepers, roll);
    let physical = |f: fn(&Family) -> &ChainMatrix| {
        t.transpose() * block_diagonal(&dense(f(symmetric)), &dense(f(antisymmetric))) * &t
    };
    let k_eff = {
        let [s, a] = [symmetric.effective(), antisymmetric.effective()];
        t.transpose() * block_diagonal(&dense(&s), &dense(&a)) * &t
    };
    let (mass, damping) = (physical(|f| &f.mass), physical(|f| &f.damping));
    assert_eq!(solver.dof_count(), t.ncols(), "{what}");
    let kappa = condition_number(&k_eff);
    assert!(kappa <= 28.0, "{what}: condition number {kappa}");

    let n = t.ncols();
    let rhs = rng.vector(n);
    let expected = dense_solve(&k_eff, &rhs);
    let tolerance = SOLVE_TOLERANCE * max_norm(&expected);
    let (p, q) = (rng.vector(n), rng.vector(n));
    let to_family = |x: &[f64]| {
        (&t * nalgebra::DVector::from_column_slice(x))
            .as_slice()
            .to_vec()
    };
    let (p_family, q_family) = (to_family(&p), to_family(&q));
    let p = nalgebra::DVector::from_column_slice(&p);
    let q = nalgebra::DVector::from_column_slice(&q);
    let product = &mass * &p + &damping * &q;
    // Round-off bound of both sides: |T|^T (|M'| |T| |p| + |C'| |T| |q|), every entry a sum
    // of at most 64 products along the way (2 per entry of T, 15 per family row).
    let abs = |f: fn(&Family) -> &ChainMatrix| {
        block_diagonal(&dense(f(symmetric)).abs(), &dense(f(antisymmetric)).abs())
    };
    let t_abs = t.abs();
    let bound = t_abs.transpose()
        * (abs(|f| &f.mass) * (&t_abs * p.abs()) + abs(|f| &f.damping) * (&t_abs * q.abs()));

    let mut bits = Vec::new();
    for fma in [false, true] {
        solver.set_fma(fma);
        let mut x = rhs.clone();
        solver.solve_in_place(&mut x);
        let error = max_difference(&x, &expected);
        assert!(
            error <= tolerance,
            "{what}, fma {fma}: solve error {error:e} > {tolerance:e}"
        );
        let mut y = vec![f64::NAN; t.nrows()];
        solver.family_product(&p_family, &q_family, &mut y);
        let y = t.transpose() * nalgebra::DVector::from_vec(y);
        for k in 0..n {
            let tolerance = 2.0 * gamma(64) * bound[k];
            let error = (y[k] - product[k]).abs();
            assert!(
                error <= tolerance,
                "{what}, fma {fma}: product row {k}: error {error:e} > {tolerance:e}"
            );
        }
        bits.push((x, y));
    }
    bits[0] != bits[1]
}

/// [`FamilySolver`] built by [`FamilySolver::new`] from the family models of a mesh, on every
/// odd node count 3 to 39 a mesh can have (`(S - 1) e + 1` nodes, every `e` with `S` odd),
/// sleepers that roll and sleepers that hold the seats, against the dense solve of the full
/// physical effective stiffness `T^T diag(K_eff,s, K_eff,a) T` and the dense `M p + C q`:
/// the module docs' `K_eff^-1 r = T^-1 [K_eff,s^-1 (T^-T r)_s ; K_eff,a^-1 (T^-T r)_a]` and
/// `M p + C q = T^T [M_s' (T p)_s + C_s' (T q)_s ; M_a' (T p)_a + C_a' (T q)_a]`, each bracket
/// the twisted chain solve or the fused chain product ([`crate::linalg::kernel_tests`]).
///
/// Tolerances: the solve [`SOLVE_TOLERANCE`] of `|x|_inf` (condition number at most 28,
/// checked: 14 of a family chain times `kappa(T)^2 = 2`); the product Higham's componentwise
/// bound `2 gamma_64 |T|^T (|M'| |T| |p| + |C'| |T| |q|)`.
#[test]
fn family_solver_of_a_mesh_equals_dense_solve_of_the_two_rail_matrices() {
    let mut rng = Rng::new(0x0FA3_11E5);
    let (mut cases, mut fused_differs) = (0, 0);
    for nodes in NODE_COUNTS.filter(|n| n % 2 == 1) {
        let spans = nodes - 1;
        for elements_per_span in (1..=spans / 2).filter(|e| spans % e == 0 && (spans / e) % 2 == 0)
        {
            let sleepers = spans / elements_per_span + 1;
            let mesh = Mesh::new(sleepers, elements_per_span, 0.6).expect("a valid mesh");
            assert_eq!(mesh.node_count(), nodes);
            let layout: Vec<usize> = (0..sleepers).map(|s| mesh.sleeper_node(s)).collect();
            for roll in [true, false] {
                let symmetric = Family::random(&mut rng, nodes, &layout, false);
                let antisymmetric = Family::random(&mut rng, nodes, &layout, !roll);
                let models = FamilyModels {
                    symmetric: symmetric.matrices(),
                    antisymmetric: antisymmetric.matrices(),
                    nodes,
                    sleepers,
                    half_seat_distance: HALF_SEAT_DISTANCE,
                    roll,
                };
                let mut solver = FamilySolver::new(&models, &mesh, MASS_FACTOR, DAMPING_FACTOR)
                    .expect("positive definite by construction");
                let what = format!("{nodes} nodes, {sleepers} sleepers, roll {roll}");
                fused_differs += usize::from(check_family_solver(
                    &mut rng,
                    &mut solver,
                    [&symmetric, &antisymmetric],
                    roll,
                    &what,
                ));
                cases += 1;
            }
        }
    }
    assert!(cases >= 40, "{cases} meshes");
    if has_fma() {
        assert!(
            fused_differs > 0,
            "the FMA kernels never ran ({cases} cases)"
        );
    } else {
        eprintln!("no AVX2 + FMA on this CPU: the family solver's FMA kernels were skipped");
    }
}

/// The family solver on chains no mesh has: every node count 3 to 40, even ones included
/// (the twisted solves' arms of `m` and `m + 1` nodes), five sleeper layouts each, with and
/// without roll, against the same dense physical solve and product as
/// [`family_solver_of_a_mesh_equals_dense_solve_of_the_two_rail_matrices`] (same recurrences
/// and tolerances). The solver is assembled from its parts as [`FamilySolver::new`] does: the
/// twisted factors of each family's `K + a1 C + a0 M` and the fused products of `M`, `C`.
#[test]
fn family_solver_equals_dense_solve_on_every_node_count_3_to_40() {
    let mut rng = Rng::new(0x0FA3_11E5_0E7E);
    let (mut cases, mut fused_differs) = (0, 0);
    for nodes in NODE_COUNTS {
        for layout in sleeper_layouts(&mut rng, nodes) {
            for roll in [true, false] {
                let symmetric = Family::random(&mut rng, nodes, &layout, false);
                let antisymmetric = Family::random(&mut rng, nodes, &layout, !roll);
                let factor = |f: &Family| {
                    ChainSolver::new(&f.effective()).expect("positive definite by construction")
                };
                let transform = FamilyTransform {
                    nodes,
                    sleepers: layout.len(),
                    roll_scale: if roll {
                        std::f64::consts::SQRT_2 * HALF_SEAT_DISTANCE
                    } else {
                        0.0
                    },
                };
                let mut solver = FamilySolver {
                    transform,
                    solvers: [factor(&symmetric), factor(&antisymmetric)],
                    products: [&symmetric, &antisymmetric]
                        .map(|f| ChainPairProduct::new(&f.mass, &f.damping)),
                    scratch: vec![0.0; 2 * transform.family_dof_count()],
                };
                let what = format!("{nodes} nodes, sleepers on {layout:?}, roll {roll}");
                fused_differs += usize::from(check_family_solver(
                    &mut rng,
                    &mut solver,
                    [&symmetric, &antisymmetric],
                    roll,
                    &what,
                ));
                cases += 1;
            }
        }
    }
    assert_eq!(cases, 38 * 5 * 2);
    if has_fma() {
        assert!(
            fused_differs > 0,
            "the FMA kernels never ran ({cases} cases)"
        );
    } else {
        eprintln!("no AVX2 + FMA on this CPU: the family solver's FMA kernels were skipped");
    }
}
