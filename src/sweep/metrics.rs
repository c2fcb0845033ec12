//! Metrics of a sweep's runs: one number per run and metric, the summary's columns. Each is
//! defined once here, from what the run's result file holds.
//!
//! Time domain (`command = "run"`), from the probe histories of the HDF5 file: the largest
//! absolute value over time and over every probe, or over one probe with `name@x` (`x` the
//! probe's position [m] in `[output] probes`):
//!
//! | metric | unit | of |
//! | --- | --- | --- |
//! | `max_rail_displacement` | m | `/probes/rail_displacement` |
//! | `max_rail_velocity` | m/s | `/probes/rail_velocity` |
//! | `max_sleeper_displacement` | m | `/probes/sleeper_displacement` (sleeper nearest each probe) |
//! | `max_pad_force` | N | `/probes/pad_force` |
//! | `max_ballast_force` | N | `/probes/ballast_force` |
//!
//! Of the vehicles of a run (`/vehicle`), over the recorded rows and every wheel, or over one
//! wheel with `name@n` (`n` = 1, 2, ...: the n-th wheel of the file, in the order of its
//! `/vehicle` attribute `wheels`: each vehicle's leading wheel first, vehicles in the order of
//! their tables; on two rails each wheelset's left wheel, then its right one):
//!
//! | metric | unit | of |
//! | --- | --- | --- |
//! | `max_contact_force` | N | largest of `/vehicle/contact_force` (compression positive) |
//! | `min_contact_force` | N | smallest of `/vehicle/contact_force` (0: contact lost) |
//! | `max_contact_force_range` | N | largest, over the wheels, of a wheel's largest minus smallest contact force |
//! | `p1_force` | N | a dipped joint's P1: largest contact force within [`P1_WINDOW`] (1 ms) after the wheel reaches the joint |
//! | `p2_force` | N | a dipped joint's P2: largest contact force after that, up to [`P2_WINDOW_END`] (10 ms) after the joint |
//!
//! P1 and P2 are the forces of Jenkins et al. (1974, "The effect of track and vehicle
//! parameters on wheel/rail vertical dynamic forces", Railway Engineering Journal 3): P1 the
//! high-frequency peak (the wheel and the rail's contact mass on the contact spring, around
//! 0.25-0.5 ms after the joint), P2 the lower-frequency one (the unsprung mass on the track,
//! 30-90 Hz: a peak some 3-8 ms after the joint). The joints are the `[[irregularity]]`
//! tables of `kind = "dipped-joint"` of the run's scenario (the file's `scenario` attribute);
//! the time a wheel reaches a joint is that of the first recorded row with the wheel at or
//! past it (`/vehicle/position`); with several joints the largest over them. The windows are
//! raw recorded rows (no filter): on a coarse `[output] every` the peaks are those of the
//! rows, and a landing after a loss of contact within 10 ms counts as P2 (`trackdyn
//! validate`'s P2, checked against Jenkins' formula, low-passes the force and stops at the
//! first peak instead).
//!
//! Of the sleepers (`/envelopes`, every sleeper at every step, not only the recorded rows),
//! over every sleeper or the one at `name@x` (`x` its position [m]):
//!
//! | metric | unit | of |
//! | --- | --- | --- |
//! | `max_sleeper_force` | N | largest absolute force a sleeper transmits to the ballast (`/envelopes/ballast_force_max`, `_min`; on two rails the whole sleeper's; for a hanging sleeper its contact force) |
//!
//! Frequency domain (`command = "receptance"`), from the receptance over the frequencies of
//! `[sweep.options]`; `name@f` at one of those frequencies [Hz]:
//!
//! | metric | unit | meaning |
//! | --- | --- | --- |
//! | `max_receptance` | m/N | largest rail `|H|` |
//! | `max_sleeper_receptance` | m/N | largest sleeper `|H|` |
//! | `peak_frequency` | Hz | frequency of the largest rail `|H|` (the lowest, if several) |
//! | `min_dynamic_stiffness` | N/m | smallest `1 / |H|` of the rail |
//! | `receptance@f` | m/N | rail `|H|` at `f` |
//! | `sleeper_receptance@f` | m/N | sleeper `|H|` at `f` |
//! | `dynamic_stiffness@f` | N/m | rail `1 / |H|` at `f` |

