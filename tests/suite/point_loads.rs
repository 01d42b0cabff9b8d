//! Point loads inside links (`[[loads]]`): the internal force and moment step at `u`, a node of
//! the shooting grid. Against the same beam split into two welded links loaded at the weld (far
//! into the nonlinear range, statics and dynamics), the linear cantilever's closed forms, and
//! the step in the section forces read on either side.

use crate::common;

use common::{OneLink, STEEL_STRIP_EI as EI};

const L: f64 = 0.5;

fn header(kind: &str) -> String {
    format!(
        r#"
[scene]
name = "point_loaded"
[analysis]
{kind}
step = 0.002
[materials.steel]
E = 200e9
rho = 7850.0
[sections.strip]
rectangle = {{ b = 0.02, t = 0.002 }}
"#
    )
}

const TAIL: &str = r#"
[[probes]]
name = "tip"
at = "beam.end"
quantities = ["x", "y", "psi"]
"#;

/// One link with the load at `a` (a fraction of `L`).
fn one_link(kind: &str, a: f64, force: [f64; 2], moment: f64) -> String {
    OneLink {
        name: "point_loaded",
        analysis: format!("{kind}\nstep = 0.002"),
        link: ("beam", L),
        tables: format!(
            r#"[[loads]]
name = "press"
link = "beam"
u = {a}
force = [{}, {}]
moment = {moment}
[[probes]]
name = "below"
at = {{ link = "beam", u = {} }}
quantities = ["shear", "moment", "axial"]
[[probes]]
name = "above"
at = {{ link = "beam", u = {a} }}
quantities = ["shear", "moment", "axial"]
{TAIL}"#,
            force[0],
            force[1],
            a - 1e-7
        ),
        ..Default::default()
    }
    .toml()
}

/// The same beam as two links welded at `a L`, the load on the weld.
fn two_links(kind: &str, a: f64, force: [f64; 2], moment: f64) -> String {
    header(kind)
        + &format!(
            r#"
[[links]]
name = "root_part"
length = {}
material = "steel"
section = "strip"
start = [0.0, 0.0]
[[links]]
name = "beam"
length = {}
material = "steel"
section = "strip"
start = [{}, 0.0]
[[joints]]
name = "root"
kind = "ground"
ends = ["root_part.start"]
rotation = "clamped"
[[joints]]
name = "weld"
kind = "weld"
ends = ["root_part.end", "beam.start"]
force = [{}, {}]
moment = {moment}
[[joints]]
name = "tip"
kind = "free"
ends = ["beam.end"]
"#,
            a * L,
            (1.0 - a) * L,
            a * L,
            force[0],
            force[1]
        )
        + TAIL
}

fn statics(text: &str) -> (impl Fn(&str) -> f64 + use<>, f64) {
    let model = gmsm_mechanism::scene::from_toml(text, "<point>").unwrap_or_else(|e| panic!("{e}"));
    let r = gmsm_mechanism::statics::solve_static(&model).unwrap_or_else(|e| panic!("{e}"));
    let strain = r.strain_energy;
    (move |name: &str| r.probes.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("{name}")).1, strain)
}

#[test]
fn a_point_load_at_u_0_3_bends_the_beam_as_two_welded_links_loaded_at_the_weld() {
    // P L^2 / EI = 3 with a moment: the tip turns by about a radian.
    let p = 3.0 * EI / (L * L);
    let (force, moment) = ([0.3 * p, -p], -0.2 * p * L);
    let kind = "kind = \"static\"\nsubintervals = 10";
    let (one, e1) = statics(&one_link(kind, 0.3, force, moment));
    let (two, e2) = statics(&two_links(kind, 0.3, force, moment));
    let off = (one("tip.x") - two("tip.x")).hypot(one("tip.y") - two("tip.y"));
    eprintln!(
        "u = 0.3, P L^2/EI = 3: tip ({:.10}, {:.10}) psi {:.10} vs split ({:.10}, {:.10}) psi {:.10}: {off:.1e} m; strain {e1:.10e} vs {e2:.10e} J",
        one("tip.x"),
        one("tip.y"),
        one("tip.psi"),
        two("tip.x"),
        two("tip.y"),
        two("tip.psi")
    );
    assert!(off < 1e-10 * L, "{off}");
    assert!((one("tip.psi") - two("tip.psi")).abs() < 1e-10);
    assert!((e1 / e2 - 1.0).abs() < 1e-10, "{e1} {e2}");
    // Across the load the section forces step by it (read just below and at u).
    let (ds, dm) = (one("above.shear") - one("below.shear"), one("above.moment") - one("below.moment"));
    let dn = one("above.axial") - one("below.axial");
    // The step in the link frame: minus the load, -(F . t), -(F . n) and -M.
    eprintln!(
        "steps across the load: shear {ds:.6e}, axial {dn:.6e}, moment {dm:.6e} N m (M = {moment:.6e})"
    );
    assert!((dm + moment).abs() < 1e-4 * moment.abs(), "{dm}");
    assert!(((ds * ds + dn * dn).sqrt() - force[0].hypot(force[1])).abs() < 1e-5 * p);
}

