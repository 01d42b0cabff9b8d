//! Richardson extrapolation: a run's output columns corrected by the companion runs of its
//! error estimate (`analysis.extrapolate = true`), or of their space error alone
//! (`analysis.extrapolate = "space"`, [`extrapolate_space`]).
//!
//! The estimate ([`super::estimate`]) models a column's value at a time `t` of the three runs
//! as the exact value `X` plus the run's time error `e` and space error `s`:
//!
//! ```text
//! c(d, Δt)   = X +     e +        s
//! c(d, 2Δt)  = X + 2^p e +        s / G
//! c(2d, 2Δt) = X + 2^p e + 2⁴ ·   s / G        (or c(2d, Δt) = X + e + 2⁴ s)
//! ```
//!
//! with `p` the integrator's order and `G` the estimate's space error growth at half the time
//! step ([`super::estimate::SPACE_ERROR_GROWTH_AT_HALF_DT`], passed in as `space_growth`). The
//! `2⁴` is, exactly, `(h' / h)⁴` of the RK4 steps `h'` and `h` the runs took: a subinterval
//! holds a whole number of RK4 steps of at most `d`, so `2d` need not double the step (N = 4 and
//! d = 0.05: h = 0.05, at 2d h = 1/12); likewise when N differs between runs. The estimate
//! reports `|e|` and `|s|`; solved for `X` instead, the same three runs give values whose error
//! is the model's remainder, the next terms of the expansions: on the spin-up and the slider
//! crank 40 to 400 times below the run's own (docs/benchmarks.md). The values need no run
//! beyond the estimate's; their own error needs one more, below.
//!
//! The correction `X − c(d, Δt)` is known where all three runs have a row (every other row of
//! the run); on the rows between, it is interpolated by the cubic through the four nearest
//! (the correction is the error, as smooth in time as the motion the `2Δt` runs resolve).
//!
//! The reported space and time estimates stay those of the run before extrapolation. The
//! extrapolated values' own error comes from one more run, `(d, 4Δt)` (a quarter of the run's
//! work): extrapolated one level coarser (`2Δt` with `4Δt`, the same space part), the values
//! differ from the run's by `2^q − 1` times the latter's error, `q = p + 1` the order of the
//! remainder (`remainders`); the tests find it within a factor 3 of the true error.
//! Deformed-shape snapshots are not extrapolated.

use crate::results::RunResult;
use crate::stepping::COARSE_LAMBDA_PER_RK4_STEP;

/// The companions of a run's estimate, as the extrapolation reads them.
pub(crate) struct CompanionRows<'a> {
    /// `(d, 2Δt)`.
    pub time: &'a RunResult,
    /// `(2d, 2Δt)`, or `(2d, Δt)` when `space_at_double_dt` is false.
    pub space: &'a RunResult,
    pub space_at_double_dt: bool,
    /// `G` of the module docs.
    pub space_growth: f64,
    /// `(d, 4Δt)`, for the estimate of the extrapolated values' own error, when it ran through.
    pub coarse: Option<&'a RunResult>,
}

/// An extrapolated run: its rows, and per column (after `t`) the estimated error of the
/// extrapolated values, largest over the run and at the end, when the `(d, 4Δt)` run gave one.
pub(crate) struct Extrapolated {
    pub result: RunResult,
    pub errors: Option<Vec<(f64, f64)>>,
}

/// `run`'s rows with every column but `t` extrapolated (module docs), for an integrator of
/// order `order` and a run of time step `dt`; `Err` says why it cannot be done.
pub(crate) fn extrapolate(
    run: &RunResult,
    companions: &CompanionRows,
    order: u32,
    dt: f64,
) -> Result<Extrapolated, String> {
    let same_columns = |r: &RunResult| r.columns == run.columns;
    if !same_columns(companions.time) || !same_columns(companions.space) {
        return Err("the companion runs record other columns".into());
    }
    let pair = if companions.space_at_double_dt { companions.time } else { run };
    if rk4_growth(pair, companions.space) < MIN_RK4_GROWTH {
        return Err("the run with step 2d took nearly the RK4 steps of the run it pairs with".into());
    }
    let model = ErrorModel::of(run, companions, order);
    let grid = TimeGrid { dt, tol: 1e-6 * dt };
    let corrections = corrections(run, companions, &model, grid);
    if corrections.len() < 2 {
        return Err("the runs share fewer than two instants".into());
    }
    let errors = companions.coarse.and_then(|coarse| remainders(run, companions, coarse, &model, grid));
    Ok(Extrapolated { result: corrected(run, &corrections), errors })
}

