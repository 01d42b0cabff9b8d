//! Joint stops (`stops = [lower, upper]`) in statics, against closed forms: links under an end
//! moment bend into circular arcs (curvature `M / EI`), so where a stop holds a joint the tip
//! is known exactly; and a slider pushed into its end stop is a cantilever clamped there.

use gmsm_mechanism::results::StaticResult;
use gmsm_mechanism::scene::from_toml;
use gmsm_mechanism::statics::solve_static;

/// `EI` of the links below: E 1e7 Pa, I 1e-9 m⁴.
const EI: f64 = 0.01;

fn solve(text: &str) -> StaticResult {
    let model = from_toml(text, "<stops>").unwrap_or_else(|e| panic!("{e}"));
    solve_static(&model).unwrap_or_else(|e| panic!("{e}"))
}

fn head(links: &str) -> String {
    format!(
        r#"
[scene]
name = "stops"
[analysis]
kind = "static"
subintervals = 4
[materials.m]
E = 1e7
rho = 1000.0
[sections.s]
A = 1e-4
I = 1e-9
{links}
"#
    )
}

/// The end of a circular arc of curvature `k` and length `l` from `(x, y)` at angle `a`.
fn arc(x: f64, y: f64, a: f64, k: f64, l: f64) -> (f64, f64, f64) {
    (x + ((a + k * l).sin() - a.sin()) / k, y + (a.cos() - (a + k * l).cos()) / k, a + k * l)
}

/// One link on a free hub with a torsional spring `k` and stops, its tip loaded by `m`.
pub(crate) fn hub(k: f64, stops: &str, m: f64) -> String {
    head(&format!(
        r#"
[[links]]
name = "arm"
length = 1.0
material = "m"
section = "s"
start = [0.0, 0.0]
[[joints]]
name = "hub"
kind = "ground"
ends = ["arm.start"]
rotation = "free"
spring = {{ stiffness = {k} }}
stops = {stops}
[[joints]]
name = "tip"
kind = "free"
ends = ["arm.end"]
moment = {m}
[[probes]]
name = "tip"
at = "arm.end"
quantities = ["x", "y", "psi"]
"#
    ))
}

fn tip(r: &StaticResult) -> (f64, f64, f64) {
    (r.probe("tip.x").unwrap(), r.probe("tip.y").unwrap(), r.probe("tip.psi").unwrap())
}

fn close(a: (f64, f64, f64), b: (f64, f64, f64)) -> f64 {
    (a.0 - b.0).abs().max((a.1 - b.1).abs()).max((a.2 - b.2).abs())
}

#[test]
fn a_hub_turns_on_its_spring_until_the_stop_then_the_stop_takes_the_rest_of_the_moment() {
    let (k, m) = (0.05, 0.02);
    // Open: the spring alone carries M, the hub turns M / k = 0.4 rad.
    let open = solve(&hub(k, "[-0.1, 0.5]", m));
    let exact = arc(0.0, 0.0, m / k, m / EI, 1.0);
    let s = &open.stops[0];
    eprintln!("open: travel {} (exact {}), tip error {:.2e}", s.travel, m / k, close(tip(&open), exact));
    assert_eq!(s.at, "open");
    assert!((s.travel - m / k).abs() <= 1e-9 && s.reaction == 0.0);
    assert!(close(tip(&open), exact) <= 1e-9);
    // Closed: the hub rests on its upper stop at 0.3 rad, which pushes back with M − k 0.3.
    let closed = solve(&hub(k, "[-inf, 0.3]", m));
    let exact = arc(0.0, 0.0, 0.3, m / EI, 1.0);
    let s = &closed.stops[0];
    eprintln!(
        "closed: travel {}, stop {} (exact {}), tip error {:.2e}",
        s.travel,
        s.reaction,
        -(m - k * 0.3),
        close(tip(&closed), exact)
    );
    assert_eq!(s.at, "upper");
    assert!((s.travel - 0.3).abs() <= 1e-12);
    assert!((s.reaction + (m - k * 0.3)).abs() <= 1e-9 * m, "{}", s.reaction);
    assert!(close(tip(&closed), exact) <= 1e-9);
    // The hub's reaction moment on the arm is the spring's and the stop's together: −M.
    assert!((closed.reactions[0].moment + m).abs() <= 1e-9 * m, "{}", closed.reactions[0].moment);
    assert!(closed.outputs().contains(&("hub.stop".to_string(), s.reaction)));
    // Turned the other way, the lower stop.
    let lower = solve(&hub(k, "[-0.3, inf]", -m));
    assert_eq!(lower.stops[0].at, "lower");
    assert!((lower.stops[0].reaction - (m - k * 0.3)).abs() <= 1e-9 * m);
}

