//! The simulation facade: a scene made ready to step (its problem, stepper and run state), a
//! step with its release, recovery and checks, runs to an end time, and what a caller reads.

use std::time::Instant;

use gmsm_core::{Newton, ShootingBuffers};

use super::problem::Problem;
use super::solver::{auto_subintervals_for, dynamic_newton_options, stiffness_exponent, too_stiff_for};
use super::state::RunState;
use super::stepper::Stepper;
use super::watch::Watch;
use crate::equilibrium::static_links;
use crate::error::SimError;
use crate::grid::Grid;
use crate::integrator::Scheme;
use crate::model::{Model, Subintervals, rules};
use crate::observe::{
    Energy, Recorder, damping_power, generalized_loads, probe_columns, probe_values, reaction_values,
};
use crate::results::{RunFailure, RunResult, RunStats};

/// A time-stepping simulation of a [`Model`]: the problem, the stepper, the run state, and what
/// the diagnostics watching it remember (module docs of [`crate::stepping`]).
pub struct Simulation {
    pub(super) problem: Problem,
    pub(super) stepper: Stepper,
    pub(super) state: RunState,
    pub(super) watch: Watch,
    /// The rows of the run going on ([`run_with`](Self::run_with)), for its checkpoints.
    pub(super) recording: Option<Recorder>,
    /// The rows recorded before a checkpoint this simulation resumed from: its next run goes
    /// on with them.
    pub(super) resumed_rows: Option<RunResult>,
    /// Whether a step locates where its stops and contacts switch (`impacts.rs`); the
    /// start-up's pre-steps hold them where they are.
    pub(super) locate_switches: bool,
}

impl Simulation {
    /// Prepares a dynamic run: initial static solve when holds are given, consistent initial
    /// accelerations when loads act at `t = 0`.
    pub fn new(model: Model) -> Result<Self, SimError> {
        let mut sim = Self::sized(model, true)?;
        sim.refine_for_release();
        sim.start()?;
        Ok(sim)
    }

    /// The scene straight and at rest at `t = 0`, without the start-up: what the start-up's
    /// pre-step and the instability check run build on. `N` as the scene says, raised to the
    /// automatic one when the step's stiffness is more than [`MAX_LAMBDA_PER_SUBINTERVAL`] per
    /// subinterval or [`MAX_LAMBDA_PER_RK4_STEP`] per RK4 step.
    pub(super) fn at_rest(model: Model) -> Result<Self, SimError> {
        Self::sized(model, false)
    }

    /// [`at_rest`](Self::at_rest); with `check_memory`, refused before anything is allocated when
    /// the run would not fit in the memory free ([`crate::limits`]). The start-up's and the
    /// checks' copies on other grids are not checked: the estimate bounds the whole run's peak.
    pub(super) fn sized(model: Model, check_memory: bool) -> Result<Self, SimError> {
        if !model.analysis.dynamic {
            return Err(SimError::Setup(format!(
                "scene \"{}\" is static (analysis.kind = \"static\"): use solve_static",
                model.name
            )));
        }
        rules::step(model.analysis.step).map_err(|e| SimError::Setup(e.to_string()))?;
        crate::limits::check_steps(&model).map_err(SimError::Setup)?;
        let problem = Problem::new(model);
        let (model, scheme) = (&problem.model, problem.scheme);
        let lambda = stiffness_exponent(model, scheme.ca(problem.dt));
        let automatic = auto_subintervals_for(lambda);
        let (n_sub, raised_from) = match model.analysis.subintervals {
            // Too few to be accurate even where Newton converges: raised, and reported.
            Subintervals::Count(n) if too_stiff_for(lambda, n, model.analysis.step) => (automatic, Some(n)),
            Subintervals::Count(n) => (n, None),
            Subintervals::Auto => (automatic, None),
        };
        let n_sub = model.subintervals_fitting_loads(n_sub).map_err(SimError::Setup)?;
        if check_memory {
            crate::limits::check_memory(model, n_sub).map_err(SimError::Setup)?;
        }
        let grid = Grid::new(n_sub, model.analysis.step);
        let state = RunState::at_rest(model, grid, &static_links(model));
        let newton = Newton::new(dynamic_newton_options()).map_err(|e| SimError::Setup(e.to_string()))?;
        let stats = RunStats {
            subintervals: n_sub,
            subintervals_raised_from: raised_from,
            stiffness_exponent: lambda,
            rk4_step: grid.rk4_step(),
            ..Default::default()
        };
        let stepper = Stepper { newton, buffers: ShootingBuffers::default(), stats };
        let mut sim = Self {
            problem,
            stepper,
            state,
            watch: Watch::default(),
            recording: None,
            resumed_rows: None,
            locate_switches: true,
        };
        sim.initial_sides();
        sim.reset_energy_reference();
        Ok(sim)
    }

