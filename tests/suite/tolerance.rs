//! Runs that pick their own steps (`analysis.tolerance`): the error they reach, measured against
//! fine reference runs, is within the tolerance and not needlessly below it (within 10×).

use crate::common;

use common::{col, run, scene};
use gmsm_mechanism::accuracy::{run_to_tolerance, run_with_error_estimate};
use gmsm_mechanism::model::{Extrapolation, Integrator, Model, SpaceMarch, Tolerance};
use gmsm_mechanism::results::RunResult;
use gmsm_mechanism::scene::from_toml;
use gmsm_mechanism::stepping::Simulation;

/// Largest |a − reference| of `column` over a's rows, the reference interpolated linearly in
/// time (its step is a fraction of a's, and need not divide it).
fn true_error(a: &RunResult, reference: &RunResult, column: &str) -> f64 {
    let (ta, va) = (col(a, "t"), col(a, column));
    let (tr, vr) = (col(reference, "t"), col(reference, column));
    let at = |t: f64| {
        let k = tr.partition_point(|&s| s < t).clamp(1, tr.len() - 1);
        let f = (t - tr[k - 1]) / (tr[k] - tr[k - 1]);
        vr[k - 1] + f * (vr[k] - vr[k - 1])
    };
    ta.iter().zip(&va).map(|(t, v)| (v - at(*t)).abs()).fold(0.0, f64::max)
}

fn check(model: Model, column: &str, tolerance: f64, reference: Model) {
    check_against(model, column, tolerance, &run(reference));
}

/// As [`check`], against a reference run already made.
fn check_against(model: Model, column: &str, tolerance: f64, reference: &RunResult) {
    let tol = Tolerance { value: tolerance, columns: vec![column.into()] };
    let mut sim = Simulation::new(model.clone()).unwrap();
    let targeted = run_to_tolerance(&mut sim, &tol, None, |_, _| {});
    let (res, report) = (targeted.outcome.unwrap(), targeted.report);
    let chosen = report.chosen_attempt().unwrap();
    let error = true_error(&res, reference, column);
    eprintln!(
        "{} {column}: tolerance {tolerance:.0e}: {} attempts, chose dt {:.3e} d {:.3e} N {}: estimated {:.2e}, true {:.2e}",
        model.name,
        report.attempts.len(),
        chosen.dt,
        chosen.step,
        chosen.subintervals,
        chosen.error(),
        error
    );
    assert!(report.met, "{}", report.line());
    assert!(error <= tolerance, "true error {error:.2e} above the tolerance {tolerance:.0e}");
    assert!(
        error >= tolerance / 10.0,
        "true error {error:.2e} needlessly below the tolerance {tolerance:.0e}"
    );
}

/// The model with steps `dt` and `d`.
fn fine(mut m: Model, dt: f64, d: f64) -> Model {
    m.analysis.dt = dt;
    m.analysis.step = d;
    m
}

#[test]
fn slider_crank_meets_its_tolerance_without_overdoing_it() {
    let m = scene("slider_crank", None, None);
    check(m.clone(), "slider.x", 1e-4, fine(m, 0.000625, 0.01));
}

#[test]
fn spin_up_meets_its_tolerance_without_overdoing_it() {
    // The first 8 s, as the estimate's own test: the reference's undamped Newmark holds there.
    let m = scene("spin_up", None, Some(8.0));
    check(m.clone(), "tip.y_local", 1e-4, fine(m, 0.00125, 0.0025));
}

/// Marched shifted (`analysis.march = "shifted"`), the search keeps its steps where the shifted
/// march takes them: the hub move (0-0.75 s) against a plain reference at dt = 6.25e-5.
#[test]
fn a_shifted_run_meets_its_tolerance_without_overdoing_it() {
    let mut m = scene("hub_strip_move", None, Some(0.75));
    m.analysis.march = SpaceMarch::shifted();
    let mut reference = fine(m.clone(), 6.25e-5, 0.00125);
    reference.analysis.march = SpaceMarch::Plain;
    check(m, "tip.y_local", 1e-5, reference);
}

/// An extrapolated reference run (its error far below the runs'; `analysis.extrapolate`).
fn extrapolated(mut m: Model) -> RunResult {
    m.analysis.extrapolate = Extrapolation::TimeAndSpace;
    let mut sim = Simulation::new(m).unwrap();
    let (res, est) = run_with_error_estimate(&mut sim, None, |_, _| {});
    assert!(est.unwrap().extrapolated);
    res.unwrap()
}

/// With `analysis.extrapolate` the search steers by the extrapolated values' own estimate: a
/// tolerance a hundred times finer than the plain runs' above, in a few coarse runs.
#[test]
fn extrapolated_runs_meet_a_fine_tolerance_without_overdoing_it() {
    // The spin-up (its first 8 s, generalized-α 0.9). The slider crank's torque pulse ends with
    // a kink at 1.2 s; inside a step (all but the steps it falls on) it puts an error there that
    // is not the smooth expansion the extrapolation removes (over 0-3 s: 2.2e-8 at dt = 0.0025,
    // 9.7e-7 at 0.002465), so a search on it lands near the tolerance or past it by chance.
    let mut m = scene("spin_up", None, Some(8.0));
    m.analysis.integrator = Integrator::GeneralizedAlpha { rho_inf: 0.9 };
    m.analysis.extrapolate = Extrapolation::TimeAndSpace;
    let reference = extrapolated(fine(m.clone(), 0.000625, 0.00125));
    check_against(m.clone(), "tip.y_local", 1e-5, &reference);
    check_against(m, "tip.y_local", 1e-6, &reference);
}

/// Extrapolated in space only (`extrapolate = "space"`), the search steers by the error left,
/// the run's time error: on the released four-bar (0-0.5 s), whose time error extrapolation
/// cannot take out, against a reference at dt = 7.8125e-5 extrapolated in space too.
#[test]
fn runs_extrapolated_in_space_meet_their_tolerance_without_overdoing_it() {
    let mut m = scene("four_bar", None, Some(0.5));
    m.analysis.extrapolate = Extrapolation::Space;
    let mut reference = fine(m.clone(), 7.8125e-5, 0.0025);
    reference.analysis.extrapolate = Extrapolation::Space;
    let mut sim = Simulation::new(reference).unwrap();
    let (reference, est) = run_with_error_estimate(&mut sim, None, |_, _| {});
    assert!(est.unwrap().extrapolated);
    check_against(m, "B.dx", 1e-4, &reference.unwrap());
}

#[test]
fn tolerance_settings_are_checked_where_they_are_written() {
    let base =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/slider_crank.toml")).unwrap();
    let with =
        |extra: &str| from_toml(&base.replace("step = 0.005", &format!("step = 0.005\n{extra}")), "t.toml");
    let err = |extra: &str| with(extra).unwrap_err().to_string();
    assert!(with("tolerance = 1e-4").unwrap().analysis.tolerance.is_some());
    let e = err("tolerance = -1.0");
    assert!(e.contains("analysis") && e.contains("tolerance") && e.contains("positive"), "{e}");
    let e = err("tolerance = 1e-4\ntolerance_on = [\"slider.z\"]");
    assert!(e.contains("tolerance_on") && e.contains("slider.z") && e.contains("slider.x"), "{e}");
    let e = err("tolerance_on = [\"slider.x\"]");
    assert!(e.contains("tolerance_on") && e.contains("needs"), "{e}");
}
