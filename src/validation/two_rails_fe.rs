//! Checks of the two-rail finite-element model (issue 8, deliver 4; `docs/models/two_rails.md`):
//!
//! - **Direct solve against the decomposition.** The assembled two-rail model (both rails
//!   meshed, sleepers with bounce and roll, absorbing ends) solved directly in the frequency
//!   domain (faer sparse LU of `K - w^2 M + i w C`, no decomposition) against the two one-rail
//!   models of its wave families ([`crate::fe::two_rails::FamilyModels`]) solved alike and
//!   combined as in `docs/models/two_rails.md`: `left = (H_s + H_a) / 2`,
//!   `right = (H_s - H_a) / 2`, bounce `U_s / 2`, roll `U_a / (2 a)`. Both solve the same
//!   discretisation, so they agree to the round-off of the LU ([`DIRECT_TOLERANCE`]). (The FE model
//!   against the continuous Floquet rail differs by the mesh's dispersion error, some 1e-3 at
//!   2.5 kHz with 6 elements per span, so the 1e-6 can only be asked of two solves of the
//!   same model.)
//! - **Hammer blow on one rail.** A half-sine blow on the left rail of the two-rail Table 1
//!   track in the time domain (the one-rail cross-check's discretisation,
//!   [`RunSettings::default`]), the FFT receptance of the loaded and of the other rail against
//!   the Floquet two-rail receptance ([`TrackReceptance`]), with the one-rail tolerances
//!   ([`Tolerances`]: 0.5 dB and 5 degrees at every FFT frequency in 30-2500 Hz). The other
//!   rail is about 30 dB below the loaded one.

use num_complex::Complex64 as C64;
use rayon::prelude::*;

use super::cross::{simulate, spec, ReceptanceComparison, RunSettings, Tolerances};
use super::floquet_two_rails::table1_two_rails;
use super::CheckRow;
use crate::error::{Error, Result};
use crate::fe::absorb::AbsorbingZone;
use crate::fe::assemble::TrackModel;
use crate::fe::frequency::FrequencyResponse;
use crate::fe::loads::{consistent_load, Load, LoadKind, LoadRail, PulseShape};
use crate::fe::two_rails::Matrices;
use crate::floquet::{RailLoad, TrackReceptance};
use crate::mesh::Mesh;
use crate::signal::{fft_receptance, FftOptions};
use crate::track::{Rails, Track};

/// Largest relative difference allowed between the direct two-rail solve and the combined
/// family solves: both factor matrices of condition ~1e6 in double precision (the worst seen
/// is 4e-11, Euler-Bernoulli), so 1e-9 leaves room for round-off and nothing else.
pub const DIRECT_TOLERANCE: f64 = 1e-9;

/// Sleepers of the finite track of the direct solve: 36 m, with 9 m absorbing zones.
pub const DIRECT_SLEEPERS: usize = 61;

/// Rail elements per span of the direct solve.
pub const DIRECT_ELEMENTS_PER_SPAN: usize = 6;

/// The frequencies [Hz] of the quick direct-solve check: the ends of 5-2500 Hz and the band
/// edges and resonances of both families in between.
pub const DIRECT_QUICK_HZ: [f64; 8] = [5.0, 100.0, 155.0, 300.0, 487.0, 1000.0, 1547.0, 2500.0];

/// The quantities compared by [`direct_solve_comparison`], in the order of
/// [`DirectComparison::worst`].
pub const DIRECT_QUANTITIES: [&str; 4] = ["loaded rail", "other rail", "bounce", "roll"];

/// The outcome of [`direct_solve_comparison`] for one beam.
#[derive(Debug, Clone, PartialEq)]
pub struct DirectComparison {
    /// The beam ("Euler-Bernoulli", "Timoshenko").
    pub beam: &'static str,
    /// Per quantity ([`DIRECT_QUANTITIES`]): the largest relative difference and where:
    /// (difference [-], frequency [Hz], x [m]).
    pub worst: [(f64, f64, f64); 4],
    /// Frequencies compared.
    pub frequencies: usize,
    /// Response positions compared [m] (force and response at the same x).
    pub positions: Vec<f64>,
}

impl DirectComparison {
    /// The largest relative difference over every quantity, frequency and position.
    pub fn largest(&self) -> f64 {
        self.worst.iter().fold(0.0, |m, w| m.max(w.0))
    }
}

