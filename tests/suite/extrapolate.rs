//! Extrapolated runs (`analysis.extrapolate`) against references far finer than the runs: the
//! extrapolated values are many times more accurate than the run's own, their error is below
//! the run's estimate, and the estimate's runs are all it takes.

use crate::common;

use common::{col, scene};
use gmsm_mechanism::accuracy::run_with_error_estimate;
use gmsm_mechanism::model::{Extrapolation, Integrator, Model, Subintervals};
use gmsm_mechanism::results::RunResult;
use gmsm_mechanism::stepping::Simulation;

/// The run and its estimate of `column`, largest over the run: space plus time, or for an
/// extrapolated run the extrapolated values' own.
fn run_estimated(model: &Model, column: &str, extrapolate: Extrapolation) -> (RunResult, f64) {
    let mut m = model.clone();
    m.analysis.extrapolate = extrapolate;
    let mut sim = Simulation::new(m).unwrap();
    let (res, est) = run_with_error_estimate(&mut sim, None, |_, _| {});
    let est = est.unwrap();
    assert_eq!(est.extrapolated, extrapolate.is_on(), "{:?}", est.notes);
    let c = est.column(column).unwrap();
    let estimate =
        if extrapolate.is_on() { c.extrapolated.unwrap().0 } else { c.space.unwrap().0 + c.time.unwrap().0 };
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
    let (reference, _) = run_estimated(&at(model, dt / 8.0, d / 4.0), column, Extrapolation::TimeAndSpace);
    let (plain, estimate) = run_estimated(&at(model, dt, d), column, Extrapolation::Off);
    let (extrapolated, x_estimate) = run_estimated(&at(model, dt, d), column, Extrapolation::TimeAndSpace);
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
    model.analysis.extrapolate = Extrapolation::TimeAndSpace;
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

/// `model` at steps `dt`, `d` and `n` subintervals.
fn at_n(model: &Model, dt: f64, d: f64, n: usize) -> Model {
    let mut m = at(model, dt, d);
    m.analysis.subintervals = Subintervals::Count(n);
    m
}

#[test]
fn the_four_bar_extrapolated_in_space_keeps_its_time_error_and_a_remainder_of_higher_order() {
    // The released four-bar, whose time error is past the range where extrapolating it holds
    // (docs/benchmarks.md): `extrapolate = "space"` takes out the space error alone. Marched
    // plain, whose space error is a series in d⁴: shifted (the default), the run's space error
    // also fell as d^4.2 (5.8e-6, 3.2e-7 m), but what the extrapolation left did not (9.1e-9,
    // 5.6e-8 m), although its estimate held.
    let mut model = scene("four_bar", None, Some(0.5));
    model.analysis.march = gmsm_mechanism::model::SpaceMarch::Plain;
    let dt = 0.000625;
    // At the same dt and a far finer d the runs differ by their space errors alone (the time
    // error is the same run for run).
    let same_dt = common::run(at_n(&model, dt, 0.00125, 20));
    // Against a reference at dt / 8, extrapolated in space too.
    let (reference, _) = run_estimated(&at_n(&model, dt / 8.0, 0.0025, 20), "B.dx", Extrapolation::Space);
    let mut space_left = Vec::new();
    for d in [0.01, 0.005] {
        let (plain, _) = run_estimated(&at_n(&model, dt, d, 20), "B.dx", Extrapolation::Off);
        let (x, x_estimate) = run_estimated(&at_n(&model, dt, d, 20), "B.dx", Extrapolation::Space);
        assert_eq!(x.rows.len(), plain.rows.len(), "every row of the run is kept");
        let (space_plain, space_x) = (error(&plain, &same_dt, "B.dx"), error(&x, &same_dt, "B.dx"));
        let (e_plain, e_x) = (error(&plain, &reference, "B.dx"), error(&x, &reference, "B.dx"));
        eprintln!(
            "four-bar B.dx at dt {dt}, d {d}: space error {space_plain:.3e} -> {space_x:.3e}; error {e_plain:.3e} -> {e_x:.3e}, estimated {x_estimate:.3e}"
        );
        let ratio = x_estimate / e_x;
        assert!((1.0 / 3.0..=3.0).contains(&ratio), "the extrapolated values' estimate is off by {ratio}");
        space_left.push((space_plain, space_x));
    }
    let [(plain_coarse, x_coarse), (plain_fine, x_fine)] = space_left[..] else { unreachable!() };
    // The space error falls as d^4, what the extrapolation leaves at least one order faster.
    let (order_plain, order_x) = ((plain_coarse / plain_fine).log2(), (x_coarse / x_fine).log2());
    eprintln!("orders in d: the run's {order_plain:.2}, the extrapolated values' {order_x:.2}");
    assert!((3.5..4.5).contains(&order_plain), "{order_plain}");
    assert!(order_x > order_plain + 0.8, "{order_x}");
}