/// `run`'s rows with the space error taken out (`extrapolate = "space"`): the first and second
/// lines of the module docs' model with the `(2d, Δt)` companion `space`,
///
/// ```text
/// X + e = c(d, Δt) − s,   s = (c(2d, Δt) − c(d, Δt)) / ((h'/h)⁴ − 1)
/// ```
///
/// at every row the two runs share (all of them, both being at `Δt`). What is left is the run's
/// time error `e` (and the space remainder, of higher order): estimated from the `(d, 2Δt)`
/// companion `time` with the same `s` taken out of it (the second line, `space_growth` its
/// `G`), per column largest over the instants the three share and at the last; none without
/// that run.
pub(crate) fn extrapolate_space(
    run: &RunResult,
    space: &RunResult,
    time: Option<&RunResult>,
    space_growth: f64,
    order: u32,
    dt: f64,
) -> Result<Extrapolated, String> {
    if space.columns != run.columns {
        return Err("the companion run records other columns".into());
    }
    if rk4_growth(run, space) < MIN_RK4_GROWTH {
        return Err("the run with step 2d took nearly the RK4 steps of the run".into());
    }
    // Past this the 2d run's space error no longer grows as h⁴: on the released four-bar at
    // Δt = 3.125e-4 (λ = 32.8), d = 0.01 (λ h = 0.66 at 2d) the values came out 6.4e-4 off, as
    // the run's own 6.6e-4, against an estimate of 1.9e-4; d = 0.007 (0.46) halved the error.
    let lambda_h = space.stats.stiffness_per_rk4_step();
    if lambda_h > COARSE_LAMBDA_PER_RK4_STEP {
        return Err(format!(
            "the run with step 2d resolves the time step's stiffness too coarsely for its space error to fall as h^4 (lambda h = {lambda_h:.2} > {COARSE_LAMBDA_PER_RK4_STEP}); a smaller analysis.step lets it"
        ));
    }
    let time = time.filter(|t| t.columns == run.columns);
    let model = ErrorModel {
        two_p: f64::from(2u32.pow(order)),
        k2: time.map_or(f64::NAN, |t| space_share(run, t, 1, space_growth)),
        k4: f64::NAN,
        space_divisor: space_divisor(run, run, space, false, space_growth),
        space_at_double_dt: false,
    };
    let grid = TimeGrid { dt, tol: 1e-6 * dt };
    let (mut i, tol) = (0, grid.tol);
    let corrections: Vec<(f64, Vec<f64>)> = space
        .rows
        .iter()
        .filter(|r| grid.on(r[0], 1.0))
        .filter_map(|x3| {
            let x1 = row_at(&run.rows, &mut i, x3[0], tol)?;
            Some((x3[0], (0..x1.len()).map(|k| -model.space(x1[k], f64::NAN, x3[k])).collect()))
        })
        .collect();
    if corrections.len() < 2 {
        return Err("the runs share fewer than two instants".into());
    }
    let errors = time.and_then(|time| time_left(run, space, time, &model, grid));
    Ok(Extrapolated { result: corrected(run, &corrections), errors })
}

