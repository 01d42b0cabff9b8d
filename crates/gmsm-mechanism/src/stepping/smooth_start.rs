//! The smooth start: the first step's history on the integrator's smooth solution.
//!
//! Newmark and generalized-α, started from the exact velocities and accelerations, are off
//! their smooth solution by `O(Δt² w⃛)` in the velocities and `O(Δt w⃛)` in `a`
//! ([`Scheme::smooth_offsets`]). Where the constraints fix the positions (a drive, a rigid link,
//! an inextensible one) that excites the oscillation of period `2Δt` that such a system leaves
//! the scheme, and the forces that hold the positions carry it: the torque of a crank driven at
//! constant speed (tests/suite/reactions.rs). Along the motions the joints leave free, the
//! dynamics decide the positions and the exact start is the right one: a link spinning freely
//! given the velocity offset keeps it, as a kinetic energy `(ω Δt)²/6` low. So the history gets its
//! offsets only along the constrained motions ([`constrained_part`]): what the joints, the
//! drives and a rigid link's rigidity fix.
//!
//! The jerk `w⃛(0)` comes from steps of the linear-acceleration scheme (`β = 1/6`, `γ = 1/2`:
//! exact for a cubic motion, whether the constraints or the inertia decide it) from the
//! consistent start, `(ẅ(τ) − ẅ(0)) / τ = w⃛ + O(τ)` at every point, at `τ = Δt/2` and `Δt`,
//! extrapolated (second order, so that Newmark's undamped oscillation is not fed by the
//! first-order error). Where the two differ by more than [`SMOOTH_JERK`] of it the motion is not
//! smooth on the scale of `Δt` (a sudden load rings the links), and none is taken.
//!
//! Only the start is moved: a later change of the step length (a recovery's halves, a release's
//! sub-steps) leaves the history where it is.

use super::simulation::Simulation;
use super::solver::{stiffness_exponent, subintervals_from_rest};
use super::velocities::{RigidVelocity, constrained_part};
use crate::error::SimError;
use crate::integrator::Scheme;

/// How far apart the jerks of steps `Δt/2` and `Δt` may be, relative to their extrapolation,
/// for the motion to count as smooth at a point: their difference is the extrapolation's
/// `O(Δt)` correction, a few per cent of a resolved motion.
const SMOOTH_JERK: f64 = 0.25;

impl Simulation {
    /// The jerk at `t = 0` of every history array (module docs), in the order of
    /// [`history_arrays`](Self::history_arrays); `z` the initial velocities.
    pub(super) fn initial_jerk(&self, z: Option<&[RigidVelocity]>) -> Result<Vec<Vec<f64>>, SimError> {
        let linear = Scheme { alpha_m: 0.0, alpha_f: 0.0, gamma: 0.5, beta: 1.0 / 6.0 };
        let dt = self.problem.dt;
        let start = self.history_arrays(|f| &f.acc);
        let jerk_over = |tau: f64| {
            // A step from rest, stiffer than the run's: enough subintervals on the run's points.
            let lambda = stiffness_exponent(&self.problem.model, linear.ca(tau));
            let grid = self.state.grid.split_to(subintervals_from_rest(lambda));
            let copy =
                self.trial_step(grid.subintervals(), grid.rk4_step(), tau, linear, z).map_err(|e| {
                    SimError::Setup(format!("consistent start (the jerk's step {tau:.1e} s): {e}"))
                })?;
            let acc = self.sampled(&copy, |f| &f.acc);
            Ok::<_, SimError>(
                acc.iter()
                    .zip(&start)
                    .map(|(a, a0)| a.iter().zip(a0).map(|(a, a0)| (a - a0) / tau).collect())
                    .collect::<Vec<Vec<f64>>>(),
            )
        };
        let (full, half) = (jerk_over(dt)?, jerk_over(0.5 * dt)?);
        Ok(half
            .iter()
            .zip(&full)
            .map(|(h, g)| {
                h.iter()
                    .zip(g)
                    .map(|(h, g)| {
                        let extrapolated = 2.0 * h - g;
                        if (h - g).abs() <= SMOOTH_JERK * extrapolated.abs() { extrapolated } else { 0.0 }
                    })
                    .collect()
            })
            .collect())
    }

    /// Puts the history on the smooth solution of the run's steps along the constrained
    /// motions (module docs).
    pub(super) fn smooth_start(&mut self, jerk: &[Vec<f64>]) -> Result<(), SimError> {
        let h = self.problem.dt;
        let (p, q) = self.problem.scheme.smooth_offsets();
        let constrained = constrained_part(&self.problem.model, &self.problem.joints, &self.state, jerk)?;
        for (f, j) in self.state.fields_mut().zip(&constrained) {
            for ((v, a), j) in f.v.iter_mut().zip(&mut f.a).zip(j) {
                *v += p * h * h * j;
                *a += q * h * j;
            }
        }
        Ok(())
    }
}
