//! The memory a time-domain run or a static state will take, estimated from the run's
//! settings alone (no mesh, no model built), so that a track too large for the machine is
//! refused up front with the estimate instead of failing in an allocation.
//!
//! The estimate is bytes per DOF times DOFs plus a fixed base. The bytes per DOF are the
//! measured peak resident memory of the real storage (the chain matrices of mass, damping and
//! stiffness, the factorisation, the integrator's vectors, the contacts' flexibility and the
//! recorder's buffers) against track length, the slope between 2,001 and 20,001 sleepers with
//! 10 elements per span (42,003 and 420,003 DOFs on one rail, twice that on two rails), 200
//! steps, two snapshots, HDF5 output, measured with GNU time's maximum resident set size
//! (2026-12-25; `scripts/memory-per-dof.sh` measures the first case):
//!
//! | work | measured | estimate |
//! | --- | --- | --- |
//! | one-rail run, no contacts (block solver, chain form only) | 222 B/DOF | [`RUN_BYTES_PER_DOF`] |
//! | one-rail run with vehicles or hanging sleepers (the sparse form and the contacts' selected inverse) | 1,329 B/DOF | [`CONTACT_BYTES_PER_DOF`] |
//! | two-rail run (family solver; 1,202 with a wheel) | 1,470 B/DOF | [`TWO_RAILS_BYTES_PER_DOF`] |
//! | one-rail static state, no contacts (sparse Cholesky of K) | 450 B/DOF | [`STATIC_BYTES_PER_DOF`] |
//! | one-rail static state with a wheel | 1,253 B/DOF | [`CONTACT_BYTES_PER_DOF`] |
//! | two-rail static state | 1,517 B/DOF | [`TWO_RAILS_BYTES_PER_DOF`] |
//!
//! The estimates lie 13-18 % above the measurements (rounded up to a multiple of 256); the
//! base, [`BASE_BYTES`], is the measured 18 MB of the program and the HDF5 library. The
//! memory does not grow with the number of steps (rows stream to the file).

use crate::error::{Error, Result};
use crate::timedomain::scenario::RunSpec;
use crate::track::{Rails, Track};

/// Bytes per DOF of a one-rail run without contacts (measured 222, module docs).
pub const RUN_BYTES_PER_DOF: f64 = 256.0;
/// Bytes per DOF of a one-rail run or static state with vehicles or hanging sleepers
/// (measured 1,329 and 1,253, module docs).
pub const CONTACT_BYTES_PER_DOF: f64 = 1536.0;
/// Bytes per DOF of a two-rail run or static state (measured 1,470 and 1,517, module docs).
pub const TWO_RAILS_BYTES_PER_DOF: f64 = 1792.0;
/// Bytes per DOF of a one-rail static state without contacts (measured 450, module docs).
pub const STATIC_BYTES_PER_DOF: f64 = 512.0;
/// The fixed part [bytes]: the program and its libraries (measured 18 MB, module docs).
pub const BASE_BYTES: f64 = 20.0e6;

/// What will be computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Work {
    /// A time-domain run (`trackdyn run`, a sweep's run).
    Run,
    /// A static state (`trackdyn static`).
    Static,
}

/// The memory estimate of a run or static state.
#[derive(Debug, Clone, PartialEq)]
pub struct MemoryEstimate {
    /// Degrees of freedom of the model (on two rails with every sleeper rolling: an upper
    /// bound).
    pub dofs: f64,
    /// Bytes per DOF of this kind of work (module docs).
    pub bytes_per_dof: f64,
    /// DOFs per sleeper [-] (rail nodes of one span and the sleeper's own DOFs).
    pub dofs_per_sleeper: f64,
    /// The estimate [bytes]: `BASE_BYTES + bytes_per_dof * dofs`.
    pub bytes: f64,
    /// What the bytes per DOF are of, for messages (e.g. "a one-rail run").
    pub what: &'static str,
}

