//! Kernel tests of the chain linear algebra: the twisted block `L D L^T` solver
//! ([`ChainSolver`]), the fused products ([`ChainPairProduct`], scalar and AVX2, FMA on and
//! off; [`ChainMatrix::mul_add`]) and the multiply-add kernels, against nalgebra's dense
//! Cholesky and dense products on random chains of every node count 3 to 40.
//!
//! Every mesh of the crate has an odd node count (`(S - 1) e + 1` with `S` odd), where the two
//! arms of the twisted solve are equally long; these tests run the even counts too, where the
//! right arm is one node longer than the left. The random chains come from fixed seeds, so
//! every run draws the same matrices. The helpers are shared with the family solver's tests
//! ([`crate::newmark::families`]).

use nalgebra::{DMatrix, DVector};

use super::chain::{ChainMatrix, ChainPairProduct, ChainSolver};
#[cfg(target_arch = "x86_64")]
use super::kernels::Fused;
use super::kernels::{has_fma, mul_add, mul_transposed_add, MultiplyAdd, Plain};
use crate::random::SplitMix64;

/// Node counts of every test: 3 (the solver's least) to 40, odd and even.
pub(crate) const NODE_COUNTS: std::ops::RangeInclusive<usize> = 3..=40;

/// Unit round-off of `f64`, `u = 2^-53`.
const UNIT_ROUNDOFF: f64 = f64::EPSILON / 2.0;

/// Higham's `gamma_n = n u / (1 - n u)`: a sum of `n` products computed in any order, fused or
/// not, errs by at most `gamma_n` times the sum of the products' magnitudes (Higham, Accuracy
/// and Stability of Numerical Algorithms, 2nd ed., section 3.1).
pub(crate) fn gamma(n: usize) -> f64 {
    let nu = n as f64 * UNIT_ROUNDOFF;
    nu / (1.0 - nu)
}

/// Deterministic uniform deviates for the random chains.
pub(crate) struct Rng(SplitMix64);

impl Rng {
    /// A generator whose sequence is fixed by `seed`.
    pub(crate) fn new(seed: u64) -> Self {
        Rng(SplitMix64::new(seed))
    }

    /// Uniform in `[low, high)`.
    pub(crate) fn uniform(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * self.0.uniform()
    }

    /// True with probability one half.
    pub(crate) fn coin(&mut self) -> bool {
        self.0.next_u64() >> 63 == 1
    }

    /// A vector of `n` entries uniform in `[-1, 1)`.
    pub(crate) fn vector(&mut self, n: usize) -> Vec<f64> {
        (0..n).map(|_| self.uniform(-1.0, 1.0)).collect()
    }
}

/// The sleeper layouts every chain is tried with (the rail node of each sleeper, at most one
/// per node): none, one on every node, every other node from the first (as a mesh with two
/// elements per span), every third from the second (neither end), and a random subset.
pub(crate) fn sleeper_layouts(rng: &mut Rng, nodes: usize) -> Vec<Vec<usize>> {
    vec![
        Vec::new(),
        (0..nodes).collect(),
        (0..nodes).step_by(2).collect(),
        (1..nodes).step_by(3).collect(),
        (0..nodes).filter(|_| rng.coin()).collect(),
    ]
}

