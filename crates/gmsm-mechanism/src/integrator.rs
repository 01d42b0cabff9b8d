//! The time discretisation shared by Newmark and generalized-α, in the Arnold–Brüls form:
//! every field `w ∈ {x, y, ψ}` at every history point has `ẅ_{n+1} = c_a w_{n+1} − r_n` and
//! `ẇ_{n+1} = c_v w_{n+1} − s_n` (see [`crate::stepping`] for the derivation and why the history
//! lives on the RK4 half-step grid).

pub use crate::model::analysis::SHIFTED_MIN_HIGH_MODE_DAMPING;
use crate::model::analysis::{Integrator, acceleration_coefficient};

/// Integrator coefficients in the Arnold–Brüls form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scheme {
    /// `αm`.
    pub alpha_m: f64,
    /// `αf`.
    pub alpha_f: f64,
    /// `γ`.
    pub gamma: f64,
    /// `β`.
    pub beta: f64,
}

impl Scheme {
    /// The coefficients of an integrator.
    pub fn of(integrator: Integrator) -> Self {
        let (alpha_m, alpha_f, gamma, beta) = integrator.alpha_form();
        Self { alpha_m, alpha_f, gamma, beta }
    }

    /// Acceleration coefficient `c_a` for step `dt`.
    pub fn ca(&self, dt: f64) -> f64 {
        acceleration_coefficient(self.alpha_m, self.alpha_f, self.beta, dt)
    }

    /// Velocity coefficient `c_v` for step `dt`.
    pub fn cv(&self, dt: f64) -> f64 {
        self.gamma / (self.beta * dt)
    }

    /// `(p, q)` of the smooth solution of steps `h` through a smooth motion `w(t)` whose
    /// positions the constraints fix: `ẇ_n = ẇ(t_n) + p h² w⃛(t_n)`, `a_n = ẅ(t_n) + q h w⃛(t_n)`
    /// (and `ẅ_n = ẅ(t_n)`), each to one order higher. Substituting these into the position and
    /// velocity updates and expanding in `h` gives `p + q/2 + β = 1/6` and `q + γ = 1/2`: Newmark
    /// 0.5/0.5 `(−1/12, 0)`, generalized-α `q = αm − αf` (Arnold and Brüls' `a_n ≈ ẅ(t_n + Δα h)`).
    ///
    /// A history that starts off this solution, the exact `(ẇ, ẅ)` at `t = 0` or the smooth
    /// solution of another step length, excites the oscillation of period `2h` that the
    /// constraints leave the scheme: its roots are `−ρ∞` twice, so the error in the accelerations,
    /// `O(h w⃛)` at the first step, grows as `n (−ρ∞)ⁿ`; for Newmark (`ρ∞ = 1`) linearly for ever.
    /// The positions stay right, the forces that hold them (a drive's torque, a joint's reaction)
    /// do not (tests/suite/reactions.rs measures both starts against the rigid-body ODE).
    pub fn smooth_offsets(&self) -> (f64, f64) {
        let q = 0.5 - self.gamma;
        (1.0 / 6.0 - self.beta - 0.5 * q, q)
    }
}

/// Position, velocity, acceleration-like and true acceleration of one field (x, y or ψ of a
/// link) at every point of the half-step grid.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct Field {
    /// Position `w`.
    pub w: Vec<f64>,
    /// Velocity `ẇ`.
    pub v: Vec<f64>,
    /// The acceleration-like variable `a` of generalized-α (`ẅ` for Newmark).
    pub a: Vec<f64>,
    /// The true acceleration `ẅ`.
    pub acc: Vec<f64>,
}

impl Field {
    /// At rest at positions `w`.
    pub fn at_rest(w: Vec<f64>) -> Self {
        let n = w.len();
        Self { w, v: vec![0.0; n], a: vec![0.0; n], acc: vec![0.0; n] }
    }

    /// Every `f`-th point: the field on the grid `f` times coarser
    /// ([`Grid::refined`](crate::grid::Grid::refined)).
    pub fn subsampled(&self, f: usize) -> Self {
        let every = |v: &[f64]| v.iter().step_by(f).copied().collect();
        Self { w: every(&self.w), v: every(&self.v), a: every(&self.a), acc: every(&self.acc) }
    }

    /// `(r, s)` at point `k`: `ẅ = c_a w − r`, `ẇ = c_v w − s`.
    #[inline(always)]
    pub fn terms(&self, k: usize, c: &StepCoefficients) -> (f64, f64) {
        let pred = self.predictor(k, c);
        let r = c.ca * pred - c.am * self.a[k] + c.af * self.acc[k];
        let s = c.cv * pred - self.v[k] - c.v_a * self.a[k];
        (r, s)
    }

    /// Advances point `k` to the converged new position `w_new`.
    #[inline(always)]
    pub fn advance(&mut self, k: usize, w_new: f64, c: &StepCoefficients) {
        let (r, s) = self.terms(k, c);
        let pred = self.predictor(k, c);
        self.a[k] = (w_new - pred) * c.inv_beta_dt2;
        self.v[k] = c.cv * w_new - s;
        self.acc[k] = c.ca * w_new - r;
        self.w[k] = w_new;
    }

    #[inline(always)]
    fn predictor(&self, k: usize, c: &StepCoefficients) -> f64 {
        self.w[k] + c.dt * self.v[k] + c.w_a * self.a[k]
    }
}

/// A [`Scheme`]'s coefficients for one step length, computed once per step: the history update
/// touches every grid point of every field, and the divisions were a visible part of it.
#[derive(Debug, Clone, Copy)]
pub struct StepCoefficients {
    dt: f64,
    /// `c_a`.
    pub ca: f64,
    /// `c_v`.
    pub cv: f64,
    /// `Δt² (½ − β)`: the predictor's weight of `a`.
    w_a: f64,
    /// `Δt (1 − γ)`: the velocity history's weight of `a`.
    v_a: f64,
    /// `αm / (1 − αf)`, `αf / (1 − αf)`.
    am: f64,
    af: f64,
    /// `1 / (β Δt²)`.
    inv_beta_dt2: f64,
    /// `γ − ½`: the scheme's damping of its highest modes (first order in it; generalized-α's
    /// is `(1 − ρ∞)/(1 + ρ∞)`).
    pub high_mode_damping: f64,
    /// The largest `λ d` at which the links march the step in the deviation from its predicted
    /// shape (`analysis.march`; the problem sets it, [`Scheme::at`] leaves it 0: plain).
    pub shifted_lambda_step: f64,
}

impl Scheme {
    /// The coefficients for a step of `dt`.
    pub fn at(&self, dt: f64) -> StepCoefficients {
        StepCoefficients {
            dt,
            ca: self.ca(dt),
            cv: self.cv(dt),
            w_a: dt * dt * (0.5 - self.beta),
            v_a: dt * (1.0 - self.gamma),
            am: self.alpha_m / (1.0 - self.alpha_f),
            af: self.alpha_f / (1.0 - self.alpha_f),
            inv_beta_dt2: 1.0 / (self.beta * dt * dt),
            high_mode_damping: self.gamma - 0.5,
            shifted_lambda_step: 0.0,
        }
    }
}