/// The space-extrapolated values' error per column (largest over the instants `run`, `space` and
/// `time` share, and at the last; `None` when they share none): the run's time error `e`, plus
/// the space remainder taken as `λ h |s|`, `λ h` the run's. The remainder's leading term is one
/// order of `λ h` above the term taken out; on the released four-bar at Δt = 6.25e-4
/// (`λ h` = 0.23 at d = 0.01) the space error went from 2.8e-5 to 6.3e-6, 0.23 of it.
fn time_left(
    run: &RunResult,
    space: &RunResult,
    time: &RunResult,
    model: &ErrorModel,
    grid: TimeGrid,
) -> Option<Vec<(f64, f64)>> {
    let (mut i, mut k, tol) = (0, 0, grid.tol);
    let lambda_h = run.stats.stiffness_per_rk4_step();
    let mut out: Option<Vec<(f64, f64)>> = None;
    for x2 in time.rows.iter().filter(|r| grid.on(r[0], 2.0)) {
        let t = x2[0];
        let Some(x1) = row_at(&run.rows, &mut i, t, tol) else { continue };
        let Some(x3) = row_at(&space.rows, &mut k, t, tol) else { continue };
        let worst = out.get_or_insert_with(|| vec![(0.0, 0.0); run.columns.len() - 1]);
        for (col, w) in worst.iter_mut().enumerate().map(|(m, w)| (m + 1, w)) {
            let (e, s) = (model.time(x1[col], x2[col], x3[col]), model.space(x1[col], x2[col], x3[col]));
            let left = e.abs() + lambda_h * s.abs();
            *w = (w.0.max(left), left);
        }
    }
    out
}

/// `run` with `corrections` (at their times) added to every column but `t`; on rows between
/// their times, the cubic through the four nearest.
fn corrected(run: &RunResult, corrections: &[(f64, Vec<f64>)]) -> RunResult {
    let times: Vec<f64> = corrections.iter().map(|(t, _)| *t).collect();
    let mut out = run.clone();
    for row in &mut out.rows {
        let weights = cubic_weights(&times, row[0]);
        for (k, v) in row.iter_mut().enumerate().skip(1) {
            *v += weights.iter().map(|&(i, w)| w * corrections[i].1[k]).sum::<f64>();
        }
    }
    out
}

/// The error model's coefficients for these runs (module docs): each run's space error as a
/// multiple of the run's ([`space_share`]), and `2^p`.
struct ErrorModel {
    two_p: f64,
    k2: f64,
    k4: f64,
    /// [`space_divisor`] of the space pair.
    space_divisor: f64,
    space_at_double_dt: bool,
}

impl ErrorModel {
    fn of(run: &RunResult, c: &CompanionRows, order: u32) -> Self {
        let g = c.space_growth;
        let pair = if c.space_at_double_dt { c.time } else { run };
        Self {
            two_p: f64::from(2u32.pow(order)),
            k2: space_share(run, c.time, 1, g),
            k4: c.coarse.map_or(f64::NAN, |r| space_share(run, r, 2, g)),
            space_divisor: space_divisor(run, pair, c.space, c.space_at_double_dt, g),
            space_at_double_dt: c.space_at_double_dt,
        }
    }

    /// The run's space error `s` from the space pair (the space run against the run of its Δt).
    fn space(&self, x1: f64, x2: f64, x3: f64) -> f64 {
        (x3 - if self.space_at_double_dt { x2 } else { x1 }) / self.space_divisor
    }

    /// The run's time error `e` from the time pair, its space error taken out of it.
    fn time(&self, x1: f64, x2: f64, x3: f64) -> f64 {
        let s = self.space(x1, x2, x3);
        (x2 - x1 - s * (self.k2 - 1.0)) / (self.two_p - 1.0)
    }

    /// `X − x1`: `−(e + s)`.
    fn correction(&self, x1: f64, x2: f64, x3: f64) -> f64 {
        -(self.time(x1, x2, x3) + self.space(x1, x2, x3))
    }

    /// `X` from `(d, 2Δt)` and `(d, 4Δt)` instead, with the same `s`: an extrapolation one level
    /// coarser, whose difference from the run's tells the latter's error.
    fn coarse_value(&self, x1: f64, x2: f64, x3: f64, x4: f64) -> f64 {
        let s = self.space(x1, x2, x3);
        let e = (x4 - x2 - s * (self.k4 - self.k2)) / (self.two_p * self.two_p - self.two_p);
        x2 - self.two_p * e - self.k2 * s
    }
}

