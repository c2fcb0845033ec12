//! The paper's closed-form dispersion relation (3.11) for an Euler-Bernoulli rail on discrete
//! supports, in dimensional form with the misprints corrected
//! (`docs/models/physics.md`, "Misprints in the paper"):
//!
//! ```text
//! k^4 = (mu w^2 - i w eta) / EI*,   D = Delta(w) / (4 EI* k^3)
//! c^2 - c [cos kl + cosh kl + D (sin kl - sinh kl)]
//!     + cos kl cosh kl + D (sin kl cosh kl - sinh kl cos kl) = 0,   c = cos(lambda l)
//! ```
//!
//! It is independent of the transfer-matrix solver of [`super::cell`] and the tests require the
//! two to agree.

use num_complex::Complex64 as C64;

use crate::error::{Error, Result};
use crate::track::{BeamTheory, PeriodicRail};

/// Both roots `c = cos(lambda l)` of (3.11) at `frequency_hz` [Hz] (> 0) for an
/// Euler-Bernoulli rail.
pub fn cos_lambda_l(track: &PeriodicRail, frequency_hz: f64) -> Result<[C64; 2]> {
    if track.rail.beam != BeamTheory::EulerBernoulli {
        return Err(Error::invalid(
            "rail.beam",
            "timoshenko",
            "the closed form (3.11) holds for an Euler-Bernoulli rail only",
        ));
    }
    track
        .support
        .pad
        .require_point("the closed form (3.11), a rail on point supports,")?;
    if !(frequency_hz.is_finite() && frequency_hz > 0.0) {
        return Err(Error::invalid(
            "frequency",
            frequency_hz,
            "the closed form needs a finite frequency > 0 Hz",
        ));
    }
    let omega = 2.0 * std::f64::consts::PI * frequency_hz;
    let rail = &track.rail;
    let ei = C64::new(
        rail.bending_stiffness(),
        rail.bending_stiffness() * rail.loss_factor,
    );
    let k4 = C64::new(
        rail.mass_per_length * omega * omega,
        -omega * rail.damping_per_length,
    ) / ei;
    let k = k4.sqrt().sqrt();
    let l = track.spacing;
    let kl = k * l;
    let d = track.support.dynamic_stiffness(omega) / (4.0 * ei * k * k * k);
    let (sin, cos, sinh, cosh) = (kl.sin(), kl.cos(), kl.sinh(), kl.cosh());
    let b = cos + cosh + d * (sin - sinh);
    let c0 = cos * cosh + d * (sin * cosh - sinh * cos);
    Ok(super::beam::quadratic_roots(-b, c0))
}
