//! Assembly of the semi-discrete track model `M a + C v + K u = f(t)`.
//!
//! Rail elements from [`crate::fe::element`] (stiffness, consistent mass, consistent damping of
//! the rail's viscous damping per length, plus the absorbing zones of [`crate::fe::absorb`]);
//! at every sleeper a pad spring-dashpot between the rail deflection above it and the sleeper,
//! the (half) sleeper mass, and a ballast spring-dashpot from the sleeper to the ground. DOF
//! numbering as in [`crate::mesh`]. The matrices are assembled straight into the chain form
//! of [`crate::fe::compact`] (duplicates summed, both triangles, made exactly symmetric); their
//! sparse column form is built from it when a solver first asks for it.

use crate::error::Error;
use crate::error::Result;
use crate::fe::absorb::AbsorbingZone;
use crate::fe::compact::AssembledMatrix;
use crate::fe::element::BeamSection;
use crate::fe::pad_branches::TimeDomainPad;
pub use crate::fe::pad_rail::PadRail;
use crate::fe::stamp::{add_rail_elements, add_spring, not_assemblable};
use crate::fe::two_rails::TwoRails;
use crate::linalg::{ChainAssembly, ChainLayout};
use crate::mesh::Mesh;
use crate::support::SupportElements;
use crate::support_line::SupportLine;
use crate::track::{Rails, Track};

/// The assembled semi-discrete model of a finite track.
#[derive(Debug, Clone)]
pub struct TrackModel {
    /// The mesh.
    pub mesh: Mesh,
    /// The rail section.
    pub section: BeamSection,
    /// The per-rail support of the uniform tables (pad, half sleeper, half ballast) as
    /// springs, dashpots and a mass; where the supports vary along the track, each sleeper's is
    /// in `sleeper_supports`.
    pub support: SupportElements,
    /// The support line: one description per sleeper, shared where equal.
    pub support_line: SupportLine,
    /// The per-rail support of each sleeper as assembled (left to right); for a viscoelastic
    /// pad its long-term spring `k_inf` and parallel dashpot.
    pub sleeper_supports: Vec<SupportElements>,
    /// The pad of the uniform tables as the time domain integrates it: its Prony series, whose
    /// Maxwell branches are internal forces of every pad ([`crate::fe::pad_branches`]), not in
    /// the matrices. (Pads that vary along the track are Kelvin-Voigt: no branches.)
    pub pad: TimeDomainPad,
    /// The absorbing zones.
    pub absorbing: AbsorbingZone,
    /// Mass matrix [kg, kg m, kg m^2].
    pub mass: AssembledMatrix,
    /// Viscous damping matrix [N s/m, ...].
    pub damping: AssembledMatrix,
    /// Stiffness matrix [N/m, ...].
    pub stiffness: AssembledMatrix,
    /// The two-rail description (DOFs of [`crate::fe::two_rails`]); `None` for one rail.
    pub two_rails: Option<TwoRails>,
}

impl TrackModel {
    /// Assembles the model of `track` on `mesh` with the absorbing zones `absorbing`, every
    /// sleeper on the support of the uniform tables, for a pad that is its own Prony series
    /// (Kelvin-Voigt, Maxwell; a fitted law needs [`TrackModel::for_run`]).
    /// Rail and ballast loss factors are ignored here (the caller rejects them for runs).
    pub fn new(track: &Track, mesh: Mesh, absorbing: AbsorbingZone) -> Result<Self> {
        let line = SupportLine::uniform(track, mesh.sleepers);
        Self::with_support_line(track, mesh, absorbing, &line)
    }

    /// As [`TrackModel::new`] with each sleeper on its support from `line` (one entry per
    /// sleeper of `mesh`): the sleeper's per-rail support is that of the track with its
    /// properties ([`SupportLine::track_of_kind`]).
    pub fn with_support_line(
        track: &Track,
        mesh: Mesh,
        absorbing: AbsorbingZone,
        line: &SupportLine,
    ) -> Result<Self> {
        let pad = TimeDomainPad::of(&track.pad, None, None)?;
        Self::assemble(track, mesh, absorbing, line, pad, None)
    }

