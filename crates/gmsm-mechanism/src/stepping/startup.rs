//! Start-up: the static equilibrium with the holds in force, consistent initial accelerations
//! when loads act at `t = 0`, and the release sub-steps of the first step.
//!
//! # Resolved as finely as the run
//! The short steps of the start (the pre-step `τ = Δt/512`, the first release sub-steps
//! `Δt/64`) are far stiffer than the run's: the bending exponent grows as `h^{-1/2}`, so on the
//! scene's RK4 grid their `λ h` is 8–23 times the run's, and RK4's error in `u` grows as
//! `(λ h)⁴`. That error is made once but stays in the motion: on the released four-bar at
//! dt = 3.125e-4 and d = 0.0025, a start on the scene's grid put the coupler 1.1e-4 m off over
//! the first 0.02 s (against d = 3.125e-4), where the run's own space error is 6.3e-9 m
//! (tests/suite/four_bar.rs; at d = 0.005 and dt = 6.25e-4 the run failed). So both run on grids
//! that resolve their stiffness as the scene's grid resolves the run's steps
//! ([`Simulation::resolving_step`]): the pre-step on its copy's own grid, and a released start
//! (static solve, pre-step and sub-steps) on the scene's grid refined `k` times, coarsened as
//! the sub-steps grow and handed back to the scene's grid after the last (exact: the coarse
//! points are among the fine ones). The held equilibrium is solved on the scene's grid first
//! and polished on the finer one.

use super::simulation::Simulation;
use super::solver::{
    FROM_REST_LAMBDA_PER_SUBINTERVAL, MAX_AUTO_SUBINTERVALS, stiffness_exponent, subintervals_from_rest,
    too_stiff_for,
};
use super::state::{LinkState, RunState};
use super::velocities::{RigidVelocity, apply_velocities, initial_velocities, starts_moving};
use crate::equilibrium::{failure_hint, solve_with_continuation, static_links};
use crate::error::SimError;
use crate::grid::{Grid, march_profiles, unknowns_from_profiles};
use crate::integrator::{Field, Scheme};
use crate::joints::JointSet;
use crate::link::{PSI, X, Y};
use crate::model::{GroundRotation, JointKind, Load, Subintervals};

/// `m` of the release sub-steps `Δt/2^m, Δt/2^m, …, Δt/2` (see [`Simulation::release`]).
const RELEASE_SUBSTEPS: usize = 6;

/// How far the accelerations of pre-steps `τ` and `2τ` may be apart, relative to their size,
/// for a start to count as smooth ([`Simulation::smooth_over`]): a resolved motion changes its
/// accelerations over `τ = Δt/16` by about `ωτ/3`, a fraction of a per cent.
const SMOOTH_START: f64 = 0.02;

/// `Δt / τ` of a smooth start's pre-steps ([`Simulation::consistent_start`]). Their
/// accelerations carry Newton's tolerance as `2 δx / τ²` and their extrapolation's error grows
/// as `τ²`; measured on a rigid slider crank driven at 150 rad/s (Newmark 0.5/0.5, dt 5e-5 to
/// 2e-4, tests/suite/reactions.rs), 16 is where the crank torque's error is least.
const SMOOTH_PRE_STEPS: usize = 16;

/// Most times finer than the scene's a released start's grid is made (module docs). The first
/// sub-step's bending exponent is 8 times the run's; an axial one grows as `1/h`, 64 times,
/// which on a soft stretching link would make the start cost more than many run steps.
const MAX_RELEASE_REFINEMENT: usize = 16;

/// Most times finer than the grid in force the pre-step's grid is made (the bending exponent of
/// `τ = Δt/512` is 23 times the run's).
const MAX_PRE_STEP_REFINEMENT: f64 = 32.0;

