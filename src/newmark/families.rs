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
//! ([`ChainSolver`]). Since `T^-T T^T = I`, the right-hand side of a step never needs to be
//! physical: the integrator keeps the combined vectors `p' = T p`, `q' = T q` in family
//! coordinates, the products' output is the families' right-hand side directly, the loads are
//! added to it through `T^-T` DOF by DOF ([`FamilyTransform::add_load`], behind
//! [`crate::newmark::LoadVector`]), and the physical displacement `u = T^-1 u'` is formed in
//! the state update's pass, which also carries the transforms of `p`, `q` in registers (a step
//! split for local nonlinearities, [`crate::newmark::Newmark::predict`], forms it right after
//! the solve instead, for the contacts to read and correct). Velocity, acceleration and
//! displacement stay physical for every reader (probes, envelopes, contacts). Exact:
//! the tests compare the history with faer's Cholesky of the full physical effective stiffness
//! to 1e-10. Allocation-free steps.

use super::{advance_dof, effective_stiffness};
use crate::error::{Error, Result};
use crate::fe::two_rails::FamilyModels;
use crate::linalg::kernels::MultiplyAdd;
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
    /// to 0 first (its seats are held; the physical model has no such DOF). Allocation-free.
    pub fn solve_family_in_place(&self, rhs: &mut [f64]) {
        let n = self.transform.family_dof_count();
        let (s, a) = rhs.split_at_mut(n);
        if !self.transform.rolls() {
            a[2 * self.transform.nodes..].fill(0.0);
        }
        self.solvers[0].solve_in_place(s);
        self.solvers[1].solve_in_place(a);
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

/// The state of a Newmark step on a two-rail track solved by its families: the physical
/// displacement, velocity and acceleration, and the combined vectors in family coordinates.
pub(super) struct FamilyState<'a> {
    /// `u_{n+1}`, physical; formed here from `solution` when that is given.
    pub displacement: &'a mut [f64],
    /// The families' solution `u' = T u_{n+1}`, `[u_s, u_a]`, when the physical displacement is
    /// still to be formed (`None`: `displacement` holds it already).
    pub solution: Option<&'a [f64]>,
    pub velocity: &'a mut [f64],
    pub acceleration: &'a mut [f64],
    /// `p' = T p`, `[p_s, p_a]`.
    pub combined_mass: &'a mut [f64],
    /// `q' = T q`, `[q_s, q_a]`.
    pub combined_damping: &'a mut [f64],
}

/// The Newmark state update ([`advance_dof`], DOF by DOF) of a two-rail track whose combined
/// vectors are kept in family coordinates: each pair of rail DOFs (left, right) and each
/// sleeper reads its physical `p_n` from `p'` (`T^-1`), updates its physical velocity and
/// acceleration, and writes the new `p`, `q` back as `T p`, `T q`; with a family `solution` it
/// also forms the physical displacement `u = T^-1 u'` on the way. One pass, with the
/// transforms in registers.
#[inline(always)]
pub(super) fn update_families<A: MultiplyAdd>(
    transform: &FamilyTransform,
    state: FamilyState<'_>,
    coefficients: [f64; 6],
    dt: f64,
    gamma: f64,
) {
    match state.solution {
        Some(solution) => {
            update_families_from::<A, true>(transform, solution, state, coefficients, dt, gamma)
        }
        None => update_families_from::<A, false>(transform, &[], state, coefficients, dt, gamma),
    }
}

