//! Helpers of the contact tests: a small track, vehicles, and a monolithic reference of the
//! coupled Newmark step (Newton on the whole track-plus-vehicle system, faer Cholesky of the
//! full tangent each iteration), independent of the condensed-flexibility mechanism.
#![allow(dead_code)]

use nalgebra_sparse::{CooMatrix, CscMatrix};
use trackdyn::contact::ContactLaw;
use trackdyn::fe::element::particular_compliance;
use trackdyn::fe::loads::consistent_load;
use trackdyn::fe::{AbsorbingZone, Mesh, TrackModel};
use trackdyn::irregularity::RailProfile;
use trackdyn::newmark::{
    csc_mul_add, effective_stiffness, FaerCholesky, Newmark, NewmarkParameters, SolverKind,
};
use trackdyn::timedomain::interaction::{Interaction, SupportSetup, VehicleSetup};
use trackdyn::track::Track;
use trackdyn::vehicle::{Car, Vehicle, VehicleKind, VehicleModel, STANDARD_GRAVITY};

/// A 900 kg wheel with 98.1 kN (the worked examples of `docs/models/vehicle.md`).
pub fn wheel(speed: f64, start: f64) -> Vehicle {
    Vehicle {
        kind: VehicleKind::Wheel {
            unsprung_mass: 900.0,
            static_load: 98.1e3,
        },
        speed,
        start,
        gravity: STANDARD_GRAVITY,
    }
}

/// A short planar car (Manchester benchmark masses per rail, short geometry to fit a test
/// track).
pub fn short_car(speed: f64, start: f64) -> Vehicle {
    Vehicle {
        kind: VehicleKind::Car(Car {
            body_mass: 16_000.0,
            body_pitch_inertia: 0.985e6,
            bogie_mass: 1_307.5,
            bogie_pitch_inertia: 738.0,
            unsprung_mass: 906.5,
            primary_stiffness: 1.2e6,
            primary_damping: 4.0e3,
            secondary_stiffness: 4.3e5,
            secondary_damping: 2.0e4,
            bogie_spacing: 4.2,
            wheelbase: 1.8,
            cars: 1,
            car_spacing: 0.0,
        }),
        speed,
        start,
        gravity: STANDARD_GRAVITY,
    }
}

/// The Table 1 Timoshenko track (or another) on `sleepers` sleepers, 4 elements per span,
/// absorbing zones of `absorbing` m.
pub fn track_model(track: &Track, sleepers: usize, elements: usize, absorbing: f64) -> TrackModel {
    let mesh = Mesh::new(sleepers, elements, track.sleeper_spacing()).unwrap();
    let zone = if absorbing > 0.0 {
        AbsorbingZone {
            length: absorbing,
            ..AbsorbingZone::default()
        }
    } else {
        AbsorbingZone::none()
    };
    TrackModel::new(track, mesh.clone(), zone).unwrap()
}

fn add_at(a: &mut CscMatrix<f64>, i: usize, j: usize, value: f64) {
    let (offsets, indices) = (a.col_offsets().to_vec(), a.row_indices().to_vec());
    let range = offsets[j]..offsets[j + 1];
    let k = range.start
        + indices[range]
            .binary_search(&i)
            .expect("entry in the pattern");
    a.values_mut()[k] += value;
}

/// Removes the ballast spring and dashpot of `sleeper` from the linear model (a hanging
/// sleeper's ballast becomes a contact). Returns the removed stiffness and damping.
pub fn remove_ballast(model: &mut TrackModel, sleeper: usize) -> (f64, f64) {
    let dof = model.mesh.sleeper_dof(sleeper);
    let (k, c) = (
        model.support.ballast_stiffness,
        model.support.ballast_damping,
    );
    add_at(&mut model.stiffness, dof, dof, -k);
    add_at(&mut model.damping, dof, dof, -c);
    (k, c)
}

/// A coupled run driven by the mechanism under test.
pub struct MechanismRun {
    pub model: TrackModel,
    pub track: Newmark,
    pub interaction: Interaction,
    pub parameters: NewmarkParameters,
}