    /// The generalized loads and energies of the current state become the references of the
    /// input work and of the energy guard.
    pub(super) fn reset_energy_reference(&mut self) {
        let (model, s) = (&self.problem.model, &mut self.state);
        s.loads_prev = generalized_loads(model, s, s.t);
        s.damping_power = damping_power(model, s);
        s.energy = s.energy_now(model);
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
        &self.stepper.stats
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
        self.state.scene_grid.unwrap_or(self.state.grid).steps()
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
    /// growing sub-steps (see `startup.rs`); a failed step is redone as `recovery.rs` allows, and
    /// a failure that remains is named by the [`diagnostics`](super::diagnostics).
    pub fn step(&mut self) -> Result<f64, SimError> {
        self.check_inputs_at(self.state.t + self.problem.dt)?;
        let (dt, scheme) = (self.problem.dt, self.problem.scheme);
        let (t0, step0, steps0) = (self.state.t, self.state.step, self.stepper.stats.steps);
        let shifted0 = self.stepper.stats.shifted_steps;
        let result = if self.state.step == 0 && !self.problem.model.holds.is_empty() {
            self.release(dt, scheme)
        } else {
            self.advance(dt, scheme, 0)
        };
        if result.is_ok() {
            // Sub-steps (release, recovery) make one recorded step, ending exactly on the grid.
            self.state.step = step0 + 1;
            self.stepper.stats.steps = steps0 + 1;
            let shifted = self.stepper.stats.shifted_steps > shifted0;
            self.stepper.stats.shifted_steps = shifted0 + usize::from(shifted);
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
        let model = &self.problem.model;
        self.recording = Some(match self.resumed_rows.take() {
            // The checkpoint's rows end with the state's.
            Some(earlier) => Recorder::continuing(model, earlier),
            None => {
                let mut rec = Recorder::new(model);
                self.record(&mut rec);
                rec
            }
        });
        let start = Instant::now();
        let steps = ((t_end - self.state.t) / self.problem.dt - 1e-9).ceil().max(0.0) as usize;
        let mut failure = None;
        for _ in 0..steps {
            if let Some(signal) = crate::interrupt::requested() {
                failure = Some(SimError::Interrupted { t: self.state.t, signal });
                break;
            }
            if let Err(error) = self.step() {
                failure = Some(error);
                break;
            }
            let ((t, probes), energy) = (self.row_now(), self.state.energy);
            self.recording.as_mut().expect("recording").record(t, probes, &energy);
            observe(self, t_end);
        }
        self.stepper.stats.wall_time += start.elapsed().as_secs_f64();
        let rows = self.recording.take().expect("recording").finish(self.stepper.stats.clone());
        match failure {
            None => Ok(rows),
            Some(error) => Err(Box::new(RunFailure { error, partial: rows })),
        }
    }

    /// An error naming the input that is not a number at `t` (an expression undefined there,
    /// such as `sqrt(1 - t)` after 1 s): the step is not taken, and the failure is the input's,
    /// not the integrator's or the mechanism's.
    fn check_inputs_at(&self, t: f64) -> Result<(), SimError> {
        let model = &self.problem.model;
        for (input, name) in model.inputs.iter().zip(&model.input_names) {
            let v = input.value(t);
            if !v.is_finite() {
                return Err(SimError::Setup(format!(
                    "input \"{name}\" is {v} at t = {t:.6} s, the end of the next step: give an input \
                     defined over the whole run (to t_end = {} s)",
                    model.analysis.t_end
                )));
            }
        }
        Ok(())
    }

    /// The current state as a one-row result (the row a run would record now).
    pub fn current_row(&self) -> RunResult {
        let mut rec = Recorder::new(&self.problem.model);
        self.record(&mut rec);
        rec.finish(self.stepper.stats.clone())
    }

    /// The run state now: a checkpoint to come back to with [`set_state`](Self::set_state).
    pub fn checkpoint(&self) -> RunState {
        self.state.clone()
    }

    /// Goes back (or on) to `state`, a checkpoint of this simulation or of one of the same
    /// scene: the run continues from it as it did from there. What the diagnostics remember
    /// starts again, and the step count of the statistics is the state's.
    pub fn set_state(&mut self, state: RunState) {
        let stats = &mut self.stepper.stats;
        (stats.steps, stats.subintervals) = (state.step, state.grid.subintervals());
        self.state = state;
        self.stepper.buffers = ShootingBuffers::default();
        self.watch.forget();
    }

    /// Takes a step of `h` with `scheme` from the current state (on failure the state is
    /// unchanged); a full step feeds the instability signal.
    pub(super) fn take_step(&mut self, h: f64, scheme: Scheme) -> Result<(), SimError> {
        if self.state.sides.is_empty() {
            self.stepper.take_step(&mut self.problem, &mut self.state, h, scheme)?;
        } else if !self.locate_switches {
            // The start-up's pre-steps: the stops and contacts held where they are.
            self.hold_sides();
            self.stepper.take_step(&mut self.problem, &mut self.state, h, scheme)?;
        } else {
            self.step_through_contacts(h, scheme)?;
        }
        if h == self.problem.dt {
            // The instability signal is read on full steps only.
            self.watch.observe_step(&self.problem.model, &self.state);
        }
        Ok(())
    }

    fn record(&self, rec: &mut Recorder) {
        let (t, probes) = self.row_now();
        rec.record(t, probes, &self.state.energy);
    }

    /// The time, the probe values and the reactions now (the energies are the state's).
    fn row_now(&self) -> (f64, Vec<f64>) {
        let model = &self.problem.model;
        let mut values = probe_values(model, &self.state, self.state.t);
        values.extend(reaction_values(model, &self.state));
        (self.state.t, values)
    }
}
