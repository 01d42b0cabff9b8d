//! Point contact of a free link end with a rigid obstacle (`[[obstacles]]`, `touches`) in
//! statics: a cantilever pressed onto a flat below its tip and against a peg. In contact the end
//! is held on the surface and free along it (frictionless), so the same link with its end on a
//! pinned slider along the surface's tangent there is the same equilibrium; apart, it is the
//! free cantilever. At small deflection the flat's force is `P − 3 EI δ / L³`.

use gmsm_mechanism::results::StaticResult;
use gmsm_mechanism::scene::from_toml;
use gmsm_mechanism::statics::solve_static;

/// `EI` of the leaf: E 1e7 Pa, I 1e-9 m⁴; L = 1 m.
pub(crate) const EI: f64 = 0.01;

pub(crate) fn solve(text: &str) -> StaticResult {
    let model = from_toml(text, "<contact>").unwrap_or_else(|e| panic!("{e}"));
    solve_static(&model).unwrap_or_else(|e| panic!("{e}"))
}

/// A clamped leaf along x; `tip` is the tip joint's kind and keys (a free end with its force,
/// touching an obstacle or not, or a slider), `obstacles` the obstacle tables.
pub(crate) fn leaf(tip: &str, obstacles: &str) -> String {
    format!(
        r#"
[scene]
name = "leaf"
[analysis]
kind = "static"
subintervals = 4
[materials.m]
E = 1e7
rho = 1000.0
[sections.s]
A = 1e-4
I = 1e-9
[[links]]
name = "leaf"
length = 1.0
material = "m"
section = "s"
start = [0.0, 0.0]
{obstacles}
[[joints]]
name = "root"
kind = "ground"
ends = ["leaf.start"]
rotation = "clamped"
[[joints]]
name = "tip"
ends = ["leaf.end"]
{tip}
[[probes]]
name = "tip"
at = "leaf.end"
quantities = ["x", "y", "psi"]
"#
    )
}

/// A free tip pushed by `[fx, fy]`, touching `obstacle` when given.
pub(crate) fn free_tip(force: [f64; 2], obstacle: Option<&str>) -> String {
    let touches = obstacle.map_or(String::new(), |o| format!("\ntouches = \"{o}\""));
    format!("kind = \"free\"\nforce = [{}, {}]{touches}", force[0], force[1])
}

pub(crate) fn floor(y: f64) -> String {
    format!("[[obstacles]]\nname = \"floor\"\nkind = \"line\"\npoint = [0.0, {y}]\nnormal = [0.0, 1.0]")
}

fn tip(r: &StaticResult) -> [f64; 3] {
    [r.probe("tip.x").unwrap(), r.probe("tip.y").unwrap(), r.probe("tip.psi").unwrap()]
}

fn apart(a: [f64; 3], b: [f64; 3]) -> f64 {
    (0..3).map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max)
}

#[test]
fn a_tip_pressed_onto_a_flat_is_the_tip_on_a_slider_along_it_and_apart_the_free_cantilever() {
    let (p, gap) = (0.005, 0.05);
    let on_floor = solve(&leaf(&free_tip([0.0, -p], Some("floor")), &floor(-gap)));
    // The guide along the flat takes the net of the push and the flat's force.
    let slider = format!("kind = \"slider\"\naxis = [1.0, 0.0]\nat = [0.0, {}]", -gap);
    let on_slider = solve(&leaf(&slider, ""));
    let c = &on_floor.contacts[0];
    eprintln!(
        "floor: touching {}, gap {:.2e}, force {:.9e} N, tip ({:.9}, {:.9})",
        c.touching, c.gap, c.force, c.point[0], c.point[1]
    );
    assert!(c.touching && c.gap.abs() <= 1e-12 && c.force > 0.0);
    assert!((tip(&on_floor)[1] + gap).abs() <= 1e-12);
    eprintln!("against the slider: tip {:.2e} m", apart(tip(&on_floor), tip(&on_slider)));
    assert!(apart(tip(&on_floor), tip(&on_slider)) <= 1e-9);
    assert!((on_slider.reactions[1].force[1] - (c.force - p)).abs() <= 1e-9 * p);
    // Small deflection: P − 3 EI δ / L³, to the square of the slope.
    let linear = p - 3.0 * EI * gap;
    eprintln!("flat's force {:.6e} N, linear theory {linear:.6e} N", c.force);
    assert!((c.force - linear).abs() <= 0.01 * linear);
    // The forces balance: the root carries the tip force less the flat's.
    assert!((on_floor.reactions[0].force[1] - (p - c.force)).abs() <= 1e-12);
    // Apart: a lighter push leaves the free cantilever.
    let light = solve(&leaf(&free_tip([0.0, -0.001], Some("floor")), &floor(-gap)));
    let free = solve(&leaf(&free_tip([0.0, -0.001], None), ""));
    assert!(!light.contacts[0].touching && light.contacts[0].force == 0.0);
    assert!(apart(tip(&light), tip(&free)) <= 1e-10, "{:e}", apart(tip(&light), tip(&free)));
    assert!((light.contacts[0].gap - (tip(&free)[1] + gap)).abs() <= 1e-10);
}

