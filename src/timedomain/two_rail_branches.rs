//! The Maxwell branches of a viscoelastic pad on a two-rail track (issue 8 with
//! `docs/models/pads.md`).
//!
//! Each pad's compression is `d_left = w_left - (z + a theta)`, `d_right = w_right - (z - a
//! theta)`, which involves the sleeper's roll, so it is no (rail, sleeper) pair of DOFs. In the
//! family coordinates of [`crate::newmark::families`] (`x' = T x`) it is: the symmetric family's
//! pad compresses by `w_s - z' = (d_left + d_right) / sqrt 2`, the antisymmetric family's by
//! `w_a - theta' = (d_left - d_right) / sqrt 2` (by `w_a` alone on a sleeper that cannot roll:
//! its seat is fixed), and the pad energy `k (d_left^2 + d_right^2) / 2` is `k (d_s^2 + d_a^2) /
//! 2`. The branch law is linear and the same for every pad, so the branch forces transform
//! alike: the one-rail [`PadBranches`] of each family's model, run on the family vectors, carry
//! the branch forces exactly, and the physical pads' are `f_left = (f_s + f_a) / sqrt 2`,
//! `f_right = (f_s - f_a) / sqrt 2`. Their history enters the families' right-hand side
//! directly (or, for the faer reference, the physical one as `T^T h'`), their instantaneous
//! stiffness the family chains' effective stiffness (a fixed seat's on the rail DOF alone) and,
//! for the contacts, the physical stiffness pad by pad; they read the pads' DOFs of the state
//! in either coordinates. Allocation-free steps.

use nalgebra_sparse::{CooMatrix, CscMatrix};

use crate::error::{Error, Result};
use crate::fe::assemble::TrackModel;
use crate::fe::compact::AssembledMatrix;
use crate::fe::pad_branches::PadBranches;
use crate::fe::two_rails::{FamilyModels, Matrices};
use crate::linalg::{copy_into, restore_into};
use crate::newmark::{FamilyTransform, LoadVector, PhysicalState};
use crate::pad::Prony;
use crate::timedomain::state::FamilyBranchState;

/// `1 / sqrt 2`.
const H: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// The branch state of every pad of a two-rail track (module docs).
#[derive(Debug, Clone)]
pub struct FamilyPadBranches {
    transform: FamilyTransform,
    /// The branches of the symmetric and the antisymmetric family's pads (one-rail DOFs).
    branches: [PadBranches; 2],
    /// True when the antisymmetric family's seats are fixed (sleepers that cannot roll).
    fixed_antisymmetric_seat: bool,
    /// Pads' (rail, sleeper) DOFs of the one-rail family models.
    pads: Vec<(usize, usize)>,
    /// Family vectors (`2 N + S` each).
    family: [Vec<f64>; 2],
    /// Physical pads' branch forces [N]: the left rail's pads, then the right rail's.
    forces: Vec<f64>,
}

impl FamilyPadBranches {
    /// The branches of the pads of the two-rail `model`, each with the Prony series `series`,
    /// for time step `time_step` [s]; `None` without branches (a Kelvin-Voigt pad). Errors on a
    /// one-rail model.
    pub fn new(model: &TrackModel, series: &Prony, time_step: f64) -> Result<Option<Self>> {
        if series.branches.is_empty() {
            return Ok(None);
        }
        let two = model.two_rails.as_ref().ok_or_else(|| {
            Error::Numerical("the two-rail pad branches of a one-rail model".into())
        })?;
        let pads = model.pad_dofs();
        let transform = FamilyTransform::of(&two.families);
        let n = transform.family_dof_count();
        let sleepers = pads.len();
        Ok(Some(FamilyPadBranches {
            transform,
            branches: std::array::from_fn(|_| PadBranches::new(&pads, |_| series, time_step)),
            fixed_antisymmetric_seat: !two.families.roll,
            pads,
            family: std::array::from_fn(|_| vec![0.0; n]),
            forces: vec![0.0; 2 * sleepers],
        }))
    }

    /// `families` with every pad's instantaneous branch stiffness `k_b` added to the family
    /// stiffness matrices (between the rail and sleeper DOFs; on the rail DOF alone for the
    /// antisymmetric family's fixed seats): what the effective stiffness is formed from.
    pub fn instantaneous_families(&self, families: &FamilyModels) -> FamilyModels {
        let add = |m: &Matrices, family: usize, fixed_seat: bool| {
            let csc = &m.stiffness;
            let n = csc.nrows();
            let mut coo = CooMatrix::new(n, n);
            for (i, j, &v) in csc.triplet_iter() {
                coo.push(i, j, v);
            }
            for (p, &(r, s)) in self.pads.iter().enumerate() {
                let k = self.branches[family].instantaneous(p);
                coo.push(r, r, k);
                if !fixed_seat {
                    coo.push(s, s, k);
                    coo.push(r, s, -k);
                    coo.push(s, r, -k);
                }
            }
            Matrices {
                stiffness: crate::linalg::symmetrized(&CscMatrix::from(&coo)),
                ..m.clone()
            }
        };
        FamilyModels {
            symmetric: add(&families.symmetric, 0, false),
            antisymmetric: add(&families.antisymmetric, 1, self.fixed_antisymmetric_seat),
            ..families.clone()
        }
    }

