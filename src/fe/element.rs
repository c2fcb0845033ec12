//! Rail beam elements: two nodes, two degrees of freedom per node (deflection `w` [m], positive
//! downward, and section rotation `theta` [rad]), numbered `[w1, theta1, w2, theta2]`.
//!
//! One formulation serves both beam theories: the **interdependent interpolation element** (IIE)
//! of Friedman and Kosmatka (Computers & Structures 47 (1993) 473) and Reddy (1997, "On locking-free
//! shear deformable beam finite elements", CMAME 149, 113). With
//! `Phi = 12 EI / (kappa G A h^2)` and `mu = 1 / (1 + Phi)`, `xi = x / h`:
//!
//! ```text
//! w(x)     = mu [1 - 3xi^2 + 2xi^3 + Phi (1 - xi)]           w1
//!          + mu h [xi - 2xi^2 + xi^3 + Phi/2 (xi - xi^2)]     theta1
//!          + mu [3xi^2 - 2xi^3 + Phi xi]                      w2
//!          + mu h [-xi^2 + xi^3 - Phi/2 (xi - xi^2)]          theta2
//! theta(x) = 6 mu / h (xi^2 - xi) w1 + mu [1 - 4xi + 3xi^2 + Phi (1 - xi)] theta1
//!          - 6 mu / h (xi^2 - xi) w2 + mu [-2xi + 3xi^2 + Phi xi]          theta2
//! ```
//!
//! These are the exact static solutions of a uniform Timoshenko beam, so the stiffness is exact
//! (no shear locking, however large `Phi`), and the shear strain `w' - theta` is constant in the
//! element. For `Phi = 0` they reduce to the Hermite cubics of the Euler-Bernoulli element
//! (`theta = w'`). Stiffness, consistent mass and damping are integrals of these functions:
//!
//! ```text
//! K = int EI theta'^T theta' + kappa G A (w' - theta)^T (w' - theta) dx
//! M = int rho A N_w^T N_w + rho I N_theta^T N_theta dx        (translational + rotary)
//! C = int c(x) N_w^T N_w dx                                   (viscous damping per length)
//! ```
//!
//! computed by Gauss-Legendre quadrature, exact for these polynomial integrands; the closed form
//! of `K` (Reddy 1997, eq. 30) is checked against the quadrature in the tests.

use crate::track::Rail;

/// Cross-section properties of the rail that the element needs, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeamSection {
    /// Bending stiffness `EI` [N m^2].
    pub bending_stiffness: f64,
    /// Shear stiffness `kappa G A` [N]; `None` for an Euler-Bernoulli beam (rigid in shear).
    pub shear_stiffness: Option<f64>,
    /// Mass per unit length `rho A` [kg/m].
    pub mass_per_length: f64,
    /// Rotary inertia per unit length `rho I` [kg m]; 0 for an Euler-Bernoulli beam.
    pub rotary_inertia: f64,
    /// Viscous damping per unit length of the rail [N s/m^2].
    pub damping_per_length: f64,
}

impl BeamSection {
    /// The section of a track's rail.
    pub fn of_rail(rail: &Rail) -> Self {
        BeamSection {
            bending_stiffness: rail.bending_stiffness(),
            shear_stiffness: rail.shear_stiffness(),
            mass_per_length: rail.mass_per_length,
            rotary_inertia: rail.rotary_inertia(),
            damping_per_length: rail.damping_per_length,
        }
    }

    /// Shear parameter `Phi = 12 EI / (kappa G A h^2)` [-] of an element of length `h` [m];
    /// 0 for an Euler-Bernoulli beam.
    pub fn shear_parameter(&self, element_length: f64) -> f64 {
        match self.shear_stiffness {
            None => 0.0,
            Some(shear) => {
                12.0 * self.bending_stiffness / (shear * element_length * element_length)
            }
        }
    }
}

/// A 4x4 element matrix in the DOF order `[w1, theta1, w2, theta2]`.
pub type ElementMatrix = [[f64; 4]; 4];

