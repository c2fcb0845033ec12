//! Cross-validation of the two solvers: the time-domain finite-element simulator of a finite
//! track against the Floquet solver of the infinite track (issue 4). Every check yields
//! [`CheckRow`]s; the tolerances are fixed in [`Tolerances`] with the reason for each.

use std::sync::atomic::AtomicBool;

use num_complex::Complex64 as C64;
use rayon::prelude::*;

use super::CheckRow;
use crate::error::{Error, Result};
use crate::fe::absorb::AbsorbingZone;
use crate::fe::loads::{Load, LoadKind, LoadRail, PulseShape};
use crate::floquet::{LoadedTrack, Receptance};
use crate::signal::{fft_receptance, FftOptions};
use crate::timedomain::scenario::{MeshSettings, RunSpec, TimeSettings};
use crate::timedomain::simulation::{static_deflection, Simulation};
use crate::timedomain::{MemoryRecorder, OutputSettings};
use crate::track::Track;

/// Tolerances of the cross-checks (issue 4), fixed here; none may be widened to pass.
#[derive(Debug, Clone, Copy)]
pub struct Tolerances;

impl Tolerances {
    /// Impulse receptance magnitude [dB] at every frequency of the band: 0.5 dB is about 6 %,
    /// what a careful measurement of track receptance resolves.
    pub const IMPULSE_DB: f64 = 0.5;
    /// Impulse receptance phase [deg].
    pub const IMPULSE_DEG: f64 = 5.0;
    /// Band of the impulse comparison [Hz]: above 30 Hz the record is long compared with the
    /// period; up to 2.5 kHz the pulse and mesh resolve the waves.
    pub const IMPULSE_BAND_HZ: [f64; 2] = [30.0, 2500.0];
    /// Static deflection, relative: the elements are exact statically, so only the finite
    /// track and the solve remain.
    pub const STATIC_RELATIVE: f64 = 5e-3;
    /// Harmonic steady state, amplitude relative [-].
    pub const HARMONIC_RELATIVE: f64 = 1e-2;
    /// Harmonic steady state, phase [deg].
    pub const HARMONIC_DEG: f64 = 2.0;
    /// Moving load at 1 m/s vs the static influence line, relative to the peak deflection.
    pub const MOVING_RELATIVE: f64 = 1e-2;
}

/// Discretisation of the time-domain runs of the cross-checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSettings {
    /// Sleepers of the finite track (odd).
    pub sleepers: usize,
    /// Rail elements per span.
    pub elements_per_span: usize,
    /// Time step [s].
    pub time_step: f64,
}

impl Default for RunSettings {
    /// 201 sleepers (120 m, with 18 m absorbing zones at each end), 10 elements per span,
    /// 2e-5 s: the issue-3 benchmark model.
    fn default() -> Self {
        RunSettings {
            sleepers: 201,
            elements_per_span: 10,
            time_step: 2e-5,
        }
    }
}

pub(crate) fn spec(
    settings: &RunSettings,
    duration: f64,
    loads: Vec<Load>,
    probes: Vec<f64>,
    every: usize,
) -> RunSpec {
    RunSpec {
        mesh: MeshSettings {
            sleepers: settings.sleepers,
            elements_per_span: settings.elements_per_span,
            absorbing: AbsorbingZone::default(),
        },
        time: TimeSettings {
            step: settings.time_step,
            duration,
            beta: 0.25,
            gamma: 0.5,
            start_from_static: loads.iter().any(|l| l.is_moving()),
        },
        loads,
        output: OutputSettings {
            file: "validation-run.h5".into(),
            probes,
            every,
            snapshot_times: Vec::new(),
        },
        interaction: Default::default(),
        scenario_text: String::new(),
        supports: Default::default(),
        hanging_sleepers: Vec::new(),
        spans: None,
        warnings: Vec::new(),
        scenario_warnings: Vec::new(),
    }
}

pub(crate) fn simulate(track: &Track, spec: &RunSpec) -> Result<MemoryRecorder> {
    let mut sim = Simulation::new(track, spec)?;
    let mut rec = MemoryRecorder::default();
    sim.run(&mut rec, &mut |_, _| {}, &AtomicBool::new(false))?;
    Ok(rec)
}

/// Deviation of `got` from `want`: (magnitude [dB], phase [deg]).
fn db_deg(got: C64, want: C64) -> (f64, f64) {
    let r = got / want;
    (20.0 * r.norm().log10(), r.arg().to_degrees())
}

