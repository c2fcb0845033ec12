//! Vehicle–track interaction and other local contacts inside the factor-once Newmark step of
//! the track: wheels on the rail (each vehicle a small linear model with its own Newmark
//! integrator, same parameters) and unilateral supports (a hanging sleeper on its ballast).
//!
//! Each step (the mechanism of [`crate::newmark::local`]):
//! 1. the linear trial states: the track's `u*` ([`Newmark::predict`], with the external
//!    loads) and each vehicle's `z*` (with its constant loads);
//! 2. for every contact its load vector on the track (a wheel: the rail element's shape
//!    functions at the wheel's position, as a moving load; a support: the sleeper's DOF), the
//!    track's response to it from the selected inverse of `K_eff`
//!    ([`crate::newmark::flexibility`]), the condensed compliance
//!    `A = N^T K_eff^-1 N + B^T K_v,eff^-1 B + C_p` (`C_p`: the rail element's particular
//!    compliance at the wheels, [`particular_compliance`], the deflection inside the element
//!    that its shape functions do not carry; nonzero between two wheels only on one element)
//!    and the trial compressions
//!    (wheel: `delta* = z*_wheel - N^T u* + r(x) - e(s)`; support: `delta* = N^T u* - gap`);
//! 3. Newton on the contact forces ([`LocalSolver`]); a step that does not converge is an
//!    error naming the contact and the time;
//! 4. the responses to the forces are added to the trial states (`u = u* + K_eff^-1 N F`:
//!    the exact solution of the step with the forces included, since the step is linear in
//!    the loads), and every integrator commits.
//!
//! Sign conventions: a wheel's contact force `F >= 0` (compression) pushes the rail down
//! (`+N F` on the track) and the wheel up (`-F` on its DOF); a support's force pushes the
//! sleeper up (`-N F`).

use nalgebra_sparse::CscMatrix;

use crate::contact::ContactLaw;
use crate::error::{Error, Result};
use crate::fe::assemble::TrackModel;
use crate::fe::element::particular_compliance;
use crate::fe::loads::consistent_load;
use crate::irregularity::{RailProfile, WheelFlat};
use crate::linalg::{copy_into, restore_into};
use crate::newmark::flexibility::{ChainInverse, ChainLayout, Coupling, Response};
use crate::newmark::local::{LocalFailure, LocalSolver};
use crate::newmark::{
    effective_stiffness, FaerCholesky, LoadVector, Newmark, NewmarkParameters, SolverKind,
};
use crate::timedomain::state::{ContactState, IntegratorState};
use crate::vehicle::{Vehicle, VehicleModel};

/// Most fixed-point iterations of the static wheel loads ([`Interaction::start`]).
const STATIC_ITERATIONS: usize = 100;
/// Their convergence: the largest change of a wheel load below this fraction of the largest
/// static wheel load.
const STATIC_TOLERANCE: f64 = 1e-13;

/// A vehicle with its contact law and the defects of its wheels.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleSetup {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The wheel–rail contact law of all its wheels.
    pub contact: ContactLaw,
    /// Wheel defects: (wheel index, counted from the leading wheel, 0-based; flat).
    pub defects: Vec<(usize, WheelFlat)>,
}

/// A unilateral support of one DOF of the track (a hanging sleeper on its ballast): its
/// compression is `u_dof - gap`, its force pushes the DOF up.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportSetup {
    /// The track DOF (a sleeper's vertical displacement).
    pub dof: usize,
    /// Gap [m] the DOF must move down before the support carries it (>= 0).
    pub gap: f64,
    /// The support's law (a unilateral linear spring-dashpot: the ballast's stiffness and
    /// damping, `tension = false`).
    pub law: ContactLaw,
    /// A label for errors and output (e.g. `"hanging_sleeper[0] (sleeper 100)"`).
    pub label: String,
}

struct VehicleRun {
    setup: VehicleSetup,
    model: VehicleModel,
    mass: CscMatrix<f64>,
    damping: CscMatrix<f64>,
    stiffness: CscMatrix<f64>,
    newmark: Newmark,
    /// `K_v,eff^-1 e_wheel` per wheel (dense, the vehicle's DOFs).
    responses: Vec<Vec<f64>>,
    /// `V_jk`, row-major per wheel pair.
    compliance: Vec<f64>,
    /// Index of its first wheel among the contacts.
    first_contact: usize,
    /// Constant loads plus the contact forces of the start (for `set_state`).
    start_force: Vec<f64>,
}