/// The memory `work` on `spec`'s track will take, from the mesh settings alone (no mesh or
/// model is built): DOFs as the model numbers them (two per rail node, one per sleeper on one
/// rail; four per node pair, bounce and roll per sleeper on two rails), times the measured
/// bytes per DOF of that work (module docs), plus the base.
pub fn estimate(track: &Track, spec: &RunSpec, work: Work) -> MemoryEstimate {
    let sleepers = spec.mesh.sleepers as f64;
    let per_span = spec.mesh.elements_per_span as f64;
    let nodes = (sleepers - 1.0).max(0.0) * per_span + 1.0;
    let contacts = !spec.interaction.is_empty() || !spec.hanging_sleepers.is_empty();
    let (dofs, dofs_per_sleeper, bytes_per_dof, what) = match (track.rails, work, contacts) {
        (Rails::Two, _, _) => (
            4.0 * nodes + 2.0 * sleepers,
            4.0 * per_span + 2.0,
            TWO_RAILS_BYTES_PER_DOF,
            "a two-rail model",
        ),
        (Rails::One, _, true) => (
            2.0 * nodes + sleepers,
            2.0 * per_span + 1.0,
            CONTACT_BYTES_PER_DOF,
            "a one-rail model with vehicles or hanging sleepers",
        ),
        (Rails::One, Work::Run, false) => (
            2.0 * nodes + sleepers,
            2.0 * per_span + 1.0,
            RUN_BYTES_PER_DOF,
            "a one-rail run",
        ),
        (Rails::One, Work::Static, false) => (
            2.0 * nodes + sleepers,
            2.0 * per_span + 1.0,
            STATIC_BYTES_PER_DOF,
            "a one-rail static state",
        ),
    };
    MemoryEstimate {
        dofs,
        bytes_per_dof,
        dofs_per_sleeper,
        bytes: BASE_BYTES + bytes_per_dof * dofs,
        what,
    }
}

/// The available memory [bytes] of a `/proc/meminfo` text (its `MemAvailable` line, in kB);
/// `None` when it has none.
pub fn mem_available(meminfo: &str) -> Option<f64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// Refuses `estimate` when it exceeds `available` [bytes]: an error naming `mesh.sleepers`
/// (value `sleepers`), the estimate (bytes per DOF times DOFs), the available memory and how
/// many sleepers would fit.
pub fn check(estimate: &MemoryEstimate, sleepers: usize, available: f64) -> Result<()> {
    if estimate.bytes <= available {
        return Ok(());
    }
    let fit = ((available - BASE_BYTES) / (estimate.bytes_per_dof * estimate.dofs_per_sleeper))
        .floor()
        .max(0.0);
    // An odd count (x = 0 is the middle sleeper).
    let fit = if fit >= 3.0 { (fit as u64 - 1) | 1 } else { 0 };
    Err(Error::invalid(
        "mesh.sleepers",
        sleepers,
        &format!(
            "the track is too large for this machine's memory: {} needs about {} ({} bytes per \
             DOF x {:.4e} DOFs + {} base), more than the {} available (MemAvailable of \
             /proc/meminfo); at most about {fit} sleepers fit, or take fewer \
             mesh.elements_per_span",
            estimate.what,
            bytes_text(estimate.bytes),
            estimate.bytes_per_dof,
            estimate.dofs,
            bytes_text(BASE_BYTES),
            bytes_text(available),
        ),
    ))
}

