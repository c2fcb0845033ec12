//! Preload of a pad: its static force-deflection curve and the scaling of the dynamic law
//! (`docs/models/pads.md`, "Preload").
//!
//! Grassie (1989): a pad's dynamic stiffness is at least its tangent stiffness on the static
//! curve. The separable model used by both solvers is
//!
//! ```text
//! k*(w; F, T) = [k_t(F) / k_t(F_ref)] k*_ref(a_T w)
//! ```
//!
//! with `k_t = dF/du` the tangent of the static curve `F(u)` at the pad's static force `F`, and
//! `F_ref` the preload at which the dynamic law was given. Static curves:
//! - exponential: `k_t = k0 (1 + F / F*)`, i.e. `F(u) = F* (exp(u k0 / F*) - 1)`;
//! - power: `F = c u^m`, `k_t = m c^(1/m) F^(1 - 1/m)` (zero at `F = 0` for `m > 1`);
//! - table: measured `(u, F)` points joined by a monotone cubic (Fritsch-Carlson), so that the
//!   curve and its tangent are continuous and the curve does not overshoot between points.
//!
//! Forces are compressive and `>= 0` [N]: a pad carries compression only (the clips hold the
//! rail down; a pad that would go into tension needs the clip preload or a unilateral contact).

use crate::error::{require_non_negative, require_positive, Error, Result};

/// A pad's static force-deflection curve `F(u)`, compression positive.
#[derive(Debug, Clone, PartialEq)]
pub enum StaticCurve {
    /// `F(u) = F* (exp(u k0 / F*) - 1)`, `k_t = k0 (1 + F / F*)`.
    Exponential {
        /// Tangent stiffness of the unloaded pad `k0` [N/m] (`pad.preload.tangent_stiffness`).
        tangent_stiffness: f64,
        /// Force scale `F*` [N] (`pad.preload.force_scale`).
        force_scale: f64,
    },
    /// `F(u) = c u^m`.
    Power {
        /// `c` [N/m^m] (`pad.preload.coefficient`).
        coefficient: f64,
        /// `m` [-] (`pad.preload.exponent`), > 0.
        exponent: f64,
    },
    /// Measured points, joined by a monotone cubic.
    Table {
        /// Deflections [m], strictly increasing, from 0 (`pad.preload.deflection`).
        deflection: Vec<f64>,
        /// Forces [N], strictly increasing, from 0 (`pad.preload.force`).
        force: Vec<f64>,
        /// Slopes `dF/du` at the points [N/m] (Fritsch-Carlson), derived.
        slopes: Vec<f64>,
    },
}

impl StaticCurve {
    /// A tabulated curve: checks the points (errors name `pad.preload.deflection` and
    /// `pad.preload.force`) and forms the monotone cubic.
    pub fn table(deflection: Vec<f64>, force: Vec<f64>) -> Result<Self> {
        if deflection.len() != force.len() {
            return Err(Error::invalid(
                "pad.preload.force",
                format!("{} values", force.len()),
                &format!(
                    "needs one force per deflection ({} deflections given)",
                    deflection.len()
                ),
            ));
        }
        if deflection.len() < 2 {
            return Err(Error::invalid(
                "pad.preload.deflection",
                format!("{} values", deflection.len()),
                "a static curve needs at least 2 points",
            ));
        }
        for (key, values, unit) in [
            ("pad.preload.deflection", &deflection, "[m]"),
            ("pad.preload.force", &force, "[N]"),
        ] {
            for v in values.iter() {
                require_non_negative(key, *v, unit)?;
            }
            if let Some(w) = values.windows(2).find(|w| w[1] <= w[0]) {
                return Err(Error::invalid(
                    key,
                    w[1],
                    &format!(
                        "must be strictly increasing (a pad's static curve is monotone): {} \
                         follows {}",
                        w[1], w[0]
                    ),
                ));
            }
        }
        let slopes = fritsch_carlson_slopes(&deflection, &force);
        Ok(StaticCurve::Table {
            deflection,
            force,
            slopes,
        })
    }

    /// Checks the parameters; errors name the `pad.preload.*` keys.
    pub fn validate(&self) -> Result<()> {
        match self {
            StaticCurve::Exponential {
                tangent_stiffness,
                force_scale,
            } => {
                require_positive("pad.preload.tangent_stiffness", *tangent_stiffness, "[N/m]")?;
                require_positive("pad.preload.force_scale", *force_scale, "[N]")
            }
            StaticCurve::Power {
                coefficient,
                exponent,
            } => {
                require_positive("pad.preload.coefficient", *coefficient, "[N/m^m]")?;
                require_positive("pad.preload.exponent", *exponent, "[-]")
            }
            StaticCurve::Table {
                deflection, force, ..
            } => Self::table(deflection.clone(), force.clone()).map(|_| ()),
        }
    }

