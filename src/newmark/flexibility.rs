//! Selected columns of the inverse of a chain matrix: the track's response `x = A^-1 N` to a
//! local load vector `N` (a wheel's contact point, a sleeper's ballast contact) without a
//! solve of the whole track, and the condensed flexibility `N_j^T A^-1 N_k` that couples the
//! local forces of [`crate::newmark::local`].
//!
//! ## The chain
//! `A` is symmetric positive definite with the track's structure ([`ChainLayout`]): chain
//! nodes of `b` DOFs each (a rail node: deflection and rotation), coupled only to their
//! neighbours, and leaves of `l` DOFs (a sleeper) coupled only to themselves and to one chain
//! node. Condensing each leaf into its node (`D'_i = D_i - C S^-1 C^T`) leaves a
//! block-tridiagonal matrix with diagonal blocks `D'_i` and upper blocks `U_i = A_{i,i+1}`.
//! A leaf may also couple to two neighbouring nodes `i`, `i + 1` (a sleeper on a rail seat of a
//! width, [`ChainLayout::leaf_on_element`]): with `C = [C_i; C_i+1]` its condensation changes
//! `D_i`, `D_{i+1}` and `U_i` (`U'_i = U_i - C_i S^-1 C_{i+1}^T`), and the matrix stays
//! block-tridiagonal.
//!
//! ## Columns of the inverse from one-sided factorisations
//! With the left and right Schur complements
//!
//! ```text
//! P_0 = D'_0,          P_k = D'_k - U_{k-1}^T P_{k-1}^-1 U_{k-1}       (eliminating from the left)
//! Q_{N-1} = D'_{N-1},  Q_k = D'_k - U_k Q_{k+1}^-1 U_k^T               (eliminating from the right)
//! ```
//!
//! the block column `X_k = (A'^-1)_{k,i}` of node `i` is (Meurant, SIAM J. Matrix Anal. Appl. 13
//! (1992) 707, sec. 3)
//!
//! ```text
//! X_i = T_i^-1,  T_i = P_i + Q_i - D'_i
//! X_k = -(P_k^-1 U_k) X_{k+1}          for k < i   (rows k < i of A' X = e_i, eliminated from the left)
//! X_k = -(Q_k^-1 U_{k-1}^T) X_{k-1}    for k > i   (rows k > i, eliminated from the right)
//! ```
//!
//! Proof of the recurrences: the rows `k < i` of `A' X = e_i` are homogeneous; eliminating them
//! from the left end gives `P_k X_k + U_k X_{k+1} = 0` by induction on `k` (the definition of
//! `P_k`); likewise from the right end for `k > i`; row `i` then reads `T_i X_i = I`. A
//! leaf's response follows from its own row: `x_leaf = S^-1 (f_leaf - C^T x_node)`.
//!
//! ## Truncation
//! The effective stiffness of a time step, `K + a0 M + a1 C` with `a0 = 4 / dt^2`, is dominated
//! by the mass term: the rail behaves as a beam on a foundation of stiffness `4 mu / dt^2` per
//! length, whose static response decays like `exp(-beta x)` with
//! `beta = (mu / (EI dt^2))^(1/4)` (12 /m for UIC60 at dt = 2e-5 s, 5.5 /m at 1e-4 s). The
//! columns therefore fall to round-off within a few metres (measured on the 201-sleeper track
//! with 4 elements per span: 4.3, 3.2 and 4.9 m on each side at dt = 1e-5, 2e-5 and 1e-4 s).
//! As `dt` falls the reach does not shrink below some 25 elements: `K_eff` tends to `a0 M`, and
//! the inverse of the consistent mass matrix decays by a fixed factor per element. The
//! recurrence stops once every
//! entry of two consecutive node blocks is below [`TRUNCATION`] (2^-56 = 1.4e-17) times the
//! largest magnitude that entry reached so far, i.e. below the round-off of the column's own
//! peak: the entries left out are smaller than the rounding errors of any solve of the full
//! system, and they keep decaying (the recurrence beyond the cut is the same contraction that
//! brought them there). The tests compare truncated responses with full faer solves of the
//! whole track: they agree to round-off (1e-15 of the peak), and the full solves' entries beyond
//! the cut are below the threshold. On a static stiffness (no mass term) the columns decay
//! slowly and simply run to the ends of the track: the same code, exact, only longer.
//!
//! Block columns are cached (a few slots, least recently used is replaced): a moving wheel needs
//! a new one only when it enters a new element. Computing into a slot and forming a response
//! allocate nothing.