impl MechanismRun {
    pub fn new(
        model: TrackModel,
        dt: f64,
        vehicles: &[VehicleSetup],
        supports: &[SupportSetup],
        profile: RailProfile,
        from_static: bool,
    ) -> Self {
        let parameters = NewmarkParameters::average_acceleration(dt);
        let mut track = Newmark::new(
            &model.mass,
            &model.damping,
            &model.stiffness,
            parameters,
            SolverKind::BlockChain,
            Some(&model.mesh),
        )
        .unwrap();
        let mut interaction =
            Interaction::new(&model, parameters, vehicles, supports, profile).unwrap();
        let n = model.dof_count();
        let (u, f) = interaction
            .start(&model, &vec![0.0; n], from_static)
            .unwrap();
        track
            .set_state(
                &model.mass,
                &model.damping,
                &model.stiffness,
                &u,
                &vec![0.0; n],
                &f,
            )
            .unwrap();
        MechanismRun {
            model,
            track,
            interaction,
            parameters,
        }
    }

    pub fn step(&mut self, k: usize) {
        let t = k as f64 * self.parameters.time_step;
        self.interaction.step(&mut self.track, t, |_| {}).unwrap();
    }
}

/// A contact of the reference: its law and where it acts.
#[derive(Clone)]
pub enum RefContact {
    /// Wheel `dof` of the vehicle at offset `offset` behind its leading wheel.
    Wheel {
        law: ContactLaw,
        dof: usize,
        offset: f64,
    },
    /// A sleeper DOF on an undamped unilateral support with a gap.
    Support {
        law: ContactLaw,
        dof: usize,
        gap: f64,
    },
}

/// The monolithic reference: one track, at most one vehicle, Newton on the whole system.
pub struct Reference {
    pub model: TrackModel,
    pub track: Newmark,
    pub vehicle: Option<(Vehicle, VehicleModel, Newmark)>,
    pub contacts: Vec<RefContact>,
    pub profile: RailProfile,
    pub parameters: NewmarkParameters,
    track_effective: CscMatrix<f64>,
    vehicle_effective: Option<CscMatrix<f64>>,
    pub forces: Vec<f64>,
    pub newton_iterations: usize,
}

/// Residual, forces, couplings and tangents of the reference's contacts at one iterate.
type Evaluation = (Vec<f64>, Vec<f64>, Vec<Vec<(usize, f64)>>, Vec<f64>);

/// The force and tangent of `law` in series with a linear compliance `series` [m/N] under
/// the total compression `delta` [m]: `F = law(delta - series F)` (bisection on the monotone
/// `F - law(delta - series F)` between 0 and `law(delta)`, to the last bit), tangent
/// `k / (1 + series k)`.
fn series_law(law: ContactLaw, delta: f64, series: f64) -> (f64, f64) {
    let f0 = law.force(delta, 0.0);
    if series == 0.0 || f0 == 0.0 {
        return (f0, law.tangent(delta, 0.0));
    }
    let (mut lo, mut hi) = if f0 > 0.0 { (0.0, f0) } else { (f0, 0.0) };
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if mid - law.force(delta - series * mid, 0.0) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let f = 0.5 * (lo + hi);
    let k = law.tangent(delta - series * f, 0.0);
    (f, k / (1.0 + series * k))
}

fn dense_to_csc(m: &nalgebra::DMatrix<f64>) -> CscMatrix<f64> {
    VehicleModel::to_csc(m)
}

