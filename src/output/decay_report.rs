//! JSON document, text table and plot of a track decay rate (EN 15461) beside the least
//! attenuated Floquet wave and the ISO 3095 lower limits. Pure formatting: no solver calls.

use serde_json::{json, Value};

use crate::decay_rate::{iso3095_vertical_limit, DecayRates, ISO3095_VERTICAL_LOWER_LIMIT};
use crate::floquet::RailLoad;
use crate::output::plot::{format_log_value, Figure, Panel, Series, Ticks};

/// Ticks of a frequency axis at the nominal one-third-octave band centres (IEC 61260):
/// labelled at the octave centres (31.5, 63, 125, 250, 500, 1000, 2000 ... Hz), the other
/// band centres as fainter lines; placed at the nominal values, where a banded result's
/// points are.
pub fn band_centre_ticks() -> Ticks {
    let mut ticks = Ticks::default();
    for (i, band) in crate::decay_rate::third_octave_bands(0.0, f64::INFINITY)
        .iter()
        .enumerate()
    {
        // Index 30 is the 1 kHz band; octave centres are every third band from it.
        if (i as i64 - 30).rem_euclid(3) == 0 {
            ticks
                .major
                .push((band.nominal_hz, format_log_value(band.nominal_hz)));
        } else {
            ticks.minor.push(band.nominal_hz);
        }
    }
    ticks
}

/// What a decay-rate result holds.
#[derive(Debug, Clone)]
pub struct Summary<'a> {
    /// `"floquet"` (the infinite track's receptances) or `"time-domain"` (a hammer run).
    pub source: &'static str,
    /// The excitation point [m].
    pub excitation_x: f64,
    /// Distances of the positions from it [m].
    pub distances: &'a [f64],
    /// The load of a two-rail track (`None` on one rail).
    pub rail_load: Option<RailLoad>,
    /// The rates.
    pub rates: &'a DecayRates,
    /// Decay of the least attenuated Floquet wave at each frequency (band mean in bands)
    /// [dB/m].
    pub wave_decay_db_per_m: &'a [f64],
    /// For a hammer run: the rate of the infinite track processed the same way [dB/m].
    pub floquet_decay_rate_db_per_m: Option<&'a [f64]>,
}

fn finite_or_null(v: &[f64]) -> Vec<Value> {
    v.iter()
        .map(|x| if x.is_finite() { json!(x) } else { Value::Null })
        .collect()
}

/// `{"frequency_hz", "decay_rate_db_per_m", "wave_decay_db_per_m", ...}`: see docs/frequency-domain.md, "Track decay rate".
pub fn json(s: &Summary) -> Value {
    let r = s.rates;
    let mut v = json!({
        "source": s.source,
        "bands": if r.bands.is_some() { "third-octave" } else { "narrowband" },
        "frequency_hz": r.frequency_hz,
        "decay_rate_db_per_m": finite_or_null(&r.decay_rate_db_per_m),
        "wave_decay_db_per_m": finite_or_null(s.wave_decay_db_per_m),
        "far_drop_db": finite_or_null(&r.far_drop_db),
        "min_measurable_db_per_m": r.min_measurable_db_per_m,
        "excitation_x_m": s.excitation_x,
        "distances_m": s.distances,
        "units": "dB/m; frequencies in Hz; far_drop_db: response at the farthest position below the direct one [dB]",
        "standard": "EN 15461:2008+A1:2010 Formula 1 (29 positions, Figure 2); limits ISO 3095:2013 Figure 3",
    });
    if let Some(bands) = &r.bands {
        v["third_octave_bands"] = json!(bands);
        v["iso3095_vertical_lower_limit_db_per_m"] = json!(bands
            .iter()
            .map(|b| iso3095_vertical_limit(b.nominal_hz))
            .collect::<Vec<_>>());
    }
    if let Some(f) = s.floquet_decay_rate_db_per_m {
        v["floquet_decay_rate_db_per_m"] = json!(finite_or_null(f));
    }
    if let Some(load) = s.rail_load {
        v["rail_load"] = json!(load.as_str());
    }
    v
}

/// Text table: rate, wave decay, (Floquet rate of a run,) ISO limit in bands, far drop, and a
/// flag where the rate is below twice the grid's floor (EN 15461 clause 7: unsuitable).
pub fn table(s: &Summary) -> String {
    let r = s.rates;
    let floor = r.min_measurable_db_per_m;
    let mut t = column_legend(s);
    t += &format!(
        "{:>10}  {:>11} {:>11}{} {:>9} {:>9}\n",
        if r.bands.is_some() {
            "band [Hz]"
        } else {
            "f [Hz]"
        },
        "DR [dB/m]",
        "wave [dB/m]",
        if s.floquet_decay_rate_db_per_m.is_some() {
            format!(" {:>12}", "Floquet DR")
        } else {
            String::new()
        },
        "ISO 3095",
        "drop [dB]",
    );
    for (i, f) in r.frequency_hz.iter().enumerate() {
        let dr = r.decay_rate_db_per_m[i];
        let limit = r
            .bands
            .as_ref()
            .and_then(|_| iso3095_vertical_limit(*f))
            .map_or("-".to_string(), |l| format!("{l:.2}"));
        let mut remark = String::new();
        if dr < 2.0 * floor {
            remark += "  below 2 x floor: an upper bound";
        }
        if r.bands.is_some() {
            if let Some(l) = iso3095_vertical_limit(*f) {
                if dr < l {
                    remark += "  below the ISO 3095 limit";
                }
            }
        }
        t += &format!(
            "{:>10.1}  {:>11.3} {:>11.3}{} {:>9} {:>9.1}{remark}\n",
            f,
            dr,
            s.wave_decay_db_per_m[i],
            s.floquet_decay_rate_db_per_m
                .map_or(String::new(), |v| format!(" {:>12.3}", v[i])),
            limit,
            r.far_drop_db[i],
        );
    }
    if let Some(load) = s.rail_load {
        t += &format!(
            "(two rails: force {}, the loaded rail's response)\n",
            load.phrase()
        );
    }
    t += &format!(
        "(EN 15461 decay rate from {} at 29 positions from x = {} m to {:.1} m away; wave: the \
         least attenuated Floquet wave, 20 log10(e) Im lambda; floor 4.343 / x_max = {:.3} dB/m)\n",
        if s.source == "floquet" {
            "the infinite track's transfer receptances"
        } else {
            "the hammer run's FFT receptances"
        },
        s.excitation_x,
        s.distances.last().copied().unwrap_or(0.0),
        floor
    );
    t
}

