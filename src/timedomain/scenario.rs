//! The time-domain tables of a run scenario (`[mesh]`, `[time]`, `[[load]]`, `[output]`), their
//! parsing (serde, unknown keys rejected) and their checks, giving a [`RunSpec`].
//!
//! | key | unit | default | meaning |
//! | --- | --- | --- | --- |
//! | `mesh.sleepers` | - | required | number of sleepers, odd, >= 3; x = 0 at the middle one |
//! | `mesh.elements_per_span` | - | required | rail elements between two sleepers, >= 1 |
//! | `sleeper.spacing` (a list) | m | one spacing | uneven spacing: the length of every span, left to right, `mesh.sleepers - 1` entries > 0, the middle sleeper at x = 0 ([`RunSpec::spans`]); the Floquet commands refuse a list |
//! | `mesh.absorbing_length` | m | 18 | length of each absorbing end zone (0: none) |
//! | `mesh.absorbing_mass_damping` | 1/s | 2000 | peak mass-proportional damping in the zones |
//! | `mesh.absorbing_stiffness_damping` | s | 2e-5 | peak stiffness-proportional damping |
//! | `time.step` | s | required | time step: refused below [`MIN_STEPS_PER_LOAD_SCALE`] steps per load time scale, warned below [`ADVISED_STEPS_PER_LOAD_SCALE`] |
//! | `time.duration` | s | required | simulated time |
//! | `time.beta`, `time.gamma` | - | 0.25, 0.5 | Newmark parameters, `2 beta >= gamma >= 1/2` |
//! | `time.start_from_static` | - | true with a moving load or vehicles, else false | start from the static deflection under the loads at t = 0 (with vehicles: the static equilibrium of vehicles and track) |
//! | `load.kind` | - | required | `"impulse"`, `"harmonic"` or `"moving"` |
//! | `load.shape` | - | `"half-sine"` | impulse: `"half-sine"` or `"gaussian"` |
//! | `load.peak`, `load.duration`, `load.at` | N, s, m | required | impulse |
//! | `load.amplitude`, `load.frequency`, `load.at` | N, Hz, m | required | harmonic |
//! | `load.ramp` | s | 5 periods | harmonic: smooth ramp-in time |
//! | `load.force`, `load.speed`, `load.start` | N, m/s, m | required | moving |
//! | `load.frequency` | Hz | none | moving: a moving harmonic load `force cos(2 pi f t)` |
//! | `load.rail` | - | `"both"` | two rails only: `"left"`, `"right"` or `"both"` (the same force on each rail) |
//! | `output.file` | path | the scenario's path with `.h5` | result file (a relative path is taken as written, i.e. from the working directory) |
//! | `output.probes` | m | [] | probe positions |
//! | `output.every` | - | 1 | record every n-th step |
//! | `output.snapshots` | s | [] | snapshot times, ascending |
//! | `output.snapshot_interval` | s | none | snapshots at 0, interval, 2 interval, ... (instead of `snapshots`) |
//! | `vehicle`, `contact`, `irregularity`, `wheel_defect` | | none | vehicles on the rail: [`crate::scenario::vehicles`] |

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::{require_positive, Error, Result};
use crate::fe::absorb::AbsorbingZone;
pub use crate::fe::loads::LoadRailName;
use crate::fe::loads::{Load, LoadKind, LoadRail, LoadTimeScale, PulseShape};
use crate::mesh::Mesh;
use crate::newmark::NewmarkParameters;
use crate::scenario::vehicles::{self, InteractionSpec, VehicleTables};
use crate::support_line::{HangingSleeper, SupportLine, SupportSpec};
use crate::timedomain::OutputSettings;
use crate::track::Rails;
use crate::track::Track;

pub use crate::timedomain::time_step::{ADVISED_STEPS_PER_LOAD_SCALE, MIN_STEPS_PER_LOAD_SCALE};

/// Period error [-] that bounds the accurate band quoted in the warnings: 1 %.
pub const ACCURATE_PERIOD_ERROR: f64 = 0.01;

/// `[mesh]` as written in the file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeshTable {
    /// Number of sleepers (odd, >= 3).
    pub sleepers: i64,
    /// Rail elements per span (>= 1).
    pub elements_per_span: i64,
    /// Length of each absorbing zone [m].
    pub absorbing_length: Option<f64>,
    /// Peak mass-proportional damping of the zones [1/s].
    pub absorbing_mass_damping: Option<f64>,
    /// Peak stiffness-proportional damping of the zones [s].
    pub absorbing_stiffness_damping: Option<f64>,
}

