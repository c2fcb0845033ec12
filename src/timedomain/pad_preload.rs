//! A run's pads linearised about their own static state (issue 10, item 4; `docs/models/pads.md`,
//! "Preload").
//!
//! A pad with a static force-deflection curve `F(u)` (`[pad.preload]`) has the dynamic law
//! `[k_t(F) / k_t(F_ref)] k*_ref(w)`, with `k_t = dF/du` at its static force `F`. At rest every
//! pad carries `F_0 = [pad.preload] value` (the fastening's clamp force: the finite-element
//! model's zero state, compression `u_0 = u(F_0)` on the curve). A run that starts from the
//! static state (`time.start_from_static`) under loads at t = 0 (its `[[load]]`s at their
//! initial positions and forces, and every vehicle's static wheel loads, as
//! [`crate::timedomain::interaction::Interaction::start`] places them) linearises each pad
//! about its own static force:
//!
//! 1. **the static state on the nonlinear curve**: Newton on
//!    `K_r u + sum_p n_p [F(u_0 + d_p) - F_0] = f(0)`, with `K_r` the track without its pads'
//!    springs (rail, sleepers, ballast), `n_p = e_rail - e_sleeper` and `d_p = n_p^T u` the
//!    pad's compression beyond rest; the tangent is the model's stiffness with each pad's spring
//!    replaced by the curve's slope, factored each iteration (chain form), and each step halved
//!    until the residual decreases (a stiffening curve overshoots from its soft side). The
//!    curve is continued below zero compression by its slope there, and a pad that ends there
//!    (`u_0 + d_p < 0`: its uplift exceeds its clamp force) is an error: a pad carries
//!    compression only;
//! 2. **each pad's law scaled** by `s_p = k_t(F_p) / k_t(F_0)` relative to the uniform law at
//!    `F_0` (its long-term spring, parallel dashpot and Maxwell branches: the Prony series
//!    scaled, [`crate::pad::Prony::scaled`]), so that the far pads keep today's law and a
//!    wheel's pads are stiffer;
//! 3. **equilibrium at t = 0**: the linearised pad carries `F_p - F_0 + s_p k (d - d_p)`, i.e.
//!    the spring `s_p k d` and a constant offset `F_p - F_0 - s_p k d_p` (the constant
//!    right-hand-side correction `K_t u_s - f(0)`, pad by pad), which
//!    [`crate::fe::PadBranches::set_static_offset`] carries into every step, the static load at
//!    t = 0 and the recorded pad forces. The linear solve of the start, `K_t u = f(0) + r`,
//!    then gives the nonlinear static state `u_s` itself, so the run starts at rest in
//!    equilibrium and stays there under constant loads.
//!
//! Limits: the pads stay linearised about their t = 0 state for the whole run (a wheel that
//! moves on leaves stiffened pads behind and meets pads at `F_0`); zones and variations of the
//! pad change its dynamic law but every pad follows the one static curve; one rail only, and
//! no hanging sleepers (such a run is linearised uniformly about `value`, with a warning).

use crate::error::{Error, Result};
use crate::fe::assemble::TrackModel;
use crate::fe::loads::consistent_load;
use crate::fe::pad_branches::with_pad_springs;
use crate::linalg::SystemMatrix;
use crate::pad::{Prony, StaticCurve};
use crate::timedomain::interaction::VehicleSetup;
use crate::timedomain::scenario::RunSpec;
use crate::track::Track;
use crate::warning::Warning;

/// Newton iterations allowed for the static state on the curve.
const MAX_ITERATIONS: usize = 200;

