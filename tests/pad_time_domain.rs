//! Viscoelastic pads in the time domain (issue 10, item 2): Maxwell branches as internal forces
//! integrated with the trapezoidal rule, other laws as a fitted Prony series.
//!
//! 1. The trapezoidal rule maps `s` to `(2 / dt)(z - 1)/(z + 1)`, so the FFT receptance of a
//!    hammer blow on the meshed track equals the semi-discrete frequency-domain receptance of the
//!    same model (`(K - w^2 M + i w C + pad branches) U = F`) at the warped frequency
//!    `w_d = (2 / dt) tan(w dt / 2)`, exactly: to 1e-9 relative, the size of the tail the record
//!    leaves (`docs/models/physics.md`, `docs/models/pads.md`; the one-mass check of
//!    `src/signal.rs` for a spring-dashpot). Checked with the Maxwell pad of set A, whose slowest
//!    branch (28 ms) has died out in the 1 s record; a fitted series runs through the same code,
//!    but its slowest branch relaxes over about half the run (the fit covers the run's band down to
//!    `1 / duration`), so its record never dies out to 1e-9.
//! 2. Against the Floquet receptance of the infinite track with the same pad law (issue 4's
//!    cross-check tolerances: 0.5 dB / 5 degrees over 30-2500 Hz): the EVA pad (set A) as a
//!    Maxwell pad, and the fractional-Zener EVA pad within its fit error plus that.
//! 3. A temperature shift in the time domain is the pad with scaled relaxation times; the
//!    preload scaling at the reference preload changes nothing.

mod common;

use std::path::Path;
use std::sync::atomic::AtomicBool;

use trackdyn::fe::FrequencyResponse;
use trackdyn::scenario::Scenario;
use trackdyn::signal::{fft_receptance, trapezoidal_warped_frequency, FftOptions};
use trackdyn::timedomain::{MemoryRecorder, Simulation};
use trackdyn::validation::cross::{impulse_comparison, RunSettings, Tolerances};
use trackdyn::C64;

fn parse(text: &str) -> Scenario {
    Scenario::from_str(text, Path::new("test.toml")).unwrap()
}

/// A short, well damped meshed track (41 sleepers, 4 elements per span, 6 m absorbing ends)
/// under a 1 ms hammer blow above the middle sleeper, recorded for 1 s at `dt`.
const SHORT_RUN: &str = r#"
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 6.0
[time]
step = 5.0e-5
duration = 1.0
[[load]]
kind = "impulse"
peak = 1.0e4
duration = 1.0e-3
at = 0.0
[output]
probes = [0.0]
"#;

/// Largest relative difference of the FFT receptance of the run from the semi-discrete
/// receptance of its own model at the warped frequency, over the usable band, and the top of
/// that band [Hz].
fn semi_discrete_deviation(scenario: &Scenario) -> (f64, f64) {
    let (simulation, rec) = common::simulate(scenario);
    let dt = scenario.run.as_ref().unwrap().time.step;
    let fft = fft_receptance(
        dt,
        &rec.total_force_history(),
        &[&rec.rail_history(0)],
        &FftOptions::default(),
    )
    .unwrap();
    let mut frequency = FrequencyResponse::new(simulation.model());
    let mut worst = 0.0f64;
    for (k, &f) in fft.frequency_hz.iter().enumerate().step_by(7) {
        if f == 0.0 {
            continue;
        }
        let h = frequency
            .receptance(trapezoidal_warped_frequency(f, dt), 0.0, 0.0)
            .unwrap();
        worst = worst.max((fft.receptance[0][k] - h).norm() / h.norm());
    }
    (worst, fft.usable_band_hz[1])
}

#[test]
fn maxwell_pad_run_equals_the_semi_discrete_receptance_at_the_warped_frequency() {
    let scenario = parse(&format!(
        "{}\n{SHORT_RUN}",
        common::pad_scenario_text("paper_table1_eva_pad.toml")
    ));
    let (worst, top) = semi_discrete_deviation(&scenario);
    println!("EVA set A: worst {worst:e} up to {top} Hz");
    assert!(top > 1000.0, "usable band to {top} Hz");
    assert!(worst < 1e-9, "{worst:e}");
}

