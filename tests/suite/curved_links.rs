//! Initially curved links (`radius`, `arc_angle`, `curvature`, `curvature_table`): an arc under an
//! end moment stays an arc with its curvature changed by `M/EI` (exact); a quarter circle under a
//! small tip load moves as Castigliano's theorem says in both directions; under a large one the
//! tip converges at 4th order in the RK4 step; the shapes given as a table and a polynomial agree
//! with the arc.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::common::{OneLink, STEEL_STRIP_EI as EI};

/// A cantilever from the origin along +x, curving left with `shape` keys, a tip `load` (free
/// joint keys), static with RK4 step `step`.
fn curved(length: f64, shape: &str, load: &str, step: f64) -> String {
    OneLink {
        name: "curved_cantilever",
        analysis: format!("kind = \"static\"\nsubintervals = 2\nstep = {step}"),
        link: ("beam", length),
        link_keys: shape.into(),
        tip_keys: load.into(),
        tables: r#"[[probes]]
name = "tip"
at = "beam.end"
quantities = ["x", "y", "psi", "dx", "dy", "h", "nu", "moment"]
[[probes]]
name = "mid"
at = { link = "beam", u = 0.5 }
quantities = ["x", "y", "moment"]"#
            .into(),
        ..Default::default()
    }
    .toml()
}

/// Probe values of a static solve by name.
fn solve(text: &str) -> impl Fn(&str) -> f64 + use<> {
    let model = gmsm_mechanism::scene::from_toml(text, "<curved>").unwrap_or_else(|e| panic!("{e}"));
    let r = gmsm_mechanism::statics::solve_static(&model).unwrap_or_else(|e| panic!("{e}"));
    move |name: &str| r.probes.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("{name}")).1
}

#[test]
fn an_arc_under_an_end_moment_stays_an_arc_with_its_curvature_changed_by_m_over_ei() {
    let r = 0.2;
    let l = FRAC_PI_2 * r;
    // M/EI = 2/R: the quarter circle closes to three quarters.
    let m = 2.0 * EI / r;
    let get = solve(&curved(l, &format!("radius = {r}"), &format!("moment = {m}"), 0.002));
    let k = 1.0 / r + m / EI;
    let (x, y) = ((k * l).sin() / k, (1.0 - (k * l).cos()) / k);
    let (dx, dy) = (get("tip.x") - x, get("tip.y") - y);
    eprintln!(
        "arc + end moment: tip ({:.12}, {:.12}) vs exact ({x:.12}, {y:.12}): off {:.1e} m; psi {:.12} vs {:.12}; mid moment {:.6e} vs {m:.6e}",
        get("tip.x"),
        get("tip.y"),
        dx.hypot(dy),
        get("tip.psi"),
        k * l,
        get("mid.moment")
    );
    assert!(dx.hypot(dy) < 1e-10 * l, "{dx} {dy}");
    assert!((get("tip.psi") - k * l).abs() < 1e-10);
    assert!((get("mid.moment") / m - 1.0).abs() < 1e-10);
    assert!(get("tip.h").abs() < 1e-9 * m / l && get("tip.nu").abs() < 1e-9 * m / l);
    // Unloaded, the link keeps its quarter circle: the tip at (R, R), pointing along +y.
    // (its unstressed geometry is exact; the march's positions carry RK4's error, 1e-13 here).
    let rest = solve(&curved(l, "arc_angle_deg = 90.0", "", 0.002));
    eprintln!(
        "unloaded quarter circle: tip off (R, R) by ({:.1e}, {:.1e}) m",
        rest("tip.x") - r,
        rest("tip.y") - r
    );
    assert!((rest("tip.x") - r).abs() < 1e-12 && (rest("tip.y") - r).abs() < 1e-12);
    assert!((rest("tip.psi") - FRAC_PI_2).abs() < 1e-14 && rest("tip.dx").abs() < 1e-12);
}

