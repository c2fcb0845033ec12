//! Time-domain moving-load runs against the exact steady state of the infinite periodic track
//! (issue 9, `docs/models/moving_loads.md`): the finite-element simulator (finite track,
//! absorbing ends, Newmark) and [`crate::floquet::moving`] (Floquet-Bloch superposition) are
//! independent, so their agreement over the steady part of the record checks both. Every check
//! yields [`CheckRow`]s; the tolerances are fixed in [`Tolerances`] with their reasons.

use num_complex::Complex64 as C64;
use rayon::prelude::*;

use super::cross::{simulate, spec, RunSettings};
use super::CheckRow;
use crate::error::Result;
use crate::fe::loads::{Load, LoadKind, LoadRail};
use crate::floquet::moving::{MovingLoad, MovingSolver, Quadrature};
use crate::track::Track;

/// Tolerances of the moving-load checks, fixed here; none may be widened to pass.
#[derive(Debug, Clone, Copy)]
pub struct Tolerances;

impl Tolerances {
    /// Time domain (default mesh: 10 elements per span, 2e-5 s, 201 sleepers) against the
    /// steady state, largest |difference| over the steady part of the record as a fraction of
    /// the peak deflection: issue 9 asks 1e-3 for the 80 kN, 80 m/s Timoshenko case; the same
    /// bound holds the other speeds, beams and the harmonic load to the same discretisation.
    pub const TIME_DOMAIN: f64 = 1e-3;
    /// The `v -> 0` limit of the steady state (Richardson in the speed over 1e-3 and 2e-3 m/s)
    /// against the static influence line of the wave method, fraction of the peak: both are
    /// exact, so only the quadrature (K = 32000 rad/m for Timoshenko) and rounding remain.
    pub const QUASI_STATIC: f64 = 1e-8;
}

/// The force of the checks [N] (issue 9: 80 kN).
pub const FORCE: f64 = 8.0e4;

/// Load positions compared, relative to the probe [m]: 4 m either side (the bowl is within
/// 1e-3 of its peak there).
pub const HALF_WINDOW: f64 = 4.0;

/// Probes: above a sleeper and at mid-span [m].
pub const PROBES: [f64; 2] = [0.0, 0.3];

/// One time-domain moving-load run and what it is compared with.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingCase {
    /// Label (beam, speed, load).
    pub label: String,
    /// The track.
    pub track: Track,
    /// Speed [m/s].
    pub speed: f64,
    /// Load frequency [Hz] (0: constant).
    pub frequency_hz: f64,
    /// Discretisation of the time-domain run.
    pub settings: RunSettings,
    /// Distance the load travels before the compared window [m] (default
    /// [`settle_distance`]).
    pub settle: Option<f64>,
}

/// The steady part of one probe's record against the steady state.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingComparison {
    /// Case label.
    pub label: String,
    /// Probe [m].
    pub probe: f64,
    /// Load positions [m].
    pub load_position: Vec<f64>,
    /// Time-domain rail displacement [m].
    pub time_domain: Vec<f64>,
    /// Steady-state rail displacement [m].
    pub steady: Vec<f64>,
    /// Largest |steady| [m].
    pub peak: f64,
    /// Largest |time domain - steady| / peak [-] and the load position there [m].
    pub worst: (f64, f64),
    /// Where the load started [m] (the record before `start + settle` is the transient).
    pub start: f64,
}

/// Distance [m] the load travels before the compared window (the start transient decays):
/// 8 m, or 75 ms of travel at high speed (at 80 m/s the transient is still 1e-4 of the
/// peak 10 m after the start: the cause study shows it).
pub fn settle_distance(speed: f64) -> f64 {
    (0.075 * speed).max(8.0)
}

