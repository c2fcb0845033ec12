//! The assembled multibody model of a vehicle: `M z'' + C z' + K z = f - B F`, where `f` holds
//! the constant loads (gravity, a wheel's static load), `F` the contact forces (compression
//! positive, pushing the wheels up) and `B` selects the wheels' DOFs.

use nalgebra::DMatrix;
use nalgebra_sparse::{CooMatrix, CscMatrix};

use super::{Vehicle, VehicleKind};
use crate::error::{Error, Result};

/// Mass, damping, stiffness and loads of a vehicle, and its wheels.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleModel {
    /// Mass matrix [kg, kg m^2].
    pub mass: DMatrix<f64>,
    /// Damping matrix [N s/m, ...].
    pub damping: DMatrix<f64>,
    /// Stiffness matrix [N/m, ...].
    pub stiffness: DMatrix<f64>,
    /// Constant loads [N, N m] (positive down).
    pub load: Vec<f64>,
    /// Name of each DOF (`"body bounce"`, `"car 1 front bogie pitch"`, `"wheel 3"`, ...).
    pub dof_names: Vec<String>,
    /// Unit of each DOF (`"m"` or `"rad"`).
    pub dof_units: Vec<&'static str>,
    /// The DOF of each wheel, leading wheel first.
    pub wheel_dofs: Vec<usize>,
    /// Distance of each wheel behind the leading wheel [m].
    pub wheel_offsets: Vec<f64>,
    /// The rail of each wheel: 0 (the only rail, or the left one), 1 (the right one).
    pub wheel_rails: Vec<usize>,
}

/// Adds the spring (or dashpot) `value` acting on the extension `a . z` (a spring between two
/// points whose displacements are linear in the DOFs): `K += value a a^T`.
fn add_element(matrix: &mut DMatrix<f64>, a: &[(usize, f64)], value: f64) {
    for &(i, ai) in a {
        for &(j, aj) in a {
            matrix[(i, j)] += value * ai * aj;
        }
    }
}

