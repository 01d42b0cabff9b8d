//! Stops and contacts in runs: impacts located in time with Newton's restitution law on the
//! rigid-body motion, against the closed form of a rigid pendulum striking its stop, and the
//! energy a rebound keeps on an elastic pendulum striking a floor.

use crate::common;

use std::f64::consts::PI;

use gmsm_mechanism::results::{ContactEvent, ContactEventKind, RunResult};
use gmsm_mechanism::scene::from_toml;
use gmsm_mechanism::stepping::{Checkpoint, Simulation};

/// A rigid bar 0.5 m, 2 kg, `J_G` = 0.1 kg m², pinned at the origin, released horizontal under
/// gravity onto a stop at the angle `stop` (rad, from the horizontal) with restitution `e`.
fn pendulum(stop: f64, e: f64, dt: f64, t_end: f64) -> String {
    format!(
        r#"
[scene]
name = "pendulum_on_stop"
[analysis]
t_end = {t_end}
dt = {dt}
integrator = {{ kind = "generalized_alpha", rho_inf = 0.9 }}
gravity = [0.0, -9.81]
[[links]]
name = "bar"
length = 0.5
start = [0.0, 0.0]
rigid = true
mass = 2.0
inertia = 0.1
[[joints]]
name = "pivot"
kind = "ground"
ends = ["bar.start"]
rotation = "free"
stops = [{stop}, 1.0]
restitution = {e}
[[joints]]
name = "tip"
kind = "free"
ends = ["bar.end"]
[[probes]]
name = "root"
at = "bar.start"
quantities = ["psi"]
"#
    )
}

fn run(text: &str) -> RunResult {
    common::run(from_toml(text, "<impacts>").unwrap())
}

/// `K(k)`, the complete elliptic integral of the first kind, by the arithmetic-geometric mean.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    PI / (2.0 * a)
}

fn events(r: &RunResult) -> &[ContactEvent] {
    &r.stats.contact_events
}

#[test]
fn a_rigid_pendulum_strikes_its_stop_and_rebounds_with_the_restitution_at_the_closed_form_instants() {
    let (m, j, l, g, e) = (2.0f64, 0.1f64, 0.5f64, 9.81f64, 0.5f64);
    let i_o = j + m * 0.25 * l * l;
    let scale = (i_o / (m * g * l / 2.0)).sqrt();
    // Released horizontal onto a stop hanging straight down: the impact at a quarter period of
    // the 90-degree swing, at the speed of the drop of L/2.
    let omega = (2.0 * m * g * (l / 2.0) / i_o).sqrt();
    let t1 = scale * elliptic_k((PI / 4.0).sin());
    // The rebound keeps e² of the energy: it swings out to cos φ = 1 − e² and back in half
    // that swing's period.
    let phi = (1.0 - e * e).acos();
    let t2 = t1 + 2.0 * scale * elliptic_k((phi / 2.0).sin());
    let mut errors = Vec::new();
    for dt in [1e-3, 5e-4] {
        let r = run(&pendulum(-PI / 2.0, e, dt, 1.3));
        let ev = events(&r);
        assert_eq!(ev.len(), 2, "{ev:?}");
        assert!(ev.iter().all(|x| x.kind == ContactEventKind::Impact && x.joint == "pivot"), "{ev:?}");
        let (first, second) = (&ev[0], &ev[1]);
        // Newton's law at each impact, on the bar's rigid motion: the history's point velocities
        // (each integrated on its own) are a rigid motion to O(dt²).
        for x in ev {
            assert!((x.rate_after + e * x.rate_before).abs() <= 2e-5 * x.rate_before.abs(), "{x:?}");
            let lost = 0.5 * i_o * (1.0 - e * e) * x.rate_before.powi(2);
            assert!((x.loss - lost).abs() <= 2e-5 * lost, "{x:?} against {lost}");
        }
        // The swing out after the first impact reaches the closed-form angle.
        let (t, psi) = (common::col(&r, "t"), common::col(&r, "root.psi"));
        let apex =
            (0..t.len()).filter(|&k| t[k] > first.t && t[k] < second.t).map(|k| psi[k]).fold(-9.0, f64::max);
        let losses = common::col(&r, "energy.impacts");
        let total = common::col(&r, "energy.total");
        let balance = total.iter().zip(&losses).map(|(t, i)| (t + i - total[0]).abs()).fold(0.0, f64::max);
        let in_play = m * g * l / 2.0;
        errors.push([
            (first.t - t1).abs(),
            (second.t - t2).abs(),
            (first.rate_before + omega).abs() / omega,
            (apex - (-PI / 2.0 + phi)).abs(),
        ]);
        eprintln!(
            "dt = {dt}: impacts at {:.7} s and {:.7} s against {t1:.7} s and {t2:.7} s; rate {:.7} against \
             {omega:.7} rad/s; apex {apex:.7} against {:.7} rad; energy balance {:.1e} of the {in_play:.3} J; lost {:.6} J",
            first.t,
            second.t,
            -first.rate_before,
            -PI / 2.0 + phi,
            balance / in_play,
            losses.last().unwrap()
        );
        assert!(balance <= 1e-4 * in_play, "the balance with the impacts' losses drifts {balance} J");
        assert!((losses.last().unwrap() - (first.loss + second.loss)).abs() <= 1e-12);
    }
    // The impact instants and speed converge at second order in time; the apex is read off the
    // rows at the step ends.
    for (k, tol) in [(0, 1e-5), (1, 2e-5), (2, 1e-5), (3, 1e-5)] {
        let [a, b] = [errors[0][k], errors[1][k]];
        assert!(b <= tol, "quantity {k}: {b:e} at dt/2");
        assert!(k == 3 || b <= a / 2.5, "quantity {k}: {a:e} then {b:e}");
    }
}