use nalgebra_sparse::CscMatrix;

use crate::error::{Error, Result};
pub use crate::linalg::ChainLayout;

/// Relative threshold below which a column entry is dropped (2^-56, below the round-off of the
/// entry's peak).
pub const TRUNCATION: f64 = 1.3877787807814457e-17;

/// Largest chain-node block handled (DOFs per node).
pub const MAX_BLOCK: usize = 8;

/// A local load vector `N`: up to four DOFs and their weights (a point on a rail element: the
/// shape-function values at the contact point; a sleeper: one DOF with weight 1). The local
/// force `F` acts on the structure as `N F`, and the structure's displacement at the point is
/// `N^T u`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coupling {
    /// DOFs.
    pub dofs: [usize; 4],
    /// Weights [-, m, ...] (per unit force).
    pub weights: [f64; 4],
    /// Number of entries used.
    pub len: usize,
}

impl Coupling {
    /// A coupling on the given DOFs and weights (at most four).
    pub fn new(dofs: &[usize], weights: &[f64]) -> Self {
        assert!(dofs.len() == weights.len() && dofs.len() <= 4);
        let mut c = Coupling {
            len: dofs.len(),
            ..Default::default()
        };
        c.dofs[..dofs.len()].copy_from_slice(dofs);
        c.weights[..dofs.len()].copy_from_slice(weights);
        c
    }

    /// One DOF with weight `weight`.
    pub fn single(dof: usize, weight: f64) -> Self {
        Self::new(&[dof], &[weight])
    }

    /// `N^T x`.
    pub fn dot(&self, x: &[f64]) -> f64 {
        (0..self.len)
            .map(|k| self.weights[k] * x[self.dofs[k]])
            .sum()
    }

    /// `y += factor N`.
    pub fn scatter(&self, factor: f64, y: &mut [f64]) {
        for k in 0..self.len {
            y[self.dofs[k]] += factor * self.weights[k];
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Place {
    Unset,
    Node(usize, usize),
    Leaf(usize, usize),
}

#[derive(Debug, Clone)]
struct BlockColumn {
    node: usize,
    first: usize,
    last: usize,
    used: u64,
    /// `X_k` row-major `b x b` at `values[b^2 k ..]` for `first <= k <= last`.
    values: Vec<f64>,
}

/// The response `x = A^-1 N` of one coupling over a window of chain nodes (zero outside; the
/// leaves' values follow from the nodes', see the module docs). Preallocated once per contact.
#[derive(Debug, Clone)]
pub struct Response {
    first: usize,
    last: usize,
    /// Node values, `b` per node, valid on `first..=last`.
    values: Vec<f64>,
    /// The coupling's own loads on leaves: (leaf, local DOF, weight).
    leaf_load: [(usize, usize, f64); 4],
    leaf_load_len: usize,
}

impl Response {
    /// The window of chain nodes `(first, last)` where the response is not zero.
    pub fn window(&self) -> (usize, usize) {
        (self.first, self.last)
    }
}

fn matmul(a: &[f64], b: &[f64], out: &mut [f64], n: usize) {
    for i in 0..n {
        for j in 0..n {
            let mut s = 0.0;
            for k in 0..n {
                s += a[i * n + k] * b[k * n + j];
            }
            out[i * n + j] = s;
        }
    }
}

fn transpose(a: &[f64], n: usize) -> Vec<f64> {
    let mut t = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            t[j * n + i] = a[i * n + j];
        }
    }
    t
}

/// Inverse of a small symmetric positive definite matrix (Cholesky); `None` if it is not.
fn spd_inverse(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut l = vec![0.0; n * n];
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= l[j * n + k] * l[j * n + k];
        }
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        let d = d.sqrt();
        l[j * n + j] = d;
        for i in j + 1..n {
            let mut s = 0.5 * (a[i * n + j] + a[j * n + i]);
            for k in 0..j {
                s -= l[i * n + k] * l[j * n + k];
            }
            l[i * n + j] = s / d;
        }
    }
    // Columns of the inverse: solve L L^T x = e_c.
    let mut inv = vec![0.0; n * n];
    let mut y = vec![0.0; n];
    for c in 0..n {
        for i in 0..n {
            let mut s = if i == c { 1.0 } else { 0.0 };
            for k in 0..i {
                s -= l[i * n + k] * y[k];
            }
            y[i] = s / l[i * n + i];
        }
        for i in (0..n).rev() {
            let mut s = y[i];
            for k in i + 1..n {
                s -= l[k * n + i] * inv[k * n + c];
            }
            inv[i * n + c] = s / l[i * n + i];
        }
    }
    // Exactly symmetric.
    for i in 0..n {
        for j in i + 1..n {
            let m = 0.5 * (inv[i * n + j] + inv[j * n + i]);
            inv[i * n + j] = m;
            inv[j * n + i] = m;
        }
    }
    Some(inv)
}