/// `[time]` as written in the file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeTable {
    /// Time step [s].
    pub step: f64,
    /// Simulated duration [s].
    pub duration: f64,
    /// Newmark beta [-].
    pub beta: Option<f64>,
    /// Newmark gamma [-].
    pub gamma: Option<f64>,
    /// Start from the static deflection under the loads at t = 0.
    pub start_from_static: Option<bool>,
}

/// Load kind names of `[[load]] kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LoadKindName {
    /// A stationary pulse.
    Impulse,
    /// A stationary harmonic force.
    Harmonic,
    /// A moving (constant or harmonic) force.
    Moving,
}

/// Pulse shape names of `[[load]] shape`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PulseShapeName {
    /// Half a sine.
    HalfSine,
    /// A Gaussian.
    Gaussian,
}

/// One `[[load]]` as written in the file; which keys apply depends on `kind`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoadTable {
    /// Kind of load.
    pub kind: LoadKindName,
    /// Impulse shape.
    pub shape: Option<PulseShapeName>,
    /// Impulse peak force [N].
    pub peak: Option<f64>,
    /// Impulse duration [s].
    pub duration: Option<f64>,
    /// Position of a stationary load [m].
    pub at: Option<f64>,
    /// Harmonic amplitude [N].
    pub amplitude: Option<f64>,
    /// Frequency of a harmonic or moving harmonic load [Hz].
    pub frequency: Option<f64>,
    /// Harmonic ramp-in time [s].
    pub ramp: Option<f64>,
    /// Moving force [N].
    pub force: Option<f64>,
    /// Moving speed [m/s].
    pub speed: Option<f64>,
    /// Moving load position at t = 0 [m].
    pub start: Option<f64>,
    /// The rail it acts on, two-rail track only: `"left"`, `"right"` or `"both"` (default).
    pub rail: Option<LoadRailName>,
}

/// `[output]` as written in the file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputTable {
    /// Result file.
    pub file: Option<PathBuf>,
    /// Probe positions [m].
    #[serde(default)]
    pub probes: Vec<f64>,
    /// Record every n-th step.
    pub every: Option<i64>,
    /// Snapshot times [s].
    pub snapshots: Option<Vec<f64>>,
    /// Snapshot interval [s].
    pub snapshot_interval: Option<f64>,
}

/// Mesh settings of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshSettings {
    /// Number of sleepers (odd, >= 3).
    pub sleepers: usize,
    /// Rail elements per span.
    pub elements_per_span: usize,
    /// Absorbing end zones.
    pub absorbing: AbsorbingZone,
}

/// Time settings of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeSettings {
    /// Time step [s].
    pub step: f64,
    /// Simulated duration [s].
    pub duration: f64,
    /// Newmark beta [-].
    pub beta: f64,
    /// Newmark gamma [-].
    pub gamma: f64,
    /// Start from the static deflection under the loads at t = 0.
    pub start_from_static: bool,
}

impl TimeSettings {
    /// Number of steps: `duration / step`, rounded up (to the nearest when within 1e-9).
    pub fn step_count(&self) -> usize {
        let ratio = self.duration / self.step;
        (ratio - 1e-9 * ratio.max(1.0)).ceil().max(1.0) as usize
    }

    /// Newmark parameters.
    pub fn newmark(&self) -> NewmarkParameters {
        NewmarkParameters {
            time_step: self.step,
            beta: self.beta,
            gamma: self.gamma,
        }
    }
}

