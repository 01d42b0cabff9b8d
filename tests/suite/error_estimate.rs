//! The a-posteriori error estimates against the true errors measured with fine reference runs.

use crate::common;

use common::{col, run, scene};
use gmsm_mechanism::accuracy::run_with_error_estimate;
use gmsm_mechanism::results::RunResult;
use gmsm_mechanism::stepping::Simulation;

/// Largest |a − b| over the rows `a` shares with `b` (b sampled every `stride` rows).
fn max_diff(a: &RunResult, b: &RunResult, column: &str, stride: usize) -> (f64, f64) {
    let (x, y) = (col(a, column), col(b, column));
    let d: Vec<f64> =
        x.iter().enumerate().filter_map(|(i, v)| y.get(i * stride).map(|w| (v - w).abs())).collect();
    (d.iter().fold(0.0f64, |m, v| m.max(*v)), *d.last().unwrap())
}

/// `divisor`: the reference time step is `dt / divisor` (its own error `1/divisor²` of the run's).
fn check(name: &str, column: &str, t_end: f64, divisor: usize) {
    let model = scene(name, None, Some(t_end));
    let mut sim = Simulation::new(model.clone()).unwrap();
    let (res, est) = run_with_error_estimate(&mut sim, None, |_, _| {});
    let res = res.unwrap();
    let est = est.unwrap();
    let c = est.column(column).unwrap();
    let (space, time) = (c.space.unwrap(), c.time.unwrap());
    // True time error: against dt / divisor.
    let mut fine_t = model.clone();
    fine_t.analysis.dt /= divisor as f64;
    let true_time = max_diff(&res, &run(fine_t), column, divisor);
    // True space error: against d/4.
    let mut fine_d = model.clone();
    fine_d.analysis.step /= 4.0;
    let true_space = max_diff(&res, &run(fine_d), column, 1);
    eprintln!(
        "{name} {column}: time error estimate {:.3e} (max) / {:.3e} (end), true {:.3e} / {:.3e}; \
         space estimate {:.3e} / {:.3e}, true {:.3e} / {:.3e}",
        time.0, time.1, true_time.0, true_time.1, space.0, space.1, true_space.0, true_space.1
    );
    let ratio = time.0 / true_time.0;
    assert!((1.0 / 3.0..=3.0).contains(&ratio), "time estimate off by {ratio}");
    let ratio = space.0 / true_space.0;
    assert!((1.0 / 3.0..=3.0).contains(&ratio), "space estimate off by {ratio}");
}

#[test]
fn slider_crank_estimates_are_within_a_factor_3() {
    check("slider_crank", "slider.x", 3.0, 4);
}

#[test]
fn spin_up_estimates_are_within_a_factor_3() {
    // The first 8 s (the deflection peak is at 7 s): at dt/4 = 0.00125 undamped Newmark on the
    // spinning beam grows an oscillation and fails near t = 10 s, and at dt/3 one starts to
    // corrupt the reference after the ramp, so later times are no reference.
    check("spin_up", "tip.y_local", 8.0, 4);
}

#[test]
fn a_failed_companion_still_estimates_the_span_it_covered() {
    // The rubber crank under undamped Newmark: the companion with 2 dt goes unstable at 2.63 s,
    // before the run's end (3 s); its rows up to there still give the time estimate.
    let mut sim = Simulation::new(scene("slider_crank_rubber", None, None)).unwrap();
    let (res, est) = run_with_error_estimate(&mut sim, None, |_, _| {});
    assert!(res.is_ok());
    let est = est.unwrap();
    let (space_until, time_until) = est.covered_until;
    eprintln!("rubber: time estimate until {time_until:?}; notes {:?}", est.notes);
    assert_eq!(space_until, None, "the 2d companion runs through");
    let until = time_until.expect("the 2 dt companion failed part-way");
    assert!((2.0..3.0).contains(&until), "{until}");
    assert!(
        est.notes.iter().any(|n| n.contains("only up to") && n.contains("instability")),
        "{:?}",
        est.notes
    );
    let (max, _) = est.column("slider.x").unwrap().time.unwrap();
    assert!(max.is_finite() && max > 0.0 && max < 1e-2, "{max}");
}

/// A run whose space error exceeds its time error says so, with the step that would bring it
/// to half: the hub move marched plain at dt = 5e-4, 0-1.5 s, with the step 0.005 given (the
/// tip 3.7e-6 m in space against 7.4e-7 in time); the suggested step, or none given (it then
/// follows dt), leaves no such note, and nor does the shifted march (the default) at 0.005.
#[test]
fn a_space_error_larger_than_the_time_error_gets_a_note() {
    use gmsm_mechanism::model::SpaceMarch;
    let notes_marched = |step: Option<f64>, march: SpaceMarch| {
        let mut m = scene("robot_arm_payload_move", None, Some(1.5));
        m.analysis.march = march;
        let o = gmsm_mechanism::model::Overrides { dt: Some(5e-4), step, ..Default::default() };
        gmsm_mechanism::scene::apply_overrides(&mut m, &o, "test").unwrap();
        let (res, est) = run_with_error_estimate(&mut Simulation::new(m).unwrap(), None, |_, _| {});
        res.unwrap();
        est.unwrap().notes.into_iter().filter(|n| n.contains("space error exceeds")).collect::<Vec<_>>()
    };
    let notes = |step: Option<f64>| notes_marched(step, SpaceMarch::Plain);
    let given = notes(Some(0.005));
    eprintln!("{given:?}");
    assert_eq!(given.len(), 1, "{given:?}");
    let suggested: f64 =
        given[0].split("analysis.step = ").nth(1).unwrap().split(' ').next().unwrap().parse().unwrap();
    assert!(suggested < 0.004, "{suggested}");
    assert!(notes(Some(suggested)).is_empty() && notes(None).is_empty());
    assert!(notes_marched(Some(0.005), SpaceMarch::shifted()).is_empty());
}

#[test]
fn a_pendulum_striking_a_wall_estimates_its_error_across_the_impacts_within_a_factor_3() {
    // Each impact located in the run and in each companion: the error of the instant, times the
    // jump of the tip's speed, is the error there.
    check("pendulum_wall", "tip.x", 1.5, 4);
}
