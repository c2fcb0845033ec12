//! The assembled model of a two-rail track (`docs/models/two_rails.md`): both rails meshed
//! alike, each sleeper a rigid body that bounces and (unless `sleeper.roll = false`) rolls, the
//! pads at the seats `y = -a` (left) and `y = +a` (right), `a = l_P / 2`.
//!
//! # Degrees of freedom
//! With `N` rail nodes and `S` sleepers of the one-rail [`Mesh`]:
//!
//! | DOFs | what |
//! | --- | --- |
//! | `0 .. 2N` | left rail: deflection `2 i`, rotation `2 i + 1` of node `i` (as one rail) |
//! | `2N .. 4N` | right rail, the same order |
//! | `4N + s` | bounce `z_s` of sleeper `s` [m], down positive |
//! | `4N + S + s` | roll `theta_s` of sleeper `s` [rad] (a rolling sleeper only), positive when the left seat moves down |
//!
//! The seats move `u_left = z + a theta`, `u_right = z - a theta`. Mass, ballast and their
//! damping are the **whole** sleeper's: `m`, `k`, `c` on the bounce and `J`, `k_theta`,
//! `c_theta` on the roll; the absorbing zones add `alpha g(x) m` and `alpha g(x) J`.
//!
//! # Symmetric and antisymmetric coordinates
//! With `w_s = (w_left + w_right) / sqrt 2`, `w_a = (w_left - w_right) / sqrt 2` on every rail
//! DOF and `z' = sqrt 2 z`, `theta' = sqrt 2 a theta` on the sleepers (the map `x' = T x`), the
//! energies split exactly: `K = T^T diag(K_s, K_a) T` and likewise `M`, `C`, where `K_s` is the
//! one-rail model with the per-rail support of [`Track::support`] (half the sleeper) and `K_a`
//! the one-rail model with the antisymmetric support of [`Track::antisymmetric_support`]
//! (`J / (2 a^2)` on `k_theta / (2 a^2)`, `c_theta / (2 a^2)`); a sleeper that cannot roll
//! holds the seats, so `K_a` has the pad on a fixed seat (its sleeper DOFs are then inert
//! placeholders: unit stiffness, no mass, no coupling). [`FamilyModels`] holds both one-rail
//! models; the time-domain solver [`crate::newmark::families`] uses them, the reference solver
//! and the direct frequency solve use the full physical matrices.

use nalgebra_sparse::{CooMatrix, CscMatrix};

use crate::error::{Error, Result};
use crate::fe::absorb::AbsorbingZone;
use crate::fe::element::BeamSection;
use crate::fe::stamp::{add_rail_elements, add_spring};
use crate::linalg::symmetrized;
use crate::mesh::Mesh;
use crate::support::{Seat, Support, SupportElements};
use crate::track::Track;

/// Roll of a whole sleeper: inertia and the ballast's rotational spring-dashpot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollElements {
    /// Roll inertia about the sleeper's centre `J` [kg m^2].
    pub inertia: f64,
    /// Rotational ballast stiffness `k_theta` [N m/rad].
    pub stiffness: f64,
    /// Rotational ballast damping `c_theta` [N m s/rad].
    pub damping: f64,
}

/// Mass, damping and stiffness matrices of a model: of a wave family's one-rail model (on the
/// DOFs of the one-rail [`Mesh`]) or of the physical two-rail model.
#[derive(Debug, Clone)]
pub struct Matrices {
    /// Mass matrix.
    pub mass: CscMatrix<f64>,
    /// Damping matrix.
    pub damping: CscMatrix<f64>,
    /// Stiffness matrix.
    pub stiffness: CscMatrix<f64>,
}

/// The symmetric and antisymmetric one-rail models of a two-rail track and the map between
/// their coordinates and the physical ones (module docs).
#[derive(Debug, Clone)]
pub struct FamilyModels {
    /// Both rails alike, the sleepers bounce: the one-rail model.
    pub symmetric: Matrices,
    /// The rails opposite, the sleepers roll (or hold the seats).
    pub antisymmetric: Matrices,
    /// Rail nodes `N`.
    pub nodes: usize,
    /// Sleepers `S`.
    pub sleepers: usize,
    /// Half the rail-seat distance `a` [m].
    pub half_seat_distance: f64,
    /// True when the sleepers roll (the physical model has roll DOFs).
    pub roll: bool,
}

/// What a two-rail [`crate::fe::assemble::TrackModel`] adds to the one-rail description.
#[derive(Debug, Clone)]
pub struct TwoRails {
    /// Half the rail-seat distance `a = l_P / 2` [m].
    pub half_seat_distance: f64,
    /// The roll of the uniform tables, `None` for sleepers that only bounce
    /// (`sleeper.roll = false`); each sleeper's is that of its support.
    pub roll: Option<RollElements>,
    /// The one-rail models of the two wave families.
    pub families: FamilyModels,
}

