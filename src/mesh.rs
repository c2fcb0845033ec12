//! The finite mesh of the track: `sleepers` supports at the sleeper spacing (one spacing, or
//! one length per span: uneven spacing), x = 0 at the middle sleeper, the rail running from the
//! first sleeper to the last, `elements_per_span` equal rail elements in each span between
//! neighbouring sleepers, so that there is a rail node above every sleeper.
//!
//! **Rail seats with a width** ([`Mesh::with_seat_width`], the pad's width `b` [m]): each
//! sleeper's seat `[x_s - b/2, x_s + b/2]` is one rail element with nodes at its edges (no node
//! above the sleeper), and the rest of each span, `l - b`, holds `elements_per_span` equal
//! elements (a span thus has `elements_per_span + 1` elements). The rail then runs from the
//! first seat's left edge to the last seat's right edge. Seat `s` is element
//! `s (elements_per_span + 1)`, its left node [`Mesh::sleeper_node`].
//!
//! Degrees of freedom (the order used by [`crate::fe::assemble`]): rail node `i` has its
//! deflection at `2 i` and its rotation at `2 i + 1`; sleeper `s` has its vertical displacement
//! at `2 n_nodes + s`. The rail part is thus contiguous and ordered along the track, which the
//! block solver of [`crate::newmark`] relies on.

use std::sync::Arc;

use crate::error::{Error, Result};