impl VehicleModel {
    /// Assembles the model of `vehicle` (module docs of [`crate::vehicle`]).
    pub fn of(vehicle: &Vehicle) -> Self {
        let g = vehicle.gravity;
        match vehicle.kind {
            VehicleKind::Wheel {
                unsprung_mass,
                static_load,
            } => VehicleModel {
                mass: DMatrix::from_element(1, 1, unsprung_mass),
                damping: DMatrix::zeros(1, 1),
                stiffness: DMatrix::zeros(1, 1),
                // (static_load - m g) from the rest of the vehicle plus the weight m g.
                load: vec![(static_load - unsprung_mass * g) + unsprung_mass * g],
                dof_names: vec!["wheel 1".into()],
                dof_units: vec!["m"],
                wheel_dofs: vec![0],
                wheel_offsets: vec![0.0],
                wheel_rails: vec![0],
            },
            VehicleKind::QuarterCar(q) => {
                let n = 3;
                let mut m = DMatrix::zeros(n, n);
                let mut c = DMatrix::zeros(n, n);
                let mut k = DMatrix::zeros(n, n);
                m[(0, 0)] = q.unsprung_mass;
                m[(1, 1)] = q.bogie_mass;
                m[(2, 2)] = q.body_mass;
                let primary = [(0, -1.0), (1, 1.0)];
                let secondary = [(1, -1.0), (2, 1.0)];
                add_element(&mut k, &primary, q.primary_stiffness);
                add_element(&mut c, &primary, q.primary_damping);
                add_element(&mut k, &secondary, q.secondary_stiffness);
                add_element(&mut c, &secondary, q.secondary_damping);
                VehicleModel {
                    mass: m,
                    damping: c,
                    stiffness: k,
                    load: vec![q.unsprung_mass * g, q.bogie_mass * g, q.body_mass * g],
                    dof_names: vec![
                        "wheel 1".into(),
                        "bogie bounce".into(),
                        "body bounce".into(),
                    ],
                    dof_units: vec!["m", "m", "m"],
                    wheel_dofs: vec![0],
                    wheel_offsets: vec![0.0],
                    wheel_rails: vec![0],
                }
            }
            VehicleKind::Car(car) => {
                let per_car = 10;
                let n = per_car * car.cars;
                let mut m = DMatrix::zeros(n, n);
                let mut c = DMatrix::zeros(n, n);
                let mut k = DMatrix::zeros(n, n);
                let mut load = vec![0.0; n];
                let mut names = Vec::with_capacity(n);
                let mut units = Vec::with_capacity(n);
                let mut wheel_dofs = Vec::new();
                let mut wheel_offsets = Vec::new();
                let lc = 0.5 * car.bogie_spacing;
                let lt = 0.5 * car.wheelbase;
                for index in 0..car.cars {
                    let o = per_car * index;
                    let prefix = if car.cars > 1 {
                        format!("car {} ", index + 1)
                    } else {
                        String::new()
                    };
                    for (name, unit) in [
                        ("body bounce", "m"),
                        ("body pitch", "rad"),
                        ("front bogie bounce", "m"),
                        ("front bogie pitch", "rad"),
                        ("rear bogie bounce", "m"),
                        ("rear bogie pitch", "rad"),
                    ] {
                        names.push(format!("{prefix}{name}"));
                        units.push(unit);
                    }
                    for w in 0..4 {
                        names.push(format!("wheel {}", 4 * index + w + 1));
                        units.push("m");
                    }
                    let (body, body_pitch) = (o, o + 1);
                    m[(body, body)] = car.body_mass;
                    m[(body_pitch, body_pitch)] = car.body_pitch_inertia;
                    load[body] = car.body_mass * g;
                    for (b, xi_bogie) in [(0usize, lc), (1, -lc)] {
                        let (bounce, pitch) = (o + 2 + 2 * b, o + 3 + 2 * b);
                        m[(bounce, bounce)] = car.bogie_mass;
                        m[(pitch, pitch)] = car.bogie_pitch_inertia;
                        load[bounce] = car.bogie_mass * g;
                        // Secondary: body point above the bogie minus the bogie centre.
                        let a = [(body, 1.0), (body_pitch, xi_bogie), (bounce, -1.0)];
                        add_element(&mut k, &a, car.secondary_stiffness);
                        add_element(&mut c, &a, car.secondary_damping);
                        for (w, xi_wheel) in [(0usize, lt), (1, -lt)] {
                            let wheel = o + 6 + 2 * b + w;
                            m[(wheel, wheel)] = car.unsprung_mass;
                            load[wheel] = car.unsprung_mass * g;
                            let a = [(bounce, 1.0), (pitch, xi_wheel), (wheel, -1.0)];
                            add_element(&mut k, &a, car.primary_stiffness);
                            add_element(&mut c, &a, car.primary_damping);
                            wheel_dofs.push(wheel);
                            // Leading wheel at xi = lc + lt of the first car.
                            wheel_offsets.push(
                                index as f64 * car.car_spacing + (lc + lt) - (xi_bogie + xi_wheel),
                            );
                        }
                    }
                }
                VehicleModel {
                    mass: m,
                    damping: c,
                    stiffness: k,
                    load,
                    dof_names: names,
                    dof_units: units,
                    wheel_rails: vec![0; wheel_dofs.len()],
                    wheel_dofs,
                    wheel_offsets,
                }
            }
        }
    }

