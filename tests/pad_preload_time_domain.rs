//! A time-domain run linearises each pad about its own static force under the loads at t = 0
//! (issue 10, item 4; `src/timedomain/pad_preload.rs`): the static state on the pads' nonlinear
//! static curve, each pad's law scaled by `k_t(F_p) / k_t(F_rest)`, and the run starting in
//! equilibrium at that state.
//!
//! The pad is the studded rubber pad of `scenarios/pads/paper_table1_studded_pad_preload.toml`
//! (Table 1's 2.6e8 N/m, 6.3e4 N s/m at 20 kN; exponential static curve `k0` = 2.667e7 N/m,
//! `F*` = 10 kN: `F(u) = F* (exp(u k0 / F*) - 1)`, `k_t = k0 (1 + F / F*)`, docs/models/pads.md),
//! clamped at rest with 20 kN (`value`).

mod common;

use std::path::Path;
use std::sync::atomic::AtomicBool;

use trackdyn::fe::pad_branches::with_pad_springs;
use trackdyn::fe::{AbsorbingZone, Mesh, TrackModel};
use trackdyn::linalg::SystemMatrix;
use trackdyn::output::hdf5::{read_run, Hdf5Recorder};
use trackdyn::pad::StaticCurve;
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::pad_preload::PadPreload;
use trackdyn::timedomain::{MemoryRecorder, Simulation};

const K0: f64 = 2.667e7;
const FORCE_SCALE: f64 = 1.0e4;
const AT_REST: f64 = 2.0e4;

fn curve() -> StaticCurve {
    StaticCurve::Exponential {
        tangent_stiffness: K0,
        force_scale: FORCE_SCALE,
    }
}

/// The closed-form deflection of the exponential curve, `u(F) = (F* / k0) ln(1 + F / F*)` [m].
fn deflection(force: f64) -> f64 {
    FORCE_SCALE / K0 * (force / FORCE_SCALE).ln_1p()
}

fn studded() -> String {
    common::pad_scenario_text("paper_table1_studded_pad_preload.toml")
}

/// The EVA pad of set A (four Maxwell branches) given the studded pad's static curve.
fn eva_with_curve() -> String {
    format!(
        "{}\n[pad.preload]\nlaw = \"exponential\"\ntangent_stiffness = {K0}\n\
         force_scale = {FORCE_SCALE}\nreference = {AT_REST}\nvalue = {AT_REST}\n",
        common::pad_scenario_text("paper_table1_eva_pad.toml")
    )
}

/// 41 sleepers, 4 elements per span, 6 m absorbing ends, `dt` = 5e-5 s, from the static state.
fn run_tables(duration: f64, loads: &str) -> String {
    format!(
        r#"
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 6.0
[time]
step = 5.0e-5
duration = {duration}
start_from_static = true
{loads}
[output]
probes = [0.0, 6.0]
"#
    )
}

/// A constant 100 kN standing above the middle sleeper (a moving load of speed 0).
const STANDING: &str = r#"
[[load]]
kind = "moving"
force = 1.0e5
speed = 0.0
start = 0.0
"#;

fn parse(text: &str) -> Scenario {
    Scenario::from_str(text, Path::new("preload.toml")).unwrap()
}

fn simulation(text: &str) -> Simulation {
    let scenario = parse(text);
    Simulation::new(&scenario.track, scenario.run.as_ref().unwrap()).unwrap()
}

fn model_of(text: &str) -> TrackModel {
    let scenario = parse(text);
    let mesh = Mesh::new(41, 4, scenario.track.sleeper_spacing()).unwrap();
    TrackModel::new(&scenario.track, mesh, AbsorbingZone::none()).unwrap()
}

