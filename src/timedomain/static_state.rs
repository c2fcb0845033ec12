//! The static state of a run's track under its loads at t = 0 (their initial positions and
//! forces): rail and sleeper deflection, and the load distribution over the sleepers (each
//! sleeper's rail-seat (pad) force and ballast force), with the hanging sleepers' ballast
//! contacts resolved by the local-nonlinearity mechanism
//! ([`crate::timedomain::interaction::static_with_supports`]: Newton on the contact forces with
//! the static flexibility `N^T K^-1 N`, converged to the tolerance of
//! [`crate::newmark::local`]).
//!
//! A pad with a static curve (`[pad.preload]`, its force at rest `value`) is solved on that
//! nonlinear curve when no sleeper hangs ([`PadPreload::solve`], the state a run from the static
//! state starts in); the pad forces are then forces beyond rest.
//!
//! Vehicles stand at their start positions with the static wheel loads of a run that starts
//! from the static state: the state is that run's start itself
//! ([`crate::timedomain::interaction::Interaction::start`] on the static model: each wheel's
//! load by statics of its vehicle, on two rails corrected for a car that is not statically
//! determinate on its wheels), and [`StaticState::loads`] lists every load and wheel used.
//!
//! A hanging sleeper's ballast is taken out of the linear track and becomes a unilateral
//! contact ([`hanging_supports`]): compression `u_sleeper - gap`, force `k_b (u - gap)` when
//! positive, never tension.

use crate::contact::ContactLaw;
use crate::error::{Error, Result};
use crate::fe::assemble::TrackModel;
use crate::fe::loads::{consistent_load, LoadRail};
use crate::linalg::ChainLayout;
use crate::timedomain::interaction::{
    static_with_supports, Interaction, StaticFailure, SupportSetup,
};
use crate::timedomain::pad_preload::PadPreload;
use crate::timedomain::scenario::RunSpec;
use crate::track::Track;

/// The static state of a track: per rail on the one-rail model; on two rails the left rail in
/// the one-rail fields, the right rail and the roll beside them.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticState {
    /// Rail node positions [m].
    pub x_rail: Vec<f64>,
    /// Rail deflection at each node [m], down positive (two rails: the left rail).
    pub rail_displacement: Vec<f64>,
    /// Sleeper positions [m].
    pub x_sleeper: Vec<f64>,
    /// Sleeper displacement [m], down positive (two rails: the bounce, at the centre).
    pub sleeper_displacement: Vec<f64>,
    /// Rail-seat (pad) force of each sleeper [N], compression positive (two rails: the left
    /// rail's pad; beyond its force at rest for a pad with a static curve).
    pub pad_force: Vec<f64>,
    /// Ballast force under each sleeper [N], compression positive: per rail on one rail, the
    /// whole sleeper's vertical force on two rails.
    pub ballast_force: Vec<f64>,
    /// Total vertical load on the rail(s) at t = 0 [N].
    pub total_load: f64,
    /// Two rails: the right rail's deflection at each node [m] (empty on one rail).
    pub right_rail_displacement: Vec<f64>,
    /// Two rails: the right rail's pad force of each sleeper [N] (empty on one rail).
    pub right_pad_force: Vec<f64>,
    /// Two rails: the roll of each sleeper [rad], positive when the left seat moves down
    /// (empty on one rail, and zero for sleepers that cannot roll).
    pub sleeper_roll: Vec<f64>,
    /// The hanging sleepers: (mesh index, gap [m], contact force [N]).
    pub hanging: Vec<(usize, f64, f64)>,
    /// The loads the state is under: each `[[load]]` at t = 0, then each wheel of each vehicle
    /// (on two rails each wheel of a wheelset on its own rail).
    pub loads: Vec<StaticLoad>,
}

/// One load of a static state: a `[[load]]` at its position and force at t = 0, or a wheel
/// with its static contact force.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticLoad {
    /// What it is: `load[i]` (0-based, the scenario's order) or the wheel's label
    /// (`vehicle[0] wheel 1`, on two rails `vehicle[0] wheel 1 left`).
    pub label: String,
    /// Position [m] at t = 0.
    pub position: f64,
    /// The rail it acts on: [`LoadRail::Both`] on one rail (its only rail) and for a
    /// `[[load]]` on both rails of a two-rail track; a two-rail wheel's own rail.
    pub rail: LoadRail,
    /// Force on each rail it acts on [N], down (compression) positive: a wheel's static
    /// contact force.
    pub force: f64,
}

