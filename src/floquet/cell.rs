//! One periodic cell: a support at its left end followed by one span of rail.
//!
//! For a pad with a width `b` ([`crate::pad::Pad::width`]) the cell starts at the left edge of
//! a seat, `x = n l - b/2`: `T = F(l - b) S` with the seat's transfer matrix `S`
//! ([`super::seat`], the sleeper eliminated) followed by the free rail up to the next seat;
//! `T` is still a 4x4 matrix of determinant 1 with pairs `z, 1/z`, and everything below holds
//! unchanged. A pad of width 0 (a point support) takes the point matrix as described next.
//!
//! The cell transfer matrix `T = F(l) P` maps the (scaled) state just left of a support to the
//! state just left of the next one: `P = I + d e_V e_w^T` is the support's point matrix (the
//! shear force jumps by `Delta(w) w`, scaled `d = Delta l^3 / EI`) and `F(l)` the field matrix
//! of the span ([`super::beam`]). `T` has determinant 1 and its eigenvalues come in pairs
//! `z, 1/z`, `z = exp(i lambda l)` (Floquet). Its characteristic polynomial,
//! `z^4 - a z^3 + b z^2 - a z + 1` with `a = tr T` and `b` the sum of its principal 2x2 minors,
//! divided by `z^2` becomes the quadratic in `c = cos(lambda l) = (z + 1/z)/2`
//!
//! ```text
//! c^2 - (a / 2) c + (b - 2) / 4 = 0
//! ```
//!
//! which for an Euler-Bernoulli rail is the paper's (3.11) (see [`super::closed_form`]).
//!
//! Branch choice of `lambda`: of each pair `+-lambda` the crate reports the member with
//! `Im lambda > 0` (the wave that decays towards `+x`, `|z| < 1`), and, when `Im lambda = 0`
//! (an undamped passing band), the member with `Re lambda >= 0`; `Re(lambda) l` lies in
//! `(-pi, pi]`, the first Brillouin zone. The two waves are ordered by attenuation, the least
//! attenuated first.

use num_complex::Complex64 as C64;

use super::beam::{BeamField, Mat4, Vec4};
use super::seat::SeatSegment;
use crate::track::PeriodicRail;

/// `20 log10(e)`: dB per neper.
pub const DB_PER_NEPER: f64 = 8.685_889_638_065_037;

/// Where a force or response point lies: cell index and local coordinate from its support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellPosition {
    /// Index `n` of the cell `[n l, (n + 1) l)`.
    pub cell: i64,
    /// Local coordinate `x - n l` in `[0, l)` [m].
    pub local: f64,
}

impl CellPosition {
    /// The cell position of `x` [m] for sleeper spacing `spacing` [m].
    pub fn of(x: f64, spacing: f64) -> Self {
        let cell = (x / spacing).floor();
        let mut local = x - cell * spacing;
        let mut cell = cell as i64;
        if local >= spacing {
            local -= spacing;
            cell += 1;
        }
        if local < 0.0 || local.abs() < 1e-12 * spacing {
            local = 0.0;
        }
        CellPosition { cell, local }
    }
}

/// The periodic cell of a track at one frequency.
#[derive(Debug, Clone)]
pub struct Cell {
    /// Angular frequency [rad/s].
    pub omega: f64,
    /// Sleeper spacing `l` [m].
    pub spacing: f64,
    /// Elastic bending stiffness `EI` [N m^2] (state scaling).
    pub bending_stiffness: f64,
    /// Numerator and denominator of the support stiffness `Delta(w)` [N^2/m^2, N/m]
    /// ([`crate::support::Support::stiffness_fraction`]).
    pub support_fraction: (C64, C64),
    /// Support dynamic stiffness `Delta(w)` [N/m].
    pub support_stiffness: C64,
    /// Seat (sleeper) displacement per unit rail displacement at a support [-].
    pub transmissibility: C64,
    /// Field of the rail.
    pub field: BeamField,
    /// Field matrix of the free rail over one span, `F(l)` (with a seat of width `b`: from
    /// seat to seat, `F(l - b)`).
    pub span: Mat4,
    /// Cell transfer matrix `T = F(l) P` (with a seat: `F(l - b) S`).
    pub transfer: Mat4,
    /// The seat of a pad with a width, from `x = -b/2` to `b/2` around the sleeper; `None` for
    /// a point support (then `support_stiffness` and `transmissibility` describe the support;
    /// with a seat they are those of the whole pad as a point, not used by the cell).
    pub seat: Option<SeatSegment>,
}