/// Closed form: an equal force `P` above every sleeper of a free-free rail moves it down
/// without bending, so every pad carries `F_rest + P` and is compressed by
/// `u(F_rest + P) - u(F_rest)` on the curve, every sleeper sinks by `P / k_b` (the per-rail
/// ballast), and every pad's tangent is `k0 (1 + (F_rest + P) / F*)` (the law of
/// `docs/models/pads.md`). The Newton solve on the assembled model reproduces this to round-off.
#[test]
fn static_state_under_equal_sleeper_loads_is_the_closed_form_of_the_curve() {
    let model = model_of(&studded());
    let p = 6.0e4;
    let mut load = vec![0.0; model.dof_count()];
    for (rail, _) in model.pad_dofs() {
        load[rail] = p;
    }
    let state = PadPreload::solve(&model, &curve(), AT_REST, &load).unwrap();
    let d = deflection(AT_REST + p) - deflection(AT_REST);
    let ballast = model.sleeper_supports[0].ballast_stiffness;
    let tangent = K0 * (1.0 + (AT_REST + p) / FORCE_SCALE);
    println!(
        "{} Newton iterations; pad compression {d:.6e} m (closed form), sleeper {:.6e} m",
        state.iterations,
        p / ballast
    );
    for (s, (rail, sleeper)) in model.pad_dofs().into_iter().enumerate() {
        let u = &state.displacement;
        assert!(
            (u[sleeper] / (p / ballast) - 1.0).abs() < 1e-10,
            "sleeper {s}"
        );
        assert!(
            (state.static_compression[s] / d - 1.0).abs() < 1e-10,
            "pad {s}"
        );
        assert!(((u[rail] - u[sleeper]) / d - 1.0).abs() < 1e-10, "pad {s}");
        assert!((state.static_force[s] / (AT_REST + p) - 1.0).abs() < 1e-10);
        assert!((state.tangent_stiffness[s] / tangent - 1.0).abs() < 1e-10);
        let ratio = (1.0 + (AT_REST + p) / FORCE_SCALE) / (1.0 + AT_REST / FORCE_SCALE);
        assert!((state.factor[s] / ratio - 1.0).abs() < 1e-10);
    }
}

/// Under one 100 kN load above the middle sleeper: the Newton state equals an independent
/// secant (fixed-point) iteration on the same curve, `(K with each pad's secant stiffness) u =
/// f`, to 1e-9 of the deflection; the rail's vertical equilibrium holds (the pads' static
/// forces beyond rest sum to the load); the loaded pad is stiffer than a far pad by the law's
/// ratio `(1 + F / F*) / (1 + F_rest / F*)` and the assembled model holds that factor times
/// Table 1's pad.
#[test]
fn single_load_static_state_equals_a_secant_iteration_and_stiffens_the_loaded_pad() {
    let mut model = model_of(&studded());
    let mut load = vec![0.0; model.dof_count()];
    let (rails, sleepers): (Vec<usize>, Vec<usize>) = model.pad_dofs().into_iter().unzip();
    let middle = 20;
    load[rails[middle]] = 1.0e5;
    let state = PadPreload::solve(&model, &curve(), AT_REST, &load).unwrap();
    // Secant iteration: start from the tangent at rest, then each pad's secant of the curve
    // between rest and its current compression.
    let rest = deflection(AT_REST);
    let spring = model.sleeper_supports[0].pad_stiffness;
    let mut secant = vec![K0 * (1.0 + AT_REST / FORCE_SCALE); rails.len()];
    let mut u = vec![0.0; model.dof_count()];
    for iteration in 0..500 {
        let change: Vec<f64> = secant.iter().map(|k| k - spring).collect();
        let matrix = with_pad_springs(&model.stiffness, &rails, &sleepers, &change);
        let mut next = load.clone();
        matrix.solve_positive_definite(&mut next).unwrap();
        let step = next
            .iter()
            .zip(&u)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        u = next;
        for p in 0..rails.len() {
            let d = u[rails[p]] - u[sleepers[p]];
            secant[p] = if d.abs() > 1e-15 {
                (curve().force(rest + d) - AT_REST) / d
            } else {
                K0 * (1.0 + AT_REST / FORCE_SCALE)
            };
        }
        if step < 1e-16 {
            println!("secant iteration converged in {iteration} steps");
            break;
        }
    }
    let peak = u.iter().map(|x| x.abs()).fold(0.0, f64::max);
    let worst = u
        .iter()
        .zip(&state.displacement)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!(
        "Newton ({} iterations) vs secant: {worst:.2e} m of {peak:.4e} m; loaded pad {:.1} kN, \
         factor {:.4}; far pad {:.1} N, factor {:.6}",
        state.iterations,
        state.static_force[middle] / 1e3,
        state.factor[middle],
        state.static_force[0],
        state.factor[0]
    );
    assert!(worst < 1e-9 * peak, "{worst:e} of {peak:e}");
    let carried: f64 = state.static_force.iter().map(|f| f - AT_REST).sum();
    assert!((carried / 1.0e5 - 1.0).abs() < 1e-9, "{carried}");
    let law = |f: f64| (1.0 + f / FORCE_SCALE) / (1.0 + AT_REST / FORCE_SCALE);
    for p in [0, middle, 40] {
        assert!((state.factor[p] / law(state.static_force[p]) - 1.0).abs() < 1e-12);
        let k = K0 * (1.0 + state.static_force[p] / FORCE_SCALE);
        assert!((state.tangent_stiffness[p] / k - 1.0).abs() < 1e-12);
    }
    assert!(
        state.static_force[middle] > AT_REST + 2.0e4,
        "the wheel's pad carries a share"
    );
    assert!(state.factor[middle] > 1.5 && (state.factor[0] - 1.0).abs() < 1e-3);
    state.apply(&mut model);
    for p in [0, middle] {
        let k = model.sleeper_supports[p].pad_stiffness;
        assert!((k / (state.factor[p] * 2.6e8) - 1.0).abs() < 1e-12, "{k}");
        let c = model.sleeper_supports[p].pad_damping;
        assert!((c / (state.factor[p] * 6.3e4) - 1.0).abs() < 1e-12, "{c}");
    }
}

