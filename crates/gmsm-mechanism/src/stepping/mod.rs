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
//! | piece | file |
//! |---|---|
//! | the run state, one cloneable value (a checkpoint is a clone) | `state.rs` |
//! | one time step | `step.rs` |
//! | start-up: holds, consistent start, release sub-steps | `startup.rs` |
//! | initial velocities: the rigid-body velocity field the joints and drives imply at `t = 0` | `velocities.rs` |
//! | recovery of a failed step: halved steps, more subintervals | `recovery.rs` |
//! | energy guard, instability check and its verdicts | `diagnostics.rs` |
//! | what the diagnostics remember between steps (signal, checkpoints) | `watch.rs` |
//! | stiffness, automatic `N`, Newton settings of a step | `solver.rs` |

pub mod diagnostics;
mod recovery;
mod solver;
mod startup;
mod state;
mod step;
mod velocities;
mod watch;

use std::time::Instant;

use gmsm_core::{Newton, ShootingBuffers};

pub use self::solver::{
    COARSE_LAMBDA_PER_RK4_STEP, MAX_AUTO_SUBINTERVALS, MAX_LAMBDA_PER_RK4_STEP, MAX_LAMBDA_PER_SUBINTERVAL,
    auto_subintervals, stiffness_exponent,
};
use self::solver::{auto_subintervals_for, dynamic_newton_options, too_stiff_for};
use self::state::RunState;
use self::watch::Watch;
use crate::equilibrium::static_links;
use crate::error::SimError;
use crate::grid::Grid;
use crate::integrator::Scheme;
use crate::joints::JointSet;
use crate::link::{LinkSystem, build_link};
use crate::model::{Model, Subintervals, rules};
use crate::observe::{
    Energy, Recorder, damping_power, energy, generalized_loads, probe_columns, probe_values,
};
use crate::results::{RunFailure, RunResult, RunStats};

/// The time-discrete problem: the model, its integrator, and the link ODEs and joint
/// equations that every step solves.
struct Problem {
    model: Model,
    scheme: Scheme,
    dt: f64,
    links: Vec<Box<dyn LinkSystem>>,
    joints: JointSet,
}

/// A time-stepping simulation of a [`Model`]: the problem, the step solver's workspace, the
/// run state, what the diagnostics watching it remember, and the statistics.
pub struct Simulation {
    problem: Problem,
    newton: Newton,
    /// Storage handed from each step's shooting problem to the next.
    buffers: ShootingBuffers,
    state: RunState,
    /// While a released start runs on a finer grid ([`startup`]): the scene's grid, which the
    /// release's last sub-step hands the state back to.
    scene_grid: Option<Grid>,
    watch: Watch,
    stats: RunStats,
}

impl Simulation {
    /// Prepares a dynamic run: initial static solve when holds are given, consistent initial
    /// accelerations when loads act at `t = 0`.
    pub fn new(model: Model) -> Result<Self, SimError> {
        let mut sim = Self::at_rest(model)?;
        sim.refine_for_release();
        sim.start()?;
        Ok(sim)
    }

    /// The scene straight and at rest at `t = 0`, without the start-up: what the start-up's
    /// pre-step and the instability check run build on. `N` as the scene says, raised to the
    /// automatic one when the step's stiffness is more than [`MAX_LAMBDA_PER_SUBINTERVAL`] per
    /// subinterval or [`MAX_LAMBDA_PER_RK4_STEP`] per RK4 step.
    fn at_rest(model: Model) -> Result<Self, SimError> {
        if !model.analysis.dynamic {
            return Err(SimError::Setup(format!(
                "scene \"{}\" is static (analysis.kind = \"static\"): use solve_static",
                model.name
            )));
        }
        rules::step(model.analysis.step).map_err(|e| SimError::Setup(e.to_string()))?;
        let scheme = Scheme::of(model.analysis.integrator);
        let dt = model.analysis.dt;
        let lambda = stiffness_exponent(&model, scheme.ca(dt));
        let automatic = auto_subintervals_for(lambda);
        let (n_sub, raised_from) = match model.analysis.subintervals {
            // Too few to be accurate even where Newton converges: raised, and reported.
            Subintervals::Count(n) if too_stiff_for(lambda, n, model.analysis.step) => (automatic, Some(n)),
            Subintervals::Count(n) => (n, None),
            Subintervals::Auto => (automatic, None),
        };
        let n_sub = model.subintervals_fitting_loads(n_sub).map_err(SimError::Setup)?;
        let grid = Grid::new(n_sub, model.analysis.step);
        let state = RunState::at_rest(&model, grid, &static_links(&model));
        let links = model.links.iter().map(|l| build_link(l.props.clone(), true)).collect();
        let newton = Newton::new(dynamic_newton_options()).map_err(|e| SimError::Setup(e.to_string()))?;
        let stats = RunStats {
            subintervals: n_sub,
            subintervals_raised_from: raised_from,
            stiffness_exponent: lambda,
            rk4_step: grid.rk4_step(),
            ..Default::default()
        };
        let joints = JointSet::of(&model);
        let mut sim = Self {
            problem: Problem { model, scheme, dt, links, joints },
            newton,
            buffers: ShootingBuffers::default(),
            state,
            scene_grid: None,
            watch: Watch::default(),
            stats,
        };
        sim.reset_energy_reference();
        Ok(sim)
    }

