//! The run driver: builds the finite-element model of a [`RunSpec`] on a track, integrates it
//! with [`Newmark`], and hands probe rows and snapshots to a [`Recorder`]. No I/O here.

use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::{Error, Result};
use crate::fe::assemble::TrackModel;
use crate::fe::loads::{consistent_load, interpolate_deflection};
use crate::fe::pad_branches::{run_band_hz, PadBranches};
use crate::newmark::{LoadVector, Newmark, SolverKind, SystemMatrix};
use crate::timedomain::envelope::EnvelopeTracker;
use crate::timedomain::interaction::{Interaction, SupportSetup};
use crate::timedomain::pad_preload::PadPreload;
use crate::timedomain::scenario::RunSpec;
use crate::timedomain::state::{RecordPosition, RunState};
use crate::timedomain::static_state::run_supports;
use crate::timedomain::two_rail_branches::FamilyPadBranches;
use crate::timedomain::vehicle_record::{self, VehicleBuffers};
use crate::timedomain::wheel_summary::WheelExtremes;
use crate::timedomain::{PadPreloadRecord, ProbeRow, RecordLayout, Recorder, RunSummary, Snapshot};
use crate::track::Track;
use crate::warning::{Absurd, Warning};

/// A probe: where it interpolates the rail (DOFs of the only or the left rail) and which
/// sleeper it watches.
#[derive(Debug, Clone, Copy)]
struct Probe {
    dofs: [usize; 4],
    weights: [f64; 4],
    rail_at_sleeper: crate::fe::assemble::PadRail,
    sleeper_dof: usize,
    /// Roll DOF of the sleeper (two rails with rolling sleepers).
    roll_dof: Option<usize>,
    sleeper: usize,
    /// The contact (index in [`Interaction::forces`]) that is this sleeper's ballast, when it
    /// hangs.
    contact: Option<usize>,
}

/// One load's consistent nodal load at the current step: DOFs and values [N, N m] (four per
/// rail it acts on; unused entries carry 0 on DOF 0).
#[derive(Debug, Clone, Copy, Default)]
struct NodalLoad {
    dofs: [usize; 8],
    values: [f64; 8],
}

/// What the probes of a two-rail model need besides the DOFs: the right rail's DOF offset and
/// half the seat distance.
#[derive(Debug, Clone, Copy)]
struct TwoRailProbe {
    right: usize,
    half_seat_distance: f64,
}

/// A time-domain simulation of one run on one track: assembled model, factored integrator,
/// current state and the preallocated buffers of the recorder rows.
pub struct Simulation {
    model: TrackModel,
    spec: RunSpec,
    newmark: Newmark,
    pad_branches: PadBranches,
    /// The pads' Maxwell branches on two rails (in the family coordinates), `None` on one rail
    /// or without branches.
    family_branches: Option<FamilyPadBranches>,
    /// The pads linearised about their static state at t = 0 (`None`: as assembled).
    pad_preload: Option<PadPreload>,
    initial_displacement: Vec<f64>,
    probes: Vec<Probe>,
    nodal_loads: Vec<NodalLoad>,
    load_force: Vec<f64>,
    load_position: Vec<f64>,
    rail_displacement: Vec<f64>,
    rail_velocity: Vec<f64>,
    sleeper_displacement: Vec<f64>,
    pad_force: Vec<f64>,
    ballast_force: Vec<f64>,
    sleeper_roll: Vec<f64>,
    snapshot_rail: Vec<f64>,
    snapshot_roll: Vec<f64>,
    /// Sleeper bounce of a snapshot [m].
    snapshot_bounce: Vec<f64>,
    two_rails: Option<TwoRailProbe>,
    step: usize,
    warnings: Vec<Warning>,
    /// The local nonlinearities (vehicles' wheels, sleepers' unilateral supports), solved in
    /// each step; `None` in a linear run.
    interaction: Option<Interaction>,
    vehicle_buffers: VehicleBuffers,
    /// The sleepers whose ballast is a unilateral contact: (mesh index, contact index in
    /// [`Interaction::forces`]).
    hanging: Vec<(usize, usize)>,
}

impl Simulation {
    /// Builds the model of `spec` on `track`, factors the integrator with the structure-aware
    /// block solver (on two rails: the two family chains, [`crate::newmark::families`]) and sets the initial state (at rest, or the static deflection under the
    /// loads at t = 0 when `spec.time.start_from_static`).
    pub fn new(track: &Track, spec: &RunSpec) -> Result<Simulation> {
        Self::with_solver(track, spec, SolverKind::BlockChain)
    }

