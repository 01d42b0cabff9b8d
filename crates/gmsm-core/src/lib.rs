//! # gmsm-core: ODE marchers, multiple shooting and Newton on faer
//!
//! The numerical core of gmsm. It solves two-point boundary value problems
//!
//! ```text
//! q_i'(u) = f_i(u, q_i),  i = 1..ℓ,   u ∈ [0, 1],     g(q(0), q(1)) = 0
//! ```
//!
//! by the multiple shooting method: cut `[0, 1]` into `N` subintervals, take the states at
//! their starts as unknowns, march each subinterval with RK4 and drive boundary and continuity
//! residuals to zero with Newton. It knows nothing about beams; `gmsm-mechanism` builds the
//! planar-link equations on top of it.
//!
//! The main types: [`OdeSystem`] (the right-hand side), [`MultipleShooting`] (the shooting
//! problem of a set of systems and their [`BoundaryConditions`]), [`Newton`] with its
//! [`NewtonOptions`], and [`LinearSolver`] (dense, sparse or block LU behind one interface). The
//! modules below each say in a line what they hold; `docs/architecture.md` in the repository
//! maps every job to its file.
//!
//! ## Example: a linear BVP solved in one Newton step
//!
//! `y'' = -y`, `y(0) = 0`, `y(1) = 1`: the exact solution is `sin u / sin 1`.
//!
//! ```
//! use gmsm_core::*;
//!
//! struct Ends;
//! impl BoundaryConditions for Ends {
//!     fn len(&self) -> usize { 2 }
//!     fn residual(&self, q0: &[f64], q1: &[f64], g: &mut [f64]) {
//!         g[0] = q0[0];
//!         g[1] = q1[0] - 1.0;
//!     }
//! }
//!
//! let ode = [FnSystem::new(2, |_u, q: &[f64], dq: &mut [f64]| {
//!     dq[0] = q[1];
//!     dq[1] = -q[0];
//! })];
//! let options = ShootingOptions { subintervals: 4, max_step: 0.01 };
//! let mut problem = MultipleShooting::new(&ode, &Ends, options)?;
//! let mut x = problem.guess_from(|_u, q| q.fill(0.0));
//! let stats = Newton::new(NewtonOptions::default())?.solve(&mut problem, &mut x)?;
//! assert_eq!(stats.iterations, 1);
//! let slope = x[1]; // y'(0) = 1 / sin 1
//! assert!((slope - 1.0 / 1f64.sin()).abs() < 1e-9);
//! # Ok::<(), gmsm_core::Error>(())
//! ```
//!
//! ## Limits
//! - Fixed-step RK4 only: accuracy is set by the step, which the caller chooses (the error is
//!   `O(d⁴)`).
//! - The boundary Jacobian defaults to finite differences; supply
//!   [`BoundaryConditions::jacobian`] and [`BoundaryConditions::pattern`] for speed.
//!
//! Reference: Lan, Lee, Liou, "Dynamics of highly elastic mechanisms using the generalized
//! multiple shooting method", Mech. Mach. Theory 44 (2009) 2164–2178.

pub mod error;
pub mod linalg;
pub mod march;
pub mod newton;
pub mod ode;
pub mod roots;
pub mod shooting;
pub mod stats;
pub mod testing;

pub use error::{Error, Failure, NotConverged};
pub use linalg::{AUTO_BORDERED_MAX_BLOCK, AUTO_DENSE_MAX, LinearSolver, LinearSolverKind};
pub use march::{March, Rk4Workspace, Span, rk4, rk4_march, rk4_march_variational, steps_for};
pub use newton::{JacobianUpdate, Newton, NewtonOptions, NonlinearProblem, RelativeTolerance};
pub use ode::{FnSystem, FnSystemWithJacobian, OdeSystem, TangentProduct, finite_difference_jacobian};
pub use roots::Illinois;
pub use shooting::{
    BoundaryConditions, MultipleShooting, ShootingBuffers, ShootingOptions,
    finite_difference_boundary_jacobian,
};
pub use stats::{MarchStats, SolveStats};
