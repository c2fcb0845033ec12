//! The static state of a two-rail run's track under its loads at t = 0 (`trackdyn static` on
//! `[track] rails = 2`): one solve `K u = f` of the assembled two-rail model
//! ([`crate::fe::two_rails`]: both rails, each sleeper's bounce and roll), each load on the
//! rail its `[[load]] rail` names (`"both"`: the same force on each rail).
//!
//! Per sleeper: the pads carry `k_p (w_left - (z + a theta))` and `k_p (w_right - (z - a
//! theta))`, the ballast the whole sleeper's vertical force `k z` (twice the per-rail share)
//! and, on a rolling sleeper, the moment `k_theta theta`; statically the pads' sum is the
//! ballast force.

use crate::error::{Error, Result};
use crate::fe::assemble::TrackModel;
use crate::fe::loads::consistent_load;
use crate::timedomain::interaction::{static_with_supports, StaticFailure};
use crate::timedomain::scenario::RunSpec;
use crate::timedomain::static_state::StaticState;
use crate::track::Track;

/// The static state of `spec`'s two-rail track (with its zones and variation) under its loads
/// at t = 0: left rail, bounce and the left pad in the one-rail fields of [`StaticState`], the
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
    let mut load = vec![0.0; model.dof_count()];
    let mut total_load = 0.0;
    for (i, l) in spec.loads.iter().enumerate() {
        let (x, f) = (l.position(0.0), l.force(0.0));
        let factors = spec
            .load_rails
            .get(i)
            .copied()
            .unwrap_or_default()
            .factors();
        let (dofs, w) = consistent_load(mesh, &model.section, x)
            .map_err(|_| Error::invalid(&format!("load[{i}]"), x, "must stand on the track"))?;
        for k in 0..4 {
            load[dofs[k]] += factors[0] * f * w[k];
            load[right + dofs[k]] += factors[1] * f * w[k];
        }
        total_load += (factors[0] + factors[1]) * f;
    }
    let (u, _) = static_with_supports(&model.stiffness, &model.chain_layout(), &load, &[])
        .map_err(|e| match e {
            StaticFailure::Contact(f) => {
                Error::Numerical(format!("a static solve without contacts reported {f:?}"))
            }
            StaticFailure::Other(e) => e,
        })?;
    let sleepers = 0..mesh.sleepers;
    let bounce: Vec<f64> = sleepers.clone().map(|s| u[model.bounce_dof(s)]).collect();
    let roll: Vec<f64> = sleepers
        .clone()
        .map(|s| model.roll_dof(s).map_or(0.0, |d| u[d]))
        .collect();
    let rail_at = |s: usize, offset: usize| u[offset + mesh.deflection_dof(mesh.sleeper_node(s))];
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
    })
}
