use super::*;

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Kelvin-Voigt: `k (1 + i eta) + i w c`; the storage-only pad keeps `k`.
#[test]
fn kelvin_voigt_stiffness_is_spring_plus_dashpot() {
    let pad = Pad::kelvin_voigt(2.6e8, 6.3e4, 0.1);
    let w = TWO_PI * 100.0;
    let k = pad.stiffness(w);
    assert_eq!(k.re, 2.6e8);
    assert!((k.im - (2.6e7 + w * 6.3e4)).abs() < 1e-6);
    assert_eq!(pad.undamped().stiffness(w), C64::new(2.6e8, 0.0));
    assert_eq!(pad.static_stiffness(), 2.6e8);
}

/// `docs/models/pads.md`, set A: storage stiffness and loss factor 2.066e8 / 0.157 at 10 Hz,
/// 2.600e8 / 0.152 at 100 Hz, 3.257e8 / 0.155 at 1 kHz, 3.598e8 / 0.158 at 3 kHz.
#[test]
fn set_a_storage_stiffness_and_loss_factor_match_the_documented_values() {
    let pad = Pad::eva_set_a();
    pad.validate().unwrap();
    for (f, storage, eta) in [
        (10.0, 2.066e8, 0.157),
        (100.0, 2.600e8, 0.152),
        (1000.0, 3.257e8, 0.155),
        (3000.0, 3.598e8, 0.158),
    ] {
        let k = pad.stiffness(TWO_PI * f);
        assert!((k.re / storage - 1.0).abs() < 5e-4, "{f} Hz: {}", k.re);
        assert!((k.im / k.re - eta).abs() < 1e-3, "{f} Hz: {}", k.im / k.re);
    }
    assert_eq!(pad.static_stiffness(), 1.660e8);
}

/// Standard linear solid (one Maxwell branch), closed forms of `docs/models/pads.md`: the Zener
/// form `(k_inf + (k_inf + k_1) i w tau) / (1 + i w tau)`, and the loss peak
/// `eta_max = k_1 / (2 sqrt(k_inf (k_inf + k_1)))` at `w = sqrt(k_inf / (k_inf + k_1)) / tau`.
#[test]
fn one_branch_maxwell_is_the_standard_linear_solid() {
    let (k_inf, k1, tau) = (1.0e8, 3.0e8, 1.0e-3);
    let pad = Pad::maxwell(k_inf, 0.0, &[(k1, tau)]);
    for f in [0.0, 1.0, 30.0, 159.0, 1000.0, 1e5] {
        let w = TWO_PI * f;
        let x = C64::new(0.0, w * tau);
        let zener = (k_inf + (k_inf + k1) * x) / (1.0 + x);
        assert!((pad.stiffness(w) - zener).norm() < 1e-12 * zener.norm());
    }
    let w_peak = (k_inf / (k_inf + k1)).sqrt() / tau;
    let eta = |w: f64| {
        let k = pad.stiffness(w);
        k.im / k.re
    };
    let eta_max = k1 / (2.0 * (k_inf * (k_inf + k1)).sqrt());
    assert!((eta(w_peak) - eta_max).abs() < 1e-14);
    assert!(eta(w_peak * 1.01) < eta_max && eta(w_peak / 1.01) < eta_max);
}

/// A fractional-Zener pad of order 1 is the standard linear solid with `k0 = k_inf`,
/// `k_hf = k_inf + k_1`.
#[test]
fn fractional_zener_of_order_one_is_the_standard_linear_solid() {
    let (k0, khf, tau) = (1.0e8, 4.0e8, 1.0e-3);
    let fz = Pad::new(PadLaw::FractionalZener {
        static_stiffness: k0,
        high_frequency_stiffness: khf,
        relaxation_time: tau,
        order: 1.0,
    });
    let sls = Pad::maxwell(k0, 0.0, &[(khf - k0, tau)]);
    for f in [0.0, 10.0, 100.0, 1000.0] {
        let w = TWO_PI * f;
        assert!((fz.stiffness(w) - sls.stiffness(w)).norm() < 1e-6);
    }
}

/// A power law `(i w)^n` has `eta = tan(n pi / 2)` (`docs/models/pads.md`): a fractional-Zener pad
/// far inside its transition (`k0 << |k| << k_hf`) has that loss factor.
#[test]
fn fractional_zener_in_its_transition_has_the_power_law_loss_factor() {
    let n = 0.0988;
    let fz = Pad::new(PadLaw::FractionalZener {
        static_stiffness: 1.0,
        high_frequency_stiffness: 1.0e40,
        relaxation_time: 1.0e-80,
        order: n,
    });
    let k = fz.stiffness(TWO_PI * 100.0);
    assert!((k.im / k.re - (n * std::f64::consts::FRAC_PI_2).tan()).abs() < 1e-6);
    assert!(((n * std::f64::consts::FRAC_PI_2).tan() - 0.156).abs() < 5e-4);
}

/// Temperature: a Prony pad at T is the pad with relaxation times `a_T tau_i`.
#[test]
fn temperature_shift_of_a_prony_pad_scales_its_relaxation_times() {
    let mut pad = Pad::eva_set_a();
    pad.temperature = Some(Temperature {
        value: -20.0,
        reference: 20.0,
        shift: ShiftLaw::Wlf {
            c1: 8.86,
            c2: 101.6,
        },
    });
    for t in [-20.0, 0.0, 20.0, 40.0] {
        let warm = pad.with_temperature(t).unwrap();
        let a = warm.shift_factor();
        let PadLaw::Maxwell(p) = &pad.law else {
            unreachable!()
        };
        let scaled = Pad::new(PadLaw::Maxwell(p.with_time_scale(a)));
        for f in [1.0, 100.0, 2000.0] {
            let (x, y) = (warm.stiffness(TWO_PI * f), scaled.stiffness(TWO_PI * f));
            assert!((x - y).norm() < 1e-12 * y.norm(), "{t} °C, {f} Hz");
        }
        let fit = warm
            .prony_form((10.0, 2000.0), FitOptions::default())
            .unwrap();
        assert!(fit.exact && fit.error.magnitude < 1e-13);
    }
}

