//! Shared helpers of the time-domain tests: an in-memory recorder and scenario text builders.
#![allow(dead_code)]

use std::path::Path;
use std::sync::atomic::AtomicBool;

use trackdyn::newmark::SolverKind;
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::Simulation;
use trackdyn::Result;

/// The text of the shipped scenario `scenarios/NAME` (`NAME` may name a subfolder).
pub fn scenario_text(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join(name),
    )
    .unwrap()
}

/// The text of the shipped pad scenario `scenarios/pads/FILE`.
pub fn pad_scenario_text(file: &str) -> String {
    scenario_text(&format!("pads/{file}"))
}

/// The track tables of `scenarios/paper_table1_timoshenko.toml`.
pub fn track_tables() -> String {
    scenario_text("paper_table1_timoshenko.toml")
}

/// The same with the Euler-Bernoulli rail of `scenarios/paper_table1.toml`.
pub fn euler_track_tables() -> String {
    scenario_text("paper_table1.toml")
}

/// `text` with the first `from` replaced by `to`; `text` must hold `from` (so that a test
/// whose scenario changed does not pass on an unchanged text).
#[track_caller]
pub fn replace(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "test scenario lacks {from:?}");
    text.replacen(from, to, 1)
}

/// Parses the Table 1 Timoshenko track followed by `run_tables`.
pub fn parse(run_tables: &str) -> Result<Scenario> {
    let text = format!("{}\n{}", track_tables(), run_tables);
    Scenario::from_str(&text, Path::new("test.toml"))
}

/// Parses a scenario file of `scenarios/`.
pub fn scenario_file(name: &str) -> Scenario {
    Scenario::from_file(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("scenarios")
            .join(name),
    )
    .unwrap()
}

pub use trackdyn::timedomain::MemoryRecorder;

/// Runs a scenario's simulation into memory.
pub fn run(scenario: &Scenario) -> MemoryRecorder {
    simulate(scenario).1
}

/// Runs a scenario's simulation into memory: the simulation after its run, and the record.
pub fn simulate(scenario: &Scenario) -> (Simulation, MemoryRecorder) {
    let spec = scenario.run.as_ref().expect("a run scenario");
    let mut simulation = Simulation::new(&scenario.track, spec).unwrap();
    let mut recorder = MemoryRecorder::default();
    simulation
        .run(&mut recorder, &mut |_, _| {}, &AtomicBool::new(false))
        .unwrap();
    (simulation, recorder)
}

/// The block solver's simulation of a run scenario and the reference one on faer's sparse
/// Cholesky, not yet stepped.
pub fn chain_and_faer(scenario: &Scenario) -> (Simulation, Simulation) {
    let spec = scenario.run.as_ref().expect("a run scenario");
    (
        Simulation::with_solver(&scenario.track, spec, SolverKind::BlockChain).unwrap(),
        Simulation::with_solver(&scenario.track, spec, SolverKind::FaerCholesky).unwrap(),
    )
}

/// Advances `a` and the reference `b` `steps` times: the largest difference of any DOF at any
/// step, and the largest |displacement| of the reference.
pub fn history_difference(a: &mut Simulation, b: &mut Simulation, steps: usize) -> (f64, f64) {
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for _ in 0..steps {
        a.advance().unwrap();
        b.advance().unwrap();
        for (x, y) in a.displacement().iter().zip(b.displacement()) {
            worst = worst.max((x - y).abs());
            peak = peak.max(y.abs());
        }
    }
    (worst, peak)
}

