//! The memory check before a run or a static state is built: the library's estimate
//! ([`trackdyn::timedomain::memory`]) against this machine's available memory
//! (`MemAvailable` of `/proc/meminfo`; no check where that cannot be read).
//! `TRACKDYN_MEMORY_CHECK=off` skips it (for a machine whose `MemAvailable` misleads, e.g.
//! a container with its own limit, or swap the user means to use).

use super::Failure;
use trackdyn::scenario::Scenario;
use trackdyn::timedomain::memory::{check, estimate, mem_available, Work};

/// Refuses `work` on `scenario`'s run (exit code 2, the message naming `mesh.sleepers` with
/// its line, the estimate and the available memory) when it would not fit in this machine's
/// memory; nothing to check without a run. Called before anything of the model is built.
pub fn refuse_beyond_available(scenario: &Scenario, work: Work) -> Result<(), Failure> {
    let Some(spec) = &scenario.run else {
        return Ok(());
    };
    if std::env::var("TRACKDYN_MEMORY_CHECK").is_ok_and(|v| v.eq_ignore_ascii_case("off")) {
        return Ok(());
    }
    let Some(available) = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|text| mem_available(&text))
    else {
        return Ok(());
    };
    let e = estimate(&scenario.track, spec, work);
    check(&e, spec.mesh.sleepers, available).map_err(|error| {
        let located = trackdyn::scenario::locate(error, &scenario.text);
        let mut f = Failure::from(trackdyn::Error::InFile {
            path: scenario.path.clone(),
            source: Box::new(located),
        });
        f.message += "\n(TRACKDYN_MEMORY_CHECK=off skips this check)";
        f
    })
}