/// Runs `case` in the time domain (probes at [`PROBES`]) and compares the record over load
/// positions within [`HALF_WINDOW`] of each probe with `trackdyn moving`'s steady state.
pub fn compare(case: &MovingCase) -> Result<Vec<MovingComparison>> {
    let v = case.speed;
    let mut start = -HALF_WINDOW - case.settle.unwrap_or_else(|| settle_distance(v));
    if case.frequency_hz > 0.0 {
        // Start a whole number of load periods before x = 0: the time domain's
        // cos(2 pi f t_run) is then the steady state's cos(2 pi f x_L / v).
        let wavelength = v / case.frequency_hz;
        start = (start / wavelength).floor() * wavelength;
    }
    let end = PROBES[1] + HALF_WINDOW;
    let every = ((0.004 / (v * case.settings.time_step)).round() as usize).max(1);
    let load = Load {
        kind: LoadKind::Moving {
            force: FORCE,
            speed: v,
            start,
            frequency: (case.frequency_hz > 0.0).then_some(case.frequency_hz),
        },
        rail: LoadRail::Both,
    };
    let run = simulate(
        &case.track,
        &spec(
            &case.settings,
            (end - start) / v,
            vec![load],
            PROBES.to_vec(),
            every,
        ),
    )?;
    let positions = run.load_position_history(0);
    let solver = MovingSolver::new(&case.track)?;
    let steady_load = MovingLoad {
        speed: v,
        force: FORCE,
        frequency_hz: case.frequency_hz,
    };
    let mut out = Vec::new();
    for (p, &probe) in PROBES.iter().enumerate() {
        let rail = run.rail_history(p);
        let rows: Vec<usize> = (0..positions.len())
            .filter(|&i| (positions[i] - probe).abs() <= HALF_WINDOW)
            .collect();
        let (first, last) = (rows[0], rows[rows.len() - 1]);
        let from = positions[first];
        let step = (positions[last] - from) / (last - first) as f64;
        let history = solver.history(
            &steady_load,
            probe,
            from,
            step,
            last - first + 1,
            &Quadrature::history(solver.is_timoshenko()),
        )?;
        let td: Vec<f64> = rail[first..=last].to_vec();
        let peak = history.rail.iter().fold(0.0f64, |m, u| m.max(u.abs()));
        let (mut worst, mut at) = (0.0f64, from);
        for ((w, s), x) in td.iter().zip(&history.rail).zip(&history.load_position) {
            if (w - s).abs() > worst {
                worst = (w - s).abs();
                at = *x;
            }
        }
        out.push(MovingComparison {
            label: case.label.clone(),
            probe,
            load_position: history.load_position,
            time_domain: td,
            steady: history.rail,
            peak,
            worst: (worst / peak, at),
            start,
        });
    }
    Ok(out)
}

/// A check row of a comparison.
pub fn row(c: &MovingComparison, case: &MovingCase) -> CheckRow {
    let where_ = if c.probe == 0.0 {
        "above a sleeper"
    } else {
        "at mid-span"
    };
    CheckRow {
        name: format!(
            "moving load, {}, rail {where_} (x = {} m)",
            c.label, c.probe
        ),
        expected: format!("steady state (trackdyn moving), peak {:.5e} m", c.peak),
        computed: format!("time domain, worst with the load at x = {:.3} m", c.worst.1),
        deviation: format!("{:.2e} of peak", c.worst.0),
        tolerance: format!("{:.0e} of peak", Tolerances::TIME_DOMAIN),
        passed: c.worst.0 <= Tolerances::TIME_DOMAIN,
        note: format!(
            "{FORCE} N from x = {:.2} m, compared over |x_L - x| <= {HALF_WINDOW} m; {} sleepers, \
             {} elements per span, step {:.0e} s",
            c.start,
            case.settings.sleepers,
            case.settings.elements_per_span,
            case.settings.time_step
        ),
    }
}

