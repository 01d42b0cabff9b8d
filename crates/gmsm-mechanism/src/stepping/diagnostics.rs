//! What watches a run and names its failures: the energy guard, the instability signal (a
//! growing oscillation of period 2–4 Δt) and the check run that gives an instability its
//! verdict, and the naming of too few subintervals.

use super::simulation::Simulation;
use super::solver::{auto_subintervals_for, stiffness_exponent};
use super::state::RunState;
use super::watch::kinematic_name;
use crate::error::{InstabilityCheck, SimError};
use crate::model::{Integrator, Model, Subintervals};

/// Steps over which the energy guard asks the growth to rise.
const ENERGY_GUARD_STEPS: usize = 20;

impl Simulation {
    /// The energy guard: with or without numerical damping the energy balance (kinetic + strain +
    /// potential − input work + dissipated by damping) must not grow; an integrator going
    /// unstable makes it grow long before Newton fails (aluminium slider crank under undamped
    /// Newmark: +1 % at 5.4 s, Newton failure only at 6.7 s), so the run stops there instead of
    /// returning the growth as results.
    pub(super) fn check_energy(&mut self) -> Result<(), SimError> {
        let model = &self.problem.model;
        let guard = model.analysis.energy_guard;
        let s = &mut self.state;
        let e = s.energy_now(model);
        s.energy = e;
        s.energy_scale = s.energy_scale.max(e.in_play(&s.start));
        let growth = (e.balance() - s.start.balance()) / s.energy_scale.max(f64::MIN_POSITIVE);
        let window = self.watch.energy_window();
        window.push((growth, s.energy_scale));
        if window.len() > ENERGY_GUARD_STEPS {
            window.remove(0);
        }
        // While the energy in play is still building up (the first steps from rest, a ramp),
        // relative errors of rounding or start-up size can exceed any guard. An instability
        // grows against an established energy: ask for a growth that rose over the last
        // ENERGY_GUARD_STEPS steps while the energy in play changed by less than 10 %.
        let full = window.len() == ENERGY_GUARD_STEPS;
        let (first_growth, first_scale) = window[0];
        // And an energy in play worth guarding (see energy_guard_floor).
        let established =
            full && s.energy_scale < 1.1 * first_scale && s.energy_scale > energy_guard_floor(model);
        if guard > 0.0 && growth > guard && established && growth > first_growth {
            return Err(SimError::EnergyGrowth {
                t: s.t,
                growth,
                guard,
                hint: instability_hint(model.analysis.integrator),
            });
        }
        Ok(())
    }

    pub(super) fn looks_unstable(&self, e: &SimError) -> bool {
        matches!(self.classify_instability(e.clone()), SimError::Instability { .. })
    }

    /// Names a Newton failure: an instability ([`classify_instability`](Self::classify_instability)),
    /// else too few subintervals for the step's stiffness, else a plain step failure.
    pub(super) fn classify_failure(&self, e: SimError) -> SimError {
        let e = self.classify_instability(e);
        let SimError::StepFailed { t, step, source } = e else { return e };
        let lambda = stiffness_exponent(&self.problem.model, self.problem.scheme.ca(self.problem.dt));
        let needed = auto_subintervals_for(lambda);
        let subintervals = self.state.grid.subintervals();
        if subintervals < needed {
            return SimError::TooFewSubintervals { t, step, subintervals, needed, lambda, source };
        }
        SimError::StepFailed { t, step, source }
    }

