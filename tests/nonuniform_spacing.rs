//! Uneven sleeper spacing in runs (issue 11: `[sleeper] spacing` as a list of span lengths):
//! the static deflection equals an independent solution of the rail on its supports, the
//! chain solver equals faer's Cholesky, the FFT receptance of an impulse run equals
//! `fe-receptance` of the same uneven mesh, and every bad input is a clear error (exit 2, the
//! key named, nothing written).

mod common;

use std::path::Path;

use common::cli;
use nalgebra::{DMatrix, DVector};
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::static_state::static_state;
use trackdyn::timedomain::Simulation;

/// Span lengths [m] between 0.52 and 0.68 m, irregular (no period).
fn spans(count: usize) -> Vec<f64> {
    (0..count)
        .map(|i| 0.6 + 0.08 * (0.7 * i as f64).sin())
        .collect()
}

/// Sleeper positions of `spans`, the middle sleeper at x = 0 (summed outwards, as the mesh).
fn positions(spans: &[f64]) -> Vec<f64> {
    let n = spans.len() + 1;
    let middle = (n - 1) / 2;
    let mut x = vec![0.0; n];
    for s in (0..middle).rev() {
        x[s] = x[s + 1] - spans[s];
    }
    for s in middle + 1..n {
        x[s] = x[s - 1] + spans[s - 1];
    }
    x
}

/// The Euler-Bernoulli Table 1 track with `[sleeper] spacing = spans`, then `run`.
fn text(spans: &[f64], run: &str) -> String {
    let tables = common::euler_track_tables();
    assert!(tables.contains("spacing = 0.6 "));
    let list = format!("{spans:?}");
    format!(
        "{}\n{run}",
        tables.replacen("spacing = 0.6 ", &format!("spacing = {list} "), 1)
    )
}

fn parse(text: &str) -> trackdyn::Result<Scenario> {
    Scenario::from_str(text, Path::new("test.toml"))
}

/// The independent solution: the slope-deflection (stiffness) method of an Euler-Bernoulli
/// beam with its DOFs at the sleepers only (member stiffness `EI/l^3 [12, 6l; 6l, 4l^2 ...]`
/// of each span's own length, exact for a uniform beam loaded at its ends), free ends, each
/// support a spring of pad and ballast in series (statically the sleeper carries nothing);
/// point loads `(sleeper, N)`; dense LU. Returns the rail deflection at each sleeper [m].
fn slope_deflection(spans: &[f64], loads: &[(usize, f64)]) -> Vec<f64> {
    let ei = 2.1e11 * 3.052e-5;
    let (kp, kb) = (2.6e8, 1.525e8 * 2.36 / 2.0);
    let spring = kp * kb / (kp + kb);
    let sleepers = spans.len() + 1;
    let n = 2 * sleepers;
    let mut k = DMatrix::<f64>::zeros(n, n);
    for (e, &l) in spans.iter().enumerate() {
        let c = ei / l.powi(3);
        let member = [
            [12.0 * c, 6.0 * l * c, -12.0 * c, 6.0 * l * c],
            [6.0 * l * c, 4.0 * l * l * c, -6.0 * l * c, 2.0 * l * l * c],
            [-12.0 * c, -6.0 * l * c, 12.0 * c, -6.0 * l * c],
            [6.0 * l * c, 2.0 * l * l * c, -6.0 * l * c, 4.0 * l * l * c],
        ];
        let dofs = [2 * e, 2 * e + 1, 2 * e + 2, 2 * e + 3];
        for i in 0..4 {
            for j in 0..4 {
                k[(dofs[i], dofs[j])] += member[i][j];
            }
        }
    }
    for s in 0..sleepers {
        k[(2 * s, 2 * s)] += spring;
    }
    let mut f = DVector::<f64>::zeros(n);
    for &(s, p) in loads {
        f[2 * s] += p;
    }
    let u = k.lu().solve(&f).unwrap();
    (0..sleepers).map(|s| u[2 * s]).collect()
}

