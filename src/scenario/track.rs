//! The track tables of a scenario (`[track]`, `[rail]`, `[pad]`, `[sleeper]`, `[ballast]`,
//! declared in [`super::schema::track`]) read into a [`Track`].

use super::pad::read_pad;
use super::schema::{FloatOrList, Reader};
use crate::error::{Error, Result};
use crate::track::{
    require_width_fits, Ballast, BeamTheory, Rail, Rails, Sleeper, Track,
    DEFAULT_RAIL_SEAT_DISTANCE,
};

/// The track of a scenario and, for an uneven spacing, its span lengths [m].
#[derive(Debug, Clone)]
pub struct TrackParts {
    /// The track (for a list of spans its spacing is their mean).
    pub track: Track,
    /// `[sleeper] spacing` given as a list: the length of every span [m].
    pub spans: Option<Vec<f64>>,
}

/// A table the scenario must have: a missing one is named with what it holds.
pub fn required_table<'a>(root: &Reader<'a>, name: &str) -> Result<Reader<'a>> {
    root.table(name)?.ok_or_else(|| {
        let meaning = root
            .document()
            .schema()
            .table(name)
            .map_or("", |t| t.meaning);
        Error::MissingParameter {
            key: name.to_string(),
            allowed: format!(
                "missing field `{name}`: a scenario needs the [{name}] table ({meaning})"
            ),
        }
    })
}

/// Reads and checks the track tables of the scenario's top level `root`.
pub fn read_track(root: &Reader<'_>) -> Result<TrackParts> {
    let rails =
        match root.table("track")? {
            None => Rails::One,
            Some(t) => {
                t.finish()?;
                match t.i64("rails")?.unwrap_or(1) {
                    1 => Rails::One,
                    2 => Rails::Two,
                    other => return Err(t.invalid(
                        "rails",
                        other,
                        "must be 1 (one rail on half sleepers) or 2 (both rails on sleepers that \
                         bounce and roll)",
                    )),
                }
            }
        };
    let rail = read_rail(&mut required_table(root, "rail")?)?;
    let pad = read_pad(&mut required_table(root, "pad")?)?;
    let s = required_table(root, "sleeper")?;
    s.finish()?;
    let b = required_table(root, "ballast")?;
    b.finish()?;

    let length = s.f64("length")?;
    let mass =
        match (s.f64("mass")?, s.f64("mass_per_length")?, length) {
            (Some(_), Some(v), _) => return Err(s.invalid(
                "mass_per_length",
                v,
                "give either sleeper.mass or sleeper.mass_per_length with sleeper.length, not both",
            )),
            (Some(m), None, _) => m,
            (None, Some(mpl), Some(len)) => mpl * len,
            (None, Some(_), None) => {
                return Err(s.missing("length", "sleeper.mass_per_length needs sleeper.length [m]"))
            }
            (None, None, _) => return Err(s.missing(
                "mass",
                "give sleeper.mass [kg] (whole sleeper) or sleeper.mass_per_length [kg/m] with \
                 sleeper.length [m]",
            )),
        };
    let (spacing, spans) = match s.f64_or_list("spacing")? {
        None => return Err(s.missing_required("spacing")),
        Some(FloatOrList::One(h)) => (h, None),
        Some(FloatOrList::List(spans)) => {
            if spans.is_empty() {
                return Err(s.invalid(
                    "spacing",
                    "[]",
                    "one spacing [m], or a list of mesh.sleepers - 1 span lengths [m]",
                ));
            }
            (spans.iter().sum::<f64>() / spans.len() as f64, Some(spans))
        }
    };
    let bar = length.map(|len| len * len / 12.0);
    let sleeper = Sleeper {
        spacing,
        mass,
        length,
        rail_seat_distance: s
            .f64("rail_seat_distance")?
            .unwrap_or(DEFAULT_RAIL_SEAT_DISTANCE),
        roll: s.bool("roll")?.unwrap_or(true),
        rotational_inertia: s.f64("rotational_inertia")?.or(bar.map(|b| mass * b)),
    };
    sleeper.validate().map_err(|e| s.within(e))?;

    // A ballast value under the whole sleeper, or per length of sleeper (times its length).
    let either = |whole_key: &str, pl_key: &str, unit: &str, pl_unit: &str| -> Result<f64> {
        match (b.f64(whole_key)?, b.f64(pl_key)?) {
            (Some(_), Some(v)) => Err(b.invalid(
                pl_key,
                v,
                &format!("give either ballast.{whole_key} or ballast.{pl_key}, not both"),
            )),
            (Some(v), None) => Ok(v),
            (None, Some(v)) => length
                .map(|len| v * len)
                .ok_or_else(|| Error::MissingParameter {
                    key: "sleeper.length".into(),
                    allowed: format!("ballast.{pl_key} needs sleeper.length [m]"),
                }),
            (None, None) => Err(b.missing(
                whole_key,
                &format!(
                    "give ballast.{whole_key} {unit} (whole sleeper) or ballast.{pl_key} {pl_unit}"
                ),
            )),
        }
    };
    let stiffness = either("stiffness", "stiffness_per_length", "[N/m]", "[N/m^2]")?;
    let damping = either("damping", "damping_per_length", "[N s/m]", "[N s/m^2]")?;
    let ballast = Ballast {
        stiffness,
        damping,
        loss_factor: b.f64("loss_factor")?.unwrap_or(0.0),
        rotational_stiffness: b
            .f64("rotational_stiffness")?
            .or(bar.map(|x| stiffness * x)),
        rotational_damping: b.f64("rotational_damping")?.or(bar.map(|x| damping * x)),
    };
    ballast.validate().map_err(|e| b.within(e))?;
    if let Some(spans) = &spans {
        require_width_fits(pad.width, spans, "sleeper.spacing")?;
    }
    Ok(TrackParts {
        track: Track::new(rails, rail, pad, sleeper, ballast)?,
        spans,
    })
}

/// Reads and checks `[rail]`.
fn read_rail(r: &mut Reader<'_>) -> Result<Rail> {
    let beam = r.required_choice("beam")?;
    r.set_kind(beam);
    r.finish()?;
    let beam = match beam {
        "timoshenko" => {
            let need = |key: &str, unit: &str| -> Result<f64> {
                r.f64(key)?.ok_or_else(|| {
                    r.missing(
                        key,
                        &format!(
                            "a Timoshenko rail needs shear_modulus, shear_coefficient and area; \
                             give rail.{key} {unit}"
                        ),
                    )
                })
            };
            BeamTheory::Timoshenko {
                shear_modulus: need("shear_modulus", "[Pa]")?,
                shear_coefficient: need("shear_coefficient", "[-]")?,
                area: need("area", "[m^2]")?,
            }
        }
        _ => BeamTheory::EulerBernoulli,
    };
    let rail = Rail {
        beam,
        youngs_modulus: r.required_f64("youngs_modulus")?,
        second_moment: r.required_f64("second_moment")?,
        mass_per_length: r.required_f64("mass_per_length")?,
        damping_per_length: r.f64("damping_per_length")?.unwrap_or(0.0),
        loss_factor: r.f64("loss_factor")?.unwrap_or(0.0),
    };
    rail.validate().map_err(|e| r.within(e))?;
    Ok(rail)
}