/// DOF count of a two-rail model on `mesh` (module docs).
pub fn dof_count(mesh: &Mesh, roll: bool) -> usize {
    4 * mesh.node_count() + mesh.sleepers * if roll { 2 } else { 1 }
}

/// Offset of rail `rail` (0 left, 1 right) in the DOFs of a two-rail model on `mesh`.
pub fn rail_offset(mesh: &Mesh, rail: usize) -> usize {
    2 * mesh.node_count() * rail
}

/// DOF of the bounce of sleeper `s` of a two-rail model on `mesh`.
pub fn bounce_dof(mesh: &Mesh, s: usize) -> usize {
    4 * mesh.node_count() + s
}

/// DOF of the roll of sleeper `s` of a two-rail model on `mesh` with rolling sleepers.
pub fn roll_dof(mesh: &Mesh, s: usize) -> usize {
    4 * mesh.node_count() + mesh.sleepers + s
}

fn csc(coo: &CooMatrix<f64>) -> CscMatrix<f64> {
    symmetrized(&CscMatrix::from(coo))
}

/// A one-rail model on `mesh` with sleeper `s` on `supports[s]`: the sprung seat as in the
/// one-rail assembly, a fixed seat as the pad to the ground with an inert placeholder sleeper
/// DOF (unit stiffness, no mass, no damping, no coupling). A sleeper with `pads[s] = Some((k,
/// c))` has that pad spring [N/m] and dashpot [N s/m] (a viscoelastic pad's long-term spring
/// and parallel dashpot, its Maxwell branches apart); `None`: its support's spring-dashpot pad.
fn family_model(
    mesh: &Mesh,
    section: &BeamSection,
    absorbing: &AbsorbingZone,
    supports: &[Support],
    pads: &[Option<(f64, f64)>],
) -> Result<Matrices> {
    let n = mesh.dof_count();
    let (mut m, mut c, mut k) = (
        CooMatrix::new(n, n),
        CooMatrix::new(n, n),
        CooMatrix::new(n, n),
    );
    add_rail_elements(&mut k, &mut m, &mut c, mesh, section, absorbing, 0);
    for (s, support) in supports.iter().enumerate() {
        let (pad_stiffness, pad_damping) = pads[s]
            .or_else(|| support.pad.spring_dashpot())
            .ok_or_else(|| {
                Error::invalid(
                "pad",
                "(this pad)",
                "the time domain assembles a spring-dashpot pad without hysteretic loss factors",
            )
            })?;
        let rail = mesh.deflection_dof(mesh.sleeper_node(s));
        let sleeper = mesh.sleeper_dof(s);
        match support.seat {
            Seat::Sprung {
                mass,
                ballast_stiffness,
                ballast_damping,
                ..
            } => {
                add_spring(&mut k, rail, sleeper, pad_stiffness);
                add_spring(&mut c, rail, sleeper, pad_damping);
                m.push(sleeper, sleeper, mass);
                k.push(sleeper, sleeper, ballast_stiffness);
                let zone = absorbing.mass_damping
                    * absorbing.profile(mesh.sleeper_x(s), mesh.start(), mesh.end())
                    * mass;
                c.push(sleeper, sleeper, ballast_damping + zone);
            }
            Seat::Fixed => {
                k.push(rail, rail, pad_stiffness);
                c.push(rail, rail, pad_damping);
                k.push(sleeper, sleeper, 1.0);
            }
        }
    }
    Ok(Matrices {
        mass: csc(&m),
        damping: csc(&c),
        stiffness: csc(&k),
    })
}