fn csc_get(a: &CscMatrix<f64>, row: usize, col: usize) -> f64 {
    let (offsets, indices, values) = a.csc_data();
    let range = offsets[col]..offsets[col + 1];
    match indices[range.clone()].binary_search(&row) {
        Ok(k) => values[range.start + k],
        Err(_) => 0.0,
    }
}

/// Selected columns of the inverse of a chain matrix (module docs), with a cache of block
/// columns.
#[derive(Debug, Clone)]
pub struct ChainInverse {
    layout: ChainLayout,
    place: Vec<Place>,
    /// `P_k^-1 U_k`, `k < N - 1`.
    left_transfer: Vec<f64>,
    /// `Q_k^-1 U_{k-1}^T`, `k >= 1` (stored at `k`).
    right_transfer: Vec<f64>,
    /// `T_k^-1`, the diagonal blocks of the inverse.
    diagonal_inverse: Vec<f64>,
    /// `S^-1` per leaf (`l x l`).
    leaf_inverse: Vec<f64>,
    /// `S^-1 C^T` per leaf (`l x (span b)`, `span` the nodes a leaf couples to).
    leaf_ratio: Vec<f64>,
    /// Leaves of each node: `leaves[leaf_offsets[i]..leaf_offsets[i + 1]]`.
    leaf_offsets: Vec<usize>,
    leaves: Vec<usize>,
    slots: Vec<BlockColumn>,
    clock: u64,
    /// True when node `i`'s DOFs are `b i .. b (i + 1)` (one rail): [`ChainInverse::add_response`]
    /// then adds a window as one contiguous slice.
    contiguous_nodes: bool,
}

