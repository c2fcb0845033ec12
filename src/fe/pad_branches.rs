//! The rail pad in the time domain: its law as a Prony series (`k_inf`, a parallel dashpot `c`
//! and Maxwell branches `k_i`, `tau_i`), and the branch forces as internal forces of the
//! Newmark step (`docs/models/pads.md`, "Laws that work the same way in both solvers").
//!
//! [`TimeDomainPad`] is the pad as a run integrates it: a Maxwell or Kelvin-Voigt pad is its own
//! Prony series (at its temperature, `tau_i -> a_T tau_i`, and preload, every stiffness scaled by
//! `k_t(F) / k_t(F_ref)`); a fractional-Zener or tabulated pad is carried by a Prony series fitted
//! over the run's band ([`run_band_hz`]) by non-negative least squares
//! ([`crate::pad::prony::fit`]), whose error (largest relative `|k*|` error and phase error over
//! the band) the run reports and records.
//!
//! [`PadBranches`] is the state of the branches: one force `f_i` per branch of every pad, advanced
//! with the trapezoidal rule (consistent with Newmark's average acceleration),
//!
//! ```text
//! f_i(n+1) = a_i f_i(n) + b_i k_i (d(n+1) - d(n)),
//! a_i = (2 tau_i - dt) / (2 tau_i + dt),   b_i = 2 tau_i / (2 tau_i + dt),
//! ```
//!
//! with `d = u_rail - u_sleeper` the pad's compression. The sum of the branch forces is therefore
//! `k_b d(n+1) + h(n)` with the constant instantaneous branch stiffness `k_b = sum b_i k_i` and
//! the history `h(n) = sum a_i f_i(n) - k_b d(n)`: `k_b` enters the effective stiffness (factored
//! once, [`PadBranches::instantaneous_stiffness`]), `-h(n)` the right-hand side of each step
//! ([`PadBranches::add_history`]). The trapezoidal rule maps `s` to `(2 / dt)(z - 1)/(z + 1)`, so a
//! branch's discrete transfer function is exactly `k_i i w_d tau_i / (1 + i w_d tau_i)` at the
//! warped frequency `w_d = (2 / dt) tan(w dt / 2)`: the FFT receptance of a run equals the
//! semi-discrete frequency-domain receptance there ([`crate::fe::FrequencyResponse`]), exactly.
//! (The exponential integrator `a_i = exp(-dt / tau_i)` of some FE codes is not exact there.)
//! `dt < 2 tau_min` keeps `a_i > 0`; a faster branch makes the force change sign every step (a
//! warning).
//!
//! Branch forces start at zero: the pads are relaxed at t = 0 (at rest, or under loads that have
//! stood for ever, the static start from the long-term stiffness `k_inf`). A pad linearised
//! about its static state ([`crate::timedomain::pad_preload`]) also carries a constant static
//! offset ([`PadBranches::set_static_offset`]), the part of its static force its scaled spring
//! does not carry, which enters the right-hand side with the history.

use nalgebra_sparse::{CooMatrix, CscMatrix};

use crate::error::{Error, Result};
use crate::fe::compact::AssembledMatrix;
use crate::fe::pad_rail::PadRail;
use crate::linalg::LoadSink;
use crate::pad::{FitOptions, Pad, PadLaw, Prony, PronyFit};
use crate::warning::Warning;

/// The band [Hz] a run with time step `time_step` [s] and duration `duration` [s] needs a fitted
/// pad law over: from the lowest frequency the record resolves, `1 / duration` (at most a
/// hundredth of the top), to `0.1 / dt`. With the fit's grid reaching half a decade beyond,
/// the shortest fitted relaxation time is `0.503 dt`, so `dt < 2 tau_min` holds (5 kHz at
/// `dt = 2e-5 s`, where Newmark's period error is 3.3 %; the 1 % band ends at `0.0553 / dt`).
pub fn run_band_hz(time_step: f64, duration: f64) -> (f64, f64) {
    let hi = 0.1 / time_step;
    (f64::min(1.0 / duration, hi / 100.0), hi)
}

/// The pad as the time domain integrates it.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeDomainPad {
    /// Its Prony series (at its temperature and preload) and the error against the law.
    pub fit: PronyFit,
    /// The law's name (`[pad] model`).
    pub law: &'static str,
    /// One line saying how the pad is integrated (for the run's output and result file).
    pub note: String,
    /// What is legal but unwise about it (a branch faster than the step, a table extrapolated,
    /// a temperature shift outside the known band).
    pub warnings: Vec<Warning>,
}

