//! Newmark-beta integration of `M a + C v + K u = f(t)`, factor once, step many.
//!
//! With time step `dt` and parameters `beta`, `gamma` (Newmark 1959; Bathe, "Finite Element
//! Procedures", 2nd ed., Table 9.3), each step solves
//!
//! ```text
//! K_eff u_{n+1} = f_{n+1} + M p_n + C q_n,     K_eff = K + a1 C + a0 M
//! p_n = a0 u_n + a2 v_n + a3 a_n,              q_n = a1 u_n + a4 v_n + a5 a_n
//! a0 = 1/(beta dt^2), a1 = gamma/(beta dt), a2 = 1/(beta dt), a3 = 1/(2 beta) - 1,
//! a4 = gamma/beta - 1, a5 = dt/2 (gamma/beta - 2)
//! a_{n+1} = a0 u_{n+1} - p_n,                  v_{n+1} = v_n + dt ((1 - gamma) a_n + gamma a_{n+1})
//! ```
//!
//! The two combined state vectors `p`, `q` make the right-hand side one product by `M` and one by
//! `C`, fused in a single pass. The effective stiffness is formed once from the **same** `M` and
//! `C` that the right-hand side uses (a mismatch makes the average-acceleration scheme unstable
//! after hundreds of steps), and factored once. Unconditional stability needs
//! `2 beta >= gamma >= 1/2` (Hughes, "The Finite Element Method", 1987, sec. 9.1).
//!
//! Two exact solvers of `K_eff`:
//! - [`SolverKind::FaerCholesky`]: faer's sparse Cholesky (AMD ordering), general, the reference;
//! - [`SolverKind::BlockChain`]: the structure of the track. Each sleeper DOF couples only to the
//!   rail deflection above it, so it is eliminated into it (static condensation of a 1x1 block);
//!   what remains is block-tridiagonal in 2x2 rail-node blocks, factored once as a twisted
//!   (two-ended) block `L D L^T` ([`chain::ChainSolver`]) and solved by forward sweeps from both ends
//!   and backward sweeps from the middle. The same structure gives the fused block product for
//!   the right-hand side ([`chain::ChainPairProduct`]). Both are exact: the tests compare the history
//!   with the faer reference to 1e-10.
//!
//! The hot loops are compiled twice, with and without FMA (AVX2 + FMA detected at run time); the
//! two differ only in the last bits of round-off. Every step is allocation-free.
//!
//! - the families of a two-rail track with equal rails ([`families::FamilySolver`]): in
//!   symmetric/antisymmetric coordinates `K_eff`, `M`, `C` are block-diagonal, each block a
//!   one-rail chain with its own support. The combined vectors `p`, `q` are kept in family
//!   coordinates, so a step multiplies and solves the two chains with the loads added through
//!   `T^-T` ([`LoadVector`]), transforms the solution once to the physical displacement and
//!   updates the state with the transforms fused into that pass (exact, compared with faer on
//!   the full two-rail model).
//!
//! Files: this one holds the parameters and the integrator; [`reference`] the faer Cholesky
//! solver, [`chain`] the block-chain matrix, product and twisted factorisation, [`kernels`] the
//! multiply-add kernels compiled with and without FMA.

mod coordinates;
pub mod families;
pub mod flexibility;
pub mod local;
pub mod state;

use nalgebra_sparse::CscMatrix;

use crate::error::{Error, Result};
#[cfg(target_arch = "x86_64")]
use crate::linalg::kernels::Fused;
use crate::linalg::kernels::{has_fma, MultiplyAdd, Plain};
use crate::mesh::Mesh;

pub use crate::linalg::{
    csc_mul_add, ChainAssembly, ChainMatrix, ChainPairProduct, ChainSolver, FaerCholesky,
    SystemMatrix,
};
pub use coordinates::{LoadVector, PhysicalState};
pub use families::{FamilySolver, FamilyTransform};
pub use state::IntegratorState;

/// Newmark parameters and time step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkParameters {
    /// Time step [s].
    pub time_step: f64,
    /// `beta` [-] (1/4: average acceleration, the trapezoidal rule).
    pub beta: f64,
    /// `gamma` [-] (1/2: no numerical damping).
    pub gamma: f64,
}

impl NewmarkParameters {
    /// Average acceleration (`beta = 1/4`, `gamma = 1/2`) with time step `time_step` [s].
    pub fn average_acceleration(time_step: f64) -> Self {
        NewmarkParameters {
            time_step,
            beta: 0.25,
            gamma: 0.5,
        }
    }

