//! The track's chain structure: a symmetric matrix stored by 2x2 rail-node blocks plus the
//! sleeper entries ([`ChainMatrix`]), the fused right-hand-side product ([`ChainPairProduct`])
//! and the exact twisted block `L D L^T` solver ([`ChainSolver`]).

use nalgebra_sparse::CscMatrix;

#[cfg(target_arch = "x86_64")]
use super::kernels::Fused;
use super::kernels::{has_fma, mul_add, mul_transposed_add, MultiplyAdd, Plain};
use crate::error::{Error, Result};
use crate::mesh::Mesh;

/// A symmetric matrix with the track's chain structure, stored by 2x2 rail-node blocks
/// (row-major `[a00, a01, a10, a11]`) plus the sleeper entries.
#[derive(Debug, Clone)]
pub struct ChainMatrix {
    /// Diagonal node blocks, one per rail node.
    pub diagonal: Vec<[f64; 4]>,
    /// Blocks `(i, i + 1)` coupling node `i` to node `i + 1`.
    pub upper: Vec<[f64; 4]>,
    /// Rail node above each sleeper.
    pub sleeper_node: Vec<usize>,
    /// Diagonal entry of each sleeper DOF.
    pub sleeper_diagonal: Vec<f64>,
    /// Entry coupling each sleeper to the rail deflection above it (with rail seats of a
    /// width: the deflection of its seat's left node, `2 sleeper_node`).
    pub sleeper_coupling: Vec<f64>,
    /// Rail seats of a width ([`Mesh::has_seats`]): each sleeper's entries coupling it to the
    /// other three DOFs of its seat element, `[theta_i, w_{i+1}, theta_{i+1}]` with
    /// `i = sleeper_node[s]` (the element's deflection `w_i` is in `sleeper_coupling`).
    /// Empty for point supports: every loop over it is then skipped and the matrix is that of
    /// the point supports, bit for bit.
    pub seat_coupling: Vec<[f64; 3]>,
}

fn csc_get(a: &CscMatrix<f64>, row: usize, col: usize) -> f64 {
    let (offsets, indices, values) = a.csc_data();
    let range = offsets[col]..offsets[col + 1];
    match indices[range.clone()].binary_search(&row) {
        Ok(k) => values[range.start + k],
        Err(_) => 0.0,
    }
}

impl ChainMatrix {
    /// Extracts the blocks of `a` (DOFs numbered as in [`Mesh`]), checking that every stored
    /// entry fits the chain structure and that `a` is exactly symmetric.
    pub fn from_csc(a: &CscMatrix<f64>, mesh: &Mesh) -> Result<Self> {
        let nodes = mesh.node_count();
        let rail_dofs = 2 * nodes;
        if a.nrows() != mesh.dof_count() || a.ncols() != mesh.dof_count() {
            return Err(Error::Numerical(format!(
                "matrix is {}x{}, the mesh has {} DOFs",
                a.nrows(),
                a.ncols(),
                mesh.dof_count()
            )));
        }
        let sleeper_of_dof = |dof: usize| dof.checked_sub(rail_dofs);
        // The rail DOFs a sleeper couples to: the deflection above it, or its seat element's.
        let seat_dofs = |s: usize| {
            let r = mesh.deflection_dof(mesh.sleeper_node(s));
            r..r + if mesh.has_seats() { 4 } else { 1 }
        };
        for (row, col, &value) in a.triplet_iter() {
            let fits = match (sleeper_of_dof(row), sleeper_of_dof(col)) {
                (None, None) => (row / 2).abs_diff(col / 2) <= 1,
                (Some(s), Some(t)) => s == t,
                (Some(s), None) => seat_dofs(s).contains(&col),
                (None, Some(s)) => seat_dofs(s).contains(&row),
            };
            if !fits && value != 0.0 {
                return Err(Error::Numerical(format!(
                    "entry ({row}, {col}) breaks the chain structure of the track"
                )));
            }
            if value != csc_get(a, col, row) {
                return Err(Error::Numerical(format!(
                    "matrix is not exactly symmetric at ({row}, {col})"
                )));
            }
        }
        let block = |i: usize, j: usize| {
            [
                csc_get(a, 2 * i, 2 * j),
                csc_get(a, 2 * i, 2 * j + 1),
                csc_get(a, 2 * i + 1, 2 * j),
                csc_get(a, 2 * i + 1, 2 * j + 1),
            ]
        };
        let sleeper_node: Vec<usize> = (0..mesh.sleepers).map(|s| mesh.sleeper_node(s)).collect();
        Ok(ChainMatrix {
            diagonal: (0..nodes).map(|i| block(i, i)).collect(),
            upper: (0..nodes - 1).map(|i| block(i, i + 1)).collect(),
            sleeper_diagonal: (0..mesh.sleepers)
                .map(|s| csc_get(a, mesh.sleeper_dof(s), mesh.sleeper_dof(s)))
                .collect(),
            sleeper_coupling: (0..mesh.sleepers)
                .map(|s| csc_get(a, 2 * sleeper_node[s], mesh.sleeper_dof(s)))
                .collect(),
            seat_coupling: match mesh.has_seats() {
                false => Vec::new(),
                true => (0..mesh.sleepers)
                    .map(|s| {
                        std::array::from_fn(|k| {
                            csc_get(a, 2 * sleeper_node[s] + 1 + k, mesh.sleeper_dof(s))
                        })
                    })
                    .collect(),
            },
            sleeper_node,
        })
    }
}

impl ChainMatrix {
    /// Number of DOFs: two per rail node plus one per sleeper.
    pub fn dof_count(&self) -> usize {
        2 * self.diagonal.len() + self.sleeper_node.len()
    }