/// [`update_families`], forming the displacement from `solution` when `FORM`.
#[inline(always)]
fn update_families_from<A: MultiplyAdd, const FORM: bool>(
    transform: &FamilyTransform,
    solution: &[f64],
    state: FamilyState<'_>,
    coefficients: [f64; 6],
    dt: f64,
    gamma: f64,
) {
    let rail = 2 * transform.nodes;
    let sleepers = transform.sleepers;
    let n = transform.family_dof_count();
    let (u, v, acc) = (state.displacement, state.velocity, state.acceleration);
    let (us, ua) = if FORM {
        solution.split_at(n)
    } else {
        (&[][..], &[][..])
    };
    let (ps, pa) = state.combined_mass.split_at_mut(n);
    let (qs, qa) = state.combined_damping.split_at_mut(n);
    let (ul, rest) = u.split_at_mut(rail);
    let (ur, u_sleeper) = rest.split_at_mut(rail);
    let (vl, rest) = v.split_at_mut(rail);
    let (vr, v_sleeper) = rest.split_at_mut(rail);
    let (al, rest) = acc.split_at_mut(rail);
    let (ar, a_sleeper) = rest.split_at_mut(rail);
    let (ps_rail, ps_sleeper) = ps.split_at_mut(rail);
    let (pa_rail, pa_sleeper) = pa.split_at_mut(rail);
    let (qs_rail, qs_sleeper) = qs.split_at_mut(rail);
    let (qa_rail, qa_sleeper) = qa.split_at_mut(rail);
    let (ur, vr, ar) = (&mut ur[..rail], &mut vr[..rail], &mut ar[..rail]);
    let (pa_rail, qs_rail, qa_rail) = (
        &mut pa_rail[..rail],
        &mut qs_rail[..rail],
        &mut qa_rail[..rail],
    );
    let (us_rail, ua_rail) = if FORM {
        (&us[..rail], &ua[..rail])
    } else {
        (&[][..], &[][..])
    };
    for i in 0..rail {
        if FORM {
            let (s, d) = (us_rail[i], ua_rail[i]);
            ul[i] = H * (s + d);
            ur[i] = H * (s - d);
        }
        let (s, d) = (ps_rail[i], pa_rail[i]);
        let (vl1, al1, pl1, ql1) =
            advance_dof::<A>(ul[i], vl[i], al[i], H * (s + d), coefficients, dt, gamma);
        let (vr1, ar1, pr1, qr1) =
            advance_dof::<A>(ur[i], vr[i], ar[i], H * (s - d), coefficients, dt, gamma);
        vl[i] = vl1;
        al[i] = al1;
        vr[i] = vr1;
        ar[i] = ar1;
        ps_rail[i] = H * (pl1 + pr1);
        pa_rail[i] = H * (pl1 - pr1);
        qs_rail[i] = H * (ql1 + qr1);
        qa_rail[i] = H * (ql1 - qr1);
    }
    let (u_bounce, u_roll) = u_sleeper.split_at_mut(sleepers);
    let (v_bounce, v_roll) = v_sleeper.split_at_mut(sleepers);
    let (a_bounce, a_roll) = a_sleeper.split_at_mut(sleepers);
    let root2 = std::f64::consts::SQRT_2;
    for j in 0..sleepers {
        if FORM {
            u_bounce[j] = H * us[rail + j];
        }
        let (v1, a1, p1, q1) = advance_dof::<A>(
            u_bounce[j],
            v_bounce[j],
            a_bounce[j],
            H * ps_sleeper[j],
            coefficients,
            dt,
            gamma,
        );
        v_bounce[j] = v1;
        a_bounce[j] = a1;
        ps_sleeper[j] = root2 * p1;
        qs_sleeper[j] = root2 * q1;
    }
    if transform.rolls() {
        let (scale, inverse) = (transform.roll_scale, 1.0 / transform.roll_scale);
        for j in 0..sleepers {
            if FORM {
                u_roll[j] = inverse * ua[rail + j];
            }
            let (v1, a1, p1, q1) = advance_dof::<A>(
                u_roll[j],
                v_roll[j],
                a_roll[j],
                inverse * pa_sleeper[j],
                coefficients,
                dt,
                gamma,
            );
            v_roll[j] = v1;
            a_roll[j] = a1;
            pa_sleeper[j] = scale * p1;
            qa_sleeper[j] = scale * q1;
        }
    }
}