/// Everything a time-domain run needs besides the track.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// Mesh.
    pub mesh: MeshSettings,
    /// Time stepping.
    pub time: TimeSettings,
    /// Loads (at least one).
    pub loads: Vec<Load>,
    /// The rail each load acts on (`[[load]] rail`), parallel to `loads`; a missing entry is
    /// [`LoadRail::Both`] (the only choice on one rail).
    pub load_rails: Vec<LoadRail>,
    /// What to record.
    pub output: OutputSettings,
    /// Vehicles on the rail and other local nonlinearities (none: a linear run), see
    /// [`crate::scenario::vehicles`].
    pub interaction: InteractionSpec,
    /// The scenario file's text (provenance).
    pub scenario_text: String,
    /// Supports that vary along the track (`[[zone]]`, `[variation]`); empty: uniform.
    pub supports: SupportSpec,
    /// Hanging sleepers (`[[hanging_sleeper]]`): their ballast a unilateral contact.
    pub hanging_sleepers: Vec<HangingSleeper>,
    /// Uneven spacing (`[sleeper] spacing` as a list): the length of every span [m], left to
    /// right; `None`: the track's one spacing.
    pub spans: Option<Vec<f64>>,
    /// What is legal but unwise in this run, one sentence each that says what it costs (see
    /// [`RunSpec::validate`]); set by [`RunSpec::from_tables`], printed by the CLI on stderr and
    /// recorded in the result file. The library never prints them.
    pub warnings: Vec<String>,
}

fn need(key: String, value: Option<f64>, what: &str) -> Result<f64> {
    value.ok_or(Error::MissingParameter {
        key,
        allowed: what.to_string(),
    })
}

fn finite(key: &str, value: f64, unit: &str) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Error::invalid(
            key,
            value,
            &format!("must be a finite number {unit}"),
        ))
    }
}

impl LoadTable {
    fn to_load(&self, index: usize) -> Result<Load> {
        let key = |k: &str| format!("load[{index}].{k}");
        let unused: &[(&str, bool)] = match self.kind {
            LoadKindName::Impulse => &[
                ("amplitude", self.amplitude.is_some()),
                ("frequency", self.frequency.is_some()),
                ("ramp", self.ramp.is_some()),
                ("force", self.force.is_some()),
                ("speed", self.speed.is_some()),
                ("start", self.start.is_some()),
            ],
            LoadKindName::Harmonic => &[
                ("shape", self.shape.is_some()),
                ("peak", self.peak.is_some()),
                ("duration", self.duration.is_some()),
                ("force", self.force.is_some()),
                ("speed", self.speed.is_some()),
                ("start", self.start.is_some()),
            ],
            LoadKindName::Moving => &[
                ("shape", self.shape.is_some()),
                ("peak", self.peak.is_some()),
                ("duration", self.duration.is_some()),
                ("at", self.at.is_some()),
                ("amplitude", self.amplitude.is_some()),
                ("ramp", self.ramp.is_some()),
            ],
        };
        let kind_name = match self.kind {
            LoadKindName::Impulse => "impulse",
            LoadKindName::Harmonic => "harmonic",
            LoadKindName::Moving => "moving",
        };
        if let Some((k, _)) = unused.iter().find(|(_, given)| *given) {
            return Err(Error::invalid(
                &key(k),
                "(given)",
                &format!(
                    "not a key of kind = \"{kind_name}\"; impulse takes shape, peak, duration, at; \
                     harmonic takes amplitude, frequency, at, ramp; moving takes force, speed, \
                     start, frequency"
                ),
            ));
        }
        let kind = match self.kind {
            LoadKindName::Impulse => {
                let peak = need(
                    key("peak"),
                    self.peak,
                    "an impulse needs its peak force [N]",
                )?;
                let duration = need(
                    key("duration"),
                    self.duration,
                    "an impulse needs its duration [s]",
                )?;
                let at = need(key("at"), self.at, "an impulse needs its position `at` [m]")?;
                finite(&key("peak"), peak, "[N]")?;
                require_positive(&key("duration"), duration, "[s]")?;
                finite(&key("at"), at, "[m]")?;
                LoadKind::Impulse {
                    shape: match self.shape.unwrap_or(PulseShapeName::HalfSine) {
                        PulseShapeName::HalfSine => PulseShape::HalfSine,
                        PulseShapeName::Gaussian => PulseShape::Gaussian,
                    },
                    peak,
                    duration,
                    at,
                }
            }
            LoadKindName::Harmonic => {
                let amplitude = need(
                    key("amplitude"),
                    self.amplitude,
                    "a harmonic load needs its amplitude [N]",
                )?;
                let frequency = need(
                    key("frequency"),
                    self.frequency,
                    "a harmonic load needs its frequency [Hz]",
                )?;
                let at = need(
                    key("at"),
                    self.at,
                    "a harmonic load needs its position `at` [m]",
                )?;
                finite(&key("amplitude"), amplitude, "[N]")?;
                require_positive(&key("frequency"), frequency, "[Hz]")?;
                finite(&key("at"), at, "[m]")?;
                let ramp = self.ramp.unwrap_or(5.0 / frequency);
                crate::error::require_non_negative(&key("ramp"), ramp, "[s]")?;
                LoadKind::Harmonic {
                    amplitude,
                    frequency,
                    at,
                    ramp,
                }
            }
            LoadKindName::Moving => {
                let force = need(
                    key("force"),
                    self.force,
                    "a moving load needs its force [N]",
                )?;
                let speed = need(
                    key("speed"),
                    self.speed,
                    "a moving load needs its speed [m/s]",
                )?;
                let start = need(
                    key("start"),
                    self.start,
                    "a moving load needs its start position [m]",
                )?;
                finite(&key("force"), force, "[N]")?;
                finite(&key("speed"), speed, "[m/s]")?;
                finite(&key("start"), start, "[m]")?;
                if let Some(f) = self.frequency {
                    require_positive(&key("frequency"), f, "[Hz]")?;
                }
                LoadKind::Moving {
                    force,
                    speed,
                    start,
                    frequency: self.frequency,
                }
            }
        };
        Ok(Load { kind })
    }
}

