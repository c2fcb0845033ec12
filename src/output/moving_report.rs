//! JSON documents, tables and figures of the moving-load steady state
//! ([`crate::floquet::moving`]): `trackdyn moving` and `trackdyn critical-speed`.

use serde_json::{json, Value};

use super::plot::{length_unit, max_abs, Figure, Panel, Series};
use crate::floquet::moving::{CriticalSpeedScan, MovingHistory, QuadratureReport, UnderLoad};

/// The quadrature as JSON (`window_m`, `wavenumber_step_rad_m`, `max_wavenumber_rad_m`,
/// `points`, `richardson_order`, `error_estimate_m`).
pub fn quadrature_json(q: &QuadratureReport) -> Value {
    json!({
        "window_m": q.window_m,
        "wavenumber_step_rad_m": q.wavenumber_step,
        "max_wavenumber_rad_m": q.max_wavenumber,
        "points": q.points,
        "richardson_order": q.richardson_order,
        "error_estimate_m": q.error_estimate_m,
    })
}

/// The document of `trackdyn moving`: the keys of issue 9, plus `sleeper_index` and the
/// quadratures.
pub fn moving_json(h: &MovingHistory, under: &UnderLoad) -> Value {
    json!({
        "speed_m_s": h.load.speed,
        "force_n": h.load.force,
        "frequency_hz": h.load.frequency_hz,
        "observation_x_m": h.observation_x,
        "sleeper_index": h.sleeper_index,
        "load_position_m": h.load_position,
        "time_s": h.time,
        "rail_displacement_m": h.rail,
        "sleeper_displacement_m": h.sleeper,
        "under_load": {
            "load_position_m": under.load_position,
            "rail_displacement_m": under.rail,
            "quadrature": quadrature_json(&under.quadrature),
        },
        "quadrature": quadrature_json(&h.quadrature),
    })
}

fn peak(values: &[f64]) -> (usize, f64) {
    values.iter().enumerate().fold(
        (0, f64::NEG_INFINITY),
        |a, (i, &v)| if v > a.1 { (i, v) } else { a },
    )
}

/// The table of `trackdyn moving`: the peaks, then every `stride`-th sample.
pub fn moving_table(h: &MovingHistory, under: &UnderLoad) -> String {
    let mut t = format!(
        "load {} N at {} m/s, {} Hz; rail at x = {} m, seat of sleeper {} (down +)\n",
        h.load.force, h.load.speed, h.load.frequency_hz, h.observation_x, h.sleeper_index
    );
    let (i, r) = peak(&h.rail);
    let (j, s) = peak(&h.sleeper);
    t += &format!(
        "largest rail deflection {:.6e} m with the load at x_L = {:.4} m (t = {:.6} s)\n",
        r, h.load_position[i], h.time[i]
    );
    t += &format!(
        "largest seat deflection {:.6e} m with the load at x_L = {:.4} m\n",
        s, h.load_position[j]
    );
    let (k, u) = peak(&under.rail);
    t += &format!(
        "under the load over one bay: largest {:.6e} m at x_L = {:.4} m, smallest {:.6e} m\n",
        u,
        under.load_position[k],
        under.rail.iter().copied().fold(f64::INFINITY, f64::min)
    );
    t += &format!(
        "quadrature: window {:.1} m, K = {:.0} rad/m, {} points, error estimate {:.1e} m\n",
        h.quadrature.window_m,
        h.quadrature.max_wavenumber,
        h.quadrature.points,
        h.quadrature.error_estimate_m
    );
    t += &format!(
        "{:>12} {:>12} {:>15} {:>15}\n",
        "x_L [m]", "t [s]", "rail [m]", "sleeper [m]"
    );
    let stride = (h.rail.len() / 40).max(1);
    for n in (0..h.rail.len()).step_by(stride) {
        t += &format!(
            "{:>12.4} {:>12.6} {:>15.6e} {:>15.6e}\n",
            h.load_position[n], h.time[n], h.rail[n], h.sleeper[n]
        );
    }
    t
}

