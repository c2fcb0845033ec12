//! The plot of a run's per-sleeper envelopes along the track (`NAME_envelopes.png`, `.svg`): the
//! largest and smallest pad and ballast force and sleeper displacement of every sleeper over
//! the run, and, where the supports vary, the ballast and pad stiffness of each sleeper.

use std::path::{Path, PathBuf};

use hdf5::File;

use crate::error::{Error, Result};
use crate::output::plot::{write_figure, Figure, Panel, Series};

/// Stem of the envelope figure.
pub const ENVELOPE_STEM: &str = "envelopes";

/// The per-sleeper part of a result file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EnvelopeData {
    /// Sleeper positions [m].
    pub x: Vec<f64>,
    /// (name, values) of every dataset in `/envelopes` (N or m).
    pub envelopes: Vec<(String, Vec<f64>)>,
    /// (name, values) of every dataset in `/supports` (N/m, N s/m, kg).
    pub supports: Vec<(String, Vec<f64>)>,
    /// Rails of the run: 1, or 2 (the ballast force is then the whole sleeper's, the pad
    /// envelope covers both pads of a sleeper).
    pub rails: usize,
}

impl EnvelopeData {
    /// The values of `/envelopes/name` (empty when absent).
    pub fn envelope(&self, name: &str) -> &[f64] {
        self.envelopes
            .iter()
            .find(|(n, _)| n == name)
            .map_or(&[][..], |(_, v)| v)
    }

    /// The values of `/supports/name` (empty when absent).
    pub fn support(&self, name: &str) -> &[f64] {
        self.supports
            .iter()
            .find(|(n, _)| n == name)
            .map_or(&[][..], |(_, v)| v)
    }
}

/// Reads `/envelopes` and `/supports` of the result file `path`; `None` for a file written
/// without them.
pub fn read_envelopes(path: &Path) -> Result<Option<EnvelopeData>> {
    let err = |what: &str, e: hdf5::Error| {
        Error::Output(format!("HDF5: {}: {what}: {e}", path.display()))
    };
    let file = File::open(path).map_err(|e| err("open", e))?;
    if file.group("envelopes").is_err() {
        return Ok(None);
    }
    let read_group = |name: &str| -> Result<Vec<(String, Vec<f64>)>> {
        let g = file.group(name).map_err(|e| err(name, e))?;
        let mut out = Vec::new();
        for member in g.member_names().map_err(|e| err(name, e))? {
            if let Ok(set) = g.dataset(&member) {
                let v: Vec<f64> = set.read_raw().map_err(|e| err(&member, e))?;
                out.push((member, v));
            }
        }
        Ok(out)
    };
    let envelopes = read_group("envelopes")?;
    let supports = read_group("supports")?;
    let x = envelopes
        .iter()
        .find(|(n, _)| n == "x_sleeper")
        .map(|(_, v)| v.clone())
        .unwrap_or_default();
    // A two-rail file's probe rail quantities are rows x probes x 2 (issue 8's layout).
    let rails = match file.dataset("probes/rail_displacement") {
        Ok(set) if set.ndim() == 3 => 2,
        _ => 1,
    };
    Ok(Some(EnvelopeData {
        x,
        envelopes,
        supports,
        rails,
    }))
}

/// The envelope figure of `data`.
pub fn envelope_figure(data: &EnvelopeData) -> Figure {
    let scaled = |v: &[f64], f: f64| v.iter().map(|x| x * f).collect::<Vec<_>>();
    let x = &data.x;
    let pair = |max: &str, min: &str, f: f64, what: &str| {
        vec![
            Series::line(
                format!("largest {what}"),
                x.clone(),
                scaled(data.envelope(max), f),
            )
            .with_colour(0),
            Series::line(
                format!("smallest {what}"),
                x.clone(),
                scaled(data.envelope(min), f),
            )
            .with_colour(1),
        ]
    };
    let two_rails = data.rails == 2;
    let mut panels = vec![
        Panel {
            title: if two_rails {
                "rail-seat (pad) force of each sleeper over the run, both pads (compression \
                 positive)"
            } else {
                "rail-seat (pad) force of each sleeper over the run (compression positive)"
            }
            .into(),
            x_label: "x [m]".into(),
            y_label: "pad force [kN]".into(),
            series: pair("pad_force_max", "pad_force_min", 1e-3, "pad force"),
            y_range: None,
        },
        Panel {
            title: if two_rails {
                "ballast force under each sleeper (whole sleeper) over the run"
            } else {
                "ballast force under each sleeper (per rail) over the run"
            }
            .into(),
            x_label: "x [m]".into(),
            y_label: "ballast force [kN]".into(),
            series: pair(
                "ballast_force_max",
                "ballast_force_min",
                1e-3,
                "ballast force",
            ),
            y_range: None,
        },
        Panel {
            title: if two_rails {
                "sleeper bounce over the run (down positive)"
            } else {
                "sleeper displacement over the run (down positive)"
            }
            .into(),
            x_label: "x [m]".into(),
            y_label: "displacement [mm]".into(),
            series: pair(
                "sleeper_displacement_max",
                "sleeper_displacement_min",
                1e3,
                "displacement",
            ),
            y_range: None,
        },
    ];
    let kb = data.support("ballast_stiffness");
    let kp = data.support("pad_stiffness");
    let varies = |v: &[f64]| v.iter().any(|&a| a != v[0]);
    if (!kb.is_empty() && varies(kb)) || (!kp.is_empty() && varies(kp)) {
        panels.push(Panel {
            title: "support stiffness of each sleeper (zones and variation)".into(),
            x_label: "x [m]".into(),
            y_label: "stiffness [MN/m]".into(),
            series: vec![
                Series::line_markers("ballast (whole sleeper)", x.clone(), scaled(kb, 1e-6)),
                Series::line_markers("pad (rail seat)", x.clone(), scaled(kp, 1e-6)),
            ],
            y_range: None,
        });
    }
    let mut fig = Figure::new(panels);
    fig.panel_height = 320;
    fig
}

/// Writes `NAME_envelopes.png` and `.svg` (`name`: the run's plot name) of the result file
/// `path` into `dir` when the file has
/// envelopes; returns the files written.
pub fn plot_envelopes(path: &Path, dir: &Path, name: &str, force: bool) -> Result<Vec<PathBuf>> {
    match read_envelopes(path)? {
        Some(data) if !data.x.is_empty() => write_figure(
            &envelope_figure(&data),
            dir,
            &format!("{name}_{ENVELOPE_STEM}"),
            force,
        ),
        _ => Ok(Vec::new()),
    }
}