/// A time-domain receptance compared with the Floquet one over a band.
#[derive(Debug, Clone, PartialEq)]
pub struct ReceptanceComparison {
    /// What was compared.
    pub label: String,
    /// Frequencies [Hz].
    pub frequency_hz: Vec<f64>,
    /// Time-domain (FFT) receptance [m/N].
    pub time_domain: Vec<C64>,
    /// Floquet receptance [m/N].
    pub floquet: Vec<C64>,
    /// Largest |deviation| of magnitude [dB] and the frequency where it occurs [Hz].
    pub worst_db: (f64, f64),
    /// Largest |deviation| of phase [deg] and its frequency [Hz].
    pub worst_deg: (f64, f64),
    /// Top of the usable band of the FFT [Hz].
    pub usable_top_hz: f64,
}

impl ReceptanceComparison {
    /// The comparison of `time_domain` with `floquet` [m/N] at `frequency_hz` [Hz] (all of the
    /// same length), with its worst deviations; `usable_top_hz` [Hz] is the top of the FFT's
    /// usable band.
    pub fn new(
        label: String,
        frequency_hz: Vec<f64>,
        time_domain: Vec<C64>,
        floquet: Vec<C64>,
        usable_top_hz: f64,
    ) -> Self {
        let mut worst_db = (0.0f64, 0.0);
        let mut worst_deg = (0.0f64, 0.0);
        for ((f, g), w) in frequency_hz.iter().zip(&time_domain).zip(&floquet) {
            let (db, deg) = db_deg(*g, *w);
            if db.abs() > worst_db.0.abs() {
                worst_db = (db, *f);
            }
            if deg.abs() > worst_deg.0.abs() {
                worst_deg = (deg, *f);
            }
        }
        ReceptanceComparison {
            label,
            frequency_hz,
            time_domain,
            floquet,
            worst_db,
            worst_deg,
            usable_top_hz,
        }
    }
}

/// Impulse runs at `force_x` [m] (a 0.4 ms half-sine: first spectral zero 3.7 kHz), FFT
/// receptance of the rail under the load and of the nearest sleeper, compared with the
/// Floquet receptance over [`Tolerances::IMPULSE_BAND_HZ`].
pub fn impulse_comparison(
    track: &Track,
    label: &str,
    force_x: f64,
    settings: &RunSettings,
) -> Result<[ReceptanceComparison; 2]> {
    let pulse = Load {
        kind: LoadKind::Impulse {
            shape: PulseShape::HalfSine,
            peak: 1.0e4,
            duration: 4.0e-4,
            at: force_x,
        },
        rail: LoadRail::Both,
    };
    let duration = 0.4;
    let run = simulate(
        track,
        &spec(settings, duration, vec![pulse], vec![force_x], 1),
    )?;
    let dt = settings.time_step;
    let fft = fft_receptance(
        dt,
        &run.total_force_history(),
        &[&run.rail_history(0), &run.sleeper_history(0)],
        &FftOptions::default(),
    )?;
    let [lo, hi] = Tolerances::IMPULSE_BAND_HZ;
    if fft.usable_band_hz[1] < hi {
        return Err(Error::Numerical(format!(
            "{label}: the usable band of the impulse ends at {:.0} Hz, below {hi} Hz",
            fft.usable_band_hz[1]
        )));
    }
    let picks: Vec<usize> = (0..fft.frequency_hz.len())
        .filter(|&k| (lo..=hi).contains(&fft.frequency_hz[k]))
        .collect();
    let frequency_hz: Vec<f64> = picks.iter().map(|&k| fft.frequency_hz[k]).collect();
    let periodic = track.periodic_rail();
    let floquet: Vec<(C64, C64)> = frequency_hz
        .par_iter()
        .map(|&f| {
            let loaded = LoadedTrack::new(&periodic, f, force_x)?;
            let sleeper = loaded.nearest_sleeper(force_x);
            Ok((loaded.rail(force_x), loaded.sleeper(sleeper)))
        })
        .collect::<Result<_>>()?;
    let build = |which: usize, name: &str| {
        ReceptanceComparison::new(
            format!("{label}, {name}"),
            frequency_hz.clone(),
            picks.iter().map(|&k| fft.receptance[which][k]).collect(),
            floquet
                .iter()
                .map(|p| if which == 0 { p.0 } else { p.1 })
                .collect(),
            fft.usable_band_hz[1],
        )
    };
    Ok([
        build(0, "rail under the load"),
        build(1, "sleeper nearest the load"),
    ])
}

