//! Scenario files (TOML): the schema, its parsing and its checks.
//!
//! A scenario holds the track tables `[rail]`, `[pad]`, `[sleeper]`, `[ballast]` (see the
//! README for every key, unit and default) and, for a time-domain run, `[mesh]`, `[time]`,
//! `[[load]]` and `[output]` (keys, units and defaults in [`crate::timedomain::scenario`]); a
//! file with `[time]` gives [`Scenario::run`]. Unknown keys are errors; every value is checked
//! and an error names the key, the value, what is allowed and the file's line.

use std::path::{Path, PathBuf};

pub mod keypath;
pub mod schema;
pub mod supports;
pub mod vehicles;

use serde::Deserialize;

use crate::error::{Error, Result};
pub use crate::pad::scenario::PadTable;
use crate::timedomain::scenario::{LoadTable, MeshTable, OutputTable, RunSpec, TimeTable};
use crate::track::{Ballast, BeamTheory, Rail, Rails, Sleeper, Track, DEFAULT_RAIL_SEAT_DISTANCE};

/// The `[rail]` table as written in a scenario file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RailTable {
    /// `"euler-bernoulli"` or `"timoshenko"`.
    pub beam: BeamKind,
    /// Young's modulus [Pa].
    pub youngs_modulus: f64,
    /// Second moment of area [m^4].
    pub second_moment: f64,
    /// Mass per unit length [kg/m].
    pub mass_per_length: f64,
    /// Viscous damping per unit length [N s/m^2]; default 0.
    #[serde(default)]
    pub damping_per_length: f64,
    /// Hysteretic loss factor on E and G [-]; default 0 (frequency domain only).
    #[serde(default)]
    pub loss_factor: f64,
    /// Shear modulus [Pa]; Timoshenko only.
    pub shear_modulus: Option<f64>,
    /// Shear coefficient [-]; Timoshenko only.
    pub shear_coefficient: Option<f64>,
    /// Cross-section area [m^2]; Timoshenko only.
    pub area: Option<f64>,
}

/// The beam theory key of `[rail]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BeamKind {
    /// Euler-Bernoulli beam.
    EulerBernoulli,
    /// Timoshenko beam.
    Timoshenko,
}

/// The `[track]` table: the model's layout.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackTable {
    /// Number of rails: 1 (one rail on half sleepers, the default) or 2.
    pub rails: Option<i64>,
}

/// `[sleeper] spacing`: one spacing [m], or (runs only) the length of every span [m], left to
/// right (uneven spacing).
#[derive(Debug, Clone, PartialEq)]
pub enum SpacingValue {
    /// One spacing [m]: the period of the track.
    One(f64),
    /// One length per span [m] (`mesh.sleepers - 1` of them), the middle sleeper at x = 0.
    Spans(Vec<f64>),
}

