//! The assembled matrices of a track model in compact form.
//!
//! A one-rail track's mass, damping and stiffness matrices have the chain structure of
//! [`ChainMatrix`] (2x2 rail-node blocks coupling neighbouring nodes, each sleeper coupled to
//! the rail deflection above it). They are assembled straight into it ([`MatrixSink`],
//! [`ChainAssembly`]): 32 bytes per DOF a matrix, against about 104 for compressed sparse
//! columns with their indices and some 600 for the triplets of a COO assembly. The block
//! integrator, the initial state and the static solves of a run use the chain form directly;
//! the general sparse form that other solvers read (the faer reference, the frequency-domain
//! solver, contacts) is built from it on first use and kept ([`AssembledMatrix`] dereferences
//! to it), so a linear run on a long track never holds it.

use std::sync::OnceLock;

use nalgebra_sparse::CscMatrix;

use crate::error::Result;
use crate::linalg::{ChainMatrix, ChainSolver, FaerCholesky, SystemMatrix};

/// An assembled symmetric matrix of the model [SI units of its DOFs]: the chain form when the
/// model has it, and the compressed sparse column form, built from it on first use (through
/// `Deref`) and kept. Editing it through `DerefMut` drops the chain form.
#[derive(Debug, Clone)]
pub struct AssembledMatrix {
    chain: Option<ChainMatrix>,
    csc: OnceLock<CscMatrix<f64>>,
}

impl AssembledMatrix {
    /// A matrix held in chain form (its sparse column form is built when first asked for).
    pub fn from_chain(chain: ChainMatrix) -> Self {
        AssembledMatrix {
            chain: Some(chain),
            csc: OnceLock::new(),
        }
    }

    /// The chain form, if the matrix has it.
    pub fn chain_form(&self) -> Option<&ChainMatrix> {
        self.chain.as_ref()
    }

    /// True once the compressed sparse column form exists (built or given).
    pub fn has_csc(&self) -> bool {
        self.csc.get().is_some()
    }

    /// Adds `value` to the diagonal entry of DOF `dof`, the DOF of sleeper `sleeper` of a
    /// one-rail model, in every form held (the chain form is kept, unlike an edit through
    /// `DerefMut`; both forms get the same sum). Errors when the entry is not stored.
    pub fn add_to_sleeper_diagonal(
        &mut self,
        sleeper: usize,
        dof: usize,
        value: f64,
    ) -> Result<()> {
        if let Some(chain) = self.chain.as_mut() {
            let entry = chain.sleeper_diagonal.get_mut(sleeper).ok_or_else(|| {
                crate::error::Error::Numerical(format!("no sleeper {sleeper} in the chain form"))
            })?;
            *entry += value;
        }
        if let Some(a) = self.csc.get_mut() {
            let (offsets, indices) = (a.col_offsets(), a.row_indices());
            let range = offsets[dof]..offsets[dof + 1];
            let k = range.start
                + indices[range].binary_search(&dof).map_err(|_| {
                    crate::error::Error::Numerical(format!("entry ({dof}, {dof}) not stored"))
                })?;
            a.values_mut()[k] += value;
        }
        Ok(())
    }
}

impl From<CscMatrix<f64>> for AssembledMatrix {
    fn from(csc: CscMatrix<f64>) -> Self {
        AssembledMatrix {
            chain: None,
            csc: OnceLock::from(csc),
        }
    }
}

impl std::ops::Deref for AssembledMatrix {
    type Target = CscMatrix<f64>;

    fn deref(&self) -> &CscMatrix<f64> {
        self.csc.get_or_init(|| {
            self.chain
                .as_ref()
                .expect("an assembled matrix has a chain or a sparse column form")
                .to_csc()
        })
    }
}

/// Mutable access to the sparse column form (built first if needed). The chain form is
/// dropped: after an edit the sparse column form alone is the matrix.
impl std::ops::DerefMut for AssembledMatrix {
    fn deref_mut(&mut self) -> &mut CscMatrix<f64> {
        let _built: &CscMatrix<f64> = self;
        self.chain = None;
        self.csc.get_mut().expect("built above")
    }
}