#[test]
fn a_point_load_on_a_stretching_link_matches_the_welded_pair() {
    // The axial strain steps by the load's tangential part, which turns with the link: with a
    // large axial force (P_x = 30 EI/L^2, about 1e-4 strain) a step read in the wrong
    // direction would show at 1e-6 m (the stretch itself moves the tip 6e-6 m).
    let p = 3.0 * EI / (L * L);
    let (force, moment) = ([10.0 * p, -p], -0.2 * p * L);
    let kind = "kind = \"static\"\nsubintervals = 10";
    let stretching =
        |text: String| text.replace("section = \"strip\"\n", "section = \"strip\"\naxial = true\n");
    let (one, e1) = statics(&stretching(one_link(kind, 0.3, force, moment)));
    let (two, e2) = statics(&stretching(two_links(kind, 0.3, force, moment)));
    let (rigid, _) = statics(&one_link(kind, 0.3, force, moment));
    let off = (one("tip.x") - two("tip.x")).hypot(one("tip.y") - two("tip.y"));
    let stretch = (one("tip.x") - rigid("tip.x")).hypot(one("tip.y") - rigid("tip.y"));
    eprintln!(
        "stretching, u = 0.3: tip ({:.10}, {:.10}) vs split ({:.10}, {:.10}): {off:.1e} m (stretch moves it {stretch:.2e} m); strain {e1:.10e} vs {e2:.10e} J",
        one("tip.x"),
        one("tip.y"),
        two("tip.x"),
        two("tip.y")
    );
    assert!(stretch > 3e-6, "the stretch shows: {stretch}");
    assert!(off < 1e-10 * L, "{off}");
    assert!((one("tip.psi") - two("tip.psi")).abs() < 1e-10);
    // Simpson's rule on the two parts' grids: 1.2e-10 at step 0.002, falling as d^4.
    assert!((e1 / e2 - 1.0).abs() < 1e-9, "{e1} {e2}");
    // Below the load the axial force carries the load's tangential part as well.
    let dn = one("above.axial") - one("below.axial");
    let ds = one("above.shear") - one("below.shear");
    assert!(((ds * ds + dn * dn).sqrt() - force[0].hypot(force[1])).abs() < 1e-5 * p, "{ds} {dn}");
}

#[test]
fn small_point_loads_deflect_a_cantilever_as_the_linear_closed_forms() {
    let a = 0.4;
    let x = a * L;
    let kind = "kind = \"static\"\nsubintervals = 5";
    // A force P at x: tip deflection P x^2 (3L - x) / 6EI; a moment M at x: M x (2L - x) / 2EI.
    let p = 1e-5 * EI / (L * L);
    let m = 1e-5 * EI / L;
    let tip = |force: [f64; 2], moment: f64| {
        let get = |s: f64| statics(&one_link(kind, a, [s * force[0], s * force[1]], s * moment)).0("tip.y");
        // Antisymmetric part: the quadratic terms cancel.
        0.5 * (get(1.0) - get(-1.0))
    };
    let (by_force, by_moment) = (tip([0.0, -p], 0.0), tip([0.0, 0.0], m));
    let (exact_f, exact_m) = (-p * x * x * (3.0 * L - x) / (6.0 * EI), m * x * (2.0 * L - x) / (2.0 * EI));
    eprintln!("force at x = {x}: {by_force:.9e} vs {exact_f:.9e}; moment: {by_moment:.9e} vs {exact_m:.9e}");
    assert!((by_force / exact_f - 1.0).abs() < 1e-8);
    assert!((by_moment / exact_m - 1.0).abs() < 1e-8);
}

#[test]
fn a_point_load_in_a_dynamic_run_matches_the_welded_pair() {
    let p = 0.5 * EI / (L * L);
    let run = |text: &str| common::run(gmsm_mechanism::scene::from_toml(text, "<point>").unwrap());
    // The two grids differ (the pair's links are 0.15 and 0.35 m on the same step in u), so
    // the runs are apart by the space error: measured marched plain 1.4e-8 m at step 0.002,
    // 8.6e-10 at 0.001 and 6.5e-11 at 0.0005, falling as d^4; shifted (the default) 2.8e-8 and
    // 2.2e-9: these short steel links have λ d = 0.04, where the shifted march gains nothing
    // and measures up to twice the plain one's space error (docs/guides/accuracy.md).
    let apart_at = |step: &str, march: &str| {
        let kind = format!("t_end = 0.05\ndt = 0.0005\nsubintervals = 10\nmarch = \"{march}\"");
        let kind = kind.as_str();
        let on = |text: String| text.replace("step = 0.002", &format!("step = {step}"));
        let one = run(&on(one_link(kind, 0.3, [0.0, -p], 0.0)));
        let two = run(&on(two_links(kind, 0.3, [0.0, -p], 0.0)));
        let (y1, y2) = (common::col(&one, "tip.y"), common::col(&two, "tip.y"));
        let apart = y1.iter().zip(&y2).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let swing = y1.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let (e1, e2) = (common::col(&one, "energy.total"), common::col(&two, "energy.total"));
        let drift = |e: &[f64]| e.iter().fold(0.0f64, |m, v| m.max((v - e[0]).abs()));
        eprintln!(
            "dynamic, {march}, step {step}: tip y apart {apart:.1e} m of a {swing:.3e} m swing; energy total drift {:.1e} J (pair {:.1e} J)",
            drift(&e1),
            drift(&e2)
        );
        (apart, swing)
    };
    let ((coarse, swing), (fine, _)) = (apart_at("0.002", "plain"), apart_at("0.001", "plain"));
    assert!(coarse < 1e-6 * swing && fine < 1e-7 * swing, "{coarse} {fine}");
    assert!(coarse / fine > 8.0, "apart by the space error, falling as d^4: {coarse} -> {fine}");
    let ((s_coarse, _), (s_fine, _)) = (apart_at("0.002", "shifted"), apart_at("0.001", "shifted"));
    assert!(s_coarse < 3.0 * coarse && s_fine < 3.0 * fine, "shifted {s_coarse} {s_fine}");
    assert!(s_coarse / s_fine > 8.0, "shifted, falling as d^4: {s_coarse} -> {s_fine}");
}

