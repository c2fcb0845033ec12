//! The right-hand side of a Newmark step as the loads see it: forces and moments are added by
//! physical DOF, whatever coordinates the solver holds the right-hand side in.

use super::families::FamilyTransform;
use crate::linalg::LoadSink;

/// The right-hand side of one Newmark step [N, N m], into which the caller adds the loads at
/// the new time by physical DOF ([`LoadVector::add`]). For the one-rail solvers and faer it is
/// the physical vector; for a two-rail track solved by its families it is the two family
/// vectors, and each load enters as `T^-T` maps it ([`FamilyTransform::add_load`]), so that the
/// step needs no transform of its whole right-hand side.
pub struct LoadVector<'a> {
    target: Target<'a>,
}

enum Target<'a> {
    Physical(&'a mut [f64]),
    Families {
        transform: FamilyTransform,
        symmetric: &'a mut [f64],
        antisymmetric: &'a mut [f64],
    },
}

impl<'a> LoadVector<'a> {
    /// The physical right-hand side `values` [N, N m].
    pub fn physical(values: &'a mut [f64]) -> Self {
        LoadVector {
            target: Target::Physical(values),
        }
    }

    /// The family vectors `symmetric`, `antisymmetric` (`2 N + S` each) of a two-rail track
    /// with the map `transform`.
    pub fn families(
        transform: FamilyTransform,
        symmetric: &'a mut [f64],
        antisymmetric: &'a mut [f64],
    ) -> Self {
        LoadVector {
            target: Target::Families {
                transform,
                symmetric,
                antisymmetric,
            },
        }
    }

    /// Adds `value` [N, N m] to the load of physical DOF `dof`.
    #[inline(always)]
    pub fn add(&mut self, dof: usize, value: f64) {
        match &mut self.target {
            Target::Physical(values) => values[dof] += value,
            Target::Families {
                transform,
                symmetric,
                antisymmetric,
            } => transform.add_load(dof, value, symmetric, antisymmetric),
        }
    }

    /// Adds a whole load vector `values` [N, N m] of physical DOFs (as long as the model).
    pub fn add_vector(&mut self, values: &[f64]) {
        match &mut self.target {
            Target::Physical(target) => {
                for (t, v) in target.iter_mut().zip(values) {
                    *t += v;
                }
            }
            Target::Families {
                transform,
                symmetric,
                antisymmetric,
            } => {
                for (dof, &v) in values.iter().enumerate() {
                    if v != 0.0 {
                        transform.add_load(dof, v, symmetric, antisymmetric);
                    }
                }
            }
        }
    }

    /// The physical right-hand side, when it is held physically (`None` for families).
    pub fn physical_mut(&mut self) -> Option<&mut [f64]> {
        match &mut self.target {
            Target::Physical(values) => Some(values),
            Target::Families { .. } => None,
        }
    }

    /// The family vectors `(symmetric, antisymmetric)` (`T^-T` of the physical right-hand
    /// side), when the right-hand side is held by families (`None` otherwise): for loads
    /// that are already in family coordinates (the two-rail pads' branches).
    pub fn families_mut(&mut self) -> Option<(&mut [f64], &mut [f64])> {
        match &mut self.target {
            Target::Physical(_) => None,
            Target::Families {
                symmetric,
                antisymmetric,
                ..
            } => Some((symmetric, antisymmetric)),
        }
    }
}

impl LoadSink for LoadVector<'_> {
    #[inline(always)]
    fn add(&mut self, dof: usize, value: f64) {
        LoadVector::add(self, dof, value);
    }
}
