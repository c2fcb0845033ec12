//! Steady state of a point load moving along the **infinite periodic track**: the exact
//! Floquet-Bloch wavenumber superposition (Belotserkovskiy 1996; Sheng, Jones and Thompson,
//! J. Sound Vib. 2005; `docs/models/moving_loads.md`).
//!
//! # The load and the conventions
//! A downward point force `F cos(W t)` (`W = 2 pi f`, `f = 0`: a constant force) moves at speed
//! `v` along the rail, `x_L = v t`; it passes `x = 0`, a sleeper, at `t = 0`. Displacements are
//! positive **downwards**; the complex response to `F exp(+i W t)` is computed and its real
//! part returned.
//!
//! # Method
//! The moving load is a superposition of travelling-wave loads,
//! `delta(x - v t) exp(i W t) = 1/(2 pi) Int dk exp(i k x) exp(i (W - k v) t)`. On the periodic
//! track the steady response to one of them, `exp(i k x) exp(i w t)` with `w = W - k v`, is a
//! Floquet-Bloch wave `G(x; k, w)`, `G(x + l) = exp(i k l) G(x)`. Written as a Fourier series
//! `G = sum_m c_m exp(i q_m x)`, `q_m = k + 2 pi m / l`, the rail equation with a support
//! `Delta(w)` at every sleeper gives `D(q_m) c_m + (Delta / l) w0 = delta_m0` with `D(q)` the free
//! rail's dynamic stiffness and `w0 = G(0)`, so that, with `S'(x) = sum_{m != 0}
//! exp(i q_m x) / D(q_m)` (the lattice sum without the load's own wavenumber),
//!
//! ```text
//! w0   = 1 / (D(k) + Delta/l + D(k) (Delta/l) S'(0))
//! G(x) = w0 [(1 + (Delta/l) S'(0)) exp(i k x) - (Delta/l) S'(x)]
//! ```
//!
//! `S'` is summed in closed form: `1/D(q) = sum_j A_j / (q^2 - beta_j^2)` over the free rail's
//! two poles (Euler-Bernoulli `EI q^4 - mu w^2 + i w eta`; Timoshenko its rational form with
//! shear and rotary inertia), and per pole the lattice sum of the free-rail Green's function
//! `i exp(i beta |x|) / (2 beta)` over all supports is a geometric series. The `m = 0` term is
//! removed analytically (no `1/D(k)` is ever formed, so the static-like range `k -> 0`, where
//! `1/D(k)` is huge, loses no digits). The seat of sleeper `n` moves `T(w) w0 exp(i k n l)`.
//! A two-rail track is the sum of its symmetric and antisymmetric families
//! ([`FamilyWeights`]).
//!
//! The rail at a fixed point against the load position is then
//! `w(x, x_L) = Re[F exp(i W x_L / v) / (2 pi) Int dk G(x; k, W - k v) exp(-i k x_L)]`: one FFT
//! over a uniform, half-step-shifted `k` grid (`k = 0` is never hit) gives the whole history.
//! Under the load, `G(x_L) exp(-i k x_L)` is `l`-periodic in `x_L`, so the deflection under the
//! load is known from one bay.
//!
//! # Cost of a history
//! One Bloch wave per `k` point and family: two complex square roots (the free rail's poles),
//! one complex exponential per pole (`exp(i beta l)`; `exp(+/- i k l)` and the shifts of the
//! FFT are walked along the grid by multiplication), the support's `Delta(w)` and `T(w)`,
//! and about a dozen complex divisions; at an observation point inside a bay two more
//! exponentials per pole. A constant load's integrand at `-k` is the conjugate of the one
//! at `k`, so only half the grid is evaluated and one FFT of `rail + i seat` gives both (and
//! one of half the size the `K/2` sum). The points are split over the threads in runs of
//! 64 (the walked phases restart at each).
//!
//! # Accuracy
//! The `k` integral is a midpoint sum over `|k| < K` with step `dk = 2 pi / L`: its error is
//! the aliasing of the response at distance `L` (the window, exponentially small on a damped
//! track) and the truncation at `K`. An Euler-Bernoulli integrand decays like `1/k^4`; a
//! Timoshenko one only like `1/(kappa G A k^2)` (the shear kink under the load and at every
//! sleeper), so the sum over `|k| < K` and the one over `|k| < K/2` are combined by Richardson
//! extrapolation (`1/K` for Timoshenko, `1/K^3` for Euler-Bernoulli); the difference between the
//! extrapolated and the plain sum is reported as the quadrature's error estimate.
//! `w(x, t)` and `w(x + l, t + l/v) exp(-i W l / v)` are the same (the steady state is
//! periodic in the moving frame): the tests check it.

use num_complex::Complex64 as C64;
use rayon::prelude::*;
use rustfft::FftPlanner;

use super::receptance::{check_position, nearest_sleeper};
use super::track_receptance::{FamilyWeights, RailLoad};
use crate::error::{Error, Result};
use crate::pad::PadLaw;
use crate::support::Support;
use crate::track::{Motion, PeriodicRail, Rails, Track};

const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

/// Most load positions (or speeds) one call may ask for.
pub const MAX_POSITIONS: usize = 1_000_000;

/// Largest FFT size of a history (`2^23`).
pub const MAX_FFT_POINTS: usize = 1 << 23;

/// Points of the history's `k` grid per parallel task (a run); the phases walked by multiplication
/// along the grid restart from `from_polar` at each (rounding grows by at most `64 eps`).
const PHASE_RUN: usize = 64;

/// A point load `force cos(2 pi frequency_hz t)` moving at `speed` along the rail, passing
/// `x = 0` (a sleeper) at `t = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingLoad {
    /// Speed `v` [m/s], > 0.
    pub speed: f64,
    /// Force amplitude `F` [N] (downwards positive).
    pub force: f64,
    /// Load frequency `f` [Hz], >= 0 (0: a constant force).
    pub frequency_hz: f64,
}

impl MovingLoad {
    /// A constant force [N] at `speed` [m/s].
    pub fn constant(force: f64, speed: f64) -> Self {
        MovingLoad {
            speed,
            force,
            frequency_hz: 0.0,
        }
    }

    /// Checks the load; errors name `speed`, `force`, `frequency`.
    pub fn validate(&self) -> Result<()> {
        check_speed(self.speed)?;
        if !self.force.is_finite() {
            return Err(Error::invalid(
                "force",
                self.force,
                "must be a finite force [N]",
            ));
        }
        if !(self.frequency_hz.is_finite() && self.frequency_hz >= 0.0) {
            return Err(Error::invalid(
                "frequency",
                self.frequency_hz,
                "must be a finite load frequency >= 0 [Hz] (0: a constant force)",
            ));
        }
        Ok(())
    }

    /// Angular frequency `W` [rad/s].
    pub fn omega(&self) -> f64 {
        TWO_PI * self.frequency_hz
    }
}

/// Checks a speed [m/s]: finite and > 0 (error key `speed`).
pub fn check_speed(speed: f64) -> Result<()> {
    if speed.is_finite() && speed > 0.0 && speed < 1.0e5 {
        Ok(())
    } else {
        Err(Error::invalid(
            "speed",
            speed,
            "must be a finite speed > 0 and < 1e5 [m/s]",
        ))
    }
}

/// The `k` quadrature of one integral: window `L` (`dk = 2 pi / L`) and cut-off `K`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Quadrature {
    /// Least window `L` [m] (the FFT may make it longer): the response is aliased from `L` away.
    pub window_m: f64,
    /// Least cut-off wavenumber `K` [rad/m] of the sum (Richardson with `K/2`).
    pub max_wavenumber: f64,
}

impl Quadrature {
    /// The default of a history (fixed observation point): `L >= 100 m`, `K >= 3000 rad/m`
    /// for Timoshenko, `K >= 800 rad/m` for Euler-Bernoulli. Measured on the 80 kN, 80 m/s
    /// Table 1 case against window and cut-off 8 times larger: 1.2e-5 of the peak
    /// (Timoshenko: the kinks where the load crosses the sleepers next to the point, which
    /// the Richardson step over `K` and `K/2` leaves) and 4.6e-10 (Euler-Bernoulli).
    pub fn history(timoshenko: bool) -> Self {
        Quadrature {
            window_m: 100.0,
            max_wavenumber: if timoshenko { 3000.0 } else { 800.0 },
        }
    }

    /// The default under the load (one bay) and of the critical-speed scan: `L = 40 m`,
    /// `K = 400 rad/m` (Timoshenko) or `150 rad/m` (Euler-Bernoulli).
    pub fn under_load(timoshenko: bool) -> Self {
        Quadrature {
            window_m: 40.0,
            max_wavenumber: if timoshenko { 400.0 } else { 150.0 },
        }
    }

