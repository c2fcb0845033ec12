//! Non-uniform tracks (issue 11): supports that vary along the track keep the chain solver
//! exact, the direct frequency-domain solve of the meshed finite track equals the Floquet
//! receptance on a uniform track, and the time domain and the frequency domain agree on a
//! non-uniform one (where Floquet cannot be used), the two solvers checking each other.

mod common;

use std::sync::atomic::AtomicBool;

use trackdyn::fe::{fe_receptance_sweep, TrackModel};
use trackdyn::floquet::Receptance;
use trackdyn::timedomain::Simulation;

fn euler(run_tables: &str) -> trackdyn::scenario::Scenario {
    let text = format!("{}\n{}", common::euler_track_tables(), run_tables);
    trackdyn::scenario::Scenario::from_str(&text, std::path::Path::new("test.toml")).unwrap()
}

/// A soft patch by sleeper indices, a cosine transition onto a stiffer, heavier track with a
/// softer pad, and a lognormal scatter: the twisted block `L D L^T` of the chain (sleeper
/// condensation with a different support at every sleeper) against faer's sparse Cholesky,
/// 2,000 steps of an impulse, every DOF at every step to 1e-10 of the peak (both exact).
#[test]
fn chain_solver_equals_faer_on_a_non_uniform_track_to_1e_10() {
    let scenario = common::parse(
        r#"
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
[[zone]]
sleepers = [-3, 2]
ballast.stiffness = 9.0e7
ballast.damping = 4.0e4
[[zone]]
from = 3.0
to = 18.0
ballast.stiffness = 1.44e9
sleeper.mass = 400.0
pad.stiffness = 1.2e8
ramp = "cosine"
ramp_length = 5.0
[variation]
cov = 0.3
correlation_length = 3.0
seed = 11
"#,
    );
    let (mut chain, mut faer) = common::chain_and_faer(&scenario.unwrap());
    assert_eq!(
        chain.model().support_line.kinds.len(),
        61,
        "every sleeper differs"
    );
    let (worst, peak) = common::history_difference(&mut chain, &mut faer, 2000);
    println!("max difference {worst:e}, peak {peak:e}");
    assert!(peak > 1e-7, "{peak}");
    assert!(
        worst <= 1e-10 * peak,
        "max difference {worst:e} for peak {peak:e}"
    );
}

/// The assembled support of each sleeper is the per-rail half of its whole-sleeper values
/// (the one-rail model of `docs/models/physics.md`): a zone's 9e7 N/m ballast and 400 kg sleeper
/// appear as 4.5e7 N/m and 200 kg; the pad (per rail seat) as given.
#[test]
fn zone_values_are_whole_sleeper_values_halved_per_rail() {
    let scenario = euler(
        r#"
[mesh]
sleepers = 11
elements_per_span = 2
absorbing_length = 0.6
[time]
step = 1.0e-4
duration = 0.01
[[load]]
kind = "impulse"
peak = 1.0
duration = 1.0e-3
at = 0.0
[[zone]]
sleepers = [0, 0]
ballast.stiffness = 9.0e7
sleeper.mass = 400.0
pad.stiffness = 1.0e8
"#,
    );
    let spec = scenario.run.as_ref().unwrap();
    let sim = Simulation::new(&scenario.track, spec).unwrap();
    let s = sim.model().sleeper_supports[5];
    assert_eq!(s.ballast_stiffness, 4.5e7);
    assert_eq!(s.sleeper_mass, 200.0);
    assert_eq!(s.pad_stiffness, 1.0e8);
    assert_eq!(sim.model().sleeper_supports[4], sim.model().support);
}