#[test]
fn the_grid_puts_a_node_at_every_point_load() {
    // subintervals = 4 cannot hold u = 0.3: raised to 10.
    let model = gmsm_mechanism::scene::from_toml(
        &one_link("kind = \"static\"\nsubintervals = 4", 0.3, [0.0, -1.0], 0.0),
        "<n>",
    )
    .unwrap();
    assert_eq!(model.subintervals_fitting_loads(4), Ok(10));
    assert_eq!(model.subintervals_fitting_loads(20), Ok(20));
    let odd = gmsm_mechanism::scene::from_toml(
        &one_link("kind = \"static\"\nsubintervals = 4", 0.123456789, [0.0, -1.0], 0.0),
        "<n>",
    )
    .unwrap();
    let e = gmsm_mechanism::statics::solve_static(&odd).expect_err("no node").to_string();
    assert!(
        e.contains("u = 0.123456789") && e.contains("\"beam\"") && e.contains("small denominator"),
        "{e}"
    );
}

#[test]
fn point_load_mistakes_are_located() {
    let base = one_link("kind = \"static\"", 0.3, [0.0, -1.0], 0.0);
    for (from, to, parts) in [
        ("u = 0.3\n", "u = 1.0\n", &["loads[0] \"press\"", "u", "goes on the joint"][..]),
        ("u = 0.3\n", "u = nan\n", &["loads[0]", "u", "finite"]),
        // Found by the fuzzer: a load a hair from the end had no interior node.
        ("u = 0.3\n", "u = 5e-10\n", &["loads[0]", "u", "goes on the"]),
        ("link = \"beam\"\nu", "link = \"bean\"\nu", &["loads[0]", "link", "unknown link \"bean\""]),
        ("force = [0, -1]\nmoment = 0\n", "", &["loads[0]", "force", "or both"]),
        ("moment = 0\n", "moment = 1e300\n", &["loads[0]", "moment"]),
    ] {
        let text = base.replace(from, to);
        assert_ne!(text, base, "{from:?} not in the scene");
        let e = gmsm_mechanism::scene::from_toml(&text, "bad.toml").expect_err(to).to_string();
        for p in parts {
            assert!(e.contains(p), "{e:?} should mention {p:?}");
        }
    }
}

/// The shifted march breaks its predicted shape at a point load (the shear, and with stretch
/// `x'`, jump there): a point-loaded link converges in the step at fourth order. On this short,
/// stiff strip (`λ d ≈ 0.04`) it gains nothing on the plain march: measured 3.2e-8 and 2.1e-9 m
/// at d = 0.002 and 0.001 against the plain march's 1.6e-8 and 1.2e-9 (docs/guides/accuracy.md).
#[test]
fn a_point_load_in_a_shifted_run_converges_in_the_step() {
    let p = 0.5 * EI / (L * L);
    let text = |step: &str, march: &str| {
        let kind = format!("t_end = 0.05\ndt = 0.0005\nsubintervals = 10\nmarch = \"{march}\"");
        one_link(&kind, 0.3, [0.0, -p], 0.0).replace("step = 0.002", &format!("step = {step}"))
    };
    let tip = |step: &str, march: &str| {
        let r = common::run(gmsm_mechanism::scene::from_toml(&text(step, march), "<point>").unwrap());
        common::col(&r, "tip.y")
    };
    let reference = tip("0.00025", "plain");
    let error = |y: Vec<f64>| y.iter().zip(&reference).fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    let swing = reference.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let (coarse, fine) = (error(tip("0.002", "shifted")), error(tip("0.001", "shifted")));
    let plain = (error(tip("0.002", "plain")), error(tip("0.001", "plain")));
    eprintln!(
        "shifted: {coarse:.1e} -> {fine:.1e} m; plain {:.1e} -> {:.1e} m; swing {swing:.3e} m",
        plain.0, plain.1
    );
    assert!(coarse < 1e-5 * swing && fine < 1e-6 * swing, "{coarse} {fine}");
    assert!(coarse / fine > 8.0, "{coarse} -> {fine}");
}
