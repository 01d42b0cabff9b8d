//! Contact along a link's length: a heavy strip lifted off a rigid floor by one end. The part
//! near the free end lies flat on the floor; the free part between the lifted end and the
//! lift-off point is a beam with `y = y' = y'' = 0` at the lift-off (tangent, and no moment
//! where it meets the flat) and the concentrated reaction there.
//!
//! At small deflection `EI y'''' = −q` on the free length `a`, with `y(0) = h` and, lifted by
//! a clamp, `y'(0) = 0`; by a pin, `y''(0) = 0`. With the three lift-off conditions the
//! polynomial `y = q (a − x)² (…)/EI` fits only at
//!
//! - clamped: `a⁴ = 72 EI h / q`: from `y = (a − x)² (c₂ + c₃ (a − x) + c₄ (a − x)²)`, where
//!   `c₄ = −q/24EI` and the lift-off's `y'' = 0` removes `c₂`; `y'(0) = 0` gives
//!   `c₃ = −4 c₄ a/3`, and `y(0) = h` then `h = a⁴ q / 72 EI`;
//! - pinned: `a⁴ = 24 EI h / q`: `y''(0) = 0` gives `6 c₃ a + 12 c₄ a² = 0`, `c₃ = −2 c₄ a`,
//!   and `h = −c₄ a⁴ = q a⁴ / 24 EI`.
//!
//! At large deflection the reference is the test's own shooting of the elastica back from the
//! lift-off to the lifted end (its length and the reaction there the two unknowns).

use gmsm_mechanism::results::{ContactState, StaticResult};
use gmsm_mechanism::scene::from_toml;
use gmsm_mechanism::statics::solve_static;

use crate::common::rk4_march;

/// Steel strip 20 × 1 mm: `EI` (N m²) and weight per length `q` (N/m).
const E: f64 = 210e9;
const I: f64 = 0.02 * 1e-9 / 12.0;
const A: f64 = 2e-5;
const RHO: f64 = 7850.0;
const G: f64 = 9.81;

fn ei() -> f64 {
    E * I
}

fn q() -> f64 {
    RHO * A * G
}

/// The steel strip's material, section and link: `l` long along x from `(0, y)`.
fn strip(l: f64, y: f64) -> String {
    format!(
        "[materials.steel]\nE = {E}\nrho = {RHO}\n[sections.strip]\nA = {A}\nI = {I}\n[[links]]\nname = \"strip\"\n\
         length = {l}\nmaterial = \"steel\"\nsection = \"strip\"\nstart = [0.0, {y}]"
    )
}

/// A strip of length `l` along x, its start lifted `h` above a floor at y = 0 by a ground joint
/// (`rotation`), its end free and touching the floor.
fn lifted(l: f64, h: f64, rotation: &str) -> String {
    let strip = strip(l, h);
    format!(
        r#"
[scene]
name = "lifted"
[analysis]
kind = "static"
gravity = [0.0, -{G}]
{strip}
[[obstacles]]
name = "floor"
kind = "line"
point = [0.0, 0.0]
normal = [0.0, 1.0]
[[joints]]
name = "lift"
kind = "ground"
ends = ["strip.start"]
rotation = "{rotation}"
[[joints]]
name = "tip"
kind = "free"
ends = ["strip.end"]
touches = "floor"
[[probes]]
name = "tip"
at = "strip.end"
quantities = ["x", "y", "psi"]
"#
    )
}

fn solve(text: &str) -> StaticResult {
    let model = from_toml(text, "<lying>").unwrap_or_else(|e| panic!("{e}"));
    solve_static(&model).unwrap_or_else(|e| panic!("{e}"))
}

fn contact(r: &StaticResult) -> &ContactState {
    &r.contacts[0]
}

/// The free length `a` of the strip, m.
fn free_length(r: &StaticResult, l: f64) -> f64 {
    l - contact(r).lying.expect("the tip may lie")
}