    /// As [`Simulation::new`] with a chosen solver of the effective stiffness.
    pub fn with_solver(track: &Track, spec: &RunSpec, solver: SolverKind) -> Result<Simulation> {
        // The model, complete (hanging sleepers, pads about their static state): from here on
        // it is only read.
        let RunModel {
            model,
            supports,
            pad_preload,
            warnings,
        } = RunModel::assemble(track, spec)?;
        let (pad_branches, family_branches) =
            pad_branch_sets(&model, pad_preload.as_ref(), spec.time.step)?;
        // Without branches K_eff is formed from the model's own stiffness (no copy of it).
        let with_branches = (!pad_branches.is_empty())
            .then(|| pad_branches.instantaneous_stiffness(&model.stiffness));
        let stiffness = with_branches.as_ref().unwrap_or(&model.stiffness);
        let newmark = integrator(&model, stiffness, family_branches.as_ref(), spec, solver)?;
        // The contacts (vehicles' wheels, unilateral supports), numbered wheels first (on two
        // rails every wheel is a wheelset of two contacts), then the supports.
        let wheels = spec.interaction.wheel_count() * model.rail_count();
        let hanging: Vec<(usize, usize)> = supports
            .iter()
            .enumerate()
            .map(|(j, (s, _))| (*s, wheels + j))
            .collect();
        let interaction = interaction(&model, stiffness, family_branches.as_ref(), spec, supports)?;
        drop(with_branches);
        let probes = probes(&model, spec, &hanging, interaction.is_some())?;
        let mesh = &model.mesh;
        let rails = model.rail_count();
        let (n_probes, n_loads) = (probes.len(), spec.loads.len());
        let two_rails = model.two_rails.as_ref().map(|two| TwoRailProbe {
            right: model.rail_offset(1),
            half_seat_distance: two.half_seat_distance,
        });
        let roll_count = if rails == 2 { n_probes } else { 0 };
        let mut simulation = Simulation {
            initial_displacement: vec![0.0; model.dof_count()],
            snapshot_rail: vec![0.0; mesh.node_count() * rails],
            snapshot_roll: vec![0.0; if rails == 2 { mesh.sleepers } else { 0 }],
            snapshot_bounce: vec![0.0; mesh.sleepers],
            sleeper_roll: vec![0.0; roll_count],
            two_rails,
            vehicle_buffers: interaction
                .as_ref()
                .map_or_else(VehicleBuffers::default, VehicleBuffers::new),
            hanging: if interaction.is_some() {
                hanging
            } else {
                Vec::new()
            },
            model,
            spec: spec.clone(),
            newmark,
            pad_branches,
            family_branches,
            pad_preload,
            probes,
            nodal_loads: vec![NodalLoad::default(); n_loads],
            load_force: vec![0.0; n_loads],
            load_position: vec![0.0; n_loads],
            rail_displacement: vec![0.0; n_probes * rails],
            rail_velocity: vec![0.0; n_probes * rails],
            sleeper_displacement: vec![0.0; n_probes],
            pad_force: vec![0.0; n_probes * rails],
            ballast_force: vec![0.0; n_probes],
            step: 0,
            warnings,
            interaction,
        };
        if simulation.interaction.is_none() && spec.time.start_from_static {
            let force = simulation.load_vector(0.0)?;
            let mut u = force.clone();
            simulation.model.stiffness.solve_positive_definite(&mut u)?;
            simulation.initial_displacement = u;
        }
        simulation.reset()?;
        Ok(simulation)
    }

    /// Returns to the initial state (t = 0). With vehicles or unilateral supports, the
    /// initial state is that of [`Interaction::start`]: the static equilibrium of vehicles and
    /// track under gravity, the static loads and the loads at t = 0 when
    /// `time.start_from_static`, else everything at rest at zero displacement.
    pub fn reset(&mut self) -> Result<()> {
        let mut force = self.load_vector(0.0)?;
        let zero = vec![0.0; self.model.dof_count()];
        if let Some(interaction) = self.interaction.as_mut() {
            let (u, f) =
                interaction.start(&self.model, &force, self.spec.time.start_from_static)?;
            self.initial_displacement = u;
            force = f;
        }
        self.newmark.set_state(
            &self.model.mass,
            &self.model.damping,
            &self.model.stiffness,
            &self.initial_displacement,
            &zero,
            &force,
        )?;
        self.pad_branches.reset(&self.initial_displacement);
        if let Some(b) = self.family_branches.as_mut() {
            b.reset(&self.initial_displacement);
        }
        self.step = 0;
        Ok(())
    }

    /// The assembled model (with each pad's law scaled when the pads are linearised about
    /// their static state, [`Simulation::pad_preload`]).
    pub fn model(&self) -> &TrackModel {
        &self.model
    }

    /// The pads' linearisation about their static state under the loads at t = 0 (static
    /// forces, tangent stiffnesses, factors, offsets and the static displacement on the
    /// nonlinear curve); `None` when the pads run as assembled.
    pub fn pad_preload(&self) -> Option<&PadPreload> {
        self.pad_preload.as_ref()
    }

    /// The pads' Maxwell branches and static offsets.
    pub fn pad_branches(&self) -> &PadBranches {
        &self.pad_branches
    }

    /// The contacts of the run (vehicles' wheels, unilateral supports), `None` in a linear
    /// run: their forces, compressions, the wheels' positions and the vehicles' states.
    pub fn interaction(&self) -> Option<&Interaction> {
        self.interaction.as_ref()
    }

    /// The run specification.
    pub fn spec(&self) -> &RunSpec {
        &self.spec
    }

    /// How the pad is integrated (its Prony series, and the fit error of a fitted law): printed
    /// by `trackdyn run` and recorded in the result file (root attribute `pad`).
    pub fn pad_note(&self) -> &str {
        &self.model.pad.note
    }