impl TimeDomainPad {
    /// The time-domain form of `pad`. `band_hz` [Hz]: the band a fitted law must cover (a run's
    /// [`run_band_hz`]); `None` only for the laws that are their own Prony series (Maxwell and
    /// Kelvin-Voigt). `time_step` [s], when given, is checked against the relaxation times.
    ///
    /// Errors: a hysteretic loss factor (no time-domain model, naming `pad.loss_factor`), a pad
    /// with a static curve but no `[pad.preload] value` (naming `pad.preload.value`), a fitted law
    /// without a band, a table that does not reach the band at all (naming `pad.frequency`).
    pub fn of(pad: &Pad, band_hz: Option<(f64, f64)>, time_step: Option<f64>) -> Result<Self> {
        let loss = pad.hysteretic_loss_factor();
        if loss != 0.0 {
            return Err(Error::invalid(
                "pad.loss_factor",
                loss,
                "a hysteretic loss factor has no time-domain counterpart: a run needs 0 (a \
                 frequency-independent loss is a maxwell or fractional-zener pad there)",
            ));
        }
        if pad.storage_only && !pad.has_constant_storage_stiffness() {
            return Err(Error::invalid(
                "pad.model",
                pad.law.name(),
                "a viscoelastic pad with its loss removed (storage stiffness only, as in band \
                 structures) has no time-domain form: a frequency-dependent stiffness without \
                 loss is not causal",
            ));
        }
        // Every pad about `[pad.preload] value` (its force at rest); a run from the static
        // state rescales each pad about its own static force (`timedomain::pad_preload`).
        let pad = pad.at_preload(None)?;
        let mut warnings = Vec::new();
        let exact = matches!(pad.law, PadLaw::Maxwell(_) | PadLaw::KelvinVoigt { .. });
        let band = match (&pad.law, band_hz) {
            (_, Some(band)) if !exact => fitted_band(&pad, band, &mut warnings)?,
            (_, None) if !exact => {
                return Err(Error::invalid(
                    "pad.model",
                    pad.law.name(),
                    "this law enters the finite-element model as a Prony series fitted over a \
                     run's band, so only `trackdyn run` (and the sweeps) take it; the other \
                     commands on the meshed track (static, fe-receptance) need a maxwell or \
                     kelvin-voigt pad",
                ))
            }
            (_, Some(band)) => band,
            (PadLaw::Maxwell(p), None) => p.relaxation_band_hz().unwrap_or((1.0, 1.0e4)),
            _ => (1.0, 1.0e4),
        };
        let fit = pad.prony_form(band, FitOptions::default())?;
        if let Some(dt) = time_step {
            for (i, b) in fit.series.branches.iter().enumerate() {
                if 2.0 * b.relaxation_time < dt {
                    let a = (2.0 * b.relaxation_time - dt) / (2.0 * b.relaxation_time + dt);
                    let key = if fit.exact {
                        format!("pad.branch[{i}].relaxation_time")
                    } else {
                        format!("fitted branch {i}'s relaxation time")
                    };
                    warnings.push(Warning::FastPadRelaxation(format!(
                        "{key} = {:.4e} s (at the pad's temperature) is shorter than half the \
                         time step ({dt} s / 2): a_i = {a:.3}, so the branch force changes sign \
                         from step to step (the trapezoidal rule rings on relaxations faster \
                         than the step; the response at the warped frequency is still exact); \
                         keep time.step < 2 tau_min = {:.4e} s",
                        b.relaxation_time,
                        2.0 * b.relaxation_time
                    )));
                }
            }
        }
        if let Some(w) = pad.shift_warning(band.0, band.1) {
            warnings.push(Warning::PadTemperatureShift(w));
        }
        let note = if fit.exact {
            format!(
                "pad: {}, integrated as its own Prony series (k_inf = {:.4e} N/m, c = {:.4e} N s/m, \
                 {} Maxwell branches)",
                pad.describe(),
                fit.series.long_term_stiffness,
                fit.series.damping,
                fit.series.branches.len()
            )
        } else {
            format!(
                "pad: {}, integrated as a Prony series fitted over {:.4}-{:.4} Hz (k_inf = \
                 {:.4e} N/m, {} Maxwell branches): fit error |k*| {:.3} %, phase {:.3} deg",
                pad.describe(),
                band.0,
                band.1,
                fit.series.long_term_stiffness,
                fit.series.branches.len(),
                100.0 * fit.error.magnitude,
                fit.error.phase_deg
            )
        };
        Ok(TimeDomainPad {
            fit,
            law: pad.law.name(),
            note,
            warnings,
        })
    }

