//! Wheel defects: flats. A flat enters the contact as the drop `e(s) >= 0` [m] of the wheel
//! centre below the path of a round wheel, as a function of the distance `s` [m] the wheel has
//! rolled since t = 0; it acts on the contact like a dip of the rail
//! (`delta = z_wheel - w_rail + r - e`, `docs/models/vehicle.md`), repeated every revolution.
//!
//! - **New flat** of chord `L` on a wheel of radius `R`: depth `d = R - sqrt(R^2 - L^2 / 4)`
//!   (0.68 mm for 50 mm on R = 0.46 m). The wheel centre pivots about the flat's edges
//!   (Pieringer, Kropp and Nielsen 2014): with `m` the rolled distance from the moment the
//!   flat's centre is at the bottom, `e = R - sqrt(R^2 - (L/2 - |m|)^2)` for `|m| <= L / 2`:
//!   smooth at the edges, a kink of about `L / R` at the middle. One revolution rolls
//!   `2 R (pi - asin(L / (2 R))) + L` (the arc of the flat replaced by its chord).
//! - **Rounded flat** of length `L_r` (Newton and Clark 1979; Wu and Thompson 2002):
//!   `e = (d / 2)(1 - cos(2 pi (m + L_r / 2) / L_r))` for `|m| <= L_r / 2`, with the depth
//!   `d = L_r^2 / (16 R)` that follows from `L_r = sqrt(16 R d)`; one revolution rolls `2 pi R`.
//!
//! `angle` [rad] is how far the wheel turns before the flat's centre first reaches the rail:
//! the flat's centre is at the bottom at `s = R angle + k P` (P: the roll of one revolution).
//! A new flat's chord must be shorter than the diameter and a rounded flat shallower than the
//! radius (`L_r < 4 R`): longer flats do not fit on the wheel.

use crate::error::{require_positive, Error, Result};

use std::f64::consts::PI;

/// Shape of a wheel flat.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FlatShape {
    /// A fresh flat with sharp edges.
    New,
    /// A worn, rounded flat.
    Rounded,
}

/// A wheel flat.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelFlat {
    /// Length [m]: the chord of a new flat, `L_r` of a rounded one.
    pub length: f64,
    /// Shape.
    pub shape: FlatShape,
    /// Wheel radius [m].
    pub wheel_radius: f64,
    /// Turn of the wheel before the flat's centre first reaches the rail [rad].
    pub angle: f64,
}

impl WheelFlat {
    /// Checks the flat; `key` names the scenario table in errors.
    pub fn validate(&self, key: &str) -> Result<()> {
        require_positive(&format!("{key}.length"), self.length, "[m]")?;
        require_positive(&format!("{key}.wheel_radius"), self.wheel_radius, "[m]")?;
        if !(self.angle.is_finite() && self.angle >= 0.0 && self.angle < 2.0 * PI) {
            return Err(Error::invalid(
                &format!("{key}.angle"),
                self.angle,
                "must be in [0, 2 pi) rad",
            ));
        }
        let r = self.wheel_radius;
        match self.shape {
            FlatShape::New if self.length >= 2.0 * r => Err(Error::invalid(
                &format!("{key}.length"),
                self.length,
                &format!(
                    "a new flat is a chord of the wheel: it must be shorter than the diameter \
                     2 R = {} m",
                    2.0 * r
                ),
            )),
            FlatShape::Rounded if self.length >= 4.0 * r => Err(Error::invalid(
                &format!("{key}.length"),
                self.length,
                &format!(
                    "a rounded flat of length L has depth L^2 / (16 R), which must stay below the \
                     radius: L < 4 R = {} m",
                    4.0 * r
                ),
            )),
            _ => Ok(()),
        }
    }

    /// Depth of the flat [m].
    pub fn depth(&self) -> f64 {
        let r = self.wheel_radius;
        match self.shape {
            FlatShape::New => r - (r * r - 0.25 * self.length * self.length).sqrt(),
            FlatShape::Rounded => self.length * self.length / (16.0 * r),
        }
    }

