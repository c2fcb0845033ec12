//! The local nonlinearities of a time-domain run ([`InteractionSpec`]): vehicles on the rail
//! with their contact law and wheel defects, the rail's profile, and unilateral supports of
//! sleepers. Built from the vehicle tables of a scenario by the scenario layer; [`validate`] checks it
//! against the run's mesh and time stepping.

use crate::contact::ContactLaw;
use crate::error::{Error, Result};
use crate::irregularity::{RailIrregularity, RailProfile};
use crate::mesh::Mesh;
use crate::newmark::NewmarkParameters;
use crate::timedomain::interaction::VehicleSetup;
use crate::timedomain::time_step::{ADVISED_STEPS_PER_LOAD_SCALE, MIN_STEPS_PER_LOAD_SCALE};
use crate::warning::Warning;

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

    /// The surface of each of `rails` rails (1 or 2), left then right: on two rails the
    /// right rail's own where an irregularity names a rail, else the same surface on both.
    pub fn rail_profiles(&self, rails: usize) -> Vec<RailProfile> {
        match rails {
            1 => vec![self.profile.clone()],
            _ => {
                let right = self.right_profile.clone();
                vec![
                    self.profile.clone(),
                    right.unwrap_or_else(|| self.profile.clone()),
                ]
            }
        }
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

/// The part of `mesh` a wheel may use, for messages: `the usable interior x = a .. b m (the
/// meshed track x = s .. e m minus its absorbing zones, L m at each end)`; `inner` [m] is the
/// interior outside the absorbing zones.
fn usable_interior(mesh: &Mesh, inner: (f64, f64)) -> String {
    let (lo, hi) = inner;
    let (start, end) = (mesh.start(), mesh.end());
    let zones = if (lo - start - (end - hi)).abs() <= 1e-9 * (end - start).abs() {
        format!("{} m at each end", short(lo - start))
    } else {
        format!("{} m and {} m", short(lo - start), short(end - hi))
    };
    format!(
        "the usable interior x = {lo} .. {hi} m (the meshed track x = {start} .. {end} m minus \
         its absorbing zones, {zones}, where the rail is damped to absorb the waves)"
    )
}

/// `x` with at most 9 significant digits, trailing zeros dropped (`0.30000000000000004` ->
/// `0.3`).
fn short(x: f64) -> String {
    let s = format!("{:.9e}", x);
    s.parse::<f64>().map_or(s, |v| format!("{v}"))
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
) -> Result<Vec<Warning>> {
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
    let range = usable_interior(mesh, inner);
    for (v, setup) in spec.vehicles.iter().enumerate() {
        let key = format!("vehicle[{v}]");
        let vehicle = &setup.vehicle;
        let model = vehicle.model();
        let last = model.wheel_offsets.iter().copied().fold(0.0, f64::max);
        let first_x = vehicle.wheel_position(0.0, 0.0);
        let last_x = vehicle.wheel_position(last, 0.0);
        if last_x < lo - 1e-9 || first_x > hi + 1e-9 {
            let stand = if model.wheel_offsets.len() == 1 {
                format!("the wheel stands at x = {first_x} m at t = 0")
            } else {
                format!(
                    "the wheels stand at x = {last_x} .. {first_x} m at t = 0 (the vehicle is \
                     {last} m long from first to last wheel)"
                )
            };
            return Err(Error::invalid(
                &format!("{key}.start"),
                vehicle.start,
                &format!(
                    "every wheel must start inside {range}: {stand}; a start from {} to {hi} m \
                     keeps every wheel inside at t = 0",
                    short(lo + last)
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
                    "the leading wheel leaves the track at t = {t_leave:.6} s (x = {hi} m, \
                     the end of {range}), before the end of the run at {} s; shorten \
                     time.duration or lengthen the mesh",
                    short(duration)
                ),
            ));
        }
        let h = mesh.shortest_element();
        let per_step = vehicle.speed * newmark.time_step / h;
        if per_step > 1.0 {
            warnings.push(Warning::CoarseLoadPath(format!(
                "time.step = {} s: {key} moving at {} m/s crosses {per_step:.2} rail elements \
                 ({h} m) per step: its contact point jumps past elements, which forces the rail \
                 at the element-passing frequency and folds it back into the computed band; a \
                 step of at most {:.3e} s avoids it",
                newmark.time_step,
                vehicle.speed,
                h / vehicle.speed
            )));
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
            warnings.push(Warning::CoarseTimeStep(format!(
                "time.step = {dt} s gives vehicle[{v}] only {per:.1} steps per {what} \
                 ({duration:.3e} s; {ADVISED_STEPS_PER_LOAD_SCALE} advised): the trapezoidal \
                 rule lengthens the period at {frequency:.1} Hz by {:.1} %",
                100.0 * newmark.period_error(frequency)
            )));
        }
    }
    Ok(warnings)
}