    /// The Prony series integrated.
    pub fn series(&self) -> &Prony {
        &self.fit.series
    }

    /// True for a fitted law (its error is then reported).
    pub fn is_fitted(&self) -> bool {
        !self.fit.exact
    }
}

/// The band a fitted law is fitted over: the run's band, cut to a table's measured band (at the
/// pad's temperature) with a warning.
fn fitted_band(pad: &Pad, band: (f64, f64), warnings: &mut Vec<Warning>) -> Result<(f64, f64)> {
    let PadLaw::Table(_) = pad.law else {
        return Ok(band);
    };
    let (lo, hi) = pad.known_band_hz().expect("a table has a band");
    let cut = (band.0.max(lo), band.1.min(hi));
    if cut.1 <= cut.0 {
        return Err(Error::invalid(
            "pad.frequency",
            format!("[{lo:.4}, {hi:.4}] Hz (at the pad's temperature)"),
            &format!(
                "the measured table does not reach the run's band {:.4}-{:.4} Hz at all: a \
                 time-domain run needs the law there",
                band.0, band.1
            ),
        ));
    }
    if cut != band {
        warnings.push(Warning::PadTableBand(format!(
            "the measured pad table covers {lo:.4}-{hi:.4} Hz (at the pad's temperature), less \
             than the run's band {:.4}-{:.4} Hz: the Prony series is fitted over {:.4}-{:.4} Hz \
             and outside it is the series' own extrapolation (flat: relaxed below, glassy \
             above), not a measured pad",
            band.0, band.1, cut.0, cut.1
        )));
    }
    Ok(cut)
}

/// The state of every pad's Maxwell branches during a run (module docs): allocation-free steps.
#[derive(Debug, Clone, PartialEq)]
pub struct PadBranches {
    /// Branches per pad.
    branches: usize,
    /// Rail side of each pad: the deflection DOF above it, or a seat of a width's average.
    rail: Vec<PadRail>,
    /// Sleeper DOF of each pad.
    sleeper: Vec<usize>,
    /// `a_i` of each pad's branches [-] (pad-major).
    decay: Vec<f64>,
    /// `b_i k_i` of each pad's branches [N/m] (pad-major).
    gain: Vec<f64>,
    /// `k_b = sum b_i k_i` of each pad [N/m].
    instantaneous: Vec<f64>,
    /// Branch forces `f_i` [N] (pad-major), positive in compression.
    force: Vec<f64>,
    /// Compression `d = u_rail - u_sleeper` of each pad at the last committed step [m].
    compression: Vec<f64>,
    /// Sum of each pad's branch forces and its static offset [N].
    total: Vec<f64>,
    /// Static offset of each pad [N] (0 unless set): the constant part of the pad's force that
    /// its linearised spring does not carry, `F_static - k d_static` of a pad linearised about
    /// its static state ([`crate::timedomain::pad_preload`]).
    offset: Vec<f64>,
}

