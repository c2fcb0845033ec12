//! The tables of a run scenario that make its supports vary along the track: `[[zone]]`,
//! `[variation]` and `[[hanging_sleeper]]` (the model in [`crate::support_line`]).
//!
//! ```toml
//! [[zone]]                  # a soft patch: sleepers -3 to 3 (0 is the middle sleeper)
//! sleepers = [-3, 3]
//! ballast.stiffness = 9.0e7 # whole sleeper [N/m], as [ballast] stiffness
//!
//! [[zone]]                  # onto a stiff track over a 10 m cosine ramp
//! from = 0.0                # [m]
//! to = 60.0                 # [m]
//! ballast.stiffness = 1.44e9
//! ramp = "cosine"           # "step" (default) | "linear" | "cosine"
//! ramp_length = 10.0        # [m]
//!
//! [variation]               # lognormal scatter of ballast and pad stiffness
//! distribution = "lognormal"
//! cov = 0.3
//! correlation_length = 3.0  # [m]
//! seed = 1
//!
//! [[hanging_sleeper]]
//! sleeper = 0               # index (0 is the middle sleeper)
//! gap = 1.0e-3              # [m] the sleeper moves down this far before the ballast carries it
//! tensionless = true        # the ballast pushes but never pulls (default and only choice)
//! ```

pub use crate::support_line::HangingSleeper;
use serde::Deserialize;

use crate::error::{require_non_negative, Error, Result};
use crate::support_line::{Property, Ramp, SupportSpec, Variation, Zone, ZoneRange};

/// `pad.*` keys of a zone.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZonePad {
    /// Pad stiffness per rail seat [N/m].
    pub stiffness: Option<f64>,
    /// Pad viscous damping per rail seat [N s/m].
    pub damping: Option<f64>,
}

/// `ballast.*` keys of a zone.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZoneBallast {
    /// Ballast stiffness under the whole sleeper [N/m].
    pub stiffness: Option<f64>,
    /// Ballast viscous damping under the whole sleeper [N s/m].
    pub damping: Option<f64>,
}

/// `sleeper.*` keys of a zone.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZoneSleeper {
    /// Mass of the whole sleeper [kg].
    pub mass: Option<f64>,
}

/// The ramp key of a zone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum RampName {
    /// At once.
    Step,
    /// Linear over `ramp_length`.
    Linear,
    /// Cosine over `ramp_length`.
    Cosine,
}

/// A `[[zone]]` table as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZoneTable {
    /// Start of the zone [m].
    pub from: Option<f64>,
    /// End of the zone [m].
    pub to: Option<f64>,
    /// `[first, last]` sleeper indices (0 is the middle sleeper), instead of from/to.
    pub sleepers: Option<Vec<i64>>,
    /// `pad.stiffness`, `pad.damping`.
    pub pad: Option<ZonePad>,
    /// `ballast.stiffness`, `ballast.damping`.
    pub ballast: Option<ZoneBallast>,
    /// `sleeper.mass`.
    pub sleeper: Option<ZoneSleeper>,
    /// `"step"` (default), `"linear"` or `"cosine"`.
    pub ramp: Option<RampName>,
    /// Ramp length [m]; needed for a linear or cosine ramp.
    pub ramp_length: Option<f64>,
}

/// The distribution key of `[variation]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DistributionName {
    /// Lognormal factors of mean 1.
    Lognormal,
}

/// The `[variation]` table as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariationTable {
    /// `"lognormal"` (the only one, and the default).
    pub distribution: Option<DistributionName>,
    /// Coefficient of variation [-], >= 0.
    pub cov: f64,
    /// Correlation length [m], >= 0; default 0 (independent sleepers).
    pub correlation_length: Option<f64>,
    /// Seed of the generator (an integer >= 0); default 1.
    pub seed: Option<i64>,
    /// What scatters: a list of `"ballast.stiffness"`, `"pad.stiffness"`; default both.
    pub apply_to: Option<Vec<String>>,
}

/// A `[[hanging_sleeper]]` table as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HangingSleeperTable {
    /// Sleeper index (0 is the middle sleeper).
    pub sleeper: i64,
    /// Gap [m] >= 0 the sleeper moves down before its ballast carries it.
    pub gap: f64,
    /// The ballast pushes but never pulls; `true` is the default and the only choice.
    pub tensionless: Option<bool>,
}

