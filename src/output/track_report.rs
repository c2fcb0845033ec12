//! JSON documents, text tables and plots of the whole track in the frequency domain: the wave
//! families of a two-rail track (bands, dispersion, wave shapes) and the receptances of the
//! loaded rail, the other rail and the sleeper's bounce and roll. On a one-rail track every
//! function gives exactly the one-rail document of [`super::floquet_report`]. Pure
//! formatting: no solver calls.

use serde_json::{json, Value};

use super::floquet_report as single;
use crate::floquet::{Bands, Dispersion, TrackReceptanceSweep, WaveShape};
use crate::output::plot::{Figure, Panel, Series};
use crate::track::Motion;
use crate::C64;

fn re(v: &[C64]) -> Vec<f64> {
    v.iter().map(|c| c.re).collect()
}
fn im(v: &[C64]) -> Vec<f64> {
    v.iter().map(|c| c.im).collect()
}

/// What a family's motion means, for table headers and captions.
pub fn motion_caption(motion: Motion) -> &'static str {
    match motion {
        Motion::Single => "one rail",
        Motion::Symmetric => "symmetric motion: both rails alike, sleepers bounce",
        Motion::Antisymmetric => "antisymmetric motion: rails opposite, sleepers roll",
    }
}

fn is_single<T>(families: &[(Motion, T)]) -> bool {
    families.len() == 1 && families[0].0 == Motion::Single
}

/// Bands of every family: one rail, [`single::bands_json`]; two rails,
/// `{"families": [{"motion": "symmetric", <bands>}, {"motion": "antisymmetric", <bands>}]}`.
pub fn bands_json(families: &[(Motion, Bands)]) -> Value {
    if is_single(families) {
        return single::bands_json(&families[0].1);
    }
    let list: Vec<Value> = families
        .iter()
        .map(|(motion, bands)| {
            let mut v = single::bands_json(bands);
            v["motion"] = json!(motion.as_str());
            v
        })
        .collect();
    json!({ "families": list })
}