impl ChainInverse {
    /// Prepares the selected inverse of `a` (symmetric positive definite, with the structure
    /// `layout`), with `slots` cached block columns (at least 2 per moving contact that is
    /// evaluated each step, plus one per fixed contact). Errors when an entry of `a` does not
    /// fit the layout, `a` is not symmetric, or it is not positive definite.
    pub fn new(a: &CscMatrix<f64>, layout: &ChainLayout, slots: usize) -> Result<Self> {
        let b = layout.block;
        let l = layout.leaf_size;
        let nodes = layout.node_count();
        let n = layout.dof_count();
        if !(1..=MAX_BLOCK).contains(&b) || nodes < 2 || l > MAX_BLOCK {
            return Err(Error::Numerical(format!(
                "chain layout with {nodes} nodes of {b} DOFs and leaves of {l}"
            )));
        }
        if a.nrows() != n || a.ncols() != n {
            return Err(Error::Numerical(format!(
                "matrix is {}x{}, the layout has {n} DOFs",
                a.nrows(),
                a.ncols()
            )));
        }
        let mut place = vec![Place::Unset; n];
        for i in 0..nodes {
            for r in 0..b {
                place[layout.node_dofs[i * b + r]] = Place::Node(i, r);
            }
        }
        for s in 0..layout.leaf_count() {
            for r in 0..l {
                place[layout.leaf_dofs[s * l + r]] = Place::Leaf(s, r);
            }
        }
        if let Some(dof) = place.iter().position(|p| *p == Place::Unset) {
            return Err(Error::Numerical(format!(
                "DOF {dof} is in no chain node and no leaf"
            )));
        }
        let mut scale = 0.0f64;
        for (_, _, v) in a.triplet_iter() {
            scale = scale.max(v.abs());
        }
        for (row, col, &value) in a.triplet_iter() {
            if value == 0.0 {
                continue;
            }
            let fits = match (place[row], place[col]) {
                (Place::Node(i, _), Place::Node(j, _)) => i.abs_diff(j) <= 1,
                (Place::Leaf(s, _), Place::Leaf(t, _)) => s == t,
                (Place::Leaf(s, _), Place::Node(i, _)) | (Place::Node(i, _), Place::Leaf(s, _)) => {
                    (layout.leaf_node[s]..layout.leaf_node[s] + layout.leaf_span()).contains(&i)
                }
                _ => false,
            };
            if !fits {
                return Err(Error::Numerical(format!(
                    "entry ({row}, {col}) breaks the chain structure"
                )));
            }
            if (value - csc_get(a, col, row)).abs() > 1e-14 * scale {
                return Err(Error::Numerical(format!(
                    "matrix is not symmetric at ({row}, {col})"
                )));
            }
        }
        let bb = b * b;
        let block = |i: usize, j: usize| -> Vec<f64> {
            let mut m = vec![0.0; bb];
            for r in 0..b {
                for c in 0..b {
                    m[r * b + c] =
                        csc_get(a, layout.node_dofs[i * b + r], layout.node_dofs[j * b + c]);
                }
            }
            m
        };
        let mut diagonal: Vec<Vec<f64>> = (0..nodes).map(|i| block(i, i)).collect();
        let mut upper: Vec<Vec<f64>> = (0..nodes - 1).map(|i| block(i, i + 1)).collect();
        let not_pd = |what: String| {
            Error::Numerical(format!("the matrix is not positive definite ({what})"))
        };
        // Leaves: S^-1, S^-1 C^T, and the condensation D'_i -= C S^-1 C^T.
        let leaf_count = layout.leaf_count();
        // The node DOFs a leaf couples to: `span` nodes of `b` (`sb`).
        let span = layout.leaf_span();
        let sb = span * b;
        let mut leaf_inverse = vec![0.0; leaf_count * l * l];
        let mut leaf_ratio = vec![0.0; leaf_count * l * sb];
        for s in 0..leaf_count {
            let node = layout.leaf_node[s];
            if node + span > nodes {
                return Err(Error::Numerical(format!(
                    "leaf {s} couples to chain nodes beyond the last"
                )));
            }
            let mut block_s = vec![0.0; l * l];
            for r in 0..l {
                for c in 0..l {
                    block_s[r * l + c] =
                        csc_get(a, layout.leaf_dofs[s * l + r], layout.leaf_dofs[s * l + c]);
                }
            }
            let inverse = spd_inverse(&block_s, l).ok_or_else(|| not_pd(format!("leaf {s}")))?;
            // C: sb x l (node DOF r of the span's nodes, leaf DOF c).
            let mut coupling = vec![0.0; sb * l];
            for r in 0..sb {
                for c in 0..l {
                    coupling[r * l + c] = csc_get(
                        a,
                        layout.node_dofs[node * b + r],
                        layout.leaf_dofs[s * l + c],
                    );
                }
            }
            // ratio = S^-1 C^T: l x sb.
            let mut ratio = vec![0.0; l * sb];
            for r in 0..l {
                for c in 0..sb {
                    ratio[r * sb + c] = (0..l)
                        .map(|k| inverse[r * l + k] * coupling[c * l + k])
                        .sum();
                }
            }
            // C S^-1 C^T into the blocks of the span: (node + j, node + j') for j <= j'.
            for r in 0..sb {
                for c in 0..sb {
                    let (j, jc) = (r / b, c / b);
                    if jc < j {
                        continue;
                    }
                    let v: f64 = (0..l)
                        .map(|k| coupling[r * l + k] * ratio[k * sb + c])
                        .sum();
                    let entry = (r % b) * b + c % b;
                    if j == jc {
                        diagonal[node + j][entry] -= v;
                    } else {
                        upper[node][entry] -= v;
                    }
                }
            }
            leaf_inverse[s * l * l..(s + 1) * l * l].copy_from_slice(&inverse);
            leaf_ratio[s * l * sb..(s + 1) * l * sb].copy_from_slice(&ratio);
        }
        for d in diagonal.iter_mut() {
            for r in 0..b {
                for c in r + 1..b {
                    let m = 0.5 * (d[r * b + c] + d[c * b + r]);
                    d[r * b + c] = m;
                    d[c * b + r] = m;
                }
            }
        }
        let mut tmp = vec![0.0; bb];
        let mut tmp2 = vec![0.0; bb];
        // Left: P_k and E_k = P_k^-1 U_k.
        let mut left_pivot: Vec<Vec<f64>> = Vec::with_capacity(nodes);
        let mut left_transfer = vec![0.0; nodes * bb];
        let mut p = diagonal[0].clone();
        for k in 0..nodes {
            if k > 0 {
                // P_k = D'_k - U_{k-1}^T E_{k-1}.
                let ut = transpose(&upper[k - 1], b);
                matmul(&ut, &left_transfer[(k - 1) * bb..k * bb], &mut tmp, b);
                p = diagonal[k].iter().zip(&tmp).map(|(d, t)| d - t).collect();
            }
            let inverse = spd_inverse(&p, b).ok_or_else(|| not_pd(format!("left pivot {k}")))?;
            if k + 1 < nodes {
                matmul(&inverse, &upper[k], &mut tmp2, b);
                left_transfer[k * bb..(k + 1) * bb].copy_from_slice(&tmp2);
            }
            left_pivot.push(p.clone());
        }
        // Right: Q_k and F_k = Q_k^-1 U_{k-1}^T.
        let mut right_transfer = vec![0.0; nodes * bb];
        let mut diagonal_inverse = vec![0.0; nodes * bb];
        let mut q = diagonal[nodes - 1].clone();
        for k in (0..nodes).rev() {
            if k + 1 < nodes {
                // Q_k = D'_k - U_k F_{k+1}.
                matmul(
                    &upper[k],
                    &right_transfer[(k + 1) * bb..(k + 2) * bb],
                    &mut tmp,
                    b,
                );
                q = diagonal[k].iter().zip(&tmp).map(|(d, t)| d - t).collect();
            }
            let inverse = spd_inverse(&q, b).ok_or_else(|| not_pd(format!("right pivot {k}")))?;
            if k > 0 {
                let ut = transpose(&upper[k - 1], b);
                matmul(&inverse, &ut, &mut tmp2, b);
                right_transfer[k * bb..(k + 1) * bb].copy_from_slice(&tmp2);
            }
            // T_k = P_k + Q_k - D'_k.
            let t: Vec<f64> = (0..bb)
                .map(|e| left_pivot[k][e] + q[e] - diagonal[k][e])
                .collect();
            let t_inverse =
                spd_inverse(&t, b).ok_or_else(|| not_pd(format!("diagonal block {k}")))?;
            diagonal_inverse[k * bb..(k + 1) * bb].copy_from_slice(&t_inverse);
        }
        let mut leaf_offsets = vec![0usize; nodes + 1];
        for &node in &layout.leaf_node {
            leaf_offsets[node + 1] += 1;
        }
        for i in 0..nodes {
            leaf_offsets[i + 1] += leaf_offsets[i];
        }
        let mut fill = leaf_offsets.clone();
        let mut leaves = vec![0usize; leaf_count];
        for (s, &node) in layout.leaf_node.iter().enumerate() {
            leaves[fill[node]] = s;
            fill[node] += 1;
        }
        let slots = (0..slots.max(1))
            .map(|_| BlockColumn {
                node: usize::MAX,
                first: 0,
                last: 0,
                used: 0,
                values: vec![0.0; nodes * bb],
            })
            .collect();
        Ok(ChainInverse {
            layout: layout.clone(),
            place,
            left_transfer,
            right_transfer,
            diagonal_inverse,
            leaf_inverse,
            leaf_ratio,
            leaf_offsets,
            leaves,
            slots,
            clock: 0,
            contiguous_nodes: layout.node_dofs.iter().enumerate().all(|(i, &d)| d == i),
        })
    }

