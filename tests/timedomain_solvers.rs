//! The structure-aware block solver (sleeper condensation + block-tridiagonal L D L^T, fused
//! M p + C q product) gives the same Newmark history as the general reference, faer's sparse
//! Cholesky with CSC products, to 1e-10 relative (both are exact; only round-off differs).

mod common;

use trackdyn::newmark::SolverKind;
use trackdyn::timedomain::Simulation;

/// Block solver against faer on the Table 1 Timoshenko track with `run_tables`, `steps` steps:
/// the largest difference of any DOF and the peak displacement.
fn history_difference(run_tables: &str, steps: usize) -> (f64, f64) {
    let (mut chain, mut faer) = common::chain_and_faer(&common::parse(run_tables).unwrap());
    common::history_difference(&mut chain, &mut faer, steps)
}

/// Impulse on a 61-sleeper Timoshenko track with absorbing zones (damping matrix not
/// proportional, sleeper damping in the zones): 3,000 steps, every DOF compared at every step.
#[test]
fn block_solver_equals_faer_cholesky_to_1e_10() {
    let run = r#"
[mesh]
sleepers = 61
elements_per_span = 6
absorbing_length = 9.0
[time]
step = 2.0e-5
duration = 0.06
[[load]]
kind = "impulse"
peak = 1.0e4
duration = 4.0e-4
at = 0.1
"#;
    let (worst, peak) = history_difference(run, 3000);
    assert!(peak > 1e-6, "{peak}");
    assert!(
        worst <= 1e-10 * peak,
        "max difference {worst:e} for peak {peak:e}"
    );
}

/// Same with a moving load started from the static solution (the same static solve of K in
/// both: the chain form of the model).
#[test]
fn block_solver_equals_faer_cholesky_for_a_moving_load() {
    let run = r#"
[mesh]
sleepers = 41
elements_per_span = 3
absorbing_length = 6.0
[time]
step = 5.0e-5
duration = 0.1
[[load]]
kind = "moving"
force = 1.0e5
speed = 50.0
start = -2.0
"#;
    let (worst, peak) = history_difference(run, 2000);
    assert!(peak > 1e-5, "{peak}");
    assert!(
        worst <= 1e-10 * peak,
        "max difference {worst:e} for peak {peak:e}"
    );
}

/// Same with the Euler-Bernoulli rail of `scenarios/paper_table1.toml` (no rotary inertia, no
/// shear flexibility: the element is the Hermite cubic).
#[test]
fn block_solver_equals_faer_cholesky_for_an_euler_bernoulli_rail() {
    let text = format!(
        "{}\n{}",
        common::euler_track_tables(),
        r#"
[mesh]
sleepers = 41
elements_per_span = 5
absorbing_length = 6.0
[time]
step = 2.0e-5
duration = 0.04
[[load]]
kind = "impulse"
shape = "gaussian"
peak = 1.0e4
duration = 5.0e-4
at = 0.3
"#
    );
    let scenario =
        trackdyn::scenario::Scenario::from_str(&text, std::path::Path::new("eb.toml")).unwrap();
    assert_eq!(
        scenario.track.rail.beam,
        trackdyn::track::BeamTheory::EulerBernoulli
    );
    let (mut chain, mut faer) = common::chain_and_faer(&scenario);
    let (worst, peak) = common::history_difference(&mut chain, &mut faer, 2000);
    assert!(peak > 1e-7);
    assert!(
        worst <= 1e-10 * peak,
        "max difference {worst:e} for peak {peak:e}"
    );
}

/// The block solver's two kernel sets, the AVX2 + FMA one (with the four-node interior
/// product; chosen at run time where the CPU has it) and the portable scalar one, each give
/// the faer reference's history to 1e-10 on a track long enough for the interior product
/// (101 sleepers, absorbing zones, impulse between sleepers).
#[test]
fn scalar_and_fma_kernels_both_equal_faer_cholesky_to_1e_10() {
    let scenario = common::parse(
        r#"
[mesh]
sleepers = 101
elements_per_span = 10
absorbing_length = 12.0
[time]
step = 2.0e-5
duration = 0.02
[[load]]
kind = "impulse"
peak = 1.0e4
duration = 4.0e-4
at = 0.3
"#,
    )
    .unwrap();
    let spec = scenario.run.as_ref().unwrap();
    let mut fused = Simulation::with_solver(&scenario.track, spec, SolverKind::BlockChain).unwrap();
    let mut scalar =
        Simulation::with_solver(&scenario.track, spec, SolverKind::BlockChain).unwrap();
    fused.set_fma(true);
    scalar.set_fma(false);
    let mut faer =
        Simulation::with_solver(&scenario.track, spec, SolverKind::FaerCholesky).unwrap();
    let (mut worst_fused, mut worst_scalar, mut peak) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..1000 {
        fused.advance().unwrap();
        scalar.advance().unwrap();
        faer.advance().unwrap();
        for ((a, b), r) in fused
            .displacement()
            .iter()
            .zip(scalar.displacement())
            .zip(faer.displacement())
        {
            worst_fused = worst_fused.max((a - r).abs());
            worst_scalar = worst_scalar.max((b - r).abs());
            peak = peak.max(r.abs());
        }
    }
    println!(
        "FMA kernels: {}; max difference to faer {worst_fused:.2e} (FMA), {worst_scalar:.2e} \
         (scalar), peak {peak:.2e}",
        std::arch::is_x86_feature_detected!("fma")
    );
    assert!(peak > 1e-6, "{peak}");
    assert!(worst_fused <= 1e-10 * peak, "FMA: {worst_fused:e}");
    assert!(worst_scalar <= 1e-10 * peak, "scalar: {worst_scalar:e}");
}
