//! Force laws of local contacts: the wheel–rail contact (Hertz or linear) and the unilateral
//! support of a hanging sleeper on its ballast. A law gives the compressive force `F` [N] of a
//! compression `delta` [m] (positive: the two bodies overlap) and, for a damped law, of its rate
//! `delta_rate` [m/s]; `F >= 0` is compression. Every law is nondecreasing in both arguments,
//! which is what makes the contact problem of a time step well posed (see
//! [`crate::newmark::local`]).
//!
//! - Hertz (`docs/models/vehicle.md`): `F = C_H delta^(3/2)` for `delta > 0`, else 0 (loss of
//!   contact), with the Hertz constant `C_H` [N/m^1.5], or from the wheel radius through the
//!   empirical `G = 3.86e-8 R^-0.115` [m/N^(2/3)] of a new tread (Jenkins et al. 1974),
//!   `C_H = G^(-3/2)`.
//! - Linear: `F = k delta + c delta_rate`; with `tension = false` the force is
//!   `max(0, k delta + c delta_rate)` for `delta > 0` and 0 for `delta <= 0` (a unilateral
//!   spring-dashpot: it never pulls). `c = 0` for a wheel; a hanging sleeper's ballast has the
//!   ballast's damping while it is in contact.
//!
//! The solver of the contact forces does not use `F(delta)` directly but the **graph
//! parametrisation** [`ContactLaw::resolve`]: for a reference stiffness `k_ref` > 0, each
//! `s = delta + F / k_ref` is one point `(delta, F)` of the law's graph. This is single-valued
//! and Lipschitz even where the graph has a vertical piece (a damped unilateral contact that
//! closes with a positive rate jumps from 0 to `c delta_rate` at `delta = 0`; an open contact
//! holds `F = 0` for every `delta <= 0`), which is why Newton's method in `s` needs no special
//! cases (Minty's parametrisation of a maximal monotone graph).

use crate::error::{require_non_negative, require_positive, Result};

/// Coefficient of the empirical Hertz flexibility of a new (conical) tread,
/// `G = 3.86e-8 R^-0.115` [m/N^(2/3)], R in metres (Jenkins et al. 1974, `docs/models/vehicle.md`).
pub const NEW_TREAD_G_COEFFICIENT: f64 = 3.86e-8;
/// Exponent of the wheel radius in [`NEW_TREAD_G_COEFFICIENT`]'s formula.
pub const NEW_TREAD_G_EXPONENT: f64 = -0.115;

/// A contact force law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactLaw {
    /// `F = constant delta^(3/2)` for `delta > 0`, else 0.
    Hertz {
        /// Hertz constant `C_H` [N/m^1.5].
        constant: f64,
    },
    /// `F = stiffness delta + damping delta_rate`, unilateral unless `tension`.
    Linear {
        /// Stiffness [N/m].
        stiffness: f64,
        /// Viscous damping [N s/m].
        damping: f64,
        /// True: the law is bilateral (it may pull); false: it never pulls and is zero for
        /// `delta <= 0`.
        tension: bool,
    },
}

/// One point of a law's graph and its slopes along the parametrisation `s` (see
/// [`ContactLaw::resolve`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GraphPoint {
    /// Compression `delta` [m].
    pub compression: f64,
    /// Force `F` [N].
    pub force: f64,
    /// `d delta / d s` [-], in [0, 1].
    pub compression_slope: f64,
    /// `d F / d s` [N/m], in [0, k_ref].
    pub force_slope: f64,
}

impl ContactLaw {
    /// The Hertz law of a new tread of wheel radius `wheel_radius` [m]:
    /// `C_H = (3.86e-8 R^-0.115)^(-3/2)` (1.153e11 N/m^1.5 at R = 0.46 m,
    /// `docs/models/vehicle.md`).
    pub fn hertz_from_wheel_radius(wheel_radius: f64) -> Result<Self> {
        require_positive("contact.wheel_radius", wheel_radius, "[m]")?;
        let g = NEW_TREAD_G_COEFFICIENT * wheel_radius.powf(NEW_TREAD_G_EXPONENT);
        Ok(ContactLaw::Hertz {
            constant: g.powf(-1.5),
        })
    }