impl Reference {
    /// From the same initial state as `run` (its track and vehicle displacements and
    /// velocities after `start`).
    pub fn like(
        run: &MechanismRun,
        vehicle: Option<Vehicle>,
        contacts: Vec<RefContact>,
        profile: RailProfile,
    ) -> Self {
        let p = run.parameters;
        let [a0, a1, ..] = p.coefficients();
        let model = run.model.clone();
        let mut track = Newmark::new(
            &model.mass,
            &model.damping,
            &model.stiffness,
            p,
            SolverKind::FaerCholesky,
            None,
        )
        .unwrap();
        let n = model.dof_count();
        // Same state: set from the run's u and v with the run's start force (a = M^-1 (f - C v - K u)).
        let mut f = vec![0.0; n];
        // f = M a + C v + K u of the run's state.
        csc_mul_add(&model.mass, run.track.acceleration(), &mut f);
        csc_mul_add(&model.damping, run.track.velocity(), &mut f);
        csc_mul_add(&model.stiffness, run.track.displacement(), &mut f);
        track
            .set_state(
                &model.mass,
                &model.damping,
                &model.stiffness,
                run.track.displacement(),
                run.track.velocity(),
                &f,
            )
            .unwrap();
        let track_effective =
            effective_stiffness(&model.mass, &model.damping, &model.stiffness, a0, a1);
        let (vehicle, vehicle_effective) = match vehicle {
            Some(v) => {
                let vm = v.model();
                let (m, c, k) = (
                    dense_to_csc(&vm.mass),
                    dense_to_csc(&vm.damping),
                    dense_to_csc(&vm.stiffness),
                );
                let mut nm = Newmark::new(&m, &c, &k, p, SolverKind::FaerCholesky, None).unwrap();
                let z = run.interaction.vehicle_displacement(0);
                let zv = run.interaction.vehicle_velocity(0);
                // Force consistent with a zero... take f = K z + C v + M a of the run; the
                // run's vehicle acceleration is not exposed, so use the static start force.
                let mut fz = vm.load.clone();
                for (w, &dof) in vm.wheel_dofs.iter().enumerate() {
                    fz[dof] -= run.interaction.forces()[w];
                }
                nm.set_state(&m, &c, &k, z, zv, &fz).unwrap();
                let eff = effective_stiffness(&m, &c, &k, a0, a1);
                (Some((v, vm, nm)), Some(eff))
            }
            None => (None, None),
        };
        Reference {
            forces: run.interaction.forces().to_vec(),
            model,
            track,
            vehicle,
            contacts,
            profile,
            parameters: p,
            track_effective,
            vehicle_effective,
            newton_iterations: 0,
        }
    }

    /// The compression of contact `j` from the DOFs alone (wheel: `z - N^T u + r`), its
    /// coupling, and the compliance in series with the law (a wheel: the rail element's
    /// particular compliance at the contact point; a support: 0).
    fn compression(&self, j: usize, u: &[f64], z: &[f64], t: f64) -> (f64, Vec<(usize, f64)>, f64) {
        let n = u.len();
        match &self.contacts[j] {
            RefContact::Wheel { dof, offset, .. } => {
                let (v, _, _) = self.vehicle.as_ref().unwrap();
                let x = v.wheel_position(*offset, t);
                let (dofs, w) = consistent_load(&self.model.mesh, &self.model.section, x).unwrap();
                let mut delta = z[*dof] + self.profile.elevation(x);
                let mut c = vec![(n + dof, 1.0)];
                for k in 0..4 {
                    delta -= w[k] * u[dofs[k]];
                    c.push((dofs[k], -w[k]));
                }
                let (element, xi) = self.model.mesh.locate(x).unwrap();
                let h = self.model.mesh.element_length(element);
                (
                    delta,
                    c,
                    particular_compliance(&self.model.section, h, xi, xi),
                )
            }
            RefContact::Support { dof, gap, .. } => (u[*dof] - gap, vec![(*dof, 1.0)], 0.0),
        }
    }

    fn law(&self, j: usize) -> ContactLaw {
        match &self.contacts[j] {
            RefContact::Wheel { law, .. } | RefContact::Support { law, .. } => *law,
        }
    }