    /// The layout.
    pub fn layout(&self) -> &ChainLayout {
        &self.layout
    }

    /// A response buffer sized for this chain (allocates; make one per contact, once).
    pub fn new_response(&self) -> Response {
        Response {
            first: 0,
            last: 0,
            values: vec![0.0; self.layout.node_dofs.len()],
            leaf_load: [(0, 0, 0.0); 4],
            leaf_load_len: 0,
        }
    }

    /// The cache slot holding the block column of `node`, computing it if needed.
    fn block_column(&mut self, node: usize) -> usize {
        self.clock += 1;
        if let Some(k) = self.slots.iter().position(|s| s.node == node) {
            self.slots[k].used = self.clock;
            return k;
        }
        let k = (0..self.slots.len())
            .min_by_key(|&k| self.slots[k].used)
            .unwrap_or(0);
        let b = self.layout.block;
        let bb = b * b;
        let nodes = self.layout.node_count();
        let slot = &mut self.slots[k];
        slot.node = node;
        slot.used = self.clock;
        let values = &mut slot.values;
        values[node * bb..(node + 1) * bb]
            .copy_from_slice(&self.diagonal_inverse[node * bb..(node + 1) * bb]);
        let mut peak = [0.0f64; MAX_BLOCK * MAX_BLOCK];
        for e in 0..bb {
            peak[e] = values[node * bb + e].abs();
        }
        let start_peak = peak;
        // Left: X_k = -E_k X_{k+1}.
        let mut below = 0;
        let mut first = node;
        while first > 0 && below < 2 {
            let k = first - 1;
            let (head, tail) = values.split_at_mut((k + 1) * bb);
            let next = &tail[..bb];
            let out = &mut head[k * bb..];
            let e = &self.left_transfer[k * bb..(k + 1) * bb];
            let mut small = true;
            for r in 0..b {
                for c in 0..b {
                    let mut s = 0.0;
                    for m in 0..b {
                        s -= e[r * b + m] * next[m * b + c];
                    }
                    out[r * b + c] = s;
                    let idx = r * b + c;
                    peak[idx] = peak[idx].max(s.abs());
                    if s.abs() > TRUNCATION * peak[idx] {
                        small = false;
                    }
                }
            }
            below = if small { below + 1 } else { 0 };
            first = k;
        }
        // Right: X_k = -F_k X_{k-1}.
        let mut peak = start_peak;
        let mut below = 0;
        let mut last = node;
        while last + 1 < nodes && below < 2 {
            let k = last + 1;
            let (head, tail) = values.split_at_mut(k * bb);
            let previous = &head[(k - 1) * bb..];
            let out = &mut tail[..bb];
            let f = &self.right_transfer[k * bb..(k + 1) * bb];
            let mut small = true;
            for r in 0..b {
                for c in 0..b {
                    let mut s = 0.0;
                    for m in 0..b {
                        s -= f[r * b + m] * previous[m * b + c];
                    }
                    out[r * b + c] = s;
                    let idx = r * b + c;
                    peak[idx] = peak[idx].max(s.abs());
                    if s.abs() > TRUNCATION * peak[idx] {
                        small = false;
                    }
                }
            }
            below = if small { below + 1 } else { 0 };
            last = k;
        }
        slot.first = first;
        slot.last = last;
        k
    }