/// The mesh of the direct solve: [`DIRECT_SLEEPERS`] sleepers, [`DIRECT_ELEMENTS_PER_SPAN`]
/// elements per span.
fn direct_mesh(track: &Track) -> Result<Mesh> {
    Mesh::new(
        DIRECT_SLEEPERS,
        DIRECT_ELEMENTS_PER_SPAN,
        track.sleeper_spacing(),
    )
}

/// The one-rail [`TrackModel`] of a wave family: `one_rail` (the track with `rails = 1`)
/// on the direct solve's mesh with its matrices replaced by `matrices`, the family's.
fn family_model(
    one_rail: &Track,
    absorbing: AbsorbingZone,
    matrices: &Matrices,
) -> Result<TrackModel> {
    let mut model = TrackModel::new(one_rail, direct_mesh(one_rail)?, absorbing)?;
    model.mass = matrices.mass.clone().into();
    model.damping = matrices.damping.clone().into();
    model.stiffness = matrices.stiffness.clone().into();
    Ok(model)
}

/// The direct frequency-domain solve of the two-rail Table 1 track ([`table1_two_rails`],
/// Euler-Bernoulli or Timoshenko rails; [`DIRECT_SLEEPERS`] sleepers, 9 m absorbing zones)
/// against its two family solves combined, a unit force on the left rail at each of
/// `positions` [m], responses at the same x: loaded rail, other rail (shape-function
/// interpolation), bounce and roll of the nearest sleeper, at every one of `frequencies_hz`.
pub fn direct_solve_comparison(
    timoshenko: bool,
    frequencies_hz: &[f64],
    positions: &[f64],
) -> Result<DirectComparison> {
    let track = table1_two_rails(timoshenko);
    let absorbing = AbsorbingZone {
        length: 9.0,
        ..AbsorbingZone::default()
    };
    let model = TrackModel::new(&track, direct_mesh(&track)?, absorbing)?;
    let mesh = &model.mesh;
    let two = model
        .two_rails
        .as_ref()
        .ok_or_else(|| Error::Numerical("the two-rail model has no families".into()))?;
    let a = two.half_seat_distance;
    let mut one_rail = track.clone();
    one_rail.rails = Rails::One;
    let symmetric = family_model(&one_rail, absorbing, &two.families.symmetric)?;
    let antisymmetric = family_model(&one_rail, absorbing, &two.families.antisymmetric)?;
    let right = model.rail_offset(1);
    let beam = if timoshenko {
        "Timoshenko"
    } else {
        "Euler-Bernoulli"
    };
    // One position a job: each has its own symbolic LU of the three models.
    let per_position: Vec<[(f64, f64, f64); 4]> = positions
        .par_iter()
        .map(|&x| -> Result<_> {
            let mut direct = FrequencyResponse::new(&model);
            let mut fs = FrequencyResponse::new(&symmetric);
            let mut fa = FrequencyResponse::new(&antisymmetric);
            let sleeper = mesh.nearest_sleeper(x);
            let roll = model
                .roll_dof(sleeper)
                .ok_or_else(|| Error::Numerical("the sleepers of Table 1 roll".into()))?;
            let z = mesh.sleeper_dof(sleeper);
            let (dofs, w) = consistent_load(mesh, &model.section, x)?;
            let at = |u: &[C64], offset: usize| -> C64 {
                (0..4).map(|k| u[offset + dofs[k]] * w[k]).sum()
            };
            let mut worst = [(0.0f64, 0.0, x); 4];
            for &f in frequencies_hz {
                let u = direct.response(f, x)?;
                let us = fs.response(f, x)?;
                let ua = fa.response(f, x)?;
                let (hs, ha) = (at(&us, 0), at(&ua, 0));
                let pairs = [
                    (at(&u, 0), 0.5 * (hs + ha)),
                    (at(&u, right), 0.5 * (hs - ha)),
                    (u[model.bounce_dof(sleeper)], 0.5 * us[z]),
                    (u[roll], ua[z] / (2.0 * a)),
                ];
                for (k, (got, want)) in pairs.iter().enumerate() {
                    let rel = (got - want).norm() / want.norm();
                    // NaN counts as the worst.
                    if rel.is_nan() || rel > worst[k].0 {
                        worst[k] = (rel, f, x);
                    }
                }
            }
            Ok(worst)
        })
        .collect::<Result<_>>()?;
    let mut worst = [(0.0f64, 0.0, 0.0); 4];
    for w in per_position {
        for k in 0..4 {
            if w[k].0.is_nan() || w[k].0 > worst[k].0 {
                worst[k] = w[k];
            }
        }
    }
    Ok(DirectComparison {
        beam,
        worst,
        frequencies: frequencies_hz.len(),
        positions: positions.to_vec(),
    })
}

