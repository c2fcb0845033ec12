//! The vehicle tables of a run scenario (`[[vehicle]]`, `[contact]`, `[[irregularity]]`,
//! `[[wheel_defect]]`, declared in [`super::schema::vehicles`]) read into domain values, and
//! placed on the run's mesh as its [`InteractionSpec`]: the vehicles with their contact law and
//! wheel defects, and the rail's profile. On a one-rail track a vehicle is the **per-rail
//! half** of a real one; on a two-rail track the same tables describe the same vehicle, its
//! per-rail half mirrored ([`crate::vehicle::VehicleModel::on_two_rails`]), and a
//! `[[wheel_defect]]` is on both wheels of its wheelset.
//!
//! Every key is read through its declaration: the reader checks its type and allowed range,
//! [`Reader::finish`] refuses unknown keys and keys of another kind ("not a key of the wheel
//! (kind = \"wheel\"); a wheel takes speed, start, ..."), and a missing required key is named with
//! its declared meaning. The key reference is `trackdyn keys`.

use std::path::{Path, PathBuf};

use super::schema::Reader;
use crate::contact::ContactLaw;
use crate::error::{Error, Result};
use crate::fe::loads::LoadRail;
use crate::irregularity::{
    DipShape, DippedJoint, FlatShape, MeasuredProfile, RailIrregularity, RailProfile, Sinusoid,
    Spectrum, WheelFlat,
};
use crate::mesh::Mesh;
use crate::timedomain::interaction::VehicleSetup;
pub use crate::timedomain::interaction_spec::{InteractionSpec, SleeperSupport};
use crate::vehicle::{Car, QuarterCar, Vehicle, VehicleKind, STANDARD_GRAVITY};

/// Wheel radius [m] of the default Hertz constant (1.153e11 N/m^1.5).
pub const DEFAULT_WHEEL_RADIUS: f64 = 0.46;

/// One `[[irregularity]]`, read and checked; a spectrum is synthesised on the run's mesh.
#[derive(Debug, Clone)]
enum IrregularitySource {
    /// Ready as read (sinusoid, measured profile, dipped joint).
    Ready(RailIrregularity),
    /// A random profile of a standard spectrum between two wavelengths [m].
    Spectrum {
        spectrum: Spectrum,
        shortest: f64,
        longest: f64,
        seed: u64,
    },
}

/// The vehicle tables of a scenario, read and checked: all but what depends on the run's
/// mesh (the synthesis of random profiles, every irregularity on the track).
#[derive(Debug, Clone, Default)]
pub struct VehicleTables {
    /// The vehicles, in file order.
    vehicles: Vec<Vehicle>,
    /// `[contact]`, when given.
    contact: Option<ContactLaw>,
    /// The irregularities with their instance path (`irregularity[0]`) and rail.
    irregularities: Vec<(String, IrregularitySource, LoadRail)>,
    /// The wheel defects: vehicle index, wheel index (0-based), flat.
    wheel_defects: Vec<(usize, usize, WheelFlat)>,
}

/// The names of the vehicle tables at the top of a scenario.
pub const TABLES: [&str; 4] = ["vehicle", "contact", "irregularity", "wheel_defect"];

/// Whether the scenario (its top level `root`) has any vehicle table.
pub fn given(root: &Reader<'_>) -> bool {
    TABLES.iter().any(|t| root.has(t))
}