    /// The run's warnings, as [`RunSpec::validate`] gives them and the pad's (recorded in the
    /// layout).
    pub fn warnings(&self) -> &[Warning] {
        &self.warnings
    }

    /// Current time [s].
    pub fn time(&self) -> f64 {
        self.step as f64 * self.spec.time.step
    }

    /// Steps taken since t = 0.
    pub fn step_index(&self) -> usize {
        self.step
    }

    /// Current displacement vector [m, rad] (DOFs numbered as in [`crate::mesh`], on two
    /// rails as in [`crate::fe::two_rails`]). A copy, formed from the integrator's state
    /// (allocates: not for a loop over steps; probes and envelopes read
    /// [`Newmark::state`] DOF by DOF).
    pub fn displacement(&self) -> Vec<f64> {
        let state = self.newmark.state();
        let mut u = vec![0.0; state.dof_count()];
        state.displacement_into(&mut u);
        u
    }

    /// Chooses the integrator's kernels: `true` for AVX2 + FMA (where the CPU has them, the
    /// default there), `false` for the portable scalar ones ([`Newmark::set_fma`]).
    pub fn set_fma(&mut self, fma: bool) {
        self.newmark.set_fma(fma);
    }

    /// Current velocity vector [m/s, rad/s] (a copy, as [`Simulation::displacement`]).
    pub fn velocity(&self) -> Vec<f64> {
        let state = self.newmark.state();
        let mut v = vec![0.0; state.dof_count()];
        state.velocity_into(&mut v);
        v
    }

    /// Static rail deflection [m] at `response_x` [m] of this simulation's mesh under point
    /// forces `(x [m], F [N])` (see [`static_deflection`]).
    pub fn static_deflection(&self, forces: &[(f64, f64)], response_x: f64) -> Result<f64> {
        static_deflection(&self.model, forces, response_x)
    }

    /// Current rail deflection at `x` [m] by shape-function interpolation [m] (on two rails:
    /// the left rail).
    pub fn rail_displacement_at(&self, x: f64) -> Result<f64> {
        // The shape functions of `fe::loads::interpolate_deflection`, on the state by DOF.
        let (dofs, weights) = consistent_load(&self.model.mesh, &self.model.section, x)?;
        let state = self.newmark.state();
        Ok((0..4)
            .map(|i| weights[i] * state.displacement(dofs[i]))
            .sum())
    }

    /// Full load vector at time `t` [s] [N, N m], with the pads' static offsets (allocates; for
    /// the initial state).
    fn load_vector(&mut self, t: f64) -> Result<Vec<f64>> {
        self.update_loads(t)?;
        let mut f = vec![0.0; self.model.dof_count()];
        for load in &self.nodal_loads {
            for k in 0..8 {
                f[load.dofs[k]] += load.values[k];
            }
        }
        // The pads' static offsets of a linearisation about the static state at t = 0.
        self.pad_branches.add_static(&mut f[..]);
        Ok(f)
    }

    /// Evaluates every load at time `t` [s] into the nodal-load buffers; errors when a load is
    /// off the meshed track.
    fn update_loads(&mut self, t: f64) -> Result<()> {
        for (i, load) in self.spec.loads.iter().enumerate() {
            let x = load.position(t);
            let force = load.force(t);
            let (dofs, weights) = consistent_load(&self.model.mesh, &self.model.section, x)
                .map_err(|_| {
                    Error::Numerical(format!(
                        "load[{i}] left the meshed track [{}, {}] m at t = {t} s (x = {x} m)",
                        self.model.mesh.start(),
                        self.model.mesh.end()
                    ))
                })?;
            self.load_force[i] = force;
            self.load_position[i] = x;
            let mut nodal = NodalLoad::default();
            let factors = match &self.two_rails {
                None => [1.0, 0.0],
                Some(_) => self.spec.loads[i].rail.factors(),
            };
            let right = self.two_rails.map_or(0, |t| t.right);
            for k in 0..4 {
                nodal.dofs[k] = dofs[k];
                nodal.values[k] = factors[0] * weights[k] * force;
                nodal.dofs[4 + k] = right + dofs[k];
                nodal.values[4 + k] = factors[1] * weights[k] * force;
            }
            self.nodal_loads[i] = nodal;
        }
        Ok(())
    }

