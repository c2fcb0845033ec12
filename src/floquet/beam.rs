//! Field transfer matrix of a uniform rail segment at one frequency (no support inside).
//!
//! State vector `s = [w, phi, M, V]`: displacement, section rotation (Euler-Bernoulli:
//! `phi = w'`), bending moment `M = EI phi'` and shear force (Timoshenko `V = K (w' - phi)`,
//! Euler-Bernoulli `V = -EI w'''`), `docs/models/physics.md`, "Methods". With time
//! dependence `exp(+i w t)`, `m(w) = mu w^2 - i w eta` (inertia and viscous damping per length)
//! and `J(w) = rho I w^2` (rotary inertia), eq. (2.1) becomes the first-order system
//!
//! ```text
//! w'   = phi + V / K*          (1/K* = 0 for Euler-Bernoulli)
//! phi' = M / EI*
//! M'   = -V - J phi
//! V'   = -m w                  (a downward load F jumps V by -F, a support by +Delta w)
//! ```
//!
//! with `EI* = EI (1 + i eta_r)`, `K* = K (1 + i eta_r)` for a rail loss factor `eta_r`. Its
//! characteristic polynomial is even, `s^4 + p s^2 + q = 0` with `p = J/EI* + m/K*`,
//! `q = m J/(EI* K*) - m/EI*`; with `r1, r2` the roots in `s^2`, the matrix exponential is
//! `exp(A x) = c0 I + c1 A + c2 A^2 + c3 A^3` (Cayley-Hamilton), whose coefficients are divided
//! differences of the entire functions `cosh(sqrt z)` and `sinh(sqrt z)/sqrt z` at
//! `z = r1 x^2, r2 x^2` — evaluated by series where the roots are small (low frequency, the
//! static limit), so the matrix is accurate from 0 Hz up.
//!
//! The state is scaled, `y = [w, l phi, l^2 M / EI, l^3 V / EI]` with `l` the sleeper spacing
//! and `EI` the elastic bending stiffness, so that all entries of the cell matrix are of
//! comparable size.

use nalgebra::{Matrix4, Vector4};
use num_complex::Complex64 as C64;

use crate::track::Rail;

/// 4x4 complex matrix of the scaled state.
pub type Mat4 = Matrix4<C64>;
/// Scaled state vector `[w, l phi, l^2 M / EI, l^3 V / EI]`.
pub type Vec4 = Vector4<C64>;

/// `cosh(sqrt z)`: entire in `z`.
fn cosh_sqrt(z: C64) -> C64 {
    z.sqrt().cosh()
}

/// `sinh(sqrt z) / sqrt z`: entire in `z` (1 at 0).
fn sinhc_sqrt(z: C64) -> C64 {
    if z.norm() < 1e-8 {
        return C64::new(1.0, 0.0) + z / 6.0;
    }
    let r = z.sqrt();
    r.sinh() / r
}

/// Divided differences of an entire function `g(z) = sum coefficients[n] z^n` at `za, zb`:
/// returns `(E0, E1)` with `E0 = (za g(zb) - zb g(za)) / (za - zb)`,
/// `E1 = (g(za) - g(zb)) / (za - zb)`, by series (for `|za|, |zb| <= 1`).
fn divided_differences_series(za: C64, zb: C64, coefficients: &[f64]) -> (C64, C64) {
    // E1[z^n] = h_{n-1}(za, zb); E0[1] = 1, E0[z] = 0, E0[z^n] = -za zb h_{n-2}, where h_k is
    // the complete homogeneous symmetric polynomial of degree k: h_k = zb^k + za h_{k-1}.
    let one = C64::new(1.0, 0.0);
    let mut e0 = C64::new(coefficients[0], 0.0);
    let mut e1 = C64::new(0.0, 0.0);
    let mut h_prev = C64::new(0.0, 0.0); // h_{n-2}
    let mut h = one; // h_{n-1}
    let mut zb_pow = one; // zb^{n-1}
    for (n, &c) in coefficients.iter().enumerate().skip(1) {
        e1 += c * h;
        if n >= 2 {
            e0 -= c * za * zb * h_prev;
        }
        zb_pow *= zb;
        h_prev = h;
        h = zb_pow + za * h;
    }
    (e0, e1)
}

