//! The finite mesh of the track: `sleepers` supports at the sleeper spacing, x = 0 at the middle
//! sleeper, the rail running from the first sleeper to the last, `elements_per_span` equal rail
//! elements between neighbouring sleepers, so that there is a rail node above every sleeper.
//!
//! Degrees of freedom (the order used by [`crate::fe::assemble`]): rail node `i` has its
//! deflection at `2 i` and its rotation at `2 i + 1`; sleeper `s` has its vertical displacement
//! at `2 n_nodes + s`. The rail part is thus contiguous and ordered along the track, which the
//! block solver of [`crate::newmark`] relies on.

use crate::error::{Error, Result};

/// The finite mesh of a track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mesh {
    /// Number of sleepers (odd, >= 3).
    pub sleepers: usize,
    /// Rail elements per sleeper span (>= 1).
    pub elements_per_span: usize,
    /// Sleeper spacing [m].
    pub sleeper_spacing: f64,
}

impl Mesh {
    /// Builds a mesh and checks it: `sleepers` odd and at least 3, `elements_per_span` >= 1,
    /// `sleeper_spacing` > 0 [m]. Errors name the scenario keys `mesh.sleepers` and
    /// `mesh.elements_per_span`.
    pub fn new(sleepers: usize, elements_per_span: usize, sleeper_spacing: f64) -> Result<Self> {
        if sleepers < 3 || sleepers % 2 == 0 {
            return Err(Error::invalid(
                "mesh.sleepers",
                sleepers,
                "must be an odd number >= 3 (x = 0 is the middle sleeper)",
            ));
        }
        if elements_per_span == 0 {
            return Err(Error::invalid(
                "mesh.elements_per_span",
                elements_per_span,
                "must be >= 1 (rail elements between neighbouring sleepers)",
            ));
        }
        crate::error::require_positive("sleeper.spacing", sleeper_spacing, "[m]")?;
        Ok(Mesh {
            sleepers,
            elements_per_span,
            sleeper_spacing,
        })
    }

    /// Number of rail elements.
    pub fn element_count(&self) -> usize {
        (self.sleepers - 1) * self.elements_per_span
    }

    /// Number of rail nodes.
    pub fn node_count(&self) -> usize {
        self.element_count() + 1
    }

    /// Total number of degrees of freedom (2 per rail node, 1 per sleeper).
    pub fn dof_count(&self) -> usize {
        2 * self.node_count() + self.sleepers
    }

    /// Length of one rail element [m].
    pub fn element_length(&self) -> f64 {
        self.sleeper_spacing / self.elements_per_span as f64
    }

    /// Position of the first sleeper and rail node, the left end of the meshed track [m].
    pub fn start(&self) -> f64 {
        -(((self.sleepers - 1) / 2) as f64) * self.sleeper_spacing
    }

    /// Position of the last sleeper and rail node, the right end of the meshed track [m].
    pub fn end(&self) -> f64 {
        -self.start()
    }

    /// Length of the meshed rail [m].
    pub fn length(&self) -> f64 {
        (self.sleepers - 1) as f64 * self.sleeper_spacing
    }

    /// Position of rail node `node` [m].
    pub fn node_x(&self, node: usize) -> f64 {
        let half = (self.element_count() / 2) as f64;
        (node as f64 - half) * self.element_length()
    }

    /// Positions of all rail nodes [m].
    pub fn node_positions(&self) -> Vec<f64> {
        (0..self.node_count()).map(|n| self.node_x(n)).collect()
    }

    /// Position of sleeper `sleeper` [m].
    pub fn sleeper_x(&self, sleeper: usize) -> f64 {
        (sleeper as f64 - ((self.sleepers - 1) / 2) as f64) * self.sleeper_spacing
    }

    /// Positions of all sleepers [m].
    pub fn sleeper_positions(&self) -> Vec<f64> {
        (0..self.sleepers).map(|s| self.sleeper_x(s)).collect()
    }

