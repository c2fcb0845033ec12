//! Vehicle–track interaction checks (`docs/models/vehicle.md`, issue 12 item 5), on the shipped
//! scenarios `scenarios/dipped_joint_100kmh.toml` and `scenarios/wheel_flat_50mm.toml` (compiled
//! in; the reference track of `docs/models/vehicle.md`, Euler-Bernoulli UIC60 on 150 MN/m
//! supports):
//! - a wheel at low speed on a smooth rail carries its static load with the Hertz deflection
//!   `(P0 / C_H)^(2/3)`;
//! - small sinusoidal roughness with a linear contact against the linear receptance theory
//!   `dF = r / (alpha_W + alpha_C + alpha_R)`, `alpha_R` the Floquet point receptance of the
//!   infinite track averaged over a bay;
//! - a dipped joint against Jenkins' P2 formula (within 10 %), at 50, 100 and 144 km/h;
//! - the peak force of a wheel flat under a halved time step and a refined mesh (within 1 %).

use std::f64::consts::PI;
use std::path::Path;
use std::sync::atomic::AtomicBool;

use super::CheckRow;
use crate::contact::ContactLaw;
use crate::error::{Error, Result};
use crate::floquet::Receptance;
use crate::scenario::Scenario;
use crate::timedomain::{MemoryRecorder, Simulation};
use crate::C64;

/// `scenarios/dipped_joint_100kmh.toml`, compiled in.
pub const DIPPED_JOINT_SCENARIO: &str = include_str!("../../scenarios/dipped_joint_100kmh.toml");
/// `scenarios/wheel_flat_50mm.toml`, compiled in.
pub const WHEEL_FLAT_SCENARIO: &str = include_str!("../../scenarios/wheel_flat_50mm.toml");

/// Tolerances of the vehicle checks, with their reasons.
pub struct Tolerances;

impl Tolerances {
    /// A wheel at 1 m/s on a smooth rail: the dynamic part of its force is `m v^2 w''` with
    /// `w` the rail's deflection under it (about 50 µm over half a bay), of order 1 N in
    /// 98 kN: 1e-4 relative leaves a factor 10.
    pub const STATIC_RELATIVE: f64 = 1e-4;
    /// The linear theory with the receptance of a standing load: a moving one sees the
    /// rail's near field Doppler-shifted (`k v / w`, about 1.5 % at 10 m/s, 400 Hz; see
    /// `tests/contact_linear_theory.rs`), and the FE rail at 10 elements per span departs
    /// from the Floquet receptance by about 1 % at 400 Hz: 3 %.
    pub const LINEAR_THEORY_RELATIVE: f64 = 0.03;
    /// The issue: Jenkins' P2 formula within 10 % (docs/models/vehicle.md: a discrete-support FE
    /// model of this track holds it within about 7 %).
    pub const JENKINS_P2_RELATIVE: f64 = 0.10;
    /// The issue: halving the step or the element length changes the flat's peak force by
    /// less than 1 %.
    pub const CONVERGENCE_RELATIVE: f64 = 0.01;
}

/// The equivalent track of Jenkins' formula, per rail (docs/models/vehicle.md, British practice):
/// mass [kg], stiffness [N/m], damping [N s/m].
pub const JENKINS_TRACK: (f64, f64, f64) = (245.0, 150e6, 55.4e3);

/// Jenkins et al. (1974): `P2 = P0 + 2 alpha V sqrt(m_u / (m_u + m_t)) [1 - C_t pi /
/// (4 sqrt(K_t (m_u + m_t)))] sqrt(K_t m_u)` [N], with `angle` = `2 alpha` [rad], `speed`
/// [m/s], `static_load` P0 [N], `unsprung_mass` m_u [kg] and the track of [`JENKINS_TRACK`].
pub fn jenkins_p2(static_load: f64, unsprung_mass: f64, angle: f64, speed: f64) -> f64 {
    let (mt, kt, ct) = JENKINS_TRACK;
    let mu = unsprung_mass;
    static_load
        + angle
            * speed
            * (mu / (mu + mt)).sqrt()
            * (1.0 - ct * PI / (4.0 * (kt * (mu + mt)).sqrt()))
            * (kt * mu).sqrt()
}

