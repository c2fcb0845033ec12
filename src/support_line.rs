//! Supports that vary along a finite track: the **support line**, one support description per
//! sleeper (shared where equal), which the finite-element assembly reads. The uniform track is
//! the special case of one description for every sleeper; the Floquet solvers keep taking one
//! periodic support ([`crate::track::Track::support`]).
//!
//! What varies, sleeper by sleeper, is a [`SleeperProperties`]: the pad's stiffness and damping
//! (per rail seat) and the whole sleeper's mass and its ballast's stiffness and damping, the
//! same quantities and units as the uniform tables `[pad]`, `[sleeper]`, `[ballast]`. A
//! sleeper's support as the solvers see it is that of the track with these values
//! ([`SupportLine::track_of_kind`]), so the per-rail halves of the one-rail model and the
//! symmetric and antisymmetric families of a two-rail track follow from the one formula in
//! [`crate::track::Track`].
//!
//! Three things build the line, applied in this order:
//! 1. the uniform tables (every sleeper the same);
//! 2. [`Zone`]s, in the order given (a later zone overrides an earlier one where they overlap):
//!    inside a zone a property takes the zone's value, blended from the value beneath with a
//!    weight `w` that rises from 0 to 1 over `ramp_length` from each end of the zone that lies
//!    inside the track (`step`: `w = 1` throughout; `linear`: `w = s`; `cosine`:
//!    `w = (1 - cos(pi s)) / 2`, with `s` the distance from the zone's end over `ramp_length`),
//!    `value = (1 - w) beneath + w zone`;
//! 3. a [`Variation`]: the ballast and pad stiffness of every sleeper multiplied by
//!    lognormal factors of mean 1 and coefficient of variation `cov`, correlated along the
//!    track as `exp(-|x_i - x_j| / correlation_length)`, drawn from the generator of `seed`
//!    ([`crate::random::Generator`], reproducible on every machine).

use crate::error::{require_non_negative, require_positive, Error, Result};
use crate::pad::{Pad, PadLaw};
use crate::random::Generator;
use crate::track::Track;

/// The properties of one sleeper's support that may vary along the track, in the units of the
/// uniform tables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SleeperProperties {
    /// Pad stiffness per rail seat [N/m] (`pad.stiffness`).
    pub pad_stiffness: f64,
    /// Pad viscous damping per rail seat [N s/m] (`pad.damping`).
    pub pad_damping: f64,
    /// Ballast stiffness under the whole sleeper [N/m] (`ballast.stiffness`).
    pub ballast_stiffness: f64,
    /// Ballast viscous damping under the whole sleeper [N s/m] (`ballast.damping`).
    pub ballast_damping: f64,
    /// Mass of the whole sleeper [kg] (`sleeper.mass`).
    pub sleeper_mass: f64,
}

impl SleeperProperties {
    /// The properties of the uniform tables of `track`. A pad that is not Kelvin-Voigt has
    /// no single stiffness and damping: its static stiffness and no damping stand here, and
    /// [`SupportLine::track_of_kind`] keeps its law (zones and variations of the pad need a
    /// Kelvin-Voigt pad, [`SupportLine::build`]).
    pub fn of_track(track: &Track) -> Self {
        let (pad_stiffness, pad_damping) = match track.pad.law {
            PadLaw::KelvinVoigt {
                stiffness, damping, ..
            } => (stiffness, damping),
            _ => (track.pad.static_stiffness(), 0.0),
        };
        SleeperProperties {
            pad_stiffness,
            pad_damping,
            ballast_stiffness: track.ballast.stiffness,
            ballast_damping: track.ballast.damping,
            sleeper_mass: track.sleeper.mass,
        }
    }

    fn get(&self, p: Property) -> f64 {
        match p {
            Property::PadStiffness => self.pad_stiffness,
            Property::PadDamping => self.pad_damping,
            Property::BallastStiffness => self.ballast_stiffness,
            Property::BallastDamping => self.ballast_damping,
            Property::SleeperMass => self.sleeper_mass,
        }
    }