    /// `a + b_factor b + c_factor c`, entry by entry (in that order), for three chain
    /// matrices of the same track: e.g. the effective stiffness `K + a1 C + a0 M`.
    pub fn combination(a: &Self, b_factor: f64, b: &Self, c_factor: f64, c: &Self) -> Self {
        let blocks = |x: &[[f64; 4]], y: &[[f64; 4]], z: &[[f64; 4]]| -> Vec<[f64; 4]> {
            x.iter()
                .zip(y)
                .zip(z)
                .map(|((x, y), z)| {
                    std::array::from_fn(|k| x[k] + b_factor * y[k] + c_factor * z[k])
                })
                .collect()
        };
        let entries = |x: &[f64], y: &[f64], z: &[f64]| -> Vec<f64> {
            x.iter()
                .zip(y)
                .zip(z)
                .map(|((x, y), z)| x + b_factor * y + c_factor * z)
                .collect()
        };
        ChainMatrix {
            diagonal: blocks(&a.diagonal, &b.diagonal, &c.diagonal),
            upper: blocks(&a.upper, &b.upper, &c.upper),
            sleeper_node: a.sleeper_node.clone(),
            sleeper_diagonal: entries(
                &a.sleeper_diagonal,
                &b.sleeper_diagonal,
                &c.sleeper_diagonal,
            ),
            sleeper_coupling: entries(
                &a.sleeper_coupling,
                &b.sleeper_coupling,
                &c.sleeper_coupling,
            ),
            seat_coupling: a
                .seat_coupling
                .iter()
                .zip(&b.seat_coupling)
                .zip(&c.seat_coupling)
                .map(|((x, y), z)| {
                    std::array::from_fn(|k| x[k] + b_factor * y[k] + c_factor * z[k])
                })
                .collect(),
        }
    }

    /// True when the sleepers couple to seat elements (rail seats of a width).
    pub fn has_seats(&self) -> bool {
        !self.seat_coupling.is_empty()
    }

    /// `y += A x` (DOFs numbered as in [`Mesh`]: rail node `i` at `2 i`, `2 i + 1`, sleeper
    /// `s` at `2 N + s`). Not a hot loop (set-up and initial states).
    pub fn mul_add(&self, x: &[f64], y: &mut [f64]) {
        let nodes = self.diagonal.len();
        for i in 0..nodes {
            let (x0, x1) = (x[2 * i], x[2 * i + 1]);
            let (mut y0, mut y1) = mul_add::<Plain>(&self.diagonal[i], x0, x1, 0.0, 0.0);
            if i + 1 < nodes {
                (y0, y1) = mul_add::<Plain>(&self.upper[i], x[2 * i + 2], x[2 * i + 3], y0, y1);
            }
            if i > 0 {
                (y0, y1) = mul_transposed_add::<Plain>(
                    &self.upper[i - 1],
                    x[2 * i - 2],
                    x[2 * i - 1],
                    y0,
                    y1,
                );
            }
            y[2 * i] += y0;
            y[2 * i + 1] += y1;
        }
        let rail = 2 * nodes;
        for (s, &node) in self.sleeper_node.iter().enumerate() {
            let c = self.sleeper_coupling[s];
            y[rail + s] += self.sleeper_diagonal[s] * x[rail + s] + c * x[2 * node];
            y[2 * node] += c * x[rail + s];
        }
        for (s, e) in self.seat_coupling.iter().enumerate() {
            let r = 2 * self.sleeper_node[s] + 1;
            for k in 0..3 {
                y[rail + s] += e[k] * x[r + k];
                y[r + k] += e[k] * x[rail + s];
            }
        }
    }

    /// The same matrix in compressed sparse columns, both triangles, every entry of the
    /// node blocks and the sleeper entries stored (built directly, without triplets).
    pub fn to_csc(&self) -> CscMatrix<f64> {
        if self.has_seats() {
            return self.seats_to_csc();
        }
        let nodes = self.diagonal.len();
        let rail = 2 * nodes;
        let n = self.dof_count();
        let mut sleepers_of_node: Vec<Vec<usize>> = vec![Vec::new(); nodes];
        for (s, &node) in self.sleeper_node.iter().enumerate() {
            sleepers_of_node[node].push(s);
        }
        let nnz = 12 * nodes + 3 * self.sleeper_node.len();
        let mut offsets = Vec::with_capacity(n + 1);
        let mut indices = Vec::with_capacity(nnz);
        let mut values = Vec::with_capacity(nnz);
        offsets.push(0);
        for (i, sleepers) in sleepers_of_node.iter().enumerate() {
            for local in 0..2 {
                // Column 2 i + local: rows of nodes i - 1, i, i + 1, then the sleepers.
                if i > 0 {
                    let b = &self.upper[i - 1]; // block (i - 1, i): column `local` of it
                    indices.extend([2 * i - 2, 2 * i - 1]);
                    values.extend([b[local], b[2 + local]]);
                }
                let d = &self.diagonal[i];
                indices.extend([2 * i, 2 * i + 1]);
                values.extend([d[local], d[2 + local]]);
                if i + 1 < nodes {
                    let b = &self.upper[i]; // block (i + 1, i) = (i, i + 1)^T
                    indices.extend([2 * i + 2, 2 * i + 3]);
                    values.extend([b[2 * local], b[2 * local + 1]]);
                }
                if local == 0 {
                    for &s in sleepers {
                        indices.push(rail + s);
                        values.push(self.sleeper_coupling[s]);
                    }
                }
                offsets.push(indices.len());
            }
        }
        for (s, &node) in self.sleeper_node.iter().enumerate() {
            indices.extend([2 * node, rail + s]);
            values.extend([self.sleeper_coupling[s], self.sleeper_diagonal[s]]);
            offsets.push(indices.len());
        }
        CscMatrix::try_from_csc_data(n, n, offsets, indices, values)
            .expect("the chain pattern is a valid CSC pattern")
    }

    /// [`ChainMatrix::to_csc`] with rail seats of a width: every entry of the node blocks and
    /// of each sleeper's coupling to its seat element stored.
    fn seats_to_csc(&self) -> CscMatrix<f64> {
        let nodes = self.diagonal.len();
        let rail = 2 * nodes;
        let n = self.dof_count();
        let mut coo = nalgebra_sparse::CooMatrix::new(n, n);
        let mut both = |i: usize, j: usize, v: f64| {
            coo.push(i, j, v);
            if i != j {
                coo.push(j, i, v);
            }
        };
        for i in 0..nodes {
            let d = &self.diagonal[i];
            both(2 * i, 2 * i, d[0]);
            both(2 * i, 2 * i + 1, d[1]);
            both(2 * i + 1, 2 * i + 1, d[3]);
            if let Some(u) = self.upper.get(i) {
                for (k, &v) in u.iter().enumerate() {
                    both(2 * i + k / 2, 2 * i + 2 + k % 2, v);
                }
            }
        }
        for (s, &node) in self.sleeper_node.iter().enumerate() {
            both(rail + s, rail + s, self.sleeper_diagonal[s]);
            both(2 * node, rail + s, self.sleeper_coupling[s]);
            for (k, &v) in self.seat_coupling[s].iter().enumerate() {
                both(2 * node + 1 + k, rail + s, v);
            }
        }
        CscMatrix::from(&coo)
    }
}