/// Values of the shape functions at one point of an element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShapeValues {
    /// Deflection shape functions `N_w` [-, m, -, m]: `w(x) = N_w . q`.
    pub deflection: [f64; 4],
    /// Rotation shape functions `N_theta` [1/m, -, 1/m, -]: `theta(x) = N_theta . q`.
    pub rotation: [f64; 4],
    /// Derivative `d theta / dx` of the rotation shape functions [1/m^2, 1/m, 1/m^2, 1/m].
    pub curvature: [f64; 4],
    /// Shear strain shape functions `N_w' - N_theta` [1/m, -, 1/m, -] (constant in the element).
    pub shear_strain: [f64; 4],
}

/// Shape functions of the interdependent interpolation element of length `h` [m] with shear
/// parameter `phi` [-] at the local coordinate `xi = x / h` in [0, 1] (module docs).
pub fn shape_values(h: f64, phi: f64, xi: f64) -> ShapeValues {
    let mu = 1.0 / (1.0 + phi);
    let xi2 = xi * xi;
    let xi3 = xi2 * xi;
    let deflection = [
        mu * (1.0 - 3.0 * xi2 + 2.0 * xi3 + phi * (1.0 - xi)),
        mu * h * (xi - 2.0 * xi2 + xi3 + 0.5 * phi * (xi - xi2)),
        mu * (3.0 * xi2 - 2.0 * xi3 + phi * xi),
        mu * h * (-xi2 + xi3 - 0.5 * phi * (xi - xi2)),
    ];
    // d/dx of the deflection functions.
    let slope = [
        mu / h * (-6.0 * xi + 6.0 * xi2 - phi),
        mu * (1.0 - 4.0 * xi + 3.0 * xi2 + 0.5 * phi * (1.0 - 2.0 * xi)),
        mu / h * (6.0 * xi - 6.0 * xi2 + phi),
        mu * (-2.0 * xi + 3.0 * xi2 - 0.5 * phi * (1.0 - 2.0 * xi)),
    ];
    let rotation = [
        6.0 * mu / h * (xi2 - xi),
        mu * (1.0 - 4.0 * xi + 3.0 * xi2 + phi * (1.0 - xi)),
        -6.0 * mu / h * (xi2 - xi),
        mu * (-2.0 * xi + 3.0 * xi2 + phi * xi),
    ];
    let curvature = [
        6.0 * mu / (h * h) * (2.0 * xi - 1.0),
        mu / h * (-4.0 + 6.0 * xi - phi),
        -6.0 * mu / (h * h) * (2.0 * xi - 1.0),
        mu / h * (-2.0 + 6.0 * xi + phi),
    ];
    let mut shear_strain = [0.0; 4];
    for i in 0..4 {
        shear_strain[i] = slope[i] - rotation[i];
    }
    ShapeValues {
        deflection,
        rotation,
        curvature,
        shear_strain,
    }
}

/// The element's **particular compliance**: the deflection [m/N] at `xi_response` of the
/// element clamped at both nodes (`w = theta = 0`) under a unit downward force at `xi_force`
/// (local coordinates in [0, 1], element length `h` [m]); its Green's function.
///
/// The shape functions are homogeneous solutions (no load inside the element), so a force
/// inside an element is carried by the nodes exactly (the IIE is exact at the nodes) but the
/// deflection between them is `N(x)^T q` **plus** this fixed-fixed part. Under the force it
/// is the compliance `c_p(xi)` that the contact point adds in series to the mesh's point
/// compliance `N^T K^-1 N`. With `s = min(xi_r, xi_f)`, `a = max(xi_r, xi_f)` (the function is
/// symmetric) and `Phi = 12 EI / (kappa G A h^2)`:
///
/// ```text
/// G = h^3 s (1 - a) [Phi^2 + Phi (1 + a + 3 a s - 2 a^2 - 2 s^2)
///                    + 4 a^2 s^2 - 6 a^2 s - 2 a s^2 + 6 a s - 2 s^2] / (12 EI (1 + Phi))
/// c_p(xi) = G(xi, xi) = h^3 u [Phi^2 + Phi (1 + u) + 4 u^2] / (12 EI (1 + Phi)),  u = xi (1 - xi)
///         = u h / (kappa G A) + h^3 u^2 (Phi + 4 u) / (12 EI (1 + Phi))
/// ```
///
/// (integration of `EI theta' = M`, `kappa G A (w' - theta) = V` with the four clamped
/// conditions). The first term of `c_p` is the shear deflection, the second the bending part;
/// for `Phi = 0` it is the Euler-Bernoulli `h^3 xi^3 (1 - xi)^3 / (3 EI)`. It vanishes at the
/// nodes. Its slope there is `+-1 / (kappa G A)` (Timoshenko) but 0 for Euler-Bernoulli: without
/// it, a moving contact point on a Timoshenko mesh sees a slope kink of its point compliance at
/// every node.
pub fn particular_compliance(
    section: &BeamSection,
    h: f64,
    xi_response: f64,
    xi_force: f64,
) -> f64 {
    let phi = section.shear_parameter(h);
    let (s, a) = if xi_response <= xi_force {
        (xi_response, xi_force)
    } else {
        (xi_force, xi_response)
    };
    let bracket =
        phi * phi + phi * (1.0 + a + 3.0 * a * s - 2.0 * a * a - 2.0 * s * s) + 4.0 * a * a * s * s
            - 6.0 * a * a * s
            - 2.0 * a * s * s
            + 6.0 * a * s
            - 2.0 * s * s;
    h * h * h * s * (1.0 - a) * bracket / (12.0 * section.bending_stiffness * (1.0 + phi))
}

