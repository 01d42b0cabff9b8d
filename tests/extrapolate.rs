//! Extrapolated runs (`analysis.extrapolate`) against references far finer than the runs: the
//! extrapolated values are many times more accurate than the run's own, their error is below
//! the run's estimate, and the estimate's runs are all it takes.

mod common;

use common::{col, scene};
use gmsm_mechanism::accuracy::run_with_error_estimate;
use gmsm_mechanism::model::{Integrator, Model, Subintervals};
use gmsm_mechanism::results::RunResult;
use gmsm_mechanism::stepping::Simulation;

/// The run and its estimate of `column`, largest over the run: space plus time, or for an
/// extrapolated run the extrapolated values' own.
fn run_estimated(model: &Model, column: &str, extrapolate: bool) -> (RunResult, f64) {
    let mut m = model.clone();
    m.analysis.extrapolate = extrapolate;
    let mut sim = Simulation::new(m).unwrap();
    let (res, est) = run_with_error_estimate(&mut sim, None, |_, _| {});
    let est = est.unwrap();
    assert_eq!(est.extrapolated, extrapolate, "{:?}", est.notes);
    let c = est.column(column).unwrap();
    let estimate =
        if extrapolate { c.extrapolated.unwrap().0 } else { c.space.unwrap().0 + c.time.unwrap().0 };
    (res.unwrap(), estimate)
}

/// Largest |a − reference| of `column` over `a`'s rows, the reference's rows at the same times
/// (its step divides `a`'s).
fn error(a: &RunResult, reference: &RunResult, column: &str) -> f64 {
    let (x, y) = (col(a, column), col(reference, column));
    let t_ref = col(reference, "t");
    let mut j = 0;
    let mut worst = 0.0f64;
    for (t, v) in col(a, "t").iter().zip(&x) {
        while j + 1 < t_ref.len() && t_ref[j] < t - 1e-9 {
            j += 1;
        }
        assert!((t_ref[j] - t).abs() < 1e-9, "the reference has no row at t = {t}");
        worst = worst.max((v - y[j]).abs());
    }
    worst
}

/// `model` at steps `dt`, `d`, N automatic.
fn at(model: &Model, dt: f64, d: f64) -> Model {
    let mut m = model.clone();
    m.analysis.dt = dt;
    m.analysis.step = d;
    m.analysis.subintervals = Subintervals::Auto;
    m
}

/// The extrapolated run at (`dt`, `d`) against the plain one and an extrapolated reference at
/// `dt / 8`, `d / 4`; returns (plain error, its estimate, extrapolated error), and checks the
/// extrapolated values' estimate within a factor 3 of their error.
fn check(model: &Model, column: &str, dt: f64, d: f64) -> (f64, f64, f64) {
    let (reference, _) = run_estimated(&at(model, dt / 8.0, d / 4.0), column, true);
    let (plain, estimate) = run_estimated(&at(model, dt, d), column, false);
    let (extrapolated, x_estimate) = run_estimated(&at(model, dt, d), column, true);
    assert_eq!(extrapolated.rows.len(), plain.rows.len(), "every row of the run is kept");
    let (e_plain, e_x) = (error(&plain, &reference, column), error(&extrapolated, &reference, column));
    eprintln!(
        "{} {column} at dt {dt}, d {d}: plain error {e_plain:.3e} (estimated {estimate:.3e}), extrapolated {e_x:.3e} ({:.0} times smaller, estimated {x_estimate:.3e})",
        model.name,
        e_plain / e_x
    );
    let ratio = x_estimate / e_x;
    assert!((1.0 / 3.0..=3.0).contains(&ratio), "the extrapolated values' estimate is off by {ratio}");
    (e_plain, estimate, e_x)
}

#[test]
fn the_slider_crank_extrapolated_is_a_hundred_times_more_accurate() {
    let (plain, estimate, extrapolated) = check(&scene("slider_crank", None, None), "slider.x", 0.005, 0.05);
    assert!(plain > 1e-4, "{plain}");
    assert!(extrapolated < plain / 100.0 && extrapolated < estimate / 100.0);
}

#[test]
fn the_spin_up_extrapolated_is_thirty_times_more_accurate() {
    // The first 8 s (the deflection peaks at 7 s) under generalized-α 0.9.
    let mut model = scene("spin_up", None, Some(8.0));
    model.analysis.integrator = Integrator::GeneralizedAlpha { rho_inf: 0.9 };
    let (plain, estimate, extrapolated) = check(&model, "tip.y_local", 0.01, 0.01);
    assert!(plain > 1e-5, "{plain}");
    assert!(extrapolated < plain / 30.0 && extrapolated < estimate / 30.0);
}

#[test]
fn a_stopped_companion_leaves_the_values_as_they_are_and_says_so() {
    // The rubber crank under undamped Newmark: the 2 dt companion goes unstable before the end.
    let mut model = scene("slider_crank_rubber", None, None);
    let plain = common::run(model.clone());
    model.analysis.extrapolate = true;
    let mut sim = Simulation::new(model).unwrap();
    let (res, est) = run_with_error_estimate(&mut sim, None, |_, _| {});
    let est = est.unwrap();
    assert!(!est.extrapolated);
    assert!(
        est.notes.iter().any(|n| n.starts_with("values not extrapolated: a companion run stopped")),
        "{:?}",
        est.notes
    );
    assert_eq!(res.unwrap().rows, plain.rows);
}
