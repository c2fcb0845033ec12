//! The two-rail track in the frequency domain: the antisymmetric band edges against the
//! paper's bracketed Table 3 values (`validation/two_rails.toml`), the receptances against
//! `docs/models/two_rails.md`, and the identities of the decomposition; plots of the bands of both
//! families and of the two-rail receptance.

use super::{Context, Failure, Section};
use trackdyn::floquet::{self, RailLoad, TrackReceptance};
use trackdyn::output::track_report;
use trackdyn::validation::floquet_two_rails as checks;

pub fn section(context: &Context) -> Result<Section, Failure> {
    let mut section = Section {
        intro: "Two-rail checks (frequency domain): the Table 1 track with both rails on whole \
                sleepers that bounce and roll (`scenarios/paper_table1_two_rails.toml`), split \
                into its symmetric and antisymmetric families (`docs/models/two_rails.md`); the \
                antisymmetric band edges against the values the paper's Table 3 prints in \
                brackets (`validation/two_rails.toml`), the receptances against the independent reference numbers, and \
                the identities of the decomposition (`src/validation/floquet_two_rails.rs`)."
            .into(),
        rows: checks::two_rail_checks(context.quick)?,
        ..Default::default()
    };
    if context.plot_dir.is_some() {
        let track = checks::table1_two_rails(false);
        let grid = floquet::frequency_grid(0.0, 2000.0, 2.0)?;
        let d = track
            .families()
            .iter()
            .map(|f| floquet::dispersion(&f.problem.undamped(), &grid).map(|d| (f.motion, d)))
            .collect::<Result<Vec<_>, _>>()?;
        context.figure(
            &mut section,
            &track_report::dispersion_figure(&d, "two-rail Table 1 track, undamped"),
            "two_rails_dispersion",
            "Dispersion of both families of the undamped two-rail track: the antisymmetric \
             passing bands start at 154.4, 487.0 and 1547.3 Hz (Table 3, brackets)",
        )?;
        let grid = floquet::frequency_grid(1.0, 2500.0, 1.0)?;
        let sweep = TrackReceptance::new(&track)?.sweep(&grid, 0.0, 0.0, None, RailLoad::Left)?;
        context.figure(
            &mut section,
            &track_report::receptance_figure(
                &sweep,
                "two rails, force on the left rail",
                trackdyn::output::floquet_report::ReceptanceScale::Decibel,
            ),
            "two_rails_receptance",
            "Two-rail Table 1 track, unit force on the left rail above a sleeper: the loaded \
             and the other rail, the seat, the sleeper's bounce and roll",
        )?;
    }
    Ok(section)
}