    /// Advances one time step (allocation-free). Errors when a load leaves the track or the
    /// solution stops being finite (blow-up), naming the step and the time.
    pub fn advance(&mut self) -> Result<()> {
        let t = (self.step + 1) as f64 * self.spec.time.step;
        self.update_loads(t)?;
        let loads = &self.nodal_loads;
        let branches = &self.pad_branches;
        let family_branches = self.family_branches.as_mut();
        let add_loads = |f: &mut LoadVector<'_>| {
            for load in loads {
                for k in 0..8 {
                    f.add(load.dofs[k], load.values[k]);
                }
            }
            branches.add_history(f);
            if let Some(b) = family_branches {
                b.add_history(f);
            }
        };
        match self.interaction.as_mut() {
            Some(interaction) => interaction.step(&mut self.newmark, t, add_loads)?,
            None => self.newmark.step(add_loads),
        }
        // The one-rail pads' branches (empty on two rails, whose state may be the families').
        if let Some(u) = self.newmark.state().physical_displacement() {
            self.pad_branches.update(u);
        }
        if let Some(b) = self.family_branches.as_mut() {
            b.update(&self.newmark.state());
        }
        self.step += 1;
        let state = self.newmark.state();
        let finite = if self.step % 64 == 0 {
            state.displacement_is_finite()
        } else {
            state.displacement_samples_are_finite()
        };
        if !finite {
            return Err(Error::Numerical(format!(
                "the solution blew up (non-finite displacement) at step {} (t = {} s)",
                self.step, t
            )));
        }
        Ok(())
    }

    /// The pads' branch forces [N] for the envelopes: one per pad, on two rails the left rail's
    /// pads then the right rail's (empty without branches).
    fn branch_forces(&self) -> &[f64] {
        match &self.family_branches {
            Some(b) => b.forces(),
            None => self.pad_branches.forces(),
        }
    }

    /// Fills the probe buffers from the current state.
    fn sample_probes(&mut self) -> Result<()> {
        let state = self.newmark.state();
        let (u, v) = (
            |d: usize| state.displacement(d),
            |d: usize| state.velocity(d),
        );
        let contact_forces = self.interaction.as_ref().map_or(&[][..], |i| i.forces());
        for (i, probe) in self.probes.iter().enumerate() {
            let support = self.model.sleeper_supports[probe.sleeper];
            let (us, vs) = (u(probe.sleeper_dof), v(probe.sleeper_dof));
            let (ut, vt) = probe.roll_dof.map_or((0.0, 0.0), |d| (u(d), v(d)));
            let (rails, right, a) = match self.two_rails {
                None => (1, 0, 0.0),
                Some(t) => (2, t.right, t.half_seat_distance),
            };
            for (rail, sign) in [(0, 1.0), (1, -1.0)].into_iter().take(rails) {
                let offset = rail * right;
                let mut w = 0.0;
                let mut wv = 0.0;
                for k in 0..4 {
                    w += probe.weights[k] * u(offset + probe.dofs[k]);
                    wv += probe.weights[k] * v(offset + probe.dofs[k]);
                }
                let (seat, seat_v) = (us + sign * a * ut, vs + sign * a * vt);
                self.rail_displacement[i * rails + rail] = w;
                self.rail_velocity[i * rails + rail] = wv;
                let branch = match &self.family_branches {
                    Some(b) => b.force(rail, probe.sleeper),
                    None => self.pad_branches.force(probe.sleeper),
                };
                let (ur, vr) = (
                    probe.rail_at_sleeper.value(offset, u),
                    probe.rail_at_sleeper.value(offset, v),
                );
                self.pad_force[i * rails + rail] = support.pad_stiffness * (ur - seat)
                    + support.pad_damping * (vr - seat_v)
                    + branch;
                if !(w.is_finite() && wv.is_finite()) {
                    return Err(Error::Numerical(format!(
                        "the solution blew up (non-finite probe value) at step {} (t = {} s)",
                        self.step,
                        self.step as f64 * self.spec.time.step
                    )));
                }
            }
            self.sleeper_displacement[i] = us;
            match (self.two_rails, probe.contact) {
                // A hanging sleeper: its ballast force is the contact's.
                (None, Some(c)) => self.ballast_force[i] = contact_forces[c],
                (None, None) => {
                    self.ballast_force[i] =
                        support.ballast_stiffness * us + support.ballast_damping * vs;
                }
                (Some(_), _) => {
                    // The whole sleeper's ballast: twice the per-rail (half) share.
                    self.ballast_force[i] =
                        2.0 * (support.ballast_stiffness * us + support.ballast_damping * vs);
                    self.sleeper_roll[i] = ut;
                }
            }
        }
        Ok(())
    }

    /// What a run of this simulation records.
    pub fn layout(&self) -> RecordLayout {
        let mesh = &self.model.mesh;
        RecordLayout {
            probe_x: self.spec.output.probes.clone(),
            probe_sleeper_x: self
                .spec
                .output
                .probes
                .iter()
                .map(|&x| mesh.sleeper_x(mesh.nearest_sleeper(x)))
                .collect(),
            rail_x: mesh.node_positions(),
            sleeper_x: mesh.sleeper_positions(),
            rails: self.model.rail_count(),
            load_count: self.spec.loads.len(),
            expected_rows: self.spec.step_count() / self.spec.output.every + 1,
            expected_snapshots: self.spec.output.snapshot_times.len(),
            time_step: self.spec.time.step,
            scenario_text: self.spec.scenario_text.clone(),
            warnings: self.warnings.clone(),
            pad: self.model.pad.note.clone(),
            pad_fit_error: self.model.pad.is_fitted().then_some((
                self.model.pad.fit.error.magnitude,
                self.model.pad.fit.error.phase_deg,
            )),
            pad_preload: self.pad_preload.as_ref().map(|p| PadPreloadRecord {
                at_rest: p.at_rest,
                static_force: p.static_force.clone(),
                tangent_stiffness: p.tangent_stiffness.clone(),
                factor: p.factor.clone(),
            }),
        }
    }

    fn record_row(&mut self, recorder: &mut dyn Recorder, max: &mut f64) -> Result<()> {
        self.sample_probes()?;
        let t = self.time();
        for x in &self.rail_displacement {
            *max = max.max(x.abs());
        }
        recorder.probe_row(&ProbeRow {
            time: t,
            load_force: &self.load_force,
            load_position: &self.load_position,
            rail_displacement: &self.rail_displacement,
            rail_velocity: &self.rail_velocity,
            sleeper_displacement: &self.sleeper_displacement,
            sleeper_roll: &self.sleeper_roll,
            pad_force: &self.pad_force,
            ballast_force: &self.ballast_force,
        })?;
        if let Some(interaction) = &self.interaction {
            recorder.vehicle_row(&self.vehicle_buffers.fill(interaction, t))?;
        }
        Ok(())
    }

    /// The layout of the vehicles' record, in a run with vehicles or unilateral supports.
    pub fn vehicle_layout(&self) -> Option<crate::timedomain::VehicleLayout> {
        let mesh = &self.model.mesh;
        self.interaction.as_ref().map(|i| {
            let left = &self.spec.interaction.profile;
            // Two rails: the right rail's own surface, or the same as the left one.
            let right = (self.model.rail_count() == 2)
                .then(|| self.spec.interaction.right_profile.as_ref().unwrap_or(left));
            vehicle_record::layout(
                i,
                left,
                right,
                mesh.start(),
                mesh.end(),
                mesh.sleeper_positions(),
            )
        })
    }

    fn record_snapshot(&mut self, recorder: &mut dyn Recorder, max: &mut f64) -> Result<()> {
        let state = self.newmark.state();
        let nodes = self.model.mesh.node_count();
        let rails = self.model.rail_count();
        for rail in 0..rails {
            let offset = self.model.rail_offset(rail);
            for node in 0..nodes {
                let w = state.displacement(offset + 2 * node);
                self.snapshot_rail[node * rails + rail] = w;
                *max = max.max(w.abs());
            }
        }
        if !self.snapshot_rail.iter().all(|x| x.is_finite()) {
            return Err(Error::Numerical(format!(
                "the solution blew up (non-finite displacement) at step {} (t = {} s)",
                self.step,
                self.time()
            )));
        }
        for (s, z) in self.snapshot_bounce.iter_mut().enumerate() {
            *z = state.displacement(self.model.bounce_dof(s));
        }
        for (s, t) in self.snapshot_roll.iter_mut().enumerate() {
            if let Some(dof) = self.model.roll_dof(s) {
                *t = state.displacement(dof);
            }
        }
        recorder.snapshot(&Snapshot {
            time: self.time(),
            rail_displacement: &self.snapshot_rail,
            sleeper_displacement: &self.snapshot_bounce,
            sleeper_roll: &self.snapshot_roll,
        })
    }

    /// Copies the whole evolving state of the run (module [`crate::timedomain::state`]) into
    /// `into`: the step, the track's integrator, the pads' branches, the contacts. The
    /// envelopes and the recording's position belong to the run loop
    /// ([`Simulation::run_resumable`] fills them in its checkpoints). Allocation-free once
    /// `into` has the lengths.
    pub fn capture_state(&self, into: &mut RunState) {
        into.step = self.step;
        self.newmark.save_state(&mut into.track);
        self.pad_branches.save_state(&mut into.pad_branches);
        match &self.family_branches {
            Some(b) => b.save_state(into.family_branches.get_or_insert_with(Default::default)),
            None => into.family_branches = None,
        }
        match &self.interaction {
            Some(i) => i.save_state(into.contacts.get_or_insert_with(Default::default)),
            None => into.contacts = None,
        }
    }

    /// Sets the evolving state captured by [`Simulation::capture_state`] from a simulation of
    /// the same run; errors when it is of another model (another number of DOFs, pads,
    /// contacts) or past the run's last step.
    fn restore_state(&mut self, from: &RunState) -> Result<()> {
        let total = self.spec.step_count();
        if from.step > total {
            return Err(Error::Numerical(format!(
                "the run state is at step {}, past the run's last step {total}",
                from.step
            )));
        }
        self.newmark.restore_state(&from.track)?;
        self.pad_branches.restore_state(&from.pad_branches)?;
        match (self.family_branches.as_mut(), &from.family_branches) {
            (Some(b), Some(s)) => b.restore_state(s)?,
            (None, None) => {}
            _ => {
                return Err(Error::Numerical(
                    "the run state's two-rail pad branches do not match the run's".into(),
                ))
            }
        }
        match (self.interaction.as_mut(), &from.contacts) {
            (Some(i), Some(s)) => i.restore_state(s)?,
            (None, None) => {}
            _ => {
                return Err(Error::Numerical(
                    "the run state's contacts do not match the run's".into(),
                ))
            }
        }
        self.step = from.step;
        Ok(())
    }

    /// Runs from t = 0 to the end: `recorder.begin`, a probe row at t = 0 and every
    /// `output.every`-th step, snapshots at the first step at or after each requested time,
    /// `recorder.finish`. `progress(done, total)` is called now and then (steps); setting
    /// `cancel` stops the run promptly with [`Error::Cancelled`].
    pub fn run(
        &mut self,
        recorder: &mut dyn Recorder,
        progress: &mut dyn FnMut(usize, usize),
        cancel: &AtomicBool,
    ) -> Result<RunSummary> {
        self.run_resumable(None, None, recorder, progress, cancel)
    }

    /// As [`Simulation::run`], with checkpoints and resumption: every `checkpoint_every` steps
    /// (not at the last one) the whole state of the run goes to [`Recorder::checkpoint`],
    /// after that step's rows and snapshots; with `resume`, a state given there by a run of
    /// the same scenario, the run continues after that state's step (`recorder.begin` is
    /// called as for a fresh run, but no row or snapshot up to that step: a checkpointing
    /// recorder replays them) and records exactly what the uninterrupted run would have, bit
    /// for bit. The summary's wall time is that of the stepping summed over both runs.
    pub fn run_resumable(
        &mut self,
        resume: Option<&RunState>,
        checkpoint_every: Option<usize>,
        recorder: &mut dyn Recorder,
        progress: &mut dyn FnMut(usize, usize),
        cancel: &AtomicBool,
    ) -> Result<RunSummary> {
        self.reset()?;
        let total = self.spec.step_count();
        let every = self.spec.output.every;
        let snapshot_steps = self.spec.snapshot_steps();
        let layout = self.layout();
        recorder.begin(&layout)?;
        if let Some(vehicles) = self.vehicle_layout() {
            recorder.begin_vehicles(&vehicles)?;
        }
        let started = std::time::Instant::now();
        let mut max = 0.0f64;
        let mut next_snapshot = 0usize;
        let report_every = (total / 500).max(1);
        let mut envelopes = EnvelopeTracker::new(&self.model, &self.hanging);
        let mut wheels = WheelExtremes::new(
            self.interaction
                .as_ref()
                .map_or(0, Interaction::wheel_count),
        );
        let mut wall_before = 0.0;
        match resume {
            None => {
                self.update_loads(0.0)?;
                self.record_row(recorder, &mut max)?;
                while next_snapshot < snapshot_steps.len() && snapshot_steps[next_snapshot] == 0 {
                    self.record_snapshot(recorder, &mut max)?;
                    next_snapshot += 1;
                }
                envelopes.update_with_pad_branches(
                    &self.newmark.state(),
                    self.interaction.as_ref().map_or(&[][..], |i| i.forces()),
                    self.branch_forces(),
                );
                wheels.update(self.interaction.as_ref().map_or(&[][..], |i| i.forces()));
            }
            Some(state) => {
                self.restore_state(state)?;
                envelopes.restore_state(&state.envelopes)?;
                wheels.restore_state(&state.wheels)?;
                let position = &state.record;
                let snapshots_due = snapshot_steps.iter().filter(|&&k| k <= state.step).count();
                if position.rows != state.step / every + 1 || position.snapshots != snapshots_due {
                    return Err(Error::Numerical(format!(
                        "the run state at step {} has recorded {} row(s) and {} snapshot(s), \
                         the run records {} and {} by then",
                        state.step,
                        position.rows,
                        position.snapshots,
                        state.step / every + 1,
                        snapshots_due
                    )));
                }
                max = position.max_rail_displacement;
                next_snapshot = position.snapshots;
                wall_before = position.wall_time;
            }
        }
        let first = self.step + 1;
        let mut saved = RunState::default();
        progress(self.step, total);
        for k in first..=total {
            if cancel.load(Ordering::Relaxed) {
                return Err(Error::Cancelled {
                    step: self.step,
                    time: self.time(),
                });
            }
            self.advance()?;
            envelopes.update_with_pad_branches(
                &self.newmark.state(),
                self.interaction.as_ref().map_or(&[][..], |i| i.forces()),
                self.branch_forces(),
            );
            wheels.update(self.interaction.as_ref().map_or(&[][..], |i| i.forces()));
            if k % every == 0 {
                self.record_row(recorder, &mut max)?;
            }
            while next_snapshot < snapshot_steps.len() && snapshot_steps[next_snapshot] == k {
                self.record_snapshot(recorder, &mut max)?;
                next_snapshot += 1;
            }
            if k % report_every == 0 || k == total {
                progress(k, total);
            }
            if checkpoint_every.is_some_and(|n| k % n == 0 && k < total) {
                self.capture_state(&mut saved);
                envelopes.save_state(&mut saved.envelopes);
                wheels.save_state(&mut saved.wheels);
                saved.record = RecordPosition {
                    rows: k / every + 1,
                    snapshots: next_snapshot,
                    max_rail_displacement: max,
                    wall_time: wall_before + started.elapsed().as_secs_f64(),
                };
                recorder.checkpoint(&saved)?;
            }
        }
        if !self.newmark.state().displacement_is_finite() {
            return Err(Error::Numerical(format!(
                "the solution blew up (non-finite displacement) by step {} (t = {} s)",
                self.step,
                self.time()
            )));
        }
        // The wheels' extremes are tracked at every step (and kept by checkpoints): the
        // absurd-force check reads its peak from them.
        let wheels = wheels.summaries(self.interaction.as_ref(), self.spec.time.step);
        let peak_contact_force = wheels
            .iter()
            .map(|w| w.max_contact_force)
            .fold(0.0, f64::max);
        let summary = RunSummary {
            steps: total,
            wall_time: wall_before + started.elapsed().as_secs_f64(),
            max_rail_displacement: max,
            warnings: absurd_results(max, peak_contact_force),
            wheels,
        };
        recorder.envelopes(envelopes.envelopes())?;
        recorder.finish(&summary)?;
        Ok(summary)
    }
}