    /// Checks the law's parameters; `key` is the scenario table the errors name (e.g.
    /// `contact`).
    pub fn validate(&self, key: &str) -> Result<()> {
        match *self {
            ContactLaw::Hertz { constant } => {
                require_positive(&format!("{key}.hertz_constant"), constant, "[N/m^1.5]")
            }
            ContactLaw::Linear {
                stiffness, damping, ..
            } => {
                require_positive(&format!("{key}.stiffness"), stiffness, "[N/m]")?;
                require_non_negative(&format!("{key}.damping"), damping, "[N s/m]")
            }
        }
    }

    /// True when the law depends on the compression rate.
    pub fn is_damped(&self) -> bool {
        matches!(self, ContactLaw::Linear { damping, .. } if *damping > 0.0)
    }

    /// True when the law can pull (a negative force).
    pub fn has_tension(&self) -> bool {
        matches!(self, ContactLaw::Linear { tension: true, .. })
    }

    /// Force [N] at compression `compression` [m] and rate `rate` [m/s].
    pub fn force(&self, compression: f64, rate: f64) -> f64 {
        match *self {
            ContactLaw::Hertz { constant } => {
                if compression > 0.0 {
                    constant * compression * compression.sqrt()
                } else {
                    0.0
                }
            }
            ContactLaw::Linear {
                stiffness,
                damping,
                tension,
            } => {
                let f = stiffness * compression + damping * rate;
                if tension {
                    f
                } else if compression > 0.0 {
                    f.max(0.0)
                } else {
                    0.0
                }
            }
        }
    }

    /// Tangent stiffness `dF / d delta` [N/m] at `compression` [m] (rate held).
    pub fn tangent(&self, compression: f64, rate: f64) -> f64 {
        match *self {
            ContactLaw::Hertz { constant } => {
                if compression > 0.0 {
                    1.5 * constant * compression.sqrt()
                } else {
                    0.0
                }
            }
            ContactLaw::Linear { stiffness, .. } => {
                if self.has_tension() || self.force(compression, rate) > 0.0 {
                    stiffness
                } else {
                    0.0
                }
            }
        }
    }

    /// Compression [m] that carries the force `force` [N] > 0 statically (rate 0): Hertz
    /// `(F / C_H)^(2/3)`, linear `F / k`.
    pub fn static_compression(&self, force: f64) -> f64 {
        match *self {
            ContactLaw::Hertz { constant } => (force.max(0.0) / constant).powf(2.0 / 3.0),
            ContactLaw::Linear { stiffness, .. } => force / stiffness,
        }
    }

    /// The linearised stiffness [N/m] about the static force `force` [N]: Hertz
    /// `1.5 C_H^(2/3) F^(1/3)` (`docs/models/vehicle.md`: 1.65 GN/m at 100 kN), linear `k`.
    pub fn linearised_stiffness(&self, force: f64) -> f64 {
        match *self {
            ContactLaw::Hertz { constant } => {
                1.5 * constant.powf(2.0 / 3.0) * force.max(0.0).powf(1.0 / 3.0)
            }
            ContactLaw::Linear { stiffness, .. } => stiffness,
        }
    }