/// The quasi-static limit: the steady state at `v -> 0` (Richardson in the speed over 1e-3
/// and 2e-3 m/s) against the static influence line of the wave method (the reference of the
/// time domain's 1 m/s check), rail above a sleeper, Table 1 with `track`'s beam; and the
/// steady state at 1 m/s against the same line (its O(v) damping lag, for scale).
pub fn quasi_static_rows(track: &Track, label: &str) -> Result<Vec<CheckRow>> {
    let solver = MovingSolver::new(track)?;
    let timoshenko = solver.is_timoshenko();
    let q = Quadrature {
        window_m: 60.0,
        max_wavenumber: if timoshenko { 32000.0 } else { 2000.0 },
    };
    let (from, step, count) = (-1.5, 0.05, 61);
    let amplitudes = |v: f64, q: &Quadrature| -> Result<Vec<C64>> {
        Ok(solver
            .history_amplitudes(&MovingLoad::constant(1.0, v), 0.0, from, step, count, q)?
            .0
            .rail)
    };
    let (a, b) = (amplitudes(1e-3, &q)?, amplitudes(2e-3, &q)?);
    let slow = amplitudes(1.0, &Quadrature::history(timoshenko))?;
    let statics: Vec<f64> = (0..count)
        .map(|i| solver.static_deflection(from + step * i as f64, 0.0))
        .collect::<Result<_>>()?;
    let peak = statics.iter().fold(0.0f64, |m, s| m.max(s.abs()));
    let limit = a
        .iter()
        .zip(&b)
        .zip(&statics)
        .map(|((p, q), s)| (p * 2.0 - q - s).norm())
        .fold(0.0f64, f64::max)
        / peak;
    let lag = slow
        .iter()
        .zip(&statics)
        .map(|(p, s)| (p.re - s).abs())
        .fold(0.0f64, f64::max)
        / peak;
    Ok(vec![
        CheckRow {
            name: format!(
                "moving load, v -> 0 limit of the steady state, {label}, above a sleeper"
            ),
            expected: format!(
                "static influence line (wave method at 0 Hz), peak {:.5e} m/N",
                peak
            ),
            computed: "2 w(1e-3 m/s) - w(2e-3 m/s)".into(),
            deviation: format!("{limit:.2e} of peak"),
            tolerance: format!("{:.0e} of peak", Tolerances::QUASI_STATIC),
            passed: limit <= Tolerances::QUASI_STATIC,
            note: format!(
                "x_L = -1.5 .. 1.5 m; quadrature: window 60 m, K = {} rad/m",
                q.max_wavenumber
            ),
        },
        CheckRow {
            name: format!("moving load at 1 m/s, steady state, {label}, above a sleeper"),
            expected: "static influence line (the time domain's 1 m/s check)".into(),
            computed: "steady state at 1 m/s".into(),
            deviation: format!("{lag:.2e} of peak"),
            tolerance: format!("{} of peak", super::cross::Tolerances::MOVING_RELATIVE),
            passed: lag <= super::cross::Tolerances::MOVING_RELATIVE,
            note: "the O(v) lag of the track's damping: what the time domain's 1 m/s check sees"
                .into(),
        },
    ])
}

/// The cases of a set: `quick`, the 80 m/s Timoshenko case only (issue 9's "done when"); else
/// 30, 80, 200 m/s on both beams, 450 m/s (above the critical speed) on Euler-Bernoulli and a
/// 50 Hz moving harmonic load at 80 m/s (Timoshenko). The Timoshenko rail at 200 m/s runs with
/// 20 elements per span: at the default 10 it deviates by 1.0e-3 to 1.1e-3 of the peak, the
/// element's resolution of the shear kink under the load (the cause study shows it).
pub fn cases(quick: bool) -> Vec<MovingCase> {
    let settings = RunSettings::default();
    let fine = RunSettings {
        elements_per_span: 20,
        ..settings
    };
    let timoshenko = Track::paper_table1_timoshenko();
    let euler = Track::paper_table1();
    let case = |track: &Track, beam: &str, v: f64, f: f64, settings: RunSettings| {
        let load = if f > 0.0 {
            format!("80 kN at {f} Hz")
        } else {
            "80 kN constant".to_string()
        };
        let mesh = if settings.elements_per_span == 10 {
            String::new()
        } else {
            format!(", {} elements per span", settings.elements_per_span)
        };
        MovingCase {
            label: format!("{beam}, {load}, {v} m/s{mesh}"),
            track: track.clone(),
            speed: v,
            frequency_hz: f,
            settings,
            settle: None,
        }
    };
    if quick {
        return vec![case(&timoshenko, "Timoshenko", 80.0, 0.0, settings)];
    }
    vec![
        case(&timoshenko, "Timoshenko", 30.0, 0.0, settings),
        case(&timoshenko, "Timoshenko", 80.0, 0.0, settings),
        case(&timoshenko, "Timoshenko", 200.0, 0.0, fine),
        case(&euler, "Euler-Bernoulli", 30.0, 0.0, settings),
        case(&euler, "Euler-Bernoulli", 80.0, 0.0, settings),
        case(&euler, "Euler-Bernoulli", 200.0, 0.0, settings),
        case(&euler, "Euler-Bernoulli", 450.0, 0.0, settings),
        case(&timoshenko, "Timoshenko", 80.0, 50.0, settings),
    ]
}

