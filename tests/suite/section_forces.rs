//! Section forces in the link frame (`axial`, `shear`, `moment`, `stress*`): along a cantilever
//! bent far by a tip force and moment, against the statics of the part beyond each point, done
//! by hand from the deformed shape; the outer-fibre stress against `N/A ∓ M c/I`.

use crate::common::OneLink;

/// Steel strip 20 x 2 mm.
const E: f64 = 200e9;
const B: f64 = 0.02;
const T: f64 = 0.002;

fn scene(extra_probes: &str) -> String {
    let ei = crate::common::rectangle_ei(E, B, T);
    let (l, f) = (0.5, ei / 0.25);
    OneLink {
        name: "section_forces",
        analysis: "kind = \"static\"\nsubintervals = 4\nstep = 0.005".into(),
        material: (E, 7850.0),
        section: ("strip", format!("rectangle = {{ b = {B}, t = {T} }}")),
        link: ("beam", l),
        link_keys: "angle_deg = 30.0\naxial = true".into(),
        tip_keys: format!("force = [{}, {}]\nmoment = {}", 0.7 * f, -1.5 * f, 0.2 * f * l),
        tables: format!(
            r#"[[probes]]
name = "tip"
at = "beam.end"
quantities = ["x", "y", "axial", "shear", "moment"]
{extra_probes}"#
        ),
        ..Default::default()
    }
    .toml()
}

#[test]
fn section_forces_along_a_bent_cantilever_balance_the_load_beyond_each_point() {
    let mut probes = String::new();
    let us = [0.0, 0.3, 0.55, 0.9];
    for (k, u) in us.iter().enumerate() {
        probes += &format!(
            "[[probes]]\nname = \"p{k}\"\nat = {{ link = \"beam\", u = {u} }}\nquantities = [\"x\", \"y\", \"psi\", \"axial\", \"shear\", \"moment\", \"stress_left\", \"stress_right\", \"stress\"]\n"
        );
    }
    let text = scene(&probes);
    let model = gmsm_mechanism::scene::from_toml(&text, "<section>").unwrap_or_else(|e| panic!("{e}"));
    let r = gmsm_mechanism::statics::solve_static(&model).unwrap_or_else(|e| panic!("{e}"));
    let get = |name: &str| r.probes.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("{name}")).1;
    let ei = crate::common::rectangle_ei(E, B, T);
    let (fx, fy, m) = (0.7 * ei / 0.25, -1.5 * ei / 0.25, 0.2 * ei / 0.25 * 0.5);
    let (xt, yt) = (get("tip.x"), get("tip.y"));
    let (area, inertia) = (B * T, B * T.powi(3) / 12.0);
    for k in 0..us.len() {
        let p = |q: &str| get(&format!("p{k}.{q}"));
        let (s, c) = p("psi").sin_cos();
        // The part beyond the point carries the tip load: force F, moment M + (r_tip - r) x F.
        let axial = fx * c + fy * s;
        let shear = fy * c - fx * s;
        let moment = m + (xt - p("x")) * fy - (yt - p("y")) * fx;
        let (left, right) =
            (axial / area - moment * T / 2.0 / inertia, axial / area + moment * T / 2.0 / inertia);
        eprintln!(
            "u = {}: N {:.9e} vs {axial:.9e}, Q {:.9e} vs {shear:.9e}, M {:.9e} vs {moment:.9e}, stress {:.6e} / {:.6e} Pa",
            us[k],
            p("axial"),
            p("shear"),
            p("moment"),
            p("stress_left"),
            p("stress_right")
        );
        let scale = fx.hypot(fy);
        assert!((p("axial") - axial).abs() < 1e-9 * scale);
        assert!((p("shear") - shear).abs() < 1e-9 * scale);
        assert!((p("moment") - moment).abs() < 1e-9 * scale * 0.5);
        let sigma = |v: f64| v / (scale * 0.5 * T / 2.0 / inertia);
        assert!(sigma(p("stress_left") - left).abs() < 1e-8 && sigma(p("stress_right") - right).abs() < 1e-8);
        assert_eq!(p("stress"), p("stress_left").abs().max(p("stress_right").abs()));
    }
    // At the free end the section forces are the applied load; the tip is far from its
    // unloaded place (0.5 m at 30 degrees): a large deflection.
    assert!((get("tip.moment") - m).abs() < 1e-9 * m);
    let moved = (xt - 0.5 * 30f64.to_radians().cos()).hypot(yt - 0.5 * 30f64.to_radians().sin());
    eprintln!("tip moved {moved:.3} m");
    assert!(moved > 0.15, "{moved}");
}

#[test]
fn stress_needs_an_outer_fibre() {
    let text = scene("[[probes]]\nname = \"s\"\nat = \"beam.start\"\nquantities = [\"stress\"]\n")
        .replace(&format!("rectangle = {{ b = {B}, t = {T} }}"), "A = 4e-5\nI = 1.3e-11");
    let e = gmsm_mechanism::scene::from_toml(&text, "bad.toml").expect_err("no fibre").to_string();
    for part in ["probes[1] \"s\"", "quantities[0]", "outer fibre"] {
        assert!(e.contains(part), "{e:?} should mention {part:?}");
    }
    let with_c = text.replace("I = 1.3e-11", "I = 1.3e-11\nc = 0.001");
    assert!(gmsm_mechanism::scene::from_toml(&with_c, "ok.toml").is_ok());
    let both = scene("").replace(
        &format!("rectangle = {{ b = {B}, t = {T} }}"),
        &format!("rectangle = {{ b = {B}, t = {T} }}\nc = 0.001"),
    );
    let e = gmsm_mechanism::scene::from_toml(&both, "bad.toml").expect_err("c on a rectangle").to_string();
    assert!(e.contains("sections.strip") && e.contains("t/2"), "{e}");
}