    /// The response `x = A^-1 N` of the coupling `coupling` into `out` (allocation-free).
    pub fn response(&mut self, coupling: &Coupling, out: &mut Response) {
        let b = self.layout.block;
        let l = self.layout.leaf_size;
        let sb = self.layout.leaf_span() * b;
        // Condensed node loads: (node, b values), at most 4 distinct nodes.
        let mut loads = [(usize::MAX, [0.0f64; MAX_BLOCK]); 4];
        let mut count = 0;
        out.leaf_load_len = 0;
        let mut add =
            |node: usize, r: usize, w: f64, loads: &mut [(usize, [f64; MAX_BLOCK]); 4]| {
                let k = match loads[..count].iter().position(|e| e.0 == node) {
                    Some(k) => k,
                    None => {
                        loads[count] = (node, [0.0; MAX_BLOCK]);
                        count += 1;
                        count - 1
                    }
                };
                loads[k].1[r] += w;
            };
        for e in 0..coupling.len {
            let w = coupling.weights[e];
            match self.place[coupling.dofs[e]] {
                Place::Node(i, r) => add(i, r, w, &mut loads),
                Place::Leaf(s, r) => {
                    let node = self.layout.leaf_node[s];
                    // n_node -= C S^-1 e_r w = (S^-1 C^T)^T e_r w.
                    for c in 0..sb {
                        add(
                            node + c / b,
                            c % b,
                            -self.leaf_ratio[(s * l + r) * sb + c] * w,
                            &mut loads,
                        );
                    }
                    out.leaf_load[out.leaf_load_len] = (s, r, w);
                    out.leaf_load_len += 1;
                }
                Place::Unset => unreachable!("checked at construction"),
            }
        }
        let mut slot_of = [0usize; 4];
        let (mut first, mut last) = (usize::MAX, 0usize);
        for k in 0..count {
            let slot = self.block_column(loads[k].0);
            slot_of[k] = slot;
            first = first.min(self.slots[slot].first);
            last = last.max(self.slots[slot].last);
        }
        if count == 0 {
            out.first = 1;
            out.last = 0;
            return;
        }
        // Keep the slots of this response from being evicted by each other: they were all
        // computed above before any is read (slots >= distinct nodes is the caller's duty).
        out.first = first;
        out.last = last;
        out.values[first * b..(last + 1) * b].fill(0.0);
        let bb = b * b;
        for k in 0..count {
            let column = &self.slots[slot_of[k]];
            debug_assert_eq!(column.node, loads[k].0);
            let load = &loads[k].1;
            if b == 2 {
                // One rail (the common case): the same sums, unrolled over whole blocks.
                let (x, y) = (
                    &column.values[column.first * 4..(column.last + 1) * 4],
                    &mut out.values[column.first * 2..(column.last + 1) * 2],
                );
                for (x, y) in x.chunks_exact(4).zip(y.chunks_exact_mut(2)) {
                    y[0] += x[0] * load[0] + x[1] * load[1];
                    y[1] += x[2] * load[0] + x[3] * load[1];
                }
                continue;
            }
            for node in column.first..=column.last {
                let x = &column.values[node * bb..(node + 1) * bb];
                let y = &mut out.values[node * b..(node + 1) * b];
                for r in 0..b {
                    let mut s = 0.0;
                    for c in 0..b {
                        s += x[r * b + c] * load[c];
                    }
                    y[r] += s;
                }
            }
        }
    }