/// On a uniform track the direct frequency-domain solve of the meshed finite track (201
/// sleepers, 10 Euler-Bernoulli elements per span, 18 m absorbing zones) equals the Floquet
/// receptance of the infinite periodic track (wave method) within 0.2 dB and 2 degrees from 30
/// to 2500 Hz, above a sleeper and at mid-span (issue 11, "done when").
#[test]
fn fe_receptance_of_a_uniform_track_equals_floquet_within_0_2_db() {
    let scenario = euler(
        r#"
[mesh]
sleepers = 201
elements_per_span = 10
absorbing_length = 18.0
[time]
step = 2.0e-5
duration = 0.01
[[load]]
kind = "impulse"
peak = 1.0
duration = 2.0e-4
at = 0.0
"#,
    );
    let spec = scenario.run.as_ref().unwrap();
    let mesh = spec.mesh(&scenario.track).unwrap();
    let model = TrackModel::new(&scenario.track, mesh.clone(), spec.mesh.absorbing).unwrap();
    let floquet = Receptance::new(&scenario.track.periodic_rail());
    let grid: Vec<f64> = (0..=247).map(|k| 30.0 + 10.0 * k as f64).collect();
    for x in [0.0, 0.3] {
        let fe = fe_receptance_sweep(&model, &grid, x, x, mesh.nearest_sleeper(x)).unwrap();
        let mut worst_db = 0.0f64;
        let mut worst_deg = 0.0f64;
        for (k, &f) in grid.iter().enumerate() {
            let h = floquet.point(f, x).unwrap();
            let db = 20.0 * (fe.rail[k].norm() / h.norm()).log10();
            let deg = (fe.rail[k] / h).arg().to_degrees();
            worst_db = worst_db.max(db.abs());
            worst_deg = worst_deg.max(deg.abs());
        }
        println!("x = {x} m: worst {worst_db:.4} dB, {worst_deg:.3} deg");
        assert!(worst_db < 0.2, "x = {x}: {worst_db} dB");
        assert!(worst_deg < 2.0, "x = {x}: {worst_deg} deg");
    }
}

/// On a non-uniform track (a soft patch of 7 sleepers with a quarter of the ballast stiffness
/// beside the load, and scatter of cov 0.2) the FFT receptance of a time-domain impulse run
/// equals `fe-receptance` of the same meshed track evaluated at the trapezoidal rule's warped
/// frequency `(2 / dt) tan(w dt / 2)` (`docs/models/physics.md`), 30-2500 Hz: the trapezoidal
/// rule's transfer function is exactly the model's receptance at the warped frequency, so only the
/// record's truncation and round-off remain (measured 1e-10 dB); asserted to 1e-6 dB and 1e-5
/// degrees. The two solvers of the finite-element model check each other where Floquet cannot.
#[test]
fn impulse_fft_on_a_non_uniform_track_equals_fe_receptance() {
    let dt = 2.0e-5;
    let scenario = euler(&format!(
        r#"{}
[[zone]]
sleepers = [1, 7]
ballast.stiffness = 9.0e7
[variation]
cov = 0.2
correlation_length = 2.0
seed = 5
"#,
        common::hammer_101_sleepers(dt)
    ));
    let spec = scenario.run.as_ref().unwrap();
    let (simulation, rec) = common::simulate(&scenario);
    let model = simulation.model();
    let probes = [(0usize, 0.0), (1, 1.5)];
    let check = common::fft_against_fe_receptance(model, &rec, dt, &probes);
    check.assert_exact(&probes, "");
    // the patch matters: the receptance differs from the uniform track's by more than the
    // tolerance somewhere in the band
    let uniform_model =
        TrackModel::new(&scenario.track, model.mesh.clone(), spec.mesh.absorbing).unwrap();
    let most = common::largest_level_difference(model, &uniform_model, &check.warped_hz, 0.0);
    println!("non-uniform vs uniform: up to {most:.2} dB");
    assert!(most > 1.0, "{most}");
}

