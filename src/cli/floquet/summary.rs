//! The short summary `trackdyn receptance` prints on the terminal (the full table with
//! `--table`, the numbers with `--json`): the static stiffness, then the peaks (resonances)
//! and anti-resonances of the rail receptance with their levels.
//!
//! Peaks and anti-resonances are the local maxima and minima of `|H|` on the computed grid
//! (interior points only: a grid end is not an extremum); each is refined by the vertex of the
//! parabola through it and its two neighbours in `20 log10 |H|` (dB re 1 m/N), a cheap fit
//! that is exact for a level that is locally quadratic in frequency. The refinement moves the
//! frequency by at most one grid step (it stays between the neighbours).

use trackdyn::floquet::TrackReceptanceSweep;

/// Most peaks, and most anti-resonances, listed (the lowest in frequency).
pub const MAX_LISTED: usize = 12;

/// A local extremum of `|H|`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Extremum {
    /// Index of the grid point [-].
    pub index: usize,
    /// Refined frequency [Hz].
    pub frequency_hz: f64,
    /// Refined level, `20 log10 |H|` [dB re 1 m/N].
    pub level_db: f64,
}

impl Extremum {
    /// Refined magnitude `|H|` [m/N].
    pub fn magnitude(&self) -> f64 {
        10f64.powf(self.level_db / 20.0)
    }
}

/// `20 log10 |h|` [dB re 1 m/N] of a magnitude `h` [m/N].
pub fn decibels(h: f64) -> f64 {
    20.0 * h.log10()
}

/// The local maxima (`peaks = true`) or minima of `magnitude` [m/N] over `frequency_hz`
/// [Hz], each refined by a parabola in dB (module docs). A plateau (equal neighbours) counts
/// once, at its first point.
pub fn local_extrema(frequency_hz: &[f64], magnitude: &[f64], peaks: bool) -> Vec<Extremum> {
    let sign = if peaks { 1.0 } else { -1.0 };
    let level: Vec<f64> = magnitude.iter().map(|&h| sign * decibels(h)).collect();
    let mut out = Vec::new();
    for i in 1..level.len().saturating_sub(1) {
        let (a, b, c) = (level[i - 1], level[i], level[i + 1]);
        if !(b > a && b >= c && b.is_finite()) {
            continue;
        }
        let (f0, f1, f2) = (frequency_hz[i - 1], frequency_hz[i], frequency_hz[i + 1]);
        let (frequency, value) = parabola_vertex((f0, a), (f1, b), (f2, c));
        out.push(Extremum {
            index: i,
            frequency_hz: frequency,
            level_db: sign * value,
        });
    }
    out
}

/// Vertex (x, y) of the parabola through three points with `x0 < x1 < x2` and `y1` the
/// largest; the middle point when the three are collinear (or the vertex falls outside
/// `[x0, x2]`).
fn parabola_vertex(p0: (f64, f64), p1: (f64, f64), p2: (f64, f64)) -> (f64, f64) {
    let ((x0, y0), (x1, y1), (x2, y2)) = (p0, p1, p2);
    // Newton's form y = y0 + s0 (x - x0) + c (x - x0)(x - x1), about x1:
    // y = y1 + b (x - x1) + c (x - x1)^2 with b = s0 + c (x1 - x0).
    let s0 = (y1 - y0) / (x1 - x0);
    let s1 = (y2 - y1) / (x2 - x1);
    let curvature = (s1 - s0) / (x2 - x0);
    if curvature.is_nan() || curvature >= 0.0 {
        return (x1, y1);
    }
    let b = s0 + curvature * (x1 - x0);
    let dx = -b / (2.0 * curvature);
    let x = x1 + dx;
    if !(x0..=x2).contains(&x) {
        return (x1, y1);
    }
    (x, y1 + b * dx + curvature * dx * dx)
}

