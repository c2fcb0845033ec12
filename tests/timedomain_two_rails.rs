//! The time-domain model of two rails on sleepers that bounce and roll (issue 8, item 3;
//! `docs/models/two_rails.md`):
//! - the fast family solver (symmetric and antisymmetric one-rail chains) gives the same Newmark
//!   history as faer's Cholesky of the full physical two-rail model, to 1e-10 of the peak
//!   (both exact; only round-off differs), with roll, without roll, Euler-Bernoulli and
//!   Timoshenko;
//! - the same force on both rails (`rail = "both"`) gives the one-rail model to round-off
//!   (1e-11 of the peak over 1,500 steps; the
//!   symmetric motion is the one-rail model; `docs/models/two_rails.md`, "Checks that are
//!   independent");
//! - a blow on the left rail rolls the sleepers (positive roll: left seat down) and the right
//!   rail responds much less; a blow on the right rail is its mirror image;
//! - a load's `rail` on a one-rail track is refused, naming the key.

mod common;

use std::path::Path;

use trackdyn::scenario::Scenario;
use trackdyn::timedomain::Simulation;

/// The Table 1 track (Timoshenko or Euler-Bernoulli) on `rails` rails, with `extra` appended
/// to `[sleeper]` (e.g. `roll = false`), followed by `run`.
fn scenario(timoshenko: bool, rails: usize, sleeper_extra: &str, run: &str) -> Scenario {
    let track = if timoshenko {
        common::track_tables()
    } else {
        common::euler_track_tables()
    };
    let track = track.replace("[sleeper]\n", &format!("[sleeper]\n{sleeper_extra}\n"));
    let text = format!("[track]\nrails = {rails}\n{track}\n{run}");
    Scenario::from_str(&text, Path::new("test.toml")).unwrap()
}

fn impulse(rail: &str, at: f64) -> String {
    format!(
        r#"
[mesh]
sleepers = 41
elements_per_span = 4
absorbing_length = 6.0
[time]
step = 2.0e-5
duration = 0.03
[[load]]
kind = "impulse"
peak = 1.0e4
duration = 4.0e-4
at = {at}
{rail}
[output]
probes = [0.0, 0.3]
"#
    )
}

/// Largest difference of every DOF over `steps` steps between the family solver and faer's
/// Cholesky of the full two-rail model, and the peak displacement.
fn family_vs_faer(scenario: &Scenario, steps: usize) -> (f64, f64) {
    let (mut fast, mut faer) = common::chain_and_faer(scenario);
    assert_eq!(fast.displacement().len(), faer.displacement().len());
    common::history_difference(&mut fast, &mut faer, steps)
}

#[test]
fn family_solver_equals_faer_cholesky_of_the_full_two_rail_model() {
    for (timoshenko, extra) in [
        (true, ""),
        (false, ""),
        (true, "roll = false"),
        (false, "rotational_inertia = 80.0"),
    ] {
        let s = scenario(timoshenko, 2, extra, &impulse("rail = \"left\"", 0.1));
        let (worst, peak) = family_vs_faer(&s, 1500);
        println!("timoshenko {timoshenko}, [{extra}]: {worst:e} of {peak:e}");
        assert!(peak > 1e-6, "{peak}");
        assert!(
            worst <= 1e-10 * peak,
            "timoshenko {timoshenko}, [{extra}]: max difference {worst:e} for peak {peak:e}"
        );
    }
}

#[test]
fn family_solver_equals_faer_for_a_moving_load_from_the_static_deflection() {
    let run = r#"
[mesh]
sleepers = 41
elements_per_span = 3
absorbing_length = 6.0
[time]
step = 5.0e-5
duration = 0.05
[[load]]
kind = "moving"
force = 1.0e5
speed = 50.0
start = -2.0
rail = "right"
"#;
    let (worst, peak) = family_vs_faer(&scenario(true, 2, "", run), 1000);
    assert!(peak > 1e-5, "{peak}");
    assert!(worst <= 1e-10 * peak, "{worst:e} for peak {peak:e}");
}