/// Assembles a matrix of the track's chain structure entry by entry (as a COO matrix would,
/// duplicates summed in the order pushed) straight into the node blocks of a
/// [`ChainMatrix`], without storing triplets: 64 bytes per rail node while assembling. Both
/// triangles are pushed and kept apart; [`ChainAssembly::finish`] averages each entry with
/// its mirror (as [`crate::linalg::symmetrized`] does), so the result is exactly
/// symmetric. An entry outside the chain structure is an error at `finish`.
#[derive(Debug, Clone)]
pub struct ChainAssembly {
    diagonal: Vec<[f64; 4]>,
    /// Blocks `(i, i + 1)` as pushed.
    upper: Vec<[f64; 4]>,
    /// Blocks `(i + 1, i)` as pushed (row-major, rows of node `i + 1`).
    lower: Vec<[f64; 4]>,
    sleeper_node: Vec<usize>,
    sleeper_diagonal: Vec<f64>,
    /// Entries (rail deflection row, sleeper column).
    rail_sleeper: Vec<f64>,
    /// Entries (sleeper row, rail deflection column).
    sleeper_rail: Vec<f64>,
    /// Rail seats of a width: entries (seat element's `[theta_i, w_i+1, theta_i+1]` row,
    /// sleeper column); empty for point supports.
    rail_seat: Vec<[f64; 3]>,
    /// Entries (sleeper row, seat element's `[theta_i, w_i+1, theta_i+1]` column).
    seat_rail: Vec<[f64; 3]>,
    /// The first entry pushed outside the chain structure.
    outside: Option<(usize, usize)>,
}

impl ChainAssembly {
    /// An empty (zero) matrix on the DOFs of `mesh`.
    pub fn new(mesh: &Mesh) -> Self {
        let nodes = mesh.node_count();
        let sleepers = mesh.sleepers;
        ChainAssembly {
            diagonal: vec![[0.0; 4]; nodes],
            upper: vec![[0.0; 4]; nodes.saturating_sub(1)],
            lower: vec![[0.0; 4]; nodes.saturating_sub(1)],
            sleeper_node: (0..sleepers).map(|s| mesh.sleeper_node(s)).collect(),
            sleeper_diagonal: vec![0.0; sleepers],
            rail_sleeper: vec![0.0; sleepers],
            sleeper_rail: vec![0.0; sleepers],
            rail_seat: vec![[0.0; 3]; if mesh.has_seats() { sleepers } else { 0 }],
            seat_rail: vec![[0.0; 3]; if mesh.has_seats() { sleepers } else { 0 }],
            outside: None,
        }
    }

    /// Adds `value` to entry `(row, col)`.
    pub fn push(&mut self, row: usize, col: usize, value: f64) {
        let rail = 2 * self.diagonal.len();
        let slot = match (row.checked_sub(rail), col.checked_sub(rail)) {
            (None, None) => {
                let (i, j) = (row / 2, col / 2);
                let k = 2 * (row % 2) + col % 2;
                if i == j {
                    Some(&mut self.diagonal[i][k])
                } else if j == i + 1 {
                    Some(&mut self.upper[i][k])
                } else if i == j + 1 {
                    Some(&mut self.lower[j][k])
                } else {
                    None
                }
            }
            (Some(s), Some(t)) if s == t && s < self.sleeper_node.len() => {
                Some(&mut self.sleeper_diagonal[s])
            }
            (Some(s), None) if s < self.sleeper_node.len() && col == 2 * self.sleeper_node[s] => {
                Some(&mut self.sleeper_rail[s])
            }
            (None, Some(s)) if s < self.sleeper_node.len() && row == 2 * self.sleeper_node[s] => {
                Some(&mut self.rail_sleeper[s])
            }
            (Some(s), None)
                if s < self.seat_rail.len()
                    && (1..4).contains(&col.wrapping_sub(2 * self.sleeper_node[s])) =>
            {
                Some(&mut self.seat_rail[s][col - 2 * self.sleeper_node[s] - 1])
            }
            (None, Some(s))
                if s < self.rail_seat.len()
                    && (1..4).contains(&row.wrapping_sub(2 * self.sleeper_node[s])) =>
            {
                Some(&mut self.rail_seat[s][row - 2 * self.sleeper_node[s] - 1])
            }
            _ => None,
        };
        match slot {
            Some(entry) => *entry += value,
            None => {
                if value != 0.0 && self.outside.is_none() {
                    self.outside = Some((row, col));
                }
            }
        }
    }

    /// The assembled, exactly symmetric chain matrix: each entry the mean of itself and its
    /// mirror. Fails if an entry was pushed outside the chain structure.
    pub fn finish(self) -> Result<ChainMatrix> {
        if let Some((row, col)) = self.outside {
            return Err(Error::Numerical(format!(
                "entry ({row}, {col}) breaks the chain structure of the track"
            )));
        }
        let mean = |a: f64, b: f64| 0.5 * (a + b);
        let diagonal = self
            .diagonal
            .into_iter()
            .map(|d| {
                let off = mean(d[1], d[2]);
                [d[0], off, off, d[3]]
            })
            .collect();
        let upper = self
            .upper
            .iter()
            .zip(&self.lower)
            .map(|(u, l)| {
                [
                    mean(u[0], l[0]),
                    mean(u[1], l[2]),
                    mean(u[2], l[1]),
                    mean(u[3], l[3]),
                ]
            })
            .collect();
        let sleeper_coupling = self
            .rail_sleeper
            .iter()
            .zip(&self.sleeper_rail)
            .map(|(a, b)| mean(*a, *b))
            .collect();
        let seat_coupling = self
            .rail_seat
            .iter()
            .zip(&self.seat_rail)
            .map(|(a, b)| std::array::from_fn(|k| mean(a[k], b[k])))
            .collect();
        Ok(ChainMatrix {
            diagonal,
            upper,
            sleeper_node: self.sleeper_node,
            sleeper_diagonal: self.sleeper_diagonal,
            sleeper_coupling,
            seat_coupling,
        })
    }
}

/// Fused product `y = M p + C q` for two chain matrices, one pass over the rail nodes.
///
/// The blocks of a node, `[M_ii, C_ii, M_i,i+1, C_i,i+1]`, are stored once per distinct set
/// and indexed per node: the interior of the track repeats one set (only the ends and the
/// absorbing zones differ), so the product reads 4 bytes per node instead of 128 and its
/// working set stays in cache on long tracks.
#[derive(Debug, Clone)]
pub struct ChainPairProduct {
    /// Distinct block sets `[M_ii, C_ii, M_i,i+1, C_i,i+1]`.
    table: Vec<[[f64; 4]; 4]>,
    /// Index into `table` per rail node.
    index: Vec<u32>,
    sleeper_node: Vec<usize>,
    /// Per sleeper `[M_ss, C_ss, M_rs, C_rs]`.
    sleeper: Vec<[f64; 4]>,
    /// Rail seats of a width: per sleeper its mass and damping couplings to the other three
    /// DOFs of its seat element ([`ChainMatrix::seat_coupling`]); empty for point supports.
    seat: Vec<[[f64; 3]; 2]>,
    /// The run of interior nodes whose blocks are one constant set (AVX2 kernel).
    interior: Option<Interior>,
    fma: bool,
}