/// `1/(2n)!` and `1/(2n+1)!`, n = 0..20: Taylor coefficients of `cosh(sqrt z)` and
/// `sinh(sqrt z)/sqrt z`.
fn taylor_coefficients() -> ([f64; 20], [f64; 20]) {
    let mut even = [0.0; 20];
    let mut odd = [0.0; 20];
    let mut factorial = 1.0f64;
    for k in 0..40 {
        if k > 0 {
            factorial *= k as f64;
        }
        if k % 2 == 0 {
            even[k / 2] = 1.0 / factorial;
        } else {
            odd[k / 2] = 1.0 / factorial;
        }
    }
    (even, odd)
}

/// Divided differences of `cosh(sqrt z)` and of `sinh(sqrt z)/sqrt z` at `za, zb`:
/// `[(E0, E1) of cosh, (E0, E1) of sinhc]`.
fn field_coefficients(za: C64, zb: C64) -> [(C64, C64); 2] {
    if za.norm().max(zb.norm()) <= 1.0 {
        let (even, odd) = taylor_coefficients();
        [
            divided_differences_series(za, zb, &even),
            divided_differences_series(za, zb, &odd),
        ]
    } else {
        let d = za - zb;
        let direct = |g: fn(C64) -> C64| {
            let (ga, gb) = (g(za), g(zb));
            ((za * gb - zb * ga) / d, (ga - gb) / d)
        };
        [direct(cosh_sqrt), direct(sinhc_sqrt)]
    }
}

/// `(cosh(sqrt z) - 1) / z`: entire in `z` (1/2 at 0); by its series for `|z| < 1`.
fn coshm1c_sqrt(z: C64) -> C64 {
    if z.norm() < 1.0 {
        return series(z, &taylor_tail(2));
    }
    (cosh_sqrt(z) - 1.0) / z
}

/// `(sinh(sqrt z) / sqrt z - 1) / z`: entire in `z` (1/6 at 0); by its series for `|z| < 1`.
fn sinhm1c_sqrt(z: C64) -> C64 {
    if z.norm() < 1.0 {
        return series(z, &taylor_tail(3));
    }
    (sinhc_sqrt(z) - 1.0) / z
}

/// `sinh(sqrt z) / sqrt z` by its series for `|z| < 1`, else directly.
fn sinhc_sqrt_accurate(z: C64) -> C64 {
    if z.norm() < 1.0 {
        return series(z, &taylor_tail(1));
    }
    sinhc_sqrt(z)
}

/// `1/(2n + k)!`, n = 0..20: the Taylor coefficients of `cosh(sqrt z)` (k = 0), `sinh(sqrt
/// z)/sqrt z` (1), `coshm1c` (2) and `sinhm1c` (3).
fn taylor_tail(k: usize) -> [f64; 20] {
    let mut out = [0.0; 20];
    let mut factorial = 1.0f64;
    for n in 1..=(2 * 19 + k) {
        factorial *= n as f64;
        if n >= k && (n - k) % 2 == 0 {
            out[(n - k) / 2] = 1.0 / factorial;
        }
    }
    if k == 0 {
        out[0] = 1.0;
    }
    out
}

/// `sum coefficients[n] z^n` (Horner).
fn series(z: C64, coefficients: &[f64]) -> C64 {
    coefficients
        .iter()
        .rev()
        .fold(C64::new(0.0, 0.0), |acc, &c| acc * z + c)
}

/// Divided differences `(E0, E1)` at `za, zb` of `sinh(sqrt z)/sqrt z`, `coshm1c` and
/// `sinhm1c` (the coefficients of [`BeamField::integrals`]): by series where both are small,
/// else directly from the functions (each accurate at small arguments too).
fn integral_coefficients(za: C64, zb: C64) -> [(C64, C64); 3] {
    if za.norm().max(zb.norm()) <= 1.0 {
        [1, 2, 3].map(|k| divided_differences_series(za, zb, &taylor_tail(k)))
    } else {
        let d = za - zb;
        let direct = |g: fn(C64) -> C64| {
            let (ga, gb) = (g(za), g(zb));
            ((za * gb - zb * ga) / d, (ga - gb) / d)
        };
        [
            direct(sinhc_sqrt_accurate),
            direct(coshm1c_sqrt),
            direct(sinhm1c_sqrt),
        ]
    }
}