    /// The same quadrature with the window and the cut-off multiplied by `factor`.
    pub fn refined(&self, factor: f64) -> Self {
        Quadrature {
            window_m: self.window_m * factor,
            max_wavenumber: self.max_wavenumber * factor,
        }
    }

    fn validate(&self) -> Result<()> {
        if !(self.window_m.is_finite() && self.window_m > 0.0) {
            return Err(Error::invalid(
                "quadrature.window",
                self.window_m,
                "must be a finite length > 0 [m]",
            ));
        }
        if !(self.max_wavenumber.is_finite() && self.max_wavenumber > 0.0) {
            return Err(Error::invalid(
                "quadrature.max_wavenumber",
                self.max_wavenumber,
                "must be a finite wavenumber > 0 [rad/m]",
            ));
        }
        Ok(())
    }
}

/// What a computation used and how accurate it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuadratureReport {
    /// Window `L = 2 pi / dk` [m].
    pub window_m: f64,
    /// Wavenumber step `dk` [rad/m].
    pub wavenumber_step: f64,
    /// Cut-off `K` [rad/m] of the finer sum.
    pub max_wavenumber: f64,
    /// Number of `k` points (per family).
    pub points: usize,
    /// Order `p` of the Richardson extrapolation over `K` and `K/2` (error `~ 1/K^p`).
    pub richardson_order: u32,
    /// Largest |extrapolated - plain sum| over the result [m]: the truncation error estimate.
    pub error_estimate_m: f64,
}

/// The rail and the sleeper at a fixed point while the load goes by.
#[derive(Debug, Clone, PartialEq)]
pub struct MovingHistory {
    /// The load.
    pub load: MovingLoad,
    /// Observation point `x` [m] of the rail.
    pub observation_x: f64,
    /// Index `n` of the sleeper observed (at `n l`, the one nearest the observation point).
    pub sleeper_index: i64,
    /// Load positions `x_L` [m].
    pub load_position: Vec<f64>,
    /// Times `t = x_L / v` [s].
    pub time: Vec<f64>,
    /// Rail displacement at `observation_x` [m] (down +); on two rails the loaded (left) rail.
    pub rail: Vec<f64>,
    /// Displacement of the seat of sleeper `sleeper_index` under the loaded rail [m].
    pub sleeper: Vec<f64>,
    /// The quadrature.
    pub quadrature: QuadratureReport,
}

/// Complex amplitudes of a history per unit force: `w = Re[F exp(i W t) A]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Amplitudes {
    /// Rail, Richardson-extrapolated [m/N].
    pub rail: Vec<C64>,
    /// Seat of the sleeper, Richardson-extrapolated [m/N].
    pub sleeper: Vec<C64>,
    /// Rail, plain sum over `|k| < K` [m/N].
    pub plain_rail: Vec<C64>,
    /// Seat, plain sum [m/N].
    pub plain_sleeper: Vec<C64>,
}

/// The rail deflection under the load while it crosses one bay.
#[derive(Debug, Clone, PartialEq)]
pub struct UnderLoad {
    /// Load positions `x_L` [m] from 0 (a sleeper) to `l` (the next one).
    pub load_position: Vec<f64>,
    /// Rail displacement under the load [m] (down +).
    pub rail: Vec<f64>,
    /// The quadrature.
    pub quadrature: QuadratureReport,
}

/// A critical-speed scan: the largest deflection under a constant load against speed.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalSpeedScan {
    /// Force [N] (1 for per-unit results).
    pub force: f64,
    /// Speeds [m/s].
    pub speeds: Vec<f64>,
    /// Largest rail displacement under the load over a bay at each speed [m].
    pub max_rail: Vec<f64>,
    /// Largest static deflection under the load over a bay [m] (the `v -> 0` limit).
    pub static_max_rail: f64,
    /// The speed of the largest deflection, refined to 0.1 m/s around the scan's peak [m/s].
    pub critical_speed: f64,
    /// The largest deflection there [m].
    pub critical_max_rail: f64,
    /// True when the peak is at an end of the range (the critical speed may lie outside).
    pub peak_at_range_end: bool,
    /// The quadrature of one speed.
    pub quadrature: QuadratureReport,
}

/// One family's rail and support (the one-rail periodic problem of a motion).
#[derive(Debug, Clone)]
struct Family {
    /// Factor on this family's unit-force response for the loaded rail [N/N].
    weight: f64,
    /// `EI` [N m^2].
    bending: f64,
    /// `1 / (kappa G A)` [1/N]; 0 for Euler-Bernoulli.
    inv_shear: f64,
    /// Rail loss factor [-].
    loss: f64,
    /// `mu` [kg/m].
    mass: f64,
    /// `eta` [N s/m^2].
    damping: f64,
    /// `rho I` [kg m].
    rotary: f64,
    /// `l` [m].
    spacing: f64,
    support: Support,
    /// The periodic problem itself (for the static check by the wave method).
    problem: PeriodicRail,
}

/// One free-rail pole of a Bloch wave: `c = A i / (2 beta)`, `a = i (beta - k)`,
/// `b = i (beta + k)`, `R(a l)`, `R(b l)`.
#[derive(Debug, Clone, Copy)]
struct Pole {
    c: C64,
    a: C64,
    b: C64,
    r_minus: C64,
    r_plus: C64,
    /// `exp(b l)`.
    exp_bl: C64,
    /// `(exp(b l) - 1) / (b l)`.
    e1_bl: C64,
}

/// The Bloch wave of one family for the load `exp(i k x) exp(i w t)`, `w >= 0` (negative `w`
/// by conjugation, see [`Family::wave`]).
#[derive(Debug, Clone, Copy)]
struct Wave {
    k: f64,
    spacing: f64,
    /// `G(0)` [m/N per unit load amplitude].
    w0: C64,
    /// `1 + (Delta/l) S'(0)`.
    head: C64,
    /// `Delta / l` [N/m^2].
    delta_l: C64,
    /// Seat transmissibility `T(w)`.
    seat: C64,
    poles: [Pole; 2],
    /// Conjugate every result (the wave was computed at `(-k, -w)`).
    conj: bool,
}

/// `|z|^2` below which `e1` and `R` are summed as power series (`|z| < 1/4`).
const SERIES_NORM_SQR: f64 = 0.0625;

/// `1/(n+1)!` for `n = 12, 11, ..., 0`: the Horner coefficients of `e1`'s series.
const E1_SERIES: [f64; 13] = [
    1.6059043836821613e-10,
    2.08767569878681e-09,
    2.505210838544172e-08,
    2.755731922398589e-07,
    2.7557319223985893e-06,
    2.48015873015873e-05,
    0.0001984126984126984,
    0.001388888888888889,
    0.008333333333333333,
    0.041666666666666664,
    0.16666666666666666,
    0.5,
    1.0,
];

/// `exp(z) - 1`, accurate for small `|z|`.
fn expm1(z: C64) -> C64 {
    let (s, c) = z.im.sin_cos();
    let e = z.re.exp_m1();
    let h = (0.5 * z.im).sin();
    C64::new(e * c - 2.0 * h * h, (e + 1.0) * s)
}

/// `(exp(z) - 1) / z` by its power series to `z^12 / 13!` (for `|z| < 1/4`: the first term
/// left out is below `1e-17`).
fn e1_series(z: C64) -> C64 {
    E1_SERIES[1..]
        .iter()
        .fold(C64::new(E1_SERIES[0], 0.0), |s, &c| s * z + c)
}

/// `(exp(z) - 1) / z` (1 at 0).
fn e1(z: C64) -> C64 {
    if z.norm_sqr() < SERIES_NORM_SQR {
        e1_series(z)
    } else {
        expm1(z) / z
    }
}

/// `(exp(z) - 1) / z` given `e = exp(z)` with `Re z <= 0`: from `e` for `|z| >= 1/4` (where
/// `e - 1` loses at most two bits), the series below.
fn e1_given(z: C64, e: C64) -> C64 {
    if z.norm_sqr() < SERIES_NORM_SQR {
        e1_series(z)
    } else {
        (e - 1.0) / z
    }
}

/// `R(y)` by its Bernoulli series, for `|y| < 1/4`.
fn r_series(y: C64) -> C64 {
    let y2 = y * y;
    // 1/2 - y/12 + y^3/720 - y^5/30240 + y^7/1209600 - y^9/47900160
    let odd = y
        * (-1.0 / 12.0
            + y2 * (1.0 / 720.0
                + y2 * (-1.0 / 30240.0 + y2 * (1.0 / 1_209_600.0 - y2 / 47_900_160.0))));
    C64::new(0.5, 0.0) + odd
}