impl Simulation {
    /// Brings the resting scene to its start: the held equilibrium when holds are given, the
    /// consistent accelerations when loads act at `t = 0`; the energy references follow.
    pub(super) fn start(&mut self) -> Result<(), SimError> {
        if !self.problem.model.holds.is_empty() {
            self.initial_static_solve()?;
            self.initial_sides();
        }
        let velocities = if starts_moving(&self.problem.model, &self.problem.joints) {
            let z = initial_velocities(&self.problem.model, &self.problem.joints, &self.state)?;
            apply_velocities(&self.problem.model, &self.problem.joints, &mut self.state, &z);
            Some(z)
        } else {
            None
        };
        // A mechanism that starts moving has centripetal accelerations at t = 0.
        let jerk = if self.loads_at_start() || velocities.is_some() {
            self.consistent_start(velocities.as_deref())?
        } else {
            None
        };
        // The energies at t = 0 are the exact velocities'; the history then moves onto the
        // integrator's smooth solution, an O(Δt²) change of the velocities.
        self.reset_energy_reference();
        if let Some(jerk) = jerk {
            self.smooth_start(&jerk)?;
        }
        Ok(())
    }

    /// Whether anything acts at `t = 0` that makes zero initial accelerations wrong.
    fn loads_at_start(&self) -> bool {
        let m = &self.problem.model;
        if m.analysis.gravity != [0.0, 0.0] || !m.holds.is_empty() {
            return true;
        }
        if m.links.iter().any(|l| {
            l.props.load != [[0.0; 2]; 2] || !l.props.point_loads.is_empty() || l.props.pressure != [0.0; 2]
        }) {
            return true;
        }
        // Preloaded springs.
        if m.joints.iter().any(|j| j.spring.is_some_and(|s| s.rest_angle != 0.0))
            || m.springs.iter().any(|s| s.stiffness != 0.0 && s.rest_length != m.assembled_length(s))
        {
            return true;
        }
        let acting = |l: &Load| l.value(&m.inputs, 0.0) != 0.0;
        m.joints.iter().any(|j| match &j.kind {
            JointKind::Ground { rotation: GroundRotation::Torque(i), .. } => acting(&Load::Input(*i)),
            JointKind::Free { follower, .. } if *follower != [0.0; 2] => true,
            JointKind::Free { force, moment, .. } | JointKind::Plate { force, moment, .. } => {
                force.iter().any(acting) || acting(moment)
            }
            JointKind::Slider { force, .. } => acting(force),
            JointKind::Ground { .. } => false,
        })
    }

    /// Static equilibrium with the holds in force, by load continuation when needed; the result
    /// becomes the state at rest at `t = 0`.
    fn initial_static_solve(&mut self) -> Result<(), SimError> {
        let model = &self.problem.model;
        let held = JointSet::held(model).map_err(SimError::Setup)?;
        let statics = static_links(model);
        let grid = self.state.grid;
        let failed = |source| SimError::Start { hint: failure_hint(model, &held, &source), source };
        // On a released start's finer grid, from the scene grid's equilibrium (the unknowns,
        // states at the same subinterval starts, carry over): a Newton step or two instead of
        // the whole solve on the finer grid.
        let guess = match self.state.scene_grid {
            Some(scene) => Some(
                solve_with_continuation(model, &statics, &mut held.clone(), &scene, 0.0, None)
                    .map_err(failed)?
                    .0,
            ),
            None => None,
        };
        let (mu, _) =
            solve_with_continuation(model, &statics, &mut held.clone(), &grid, 0.0, guess).map_err(failed)?;
        let joints = &self.problem.joints;
        march_profiles(&statics, joints, &grid, &mu, self.state.profiles_mut())
            .map_err(|source| SimError::StepFailed { t: self.state.t, step: self.state.step, source })?;
        self.state.mu = mu;
        for s in &mut self.state.links {
            *s = LinkState::at_rest(std::mem::take(&mut s.profile));
        }
        self.state.lumped_at_rest(self.problem.joints.lumped());
        Ok(())
    }