    /// Checks `dt > 0` and the unconditional stability condition `2 beta >= gamma >= 1/2`.
    /// Errors name the fields `time_step`, `beta`, `gamma`.
    pub fn validate(&self) -> Result<()> {
        crate::error::require_positive("time_step", self.time_step, "[s]")?;
        if !(self.gamma.is_finite() && self.gamma >= 0.5) {
            return Err(Error::invalid(
                "gamma",
                self.gamma,
                "Newmark is unconditionally stable only for gamma >= 1/2 (and 2 beta >= gamma); \
                 default 0.5",
            ));
        }
        if !(self.beta.is_finite() && 2.0 * self.beta >= self.gamma) {
            return Err(Error::invalid(
                "beta",
                self.beta,
                &format!(
                    "Newmark is unconditionally stable only for 2 beta >= gamma (here gamma = {}, \
                     so beta >= {}); default 0.25",
                    self.gamma,
                    0.5 * self.gamma
                ),
            ));
        }
        Ok(())
    }

    /// Relative period error [-] of this scheme for an undamped oscillation of `frequency` [Hz]:
    /// `T_numerical / T - 1`, positive when the scheme lengthens the period.
    ///
    /// From the amplification matrix of Newmark's method on `u'' + w^2 u = 0` (Hughes, "The
    /// Finite Element Method", 1987, sec. 9.1): with `W = w dt` and `D = 1 + beta W^2`, its
    /// eigenvalues are `A1 +- i sqrt(A2 - A1^2)` with `A1 = 1 - (gamma + 1/2) W^2 / (2 D)`,
    /// `A2 = 1 - (gamma - 1/2) W^2 / D`, so one step advances the phase by
    /// `w_num dt = atan2(sqrt(A2 - A1^2), A1)`. For the trapezoidal rule (`beta = 1/4`,
    /// `gamma = 1/2`) this is `w_num dt = 2 atan(w dt / 2)`, the inverse of the frequency warp
    /// `w = (2 / dt) tan(w_num dt / 2)`; for small steps the error is `(w dt)^2 / 12`.
    /// Infinite where the scheme no longer oscillates at that frequency.
    pub fn period_error(&self, frequency: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * frequency * self.time_step;
        if w == 0.0 {
            return 0.0;
        }
        let d = 1.0 + self.beta * w * w;
        let a1 = 1.0 - (self.gamma + 0.5) * w * w / (2.0 * d);
        let a2 = 1.0 - (self.gamma - 0.5) * w * w / d;
        let discriminant = a2 - a1 * a1;
        if discriminant <= 0.0 {
            return f64::INFINITY;
        }
        w / discriminant.sqrt().atan2(a1) - 1.0
    }

    /// Highest frequency [Hz] up to which the [`period_error`](Self::period_error) stays at or
    /// below `max_error` [-] (e.g. 0.01): the band a run with this step integrates accurately.
    /// Found by bisection (the error grows with frequency) up to the Nyquist frequency
    /// `1 / (2 dt)`, which is returned if the error stays below `max_error` up to there.
    pub fn accurate_band(&self, max_error: f64) -> f64 {
        let nyquist = 0.5 / self.time_step;
        if self.period_error(nyquist) <= max_error {
            return nyquist;
        }
        let (mut low, mut high) = (0.0, nyquist);
        for _ in 0..100 {
            let mid = 0.5 * (low + high);
            if self.period_error(mid) <= max_error {
                low = mid;
            } else {
                high = mid;
            }
        }
        low
    }

    /// The integration constants `[a0, a1, a2, a3, a4, a5]` of the module docs.
    pub fn coefficients(&self) -> [f64; 6] {
        let (dt, b, g) = (self.time_step, self.beta, self.gamma);
        [
            1.0 / (b * dt * dt),
            g / (b * dt),
            1.0 / (b * dt),
            0.5 / b - 1.0,
            g / b - 1.0,
            0.5 * dt * (g / b - 2.0),
        ]
    }
}

/// Which exact solver factors the effective stiffness.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolverKind {
    /// faer sparse Cholesky with AMD ordering: any symmetric positive definite matrix.
    FaerCholesky,
    /// Sleeper condensation and block-tridiagonal `L D L^T` on the track's chain structure.
    BlockChain,
}

