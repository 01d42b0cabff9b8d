//! Richardson extrapolation: a run's output columns corrected by the companion runs of its
//! error estimate (`analysis.extrapolate = true`).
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
//! step ([`super::estimate::SPACE_ERROR_GROWTH_AT_HALF_DT`], passed in as `space_growth`).
//! The estimate reports `|e|` and `|s|`; solved for `X` instead, the same three runs give
//! values whose error is the model's remainder, the next terms of the expansions: on the
//! spin-up and the slider crank 40 to 400 times below the run's own (docs/benchmarks.md). No run is added: an extrapolated
//! run costs what a run with its estimate costs.
//!
//! The correction `X − c(d, Δt)` is known where all three runs have a row (every other row of
//! the run); on the rows between, it is interpolated by the cubic through the four nearest
//! (the correction is the error, as smooth in time as the motion the `2Δt` runs resolve).
//!
//! The reported estimate stays that of the run before extrapolation: the extrapolated values
//! move from the run's by about that much, so it bounds their error where the estimate itself
//! holds, and is far above it where the runs are in their asymptotic range.
//! Deformed-shape snapshots are not extrapolated.

use crate::results::RunResult;

/// The companions of a run's estimate, as the extrapolation reads them.
pub(crate) struct CompanionRows<'a> {
    /// `(d, 2Δt)`.
    pub time: &'a RunResult,
    /// `(2d, 2Δt)`, or `(2d, Δt)` when `space_at_double_dt` is false.
    pub space: &'a RunResult,
    pub space_at_double_dt: bool,
    /// `G` of the module docs.
    pub space_growth: f64,
}

/// `run`'s rows with every column but `t` extrapolated (module docs), for an integrator of
/// order `order` and a run of time step `dt`; `Err` says why it cannot be done.
pub(crate) fn extrapolate(
    run: &RunResult,
    companions: &CompanionRows,
    order: u32,
    dt: f64,
) -> Result<RunResult, String> {
    let same_columns = |r: &RunResult| r.columns == run.columns;
    if !same_columns(companions.time) || !same_columns(companions.space) {
        return Err("the companion runs record other columns".into());
    }
    let corrections = corrections(run, companions, order, 1e-6 * dt);
    if corrections.len() < 2 {
        return Err("the runs share fewer than two instants".into());
    }
    let times: Vec<f64> = corrections.iter().map(|(t, _)| *t).collect();
    let mut out = run.clone();
    for row in &mut out.rows {
        let weights = cubic_weights(&times, row[0]);
        for (k, v) in row.iter_mut().enumerate().skip(1) {
            *v += weights.iter().map(|&(i, w)| w * corrections[i].1[k]).sum::<f64>();
        }
    }
    Ok(out)
}

/// At each instant the three runs share: the time and the correction `X − c(d, Δt)` of every
/// column (index 0, the time column, unused).
fn corrections(run: &RunResult, c: &CompanionRows, order: u32, tol: f64) -> Vec<(f64, Vec<f64>)> {
    let p_factor = f64::from(2u32.pow(order));
    // The (d, 2Δt) run's space error is s / G whichever run the space pair is.
    let g = c.space_growth;
    let (mut i, mut j) = (0, 0);
    let mut out = Vec::new();
    for x2 in &c.time.rows {
        let t = x2[0];
        let Some(x1) = row_at(&run.rows, &mut i, t, tol) else { continue };
        let Some(x3) = row_at(&c.space.rows, &mut j, t, tol) else { continue };
        let delta = (0..x1.len())
            .map(|k| {
                // s from the space pair, then e from the time pair (module docs).
                let s = if c.space_at_double_dt { g * (x3[k] - x2[k]) } else { x3[k] - x1[k] } / 15.0;
                let e = (x2[k] - x1[k] - s * (1.0 / g - 1.0)) / (p_factor - 1.0);
                -(e + s)
            })
            .collect();
        out.push((t, delta));
    }
    out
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
        RunResult { columns: vec!["t".into(), "a".into()], rows, stats: Default::default() }
    }

    /// Runs whose errors follow the model exactly extrapolate to the exact values, on the
    /// shared rows and (a cubic in time) on the rows between.
    #[test]
    fn errors_that_follow_the_model_are_removed() {
        let exact = |t: f64| (3.0 * t).sin();
        let (e, s) = (|t: f64| 1e-3 * t * t * t, |t: f64| 2e-4 * (1.0 - t));
        let dt = 0.1;
        let rows = |step: f64, time_f: f64, space_f: f64| {
            let n = (1.0 / step).round() as usize;
            (0..=n)
                .map(|k| {
                    let t = k as f64 * step;
                    vec![t, exact(t) + time_f * e(t) + space_f * s(t)]
                })
                .collect::<Vec<_>>()
        };
        let run = result(rows(dt, 1.0, 1.0));
        let time = result(rows(2.0 * dt, 4.0, 0.25));
        let space = result(rows(2.0 * dt, 4.0, 4.0));
        let c = CompanionRows { time: &time, space: &space, space_at_double_dt: true, space_growth: 4.0 };
        let x = extrapolate(&run, &c, 2, dt).unwrap();
        for r in &x.rows {
            assert!((r[1] - exact(r[0])).abs() < 1e-12, "t = {}: {:e}", r[0], r[1] - exact(r[0]));
        }
        // The (2d, Δt) companion instead.
        let space = result(rows(dt, 1.0, 16.0));
        let c = CompanionRows { time: &time, space: &space, space_at_double_dt: false, space_growth: 4.0 };
        let x = extrapolate(&run, &c, 2, dt).unwrap();
        assert!(x.rows.iter().all(|r| (r[1] - exact(r[0])).abs() < 1e-12));
    }

    #[test]
    fn runs_without_shared_instants_are_refused() {
        let run = result(vec![vec![0.0, 1.0], vec![0.1, 1.0]]);
        let other = result(vec![vec![0.05, 1.0], vec![0.25, 1.0]]);
        let c = CompanionRows { time: &other, space: &other, space_at_double_dt: true, space_growth: 4.0 };
        assert!(extrapolate(&run, &c, 2, 0.1).is_err());
    }
}
