//! JSON documents, text tables and plots of the frequency-domain results. Pure formatting: no
//! solver calls.

use serde_json::{json, Value};

use crate::floquet::{
    decay_db_per_m, Bands, Dispersion, PadStudy, PadVariable, ReceptanceSweep, WaveShape,
};
use crate::output::plot::{max_abs, stiffness_unit, Figure, Panel, Series};
use crate::track::Motion;
use crate::C64;

fn re(v: &[C64]) -> Vec<f64> {
    v.iter().map(|c| c.re).collect()
}
fn im(v: &[C64]) -> Vec<f64> {
    v.iter().map(|c| c.im).collect()
}

/// `{"passing_bands_hz": [[lo, hi]...], "stopping_bands_hz": ..., "band_edges": [...],
/// "to_hz": ..., "bands": [{"kind", "lower_hz", "upper_hz", "open"}, ...]}`: a band cut by the
/// range (the last one) has the upper value `null` in the pair lists and in `bands`, and
/// `"open": true`.
pub fn bands_json(bands: &Bands) -> Value {
    let upper = |b: &[f64; 2]| {
        if bands.is_open(b) {
            Value::Null
        } else {
            json!(b[1])
        }
    };
    let pairs = |list: &[[f64; 2]]| -> Vec<Value> {
        list.iter().map(|b| json!([b[0], upper(b)])).collect()
    };
    let mut all: Vec<(&str, &[f64; 2])> = bands
        .passing_bands_hz
        .iter()
        .map(|b| ("passing", b))
        .chain(bands.stopping_bands_hz.iter().map(|b| ("stopping", b)))
        .collect();
    all.sort_by(|a, b| a.1[0].total_cmp(&b.1[0]));
    let list: Vec<Value> = all
        .iter()
        .map(|(kind, b)| {
            json!({"kind": kind, "lower_hz": b[0], "upper_hz": upper(b), "open": bands.is_open(b)})
        })
        .collect();
    json!({
        "passing_bands_hz": pairs(&bands.passing_bands_hz),
        "stopping_bands_hz": pairs(&bands.stopping_bands_hz),
        "band_edges": bands.band_edges,
        "to_hz": bands.to_hz,
        "bands": list,
    })
}

/// Text table of bands and band edges.
pub fn bands_table(bands: &Bands) -> String {
    let mut s = String::from("Bands of the undamped track [Hz]\n");
    let fmt = |b: &[[f64; 2]]| {
        b.iter()
            .map(|band| {
                let [lo, hi] = *band;
                if bands.is_open(band) {
                    format!("({lo:.1}, > {hi:.0})")
                } else {
                    format!("({lo:.1}, {hi:.1})")
                }
            })
            .collect::<Vec<_>>()
            .join("  ")
    };
    s += &format!("  passing:  {}\n", fmt(&bands.passing_bands_hz));
    s += &format!("  stopping: {}\n\n", fmt(&bands.stopping_bands_hz));
    s += "Band edges\n";
    s += &format!(
        "  {:>10}  {:<13} {:<15} {:>9}  {}\n",
        "f [Hz]", "sleeper/rail", "adjacent rail", "lag [deg]", "remark"
    );
    for e in &bands.band_edges {
        let mut remark = Vec::new();
        remark.push(if e.opens_passing_band {
            "opens passing band"
        } else {
            "closes passing band"
        });
        if e.rail_node_at_sleeper {
            remark.push("rail node at sleepers (pinned-pinned)");
        }
        s += &format!(
            "  {:>10.2}  {:<13} {:<15} {:>9.1}  {}\n",
            e.frequency_hz,
            e.sleeper_vs_rail.as_str(),
            e.adjacent_rail_points.as_str(),
            e.adjacent_phase_deg,
            remark.join("; ")
        );
    }
    s
}