#[test]
fn a_pendulum_without_restitution_comes_to_rest_on_its_stop_which_then_carries_its_weight() {
    // The stop 30 degrees below the horizontal: the bar's weight presses it there with
    // m g L/2 cos 30°.
    let (m, g, l) = (2.0f64, 9.81f64, 0.5f64);
    let r = run(&pendulum(-PI / 6.0, 0.0, 1e-3, 0.5));
    let ev = events(&r);
    assert_eq!(ev.len(), 1, "{ev:?}");
    assert_eq!(ev[0].kind, ContactEventKind::Rest);
    assert!(ev[0].rate_after.abs() <= 1e-5 * ev[0].rate_before.abs(), "{:?}", ev[0]);
    let (t, psi, moment) = (common::col(&r, "t"), common::col(&r, "root.psi"), common::col(&r, "pivot.M"));
    let weight = m * g * l / 2.0 * (PI / 6.0).cos();
    for k in (0..t.len()).filter(|&k| t[k] > ev[0].t + 0.01) {
        assert!((psi[k] + PI / 6.0).abs() <= 1e-12, "t = {}: {}", t[k], psi[k]);
        assert!(
            (moment[k].abs() - weight).abs() <= 1e-6 * weight,
            "t = {}: {} against {weight}",
            t[k],
            moment[k]
        );
    }
    let kinetic = common::col(&r, "energy.kinetic");
    assert!(kinetic.last().unwrap().abs() <= 1e-12);
}

/// A steel strip 0.5 m x 20 x 4 mm pinned at the origin, released horizontal under gravity:
/// its tip strikes a floor 0.3 m below the pivot with restitution `e`.
fn strip_over_floor(e: f64) -> String {
    format!(
        r#"
[scene]
name = "strip_onto_floor"
[analysis]
t_end = 1.0
dt = 5e-4
gravity = [0.0, -9.81]
[materials.steel]
E = 2.0e11
rho = 7850.0
[sections.strip]
rectangle = {{ b = 0.02, t = 0.004 }}
[[links]]
name = "arm"
length = 0.5
start = [0.0, 0.0]
material = "steel"
section = "strip"
[[obstacles]]
name = "floor"
kind = "line"
point = [0.0, -0.3]
normal = [0.0, 1.0]
[[joints]]
name = "pivot"
kind = "ground"
ends = ["arm.start"]
rotation = "free"
[[joints]]
name = "tip"
kind = "free"
ends = ["arm.end"]
touches = "floor"
restitution = {e}
[[probes]]
name = "tip"
at = "arm.end"
quantities = ["x", "y"]
"#
    )
}