#[test]
fn a_strip_lifted_by_a_clamp_or_a_pin_leaves_the_floor_where_small_deflection_theory_says() {
    let l = 1.5;
    for (rotation, factor) in [("clamped", 72.0), ("pinned", 24.0)] {
        let mut errors = Vec::new();
        for h in [2e-3, 1e-3] {
            let r = solve(&lifted(l, h, rotation));
            let a = free_length(&r, l);
            let theory = (factor * ei() * h / q()).powf(0.25);
            let c = contact(&r);
            assert!(c.touching && c.gap.abs() < 1e-12, "{rotation}: {c:?}");
            // The lying part is flat on the floor and the tip where its length puts it.
            assert!(r.probe("tip.y").unwrap().abs() < 1e-12 && r.probe("tip.psi").unwrap().abs() < 1e-12);
            // The floor carries the weight the lift does not.
            let lift = r.reactions.iter().find(|x| x.joint == "lift").unwrap();
            assert!((lift.force[1] + c.force - q() * l).abs() < 1e-10 * q() * l, "{lift:?} {c:?}");
            errors.push((a / theory - 1.0).abs());
            eprintln!(
                "{rotation} h = {h}: free length {a:.9} m, theory {theory:.9} m, relative {:.2e}",
                errors[errors.len() - 1]
            );
        }
        // The theory's error is of the second order in the slope h/a, which goes as h^(3/4)
        // (a as h^(1/4)): it falls 2^(3/2) = 2.83 times at half h.
        assert!(errors[0] < 2e-5, "{rotation}: {errors:?}");
        let ratio = errors[0] / errors[1];
        assert!((2.6..3.1).contains(&ratio), "{rotation}: the error falls {ratio:.2} times at half h");
    }
}

/// The test's own reference for a strip lifted `h` at its start: the elastica of its free
/// part, shot back from the lift-off (`θ = θ' = 0`, `y = 0`, the internal force `(0, R)` from
/// the concentrated reaction) to the lifted end, where `y = h` and `θ = 0` (clamped) or
/// `θ' = 0` (pinned). Returns the free length and `R`.
fn reference(h: f64, clamped: bool, guess: [f64; 2]) -> [f64; 2] {
    let (ei, q) = (ei(), q());
    // State along s from the lift-off back to the lift (arc length σ = a − s, increasing):
    // [θ, θ', x, y, F_y]; F_x = 0 throughout (nothing horizontal), F_y' = q along s.
    let shoot = |z: [f64; 2]| -> [f64; 2] {
        let (a, r) = (z[0], z[1]);
        let f = |_s: f64, y: [f64; 5]| {
            let [theta, dtheta, _, _, fy] = y;
            // d/dσ = −d/ds, with EI θ_ss = −cos θ F_y (F the force of the part beyond on the
            // part before), y_s = sin θ and F_y,s = q.
            [-dtheta, theta.cos() * fy / ei, -theta.cos(), -theta.sin(), -q]
        };
        let steps = 4000;
        let end = rk4_march(f, 0.0, [0.0, 0.0, 0.0, 0.0, r], a / steps as f64, steps);
        let second = if clamped { end[0] } else { end[1] };
        [end[3] - h, second]
    };
    let mut z = guess;
    for _ in 0..50 {
        let g = shoot(z);
        if g[0].abs() < 1e-15 && g[1].abs() < 1e-13 {
            break;
        }
        let mut jac = [[0.0; 2]; 2];
        for j in 0..2 {
            let mut zp = z;
            let d = 1e-7 * z[j].abs().max(1e-3);
            zp[j] += d;
            let gp = shoot(zp);
            for i in 0..2 {
                jac[i][j] = (gp[i] - g[i]) / d;
            }
        }
        let det = jac[0][0] * jac[1][1] - jac[0][1] * jac[1][0];
        z[0] -= (jac[1][1] * g[0] - jac[0][1] * g[1]) / det;
        z[1] -= (-jac[1][0] * g[0] + jac[0][0] * g[1]) / det;
    }
    z
}

