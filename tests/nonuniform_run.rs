//! `trackdyn run` of a track with a hanging sleeper (issue 11): the sleeper's ballast is a
//! unilateral contact solved in every step; the run records its force, compression and
//! contact state (`/vehicle/support_*`), the probes and envelopes of that sleeper read their
//! ballast force from the contact, and the contact closes and opens as a load passes.

mod common;

use common::cli;
use trackdyn::output::envelope_plot::read_envelopes;
use trackdyn::output::hdf5::read_run;
use trackdyn::output::hdf5_vehicle::read_vehicles;

const PAPER: &str = include_str!("../scenarios/paper_table1.toml");

/// Table 1 (Euler-Bernoulli) on 61 sleepers (36 m, 6 m absorbing zones), 4 elements per
/// span; an 80 kN load at 80 km/h from x = -4 m for 0.4 s (to x = +4.9 m) over the middle
/// sleeper, which hangs by `gap`.
fn scenario(gap: f64, load: (f64, f64), extra: &str) -> String {
    format!(
        r#"{PAPER}
[mesh]
sleepers = 61
elements_per_span = 4
absorbing_length = 6.0
[time]
step = 1.0e-4
duration = 0.4
start_from_static = true
[[load]]
kind = "moving"
force = 8.0e4
speed = {speed:?}
start = {start:?}
[[hanging_sleeper]]
sleeper = 0
gap = {gap:e}
[output]
probes = [-0.6, 0.0]
every = 2
{extra}
"#,
        speed = load.0,
        start = load.1,
    )
}