/// A run from the static state under a standing 100 kN load starts at rest in equilibrium at
/// the nonlinear static state and stays there (no transient from t = 0): over 400 steps the
/// displacement departs from the static state by less than 1e-9 of it, for the Kelvin-Voigt
/// studded pad and for the EVA pad with Maxwell branches (their static offsets in the
/// history); the recorded pad force above the load is its static force beyond rest.
#[test]
fn run_from_the_static_state_on_the_curve_starts_and_stays_at_rest() {
    for (label, track) in [("studded", studded()), ("EVA set A", eva_with_curve())] {
        let mut sim = simulation(&format!("{track}\n{}", run_tables(0.02, STANDING)));
        let state = sim.pad_preload().expect("linearised").clone();
        let start = sim.displacement().to_vec();
        let peak = state
            .displacement
            .iter()
            .map(|x| x.abs())
            .fold(0.0, f64::max);
        let at_start = start
            .iter()
            .zip(&state.displacement)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(at_start < 1e-12 * peak, "{label}: start {at_start:e}");
        let mut recorder = MemoryRecorder::default();
        sim.run(&mut recorder, &mut |_, _| {}, &AtomicBool::new(false))
            .unwrap();
        let drift = sim
            .displacement()
            .iter()
            .zip(&state.displacement)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let pad = recorder.pad_force.iter().map(|r| r[0]);
        let expected = state.static_force[20] - AT_REST;
        let pad_error = pad.map(|f| (f - expected).abs()).fold(0.0, f64::max);
        println!(
            "{label}: static deflection {:.4e} m; drift after {} steps {drift:.2e} m; pad force \
             {:.3} kN (static {:.3} kN), largest departure {pad_error:.2e} N",
            peak,
            sim.step_index(),
            recorder.pad_force.last().unwrap()[0] / 1e3,
            expected / 1e3
        );
        assert!(drift < 1e-9 * peak, "{label}: {drift:e} of {peak:e}");
        assert!(pad_error < 1e-6 * expected, "{label}: {pad_error:e}");
    }
}

