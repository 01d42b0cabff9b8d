//! Distributed dead loads along links (`load`, `load_end`, N/m): a uniform load on a cantilever
//! against `q L⁴ / 8EI` in the linear limit, a linearly varying one against its closed form, and
//! a load of `ρA g` per length against gravity itself.

mod common;

/// A steel strip cantilever 0.5 m x 20 x 2 mm along +x, with `extra` keys on its link, static.
fn cantilever(extra: &str) -> String {
    format!(
        r#"
[scene]
name = "loaded_cantilever"
[analysis]
kind = "static"
subintervals = 2
[materials.steel]
E = 200e9
rho = 7850.0
[sections.strip]
rectangle = {{ b = 0.02, t = 0.002 }}
[[links]]
name = "beam"
length = 0.5
material = "steel"
section = "strip"
start = [0.0, 0.0]
{extra}
[[joints]]
name = "root"
kind = "ground"
ends = ["beam.start"]
rotation = "clamped"
[[joints]]
name = "tip"
kind = "free"
ends = ["beam.end"]
[[probes]]
name = "tip"
at = "beam.end"
quantities = ["dy", "psi"]
"#
    )
}

fn tip(text: &str) -> (f64, f64, f64) {
    let model = gmsm_mechanism::scene::from_toml(text, "<load>").unwrap_or_else(|e| panic!("{e}"));
    let r = gmsm_mechanism::statics::solve_static(&model).unwrap_or_else(|e| panic!("{e}"));
    let get = |name: &str| r.probes.iter().find(|(n, _)| n == name).unwrap().1;
    (get("tip.dy"), get("tip.psi"), r.strain_energy)
}

#[test]
fn a_uniform_load_bends_a_cantilever_by_q_l4_over_8_ei_in_the_linear_limit() {
    let (ei, l) = (200e9 * 0.02 * 0.002f64.powi(3) / 12.0, 0.5f64);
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
    let (ei, l) = (200e9 * 0.02 * 0.002f64.powi(3) / 12.0, 0.5f64);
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
