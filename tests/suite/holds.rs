//! Held displacements (`[[initial.hold]]`) on every joint that can take one, against the
//! closed forms of small deflections: a support settlement of a clamped-clamped beam (a ground
//! joint's support moved), a slider's end pushed along its guide (a propped cantilever's end
//! displaced), and the errors where a hold does not fit its joint. Displacement control along
//! a `[path]` scales the hold with `λ`.

use gmsm_mechanism::model::PathSettings;
use gmsm_mechanism::path::trace_path;
use gmsm_mechanism::results::StaticResult;
use gmsm_mechanism::scene::from_toml;
use gmsm_mechanism::statics::solve_static;

const E: f64 = 200e9;
const B: f64 = 0.02;
const T: f64 = 0.002;
const L: f64 = 0.5;

fn ei() -> f64 {
    crate::common::rectangle_ei(E, B, T)
}

/// A stretching strip from the origin along x, clamped at its start, its end on the joint
/// `end` (TOML keys after `ends`), with `hold` (an `[[initial.hold]]` table) and `kind`.
fn strip(end: &str, hold: &str, kind: &str) -> String {
    format!(
        r#"
[scene]
name = "held"
[analysis]
kind = "{kind}"
t_end = 0.01
dt = 0.001
subintervals = 4
step = 0.0025
[materials.steel]
E = {E}
rho = 7850.0
[sections.strip]
rectangle = {{ b = {B}, t = {T} }}
[[links]]
name = "beam"
length = {L}
material = "steel"
section = "strip"
start = [0.0, 0.0]
axial = true
[[joints]]
name = "left"
kind = "ground"
ends = ["beam.start"]
rotation = "clamped"
[[joints]]
name = "right"
ends = ["beam.end"]
{end}
{hold}
"#
    )
}

fn output(r: &StaticResult, name: &str) -> f64 {
    r.outputs().into_iter().find(|(k, _)| k == name).unwrap_or_else(|| panic!("no output {name}")).1
}

fn solve(text: &str) -> StaticResult {
    let model = from_toml(text, "<held>").unwrap_or_else(|e| panic!("{e}"));
    solve_static(&model).unwrap_or_else(|e| panic!("{e}"))
}

/// The right support of a clamped-clamped beam settles by `δ`: the reaction is `12 EI δ / L³`
/// and the moment at the support `6 EI δ / L²` (small `δ`: the stretching it brings is of
/// second order).
#[test]
fn a_settled_support_of_a_clamped_clamped_beam_gives_12_ei_delta_over_l_cubed() {
    let delta = -1e-6;
    let hold = format!("[[initial.hold]]\nat = \"beam.end\"\ndy = {delta}");
    let r = solve(&strip("kind = \"ground\"\nrotation = \"clamped\"", &hold, "static"));
    let (force, moment) = (output(&r, "right.Fy"), output(&r, "right.M"));
    let (f_exact, m_exact) = (12.0 * ei() * delta / L.powi(3), -6.0 * ei() * delta / (L * L));
    let (ef, em) = ((force - f_exact).abs() / f_exact.abs(), (moment - m_exact).abs() / m_exact.abs());
    println!(
        "settled support: F = {force:.9e} N ({f_exact:.9e}), M = {moment:.9e} N m ({m_exact:.9e}); {ef:.1e}, {em:.1e}"
    );
    assert!(ef < 1e-5 && em < 1e-5, "{ef:e} {em:e}");
}

/// A pinned slider on a vertical guide at the beam's end, pushed up the guide by `δ`: a propped
/// cantilever with its end displaced, `F = 3 EI δ / L³`; on an oblique guide the same hold
/// given along the guide moves the end along it.
#[test]
fn a_slider_end_held_along_its_guide_is_a_propped_cantilever() {
    let delta = 1e-6;
    let hold = format!("[[initial.hold]]\nat = \"beam.end\"\ndy = {delta}");
    let r = solve(&strip("kind = \"slider\"\naxis = [0.0, 1.0]", &hold, "static"));
    let force = output(&r, "right.Fy");
    let exact = 3.0 * ei() * delta / L.powi(3);
    let e = (force - exact).abs() / exact.abs();
    println!("slider held along a vertical guide: F = {force:.9e} N ({exact:.9e}), {e:.1e}");
    assert!(e < 1e-5, "{e:e}");

    // Along a guide at 60 degrees: the end moves by the hold, along the guide.
    let (c, s) = (60f64.to_radians().cos(), 60f64.to_radians().sin());
    let hold = format!("[[initial.hold]]\nat = \"beam.end\"\ndx = {}\ndy = {}", 1e-3 * c, 1e-3 * s);
    let probe = "[[probes]]\nname = \"tip\"\nat = \"beam.end\"\nquantities = [\"dx\", \"dy\"]";
    let text = strip(&format!("kind = \"slider\"\naxis = [{c}, {s}]"), &format!("{hold}\n{probe}"), "static");
    let r = solve(&text);
    let (dx, dy) = (r.probe("tip.dx").unwrap(), r.probe("tip.dy").unwrap());
    println!("oblique guide: end moved ({dx:.12e}, {dy:.12e}) m");
    assert!((dx - 1e-3 * c).abs() < 1e-12 && (dy - 1e-3 * s).abs() < 1e-12, "{dx} {dy}");
}

/// Displacement control: a `[path]` scales the hold with `λ`, so the slider's reaction grows
/// linearly with it while the deflection is small.
#[test]
fn a_path_scales_the_hold_displacement_control() {
    // (At 1e-5 the stretching between the clamp and the guide stiffens it by 6.5e-5 already.)
    let delta = 1e-6;
    let hold = format!("[[initial.hold]]\nat = \"beam.end\"\ndy = {delta}");
    let model = from_toml(&strip("kind = \"slider\"\naxis = [0.0, 1.0]", &hold, "static"), "<held path>")
        .unwrap_or_else(|e| panic!("{e}"));
    let r =
        trace_path(&model, &PathSettings { to: 1.0, ..Default::default() }).unwrap_or_else(|e| panic!("{e}"));
    let (lambda, force) = (r.column("lambda").unwrap(), r.column("right.Fy").unwrap());
    let stiffness = 3.0 * ei() / L.powi(3);
    let worst = lambda
        .iter()
        .zip(&force)
        .map(|(l, f)| (f - stiffness * l * delta).abs() / (stiffness * delta))
        .fold(0.0f64, f64::max);
    println!(
        "{} path points to λ = {} ({}), reaction against 3 EI (λ δ) / L³: {worst:.1e} of the last",
        r.points.len(),
        lambda.last().unwrap(),
        r.stop
    );
    assert!(r.points.len() >= 3 && worst < 1e-5, "{worst:e}");
}

/// A hold across a slider's guide, or on a ground joint of a dynamic scene, is a located error.
#[test]
fn holds_that_do_not_fit_their_joint_are_refused() {
    let across = "[[initial.hold]]\nat = \"beam.end\"\ndx = 1e-3";
    let e = from_toml(&strip("kind = \"slider\"\naxis = [0.0, 1.0]", across, "static"), "<held>")
        .unwrap_err()
        .to_string();
    assert!(e.contains("initial.hold") && e.contains("along its guide"), "{e}");
    let support = "[[initial.hold]]\nat = \"beam.end\"\ndy = 1e-3";
    let e = from_toml(&strip("kind = \"ground\"\nrotation = \"clamped\"", support, "dynamic"), "<held>")
        .unwrap_err()
        .to_string();
    assert!(e.contains("initial.hold") && e.contains("support"), "{e}");
}