/// Rail nodes `start..end` whose coupling blocks `(i - 1, i)` and `(i, i + 1)` are those of one
/// set (the periodic interior of the track; only the sleeper nodes' diagonals differ, by the
/// pad damping): their product is computed four nodes at a time with constant coefficients,
/// the diagonal differences added after.
#[derive(Debug, Clone)]
struct Interior {
    start: usize,
    end: usize,
    /// The constant set `[M_ii, C_ii, M_i,i+1, C_i,i+1]`.
    blocks: [[f64; 4]; 4],
    /// Nodes of the run whose diagonal blocks differ: `(node, [M_ii - M, C_ii - C])`.
    corrections: Vec<(usize, [[f64; 4]; 2])>,
}

impl Interior {
    /// The longest run of nodes `1..nodes - 1` whose neighbouring coupling blocks are those of
    /// the most frequent set; `None` when shorter than 16 nodes.
    fn find(table: &[[[f64; 4]; 4]], index: &[u32]) -> Option<Self> {
        let nodes = index.len();
        let mut count = vec![0usize; table.len()];
        for &set in index {
            count[set as usize] += 1;
        }
        let base = (0..table.len()).max_by_key(|&k| count[k])?;
        let blocks = table[base];
        let coupling_is_base = |i: usize| {
            table[index[i] as usize][2] == blocks[2] && table[index[i] as usize][3] == blocks[3]
        };
        let (mut best, mut run_start) = ((0, 0), None);
        for i in 1..nodes.saturating_sub(1) {
            if coupling_is_base(i - 1) && coupling_is_base(i) {
                let start = *run_start.get_or_insert(i);
                if i + 1 - start > best.1 - best.0 {
                    best = (start, i + 1);
                }
            } else {
                run_start = None;
            }
        }
        let (start, end) = best;
        // Whole groups of four nodes: the rest of the run is done node by node.
        let end = start + (end - start) / 4 * 4;
        if end - start < 16 {
            return None;
        }
        let corrections = (start..end)
            .filter_map(|i| {
                let b = &table[index[i] as usize];
                (b[0] != blocks[0] || b[1] != blocks[1]).then(|| {
                    let d = |x: &[f64; 4], y: &[f64; 4]| std::array::from_fn(|k| x[k] - y[k]);
                    (i, [d(&b[0], &blocks[0]), d(&b[1], &blocks[1])])
                })
            })
            .collect();
        Some(Interior {
            start,
            end,
            blocks,
            corrections,
        })
    }
}

impl ChainPairProduct {
    /// The periodic interior that the product runs four nodes at a time with constant blocks:
    /// its chain nodes `start..end` and the number of nodes in it whose diagonal blocks are
    /// corrected (e.g. the sleeper nodes' pad damping); `None` when the track has no such run.
    pub fn interior_run(&self) -> Option<(std::ops::Range<usize>, usize)> {
        self.interior
            .as_ref()
            .map(|run| (run.start..run.end, run.corrections.len()))
    }

    /// Builds the fused product of `mass` and `damping`.
    pub fn new(mass: &ChainMatrix, damping: &ChainMatrix) -> Self {
        let nodes = mass.diagonal.len();
        let zero = [0.0; 4];
        let mut table: Vec<[[f64; 4]; 4]> = Vec::new();
        let mut lookup: std::collections::HashMap<[u64; 16], u32> = Default::default();
        let index: Vec<u32> = (0..nodes)
            .map(|i| {
                let blocks = [
                    mass.diagonal[i],
                    damping.diagonal[i],
                    *mass.upper.get(i).unwrap_or(&zero),
                    *damping.upper.get(i).unwrap_or(&zero),
                ];
                let mut key = [0u64; 16];
                for (k, v) in blocks.iter().flatten().enumerate() {
                    key[k] = v.to_bits();
                }
                *lookup.entry(key).or_insert_with(|| {
                    table.push(blocks);
                    (table.len() - 1) as u32
                })
            })
            .collect();
        let sleeper = (0..mass.sleeper_node.len())
            .map(|s| {
                [
                    mass.sleeper_diagonal[s],
                    damping.sleeper_diagonal[s],
                    mass.sleeper_coupling[s],
                    damping.sleeper_coupling[s],
                ]
            })
            .collect();
        let interior = Interior::find(&table, &index);
        let seat = mass
            .seat_coupling
            .iter()
            .zip(&damping.seat_coupling)
            .map(|(m, c)| [*m, *c])
            .collect();
        ChainPairProduct {
            table,
            index,
            sleeper_node: mass.sleeper_node.clone(),
            sleeper,
            seat,
            interior,
            fma: has_fma(),
        }
    }

    /// Chooses the kernels: `true` for the AVX2 + FMA ones (taken only where the CPU has
    /// them, the default there), `false` for the portable scalar ones. Both are exact; they
    /// differ in round-off only.
    pub fn set_fma(&mut self, fma: bool) {
        self.fma = fma && has_fma();
    }