use std::path::Path;

use crate::error::{Error, Result};
use crate::output::envelope_plot::{read_envelopes, EnvelopeData};
use crate::output::hdf5::RunData;
use crate::output::hdf5::Table;
use crate::output::hdf5_vehicle::{read_vehicles, VehicleData};
use crate::C64;

/// Length [s] of the P1 window: from the row where the wheel reaches the joint to 1 ms after
/// (Jenkins et al. 1974: P1 some 0.25-0.5 ms after the joint).
pub const P1_WINDOW: f64 = 1e-3;

/// End [s], after the wheel reaches the joint, of the P2 window, which starts where the P1
/// window ends (P2 at 30-90 Hz: its peak some 3-8 ms after the joint).
pub const P2_WINDOW_END: f64 = 10e-3;

/// Which command's metrics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MetricKind {
    /// Of a time-domain run.
    TimeDomain,
    /// Of a receptance.
    Receptance,
}

/// Whether a metric takes `@value`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum At {
    /// Optional: one probe, else all.
    OptionalProbe,
    /// Optional: one wheel (1-based), else all.
    OptionalWheel,
    /// Optional: one sleeper (its position [m]), else all.
    OptionalSleeper,
    /// Not allowed.
    Never,
    /// Required: a frequency [Hz].
    RequiredFrequency,
}

/// The quantity a metric is taken of.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// Rail displacement at the probes [m].
    RailDisplacement,
    /// Rail velocity at the probes [m/s].
    RailVelocity,
    /// Displacement of the sleeper nearest each probe [m].
    SleeperDisplacement,
    /// Pad force of that sleeper [N].
    PadForce,
    /// Ballast force under that sleeper [N].
    BallastForce,
    /// Largest contact force of the wheels [N].
    MaxContactForce,
    /// Smallest contact force of the wheels [N].
    MinContactForce,
    /// Largest range (largest minus smallest) of a wheel's contact force [N].
    ContactForceRange,
    /// A dipped joint's P1 force [N].
    P1Force,
    /// A dipped joint's P2 force [N].
    P2Force,
    /// Largest absolute force of a sleeper on the ballast, every step [N].
    SleeperForce,
    /// Largest rail receptance [m/N].
    MaxReceptance,
    /// Largest sleeper receptance [m/N].
    MaxSleeperReceptance,
    /// Frequency of the largest rail receptance [Hz].
    PeakFrequency,
    /// Smallest rail dynamic stiffness [N/m].
    MinDynamicStiffness,
    /// Rail receptance at one frequency [m/N].
    Receptance,
    /// Sleeper receptance at one frequency [m/N].
    SleeperReceptance,
    /// Rail dynamic stiffness at one frequency [N/m].
    DynamicStiffness,
}

struct Definition {
    name: &'static str,
    kind: MetricKind,
    quantity: Quantity,
    at: At,
    unit: &'static str,
    description: &'static str,
}

