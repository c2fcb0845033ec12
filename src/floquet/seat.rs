//! The supported segment of a pad with a width `b` (`pad.width`), solved exactly
//! (`docs/models/physics.md`, "Pads with a width").
//!
//! Over the seat `0 <= x <= b` (local, from its left edge) the rail rests on the pad spread as
//! a distributed foundation `kappa = k_p*(w) / b` per length between the rail and the sleeper,
//! a rigid body moving `u`. With the state `y = [w, phi, M, V]` of [`super::beam`]:
//!
//! ```text
//! y' = A_f y - kappa u e_V,     A_f = A with V' = -(m - kappa) w   (the rail on a foundation)
//! D_s u = kappa int_0^b (w - u) dx                                 (the sleeper on its seat)
//! ```
//!
//! with the seat's dynamic stiffness `D_s = k_b* - w^2 m_s + i w c_b`
//! ([`crate::support::Support::sleeper_on_ballast`]). The first line integrates to
//! `y(x) = E(x) y0 - kappa u G(x) e_V` (`E = exp(A_f x)`, `G = int E`, [`BeamField::integrals`]);
//! the integral of `w` over the seat is `e_w^T (G(b) y0 - kappa u H(b) e_V)` (`H = int G`), so
//! the sleeper's equation gives `u` linear in the state `y0` at the seat's left edge,
//!
//! ```text
//! u = kappa e_w^T G(b) y0 / (D_s + k_p* + kappa^2 e_w^T H(b) e_V)
//! ```
//!
//! and the seat's transfer matrix `S = E(b) - kappa^2 (G(b) e_V)(e_w^T G(b)) / (...)` is a
//! 4x4 matrix again. A unit downward force at `x_F` inside the seat adds `E(x - x_F) j`
//! (`j`: `V` drops by 1 N) for `x >= x_F` and `kappa e_w^T G(b - x_F) j` to the numerator of
//! `u`. A seat that does not move (the antisymmetric family of a sleeper that cannot roll)
//! has `u = 0`: the rail on a foundation to the ground. All in the scaled state of
//! [`super::beam`] (`kappa_s = kappa l^3 / EI` [1/m] where `kappa` multiplies `u` in `V'`).
//!
//! As `b -> 0`, `E(b) -> I + (k_p* l^3 / EI) e_V e_w^T`, `G(b) -> b I`, `H(b) -> 0`, and `S`
//! tends to the point matrix `I + (Delta l^3 / EI) e_V e_w^T` with
//! `Delta = k_p* D_s / (k_p* + D_s)`: the point support.

use num_complex::Complex64 as C64;

use super::beam::{BeamField, Mat4, Vec4};
use crate::track::PeriodicRail;

/// The rail over one seat of width `b` at one frequency, the sleeper eliminated.
#[derive(Debug, Clone)]
pub struct SeatSegment {
    /// Width of the seat `b` [m].
    pub width: f64,
    /// Pad stiffness per length `kappa = k_p* / b` [N/m^2].
    pub per_length: C64,
    /// Scaled foundation `kappa l^3 / EI` [1/m].
    pub scaled_per_length: C64,
    /// Field of the rail on the pad's foundation.
    pub field: BeamField,
    /// `G(b) = int_0^b E(s) ds` (scaled).
    integral: Mat4,
    /// `D_s + k_p* + kappa^2 e_w^T H(b) e_V` [N/m]: the closure of the sleeper's equation;
    /// `None` for a seat that does not move.
    closure: Option<C64>,
    /// The seat's transfer matrix `S` from its left edge to its right edge (scaled).
    pub matrix: Mat4,
    /// Scaled jump of the state across a downward point force of 1 N.
    jump: Vec4,
}