/// The extrapolated values' estimated error per column: the two extrapolations (`Δt` with
/// `2Δt`, and `2Δt` with `4Δt`) differ by `(2^q − 1)` times the finer one's error when their
/// remainder is of order `q = p + 1` (generalized-α; Newmark 0.5/0.5 is symmetric, `q = p + 2`,
/// so this reads high there). Largest over the instants all four runs share, and at the last.
/// Only the time remainder: the space extrapolation's is taken as smaller.
fn remainders(
    run: &RunResult,
    c: &CompanionRows,
    coarse: &RunResult,
    model: &ErrorModel,
    grid: TimeGrid,
) -> Option<Vec<(f64, f64)>> {
    if coarse.columns != run.columns {
        return None;
    }
    let factor = 2.0 * model.two_p - 1.0;
    let (mut i, mut j, mut k) = (0, 0, 0);
    let mut out: Option<Vec<(f64, f64)>> = None;
    let tol = grid.tol;
    for x4 in coarse.rows.iter().filter(|r| grid.on(r[0], 4.0)) {
        let t = x4[0];
        let Some(x1) = row_at(&run.rows, &mut i, t, tol) else { continue };
        let Some(x2) = row_at(&c.time.rows, &mut j, t, tol) else { continue };
        let Some(x3) = row_at(&c.space.rows, &mut k, t, tol) else { continue };
        let worst = out.get_or_insert_with(|| vec![(0.0, 0.0); run.columns.len() - 1]);
        for (col, w) in worst.iter_mut().enumerate().map(|(m, w)| (m + 1, w)) {
            let fine = x1[col] + model.correction(x1[col], x2[col], x3[col]);
            let diff = (model.coarse_value(x1[col], x2[col], x3[col], x4[col]) - fine).abs() / factor;
            *w = (w.0.max(diff), diff);
        }
    }
    out
}

/// `(h_b / h_a)⁴`: how much larger run `b`'s RK4 error is than run `a`'s at the same `Δt`, with
/// `h` the RK4 step each took (`d` or less: a subinterval of `1/N` holds a whole number of
/// steps, so `2d` doubles the step only when it divides the subinterval; N = 4, d = 0.05:
/// h = 0.05, and 1/12 at 2d).
pub(crate) fn rk4_growth(a: &RunResult, b: &RunResult) -> f64 {
    (b.stats.rk4_step / a.stats.rk4_step).powi(4)
}

/// Run `r`'s space error as a multiple of `run`'s: `(h_r / h_run)⁴ / G^doublings`, with
/// `doublings` of `Δt` between them (the space error at a fixed RK4 step falls `G` times per
/// doubling of `Δt`, module docs).
fn space_share(run: &RunResult, r: &RunResult, doublings: i32, g: f64) -> f64 {
    rk4_growth(run, r) / g.powi(doublings)
}

/// What the space pair's difference `c(space) − c(pair)` is divided by to give `run`'s space
/// error: the two runs' [`space_share`]s apart, `pair` the `(d, 2Δt)` run (`at_double_dt`) or
/// the run itself. With steps that double, `15 / G` and `15`. The one formula of the estimate
/// and the extrapolation.
pub(crate) fn space_divisor(
    run: &RunResult,
    pair: &RunResult,
    space: &RunResult,
    at_double_dt: bool,
    g: f64,
) -> f64 {
    let doublings = if at_double_dt { 1 } else { 0 };
    space_share(run, space, doublings, g) - space_share(run, pair, doublings, g)
}

/// Below this [`rk4_growth`] the space pair differs too little to estimate from (a `2d` that
/// leaves one step per subinterval runs the same grid: growth 1).
pub(crate) const MIN_RK4_GROWTH: f64 = 2.0;