/// A random symmetric positive definite chain matrix of `nodes` rail nodes with sleepers on
/// `sleeper_node`: off-diagonal entries (node-block couplings, the diagonal blocks' `a01 =
/// a10`, the sleeper couplings) uniform in `[-1, 1)`, each diagonal entry the absolute sum of
/// its row's off-diagonal entries plus a margin uniform in `[1, 2)`. By Gershgorin's theorem
/// every eigenvalue lies in `[1, 2 R + 2]`, `R <= 6` the largest off-diagonal row sum (a rail
/// deflection row has at most 6 off-diagonal entries: 1 in its node block, 2 + 2 in the
/// neighbours' blocks, 1 sleeper), so the condition number is at most 14.
pub(crate) fn random_spd_chain(rng: &mut Rng, nodes: usize, sleeper_node: &[usize]) -> ChainMatrix {
    let upper: Vec<[f64; 4]> = (0..nodes - 1)
        .map(|_| std::array::from_fn(|_| rng.uniform(-1.0, 1.0)))
        .collect();
    let sleeper_coupling: Vec<f64> = sleeper_node
        .iter()
        .map(|_| rng.uniform(-1.0, 1.0))
        .collect();
    let sleeper_diagonal = sleeper_coupling
        .iter()
        .map(|c| c.abs() + rng.uniform(1.0, 2.0))
        .collect();
    let diagonal = (0..nodes)
        .map(|i| {
            let off = rng.uniform(-1.0, 1.0);
            // Row sums of |off-diagonal| of the deflection (0) and rotation (1) rows: the node
            // block's `off`, block (i, i + 1) row by row, block (i, i - 1) = (i - 1, i)^T
            // column by column, the sleepers' couplings (deflection only).
            let mut sum = [off.abs(); 2];
            if let Some(b) = upper.get(i) {
                sum[0] += b[0].abs() + b[1].abs();
                sum[1] += b[2].abs() + b[3].abs();
            }
            if i > 0 {
                let b = &upper[i - 1];
                sum[0] += b[0].abs() + b[2].abs();
                sum[1] += b[1].abs() + b[3].abs();
            }
            for (s, &node) in sleeper_node.iter().enumerate() {
                if node == i {
                    sum[0] += sleeper_coupling[s].abs();
                }
            }
            [
                sum[0] + rng.uniform(1.0, 2.0),
                off,
                off,
                sum[1] + rng.uniform(1.0, 2.0),
            ]
        })
        .collect();
    ChainMatrix {
        diagonal,
        upper,
        sleeper_node: sleeper_node.to_vec(),
        sleeper_diagonal,
        sleeper_coupling,
        seat_coupling: Vec::new(),
    }
}

/// The dense matrix of `a`, entry by entry from its blocks (rail node `i` at DOFs `2 i`,
/// `2 i + 1`, sleeper `s` at `2 N + s`; block `(i + 1, i)` is `(i, i + 1)^T`), independently of
/// [`ChainMatrix::to_csc`].
pub(crate) fn dense(a: &ChainMatrix) -> DMatrix<f64> {
    let nodes = a.diagonal.len();
    let rail = 2 * nodes;
    let mut d = DMatrix::zeros(a.dof_count(), a.dof_count());
    for (i, block) in a.diagonal.iter().enumerate() {
        for (k, &v) in block.iter().enumerate() {
            d[(2 * i + k / 2, 2 * i + k % 2)] = v;
        }
    }
    for (i, block) in a.upper.iter().enumerate() {
        for (k, &v) in block.iter().enumerate() {
            let (row, col) = (2 * i + k / 2, 2 * i + 2 + k % 2);
            d[(row, col)] = v;
            d[(col, row)] = v;
        }
    }
    for (s, &node) in a.sleeper_node.iter().enumerate() {
        d[(rail + s, rail + s)] = a.sleeper_diagonal[s];
        d[(2 * node, rail + s)] = a.sleeper_coupling[s];
        d[(rail + s, 2 * node)] = a.sleeper_coupling[s];
    }
    d
}

