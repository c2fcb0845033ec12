//! The whole state of a run at one step, as one value: everything that evolves from step to
//! step (the integrators' vectors, the pads' Maxwell branch histories, the contacts' forces and
//! the vehicles' integrators, the envelopes' running extremes, the step counter and how far the
//! recording has got). Everything else a [`crate::timedomain::Simulation`] holds (the model,
//! the factorisations, the preallocated buffers of a step and of the recorder rows) is set up
//! once from the scenario and never changes during the run, or is overwritten by every step
//! before it is read.
//!
//! [`crate::timedomain::Simulation::capture_state`] fills a [`RunState`] and
//! [`crate::timedomain::Simulation::run_resumable`] continues a run from one, bit for bit as if
//! it had never stopped: the checkpoints of `trackdyn run --checkpoint-every N`
//! ([`crate::output::checkpoint`]).

pub use crate::fe::pad_branches::BranchState;
pub use crate::newmark::IntegratorState;

/// The evolving part of the pads' branches of a two-rail track
/// ([`crate::timedomain::two_rail_branches::FamilyPadBranches`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FamilyBranchState {
    /// The symmetric and the antisymmetric family's branches.
    pub branches: [BranchState; 2],
    /// The families' vectors of the pads' DOFs [m, rad] at the last committed step.
    pub family: [Vec<f64>; 2],
    /// The physical pads' branch forces [N]: the left rail's pads, then the right rail's.
    pub forces: Vec<f64>,
}

/// The evolving part of the contacts of a run ([`crate::timedomain::interaction::Interaction`]):
/// the contact forces (the next step's Newton starts from them), the vehicles' integrators and
/// what the vehicle rows read of the last step. The wheels' positions and irregularities are
/// functions of the time and are recomputed from it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ContactState {
    /// Time of the last step [s].
    pub time: f64,
    /// Contact forces [N] (wheels, then supports).
    pub force: Vec<f64>,
    /// Contact compressions [m] (wheels, then supports).
    pub compression: Vec<f64>,
    /// Rail displacement under each wheel [m].
    pub rail_displacement: Vec<f64>,
    /// Newton iterations since the start, and most in one step.
    pub iterations: [usize; 2],
    /// Each vehicle's integrator.
    pub vehicles: Vec<IntegratorState>,
}

/// The running extremes of the per-sleeper envelopes
/// ([`crate::timedomain::envelope::EnvelopeTracker`]), in N and m.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EnvelopeState {
    /// Largest and smallest pad force [N].
    pub pad_force: [Vec<f64>; 2],
    /// Largest and smallest ballast force [N].
    pub ballast_force: [Vec<f64>; 2],
    /// Largest and smallest sleeper displacement [m].
    pub sleeper_displacement: [Vec<f64>; 2],
}

/// The running extremes of the wheels' contact forces
/// ([`crate::timedomain::wheel_summary::WheelExtremes`]), wheel by wheel.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WheelState {
    /// Largest and smallest contact force [N].
    pub contact_force: [Vec<f64>; 2],
    /// Instants at which the contact force was not positive (the contact lost).
    pub contact_lost_steps: Vec<usize>,
}

/// How far the recording of a run has got.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RecordPosition {
    /// Probe rows recorded (the initial one included).
    pub rows: usize,
    /// Snapshots recorded.
    pub snapshots: usize,
    /// Largest absolute rail displacement seen so far at a probe row or snapshot [m].
    pub max_rail_displacement: f64,
    /// Wall-clock time of the stepping so far [s].
    pub wall_time: f64,
}

/// The whole state of a run after step [`RunState::step`] (module docs).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunState {
    /// Steps taken since t = 0.
    pub step: usize,
    /// The track's integrator.
    pub track: IntegratorState,
    /// The one-rail pads' Maxwell branches (empty without branches and on two rails).
    pub pad_branches: BranchState,
    /// The two-rail pads' Maxwell branches; `None` on one rail or without branches.
    pub family_branches: Option<FamilyBranchState>,
    /// The contacts (wheels, unilateral supports); `None` in a linear run.
    pub contacts: Option<ContactState>,
    /// The envelopes' running extremes.
    pub envelopes: EnvelopeState,
    /// The wheels' running extremes (empty without vehicles).
    pub wheels: WheelState,
    /// How far the recording has got.
    pub record: RecordPosition,
}