    /// As [`TrackModel::with_support_line`] for a run: a fractional-Zener or tabulated pad is
    /// fitted over `band_hz` [Hz] (the run's [`crate::fe::pad_branches::run_band_hz`]);
    /// `time_step` [s] checks the relaxation times (warnings in [`TrackModel::pad`]).
    pub fn for_run(
        track: &Track,
        mesh: Mesh,
        absorbing: AbsorbingZone,
        line: &SupportLine,
        band_hz: (f64, f64),
        time_step: f64,
    ) -> Result<Self> {
        let pad = TimeDomainPad::of(&track.pad, Some(band_hz), Some(time_step))?;
        Self::assemble(
            track,
            mesh,
            absorbing,
            line,
            pad,
            Some((band_hz, time_step)),
        )
    }

    /// Assembles the model with the uniform tables' pad in its time-domain form `pad`; a pad
    /// that varies along the track (a Kelvin-Voigt pad of a zone) is formed for its kind, over
    /// `run` (band [Hz], time step [s]) when given.
    fn assemble(
        track: &Track,
        mesh: Mesh,
        absorbing: AbsorbingZone,
        line: &SupportLine,
        pad: TimeDomainPad,
        run: Option<((f64, f64), f64)>,
    ) -> Result<Self> {
        track.validate()?;
        let mesh = seated_mesh(mesh, track.pad.width)?;
        absorbing.validate(mesh.start(), mesh.end())?;
        if line.sleepers() != mesh.sleepers {
            return Err(Error::Numerical(format!(
                "support line of {} sleepers on a mesh of {}",
                line.sleepers(),
                mesh.sleepers
            )));
        }
        let section = BeamSection::of_rail(&track.rail);
        let elements = |t: &Track, form: &TimeDomainPad| {
            let series = form.series();
            t.support()
                .elements_with_pad(series.long_term_stiffness, series.damping)
                .ok_or_else(not_assemblable)
        };
        let support = elements(track, &pad)?;
        if mesh.has_seats() {
            seats_supported(track)?;
        }
        if track.rails == Rails::Two {
            let tracks: Vec<Track> = (0..mesh.sleepers)
                .map(|s| line.track_of_sleeper(track, s))
                .collect();
            let series = pad.series();
            if !series.branches.is_empty() && tracks.iter().any(|t| t.pad != track.pad) {
                return Err(Error::invalid(
                    "zone",
                    "(a viscoelastic pad)",
                    "a pad law with relaxation (maxwell, fractional-zener, table) cannot vary \
                     along the track; zones and variations of the pad need a kelvin-voigt pad",
                ));
            }
            let uniform = (series.long_term_stiffness, series.damping);
            // Each sleeper's per-rail support; the uniform pad in its time-domain form (the
            // Maxwell branches are carried apart, `crate::fe::pad_branches`).
            let sleeper_supports = tracks
                .iter()
                .map(|t| {
                    if t.pad == track.pad {
                        t.support().elements_with_pad(uniform.0, uniform.1)
                    } else {
                        t.support().elements()
                    }
                    .ok_or_else(not_assemblable)
                })
                .collect::<Result<Vec<_>>>()?;
            let (matrices, two) = crate::fe::two_rails::assemble(
                track, &tracks, &mesh, &section, &absorbing, uniform,
            )?;
            return Ok(TrackModel {
                mesh,
                section,
                support,
                support_line: line.clone(),
                sleeper_supports,
                absorbing,
                mass: matrices.mass.into(),
                damping: matrices.damping.into(),
                stiffness: matrices.stiffness.into(),
                pad,
                two_rails: Some(two),
            });
        }
        let kinds = (0..line.kinds.len())
            .map(|kind| {
                let t = line.track_of_kind(track, kind);
                if t.pad == track.pad {
                    return elements(&t, &pad);
                }
                let form = TimeDomainPad::of(&t.pad, run.map(|r| r.0), run.map(|r| r.1))?;
                if !form.series().branches.is_empty() {
                    return Err(Error::invalid(
                        "zone",
                        "(a viscoelastic pad)",
                        "a pad law with relaxation (maxwell, fractional-zener, table) cannot \
                         vary along the track; zones and variations of the pad need a \
                         kelvin-voigt pad",
                    ));
                }
                elements(&t, &form)
            })
            .collect::<Result<Vec<_>>>()?;
        let sleeper_supports: Vec<SupportElements> =
            line.of_sleeper.iter().map(|&k| kinds[k]).collect();
        let mut m = ChainAssembly::new(&mesh);
        let mut c = ChainAssembly::new(&mesh);
        let mut k = ChainAssembly::new(&mesh);
        add_rail_elements(&mut k, &mut m, &mut c, &mesh, &section, &absorbing, 0);
        for (s, support) in sleeper_supports.iter().enumerate() {
            let rail = mesh.deflection_dof(mesh.sleeper_node(s));
            let sleeper = mesh.sleeper_dof(s);
            match mesh.seat_element(s) {
                None => {
                    add_spring(&mut k, rail, sleeper, support.pad_stiffness);
                    add_spring(&mut c, rail, sleeper, support.pad_damping);
                }
                Some(e) => {
                    let seat = SeatStamp::new(&mesh, &section, e, sleeper);
                    seat.add(&mut k, support.pad_stiffness);
                    seat.add(&mut c, support.pad_damping);
                }
            }
            m.push(sleeper, sleeper, support.sleeper_mass);
            k.push(sleeper, sleeper, support.ballast_stiffness);
            let zone_damping = absorbing.mass_damping
                * absorbing.profile(mesh.sleeper_x(s), mesh.start(), mesh.end())
                * support.sleeper_mass;
            c.push(sleeper, sleeper, support.ballast_damping + zone_damping);
        }
        Ok(TrackModel {
            mesh,
            section,
            support,
            support_line: line.clone(),
            sleeper_supports,
            pad,
            absorbing,
            mass: AssembledMatrix::from_chain(m.finish()?),
            damping: AssembledMatrix::from_chain(c.finish()?),
            stiffness: AssembledMatrix::from_chain(k.finish()?),
            two_rails: None,
        })
    }

