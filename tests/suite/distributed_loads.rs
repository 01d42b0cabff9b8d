//! Distributed dead loads along links (`load`, `load_end`, N/m): a uniform load on a cantilever
//! against `q L⁴ / 8EI` in the linear limit, a linearly varying one against its closed form, and
//! a load of `ρA g` per length against gravity itself.

use crate::common;

use common::{OneLink, rectangle_ei, rk4_march};

/// A steel strip cantilever 0.5 m x 20 x 2 mm along +x, with `extra` keys on its link, static.
fn cantilever(extra: &str) -> String {
    OneLink {
        name: "loaded_cantilever",
        link_keys: extra.into(),
        tables: r#"[[probes]]
name = "tip"
at = "beam.end"
quantities = ["dy", "psi"]"#
            .into(),
        ..Default::default()
    }
    .toml()
}

fn tip(text: &str) -> (f64, f64, f64) {
    let model = gmsm_mechanism::scene::from_toml(text, "<load>").unwrap_or_else(|e| panic!("{e}"));
    let r = gmsm_mechanism::statics::solve_static(&model).unwrap_or_else(|e| panic!("{e}"));
    let get = |name: &str| r.probes.iter().find(|(n, _)| n == name).unwrap().1;
    (get("tip.dy"), get("tip.psi"), r.strain_energy)
}

#[test]
fn a_uniform_load_bends_a_cantilever_by_q_l4_over_8_ei_in_the_linear_limit() {
    let (ei, l) = (rectangle_ei(200e9, 0.02, 0.002), 0.5f64);
    // q L^3 / EI = 1e-4: the nonlinear terms are of order 1e-8 of the deflection.
    let q = 1e-4 * ei / l.powi(3);
    let (dy, psi, strain) = tip(&cantilever(&format!("load = [0.0, {}]", -q)));
    let (exact, slope) = (-q * l.powi(4) / (8.0 * ei), -q * l.powi(3) / (6.0 * ei));
    // Strain energy of the linear beam: q^2 L^5 / (40 EI).
    let energy = q * q * l.powi(5) / (40.0 * ei);
    eprintln!(
        "uniform: tip {dy:.6e} m vs q L^4/8EI = {exact:.6e} ({:.1e}); slope {psi:.6e} vs {slope:.6e}; strain {strain:.6e} J vs {energy:.6e}",
        dy / exact - 1.0
    );
    assert!((dy / exact - 1.0).abs() < 1e-6);
    assert!((psi / slope - 1.0).abs() < 1e-6);
    assert!((strain / energy - 1.0).abs() < 1e-6);
}

#[test]
fn a_linearly_varying_load_bends_a_cantilever_by_its_closed_form() {
    // q(u) = q0 (1 - u), largest at the root: tip deflection q0 L^4 / 30 EI.
    let (ei, l) = (rectangle_ei(200e9, 0.02, 0.002), 0.5f64);
    let q = 1e-4 * ei / l.powi(3);
    let (dy, _, _) = tip(&cantilever(&format!("load = [0.0, {}]\nload_end = [0.0, 0.0]", -q)));
    let exact = -q * l.powi(4) / (30.0 * ei);
    eprintln!("triangular: tip {dy:.6e} m vs q0 L^4/30EI = {exact:.6e} ({:.1e})", dy / exact - 1.0);
    assert!((dy / exact - 1.0).abs() < 1e-6);
}

#[test]
fn a_load_of_its_weight_per_length_swings_a_pendulum_exactly_as_gravity_does() {
    let text = gmsm_mechanism::builtin::text("flexible_pendulum").unwrap();
    let rho_a = 2700.0 * 0.02 * 0.002;
    let loaded = text
        .replace("gravity = [0.0, -9.81]", "")
        .replace("section = \"strip\"", &format!("section = \"strip\"\nload = [0.0, {}]", -9.81 * rho_a));
    let run = |t: &str| {
        let mut m = gmsm_mechanism::scene::from_toml(t, "<pendulum>").unwrap_or_else(|e| panic!("{e}"));
        m.analysis.t_end = 0.5;
        common::run(m)
    };
    let (g, f) = (run(text), run(&loaded));
    let tip = |r: &gmsm_mechanism::results::RunResult| common::col(r, "tip.y");
    let apart = tip(&g).iter().zip(&tip(&f)).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    let (eg, ef) = (common::col(&g, "energy.total"), common::col(&f, "energy.total"));
    let energy = eg.iter().zip(&ef).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    eprintln!("load = rho A g vs gravity: tip y apart {apart:.1e} m, energy totals apart {energy:.1e} J");
    assert!(apart < 1e-12 && energy < 1e-12, "{apart} {energy}");
}