/// The rail's first-order system at one angular frequency, in scaled state.
///
/// The scaled system matrix has six non-zero entries,
/// `A = [[0, a, 0, b], [0, 0, c, 0], [0, d, 0, e], [f, 0, 0, 0]]`, so the powers in
/// `exp(A x) = c0 I + c1 A + c2 A^2 + c3 A^3` are written out entry by entry (no dense
/// products in the frequency sweeps).
#[derive(Debug, Clone)]
pub struct BeamField {
    /// `[a, b, c, d, e, f]`: the non-zero entries of the scaled system matrix.
    entries: [C64; 6],
    /// Roots `r1, r2` (in `s^2`) of the characteristic polynomial [1/m^2].
    roots: [C64; 2],
}

impl BeamField {
    /// The system matrix of `rail` at angular frequency `omega` [rad/s], scaled with the
    /// sleeper spacing `spacing` [m].
    pub fn new(rail: &Rail, spacing: f64, omega: f64) -> Self {
        let m = C64::new(
            rail.mass_per_length * omega * omega,
            -omega * rail.damping_per_length,
        );
        Self::with_mass_term(rail, spacing, omega, m)
    }

    /// The system matrix of `rail` resting on a distributed (Winkler) foundation of complex
    /// stiffness `foundation` per length [N/m^2] (to a fixed base), at `omega` [rad/s],
    /// scaled with `spacing` [m]: `V' = -(m - k_f) w`, the foundation term in the
    /// characteristic equation (`docs/models/physics.md`, "Pads with a width"). For a
    /// Timoshenko rail the foundation acts on the deflection `w`.
    pub fn on_foundation(rail: &Rail, spacing: f64, omega: f64, foundation: C64) -> Self {
        let m = C64::new(
            rail.mass_per_length * omega * omega,
            -omega * rail.damping_per_length,
        ) - foundation;
        Self::with_mass_term(rail, spacing, omega, m)
    }

    /// The system matrix with the term `m` [N/m^2] of `V' = -m w` given.
    fn with_mass_term(rail: &Rail, spacing: f64, omega: f64, m: C64) -> Self {
        let ei = rail.bending_stiffness();
        let loss = C64::new(1.0, rail.loss_factor);
        let ei_c = ei * loss;
        let inv_k = rail
            .shear_stiffness()
            .map_or(C64::new(0.0, 0.0), |k| 1.0 / (k * loss));
        let j = rail.rotary_inertia() * omega * omega;
        let l = spacing;
        // A_s[i][j] = A[i][j] S_i / S_j with S = diag(1, l, l^2/EI, l^3/EI).
        let entries = [
            C64::new(1.0 / l, 0.0),     // (0,1): w' = phi
            inv_k * ei / (l * l * l),   // (0,3): w' += V / K*
            ei / (ei_c * l),            // (1,2): phi' = M / EI*
            C64::new(-j * l / ei, 0.0), // (2,1): M' = -J phi
            C64::new(-1.0 / l, 0.0),    // (2,3): M' -= V
            -m * (l * l * l) / ei,      // (3,0): V' = -m w
        ];
        let p = j / ei_c + m * inv_k;
        let q = m * j * inv_k / ei_c - m / ei_c;
        let roots = quadratic_roots(p, q);
        BeamField { entries, roots }
    }

    /// The scaled system matrix `A` itself.
    pub fn system_matrix(&self) -> Mat4 {
        let [a, b, c, d, e, f] = self.entries;
        let z = C64::new(0.0, 0.0);
        Mat4::new(z, a, z, b, z, z, c, z, z, d, z, e, f, z, z, z)
    }

    /// Field transfer matrix `exp(A x)` over a segment of length `x` [m] (scaled state).
    pub fn matrix(&self, x: f64) -> Mat4 {
        let x2 = x * x;
        let [(c0, c2), (c1, c3)] = field_coefficients(self.roots[0] * x2, self.roots[1] * x2);
        let (c1, c2, c3) = (c1 * x, c2 * x2, c3 * x2 * x);
        self.combination(c0, c1, c2, c3)
    }