    /// Replaces the zero initial accelerations by those of a short pre-step (module docs), from
    /// the initial velocities `z` when the mechanism starts moving. Without holds the motion is
    /// smooth at `t = 0`, and the start is made second order: the accelerations extrapolated
    /// from pre-steps `τ` and `2τ` (`2 a(τ) − a(2τ)`; the jerk's steps amplify an error `δ` in
    /// them to `9δ/Δt` in the jerk), and the jerk that puts the history on the integrator's
    /// smooth solution (smooth_start.rs), applied after the energy references.
    fn consistent_start(&mut self, z: Option<&[RigidVelocity]>) -> Result<Option<Vec<Vec<f64>>>, SimError> {
        let pre = Scheme { alpha_m: 0.0, alpha_f: 0.0, gamma: 1.0, beta: 0.5 };
        let tau = self.pre_step_length(pre);
        // The pre-step's u-ODE is stiffer (c_a ∝ 1/τ²): solve it on a shooting grid of its own.
        let lambda = stiffness_exponent(&self.problem.model, pre.ca(tau));
        let n_sub = subintervals_from_rest(lambda).max(self.state.grid.subintervals());
        let step = self.resolving_step(pre.ca(tau)).max(self.state.grid.rk4_step() / MAX_PRE_STEP_REFINEMENT);
        let pre_step = |this: &Self, tau: f64| {
            this.trial_step(n_sub, step, tau, pre, z)
                .map(|copy| this.sampled(&copy, |f| &f.acc))
                .map_err(|e| SimError::Setup(format!("consistent start (pre-step {tau:.1e} s): {e}")))
        };
        if self.problem.model.holds.is_empty() {
            // Longer pre-steps, whose accelerations carry Newton's tolerance as `2 δx / τ²`, and
            // their extrapolation, when the motion is smooth over them.
            let long = tau.max(self.problem.dt / SMOOTH_PRE_STEPS as f64);
            let (once, twice) = (pre_step(self, long)?, pre_step(self, 2.0 * long)?);
            if self.smooth_over(&once, &twice) {
                let acc =
                    once.iter().zip(&twice).map(|(a, b)| a.iter().zip(b).map(|(a, b)| 2.0 * a - b).collect());
                self.set_accelerations(acc.collect());
                return self.initial_jerk(z).map(Some);
            }
        }
        let acc = pre_step(self, tau)?;
        self.set_accelerations(acc);
        Ok(None)
    }

    /// Whether the accelerations `once` and `twice` of pre-steps `τ` and `2τ` (every link's x, y
    /// and ψ, as [`history_arrays`](Self::history_arrays)) differ by less than [`SMOOTH_START`]
    /// of their size on each link: a sudden load that rings the links (a cantilever loaded at
    /// `t = 0`) is not smooth on that scale. The scale of a link's ψ is at least that of its
    /// x and y over its length, so that a field at rest is judged by its link's motion.
    fn smooth_over(&self, once: &[Vec<f64>], twice: &[Vec<f64>]) -> bool {
        let largest = |v: &[f64]| v.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let apart = |k: usize| {
            let diff: Vec<f64> = once[k].iter().zip(&twice[k]).map(|(a, b)| a - b).collect();
            largest(&diff)
        };
        self.problem.model.links.iter().enumerate().all(|(i, link)| {
            let xy = largest(&once[3 * i]).max(largest(&once[3 * i + 1]));
            let psi = largest(&once[3 * i + 2]).max(xy / link.props.length);
            apart(3 * i).max(apart(3 * i + 1)) <= SMOOTH_START * xy && apart(3 * i + 2) <= SMOOTH_START * psi
        })
    }

    /// The accelerations at `t = 0` (and `a` with them) from arrays in the order of
    /// [`history_arrays`](Self::history_arrays).
    fn set_accelerations(&mut self, acc: Vec<Vec<f64>>) {
        for (f, acc) in self.state.fields_mut().zip(acc) {
            f.a.clone_from(&acc);
            f.acc = acc;
        }
    }

