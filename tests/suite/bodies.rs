//! Lumped bodies and torsional springs at joints against closed forms: a compound pendulum
//! with a tip mass (small-amplitude period and the elliptic-integral period of a release from
//! the horizontal), a stiff bar on a torsional spring, a cantilever with a tip mass (the
//! Euler–Bernoulli frequency equation), and the energy audit of each.

use crate::common;

use std::f64::consts::PI;

use gmsm_mechanism::results::RunResult;
use gmsm_mechanism::stepping::Simulation;

fn run(text: &str) -> RunResult {
    let model = gmsm_mechanism::scene::from_toml(text, "<bodies>").unwrap();
    Simulation::new(model).unwrap().run(None).unwrap()
}

/// Times where `signal` crosses `level`, linearly interpolated between samples.
fn crossings(t: &[f64], signal: &[f64], level: f64) -> Vec<f64> {
    let s: Vec<f64> = signal.iter().map(|v| v - level).collect();
    (1..t.len())
        .filter(|&i| s[i - 1] * s[i] < 0.0 || (s[i] == 0.0 && s[i - 1] != 0.0))
        .map(|i| t[i - 1] + (t[i] - t[i - 1]) * s[i - 1] / (s[i - 1] - s[i]))
        .collect()
}

/// The complete elliptic integral of the first kind `K(k)`, by the arithmetic-geometric mean.
fn elliptic_k(k: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    PI / (2.0 * a)
}

/// The largest departure of the energy balance from its start, against the energy in play.
fn energy_balance(r: &RunResult) -> f64 {
    let total = common::col(r, "energy.total");
    let kinetic = common::col(r, "energy.kinetic");
    let strain = common::col(r, "energy.strain");
    let in_play = kinetic.iter().zip(&strain).map(|(k, s)| k + s).fold(0.0, f64::max);
    total.iter().map(|e| (e - total[0]).abs()).fold(0.0, f64::max) / in_play
}

/// A stiff steel rod 0.5 m, 20 x 20 mm, pinned at the origin at `angle`, with `tip` mass and
/// inertia at its free end, under gravity.
fn tip_mass_pendulum(angle: f64, dt: f64, t_end: f64) -> String {
    let analysis = format!(
        "t_end = {t_end}\ndt = {dt}\nintegrator = {{ kind = \"generalized_alpha\", rho_inf = 0.9 }}\n\
         subintervals = 10\ngravity = [0.0, -9.81]"
    );
    common::OneLink {
        link_keys: format!("angle = {angle}"),
        tip_keys: "mass = 3.0\ninertia = 0.001".into(),
        tables: "[[probes]]\nname = \"root\"\nat = \"rod.start\"\nquantities = [\"psi\"]".into(),
        ..common::OneLink::pendulum("tip_mass_pendulum", analysis)
    }
    .toml()
}

#[test]
fn a_tip_body_with_its_centre_off_the_joint_swings_like_the_compound_pendulum_it_makes() {
    // The tip body's centre 0.1 m beyond the tip along the rod and 0.05 m to its side (it turns
    // with the tip's tangent), released from the horizontal: I_O = I_rod + J + m |OG|^2, and the
    // swing's bottom is where OG points down: the rod then sits atan(0.05 / 0.6) off the vertical.
    // The rod is rigid here: with the elastic steel rod the offset weight bends its tip's tangent
    // (M L / EI ~ 5e-4 rad), and the period moves by 4e-5 (6e-5 at dt/2: not the time error).
    let text = tip_mass_pendulum(0.0, 1e-3, 1.6)
        .replace("section = \"rod\"", "section = \"rod\"\nrigid = true")
        .replace("inertia = 0.001", "inertia = 0.001\ncenter_of_mass = [0.1, 0.05]");
    let r = run(&text);
    let (t, psi) = (common::col(&r, "t"), common::col(&r, "root.psi"));
    let (l, m_rod, m, j) = (0.5, 7850.0 * 0.02 * 0.02 * 0.5, 3.0, 0.001);
    let (gx, gy) = (l + 0.1, 0.05f64);
    let i_o = m_rod * l * l / 3.0 + j + m * (gx * gx + gy * gy);
    // Gravity's moment about O: m_rod g L/2 along the rod plus m g |OG| along OG.
    let (cx, cy) = (m_rod * l / 2.0 + m * gx, m * gy);
    let (d, offset) = (cx.hypot(cy), cy.atan2(cx));
    let amplitude = PI / 2.0 + offset; // released with the centre of gravity at `offset` above the horizontal
    let exact = 4.0 * (i_o / (9.81 * d)).sqrt() * elliptic_k((amplitude / 2.0).sin());
    let bottom = -PI / 2.0 - offset;
    let c = crossings(&t, &psi, bottom);
    let period = 2.0 * (c[1] - c[0]);
    let balance = energy_balance(&r);
    eprintln!(
        "offset centre: period {period:.7} s vs {exact:.7} s (relative {:.2e}); balance {balance:.2e}",
        period / exact - 1.0
    );
    assert!((period / exact - 1.0).abs() < 2e-5, "period {period} vs {exact}");
    assert!(balance < 1e-4, "energy balance {balance}");
}