/// At each instant the three runs share: the time and the correction `X − c(d, Δt)` of every
/// column (index 0, the time column, unused).
fn corrections(
    run: &RunResult,
    c: &CompanionRows,
    model: &ErrorModel,
    grid: TimeGrid,
) -> Vec<(f64, Vec<f64>)> {
    let (mut i, mut j, tol) = (0, 0, grid.tol);
    let mut out = Vec::new();
    for x2 in c.time.rows.iter().filter(|r| grid.on(r[0], 2.0)) {
        let t = x2[0];
        let Some(x1) = row_at(&run.rows, &mut i, t, tol) else { continue };
        let Some(x3) = row_at(&c.space.rows, &mut j, t, tol) else { continue };
        out.push((t, (0..x1.len()).map(|k| model.correction(x1[k], x2[k], x3[k])).collect()));
    }
    out
}

/// The run's time grid, to tell the companions' regular rows from a last, shorter step's.
#[derive(Clone, Copy)]
struct TimeGrid {
    dt: f64,
    tol: f64,
}

impl TimeGrid {
    /// Whether `t` is a whole number of steps `multiple · Δt` from the start: a companion whose
    /// steps do not divide the run's end takes a shorter last one, and the error model does not
    /// hold at its end (the run's own last row then gets the interpolated correction).
    fn on(self, t: f64, multiple: f64) -> bool {
        let steps = t / (multiple * self.dt);
        (steps - steps.round()).abs() * multiple * self.dt <= self.tol
    }
}

/// The row of `rows` at time `t` (within `tol`), searching on from `*from` (times ascend).
fn row_at<'a>(rows: &'a [Vec<f64>], from: &mut usize, t: f64, tol: f64) -> Option<&'a [f64]> {
    while *from < rows.len() && rows[*from][0] < t - tol {
        *from += 1;
    }
    rows.get(*from).filter(|r| (r[0] - t).abs() <= tol).map(|r| r.as_slice())
}