/// A variant of a compiled-in scenario: `changes` are (table, key, value) set in its TOML
/// (tables of arrays take their first element).
pub fn variant(text: &str, changes: &[(&str, &str, toml::Value)]) -> Result<Scenario> {
    let mut doc: toml::Table =
        toml::from_str(text).map_err(|e| Error::Numerical(format!("validation scenario: {e}")))?;
    for (table, key, value) in changes {
        let t = match doc.get_mut(*table) {
            Some(toml::Value::Table(t)) => t,
            Some(toml::Value::Array(a)) => match a.first_mut() {
                Some(toml::Value::Table(t)) => t,
                _ => return Err(Error::Numerical(format!("validation: [[{table}]] empty"))),
            },
            _ => {
                let fresh = toml::Value::Table(toml::Table::new());
                doc.insert(table.to_string(), fresh);
                match doc.get_mut(*table) {
                    Some(toml::Value::Table(t)) => t,
                    _ => unreachable!("just inserted"),
                }
            }
        };
        if matches!(value, toml::Value::String(s) if s == "(remove)") {
            t.remove(*key);
        } else {
            t.insert(key.to_string(), value.clone());
        }
    }
    let text =
        toml::to_string(&doc).map_err(|e| Error::Numerical(format!("validation scenario: {e}")))?;
    Scenario::from_str(&text, Path::new("validation-vehicle.toml"))
}

fn float(v: f64) -> toml::Value {
    toml::Value::Float(v)
}

fn remove() -> toml::Value {
    toml::Value::String("(remove)".into())
}

/// Runs a scenario into memory, recording every step.
fn run(scenario: &Scenario) -> Result<MemoryRecorder> {
    let spec = scenario
        .run
        .as_ref()
        .ok_or_else(|| Error::Numerical("validation: not a run scenario".into()))?;
    let mut sim = Simulation::new(&scenario.track, spec)?;
    let mut recorder = MemoryRecorder::default();
    sim.run(&mut recorder, &mut |_, _| {}, &AtomicBool::new(false))?;
    Ok(recorder)
}

fn relative_row(
    name: String,
    expected: f64,
    computed: f64,
    unit: &str,
    scale: f64,
    tol: f64,
    note: &str,
) -> CheckRow {
    let deviation = computed / expected - 1.0;
    CheckRow {
        name,
        expected: format!("{:.4} {unit}", expected / scale),
        computed: format!("{:.4} {unit}", computed / scale),
        deviation: format!("{:+.3} %", 100.0 * deviation),
        tolerance: format!("{} %", 100.0 * tol),
        passed: deviation.abs() <= tol,
        note: note.to_string(),
    }
}

/// The static wheel load and Hertz constant of the scenarios.
fn wheel_data(scenario: &Scenario) -> Result<(f64, f64, ContactLaw)> {
    let spec = scenario.run.as_ref().expect("a run");
    let setup = &spec.interaction.vehicles[0];
    match setup.vehicle.kind {
        crate::vehicle::VehicleKind::Wheel {
            unsprung_mass,
            static_load,
        } => Ok((static_load, unsprung_mass, setup.contact)),
        _ => Err(Error::Numerical("validation: a wheel expected".into())),
    }
}

/// Static load and Hertz deflection of a slow wheel on the smooth rail.
fn static_rows() -> Result<Vec<CheckRow>> {
    let scenario = variant(
        DIPPED_JOINT_SCENARIO,
        &[
            ("vehicle", "speed", float(1.0)),
            ("vehicle", "start", float(-3.0)),
            ("time", "duration", float(0.3)),
            ("time", "step", float(5e-5)),
            ("irregularity", "(all)", remove()),
        ],
    )?;
    let (p0, _, law) = wheel_data(&scenario)?;
    let record = run(&scenario)?;
    let forces = record.contact_force_history(0);
    let worst_force = forces
        .iter()
        .copied()
        .max_by(|a, b| (a - p0).abs().total_cmp(&(b - p0).abs()))
        .unwrap_or(f64::NAN);
    let hertz = law.static_compression(p0);
    let worst_delta = record
        .wheel_displacement
        .iter()
        .zip(&record.wheel_rail_displacement)
        .map(|(z, w)| z[0] - w[0])
        .max_by(|a, b| (a - hertz).abs().total_cmp(&(b - hertz).abs()))
        .unwrap_or(f64::NAN);
    let t = Tolerances::STATIC_RELATIVE;
    Ok(vec![
        relative_row(
            "wheel at 1 m/s on a smooth rail: contact force (worst of the run)".into(),
            p0,
            worst_force,
            "kN",
            1e3,
            t,
            "the static wheel load P0 = 98.1 kN; the dynamic part m v^2 w'' is of order 1 N",
        ),
        relative_row(
            "wheel at 1 m/s: contact compression z - w (worst of the run)".into(),
            hertz,
            worst_delta,
            "µm",
            1e-6,
            t,
            "Hertz deflection (P0 / C_H)^(2/3), C_H = 1.153e11 N/m^1.5 (docs/models/vehicle.md: 91 µm at 100 kN)",
        ),
    ])
}