#[test]
fn the_same_force_on_both_rails_equals_the_one_rail_model() {
    for timoshenko in [true, false] {
        let one = common::run(&scenario(timoshenko, 1, "", &impulse("", 0.1)));
        let two = common::run(&scenario(
            timoshenko,
            2,
            "",
            &impulse("rail = \"both\"", 0.1),
        ));
        let mut peak = 0.0f64;
        let mut worst = 0.0f64;
        let mut worst_roll = 0.0f64;
        for p in 0..2 {
            let reference = one.rail_history(p);
            for rail in 0..2 {
                for (a, b) in two.rail_history_on(p, rail).iter().zip(&reference) {
                    worst = worst.max((a - b).abs());
                    peak = peak.max(b.abs());
                }
            }
            for (a, b) in two.sleeper_history(p).iter().zip(one.sleeper_history(p)) {
                worst = worst.max((a - b).abs());
            }
            for r in two.roll_history(p) {
                worst_roll = worst_roll.max(r.abs());
            }
            // Whole-sleeper ballast force = twice the one-rail (half-sleeper) force.
            let force_peak = one
                .ballast_force
                .iter()
                .fold(0.0f64, |m, r| m.max(r[p].abs()));
            for (a, b) in two.ballast_force.iter().zip(&one.ballast_force) {
                assert!((a[p] - 2.0 * b[p]).abs() <= 1e-10 * force_peak);
            }
        }
        println!("timoshenko {timoshenko}: {worst:e} of {peak:e}, roll {worst_roll:e}");
        assert!(peak > 1e-6);
        // Round-off: the two-rail step scales by 1/sqrt 2 and sqrt 2 (not exact in binary), and
        // 1,500 steps of the recursion accumulate it (measured 1.3e-12 of the peak).
        assert!(worst <= 1e-11 * peak, "{worst:e} of {peak:e}");
        assert!(worst_roll <= 1e-12 * peak, "roll {worst_roll:e}");
    }
}

#[test]
fn a_blow_on_the_left_rail_rolls_the_sleepers_and_mirrors_on_the_right() {
    let left = common::run(&scenario(true, 2, "", &impulse("rail = \"left\"", 0.0)));
    let right = common::run(&scenario(true, 2, "", &impulse("rail = \"right\"", 0.0)));
    let peak = |h: Vec<f64>| h.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let loaded = peak(left.rail_history_on(0, 0));
    let other = peak(left.rail_history_on(0, 1));
    println!("loaded {loaded:e}, other {other:e}");
    assert!(other < 0.2 * loaded, "{other:e} vs {loaded:e}");
    // The left seat moves down first: positive roll at the peak of the bounce.
    let roll = left.roll_history(0);
    let bounce = left.sleeper_history(0);
    let k = (0..bounce.len())
        .max_by(|&a, &b| bounce[a].abs().total_cmp(&bounce[b].abs()))
        .unwrap();
    assert!(roll[k] > 0.0, "roll {} at the bounce peak", roll[k]);
    // Mirror: right rail of the right blow = left rail of the left blow; roll opposite.
    for (a, b) in right
        .rail_history_on(0, 1)
        .iter()
        .zip(left.rail_history_on(0, 0))
    {
        assert!((a - b).abs() <= 1e-12 * loaded);
    }
    for (a, b) in right.roll_history(0).iter().zip(&roll) {
        assert!((a + b).abs() <= 1e-12 * loaded);
    }
}

#[test]
fn a_load_rail_on_a_one_rail_track_is_refused_naming_the_key() {
    let track = common::track_tables();
    let text = format!("{track}\n{}", impulse("rail = \"left\"", 0.0));
    let e = Scenario::from_str(&text, Path::new("test.toml"))
        .and_then(|s| {
            let spec = s.run.as_ref().unwrap().clone();
            Simulation::new(&s.track, &spec).map(|_| ())
        })
        .unwrap_err();
    let message = e.to_string();
    assert!(e.is_input_error(), "{message}");
    assert!(message.contains("load[0].rail"), "{message}");
    assert!(message.contains("track.rails"), "{message}");
}

