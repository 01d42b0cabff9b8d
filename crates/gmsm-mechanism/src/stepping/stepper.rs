//! The stepper: one time step of length `h` (the history loaded into the problem, Newton from the
//! extrapolated guess, the fields and the input work advanced), its Newton solver and workspace,
//! and the work counts of the run.

use gmsm_core::{MultipleShooting, Newton, ShootingBuffers, SolveStats};

use super::problem::Problem;
use super::solver::residual_tolerance;
use super::state::RunState;
use crate::error::SimError;
use crate::grid::fill_profiles;
use crate::integrator::Scheme;
use crate::link::{PSI, X, Y};
use crate::observe::{Configuration, damping_power, generalized_loads};
use crate::results::RunStats;

/// What takes a step: the Newton solver, the storage handed from each step's shooting problem
/// to the next, and the statistics.
pub(super) struct Stepper {
    pub(super) newton: Newton,
    pub(super) buffers: ShootingBuffers,
    pub(super) stats: RunStats,
}

impl Stepper {
    /// Takes a step of `h` with `scheme` from `state`; on failure `state` is unchanged.
    pub(super) fn take_step(
        &mut self,
        problem: &mut Problem,
        state: &mut RunState,
        h: f64,
        scheme: Scheme,
    ) -> Result<(), SimError> {
        let t_new = state.t + h;
        let c = problem.load_step(state, h, scheme);
        self.newton
            .set_residual_tol(residual_tolerance(&problem.model, c.ca))
            .map_err(|e| SimError::Setup(e.to_string()))?;
        let mut guess = state.predictor.guess(&state.mu);
        let failed = |source| SimError::StepFailed { t: t_new, step: state.step + 1, source };
        let buffers = std::mem::take(&mut self.buffers);
        let mut shooting =
            MultipleShooting::with_buffers(&problem.links, &problem.joints, state.grid.shooting, buffers)
                .map_err(|e| SimError::Setup(e.to_string()))?;
        let solved = self.newton.solve(&mut shooting, &mut guess).map_err(failed)?;
        // Newton's last residual was marched from the solution: its grid comes for free.
        let states = shooting.profile_states(&guess).map_err(failed)?;
        fill_profiles(state.links.iter_mut().map(|s| &mut s.profile), &problem.links, states);
        self.buffers = shooting.into_buffers();
        self.record_stats(&solved);
        if problem.links.iter().any(|l| l.marched_shifted()) {
            self.stats.shifted_steps += 1;
        }
        state.predictor.push(std::mem::replace(&mut state.mu, guess));
        for s in &mut state.links {
            for k in 0..s.x.w.len() {
                let q = s.profile.at(k);
                let (x, y, p) = (q[X], q[Y], q[PSI]);
                s.x.advance(k, x, &c);
                s.y.advance(k, y, &c);
                s.psi.advance(k, p, &c);
            }
        }
        if !state.lumped.is_empty() {
            let (q0, q1) = state.boundary_states(state.links.len());
            let near: Vec<f64> = state.lumped.iter().map(|f| f.w[0]).collect();
            let lumped = problem.joints.lumped();
            for (f, w) in state.lumped.iter_mut().zip(lumped.values(&q0, &q1, &near)) {
                f.advance(0, w, &c);
            }
        }
        state.t = t_new;
        state.step += 1;
        let loads = generalized_loads(&problem.model, &*state, state.t);
        for (now, before) in loads.iter().zip(&state.loads_prev) {
            state.work += 0.5 * (now.0 + before.0) * (now.1 - before.1);
        }
        state.loads_prev = loads;
        let power = damping_power(&problem.model, &*state);
        state.dissipated += 0.5 * (power + state.damping_power) * h;
        state.damping_power = power;
        Ok(())
    }

    fn record_stats(&mut self, s: &SolveStats) {
        self.stats.steps += 1;
        self.stats.newton_iterations += s.iterations;
        self.stats.max_iterations = self.stats.max_iterations.max(s.iterations);
        self.stats.jacobian_evaluations += s.jacobian_evaluations;
        self.stats.rhs_evaluations += s.rhs_evaluations;
    }
}