    /// The whole vehicle on a two-rail track from its per-rail half (this model, one rail):
    /// the left and the right half share every DOF but the wheels' (the body's and bogies'
    /// bounce and pitch carry both halves: their masses, inertias, springs and loads double),
    /// and every wheel becomes a **wheelset**, a left and a right wheel whose displacements
    /// `z_left`, `z_right` [m] are its DOFs: the wheelset's bounce is their mean and its roll
    /// `(z_left - z_right) / (2 a)` (positive when the left wheel moves down, as a sleeper's;
    /// `a` half the distance of the rails). Each half keeps its primary springs above its wheel,
    /// so a wheelset has the mass `2 m_u`, the roll inertia `2 m_u a^2` (its mass at the
    /// rails) and the roll stiffness `2 k_p a^2` against its bogie (`k_p` per wheel); the bogies
    /// and the body do not roll (a planar car carrying a wheelset roll). The energy is the
    /// sum of the two halves', `M = L^T M_half L + R^T M_half R` (likewise `C`, `K`, and the
    /// loads), so a symmetric motion is the half-vehicle's exactly. Wheels are ordered by
    /// wheelset, left then right (`wheel_rails` 0, 1); the right wheels' DOFs follow the
    /// half's DOFs.
    pub fn on_two_rails(&self) -> VehicleModel {
        let n1 = self.dof_count();
        let nw = self.wheel_count();
        let n = n1 + nw;
        // Where each half's DOFs go: the left half in place, the right half's wheels after.
        let left: Vec<usize> = (0..n1).collect();
        let mut right = left.clone();
        for (w, &dof) in self.wheel_dofs.iter().enumerate() {
            right[dof] = n1 + w;
        }
        let mirror = |a: &DMatrix<f64>| {
            let mut out = DMatrix::zeros(n, n);
            for map in [&left, &right] {
                for i in 0..n1 {
                    for j in 0..n1 {
                        out[(map[i], map[j])] += a[(i, j)];
                    }
                }
            }
            out
        };
        let mut load = vec![0.0; n];
        for map in [&left, &right] {
            for i in 0..n1 {
                load[map[i]] += self.load[i];
            }
        }
        let mut dof_names = self.dof_names.clone();
        let mut dof_units = self.dof_units.clone();
        for &dof in &self.wheel_dofs {
            dof_names[dof] = format!("{} left", self.dof_names[dof]);
        }
        for &dof in &self.wheel_dofs {
            dof_names.push(format!("{} right", self.dof_names[dof]));
            dof_units.push(self.dof_units[dof]);
        }
        let mut wheel_dofs = Vec::with_capacity(2 * nw);
        let mut wheel_offsets = Vec::with_capacity(2 * nw);
        let mut wheel_rails = Vec::with_capacity(2 * nw);
        for w in 0..nw {
            for (rail, map) in [(0, &left), (1, &right)] {
                wheel_dofs.push(map[self.wheel_dofs[w]]);
                wheel_offsets.push(self.wheel_offsets[w]);
                wheel_rails.push(rail);
            }
        }
        VehicleModel {
            mass: mirror(&self.mass),
            damping: mirror(&self.damping),
            stiffness: mirror(&self.stiffness),
            load,
            dof_names,
            dof_units,
            wheel_dofs,
            wheel_offsets,
            wheel_rails,
        }
    }

    /// Number of DOFs.
    pub fn dof_count(&self) -> usize {
        self.load.len()
    }

    /// Number of wheels.
    pub fn wheel_count(&self) -> usize {
        self.wheel_dofs.len()
    }

    /// A dense matrix as a CSC matrix (both triangles, exact zeros dropped).
    pub fn to_csc(matrix: &DMatrix<f64>) -> CscMatrix<f64> {
        let n = matrix.nrows();
        let mut coo = CooMatrix::new(n, matrix.ncols());
        for j in 0..matrix.ncols() {
            for i in 0..n {
                let v = matrix[(i, j)];
                if v != 0.0 {
                    coo.push(i, j, v);
                }
            }
        }
        CscMatrix::from(&coo)
    }

    /// The static wheel loads [N] (compression, one per wheel): the contact forces that hold
    /// the vehicle when its wheels are held at zero displacement (`F_w = f_w - K_wf K_ff^-1
    /// f_f`). With the wheels displaced by `z_w` the forces are `F_w - S z_w`
    /// ([`VehicleModel::wheel_condensed_stiffness`]). On one rail the vehicles are statically
    /// determinate on their wheels (`S = 0`: the springs above the wheels take no load from a
    /// displacement of the wheels alone), so these are the static contact forces whatever the
    /// track does; a car on two rails is not (its bogies do not roll), and the static start
    /// solves for the forces with the track ([`crate::timedomain::interaction`]).
    pub fn static_wheel_loads(&self) -> Result<Vec<f64>> {
        let (loads, _, _) = self.static_solution_parts()?;
        Ok(loads)
    }

    /// The vehicle's static stiffness condensed on its wheels, `S = K_ww - K_wf K_ff^-1 K_fw`
    /// [N/m] (wheels x wheels, row-major): the change of the wheels' static contact forces is
    /// `-S z_w` for wheel displacements `z_w` (exactly 0 on one rail).
    pub fn wheel_condensed_stiffness(&self) -> Result<Vec<f64>> {
        let (_, _, condensed) = self.static_solution_parts()?;
        Ok(condensed)
    }

