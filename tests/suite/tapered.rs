//! Tapered links (`section_end`: a rectangle section varying linearly in width and thickness):
//! a cantilever tapered in width against the closed-form deflection of a linearly varying
//! `I(x)`, one tapered in thickness against the unit-load integral by quadrature, the stress
//! along it against `N/A - M c / I` of the local section, and the energy balance of a tapered
//! pendulum swinging under gravity.

use crate::common;

const E: f64 = 200e9;
const L: f64 = 0.5;

fn cantilever(root: (f64, f64), tip: (f64, f64), load: &str) -> String {
    format!(
        r#"
[scene]
name = "tapered"
[analysis]
kind = "static"
subintervals = 4
step = 0.0025
[materials.steel]
E = {E}
rho = 7850.0
[sections.root]
rectangle = {{ b = {}, t = {} }}
[sections.tip]
rectangle = {{ b = {}, t = {} }}
[[links]]
name = "beam"
length = {L}
material = "steel"
section = "root"
section_end = "tip"
start = [0.0, 0.0]
[[joints]]
name = "root"
kind = "ground"
ends = ["beam.start"]
rotation = "clamped"
[[joints]]
name = "tip"
kind = "free"
ends = ["beam.end"]
{load}
[[probes]]
name = "tip"
at = "beam.end"
quantities = ["dy"]
[[probes]]
name = "near_tip"
at = {{ link = "beam", u = 0.9 }}
quantities = ["moment", "axial", "stress_left"]
"#,
        root.0, root.1, tip.0, tip.1
    )
}

/// The odd part of the tip deflection under a tip force `p` (linear response).
fn deflection(root: (f64, f64), tip: (f64, f64), p: f64) -> f64 {
    let at = |s: f64| {
        let text = cantilever(root, tip, &format!("force = [0.0, {}]", s * p));
        let m = gmsm_mechanism::scene::from_toml(&text, "<taper>").unwrap_or_else(|e| panic!("{e}"));
        gmsm_mechanism::statics::solve_static(&m).unwrap_or_else(|e| panic!("{e}")).probe("tip.dy").unwrap()
    };
    0.5 * (at(1.0) - at(-1.0))
}

#[test]
fn a_cantilever_tapered_in_width_deflects_as_the_closed_form() {
    // b from 20 mm to 10 mm: I(x) = I0 (1 - k x), k = (1 - 1/2)/L.
    let (root, tip): ((f64, f64), (f64, f64)) = ((0.02, 0.002), (0.01, 0.002));
    let i0 = root.0 * root.1.powi(3) / 12.0;
    let p = 1e-4 * E * i0 / (L * L);
    let k = 0.5 / L;
    let a = k * L - 1.0;
    // delta = P/(E I0) ∫ (L - x)^2 / (1 - k x) dx, in closed form.
    let integral =
        (a * a * (1.0 / (1.0 - k * L)).ln() + 2.0 * a * k * L + 0.5 * (1.0 - (1.0 - k * L).powi(2)))
            / k.powi(3);
    let exact = p * integral / (E * i0);
    let got = deflection(root, tip, p);
    eprintln!(
        "width taper 2:1: tip {got:.10e} m vs closed form {exact:.10e} m ({:.1e}); uniform would be {:.10e}",
        got / exact - 1.0,
        p * L.powi(3) / (3.0 * E * i0)
    );
    assert!((got / exact - 1.0).abs() < 1e-8);
}