struct WheelContact {
    vehicle: usize,
    wheel: usize,
    /// The rail it rolls on (0: the only or the left rail, 1: the right rail).
    rail: usize,
    dof: usize,
    offset: f64,
    defect: Option<WheelFlat>,
    coupling: Coupling,
    response: Response,
    position: f64,
    /// Element under the wheel and the local coordinate in it.
    element: usize,
    xi: f64,
    /// The element's particular compliance at the contact point [m/N]
    /// ([`particular_compliance`]), in series with the mesh's point compliance.
    particular: f64,
    irregularity: f64,
    rail_displacement: f64,
}

struct SupportContact {
    setup: SupportSetup,
    coupling: Coupling,
    response: Response,
}

/// The contacts of a run and their solver (module docs).
pub struct Interaction {
    model_mesh: crate::mesh::Mesh,
    section: crate::fe::element::BeamSection,
    layout: ChainLayout,
    flexibility: ChainInverse,
    vehicles: Vec<VehicleRun>,
    wheels: Vec<WheelContact>,
    supports: Vec<SupportContact>,
    /// The surface of each rail.
    profiles: Vec<RailProfile>,
    /// DOF offset of each rail ([`TrackModel::rail_offset`]).
    rail_offsets: Vec<usize>,
    solver: LocalSolver,
    force: Vec<f64>,
    compression: Vec<f64>,
    velocity_slope: f64,
    time: f64,
    iterations: usize,
    max_iterations: usize,
    static_loads: Vec<f64>,
}

/// Where a contact point at `x` [m] acts on the rail: its load vector (the element's shape
/// functions, as a moving load), the element and the local coordinate in it; `None` off the
/// mesh.
fn rail_coupling(
    model_mesh: &crate::mesh::Mesh,
    section: &crate::fe::element::BeamSection,
    x: f64,
    rail_offset: usize,
) -> Option<(Coupling, usize, f64)> {
    let (element, xi) = model_mesh.locate(x)?;
    let (mut dofs, weights) = consistent_load(model_mesh, section, x).ok()?;
    for d in dofs.iter_mut() {
        *d += rail_offset;
    }
    Some((Coupling::new(&dofs, &weights), element, xi))
}

impl Interaction {
    /// Prepares the contacts of `vehicles` and `supports` on the track `model`, whose
    /// integrator uses `parameters`; `profile` is the rail's surface (on two rails: of both
    /// rails). Builds each vehicle's integrator and the selected inverse of the track's
    /// effective stiffness (the same matrix the track's integrator factors). Errors when a
    /// wheel starts off the track, a defect names a wheel the vehicle does not have, or a DOF
    /// is out of range.
    pub fn new(
        model: &TrackModel,
        parameters: NewmarkParameters,
        vehicles: &[VehicleSetup],
        supports: &[SupportSetup],
        profile: RailProfile,
    ) -> Result<Self> {
        Self::with_stiffness(
            model,
            &model.stiffness,
            parameters,
            vehicles,
            supports,
            profile,
        )
    }

    /// As [`Interaction::new`] for a track whose integrator forms `K_eff` from `stiffness`
    /// [N/m, ...] instead of the model's own: the model's stiffness plus the pads' Maxwell
    /// branches' instantaneous stiffness ([`crate::fe::PadBranches::instantaneous_stiffness`]),
    /// so that the contacts' flexibility is that of exactly the matrix the track's integrator
    /// factors. The branches' history is then part of the track's loads of each step (the
    /// `add_loads` of [`Interaction::step`]) and the caller advances the branches after it.
    pub fn with_stiffness(
        model: &TrackModel,
        stiffness: &CscMatrix<f64>,
        parameters: NewmarkParameters,
        vehicles: &[VehicleSetup],
        supports: &[SupportSetup],
        profile: RailProfile,
    ) -> Result<Self> {
        let profiles = vec![profile; model.rail_count()];
        Self::on_rails(model, stiffness, parameters, vehicles, supports, profiles)
    }