impl SystemMatrix for AssembledMatrix {
    fn csc(&self) -> &CscMatrix<f64> {
        self
    }

    fn chain(&self) -> Option<&ChainMatrix> {
        self.chain.as_ref()
    }

    fn dim(&self) -> usize {
        match &self.chain {
            Some(chain) => chain.dof_count(),
            None => self.csc().nrows(),
        }
    }

    fn mul_add(&self, x: &[f64], y: &mut [f64]) {
        match &self.chain {
            Some(chain) => chain.mul_add(x, y),
            None => crate::linalg::csc_mul_add(self.csc(), x, y),
        }
    }

    fn solve_positive_definite(&self, rhs: &mut [f64]) -> Result<()> {
        match &self.chain {
            Some(chain) => ChainSolver::new(chain)?.solve_in_place(rhs),
            None => FaerCholesky::new(self.csc())?.solve_in_place(rhs),
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fe::{AbsorbingZone, TrackModel};
    use crate::linalg::symmetrized;
    use crate::linalg::{csc_mul_add, ChainAssembly, ChainPairProduct, MatrixSink};
    use crate::mesh::Mesh;
    use nalgebra_sparse::CooMatrix;

    /// A deterministic pseudo-random value in [-1, 1) (64-bit LCG, Knuth's MMIX constants).
    fn next(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// Pushes the same entries, in the chain pattern and with duplicates, into a
    /// [`ChainAssembly`] and a COO matrix; makes the matrix positive definite by a dominant
    /// diagonal.
    fn both_assemblies(mesh: &Mesh, seed: u64) -> (ChainMatrix, CscMatrix<f64>) {
        let n = mesh.dof_count();
        let mut chain = ChainAssembly::new(mesh);
        let mut coo = CooMatrix::new(n, n);
        let mut state = seed;
        let mut push = |i: usize, j: usize, v: f64| {
            MatrixSink::push(&mut chain, i, j, v);
            MatrixSink::push(&mut coo, i, j, v);
        };
        for e in 0..mesh.element_count() {
            let dofs = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3];
            for a in 0..4 {
                for b in a..4 {
                    let v = if a == b { 20.0 } else { next(&mut state) };
                    push(dofs[a], dofs[b], v);
                    if a != b {
                        push(dofs[b], dofs[a], v);
                    }
                }
            }
        }
        for s in 0..mesh.sleepers {
            let (r, d) = (
                mesh.deflection_dof(mesh.sleeper_node(s)),
                mesh.sleeper_dof(s),
            );
            let v = next(&mut state);
            push(r, d, v);
            push(d, r, v);
            push(d, d, 5.0);
            push(r, r, 1.0);
        }
        (chain.finish().unwrap(), symmetrized(&CscMatrix::from(&coo)))
    }

    fn dense(a: &CscMatrix<f64>) -> Vec<f64> {
        let n = a.nrows();
        let mut d = vec![0.0; n * n];
        for (i, j, v) in a.triplet_iter() {
            d[i * n + j] += v;
        }
        d
    }

    /// The chain form, written out as sparse columns, is the matrix a COO assembly of the same
    /// entries gives (to the round-off of summing duplicates in another order: 1e-14 of the
    /// largest entry), and it is exactly symmetric.
    #[test]
    fn chain_assembly_equals_the_coo_assembly_of_the_same_entries() {
        let mesh = Mesh::new(7, 3, 0.6).unwrap();
        let (chain, reference) = both_assemblies(&mesh, 1);
        let csc = chain.to_csc();
        assert_eq!(csc.nrows(), mesh.dof_count());
        let (a, b) = (dense(&csc), dense(&reference));
        let n = mesh.dof_count();
        for i in 0..n {
            for j in 0..n {
                assert!(
                    (a[i * n + j] - b[i * n + j]).abs() <= 1e-14 * 40.0,
                    "({i}, {j})"
                );
                assert_eq!(a[i * n + j], a[j * n + i], "not symmetric at ({i}, {j})");
            }
        }
    }

    /// Products and positive definite solves of the chain form equal those of the sparse
    /// column form (CSC product; faer's Cholesky) to 1e-12.
    #[test]
    fn chain_products_and_solves_equal_the_sparse_column_ones() {
        let mesh = Mesh::new(9, 4, 0.6).unwrap();
        let (chain, reference) = both_assemblies(&mesh, 7);
        let n = mesh.dof_count();
        let mut state = 3;
        let x: Vec<f64> = (0..n).map(|_| next(&mut state)).collect();
        let compact = AssembledMatrix::from_chain(chain);
        let (mut y, mut z) = (vec![0.5; n], vec![0.5; n]);
        SystemMatrix::mul_add(&compact, &x, &mut y);
        csc_mul_add(&reference, &x, &mut z);
        for k in 0..n {
            assert!((y[k] - z[k]).abs() <= 1e-12 * z[k].abs().max(1.0), "{k}");
        }
        let (mut u, mut w) = (x.clone(), x.clone());
        compact.solve_positive_definite(&mut u).unwrap();
        reference.solve_positive_definite(&mut w).unwrap();
        for k in 0..n {
            assert!((u[k] - w[k]).abs() <= 1e-12 * w[k].abs().max(1e-3), "{k}");
        }
        assert!(
            !compact.has_csc(),
            "products and solves used the chain form"
        );
        assert_eq!(compact.nnz(), reference.nnz());
        assert!(compact.has_csc());
    }

    /// An entry outside the chain structure (rail node 0 coupled to node 2) is an error, not
    /// silently dropped.
    #[test]
    fn an_entry_outside_the_chain_structure_is_an_error() {
        let mesh = Mesh::new(5, 2, 0.6).unwrap();
        let mut chain = ChainAssembly::new(&mesh);
        chain.push(0, 4, 1.0);
        let e = chain.finish().unwrap_err().to_string();
        assert!(e.contains("(0, 4)") && e.contains("chain structure"), "{e}");
    }

    /// On the Table 1 track (101 sleepers, 10 elements per span, 12 m absorbing zones) the
    /// four-node interior product covers the track between the zones, and the AVX2 + FMA
    /// product equals the portable scalar one to 1e-13 of the largest entry (where the CPU has
    /// AVX2 + FMA; elsewhere both are the scalar one).
    #[test]
    fn interior_product_covers_the_periodic_track_and_equals_the_scalar_product() {
        let track = crate::track::Track::paper_table1();
        let mesh = Mesh::new(101, 10, track.sleeper.spacing).unwrap();
        let zone = AbsorbingZone {
            length: 12.0,
            ..AbsorbingZone::default()
        };
        let model = TrackModel::new(&track, mesh.clone(), zone).unwrap();
        let (m, c) = (model.mass.chain().unwrap(), model.damping.chain().unwrap());
        let mut product = ChainPairProduct::new(m, c);
        let (interior, corrections) = product.interior_run().expect("an interior run");
        let nodes = m.diagonal.len();
        let zone_nodes = (12.0 / mesh.element_length(0)) as usize;
        assert!(interior.start <= zone_nodes + 4, "{}", interior.start);
        assert!(interior.end + zone_nodes + 4 >= nodes, "{}", interior.end);
        assert!(corrections > 0, "the sleeper nodes' pad damping");
        let n = m.dof_count();
        let p: Vec<f64> = (0..n)
            .map(|k| ((k * 7919) % 1000) as f64 / 500.0 - 1.0)
            .collect();
        let q: Vec<f64> = (0..n)
            .map(|k| ((k * 104729) % 1000) as f64 / 500.0 - 1.0)
            .collect();
        let (mut fused, mut scalar) = (vec![0.0; n], vec![0.0; n]);
        product.apply(&p, &q, &mut fused);
        product.set_fma(false);
        product.apply(&p, &q, &mut scalar);
        let scale = fused.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for k in 0..n {
            assert!((fused[k] - scalar[k]).abs() <= 1e-13 * scale, "DOF {k}");
        }
    }
}