impl PadBranches {
    /// The branches of the pads `pads` (rail DOF, sleeper DOF), each with the Prony series
    /// `series(pad)`, for time step `time_step` [s]; at rest.
    pub fn new<'a>(
        pads: &[(usize, usize)],
        series: impl Fn(usize) -> &'a Prony,
        time_step: f64,
    ) -> Self {
        let rails: Vec<PadRail> = pads.iter().map(|p| PadRail::Node(p.0)).collect();
        let sleepers: Vec<usize> = pads.iter().map(|p| p.1).collect();
        Self::on_rails(&rails, &sleepers, series, time_step)
    }

    /// As [`PadBranches::new`] for pads whose rail side is `rails[p]` (a point support's
    /// deflection DOF, or a seat of a width's average `(1/b) int w dx`,
    /// [`crate::fe::TrackModel::pad_rail`]) and sleeper DOF `sleepers[p]`: the compression is
    /// then the seat average of `w - z`, and the branch force acts on the seat's DOFs with the
    /// same weights.
    pub fn on_rails<'a>(
        rails: &[PadRail],
        sleepers: &[usize],
        series: impl Fn(usize) -> &'a Prony,
        time_step: f64,
    ) -> Self {
        let pads: Vec<(PadRail, usize)> = rails
            .iter()
            .copied()
            .zip(sleepers.iter().copied())
            .collect();
        let branches = (0..pads.len())
            .map(|p| series(p).branches.len())
            .max()
            .unwrap_or(0);
        let n = pads.len();
        let mut decay = vec![0.0; n * branches];
        let mut gain = vec![0.0; n * branches];
        let mut instantaneous = vec![0.0; n];
        for p in 0..n {
            for (i, b) in series(p).branches.iter().enumerate() {
                let (tau, dt) = (b.relaxation_time, time_step);
                decay[p * branches + i] = (2.0 * tau - dt) / (2.0 * tau + dt);
                gain[p * branches + i] = 2.0 * tau / (2.0 * tau + dt) * b.stiffness;
                instantaneous[p] += gain[p * branches + i];
            }
        }
        PadBranches {
            branches,
            rail: rails.to_vec(),
            sleeper: pads.iter().map(|p| p.1).collect(),
            decay,
            gain,
            instantaneous,
            force: vec![0.0; n * branches],
            compression: vec![0.0; n],
            total: vec![0.0; n],
            offset: Vec::new(),
        }
    }

    /// Sets each pad's static offset `offset[p]` [N] (compression positive, one per pad): a
    /// constant internal force of the pad beside its spring, dashpot and branches, so that a pad
    /// linearised about its static state `(d_s, F_s)` with the spring `k` carries
    /// `F_s + k (d - d_s)` = `k d + (F_s - k d_s)`. It enters the right-hand side of every step
    /// with the history ([`PadBranches::add_history`]), the static load at t = 0
    /// ([`PadBranches::add_static`]) and the pads' forces ([`PadBranches::forces`]).
    pub fn set_static_offset(&mut self, offset: &[f64]) {
        assert_eq!(offset.len(), self.rail.len(), "one offset per pad");
        self.offset = offset.to_vec();
        self.total.copy_from_slice(offset);
    }

    /// Adds the pads' static offsets to the load vector `rhs` [N] of a static solve at t = 0
    /// (`-F_o` on the rail DOF, `+F_o` on the sleeper DOF); nothing without offsets.
    pub fn add_static<S: LoadSink + ?Sized>(&self, rhs: &mut S) {
        for (p, o) in self.offset.iter().enumerate() {
            add_on_rail(rhs, &self.rail[p], -o);
            rhs.add(self.sleeper[p], *o);
        }
    }

    /// True when no pad has a branch (a Kelvin-Voigt pad): the effective stiffness is the
    /// model's own, and only the static offsets, if set, enter the loads and forces.
    pub fn is_empty(&self) -> bool {
        self.branches == 0
    }

    /// Branches per pad.
    pub fn branch_count(&self) -> usize {
        self.branches
    }

    /// Instantaneous branch stiffness `k_b = sum b_i k_i` of pad `pad` [N/m].
    pub fn instantaneous(&self, pad: usize) -> f64 {
        self.instantaneous[pad]
    }

    /// `stiffness` plus every pad's instantaneous branch stiffness `k_b` between its rail and
    /// sleeper DOFs [N/m]: the stiffness the effective matrix is formed from (factored once).
    /// The pattern is unchanged (a pad always has its long-term spring there); a matrix in
    /// chain form stays in chain form.
    pub fn instantaneous_stiffness(&self, stiffness: &AssembledMatrix) -> AssembledMatrix {
        if self.is_empty() {
            return stiffness.clone();
        }
        let nodes: Option<Vec<usize>> = self
            .rail
            .iter()
            .map(|r| match r {
                PadRail::Node(d) => Some(*d),
                PadRail::Seat(..) => None,
            })
            .collect();
        match nodes {
            Some(rail) => with_pad_springs(stiffness, &rail, &self.sleeper, &self.instantaneous),
            None => with_seat_springs(stiffness, &self.rail, &self.sleeper, &self.instantaneous),
        }
    }

    /// Relaxed branches (`f_i = 0`) at the displacement `displacement` [m, rad].
    pub fn reset(&mut self, displacement: &[f64]) {
        self.force.fill(0.0);
        self.total.fill(0.0);
        for (t, o) in self.total.iter_mut().zip(&self.offset) {
            *t = *o;
        }
        for p in 0..self.rail.len() {
            self.compression[p] =
                self.rail[p].value(0, |d| displacement[d]) - displacement[self.sleeper[p]];
        }
    }

    /// Adds `-h(n)` of every pad to the right-hand side `rhs` [N] of the next step (module
    /// docs), with the pad's static offset in `h` ([`PadBranches::set_static_offset`]): `-h`
    /// on the rail DOF, `+h` on the sleeper DOF. Allocation-free.
    #[inline]
    pub fn add_history<S: LoadSink + ?Sized>(&self, rhs: &mut S) {
        let nb = self.branches;
        if nb == 0 {
            self.add_static(rhs);
            return;
        }
        for p in 0..self.rail.len() {
            let decay = &self.decay[p * nb..(p + 1) * nb];
            let force = &self.force[p * nb..(p + 1) * nb];
            let mut h = -self.instantaneous[p] * self.compression[p];
            if let Some(o) = self.offset.get(p) {
                h += o;
            }
            for (a, f) in decay.iter().zip(force) {
                h += a * f;
            }
            add_on_rail(rhs, &self.rail[p], -h);
            rhs.add(self.sleeper[p], h);
        }
    }

    /// Advances every branch force to the new displacement `displacement` [m, rad] (the step
    /// just solved). Allocation-free.
    #[inline]
    pub fn update(&mut self, displacement: &[f64]) {
        let nb = self.branches;
        if nb == 0 {
            return;
        }
        for p in 0..self.rail.len() {
            let d = self.rail[p].value(0, |d| displacement[d]) - displacement[self.sleeper[p]];
            let increment = d - self.compression[p];
            self.compression[p] = d;
            let decay = &self.decay[p * nb..(p + 1) * nb];
            let gain = &self.gain[p * nb..(p + 1) * nb];
            let force = &mut self.force[p * nb..(p + 1) * nb];
            let mut total = self.offset.get(p).copied().unwrap_or(0.0);
            for ((f, a), g) in force.iter_mut().zip(decay).zip(gain) {
                *f = a * *f + g * increment;
                total += *f;
            }
            self.total[p] = total;
        }
    }

    /// Sum of the branch forces of pad `pad` and its static offset [N], positive in
    /// compression (0 without branches and offset).
    pub fn force(&self, pad: usize) -> f64 {
        self.total.get(pad).copied().unwrap_or(0.0)
    }

    /// Sum of the branch forces and the static offset of every pad [N], in the order of the
    /// pads given to [`PadBranches::new`] (zeros without branches and offsets).
    pub fn forces(&self) -> &[f64] {
        &self.total
    }

    /// Copies the evolving state (branch forces, compressions, totals) into `into`
    /// (allocation-free once `into` has the lengths): for a checkpoint of the run.
    pub fn save_state(&self, into: &mut BranchState) {
        use crate::linalg::copy_into;
        copy_into(&mut into.force, &self.force);
        copy_into(&mut into.compression, &self.compression);
        copy_into(&mut into.total, &self.total);
    }

    /// Sets the state saved by [`PadBranches::save_state`] of the same pads; errors when a
    /// vector's length is not theirs.
    pub fn restore_state(&mut self, from: &BranchState) -> crate::error::Result<()> {
        use crate::linalg::restore_into;
        restore_into(&mut self.force, &from.force, "pad branch forces")?;
        restore_into(&mut self.compression, &from.compression, "pad compressions")?;
        restore_into(&mut self.total, &from.total, "pad branch totals")
    }
}

