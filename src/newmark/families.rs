//! The exact fast solver of a two-rail track with equal rails: its symmetric and antisymmetric
//! motions are two independent one-rail chains ([`crate::fe::two_rails`], module docs there).
//!
//! In the coordinates `x' = T x` (rails: `(left +- right) / sqrt 2`, orthonormal; sleepers:
//! `z' = sqrt 2 z`, `theta' = sqrt 2 a theta`) the physical matrices are
//! `K = T^T diag(K_s, K_a) T`, and likewise `M`, `C`, hence also the effective stiffness of a
//! Newmark step. So, in physical coordinates,
//!
//! ```text
//! M p + C q   = T^T [ M_s' (T p)_s + C_s' (T q)_s ;  M_a' (T p)_a + C_a' (T q)_a ]
//! K_eff^-1 r  = T^-1 [ K_eff,s^-1 (T^-T r)_s ;  K_eff,a^-1 (T^-T r)_a ]
//! ```
//!
//! each bracket a one-rail chain product ([`ChainPairProduct`]) or twisted block solve
//! ([`ChainSolver`]). The Newmark state stays physical, so probes, loads and the local
//! nonlinearities of [`crate::newmark::local`] (through [`crate::newmark::Newmark::solve_effective`])
//! see the full two-rail DOF vector. Exact: the tests compare the history with faer's Cholesky
//! of the full physical effective stiffness to 1e-10. Both steps are allocation-free.

use super::effective_stiffness;
use crate::error::{Error, Result};
use crate::fe::two_rails::FamilyModels;
use crate::linalg::{ChainMatrix, ChainPairProduct, ChainSolver};
use crate::mesh::Mesh;

/// `1 / sqrt 2`.
const H: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// The map between the physical DOFs of a two-rail model and the family vectors (module
/// docs): `x' = T x`, `T^-T`, `T^T`, `T^-1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FamilyTransform {
    /// Rail nodes `N`.
    nodes: usize,
    /// Sleepers `S`.
    sleepers: usize,
    /// `sqrt 2 a` [m], the scale of the roll coordinate; 0 without roll.
    roll_scale: f64,
}

/// The two family chains of a two-rail track, factored for one time step, with the scratch
/// vectors of the transforms.
#[derive(Debug, Clone)]
pub struct FamilySolver {
    transform: FamilyTransform,
    solvers: [ChainSolver; 2],
    products: [ChainPairProduct; 2],
    /// Family vectors (`2 N + S` each): `[p_s, p_a, q_s, q_a]`, then the results `[y_s, y_a]`.
    scratch: [Vec<f64>; 6],
}

impl FamilySolver {
    /// Factors the effective stiffnesses `K + a1 C + a0 M` of both families (`mass_factor` =
    /// `a0` [1/s^2], `damping_factor` = `a1` [1/s]) on the one-rail `mesh`.
    pub fn new(
        families: &FamilyModels,
        mesh: &Mesh,
        mass_factor: f64,
        damping_factor: f64,
    ) -> Result<Self> {
        if families.nodes != mesh.node_count() || families.sleepers != mesh.sleepers {
            return Err(Error::Numerical(
                "the family models do not belong to this mesh".into(),
            ));
        }
        let chain = |f: &crate::fe::two_rails::Matrices| -> Result<_> {
            let effective = effective_stiffness(
                &f.mass,
                &f.damping,
                &f.stiffness,
                mass_factor,
                damping_factor,
            );
            Ok((
                ChainSolver::new(&ChainMatrix::from_csc(&effective, mesh)?)?,
                ChainPairProduct::new(
                    &ChainMatrix::from_csc(&f.mass, mesh)?,
                    &ChainMatrix::from_csc(&f.damping, mesh)?,
                ),
            ))
        };
        let (solver_s, product_s) = chain(&families.symmetric)?;
        let (solver_a, product_a) = chain(&families.antisymmetric)?;
        let n = mesh.dof_count();
        Ok(FamilySolver {
            transform: FamilyTransform::of(families),
            solvers: [solver_s, solver_a],
            products: [product_s, product_a],
            scratch: std::array::from_fn(|_| vec![0.0; n]),
        })
    }

    /// Number of physical DOFs.
    pub fn dof_count(&self) -> usize {
        self.transform.dof_count()
    }