/// Reads and checks the vehicle tables of the scenario's top level `root`. `[contact]`,
/// `[[irregularity]]` and `[[wheel_defect]]` need a vehicle.
pub fn read_vehicle_tables(root: &Reader<'_>) -> Result<VehicleTables> {
    let vehicles = root
        .tables("vehicle")?
        .iter()
        .map(read_vehicle)
        .collect::<Result<Vec<_>>>()?;
    if vehicles.is_empty() {
        if let Some(table) = TABLES[1..].iter().find(|t| root.has(t)) {
            return Err(Error::MissingParameter {
                key: "vehicle".into(),
                allowed: format!(
                    "[{table}] acts on the wheels of vehicles: add a [[vehicle]] table"
                ),
            });
        }
    }
    let contact = root
        .table("contact")?
        .map(|c| read_contact(&c))
        .transpose()?;
    let dir = root
        .document()
        .path()
        .parent()
        .unwrap_or(Path::new("."))
        .to_path_buf();
    let irregularities = root
        .tables("irregularity")?
        .iter()
        .map(|r| read_irregularity(r, &dir))
        .collect::<Result<Vec<_>>>()?;
    let mut wheel_defects: Vec<(usize, usize, WheelFlat)> = Vec::new();
    for r in root.tables("wheel_defect")? {
        let (v, w, flat) = read_wheel_defect(&r, &vehicles)?;
        if wheel_defects.iter().any(|(ov, ow, _)| (*ov, *ow) == (v, w)) {
            return Err(r.invalid(
                "wheel",
                w + 1,
                &format!("vehicle[{v}] wheel {} already has a defect", w + 1),
            ));
        }
        wheel_defects.push((v, w, flat));
    }
    Ok(VehicleTables {
        vehicles,
        contact,
        irregularities,
        wheel_defects,
    })
}

/// One `[[vehicle]]`.
fn read_vehicle(r: &Reader<'_>) -> Result<Vehicle> {
    let kind = r.required_choice("kind")?;
    r.finish()?;
    let speed = r.required_f64("speed")?;
    let start = r.required_f64("start")?;
    let gravity = r.f64("gravity")?.unwrap_or(STANDARD_GRAVITY);
    let unsprung_mass = r.required_f64("unsprung_mass")?;
    let kind = match kind {
        "wheel" => VehicleKind::Wheel {
            unsprung_mass,
            static_load: r.required_f64("static_load")?,
        },
        "quarter-car" => VehicleKind::QuarterCar(QuarterCar {
            unsprung_mass,
            primary_stiffness: r.required_f64("primary_stiffness")?,
            primary_damping: r.f64("primary_damping")?.unwrap_or(0.0),
            bogie_mass: r.required_f64("bogie_mass")?,
            secondary_stiffness: r.required_f64("secondary_stiffness")?,
            secondary_damping: r.f64("secondary_damping")?.unwrap_or(0.0),
            body_mass: r.required_f64("body_mass")?,
        }),
        _ => {
            let cars = r.i64("cars")?.unwrap_or(1) as usize;
            let car_spacing = match (cars, r.f64("car_spacing")?) {
                (1, None) => 0.0,
                (1, Some(s)) => {
                    return Err(r.invalid(
                        "car_spacing",
                        s,
                        "a single car (cars = 1) has no car spacing",
                    ))
                }
                (_, Some(s)) => s,
                (_, None) => {
                    return Err(r.missing(
                        "car_spacing",
                        "a train (cars > 1) needs the distance between car centres [m]",
                    ))
                }
            };
            VehicleKind::Car(Car {
                body_mass: r.required_f64("body_mass")?,
                body_pitch_inertia: r.required_f64("body_pitch_inertia")?,
                bogie_mass: r.required_f64("bogie_mass")?,
                bogie_pitch_inertia: r.required_f64("bogie_pitch_inertia")?,
                unsprung_mass,
                primary_stiffness: r.required_f64("primary_stiffness")?,
                primary_damping: r.f64("primary_damping")?.unwrap_or(0.0),
                secondary_stiffness: r.required_f64("secondary_stiffness")?,
                secondary_damping: r.f64("secondary_damping")?.unwrap_or(0.0),
                bogie_spacing: r.required_f64("bogie_spacing")?,
                wheelbase: r.required_f64("wheelbase")?,
                cars,
                car_spacing,
            })
        }
    };
    let vehicle = Vehicle {
        kind,
        speed,
        start,
        gravity,
    };
    vehicle
        .validate(r.path())
        .map_err(|e| r.document().locate(e))?;
    Ok(vehicle)
}

/// `[contact]`.
fn read_contact(r: &Reader<'_>) -> Result<ContactLaw> {
    let model = r.choice("model")?.unwrap_or("hertz");
    let mut r = r.clone();
    r.set_kind(model);
    r.finish()?;
    let law = match model {
        "hertz" => match (r.f64("hertz_constant")?, r.f64("wheel_radius")?) {
            (Some(_), Some(radius)) => {
                return Err(r.invalid(
                    "wheel_radius",
                    radius,
                    "give either contact.hertz_constant or contact.wheel_radius, not both",
                ))
            }
            (Some(constant), None) => ContactLaw::Hertz { constant },
            (None, radius) => {
                ContactLaw::hertz_from_wheel_radius(radius.unwrap_or(DEFAULT_WHEEL_RADIUS))?
            }
        },
        _ => ContactLaw::Linear {
            stiffness: r.required_f64("stiffness")?,
            damping: 0.0,
            tension: r.bool("tension")?.unwrap_or(false),
        },
    };
    law.validate(r.path()).map_err(|e| r.document().locate(e))?;
    Ok(law)
}

