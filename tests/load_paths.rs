//! Equilibrium paths by arclength continuation ([`gmsm_mechanism::path`]): a cantilever's tip
//! load path against the elastica on every point.

use gmsm_mechanism::path::{PathResult, PathSettings, PointKind, trace_path};

const EI: f64 = 200e9 * 0.02 * 0.002 * 0.002 * 0.002 / 12.0;
const L: f64 = 0.5;

fn cantilever(force: f64, step: f64) -> String {
    format!(
        r#"
[scene]
name = "tip_path"
[analysis]
kind = "static"
subintervals = 4
step = {step}
[materials.steel]
E = 200e9
rho = 7850.0
[sections.strip]
rectangle = {{ b = 0.02, t = 0.002 }}
[[links]]
name = "beam"
length = {L}
material = "steel"
section = "strip"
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
force = [0.0, {force}]
[[probes]]
name = "tip"
at = "beam.end"
quantities = ["dx", "dy", "psi"]
"#
    )
}

fn trace(text: &str, settings: &PathSettings) -> PathResult {
    let model = gmsm_mechanism::scene::from_toml(text, "<path>").unwrap_or_else(|e| panic!("{e}"));
    trace_path(&model, settings).unwrap_or_else(|e| panic!("{e}"))
}

/// The tip angle `ψ_tip` of the inextensible cantilever under a dead tip force `f` (down) and
/// its tip position, by single shooting on the root curvature with fine RK4 along the elastica
/// `EI ψ'' = −f cos ψ` (from the root).
fn elastica(f: f64, guess: f64) -> (f64, f64, f64) {
    let march = |kappa0: f64| {
        let steps = 4000;
        let h = L / steps as f64;
        let rate = |z: [f64; 4]| [z[1], -f * z[0].cos() / EI, z[0].cos(), z[0].sin()];
        let mut z = [0.0, kappa0, 0.0, 0.0];
        for _ in 0..steps {
            let add = |a: [f64; 4], b: [f64; 4], s: f64| {
                [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2], a[3] + s * b[3]]
            };
            let k1 = rate(z);
            let k2 = rate(add(z, k1, 0.5 * h));
            let k3 = rate(add(z, k2, 0.5 * h));
            let k4 = rate(add(z, k3, h));
            for i in 0..4 {
                z[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        z
    };
    // The tip is moment-free: ψ'(L) = 0; secant on the root curvature from `guess` (the
    // previous load's: far from it the secant can land on another elastica).
    let (mut a, mut b) = (guess, guess + 1e-3 * f * L / EI - 1e-9);
    let (mut fa, mut fb) = (march(a)[1], march(b)[1]);
    for _ in 0..60 {
        if fb == fa {
            break;
        }
        let c = b - fb * (b - a) / (fb - fa);
        (a, fa) = (b, fb);
        b = c;
        fb = march(b)[1];
        if fb.abs() < 1e-14 {
            break;
        }
    }
    let z = march(b);
    (z[2] - L, z[3], b)
}

/// From 0 to P L²/EI = 10 (Bisshopp–Drucker's range): every point of the path, not only the
/// end, lies on the elastica.
#[test]
fn cantilever_tip_load_path_lies_on_the_elastica_at_every_point() {
    let p = -10.0 * EI / (L * L);
    let r = trace(&cantilever(p, 0.0025), &PathSettings { stability: false, ..Default::default() });
    let lambda = r.column("lambda").unwrap();
    let (dx, dy) = (r.column("tip.dx").unwrap(), r.column("tip.dy").unwrap());
    let (mut worst, mut kappa) = (0.0f64, 0.0);
    for k in 0..lambda.len() {
        let (ex, ey, root) = elastica(lambda[k] * p, kappa);
        kappa = root;
        worst = worst.max((dx[k] - ex).abs()).max((dy[k] - ey).abs());
    }
    println!(
        "{} points to λ = {:.12} ({}), tip off the elastica by {worst:.1e} m at most; end tip dy = {:.6} m ({} Newton iterations, {:.0} ms)",
        lambda.len(),
        lambda.last().unwrap(),
        r.stop,
        dy.last().unwrap(),
        r.newton_iterations,
        1e3 * r.wall_time
    );
    assert!((lambda.last().unwrap() - 1.0).abs() < 1e-12);
    assert_eq!(r.points.last().unwrap().kind, PointKind::End);
    assert!(lambda.len() > 10);
    assert!(worst < 1e-8, "{worst:e}");
}

/// `[path]` in a scene: its settings are read, and a bad one is a located error.
#[test]
fn path_table_is_read_and_checked() {
    let with = |table: &str| format!("{}\n[path]\n{table}\n", cantilever(-300.0, 0.01));
    let model = gmsm_mechanism::scene::from_toml(
        &with("to = 3.0\nmax_points = 40\nstop = { output = \"tip.dy\", min = -0.1 }"),
        "p.toml",
    )
    .unwrap();
    let p = model.path.clone().unwrap();
    assert_eq!((p.to, p.max_points), (3.0, 40));
    assert_eq!(p.stop.as_ref().unwrap().max, f64::INFINITY);
    let r = trace_path(&model, &p).unwrap();
    assert!(r.stop.contains("tip.dy"), "{}", r.stop);
    assert!(r.column("tip.dy").unwrap().last().unwrap() < &-0.1);
    for (table, field) in [
        ("to = 0.0", "to"),
        ("step = -1.0", "step"),
        ("max_points = 1", "max_points"),
        ("stop = { output = \"tip.dy\" }", "stop"),
        // Serde names the line (in [path]) and the keys it takes.
        ("unknown = 1", "expected one of `from`, `to`"),
    ] {
        let e = gmsm_mechanism::scene::from_toml(&with(table), "p.toml").unwrap_err().to_string();
        assert!(e.contains("p.toml") && e.contains(field), "{table}: {e}");
    }
    let e = trace_path(
        &model,
        &gmsm_mechanism::path::PathSettings {
            stop: Some(gmsm_mechanism::path::PathStop { output: "nope.dy".into(), min: 0.0, max: 1.0 }),
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("nope.dy"), "{e}");
}
