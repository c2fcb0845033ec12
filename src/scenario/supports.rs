//! The tables of a run scenario that make its supports vary along the track: `[[zone]]`,
//! `[variation]` and `[[hanging_sleeper]]` (declared in [`super::schema::supports`]; the model
//! in [`crate::support_line`]).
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

use super::schema::Reader;
use crate::error::Result;
pub use crate::support_line::HangingSleeper;
use crate::support_line::{Property, Ramp, SupportSpec, Variation, Zone, ZoneRange};

/// Reads one `[[zone]]` table.
fn read_zone(z: &Reader<'_>) -> Result<Zone> {
    z.finish()?;
    let (pad, ballast, sleeper) = (z.table("pad")?, z.table("ballast")?, z.table("sleeper")?);
    for sub in [&pad, &ballast, &sleeper].into_iter().flatten() {
        sub.finish()?;
    }
    let range = match (z.f64("from")?, z.f64("to")?, z.i64_list("sleepers")?) {
        (Some(from), Some(to), None) => ZoneRange::Positions { from, to },
        (None, None, Some(list)) => match list.as_slice() {
            [first, last] => ZoneRange::Sleepers {
                first: *first,
                last: *last,
            },
            _ => {
                return Err(z.invalid(
                    "sleepers",
                    format!("{list:?}"),
                    "[first, last]: two sleeper indices (0 is the middle sleeper)",
                ))
            }
        },
        (_, _, Some(_)) => {
            return Err(z.invalid(
                "sleepers",
                "(given with from/to)",
                "give either from and to [m] or sleepers = [first, last], not both",
            ))
        }
        (None, _, None) => {
            return Err(z.missing(
                "from",
                "a zone needs from and to [m], or sleepers = [first, last]",
            ))
        }
        (Some(_), None, None) => {
            return Err(z.missing(
                "to",
                "a zone needs from and to [m], or sleepers = [first, last]",
            ))
        }
    };
    let value = |table: &Option<Reader<'_>>, key: &str| -> Result<Option<f64>> {
        match table {
            Some(t) => t.f64(key),
            None => Ok(None),
        }
    };
    let values: Vec<(Property, f64)> = [
        (Property::PadStiffness, value(&pad, "stiffness")?),
        (Property::PadDamping, value(&pad, "damping")?),
        (Property::BallastStiffness, value(&ballast, "stiffness")?),
        (Property::BallastDamping, value(&ballast, "damping")?),
        (Property::SleeperMass, value(&sleeper, "mass")?),
    ]
    .into_iter()
    .filter_map(|(p, v)| v.map(|v| (p, v)))
    .collect();
    Ok(Zone {
        range,
        values,
        ramp: match z.choice("ramp")?.unwrap_or("step") {
            "linear" => Ramp::Linear,
            "cosine" => Ramp::Cosine,
            _ => Ramp::Step,
        },
        ramp_length: z.f64("ramp_length")?.unwrap_or(0.0),
    })
}

/// Reads `[variation]`.
fn read_variation(v: &Reader<'_>) -> Result<Variation> {
    v.finish()?;
    v.choice("distribution")?;
    let seed = v.i64("seed")?.unwrap_or(1);
    let seed = u64::try_from(seed).map_err(|_| v.invalid("seed", seed, "an integer >= 0"))?;
    let (mut ballast, mut pad) = (true, true);
    if let Some(list) = v.text_list("apply_to")? {
        ballast = false;
        pad = false;
        for name in list {
            match name {
                "ballast.stiffness" => ballast = true,
                "pad.stiffness" => pad = true,
                other => {
                    return Err(v.invalid(
                        "apply_to",
                        other,
                        "a list of \"ballast.stiffness\", \"pad.stiffness\"",
                    ))
                }
            }
        }
    }
    Ok(Variation {
        cov: v.required_f64("cov")?,
        correlation_length: v.f64("correlation_length")?.unwrap_or(0.0),
        seed,
        ballast,
        pad,
    })
}

/// Reads one `[[hanging_sleeper]]` table.
fn read_hanging(h: &Reader<'_>) -> Result<HangingSleeper> {
    h.finish()?;
    let sleeper = h.required_i64("sleeper")?;
    let gap = h.required_f64("gap")?;
    if h.bool("tensionless")? == Some(false) {
        return Err(h.invalid(
            "tensionless",
            false,
            "a hanging sleeper's ballast pushes but never pulls: tensionless = true (the \
             default); a ballast that also pulls is the uniform [ballast] table",
        ));
    }
    Ok(HangingSleeper { sleeper, gap })
}

/// Reads `[[zone]]` and `[variation]` of the scenario's top level `root` (without the mesh:
/// positions and indices are checked against it by
/// [`crate::support_line::SupportLine::build`] and the run's validation).
pub fn support_spec(root: &Reader<'_>) -> Result<SupportSpec> {
    Ok(SupportSpec {
        zones: root
            .tables("zone")?
            .iter()
            .map(read_zone)
            .collect::<Result<_>>()?,
        variation: root
            .table("variation")?
            .as_ref()
            .map(read_variation)
            .transpose()?,
    })
}

/// Reads the `[[hanging_sleeper]]` tables; two on one sleeper is an error.
pub fn hanging_sleepers(root: &Reader<'_>) -> Result<Vec<HangingSleeper>> {
    let tables = root.tables("hanging_sleeper")?;
    let list: Vec<HangingSleeper> = tables.iter().map(read_hanging).collect::<Result<_>>()?;
    for (i, h) in list.iter().enumerate() {
        if let Some(j) = list[..i].iter().position(|g| g.sleeper == h.sleeper) {
            return Err(tables[i].invalid(
                "sleeper",
                h.sleeper,
                &format!("sleeper {} already hangs (hanging_sleeper[{j}])", h.sleeper),
            ));
        }
    }
    Ok(list)
}
