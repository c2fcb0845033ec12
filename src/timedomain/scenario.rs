//! A time-domain run ([`RunSpec`]: mesh, time stepping, loads, output, supports, vehicles)
//! and its checks against the track. The scenario tables it is read from (`[mesh]`, `[time]`,
//! `[[load]]`, `[output]`) are declared and read in [`crate::scenario::run`]; `trackdyn keys`
//! lists every key with its unit, default and meaning. `time.step` is refused below
//! [`MIN_STEPS_PER_LOAD_SCALE`] steps per load time scale and warned below
//! [`ADVISED_STEPS_PER_LOAD_SCALE`]; `sleeper.spacing` given as a list is [`RunSpec::spans`].

use std::path::{Path, PathBuf};

use crate::error::{require_positive, Error, Result};
use crate::fe::absorb::AbsorbingZone;
use crate::fe::loads::{Load, LoadKind, LoadRail, LoadTimeScale};
use crate::mesh::Mesh;
use crate::newmark::NewmarkParameters;
use crate::support_line::{HangingSleeper, SupportLine, SupportSpec};
use crate::timedomain::interaction_spec::{self, InteractionSpec};
use crate::timedomain::OutputSettings;
use crate::track::Rails;
use crate::track::Track;
use crate::warning::Warning;

pub use crate::timedomain::time_step::{ADVISED_STEPS_PER_LOAD_SCALE, MIN_STEPS_PER_LOAD_SCALE};

/// Period error [-] that bounds the accurate band quoted in the warnings: 1 %.
pub const ACCURATE_PERIOD_ERROR: f64 = 0.01;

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
    /// Loads, each with the rail it acts on (none with vehicles).
    pub loads: Vec<Load>,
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
    pub warnings: Vec<Warning>,
    /// The warnings about the scenario's values themselves (implausible values, given by the
    /// scenario layer, [`crate::scenario::plausible`]): the first of [`RunSpec::warnings`] and
    /// of the run's warnings.
    pub scenario_warnings: Vec<Warning>,
}

/// The mesh of `settings` on `track`'s spacing, or with the span lengths `spans` [m].
pub(crate) fn mesh_of(
    settings: &MeshSettings,
    track: &Track,
    spans: Option<&[f64]>,
) -> Result<Mesh> {
    let mesh = match spans {
        None => Mesh::new(
            settings.sleepers,
            settings.elements_per_span,
            track.sleeper_spacing(),
        ),
        Some(spans) => Mesh::with_spans(settings.sleepers, settings.elements_per_span, spans),
    }?;
    crate::fe::assemble::seated_mesh(mesh, track.pad.width)
}

impl RunSpec {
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
    pub fn validate(&self, track: &Track) -> Result<Vec<Warning>> {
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
            if let Some(i) = self.loads.iter().position(|l| l.rail != LoadRail::Both) {
                return Err(Error::invalid(
                    &format!("load[{i}].rail"),
                    format!("\"{}\"", self.loads[i].rail.as_str()),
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
        time.newmark()
            .validate()
            .map_err(|e| e.renamed(&[("time_step", "step")]).within("time"))?;
        let mesh = self.mesh(track)?;
        self.mesh.absorbing.validate(mesh.start(), mesh.end())?;
        // Zones and variations checked on the mesh (a uniform line has nothing to check and
        // is not built: a check allocates nothing per sleeper before the memory estimate).
        if self.supports != SupportSpec::default() {
            self.support_line(track, &mesh)?;
        }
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
                        warnings.push(Warning::CoarseLoadPath(format!(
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
                        )));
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
        warnings.extend(interaction_spec::validate(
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
    fn record_warning(&self, track: &Track) -> Option<Warning> {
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
            Warning::CoarseRecord(format!(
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
            ))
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
) -> Result<Option<Warning>> {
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
    Ok(Some(Warning::CoarseTimeStep(format!(
        "time.step = {dt} s gives load[{index}] only {per:.1} steps per {what} ({} s; \
         {ADVISED_STEPS_PER_LOAD_SCALE} advised): {scheme} lengthens the period by {} at {}, the \
         load's highest frequency ({}); the period error stays below {} only up to {}",
        seconds(duration),
        percent(error),
        hz(frequency),
        scale.highest_frequency_is,
        percent(ACCURATE_PERIOD_ERROR),
        hz(newmark.accurate_band(ACCURATE_PERIOD_ERROR))
    ))))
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