/// Check rows of an impulse comparison.
pub fn impulse_rows(c: &ReceptanceComparison) -> Vec<CheckRow> {
    let [lo, hi] = Tolerances::IMPULSE_BAND_HZ;
    vec![
        CheckRow {
            name: format!("impulse FFT receptance |H|, {}", c.label),
            expected: "Floquet |H|".into(),
            computed: format!("worst at {:.0} Hz", c.worst_db.1),
            deviation: format!("{:+.3} dB", c.worst_db.0),
            tolerance: format!("{} dB", Tolerances::IMPULSE_DB),
            passed: c.worst_db.0.abs() <= Tolerances::IMPULSE_DB,
            note: format!(
                "every FFT frequency in {lo}-{hi} Hz ({} points); usable band to {:.0} Hz",
                c.frequency_hz.len(),
                c.usable_top_hz
            ),
        },
        CheckRow {
            name: format!("impulse FFT receptance phase, {}", c.label),
            expected: "Floquet phase".into(),
            computed: format!("worst at {:.0} Hz", c.worst_deg.1),
            deviation: format!("{:+.2} deg", c.worst_deg.0),
            tolerance: format!("{} deg", Tolerances::IMPULSE_DEG),
            passed: c.worst_deg.0.abs() <= Tolerances::IMPULSE_DEG,
            note: format!("every FFT frequency in {lo}-{hi} Hz"),
        },
    ]
}

/// Static deflection of the meshed track vs the Floquet static receptance, at `force_x` [m].
pub fn static_rows(track: &Track, label: &str, settings: &RunSettings) -> Result<Vec<CheckRow>> {
    let pulse = |at: f64| Load {
        kind: LoadKind::Impulse {
            shape: PulseShape::HalfSine,
            peak: 1.0,
            duration: 1e-3,
            at,
        },
        rail: LoadRail::Both,
    };
    let sim = Simulation::new(
        track,
        &spec(
            settings,
            10.0 * settings.time_step,
            vec![pulse(0.0)],
            vec![0.0],
            1,
        ),
    )?;
    let periodic = track.periodic_rail();
    let mut rows = Vec::new();
    for (x, where_) in [
        (0.0, "above a sleeper"),
        (0.5 * track.sleeper_spacing(), "mid-span"),
    ] {
        let fe = static_deflection(sim.model(), &[(x, 1.0)], x)?;
        let floquet = Receptance::new(&periodic).point(0.0, x)?.re;
        let rel = fe / floquet - 1.0;
        rows.push(CheckRow {
            name: format!("static deflection {where_}, {label}"),
            expected: format!("{floquet:.5e} m/N"),
            computed: format!("{fe:.5e} m/N"),
            deviation: format!("{:+.4} %", 100.0 * rel),
            tolerance: format!("{} %", 100.0 * Tolerances::STATIC_RELATIVE),
            passed: rel.abs() <= Tolerances::STATIC_RELATIVE,
            note: "Floquet receptance at 0 Hz; FE: one static solve of K u = f".into(),
        });
    }
    Ok(rows)
}