    /// `(F_w, K_ff^-1 K_fw, S)`: static wheel loads, the response of the other DOFs to unit
    /// wheel displacements (columns) plus `K_ff^-1 f_f` in the last column, and the condensed
    /// stiffness (row-major).
    #[allow(clippy::type_complexity)]
    fn static_solution_parts(&self) -> Result<(Vec<f64>, DMatrix<f64>, Vec<f64>)> {
        let n = self.dof_count();
        let free: Vec<usize> = (0..n).filter(|i| !self.wheel_dofs.contains(i)).collect();
        let nw = self.wheel_count();
        let nf = free.len();
        let mut kff = DMatrix::zeros(nf, nf);
        let mut rhs = DMatrix::zeros(nf, nw + 1);
        for (a, &i) in free.iter().enumerate() {
            for (b, &j) in free.iter().enumerate() {
                kff[(a, b)] = self.stiffness[(i, j)];
            }
            for (w, &dof) in self.wheel_dofs.iter().enumerate() {
                rhs[(a, w)] = self.stiffness[(i, dof)];
            }
            rhs[(a, nw)] = self.load[i];
        }
        let solution = if nf == 0 {
            DMatrix::zeros(0, nw + 1)
        } else {
            kff.clone()
                .cholesky()
                .map(|c| c.solve(&rhs))
                .ok_or_else(|| {
                    Error::Numerical(
                        "the vehicle's springs do not hold its bodies when its wheels are held"
                            .into(),
                    )
                })?
        };
        // S = K_ww - K_wf K_ff^-1 K_fw; entries at round-off of K (a determinate vehicle) are 0.
        let scale = self.stiffness.amax().max(f64::MIN_POSITIVE);
        let mut loads = vec![0.0; nw];
        let mut condensed = vec![0.0; nw * nw];
        for (w, &dw) in self.wheel_dofs.iter().enumerate() {
            for (v, &dv) in self.wheel_dofs.iter().enumerate() {
                let mut s = self.stiffness[(dw, dv)];
                for (a, &i) in free.iter().enumerate() {
                    s -= self.stiffness[(dw, i)] * solution[(a, v)];
                }
                condensed[w * nw + v] = if s.abs() > 1e-12 * scale { s } else { 0.0 };
            }
            let mut f = self.load[dw];
            for (a, &i) in free.iter().enumerate() {
                f -= self.stiffness[(dw, i)] * solution[(a, nw)];
            }
            loads[w] = f;
        }
        Ok((loads, solution, condensed))
    }

    /// The static displacement [m, rad] of every DOF when the wheels sit at
    /// `wheel_displacement` [m] and carry their static loads (the other DOFs from
    /// `K_ff z_f = f_f - K_fw z_w`).
    pub fn static_displacement(&self, wheel_displacement: &[f64]) -> Result<Vec<f64>> {
        let (_, solution, _) = self.static_solution_parts()?;
        let n = self.dof_count();
        let nw = self.wheel_count();
        let mut z = vec![0.0; n];
        let free: Vec<usize> = (0..n).filter(|i| !self.wheel_dofs.contains(i)).collect();
        for (w, &dof) in self.wheel_dofs.iter().enumerate() {
            z[dof] = wheel_displacement[w];
        }
        for (a, &i) in free.iter().enumerate() {
            let mut v = solution[(a, nw)];
            for w in 0..nw {
                v -= solution[(a, w)] * wheel_displacement[w];
            }
            z[i] = v;
        }
        Ok(z)
    }
}

#[cfg(test)]
mod tests {
    use crate::vehicle::{Car, QuarterCar, Vehicle, VehicleKind, STANDARD_GRAVITY};

    /// The Manchester benchmark vehicle (Iwnicki 1998, `docs/models/vehicle.md`), per rail: half
    /// the body, bogie and wheelset, one primary spring per wheel, one secondary per bogie side.
    pub(crate) fn manchester_half_car() -> Car {
        Car {
            body_mass: 16_000.0,
            body_pitch_inertia: 0.985e6,
            bogie_mass: 1_307.5,
            bogie_pitch_inertia: 738.0,
            unsprung_mass: 906.5,
            primary_stiffness: 1.2e6,
            primary_damping: 4.0e3,
            secondary_stiffness: 4.3e5,
            secondary_damping: 2.0e4,
            bogie_spacing: 19.0,
            wheelbase: 2.5,
            cars: 1,
            car_spacing: 0.0,
        }
    }