/// Tip displacement of a quarter circle of radius `r` (clamped at the origin along +x, centre at
/// (0, r)) under a tip force `(px, py)`, from Castigliano's theorem with bending alone:
/// `M(φ) = r (1 − sin φ) P_y − r cos φ P_x`.
fn castigliano(r: f64, px: f64, py: f64) -> (f64, f64) {
    let c = r.powi(3) / EI;
    (c * (PI / 4.0 * px - 0.5 * py), c * (-0.5 * px + (0.75 * PI - 2.0) * py))
}

#[test]
fn a_quarter_circle_under_a_small_tip_load_moves_as_castigliano_says() {
    let r = 0.2;
    let l = FRAC_PI_2 * r;
    // P R^2 / EI = 1e-4; the mean of +P and -P cancels the deflection's quadratic part.
    let p = 1e-4 * EI / (r * r);
    for (px, py) in [(p, 0.0), (0.0, p), (0.6 * p, -0.8 * p)] {
        let tip = |s: f64| {
            let get = solve(&curved(
                l,
                &format!("radius = {r}"),
                &format!("force = [{}, {}]", s * px, s * py),
                0.005,
            ));
            (get("tip.dx"), get("tip.dy"))
        };
        let ((ax, ay), (bx, by)) = (tip(1.0), tip(-1.0));
        let (dx, dy) = (0.5 * (ax - bx), 0.5 * (ay - by));
        let (ex, ey) = castigliano(r, px, py);
        let off = (dx - ex).hypot(dy - ey) / ex.hypot(ey);
        eprintln!(
            "quarter circle, P = ({px:.4e}, {py:.4e}) N: tip ({dx:.9e}, {dy:.9e}) vs Castigliano ({ex:.9e}, {ey:.9e}): {off:.1e}"
        );
        assert!(off < 1e-7, "{off}");
    }
}

#[test]
fn a_stretching_quarter_circle_adds_the_axial_compliance_castigliano_says() {
    // Axial energy N^2/2EA with N = P_x cos(phi) + P_y sin(phi) adds
    // R/EA (pi/4 P_x + P_y/2, P_x/2 + pi/4 P_y) to the bending deflection.
    let (r, ea) = (0.2, 200e9 * 0.02 * 0.002);
    let l = FRAC_PI_2 * r;
    let p = 1e-4 * EI / (r * r);
    for (px, py) in [(p, 0.0), (0.0, p)] {
        let tip = |s: f64| {
            let get = solve(&curved(
                l,
                &format!("radius = {r}\naxial = true"),
                &format!("force = [{}, {}]", s * px, s * py),
                0.005,
            ));
            (get("tip.dx"), get("tip.dy"))
        };
        let ((ax, ay), (bx, by)) = (tip(1.0), tip(-1.0));
        let (dx, dy) = (0.5 * (ax - bx), 0.5 * (ay - by));
        let (bx, by) = castigliano(r, px, py);
        let (ex, ey) = (bx + r / ea * (PI / 4.0 * px + 0.5 * py), by + r / ea * (0.5 * px + PI / 4.0 * py));
        let off = (dx - ex).hypot(dy - ey) / ex.hypot(ey);
        let axial = (ex - bx).hypot(ey - by) / ex.hypot(ey);
        eprintln!(
            "stretching quarter circle, P = ({px:.3e}, {py:.3e}): off Castigliano with axial energy by {off:.1e} (the axial part is {axial:.1e})"
        );
        assert!(off < 1e-7 && axial > 1e-6, "{off}");
    }
}

