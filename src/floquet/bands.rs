//! Passing and stopping bands of the undamped track, band edges found by root finding, and the
//! classification of band-edge modes (the paper's Tables 2 and 3).
//!
//! Bands are a property of the undamped structure (with damping every wave attenuates and no
//! edge is sharp), so they are computed for [`Track::undamped`]. A wave propagates where a root
//! `c = cos(lambda l)` of the dispersion quadratic is real with `|c| <= 1`. The edges are the
//! zeros of three real functions of frequency: the quadratic at `c = 1` (`lambda l = 0`, adjacent
//! cells in phase), at `c = -1` (`lambda l = pi`, out of phase), and its discriminant (two real
//! roots merging into a complex pair). Each is multiplied by the denominator of `Delta(w)` (by
//! its square for the discriminant), which removes the pole of `Delta` at the sleeper's
//! resonance (277.2 Hz) so that a sign change is always a zero. The functions are sampled on a
//! fine grid; each sign change is refined by bisection to 1e-7 Hz.

use num_complex::Complex64 as C64;

use super::cell::Cell;
use super::waves::null_vector;
use crate::error::{Error, Result};
use crate::track::PeriodicRail;

/// Default upper end of a band search [Hz]: above the paper's Table 2, whose last edge is
/// 5690.0 Hz.
pub const DEFAULT_BANDS_TO_HZ: f64 = 6000.0;

/// Grid step of the sign-change scan [Hz].
const SCAN_STEP_HZ: f64 = 0.25;
/// Band edges are refined to this width [Hz].
const EDGE_TOLERANCE_HZ: f64 = 1e-7;

/// Phase relation of two points of a mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Phase {
    /// Same sign.
    InPhase,
    /// Opposite sign.
    OutOfPhase,
}

impl Phase {
    /// `"in-phase"`, `"out-of-phase"` or `"neither"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Phase::InPhase => "in-phase",
            Phase::OutOfPhase => "out-of-phase",
        }
    }
}

/// A band edge and its mode.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BandEdge {
    /// Frequency of the edge [Hz].
    pub frequency_hz: f64,
    /// The sleeper vs the rail point above it.
    pub sleeper_vs_rail: Phase,
    /// Rail points above adjacent sleepers: in phase when the phase lag `Re(lambda) l` between
    /// them is below 90 degrees (`exp(i lambda l) = +1` exactly at an edge where a root
    /// `cos(lambda l)` reaches 1), out of phase above (`-1` exactly where it reaches -1).
    pub adjacent_rail_points: Phase,
    /// Phase lag `Re(lambda) l` between rail points above adjacent sleepers [degrees]: 0 or 180
    /// where a root reaches +-1; in between where two real roots merge into a complex pair
    /// (then the lag of the double root).
    pub adjacent_phase_deg: f64,
    /// True when the rail point above the sleeper is a node of the mode (a pinned-pinned mode,
    /// e.g. 1422.4 Hz): the sleeper then stays at rest too, and `sleeper_vs_rail` is the sign
    /// of the support's transmissibility.
    pub rail_node_at_sleeper: bool,
    /// True when the edge opens a passing band (going up in frequency).
    pub opens_passing_band: bool,
}

/// Bands over `[0, to]` Hz. The last band is cut by the range: it is listed as ending at
/// `to_hz`, but it goes on above (see [`Bands::is_open`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Bands {
    /// Passing bands `[lo, hi]` [Hz].
    pub passing_bands_hz: Vec<[f64; 2]>,
    /// Stopping bands `[lo, hi]` [Hz].
    pub stopping_bands_hz: Vec<[f64; 2]>,
    /// Edges between them, ascending.
    pub band_edges: Vec<BandEdge>,
    /// Upper end of the search [Hz].
    pub to_hz: f64,
}