/// Small roughness with a linear contact against the linear receptance theory.
fn linear_theory_row() -> Result<CheckRow> {
    let (speed, wavelength, amplitude) = (10.0, 0.025, 5e-6);
    let base = variant(DIPPED_JOINT_SCENARIO, &[])?;
    let (p0, mass, hertz) = wheel_data(&base)?;
    let k_h = hertz.linearised_stiffness(p0);
    let l = base.track.sleeper_spacing();
    let start = -3.0;
    let bay_time = l / speed;
    let duration = 6.0 * bay_time;
    let mut contact = toml::Table::new();
    contact.insert("model".into(), toml::Value::String("linear".into()));
    contact.insert("stiffness".into(), float(k_h));
    contact.insert("tension".into(), toml::Value::Boolean(true));
    let scenario = variant(
        DIPPED_JOINT_SCENARIO,
        &[
            ("vehicle", "speed", float(speed)),
            ("vehicle", "start", float(start)),
            ("time", "duration", float(duration)),
            ("contact", "wheel_radius", remove()),
            ("contact", "model", toml::Value::String("linear".into())),
            ("contact", "stiffness", float(k_h)),
            ("contact", "tension", toml::Value::Boolean(true)),
            (
                "irregularity",
                "kind",
                toml::Value::String("sinusoid".into()),
            ),
            ("irregularity", "at", remove()),
            ("irregularity", "half_width", remove()),
            ("irregularity", "depth", remove()),
            ("irregularity", "shape", remove()),
            ("irregularity", "wavelength", float(wavelength)),
            ("irregularity", "amplitude", float(amplitude)),
            // The wheel starts at a crest: no vertical velocity is needed at t = 0.
            ("irregularity", "from", float(start - wavelength / 4.0)),
            ("output", "every", toml::Value::Integer(1)),
        ],
    )?;
    let record = run(&scenario)?;
    let w = 2.0 * PI * speed / wavelength;
    let fit_from = duration - 3.0 * bay_time;
    let mut normal = nalgebra::Matrix3::<f64>::zeros();
    let mut rhs = nalgebra::Vector3::<f64>::zeros();
    for (t, f) in record.time.iter().zip(record.contact_force_history(0)) {
        if *t > fit_from {
            let basis = nalgebra::Vector3::new((w * t).cos(), (w * t).sin(), 1.0);
            normal += basis * basis.transpose();
            rhs += basis * f;
        }
    }
    let c = normal
        .lu()
        .solve(&rhs)
        .ok_or_else(|| Error::Numerical("linear theory fit: singular".into()))?;
    let computed = c[0].hypot(c[1]);
    let frequency = speed / wavelength;
    let receptance = Receptance::new(&base.track.periodic_rail());
    let points = 24;
    let mut mean = 0.0;
    for i in 0..points {
        let x = l * i as f64 / points as f64;
        let rail = receptance.point(frequency, x)?;
        let sum = C64::new(-1.0 / (mass * w * w) + 1.0 / k_h, 0.0) + rail;
        mean += 1.0 / sum.norm() / points as f64;
    }
    Ok(relative_row(
        format!(
            "wheel on {} µm roughness, {} mm at {speed} m/s ({frequency} Hz), linear contact: \
             force amplitude",
            amplitude * 1e6,
            wavelength * 1e3
        ),
        amplitude * mean,
        computed,
        "N",
        1.0,
        Tolerances::LINEAR_THEORY_RELATIVE,
        "r / |alpha_W + alpha_C + alpha_R| (Thompson 2009), alpha_R the Floquet point receptance \
         averaged over a bay; least-squares fit over the last three bays (sleeper-passing \
         sidebands drop out)",
    ))
}