/// Issue 11, uneven spacing: on 41 sleepers with spans from 0.52 to 0.68 m and two loads
/// standing above sleepers (100 kN above the middle one, 60 kN above the 6th to its right),
/// the static rail deflection at every sleeper equals the slope-deflection solution of the
/// rail on those spans (independent, exact for Euler-Bernoulli: the cubic elements are exact
/// for a beam loaded at its nodes) to 1e-9 of the peak; the sleepers sit where the spans put
/// them, and the result differs from the evenly spaced track's by far more than that.
#[test]
fn static_deflection_on_uneven_spacing_equals_the_slope_deflection_solution() {
    let spans = spans(40);
    let x = positions(&spans);
    let load = |force: f64, at: f64| {
        format!("[[load]]\nkind = \"moving\"\nforce = {force:?}\nspeed = 0.0\nstart = {at:?}\n")
    };
    let run = format!(
        "[mesh]\nsleepers = 41\nelements_per_span = 4\nabsorbing_length = 0.0\n[time]\nstep = \
         1.0e-4\nduration = 0.01\nstart_from_static = true\n{}{}",
        load(1.0e5, 0.0),
        load(6.0e4, x[26])
    );
    let scenario = parse(&text(&spans, &run)).unwrap();
    let spec = scenario.run.as_ref().unwrap();
    let s = static_state(&scenario.track, spec).unwrap();
    assert_eq!(s.x_sleeper, x, "sleeper positions from the spans");
    let at_sleepers: Vec<f64> = x
        .iter()
        .map(|xs| {
            let node = s.x_rail.iter().position(|xr| xr == xs).unwrap();
            s.rail_displacement[node]
        })
        .collect();
    let reference = slope_deflection(&spans, &[(20, 1.0e5), (26, 6.0e4)]);
    let peak = reference.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    let worst = at_sleepers
        .iter()
        .zip(&reference)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "uneven spacing vs slope-deflection: {:e} of the peak {peak:e} m",
        worst / peak
    );
    assert!(worst < 1e-9 * peak, "{worst:e} of {peak:e}");
    // the spacing matters: the even track (0.6 m) deflects differently
    let even = slope_deflection(&[0.6; 40], &[(20, 1.0e5), (26, 6.0e4)]);
    let differs = even
        .iter()
        .zip(&reference)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(differs > 1e-3 * peak, "{differs:e}");
    // the load is carried: the ballast forces sum to the loads
    let total: f64 = s.ballast_force.iter().sum();
    assert!((total / 1.6e5 - 1.0).abs() < 1e-9, "{total}");
}

/// The chain solver on an uneven mesh (each span its own element matrices) against faer's
/// sparse Cholesky: 2,000 steps of an impulse on 61 sleepers, every DOF at every step to
/// 1e-10 of the peak (both exact).
#[test]
fn chain_solver_equals_faer_on_an_uneven_mesh_to_1e_10() {
    let run = r#"
[mesh]
sleepers = 61
elements_per_span = 4
absorbing_length = 6.0
[time]
step = 2.0e-5
duration = 0.04
[[load]]
kind = "impulse"
peak = 1.0e4
duration = 4.0e-4
at = 0.1
"#;
    let (mut chain, mut faer) = common::chain_and_faer(&parse(&text(&spans(60), run)).unwrap());
    assert!(chain.model().mesh.is_uneven());
    let (worst, peak) = common::history_difference(&mut chain, &mut faer, 2000);
    println!("uneven mesh: chain vs faer {worst:e}, peak {peak:e}");
    assert!(peak > 1e-7, "{peak}");
    assert!(worst <= 1e-10 * peak, "{worst:e} of {peak:e}");
}

/// On an uneven mesh (101 sleepers, spans 0.52-0.68 m) the FFT receptance of a time-domain
/// impulse run equals `fe-receptance` of the same meshed track at the trapezoidal rule's
/// warped frequency `(2 / dt) tan(w dt / 2)`, 30-2500 Hz, above the middle sleeper and 1.5 m
/// away: the trapezoidal rule's transfer function is exactly the model's receptance at the
/// warped frequency, so only the record's truncation and round-off remain (as on the
/// non-uniform supports of `tests/nonuniform_track.rs`, 1e-10 dB there); asserted to 1e-6 dB
/// and 1e-5 degrees. And the spacing matters: the evenly spaced track's receptance differs
/// by more than 0.1 dB somewhere in the band.
#[test]
fn impulse_fft_on_an_uneven_mesh_equals_fe_receptance() {
    let dt = 2.0e-5;
    let run = common::hammer_101_sleepers(dt);
    let spans = spans(100);
    let scenario = parse(&text(&spans, &run)).unwrap();
    let (simulation, rec) = common::simulate(&scenario);
    let model = simulation.model();
    let probes = [(0usize, 0.0), (1, 1.5)];
    let check = common::fft_against_fe_receptance(model, &rec, dt, &probes);
    check.assert_exact(&probes, "uneven mesh, ");
    let even = parse(&format!("{}\n{run}", common::euler_track_tables())).unwrap();
    let even_spec = even.run.as_ref().unwrap();
    let even_model = Simulation::new(&even.track, even_spec).unwrap();
    let most = common::largest_level_difference(model, even_model.model(), &check.warped_hz, 1.5);
    println!("uneven vs even spacing: up to {most:.2} dB");
    assert!(most > 0.1, "{most} dB");
}