/// Without the branches' history the run would be a different model: the check must be able to
/// fail. A Kelvin-Voigt model of the same long-term stiffness differs by far more than 1e-9.
#[test]
fn the_semi_discrete_check_sees_the_branches() {
    let text = common::pad_scenario_text("paper_table1_eva_pad.toml");
    let scenario = parse(&format!("{text}\n{SHORT_RUN}"));
    let (simulation, _) = common::simulate(&scenario);
    let mut with = FrequencyResponse::new(simulation.model());
    let spring_only = parse(&format!(
        "{}\n{SHORT_RUN}",
        text.replace(
            "model = \"maxwell\"",
            "model = \"kelvin-voigt\"\ndamping = 0.0"
        )
        .split("[[pad.branch]]")
        .next()
        .unwrap()
        .to_string()
            + &text[text.find("[pad.temperature]").unwrap()..]
    ));
    let (plain, _) = common::simulate(&spring_only);
    let mut without = FrequencyResponse::new(plain.model());
    let (a, b) = (
        with.receptance(100.0, 0.0, 0.0).unwrap(),
        without.receptance(100.0, 0.0, 0.0).unwrap(),
    );
    assert!((a - b).norm() / a.norm() > 0.1, "{a} vs {b}");
}

fn floquet_comparison(file: &str) -> ([f64; 2], [f64; 2], trackdyn::timedomain::Simulation) {
    let scenario = parse(&common::pad_scenario_text(file));
    let settings = RunSettings::default();
    let [rail, sleeper] = impulse_comparison(&scenario.track, file, 0.0, &settings).unwrap();
    for c in [&rail, &sleeper] {
        println!(
            "{}: worst {:+.3} dB at {:.0} Hz, {:+.2} deg at {:.0} Hz",
            c.label, c.worst_db.0, c.worst_db.1, c.worst_deg.0, c.worst_deg.1
        );
    }
    // The simulation's pad form (fit error) for the same run settings.
    let spec_text = format!(
        "{}\n[mesh]\nsleepers = {}\nelements_per_span = {}\n[time]\nstep = {}\nduration = 0.4\n\
         [[load]]\nkind = \"impulse\"\npeak = 1.0e4\nduration = 4.0e-4\nat = 0.0\n",
        common::pad_scenario_text(file),
        settings.sleepers,
        settings.elements_per_span,
        settings.time_step
    );
    let s = parse(&spec_text);
    let simulation = Simulation::new(&s.track, s.run.as_ref().unwrap()).unwrap();
    (
        [rail.worst_db.0.abs(), sleeper.worst_db.0.abs()],
        [rail.worst_deg.0.abs(), sleeper.worst_deg.0.abs()],
        simulation,
    )
}

#[test]
fn maxwell_eva_pad_hammer_receptance_matches_floquet_within_half_a_db_and_5_degrees() {
    let (db, deg, simulation) = floquet_comparison("paper_table1_eva_pad.toml");
    assert!(!simulation.model().pad.is_fitted());
    for (d, g) in db.iter().zip(&deg) {
        assert!(*d <= Tolerances::IMPULSE_DB, "{d} dB");
        assert!(*g <= Tolerances::IMPULSE_DEG, "{g} deg");
    }
}

#[test]
fn fractional_zener_pad_hammer_receptance_matches_floquet_within_its_fit_error_plus_that() {
    let (db, deg, simulation) = floquet_comparison("paper_table1_eva_fractional_zener.toml");
    let pad = &simulation.model().pad;
    assert!(pad.is_fitted());
    let fit = pad.fit.error;
    println!("{}", pad.note);
    let db_tolerance = Tolerances::IMPULSE_DB + 20.0 * (1.0 + fit.magnitude).log10();
    let deg_tolerance = Tolerances::IMPULSE_DEG + fit.phase_deg;
    for (d, g) in db.iter().zip(&deg) {
        assert!(*d <= db_tolerance, "{d} dB (tolerance {db_tolerance})");
        assert!(*g <= deg_tolerance, "{g} deg (tolerance {deg_tolerance})");
    }
}

/// `tau_i -> a_T tau_i`: the EVA pad at 40 °C (WLF, a_T = 3.49e-2) runs exactly as the Maxwell
/// pad whose relaxation times are those of set A times a_T.
#[test]
fn a_warm_pad_runs_as_the_pad_with_scaled_relaxation_times() {
    let text = common::pad_scenario_text("paper_table1_eva_pad.toml");
    let short = SHORT_RUN.replace("duration = 1.0\n", "duration = 0.05\n");
    let warm = parse(&format!(
        "{}\n{short}",
        text.replace("value = 20.0 ", "value = 40.0 ")
    ));
    let a = warm.track.pad.shift_factor();
    assert!((a / 3.49e-2 - 1.0).abs() < 5e-3, "{a}");
    let mut scaled_text = text.clone();
    for tau in ["28.30e-3", "2.830e-3", "283.0e-6", "28.30e-6"] {
        let t: f64 = tau.parse().unwrap();
        scaled_text = scaled_text.replace(
            &format!("relaxation_time = {tau}"),
            &format!("relaxation_time = {:e}", a * t),
        );
    }
    let scaled = parse(&format!("{scaled_text}\n{short}"));
    assert_eq!(scaled.track.pad.shift_factor(), 1.0);
    let r_warm = common::run(&warm);
    let r_scaled = common::run(&scaled);
    let (w, s) = (r_warm.rail_history(0), r_scaled.rail_history(0));
    let peak = w.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = w
        .iter()
        .zip(&s)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(worst <= 1e-12 * peak, "{worst:e} of {peak:e}");
    // And the shift matters: the reference pad differs.
    let r_ref = common::run(&parse(&format!("{text}\n{short}")));
    let d = w
        .iter()
        .zip(&r_ref.rail_history(0))
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(d > 1e-2 * peak, "{d:e}");
}