    /// The pad of each sleeper as a rail seat of a width spread over its seat element: the
    /// element's DOFs and the seat-average weights `(1/b) int N_w dx` (the compression of
    /// the pad for its Maxwell branches and preload is `(1/b) int (w - z) dx`); `None` for
    /// point supports.
    pub fn seat_averages(&self) -> Option<Vec<([usize; 4], [f64; 4])>> {
        let mesh = &self.mesh;
        (0..mesh.sleepers)
            .map(|s| {
                let e = mesh.seat_element(s)?;
                let h = mesh.element_length(e);
                let shape = crate::fe::element::foundation_shape(&self.section, h);
                Some((
                    element_dofs(mesh, e),
                    std::array::from_fn(|k| shape.load[k] / h),
                ))
            })
            .collect()
    }

    /// The rail side of sleeper `sleeper`'s pad (one-rail DOFs): the rail deflection above
    /// it, or on a seat of a width the seat average `(1/b) int w dx` of its element.
    pub fn pad_rail(&self, sleeper: usize) -> PadRail {
        let mesh = &self.mesh;
        match mesh.seat_element(sleeper) {
            None => PadRail::Node(mesh.deflection_dof(mesh.sleeper_node(sleeper))),
            Some(e) => {
                let h = mesh.element_length(e);
                let shape = crate::fe::element::foundation_shape(&self.section, h);
                PadRail::Seat(
                    element_dofs(mesh, e),
                    std::array::from_fn(|k| shape.load[k] / h),
                )
            }
        }
    }

    /// Number of degrees of freedom.
    pub fn dof_count(&self) -> usize {
        match &self.two_rails {
            None => self.mesh.dof_count(),
            Some(two) => crate::fe::two_rails::dof_count(&self.mesh, two.roll.is_some()),
        }
    }

    /// Number of rails: 1 or 2.
    pub fn rail_count(&self) -> usize {
        if self.two_rails.is_some() {
            2
        } else {
            1
        }
    }