    /// As [`Interaction::with_stiffness`] with a surface per rail (`profiles`: one per rail of
    /// `model`, left then right). On a two-rail track every vehicle is the whole vehicle built
    /// from its per-rail half ([`VehicleModel::on_two_rails`]): each wheel a wheelset with a
    /// wheel on each rail (contacts ordered by wheelset, left then right); a wheel defect is
    /// on both wheels of its wheelset (a flat comes from the wheelset sliding: both wheels
    /// at the same angle).
    pub fn on_rails(
        model: &TrackModel,
        stiffness: &CscMatrix<f64>,
        parameters: NewmarkParameters,
        vehicles: &[VehicleSetup],
        supports: &[SupportSetup],
        profiles: Vec<RailProfile>,
    ) -> Result<Self> {
        let rails = model.rail_count();
        if profiles.len() != rails {
            return Err(Error::Numerical(format!(
                "{} rail profile(s) for a track with {rails} rail(s)",
                profiles.len()
            )));
        }
        let rail_offsets: Vec<usize> = (0..rails).map(|r| model.rail_offset(r)).collect();
        let vehicle_model = |v: &Vehicle| {
            let half = v.model();
            if rails == 2 {
                half.on_two_rails()
            } else {
                half
            }
        };
        let [a0, a1, ..] = parameters.coefficients();
        let layout = model.chain_layout();
        let effective = effective_stiffness(&model.mass, &model.damping, stiffness, a0, a1);
        let wheel_total: usize = vehicles
            .iter()
            .map(|v| vehicle_model(&v.vehicle).wheel_count())
            .sum();
        let mut flexibility =
            ChainInverse::new(&effective, &layout, 2 * wheel_total + supports.len() + 2)?;
        let mut runs = Vec::with_capacity(vehicles.len());
        let mut wheels = Vec::new();
        for (v, setup) in vehicles.iter().enumerate() {
            let key = format!("vehicle[{v}]");
            setup.vehicle.validate(&key)?;
            setup.contact.validate("contact")?;
            if setup.contact.is_damped() {
                return Err(Error::invalid(
                    "contact.damping",
                    "(damped)",
                    "a wheel-rail contact law has no damping",
                ));
            }
            let axles = setup.vehicle.model().wheel_count();
            let vm = vehicle_model(&setup.vehicle);
            for (wheel, flat) in &setup.defects {
                if *wheel >= axles {
                    return Err(Error::invalid(
                        "wheel_defect.wheel",
                        wheel + 1,
                        &format!("{key} has {axles} wheel(s), numbered from 1"),
                    ));
                }
                flat.validate("wheel_defect")?;
            }
            let mass = VehicleModel::to_csc(&vm.mass);
            let damping = VehicleModel::to_csc(&vm.damping);
            let stiffness = VehicleModel::to_csc(&vm.stiffness);
            let mut newmark = Newmark::new(
                &mass,
                &damping,
                &stiffness,
                parameters,
                SolverKind::FaerCholesky,
                None,
            )?;
            let n = vm.dof_count();
            let nw = vm.wheel_count();
            let mut responses = Vec::with_capacity(nw);
            for &dof in &vm.wheel_dofs {
                let mut e = vec![0.0; n];
                e[dof] = 1.0;
                newmark.solve_effective(&mut e);
                responses.push(e);
            }
            let mut compliance = vec![0.0; nw * nw];
            for j in 0..nw {
                for k in 0..nw {
                    compliance[j * nw + k] =
                        0.5 * (responses[k][vm.wheel_dofs[j]] + responses[j][vm.wheel_dofs[k]]);
                }
            }
            let first_contact = wheels.len();
            for w in 0..nw {
                let offset = vm.wheel_offsets[w];
                let rail = vm.wheel_rails[w];
                // The wheel's index in the per-rail half (its wheelset on two rails).
                let axle = if rails == 2 { w / 2 } else { w };
                let x = setup.vehicle.wheel_position(offset, 0.0);
                if rail_coupling(&model.mesh, &model.section, x, 0).is_none() {
                    return Err(Error::invalid(
                        &format!("{key}.start"),
                        setup.vehicle.start,
                        &format!(
                            "wheel {} would start at x = {x} m, off the meshed track [{}, {}] m",
                            w + 1,
                            model.mesh.start(),
                            model.mesh.end()
                        ),
                    ));
                }
                wheels.push(WheelContact {
                    vehicle: v,
                    wheel: axle,
                    rail,
                    dof: vm.wheel_dofs[w],
                    offset,
                    defect: setup
                        .defects
                        .iter()
                        .find(|(i, _)| *i == axle)
                        .map(|(_, f)| *f),
                    coupling: Coupling::default(),
                    response: flexibility.new_response(),
                    position: x,
                    element: 0,
                    xi: 0.0,
                    particular: 0.0,
                    irregularity: 0.0,
                    rail_displacement: 0.0,
                });
            }
            runs.push(VehicleRun {
                setup: setup.clone(),
                start_force: vm.load.clone(),
                model: vm,
                mass,
                damping,
                stiffness,
                newmark,
                responses,
                compliance,
                first_contact,
            });
        }
        let mut support_runs = Vec::with_capacity(supports.len());
        for s in supports {
            if s.dof >= model.dof_count() {
                return Err(Error::Numerical(format!(
                    "{}: DOF {} out of range",
                    s.label, s.dof
                )));
            }
            s.law.validate(&s.label)?;
            crate::error::require_non_negative(&format!("{}.gap", s.label), s.gap, "[m]")?;
            let coupling = Coupling::single(s.dof, 1.0);
            let mut response = flexibility.new_response();
            flexibility.response(&coupling, &mut response);
            support_runs.push(SupportContact {
                setup: s.clone(),
                coupling,
                response,
            });
        }
        let contacts = wheels.len() + support_runs.len();
        let mut static_loads = Vec::with_capacity(wheels.len());
        for run in &runs {
            static_loads.extend(run.model.static_wheel_loads()?);
        }
        Ok(Interaction {
            static_loads,
            model_mesh: model.mesh.clone(),
            section: model.section,
            layout,
            flexibility,
            vehicles: runs,
            wheels,
            supports: support_runs,
            profiles,
            rail_offsets,
            solver: LocalSolver::new(contacts),
            force: vec![0.0; contacts],
            compression: vec![0.0; contacts],
            velocity_slope: a1,
            time: 0.0,
            iterations: 0,
            max_iterations: 0,
        })
    }