/// `R(y) = 1 / (1 - exp(y)) + 1 / y`, regular at 0 (Bernoulli series there).
#[cfg(test)]
fn r_of(y: C64) -> C64 {
    if y.norm_sqr() < SERIES_NORM_SQR {
        r_series(y)
    } else {
        -1.0 / expm1(y) + 1.0 / y
    }
}

/// `R(y)` given `e = exp(y)` with `Re y <= 0` (the series for `|y| < 1/4`).
fn r_given(y: C64, e: C64) -> C64 {
    if y.norm_sqr() < SERIES_NORM_SQR {
        r_series(y)
    } else {
        1.0 / (1.0 - e) + 1.0 / y
    }
}

/// Principal `sqrt(z)` from `|z|` without the polar form (`num_complex`'s goes through
/// `atan2` and `sin_cos`): `sqrt((|z| + Re z) / 2)` and `Im z / (2 that)`, or the mirror for
/// `Re z < 0`, so nothing cancels. Falls back to the polar form for `|z|^2` outside
/// `1e-280 .. 1e280`.
fn csqrt(z: C64) -> C64 {
    let r2 = z.norm_sqr();
    if !(r2 > 1e-280 && r2 < 1e280) {
        return z.sqrt();
    }
    let r = r2.sqrt();
    if z.re >= 0.0 {
        let t = (0.5 * (r + z.re)).sqrt();
        C64::new(t, z.im / (2.0 * t))
    } else {
        let t = (0.5 * (r - z.re)).sqrt();
        C64::new(z.im.abs() / (2.0 * t), t.copysign(z.im))
    }
}

/// The roots of `z^2 + p z + q = 0`, the larger from the sign of `sqrt(p^2 - 4 q)` that
/// does not cancel and the other as `q / larger` (the formula of `beam::quadratic_roots`,
/// with [`csqrt`]).
fn roots_of_quadratic(p: C64, q: C64) -> [C64; 2] {
    let d = csqrt(p * p - 4.0 * q);
    let big = if (p.conj() * d).re >= 0.0 {
        -(p + d) / 2.0
    } else {
        -(p - d) / 2.0
    };
    if big.norm_sqr() == 0.0 {
        [big, big]
    } else {
        [big, q / big]
    }
}

impl Family {
    fn new(weight: f64, problem: &PeriodicRail) -> Self {
        let rail = &problem.rail;
        Family {
            weight,
            bending: rail.bending_stiffness(),
            inv_shear: rail.shear_stiffness().map_or(0.0, |k| 1.0 / k),
            loss: rail.loss_factor,
            mass: rail.mass_per_length,
            damping: rail.damping_per_length,
            rotary: rail.rotary_inertia(),
            spacing: problem.spacing,
            support: problem.support.clone(),
            problem: problem.clone(),
        }
    }

    /// The Bloch wave for the load `exp(i k x) exp(i w t)` (any sign of `w`; `w = 0` only with
    /// `k != 0` is not allowed: the grids avoid it).
    fn wave(&self, k: f64, omega: f64) -> Wave {
        self.wave_phased(k, omega, C64::from_polar(1.0, k * self.spacing))
    }

    /// [`Family::wave`] given the Bloch phase `exp(i k l)` of the load's `k` (the history's
    /// `k` grid walks it by multiplication): two complex square roots (the free rail's poles),
    /// one complex exponential per pole, `exp(i beta l)`, and no other transcendental.
    fn wave_phased(&self, k: f64, omega: f64, phase_kl: C64) -> Wave {
        if omega < 0.0 {
            let mut w = self.wave_phased(-k, -omega, phase_kl.conj());
            w.conj = true;
            return w;
        }
        let l = self.spacing;
        let loss = C64::new(1.0, self.loss);
        let ei = self.bending * loss;
        let g = C64::new(self.inv_shear, 0.0) / loss;
        let m = C64::new(self.mass * omega * omega, -omega * self.damping);
        let j = self.rotary * omega * omega;
        // Free-rail poles: EI z^2 - (J + m EI/K) z - m (1 - J/K) = 0, z = q^2.
        let p = -(j / ei + m * g);
        let q = -m * (1.0 - g * j) / ei;
        let [z1, z2] = roots_of_quadratic(p, q);
        let a1 = (1.0 + g * (ei * z1 - j)) / (ei * (z1 - z2));
        let a2 = (1.0 + g * (ei * z2 - j)) / (ei * (z2 - z1));
        let e = ei * (k * k) - j;
        let d_k = e * (k * k) / (1.0 + g * e) - m;
        let pole = |a: C64, z: C64| {
            let mut beta = csqrt(z);
            if beta.im < 0.0 || (beta.im == 0.0 && beta.re > 0.0) {
                beta = -beta;
            }
            let i = C64::new(0.0, 1.0);
            let aa = i * (beta - k);
            let bb = i * (beta + k);
            // exp(i beta l) once; exp(a l) and exp(b l) are it times exp(-/+ i k l), |.| <= 1.
            let u = (i * beta * l).exp();
            let exp_al = u * phase_kl.conj();
            let exp_bl = u * phase_kl;
            Pole {
                c: a * i / (2.0 * beta),
                a: aa,
                b: bb,
                r_minus: r_given(aa * l, exp_al),
                r_plus: r_given(bb * l, exp_bl),
                exp_bl,
                e1_bl: e1_given(bb * l, exp_bl),
            }
        };
        let poles = [pole(a1, z1), pole(a2, z2)];
        let delta = self.support.dynamic_stiffness(omega);
        let delta_l = delta / l;
        let s0: C64 = poles
            .iter()
            .map(|p| p.c * (l * (p.r_minus + p.exp_bl * p.r_plus - p.e1_bl)))
            .sum();
        let w0 = 1.0 / (d_k + delta_l + d_k * delta_l * s0);
        Wave {
            k,
            spacing: l,
            w0,
            head: 1.0 + delta_l * s0,
            delta_l,
            seat: self.support.transmissibility(omega),
            poles,
            conj: false,
        }
    }
}

impl Wave {
    fn fix(&self, z: C64) -> C64 {
        if self.conj {
            z.conj()
        } else {
            z
        }
    }

    /// `Q(x) = S'(x) exp(-i k x)` for `0 <= x <= l`.
    fn q(&self, x: f64) -> C64 {
        let l = self.spacing;
        self.poles
            .iter()
            .map(|p| {
                let ea = (p.a * x).exp();
                let eb = (p.b * (l - x)).exp();
                p.c * (l * (ea * p.r_minus + eb * p.r_plus)
                    - (x * e1_given(p.a * x, ea) + (l - x) * e1_given(p.b * (l - x), eb)))
            })
            .sum()
    }

    /// `G(x) exp(-i k x)` for `0 <= x <= l` (unconjugated); `G(0) = w0` exactly.
    fn raw_under(&self, x: f64) -> C64 {
        if x == 0.0 {
            self.w0
        } else {
            self.w0 * (self.head - self.delta_l * self.q(x))
        }
    }

    /// `G(x; k, w) exp(-i k x)` for `0 <= x <= l` of the load's own `(k, w)` (conjugated
    /// when the wave was computed at `(-k, -w)`): the rail is `exp(i k x)` times it.
    fn rail_in_bay(&self, x: f64) -> C64 {
        self.fix(self.raw_under(x))
    }

    /// The seat of sleeper 0 [m/N]; sleeper `n`'s is `exp(i k n l)` times it.
    fn seat_of_sleeper_0(&self) -> C64 {
        self.fix(self.seat * self.w0)
    }

    /// The rail `G(x)` at any `x` [m] (per unit load amplitude, [m/N]).
    fn rail(&self, x: f64) -> C64 {
        let l = self.spacing;
        let n = (x / l).floor();
        let xi = (x - n * l).clamp(0.0, l);
        // The wave was computed at k (conjugated later if needed): G(x) = exp(i k x) raw(xi)
        // with the Bloch phase exp(i k n l) exp(i k xi) = exp(i k x).
        let phase = C64::from_polar(1.0, self.k * (n * l + xi));
        self.fix(phase * self.raw_under(xi))
    }

    /// The seat of sleeper `n` [m/N].
    fn seat(&self, n: i64) -> C64 {
        let phase = C64::from_polar(1.0, self.k * n as f64 * self.spacing);
        self.fix(self.seat * self.w0 * phase)
    }

