//! The tables of a time-domain run (`[mesh]`, `[time]`, `[[load]]`, `[output]`, declared in
//! [`super::schema::run`]) read into a [`RunSpec`], with the supports
//! ([`super::supports`]) and the vehicles.

use std::path::{Path, PathBuf};

use super::schema::Reader;
use super::supports;
use super::vehicles;
use crate::error::{Error, Result};
use crate::fe::absorb::AbsorbingZone;
use crate::fe::loads::{Load, LoadKind, LoadRail, PulseShape};
use crate::support_line::SupportSpec;
use crate::timedomain::scenario::{
    default_output_file, mesh_of, MeshSettings, RunSpec, TimeSettings,
};
use crate::timedomain::OutputSettings;
use crate::track::Track;

/// Reads one `[[load]]` table.
fn read_load(l: &mut Reader<'_>) -> Result<Load> {
    let kind = l.required_choice("kind")?;
    l.set_kind(kind);
    l.finish()?;
    let rail = match l.choice("rail")? {
        Some("left") => LoadRail::Left,
        Some("right") => LoadRail::Right,
        _ => LoadRail::Both,
    };
    let need =
        |key: &str, what: &str| -> Result<f64> { l.f64(key)?.ok_or_else(|| l.missing(key, what)) };
    let kind = match kind {
        "impulse" => {
            let peak = need("peak", "an impulse needs its peak force [N]")?;
            let duration = need("duration", "an impulse needs its duration [s]")?;
            let at = need("at", "an impulse needs its position `at` [m]")?;
            LoadKind::Impulse {
                shape: match l.choice("shape")? {
                    Some("gaussian") => PulseShape::Gaussian,
                    _ => PulseShape::HalfSine,
                },
                peak,
                duration,
                at,
            }
        }
        "harmonic" => {
            let amplitude = need("amplitude", "a harmonic load needs its amplitude [N]")?;
            let frequency = need("frequency", "a harmonic load needs its frequency [Hz]")?;
            let at = need("at", "a harmonic load needs its position `at` [m]")?;
            let ramp = l.f64("ramp")?.unwrap_or(5.0 / frequency);
            crate::error::require_non_negative(&l.key_path("ramp"), ramp, "[s]")?;
            LoadKind::Harmonic {
                amplitude,
                frequency,
                at,
                ramp,
            }
        }
        _ => LoadKind::Moving {
            force: need("force", "a moving load needs its force [N]")?,
            speed: need("speed", "a moving load needs its speed [m/s]")?,
            start: need("start", "a moving load needs its start position [m]")?,
            frequency: l.f64("frequency")?,
        },
    };
    Ok(Load { kind, rail })
}