    /// Static wheel loads by statics: `(m_c / 4 + m_b / 2 + m_w) g` for each wheel of the
    /// symmetric car, `(m_w + m_b + m_c) g` for a quarter car, `static_load` for a wheel.
    #[test]
    fn static_wheel_loads_follow_from_statics() {
        let g = STANDARD_GRAVITY;
        let car = manchester_half_car();
        let v = Vehicle {
            kind: VehicleKind::Car(car),
            speed: 30.0,
            start: 0.0,
            gravity: g,
        };
        v.validate("vehicle[0]").unwrap();
        let model = v.model();
        assert_eq!(model.dof_count(), 10);
        assert_eq!(model.wheel_offsets, vec![0.0, 2.5, 19.0, 21.5]);
        let expected = (16_000.0 / 4.0 + 1_307.5 / 2.0 + 906.5) * g;
        for f in model.static_wheel_loads().unwrap() {
            assert!((f - expected).abs() < 1e-9 * expected, "{f} vs {expected}");
        }
        // Total: the weight of the whole model.
        let q = Vehicle {
            kind: VehicleKind::QuarterCar(QuarterCar {
                unsprung_mass: 900.0,
                primary_stiffness: 1.2e6,
                primary_damping: 4e3,
                bogie_mass: 650.0,
                secondary_stiffness: 4.3e5,
                secondary_damping: 2e4,
                body_mass: 4000.0,
            }),
            speed: 30.0,
            start: 0.0,
            gravity: g,
        };
        let f = q.model().static_wheel_loads().unwrap()[0];
        assert!((f - 5550.0 * g).abs() < 1e-9 * f);
        let w = Vehicle {
            kind: VehicleKind::Wheel {
                unsprung_mass: 900.0,
                static_load: 98.1e3,
            },
            speed: 30.0,
            start: 0.0,
            gravity: g,
        };
        assert_eq!(w.model().static_wheel_loads().unwrap(), vec![98.1e3]);
    }

    /// Static displacement with wheels held at zero: the springs carry the weights above them
    /// (body share on each secondary `m_c g / 2`, deflection `m_c g / (2 k_s)`, etc.).
    #[test]
    fn static_displacement_loads_each_spring_with_the_weight_above_it() {
        let car = manchester_half_car();
        let g = 9.81;
        let v = Vehicle {
            kind: VehicleKind::Car(Car {
                cars: 2,
                car_spacing: 24.0,
                ..car
            }),
            speed: 30.0,
            start: 0.0,
            gravity: g,
        };
        let model = v.model();
        assert_eq!(model.wheel_offsets[4], 24.0);
        let z = model.static_displacement(&[0.0; 8]).unwrap();
        let bogie = (car.body_mass / 2.0 + car.bogie_mass) * g / (2.0 * car.primary_stiffness);
        let body = bogie + car.body_mass * g / (2.0 * car.secondary_stiffness);
        for c in 0..2 {
            assert!((z[10 * c + 2] - bogie).abs() < 1e-12);
            assert!((z[10 * c + 4] - bogie).abs() < 1e-12);
            assert!((z[10 * c] - body).abs() < 1e-12);
            assert!(z[10 * c + 1].abs() < 1e-15);
        }
        // Residual of the whole static equation K z = f - B F.
        let loads = model.static_wheel_loads().unwrap();
        let zv = nalgebra::DVector::from_vec(z);
        let kz = &model.stiffness * zv;
        for i in 0..model.dof_count() {
            let mut f = model.load[i];
            if let Some(w) = model.wheel_dofs.iter().position(|&d| d == i) {
                f -= loads[w];
            }
            assert!((kz[i] - f).abs() < 1e-6, "{i}: {} vs {f}", kz[i]);
        }
    }

    #[test]
    fn bad_vehicles_are_refused() {
        let car = manchester_half_car();
        let mut v = Vehicle {
            kind: VehicleKind::Car(Car {
                wheelbase: 20.0,
                ..car
            }),
            speed: 30.0,
            start: 0.0,
            gravity: 9.81,
        };
        assert!(v
            .validate("vehicle[0]")
            .unwrap_err()
            .to_string()
            .contains("wheelbase"));
        v.kind = VehicleKind::Car(Car {
            cars: 2,
            car_spacing: 20.0,
            ..car
        });
        assert!(v.validate("vehicle[0]").is_err());
        v.kind = VehicleKind::Car(Car {
            body_mass: -1.0,
            ..car
        });
        assert!(v.validate("vehicle[0]").is_err());
        v.kind = VehicleKind::Wheel {
            unsprung_mass: 900.0,
            static_load: 1e5,
        };
        v.speed = -3.0;
        assert!(v.validate("vehicle[0]").is_err());
    }
}
