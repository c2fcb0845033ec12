//! Validation: the paper's numbers (from `validation/paper.toml`, compiled in) and the
//! cross-checks between the solvers. Each check yields a [`CheckRow`]: what was expected, what
//! was computed, the deviation, the fixed tolerance and whether it passed.

pub mod cross;
pub mod floquet_two_rails;
pub mod moving;
pub mod pad_width;
pub mod pads;
pub mod pads_time;
pub mod two_rails_fe;
pub mod vehicle;

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::floquet::{self, Phase};
use crate::track::{PeriodicRail, Track};

/// The paper checks file, compiled in.
pub const PAPER_CHECKS_TOML: &str = include_str!("../../validation/paper.toml");

/// One row of the validation table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CheckRow {
    /// What is checked.
    pub name: String,
    /// The expected value, as text with unit.
    pub expected: String,
    /// The computed value, as text with unit.
    pub computed: String,
    /// Deviation (computed - expected) as text with unit.
    pub deviation: String,
    /// Tolerance as text with unit.
    pub tolerance: String,
    /// Whether the check passed.
    pub passed: bool,
    /// Why the tolerance is what it is, and any remark (paper value, misprint, where it failed).
    pub note: String,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PaperFile {
    check: Vec<PaperCheck>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
enum Expected {
    Value(f64),
    ClosedForm(String),
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct PaperCheck {
    name: String,
    kind: String,
    paper_hz: f64,
    expected: Expected,
    tolerance_hz: f64,
    sleeper_vs_rail: Option<String>,
    adjacent_rail_points: Option<String>,
    rail_node_at_sleeper: Option<bool>,
    reason: String,
}

/// Upper frequency of the band computation for the paper checks [Hz].
pub const PAPER_BANDS_TO_HZ: f64 = 5700.0;

/// Runs every check of `validation/paper.toml` on `track` (the Table 1 track).
pub fn paper_checks(track: &Track) -> Result<Vec<CheckRow>> {
    band_checks(
        PAPER_CHECKS_TOML,
        "validation/paper.toml",
        &track.periodic_rail(),
    )
}

/// Runs every check of a checks file (the format of `validation/paper.toml`, text `checks`,
/// named `file` in messages) on the one-rail periodic problem `problem` (a one-rail track, or
/// one family of a two-rail track).
pub fn band_checks(checks: &str, file: &str, problem: &PeriodicRail) -> Result<Vec<CheckRow>> {
    let parsed: PaperFile = toml::from_str(checks).map_err(|e| Error::Parse {
        path: file.into(),
        message: e.to_string(),
    })?;
    let bands = floquet::bands(problem, PAPER_BANDS_TO_HZ)?;
    let pinned = problem.rail.euler_pinned_pinned_hz(problem.spacing);
    let mut rows = Vec::new();
    for check in &parsed.check {
        let expected = match &check.expected {
            Expected::Value(v) => *v,
            Expected::ClosedForm(name) => match name.as_str() {
                "pinned-pinned-1" => pinned,
                "pinned-pinned-2" => 4.0 * pinned,
                other => {
                    return Err(Error::invalid(
                        &format!("{file}: expected"),
                        other,
                        "a number or one of pinned-pinned-1, pinned-pinned-2",
                    ))
                }
            },
        };
        let mut expected_text = match &check.expected {
            Expected::Value(v) => format!("{v:.2} Hz"),
            Expected::ClosedForm(name) => format!("{expected:.2} Hz ({name})"),
        };
        if (check.paper_hz - expected).abs() > 1e-9 {
            expected_text += &format!(", paper {:.1} Hz", check.paper_hz);
        }
        let mut note = format!("paper: {:.1} Hz; {}", check.paper_hz, check.reason);
        let (computed, mut passed) = match check.kind.as_str() {
            "band-edge" => {
                let edge = bands
                    .band_edges
                    .iter()
                    .min_by(|a, b| {
                        (a.frequency_hz - expected)
                            .abs()
                            .total_cmp(&(b.frequency_hz - expected).abs())
                    })
                    .ok_or_else(|| Error::Numerical("no band edge found".into()))?;
                let mut ok = (edge.frequency_hz - expected).abs() <= check.tolerance_hz;
                let mut mode = Vec::new();
                let phase_matches = |want: &Option<String>, got: Phase| {
                    want.as_ref().map_or(true, |w| w == got.as_str())
                };
                if let Some(w) = &check.sleeper_vs_rail {
                    mode.push(format!(
                        "sleeper/rail {} (want {w})",
                        edge.sleeper_vs_rail.as_str()
                    ));
                    ok &= phase_matches(&check.sleeper_vs_rail, edge.sleeper_vs_rail);
                }
                if let Some(w) = &check.adjacent_rail_points {
                    mode.push(format!(
                        "neighbours {} (want {w})",
                        edge.adjacent_rail_points.as_str()
                    ));
                    ok &= phase_matches(&check.adjacent_rail_points, edge.adjacent_rail_points);
                }
                if let Some(w) = check.rail_node_at_sleeper {
                    mode.push(format!(
                        "rail node at sleeper {} (want {w})",
                        edge.rail_node_at_sleeper
                    ));
                    ok &= edge.rail_node_at_sleeper == w;
                }
                if !mode.is_empty() {
                    note = format!("{}; {note}", mode.join(", "));
                }
                (edge.frequency_hz, ok)
            }
            "sleeper-resonance" => {
                let f = sleeper_resonance_by_root_finding(problem)?;
                (f, (f - expected).abs() <= check.tolerance_hz)
            }
            other => {
                return Err(Error::invalid(
                    &format!("{file}: kind"),
                    other,
                    "band-edge or sleeper-resonance",
                ))
            }
        };
        if !computed.is_finite() {
            passed = false;
        }
        rows.push(CheckRow {
            name: check.name.clone(),
            expected: expected_text,
            computed: format!("{computed:.2} Hz"),
            deviation: format!("{:+.3} Hz", computed - expected),
            tolerance: format!("{} Hz", check.tolerance_hz),
            passed,
            note,
        });
    }
    Ok(rows)
}

/// The frequency [Hz] where the denominator of the undamped `Delta(w)` vanishes, by bisection
/// on `(0, 10 kHz)`.
fn sleeper_resonance_by_root_finding(problem: &PeriodicRail) -> Result<f64> {
    let support = problem.undamped().support;
    let g = |f: f64| {
        support
            .stiffness_fraction(2.0 * std::f64::consts::PI * f)
            .1
            .re
    };
    let (mut a, mut b) = (0.0, 1e4);
    if g(a).signum() == g(b).signum() {
        return Err(Error::Numerical("Delta has no pole below 10 kHz".into()));
    }
    while b - a > 1e-9 {
        let m = 0.5 * (a + b);
        if g(m).signum() == g(a).signum() {
            a = m;
        } else {
            b = m;
        }
    }
    Ok(0.5 * (a + b))
}