    /// `G(x) exp(-i k x)` at `x_i = i l / (count - 1)`, i = 0..count, added with `weight` into
    /// `out` (the under-load integrand over one bay).
    /// `q` and `eb_table` are scratch of `out.len()` points (the hot loop allocates nothing).
    fn add_under_row(&self, weight: f64, out: &mut [C64], q: &mut [C64], eb_table: &mut [C64]) {
        let count = out.len();
        let l = self.spacing;
        let h = l / (count - 1) as f64;
        // Q at every x by recurrences of exp(a x) and exp(b (l - x)).
        q.iter_mut().for_each(|z| *z = C64::new(0.0, 0.0));
        for p in &self.poles {
            let step_a = (p.a * h).exp();
            let step_b = (p.b * h).exp();
            let small_a = (p.a * l).norm() < 0.05;
            let small_b = (p.b * l).norm() < 0.05;
            let mut ea = C64::new(1.0, 0.0);
            // exp(b (l - x_i)) from the far end (Re b <= 0: the recurrence only shrinks).
            let mut eb = C64::new(1.0, 0.0);
            for i in (0..count).rev() {
                eb_table[i] = eb;
                eb *= step_b;
            }
            for (i, qi) in q.iter_mut().enumerate() {
                let x = i as f64 * h;
                let eb = eb_table[i];
                let fa = if small_a {
                    x * e1(p.a * x)
                } else {
                    (ea - 1.0) / p.a
                };
                let fb = if small_b {
                    (l - x) * e1(p.b * (l - x))
                } else {
                    (eb - 1.0) / p.b
                };
                *qi += p.c * (l * (ea * p.r_minus + eb * p.r_plus) - (fa + fb));
                ea *= step_a;
            }
        }
        for (o, qi) in out.iter_mut().zip(q.iter()) {
            *o += self.fix(self.w0 * (self.head - self.delta_l * qi)) * weight;
        }
    }
}

/// The moving-load solver of a track (one rail or two).
#[derive(Debug, Clone)]
pub struct MovingSolver {
    families: Vec<Family>,
    spacing: f64,
    timoshenko: bool,
    rails: Rails,
    load_rails: RailLoad,
}

impl MovingSolver {
    /// The solver of `track` with the track's default load (one rail: the half-track's
    /// symmetric load; two rails: the left rail).
    pub fn new(track: &Track) -> Result<Self> {
        let load = match track.rails {
            Rails::One => RailLoad::Both,
            Rails::Two => RailLoad::Left,
        };
        Self::with_load(track, load)
    }

    /// The solver of `track` for a force `load` (`Left` needs two rails). Refuses a pad law
    /// known only in a band (a table: the moving load needs every frequency) and a track
    /// without any damping (the steady state of an undamped track is not finite at every
    /// speed).
    pub fn with_load(track: &Track, load: RailLoad) -> Result<Self> {
        track.validate()?;
        track.pad.require_point("the moving-load solver")?;
        if track.rails == Rails::One && load == RailLoad::Left {
            return Err(Error::invalid(
                "rail",
                load.as_str(),
                "a one-rail track (the half-track model) carries the same force on both \
                 rails only; a force on one rail needs [track] rails = 2",
            ));
        }
        if let PadLaw::Table(_) = track.pad.law {
            return Err(Error::invalid(
                "pad.model",
                "table",
                "the moving-load solver needs the pad's stiffness at every frequency (the \
                 load's wavenumbers reach tens of kHz); a measured table is known in its band \
                 only: fit a maxwell or fractional-zener law to it",
            ));
        }
        let weights = FamilyWeights::of_load(load);
        let mut families = Vec::new();
        for f in track.families() {
            let weight = match f.motion {
                Motion::Single | Motion::Symmetric => weights.symmetric,
                Motion::Antisymmetric => weights.antisymmetric,
            };
            if weight != 0.0 {
                families.push(Family::new(weight, &f.problem));
            }
        }
        if track.rails == Rails::Two && weights.antisymmetric != 0.0 && families.len() < 2 {
            return Err(Error::MissingParameter {
                key: "sleeper.rotational_inertia".into(),
                allowed: "the antisymmetric motion of a two-rail track needs the roll data of the sleeper".into(),
            });
        }
        let probe = TWO_PI * 100.0;
        let lossless = track.rail.damping_per_length == 0.0
            && track.rail.loss_factor == 0.0
            && families
                .iter()
                .all(|f| f.support.dynamic_stiffness(probe).im == 0.0);
        if lossless {
            return Err(Error::invalid(
                "rail.damping_per_length",
                0.0,
                "the track has no damping at all (rail, pad, ballast): the steady state of a \
                 moving load on an undamped track is not finite at every speed (resonance at \
                 the critical speed); give some damping",
            ));
        }
        Ok(MovingSolver {
            families,
            spacing: track.sleeper_spacing(),
            timoshenko: track.rail.shear_stiffness().is_some(),
            rails: track.rails,
            load_rails: load,
        })
    }

    /// Sleeper spacing `l` [m].
    pub fn spacing(&self) -> f64 {
        self.spacing
    }

    /// True for a Timoshenko rail.
    pub fn is_timoshenko(&self) -> bool {
        self.timoshenko
    }

    /// One rail or two.
    pub fn rails(&self) -> Rails {
        self.rails
    }

    /// The rails the force acts on.
    pub fn load_rails(&self) -> RailLoad {
        self.load_rails
    }

    fn richardson_order(&self) -> u32 {
        if self.timoshenko {
            1
        } else {
            3
        }
    }

    /// The offset `a` of the grid `k_j = (j - N/2 + a) dk` that keeps `w = W - k v` away from 0.
    fn grid_offset(omega: f64, speed: f64, dk: f64) -> f64 {
        let target = omega / speed / dk; // k / dk where w = 0
        let mut a = 0.5;
        for _ in 0..8 {
            let frac = (target - a).rem_euclid(1.0);
            if frac.min(1.0 - frac) > 1e-3 {
                break;
            }
            a += 0.125;
        }
        a
    }

    /// The complex rail receptance `G(x; k, W - k v)` and seat of sleeper `sleeper` of every
    /// family, weighted, at one `k` (a check of the Bloch wave against other formulas).
    pub fn bloch_wave(&self, k: f64, omega: f64, x: f64, sleeper: i64) -> (C64, C64) {
        self.families
            .iter()
            .fold((C64::new(0.0, 0.0), C64::new(0.0, 0.0)), |(r, s), f| {
                let w = f.wave(k, omega);
                (r + w.rail(x) * f.weight, s + w.seat(sleeper) * f.weight)
            })
    }

    /// The rail at `observation_x` [m] and the seat of the sleeper nearest it while the load
    /// is at `x_L = from + i step`, `i = 0..count` [m] (`count >= 2`, `step > 0`).
    pub fn history(
        &self,
        load: &MovingLoad,
        observation_x: f64,
        from: f64,
        step: f64,
        count: usize,
        quadrature: &Quadrature,
    ) -> Result<MovingHistory> {
        let (amplitudes, mut report, sleeper) =
            self.history_amplitudes(load, observation_x, from, step, count, quadrature)?;
        let v = load.speed;
        let omega = load.omega();
        let positions: Vec<f64> = (0..count).map(|i| from + i as f64 * step).collect();
        let real = |z: &[C64]| -> Vec<f64> {
            z.iter()
                .zip(&positions)
                .map(|(a, &x)| (a * C64::from_polar(load.force, omega * x / v)).re)
                .collect()
        };
        let rail = real(&amplitudes.rail);
        let seat = real(&amplitudes.sleeper);
        let plain_rail = real(&amplitudes.plain_rail);
        let plain_seat = real(&amplitudes.plain_sleeper);
        report.error_estimate_m = rail
            .iter()
            .zip(&plain_rail)
            .chain(seat.iter().zip(&plain_seat))
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        Ok(MovingHistory {
            load: *load,
            observation_x,
            sleeper_index: sleeper,
            time: positions.iter().map(|x| x / v).collect(),
            load_position: positions,
            rail,
            sleeper: seat,
            quadrature: report,
        })
    }

    /// The complex amplitudes `A` (per unit force, `w = Re[F exp(i W t) A]`) of the rail at
    /// `observation_x` and of the seat of the nearest sleeper at `x_L = from + i step`: the
    /// Richardson-extrapolated and the plain sums, the quadrature and the sleeper index.
    pub fn history_amplitudes(
        &self,
        load: &MovingLoad,
        observation_x: f64,
        from: f64,
        step: f64,
        count: usize,
        quadrature: &Quadrature,
    ) -> Result<(Amplitudes, QuadratureReport, i64)> {
        self.amplitudes_on_grid(load, observation_x, from, step, count, quadrature, true)
    }

