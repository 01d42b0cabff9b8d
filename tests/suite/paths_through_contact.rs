//! Load paths through contact onset and lift-off, and through a joint stop closing: each
//! switch is a point of kind `contact` where the stop's gap and its force are both zero, and on
//! either side the path is the equilibrium of the mechanism with the stop open or closed.
//! A frictionless flat under a tip that carries a point load freezes the shape: from the
//! contact on, the flat takes every further newton, so its force is exactly the load less the
//! load at contact.

use crate::contact::{EI, floor, free_tip, leaf, solve};
use crate::stops::hub;
use gmsm_mechanism::path::trace_path;
use gmsm_mechanism::results::{PathResult, PointKind};
use gmsm_mechanism::scene::from_toml;

fn trace(text: &str) -> PathResult {
    let model = from_toml(text, "<contact path>").unwrap_or_else(|e| panic!("{e}"));
    let settings = model.path.clone().expect("a [path] table");
    trace_path(&model, &settings).unwrap_or_else(|e| panic!("{e}"))
}

/// The points of kind `contact`.
fn switches(r: &PathResult) -> Vec<usize> {
    (0..r.points.len()).filter(|&k| r.points[k].kind == PointKind::Contact).collect()
}

fn column(r: &PathResult, name: &str) -> Vec<f64> {
    r.column(name).unwrap_or_else(|| panic!("no column {name}: {:?}", r.columns()))
}

#[test]
fn a_tip_load_presses_a_cantilever_onto_a_flat_and_from_the_contact_on_the_flat_takes_the_rest() {
    let (p, gap) = (0.005, 0.05);
    let text = leaf(&free_tip([0.0, -p], Some("floor")), &floor(-gap)) + "[path]\nto = 1.0\n";
    let r = trace(&text);
    eprintln!("{} points, {} Newton iterations, {}", r.points.len(), r.newton_iterations, r.stop);
    assert!(r.stop.contains("end value"), "{}", r.stop);
    let at = switches(&r);
    assert_eq!(at.len(), 1, "one contact onset");
    let k = at[0];
    let lambda_c = r.points[k].lambda;
    // The switch is where the free cantilever's tip reaches the flat: solved without it.
    let free = solve(&leaf(&free_tip([0.0, -lambda_c * p], None), ""));
    let reach = free.probe("tip.y").unwrap() + gap;
    // At small deflection 3 EI δ / (P L³).
    let linear = 3.0 * EI * gap / p;
    eprintln!("onset at λ = {lambda_c:.12} (linear {linear}); free tip there {reach:.2e} m off the flat");
    assert!(reach.abs() <= 1e-9, "{reach:e}");
    assert!((lambda_c - linear).abs() <= 0.01 * linear);
    let (y, force, lambda) = (column(&r, "tip.y"), column(&r, "tip.contact"), column(&r, "lambda"));
    for j in 0..r.points.len() {
        assert_eq!(r.points[j].unstable, Some(0), "point {j}");
        if j < k {
            assert!(y[j] > -gap && force[j] == 0.0, "point {j} apart: y {} force {}", y[j], force[j]);
        } else {
            let exact = (lambda[j] - lambda_c) * p;
            eprintln!(
                "λ {:.4}: tip {:.2e} m off, force {:e} (exact {exact:e})",
                lambda[j],
                y[j] + gap,
                force[j]
            );
            assert!((y[j] + gap).abs() <= 1e-12, "point {j} on the flat: {}", y[j] + gap);
            assert!((force[j] - exact).abs() <= 1e-9 * p, "point {j}: {} against {exact}", force[j]);
        }
    }
    // The end point is the static solve of the scene.
    let end = solve(&text);
    assert!((end.contacts[0].force - force[force.len() - 1]).abs() <= 1e-12 * p);
    // Following one side's smooth branch at a time, the switch costs what a step does.
    assert!(r.newton_iterations <= 30, "{}", r.newton_iterations);
}