    /// Offset added to a one-rail rail DOF ([`Mesh::deflection_dof`], [`Mesh::rotation_dof`])
    /// to get the DOF of rail `rail` (0: the only or the left rail, 1: the right rail).
    pub fn rail_offset(&self, rail: usize) -> usize {
        crate::fe::two_rails::rail_offset(&self.mesh, rail)
    }

    /// DOF of the vertical displacement (bounce) of sleeper `sleeper`.
    pub fn bounce_dof(&self, sleeper: usize) -> usize {
        match self.two_rails {
            None => self.mesh.sleeper_dof(sleeper),
            Some(_) => crate::fe::two_rails::bounce_dof(&self.mesh, sleeper),
        }
    }

    /// DOF of the roll of sleeper `sleeper`; `None` without roll (one rail, or
    /// `sleeper.roll = false`).
    pub fn roll_dof(&self, sleeper: usize) -> Option<usize> {
        let two = self.two_rails.as_ref()?;
        two.roll
            .map(|_| crate::fe::two_rails::roll_dof(&self.mesh, sleeper))
    }

    /// The chain structure of the DOFs, for [`crate::newmark::flexibility`]: one rail node a
    /// chain node of 2 DOFs and a sleeper a leaf of 1; on two rails a chain node holds both
    /// rails' node (4 DOFs) and a leaf the sleeper's bounce and roll.
    pub fn chain_layout(&self) -> ChainLayout {
        let mesh = &self.mesh;
        match &self.two_rails {
            None => ChainLayout::of_mesh(mesh),
            Some(two) => {
                let right = self.rail_offset(1);
                ChainLayout {
                    block: 4,
                    node_dofs: (0..mesh.node_count())
                        .flat_map(|i| {
                            let (w, r) = (mesh.deflection_dof(i), mesh.rotation_dof(i));
                            [w, r, right + w, right + r]
                        })
                        .collect(),
                    leaf_size: if two.roll.is_some() { 2 } else { 1 },
                    leaf_dofs: (0..mesh.sleepers)
                        .flat_map(|s| std::iter::once(self.bounce_dof(s)).chain(self.roll_dof(s)))
                        .collect(),
                    leaf_node: (0..mesh.sleepers).map(|s| mesh.sleeper_node(s)).collect(),
                    leaf_on_element: false,
                }
            }
        }
    }

    /// Every pad's compression as a combination of DOFs, `d = sum c_j u_j`, as (DOF, `c_j`)
    /// pairs: on one rail `w - z` of each sleeper (the pairs of [`TrackModel::pad_dofs`]; on
    /// seats of a width the seat average `(1/b) int w dx - z`, [`TrackModel::seat_averages`]); on
    /// two rails one entry per pad, the left rail's pads of every sleeper, then the right
    /// rail's, `w_rail - (z +- a theta)` (`- z` alone for sleepers that cannot roll).
    pub fn pad_couplings(&self) -> Vec<Vec<(usize, f64)>> {
        let mesh = &self.mesh;
        let Some(two) = &self.two_rails else {
            if let Some(seats) = self.seat_averages() {
                return seats
                    .into_iter()
                    .enumerate()
                    .map(|(s, (dofs, weights))| {
                        let mut g: Vec<(usize, f64)> = dofs.into_iter().zip(weights).collect();
                        g.push((mesh.sleeper_dof(s), -1.0));
                        g
                    })
                    .collect();
            }
            return self
                .pad_dofs()
                .into_iter()
                .map(|(r, z)| vec![(r, 1.0), (z, -1.0)])
                .collect();
        };
        let a = two.half_seat_distance;
        [(0, 1.0), (1, -1.0)]
            .into_iter()
            .flat_map(|(rail, sign)| {
                (0..mesh.sleepers).map(move |s| {
                    let w = self.rail_offset(rail) + mesh.deflection_dof(mesh.sleeper_node(s));
                    let mut g = vec![(w, 1.0), (self.bounce_dof(s), -1.0)];
                    if let Some(t) = self.roll_dof(s) {
                        g.push((t, -sign * a));
                    }
                    g
                })
            })
            .collect()
    }