    fn set(&mut self, p: Property, value: f64) {
        match p {
            Property::PadStiffness => self.pad_stiffness = value,
            Property::PadDamping => self.pad_damping = value,
            Property::BallastStiffness => self.ballast_stiffness = value,
            Property::BallastDamping => self.ballast_damping = value,
            Property::SleeperMass => self.sleeper_mass = value,
        }
    }

    fn bits(&self) -> [u64; 5] {
        [
            self.pad_stiffness.to_bits(),
            self.pad_damping.to_bits(),
            self.ballast_stiffness.to_bits(),
            self.ballast_damping.to_bits(),
            self.sleeper_mass.to_bits(),
        ]
    }
}

/// A property a zone may set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Property {
    /// `pad.stiffness` [N/m].
    PadStiffness,
    /// `pad.damping` [N s/m].
    PadDamping,
    /// `ballast.stiffness` [N/m].
    BallastStiffness,
    /// `ballast.damping` [N s/m].
    BallastDamping,
    /// `sleeper.mass` [kg].
    SleeperMass,
}

impl Property {
    /// Every property, in a fixed order.
    pub const ALL: [Property; 5] = [
        Property::PadStiffness,
        Property::PadDamping,
        Property::BallastStiffness,
        Property::BallastDamping,
        Property::SleeperMass,
    ];

    /// The scenario key of the property inside a `[[zone]]` table.
    pub fn key(self) -> &'static str {
        match self {
            Property::PadStiffness => "pad.stiffness",
            Property::PadDamping => "pad.damping",
            Property::BallastStiffness => "ballast.stiffness",
            Property::BallastDamping => "ballast.damping",
            Property::SleeperMass => "sleeper.mass",
        }
    }

    fn check(self, key: &str, value: f64) -> Result<()> {
        match self {
            Property::PadStiffness => require_positive(key, value, "[N/m]"),
            Property::PadDamping => require_non_negative(key, value, "[N s/m]"),
            Property::BallastStiffness => require_positive(key, value, "[N/m]"),
            Property::BallastDamping => require_non_negative(key, value, "[N s/m]"),
            Property::SleeperMass => require_positive(key, value, "[kg]"),
        }
    }
}

/// How a zone's value is reached from the value beneath it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Ramp {
    /// At once at the zone's end.
    #[default]
    Step,
    /// Linearly over `ramp_length`.
    Linear,
    /// As `(1 - cos(pi s)) / 2` over `ramp_length` (no kink at either end of the ramp).
    Cosine,
}

impl Ramp {
    /// The weight [-] of the zone's value at `s` = distance from the zone's end over the ramp
    /// length (0 at the end, 1 where the ramp is complete).
    pub fn weight(self, s: f64) -> f64 {
        let s = s.clamp(0.0, 1.0);
        match self {
            Ramp::Step => 1.0,
            Ramp::Linear => s,
            Ramp::Cosine => 0.5 * (1.0 - (std::f64::consts::PI * s).cos()),
        }
    }
}

/// Where a zone lies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ZoneRange {
    /// From `from` to `to` [m] along the track (x = 0 is the middle sleeper), ends included.
    Positions {
        /// Start [m].
        from: f64,
        /// End [m], > `from`.
        to: f64,
    },
    /// From sleeper `first` to sleeper `last`, ends included; indices count from the middle
    /// sleeper (index 0, at x = 0), negative to the left.
    Sleepers {
        /// First sleeper index.
        first: i64,
        /// Last sleeper index (>= `first`).
        last: i64,
    },
}

/// A zone of the track where some support properties differ from the uniform tables.
#[derive(Debug, Clone, PartialEq)]
pub struct Zone {
    /// Where the zone lies.
    pub range: ZoneRange,
    /// The properties it sets (each at most once).
    pub values: Vec<(Property, f64)>,
    /// How the values are reached at the zone's ends inside the track.
    pub ramp: Ramp,
    /// Length of the ramp [m] (0 for a step).
    pub ramp_length: f64,
}