impl Cell {
    /// The cell of the periodic rail `problem` at frequency `frequency_hz` [Hz].
    pub fn new(problem: &PeriodicRail, frequency_hz: f64) -> Self {
        let omega = 2.0 * std::f64::consts::PI * frequency_hz;
        if problem.support.width() != 0.0 {
            return Self::with_seat(problem, omega);
        }
        let spacing = problem.spacing;
        let field = BeamField::new(&problem.rail, spacing, omega);
        let span = field.matrix(spacing);
        let support_fraction = problem.support.stiffness_fraction(omega);
        let support_stiffness = support_fraction.0 / support_fraction.1;
        let transmissibility = problem.support.transmissibility(omega);
        let bending_stiffness = problem.rail.bending_stiffness();
        let d = support_stiffness * spacing.powi(3) / bending_stiffness;
        // T = F (I + d e3 e0^T) = F + d (F e3) e0^T.
        let mut transfer = span;
        for i in 0..4 {
            transfer[(i, 0)] += d * span[(i, 3)];
        }
        Cell {
            omega,
            spacing,
            bending_stiffness,
            support_fraction,
            support_stiffness,
            transmissibility,
            field,
            span,
            transfer,
            seat: None,
        }
    }

    /// The cell of a pad with a width `b > 0`: from a seat's left edge, `T = F(l - b) S`.
    fn with_seat(problem: &PeriodicRail, omega: f64) -> Self {
        let spacing = problem.spacing;
        let seat = SeatSegment::new(problem, omega);
        let field = BeamField::new(&problem.rail, spacing, omega);
        let span = field.matrix(spacing - seat.width);
        let transfer = span * seat.matrix;
        let support_fraction = problem.support.stiffness_fraction(omega);
        Cell {
            omega,
            spacing,
            bending_stiffness: problem.rail.bending_stiffness(),
            support_fraction,
            support_stiffness: support_fraction.0 / support_fraction.1,
            transmissibility: problem.support.transmissibility(omega),
            field,
            span,
            transfer,
            seat: Some(seat),
        }
    }

    /// Where the cell starts relative to its sleeper [m]: 0 for a point support (the state
    /// just left of it), `-b/2` for a seat of width `b` (its left edge).
    pub fn origin(&self) -> f64 {
        self.seat.as_ref().map_or(0.0, |s| -0.5 * s.width)
    }

    /// The cell index and local coordinate (from the cell's start, [`Cell::origin`]) of the
    /// position `x` [m] on the track with sleepers at `x = n l`.
    pub fn position(&self, x: f64) -> CellPosition {
        match &self.seat {
            None => CellPosition::of(x, self.spacing),
            Some(seat) => CellPosition::of(x + 0.5 * seat.width, self.spacing),
        }
    }

    /// Scaled rail state at local coordinate `xi` in `[0, l)` of the cell whose state at its
    /// start is `start`, with a unit downward force at local `force` when given (the state
    /// just right of it at `xi = force`): point support `F(xi) P start`; a seat as in
    /// [`super::seat`], its sleeper moving with the whole seat.
    pub fn state_at(&self, start: &Vec4, xi: f64, force: Option<f64>) -> Vec4 {
        // The force's own field from it to `xi`, when it lies in `(after, xi]`.
        let force_field = |after: f64| match force {
            Some(xf) if xf > after && xi >= xf => {
                Some(self.field.matrix(xi - xf) * self.unit_force_jump())
            }
            _ => None,
        };
        match &self.seat {
            None => {
                let mut state = self.field.matrix(xi) * self.across_support(start);
                if let Some(extra) = force_field(f64::NEG_INFINITY) {
                    state += extra;
                }
                state
            }
            Some(seat) => {
                let b = seat.width;
                let on_seat = force.filter(|&xf| xf <= b);
                let u = seat.sleeper(start, on_seat);
                if xi <= b {
                    return seat.state(start, u, on_seat, xi);
                }
                let mut state = self.field.matrix(xi - b) * seat.state(start, u, on_seat, b);
                if let Some(extra) = force_field(b) {
                    state += extra;
                }
                state
            }
        }
    }

    /// The sleeper's (seat's) displacement [m] of the cell whose state at its start is
    /// `start`, with a unit downward force at local `force` when given: `T(w) w_rail` at a
    /// point support, the seat's `u` with a width.
    pub fn sleeper_at(&self, start: &Vec4, force: Option<f64>) -> C64 {
        match &self.seat {
            None => start[0] * self.transmissibility,
            Some(seat) => seat.sleeper(start, force.filter(|&xf| xf <= seat.width)),
        }
    }

    /// Scaled state at the end of the cell (the start of the next) with a zero state at its
    /// start and a unit downward force at local `force` [m].
    pub fn forced_end(&self, force: f64) -> Vec4 {
        match &self.seat {
            None => self.field.matrix(self.spacing - force) * self.unit_force_jump(),
            Some(seat) => {
                let zero = Vec4::zeros();
                if force <= seat.width {
                    let u = seat.sleeper(&zero, Some(force));
                    self.span * seat.state(&zero, u, Some(force), seat.width)
                } else {
                    self.field.matrix(self.spacing - force) * self.unit_force_jump()
                }
            }
        }
    }

