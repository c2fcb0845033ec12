//! # trackdyn — railway track dynamics
//!
//! Vertical dynamics of a ballasted railway track: one rail (Euler-Bernoulli or Timoshenko
//! beam) on periodically spaced supports, each a rail pad in series with half a sleeper on
//! half its ballast bed (the half-track model of the source paper, "On influence of pad
//! features on dynamics of a railway track"); or both rails on whole sleepers that bounce and
//! roll (`[track] rails = 2`), which the frequency domain splits into a symmetric and an
//! antisymmetric one-rail problem ([`track::Track::families`],
//! [`floquet::TrackReceptance`]).
//!
//! Two solvers check each other:
//! - [`floquet`]: the infinite periodic track in the frequency domain — dispersion relation,
//!   passing and stopping bands, band-edge modes, Floquet wave shapes, exact point and transfer
//!   receptance and dynamic stiffness, pad-stiffness studies, the track decay rate (EN 15461,
//!   [`decay_rate`]);
//! - the time-domain finite-element simulator of a long finite track (Newmark-beta):
//!   [`fe`] (mesh, Timoshenko and Euler-Bernoulli rail elements, assembly, loads, absorbing
//!   ends, frequency-domain solve of the same model), [`newmark`] (the integrator and its
//!   exact solvers) and [`timedomain`] (run scenarios and the run driver).
//!
//! [`sweep`] runs many variants of one scenario (sweep files, key paths, local parallel
//! execution, shards of a Slurm job array, summaries of metrics).
//!
//! Conventions: SI units inside, frequencies in Hz at the interface, time dependence
//! `exp(+i w t)`, force and displacement positive downward (into the track), receptance
//! `H = w / F` [m/N], dynamic stiffness `1 / H` [N/m].
//!
//! ```
//! use trackdyn::{floquet, track::Track};
//! let track = Track::paper_table1();
//! // Point receptance above a sleeper at 100 Hz [m/N] (one rail on half sleepers):
//! let h = floquet::Receptance::new(&track.periodic_rail())
//!     .point(100.0, 0.0)
//!     .unwrap();
//! assert!(h.norm() > 0.0);
//! ```

#![warn(missing_docs)]
// Units are written in brackets, `[m]`, `[N/m]`, as engineers write them; rustdoc would read
// them as links.
#![allow(rustdoc::broken_intra_doc_links)]

pub mod contact;
pub mod decay_rate;
pub mod error;
pub mod fe;
pub mod floquet;
pub mod irregularity;
pub mod linalg;
pub mod mesh;
pub mod newmark;
pub mod output;
pub mod pad;
pub mod prelude;
pub mod random;
pub mod scenario;
pub mod signal;
pub mod support;
pub mod support_line;
pub mod sweep;
pub mod timedomain;
pub mod track;
pub mod validation;
pub mod vehicle;
pub mod warning;

pub use error::{Error, Result};
pub use num_complex::Complex64 as C64;
