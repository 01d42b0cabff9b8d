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

/// `K(k)` and `E(k)`, the complete elliptic integrals of the first and second kind of modulus
/// `k`, by the arithmetic-geometric mean.
fn elliptic(k: f64) -> (f64, f64) {
    let (mut a, mut b, mut c) = (1.0f64, (1.0 - k * k).sqrt(), k);
    let (mut sum, mut power) = (0.5 * c * c, 0.5);
    for _ in 0..40 {
        let (an, bn) = (0.5 * (a + b), (a * b).sqrt());
        c = 0.5 * (a - b);
        power *= 2.0;
        sum += power * c * c;
        (a, b) = (an, bn);
    }
    let kk = std::f64::consts::PI / (2.0 * a);
    (kk, kk * (1.0 - sum))
}

/// The pinned-pinned elastica at `P/P_cr = ratio`: mid-span deflection and end shortening over
/// `L` (`P/P_cr = (2K/π)²`, `w/L = k/K`, `Δ/L = 2(1 − E/K)`, `k = sin(α/2)`).
fn post_buckled(ratio: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (0.0, 0.999999);
    for _ in 0..200 {
        let k = 0.5 * (lo + hi);
        let (kk, _) = elliptic(k);
        if (2.0 * kk / std::f64::consts::PI).powi(2) < ratio { lo = k } else { hi = k }
    }
    let k = 0.5 * (lo + hi);
    let (kk, ee) = elliptic(k);
    (k / kk, 2.0 * (1.0 - ee / kk))
}

/// A perfect pinned column on a roller, `P` up to 2.5 `P_cr`: the straight branch's bifurcation
/// at `P_cr` located, the path switched onto the buckled branch there, and every point on it
/// against the elliptic-integral elastica; the straight column beyond `P_cr` unstable.
#[test]
fn perfect_column_bifurcates_at_p_cr_and_follows_the_elastica() {
    let p_cr = std::f64::consts::PI.powi(2) * EI / (L * L);
    let text = cantilever(0.0, 0.0025)
        .replace("rotation = \"clamped\"", "rotation = \"free\"")
        .replace("kind = \"free\"\nends = [\"beam.end\"]\nforce = [0.0, 0]", &format!("kind = \"slider\"\nends = [\"beam.end\"]\naxis = [1.0, 0.0]\nforce = {}", -2.5 * p_cr))
        .replace("quantities = [\"dx\", \"dy\", \"psi\"]", "quantities = [\"dx\"]\n[[probes]]\nname = \"mid\"\nat = { link = \"beam\", u = 0.5 }\nquantities = [\"dy\"]");
    let model = gmsm_mechanism::scene::from_toml(&text, "<column>").unwrap_or_else(|e| panic!("{e}"));
    let r = trace_path(&model, &PathSettings { switch_branch: true, max_step: 0.5, ..Default::default() })
        .unwrap_or_else(|e| panic!("{e}"));
    let bif = r.points.iter().position(|p| p.kind == PointKind::Bifurcation).expect("a bifurcation");
    let at = 2.5 * r.points[bif].lambda;
    println!(
        "bifurcation at P/P_cr = {at:.12} (off by {:.1e}); {} points, {}",
        (at - 1.0).abs(),
        r.points.len(),
        r.stop
    );
    assert!((at - 1.0).abs() < 1e-6, "{at}");
    let (lambda, dx, w) =
        (r.column("lambda").unwrap(), r.column("tip.dx").unwrap(), r.column("mid.dy").unwrap());
    let mut worst = (0.0f64, 0.0f64);
    for k in bif + 1..r.points.len() {
        let ratio = 2.5 * lambda[k];
        let (w_l, short_l) = post_buckled(ratio);
        let (ew, es) = ((w[k].abs() / L - w_l).abs() / w_l, (-dx[k] / L - short_l).abs() / short_l);
        if k % 3 == 0 || k + 1 == r.points.len() {
            println!(
                "P/P_cr = {ratio:.6}: w/L {:.9} (elastica {w_l:.9}), shortening/L {:.9} ({short_l:.9}), unstable {:?}",
                w[k].abs() / L,
                -dx[k] / L,
                r.points[k].unstable
            );
        }
        if ratio > 1.05 {
            worst = (worst.0.max(ew), worst.1.max(es));
        }
        // Stable until the roller passes the pin (shortening L, at 2.18 P_cr); beyond, the
        // count says 1, which is not checked yet (the note of issue 14).
        if ratio < 2.15 {
            assert_eq!(r.points[k].unstable, Some(0), "the buckled column is stable at {ratio}");
        }
    }
    println!(
        "largest relative error from P/P_cr = 1.05 to 2.5: deflection {:.1e}, shortening {:.1e}",
        worst.0, worst.1
    );
    assert!((lambda.last().unwrap() - 1.0).abs() < 1e-12);
    assert!(worst.0 < 1e-6 && worst.1 < 1e-6, "{worst:?}");
    assert!(r.points[..bif].iter().all(|p| p.unstable == Some(0)));
}
