//! The analysis settings of a scene, and every default and range they have: one place that the
//! scene parser, the command-line and Python overrides and the stepper all check against.

use std::ops::RangeInclusive;

/// Time integrator of a dynamic analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Newmark `(a1, a2) = (γ, 2β)`; `(0.5, 0.5)` is the paper's average acceleration.
    Newmark {
        /// `a1 = γ`.
        a1: f64,
        /// `a2 = 2β`.
        a2: f64,
    },
    /// Generalized-α (Chung–Hulbert) in the Arnold–Brüls form, spectral radius `ρ∞`.
    GeneralizedAlpha {
        /// High-frequency spectral radius `ρ∞ ∈ [0, 1]`.
        rho_inf: f64,
    },
}

impl Integrator {
    /// `(αm, αf, γ, β)` of the Arnold–Brüls form (Newmark: `αm = αf = 0`).
    pub fn alpha_form(self) -> (f64, f64, f64, f64) {
        match self {
            Integrator::Newmark { a1, a2 } => (0.0, 0.0, a1, 0.5 * a2),
            Integrator::GeneralizedAlpha { rho_inf } => {
                let alpha_m = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
                let alpha_f = rho_inf / (rho_inf + 1.0);
                let gamma = 0.5 + alpha_f - alpha_m;
                (alpha_m, alpha_f, gamma, 0.25 * (gamma + 0.5).powi(2))
            }
        }
    }
}

/// The acceleration coefficient `c_a` of a step `dt` (`ẅ_{n+1} = c_a w_{n+1} − r_n`, see
/// `crate::stepping`).
pub fn acceleration_coefficient(alpha_m: f64, alpha_f: f64, beta: f64, dt: f64) -> f64 {
    (1.0 - alpha_m) / ((1.0 - alpha_f) * beta * dt * dt)
}

/// How many shooting subintervals.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Subintervals {
    /// A fixed number.
    Count(usize),
    /// Chosen from the stiffness of the time-discrete u-ODE.
    Auto,
}

/// How a time step's link ODE is marched in `u` (`analysis.march`; [`SpaceMarch::default_for`]
/// when a scene gives none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpaceMarch {
    /// RK4 on the state itself, the paper's march (`"plain"`).
    Plain,
    /// RK4 on the deviation of `(x, y, ψ, ψ')` from the shape the history predicts
    /// (`"shifted"`, crate::link's `shifted.rs`): a space error proportional to the step's
    /// motion, not to `d⁴/Δt²`, where the integrator damps its highest modes and the step's
    /// `λ d` is at most `max_lambda_step`; elsewhere plain.
    Shifted {
        /// [`SHIFTED_MAX_LAMBDA_STEP`] for a run; its error estimate's companions scale it by
        /// their own `λ d` against the run's, so that they march as the run does.
        max_lambda_step: f64,
    },
}

/// The largest `λ d` (bending exponent times RK4 step) at which a run marches a step shifted:
/// the shifted march is stable to `λ d = 0.5` (measured: the spin-up with generalized-α 0.9 at
/// `Δt = 1e-4` failed at 0.66 and ran at 0.5; the plain march runs to about 1), and the error
/// estimate's space companion, with `2d` and `2Δt`, has `√2` times the run's `λ d` (λ grows as
/// `Δt^(-1/2)`). A companion marching plain where the run marched shifted made the space
/// estimate 78 times the true error (the hub move at `Δt = 2.5e-4`, `d = 0.02`, `λ d = 0.46`).
pub const SHIFTED_MAX_LAMBDA_STEP: f64 = 0.5 / std::f64::consts::SQRT_2;

/// Least high-mode damping `γ − ½` of the time integrator at which a step is marched shifted:
/// generalized-α with `ρ∞ ≤ 0.95`, Newmark with `a1 ≥ 0.526`. The shifted march's error feeds
/// the period-2-4 Δt oscillation that an undamped scheme leaves: measured on the spin-up to
/// 20 s (step 0.005), undamped Newmark at `Δt = 1.25e-3` stops on the energy guard at 6.3 s
/// shifted (plain: runs), `ρ∞ = 0.98` and 0.99 at `Δt = 5e-4` at 1.7 and 1.3 s (plain: runs,
/// 3.3 s), `ρ∞ = 0.95` runs at both.
pub const SHIFTED_MIN_HIGH_MODE_DAMPING: f64 = (1.0 - 0.95) / (1.0 + 0.95) - 1e-12;