    /// Name of the law as written in `pad.preload.law`.
    pub fn name(&self) -> &'static str {
        match self {
            StaticCurve::Exponential { .. } => "exponential",
            StaticCurve::Power { .. } => "power",
            StaticCurve::Table { .. } => "table",
        }
    }

    /// Static force [N] at deflection `u` [m] (`u >= 0`).
    pub fn force(&self, u: f64) -> f64 {
        match self {
            StaticCurve::Exponential {
                tangent_stiffness,
                force_scale,
            } => force_scale * (u * tangent_stiffness / force_scale).exp_m1(),
            StaticCurve::Power {
                coefficient,
                exponent,
            } => coefficient * u.powf(*exponent),
            StaticCurve::Table {
                deflection,
                force,
                slopes,
            } => {
                let i = segment(deflection, u);
                hermite(deflection, force, slopes, i, u).0
            }
        }
    }

    /// Slope `dF/du` [N/m] of the curve at deflection `u` [m] (`u >= 0`; a table's last
    /// segment continues beyond its last point).
    pub fn slope(&self, u: f64) -> f64 {
        match self {
            StaticCurve::Exponential {
                tangent_stiffness,
                force_scale,
            } => tangent_stiffness * (u * tangent_stiffness / force_scale).exp(),
            StaticCurve::Power {
                coefficient,
                exponent,
            } => exponent * coefficient * u.powf(exponent - 1.0),
            StaticCurve::Table {
                deflection,
                force,
                slopes,
            } => {
                let i = segment(deflection, u);
                hermite(deflection, force, slopes, i, u).1
            }
        }
    }

    /// Static deflection `u(F)` [m] under the force `force` [N] (the inverse of the curve); an
    /// error naming `key` when the force is negative or beyond a table.
    pub fn deflection(&self, force: f64, key: &str) -> Result<f64> {
        self.check_force(force, key)?;
        Ok(match self {
            StaticCurve::Exponential {
                tangent_stiffness,
                force_scale,
            } => force_scale / tangent_stiffness * (force / force_scale).ln_1p(),
            StaticCurve::Power {
                coefficient,
                exponent,
            } => (force / coefficient).powf(1.0 / exponent),
            StaticCurve::Table {
                deflection,
                force: forces,
                slopes,
            } => table_inverse(deflection, forces, slopes, force),
        })
    }

    /// Tangent stiffness `k_t = dF/du` [N/m] at the static force `force` [N]; an error naming
    /// `key` when the force is negative, beyond a table, or where the tangent is not a finite
    /// positive number (a power law at zero force).
    pub fn tangent_stiffness(&self, force: f64, key: &str) -> Result<f64> {
        self.check_force(force, key)?;
        let k = match self {
            StaticCurve::Exponential {
                tangent_stiffness,
                force_scale,
            } => tangent_stiffness * (1.0 + force / force_scale),
            StaticCurve::Power {
                coefficient,
                exponent,
            } => exponent * coefficient.powf(1.0 / exponent) * force.powf(1.0 - 1.0 / exponent),
            StaticCurve::Table {
                deflection,
                force: forces,
                slopes,
            } => {
                let u = table_inverse(deflection, forces, slopes, force);
                let i = segment(deflection, u);
                hermite(deflection, forces, slopes, i, u).1
            }
        };
        if k.is_finite() && k > 0.0 {
            Ok(k)
        } else {
            Err(Error::invalid(
                key,
                force,
                &format!(
                    "the {} static curve has tangent stiffness {k:e} N/m there: the dynamic law \
                     cannot be scaled by it (a power law F = c u^m with m > 1 has zero tangent \
                     at zero force; give a preload > 0)",
                    self.name()
                ),
            ))
        }
    }

    fn check_force(&self, force: f64, key: &str) -> Result<()> {
        if !(force.is_finite() && force >= 0.0) {
            return Err(Error::invalid(
                key,
                force,
                "must be a finite compressive force >= 0 [N]: a pad carries compression only \
                 (a pad that would go into tension needs the clip preload, or a unilateral \
                 contact)",
            ));
        }
        if let StaticCurve::Table { force: forces, .. } = self {
            let (lo, hi) = (forces[0], forces[forces.len() - 1]);
            if force < lo || force > hi {
                return Err(Error::invalid(
                    key,
                    force,
                    &format!(
                        "outside the static curve's table, whose forces (pad.preload.force) \
                         cover [{lo}, {hi}] N"
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// The pad's preload: its static curve, the preload at which the dynamic law was given, and
/// the preload it carries.
#[derive(Debug, Clone, PartialEq)]
pub struct Preload {
    /// The static force-deflection curve.
    pub curve: StaticCurve,
    /// Preload `F_ref` at which the dynamic law was given [N] (`pad.preload.reference`).
    pub reference: f64,
    /// Static force the pad carries [N] (`pad.preload.value` or `--preload`); `None`: not
    /// given (a time-domain run takes each pad's own static force under the loads).
    pub value: Option<f64>,
}

impl Preload {
    /// Checks the curve and that the law can be scaled at the reference and at the value.
    pub fn validate(&self) -> Result<()> {
        self.curve.validate()?;
        self.curve
            .tangent_stiffness(self.reference, "pad.preload.reference")?;
        if let Some(v) = self.value {
            self.curve.tangent_stiffness(v, "pad.preload.value")?;
        }
        Ok(())
    }

    /// The factor `k_t(F) / k_t(F_ref)` [-] at the static force `force` [N]; `key` names the
    /// source of the force in errors.
    pub fn scale_at(&self, force: f64, key: &str) -> Result<f64> {
        Ok(self.curve.tangent_stiffness(force, key)?
            / self
                .curve
                .tangent_stiffness(self.reference, "pad.preload.reference")?)
    }

    /// The factor `k_t(value) / k_t(reference)` [-]; 1 when no value is given (the law as
    /// given, at its reference preload).
    pub fn scale(&self) -> Result<f64> {
        match self.value {
            Some(v) => self.scale_at(v, "pad.preload.value"),
            None => Ok(1.0),
        }
    }
}

/// Index `i` of the table segment `[x_i, x_{i+1}]` holding `x` (clamped to the table).
fn segment(x: &[f64], value: f64) -> usize {
    let n = x.len();
    match x.partition_point(|&xi| xi <= value) {
        0 => 0,
        p if p >= n => n - 2,
        p => p - 1,
    }
}

/// Fritsch-Carlson slopes of a monotone cubic through increasing data.
fn fritsch_carlson_slopes(x: &[f64], y: &[f64]) -> Vec<f64> {
    let n = x.len();
    let secant: Vec<f64> = (0..n - 1)
        .map(|i| (y[i + 1] - y[i]) / (x[i + 1] - x[i]))
        .collect();
    let mut m = vec![0.0; n];
    m[0] = secant[0];
    m[n - 1] = secant[n - 2];
    for i in 1..n - 1 {
        m[i] = 0.5 * (secant[i - 1] + secant[i]);
    }
    for i in 0..n - 1 {
        let (a, b) = (m[i] / secant[i], m[i + 1] / secant[i]);
        let r = a * a + b * b;
        if r > 9.0 {
            let t = 3.0 / r.sqrt();
            m[i] = t * a * secant[i];
            m[i + 1] = t * b * secant[i];
        }
    }
    m
}

/// Value and derivative of the cubic Hermite segment `i` at `x`.
fn hermite(xs: &[f64], ys: &[f64], ms: &[f64], i: usize, x: f64) -> (f64, f64) {
    let h = xs[i + 1] - xs[i];
    let t = (x - xs[i]) / h;
    let (t2, t3) = (t * t, t * t * t);
    let value = (2.0 * t3 - 3.0 * t2 + 1.0) * ys[i]
        + (t3 - 2.0 * t2 + t) * h * ms[i]
        + (-2.0 * t3 + 3.0 * t2) * ys[i + 1]
        + (t3 - t2) * h * ms[i + 1];
    let slope = (6.0 * t2 - 6.0 * t) * ys[i] / h
        + (3.0 * t2 - 4.0 * t + 1.0) * ms[i]
        + (-6.0 * t2 + 6.0 * t) * ys[i + 1] / h
        + (3.0 * t2 - 2.0 * t) * ms[i + 1];
    (value, slope)
}

/// Deflection where the monotone cubic reaches `force` (inside the table), by bisection.
fn table_inverse(xs: &[f64], ys: &[f64], ms: &[f64], force: f64) -> f64 {
    let i = segment(ys, force);
    let (mut a, mut b) = (xs[i], xs[i + 1]);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if hermite(xs, ys, ms, i, m).0 < force {
            a = m;
        } else {
            b = m;
        }
        if b - a <= 1e-15 * xs[xs.len() - 1] {
            break;
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn studded() -> StaticCurve {
        StaticCurve::Exponential {
            tangent_stiffness: 2.667e7,
            force_scale: 1.0e4,
        }
    }

    /// `docs/models/pads.md`: k0 = 2.667e7 N/m, F* = 10 kN gives a secant of 130 kN/mm between 18
    /// and 68 kN and tangent ratios 1.67, 2.33, 3.0 at 40, 60, 80 kN against 20 kN.
    #[test]
    fn exponential_curve_matches_the_documented_secant_and_tangent_ratios() {
        let c = studded();
        let u = |f: f64| c.deflection(f, "f").unwrap();
        let secant = (68e3 - 18e3) / (u(68e3) - u(18e3));
        assert!((secant / 1.30e8 - 1.0).abs() < 5e-3, "{secant}");
        let k20 = c.tangent_stiffness(20e3, "f").unwrap();
        for (f, ratio) in [(40e3, 5.0 / 3.0), (60e3, 7.0 / 3.0), (80e3, 3.0)] {
            let r = c.tangent_stiffness(f, "f").unwrap() / k20;
            assert!((r - ratio).abs() < 1e-12, "{f}: {r}");
        }
        // F(u(F)) = F.
        assert!((c.force(u(50e3)) - 50e3).abs() < 1e-8);
    }

    /// Power law: k_t = m F / u, from F = c u^m.
    #[test]
    fn power_curve_tangent_is_m_f_over_u() {
        let c = StaticCurve::Power {
            coefficient: 3.0e12,
            exponent: 1.5,
        };
        let f = 40e3;
        let u = c.deflection(f, "f").unwrap();
        assert!((c.force(u) / f - 1.0).abs() < 1e-12);
        let k = c.tangent_stiffness(f, "f").unwrap();
        assert!((k / (1.5 * f / u) - 1.0).abs() < 1e-12);
        // Zero tangent at zero force: an error naming the key.
        let e = c
            .tangent_stiffness(0.0, "--preload")
            .unwrap_err()
            .to_string();
        assert!(e.contains("--preload"), "{e}");
    }

    /// A table sampled from the exponential curve gives back its tangent within the
    /// interpolation error, and stays monotone between points.
    #[test]
    fn table_curve_follows_the_sampled_curve() {
        let exact = studded();
        let u: Vec<f64> = (0..=20).map(|i| i as f64 * 0.05e-3).collect();
        let f: Vec<f64> = u.iter().map(|&x| exact.force(x)).collect();
        let table = StaticCurve::table(u, f).unwrap();
        for force in [5e3, 20e3, 40e3, 80e3] {
            let a = table.tangent_stiffness(force, "f").unwrap();
            let b = exact.tangent_stiffness(force, "f").unwrap();
            assert!((a / b - 1.0).abs() < 1e-2, "{force}: {a} vs {b}");
            let d = table.deflection(force, "f").unwrap();
            assert!((table.force(d) / force - 1.0).abs() < 1e-9);
        }
        assert!(table.tangent_stiffness(1e9, "f").is_err());
    }

    /// Bad tables: not increasing, one point, unequal lengths.
    #[test]
    fn bad_tables_are_errors_naming_the_key() {
        let e = StaticCurve::table(vec![0.0, 1e-3, 1e-3], vec![0.0, 1e3, 2e3])
            .unwrap_err()
            .to_string();
        assert!(e.contains("pad.preload.deflection"), "{e}");
        let e = StaticCurve::table(vec![0.0, 1e-3], vec![0.0, 1e3, 2e3])
            .unwrap_err()
            .to_string();
        assert!(e.contains("pad.preload.force"), "{e}");
        assert!(StaticCurve::table(vec![0.0], vec![0.0]).is_err());
    }

    /// The scaling at the reference preload is exactly 1.
    #[test]
    fn scale_at_the_reference_is_one() {
        let p = Preload {
            curve: studded(),
            reference: 20e3,
            value: Some(20e3),
        };
        assert_eq!(p.scale().unwrap(), 1.0);
        let p = Preload {
            value: Some(80e3),
            ..p
        };
        assert!((p.scale().unwrap() - 3.0).abs() < 1e-12);
    }
}
