//! Per-sleeper envelopes over a run: the largest and smallest pad (rail-seat) force, ballast
//! force and sleeper displacement that each sleeper saw at any step. Updated every step from
//! the state, allocation-free; handed to the recorder once at the end of the run.
//!
//! Forces as the supports carry them (compression positive, down positive): the pad force
//! `k_p (w_rail - u_sleeper) + c_p (v_rail - v_sleeper)`, the ballast force `k_b u + c_b v`, or,
//! for a hanging sleeper, its contact force. On a two-rail track the pad envelope covers both
//! pads of the sleeper (each on its seat `z +- a theta`), the ballast force is the whole
//! sleeper's vertical one and the displacement its bounce.

use crate::error::Result;
use crate::fe::assemble::TrackModel;
use crate::linalg::{copy_into, restore_into};
use crate::newmark::PhysicalState;
use crate::support_line::{DrawnVariation, SleeperProperties};
use crate::timedomain::state::EnvelopeState;

/// Envelopes per sleeper (left to right), in N and m.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelopes {
    /// Sleeper positions [m].
    pub sleeper_x: Vec<f64>,
    /// Largest pad force [N].
    pub pad_force_max: Vec<f64>,
    /// Smallest pad force [N] (negative: the pad pulls the rail down).
    pub pad_force_min: Vec<f64>,
    /// Largest ballast force [N].
    pub ballast_force_max: Vec<f64>,
    /// Smallest ballast force [N].
    pub ballast_force_min: Vec<f64>,
    /// Largest sleeper displacement [m] (down positive).
    pub sleeper_displacement_max: Vec<f64>,
    /// Smallest sleeper displacement [m] (negative: lifted).
    pub sleeper_displacement_min: Vec<f64>,
    /// The support properties of each sleeper (the support line, in the uniform tables'
    /// units), written beside the envelopes.
    pub properties: Vec<SleeperProperties>,
    /// The random factors drawn by a `[variation]`, if any.
    pub drawn: Option<DrawnVariation>,
    /// Indices of the hanging sleepers (their ballast force is the contact force).
    pub hanging: Vec<usize>,
}

/// Where each sleeper's quantities are read from.
#[derive(Debug, Clone)]
pub struct EnvelopeTracker {
    rail_dof: Vec<crate::fe::assemble::PadRail>,
    sleeper_dof: Vec<usize>,
    /// Two rails: the right rail's DOF offset, half the seat distance [m] and each sleeper's
    /// roll DOF (if it rolls).
    two_rails: Option<(usize, f64, Vec<Option<usize>>)>,
    pad: Vec<(f64, f64)>,
    ballast: Vec<(f64, f64)>,
    /// Sleepers whose ballast is a contact (their force comes from the contact).
    contact_of: Vec<Option<usize>>,
    envelopes: Envelopes,
}

impl EnvelopeTracker {
    /// A tracker of every sleeper of `model`; `hanging` lists (sleeper, contact index) of the
    /// sleepers whose ballast is a unilateral contact.
    pub fn new(model: &TrackModel, hanging: &[(usize, usize)]) -> Self {
        let mesh = &model.mesh;
        let n = mesh.sleepers;
        let mut contact_of = vec![None; n];
        for &(s, c) in hanging {
            contact_of[s] = Some(c);
        }
        let far = |sign: f64| vec![sign * f64::INFINITY; n];
        EnvelopeTracker {
            rail_dof: (0..n).map(|s| model.pad_rail(s)).collect(),
            sleeper_dof: (0..n).map(|s| model.bounce_dof(s)).collect(),
            two_rails: model.two_rails.as_ref().map(|two| {
                (
                    model.rail_offset(1),
                    two.half_seat_distance,
                    (0..n).map(|s| model.roll_dof(s)).collect(),
                )
            }),
            pad: model
                .sleeper_supports
                .iter()
                .map(|e| (e.pad_stiffness, e.pad_damping))
                .collect(),
            ballast: model
                .sleeper_supports
                .iter()
                .map(|e| {
                    // The whole sleeper's ballast on two rails: twice the per-rail share.
                    let whole = if model.two_rails.is_some() { 2.0 } else { 1.0 };
                    (whole * e.ballast_stiffness, whole * e.ballast_damping)
                })
                .collect(),
            contact_of,
            envelopes: Envelopes {
                sleeper_x: mesh.sleeper_positions(),
                pad_force_max: far(-1.0),
                pad_force_min: far(1.0),
                ballast_force_max: far(-1.0),
                ballast_force_min: far(1.0),
                sleeper_displacement_max: far(-1.0),
                sleeper_displacement_min: far(1.0),
                properties: (0..n).map(|s| *model.support_line.properties(s)).collect(),
                drawn: model.support_line.drawn.clone(),
                hanging: hanging.iter().map(|&(s, _)| s).collect(),
            },
        }
    }