#[test]
fn a_strip_lifted_far_off_the_floor_lies_where_the_elastica_shot_back_from_its_lift_off_says() {
    let l = 2.5;
    for (rotation, clamped) in [("clamped", true), ("pinned", false)] {
        let h = 0.3;
        let r = solve(&lifted(l, h, rotation));
        let a = free_length(&r, l);
        let [a_ref, r_ref] = reference(h, clamped, [a, 0.5 * q() * a]);
        // The lift carries the free part's weight less the concentrated reaction; the floor
        // that reaction and the lying part's weight.
        let lying_weight = q() * (l - a_ref);
        let floor_ref = r_ref + lying_weight;
        let c = contact(&r);
        eprintln!(
            "{rotation} h = {h}: free length {a:.12} against {a_ref:.12} m; floor {:.12} against {floor_ref:.12} N",
            c.force
        );
        assert!((a - a_ref).abs() < 1e-9 * l, "{rotation}: {a} against {a_ref}");
        assert!((c.force - floor_ref).abs() < 1e-9 * q() * l, "{rotation}: {} against {floor_ref}", c.force);
        // The tip sits where the lying part's length puts it along the floor.
        let x_lift_off = r.probe("tip.x").unwrap() - (l - a);
        assert!(x_lift_off > 0.0 && x_lift_off < a);
    }
}

#[test]
fn a_strip_whose_weight_grows_touches_the_floor_with_its_tip_then_lies_along_it() {
    use gmsm_mechanism::path::trace_path;
    use gmsm_mechanism::results::PointKind;
    let (l, h) = (1.5, 0.005);
    let text = lifted(l, h, "clamped") + "[path]\nto = 1.0\n";
    let model = from_toml(&text, "<lying path>").unwrap_or_else(|e| panic!("{e}"));
    let r = trace_path(&model, model.path.as_ref().unwrap()).unwrap_or_else(|e| panic!("{e}"));
    eprintln!("{} points, {} Newton iterations, {}", r.points.len(), r.newton_iterations, r.stop);
    assert!(r.stop.contains("end value"), "{}", r.stop);
    let switches: Vec<usize> =
        (0..r.points.len()).filter(|&k| r.points[k].kind == PointKind::Contact).collect();
    assert_eq!(switches.len(), 2, "the tip touches, then lies");
    let column = |name: &str| r.column(name).unwrap_or_else(|| panic!("no column {name}"));
    let (lambda, y, psi, lying) = (column("lambda"), column("tip.y"), column("tip.psi"), column("tip.lying"));
    let (touch, lie) = (switches[0], switches[1]);
    // The tip touches where the free cantilever's q λ L⁴ / 8EI reaches h (to the second order
    // in its slope).
    let linear = 8.0 * ei() * h / (q() * l.powi(4));
    eprintln!("touch at λ = {:.9} (linear {linear:.9}), lies from λ = {:.9}", lambda[touch], lambda[lie]);
    assert!((lambda[touch] / linear - 1.0).abs() < 1e-3);
    assert!(y[touch].abs() < 1e-12 && lying[touch] == 0.0);
    // It lies from where its angle there comes down to the floor's: between the two a point
    // contact pointing down onto the floor.
    assert!(
        psi[touch] < 0.0 && psi[lie].abs() < 1e-9 && lying[lie].abs() < 1e-9,
        "{} {}",
        psi[lie],
        lying[lie]
    );
    for k in touch + 1..lie {
        assert!(psi[k] < 0.0 && lying[k] == 0.0, "point {k}");
    }
    for k in lie + 1..r.points.len() {
        assert!(lying[k] > 0.0 && lying[k] > lying[k - 1], "point {k}: the lying part grows with the weight");
    }
    // At the small-deflection theory's λ the propped cantilever's tip slope is zero: a⁴ = L⁴
    // where 72 EI h = q λ L⁴.
    let theory = 72.0 * ei() * h / (q() * l.powi(4));
    assert!((lambda[lie] / theory - 1.0).abs() < 1e-4, "{} against {theory}", lambda[lie]);
    // The path ends where the static solve is.
    let end = &r.points[r.points.len() - 1].equilibrium;
    let direct = solve(&text);
    let apart = (end.contacts[0].lying.unwrap() - direct.contacts[0].lying.unwrap()).abs();
    assert!(apart < 1e-10, "{apart:e}");
}