    /// The pads as (rail deflection DOF, sleeper DOF) pairs, one per sleeper, in the DOFs of
    /// the one-rail mesh: the pads of a one-rail model, or of each wave family's one-rail model
    /// of a two-rail track (whose physical pads are [`TrackModel::pad_couplings`]).
    pub fn pad_dofs(&self) -> Vec<(usize, usize)> {
        (0..self.mesh.sleepers)
            .map(|s| {
                (
                    self.mesh.deflection_dof(self.mesh.sleeper_node(s)),
                    self.mesh.sleeper_dof(s),
                )
            })
            .collect()
    }
}

/// The DOFs `[w_i, theta_i, w_i+1, theta_i+1]` of rail element `element`.
fn element_dofs(mesh: &Mesh, element: usize) -> [usize; 4] {
    [
        mesh.deflection_dof(element),
        mesh.rotation_dof(element),
        mesh.deflection_dof(element + 1),
        mesh.rotation_dof(element + 1),
    ]
}

/// A pad spread uniformly over its seat element (length `b`) between the rail and a rigid
/// sleeper: for a pad of stiffness `k` [N/m] (or damping [N s/m]) the foundation `k / b` per
/// length gives `(k / b) int N^T N dx` on the element's DOFs, `-(k / b) int N dx` coupling them
/// to the sleeper and `k` on the sleeper ([`crate::fe::element::FoundationShape`]).
struct SeatStamp {
    dofs: [usize; 4],
    sleeper: usize,
    length: f64,
    shape: crate::fe::element::FoundationShape,
}

impl SeatStamp {
    fn new(mesh: &Mesh, section: &BeamSection, element: usize, sleeper: usize) -> Self {
        let length = mesh.element_length(element);
        SeatStamp {
            dofs: element_dofs(mesh, element),
            sleeper,
            length,
            shape: crate::fe::element::foundation_shape(section, length),
        }
    }

    /// Adds the seat of a pad of total stiffness (or damping) `value` to `sink`.
    fn add(&self, sink: &mut impl crate::linalg::MatrixSink, value: f64) {
        let per_length = value / self.length;
        crate::fe::stamp::add_element(sink, &self.dofs, &self.shape.rail, per_length);
        for (&dof, &n) in self.dofs.iter().zip(&self.shape.load) {
            sink.push(dof, self.sleeper, -per_length * n);
            sink.push(self.sleeper, dof, -per_length * n);
        }
        sink.push(self.sleeper, self.sleeper, value);
    }
}

/// `mesh` with the rail seats of the pad's width `width` [m]: as given when it has them (or
/// the width is 0), else with [`Mesh::with_seat_width`]; an error naming `pad.width` when the
/// mesh has seats of another width.
pub fn seated_mesh(mesh: Mesh, width: f64) -> Result<Mesh> {
    if mesh.seat_width() == width {
        return Ok(mesh);
    }
    if mesh.has_seats() {
        return Err(Error::invalid(
            "pad.width",
            width,
            &format!(
                "the mesh was built with rail seats of {} m; give the pad's width [m]",
                mesh.seat_width()
            ),
        ));
    }
    mesh.with_seat_width(width)
}

/// Refuses what the time domain does not yet carry on rail seats of a width, naming
/// `pad.width`: two rails and a preloaded pad. (Supports that vary along the track keep the
/// track's width; a pad law with relaxation acts through its Maxwell branches on the seat
/// average of the compression, [`TrackModel::pad_couplings`].)
fn seats_supported(track: &Track) -> Result<()> {
    let refuse = |what: &str| {
        Err(Error::invalid(
            "pad.width",
            "(a nonzero width)",
            &format!(
                "the time-domain model spreads the pad over its width on one rail without \
                 preload; {what} needs pad.width = 0 there"
            ),
        ))
    };
    if track.rails == Rails::Two {
        return refuse("a two-rail track");
    }
    if track.pad.preload.is_some() {
        return refuse("a preloaded pad ([pad.preload])");
    }
    Ok(())
}