/// Random scatter of the ballast and pad stiffness per sleeper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variation {
    /// Coefficient of variation [-] (standard deviation over mean) of the lognormal factors.
    pub cov: f64,
    /// Correlation length [m] of the underlying Gaussian field (exponential correlation); 0:
    /// independent sleepers.
    pub correlation_length: f64,
    /// Seed of the generator.
    pub seed: u64,
    /// Whether the ballast stiffness scatters.
    pub ballast: bool,
    /// Whether the pad stiffness scatters.
    pub pad: bool,
}

/// The factors a [`Variation`] drew, per sleeper.
#[derive(Debug, Clone, PartialEq)]
pub struct DrawnVariation {
    /// The variation.
    pub variation: Variation,
    /// Factor [-] on the ballast stiffness of each sleeper (all 1 when it does not scatter).
    pub ballast_factor: Vec<f64>,
    /// Factor [-] on the pad stiffness of each sleeper (all 1 when it does not scatter).
    pub pad_factor: Vec<f64>,
}

/// What a run scenario says about its supports beyond the uniform tables.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SupportSpec {
    /// `[[zone]]` tables, in the order given.
    pub zones: Vec<Zone>,
    /// `[variation]`.
    pub variation: Option<Variation>,
}

/// One support description per sleeper, shared where equal.
#[derive(Debug, Clone, PartialEq)]
pub struct SupportLine {
    /// The distinct descriptions.
    pub kinds: Vec<SleeperProperties>,
    /// Index into `kinds` of each sleeper (left to right).
    pub of_sleeper: Vec<usize>,
    /// The drawn random factors, when the line has a variation.
    pub drawn: Option<DrawnVariation>,
}

impl SupportLine {
    /// Every one of `sleepers` sleepers as the uniform tables of `track` say.
    pub fn uniform(track: &Track, sleepers: usize) -> Self {
        SupportLine {
            kinds: vec![SleeperProperties::of_track(track)],
            of_sleeper: vec![0; sleepers],
            drawn: None,
        }
    }

    /// Number of sleepers.
    pub fn sleepers(&self) -> usize {
        self.of_sleeper.len()
    }

    /// True when every sleeper has the same support.
    pub fn is_uniform(&self) -> bool {
        self.kinds.len() == 1
    }

    /// The properties of sleeper `sleeper`.
    pub fn properties(&self, sleeper: usize) -> &SleeperProperties {
        &self.kinds[self.of_sleeper[sleeper]]
    }

    /// The track whose uniform tables are `base`'s with the properties of kind `kind`: its
    /// [`Track::support`] is that sleeper's per-rail support (one rail, or the symmetric family
    /// of two), its [`Track::antisymmetric_support`] that of the antisymmetric family. The roll
    /// inertia and the rotational ballast stiffness and damping of a two-rail track scale with
    /// the sleeper mass and the ballast stiffness and damping (the defaults `m l_S^2 / 12`,
    /// `k l_S^2 / 12`, `c l_S^2 / 12` are proportional to them).
    pub fn track_of_kind(&self, base: &Track, kind: usize) -> Track {
        let p = &self.kinds[kind];
        let mut track = base.clone();
        if let PadLaw::KelvinVoigt { loss_factor, .. } = base.pad.law {
            track.pad = Pad {
                law: PadLaw::KelvinVoigt {
                    stiffness: p.pad_stiffness,
                    damping: p.pad_damping,
                    loss_factor,
                },
                ..base.pad.clone()
            };
        }
        let ratio = |new: f64, old: f64| if old != 0.0 { new / old } else { 1.0 };
        let mass = ratio(p.sleeper_mass, base.sleeper.mass);
        let stiffness = ratio(p.ballast_stiffness, base.ballast.stiffness);
        let damping = ratio(p.ballast_damping, base.ballast.damping);
        track.sleeper.mass = p.sleeper_mass;
        track.sleeper.rotational_inertia = base.sleeper.rotational_inertia.map(|j| j * mass);
        track.ballast.stiffness = p.ballast_stiffness;
        track.ballast.damping = p.ballast_damping;
        track.ballast.rotational_stiffness =
            base.ballast.rotational_stiffness.map(|k| k * stiffness);
        track.ballast.rotational_damping = if base.ballast.damping != 0.0 {
            base.ballast.rotational_damping.map(|c| c * damping)
        } else {
            // nothing to scale: the default of a Winkler bed, c l_S^2 / 12, where it is known
            match base.sleeper.length {
                Some(l) => Some(p.ballast_damping * l * l / 12.0),
                None => base.ballast.rotational_damping,
            }
        };
        track
    }