#[test]
fn an_elastic_strip_striking_a_floor_with_full_restitution_keeps_its_energy_and_stays_above_the_floor() {
    let r = run(&strip_over_floor(1.0));
    let ev = events(&r);
    // Down onto the floor, up towards the horizontal, and back.
    assert_eq!(ev.len(), 2, "{ev:?}");
    let total = common::col(&r, "energy.total");
    let in_play = common::col(&r, "energy.kinetic").iter().fold(0.0f64, |a, b| a.max(*b));
    let drift = total.iter().map(|t| (t - total[0]).abs()).fold(0.0, f64::max);
    let lost: f64 = ev.iter().map(|x| x.loss.abs()).sum();
    let lowest = common::col(&r, "tip.y").iter().fold(0.0f64, |a, b| a.min(*b));
    eprintln!(
        "impacts at {:.6} s and {:.6} s, rates {:.5} -> {:.5} m/s; lost {lost:.1e} J, drift {:.1e} of the {in_play:.4} J; lowest tip {lowest:.9} m",
        ev[0].t,
        ev[1].t,
        ev[0].rate_before,
        ev[0].rate_after,
        drift / in_play
    );
    assert!(ev.iter().all(|x| x.kind == ContactEventKind::Impact), "{ev:?}");
    assert!(lost <= 1e-8 * in_play, "an impact with e = 1 took {lost} J");
    assert!(drift <= 1e-4 * in_play, "the energy drifted {drift} J");
    assert!(lowest >= -0.3 - 1e-9, "the tip went {} m into the floor", -0.3 - lowest);
    // The rigid-body part of the tip's speed is reversed; its bending part carries on.
    let x = &ev[0];
    assert!((x.rate_after + x.rate_before).abs() <= 0.02 * x.rate_before.abs(), "{x:?}");
}

#[test]
fn a_run_with_impacts_resumed_from_a_checkpoint_records_the_uninterrupted_rows_and_events() {
    let model = from_toml(&pendulum(-PI / 2.0, 0.5, 1e-3, 1.3), "<impacts>").unwrap();
    let whole = Simulation::new(model.clone()).unwrap().run(None).unwrap();
    let mut first = Simulation::new(model.clone()).unwrap();
    // Stopped between the two impacts.
    let part = first.run(Some(0.6)).unwrap();
    let bytes = first.checkpoint_with(&part).to_bytes();
    let mut resumed = Simulation::resume(model, Checkpoint::from_bytes(&bytes, "test").unwrap()).unwrap();
    let rest = resumed.run(None).unwrap();
    assert_eq!(rest.rows.len(), whole.rows.len());
    for (a, b) in rest.rows.iter().zip(&whole.rows) {
        assert!(a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits()), "t = {}", b[0]);
    }
    assert_eq!(rest.stats.contact_events, whole.stats.contact_events);
}

#[test]
fn an_elastic_strip_bouncing_on_a_floor_loses_energy_at_every_impact_and_the_balance_counts_it() {
    let r = run(&strip_over_floor(0.5));
    let ev = events(&r);
    let impacts: Vec<&ContactEvent> = ev.iter().filter(|x| x.kind == ContactEventKind::Impact).collect();
    let in_play = common::col(&r, "energy.kinetic").iter().fold(0.0f64, |a, b| a.max(*b));
    let (total, lost) = (common::col(&r, "energy.total"), common::col(&r, "energy.impacts"));
    let balance = total.iter().zip(&lost).map(|(t, l)| (t + l - total[0]).abs()).fold(0.0, f64::max);
    let lowest = common::col(&r, "tip.y").iter().fold(0.0f64, |a, b| a.min(*b));
    eprintln!(
        "{} events, {} impacts; first rebound {:.5} of the strike; lost {:.5} of {in_play:.5} J; balance {:.1e}; lowest tip {lowest:.9} m",
        ev.len(),
        impacts.len(),
        -impacts[0].rate_after / impacts[0].rate_before,
        lost.last().unwrap(),
        balance / in_play
    );
    // Bouncing lower each time (each strike's rigid part reversed at half its speed) until the
    // strip's ringing and its weight settle it on the floor.
    assert!(impacts.len() >= 5, "{ev:?}");
    assert!(impacts[..5].windows(2).all(|w| w[1].rate_before.abs() < 0.6 * w[0].rate_before.abs()), "{ev:?}");
    assert!(ev.iter().all(|x| x.loss >= -1e-9 * in_play), "an impact gained energy: {ev:?}");
    let sum: f64 = ev.iter().map(|x| x.loss).sum();
    assert!((lost.last().unwrap() - sum).abs() <= 1e-12 * in_play);
    assert!(balance <= 1e-3 * in_play, "the balance with the impacts' losses drifts {balance} J");
    // A strike located within the shortest sub-step the strip's grid resolves (dt/4 here) from
    // its step's end is placed at the end, the tip that much into the floor: 0.1 mm at 0.6 m/s.
    assert!(lowest >= -0.3 - 1.5e-4, "the tip went {} m into the floor", -0.3 - lowest);
}