    /// Distance rolled per revolution [m].
    pub fn period(&self) -> f64 {
        let r = self.wheel_radius;
        match self.shape {
            FlatShape::New => 2.0 * r * (PI - (0.5 * self.length / r).asin()) + self.length,
            FlatShape::Rounded => 2.0 * PI * r,
        }
    }

    /// Drop of the wheel centre `e` [m] (>= 0) after rolling `rolled` [m] (module docs).
    pub fn drop(&self, rolled: f64) -> f64 {
        let p = self.period();
        let centre = self.wheel_radius * self.angle;
        let m = (rolled - centre + 0.5 * p).rem_euclid(p) - 0.5 * p;
        let half = 0.5 * self.length;
        if m.abs() > half {
            return 0.0;
        }
        match self.shape {
            FlatShape::New => {
                let r = self.wheel_radius;
                let offset = half - m.abs();
                r - (r * r - offset * offset).sqrt()
            }
            FlatShape::Rounded => {
                0.5 * self.depth() * (1.0 - (2.0 * PI * (m + half) / self.length).cos())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `docs/models/vehicle.md`: a new 50 mm flat on R = 0.46 m is 0.68 mm deep; the trajectory
    /// reaches the depth at the flat's centre, is smooth at the edges, has a kink of about L / R in
    /// the middle, and repeats every revolution.
    #[test]
    fn new_flat_pivots_about_its_edges() {
        let f = WheelFlat {
            length: 0.05,
            shape: FlatShape::New,
            wheel_radius: 0.46,
            angle: 1.0,
        };
        f.validate("w").unwrap();
        assert!((f.depth() - 0.680e-3).abs() < 0.005e-3, "{}", f.depth());
        let c = 0.46;
        assert!((f.drop(c) - f.depth()).abs() < 1e-15);
        assert_eq!(f.drop(c - 0.026), 0.0);
        // Near an edge the drop grows as offset^2 / (2 R).
        assert!((f.drop(c - 0.0249) - 1e-8 / 0.92).abs() < 1e-12);
        let h = 1e-7;
        let kink = (f.drop(c + h) - f.drop(c)) / h - (f.drop(c) - f.drop(c - h)) / h;
        assert!((kink.abs() - 0.05 / 0.46).abs() < 1e-3, "{kink}");
        let p = f.period();
        assert!((p - 2.0 * PI * 0.46).abs() < 1e-4);
        assert!((f.drop(c + p) - f.depth()).abs() < 1e-12);
        assert!((f.drop(c + 3.0 * p + 0.01) - f.drop(c + 0.01)).abs() < 1e-12);
    }

    #[test]
    fn rounded_flat_is_a_cosine_of_depth_l_squared_over_16_r() {
        let f = WheelFlat {
            length: 0.0707,
            shape: FlatShape::Rounded,
            wheel_radius: 0.46,
            angle: 0.0,
        };
        assert!((f.depth() - 0.0707f64.powi(2) / (16.0 * 0.46)).abs() < 1e-15);
        assert!((f.drop(0.0) - f.depth()).abs() < 1e-15);
        assert!(f.drop(0.0707 / 2.0 - 1e-9) < 1e-12);
        assert_eq!(f.drop(0.04), 0.0);
        // The flat at angle 0 is also seen a revolution later.
        assert!((f.drop(2.0 * PI * 0.46) - f.depth()).abs() < 1e-12);
    }

    #[test]
    fn flats_that_do_not_fit_on_the_wheel_are_refused() {
        let mut f = WheelFlat {
            length: 1.0,
            shape: FlatShape::New,
            wheel_radius: 0.46,
            angle: 0.0,
        };
        assert!(f.validate("w").is_err());
        f.shape = FlatShape::Rounded;
        assert!(f.validate("w").is_ok());
        f.length = 2.0;
        assert!(f.validate("w").is_err());
        f.length = 0.05;
        f.angle = 7.0;
        assert!(f.validate("w").is_err());
    }
}
