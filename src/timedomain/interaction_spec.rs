//! The local nonlinearities of a time-domain run ([`InteractionSpec`]): vehicles on the rail
//! with their contact law and wheel defects, the rail's profile, and unilateral supports of
//! sleepers. Built from the vehicle tables of a scenario by [`crate::scenario::vehicles`].

use crate::contact::ContactLaw;
use crate::irregularity::RailProfile;
use crate::timedomain::interaction::VehicleSetup;

/// A unilateral support of one sleeper of the run's mesh (a hanging sleeper on its ballast):
/// its compression is the sleeper's displacement minus `gap`, its force pushes the sleeper up.
/// The run's linear model must not hold that sleeper's ballast (the support replaces it).
#[derive(Debug, Clone, PartialEq)]
pub struct SleeperSupport {
    /// Sleeper index in the mesh (0 at x = start of the mesh).
    pub sleeper: usize,
    /// Gap [m] (>= 0) the sleeper must move down before the ballast carries it.
    pub gap: f64,
    /// The ballast's law (a unilateral linear spring-dashpot, `tension = false`).
    pub law: ContactLaw,
    /// Label for errors and output (e.g. `"hanging_sleeper[0] (sleeper 100)"`).
    pub label: String,
}

/// The local nonlinearities of a run: vehicles on the rail with its profile, and unilateral
/// supports of sleepers. Empty: a linear run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct InteractionSpec {
    /// The vehicles, their contact law and wheel defects.
    pub vehicles: Vec<VehicleSetup>,
    /// The rail's surface (sum of the irregularities); on two rails the left rail's.
    pub profile: RailProfile,
    /// The right rail's surface when it differs from the left one (an irregularity with
    /// `rail = "left"` or `"right"`); `None`: the same surface on both rails.
    pub right_profile: Option<RailProfile>,
    /// The first `[[irregularity]]` with a `rail` key other than `"both"` (refused on one
    /// rail).
    pub sided_irregularity: Option<usize>,
    /// Unilateral supports of sleepers (hanging sleepers; set by the non-uniform supports).
    pub supports: Vec<SleeperSupport>,
}

impl InteractionSpec {
    /// True when the run has no local nonlinearity.
    pub fn is_empty(&self) -> bool {
        self.vehicles.is_empty() && self.supports.is_empty()
    }

    /// Total number of wheels of the per-rail vehicles (on two rails each is a wheelset of two
    /// contacts).
    pub fn wheel_count(&self) -> usize {
        self.vehicles
            .iter()
            .map(|v| v.vehicle.model().wheel_count())
            .sum()
    }
}