/// The time-domain run of the scenario's top level `root` on `track`: `None` without `[time]`
/// (a frequency-domain scenario); an error when run tables are given without `[time]` or do
/// not check out against `track`. `spans` is `[sleeper] spacing` given as a list,
/// `scenario_path` gives the default output file (and the folder of relative profile files),
/// `text` the provenance.
pub fn read_run(
    root: &Reader<'_>,
    track: &Track,
    spans: Option<&[f64]>,
    scenario_path: &Path,
    text: &str,
) -> Result<Option<RunSpec>> {
    let Some(time) = root.table("time")? else {
        if let Some(spans) = spans {
            return Err(Error::invalid(
                "sleeper.spacing",
                format!("(a list of {})", spans.len()),
                "a list of spacings (uneven spacing) describes the finite track of a \
                 time-domain run and needs [mesh], [time] and [[load]]; the Floquet \
                 commands take one periodic spacing [m]",
            ));
        }
        if root.has("zone") || root.has("variation") || root.has("hanging_sleeper") {
            return Err(Error::MissingParameter {
                key: "time".into(),
                allowed: "[[zone]], [variation] and [[hanging_sleeper]] describe the \
                          finite track of a time-domain run (the Floquet solvers take \
                          one periodic support) and need [mesh], [time] and [[load]]"
                    .into(),
            });
        }
        if root.has("mesh") || root.has("load") || root.has("output") || vehicles::given(root) {
            return Err(Error::MissingParameter {
                key: "time".into(),
                allowed: "[mesh], [[load]], [output] and the vehicle tables describe a \
                          time-domain run and need a [time] table with step [s] and \
                          duration [s]"
                    .into(),
            });
        }
        return Ok(None);
    };
    time.finish()?;
    let mesh = root.table("mesh")?.ok_or(Error::MissingParameter {
        key: "mesh".into(),
        allowed: "a time-domain run needs a [mesh] table with sleepers and elements_per_span"
            .into(),
    })?;
    mesh.finish()?;
    let output = root.table("output")?;
    if let Some(out) = &output {
        out.finish()?;
    }
    let count = |r: &Reader<'_>, key: &str, value: i64| -> Result<usize> {
        usize::try_from(value).map_err(|_| {
            let allowed = r.decl(key).map(|d| d.allowed_text()).unwrap_or_default();
            r.invalid(key, value, &allowed)
        })
    };
    let defaults = AbsorbingZone::default();
    let mesh_settings = MeshSettings {
        sleepers: count(&mesh, "sleepers", mesh.required_i64("sleepers")?)?,
        elements_per_span: count(
            &mesh,
            "elements_per_span",
            mesh.required_i64("elements_per_span")?,
        )?,
        absorbing: AbsorbingZone {
            length: mesh.f64("absorbing_length")?.unwrap_or(defaults.length),
            mass_damping: mesh
                .f64("absorbing_mass_damping")?
                .unwrap_or(defaults.mass_damping),
            stiffness_damping: mesh
                .f64("absorbing_stiffness_damping")?
                .unwrap_or(defaults.stiffness_damping),
        },
    };
    let mut load_tables = root.tables("load")?;
    let vehicles = vehicles::read_vehicle_tables(root)?;
    if load_tables.is_empty() && vehicles.is_empty() {
        return Err(Error::MissingParameter {
            key: "load".into(),
            allowed: "nothing to load: a time-domain run (and `trackdyn static`) needs at least \
                      one [[load]] or [[vehicle]] table"
                .into(),
        });
    }
    let loads: Vec<Load> = load_tables
        .iter_mut()
        .map(read_load)
        .collect::<Result<_>>()?;
    let interaction = vehicles.to_spec(&mesh_of(&mesh_settings, track, spans)?)?;
    let start_from_static = time
        .bool("start_from_static")?
        .unwrap_or_else(|| !interaction.is_empty() || loads.iter().any(Load::is_moving));
    let time_settings = TimeSettings {
        step: time.required_f64("step")?,
        duration: time.required_f64("duration")?,
        beta: time.f64("beta")?.unwrap_or(0.25),
        gamma: time.f64("gamma")?.unwrap_or(0.5),
        start_from_static,
    };
    crate::error::require_positive("time.step", time_settings.step, "[s]")?;
    crate::error::require_positive("time.duration", time_settings.duration, "[s]")?;
    let out = |f: &dyn Fn(&Reader<'_>) -> Result<Option<Vec<f64>>>| -> Result<Option<Vec<f64>>> {
        match &output {
            Some(o) => f(o),
            None => Ok(None),
        }
    };
    let every = match &output {
        Some(o) => count(o, "every", o.i64("every")?.unwrap_or(1))?,
        None => 1,
    };
    let snapshots = out(&|o| o.f64_list("snapshots"))?;
    let interval = match &output {
        Some(o) => o.f64("snapshot_interval")?,
        None => None,
    };
    let snapshot_times = match (snapshots, interval) {
        (Some(_), Some(interval)) => return Err(Error::invalid(
            "output.snapshot_interval",
            interval,
            "give either output.snapshots (a list of times) or output.snapshot_interval, not both",
        )),
        (Some(times), None) => times,
        (None, Some(interval)) => {
            crate::error::require_positive("output.snapshot_interval", interval, "[s]")?;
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
    let file = match &output {
        Some(o) => o.text("file")?.map(PathBuf::from),
        None => None,
    }
    .unwrap_or_else(|| default_output_file(scenario_path));
    let mut spec = RunSpec {
        mesh: mesh_settings,
        time: time_settings,
        loads,
        output: OutputSettings {
            file,
            probes: out(&|o| o.f64_list("probes"))?.unwrap_or_default(),
            every,
            snapshot_times,
        },
        interaction,
        scenario_text: text.to_string(),
        supports: SupportSpec::default(),
        hanging_sleepers: Vec::new(),
        spans: spans.map(<[f64]>::to_vec),
        warnings: Vec::new(),
        scenario_warnings: super::plausible::check(root.document()),
    };
    spec.validate(track)?;
    spec.supports = supports::support_spec(root)?;
    spec.hanging_sleepers = supports::hanging_sleepers(root)?;
    spec.warnings = spec.scenario_warnings.clone();
    spec.warnings.extend(spec.validate(track)?);
    Ok(Some(spec))
}