/// `a M + b C + K` with the pattern union (both triangles).
pub fn effective_stiffness(
    mass: &CscMatrix<f64>,
    damping: &CscMatrix<f64>,
    stiffness: &CscMatrix<f64>,
    mass_factor: f64,
    damping_factor: f64,
) -> CscMatrix<f64> {
    let n = stiffness.nrows();
    let mut coo = nalgebra_sparse::CooMatrix::new(n, n);
    for (matrix, factor) in [
        (stiffness, 1.0),
        (damping, damping_factor),
        (mass, mass_factor),
    ] {
        for (i, j, &v) in matrix.triplet_iter() {
            coo.push(i, j, factor * v);
        }
    }
    crate::linalg::symmetrized(&CscMatrix::from(&coo))
}

/// The state vectors updated after each solve.
struct State<'a> {
    displacement: &'a [f64],
    velocity: &'a mut [f64],
    acceleration: &'a mut [f64],
    combined_mass: &'a mut [f64],
    combined_damping: &'a mut [f64],
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn update_fma(state: State<'_>, coefficients: [f64; 6], dt: f64, gamma: f64) {
    update_generic::<Fused>(state, coefficients, dt, gamma);
}

/// One DOF of the state update (module docs): from `u_{n+1}`, `v_n`, `a_n` and `p_n`,
/// `a_{n+1} = a0 u_{n+1} - p_n`, `v_{n+1} = v_n + dt ((1 - gamma) a_n + gamma a_{n+1})` and the
/// combined `p_{n+1}`, `q_{n+1}` of the new state; returns `(v_{n+1}, a_{n+1}, p_{n+1},
/// q_{n+1})`. The one formula of the update, for every solver.
#[inline(always)]
fn advance_dof<A: MultiplyAdd>(
    u: f64,
    v: f64,
    a: f64,
    p: f64,
    coefficients: [f64; 6],
    dt: f64,
    gamma: f64,
) -> (f64, f64, f64, f64) {
    let [a0, a1, a2, a3, a4, a5] = coefficients;
    let (g0, g1) = (dt * (1.0 - gamma), dt * gamma);
    let a_new = A::madd(a0, u, -p);
    let v_new = A::madd(g1, a_new, A::madd(g0, a, v));
    let p_new = A::madd(a3, a_new, A::madd(a2, v_new, a0 * u));
    let q_new = A::madd(a5, a_new, A::madd(a4, v_new, a1 * u));
    (v_new, a_new, p_new, q_new)
}

/// The state update of every DOF ([`advance_dof`]).
#[inline(always)]
fn update_generic<A: MultiplyAdd>(state: State<'_>, coefficients: [f64; 6], dt: f64, gamma: f64) {
    for ((((u, v), a), p), q) in state
        .displacement
        .iter()
        .zip(state.velocity.iter_mut())
        .zip(state.acceleration.iter_mut())
        .zip(state.combined_mass.iter_mut())
        .zip(state.combined_damping.iter_mut())
    {
        (*v, *a, *p, *q) = advance_dof::<A>(*u, *v, *a, *p, coefficients, dt, gamma);
    }
}

/// The factored effective stiffness with the product `M p + C q` of the same structure.
enum Solver {
    /// faer's Cholesky, the right-hand side by sparse products.
    Faer {
        solver: FaerCholesky,
        mass: CscMatrix<f64>,
        damping: CscMatrix<f64>,
    },
    /// The twisted block chain and its fused product.
    Chain {
        solver: ChainSolver,
        product: ChainPairProduct,
    },
    /// The two families' chains and products, in family coordinates.
    Families(Box<FamilySolver>),
}

/// The Newmark integrator of one semi-discrete model: factored effective stiffness and state.
pub struct Newmark {
    parameters: NewmarkParameters,
    coefficients: [f64; 6],
    solver: Solver,
    /// The state `u`, `v`, `a` and the combined `p`, `q` (module docs), in the solver's
    /// coordinates: physical, or the families' `T x` (`families` module docs).
    displacement: Vec<f64>,
    velocity: Vec<f64>,
    acceleration: Vec<f64>,
    combined_mass: Vec<f64>,
    combined_damping: Vec<f64>,
    /// The right-hand side and solution of a step (swapped with the displacement).
    work: Vec<f64>,
    /// Families only: the physical displacement of a step split for local nonlinearities
    /// (the trial `u*` after [`Newmark::predict`], corrected, then `u_{n+1}`); empty otherwise.
    physical: Vec<f64>,
    /// Number of physical DOFs.
    dofs: usize,
    steps: usize,
    fma: bool,
}