    /// The track of sleeper `sleeper` (see [`SupportLine::track_of_kind`]).
    pub fn track_of_sleeper(&self, base: &Track, sleeper: usize) -> Track {
        self.track_of_kind(base, self.of_sleeper[sleeper])
    }

    /// Builds the line of the sleepers at `sleeper_x` [m] (ascending) on `track` from `spec`.
    /// Errors name the key: a zone off the track or holding no sleeper, `from >= to`, an index
    /// out of range, a ramp longer than half its zone, a negative `cov`, a pad that is not
    /// Kelvin-Voigt under a zone or a variation.
    pub fn build(track: &Track, sleeper_x: &[f64], spec: &SupportSpec) -> Result<Self> {
        let n = sleeper_x.len();
        let base = SleeperProperties::of_track(track);
        let kelvin_voigt = matches!(track.pad.law, PadLaw::KelvinVoigt { .. });
        let needs_kelvin_voigt = |key: String| {
            Error::invalid(
                &key,
                track.pad.law.name(),
                "a pad that varies along the track ([[zone]] pad keys, [variation] of the pad) \
                 must be Kelvin-Voigt (pad.stiffness, pad.damping)",
            )
        };
        for (z, zone) in spec.zones.iter().enumerate() {
            for &(p, _) in &zone.values {
                if !kelvin_voigt && matches!(p, Property::PadStiffness | Property::PadDamping) {
                    return Err(needs_kelvin_voigt(format!("zone[{z}].{}", p.key())));
                }
            }
        }
        if let Some(v) = spec.variation {
            if v.pad && !kelvin_voigt {
                return Err(needs_kelvin_voigt("variation.pad".into()));
            }
        }
        let mut values = vec![base; n];
        let (start, end) = (sleeper_x[0], sleeper_x[n - 1]);
        let spacing = if n > 1 {
            (end - start) / (n - 1) as f64
        } else {
            1.0
        };
        let tol = 1e-9 * spacing;
        let middle = ((n - 1) / 2) as i64;
        for (z, zone) in spec.zones.iter().enumerate() {
            let key = |k: &str| format!("zone[{z}].{k}");
            let (from, to) = match zone.range {
                ZoneRange::Positions { from, to } => {
                    for (k, v) in [("from", from), ("to", to)] {
                        if !v.is_finite() || v < start - tol || v > end + tol {
                            return Err(Error::invalid(
                                &key(k),
                                v,
                                &format!(
                                    "a zone must lie on the meshed track, [{start}, {end}] m \
                                     (x = 0 is the middle sleeper)"
                                ),
                            ));
                        }
                    }
                    if from >= to {
                        return Err(Error::invalid(
                            &key("to"),
                            to,
                            &format!("must be greater than zone[{z}].from = {from} [m]"),
                        ));
                    }
                    (from, to)
                }
                ZoneRange::Sleepers { first, last } => {
                    for (k, v) in [("sleepers[0]", first), ("sleepers[1]", last)] {
                        if v.abs() > middle {
                            return Err(Error::invalid(
                                &key(k),
                                v,
                                &format!(
                                    "a sleeper index from -{middle} to {middle} (0 is the middle \
                                     sleeper at x = 0, {n} sleepers)"
                                ),
                            ));
                        }
                    }
                    if first > last {
                        return Err(Error::invalid(
                            &key("sleepers"),
                            format!("[{first}, {last}]"),
                            "[first, last] with first <= last",
                        ));
                    }
                    (
                        sleeper_x[(first + middle) as usize],
                        sleeper_x[(last + middle) as usize],
                    )
                }
            };
            if zone.values.is_empty() {
                return Err(Error::MissingParameter {
                    key: format!("zone[{z}]"),
                    allowed: "a zone sets at least one of pad.stiffness, pad.damping, \
                              ballast.stiffness, ballast.damping, sleeper.mass"
                        .into(),
                });
            }
            for &(p, v) in &zone.values {
                p.check(&key(p.key()), v)?;
            }
            require_non_negative(&key("ramp_length"), zone.ramp_length, "[m]")?;
            match zone.ramp {
                Ramp::Step if zone.ramp_length > 0.0 => {
                    return Err(Error::invalid(
                        &key("ramp_length"),
                        zone.ramp_length,
                        "a step has no ramp length: give ramp = \"linear\" or \"cosine\", or \
                         leave ramp_length out",
                    ))
                }
                Ramp::Linear | Ramp::Cosine if zone.ramp_length <= 0.0 => {
                    return Err(Error::MissingParameter {
                        key: key("ramp_length"),
                        allowed: "a linear or cosine ramp needs its length > 0 [m]".into(),
                    })
                }
                _ => {}
            }
            let inner_start = from > start + tol;
            let inner_end = to < end - tol;
            let ramps = inner_start as usize + inner_end as usize;
            if ramps as f64 * zone.ramp_length > to - from + tol {
                return Err(Error::invalid(
                    &key("ramp_length"),
                    zone.ramp_length,
                    &format!(
                        "the ramps at the zone's {ramps} end(s) inside the track do not fit in \
                         its length {} m",
                        to - from
                    ),
                ));
            }
            let mut holds = 0;
            for (s, &x) in sleeper_x.iter().enumerate() {
                if x < from - tol || x > to + tol {
                    continue;
                }
                holds += 1;
                let mut distance = f64::INFINITY;
                if inner_start {
                    distance = distance.min(x - from);
                }
                if inner_end {
                    distance = distance.min(to - x);
                }
                let w = if zone.ramp_length > 0.0 {
                    zone.ramp.weight(distance.max(0.0) / zone.ramp_length)
                } else {
                    1.0
                };
                for &(p, v) in &zone.values {
                    let beneath = values[s].get(p);
                    values[s].set(
                        p,
                        if w == 1.0 {
                            v
                        } else {
                            (1.0 - w) * beneath + w * v
                        },
                    );
                }
            }
            if holds == 0 {
                return Err(Error::invalid(
                    &key("from"),
                    from,
                    &format!("the zone [{from}, {to}] m holds no sleeper"),
                ));
            }
        }
        let drawn = match spec.variation {
            None => None,
            Some(v) => {
                require_non_negative("variation.cov", v.cov, "[-]")?;
                require_non_negative("variation.correlation_length", v.correlation_length, "[m]")?;
                let mut generator = Generator::new(v.seed);
                let ballast_factor = correlated_lognormal(&mut generator, sleeper_x, v, v.ballast);
                let pad_factor = correlated_lognormal(&mut generator, sleeper_x, v, v.pad);
                for s in 0..n {
                    values[s].ballast_stiffness *= ballast_factor[s];
                    values[s].pad_stiffness *= pad_factor[s];
                }
                Some(DrawnVariation {
                    variation: v,
                    ballast_factor,
                    pad_factor,
                })
            }
        };
        let mut kinds: Vec<SleeperProperties> = Vec::new();
        let mut index: std::collections::HashMap<[u64; 5], usize> = Default::default();
        let of_sleeper = values
            .iter()
            .map(|p| {
                *index.entry(p.bits()).or_insert_with(|| {
                    kinds.push(*p);
                    kinds.len() - 1
                })
            })
            .collect();
        Ok(SupportLine {
            kinds,
            of_sleeper,
            drawn,
        })
    }
}

