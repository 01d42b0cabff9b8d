//! Load paths through contact onset and lift-off, and through a joint stop closing: each
//! switch is a point of kind `contact` where the stop's gap and its force are both zero, and on
//! either side the path is the equilibrium of the mechanism with the stop open or closed.
//! A frictionless flat under a tip that carries a point load freezes the shape: from the
//! contact on, the flat takes every further newton, so its force is exactly the load less the
//! load at contact.

use crate::contact::{EI, floor, free_tip, leaf, solve};
use crate::stops::hub;
use gmsm_mechanism::path::trace_path;
use gmsm_mechanism::results::{PathResult, PointKind};
use gmsm_mechanism::scene::from_toml;

fn trace(text: &str) -> PathResult {
    let model = from_toml(text, "<contact path>").unwrap_or_else(|e| panic!("{e}"));
    let settings = model.path.clone().expect("a [path] table");
    trace_path(&model, &settings).unwrap_or_else(|e| panic!("{e}"))
}

/// The points of kind `contact`.
fn switches(r: &PathResult) -> Vec<usize> {
    (0..r.points.len()).filter(|&k| r.points[k].kind == PointKind::Contact).collect()
}

fn column(r: &PathResult, name: &str) -> Vec<f64> {
    r.column(name).unwrap_or_else(|| panic!("no column {name}: {:?}", r.columns()))
}

#[test]
fn a_tip_load_presses_a_cantilever_onto_a_flat_and_from_the_contact_on_the_flat_takes_the_rest() {
    let (p, gap) = (0.005, 0.05);
    let text = leaf(&free_tip([0.0, -p], Some("floor")), &floor(-gap)) + "[path]\nto = 1.0\n";
    let r = trace(&text);
    eprintln!("{} points, {} Newton iterations, {}", r.points.len(), r.newton_iterations, r.stop);
    assert!(r.stop.contains("end value"), "{}", r.stop);
    let at = switches(&r);
    assert_eq!(at.len(), 1, "one contact onset");
    let k = at[0];
    let lambda_c = r.points[k].lambda;
    // The switch is where the free cantilever's tip reaches the flat: solved without it.
    let free = solve(&leaf(&free_tip([0.0, -lambda_c * p], None), ""));
    let reach = free.probe("tip.y").unwrap() + gap;
    // At small deflection 3 EI δ / (P L³).
    let linear = 3.0 * EI * gap / p;
    eprintln!("onset at λ = {lambda_c:.12} (linear {linear}); free tip there {reach:.2e} m off the flat");
    assert!(reach.abs() <= 1e-9, "{reach:e}");
    assert!((lambda_c - linear).abs() <= 0.01 * linear);
    let (y, force, lambda) = (column(&r, "tip.y"), column(&r, "tip.contact"), column(&r, "lambda"));
    for j in 0..r.points.len() {
        assert_eq!(r.points[j].unstable, Some(0), "point {j}");
        if j < k {
            assert!(y[j] > -gap && force[j] == 0.0, "point {j} apart: y {} force {}", y[j], force[j]);
        } else {
            let exact = (lambda[j] - lambda_c) * p;
            eprintln!(
                "λ {:.4}: tip {:.2e} m off, force {:e} (exact {exact:e})",
                lambda[j],
                y[j] + gap,
                force[j]
            );
            assert!((y[j] + gap).abs() <= 1e-12, "point {j} on the flat: {}", y[j] + gap);
            assert!((force[j] - exact).abs() <= 1e-9 * p, "point {j}: {} against {exact}", force[j]);
        }
    }
    // The end point is the static solve of the scene.
    let end = solve(&text);
    assert!((end.contacts[0].force - force[force.len() - 1]).abs() <= 1e-12 * p);
    // Following one side's smooth branch at a time, the switch costs what a step does.
    assert!(r.newton_iterations <= 30, "{}", r.newton_iterations);
}

#[test]
fn a_tip_resting_on_a_flat_under_its_weight_lifts_off_when_the_pull_matches_the_contact_force() {
    let (q, gap) = (1e-3, 0.005);
    // A light leaf (rho 1 kg/m³: sag q L⁴ / 8 EI = 12 mm unheld) on a flat 5 mm below its tip,
    // pulled up at the tip: the path scales the pull only, the weight stays.
    let text = leaf(&free_tip([0.0, q], Some("floor")), &floor(-gap))
        .replace("rho = 1000.0", "rho = 1.0")
        .replace("subintervals = 4", "subintervals = 4\ngravity = [0.0, -9.81]")
        + "[path]\nto = 1.0\nloads = [\"tip\"]\n";
    let r = trace(&text);
    let at = switches(&r);
    assert_eq!(at.len(), 1, "one lift-off");
    let k = at[0];
    let force = column(&r, "tip.contact");
    // While it rests on the flat the shape is frozen: the pull λ q comes off the contact force.
    let n0 = force[0];
    let small = 3.0 * 9.81e-4 / 8.0 - 3.0 * EI * gap;
    eprintln!("resting force {n0:e} (small deflection {small:e}); lift-off at λ = {}", r.points[k].lambda);
    assert!((n0 - small).abs() <= 0.02 * small);
    assert!((r.points[k].lambda - n0 / q).abs() <= 1e-9, "{} against {}", r.points[k].lambda, n0 / q);
    let (y, lambda) = (column(&r, "tip.y"), column(&r, "lambda"));
    for j in 0..r.points.len() {
        if j <= k {
            assert!((force[j] - (n0 - lambda[j] * q)).abs() <= 1e-9 * q && (y[j] + gap).abs() <= 1e-12);
        } else {
            assert!(force[j] == 0.0 && y[j] > -gap, "point {j} lifted off");
        }
    }
    // After lift-off it is the cantilever without the flat.
    let last = r.points.last().unwrap();
    let apart = solve(&text.replace("\ntouches = \"floor\"", "").replace("loads = [\"tip\"]", ""));
    let off = (last.equilibrium.probe("tip.y").unwrap() - apart.probe("tip.y").unwrap()).abs();
    eprintln!("end tip against the leaf without the flat: {off:.2e} m");
    assert!(off <= 1e-10, "{off:e}");
}

#[test]
fn a_sprung_hub_closes_its_stop_where_the_spring_moment_reaches_it_and_stays_stable() {
    let (k, m, limit) = (0.05, 0.02, 0.3);
    let r = trace(&(hub(k, &format!("[-inf, {limit}]"), m) + "[path]\nto = 1.0\n"));
    let at = switches(&r);
    assert_eq!(at.len(), 1);
    let lambda_c = r.points[at[0]].lambda;
    // The hub turns λ M / k until the stop.
    eprintln!("stop closes at λ = {lambda_c:.12} (exact {})", k * limit / m);
    assert!((lambda_c - k * limit / m).abs() <= 1e-9);
    let (travel, stop, lambda) = (column(&r, "hub.travel"), column(&r, "hub.stop"), column(&r, "lambda"));
    for j in 0..r.points.len() {
        assert_eq!(r.points[j].unstable, Some(0));
        let (t, s) = if lambda[j] <= lambda_c {
            (lambda[j] * m / k, 0.0)
        } else {
            (limit, -(lambda[j] * m - k * limit))
        };
        assert!(
            (travel[j] - t).abs() <= 1e-9 && (stop[j] - s).abs() <= 1e-9 * m,
            "point {j}: {} {}",
            travel[j],
            stop[j]
        );
    }
    assert!(!r.points.iter().any(|p| matches!(p.kind, PointKind::Limit | PointKind::Bifurcation)));
}
