//! The vehicle tables of a run scenario (`[[vehicle]]`, `[contact]`, `[[irregularity]]`,
//! `[[wheel_defect]]`), their parsing (serde, unknown keys rejected) and their checks, giving
//! the [`InteractionSpec`] of a [`crate::timedomain::RunSpec`]: the vehicles with their contact
//! law and wheel defects, and the rail's profile. On a one-rail track a vehicle is the
//! **per-rail half** of a real one (half the body and bogie masses and inertias, one wheel
//! per axle, one primary spring per wheel, one secondary spring per bogie side). On a two-rail
//! track the same tables describe the same vehicle: the whole vehicle is its per-rail half
//! mirrored, each wheel a wheelset with a wheel on each rail, bounce and roll
//! ([`crate::vehicle::VehicleModel::on_two_rails`]); a `[[wheel_defect]]` is on both wheels of
//! its wheelset.
//!
//! | key | unit | default | meaning |
//! | --- | --- | --- | --- |
//! | `vehicle.kind` | - | required | `"wheel"`, `"quarter-car"` or `"car"` |
//! | `vehicle.speed` | m/s | required | speed, > 0 (towards +x) |
//! | `vehicle.start` | m | required | position of the leading wheel at t = 0 |
//! | `vehicle.gravity` | m/s^2 | 9.81 | gravity |
//! | `vehicle.unsprung_mass` | kg | required | mass of one wheel (with its share of the axle) |
//! | `vehicle.static_load` | N | required | wheel: the total static wheel load (`static_load - m g` is carried as a constant force on top of the wheel's weight) |
//! | `vehicle.primary_stiffness`, `vehicle.primary_damping` | N/m, N s/m | required, 0 | quarter-car and car: primary suspension per wheel |
//! | `vehicle.bogie_mass` | kg | required | quarter-car: bogie share; car: one bogie |
//! | `vehicle.secondary_stiffness`, `vehicle.secondary_damping` | N/m, N s/m | required, 0 | quarter-car: per wheel; car: per bogie |
//! | `vehicle.body_mass` | kg | required | quarter-car: body share; car: the body |
//! | `vehicle.body_pitch_inertia`, `vehicle.bogie_pitch_inertia` | kg m^2 | required | car |
//! | `vehicle.bogie_spacing`, `vehicle.wheelbase` | m | required | car: bogie centres apart, wheels of a bogie apart |
//! | `vehicle.cars`, `vehicle.car_spacing` | -, m | 1, required for cars > 1 | car: a train of equal cars, centre to centre |
//! | `contact.model` | - | `"hertz"` | `"hertz"` or `"linear"` (one law for every wheel) |
//! | `contact.hertz_constant` | N/m^1.5 | from `wheel_radius` | Hertz `F = C_H delta^(3/2)` |
//! | `contact.wheel_radius` | m | 0.46 | Hertz: `C_H = (3.86e-8 R^-0.115)^(-3/2)` (new tread, Jenkins et al. 1974) |
//! | `contact.stiffness` | N/m | required | linear |
//! | `contact.tension` | - | false | linear: may the contact pull |
//! | `irregularity.kind` | - | required | `"sinusoid"`, `"spectrum"`, `"profile"` or `"dipped-joint"` |
//! | `irregularity.wavelength`, `irregularity.amplitude` | m, m | required | sinusoid (`amplitude` is half the peak-to-peak) |
//! | `irregularity.from`, `irregularity.to` | m | unbounded | sinusoid: where it is (phase 0 at `from`) |
//! | `irregularity.standard` | - | required | spectrum: `"iso3095-limit"`, `"fra-class-1"` .. `"fra-class-6"`, `"german-low"`, `"german-high"` |
//! | `irregularity.shortest_wavelength`, `irregularity.longest_wavelength` | m | the standard's fitted range | spectrum |
//! | `irregularity.seed` | - | 0 | spectrum: seed of the random phases |
//! | `irregularity.file` | path | required | profile: CSV of x [m], r [m] (a relative path is taken from the scenario's folder) |
//! | `irregularity.at`, `irregularity.half_width` | m | required | dipped joint: the joint and the reach of the dip on each side |
//! | `irregularity.depth` or `irregularity.angle` | m or rad | one required | dipped joint: depth at the joint, or total kink angle `2 alpha` there |
//! | `irregularity.shape` | - | `"cosine"` | dipped joint: `"cosine"` (Kabo et al. 2006) or `"v"` |
//! | `irregularity.rail` | - | `"both"` | two-rail tracks: `"left"`, `"right"` or `"both"` (the same profile, the same random realisation, on each rail) |
//! | `wheel_defect.kind` | - | required | `"flat"` |
//! | `wheel_defect.vehicle` | - | 0 | index of the `[[vehicle]]` table (0-based, as `vehicle[0]` in messages) |
//! | `wheel_defect.wheel` | - | 1 | the wheel, counted from the leading one (1-based) |
//! | `wheel_defect.length`, `wheel_defect.wheel_radius` | m | required | flat: chord of a new flat or length of a rounded one; the wheel's radius |
//! | `wheel_defect.shape` | - | `"new"` | `"new"` (pivots about its edges) or `"rounded"` |
//! | `wheel_defect.angle` | rad | 0 | turn of the wheel before the flat's centre first reaches the rail |
//!
//! Sign: a positive irregularity raises the rail surface (compresses the contact).

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::contact::ContactLaw;
use crate::error::{Error, Result};
use crate::irregularity::{
    DipShape, DippedJoint, FlatShape, MeasuredProfile, RailIrregularity, RailProfile, Sinusoid,
    Spectrum, WheelFlat,
};
use crate::mesh::Mesh;
use crate::newmark::NewmarkParameters;
use crate::scenario::run::LoadRailName;
use crate::timedomain::interaction::VehicleSetup;
use crate::timedomain::time_step::{ADVISED_STEPS_PER_LOAD_SCALE, MIN_STEPS_PER_LOAD_SCALE};
use crate::vehicle::{Car, QuarterCar, Vehicle, VehicleKind, STANDARD_GRAVITY};