    /// Number of contacts (wheels, then supports).
    pub fn contact_count(&self) -> usize {
        self.wheels.len() + self.supports.len()
    }

    /// Number of wheel contacts.
    pub fn wheel_count(&self) -> usize {
        self.wheels.len()
    }

    /// Number of rails the wheels run on: 1, or 2 (a wheel on each rail of a wheelset).
    pub fn rail_count(&self) -> usize {
        self.rail_offsets.len()
    }

    /// Number of vehicles.
    pub fn vehicle_count(&self) -> usize {
        self.vehicles.len()
    }

    /// Labels of the unilateral supports.
    pub fn support_labels(&self) -> impl Iterator<Item = &str> + '_ {
        self.supports.iter().map(|s| s.setup.label.as_str())
    }

    /// The static load of each wheel [N] (by statics of its vehicle under gravity and its
    /// static loads: the contact force of the static equilibrium).
    pub fn static_wheel_loads(&self) -> &[f64] {
        &self.static_loads
    }

    /// Updates the wheels' positions, load vectors and irregularities at time `t` [s].
    fn place_wheels(&mut self, t: f64) -> Result<()> {
        for (j, w) in self.wheels.iter_mut().enumerate() {
            let vehicle = &self.vehicles[w.vehicle].setup.vehicle;
            let x = vehicle.wheel_position(w.offset, t);
            let offset = self.rail_offsets[w.rail];
            let (coupling, element, xi) =
                rail_coupling(&self.model_mesh, &self.section, x, offset).ok_or_else(|| {
                Error::Numerical(format!(
                    "vehicle[{}] wheel {} (contact {j}) left the meshed track [{}, {}] m at t = {t} s \
                     (x = {x} m)",
                    w.vehicle,
                    w.wheel + 1,
                    self.model_mesh.start(),
                    self.model_mesh.end()
                ))
            })?;
            w.coupling = coupling;
            w.element = element;
            w.xi = xi;
            w.particular = particular_compliance(
                &self.section,
                self.model_mesh.element_length(element),
                xi,
                xi,
            );
            w.position = x;
            let e = w.defect.map_or(0.0, |f| f.drop(vehicle.rolled(t)));
            w.irregularity = self.profiles[w.rail].elevation(x) - e;
        }
        Ok(())
    }

    /// The particular (within-element) compliance between wheels `j` and `k` [m/N]: nonzero
    /// only when both are on the same element ([`particular_compliance`]).
    fn wheel_particular(&self, j: usize, k: usize) -> f64 {
        let (a, b) = (&self.wheels[j], &self.wheels[k]);
        if j == k {
            a.particular
        } else if a.element == b.element && a.rail == b.rail {
            particular_compliance(
                &self.section,
                self.model_mesh.element_length(a.element),
                a.xi,
                b.xi,
            )
        } else {
            0.0
        }
    }

    /// The rail displacement under wheel `j` [m]: the mesh's `N^T u` plus the within-element
    /// deflection under the wheel forces `force` on its element.
    fn rail_under_wheel(&self, j: usize, u: &[f64], force: &[f64]) -> f64 {
        let mut w = self.wheels[j].coupling.dot(u);
        for (k, f) in force.iter().enumerate().take(self.wheels.len()) {
            w += self.wheel_particular(j, k) * f;
        }
        w
    }

    /// The label of wheel contact `j`: `vehicle[0] wheel 3` (one rail), `vehicle[0] wheel 3
    /// left` (two rails: the wheel of wheelset 3 on the left rail).
    pub fn wheel_label(&self, j: usize) -> String {
        let w = &self.wheels[j];
        let side = match (self.rail_offsets.len(), w.rail) {
            (1, _) => "",
            (_, 0) => " left",
            _ => " right",
        };
        format!("vehicle[{}] wheel {}{side}", w.vehicle, w.wheel + 1)
    }

    fn describe(&self, contact: usize) -> String {
        if contact < self.wheels.len() {
            format!(
                "{} at x = {} m",
                self.wheel_label(contact),
                self.wheels[contact].position
            )
        } else {
            self.supports[contact - self.wheels.len()]
                .setup
                .label
                .clone()
        }
    }

    fn failure(&self, e: LocalFailure, t: f64) -> Error {
        Error::Numerical(format!(
            "the contact forces did not converge at t = {t} s: {} (residual {:e} m after {} \
             Newton iterations{})",
            self.describe(e.contact),
            e.residual,
            e.iterations,
            if e.stalled {
                ", the line search could not reduce it"
            } else {
                ""
            }
        ))
    }

    /// The initial state: with `from_static`, the static equilibrium of vehicles and track
    /// under gravity, the static loads and `external` (the track's load vector at t = 0
    /// [N, N m]) with the supports' contacts resolved; otherwise everything at rest at zero
    /// displacement with the contact forces of that state. Sets the vehicles' integrators and
    /// returns the track's displacement and its total force at t = 0 (external plus contact
    /// forces), for the track's [`Newmark::set_state`].
    pub fn start(
        &mut self,
        model: &TrackModel,
        external: &[f64],
        from_static: bool,
    ) -> Result<(Vec<f64>, Vec<f64>)> {
        self.time = 0.0;
        self.place_wheels(0.0)?;
        let n = model.dof_count();
        let nwheels = self.wheels.len();
        let mut force = external.to_vec();
        let mut u = vec![0.0; n];
        if from_static {
            // Wheel loads by statics with the wheels held level (`F0`), then, for a vehicle
            // that is not statically determinate on its wheels (a car on two rails),
            // `F = F0 - S z_w(F)` by fixed-point iteration with the track's static response
            // (`S`, the vehicle's condensed stiffness, is small against the track's and the
            // contact's: it contracts by about `S / k_track`). On one rail `S = 0`: one pass.
            let mut held = vec![0.0; nwheels];
            let mut condensed = Vec::with_capacity(self.vehicles.len());
            for run in &self.vehicles {
                let loads = run.model.static_wheel_loads()?;
                for (w, p) in loads.iter().enumerate() {
                    let j = run.first_contact + w;
                    if p.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                        return Err(Error::Numerical(format!(
                            "{}: static wheel load {p} N is not a compression",
                            self.describe(j)
                        )));
                    }
                    held[j] = *p;
                    self.force[j] = *p;
                }
                condensed.push(run.model.wheel_condensed_stiffness()?);
            }
            let mut cholesky = FaerCholesky::new(&model.stiffness)?;
            let setups: Vec<SupportSetup> = self.supports.iter().map(|s| s.setup.clone()).collect();
            let scale = held.iter().fold(0.0f64, |m, p| m.max(p.abs()));
            let mut wheel_displacement = vec![0.0; nwheels];
            let mut converged = false;
            for _ in 0..STATIC_ITERATIONS {
                force.copy_from_slice(external);
                for j in 0..nwheels {
                    self.wheels[j].coupling.scatter(self.force[j], &mut force);
                }
                u.copy_from_slice(&force);
                cholesky.solve_in_place(&mut u);
                if !setups.is_empty() {
                    let (solution, forces) =
                        static_with_supports(&model.stiffness, &self.layout, &force, &setups)
                            .map_err(|e| match e {
                                StaticFailure::Contact(e) => self.failure(
                                    LocalFailure {
                                        contact: e.contact + nwheels,
                                        ..e
                                    },
                                    0.0,
                                ),
                                StaticFailure::Other(e) => e,
                            })?;
                    u.copy_from_slice(&solution);
                    for (j, f) in forces.iter().enumerate() {
                        self.force[nwheels + j] = *f;
                        self.compression[nwheels + j] =
                            self.supports[j].coupling.dot(&u) - setups[j].gap;
                        self.supports[j].coupling.scatter(-f, &mut force);
                    }
                }
                // Wheels sit on the deflected rail with their static compression.
                for (j, z) in wheel_displacement.iter_mut().enumerate() {
                    let rail = self.rail_under_wheel(j, &u, &self.force[..nwheels]);
                    let law = self.vehicles[self.wheels[j].vehicle].setup.contact;
                    let delta = law.static_compression(self.force[j]);
                    self.compression[j] = delta;
                    self.wheels[j].rail_displacement = rail;
                    *z = delta + rail - self.wheels[j].irregularity;
                }
                let mut change = 0.0f64;
                for (run, s) in self.vehicles.iter().zip(&condensed) {
                    let nw = run.model.wheel_count();
                    let first = run.first_contact;
                    for a in 0..nw {
                        let mut f = held[first + a];
                        for b in 0..nw {
                            f -= s[a * nw + b] * wheel_displacement[first + b];
                        }
                        change = change.max((f - self.force[first + a]).abs());
                        self.force[first + a] = f;
                    }
                }
                if change <= STATIC_TOLERANCE * scale {
                    converged = true;
                    break;
                }
            }
            if !converged {
                return Err(Error::Numerical(format!(
                    "the static wheel loads did not converge in {STATIC_ITERATIONS} iterations \
                     (the vehicles' suspension is too stiff against the track for the \
                     fixed-point iteration): start with time.start_from_static = false"
                )));
            }
            for j in 0..nwheels {
                if self.force[j].partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                    return Err(Error::Numerical(format!(
                        "{}: static wheel load {} N is not a compression",
                        self.describe(j),
                        self.force[j]
                    )));
                }
            }
            for run in self.vehicles.iter_mut() {
                let nw = run.model.wheel_count();
                let first = run.first_contact;
                let z = run
                    .model
                    .static_displacement(&wheel_displacement[first..first + nw])?;
                let mut f = run.model.load.clone();
                for (w, &dof) in run.model.wheel_dofs.iter().enumerate() {
                    f[dof] -= self.force[first + w];
                }
                run.start_force = f.clone();
                let zero = vec![0.0; z.len()];
                run.newmark
                    .set_state(&run.mass, &run.damping, &run.stiffness, &z, &zero, &f)?;
            }
        } else {
            for run in self.vehicles.iter_mut() {
                let nv = run.model.dof_count();
                let zero = vec![0.0; nv];
                let mut f = run.model.load.clone();
                for (w, &dof) in run.model.wheel_dofs.iter().enumerate() {
                    let j = run.first_contact + w;
                    let delta = self.wheels[j].irregularity;
                    let p = run.setup.contact.force(delta, 0.0);
                    self.force[j] = p;
                    self.compression[j] = delta;
                    f[dof] -= p;
                }
                run.start_force = f.clone();
                run.newmark
                    .set_state(&run.mass, &run.damping, &run.stiffness, &zero, &zero, &f)?;
            }
            for j in 0..nwheels {
                self.wheels[j].coupling.scatter(self.force[j], &mut force);
                self.wheels[j].rail_displacement = 0.0;
            }
            for (j, s) in self.supports.iter().enumerate() {
                let delta = -s.setup.gap;
                let f = s.setup.law.force(delta, 0.0);
                self.force[nwheels + j] = f;
                self.compression[nwheels + j] = delta;
                s.coupling.scatter(-f, &mut force);
            }
        }
        Ok((u, force))
    }

    /// Advances the track and the vehicles by one step to time `t_next` [s]: `add_loads` adds
    /// the track's external load vector at `t_next` (module docs). Allocation-free. Errors when
    /// a wheel leaves the track or the contact forces do not converge, with the time and the
    /// contact.
    pub fn step(
        &mut self,
        track: &mut Newmark,
        t_next: f64,
        add_loads: impl FnOnce(&mut LoadVector<'_>),
    ) -> Result<()> {
        self.place_wheels(t_next)?;
        track.predict(add_loads);
        for run in self.vehicles.iter_mut() {
            let load = &run.model.load;
            run.newmark.predict(|f| f.add_vector(load));
        }
        let nwheels = self.wheels.len();
        let n = self.contact_count();
        for w in self.wheels.iter_mut() {
            self.flexibility.response(&w.coupling, &mut w.response);
        }
        self.solver.begin(n);
        let u_trial = track.trial_displacement();
        // Track compliance: sigma_j sigma_k N_j^T K^-1 N_k (sigma = -1 for wheels, +1 for
        // supports), symmetrised.
        for j in 0..n {
            let (cj, sj) = self.contact_coupling(j);
            for k in j..n {
                let (ck, sk) = self.contact_coupling(k);
                let rk = self.contact_response(k);
                let rj = self.contact_response(j);
                let a = if j == k {
                    self.flexibility.value(rk, &cj)
                } else {
                    0.5 * (self.flexibility.value(rk, &cj) + self.flexibility.value(rj, &ck))
                };
                let mut a = sj * sk * a;
                if j < nwheels && k < nwheels {
                    // In series: the within-element deflection under the wheels.
                    a += self.wheel_particular(j, k);
                }
                if a != 0.0 {
                    self.solver.add_compliance(j, k, a);
                    if k != j {
                        self.solver.add_compliance(k, j, a);
                    }
                }
            }
        }
        for run in &self.vehicles {
            let nw = run.model.wheel_count();
            let z = run.newmark.displacement();
            for a in 0..nw {
                for b in 0..nw {
                    self.solver.add_compliance(
                        run.first_contact + a,
                        run.first_contact + b,
                        run.compliance[a * nw + b],
                    );
                }
                let j = run.first_contact + a;
                let w = &self.wheels[j];
                let trial = z[w.dof] - w.coupling.dot(u_trial) + w.irregularity;
                self.solver
                    .set_contact(j, run.setup.contact, trial, 0.0, 0.0);
            }
        }
        for (s, support) in self.supports.iter().enumerate() {
            let c = &support.coupling;
            let trial = c.dot(u_trial) - support.setup.gap;
            let mut offset = self.velocity_slope * support.setup.gap;
            for e in 0..c.len {
                offset += c.weights[e] * track.velocity_offset(c.dofs[e]);
            }
            self.solver.set_contact(
                nwheels + s,
                support.setup.law,
                trial,
                self.velocity_slope,
                offset,
            );
        }
        match self.solver.solve(&self.force) {
            Ok(iterations) => {
                self.iterations += iterations;
                self.max_iterations = self.max_iterations.max(iterations);
            }
            Err(e) => return Err(self.failure(e, t_next)),
        }
        self.force[..n].copy_from_slice(self.solver.forces());
        self.compression[..n].copy_from_slice(self.solver.compressions());
        let u = track.trial_displacement_mut();
        for (j, w) in self.wheels.iter().enumerate() {
            self.flexibility.add_response(&w.response, self.force[j], u);
        }
        for (s, support) in self.supports.iter().enumerate() {
            self.flexibility
                .add_response(&support.response, -self.force[nwheels + s], u);
        }
        for j in 0..nwheels {
            let w = self.rail_under_wheel(j, u, &self.force[..nwheels]);
            self.wheels[j].rail_displacement = w;
        }
        track.commit();
        for run in self.vehicles.iter_mut() {
            let nw = run.model.wheel_count();
            let z = run.newmark.trial_displacement_mut();
            for a in 0..nw {
                let f = self.force[run.first_contact + a];
                for (zi, ri) in z.iter_mut().zip(&run.responses[a]) {
                    *zi -= f * ri;
                }
            }
            run.newmark.commit();
        }
        self.time = t_next;
        Ok(())
    }

    fn contact_coupling(&self, j: usize) -> (Coupling, f64) {
        if j < self.wheels.len() {
            (self.wheels[j].coupling, -1.0)
        } else {
            (self.supports[j - self.wheels.len()].coupling, 1.0)
        }
    }

    fn contact_response(&self, j: usize) -> &Response {
        if j < self.wheels.len() {
            &self.wheels[j].response
        } else {
            &self.supports[j - self.wheels.len()].response
        }
    }

    /// Contact forces [N] (wheels, then supports), compression positive.
    pub fn forces(&self) -> &[f64] {
        &self.force
    }

    /// Contact compressions [m] (wheels, then supports).
    pub fn compressions(&self) -> &[f64] {
        &self.compression
    }

    /// The rail of each wheel: 0 (the only or the left rail), 1 (the right rail).
    pub fn wheel_rails(&self) -> impl Iterator<Item = usize> + '_ {
        self.wheels.iter().map(|w| w.rail)
    }

    /// Position of each wheel [m].
    pub fn wheel_positions(&self) -> impl Iterator<Item = f64> + '_ {
        self.wheels.iter().map(|w| w.position)
    }

    /// The irregularity under each wheel, rail profile minus the wheel's defect drop
    /// `r(x) - e(s)` [m].
    pub fn wheel_irregularities(&self) -> impl Iterator<Item = f64> + '_ {
        self.wheels.iter().map(|w| w.irregularity)
    }

    /// The rail displacement under each wheel [m] (positive down).
    pub fn rail_displacements(&self) -> impl Iterator<Item = f64> + '_ {
        self.wheels.iter().map(|w| w.rail_displacement)
    }

    /// Displacement of each wheel [m] (positive down).
    pub fn wheel_displacements(&self) -> impl Iterator<Item = f64> + '_ {
        self.wheels
            .iter()
            .map(|w| self.vehicles[w.vehicle].newmark.displacement()[w.dof])
    }

    /// The vehicles' models.
    pub fn vehicle_models(&self) -> impl Iterator<Item = &VehicleModel> + '_ {
        self.vehicles.iter().map(|r| &r.model)
    }

    /// Displacements [m, rad] of the DOFs of vehicle `v`.
    pub fn vehicle_displacement(&self, v: usize) -> &[f64] {
        self.vehicles[v].newmark.displacement()
    }

    /// Velocities [m/s, rad/s] of the DOFs of vehicle `v`.
    pub fn vehicle_velocity(&self, v: usize) -> &[f64] {
        self.vehicles[v].newmark.velocity()
    }

    /// Newton iterations: (total since the start, most in one step).
    pub fn iteration_counts(&self) -> (usize, usize) {
        (self.iterations, self.max_iterations)
    }

    /// Copies the evolving state (contact forces and compressions, the rail under each wheel,
    /// the time, the iteration counts, every vehicle's integrator) into `into`
    /// (allocation-free once `into` has the lengths): for a checkpoint of the run.
    pub fn save_state(&self, into: &mut ContactState) {
        into.time = self.time;
        copy_into(&mut into.force, &self.force);
        copy_into(&mut into.compression, &self.compression);
        into.rail_displacement.clear();
        into.rail_displacement
            .extend(self.wheels.iter().map(|w| w.rail_displacement));
        into.iterations = [self.iterations, self.max_iterations];
        into.vehicles
            .resize_with(self.vehicles.len(), IntegratorState::default);
        for (run, v) in self.vehicles.iter().zip(into.vehicles.iter_mut()) {
            run.newmark.save_state(v);
        }
    }

    /// Sets the state saved by [`Interaction::save_state`] of the same contacts (after
    /// [`Interaction::start`]): the wheels are placed at the saved time. Errors when the state
    /// is not of these contacts, or a wheel is off the track at that time.
    pub fn restore_state(&mut self, from: &ContactState) -> Result<()> {
        if from.rail_displacement.len() != self.wheels.len()
            || from.vehicles.len() != self.vehicles.len()
        {
            return Err(Error::Numerical(format!(
                "the run state has {} wheel(s) on {} vehicle(s), the run {} on {}",
                from.rail_displacement.len(),
                from.vehicles.len(),
                self.wheels.len(),
                self.vehicles.len()
            )));
        }
        restore_into(&mut self.force, &from.force, "contact forces")?;
        restore_into(
            &mut self.compression,
            &from.compression,
            "contact compressions",
        )?;
        for (run, v) in self.vehicles.iter_mut().zip(&from.vehicles) {
            run.newmark.restore_state(v)?;
        }
        self.time = from.time;
        self.place_wheels(from.time)?;
        for (w, r) in self.wheels.iter_mut().zip(&from.rail_displacement) {
            w.rail_displacement = *r;
        }
        [self.iterations, self.max_iterations] = from.iterations;
        Ok(())
    }
}