/// The mesh of `settings` on `track`'s spacing, or with the span lengths `spans` [m].
fn mesh_of(settings: &MeshSettings, track: &Track, spans: Option<&[f64]>) -> Result<Mesh> {
    match spans {
        None => Mesh::new(
            settings.sleepers,
            settings.elements_per_span,
            track.sleeper_spacing(),
        ),
        Some(spans) => Mesh::with_spans(settings.sleepers, settings.elements_per_span, spans),
    }
}

impl RunSpec {
    /// Builds and checks a run from the parsed tables of a scenario whose track is `track`;
    /// `scenario_path` gives the default output file (and the folder of relative profile
    /// files), `text` the provenance. (One argument per table family of the file.)
    #[allow(clippy::too_many_arguments)]
    pub fn from_tables(
        mesh: Option<&MeshTable>,
        time: &TimeTable,
        loads: &[LoadTable],
        output: Option<&OutputTable>,
        vehicles: &VehicleTables,
        track: &Track,
        spans: Option<&[f64]>,
        scenario_path: &Path,
        text: &str,
    ) -> Result<RunSpec> {
        let mesh = mesh.ok_or(Error::MissingParameter {
            key: "mesh".into(),
            allowed: "a time-domain run needs a [mesh] table with sleepers and elements_per_span"
                .into(),
        })?;
        let count = |key: &str, value: i64, allowed: &str| -> Result<usize> {
            usize::try_from(value).map_err(|_| Error::invalid(key, value, allowed))
        };
        let defaults = AbsorbingZone::default();
        let mesh_settings = MeshSettings {
            sleepers: count(
                "mesh.sleepers",
                mesh.sleepers,
                "must be an odd number >= 3 (x = 0 is the middle sleeper)",
            )?,
            elements_per_span: count(
                "mesh.elements_per_span",
                mesh.elements_per_span,
                "must be >= 1 (rail elements between neighbouring sleepers)",
            )?,
            absorbing: AbsorbingZone {
                length: mesh.absorbing_length.unwrap_or(defaults.length),
                mass_damping: mesh.absorbing_mass_damping.unwrap_or(defaults.mass_damping),
                stiffness_damping: mesh
                    .absorbing_stiffness_damping
                    .unwrap_or(defaults.stiffness_damping),
            },
        };
        if loads.is_empty() && vehicles.is_empty() {
            return Err(Error::MissingParameter {
                key: "load".into(),
                allowed: "a time-domain run needs at least one [[load]] or [[vehicle]] table"
                    .into(),
            });
        }
        let load_rails: Vec<LoadRail> = loads
            .iter()
            .map(|l| l.rail.map(LoadRail::from).unwrap_or_default())
            .collect();
        let loads: Vec<Load> = loads
            .iter()
            .enumerate()
            .map(|(i, l)| l.to_load(i))
            .collect::<Result<_>>()?;
        let interaction = vehicles.to_spec(&mesh_of(&mesh_settings, track, spans)?)?;
        let start_from_static = time
            .start_from_static
            .unwrap_or_else(|| !interaction.is_empty() || loads.iter().any(Load::is_moving));
        let time_settings = TimeSettings {
            step: time.step,
            duration: time.duration,
            beta: time.beta.unwrap_or(0.25),
            gamma: time.gamma.unwrap_or(0.5),
            start_from_static,
        };
        require_positive("time.step", time_settings.step, "[s]")?;
        require_positive("time.duration", time_settings.duration, "[s]")?;
        let default_output = OutputTable {
            file: None,
            probes: Vec::new(),
            every: None,
            snapshots: None,
            snapshot_interval: None,
        };
        let out = output.unwrap_or(&default_output);
        let every = count(
            "output.every",
            out.every.unwrap_or(1),
            "must be an integer >= 1 (record every n-th step)",
        )?;
        let snapshot_times = match (&out.snapshots, out.snapshot_interval) {
            (Some(_), Some(interval)) => {
                return Err(Error::invalid(
                    "output.snapshot_interval",
                    interval,
                    "give either output.snapshots (a list of times) or output.snapshot_interval, not both",
                ))
            }
            (Some(times), None) => times.clone(),
            (None, Some(interval)) => {
                require_positive("output.snapshot_interval", interval, "[s]")?;
                if interval < time_settings.step {
                    return Err(Error::invalid(
                        "output.snapshot_interval",
                        interval,
                        &format!(
                            "shorter than the time step ({} s): snapshots closer than one step \
                             cannot be resolved",
                            time_settings.step
                        ),
                    ));
                }
                let n = (time_settings.duration / interval * (1.0 + 1e-12)).floor() as usize;
                (0..=n).map(|k| k as f64 * interval).collect()
            }
            (None, None) => Vec::new(),
        };
        let file = out
            .file
            .clone()
            .unwrap_or_else(|| default_output_file(scenario_path));
        let mut spec = RunSpec {
            mesh: mesh_settings,
            time: time_settings,
            loads,
            load_rails,
            output: OutputSettings {
                file,
                probes: out.probes.clone(),
                every,
                snapshot_times,
            },
            interaction,
            scenario_text: text.to_string(),
            supports: SupportSpec::default(),
            hanging_sleepers: Vec::new(),
            spans: spans.map(<[f64]>::to_vec),
            warnings: Vec::new(),
        };
        spec.warnings = spec.validate(track)?;
        Ok(spec)
    }