/// A rail deflection beyond which a result is absurd [m]: real track deflects 0.5-5 mm under a
/// wheel (Esveld, "Modern Railway Track" 2001, ch. 5; Knothe & Grassie 1993), a hanging
/// sleeper or a soft subgrade a few more; 50 mm is ten times the softest.
pub const ABSURD_RAIL_DISPLACEMENT: f64 = 0.05;

/// A wheel-rail contact force beyond which a result is absurd [N]: static wheel loads are
/// 50-150 kN and the P1 force of a severe dipped joint or wheel flat reaches 3-5 times that
/// (Jenkins et al. 1974; Thompson, "Railway Noise and Vibration" 2009), below 1 MN; 10 MN is
/// ten times that.
pub const ABSURD_CONTACT_FORCE: f64 = 1.0e7;

/// The [`Warning::AbsurdResult`]s of a run whose largest rail displacement is
/// `max_rail_displacement` [m] and largest wheel-rail contact force `max_contact_force` [N]
/// (over [`ABSURD_RAIL_DISPLACEMENT`], over [`ABSURD_CONTACT_FORCE`]).
pub fn absurd_results(max_rail_displacement: f64, max_contact_force: f64) -> Vec<Warning> {
    let mut warnings = Vec::new();
    if max_rail_displacement > ABSURD_RAIL_DISPLACEMENT {
        warnings.push(Warning::AbsurdResult(Absurd {
            quantity: "the largest rail displacement".into(),
            value: max_rail_displacement,
            limit: ABSURD_RAIL_DISPLACEMENT,
            unit: "m".into(),
            hint: "check the stiffnesses and loads for a unit slip (the warnings above may \
                   name one)"
                .into(),
        }));
    }
    if max_contact_force > ABSURD_CONTACT_FORCE {
        warnings.push(Warning::AbsurdResult(Absurd {
            quantity: "the largest wheel-rail contact force".into(),
            value: max_contact_force,
            limit: ABSURD_CONTACT_FORCE,
            unit: "N".into(),
            hint: "check the wheel loads, masses, irregularity depths and the time step".into(),
        }));
    }
    warnings
}

