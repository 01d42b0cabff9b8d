//! A time step's march of a link in its deviation from the predicted shape.
//!
//! In a step, the inertia term `Aρ c_a (x − x̂)` turns a relative position error `δ` of the
//! step's solution into an error `4δ/(ω Δt)²` in the stiffness a mode of frequency `ω` feels
//! (docs/benchmarks.md, issue 32): the small elastic part of the step operator is found from
//! its large inertial part. RK4's error in the state is then amplified as `Δt` shrinks. Marched
//! as `z = q − q̂(u)`, the deviation of `(x, y, ψ, ψ')` from the shape the history predicts,
//! RK4's error is proportional to the deviation instead, which is of order `Δt²`.
//!
//! The change of variables is exact, `z' = f(u, z + q̂) − q̂'`, provided `q̂'` is the derivative
//! of the `q̂` used. The march evaluates `q̂` on the half-step grid only, so `q̂` is a piecewise
//! cubic there: for x and y the C¹ cubic through the predicted values at every half-step point
//! (`x̂ = r_x / c_a`, which makes the inertia term `Aρ c_a z_x` exactly); for ψ and `ψ'` the
//! natural cubic spline through the predicted ψ at the RK4 points (`ψ̂` need not meet the
//! half points: without rotary inertia nothing else reads it). The shooting unknowns and the
//! march's Jacobian are those of `q`; only RK4's error changes.
//!
//! The shifted march is stable for a smaller `λ d` than the plain one, and it feeds an
//! oscillation that an undamped integrator leaves: above the step's `shifted_lambda_step`
//! (`crate::model::SHIFTED_MAX_LAMBDA_STEP` says why), or below `SHIFTED_MIN_HIGH_MODE_DAMPING`,
//! the link is marched as it is.
//! `analysis.march = "shifted"` asks for it; the default is the plain march.

use gmsm_core::{Error, March, MarchStats, OdeSystem, TangentProduct};

use super::layout::{DPSI, PSI, X, Y, grid_point};
use super::props::LinkProps;
use crate::integrator::{SHIFTED_MIN_HIGH_MODE_DAMPING, StepCoefficients};

/// The shifted states, in the order of [`Prediction`]'s entries.
const SHIFTED: [usize; 4] = [X, Y, PSI, DPSI];

/// The predicted shape `q̂` of [`SHIFTED`] and its rates `q̂'` at every half-step point; empty
/// when the step is marched as it is. A point load is a break: `x'` (with stretch), `ψ'` (a
/// moment) and `ψ''` (a force) jump there, so each stretch between breaks has its own pieces,
/// and a break's point holds the stretch after it, `left` the one before.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Prediction {
    pub(super) values: Vec<[f64; 4]>,
    pub(super) rates: Vec<[f64; 4]>,
    /// `(point, value, rate)` at each break, of the stretch that ends there.
    pub(super) left: Vec<(usize, [f64; 4], [f64; 4])>,
    /// Buffers kept from step to step (the prediction is rebuilt every step).
    scratch: Scratch,
}

#[derive(Debug, Clone, Default, PartialEq)]
struct Scratch {
    predicted: Vec<[f64; 3]>,
    column: Vec<f64>,
    slopes: Vec<f64>,
    spline: SplineBuffers,
}

impl Prediction {
    /// None: the step is marched as it is.
    pub(super) fn clear(&mut self) {
        self.values.clear();
        self.rates.clear();
        self.left.clear();
    }

    /// The prediction from `predicted(k) = [x̂, ŷ, ψ̂]` at the `points` half-step points,
    /// `per_unit` of them per unit `u`, broken at the RK4 points `breaks` (half-step indices,
    /// ascending). ψ and `ψ'` are shifted only where the slot holds `ψ'` itself (`bend`: not
    /// rigid, tapered or curved, no rotary inertia); ψ̂ is read at the RK4 points only.
    pub(super) fn update(
        &mut self,
        points: usize,
        predicted: impl Fn(usize) -> [f64; 3],
        per_unit: f64,
        bend: bool,
        breaks: &[usize],
    ) {
        let h = 2.0 / per_unit;
        self.clear();
        self.values.resize(points, [0.0; 4]);
        self.rates.resize(points, [0.0; 4]);
        self.scratch.predicted.clear();
        self.scratch.predicted.extend((0..points).map(predicted));
        let mut ends: Vec<usize> = std::iter::once(0)
            .chain(breaks.iter().copied().filter(|&b| b > 0 && b + 1 < points))
            .chain([points - 1])
            .collect();
        ends.dedup();
        for (i, w) in ends.windows(2).enumerate() {
            let (a, b) = (w[0], w[1]);
            // A break's point is written by the stretch after it: keep the one before.
            let before = (self.values[b], self.rates[b]);
            self.stretch(a, b, h, bend);
            if i + 2 < ends.len() {
                self.left.push((b, self.values[b], self.rates[b]));
                (self.values[b], self.rates[b]) = before;
            }
        }
    }