    /// The point of the law's graph at parameter `s` [m] for the reference stiffness
    /// `reference_stiffness` [N/m]: the unique `(delta, F)` on the graph with
    /// `delta + F / k_ref = s`, when the rate is the affine function of the compression
    /// `rate = rate_slope delta + rate_offset` that the time step imposes (`rate_slope >= 0`).
    ///
    /// Closed forms for the piecewise linear law; for Hertz, `s > 0` gives `t = sqrt(delta)`
    /// as the root of `t^2 + (C_H / k_ref) t^3 = s`, found by Newton's method from an upper bound
    /// (the function is increasing and convex for `t > 0`, so the iterates decrease
    /// monotonically to the root) to a relative change below 1e-15.
    pub fn resolve(
        &self,
        s: f64,
        reference_stiffness: f64,
        rate_slope: f64,
        rate_offset: f64,
    ) -> GraphPoint {
        let k_ref = reference_stiffness;
        let open = GraphPoint {
            compression: s,
            force: 0.0,
            compression_slope: 1.0,
            force_slope: 0.0,
        };
        match *self {
            ContactLaw::Hertz { constant } => {
                if s <= 0.0 {
                    return open;
                }
                let a = constant / k_ref;
                let mut t = s.sqrt().min((s / a).cbrt());
                for _ in 0..100 {
                    let g = t * t * (1.0 + a * t) - s;
                    let dg = t * (2.0 + 3.0 * a * t);
                    if dg <= 0.0 {
                        break;
                    }
                    let step = g / dg;
                    t -= step;
                    if step.abs() <= 1e-15 * t.abs() {
                        break;
                    }
                }
                let delta = t * t;
                let tangent = 1.5 * constant * t;
                let denominator = 1.0 + tangent / k_ref;
                GraphPoint {
                    compression: delta,
                    force: constant * delta * t,
                    compression_slope: 1.0 / denominator,
                    force_slope: tangent / denominator,
                }
            }
            ContactLaw::Linear {
                stiffness,
                damping,
                tension,
            } => {
                // On the step, F = k' delta + f0 with k' = k + c rate_slope, f0 = c rate_offset.
                let k_eff = stiffness + damping * rate_slope;
                let f0 = damping * rate_offset;
                let closed = |breakpoint: f64| {
                    // F = k' (delta - breakpoint) on this branch.
                    let delta = (s + k_eff * breakpoint / k_ref) / (1.0 + k_eff / k_ref);
                    GraphPoint {
                        compression: delta,
                        force: k_eff * (delta - breakpoint),
                        compression_slope: 1.0 / (1.0 + k_eff / k_ref),
                        force_slope: k_eff / (1.0 + k_eff / k_ref),
                    }
                };
                if tension {
                    return closed(-f0 / k_eff);
                }
                if s <= 0.0 {
                    return open;
                }
                if f0 > 0.0 {
                    // Vertical piece at delta = 0: F from 0 to f0.
                    if s <= f0 / k_ref {
                        return GraphPoint {
                            compression: 0.0,
                            force: k_ref * s,
                            compression_slope: 0.0,
                            force_slope: k_ref,
                        };
                    }
                    closed(-f0 / k_eff)
                } else {
                    // Flat piece F = 0 up to delta_b = -f0 / k' >= 0.
                    let breakpoint = -f0 / k_eff;
                    if s <= breakpoint {
                        return open;
                    }
                    closed(breakpoint)
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `docs/models/vehicle.md`: C_H = 1.153e11 N/m^1.5 for R = 0.46 m (new tread).
    #[test]
    fn hertz_constant_of_a_046_m_wheel_is_1_153e11() {
        let ContactLaw::Hertz { constant } = ContactLaw::hertz_from_wheel_radius(0.46).unwrap()
        else {
            unreachable!()
        };
        assert!((constant / 1.153e11 - 1.0).abs() < 1e-3, "{constant:e}");
    }

    /// `docs/models/vehicle.md`: static deflections 57 / 75 / 91 / 106 µm and linearised
    /// stiffnesses 1.31 / 1.50 / 1.65 / 1.78 GN/m at 50 / 75 / 100 / 125 kN with C_H = 1.153e11.
    #[test]
    fn hertz_static_deflection_and_stiffness_match_the_documented_values() {
        let law = ContactLaw::Hertz { constant: 1.153e11 };
        for (load, deflection, stiffness) in [
            (50e3, 57e-6, 1.31e9),
            (75e3, 75e-6, 1.50e9),
            (100e3, 91e-6, 1.65e9),
            (125e3, 106e-6, 1.78e9),
        ] {
            let d = law.static_compression(load);
            assert!((d - deflection).abs() < 0.6e-6, "{load}: {d:e}");
            assert!((law.force(d, 0.0) - load).abs() < 1e-6 * load);
            let k = law.linearised_stiffness(load);
            assert!((k - stiffness).abs() < 0.006e9, "{load}: {k:e}");
            assert!((law.tangent(d, 0.0) - k).abs() < 1e-9 * k);
        }
    }

    fn check_graph(law: ContactLaw, k_ref: f64, slope: f64, offset: f64) {
        let mut previous: Option<GraphPoint> = None;
        for i in -400..=400 {
            let s = i as f64 * 1e-6;
            let p = law.resolve(s, k_ref, slope, offset);
            // On the parametrisation line.
            assert!(
                (p.compression + p.force / k_ref - s).abs() <= 1e-12 * (1e-6 + s.abs()),
                "{law:?} s = {s}: {p:?}"
            );
            // On the graph: the force law holds off the vertical piece.
            let rate = slope * p.compression + offset;
            if p.compression != 0.0 || law.has_tension() {
                let f = law.force(p.compression, rate);
                assert!(
                    (p.force - f).abs() <= 1e-9 * (1.0 + f.abs()),
                    "{law:?} s = {s}: {p:?}, law {f}"
                );
            } else {
                assert!(p.force >= 0.0 && p.force <= law.force(1e-300, rate) + 1e-9);
            }
            // Monotone, slopes consistent.
            assert!(p.compression_slope >= 0.0 && p.force_slope >= 0.0);
            assert!((p.compression_slope + p.force_slope / k_ref - 1.0).abs() < 1e-12);
            if let Some(q) = previous {
                assert!(p.compression >= q.compression - 1e-18);
                assert!(p.force >= q.force - 1e-9);
                // The slopes are those of the finite difference (away from kinks).
                let ds = 1e-6;
                let fd = (p.force - q.force) / ds;
                let k_max = p.force_slope.max(q.force_slope);
                let k_min = p.force_slope.min(q.force_slope);
                assert!(fd <= k_max * (1.0 + 1e-6) + 1e-3 && fd >= k_min * (1.0 - 1e-6) - 1e-3);
            }
            previous = Some(p);
        }
    }

    /// Every `s` gives a point on the law's graph and on the line `delta + F / k_ref = s`,
    /// monotone in `s`, with slopes that match finite differences: Hertz, bilateral and
    /// unilateral linear laws, damped with the rate closing (vertical piece) or opening (flat
    /// piece).
    #[test]
    fn graph_parametrisation_lies_on_the_law_and_is_monotone() {
        let hertz = ContactLaw::Hertz { constant: 1.153e11 };
        check_graph(hertz, 1.0e9, 0.0, 0.0);
        check_graph(hertz, 3.0e7, 0.0, 0.0);
        for tension in [true, false] {
            let law = ContactLaw::Linear {
                stiffness: 1.8e8,
                damping: 8.2e4,
                tension,
            };
            for offset in [-0.3, 0.0, 0.05] {
                check_graph(law, 2.0e8, 1.0e5, offset);
            }
            check_graph(
                ContactLaw::Linear {
                    stiffness: 1.5e9,
                    damping: 0.0,
                    tension,
                },
                1.0e9,
                0.0,
                0.0,
            );
        }
    }

    /// A unilateral law never pulls; Hertz is zero without compression.
    #[test]
    fn unilateral_laws_never_pull() {
        let hertz = ContactLaw::Hertz { constant: 1e11 };
        assert_eq!(hertz.force(-1e-5, 0.0), 0.0);
        let law = ContactLaw::Linear {
            stiffness: 1e8,
            damping: 1e5,
            tension: false,
        };
        assert_eq!(law.force(1e-6, -10.0), 0.0);
        assert_eq!(law.force(-1e-6, 10.0), 0.0);
        assert!(law.force(1e-6, 1.0) > 0.0);
    }
}