/// A shifted run's step when the scene gives none, as a share of its largest step: `λ d = 0.3`,
/// a margin below the limit (a step cut's halved `dt`, at `√2` times the `λ d`, marches plain).
pub const SHIFTED_STEP_SHARE: f64 = 0.85;
/// The coarsest step a shifted run takes when the scene gives none: the shape's own resolution
/// (the hub move at `dt = 1e-3`, `d = 0.02`: a space error of 5.5e-8 m against a time error of
/// 5.7e-5 m).
pub const SHIFTED_MAX_DEFAULT_STEP: f64 = 0.02;

impl SpaceMarch {
    /// The shifted march of a run.
    pub fn shifted() -> Self {
        SpaceMarch::Shifted { max_lambda_step: SHIFTED_MAX_LAMBDA_STEP }
    }

    /// The march of a scene that names none: shifted for a dynamic one (it falls back to plain,
    /// link by link and step by step, where it is not stable), plain for a static one, which
    /// has no history to predict a shape from.
    pub fn default_for(dynamic: bool) -> Self {
        if dynamic { SpaceMarch::shifted() } else { SpaceMarch::Plain }
    }

    /// The largest `λ d` at which a step is marched shifted; 0 for the plain march.
    pub fn max_lambda_step(self) -> f64 {
        match self {
            SpaceMarch::Plain => 0.0,
            SpaceMarch::Shifted { max_lambda_step } => max_lambda_step,
        }
    }

    /// The same march for a companion run with steps `space · d` and `time · Δt`.
    pub fn scaled(self, space: f64, time: f64) -> Self {
        match self {
            SpaceMarch::Plain => SpaceMarch::Plain,
            SpaceMarch::Shifted { max_lambda_step } => {
                SpaceMarch::Shifted { max_lambda_step: max_lambda_step * space / time.sqrt() }
            }
        }
    }
}

/// Which errors a dynamic run's output columns are Richardson-extrapolated out of, with its
/// error estimate's companion runs (see [`crate::accuracy::extrapolate`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Extrapolation {
    /// The run's own values (`extrapolate = false`).
    #[default]
    Off,
    /// Both the time and the space error (`extrapolate = true`), from the companions `(d, 2Δt)`
    /// and `(2d, 2Δt)`, with `(d, 4Δt)` for the extrapolated values' error.
    TimeAndSpace,
    /// The space error only (`extrapolate = "space"`), from a companion `(2d, Δt)`: for motion
    /// whose time error is not yet in its asymptotic range (a release that rings fast modes),
    /// where the time correction would not hold. The time companion `(d, 2Δt)` then estimates
    /// the error left.
    Space,
}

impl Extrapolation {
    /// Whether the values are extrapolated at all.
    pub fn is_on(self) -> bool {
        self != Extrapolation::Off
    }

    /// Its key in the JSON output and in Python (`"off"`, `"time_and_space"`, `"space"`).
    pub fn key(self) -> &'static str {
        match self {
            Extrapolation::Off => "off",
            Extrapolation::TimeAndSpace => "time_and_space",
            Extrapolation::Space => "space",
        }
    }
}

/// Analysis settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// Dynamic (time stepping) or static.
    pub dynamic: bool,
    /// End time, s.
    pub t_end: f64,
    /// Time step, s.
    pub dt: f64,
    /// Time integrator.
    pub integrator: Integrator,
    /// Shooting subintervals.
    pub subintervals: Subintervals,
    /// RK4 step in u.
    pub step: f64,
    /// When the scene gives no `step` (dynamic): the links' fastest bending rate
    /// `max √(EI / (ρA L⁴))`, 1/s, by which the step follows `dt` ([`step_following_dt`]), here
    /// and under every override of `dt` that gives no step.
    pub step_follows_dt: Option<f64>,
    /// Gravity, m/s².
    pub gravity: [f64; 2],
    /// How often a failed time step may be halved before the run stops (0: never).
    pub step_cuts: usize,
    /// Stop when the total energy grows by more than this fraction of the energy in play
    /// (0: never).
    pub energy_guard: f64,
    /// Whether a static solve counts its equilibrium's unstable directions (a spectrum slice
    /// of the linearised problem: 10-50 times the solve itself).
    pub stability: bool,
    /// A dynamic run that picks its own `dt`, `d` and `N` to meet this error (see
    /// [`crate::accuracy::target`]); `None` runs the steps as given.
    pub tolerance: Option<Tolerance>,
    /// Whether and how a dynamic run's output columns are Richardson-extrapolated with its error
    /// estimate's companion runs.
    pub extrapolate: Extrapolation,
    /// How each time step's link ODE is marched in `u`.
    pub march: SpaceMarch,
}