    /// Values and rates over the points `a..=b`, a stretch without breaks.
    fn stretch(&mut self, a: usize, b: usize, h: f64, bend: bool) {
        let Scratch { predicted, column, slopes, spline: buffers } = &mut self.scratch;
        let (values, rates) = (&mut self.values[a..=b], &mut self.rates[a..=b]);
        for c in 0..2 {
            column.clear();
            column.extend(predicted[a..=b].iter().map(|p| p[c]));
            c1_slopes(column, h, slopes);
            for k in 0..column.len() {
                (values[k][c], rates[k][c]) = (column[k], slopes[k]);
            }
        }
        if bend {
            column.clear();
            column.extend(predicted[a..=b].iter().step_by(2).map(|p| p[2]));
            for (k, &[v, dv, ddv]) in spline(column, h, buffers).iter().enumerate() {
                (values[k][2], rates[k][2]) = (v, dv);
                (values[k][3], rates[k][3]) = (dv, ddv);
            }
        }
    }

    /// Whether a step has one.
    pub(super) fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Value and rate at point `k`, of the stretch before it where `k` ends a march (`end`).
    #[inline(always)]
    fn at(&self, k: usize, end: bool) -> (&[f64; 4], &[f64; 4]) {
        if end && let Some((_, v, r)) = self.left.iter().find(|l| l.0 == k) {
            return (v, r);
        }
        (&self.values[k], &self.rates[k])
    }
}

/// Whether a time step of `props` with coefficients `c` on RK4 steps of `step` is marched
/// shifted.
pub(super) fn wanted(props: &LinkProps, c: &StepCoefficients, step: f64) -> bool {
    c.shifted_lambda_step > 0.0
        && c.ca.is_finite()
        && c.ca > 0.0
        && c.high_mode_damping >= SHIFTED_MIN_HIGH_MODE_DAMPING
        && props.bending_exponent(c.ca) * step <= c.shifted_lambda_step
}

/// Slopes at the half-step points (spacing `h / 2`) of the C¹ piecewise cubic whose pieces
/// span one RK4 step and meet every value: each step's midpoint fixes its end slope from its
/// start one (`p_mid = (p0 + p2)/2 + h (m0 − m2)/8`), at the midpoint the cubic's own
/// derivative. That leaves one constant free: the first step's quadratic gives it, and where
/// there are enough points, the offset that matches fourth-order differences over the middle
/// half, away from the boundary layers of the ends.
fn c1_slopes(p: &[f64], h: f64, m: &mut Vec<f64>) {
    let n = p.len();
    m.clear();
    m.resize(n, 0.0);
    if n < 3 {
        return;
    }
    m[0] = (-3.0 * p[0] + 4.0 * p[1] - p[2]) / h;
    for j in 0..(n - 1) / 2 {
        m[2 * j + 2] = m[2 * j] - 8.0 * (p[2 * j + 1] - 0.5 * (p[2 * j] + p[2 * j + 2])) / h;
    }
    let steps = (n - 1) / 2;
    if steps >= 8 {
        let middle = steps / 4..steps - steps / 4;
        let offset =
            middle.clone().map(|j| m[2 * j] - central_difference(p, j, h)).sum::<f64>() / middle.len() as f64;
        for j in 0..=steps {
            m[2 * j] -= offset;
        }
    }
    for j in 0..steps {
        m[2 * j + 1] = 1.5 * (p[2 * j + 2] - p[2 * j]) / h - 0.25 * (m[2 * j] + m[2 * j + 2]);
    }
}

/// Fourth-order central difference at RK4 point `j` (half-step index `2 j`) from the RK4 points.
fn central_difference(p: &[f64], j: usize, h: f64) -> f64 {
    let at = |i: usize| p[2 * i];
    (at(j - 2) - 8.0 * at(j - 1) + 8.0 * at(j + 1) - at(j + 2)) / (12.0 * h)
}