const DEFINITIONS: [Definition; 18] = [
    Definition {
        name: "max_rail_displacement",
        kind: MetricKind::TimeDomain,
        quantity: Quantity::RailDisplacement,
        at: At::OptionalProbe,
        unit: "m",
        description: "largest absolute rail displacement over time and probes",
    },
    Definition {
        name: "max_rail_velocity",
        kind: MetricKind::TimeDomain,
        quantity: Quantity::RailVelocity,
        at: At::OptionalProbe,
        unit: "m/s",
        description: "largest absolute rail velocity over time and probes",
    },
    Definition {
        name: "max_sleeper_displacement",
        kind: MetricKind::TimeDomain,
        quantity: Quantity::SleeperDisplacement,
        at: At::OptionalProbe,
        unit: "m",
        description: "largest absolute displacement of the sleepers nearest the probes, over time",
    },
    Definition {
        name: "max_pad_force",
        kind: MetricKind::TimeDomain,
        quantity: Quantity::PadForce,
        at: At::OptionalProbe,
        unit: "N",
        description: "largest absolute pad force of the sleepers nearest the probes, over time",
    },
    Definition {
        name: "max_ballast_force",
        kind: MetricKind::TimeDomain,
        quantity: Quantity::BallastForce,
        at: At::OptionalProbe,
        unit: "N",
        description:
            "largest absolute ballast force under the sleepers nearest the probes, over time",
    },
    Definition {
        name: "max_contact_force",
        kind: MetricKind::TimeDomain,
        quantity: Quantity::MaxContactForce,
        at: At::OptionalWheel,
        unit: "N",
        description: "largest wheel-rail contact force over the recorded rows and the wheels",
    },
    Definition {
        name: "min_contact_force",
        kind: MetricKind::TimeDomain,
        quantity: Quantity::MinContactForce,
        at: At::OptionalWheel,
        unit: "N",
        description:
            "smallest wheel-rail contact force over the recorded rows and the wheels (0: contact lost)",
    },
    Definition {
        name: "max_contact_force_range",
        kind: MetricKind::TimeDomain,
        quantity: Quantity::ContactForceRange,
        at: At::OptionalWheel,
        unit: "N",
        description:
            "largest, over the wheels, of a wheel's largest minus smallest contact force over the \
             recorded rows",
    },
    Definition {
        name: "p1_force",
        kind: MetricKind::TimeDomain,
        quantity: Quantity::P1Force,
        at: At::OptionalWheel,
        unit: "N",
        description: "a dipped joint's P1 (Jenkins et al. 1974): largest contact force within \
                      1 ms after the wheel reaches the joint",
    },
    Definition {
        name: "p2_force",
        kind: MetricKind::TimeDomain,
        quantity: Quantity::P2Force,
        at: At::OptionalWheel,
        unit: "N",
        description: "a dipped joint's P2 (Jenkins et al. 1974): largest contact force from 1 \
                      to 10 ms after the wheel reaches the joint",
    },
    Definition {
        name: "max_sleeper_force",
        kind: MetricKind::TimeDomain,
        quantity: Quantity::SleeperForce,
        at: At::OptionalSleeper,
        unit: "N",
        description: "largest absolute force a sleeper transmits to the ballast, every sleeper \
                      at every step",
    },
    Definition {
        name: "max_receptance",
        kind: MetricKind::Receptance,
        quantity: Quantity::MaxReceptance,
        at: At::Never,
        unit: "m/N",
        description: "largest magnitude of the rail receptance over the frequencies",
    },
    Definition {
        name: "max_sleeper_receptance",
        kind: MetricKind::Receptance,
        quantity: Quantity::MaxSleeperReceptance,
        at: At::Never,
        unit: "m/N",
        description: "largest magnitude of the sleeper receptance over the frequencies",
    },
    Definition {
        name: "peak_frequency",
        kind: MetricKind::Receptance,
        quantity: Quantity::PeakFrequency,
        at: At::Never,
        unit: "Hz",
        description: "frequency of the largest rail receptance magnitude",
    },
    Definition {
        name: "min_dynamic_stiffness",
        kind: MetricKind::Receptance,
        quantity: Quantity::MinDynamicStiffness,
        at: At::Never,
        unit: "N/m",
        description: "smallest magnitude of the rail dynamic stiffness 1/|H| over the frequencies",
    },
    Definition {
        name: "receptance",
        kind: MetricKind::Receptance,
        quantity: Quantity::Receptance,
        at: At::RequiredFrequency,
        unit: "m/N",
        description: "magnitude of the rail receptance at the frequency after @ [Hz]",
    },
    Definition {
        name: "sleeper_receptance",
        kind: MetricKind::Receptance,
        quantity: Quantity::SleeperReceptance,
        at: At::RequiredFrequency,
        unit: "m/N",
        description: "magnitude of the sleeper receptance at the frequency after @ [Hz]",
    },
    Definition {
        name: "dynamic_stiffness",
        kind: MetricKind::Receptance,
        quantity: Quantity::DynamicStiffness,
        at: At::RequiredFrequency,
        unit: "N/m",
        description: "magnitude of the rail dynamic stiffness 1/|H| at the frequency after @ [Hz]",
    },
];