/// Wheel radius [m] of the default Hertz constant (`vehicle.md`: 1.153e11 N/m^1.5).
pub const DEFAULT_WHEEL_RADIUS: f64 = 0.46;

/// Vehicle kind names of `[[vehicle]] kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VehicleKindName {
    /// One unsprung mass with a static load.
    Wheel,
    /// Wheel, primary suspension, bogie share, secondary suspension, body share.
    QuarterCar,
    /// The planar 10-DOF car (a train with `cars`).
    Car,
}

/// One `[[vehicle]]` as written in the file; which keys apply depends on `kind`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleTable {
    /// Kind of vehicle.
    pub kind: VehicleKindName,
    /// Speed [m/s].
    pub speed: Option<f64>,
    /// Position of the leading wheel at t = 0 [m].
    pub start: Option<f64>,
    /// Gravity [m/s^2].
    pub gravity: Option<f64>,
    /// Unsprung mass per wheel [kg].
    pub unsprung_mass: Option<f64>,
    /// Total static wheel load [N] (wheel).
    pub static_load: Option<f64>,
    /// Primary stiffness per wheel [N/m].
    pub primary_stiffness: Option<f64>,
    /// Primary damping per wheel [N s/m].
    pub primary_damping: Option<f64>,
    /// Bogie mass [kg].
    pub bogie_mass: Option<f64>,
    /// Secondary stiffness [N/m].
    pub secondary_stiffness: Option<f64>,
    /// Secondary damping [N s/m].
    pub secondary_damping: Option<f64>,
    /// Body mass [kg].
    pub body_mass: Option<f64>,
    /// Body pitch inertia [kg m^2].
    pub body_pitch_inertia: Option<f64>,
    /// Bogie pitch inertia [kg m^2].
    pub bogie_pitch_inertia: Option<f64>,
    /// Distance between bogie centres [m].
    pub bogie_spacing: Option<f64>,
    /// Distance between the wheels of a bogie [m].
    pub wheelbase: Option<f64>,
    /// Number of cars.
    pub cars: Option<i64>,
    /// Distance between car centres [m].
    pub car_spacing: Option<f64>,
}

/// Contact model names of `[contact] model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactModelName {
    /// Hertz.
    Hertz,
    /// A linear spring.
    Linear,
}

/// `[contact]` as written in the file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactTable {
    /// The law.
    pub model: Option<ContactModelName>,
    /// Hertz constant [N/m^1.5].
    pub hertz_constant: Option<f64>,
    /// Wheel radius [m] (Hertz constant from the empirical formula).
    pub wheel_radius: Option<f64>,
    /// Linear stiffness [N/m].
    pub stiffness: Option<f64>,
    /// Linear: may the contact pull.
    pub tension: Option<bool>,
}

/// Irregularity kind names of `[[irregularity]] kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IrregularityKindName {
    /// A sinusoid.
    Sinusoid,
    /// A random profile from a standard spectrum.
    Spectrum,
    /// A measured profile (CSV).
    Profile,
    /// A dipped joint.
    DippedJoint,
}

/// Dip shape names of `[[irregularity]] shape`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DipShapeName {
    /// Kabo's cosine.
    Cosine,
    /// A V.
    V,
}

/// One `[[irregularity]]` as written in the file; which keys apply depends on `kind`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IrregularityTable {
    /// Kind.
    pub kind: IrregularityKindName,
    /// Sinusoid wavelength [m].
    pub wavelength: Option<f64>,
    /// Sinusoid amplitude [m].
    pub amplitude: Option<f64>,
    /// Sinusoid start [m].
    pub from: Option<f64>,
    /// Sinusoid end [m].
    pub to: Option<f64>,
    /// Spectrum name.
    pub standard: Option<String>,
    /// Shortest wavelength of a spectrum [m].
    pub shortest_wavelength: Option<f64>,
    /// Longest wavelength of a spectrum [m].
    pub longest_wavelength: Option<f64>,
    /// Seed of a spectrum.
    pub seed: Option<i64>,
    /// CSV file of a measured profile.
    pub file: Option<PathBuf>,
    /// Joint position [m].
    pub at: Option<f64>,
    /// Joint depth [m].
    pub depth: Option<f64>,
    /// Joint half width [m].
    pub half_width: Option<f64>,
    /// Joint total angle [rad].
    pub angle: Option<f64>,
    /// Joint shape.
    pub shape: Option<DipShapeName>,
    /// The rail it is on (two-rail tracks; default both).
    pub rail: Option<LoadRailName>,
}