/// Requires the time-domain decay rate of `doc` (the `decay-rate --third-octave --json`
/// document of a hammer run's result file) within 1 dB/m and 10 % of the Floquet rate beside
/// it in every one-third-octave band of 100-2500 Hz, and those bands to be the 15 of that
/// range; prints each.
#[track_caller]
pub fn assert_hammer_rate_is_floquets(doc: &serde_json::Value) {
    let mut checked = 0;
    for (i, band) in doc["frequency_hz"].as_array().unwrap().iter().enumerate() {
        let band = band.as_f64().unwrap();
        let td = doc["decay_rate_db_per_m"][i].as_f64().unwrap();
        let fl = doc["floquet_decay_rate_db_per_m"][i].as_f64().unwrap();
        if (100.0..=2500.0).contains(&band) {
            println!("{band} Hz: run {td:.3}, Floquet {fl:.3} dB/m");
            assert!(
                (td - fl).abs() <= 1.0 && (td / fl - 1.0).abs() <= 0.1,
                "{band}: {td} vs {fl}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 15);
}

pub mod cli;
pub mod sweeps;

/// The FFT receptance of a hammer run against the direct frequency solve of the same meshed
/// model ([`trackdyn::fe::fe_receptance_sweep`]) at the trapezoidal rule's warped frequency:
/// the FE frequencies used (every fourth FFT line in 30-2500 Hz, warped) and, per probe, the
/// largest level [dB] and phase [deg] differences. The identity is exact for the semi-discrete
/// model up to the record's truncation (independent: a direct complex solve, no time stepping).
pub struct FftAgainstFe {
    /// The warped frequencies of the FE solves [Hz].
    pub warped_hz: Vec<f64>,
    /// Per probe: (largest |level difference| [dB], largest |phase difference| [deg]).
    pub worst: Vec<(f64, f64)>,
}

impl FftAgainstFe {
    /// Requires the identity to hold at every probe of `probes` (as given to
    /// [`fft_against_fe_receptance`]): within 1e-6 dB and 1e-5 degrees. Prints each probe's
    /// worst after `label`.
    #[track_caller]
    pub fn assert_exact(&self, probes: &[(usize, f64)], label: &str) {
        for (&(_, x), &(worst_db, worst_deg)) in probes.iter().zip(&self.worst) {
            println!("{label}probe x = {x} m: worst {worst_db:.2e} dB, {worst_deg:.2e} deg");
            assert!(worst_db < 1e-6, "x = {x}: {worst_db} dB");
            assert!(worst_deg < 1e-5, "x = {x}: {worst_deg} deg");
        }
    }
}

/// The largest |level difference| [dB] between the rail receptances of two meshed models at
/// `hz` (force on the rail at x = 0, response at `x`).
pub fn largest_level_difference(
    a: &trackdyn::fe::TrackModel,
    b: &trackdyn::fe::TrackModel,
    hz: &[f64],
    x: f64,
) -> f64 {
    let a = trackdyn::fe::fe_receptance_sweep(a, hz, 0.0, x, 50).unwrap();
    let b = trackdyn::fe::fe_receptance_sweep(b, hz, 0.0, x, 50).unwrap();
    a.rail
        .iter()
        .zip(&b.rail)
        .map(|(p, q)| (20.0 * (p.norm() / q.norm()).log10()).abs())
        .fold(0.0, f64::max)
}

/// [`FftAgainstFe`] of the run recorded in `rec` (force on the rail at x = 0, step `dt` [s]) for
/// the probes `(probe index in the record, x [m])`.
pub fn fft_against_fe_receptance(
    model: &trackdyn::fe::TrackModel,
    rec: &trackdyn::timedomain::MemoryRecorder,
    dt: f64,
    probes: &[(usize, f64)],
) -> FftAgainstFe {
    use trackdyn::signal::{fft_receptance, trapezoidal_warped_frequency, FftOptions};
    let force = rec.total_force_history();
    let histories: Vec<Vec<f64>> = probes.iter().map(|&(p, _)| rec.rail_history(p)).collect();
    let refs: Vec<&[f64]> = histories.iter().map(|h| h.as_slice()).collect();
    let fft = fft_receptance(dt, &force, &refs, &FftOptions::default()).unwrap();
    let lines: Vec<(usize, f64)> = fft
        .frequency_hz
        .iter()
        .enumerate()
        .filter(|(_, &f)| (30.0..=2500.0).contains(&f))
        .map(|(k, &f)| (k, f))
        .step_by(4)
        .collect();
    let warped_hz: Vec<f64> = lines
        .iter()
        .map(|&(_, f)| trapezoidal_warped_frequency(f, dt))
        .collect();
    let worst = probes
        .iter()
        .enumerate()
        .map(|(i, &(_, x))| {
            let fe = trackdyn::fe::fe_receptance_sweep(model, &warped_hz, 0.0, x, 50).unwrap();
            let (mut db, mut deg) = (0.0f64, 0.0f64);
            for (j, &(k, _)) in lines.iter().enumerate() {
                let h = fft.receptance[i][k];
                db = db.max((20.0 * (h.norm() / fe.rail[j].norm()).log10()).abs());
                deg = deg.max((h / fe.rail[j]).arg().to_degrees().abs());
            }
            (db, deg)
        })
        .collect();
    FftAgainstFe { warped_hz, worst }
}

/// A short car (Manchester benchmark masses per rail) at 30 m/s on 61 sleepers, 4 elements per
/// span, with the contact `contact` and the irregularity tables `irregularities`.
pub fn short_car_run(contact: &str, irregularities: &str) -> String {
    format!(
        r#"
[mesh]
sleepers = 61
elements_per_span = 4
absorbing_length = 6.0

[time]
step = 5.0e-5
duration = 0.12

[[vehicle]]
kind = "car"
body_mass = 16000.0
body_pitch_inertia = 0.985e6
bogie_mass = 1307.5
bogie_pitch_inertia = 738.0
unsprung_mass = 906.5
primary_stiffness = 1.2e6
primary_damping = 4.0e3
secondary_stiffness = 4.3e5
secondary_damping = 2.0e4
bogie_spacing = 4.2
wheelbase = 1.8
speed = 30.0
start = 4.0

{contact}

{irregularities}

[output]
probes = [0.0]
"#
    )
}

/// A Hertz contact table (the wheel of `scenarios/wheel_corrugation.toml`).
pub const HERTZ: &str = "[contact]\nmodel = \"hertz\"\nhertz_constant = 1.153e11";

/// An `[[irregularity]]` sinusoid of `amplitude` [m] and 0.5 m wavelength from -6 to 12 m, with
/// the extra line `rail` (e.g. `rail = "left"`, or empty).
pub fn sinusoid(amplitude: f64, rail: &str) -> String {
    format!(
        "[[irregularity]]\nkind = \"sinusoid\"\nwavelength = 0.5\namplitude = {amplitude}\n\
         from = -6.0\nto = 12.0\n{rail}\n"
    )
}

/// Largest absolute entry of a recorded table.
pub fn peak(rows: &[Vec<f64>]) -> f64 {
    rows.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// Asserts that the run `two` of a symmetric car of [`short_car_run`] on a two-rail track
/// (contacts left, right per wheelset; the per-rail half's 10 DOFs, then the 4 right wheels)
/// equals the run `one` of its half on the one-rail track: every contact force within
/// `relative` of the peak force, every vehicle DOF within `relative` of the largest, and the
/// contact kept throughout. Prints the differences.
#[track_caller]
pub fn assert_symmetric_car_equals_half_car(
    one: &MemoryRecorder,
    two: &MemoryRecorder,
    relative: f64,
) {
    let scale = peak(&one.contact_force);
    let low = one
        .contact_force
        .iter()
        .flatten()
        .fold(f64::INFINITY, |m, v| m.min(*v));
    let (mut worst_force, mut worst_dof) = (0.0f64, 0.0f64);
    let dof_scale = peak(&one.vehicle_displacement);
    for (a, b) in one.contact_force.iter().zip(&two.contact_force) {
        for k in 0..4 {
            worst_force = worst_force
                .max((b[2 * k] - a[k]).abs())
                .max((b[2 * k + 1] - a[k]).abs());
        }
    }
    for (a, b) in one
        .vehicle_displacement
        .iter()
        .zip(&two.vehicle_displacement)
    {
        // Two rails: the half's 10 DOFs (left wheels in place), then the 4 right wheels.
        for i in 0..10 {
            worst_dof = worst_dof.max((b[i] - a[i]).abs());
        }
        for k in 0..4 {
            worst_dof = worst_dof.max((b[10 + k] - a[6 + k]).abs());
        }
    }
    println!(
        "{} rows; contact force {:.1} .. {:.1} kN: largest difference {worst_force:.2e} N \
         ({:.1e}); vehicle DOFs {worst_dof:.2e} ({:.1e} of the largest)",
        one.contact_force.len(),
        low / 1e3,
        scale / 1e3,
        worst_force / scale,
        worst_dof / dof_scale
    );
    assert!(low > 0.0, "the contact is kept");
    assert_eq!(one.contact_force.len(), two.contact_force.len());
    assert!(worst_force < relative * scale);
    assert!(worst_dof < relative * dof_scale);
}

/// The run tables of the hammer checks on 101 sleepers (6 elements per span, 12 m absorbing
/// ends, a 0.2 ms half-sine of 10 kN above the middle sleeper, 0.25 s at `dt` [s], probes at 0
/// and 1.5 m).
pub fn hammer_101_sleepers(dt: f64) -> String {
    format!(
        r#"
[mesh]
sleepers = 101
elements_per_span = 6
absorbing_length = 12.0
[time]
step = {dt}
duration = 0.25
[[load]]
kind = "impulse"
shape = "half-sine"
peak = 1.0e4
duration = 2.0e-4
at = 0.0
[output]
probes = [0.0, 1.5]
"#
    )
}

/// `trackdyn decay-rate decay_rate_hammer.h5 --third-octave --json --to 2900` in `dir` (the
/// result of `scenarios/decay_rate_hammer.toml` run there), required to succeed from the
/// time-domain record: the document it prints.
#[track_caller]
pub fn hammer_file_third_octave_rate(dir: &Path) -> serde_json::Value {
    let ran = cli::run_args_in(
        dir,
        &[
            "decay-rate",
            "decay_rate_hammer.h5",
            "--third-octave",
            "--json",
            "--to",
            "2900",
        ],
    );
    assert_eq!(ran.code, 0, "{}", ran.stderr);
    let r: serde_json::Value = serde_json::from_str(&ran.stdout).unwrap();
    assert_eq!(r["source"], "time-domain");
    r
}