/// `{"frequency_hz": [...], "waves": [{"re_lambda", "im_lambda", "decay_db_per_m"}, ...]}`.
pub fn dispersion_json(d: &Dispersion) -> Value {
    let waves: Vec<Value> = d
        .lambda
        .iter()
        .map(|l| {
            json!({
                "re_lambda": re(l),
                "im_lambda": im(l),
                "decay_db_per_m": l.iter().map(|c| decay_db_per_m(*c)).collect::<Vec<_>>(),
            })
        })
        .collect();
    json!({ "frequency_hz": d.frequency_hz, "units": {"lambda": "1/m", "decay": "dB/m"}, "waves": waves })
}

/// Text table of a dispersion sweep.
pub fn dispersion_table(d: &Dispersion) -> String {
    let mut s = format!(
        "{:>10}  {:>12} {:>12} {:>10}  {:>12} {:>12} {:>10}\n",
        "f [Hz]", "Re l1 [1/m]", "Im l1 [1/m]", "dB/m", "Re l2 [1/m]", "Im l2 [1/m]", "dB/m"
    );
    for (i, f) in d.frequency_hz.iter().enumerate() {
        let (a, b) = (d.lambda[0][i], d.lambda[1][i]);
        s += &format!(
            "{:>10.2}  {:>12.5} {:>12.5} {:>10.3}  {:>12.5} {:>12.5} {:>10.3}\n",
            f,
            a.re,
            a.im,
            decay_db_per_m(a),
            b.re,
            b.im,
            decay_db_per_m(b)
        );
    }
    s
}

/// Dispersion plot: `Re(lambda)` and decay [dB/m] of both waves.
pub fn dispersion_figure(d: &Dispersion, title: &str) -> Figure {
    let f = &d.frequency_hz;
    let wave = |i: usize, g: &dyn Fn(C64) -> f64| {
        Series::markers(
            format!("wave {}", i + 1),
            f.clone(),
            d.lambda[i].iter().map(|c| g(*c)).collect(),
        )
    };
    let mut fig = Figure::new(vec![
        Panel {
            title: format!("{title}: wavenumber Re(lambda)"),
            x_label: "frequency [Hz]".into(),
            y_label: "Re(lambda) [rad/m]".into(),
            series: vec![wave(0, &|c| c.re), wave(1, &|c| c.re)],
            y_range: None,
        },
        Panel {
            title: format!("{title}: attenuation"),
            x_label: "frequency [Hz]".into(),
            y_label: "decay [dB/m]".into(),
            series: vec![wave(0, &decay_db_per_m), wave(1, &decay_db_per_m)],
            y_range: None,
        },
    ]);
    fig.panel_height = 380;
    fig
}

/// `{"frequency_hz", "rail": {"re", "im"}, "sleeper": {"re", "im"}}` [m/N].
pub fn receptance_json(r: &ReceptanceSweep, force_x: f64, response_x: f64) -> Value {
    json!({
        "frequency_hz": r.frequency_hz,
        "force_x_m": force_x,
        "response_x_m": response_x,
        "units": "m/N, time dependence exp(+i w t), positive downward",
        "rail": {"re": re(&r.rail), "im": im(&r.rail)},
        "sleeper": {"re": re(&r.sleeper), "im": im(&r.sleeper)},
    })
}

/// Text table of a receptance sweep: |H|, phase and 1/|H| of rail and sleeper.
pub fn receptance_table(r: &ReceptanceSweep) -> String {
    let mut s = format!(
        "{:>10}  {:>12} {:>9} {:>12}  {:>12} {:>9}\n",
        "f [Hz]", "|H| [m/N]", "ph [deg]", "1/|H| [N/m]", "|Hs| [m/N]", "ph [deg]"
    );
    for (i, f) in r.frequency_hz.iter().enumerate() {
        let (h, hs) = (r.rail[i], r.sleeper[i]);
        s += &format!(
            "{:>10.2}  {:>12.4e} {:>9.2} {:>12.4e}  {:>12.4e} {:>9.2}\n",
            f,
            h.norm(),
            h.arg().to_degrees(),
            1.0 / h.norm(),
            hs.norm(),
            hs.arg().to_degrees()
        );
    }
    s
}

