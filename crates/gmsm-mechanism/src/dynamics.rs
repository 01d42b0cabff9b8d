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

use std::time::Instant;

use gmsm_core::{
    Error as CoreError, JacobianUpdate, MultipleShooting, Newton, NewtonOptions, ShootingBuffers,
    ShootingOptions, SolveStats, steps_for,
};

use crate::integrator::Field;
pub use crate::integrator::Scheme;
use crate::joints::JointSet;
use crate::link::{DE, DPSI, E, H, LinkSystem, NU, PSI, X, Y, build_link};
use crate::model::{GroundRotation, Integrator, JointKind, Load, Model, Quantity, Subintervals};
pub use crate::results::{RunFailure, RunResult, StaticResult};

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
    /// The initial static solve failed.
    #[error("initial static solve failed: {0}")]
    Static(CoreError),
    /// Settings that cannot be run.
    #[error("{0}")]
    Setup(String),
}

/// Per-link state on the half-step grid.
#[derive(Debug, Clone)]
struct LinkState {
    n: usize,
    /// Full state at every half-grid point, row-major (`points × n`).
    q: Vec<f64>,
    /// `dq/du` at the full grid points (even indices), row-major; odd rows unused.
    dq: Vec<f64>,
    x: Field,
    y: Field,
    psi: Field,
}

/// Statistics of a run.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunStats {
    /// Time steps taken.
    pub steps: usize,
    /// Newton iterations over all steps.
    pub newton_iterations: usize,
    /// Most Newton iterations in one step.
    pub max_iterations: usize,
    /// Jacobian evaluations over all steps.
    pub jacobian_evaluations: usize,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Wall time of the stepping, s.
    pub wall_time: f64,
    /// Subintervals used.
    pub subintervals: usize,
    /// Failed steps that were redone, by halved steps or with more subintervals.
    pub recoveries: usize,
    /// Of those, the retries with more subintervals ([`subintervals`](Self::subintervals) is
    /// the count in force at the end).
    pub refinements: usize,
    /// The scene's `N` when it was raised at the start to the automatic one because the
    /// stiffness across a subinterval, `λ / N`, exceeded [`MAX_LAMBDA_PER_SUBINTERVAL`].
    pub subintervals_raised_from: Option<usize>,
}

/// Largest stiffness exponent per subinterval, `λ / N`, run as given. Rounding is amplified
/// about `exp(λ / N)` across a subinterval: at 12 that is 1.6e5, harmless; the spin-up at
/// dt = 1e-4 (λ = 155) with N = 5 (31 per subinterval) converged for 63 steps and then failed,
/// and those steps were off by 0.35 % of the deflection (N = 13 and more agree to 1e-9).
pub const MAX_LAMBDA_PER_SUBINTERVAL: f64 = 12.0;

impl RunStats {
    /// Mean Newton iterations per step.
    pub fn mean_iterations(&self) -> f64 {
        self.newton_iterations as f64 / self.steps.max(1) as f64
    }
}

/// Energies at one instant, J.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Energy {
    /// Kinetic.
    pub kinetic: f64,
    /// Strain (bending + axial).
    pub strain: f64,
    /// Gravity potential.
    pub potential: f64,
    /// Work done on the mechanism by inputs and applied loads since `t = 0`.
    pub input_work: f64,
    /// `kinetic + strain + potential − input_work`: constant for an exact undamped solution.
    pub total: f64,
}

impl SimError {
    /// The time of the step that failed, for the errors of a time step.
    pub fn time(&self) -> Option<f64> {
        match self {
            SimError::StepFailed { t, .. }
            | SimError::TooFewSubintervals { t, .. }
            | SimError::Instability { t, .. }
            | SimError::EnergyGrowth { t, .. } => Some(*t),
            SimError::Static(_) | SimError::Setup(_) => None,
        }
    }
}

/// A time-stepping simulation of a [`Model`].
pub struct Simulation {
    model: Model,
    links: Vec<Box<dyn LinkSystem>>,
    joints: JointSet,
    scheme: Scheme,
    dt: f64,
    shooting: ShootingOptions,
    steps_per_sub: usize,
    newton: Newton,
    mu: Vec<f64>,
    mu_prev: Option<Vec<f64>>,
    mu_prev2: Option<Vec<f64>>,
    state: Vec<LinkState>,
    t: f64,
    step: usize,
    work: f64,
    loads_prev: Vec<(f64, f64)>,
    stats: RunStats,
    sawtooth: Vec<Vec<f64>>,
    /// Total energy at `t = 0` and the largest energy in play so far, for the energy guard.
    energy_now: Energy,
    energy0: f64,
    energy_scale: f64,
    /// The guard's relative growth and energy scale over the last steps.
    energy_growth: Vec<(f64, f64)>,
    /// Storage handed from each step's shooting problem to the next.
    buffers: ShootingBuffers,
    /// The two latest checkpoints (older first), for the check run after an instability.
    checkpoints: [Option<Checkpoint>; 2],
    /// A check run itself: takes no checkpoints and makes no check runs.
    checking: bool,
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
    /// It ran past the failure: the step was too coarse for the motion.
    Passed {
        /// Start of the check run.
        from: f64,
        /// How far it ran.
        through: f64,
    },
}

/// The state a check run restarts from.
#[derive(Debug, Clone)]
struct Checkpoint {
    t: f64,
    step: usize,
    /// `N` then (a later refinement changes the layout of the unknowns, not the grid).
    subintervals: usize,
    state: Vec<LinkState>,
    mu: Vec<f64>,
    /// The unknowns one and two steps earlier, for the check run's predictor.
    mu_prev: Option<Vec<f64>>,
    mu_prev2: Option<Vec<f64>>,
    work: f64,
    loads_prev: Vec<(f64, f64)>,
    energy0: f64,
    energy_scale: f64,
}

/// Steps between checkpoints: a check run covers 25-50 steps (50-100 half steps).
const CHECKPOINT_EVERY: usize = 25;

/// Shooting options, steps per subinterval and number of half-grid points.
fn grid(subintervals: usize, step: f64) -> (ShootingOptions, usize, usize) {
    let m = steps_for(1.0 / subintervals as f64, step);
    (ShootingOptions { subintervals, max_step: step }, m, 2 * m * subintervals + 1)
}