/// A strip of length `l` clamped along +x on top of a cylinder of radius `r` (its centre at
/// `(0, −r)`), wrapping onto it from the clamp, pushed down by `p` at its free end.
fn on_a_drum(l: f64, r: f64, p: f64) -> String {
    let strip = strip(l, 0.0);
    format!(
        r#"
[scene]
name = "drum"
[analysis]
kind = "static"
{strip}
[[obstacles]]
name = "drum"
kind = "circle"
center = [0.0, -{r}]
radius = {r}
[[joints]]
name = "clamp"
kind = "ground"
ends = ["strip.start"]
rotation = "clamped"
wraps = "drum"
[[joints]]
name = "tip"
kind = "free"
ends = ["strip.end"]
force = [0.0, -{p}]
[[probes]]
name = "tip"
at = "strip.end"
quantities = ["x", "y", "psi"]
"#
    )
}

/// The test's own reference for the strip on the drum: the free length `a` at which the
/// elastica of the free part, leaving the drum at arc `l − a` from the clamp with the drum's
/// tangent and curvature `−1/r`, carries the tip force `(0, −p)` (`EI θ'' = p cos θ`) to a tip
/// without moment. Returns `a` and the tip's position.
fn drum_reference(l: f64, r: f64, p: f64, guess: f64) -> (f64, [f64; 2]) {
    let ei = ei();
    let shoot = |a: f64| {
        let wrapped = l - a;
        let theta = -wrapped / r;
        let start = [theta, -1.0 / r, -r * theta.sin(), -r + r * theta.cos()];
        // State [θ, θ', x, y] along the free part.
        let f = |_s: f64, y: [f64; 4]| [y[1], p * y[0].cos() / ei, y[0].cos(), y[0].sin()];
        rk4_march(f, 0.0, start, a / 4000.0, 4000)
    };
    let (mut a, mut b) = (guess, guess * 1.01);
    let (mut fa, mut fb) = (shoot(a)[1], shoot(b)[1]);
    for _ in 0..60 {
        if fb.abs() < 1e-14 {
            break;
        }
        let next = b - fb * (b - a) / (fb - fa);
        (a, fa) = (b, fb);
        b = next;
        fb = shoot(b)[1];
    }
    let end = shoot(b);
    (b, [end[2], end[3]])
}

#[test]
fn a_strip_pushed_onto_a_drum_wraps_onto_it_where_its_free_curvature_would_exceed_the_drums() {
    let l = 0.3;
    // Small deflection: the free part's root moment p a reaches EI/r, so a = EI/(p r); the
    // strip wraps only when p l > EI/r (the free cantilever's curvature at the clamp would cut
    // into the drum).
    let mut errors = Vec::new();
    for r in [5.0, 10.0] {
        let a = 0.15;
        let p = ei() / (a * r);
        let res = solve(&on_a_drum(l, r, p));
        let c = contact(&res);
        let free = l - c.lying.expect("the strip may wrap");
        errors.push((free / a - 1.0).abs());
        eprintln!(
            "r = {r}: free length {free:.9} m, EI/(p r) = {a}, relative {:.2e}",
            errors[errors.len() - 1]
        );
        assert!(c.touching && c.penetration == 0.0, "{c:?}");
    }
    assert!(errors[0] < 2e-3 && errors[1] < errors[0] / 3.0, "{errors:?}");
    // Below the onset nothing wraps: the free cantilever.
    let short = solve(&on_a_drum(l, 5.0, 0.9 * ei() / (l * 5.0)));
    assert_eq!(contact(&short).lying, Some(0.0));
    // Large deflection, on a small drum: the elastica of the free part.
    let (r, p) = (0.1, 40.0);
    let res = solve(&on_a_drum(l, r, p));
    let c = contact(&res);
    let free = l - c.lying.unwrap();
    let (a_ref, tip_ref) = drum_reference(l, r, p, free);
    let tip = [res.probe("tip.x").unwrap(), res.probe("tip.y").unwrap()];
    eprintln!(
        "r = {r}, p = {p}: free length {free:.12} against {a_ref:.12} m; tip {tip:?} against {tip_ref:?}"
    );
    assert!((free - a_ref).abs() < 1e-9 * l);
    assert!((tip[0] - tip_ref[0]).abs() < 1e-9 * l && (tip[1] - tip_ref[1]).abs() < 1e-9 * l);
    // The drum, the clamp and the tip load balance.
    let clamp = res.reactions.iter().find(|x| x.joint == "clamp").unwrap();
    let resultant = (clamp.force[0]).hypot(clamp.force[1] - p);
    assert!((c.force - resultant).abs() < 1e-9 * p, "{} against {resultant}", c.force);
}