/// Phase [deg] unwrapped along a sweep (no jumps of 360 degrees between neighbours).
pub fn unwrapped_phase_deg(v: &[C64]) -> Vec<f64> {
    let mut out: Vec<f64> = Vec::with_capacity(v.len());
    for c in v {
        let mut p = c.arg().to_degrees();
        if let Some(&prev) = out.last() {
            p += 360.0 * ((prev - p) / 360.0).round();
        }
        out.push(p);
    }
    out
}

/// How a receptance plot shows frequency and magnitude.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ReceptanceScale {
    /// `20 log10 |H|` [dB re 1 m/N] against a logarithmic frequency axis (as the validation
    /// report): the report-ready view, and the default.
    #[default]
    Decibel,
    /// `log10 |H|` [m/N] against a linear frequency axis (`--linear`: the older view).
    Linear,
}

impl ReceptanceScale {
    /// `--linear` given: [`ReceptanceScale::Linear`], else [`ReceptanceScale::Decibel`].
    pub fn from_linear_flag(linear: bool) -> Self {
        if linear {
            ReceptanceScale::Linear
        } else {
            ReceptanceScale::Decibel
        }
    }

    /// The plotted magnitude of a receptance `h` [m/N] (or [rad/N]).
    pub fn magnitude(self, h: C64) -> f64 {
        match self {
            ReceptanceScale::Decibel => 20.0 * h.norm().log10(),
            ReceptanceScale::Linear => h.norm().log10(),
        }
    }

    /// The magnitude axis label for a receptance in `unit` (`m/N`, `rad/N`) of `what` (`H`).
    pub fn magnitude_label(self, what: &str, unit: &str) -> String {
        match self {
            ReceptanceScale::Decibel => format!("20 log10 |{what}| [dB re 1 {unit}]"),
            ReceptanceScale::Linear => format!("log10 |{what}| [{unit}]"),
        }
    }

    /// Whether the frequency axis is logarithmic.
    pub fn log_frequency(self) -> bool {
        self == ReceptanceScale::Decibel
    }
}

/// Receptance plots: |H| (in dB re 1 m/N on a log frequency axis, or log10 on a linear one:
/// `scale`), phase and dynamic stiffness |1/H|, rail and sleeper. A log frequency axis starts
/// at the first frequency above 0.
pub fn receptance_figure(r: &ReceptanceSweep, title: &str, scale: ReceptanceScale) -> Figure {
    let f = &r.frequency_hz;
    let map = |v: &[C64], g: &dyn Fn(C64) -> f64| v.iter().map(|c| g(*c)).collect::<Vec<_>>();
    let stiffness = stiffness_unit(max_abs(r.rail.iter().map(|c| 1.0 / c.norm())));
    let mut fig = Figure::new(vec![
        Panel {
            title: format!("{title}: receptance magnitude"),
            x_label: "frequency [Hz]".into(),
            y_label: scale.magnitude_label("H", "m/N"),
            series: vec![
                Series::line("rail", f.clone(), map(&r.rail, &|c| scale.magnitude(c))),
                Series::line(
                    "sleeper",
                    f.clone(),
                    map(&r.sleeper, &|c| scale.magnitude(c)),
                ),
            ],
            y_range: None,
        },
        Panel {
            title: format!("{title}: receptance phase"),
            x_label: "frequency [Hz]".into(),
            y_label: "phase (unwrapped) [deg]".into(),
            series: vec![
                Series::line("rail", f.clone(), unwrapped_phase_deg(&r.rail)),
                Series::line("sleeper", f.clone(), unwrapped_phase_deg(&r.sleeper)),
            ],
            y_range: None,
        },
        Panel {
            title: format!("{title}: dynamic stiffness of the rail"),
            x_label: "frequency [Hz]".into(),
            y_label: format!("|1/H| [{}]", stiffness.symbol),
            series: vec![Series::line(
                "rail",
                f.clone(),
                map(&r.rail, &|c| stiffness.per_si / c.norm()),
            )],
            y_range: None,
        },
    ]);
    fig.log_x = scale.log_frequency();
    fig
}