/// Lognormal factors of mean 1 and coefficient of variation `v.cov` at the positions `x`
/// [m]: `exp(sigma g - sigma^2 / 2)`, `sigma^2 = ln(1 + cov^2)`, with `g` a stationary
/// Gaussian field of unit variance and correlation `exp(-|dx| / L)`, generated exactly at
/// any spacing as the first-order autoregression `g_i = r_i g_{i-1} + sqrt(1 - r_i^2) e_i`,
/// `r_i = exp(-(x_i - x_{i-1}) / L)` (the Ornstein-Uhlenbeck process sampled at `x`). All ones
/// when `active` is false (no deviates are drawn then).
fn correlated_lognormal(
    generator: &mut Generator,
    x: &[f64],
    v: Variation,
    active: bool,
) -> Vec<f64> {
    if !active || v.cov == 0.0 {
        return vec![1.0; x.len()];
    }
    let sigma = (1.0 + v.cov * v.cov).ln().sqrt();
    let mut g = 0.0;
    x.iter()
        .enumerate()
        .map(|(i, &xi)| {
            let e = generator.standard_normal();
            g = if i == 0 {
                e
            } else {
                let r = if v.correlation_length > 0.0 {
                    (-(xi - x[i - 1]) / v.correlation_length).exp()
                } else {
                    0.0
                };
                r * g + (1.0 - r * r).sqrt() * e
            };
            (sigma * g - 0.5 * sigma * sigma).exp()
        })
        .collect()
}