/// Five-point Gauss-Legendre rule on [0, 1]: (abscissa, weight); exact to polynomial degree 9.
const GAUSS5: [(f64, f64); 5] = {
    const A: f64 = 0.906_179_845_938_664;
    const B: f64 = 0.538_469_310_105_683;
    const WA: f64 = 0.236_926_885_056_189_1;
    const WB: f64 = 0.478_628_670_499_366_5;
    const W0: f64 = 0.568_888_888_888_888_9;
    [
        (0.5 * (1.0 - A), 0.5 * WA),
        (0.5 * (1.0 - B), 0.5 * WB),
        (0.5, 0.5 * W0),
        (0.5 * (1.0 + B), 0.5 * WB),
        (0.5 * (1.0 + A), 0.5 * WA),
    ]
};

/// Adds `factor a a^T` to `matrix`, computing the upper triangle and mirroring it so that the
/// result is exactly (bitwise) symmetric.
fn outer_add(matrix: &mut ElementMatrix, a: &[f64; 4], factor: f64) {
    for i in 0..4 {
        for j in i..4 {
            let value = factor * a[i] * a[j];
            matrix[i][j] += value;
            if j != i {
                matrix[j][i] += value;
            }
        }
    }
}

/// Stiffness, mass and damping of one rail element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElementMatrices {
    /// Stiffness [N/m, N, N m per unit DOF].
    pub stiffness: ElementMatrix,
    /// Consistent mass, translational plus rotary [kg, kg m, kg m^2].
    pub mass: ElementMatrix,
    /// Translational mass shape integral `int N_w^T N_w dx` [m, m^2, m^3]: multiplied by a
    /// mass or damping per length it gives the translational mass or the viscous damping.
    pub translational_shape: ElementMatrix,
}

/// Integrals of an element of length `h` [m] starting at `x0` [m], with the weights
/// `weight(x)` [-] applied to both mass and stiffness (1 gives the plain matrices; the
/// absorbing zone uses its damping profile).
pub fn weighted_element_matrices(
    section: &BeamSection,
    h: f64,
    x0: f64,
    weight: &dyn Fn(f64) -> f64,
) -> ElementMatrices {
    let phi = section.shear_parameter(h);
    let mut stiffness = [[0.0; 4]; 4];
    let mut mass = [[0.0; 4]; 4];
    let mut translational_shape = [[0.0; 4]; 4];
    for &(xi, w) in GAUSS5.iter() {
        let s = shape_values(h, phi, xi);
        let dx = w * h * weight(x0 + xi * h);
        outer_add(&mut stiffness, &s.curvature, section.bending_stiffness * dx);
        if let Some(shear) = section.shear_stiffness {
            outer_add(&mut stiffness, &s.shear_strain, shear * dx);
        }
        outer_add(&mut translational_shape, &s.deflection, dx);
        outer_add(&mut mass, &s.deflection, section.mass_per_length * dx);
        if section.rotary_inertia != 0.0 {
            outer_add(&mut mass, &s.rotation, section.rotary_inertia * dx);
        }
    }
    ElementMatrices {
        stiffness,
        mass,
        translational_shape,
    }
}