/// Fig. 2-style panels: rail line and sleeper markers at t = 0, T/8, T/4, 3T/8.
pub fn wave_figure(w: &WaveShape, title: &str) -> Figure {
    let labels = ["t = 0", "t = T/8", "t = T/4", "t = 3T/8"];
    let panels = w
        .rail
        .iter()
        .zip(&w.sleeper)
        .enumerate()
        .map(|(i, (rail, sleeper))| Panel {
            title: format!(
                "{title}: {} Hz, {}",
                w.frequency_hz,
                labels.get(i).copied().unwrap_or("")
            ),
            x_label: "x [m]".into(),
            y_label: "displacement (down +) [-]".into(),
            series: vec![
                Series::line("rail", w.x_rail.clone(), rail.clone()),
                Series::markers("sleepers", w.x_sleeper.clone(), sleeper.clone()),
            ],
            y_range: None,
        })
        .collect();
    let mut fig = Figure::new(panels);
    fig.shared_y = true;
    fig.panel_height = 300;
    fig
}

/// Pad study JSON: `{"varied", "unit", "frequency_hz", "force_x_m", "curves": [{VARIED,
/// "dynamic_stiffness": {"re", "im", "abs"}, "pad_stiffness_curve": {"re", "im"},
/// "band_edges_hz"}]}` with `VARIED` the key of the varied value (`pad_stiffness` [N/m],
/// `temperature` [°C] or `preload` [N]).
pub fn pad_study_json(study: &PadStudy) -> Value {
    let curves: Vec<Value> = (0..study.values.len())
        .map(|i| {
            let s = &study.dynamic_stiffness[i];
            let mut curve = json!({
                "dynamic_stiffness": {"re": re(s), "im": im(s), "abs": s.iter().map(|c| c.norm()).collect::<Vec<_>>()},
                "pad_stiffness_curve": {"re": re(&study.pad_stiffness[i]), "im": im(&study.pad_stiffness[i])},
                "band_edges_hz": edges_json(&study.band_edges_hz[i]),
            });
            curve[study.variable.key()] = json!(study.values[i]);
            curve
        })
        .collect();
    json!({
        "varied": study.variable.key(),
        "unit": study.variable.unit(),
        "frequency_hz": study.frequency_hz,
        "force_x_m": study.force_x,
        "units": "N/m",
        "curves": curves,
    })
}

/// Band edges of one value: a list for one rail, `{"symmetric": [...], "antisymmetric":
/// [...]}` for two.
fn edges_json(families: &[(Motion, Vec<f64>)]) -> Value {
    match families {
        [(Motion::Single, edges)] => json!(edges),
        _ => Value::Object(
            families
                .iter()
                .map(|(m, e)| (m.as_str().to_string(), json!(e)))
                .collect(),
        ),
    }
}

fn value_label(study: &PadStudy, i: usize) -> String {
    let v = study.values[i];
    match study.variable {
        PadVariable::Stiffness => format!("kp={v:.3e}"),
        PadVariable::Temperature => format!("T={v} °C"),
        PadVariable::Preload => format!("F={v} N"),
    }
}

/// Pad study table: |1/H| per varied value and frequency, then the band edges.
pub fn pad_study_table(study: &PadStudy) -> String {
    let mut s = format!("{:>10}", "f [Hz]");
    for i in 0..study.values.len() {
        s += &format!("  {:>14}", value_label(study, i));
    }
    s += "\n";
    for (j, f) in study.frequency_hz.iter().enumerate() {
        s += &format!("{f:>10.2}");
        for curve in &study.dynamic_stiffness {
            s += &format!("  {:>14.4e}", curve[j].norm());
        }
        s += "\n";
    }
    s += "(dynamic stiffness |1/H| [N/m])\n\nBand edges of the undamped track [Hz] (pad storage stiffness Re k*(w) at each frequency)\n";
    for i in 0..study.values.len() {
        for (motion, edges) in &study.band_edges_hz[i] {
            let edges: Vec<String> = edges.iter().map(|e| format!("{e:.1}")).collect();
            let family = match motion {
                Motion::Single => String::new(),
                m => format!(" {}", m.as_str()),
            };
            s += &format!(
                "  {:>14}{family}  {}\n",
                value_label(study, i),
                edges.join("  ")
            );
        }
    }
    s
}