/// The compound pendulum's `I_O` about the pivot and `m g d` of the rod and its tip body.
fn compound_pendulum() -> (f64, f64) {
    let (l, m_rod, m_tip, j_tip) = (0.5, 7850.0 * 0.02 * 0.02 * 0.5, 3.0, 0.001);
    (m_rod * l * l / 3.0 + m_tip * l * l + j_tip, 9.81 * (m_rod * l / 2.0 + m_tip * l))
}

#[test]
fn a_pendulum_with_a_tip_body_released_horizontal_has_the_elliptic_integral_period() {
    let (i_o, mgd) = compound_pendulum();
    // Amplitude pi/2 from the bottom: T = 4 (I/mgd)^(1/2) K(sin(pi/4)).
    let exact = 4.0 * (i_o / mgd).sqrt() * elliptic_k((PI / 4.0).sin());
    let r = run(&tip_mass_pendulum(0.0, 1e-3, 1.3));
    let (t, psi) = (common::col(&r, "t"), common::col(&r, "root.psi"));
    // Through the bottom at T/4 going down and at 3T/4 coming back.
    let c = crossings(&t, &psi, -PI / 2.0);
    let period = 2.0 * (c[1] - c[0]);
    let balance = energy_balance(&r);
    eprintln!(
        "period {period:.7} s vs {exact:.7} s (relative {:.2e}); energy balance {balance:.2e}",
        period / exact - 1.0
    );
    assert!((period / exact - 1.0).abs() < 2e-5, "period {period} vs {exact}");
    assert!(balance < 1e-4, "energy balance {balance}");
}

#[test]
fn a_pendulum_with_a_tip_body_swings_at_the_compound_pendulum_frequency() {
    let (i_o, mgd) = compound_pendulum();
    let amplitude: f64 = 0.02;
    // Small amplitude: T = 2 pi (I/mgd)^(1/2) (1 + theta0^2/16), the correction 2.5e-5.
    let linear = 2.0 * PI * (i_o / mgd).sqrt();
    let exact = 4.0 * (i_o / mgd).sqrt() * elliptic_k((amplitude / 2.0).sin());
    let r = run(&tip_mass_pendulum(-PI / 2.0 + amplitude, 1e-3, 2.0));
    let (t, psi) = (common::col(&r, "t"), common::col(&r, "root.psi"));
    let c = crossings(&t, &psi, -PI / 2.0);
    let period = c[2] - c[0];
    eprintln!(
        "period {period:.7} s vs {exact:.7} s (relative {:.2e}); linear {linear:.7} s",
        period / exact - 1.0
    );
    assert!((period / exact - 1.0).abs() < 2e-5, "period {period} vs {exact}");
    assert!((period / linear - 1.0).abs() < 1e-4, "period {period} vs linear {linear}");
}

