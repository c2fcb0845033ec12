//! The rail side of a pad: where the pad meets the rail, as the DOFs (and weights) its
//! compression reads.

/// The rail side of a pad ([`crate::fe::assemble::TrackModel::pad_rail`]): the deflection DOF above a point
/// support, or a seat element's DOFs and the seat-average weights `(1/b) int N_w dx` [-, m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PadRail {
    /// The rail deflection DOF above the sleeper.
    Node(usize),
    /// The seat element's DOFs `[w_i, theta_i, w_i+1, theta_i+1]` and weights.
    Seat([usize; 4], [f64; 4]),
}

impl PadRail {
    /// The rail's value under the pad [m] (or its velocity [m/s]) from the values `u` of the
    /// DOFs, each shifted by `offset` (a rail's offset on two rails).
    #[inline]
    pub fn value(&self, offset: usize, u: impl Fn(usize) -> f64) -> f64 {
        match self {
            PadRail::Node(d) => u(offset + d),
            PadRail::Seat(dofs, weights) => (0..4).map(|k| weights[k] * u(offset + dofs[k])).sum(),
        }
    }
}