impl Newmark {
    /// Assembles and factors `K_eff` once. `mesh` is needed for [`SolverKind::BlockChain`]
    /// unless the three matrices are held in chain form (it describes the DOF numbering); the
    /// state starts at rest. Matrices in chain form are used as they are by the block solver
    /// (no sparse column copy is made).
    pub fn new<S: SystemMatrix + ?Sized>(
        mass: &S,
        damping: &S,
        stiffness: &S,
        parameters: NewmarkParameters,
        solver: SolverKind,
        mesh: Option<&Mesh>,
    ) -> Result<Self> {
        parameters.validate()?;
        let coefficients = parameters.coefficients();
        let n = stiffness.dim();
        let solver = match solver {
            SolverKind::FaerCholesky => {
                let (mass, damping) = (mass.csc(), damping.csc());
                let effective = effective_stiffness(
                    mass,
                    damping,
                    stiffness.csc(),
                    coefficients[0],
                    coefficients[1],
                );
                Solver::Faer {
                    solver: FaerCholesky::new(&effective)?,
                    mass: mass.clone(),
                    damping: damping.clone(),
                }
            }
            SolverKind::BlockChain => {
                let extracted;
                let [m, c, k] = match (mass.chain(), damping.chain(), stiffness.chain()) {
                    (Some(m), Some(c), Some(k)) => [m, c, k],
                    _ => {
                        let mesh = mesh.ok_or_else(|| {
                            Error::Numerical("the block chain solver needs the mesh".into())
                        })?;
                        extracted = [
                            ChainMatrix::from_csc(mass.csc(), mesh)?,
                            ChainMatrix::from_csc(damping.csc(), mesh)?,
                            ChainMatrix::from_csc(stiffness.csc(), mesh)?,
                        ];
                        [&extracted[0], &extracted[1], &extracted[2]]
                    }
                };
                let effective = ChainMatrix::combination(k, coefficients[1], c, coefficients[0], m);
                Solver::Chain {
                    solver: ChainSolver::new(&effective)?,
                    product: ChainPairProduct::new(m, c),
                }
            }
        };
        Ok(Self::from_parts(parameters, coefficients, solver, n))
    }

    /// As [`Newmark::new`] for a two-rail track, solved exactly by its symmetric and
    /// antisymmetric one-rail chains ([`families`]); `mass`, `damping`, `stiffness` are the
    /// physical two-rail matrices (for the initial state), `families` their decomposition on
    /// the one-rail `mesh`. The state is held in the families' coordinates (read it through
    /// [`Newmark::state`]).
    pub fn with_families(
        stiffness: &CscMatrix<f64>,
        families: &crate::fe::two_rails::FamilyModels,
        mesh: &Mesh,
        parameters: NewmarkParameters,
    ) -> Result<Self> {
        parameters.validate()?;
        let coefficients = parameters.coefficients();
        let solver = FamilySolver::new(families, mesh, coefficients[0], coefficients[1])?;
        let n = stiffness.nrows();
        if solver.dof_count() != n {
            return Err(Error::Numerical(format!(
                "the family solver has {} DOFs, the model {n}",
                solver.dof_count()
            )));
        }
        let family_length = 2 * solver.transform().family_dof_count();
        let mut newmark = Self::from_parts(
            parameters,
            coefficients,
            Solver::Families(Box::new(solver)),
            n,
        );
        for v in [
            &mut newmark.displacement,
            &mut newmark.velocity,
            &mut newmark.acceleration,
            &mut newmark.combined_mass,
            &mut newmark.combined_damping,
            &mut newmark.work,
        ] {
            *v = vec![0.0; family_length];
        }
        newmark.physical = vec![0.0; n];
        Ok(newmark)
    }

    fn from_parts(
        parameters: NewmarkParameters,
        coefficients: [f64; 6],
        solver: Solver,
        n: usize,
    ) -> Self {
        Newmark {
            parameters,
            coefficients,
            solver,
            displacement: vec![0.0; n],
            velocity: vec![0.0; n],
            acceleration: vec![0.0; n],
            combined_mass: vec![0.0; n],
            combined_damping: vec![0.0; n],
            work: vec![0.0; n],
            physical: Vec::new(),
            dofs: n,
            steps: 0,
            fma: has_fma(),
        }
    }