/// The natural cubic spline through `y` at spacing `h`, at the points of the grid twice as fine:
/// `[value, first, second derivative]`. Natural, although `ψ''` (the shear) need not vanish at
/// the ends: a not-a-knot spline, exact there for a cubic, made the point-loaded strip's tip in
/// a run (tests/suite/point_loads.rs) ten times less accurate than the plain march, the natural
/// one twice.
fn spline<'a>(y: &[f64], h: f64, buffers: &'a mut SplineBuffers) -> &'a [[f64; 3]] {
    let n = y.len();
    let SplineBuffers { second, c, d, out } = buffers;
    for v in [&mut *second, &mut *c, &mut *d] {
        v.clear();
        v.resize(n, 0.0);
    }
    if n >= 3 {
        // M[i-1] + 4 M[i] + M[i+1] = 6 (y[i+1] − 2 y[i] + y[i-1]) / h², M = 0 at the ends (Thomas).
        for i in 1..n - 1 {
            let rhs = 6.0 * (y[i + 1] - 2.0 * y[i] + y[i - 1]) / (h * h);
            let den = 4.0 - c[i - 1];
            (c[i], d[i]) = (1.0 / den, (rhs - d[i - 1]) / den);
        }
        for i in (1..n - 1).rev() {
            second[i] = d[i] - c[i] * second[i + 1];
        }
    }
    let m = &second;
    out.clear();
    for i in 0..n {
        let slope = if i + 1 < n {
            (y[i + 1] - y[i]) / h - h / 6.0 * (2.0 * m[i] + m[i + 1])
        } else {
            (y[i] - y[i - 1]) / h + h / 6.0 * (m[i - 1] + 2.0 * m[i])
        };
        out.push([y[i], slope, m[i]]);
        if i + 1 < n {
            let value = 0.5 * (y[i] + y[i + 1]) - h * h / 16.0 * (m[i] + m[i + 1]);
            let slope = (y[i + 1] - y[i]) / h + h / 24.0 * (m[i] - m[i + 1]);
            out.push([value, slope, 0.5 * (m[i] + m[i + 1])]);
        }
    }
    out
}

/// The spline's work arrays: its second derivatives, Thomas' coefficients, its values.
#[derive(Debug, Clone, Default, PartialEq)]
struct SplineBuffers {
    second: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
    out: Vec<[f64; 3]>,
}

/// `sys` seen in the deviation `z = q − q̂(u)`.
struct Shifted<'a, S: OdeSystem + ?Sized> {
    sys: &'a S,
    prediction: &'a Prediction,
    per_unit: f64,
    /// The point where the march ends: at a break it reads the stretch before it.
    end: usize,
}

impl<S: OdeSystem + ?Sized> Shifted<'_, S> {
    #[inline(always)]
    fn index(&self, u: f64) -> usize {
        grid_point(u, self.per_unit, self.prediction.values.len())
    }

    #[inline(always)]
    fn at(&self, u: f64) -> (&[f64; 4], &[f64; 4]) {
        let k = self.index(u);
        self.prediction.at(k, k == self.end)
    }

    /// `q = z + q̂(u)` into `q` (at most 8 states).
    #[inline(always)]
    fn unshifted(&self, u: f64, z: &[f64], q: &mut [f64; 8]) {
        shift(z, self.at(u).0, q);
    }
}

/// `q = z + value` into `q`. A link has 6 or 8 states: copies of a fixed length, where a
/// slice's copy of a length known only at run time called `memcpy` at every RK4 stage
/// (docs/benchmarks.md, 2026-12-25).
#[inline(always)]
fn shift(z: &[f64], value: &[f64; 4], q: &mut [f64; 8]) {
    if z.len() == 8 {
        q.copy_from_slice(&z[..8]);
    } else {
        q[..6].copy_from_slice(&z[..6]);
    }
    for (&i, s) in SHIFTED.iter().zip(value) {
        q[i] += s;
    }
}

/// `dq − rate` in place (the shifted states are among the first six).
#[inline(always)]
fn less(rate: &[f64; 4], dq: &mut [f64]) {
    let head: &mut [f64; 6] = (&mut dq[..6]).try_into().expect("a link has at least 6 states");
    for (&i, r) in SHIFTED.iter().zip(rate) {
        head[i] -= r;
    }
}