    /// The response's value at local DOF `r` of leaf `leaf`:
    /// `S^-1 (f_leaf - C^T x_node)`, i.e. `(S^-1 f)_r - (S^-1 C^T x_node)_r`.
    fn leaf_value(&self, response: &Response, leaf: usize, r: usize) -> f64 {
        let b = self.layout.block;
        let l = self.layout.leaf_size;
        let sb = self.layout.leaf_span() * b;
        let node = self.layout.leaf_node[leaf];
        let mut v = 0.0;
        for e in 0..response.leaf_load_len {
            let (s, c, w) = response.leaf_load[e];
            if s == leaf {
                v += self.leaf_inverse[(leaf * l + r) * l + c] * w;
            }
        }
        for c in 0..sb {
            let i = node + c / b;
            if i >= response.first && i <= response.last {
                v -= self.leaf_ratio[(leaf * l + r) * sb + c] * response.values[i * b + c % b];
            }
        }
        v
    }

    /// `N^T x` for the coupling `coupling` and the response `response` (an entry of the
    /// condensed flexibility when `response` is another coupling's).
    pub fn value(&self, response: &Response, coupling: &Coupling) -> f64 {
        let b = self.layout.block;
        let mut v = 0.0;
        for e in 0..coupling.len {
            let w = coupling.weights[e];
            v += w * match self.place[coupling.dofs[e]] {
                Place::Node(i, r) => {
                    if i >= response.first && i <= response.last {
                        response.values[i * b + r]
                    } else {
                        0.0
                    }
                }
                Place::Leaf(s, r) => self.leaf_value(response, s, r),
                Place::Unset => unreachable!("checked at construction"),
            };
        }
        v
    }

    /// `u += factor x` for the response `response` (nodes in its window and their leaves).
    pub fn add_response(&self, response: &Response, factor: f64, u: &mut [f64]) {
        if response.first > response.last {
            return;
        }
        let b = self.layout.block;
        let l = self.layout.leaf_size;
        let window = response.first * b..(response.last + 1) * b;
        if self.contiguous_nodes {
            for (ui, x) in u[window.clone()].iter_mut().zip(&response.values[window]) {
                *ui += factor * x;
            }
        } else {
            for i in window {
                u[self.layout.node_dofs[i]] += factor * response.values[i];
            }
        }
        // The leaves of the window's nodes, node by node (one slice of `leaves`).
        // (A leaf on an element also takes a value from its second node: from the node before
        // the window.)
        let from = response.first.saturating_sub(self.layout.leaf_span() - 1);
        let window_leaves = self.leaf_offsets[from]..self.leaf_offsets[response.last + 1];
        for &leaf in &self.leaves[window_leaves] {
            for r in 0..l {
                u[self.layout.leaf_dofs[leaf * l + r]] +=
                    factor * self.leaf_value(response, leaf, r);
            }
        }
    }
}