#[test]
fn a_tip_resting_on_a_flat_under_its_weight_lifts_off_when_the_pull_matches_the_contact_force() {
    let (q, gap) = (1e-3, 0.005);
    // A light leaf (rho 1 kg/m³: sag q L⁴ / 8 EI = 12 mm unheld) on a flat 5 mm below its tip,
    // pulled up at the tip: the path scales the pull only, the weight stays.
    let text = leaf(&free_tip([0.0, q], Some("floor")), &floor(-gap))
        .replace("rho = 1000.0", "rho = 1.0")
        .replace("subintervals = 4", "subintervals = 4\ngravity = [0.0, -9.81]")
        + "[path]\nto = 1.0\nloads = [\"tip\"]\n";
    let r = trace(&text);
    let at = switches(&r);
    assert_eq!(at.len(), 1, "one lift-off");
    let k = at[0];
    let force = column(&r, "tip.contact");
    // While it rests on the flat the shape is frozen: the pull λ q comes off the contact force.
    let n0 = force[0];
    let small = 3.0 * 9.81e-4 / 8.0 - 3.0 * EI * gap;
    eprintln!("resting force {n0:e} (small deflection {small:e}); lift-off at λ = {}", r.points[k].lambda);
    assert!((n0 - small).abs() <= 0.02 * small);
    assert!((r.points[k].lambda - n0 / q).abs() <= 1e-9, "{} against {}", r.points[k].lambda, n0 / q);
    let (y, lambda) = (column(&r, "tip.y"), column(&r, "lambda"));
    for j in 0..r.points.len() {
        if j <= k {
            assert!((force[j] - (n0 - lambda[j] * q)).abs() <= 1e-9 * q && (y[j] + gap).abs() <= 1e-12);
        } else {
            assert!(force[j] == 0.0 && y[j] > -gap, "point {j} lifted off");
        }
    }
    // After lift-off it is the cantilever without the flat.
    let last = r.points.last().unwrap();
    let apart = solve(&text.replace("\ntouches = \"floor\"", "").replace("loads = [\"tip\"]", ""));
    let off = (last.equilibrium.probe("tip.y").unwrap() - apart.probe("tip.y").unwrap()).abs();
    eprintln!("end tip against the leaf without the flat: {off:.2e} m");
    assert!(off <= 1e-10, "{off:e}");
}

#[test]
fn a_sprung_hub_closes_its_stop_where_the_spring_moment_reaches_it_and_stays_stable() {
    let (k, m, limit) = (0.05, 0.02, 0.3);
    let r = trace(&(hub(k, &format!("[-inf, {limit}]"), m) + "[path]\nto = 1.0\n"));
    let at = switches(&r);
    assert_eq!(at.len(), 1);
    let lambda_c = r.points[at[0]].lambda;
    // The hub turns λ M / k until the stop.
    eprintln!("stop closes at λ = {lambda_c:.12} (exact {})", k * limit / m);
    assert!((lambda_c - k * limit / m).abs() <= 1e-9);
    let (travel, stop, lambda) = (column(&r, "hub.travel"), column(&r, "hub.stop"), column(&r, "lambda"));
    for j in 0..r.points.len() {
        assert_eq!(r.points[j].unstable, Some(0));
        let (t, s) = if lambda[j] <= lambda_c {
            (lambda[j] * m / k, 0.0)
        } else {
            (limit, -(lambda[j] * m - k * limit))
        };
        assert!(
            (travel[j] - t).abs() <= 1e-9 && (stop[j] - s).abs() <= 1e-9 * m,
            "point {j}: {} {}",
            travel[j],
            stop[j]
        );
    }
    assert!(!r.points.iter().any(|p| matches!(p.kind, PointKind::Limit | PointKind::Bifurcation)));
}