/// The history (rail and seat against the load position) and the deflection under the load
/// over one bay.
pub fn moving_figures(h: &MovingHistory, under: &UnderLoad, name: &str) -> Vec<Figure> {
    let unit = length_unit(max_abs(h.rail.iter().chain(&h.sleeper).copied()));
    let scale = |v: &[f64]| v.iter().map(|x| x * unit.per_si).collect::<Vec<_>>();
    let history = Figure::new(vec![Panel {
        title: format!(
            "{name}: {} N at {} m/s, {} Hz, rail at x = {} m",
            h.load.force, h.load.speed, h.load.frequency_hz, h.observation_x
        ),
        x_label: "load position x_L [m] (t = x_L / v)".into(),
        y_label: format!("displacement (down +) [{}]", unit.symbol),
        series: vec![
            Series::line("rail", h.load_position.clone(), scale(&h.rail)),
            Series::line(
                format!("seat of sleeper {}", h.sleeper_index),
                h.load_position.clone(),
                scale(&h.sleeper),
            ),
        ],
        y_range: None,
    }]);
    // The deflection bowl: the rail at x_o against x_o - x_L (ahead of the load: > 0).
    let bowl_x: Vec<f64> = h
        .load_position
        .iter()
        .map(|x| h.observation_x - x)
        .collect();
    let u_unit = length_unit(max_abs(under.rail.iter().copied()));
    let bowl = Figure::new(vec![
        Panel {
            title: format!("{name}: deflection bowl at {} m/s", h.load.speed),
            x_label: "distance ahead of the load x - x_L [m]".into(),
            y_label: format!("rail (down +) [{}]", unit.symbol),
            series: vec![Series::line("rail", bowl_x, scale(&h.rail))],
            y_range: None,
        },
        Panel {
            title: format!("{name}: rail under the load over one bay"),
            x_label: "load position in the bay x_L [m] (0: above a sleeper)".into(),
            y_label: format!("rail under the load [{}]", u_unit.symbol),
            series: vec![Series::line_markers(
                "under the load",
                under.load_position.clone(),
                under.rail.iter().map(|x| x * u_unit.per_si).collect(),
            )],
            y_range: None,
        },
    ]);
    vec![history, bowl]
}

/// The document of `trackdyn critical-speed`: the keys of issue 9 plus the static reference,
/// the dynamic amplification and the quadrature.
pub fn critical_json(s: &CriticalSpeedScan) -> Value {
    json!({
        "force_n": s.force,
        "speeds_m_s": s.speeds,
        "max_rail_displacement_m": s.max_rail,
        "critical_speed_m_s": s.critical_speed,
        "critical_max_rail_displacement_m": s.critical_max_rail,
        "static_max_rail_displacement_m": s.static_max_rail,
        "dynamic_amplification": s.max_rail.iter().map(|u| u / s.static_max_rail).collect::<Vec<_>>(),
        "peak_at_range_end": s.peak_at_range_end,
        "quadrature": quadrature_json(&s.quadrature),
    })
}

/// The table of `trackdyn critical-speed`.
pub fn critical_table(s: &CriticalSpeedScan) -> String {
    let mut t = format!(
        "critical speed {:.1} m/s: largest deflection under the load {:.6e} m, dynamic \
         amplification {:.4} (static {:.6e} m; force {} N)\n",
        s.critical_speed,
        s.critical_max_rail,
        s.critical_max_rail / s.static_max_rail,
        s.static_max_rail,
        s.force
    );
    if s.peak_at_range_end {
        t += "warning: the largest deflection is at an end of the speed range; the critical \
              speed may lie outside it\n";
    }
    t += &format!("{:>10} {:>16} {:>10}\n", "v [m/s]", "max rail [m]", "DAF");
    for (v, u) in s.speeds.iter().zip(&s.max_rail) {
        t += &format!("{v:>10.2} {u:>16.6e} {:>10.5}\n", u / s.static_max_rail);
    }
    t
}

/// Dynamic amplification (largest deflection under the load / static) against speed.
pub fn critical_figure(scans: &[(&str, &CriticalSpeedScan)], name: &str) -> Figure {
    let series = scans
        .iter()
        .enumerate()
        .flat_map(|(i, (label, s))| {
            vec![
                Series::line(
                    format!("{label}: critical {:.1} m/s", s.critical_speed),
                    s.speeds.clone(),
                    s.max_rail.iter().map(|u| u / s.static_max_rail).collect(),
                )
                .with_colour(i),
                Series::markers(
                    format!(
                        "{label}: peak, DAF {:.4}",
                        s.critical_max_rail / s.static_max_rail
                    ),
                    vec![s.critical_speed],
                    vec![s.critical_max_rail / s.static_max_rail],
                )
                .with_colour(i),
            ]
        })
        .collect();
    Figure::new(vec![Panel {
        title: format!("{name}: dynamic amplification of a constant moving load"),
        x_label: "speed [m/s]".into(),
        y_label: "largest rail deflection under the load / static [-]".into(),
        series,
        y_range: None,
    }])
}