/// Stiffness, consistent mass and translational shape integral of a uniform element of
/// length `h` [m].
pub fn element_matrices(section: &BeamSection, h: f64) -> ElementMatrices {
    weighted_element_matrices(section, h, 0.0, &|_| 1.0)
}

/// The shape integrals of a uniform elastic foundation under one rail element of length `h`
/// [m] (a rail seat: the pad spread over the element): `rail = int N_w^T N_w dx` [m, m^2, m^3]
/// and `load = int N_w dx` [m, m^2, m, m^2], with the element's own deflection shape functions
/// (Timoshenko or Euler-Bernoulli, [`shape_values`]), by five-point Gauss-Legendre quadrature
/// (exact: the integrands are polynomials of degree 6).
///
/// A foundation of stiffness `k_f` per length [N/m^2] between the rail and a rigid sleeper of
/// displacement `z` stores `k_f/2 int (w - z)^2 dx`: its stiffness is `k_f rail` on the rail
/// DOFs, `-k_f load` coupling them to `z`, and `k_f h` on `z`. For a pad of stiffness `k_p`
/// [N/m] spread over its width `b = h`, `k_f = k_p / b`; the same with the damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoundationShape {
    /// `int N_w^T N_w dx` over the element [m, m^2, m^3].
    pub rail: ElementMatrix,
    /// `int N_w dx` over the element [m, m^2, m, m^2].
    pub load: [f64; 4],
}

/// The foundation shape integrals of an element of length `h` [m] ([`FoundationShape`]).
pub fn foundation_shape(section: &BeamSection, h: f64) -> FoundationShape {
    let phi = section.shear_parameter(h);
    let mut rail = [[0.0; 4]; 4];
    let mut load = [0.0; 4];
    for &(xi, w) in GAUSS5.iter() {
        let s = shape_values(h, phi, xi);
        outer_add(&mut rail, &s.deflection, w * h);
        for (l, n) in load.iter_mut().zip(&s.deflection) {
            *l += w * h * n;
        }
    }
    FoundationShape { rail, load }
}