    /// [`MovingSolver::history_amplitudes`]; `use_symmetry`: a constant load's integrand is
    /// evaluated on the half `k < 0` of the grid only (false: on all of it, for the test that
    /// the two agree).
    #[allow(clippy::too_many_arguments)]
    fn amplitudes_on_grid(
        &self,
        load: &MovingLoad,
        observation_x: f64,
        from: f64,
        step: f64,
        count: usize,
        quadrature: &Quadrature,
        use_symmetry: bool,
    ) -> Result<(Amplitudes, QuadratureReport, i64)> {
        load.validate()?;
        quadrature.validate()?;
        check_position("observation position", observation_x)?;
        check_position("from", from)?;
        check_range_step(step)?;
        if !(2..=MAX_POSITIONS).contains(&count) {
            return Err(Error::invalid(
                "step",
                step,
                &format!("gives {count} load positions; between 2 and {MAX_POSITIONS} are allowed"),
            ));
        }
        let to = from + step * (count - 1) as f64;
        check_position("to", to)?;
        // delta = step / r with r even, delta <= pi / K; N delta >= L + 2 max|x_L - x|.
        let r = 2
            * ((step * quadrature.max_wavenumber / std::f64::consts::PI / 2.0).ceil() as usize)
                .max(1);
        let delta = step / r as f64;
        let reach = (from - observation_x).abs().max((to - observation_x).abs());
        let needed = (quadrature.window_m + 2.0 * reach) / delta;
        if !(needed.is_finite() && needed <= MAX_FFT_POINTS as f64) {
            return Err(Error::invalid(
                "step",
                step,
                &format!(
                    "with the range {from}..{to} m around x = {observation_x} m needs an FFT of \
                     {needed:.3e} points (at most {MAX_FFT_POINTS}): use a shorter range or a \
                     coarser step"
                ),
            ));
        }
        let n = (needed.ceil() as usize).next_power_of_two().max(16);
        let window = n as f64 * delta;
        let dk = TWO_PI / window;
        let omega = load.omega();
        let v = load.speed;
        let a = Self::grid_offset(omega, v, dk);
        let sleeper = nearest_sleeper(observation_x, self.spacing);
        let half = n / 2;
        let quarter = n / 4;
        let l = self.spacing;
        // The observation point in its bay, x = bay l + xi: G(x) = exp(i k x) G(xi) exp(-i k xi).
        let bay = (observation_x / l).floor();
        let xi = (observation_x - bay * l).clamp(0.0, l);
        // A constant load: the integrand at -k is the conjugate of the one at k
        // (G(x; -k, -w) = conj G(x; k, w) with w = -k v, and the grid is symmetric for
        // a = 1/2), so only k < 0 is evaluated and the amplitudes are real.
        let symmetric = use_symmetry && omega == 0.0 && a == 0.5;
        let evaluated = if symmetric { half } else { n };
        let scale = dk / TWO_PI;
        // Phases walked along the grid by multiplication, restarted every PHASE_RUN points:
        // exp(i k l) (the Bloch phase), exp(i k (x - x_0)) (rail), exp(i k (n l - x_0)) (seat).
        let walks = [l, observation_x - from, sleeper as f64 * l - from];
        let steps = walks.map(|s| C64::from_polar(1.0, dk * s));
        let mut rail = vec![C64::new(0.0, 0.0); n];
        let mut seat = vec![C64::new(0.0, 0.0); n];
        rail[..evaluated]
            .par_chunks_mut(PHASE_RUN)
            .zip(seat[..evaluated].par_chunks_mut(PHASE_RUN))
            .enumerate()
            .with_min_len(8)
            .for_each(|(c, (rail, seat))| {
                let j0 = c * PHASE_RUN;
                let k0 = (j0 as f64 - half as f64 + a) * dk;
                let mut phases = walks.map(|s| C64::from_polar(1.0, k0 * s));
                for (i, (r, s)) in rail.iter_mut().zip(seat.iter_mut()).enumerate() {
                    let k = ((j0 + i) as f64 - half as f64 + a) * dk;
                    let (mut rr, mut ss) = (C64::new(0.0, 0.0), C64::new(0.0, 0.0));
                    for f in &self.families {
                        let wave = f.wave_phased(k, omega - k * v, phases[0]);
                        rr += wave.rail_in_bay(xi) * f.weight;
                        ss += wave.seat_of_sleeper_0() * f.weight;
                    }
                    *r = rr * phases[1] * scale;
                    *s = ss * phases[2] * scale;
                    for (p, st) in phases.iter_mut().zip(&steps) {
                        *p *= st;
                    }
                }
            });
        let mut planner = FftPlanner::<f64>::new();
        let fine_fft = planner.plan_fft_forward(n);
        let coarse_fft = planner.plan_fft_forward(half);
        let order = self.richardson_order();
        let weight = 2f64.powi(order as i32);
        let mut amplitudes = Amplitudes {
            rail: Vec::with_capacity(count),
            sleeper: Vec::with_capacity(count),
            plain_rail: Vec::with_capacity(count),
            plain_sleeper: Vec::with_capacity(count),
        };
        // k_j = (j - n/2 + a) dk: the phase exp(i (n/2 - a) dk x_p) of the FFT at x_p = p delta
        // (fine grid) and exp(i (n/4 - a) dk x_p) at index p/2 of the coarse one. As
        // dk delta = 2 pi / n, the angle is 2 pi ((n/2 - a) p mod n) / n, reduced exactly (a is
        // a multiple of 1/8, so (n/2 - a) p is exact): the unreduced angle reaches 1e5 rad and
        // would carry 1e-11 rad of rounding.
        let turn = |shift: usize, p: usize| {
            let t = ((shift as f64 - a) * p as f64).rem_euclid(n as f64);
            C64::from_polar(1.0, TWO_PI * (t / n as f64))
        };
        let fine_phase = |p: usize| turn(half, p);
        let coarse_phase = |p: usize| turn(quarter, p);
        let mut push = |f_r: C64, f_s: C64, c_r: C64, c_s: C64| {
            amplitudes.rail.push((f_r * weight - c_r) / (weight - 1.0));
            amplitudes
                .sleeper
                .push((f_s * weight - c_s) / (weight - 1.0));
            amplitudes.plain_rail.push(f_r);
            amplitudes.plain_sleeper.push(f_s);
        };
        if symmetric {
            // Both transforms are real (after their phase): one FFT of rail + i seat.
            for j in 0..half {
                rail[n - 1 - j] = rail[j].conj();
                seat[n - 1 - j] = seat[j].conj();
            }
            for (r, s) in rail.iter_mut().zip(&seat) {
                *r += C64::new(-s.im, s.re);
            }
            drop(seat);
            let mut coarse = rail[quarter..quarter + half].to_vec();
            rayon::join(
                || fine_fft.process(&mut rail),
                || coarse_fft.process(&mut coarse),
            );
            for i in 0..count {
                let p = i * r; // index on the fine grid; p / 2 on the coarse one
                let f = rail[p] * fine_phase(p);
                let c = coarse[p / 2] * coarse_phase(p);
                push(f.re.into(), f.im.into(), c.re.into(), c.im.into());
            }
        } else {
            let mut coarse_rail = rail[quarter..quarter + half].to_vec();
            let mut coarse_seat = seat[quarter..quarter + half].to_vec();
            rayon::join(
                || {
                    fine_fft.process(&mut rail);
                    coarse_fft.process(&mut coarse_rail);
                },
                || {
                    fine_fft.process(&mut seat);
                    coarse_fft.process(&mut coarse_seat);
                },
            );
            for i in 0..count {
                let p = i * r;
                let (fp, cp) = (fine_phase(p), coarse_phase(p));
                push(
                    rail[p] * fp,
                    seat[p] * fp,
                    coarse_rail[p / 2] * cp,
                    coarse_seat[p / 2] * cp,
                );
            }
        }
        let report = QuadratureReport {
            window_m: window,
            wavenumber_step: dk,
            max_wavenumber: half as f64 * dk,
            points: n,
            richardson_order: order,
            error_estimate_m: 0.0,
        };
        Ok((amplitudes, report, sleeper))
    }

    /// The rail deflection under the load at `count` positions from 0 to `l` (inclusive).
    pub fn under_load(
        &self,
        load: &MovingLoad,
        count: usize,
        quadrature: &Quadrature,
    ) -> Result<UnderLoad> {
        load.validate()?;
        quadrature.validate()?;
        if !(3..=10_000).contains(&count) {
            return Err(Error::invalid(
                "under-load points",
                count,
                "must be between 3 and 10000",
            ));
        }
        let (sums, report) = self.under_load_sums(load, count, quadrature);
        let v = load.speed;
        let omega = load.omega();
        let positions: Vec<f64> = (0..count)
            .map(|i| i as f64 * self.spacing / (count - 1) as f64)
            .collect();
        let rail = positions
            .iter()
            .zip(&sums)
            .map(|(&x, z)| (z * C64::from_polar(load.force, omega * x / v)).re)
            .collect();
        Ok(UnderLoad {
            load_position: positions,
            rail,
            quadrature: report,
        })
    }