    /// The generalized loads and energies of the current state become the references of the
    /// input work and of the energy guard.
    fn reset_energy_reference(&mut self) {
        let (model, s) = (&self.problem.model, &mut self.state);
        s.loads_prev = generalized_loads(model, s, s.t);
        s.damping_power = damping_power(model, s);
        s.energy = energy(model, s, s.work, s.dissipated);
        s.start = s.energy;
        s.energy_scale = s.energy.in_play(&s.start);
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.state.t
    }

    /// The model being simulated.
    pub fn model(&self) -> &Model {
        &self.problem.model
    }

    /// Run statistics so far.
    pub fn stats(&self) -> &RunStats {
        &self.stats
    }

    /// Time step.
    pub fn dt(&self) -> f64 {
        self.problem.dt
    }

    /// Energies now (computed once per step, when the step is taken).
    pub fn energy(&self) -> Energy {
        self.state.energy
    }

    /// RK4 steps over a link (`N × steps per subinterval`): [`state_at`](Self::state_at) at
    /// `u = k / grid_steps()` is a grid value, not an interpolant. The scene's grid, also while
    /// a released start runs on a finer one (whose points include these).
    pub fn grid_steps(&self) -> usize {
        self.scene_grid.unwrap_or(self.state.grid).steps()
    }

    /// The state of link `link` at `u`, interpolated (cubic Hermite) from the grid.
    pub fn state_at(&self, link: usize, u: f64) -> Vec<f64> {
        self.state.links[link].profile.interpolate(u, self.state.grid.steps())
    }

    /// Probe values now, as `(column name, value)` in scene order.
    pub fn probes(&self) -> Vec<(String, f64)> {
        let model = &self.problem.model;
        probe_columns(model).into_iter().zip(probe_values(model, &self.state, self.state.t)).collect()
    }

    /// Advances one time step of the scene's `dt`; returns the new time.
    ///
    /// After a release (held displacements let go at `t = 0`) the first step is covered by
    /// growing sub-steps (see [`startup`]); a failed step is redone as [`recovery`] allows, and
    /// a failure that remains is named by the [`diagnostics`].
    pub fn step(&mut self) -> Result<f64, SimError> {
        let (dt, scheme) = (self.problem.dt, self.problem.scheme);
        let (t0, step0, steps0) = (self.state.t, self.state.step, self.stats.steps);
        let result = if self.state.step == 0 && !self.problem.model.holds.is_empty() {
            self.release(dt, scheme)
        } else {
            self.advance(dt, scheme, 0)
        };
        if result.is_ok() {
            // Sub-steps (release, recovery) make one recorded step, ending exactly on the grid.
            self.state.step = step0 + 1;
            self.stats.steps = steps0 + 1;
            self.state.t = t0 + dt;
        }
        match result {
            Ok(()) => {
                self.check_energy()?;
                self.watch.keep_checkpoint(&self.state);
                Ok(self.state.t)
            }
            Err(e) => Err(self.with_check(self.classify_failure(e))),
        }
    }

    /// Runs to `t_end` (the scene's when `None`), recording every step.
    pub fn run(&mut self, t_end: Option<f64>) -> Result<RunResult, Box<RunFailure>> {
        self.run_with(t_end, |_, _| {})
    }

    /// [`run`](Self::run) calling `observe(self, t_end)` after every step (progress bars,
    /// snapshots of the deformed shape).
    pub fn run_with(
        &mut self,
        t_end: Option<f64>,
        mut observe: impl FnMut(&Simulation, f64),
    ) -> Result<RunResult, Box<RunFailure>> {
        let t_end = t_end.unwrap_or(self.problem.model.analysis.t_end);
        let mut rec = Recorder::new(&self.problem.model);
        self.record(&mut rec);
        let start = Instant::now();
        let steps = ((t_end - self.state.t) / self.problem.dt - 1e-9).ceil().max(0.0) as usize;
        for _ in 0..steps {
            if let Err(error) = self.step() {
                self.stats.wall_time += start.elapsed().as_secs_f64();
                let partial = rec.finish(self.stats.clone());
                return Err(Box::new(RunFailure { error, partial }));
            }
            self.record(&mut rec);
            observe(self, t_end);
        }
        self.stats.wall_time += start.elapsed().as_secs_f64();
        Ok(rec.finish(self.stats.clone()))
    }

    /// The current state as a one-row result (the row a run would record now).
    pub fn current_row(&self) -> RunResult {
        let mut rec = Recorder::new(&self.problem.model);
        self.record(&mut rec);
        rec.finish(self.stats.clone())
    }

    fn record(&self, rec: &mut Recorder) {
        let probes = probe_values(&self.problem.model, &self.state, self.state.t);
        rec.record(self.state.t, probes, &self.state.energy);
    }
}

#[cfg(test)]
mod tests;