/// The assembled model of a run, complete before anything is factored: the track's model
/// with its hanging sleepers' ballast taken out of `K` and `C` (they become unilateral
/// contacts) and each pad linearised about its static state when the run asks for it. After
/// [`RunModel::assemble`] the model is never changed.
pub struct RunModel {
    /// The model.
    pub model: TrackModel,
    /// The unilateral supports: (sleeper mesh index, its contact).
    pub supports: Vec<(usize, SupportSetup)>,
    /// The pads' linearisation about their static state (`None`: as assembled).
    pub pad_preload: Option<PadPreload>,
    /// The run's warnings ([`RunSpec::validate`]'s, the pad's, the linearisation's).
    pub warnings: Vec<Warning>,
}

impl RunModel {
    /// Assembles the model of `spec` on `track` (module docs of [`crate::fe::assemble`]),
    /// with its hanging sleepers ([`run_supports`]) and its pads linearised about their static
    /// state under the loads at t = 0 ([`PadPreload::for_run`]).
    pub fn assemble(track: &Track, spec: &RunSpec) -> Result<RunModel> {
        let mut warnings = spec.scenario_warnings.clone();
        warnings.extend(spec.validate(track)?);
        let mesh = spec.mesh(track)?;
        let line = spec.support_line(track, &mesh)?;
        let dt = spec.time.step;
        let band = run_band_hz(dt, spec.time.duration);
        let mut model = TrackModel::for_run(track, mesh, spec.mesh.absorbing, &line, band, dt)?;
        // Hanging sleepers: their ballast leaves K and C (before the factorisation) and
        // becomes a unilateral contact of the Interaction.
        let supports = run_supports(&mut model, spec)?;
        warnings.extend(model.pad.warnings.iter().cloned());
        // A pad with a static curve, in a run from the static state: each pad linearised about
        // its own static force under the loads at t = 0 (its law scaled, its static offset).
        let pad_preload =
            PadPreload::for_run(track, spec, &mut model, !supports.is_empty(), &mut warnings)?;
        Ok(RunModel {
            model,
            supports,
            pad_preload,
            warnings,
        })
    }
}

