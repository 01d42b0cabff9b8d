//! `analysis.march = "shifted"`: each time step's u-ODE marched in the deviation from the shape
//! its history predicts (crates/gmsm-mechanism/src/link/shifted.rs). Against plain runs with a
//! step 16 times finer at the same `dt` (the space error alone): the error falls by two orders
//! at small `dt` and converges at fourth order in `d`; where the shifted march would not be
//! stable (an undamped integrator, `λ d > 0.5`) the run is the plain one, to the bit.

use crate::common::{col, run, scene};
use gmsm_mechanism::model::{Integrator, Model, SpaceMarch};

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
    for dt in [1e-3, 2.5e-4] {
        let reference = hub(dt, 0.000625, SpaceMarch::Plain);
        let plain = apart(&hub(dt, 0.01, SpaceMarch::Plain), &reference);
        let coarse = apart(&hub(dt, 0.02, SpaceMarch::Shifted), &reference);
        let shifted = apart(&hub(dt, 0.01, SpaceMarch::Shifted), &reference);
        eprintln!(
            "dt = {dt:.1e}: space error at d = 0.01 plain {plain:.2e}, shifted {shifted:.2e}; shifted at 0.02 {coarse:.2e}"
        );
        assert!(shifted < plain / 50.0, "{shifted} against plain {plain}");
        // Twice the step, shifted, is still far below the plain march.
        assert!(coarse < plain / 3.0, "{coarse} against plain {plain}");
        // Fourth order in d (16 per halving; the reference's own error is 1/4096 of plain's).
        assert!(coarse / shifted > 10.0, "{coarse} -> {shifted}");
    }
}

#[test]
fn where_the_shifted_march_would_not_be_stable_the_run_is_the_plain_one() {
    let rows = |m: Model| run(m).rows;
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
    assert_eq!(rows(newmark(SpaceMarch::Shifted)), rows(newmark(SpaceMarch::Plain)));
    // λ d > 0.5: the strip's bending exponent at dt = 1e-4 is about 42.
    let stiff = |march| {
        let mut m = hub(1e-4, 0.02, march);
        m.analysis.t_end = 0.01;
        m
    };
    assert!(lambda_d(stiff(SpaceMarch::Plain)) > 0.5);
    assert_eq!(rows(stiff(SpaceMarch::Shifted)), rows(stiff(SpaceMarch::Plain)));
    // And the damped one at a moderate step is not.
    let damped = |march| {
        let mut m = hub(1e-3, 0.01, march);
        m.analysis.t_end = 0.1;
        m
    };
    assert!(lambda_d(damped(SpaceMarch::Plain)) < 0.5);
    assert_ne!(rows(damped(SpaceMarch::Shifted)), rows(damped(SpaceMarch::Plain)));
}