/// The error a run is to meet: the largest estimated error over the run (space plus time) of
/// each column named, in the column's own units.
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerance {
    /// The error allowed, > 0.
    pub value: f64,
    /// The probe columns (`probe.quantity`) it applies to; empty: every probe column.
    pub columns: Vec<String>,
}

/// The integrator of a scene that names none: generalized-α with `ρ∞ = 0.9`, which runs every
/// shipped scene and the open links (a pendulum, an arm released under gravity) on which
/// undamped Newmark grows a 2-4 Δt oscillation; it damps only that, and stays second order. The
/// paper's scenes name the paper's Newmark 0.5 / 0.5 explicitly.
pub const DEFAULT_INTEGRATOR: Integrator = Integrator::GeneralizedAlpha { rho_inf: DEFAULT_RHO_INF };
/// `ρ∞` of generalized-α when a scene gives none.
pub const DEFAULT_RHO_INF: f64 = 0.9;
/// Newmark's `(a1, a2)` when a scene names Newmark without them: the paper's average
/// acceleration.
pub const DEFAULT_NEWMARK: (f64, f64) = (0.5, 0.5);
/// Whether a static solve counts its equilibrium's unstable directions when a scene does not say.
pub const DEFAULT_STABILITY: bool = true;
/// The paper's RK4 step in `u`.
pub const DEFAULT_STEP: f64 = 0.005;
/// The RK4 step per `dt · √(EI / (ρA L⁴))` of the fastest link when a dynamic scene gives no
/// step ([`step_following_dt`]).
///
/// Why the step follows `dt`: a time step's u-ODE has the bending exponent
/// `λ⁴ = ρA L⁴ c_a / EI ∝ 1 / (ω_L Δt)²` (`ω_L = √(EI / (ρA L⁴))`), and RK4's space error grows
/// as `(λ d)⁴ ∝ d⁴ / (ω_L Δt)²` while the time error falls as `Δt²`: at a fixed `d` a smaller
/// `Δt` alone makes a run less accurate once the space error dominates (the robot arm's hub
/// move at `d = 0.005`: the tip 2.5e-5 m off at `Δt = 2e-3`, 6.9e-6 at 1e-3, 4.4e-6 at 5e-4).
/// The ratio of the two is `C (d / (ω_L Δt))⁴`; `C` depends on the motion, from 1e-3 (a
/// released strip pendulum, whose error is its swing's) to about 2 (the four-bar, its coupler
/// the fastest link, 0-0.5 s). This factor keeps the space error within half the time error
/// at `C = 2`; the note of [`crate::accuracy::estimate`] says when a run's estimate finds it
/// larger anyway.
pub const STEP_PER_LINK_TIME: f64 = 0.7;