/// Text table of the bands of every family (one rail: the one-rail table).
pub fn bands_table(families: &[(Motion, Bands)]) -> String {
    if is_single(families) {
        return single::bands_table(&families[0].1);
    }
    families
        .iter()
        .map(|(motion, bands)| {
            format!(
                "== {} family ({}) ==\n{}",
                motion.as_str(),
                motion_caption(*motion),
                single::bands_table(bands)
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Dispersion of every family: one rail, [`single::dispersion_json`]; two rails,
/// `{"frequency_hz", "units", "families": [{"motion", "waves": [...]}, ...]}`.
pub fn dispersion_json(families: &[(Motion, Dispersion)]) -> Value {
    if is_single(families) {
        return single::dispersion_json(&families[0].1);
    }
    let list: Vec<Value> = families
        .iter()
        .map(|(motion, d)| {
            let one = single::dispersion_json(d);
            json!({"motion": motion.as_str(), "waves": one["waves"]})
        })
        .collect();
    json!({
        "frequency_hz": families[0].1.frequency_hz,
        "units": {"lambda": "1/m", "decay": "dB/m"},
        "families": list,
    })
}

/// Text table of the dispersion of every family.
pub fn dispersion_table(families: &[(Motion, Dispersion)]) -> String {
    if is_single(families) {
        return single::dispersion_table(&families[0].1);
    }
    families
        .iter()
        .map(|(motion, d)| {
            format!(
                "== {} family ({}) ==\n{}",
                motion.as_str(),
                motion_caption(*motion),
                single::dispersion_table(d)
            )
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Dispersion plot of every family: `Re(lambda)` and decay [dB/m] of both waves, one pair of
/// panels per family (the families' curves lie close together and would hide each other).
pub fn dispersion_figure(families: &[(Motion, Dispersion)], title: &str) -> Figure {
    if is_single(families) {
        return single::dispersion_figure(&families[0].1, title);
    }
    let mut panels = Vec::new();
    for (motion, d) in families {
        let one = single::dispersion_figure(d, &format!("{title}, {} family", motion.as_str()));
        panels.extend(one.panels);
    }
    let mut fig = Figure::new(panels);
    fig.panel_height = 340;
    fig
}

/// The bands plot: the dispersion of every family ([`dispersion_figure`]) with each family's
/// stop bands shaded and its band edges marked (dashed lines), from `bands` (in the order of
/// `families`).
pub fn bands_figure(
    families: &[(Motion, Dispersion)],
    bands: &[(Motion, Bands)],
    title: &str,
) -> Figure {
    let mut fig = dispersion_figure(families, title);
    let per_family = if is_single(families) {
        fig.panels.len().max(1)
    } else {
        2
    };
    for (k, panel) in fig.panels.iter_mut().enumerate() {
        let Some((_, b)) = bands.get(k / per_family) else {
            continue;
        };
        panel
            .series
            .push(Series::spans("stop band", &b.stopping_bands_hz).with_colour(1));
        panel.series.push(
            Series::verticals(
                "band edge",
                b.band_edges.iter().map(|e| e.frequency_hz).collect(),
            )
            .with_colour(3),
        );
    }
    fig
}

/// Wave shapes of every family: one rail, the shape itself; two rails,
/// `{"families": [{"motion", <shape>}, ...]}`. In the antisymmetric family the left rail moves
/// as shown and the right rail opposite; the sleeper values are the seat under the rail,
/// `a theta` (`a = l_P / 2`).
pub fn wave_json(families: &[(Motion, WaveShape)]) -> Value {
    if is_single(families) {
        return serde_json::to_value(&families[0].1).unwrap_or(Value::Null);
    }
    let list: Vec<Value> = families
        .iter()
        .map(|(motion, shape)| {
            let mut v = serde_json::to_value(shape).unwrap_or(Value::Null);
            v["motion"] = json!(motion.as_str());
            v
        })
        .collect();
    json!({ "families": list })
}

/// The receptance document: one rail, exactly [`single::receptance_json`] of the one-rail
/// sweep; two rails, the same keys plus `rail_load`, `other_rail`, `sleeper_bounce` [m/N] and
/// `sleeper_roll` [rad/N] (roll positive when the left seat moves down).
pub fn receptance_json(r: &TrackReceptanceSweep, force_x: f64, response_x: f64) -> Value {
    let one_rail = crate::floquet::ReceptanceSweep {
        frequency_hz: r.frequency_hz.clone(),
        rail: r.rail.clone(),
        sleeper: r.sleeper.clone(),
    };
    let mut v = single::receptance_json(&one_rail, force_x, response_x);
    let pair = |c: &[C64]| json!({"re": re(c), "im": im(c)});
    if let (Some(other), Some(bounce), Some(roll)) =
        (&r.other_rail, &r.sleeper_bounce, &r.sleeper_roll)
    {
        v["rail_load"] = json!(r.load.as_str());
        v["other_rail"] = pair(other);
        v["sleeper_bounce"] = pair(bounce);
        v["sleeper_roll"] = pair(roll);
        v["sleeper_roll_units"] = json!("rad/N, positive when the left seat moves down");
        v["keys"] = json!({
            "rail": "the loaded (left) rail at response_x_m",
            "other_rail": "the right rail at response_x_m",
            "sleeper": "the seat under the loaded rail",
            "sleeper_bounce": "bounce of the sleeper (mean of its seats)",
            "sleeper_roll": "roll of the sleeper",
        });
    }
    v
}

/// The JSON of `trackdyn receptance` (and of the runs of a receptance sweep):
/// [`receptance_json`] and `sleeper_x_m`, the position of the sleeper whose response is given
/// [m].
pub fn receptance_document(
    r: &TrackReceptanceSweep,
    force_x: f64,
    response_x: f64,
    sleeper_x: f64,
) -> Value {
    let mut json = receptance_json(r, force_x, response_x);
    json["sleeper_x_m"] = json!(sleeper_x);
    json
}

/// Text table: one rail, [`single::receptance_table`]; two rails, |H| and phase of the loaded
/// and the other rail, the dynamic stiffness of the loaded rail, the seat under it, the bounce
/// and the roll.
pub fn receptance_table(r: &TrackReceptanceSweep) -> String {
    let (Some(other), Some(bounce), Some(roll)) =
        (&r.other_rail, &r.sleeper_bounce, &r.sleeper_roll)
    else {
        return single::receptance_table(&crate::floquet::ReceptanceSweep {
            frequency_hz: r.frequency_hz.clone(),
            rail: r.rail.clone(),
            sleeper: r.sleeper.clone(),
        });
    };
    let mut s = format!(
        "{:>10}  {:>12} {:>9} {:>12}  {:>12} {:>9}  {:>12} {:>12} {:>12}\n",
        "f [Hz]",
        "|H| [m/N]",
        "ph [deg]",
        "1/|H| [N/m]",
        "|H o| [m/N]",
        "ph [deg]",
        "|Hs| [m/N]",
        "|z| [m/N]",
        "|th| [rad/N]"
    );
    for (i, f) in r.frequency_hz.iter().enumerate() {
        let (h, o) = (r.rail[i], other[i]);
        s += &format!(
            "{:>10.2}  {:>12.4e} {:>9.2} {:>12.4e}  {:>12.4e} {:>9.2}  {:>12.4e} {:>12.4e} {:>12.4e}\n",
            f,
            h.norm(),
            h.arg().to_degrees(),
            1.0 / h.norm(),
            o.norm(),
            o.arg().to_degrees(),
            r.sleeper[i].norm(),
            bounce[i].norm(),
            roll[i].norm(),
        );
    }
    s += &format!(
        "(H: loaded rail, force {}; H o: other rail; Hs: seat under the loaded rail; \
         z: sleeper bounce; th: sleeper roll)\n",
        r.load.phrase(),
    );
    s
}

/// Receptance plots: one rail, [`single::receptance_figure`]; two rails, |H| and phase of the
/// loaded and the other rail, the seat and the bounce, the dynamic stiffness of the loaded
/// rail, and the roll; magnitudes and frequency axis as `scale` says.
pub fn receptance_figure(
    r: &TrackReceptanceSweep,
    title: &str,
    scale: single::ReceptanceScale,
) -> Figure {
    let one_rail = crate::floquet::ReceptanceSweep {
        frequency_hz: r.frequency_hz.clone(),
        rail: r.rail.clone(),
        sleeper: r.sleeper.clone(),
    };
    let mut fig = single::receptance_figure(&one_rail, title, scale);
    let (Some(other), Some(bounce), Some(roll)) =
        (&r.other_rail, &r.sleeper_bounce, &r.sleeper_roll)
    else {
        return fig;
    };
    let f = &r.frequency_hz;
    let log_abs = |v: &[C64]| v.iter().map(|c| scale.magnitude(*c)).collect::<Vec<_>>();
    fig.panels[0].series = vec![
        Series::line("loaded rail", f.clone(), log_abs(&r.rail)),
        Series::line("other rail", f.clone(), log_abs(other)),
        Series::line("seat under the loaded rail", f.clone(), log_abs(&r.sleeper)),
        Series::line("sleeper bounce", f.clone(), log_abs(bounce)),
    ];
    fig.panels[1].series = vec![
        Series::line(
            "loaded rail",
            f.clone(),
            single::unwrapped_phase_deg(&r.rail),
        ),
        Series::line("other rail", f.clone(), single::unwrapped_phase_deg(other)),
    ];
    fig.panels[2].series[0].label = "loaded rail".into();
    fig.panels.push(Panel {
        title: format!("{title}: sleeper roll"),
        x_label: "frequency [Hz]".into(),
        y_label: scale.magnitude_label("roll / F", "rad/N"),
        series: vec![Series::line("sleeper roll", f.clone(), log_abs(roll))],
        y_range: None,
    });
    fig
}
