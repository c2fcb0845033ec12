//! Stamping element and spring matrices into an assembly ([`MatrixSink`]): the pieces the
//! one-rail and the two-rail assemblies share.

use crate::error::Error;
use crate::fe::absorb::AbsorbingZone;
use crate::fe::element::{weighted_element_matrices, BeamSection, ElementMatrix};
use crate::linalg::MatrixSink;
use crate::mesh::Mesh;

pub(crate) fn add_element(
    coo: &mut impl MatrixSink,
    dofs: &[usize; 4],
    matrix: &ElementMatrix,
    factor: f64,
) {
    if factor == 0.0 {
        return;
    }
    for i in 0..4 {
        for j in 0..4 {
            coo.push(dofs[i], dofs[j], factor * matrix[i][j]);
        }
    }
}

pub(crate) fn add_spring(coo: &mut impl MatrixSink, a: usize, b: usize, value: f64) {
    coo.push(a, a, value);
    coo.push(b, b, value);
    coo.push(a, b, -value);
    coo.push(b, a, -value);
}

/// Adds the rail elements of `mesh` (stiffness, consistent mass, the rail's viscous damping and
/// the absorbing zones' damping) to `k`, `m`, `c`, with the rail's DOFs numbered as in
/// [`Mesh`] shifted by `offset` (0 for the one-rail model and the left rail, `2 n_nodes` for
/// the right rail of a two-rail model).
pub(crate) fn add_rail_elements(
    k: &mut impl MatrixSink,
    m: &mut impl MatrixSink,
    c: &mut impl MatrixSink,
    mesh: &Mesh,
    section: &BeamSection,
    absorbing: &AbsorbingZone,
    offset: usize,
) {
    let (start, end) = (mesh.start(), mesh.end());
    // One element length per span (all spans on one spacing): the plain matrices formed once
    // per distinct length.
    let mut plain_h = mesh.element_length(0);
    let mut plain = weighted_element_matrices(section, plain_h, 0.0, &|_| 1.0);
    let profile = |x: f64| absorbing.profile(x, start, end);
    for e in 0..mesh.element_count() {
        let h = mesh.element_length(e);
        if h != plain_h {
            plain_h = h;
            plain = weighted_element_matrices(section, h, 0.0, &|_| 1.0);
        }
        let dofs = [
            offset + mesh.deflection_dof(e),
            offset + mesh.rotation_dof(e),
            offset + mesh.deflection_dof(e + 1),
            offset + mesh.rotation_dof(e + 1),
        ];
        add_element(k, &dofs, &plain.stiffness, 1.0);
        add_element(m, &dofs, &plain.mass, 1.0);
        add_element(
            c,
            &dofs,
            &plain.translational_shape,
            section.damping_per_length,
        );
        let x0 = mesh.node_x(e);
        if profile(x0) > 0.0 || profile(x0 + h) > 0.0 {
            let zone = weighted_element_matrices(section, h, x0, &profile);
            add_element(c, &dofs, &zone.mass, absorbing.mass_damping);
            add_element(c, &dofs, &zone.stiffness, absorbing.stiffness_damping);
        }
    }
}

pub(crate) fn not_assemblable() -> Error {
    Error::invalid(
        "ballast",
        "(this seat)",
        "the time domain assembles the pad on a sprung sleeper without a hysteretic ballast \
         loss factor",
    )
}
