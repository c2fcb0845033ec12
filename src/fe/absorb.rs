//! Non-reflecting ends: a graded absorbing zone at each end of the finite track.
//!
//! # Choice and reasoning
//! Over the last `length` metres at each end the rail receives extra viscous damping
//!
//! ```text
//! C_abs = int g(x) [ alpha rho A N_w^T N_w + alpha rho I N_theta^T N_theta      (mass-proportional)
//!                    + beta (EI theta'^T theta' + kappa G A gamma^T gamma) ] dx  (stiffness-proportional)
//! g(x) = d^3,   d = depth into the zone / zone length, in [0, 1]
//! ```
//!
//! and each sleeper in the zone a dashpot `g alpha m_s` to the ground. The ingredients:
//! - **Mass-proportional** damping (`alpha` [1/s]) damps every wave at the same temporal rate
//!   `alpha / 2`, whatever its frequency, hence also the slow waves near the band edges
//!   (156 Hz cut-on of the Table 1 track), whose group velocity tends to zero and which a
//!   stiffness-proportional term would hardly touch.
//! - **Stiffness-proportional** damping (`beta` [s]) gives a damping ratio `beta omega / 2`
//!   growing with frequency: it takes the fast high-frequency bending waves (2-3 km/s), which
//!   cross the zone too quickly for the mass term alone.
//! - The **cubic** profile starts with zero value, slope and curvature at the inner edge, so the
//!   impedance changes slowly over many wavelengths; a steep ramp would reflect by itself.
//! - The default length, 18 m (30 spans of 0.6 m), is about five free-rail bending wavelengths
//!   at the 156 Hz cut-on (`2 pi (EI / (rho A omega^2))^(1/4)` = 3.6 m): below the cut-on the
//!   track does not propagate waves at all (stopping band), so 156 Hz is the lowest frequency at
//!   which a reflection can come back.
//!
//! The reflection left by the defaults is measured in `tests/timedomain_absorbing_ends.rs`
//! (impulse response at the load against a track twice as long) and in `benches/README.md`.
//!
//! A perfectly matched layer would absorb better for the same length; the graded damping is
//! kept because it is symmetric and positive, so the effective stiffness of Newmark stays
//! symmetric positive definite (Cholesky and the block LDL^T apply unchanged) and
//! unconditional stability is kept.

use crate::error::{require_non_negative, Error, Result};

/// Settings of the absorbing zones (one at each end of the mesh).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AbsorbingZone {
    /// Length of each zone [m]; 0 disables the zones.
    pub length: f64,
    /// Peak mass-proportional damping rate `alpha` [1/s] at the very ends.
    pub mass_damping: f64,
    /// Peak stiffness-proportional damping `beta` [s] at the very ends.
    pub stiffness_damping: f64,
}

impl Default for AbsorbingZone {
    fn default() -> Self {
        AbsorbingZone {
            length: 18.0,
            mass_damping: 2000.0,
            stiffness_damping: 2.0e-5,
        }
    }
}

impl AbsorbingZone {
    /// No absorbing zone: plain free ends.
    pub fn none() -> Self {
        AbsorbingZone {
            length: 0.0,
            mass_damping: 0.0,
            stiffness_damping: 0.0,
        }
    }

    /// Checks the settings against a meshed track running from `start` to `end` [m]: the two
    /// zones must leave an undamped interior.
    pub fn validate(&self, start: f64, end: f64) -> Result<()> {
        require_non_negative("mesh.absorbing_length", self.length, "[m]")?;
        require_non_negative("mesh.absorbing_mass_damping", self.mass_damping, "[1/s]")?;
        require_non_negative(
            "mesh.absorbing_stiffness_damping",
            self.stiffness_damping,
            "[s]",
        )?;
        if 2.0 * self.length >= end - start {
            return Err(Error::invalid(
                "mesh.absorbing_length",
                self.length,
                &format!(
                    "the two absorbing zones must leave an interior: each must be shorter than half \
                     the meshed track ({} m); add sleepers or shorten the zones",
                    0.5 * (end - start)
                ),
            ));
        }
        Ok(())
    }

    /// Profile `g(x)` in [0, 1] at `x` [m] on a track from `start` to `end` [m] (cubic in the
    /// depth into the zone, 0 in the interior).
    pub fn profile(&self, x: f64, start: f64, end: f64) -> f64 {
        if self.length <= 0.0 {
            return 0.0;
        }
        let depth = (start + self.length - x)
            .max(x - (end - self.length))
            .max(0.0);
        (depth / self.length).min(1.0).powi(3)
    }

    /// The interior of a track from `start` to `end` [m], outside both zones [m, m].
    pub fn interior(&self, start: f64, end: f64) -> (f64, f64) {
        (start + self.length, end - self.length)
    }
}