/// One `[[irregularity]]`; a relative profile file is taken from `scenario_dir`.
fn read_irregularity(
    r: &Reader<'_>,
    scenario_dir: &Path,
) -> Result<(String, IrregularitySource, LoadRail)> {
    let kind = r.required_choice("kind")?;
    r.finish()?;
    let key = r.path().to_string();
    let locate = |e: Error| r.document().locate(e);
    let rail = match r.choice("rail")? {
        Some("left") => LoadRail::Left,
        Some("right") => LoadRail::Right,
        _ => LoadRail::Both,
    };
    let source = match kind {
        "sinusoid" => {
            let s = Sinusoid {
                wavelength: r.required_f64("wavelength")?,
                amplitude: r.required_f64("amplitude")?,
                from: r.f64("from")?,
                to: r.f64("to")?,
            };
            s.validate(&key).map_err(locate)?;
            IrregularitySource::Ready(RailIrregularity::Sinusoid(s))
        }
        "spectrum" => {
            let name = r.required_text("standard")?;
            let spectrum = Spectrum::from_name(name, &r.key_path("standard")).map_err(locate)?;
            let (lo, hi) = spectrum.fitted_wavelengths();
            IrregularitySource::Spectrum {
                spectrum,
                shortest: r.f64("shortest_wavelength")?.unwrap_or(lo),
                longest: r.f64("longest_wavelength")?.unwrap_or(hi),
                seed: r.i64("seed")?.unwrap_or(0) as u64,
            }
        }
        "profile" => {
            let file = PathBuf::from(r.required_text("file")?);
            let path = if file.is_relative() {
                scenario_dir.join(&file)
            } else {
                file
            };
            let profile = MeasuredProfile::read(&path, &r.key_path("file")).map_err(locate)?;
            IrregularitySource::Ready(RailIrregularity::Measured(profile))
        }
        _ => {
            let at = r.required_f64("at")?;
            let half_width = r.required_f64("half_width")?;
            let shape = match r.choice("shape")? {
                Some("v") => DipShape::V,
                _ => DipShape::Cosine,
            };
            let joint = match (r.f64("depth")?, r.f64("angle")?) {
                (Some(d), None) => DippedJoint::with_depth(at, half_width, d, shape, &key),
                (None, Some(a)) => DippedJoint::with_angle(at, half_width, a, shape, &key),
                (Some(_), Some(a)) => {
                    return Err(r.invalid(
                        "angle",
                        a,
                        "give either depth [m] or angle [rad] of the dip, not both",
                    ))
                }
                (None, None) => {
                    return Err(r.missing(
                        "depth",
                        "a dipped joint needs its depth [m] at the joint or its total kink \
                         angle `angle` [rad]",
                    ))
                }
            }
            .map_err(locate)?;
            IrregularitySource::Ready(RailIrregularity::DippedJoint(joint))
        }
    };
    Ok((key, source, rail))
}