/// Lagrange weights `(index, weight)` at `t` of the cubic through the four `times` nearest
/// to it (fewer when there are fewer); the point itself when `t` is one of them.
fn cubic_weights(times: &[f64], t: f64) -> Vec<(usize, f64)> {
    let above = times.partition_point(|&s| s < t);
    if let Some(k) = [above, above.wrapping_sub(1)]
        .into_iter()
        .find(|&k| times.get(k).is_some_and(|&s| (s - t).abs() <= 1e-12 * t.abs().max(1.0)))
    {
        return vec![(k, 1.0)];
    }
    let n = times.len().min(4);
    let first = above.saturating_sub(n / 2).min(times.len() - n);
    let window = first..first + n;
    window
        .clone()
        .map(|i| {
            let w =
                window.clone().filter(|&m| m != i).map(|m| (t - times[m]) / (times[i] - times[m])).product();
            (i, w)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(rows: Vec<Vec<f64>>) -> RunResult {
        result_at(rows, 0.01)
    }

    fn result_at(rows: Vec<Vec<f64>>, rk4_step: f64) -> RunResult {
        let stats = crate::results::RunStats { rk4_step, ..Default::default() };
        RunResult { columns: vec!["t".into(), "a".into()], rows, stats }
    }

    fn exact(t: f64) -> f64 {
        (3.0 * t).sin()
    }

    /// A run's time and space errors as functions of time.
    type Errors = (fn(f64) -> f64, fn(f64) -> f64);

    /// A run's rows every `step` over [0, 1]: the exact value plus `time_f` times the time
    /// error `e` and `space_f` times the space error `s`.
    fn model_rows((e, s): Errors, step: f64, time_f: f64, space_f: f64) -> Vec<Vec<f64>> {
        let n = (1.0 / step).round() as usize;
        (0..=n)
            .map(|k| {
                let t = k as f64 * step;
                vec![t, exact(t) + time_f * e(t) + space_f * s(t)]
            })
            .collect()
    }

    /// Runs whose errors follow the model exactly extrapolate to the exact values, on the
    /// shared rows and (a cubic in time) on the rows between.
    #[test]
    fn errors_that_follow_the_model_are_removed() {
        let (e, s): Errors = (|t| 1e-3 * t * t * t, |t| 2e-4 * (1.0 - t));
        let dt = 0.1;
        let rows = |step: f64, time_f: f64, space_f: f64| model_rows((e, s), step, time_f, space_f);
        let run = result(rows(dt, 1.0, 1.0));
        let time = result(rows(2.0 * dt, 4.0, 0.25));
        // 2d doubling the RK4 step, and (five steps of a subinterval becoming three) not.
        for h in [0.02, 0.01 * 5.0 / 3.0] {
            let growth = (h / 0.01f64).powi(4);
            let space = result_at(rows(2.0 * dt, 4.0, growth / 4.0), h);
            let c = CompanionRows {
                time: &time,
                space: &space,
                space_at_double_dt: true,
                space_growth: 4.0,
                coarse: None,
            };
            let x = extrapolate(&run, &c, 2, dt).unwrap().result;
            for r in &x.rows {
                assert!((r[1] - exact(r[0])).abs() < 1e-12, "t = {}: {:e}", r[0], r[1] - exact(r[0]));
            }
            // The (2d, Δt) companion instead.
            let space = result_at(rows(dt, 1.0, growth), h);
            let c = CompanionRows {
                time: &time,
                space: &space,
                space_at_double_dt: false,
                space_growth: 4.0,
                coarse: None,
            };
            let x = extrapolate(&run, &c, 2, dt).unwrap().result;
            assert!(x.rows.iter().all(|r| (r[1] - exact(r[0])).abs() < 1e-12));
        }
    }

    /// Space-only: a space error that follows the model is removed on every row, and what is
    /// left is the time error, estimated (with the `λ h |s|` remainder) from the `2Δt` run.
    #[test]
    fn a_space_error_that_follows_the_model_is_removed_and_the_time_error_told() {
        let (e, s): Errors = (|t| 1e-3 * t * t, |t| 2e-4 * (1.0 + t));
        let rows = |step: f64, time_f: f64, space_f: f64| model_rows((e, s), step, time_f, space_f);
        let (dt, lambda) = (0.1, 10.0);
        let with_lambda = |mut r: RunResult| {
            r.stats.stiffness_exponent = lambda;
            r
        };
        let run = with_lambda(result(rows(dt, 1.0, 1.0)));
        let space = with_lambda(result_at(rows(dt, 1.0, 16.0), 0.02));
        let time = with_lambda(result(rows(2.0 * dt, 4.0, 0.25)));
        let x = extrapolate_space(&run, &space, Some(&time), 4.0, 2, dt).unwrap();
        for r in &x.result.rows {
            assert!((r[1] - exact(r[0]) - e(r[0])).abs() < 1e-12, "t = {}", r[0]);
        }
        let (largest, end) = x.errors.unwrap()[0];
        let told = e(1.0) + lambda * 0.01 * s(1.0);
        assert!((largest - told).abs() < 1e-12 && (end - told).abs() < 1e-12, "{largest} {end} {told}");
        // Without the 2Δt run, no estimate; at 2d past the RK4 resolution, no extrapolation.
        assert!(extrapolate_space(&run, &space, None, 4.0, 2, dt).unwrap().errors.is_none());
        let coarse = RunResult {
            stats: crate::results::RunStats { stiffness_exponent: 30.0, ..space.stats.clone() },
            ..space.clone()
        };
        assert!(
            extrapolate_space(&run, &coarse, Some(&time), 4.0, 2, dt)
                .err()
                .unwrap()
                .contains("lambda h = 0.60")
        );
    }

    #[test]
    fn runs_without_shared_instants_are_refused() {
        let run = result(vec![vec![0.0, 1.0], vec![0.1, 1.0]]);
        let other = result(vec![vec![0.05, 1.0], vec![0.25, 1.0]]);
        let c = CompanionRows {
            time: &other,
            space: &other,
            space_at_double_dt: true,
            space_growth: 4.0,
            coarse: None,
        };
        assert!(extrapolate(&run, &c, 2, 0.1).is_err());
    }
}