    /// `y = M p + C q` (overwrites `y`).
    pub fn apply(&self, p: &[f64], q: &[f64], y: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if self.fma {
            // SAFETY: the CPU has AVX2 and FMA (checked at construction).
            unsafe { self.apply_fma(p, q, y) };
            return;
        }
        self.apply_generic::<Plain>(p, q, y);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn apply_fma(&self, p: &[f64], q: &[f64], y: &mut [f64]) {
        let Some(interior) = &self.interior else {
            self.apply_generic::<Fused>(p, q, y);
            return;
        };
        let nodes = self.index.len();
        let rail = 2 * nodes;
        assert!(p.len() >= rail && q.len() >= rail && y.len() >= rail);
        let (start, end) = (interior.start, interior.end);
        let groups = (end - start) / 4;
        // SAFETY: AVX2 and FMA are present (checked at construction); the run lies in
        // 1..nodes - 1, so every load (nodes start - 1 ..= start + 4 groups) is in bounds.
        unsafe { interior_product(&interior.blocks, p, q, y, start, groups) };
        let vector_end = start + 4 * groups;
        for i in (0..start).chain(vector_end..nodes) {
            self.node_product::<Fused>(i, p, q, y);
        }
        for (i, [dm, dc]) in &interior.corrections {
            let i = *i;
            let (a0, a1) = mul_add::<Fused>(dm, p[2 * i], p[2 * i + 1], y[2 * i], y[2 * i + 1]);
            let (b0, b1) = mul_add::<Fused>(dc, q[2 * i], q[2 * i + 1], a0, a1);
            y[2 * i] = b0;
            y[2 * i + 1] = b1;
        }
        self.sleeper_product::<Fused>(p, q, y);
    }

    /// `y_i = M_ii p_i + C_ii q_i + M_i,i+1 p_i+1 + ... ` for one rail node `i`, from its
    /// blocks in the table.
    #[inline(always)]
    fn node_product<A: MultiplyAdd>(&self, i: usize, p: &[f64], q: &[f64], y: &mut [f64]) {
        let nodes = self.index.len();
        let b = &self.table[self.index[i] as usize];
        let (y0, y1) = mul_add::<A>(&b[0], p[2 * i], p[2 * i + 1], 0.0, 0.0);
        let (mut y0, mut y1) = mul_add::<A>(&b[1], q[2 * i], q[2 * i + 1], y0, y1);
        if i + 1 < nodes {
            (y0, y1) = mul_add::<A>(&b[2], p[2 * i + 2], p[2 * i + 3], y0, y1);
            (y0, y1) = mul_add::<A>(&b[3], q[2 * i + 2], q[2 * i + 3], y0, y1);
        }
        if i > 0 {
            let l = &self.table[self.index[i - 1] as usize];
            (y0, y1) = mul_transposed_add::<A>(&l[2], p[2 * i - 2], p[2 * i - 1], y0, y1);
            (y0, y1) = mul_transposed_add::<A>(&l[3], q[2 * i - 2], q[2 * i - 1], y0, y1);
        }
        y[2 * i] = y0;
        y[2 * i + 1] = y1;
    }

    /// Adds the sleepers' rows and columns.
    #[inline(always)]
    fn sleeper_product<A: MultiplyAdd>(&self, p: &[f64], q: &[f64], y: &mut [f64]) {
        let rail = 2 * self.index.len();
        let (p_rail, p_sleeper) = p.split_at(rail);
        let (q_rail, q_sleeper) = q.split_at(rail);
        let (y_rail, y_sleeper) = y.split_at_mut(rail);
        for (s, &node) in self.sleeper_node.iter().enumerate() {
            let [m_ss, c_ss, m_rs, c_rs] = self.sleeper[s];
            let r = 2 * node;
            y_sleeper[s] = A::madd(
                c_rs,
                q_rail[r],
                A::madd(
                    m_rs,
                    p_rail[r],
                    A::madd(c_ss, q_sleeper[s], m_ss * p_sleeper[s]),
                ),
            );
            y_rail[r] = A::madd(c_rs, q_sleeper[s], A::madd(m_rs, p_sleeper[s], y_rail[r]));
        }
        // Rail seats of a width: the rest of each sleeper's seat element.
        for (s, [m, c]) in self.seat.iter().enumerate() {
            let r = 2 * self.sleeper_node[s] + 1;
            let mut ys = y_sleeper[s];
            for k in 0..3 {
                ys = A::madd(c[k], q_rail[r + k], A::madd(m[k], p_rail[r + k], ys));
                y_rail[r + k] = A::madd(
                    c[k],
                    q_sleeper[s],
                    A::madd(m[k], p_sleeper[s], y_rail[r + k]),
                );
            }
            y_sleeper[s] = ys;
        }
    }

    #[inline(always)]
    fn apply_generic<A: MultiplyAdd>(&self, p: &[f64], q: &[f64], y: &mut [f64]) {
        let nodes = self.index.len();
        let rail = 2 * nodes;
        let p_rail = &p[..rail];
        let q_rail = &q[..rail];
        let y_rail = &mut y[..rail];
        let p_nodes = p_rail.chunks_exact(2);
        let q_nodes = q_rail.chunks_exact(2);
        // Contribution of the block (i-1, i) transposed, carried from the previous node.
        let (mut carry0, mut carry1) = (0.0, 0.0);
        let mut p_next = p_rail.chunks_exact(2).skip(1);
        let mut q_next = q_rail.chunks_exact(2).skip(1);
        for (((&set, pi), qi), yi) in self
            .index
            .iter()
            .zip(p_nodes)
            .zip(q_nodes)
            .zip(y_rail.chunks_exact_mut(2))
        {
            let b = &self.table[set as usize];
            let (p0, p1) = (pi[0], pi[1]);
            let (q0, q1) = (qi[0], qi[1]);
            let (m0, m1) = mul_add::<A>(&b[0], p0, p1, carry0, carry1);
            let (mut y0, mut y1) = mul_add::<A>(&b[1], q0, q1, m0, m1);
            if let (Some(pn), Some(qn)) = (p_next.next(), q_next.next()) {
                let (u0, u1) = mul_add::<A>(&b[2], pn[0], pn[1], y0, y1);
                (y0, y1) = mul_add::<A>(&b[3], qn[0], qn[1], u0, u1);
                let (t0, t1) = mul_transposed_add::<A>(&b[2], p0, p1, 0.0, 0.0);
                (carry0, carry1) = mul_transposed_add::<A>(&b[3], q0, q1, t0, t1);
            }
            yi[0] = y0;
            yi[1] = y1;
        }
        self.sleeper_product::<A>(p, q, y);
    }
}

/// The product of the interior run, four rail nodes `i0 .. i0 + 4` per iteration with the
/// constant blocks `[M_ii, C_ii, M_i,i+1, C_i,i+1]`: the deflections and rotations of the nodes
/// and of their neighbours are split into lanes (unpack; lane order `i0, i0 + 2, i0 + 1,
/// i0 + 3`), multiplied by broadcast coefficients and interleaved back.
///
/// # Safety
/// AVX2 and FMA must be present; `1 <= start` and `2 (start + 4 groups + 1) + 2 <= p.len()`,
/// likewise for `q`, and `y` holds the nodes written.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn interior_product(
    blocks: &[[f64; 4]; 4],
    p: &[f64],
    q: &[f64],
    y: &mut [f64],
    start: usize,
    groups: usize,
) {
    use std::arch::x86_64::*;
    let [dm, dc, um, uc] = blocks;
    let c = |v: f64| _mm256_set1_pd(v);
    // Row w (deflection) and row t (rotation) coefficients of the left neighbour (U^T), the
    // node (D) and the right neighbour (U), for the deflection and rotation inputs.
    let (mlw_w, mlw_t, mlt_w, mlt_t) = (c(um[0]), c(um[2]), c(um[1]), c(um[3]));
    let (mdw_w, mdw_t, mdt_w, mdt_t) = (c(dm[0]), c(dm[1]), c(dm[2]), c(dm[3]));
    let (mrw_w, mrw_t, mrt_w, mrt_t) = (c(um[0]), c(um[1]), c(um[2]), c(um[3]));
    let (clw_w, clw_t, clt_w, clt_t) = (c(uc[0]), c(uc[2]), c(uc[1]), c(uc[3]));
    let (cdw_w, cdw_t, cdt_w, cdt_t) = (c(dc[0]), c(dc[1]), c(dc[2]), c(dc[3]));
    let (crw_w, crw_t, crt_w, crt_t) = (c(uc[0]), c(uc[1]), c(uc[2]), c(uc[3]));
    let (pp, qp, yp) = (p.as_ptr(), q.as_ptr(), y.as_mut_ptr());
    for g in 0..groups {
        let i0 = start + 4 * g;
        let o = 2 * i0;
        // SAFETY: offsets o - 2 .. o + 10 lie within the rail part (caller's contract).
        let (pa, pc, pb, pd, pe) = unsafe {
            (
                _mm256_loadu_pd(pp.add(o - 2)),
                _mm256_loadu_pd(pp.add(o)),
                _mm256_loadu_pd(pp.add(o + 2)),
                _mm256_loadu_pd(pp.add(o + 4)),
                _mm256_loadu_pd(pp.add(o + 6)),
            )
        };
        let (qa, qc, qb, qd, qe) = unsafe {
            (
                _mm256_loadu_pd(qp.add(o - 2)),
                _mm256_loadu_pd(qp.add(o)),
                _mm256_loadu_pd(qp.add(o + 2)),
                _mm256_loadu_pd(qp.add(o + 4)),
                _mm256_loadu_pd(qp.add(o + 6)),
            )
        };
        let (plw, plt) = (_mm256_unpacklo_pd(pa, pb), _mm256_unpackhi_pd(pa, pb));
        let (pw, pt) = (_mm256_unpacklo_pd(pc, pd), _mm256_unpackhi_pd(pc, pd));
        let (prw, prt) = (_mm256_unpacklo_pd(pb, pe), _mm256_unpackhi_pd(pb, pe));
        let (qlw, qlt) = (_mm256_unpacklo_pd(qa, qb), _mm256_unpackhi_pd(qa, qb));
        let (qw, qt) = (_mm256_unpacklo_pd(qc, qd), _mm256_unpackhi_pd(qc, qd));
        let (qrw, qrt) = (_mm256_unpacklo_pd(qb, qe), _mm256_unpackhi_pd(qb, qe));
        // Two partial sums per row (mass part, damping part), added at the end.
        let mut yw = _mm256_mul_pd(mdw_w, pw);
        yw = _mm256_fmadd_pd(mdw_t, pt, yw);
        yw = _mm256_fmadd_pd(mlw_w, plw, yw);
        yw = _mm256_fmadd_pd(mlw_t, plt, yw);
        yw = _mm256_fmadd_pd(mrw_w, prw, yw);
        yw = _mm256_fmadd_pd(mrw_t, prt, yw);
        let mut zw = _mm256_mul_pd(cdw_w, qw);
        zw = _mm256_fmadd_pd(cdw_t, qt, zw);
        zw = _mm256_fmadd_pd(clw_w, qlw, zw);
        zw = _mm256_fmadd_pd(clw_t, qlt, zw);
        zw = _mm256_fmadd_pd(crw_w, qrw, zw);
        zw = _mm256_fmadd_pd(crw_t, qrt, zw);
        let mut yt = _mm256_mul_pd(mdt_w, pw);
        yt = _mm256_fmadd_pd(mdt_t, pt, yt);
        yt = _mm256_fmadd_pd(mlt_w, plw, yt);
        yt = _mm256_fmadd_pd(mlt_t, plt, yt);
        yt = _mm256_fmadd_pd(mrt_w, prw, yt);
        yt = _mm256_fmadd_pd(mrt_t, prt, yt);
        let mut zt = _mm256_mul_pd(cdt_w, qw);
        zt = _mm256_fmadd_pd(cdt_t, qt, zt);
        zt = _mm256_fmadd_pd(clt_w, qlw, zt);
        zt = _mm256_fmadd_pd(clt_t, qlt, zt);
        zt = _mm256_fmadd_pd(crt_w, qrw, zt);
        zt = _mm256_fmadd_pd(crt_t, qrt, zt);
        let (w, t) = (_mm256_add_pd(yw, zw), _mm256_add_pd(yt, zt));
        // SAFETY: nodes i0 .. i0 + 4 of `y` (caller's contract).
        unsafe {
            _mm256_storeu_pd(yp.add(o), _mm256_unpacklo_pd(w, t));
            _mm256_storeu_pd(yp.add(o + 4), _mm256_unpackhi_pd(w, t));
        }
    }
}