/// The pads of a run linearised about their static state under the loads at t = 0.
#[derive(Debug, Clone, PartialEq)]
pub struct PadPreload {
    /// Static force of every pad at rest `F_0` [N] (`pad.preload.value`).
    pub at_rest: f64,
    /// Static force `F_p` of each pad [N] (compression positive, rest included), in the order
    /// of [`TrackModel::pad_dofs`].
    pub static_force: Vec<f64>,
    /// Compression of each pad beyond rest `d_p` [m] in the static state.
    pub static_compression: Vec<f64>,
    /// Tangent stiffness `k_t(F_p)` of the static curve at each pad's static force [N/m].
    pub tangent_stiffness: Vec<f64>,
    /// Factor `s_p = k_t(F_p) / k_t(F_0)` [-] on each pad's dynamic law (relative to the
    /// uniform law at rest).
    pub factor: Vec<f64>,
    /// Static offset of each pad `F_p - F_0 - s_p k_p d_p` [N], with `k_p` the pad's assembled
    /// long-term spring at rest: the force the linearised spring does not carry.
    pub offset: Vec<f64>,
    /// The static displacement `u_s` [m, rad] on the nonlinear curve.
    pub displacement: Vec<f64>,
    /// Newton iterations taken.
    pub iterations: usize,
}

/// The track load vector [N, N m] of `spec`'s loads at t = 0 (their initial positions and
/// forces) and the static wheel loads of its vehicles at their positions at t = 0 (one rail).
pub fn load_at_start(model: &TrackModel, spec: &RunSpec) -> Result<Vec<f64>> {
    let mut f = vec![0.0; model.dof_count()];
    for (i, load) in spec.loads.iter().enumerate() {
        let x = load.position(0.0);
        let (dofs, weights) = consistent_load(&model.mesh, &model.section, x)
            .map_err(|_| Error::invalid(&format!("load[{i}]"), x, "must stand on the track"))?;
        for k in 0..4 {
            f[dofs[k]] += weights[k] * load.force(0.0);
        }
    }
    add_static_wheel_loads(model, &spec.interaction.vehicles, &mut f)?;
    Ok(f)
}

/// Adds each vehicle's static wheel loads (by statics, [`crate::vehicle::VehicleModel`]) at
/// its wheels' positions at t = 0 to the track load vector `f` [N, N m]: the loads of
/// [`crate::timedomain::interaction::Interaction::start`]'s static state.
fn add_static_wheel_loads(
    model: &TrackModel,
    vehicles: &[VehicleSetup],
    f: &mut [f64],
) -> Result<()> {
    for (v, setup) in vehicles.iter().enumerate() {
        let vm = setup.vehicle.model();
        let loads = vm.static_wheel_loads()?;
        for (w, p) in loads.iter().enumerate() {
            let x = setup.vehicle.wheel_position(vm.wheel_offsets[w], 0.0);
            let (dofs, weights) =
                consistent_load(&model.mesh, &model.section, x).map_err(|_| {
                    Error::invalid(
                        &format!("vehicle[{v}].start"),
                        setup.vehicle.start,
                        &format!(
                            "wheel {} would start at x = {x} m, off the meshed track",
                            w + 1
                        ),
                    )
                })?;
            for k in 0..4 {
                f[dofs[k]] += weights[k] * p;
            }
        }
    }
    Ok(())
}