/// The figure of a pad study: Fig. 4 (dynamic stiffness per pad stiffness) for a stiffness
/// study; for a temperature or preload study, the track's dynamic stiffness, the pad's
/// storage stiffness and its loss factor against frequency, one curve per value.
pub fn pad_study_figure_of(study: &PadStudy, name: &str) -> Figure {
    let f = &study.frequency_hz;
    if study.variable == PadVariable::Stiffness {
        return pad_study_figure(
            f,
            &study.values,
            &study.dynamic_stiffness,
            &format!(
                "{name}: dynamic stiffness at x = {} m vs pad stiffness",
                study.force_x
            ),
        );
    }
    // Curves that coincide (a pad saturated at low temperature, or preloads alike) must not
    // hide each other: each is drawn narrower than the one before, every other one dashed.
    let n = study.values.len();
    let curves = |g: &dyn Fn(&C64) -> f64, rows: &[Vec<C64>]| -> Vec<Series> {
        rows.iter()
            .enumerate()
            .map(|(i, row)| {
                let series = Series::line(
                    value_label(study, i),
                    f.clone(),
                    row.iter().map(g).collect(),
                )
                .with_width(overlay_width(i, n));
                if i % 2 == 1 {
                    series.with_dashes()
                } else {
                    series
                }
            })
            .collect()
    };
    let what = match study.variable {
        PadVariable::Temperature => "pad temperature",
        _ => "pad preload",
    };
    let track_unit = stiffness_unit(max_abs(
        study.dynamic_stiffness.iter().flatten().map(|c| c.norm()),
    ));
    let pad_unit = stiffness_unit(max_abs(study.pad_stiffness.iter().flatten().map(|c| c.re)));
    let mut fig = Figure::new(vec![
        Panel {
            title: format!(
                "{name}: track dynamic stiffness at x = {} m vs {what}",
                study.force_x
            ),
            x_label: "frequency [Hz]".into(),
            y_label: format!("dynamic stiffness |1/H| [{}]", track_unit.symbol),
            series: curves(&|c| c.norm() * track_unit.per_si, &study.dynamic_stiffness),
            y_range: None,
        },
        Panel {
            title: format!("{name}: pad storage stiffness vs {what}"),
            x_label: "frequency [Hz]".into(),
            y_label: format!("storage stiffness Re k* [{}]", pad_unit.symbol),
            series: curves(&|c| c.re * pad_unit.per_si, &study.pad_stiffness),
            y_range: None,
        },
        Panel {
            title: format!("{name}: pad loss factor vs {what}"),
            x_label: "frequency [Hz]".into(),
            y_label: "loss factor Im k* / Re k* [-]".into(),
            series: curves(&|c| c.im / c.re, &study.pad_stiffness),
            y_range: None,
        },
    ]);
    fig.panel_height = 340;
    fig
}

/// Line width [px] of curve `i` of `n` drawn over each other: 2 px for the last, 1 px more for
/// each before it (at most 6 px), so that a curve under a later one shows at its sides.
pub fn overlay_width(i: usize, n: usize) -> u32 {
    2 + n.saturating_sub(i + 1).min(4) as u32
}

