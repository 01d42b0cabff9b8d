//! Follower forces at free ends (`follower = [F_t, F_n]`, turning with the end's tangent): a
//! cantilever under a tip force normal to its tip, against the same problem solved here by
//! single shooting on the tip angle, its small-load limit the dead load's, and the convergence
//! of the tip in the RK4 step.

use crate::common::{OneLink, STEEL_STRIP_EI as EI, rk4_march};

const L: f64 = 0.5;

fn cantilever(tip: &str, step: f64) -> String {
    OneLink {
        name: "follower",
        analysis: format!("kind = \"static\"\nsubintervals = 4\nstep = {step}"),
        link: ("beam", L),
        tip_keys: tip.into(),
        tables: r#"[[probes]]
name = "tip"
at = "beam.end"
quantities = ["x", "y", "psi", "dy", "axial", "shear"]"#
            .into(),
        ..Default::default()
    }
    .toml()
}

fn solve(text: &str) -> impl Fn(&str) -> f64 + use<> {
    let model = gmsm_mechanism::scene::from_toml(text, "<follower>").unwrap_or_else(|e| panic!("{e}"));
    let r = gmsm_mechanism::statics::solve_static(&model).unwrap_or_else(|e| panic!("{e}"));
    move |name: &str| r.probes.iter().find(|(n, _)| n == name).unwrap_or_else(|| panic!("{name}")).1
}

/// The root angle of the inextensible cantilever whose tip angle is `tip` under a force `f`
/// (global, constant along it: no other load), marched from the free tip (`ψ' = 0`) to the root
/// with fine RK4 in the elastica `EI ψ'' = −(f_y cos ψ − f_x sin ψ)` on arc length; with the tip
/// position relative to the root.
fn march_from_tip(tip: f64, f: [f64; 2]) -> (f64, f64, f64) {
    let steps = 4000;
    let h = -L / steps as f64;
    // State (ψ, κ, x, y) from the tip, x and y relative to it.
    let rate =
        |_: f64, z: [f64; 4]| [z[1], -(f[1] * z[0].cos() - f[0] * z[0].sin()) / EI, z[0].cos(), z[0].sin()];
    let z = rk4_march(rate, 0.0, [tip, 0.0, 0.0, 0.0], h, steps);
    // z[2], z[3]: root minus tip.
    (z[0], -z[2], -z[3])
}

/// The tip (x, y, ψ) under a follower force `fn_` normal to the tip: the tip angle that makes the
/// root angle zero, by the secant method.
fn reference_normal_follower(fn_: f64) -> (f64, f64, f64) {
    let force = |tip: f64| [-fn_ * tip.sin(), fn_ * tip.cos()];
    let root = |tip: f64| march_from_tip(tip, force(tip)).0;
    let (mut a, mut b) = (0.0, 0.5 * fn_ * L * L / EI);
    let (mut fa, mut fb) = (root(a), root(b));
    for _ in 0..60 {
        let c = b - fb * (b - a) / (fb - fa);
        (a, fa) = (b, fb);
        b = c;
        fb = root(b);
        if fb.abs() < 1e-15 {
            break;
        }
    }
    let (_, x, y) = march_from_tip(b, force(b));
    (x, y, b)
}

#[test]
fn a_normal_follower_force_bends_a_cantilever_as_the_shooting_reference() {
    for ratio in [1.0, 3.0, 10.0] {
        let fn_ = ratio * EI / (L * L);
        let get = solve(&cantilever(&format!("follower = [0.0, {fn_}]"), 0.002));
        let (x, y, psi) = reference_normal_follower(fn_);
        let off = (get("tip.x") - x).hypot(get("tip.y") - y);
        eprintln!(
            "follower F L^2/EI = {ratio}: tip ({:.10}, {:.10}) psi {:.10} vs reference ({x:.10}, {y:.10}) psi {psi:.10}: {off:.1e} m; shear at the tip {:.6e} vs {fn_:.6e} N",
            get("tip.x"),
            get("tip.y"),
            get("tip.psi"),
            get("tip.shear")
        );
        assert!(off < 1e-9 * L, "{off}");
        assert!((get("tip.psi") - psi).abs() < 1e-9);
        // It stays normal to the tip: no axial force there, all of it shear.
        assert!(get("tip.axial").abs() < 1e-9 * fn_ && (get("tip.shear") / fn_ - 1.0).abs() < 1e-12);
    }
}

#[test]
fn a_small_follower_force_bends_a_cantilever_as_the_dead_load() {
    // F L^2 / EI = 1e-4: follower and dead load differ at second order in the load.
    let f = 1e-4 * EI / (L * L);
    let antisymmetric = |key: &str, s: f64| {
        let at = |s: f64| solve(&cantilever(&key.replace("F", &format!("{}", s * f)), 0.005))("tip.dy");
        0.5 * (at(s) - at(-s))
    };
    let (follower, dead) =
        (antisymmetric("follower = [0.0, F]", 1.0), antisymmetric("force = [0.0, F]", 1.0));
    let linear = f * L.powi(3) / (3.0 * EI);
    eprintln!("small load: follower {follower:.9e}, dead {dead:.9e}, P L^3/3EI {linear:.9e}");
    assert!((follower / dead - 1.0).abs() < 1e-7 && (dead / linear - 1.0).abs() < 1e-7);
}

#[test]
fn a_large_follower_force_converges_at_fourth_order_in_the_step() {
    let fn_ = 5.0 * EI / (L * L);
    let tip = |d: f64| {
        let get = solve(&cantilever(&format!("follower = [{}, {fn_}]", -0.3 * fn_), d));
        (get("tip.x"), get("tip.y"))
    };
    let reference = tip(1.0 / 1024.0);
    let errors: Vec<f64> = [1.0 / 16.0, 1.0 / 32.0, 1.0 / 64.0]
        .iter()
        .map(|&d| {
            let t = tip(d);
            (t.0 - reference.0).hypot(t.1 - reference.1)
        })
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    eprintln!("follower [-0.3, 1] x 5 EI/L^2: errors {errors:?}, orders {orders:?}");
    for o in &orders {
        assert!((3.6..4.4).contains(o), "{o}");
    }
}

#[test]
fn a_follower_needs_numbers() {
    let e = gmsm_mechanism::scene::from_toml(&cantilever("follower = [0.0, nan]", 0.01), "bad.toml")
        .expect_err("nan")
        .to_string();
    assert!(e.contains("joints[1] \"tip\"") && e.contains("follower[1]"), "{e}");
    let e = gmsm_mechanism::scene::from_toml(&cantilever("follower = [1.0]", 0.01), "bad.toml")
        .expect_err("short")
        .to_string();
    assert!(e.contains("bad.toml"), "{e}");
}
