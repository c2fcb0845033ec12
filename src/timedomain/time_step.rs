//! How finely a run's time step must sample its loads' time scales: the refusal and warning
//! thresholds shared by the load tables and the vehicle tables.

/// Fewest time steps per load time scale (pulse duration, harmonic period, sleeper passing of
/// a moving load; see [`crate::fe::Load::time_scales`]) that can represent the load at all. Below it the
/// step samples a half-sine pulse at three points or fewer and its highest frequency
/// (`1.5 / duration`) reaches the step's Nyquist frequency `1 / (2 dt)` (at 3 steps exactly),
/// and a harmonic has fewer than four samples per period, which the trapezoidal rule
/// lengthens by 18 % and more: what would be integrated is no longer the load. Refused.
pub const MIN_STEPS_PER_LOAD_SCALE: f64 = 4.0;

/// Fewest time steps per load time scale that run without a warning. From
/// [`MIN_STEPS_PER_LOAD_SCALE`] up to here the run goes, with a warning that quantifies the cost
/// (the period error at the load's highest frequency and the band where it stays below
/// [`ACCURATE_PERIOD_ERROR`]). At 20 steps the trapezoidal rule lengthens a harmonic's period
/// by 0.8 % and a half-sine pulse's first spectral zero (`1.5 / duration`) by 1.8 %.
pub const ADVISED_STEPS_PER_LOAD_SCALE: f64 = 20.0;