/// Formats the rows of `extrema` (at most [`MAX_LISTED`]).
fn rows(extrema: &[Extremum]) -> String {
    let mut s = format!(
        "  {:>10}  {:>18}  {:>12}  {:>14}\n",
        "f [Hz]", "|H| [dB re 1 m/N]", "|H| [m/N]", "1/|H| [N/m]"
    );
    for e in extrema.iter().take(MAX_LISTED) {
        s += &format!(
            "  {:>10.1}  {:>18.2}  {:>12.4e}  {:>14.4e}\n",
            e.frequency_hz,
            e.level_db,
            e.magnitude(),
            1.0 / e.magnitude()
        );
    }
    if extrema.len() > MAX_LISTED {
        s += &format!("  ... and {} more (--table)\n", extrema.len() - MAX_LISTED);
    }
    s
}

/// The summary of the rail receptance `sweep` (the loaded rail on two rails); `static_h` is
/// the rail receptance at 0 Hz [m/N] (`Err`: why it is not available); `what` says which
/// receptance it is (force and response positions).
pub fn receptance_summary(
    sweep: &TrackReceptanceSweep,
    static_h: Result<f64, String>,
    what: &str,
) -> String {
    let f = &sweep.frequency_hz;
    let magnitude: Vec<f64> = sweep.rail.iter().map(|h| h.norm()).collect();
    let mut s = format!(
        "{what}: {} frequencies from {} to {} Hz\n",
        f.len(),
        f.first().copied().unwrap_or(f64::NAN),
        f.last().copied().unwrap_or(f64::NAN)
    );
    s += &match static_h {
        Ok(h) => format!(
            "static stiffness {:.4e} N/m (receptance at 0 Hz {:.4e} m/N, {:.2} dB re 1 m/N)\n",
            1.0 / h.abs(),
            h.abs(),
            decibels(h.abs())
        ),
        Err(why) => format!("static stiffness: not available ({why})\n"),
    };
    let peaks = local_extrema(f, &magnitude, true);
    let dips = local_extrema(f, &magnitude, false);
    let refined = "refined by a parabola through three grid points in dB";
    if peaks.is_empty() {
        s += "peaks: none inside the range (no local maximum of |H| on the grid)\n";
    } else {
        s += &format!("peaks (local maxima of |H| on the grid, {refined}):\n");
        s += &rows(&peaks);
    }
    if dips.is_empty() {
        s += "anti-resonances: none inside the range (no local minimum of |H| on the grid)\n";
    } else {
        s += &format!("anti-resonances (local minima of |H|, {refined}):\n");
        s += &rows(&dips);
    }
    s += "(the full table: --table; every number: --json)\n";
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_parabola_in_db_is_found_exactly_between_grid_points() {
        // |H| whose level is the parabola -160 - (f - 103.3)^2 / 50 dB: the vertex is known.
        let f: Vec<f64> = (0..41).map(|i| 80.0 + i as f64 * 1.5).collect();
        let level = |f: f64| -160.0 - (f - 103.3) * (f - 103.3) / 50.0;
        let h: Vec<f64> = f.iter().map(|&f| 10f64.powf(level(f) / 20.0)).collect();
        let peaks = local_extrema(&f, &h, true);
        assert_eq!(peaks.len(), 1);
        assert!((peaks[0].frequency_hz - 103.3).abs() < 1e-9, "{peaks:?}");
        assert!((peaks[0].level_db + 160.0).abs() < 1e-9, "{peaks:?}");
        assert!(local_extrema(&f, &h, false).is_empty());
        // Inverted: one anti-resonance, same place.
        let inv: Vec<f64> = h.iter().map(|h| 1e-16 / h).collect();
        let dips = local_extrema(&f, &inv, false);
        assert_eq!(dips.len(), 1);
        assert!((dips[0].frequency_hz - 103.3).abs() < 1e-9, "{dips:?}");
    }

    #[test]
    fn grid_ends_are_not_extrema() {
        let f = [1.0, 2.0, 3.0];
        assert!(local_extrema(&f, &[3.0, 2.0, 1.0], true).is_empty());
        assert!(local_extrema(&f, &[1.0, 2.0, 3.0], false).is_empty());
    }
}