/// Exact solver of a symmetric positive definite chain matrix: sleeper condensation, then a
/// **twisted** (two-ended) block `L D L^T` of the block-tridiagonal rail system: one
/// elimination runs from the left end and one from the right end, meeting at the middle node.
/// The two sweeps are independent and interleaved in one loop, which halves the length of the
/// dependency chain that bounds the solve time. (Twisted factorisations: Meurant, SIAM J.
/// Matrix Anal. Appl. 13 (1992) 707, "burn at both ends".)
///
/// Left part (nodes `0..m`): `P_0 = D_0`, `L_i = A_{i,i-1} P_{i-1}^{-1}`, `P_i = D_i - L_i A_{i-1,i}`.
/// Right part (nodes `m+1..N`): `Q_{N-1} = D_{N-1}`, `R_i = A_{i,i+1} Q_{i+1}^{-1}`,
/// `Q_i = D_i - R_i A_{i+1,i}`. Middle: `T_m = D_m - L_m A_{m-1,m} - R_m A_{m+1,m}`.
#[derive(Debug, Clone)]
pub struct ChainSolver {
    /// Inverse pivots `P_i^{-1}`, `T_m^{-1}`, `Q_i^{-1}` per node (row-major 2x2).
    inverse_pivots: Vec<[f64; 4]>,
    /// `L_i` for `1 <= i <= m`, `R_i` for `m < i < N - 1` (row-major 2x2).
    lower: Vec<[f64; 4]>,
    /// `R_m`.
    middle_right: [f64; 4],
    /// Meeting node `m`.
    middle: usize,
    sleeper_node: Vec<usize>,
    /// Per sleeper: coupling / diagonal.
    sleeper_ratio: Vec<f64>,
    /// Per sleeper: 1 / diagonal.
    sleeper_inverse: Vec<f64>,
    /// Rail seats of a width: per sleeper its couplings to the rest of its seat element over
    /// its diagonal ([`ChainMatrix::seat_coupling`]); empty for point supports.
    seat_ratio: Vec<[f64; 3]>,
    fma: bool,
}