    /// The complex under-load amplitudes (per unit force) over one bay, Richardson-extrapolated.
    fn under_load_sums(
        &self,
        load: &MovingLoad,
        count: usize,
        quadrature: &Quadrature,
    ) -> (Vec<C64>, QuadratureReport) {
        self.under_load_sums_with(load, count, quadrature, true)
    }

    /// [`MovingSolver::under_load_sums`]; `use_symmetry` false: a constant load's integrand
    /// on the whole grid (for the test that the two agree).
    fn under_load_sums_with(
        &self,
        load: &MovingLoad,
        count: usize,
        quadrature: &Quadrature,
        use_symmetry: bool,
    ) -> (Vec<C64>, QuadratureReport) {
        let dk = TWO_PI / quadrature.window_m;
        let half_points = (quadrature.max_wavenumber / dk).ceil() as usize; // points with k > 0
        let quarter = half_points.div_ceil(2);
        let omega = load.omega();
        let v = load.speed;
        let a = Self::grid_offset(omega, v, dk);
        // k_j = (j - half_points + a) dk, j = 0 .. 2 half_points; the coarse sum keeps
        // j in [half_points - quarter, half_points + quarter).
        let total = 2 * half_points;
        // A constant load: the integrand at -k is the conjugate of the one at k (the grid is
        // symmetric for a = 1/2, and so is the coarse range): the sums are twice the real
        // part of those over k < 0.
        let symmetric = use_symmetry && omega == 0.0 && a == 0.5;
        let evaluated = if symmetric { half_points } else { total };
        let chunk = 256;
        let partial: Vec<(Vec<C64>, Vec<C64>)> = (0..evaluated.div_ceil(chunk))
            .into_par_iter()
            .map(|c| {
                let zero = C64::new(0.0, 0.0);
                let mut fine = vec![zero; count];
                let mut coarse = vec![zero; count];
                let mut row = vec![zero; count];
                let (mut q, mut eb) = (vec![zero; count], vec![zero; count]);
                for j in c * chunk..((c + 1) * chunk).min(evaluated) {
                    let k = (j as f64 - half_points as f64 + a) * dk;
                    row.iter_mut().for_each(|z| *z = zero);
                    for f in &self.families {
                        f.wave(k, omega - k * v)
                            .add_under_row(f.weight, &mut row, &mut q, &mut eb);
                    }
                    let in_coarse = j + quarter >= half_points && j < half_points + quarter;
                    for i in 0..count {
                        fine[i] += row[i];
                        if in_coarse {
                            coarse[i] += row[i];
                        }
                    }
                }
                (fine, coarse)
            })
            .collect();
        let mut fine = vec![C64::new(0.0, 0.0); count];
        let mut coarse = vec![C64::new(0.0, 0.0); count];
        for (f, c) in &partial {
            for i in 0..count {
                fine[i] += f[i];
                coarse[i] += c[i];
            }
        }
        if symmetric {
            for z in fine.iter_mut().chain(coarse.iter_mut()) {
                *z = C64::new(2.0 * z.re, 0.0);
            }
        }
        let order = self.richardson_order();
        let weight = 2f64.powi(order as i32);
        let scale = dk / TWO_PI;
        let mut error = 0.0f64;
        let sums = fine
            .iter()
            .zip(&coarse)
            .map(|(f, c)| {
                let e = (f * weight - c) / (weight - 1.0) * scale;
                error = error.max((e - f * scale).norm());
                e
            })
            .collect();
        (
            sums,
            QuadratureReport {
                window_m: quadrature.window_m,
                wavenumber_step: dk,
                max_wavenumber: half_points as f64 * dk,
                points: total,
                richardson_order: order,
                error_estimate_m: error,
            },
        )
    }

    /// Largest deflection under a constant unit load over one bay at `speed` [m/N] (the bay
    /// sampled at `count` points, the peak refined by a parabola through the largest three).
    fn max_under_load(&self, speed: f64, count: usize, quadrature: &Quadrature) -> f64 {
        let (sums, _) = self.under_load_sums(&MovingLoad::constant(1.0, speed), count, quadrature);
        let u: Vec<f64> = sums.iter().map(|z| z.re).collect();
        parabolic_max_periodic(&u[..count - 1])
    }

    /// The critical-speed scan: the largest deflection under a constant `force` [N] over one
    /// bay for each of `speeds` [m/s] (in parallel, deterministic), and the speed of the
    /// largest, refined to 0.1 m/s by golden-section search around the scan's peak.
    pub fn critical_speed(
        &self,
        force: f64,
        speeds: &[f64],
        quadrature: &Quadrature,
    ) -> Result<CriticalSpeedScan> {
        quadrature.validate()?;
        if !force.is_finite() || force == 0.0 {
            return Err(Error::invalid(
                "force",
                force,
                "must be a finite, non-zero force [N]",
            ));
        }
        if speeds.len() < 3 {
            return Err(Error::invalid(
                "step",
                speeds.len(),
                "the scan needs at least 3 speeds",
            ));
        }
        for &v in speeds {
            check_speed(v)?;
        }
        let count = 25;
        let per_unit: Vec<f64> = speeds
            .par_iter()
            .map(|&v| self.max_under_load(v, count, quadrature))
            .collect();
        let (best, _) =
            per_unit
                .iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |(bi, bv), (i, &u)| {
                    if u > bv {
                        (i, u)
                    } else {
                        (bi, bv)
                    }
                });
        let lo = speeds[best.saturating_sub(1)];
        let hi = speeds[(best + 1).min(speeds.len() - 1)];
        let f = |v: f64| self.max_under_load(v, count, quadrature);
        let (critical, peak) = golden_max(f, lo, hi, 0.05);
        let critical = (critical * 10.0).round() / 10.0;
        let statics = self.static_max_under_load(count)?;
        let (_, report) =
            self.under_load_sums(&MovingLoad::constant(1.0, speeds[best]), count, quadrature);
        Ok(CriticalSpeedScan {
            force,
            speeds: speeds.to_vec(),
            max_rail: per_unit.iter().map(|u| u * force).collect(),
            static_max_rail: statics * force,
            critical_speed: critical,
            critical_max_rail: peak * force,
            peak_at_range_end: best == 0 || best == speeds.len() - 1,
            quadrature: report,
        })
    }

    /// Largest static deflection under a unit load over one bay [m/N], from the exact
    /// receptance at 0 Hz (an independent solver: the wave method).
    pub fn static_max_under_load(&self, count: usize) -> Result<f64> {
        let mut u = vec![0.0; count - 1];
        for (i, ui) in u.iter_mut().enumerate() {
            let x = i as f64 * self.spacing / (count - 1) as f64;
            *ui = self.static_deflection(x, x)?;
        }
        Ok(parabolic_max_periodic(&u))
    }

    /// Static rail deflection at `response_x` under a unit force at `force_x` [m/N] (the
    /// influence line), from the wave method at 0 Hz (`floquet::receptance`).
    pub fn static_deflection(&self, force_x: f64, response_x: f64) -> Result<f64> {
        let mut total = 0.0;
        for f in &self.families {
            let loaded = super::receptance::LoadedTrack::new(&f.problem, 0.0, force_x)?;
            total += f.weight * loaded.rail(response_x).re;
        }
        Ok(total)
    }
}

fn check_range_step(step: f64) -> Result<()> {
    if step.is_finite() && step > 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            "step",
            step,
            "must be a finite step > 0 [m]",
        ))
    }
}

/// The largest of periodic samples, refined by a parabola through the largest and its two
/// neighbours.
fn parabolic_max_periodic(u: &[f64]) -> f64 {
    let n = u.len();
    let (i, &m) = u.iter().enumerate().fold(
        (0, &f64::NEG_INFINITY),
        |a, b| if b.1 > a.1 { b } else { a },
    );
    let left = u[(i + n - 1) % n];
    let right = u[(i + 1) % n];
    let denom = left - 2.0 * m + right;
    if denom < 0.0 {
        m - 0.125 * (right - left).powi(2) / denom
    } else {
        m
    }
}

/// Golden-section search of the maximum of `f` on `[lo, hi]` to `tolerance`: (argmax, max).
fn golden_max(f: impl Fn(f64) -> f64, lo: f64, hi: f64, tolerance: f64) -> (f64, f64) {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut a, mut b) = (lo, hi);
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    while b - a > tolerance {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    let x = 0.5 * (a + b);
    (x, f(x))
}