fn assert_rejected(text: &str, args: &[&str], needles: &[&str]) {
    let o = cli::run_out(text, args, "out.file");
    o.assert_refused(&format!("{args:?}: "), needles);
    assert!(o.new_files.is_empty(), "{args:?}: a file was written");
}

/// Every bad spacing list is a clear error with exit code 2 and nothing written: a list of
/// the wrong length (run, static, fe-receptance), a zero or negative span, an empty list, a
/// list in a scenario without a run, and a Floquet command (receptance) on a run
/// scenario with a list (it needs one periodic spacing).
#[test]
fn bad_spacing_lists_are_clear_errors_with_exit_code_2() {
    let run = "[mesh]\nsleepers = 41\nelements_per_span = 4\nabsorbing_length = 6.0\n[time]\n\
               step = 1.0e-4\nduration = 0.01\n[[load]]\nkind = \"moving\"\nforce = 1.0e5\n\
               speed = 0.0\nstart = 0.0\n";
    let fe = cli::SHORT_FE_RECEPTANCE;
    for args in [&["run"][..], &["static"], &fe] {
        assert_rejected(
            &text(&spans(39), run),
            args,
            &["sleeper.spacing", "a list of 39", "mesh.sleepers - 1 = 40"],
        );
    }
    let mut zero = spans(40);
    zero[3] = 0.0;
    assert_rejected(&text(&zero, run), &["run"], &["sleeper.spacing[3]", "0"]);
    let mut negative = spans(40);
    negative[17] = -0.6;
    assert_rejected(
        &text(&negative, run),
        &["static"],
        &["sleeper.spacing[17]", "-0.6"],
    );
    assert_rejected(&text(&[], run), &["run"], &["sleeper.spacing", "[]"]);
    // without a run, a list has no finite track to describe
    assert_rejected(
        &text(&spans(40), ""),
        &["receptance", "--from", "10", "--to", "20", "--step", "10"],
        &["sleeper.spacing", "a list of 40", "[time]"],
    );
    // the Floquet commands need one periodic spacing, also on a run scenario
    assert_rejected(
        &text(&spans(40), run),
        &["receptance", "--from", "10", "--to", "20", "--step", "10"],
        &["sleeper.spacing", "one periodic spacing"],
    );
    // a valid list runs
    let o = cli::run_out(&text(&spans(40), run), &["run", "--quiet"], "out.file");
    assert_eq!(o.code, 0, "{}", o.stderr);
}

/// Uneven spacing on two rails: with the same moving load on both rails (`load.rail =
/// "both"`) the sleepers do not roll and each rail is the one-rail model
/// (`docs/models/two_rails.md`: the one-rail model is the symmetric family), so the two-rail
/// run on the uneven mesh gives the one-rail run's rail displacement on both rails, to
/// round-off (1e-12 of the peak).
#[test]
fn two_rails_on_an_uneven_mesh_under_equal_loads_equal_the_one_rail_model() {
    let run = r#"
[mesh]
sleepers = 61
elements_per_span = 4
absorbing_length = 6.0
[time]
step = 1.0e-4
duration = 0.2
[[load]]
kind = "moving"
force = 8.0e4
speed = 22.2222222
start = -2.0
[output]
probes = [0.0, 0.9]
"#;
    let spans = spans(60);
    let one = parse(&text(&spans, run)).unwrap();
    let two_tables = common::scenario_text("paper_table1_two_rails.toml");
    assert!(two_tables.contains("spacing = 0.6 "));
    let two_text = format!(
        "{}\n{run}",
        two_tables.replacen("spacing = 0.6 ", &format!("spacing = {spans:?} "), 1)
    );
    let two = parse(&two_text).unwrap();
    let one_run = common::run(&one);
    let two_run = common::run(&two);
    assert_eq!(two_run.rails(), 2);
    for probe in 0..2 {
        let a = one_run.rail_history(probe);
        let peak = a.iter().fold(0.0f64, |m, w| m.max(w.abs()));
        assert!(peak > 1e-4, "{peak}");
        for rail in 0..2 {
            let b = two_run.rail_history_on(probe, rail);
            let worst = a
                .iter()
                .zip(&b)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
            println!("probe {probe}, rail {rail}: two rails vs one rail {worst:e} of {peak:e} m");
            assert!(worst < 1e-12 * peak, "{worst:e}");
        }
    }
}
