//! Dynamic stiffness of one pad-sleeper-ballast support, `Delta(w)`: the single source of
//! this formula for every solver.
//!
//! The pad (stiffness `k_p`, viscous damping `c_p`, loss factor `eta_p`) is in series with the
//! sleeper mass `m_s` on the ballast (`k_b`, `c_b`, `eta_b`). With time dependence
//! `exp(+i w t)` (paper eq. 2.7, physics notes):
//!
//! ```text
//! Delta(w) = (k_p* + i w c_p)(k_b* - w^2 m_s + i w c_b) / (k_p* + k_b* - w^2 m_s + i w (c_p + c_b))
//! k_p* = k_p (1 + i eta_p),   k_b* = k_b (1 + i eta_b)
//! ```
//!
//! The force that the support exerts on the rail is `-Delta(w) w_rail`; the sleeper moves
//! `u = T(w) w_rail` with the transmissibility `T = (k_p* + i w c_p) / denominator`.

use num_complex::Complex64 as C64;

/// One support per rail (half sleeper, half ballast), in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Support {
    /// Pad stiffness `k_p` [N/m].
    pub pad_stiffness: f64,
    /// Pad viscous damping `c_p` [N s/m].
    pub pad_damping: f64,
    /// Pad loss factor `eta_p` [-].
    pub pad_loss_factor: f64,
    /// Sleeper mass carried by this rail `m_s` [kg] (half the sleeper).
    pub sleeper_mass: f64,
    /// Ballast stiffness under this rail's half sleeper `k_b` [N/m].
    pub ballast_stiffness: f64,
    /// Ballast viscous damping under this rail's half sleeper `c_b` [N s/m].
    pub ballast_damping: f64,
    /// Ballast loss factor `eta_b` [-].
    pub ballast_loss_factor: f64,
}

impl Support {
    /// Complex pad stiffness `k_p (1 + i eta_p) + i w c_p` [N/m] at angular frequency `omega`
    /// [rad/s].
    pub fn pad_impedance(&self, omega: f64) -> C64 {
        C64::new(
            self.pad_stiffness,
            self.pad_stiffness * self.pad_loss_factor + omega * self.pad_damping,
        )
    }

    /// Complex dynamic stiffness of the sleeper on its ballast, `k_b* - w^2 m_s + i w c_b`
    /// [N/m].
    pub fn sleeper_on_ballast(&self, omega: f64) -> C64 {
        C64::new(
            self.ballast_stiffness - omega * omega * self.sleeper_mass,
            self.ballast_stiffness * self.ballast_loss_factor + omega * self.ballast_damping,
        )
    }

    /// Numerator and denominator of `Delta(w) = numerator / denominator` [N^2/m^2, N/m].
    /// Band-edge root finding multiplies by the denominator to remove the pole of `Delta`
    /// at the sleeper's in-phase resonance.
    pub fn stiffness_fraction(&self, omega: f64) -> (C64, C64) {
        let pad = self.pad_impedance(omega);
        let sleeper = self.sleeper_on_ballast(omega);
        (pad * sleeper, pad + sleeper)
    }

    /// Dynamic stiffness `Delta(w)` [N/m] of the support seen by the rail at angular
    /// frequency `omega` [rad/s].
    pub fn dynamic_stiffness(&self, omega: f64) -> C64 {
        let (numerator, denominator) = self.stiffness_fraction(omega);
        numerator / denominator
    }

    /// Sleeper displacement per unit rail displacement at the support, `u / w` [-].
    pub fn transmissibility(&self, omega: f64) -> C64 {
        let (_, denominator) = self.stiffness_fraction(omega);
        self.pad_impedance(omega) / denominator
    }

    /// Static stiffness `k_p k_b / (k_p + k_b)` [N/m].
    pub fn static_stiffness(&self) -> f64 {
        self.pad_stiffness * self.ballast_stiffness / (self.pad_stiffness + self.ballast_stiffness)
    }

    /// Frequency [Hz] at which an undamped `Delta` has its pole: the sleeper's resonance
    /// between pad and ballast with the rail held, `sqrt((k_p + k_b) / m_s) / 2 pi`
    /// (277.2 Hz for Table 1; the paper prints 277.0).
    pub fn sleeper_resonance_hz(&self) -> f64 {
        ((self.pad_stiffness + self.ballast_stiffness) / self.sleeper_mass).sqrt()
            / (2.0 * std::f64::consts::PI)
    }
}

#[cfg(test)]
mod tests {
    use crate::track::Track;

    /// Per-rail values of the physics notes: m_s = 144.998 kg, k_b = 1.7995e8 N/m,
    /// c_b = 8.201e4 N s/m.
    #[test]
    fn half_track_support_matches_physics_notes() {
        let s = Track::paper_table1().support();
        assert!((s.sleeper_mass - 144.9984).abs() < 1e-3);
        assert!((s.ballast_stiffness - 1.7995e8).abs() < 1e4);
        assert!((s.ballast_damping - 8.2010e4).abs() < 1.0);
    }

    /// At w = 0 the support is the pad and ballast springs in series.
    #[test]
    fn static_support_is_springs_in_series() {
        let s = Track::paper_table1().support();
        let d = s.dynamic_stiffness(0.0);
        assert!((d.re - s.static_stiffness()).abs() < 1e-6 * s.static_stiffness());
        assert_eq!(d.im, 0.0);
    }

    /// 277.2 Hz: sqrt((k_b + k_p)/m_s)/2pi, physics notes.
    #[test]
    fn sleeper_resonance_is_277_2_hz() {
        let f = Track::paper_table1().support().sleeper_resonance_hz();
        assert!((f - 277.2).abs() < 0.05, "{f}");
    }
}