/// Link `a` clamped along x, link `b` on a pin at its end, the pin with `spring` and stops, a
/// moment `m` at `b`'s tip.
fn pinned_pair(spring: &str, stops: &str, m: f64) -> String {
    head(&format!(
        r#"
[[links]]
name = "a"
length = 0.6
material = "m"
section = "s"
start = [0.0, 0.0]
[[links]]
name = "b"
length = 0.4
material = "m"
section = "s"
start = [0.6, 0.0]
[[joints]]
name = "root"
kind = "ground"
ends = ["a.start"]
rotation = "clamped"
[[joints]]
name = "hinge"
kind = "pin"
ends = ["a.end", "b.start"]
stops = {stops}
{spring}
[[joints]]
name = "tip"
kind = "free"
ends = ["b.end"]
moment = {m}
[[probes]]
name = "tip"
at = "b.end"
quantities = ["x", "y", "psi"]
"#
    ))
}

#[test]
fn a_pin_without_a_spring_turns_to_its_stop_and_carries_the_moment_there() {
    let m = 0.01;
    let (x, y, a) = arc(0.0, 0.0, 0.0, m / EI, 0.6);
    for (stops, kink, at) in [("[-0.2, 0.25]", 0.25, "upper"), ("[-inf, 0.1]", 0.1, "upper")] {
        let r = solve(&pinned_pair("", stops, m));
        let exact = arc(x, y, a + kink, m / EI, 0.4);
        let s = &r.stops[0];
        eprintln!(
            "pin {stops}: travel {}, stop {}, tip error {:.2e}",
            s.travel,
            s.reaction,
            close(tip(&r), exact)
        );
        assert_eq!(s.at, at);
        assert!((s.travel - kink).abs() <= 1e-12);
        // On b's side the stop pushes clockwise, against M.
        assert!((s.reaction + m).abs() <= 1e-9 * m, "{}", s.reaction);
        assert!(close(tip(&r), exact) <= 1e-9);
    }
    // With a spring stiff enough the pin stays off its stops: it turns M / k.
    let k = 0.2;
    let r = solve(&pinned_pair(&format!("spring = {{ stiffness = {k} }}"), "[-0.2, 0.25]", m));
    let exact = arc(x, y, a + m / k, m / EI, 0.4);
    assert_eq!(r.stops[0].at, "open");
    assert!((r.stops[0].travel - m / k).abs() <= 1e-9);
    assert!(close(tip(&r), exact) <= 1e-9);
}

/// A post clamped upright on a slider along x, pushed at its tip along x by `force`; the
/// slider's stops `stops`. The same post clamped to ground at `(x0, 0)` when `ground` is given.
fn post(stops: &str, force: f64, ground: Option<f64>) -> String {
    let x0 = ground.unwrap_or(0.0);
    let base = match ground {
        None => format!(
            "kind = \"slider\"\nends = [\"post.start\"]\naxis = [1.0, 0.0]\nrotation = \"clamped\"\nstops = {stops}"
        ),
        Some(_) => "kind = \"ground\"\nends = [\"post.start\"]\nrotation = \"clamped\"".to_string(),
    };
    head(&format!(
        r#"
[[links]]
name = "post"
length = 1.0
material = "m"
section = "s"
start = [{x0}, 0.0]
angle_deg = 90.0
[[joints]]
name = "base"
{base}
[[joints]]
name = "tip"
kind = "free"
ends = ["post.end"]
force = [{force}, 0.0]
[[probes]]
name = "tip"
at = "post.end"
quantities = ["x", "y", "psi"]
"#
    ))
}

#[test]
fn a_slider_pushed_into_its_end_stop_holds_there_as_a_clamp_and_the_stop_takes_the_push() {
    let force = 0.02;
    let r = solve(&post("[-0.1, 0.05]", force, None));
    let clamped = solve(&post("", force, Some(0.05)));
    let s = &r.stops[0];
    eprintln!(
        "slider: travel {}, stop {}, tip against the clamped post {:.2e}",
        s.travel,
        s.reaction,
        close(tip(&r), tip(&clamped))
    );
    assert_eq!(s.at, "upper");
    assert!((s.travel - 0.05).abs() <= 1e-12);
    assert!((s.reaction + force).abs() <= 1e-9 * force, "{}", s.reaction);
    assert!(close(tip(&r), tip(&clamped)) <= 1e-9);
    let output = |r: &StaticResult, name: &str| r.outputs().into_iter().find(|(n, _)| n == name).unwrap().1;
    assert!((output(&r, "base.M") - output(&clamped, "base.M")).abs() <= 1e-9 * force);
    // Pushed the other way, the lower stop.
    let back = solve(&post("[-0.1, 0.05]", -force, None));
    assert_eq!(back.stops[0].at, "lower");
    assert!(
        (back.stops[0].travel + 0.1).abs() <= 1e-12 && (back.stops[0].reaction - force).abs() <= 1e-9 * force
    );
}