/// One `[[wheel_defect]]` on one of `vehicles`: (vehicle, wheel (0-based), flat).
fn read_wheel_defect(r: &Reader<'_>, vehicles: &[Vehicle]) -> Result<(usize, usize, WheelFlat)> {
    r.required_choice("kind")?;
    r.finish()?;
    let vehicle = r.i64("vehicle")?.unwrap_or(0);
    let v = usize::try_from(vehicle)
        .ok()
        .filter(|&v| v < vehicles.len())
        .ok_or_else(|| {
            r.invalid(
                "vehicle",
                vehicle,
                &format!(
                    "the index of a [[vehicle]] table, 0 .. {} (0-based, as vehicle[0] in \
                     messages)",
                    vehicles.len().saturating_sub(1)
                ),
            )
        })?;
    let wheels = vehicles[v].model().wheel_count();
    let wheel = r.i64("wheel")?.unwrap_or(1);
    let w = usize::try_from(wheel)
        .ok()
        .filter(|&w| w >= 1 && w <= wheels)
        .ok_or_else(|| {
            r.invalid(
                "wheel",
                wheel,
                &format!("vehicle[{v}] has {wheels} wheel(s), numbered from 1 (the leading wheel)"),
            )
        })?;
    let flat = WheelFlat {
        length: r.required_f64("length")?,
        shape: match r.choice("shape")? {
            Some("rounded") => FlatShape::Rounded,
            _ => FlatShape::New,
        },
        wheel_radius: r.required_f64("wheel_radius")?,
        angle: r.f64("angle")?.unwrap_or(0.0),
    };
    flat.validate(r.path())
        .map_err(|e| r.document().locate(e))?;
    Ok((v, w - 1, flat))
}

impl VehicleTables {
    /// True when no vehicle table is given.
    pub fn is_empty(&self) -> bool {
        self.vehicles.is_empty()
    }

    /// Places the vehicles and the irregularities on the run's mesh: random profiles are
    /// synthesised over it, and every irregularity must lie on it.
    pub fn to_spec(&self, mesh: &Mesh) -> Result<InteractionSpec> {
        if self.vehicles.is_empty() {
            return Ok(InteractionSpec::default());
        }
        let law = match self.contact {
            Some(law) => law,
            None => ContactLaw::hertz_from_wheel_radius(DEFAULT_WHEEL_RADIUS)?,
        };
        let parts = self
            .irregularities
            .iter()
            .map(|(key, source, _)| on_mesh(key, source, mesh))
            .collect::<Result<Vec<_>>>()?;
        // Per rail: a part on both rails is the same profile on each.
        let rail_of = |i: usize| self.irregularities[i].2;
        let sided_irregularity = (0..parts.len()).find(|&i| rail_of(i) != LoadRail::Both);
        let on = |side: LoadRail| RailProfile {
            parts: parts
                .iter()
                .enumerate()
                .filter(|(i, _)| rail_of(*i) == LoadRail::Both || rail_of(*i) == side)
                .map(|(_, p)| p.clone())
                .collect(),
        };
        let (profile, right_profile) = match sided_irregularity {
            None => (RailProfile { parts }, None),
            Some(_) => (on(LoadRail::Left), Some(on(LoadRail::Right))),
        };
        let mut setups: Vec<VehicleSetup> = self
            .vehicles
            .iter()
            .map(|&vehicle| VehicleSetup {
                vehicle,
                contact: law,
                defects: Vec::new(),
            })
            .collect();
        for &(v, w, flat) in &self.wheel_defects {
            setups[v].defects.push((w, flat));
        }
        Ok(InteractionSpec {
            vehicles: setups,
            profile,
            right_profile,
            sided_irregularity,
            supports: Vec::new(),
        })
    }
}

