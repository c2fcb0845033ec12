//! Floquet waves of the cell: multipliers and mode shapes (eigenvectors of the cell matrix).

use num_complex::Complex64 as C64;

use super::beam::{Mat4, Vec4};
use super::cell::Cell;
use crate::error::Result;

/// The four Floquet waves at one frequency: the two that decay towards `+x`
/// (`|z| < 1`, indices 0, 1, least attenuated first) and their partners that decay towards
/// `-x` (`1/z`, indices 2, 3).
#[derive(Debug, Clone)]
pub struct WaveBasis {
    /// The cell.
    pub cell: Cell,
    /// Floquet multipliers `z_j = exp(i lambda_j l)` per cell.
    pub multipliers: [C64; 4],
    /// Scaled state of each wave at the start of cell 0 (unit norm): just left of the support
    /// at `x = 0`, or at the seat's left edge `x = -b/2` for a pad with a width.
    pub states: [Vec4; 4],
}

impl WaveBasis {
    /// Waves of `cell`. Fails where two waves coincide (an undamped band edge), where the
    /// infinite track has no unique harmonic response.
    pub fn new(cell: Cell) -> Result<Self> {
        let [z1, z2] = cell.decaying_multipliers();
        let multipliers = [z1, z2, 1.0 / z1, 1.0 / z2];
        let mut states = [Vec4::zeros(); 4];
        for (state, &z) in states.iter_mut().zip(&multipliers) {
            *state = null_vector(&(cell.transfer - Mat4::identity() * z));
        }
        let basis = WaveBasis {
            cell,
            multipliers,
            states,
        };
        Ok(basis)
    }

    /// Scaled state of wave `j` at local coordinate `xi` in `[0, l)` of cell 0 (just right of
    /// the support at `xi = 0`; for a pad with a width, from the seat's left edge).
    pub fn state_in_cell(&self, j: usize, xi: f64) -> Vec4 {
        if self.cell.seat.is_some() {
            // From the seat's left edge (the cell's start), its sleeper moving with the wave.
            return self.cell.state_at(&self.states[j], xi, None);
        }
        let right_of_support = self.cell.across_support(&self.states[j]);
        if xi == 0.0 {
            right_of_support
        } else {
            self.cell.field.matrix(xi) * right_of_support
        }
    }
}

/// A unit null vector of a rank-3 4x4 matrix: the row of its cofactor matrix of largest norm
/// (the adjugate of a rank-3 matrix is `v u^T` with `B v = 0`).
pub fn null_vector(b: &Mat4) -> Vec4 {
    let mut best = Vec4::zeros();
    let mut best_norm = -1.0;
    for row in 0..4 {
        let mut v = Vec4::zeros();
        for col in 0..4 {
            let sign = if (row + col) % 2 == 0 { 1.0 } else { -1.0 };
            v[col] = minor3(b, row, col) * sign;
        }
        let n = v.norm();
        if n > best_norm {
            best_norm = n;
            best = v;
        }
    }
    if best_norm > 0.0 {
        best / C64::new(best_norm, 0.0)
    } else {
        best
    }
}

/// Determinant of the 3x3 matrix left when row `r` and column `c` are removed.
fn minor3(b: &Mat4, r: usize, c: usize) -> C64 {
    let others = |skip: usize| -> [usize; 3] {
        let mut out = [0; 3];
        let mut n = 0;
        for i in 0..4 {
            if i != skip {
                out[n] = i;
                n += 1;
            }
        }
        out
    };
    let (rows, cols) = (others(r), others(c));
    let m = |i: usize, j: usize| b[(rows[i], cols[j])];
    m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1))
        - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0))
        + m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0))
}