impl<'de> Deserialize<'de> for SpacingValue {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = SpacingValue;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a spacing [m] or a list of span lengths [m]")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> std::result::Result<Self::Value, E> {
                Ok(SpacingValue::One(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> std::result::Result<Self::Value, E> {
                Ok(SpacingValue::One(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> std::result::Result<Self::Value, E> {
                Ok(SpacingValue::One(v as f64))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> std::result::Result<Self::Value, A::Error> {
                let mut spans = Vec::new();
                while let Some(h) = seq.next_element::<f64>()? {
                    spans.push(h);
                }
                Ok(SpacingValue::Spans(spans))
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// The `[sleeper]` table: `spacing` and either `mass` or `mass_per_length` with `length`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SleeperTable {
    /// Sleeper spacing [m], or a list of span lengths [m] (uneven spacing, runs only).
    pub spacing: SpacingValue,
    /// Mass of the whole sleeper [kg].
    pub mass: Option<f64>,
    /// Sleeper mass per unit length [kg/m] (with `length`).
    pub mass_per_length: Option<f64>,
    /// Sleeper length [m].
    pub length: Option<f64>,
    /// Distance between the rail seats `l_P` [m]; default 1.435 (two rails).
    pub rail_seat_distance: Option<f64>,
    /// Whether the sleeper rolls; default true (two rails).
    pub roll: Option<bool>,
    /// Roll inertia about the centre [kg m^2]; default `m l_S^2 / 12` (two rails).
    pub rotational_inertia: Option<f64>,
}

/// The `[ballast]` table: under the whole sleeper, or per length of sleeper.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BallastTable {
    /// Stiffness under the whole sleeper [N/m].
    pub stiffness: Option<f64>,
    /// Viscous damping under the whole sleeper [N s/m].
    pub damping: Option<f64>,
    /// Stiffness per unit length of sleeper [N/m^2].
    pub stiffness_per_length: Option<f64>,
    /// Viscous damping per unit length of sleeper [N s/m^2].
    pub damping_per_length: Option<f64>,
    /// Hysteretic loss factor [-]; default 0.
    #[serde(default)]
    pub loss_factor: f64,
    /// Rotational stiffness against roll [N m/rad]; default `k l_S^2 / 12` (two rails).
    pub rotational_stiffness: Option<f64>,
    /// Rotational damping against roll [N m s/rad]; default `c l_S^2 / 12` (two rails).
    pub rotational_damping: Option<f64>,
}

/// All tables of a scenario file: the track (`[rail]`, `[pad]`, `[sleeper]`, `[ballast]`) and,
/// for a time-domain run, `[mesh]`, `[time]`, `[[load]]` and `[output]` (see
/// [`crate::timedomain::scenario`]). A file without `[time]` is a frequency-domain scenario.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioTables {
    /// `[track]`: one or two rails.
    #[serde(default)]
    pub track: TrackTable,
    /// `[rail]`.
    pub rail: RailTable,
    /// `[pad]`.
    pub pad: PadTable,
    /// `[sleeper]`.
    pub sleeper: SleeperTable,
    /// `[ballast]`.
    pub ballast: BallastTable,
    /// `[mesh]` of a time-domain run.
    pub mesh: Option<MeshTable>,
    /// `[time]`: its presence makes the scenario a time-domain run.
    pub time: Option<TimeTable>,
    /// `[[load]]` tables of a time-domain run.
    #[serde(default)]
    pub load: Vec<LoadTable>,
    /// `[output]` of a time-domain run.
    pub output: Option<OutputTable>,
    /// `[[vehicle]]`, `[contact]`, `[[irregularity]]` and `[[wheel_defect]]` of a time-domain
    /// run: read against their declarations by [`vehicles::read_vehicle_tables`] (here only
    /// let through).
    #[serde(default)]
    pub vehicle: Option<toml::Value>,
    /// See `vehicle`.
    #[serde(default)]
    pub contact: Option<toml::Value>,
    /// See `vehicle`.
    #[serde(default)]
    pub irregularity: Option<toml::Value>,
    /// See `vehicle`.
    #[serde(default)]
    pub wheel_defect: Option<toml::Value>,
    /// `[[zone]]` tables of a run: supports that differ along the track.
    #[serde(default)]
    pub zone: Vec<supports::ZoneTable>,
    /// `[variation]` of a run: random scatter of the support stiffness per sleeper.
    pub variation: Option<supports::VariationTable>,
    /// `[[hanging_sleeper]]` tables of a run.
    #[serde(default)]
    pub hanging_sleeper: Vec<supports::HangingSleeperTable>,
}

/// Former name of [`ScenarioTables`].
pub type TrackTables = ScenarioTables;

/// A parsed and checked scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// The file it came from.
    pub path: PathBuf,
    /// The file's text, kept for provenance (written into result files).
    pub text: String,
    /// The track.
    pub track: Track,
    /// The time-domain run, when the file has a `[time]` table.
    pub run: Option<RunSpec>,
}

impl Scenario {
    /// Checks that the track is periodic, as the Floquet (frequency-domain) commands need: an
    /// uneven `[sleeper] spacing` (a list of spans) is an error naming the key.
    pub fn require_periodic(&self) -> Result<()> {
        match self.run.as_ref().and_then(|r| r.spans.as_ref()) {
            None => Ok(()),
            Some(spans) => Err(Error::invalid(
                "sleeper.spacing",
                format!("(a list of {})", spans.len()),
                "the Floquet (frequency-domain) commands need one periodic spacing [m]; a list \
                 of spans is for the finite track of trackdyn run, static and fe-receptance",
            )),
        }
    }

    /// Reads, parses and checks a scenario file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::Parse {
            path: path.to_path_buf(),
            message: format!("cannot read the scenario file: {e}"),
        })?;
        Self::from_str(&text, path)
    }

    /// Parses and checks scenario text; `path` is used in messages only.
    pub fn from_str(text: &str, path: &Path) -> Result<Self> {
        let tables: ScenarioTables = toml::from_str(text).map_err(|e| Error::Parse {
            path: path.to_path_buf(),
            message: e.to_string().trim_end().to_string(),
        })?;
        let in_file = |e: Error| match e {
            // The reader's unknown-key errors name the file already.
            Error::Parse { .. } => e,
            e => Error::InFile {
                path: path.to_path_buf(),
                source: Box::new(locate(e, text)),
            },
        };
        let track = tables.to_track().map_err(in_file)?;
        let run = tables.run_spec(&track, path, text).map_err(in_file)?;
        Ok(Scenario {
            path: path.to_path_buf(),
            text: text.to_string(),
            track,
            run,
        })
    }
}

impl ScenarioTables {
    /// The time-domain run described by `[mesh]`, `[time]`, `[[load]]`, `[output]`: `None`
    /// without `[time]` (a frequency-domain scenario); an error when the run tables are given
    /// without `[time]` or do not check out against `track`.
    pub fn run_spec(&self, track: &Track, path: &Path, text: &str) -> Result<Option<RunSpec>> {
        match &self.time {
            None => {
                if let Some(spans) = self.spans() {
                    return Err(Error::invalid(
                        "sleeper.spacing",
                        format!("(a list of {})", spans.len()),
                        "a list of spacings (uneven spacing) describes the finite track of a \
                         time-domain run and needs [mesh], [time] and [[load]]; the Floquet \
                         commands take one periodic spacing [m]",
                    ));
                }
                if !self.zone.is_empty()
                    || self.variation.is_some()
                    || !self.hanging_sleeper.is_empty()
                {
                    return Err(Error::MissingParameter {
                        key: "time".into(),
                        allowed: "[[zone]], [variation] and [[hanging_sleeper]] describe the \
                                  finite track of a time-domain run (the Floquet solvers take \
                                  one periodic support) and need [mesh], [time] and [[load]]"
                            .into(),
                    });
                }
                if self.mesh.is_some()
                    || !self.load.is_empty()
                    || self.output.is_some()
                    || self.has_vehicle_tables()
                {
                    return Err(Error::MissingParameter {
                        key: "time".into(),
                        allowed: "[mesh], [[load]], [output] and the vehicle tables describe a \
                                  time-domain run and need a [time] table with step [s] and \
                                  duration [s]"
                            .into(),
                    });
                }
                Ok(None)
            }
            Some(time) => RunSpec::from_tables(
                self.mesh.as_ref(),
                time,
                &self.load,
                self.output.as_ref(),
                &self.vehicle_tables(path, text)?,
                track,
                self.spans(),
                path,
                text,
            )
            .and_then(|mut spec| {
                spec.supports = supports::support_spec(&self.zone, self.variation.as_ref())?;
                spec.hanging_sleepers = supports::hanging_sleepers(&self.hanging_sleeper)?;
                let more = spec.validate(track)?;
                spec.warnings = more;
                Ok(Some(spec))
            }),
        }
    }