impl MetricKind {
    /// The metric names of this kind, for messages.
    pub fn names(self) -> String {
        DEFINITIONS
            .iter()
            .filter(|d| d.kind == self)
            .map(|d| match d.at {
                At::OptionalProbe => format!("{} (or {}@x for the probe at x m)", d.name, d.name),
                At::OptionalWheel => {
                    format!("{} (or {}@n for the n-th wheel, 1-based)", d.name, d.name)
                }
                At::OptionalSleeper => {
                    format!("{} (or {}@x for the sleeper at x m)", d.name, d.name)
                }
                At::Never => d.name.to_string(),
                At::RequiredFrequency => format!("{}@f (f in Hz)", d.name),
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// One metric of a sweep: a summary column.
#[derive(Debug, Clone, PartialEq)]
pub struct Metric {
    /// The name as written in the sweep file (the column name), e.g. `max_pad_force@0.3`.
    pub name: String,
    /// What it is taken of.
    pub quantity: Quantity,
    /// The probe position [m] or frequency [Hz] after `@`.
    pub at: Option<f64>,
    /// Unit of its values.
    pub unit: &'static str,
    /// What it is.
    pub description: String,
}

impl Metric {
    /// Parses `name` or `name@value` among the metrics of `kind`.
    pub fn parse(text: &str, kind: MetricKind) -> Result<Metric> {
        let (name, at_text) = match text.split_once('@') {
            Some((n, a)) => (n, Some(a)),
            None => (text, None),
        };
        let unknown = || {
            Error::invalid(
                "sweep.metrics",
                format!("\"{text}\""),
                &format!("unknown metric; allowed: {}", kind.names()),
            )
        };
        let d = DEFINITIONS
            .iter()
            .find(|d| d.name == name && d.kind == kind)
            .ok_or_else(unknown)?;
        let at = match at_text {
            None => None,
            Some(a) => match a.trim().parse::<f64>() {
                Ok(v) if v.is_finite() => Some(v),
                _ => {
                    return Err(Error::invalid(
                        "sweep.metrics",
                        format!("\"{text}\""),
                        "the value after @ must be a number (a probe position [m] or a \
                         frequency [Hz])",
                    ))
                }
            },
        };
        let description = match (d.at, at) {
            (At::Never, Some(_)) => {
                return Err(Error::invalid(
                    "sweep.metrics",
                    format!("\"{text}\""),
                    &format!("{} takes no @value", d.name),
                ))
            }
            (At::RequiredFrequency, None) => {
                return Err(Error::invalid(
                    "sweep.metrics",
                    format!("\"{text}\""),
                    &format!(
                        "{} needs a frequency: {}@f with f in Hz, one of the frequencies of \
                         [sweep.options]",
                        d.name, d.name
                    ),
                ))
            }
            (At::OptionalProbe, Some(x)) => format!("{}, at the probe x = {x} m", d.description),
            (At::OptionalWheel, Some(n)) => {
                if n < 1.0 || n.fract() != 0.0 || n > u32::MAX as f64 {
                    return Err(Error::invalid(
                        "sweep.metrics",
                        format!("\"{text}\""),
                        &format!(
                            "{}@n takes a wheel number n = 1, 2, ... (the n-th wheel of the \
                             run's /vehicle datasets)",
                            d.name
                        ),
                    ));
                }
                format!("{}, of wheel {n}", d.description)
            }
            (At::OptionalSleeper, Some(x)) => {
                format!("{}, of the sleeper at x = {x} m", d.description)
            }
            _ => d.description.to_string(),
        };
        Ok(Metric {
            name: text.to_string(),
            quantity: d.quantity,
            at,
            unit: d.unit,
            description,
        })
    }

    /// Whether the metric is taken of the probe rows (its `@x` a probe position).
    fn of_probes(&self) -> bool {
        matches!(
            self.quantity,
            Quantity::RailDisplacement
                | Quantity::RailVelocity
                | Quantity::SleeperDisplacement
                | Quantity::PadForce
                | Quantity::BallastForce
        )
    }

    /// Checks before any run that the time-domain metric applies to the run `run`: its probe
    /// (`@x`) is one of the run's, a wheel metric's run has vehicles (and a wheel `@n`), P1 and
    /// P2 have a dipped joint.
    pub fn check_run(&self, run: &crate::timedomain::RunSpec) -> Result<()> {
        self.probe_index(&run.output.probes)?;
        if !self.needs_vehicles() {
            return Ok(());
        }
        let wheels = run.interaction.wheel_count();
        if wheels == 0 {
            return Err(Error::invalid(
                "sweep.metrics",
                format!("\"{}\"", self.name),
                "the base scenario has no [[vehicle]]: a contact-force metric needs one",
            ));
        }
        if matches!(self.quantity, Quantity::P1Force | Quantity::P2Force) {
            let i = &run.interaction;
            let joint = std::iter::once(&i.profile)
                .chain(i.right_profile.as_ref())
                .flat_map(|p| &p.parts)
                .any(|p| matches!(p, crate::irregularity::RailIrregularity::DippedJoint(_)));
            if !joint {
                return Err(Error::invalid(
                    "sweep.metrics",
                    format!("\"{}\"", self.name),
                    "the base scenario has no dipped joint ([[irregularity]] kind = \
                     \"dipped-joint\"): P1 and P2 are the forces of a dipped joint",
                ));
            }
        }
        Ok(())
    }

    /// For a time-domain metric of the probes with `@x`: the index of the probe at `x` among
    /// `probes` [m] (within 1e-9 m); `Ok(None)` for all probes (and for the other metrics,
    /// whose `@` selects a wheel or a sleeper).
    pub fn probe_index(&self, probes: &[f64]) -> Result<Option<usize>> {
        let Some(x) = self.at.filter(|_| self.of_probes()) else {
            return Ok(None);
        };
        probes
            .iter()
            .position(|p| (p - x).abs() <= 1e-9)
            .map(Some)
            .ok_or_else(|| {
                Error::invalid(
                    "sweep.metrics",
                    format!("\"{}\"", self.name),
                    &format!("no probe at x = {x} m: the run's [output] probes are {probes:?} [m]"),
                )
            })
    }

    /// For a frequency-domain metric with `@f`: the index of `f` among `frequencies` [Hz]
    /// (within 1e-9 Hz relative).
    pub fn frequency_index(&self, frequencies: &[f64]) -> Result<Option<usize>> {
        let Some(f) = self.at else { return Ok(None) };
        frequencies
            .iter()
            .position(|g| (g - f).abs() <= 1e-9 * f.abs().max(1.0))
            .map(Some)
            .ok_or_else(|| {
                Error::invalid(
                    "sweep.metrics",
                    format!("\"{}\"", self.name),
                    &format!(
                        "{f} Hz is not one of the frequencies of [sweep.options] (from {} to {} \
                         Hz)",
                        frequencies.first().copied().unwrap_or(f64::NAN),
                        frequencies.last().copied().unwrap_or(f64::NAN)
                    ),
                )
            })
    }

    /// Whether the metric is taken of the `/vehicle` group.
    fn needs_vehicles(&self) -> bool {
        matches!(
            self.quantity,
            Quantity::MaxContactForce
                | Quantity::MinContactForce
                | Quantity::ContactForceRange
                | Quantity::P1Force
                | Quantity::P2Force
        )
    }

    /// For a vehicle metric with `@n`: the index (0-based) of wheel `n` among `wheels` (the
    /// file's labels); `Ok(None)` for all wheels.
    pub fn wheel_index(&self, wheels: &[String]) -> Result<Option<usize>> {
        let Some(n) = self.at else { return Ok(None) };
        let j = n as usize;
        if n >= 1.0 && j <= wheels.len() {
            return Ok(Some(j - 1));
        }
        let listed: Vec<String> = wheels
            .iter()
            .enumerate()
            .map(|(i, w)| format!("{} = {w}", i + 1))
            .collect();
        Err(Error::invalid(
            "sweep.metrics",
            format!("\"{}\"", self.name),
            &format!(
                "no wheel {n}: the run has {} wheel(s) ({})",
                wheels.len(),
                listed.join(", ")
            ),
        ))
    }

    /// The metric of a time-domain run read back from its result file.
    pub fn of_run(&self, results: &RunResults) -> Result<f64> {
        let p = &results.data.probes;
        let table = match self.quantity {
            Quantity::RailDisplacement => &p.rail_displacement,
            Quantity::RailVelocity => &p.rail_velocity,
            Quantity::SleeperDisplacement => &p.sleeper_displacement,
            Quantity::PadForce => &p.pad_force,
            Quantity::BallastForce => &p.ballast_force,
            Quantity::SleeperForce => return self.of_sleepers(results.envelopes.as_ref()),
            Quantity::MaxContactForce
            | Quantity::MinContactForce
            | Quantity::ContactForceRange
            | Quantity::P1Force
            | Quantity::P2Force => return self.of_wheels(results),
            _ => {
                return Err(Error::Output(format!(
                    "metric {} is not one of a time-domain run",
                    self.name
                )))
            }
        };
        Ok(match self.probe_index(&p.x)? {
            Some(j) => largest_absolute((0..table.rows).map(|i| table.get(i, j))),
            None => max_abs_all(table),
        })
    }

    /// A metric of the wheels (module docs).
    fn of_wheels(&self, results: &RunResults) -> Result<f64> {
        let v = results
            .vehicles
            .as_ref()
            .filter(|v| !v.wheels.is_empty())
            .ok_or_else(|| {
                Error::invalid(
                    "sweep.metrics",
                    format!("\"{}\"", self.name),
                    "the run has no vehicles (no wheel in the result file's /vehicle group): \
                     a contact-force metric needs a [[vehicle]]",
                )
            })?;
        let wheels: Vec<usize> = match self.wheel_index(&v.wheels)? {
            Some(j) => vec![j],
            None => (0..v.wheels.len()).collect(),
        };
        let force = |j: usize| v.column(&v.contact_force, j);
        Ok(match self.quantity {
            Quantity::MaxContactForce => {
                extreme(wheels.iter().flat_map(|&j| force(j)), Extreme::Largest)
            }
            Quantity::MinContactForce => {
                extreme(wheels.iter().flat_map(|&j| force(j)), Extreme::Smallest)
            }
            Quantity::ContactForceRange => extreme(
                wheels.iter().map(|&j| {
                    let f = force(j);
                    extreme(f.iter().copied(), Extreme::Largest)
                        - extreme(f.iter().copied(), Extreme::Smallest)
                }),
                Extreme::Largest,
            ),
            _ => self.of_joints(results, v, &wheels)?,
        })
    }

    /// P1 or P2 over the dipped joints of the run's scenario and `wheels` (module docs).
    fn of_joints(&self, results: &RunResults, v: &VehicleData, wheels: &[usize]) -> Result<f64> {
        let joints = dipped_joints(&results.data.scenario)?;
        if joints.is_empty() {
            return Err(Error::invalid(
                "sweep.metrics",
                format!("\"{}\"", self.name),
                "the run's scenario has no dipped joint ([[irregularity]] kind = \
                 \"dipped-joint\"): P1 and P2 are the forces of a dipped joint",
            ));
        }
        let (from, to) = match self.quantity {
            Quantity::P1Force => (0.0, P1_WINDOW),
            _ => (P1_WINDOW, P2_WINDOW_END),
        };
        let time = &results.data.time;
        let mut peaks = Vec::new();
        for &j in wheels {
            let position = v.column(&v.position, j);
            let force = v.column(&v.contact_force, j);
            for &joint in &joints {
                let Some(i) = position.iter().position(|&x| x >= joint) else {
                    continue;
                };
                let Some(&t0) = time.get(i) else { continue };
                let window = time
                    .iter()
                    .zip(&force)
                    .skip(i)
                    .filter(|(t, _)| window_contains(**t - t0, from, to))
                    .map(|(_, f)| *f);
                peaks.push(extreme(window, Extreme::Largest));
            }
        }
        if peaks.is_empty() {
            return Err(Error::invalid(
                "sweep.metrics",
                format!("\"{}\"", self.name),
                &format!(
                    "no wheel reaches a dipped joint (at {joints:?} m) before the end of the \
                     run: run longer or start the vehicle before the joint"
                ),
            ));
        }
        Ok(extreme(peaks.into_iter(), Extreme::Largest))
    }

    /// `max_sleeper_force` from the envelopes (module docs).
    fn of_sleepers(&self, envelopes: Option<&EnvelopeData>) -> Result<f64> {
        let e = envelopes.ok_or_else(|| {
            Error::Output(format!(
                "metric {}: the result file has no /envelopes (written before they were \
                 recorded)",
                self.name
            ))
        })?;
        let (max, min) = (
            e.envelope("ballast_force_max"),
            e.envelope("ballast_force_min"),
        );
        let sleepers: Vec<usize> = match self.at {
            None => (0..max.len()).collect(),
            Some(x) => vec![e
                .x
                .iter()
                .position(|s| (s - x).abs() <= 1e-9)
                .ok_or_else(|| {
                    Error::invalid(
                        "sweep.metrics",
                        format!("\"{}\"", self.name),
                        &format!(
                            "no sleeper at x = {x} m: the sleepers are at {} ... {} m",
                            e.x.first().copied().unwrap_or(f64::NAN),
                            e.x.last().copied().unwrap_or(f64::NAN)
                        ),
                    )
                })?],
        };
        Ok(largest_absolute(
            sleepers
                .iter()
                .flat_map(|&s| [max.get(s), min.get(s)])
                .map(|f| f.copied().unwrap_or(f64::NAN)),
        ))
    }

    /// The metric of a receptance: rail and sleeper receptance [m/N] at `frequencies` [Hz].
    pub fn of_receptance(&self, frequencies: &[f64], rail: &[C64], sleeper: &[C64]) -> Result<f64> {
        let peak = |h: &[C64]| largest_absolute(h.iter().map(|c| c.norm()));
        let at = |h: &[C64]| -> Result<f64> {
            let i = self
                .frequency_index(frequencies)?
                .ok_or_else(|| Error::Output(format!("metric {} has no frequency", self.name)))?;
            Ok(h[i].norm())
        };
        Ok(match self.quantity {
            Quantity::MaxReceptance => peak(rail),
            Quantity::MaxSleeperReceptance => peak(sleeper),
            Quantity::MinDynamicStiffness => 1.0 / peak(rail),
            Quantity::PeakFrequency => {
                let mut best = (f64::NAN, -1.0);
                for (f, h) in frequencies.iter().zip(rail) {
                    if h.norm() > best.1 {
                        best = (*f, h.norm());
                    }
                }
                best.0
            }
            Quantity::Receptance => at(rail)?,
            Quantity::SleeperReceptance => at(sleeper)?,
            Quantity::DynamicStiffness => 1.0 / at(rail)?,
            _ => {
                return Err(Error::Output(format!(
                    "metric {} is not one of a receptance",
                    self.name
                )))
            }
        })
    }
}

/// Largest absolute value; NaN if any value is NaN (a run that went wrong must not pass for
/// a small one); 0 for no values.
fn largest_absolute(values: impl Iterator<Item = f64>) -> f64 {
    let mut m = 0.0f64;
    for v in values {
        if v.is_nan() {
            return f64::NAN;
        }
        m = m.max(v.abs());
    }
    m
}

fn max_abs_all(table: &Table) -> f64 {
    largest_absolute(table.values.iter().copied())
}

/// Which extreme of signed values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Extreme {
    Largest,
    Smallest,
}

/// Largest or smallest value; NaN if any value is NaN or there are none.
fn extreme(values: impl Iterator<Item = f64>, which: Extreme) -> f64 {
    let mut m: Option<f64> = None;
    for v in values {
        if v.is_nan() {
            return f64::NAN;
        }
        m = Some(match (m, which) {
            (None, _) => v,
            (Some(a), Extreme::Largest) => a.max(v),
            (Some(a), Extreme::Smallest) => a.min(v),
        });
    }
    m.unwrap_or(f64::NAN)
}

/// Whether `dt` [s] after the wheel reaches a joint is in the window `(from, to]` (the P1
/// window, `from = 0`, includes the row at the joint itself).
fn window_contains(dt: f64, from: f64, to: f64) -> bool {
    dt <= to && (dt > from || (from == 0.0 && dt >= 0.0))
}

/// The positions [m] of the dipped joints of a run scenario's text (`[[irregularity]]` tables
/// of `kind = "dipped-joint"`, their `at`).
fn dipped_joints(scenario: &str) -> Result<Vec<f64>> {
    let doc: toml::Table = scenario.parse().map_err(|e| {
        Error::Output(format!(
            "the result file's scenario attribute is not TOML: {e}"
        ))
    })?;
    let Some(tables) = doc.get("irregularity").and_then(|v| v.as_array()) else {
        return Ok(Vec::new());
    };
    Ok(tables
        .iter()
        .filter(|t| t.get("kind").and_then(|k| k.as_str()) == Some("dipped-joint"))
        .filter_map(|t| match t.get("at") {
            Some(toml::Value::Float(x)) => Some(*x),
            Some(toml::Value::Integer(x)) => Some(*x as f64),
            _ => None,
        })
        .collect())
}

/// What the metrics of a time-domain run are read from: the probes (always), the vehicles
/// and the envelopes (when a metric needs them).
#[derive(Debug, Clone)]
pub struct RunResults {
    /// The probes and the root attributes ([`crate::output::hdf5::read_probes`]).
    pub data: RunData,
    /// The `/vehicle` group (`None`: not needed, or a run without vehicles).
    pub vehicles: Option<VehicleData>,
    /// The `/envelopes` group (`None`: not needed, or a file without them).
    pub envelopes: Option<EnvelopeData>,
}

impl RunResults {
    /// Reads what `metrics` need of the result file `path`.
    pub fn read(path: &Path, metrics: &[Metric]) -> Result<RunResults> {
        let data = crate::output::hdf5::read_probes(path)?;
        let vehicles = if metrics.iter().any(Metric::needs_vehicles) {
            read_vehicles(path)?
        } else {
            None
        };
        let envelopes = if metrics.iter().any(|m| m.quantity == Quantity::SleeperForce) {
            read_envelopes(path)?
        } else {
            None
        };
        Ok(RunResults {
            data,
            vehicles,
            envelopes,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_with_and_without_a_probe() {
        let m = Metric::parse("max_pad_force@0.3", MetricKind::TimeDomain).unwrap();
        assert_eq!(
            (m.quantity, m.at, m.unit),
            (Quantity::PadForce, Some(0.3), "N")
        );
        assert_eq!(m.probe_index(&[0.0, 0.3]).unwrap(), Some(1));
        let e = m.probe_index(&[0.0]).unwrap_err().to_string();
        assert!(e.contains("no probe at x = 0.3 m"), "{e}");
        for bad in ["max_force", "max_pad_force@x", "max_receptance"] {
            let e = Metric::parse(bad, MetricKind::TimeDomain)
                .unwrap_err()
                .to_string();
            assert!(e.contains("sweep.metrics") && e.contains(bad), "{e}");
        }
        let e = Metric::parse("receptance", MetricKind::Receptance)
            .unwrap_err()
            .to_string();
        assert!(e.contains("needs a frequency"), "{e}");
    }

    #[test]
    fn receptance_metrics_from_a_known_curve() {
        let f = [10.0, 20.0, 30.0];
        let rail = [
            C64::new(1e-9, 0.0),
            C64::new(0.0, -3e-9),
            C64::new(2e-9, 0.0),
        ];
        let sleeper = [C64::new(0.5e-9, 0.0); 3];
        let value = |name: &str| {
            Metric::parse(name, MetricKind::Receptance)
                .unwrap()
                .of_receptance(&f, &rail, &sleeper)
                .unwrap()
        };
        assert_eq!(value("max_receptance"), 3e-9);
        assert_eq!(value("peak_frequency"), 20.0);
        assert_eq!(value("min_dynamic_stiffness"), 1.0 / 3e-9);
        assert_eq!(value("receptance@30"), 2e-9);
        assert_eq!(value("dynamic_stiffness@10"), 1.0 / 1e-9);
        assert_eq!(value("sleeper_receptance@10"), 0.5e-9);
    }
}
