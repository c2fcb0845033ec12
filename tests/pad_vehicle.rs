//! Vehicles on a track with a viscoelastic (Maxwell-branch) pad (issue 10, items 2 and 4).
//!
//! The run's contact step condenses the track onto the wheels with the flexibility of the
//! integrator's effective stiffness, which holds the pads' branches' instantaneous stiffness
//! `k_b = sum b_i k_i`; the branches' history `h(n)` enters the trial loads and the branches are
//! advanced after the step is committed ([`trackdyn::fe::PadBranches`]). The check is a
//! monolithic reference that shares none of the condensation: Newton on the whole
//! track-plus-wheel system, `K_eff(track with k_b) u + c F(delta) = b_u + history`, with a faer
//! Cholesky of the full tangent at every iteration (as `tests/common/contact.rs` does for the
//! Kelvin-Voigt pad), the same trapezoidal branches and the same Newmark parameters. A wrong
//! flexibility (the model's stiffness without `k_b`, as before this issue) or a missing
//! history shows at once: the condensed correction `K_eff^-1 N F` is then not the step's
//! solution.

use std::path::Path;

use nalgebra_sparse::{CooMatrix, CscMatrix};
use trackdyn::fe::element::particular_compliance;
use trackdyn::fe::loads::consistent_load;
use trackdyn::fe::PadBranches;
use trackdyn::newmark::{csc_mul_add, effective_stiffness, FaerCholesky, Newmark, SolverKind};
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::Simulation;
use trackdyn::vehicle::{Vehicle, VehicleKind, VehicleModel, STANDARD_GRAVITY};

/// Hertz constant of the wheel (the worked examples of `docs/models/vehicle.md`) [N/m^1.5].
const HERTZ: f64 = 1.153e11;

fn eva_track() -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/pads/paper_table1_eva_pad.toml"),
    )
    .unwrap()
}

/// A 900 kg wheel with 98.1 kN at 30 m/s over a 30 µm, 0.3 m sinusoid (a short-pitch
/// corrugation: some 100 Hz of forcing, where set A's branches carry a third of the pad's
/// stiffness), on 41 sleepers with absorbing ends, from the static start.
fn wheel_scenario() -> Scenario {
    let text = format!(
        "{}\n{}",
        eva_track(),
        r#"
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 6.0

[time]
step = 5.0e-5
duration = 0.1

[[vehicle]]
kind = "wheel"
unsprung_mass = 900.0
static_load = 98.1e3
speed = 30.0
start = -1.5

[contact]
model = "hertz"
hertz_constant = 1.153e11

[[irregularity]]
kind = "sinusoid"
wavelength = 0.3
amplitude = 3.0e-5

[output]
probes = [0.0]
"#
    );
    Scenario::from_str(&text, Path::new("pad_vehicle.toml")).unwrap()
}

fn wheel() -> Vehicle {
    Vehicle {
        kind: VehicleKind::Wheel {
            unsprung_mass: 900.0,
            static_load: 98.1e3,
        },
        speed: 30.0,
        start: -1.5,
        gravity: STANDARD_GRAVITY,
    }
}

fn elevation(x: f64) -> f64 {
    3.0e-5 * (2.0 * std::f64::consts::PI * x / 0.3).sin()
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|a| a * a).sum::<f64>().sqrt()
}