/// With a static curve whose tangent is the pad's own spring everywhere (a power law of
/// exponent 1, `F = 2.6e8 u`), every factor is 1 and every offset 0: the linearised run is the
/// uniform run of the pad without a static curve, to round-off (a moving load from the static
/// state). A hammer blow (no force at t = 0) leaves the pads as assembled.
#[test]
fn linear_curve_at_its_reference_is_the_uniform_run() {
    let linear = studded().replace(
        "law = \"exponential\"\ntangent_stiffness = 2.667e7  # k0 [N/m], unloaded\nforce_scale = 1.0e4          # F* [N]",
        "law = \"power\"\ncoefficient = 2.6e8\nexponent = 1.0",
    );
    assert!(
        linear.contains("coefficient = 2.6e8"),
        "the scenario text changed"
    );
    let plain: String = studded().split("[pad.preload]").next().unwrap().to_string()
        + "\n[sleeper]"
        + studded().split("[sleeper]").nth(1).unwrap();
    let moving = r#"
[[load]]
kind = "moving"
force = 1.0e5
speed = 30.0
start = -3.0
"#;
    let mut a = simulation(&format!("{linear}\n{}", run_tables(0.1, moving)));
    let mut b = simulation(&format!("{plain}\n{}", run_tables(0.1, moving)));
    let state = a.pad_preload().expect("linearised");
    assert!(state.factor.iter().all(|&s| s == 1.0));
    let largest_offset = state.offset.iter().map(|o| o.abs()).fold(0.0, f64::max);
    assert!(largest_offset < 1e-9, "{largest_offset:e} N");
    assert!(b.pad_preload().is_none());
    let (mut ra, mut rb) = (MemoryRecorder::default(), MemoryRecorder::default());
    let cancel = AtomicBool::new(false);
    a.run(&mut ra, &mut |_, _| {}, &cancel).unwrap();
    b.run(&mut rb, &mut |_, _| {}, &cancel).unwrap();
    let peak = rb
        .rail_displacement
        .iter()
        .map(|r| r[0].abs())
        .fold(0.0, f64::max);
    let worst = ra
        .rail_displacement
        .iter()
        .zip(&rb.rail_displacement)
        .map(|(x, y)| (x[0] - y[0]).abs())
        .fold(0.0, f64::max);
    println!("linear curve vs no curve: {worst:.2e} m of {peak:.4e} m");
    assert!(worst < 1e-12 * peak, "{worst:e}");
    let hammer = "[[load]]\nkind = \"impulse\"\npeak = 1.0e4\nduration = 1.0e-3\nat = 0.0\n";
    let c = simulation(&format!("{}\n{}", studded(), run_tables(0.01, hammer)));
    assert!(
        c.pad_preload().is_none(),
        "no force at t = 0: the pads as assembled"
    );
}

/// A wheel's static load enters the static state (as `Interaction::start` places it): the run
/// with a 98.1 kN wheel starts at the nonlinear static state, the wheel's pad is stiffened, and
/// the contact force at t = 0 is the static wheel load.
#[test]
fn a_wheel_starts_on_the_nonlinear_static_state() {
    let vehicle = r#"
[[vehicle]]
kind = "wheel"
unsprung_mass = 900.0
static_load = 98.1e3
speed = 20.0
start = 0.0
[contact]
model = "hertz"
hertz_constant = 1.153e11
"#;
    let mut sim = simulation(&format!("{}\n{}", studded(), run_tables(0.01, vehicle)));
    let state = sim.pad_preload().expect("linearised").clone();
    let peak = state
        .displacement
        .iter()
        .map(|x| x.abs())
        .fold(0.0, f64::max);
    let at_start = sim
        .displacement()
        .iter()
        .zip(&state.displacement)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let carried: f64 = state.static_force.iter().map(|f| f - AT_REST).sum();
    println!(
        "wheel: loaded pad {:.2} kN (factor {:.4}), pads carry {:.2} kN; start {at_start:.2e} m",
        state.static_force[20] / 1e3,
        state.factor[20],
        carried / 1e3
    );
    assert!(at_start < 1e-12 * peak, "{at_start:e}");
    assert!((carried / 98.1e3 - 1.0).abs() < 1e-9);
    assert!(state.factor[20] > 1.5);
    let f0 = sim.interaction().unwrap().forces()[0];
    assert!((f0 / 98.1e3 - 1.0).abs() < 1e-12);
    sim.advance().unwrap();
}

