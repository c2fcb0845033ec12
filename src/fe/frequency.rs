//! Frequency-domain solve of the same assembled semi-discrete model: with time dependence
//! `exp(+i w t)` the displacement amplitudes satisfy `(K - w^2 M + i w C) U = F`. The complex
//! dynamic stiffness is symmetric but not Hermitian, so it is factored with faer's sparse LU
//! (`sp_lu`); a Cholesky would be an `L L^H` factorisation of the wrong matrix. The symbolic LU is
//! computed once and reused over a frequency sweep.
//!
//! Used to check receptances of the finite-element track against the Floquet solver, and to
//! separate time-step error from mesh error: Newmark's trapezoidal rule reproduces this
//! receptance at the warped frequency `w_d = (2 / dt) tan(w dt / 2)`
//! (`docs/models/physics.md`, "Time domain: facts worth knowing").
//!
//! A viscoelastic pad adds its Maxwell branches, `sum k_i i w tau_i / (1 + i w tau_i)`, between
//! the rail and sleeper DOFs of every pad (the long-term spring and the dashpot are in `K` and
//! `C`): the same Prony series that the time domain integrates ([`crate::fe::pad_branches`]).

use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Lu, SymbolicLu};
use faer::sparse::{SparseColMat, Triplet};
use faer::Mat;
use num_complex::Complex64 as C64;

use crate::error::{Error, Result};
use crate::fe::assemble::TrackModel;
use crate::fe::loads::consistent_load;

/// Frequency-domain solver of a [`TrackModel`], with its symbolic LU kept for sweeps.
pub struct FrequencyResponse<'a> {
    model: &'a TrackModel,
    /// Union pattern of M, C, K as (row, col) pairs, in a fixed order.
    pattern: Vec<(usize, usize)>,
    /// Values of K, M, C on `pattern`.
    stiffness: Vec<f64>,
    mass: Vec<f64>,
    damping: Vec<f64>,
    /// For the Maxwell branches: each pad's entries `g g^T` of its compression `d = g . u`
    /// ([`TrackModel::pad_couplings`]) as (position in `pattern`, `g_i g_j`).
    pad_entries: Vec<Vec<(usize, f64)>>,
    symbolic: Option<SymbolicLu<usize>>,
}

impl<'a> FrequencyResponse<'a> {
    /// Prepares the solver of `model` (no factorisation yet).
    pub fn new(model: &'a TrackModel) -> Self {
        let mut entries: std::collections::BTreeMap<(usize, usize), [f64; 3]> = Default::default();
        for (k, matrix) in [&model.stiffness, &model.mass, &model.damping]
            .iter()
            .enumerate()
        {
            for (i, j, &v) in matrix.triplet_iter() {
                entries.entry((j, i)).or_insert([0.0; 3])[k] += v;
            }
        }
        let mut pattern = Vec::with_capacity(entries.len());
        let (mut stiffness, mut mass, mut damping) = (Vec::new(), Vec::new(), Vec::new());
        for ((j, i), [k, m, c]) in entries {
            pattern.push((i, j));
            stiffness.push(k);
            mass.push(m);
            damping.push(c);
        }
        let position = |i: usize, j: usize| {
            pattern
                .binary_search_by_key(&(j, i), |&(r, c)| (c, r))
                .expect("a pad's spring is in the pattern")
        };
        let pad_entries = if model.pad.series().branches.is_empty() {
            Vec::new()
        } else {
            model
                .pad_couplings()
                .iter()
                .map(|g| {
                    g.iter()
                        .flat_map(|&(i, gi)| {
                            g.iter().map(move |&(j, gj)| (position(i, j), gi * gj))
                        })
                        .collect()
                })
                .collect()
        };
        FrequencyResponse {
            model,
            pattern,
            stiffness,
            mass,
            damping,
            pad_entries,
            symbolic: None,
        }
    }

    /// Factors the dynamic stiffness `K - w^2 M + i w C` at `frequency` [Hz].
    fn factor(&mut self, frequency: f64) -> Result<Lu<usize, C64>> {
        let omega = 2.0 * std::f64::consts::PI * frequency;
        let mut values: Vec<C64> = (0..self.pattern.len())
            .map(|k| {
                C64::new(
                    self.stiffness[k] - omega * omega * self.mass[k],
                    omega * self.damping[k],
                )
            })
            .collect();
        let series = self.model.pad.series();
        let branches: C64 = series
            .branches
            .iter()
            .map(|b| {
                let x = C64::new(0.0, omega * b.relaxation_time);
                b.stiffness * x / (1.0 + x)
            })
            .sum();
        for entries in &self.pad_entries {
            for &(k, g) in entries {
                values[k] += branches * g;
            }
        }
        let triplets: Vec<Triplet<usize, usize, C64>> = self
            .pattern
            .iter()
            .zip(&values)
            .map(|(&(i, j), &v)| Triplet::new(i, j, v))
            .collect();
        let n = self.model.dof_count();
        let matrix = SparseColMat::<usize, C64>::try_new_from_triplets(n, n, &triplets)
            .map_err(|e| Error::Numerical(format!("dynamic stiffness assembly: {e:?}")))?;
        if self.symbolic.is_none() {
            self.symbolic = Some(
                SymbolicLu::try_new(matrix.symbolic())
                    .map_err(|e| Error::Numerical(format!("symbolic LU: {e:?}")))?,
            );
        }
        let symbolic = self.symbolic.clone().expect("set above");
        Lu::try_new_with_symbolic(symbolic, matrix.as_ref()).map_err(|e| {
            Error::Numerical(format!(
                "LU of the dynamic stiffness at {frequency} Hz failed (singular?): {e:?}"
            ))
        })
    }

