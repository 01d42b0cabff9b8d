//! One time step of length `h`: the history into the link ODEs, the joint targets at the new
//! time, Newton from the extrapolated guess, then the fields and the input work advanced.

use gmsm_core::{MultipleShooting, SolveStats};

use super::Simulation;
use super::solver::residual_tolerance;
use crate::error::SimError;
use crate::grid::fill_profiles;
use crate::integrator::Scheme;
use crate::link::{PSI, X, Y};
use crate::observe::{Configuration, damping_power, generalized_loads};

impl Simulation {
    /// Takes a step of `h` with `scheme` from the current state; on failure the state is
    /// unchanged.
    pub(super) fn take_step(&mut self, h: f64, scheme: Scheme) -> Result<(), SimError> {
        let Self { problem, newton, state, .. } = self;
        let t_new = state.t + h;
        let c = scheme.at(h);
        for (link, s) in problem.links.iter_mut().zip(&state.links) {
            link.load_history(&c, &s.x, &s.y, &s.psi);
        }
        problem.joints.set_time(t_new, 1.0, &problem.model.inputs);
        problem.joints.set_inertia(c.ca);
        problem.joints.load_history(&c, &state.lumped);
        newton
            .set_residual_tol(residual_tolerance(&problem.model, c.ca))
            .map_err(|e| SimError::Setup(e.to_string()))?;
        let mut guess = state.predictor.guess(&state.mu);
        let failed = |source| SimError::StepFailed { t: t_new, step: state.step + 1, source };
        let buffers = std::mem::take(&mut self.buffers);
        let mut shooting =
            MultipleShooting::with_buffers(&problem.links, &problem.joints, state.grid.shooting, buffers)
                .map_err(|e| SimError::Setup(e.to_string()))?;
        let solved = newton.solve(&mut shooting, &mut guess).map_err(failed)?;
        // Newton's last residual was marched from the solution: its grid comes for free.
        let states = shooting.profile_states(&guess).map_err(failed)?;
        fill_profiles(state.links.iter_mut().map(|s| &mut s.profile), &problem.links, states);
        self.buffers = shooting.into_buffers();
        self.record_stats(&solved);
        let state = &mut self.state;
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
            let lumped = self.problem.joints.lumped();
            for (f, w) in state.lumped.iter_mut().zip(lumped.values(&q0, &q1, &near)) {
                f.advance(0, w, &c);
            }
        }
        state.t = t_new;
        state.step += 1;
        let loads = generalized_loads(&self.problem.model, &*state, state.t);
        for (now, before) in loads.iter().zip(&state.loads_prev) {
            state.work += 0.5 * (now.0 + before.0) * (now.1 - before.1);
        }
        state.loads_prev = loads;
        let power = damping_power(&self.problem.model, &*state);
        state.dissipated += 0.5 * (power + state.damping_power) * h;
        state.damping_power = power;
        if h == self.problem.dt {
            // The instability signal is read on full steps only.
            self.watch.observe_step(&self.problem.model, &self.state);
        }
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