#[test]
fn a_cantilever_tapered_in_thickness_deflects_as_the_unit_load_integral() {
    // t from 2 mm to 1.2 mm: I(x) ∝ t(x)^3.
    let (root, tip): ((f64, f64), (f64, f64)) = ((0.02, 0.002), (0.02, 0.0012));
    let i = |x: f64| root.0 * (root.1 + (tip.1 - root.1) * x / L).powi(3) / 12.0;
    let p = 1e-4 * E * i(0.0) / (L * L);
    let n = 20000;
    let h = L / n as f64;
    let f = |x: f64| p * (L - x).powi(2) / (E * i(x));
    let exact = h / 3.0
        * (0..=n)
            .map(|k| {
                let w = if k == 0 || k == n {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                w * f(k as f64 * h)
            })
            .sum::<f64>();
    let got = deflection(root, tip, p);
    eprintln!(
        "thickness taper 2 -> 1.2 mm: tip {got:.10e} m vs quadrature {exact:.10e} m ({:.1e})",
        got / exact - 1.0
    );
    assert!((got / exact - 1.0).abs() < 1e-8);
}

#[test]
fn the_stress_along_a_tapered_link_is_that_of_its_local_section() {
    let (root, tip) = ((0.02, 0.002), (0.01, 0.001));
    let text = cantilever(root, tip, "force = [0.0, -1.0]");
    let m = gmsm_mechanism::scene::from_toml(&text, "<taper>").unwrap();
    let r = gmsm_mechanism::statics::solve_static(&m).unwrap();
    // At u = 0.9: b = 11 mm, t = 1.1 mm.
    let (b, t): (f64, f64) = (0.011, 0.0011);
    let moment = r.probe("near_tip.moment").unwrap();
    let axial = r.probe("near_tip.axial").unwrap();
    let expected = axial / (b * t) - moment * (t / 2.0) / (b * t.powi(3) / 12.0);
    let got = r.probe("near_tip.stress_left").unwrap();
    eprintln!(
        "stress at u = 0.9: {got:.9e} Pa vs N/A - M c/I of its section {expected:.9e} Pa (M = {moment:.6e} N m)"
    );
    assert!((got / expected - 1.0).abs() < 1e-12);
    let shape = r.shapes.iter().find(|s| s.link == "beam").unwrap();
    let last = shape.stress.len() - 1;
    // At the free tip no moment: the stress is the axial force over the tip's own area.
    let tip_stress = shape.axial[last].abs() / (0.01 * 0.001);
    assert!((shape.stress[last] - tip_stress).abs() < 1e-9 * tip_stress.max(1.0));
}

#[test]
fn a_tapered_pendulum_keeps_its_energy_balance() {
    let text = gmsm_mechanism::builtin::text("flexible_pendulum").unwrap();
    let tapered =
        text.replacen("[[links]]", "[sections.narrow]\nrectangle = { b = 0.01, t = 0.0015 }\n\n[[links]]", 1);
    let tapered = tapered.replacen("section = \"strip\"", "section = \"strip\"\nsection_end = \"narrow\"", 1);
    assert_ne!(tapered, text);
    let mut m = gmsm_mechanism::scene::from_toml(&tapered, "<pendulum>").unwrap_or_else(|e| panic!("{e}"));
    m.analysis.t_end = 1.0;

    let r = common::run(m);
    let total = common::col(&r, "energy.total");
    let potential = common::col(&r, "energy.potential");
    let in_play = potential.iter().fold(0.0f64, |a, v| a.max((v - potential[0]).abs()));
    let drift = total.iter().fold(0.0f64, |a, v| a.max((v - total[0]).abs()));
    // The uniform pendulum keeps it to 2.8e-4 over the same second; both fall 4x at dt/2 (the
    // integrator's error, not the taper's terms).
    eprintln!(
        "tapered pendulum: energy balance kept to {:.1e} of the {in_play:.3e} J in play",
        drift / in_play
    );
    assert!(drift < 1e-3 * in_play, "{drift} of {in_play}");
}

#[test]
fn taper_mistakes_are_located() {
    let base = cantilever((0.02, 0.002), (0.01, 0.002), "");
    for (from, to, parts) in [
        (
            "section_end = \"tip\"",
            "section_end = \"tap\"",
            &["links[0] \"beam\"", "section_end", "unknown section \"tap\""][..],
        ),
        (
            "rectangle = { b = 0.01, t = 0.002 }",
            "A = 2e-5\nI = 1e-12",
            &["section_end", "rectangles", "\"tip\""],
        ),
        ("start = [0.0, 0.0]", "start = [0.0, 0.0]\naxial = true", &["section_end", "stretch"]),
    ] {
        let text = base.replace(from, to);
        assert_ne!(text, base, "{from}");
        let e = gmsm_mechanism::scene::from_toml(&text, "bad.toml").expect_err(to).to_string();
        for p in parts {
            assert!(e.contains(p), "{e:?} should mention {p:?}");
        }
    }
}
