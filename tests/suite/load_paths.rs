//! Equilibrium paths by arclength continuation ([`gmsm_mechanism::path`]): a cantilever's tip
//! load path against the elastica on every point.

use crate::common;

use common::{OneLink, STEEL_STRIP_EI as EI, rk4_march};
use gmsm_mechanism::model::PathSettings;
use gmsm_mechanism::path::trace_path;
use gmsm_mechanism::results::{PathResult, PointKind};

const L: f64 = 0.5;

fn cantilever(force: f64, step: f64) -> String {
    OneLink {
        name: "tip_path",
        analysis: format!("kind = \"static\"\nsubintervals = 4\nstep = {step}"),
        link: ("beam", L),
        tip_keys: format!("force = [0.0, {force}]"),
        tables: r#"[[probes]]
name = "tip"
at = "beam.end"
quantities = ["dx", "dy", "psi"]"#
            .into(),
        ..Default::default()
    }
    .toml()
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
        let rate = |_: f64, z: [f64; 4]| [z[1], -f * z[0].cos() / EI, z[0].cos(), z[0].sin()];
        rk4_march(rate, 0.0, [0.0, kappa0, 0.0, 0.0], h, steps)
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
        &gmsm_mechanism::model::PathSettings {
            stop: Some(gmsm_mechanism::model::PathStop { output: "nope.dy".into(), min: 0.0, max: 1.0 }),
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

/// A pinned column on a roller: the test strip pinned at the origin, its end on a roller along
/// x pushed by `push` N (negative: compression), static on 4 subintervals at `d = 0.0025`, with
/// probes `tip.dx`, `mid.dy` and `root.psi`, and `tables` (loads, `[path]`).
fn column(push: f64, tables: &str) -> String {
    OneLink {
        name: "column",
        analysis: "kind = \"static\"\nsubintervals = 4\nstep = 0.0025".into(),
        root: ("root", "free"),
        link: ("beam", L),
        tables: format!(
            "[[probes]]\nname = \"tip\"\nat = \"beam.end\"\nquantities = [\"dx\"]\n\
             [[probes]]\nname = \"mid\"\nat = {{ link = \"beam\", u = 0.5 }}\nquantities = [\"dy\"]\n\
             [[probes]]\nname = \"root\"\nat = \"beam.start\"\nquantities = [\"psi\"]\n{tables}"
        ),
        ..Default::default()
    }
    .toml()
    .replace(
        "kind = \"free\"\nends = [\"beam.end\"]",
        &format!("kind = \"slider\"\nends = [\"beam.end\"]\naxis = [1.0, 0.0]\nforce = {push:?}"),
    )
}

/// A perfect pinned column on a roller, `P` up to 2.5 `P_cr`: the straight branch's bifurcation
/// at `P_cr` located, the path switched onto the buckled branch there, and every point on it
/// against the elliptic-integral elastica; the straight column beyond `P_cr` unstable.
#[test]
fn perfect_column_bifurcates_at_p_cr_and_follows_the_elastica() {
    let p_cr = std::f64::consts::PI.powi(2) * EI / (L * L);
    let text = column(-2.5 * p_cr, "");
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

/// The imperfect pinned column: on a roller under `p` (N, compression) with a lateral force `q`
/// (N, up) at mid-span, inextensible. By symmetry the half from the pin (moment-free, angle
/// `psi0`) to mid-span (level tangent) carries the pin's reaction `(p, −q/2)`, so that
/// `EI ψ' = −p y − (q/2) x`; marched by RK4. Returns ψ, x and y at mid-span.
fn half_column(p: f64, q: f64, psi0: f64) -> [f64; 3] {
    let rate = |_: f64, z: [f64; 3]| [z[2].cos(), z[2].sin(), (-p * z[1] - 0.5 * q * z[0]) / EI];
    let steps = 1000;
    let z = rk4_march(rate, 0.0, [0.0, 0.0, psi0], 0.5 * L / steps as f64, steps);
    [z[2], z[0], z[1]]
}

/// The root of `f` between `a` and `b` (of opposite signs), by bisection.
fn bisect(f: impl Fn(f64) -> f64, (mut a, mut b): (f64, f64)) -> f64 {
    let fa = f(a);
    for _ in 0..60 {
        let c = 0.5 * (a + b);
        if f(c) * fa > 0.0 { a = c } else { b = c }
    }
    0.5 * (a + b)
}

/// The imperfect column's equilibrium branch from unloaded, as `(psi0, p)` pairs: continued in
/// the pin angle, which grows along it (the load does not: it levels off near `P_cr`), from
/// its value under `q` alone to `p_max`.
fn imperfect_branch(q: f64, p_max: f64) -> Vec<(f64, f64)> {
    let start = q * L * L / (16.0 * EI);
    let mut branch = vec![(start, 0.0)];
    let mut psi0 = start;
    while branch.last().unwrap().1 < p_max {
        psi0 = if psi0 < 0.05 { psi0 * 1.05 } else { psi0 + 0.01 };
        let p0 = branch.last().unwrap().1;
        // At a fixed pin angle the mid-span angle falls as the load grows.
        let p = bisect(|p| half_column(p, q, psi0)[0], (p0, 2.0 * p0 + 50.0));
        branch.push((psi0, p));
    }
    branch
}

/// A pinned column on a roller with a small lateral force at mid-span held at full value, its
/// axial load the path's (`[path] loads`), at the default path steps, for imperfections of
/// 1e-3, 1e-2 and 0.1 N (1e-5 to 1e-3 of `P_cr`): the path stays on the imperfect column's
/// one stable branch up to 4 `P_cr` (every point against the imperfect elastica above), with
/// no bifurcation near `P_cr`. It once jumped there to the nearly straight, unstable branch,
/// labelling a bifurcation at 1.002 `P_cr`. The one event is where the roller passes the pin
/// (the shortening is the length): there `J` is singular on the path, as for the perfect
/// column, and beyond it the count is 1.
#[test]
fn imperfect_column_stays_on_its_branch_at_the_default_steps() {
    let p_cr = std::f64::consts::PI.powi(2) * EI / (L * L);
    for q in [1e-3, 1e-2, 0.1] {
        let nudge = format!(
            "[[loads]]\nname = \"nudge\"\nlink = \"beam\"\nu = 0.5\nforce = [0.0, {q:?}]\n[path]\nloads = [\"tip\"]\n"
        );
        let model = gmsm_mechanism::scene::from_toml(&column(-4.0 * p_cr, &nudge), "<imperfect>").unwrap();
        let r = trace_path(&model, model.path.as_ref().unwrap()).unwrap_or_else(|e| panic!("{e}"));
        let branch = imperfect_branch(q, 4.05 * p_cr);
        let (lambda, w, dx) =
            (r.column("lambda").unwrap(), r.column("mid.dy").unwrap(), r.column("tip.dx").unwrap());
        let mut worst = 0.0f64;
        for k in 0..r.points.len() {
            let p = 4.0 * p_cr * lambda[k];
            let j = branch.iter().position(|b| b.1 >= p).expect("within the branch");
            let bracket = (branch[j.saturating_sub(1)].0, branch[j].0);
            let psi0 = if j == 0 { branch[0].0 } else { bisect(|s| half_column(p, q, s)[0], bracket) };
            let [_, x, y] = half_column(p, q, psi0);
            worst = worst.max((w[k] - y).abs()).max((dx[k] - (2.0 * x - L)).abs());
        }
        let events: Vec<String> = r
            .points
            .iter()
            .zip(&dx)
            .filter(|(p, _)| p.kind != PointKind::Regular)
            .map(|(p, dx)| {
                format!("{:?} at P/P_cr {:.6} (shortening/L {:.6})", p.kind, 4.0 * p.lambda, -dx / L)
            })
            .collect();
        println!(
            "q = {q:e} N: {} points, mid-span at 4 P_cr {:.6} L; largest difference from the imperfect elastica {worst:.1e} m; {events:?}",
            r.points.len(),
            w.last().unwrap() / L
        );
        assert!(r.stop.starts_with("the end value"), "{}", r.stop);
        // Largest next to P_cr, where the deflection changes 1e4 times faster than the load.
        assert!(worst < 2e-8, "{worst:e}");
        for (p, dx) in r.points.iter().zip(&dx) {
            match p.kind {
                PointKind::Limit => panic!("a limit point at λ = {}", p.lambda),
                PointKind::Bifurcation => {
                    assert!((-dx / L - 1.0).abs() < 1e-3, "a bifurcation at {}", 4.0 * p.lambda)
                }
                _ if -dx / L < 0.999 => assert_eq!(p.unstable, Some(0), "stable at {}", 4.0 * p.lambda),
                _ => {}
            }
        }
    }
}

/// The polynomial through `(x[i], y[i])` for `i` in `nodes`, at `at` (Lagrange's form).
fn lagrange(x: &[f64], y: &[f64], nodes: &[usize], at: f64) -> f64 {
    nodes
        .iter()
        .map(|&i| {
            let basis: f64 =
                nodes.iter().filter(|&&j| j != i).map(|&j| (at - x[j]) / (x[i] - x[j])).product();
            y[i] * basis
        })
        .sum()
}

/// The indices of a path's limit points.
fn limit_points(r: &PathResult) -> Vec<usize> {
    (0..r.points.len()).filter(|&k| r.points[k].kind == PointKind::Limit).collect()
}

/// `∫ F dδ` over the points `(δ_k, F_k)` (δ rising), each interval by the cubic through it and
/// its two neighbours (one-sided at the ends): fourth order on a smooth curve.
fn work_along(delta: &[f64], force: &[f64]) -> Vec<f64> {
    let n = delta.len();
    let mut work = vec![0.0; n];
    for k in 0..n - 1 {
        let first = k.saturating_sub(1).min(n.saturating_sub(4));
        let nodes: Vec<usize> = (first..(first + 4).min(n)).collect();
        // Gauss-Legendre with 3 points on [δ_k, δ_k+1] of the Lagrange cubic (exact).
        let (a, b) = (delta[k], delta[k + 1]);
        let cubic = |x: f64| lagrange(delta, force, &nodes, x);
        let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
        let r = (0.6f64).sqrt();
        let integral =
            half * (5.0 * cubic(mid - r * half) + 8.0 * cubic(mid) + 5.0 * cubic(mid + r * half)) / 9.0;
        work[k + 1] = work[k] + integral;
    }
    work
}

/// The shipped bistable beam (a cosine arch between clamps, Q = 3, stretching) under its apex
/// load, along its `[path]`: from unloaded through the load maximum (snap-through) and the
/// minimum to past the second stable state, continuously; a damped dynamic run under a load
/// above the maximum snaps through and settles on the path's far branch; the strain energy
/// along it equals the work of the load to 1e-6.
#[test]
fn bistable_beam_path_snaps_through_both_limit_points_and_its_energy_is_the_work_done() {
    let text = gmsm_mechanism::builtin::text("bistable_beam").unwrap();
    let model = gmsm_mechanism::scene::from_toml(text, "<bistable>").unwrap_or_else(|e| panic!("{e}"));
    let settings = model.path.clone().expect("a [path]");
    let r = trace_path(&model, &settings).unwrap_or_else(|e| panic!("{e}"));
    let (force, dy) = (r.column("lambda").unwrap(), r.column("apex.dy").unwrap());
    let strain: Vec<f64> = r.points.iter().map(|p| p.equilibrium.strain_energy).collect();
    let limits = limit_points(&r);
    for &k in &limits {
        eprintln!("limit point: F = {:+.6} N at apex dy = {:+.6e} m", force[k], dy[k]);
    }
    eprintln!(
        "{} points, {} ({} Newton iterations, {:.2} s)",
        r.points.len(),
        r.stop,
        r.newton_iterations,
        r.wall_time
    );
    assert!(r.stop.starts_with("apex.dy"), "{}", r.stop);
    assert_eq!(limits.len(), 2, "both limit points");
    let (top, bottom) = (force[limits[0]], force[limits[1]]);
    assert!(top > 50.0 && bottom < -15.0 && dy[limits[0]] > dy[limits[1]], "{top} {bottom}");
    // Continuous: the apex goes down steadily, by at most a tenth of the rise a step.
    let rise = 1.2e-3;
    for k in 1..r.points.len() {
        assert!(dy[k] <= dy[k - 1] + 1e-12 && dy[k - 1] - dy[k] < 0.1 * rise, "a jump at point {k}");
    }
    // Stability: stable at the start and on the far branch; the count of unstable directions
    // changes by one at each limit point, and nowhere but at limit and bifurcation points.
    let unstable: Vec<usize> = r.points.iter().map(|p| p.unstable.expect("counted")).collect();
    let events: Vec<usize> = (0..r.points.len())
        .filter(|&k| matches!(r.points[k].kind, PointKind::Limit | PointKind::Bifurcation))
        .collect();
    eprintln!(
        "unstable count changes at: {}",
        events
            .iter()
            .map(|&k| format!(
                "{:?} {:+.4} N ({}->{})",
                r.points[k].kind,
                force[k],
                unstable[k - 1],
                unstable[k + 1]
            ))
            .collect::<Vec<_>>()
            .join(", ")
    );
    assert_eq!((unstable[0], *unstable.last().unwrap()), (0, 0));
    for &k in &limits {
        assert_eq!(unstable[k - 1].abs_diff(unstable[k + 1]), 1, "the count switches at the limit point {k}");
    }
    for k in 1..r.points.len() {
        let at_event = events.contains(&k) || events.contains(&(k - 1));
        assert!(unstable[k] == unstable[k - 1] || at_event, "the count changes at point {k}, not an event");
    }
    // The second stable state: where the force returns to zero after the minimum.
    let k2 =
        (limits[1]..r.points.len() - 1).find(|&k| force[k] <= 0.0 && force[k + 1] > 0.0).expect("a zero");
    let second = dy[k2] + (dy[k2 + 1] - dy[k2]) * force[k2] / (force[k2] - force[k2 + 1]);
    eprintln!("second stable state: apex dy = {second:.6e} m ({:.3} rises)", second / rise);
    assert!((-2.0 * rise..-1.5 * rise).contains(&second), "{second}");
    // The energy: on the regular points (a located point sits a hair from a neighbour).
    let keep: Vec<usize> = (0..r.points.len())
        .filter(|&k| matches!(r.points[k].kind, PointKind::Regular | PointKind::Start | PointKind::End))
        .collect();
    let delta: Vec<f64> = keep.iter().map(|&k| -dy[k]).collect();
    let f: Vec<f64> = keep.iter().map(|&k| force[k]).collect();
    let work = work_along(&delta, &f);
    let scale = keep.iter().map(|&k| strain[k]).fold(0.0f64, f64::max);
    let worst = keep.iter().zip(&work).map(|(&k, w)| (strain[k] - w).abs()).fold(0.0f64, f64::max) / scale;
    eprintln!("strain energy against the work of the load: {worst:.1e} of the largest ({scale:.6e} J)");
    assert!(worst < 1e-6, "{worst}");

    // Under 60 N, above the maximum, a damped dynamic run from the unloaded beam snaps through
    // and settles where the path's far branch carries 60 N (by the cubic through the four
    // path points around it): the same equilibrium, reached through inertia.
    let load = 60.0;
    let far: Vec<usize> = keep.iter().copied().filter(|&k| k > limits[1]).collect();
    let j = far.windows(2).position(|w| force[w[0]] <= load && force[w[1]] > load).expect("60 N beyond");
    let nodes = &far[j - 1..j + 3];
    let on_path = lagrange(&force, &dy, nodes, load);
    let path_table = text.find("# Every point's unstable count").expect("the [path] comment");
    let probes = text.find("[[probes]]").expect("probes");
    let dynamic = format!("{}{}", &text[..path_table], &text[probes..])
        .replace(
            "kind = \"static\"\nsubintervals = 4",
            "kind = \"dynamic\"\nt_end = 0.01\ndt = 1e-5\nintegrator = { kind = \"generalized_alpha\", rho_inf = 0.7 }",
        )
        .replace("axial = true\n", "axial = true\ndamping = [77.0, 77.0]     # N s/m^2: 0.3 of critical in the first mode\n")
        .replace("force = [0.0, -1.0]", &format!("force = [0.0, {}]", -load));
    let run =
        common::run(gmsm_mechanism::scene::from_toml(&dynamic, "<snap>").unwrap_or_else(|e| panic!("{e}")));
    let apex = common::col(&run, "apex.dy");
    let settled = *apex.last().unwrap();
    let lowest = apex.iter().fold(0.0f64, |a, &v| a.min(v));
    let still = apex[apex.len() * 9 / 10..].iter().fold(0.0f64, |a, &v| a.max((v - settled).abs()));
    eprintln!(
        "dynamic snap under {load} N: apex down to {lowest:.6e} m, settled at {settled:.9e} m (last ms within {still:.1e}); the path: {on_path:.9e} m"
    );
    assert!(lowest < dy[limits[1]], "it snapped through");
    assert!(still < 1e-10, "{still}");
    assert!((settled - on_path).abs() < 1e-9, "{settled} vs {on_path}");
}

/// Lee's frame (SI): two members of 1.2 m, E = 7.2e9 Pa, A = 6 cm², I = 2 cm⁴ (EI = 144 N m²),
/// stretching, pinned to the ground at the column's foot and at the beam's far end, welded at
/// the corner; 1 kN (the unit of λ) down at 0.24 m from the corner.
fn lee_frame(step: f64) -> String {
    format!(
        r#"
[scene]
name = "lee_frame"
[analysis]
kind = "static"
subintervals = 10
step = {step}
[materials.m]
E = 7.2e9
rho = 7850.0
[sections.s]
A = 6e-4
I = 2e-8
[[links]]
name = "column"
length = 1.2
material = "m"
section = "s"
start = [0.0, 0.0]
angle_deg = 90.0
axial = true
[[links]]
name = "beam"
length = 1.2
material = "m"
section = "s"
start = [0.0, 1.2]
axial = true
[[joints]]
name = "foot"
kind = "ground"
ends = ["column.start"]
rotation = "free"
[[joints]]
name = "corner"
kind = "weld"
ends = ["column.end", "beam.start"]
[[joints]]
name = "support"
kind = "ground"
ends = ["beam.end"]
rotation = "free"
[[loads]]
name = "P"
link = "beam"
u = 0.2
force = [0.0, -1000.0]
[path]
to = 2.0
max_points = 400
stability = false
[[probes]]
name = "load"
at = {{ link = "beam", u = 0.2 }}
quantities = ["dx", "dy"]
"#
    )
}

/// Lee's frame traced to the end without a jump: the load rises to its maximum (snap-through),
/// the load point's deflection then turns back twice (snap-back) while the load falls to its
/// minimum, and the load rises again past its first maximum to 2 kN; the maximum is the
/// 1.85 kN (`P L²/EI = 18.5`) reported for this frame, converged in the RK4 step.
#[test]
fn lee_frame_is_traced_through_snap_through_and_snap_back() {
    let along = |step: f64| {
        let model =
            gmsm_mechanism::scene::from_toml(&lee_frame(step), "<lee>").unwrap_or_else(|e| panic!("{e}"));
        trace_path(&model, model.path.as_ref().expect("a [path]")).unwrap_or_else(|e| panic!("{e}"))
    };
    let r = along(0.0025);
    let (p, dx, dy) =
        (r.column("lambda").unwrap(), r.column("load.dx").unwrap(), r.column("load.dy").unwrap());
    let limits = limit_points(&r);
    for &k in &limits {
        eprintln!("limit point: P = {:+.6} kN at the load point ({:+.4}, {:+.4}) m", p[k], dx[k], dy[k]);
    }
    eprintln!(
        "{} points, {} ({} Newton iterations, {:.2} s)",
        r.points.len(),
        r.stop,
        r.newton_iterations,
        r.wall_time
    );
    assert!(r.stop.starts_with("the end value"), "{}", r.stop);
    assert_eq!(limits.len(), 2, "the maximum and the minimum of the load");
    let (top, bottom) = (p[limits[0]], p[limits[1]]);
    assert!((top / 1.85 - 1.0).abs() < 0.01, "{top}");
    assert!(bottom < 0.0, "{bottom}");
    // Snap-back: between the two limit points the deflection -dy has a maximum, then a minimum.
    let turns: Vec<usize> =
        (limits[0] + 1..limits[1]).filter(|&k| (dy[k] - dy[k - 1]) * (dy[k + 1] - dy[k]) < 0.0).collect();
    eprintln!(
        "snap-back: the deflection turns at {:?} m",
        turns.iter().map(|&k| format!("{:.4} (P = {:+.4} kN)", -dy[k], p[k])).collect::<Vec<_>>()
    );
    assert_eq!(turns.len(), 2, "{turns:?}");
    // Without a jump: the load point moves at most a twelfth of a member a point.
    for k in 1..r.points.len() {
        let moved = (dx[k] - dx[k - 1]).hypot(dy[k] - dy[k - 1]);
        assert!(moved < 0.1, "a jump of {moved} m at point {k}");
    }
    // The maximum is converged in the RK4 step.
    let fine = along(0.00125);
    let fine_top = fine.points[*limit_points(&fine).first().expect("a limit point")].lambda;
    eprintln!("maximum at step 0.0025: {top:.10} kN, at 0.00125: {fine_top:.10} kN");
    assert!((top - fine_top).abs() < 1e-6 * top, "{top} {fine_top}");
}

/// `[path] loads` names what `λ` scales; the rest is a preload at full value all along. The
/// cantilever under its own weight (not named) and a tip force (named): at every point the
/// path agrees with a direct static solve of the scene with the weight and `λ` times the tip
/// force; at `λ = 0` it is the weight's own deflection. The same with a `[[loads]]` entry named
/// and another not, and a name that is no load is a located error.
#[test]
fn a_path_scales_only_the_loads_it_names() {
    let gravity =
        |text: String| text.replace("kind = \"static\"", "kind = \"static\"\ngravity = [0.0, -9.81]");
    let tip = -20.0;
    let with_path = gravity(cantilever(tip, 0.0025)) + "[path]\nloads = [\"tip\"]\nstability = false\n";
    let model = gmsm_mechanism::scene::from_toml(&with_path, "<preload>").unwrap_or_else(|e| panic!("{e}"));
    let r = trace_path(&model, model.path.as_ref().unwrap()).unwrap_or_else(|e| panic!("{e}"));
    let (lambda, dy) = (r.column("lambda").unwrap(), r.column("tip.dy").unwrap());
    let direct = |force: f64| {
        let m = gmsm_mechanism::scene::from_toml(&gravity(cantilever(force, 0.0025)), "<direct>").unwrap();
        gmsm_mechanism::statics::solve_static(&m).unwrap().probe("tip.dy").unwrap()
    };
    let mut worst = 0.0f64;
    for k in (0..r.points.len()).step_by(3).chain([r.points.len() - 1]) {
        let d = direct(lambda[k] * tip);
        worst = worst.max((dy[k] - d).abs());
    }
    println!(
        "weight fixed, tip force scaled: {} points, tip dy at λ = 0 {:.9e} m, at 1 {:.9e} m; largest difference from direct solves {worst:.1e} m",
        r.points.len(),
        dy[0],
        dy.last().unwrap()
    );
    assert!(dy[0] < -1e-3, "the weight acts at λ = 0: {}", dy[0]);
    assert!(worst < 1e-9, "{worst:e}");

    // Two point loads, one named.
    let two = cantilever(0.0, 0.0025)
        + "[[loads]]\nname = \"pre\"\nlink = \"beam\"\nu = 0.5\nforce = [0.0, -5.0]\n\
           [[loads]]\nname = \"push\"\nlink = \"beam\"\nu = 0.75\nforce = [0.0, -3.0]\n\
           [path]\nloads = [\"push\"]\nto = 2.0\nstability = false\n";
    let model = gmsm_mechanism::scene::from_toml(&two, "<two>").unwrap_or_else(|e| panic!("{e}"));
    let r = trace_path(&model, model.path.as_ref().unwrap()).unwrap_or_else(|e| panic!("{e}"));
    let end = r.column("tip.dy").unwrap().last().copied().unwrap();
    let doubled = two.replace("force = [0.0, -3.0]", "force = [0.0, -6.0]");
    let doubled = &doubled[..doubled.find("[path]").unwrap()];
    let m = gmsm_mechanism::scene::from_toml(doubled, "<doubled>").unwrap();
    let d = gmsm_mechanism::statics::solve_static(&m).unwrap().probe("tip.dy").unwrap();
    let start = r.column("tip.dy").unwrap()[0];
    println!(
        "point loads: tip dy at λ = 0 {start:.9e} m (the preload), at λ = 2 {end:.9e} m, direct {d:.9e} m"
    );
    assert!(start < -1e-3 && (end - d).abs() < 1e-9, "{start} {end} {d}");

    for (names, says) in
        [("[\"nothing\"]", "nothing is named"), ("[\"root\"]", "applies no force"), ("[]", "names no load")]
    {
        let bad = two.replace("loads = [\"push\"]", &format!("loads = {names}"));
        let e = gmsm_mechanism::scene::from_toml(&bad, "<bad>").unwrap_err().to_string();
        assert!(e.contains("path") && e.contains("loads") && e.contains(says), "{e}");
    }
}