#[test]
fn distributed_load_mistakes_are_located() {
    for (extra, parts) in [
        ("load = [0.0, nan]", &["links[0] \"beam\"", "load[1]"][..]),
        ("load = [1.0]", &["line 18", "load = [1.0]", "planar"]),
        ("load = [0.0, 1.0]\nload_end = [0.0, 1e300]", &["links[0] \"beam\"", "load_end[1]"]),
    ] {
        let e =
            gmsm_mechanism::scene::from_toml(&cantilever(extra), "bad.toml").expect_err(extra).to_string();
        for p in parts {
            assert!(e.contains(p), "{e:?} should mention {p:?}");
        }
    }
}

/// The tip `(x, y, ψ)` of the inextensible cantilever (clamped level at the origin) under a dead
/// uniform load `q` per length downwards: `EI ψ'' = q (L − s) cos ψ`, `ψ(0) = 0`, `ψ'(L) = 0`,
/// solved here by single shooting on the tip angle (bisection) with fine RK4 from the tip.
fn self_weight_elastica(q: f64, ei: f64, l: f64) -> (f64, f64, f64) {
    let march = |tip: f64| {
        let steps = 4000;
        let h = -l / steps as f64;
        // (ψ, ψ', x, y) with x, y relative to the tip, at arc length s.
        let rate = |s: f64, z: [f64; 4]| [z[1], q * (l - s) * z[0].cos() / ei, z[0].cos(), z[0].sin()];
        let z = rk4_march(rate, l, [tip, 0.0, 0.0, 0.0], h, steps);
        (z[0], -z[2], -z[3])
    };
    // The root angle as a function of the tip angle changes sign between a level tip and one
    // hanging straight down: bisection finds the hanging equilibrium.
    let (mut a, mut b) = (-std::f64::consts::FRAC_PI_2, 0.0);
    let fa = march(a).0;
    for _ in 0..80 {
        let c = 0.5 * (a + b);
        if (march(c).0 > 0.0) == (fa > 0.0) {
            a = c;
        } else {
            b = c;
        }
    }
    let (_, x, y) = march(b);
    (x, y, b)
}

#[test]
fn a_large_uniform_load_bends_a_cantilever_as_the_self_weight_elastica() {
    let (ei, l) = (rectangle_ei(200e9, 0.02, 0.002), 0.5f64);
    for ratio in [3.0, 10.0, 100.0] {
        let q = ratio * ei / l.powi(3);
        let text = cantilever(&format!("load = [0.0, {}]", -q))
            .replace("quantities = [\"dy\", \"psi\"]", "quantities = [\"x\", \"y\", \"dy\", \"psi\"]")
            .replace("subintervals = 2", "subintervals = 4\nstep = 0.002");
        let model = gmsm_mechanism::scene::from_toml(&text, "<load>").unwrap_or_else(|e| panic!("{e}"));
        let r = gmsm_mechanism::statics::solve_static(&model).unwrap_or_else(|e| panic!("{e}"));
        let get = |name: &str| r.probe(name).unwrap();
        let (x, y, psi) = self_weight_elastica(q, ei, l);
        let off = (get("tip.x") - x).hypot(get("tip.y") - y);
        eprintln!(
            "self-weight q L^3/EI = {ratio}: tip ({:.10}, {:.10}) psi {:.10} vs elastica ({x:.10}, {y:.10}) psi {psi:.10}: {off:.1e} m ({} load steps)",
            get("tip.x"),
            get("tip.y"),
            get("tip.psi"),
            r.load_steps
        );
        assert!(off < 1e-9 * l, "{off}");
        assert!((get("tip.psi") - psi).abs() < 1e-9);
    }
}

