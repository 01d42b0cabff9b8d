//! `analysis.march = "shifted"`: each time step's u-ODE marched in the deviation from the shape
//! its history predicts (crates/gmsm-mechanism/src/link/shifted.rs). Against plain runs with a
//! step 16 times finer at the same `dt` (the space error alone): the error falls by two orders
//! at small `dt` and converges at fourth order in `d`; where the shifted march would not be
//! stable (an undamped integrator, `λ d` above `SHIFTED_MAX_LAMBDA_STEP`) the run is the plain
//! one, to the bit; and the error estimate's companions march as the run does, so its space
//! estimate stays within a factor 3 of the true space error.

use crate::common::{col, run, scene};
use gmsm_mechanism::accuracy::run_with_error_estimate;
use gmsm_mechanism::model::{Integrator, Model, SHIFTED_MAX_LAMBDA_STEP, SpaceMarch};
use gmsm_mechanism::stepping::Simulation;

/// The hub-driven strip's quarter turn, 0-0.75 s (the move and the first ringing), at `dt` and
/// step `d`, marched as `march`.
fn hub(dt: f64, d: f64, march: SpaceMarch) -> Model {
    let mut m = scene("hub_strip_move", Some(dt), Some(0.75));
    (m.analysis.step, m.analysis.march) = (d, march);
    m
}

/// The largest difference of the tip deflection in the hub frame between two runs.
fn apart(a: &Model, b: &Model) -> f64 {
    let (ya, yb) = (run(a.clone()), run(b.clone()));
    let (ya, yb) = (col(&ya, "tip.y_local"), col(&yb, "tip.y_local"));
    ya.iter().zip(&yb).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
}

#[test]
fn the_shifted_march_takes_the_space_error_out_of_a_small_dt() {
    // (dt, the coarser step): both steps within λ d ≤ SHIFTED_MAX_LAMBDA_STEP.
    for (dt, coarse_d) in [(1e-3, 0.02), (2.5e-4, 0.01)] {
        let reference = hub(dt, 0.000625, SpaceMarch::Plain);
        let plain = apart(&hub(dt, 0.01, SpaceMarch::Plain), &reference);
        let coarse = apart(&hub(dt, coarse_d, SpaceMarch::shifted()), &reference);
        let fine = apart(&hub(dt, coarse_d / 2.0, SpaceMarch::shifted()), &reference);
        eprintln!(
            "dt = {dt:.1e}: space error plain at d = 0.01 {plain:.2e}; shifted at {coarse_d} {coarse:.2e}, at {} {fine:.2e}",
            coarse_d / 2.0
        );
        let shifted = if coarse_d == 0.01 { coarse } else { fine };
        assert!(shifted < plain / 50.0, "{shifted} against plain {plain}");
        // Fourth order in d (16 per halving; the reference's own error is 1/4096 of plain's).
        assert!(coarse / fine > 10.0, "{coarse} -> {fine}");
    }
}

/// The hub move at dt = 2.5e-4 with d = 0.01 (λ d = 0.23, shifted with its companions) and
/// 0.02 (0.46: plain, and so are they): the space estimate against plain runs at d = 0.000625.
#[test]
fn the_space_estimate_of_a_shifted_run_is_within_a_factor_3() {
    let reference = hub(2.5e-4, 0.000625, SpaceMarch::Plain);
    for d in [0.01, 0.02] {
        let m = hub(2.5e-4, d, SpaceMarch::shifted());
        let (res, est) = run_with_error_estimate(&mut Simulation::new(m.clone()).unwrap(), None, |_, _| {});
        let lambda_d = {
            let s = &res.as_ref().unwrap().stats;
            s.stiffness_exponent * s.rk4_step
        };
        let estimate = est.unwrap().column("tip.y_local").unwrap().space.unwrap().0;
        let truth = apart(&m, &reference);
        eprintln!("d = {d}: λ d = {lambda_d:.2}, space estimate {estimate:.2e}, true {truth:.2e}");
        assert_eq!(lambda_d < SHIFTED_MAX_LAMBDA_STEP, d == 0.01);
        let ratio = estimate / truth;
        assert!((1.0 / 3.0..=3.0).contains(&ratio), "off by {ratio}");
    }
}

#[test]
fn where_the_shifted_march_would_not_be_stable_the_run_is_the_plain_one() {
    let rows = |m: Model| {
        let r = run(m);
        // The statistics count the steps marched shifted: all of them or none here.
        assert!(r.stats.shifted_steps == 0 || r.stats.shifted_steps == r.stats.steps, "{:?}", r.stats);
        (r.stats.shifted_steps > 0, r.rows)
    };
    let lambda_d = |m: Model| {
        let r = run(m);
        r.stats.stiffness_exponent * r.stats.rk4_step
    };
    // Undamped Newmark: the shifted march would feed its period-2-4 dt oscillation.
    let newmark = |march| {
        let mut m = hub(1e-3, 0.01, march);
        m.analysis.integrator = Integrator::Newmark { a1: 0.5, a2: 0.5 };
        m.analysis.t_end = 0.1;
        m
    };
    assert_eq!(rows(newmark(SpaceMarch::shifted())), rows(newmark(SpaceMarch::Plain)));
    assert!(!rows(newmark(SpaceMarch::shifted())).0);
    // λ d > SHIFTED_MAX_LAMBDA_STEP: the strip's bending exponent at dt = 1e-4 is about 42.
    let stiff = |march| {
        let mut m = hub(1e-4, 0.02, march);
        m.analysis.t_end = 0.01;
        m
    };
    assert!(lambda_d(stiff(SpaceMarch::Plain)) > SHIFTED_MAX_LAMBDA_STEP);
    assert_eq!(rows(stiff(SpaceMarch::shifted())), rows(stiff(SpaceMarch::Plain)));
    // And the damped one at a moderate step is not.
    let damped = |march| {
        let mut m = hub(1e-3, 0.01, march);
        m.analysis.t_end = 0.1;
        m
    };
    assert!(lambda_d(damped(SpaceMarch::Plain)) < SHIFTED_MAX_LAMBDA_STEP);
    let (shifted, plain) = (rows(damped(SpaceMarch::shifted())), rows(damped(SpaceMarch::Plain)));
    assert!(shifted.0 && !plain.0);
    assert_ne!(shifted.1, plain.1);
}