/// Envelopes over a run: every sleeper's maximum at least its minimum; under a moving load at
/// 1 m/s (quasi-static) the largest pad force of the middle sleeper is its static pad force
/// with the load above it, to 1 %.
#[test]
fn envelopes_of_a_slow_moving_load_reach_the_static_pad_force() {
    let scenario = euler(
        r#"
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 6.0
[time]
step = 2.0e-4
duration = 1.2
[[load]]
kind = "moving"
force = 1.0e5
speed = 1.0
start = -0.6
[[zone]]
sleepers = [0, 0]
ballast.stiffness = 1.8e8
"#,
    );
    let spec = scenario.run.as_ref().unwrap();
    let rec = common::run(&scenario);
    let e = rec.envelopes.expect("envelopes");
    for s in 0..41 {
        assert!(e.pad_force_max[s] >= e.pad_force_min[s]);
        assert!(e.ballast_force_max[s] >= e.ballast_force_min[s]);
        assert!(e.sleeper_displacement_max[s] >= e.sleeper_displacement_min[s]);
    }
    let mut at_zero = spec.clone();
    at_zero.loads[0] = trackdyn::fe::loads::Load {
        kind: trackdyn::fe::loads::LoadKind::Moving {
            force: 1.0e5,
            speed: 1.0,
            start: 0.0,
            frequency: None,
        },
        rail: trackdyn::fe::loads::LoadRail::Both,
    };
    let state =
        trackdyn::timedomain::static_state::static_state(&scenario.track, &at_zero).unwrap();
    let expected = state.pad_force[20];
    println!(
        "middle sleeper: envelope {} N, static {} N",
        e.pad_force_max[20], expected
    );
    assert!((e.pad_force_max[20] / expected - 1.0).abs() < 0.01);
    assert_eq!(e.properties[20].ballast_stiffness, 1.8e8);
}

/// The result file of a run with a variation holds the drawn factors and every sleeper's
/// stiffness (`/supports`), the same as the support line rebuilt from the scenario (same seed,
/// same values), and the envelopes with their units (`/envelopes`).
#[test]
fn result_file_holds_the_drawn_supports_and_the_envelopes() {
    let scenario = euler(
        r#"
[mesh]
sleepers = 31
elements_per_span = 2
absorbing_length = 3.0
[time]
step = 1.0e-4
duration = 0.02
[[load]]
kind = "impulse"
peak = 1.0e4
duration = 1.0e-3
at = 0.0
[output]
probes = [0.0]
[variation]
cov = 0.3
correlation_length = 3.0
seed = 3
"#,
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.h5");
    let spec = scenario.run.as_ref().unwrap();
    let mut simulation = Simulation::new(&scenario.track, spec).unwrap();
    let mut recorder = trackdyn::output::hdf5::Hdf5Recorder::create(&path, false).unwrap();
    simulation
        .run(&mut recorder, &mut |_, _| {}, &AtomicBool::new(false))
        .unwrap();
    let mesh = spec.mesh(&scenario.track).unwrap();
    let line = spec.support_line(&scenario.track, &mesh).unwrap();
    let drawn = line.drawn.as_ref().unwrap();
    let file = hdf5::File::open(&path).unwrap();
    let read = |name: &str| -> Vec<f64> { file.dataset(name).unwrap().read_raw().unwrap() };
    assert_eq!(
        read("supports/variation/ballast_factor"),
        drawn.ballast_factor
    );
    assert_eq!(read("supports/variation/pad_factor"), drawn.pad_factor);
    let kb = read("supports/ballast_stiffness");
    for (s, k) in kb.iter().enumerate() {
        let expected = scenario.track.ballast.stiffness * drawn.ballast_factor[s];
        assert!((k / expected - 1.0).abs() < 1e-15, "{s}: {k} vs {expected}");
    }
    let seed: u64 = file
        .group("supports/variation")
        .unwrap()
        .attr("seed")
        .unwrap()
        .read_scalar()
        .unwrap();
    assert_eq!(seed, 3);
    for (name, unit) in [
        ("envelopes/pad_force_max", "N"),
        ("envelopes/ballast_force_min", "N"),
        ("envelopes/sleeper_displacement_max", "m"),
        ("supports/pad_stiffness", "N/m"),
    ] {
        let set = file.dataset(name).unwrap();
        assert_eq!(set.shape(), vec![31], "{name}");
        let u: hdf5::types::VarLenUnicode = set.attr("units").unwrap().read_scalar().unwrap();
        assert_eq!(u.as_str(), unit, "{name}");
    }
    let data = trackdyn::output::envelope_plot::read_envelopes(&path)
        .unwrap()
        .unwrap();
    assert_eq!(data.x, mesh.sleeper_positions());
}