#[test]
fn along_a_path_the_strip_starts_to_wrap_where_the_free_cantilevers_clamp_moment_reaches_ei_over_r() {
    use gmsm_mechanism::path::trace_path;
    use gmsm_mechanism::results::PointKind;
    let (l, r, p) = (0.3, 0.1, 40.0);
    let text = on_a_drum(l, r, p) + "[path]\nto = 1.0\n";
    let model = from_toml(&text, "<drum path>").unwrap_or_else(|e| panic!("{e}"));
    let path = trace_path(&model, model.path.as_ref().unwrap()).unwrap_or_else(|e| panic!("{e}"));
    assert!(path.stop.contains("end value"), "{}", path.stop);
    let onsets: Vec<usize> =
        (0..path.points.len()).filter(|&k| path.points[k].kind == PointKind::Contact).collect();
    assert_eq!(onsets.len(), 1);
    let lambda = path.points[onsets[0]].lambda;
    // The cantilever without the drum at that load: its clamp moment is the drum's EI/r.
    let free = solve(&on_a_drum(l, r, lambda * p).replace("wraps = \"drum\"\n", ""));
    let clamp = free.reactions.iter().find(|x| x.joint == "clamp").unwrap();
    eprintln!(
        "wraps from λ = {lambda:.12}: the free clamp moment {:.12} against EI/r {:.12}",
        clamp.moment,
        ei() / r
    );
    assert!((clamp.moment - ei() / r).abs() < 1e-9 * ei() / r);
    let end = &path.points[path.points.len() - 1].equilibrium;
    let direct = solve(&on_a_drum(l, r, p));
    assert!((end.contacts[0].lying.unwrap() - direct.contacts[0].lying.unwrap()).abs() < 1e-10);
}

#[test]
fn modes_and_the_stability_count_about_a_lying_link_are_refused_with_the_reason() {
    let text = lifted(1.5, 0.005, "clamped");
    let r = solve(&text);
    let note = r.stability_note.as_deref().unwrap_or_default();
    assert!(r.unstable.is_none() && note.contains("lies along its obstacle"), "{note}");
    let model = from_toml(&text, "<lying modes>").unwrap();
    let e = gmsm_mechanism::modes::natural_modes(&model, 2).map(|_| ()).expect_err("refused").to_string();
    assert!(e.contains("lies along its obstacle over 9.65"), "{e}");
    // Where nothing wraps the clamp's modes are the cantilever's.
    let light = from_toml(&on_a_drum(0.3, 0.1, 1.0), "<drum modes>").unwrap();
    let plain =
        from_toml(&on_a_drum(0.3, 0.1, 1.0).replace("wraps = \"drum\"\n", ""), "<cantilever>").unwrap();
    let (a, b) = (
        gmsm_mechanism::modes::natural_modes(&light, 2).unwrap(),
        gmsm_mechanism::modes::natural_modes(&plain, 2).unwrap(),
    );
    for (x, y) in a.modes.iter().zip(&b.modes) {
        assert!((x.omega2 / y.omega2 - 1.0).abs() < 1e-12, "{} against {}", x.omega2, y.omega2);
    }
}

#[test]
fn a_strip_clamped_on_the_floor_itself_keeps_its_tips_point_contact_and_is_warned_of() {
    // Lifted by nothing, all of it would lie: the tip keeps its point contact, and the weight
    // sags the strip into the floor between its ends, which the result gives.
    let r = solve(&lifted(1.5, 0.0, "clamped"));
    let c = contact(&r);
    assert!(c.lying.is_none() && c.penetration > 0.1, "{c:?}");
}