/// The finite mesh of a track. Cheap to clone (an uneven mesh shares its span lengths).
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Number of sleepers (odd, >= 3).
    pub sleepers: usize,
    /// Rail elements per sleeper span (>= 1).
    pub elements_per_span: usize,
    /// Sleeper spacing [m]; on an uneven mesh the mean span (the spans are in
    /// [`Mesh::span_length`]).
    pub sleeper_spacing: f64,
    /// Uneven spacing: the position of every sleeper [m] (x = 0 at the middle one); `None`
    /// for one spacing.
    uneven: Option<Arc<[f64]>>,
    /// Width of each rail seat [m] (0: point supports, a node above each sleeper).
    seat_width: f64,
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
            uneven: None,
            seat_width: 0.0,
        })
    }

    /// A mesh with uneven spacing: `spans` [m] the distance of each sleeper to the next, left
    /// to right (`sleepers - 1` of them, each > 0); the middle sleeper at x = 0. Errors name
    /// `sleeper.spacing` (the list's length, or the entry `sleeper.spacing[i]`).
    pub fn with_spans(sleepers: usize, elements_per_span: usize, spans: &[f64]) -> Result<Self> {
        let mut mesh = Mesh::new(sleepers, elements_per_span, 1.0)?;
        if spans.len() != sleepers - 1 {
            return Err(Error::invalid(
                "sleeper.spacing",
                format!("(a list of {})", spans.len()),
                &format!(
                    "a list of spacings needs one span per pair of neighbouring sleepers: \
                     mesh.sleepers - 1 = {} entries [m]",
                    sleepers - 1
                ),
            ));
        }
        for (i, &h) in spans.iter().enumerate() {
            crate::error::require_positive(&format!("sleeper.spacing[{i}]"), h, "[m]")?;
        }
        let middle = (sleepers - 1) / 2;
        let mut x = vec![0.0; sleepers];
        for s in (0..middle).rev() {
            x[s] = x[s + 1] - spans[s];
        }
        for s in middle + 1..sleepers {
            x[s] = x[s - 1] + spans[s - 1];
        }
        mesh.sleeper_spacing = (x[sleepers - 1] - x[0]) / (sleepers - 1) as f64;
        mesh.uneven = Some(x.into());
        Ok(mesh)
    }

    /// The same sleepers with rail seats of width `width` [m] (module docs): each seat one
    /// rail element. 0 keeps the point supports (the mesh unchanged). Errors name `pad.width`:
    /// negative or not finite, or not smaller than every span.
    pub fn with_seat_width(mut self, width: f64) -> Result<Self> {
        if !(width.is_finite() && width >= 0.0) {
            return Err(Error::invalid(
                "pad.width",
                width,
                "must be >= 0 [m] (the pad's length along the rail; 0: a point support)",
            ));
        }
        for span in 0..self.sleepers - 1 {
            let l = self.span_length(span);
            if width >= l {
                return Err(Error::invalid(
                    "pad.width",
                    width,
                    &format!("must be smaller than the sleeper spacing (span {span} is {l} m) [m]"),
                ));
            }
        }
        self.seat_width = width;
        Ok(self)
    }

    /// Width of the rail seats [m] (0: point supports).
    pub fn seat_width(&self) -> f64 {
        self.seat_width
    }

    /// True when the sleepers carry the rail on seats of a width (one element each).
    pub fn has_seats(&self) -> bool {
        self.seat_width > 0.0
    }

    /// Rail elements (and nodes) per sleeper period: `elements_per_span`, plus the seat's.
    fn period(&self) -> usize {
        self.elements_per_span + usize::from(self.has_seats())
    }

    /// The seat element of sleeper `sleeper` (its left node is [`Mesh::sleeper_node`]);
    /// `None` for point supports.
    pub fn seat_element(&self, sleeper: usize) -> Option<usize> {
        self.has_seats().then(|| sleeper * self.period())
    }

    /// True when the spans differ (a mesh built by [`Mesh::with_spans`]).
    pub fn is_uneven(&self) -> bool {
        self.uneven.is_some()
    }

    /// Length of span `span` [m], from sleeper `span` to sleeper `span + 1`.
    pub fn span_length(&self, span: usize) -> f64 {
        match &self.uneven {
            None => self.sleeper_spacing,
            Some(x) => x[span + 1] - x[span],
        }
    }

    /// Number of rail elements.
    pub fn element_count(&self) -> usize {
        (self.sleepers - 1) * self.period() + usize::from(self.has_seats())
    }

    /// Number of rail nodes.
    pub fn node_count(&self) -> usize {
        self.element_count() + 1
    }

    /// Total number of degrees of freedom (2 per rail node, 1 per sleeper).
    pub fn dof_count(&self) -> usize {
        2 * self.node_count() + self.sleepers
    }

    /// Length of rail element `element` [m] (its span's length over `elements_per_span`).
    pub fn element_length(&self, element: usize) -> f64 {
        if self.has_seats() {
            let (s, k) = (element / self.period(), element % self.period());
            return if k == 0 {
                self.seat_width
            } else {
                (self.span_length(s) - self.seat_width) / self.elements_per_span as f64
            };
        }
        match &self.uneven {
            None => self.sleeper_spacing / self.elements_per_span as f64,
            Some(_) => {
                self.span_length(element / self.elements_per_span) / self.elements_per_span as f64
            }
        }
    }

    /// Length of the shortest rail element [m] (every element on one spacing).
    pub fn shortest_element(&self) -> f64 {
        if self.has_seats() {
            return (0..self.sleepers - 1)
                .map(|s| (self.span_length(s) - self.seat_width) / self.elements_per_span as f64)
                .fold(self.seat_width, f64::min);
        }
        match &self.uneven {
            None => self.element_length(0),
            Some(_) => {
                (0..self.sleepers - 1)
                    .map(|s| self.span_length(s))
                    .fold(f64::INFINITY, f64::min)
                    / self.elements_per_span as f64
            }
        }
    }

    /// Length of the shortest span [m] (the spacing on one spacing).
    pub fn shortest_span(&self) -> f64 {
        if self.has_seats() {
            return (0..self.sleepers - 1)
                .map(|s| self.span_length(s))
                .fold(f64::INFINITY, f64::min);
        }
        self.shortest_element() * self.elements_per_span as f64
    }

    /// Position of the first rail node, the left end of the meshed track [m]: the first
    /// sleeper (with seats: its seat's left edge).
    pub fn start(&self) -> f64 {
        if self.has_seats() {
            return self.sleeper_x(0) - 0.5 * self.seat_width;
        }
        match &self.uneven {
            None => -(((self.sleepers - 1) / 2) as f64) * self.sleeper_spacing,
            Some(x) => x[0],
        }
    }

    /// Position of the last rail node, the right end of the meshed track [m]: the last
    /// sleeper (with seats: its seat's right edge).
    pub fn end(&self) -> f64 {
        if self.has_seats() {
            return self.sleeper_x(self.sleepers - 1) + 0.5 * self.seat_width;
        }
        match &self.uneven {
            None => -self.start(),
            Some(x) => x[self.sleepers - 1],
        }
    }

    /// Length of the meshed rail [m].
    pub fn length(&self) -> f64 {
        if self.has_seats() {
            return self.end() - self.start();
        }
        match &self.uneven {
            None => (self.sleepers - 1) as f64 * self.sleeper_spacing,
            Some(x) => x[self.sleepers - 1] - x[0],
        }
    }

    /// Position of rail node `node` [m].
    pub fn node_x(&self, node: usize) -> f64 {
        if self.has_seats() {
            let (s, k) = (node / self.period(), node % self.period());
            let (x, b) = (self.sleeper_x(s), self.seat_width);
            return match k {
                0 => x - 0.5 * b,
                1 => x + 0.5 * b,
                _ => {
                    let gap = self.span_length(s) - b;
                    x + 0.5 * b + gap * (k - 1) as f64 / self.elements_per_span as f64
                }
            };
        }
        match &self.uneven {
            None => {
                let half = (self.element_count() / 2) as f64;
                (node as f64 - half) * self.element_length(0)
            }
            Some(x) => {
                let n = self.elements_per_span;
                let (span, k) = (node / n, node % n);
                if k == 0 {
                    x[span]
                } else {
                    x[span] + (x[span + 1] - x[span]) * k as f64 / n as f64
                }
            }
        }
    }

    /// Positions of all rail nodes [m].
    pub fn node_positions(&self) -> Vec<f64> {
        (0..self.node_count()).map(|n| self.node_x(n)).collect()
    }

    /// Position of sleeper `sleeper` [m].
    pub fn sleeper_x(&self, sleeper: usize) -> f64 {
        match &self.uneven {
            None => (sleeper as f64 - ((self.sleepers - 1) / 2) as f64) * self.sleeper_spacing,
            Some(x) => x[sleeper],
        }
    }

    /// Positions of all sleepers [m].
    pub fn sleeper_positions(&self) -> Vec<f64> {
        (0..self.sleepers).map(|s| self.sleeper_x(s)).collect()
    }

    /// Rail node above sleeper `sleeper`; with seats of a width, the left node of its seat
    /// element ([`Mesh::seat_element`]), the chain node its sleeper hangs from.
    pub fn sleeper_node(&self, sleeper: usize) -> usize {
        sleeper * self.period()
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
        let tol = 1e-9 * self.shortest_element();
        x.is_finite() && x >= self.start() - tol && x <= self.end() + tol
    }

    /// The element holding `x` [m] and the local coordinate `xi` in [0, 1]; `None` off the
    /// mesh. A point on a node is given to the element on its left (or the first element).
    pub fn locate(&self, x: f64) -> Option<(usize, f64)> {
        if !self.contains(x) {
            return None;
        }
        let n = self.element_count();
        if self.has_seats() {
            // The first node at or right of x (a point on a node goes to the element on its
            // left), by bisection over the nodes (their positions increase).
            let (mut low, mut high) = (0usize, n);
            while low < high {
                let mid = (low + high) / 2;
                if self.node_x(mid) < x {
                    low = mid + 1;
                } else {
                    high = mid;
                }
            }
            let element = low.saturating_sub(1).min(n - 1);
            let x0 = self.node_x(element);
            let xi = ((x - x0) / self.element_length(element)).clamp(0.0, 1.0);
            return Some((element, xi));
        }
        let Some(positions) = &self.uneven else {
            let h = self.element_length(0);
            let s = (x - self.start()) / h;
            let element = (s.ceil() as isize - 1).clamp(0, n as isize - 1) as usize;
            let xi = (s - element as f64).clamp(0.0, 1.0);
            return Some((element, xi));
        };
        // The span holding x (a point on a sleeper goes to the span on its left), then the
        // element inside it as on one spacing.
        let span = positions
            .partition_point(|&p| p < x)
            .saturating_sub(1)
            .min(self.sleepers - 2);
        let m = self.elements_per_span;
        let s = (x - positions[span]) / (positions[span + 1] - positions[span]) * m as f64;
        let local = (s.ceil() as isize - 1).clamp(0, m as isize - 1) as usize;
        let xi = (s - local as f64).clamp(0.0, 1.0);
        Some(((span * m + local).min(n - 1), xi))
    }

    /// Index of the sleeper nearest `x` [m] (clamped to the mesh). A point exactly half-way
    /// between two sleepers (to 1e-9 of a span) takes the one nearer the middle sleeper, so
    /// that the choice is mirror-symmetric about x = 0.
    pub fn nearest_sleeper(&self, x: f64) -> usize {
        if let Some(positions) = &self.uneven {
            let middle = (self.sleepers - 1) / 2;
            let right = positions.partition_point(|&p| p < x).min(self.sleepers - 1);
            if right == 0 {
                return 0;
            }
            let left = right - 1;
            let (dl, dr) = (x - positions[left], positions[right] - x);
            let tol = 1e-9 * (positions[right] - positions[left]);
            return if (dl - dr).abs() <= tol {
                // Half-way: the one nearer the middle sleeper.
                if right <= middle {
                    right
                } else {
                    left
                }
            } else if dl < dr {
                left
            } else {
                right
            };
        }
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

    /// Spans 0.5, 0.7, 0.6, 0.8 m (5 sleepers): the middle sleeper at 0, the others where the
    /// spans put them (hand-summed), nodes evenly inside each span, points located in their
    /// span's elements, the nearest sleeper by distance (half-way: towards the middle).
    #[test]
    fn uneven_mesh_places_sleepers_by_its_spans_and_locates_points() {
        let mesh = Mesh::with_spans(5, 2, &[0.5, 0.7, 0.6, 0.8]).unwrap();
        assert!(mesh.is_uneven());
        let expected = [-1.2, -0.7, 0.0, 0.6, 1.4];
        for (s, x) in expected.iter().enumerate() {
            assert!((mesh.sleeper_x(s) - x).abs() < 1e-15, "{s}");
            assert_eq!(mesh.node_x(mesh.sleeper_node(s)), mesh.sleeper_x(s));
        }
        assert!((mesh.start() + 1.2).abs() < 1e-15 && (mesh.end() - 1.4).abs() < 1e-15);
        assert!((mesh.length() - 2.6).abs() < 1e-15);
        assert!((mesh.sleeper_spacing - 0.65).abs() < 1e-15, "the mean span");
        assert!(
            (mesh.node_x(3) + 0.35).abs() < 1e-15,
            "mid-span of the 0.7 m span"
        );
        assert!((mesh.element_length(2) - 0.35).abs() < 1e-15);
        assert!((mesh.element_length(7) - 0.4).abs() < 1e-15);
        assert!((mesh.shortest_element() - 0.25).abs() < 1e-15);
        assert!((mesh.shortest_span() - 0.5).abs() < 1e-15);
        let (e, xi) = mesh.locate(0.0).unwrap();
        assert_eq!(e, 3, "a point on a sleeper goes to the element on its left");
        assert!((xi - 1.0).abs() < 1e-12);
        let (e, xi) = mesh.locate(0.75).unwrap();
        assert_eq!(e, 6);
        assert!((xi - 0.375).abs() < 1e-12, "{xi}");
        assert_eq!(mesh.locate(-1.2).unwrap(), (0, 0.0));
        assert_eq!(mesh.locate(1.4).unwrap().0, 7);
        assert!(mesh.locate(1.41).is_none() && mesh.locate(-1.21).is_none());
        assert_eq!(mesh.nearest_sleeper(0.29), 2);
        assert_eq!(mesh.nearest_sleeper(0.31), 3);
        assert_eq!(mesh.nearest_sleeper(0.3), 2, "half-way: towards the middle");
        assert_eq!(
            mesh.nearest_sleeper(-0.35),
            2,
            "half-way: towards the middle"
        );
        assert_eq!(mesh.nearest_sleeper(-0.96), 0);
        assert_eq!(mesh.nearest_sleeper(1.0), 3, "half-way: towards the middle");
        assert_eq!(mesh.nearest_sleeper(1.05), 4);
        assert_eq!(mesh.nearest_sleeper(9.0), 4);
        assert_eq!(mesh.nearest_sleeper(-9.0), 0);
        // one spacing as a list is the even mesh
        let even = Mesh::with_spans(5, 2, &[0.6; 4]).unwrap();
        let plain = Mesh::new(5, 2, 0.6).unwrap();
        for n in 0..plain.node_count() {
            assert!((even.node_x(n) - plain.node_x(n)).abs() < 1e-15);
        }
    }

    /// Seats of 0.15 m on 5 sleepers at 0.6 m, 4 elements in the rest of each span: nodes at
    /// the seats' edges (x_s -+ 0.075), the gaps of 0.45 m in elements of 0.1125 m (by hand),
    /// the rail from -1.275 to 1.275, seat `s` element `5 s`, points located in their element.
    #[test]
    fn seats_of_a_width_are_one_element_with_nodes_at_their_edges() {
        let mesh = Mesh::new(5, 4, 0.6).unwrap().with_seat_width(0.15).unwrap();
        assert!(mesh.has_seats());
        assert_eq!(mesh.element_count(), 4 * 5 + 1);
        assert_eq!(mesh.node_count(), 22);
        assert!((mesh.start() + 1.275).abs() < 1e-15 && (mesh.end() - 1.275).abs() < 1e-15);
        for s in 0..5 {
            let e = mesh.seat_element(s).unwrap();
            assert_eq!(e, 5 * s);
            assert_eq!(mesh.sleeper_node(s), e);
            let x = mesh.sleeper_x(s);
            assert!((mesh.node_x(e) - (x - 0.075)).abs() < 1e-15);
            assert!((mesh.node_x(e + 1) - (x + 0.075)).abs() < 1e-15);
            assert!((mesh.element_length(e) - 0.15).abs() < 1e-15);
        }
        assert!((mesh.element_length(1) - 0.1125).abs() < 1e-15);
        assert!((mesh.node_x(3) - (-1.2 + 0.075 + 0.225)).abs() < 1e-15);
        for n in 1..mesh.node_count() {
            let h = mesh.node_x(n) - mesh.node_x(n - 1);
            assert!((h - mesh.element_length(n - 1)).abs() < 1e-14, "{n}");
        }
        assert!((mesh.shortest_element() - 0.1125).abs() < 1e-15);
        assert!((mesh.shortest_span() - 0.6).abs() < 1e-15);
        let (e, xi) = mesh.locate(0.0).unwrap();
        assert_eq!(e, 10, "the middle sleeper's seat");
        assert!((xi - 0.5).abs() < 1e-12);
        let (e, xi) = mesh.locate(0.075).unwrap();
        assert_eq!(e, 10, "a node goes to the element on its left");
        assert!((xi - 1.0).abs() < 1e-12);
        assert_eq!(mesh.locate(-1.275).unwrap(), (0, 0.0));
        assert_eq!(mesh.locate(1.275).unwrap().0, 20);
        assert!(mesh.locate(1.28).is_none());
        // uneven spans take seats too
        let uneven = Mesh::with_spans(5, 2, &[0.5, 0.7, 0.6, 0.8])
            .unwrap()
            .with_seat_width(0.2)
            .unwrap();
        assert!(
            (uneven.element_length(4) - 0.25).abs() < 1e-15,
            "(0.7 - 0.2) / 2"
        );
        assert!((uneven.node_x(uneven.sleeper_node(2)) + 0.1).abs() < 1e-15);
    }

    #[test]
    fn bad_seat_widths_name_pad_width() {
        for (mesh, width) in [
            (Mesh::new(5, 4, 0.6).unwrap(), -0.1),
            (Mesh::new(5, 4, 0.6).unwrap(), 0.6),
            (Mesh::new(5, 4, 0.6).unwrap(), f64::NAN),
            (Mesh::with_spans(5, 2, &[0.5, 0.7, 0.3, 0.8]).unwrap(), 0.35),
        ] {
            let e = mesh.with_seat_width(width).unwrap_err().to_string();
            assert!(e.contains("pad.width"), "{e}");
        }
        let plain = Mesh::new(5, 4, 0.6).unwrap();
        assert_eq!(plain.clone().with_seat_width(0.0).unwrap(), plain);
    }

    #[test]
    fn bad_span_lists_name_the_key() {
        let e = Mesh::with_spans(5, 2, &[0.6; 3]).unwrap_err().to_string();
        assert!(
            e.contains("sleeper.spacing") && e.contains("= 4 entries"),
            "{e}"
        );
        let e = Mesh::with_spans(5, 2, &[0.6, 0.0, 0.6, 0.6])
            .unwrap_err()
            .to_string();
        assert!(e.contains("sleeper.spacing[1]"), "{e}");
    }

    #[test]
    fn bad_meshes_are_rejected() {
        assert!(Mesh::new(4, 1, 0.6).is_err());
        assert!(Mesh::new(1, 1, 0.6).is_err());
        assert!(Mesh::new(3, 0, 0.6).is_err());
    }
}