/// Harmonic load at `frequency_hz` at x = 0: steady-state amplitude and phase of the rail at
/// `distances` [m] from the load, by demodulation over the last whole periods, vs the Floquet
/// transfer receptance.
pub fn harmonic_rows(
    track: &Track,
    label: &str,
    frequency_hz: f64,
    distances: &[f64],
    settings: &RunSettings,
) -> Result<Vec<CheckRow>> {
    let period = 1.0 / frequency_hz;
    let ramp = (10.0 * period).max(0.02);
    let settle = 0.12;
    let periods_demodulated = (0.02 / period).ceil().max(4.0);
    let duration = ramp + settle + periods_demodulated * period;
    let load = Load {
        kind: LoadKind::Harmonic {
            amplitude: 1.0e4,
            frequency: frequency_hz,
            at: 0.0,
            ramp,
        },
        rail: LoadRail::Both,
    };
    let run = simulate(
        track,
        &spec(settings, duration, vec![load], distances.to_vec(), 1),
    )?;
    let omega = 2.0 * std::f64::consts::PI * frequency_hz;
    let window_start = duration - periods_demodulated * period;
    let demodulate = |v: &[f64]| -> C64 {
        run.time
            .iter()
            .zip(v)
            .filter(|(t, _)| **t > window_start + 0.5 * settings.time_step)
            .map(|(t, x)| C64::from_polar(*x, -omega * t))
            .sum()
    };
    let force = demodulate(&run.total_force_history());
    let periodic = track.periodic_rail();
    let receptance = Receptance::new(&periodic);
    let mut rows = Vec::new();
    for (j, &x) in distances.iter().enumerate() {
        let fe = demodulate(&run.rail_history(j)) / force;
        let floquet = receptance.transfer(frequency_hz, 0.0, x)?;
        let r = fe / floquet;
        let rel = r.norm() - 1.0;
        let deg = r.arg().to_degrees();
        rows.push(CheckRow {
            name: format!("harmonic {frequency_hz} Hz, rail {x} m from the load, {label}"),
            expected: format!("|H| {:.4e} m/N, {:.2} deg", floquet.norm(), floquet.arg().to_degrees()),
            computed: format!("|H| {:.4e} m/N, {:.2} deg", fe.norm(), fe.arg().to_degrees()),
            deviation: format!("{:+.3} %, {:+.2} deg", 100.0 * rel, deg),
            tolerance: format!("{} %, {} deg", 100.0 * Tolerances::HARMONIC_RELATIVE, Tolerances::HARMONIC_DEG),
            passed: rel.abs() <= Tolerances::HARMONIC_RELATIVE && deg.abs() <= Tolerances::HARMONIC_DEG,
            note: format!(
                "steady state by demodulation over the last {periods_demodulated} periods after a {ramp:.3} s ramp and {settle} s settling"
            ),
        });
    }
    Ok(rows)
}

/// A load moving at 1 m/s over a probe at x = 0: the deflection history vs the static
/// influence line `F H_static(x_load(t) -> 0)` from the Floquet static transfer receptance.
pub fn moving_rows(track: &Track, label: &str, settings: &RunSettings) -> Result<Vec<CheckRow>> {
    let (start, travel, speed, force) = (-1.5, 3.0, 1.0, 1.0e5);
    let step = 1e-3;
    let settings = RunSettings {
        time_step: step,
        ..*settings
    };
    let load = Load {
        kind: LoadKind::Moving {
            force,
            speed,
            start,
            frequency: None,
        },
        rail: LoadRail::Both,
    };
    let run = simulate(
        track,
        &spec(&settings, travel / speed, vec![load], vec![0.0], 10),
    )?;
    let periodic = track.periodic_rail();
    let receptance = Receptance::new(&periodic);
    let positions = run.load_position_history(0);
    let influence: Vec<f64> = positions
        .par_iter()
        .map(|&x| receptance.transfer(0.0, x, 0.0).map(|h| force * h.re))
        .collect::<Result<_>>()?;
    let peak = influence.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (mut worst, mut at) = (0.0f64, 0.0);
    for ((w, s), x) in run.rail_history(0).iter().zip(&influence).zip(&positions) {
        if (w - s).abs() > worst {
            worst = (w - s).abs();
            at = *x;
        }
    }
    let rel = worst / peak;
    Ok(vec![CheckRow {
        name: format!("load moving at 1 m/s, deflection history at x = 0, {label}"),
        expected: format!("static influence line, peak {peak:.4e} m"),
        computed: format!("worst with the load at x = {at:.3} m"),
        deviation: format!("{:.3} % of peak", 100.0 * rel),
        tolerance: format!("{} % of peak", 100.0 * Tolerances::MOVING_RELATIVE),
        passed: rel <= Tolerances::MOVING_RELATIVE,
        note: format!(
            "{force} N from x = {start} m over {travel} m, time step {step} s, start from static"
        ),
    }])
}

/// Which cross-checks to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CheckSet {
    /// Everything in issue 4 (both beams, both load positions, three harmonic frequencies).
    Full,
    /// A reduced set that fits in CI: Timoshenko rail only, impulse above a sleeper, one
    /// harmonic frequency at two distances, static and moving load.
    Quick,
}

/// The outcome of the cross-checks: rows for the table, comparisons for the overlay plots.
#[derive(Debug, Clone, PartialEq)]
pub struct CrossOutcome {
    /// Check rows.
    pub rows: Vec<CheckRow>,
    /// Impulse receptance comparisons (for plots).
    pub comparisons: Vec<ReceptanceComparison>,
}