/// Issue 8, item 3: the HDF5 layout of a two-rail run: rail quantities rows x probes x 2 with
/// a `rails` attribute (left, right), the bounce in `sleeper_displacement`, the roll in
/// `/probes/sleeper_roll` [rad] and `/snapshots/sleeper_roll`, snapshots x nodes x 2; read back
/// by `read_run` with the left rail in the usual tables and the right one beside them.
#[test]
fn two_rail_result_files_have_the_issue_layout() {
    use trackdyn::output::hdf5::read_run;
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("two.h5");
    let mut run = impulse("rail = \"left\"", 0.0);
    run.push_str("snapshots = [0.0, 0.001, 0.002]\n");
    let s = scenario(true, 2, "", &run);
    let spec = s.run.as_ref().unwrap();
    let mut simulation = Simulation::new(&s.track, spec).unwrap();
    let memory = common::run(&s);
    trackdyn::output::run_file::stream_to_file(&file, false, None, |recorder| {
        simulation.run(
            recorder,
            &mut |_, _| {},
            &std::sync::atomic::AtomicBool::new(false),
        )
    })
    .unwrap();
    let h5 = hdf5::File::open(&file).unwrap();
    let rows = memory.time.len();
    let nodes = simulation.model().mesh.node_count();
    let sleepers = simulation.model().mesh.sleepers;
    for name in ["rail_displacement", "rail_velocity", "pad_force"] {
        let set = h5.dataset(&format!("probes/{name}")).unwrap();
        assert_eq!(set.shape(), vec![rows, 2, 2], "{name}");
        let rails: Vec<hdf5::types::VarLenUnicode> = set.attr("rails").unwrap().read_raw().unwrap();
        assert_eq!(
            rails.iter().map(|r| r.as_str()).collect::<Vec<_>>(),
            ["left", "right"]
        );
    }
    for name in ["sleeper_displacement", "sleeper_roll", "ballast_force"] {
        let set = h5.dataset(&format!("probes/{name}")).unwrap();
        assert_eq!(set.shape(), vec![rows, 2], "{name}");
    }
    let units: hdf5::types::VarLenUnicode = h5
        .dataset("probes/sleeper_roll")
        .unwrap()
        .attr("units")
        .unwrap()
        .read_scalar()
        .unwrap();
    assert_eq!(units.as_str(), "rad");
    assert_eq!(
        h5.dataset("snapshots/rail_displacement").unwrap().shape(),
        vec![3, nodes, 2]
    );
    assert_eq!(
        h5.dataset("snapshots/sleeper_roll").unwrap().shape(),
        vec![3, sleepers]
    );
    drop(h5);
    let data = read_run(&file).unwrap();
    assert_eq!(data.probes.rails, 2);
    let right = data.probes.right.as_ref().unwrap();
    for p in 0..2 {
        assert_eq!(
            data.probes.rail_displacement.column(p),
            memory.rail_history_on(p, 0)
        );
        assert_eq!(
            right.rail_displacement.column(p),
            memory.rail_history_on(p, 1)
        );
        assert_eq!(data.probes.sleeper_roll.column(p), memory.roll_history(p));
    }
    let last = memory.snapshot_rail.last().unwrap();
    let right_snapshot = data.snapshots.right_rail_displacement.as_ref().unwrap();
    for node in 0..nodes {
        assert_eq!(
            data.snapshots.rail_displacement.get(2, node),
            last[2 * node]
        );
        assert_eq!(right_snapshot.get(2, node), last[2 * node + 1]);
    }
    assert_eq!(
        data.snapshots.sleeper_roll.row(2),
        &memory.snapshot_roll[2][..]
    );
}

/// Two rails on a non-uniform track (issue 11's zones): each sleeper's pads, mass, roll
/// inertia and ballast from its support; the family solver (per-sleeper supports in both
/// one-rail chains) still equals faer on the full physical model.
#[test]
fn family_solver_equals_faer_on_a_two_rail_track_with_zones() {
    let mut run = impulse("rail = \"left\"", 0.1);
    run.push_str(
        r#"
[[zone]]
from = -1.0
to = 2.0
ballast.stiffness = 9.0e7
sleeper.mass = 400.0
pad.stiffness = 1.2e8
ramp = "cosine"
ramp_length = 0.9
"#,
    );
    let s = scenario(true, 2, "", &run);
    let (worst, peak) = family_vs_faer(&s, 1000);
    println!("zones: {worst:e} of {peak:e}");
    assert!(peak > 1e-6);
    assert!(worst <= 1e-10 * peak, "{worst:e} for peak {peak:e}");
}