#[test]
fn a_stiff_bar_on_a_torsional_spring_oscillates_at_its_linear_frequency() {
    // A steel bar 0.5 m, 20 x 20 mm on a ground spring k = 2 N m/rad, no gravity, its spring
    // unloaded at 0.01 rad: it oscillates between 0 and 0.02 rad at omega = (k / I_O)^(1/2).
    // The bar's own bending lengthens the period by about 2e-5 k / (N m/rad) (measured: 1.1e-3
    // at k = 50, 1.0e-4 at k = 5), and the spring's sudden release rings its bending modes,
    // whose energy the integrator's damping takes (2.3e-3 of the energy at k = 50, 9e-5 at 2).
    let text = r#"
[scene]
name = "spring_bar"
[analysis]
t_end = 3.5
dt = 1e-3
integrator = { kind = "generalized_alpha", rho_inf = 0.9 }
subintervals = "auto"
[materials.steel]
E = 200e9
rho = 7850.0
[sections.bar]
rectangle = { b = 0.02, t = 0.02 }
[[links]]
name = "bar"
length = 0.5
material = "steel"
section = "bar"
start = [0.0, 0.0]
[[joints]]
name = "hinge"
kind = "ground"
ends = ["bar.start"]
rotation = "free"
spring = { stiffness = 2.0, rest_angle = 0.01 }
[[joints]]
name = "tip"
kind = "free"
ends = ["bar.end"]
[[probes]]
name = "hinge"
at = "bar.start"
quantities = ["psi"]
"#;
    let i_o = 7850.0 * 0.02 * 0.02 * 0.5 * 0.25 / 3.0;
    let exact = 2.0 * PI * (i_o / 2.0f64).sqrt();
    let r = run(text);
    let (t, psi) = (common::col(&r, "t"), common::col(&r, "hinge.psi"));
    let c = crossings(&t, &psi, 0.01);
    let period = c[2] - c[0];
    let peak = psi.iter().fold(0.0f64, |m, p| m.max(*p));
    let balance = energy_balance(&r);
    eprintln!(
        "period {period:.7} s vs {exact:.7} s (relative {:.2e}); peak {peak:.6} rad; balance {balance:.2e}",
        period / exact - 1.0
    );
    assert!((period / exact - 1.0).abs() < 1e-4, "period {period} vs {exact}");
    assert!((peak - 0.02).abs() < 2e-5, "peak {peak}");
    assert!(balance < 2e-4, "energy balance {balance}");
}

/// The first root `β` of the frequency equation of a clamped–free Euler–Bernoulli beam with a
/// tip mass `ratio` times its own: `1 + cos β cosh β + ratio β (cos β sinh β − sin β cosh β) = 0`.
fn tip_mass_beta(ratio: f64) -> f64 {
    let f = |b: f64| 1.0 + b.cos() * b.cosh() + ratio * b * (b.cos() * b.sinh() - b.sin() * b.cosh());
    let (mut lo, mut hi) = (0.1, 1.875_104_07);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(lo) * f(mid) <= 0.0 { hi = mid } else { lo = mid }
    }
    0.5 * (lo + hi)
}

