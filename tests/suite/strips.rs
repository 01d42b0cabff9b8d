//! The two strips of scripts/compare_exudyn.py's cases (issue 32), against what physics fixes of
//! them: the released pendulum's tip falls freely until the bending reaches it, and the strip on
//! the hub rings at its clamped-free frequency once the move is over.

use crate::common::{col, run, scene};

#[test]
fn the_released_strip_pendulum_falls_freely_at_first() {
    // Bending spreads along the strip on the scale L^2 sqrt(rho A / EI) = 0.34 s: over the first
    // 3 ms the tip has not felt the pivot (by 4 ms it is 1.9e-5 of its fall above free fall).
    let r = run(scene("strip_pendulum", Some(2.5e-4), Some(0.003)));
    let (t, y) = (col(&r, "t"), col(&r, "tip.y"));
    for (t, y) in t.iter().zip(&y).skip(1) {
        let fall = -0.5 * 9.81 * t * t;
        assert!((y - fall).abs() < 1e-5 * fall.abs(), "t = {t}: tip y {y} against free fall {fall}");
    }
}

#[test]
fn the_strip_on_the_hub_rings_at_its_first_frequency_once_held() {
    // Clamped-free: f1 = 1.8751^2 / (2 pi) sqrt(EI / (rho A L^4)), 0.5 m, 20 x 2 mm aluminium.
    let (e, rho, b, h, l): (f64, f64, f64, f64, f64) = (70e9, 2700.0, 0.02, 0.002, 0.5);
    let ei = e * b * h * h * h / 12.0;
    let f1 = 1.875_104_068_711_961_f64.powi(2) / (2.0 * std::f64::consts::PI)
        * (ei / (rho * b * h * l.powi(4))).sqrt();
    let r = run(scene("hub_strip_move", Some(0.001), Some(1.5)));
    let (t, y) = (col(&r, "t"), col(&r, "tip.y_local"));
    // Upward zero crossings after the move (0.5 s), located linearly between the rows.
    let crossings: Vec<f64> = (1..t.len())
        .filter(|&k| t[k - 1] > 0.55 && y[k - 1] < 0.0 && y[k] >= 0.0)
        .map(|k| t[k - 1] + (t[k] - t[k - 1]) * -y[k - 1] / (y[k] - y[k - 1]))
        .collect();
    assert!(crossings.len() >= 5, "{crossings:?}");
    let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    let f = 1.0 / period;
    // The residual vibration is the first mode's, to the time integrator's period error at
    // dt = 1e-3 (omega dt = 0.04) and the higher modes' share.
    assert!((f / f1 - 1.0).abs() < 2e-3, "rings at {f} Hz against {f1}");
    // The drive does no work once the hub is held: the energy stays.
    let total = col(&r, "energy.total");
    let held: Vec<f64> = t.iter().zip(&total).filter(|(t, _)| **t >= 0.5).map(|(_, e)| *e).collect();
    let spread =
        held.iter().cloned().fold(f64::MIN, f64::max) - held.iter().cloned().fold(f64::MAX, f64::min);
    let strain_max = col(&r, "energy.strain").iter().cloned().fold(0.0, f64::max);
    assert!(
        spread < 1e-3 * strain_max,
        "energy moves by {spread} J while held ({strain_max} J of strain at most)"
    );
}