impl PadPreload {
    /// The static state of `model` under `load` [N, N m] with every pad on `curve`, at rest
    /// under `at_rest` [N] (module docs, step 1), and each pad's scaling about it (steps 2, 3).
    /// Errors: a pad that would open (go into tension beyond its clamp force, naming
    /// `pad.preload.value`), a force beyond a tabulated curve (naming `pad.preload.force`), no
    /// convergence.
    pub fn solve(
        model: &TrackModel,
        curve: &StaticCurve,
        at_rest: f64,
        load: &[f64],
    ) -> Result<Self> {
        let pads = model.pad_dofs();
        let rail: Vec<usize> = pads.iter().map(|p| p.0).collect();
        let sleeper: Vec<usize> = pads.iter().map(|p| p.1).collect();
        let spring: Vec<f64> = model
            .sleeper_supports
            .iter()
            .map(|s| s.pad_stiffness)
            .collect();
        let rest = curve.deflection(at_rest, "pad.preload.value")?;
        let k_rest = curve.tangent_stiffness(at_rest, "pad.preload.value")?;
        let n = model.dof_count();
        let scale = load.iter().fold(0.0f64, |m, f| m.max(f.abs())).max(at_rest);
        let tolerance = 1e-12 * scale;
        let mut u = vec![0.0; n];
        let compression = |u: &[f64], p: usize| u[rail[p]] - u[sleeper[p]];
        // The curve continued below zero compression by its slope there (C1), so that Newton is
        // defined everywhere; a pad that ends there would open, an error after convergence.
        let slope_at_zero = curve.slope(0.0);
        let force = |d: f64| {
            let u = rest + d;
            if u >= 0.0 {
                curve.force(u)
            } else {
                slope_at_zero * u
            }
        };
        let slope = |d: f64| {
            let u = rest + d;
            if u >= 0.0 {
                curve.slope(u)
            } else {
                slope_at_zero
            }
        };
        // R(u) = K u - f + sum_p n_p [F(u_0 + d_p) - F_0 - k_p d_p] (K holds the springs k_p).
        let residual = |u: &[f64], r: &mut [f64]| {
            r.iter_mut().zip(load).for_each(|(r, f)| *r = -f);
            model.stiffness.mul_add(u, r);
            for p in 0..pads.len() {
                let d = compression(u, p);
                let extra = force(d) - at_rest - spring[p] * d;
                r[rail[p]] += extra;
                r[sleeper[p]] -= extra;
            }
        };
        let largest = |r: &[f64]| r.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let norm = |r: &[f64]| r.iter().map(|x| x * x).sum::<f64>().sqrt();
        let mut r = vec![0.0; n];
        let mut trial_r = vec![0.0; n];
        residual(&u, &mut r);
        let mut iterations = 0;
        let not_converged = |iterations: usize, r: &[f64]| {
            Error::Numerical(format!(
                "the pads' static state on their static curve (pad.preload) did not converge \
                 in {iterations} Newton iterations (residual {:e} N)",
                largest(r)
            ))
        };
        while largest(&r) > tolerance {
            iterations += 1;
            if iterations > MAX_ITERATIONS {
                return Err(not_converged(MAX_ITERATIONS, &r));
            }
            let change: Vec<f64> = (0..pads.len())
                .map(|p| slope(compression(&u, p)) - spring[p])
                .collect();
            let tangent = with_pad_springs(&model.stiffness, &rail, &sleeper, &change);
            let mut du: Vec<f64> = r.iter().map(|x| -x).collect();
            tangent.solve_positive_definite(&mut du)?;
            // Damped Newton: halve the step until the residual decreases (a stiffening curve
            // overshoots from its soft side).
            let (r0, mut step) = (norm(&r), 1.0f64);
            let trial = loop {
                let trial: Vec<f64> = u.iter().zip(&du).map(|(a, b)| a + step * b).collect();
                residual(&trial, &mut trial_r);
                let r1 = norm(&trial_r);
                if r1.is_finite() && r1 < r0 {
                    break trial;
                }
                step *= 0.5;
                if step < 1e-12 {
                    return Err(not_converged(iterations, &r));
                }
            };
            u = trial;
            std::mem::swap(&mut r, &mut trial_r);
        }
        if let Some(p) = (0..pads.len()).find(|&p| rest + compression(&u, p) < 0.0) {
            return Err(Error::invalid(
                "pad.preload.value",
                at_rest,
                &format!(
                    "the pad of sleeper {p} (counted from 0, left to right) would open (go into \
                     tension) under the loads at t = 0: its uplift, {:.4e} N, exceeds its clamp \
                     force at rest; a pad carries compression only (give a larger clamp force, \
                     or start the run from rest)",
                    at_rest - force(compression(&u, p))
                ),
            ));
        }
        let mut preload = PadPreload {
            at_rest,
            static_force: Vec::with_capacity(pads.len()),
            static_compression: Vec::with_capacity(pads.len()),
            tangent_stiffness: Vec::with_capacity(pads.len()),
            factor: Vec::with_capacity(pads.len()),
            offset: Vec::with_capacity(pads.len()),
            displacement: Vec::new(),
            iterations,
        };
        for (p, k_p) in spring.iter().enumerate() {
            let d = compression(&u, p);
            let force = curve.force(rest + d);
            let k = curve.tangent_stiffness(force, "pad.preload.force")?;
            let s = k / k_rest;
            preload.static_force.push(force);
            preload.static_compression.push(d);
            preload.tangent_stiffness.push(k);
            preload.factor.push(s);
            preload.offset.push(force - at_rest - s * k_p * d);
        }
        preload.displacement = u;
        Ok(preload)
    }