#[test]
fn a_cantilever_with_a_tip_mass_vibrates_at_the_euler_bernoulli_tip_mass_frequency() {
    // Steel strip 0.5 m x 20 x 2 mm, clamped, tip mass twice its own (0.314 kg), held 5 mm
    // down at the tip (1 % of L: the geometric stiffening is of order 1e-4) and released; no
    // gravity, no rotary inertia. N = 4 resolves the steps but not the release's first
    // sub-steps (dt/64): the energy then gains 1e-3, against 6e-5 with N = "auto" (7).
    let text = r#"
[scene]
name = "tip_mass_cantilever"
[analysis]
t_end = 1.2
dt = 1e-3
integrator = { kind = "generalized_alpha", rho_inf = 0.9 }
subintervals = "auto"
[materials.steel]
E = 200e9
rho = 7850.0
[sections.strip]
rectangle = { b = 0.02, t = 0.002 }
[[links]]
name = "strip"
length = 0.5
material = "steel"
section = "strip"
start = [0.0, 0.0]
[[joints]]
name = "clamp"
kind = "ground"
ends = ["strip.start"]
rotation = "clamped"
[[joints]]
name = "tip"
kind = "free"
ends = ["strip.end"]
mass = 0.314
[[initial.hold]]
at = "strip.end"
dy = -0.005
[[probes]]
name = "tip"
at = "strip.end"
quantities = ["y"]
"#;
    let (ei, rho_a, l) = (common::rectangle_ei(200e9, 0.02, 0.002), 7850.0 * 0.02 * 0.002, 0.5f64);
    let beta = tip_mass_beta(0.314 / (rho_a * l));
    let exact = 2.0 * PI / (beta * beta * (ei / (rho_a * l.powi(4))).sqrt());
    let r = run(text);
    let (t, y) = (common::col(&r, "t"), common::col(&r, "tip.y"));
    let c = crossings(&t, &y, 0.0);
    let period = c[2] - c[0];
    let balance = energy_balance(&r);
    eprintln!(
        "beta {beta:.6}: period {period:.6} s vs {exact:.6} s (relative {:.2e}); balance {balance:.2e}",
        period / exact - 1.0
    );
    assert!((period / exact - 1.0).abs() < 3e-4, "period {period} vs {exact}");
    assert!(balance < 2e-4, "energy balance {balance}");
}

#[test]
fn a_stiff_slider_crank_with_a_slider_block_follows_the_rigid_crank_with_second_order_error() {
    // The paper's aluminium slider crank made 1e6 times stiffer, with a slider block of half the
    // rod's mass, against the rigid-body ODE with the block's inertia m_s (dx_s/dθ)².
    use gmsm_mechanism::model::Body;
    let torque = |t: f64| if t < 1.2 { 0.01 * (PI * t / 1.2).sin() } else { 0.0 };
    let deviation = |dt: f64| {
        let mut model = common::scene("slider_crank", Some(dt), Some(3.0));
        for l in &mut model.links {
            l.props.ei *= 1e6;
        }
        let rho_a = model.links[1].props.rho_a;
        let block = 0.5 * rho_a * 0.4;
        let slider = model.joints.iter_mut().find(|j| j.name == "J3").unwrap();
        slider.body = Some(Body { mass: block, ..Default::default() });
        let r = common::run(model);
        let x = common::col(&r, "slider.x");
        let every = 0.005;
        let rigid = common::rigid_slider_crank(0.2, 0.4, rho_a, block, torque, every, 600, 50);
        let stride = (every / dt).round() as usize;
        let dev = rigid.iter().enumerate().fold(0.0f64, |m, (k, b)| m.max((x[k * stride] - b).abs())) / 0.4;
        let balance = energy_balance(&r);
        eprintln!(
            "block {block:.4} kg, dt = {dt}: slider vs rigid {dev:.2e} of the stroke; balance {balance:.2e}"
        );
        (dev, balance)
    };
    let ((coarse, bal_coarse), (fine, bal_fine)) = (deviation(0.005), deviation(0.0025));
    eprintln!("halving dt: deviation ratio {:.2}, balance ratio {:.2}", coarse / fine, bal_coarse / bal_fine);
    assert!(coarse < 1e-3, "deviation {coarse}");
    assert!(bal_coarse < 1e-3, "energy balance {bal_coarse}");
    assert!((3.0..=5.5).contains(&(coarse / fine)), "ratio {}", coarse / fine);
    assert!((3.0..=5.5).contains(&(bal_coarse / bal_fine)), "balance ratio {}", bal_coarse / bal_fine);
}