/// `λ = (Aρ L⁴ c_a / EI)^{1/4}`: the growth rate across a link of the transverse solutions of
/// the time-discrete u-ODE. Multiple shooting needs `λ / N` of order one.
pub fn stiffness_exponent(model: &Model, ca: f64) -> f64 {
    model
        .links
        .iter()
        .map(|l| (l.props.rho_a * l.props.length.powi(4) * ca / l.props.ei).powf(0.25))
        .fold(0.0, f64::max)
}

/// The automatic number of subintervals: `max(4, ⌈λ/2⌉)`, at most 400.
pub fn auto_subintervals(model: &Model, ca: f64) -> usize {
    subintervals_for(stiffness_exponent(model, ca))
}

/// [`auto_subintervals`] for a known `λ`.
fn subintervals_for(lambda: f64) -> usize {
    ((lambda / 2.0).ceil() as usize).clamp(4, 400)
}

impl Simulation {
    /// Prepares a dynamic run: initial static solve when holds are given, consistent initial
    /// accelerations when loads act at `t = 0`.
    pub fn new(model: Model) -> Result<Self, SimError> {
        Self::build(model, true)
    }

    /// `startup`: run the initial static solve and the consistent start where the scene needs
    /// them (off for the internal copies those two use).
    fn build(model: Model, startup: bool) -> Result<Self, SimError> {
        if !model.analysis.dynamic {
            return Err(SimError::Setup(format!(
                "scene \"{}\" is static (analysis.kind = \"static\"): use solve_static",
                model.name
            )));
        }
        let step = model.analysis.step;
        if !(step.is_finite() && (crate::scene::MIN_STEP..=1.0).contains(&step)) {
            return Err(SimError::Setup(format!(
                "analysis.step = {step}: the RK4 step in u must lie in [{:e}, 1]",
                crate::scene::MIN_STEP
            )));
        }
        let scheme = Scheme::of(model.analysis.integrator);
        let dt = model.analysis.dt;
        let lambda = stiffness_exponent(&model, scheme.ca(dt));
        let automatic = subintervals_for(lambda);
        let (n_sub, raised_from) = match model.analysis.subintervals {
            // Too few to be accurate even where Newton converges: raised, and reported.
            Subintervals::Count(n) if lambda > MAX_LAMBDA_PER_SUBINTERVAL * n as f64 => (automatic, Some(n)),
            Subintervals::Count(n) => (n, None),
            Subintervals::Auto => (automatic, None),
        };
        let (shooting, m, points) = grid(n_sub, model.analysis.step);
        let links: Vec<Box<dyn LinkSystem>> =
            model.links.iter().map(|l| build_link(l.props.clone(), true)).collect();
        let newton = Newton::new(dynamic_newton_options()).map_err(|e| SimError::Setup(e.to_string()))?;
        let per_unit = (2 * m * n_sub) as f64;
        let mut sim = Self {
            joints: model.joint_set(),
            links,
            scheme,
            dt,
            shooting,
            steps_per_sub: m,
            newton,
            mu: Vec::new(),
            mu_prev: None,
            mu_prev2: None,
            state: Vec::new(),
            t: 0.0,
            step: 0,
            work: 0.0,
            loads_prev: Vec::new(),
            stats: RunStats {
                subintervals: n_sub,
                subintervals_raised_from: raised_from,
                ..Default::default()
            },
            sawtooth: Vec::new(),
            energy_now: Energy::default(),
            energy0: 0.0,
            energy_scale: 0.0,
            energy_growth: Vec::new(),
            buffers: ShootingBuffers::default(),
            checkpoints: [None, None],
            checking: false,
            model,
        };
        // Straight, at rest.
        sim.mu = initial_unknowns(&sim.model, n_sub);
        let initial: Vec<LinkState> = sim
            .model
            .links
            .iter()
            .map(|l| {
                let n = l.props.dim();
                let mut q = vec![0.0; points * n];
                for k in 0..points {
                    l.initial_state(k as f64 / per_unit, &mut q[k * n..(k + 1) * n]);
                }
                let col = |c: usize| (0..points).map(|k| q[k * n + c]).collect::<Vec<_>>();
                LinkState {
                    n,
                    x: Field::at_rest(col(X)),
                    y: Field::at_rest(col(Y)),
                    psi: Field::at_rest(col(PSI)),
                    dq: vec![0.0; points * n],
                    q,
                }
            })
            .collect();
        sim.state = initial;
        // Derivatives at the grid points, for Hermite interpolation of the resting state (the
        // statics right-hand side: at rest its kinematic rows are exact).
        for (spec, s) in sim.model.links.iter().zip(&mut sim.state) {
            let statics = build_link(spec.props.clone(), false);
            let n = s.n;
            for k in (0..points).step_by(2) {
                let (q, dq) = (&s.q[k * n..(k + 1) * n], &mut s.dq[k * n..(k + 1) * n]);
                statics.rhs(k as f64 / per_unit, q, dq);
            }
        }
        for link in &mut sim.links {
            if let Some(t) = link.inertia_mut() {
                t.per_unit = per_unit;
                for v in [&mut t.rx, &mut t.ry, &mut t.rpsi, &mut t.sx, &mut t.sy] {
                    v.resize(points, 0.0);
                }
            }
        }
        if startup && !sim.model.holds.is_empty() {
            sim.initial_static_solve()?;
        }
        if startup && sim.loads_at_start() {
            sim.consistent_start()?;
        }
        sim.loads_prev = sim.generalized_loads();
        let e = sim.compute_energy();
        sim.energy_now = e;
        sim.energy0 = e.total;
        sim.energy_scale = e.kinetic + e.strain + e.potential.abs();
        Ok(sim)
    }

    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// The model being simulated.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// Run statistics so far.
    pub fn stats(&self) -> &RunStats {
        &self.stats
    }

    /// Time step.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Whether anything acts at `t = 0` that makes zero initial accelerations wrong.
    fn loads_at_start(&self) -> bool {
        let m = &self.model;
        if m.analysis.gravity != [0.0, 0.0] || !m.holds.is_empty() {
            return true;
        }
        let acting = |l: &Load| match l {
            Load::None => false,
            Load::Constant(v) => *v != 0.0,
            Load::Input(i) => m.inputs[*i].value(0.0) != 0.0,
        };
        m.joints.iter().any(|j| match &j.kind {
            JointKind::Ground { rotation: GroundRotation::Torque(i), .. } => acting(&Load::Input(*i)),
            JointKind::Free { force, moment } | JointKind::Plate { force, moment, .. } => {
                force.iter().any(acting) || acting(moment)
            }
            JointKind::Slider { force, .. } => acting(force),
            JointKind::Ground { .. } => false,
        })
    }

