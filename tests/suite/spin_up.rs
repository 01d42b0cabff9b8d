//! Paper Example 2: the spin-up beam (n = 8, axial stretch), Cases 1 and 2.

use crate::common;

use common::{col, run, scene};

/// Mean of `v` over `t ∈ [t0, t1]`.
fn mean_over(t: &[f64], v: &[f64], t0: f64, t1: f64) -> f64 {
    let sel: Vec<f64> =
        t.iter().zip(v).filter(|(t, _)| **t >= t0 - 1e-9 && **t <= t1 + 1e-9).map(|(_, v)| *v).collect();
    sel.iter().sum::<f64>() / sel.len() as f64
}

/// `ρ ω² L³ / (3E)`: the linear estimate of the tip extension of a bar spinning at ω.
fn linear_extension(rho: f64, omega: f64, l: f64, e: f64) -> f64 {
    rho * omega * omega * l.powi(3) / (3.0 * e)
}

#[test]
fn case_1_tip_deflection_and_steady_extension_match_the_paper() {
    let r = run(scene("spin_up", None, None));
    let t = col(&r, "t");
    let y = col(&r, "tip.y_local");
    let (k, ymin) =
        y.iter().enumerate().fold((0, f64::INFINITY), |(k, m), (i, v)| if *v < m { (i, *v) } else { (k, m) });
    let e_mean = mean_over(&t, &col(&r, "tip.e"), 15.0, 20.0);
    let target = linear_extension(2766.67, 2.0, 8.0, 6.895e10);
    eprintln!(
        "Case 1: min tip deflection {ymin:.5} m at t = {:.3} s; mean extension 15-20 s {e_mean:.6e} m \
         (linear {target:.6e}, {:+.3}%); Newton {:.2} mean / {} max; {:.2} s wall",
        t[k],
        100.0 * (e_mean / target - 1.0),
        r.stats.mean_iterations(),
        r.stats.max_iterations,
        r.stats.wall_time
    );
    assert!((ymin + 0.280).abs() <= 0.002, "min deflection {ymin}");
    assert!(
        r.stats.mean_iterations() <= 3.0,
        "mean Newton iterations per step {}",
        r.stats.mean_iterations()
    );
    assert!((t[k] - 7.0).abs() <= 0.05, "at t = {}", t[k]);
    assert!((target - 2.7393e-5).abs() < 1e-9);
    assert!((e_mean / target - 1.0).abs() <= 1e-3, "mean extension {e_mean:e} vs {target:e}");
}

#[test]
fn case_2_steady_extension_matches_the_paper() {
    let r = run(scene("spin_up_case2", None, None));
    let t = col(&r, "t");
    let e_mean = mean_over(&t, &col(&r, "tip.e"), 15.0, 20.0);
    let target = linear_extension(3000.0, 6.0, 10.0, 7.0e10);
    eprintln!(
        "Case 2: mean extension 15-20 s {e_mean:.6e} m (linear {target:.6e}, {:+.3}%); Newton {:.2} mean / {} max",
        100.0 * (e_mean / target - 1.0),
        r.stats.mean_iterations(),
        r.stats.max_iterations
    );
    assert!((e_mean / 5.143e-4 - 1.0).abs() <= 2e-3, "mean extension {e_mean:e}");
}