/// The tip `(x, y, ψ)` of the cantilever (clamped level at the origin) under a uniform pressure
/// `p` along its left normal, turning with it: from the free tip (`h = ν = 0`, `ψ' = 0`)
/// `h' = p sin ψ`, `ν' = −p cos ψ`, `EI ψ'' = −(ν cos ψ − h sin ψ)` on arc length, single shooting
/// on the tip angle by bisection.
fn pressure_elastica(p: f64, ei: f64, l: f64) -> (f64, f64, f64) {
    let march = |tip: f64| {
        let steps = 4000;
        let h = -l / steps as f64;
        // (ψ, ψ', h, ν, x, y) from the tip.
        let rate = |_: f64, z: [f64; 6]| {
            let (s, c) = z[0].sin_cos();
            [z[1], -(z[3] * c - z[2] * s) / ei, p * s, -p * c, c, s]
        };
        let z = rk4_march(rate, 0.0, [tip, 0.0, 0.0, 0.0, 0.0, 0.0], h, steps);
        (z[0], -z[4], -z[5])
    };
    let (mut a, mut b) = (0.0, 3.0);
    let fa = march(a).0;
    for _ in 0..80 {
        let c = 0.5 * (a + b);
        if (march(c).0 > 0.0) == (fa > 0.0) {
            a = c;
        } else {
            b = c;
        }
    }
    let (_, x, y) = march(b);
    (x, y, b)
}

#[test]
fn a_pressure_turns_with_the_link_as_the_shooting_reference_says() {
    let (ei, l) = (rectangle_ei(200e9, 0.02, 0.002), 0.5f64);
    let solve = |p: f64| {
        let text = cantilever(&format!("pressure = {p}"))
            .replace("quantities = [\"dy\", \"psi\"]", "quantities = [\"x\", \"y\", \"dy\", \"psi\"]")
            .replace("subintervals = 2", "subintervals = 4\nstep = 0.002");
        let model = gmsm_mechanism::scene::from_toml(&text, "<pressure>").unwrap_or_else(|e| panic!("{e}"));
        gmsm_mechanism::statics::solve_static(&model).unwrap_or_else(|e| panic!("{e}"))
    };
    // Small: the dead load's q L^4 / 8EI (the odd part; follower and dead differ at 2nd order).
    let q = 1e-4 * ei / l.powi(3);
    let dy = 0.5 * (solve(q).probe("tip.dy").unwrap() - solve(-q).probe("tip.dy").unwrap());
    let exact = q * l.powi(4) / (8.0 * ei);
    eprintln!("small pressure: tip {dy:.9e} m vs q L^4/8EI = {exact:.9e} ({:.1e})", dy / exact - 1.0);
    assert!((dy / exact - 1.0).abs() < 1e-7);
    // Large: the pressure curls the tip up by 0.5 and 1 rad.
    for ratio in [3.0, 6.0] {
        let p = ratio * ei / l.powi(3);
        let r = solve(p);
        let get = |n: &str| r.probe(n).unwrap();
        let (x, y, psi) = pressure_elastica(p, ei, l);
        let off = (get("tip.x") - x).hypot(get("tip.y") - y);
        eprintln!(
            "pressure p L^3/EI = {ratio}: tip ({:.10}, {:.10}) psi {:.10} vs reference ({x:.10}, {y:.10}) psi {psi:.10}: {off:.1e} m",
            get("tip.x"),
            get("tip.y"),
            get("tip.psi")
        );
        assert!(off < 1e-9 * l && (get("tip.psi") - psi).abs() < 1e-9, "{off}");
    }
}

#[test]
fn a_suddenly_applied_pressure_keeps_the_energy_balance_with_its_work() {
    let (ei, l) = (rectangle_ei(200e9, 0.02, 0.002), 0.5f64);
    let p = 1.0 * ei / l.powi(3);
    let text = cantilever(&format!("pressure = {p}"))
        .replace("kind = \"static\"\nsubintervals = 2", "t_end = 0.2\ndt = 0.0005\nsubintervals = 10");
    let model = gmsm_mechanism::scene::from_toml(&text, "<pressure>").unwrap_or_else(|e| panic!("{e}"));
    let r = common::run(model);
    let (total, work) = (common::col(&r, "energy.total"), common::col(&r, "energy.input_work"));
    let drift = total.iter().fold(0.0f64, |m, v| m.max((v - total[0]).abs()));
    let in_play = work.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    eprintln!(
        "sudden pressure: energy balance kept to {:.1e} of the {in_play:.3e} J of work done",
        drift / in_play
    );
    assert!(in_play > 0.0 && drift < 1e-3 * in_play, "{drift} of {in_play}");
}