    /// Whether any vehicle table (`[[vehicle]]`, `[contact]`, `[[irregularity]]`,
    /// `[[wheel_defect]]`) is given.
    pub fn has_vehicle_tables(&self) -> bool {
        self.vehicle.is_some()
            || self.contact.is_some()
            || self.irregularity.is_some()
            || self.wheel_defect.is_some()
    }

    /// The vehicle tables of the scenario text `text` (of the file `path`), read and checked
    /// against their declarations.
    pub fn vehicle_tables(&self, path: &Path, text: &str) -> Result<vehicles::VehicleTables> {
        if !self.has_vehicle_tables() {
            return Ok(vehicles::VehicleTables::default());
        }
        let doc = schema::Document::parse(text, path)?;
        vehicles::read_vehicle_tables(&doc.root())
    }

    /// The spacing of the track [m]: `[sleeper] spacing`, or for a list of spans their mean
    /// (the period the Floquet commands would take, which refuse a list). Errors name a
    /// non-positive entry `sleeper.spacing[i]`, or an empty list.
    fn mean_spacing(&self) -> Result<f64> {
        match &self.sleeper.spacing {
            SpacingValue::One(h) => Ok(*h),
            SpacingValue::Spans(spans) => {
                if spans.is_empty() {
                    return Err(Error::invalid(
                        "sleeper.spacing",
                        "[]",
                        "one spacing [m], or a list of mesh.sleepers - 1 span lengths [m]",
                    ));
                }
                for (i, &h) in spans.iter().enumerate() {
                    crate::error::require_positive(&format!("sleeper.spacing[{i}]"), h, "[m]")?;
                }
                Ok(spans.iter().sum::<f64>() / spans.len() as f64)
            }
        }
    }