/// The pad force recorded at a probe is the long-term spring plus the branches: in a long
/// static hold it relaxes to `k_inf` times the compression (a Maxwell pad carries no branch
/// force once relaxed).
#[test]
fn the_recorded_pad_force_includes_the_branch_forces() {
    let text = common::pad_scenario_text("paper_table1_eva_pad.toml");
    let short = SHORT_RUN.replace("duration = 1.0\n", "duration = 0.02\n");
    let scenario = parse(&format!("{text}\n{short}"));
    let (simulation, rec) = common::simulate(&scenario);
    let k_inf = simulation.model().pad.series().long_term_stiffness;
    // During the blow (t = 0.5 ms) the pad is stiffer than k_inf.
    let i = 10;
    let compression = rec.rail_displacement[i][0] - rec.sleeper_displacement[i][0];
    let force = rec.pad_force[i][0];
    assert!(
        force > 1.3 * k_inf * compression && compression > 0.0,
        "{force} vs k_inf d = {}",
        k_inf * compression
    );
}

/// A pad whose static curve is given at its reference preload runs exactly as the pad without
/// a static curve (the scaling is 1), and its preload changes the run.
#[test]
fn a_preload_at_the_reference_is_the_identity_in_the_time_domain() {
    let text = common::pad_scenario_text("paper_table1_studded_pad_preload.toml");
    let short = SHORT_RUN.replace("duration = 1.0\n", "duration = 0.02\n");
    let at = |value: f64| {
        let t = regex_value(&text, value);
        common::run(&parse(&format!("{t}\n{short}"))).rail_history(0)
    };
    let no_curve = {
        let start = text.find("[pad.preload]").unwrap();
        let end = text[start + 1..]
            .find("\n[")
            .map_or(text.len(), |e| start + 1 + e);
        let t = format!("{}{}", &text[..start], &text[end..]);
        common::run(&parse(&format!("{t}\n{short}"))).rail_history(0)
    };
    let reference = at(20e3);
    assert_eq!(reference, no_curve);
    let loaded = at(80e3);
    let peak = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let d = reference
        .iter()
        .zip(&loaded)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(d > 0.1 * peak, "{d:e} of {peak:e}");
}

/// The studded scenario with `[pad.preload] value` set to `value` [N].
fn regex_value(text: &str, value: f64) -> String {
    let mut out = String::new();
    let mut in_preload = false;
    for line in text.lines() {
        if line.starts_with('[') {
            in_preload = line.trim() == "[pad.preload]";
        }
        if in_preload && line.trim_start().starts_with("value") {
            out += &format!("value = {value:e}\n");
        } else {
            out += line;
            out.push('\n');
        }
    }
    if !out.contains("value =") {
        out = out.replace(
            "[pad.preload]\n",
            &format!("[pad.preload]\nvalue = {value:e}\n"),
        );
    }
    out
}

/// Complex receptance helper kept for symmetry with the cross-checks.
#[allow(dead_code)]
fn db_deg(got: C64, want: C64) -> (f64, f64) {
    let r = got / want;
    (20.0 * r.norm().log10(), r.arg().to_degrees())
}

/// The branches' instantaneous stiffness enters the chain form of the block solver and the
/// sparse form of the faer reference alike: the two histories agree to 1e-10 of the peak
/// (as the Kelvin-Voigt runs of `tests/timedomain_solvers.rs`).
#[test]
fn block_solver_and_faer_agree_with_maxwell_branches() {
    let text = common::pad_scenario_text("paper_table1_eva_pad.toml");
    let short = SHORT_RUN.replace("duration = 1.0\n", "duration = 0.02\n");
    let scenario = parse(&format!("{text}\n{short}"));
    let spec = scenario.run.as_ref().unwrap();
    let history = |solver| {
        let mut simulation = Simulation::with_solver(&scenario.track, spec, solver).unwrap();
        let mut recorder = MemoryRecorder::default();
        simulation
            .run(&mut recorder, &mut |_, _| {}, &AtomicBool::new(false))
            .unwrap();
        recorder.rail_history(0)
    };
    let chain = history(trackdyn::newmark::SolverKind::BlockChain);
    let faer = history(trackdyn::newmark::SolverKind::FaerCholesky);
    let peak = chain.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = chain
        .iter()
        .zip(&faer)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(worst <= 1e-10 * peak, "{worst:e} of {peak:e}");
}
