//! The reference solver of the effective stiffness: faer's sparse Cholesky with AMD ordering
//! (with faer 0.24, `SymmetricOrdering::Identity` with both triangles stored was seen to give
//! a wrong solution without an error), with a solve that allocates nothing.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, LltRef, SymbolicCholesky, SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};
use nalgebra_sparse::CscMatrix;

use crate::error::{Error, Result};

fn faer_view(a: &CscMatrix<f64>) -> Result<SparseColMatRef<'_, usize, f64>> {
    let (offsets, indices, values) = a.csc_data();
    let symbolic =
        SymbolicSparseColMatRef::new_checked(a.nrows(), a.ncols(), offsets, None, indices);
    Ok(SparseColMatRef::new(symbolic, values))
}

/// faer sparse Cholesky `L L^T` of a symmetric positive definite matrix (lower triangle read),
/// with a solve that allocates nothing.
pub struct FaerCholesky {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    scratch: MemBuffer,
}

impl FaerCholesky {
    /// Factors `a` (square, symmetric positive definite, both triangles stored).
    pub fn new(a: &CscMatrix<f64>) -> Result<Self> {
        let view = faer_view(a)?;
        let symbolic = factorize_symbolic_cholesky(
            view.symbolic(),
            Side::Lower,
            SymmetricOrdering::Amd,
            Default::default(),
        )
        .map_err(|e| Error::Numerical(format!("symbolic Cholesky failed: {e:?}")))?;
        let mut values = vec![0.0; symbolic.len_val()];
        let mut factor_scratch = MemBuffer::new(
            symbolic.factorize_numeric_llt_scratch::<f64>(Par::Seq, Default::default()),
        );
        symbolic
            .factorize_numeric_llt::<f64>(
                &mut values,
                view,
                Side::Lower,
                Default::default(),
                Par::Seq,
                MemStack::new(&mut factor_scratch),
                Default::default(),
            )
            .map_err(|e| {
                Error::Numerical(format!(
                    "Cholesky factorisation failed (matrix not positive definite): {e:?}"
                ))
            })?;
        let scratch = MemBuffer::new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq));
        Ok(FaerCholesky {
            symbolic,
            values,
            scratch,
        })
    }

    /// Solves `A x = rhs` in place, allocation-free.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        let n = rhs.len();
        let llt = LltRef::new(&self.symbolic, &self.values);
        llt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(rhs, n, 1),
            Par::Seq,
            MemStack::new(&mut self.scratch),
        );
    }
}