/// Why a static solution with supports failed.
#[derive(Debug)]
pub enum StaticFailure {
    /// The contact forces did not converge.
    Contact(LocalFailure),
    /// Anything else (a matrix that is not positive definite, ...).
    Other(Error),
}

impl From<Error> for StaticFailure {
    fn from(e: Error) -> Self {
        StaticFailure::Other(e)
    }
}

/// The static solution `K u = load - sum N_s F_s` of a track with unilateral supports
/// ([`SupportSetup`], their laws at zero rate): the linear solution (faer Cholesky of `K`),
/// then the supports' forces by the mechanism of [`crate::newmark::local`] with the static
/// flexibility `N^T K^-1 N` from the selected inverse of `K` (`layout` its chain structure).
/// Returns the displacement [m, rad] and the support forces [N] (compression positive).
pub fn static_with_supports(
    stiffness: &CscMatrix<f64>,
    layout: &ChainLayout,
    load: &[f64],
    supports: &[SupportSetup],
) -> std::result::Result<(Vec<f64>, Vec<f64>), StaticFailure> {
    let mut u = load.to_vec();
    FaerCholesky::new(stiffness)?.solve_in_place(&mut u);
    let ns = supports.len();
    if ns == 0 {
        return Ok((u, Vec::new()));
    }
    let mut inverse = ChainInverse::new(stiffness, layout, ns + 2)?;
    let couplings: Vec<Coupling> = supports
        .iter()
        .map(|s| Coupling::single(s.dof, 1.0))
        .collect();
    let mut responses: Vec<Response> = Vec::with_capacity(ns);
    for c in &couplings {
        let mut r = inverse.new_response();
        inverse.response(c, &mut r);
        responses.push(r);
    }
    let mut solver = LocalSolver::new(ns);
    solver.begin(ns);
    for (j, c) in couplings.iter().enumerate() {
        for (k, r) in responses.iter().enumerate() {
            let a = inverse.value(r, c);
            solver.add_compliance(j, k, 0.5 * a);
            solver.add_compliance(k, j, 0.5 * a);
        }
        solver.set_contact(j, supports[j].law, c.dot(&u) - supports[j].gap, 0.0, 0.0);
    }
    solver
        .solve(&vec![0.0; ns])
        .map_err(StaticFailure::Contact)?;
    let forces = solver.forces().to_vec();
    for (r, f) in responses.iter().zip(&forces) {
        inverse.add_response(r, -f, &mut u);
    }
    Ok((u, forces))
}