    /// The mesh of this run on `track`: the track's spacing, or the run's `spans`.
    pub fn mesh(&self, track: &Track) -> Result<Mesh> {
        mesh_of(&self.mesh, track, self.spans.as_deref())
    }

    /// Number of time steps.
    pub fn step_count(&self) -> usize {
        self.time.step_count()
    }

    /// The support line of this run on `mesh` (uniform without zones and variation); errors
    /// name the `[[zone]]` or `[variation]` key.
    pub fn support_line(&self, track: &Track, mesh: &Mesh) -> Result<SupportLine> {
        if self.supports == SupportSpec::default() {
            return Ok(SupportLine::uniform(track, mesh.sleepers));
        }
        SupportLine::build(track, &mesh.sleeper_positions(), &self.supports)
    }

    /// The mesh index (0 = leftmost) of each hanging sleeper; an error names the key of an
    /// index off the mesh.
    pub fn hanging_sleeper_indices(&self, mesh: &Mesh) -> Result<Vec<usize>> {
        let middle = ((mesh.sleepers - 1) / 2) as i64;
        self.hanging_sleepers
            .iter()
            .enumerate()
            .map(|(i, h)| {
                if h.sleeper.abs() > middle {
                    Err(Error::invalid(
                        &format!("hanging_sleeper[{i}].sleeper"),
                        h.sleeper,
                        &format!(
                            "a sleeper index from -{middle} to {middle} (0 is the middle \
                             sleeper at x = 0, {} sleepers)",
                            mesh.sleepers
                        ),
                    ))
                } else {
                    Ok((h.sleeper + middle) as usize)
                }
            })
            .collect()
    }

    /// Step index of each snapshot: the first step at or after its time.
    pub fn snapshot_steps(&self) -> Vec<usize> {
        self.output
            .snapshot_times
            .iter()
            .map(|&t| {
                let r = t / self.time.step;
                (r - 1e-9 * r.max(1.0)).ceil().max(0.0) as usize
            })
            .collect()
    }

