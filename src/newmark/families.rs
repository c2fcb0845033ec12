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
//! ([`ChainSolver`]). The integrator therefore keeps its whole state in the families'
//! coordinates (`u' = T u`, `v'`, `a'`, `p'`, `q'`: the Newmark update is linear and the same
//! for every DOF, so it is that of the family vectors): a step multiplies and solves the two
//! chains, with the loads added to the families' right-hand side through `T^-T` DOF by DOF
//! ([`FamilyTransform::add_load`], behind [`crate::newmark::LoadVector`]), and never transforms
//! a whole vector. Readers take physical values DOF by DOF through `T^-1`
//! ([`crate::newmark::PhysicalState`]: probes, envelopes, snapshots); a step split for local
//! nonlinearities ([`crate::newmark::Newmark::predict`]) forms the physical trial displacement
//! for the contacts to read and correct, and transforms it back at the commit. Exact:
//! the tests compare the history with faer's Cholesky of the full physical effective stiffness
//! to 1e-10. Allocation-free steps.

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
/// vectors of the physical solve.
#[derive(Debug, Clone)]
pub struct FamilySolver {
    transform: FamilyTransform,
    solvers: [ChainSolver; 2],
    products: [ChainPairProduct; 2],
    /// Family vector `[y_s, y_a]` of [`FamilySolver::solve_in_place`].
    scratch: Vec<f64>,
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
        let transform = FamilyTransform::of(families);
        Ok(FamilySolver {
            transform,
            solvers: [solver_s, solver_a],
            products: [product_s, product_a],
            scratch: vec![0.0; 2 * transform.family_dof_count()],
        })
    }

    /// Number of physical DOFs.
    pub fn dof_count(&self) -> usize {
        self.transform.dof_count()
    }

    /// The map between the physical DOFs and the family vectors.
    pub fn transform(&self) -> FamilyTransform {
        self.transform
    }

    /// `y' = M' p' + C' q'` of both families (overwrites `y'`), all three family vectors
    /// `[x_s, x_a]` (`2 (2 N + S)` long): with `p' = T p`, `q' = T q` this is `T^-T (M p + C q)`
    /// of the physical model (module docs). Allocation-free.
    pub fn family_product(&self, p: &[f64], q: &[f64], y: &mut [f64]) {
        let n = self.transform.family_dof_count();
        let (ys, ya) = y.split_at_mut(n);
        self.products[0].apply(&p[..n], &q[..n], ys);
        self.products[1].apply(&p[n..], &q[n..], ya);
    }

    /// Solves `K_eff' x' = rhs'` of both families in place on the family vector `[x_s, x_a]`
    /// (`2 (2 N + S)` long). Without roll the antisymmetric family's sleeper entries are set
    /// to 0 before and after (its seats are held; the physical model has no such DOF).
    /// Allocation-free.
    pub fn solve_family_in_place(&self, rhs: &mut [f64]) {
        let n = self.transform.family_dof_count();
        let (s, a) = rhs.split_at_mut(n);
        if !self.transform.rolls() {
            a[2 * self.transform.nodes..].fill(0.0);
        }
        self.solvers[0].solve_in_place(s);
        self.solvers[1].solve_in_place(a);
        if !self.transform.rolls() {
            // Not a DOF of the physical model: it stays 0 in the state.
            a[2 * self.transform.nodes..].fill(0.0);
        }
    }

    /// Solves `K_eff x = rhs` of the physical model in place (set-up: the responses of the
    /// contacts). Allocation-free.
    pub fn solve_in_place(&mut self, rhs: &mut [f64]) {
        let t = self.transform;
        let mut y = std::mem::take(&mut self.scratch);
        {
            let (ys, ya) = y.split_at_mut(t.family_dof_count());
            t.forward(rhs, ys, ya, true);
        }
        self.solve_family_in_place(&mut y);
        let (ys, ya) = y.split_at(t.family_dof_count());
        t.backward(ys, ya, rhs, true);
        self.scratch = y;
    }

    /// Chooses the kernels of both chains ([`ChainSolver::set_fma`]).
    pub fn set_fma(&mut self, fma: bool) {
        for s in &mut self.solvers {
            s.set_fma(fma);
        }
        for p in &mut self.products {
            p.set_fma(fma);
        }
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

    /// True when the sleepers roll (the physical model has roll DOFs).
    pub fn rolls(&self) -> bool {
        self.roll_scale > 0.0
    }

    /// Adds the load `value` [N, N m] of physical DOF `dof` to the family vectors `s`, `a` as
    /// `T^-T` maps it: a rail DOF's `value / sqrt 2` to both families (with the sign of the
    /// right rail in the antisymmetric one), a bounce's `value / sqrt 2` to the symmetric
    /// family, a roll moment's `value / (sqrt 2 a)` to the antisymmetric one.
    #[inline(always)]
    pub fn add_load(&self, dof: usize, value: f64, s: &mut [f64], a: &mut [f64]) {
        let rail = 2 * self.nodes;
        if dof < rail {
            s[dof] += H * value;
            a[dof] += H * value;
        } else if dof < 2 * rail {
            s[dof - rail] += H * value;
            a[dof - rail] -= H * value;
        } else if dof < 2 * rail + self.sleepers {
            s[dof - rail] += H * value;
        } else {
            a[dof - rail - self.sleepers] += (1.0 / self.roll_scale) * value;
        }
    }

    /// Physical component `dof` of `x = T^-1 x'` from the family vectors `s`, `a` (one entry of
    /// [`FamilyTransform::backward`] with `inverse`).
    #[inline(always)]
    pub fn physical_component(&self, s: &[f64], a: &[f64], dof: usize) -> f64 {
        let rail = 2 * self.nodes;
        if dof < rail {
            H * (s[dof] + a[dof])
        } else if dof < 2 * rail {
            H * (s[dof - rail] - a[dof - rail])
        } else if dof < 2 * rail + self.sleepers {
            H * s[dof - rail]
        } else {
            (1.0 / self.roll_scale) * a[dof - rail - self.sleepers]
        }
    }

    /// Entry `family_dof` of both family vectors of `x' = T x` (one entry of
    /// [`FamilyTransform::forward`] without `inverse_transpose`): `(symmetric, antisymmetric)`.
    #[inline(always)]
    pub fn family_components(&self, x: &[f64], family_dof: usize) -> (f64, f64) {
        let rail = 2 * self.nodes;
        if family_dof < rail {
            let (l, r) = (x[family_dof], x[rail + family_dof]);
            (H * (l + r), H * (l - r))
        } else {
            let bounce = std::f64::consts::SQRT_2 * x[rail + family_dof];
            let roll = if self.rolls() {
                self.roll_scale * x[rail + self.sleepers + family_dof]
            } else {
                0.0
            };
            (bounce, roll)
        }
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

#[cfg(test)]
#[path = "families_tests.rs"]
mod tests;