/// `matrix` plus a spring of `values[p]` [N/m] (or a dashpot [N s/m]) between the DOFs
/// `rail[p]` and `sleeper[p]` of every pad `p`: the pattern is unchanged (a pad always has its
/// long-term spring there), and a matrix in chain form stays in chain form.
pub fn with_pad_springs(
    matrix: &AssembledMatrix,
    rail: &[usize],
    sleeper: &[usize],
    values: &[f64],
) -> AssembledMatrix {
    if let Some(chain) = matrix.chain_form() {
        let rail_dofs = 2 * chain.diagonal.len();
        let mut chain = chain.clone();
        let fits = (0..rail.len()).all(|p| {
            let s = sleeper[p].wrapping_sub(rail_dofs);
            s < chain.sleeper_node.len() && 2 * chain.sleeper_node[s] == rail[p]
        });
        if fits {
            for p in 0..rail.len() {
                let (s, k) = (sleeper[p] - rail_dofs, values[p]);
                chain.diagonal[rail[p] / 2][0] += k;
                chain.sleeper_diagonal[s] += k;
                chain.sleeper_coupling[s] -= k;
            }
            return AssembledMatrix::from_chain(chain);
        }
    }
    let csc: &CscMatrix<f64> = matrix;
    let mut coo = coo_of(csc);
    for p in 0..rail.len() {
        let (r, s, k) = (rail[p], sleeper[p], values[p]);
        coo.push(r, r, k);
        coo.push(s, s, k);
        coo.push(r, s, -k);
        coo.push(s, r, -k);
    }
    AssembledMatrix::from(crate::linalg::symmetrized(&CscMatrix::from(&coo)))
}

