//! Second, independent receptance method: Floquet-Bloch integration over the Brillouin zone.
//!
//! A single force is the superposition over `theta = lambda l` in `[-pi, pi]` of
//! quasi-periodic force combs `F sum_n exp(i theta n) delta(x - x_0 - n l)`. The response to one
//! comb is quasi-periodic, `s(x + l) = z s(x)` with `z = exp(i theta)`, and is found in one cell
//! by solving `(z I - T) y = F(l - x_0) j` for the state `y` just left of the cell's support
//! (`T` the cell matrix, `j` the force jump). The receptance is the zone average
//! `H = (1/2 pi) int z^n w_theta(x) d theta`, evaluated by the midpoint rule, which converges
//! exponentially for a damped track; the number of points is doubled until the result
//! settles. It shares only the field matrix of one span with the wave method of
//! [`super::receptance`] (no eigenvectors, no wave amplitudes).

use nalgebra::Matrix4;
use num_complex::Complex64 as C64;

use super::cell::Cell;
use super::receptance::{check_frequency, check_position, CellPosition};
use crate::error::{Error, Result};
use crate::track::PeriodicRail;

/// Transfer receptance `w(response_x) / F(force_x)` [m/N] by Brillouin-zone integration,
/// converged to relative change `tolerance` between successive doublings of the number of
/// points (starting at 256, at most 2^20).
pub fn transfer_receptance(
    track: &PeriodicRail,
    frequency_hz: f64,
    force_x: f64,
    response_x: f64,
    tolerance: f64,
) -> Result<C64> {
    check_frequency(frequency_hz)?;
    track.support.pad.check_frequency(frequency_hz)?;
    track
        .support
        .pad
        .require_point("the Brillouin-zone receptance")?;
    check_position("force position", force_x)?;
    check_position("response position", response_x)?;
    let cell = Cell::new(track, frequency_hz);
    let l = cell.spacing;
    let force = CellPosition::of(force_x, l);
    let response = CellPosition::of(response_x, l);
    let n = response.cell - force.cell;
    let jump = cell.unit_force_jump();
    let rhs = cell.field.matrix(l - force.local) * jump;
    let to_force = cell.field.matrix(force.local);
    let after_force = cell.field.matrix((response.local - force.local).abs());
    let before_force = cell.field.matrix(response.local);
    let integrand = |theta: f64| -> C64 {
        let z = C64::from_polar(1.0, theta);
        let system = Matrix4::identity() * z - cell.transfer;
        let y = match system.lu().solve(&rhs) {
            Some(y) => y,
            None => return C64::new(f64::NAN, f64::NAN),
        };
        let at_support = cell.across_support(&y);
        let w = if response.local < force.local {
            (before_force * at_support)[0]
        } else {
            (after_force * (to_force * at_support + jump))[0]
        };
        w * z.powi(n as i32)
    };
    let mut points = 256usize;
    let mut previous = midpoint_average(&integrand, points);
    loop {
        points *= 2;
        let current = midpoint_average(&integrand, points);
        if !current.is_finite() {
            return Err(Error::Numerical(format!(
                "Brillouin-zone integrand singular at {frequency_hz} Hz (an undamped track has waves on the unit circle)"
            )));
        }
        if (current - previous).norm() <= tolerance * current.norm() {
            return Ok(current);
        }
        if points >= 1 << 20 {
            return Err(Error::Numerical(format!(
                "Brillouin-zone integration did not converge at {frequency_hz} Hz"
            )));
        }
        previous = current;
    }
}

/// Midpoint-rule average of a 2 pi-periodic function over `[-pi, pi]` with `points` points.
fn midpoint_average(f: &dyn Fn(f64) -> C64, points: usize) -> C64 {
    let h = 2.0 * std::f64::consts::PI / points as f64;
    let sum: C64 = (0..points)
        .map(|k| f(-std::f64::consts::PI + (k as f64 + 0.5) * h))
        .sum();
    sum / points as f64
}