#[test]
fn a_tip_pushed_against_a_peg_is_the_tip_on_a_slider_along_the_pegs_tangent_there() {
    // A peg of radius 0.1 m below the tip's path: the leaf bends down onto its top.
    let peg = |x: f64| {
        format!("[[obstacles]]\nname = \"peg\"\nkind = \"circle\"\ncenter = [{x}, -0.2]\nradius = 0.1")
    };
    let r = solve(&leaf(&free_tip([0.0, -0.05], Some("peg")), &peg(1.0)));
    let c = &r.contacts[0];
    let (cx, cy) = (1.0, -0.2);
    let n = [(c.point[0] - cx) / 0.1, (c.point[1] - cy) / 0.1];
    eprintln!(
        "peg: touching {}, at ({:.9}, {:.9}), force {:.6e} N, normal ({:.6}, {:.6})",
        c.touching, c.point[0], c.point[1], c.force, n[0], n[1]
    );
    assert!(c.touching && c.force > 0.0);
    assert!(((c.point[0] - cx).hypot(c.point[1] - cy) - 0.1).abs() <= 1e-12);
    // A frictionless guide along the tangent through the contact point holds the same shape.
    let slider =
        format!("kind = \"slider\"\naxis = [{}, {}]\nat = [{}, {}]", -n[1], n[0], c.point[0], c.point[1]);
    // The push, less its part the guide takes, along the guide: zero normal to the peg.
    let along = 0.05 * n[0];
    let on_slider = solve(&leaf(&format!("{slider}\nforce = {}", -along), ""));
    eprintln!("against the slider: tip {:.2e} m", apart(tip(&r), tip(&on_slider)));
    assert!(apart(tip(&r), tip(&on_slider)) <= 1e-9);
    assert_eq!(c.penetration, 0.0);
    // Nearer the root the peg is in the leaf's way: the tip rests on it, the leaf crosses it
    // before (only the end's contact is modelled), and the result says how deep.
    let crossed = solve(&leaf(&free_tip([0.0, -0.02], Some("peg")), &peg(0.9)));
    eprintln!("peg nearer: the leaf reaches {:.3e} m into it", crossed.contacts[0].penetration);
    assert!(crossed.contacts[0].touching && crossed.contacts[0].penetration > 0.03);
}

#[test]
fn a_pinned_bar_that_only_the_flat_holds_rests_on_it() {
    // A stiff leaf on a free pin: nothing but the flat holds its rotation, so the solve from the
    // straight shape is singular and the contact is tried closed.
    let text = leaf(&free_tip([0.0, -0.01], Some("floor")), &floor(-0.1))
        .replace("rotation = \"clamped\"", "rotation = \"free\"");
    let r = solve(&text);
    let c = &r.contacts[0];
    eprintln!("pinned bar: touching {}, force {:.9e} N", c.touching, c.force);
    assert!(c.touching);
    // Moments about the pin: the tip force and the flat's act at the same point, normal to x.
    assert!((c.force - 0.01).abs() <= 1e-9 * 0.01, "{}", c.force);
}

#[test]
fn obstacles_and_touches_that_cannot_hold_are_refused_by_name() {
    let good = || leaf(&free_tip([0.0, -0.005], Some("floor")), &floor(-0.05));
    let cases = [
        (good().replace("touches = \"floor\"", "touches = \"wall\""), "touches", "no obstacle \"wall\""),
        (leaf(&free_tip([0.0, -0.005], Some("floor")), &floor(0.05)), "touches", "inside obstacle"),
        (good().replace("normal = [0.0, 1.0]", "normal = [0.0, 0.0]"), "normal", "non-zero"),
        (
            good().replace("normal = [0.0, 1.0]", "normal = [0.0, 1.0]\nradius = 1.0"),
            "radius",
            "has no radius",
        ),
        (good().replace("kind = \"line\"", "kind = \"box\""), "kind", "unknown obstacle kind"),
        (
            good().replace(
                "kind = \"line\"\npoint = [0.0, -0.05]\nnormal = [0.0, 1.0]",
                "kind = \"circle\"\ncenter = [0.0, -1.0]\nradius = -0.1",
            ),
            "radius",
            "positive",
        ),
        (
            good()
                .replace("kind = \"static\"", "kind = \"dynamic\"\nt_end = 0.1\ndt = 0.01")
                .replace("normal = [0.0, 1.0]", "normal = [0.0, 1.0]\nfriction = 0.3"),
            "touches",
            "friction acts in statics",
        ),
        (
            good().replace("touches = \"floor\"", "touches = \"floor\"\nrestitution = 1.5"),
            "restitution",
            "between 0",
        ),
        (good() + "\n[[initial.hold]]\nat = \"leaf.end\"\ndy = -0.01\n", "hold", "touches obstacle"),
    ];
    for (text, field, wanted) in cases {
        let e = from_toml(&text, "scene.toml").map(|m| solve_static(&m).map(|_| ()));
        let e = match e {
            Err(e) => e.to_string(),
            Ok(Err(e)) => e.to_string(),
            Ok(Ok(())) => panic!("accepted: {wanted}"),
        };
        eprintln!("{e}");
        assert!(e.contains(wanted) && (e.contains(field) || field == "hold"), "{e}");
    }
}