impl SeatSegment {
    /// The seat of `problem` (whose pad has a width `b > 0`) at angular frequency `omega`
    /// [rad/s].
    pub fn new(problem: &PeriodicRail, omega: f64) -> Self {
        let l = problem.spacing;
        let b = problem.support.width();
        let ei = problem.rail.bending_stiffness();
        let per_length = problem.support.pad_per_length(omega);
        let scaled_per_length = per_length * (l * l * l / ei);
        let field = BeamField::on_foundation(&problem.rail, l, omega, per_length);
        let end = field.matrix(b);
        let (integral, second) = field.integrals(b);
        let closure = problem.support.sleeper_on_ballast(omega).map(|seat| {
            seat + problem.support.pad_impedance(omega)
                + per_length * scaled_per_length * second[(0, 3)]
        });
        let mut matrix = end;
        if let Some(closure) = closure {
            // S = E(b) - kappa_s kappa (G e_V)(e_w^T G) / closure.
            let factor = scaled_per_length * per_length / closure;
            for i in 0..4 {
                for k in 0..4 {
                    matrix[(i, k)] -= factor * integral[(i, 3)] * integral[(0, k)];
                }
            }
        }
        let zero = C64::new(0.0, 0.0);
        SeatSegment {
            width: b,
            per_length,
            scaled_per_length,
            field,
            integral,
            closure,
            matrix,
            jump: Vec4::new(zero, zero, zero, C64::new(-l * l * l / ei, 0.0)),
        }
    }

    /// The closure `D_s + k_p* + kappa^2 e_w^T H(b) e_V` [N/m] (1 for a seat that does not
    /// move): `u` has it as denominator, the seat matrix is linear in its inverse (band edges
    /// multiply by it to remove its pole).
    pub fn closure(&self) -> C64 {
        self.closure.unwrap_or(C64::new(1.0, 0.0))
    }

    /// The sleeper's (seat's) displacement `u` [m] for the scaled state `left` at the seat's
    /// left edge, with a unit downward force at `force` [m] from that edge when it lies on the
    /// seat (`0 <= force <= b`); 0 for a seat that does not move.
    pub fn sleeper(&self, left: &Vec4, force: Option<f64>) -> C64 {
        let Some(closure) = self.closure else {
            return C64::new(0.0, 0.0);
        };
        let mut integral_w = C64::new(0.0, 0.0);
        for k in 0..4 {
            integral_w += self.integral[(0, k)] * left[k];
        }
        if let Some(xf) = force {
            let (g, _) = self.field.integrals(self.width - xf);
            integral_w += g[(0, 3)] * self.jump[3];
        }
        self.per_length * integral_w / closure
    }

    /// Scaled rail state at `x` [m] from the seat's left edge (`0 <= x <= b`) for the state
    /// `left` at that edge, the sleeper at `u` [m] and a unit downward force at `force` [m]
    /// (from the edge, on the seat) when given; just right of the force at `x = force`.
    pub fn state(&self, left: &Vec4, u: C64, force: Option<f64>, x: f64) -> Vec4 {
        let mut state = self.field.matrix(x) * left;
        if u != C64::new(0.0, 0.0) {
            let (g, _) = self.field.integrals(x);
            let factor = self.scaled_per_length * u;
            for i in 0..4 {
                state[i] -= factor * g[(i, 3)];
            }
        }
        if let Some(xf) = force {
            if x >= xf {
                state += self.field.matrix(x - xf) * self.jump;
            }
        }
        state
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::Track;

    /// The seat's state at its right edge from `state` equals the seat matrix: the elimination
    /// of the sleeper is the same whether applied as a matrix or step by step.
    #[test]
    fn seat_matrix_equals_the_stepwise_state_with_its_sleeper() {
        for track in [Track::paper_table1(), Track::paper_table1_timoshenko()] {
            let mut track = track;
            track.pad.width = 0.16;
            for f in [0.0, 300.0, 1100.0, 2800.0] {
                let seat = SeatSegment::new(&track.periodic_rail(), 2.0 * std::f64::consts::PI * f);
                let y0 = Vec4::new(
                    C64::new(1.0, 0.2),
                    C64::new(-0.3, 0.1),
                    C64::new(0.5, -0.7),
                    C64::new(0.2, 0.4),
                );
                let u = seat.sleeper(&y0, None);
                let stepwise = seat.state(&y0, u, None, seat.width);
                let err = (stepwise - seat.matrix * y0).norm() / stepwise.norm();
                assert!(err < 1e-12, "f = {f}: {err}");
            }
        }
    }
}
