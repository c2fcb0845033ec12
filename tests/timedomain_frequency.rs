//! The frequency-domain solve of the assembled model (`(K - w^2 M + i w C) U = F`, faer sparse
//! LU) agrees with the time-domain runs of the same model:
//! 1. at 0 Hz it is the static solution;
//! 2. the steady state of a Newmark (trapezoidal) run under a harmonic force of frequency `f`
//!    is exactly the frequency-domain response at the warped frequency
//!    `w_d = (2 / dt) tan(w dt / 2)` (the trapezoidal rule maps `s` to `(2/dt)(z - 1)/(z + 1)`;
//!    `docs/models/physics.md`, "Time domain: facts worth knowing"), so the fitted amplitude and
//!    phase must match to the size of the remaining start-up transient.

mod common;

use trackdyn::fe::{FrequencyResponse, TrackModel};
use trackdyn::timedomain::simulation::static_deflection;

#[test]
fn zero_frequency_response_is_the_static_deflection() {
    let scenario = common::scenario_file("impulse_above_sleeper.toml");
    let spec = scenario.run.as_ref().unwrap();
    let mesh = spec.mesh(&scenario.track).unwrap();
    let model = TrackModel::new(&scenario.track, mesh.clone(), spec.mesh.absorbing).unwrap();
    let mut frequency = FrequencyResponse::new(&model);
    for (force_x, response_x) in [(0.0, 0.0), (0.3, 0.3), (0.0, 1.5)] {
        let h = frequency.receptance(0.0, force_x, response_x).unwrap();
        let s = static_deflection(&model, &[(force_x, 1.0)], response_x).unwrap();
        assert!((h.re - s).abs() < 1e-9 * s.abs(), "{h} {s}");
        assert!(h.im.abs() < 1e-12 * s.abs());
    }
}

#[test]
fn harmonic_steady_state_equals_frequency_response_at_the_warped_frequency() {
    let (f, amplitude, dt) = (300.0, 1.0e4, 2.5e-5);
    let scenario = common::parse(&format!(
        r#"
[mesh]
sleepers = 81
elements_per_span = 6
absorbing_length = 12.0
[time]
step = {dt}
duration = 0.1
[[load]]
kind = "harmonic"
amplitude = {amplitude}
frequency = {f}
at = 0.0
ramp = 0.01
[output]
probes = [0.0, 0.3, 2.1]
"#
    ))
    .unwrap();
    let rec = common::run(&scenario);
    let spec = scenario.run.as_ref().unwrap();
    let mesh = spec.mesh(&scenario.track).unwrap();
    let model = TrackModel::new(&scenario.track, mesh.clone(), spec.mesh.absorbing).unwrap();
    let mut frequency = FrequencyResponse::new(&model);
    let omega = 2.0 * std::f64::consts::PI * f;
    let warped_hz = (2.0 / dt) * (omega * dt / 2.0).tan() / (2.0 * std::f64::consts::PI);
    // Least-squares fit x = a sin(w t) + b cos(w t) over the last 30 periods (60 ms to 100 ms).
    for (probe, &x) in [0.0, 0.3, 2.1].iter().enumerate() {
        let (mut ss, mut sc, mut cc, mut xs, mut xc) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for (t, row) in rec.time.iter().zip(&rec.rail_displacement) {
            if *t < 0.06 {
                continue;
            }
            let (s, c) = (omega * t).sin_cos();
            ss += s * s;
            sc += s * c;
            cc += c * c;
            xs += row[probe] * s;
            xc += row[probe] * c;
        }
        let det = ss * cc - sc * sc;
        let a = (xs * cc - xc * sc) / det;
        let b = (xc * ss - xs * sc) / det;
        let h = frequency.receptance(warped_hz, 0.0, x).unwrap() * amplitude;
        let h_plain = frequency.receptance(f, 0.0, x).unwrap() * amplitude;
        let error = ((a - h.re).powi(2) + (b - h.im).powi(2)).sqrt() / h.norm();
        let error_plain = ((a - h_plain.re).powi(2) + (b - h_plain.im).powi(2)).sqrt() / h.norm();
        println!(
            "x = {x}: run {a:.6e} + {b:.6e}i, warped {:.6e} + {:.6e}i: {error:.1e} (unwarped {error_plain:.1e})",
            h.re, h.im
        );
        assert!(error < 1e-7, "x = {x}: {error:e}");
        assert!(
            error_plain > 10.0 * error,
            "the warp must matter at this step"
        );
    }
}