    /// Scales each pad's long-term spring and parallel dashpot in `model` (its stiffness and
    /// damping matrices and [`TrackModel::sleeper_supports`]) by its factor.
    pub fn apply(&self, model: &mut TrackModel) {
        let pads = model.pad_dofs();
        let rail: Vec<usize> = pads.iter().map(|p| p.0).collect();
        let sleeper: Vec<usize> = pads.iter().map(|p| p.1).collect();
        let change = |value: &dyn Fn(usize) -> f64| -> Vec<f64> {
            (0..pads.len())
                .map(|p| (self.factor[p] - 1.0) * value(p))
                .collect()
        };
        let dk = change(&|p| model.sleeper_supports[p].pad_stiffness);
        let dc = change(&|p| model.sleeper_supports[p].pad_damping);
        model.stiffness = with_pad_springs(&model.stiffness, &rail, &sleeper, &dk);
        model.damping = with_pad_springs(&model.damping, &rail, &sleeper, &dc);
        for (support, s) in model.sleeper_supports.iter_mut().zip(&self.factor) {
            support.pad_stiffness *= s;
            support.pad_damping *= s;
        }
    }

    /// Each pad's Prony series: `series` (the uniform law at rest) scaled by its factor.
    pub fn series(&self, series: &Prony) -> Vec<Prony> {
        self.factor.iter().map(|&s| series.scaled(s)).collect()
    }

    /// For a run of `spec` on `track` whose model is `model`: `None` (every pad at rest, as
    /// assembled) when the pad has no static curve, the run starts from rest, or nothing loads
    /// the track at t = 0; otherwise the linearisation, applied to `model`. A two-rail run and
    /// a run with unilateral supports (`hanging_supports`: hanging sleepers, whose static
    /// contacts this static solve does not resolve) are left uniform, with a warning in
    /// `warnings`.
    pub fn for_run(
        track: &Track,
        spec: &RunSpec,
        model: &mut TrackModel,
        hanging_supports: bool,
        warnings: &mut Vec<Warning>,
    ) -> Result<Option<Self>> {
        let Some(preload) = &track.pad.preload else {
            return Ok(None);
        };
        if !spec.time.start_from_static {
            return Ok(None);
        }
        let at_rest = preload.value.ok_or_else(|| {
            Error::invalid(
                "pad.preload.value",
                "(missing)",
                "a run needs the pad's static force at rest (the fastening's clamp force) to \
                 linearise every pad about its static state under the loads at t = 0",
            )
        })?;
        if model.two_rails.is_some() {
            warnings.push(Warning::PadPreloadUniform(format!(
                "pad.preload: on two rails every pad is linearised about value = {at_rest} N (the \
                 per-pad linearisation about the static forces under the loads at t = 0 is \
                 one-rail in this version): the loaded pads are as soft as the others"
            )));
            return Ok(None);
        }
        if hanging_supports {
            warnings.push(Warning::PadPreloadUniform(format!(
                "pad.preload: with hanging sleepers every pad is linearised about value = \
                 {at_rest} N (the static state on the pads' curve with the sleepers' unilateral \
                 contacts is not in this version): the loaded pads are as soft as the others"
            )));
            return Ok(None);
        }
        let load = load_at_start(model, spec)?;
        if load.iter().all(|f| *f == 0.0) {
            return Ok(None);
        }
        let linearised = Self::solve(model, &preload.curve, at_rest, &load)?;
        linearised.apply(model);
        let range = |v: &[f64]| {
            v.iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                    (a.min(x), b.max(x))
                })
        };
        let (f, s) = (range(&linearised.static_force), range(&linearised.factor));
        model.pad.note += &format!(
            "; each pad linearised about its static force under the loads at t = 0 on the \
             {} static curve ({:.4e}-{:.4e} N, at rest {at_rest:e} N; factors k_t(F) / \
             k_t(F_rest) {:.4}-{:.4}; recorded in /pads)",
            preload.curve.name(),
            f.0,
            f.1,
            s.0,
            s.1
        );
        Ok(Some(linearised))
    }
}