fn inverse2(a: &[f64; 4]) -> Option<[f64; 4]> {
    let det = a[0] * a[3] - a[1] * a[2];
    if !(a[0] > 0.0 && det > 0.0 && det.is_finite()) {
        return None;
    }
    Some([a[3] / det, -a[1] / det, -a[2] / det, a[0] / det])
}

fn matmul2(a: &[f64; 4], b: &[f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] + a[1] * b[2],
        a[0] * b[1] + a[1] * b[3],
        a[2] * b[0] + a[3] * b[2],
        a[2] * b[1] + a[3] * b[3],
    ]
}

fn transpose2(a: &[f64; 4]) -> [f64; 4] {
    [a[0], a[2], a[1], a[3]]
}

fn subtract2(a: &[f64; 4], b: &[f64; 4]) -> [f64; 4] {
    let mut d = [a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]];
    // Keep the pivot exactly symmetric.
    let off = 0.5 * (d[1] + d[2]);
    d[1] = off;
    d[2] = off;
    d
}

impl ChainSolver {
    /// Factors the chain matrix `a`; fails if it is not positive definite.
    pub fn new(a: &ChainMatrix) -> Result<Self> {
        let nodes = a.diagonal.len();
        if nodes < 3 {
            return Err(Error::Numerical(
                "the chain solver needs at least 3 rail nodes".into(),
            ));
        }
        let mut diagonal = a.diagonal.clone();
        let mut upper = a.upper.clone();
        let mut sleeper_ratio = Vec::with_capacity(a.sleeper_node.len());
        let mut sleeper_inverse = Vec::with_capacity(a.sleeper_node.len());
        for (s, &node) in a.sleeper_node.iter().enumerate() {
            let d = a.sleeper_diagonal[s];
            if !(d > 0.0 && d.is_finite()) {
                return Err(Error::Numerical(format!(
                    "sleeper {s}: non-positive diagonal {d} in the effective stiffness"
                )));
            }
            let c = a.sleeper_coupling[s];
            diagonal[node][0] -= c * c / d;
            sleeper_ratio.push(c / d);
            sleeper_inverse.push(1.0 / d);
        }
        // Rail seats of a width: the sleeper couples to its seat element's four DOFs
        // `g = [c, e0, e1, e2]`; condensing it subtracts `g g^T / d` from the blocks (i, i),
        // (i, i + 1), (i + 1, i + 1) (the `c^2 / d` of `w_i` is taken above), so the rail
        // system stays block-tridiagonal.
        let mut seat_ratio = Vec::with_capacity(a.seat_coupling.len());
        for (s, e) in a.seat_coupling.iter().enumerate() {
            let (i, d, c) = (
                a.sleeper_node[s],
                a.sleeper_diagonal[s],
                a.sleeper_coupling[s],
            );
            if i + 1 >= nodes {
                return Err(Error::Numerical(format!(
                    "sleeper {s}: its seat element leaves the rail"
                )));
            }
            let g = [c, e[0], e[1], e[2]];
            let off = g[0] * g[1] / d;
            diagonal[i][1] -= off;
            diagonal[i][2] -= off;
            diagonal[i][3] -= g[1] * g[1] / d;
            for r in 0..2 {
                for col in 0..2 {
                    upper[i][2 * r + col] -= g[r] * g[2 + col] / d;
                }
            }
            let off = g[2] * g[3] / d;
            diagonal[i + 1][0] -= g[2] * g[2] / d;
            diagonal[i + 1][1] -= off;
            diagonal[i + 1][2] -= off;
            diagonal[i + 1][3] -= g[3] * g[3] / d;
            seat_ratio.push([e[0] / d, e[1] / d, e[2] / d]);
        }
        let a_upper = &upper;
        let not_pd = |i: usize| {
            Error::Numerical(format!(
                "effective stiffness is not positive definite (block pivot of rail node {i})"
            ))
        };
        let m = (nodes - 1) / 2;
        let mut inverse_pivots = vec![[0.0; 4]; nodes];
        let mut lower = vec![[0.0; 4]; nodes];
        inverse_pivots[0] = inverse2(&diagonal[0]).ok_or_else(|| not_pd(0))?;
        for i in 1..m {
            let l = matmul2(&transpose2(&a_upper[i - 1]), &inverse_pivots[i - 1]);
            let pivot = subtract2(&diagonal[i], &matmul2(&l, &a_upper[i - 1]));
            inverse_pivots[i] = inverse2(&pivot).ok_or_else(|| not_pd(i))?;
            lower[i] = l;
        }
        let last = nodes - 1;
        inverse_pivots[last] = inverse2(&diagonal[last]).ok_or_else(|| not_pd(last))?;
        for i in (m + 1..last).rev() {
            let r = matmul2(&a_upper[i], &inverse_pivots[i + 1]);
            let pivot = subtract2(&diagonal[i], &matmul2(&r, &transpose2(&a_upper[i])));
            inverse_pivots[i] = inverse2(&pivot).ok_or_else(|| not_pd(i))?;
            lower[i] = r;
        }
        let l_m = matmul2(&transpose2(&a_upper[m - 1]), &inverse_pivots[m - 1]);
        let r_m = matmul2(&a_upper[m], &inverse_pivots[m + 1]);
        let left = matmul2(&l_m, &a_upper[m - 1]);
        let right = matmul2(&r_m, &transpose2(&a_upper[m]));
        let pivot = subtract2(&subtract2(&diagonal[m], &left), &right);
        inverse_pivots[m] = inverse2(&pivot).ok_or_else(|| not_pd(m))?;
        lower[m] = l_m;
        Ok(ChainSolver {
            inverse_pivots,
            lower,
            middle_right: r_m,
            middle: m,
            sleeper_node: a.sleeper_node.clone(),
            sleeper_ratio,
            sleeper_inverse,
            seat_ratio,
            fma: has_fma(),
        })
    }