    /// The physical two-rail stiffness of `model` plus every physical pad's instantaneous
    /// branch stiffness `k_b g g^T` [N/m, N/rad, N m/rad] (`g` the pad's compression `w - (z +- a
    /// theta)`, [`TrackModel::pad_couplings`]). Its effective stiffness is `T^T` of the family
    /// chains' with [`FamilyPadBranches::instantaneous_families`] (the pad energy
    /// `k (d_left^2 + d_right^2) / 2 = k (d_s^2 + d_a^2) / 2`), equal to round-off: the matrix the
    /// contacts' flexibility is formed from, so that the wheels see the pads as the integrator
    /// does.
    pub fn instantaneous_physical(&self, model: &TrackModel) -> AssembledMatrix {
        let csc: &CscMatrix<f64> = &model.stiffness;
        let n = csc.nrows();
        let mut coo = CooMatrix::new(n, n);
        for (i, j, &v) in csc.triplet_iter() {
            coo.push(i, j, v);
        }
        let sleepers = self.pads.len();
        for (p, g) in model.pad_couplings().iter().enumerate() {
            // The same law under every pad, so each physical pad's branches are the families'.
            let k = self.branches[0].instantaneous(p % sleepers);
            for &(i, ci) in g {
                for &(j, cj) in g {
                    coo.push(i, j, k * ci * cj);
                }
            }
        }
        AssembledMatrix::from(crate::linalg::symmetrized(&CscMatrix::from(&coo)))
    }

    /// Relaxed branches (`f_i = 0`) at the physical displacement `displacement` [m, rad].
    pub fn reset(&mut self, displacement: &[f64]) {
        let [s, a] = &mut self.family;
        self.transform.forward(displacement, s, a, false);
        for (b, x) in self.branches.iter_mut().zip(&self.family) {
            b.reset(x);
        }
        self.forces.fill(0.0);
    }

    /// Adds the branches' history `-h` to the right-hand side `rhs` [N, N m] of the next step:
    /// straight into the family vectors when the step is solved by families, else as `T^T` of
    /// the families' to the physical vector. Allocation-free.
    pub fn add_history(&mut self, rhs: &mut LoadVector<'_>) {
        if let Some((s, a)) = rhs.families_mut() {
            self.branches[0].add_history(s);
            self.branches[1].add_history(a);
            return;
        }
        let Some(rhs) = rhs.physical_mut() else {
            return;
        };
        for (b, x) in self.branches.iter().zip(&mut self.family) {
            x.fill(0.0);
            b.add_history(&mut x[..]);
        }
        let [s, a] = &self.family;
        // `T^T h'` is added to rhs: rhs holds the loads already.
        let rail = s.len() - self.pads.len();
        let (left, rest) = rhs.split_at_mut(rail);
        let (right, sleepers) = rest.split_at_mut(rail);
        for (((l, r), s), a) in left.iter_mut().zip(right).zip(&s[..rail]).zip(&a[..rail]) {
            *l += H * (s + a);
            *r += H * (s - a);
        }
        let (bounce, roll) = sleepers.split_at_mut(self.pads.len());
        for (z, h) in bounce.iter_mut().zip(&s[rail..]) {
            *z += std::f64::consts::SQRT_2 * h;
        }
        let roll_scale = self.transform.roll_scale();
        for (t, h) in roll.iter_mut().zip(&a[rail..]) {
            *t += roll_scale * h;
        }
    }

    /// Copies the evolving state (both families' branches, the pads' family vectors, the
    /// physical branch forces) into `into` (allocation-free once `into` has the lengths): for
    /// a checkpoint of the run.
    pub fn save_state(&self, into: &mut FamilyBranchState) {
        for (b, s) in self.branches.iter().zip(into.branches.iter_mut()) {
            b.save_state(s);
        }
        for (f, s) in self.family.iter().zip(into.family.iter_mut()) {
            copy_into(s, f);
        }
        copy_into(&mut into.forces, &self.forces);
    }

    /// Sets the state saved by [`FamilyPadBranches::save_state`] of the same pads; errors when
    /// a vector's length is not theirs.
    pub fn restore_state(&mut self, from: &FamilyBranchState) -> Result<()> {
        for (b, s) in self.branches.iter_mut().zip(&from.branches) {
            b.restore_state(s)?;
        }
        for (f, s) in self.family.iter_mut().zip(&from.family) {
            restore_into(f, s, "family pad vectors")?;
        }
        restore_into(&mut self.forces, &from.forces, "two-rail pad branch forces")
    }

    /// Advances every branch force to the new displacement of `state` (the step just solved).
    /// Allocation-free.
    pub fn update(&mut self, state: &PhysicalState<'_>) {
        let [s, a] = &mut self.family;
        // Only the pads' DOFs of the family vectors are read.
        for &(r, z) in &self.pads {
            for dof in [r, z] {
                (s[dof], a[dof]) = state.family_components(&self.transform, dof);
            }
        }
        for (b, x) in self.branches.iter_mut().zip(&self.family) {
            b.update(x);
        }
        let sleepers = self.pads.len();
        let (left, right) = self.forces.split_at_mut(sleepers);
        for (p, (l, r)) in left.iter_mut().zip(right).enumerate() {
            let (fs, fa) = (self.branches[0].force(p), self.branches[1].force(p));
            *l = H * (fs + fa);
            *r = H * (fs - fa);
        }
    }

    /// The sum of the branch forces of the physical pad of sleeper `sleeper` on rail `rail`
    /// (0 left, 1 right) [N], positive in compression.
    pub fn force(&self, rail: usize, sleeper: usize) -> f64 {
        self.forces[rail * self.pads.len() + sleeper]
    }

    /// The branch forces of every physical pad [N]: the left rail's pads, then the right
    /// rail's (the order of [`TrackModel::pad_couplings`]).
    pub fn forces(&self) -> &[f64] {
        &self.forces
    }
}