    /// A copy of the resting start on a grid of `n_sub` subintervals and RK4 steps of at most
    /// `step`, given the velocities `z` and this simulation's accelerations, after one step `tau`
    /// of `scheme`.
    pub(super) fn trial_step(
        &self,
        n_sub: usize,
        step: f64,
        tau: f64,
        scheme: Scheme,
        z: Option<&[RigidVelocity]>,
    ) -> Result<Simulation, SimError> {
        let mut copy = self.at_rest_copy(n_sub, step)?;
        if let Some(z) = z {
            let Simulation { problem, state, .. } = &mut copy;
            apply_velocities(&problem.model, &problem.joints, state, z);
        }
        let acc = copy.sampled(self, |f| &f.acc);
        copy.set_accelerations(acc);
        // Its accelerations are `2 (x − x₀ − τ v₀) / τ²` (or six times that): the relative
        // tolerance of a time step, a millionth of the first residual `τ v₀`, left 30 % of them
        // at τ = 1.6e-6 s on a crank at 150 rad/s.
        copy.stepper.newton.set_relative_tol(None).map_err(|e| SimError::Setup(e.to_string()))?;
        copy.take_step(tau, scheme)?;
        Ok(copy)
    }

    /// One history array of every field: the links' x, y, ψ, then the lumped coordinates.
    pub(super) fn history_arrays(&self, of: fn(&Field) -> &Vec<f64>) -> Vec<Vec<f64>> {
        self.state.fields().map(|f| of(f).clone()).collect()
    }

    /// The pre-step's length: shorter than the first release sub-step, `Δt/2^(m+3)`, so that the
    /// start it gives is resolved, but no shorter than the u-ODE allows. Its stiffness exponent
    /// grows as `τ^(-1/2)`, and past `λ = FROM_REST_LAMBDA_PER_SUBINTERVAL · MAX_AUTO_SUBINTERVALS`
    /// no grid resolves it (the
    /// Berzeri–Shabana pendulum, `EI/(ρA L⁴) = 4e-4 s⁻²`: `λ = 5900` at `τ = 2e-6 s`, a singular
    /// shooting matrix). So `τ` doubles until `λ` fits, at most to `Δt`: the accelerations are then
    /// averages over a longer first interval, still consistent with the loads at `t = 0`.
    fn pre_step_length(&self, pre: Scheme) -> f64 {
        let dt = self.problem.dt;
        let resolvable = FROM_REST_LAMBDA_PER_SUBINTERVAL * MAX_AUTO_SUBINTERVALS as f64;
        let mut tau = dt / f64::powi(2.0, RELEASE_SUBSTEPS as i32 + 3);
        while tau < dt && stiffness_exponent(&self.problem.model, pre.ca(tau)) > resolvable {
            tau *= 2.0;
        }
        tau
    }

    /// The RK4 step in `u` that resolves a step of stiffness `ca` as finely as the scene's grid
    /// resolves the run's steps: `λ(ca) h = λ(c_a(Δt)) h_run` (module docs), never coarser than
    /// `h_run`.
    fn resolving_step(&self, ca: f64) -> f64 {
        let (model, scheme) = (&self.problem.model, self.problem.scheme);
        let run = stiffness_exponent(model, scheme.ca(self.problem.dt));
        let lambda = stiffness_exponent(model, ca);
        let h_run = self.stepper.stats.rk4_step;
        if lambda > run && run > 0.0 { h_run * run / lambda } else { h_run }
    }

    /// Puts a released start (holds given) on the scene's grid refined so that the first
    /// release sub-step is resolved as finely as the run's steps (module docs), by a power of
    /// two up to [`MAX_RELEASE_REFINEMENT`]; [`release`](Self::release) hands the state back.
    pub(super) fn refine_for_release(&mut self) {
        let model = &self.problem.model;
        if model.holds.is_empty() {
            return;
        }
        let (dt, scheme) = (self.problem.dt, self.problem.scheme);
        let k = self.refinement_for(dt / f64::powi(2.0, self.release_substeps(dt, scheme) as i32));
        if k > 1 {
            let grid = self.state.grid;
            self.state = RunState::at_rest(model, grid.refined(k), &static_links(model));
            self.state.scene_grid = Some(grid);
        }
    }