/// Jenkins' P2 at a dipped joint.
fn jenkins_rows(quick: bool) -> Result<Vec<CheckRow>> {
    let speeds: &[f64] = if quick {
        &[100.0]
    } else {
        &[50.0, 100.0, 144.0]
    };
    let mut rows = Vec::new();
    for &kmh in speeds {
        let v = kmh / 3.6;
        // From x = -6 m to 2.3 m past the joint.
        let scenario = variant(
            DIPPED_JOINT_SCENARIO,
            &[
                ("vehicle", "speed", float(v)),
                ("time", "duration", float(8.3 / v)),
                ("output", "every", toml::Value::Integer(1)),
            ],
        )?;
        let (p0, mass, _) = wheel_data(&scenario)?;
        let spec = scenario.run.as_ref().expect("a run");
        let (angle, joint) = match &spec.interaction.profile.parts[0] {
            crate::irregularity::RailIrregularity::DippedJoint(j) => (j.angle(), j.at),
            _ => {
                return Err(Error::Numerical(
                    "validation: a dipped joint expected".into(),
                ))
            }
        };
        let record = run(&scenario)?;
        let p2 = p2_force(
            &record.time,
            &record.contact_force_history(0),
            &record.wheel_position_history(0),
            joint,
            p0,
        );
        rows.push(relative_row(
            format!("dipped joint (cosine, 2 alpha = {angle:.4} rad) at {kmh} km/h: P2"),
            jenkins_p2(p0, mass, angle, v),
            p2,
            "kN",
            1e3,
            Tolerances::JENKINS_P2_RELATIVE,
            "Jenkins et al. (1974) with m_t 245 kg, K_t 150 MN/m, C_t 55.4 kN s/m (docs/models/vehicle.md: \
             260 kN at 100 km/h); P2: first peak after the joint of the force low-passed at \
             250 Hz (zero-phase second-order Butterworth), which removes P1; a landing after a \
             loss of contact is not P2",
        ));
    }
    Ok(rows)
}

/// Cut-off [Hz] of the low-pass that separates P2 (30-90 Hz) from P1 (around 1 kHz).
pub const P2_CUTOFF_HZ: f64 = 250.0;

/// The P2 force [N]: the first peak after the joint of the force `force` [N] (sampled at
/// `time` [s], uniform) low-passed at [`P2_CUTOFF_HZ`] (zero-phase second-order Butterworth,
/// forward and back): its largest value from the row where the wheel reaches the joint
/// (`position` [m] of the wheel at each row, `joint` [m]) until it falls back below the static
/// load `static_load` [N]. A later peak (the landing after a loss of contact) is not P2.
pub fn p2_force(
    time: &[f64],
    force: &[f64],
    position: &[f64],
    joint: f64,
    static_load: f64,
) -> f64 {
    let smooth = low_pass(time, force);
    let Some(start) = position.iter().position(|&x| x >= joint) else {
        return f64::NAN;
    };
    let mut peak = f64::NEG_INFINITY;
    for &y in &smooth[start..] {
        if y > peak {
            peak = y;
        }
        if peak > static_load && y < static_load {
            break;
        }
    }
    peak
}

/// `force` low-passed at [`P2_CUTOFF_HZ`]: a second-order Butterworth (bilinear transform,
/// prewarped) run forward and back (zero phase, `|H|^2 = 1 / (1 + (f / fc)^4)`), each pass
/// starting at rest on its first value.
pub fn low_pass(time: &[f64], force: &[f64]) -> Vec<f64> {
    if time.len() < 3 {
        return force.to_vec();
    }
    let dt = time[1] - time[0];
    let k = (PI * P2_CUTOFF_HZ * dt).tan();
    let norm = 1.0 / (1.0 + std::f64::consts::SQRT_2 * k + k * k);
    let b = [k * k * norm, 2.0 * k * k * norm, k * k * norm];
    let a = [
        2.0 * (k * k - 1.0) * norm,
        (1.0 - std::f64::consts::SQRT_2 * k + k * k) * norm,
    ];
    let filter = |x: &[f64]| -> Vec<f64> {
        let mut y = vec![0.0; x.len()];
        let (mut x1, mut x2, mut y1, mut y2) = (x[0], x[0], x[0], x[0]);
        for (i, &xi) in x.iter().enumerate() {
            let yi = b[0] * xi + b[1] * x1 + b[2] * x2 - a[0] * y1 - a[1] * y2;
            y[i] = yi;
            x2 = x1;
            x1 = xi;
            y2 = y1;
            y1 = yi;
        }
        y
    };
    let forward = filter(force);
    let reversed: Vec<f64> = forward.into_iter().rev().collect();
    let mut back = filter(&reversed);
    back.reverse();
    back
}