/// The track load vector [N, N m] of `spec`'s `[[load]]`s at t = 0 on `model` (each on the
/// rail(s) it names on two rails), their total vertical force [N] and their list.
fn loads_at_start(model: &TrackModel, spec: &RunSpec) -> Result<(Vec<f64>, f64, Vec<StaticLoad>)> {
    let mut load = vec![0.0; model.dof_count()];
    let mut total_load = 0.0;
    let mut used = Vec::with_capacity(spec.loads.len());
    let two_rails = model.rail_count() == 2;
    let right = if two_rails { model.rail_offset(1) } else { 0 };
    for (i, l) in spec.loads.iter().enumerate() {
        let (x, f) = (l.position(0.0), l.force(0.0));
        let (dofs, w) = consistent_load(&model.mesh, &model.section, x)
            .map_err(|_| Error::invalid(&format!("load[{i}]"), x, "must stand on the track"))?;
        if two_rails {
            let factors = l.rail.factors();
            for k in 0..4 {
                load[dofs[k]] += factors[0] * f * w[k];
                load[right + dofs[k]] += factors[1] * f * w[k];
            }
            total_load += (factors[0] + factors[1]) * f;
        } else {
            for k in 0..4 {
                load[dofs[k]] += f * w[k];
            }
            total_load += f;
        }
        used.push(StaticLoad {
            label: format!("load[{i}]"),
            position: x,
            rail: l.rail,
            force: f,
        });
    }
    Ok((load, total_load, used))
}

/// The start of a run with vehicles from the static state, on the static `model` under the
/// `[[load]]`s' `load` [N, N m] with the unilateral `supports`.
struct VehicleStart {
    /// Track displacement [m, rad].
    displacement: Vec<f64>,
    /// The track's load vector [N, N m]: `load` plus the wheels' static loads at their
    /// positions (minus the supports' forces).
    force: Vec<f64>,
    /// The supports' contact forces [N], compression positive.
    support_forces: Vec<f64>,
    /// Each wheel: label, position, rail and static contact force.
    wheels: Vec<StaticLoad>,
}

/// The static start of `spec`'s vehicles on `model` (`None` without vehicles): the run's own
/// [`Interaction::start`] from the static state, on the model's static stiffness, the
/// profiles of the run's rails and its time step (which only the integrators built alongside
/// need).
fn vehicle_start(
    model: &TrackModel,
    spec: &RunSpec,
    load: &[f64],
    supports: &[SupportSetup],
) -> Result<Option<VehicleStart>> {
    if spec.interaction.vehicles.is_empty() {
        return Ok(None);
    }
    let rails = model.rail_count();
    let mut interaction = Interaction::on_rails(
        model,
        &model.stiffness,
        spec.time.newmark(),
        &spec.interaction.vehicles,
        supports,
        spec.interaction.rail_profiles(rails),
    )?;
    let (displacement, force) = interaction.start(model, load, true)?;
    let n = interaction.wheel_count();
    let wheels = interaction
        .wheel_positions()
        .zip(interaction.wheel_rails())
        .zip(interaction.forces())
        .enumerate()
        .map(|(j, ((position, rail), &force))| StaticLoad {
            label: interaction.wheel_label(j),
            position,
            rail: match (rails, rail) {
                (1, _) => LoadRail::Both,
                (_, 0) => LoadRail::Left,
                _ => LoadRail::Right,
            },
            force,
        })
        .collect();
    Ok(Some(VehicleStart {
        displacement,
        force,
        support_forces: interaction.forces()[n..].to_vec(),
        wheels,
    }))
}