/// The check row of a [`DirectComparison`].
pub fn direct_row(c: &DirectComparison) -> CheckRow {
    let largest = c.largest();
    let detail: Vec<String> = DIRECT_QUANTITIES
        .iter()
        .zip(&c.worst)
        .map(|(name, (rel, f, x))| format!("{name} {rel:.1e} ({f} Hz, x = {x} m)"))
        .collect();
    CheckRow {
        name: format!(
            "two rails, {}: decomposition equals the direct two-rail FE solve",
            c.beam
        ),
        expected: "0 (the same discretisation)".into(),
        computed: format!("{largest:.1e} (largest relative difference)"),
        deviation: format!("{largest:.1e}"),
        tolerance: format!("{DIRECT_TOLERANCE:.0e}"),
        passed: largest.is_finite() && largest <= DIRECT_TOLERANCE,
        note: format!(
            "faer LU of the assembled two-rail model ({DIRECT_SLEEPERS} sleepers, \
             {DIRECT_ELEMENTS_PER_SPAN} elements per span, 9 m absorbing zones) vs its symmetric \
             and antisymmetric one-rail models combined as in docs/models/two_rails.md; unit force on the \
             left rail at x = {:?} m, {} frequencies in 5-2500 Hz; worst: {}",
            c.positions,
            c.frequencies,
            detail.join(", ")
        ),
    }
}

/// Duration of the hammer-blow run [s]: the one-rail cross-check's (0.4 s, 20,000 steps).
pub const HAMMER_DURATION: f64 = 0.4;

/// Peak of the half-sine blow [N].
pub const HAMMER_PEAK: f64 = 1.0e4;

/// Duration of the half-sine blow [s]: first spectral zero at 1.5 / 0.4 ms = 3.75 kHz.
pub const HAMMER_PULSE: f64 = 4.0e-4;

/// Time step of the hammer blow on Euler-Bernoulli rails [s]. The other rail's receptance is
/// half the difference of the two families' (`(H_s - H_a) / 2`), some 30 dB below either, so
/// it amplifies their errors; near the pinned-pinned resonance (1422 Hz), which an
/// Euler-Bernoulli rail has sharp (no shear), the trapezoidal rule's frequency warp (the
/// relative shift `(w dt)^2 / 12` of `w_d`, 0.3 % at 1.5 kHz with 2e-5 s) puts the other rail
/// 11.5 degrees off at 1439 Hz (measured; the loaded rail 0.7 degrees). The error scales as
/// `dt^2`: at 1e-5 s it is 2.9 degrees (measured), within the one-rail tolerance. Timoshenko
/// rails keep the cross-check's 2e-5 s (other rail 0.17 degrees).
pub const EULER_BERNOULLI_HAMMER_STEP: f64 = 1.0e-5;

/// The run of the hammer blow on `timoshenko` (or Euler-Bernoulli) rails: the one-rail
/// cross-check's ([`RunSettings::default`]), with [`EULER_BERNOULLI_HAMMER_STEP`] on
/// Euler-Bernoulli rails.
pub fn hammer_settings(timoshenko: bool) -> RunSettings {
    let settings = RunSettings::default();
    if timoshenko {
        settings
    } else {
        RunSettings {
            time_step: EULER_BERNOULLI_HAMMER_STEP,
            ..settings
        }
    }
}