    /// One step to step index `k`.
    pub fn step(&mut self, k: usize) {
        let t = k as f64 * self.parameters.time_step;
        let n = self.model.dof_count();
        self.track.predict(|_| {});
        let mut b_u = vec![0.0; n];
        csc_mul_add(&self.track_effective, self.track.displacement(), &mut b_u);
        let nv = self.vehicle.as_ref().map_or(0, |v| v.1.dof_count());
        let mut b_z = vec![0.0; nv];
        let mut x: Vec<f64> = Vec::with_capacity(n + nv);
        if let Some((_, vm, nm)) = self.vehicle.as_mut() {
            let load = vm.load.clone();
            nm.predict(|f| f.add_vector(&load));
            csc_mul_add(
                self.vehicle_effective.as_ref().unwrap(),
                nm.displacement(),
                &mut b_z,
            );
        }
        // Newton from the linear trial state (no contact forces), with a line search.
        let u_prev = self.track.displacement().to_vec();
        x.extend_from_slice(&u_prev);
        if let Some((_, _, nm)) = self.vehicle.as_ref() {
            x.extend_from_slice(nm.displacement());
        }
        let nc = self.contacts.len();
        let residual = |this: &Self, x: &[f64]| -> Evaluation {
            let (u, z) = x.split_at(n);
            let mut r = vec![0.0; n + nv];
            csc_mul_add(&this.track_effective, u, &mut r[..n]);
            for i in 0..n {
                r[i] -= b_u[i];
            }
            if let Some(eff) = this.vehicle_effective.as_ref() {
                csc_mul_add(eff, z, &mut r[n..]);
                for i in 0..nv {
                    r[n + i] -= b_z[i];
                }
            }
            let mut forces = vec![0.0; nc];
            let mut tangents = vec![0.0; nc];
            let mut couplings = Vec::with_capacity(nc);
            for j in 0..nc {
                let (delta, c, series) = this.compression(j, u, z, t);
                let (f, tangent) = series_law(this.law(j), delta, series);
                forces[j] = f;
                tangents[j] = tangent;
                // R += c F (the force acts as -c F on the system).
                for &(i, w) in &c {
                    r[i] += w * f;
                }
                couplings.push(c);
            }
            (r, forces, couplings, tangents)
        };
        let norm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
        let (mut r, mut forces, mut couplings, mut tangents) = residual(self, &x);
        let scale_b = norm(&b_u) + norm(&b_z);
        let mut iterations = 0;
        loop {
            if norm(&r) <= 1e-14 * scale_b {
                break;
            }
            iterations += 1;
            assert!(
                iterations < 100,
                "reference Newton did not converge at t = {t}"
            );
            let mut coo = CooMatrix::new(n + nv, n + nv);
            for (i, j, &v) in self.track_effective.triplet_iter() {
                coo.push(i, j, v);
            }
            if let Some(eff) = self.vehicle_effective.as_ref() {
                for (i, j, &v) in eff.triplet_iter() {
                    coo.push(n + i, n + j, v);
                }
            }
            for j in 0..nc {
                if tangents[j] != 0.0 {
                    for &(a, wa) in &couplings[j] {
                        for &(b, wb) in &couplings[j] {
                            coo.push(a, b, tangents[j] * wa * wb);
                        }
                    }
                }
            }
            let jac = trackdyn::linalg::symmetrized(&CscMatrix::from(&coo));
            let mut dx: Vec<f64> = r.iter().map(|v| -v).collect();
            FaerCholesky::new(&jac).unwrap().solve_in_place(&mut dx);
            let r0 = norm(&r);
            let mut step = 1.0;
            loop {
                let trial: Vec<f64> = x.iter().zip(&dx).map(|(a, b)| a + step * b).collect();
                let (r1, f1, c1, t1) = residual(self, &trial);
                if norm(&r1) < r0 || step < 1e-6 {
                    x = trial;
                    r = r1;
                    forces = f1;
                    couplings = c1;
                    tangents = t1;
                    break;
                }
                step *= 0.5;
            }
        }
        self.newton_iterations += iterations;
        self.forces = forces;
        self.track.trial_displacement_mut().copy_from_slice(&x[..n]);
        self.track.commit();
        if let Some((_, _, nm)) = self.vehicle.as_mut() {
            nm.trial_displacement_mut().copy_from_slice(&x[n..]);
            nm.commit();
        }
    }
}
