//! Rigid links: a slider crank of rigid links with a slider block against an accurately
//! integrated rigid-body ODE of the same mechanism, and the elastic crank made 1e6 times
//! stiffer against the rigid one.

use crate::common;

use std::f64::consts::PI;

use gmsm_mechanism::model::{Body, Model, Subintervals};

fn torque(t: f64) -> f64 {
    if t < 1.2 { 0.01 * (PI * t / 1.2).sin() } else { 0.0 }
}

/// The paper's slider crank with a slider block of half the rod's mass; rigid links when
/// `rigid`, on one subinterval of one RK4 step (exact for a rigid link).
fn crank(dt: f64, rigid: bool) -> Model {
    let text = gmsm_mechanism::builtin::text("slider_crank").unwrap();
    let text = if rigid {
        text.replace("section = \"bar\"", "section = \"bar\"\nrigid = true")
    } else {
        text.to_string()
    };
    let mut m = gmsm_mechanism::scene::from_toml(&text, "<rigid crank>").unwrap();
    m.analysis.dt = dt;
    if rigid {
        (m.analysis.subintervals, m.analysis.step) = (Subintervals::Count(1), 1.0);
    } else {
        for l in &mut m.links {
            l.props.ei *= 1e6;
        }
    }
    let block = 0.5 * m.links[1].props.rho_a * 0.4;
    m.joints.iter_mut().find(|j| j.name == "J3").unwrap().body =
        Some(Body { mass: block, ..Default::default() });
    m
}

/// The largest slider deviation from the rigid-body ODE over 0–3 s, in strokes, the wall time
/// and the slider's path.
fn deviation(m: Model) -> (f64, f64, Vec<f64>) {
    let dt = m.analysis.dt;
    let (rho_a, block) = (m.links[1].props.rho_a, 0.5 * m.links[1].props.rho_a * 0.4);
    let r = common::run(m);
    let x = common::col(&r, "slider.x");
    let every = 0.005;
    let rigid = common::rigid_slider_crank(0.2, 0.4, rho_a, block, torque, every, 600, 100);
    let stride = (every / dt).round() as usize;
    let dev = rigid.iter().enumerate().fold(0.0f64, |m, (k, b)| m.max((x[k * stride] - b).abs())) / 0.4;
    (dev, r.stats.wall_time, x)
}

#[test]
fn a_rigid_slider_crank_with_a_slider_block_follows_the_rigid_body_ode() {
    let mut previous: Option<f64> = None;
    for dt in [0.005, 0.0025, 0.00125, 0.000625, 0.0003125] {
        let (dev, wall, _) = deviation(crank(dt, true));
        let ratio = previous.map_or(String::new(), |p| format!(", ratio {:.2}", p / dev));
        eprintln!(
            "rigid links, dt = {dt}: slider vs rigid-body ODE {dev:.2e} of the stroke{ratio} ({wall:.2} s)"
        );
        if let Some(p) = previous {
            assert!((3.5..=4.5).contains(&(p / dev)), "second order in dt: ratio {}", p / dev);
        }
        previous = Some(dev);
    }
    assert!(previous.unwrap() < 1e-6);
}

#[test]
fn an_elastic_crank_a_million_times_stiffer_agrees_with_the_rigid_one_to_the_time_error() {
    for dt in [0.005, 0.0025] {
        let (rigid, _, x_rigid) = deviation(crank(dt, true));
        let (stiff, _, x_stiff) = deviation(crank(dt, false));
        let apart = x_rigid.iter().zip(&x_stiff).fold(0.0f64, |m, (a, b)| m.max((a - b).abs())) / 0.4;
        eprintln!(
            "dt = {dt}: from the ODE, rigid links {rigid:.3e}, elastic x 1e6 {stiff:.3e} of the stroke; \
             from each other {apart:.1e}"
        );
        assert!(apart < 0.01 * rigid, "the stiff elastic crank is {apart} from the rigid one");
    }
}

/// A rigid bar 0.5 m pinned at the origin under gravity, of `mass` and `inertia` about its
/// centre as given (no material or section), released horizontal.
fn rigid_pendulum(extra: &str) -> String {
    format!(
        r#"
[scene]
name = "rigid_pendulum"
[analysis]
t_end = 0.8
dt = 1e-3
integrator = {{ kind = "generalized_alpha", rho_inf = 0.9 }}
subintervals = 1
step = 1.0
gravity = [0.0, -9.81]
[[links]]
name = "bar"
length = 0.5
start = [0.0, 0.0]
rigid = true
{extra}
[[joints]]
name = "pivot"
kind = "ground"
ends = ["bar.start"]
rotation = "free"
[[joints]]
name = "tip"
kind = "free"
ends = ["bar.end"]
[[probes]]
name = "root"
at = "bar.start"
quantities = ["psi", "moment"]
"#
    )
}