    /// How many times finer than the scene's a release sub-step of length `h` wants its grid:
    /// the power of two that brings its `λ h` to the run's, at most [`MAX_RELEASE_REFINEMENT`].
    fn refinement_for(&self, h: f64) -> usize {
        let wanted = self.stepper.stats.rk4_step / self.resolving_step(self.problem.scheme.ca(h));
        ((wanted - 1e-9).ceil().max(1.0) as usize).next_power_of_two().min(MAX_RELEASE_REFINEMENT)
    }

    /// Before a release sub-step of length `h`: onto the coarsest grid that still resolves it
    /// (the sub-steps double, so it halves: on the four-bar 8, 8, 4, 4, 2, 2 times the scene's,
    /// 28 sub-step grids of the scene's size where all on the first one's took 48). Every such
    /// grid subsamples the one before exactly.
    fn coarsen_for_substep(&mut self, h: f64) {
        if let Some(scene) = self.state.scene_grid {
            self.coarsen_towards(scene, self.refinement_for(h));
        }
    }

    /// Back from a released start's finer grid onto the scene's: every `k`-th point.
    fn back_on_scene_grid(&mut self) {
        let Some(scene) = self.state.scene_grid.take() else { return };
        self.coarsen_towards(scene, 1);
        self.stepper.stats.rk4_step = self.state.grid.rk4_step();
    }

    /// From the finer grid in force onto the one `refinement` times finer than `scene`. A
    /// recovery in the sub-steps may have raised `N` (on the same RK4 grid), and its
    /// subintervals need not hold a whole number of the coarser grid's steps: then onto the
    /// coarser RK4 grid with the most subintervals, at most the raised `N`, that hold whole
    /// steps of it. Without that the run went on on the sub-steps' grid: the four-bar at
    /// dt = 7.8125e-5, d = 0.00125, N automatic (33, 25 steps each) kept N = 200 of 33 steps,
    /// 8 times the scene's RK4 steps, and took 12 times as long.
    fn coarsen_towards(&mut self, scene: Grid, refinement: usize) {
        let fine = self.state.grid;
        let target = scene.steps() * refinement.max(1);
        let ratio = fine.steps() / target;
        let f = (1..=ratio).rev().find(|f| ratio % f == 0 && fine.steps_per_sub % f == 0).unwrap_or(1);
        if f == ratio || fine.subintervals() <= scene.subintervals() {
            if f > 1 {
                self.state.coarsen(fine.coarsened(f), f);
                self.stepper.buffers = Default::default();
            }
            return;
        }
        let model = &self.problem.model;
        let n = (scene.subintervals()..=fine.subintervals())
            .rev()
            .find(|&k| target % k == 0 && model.fits_point_loads(k))
            .unwrap_or(scene.subintervals());
        // Every `ratio`-th point, then the subintervals on them.
        let grid = Grid::of_steps(n, target / n);
        self.state.coarsen(grid, ratio);
        self.adopt_subintervals(grid);
        self.stepper.buffers = Default::default();
    }