/// Takes the ballast of each sleeper in `sleepers` (mesh indices, with their gaps [m]) out of
/// `model`'s stiffness and damping and returns the unilateral contacts that replace it: the
/// ballast's own stiffness and damping, no tension.
pub fn hanging_supports(
    model: &mut TrackModel,
    sleepers: &[(usize, f64)],
) -> Result<Vec<SupportSetup>> {
    sleepers
        .iter()
        .map(|&(s, gap)| {
            if model.two_rails.is_some() {
                return Err(Error::invalid(
                    "track.rails",
                    2,
                    "a hanging sleeper ([[hanging_sleeper]]) needs the one-rail track in this \
                     version: set track.rails = 1",
                ));
            }
            let dof = model.mesh.sleeper_dof(s);
            let e = model.sleeper_supports[s];
            // In place, keeping the chain form (the fast step of the block integrator).
            model
                .stiffness
                .add_to_sleeper_diagonal(s, dof, -e.ballast_stiffness)?;
            model
                .damping
                .add_to_sleeper_diagonal(s, dof, -e.ballast_damping)?;
            Ok(SupportSetup {
                dof,
                gap,
                law: ContactLaw::Linear {
                    stiffness: e.ballast_stiffness,
                    damping: e.ballast_damping,
                    tension: false,
                },
                label: "hanging_sleeper".into(),
            })
        })
        .collect()
}

/// The unilateral ballast supports of a run on `model` (before its integrator is factored):
/// one per `[[hanging_sleeper]]` of `spec` (label `hanging_sleeper[i] (sleeper N)`, the
/// ballast's own stiffness and damping, no tension), then one per
/// `spec.interaction.supports` entry (a library caller's own law and label). The ballast of
/// each such sleeper is taken out of `model`'s stiffness and damping ([`hanging_supports`]).
/// Returns `(sleeper mesh index, contact)` pairs, in the order the contacts are solved.
///
/// Errors: two supports on one sleeper; a two-rail track (key `track.rails`): the contact
/// would act on the sleeper's bounce while the roll ballast stayed a linear spring, a model
/// this version does not offer.
pub fn run_supports(model: &mut TrackModel, spec: &RunSpec) -> Result<Vec<(usize, SupportSetup)>> {
    let hanging = spec.hanging_sleeper_indices(&model.mesh)?;
    if hanging.is_empty() && spec.interaction.supports.is_empty() {
        return Ok(Vec::new());
    }
    if model.two_rails.is_some() {
        return Err(Error::invalid(
            "track.rails",
            2,
            "a hanging sleeper ([[hanging_sleeper]]) runs on the one-rail track in this version: \
             on two rails its contact would carry the sleeper's bounce while its roll stayed on \
             a linear rotational ballast; set track.rails = 1 (the same load on both rails is \
             the one-rail model)",
        ));
    }
    let mut list: Vec<(usize, SupportSetup)> = Vec::new();
    let own = hanging
        .iter()
        .zip(&spec.hanging_sleepers)
        .enumerate()
        .map(|(i, (&s, h))| {
            (
                s,
                h.gap,
                None,
                format!("hanging_sleeper[{i}] (sleeper {})", h.sleeper),
            )
        });
    let given = spec
        .interaction
        .supports
        .iter()
        .map(|s| (s.sleeper, s.gap, Some(s.law), s.label.clone()));
    for (s, gap, law, label) in own.chain(given) {
        if let Some((_, other)) = list.iter().find(|(t, _)| *t == s) {
            return Err(Error::invalid(
                &label,
                s,
                &format!(
                    "sleeper {s} (mesh index) already has a unilateral support ({})",
                    other.label
                ),
            ));
        }
        let mut setup = hanging_supports(model, &[(s, gap)])?
            .pop()
            .expect("one support per sleeper");
        if let Some(law) = law {
            setup.law = law;
        }
        setup.label = label;
        list.push((s, setup));
    }
    Ok(list)
}