#[test]
fn a_rigid_bar_given_its_mass_and_inertia_swings_with_the_elliptic_integral_period() {
    // m = 2 kg, J_G = 0.1 kg m^2 (2.4 times a uniform bar's m L^2/12): I_O = J_G + m (L/2)^2.
    let (m, j, l) = (2.0f64, 0.1f64, 0.5f64);
    let r = common::run(
        gmsm_mechanism::scene::from_toml(&rigid_pendulum("mass = 2.0\ninertia = 0.1"), "<rigid pendulum>")
            .unwrap(),
    );
    let (t, psi) = (common::col(&r, "t"), common::col(&r, "root.psi"));
    let i_o = j + m * 0.25 * l * l;
    let k = (PI / 4.0).sin();
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    let exact = 4.0 * (i_o / (m * 9.81 * l / 2.0)).sqrt() * PI / (2.0 * a);
    // Through the bottom at T/4 (the run covers only that far).
    let k = (1..t.len()).find(|&i| psi[i] < -PI / 2.0).unwrap();
    let quarter = t[k - 1] + (t[k] - t[k - 1]) * (psi[k - 1] + PI / 2.0) / (psi[k - 1] - psi[k]);
    let total = common::col(&r, "energy.total");
    let kinetic = common::col(&r, "energy.kinetic");
    let balance = total.iter().map(|e| (e - total[0]).abs()).fold(0.0, f64::max)
        / kinetic.iter().fold(0.0, |m: f64, k| m.max(*k));
    let strain = common::col(&r, "energy.strain").iter().fold(0.0f64, |m, s| m.max(s.abs()));
    let moment = common::col(&r, "root.moment").iter().fold(0.0f64, |m, s| m.max(s.abs()));
    eprintln!(
        "quarter period {quarter:.6} s vs {:.6} s (relative {:.1e}); energy balance {balance:.1e}; strain {strain:e} J; pivot moment {moment:e} N m",
        exact / 4.0,
        4.0 * quarter / exact - 1.0
    );
    assert!((4.0 * quarter / exact - 1.0).abs() < 1e-5);
    assert!(balance < 1e-4 && strain == 0.0 && moment < 1e-9);
}

#[test]
fn rigid_link_mistakes_are_located() {
    for (extra, parts) in [
        ("mass = 2.0\ninertia = 0.01", &["links[0] \"bar\"", "inertia", "m L^2/12"][..]),
        ("inertia = 0.1", &["links[0] \"bar\"", "inertia", "mass"]),
        ("mass = -2.0", &["links[0] \"bar\"", "mass", "positive"]),
        ("mass = 2.0\naxial = true", &["links[0] \"bar\"", "axial", "does not stretch"]),
        ("", &["links[0] \"bar\"", "material", "missing"]),
    ] {
        let e = gmsm_mechanism::scene::from_toml(&rigid_pendulum(extra), "bad.toml")
            .expect_err(extra)
            .to_string();
        for p in parts {
            assert!(e.contains(p), "{e:?} should mention {p:?}");
        }
    }
    let elastic = rigid_pendulum("mass = 2.0").replace("rigid = true\n", "");
    let e = gmsm_mechanism::scene::from_toml(&elastic, "bad.toml")
        .expect_err("mass on an elastic link")
        .to_string();
    assert!(e.contains("mass") && e.contains("rigid = true"), "{e}");
}

/// A rigid bar (0.5 m, 0.1 kg) standing up on a ground joint of `rotation` (with `spring`),
/// under gravity.
fn standing_bar(rotation: &str, spring: &str) -> gmsm_mechanism::results::StaticResult {
    let text = format!(
        r#"
[scene]
name = "standing_bar"
[analysis]
kind = "static"
gravity = [0.0, -9.81]
[[links]]
name = "bar"
length = 0.5
start = [0.0, 0.0]
angle = 1.5707963267948966
rigid = true
mass = 0.1
[[joints]]
name = "root"
kind = "ground"
ends = ["bar.start"]
rotation = "{rotation}"
{spring}
[[joints]]
name = "top"
kind = "free"
ends = ["bar.end"]
"#
    );
    let model = gmsm_mechanism::scene::from_toml(&text, "<standing bar>").unwrap_or_else(|e| panic!("{e}"));
    gmsm_mechanism::statics::solve_static(&model).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_standing_rigid_bar_is_stable_clamped_or_on_a_spring_stiffer_than_its_weight_tips_it() {
    // Clamped it cannot move at all: nothing is unstable (its pencil has only infinite
    // eigenvalues, whose rounding was once read as sixteen unstable directions).
    assert_eq!(standing_bar("clamped", "").unstable, Some(0));
    // On a torsion spring it tips over unless k > m g L/2 (the weight's moment per radian).
    let critical = 0.1 * 9.81 * 0.25;
    for (factor, unstable) in [(2.0, 0), (0.5, 1)] {
        let spring = format!("spring = {{ stiffness = {} }}", factor * critical);
        let r = standing_bar("free", &spring);
        eprintln!("k = {factor} m g L/2: unstable {:?}", r.unstable);
        assert_eq!(r.unstable, Some(unstable), "k = {factor} m g L/2");
    }
}