/// The physical two-rail matrices on `mesh` and the two-rail description, for
/// [`crate::fe::assemble::TrackModel::with_support_line`] (module docs): sleeper `s` (its pads,
/// mass, roll inertia and ballast) as the uniform tables of `sleeper_tracks[s]` say, `track`
/// giving the rail and the uniform values of the description. A sleeper whose pad is the
/// track's (`track.pad`) has the spring `uniform_pad.0` [N/m] and dashpot `uniform_pad.1`
/// [N s/m] (the time-domain form of the pad: its long-term spring and parallel dashpot, its
/// Maxwell branches carried apart); another pad must be a spring-dashpot.
pub(crate) fn assemble(
    track: &Track,
    sleeper_tracks: &[Track],
    mesh: &Mesh,
    section: &BeamSection,
    absorbing: &AbsorbingZone,
    uniform_pad: (f64, f64),
) -> Result<(Matrices, TwoRails)> {
    if sleeper_tracks.len() != mesh.sleepers {
        return Err(Error::Numerical(format!(
            "{} sleeper supports on a mesh of {} sleepers",
            sleeper_tracks.len(),
            mesh.sleepers
        )));
    }
    let a = 0.5 * track.sleeper.rail_seat_distance;
    let roll_of = |t: &Track| -> Result<Option<RollElements>> {
        if !t.sleeper.roll {
            return Ok(None);
        }
        let missing = |key: &str| Error::MissingParameter {
            key: key.into(),
            allowed: "a rolling sleeper needs it (see sleeper.roll)".into(),
        };
        Ok(Some(RollElements {
            inertia: t
                .sleeper
                .rotational_inertia
                .ok_or_else(|| missing("sleeper.rotational_inertia"))?,
            stiffness: t
                .ballast
                .rotational_stiffness
                .ok_or_else(|| missing("ballast.rotational_stiffness"))?,
            damping: t
                .ballast
                .rotational_damping
                .ok_or_else(|| missing("ballast.rotational_damping"))?,
        }))
    };
    let roll = roll_of(track)?;
    let not_assemblable = || {
        Error::invalid(
            "pad",
            "(this pad or ballast)",
            "the time domain assembles a spring-dashpot pad on a sprung sleeper without \
             hysteretic loss factors",
        )
    };
    let n = dof_count(mesh, roll.is_some());
    let (mut m, mut c, mut k) = (
        CooMatrix::new(n, n),
        CooMatrix::new(n, n),
        CooMatrix::new(n, n),
    );
    for rail in 0..2 {
        let offset = rail_offset(mesh, rail);
        add_rail_elements(&mut k, &mut m, &mut c, mesh, section, absorbing, offset);
    }
    let pads: Vec<Option<(f64, f64)>> = sleeper_tracks
        .iter()
        .map(|t| (t.pad == track.pad).then_some(uniform_pad))
        .collect();
    for (s, sleeper_track) in sleeper_tracks.iter().enumerate() {
        let support: SupportElements = match pads[s] {
            Some((k, c)) => sleeper_track.support().elements_with_pad(k, c),
            None => sleeper_track.support().elements(),
        }
        .ok_or_else(not_assemblable)?;
        let (mass, ballast_k, ballast_c) = (
            sleeper_track.sleeper.mass,
            sleeper_track.ballast.stiffness,
            sleeper_track.ballast.damping,
        );
        let z = bounce_dof(mesh, s);
        let zone =
            absorbing.mass_damping * absorbing.profile(mesh.sleeper_x(s), mesh.start(), mesh.end());
        m.push(z, z, mass);
        k.push(z, z, ballast_k);
        c.push(z, z, ballast_c + zone * mass);
        let sleeper_roll = roll_of(sleeper_track)?;
        if let Some(r) = sleeper_roll {
            let t = roll_dof(mesh, s);
            m.push(t, t, r.inertia);
            k.push(t, t, r.stiffness);
            c.push(t, t, r.damping + zone * r.inertia);
        }
        // Pad of rail `rail`: a spring on `w_rail - (z + sign a theta)`, sign +1 left, -1 right.
        let node = mesh.deflection_dof(mesh.sleeper_node(s));
        for (rail, sign) in [(0, 1.0), (1, -1.0)] {
            let w = rail_offset(mesh, rail) + node;
            match roll {
                Some(_) => {
                    let t = roll_dof(mesh, s);
                    let g = [(w, 1.0), (z, -1.0), (t, -sign * a)];
                    for (matrix, value) in [
                        (&mut k, support.pad_stiffness),
                        (&mut c, support.pad_damping),
                    ] {
                        for &(i, gi) in &g {
                            for &(j, gj) in &g {
                                matrix.push(i, j, value * gi * gj);
                            }
                        }
                    }
                }
                None => {
                    add_spring(&mut k, w, z, support.pad_stiffness);
                    add_spring(&mut c, w, z, support.pad_damping);
                }
            }
        }
    }
    let symmetric: Vec<Support> = sleeper_tracks.iter().map(Track::support).collect();
    let antisymmetric = sleeper_tracks
        .iter()
        .map(|t| {
            t.antisymmetric_support()
                .ok_or_else(|| Error::MissingParameter {
                    key: "sleeper.rotational_inertia".into(),
                    allowed: "a rolling sleeper needs its roll data (see sleeper.roll)".into(),
                })
        })
        .collect::<Result<Vec<_>>>()?;
    let families = FamilyModels {
        symmetric: family_model(mesh, section, absorbing, &symmetric, &pads)?,
        antisymmetric: family_model(mesh, section, absorbing, &antisymmetric, &pads)?,
        nodes: mesh.node_count(),
        sleepers: mesh.sleepers,
        half_seat_distance: a,
        roll: roll.is_some(),
    };
    Ok((
        Matrices {
            mass: csc(&m),
            damping: csc(&c),
            stiffness: csc(&k),
        },
        TwoRails {
            half_seat_distance: a,
            roll,
            families,
        },
    ))
}
