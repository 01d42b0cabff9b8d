//! Time stepping: each step a two-point boundary value problem in arc length.
//!
//! # The time discretisation
//! One implementation covers both integrators, in the Arnold–Brüls form of generalized-α
//! (Newmark is `αm = αf = 0`, `γ = a1`, `β = a2/2`). For every field `w ∈ {x, y, ψ}` at every
//! history point, with `a` the acceleration-like variable and `ẅ` the true acceleration,
//!
//! ```text
//! w_{n+1} = w_n + Δt v_n + Δt² ((½ − β) a_n + β a_{n+1})
//! v_{n+1} = v_n + Δt ((1 − γ) a_n + γ a_{n+1})
//! (1 − αm) a_{n+1} + αm a_n = (1 − αf) ẅ_{n+1} + αf ẅ_n
//! ```
//!
//! Eliminating `a_{n+1}` leaves `ẅ_{n+1} = c_a w_{n+1} − r_n(u)` and `ẇ_{n+1} = c_v w_{n+1} −
//! s_n(u)`: affine in the unknown position, with `r_n`, `s_n` from the stored history. The link
//! ODE ([`crate::link`]) reads them on the RK4 half-step grid.
//!
//! # History on the marcher's grid
//! The history enters the ODE multiplied by `c_a ∝ 1/Δt²`, so its values at the RK4 half steps
//! must be fourth-order accurate: they are cubic Hermite interpolants of the converged grid
//! states with their derivatives `f(u, q)` (a linear interpolation ruins soft links).
//!
//! # Starting
//! When loads act at `t = 0` (gravity, applied forces, a released hold) the zero initial
//! accelerations of the paper's Eq. 12 are wrong and delay the response by about `Δt/2`. The
//! consistent accelerations come from a pre-step of length `τ ≪ Δt` with `β = ½`, which makes
//! `a(τ) = 2 (w(τ) − w(0)) / τ²` the acceleration at `t = 0+` to `O(τ)`.
//!
//! # The pieces
//! A [`Simulation`] is three values, each of one job, as diffsol splits its solvers: the
//! *problem* (the model and its time discretisation: the link ODEs and joint equations every step
//! solves), the *stepper* (one step: its Newton solve, its workspace and the work counts) and the
//! *run state* ([`RunState`], everything that evolves: a checkpoint is a clone,
//! [`Simulation::checkpoint`] and [`Simulation::set_state`]). The start-up, the recovery of failed
//! steps and the diagnostics orchestrate them, one file each.
//!
//! | piece | file |
//! |---|---|
//! | the facade: construction, a step with its recovery and checks, runs, what a caller reads | `simulation.rs` |
//! | the problem: model, integrator, link ODEs and joint equations | `problem.rs` |
//! | the run state, one cloneable value (a checkpoint is a clone) | `state.rs` |
//! | the stepper: one time step's Newton solve and what it advances | `stepper.rs` |
//! | start-up: holds, consistent start, release sub-steps | `startup.rs` |
//! | initial velocities: the rigid-body velocity field the joints and drives imply at `t = 0` | `velocities.rs` |
//! | recovery of a failed step: halved steps, more subintervals | `recovery.rs` |
//! | stops and contacts: their switches located in a step, impacts | `impacts.rs` |
//! | energy guard, instability check and its verdicts | `diagnostics.rs` |
//! | what the diagnostics remember between steps (signal, checkpoints) | `watch.rs` |
//! | stiffness, automatic `N`, Newton settings of a step | `solver.rs` |

mod checkpoint;
pub mod diagnostics;
mod impacts;
mod problem;
mod recovery;
mod simulation;
mod smooth_start;
mod solver;
mod startup;
mod state;
mod stepper;
mod velocities;
mod watch;

pub use self::checkpoint::{Checkpoint, fingerprint};
pub use self::simulation::Simulation;
pub use self::solver::{
    COARSE_LAMBDA_PER_RK4_STEP, MAX_AUTO_SUBINTERVALS, MAX_LAMBDA_PER_RK4_STEP, MAX_LAMBDA_PER_SUBINTERVAL,
    auto_subintervals, auto_subintervals_for, bending_exponent, shifted_step_limit, stiffness_exponent,
    subintervals_from_rest,
};
pub use self::state::RunState;

#[cfg(test)]
mod tests;