impl ZoneTable {
    fn to_zone(&self, z: usize) -> Result<Zone> {
        let key = |k: &str| format!("zone[{z}].{k}");
        let range = match (self.from, self.to, &self.sleepers) {
            (Some(from), Some(to), None) => ZoneRange::Positions { from, to },
            (None, None, Some(list)) => match list.as_slice() {
                [first, last] => ZoneRange::Sleepers {
                    first: *first,
                    last: *last,
                },
                _ => {
                    return Err(Error::invalid(
                        &key("sleepers"),
                        format!("{list:?}"),
                        "[first, last]: two sleeper indices (0 is the middle sleeper)",
                    ))
                }
            },
            (_, _, Some(_)) => {
                return Err(Error::invalid(
                    &key("sleepers"),
                    "(given with from/to)",
                    "give either from and to [m] or sleepers = [first, last], not both",
                ))
            }
            (None, _, None) => {
                return Err(Error::MissingParameter {
                    key: key("from"),
                    allowed: "a zone needs from and to [m], or sleepers = [first, last]".into(),
                })
            }
            (Some(_), None, None) => {
                return Err(Error::MissingParameter {
                    key: key("to"),
                    allowed: "a zone needs from and to [m], or sleepers = [first, last]".into(),
                })
            }
        };
        let pad = self.pad.clone().unwrap_or_default();
        let ballast = self.ballast.clone().unwrap_or_default();
        let sleeper = self.sleeper.clone().unwrap_or_default();
        let values: Vec<(Property, f64)> = [
            (Property::PadStiffness, pad.stiffness),
            (Property::PadDamping, pad.damping),
            (Property::BallastStiffness, ballast.stiffness),
            (Property::BallastDamping, ballast.damping),
            (Property::SleeperMass, sleeper.mass),
        ]
        .into_iter()
        .filter_map(|(p, v)| v.map(|v| (p, v)))
        .collect();
        Ok(Zone {
            range,
            values,
            ramp: match self.ramp.unwrap_or(RampName::Step) {
                RampName::Step => Ramp::Step,
                RampName::Linear => Ramp::Linear,
                RampName::Cosine => Ramp::Cosine,
            },
            ramp_length: self.ramp_length.unwrap_or(0.0),
        })
    }
}

impl VariationTable {
    fn to_variation(&self) -> Result<Variation> {
        let seed = self.seed.unwrap_or(1);
        let seed = u64::try_from(seed)
            .map_err(|_| Error::invalid("variation.seed", seed, "an integer >= 0"))?;
        let (mut ballast, mut pad) = (true, true);
        if let Some(list) = &self.apply_to {
            ballast = false;
            pad = false;
            for name in list {
                match name.as_str() {
                    "ballast.stiffness" => ballast = true,
                    "pad.stiffness" => pad = true,
                    other => {
                        return Err(Error::invalid(
                            "variation.apply_to",
                            other,
                            "a list of \"ballast.stiffness\", \"pad.stiffness\"",
                        ))
                    }
                }
            }
        }
        let v = Variation {
            cov: self.cov,
            correlation_length: self.correlation_length.unwrap_or(0.0),
            seed,
            ballast,
            pad,
        };
        require_non_negative("variation.cov", v.cov, "[-]")?;
        require_non_negative("variation.correlation_length", v.correlation_length, "[m]")?;
        Ok(v)
    }
}

impl HangingSleeperTable {
    fn to_hanging(&self, index: usize) -> Result<HangingSleeper> {
        let key = |k: &str| format!("hanging_sleeper[{index}].{k}");
        require_non_negative(&key("gap"), self.gap, "[m]")?;
        if self.tensionless == Some(false) {
            return Err(Error::invalid(
                &key("tensionless"),
                false,
                "a hanging sleeper's ballast pushes but never pulls: tensionless = true (the \
                 default); a ballast that also pulls is the uniform [ballast] table",
            ));
        }
        Ok(HangingSleeper {
            sleeper: self.sleeper,
            gap: self.gap,
        })
    }
}

/// Converts the tables (without the mesh: positions and indices are checked against it by
/// [`crate::support_line::SupportLine::build`] and the run's validation).
pub fn support_spec(
    zones: &[ZoneTable],
    variation: Option<&VariationTable>,
) -> Result<SupportSpec> {
    Ok(SupportSpec {
        zones: zones
            .iter()
            .enumerate()
            .map(|(z, t)| t.to_zone(z))
            .collect::<Result<_>>()?,
        variation: variation.map(VariationTable::to_variation).transpose()?,
    })
}

/// Converts the `[[hanging_sleeper]]` tables; two on one sleeper is an error.
pub fn hanging_sleepers(tables: &[HangingSleeperTable]) -> Result<Vec<HangingSleeper>> {
    let list: Vec<HangingSleeper> = tables
        .iter()
        .enumerate()
        .map(|(i, t)| t.to_hanging(i))
        .collect::<Result<_>>()?;
    for (i, h) in list.iter().enumerate() {
        if let Some(j) = list[..i].iter().position(|g| g.sleeper == h.sleeper) {
            return Err(Error::invalid(
                &format!("hanging_sleeper[{i}].sleeper"),
                h.sleeper,
                &format!("sleeper {} already hangs (hanging_sleeper[{j}])", h.sleeper),
            ));
        }
    }
    Ok(list)
}