/// Peak force of the wheel flat at 100 km/h and its convergence.
fn flat_rows() -> Result<Vec<CheckRow>> {
    let base = [("output", "every", toml::Value::Integer(1))];
    let peak = |changes: &[(&str, &str, toml::Value)]| -> Result<f64> {
        let mut all = base.to_vec();
        all.extend_from_slice(changes);
        let record = run(&variant(WHEEL_FLAT_SCENARIO, &all)?)?;
        Ok(record
            .contact_force_history(0)
            .into_iter()
            .fold(f64::NEG_INFINITY, f64::max))
    };
    let reference = variant(WHEEL_FLAT_SCENARIO, &[])?;
    let spec = reference.run.as_ref().expect("a run");
    let (dt, elements) = (spec.time.step, spec.mesh.elements_per_span);
    let p = peak(&[])?;
    let p_dt = peak(&[("time", "step", float(dt / 2.0))])?;
    let p_h = peak(&[(
        "mesh",
        "elements_per_span",
        toml::Value::Integer(2 * elements as i64),
    )])?;
    let t = Tolerances::CONVERGENCE_RELATIVE;
    let note = format!(
        "new 50 mm flat, 98.1 kN, 900 kg, 100 km/h (scenarios/wheel_flat_50mm.toml: step {dt} \
         s, {elements} elements per span); reference of docs/models/vehicle.md: about 400 kN"
    );
    Ok(vec![
        relative_row(
            format!(
                "wheel flat peak force: time step {} s against {dt} s",
                dt / 2.0
            ),
            p,
            p_dt,
            "kN",
            1e3,
            t,
            &note,
        ),
        relative_row(
            format!(
                "wheel flat peak force: {} elements per span against {elements}",
                2 * elements
            ),
            p,
            p_h,
            "kN",
            1e3,
            t,
            &note,
        ),
    ])
}

/// Every vehicle check (`quick`: Jenkins at 100 km/h only).
pub fn vehicle_checks(quick: bool) -> Result<Vec<CheckRow>> {
    let mut rows = static_rows()?;
    rows.push(linear_theory_row()?);
    rows.extend(jenkins_rows(quick)?);
    rows.extend(flat_rows()?);
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jenkins_formula_gives_the_documented_worked_numbers() {
        // docs/models/vehicle.md: 179 / 260 / 331 / 422 kN at 50 / 100 / 144 / 200 km/h.
        for (kmh, expected) in [
            (50.0, 179e3),
            (100.0, 260e3),
            (144.0, 331e3),
            (200.0, 422e3),
        ] {
            let p2 = jenkins_p2(98.1e3, 900.0, 0.02, kmh / 3.6);
            assert!((p2 - expected).abs() < 1e3, "{kmh} km/h: {p2}");
        }
    }

    #[test]
    fn the_low_pass_keeps_a_60_hz_peak_and_removes_a_1_khz_one() {
        let dt = 2e-5;
        let time: Vec<f64> = (0..20000).map(|i| i as f64 * dt).collect();
        let peak = |f: f64| {
            let x: Vec<f64> = time.iter().map(|t| (2.0 * PI * f * t).sin()).collect();
            let y = low_pass(&time, &x);
            // Away from the ends (the passes start at rest).
            y[5000..15000].iter().copied().fold(0.0, f64::max)
        };
        // Forward and back: |H|^2 = 1 / (1 + (f / fc)^4).
        let expected = 1.0 / (1.0 + (60.0f64 / P2_CUTOFF_HZ).powi(4));
        assert!((peak(60.0) - expected).abs() < 1e-3, "{}", peak(60.0));
        assert!(peak(1000.0) < 0.01, "{}", peak(1000.0));
    }
}