/// The speeds `from, from + step, ...` up to `to` inclusive [m/s]; errors name the arguments
/// `from_speed`, `to_speed`, `speed_step`.
pub fn speed_grid(from: f64, to: f64, step: f64) -> Result<Vec<f64>> {
    check_speed(from).map_err(|_| {
        Error::invalid(
            "from_speed",
            from,
            "must be a finite speed > 0 and < 1e5 [m/s]",
        )
    })?;
    if !(to.is_finite() && to > from && to < 1e5) {
        return Err(Error::invalid(
            "to_speed",
            to,
            &format!("must be a finite speed above from_speed = {from} m/s and < 1e5"),
        ));
    }
    if !(step.is_finite() && step > 0.0) {
        return Err(Error::invalid(
            "speed_step",
            step,
            "must be a finite step > 0 [m/s]",
        ));
    }
    let count = ((to - from) / step * (1.0 + 1e-12)).floor() as usize + 1;
    if count > 10_000 {
        return Err(Error::invalid(
            "speed_step",
            step,
            &format!("gives {count} speeds; at most 10000 are allowed"),
        ));
    }
    if count < 3 {
        return Err(Error::invalid(
            "speed_step",
            step,
            &format!("gives {count} speeds; the scan needs at least 3"),
        ));
    }
    Ok((0..count).map(|i| from + i as f64 * step).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn free_rail_d(f: &Family, q: f64, omega: f64) -> C64 {
        let loss = C64::new(1.0, f.loss);
        let ei = f.bending * loss;
        let g = C64::new(f.inv_shear, 0.0) / loss;
        let m = C64::new(f.mass * omega * omega, -omega * f.damping);
        let e = ei * (q * q) - f.rotary * omega * omega;
        e * (q * q) / (1.0 + g * e) - m
    }

    /// Points of the complex plane for the helpers' tests: every quadrant, both signs of zero
    /// on the real axis, |z| from 1e-12 to 1e12.
    fn plane() -> Vec<C64> {
        let mut z = vec![
            C64::new(-4.0, 0.0),
            C64::new(-4.0, -0.0),
            C64::new(4.0, 0.0),
            C64::new(0.0, 3.0),
            C64::new(0.0, -3.0),
        ];
        for e in -12..=12 {
            for t in 0..16 {
                z.push(C64::from_polar(
                    10f64.powi(e),
                    0.1 + t as f64 * std::f64::consts::PI / 8.0,
                ));
            }
        }
        z
    }

    /// The algebraic square root against `num_complex`'s polar one (principal branch,
    /// including the cut's two sides), to 4 ulp.
    #[test]
    fn algebraic_square_root_equals_the_polar_one() {
        for z in plane() {
            let (a, b) = (csqrt(z), z.sqrt());
            assert!(
                (a - b).norm() <= 4.0 * f64::EPSILON * b.norm(),
                "{z}: {a} vs {b}"
            );
        }
    }

    /// The quadratic's roots with the algebraic square root against `beam::quadratic_roots`
    /// and against the equation itself (the free rail's poles at 30 Hz and 30 kHz, both
    /// beams).
    #[test]
    fn quadratic_roots_equal_the_cell_solvers_and_solve_the_equation() {
        for track in [Track::paper_table1(), Track::paper_table1_timoshenko()] {
            let f = Family::new(1.0, &track.families()[0].problem);
            for omega in [TWO_PI * 30.0, TWO_PI * 3.0e4] {
                let loss = C64::new(1.0, f.loss);
                let ei = f.bending * loss;
                let g = C64::new(f.inv_shear, 0.0) / loss;
                let m = C64::new(f.mass * omega * omega, -omega * f.damping);
                let j = f.rotary * omega * omega;
                let p = -(j / ei + m * g);
                let q = -m * (1.0 - g * j) / ei;
                let ours = roots_of_quadratic(p, q);
                let theirs = super::super::beam::quadratic_roots(p, q);
                for (a, b) in ours.iter().zip(&theirs) {
                    assert!((a - b).norm() <= 1e-14 * b.norm(), "{a} vs {b}");
                    let residual = a * a + p * a + q;
                    assert!(residual.norm() <= 1e-13 * (a * a).norm().max(q.norm()));
                }
            }
        }
    }

    /// `(exp(z) - 1)/z` and `R(z)` from a given `exp(z)` (and their series below |z| = 1/4)
    /// against the `expm1` forms, for `Re z <= 0`, |z| from 1e-9 to 30, to 1e-14 (`R` from
    /// |z| = 0.02, where the direct `-1/expm1(z) + 1/z` still has 13 digits: 1e-13).
    #[test]
    fn e1_and_r_from_the_exponential_equal_their_expm1_forms() {
        for e in -9..=1 {
            for scale in [1.0, 2.0, 3.0, 5.0] {
                for t in 0..9 {
                    let z = C64::from_polar(
                        scale * 10f64.powi(e),
                        std::f64::consts::FRAC_PI_2 + 0.05 + t as f64 * 0.37,
                    );
                    if z.re > 0.0 {
                        continue;
                    }
                    let direct_e1 = if z.norm() < 1e-8 {
                        C64::new(1.0, 0.0) + z * 0.5
                    } else {
                        expm1(z) / z
                    };
                    let direct_r = -1.0 / expm1(z) + 1.0 / z;
                    let got_e1 = e1_given(z, z.exp());
                    assert!(
                        (got_e1 - direct_e1).norm() <= 1e-14 * direct_e1.norm(),
                        "{z}"
                    );
                    if z.norm() > 0.02 {
                        let got_r = r_given(z, z.exp());
                        assert!((got_r - direct_r).norm() <= 1e-13 * direct_r.norm(), "{z}");
                        assert!(
                            (r_of(z) - direct_r).norm() <= 1e-13 * direct_r.norm(),
                            "{z}"
                        );
                    }
                }
            }
        }
    }

    /// The closed-form Bloch wave against its Fourier series `sum_m c_m exp(i q_m x)`,
    /// `c_m = (delta_m0 - Delta w0 / l) / D(q_m)` (the defining equations, summed directly
    /// over |m| <= 20000; Euler-Bernoulli terms fall like 1/m^4).
    #[test]
    fn bloch_wave_equals_its_fourier_series() {
        let track = Track::paper_table1();
        let solver = MovingSolver::new(&track).unwrap();
        let f = &solver.families[0];
        let l = f.spacing;
        for &(k, omega) in &[(1.3, 500.0), (-0.02, 3.0), (7.9, -2000.0), (40.0, 9000.0)] {
            let wave = f.wave(k, omega);
            let w0 = wave.rail(0.0);
            let delta = if omega >= 0.0 {
                f.support.dynamic_stiffness(omega)
            } else {
                f.support.dynamic_stiffness(-omega).conj()
            };
            let d = |q: f64| {
                if omega >= 0.0 {
                    free_rail_d(f, q, omega)
                } else {
                    free_rail_d(f, q, -omega).conj()
                }
            };
            for &x in &[0.0, 0.17, 0.3, 0.6, 1.45, -0.4] {
                let mut series = C64::new(0.0, 0.0);
                for m in -20000i64..=20000 {
                    let q = k + TWO_PI * m as f64 / l;
                    let c = (if m == 0 { 1.0 } else { 0.0 } - delta * w0 / l) / d(q);
                    series += c * C64::from_polar(1.0, q * x);
                }
                let got = wave.rail(x);
                let err = (got - series).norm() / series.norm();
                assert!(
                    err < 1e-9,
                    "k {k} w {omega} x {x}: {got} vs {series} ({err:e})"
                );
            }
        }
    }
}

#[cfg(test)]
mod limits {
    use super::*;

    /// `2 A(v) - A(2 v)` (per unit force): the `v -> 0` limit of the complex amplitudes of a
    /// history over `x_L = -3 .. 3 m`, free of the `O(v)` terms (the lag of the track's
    /// damping, the Doppler shift) by Richardson extrapolation in the speed.
    fn slow_limit(
        solver: &MovingSolver,
        frequency_hz: f64,
        x: f64,
        quadrature: &Quadrature,
        v: f64,
    ) -> Vec<(f64, C64)> {
        let run = |speed: f64| {
            let load = MovingLoad {
                speed,
                force: 1.0,
                frequency_hz,
            };
            solver
                .history_amplitudes(&load, x, -3.0, 0.05, 121, quadrature)
                .unwrap()
                .0
                .rail
        };
        let (a, b) = (run(v), run(2.0 * v));
        a.iter()
            .zip(&b)
            .enumerate()
            .map(|(i, (p, q))| (-3.0 + 0.05 * i as f64, p * 2.0 - q))
            .collect()
    }

    /// The tracks and the cut-offs K [rad/m] of the limits: Timoshenko's 1/k^2 tail needs a
    /// large K (the Richardson residual falls like 1/K^2).
    fn cases(timoshenko_k: f64) -> [(Track, f64); 2] {
        [
            (Track::paper_table1(), 2000.0),
            (Track::paper_table1_timoshenko(), timoshenko_k),
        ]
    }

    /// v -> 0: the static influence line of the rail above a sleeper and at mid-span, from the
    /// wave method at 0 Hz (`floquet::receptance`, an independent solver), to 1e-8 of its
    /// peak; Euler-Bernoulli and Timoshenko (whose 1/k^2 tail needs K = 32000 rad/m).
    #[test]
    fn slow_load_gives_the_static_influence_line() {
        for (track, k) in cases(32000.0) {
            let solver = MovingSolver::new(&track).unwrap();
            let q = Quadrature {
                window_m: 60.0,
                max_wavenumber: k,
            };
            for x in [0.0, 0.3] {
                let limit = slow_limit(&solver, 0.0, x, &q, 1e-3);
                let statics: Vec<f64> = limit
                    .iter()
                    .map(|(xl, _)| solver.static_deflection(*xl, x).unwrap())
                    .collect();
                let peak = statics.iter().fold(0.0f64, |m, s| m.max(s.abs()));
                let worst = limit
                    .iter()
                    .zip(&statics)
                    .map(|((_, u), s)| (u - s).norm())
                    .fold(0.0f64, f64::max);
                println!("K {k} x {x}: {:.2e} of the peak", worst / peak);
                assert!(worst < 1e-8 * peak, "x = {x}: {:e}", worst / peak);
            }
        }
    }

    /// v -> 0 for a harmonic load (50 and 400 Hz): the complex amplitude is the stationary
    /// transfer receptance with the force at x_L (`TrackReceptance`, the wave method), to 1e-8
    /// of its peak. The speed is 2e-4 m/s: at 1e-3 m/s the second-order Doppler terms of the
    /// Timoshenko tail (k v against W at k ~ 3e4 rad/m) leave 1.1e-8 at 400 Hz.
    #[test]
    fn slow_harmonic_load_gives_the_stationary_receptance() {
        for (track, k) in cases(32000.0) {
            let solver = MovingSolver::new(&track).unwrap();
            let receptance = super::super::TrackReceptance::new(&track).unwrap();
            let q = Quadrature {
                window_m: 60.0,
                max_wavenumber: k,
            };
            for f in [50.0, 400.0] {
                let x = 0.3;
                let limit = slow_limit(&solver, f, x, &q, 2e-4);
                let exact: Vec<C64> = limit
                    .iter()
                    .map(|(xl, _)| receptance.at(f, *xl, x, 0, RailLoad::Both).unwrap().rail)
                    .collect();
                let peak = exact.iter().fold(0.0f64, |m, s| m.max(s.norm()));
                let worst = limit
                    .iter()
                    .zip(&exact)
                    .map(|((_, u), s)| (u - s).norm())
                    .fold(0.0f64, f64::max);
                println!("K {k} f {f}: {:.2e} of the peak", worst / peak);
                assert!(worst < 1e-8 * peak, "f = {f}: {:e}", worst / peak);
            }
        }
    }

    /// A constant load's history from the half `k < 0` of the grid (the integrand at `-k` is
    /// the conjugate of the one at `k`) equals the sum over the whole grid, rail and seat, to
    /// 1e-12 of the peak: Timoshenko at 80 m/s above a sleeper and at mid-span,
    /// Euler-Bernoulli at 450 m/s (above the critical speed, radiating behind the load).
    #[test]
    fn constant_load_history_from_half_the_grid_equals_the_whole_grid() {
        let cases = [
            (Track::paper_table1_timoshenko(), 80.0, 0.0),
            (Track::paper_table1_timoshenko(), 80.0, 0.3),
            (Track::paper_table1(), 450.0, 0.3),
        ];
        for (track, v, x) in cases {
            let solver = MovingSolver::new(&track).unwrap();
            let q = Quadrature::history(solver.is_timoshenko());
            let load = MovingLoad::constant(1.0, v);
            let run = |half: bool| {
                solver
                    .amplitudes_on_grid(&load, x, -6.0, 0.012, 1001, &q, half)
                    .unwrap()
                    .0
            };
            let (half, whole) = (run(true), run(false));
            for (a, b) in [(&half.rail, &whole.rail), (&half.sleeper, &whole.sleeper)] {
                let peak = b.iter().fold(0.0f64, |m, z| m.max(z.norm()));
                let worst = a
                    .iter()
                    .zip(b)
                    .fold(0.0f64, |m, (p, q)| m.max((p - q).norm()));
                assert!(worst < 1e-12 * peak, "v {v} x {x}: {:e}", worst / peak);
            }
        }
    }

    /// The deflection under a constant load over a bay from the half `k < 0` of the grid
    /// equals the sum over the whole grid to 1e-12 of its largest value (Timoshenko at 80 and
    /// 382 m/s, the critical speed; Euler-Bernoulli at 450 m/s).
    #[test]
    fn under_load_from_half_the_grid_equals_the_whole_grid() {
        let cases = [
            (Track::paper_table1_timoshenko(), 80.0),
            (Track::paper_table1_timoshenko(), 382.0),
            (Track::paper_table1(), 450.0),
        ];
        for (track, v) in cases {
            let solver = MovingSolver::new(&track).unwrap();
            let q = Quadrature::under_load(solver.is_timoshenko());
            let load = MovingLoad::constant(1.0, v);
            let (half, _) = solver.under_load_sums_with(&load, 25, &q, true);
            let (whole, _) = solver.under_load_sums_with(&load, 25, &q, false);
            let peak = whole.iter().fold(0.0f64, |m, z| m.max(z.norm()));
            for (a, b) in half.iter().zip(&whole) {
                assert!((a - b).norm() < 1e-12 * peak, "v {v}: {a} vs {b}");
            }
        }
    }

    /// The default quadrature of a history (`Quadrature::history`) against one with the window
    /// and the cut-off 4 times larger, the 80 kN, 80 m/s Table 1 case over x_L = -12 .. 12 m
    /// (the bench's): Timoshenko within 2e-5 of the peak (measured 1.45e-5 / 9.4e-6 above a
    /// sleeper / at mid-span; 1.1e-5 / 1.2e-5 against 8 times larger: the kinks where the
    /// load crosses the next sleepers, which the Richardson step over K and K/2 does not
    /// remove), Euler-Bernoulli within 1e-9 (measured 4.7e-10); and the reported error
    /// estimate (6.7e-5 and 3e-9 of the peak) is above the error.
    #[test]
    fn default_history_quadrature_is_within_its_error_estimate_of_a_refined_one() {
        for (track, tolerance) in [
            (Track::paper_table1_timoshenko(), 2e-5),
            (Track::paper_table1(), 1e-9),
        ] {
            let solver = MovingSolver::new(&track).unwrap();
            let q = Quadrature::history(solver.is_timoshenko());
            let load = MovingLoad::constant(8.0e4, 80.0);
            for x in [0.0, 0.3] {
                let run = |q: &Quadrature| solver.history(&load, x, -12.0, 0.012, 2001, q).unwrap();
                let (coarse, fine) = (run(&q), run(&q.refined(4.0)));
                let peak = fine.rail.iter().fold(0.0f64, |m, u| m.max(u.abs()));
                let worst = coarse
                    .rail
                    .iter()
                    .zip(&fine.rail)
                    .chain(coarse.sleeper.iter().zip(&fine.sleeper))
                    .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
                println!(
                    "x {x}: {:.2e} of the peak, estimate {:.2e}",
                    worst / peak,
                    coarse.quadrature.error_estimate_m / peak
                );
                assert!(worst < tolerance * peak, "x {x}: {:e}", worst / peak);
                assert!(worst < coarse.quadrature.error_estimate_m, "x {x}");
            }
        }
    }

    /// The steady state is periodic in the moving frame: the rail one bay further on, with the
    /// load one bay further on, moves the same (constant load, 120 m/s), to the quadrature's
    /// accuracy.
    #[test]
    fn steady_state_repeats_one_bay_later() {
        let track = Track::paper_table1_timoshenko();
        let solver = MovingSolver::new(&track).unwrap();
        let load = MovingLoad::constant(1.0, 120.0);
        let q = Quadrature::history(true);
        let a = solver.history(&load, 0.1, -2.0, 0.01, 401, &q).unwrap();
        let b = solver.history(&load, 0.7, -1.4, 0.01, 401, &q).unwrap();
        let peak = a.rail.iter().fold(0.0f64, |m, u| m.max(u.abs()));
        for (u, w) in a.rail.iter().zip(&b.rail) {
            assert!((u - w).abs() < 1e-6 * peak, "{u} vs {w}");
        }
    }
}
