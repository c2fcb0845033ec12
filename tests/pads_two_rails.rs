//! Issue 8 with issue 10: a viscoelastic pad on a two-rail track in the time domain. The EVA pad
//! of set A (`scenarios/pads/paper_table1_eva_pad.toml`, four Maxwell branches, at 20 °C) under
//! both rails of the Table 1 track (Euler-Bernoulli rails, whole sleepers that bounce and roll);
//! a hammer blow on the left rail (201 sleepers, 10 elements per span, 0.4 s: the one-rail
//! pad check's run, `src/validation/pads_time.rs`, at the Euler-Bernoulli two-rail time step
//! 1e-5 s, `two_rails_fe::EULER_BERNOULLI_HAMMER_STEP`: at 2e-5 s the trapezoidal rule's
//! frequency warp puts the other rail 5.9 degrees off at 1587 Hz, at 1e-5 s 1.45 degrees, as
//! `dt^2`; the loaded rail 2.7 and 0.7 degrees). The run carries each pad's branch
//! forces in the family coordinates (`src/timedomain/two_rail_branches.rs`); the FFT receptance
//! of the loaded and of the other rail must be within the one-rail tolerances
//! (`Tolerances::IMPULSE_DB`, `IMPULSE_DEG`: 0.5 dB and 5 degrees at every FFT line of
//! 30-2500 Hz) of the Floquet two-rail receptance with the same pad law (`k*(w)` of the Prony
//! series in `Delta(w)` of both families). A pad with its branches dropped would miss by several
//! dB (the branches are ~40 % of the pad's stiffness at 1 kHz), so the check can fail.

mod common;

use std::path::Path;

use trackdyn::scenario::Scenario;
use trackdyn::validation::cross::Tolerances;
use trackdyn::validation::two_rails_fe;

const EVA: &str = include_str!("../scenarios/pads/paper_table1_eva_pad.toml");

#[test]
fn maxwell_pad_on_two_rails_hammer_matches_the_floquet_two_rail_receptance() {
    let comparisons = two_rails_fe::eva_pad_hammer_comparison().unwrap();
    for c in &comparisons {
        println!(
            "{}: worst {:+.3} dB (at {:.0} Hz), {:+.2} deg (at {:.0} Hz)",
            c.label, c.worst_db.0, c.worst_db.1, c.worst_deg.0, c.worst_deg.1
        );
        assert!(c.frequency_hz.len() > 900);
        assert!(c.worst_db.0.abs() <= Tolerances::IMPULSE_DB, "{}", c.label);
        assert!(
            c.worst_deg.0.abs() <= Tolerances::IMPULSE_DEG,
            "{}",
            c.label
        );
    }
}

/// A short, well damped meshed track (41 sleepers, 4 elements per span, 6 m absorbing ends)
/// under a 1 ms hammer blow on the left rail above the middle sleeper, recorded for 1 s at
/// `dt` (the one-rail identity's run, `tests/pad_time_domain.rs`).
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
rail = "left"
[output]
probes = [0.0]
"#;

/// The trapezoidal rule maps `s` to `(2 / dt)(z - 1)/(z + 1)`, so the FFT receptance of the
/// run equals the semi-discrete receptance of its own two-rail model with the pad branches
/// (`(K - w^2 M + i w C + sum_pads k_br(w) g g^T) U = F`, `g` the pad's compression
/// `w - (z +- a theta)`, [`FrequencyResponse`] with `TrackModel::pad_couplings`) at the warped
/// frequency `w_d = (2 / dt) tan(w dt / 2)`, exactly: to 1e-9 relative as on one rail, for the
/// loaded and for the other rail, with rolling sleepers and with `roll = false`.
#[test]
fn maxwell_pad_two_rail_run_equals_the_semi_discrete_receptance_at_the_warped_frequency() {
    use trackdyn::fe::FrequencyResponse;
    use trackdyn::signal::{fft_receptance, trapezoidal_warped_frequency, FftOptions};

    for roll in [true, false] {
        let text = format!(
            "[track]\nrails = 2\n{}\n{SHORT_RUN}",
            EVA.replace("length = 2.36 ", &format!("roll = {roll}\nlength = 2.36 "))
        );
        assert!(text.contains(&format!("roll = {roll}")));
        let scenario = Scenario::from_str(&text, Path::new("test.toml")).unwrap();
        let spec = scenario.run.as_ref().unwrap();
        let (simulation, rec) = common::simulate(&scenario);
        let dt = spec.time.step;
        let fft = fft_receptance(
            dt,
            &rec.total_force_history(),
            &[&rec.rail_history_on(0, 0), &rec.rail_history_on(0, 1)],
            &FftOptions::default(),
        )
        .unwrap();
        assert!(fft.usable_band_hz[1] > 1000.0, "{:?}", fft.usable_band_hz);
        let model = simulation.model();
        let mesh = &model.mesh;
        let (dofs, w) = trackdyn::fe::loads::consistent_load(mesh, &model.section, 0.0).unwrap();
        let mut frequency = FrequencyResponse::new(model);
        let mut worst = [0.0f64; 2];
        for (k, &f) in fft.frequency_hz.iter().enumerate().step_by(7) {
            if f == 0.0 {
                continue;
            }
            let u = frequency
                .response(trapezoidal_warped_frequency(f, dt), 0.0)
                .unwrap();
            for (rail, worst) in worst.iter_mut().enumerate() {
                let offset = model.rail_offset(rail);
                let h: trackdyn::C64 = (0..4).map(|j| u[offset + dofs[j]] * w[j]).sum();
                *worst = worst.max((fft.receptance[rail][k] - h).norm() / h.norm());
            }
        }
        println!(
            "roll = {roll}: loaded rail {:e}, other rail {:e}",
            worst[0], worst[1]
        );
        assert!(
            worst[0] < 1e-9 && worst[1] < 1e-9,
            "roll = {roll}: {worst:?}"
        );
    }
}

/// Vehicles on a two-rail track with a Maxwell-branch pad: the contacts' flexibility is formed
/// from the physical stiffness with every physical pad's instantaneous branch stiffness
/// (`FamilyPadBranches::instantaneous_physical`), which is what the family chains factor. A
/// symmetric car (Hertz wheels, 50 µm at 0.5 m on both rails) on the EVA pad of set A under
/// both rails must then equal its half on the one-rail track with the same pad (the symmetric
/// family is the one-rail model, `docs/models/two_rails.md`; the one-rail contacts see the branches
/// through `Interaction::with_stiffness`), to the round-off floor of the vehicles' integration
/// (1e-8, as for a Kelvin-Voigt pad in `tests/vehicle_two_rails.rs`). Without the branches'
/// stiffness in the two-rail contacts' flexibility the wheels would see a pad some 40 % softer
/// at the contact's frequencies, far outside that.
#[test]
fn symmetric_car_on_maxwell_pads_on_two_rails_equals_the_half_car_on_one_rail() {
    let car = common::short_car_run(common::HERTZ, &common::sinusoid(5e-5, ""));
    let run = |rails: usize| {
        let text = format!("[track]\nrails = {rails}\n{EVA}\n{car}");
        let scenario = Scenario::from_str(&text, Path::new("eva_car.toml")).unwrap();
        common::run(&scenario)
    };
    let (one, two) = (run(1), run(2));
    assert_eq!(two.vehicle_layout.as_ref().unwrap().wheel_labels.len(), 8);
    common::assert_symmetric_car_equals_half_car(&one, &two, 1e-8);
}