/// `bytes` in MB, GB or TB, three significant digits.
fn bytes_text(bytes: f64) -> String {
    let (value, unit) = if bytes >= 1e12 {
        (bytes / 1e12, "TB")
    } else if bytes >= 1e9 {
        (bytes / 1e9, "GB")
    } else {
        (bytes / 1e6, "MB")
    };
    let digits = if value >= 100.0 {
        0
    } else if value >= 10.0 {
        1
    } else {
        2
    };
    format!("{value:.digits$} {unit}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;
    use std::path::Path;

    const TRACK: &str = r#"
[rail]
beam = "euler-bernoulli"
youngs_modulus = 2.1e11
second_moment = 3.055e-5
mass_per_length = 60.34
[pad]
stiffness = 1.2e8
damping = 1.65e4
[sleeper]
spacing = 0.6
mass = 250.0
length = 2.6
[ballast]
stiffness = 2.8e8
damping = 1.16e5
"#;

    fn scenario(sleepers: usize, extra: &str) -> Scenario {
        let text = format!(
            "{extra}\n{TRACK}\n[mesh]\nsleepers = {sleepers}\nelements_per_span = 10\n\
             [time]\nstep = 2.0e-5\nduration = 0.01\n[[load]]\nkind = \"moving\"\n\
             force = 1.0e5\nspeed = 20.0\nstart = 0.0\n"
        );
        Scenario::from_str(&text, Path::new("memory.toml")).unwrap()
    }

    /// The estimate counts the DOFs the model numbers (one and two rails: the mesh's and the
    /// assembled model's own counts), without building either.
    #[test]
    fn the_estimate_counts_the_models_dofs() {
        for (extra, rails) in [("", 1), ("[track]\nrails = 2", 2)] {
            let s = scenario(101, extra);
            let spec = s.run.as_ref().unwrap();
            let e = estimate(&s.track, spec, Work::Run);
            let mesh = spec.mesh(&s.track).unwrap();
            let line = spec.support_line(&s.track, &mesh).unwrap();
            let model = crate::fe::assemble::TrackModel::with_support_line(
                &s.track,
                mesh.clone(),
                spec.mesh.absorbing,
                &line,
            )
            .unwrap();
            assert_eq!(e.dofs, model.dof_count() as f64, "{rails} rail(s)");
            let per_sleeper = e.dofs_per_sleeper * (mesh.sleepers - 1) as f64;
            assert!(
                (e.dofs - per_sleeper) <= e.dofs_per_sleeper,
                "{rails} rail(s)"
            );
            let bytes = if rails == 1 {
                RUN_BYTES_PER_DOF
            } else {
                TWO_RAILS_BYTES_PER_DOF
            };
            assert_eq!(e.bytes, BASE_BYTES + bytes * e.dofs);
        }
    }

    /// A 100,000 km track (1.67e8 sleepers, 10 elements per span) is refused with the
    /// estimate, the bytes per DOF, the available memory and what would fit; a 120 m track
    /// passes. The estimate needs only the settings (the scenario of the long track is
    /// parsed without building its mesh or model).
    #[test]
    fn a_track_too_large_is_refused_with_the_estimate() {
        let s = scenario(166_666_667, "");
        let spec = s.run.as_ref().unwrap();
        let e = estimate(&s.track, spec, Work::Run);
        assert_eq!(e.dofs, 2.0 * (166_666_666.0 * 10.0 + 1.0) + 166_666_667.0);
        let available = 16.0e9;
        let message = check(&e, spec.mesh.sleepers, available)
            .unwrap_err()
            .to_string();
        println!("{message}");
        for needle in [
            "mesh.sleepers",
            "166666667",
            "too large for this machine's memory",
            "256 bytes per DOF x 3.5000e9 DOFs",
            "896 GB",
            "16.0 GB available",
            "MemAvailable",
            // (16e9 - 20e6) B / (256 B x 21 DOFs per sleeper) = 2,972,470.2: odd, 2,972,469.
            "at most about 2972469 sleepers fit",
        ] {
            assert!(message.contains(needle), "{needle:?}: {message}");
        }
        let short = scenario(201, "");
        let e = estimate(&short.track, short.run.as_ref().unwrap(), Work::Run);
        assert!(check(&e, 201, available).is_ok());
    }

    /// Vehicles, hanging sleepers and the static state take their own bytes per DOF.
    #[test]
    fn each_kind_of_work_takes_its_measured_bytes_per_dof() {
        let s = scenario(101, "");
        let spec = s.run.as_ref().unwrap();
        assert_eq!(
            estimate(&s.track, spec, Work::Static).bytes_per_dof,
            STATIC_BYTES_PER_DOF
        );
        let mut with_supports = spec.clone();
        with_supports
            .hanging_sleepers
            .push(crate::support_line::HangingSleeper {
                sleeper: 0,
                gap: 1e-3,
            });
        for work in [Work::Run, Work::Static] {
            assert_eq!(
                estimate(&s.track, &with_supports, work).bytes_per_dof,
                CONTACT_BYTES_PER_DOF
            );
        }
    }

    #[test]
    fn mem_available_reads_the_kilobytes_of_its_line() {
        let text = "MemTotal:       32768000 kB\nMemFree:  100 kB\nMemAvailable:   21434364 kB\n";
        assert_eq!(mem_available(text), Some(21434364.0 * 1024.0));
        assert_eq!(mem_available("MemTotal: 1 kB\n"), None);
    }
}
