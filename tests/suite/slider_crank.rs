//! Paper Example 3: the elastic slider crank, against energy balance and a rigid-body model.

use crate::common;

use common::{col, rigid_slider_crank, run, scene};

const STROKE: f64 = 0.4;

fn torque(t: f64) -> f64 {
    if t < 1.2 { 0.01 * (std::f64::consts::PI * t / 1.2).sin() } else { 0.0 }
}

/// Energy-balance error and largest slider deviation from the rigid solution.
fn errors(name: &str, dt: f64) -> (f64, f64, f64, f64) {
    let r = run(scene(name, Some(dt), Some(3.0)));
    let t = col(&r, "t");
    let total = col(&r, "energy.total");
    let work = col(&r, "energy.input_work");
    let w12 = work[t.iter().position(|&x| x >= 1.2 - 1e-9).unwrap()];
    let balance = total.iter().fold(0.0f64, |m, v| m.max((v - total[0]).abs())) / w12;
    let model = scene(name, None, None);
    let rho_a = model.links[0].props.rho_a;
    let rigid = rigid_slider_crank(0.2, 0.4, rho_a, 0.0, torque, dt, t.len() - 1, 50);
    let x = col(&r, "slider.x");
    let dev = x.iter().zip(&rigid).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / STROKE;
    eprintln!(
        "{name} dt = {dt}: energy balance {balance:.3e} of W(1.2 s) = {w12:.5e} J, slider vs rigid {dev:.3e} of the \
         stroke, Newton {:.2} mean / {} max, {:.3} s wall",
        r.stats.mean_iterations(),
        r.stats.max_iterations,
        r.stats.wall_time
    );
    (balance, dev, r.stats.mean_iterations(), w12)
}

#[test]
fn aluminium_balances_energy_follows_the_rigid_crank_and_is_second_order() {
    let (bal, dev, iterations, _) = errors("slider_crank", 0.005);
    assert!(bal <= 1e-3, "energy balance {bal:e}");
    assert!(iterations <= 3.0, "mean Newton iterations per step {iterations}");
    assert!(dev <= 1e-3, "slider deviation {dev:e} of the stroke");
    let (bal2, dev2, _, _) = errors("slider_crank", 0.0025);
    let (rb, rd) = (bal / bal2, dev / dev2);
    eprintln!("halving dt: energy error ratio {rb:.2}, rigid-deviation ratio {rd:.2}");
    assert!((2.8..=6.0).contains(&rb), "energy error ratio {rb}");
    assert!((2.8..=6.0).contains(&rd), "deviation ratio {rd}");
}

#[test]
fn rubber_converges_balances_energy_and_departs_from_the_rigid_crank() {
    let (bal, dev, _, _) = errors("slider_crank_rubber", 0.005);
    assert!(bal <= 2e-3, "energy balance {bal:e}");
    assert!(dev >= 0.1, "rubber should depart visibly from the rigid crank: {dev:e} of the stroke");
}