    /// Turns a Newton failure into an instability error when a growing oscillation at the
    /// highest frequencies the step resolves (period 2–4 Δt) preceded it. Third differences of
    /// the unknowns remove the smooth motion (up to a quadratic in time) and keep such an
    /// oscillation: it is unstable when they grew over the last steps and are no longer small
    /// against the first differences (for a smooth motion their ratio is about `(ω Δt)²`).
    fn classify_instability(&self, e: SimError) -> SimError {
        let SimError::StepFailed { t, .. } = &e else { return e };
        let v = self.watch.signal();
        if v.len() < 9 {
            return e;
        }
        let diff = |w: &[Vec<f64>], c: &[f64]| -> Vec<f64> {
            (0..w[0].len()).map(|k| c.iter().zip(w).map(|(ci, wi)| ci * wi[k]).sum()).collect()
        };
        let d3: Vec<Vec<f64>> = v.windows(4).map(|w| diff(w, &[-1.0, 3.0, -3.0, 1.0])).collect();
        let d1 = diff(&v[v.len() - 2..], &[-1.0, 1.0]);
        let (last, first) = (&d3[d3.len() - 1], &d3[0]);
        // The component (position, angle or extension, in link lengths) that is roughest.
        let worst = (0..last.len()).filter(|&k| last[k].abs() > 1e-7).max_by(|&a, &b| {
            (last[a].abs() / d1[a].abs().max(1e-12)).total_cmp(&(last[b].abs() / d1[b].abs().max(1e-12)))
        });
        let Some(k) = worst else { return e };
        let growth = last[k].abs() / first[k].abs().max(f64::MIN_POSITIVE);
        let roughness = last[k].abs() / d1[k].abs().max(f64::MIN_POSITIVE);
        // Growing and no longer small, or already dominating the motion (a resolved motion has
        // roughness (ω Δt)² ≪ 1; the spin-up under Newmark at dt = 1e-4 fails at 4.3 with the
        // growth already over).
        if (growth > 1.5 && roughness > 0.1) || roughness > 1.0 {
            SimError::Instability {
                t: *t,
                signal: kinematic_name(&self.problem.model, k),
                growth,
                roughness,
                check: None,
                steps: d3.len() - 1,
                hint: instability_hint(self.problem.model.analysis.integrator),
            }
        } else {
            e
        }
    }

    /// An instability error with the verdict of a check run: the last steps again with half
    /// the time step, from the older checkpoint. The same failure time (within two steps) means
    /// the mechanism (no integrator gets past it), a sooner one the integrator's instability, a
    /// later one or none a step too coarse for the motion. Costs at most 200 half steps, once per run.
    pub(super) fn with_check(&self, e: SimError) -> SimError {
        let SimError::Instability { t, signal, growth, roughness, steps, hint, check: None } = e else {
            return e;
        };
        let check = if self.watch.checking { None } else { self.check_run(t) };
        let hint = match &check {
            // An integrator that damps nothing lets the oscillation grow at any step (the
            // four-bar under undamped Newmark fails at 0.665 s with dt and dt/2 alike, and runs
            // with generalized-α): the same time does not single out the mechanism there.
            Some(InstabilityCheck::SameTime { from, at })
                if damps_nothing(self.problem.model.analysis.integrator) =>
            {
                format!(
                    "A check run from t = {from:.4} s with dt/2 fails at t = {at:.4} s as well. That \
                     does not single out the mechanism here: this integrator damps nothing, and the \
                     oscillation grows at any step. {hint}; if a damped run fails at the same time, \
                     the mechanism reached a state the model cannot follow"
                )
            }
            Some(InstabilityCheck::SameTime { from, at }) => format!(
                "A check run from t = {from:.4} s with dt/2 fails at t = {at:.4} s as well: the failure \
                 does not move with the time step, so most likely the mechanism reached a state the \
                 model cannot follow (a link folding through a singular configuration, an end \
                 whipping), which neither another integrator nor a somewhat smaller step gets past. \
                 A fast event (a snap-through under a step load) can still need a step ten times \
                 smaller: one run at dt/10 tells"
            ),
            Some(InstabilityCheck::Sooner { from, at }) => format!(
                "A check run from t = {from:.4} s with dt/2 fails sooner, at t = {at:.4} s: the \
                 integrator's instability, which smaller steps bring on earlier. {hint}"
            ),
            Some(InstabilityCheck::Later { from, at }) => format!(
                "A check run from t = {from:.4} s with dt/2 fails later, at t = {at:.4} s: the failure \
                 moves with the time step, which is too coarse for this motion; halve dt"
            ),
            Some(InstabilityCheck::Passed { from, through }) => format!(
                "A check run from t = {from:.4} s with dt/2 runs through t = {through:.4} s: the time \
                 step is too coarse for this motion; halve dt"
            ),
            None => format!(
                "{hint}. If the failure stays at the same time when the time step or the damping \
                 changes, the mechanism itself reached a state the model cannot follow (a link \
                 folding through a singular configuration, say), not an unstable integrator"
            ),
        };
        SimError::Instability { t, signal, growth, roughness, steps, hint, check }
    }

