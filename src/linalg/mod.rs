//! Linear algebra on the track's DOF structure: the block-chain matrix of a track (2x2 rail-node
//! blocks, sleepers condensed into the rail node above them), its fused products and twisted
//! `L D L^T` factorisation ([`chain`]), the faer sparse Cholesky reference ([`reference`]), the
//! multiply-add kernels compiled with and without FMA ([`kernels`]), the chain layout of the DOFs
//! ([`layout`]), and the few sparse helpers every assembly and solver shares (this file).
//!
//! It knows the DOF numbering of [`crate::mesh::Mesh`] and nothing of the model's physics: the
//! finite-element model ([`crate::fe`]) assembles into these matrices, the integrator
//! ([`crate::newmark`]) factors and multiplies them.

pub mod chain;
#[cfg(test)]
pub(crate) mod kernel_tests;
pub mod kernels;
pub mod layout;
pub mod reference;

use nalgebra_sparse::{CooMatrix, CscMatrix};

use crate::error::Result;

pub use chain::{ChainAssembly, ChainMatrix, ChainPairProduct, ChainSolver};
pub use layout::ChainLayout;
pub use reference::FaerCholesky;

/// Where an assembly loop puts its entries: `push(row, col, value)` adds `value` to the entry,
/// duplicates summed (a COO matrix, or the chain form of [`ChainAssembly`]).
pub trait MatrixSink {
    /// Adds `value` to entry `(row, col)`.
    fn push(&mut self, row: usize, col: usize, value: f64);
}

impl MatrixSink for CooMatrix<f64> {
    fn push(&mut self, row: usize, col: usize, value: f64) {
        CooMatrix::push(self, row, col, value);
    }
}

impl MatrixSink for ChainAssembly {
    fn push(&mut self, row: usize, col: usize, value: f64) {
        ChainAssembly::push(self, row, col, value);
    }
}

/// Where loads are added by DOF [N, N m]: a right-hand side. A plain vector of physical DOFs,
/// or the integrator's [`crate::newmark::LoadVector`], which may hold the right-hand side in
/// other coordinates (the families of a two-rail track) and maps each physical DOF's load there.
pub trait LoadSink {
    /// Adds `value` [N, N m] to the load of physical DOF `dof`.
    fn add(&mut self, dof: usize, value: f64);
}

impl LoadSink for [f64] {
    #[inline(always)]
    fn add(&mut self, dof: usize, value: f64) {
        self[dof] += value;
    }
}

/// A symmetric matrix of a semi-discrete model as the integrator reads it: products, a
/// positive definite solve, and its chain form when it has one (the block solver then uses it
/// without a sparse column copy). Implemented by [`CscMatrix`] and by the model's
/// [`crate::fe::compact::AssembledMatrix`].
pub trait SystemMatrix {
    /// The compressed sparse column form (may be built on first use).
    fn csc(&self) -> &CscMatrix<f64>;

    /// The chain form of the track's structure, if held.
    fn chain(&self) -> Option<&ChainMatrix> {
        None
    }

    /// Number of rows (= columns).
    fn dim(&self) -> usize {
        self.csc().nrows()
    }

    /// `y += A x`.
    fn mul_add(&self, x: &[f64], y: &mut [f64]) {
        csc_mul_add(self.csc(), x, y);
    }

    /// Solves `A x = rhs` in place (factoring `A`, which must be positive definite, for this
    /// solve only).
    fn solve_positive_definite(&self, rhs: &mut [f64]) -> Result<()> {
        FaerCholesky::new(self.csc())?.solve_in_place(rhs);
        Ok(())
    }
}

impl SystemMatrix for CscMatrix<f64> {
    fn csc(&self) -> &CscMatrix<f64> {
        self
    }
}

/// `y += a x` for a CSC matrix (column scatter).
pub fn csc_mul_add(a: &CscMatrix<f64>, x: &[f64], y: &mut [f64]) {
    let (offsets, indices, values) = a.csc_data();
    for col in 0..a.ncols() {
        let xj = x[col];
        if xj == 0.0 {
            continue;
        }
        for k in offsets[col]..offsets[col + 1] {
            y[indices[k]] += values[k] * xj;
        }
    }
}

/// `(A + A^T) / 2` of a matrix with a symmetric pattern, so that the result is bitwise
/// symmetric. The COO to CSC conversion sums duplicate entries in an order that may differ
/// between `(i, j)` and `(j, i)`, which leaves differences of a few ulps; the solvers (block
/// `L D L^T` reads the upper blocks, Cholesky the lower triangle) need one exact matrix.
pub fn symmetrized(a: &CscMatrix<f64>) -> CscMatrix<f64> {
    let transpose = a.transpose();
    let (offsets, indices, values) = a.csc_data();
    let (t_offsets, t_indices, t_values) = transpose.csc_data();
    let mut out = a.clone();
    {
        let out_values = out.values_mut();
        for col in 0..a.ncols() {
            let range = offsets[col]..offsets[col + 1];
            let t_range = t_offsets[col]..t_offsets[col + 1];
            for k in range {
                let row = indices[k];
                let mirror = match t_indices[t_range.clone()].binary_search(&row) {
                    Ok(p) => t_values[t_range.start + p],
                    Err(_) => 0.0,
                };
                out_values[k] = 0.5 * (values[k] + mirror);
            }
        }
    }
    out
}

/// Copies `from` into `into` (allocation-free once `into` has the length).
pub fn copy_into(into: &mut Vec<f64>, from: &[f64]) {
    into.clear();
    into.extend_from_slice(from);
}

/// Copies the saved `from` into the live `into`, which must have the same length: an error
/// naming `what` otherwise (a state of another model).
pub fn restore_into(into: &mut [f64], from: &[f64], what: &str) -> crate::Result<()> {
    if into.len() != from.len() {
        return Err(crate::Error::Numerical(format!(
            "the run state's {what} has {} values, the run {}",
            from.len(),
            into.len()
        )));
    }
    into.copy_from_slice(from);
    Ok(())
}