    /// Rail node above sleeper `sleeper`.
    pub fn sleeper_node(&self, sleeper: usize) -> usize {
        sleeper * self.elements_per_span
    }

    /// DOF of the rail deflection at node `node`.
    pub fn deflection_dof(&self, node: usize) -> usize {
        2 * node
    }

    /// DOF of the rail rotation at node `node`.
    pub fn rotation_dof(&self, node: usize) -> usize {
        2 * node + 1
    }

    /// DOF of the vertical displacement of sleeper `sleeper`.
    pub fn sleeper_dof(&self, sleeper: usize) -> usize {
        2 * self.node_count() + sleeper
    }

    /// True when `x` [m] lies on the meshed rail (ends included, with a tolerance of 1e-9 of
    /// an element).
    pub fn contains(&self, x: f64) -> bool {
        let tol = 1e-9 * self.element_length();
        x.is_finite() && x >= self.start() - tol && x <= self.end() + tol
    }

    /// The element holding `x` [m] and the local coordinate `xi` in [0, 1]; `None` off the
    /// mesh. A point on a node is given to the element on its left (or the first element).
    pub fn locate(&self, x: f64) -> Option<(usize, f64)> {
        if !self.contains(x) {
            return None;
        }
        let h = self.element_length();
        let s = (x - self.start()) / h;
        let n = self.element_count();
        let element = (s.ceil() as isize - 1).clamp(0, n as isize - 1) as usize;
        let xi = (s - element as f64).clamp(0.0, 1.0);
        Some((element, xi))
    }

    /// Index of the sleeper nearest `x` [m] (clamped to the mesh). A point exactly half-way
    /// between two sleepers (to 1e-9 of a span) takes the one nearer the middle sleeper, so
    /// that the choice is mirror-symmetric about x = 0.
    pub fn nearest_sleeper(&self, x: f64) -> usize {
        let spans = x.abs() / self.sleeper_spacing;
        let offset = (spans - 0.5 - 1e-9).ceil().max(0.0);
        let middle = ((self.sleepers - 1) / 2) as f64;
        let index = middle + offset.copysign(x);
        index.clamp(0.0, (self.sleepers - 1) as f64) as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn middle_sleeper_is_at_zero_and_nodes_sit_on_sleepers() {
        let mesh = Mesh::new(5, 4, 0.6).unwrap();
        assert_eq!(mesh.node_count(), 17);
        assert_eq!(mesh.sleeper_x(2), 0.0);
        for s in 0..5 {
            assert!((mesh.node_x(mesh.sleeper_node(s)) - mesh.sleeper_x(s)).abs() < 1e-15);
        }
        assert!((mesh.start() + 1.2).abs() < 1e-15);
        let (e, xi) = mesh.locate(0.0).unwrap();
        assert_eq!(e, 7);
        assert!((xi - 1.0).abs() < 1e-12);
        let (e, xi) = mesh.locate(0.075).unwrap();
        assert_eq!(e, 8);
        assert!((xi - 0.5).abs() < 1e-12);
        assert!(mesh.locate(1.3).is_none());
        assert_eq!(mesh.locate(-1.2).unwrap().0, 0);
        assert_eq!(mesh.nearest_sleeper(0.3), 2);
        assert_eq!(mesh.nearest_sleeper(-0.3), 2);
        assert_eq!(mesh.nearest_sleeper(0.31), 3);
        assert_eq!(mesh.nearest_sleeper(-0.31), 1);
        assert_eq!(mesh.nearest_sleeper(-0.9), 1);
        assert_eq!(mesh.nearest_sleeper(0.0), 2);
        assert_eq!(mesh.nearest_sleeper(-9.0), 0);
    }

    #[test]
    fn bad_meshes_are_rejected() {
        assert!(Mesh::new(4, 1, 0.6).is_err());
        assert!(Mesh::new(1, 1, 0.6).is_err());
        assert!(Mesh::new(3, 0, 0.6).is_err());
    }
}