    /// Runs from the older checkpoint with dt/2 (recovery as in the run) past `t_fail` by as much
    /// as the checkpoint lies before it.
    fn check_run(&self, t_fail: f64) -> Option<InstabilityCheck> {
        let cp = self.watch.older_checkpoint()?;
        let mut model = self.problem.model.clone();
        model.analysis.dt = 0.5 * self.problem.dt;
        model.analysis.subintervals = Subintervals::Count(cp.grid.subintervals());
        let mut sim = Simulation::at_rest(model).ok()?;
        if sim.state.grid.steps() != self.state.grid.steps() {
            return None; // N was raised for the half step: the checkpoint's grid does not fit
        }
        sim.watch.checking = true;
        // The checkpoint at the half step: twice the steps, the predictor's history halved.
        let grid = sim.state.grid;
        let predictor = cp.predictor.halved(&cp.mu);
        sim.set_state(RunState { grid, step: 2 * cp.step, predictor, ..cp.clone() });
        // As far past the failure as the checkpoint lies before it: a failure that does not move
        // with dt (the mechanism's) shows up there even when dt/2 shifts it by a few steps, and
        // only a run that gets that far earns the verdict "too coarse".
        let through = t_fail + (t_fail - cp.t).max(2.0 * self.problem.dt);
        while sim.state.t < through - 1e-9 * self.problem.dt {
            if let Err(e) = sim.step() {
                // Only a failed step is a verdict; anything else leaves the question open.
                let at = e.time()?;
                let near = 2.0 * self.problem.dt;
                return Some(if at < t_fail - near {
                    InstabilityCheck::Sooner { from: cp.t, at }
                } else if at > t_fail + near {
                    InstabilityCheck::Later { from: cp.t, at }
                } else {
                    InstabilityCheck::SameTime { from: cp.t, at }
                });
            }
        }
        Some(InstabilityCheck::Passed { from: cp.t, through: sim.state.t })
    }
}

/// The energy in play below which the energy guard stays silent: a millionth of the energy
/// that bends the most flexible link through one radian (`min EI/L`), so that start-up noise
/// (1e-20 J on the shipped scenes, and the rounding of a ramp that has hardly begun) is ignored.
/// The most flexible link, because that is where a mechanism's energy goes: the floor was of
/// `Σ EI/L`, which one stiff link made larger than all the energy the mechanism ever had (a
/// flexible arm carrying a stiff payload link: floor 93 J, energy in play 3.5 J, guard silent).
pub fn energy_guard_floor(model: &Model) -> f64 {
    1e-6 * model.links.iter().map(|l| l.props.ei / l.props.length).fold(f64::INFINITY, f64::min)
}

/// Undamped Newmark (`a1 = 0.5`) or generalized-α with `ρ∞ = 1`: no numerical damping at all.
fn damps_nothing(integrator: Integrator) -> bool {
    match integrator {
        Integrator::Newmark { a1, .. } => a1 <= 0.5,
        Integrator::GeneralizedAlpha { rho_inf } => rho_inf >= 1.0,
    }
}

/// What to change when the integrator let a high-frequency oscillation grow.
fn instability_hint(integrator: Integrator) -> String {
    match integrator {
        Integrator::Newmark { a1, .. } if a1 <= 0.5 => {
            "Undamped Newmark (a1 = 0.5) lets such oscillations grow on \
             inextensible links and fast spinning ones; use integrator = { kind = \"generalized_alpha\", \
             rho_inf = 0.9 } (or a1 > 0.5)"
                .into()
        }
        Integrator::Newmark { a1, .. } => {
            format!("Newmark with a1 = {a1} damps them too little here; raise a1 or use generalized_alpha")
        }
        Integrator::GeneralizedAlpha { rho_inf } => format!(
            "Generalized-alpha with rho_inf = {rho_inf} damps them too little here; lower rho_inf (try {:.1})",
            (rho_inf - 0.2).max(0.0)
        ),
    }
}