/// Band edges of the undamped track against the varied pad value, one line per edge
/// (numbered from the lowest).
pub fn pad_study_edges_figure(study: &PadStudy, name: &str) -> Figure {
    let mut series = Vec::new();
    let families = study.band_edges_hz.first().map_or(0, |f| f.len());
    for family in 0..families {
        let motion = study.band_edges_hz[0][family].0;
        let most = study
            .band_edges_hz
            .iter()
            .map(|e| e[family].1.len())
            .max()
            .unwrap_or(0);
        for k in 0..most {
            let (x, y): (Vec<f64>, Vec<f64>) = study
                .values
                .iter()
                .zip(&study.band_edges_hz)
                .filter_map(|(v, e)| e[family].1.get(k).map(|f| (*v, *f)))
                .unzip();
            let label = match motion {
                Motion::Single => format!("edge {}", k + 1),
                m => format!("{} edge {}", m.as_str(), k + 1),
            };
            series.push(Series::line_markers(label, x, y));
        }
    }
    Figure::new(vec![Panel {
        title: format!(
            "{name}: band edges of the undamped track (pad storage stiffness) vs {}",
            study.variable.key()
        ),
        x_label: format!("{} [{}]", study.variable.key(), study.variable.unit()),
        y_label: "band edge [Hz]".into(),
        series,
        y_range: None,
    }])
}

/// Fig. 4: dynamic stiffness vs frequency for each pad stiffness.
pub fn pad_study_figure(
    frequency_hz: &[f64],
    pads: &[f64],
    stiffness: &[Vec<C64>],
    title: &str,
) -> Figure {
    let unit = stiffness_unit(max_abs(stiffness.iter().flatten().map(|c| c.norm())));
    let pad_unit = stiffness_unit(max_abs(pads.iter().copied()));
    let series = pads
        .iter()
        .zip(stiffness)
        .enumerate()
        .map(|(i, (k, s))| {
            Series::line(
                format!(
                    "{}: k_p = {} {}",
                    i + 1,
                    plain(k * pad_unit.per_si),
                    pad_unit.symbol
                ),
                frequency_hz.to_vec(),
                s.iter().map(|c| c.norm() * unit.per_si).collect(),
            )
        })
        .collect();
    Figure::new(vec![Panel {
        title: title.into(),
        x_label: "frequency [Hz]".into(),
        y_label: format!("dynamic stiffness |1/H| [{}]", unit.symbol),
        series,
        y_range: None,
    }])
}

/// A value for a legend: up to four significant digits, no trailing zeros (`260`, `1.04`).
fn plain(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (3 - v.abs().log10().floor() as i32).clamp(0, 9) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod scale_tests {
    use super::*;
    use crate::output::plot::x_axis_range;

    fn sweep_from_zero() -> ReceptanceSweep {
        // 0, 10, ..., 100 Hz; |H| = 1e-9 m/N: -180 dB re 1 m/N.
        let f: Vec<f64> = (0..=10).map(|i| 10.0 * i as f64).collect();
        let h = vec![C64::new(1e-9, 0.0); f.len()];
        ReceptanceSweep {
            frequency_hz: f,
            rail: h.clone(),
            sleeper: h,
        }
    }

    #[test]
    fn receptance_plots_are_in_decibels_on_a_log_axis_unless_linear_is_asked() {
        let r = sweep_from_zero();
        let db = receptance_figure(&r, "t", ReceptanceScale::from_linear_flag(false));
        assert!(db.log_x);
        assert_eq!(db.panels[0].y_label, "20 log10 |H| [dB re 1 m/N]");
        assert!((db.panels[0].series[0].y[3] + 180.0).abs() < 1e-9);
        // A log axis starts at the first line above 0 Hz.
        assert_eq!(x_axis_range(&db.panels[0], db.log_x), Some((10.0, 100.0)));

        let linear = receptance_figure(&r, "t", ReceptanceScale::from_linear_flag(true));
        assert!(!linear.log_x);
        assert_eq!(linear.panels[0].y_label, "log10 |H| [m/N]");
        assert!((linear.panels[0].series[0].y[3] + 9.0).abs() < 1e-9);
        assert_eq!(
            x_axis_range(&linear.panels[0], linear.log_x),
            Some((0.0, 100.0))
        );
    }

    #[test]
    fn overlaid_study_curves_narrow_from_first_to_last() {
        // Four temperatures: 5, 4, 3, 2 px; the last is the 2 px of any line.
        let widths: Vec<u32> = (0..4).map(|i| overlay_width(i, 4)).collect();
        assert_eq!(widths, [5, 4, 3, 2]);
        assert_eq!(overlay_width(0, 1), 2);
    }
}