    /// Checks the whole run against `track`; every error names the scenario key. Refuses what
    /// the run cannot represent (fewer than [`MIN_STEPS_PER_LOAD_SCALE`] steps per load time
    /// scale, snapshots on the same step, loads or probes off the track, ...) and returns a
    /// warning for each thing that is legal but unwise, saying what it costs: fewer than
    /// [`ADVISED_STEPS_PER_LOAD_SCALE`] steps per load time scale, a moving load that crosses
    /// more than one rail element per step, a record (`output.every`) too coarse for the
    /// loads' highest frequency.
    pub fn validate(&self, track: &Track) -> Result<Vec<String>> {
        let mut warnings = Vec::new();
        for (key, value) in [
            ("rail.loss_factor", track.rail.loss_factor),
            ("pad.loss_factor", track.pad.hysteretic_loss_factor()),
            ("ballast.loss_factor", track.ballast.loss_factor),
        ] {
            if value != 0.0 {
                return Err(Error::invalid(
                    key,
                    value,
                    "a hysteretic loss factor is a frequency-domain model (a complex stiffness) and \
                     has no time-domain counterpart: a run with a [time] table needs 0; model \
                     damping with the viscous keys (rail.damping_per_length, pad.damping, \
                     ballast.damping)",
                ));
            }
        }
        if track.rails == Rails::One {
            if let Some(i) = self.load_rails.iter().position(|r| *r != LoadRail::Both) {
                return Err(Error::invalid(
                    &format!("load[{i}].rail"),
                    format!("\"{}\"", self.load_rails[i].as_str()),
                    "a one-rail track (track.rails = 1, the default) has no left or right rail: \
                     remove the key, or set track.rails = 2",
                ));
            }
        }
        let time = &self.time;
        require_positive("time.step", time.step, "[s]")?;
        require_positive("time.duration", time.duration, "[s]")?;
        if time.duration < time.step {
            return Err(Error::invalid(
                "time.duration",
                time.duration,
                &format!("must be at least one time step ({} s)", time.step),
            ));
        }
        time.newmark().validate()?;
        let mesh = self.mesh(track)?;
        self.mesh.absorbing.validate(mesh.start(), mesh.end())?;
        self.support_line(track, &mesh)?;
        self.hanging_sleeper_indices(&mesh)?;
        let (inner_start, inner_end) = self.mesh.absorbing.interior(mesh.start(), mesh.end());
        let track_range = format!(
            "the meshed track spans [{}, {}] m, its interior outside the absorbing zones \
             [{inner_start}, {inner_end}] m",
            mesh.start(),
            mesh.end()
        );
        let inside = |x: f64| x >= inner_start - 1e-9 && x <= inner_end + 1e-9;
        let duration = time.step_count() as f64 * time.step;
        for (i, load) in self.loads.iter().enumerate() {
            for scale in load.time_scales(mesh.shortest_span()) {
                if let Some(warning) = check_load_scale(i, &scale, &time.newmark())? {
                    warnings.push(warning);
                }
            }
            match load.kind {
                LoadKind::Impulse { at, .. } | LoadKind::Harmonic { at, .. } => {
                    if !inside(at) {
                        return Err(Error::invalid(
                            &format!("load[{i}].at"),
                            at,
                            &format!("the load must stand on the track: {track_range}"),
                        ));
                    }
                }
                LoadKind::Moving { speed, start, .. } => {
                    if !inside(start) {
                        return Err(Error::invalid(
                            &format!("load[{i}].start"),
                            start,
                            &format!("the load must start on the track: {track_range}"),
                        ));
                    }
                    let h = mesh.shortest_element();
                    let per_step = speed.abs() * time.step / h;
                    if per_step > 1.0 {
                        warnings.push(format!(
                            "time.step = {} s: load[{i}] moving at {speed} m/s crosses \
                             {per_step:.2} rail elements ({h} m) per step, so its path is \
                             sampled every {:.4} m, coarser than the mesh, and its consistent \
                             nodal loads jump past elements: this forces the rail at the \
                             element-passing frequency speed / element length = {} and its \
                             harmonics, above the step's sampling frequency 1 / step = {}, \
                             from where the sampled forcing folds back into the computed band; \
                             a step of at most {} s avoids it",
                            time.step,
                            speed.abs() * time.step,
                            hz(speed.abs() / h),
                            hz(1.0 / time.step),
                            seconds(h / speed.abs())
                        ));
                    }
                    let end = start + speed * duration;
                    if !inside(end) {
                        let edge = if speed > 0.0 { inner_end } else { inner_start };
                        let t_leave = (edge - start) / speed;
                        return Err(Error::invalid(
                            &format!("load[{i}].speed"),
                            speed,
                            &format!(
                                "the load leaves the track at t = {t_leave:.6} s (x = {edge} m), \
                                 before the end of the run at {duration} s: {track_range}; \
                                 shorten time.duration or lengthen the mesh"
                            ),
                        ));
                    }
                }
            }
        }
        warnings.extend(vehicles::validate(
            &self.interaction,
            if track.rails == Rails::One { 1 } else { 2 },
            &mesh,
            (inner_start, inner_end),
            duration,
            &time.newmark(),
            mesh.shortest_span(),
        )?);
        for s in &self.interaction.supports {
            if s.sleeper >= mesh.sleepers {
                return Err(Error::invalid(
                    &s.label,
                    s.sleeper,
                    &format!("no such sleeper: the mesh has {}", mesh.sleepers),
                ));
            }
        }
        for &x in &self.output.probes {
            if !mesh.contains(x) {
                return Err(Error::invalid(
                    "output.probes",
                    x,
                    &format!(
                        "every probe must lie on the meshed track [{}, {}] m",
                        mesh.start(),
                        mesh.end()
                    ),
                ));
            }
        }
        if self.output.every == 0 {
            return Err(Error::invalid(
                "output.every",
                0,
                "must be an integer >= 1 (record every n-th step)",
            ));
        }
        if let Some(warning) = self.record_warning(track) {
            warnings.push(warning);
        }
        let times = &self.output.snapshot_times;
        for (k, &t) in times.iter().enumerate() {
            if !(t.is_finite() && t >= 0.0 && t <= duration * (1.0 + 1e-12)) {
                return Err(Error::invalid(
                    "output.snapshots",
                    t,
                    &format!("every snapshot time must lie in [0, {duration}] s (the run)"),
                ));
            }
            if k > 0 && t <= times[k - 1] {
                return Err(Error::invalid(
                    "output.snapshots",
                    t,
                    "snapshot times must be strictly ascending",
                ));
            }
        }
        let steps = self.snapshot_steps();
        for k in 1..steps.len() {
            if steps[k] == steps[k - 1] {
                return Err(Error::invalid(
                    "output.snapshots",
                    times[k],
                    &format!(
                        "the time step ({} s) is too coarse to resolve the requested output: \
                         snapshots at {} s and {} s fall on the same step",
                        time.step,
                        times[k - 1],
                        times[k]
                    ),
                ));
            }
        }
        Ok(warnings)
    }