impl<S: OdeSystem + ?Sized> OdeSystem for Shifted<'_, S> {
    fn dim(&self) -> usize {
        self.sys.dim()
    }

    #[inline(always)]
    fn rhs(&self, u: f64, z: &[f64], dz: &mut [f64]) {
        let (value, rate) = self.at(u);
        let mut q = [0.0; 8];
        shift(z, value, &mut q);
        self.sys.rhs(u, &q[..z.len()], dz);
        less(rate, dz);
    }

    fn has_analytic_jacobian(&self) -> bool {
        self.sys.has_analytic_jacobian()
    }

    fn jacobian(&self, u: f64, z: &[f64], jac: &mut [f64]) {
        let mut q = [0.0; 8];
        self.unshifted(u, z, &mut q);
        self.sys.jacobian(u, &q[..z.len()], jac);
    }

    fn rhs_and_jacobian(&self, u: f64, z: &[f64], dz: &mut [f64], jac: &mut [f64]) {
        let (value, rate) = self.at(u);
        let mut q = [0.0; 8];
        shift(z, value, &mut q);
        self.sys.rhs_and_jacobian(u, &q[..z.len()], dz, jac);
        less(rate, dz);
    }

    #[inline(always)]
    fn rhs_and_tangent(&self, u: f64, z: &[f64], dz: &mut [f64], product: TangentProduct<'_>) {
        let (value, rate) = self.at(u);
        let mut q = [0.0; 8];
        shift(z, value, &mut q);
        self.sys.rhs_and_tangent(u, &q[..z.len()], dz, product);
        less(rate, dz);
    }

    fn typical_magnitude(&self, i: usize) -> f64 {
        self.sys.typical_magnitude(i)
    }
}

/// Marches `job` for `sys` in the deviation from `prediction` (on a grid of `per_unit`
/// half-step points per unit `u`): shifted at the start, back at the end, and every point
/// `observe` sees is `q`.
pub(super) fn march_shifted<S: OdeSystem + ?Sized>(
    sys: &S,
    prediction: &Prediction,
    per_unit: f64,
    job: March<'_>,
) -> Result<MarchStats, Error> {
    let March { span, q, phi, ws, observe } = job;
    let mut shifted = Shifted { sys, prediction, per_unit, end: 0 };
    shifted.end = shifted.index(span.u1);
    let move_by = |u: f64, q: &mut [f64], sign: f64| {
        for (&i, s) in SHIFTED.iter().zip(shifted.at(u).0) {
            q[i] += sign * s;
        }
    };
    move_by(span.u0, q, -1.0);
    let mut seen = |u: f64, z: &[f64]| {
        let mut q = [0.0; 8];
        shifted.unshifted(u, z, &mut q);
        observe(u, &q[..z.len()]);
    };
    let stats = gmsm_core::rk4(&shifted, March { span, q: &mut *q, phi, ws, observe: &mut seen });
    move_by(span.u1, q, 1.0);
    stats
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Values on a half-step grid of a C¹ piecewise cubic come back with its slopes, and the
    /// spline's pieces meet their values, slopes and second derivatives at the RK4 points.
    #[test]
    fn the_slopes_belong_to_the_values() {
        let h = 0.02;
        let f = |u: f64| (2.0 * u).sin() + u * u * u;
        let df = |u: f64| 2.0 * (2.0 * u).cos() + 3.0 * u * u;
        // Midpoints of the Hermite cubic with the true slopes: the recurrence recovers them.
        let steps = 50;
        let mut p = Vec::new();
        for j in 0..=steps {
            let u = j as f64 * h;
            p.push(f(u));
            if j < steps {
                p.push(0.5 * (f(u) + f(u + h)) + h / 8.0 * (df(u) - df(u + h)));
            }
        }
        let mut m = Vec::new();
        c1_slopes(&p, h, &mut m);
        for j in 0..=steps {
            assert!((m[2 * j] - df(j as f64 * h)).abs() < 1e-6, "{j}: {} {}", m[2 * j], df(j as f64 * h));
        }
        let y: Vec<f64> = (0..=steps).map(|j| f(j as f64 * h)).collect();
        let mut buffers = SplineBuffers::default();
        let s = spline(&y, h, &mut buffers);
        for i in 0..steps {
            // The piece over [i, i+1] from its end data: its midpoint value and slope.
            let (a, b) = (s[2 * i], s[2 * i + 2]);
            let mid = 0.5 * (a[0] + b[0]) + h / 8.0 * (a[1] - b[1]);
            assert!((mid - s[2 * i + 1][0]).abs() < 1e-13);
            assert!((0.5 * (a[2] + b[2]) - s[2 * i + 1][2]).abs() < 1e-12);
            // Slope continuity at the RK4 point is built in; the slope there matches f' inside.
            if i > 2 && i < steps - 2 {
                assert!((a[1] - df(i as f64 * h)).abs() < 1e-3);
            }
        }
    }
}
