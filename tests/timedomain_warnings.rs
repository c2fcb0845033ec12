//! What is legal but unwise in a time-domain run runs, with a warning that says what it costs
//! (issue 7, item 2): the warnings are library data (`RunSpec::warnings`), their numbers are
//! those of the trapezoidal rule's period error, and what cannot be represented is still
//! refused (tests/timedomain_bad_input.rs).

mod common;

use trackdyn::newmark::NewmarkParameters;

/// The run tables of a short impulse run on a 41-sleeper track; `{pulse}` is replaced.
const RUN: &str = r#"
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 6.0

[time]
step = 2.0e-5
duration = 0.01

[[load]]
kind = "impulse"
peak = 1.0e4
duration = 4.0e-4
at = 0.0

[output]
probes = [0.0, 0.3]
every = 1
"#;

/// The run's warnings on its time step and record (the speeds of these runs, up to 1000 m/s,
/// are implausible on purpose: their implausible-value warnings are left out).
fn warnings_of(run_tables: &str) -> Vec<String> {
    let scenario = common::parse(run_tables).unwrap_or_else(|e| panic!("{e}"));
    let mut warnings = scenario.run.unwrap().warnings;
    warnings.retain(|w| w.kind() != "implausible_value");
    let warnings = trackdyn::warning::texts(&warnings);
    for w in &warnings {
        println!("warning: {w}");
    }
    warnings
}

/// Period error of the trapezoidal rule at `frequency` [Hz], step `dt` [s], in closed form:
/// one step advances the phase by `2 atan(w dt / 2)` (the inverse of the frequency warp
/// `w = (2 / dt) tan(w_num dt / 2)` of `docs/models/physics.md`), so
/// `T_num / T = (w dt / 2) / atan(w dt / 2)`.
fn trapezoidal_period_error(frequency: f64, dt: f64) -> f64 {
    let half = std::f64::consts::PI * frequency * dt;
    half / half.atan() - 1.0
}

/// Runs Newmark's recurrence on `u'' + w^2 u = 0` (textbook form, Bathe Table 9.3, written out
/// here independently of the library) for many periods and returns the measured relative
/// period error, from the first and last upward zero crossings (linear interpolation).
fn stepped_period_error(frequency: f64, dt: f64, beta: f64, gamma: f64) -> f64 {
    let w2 = (2.0 * std::f64::consts::PI * frequency).powi(2);
    let (mut u, mut v) = (0.0, 1.0);
    let mut a = -w2 * u;
    let mut crossings = Vec::new();
    let steps = (200.0 / (frequency * dt)) as usize;
    for n in 0..steps {
        let predictor = u + dt * v + dt * dt * (0.5 - beta) * a;
        let u_next = predictor / (1.0 + beta * dt * dt * w2);
        let a_next = -w2 * u_next;
        let v_next = v + dt * ((1.0 - gamma) * a + gamma * a_next);
        if u < 0.0 && u_next >= 0.0 {
            crossings.push((n as f64 + u / (u - u_next)) * dt);
        }
        (u, v, a) = (u_next, v_next, a_next);
    }
    let periods = (crossings.len() - 1) as f64;
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / periods;
    measured * frequency - 1.0
}

#[test]
fn newmark_period_error_equals_a_stepped_oscillator_and_the_closed_form() {
    for (beta, gamma) in [(0.25, 0.5), (0.3025, 0.6)] {
        for steps_per_period in [4.0, 6.7, 10.0, 20.0] {
            let (frequency, dt) = (1000.0, 1.0e-3 / steps_per_period);
            let p = NewmarkParameters {
                time_step: dt,
                beta,
                gamma,
            };
            let formula = p.period_error(frequency);
            let stepped = stepped_period_error(frequency, dt, beta, gamma);
            println!("beta {beta} gamma {gamma}, {steps_per_period} steps: {formula} vs {stepped}");
            assert!((formula - stepped).abs() < 1e-4, "{formula} vs {stepped}");
            if beta == 0.25 {
                let closed = trapezoidal_period_error(frequency, dt);
                assert!((formula - closed).abs() < 1e-12, "{formula} vs {closed}");
            }
        }
    }
    // Small steps: (w dt)^2 / 12 (0.8 % at 20 steps per period, as the docs say).
    let p = NewmarkParameters::average_acceleration(2.0e-5);
    let e = p.period_error(2500.0);
    let small = (2.0 * std::f64::consts::PI * 2500.0 * 2.0e-5_f64).powi(2) / 12.0;
    assert!((e - small).abs() < 0.01 * small, "{e} vs {small}");
    // The accurate band is where the error reaches 1 %.
    let band = p.accurate_band(0.01);
    assert!((p.period_error(band) - 0.01).abs() < 1e-9);
    assert!((band - 2767.65).abs() < 0.01, "{band}");
}

