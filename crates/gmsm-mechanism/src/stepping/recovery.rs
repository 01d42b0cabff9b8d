//! Recovery of a failed time step: redone with more subintervals when `N` is too small for the
//! step's stiffness, otherwise as two halves, nested up to `analysis.step_cuts` times.

use gmsm_core::{Error as CoreError, steps_for};

use super::simulation::Simulation;
use super::solver::{MAX_AUTO_SUBINTERVALS, auto_subintervals};
use crate::error::SimError;
use crate::grid::{Grid, unknowns_from_profiles};
use crate::integrator::Scheme;

impl Simulation {
    /// Takes a step of `h`; when Newton fails, redoes it, up to `analysis.step_cuts` times
    /// nested (each counted in [`RunStats::recoveries`](crate::results::RunStats::recoveries)):
    /// with more subintervals when the u-ODE is too stiff for the current `N` (the halved step
    /// would outgrow it, or the march overflowed or made the Jacobian singular), otherwise as
    /// two halves.
    pub(super) fn advance(&mut self, h: f64, scheme: Scheme, depth: usize) -> Result<(), SimError> {
        match self.take_step(h, scheme) {
            // A growing high-frequency oscillation is the integrator's, not the step's: halving
            // the step would only make it grow sooner. Name it at once.
            Err(e @ SimError::StepFailed { .. }) if depth == 0 && self.looks_unstable(&e) => {
                Err(self.classify_failure(e))
            }
            Err(e @ SimError::StepFailed { .. }) if depth < self.problem.model.analysis.step_cuts => {
                let too_stiff = !self.can_cut(h, scheme) || stiffness_symptom(&e);
                if too_stiff && self.refine_subintervals(h, scheme) {
                    self.stepper.stats.recoveries += 1;
                    self.stepper.stats.refinements += 1;
                    return self.advance(h, scheme, depth + 1);
                }
                if !self.can_cut(h, scheme) {
                    return Err(e);
                }
                self.stepper.stats.recoveries += 1;
                self.restart_after_substeps();
                self.advance(0.5 * h, scheme, depth + 1)?;
                self.advance(0.5 * h, scheme, depth + 1)?;
                self.restart_after_substeps();
                Ok(())
            }
            r => r,
        }
    }

    /// Raises `N` on the same RK4 grid (`N' m' = N m` RK4 steps per link), so that the
    /// history, the profiles and the link terms carry over untouched: the smallest such
    /// `N' ≥ max(2N, automatic N for a step h)`, at most [`MAX_AUTO_SUBINTERVALS`]. `false` when there is none.
    pub(super) fn refine_subintervals(&mut self, h: f64, scheme: Scheme) -> bool {
        let total = self.state.grid.steps();
        let (old, d) = (self.state.grid.subintervals(), self.state.grid.shooting.max_step);
        let want = (2 * old).max(auto_subintervals(&self.problem.model, scheme.ca(h)));
        let Some(new) = (want..=total.min(MAX_AUTO_SUBINTERVALS))
            .find(|&k| k * steps_for(1.0 / k as f64, d) == total && self.problem.model.fits_point_loads(k))
        else {
            return false;
        };
        self.adopt_subintervals(Grid::new(new, d));
        true
    }

    /// Onto `grid`, another `N` on the RK4 points the profiles hold: the unknowns taken anew
    /// from the profiles at its subinterval starts.
    pub(super) fn adopt_subintervals(&mut self, grid: Grid) {
        debug_assert_eq!(grid.steps(), self.state.grid.steps());
        self.state.grid = grid;
        self.stepper.stats.subintervals = grid.subintervals();
        let profiles = self.state.links.iter().map(|s| &s.profile);
        self.state.mu = unknowns_from_profiles(&self.problem.model, profiles, &grid);
        // The extrapolation history and the instability signal are per node: start them again.
        self.restart_after_substeps();
        self.watch.forget_signal();
    }

    /// A halved step stiffens the u-ODE (`λ ∝ Δt^{-1/2}`): cut only while the subintervals
    /// still cover it (the automatic choice for the half step at most 4 N; N = 20 at λ ≈ 155
    /// was measured to converge).
    fn can_cut(&self, h: f64, scheme: Scheme) -> bool {
        auto_subintervals(&self.problem.model, scheme.ca(0.5 * h)) <= 4 * self.state.grid.subintervals()
    }

    /// After steps of another length: the extrapolation history no longer fits the next step.
    pub(super) fn restart_after_substeps(&mut self) {
        self.state.predictor.clear();
    }
}

/// Failures that more subintervals cure: a march that overflowed, a Jacobian made singular by
/// state-transition matrices of `exp(λ / N)` size.
fn stiffness_symptom(e: &SimError) -> bool {
    matches!(
        e,
        SimError::StepFailed { source: CoreError::NonFinite { .. } | CoreError::SingularJacobian { .. }, .. }
    )
}