#[test]
fn stops_outside_a_static_solve_or_on_a_joint_without_a_free_coordinate_are_refused_by_name() {
    let cases = [
        (hub(0.05, "[0.1, 0.5]", 0.02), "must hold the assembly between them"),
        (hub(0.05, "[0.5, -0.5]", 0.02), "must hold the assembly between them"),
        (hub(0.05, "[nan, 0.5]", 0.02), "stops[0]"),
        (hub(0.05, "[-1e9, 0.5]", 0.02), "stops[0]"),
        (hub(0.05, "[-0.1]", 0.02), "stops"),
        (
            hub(0.05, "[-0.1, 0.5]", 0.02)
                .replace("rotation = \"free\"", "rotation = \"clamped\"")
                .replace("spring = { stiffness = 0.05 }", ""),
            "limits a free coordinate",
        ),
        (
            hub(0.05, "[-0.1, 0.5]", 0.02)
                .replace("stops = [-0.1, 0.5]", "stops = [-0.1, 0.5]\nrestitution = -0.5"),
            "between 0",
        ),
        (hub(0.05, "[-0.1, 0.5]", 0.02).replace("stops = [-0.1, 0.5]", "restitution = 0.5"), "give stops"),
        (
            pinned_pair("", "[-0.1, 0.1]", 0.01).replace("kind = \"pin\"", "kind = \"weld\""),
            "limits a free coordinate",
        ),
    ];
    for (text, wanted) in cases {
        let e = from_toml(&text, "scene.toml").expect_err("refused").to_string();
        eprintln!("{e}");
        assert!(e.contains(wanted) && e.contains("scene.toml") && e.contains("stops"), "{e}");
    }
}

#[test]
fn modes_about_a_closed_stop_are_those_of_the_joint_clamped_there() {
    use gmsm_mechanism::modes::natural_modes;
    // The hub rests on its upper stop (M / k = 0.4 > 0.3): it vibrates as a clamp at 0.3 rad
    // with the same end moment; an open stop leaves the spring.
    let (k, m) = (0.05, 0.02);
    let on_stop = from_toml(&hub(k, "[-inf, 0.3]", m), "<on stop>").unwrap();
    let clamped = hub(k, "[-inf, 0.3]", m)
        .replace("rotation = \"free\"", "rotation = \"clamped\"")
        .replace("spring = { stiffness = 0.05 }", "")
        .replace("stops = [-inf, 0.3]", "")
        .replace("start = [0.0, 0.0]", "start = [0.0, 0.0]\nangle = 0.3");
    let clamped = from_toml(&clamped, "<clamped>").unwrap();
    let (a, b) = (natural_modes(&on_stop, 4).unwrap(), natural_modes(&clamped, 4).unwrap());
    for (x, y) in a.modes.iter().zip(&b.modes) {
        eprintln!("on the stop {:.9e} Hz, clamped {:.9e} Hz", x.frequency, y.frequency);
        assert!((x.frequency - y.frequency).abs() <= 1e-7 * y.frequency.abs());
    }
}

#[test]
fn the_shipped_finger_rests_on_its_closing_stop_as_a_cantilever_clamped_there() {
    let text = gmsm_mechanism::builtin::text("finger_stop").unwrap();
    let r = solve(text);
    let clamped = text
        .replace("rotation = \"free\"", "rotation = \"clamped\"")
        .replace("spring = { stiffness = 0.05 }", "")
        .replace("stops = [-0.05, 0.2]", "")
        .replace("start = [0.0, 0.0]", "start = [0.0, 0.0]\nangle = -0.05");
    let c = solve(&clamped);
    let s = &r.stops[0];
    eprintln!(
        "finger: stop {} N m at {} ({:+.6}), tip against the clamped leaf {:.2e}",
        s.reaction,
        s.at,
        s.travel,
        close(tip(&r), tip(&c))
    );
    assert_eq!(s.at, "lower");
    assert!(close(tip(&r), tip(&c)) <= 1e-9);
    // The hub's moment is the stop's and the spring's (k 0.05 rad).
    assert!((r.reactions[0].moment - (s.reaction + 0.05 * 0.05)).abs() <= 1e-9);
}