#[test]
fn the_shipped_pendulum_strikes_the_wall_where_and_as_fast_as_its_free_tip_reaches_it() {
    let text = gmsm_mechanism::builtin::text("pendulum_wall").unwrap();
    let r = run(text);
    let free = run(&text.replace("touches = \"wall\"\nrestitution = 0.5\n", ""));
    // Where the free pendulum's tip passes x = 0.25 m (linear between its rows), and its speed
    // there (the rows' difference).
    let (t, x) = (common::col(&free, "t"), common::col(&free, "tip.x"));
    let k = (1..t.len()).find(|&k| x[k] >= 0.25).expect("the free tip passes the wall's line");
    let crossing = t[k - 1] + (t[k] - t[k - 1]) * (0.25 - x[k - 1]) / (x[k] - x[k - 1]);
    let speed = (x[k] - x[k - 1]) / (t[k] - t[k - 1]);
    let ev = events(&r);
    let first = &ev[0];
    eprintln!(
        "{} events; first strike at {:.7} s, {:.5} m/s; the free tip at the wall at {crossing:.7} s, {speed:.5} m/s; lost {:.4} J",
        ev.len(),
        first.t,
        -first.rate_before,
        common::col(&r, "energy.impacts").last().unwrap()
    );
    assert_eq!(first.kind, ContactEventKind::Impact);
    assert!((first.t - crossing).abs() <= 1e-5, "{} against {crossing}", first.t);
    assert!((-first.rate_before - speed).abs() <= 2e-3 * speed, "{} against {speed}", -first.rate_before);
    let x = common::col(&r, "tip.x");
    assert!(x.iter().all(|&x| x <= 0.25 + 1e-4), "the tip went into the wall");
}

#[test]
fn the_papers_slider_crank_with_an_end_stop_strikes_it_rebounds_at_half_and_never_passes_it() {
    // The slider of Lan, Lee and Liou's first example, its guide stopped 5 cm behind where it
    // starts; the crank's sine torque drives it back into the stop.
    let text = gmsm_mechanism::builtin::text("slider_crank").unwrap().replace(
        "ends = [\"rod.start\"]\naxis = [1.0, 0.0]\n",
        "ends = [\"rod.start\"]\naxis = [1.0, 0.0]\nstops = [-0.05, 1.0]\nrestitution = 0.5\n",
    );
    assert_ne!(text, gmsm_mechanism::builtin::text("slider_crank").unwrap());
    let r = run(&text);
    let ev = events(&r);
    let x = common::col(&r, "slider.x");
    let (total, lost) = (common::col(&r, "energy.total"), common::col(&r, "energy.impacts"));
    let in_play = common::col(&r, "energy.kinetic").iter().fold(0.0f64, |a, b| a.max(*b));
    let balance = total.iter().zip(&lost).map(|(t, l)| (t + l - total[0]).abs()).fold(0.0, f64::max);
    let lowest = x.iter().fold(f64::INFINITY, |a, b| a.min(*b));
    eprintln!(
        "{} impacts, the first at {:.6} s at {:.5} m/s; lost {:.4e} J; balance {:.1e} of {in_play:.4e} J; lowest x {:.9} m from {:.9}",
        ev.len(),
        ev[0].t,
        -ev[0].rate_before,
        lost.last().unwrap(),
        balance / in_play,
        lowest,
        x[0]
    );
    assert!(
        !ev.is_empty() && ev.iter().all(|e| e.kind == ContactEventKind::Impact && e.joint == "J3"),
        "{ev:?}"
    );
    // The slider block is massless: the rigid-body part the impact reverses is the links'.
    assert!(
        (ev[0].rate_after + 0.5 * ev[0].rate_before).abs() <= 0.02 * ev[0].rate_before.abs(),
        "{:?}",
        ev[0]
    );
    assert!(lowest >= x[0] - 0.05 - 1e-9, "the slider passed its stop by {} m", x[0] - 0.05 - lowest);
    assert!(balance <= 1e-3 * in_play, "the balance with the impacts' losses drifts {balance} J");
}