    /// Takes the state (displacement and velocity by physical DOF [m, m/s]) and the contact
    /// forces [N] into the envelopes.
    pub fn update(&mut self, state: &PhysicalState<'_>, contact_forces: &[f64]) {
        self.update_with_pad_branches(state, contact_forces, &[]);
    }

    /// As [`EnvelopeTracker::update`] with the sum of each pad's Maxwell-branch forces [N] (a
    /// viscoelastic pad, [`crate::fe::pad_branches::PadBranches::forces`]; on two rails the left
    /// rail's pads then the right rail's,
    /// [`crate::timedomain::two_rail_branches::FamilyPadBranches::forces`]; empty: none) added
    /// to its spring and dashpot.
    pub fn update_with_pad_branches(
        &mut self,
        state: &PhysicalState<'_>,
        contact_forces: &[f64],
        pad_branch_forces: &[f64],
    ) {
        let (u, v) = (
            |d: usize| state.displacement(d),
            |d: usize| state.velocity(d),
        );
        let e = &mut self.envelopes;
        for s in 0..self.sleeper_dof.len() {
            let (r, d) = (self.rail_dof[s], self.sleeper_dof[s]);
            let (ur, vr) = (r.value(0, u), r.value(0, v));
            let (kp, cp) = self.pad[s];
            let (pad_max, pad_min) = match &self.two_rails {
                None => {
                    let pad = kp * (ur - u(d))
                        + cp * (vr - v(d))
                        + pad_branch_forces.get(s).copied().unwrap_or(0.0);
                    (pad, pad)
                }
                Some((right, a, roll)) => {
                    // Branch forces: the left rail's pads, then the right rail's.
                    let n = self.sleeper_dof.len();
                    let branch = |p: usize| pad_branch_forces.get(p).copied().unwrap_or(0.0);
                    let (t, tv) = roll[s].map_or((0.0, 0.0), |t| (u(t), v(t)));
                    let left = kp * (ur - u(d) - a * t) + cp * (vr - v(d) - a * tv) + branch(s);
                    let (urr, vrr, rs) = (r.value(*right, u), r.value(*right, v), d);
                    let right_pad =
                        kp * (urr - u(rs) + a * t) + cp * (vrr - v(rs) + a * tv) + branch(n + s);
                    (left.max(right_pad), left.min(right_pad))
                }
            };
            let ballast = match self.contact_of[s] {
                Some(c) => contact_forces[c],
                None => {
                    let (kb, cb) = self.ballast[s];
                    kb * u(d) + cb * v(d)
                }
            };
            e.pad_force_max[s] = e.pad_force_max[s].max(pad_max);
            e.pad_force_min[s] = e.pad_force_min[s].min(pad_min);
            e.ballast_force_max[s] = e.ballast_force_max[s].max(ballast);
            e.ballast_force_min[s] = e.ballast_force_min[s].min(ballast);
            e.sleeper_displacement_max[s] = e.sleeper_displacement_max[s].max(u(d));
            e.sleeper_displacement_min[s] = e.sleeper_displacement_min[s].min(u(d));
        }
    }

    /// The envelopes so far.
    pub fn envelopes(&self) -> &Envelopes {
        &self.envelopes
    }

    /// Copies the running extremes into `into` (allocation-free once `into` has the lengths):
    /// for a checkpoint of the run.
    pub fn save_state(&self, into: &mut EnvelopeState) {
        let e = &self.envelopes;
        copy_into(&mut into.pad_force[0], &e.pad_force_max);
        copy_into(&mut into.pad_force[1], &e.pad_force_min);
        copy_into(&mut into.ballast_force[0], &e.ballast_force_max);
        copy_into(&mut into.ballast_force[1], &e.ballast_force_min);
        copy_into(
            &mut into.sleeper_displacement[0],
            &e.sleeper_displacement_max,
        );
        copy_into(
            &mut into.sleeper_displacement[1],
            &e.sleeper_displacement_min,
        );
    }

    /// Sets the running extremes saved by [`EnvelopeTracker::save_state`] of a tracker of the
    /// same sleepers; errors when a vector's length is not theirs.
    pub fn restore_state(&mut self, from: &EnvelopeState) -> Result<()> {
        let e = &mut self.envelopes;
        restore_into(
            &mut e.pad_force_max,
            &from.pad_force[0],
            "pad force envelope",
        )?;
        restore_into(
            &mut e.pad_force_min,
            &from.pad_force[1],
            "pad force envelope",
        )?;
        restore_into(
            &mut e.ballast_force_max,
            &from.ballast_force[0],
            "ballast envelope",
        )?;
        restore_into(
            &mut e.ballast_force_min,
            &from.ballast_force[1],
            "ballast envelope",
        )?;
        let (max, min) = (&from.sleeper_displacement[0], &from.sleeper_displacement[1]);
        restore_into(&mut e.sleeper_displacement_max, max, "sleeper envelope")?;
        restore_into(&mut e.sleeper_displacement_min, min, "sleeper envelope")
    }
}