    /// Sets the state: displacement [m, rad] and velocity [m/s, rad/s]; the acceleration is
    /// computed from the equation of motion, `M a = f - C v - K u` (one solve with `M`).
    pub fn set_state<S: SystemMatrix + ?Sized>(
        &mut self,
        mass: &S,
        damping: &S,
        stiffness: &S,
        displacement: &[f64],
        velocity: &[f64],
        force: &[f64],
    ) -> Result<()> {
        let n = self.dofs;
        if displacement.len() != n || velocity.len() != n || force.len() != n {
            return Err(Error::Numerical("state vectors of the wrong length".into()));
        }
        let mut residual: Vec<f64> = force.to_vec();
        let minus_u: Vec<f64> = displacement.iter().map(|x| -x).collect();
        let minus_v: Vec<f64> = velocity.iter().map(|x| -x).collect();
        stiffness.mul_add(&minus_u, &mut residual);
        damping.mul_add(&minus_v, &mut residual);
        if residual.iter().any(|r| *r != 0.0) {
            mass.solve_positive_definite(&mut residual)?;
        }
        match self.family_transform() {
            Some(t) => {
                let m = t.family_dof_count();
                for (physical, family) in [
                    (displacement, &mut self.displacement),
                    (velocity, &mut self.velocity),
                    (&residual[..], &mut self.acceleration),
                ] {
                    let (s, a) = family.split_at_mut(m);
                    t.forward(physical, s, a, false);
                }
                self.physical.copy_from_slice(displacement);
            }
            None => {
                self.displacement.copy_from_slice(displacement);
                self.velocity.copy_from_slice(velocity);
                self.acceleration.copy_from_slice(&residual);
            }
        }
        self.update_combined();
        self.steps = 0;
        Ok(())
    }

    /// The combined vectors `p`, `q` of the state (module docs), in the solver's coordinates
    /// (the map is linear and the same for every vector).
    fn update_combined(&mut self) {
        let [a0, a1, a2, a3, a4, a5] = self.coefficients;
        for i in 0..self.displacement.len() {
            let (u, v, a) = (self.displacement[i], self.velocity[i], self.acceleration[i]);
            self.combined_mass[i] = a0 * u + a2 * v + a3 * a;
            self.combined_damping[i] = a1 * u + a4 * v + a5 * a;
        }
    }

    /// The map to the family coordinates when the step is solved by families.
    fn family_transform(&self) -> Option<FamilyTransform> {
        match &self.solver {
            Solver::Families(solver) => Some(solver.transform()),
            _ => None,
        }
    }