    /// Complex displacement amplitudes [m, rad] of every DOF under a unit point force at
    /// `force_x` [m] at `frequency` [Hz] (`frequency = 0` is the static solution); on two
    /// rails the force is on the left rail.
    pub fn response(&mut self, frequency: f64, force_x: f64) -> Result<Vec<C64>> {
        let (dofs, weights) = consistent_load(&self.model.mesh, &self.model.section, force_x)?;
        let load: Vec<(usize, f64)> = dofs.into_iter().zip(weights).collect();
        self.response_to(frequency, &load)
    }

    /// Complex displacement amplitudes [m, rad] of every DOF under the nodal load `load`
    /// (`(DOF, value [N, N m])` pairs, summed where a DOF repeats) at `frequency` [Hz]: e.g.
    /// a point force on the right rail of a two-rail model.
    pub fn response_to(&mut self, frequency: f64, load: &[(usize, f64)]) -> Result<Vec<C64>> {
        if !(frequency.is_finite() && frequency >= 0.0) {
            return Err(Error::invalid(
                "frequency",
                frequency,
                "must be a finite number >= 0 [Hz]",
            ));
        }
        let n = self.model.dof_count();
        if let Some(&(dof, _)) = load.iter().find(|(dof, _)| *dof >= n) {
            return Err(Error::Numerical(format!(
                "load on DOF {dof}; the model has {n}"
            )));
        }
        let lu = self.factor(frequency)?;
        let mut rhs = Mat::<C64>::zeros(n, 1);
        for &(dof, value) in load {
            rhs[(dof, 0)] += C64::new(value, 0.0);
        }
        let x = lu.solve(&rhs);
        Ok((0..n).map(|i| x[(i, 0)]).collect())
    }

    /// Transfer receptance `w(response_x) / F(force_x)` [m/N] of the finite-element model at
    /// `frequency` [Hz], rail deflection interpolated with the element shape functions.
    pub fn receptance(&mut self, frequency: f64, force_x: f64, response_x: f64) -> Result<C64> {
        let u = self.response(frequency, force_x)?;
        let (dofs, weights) = consistent_load(&self.model.mesh, &self.model.section, response_x)?;
        Ok((0..4).map(|k| u[dofs[k]] * weights[k]).sum())
    }
}

/// Receptances of a finite-element track over a frequency sweep (see
/// [`fe_receptance_sweep`]).
#[derive(Debug, Clone, PartialEq)]
pub struct FeReceptanceSweep {
    /// Frequencies [Hz].
    pub frequency_hz: Vec<f64>,
    /// Rail receptance `w(response_x) / F(force_x)` [m/N].
    pub rail: Vec<C64>,
    /// Receptance of the sleeper `sleeper` [m/N].
    pub sleeper: Vec<C64>,
}

/// The receptance of `model` (a finite, absorbing-ended track, possibly non-uniform) by a
/// direct solve at each frequency of `frequencies_hz`: rail deflection at `response_x` [m] and
/// displacement of sleeper `sleeper` (mesh index) per unit force at `force_x` [m].
pub fn fe_receptance_sweep(
    model: &TrackModel,
    frequencies_hz: &[f64],
    force_x: f64,
    response_x: f64,
    sleeper: usize,
) -> Result<FeReceptanceSweep> {
    let mesh = &model.mesh;
    if !mesh.contains(force_x) {
        return Err(Error::invalid(
            "force position",
            force_x,
            &format!(
                "must lie on the meshed track [{}, {}] m",
                mesh.start(),
                mesh.end()
            ),
        ));
    }
    if !mesh.contains(response_x) {
        return Err(Error::invalid(
            "response position",
            response_x,
            &format!(
                "must lie on the meshed track [{}, {}] m",
                mesh.start(),
                mesh.end()
            ),
        ));
    }
    let (dofs, weights) = consistent_load(mesh, &model.section, response_x)?;
    // The seat under the loaded rail: the sleeper's displacement (one rail), or on two rails
    // (force on the left rail) its bounce plus `a` times its roll.
    let sleeper_dof = model.bounce_dof(sleeper);
    let seat_roll = model
        .roll_dof(sleeper)
        .zip(model.two_rails.as_ref().map(|t| t.half_seat_distance));
    let mut solver = FrequencyResponse::new(model);
    let mut rail = Vec::with_capacity(frequencies_hz.len());
    let mut sleepers = Vec::with_capacity(frequencies_hz.len());
    for &f in frequencies_hz {
        let u = solver.response(f, force_x)?;
        rail.push((0..4).map(|k| u[dofs[k]] * weights[k]).sum());
        sleepers.push(u[sleeper_dof] + seat_roll.map_or(C64::new(0.0, 0.0), |(t, a)| a * u[t]));
    }
    Ok(FeReceptanceSweep {
        frequency_hz: frequencies_hz.to_vec(),
        rail,
        sleeper: sleepers,
    })
}