    /// A warning when the record (every `output.every`-th step) is too coarse for the loads:
    /// its Nyquist frequency `1 / (2 every dt)` below a load's highest frequency.
    fn record_warning(&self, track: &Track) -> Option<String> {
        if self.output.every <= 1 {
            return None;
        }
        let interval = self.output.every as f64 * self.time.step;
        let nyquist = 0.5 / interval;
        // The sleeper-passing check on the shortest span (the track's spacing when even).
        let spacing = self
            .mesh(track)
            .map_or(track.sleeper_spacing(), |m| m.shortest_span());
        let (i, scale) = self
            .loads
            .iter()
            .enumerate()
            .flat_map(|(i, load)| load.time_scales(spacing).into_iter().map(move |s| (i, s)))
            .max_by(|a, b| a.1.highest_frequency.total_cmp(&b.1.highest_frequency))?;
        (scale.highest_frequency > nyquist).then(|| {
            format!(
                "output.every = {} records every {} s: the record's Nyquist \
                 frequency 1 / (2 every step) = {} lies below the highest frequency of load[{i}], \
                 {} ({}): the recorded histories alias what the run computes above {} (an FFT \
                 of them, e.g. fft-receptance, stops there); every = {} or less avoids it",
                self.output.every,
                seconds(interval),
                hz(nyquist),
                hz(scale.highest_frequency),
                scale.highest_frequency_is,
                hz(nyquist),
                ((0.5 / (scale.highest_frequency * self.time.step)).floor() as usize).max(1)
            )
        })
    }
}

