//! The shipped flexible robot arm with a payload: its residual vibration after a hub torque
//! profile (the arm on a free hub with inertia) and after a rest-to-rest prescribed move (the
//! arm clamped at the held hub) against the Euler–Bernoulli frequency equations of each, and
//! the energy audit with the hub's and the payload's inertia.

use crate::common;

use std::f64::consts::PI;

/// The arm: aluminium 1 m x 50 x 3 mm, payload 0.2 kg and 2e-4 kg m^2 at the tip.
const EI: f64 = 70e9 * 0.05 * 0.003 * 0.003 * 0.003 / 12.0;
const RHO_A: f64 = 2700.0 * 0.05 * 0.003;
const L: f64 = 1.0;
const PAYLOAD: (f64, f64) = (0.2, 2e-4);

/// The determinant of a 4 x 4 matrix (Gaussian elimination with partial pivoting).
fn det4(mut a: [[f64; 4]; 4]) -> f64 {
    let mut det = 1.0;
    for c in 0..4 {
        let p = (c..4).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs())).unwrap();
        if a[p][c] == 0.0 {
            return 0.0;
        }
        if p != c {
            a.swap(p, c);
            det = -det;
        }
        det *= a[c][c];
        for r in c + 1..4 {
            let f = a[r][c] / a[c][c];
            for k in c..4 {
                a[r][k] -= f * a[c][k];
            }
        }
    }
    det
}

/// The first non-zero angular frequency of the arm with a tip body, its root either clamped
/// (`hub = None`) or pinned to a free hub of inertia `hub`: with `w = A cos βx + B sin βx +
/// C cosh βx + D sinh βx`, `β⁴ = ρA ω²/EI`, the conditions `w(0) = 0`, then `w'(0) = 0` or
/// `EI w''(0) + J_h ω² w'(0) = 0`, and at the tip `EI w''(L) − J_p ω² w'(L) = 0`,
/// `EI w'''(L) + M ω² w(L) = 0` (from the stationarity of `U − ω² T`).
fn arm_frequency(hub: Option<f64>) -> f64 {
    let (m, jp) = PAYLOAD;
    let det = |b: f64| {
        let w2 = b.powi(4) * EI / RHO_A;
        let (c, s, ch, sh) = ((b * L).cos(), (b * L).sin(), (b * L).cosh(), (b * L).sinh());
        // Rows: the conditions; columns: A, B, C, D. Derivatives of cos, sin, cosh, sinh.
        let root = match hub {
            None => [0.0, b, 0.0, b],
            Some(j) => {
                let k = j * w2 / EI;
                [-b * b, k * b, b * b, k * b]
            }
        };
        let d2 = [-b * b * c, -b * b * s, b * b * ch, b * b * sh];
        let d1 = [-b * s, b * c, b * sh, b * ch];
        let d3 = [b.powi(3) * s, -b.powi(3) * c, b.powi(3) * sh, b.powi(3) * ch];
        let w = [c, s, ch, sh];
        let tip_moment: [f64; 4] = std::array::from_fn(|i| EI * d2[i] - jp * w2 * d1[i]);
        let tip_shear: [f64; 4] = std::array::from_fn(|i| EI * d3[i] + m * w2 * w[i]);
        det4([[1.0, 0.0, 1.0, 0.0], root, tip_moment, tip_shear])
    };
    // The first sign change above the rigid-body mode, then bisection.
    let mut lo = 0.05 / L;
    while det(lo) * det(lo + 0.01 / L) > 0.0 {
        lo += 0.01 / L;
    }
    let mut hi = lo + 0.01 / L;
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if det(lo) * det(mid) <= 0.0 { hi = mid } else { lo = mid }
    }
    let b = 0.5 * (lo + hi);
    b * b * (EI / RHO_A).sqrt()
}

/// The mean period of `signal` about zero after `after` s (zero crossings, two per period).
fn residual_period(t: &[f64], signal: &[f64], after: f64) -> f64 {
    let c: Vec<f64> = (1..t.len())
        .filter(|&i| t[i - 1] >= after && signal[i - 1] * signal[i] < 0.0)
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * signal[i - 1] / (signal[i - 1] - signal[i]))
        .collect();
    let periods = (c.len() - 1) / 2;
    (c[2 * periods] - c[0]) / periods as f64
}