/// A static cantilever of steel strip 0.5 m x 20 x 1 mm with a tip force `f` perpendicular to
/// it: elastic (`prbm = false`), or its pseudo-rigid-body model (`prbm = true`: a stiff stub of
/// (1 − γ) L clamped, a pin with the spring γ K_Θ EI / L, a stiff bar of γ L; 1000 times the
/// strip's stiffness, so that their bending moves the tip by 1e-3 of its deflection. Stiffer
/// ones slow the static solve: 0.06 s at 1e3, 0.5 s at 1e4, 38 s at 1e6.)
fn cantilever_or_prbm(f: f64, prbm: bool) -> String {
    let (l, gamma, k_theta) = (0.5, 0.85, 2.65);
    let ei = common::rectangle_ei(200e9, 0.02, 0.001);
    let links = if prbm {
        format!(
            r#"
[materials.stiff]
E = 200e12
rho = 7850.0
[[links]]
name = "stub"
length = {stub}
material = "stiff"
section = "strip"
start = [0.0, 0.0]
[[links]]
name = "beam"
length = {bar}
material = "stiff"
section = "strip"
start = [{stub}, 0.0]
[[joints]]
name = "hinge"
kind = "pin"
ends = ["stub.end", "beam.start"]
spring = {{ stiffness = {k} }}
[[joints]]
name = "root"
kind = "ground"
ends = ["stub.start"]
rotation = "clamped"
"#,
            stub = (1.0 - gamma) * l,
            bar = gamma * l,
            k = gamma * k_theta * ei / l
        )
    } else {
        r#"
[[links]]
name = "beam"
length = 0.5
material = "steel"
section = "strip"
start = [0.0, 0.0]
[[joints]]
name = "root"
kind = "ground"
ends = ["beam.start"]
rotation = "clamped"
"#
        .to_string()
    };
    format!(
        r#"
[scene]
name = "prbm"
[analysis]
kind = "static"
subintervals = 2
[materials.steel]
E = 200e9
rho = 7850.0
[sections.strip]
rectangle = {{ b = 0.02, t = 0.001 }}
{links}
[[joints]]
name = "tip"
kind = "free"
ends = ["beam.end"]
force = [0.0, {f}]
[[probes]]
name = "tip"
at = "beam.end"
quantities = ["x", "y"]
"#
    )
}

#[test]
fn a_cantilever_flexure_agrees_with_its_pseudo_rigid_body_model_on_a_pin_spring() {
    // Howell's pseudo-rigid-body model of a cantilever with a force perpendicular to it:
    // gamma = 0.85, K_theta = 2.65, equilibrium K Theta = F gamma L cos Theta, tip at
    // (L (1 - gamma (1 - cos Theta)), gamma L sin Theta). Its own error in the tip position is a
    // few per cent of the deflection (with K_theta = 2.65 it is stiffer than the beam at small
    // loads: 3 gamma / K_theta = 0.962 of the linear deflection).
    let (l, gamma) = (0.5, 0.85);
    let ei = common::rectangle_ei(200e9, 0.02, 0.001);
    let k = gamma * 2.65 * ei / l;
    for load in [0.5, 1.5, 3.0] {
        let f = load * ei / (l * l);
        let mut theta = 0.0f64;
        for _ in 0..50 {
            let (g, dg) = (k * theta - f * gamma * l * theta.cos(), k + f * gamma * l * theta.sin());
            theta -= g / dg;
        }
        let closed = (l * (1.0 - gamma * (1.0 - theta.cos())), gamma * l * theta.sin());
        let tip = |prbm: bool| {
            let model = gmsm_mechanism::scene::from_toml(&cantilever_or_prbm(f, prbm), "<prbm>").unwrap();
            let r = gmsm_mechanism::statics::solve_static(&model).unwrap();
            let get = |name: &str| r.probes.iter().find(|(n, _)| n == name).unwrap().1;
            (get("tip.x"), get("tip.y"))
        };
        let (spring, elastic) = (tip(true), tip(false));
        let deflection = (l - closed.0).hypot(closed.1);
        let off = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0).hypot(a.1 - b.1) / deflection;
        eprintln!(
            "F L^2/EI = {load}: Theta {:.2} deg, tip deflection {deflection:.4} m; of it, the pin-spring \
             model vs its closed form {:.1e}, the elastica vs the model {:.2e}",
            theta.to_degrees(),
            off(spring, closed),
            off(elastic, spring)
        );
        assert!(off(spring, closed) < 2e-3, "the pin-spring model solves its own closed form");
        assert!(off(elastic, spring) < 0.05, "the elastica within the model's own error");
    }
}