    /// `y = M p + C q` of the physical model (overwrites `y`). Allocation-free.
    pub fn apply(&mut self, p: &[f64], q: &[f64], y: &mut [f64]) {
        let t = self.transform;
        let [ps, pa, qs, qa, ys, ya] = &mut self.scratch;
        t.forward(p, ps, pa, false);
        t.forward(q, qs, qa, false);
        self.products[0].apply(ps, qs, ys);
        self.products[1].apply(pa, qa, ya);
        t.backward(ys, ya, y, false);
    }

    /// Solves `K_eff x = rhs` of the physical model in place. Allocation-free.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        let t = self.transform;
        let [_, _, _, _, ys, ya] = &mut self.scratch;
        t.forward(rhs, ys, ya, true);
        self.solvers[0].solve_in_place(ys);
        self.solvers[1].solve_in_place(ya);
        t.backward(ys, ya, rhs, true);
    }
}

impl FamilyTransform {
    /// The transform of the two-rail model whose families are `families`.
    pub fn of(families: &FamilyModels) -> Self {
        FamilyTransform {
            nodes: families.nodes,
            sleepers: families.sleepers,
            roll_scale: if families.roll {
                std::f64::consts::SQRT_2 * families.half_seat_distance
            } else {
                0.0
            },
        }
    }

    /// Number of physical DOFs.
    pub fn dof_count(&self) -> usize {
        4 * self.nodes + self.sleepers * if self.roll_scale > 0.0 { 2 } else { 1 }
    }

    /// `sqrt 2 a` [m], the scale of the roll coordinate (`theta' = sqrt 2 a theta`); 0 without
    /// roll.
    pub fn roll_scale(&self) -> f64 {
        self.roll_scale
    }

    /// Length of each family vector (`2 N + S`, the one-rail model's DOFs).
    pub fn family_dof_count(&self) -> usize {
        2 * self.nodes + self.sleepers
    }

    /// `x' = T x` into the family vectors `s`, `a` (`sleeper_scale` = `sqrt 2` for `T`,
    /// `1 / sqrt 2` for `T^-T`; the roll's factor is `sleeper_scale` times `roll_scale` for `T`
    /// and divided by it for `T^-T`).
    #[inline(always)]
    pub fn forward(&self, x: &[f64], s: &mut [f64], a: &mut [f64], inverse_transpose: bool) {
        let rail = 2 * self.nodes;
        let (left, rest) = x.split_at(rail);
        let (right, sleepers) = rest.split_at(rail);
        for (((l, r), s), a) in left
            .iter()
            .zip(right)
            .zip(&mut s[..rail])
            .zip(&mut a[..rail])
        {
            *s = H * (l + r);
            *a = H * (l - r);
        }
        let (bounce, roll) = sleepers.split_at(self.sleepers);
        let (bounce_factor, roll_factor) = if inverse_transpose {
            (
                H,
                if self.roll_scale > 0.0 {
                    1.0 / self.roll_scale
                } else {
                    0.0
                },
            )
        } else {
            (std::f64::consts::SQRT_2, self.roll_scale)
        };
        for (z, s) in bounce.iter().zip(&mut s[rail..]) {
            *s = bounce_factor * z;
        }
        if roll.is_empty() {
            a[rail..].fill(0.0);
        } else {
            for (t, a) in roll.iter().zip(&mut a[rail..]) {
                *a = roll_factor * t;
            }
        }
    }

    /// `x = T^T x'` (`inverse = false`) or `x = T^-1 x'` (`inverse = true`) from the family
    /// vectors `s`, `a`.
    #[inline(always)]
    pub fn backward(&self, s: &[f64], a: &[f64], x: &mut [f64], inverse: bool) {
        let rail = 2 * self.nodes;
        let (left, rest) = x.split_at_mut(rail);
        let (right, sleepers) = rest.split_at_mut(rail);
        for (((l, r), s), a) in left.iter_mut().zip(right).zip(&s[..rail]).zip(&a[..rail]) {
            *l = H * (s + a);
            *r = H * (s - a);
        }
        let (bounce, roll) = sleepers.split_at_mut(self.sleepers);
        let (bounce_factor, roll_factor) = if inverse {
            (
                H,
                if self.roll_scale > 0.0 {
                    1.0 / self.roll_scale
                } else {
                    0.0
                },
            )
        } else {
            (std::f64::consts::SQRT_2, self.roll_scale)
        };
        for (z, s) in bounce.iter_mut().zip(&s[rail..]) {
            *z = bounce_factor * s;
        }
        for (t, a) in roll.iter_mut().zip(&a[rail..]) {
            *t = roll_factor * a;
        }
    }
}
