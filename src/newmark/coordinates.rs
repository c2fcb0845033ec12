//! The integrator's vectors as the model sees them, whatever coordinates the solver holds them
//! in: the right-hand side of a step, into which loads are added by physical DOF
//! ([`LoadVector`]), and the state, read by physical DOF ([`PhysicalState`]). Physical for
//! the one-rail solvers and faer; the families' coordinates `x' = T x` for a two-rail track
//! solved by its families ([`crate::newmark::families`]).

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

/// The state of the integrator read by physical DOF [m, rad; m/s, rad/s]: the vectors
/// themselves for the physical solvers, the family vectors through `T^-1` for a two-rail track
/// solved by its families (one entry at a time: readers that need a few DOFs per step, probes
/// and envelopes, never form the whole physical vector). Cheap to copy.
#[derive(Debug, Clone, Copy)]
pub struct PhysicalState<'a> {
    transform: Option<FamilyTransform>,
    displacement: &'a [f64],
    velocity: &'a [f64],
}

impl<'a> PhysicalState<'a> {
    /// The state of vectors `displacement`, `velocity` in the coordinates of `transform`
    /// (`None`: physical).
    pub fn new(
        transform: Option<FamilyTransform>,
        displacement: &'a [f64],
        velocity: &'a [f64],
    ) -> Self {
        PhysicalState {
            transform,
            displacement,
            velocity,
        }
    }

    #[inline(always)]
    fn component(&self, x: &[f64], dof: usize) -> f64 {
        physical_component(self.transform, x, dof)
    }

    /// Displacement of physical DOF `dof` [m, rad].
    #[inline(always)]
    pub fn displacement(&self, dof: usize) -> f64 {
        self.component(self.displacement, dof)
    }

    /// Velocity of physical DOF `dof` [m/s, rad/s].
    #[inline(always)]
    pub fn velocity(&self, dof: usize) -> f64 {
        self.component(self.velocity, dof)
    }

    /// Entry `family_dof` of both family vectors `(symmetric, antisymmetric)` of the
    /// displacement `T u` of a two-rail track with the map `transform`: stored as such when
    /// the state is held by families, through `T` when it is physical (the faer reference).
    #[inline(always)]
    pub fn family_components(&self, transform: &FamilyTransform, family_dof: usize) -> (f64, f64) {
        match self.transform {
            Some(t) => {
                let x = self.displacement;
                (x[family_dof], x[t.family_dof_count() + family_dof])
            }
            None => transform.family_components(self.displacement, family_dof),
        }
    }

    /// The physical displacement vector [m, rad] when the state is held physically (`None`
    /// for families: see [`PhysicalState::displacement_into`]).
    pub fn physical_displacement(&self) -> Option<&'a [f64]> {
        self.transform.is_none().then_some(self.displacement)
    }

    /// Number of physical DOFs.
    pub fn dof_count(&self) -> usize {
        match self.transform {
            None => self.displacement.len(),
            Some(t) => t.dof_count(),
        }
    }

    /// The whole physical displacement vector [m, rad] into `out` (as long as
    /// [`PhysicalState::dof_count`]). Allocation-free.
    pub fn displacement_into(&self, out: &mut [f64]) {
        self.vector_into(self.displacement, out);
    }

    /// The whole physical velocity vector [m/s, rad/s] into `out`. Allocation-free.
    pub fn velocity_into(&self, out: &mut [f64]) {
        self.vector_into(self.velocity, out);
    }

    fn vector_into(&self, x: &[f64], out: &mut [f64]) {
        match self.transform {
            None => out.copy_from_slice(x),
            Some(t) => {
                let (s, a) = x.split_at(t.family_dof_count());
                t.backward(s, a, out, true);
            }
        }
    }

    /// True when every stored displacement is finite (in either coordinates: the transform
    /// keeps finiteness).
    pub fn displacement_is_finite(&self) -> bool {
        self.displacement.iter().all(|x| x.is_finite())
    }

    /// True when the stored displacement at its first, middle and last entries is finite: the
    /// cheap check of every step (a blow-up reaches them all within a few steps).
    pub fn displacement_samples_are_finite(&self) -> bool {
        let u = self.displacement;
        u[0].is_finite() && u[u.len() / 2].is_finite() && u[u.len() - 1].is_finite()
    }
}

/// Physical component `dof` of the vector `x` held in the coordinates of `transform` (`None`:
/// physical; families: through `T^-1`).
#[inline(always)]
pub(super) fn physical_component(transform: Option<FamilyTransform>, x: &[f64], dof: usize) -> f64 {
    match transform {
        None => x[dof],
        Some(t) => {
            let (s, a) = x.split_at(t.family_dof_count());
            t.physical_component(s, a, dof)
        }
    }
}