enum Job {
    Static(Track, &'static str),
    Impulse(Track, &'static str, f64, &'static str),
    Harmonic(Track, &'static str, f64, Vec<f64>),
    Moving(Track, &'static str),
}

/// Runs the cross-checks of `set` on the paper's Table 1 track (Euler-Bernoulli and
/// Timoshenko rail), in parallel on rayon's pool.
pub fn cross_checks(set: CheckSet, settings: &RunSettings) -> Result<CrossOutcome> {
    let euler = Track::paper_table1();
    let timoshenko = Track::paper_table1_timoshenko();
    let spacing = euler.sleeper_spacing();
    let mut jobs = Vec::new();
    let beams: Vec<(Track, &'static str)> = match set {
        CheckSet::Full => vec![(euler, "Euler-Bernoulli"), (timoshenko, "Timoshenko")],
        CheckSet::Quick => vec![(timoshenko, "Timoshenko")],
    };
    for (track, name) in &beams {
        jobs.push(Job::Static(track.clone(), name));
        jobs.push(Job::Impulse(track.clone(), name, 0.0, "above a sleeper"));
        if set == CheckSet::Full {
            jobs.push(Job::Impulse(track.clone(), name, 0.5 * spacing, "mid-span"));
            for f in [100.0, 500.0, 1000.0] {
                jobs.push(Job::Harmonic(
                    track.clone(),
                    name,
                    f,
                    vec![0.0, 0.3, 1.2, 3.0],
                ));
            }
        } else {
            jobs.push(Job::Harmonic(track.clone(), name, 500.0, vec![0.0, 1.2]));
        }
        jobs.push(Job::Moving(track.clone(), name));
    }
    let results: Vec<(Vec<CheckRow>, Vec<ReceptanceComparison>)> = jobs
        .par_iter()
        .map(|job| -> Result<_> {
            Ok(match job {
                Job::Static(t, name) => (static_rows(t, name, settings)?, Vec::new()),
                Job::Impulse(t, name, x, where_) => {
                    let label = format!("{name}, load {where_}");
                    let c = impulse_comparison(t, &label, *x, settings)?;
                    let rows = c.iter().flat_map(impulse_rows).collect();
                    (rows, c.to_vec())
                }
                Job::Harmonic(t, name, f, d) => {
                    (harmonic_rows(t, name, *f, d, settings)?, Vec::new())
                }
                Job::Moving(t, name) => (moving_rows(t, name, settings)?, Vec::new()),
            })
        })
        .collect::<Result<_>>()?;
    let mut outcome = CrossOutcome {
        rows: Vec::new(),
        comparisons: Vec::new(),
    };
    for (rows, comparisons) in results {
        outcome.rows.extend(rows);
        outcome.comparisons.extend(comparisons);
    }
    Ok(outcome)
}

/// One line of the convergence study: the worst impulse-receptance deviation of the rail
/// above a sleeper (Timoshenko rail) for a mesh and a time step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConvergencePoint {
    /// Elements per span.
    pub elements_per_span: usize,
    /// Time step [s].
    pub time_step: f64,
    /// Worst magnitude deviation [dB] and its frequency [Hz], 30-2500 Hz.
    pub worst_db: (f64, f64),
    /// Worst phase deviation [deg] and its frequency [Hz].
    pub worst_deg: (f64, f64),
    /// Worst magnitude deviation [dB] below 1 kHz.
    pub worst_db_below_1khz: f64,
}

/// Impulse-receptance deviation for 5, 10 and 20 elements per span and two time steps.
pub fn convergence_study(settings: &RunSettings) -> Result<Vec<ConvergencePoint>> {
    let track = Track::paper_table1_timoshenko();
    let cases: Vec<(usize, f64)> = [5usize, 10, 20]
        .iter()
        .flat_map(|&e| [settings.time_step, 0.5 * settings.time_step].map(|dt| (e, dt)))
        .collect();
    cases
        .par_iter()
        .map(|&(elements_per_span, time_step)| {
            let s = RunSettings {
                elements_per_span,
                time_step,
                ..*settings
            };
            let [rail, _] = impulse_comparison(&track, "convergence", 0.0, &s)?;
            let below = rail
                .frequency_hz
                .iter()
                .zip(rail.time_domain.iter().zip(&rail.floquet))
                .filter(|(f, _)| **f <= 1000.0)
                .map(|(_, (g, w))| db_deg(*g, *w).0.abs())
                .fold(0.0, f64::max);
            Ok(ConvergencePoint {
                elements_per_span,
                time_step,
                worst_db: rail.worst_db,
                worst_deg: rail.worst_deg,
                worst_db_below_1khz: below,
            })
        })
        .collect()
}