/// Wheel defect kind names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WheelDefectKindName {
    /// A flat.
    Flat,
}

/// Flat shape names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FlatShapeName {
    /// A new flat.
    New,
    /// A rounded flat.
    Rounded,
}

/// One `[[wheel_defect]]` as written in the file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelDefectTable {
    /// Kind.
    pub kind: WheelDefectKindName,
    /// Index of the vehicle (0-based).
    pub vehicle: Option<i64>,
    /// Wheel (1-based from the leading wheel).
    pub wheel: Option<i64>,
    /// Flat length [m].
    pub length: Option<f64>,
    /// Flat shape.
    pub shape: Option<FlatShapeName>,
    /// Wheel radius [m].
    pub wheel_radius: Option<f64>,
    /// Angle at t = 0 [rad].
    pub angle: Option<f64>,
}

/// The vehicle tables of a scenario, as parsed.
#[derive(Debug, Clone, Copy)]
pub struct VehicleTables<'a> {
    /// `[[vehicle]]`.
    pub vehicles: &'a [VehicleTable],
    /// `[contact]`.
    pub contact: Option<&'a ContactTable>,
    /// `[[irregularity]]`.
    pub irregularities: &'a [IrregularityTable],
    /// `[[wheel_defect]]`.
    pub wheel_defects: &'a [WheelDefectTable],
}

/// A unilateral support of one sleeper of the run's mesh (a hanging sleeper on its ballast):
/// its compression is the sleeper's displacement minus `gap`, its force pushes the sleeper up.
/// The run's linear model must not hold that sleeper's ballast (the support replaces it).
#[derive(Debug, Clone, PartialEq)]
pub struct SleeperSupport {
    /// Sleeper index in the mesh (0 at x = start of the mesh).
    pub sleeper: usize,
    /// Gap [m] (>= 0) the sleeper must move down before the ballast carries it.
    pub gap: f64,
    /// The ballast's law (a unilateral linear spring-dashpot, `tension = false`).
    pub law: ContactLaw,
    /// Label for errors and output (e.g. `"hanging_sleeper[0] (sleeper 100)"`).
    pub label: String,
}

/// The local nonlinearities of a run: vehicles on the rail with its profile, and unilateral
/// supports of sleepers. Empty: a linear run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct InteractionSpec {
    /// The vehicles, their contact law and wheel defects.
    pub vehicles: Vec<VehicleSetup>,
    /// The rail's surface (sum of the irregularities); on two rails the left rail's.
    pub profile: RailProfile,
    /// The right rail's surface when it differs from the left one (an irregularity with
    /// `rail = "left"` or `"right"`); `None`: the same surface on both rails.
    pub right_profile: Option<RailProfile>,
    /// The first `[[irregularity]]` with a `rail` key other than `"both"` (refused on one
    /// rail).
    pub sided_irregularity: Option<usize>,
    /// Unilateral supports of sleepers (hanging sleepers; set by the non-uniform supports).
    pub supports: Vec<SleeperSupport>,
}

impl InteractionSpec {
    /// True when the run has no local nonlinearity.
    pub fn is_empty(&self) -> bool {
        self.vehicles.is_empty() && self.supports.is_empty()
    }

    /// Total number of wheels of the per-rail vehicles (on two rails each is a wheelset of two
    /// contacts).
    pub fn wheel_count(&self) -> usize {
        self.vehicles
            .iter()
            .map(|v| v.vehicle.model().wheel_count())
            .sum()
    }
}

fn reject_unused(key: &str, kind: &str, unused: &[(&str, bool)], takes: &str) -> Result<()> {
    if let Some((k, _)) = unused.iter().find(|(_, given)| *given) {
        return Err(Error::invalid(
            &format!("{key}.{k}"),
            "(given)",
            &format!("not a key of kind = \"{kind}\"; {takes}"),
        ));
    }
    Ok(())
}

fn need(key: &str, name: &str, value: Option<f64>, what: &str) -> Result<f64> {
    let v = value.ok_or_else(|| Error::MissingParameter {
        key: format!("{key}.{name}"),
        allowed: what.to_string(),
    })?;
    if !v.is_finite() {
        return Err(Error::invalid(
            &format!("{key}.{name}"),
            v,
            "must be a finite number",
        ));
    }
    Ok(v)
}