/// The header of [`table`]: what each column is, with its unit.
fn column_legend(s: &Summary) -> String {
    let mut t = String::from("columns:\n");
    let mut column = |name: &str, what: &str| t += &format!("  {name:<12} {what}\n");
    if s.rates.bands.is_some() {
        column(
            "band [Hz]",
            "nominal centre frequency of the one-third-octave band",
        );
    } else {
        column("f [Hz]", "frequency");
    }
    column(
        "DR [dB/m]",
        "track decay rate (EN 15461 Formula 1) of the rail's response along the track",
    );
    column(
        "wave [dB/m]",
        "decay of the least attenuated Floquet wave, 20 log10(e) Im lambda (band mean in bands)",
    );
    if s.floquet_decay_rate_db_per_m.is_some() {
        column(
            "Floquet DR",
            "[dB/m] decay rate of the infinite track processed the same way (the run's reference)",
        );
    }
    column(
        "ISO 3095",
        "[dB/m] lower limit of the vertical decay rate (ISO 3095:2013 Figure 3; bands only, \
         `-` otherwise)",
    );
    column(
        "drop [dB]",
        "level of the response at the farthest position below that at the excitation",
    );
    t
}

/// Decay rate and wave decay against frequency on log axes, with the ISO 3095 vertical lower
/// limits and the grid's floor; frequency ticks at the nominal band centres
/// ([`band_centre_ticks`]), decay ticks at plain dB/m values (0.1, 0.2, 0.5, 1, 2 ...).
pub fn figure(s: &Summary, title: &str) -> Figure {
    let r = s.rates;
    let f = &r.frequency_hz;
    let in_bands = r.bands.is_some();
    let mut series = Vec::new();
    match s.floquet_decay_rate_db_per_m {
        Some(floquet) => {
            series.push(Series::markers(
                "EN 15461 rate, time-domain hammer run",
                f.clone(),
                r.decay_rate_db_per_m.clone(),
            ));
            series.push(Series::line(
                "EN 15461 rate, infinite track (Floquet)",
                f.clone(),
                floquet.to_vec(),
            ));
        }
        None => series.push(Series::line(
            "EN 15461 rate (Floquet receptances)",
            f.clone(),
            r.decay_rate_db_per_m.clone(),
        )),
    }
    series.push(Series::line(
        "least attenuated Floquet wave",
        f.clone(),
        s.wave_decay_db_per_m.to_vec(),
    ));
    let (lo, hi) = (f[0], f[f.len() - 1]);
    let limits: Vec<(f64, f64)> = ISO3095_VERTICAL_LOWER_LIMIT
        .iter()
        .copied()
        .filter(|(band, _)| *band >= lo && *band <= hi)
        .collect();
    if !limits.is_empty() {
        series.push(Series::markers(
            "ISO 3095 lower limit, vertical",
            limits.iter().map(|l| l.0).collect(),
            limits.iter().map(|l| l.1).collect(),
        ));
    }
    series.push(Series::line(
        "floor 4.343 / x_max",
        vec![lo, hi],
        vec![r.min_measurable_db_per_m; 2],
    ));
    // Head room above the curves for the legend (log axis: a factor of 5).
    let values = series
        .iter()
        .flat_map(|s| s.y.iter().copied())
        .filter(|v| v.is_finite() && *v > 0.0);
    let (low, high) = values.fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)));
    let y_range = (low < high).then_some((0.7 * low, 5.0 * high));
    let mut fig = Figure::new(vec![Panel {
        title: title.into(),
        x_label: if in_bands {
            "one-third-octave band [Hz]".into()
        } else {
            "frequency [Hz]".into()
        },
        y_label: "decay rate [dB/m]".into(),
        series,
        y_range,
    }]);
    fig.log_x = true;
    fig.log_y = true;
    fig.x_ticks = Some(band_centre_ticks());
    fig.panel_height = 560;
    fig
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frequency_ticks_are_the_nominal_octave_centres() {
        // IEC 61260 nominal octave centres: 31.5, 63, 125, 250, 500, 1000, 2000, 4000 Hz.
        let ticks = band_centre_ticks();
        let labels: Vec<&str> = ticks
            .major
            .iter()
            .filter(|(f, _)| (30.0..5000.0).contains(f))
            .map(|(_, l)| l.as_str())
            .collect();
        assert_eq!(
            labels,
            ["31.5", "63", "125", "250", "500", "1000", "2000", "4000"]
        );
        // The other band centres are grid lines: 50, 80, 100, 160 ... Hz.
        for f in [50.0, 80.0, 100.0, 160.0, 200.0, 315.0] {
            assert!(ticks.minor.contains(&f), "{f}");
        }
    }
}