/// Preload: at the reference preload the scaling is the identity; the law is scaled by the
/// tangent ratio elsewhere (3.0 at 80 kN against 20 kN for the exponential law of
/// `docs/models/pads.md`).
#[test]
fn preload_scaling_is_the_identity_at_the_reference() {
    let mut pad = Pad::eva_set_a();
    pad.preload = Some(Preload {
        curve: StaticCurve::Exponential {
            tangent_stiffness: 2.667e7,
            force_scale: 1.0e4,
        },
        reference: 20e3,
        value: Some(20e3),
    });
    let plain = Pad::eva_set_a();
    for f in [0.0, 10.0, 100.0, 1000.0] {
        assert_eq!(pad.stiffness(TWO_PI * f), plain.stiffness(TWO_PI * f));
    }
    let loaded = pad.with_preload(80e3).unwrap();
    let w = TWO_PI * 100.0;
    assert!((loaded.stiffness(w) / plain.stiffness(w) - 3.0).norm() < 1e-12);
}

/// A fractional-Zener pad carried by its Prony fit: the fit error reported is the error
/// found on a grid ten times finer, and a few per cent at most over 3 Hz-5 kHz.
#[test]
fn prony_fit_of_a_fractional_zener_pad_reports_its_error() {
    let pad = Pad::new(PadLaw::FractionalZener {
        static_stiffness: 9.815e7,
        high_frequency_stiffness: 7.976e8,
        relaxation_time: 4.73e-6,
        order: 0.205,
    });
    let band = (3.0, 5000.0);
    let fit = pad.prony_form(band, FitOptions::default()).unwrap();
    assert!(!fit.exact);
    let fine = prony::fit_error(&fit.series, &|w| pad.stiffness(w), band, 200);
    assert!(
        fine.magnitude <= fit.error.magnitude * 1.05 + 1e-6,
        "{fine:?} {:?}",
        fit.error
    );
    assert!(fine.phase_deg <= fit.error.phase_deg * 1.05 + 1e-4);
    assert!(fit.error.magnitude < 0.02, "{:?}", fit.error);
    assert!(fit.error.phase_deg < 1.0, "{:?}", fit.error);
    assert!(
        fit.series.branches.len() <= 10,
        "{}",
        fit.series.branches.len()
    );
}

/// A table law outside its band is an error naming `pad.frequency`; the temperature shift
/// moves the band.
#[test]
fn table_pad_outside_its_band_is_an_error() {
    let mut pad = Pad::new(PadLaw::Table(MeasuredTable {
        frequency_hz: vec![10.0, 100.0, 1000.0],
        storage_stiffness: vec![2.0e8, 2.5e8, 3.2e8],
        loss_factor: vec![0.15, 0.16, 0.16],
        static_stiffness: 1.0e8,
    }));
    assert!(pad.check_frequency(0.0).is_ok() && pad.check_frequency(500.0).is_ok());
    let e = pad.check_frequency(2000.0).unwrap_err().to_string();
    assert!(e.contains("pad.frequency"), "{e}");
    pad.temperature = Some(Temperature {
        value: 40.0,
        reference: 20.0,
        shift: ShiftLaw::Wlf {
            c1: 8.86,
            c2: 101.6,
        },
    });
    // a_T = 0.0349: the table now covers 287-28700 Hz.
    assert!(pad.check_frequency(2000.0).is_ok());
    assert!(pad.check_frequency(100.0).is_err());
    assert!(pad.shift_warning(1.0, 2000.0).is_some());
}

/// The warning for a shift beyond set A's relaxation times (5.6 Hz-5.6 kHz) appears at
/// -20 °C, not at +20 °C.
#[test]
fn shift_beyond_the_relaxation_times_warns() {
    let mut pad = Pad::eva_set_a();
    pad.temperature = Some(Temperature {
        value: 20.0,
        reference: 20.0,
        shift: ShiftLaw::Wlf {
            c1: 8.86,
            c2: 101.6,
        },
    });
    assert!(pad.shift_warning(100.0, 2000.0).is_none());
    let cold = pad.with_temperature(-20.0).unwrap();
    let w = cold.shift_warning(100.0, 2000.0).unwrap();
    assert!(w.contains("glassy"), "{w}");
}

/// Bad laws: a branch with relaxation time <= 0 or stiffness < 0, an order outside (0, 1].
#[test]
fn bad_laws_are_errors_naming_the_key() {
    let e = Pad::maxwell(1e8, 0.0, &[(1e7, 1e-3), (1e7, 0.0)])
        .validate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("pad.branch[1].relaxation_time"), "{e}");
    let e = Pad::maxwell(1e8, 0.0, &[(-1e7, 1e-3)])
        .validate()
        .unwrap_err()
        .to_string();
    assert!(e.contains("pad.branch[0].stiffness"), "{e}");
    for order in [0.0, 1.5, f64::NAN] {
        let e = Pad::new(PadLaw::FractionalZener {
            static_stiffness: 1e8,
            high_frequency_stiffness: 4e8,
            relaxation_time: 1e-4,
            order,
        })
        .validate()
        .unwrap_err()
        .to_string();
        assert!(e.contains("pad.order"), "{e}");
    }
}