impl Bands {
    /// True when `band` (one of the lists) is cut by the range: its upper end is the end of
    /// the search, not a band edge, and the band goes on above `to_hz`.
    pub fn is_open(&self, band: &[f64; 2]) -> bool {
        band[1] == self.to_hz && !self.band_edges.iter().any(|e| e.frequency_hz == band[1])
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum EdgeKind {
    InPhase,
    OutOfPhase,
    Complex,
}

/// The three pole-free edge functions at `frequency_hz`: `D P(1)`, `D P(-1)`, `D^2 disc`.
fn edge_functions(problem: &PeriodicRail, frequency_hz: f64) -> [f64; 3] {
    let cell = Cell::new(problem, frequency_hz);
    let f = &cell.span;
    let alpha0 = f.trace();
    let alpha1 = f[(0, 3)];
    let eps0 = super::cell::principal_minor_sum(f);
    let mut eps1 = C64::new(0.0, 0.0);
    for j in 1..4 {
        eps1 += f[(0, 3)] * f[(j, j)] - f[(0, j)] * f[(j, 3)];
    }
    let (numerator, denominator) = cell.support_fraction;
    let n = numerator * cell.spacing.powi(3) / cell.bending_stiffness;
    let d = denominator;
    // D P(c) = D (c^2 - alpha0 c / 2 + (eps0 - 2)/4) + N (-alpha1 c / 2 + eps1 / 4)
    let p = |c: f64| {
        (d * (c * c - alpha0 * c / 2.0 + (eps0 - 2.0) / 4.0) + n * (-alpha1 * c / 2.0 + eps1 / 4.0))
            .re
    };
    let b = d * alpha0 + n * alpha1;
    let disc = (b * b / 16.0 - d * (d * (eps0 - 2.0) + n * eps1) / 4.0).re;
    [p(1.0), p(-1.0), disc]
}

/// True when a wave propagates in the undamped `track` at `frequency_hz`.
pub fn is_passing(problem: &PeriodicRail, frequency_hz: f64) -> bool {
    Cell::new(problem, frequency_hz)
        .cos_lambda_l()
        .iter()
        .any(|c| c.im.abs() <= 1e-9 * (1.0 + c.norm()) && c.re.abs() <= 1.0)
}

/// Passing and stopping bands of the undamped `track` from 0 to `to_hz` [Hz], with band edges
/// refined by bisection and their modes classified.
pub fn bands(problem: &PeriodicRail, to_hz: f64) -> Result<Bands> {
    bands_between(problem, 0.0, to_hz)
}

/// Passing and stopping bands of the undamped `track` from `from_hz` to `to_hz` [Hz] (the
/// first band starts at `from_hz`): for a pad law known only from some frequency up (a
/// measured table). The pad's storage stiffness `Re k*(w)` is used at each frequency.
pub fn bands_between(problem: &PeriodicRail, from_hz: f64, to_hz: f64) -> Result<Bands> {
    problem.support.pad.require_point("the band structure")?;
    if !(to_hz.is_finite() && to_hz > 0.0 && to_hz <= 1e5) {
        return Err(Error::invalid(
            "to",
            to_hz,
            "must be a frequency in (0, 1e5] [Hz]",
        ));
    }
    if !(from_hz.is_finite() && from_hz >= 0.0 && from_hz < to_hz) {
        return Err(Error::invalid(
            "from",
            from_hz,
            &format!("must be a frequency in [0, {to_hz}) [Hz]"),
        ));
    }
    let track = problem.undamped();
    let pad = &track.support.pad;
    pad.check_frequency(if from_hz > 0.0 {
        from_hz
    } else {
        SCAN_STEP_HZ.min(to_hz)
    })?;
    pad.check_frequency(to_hz)?;
    let steps = ((to_hz - from_hz) / SCAN_STEP_HZ).ceil() as usize;
    let grid: Vec<f64> = (0..=steps)
        .map(|k| (from_hz + k as f64 * SCAN_STEP_HZ).min(to_hz))
        .collect();
    let values: Vec<[f64; 3]> = grid.iter().map(|&f| edge_functions(&track, f)).collect();
    let mut candidates: Vec<(f64, EdgeKind)> = Vec::new();
    for k in 0..steps {
        for (which, kind) in [EdgeKind::InPhase, EdgeKind::OutOfPhase, EdgeKind::Complex]
            .into_iter()
            .enumerate()
        {
            let (a, b) = (values[k][which], values[k + 1][which]);
            if a == 0.0 || a.signum() != b.signum() {
                let root = bisect(|f| edge_functions(&track, f)[which], grid[k], grid[k + 1]);
                candidates.push((root, kind));
            }
        }
    }
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Keep the candidates where the passing state changes.
    let mut edges = Vec::new();
    let mut state = is_passing(&track, from_hz);
    let mut lo = from_hz;
    let (mut passing, mut stopping) = (Vec::new(), Vec::new());
    for (i, &(f, kind)) in candidates.iter().enumerate() {
        let next = candidates.get(i + 1).map_or(to_hz, |c| c.0);
        if next - f <= 0.0 {
            continue;
        }
        let after = is_passing(&track, 0.5 * (f + next));
        if after != state {
            if f > lo {
                if state { &mut passing } else { &mut stopping }.push([lo, f]);
            }
            edges.push(classify(&track, f, kind, after));
            lo = f;
            state = after;
        }
    }
    if to_hz > lo {
        if state { &mut passing } else { &mut stopping }.push([lo, to_hz]);
    }
    Ok(Bands {
        passing_bands_hz: passing,
        stopping_bands_hz: stopping,
        band_edges: edges,
        to_hz,
    })
}

/// Bisection of a sign change of `g` in `[a, b]` to [`EDGE_TOLERANCE_HZ`].
fn bisect(g: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let mut ga = g(a);
    if ga == 0.0 {
        return a;
    }
    while b - a > EDGE_TOLERANCE_HZ {
        let m = 0.5 * (a + b);
        let gm = g(m);
        if gm == 0.0 {
            return m;
        }
        if gm.signum() == ga.signum() {
            a = m;
            ga = gm;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Classifies the mode at a band edge from its eigenvector (Table 3).
fn classify(
    track: &PeriodicRail,
    frequency_hz: f64,
    kind: EdgeKind,
    opens_passing_band: bool,
) -> BandEdge {
    let cell = Cell::new(track, frequency_hz);
    let z = match kind {
        EdgeKind::InPhase => C64::new(1.0, 0.0),
        EdgeKind::OutOfPhase => C64::new(-1.0, 0.0),
        EdgeKind::Complex => {
            // The double root c of the dispersion quadratic: z = exp(i acos c).
            let c = cell.cos_lambda_l();
            let double = (0.5 * (c[0] + c[1]).re).clamp(-1.0, 1.0);
            C64::from_polar(1.0, double.acos())
        }
    };
    let adjacent = if z.re >= 0.0 {
        Phase::InPhase
    } else {
        Phase::OutOfPhase
    };
    let mode = null_vector(&(cell.transfer - super::beam::Mat4::identity() * z));
    // Largest rail displacement along the span, to judge whether the sleeper point is a node.
    let after_support = cell.across_support(&mode);
    let span_max = (1..16)
        .map(|k| (cell.field.matrix(cell.spacing * k as f64 / 16.0) * after_support)[0].norm())
        .fold(0.0f64, f64::max);
    let rail_node_at_sleeper = mode[0].norm() < 1e-6 * span_max;
    // In the mode the sleeper moves u = T(w) w_rail with the support's transmissibility T
    // (real for the undamped track): its sign is the phase of sleeper vs rail, defined even
    // when the rail point is a node.
    let transmissibility = cell.transmissibility;
    let sleeper_vs_rail = if transmissibility.re >= 0.0 {
        Phase::InPhase
    } else {
        Phase::OutOfPhase
    };
    BandEdge {
        frequency_hz,
        sleeper_vs_rail,
        adjacent_rail_points: adjacent,
        adjacent_phase_deg: z.arg().abs().to_degrees(),
        rail_node_at_sleeper,
        opens_passing_band,
    }
}
