//! The names a caller of the library needs most, in one `use`:
//!
//! ```
//! use trackdyn::prelude::*;
//! let track = Track::paper_table1();
//! // Point receptance above a sleeper at 100 Hz [m/N] of the infinite periodic track:
//! let h: C64 = Receptance::new(&track.periodic_rail()).point(100.0, 0.0).unwrap();
//! assert!(h.norm() > 0.0);
//! ```
//!
//! The track model ([`Track`] and its parts), the scenario file ([`Scenario`]), the two solvers
//! (the Floquet receptances [`Receptance`] and [`TrackReceptance`] of the infinite track, the
//! time-domain [`Simulation`] of a [`RunSpec`] with its [`Load`]s and its [`RunState`]), the
//! error type and the complex number type. Everything else stays in its module.

pub use crate::error::{Error, Result};
pub use crate::fe::loads::{Load, LoadKind, LoadRail, PulseShape};
pub use crate::floquet::{Bands, RailLoad, Receptance, TrackReceptance};
pub use crate::mesh::Mesh;
pub use crate::pad::{Pad, PadLaw};
pub use crate::scenario::Scenario;
pub use crate::timedomain::{RunSpec, RunState, Simulation};
pub use crate::track::{Ballast, BeamTheory, Rail, Rails, Sleeper, Track};
pub use crate::C64;