    /// The integrals of the field matrix over a segment of length `x` [m] (scaled state):
    /// `G(x) = int_0^x exp(A s) ds` [m] and `H(x) = int_0^x G(s) ds` [m^2]. With `Z = A^2`
    /// (whose eigenvalues are the roots `r1, r2`), `G = x sinhc(Z x^2) + x^2 A coshm1c(Z x^2)`
    /// and `H = x^2 coshm1c(Z x^2) + x^3 A sinhm1c(Z x^2)`, where `coshm1c(z) = (cosh sqrt z -
    /// 1) / z` and `sinhm1c(z) = (sinh(sqrt z)/sqrt z - 1) / z` (entire, Taylor coefficients
    /// `1/(2n+2)!` and `1/(2n+3)!`), each a divided difference at `r1 x^2, r2 x^2` as in
    /// [`BeamField::matrix`].
    pub fn integrals(&self, x: f64) -> (Mat4, Mat4) {
        let x2 = x * x;
        let (za, zb) = (self.roots[0] * x2, self.roots[1] * x2);
        let [(s0, s1), (h0, h1), (m0, m1)] = integral_coefficients(za, zb);
        let g = self.combination(s0 * x, h0 * x2, s1 * x2 * x, h1 * x2 * x2);
        let h = self.combination(h0 * x2, m0 * x2 * x, h1 * x2 * x2, m1 * x2 * x2 * x);
        (g, h)
    }

    /// `c0 I + c1 A + c2 A^2 + c3 A^3`, written out entry by entry.
    fn combination(&self, c0: C64, c1: C64, c2: C64, c3: C64) -> Mat4 {
        let [a, b, c, d, e, f] = self.entries;
        let (bf, cd) = (b * f, c * d);
        Mat4::new(
            c0 + c2 * bf,
            c1 * a + c3 * (a * bf + a * cd),
            c2 * a * c,
            c1 * b + c3 * (b * bf + a * c * e),
            c3 * c * e * f,
            c0 + c2 * cd,
            c1 * c + c3 * c * cd,
            c2 * c * e,
            c2 * e * f,
            c1 * d + c3 * (a * e * f + cd * d),
            c0 + c2 * cd,
            c1 * e + c3 * (b * e * f + cd * e),
            c1 * f + c3 * bf * f,
            c2 * a * f,
            c3 * a * c * f,
            c0 + c2 * bf,
        )
    }

    /// Wavenumber roots `s^2` of the rail's characteristic polynomial [1/m^2].
    pub fn roots(&self) -> [C64; 2] {
        self.roots
    }
}

/// Roots of `r^2 + p r + q = 0`, computed without cancellation.
pub(crate) fn quadratic_roots(p: C64, q: C64) -> [C64; 2] {
    let d = (p * p - 4.0 * q).sqrt();
    let big = if (p.conj() * d).re >= 0.0 {
        -(p + d) / 2.0
    } else {
        -(p - d) / 2.0
    };
    if big.norm() == 0.0 {
        [big, big]
    } else {
        [big, q / big]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::Track;

    /// exp(A x) against a plain Taylor series of the matrix exponential (independent
    /// formula), at frequencies where the series path and the direct path are used.
    #[test]
    fn field_matrix_equals_taylor_series_of_exponential() {
        for track in [Track::paper_table1(), Track::paper_table1_timoshenko()] {
            for &f in &[0.0, 0.3, 50.0, 700.0, 3000.0] {
                let field = BeamField::new(&track.rail, 0.6, 2.0 * std::f64::consts::PI * f);
                let x = 0.6;
                let ax = field.system_matrix() * C64::new(x, 0.0);
                // exp by scaling and squaring with a long Taylor series.
                let s = 8;
                let small = ax / C64::new(2f64.powi(s), 0.0);
                let mut term = Mat4::identity();
                let mut sum = Mat4::identity();
                for k in 1..30 {
                    term = term * small / C64::new(k as f64, 0.0);
                    sum += term;
                }
                for _ in 0..s {
                    sum = sum * sum;
                }
                let got = field.matrix(x);
                let err = (got - sum).norm() / sum.norm();
                assert!(err < 1e-12, "f = {f}: relative error {err}");
            }
        }
    }
}