/// Issue 11, "done when": a hanging sleeper's contact closes and opens during a moving-load
/// run (here through `trackdyn run`, read back from the result file). The middle sleeper
/// hangs by 0.3 mm; hanging freely under the load it would move down 0.5 mm (`trackdyn
/// static` of the same track with a 5 mm gap), so the contact must close, and it must open
/// again once the load has gone (the track springs back to its unloaded state, where the
/// gap is open). Expected values: the contact force at its peak is the static contact force
/// with the load above the sleeper (`trackdyn static`, 22.03 kN) up to the dynamic
/// amplification of a load at 22 m/s, far below the track's critical speed (measured
/// +0.23 %, bound 2 %); the probe and envelope of the hanging sleeper carry the contact force
/// itself (bitwise), never a tension.
#[test]
fn hanging_sleeper_contact_closes_and_opens_as_a_load_passes_in_a_run() {
    let dir = tempfile::tempdir().unwrap();
    let gap = 3.0e-4;
    // Static references: the sleeper hanging freely (gap 5 mm, open), and with the 0.3 mm
    // gap (closed), the load standing above the sleeper.
    let free = cli::run_in(
        dir.path(),
        &scenario(5.0e-3, (0.0, 0.0), ""),
        &["static", "--json"],
        None,
    );
    assert_eq!(free.code, 0, "{}", free.stderr);
    let free: serde_json::Value = serde_json::from_str(&free.stdout).unwrap();
    let free_displacement = free["sleeper_displacement_m"][30].as_f64().unwrap();
    assert!(
        free_displacement > 1.5 * gap,
        "hanging freely the sleeper moves {free_displacement:e} m, more than the gap"
    );
    let closed = cli::run_in(
        dir.path(),
        &scenario(gap, (0.0, 0.0), ""),
        &["static", "--json"],
        None,
    );
    assert_eq!(closed.code, 0, "{}", closed.stderr);
    let closed: serde_json::Value = serde_json::from_str(&closed.stdout).unwrap();
    let static_contact = closed["ballast_force_n"][30].as_f64().unwrap();
    assert!(static_contact > 1.0e4, "static contact {static_contact} N");

    let out = dir.path().join("run.h5");
    let plots = dir.path().join("plots");
    let o = cli::run_in(
        dir.path(),
        &scenario(gap, (22.2222222, -4.0), ""),
        &["run", "--quiet", "--plot", plots.to_str().unwrap()],
        Some("run.h5"),
    );
    assert_eq!(o.code, 0, "{}", o.stderr);
    let run = read_run(&out).unwrap();
    let v = read_vehicles(&out).unwrap().expect("a /vehicle group");
    assert_eq!(
        v.supports,
        vec!["hanging_sleeper[0] (sleeper 0)".to_string()]
    );
    assert!(v.wheels.is_empty());
    assert_eq!(v.rows, run.time.len());
    let force = v.support_column(&v.support_force, 0);
    let compression = v.support_column(&v.support_compression, 0);
    let state = v.support_column(&v.support_in_contact, 0);
    // The contact state: open at the start (the load 4 m away), closed while the load is
    // near, open at the end; exactly one closing and one opening.
    assert_eq!(state[0], 0);
    assert_eq!(*state.last().unwrap(), 0);
    let switches: Vec<usize> = (1..state.len())
        .filter(|&i| state[i] != state[i - 1])
        .collect();
    assert_eq!(
        switches.len(),
        2,
        "one closing and one opening: {switches:?}"
    );
    let (close, open) = (switches[0], switches[1]);
    assert_eq!((state[close], state[open]), (1, 0));
    // The state is the sign of the compression, the force zero while open and never a pull.
    for i in 0..v.rows {
        assert_eq!(state[i] == 1, compression[i] > 0.0, "row {i}");
        if state[i] == 0 {
            assert_eq!(force[i], 0.0, "row {i}: an open contact carries nothing");
        }
        assert!(force[i] >= 0.0);
    }
    // At the start (static state, the load 4 m away) the sleeper is up by the gap, less
    // what the distant load lifts or presses it.
    assert!(
        (compression[0] + gap).abs() < 0.1 * gap,
        "{}",
        compression[0]
    );
    // The load is above the sleeper (x = 0) while the contact is closed.
    let x_load = run.load.position.column(0);
    assert!(x_load[close] < 0.0 && x_load[open] > 0.0);
    let peak = force.iter().copied().fold(0.0, f64::max);
    let amplification = peak / static_contact - 1.0;
    assert!(
        amplification.abs() < 0.02,
        "peak contact {peak} N vs static {static_contact} N: {:+.3} %",
        100.0 * amplification
    );
    // Probe 1 watches the hanging sleeper: its ballast force is the contact force.
    assert_eq!(run.probes.sleeper_x[1], 0.0);
    assert_eq!(run.probes.ballast_force.column(1), force);
    // The envelopes of the hanging sleeper: the contact's extremes.
    let e = read_envelopes(&out).unwrap().expect("envelopes");
    assert_eq!(e.envelope("ballast_force_max")[30], peak);
    assert_eq!(e.envelope("ballast_force_min")[30], 0.0);
    assert_eq!(e.support("hanging_sleepers"), &[30.0]);
    for ext in ["png", "svg"] {
        assert!(plots.join(format!("run_supports.{ext}")).exists());
        assert!(plots.join(format!("run_envelopes.{ext}")).exists());
    }
    assert!(o.stdout.contains("run:"), "{}", o.stdout);
}

/// A hanging sleeper on a two-rail track is refused (its contact would carry the bounce
/// while the roll ballast stayed linear): exit 2, the key `track.rails` named, no file.
#[test]
fn hanging_sleeper_on_two_rails_is_refused_naming_track_rails() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.h5");
    let text = scenario(3.0e-4, (22.2222222, -4.0), "")
        .replace("[rail]\n", "[track]\nrails = 2\n\n[rail]\n");
    let o = cli::run_in(dir.path(), &text, &["run", "--quiet"], Some("run.h5"));
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("track.rails"), "{}", o.stderr);
    assert!(o.stderr.contains("[[hanging_sleeper]]"), "{}", o.stderr);
    assert!(!out.exists());
}
