//! Why a run or a static solve stopped: each failure a value with the numbers that explain it
//! and what to change.

use gmsm_core::Error as CoreError;

/// Why a run stopped early.
#[derive(Debug, Clone, thiserror::Error)]
pub enum SimError {
    /// Newton failed in a time step.
    #[error("time step to t = {t:.6} s (step {step}) failed: {source}")]
    StepFailed {
        /// Time the step aimed at.
        t: f64,
        /// Step number (1 = first).
        step: usize,
        /// The solver's error, with iterations and residual.
        source: CoreError,
    },
    /// Newton failed in a time step with fewer subintervals than the stiffness of the
    /// time-discrete u-ODE asks for (and recovery could not raise them, or was off).
    #[error(
        "time step to t = {t:.6} s (step {step}) failed with N = {subintervals} subintervals, fewer \
         than the {needed} the step's stiffness asks for (transverse solutions grow like \
         exp({lambda:.0} u) across the stiffest link; N should be about half that): set \
         analysis.subintervals = \"auto\" or at least {needed}, or keep analysis.step_cuts > 0 so \
         that failed steps are redone with more. Solver: {source}"
    )]
    TooFewSubintervals {
        /// Time the step aimed at.
        t: f64,
        /// Step number (1 = first).
        step: usize,
        /// `N` in force.
        subintervals: usize,
        /// The automatic `N` for the scene's time step.
        needed: usize,
        /// The stiffness exponent `λ` across the stiffest link.
        lambda: f64,
        /// The solver's error, with iterations and residual.
        source: CoreError,
    },
    /// A period-2–4Δt oscillation grew until Newton failed: the known instability of undamped
    /// Newmark on inextensible links (and on fast-spinning stretching ones).
    #[error(
        "numerical instability at t = {t:.6} s: an oscillation of period 2-4 dt built up in {signal} \
         (its third differences in time {roughness:.2}× its first; amplitude ×{growth:.1} over the \
         last {steps} steps) until Newton failed. {hint}"
    )]
    Instability {
        /// Time the failing step aimed at.
        t: f64,
        /// What oscillated.
        signal: String,
        /// Amplitude growth factor of the sawtooth.
        growth: f64,
        /// Third differences over first differences at the failure: about `(ω Δt)²` for a
        /// resolved motion, of order one or more when the 2–4 Δt oscillation dominates.
        roughness: f64,
        /// Over how many steps.
        steps: usize,
        /// What to change (after the check run, when there was one).
        hint: String,
        /// The check run with half the time step from a recent state, when one was made.
        check: Option<InstabilityCheck>,
    },
    /// The total energy grew beyond the energy guard: the integrator is unstable here.
    #[error(
        "energy balance broken at t = {t:.6} s: the total energy grew by {:.1} % of the energy in \
         play (guard {:.1} %; analysis.energy_guard). {hint}",
        100.0 * growth,
        100.0 * guard
    )]
    EnergyGrowth {
        /// Time of the step that crossed the guard.
        t: f64,
        /// Growth as a fraction of the energy in play.
        growth: f64,
        /// The guard.
        guard: f64,
        /// What to change.
        hint: String,
    },
    /// The static solve of a static scene failed.
    #[error("static solve failed: {source}{hint}")]
    Static {
        /// The solver's last failure.
        source: CoreError,
        /// What it means for the mechanism (a free motion), when that is known; empty or
        /// starting with ". ".
        hint: String,
    },
    /// The static solve of a dynamic scene's start (its holds in force, before `t = 0`) failed.
    #[error("initial static solve (the held configuration before t = 0) failed: {source}{hint}")]
    Start {
        /// The solver's last failure.
        source: CoreError,
        /// As for [`SimError::Static`].
        hint: String,
    },
    /// Settings that cannot be run.
    #[error("{0}")]
    Setup(String),
    /// A signal asked the run to stop ([`crate::interrupt`]); it stopped after a whole step.
    #[error("interrupted by {} at t = {t:.6} s", crate::interrupt::name(*signal))]
    Interrupted {
        /// Time of the last step taken.
        t: f64,
        /// The signal (2 for SIGINT and Python's Ctrl-C, 15 for SIGTERM).
        signal: i32,
    },
}

impl SimError {
    /// The time of the step that failed, for the errors of a time step.
    pub fn time(&self) -> Option<f64> {
        match self {
            SimError::StepFailed { t, .. }
            | SimError::TooFewSubintervals { t, .. }
            | SimError::Instability { t, .. }
            | SimError::EnergyGrowth { t, .. }
            | SimError::Interrupted { t, .. } => Some(*t),
            SimError::Static { .. } | SimError::Start { .. } | SimError::Setup(_) => None,
        }
    }
}

/// What an instability check run found, restarted from a recent state with half the time
/// step and no recovery.
#[derive(Debug, Clone, PartialEq)]
pub enum InstabilityCheck {
    /// It failed at about the same time (within two steps): the failure does not move with the
    /// time step, so it is the mechanism's, not the integrator's.
    SameTime {
        /// Start of the check run.
        from: f64,
        /// Where it failed.
        at: f64,
    },
    /// It failed sooner: an integrator instability, which smaller steps bring on earlier.
    Sooner {
        /// Start of the check run.
        from: f64,
        /// Where it failed.
        at: f64,
    },
    /// It failed later (by more than two steps), short of the end of the check: the failure
    /// moves with the time step, which is too coarse for the motion (a fast event, or an
    /// instability already under way at the checkpoint).
    Later {
        /// Start of the check run.
        from: f64,
        /// Where it failed.
        at: f64,
    },
    /// It ran past the failure: the step was too coarse for the motion.
    Passed {
        /// Start of the check run.
        from: f64,
        /// How far it ran.
        through: f64,
    },
}