    /// Advances one step. `add_force` must add the load vector at the new time `f_{n+1}` [N, N m]
    /// into the right-hand side it is given, by physical DOF ([`LoadVector::add`]).
    /// Allocation-free. Equal to [`Newmark::predict`] followed by [`Newmark::commit`].
    pub fn step(&mut self, add_force: impl FnOnce(&mut LoadVector<'_>)) {
        self.solve_step(add_force);
        self.update_state();
    }

    /// First half of a step with local nonlinearities (contacts): solves
    /// `K_eff u* = f_{n+1} + M p_n + C q_n` for the trial displacement `u*` of the linear
    /// model, which [`Newmark::trial_displacement_mut`] then exposes. The caller adds the
    /// response to its local forces (`u_{n+1} = u* + K_eff^-1 N F`, exact because the step is
    /// linear in the load) and calls [`Newmark::commit`]. Allocation-free.
    pub fn predict(&mut self, add_force: impl FnOnce(&mut LoadVector<'_>)) {
        self.solve_step(add_force);
        if let Solver::Families(solver) = &self.solver {
            // The contacts read and correct the physical trial displacement.
            let transform = solver.transform();
            let (s, a) = self.work.split_at(transform.family_dof_count());
            transform.backward(s, a, &mut self.physical, true);
        }
    }

    /// Solves the step's `K_eff u_{n+1} = f_{n+1} + M p_n + C q_n`: the solution is the new
    /// displacement (swapped in) for the physical solvers, the families' vector in `work` for
    /// families (swapped in by the state update). Allocation-free.
    fn solve_step(&mut self, add_force: impl FnOnce(&mut LoadVector<'_>)) {
        match &mut self.solver {
            Solver::Families(solver) => {
                // Family coordinates throughout (`families` module docs): the products' output
                // is the families' right-hand side, the loads enter through `T^-T`.
                solver.family_product(&self.combined_mass, &self.combined_damping, &mut self.work);
                let transform = solver.transform();
                {
                    let (s, a) = self.work.split_at_mut(transform.family_dof_count());
                    add_force(&mut LoadVector::families(transform, s, a));
                }
                solver.solve_family_in_place(&mut self.work);
            }
            Solver::Chain { solver, product } => {
                product.apply(&self.combined_mass, &self.combined_damping, &mut self.work);
                add_force(&mut LoadVector::physical(&mut self.work));
                solver.solve_in_place(&mut self.work);
                // The solution is the new displacement (the old one is not needed).
                std::mem::swap(&mut self.displacement, &mut self.work);
            }
            Solver::Faer {
                solver,
                mass,
                damping,
            } => {
                self.work.fill(0.0);
                csc_mul_add(mass, &self.combined_mass, &mut self.work);
                csc_mul_add(damping, &self.combined_damping, &mut self.work);
                add_force(&mut LoadVector::physical(&mut self.work));
                solver.solve_in_place(&mut self.work);
                std::mem::swap(&mut self.displacement, &mut self.work);
            }
        }
    }

    /// The displacement of the step being taken [m, rad], between [`Newmark::predict`] and
    /// [`Newmark::commit`]: the trial `u*`, to be corrected in place.
    pub fn trial_displacement_mut(&mut self) -> &mut [f64] {
        match &self.solver {
            Solver::Families(_) => &mut self.physical,
            _ => &mut self.displacement,
        }
    }

    /// The physical trial displacement `u*` [m, rad] between [`Newmark::predict`] and
    /// [`Newmark::commit`] (as corrected so far).
    pub fn trial_displacement(&self) -> &[f64] {
        match &self.solver {
            Solver::Families(_) => &self.physical,
            _ => &self.displacement,
        }
    }

    /// Second half of a step: takes the (corrected) displacement as `u_{n+1}` and updates
    /// velocity, acceleration and the combined vectors of the next right-hand side.
    pub fn commit(&mut self) {
        if let Solver::Families(solver) = &self.solver {
            // The corrected physical displacement back to the families' coordinates.
            let transform = solver.transform();
            let (s, a) = self.work.split_at_mut(transform.family_dof_count());
            transform.forward(&self.physical, s, a, false);
        }
        self.update_state();
    }

    /// The state update after a solve, in the solver's coordinates (the update is the same
    /// for every DOF and linear, so it is that of the families' vectors as well; their new
    /// displacement is swapped in from `work` first). Allocation-free.
    fn update_state(&mut self) {
        let coefficients = self.coefficients;
        let (dt, gamma) = (self.parameters.time_step, self.parameters.gamma);
        self.steps += 1;
        if let Solver::Families(_) = &self.solver {
            std::mem::swap(&mut self.displacement, &mut self.work);
        }
        let state = State {
            displacement: &self.displacement,
            velocity: &mut self.velocity,
            acceleration: &mut self.acceleration,
            combined_mass: &mut self.combined_mass,
            combined_damping: &mut self.combined_damping,
        };
        #[cfg(target_arch = "x86_64")]
        if self.fma {
            // SAFETY: the CPU has AVX2 and FMA (checked at construction).
            unsafe { update_fma(state, coefficients, dt, gamma) };
            return;
        }
        update_generic::<Plain>(state, coefficients, dt, gamma);
    }

    /// Chooses the kernels of the step: `true` for the AVX2 + FMA ones (taken only where the
    /// CPU has them, which is the default there), `false` for the portable scalar ones (the
    /// only ones elsewhere). Both are exact; they differ in round-off only. For tests and
    /// comparisons.
    pub fn set_fma(&mut self, fma: bool) {
        self.fma = fma && has_fma();
        match &mut self.solver {
            Solver::Chain { solver, product } => {
                solver.set_fma(fma);
                product.set_fma(fma);
            }
            Solver::Families(solver) => solver.set_fma(fma),
            Solver::Faer { .. } => {}
        }
    }

    /// True when the step runs the AVX2 + FMA kernels.
    pub fn uses_fma(&self) -> bool {
        self.fma
    }

    /// The state read by physical DOF (any solver): probes, envelopes, snapshots.
    pub fn state(&self) -> PhysicalState<'_> {
        PhysicalState::new(self.family_transform(), &self.displacement, &self.velocity)
    }

    /// Number of physical DOFs.
    pub fn dof_count(&self) -> usize {
        self.dofs
    }

    /// Displacement vector [m, rad] in the solver's coordinates: physical, except for a
    /// two-rail track solved by its families ([`Newmark::with_families`]), whose vectors are
    /// the families' `T u` (read physical values through [`Newmark::state`]). Between
    /// [`Newmark::predict`] and [`Newmark::commit`] the physical solvers hold the trial here
    /// ([`Newmark::trial_displacement`] for every solver).
    pub fn displacement(&self) -> &[f64] {
        &self.displacement
    }

    /// Velocity vector [m/s, rad/s], in the solver's coordinates (as
    /// [`Newmark::displacement`]).
    pub fn velocity(&self) -> &[f64] {
        &self.velocity
    }

    /// Acceleration vector [m/s^2, rad/s^2], in the solver's coordinates (as
    /// [`Newmark::displacement`]).
    pub fn acceleration(&self) -> &[f64] {
        &self.acceleration
    }

    /// Solves `K_eff x = rhs` in place with the factored effective stiffness (e.g. the response
    /// of the model to a unit local force, once at setup). Allocation-free.
    pub fn solve_effective(&mut self, rhs: &mut [f64]) {
        match &mut self.solver {
            Solver::Chain { solver, .. } => solver.solve_in_place(rhs),
            Solver::Faer { solver, .. } => solver.solve_in_place(rhs),
            Solver::Families(solver) => solver.solve_in_place(rhs),
        }
    }

    /// `dv_{n+1} / du_{n+1} = gamma / (beta dt)` [1/s]: the new velocity is
    /// `velocity_slope() u_{n+1} + velocity_offset(dof)` (module docs), so a local force that
    /// depends on a velocity is a function of the displacement within the step.
    pub fn velocity_slope(&self) -> f64 {
        self.coefficients[1]
    }

    /// `v_n + dt (1 - gamma) a_n - dt gamma p_n` [m/s] of DOF `dof`: the part of the new
    /// velocity that does not depend on the new displacement (valid between
    /// [`Newmark::predict`] and [`Newmark::commit`], and before `predict`).
    pub fn velocity_offset(&self, dof: usize) -> f64 {
        let (dt, gamma) = (self.parameters.time_step, self.parameters.gamma);
        let at = |x: &[f64]| coordinates::physical_component(self.family_transform(), x, dof);
        at(&self.velocity) + dt * (1.0 - gamma) * at(&self.acceleration)
            - dt * gamma * at(&self.combined_mass)
    }

    /// Copies the evolving state (`u`, `v`, `a`, the combined `p`, `q`, in the solver's
    /// coordinates, the families' physical displacement, the step count) into `into`
    /// (allocation-free once `into` has the lengths): for a checkpoint of the run.
    pub fn save_state(&self, into: &mut IntegratorState) {
        use crate::linalg::copy_into;
        copy_into(&mut into.displacement, &self.displacement);
        copy_into(&mut into.velocity, &self.velocity);
        copy_into(&mut into.acceleration, &self.acceleration);
        copy_into(&mut into.combined_mass, &self.combined_mass);
        copy_into(&mut into.combined_damping, &self.combined_damping);
        copy_into(&mut into.physical, &self.physical);
        into.steps = self.steps;
    }

    /// Sets the state saved by [`Newmark::save_state`] of an integrator of the same model: the
    /// next step is then bit for bit the one the saved integrator would have taken. Errors
    /// when a vector's length is not this integrator's.
    pub fn restore_state(&mut self, from: &IntegratorState) -> Result<()> {
        use crate::linalg::restore_into;
        restore_into(&mut self.displacement, &from.displacement, "displacement")?;
        restore_into(&mut self.velocity, &from.velocity, "velocity")?;
        restore_into(&mut self.acceleration, &from.acceleration, "acceleration")?;
        restore_into(&mut self.combined_mass, &from.combined_mass, "vector p")?;
        restore_into(
            &mut self.combined_damping,
            &from.combined_damping,
            "vector q",
        )?;
        restore_into(&mut self.physical, &from.physical, "physical displacement")?;
        self.steps = from.steps;
        Ok(())
    }

    /// Steps taken since the state was set.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The parameters.
    pub fn parameters(&self) -> NewmarkParameters {
        self.parameters
    }
}