/// The static state of `spec`'s track (with its zones, variation and hanging sleepers) under
/// its loads at t = 0 and its vehicles' static wheel loads at their start positions (the
/// start of a run from the static state, module docs). Errors: a load or wheel off the
/// meshed track, a vehicle the run would refuse, a static state that does not converge.
pub fn static_state(track: &Track, spec: &RunSpec) -> Result<StaticState> {
    if track.rails == crate::track::Rails::Two {
        return static_state_two_rails(track, spec);
    }
    let mesh = spec.mesh(track)?;
    let line = spec.support_line(track, &mesh)?;
    let mut model = TrackModel::with_support_line(track, mesh.clone(), spec.mesh.absorbing, &line)?;
    let hanging: Vec<(usize, f64)> = spec
        .hanging_sleeper_indices(&mesh)?
        .into_iter()
        .zip(spec.hanging_sleepers.iter().map(|h| h.gap))
        .collect();
    let supports = hanging_supports(&mut model, &hanging)?;
    let (load, mut total_load, mut loads) = loads_at_start(&model, spec)?;
    let vehicles = vehicle_start(&model, spec, &load, &supports)?;
    if let Some(v) = &vehicles {
        total_load += v.wheels.iter().map(|w| w.force).sum::<f64>();
        loads.extend(v.wheels.iter().cloned());
    }
    // Pads with a static curve and no hanging sleeper: the state on the nonlinear curve, as a
    // run from the static state starts ([`crate::timedomain::pad_preload`]); pad forces are
    // forces beyond rest. The wheels' static loads are in the load vector as the run's start
    // places them.
    if let (Some(preload), true) = (&track.pad.preload, supports.is_empty()) {
        if let Some(at_rest) = preload.value {
            let load = vehicles.as_ref().map_or(&load, |v| &v.force);
            let state = PadPreload::solve(&model, &preload.curve, at_rest, load)?;
            let u = &state.displacement;
            let sleeper_displacement: Vec<f64> =
                (0..mesh.sleepers).map(|s| u[mesh.sleeper_dof(s)]).collect();
            return Ok(StaticState {
                x_rail: mesh.node_positions(),
                rail_displacement: (0..mesh.node_count())
                    .map(|n| u[mesh.deflection_dof(n)])
                    .collect(),
                x_sleeper: mesh.sleeper_positions(),
                ballast_force: (0..mesh.sleepers)
                    .map(|s| model.sleeper_supports[s].ballast_stiffness * sleeper_displacement[s])
                    .collect(),
                sleeper_displacement,
                pad_force: state.static_force.iter().map(|f| f - at_rest).collect(),
                total_load,
                right_rail_displacement: Vec::new(),
                right_pad_force: Vec::new(),
                sleeper_roll: Vec::new(),
                hanging: Vec::new(),
                loads,
            });
        }
    }
    let (u, forces) = match vehicles {
        Some(v) => (v.displacement, v.support_forces),
        None => static_with_supports(
            &model.stiffness,
            &ChainLayout::of_mesh(&mesh),
            &load,
            &supports,
        )
        .map_err(|e| match e {
            StaticFailure::Contact(f) => Error::Numerical(format!(
                "the hanging sleepers' static contact forces did not converge: {f:?}"
            )),
            StaticFailure::Other(e) => e,
        })?,
    };
    let rail: Vec<f64> = (0..mesh.sleepers)
        .map(|s| model.pad_rail(s).value(0, |d| u[d]))
        .collect();
    let sleeper_displacement: Vec<f64> =
        (0..mesh.sleepers).map(|s| u[mesh.sleeper_dof(s)]).collect();
    let pad_force = (0..mesh.sleepers)
        .map(|s| model.sleeper_supports[s].pad_stiffness * (rail[s] - sleeper_displacement[s]))
        .collect();
    let mut ballast_force: Vec<f64> = (0..mesh.sleepers)
        .map(|s| model.sleeper_supports[s].ballast_stiffness * sleeper_displacement[s])
        .collect();
    for (&(s, _), &f) in hanging.iter().zip(&forces) {
        ballast_force[s] = f;
    }
    Ok(StaticState {
        x_rail: mesh.node_positions(),
        rail_displacement: (0..mesh.node_count())
            .map(|n| u[mesh.deflection_dof(n)])
            .collect(),
        x_sleeper: mesh.sleeper_positions(),
        sleeper_displacement,
        pad_force,
        ballast_force,
        total_load,
        right_rail_displacement: Vec::new(),
        right_pad_force: Vec::new(),
        sleeper_roll: Vec::new(),
        hanging: hanging
            .iter()
            .zip(&forces)
            .map(|(&(s, gap), &f)| (s, gap, f))
            .collect(),
        loads,
    })
}