/// A hanging (voided) sleeper: its ballast a unilateral contact with a gap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HangingSleeper {
    /// Sleeper index, counted from the middle sleeper (0, at x = 0), negative to the left.
    pub sleeper: i64,
    /// Gap [m] >= 0.
    pub gap: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn positions(n: usize, l: f64) -> Vec<f64> {
        let m = ((n - 1) / 2) as f64;
        (0..n).map(|s| (s as f64 - m) * l).collect()
    }

    /// A cosine ramp over 3 m from x = 0 onto 4 times the ballast stiffness: at each sleeper
    /// the value is `k + w (4k - k)`, `w = (1 - cos(pi x / 3)) / 2` (the ramp's definition).
    #[test]
    fn cosine_ramp_blends_from_the_value_beneath() {
        let track = Track::paper_table1();
        let k = track.ballast.stiffness;
        let x = positions(21, 0.6);
        let spec = SupportSpec {
            zones: vec![Zone {
                range: ZoneRange::Positions { from: 0.0, to: 6.0 },
                values: vec![(Property::BallastStiffness, 4.0 * k)],
                ramp: Ramp::Cosine,
                ramp_length: 3.0,
            }],
            variation: None,
        };
        let line = SupportLine::build(&track, &x, &spec).unwrap();
        for (s, &xs) in x.iter().enumerate() {
            let expected = if xs < -1e-9 {
                k
            } else {
                let w = 0.5 * (1.0 - (std::f64::consts::PI * (xs / 3.0).min(1.0)).cos());
                k + w * 3.0 * k
            };
            let got = line.properties(s).ballast_stiffness;
            assert!(
                (got - expected).abs() < 1e-6 * k,
                "{s}: {got} vs {expected}"
            );
        }
        // the far end reaches the track's end: no ramp back there
        assert_eq!(line.properties(20).ballast_stiffness, 4.0 * k);
    }

    /// Later zones override earlier ones; equal sleepers share one description.
    #[test]
    fn later_zones_override_and_equal_supports_are_shared() {
        let track = Track::paper_table1();
        let x = positions(11, 0.6);
        let zone = |first, last, m| Zone {
            range: ZoneRange::Sleepers { first, last },
            values: vec![(Property::SleeperMass, m)],
            ramp: Ramp::Step,
            ramp_length: 0.0,
        };
        let spec = SupportSpec {
            zones: vec![zone(-2, 2, 100.0), zone(0, 1, 200.0)],
            variation: None,
        };
        let line = SupportLine::build(&track, &x, &spec).unwrap();
        let masses: Vec<f64> = (0..11).map(|s| line.properties(s).sleeper_mass).collect();
        let m0 = track.sleeper.mass;
        assert_eq!(
            masses,
            vec![m0, m0, m0, 100.0, 100.0, 200.0, 200.0, 100.0, m0, m0, m0]
        );
        assert_eq!(line.kinds.len(), 3);
    }

    /// The drawn factors: the same seed the same values; their sample mean and coefficient of
    /// variation over many sleepers near 1 and `cov`; neighbours at 0.6 m with a 3 m
    /// correlation length correlated near `exp(-0.2)` in the logarithm.
    #[test]
    fn variation_is_reproducible_and_has_the_asked_statistics() {
        let track = Track::paper_table1();
        let x = positions(40001, 0.6);
        let variation = Variation {
            cov: 0.3,
            correlation_length: 3.0,
            seed: 7,
            ballast: true,
            pad: false,
        };
        let spec = SupportSpec {
            zones: vec![],
            variation: Some(variation),
        };
        let a = SupportLine::build(&track, &x, &spec).unwrap();
        let b = SupportLine::build(&track, &x, &spec).unwrap();
        assert_eq!(a, b);
        let f = &a.drawn.as_ref().unwrap().ballast_factor;
        assert!(a
            .drawn
            .as_ref()
            .unwrap()
            .pad_factor
            .iter()
            .all(|&p| p == 1.0));
        let n = f.len() as f64;
        let mean = f.iter().sum::<f64>() / n;
        let sd = (f.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt();
        // correlated samples: about n / (2 L / l) = 4000 independent ones
        assert!((mean - 1.0).abs() < 0.02, "mean {mean}");
        assert!((sd / mean - 0.3).abs() < 0.03, "cov {}", sd / mean);
        let logs: Vec<f64> = f.iter().map(|v| v.ln()).collect();
        let lm = logs.iter().sum::<f64>() / n;
        let var = logs.iter().map(|v| (v - lm).powi(2)).sum::<f64>() / n;
        let cov1 = logs
            .windows(2)
            .map(|w| (w[0] - lm) * (w[1] - lm))
            .sum::<f64>()
            / (n - 1.0);
        assert!(
            (cov1 / var - (-0.2f64).exp()).abs() < 0.02,
            "{}",
            cov1 / var
        );
        let other = SupportSpec {
            variation: Some(Variation {
                seed: 8,
                ..variation
            }),
            ..spec
        };
        assert_ne!(SupportLine::build(&track, &x, &other).unwrap(), a);
    }

    #[test]
    fn bad_zones_name_their_key() {
        let track = Track::paper_table1();
        let x = positions(11, 0.6);
        let zone = |range, ramp, ramp_length| SupportSpec {
            zones: vec![Zone {
                range,
                values: vec![(Property::BallastStiffness, 1e8)],
                ramp,
                ramp_length,
            }],
            variation: None,
        };
        let key = |spec: SupportSpec| match SupportLine::build(&track, &x, &spec).unwrap_err() {
            Error::InvalidParameter { key, .. } | Error::MissingParameter { key, .. } => key,
            e => panic!("{e}"),
        };
        let p = |from, to| ZoneRange::Positions { from, to };
        assert_eq!(key(zone(p(0.0, 3.5), Ramp::Step, 0.0)), "zone[0].to");
        assert_eq!(key(zone(p(1.0, 1.0), Ramp::Step, 0.0)), "zone[0].to");
        assert_eq!(key(zone(p(0.1, 0.2), Ramp::Step, 0.0)), "zone[0].from");
        assert_eq!(
            key(zone(p(0.0, 1.2), Ramp::Linear, 0.0)),
            "zone[0].ramp_length"
        );
        assert_eq!(
            key(zone(p(-1.0, 1.2), Ramp::Linear, 1.2)),
            "zone[0].ramp_length"
        );
        let s = |first, last| ZoneRange::Sleepers { first, last };
        assert_eq!(key(zone(s(-6, 0), Ramp::Step, 0.0)), "zone[0].sleepers[0]");
        assert_eq!(key(zone(s(2, 1), Ramp::Step, 0.0)), "zone[0].sleepers");
        let negative = SupportSpec {
            zones: vec![],
            variation: Some(Variation {
                cov: -0.1,
                correlation_length: 1.0,
                seed: 1,
                ballast: true,
                pad: true,
            }),
        };
        assert_eq!(key(negative), "variation.cov");
    }
}