    /// Scaled support stiffness `d = Delta l^3 / EI` [-].
    pub fn scaled_support_stiffness(&self) -> C64 {
        self.support_stiffness * self.spacing.powi(3) / self.bending_stiffness
    }

    /// Applies the support's point matrix to a state just left of it (a point support).
    pub fn across_support(&self, state: &Vec4) -> Vec4 {
        let mut s = *state;
        s[3] += self.scaled_support_stiffness() * state[0];
        s
    }

    /// Scaled jump of the state across a downward point force of 1 N: `V` drops by 1 N.
    pub fn unit_force_jump(&self) -> Vec4 {
        let zero = C64::new(0.0, 0.0);
        Vec4::new(
            zero,
            zero,
            zero,
            C64::new(-self.spacing.powi(3) / self.bending_stiffness, 0.0),
        )
    }

    /// The two roots `c = cos(lambda l)` of the cell's dispersion quadratic.
    pub fn cos_lambda_l(&self) -> [C64; 2] {
        let t = &self.transfer;
        let trace = t.trace();
        let minors = principal_minor_sum(t);
        // c^2 + p c + q = 0 with p = -trace/2, q = (minors - 2)/4.
        super::beam::quadratic_roots(-trace / 2.0, (minors - 2.0) / 4.0)
    }

    /// Floquet multipliers `z = exp(i lambda l)` of the two waves decaying towards `+x`
    /// (`|z| <= 1`), least attenuated first.
    pub fn decaying_multipliers(&self) -> [C64; 2] {
        let c = self.cos_lambda_l();
        let mut z = [multiplier_from_cos(c[0]), multiplier_from_cos(c[1])];
        if z[0].norm() < z[1].norm() {
            z.swap(0, 1);
        }
        z
    }

    /// Propagation constants `lambda` [1/m] of the two waves (branch: see module docs),
    /// least attenuated first.
    pub fn propagation_constants(&self) -> [C64; 2] {
        self.decaying_multipliers()
            .map(|z| lambda_from_multiplier(z, self.spacing))
    }
}

/// Sum of the six principal 2x2 minors of a 4x4 matrix.
pub fn principal_minor_sum(t: &Mat4) -> C64 {
    let mut s = C64::new(0.0, 0.0);
    for i in 0..4 {
        for j in i + 1..4 {
            s += t[(i, i)] * t[(j, j)] - t[(i, j)] * t[(j, i)];
        }
    }
    s
}

/// Of `z = c +- sqrt(c^2 - 1)`, the one with `|z| <= 1` (on the unit circle: `arg z >= 0`),
/// computed without cancellation.
pub fn multiplier_from_cos(c: C64) -> C64 {
    let root = (c * c - 1.0).sqrt();
    let (plus, minus) = (c + root, c - root);
    let big = if plus.norm() >= minus.norm() {
        plus
    } else {
        minus
    };
    let small = 1.0 / big;
    // |small| <= 1 <= |big|; on the unit circle choose the one with arg >= 0.
    if (big.norm() - 1.0).abs() < 1e-12 {
        if small.im >= 0.0 {
            small
        } else {
            big
        }
    } else {
        small
    }
}

/// `lambda = -i ln(z) / l`: `Re(lambda) l = arg z` in `(-pi, pi]`, `Im(lambda) l = -ln|z|`.
pub fn lambda_from_multiplier(z: C64, spacing: f64) -> C64 {
    C64::new(z.arg(), -z.norm().ln()) / spacing
}

/// Decay of a wave along the track [dB/m]: `20 log10(e) |Im lambda|`.
pub fn decay_db_per_m(lambda: C64) -> f64 {
    DB_PER_NEPER * lambda.im.abs()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// det T = 1 and the eigenvalues come in pairs z, 1/z: the characteristic polynomial's
    /// coefficients of z^3 and z are equal (reciprocity of the cell).
    #[test]
    fn cell_matrix_is_unimodular_and_palindromic() {
        use crate::track::Track;
        for track in [Track::paper_table1(), Track::paper_table1_timoshenko()] {
            for &f in &[0.0, 10.0, 200.0, 1000.0, 2500.0] {
                let cell = Cell::new(&track.periodic_rail(), f);
                let det = cell.transfer.determinant();
                assert!((det - 1.0).norm() < 1e-9, "f = {f}: det {det}");
                let inv = cell.transfer.try_inverse().unwrap();
                // The coefficient of z (sum of triple products) equals tr(T^-1) det T.
                let rel = (inv.trace() * det - cell.transfer.trace()).norm()
                    / cell.transfer.trace().norm().max(1.0);
                assert!(rel < 1e-9, "f = {f}: {rel}");
            }
        }
    }
}