#[test]
fn after_a_torque_profile_the_arm_vibrates_on_its_free_hub_at_the_frequency_equation_s_root() {
    let r = common::run(common::scene("robot_arm_payload", None, None));
    let (t, y) = (common::col(&r, "t"), common::col(&r, "tip.y_local"));
    let period = residual_period(&t, &y, 1.2);
    let exact = 2.0 * PI / arm_frequency(Some(0.01));
    let total = common::col(&r, "energy.total");
    let work = common::col(&r, "energy.input_work");
    let input = work.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    let balance = (total.last().unwrap() - total[0]).abs() / input;
    let peak = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    eprintln!(
        "free hub: residual period {period:.5} s vs {exact:.5} s (relative {:.2e}); tip deflection up to \
         {:.1} mm; energy balance {balance:.1e} of the largest input work {input:.4} J",
        period / exact - 1.0,
        peak * 1e3
    );
    assert!((period / exact - 1.0).abs() < 2e-3, "period {period} vs {exact}");
    assert!(balance < 1e-3, "energy balance {balance}");
}

#[test]
fn after_a_rest_to_rest_move_the_held_arm_vibrates_at_the_clamped_tip_mass_frequency() {
    let r = common::run(common::scene("robot_arm_payload_move", None, None));
    let (t, y) = (common::col(&r, "t"), common::col(&r, "tip.y_local"));
    let period = residual_period(&t, &y, 1.2);
    let exact = 2.0 * PI / arm_frequency(None);
    let peak = y.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let residual = y.iter().zip(&t).filter(|(_, t)| **t > 1.0).fold(0.0f64, |m, (v, _)| m.max(v.abs()));
    eprintln!(
        "held hub: residual period {period:.5} s vs {exact:.5} s (relative {:.2e}); tip deflection up to \
         {:.1} mm during the move, {:.1} mm after",
        period / exact - 1.0,
        peak * 1e3,
        residual * 1e3
    );
    assert!((period / exact - 1.0).abs() < 2e-3, "period {period} vs {exact}");
}

/// The hub move over 0-0.4 s, its scene giving no `analysis.step`, marched plain: with the step
/// following `dt` (the CLI's `--dt`, an override), each halving of `dt` cuts the tip's error
/// about fourfold; at the fixed step 0.005 the halving from 1e-3 to 5e-4 made it larger, the
/// space error (growing as d⁴/Δt²) taking over. The reference: the runs at 5e-4 and 2.5e-4 with
/// the step following, Richardson-extrapolated (both errors then fall as Δt²). Marched shifted
/// (the default), whose space error does not grow so, the fixed step's error falls with `dt`.
#[test]
fn a_smaller_dt_is_more_accurate_when_the_step_follows_it() {
    let run_marched = |dt: f64, step: Option<f64>, march: gmsm_mechanism::model::SpaceMarch| {
        let mut m = common::scene("robot_arm_payload_move", None, Some(0.4));
        m.analysis.march = march;
        let o = gmsm_mechanism::model::Overrides { dt: Some(dt), step, ..Default::default() };
        gmsm_mechanism::scene::apply_overrides(&mut m, &o, "test").unwrap();
        let r = common::run(m);
        let t = common::col(&r, "t");
        let y = common::col(&r, "tip.y_local");
        (t, y)
    };
    let run = |dt: f64, step: Option<f64>| run_marched(dt, step, gmsm_mechanism::model::SpaceMarch::Plain);
    let (t_ref, coarse) = run(5e-4, None);
    let (_, fine) = run(2.5e-4, None);
    let reference: Vec<f64> =
        coarse.iter().zip(fine.iter().step_by(2)).map(|(c, f)| f + (f - c) / 3.0).collect();
    let error = |(t, y): (Vec<f64>, Vec<f64>)| {
        let every = ((t[1] - t[0]) / (t_ref[1] - t_ref[0])).round() as usize;
        y.iter().zip(reference.iter().step_by(every)).map(|(a, b)| (a - b).abs()).fold(0.0f64, f64::max)
    };
    let following: Vec<f64> = [2e-3, 1e-3, 5e-4].iter().map(|&dt| error(run(dt, None))).collect();
    let fixed: Vec<f64> = [1e-3, 5e-4].iter().map(|&dt| error(run(dt, Some(0.005)))).collect();
    eprintln!(
        "tip deflection error at dt = 2e-3, 1e-3, 5e-4 with the step following dt: {following:?}; at the fixed step 0.005, dt = 1e-3, 5e-4: {fixed:?}"
    );
    assert!(following[0] > 3.0 * following[1] && following[1] > 3.0 * following[2], "{following:?}");
    assert!(fixed[1] > fixed[0], "the fixed step's error grew as dt halved: {fixed:?}");
    let shifted: Vec<f64> = [1e-3, 5e-4]
        .iter()
        .map(|&dt| error(run_marched(dt, Some(0.005), gmsm_mechanism::model::SpaceMarch::shifted())))
        .collect();
    eprintln!("shifted, at the fixed step 0.005, dt = 1e-3, 5e-4: {shifted:?}");
    // Measured 4.4e-7 and 1.7e-7 (plain: 3.7e-7 and 4.6e-7).
    assert!(shifted[1] < 0.5 * shifted[0], "shifted, the fixed step's error falls with dt: {shifted:?}");
}
