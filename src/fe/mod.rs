//! Finite-element model of a long but finite track: mesh, rail elements, assembly, loads and
//! absorbing ends. This is the model description; the integrator is [`crate::newmark`] and the
//! run driver [`crate::timedomain::simulation`].

pub mod absorb;
pub mod assemble;
pub mod compact;
pub mod element;
pub mod frequency;
pub mod loads;
pub mod pad_branches;
pub mod pad_rail;
pub mod stamp;
pub mod two_rails;

/// The mesh is the model description shared with the linear algebra below: [`crate::mesh`].
pub use crate::mesh;

pub use crate::mesh::Mesh;
pub use absorb::AbsorbingZone;
pub use assemble::TrackModel;
pub use element::BeamSection;
pub use frequency::{fe_receptance_sweep, FeReceptanceSweep, FrequencyResponse};
pub use loads::{Load, LoadKind, LoadRail, PulseShape};
pub use pad_branches::{PadBranches, TimeDomainPad};
