//! Dipped rail joints: a dip of depth `d` [m] at the joint `x_j`, reaching `half_width` `a`
//! [m] on each side (total length `w = 2 a`).
//!
//! - Cosine (Kabo, Nielsen and Ekberg 2006; `docs/models/vehicle.md`): with `xi = x - (x_j - a)`,
//!   `r = -d (1 - cos(pi xi / w))` for `xi <= a` and `r = -d (1 + cos(pi xi / w))` for
//!   `a < xi <= w`. It enters and leaves smoothly (zero slope) and has a kink of total angle
//!   `2 pi d / w = pi d / a` at the joint (0.020 rad for `d` = 3.18 mm, `w` = 1 m).
//! - V: straight from the ends to the joint, `r = -d (1 - |x - x_j| / a)`: kinks at the ends
//!   and a kink of total angle `2 d / a` at the joint.
//!
//! Either the depth or the total angle `2 alpha` at the joint is given (the angle of the
//! Jenkins formulae for the P1 and P2 forces).

use crate::error::{require_positive, Error, Result};

use std::f64::consts::PI;

/// Shape of a dipped joint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DipShape {
    /// Kabo's cosine dip.
    Cosine,
    /// A V of straight lines.
    V,
}

/// A dipped joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DippedJoint {
    /// Position of the joint [m].
    pub at: f64,
    /// Reach of the dip on each side of the joint [m].
    pub half_width: f64,
    /// Depth at the joint [m] (> 0: the rail surface is lower).
    pub depth: f64,
    /// Shape.
    pub shape: DipShape,
}

impl DippedJoint {
    /// A joint of given depth [m]; `key` names the scenario table in errors.
    pub fn with_depth(
        at: f64,
        half_width: f64,
        depth: f64,
        shape: DipShape,
        key: &str,
    ) -> Result<Self> {
        if !at.is_finite() {
            return Err(Error::invalid(
                &format!("{key}.at"),
                at,
                "must be a finite position [m]",
            ));
        }
        require_positive(&format!("{key}.half_width"), half_width, "[m]")?;
        require_positive(&format!("{key}.depth"), depth, "[m]")?;
        Ok(DippedJoint {
            at,
            half_width,
            depth,
            shape,
        })
    }

    /// A joint of given total kink angle at the joint `angle` = `2 alpha` [rad]: depth
    /// `angle a / pi` (cosine) or `angle a / 2` (V).
    pub fn with_angle(
        at: f64,
        half_width: f64,
        angle: f64,
        shape: DipShape,
        key: &str,
    ) -> Result<Self> {
        require_positive(&format!("{key}.angle"), angle, "[rad]")?;
        if angle >= 1.0 {
            return Err(Error::invalid(
                &format!("{key}.angle"),
                angle,
                "a dip angle is a small angle: must be < 1 rad (0.02 rad is a severe joint)",
            ));
        }
        require_positive(&format!("{key}.half_width"), half_width, "[m]")?;
        let depth = match shape {
            DipShape::Cosine => angle * half_width / PI,
            DipShape::V => angle * half_width / 2.0,
        };
        Self::with_depth(at, half_width, depth, shape, key)
    }

    /// Total kink angle at the joint `2 alpha` [rad].
    pub fn angle(&self) -> f64 {
        match self.shape {
            DipShape::Cosine => PI * self.depth / self.half_width,
            DipShape::V => 2.0 * self.depth / self.half_width,
        }
    }

    /// Where the dip is `(start, end)` [m].
    pub fn extent(&self) -> (f64, f64) {
        (self.at - self.half_width, self.at + self.half_width)
    }

    /// Elevation [m] at `x` [m] (negative inside the dip).
    pub fn elevation(&self, x: f64) -> f64 {
        let a = self.half_width;
        let offset = x - self.at;
        if offset.abs() >= a {
            return 0.0;
        }
        match self.shape {
            DipShape::Cosine => {
                let w = 2.0 * a;
                let xi = offset + a;
                if xi <= a {
                    -self.depth * (1.0 - (PI * xi / w).cos())
                } else {
                    -self.depth * (1.0 + (PI * xi / w).cos())
                }
            }
            DipShape::V => -self.depth * (1.0 - offset.abs() / a),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `docs/models/vehicle.md`: a cosine dip of depth 3.18 mm over 1 m has a kink of 0.020 rad at
    /// the joint; checked by finite differences of the profile on both sides of the joint.
    #[test]
    fn kabo_cosine_dip_has_the_kink_angle_2_pi_d_over_w() {
        let j = DippedJoint::with_depth(2.0, 0.5, 3.18e-3, DipShape::Cosine, "j").unwrap();
        assert!((j.angle() - 0.019981).abs() < 1e-5, "{}", j.angle());
        let h = 1e-7;
        let left = (j.elevation(2.0) - j.elevation(2.0 - h)) / h;
        let right = (j.elevation(2.0 + h) - j.elevation(2.0)) / h;
        assert!(((right - left) - j.angle()).abs() < 1e-6);
        assert!((j.elevation(2.0) + 3.18e-3).abs() < 1e-15);
        // Smooth entry and exit.
        assert!(j.elevation(1.5 + 1e-4).abs() < 1e-9);
        assert!(j.elevation(2.5 - 1e-4).abs() < 1e-9);
        assert_eq!(j.elevation(2.6), 0.0);
        let from_angle =
            DippedJoint::with_angle(2.0, 0.5, j.angle(), DipShape::Cosine, "j").unwrap();
        assert!((from_angle.depth - 3.18e-3).abs() < 1e-15);
    }

    #[test]
    fn v_dip_has_straight_flanks() {
        let j = DippedJoint::with_angle(0.0, 0.5, 0.02, DipShape::V, "j").unwrap();
        assert!((j.depth - 0.005).abs() < 1e-15);
        assert!((j.elevation(0.25) + 0.0025).abs() < 1e-15);
        assert!((j.elevation(-0.25) + 0.0025).abs() < 1e-15);
        assert!(DippedJoint::with_depth(0.0, -0.5, 1e-3, DipShape::V, "j").is_err());
    }
}
