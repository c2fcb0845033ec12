//! Vehicles: small linear multibody models coupled to the track only through their wheels'
//! contacts ([`crate::contact`]). Each gives its mass, damping and stiffness matrices, the
//! constant loads (gravity and a wheel's extra static load), and where its wheels are; the
//! solver integrates it with the same Newmark parameters as the track.
//!
//! Degrees of freedom are vertical displacements [m] (positive **down**, as the track's) and
//! pitch angles [rad], positive when the front (the end towards +x, where the vehicle goes)
//! moves down: a point at `xi` [m] ahead of a body's centre moves `z + xi phi`.
//!
//! On a one-rail track a vehicle is the **per-rail half** of a real one: give the masses,
//! inertias and loads that one rail carries (half the body and bogie masses and pitch
//! inertias, the mass of one wheel with its share of the axle, one primary spring per wheel,
//! one secondary spring per bogie side); on a two-rail track the whole vehicle is that half
//! mirrored, each wheel a wheelset with a wheel on each rail ([`VehicleModel::on_two_rails`]).
//! The kinds:
//! - [`VehicleKind::Wheel`]: one unsprung mass `m` pressed by `static_load - m g` (the rest of
//!   the vehicle, as a constant force) plus its own weight: the static wheel load is
//!   `static_load`.
//! - [`VehicleKind::QuarterCar`]: wheel, primary suspension, bogie share, secondary
//!   suspension, body share, all under gravity (3 DOFs: wheel, bogie, body).
//! - [`VehicleKind::Car`]: the planar 10-DOF car (Zhai and Sun 1994): body bounce and pitch,
//!   two bogies' bounce and pitch, four wheels; bogie centres `bogie_spacing / 2` ahead of and
//!   behind the body's centre, wheels `wheelbase / 2` ahead of and behind each bogie's centre.
//!   `cars = N` cars, `car_spacing` apart (centre to centre), make a train.

pub mod model;

pub use model::VehicleModel;

use crate::error::{require_non_negative, require_positive, Error, Result};

/// Standard gravity [m/s^2] (the default of `gravity`).
pub const STANDARD_GRAVITY: f64 = 9.81;

/// A quarter car (per wheel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuarterCar {
    /// Unsprung (wheel) mass [kg].
    pub unsprung_mass: f64,
    /// Primary suspension stiffness [N/m].
    pub primary_stiffness: f64,
    /// Primary suspension damping [N s/m].
    pub primary_damping: f64,
    /// Bogie share [kg].
    pub bogie_mass: f64,
    /// Secondary suspension stiffness [N/m].
    pub secondary_stiffness: f64,
    /// Secondary suspension damping [N s/m].
    pub secondary_damping: f64,
    /// Body share [kg].
    pub body_mass: f64,
}

/// The planar 10-DOF car, and a train of equal cars.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Car {
    /// Body mass [kg].
    pub body_mass: f64,
    /// Body pitch inertia [kg m^2].
    pub body_pitch_inertia: f64,
    /// Mass of one bogie [kg].
    pub bogie_mass: f64,
    /// Pitch inertia of one bogie [kg m^2].
    pub bogie_pitch_inertia: f64,
    /// Unsprung mass per wheel [kg].
    pub unsprung_mass: f64,
    /// Primary stiffness per wheel [N/m].
    pub primary_stiffness: f64,
    /// Primary damping per wheel [N s/m].
    pub primary_damping: f64,
    /// Secondary stiffness per bogie [N/m].
    pub secondary_stiffness: f64,
    /// Secondary damping per bogie [N s/m].
    pub secondary_damping: f64,
    /// Distance between the bogie centres [m].
    pub bogie_spacing: f64,
    /// Distance between the wheels of a bogie [m].
    pub wheelbase: f64,
    /// Number of cars (>= 1).
    pub cars: usize,
    /// Distance between the centres of consecutive cars [m] (needed when `cars > 1`).
    pub car_spacing: f64,
}

/// What a vehicle is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VehicleKind {
    /// A single wheel with a static load.
    Wheel {
        /// Unsprung mass [kg].
        unsprung_mass: f64,
        /// Total static wheel load [N].
        static_load: f64,
    },
    /// A quarter car.
    QuarterCar(QuarterCar),
    /// A car or a train of cars.
    Car(Car),
}