impl VehicleTable {
    fn to_vehicle(&self, index: usize) -> Result<Vehicle> {
        let key = format!("vehicle[{index}]");
        let k = |name: &str| format!("{key}.{name}");
        let wheel_keys = "a wheel takes speed, start, gravity, unsprung_mass, static_load";
        let quarter_keys = "a quarter-car takes speed, start, gravity, unsprung_mass, \
                            primary_stiffness, primary_damping, bogie_mass, secondary_stiffness, \
                            secondary_damping, body_mass";
        let car_keys = "a car takes speed, start, gravity, unsprung_mass, primary_stiffness, \
                        primary_damping, bogie_mass, bogie_pitch_inertia, secondary_stiffness, \
                        secondary_damping, body_mass, body_pitch_inertia, bogie_spacing, \
                        wheelbase, cars, car_spacing";
        let car_only = [
            ("body_pitch_inertia", self.body_pitch_inertia.is_some()),
            ("bogie_pitch_inertia", self.bogie_pitch_inertia.is_some()),
            ("bogie_spacing", self.bogie_spacing.is_some()),
            ("wheelbase", self.wheelbase.is_some()),
            ("cars", self.cars.is_some()),
            ("car_spacing", self.car_spacing.is_some()),
        ];
        let suspension = [
            ("primary_stiffness", self.primary_stiffness.is_some()),
            ("primary_damping", self.primary_damping.is_some()),
            ("bogie_mass", self.bogie_mass.is_some()),
            ("secondary_stiffness", self.secondary_stiffness.is_some()),
            ("secondary_damping", self.secondary_damping.is_some()),
            ("body_mass", self.body_mass.is_some()),
        ];
        let speed = need(&key, "speed", self.speed, "a vehicle needs its speed [m/s]")?;
        let start = need(
            &key,
            "start",
            self.start,
            "a vehicle needs the position of its leading wheel at t = 0 [m]",
        )?;
        let gravity = self.gravity.unwrap_or(STANDARD_GRAVITY);
        let unsprung_mass = need(
            &key,
            "unsprung_mass",
            self.unsprung_mass,
            "a vehicle needs the unsprung mass of a wheel [kg]",
        )?;
        let kind = match self.kind {
            VehicleKindName::Wheel => {
                let mut unused: Vec<(&str, bool)> = suspension.to_vec();
                unused.extend_from_slice(&car_only);
                reject_unused(&key, "wheel", &unused, wheel_keys)?;
                VehicleKind::Wheel {
                    unsprung_mass,
                    static_load: need(
                        &key,
                        "static_load",
                        self.static_load,
                        "a wheel needs its total static wheel load [N]",
                    )?,
                }
            }
            VehicleKindName::QuarterCar => {
                let mut unused = vec![("static_load", self.static_load.is_some())];
                unused.extend_from_slice(&car_only);
                reject_unused(&key, "quarter-car", &unused, quarter_keys)?;
                let req = |name: &str, v: Option<f64>, unit: &str| {
                    need(&key, name, v, &format!("a quarter-car needs {name} {unit}"))
                };
                VehicleKind::QuarterCar(QuarterCar {
                    unsprung_mass,
                    primary_stiffness: req("primary_stiffness", self.primary_stiffness, "[N/m]")?,
                    primary_damping: self.primary_damping.unwrap_or(0.0),
                    bogie_mass: req("bogie_mass", self.bogie_mass, "[kg]")?,
                    secondary_stiffness: req(
                        "secondary_stiffness",
                        self.secondary_stiffness,
                        "[N/m]",
                    )?,
                    secondary_damping: self.secondary_damping.unwrap_or(0.0),
                    body_mass: req("body_mass", self.body_mass, "[kg]")?,
                })
            }
            VehicleKindName::Car => {
                reject_unused(
                    &key,
                    "car",
                    &[("static_load", self.static_load.is_some())],
                    car_keys,
                )?;
                let req = |name: &str, v: Option<f64>, unit: &str| {
                    need(&key, name, v, &format!("a car needs {name} {unit}"))
                };
                let cars = self.cars.unwrap_or(1);
                let cars = usize::try_from(cars)
                    .ok()
                    .filter(|&c| c >= 1)
                    .ok_or_else(|| Error::invalid(&k("cars"), cars, "must be an integer >= 1"))?;
                let car_spacing = match (cars, self.car_spacing) {
                    (1, None) => 0.0,
                    (1, Some(s)) => {
                        return Err(Error::invalid(
                            &k("car_spacing"),
                            s,
                            "a single car (cars = 1) has no car spacing",
                        ))
                    }
                    (_, s) => need(
                        &key,
                        "car_spacing",
                        s,
                        "a train (cars > 1) needs the distance between car centres [m]",
                    )?,
                };
                VehicleKind::Car(Car {
                    body_mass: req("body_mass", self.body_mass, "[kg]")?,
                    body_pitch_inertia: req(
                        "body_pitch_inertia",
                        self.body_pitch_inertia,
                        "[kg m^2]",
                    )?,
                    bogie_mass: req("bogie_mass", self.bogie_mass, "[kg]")?,
                    bogie_pitch_inertia: req(
                        "bogie_pitch_inertia",
                        self.bogie_pitch_inertia,
                        "[kg m^2]",
                    )?,
                    unsprung_mass,
                    primary_stiffness: req("primary_stiffness", self.primary_stiffness, "[N/m]")?,
                    primary_damping: self.primary_damping.unwrap_or(0.0),
                    secondary_stiffness: req(
                        "secondary_stiffness",
                        self.secondary_stiffness,
                        "[N/m]",
                    )?,
                    secondary_damping: self.secondary_damping.unwrap_or(0.0),
                    bogie_spacing: req("bogie_spacing", self.bogie_spacing, "[m]")?,
                    wheelbase: req("wheelbase", self.wheelbase, "[m]")?,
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
        vehicle.validate(&key)?;
        Ok(vehicle)
    }
}

impl ContactTable {
    fn to_law(&self) -> Result<ContactLaw> {
        let model = self.model.unwrap_or(ContactModelName::Hertz);
        let law =
            match model {
                ContactModelName::Hertz => {
                    reject_unused(
                    "contact",
                    "hertz",
                    &[
                        ("stiffness", self.stiffness.is_some()),
                        ("tension", self.tension.is_some()),
                    ],
                    "hertz takes hertz_constant or wheel_radius; linear takes stiffness, tension",
                )?;
                    match (self.hertz_constant, self.wheel_radius) {
                        (Some(_), Some(r)) => return Err(Error::invalid(
                            "contact.wheel_radius",
                            r,
                            "give either contact.hertz_constant or contact.wheel_radius, not both",
                        )),
                        (Some(c), None) => ContactLaw::Hertz { constant: c },
                        (None, r) => {
                            ContactLaw::hertz_from_wheel_radius(r.unwrap_or(DEFAULT_WHEEL_RADIUS))?
                        }
                    }
                }
                ContactModelName::Linear => {
                    reject_unused(
                    "contact",
                    "linear",
                    &[
                        ("hertz_constant", self.hertz_constant.is_some()),
                        ("wheel_radius", self.wheel_radius.is_some()),
                    ],
                    "linear takes stiffness, tension; hertz takes hertz_constant or wheel_radius",
                )?;
                    ContactLaw::Linear {
                        stiffness: need(
                            "contact",
                            "stiffness",
                            self.stiffness,
                            "a linear contact needs its stiffness [N/m]",
                        )?,
                        damping: 0.0,
                        tension: self.tension.unwrap_or(false),
                    }
                }
            };
        law.validate("contact")?;
        Ok(law)
    }
}

impl IrregularityTable {
    fn to_irregularity(
        &self,
        index: usize,
        mesh: &Mesh,
        scenario_dir: &Path,
    ) -> Result<RailIrregularity> {
        let key = format!("irregularity[{index}]");
        let given = |name: &'static str, v: bool| (name, v);
        let sinusoid = [
            given("wavelength", self.wavelength.is_some()),
            given("amplitude", self.amplitude.is_some()),
            given("from", self.from.is_some()),
            given("to", self.to.is_some()),
        ];
        let spectrum = [
            given("standard", self.standard.is_some()),
            given("shortest_wavelength", self.shortest_wavelength.is_some()),
            given("longest_wavelength", self.longest_wavelength.is_some()),
            given("seed", self.seed.is_some()),
        ];
        let profile = [given("file", self.file.is_some())];
        let joint = [
            given("at", self.at.is_some()),
            given("depth", self.depth.is_some()),
            given("half_width", self.half_width.is_some()),
            given("angle", self.angle.is_some()),
            given("shape", self.shape.is_some()),
        ];
        let takes = "sinusoid takes wavelength, amplitude, from, to; spectrum takes standard, \
                     shortest_wavelength, longest_wavelength, seed; profile takes file; \
                     dipped-joint takes at, depth or angle, half_width, shape";
        let others = |keep: usize| -> Vec<(&'static str, bool)> {
            let groups: [&[(&'static str, bool)]; 4] = [&sinusoid, &spectrum, &profile, &joint];
            groups
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != keep)
                .flat_map(|(_, g)| g.iter().copied())
                .collect()
        };
        let irregularity = match self.kind {
            IrregularityKindName::Sinusoid => {
                reject_unused(&key, "sinusoid", &others(0), takes)?;
                let s = Sinusoid {
                    wavelength: need(
                        &key,
                        "wavelength",
                        self.wavelength,
                        "a sinusoid needs its wavelength [m]",
                    )?,
                    amplitude: need(
                        &key,
                        "amplitude",
                        self.amplitude,
                        "a sinusoid needs its amplitude [m] (half the peak-to-peak height)",
                    )?,
                    from: self.from,
                    to: self.to,
                };
                s.validate(&key)?;
                RailIrregularity::Sinusoid(s)
            }
            IrregularityKindName::Spectrum => {
                reject_unused(&key, "spectrum", &others(1), takes)?;
                let name = self
                    .standard
                    .as_deref()
                    .ok_or_else(|| Error::MissingParameter {
                        key: format!("{key}.standard"),
                        allowed: format!(
                            "a spectrum needs its standard: {}",
                            crate::irregularity::spectrum::SPECTRUM_NAMES
                        ),
                    })?;
                let spectrum = Spectrum::from_name(name, &format!("{key}.standard"))?;
                let (lo, hi) = spectrum.fitted_wavelengths();
                let seed = self.seed.unwrap_or(0);
                let seed = u64::try_from(seed).map_err(|_| {
                    Error::invalid(&format!("{key}.seed"), seed, "must be an integer >= 0")
                })?;
                let profile = spectrum.synthesise(
                    self.shortest_wavelength.unwrap_or(lo),
                    self.longest_wavelength.unwrap_or(hi),
                    mesh.start(),
                    mesh.end() - mesh.start(),
                    seed,
                    &key,
                )?;
                RailIrregularity::Random(profile)
            }
            IrregularityKindName::Profile => {
                reject_unused(&key, "profile", &others(2), takes)?;
                let file = self.file.as_ref().ok_or_else(|| Error::MissingParameter {
                    key: format!("{key}.file"),
                    allowed: "a measured profile needs its CSV file (x [m], r [m])".into(),
                })?;
                let path = if file.is_relative() {
                    scenario_dir.join(file)
                } else {
                    file.clone()
                };
                RailIrregularity::Measured(MeasuredProfile::read(&path, &format!("{key}.file"))?)
            }
            IrregularityKindName::DippedJoint => {
                reject_unused(&key, "dipped-joint", &others(3), takes)?;
                let at = need(&key, "at", self.at, "a dipped joint needs its position [m]")?;
                let half_width = need(
                    &key,
                    "half_width",
                    self.half_width,
                    "a dipped joint needs the reach of the dip on each side of the joint [m]",
                )?;
                let shape = match self.shape.unwrap_or(DipShapeName::Cosine) {
                    DipShapeName::Cosine => DipShape::Cosine,
                    DipShapeName::V => DipShape::V,
                };
                let joint = match (self.depth, self.angle) {
                    (Some(d), None) => DippedJoint::with_depth(at, half_width, d, shape, &key)?,
                    (None, Some(a)) => DippedJoint::with_angle(at, half_width, a, shape, &key)?,
                    (Some(_), Some(a)) => {
                        return Err(Error::invalid(
                            &format!("{key}.angle"),
                            a,
                            "give either depth [m] or angle [rad] of the dip, not both",
                        ))
                    }
                    (None, None) => {
                        return Err(Error::MissingParameter {
                            key: format!("{key}.depth"),
                            allowed: "a dipped joint needs its depth [m] at the joint or its \
                                      total kink angle `angle` [rad]"
                                .into(),
                        })
                    }
                };
                RailIrregularity::DippedJoint(joint)
            }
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
                    &key,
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
}

impl WheelDefectTable {
    fn to_defect(&self, index: usize, vehicles: &[Vehicle]) -> Result<(usize, usize, WheelFlat)> {
        let key = format!("wheel_defect[{index}]");
        let vehicle = self.vehicle.unwrap_or(0);
        let v = usize::try_from(vehicle)
            .ok()
            .filter(|&v| v < vehicles.len())
            .ok_or_else(|| {
                Error::invalid(
                    &format!("{key}.vehicle"),
                    vehicle,
                    &format!(
                        "the index of a [[vehicle]] table, 0 .. {} (0-based, as vehicle[0] in \
                         messages)",
                        vehicles.len().saturating_sub(1)
                    ),
                )
            })?;
        let wheels = vehicles[v].model().wheel_count();
        let wheel = self.wheel.unwrap_or(1);
        let w = usize::try_from(wheel)
            .ok()
            .filter(|&w| w >= 1 && w <= wheels)
            .ok_or_else(|| {
                Error::invalid(
                    &format!("{key}.wheel"),
                    wheel,
                    &format!(
                        "vehicle[{v}] has {wheels} wheel(s), numbered from 1 (the leading wheel)"
                    ),
                )
            })?;
        let flat = WheelFlat {
            length: need(
                &key,
                "length",
                self.length,
                "a flat needs its length [m] (chord of a new flat)",
            )?,
            shape: match self.shape.unwrap_or(FlatShapeName::New) {
                FlatShapeName::New => FlatShape::New,
                FlatShapeName::Rounded => FlatShape::Rounded,
            },
            wheel_radius: need(
                &key,
                "wheel_radius",
                self.wheel_radius,
                "a flat needs the wheel's radius [m]",
            )?,
            angle: self.angle.unwrap_or(0.0),
        };
        flat.validate(&key)?;
        Ok((v, w - 1, flat))
    }
}

impl<'a> VehicleTables<'a> {
    /// True when no vehicle table is given.
    pub fn is_empty(&self) -> bool {
        self.vehicles.is_empty()
            && self.contact.is_none()
            && self.irregularities.is_empty()
            && self.wheel_defects.is_empty()
    }

    /// Builds and checks the interaction of a run on `mesh`; `scenario_path` locates relative
    /// profile files. `[contact]`, `[[irregularity]]` and `[[wheel_defect]]` need a vehicle.
    pub fn to_spec(&self, mesh: &Mesh, scenario_path: &Path) -> Result<InteractionSpec> {
        if self.vehicles.is_empty() {
            let stray = if self.contact.is_some() {
                Some("contact")
            } else if !self.irregularities.is_empty() {
                Some("irregularity")
            } else if !self.wheel_defects.is_empty() {
                Some("wheel_defect")
            } else {
                None
            };
            if let Some(table) = stray {
                return Err(Error::MissingParameter {
                    key: "vehicle".into(),
                    allowed: format!(
                        "[{table}] acts on the wheels of vehicles: add a [[vehicle]] table"
                    ),
                });
            }
            return Ok(InteractionSpec::default());
        }
        let vehicles: Vec<Vehicle> = self
            .vehicles
            .iter()
            .enumerate()
            .map(|(i, v)| v.to_vehicle(i))
            .collect::<Result<_>>()?;
        let law = match self.contact {
            Some(c) => c.to_law()?,
            None => ContactLaw::hertz_from_wheel_radius(DEFAULT_WHEEL_RADIUS)?,
        };
        let dir = scenario_path.parent().unwrap_or(Path::new("."));
        let parts = self
            .irregularities
            .iter()
            .enumerate()
            .map(|(i, t)| t.to_irregularity(i, mesh, dir))
            .collect::<Result<Vec<_>>>()?;
        // Per rail: a part without `rail` (or "both") is on both rails, the same profile.
        let rail_of = |i: usize| self.irregularities[i].rail.unwrap_or(LoadRailName::Both);
        let sided_irregularity = (0..parts.len()).find(|&i| rail_of(i) != LoadRailName::Both);
        let on = |side: LoadRailName| RailProfile {
            parts: parts
                .iter()
                .enumerate()
                .filter(|(i, _)| rail_of(*i) == LoadRailName::Both || rail_of(*i) == side)
                .map(|(_, p)| p.clone())
                .collect(),
        };
        let (profile, right_profile) = match sided_irregularity {
            None => (RailProfile { parts }, None),
            Some(_) => (on(LoadRailName::Left), Some(on(LoadRailName::Right))),
        };
        let mut setups: Vec<VehicleSetup> = vehicles
            .iter()
            .map(|&vehicle| VehicleSetup {
                vehicle,
                contact: law,
                defects: Vec::new(),
            })
            .collect();
        for (i, d) in self.wheel_defects.iter().enumerate() {
            let (v, w, flat) = d.to_defect(i, &vehicles)?;
            if setups[v].defects.iter().any(|(other, _)| *other == w) {
                return Err(Error::invalid(
                    &format!("wheel_defect[{i}].wheel"),
                    w + 1,
                    &format!("vehicle[{v}] wheel {} already has a defect", w + 1),
                ));
            }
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

/// What a vehicle's run must resolve in time: `(duration [s], what, highest frequency [Hz])`
/// per excitation: sleeper passing, each irregularity's shortest feature, each flat.
fn excitation_scales(
    spec: &InteractionSpec,
    sleeper_spacing: f64,
) -> Vec<(usize, f64, String, f64)> {
    let mut scales = Vec::new();
    for (v, setup) in spec.vehicles.iter().enumerate() {
        let speed = setup.vehicle.speed;
        scales.push((
            v,
            sleeper_spacing / speed,
            "sleeper passing".to_string(),
            speed / sleeper_spacing,
        ));
        let right = spec.right_profile.iter().flat_map(|p| p.parts.iter());
        for part in spec.profile.parts.iter().chain(right) {
            let (length, what) = match part {
                RailIrregularity::Sinusoid(s) => (s.wavelength, "wavelength of the sinusoid"),
                RailIrregularity::Random(p) => (p.shortest, "shortest wavelength of the spectrum"),
                RailIrregularity::DippedJoint(j) => {
                    (j.half_width, "half width of the dipped joint")
                }
                RailIrregularity::Measured(p) => {
                    let spacing =
                        p.x.windows(2)
                            .map(|w| w[1] - w[0])
                            .fold(f64::INFINITY, f64::min);
                    (2.0 * spacing, "two sample spacings of the measured profile")
                }
            };
            scales.push((
                v,
                length / speed,
                format!("passing of the {what} ({length} m)"),
                speed / length,
            ));
        }
        for (_, flat) in &setup.defects {
            scales.push((
                v,
                flat.length / speed,
                format!("passing of the wheel flat ({} m)", flat.length),
                speed / flat.length,
            ));
        }
    }
    scales
}

/// Checks the vehicles of a run against its mesh and time stepping: every wheel on the track
/// outside the absorbing zones (`inner`, [m]) from t = 0 to the end of the run (`duration`
/// [s]), and at least [`MIN_STEPS_PER_LOAD_SCALE`] steps per excitation time scale (sleeper
/// passing, irregularity, flat; a warning below [`ADVISED_STEPS_PER_LOAD_SCALE`]). Returns the
/// warnings.
#[allow(clippy::too_many_arguments)]
pub fn validate(
    spec: &InteractionSpec,
    rails: usize,
    mesh: &Mesh,
    inner: (f64, f64),
    duration: f64,
    newmark: &NewmarkParameters,
    sleeper_spacing: f64,
) -> Result<Vec<String>> {
    let mut warnings = Vec::new();
    if let (1, Some(i)) = (rails, spec.sided_irregularity) {
        return Err(Error::invalid(
            &format!("irregularity[{i}].rail"),
            "(left or right)",
            "a one-rail track (track.rails = 1, the default) has no left or right rail: remove \
             the key, or set track.rails = 2",
        ));
    }
    let (lo, hi) = inner;
    let range = format!(
        "the meshed track spans [{}, {}] m, its interior outside the absorbing zones [{lo}, {hi}] m",
        mesh.start(),
        mesh.end()
    );
    for (v, setup) in spec.vehicles.iter().enumerate() {
        let key = format!("vehicle[{v}]");
        let vehicle = &setup.vehicle;
        let model = vehicle.model();
        let last = model.wheel_offsets.iter().copied().fold(0.0, f64::max);
        let first_x = vehicle.wheel_position(0.0, 0.0);
        let last_x = vehicle.wheel_position(last, 0.0);
        if last_x < lo - 1e-9 || first_x > hi + 1e-9 {
            return Err(Error::invalid(
                &format!("{key}.start"),
                vehicle.start,
                &format!(
                    "every wheel must start on the track: the wheels stand at [{last_x}, \
                     {first_x}] m at t = 0 (the vehicle is {last} m long from first to last \
                     wheel); {range}"
                ),
            ));
        }
        let end = vehicle.wheel_position(0.0, duration);
        if end > hi + 1e-9 {
            let t_leave = (hi - first_x) / vehicle.speed;
            return Err(Error::invalid(
                &format!("{key}.speed"),
                vehicle.speed,
                &format!(
                    "the leading wheel leaves the track at t = {t_leave:.6} s (x = {hi} m), \
                     before the end of the run at {duration} s: {range}; shorten time.duration \
                     or lengthen the mesh"
                ),
            ));
        }
        let h = mesh.shortest_element();
        let per_step = vehicle.speed * newmark.time_step / h;
        if per_step > 1.0 {
            warnings.push(format!(
                "time.step = {} s: {key} moving at {} m/s crosses {per_step:.2} rail elements \
                 ({h} m) per step: its contact point jumps past elements, which forces the rail \
                 at the element-passing frequency and folds it back into the computed band; a \
                 step of at most {:.3e} s avoids it",
                newmark.time_step,
                vehicle.speed,
                h / vehicle.speed
            ));
        }
    }
    for (v, duration, what, frequency) in excitation_scales(spec, sleeper_spacing) {
        let dt = newmark.time_step;
        let per = duration / dt * (1.0 + 1e-9);
        if per < MIN_STEPS_PER_LOAD_SCALE {
            return Err(Error::invalid(
                "time.step",
                dt,
                &format!(
                    "too coarse for vehicle[{v}]: only {per:.1} steps per {what} ({duration:.3e} \
                     s), fewer than the {MIN_STEPS_PER_LOAD_SCALE} needed to represent it (its \
                     frequency {frequency:.1} Hz against the step's Nyquist frequency {:.1} Hz); \
                     take a step of at most {:.3e} s",
                    0.5 / dt,
                    duration / MIN_STEPS_PER_LOAD_SCALE
                ),
            ));
        }
        if per < ADVISED_STEPS_PER_LOAD_SCALE {
            warnings.push(format!(
                "time.step = {dt} s gives vehicle[{v}] only {per:.1} steps per {what} \
                 ({duration:.3e} s; {ADVISED_STEPS_PER_LOAD_SCALE} advised): the trapezoidal \
                 rule lengthens the period at {frequency:.1} Hz by {:.1} %",
                100.0 * newmark.period_error(frequency)
            ));
        }
    }
    Ok(warnings)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<InteractionSpec> {
        #[derive(Deserialize)]
        struct T {
            #[serde(default)]
            vehicle: Vec<VehicleTable>,
            contact: Option<ContactTable>,
            #[serde(default)]
            irregularity: Vec<IrregularityTable>,
            #[serde(default)]
            wheel_defect: Vec<WheelDefectTable>,
        }
        let t: T = toml::from_str(text).unwrap();
        let mesh = Mesh::new(41, 4, 0.6).unwrap();
        VehicleTables {
            vehicles: &t.vehicle,
            contact: t.contact.as_ref(),
            irregularities: &t.irregularity,
            wheel_defects: &t.wheel_defect,
        }
        .to_spec(&mesh, Path::new("scenario.toml"))
    }

    #[test]
    fn default_contact_is_hertz_of_a_new_tread_of_radius_0_46_m() {
        let spec = parse(
            "[[vehicle]]\nkind = \"wheel\"\nspeed = 10.0\nstart = 0.0\nunsprung_mass = 900.0\n\
             static_load = 98.1e3\n",
        )
        .unwrap();
        match spec.vehicles[0].contact {
            // vehicle.md: C_H = 1.153e11 N/m^1.5 for R = 0.46 m.
            ContactLaw::Hertz { constant } => assert!((constant / 1.153e11 - 1.0).abs() < 1e-3),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn keys_of_another_kind_and_missing_keys_name_the_key() {
        let e = parse(
            "[[vehicle]]\nkind = \"wheel\"\nspeed = 10.0\nstart = 0.0\nunsprung_mass = 900.0\n\
             static_load = 98.1e3\nwheelbase = 2.5\n",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("vehicle[0].wheelbase"), "{e}");
        let e = parse("[[vehicle]]\nkind = \"wheel\"\nspeed = 10.0\nstart = 0.0\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("vehicle[0].unsprung_mass"), "{e}");
        let e = parse(
            "[[vehicle]]\nkind = \"wheel\"\nspeed = 10.0\nstart = 0.0\nunsprung_mass = 900.0\n\
             static_load = 98.1e3\n[[wheel_defect]]\nkind = \"flat\"\nwheel = 2\nlength = 0.05\n\
             wheel_radius = 0.46\n",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("wheel_defect[0].wheel"), "{e}");
    }

    #[test]
    fn an_irregularity_off_the_track_is_refused() {
        let e = parse(
            "[[vehicle]]\nkind = \"wheel\"\nspeed = 10.0\nstart = 0.0\nunsprung_mass = 900.0\n\
             static_load = 98.1e3\n[[irregularity]]\nkind = \"dipped-joint\"\nat = 30.0\n\
             half_width = 0.5\ndepth = 3e-3\n",
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("irregularity[0]"), "{e}");
        assert!(e.contains("meshed track"), "{e}");
    }
}