/// The cause study of the Timoshenko deviation: the 80 m/s run with the mesh refined, the step
/// halved, and the track twice as long (each changes one thing); and the 200 m/s run on the
/// default mesh.
pub fn cause_cases() -> Vec<(String, MovingCase)> {
    let base = RunSettings::default();
    let track = Track::paper_table1_timoshenko();
    let variant = |what: &str, speed: f64, settings: RunSettings| {
        (
            what.to_string(),
            MovingCase {
                label: format!("Timoshenko, 80 kN constant, {speed} m/s, {what}"),
                track: track.clone(),
                speed,
                frequency_hz: 0.0,
                settings,
                settle: None,
            },
        )
    };
    vec![
        variant(
            "80 m/s, default (10 elements per span, 2e-5 s, 201 sleepers)",
            80.0,
            base,
        ),
        variant(
            "80 m/s, 20 elements per span",
            80.0,
            RunSettings {
                elements_per_span: 20,
                ..base
            },
        ),
        variant(
            "80 m/s, step 1e-5 s",
            80.0,
            RunSettings {
                time_step: 1e-5,
                ..base
            },
        ),
        variant(
            "80 m/s, 401 sleepers",
            80.0,
            RunSettings {
                sleepers: 401,
                ..base
            },
        ),
        variant("200 m/s, default", 200.0, base),
        {
            let (mut what, mut case) =
                variant("80 m/s, load starts 6 m before the window", 80.0, base);
            case.settle = Some(6.0);
            what.push_str(" (transient)");
            (what, case)
        },
        {
            let (what, mut case) =
                variant("80 m/s, load starts 20 m before the window", 80.0, base);
            case.settle = Some(20.0);
            (what, case)
        },
    ]
}

/// The outcome of the moving-load checks.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingOutcome {
    /// Check rows.
    pub rows: Vec<CheckRow>,
    /// Comparisons (for the overlay plots), by case.
    pub comparisons: Vec<Vec<MovingComparison>>,
    /// The cause study (full set): (variant, worst deviation above a sleeper, at mid-span).
    pub causes: Vec<(String, f64, f64)>,
}

/// Runs the moving-load checks (the time-domain runs in parallel on rayon's pool).
pub fn moving_checks(quick: bool) -> Result<MovingOutcome> {
    let cases = cases(quick);
    let causes = if quick { Vec::new() } else { cause_cases() };
    let all: Vec<&MovingCase> = cases.iter().chain(causes.iter().map(|(_, c)| c)).collect();
    let results: Vec<Vec<MovingComparison>> =
        all.par_iter().map(|c| compare(c)).collect::<Result<_>>()?;
    let mut rows = Vec::new();
    for (case, comparisons) in cases.iter().zip(&results) {
        for c in comparisons {
            rows.push(row(c, case));
        }
    }
    rows.extend(quasi_static_rows(
        &Track::paper_table1(),
        "Euler-Bernoulli",
    )?);
    if !quick {
        rows.extend(quasi_static_rows(
            &Track::paper_table1_timoshenko(),
            "Timoshenko",
        )?);
    }
    let cause_rows = causes
        .iter()
        .zip(&results[cases.len()..])
        .map(|((what, _), c)| (what.clone(), c[0].worst.0, c[1].worst.0))
        .collect();
    Ok(MovingOutcome {
        rows,
        comparisons: results[..cases.len()].to_vec(),
        causes: cause_rows,
    })
}