    /// Chooses the kernels: `true` for the FMA ones (taken only where the CPU has AVX2 and
    /// FMA, the default there), `false` for the portable scalar ones. Both are exact; they
    /// differ in round-off only.
    pub fn set_fma(&mut self, fma: bool) {
        self.fma = fma && has_fma();
    }

    /// Solves `A x = rhs` in place, allocation-free.
    pub fn solve_in_place(&self, rhs: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if self.fma {
            // SAFETY: the CPU has AVX2 and FMA (checked at construction).
            unsafe { self.solve_fma(rhs) };
            return;
        }
        self.solve_generic::<Plain>(rhs);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    unsafe fn solve_fma(&self, rhs: &mut [f64]) {
        self.solve_generic::<Fused>(rhs);
    }

    #[inline(always)]
    fn solve_generic<A: MultiplyAdd>(&self, rhs: &mut [f64]) {
        let nodes = self.inverse_pivots.len();
        let m = self.middle;
        let last = nodes - 1;
        let (rail, sleeper) = rhs.split_at_mut(2 * nodes);
        for (s, &node) in self.sleeper_node.iter().enumerate() {
            rail[2 * node] = A::madd(-self.sleeper_ratio[s], sleeper[s], rail[2 * node]);
        }
        for (s, ratio) in self.seat_ratio.iter().enumerate() {
            let r = 2 * self.sleeper_node[s] + 1;
            for k in 0..3 {
                rail[r + k] = A::madd(-ratio[k], sleeper[s], rail[r + k]);
            }
        }
        let lower = &self.lower;
        let pivots = &self.inverse_pivots;
        // Forward sweeps from both ends, interleaved: y_i = b_i - L_i y_{i-1} (left),
        // z_i = b_i - R_i z_{i+1} (right).
        let (mut l0, mut l1) = (rail[0], rail[1]);
        let (mut r0, mut r1) = (rail[2 * last], rail[2 * last + 1]);
        let left_count = m - 1; // nodes 1..m
        let right_count = last - 1 - m; // nodes last-1 down to m+1
        let common = left_count.min(right_count);
        for k in 1..=common {
            let i = k;
            let j = last - k;
            let (a0, a1) = mul_add::<A>(&lower[i], -l0, -l1, rail[2 * i], rail[2 * i + 1]);
            let (b0, b1) = mul_add::<A>(&lower[j], -r0, -r1, rail[2 * j], rail[2 * j + 1]);
            (l0, l1) = (a0, a1);
            (r0, r1) = (b0, b1);
            rail[2 * i] = a0;
            rail[2 * i + 1] = a1;
            rail[2 * j] = b0;
            rail[2 * j + 1] = b1;
        }
        for i in common + 1..=left_count {
            (l0, l1) = mul_add::<A>(&lower[i], -l0, -l1, rail[2 * i], rail[2 * i + 1]);
            rail[2 * i] = l0;
            rail[2 * i + 1] = l1;
        }
        for k in common + 1..=right_count {
            let j = last - k;
            (r0, r1) = mul_add::<A>(&lower[j], -r0, -r1, rail[2 * j], rail[2 * j + 1]);
            rail[2 * j] = r0;
            rail[2 * j + 1] = r1;
        }
        // Middle node: x_m = T_m^{-1} (b_m - L_m y_{m-1} - R_m z_{m+1}).
        let (c0, c1) = mul_add::<A>(&lower[m], -l0, -l1, rail[2 * m], rail[2 * m + 1]);
        let (c0, c1) = mul_add::<A>(&self.middle_right, -r0, -r1, c0, c1);
        let (xm0, xm1) = mul_add::<A>(&pivots[m], c0, c1, 0.0, 0.0);
        rail[2 * m] = xm0;
        rail[2 * m + 1] = xm1;
        // Backward sweeps outwards from the middle, interleaved:
        // x_i = P_i^{-1} y_i - L_{i+1}^T x_{i+1} (left), x_j = Q_j^{-1} z_j - R_{j-1}^T x_{j-1} (right).
        let (mut l0, mut l1) = (xm0, xm1);
        let (mut r0, mut r1) = (xm0, xm1);
        let left_back = m; // nodes m-1 down to 0
        let right_back = last - m; // nodes m+1 up to last
        let common = left_back.min(right_back);
        for k in 1..=common {
            let i = m - k;
            let j = m + k;
            let right_block = if k == 1 {
                &self.middle_right
            } else {
                &lower[j - 1]
            };
            let (d0, d1) = mul_add::<A>(&pivots[i], rail[2 * i], rail[2 * i + 1], 0.0, 0.0);
            let (e0, e1) = mul_add::<A>(&pivots[j], rail[2 * j], rail[2 * j + 1], 0.0, 0.0);
            (l0, l1) = mul_transposed_add::<A>(&lower[i + 1], -l0, -l1, d0, d1);
            (r0, r1) = mul_transposed_add::<A>(right_block, -r0, -r1, e0, e1);
            rail[2 * i] = l0;
            rail[2 * i + 1] = l1;
            rail[2 * j] = r0;
            rail[2 * j + 1] = r1;
        }
        for k in common + 1..=left_back {
            let i = m - k;
            let (d0, d1) = mul_add::<A>(&pivots[i], rail[2 * i], rail[2 * i + 1], 0.0, 0.0);
            (l0, l1) = mul_transposed_add::<A>(&lower[i + 1], -l0, -l1, d0, d1);
            rail[2 * i] = l0;
            rail[2 * i + 1] = l1;
        }
        for k in common + 1..=right_back {
            let j = m + k;
            let right_block = if k == 1 {
                &self.middle_right
            } else {
                &lower[j - 1]
            };
            let (e0, e1) = mul_add::<A>(&pivots[j], rail[2 * j], rail[2 * j + 1], 0.0, 0.0);
            (r0, r1) = mul_transposed_add::<A>(right_block, -r0, -r1, e0, e1);
            rail[2 * j] = r0;
            rail[2 * j + 1] = r1;
        }
        for (s, &node) in self.sleeper_node.iter().enumerate() {
            sleeper[s] = A::madd(
                -self.sleeper_ratio[s],
                rail[2 * node],
                self.sleeper_inverse[s] * sleeper[s],
            );
        }
        for (s, ratio) in self.seat_ratio.iter().enumerate() {
            let r = 2 * self.sleeper_node[s] + 1;
            for k in 0..3 {
                sleeper[s] = A::madd(-ratio[k], rail[r + k], sleeper[s]);
            }
        }
    }
}