/// A hammer blow on the left rail at x = 0 (above the middle sleeper) of the two-rail
/// Table 1 track ([`table1_two_rails`], `timoshenko` rails) run with
/// [`hammer_settings`]; the FFT receptance of the loaded (left) and of the other (right) rail
/// at x = 0 against the Floquet two-rail receptance of the same load, over
/// [`Tolerances::IMPULSE_BAND_HZ`].
pub fn hammer_comparison(timoshenko: bool) -> Result<[ReceptanceComparison; 2]> {
    let beam = if timoshenko {
        "Timoshenko"
    } else {
        "Euler-Bernoulli"
    };
    let settings = hammer_settings(timoshenko);
    hammer_comparison_of(
        &table1_two_rails(timoshenko),
        &format!("two rails, {beam}, dt = {:.0e} s", settings.time_step),
        &settings,
    )
}

/// As [`hammer_comparison`] on any two-rail `track` (e.g. with a viscoelastic pad: the run
/// integrates its Maxwell branches, the Floquet receptance uses its law), comparisons labelled
/// `label, hammer on the left rail, ...`.
pub fn hammer_comparison_of(
    track: &Track,
    label: &str,
    settings: &RunSettings,
) -> Result<[ReceptanceComparison; 2]> {
    if track.rails != Rails::Two {
        return Err(Error::invalid(
            "track.rails",
            1,
            "a hammer blow on one rail needs a two-rail track",
        ));
    }
    let pulse = Load {
        kind: LoadKind::Impulse {
            shape: PulseShape::HalfSine,
            peak: HAMMER_PEAK,
            duration: HAMMER_PULSE,
            at: 0.0,
        },
        rail: LoadRail::Left,
    };
    let run_spec = spec(settings, HAMMER_DURATION, vec![pulse], vec![0.0], 1);
    let run = simulate(track, &run_spec)?;
    let fft = fft_receptance(
        settings.time_step,
        &run.total_force_history(),
        &[&run.rail_history_on(0, 0), &run.rail_history_on(0, 1)],
        &FftOptions::default(),
    )?;
    let [lo, hi] = Tolerances::IMPULSE_BAND_HZ;
    if fft.usable_band_hz[1] < hi {
        return Err(Error::Numerical(format!(
            "two rails, hammer: the usable band of the impulse ends at {:.0} Hz, below {hi} Hz",
            fft.usable_band_hz[1]
        )));
    }
    let picks: Vec<usize> = (0..fft.frequency_hz.len())
        .filter(|&k| (lo..=hi).contains(&fft.frequency_hz[k]))
        .collect();
    let frequency_hz: Vec<f64> = picks.iter().map(|&k| fft.frequency_hz[k]).collect();
    let floquet = TrackReceptance::new(track)?;
    let reference: Vec<(C64, C64)> = frequency_hz
        .par_iter()
        .map(|&f| {
            let r = floquet.at(f, 0.0, 0.0, 0, RailLoad::Left)?;
            let other = r.other_rail.ok_or_else(|| {
                Error::Numerical("the two-rail receptance has no other rail".into())
            })?;
            Ok((r.rail, other))
        })
        .collect::<Result<_>>()?;
    let build = |which: usize, name: &str| {
        ReceptanceComparison::new(
            format!("{label}, hammer on the left rail, {name}"),
            frequency_hz.clone(),
            picks.iter().map(|&k| fft.receptance[which][k]).collect(),
            reference
                .iter()
                .map(|p| if which == 0 { p.0 } else { p.1 })
                .collect(),
            fft.usable_band_hz[1],
        )
    };
    Ok([
        build(0, "loaded rail"),
        build(1, "other rail (~30 dB lower)"),
    ])
}

/// The hammer blow of [`hammer_comparison`] with the EVA pad of set A
/// ([`crate::validation::pads::EVA_SCENARIO`], four Maxwell branches) under both rails of the
/// Table 1 track (Euler-Bernoulli rails, [`hammer_settings`]): the run carries each pad's
/// branch forces ([`crate::timedomain::two_rail_branches`]), the Floquet receptance uses the
/// pad's law.
pub fn eva_pad_hammer_comparison() -> Result<[ReceptanceComparison; 2]> {
    let mut track = crate::scenario::Scenario::from_str(
        crate::validation::pads::EVA_SCENARIO,
        std::path::Path::new("scenarios/pads/paper_table1_eva_pad.toml"),
    )?
    .track;
    track.rails = Rails::Two;
    let settings = hammer_settings(false);
    hammer_comparison_of(
        &track,
        &format!(
            "two rails, EVA pad (set A), dt = {:.0e} s",
            settings.time_step
        ),
        &settings,
    )
}