/// A vehicle on the rail: its kind and its motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Vehicle {
    /// What it is.
    pub kind: VehicleKind,
    /// Speed [m/s] (> 0, towards +x).
    pub speed: f64,
    /// Position of its first (leading) wheel at t = 0 [m].
    pub start: f64,
    /// Gravity [m/s^2].
    pub gravity: f64,
}

impl Vehicle {
    /// Checks the parameters; `key` names the scenario table (`vehicle[0]`).
    pub fn validate(&self, key: &str) -> Result<()> {
        let k = |name: &str| format!("{key}.{name}");
        require_positive(&k("speed"), self.speed, "[m/s] (vehicles move towards +x)")?;
        if !self.start.is_finite() {
            return Err(Error::invalid(
                &k("start"),
                self.start,
                "must be a finite position [m]",
            ));
        }
        require_positive(&k("gravity"), self.gravity, "[m/s^2]")?;
        match self.kind {
            VehicleKind::Wheel {
                unsprung_mass,
                static_load,
            } => {
                require_positive(&k("unsprung_mass"), unsprung_mass, "[kg]")?;
                require_positive(&k("static_load"), static_load, "[N]")?;
            }
            VehicleKind::QuarterCar(q) => {
                require_positive(&k("unsprung_mass"), q.unsprung_mass, "[kg]")?;
                require_positive(&k("bogie_mass"), q.bogie_mass, "[kg]")?;
                require_positive(&k("body_mass"), q.body_mass, "[kg]")?;
                require_positive(&k("primary_stiffness"), q.primary_stiffness, "[N/m]")?;
                require_positive(&k("secondary_stiffness"), q.secondary_stiffness, "[N/m]")?;
                require_non_negative(&k("primary_damping"), q.primary_damping, "[N s/m]")?;
                require_non_negative(&k("secondary_damping"), q.secondary_damping, "[N s/m]")?;
            }
            VehicleKind::Car(c) => {
                require_positive(&k("body_mass"), c.body_mass, "[kg]")?;
                require_positive(&k("body_pitch_inertia"), c.body_pitch_inertia, "[kg m^2]")?;
                require_positive(&k("bogie_mass"), c.bogie_mass, "[kg]")?;
                require_positive(&k("bogie_pitch_inertia"), c.bogie_pitch_inertia, "[kg m^2]")?;
                require_positive(&k("unsprung_mass"), c.unsprung_mass, "[kg]")?;
                require_positive(&k("primary_stiffness"), c.primary_stiffness, "[N/m]")?;
                require_positive(&k("secondary_stiffness"), c.secondary_stiffness, "[N/m]")?;
                require_non_negative(&k("primary_damping"), c.primary_damping, "[N s/m]")?;
                require_non_negative(&k("secondary_damping"), c.secondary_damping, "[N s/m]")?;
                require_positive(&k("bogie_spacing"), c.bogie_spacing, "[m]")?;
                require_positive(&k("wheelbase"), c.wheelbase, "[m]")?;
                if c.wheelbase >= c.bogie_spacing {
                    return Err(Error::invalid(
                        &k("wheelbase"),
                        c.wheelbase,
                        &format!(
                            "the bogies' wheels would overlap: the wheelbase must be shorter than \
                             bogie_spacing = {} m",
                            c.bogie_spacing
                        ),
                    ));
                }
                if c.cars == 0 {
                    return Err(Error::invalid(&k("cars"), c.cars, "must be >= 1"));
                }
                if c.cars > 1 {
                    let length = c.bogie_spacing + c.wheelbase;
                    if !(c.car_spacing.is_finite() && c.car_spacing > length) {
                        return Err(Error::invalid(
                            &k("car_spacing"),
                            c.car_spacing,
                            &format!(
                                "cars {length} m long from first to last wheel need a car spacing \
                                 (centre to centre) greater than that"
                            ),
                        ));
                    }
                }
            }
        }
        Ok(())
    }

    /// The assembled multibody model.
    pub fn model(&self) -> VehicleModel {
        VehicleModel::of(self)
    }

    /// Position of wheel `wheel` at time `t` [s] [m], given its offset behind the first wheel.
    pub fn wheel_position(&self, offset: f64, t: f64) -> f64 {
        self.start - offset + self.speed * t
    }

    /// Distance rolled by time `t` [m].
    pub fn rolled(&self, t: f64) -> f64 {
        self.speed * t
    }
}