/// The RK4 step of a dynamic scene that gives none, at its time step for the links' fastest
/// bending rate `omega` (1/s; 0 when every link is rigid). Marched plain: proportional to `dt`
/// ([`STEP_PER_LINK_TIME`]), never coarser than [`DEFAULT_STEP`] (the shipped scenes that give
/// no step keep it at their `dt`) nor finer than the smallest accepted. Marched shifted (where
/// the integrator damps its highest modes): a share [`SHIFTED_STEP_SHARE`] of the largest step
/// it takes, `max_lambda_step / λ` with `λ = (c_a / ω²)^{1/4}` at `dt`, between the plain rule's
/// step and [`SHIFTED_MAX_DEFAULT_STEP`].
pub fn step_following_dt(a: &Analysis, omega: f64) -> f64 {
    if omega <= 0.0 {
        return DEFAULT_STEP;
    }
    let plain = (STEP_PER_LINK_TIME * omega * a.dt).clamp(*STEP_RANGE.start(), DEFAULT_STEP);
    let (alpha_m, alpha_f, gamma, beta) = a.integrator.alpha_form();
    match a.march {
        SpaceMarch::Shifted { max_lambda_step } if gamma - 0.5 >= SHIFTED_MIN_HIGH_MODE_DAMPING => {
            let lambda =
                (acceleration_coefficient(alpha_m, alpha_f, beta, a.dt) / (omega * omega)).powf(0.25);
            (SHIFTED_STEP_SHARE * max_lambda_step / lambda).clamp(plain, SHIFTED_MAX_DEFAULT_STEP)
        }
        _ => plain,
    }
}

/// The RK4 steps accepted: down to a million steps per link.
pub const STEP_RANGE: RangeInclusive<f64> = 1e-6..=1.0;

/// The smallest `analysis.tolerance`.
pub const MIN_TOLERANCE: f64 = 1e-12;
/// Subintervals of a static analysis when a scene gives none.
pub const DEFAULT_STATIC_SUBINTERVALS: usize = 2;
/// Most subintervals accepted.
pub const MAX_SUBINTERVALS: usize = 100_000;
/// Nested halvings of a failed time step when a scene gives none, and the most accepted.
pub const DEFAULT_STEP_CUTS: usize = 3;
/// Most nested halvings accepted.
pub const MAX_STEP_CUTS: usize = 10;
/// The energy guard when a scene gives none.
pub const DEFAULT_ENERGY_GUARD: f64 = 0.02;

/// A setting that breaks its rule.
#[derive(Debug, Clone, PartialEq)]
pub struct SettingError {
    /// The table it is in: `analysis` or `path`.
    pub table: &'static str,
    /// The key in the table, e.g. `dt` or `integrator.a1`.
    pub field: String,
    /// The rule, with the offending value.
    pub message: String,
}

impl std::fmt::Display for SettingError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}.{}: {}", self.table, self.field, self.message)
    }
}

fn broken(field: &str, message: String) -> SettingError {
    SettingError { table: "analysis", field: field.into(), message }
}

/// The rule of each setting: the value accepted, or what is wrong with it.
pub mod rules {
    use super::*;