/// Adds the force `value` [N] on the rail side `rail` of a pad to `rhs` (on a seat: spread
/// with its weights).
#[inline(always)]
fn add_on_rail<S: LoadSink + ?Sized>(rhs: &mut S, rail: &PadRail, value: f64) {
    match rail {
        PadRail::Node(d) => rhs.add(*d, value),
        PadRail::Seat(dofs, weights) => {
            for k in 0..4 {
                rhs.add(dofs[k], value * weights[k]);
            }
        }
    }
}

/// `matrix` plus a spring of `values[p]` [N/m] on the compression `g . u` of every pad `p`
/// (`g`: the rail side `rails[p]`'s weights, `-1` on the sleeper DOF `sleepers[p]`): `k g g^T`.
/// A matrix in chain form with seats stays in chain form (a seat's pad couples its element's
/// four DOFs and its sleeper, as the seat's foundation does).
pub fn with_seat_springs(
    matrix: &AssembledMatrix,
    rails: &[PadRail],
    sleepers: &[usize],
    values: &[f64],
) -> AssembledMatrix {
    let g_of = |p: usize| -> Vec<(usize, f64)> {
        let mut g: Vec<(usize, f64)> = match rails[p] {
            PadRail::Node(d) => vec![(d, 1.0)],
            PadRail::Seat(dofs, w) => dofs.into_iter().zip(w).collect(),
        };
        g.push((sleepers[p], -1.0));
        g
    };
    if let Some(chain) = matrix.chain_form() {
        let rail_dofs = 2 * chain.diagonal.len();
        let fits = chain.has_seats()
            && (0..rails.len()).all(|p| {
                let s = sleepers[p].wrapping_sub(rail_dofs);
                matches!(rails[p], PadRail::Seat(d, _)
                    if s < chain.sleeper_node.len() && d[0] == 2 * chain.sleeper_node[s]
                        && d == [d[0], d[0] + 1, d[0] + 2, d[0] + 3])
            });
        if fits {
            let mut chain = chain.clone();
            for p in 0..rails.len() {
                let PadRail::Seat(dofs, g) = rails[p] else {
                    unreachable!("checked above")
                };
                let (s, k, i) = (sleepers[p] - rail_dofs, values[p], dofs[0] / 2);
                let off = k * g[0] * g[1];
                chain.diagonal[i][0] += k * g[0] * g[0];
                chain.diagonal[i][1] += off;
                chain.diagonal[i][2] += off;
                chain.diagonal[i][3] += k * g[1] * g[1];
                for r in 0..2 {
                    for c in 0..2 {
                        chain.upper[i][2 * r + c] += k * g[r] * g[2 + c];
                    }
                }
                let off = k * g[2] * g[3];
                chain.diagonal[i + 1][0] += k * g[2] * g[2];
                chain.diagonal[i + 1][1] += off;
                chain.diagonal[i + 1][2] += off;
                chain.diagonal[i + 1][3] += k * g[3] * g[3];
                chain.sleeper_diagonal[s] += k;
                chain.sleeper_coupling[s] -= k * g[0];
                for c in 0..3 {
                    chain.seat_coupling[s][c] -= k * g[1 + c];
                }
            }
            return AssembledMatrix::from_chain(chain);
        }
    }
    let csc: &CscMatrix<f64> = matrix;
    let mut coo = coo_of(csc);
    for (p, &k) in values.iter().enumerate() {
        let g = g_of(p);
        for &(i, gi) in &g {
            for &(j, gj) in &g {
                coo.push(i, j, k * gi * gj);
            }
        }
    }
    AssembledMatrix::from(crate::linalg::symmetrized(&CscMatrix::from(&coo)))
}

