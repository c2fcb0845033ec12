//! The evolving part of a Newmark integrator, as a value ([`IntegratorState`]): what a
//! checkpoint of a run saves and a resume restores ([`crate::timedomain::state::RunState`]).

/// The evolving vectors of one Newmark integrator ([`crate::newmark::Newmark`]), in its own
/// coordinates (physical, or the families' `T x` on two rails).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct IntegratorState {
    /// Displacement `u_n` [m, rad].
    pub displacement: Vec<f64>,
    /// Velocity `v_n` [m/s, rad/s].
    pub velocity: Vec<f64>,
    /// Acceleration `a_n` [m/s^2, rad/s^2].
    pub acceleration: Vec<f64>,
    /// The combined vector `p_n = a0 u_n + a2 v_n + a3 a_n` [m/s^2, rad/s^2] of the next
    /// right-hand side (its product by `M`).
    pub combined_mass: Vec<f64>,
    /// The combined vector `q_n = a1 u_n + a4 v_n + a5 a_n` [m/s, rad/s] (its product by `C`).
    pub combined_damping: Vec<f64>,
    /// The family solver's physical displacement [m, rad] (empty for the physical solvers).
    pub physical: Vec<f64>,
    /// Steps taken since the state was set.
    pub steps: usize,
}