/// The result file holds each pad's static force, tangent stiffness [N/m] and factor
/// (`/pads`), as the simulation computed them, and its `pad` note (printed by `trackdyn run`)
/// says the pads were linearised.
#[test]
fn result_file_records_the_pads_tangent_stiffness() {
    let mut sim = simulation(&format!("{}\n{}", studded(), run_tables(0.002, STANDING)));
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("preload.h5");
    let mut recorder = Hdf5Recorder::create(&path, false).unwrap();
    sim.run(&mut recorder, &mut |_, _| {}, &AtomicBool::new(false))
        .unwrap();
    let data = read_run(&path).unwrap();
    let record = data.pad_preload.expect("/pads written");
    let state = sim.pad_preload().unwrap();
    assert_eq!(record.at_rest, AT_REST);
    assert_eq!(record.tangent_stiffness, state.tangent_stiffness);
    assert_eq!(record.static_force, state.static_force);
    assert_eq!(record.factor, state.factor);
    assert_eq!(record.tangent_stiffness.len(), 41);
    assert!(
        data.pad
            .contains("each pad linearised about its static force"),
        "the pad note says so: {}",
        data.pad
    );
    println!("{}", data.pad);
}

/// A clamp force too small for the uplift beside a heavy load opens a pad: `trackdyn run`
/// stops with exit code 2 naming `pad.preload.value`, and writes nothing.
#[test]
fn a_pad_that_would_open_is_a_clear_error() {
    let text = studded().replace(
        "value = 2.0e4                # static force on the pad [N] (--preload overrides)",
        "value = 10.0",
    );
    assert!(text.contains("value = 10.0"));
    let o = common::cli::run_out(
        &format!("{text}\n{}", run_tables(0.01, STANDING)),
        &["run", "--quiet"],
        "result.h5",
    );
    let stderr = &o.stderr;
    println!("{stderr}");
    assert_eq!(o.code, 2, "{stderr}");
    assert!(stderr.contains("pad.preload.value"), "{stderr}");
    assert!(stderr.contains("open"), "{stderr}");
    assert!(!o.out_exists());
}

/// `trackdyn static` (`static_state`) solves the same nonlinear curve: its rail deflection is the
/// run's start, and its pad forces (beyond rest) sum to the load.
#[test]
fn static_command_gives_the_runs_nonlinear_start() {
    let text = format!("{}\n{}", studded(), run_tables(0.01, STANDING));
    let scenario = parse(&text);
    let spec = scenario.run.as_ref().unwrap();
    let state = trackdyn::timedomain::static_state::static_state(&scenario.track, spec).unwrap();
    let sim = simulation(&text);
    let mesh = sim.model().mesh.clone();
    let u = sim.displacement();
    let worst = (0..mesh.node_count())
        .map(|n| (state.rail_displacement[n] - u[mesh.deflection_dof(n)]).abs())
        .fold(0.0, f64::max);
    let peak = state
        .rail_displacement
        .iter()
        .map(|x| x.abs())
        .fold(0.0, f64::max);
    println!("static command vs run start: {worst:.2e} m of {peak:.4e} m");
    assert!(worst < 1e-12 * peak, "{worst:e}");
    let carried: f64 = state.pad_force.iter().sum();
    assert!((carried / 1.0e5 - 1.0).abs() < 1e-9, "{carried}");
    assert!(
        (state.pad_force[20] / (sim.pad_preload().unwrap().static_force[20] - AT_REST) - 1.0).abs()
            < 1e-12
    );
}

/// Where the per-pad linearisation is not solved, the run says so and keeps every pad at
/// `value` (as before this issue): a two-rail track, and a track with a hanging sleeper (whose
/// unilateral contact the static solve on the curve does not resolve).
#[test]
fn two_rails_and_hanging_sleepers_keep_the_uniform_linearisation_with_a_warning() {
    let two = format!("[track]\nrails = 2\n{}", studded());
    let hanging = format!(
        "{}\n[[hanging_sleeper]]\nsleeper = 3\ngap = 1.0e-4\n",
        studded()
    );
    for (label, track, needle) in [
        (
            "two rails",
            two,
            "on two rails every pad is linearised about value",
        ),
        (
            "hanging sleeper",
            hanging,
            "with hanging sleepers every pad is linearised about value",
        ),
    ] {
        let sim = simulation(&format!("{track}\n{}", run_tables(0.01, STANDING)));
        assert!(sim.pad_preload().is_none(), "{label}");
        assert!(
            sim.warnings()
                .iter()
                .any(|w| w.to_string().contains(needle)),
            "{label}: {:?}",
            sim.warnings()
        );
    }
}