#[test]
fn a_point_two_millisecond_hammer_pulse_at_step_2e_5_runs_with_a_warning_whose_numbers_are_right() {
    // Issue 7: a 0.2 ms pulse at step 2e-5 s (10 steps per pulse, 50 kHz sampling).
    let warnings = warnings_of(&RUN.replace("duration = 4.0e-4", "duration = 2.0e-4"));
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let w = &warnings[0];
    // Expected numbers, from the closed form above: the half-sine's highest frequency is the
    // first zero of its spectrum, 1.5 / 0.2 ms = 7500 Hz; there the trapezoidal rule lengthens
    // the period by x / atan(x) - 1 with x = pi 7500 Hz 2e-5 s = 0.4712: 7.0 %; the 1 % band
    // ends where x / atan(x) = 1.01, x = 0.17390, i.e. at 2768 Hz.
    let error = trapezoidal_period_error(7500.0, 2.0e-5);
    assert!((error - 0.0701).abs() < 5e-4, "{error}");
    let (mut low, mut high) = (0.0, 25000.0);
    for _ in 0..100 {
        let mid = 0.5 * (low + high);
        if trapezoidal_period_error(mid, 2.0e-5) < 0.01 {
            low = mid;
        } else {
            high = mid;
        }
    }
    assert_eq!(format!("{low:.0}"), "2768");
    for part in [
        "time.step = 0.00002 s",
        "load[0] only 10.0 steps per pulse duration (0.0002 s; 20 advised)",
        "the trapezoidal rule",
        &format!("lengthens the period by {:.1} % at 7500 Hz", 100.0 * error),
        "the first zero of a half-sine pulse's spectrum, 1.5 / duration",
        "below 1.0 % only up to 2768 Hz",
    ] {
        assert!(w.contains(part), "`{part}` not in: {w}");
    }
}

#[test]
fn the_same_rule_for_harmonic_and_moving_loads_and_the_record() {
    // A 5 kHz harmonic at 2e-5 s: 10 steps per period (x = pi / 10: 3.2 %).
    let harmonic = "kind = \"harmonic\"\namplitude = 1.0e4\nfrequency = 5000.0\nat = 0.0";
    let impulse = "kind = \"impulse\"\npeak = 1.0e4\nduration = 4.0e-4\nat = 0.0";
    let w = warnings_of(&RUN.replace(impulse, harmonic));
    assert_eq!(w.len(), 1, "{w:?}");
    let expected = format!(
        "{:.1} % at 5000 Hz",
        100.0 * trapezoidal_period_error(5000.0, 2.0e-5)
    );
    assert_eq!(expected, "3.2 % at 5000 Hz");
    assert!(w[0].contains("10.0 steps per harmonic period"), "{}", w[0]);
    assert!(w[0].contains(&expected), "{}", w[0]);

    // A load crossing 1.33 elements (0.015 m) per step at 1000 m/s, but passing a sleeper in
    // 30 steps: runs, with a warning on the element crossing only.
    let fine = RUN.replace("elements_per_span = 4", "elements_per_span = 40");
    let moving = "kind = \"moving\"\nforce = 1.0e4\nspeed = 1000.0\nstart = -2.0";
    let w = warnings_of(
        &fine
            .replace(impulse, moving)
            .replace("duration = 0.01", "duration = 0.002"),
    );
    assert_eq!(w.len(), 1, "{w:?}");
    for part in [
        "crosses 1.33 rail elements (0.015 m) per step",
        "element-passing frequency speed / element length = 66667 Hz",
        "sampling frequency 1 / step = 50000 Hz",
        "at most 0.000015 s",
    ] {
        assert!(w[0].contains(part), "`{part}` not in: {}", w[0]);
    }
    // The same load at 300 m/s passes a sleeper in 100 steps and an element in 2.5: silent.
    let w = warnings_of(
        &fine
            .replace(impulse, &moving.replace("1000.0", "300.0"))
            .replace("duration = 0.01", "duration = 0.002"),
    );
    assert!(w.is_empty(), "{w:?}");
    // At 600 m/s and 4 elements per span: 50 steps per sleeper passing, 0.2 elements per step;
    // at step 1e-4 s, 10 steps per passing: a warning with the error at 1000 Hz (3.2 %).
    let w = warnings_of(
        &RUN.replace(impulse, &moving.replace("1000.0", "600.0"))
            .replace("step = 2.0e-5", "step = 1.0e-4")
            .replace("duration = 0.01", "duration = 0.005"),
    );
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("10.0 steps per sleeper passing (0.001 s")
            && w[0].contains("3.2 % at 1000 Hz"),
        "{}",
        w[0]
    );

    // A record every 50 steps (1 ms, Nyquist 500 Hz) of a pulse reaching 3750 Hz.
    let w = warnings_of(&RUN.replace("every = 1", "every = 50"));
    assert_eq!(w.len(), 1, "{w:?}");
    for part in [
        "output.every = 50",
        "Nyquist frequency 1 / (2 every step) = 500.0 Hz",
        "3750 Hz",
        "every = 6 or less",
    ] {
        assert!(w[0].contains(part), "`{part}` not in: {}", w[0]);
    }
}

#[test]
fn the_shipped_run_scenarios_have_no_warnings() {
    for name in [
        "impulse_above_sleeper.toml",
        "impulse_midspan.toml",
        "harmonic_fig2.toml",
        "moving_load_80kmh.toml",
        "moving_load_300kmh.toml",
    ] {
        let scenario = common::scenario_file(name);
        let warnings = &scenario.run.as_ref().unwrap().warnings;
        assert!(warnings.is_empty(), "{name}: {warnings:?}");
    }
}