/// Closed-form stiffness of the interdependent interpolation element (Reddy 1997, eq. 30;
/// Przemieniecki's exact Timoshenko stiffness): `EI / ((1 + Phi) h^3)` times
/// `[[12, 6h, -12, 6h], [6h, (4 + Phi) h^2, -6h, (2 - Phi) h^2], ...]`.
pub fn closed_form_stiffness(section: &BeamSection, h: f64) -> ElementMatrix {
    let phi = section.shear_parameter(h);
    let f = section.bending_stiffness / ((1.0 + phi) * h * h * h);
    let h2 = h * h;
    [
        [12.0 * f, 6.0 * h * f, -12.0 * f, 6.0 * h * f],
        [
            6.0 * h * f,
            (4.0 + phi) * h2 * f,
            -6.0 * h * f,
            (2.0 - phi) * h2 * f,
        ],
        [-12.0 * f, -6.0 * h * f, 12.0 * f, -6.0 * h * f],
        [
            6.0 * h * f,
            (2.0 - phi) * h2 * f,
            -6.0 * h * f,
            (4.0 + phi) * h2 * f,
        ],
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::track::Track;

    #[test]
    fn quadrature_stiffness_equals_closed_form() {
        for track in [Track::paper_table1(), Track::paper_table1_timoshenko()] {
            let section = BeamSection::of_rail(&track.rail);
            for h in [0.06, 0.3, 2.0] {
                let k = element_matrices(&section, h).stiffness;
                let exact = closed_form_stiffness(&section, h);
                for i in 0..4 {
                    for j in 0..4 {
                        let scale = exact[i][i].abs().max(exact[j][j].abs());
                        assert!((k[i][j] - exact[i][j]).abs() < 1e-12 * scale, "{h} {i} {j}");
                    }
                }
            }
        }
    }

    /// Euler-Bernoulli consistent mass: rho A h / 420 [156, 22h, 54, -13h; ...] (Przemieniecki).
    #[test]
    fn euler_mass_is_the_classic_consistent_mass() {
        let section = BeamSection::of_rail(&Track::paper_table1().rail);
        let h = 0.6;
        let m = element_matrices(&section, h).mass;
        let f = section.mass_per_length * h / 420.0;
        let exact = [
            [156.0, 22.0 * h, 54.0, -13.0 * h],
            [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
            [54.0, 13.0 * h, 156.0, -22.0 * h],
            [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
        ];
        for i in 0..4 {
            for j in 0..4 {
                assert!((m[i][j] - f * exact[i][j]).abs() < 1e-12 * f * 156.0);
            }
        }
    }

    /// A uniform foundation of stiffness `k_f` per length under an Euler-Bernoulli element:
    /// the consistent "mass-like" matrix `k_f h / 420 [156, 22h, 54, -13h; ...]` and the
    /// consistent load vector `k_f [h/2, h^2/12, h/2, -h^2/12]` (Przemieniecki, the Hermite
    /// cubics integrated by hand).
    #[test]
    fn euler_foundation_is_the_classic_consistent_foundation() {
        let section = BeamSection::of_rail(&Track::paper_table1().rail);
        let h = 0.15;
        let f = foundation_shape(&section, h);
        let exact = [
            [156.0, 22.0 * h, 54.0, -13.0 * h],
            [22.0 * h, 4.0 * h * h, 13.0 * h, -3.0 * h * h],
            [54.0, 13.0 * h, 156.0, -22.0 * h],
            [-13.0 * h, -3.0 * h * h, -22.0 * h, 4.0 * h * h],
        ];
        for (i, (row, exact_row)) in f.rail.iter().zip(&exact).enumerate() {
            for (j, (value, e)) in row.iter().zip(exact_row).enumerate() {
                assert!((value - h / 420.0 * e).abs() <= 1e-15 * h, "{i} {j}");
            }
        }
        let load = [h / 2.0, h * h / 12.0, h / 2.0, -h * h / 12.0];
        for (i, (value, e)) in f.load.iter().zip(&load).enumerate() {
            assert!((value - e).abs() <= 1e-16, "{i}");
        }
    }

    /// As the seat shrinks (`b -> 0`) the pad spread over it tends to the point spring: a
    /// smooth deflection `w(x) = w0 + a x + c x^2` (rotations its slope; Timoshenko: the
    /// element's own interpolation) stores `(k/b) int w^2 dx -> k w(x_s)^2`, and the load
    /// vector `(1/b) int N dx` tends to the point's `[1/2, 0, 1/2, 0]` (the centre's shape
    /// values at `xi = 1/2` weigh the two nodes equally, rotations by `+-b/8`, which vanish).
    #[test]
    fn a_shrinking_seat_tends_to_the_point_spring() {
        for track in [Track::paper_table1(), Track::paper_table1_timoshenko()] {
            let section = BeamSection::of_rail(&track.rail);
            let (w0, a, c) = (1e-3, 2e-3, 5e-3);
            let mut last_error = f64::INFINITY;
            for b in [0.2, 0.02, 0.002, 0.0002] {
                let f = foundation_shape(&section, b);
                let x = |t: f64| t - 0.5 * b;
                let w = |t: f64| w0 + a * x(t) + c * x(t) * x(t);
                let slope = |t: f64| a + 2.0 * c * x(t);
                let q = [w(0.0), slope(0.0), w(b), slope(b)];
                let mut energy = 0.0;
                for i in 0..4 {
                    for j in 0..4 {
                        energy += q[i] * f.rail[i][j] * q[j] / b;
                    }
                }
                let error = (energy / (w0 * w0) - 1.0).abs();
                assert!(error < last_error, "b {b}: {error:e}");
                last_error = error;
                assert!((f.load[0] / b - 0.5).abs() < 1e-12 && (f.load[2] / b - 0.5).abs() < 1e-12);
                assert!(f.load[1].abs() / b <= b / 8.0 && f.load[3].abs() / b <= b / 8.0);
            }
            assert!(last_error < 1e-6, "{last_error:e}");
        }
    }

    /// Rigid-body translation: shape functions sum to one, and the total mass is rho A h.
    #[test]
    fn rigid_translation_has_no_strain_and_full_mass() {
        let section = BeamSection::of_rail(&Track::paper_table1_timoshenko().rail);
        let h = 0.06;
        let phi = section.shear_parameter(h);
        for xi in [0.0, 0.3, 1.0] {
            let s = shape_values(h, phi, xi);
            assert!((s.deflection[0] + s.deflection[2] - 1.0).abs() < 1e-14);
            assert!((s.rotation[0] + s.rotation[2]).abs() < 1e-10);
        }
        let m = element_matrices(&section, h).mass;
        let total = m[0][0] + m[0][2] + m[2][0] + m[2][2];
        assert!((total - section.mass_per_length * h).abs() < 1e-12);
    }

    /// Independent check of [`particular_compliance`]: a clamped-clamped beam of length `h`
    /// meshed with elements ending at the force point (and at the response point), loaded at
    /// that node, solved with the closed-form element stiffness (exact at the nodes for any
    /// element length). Both beam theories, points inside and at the middle.
    #[test]
    fn particular_compliance_is_the_clamped_element_deflection_under_the_force() {
        for track in [Track::paper_table1(), Track::paper_table1_timoshenko()] {
            let section = BeamSection::of_rail(&track.rail);
            let h = 0.15;
            for (xr, xf) in [(0.5, 0.5), (0.2, 0.2), (0.9, 0.9), (0.3, 0.7), (0.8, 0.35)] {
                // Nodes at 0, the two points (sorted, merged if equal) and h.
                let mut xs = vec![0.0, xr * h, xf * h, h];
                xs.sort_by(f64::total_cmp);
                xs.dedup();
                let nodes = xs.len();
                let free = 2 * (nodes - 2);
                let mut k = vec![vec![0.0; free]; free];
                for e in 0..nodes - 1 {
                    let ke = closed_form_stiffness(&section, xs[e + 1] - xs[e]);
                    for (i, row) in ke.iter().enumerate() {
                        for (j, value) in row.iter().enumerate() {
                            let (gi, gj) = (2 * e + i, 2 * e + j);
                            // Free DOFs are those of nodes 1..nodes-2.
                            if (2..2 + free).contains(&gi) && (2..2 + free).contains(&gj) {
                                k[gi - 2][gj - 2] += value;
                            }
                        }
                    }
                }
                let node_of = |x: f64| xs.iter().position(|&v| v == x).unwrap();
                let mut f = vec![0.0; free];
                f[2 * (node_of(xf * h) - 1)] = 1.0;
                let kd = nalgebra::DMatrix::from_fn(free, free, |i, j| k[i][j]);
                let u = kd.lu().solve(&nalgebra::DVector::from_vec(f)).unwrap();
                let exact = u[2 * (node_of(xr * h) - 1)];
                let c = particular_compliance(&section, h, xr, xf);
                assert!(
                    (c - exact).abs() <= 1e-12 * exact.abs(),
                    "phi {} at ({xr}, {xf}): {c:e} vs {exact:e}",
                    section.shear_parameter(h)
                );
            }
        }
    }

    /// The limits: zero at the nodes; Euler-Bernoulli `h^3 xi^3 (1 - xi)^3 / (3 EI)`; for the
    /// Timoshenko rail the shear term `xi (1 - xi) h / (kappa G A)` dominates.
    #[test]
    fn particular_compliance_limits() {
        let eb = BeamSection::of_rail(&Track::paper_table1().rail);
        let h = 0.06;
        for xi in [0.1, 0.5, 0.77] {
            let c = particular_compliance(&eb, h, xi, xi);
            let exact = h.powi(3) * (xi * (1.0 - xi)).powi(3) / (3.0 * eb.bending_stiffness);
            assert!((c - exact).abs() <= 1e-14 * exact);
        }
        let ti = BeamSection::of_rail(&Track::paper_table1_timoshenko().rail);
        let shear = ti.shear_stiffness.unwrap();
        for end in [0.0, 1.0] {
            assert_eq!(particular_compliance(&ti, h, end, 0.4), 0.0);
        }
        let c = particular_compliance(&ti, h, 0.5, 0.5);
        let shear_part = 0.25 * h / shear;
        assert!(
            c > shear_part && c < 1.01 * shear_part,
            "{c:e} {shear_part:e}"
        );
    }
}