#[test]
fn a_quarter_circle_under_a_large_tip_load_converges_at_fourth_order_in_the_step() {
    let r = 0.2;
    let l = FRAC_PI_2 * r;
    // P R^2 / EI = 2: the tip moves by about the radius.
    let p = 2.0 * EI / (r * r);
    let tip = |d: f64| {
        let get = solve(&curved(l, &format!("radius = {r}"), &format!("force = [{}, {}]", -p, -p), d));
        (get("tip.x"), get("tip.y"))
    };
    let steps = [1.0 / 8.0, 1.0 / 16.0, 1.0 / 32.0, 1.0 / 64.0];
    let reference = tip(1.0 / 512.0);
    let errors: Vec<f64> =
        steps.iter().map(|&d| (tip(d).0 - reference.0).hypot(tip(d).1 - reference.1)).collect();
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    eprintln!("quarter circle at P R^2/EI = 2: tip {reference:?}; errors {errors:?}; orders {orders:.2?}");
    assert!((reference.0 - r).hypot(reference.1 - r) > 0.3 * r, "a large deflection");
    for o in &orders {
        assert!((3.7..4.4).contains(o), "order {o}");
    }
}

#[test]
fn an_arc_given_as_a_table_or_a_polynomial_bends_as_the_arc() {
    let r = 0.25;
    let l = 0.3;
    let load = format!("force = [{}, {}]", 0.3 * EI / (r * r), -0.5 * EI / (r * r));
    let arc = solve(&curved(l, &format!("radius = {r}"), &load, 0.01));
    let k = 1.0 / r;
    for shape in [
        format!("curvature = {k}"),
        format!("curvature = [{k}, 0.0, 0.0]"),
        format!("curvature_table = {{ u = [0.0, 0.3, 1.0], value = [{k}, {k}, {k}] }}"),
        format!("arc_angle = {}", l / r),
    ] {
        let other = solve(&curved(l, &shape, &load, 0.01));
        let off = (other("tip.x") - arc("tip.x")).hypot(other("tip.y") - arc("tip.y"));
        eprintln!("{shape}: tip off the arc's by {off:.1e} m");
        assert!(off < 1e-13, "{shape}: {off}");
    }
}

#[test]
fn a_curvature_that_varies_along_the_link_matches_a_fine_polygon_of_arcs() {
    // kappa0(u) = k0 (1 - u) + k1 u: the table of two points is the polynomial [k0, k1 - k0].
    let (l, k0, k1) = (0.3, 8.0, -4.0);
    let load = format!("force = [0.0, {}]", -0.5 * EI / (l * l));
    let poly = solve(&curved(l, &format!("curvature = [{k0}, {}]", k1 - k0), &load, 0.005));
    let table = solve(&curved(
        l,
        &format!("curvature_table = {{ u = [0.0, 1.0], value = [{k0}, {k1}] }}"),
        &load,
        0.005,
    ));
    let off = (poly("tip.x") - table("tip.x")).hypot(poly("tip.y") - table("tip.y"));
    eprintln!("linear curvature: polynomial vs table {off:.1e} m");
    assert!(off < 1e-12, "{off}");
}

#[test]
fn shape_mistakes_are_located() {
    for (shape, parts) in [
        ("radius = 0.0", &["links[0] \"beam\"", "radius", "non-zero"][..]),
        ("radius = 0.2\narc_angle = 1.0", &["arc_angle", "not several"]),
        ("curvature = [1.0, nan]", &["curvature[1]"]),
        ("curvature = []", &["curvature", "1 to 16"]),
        ("curvature_table = { u = [0.0, 0.5], value = [1.0, 1.0] }", &["curvature_table.u", "from 0 to 1"]),
        ("curvature_table = { u = [0.0, 1.0], value = [1.0] }", &["curvature_table", "same length"]),
        ("radius = 1e-9", &["radius", "turns the link"]),
        ("rigid = true\nmass = 1.0\nradius = 0.2", &["radius", "rigid link is straight"]),
    ] {
        let mut text = curved(0.3, shape, "", 0.01);
        if shape.contains("rigid") {
            text = text.replace("material = \"steel\"\nsection = \"strip\"\n", "");
        }
        let e = gmsm_mechanism::scene::from_toml(&text, "bad.toml").expect_err(shape).to_string();
        for p in parts {
            assert!(e.contains(p), "{e:?} should mention {p:?}");
        }
    }
}