    /// End time: non-negative and finite.
    pub fn t_end(v: f64) -> Result<f64, SettingError> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(broken("t_end", format!("must be non-negative and finite, got {v}")))
        }
    }

    /// Time step: positive and finite.
    pub fn dt(v: f64) -> Result<f64, SettingError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(broken("dt", format!("must be positive and finite, got {v}")))
        }
    }

    /// RK4 step in `u`: within [`STEP_RANGE`].
    pub fn step(v: f64) -> Result<f64, SettingError> {
        if v.is_finite() && STEP_RANGE.contains(&v) {
            Ok(v)
        } else {
            let (lo, hi) = (STEP_RANGE.start(), STEP_RANGE.end());
            Err(broken("step", format!("the RK4 step in u must lie in [{lo:e}, {hi}], got {v}")))
        }
    }

    /// A subinterval count: 1 to [`MAX_SUBINTERVALS`].
    pub fn subintervals(n: i64) -> Result<Subintervals, SettingError> {
        match usize::try_from(n) {
            Ok(n) if (1..=MAX_SUBINTERVALS).contains(&n) => Ok(Subintervals::Count(n)),
            _ => Err(broken("subintervals", format!("must be between 1 and {MAX_SUBINTERVALS}, got {n}"))),
        }
    }

    /// Subintervals given as a word: `"auto"` (chosen from the step's stiffness) is the one.
    pub fn subintervals_word(w: &str) -> Result<Subintervals, SettingError> {
        match w {
            "auto" => Ok(Subintervals::Auto),
            _ => Err(broken("subintervals", format!("must be a whole number or \"auto\", got \"{w}\""))),
        }
    }

    /// Nested halvings of a failed step: 0 to [`MAX_STEP_CUTS`].
    pub fn step_cuts(n: i64) -> Result<usize, SettingError> {
        match usize::try_from(n) {
            Ok(n) if n <= MAX_STEP_CUTS => Ok(n),
            _ => Err(broken("step_cuts", format!("must be between 0 and {MAX_STEP_CUTS}, got {n}"))),
        }
    }

    /// The energy guard: non-negative and finite.
    pub fn energy_guard(g: f64) -> Result<f64, SettingError> {
        if g.is_finite() && g >= 0.0 {
            Ok(g)
        } else {
            Err(broken("energy_guard", format!("must be non-negative and finite, got {g}")))
        }
    }

    /// An error tolerance: positive and finite.
    pub fn tolerance(v: f64) -> Result<f64, SettingError> {
        if !(v.is_finite() && v > 0.0) {
            return Err(broken("tolerance", format!("must be positive and finite, got {v}")));
        }
        if v < MIN_TOLERANCE {
            // A search for 5e-324 ran attempts of ever finer steps for as long as it was let.
            return Err(broken(
                "tolerance",
                format!(
                    "{v:e} is below {MIN_TOLERANCE:e}, what a run's double-precision arithmetic resolves \
                     (Newton's tolerance and the march's rounding): give {MIN_TOLERANCE:e} or more"
                ),
            ));
        }
        Ok(v)
    }

    /// Newmark: `a1 ≥ 0.5` (unconditionally stable, at most first-order damping), `a2 > 0`.
    pub fn newmark(a1: f64, a2: f64) -> Result<Integrator, SettingError> {
        if !(a1.is_finite() && a1 >= 0.5) {
            return Err(broken("integrator.a1", format!("must be at least 0.5, got {a1}")));
        }
        if !(a2.is_finite() && a2 > 0.0) {
            return Err(broken("integrator.a2", format!("must be positive, got {a2}")));
        }
        Ok(Integrator::Newmark { a1, a2 })
    }

    /// Generalized-α: `ρ∞ ∈ [0, 1]`.
    pub fn generalized_alpha(rho_inf: f64) -> Result<Integrator, SettingError> {
        if rho_inf.is_finite() && (0.0..=1.0).contains(&rho_inf) {
            Ok(Integrator::GeneralizedAlpha { rho_inf })
        } else {
            Err(broken("integrator.rho_inf", format!("must lie in [0, 1], got {rho_inf}")))
        }
    }
}

/// Analysis settings to override after loading (CLI flags, Python keyword arguments); `None`
/// keeps the scene's value. Checked by the same [`rules`] as the scene file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// End time, s.
    pub t_end: Option<f64>,
    /// Time step, s.
    pub dt: Option<f64>,
    /// Shooting subintervals (the count is checked by [`rules::subintervals`]).
    pub subintervals: Option<Subintervals>,
    /// RK4 step in `u`.
    pub step: Option<f64>,
}

impl Overrides {
    /// Applies the overrides to `a`, or says which breaks its rule (then `a` is unchanged).
    /// A static analysis has no time: `t_end` and `dt` do not apply to it.
    pub fn apply(&self, a: &mut Analysis) -> Result<(), SettingError> {
        for (field, given) in [("t_end", self.t_end.is_some()), ("dt", self.dt.is_some())] {
            if given && !a.dynamic {
                let message = "does not apply to a static analysis (analysis.kind = \"static\")".into();
                return Err(broken(field, message));
            }
        }
        let mut out = a.clone();
        if let Some(t) = self.t_end {
            out.t_end = rules::t_end(t)?;
        }
        if let Some(dt) = self.dt {
            out.dt = rules::dt(dt)?;
        }
        if let Some(n) = self.subintervals {
            out.subintervals = match n {
                Subintervals::Auto => Subintervals::Auto,
                Subintervals::Count(n) => rules::subintervals(i64::try_from(n).unwrap_or(i64::MAX))?,
            };
        }
        match (self.step, out.step_follows_dt) {
            (Some(d), _) => {
                out.step = rules::step(d)?;
                out.step_follows_dt = None;
            }
            (None, Some(omega)) => out.step = step_following_dt(&out, omega),
            (None, None) => {}
        }
        *a = out;
        Ok(())
    }
}