/// The irregularity `key` on `mesh`: a spectrum synthesised over it; every part must lie on it.
fn on_mesh(key: &str, source: &IrregularitySource, mesh: &Mesh) -> Result<RailIrregularity> {
    let irregularity = match source {
        IrregularitySource::Ready(part) => part.clone(),
        IrregularitySource::Spectrum {
            spectrum,
            shortest,
            longest,
            seed,
        } => RailIrregularity::Random(spectrum.synthesise(
            *shortest,
            *longest,
            mesh.start(),
            mesh.end() - mesh.start(),
            *seed,
            key,
        )?),
    };
    if let Some((a, b)) = irregularity.extent() {
        let tol = 1e-9;
        // An unbounded end (a sinusoid without `from` or `to`) runs over the whole track.
        let off = (a.is_finite() && a < mesh.start() - tol)
            || (b.is_finite() && b > mesh.end() + tol)
            || b < mesh.start()
            || a > mesh.end();
        if off {
            return Err(Error::invalid(
                key,
                format!("[{a}, {b}] m"),
                &format!(
                    "the irregularity must lie on the meshed track [{}, {}] m",
                    mesh.start(),
                    mesh.end()
                ),
            ));
        }
    }
    Ok(irregularity)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::schema::Document;

    fn parse(text: &str) -> Result<InteractionSpec> {
        let doc = Document::parse(text, Path::new("scenario.toml"))?;
        let mesh = Mesh::new(41, 4, 0.6).unwrap();
        read_vehicle_tables(&doc.root())?.to_spec(&mesh)
    }

    const WHEEL: &str = "[[vehicle]]\nkind = \"wheel\"\nspeed = 10.0\nstart = 0.0\nunsprung_mass = 900.0\nstatic_load = 98.1e3\n";

    #[test]
    fn default_contact_is_hertz_of_a_new_tread_of_radius_0_46_m() {
        let spec = parse(WHEEL).unwrap();
        match spec.vehicles[0].contact {
            // Jenkins et al. (1974): C_H = 1.153e11 N/m^1.5 for R = 0.46 m.
            ContactLaw::Hertz { constant } => assert!((constant / 1.153e11 - 1.0).abs() < 1e-3),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn keys_of_another_kind_and_missing_keys_name_the_key() {
        let e = parse(&format!("{WHEEL}wheelbase = 2.5\n"))
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "invalid value for `vehicle[0].wheelbase`: 2.5 (not a key of the wheel (kind = \"wheel\"); \
             a wheel takes speed, start, gravity, unsprung_mass, static_load) at line 7"
        );
        let e = parse("[[vehicle]]\nkind = \"wheel\"\nspeed = 10.0\nstart = 0.0\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("vehicle[0].unsprung_mass"), "{e}");
        let e = parse(&format!(
            "{WHEEL}[[wheel_defect]]\nkind = \"flat\"\nwheel = 2\nlength = 0.05\nwheel_radius = 0.46\n"
        ))
        .unwrap_err()
        .to_string();
        assert!(e.contains("wheel_defect[0].wheel"), "{e}");
        // The contact's other-model keys and the irregularity's other-kind keys.
        let e = parse(&format!("{WHEEL}[contact]\nstiffness = 1e9\n"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`contact.stiffness`")
                && e.contains("model = \"hertz\"")
                && e.contains("takes hertz_constant, wheel_radius"),
            "{e}"
        );
        let e = parse(&format!(
            "{WHEEL}[[irregularity]]\nkind = \"sinusoid\"\nwavelength = 0.05\namplitude = 1e-5\nseed = 3\n"
        ))
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("`irregularity[0].seed`")
                && e.contains("a sinusoid takes wavelength, amplitude, from, to, rail"),
            "{e}"
        );
    }

    #[test]
    fn each_vehicle_kind_takes_the_keys_it_took_before_the_declarations() {
        // The expected lists are the hand-written "a car takes ..." strings of the former
        // parser; the generated ones follow the order and kinds of schema::vehicles.
        for (kind, stray, takes) in [
            (
                "wheel",
                "body_mass",
                "a wheel takes speed, start, gravity, unsprung_mass, static_load",
            ),
            (
                "quarter-car",
                "static_load",
                "a quarter-car takes speed, start, gravity, unsprung_mass, primary_stiffness, \
                 primary_damping, bogie_mass, secondary_stiffness, secondary_damping, body_mass",
            ),
            (
                "car",
                "static_load",
                "a car takes speed, start, gravity, unsprung_mass, primary_stiffness, \
                 primary_damping, bogie_mass, bogie_pitch_inertia, secondary_stiffness, \
                 secondary_damping, body_mass, body_pitch_inertia, bogie_spacing, wheelbase, \
                 cars, car_spacing",
            ),
        ] {
            let e = parse(&format!("[[vehicle]]\nkind = \"{kind}\"\n{stray} = 1.0\n"))
                .unwrap_err()
                .to_string();
            assert!(e.contains(&format!("`vehicle[0].{stray}`")), "{e}");
            assert!(e.contains(&format!("); {takes})")), "{kind}: {e}");
        }
    }

    #[test]
    fn an_irregularity_off_the_track_is_refused() {
        let e = parse(&format!(
            "{WHEEL}[[irregularity]]\nkind = \"dipped-joint\"\nat = 30.0\nhalf_width = 0.5\ndepth = 3e-3\n"
        ))
        .unwrap_err()
        .to_string();
        assert!(e.contains("irregularity[0]"), "{e}");
        assert!(e.contains("meshed track"), "{e}");
    }
}