/// The step check of one load time scale: an error below [`MIN_STEPS_PER_LOAD_SCALE`] steps
/// per scale, a warning below [`ADVISED_STEPS_PER_LOAD_SCALE`] with the period error at the
/// scale's highest frequency and the band where it stays below [`ACCURATE_PERIOD_ERROR`].
fn check_load_scale(
    index: usize,
    scale: &LoadTimeScale,
    newmark: &NewmarkParameters,
) -> Result<Option<String>> {
    let dt = newmark.time_step;
    // Steps per scale, with a round-off allowance so that exactly 20 (or 4) counts as 20.
    let per = scale.duration / dt * (1.0 + 1e-9);
    let frequency = scale.highest_frequency;
    let error = newmark.period_error(frequency);
    let scheme = scheme_name(newmark);
    let what = scale.what;
    let duration = scale.duration;
    let nyquist = 0.5 / dt;
    if per < MIN_STEPS_PER_LOAD_SCALE {
        // Beyond the Nyquist frequency the load is aliased and a period error means nothing.
        let consequence = if frequency >= nyquist {
            format!(
                "lies beyond the step's Nyquist frequency 1 / (2 step) = {}",
                hz(nyquist)
            )
        } else {
            format!(
                "lies close to the step's Nyquist frequency 1 / (2 step) = {}, and {scheme} would \
                 lengthen its period by {}",
                hz(nyquist),
                percent(error)
            )
        };
        return Err(Error::invalid(
            "time.step",
            dt,
            &format!(
                "too coarse for load[{index}]: only {per:.1} steps per {what} ({} s), fewer than \
                 the {MIN_STEPS_PER_LOAD_SCALE} needed to represent it: its highest frequency, {} \
                 ({}), {consequence}; take a step of at most {} s (from \
                 {MIN_STEPS_PER_LOAD_SCALE} to {ADVISED_STEPS_PER_LOAD_SCALE} steps the run goes, \
                 with a warning)",
                seconds(duration),
                hz(frequency),
                scale.highest_frequency_is,
                seconds(duration / MIN_STEPS_PER_LOAD_SCALE)
            ),
        ));
    }
    if per >= ADVISED_STEPS_PER_LOAD_SCALE {
        return Ok(None);
    }
    Ok(Some(format!(
        "time.step = {dt} s gives load[{index}] only {per:.1} steps per {what} ({} s; \
         {ADVISED_STEPS_PER_LOAD_SCALE} advised): {scheme} lengthens the period by {} at {}, the \
         load's highest frequency ({}); the period error stays below {} only up to {}",
        seconds(duration),
        percent(error),
        hz(frequency),
        scale.highest_frequency_is,
        percent(ACCURATE_PERIOD_ERROR),
        hz(newmark.accurate_band(ACCURATE_PERIOD_ERROR))
    )))
}

/// "the trapezoidal rule" for average acceleration, else the Newmark parameters.
fn scheme_name(newmark: &NewmarkParameters) -> String {
    if newmark.beta == 0.25 && newmark.gamma == 0.5 {
        "the trapezoidal rule (Newmark average acceleration)".to_string()
    } else {
        format!(
            "Newmark (beta = {}, gamma = {})",
            newmark.beta, newmark.gamma
        )
    }
}

/// A time for messages, to four significant digits: `0.0002`, `6.667e-5`.
fn seconds(time: f64) -> String {
    format!("{time:.3e}")
        .parse::<f64>()
        .map_or_else(|_| time.to_string(), |t| t.to_string())
}

/// A frequency for messages: `7500 Hz`, `138.9 Hz`, `1.667 Hz`.
fn hz(frequency: f64) -> String {
    if frequency >= 1000.0 {
        format!("{frequency:.0} Hz")
    } else if frequency >= 10.0 {
        format!("{frequency:.1} Hz")
    } else {
        format!("{frequency:.3} Hz")
    }
}

/// A relative error for messages: `7.0 %` (unbounded where the scheme no longer oscillates).
fn percent(error: f64) -> String {
    if error.is_finite() {
        format!("{:.1} %", 100.0 * error)
    } else {
        "an unbounded amount (it no longer oscillates there)".to_string()
    }
}

/// Default result file of a scenario: its path with the extension `.h5`.
pub fn default_output_file(scenario_path: &Path) -> PathBuf {
    scenario_path.with_extension("h5")
}