/// The pads' Maxwell branches of a run on `model` with time step `dt` [s]: their instantaneous
/// stiffness enters K_eff (factored once), their history the right-hand side of each step. On
/// two rails they are carried in the family coordinates (`two_rail_branches`) and the one-rail
/// set is empty (the pads are not linearised per pad there: `PadPreload::for_run` is `None`).
fn pad_branch_sets(
    model: &TrackModel,
    pad_preload: Option<&PadPreload>,
    dt: f64,
) -> Result<(PadBranches, Option<FamilyPadBranches>)> {
    let series = model.pad.series().clone();
    let family_branches = match &model.two_rails {
        Some(_) => FamilyPadBranches::new(model, &series, dt)?,
        None => None,
    };
    // The one-rail pads' rail sides (a seat of a width: its average) and sleepers.
    let (rails, sleepers): (Vec<_>, Vec<_>) = if model.two_rails.is_some() {
        (Vec::new(), Vec::new())
    } else {
        (0..model.mesh.sleepers)
            .map(|s| (model.pad_rail(s), model.mesh.sleeper_dof(s)))
            .unzip()
    };
    let per_pad = pad_preload.map_or(Vec::new(), |p| p.series(&series));
    let mut pad_branches =
        PadBranches::on_rails(&rails, &sleepers, |p| per_pad.get(p).unwrap_or(&series), dt);
    if let Some(p) = pad_preload {
        pad_branches.set_static_offset(&p.offset);
    }
    Ok((pad_branches, family_branches))
}