    /// Static equilibrium with the holds in force, by load continuation when needed; the result
    /// becomes the state at rest at `t = 0`.
    fn initial_static_solve(&mut self) -> Result<(), SimError> {
        let mut held = self.model.held_joint_set().map_err(SimError::Setup)?;
        let statics: Vec<Box<dyn LinkSystem>> =
            self.model.links.iter().map(|l| build_link(l.props.clone(), false)).collect();
        let mu = solve_with_continuation(&self.model, &statics, &mut held, self.shooting, 0.0)?;
        self.mu = mu;
        self.refresh_grid_states(&statics)?;
        for s in &mut self.state {
            let n = s.n;
            let col = |c: usize| (0..s.q.len() / n).map(|k| s.q[k * n + c]).collect::<Vec<_>>();
            s.x = Field::at_rest(col(X));
            s.y = Field::at_rest(col(Y));
            s.psi = Field::at_rest(col(PSI));
        }
        Ok(())
    }

    /// Replaces the zero initial accelerations by those of a short pre-step (module docs).
    fn consistent_start(&mut self) -> Result<(), SimError> {
        // Shorter than the first release sub-step, so that the start it gives is resolved.
        let tau = self.dt / f64::powi(2.0, RELEASE_SUBSTEPS as i32 + 3);
        let pre = Scheme { alpha_m: 0.0, alpha_f: 0.0, gamma: 1.0, beta: 0.5 };
        // The pre-step's u-ODE is stiffer (c_a ∝ 1/τ²): solve it on a shooting grid of its own.
        let n_sub = auto_subintervals(&self.model, pre.ca(tau)).max(self.shooting.subintervals);
        let mut copy = self.at_rest_copy(n_sub)?;
        copy.take_step(tau, pre)
            .map_err(|e| SimError::Setup(format!("consistent start (pre-step {tau:.1e} s): {e}")))?;
        self.adopt_initial_accelerations(&copy);
        Ok(())
    }

    /// A copy of this simulation's current (resting) configuration on another shooting grid.
    fn at_rest_copy(&self, n_sub: usize) -> Result<Simulation, SimError> {
        let mut model = self.model.clone();
        model.analysis.subintervals = Subintervals::Count(n_sub);
        let mut other = Simulation::build(model, false)?;
        let points_other = other.state[0].x.w.len();
        let steps_self = self.grid_steps();
        for (li, s) in self.state.iter().enumerate() {
            let n = s.n;
            for k in 0..points_other {
                let u = k as f64 / (points_other - 1) as f64;
                let q = interpolate(s, u, steps_self);
                other.state[li].q[k * n..(k + 1) * n].copy_from_slice(&q);
                other.state[li].x.w[k] = q[X];
                other.state[li].y.w[k] = q[Y];
                other.state[li].psi.w[k] = q[PSI];
            }
        }
        other.mu = unknowns_from_states(&other);
        Ok(other)
    }

    fn adopt_initial_accelerations(&mut self, pre: &Simulation) {
        let per_self = (self.state[0].x.w.len() - 1) as f64;
        let per_pre = (pre.state[0].x.w.len() - 1) as f64;
        for (li, s) in self.state.iter_mut().enumerate() {
            let p = &pre.state[li];
            for k in 0..s.x.w.len() {
                // The pre-step's acceleration field sampled at this grid (linear: it is smooth).
                let kp = k as f64 / per_self * per_pre;
                let k0 = (kp.floor() as usize).min(p.x.w.len() - 1);
                let k1 = (k0 + 1).min(p.x.w.len() - 1);
                let w = kp - k0 as f64;
                let lerp = |f: &Field| (1.0 - w) * f.acc[k0] + w * f.acc[k1];
                for (field, value) in
                    [(&mut s.x, lerp(&p.x)), (&mut s.y, lerp(&p.y)), (&mut s.psi, lerp(&p.psi))]
                {
                    field.a[k] = value;
                    field.acc[k] = value;
                }
            }
        }
    }

    /// Advances one time step of the scene's `dt`; returns the new time.
    ///
    /// After a release (held displacements let go at `t = 0`) the first step is covered by
    /// growing sub-steps `Δt/2^m, Δt/2^m, Δt/2^(m−1), …, Δt/2`: the accelerations jump at the
    /// released joints, and a full first step would smear that jump over `Δt`.
    pub fn step(&mut self) -> Result<f64, SimError> {
        let (dt, scheme) = (self.dt, self.scheme);
        let (t0, step0, steps0) = (self.t, self.step, self.stats.steps);
        let result = if self.step == 0 && !self.model.holds.is_empty() {
            let m = RELEASE_SUBSTEPS;
            let mut sizes = vec![dt / f64::powi(2.0, m as i32)];
            sizes.extend((1..=m).rev().map(|k| dt / f64::powi(2.0, k as i32)));
            let r = sizes.iter().try_for_each(|&h| {
                self.newton.forget_jacobian();
                self.take_step(h, scheme)
            });
            self.restart_after_substeps();
            r
        } else {
            self.advance(dt, scheme, 0)
        };
        if result.is_ok() {
            // Sub-steps (release, recovery) make one recorded step, ending exactly on the grid.
            self.step = step0 + 1;
            self.stats.steps = steps0 + 1;
            self.t = t0 + dt;
        }
        match result {
            Ok(()) => {
                self.check_energy()?;
                if !self.checking && self.step % CHECKPOINT_EVERY == 0 {
                    let newer = self.checkpoints[1].take();
                    self.checkpoints = [newer, Some(self.checkpoint())];
                }
                Ok(self.t)
            }
            Err(e) => Err(self.with_check(self.classify_failure(e))),
        }
    }

    fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            t: self.t,
            step: self.step,
            subintervals: self.shooting.subintervals,
            state: self.state.clone(),
            mu: self.mu.clone(),
            mu_prev: self.mu_prev.clone(),
            mu_prev2: self.mu_prev2.clone(),
            work: self.work,
            loads_prev: self.loads_prev.clone(),
            energy0: self.energy0,
            energy_scale: self.energy_scale,
        }
    }

    /// An instability error with the verdict of a check run: the last steps again with half
    /// the time step, from the older checkpoint. The same failure time means the mechanism
    /// (no integrator gets past it), a sooner one the integrator's instability, none a step too
    /// coarse for the motion. Costs at most 100 half steps, once per run.
    fn with_check(&self, e: SimError) -> SimError {
        let SimError::Instability { t, signal, growth, roughness, steps, hint, check: None } = e else {
            return e;
        };
        let check = if self.checking { None } else { self.check_run(t) };
        let hint = match &check {
            Some(InstabilityCheck::SameTime { from, at }) => format!(
                "A check run from t = {from:.4} s with dt/2 fails at t = {at:.4} s as well: the failure \
                 does not move with the time step, so the mechanism reached a state the model cannot \
                 follow (a link folding through a singular configuration, an end whipping), and \
                 neither another integrator nor a smaller step gets past it"
            ),
            Some(InstabilityCheck::Sooner { from, at }) => format!(
                "A check run from t = {from:.4} s with dt/2 fails sooner, at t = {at:.4} s: the \
                 integrator's instability, which smaller steps bring on earlier. {hint}"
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

    /// Runs from the older checkpoint with dt/2 (recovery as in the run) to two steps past
    /// `t_fail`.
    fn check_run(&self, t_fail: f64) -> Option<InstabilityCheck> {
        let cp = self.checkpoints.iter().flatten().next()?;
        let mut model = self.model.clone();
        model.analysis.dt = 0.5 * self.dt;
        model.analysis.subintervals = Subintervals::Count(cp.subintervals);
        let mut sim = Simulation::build(model, false).ok()?;
        if sim.grid_steps() != self.grid_steps() {
            return None; // N was raised for the half step: the checkpoint's grid does not fit
        }
        // The predictor's history at the half spacing, by quadratic interpolation of the
        // checkpoint's: μ(t − dt/2) = (3 μ(t) + 6 μ(t − dt) − μ(t − 2 dt)) / 8, μ(t − dt) as kept.
        if let (Some(p1), Some(p2)) = (&cp.mu_prev, &cp.mu_prev2) {
            let half: Vec<f64> =
                cp.mu.iter().zip(p1).zip(p2).map(|((a, b), c)| (3.0 * a + 6.0 * b - c) / 8.0).collect();
            sim.mu_prev = Some(half);
            sim.mu_prev2 = Some(p1.clone());
        }
        sim.checking = true;
        sim.t = cp.t;
        sim.step = 2 * cp.step;
        sim.stats.steps = sim.step;
        sim.state = cp.state.clone();
        sim.mu = cp.mu.clone();
        sim.work = cp.work;
        sim.loads_prev = cp.loads_prev.clone();
        sim.energy0 = cp.energy0;
        sim.energy_scale = cp.energy_scale;
        let through = t_fail + 2.0 * self.dt;
        while sim.t < through - 1e-9 * self.dt {
            if let Err(e) = sim.step() {
                // Only a failed step is a verdict; anything else leaves the question open.
                let at = e.time()?;
                return Some(if at < t_fail - 2.0 * self.dt {
                    InstabilityCheck::Sooner { from: cp.t, at }
                } else {
                    InstabilityCheck::SameTime { from: cp.t, at }
                });
            }
        }
        Some(InstabilityCheck::Passed { from: cp.t, through: sim.t })
    }

    /// The energy guard: with or without numerical damping the total energy (kinetic + strain +
    /// potential − input work) must not grow; an integrator going unstable makes it grow long
    /// before Newton fails (aluminium slider crank under undamped Newmark: +1 % at 5.4 s, Newton
    /// failure only at 6.7 s), so the run stops there instead of returning the growth as results.
    fn check_energy(&mut self) -> Result<(), SimError> {
        let guard = self.model.analysis.energy_guard;
        let e = self.compute_energy();
        self.energy_now = e;
        self.energy_scale =
            self.energy_scale.max(e.kinetic + e.strain + e.potential.abs() + e.input_work.abs());
        let growth = (e.total - self.energy0) / self.energy_scale.max(f64::MIN_POSITIVE);
        self.energy_growth.push((growth, self.energy_scale));
        if self.energy_growth.len() > ENERGY_GUARD_STEPS {
            self.energy_growth.remove(0);
        }
        // While the energy in play is still building up (the first steps from rest, a ramp),
        // relative errors of rounding or start-up size can exceed any guard. An instability
        // grows against an established energy: ask for a growth that rose over the last
        // ENERGY_GUARD_STEPS steps while the energy in play changed by less than 10 %.
        let full = self.energy_growth.len() == ENERGY_GUARD_STEPS;
        let (first_growth, first_scale) = self.energy_growth[0];
        // And an energy in play worth guarding: above a millionth of the energy that bends every
        // link through one radian (Σ EI/L), so that start-up noise of 1e-20 J is ignored.
        let floor = 1e-6 * self.model.links.iter().map(|l| l.props.ei / l.props.length).sum::<f64>();
        let established = full && self.energy_scale < 1.1 * first_scale && self.energy_scale > floor;
        if guard > 0.0 && growth > guard && established && growth > first_growth {
            return Err(SimError::EnergyGrowth {
                t: self.t,
                growth,
                guard,
                hint: instability_hint(self.model.analysis.integrator),
            });
        }
        Ok(())
    }

    /// Takes a step of `h`; when Newton fails, redoes it, up to `analysis.step_cuts` times
    /// nested (each counted in [`RunStats::recoveries`]): with more subintervals when the
    /// u-ODE is too stiff for the current `N` (the halved step would outgrow it, or the march
    /// overflowed or made the Jacobian singular), otherwise as two halves.
    fn advance(&mut self, h: f64, scheme: Scheme, depth: usize) -> Result<(), SimError> {
        match self.take_step(h, scheme) {
            // A growing high-frequency oscillation is the integrator's, not the step's: halving
            // the step would only make it grow sooner. Name it at once.
            Err(e @ SimError::StepFailed { .. }) if depth == 0 && self.looks_unstable(&e) => {
                Err(self.classify_failure(e))
            }
            Err(e @ SimError::StepFailed { .. }) if depth < self.model.analysis.step_cuts => {
                let too_stiff = !self.can_cut(h, scheme) || stiffness_symptom(&e);
                if too_stiff && self.refine_subintervals(h, scheme) {
                    self.stats.recoveries += 1;
                    self.stats.refinements += 1;
                    return self.advance(h, scheme, depth + 1);
                }
                if !self.can_cut(h, scheme) {
                    return Err(e);
                }
                self.stats.recoveries += 1;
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
    /// history, the grid states and the link terms carry over untouched: the smallest such
    /// `N' ≥ max(2N, automatic N for a step h)`, at most 400. `false` when there is none.
    fn refine_subintervals(&mut self, h: f64, scheme: Scheme) -> bool {
        let total = self.grid_steps();
        let (old, d) = (self.shooting.subintervals, self.shooting.max_step);
        let want = (2 * old).max(auto_subintervals(&self.model, scheme.ca(h)));
        let Some(new) = (want..=total.min(400)).find(|&k| k * steps_for(1.0 / k as f64, d) == total) else {
            return false;
        };
        let (shooting, m, _) = grid(new, d);
        self.shooting = shooting;
        self.steps_per_sub = m;
        self.stats.subintervals = new;
        self.mu = unknowns_from_states(self);
        // The extrapolation history and the instability signal are per node: start them again.
        self.restart_after_substeps();
        self.sawtooth.clear();
        true
    }

    fn looks_unstable(&self, e: &SimError) -> bool {
        matches!(self.classify_instability(e.clone()), SimError::Instability { .. })
    }

    /// A halved step stiffens the u-ODE (`λ ∝ Δt^{-1/2}`): cut only while the subintervals
    /// still cover it (the automatic choice for the half step at most 4 N; N = 20 at λ ≈ 155
    /// was measured to converge).
    fn can_cut(&self, h: f64, scheme: Scheme) -> bool {
        auto_subintervals(&self.model, scheme.ca(0.5 * h)) <= 4 * self.shooting.subintervals
    }

    /// After steps of another length: the extrapolation history and the kept factorisation
    /// no longer fit the next step.
    fn restart_after_substeps(&mut self) {
        self.newton.forget_jacobian();
        self.mu_prev = None;
        self.mu_prev2 = None;
    }

    fn take_step(&mut self, dt: f64, scheme: Scheme) -> Result<(), SimError> {
        let t_new = self.t + dt;
        let coefficients = scheme.at(dt);
        let (ca, cv) = (coefficients.ca, coefficients.cv);
        for (link, s) in self.links.iter_mut().zip(&self.state) {
            let Some(tm) = link.inertia_mut() else { continue };
            tm.ca = ca;
            tm.cv = cv;
            let damped = !tm.sx.is_empty();
            let rotary = !tm.rpsi.is_empty();
            for k in 0..s.x.w.len() {
                let (rx, sx) = s.x.terms(k, &coefficients);
                let (ry, sy) = s.y.terms(k, &coefficients);
                tm.rx[k] = rx;
                tm.ry[k] = ry;
                if damped {
                    tm.sx[k] = sx;
                    tm.sy[k] = sy;
                }
                if rotary {
                    tm.rpsi[k] = s.psi.terms(k, &coefficients).0;
                }
            }
        }
        self.joints.set_time(t_new, 1.0, &self.model.inputs);
        self.joints.set_inertia(ca);
        self.newton
            .set_residual_tol(residual_tolerance(&self.model, ca))
            .map_err(|e| SimError::Setup(e.to_string()))?;
        // Extrapolated guess: quadratic through the last three steps (linear after one): the
        // first Newton correction then starts an order of Δt smaller.
        let mut guess = self.mu.clone();
        match (&self.mu_prev, &self.mu_prev2) {
            (Some(p1), Some(p2)) => {
                for ((g, a), b) in guess.iter_mut().zip(p1).zip(p2) {
                    *g = 3.0 * (*g - a) + b;
                }
            }
            (Some(p1), None) => {
                for (g, a) in guess.iter_mut().zip(p1) {
                    *g = 2.0 * *g - a;
                }
            }
            _ => {}
        }
        let failed = |source| SimError::StepFailed { t: t_new, step: self.step + 1, source };
        let buffers = std::mem::take(&mut self.buffers);
        let mut problem = MultipleShooting::with_buffers(&self.links, &self.joints, self.shooting, buffers)
            .map_err(|e| SimError::Setup(e.to_string()))?;
        let stats = self.newton.solve(&mut problem, &mut guess).map_err(failed)?;
        // Newton's last residual was marched from the solution: its grid comes for free.
        let states = problem.profile_states(&guess).map_err(failed)?;
        fill_grid_states(&mut self.state, &self.links, states);
        self.buffers = problem.into_buffers();
        self.record_stats(&stats);
        self.mu_prev2 = self.mu_prev.take();
        self.mu_prev = Some(std::mem::replace(&mut self.mu, guess));
        for s in &mut self.state {
            let n = s.n;
            for k in 0..s.x.w.len() {
                let (x, y, p) = (s.q[k * n + X], s.q[k * n + Y], s.q[k * n + PSI]);
                s.x.advance(k, x, &coefficients);
                s.y.advance(k, y, &coefficients);
                s.psi.advance(k, p, &coefficients);
            }
        }
        self.t = t_new;
        self.step += 1;
        let loads = self.generalized_loads();
        for (now, before) in loads.iter().zip(&self.loads_prev) {
            self.work += 0.5 * (now.0 + before.0) * (now.1 - before.1);
        }
        self.loads_prev = loads;
        if dt == self.dt {
            // The instability signal is read on full steps only.
            self.sawtooth.push(self.kinematic_unknowns());
            if self.sawtooth.len() > 16 {
                self.sawtooth.remove(0);
            }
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

    /// Grid states (RK4 grid from the converged unknowns) and half points (cubic Hermite).
    fn refresh_grid_states(&mut self, links: &[Box<dyn LinkSystem>]) -> Result<(), SimError> {
        let mut problem = MultipleShooting::new(links, &self.joints, self.shooting)
            .map_err(|e| SimError::Setup(e.to_string()))?;
        let states = problem.profile_states(&self.mu).map_err(|source| SimError::StepFailed {
            t: self.t,
            step: self.step,
            source,
        })?;
        fill_grid_states(&mut self.state, links, states);
        Ok(())
    }

    /// Generalized (force, displacement) pairs of every loaded or driven joint, for the
    /// input work (trapezoidal in time).
    fn generalized_loads(&self) -> Vec<(f64, f64)> {
        let m = &self.model;
        let t = self.t;
        let value = |l: &Load| match l {
            Load::None => 0.0,
            Load::Constant(v) => *v,
            Load::Input(i) => m.inputs[*i].value(t),
        };
        let mut out = Vec::new();
        for j in &m.joints {
            let e0 = j.ends[0];
            let q = self.end_state(e0.link, e0.at_end);
            match &j.kind {
                JointKind::Ground { rotation: GroundRotation::Angle(_), .. } => {
                    let moment: f64 = j
                        .ends
                        .iter()
                        .map(|e| {
                            let p = &m.links[e.link].props;
                            let s = if e.at_end { 1.0 } else { -1.0 };
                            s * p.ei / p.length * self.end_state(e.link, e.at_end)[DPSI]
                        })
                        .sum();
                    out.push((moment, q[PSI]));
                }
                JointKind::Ground { rotation: GroundRotation::Torque(i), .. } => {
                    out.push((value(&Load::Input(*i)), q[PSI]));
                }
                JointKind::Ground { .. } => {}
                JointKind::Free { force, moment } | JointKind::Plate { force, moment, .. } => {
                    out.push((value(&force[0]), q[X]));
                    out.push((value(&force[1]), q[Y]));
                    out.push((value(moment), q[PSI]));
                }
                JointKind::Slider { axis, force, .. } => {
                    out.push((value(force), q[X] * axis[0] + q[Y] * axis[1]))
                }
            }
        }
        out
    }

    fn end_state(&self, link: usize, at_end: bool) -> &[f64] {
        let s = &self.state[link];
        let k = if at_end { s.q.len() / s.n - 1 } else { 0 };
        &s.q[k * s.n..(k + 1) * s.n]
    }

    /// Energies now (computed once per step, when the step is taken).
    pub fn energy(&self) -> Energy {
        self.energy_now
    }

    fn compute_energy(&self) -> Energy {
        let mut e = Energy { input_work: self.work, ..Default::default() };
        let h = 1.0 / ((self.state[0].x.w.len() - 1) / 2) as f64;
        for (spec, s) in self.model.links.iter().zip(&self.state) {
            let p = &spec.props;
            let l = p.length;
            let n = s.n;
            let points = s.x.w.len();
            let simpson = |f: &dyn Fn(usize) -> f64| {
                (0..(points - 1) / 2)
                    .map(|g| h / 6.0 * (f(2 * g) + 4.0 * f(2 * g + 1) + f(2 * g + 2)))
                    .sum::<f64>()
            };
            let rot = if p.rotary_inertia { p.rho_i } else { 0.0 };
            e.kinetic += 0.5
                * l
                * simpson(&|k| rot * s.psi.v[k].powi(2) + p.rho_a * (s.x.v[k].powi(2) + s.y.v[k].powi(2)));
            e.strain += 0.5 / l
                * simpson(&|k| {
                    let bend = p.ei * s.q[k * n + DPSI].powi(2);
                    if p.stretch { bend + p.ea * s.q[k * n + DE].powi(2) } else { bend }
                });
            if p.gravity != [0.0, 0.0] {
                e.potential -=
                    l * p.rho_a * simpson(&|k| p.gravity[0] * s.q[k * n + X] + p.gravity[1] * s.q[k * n + Y]);
            }
        }
        e.total = e.kinetic + e.strain + e.potential - e.input_work;
        e
    }

    /// RK4 steps over a link (`N × steps per subinterval`): [`state_at`](Self::state_at) at
    /// `u = k / grid_steps()` is a grid value, not an interpolant.
    pub fn grid_steps(&self) -> usize {
        self.steps_per_sub * self.shooting.subintervals
    }

    /// The state of link `link` at `u`, interpolated (cubic Hermite) from the grid.
    pub fn state_at(&self, link: usize, u: f64) -> Vec<f64> {
        let s = &self.state[link];
        interpolate(s, u, self.grid_steps())
    }

    /// Probe values now, as `(column name, value)` in scene order.
    pub fn probes(&self) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        for p in &self.model.probes {
            let q = self.state_at(p.point.link, p.point.u);
            let spec = &self.model.links[p.point.link];
            let p0 = spec.position(p.point.u);
            let phi = p.frame.map(|i| self.model.inputs[i].value(self.t) - self.model.inputs[i].value(0.0));
            for &quantity in &p.quantities {
                let v = match quantity {
                    Quantity::X => q[X],
                    Quantity::Y => q[Y],
                    Quantity::Psi => q[PSI],
                    Quantity::Dx => q[X] - p0[0],
                    Quantity::Dy => q[Y] - p0[1],
                    Quantity::XLocal => {
                        let f = phi.unwrap_or(0.0);
                        f.cos() * q[X] + f.sin() * q[Y]
                    }
                    Quantity::YLocal => {
                        let f = phi.unwrap_or(0.0);
                        -f.sin() * q[X] + f.cos() * q[Y]
                    }
                    Quantity::E => q[E],
                    Quantity::H => q[H],
                    Quantity::Nu => q[NU],
                    Quantity::Moment => spec.props.ei / spec.props.length * q[DPSI],
                };
                out.push((format!("{}.{}", p.name, quantity.name()), v));
            }
        }
        out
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
        let t_end = t_end.unwrap_or(self.model.analysis.t_end);
        let mut rec = Recorder::new(self);
        let start = Instant::now();
        let steps = ((t_end - self.t) / self.dt - 1e-9).ceil().max(0.0) as usize;
        for _ in 0..steps {
            if let Err(error) = self.step() {
                self.stats.wall_time += start.elapsed().as_secs_f64();
                let partial = rec.finish(self);
                return Err(Box::new(RunFailure { error, partial }));
            }
            rec.record(self);
            observe(self, t_end);
        }
        self.stats.wall_time += start.elapsed().as_secs_f64();
        Ok(rec.finish(self))
    }

    /// Positions, angles and extensions among the unknowns, each scaled by its link length
    /// (forces left out: their scale differs by orders of magnitude).
    fn kinematic_unknowns(&self) -> Vec<f64> {
        let offsets = self.model.offsets();
        let n = self.model.state_dim();
        let mut out = Vec::new();
        for mu in self.mu.chunks(n) {
            for (i, l) in self.model.links.iter().enumerate() {
                let o = offsets[i];
                out.push(mu[o + PSI]);
                out.push(mu[o + X] / l.props.length);
                out.push(mu[o + Y] / l.props.length);
                if l.props.stretch {
                    out.push(mu[o + E] / l.props.length);
                }
            }
        }
        out
    }

    /// What entry `k` of [`Self::kinematic_unknowns`] is, for messages.
    fn kinematic_name(&self, k: usize) -> String {
        let per_node: Vec<(usize, &'static str)> = self
            .model
            .links
            .iter()
            .enumerate()
            .flat_map(|(i, l)| {
                let mut v = vec![(i, "angle"), (i, "x"), (i, "y")];
                if l.props.stretch {
                    v.push((i, "axial extension"));
                }
                v
            })
            .collect();
        let (link, what) = per_node[k % per_node.len()];
        let node = k / per_node.len();
        format!("the {what} of link \"{}\" (subinterval {node})", self.model.links[link].name)
    }

    /// Names a Newton failure: an instability ([`classify_instability`](Self::classify_instability)),
    /// else too few subintervals for the step's stiffness, else a plain step failure.
    fn classify_failure(&self, e: SimError) -> SimError {
        let e = self.classify_instability(e);
        let SimError::StepFailed { t, step, source } = e else { return e };
        let lambda = stiffness_exponent(&self.model, self.scheme.ca(self.dt));
        let needed = subintervals_for(lambda);
        if self.shooting.subintervals < needed {
            let subintervals = self.shooting.subintervals;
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
        let v = &self.sawtooth;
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
                signal: self.kinematic_name(k),
                growth,
                roughness,
                check: None,
                steps: d3.len() - 1,
                hint: instability_hint(self.model.analysis.integrator),
            }
        } else {
            e
        }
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

/// Steps over which the energy guard asks the growth to rise.
const ENERGY_GUARD_STEPS: usize = 20;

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

/// `m` of the release sub-steps `Δt/2^m, Δt/2^m, …, Δt/2` (see [`Simulation::step`]).
const RELEASE_SUBSTEPS: usize = 6;

/// Residual tolerance of a time step: [`DYNAMIC_RESIDUAL_TOL`], or the rounding level when
/// larger. Forces carry rounding of order `ε c_a Aρ L²|x|` (the inertia term is `c_a` times an
/// absolute position), and through `ψ'' ∝ L²/EI · force` angles and curvatures inherit it as
/// `ε λ⁴` relative (`λ⁴ = Aρ L⁴ c_a / EI`). In practice the floor sits three orders below
/// that bound (measured on the four-bar's pre-step, `λ⁴ ≈ 6e8`: stall at 8e-12).
fn residual_tolerance(model: &Model, ca: f64) -> f64 {
    let lambda4 = stiffness_exponent(model, ca).powi(4);
    DYNAMIC_RESIDUAL_TOL.max(1e-3 * f64::EPSILON * lambda4)
}

/// Scaled residual tolerance of a time step (see [`dynamic_newton_options`]).
const DYNAMIC_RESIDUAL_TOL: f64 = 1e-13;

/// Stores a profile (flat stacked states on the uniform RK4 grid, as
/// [`MultipleShooting::profile_states`] gives them) on the half-step grid: grid points as
/// marched, their derivatives, and the half points by cubic Hermite interpolation.
fn fill_grid_states(state: &mut [LinkState], links: &[Box<dyn LinkSystem>], states: &[f64]) {
    let stride: usize = state.iter().map(|s| s.n).sum();
    let points = states.len() / stride;
    let h = 1.0 / (points - 1) as f64;
    let mut o = 0;
    for (s, link) in state.iter_mut().zip(links) {
        let n = s.n;
        for (g, q) in states.chunks_exact(stride).enumerate() {
            let k = 2 * g;
            let q = &q[o..o + n];
            s.q[k * n..(k + 1) * n].copy_from_slice(q);
            link.rhs(g as f64 * h, q, &mut s.dq[k * n..(k + 1) * n]);
        }
        for g in 0..points - 1 {
            let (a, b, mid) = (2 * g, 2 * g + 2, 2 * g + 1);
            for c in 0..n {
                s.q[mid * n + c] =
                    0.5 * (s.q[a * n + c] + s.q[b * n + c]) + h / 8.0 * (s.dq[a * n + c] - s.dq[b * n + c]);
            }
        }
        o += n;
    }
}

/// Newton settings for time steps: full Newton within a step, the last factorisation reused
/// for the first iteration of the next step.
///
/// The residual tolerance is on the scaled residual (forces against the inertial force scale
/// of the step, positions against the link length). It is so small because the energy balance
/// of the slider crank was measured to need it: with `1e-11` its error stopped falling as
/// `Δt²` below `Δt = 0.0025`.
fn dynamic_newton_options() -> NewtonOptions {
    NewtonOptions {
        residual_tol: DYNAMIC_RESIDUAL_TOL,
        step_tol: 1e-14,
        max_iterations: 30,
        // Measured on the shipped scenes: a fresh Jacobian per iteration, with the previous
        // step's factorisation kept for each step's first iteration, needs ~2 iterations per
        // step (slider crank 2.02, spin-up 1.95, four-bar 3.07) at the same wall time as modified
        // Newton, which needed 3.4-6.3 (Reuse { max_age: 6, max_contraction: 0.25 }).
        jacobian: JacobianUpdate::EveryIteration,
        reuse_across_solves: true,
        speculative_jacobian: true,
        ..Default::default()
    }
}

/// Unknowns of the straight initial configuration.
fn initial_unknowns(model: &Model, n_sub: usize) -> Vec<f64> {
    let offsets = model.offsets();
    let n = model.state_dim();
    let mut mu = vec![0.0; n * n_sub];
    for j in 0..n_sub {
        let u = j as f64 / n_sub as f64;
        for (i, l) in model.links.iter().enumerate() {
            let o = j * n + offsets[i];
            l.initial_state(u, &mut mu[o..o + l.props.dim()]);
        }
    }
    mu
}

fn unknowns_from_states(sim: &Simulation) -> Vec<f64> {
    let n = sim.model.state_dim();
    let offsets = sim.model.offsets();
    let n_sub = sim.shooting.subintervals;
    let mut mu = vec![0.0; n * n_sub];
    for j in 0..n_sub {
        for (i, s) in sim.state.iter().enumerate() {
            let k = 2 * j * sim.steps_per_sub;
            mu[j * n + offsets[i]..j * n + offsets[i] + s.n].copy_from_slice(&s.q[k * s.n..(k + 1) * s.n]);
        }
    }
    mu
}

/// Cubic Hermite interpolation of a link state at `u` from the full grid (`steps` RK4 steps).
fn interpolate(s: &LinkState, u: f64, steps: usize) -> Vec<f64> {
    let n = s.n;
    let x = u.clamp(0.0, 1.0) * steps as f64;
    let g = (x.floor() as usize).min(steps.saturating_sub(1));
    let t = x - g as f64;
    let h = 1.0 / steps as f64;
    let (a, b) = (2 * g, 2 * g + 2);
    let (h00, h10, h01, h11) = (
        2.0 * t.powi(3) - 3.0 * t * t + 1.0,
        t.powi(3) - 2.0 * t * t + t,
        -2.0 * t.powi(3) + 3.0 * t * t,
        t.powi(3) - t * t,
    );
    (0..n)
        .map(|c| {
            h00 * s.q[a * n + c]
                + h10 * h * s.dq[a * n + c]
                + h01 * s.q[b * n + c]
                + h11 * h * s.dq[b * n + c]
        })
        .collect()
}

/// Solves statics with the given joint set; on failure ramps the loads (held displacements
/// included) from zero, halving the increment when a step fails.
fn solve_with_continuation(
    model: &Model,
    links: &[Box<dyn LinkSystem>],
    joints: &mut JointSet,
    shooting: ShootingOptions,
    t: f64,
) -> Result<Vec<f64>, SimError> {
    let mut newton = Newton::new(NewtonOptions { max_iterations: 40, ..Default::default() })
        .map_err(|e| SimError::Setup(e.to_string()))?;
    let mut mu = initial_unknowns(model, shooting.subintervals);
    let mut solve = |joints: &mut JointSet, lambda: f64, x: &mut Vec<f64>| -> Result<(), CoreError> {
        joints.set_time(t, lambda, &model.inputs);
        let mut problem = MultipleShooting::new(links, &*joints, shooting)?;
        let mut trial = x.clone();
        newton.solve(&mut problem, &mut trial)?;
        *x = trial;
        Ok(())
    };
    if solve(joints, 1.0, &mut mu).is_ok() {
        return Ok(mu);
    }
    let (mut lambda, mut inc) = (0.0f64, 0.125f64);
    while lambda < 1.0 {
        let next = (lambda + inc).min(1.0);
        match solve(joints, next, &mut mu) {
            Ok(()) => {
                lambda = next;
                inc = (inc * 1.5).min(0.25);
            }
            Err(e) => {
                inc *= 0.5;
                if inc < 1.0 / 4096.0 {
                    return Err(SimError::Static(e));
                }
            }
        }
    }
    Ok(mu)
}

/// A static solve of a static scene: the unknowns and the equilibrium's probe values.
pub fn solve_static(model: &Model) -> Result<StaticResult, SimError> {
    if model.analysis.dynamic {
        return Err(SimError::Setup(format!("scene \"{}\" is dynamic: use Simulation", model.name)));
    }
    let n_sub = match model.analysis.subintervals {
        Subintervals::Count(n) => n,
        Subintervals::Auto => 2,
    };
    let (shooting, _, _) = grid(n_sub, model.analysis.step);
    let links: Vec<Box<dyn LinkSystem>> =
        model.links.iter().map(|l| build_link(l.props.clone(), false)).collect();
    // Held displacements are prescribed displacements in statics.
    let mut joints = model.held_joint_set().map_err(SimError::Setup)?;
    let start = Instant::now();
    let mu = solve_with_continuation(model, &links, &mut joints, shooting, 0.0)?;
    // The probes and energies come from the stepper's grid machinery, on a copy that never steps
    // (its time step is a placeholder).
    let mut frozen = model.clone();
    frozen.analysis.dynamic = true;
    frozen.analysis.dt = 1.0;
    frozen.analysis.subintervals = Subintervals::Count(n_sub);
    let mut sim = Simulation::build(frozen, false)?;
    sim.joints = joints;
    sim.mu = mu.clone();
    sim.refresh_grid_states(&links)?;
    let probes = sim.probes();
    let energy = sim.compute_energy();
    Ok(StaticResult {
        unknowns: mu,
        probes,
        strain_energy: energy.strain,
        wall_time: start.elapsed().as_secs_f64(),
    })
}

/// Collects rows while stepping.
struct Recorder {
    result: RunResult,
}

impl Recorder {
    fn new(sim: &Simulation) -> Self {
        let mut columns = vec!["t".to_string()];
        columns.extend(sim.model.output_columns());
        let mut r = Self { result: RunResult { columns, rows: Vec::new(), stats: RunStats::default() } };
        r.record(sim);
        r
    }

    fn record(&mut self, sim: &Simulation) {
        let mut row = vec![sim.t];
        row.extend(sim.probes().into_iter().map(|(_, v)| v));
        let e = sim.energy();
        row.extend([e.kinetic, e.strain, e.potential, e.input_work, e.total]);
        self.result.rows.push(row);
    }

    fn finish(&mut self, sim: &Simulation) -> RunResult {
        let mut r = std::mem::take(&mut self.result);
        r.stats = sim.stats.clone();
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin;

    #[test]
    fn a_failure_with_fewer_subintervals_than_the_automatic_choice_says_which_to_use() {
        let mut model = builtin::load("spin_up").unwrap();
        model.analysis.integrator = Integrator::GeneralizedAlpha { rho_inf: 0.9 };
        model.analysis.dt = 1e-4;
        model.analysis.subintervals = Subintervals::Count(14); // λ / N = 11: kept
        let sim = Simulation::new(model).unwrap();
        assert_eq!(sim.stats.subintervals_raised_from, None);
        let source = CoreError::InvalidOption { field: "x", reason: "a stand-in failure".into() };
        let named = sim.classify_failure(SimError::StepFailed { t: 0.1, step: 1000, source });
        let SimError::TooFewSubintervals { subintervals, needed, .. } = &named else { panic!("{named}") };
        assert_eq!((*subintervals, *needed), (14, 78));
        assert!(named.to_string().contains("analysis.subintervals = \"auto\""), "{named}");
    }

    #[test]
    fn refining_keeps_the_grid_and_the_run_goes_on_as_if_started_so() {
        let model = builtin::load("spin_up").unwrap();
        let mut refined = Simulation::new(model.clone()).unwrap();
        for _ in 0..10 {
            refined.step().unwrap();
        }
        let (dt, scheme) = (refined.dt, refined.scheme);
        assert!(refined.refine_subintervals(dt, scheme));
        // 20 x 10 RK4 steps become 40 x 5: the same grid.
        assert_eq!((refined.shooting.subintervals, refined.steps_per_sub), (40, 5));
        assert_eq!(refined.mu.len(), 40 * model.state_dim());
        let mut from_start = model.clone();
        from_start.analysis.subintervals = Subintervals::Count(40);
        let mut direct = Simulation::new(from_start).unwrap();
        for _ in 0..10 {
            direct.step().unwrap();
        }
        for _ in 0..20 {
            refined.step().unwrap();
            direct.step().unwrap();
        }
        let (a, b) = (refined.state_at(0, 1.0), direct.state_at(0, 1.0));
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() <= 1e-9 * (1.0 + y.abs()), "{a:?} vs {b:?}");
        }
    }
}