/// The evolving part of a set of pads' Maxwell branches ([`crate::fe::PadBranches`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BranchState {
    /// Branch forces `f_i` [N] (pad-major), positive in compression.
    pub force: Vec<f64>,
    /// Each pad's compression at the last committed step [m].
    pub compression: Vec<f64>,
    /// Each pad's sum of branch forces and static offset [N].
    pub total: Vec<f64>,
}

/// The entries of `csc` as a coordinate matrix, to which springs are then added.
fn coo_of(csc: &CscMatrix<f64>) -> CooMatrix<f64> {
    let mut coo = CooMatrix::new(csc.nrows(), csc.ncols());
    for (i, j, &v) in csc.triplet_iter() {
        coo.push(i, j, v);
    }
    coo
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pad::MaxwellBranch;

    fn one_branch(k: f64, tau: f64) -> Prony {
        Prony {
            long_term_stiffness: 1.0,
            damping: 0.0,
            branches: vec![MaxwellBranch {
                stiffness: k,
                relaxation_time: tau,
            }],
        }
    }

    /// Under a step compression `d0` held constant, the trapezoidal branch force is
    /// `b k d0 a^n` exactly, and `a^n` is the closed-form relaxation `exp(-t / tau)` of
    /// `k(t) = k exp(-t / tau)` with an error `O((dt / tau)^2)` per unit time.
    #[test]
    fn held_compression_relaxes_as_the_trapezoidal_rule_of_the_relaxation_function() {
        let (k, tau, dt, d0) = (2.0e8, 1.0e-3, 1.0e-5, 1.0e-4);
        let series = one_branch(k, tau);
        let mut b = PadBranches::new(&[(0, 1)], |_| &series, dt);
        b.reset(&[0.0, 0.0]);
        let u = [d0, 0.0];
        b.update(&u);
        let (a, g) = (
            (2.0 * tau - dt) / (2.0 * tau + dt),
            2.0 * tau / (2.0 * tau + dt) * k,
        );
        assert!((b.force(0) - g * d0).abs() < 1e-9 * g * d0);
        for n in 1..=100 {
            b.update(&u);
            let expected = g * d0 * a.powi(n);
            assert!((b.force(0) - expected).abs() < 1e-12 * g * d0, "step {n}");
        }
        // 100 steps = tau after the jump: the decay a^100 is exp(-1) to (dt/tau)^2 / 12 per
        // unit time, relative (8.3e-6 here); the jump itself, which the trapezoidal rule takes
        // as a ramp over one step, starts the force at b k d0 (b = 0.995), not k d0.
        let closed = g * d0 * (-1.0f64).exp();
        assert!(
            (b.force(0) / closed - 1.0).abs() < 2e-5,
            "{}",
            b.force(0) / closed
        );
    }

    /// The history term makes `k_b d(n+1) + h(n)` equal to the updated sum of branch forces.
    #[test]
    fn history_plus_instantaneous_stiffness_is_the_updated_branch_force() {
        let series = Pad::eva_set_a();
        let PadLaw::Maxwell(p) = &series.law else {
            unreachable!()
        };
        let dt = 2e-5;
        let mut b = PadBranches::new(&[(0, 1)], |_| p, dt);
        b.reset(&[0.0, 0.0]);
        let history = [1.0e-4, 3.0e-5, -2.0e-5, 5.0e-5, 0.0];
        for (n, &d) in history.iter().enumerate() {
            let mut rhs = [0.0, 0.0];
            b.add_history(&mut rhs[..]);
            let h = -rhs[0];
            assert_eq!(rhs[1], h);
            b.update(&[d, 0.0]);
            let predicted = b.instantaneous(0) * d + h;
            assert!(
                (b.force(0) - predicted).abs() <= 1e-9 * b.instantaneous(0) * 1e-4,
                "step {n}: {} vs {predicted}",
                b.force(0)
            );
        }
    }
}