/// `|v|_inf`.
pub(crate) fn max_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// `|a - b|_inf`.
pub(crate) fn max_difference(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

/// The 2-norm condition number of a symmetric positive definite matrix (eigenvalues).
pub(crate) fn condition_number(a: &DMatrix<f64>) -> f64 {
    let eigenvalues = a.clone().symmetric_eigenvalues();
    eigenvalues.max() / eigenvalues.min()
}

/// `A^-1 b` by nalgebra's dense Cholesky.
pub(crate) fn dense_solve(a: &DMatrix<f64>, b: &[f64]) -> Vec<f64> {
    let cholesky = a
        .clone()
        .cholesky()
        .expect("the test matrices are positive definite by construction");
    cholesky
        .solve(&DVector::from_column_slice(b))
        .as_slice()
        .to_vec()
}

/// `A x` and `|A| |x|` (the bound of its round-off) of a dense matrix.
pub(crate) fn dense_product(a: &DMatrix<f64>, x: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let x = DVector::from_column_slice(x);
    let y = a * &x;
    let bound = a.abs() * x.abs();
    (y.as_slice().to_vec(), bound.as_slice().to_vec())
}

/// Relative tolerance of the solves against the dense Cholesky, of `|x|_inf`. A
/// backward-stable solve errs by about `kappa gamma_w` with `w` of the order of the bandwidth
/// (here both solvers are stable: the pivots of a diagonally dominant SPD matrix do not grow),
/// the dense one by `kappa gamma_n`; with `kappa <= 28` (checked; 14 for a chain, twice that
/// through the two-rail transform) and `n <= 240`, `kappa n u = 7.5e-13`.
pub(crate) const SOLVE_TOLERANCE: f64 = 1e-12;

/// The twisted block `L D L^T` of [`ChainSolver`] against nalgebra's dense Cholesky on random
/// diagonally dominant SPD chains of every node count 3 to 40 (at an even count `N` the left
/// arm has `m = (N - 1) / 2` nodes and the right arm `m + 1`), five sleeper layouts each, with
/// the scalar kernels and with the FMA ones.
///
/// Recurrences checked (the docs of [`ChainSolver`]): the sleepers condensed into the rail
/// node above them, `D_r -= c_s^2 / d_s`, `b_r -= (c_s / d_s) b_s`, and after the rail solve
/// `x_s = b_s / d_s - (c_s / d_s) x_r`; the left part `P_0 = D_0`,
/// `L_i = A_{i,i-1} P_{i-1}^{-1}`, `P_i = D_i - L_i A_{i-1,i}` (`0 < i < m`); the right part
/// `Q_{N-1} = D_{N-1}`, `R_i = A_{i,i+1} Q_{i+1}^{-1}`, `Q_i = D_i - R_i A_{i+1,i}`
/// (`m < i < N - 1`); the middle `T_m = D_m - L_m A_{m-1,m} - R_m A_{m+1,m}`; the forward
/// sweeps `y_i = b_i - L_i y_{i-1}`, `z_i = b_i - R_i z_{i+1}`, the middle
/// `x_m = T_m^{-1} (b_m - L_m y_{m-1} - R_m z_{m+1})` and the backward sweeps
/// `x_i = P_i^{-1} y_i - L_{i+1}^T x_{i+1}`, `x_j = Q_j^{-1} z_j - R_{j-1}^T x_{j-1}`.
///
/// Tolerance [`SOLVE_TOLERANCE`] of `|x|_inf`, the condition number of every chain checked
/// to be at most 14 (its construction, [`random_spd_chain`]). Where the CPU has AVX2 and FMA
/// the fused kernels must also differ from the scalar ones in the last bits of some solution
/// (so that both really ran); elsewhere the test says it skipped them.
#[test]
fn chain_solver_equals_dense_cholesky_on_every_node_count_3_to_40_scalar_and_fma() {
    let mut rng = Rng::new(0x7713_0019);
    let (mut cases, mut fused_differs) = (0, 0);
    for nodes in NODE_COUNTS {
        for layout in sleeper_layouts(&mut rng, nodes) {
            let a = random_spd_chain(&mut rng, nodes, &layout);
            let dense_a = dense(&a);
            let kappa = condition_number(&dense_a);
            assert!(kappa <= 14.0, "{nodes} nodes: condition number {kappa}");
            let b = rng.vector(a.dof_count());
            let expected = dense_solve(&dense_a, &b);
            let tolerance = SOLVE_TOLERANCE * max_norm(&expected);
            let mut solver = ChainSolver::new(&a).expect("positive definite by construction");
            let mut solutions = Vec::new();
            for fma in [false, true] {
                solver.set_fma(fma);
                let mut x = b.clone();
                solver.solve_in_place(&mut x);
                let error = max_difference(&x, &expected);
                assert!(
                    error <= tolerance,
                    "{nodes} nodes, sleepers on {layout:?}, fma {fma}: error {error:e} > {tolerance:e}"
                );
                solutions.push(x);
            }
            cases += 1;
            if solutions[0] != solutions[1] {
                fused_differs += 1;
            }
        }
    }
    assert_eq!(cases, 38 * 5);
    if has_fma() {
        assert!(
            fused_differs > 0,
            "the FMA kernels gave the scalar ones' bits on all {cases} chains: not run?"
        );
    } else {
        eprintln!("no AVX2 + FMA on this CPU: the FMA solve was skipped (set_fma(true) is scalar)");
    }
}

/// A chain that is not positive definite is an error of [`ChainSolver::new`], never a
/// factor: one diagonal block `-I` anywhere (either end, either arm, the twist node `m`) makes
/// `x^T A x < 0` for the unit vector on that node, so some pivot `P_i`, `Q_i` or `T_m` must
/// fail the 2x2 test (`a00 > 0`, `det > 0`) -- otherwise `A = L D L^T` with `D` positive
/// definite. Every node of every count 3 to 40; fewer than 3 nodes is an error too.
#[test]
fn chain_solver_rejects_a_negative_diagonal_block_on_any_node() {
    let mut rng = Rng::new(19);
    for nodes in NODE_COUNTS {
        let layout: Vec<usize> = (0..nodes).step_by(2).collect();
        let a = random_spd_chain(&mut rng, nodes, &layout);
        for i in 0..nodes {
            let mut indefinite = a.clone();
            indefinite.diagonal[i] = [-1.0, 0.0, 0.0, -1.0];
            assert!(
                ChainSolver::new(&indefinite).is_err(),
                "{nodes} nodes: a negative block on node {i} was factored"
            );
        }
        let mut negative_sleeper = a.clone();
        negative_sleeper.sleeper_diagonal[0] = -1.0;
        assert!(ChainSolver::new(&negative_sleeper).is_err());
    }
    let short = random_spd_chain(&mut rng, 2, &[0]);
    assert!(ChainSolver::new(&short).is_err());
}

/// A mass and a damping chain whose interior nodes `l .. N - r` share one block set (the
/// periodic track: the couplings `M_i,i+1`, `C_i,i+1` and the diagonals `M_ii`, `C_ii`), with
/// `l`, `r` random end nodes and the diagonals of every `stride`-th interior node changed by a
/// random correction (as a sleeper node's pad damping changes them), a sleeper on each
/// corrected node. Returns the matrices and the corrected nodes.
fn periodic_pair(
    rng: &mut Rng,
    nodes: usize,
    ends: (usize, usize),
    stride: usize,
) -> (ChainMatrix, ChainMatrix, Vec<usize>) {
    let (left, right) = ends;
    let interior = |i: usize| i >= left && i + right < nodes;
    let symmetric_block = |rng: &mut Rng| {
        let off = rng.uniform(-1.0, 1.0);
        [rng.uniform(1.0, 2.0), off, off, rng.uniform(1.0, 2.0)]
    };
    let base_diagonal = [symmetric_block(rng), symmetric_block(rng)];
    let base_upper: [[f64; 4]; 2] =
        std::array::from_fn(|_| std::array::from_fn(|_| rng.uniform(-1.0, 1.0)));
    let corrected: Vec<usize> = (0..nodes)
        .filter(|&i| interior(i) && (i - left) % stride == stride - 1)
        .collect();
    let chain = |k: usize, rng: &mut Rng| {
        let diagonal = (0..nodes)
            .map(|i| {
                if !interior(i) {
                    symmetric_block(rng)
                } else if corrected.contains(&i) {
                    let mut d = base_diagonal[k];
                    d[0] += rng.uniform(0.5, 1.0);
                    d
                } else {
                    base_diagonal[k]
                }
            })
            .collect();
        // Block (i, i + 1) is interior when both nodes are.
        let upper = (0..nodes - 1)
            .map(|i| {
                if interior(i) && interior(i + 1) {
                    base_upper[k]
                } else {
                    std::array::from_fn(|_| rng.uniform(-1.0, 1.0))
                }
            })
            .collect();
        ChainMatrix {
            diagonal,
            upper,
            sleeper_node: corrected.clone(),
            sleeper_diagonal: corrected.iter().map(|_| rng.uniform(1.0, 2.0)).collect(),
            sleeper_coupling: corrected.iter().map(|_| rng.uniform(-1.0, 1.0)).collect(),
            seat_coupling: Vec::new(),
        }
    };
    let mass = chain(0, rng);
    let damping = chain(1, rng);
    (mass, damping, corrected)
}

/// Checks `product` (scalar and FMA kernels) against the dense `M p + C q` of `mass` and
/// `damping` for one random `p`, `q`; returns whether the two kernels' bits differ.
fn check_pair_product(
    rng: &mut Rng,
    product: &mut ChainPairProduct,
    mass: &ChainMatrix,
    damping: &ChainMatrix,
    what: &str,
) -> bool {
    let n = mass.dof_count();
    let (p, q) = (rng.vector(n), rng.vector(n));
    let (mp, mp_bound) = dense_product(&dense(mass), &p);
    let (cq, cq_bound) = dense_product(&dense(damping), &q);
    let mut results = Vec::new();
    for fma in [false, true] {
        product.set_fma(fma);
        // Stale values in `y` must not matter: the product overwrites it.
        let mut y = vec![f64::NAN; n];
        product.apply(&p, &q, &mut y);
        for k in 0..n {
            // Each row sums at most 7 products of M and 7 of C (plus one sum): the kernel and
            // the dense product each err by at most gamma_15 (|M| |p| + |C| |q|)_k.
            let tolerance = 2.0 * gamma(15) * (mp_bound[k] + cq_bound[k]);
            let error = (y[k] - (mp[k] + cq[k])).abs();
            assert!(
                error <= tolerance,
                "{what}, fma {fma}: row {k} of {n}: {} vs {}, error {error:e} > {tolerance:e}",
                y[k],
                mp[k] + cq[k]
            );
        }
        results.push(y);
    }
    results[0] != results[1]
}

/// The fused product `y = M p + C q` of [`ChainPairProduct`] against the dense products, with
/// the scalar kernels and with the FMA ones, on every node count 3 to 40: (a) random chains
/// (no periodic interior: the one-pass loop `y_i = M_i,i-1 p_i-1 + M_ii p_i + M_i,i+1 p_i+1 +
/// (the same in C, q)`, the block `(i, i - 1)^T` product carried from node `i - 1`, then the
/// sleepers `y_s = M_ss p_s + C_ss q_s + M_rs p_r + C_rs q_r`, `y_r += M_rs p_s + C_rs q_s`);
/// (b) periodic chains, random end nodes and diagonal corrections on every second, third or
/// no interior node, where the AVX2 kernel computes the interior run four nodes at a time
/// with the constant blocks, the diagonal differences `(M_ii - M) p_i + (C_ii - C) q_i` added
/// after and the other nodes done one by one.
///
/// The interior run found is checked exactly: it starts at node `l + 1` and holds the whole
/// groups of four of the `N - l - r - 2` nodes whose both couplings are the interior's, none
/// when they are fewer than 16. Tolerance: Higham's componentwise bound of a sum of products,
/// `2 gamma_15 (|M| |p| + |C| |q|)` per row. Where the CPU has AVX2 and FMA, the AVX2 kernel
/// must have run on some chains and the fused results must differ from the scalar ones in
/// the last bits; elsewhere the test says it skipped them.
#[test]
fn chain_pair_product_equals_dense_products_scalar_and_avx_fma() {
    let mut rng = Rng::new(0x5EED_0005);
    let (mut fused_differs, mut avx_runs, mut cases) = (0, 0, 0);
    for nodes in NODE_COUNTS {
        for layout in sleeper_layouts(&mut rng, nodes) {
            let mass = random_spd_chain(&mut rng, nodes, &layout);
            let damping = random_spd_chain(&mut rng, nodes, &layout);
            let mut product = ChainPairProduct::new(&mass, &damping);
            assert_eq!(product.interior_run(), None, "{nodes} random nodes");
            let what = format!("random chain of {nodes} nodes, sleepers on {layout:?}");
            fused_differs += usize::from(check_pair_product(
                &mut rng,
                &mut product,
                &mass,
                &damping,
                &what,
            ));
            cases += 1;
        }
        for stride in [2, 3, nodes + 1] {
            let ends = (
                (rng.uniform(0.0, 4.0) as usize).min(nodes - 1),
                (rng.uniform(0.0, 4.0) as usize).min(nodes - 1),
            );
            let (mass, damping, corrected) = periodic_pair(&mut rng, nodes, ends, stride);
            let mut product = ChainPairProduct::new(&mass, &damping);
            let run_length = nodes.saturating_sub(ends.0 + ends.1 + 2);
            let expected = (run_length >= 16).then(|| {
                let start = ends.0 + 1;
                let end = start + run_length / 4 * 4;
                let corrections = corrected.iter().filter(|i| (start..end).contains(i));
                (start..end, corrections.count())
            });
            assert_eq!(
                product.interior_run(),
                expected,
                "{nodes} nodes, ends {ends:?}, stride {stride}"
            );
            avx_runs += usize::from(expected.is_some());
            let what = format!("periodic chain of {nodes} nodes, ends {ends:?}, stride {stride}");
            fused_differs += usize::from(check_pair_product(
                &mut rng,
                &mut product,
                &mass,
                &damping,
                &what,
            ));
            cases += 1;
        }
    }
    assert!(avx_runs >= 30, "only {avx_runs} chains had an interior run");
    if has_fma() {
        assert!(
            fused_differs > 0,
            "the FMA kernels gave the scalar ones' bits on all {cases} chains: not run?"
        );
    } else {
        eprintln!(
            "no AVX2 + FMA on this CPU: the AVX2 interior kernel and the FMA product were \
             skipped on {avx_runs} periodic chains (set_fma(true) is scalar)"
        );
    }
}

/// [`ChainMatrix::mul_add`] (`y += A x` by blocks: `y_i += A_i,i-1 x_i-1 + A_ii x_i +
/// A_i,i+1 x_i+1`, the sleepers' rows and columns added after) against the dense product, and
/// [`ChainMatrix::to_csc`] against the dense matrix entry by entry (exactly: it copies),
/// on every node count 3 to 40 and every sleeper layout. Tolerance `2 gamma_9 (|A| |x| + |y|)`
/// per row (at most 7 products and the added `y`).
#[test]
fn chain_matrix_product_and_csc_equal_the_dense_matrix() {
    let mut rng = Rng::new(40);
    for nodes in NODE_COUNTS {
        for layout in sleeper_layouts(&mut rng, nodes) {
            let a = random_spd_chain(&mut rng, nodes, &layout);
            let dense_a = dense(&a);
            let csc = a.to_csc();
            assert_eq!(DMatrix::from(&csc), dense_a, "{nodes} nodes, {layout:?}");
            let n = a.dof_count();
            let (x, y0) = (rng.vector(n), rng.vector(n));
            let (ax, bound) = dense_product(&dense_a, &x);
            let mut y = y0.clone();
            a.mul_add(&x, &mut y);
            for k in 0..n {
                let tolerance = 2.0 * gamma(9) * (bound[k] + y0[k].abs());
                let error = (y[k] - (y0[k] + ax[k])).abs();
                assert!(
                    error <= tolerance,
                    "{nodes} nodes: row {k}: error {error:e}"
                );
            }
        }
    }
}

/// The 2x2 block kernels compute `b x + c` and `b^T x + c` (row-major `b`); the plain
/// multiply-add rounds twice and the fused one once: with `a = 1 + 2^-30`, `b = 1 - 2^-30`,
/// `c = -1` the exact `a b + c = -2^-60`, which the fused kernel returns and the plain one
/// rounds to 0 (`a b = 1 - 2^-60` rounds to 1).
#[test]
fn block_kernels_multiply_add_and_fused_rounds_once() {
    fn check<A: MultiplyAdd>() {
        let b = [2.0, 3.0, 5.0, 7.0];
        assert_eq!(mul_add::<A>(&b, 1.0, 10.0, 100.0, 1000.0), (132.0, 1075.0));
        assert_eq!(
            mul_transposed_add::<A>(&b, 1.0, 10.0, 100.0, 1000.0),
            (152.0, 1073.0)
        );
    }
    check::<Plain>();
    let (a, b) = (1.0 + 2f64.powi(-30), 1.0 - 2f64.powi(-30));
    assert_eq!(Plain::madd(a, b, -1.0), 0.0);
    #[cfg(target_arch = "x86_64")]
    {
        check::<Fused>();
        assert_eq!(Fused::madd(a, b, -1.0), -(2f64.powi(-60)));
    }
}