// The two-rail static state.
// The static state of a two-rail run's track under its loads at t = 0 (`trackdyn static` on
// `[track] rails = 2`): one solve `K u = f` of the assembled two-rail model
// ([`crate::fe::two_rails`]: both rails, each sleeper's bounce and roll), each load on the
// rail its `[[load]] rail` names (`"both"`: the same force on each rail).
//
// Per sleeper: the pads carry `k_p (w_left - (z + a theta))` and `k_p (w_right - (z - a
// theta))`, the ballast the whole sleeper's vertical force `k z` (twice the per-rail share)
// and, on a rolling sleeper, the moment `k_theta theta`; statically the pads' sum is the
// ballast force.

/// The static state of `spec`'s two-rail track (with its zones and variation) under its loads
/// at t = 0 and its vehicles' static wheel loads (each wheelset a wheel on each rail, as a run
/// from the static state starts): left rail, bounce and the left pad in the one-rail fields of [`StaticState`], the
/// right rail, its pads and the roll in the two-rail ones. Hanging sleepers are refused on two
/// rails (their unilateral ballast is a one-rail contact in this version: key
/// `hanging_sleeper`).
pub fn static_state_two_rails(track: &Track, spec: &RunSpec) -> Result<StaticState> {
    if !spec.hanging_sleepers.is_empty() {
        return Err(Error::invalid(
            "hanging_sleeper",
            format!("({} hanging sleepers)", spec.hanging_sleepers.len()),
            "hanging sleepers are resolved on one rail in this version (the contact of a \
             whole sleeper that bounces and rolls is not modelled): set track.rails = 1",
        ));
    }
    let mesh = spec.mesh(track)?;
    let line = spec.support_line(track, &mesh)?;
    let model = TrackModel::with_support_line(track, mesh, spec.mesh.absorbing, &line)?;
    let mesh = &model.mesh;
    let two = model
        .two_rails
        .as_ref()
        .ok_or_else(|| Error::Numerical("a two-rail track assembled as one rail".into()))?;
    let a = two.half_seat_distance;
    let right = model.rail_offset(1);
    let (load, mut total_load, mut loads) = loads_at_start(&model, spec)?;
    let u = match vehicle_start(&model, spec, &load, &[])? {
        Some(v) => {
            total_load += v.wheels.iter().map(|w| w.force).sum::<f64>();
            loads.extend(v.wheels);
            v.displacement
        }
        None => {
            static_with_supports(&model.stiffness, &model.chain_layout(), &load, &[])
                .map_err(|e| match e {
                    StaticFailure::Contact(f) => {
                        Error::Numerical(format!("a static solve without contacts reported {f:?}"))
                    }
                    StaticFailure::Other(e) => e,
                })?
                .0
        }
    };
    let sleepers = 0..mesh.sleepers;
    let bounce: Vec<f64> = sleepers.clone().map(|s| u[model.bounce_dof(s)]).collect();
    let roll: Vec<f64> = sleepers
        .clone()
        .map(|s| model.roll_dof(s).map_or(0.0, |d| u[d]))
        .collect();
    let rail_at = |s: usize, offset: usize| model.pad_rail(s).value(offset, |d| u[d]);
    let pad = |s: usize, offset: usize, seat: f64| {
        model.sleeper_supports[s].pad_stiffness * (rail_at(s, offset) - seat)
    };
    Ok(StaticState {
        x_rail: mesh.node_positions(),
        rail_displacement: (0..mesh.node_count())
            .map(|n| u[mesh.deflection_dof(n)])
            .collect(),
        x_sleeper: mesh.sleeper_positions(),
        pad_force: sleepers
            .clone()
            .map(|s| pad(s, 0, bounce[s] + a * roll[s]))
            .collect(),
        right_pad_force: sleepers
            .clone()
            .map(|s| pad(s, right, bounce[s] - a * roll[s]))
            .collect(),
        // The whole sleeper's ballast: twice the per-rail share of the support tables.
        ballast_force: sleepers
            .map(|s| 2.0 * model.sleeper_supports[s].ballast_stiffness * bounce[s])
            .collect(),
        right_rail_displacement: (0..mesh.node_count())
            .map(|n| u[right + mesh.deflection_dof(n)])
            .collect(),
        sleeper_displacement: bounce,
        sleeper_roll: roll,
        total_load,
        hanging: Vec::new(),
        loads,
    })
}