/// The Hertz force and tangent in series with a compliance `series` [m/N] under the total
/// compression `delta` [m]: `F = C_H (delta - series F)^1.5` (bisection on the monotone
/// residual between 0 and `C_H delta^1.5`, to the last bit), tangent `k / (1 + series k)`.
fn hertz_in_series(delta: f64, series: f64) -> (f64, f64) {
    if delta <= 0.0 {
        return (0.0, 0.0);
    }
    let law = |d: f64| HERTZ * d.max(0.0).powf(1.5);
    let (mut lo, mut hi) = (0.0, law(delta));
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if mid - law(delta - series * mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let f = 0.5 * (lo + hi);
    let k = 1.5 * HERTZ * (delta - series * f).max(0.0).sqrt();
    (f, k / (1.0 + series * k))
}

/// The monolithic reference of one wheel (1 DOF) on the track of `simulation`, from its state
/// at t = 0.
struct Reference {
    track: Newmark,
    wheel: Newmark,
    branches: PadBranches,
    track_effective: CscMatrix<f64>,
    wheel_effective: f64,
    mesh: trackdyn::fe::Mesh,
    section: trackdyn::fe::BeamSection,
    load: Vec<f64>,
    dt: f64,
    force: f64,
}

impl Reference {
    fn like(simulation: &Simulation) -> Self {
        let model = simulation.model().clone();
        let p = simulation.spec().time.newmark();
        let dt = p.time_step;
        let [a0, a1, ..] = p.coefficients();
        let series = model.pad.series().clone();
        assert!(!series.branches.is_empty(), "the EVA pad has branches");
        let mut branches = PadBranches::new(&model.pad_dofs(), |_| &series, dt);
        let instantaneous = branches.instantaneous_stiffness(&model.stiffness);
        let mut track = Newmark::new(
            &model.mass,
            &model.damping,
            &instantaneous,
            p,
            SolverKind::FaerCholesky,
            None,
        )
        .unwrap();
        let interaction = simulation.interaction().unwrap();
        let u0 = simulation.displacement().to_vec();
        let f0 = interaction.forces()[0];
        let n = model.dof_count();
        // The track's force at t = 0: the wheel's static contact force on the rail, at the
        // relaxed branches (the model's own stiffness in the equation of motion).
        let x0 = wheel().wheel_position(0.0, 0.0);
        let (dofs, weights) = consistent_load(&model.mesh, &model.section, x0).unwrap();
        let mut f = vec![0.0; n];
        for k in 0..4 {
            f[dofs[k]] += weights[k] * f0;
        }
        track
            .set_state(
                &model.mass,
                &model.damping,
                &model.stiffness,
                &u0,
                &vec![0.0; n],
                &f,
            )
            .unwrap();
        branches.reset(&u0);
        let vm = wheel().model();
        assert_eq!(vm.dof_count(), 1);
        let (m, c, k) = (
            VehicleModel::to_csc(&vm.mass),
            VehicleModel::to_csc(&vm.damping),
            VehicleModel::to_csc(&vm.stiffness),
        );
        let mut wheel_newmark =
            Newmark::new(&m, &c, &k, p, SolverKind::FaerCholesky, None).unwrap();
        let z0 = interaction.vehicle_displacement(0).to_vec();
        let fz = vec![vm.load[0] - f0];
        wheel_newmark
            .set_state(&m, &c, &k, &z0, &[0.0], &fz)
            .unwrap();
        let wheel_effective = a0 * vm.mass[(0, 0)] + a1 * vm.damping[(0, 0)] + vm.stiffness[(0, 0)];
        Reference {
            track,
            wheel: wheel_newmark,
            branches,
            track_effective: effective_stiffness(
                &model.mass,
                &model.damping,
                &instantaneous,
                a0,
                a1,
            ),
            wheel_effective,
            mesh: model.mesh,
            section: model.section,
            load: vm.load.clone(),
            dt,
            force: f0,
        }
    }

    /// One step to step index `k`: Newton on `[u; z]` from the linear trial state.
    fn step(&mut self, k: usize) {
        let t = k as f64 * self.dt;
        let branches = &self.branches;
        self.track.predict(|f| branches.add_history(f));
        let n = self.track.displacement().len();
        let mut b_u = vec![0.0; n];
        csc_mul_add(&self.track_effective, self.track.displacement(), &mut b_u);
        let load = self.load[0];
        self.wheel.predict(|f| f.add(0, load));
        let b_z = self.wheel_effective * self.wheel.displacement()[0];
        let x_wheel = wheel().wheel_position(0.0, t);
        let (dofs, w) = consistent_load(&self.mesh, &self.section, x_wheel).unwrap();
        let r_x = elevation(x_wheel);
        // The rail element's particular compliance at the contact point, in series with the
        // Hertz spring (as the run's contact: `src/fe/element.rs`).
        let (element, xi) = self.mesh.locate(x_wheel).unwrap();
        let series =
            particular_compliance(&self.section, self.mesh.element_length(element), xi, xi);
        let mut u = self.track.displacement().to_vec();
        let mut z = self.wheel.displacement()[0];
        let residual = |u: &[f64], z: f64| -> (Vec<f64>, f64, f64, f64) {
            let mut delta = z + r_x;
            for k in 0..4 {
                delta -= w[k] * u[dofs[k]];
            }
            let (f, tangent) = hertz_in_series(delta, series);
            let mut r = vec![0.0; n + 1];
            csc_mul_add(&self.track_effective, u, &mut r[..n]);
            for i in 0..n {
                r[i] -= b_u[i];
            }
            // The force pushes the rail down (+N F) and the wheel up (-F).
            for k in 0..4 {
                r[dofs[k]] -= w[k] * f;
            }
            r[n] = self.wheel_effective * z - b_z + f;
            (r, f, tangent, delta)
        };
        let scale = norm(&b_u) + b_z.abs();
        let (mut r, mut force, mut tangent, _) = residual(&u, z);
        let mut iterations = 0;
        while norm(&r) > 1e-14 * scale {
            iterations += 1;
            assert!(
                iterations < 60,
                "reference Newton did not converge at t = {t}"
            );
            let mut coo = CooMatrix::new(n + 1, n + 1);
            for (i, j, &v) in self.track_effective.triplet_iter() {
                coo.push(i, j, v);
            }
            coo.push(n, n, self.wheel_effective);
            // d(c F)/dx with c = (-N, +1) and dF/dx = tangent (-N, +1).
            let mut c: Vec<(usize, f64)> = (0..4).map(|k| (dofs[k], -w[k])).collect();
            c.push((n, 1.0));
            for &(a, wa) in &c {
                for &(b, wb) in &c {
                    coo.push(a, b, tangent * wa * wb);
                }
            }
            let jacobian = trackdyn::linalg::symmetrized(&CscMatrix::from(&coo));
            let mut dx: Vec<f64> = r.iter().map(|v| -v).collect();
            FaerCholesky::new(&jacobian)
                .unwrap()
                .solve_in_place(&mut dx);
            let r0 = norm(&r);
            let mut step = 1.0;
            loop {
                let trial_u: Vec<f64> = u.iter().zip(&dx).map(|(a, b)| a + step * b).collect();
                let trial_z = z + step * dx[n];
                let (r1, f1, t1, _) = residual(&trial_u, trial_z);
                if norm(&r1) < r0 || step < 1e-6 {
                    u = trial_u;
                    z = trial_z;
                    r = r1;
                    force = f1;
                    tangent = t1;
                    break;
                }
                step *= 0.5;
            }
        }
        self.force = force;
        self.track.trial_displacement_mut().copy_from_slice(&u);
        self.track.commit();
        self.branches.update(self.track.displacement());
        self.wheel.trial_displacement_mut()[0] = z;
        self.wheel.commit();
    }
}

/// A Hertz wheel at 30 m/s over a 0.3 m corrugation on the EVA pad of set A (four Maxwell
/// branches per pad): the contact force of the run equals that of the monolithic reference
/// to 1e-9 of its peak over 2000 steps (the Newton tolerances of both solvers are far below;
/// the same bound as the Kelvin-Voigt pad's check in `tests/contact_mechanism.rs`), the force
/// varies (the branches are exercised) and the track ends where the reference ends.
#[test]
fn wheel_on_a_maxwell_pad_track_matches_the_monolithic_reference() {
    let scenario = wheel_scenario();
    let spec = scenario.run.as_ref().unwrap();
    let mut simulation = Simulation::new(&scenario.track, spec).unwrap();
    let mut reference = Reference::like(&simulation);
    let f0 = simulation.interaction().unwrap().forces()[0];
    assert!((f0 / 98.1e3 - 1.0).abs() < 1e-12, "static start: {f0}");
    let (mut worst, mut peak, mut low) = (0.0f64, 0.0f64, f64::INFINITY);
    let steps = 2000;
    for k in 1..=steps {
        simulation.advance().unwrap();
        reference.step(k);
        let f = simulation.interaction().unwrap().forces()[0];
        worst = worst.max((f - reference.force).abs());
        peak = peak.max(reference.force);
        low = low.min(reference.force);
    }
    let u = simulation.displacement();
    let v = reference.track.displacement();
    let du = u
        .iter()
        .zip(v)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let umax = v.iter().map(|a| a.abs()).fold(0.0, f64::max);
    println!(
        "force {:.1}-{:.1} kN; largest difference from the monolithic reference {worst:.2e} N \
         ({:.1e} of the peak); track displacement at the end {du:.2e} m of {umax:.2e} m",
        low / 1e3,
        peak / 1e3,
        worst / peak
    );
    assert!(
        peak - low > 20e3,
        "the corrugation must excite: {low}-{peak}"
    );
    assert!(worst < 1e-9 * peak, "{worst:e} N of {peak} N");
    assert!(du < 1e-9 * umax, "{du:e} m of {umax:e} m");
}