    /// A copy of this simulation's current (resting) configuration on another shooting grid,
    /// of `n_sub` subintervals and RK4 steps of at most `step`.
    fn at_rest_copy(&self, n_sub: usize, step: f64) -> Result<Simulation, SimError> {
        let mut model = self.problem.model.clone();
        model.analysis.subintervals = Subintervals::Count(n_sub);
        // A finer step than the scene's is the start-up's own choice: never below the smallest
        // step a scene may give (else the user would read of a step they never gave).
        model.analysis.step = step.max(*crate::model::STEP_RANGE.start());
        let mut other = Simulation::at_rest(model)?;
        let steps_self = self.state.grid.steps();
        for (li, s) in self.state.links.iter().enumerate() {
            let o = &mut other.state.links[li];
            let (n, points) = (s.profile.n, o.x.w.len());
            for k in 0..points {
                let u = k as f64 / (points - 1) as f64;
                let q = s.profile.interpolate(u, steps_self);
                o.profile.q[k * n..(k + 1) * n].copy_from_slice(&q);
                (o.x.w[k], o.y.w[k], o.psi.w[k]) = (q[X], q[Y], q[PSI]);
            }
        }
        other.state.lumped = self.state.lumped.clone();
        other.state.sides.clone_from(&self.state.sides);
        other.locate_switches = false;
        let grid: Grid = other.state.grid;
        other.state.mu =
            unknowns_from_profiles(&other.problem.model, other.state.links.iter().map(|s| &s.profile), &grid);
        Ok(other)
    }

    /// One history array of `other`'s fields on this simulation's grid, in the order of
    /// [`history_arrays`](Self::history_arrays) (linear in `u`: the fields sampled are smooth).
    pub(super) fn sampled(&self, other: &Simulation, of: fn(&Field) -> &Vec<f64>) -> Vec<Vec<f64>> {
        let mut out = Vec::new();
        for (s, p) in self.state.links.iter().zip(&other.state.links) {
            for source in [&p.x, &p.y, &p.psi] {
                let (values, n) = (of(source), s.x.w.len());
                let m = values.len();
                out.push(
                    (0..n)
                        .map(|k| {
                            let kp = k as f64 / (n - 1) as f64 * (m - 1) as f64;
                            let k0 = (kp.floor() as usize).min(m - 1);
                            let k1 = (k0 + 1).min(m - 1);
                            let w = kp - k0 as f64;
                            (1.0 - w) * values[k0] + w * values[k1]
                        })
                        .collect(),
                );
            }
        }
        out.extend(other.state.lumped.iter().map(|f| of(f).clone()));
        out
    }

    /// `m` of the release sub-steps: [`RELEASE_SUBSTEPS`], or fewer when the run's grid cannot
    /// solve so short a step. The stiffness grows as the step shrinks (the axial exponent as
    /// `1/h`): a very soft link clamped and held (E = 0.7 MPa, dt = 1e-3, N = 200) had a singular
    /// shooting matrix at `dt/64`. The largest `m` whose first sub-step the grid resolves.
    fn release_substeps(&self, dt: f64, scheme: Scheme) -> usize {
        let (model, n) = (&self.problem.model, self.state.grid.subintervals());
        let resolves = |m: usize| {
            let lambda = stiffness_exponent(model, scheme.ca(dt / f64::powi(2.0, m as i32)));
            !too_stiff_for(lambda, n, model.analysis.step)
        };
        (0..=RELEASE_SUBSTEPS).rev().find(|&m| resolves(m)).unwrap_or(0)
    }

    /// The first step after a release (held displacements let go at `t = 0`), as growing
    /// sub-steps `Δt/2^m, Δt/2^m, Δt/2^(m−1), …, Δt/2`: the accelerations jump at the released
    /// joints, and a full first step would smear that jump over `Δt`. They run on the finer
    /// grid of [`refine_for_release`](Self::refine_for_release) when it was made, and the state
    /// goes back to the scene's grid after the last. A sub-step that fails is recovered like any
    /// step (more subintervals, or halves).
    pub(super) fn release(&mut self, dt: f64, scheme: Scheme) -> Result<(), SimError> {
        let m = self.release_substeps(dt, scheme);
        let mut sizes = vec![dt / f64::powi(2.0, m as i32)];
        sizes.extend((1..=m).rev().map(|k| dt / f64::powi(2.0, k as i32)));
        let r = sizes.iter().try_for_each(|&h| {
            self.coarsen_for_substep(h);
            self.advance(h, scheme, 0)
        });
        self.back_on_scene_grid();
        self.restart_after_substeps();
        r
    }
}