/// The track's integrator: K_eff formed from `stiffness` (the model's, with the one-rail
/// branches' instantaneous stiffness) or, on two rails with the family solver, from the family
/// chains (with the family branches').
fn integrator(
    model: &TrackModel,
    stiffness: &crate::fe::compact::AssembledMatrix,
    family_branches: Option<&FamilyPadBranches>,
    spec: &RunSpec,
    solver: SolverKind,
) -> Result<Newmark> {
    if family_branches.is_some() && solver != SolverKind::BlockChain {
        return Err(Error::invalid(
            "solver",
            "faer",
            "a two-rail track with a pad law with relaxation runs on the family solver \
             (its branches' instantaneous stiffness is formed in the family chains)",
        ));
    }
    match (&model.two_rails, solver) {
        (Some(two), SolverKind::BlockChain) => {
            let with_branches = family_branches.map(|b| b.instantaneous_families(&two.families));
            Newmark::with_families(
                &model.stiffness,
                with_branches.as_ref().unwrap_or(&two.families),
                &model.mesh,
                spec.time.newmark(),
            )
        }
        _ => Newmark::new(
            &model.mass,
            &model.damping,
            stiffness,
            spec.time.newmark(),
            solver,
            Some(&model.mesh),
        ),
    }
}

/// The contacts of a run (vehicles' wheels, unilateral `supports`), `None` without: their
/// flexibility from the stiffness K_eff is formed from (`stiffness`, with the branches'
/// instantaneous stiffness; on two rails with branches the physical pads', the family chains'
/// K_eff transformed back), the branches' history in the loads of each step.
fn interaction(
    model: &TrackModel,
    stiffness: &crate::fe::compact::AssembledMatrix,
    family_branches: Option<&FamilyPadBranches>,
    spec: &RunSpec,
    supports: Vec<(usize, SupportSetup)>,
) -> Result<Option<Interaction>> {
    if spec.interaction.vehicles.is_empty() && supports.is_empty() {
        return Ok(None);
    }
    let physical_with_branches = family_branches.map(|b| b.instantaneous_physical(model));
    let stiffness = physical_with_branches.as_ref().unwrap_or(stiffness);
    let setups: Vec<SupportSetup> = supports.into_iter().map(|(_, s)| s).collect();
    // A surface per rail: the right rail's own when an irregularity names a rail.
    let profiles = spec.interaction.rail_profiles(model.rail_count());
    Interaction::on_rails(
        model,
        stiffness,
        spec.time.newmark(),
        &spec.interaction.vehicles,
        &setups,
        profiles,
    )
    .map(Some)
}

/// The probes of `spec` on `model`; with contacts, a probe over a hanging sleeper reads its
/// ballast force from the sleeper's contact (`hanging`: sleeper, contact index).
fn probes(
    model: &TrackModel,
    spec: &RunSpec,
    hanging: &[(usize, usize)],
    contacts: bool,
) -> Result<Vec<Probe>> {
    let mesh = &model.mesh;
    spec.output
        .probes
        .iter()
        .map(|&x| {
            let (dofs, weights) = consistent_load(mesh, &model.section, x)?;
            let sleeper = mesh.nearest_sleeper(x);
            let contact = hanging
                .iter()
                .find(|(s, _)| contacts && *s == sleeper)
                .map(|(_, c)| *c);
            Ok(Probe {
                dofs,
                weights,
                rail_at_sleeper: model.pad_rail(sleeper),
                sleeper_dof: model.bounce_dof(sleeper),
                roll_dof: model.roll_dof(sleeper),
                sleeper,
                contact,
            })
        })
        .collect()
}

/// Static deflection of the rail [m] at `response_x` [m] under point forces `(x [m], F [N])`,
/// on the meshed `model` (one sparse Cholesky solve of `K u = f`).
pub fn static_deflection(
    model: &TrackModel,
    forces: &[(f64, f64)],
    response_x: f64,
) -> Result<f64> {
    let mut f = vec![0.0; model.dof_count()];
    for &(x, force) in forces {
        let (dofs, weights) = consistent_load(&model.mesh, &model.section, x)?;
        for k in 0..4 {
            f[dofs[k]] += force * weights[k];
        }
    }
    model.stiffness.solve_positive_definite(&mut f)?;
    interpolate_deflection(&model.mesh, &model.section, &f, response_x)
}