/// The end state `[ψ, x, y]` of an inextensible leaf of length `l` and stiffness `ei` from
/// `root` (`[ψ, x, y]`), loaded only by the force `f` at the point `p` (rigidly attached beyond
/// the end, or the end itself): `EI ψ' = (p − r) × f`, by fine RK4 along the arc.
fn elastica_end(root: [f64; 3], l: f64, ei: f64, p: [f64; 2], f: [f64; 2]) -> [f64; 3] {
    let rate = |s: [f64; 3]| {
        let m = (p[0] - s[1]) * f[1] - (p[1] - s[2]) * f[0];
        [m / ei, s[0].cos(), s[0].sin()]
    };
    let steps = 4000;
    let h = l / steps as f64;
    let mut s = root;
    let add = |a: [f64; 3], b: [f64; 3], k: f64| [a[0] + k * b[0], a[1] + k * b[1], a[2] + k * b[2]];
    for _ in 0..steps {
        let k1 = rate(s);
        let k2 = rate(add(s, k1, h / 2.0));
        let k3 = rate(add(s, k2, h / 2.0));
        let k4 = rate(add(s, k3, h));
        for i in 0..3 {
            s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    s
}

/// Newton on two unknowns `x` by forward differences until `f(x)` is below `tol`.
fn newton2(mut x: [f64; 2], f: impl Fn([f64; 2]) -> [f64; 2], tol: f64) -> [f64; 2] {
    for _ in 0..30 {
        let r = f(x);
        if r[0].abs().max(r[1].abs()) < tol {
            break;
        }
        let d = [1e-7 * x[0].abs().max(1e-3), 1e-7 * x[1].abs().max(1e-3)];
        let (a, b) = (f([x[0] + d[0], x[1]]), f([x[0], x[1] + d[1]]));
        let j = [[(a[0] - r[0]) / d[0], (b[0] - r[0]) / d[1]], [(a[1] - r[1]) / d[0], (b[1] - r[1]) / d[1]]];
        let det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
        x[0] -= (j[1][1] * r[0] - j[0][1] * r[1]) / det;
        x[1] -= (j[0][0] * r[1] - j[1][0] * r[0]) / det;
    }
    x
}

/// The left finger of the shipped gripper by single shooting along its elastica (fine RK4 from
/// the clamped jaw), independent of the scene's solver: the leaf of length `L` and bending
/// stiffness `EI` stands upright on its jaw at `x_jaw`; its rigid pad of length `p` points along
/// the leaf's tip tangent turned by −90°, and the cylinder (centre `c`, radius `R`) pushes its
/// end along the normal with force `N`. Unknowns: where on the cylinder the pad ends (angle
/// `φ`) and `N`; the moment at arc length `s` is `(P − r(s)) × F`. Returns `(N, P)`.
fn gripper_finger(x_jaw: f64, guess: (f64, f64)) -> (f64, [f64; 2]) {
    let (l, ei, pad, c, radius) = (0.06, 200e9 * 0.010 * 0.0005f64.powi(3) / 12.0, 0.01, [0.0, 0.06], 0.01);
    let on_cylinder = |phi: f64| [c[0] + radius * phi.cos(), c[1] + radius * phi.sin()];
    // The pad end the shape reaches, less the assumed one.
    let miss = |phi: f64, n: f64| -> [f64; 2] {
        let p = on_cylinder(phi);
        let s =
            elastica_end([std::f64::consts::FRAC_PI_2, x_jaw, 0.0], l, ei, p, [n * phi.cos(), n * phi.sin()]);
        let end = [s[1] + pad * s[0].sin(), s[2] - pad * s[0].cos()];
        [end[0] - p[0], end[1] - p[1]]
    };
    let [phi, n] = newton2([guess.0, guess.1], |x| miss(x[0], x[1]), 1e-15);
    (n, on_cylinder(phi))
}

#[test]
fn the_shipped_gripper_touches_at_half_stroke_and_grips_as_its_fingers_elastica_says() {
    let text = gmsm_mechanism::builtin::text("gripper_grasp").unwrap();
    let r = trace(text);
    assert!(r.stop.contains("end value"), "{}", r.stop);
    // Before contact the jaws carry the rigid fingers: both pads touch at 10 mm of the 20 mm.
    let at = switches(&r);
    assert_eq!(at.len(), 2, "each pad touches once");
    for &k in &at {
        assert!((r.points[k].lambda - 0.5).abs() <= 1e-9, "{}", r.points[k].lambda);
    }
    let (stroke, left, right) =
        (column(&r, "stroke.dx"), column(&r, "left_tip.contact"), column(&r, "right_tip.contact"));
    let (x, y) = (column(&r, "left_pad_tip.x"), column(&r, "left_pad_tip.y"));
    let mut worst: f64 = 0.0;
    for j in 0..r.points.len() {
        assert_eq!(r.points[j].unstable, Some(0));
        // Symmetric: the two pads push alike.
        assert!((left[j] - right[j]).abs() <= 1e-9 * left[j].abs() + 1e-12, "{} {}", left[j], right[j]);
        if stroke[j] <= 0.01 + 1e-9 {
            assert!(left[j].abs() <= 1e-12);
            continue;
        }
        let phi = (y[j] - 0.06).atan2(x[j]);
        let (n, p) = gripper_finger(-0.03 + stroke[j], (phi, left[j]));
        let error = ((left[j] - n) / n).abs();
        eprintln!(
            "stroke {:.4} mm: grip {:.9} N (elastica {n:.9}), pad end off by {:.1e} m",
            stroke[j] * 1e3,
            left[j],
            (x[j] - p[0]).hypot(y[j] - p[1])
        );
        worst = worst.max(error);
        assert!((x[j] - p[0]).hypot(y[j] - p[1]) <= 1e-9);
    }
    eprintln!("worst grip force error {worst:.1e}");
    assert!(worst <= 1e-8, "{worst:e}");
}

#[test]
fn a_tip_pressed_onto_a_rough_floor_sticks_while_its_root_is_pushed_until_the_friction_reaches_mu_n() {
    let (p, gap, mu, push) = (0.005, 0.05, 0.3, 0.1);
    // The leaf's tip pressed onto the floor by a held 5 mN (a preload), its clamped root pushed
    // along x by up to 0.1 m: the path scales the push only.
    let text = leaf(&free_tip([0.0, -p], Some("floor")), &(floor(-gap) + &format!("\nfriction = {mu}")))
        + &format!(
            "[[initial.hold]]\nat = \"leaf.start\"\ndx = {push}\n[path]\nto = 1.0\nloads = [\"leaf.start\"]\n"
        );
    let r = trace(&text);
    assert!(r.stop.contains("end value"), "{}", r.stop);
    let at = switches(&r);
    assert_eq!(at.len(), 1, "one switch, stick to slip");
    let k = at[0];
    let (x, force, friction, slip, lambda) = (
        column(&r, "tip.x"),
        column(&r, "tip.contact"),
        column(&r, "tip.friction"),
        column(&r, "tip.slip"),
        column(&r, "lambda"),
    );
    // The start rests where the frictionless press put it; the tip sticks there while the force
    // along the floor grows, and slides with it at mu N from the switch on.
    let stuck = x[0];
    for j in 0..r.points.len() {
        assert_eq!(r.points[j].unstable, Some(0), "point {j}");
        if j <= k {
            assert!(
                (x[j] - stuck).abs() <= 1e-12 && slip[j].abs() <= 1e-12,
                "point {j} stuck: {} {}",
                x[j],
                slip[j]
            );
            assert!(friction[j].abs() <= mu * force[j] * (1.0 + 1e-9), "point {j}");
        } else {
            assert!(
                (friction[j].abs() - mu * force[j]).abs() <= 1e-9 * mu * force[j],
                "point {j} slides at mu N"
            );
            assert!(x[j] > stuck && slip[j] < 0.0, "point {j}: slides along +x (the tangent is -x)");
        }
    }
    let ratio = friction[k].abs() / force[k];
    eprintln!("slides at a push of {:.6e} m: friction/normal {ratio:.12} (mu {mu})", lambda[k] * push);
    assert!((ratio - mu).abs() <= 1e-9 * mu);
    // Independently: the leaf by its own shooting with its root pushed to the switch and its tip
    // pinned where it stuck: the pin's force, less the preload, is the floor's, at mu.
    let tip = [stuck, -gap];
    let root = [0.0, lambda[k] * push, 0.0];
    let f = newton2(
        [friction[k], force[k] - p],
        |f| {
            let e = elastica_end(root, 1.0, EI, tip, f);
            [e[1] - tip[0], e[2] - tip[1]]
        },
        1e-15,
    );
    let (normal, along) = (f[1] + p, f[0]);
    eprintln!(
        "pinned leaf: normal {normal:.12e} (path {:.12e}), along {along:.12e} (path {:.12e})",
        force[k], -friction[k]
    );
    // The stuck leaf is stiff along the floor (700 N/m: 1.07 mN at a push of 1.5 um), so the
    // along force is as exact as the tip's position is (1e-13 m is 7e-11 N).
    assert!((normal - force[k]).abs() <= 1e-8 * normal && (along + friction[k]).abs() <= 2e-7 * along.abs());
    // Beyond the switch the shape slides unchanged: the root's travel less the tip's is fixed.
    let end = r.points.len() - 1;
    assert!(((x[end] - stuck) - (lambda[end] - lambda[k]) * push).abs() <= 1e-9);
    // A static solve of the scene follows the same path and ends where it does.
    let solved = solve(&text);
    assert!(
        (solved.contacts[0].friction - friction[end]).abs() <= 1e-12
            && (solved.probe("tip.x").unwrap() - x[end]).abs() <= 1e-12
    );
}

#[test]
fn a_cylinder_moved_down_onto_a_cantilever_tip_touches_it_at_the_gap_and_then_bends_it_as_a_tip_load() {
    let (gap, travel, radius) = (0.02, 0.06, 0.01);
    // A pusher, a cylinder 20 mm in diameter whose lowest point is 20 mm above the tip, moved
    // 60 mm down at full value.
    let pusher = format!(
        "[[obstacles]]\nname = \"pusher\"\nkind = \"circle\"\ncenter = [1.0, {}]\nradius = {radius}\nmove = [0.0, -{travel}]",
        gap + radius
    );
    let text = leaf("kind = \"free\"\ntouches = \"pusher\"", &pusher) + "[path]\nto = 1.0\n";
    let r = trace(&text);
    assert!(r.stop.contains("end value"), "{}", r.stop);
    let at = switches(&r);
    assert_eq!(at.len(), 1);
    // The unloaded leaf does not move until the cylinder reaches it, at a third of the travel.
    assert!((r.points[at[0]].lambda - gap / travel).abs() <= 1e-9, "{}", r.points[at[0]].lambda);
    let (x, y, force, lambda) =
        (column(&r, "tip.x"), column(&r, "tip.y"), column(&r, "tip.contact"), column(&r, "lambda"));
    let mut worst: f64 = 0.0;
    for j in 0..r.points.len() {
        if j <= at[0] {
            assert!(y[j] == 0.0 && force[j].abs() <= 1e-12, "point {j}");
            continue;
        }
        // On the cylinder where it is now, and bent as the free leaf under its push (along the
        // cylinder's normal there).
        let c = [1.0, gap + radius - lambda[j] * travel];
        let d = [x[j] - c[0], y[j] - c[1]];
        let norm = d[0].hypot(d[1]);
        assert!((norm - radius).abs() <= 1e-10, "point {j}: {norm} from the centre");
        let push = [force[j] * d[0] / norm, force[j] * d[1] / norm];
        let free = solve(&leaf(&free_tip(push, None), ""));
        let off =
            (free.probe("tip.x").unwrap() - x[j]).abs().max((free.probe("tip.y").unwrap() - y[j]).abs());
        worst = worst.max(off);
        assert_eq!(r.points[j].equilibrium.contacts[0].penetration, 0.0, "point {j}");
    }
    eprintln!("tip against the free leaf under the cylinder's push: {worst:.1e} m");
    assert!(worst <= 1e-10, "{worst:e}");
    // The outputs place the cylinder where it was moved to.
    let last = &r.points.last().unwrap().equilibrium;
    let moved = serde_json::to_value(&last.obstacles[0]).unwrap();
    assert!((moved["center"][1].as_f64().unwrap() - (gap + radius - travel)).abs() <= 1e-15);
}

#[test]
fn a_path_whose_contact_can_neither_stick_nor_slide_stops_and_says_so() {
    // The rough floor's leaf, inextensible, with its root lowered past the floor: halfway it is
    // drawn straight against its stuck tip and lies flat along the floor (contact along its
    // length is not modelled), where the tip can neither stick nor slide on; the path ends
    // there with the reason, and a static solve says it too. (Stretching, it goes on: the test
    // below.)
    let text = leaf(&free_tip([0.0, -0.005], Some("floor")), &(floor(-0.05) + "\nfriction = 0.3"))
        + "[[initial.hold]]\nat = \"leaf.start\"\ndy = -0.1\n[path]\nto = 1.0\nloads = [\"leaf.start\"]\n";
    let r = trace(&text);
    eprintln!("{} points: {}", r.points.len(), r.stop);
    assert!(r.stop.contains("switching back and forth") && r.points.len() < 30, "{}", r.stop);
    let model = from_toml(&text, "<chatter>").unwrap();
    let e = gmsm_mechanism::statics::solve_static(&model).unwrap_err().to_string();
    assert!(e.contains("friction") && e.contains("switching back and forth"), "{e}");
}

#[test]
fn a_sliding_tip_sticks_where_its_slide_turns_back_and_slides_back_when_the_friction_reverses() {
    let (p, mu) = (0.005, 0.3);
    // A stretching leaf (axial = true: straight, an inextensible one locks against its stuck tip)
    // whose root is lowered 0.1 m past the rough floor its tip rests on: the frictionless tip
    // would move out until the root passes the floor's level and back after. With friction it
    // sticks, slides out at mu N, sticks where the slide turns back, holds while its friction
    // force turns over, and slides back at mu N the other way.
    let text = leaf(&free_tip([0.0, -p], Some("floor")), &(floor(-0.05) + &format!("\nfriction = {mu}")))
        .replace("start = [0.0, 0.0]", "start = [0.0, 0.0]\naxial = true")
        + "[[initial.hold]]\nat = \"leaf.start\"\ndy = -0.1\n[path]\nto = 1.0\nloads = [\"leaf.start\"]\n";
    let r = trace(&text);
    assert!(r.stop.contains("end value"), "{}", r.stop);
    let at = switches(&r);
    assert_eq!(at.len(), 3, "stick-slip, slip-stick, stick-slip: {at:?}");
    let (x, force, friction) = (column(&r, "tip.x"), column(&r, "tip.contact"), column(&r, "tip.friction"));
    let ratio = |j: usize| friction[j] / force[j];
    // Out (along −t, the friction along +t), then back the other way.
    assert!(
        (ratio(at[0]) - mu).abs() <= 1e-9 && (ratio(at[2]) + mu).abs() <= 1e-9,
        "{} {}",
        ratio(at[0]),
        ratio(at[2])
    );
    // It sticks where it was farthest out, still at mu N there.
    let farthest = x.iter().copied().fold(f64::MIN, f64::max);
    assert!((x[at[1]] - farthest).abs() <= 1e-12 && (ratio(at[1]) - mu).abs() <= 1e-9);
    for j in 0..r.points.len() {
        let stuck = (j <= at[0]) || (at[1]..=at[2]).contains(&j);
        if stuck {
            assert!(ratio(j).abs() <= mu * (1.0 + 1e-9), "point {j}: {}", ratio(j));
            if j >= at[1] {
                assert!((x[j] - x[at[1]]).abs() <= 1e-10, "point {j} held: {}", x[j] - x[at[1]]);
            }
        } else {
            assert!((ratio(j).abs() - mu).abs() <= 1e-9, "point {j} slides at mu N: {}", ratio(j));
        }
    }
    eprintln!(
        "slides out at λ = {:.6}, sticks at {:.6} (x {:.9}), slides back at {:.6}",
        r.points[at[0]].lambda, r.points[at[1]].lambda, x[at[1]], r.points[at[2]].lambda
    );
}