    /// The span lengths of `[sleeper] spacing` given as a list [m]; `None` for one spacing.
    pub fn spans(&self) -> Option<&[f64]> {
        match &self.sleeper.spacing {
            SpacingValue::One(_) => None,
            SpacingValue::Spans(spans) => Some(spans),
        }
    }

    /// Builds and checks the track.
    pub fn to_track(&self) -> Result<Track> {
        let r = &self.rail;
        let beam = match r.beam {
            BeamKind::EulerBernoulli => {
                for (key, value) in [
                    ("rail.shear_modulus", r.shear_modulus),
                    ("rail.shear_coefficient", r.shear_coefficient),
                    ("rail.area", r.area),
                ] {
                    if let Some(v) = value {
                        return Err(Error::invalid(
                            key,
                            v,
                            "only a Timoshenko rail (beam = \"timoshenko\") takes shear data",
                        ));
                    }
                }
                BeamTheory::EulerBernoulli
            }
            BeamKind::Timoshenko => {
                let need = |key: &str, v: Option<f64>, unit: &str| {
                    v.ok_or_else(|| Error::MissingParameter {
                        key: key.to_string(),
                        allowed: format!(
                            "a Timoshenko rail needs shear_modulus, shear_coefficient and area; give {key} {unit}"
                        ),
                    })
                };
                BeamTheory::Timoshenko {
                    shear_modulus: need("rail.shear_modulus", r.shear_modulus, "[Pa]")?,
                    shear_coefficient: need("rail.shear_coefficient", r.shear_coefficient, "[-]")?,
                    area: need("rail.area", r.area, "[m^2]")?,
                }
            }
        };
        let rail = Rail {
            beam,
            youngs_modulus: r.youngs_modulus,
            second_moment: r.second_moment,
            mass_per_length: r.mass_per_length,
            damping_per_length: r.damping_per_length,
            loss_factor: r.loss_factor,
        };
        rail.validate()?;
        let rails = match self.track.rails.unwrap_or(1) {
            1 => Rails::One,
            2 => Rails::Two,
            other => {
                return Err(Error::invalid(
                    "track.rails",
                    other,
                    "must be 1 (one rail on half sleepers) or 2 (both rails on sleepers that \
                     bounce and roll)",
                ))
            }
        };
        let pad = self.pad.to_pad()?;

        let s = &self.sleeper;
        if let Some(length) = s.length {
            crate::error::require_positive("sleeper.length", length, "[m]")?;
        }
        let mass = match (s.mass, s.mass_per_length, s.length) {
            (Some(_), Some(v), _) => {
                return Err(Error::invalid(
                    "sleeper.mass_per_length",
                    v,
                    "give either sleeper.mass or sleeper.mass_per_length with sleeper.length, not both",
                ))
            }
            (Some(m), None, _) => m,
            (None, Some(mpl), Some(len)) => {
                crate::error::require_positive("sleeper.mass_per_length", mpl, "[kg/m]")?;
                mpl * len
            }
            (None, Some(_), None) => {
                return Err(Error::MissingParameter {
                    key: "sleeper.length".into(),
                    allowed: "sleeper.mass_per_length needs sleeper.length [m]".into(),
                })
            }
            (None, None, _) => {
                return Err(Error::MissingParameter {
                    key: "sleeper.mass".into(),
                    allowed: "give sleeper.mass [kg] (whole sleeper) or sleeper.mass_per_length [kg/m] with sleeper.length [m]".into(),
                })
            }
        };
        let bar = s.length.map(|len| len * len / 12.0);
        let sleeper = Sleeper {
            spacing: self.mean_spacing()?,
            mass,
            length: s.length,
            rail_seat_distance: s.rail_seat_distance.unwrap_or(DEFAULT_RAIL_SEAT_DISTANCE),
            roll: s.roll.unwrap_or(true),
            rotational_inertia: s.rotational_inertia.or(bar.map(|b| mass * b)),
        };
        sleeper.validate()?;

        let b = &self.ballast;
        let per_length = |key: &str, v: f64, unit: &str| -> Result<f64> {
            crate::error::require_non_negative(key, v, unit)?;
            s.length
                .map(|len| v * len)
                .ok_or_else(|| Error::MissingParameter {
                    key: "sleeper.length".into(),
                    allowed: format!("{key} needs sleeper.length [m]"),
                })
        };
        let either = |whole_key: &str,
                      whole: Option<f64>,
                      pl_key: &str,
                      pl: Option<f64>,
                      unit: &str,
                      pl_unit: &str|
         -> Result<f64> {
            match (whole, pl) {
                (Some(_), Some(v)) => Err(Error::invalid(
                    pl_key,
                    v,
                    &format!("give either {whole_key} or {pl_key}, not both"),
                )),
                (Some(v), None) => Ok(v),
                (None, Some(v)) => per_length(pl_key, v, pl_unit),
                (None, None) => Err(Error::MissingParameter {
                    key: whole_key.into(),
                    allowed: format!(
                        "give {whole_key} {unit} (whole sleeper) or {pl_key} {pl_unit}"
                    ),
                }),
            }
        };
        let ballast = Ballast {
            stiffness: either(
                "ballast.stiffness",
                b.stiffness,
                "ballast.stiffness_per_length",
                b.stiffness_per_length,
                "[N/m]",
                "[N/m^2]",
            )?,
            damping: either(
                "ballast.damping",
                b.damping,
                "ballast.damping_per_length",
                b.damping_per_length,
                "[N s/m]",
                "[N s/m^2]",
            )?,
            loss_factor: b.loss_factor,
            rotational_stiffness: None,
            rotational_damping: None,
        };
        let ballast = Ballast {
            rotational_stiffness: b
                .rotational_stiffness
                .or(bar.map(|x| ballast.stiffness * x)),
            rotational_damping: b.rotational_damping.or(bar.map(|x| ballast.damping * x)),
            ..ballast
        };
        let stiffness_key = if b.stiffness.is_some() {
            "ballast.stiffness"
        } else {
            "ballast.stiffness_per_length"
        };
        if !(ballast.stiffness.is_finite() && ballast.stiffness > 0.0) {
            return Err(Error::invalid(
                stiffness_key,
                b.stiffness.or(b.stiffness_per_length).unwrap_or(f64::NAN),
                "must be a finite number > 0",
            ));
        }
        ballast.validate()?;
        Track::new(rails, rail, pad, sleeper, ballast)
    }
}

/// Adds the line of the offending key (found in the scenario text) to an error.
pub fn locate(error: Error, text: &str) -> Error {
    match error {
        Error::InvalidParameter {
            key,
            value,
            allowed,
            line: None,
        } => {
            let line = find_key_line(text, &key);
            Error::InvalidParameter {
                key,
                value,
                allowed,
                line,
            }
        }
        other => other,
    }
}

/// 1-based line of `table.key` (dotted path; the last part is the key, the rest the table
/// header) in TOML text, if it can be found by a plain scan of `[table]` headers and
/// `key = value` lines. Array-of-tables headers (`[[load]]`) match the first such table
/// unless the path carries an index (`load[1].force`).
pub fn find_key_line(text: &str, dotted: &str) -> Option<usize> {
    let (table, key) = match dotted.rsplit_once('.') {
        Some((t, k)) => (t, k),
        None => ("", dotted),
    };
    let (table_name, index) = match table.split_once('[') {
        Some((name, rest)) => (name, rest.trim_end_matches(']').parse::<usize>().ok()),
        None => (table, None),
    };
    let mut in_table = table_name.is_empty();
    let mut seen = 0usize;
    for (n, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if line.starts_with('[') {
            let name = line
                .trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim();
            in_table = name == table_name;
            if in_table && line.starts_with("[[") {
                in_table = index.map_or(seen == 0, |i| i == seen);
                seen += 1;
            }
            continue;
        }
        if in_table {
            if let Some((k, _)) = line.split_once('=') {
                if k.trim() == key {
                    return Some(n + 1);
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_lines_of_keys_in_tables() {
        let text = "[rail]\nbeam = \"x\"\n\n[pad]\nstiffness = 1\n[[load]]\nforce=1\n[[load]]\nforce = 2\n";
        assert_eq!(find_key_line(text, "pad.stiffness"), Some(5));
        assert_eq!(find_key_line(text, "rail.beam"), Some(2));
        assert_eq!(find_key_line(text, "load.force"), Some(7));
        assert_eq!(find_key_line(text, "load[1].force"), Some(9));
        assert_eq!(find_key_line(text, "pad.damping"), None);
    }
}
