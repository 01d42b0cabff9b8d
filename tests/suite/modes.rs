//! Natural frequencies and mode shapes (`gmsm modes`, [`gmsm_mechanism::modes`]): Euler–Bernoulli
//! beams against their characteristic equations, a column whose first frequency falls to zero at
//! its buckling load, a beam with a tip mass, and a four-bar's frequencies converging in the grid.

use gmsm_mechanism::modes::natural_modes;
use gmsm_mechanism::results::{ModeKind, ModesResult};

const E: f64 = 200e9;
const RHO: f64 = 7850.0;
const B: f64 = 0.02;
const T: f64 = 0.002;
const L: f64 = 0.5;

fn ei() -> f64 {
    crate::common::rectangle_ei(E, B, T)
}
fn rho_a() -> f64 {
    RHO * B * T
}

/// A straight beam along x with the two joints given, on `subintervals` and RK4 step `step`.
fn beam(start: &str, end: &str, subintervals: usize, step: f64, extra: &str) -> String {
    format!(
        r#"
[scene]
name = "modes"
[analysis]
kind = "static"
subintervals = {subintervals}
step = {step}
[materials.steel]
E = {E}
rho = {RHO}
[sections.strip]
rectangle = {{ b = {B}, t = {T} }}
[[links]]
name = "beam"
length = {L}
material = "steel"
section = "strip"
start = [0.0, 0.0]
[[joints]]
name = "left"
ends = ["beam.start"]
{start}
[[joints]]
name = "right"
ends = ["beam.end"]
{end}
{extra}
"#
    )
}

fn modes(text: &str, count: usize) -> ModesResult {
    let model = gmsm_mechanism::scene::from_toml(text, "<modes>").unwrap_or_else(|e| panic!("{e}"));
    natural_modes(&model, count).unwrap_or_else(|e| panic!("{e}"))
}

/// Roots of `f` bracketed on a fine scan of `(0, top)`, by bisection.
fn roots(f: impl Fn(f64) -> f64, top: f64, count: usize) -> Vec<f64> {
    let mut out = Vec::new();
    let n = 20000;
    let (mut a, mut fa) = (1e-3, f(1e-3));
    for k in 1..=n {
        let b = top * k as f64 / n as f64;
        let fb = f(b);
        if fa * fb < 0.0 {
            let (mut lo, mut hi) = (a, b);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if f(lo) * f(mid) <= 0.0 { hi = mid } else { lo = mid }
            }
            out.push(0.5 * (lo + hi));
            if out.len() == count {
                break;
            }
        }
        (a, fa) = (b, fb);
    }
    out
}

/// `ω = (βL)² √(EI / (Aρ L⁴))` in Hz.
fn hz(beta_l: f64) -> f64 {
    beta_l * beta_l * (ei() / (rho_a() * L.powi(4))).sqrt() / std::f64::consts::TAU
}

fn compare(name: &str, r: &ModesResult, beta_l: &[f64], tol: f64) {
    let elastic: Vec<f64> =
        r.modes.iter().filter(|m| m.kind == ModeKind::Elastic).map(|m| m.frequency).collect();
    assert!(elastic.len() >= beta_l.len(), "{name}: {:?}", r.frequencies());
    for (k, (f, bl)) in elastic.iter().zip(beta_l).enumerate() {
        let exact = hz(*bl);
        let rel = (f - exact).abs() / exact;
        println!("{name} mode {}: {f:.9} Hz, exact {exact:.9} Hz, relative {rel:.1e}", k + 1);
        assert!(rel < tol, "{name} mode {}: {f} vs {exact} ({rel:.1e})", k + 1);
    }
}

const CLAMPED: &str = "kind = \"ground\"\nrotation = \"clamped\"";
const PINNED: &str = "kind = \"ground\"\nrotation = \"free\"";
const FREE: &str = "kind = \"free\"";
const ROLLER: &str = "kind = \"slider\"\naxis = [1.0, 0.0]";

#[test]
fn cantilever_first_five_against_cos_cosh_minus_one() {
    let r = modes(&beam(CLAMPED, FREE, 4, 0.001, ""), 5);
    let exact = roots(|b| b.cos() * b.cosh() + 1.0, 16.0, 5);
    compare("cantilever", &r, &exact, 1e-8);
    assert_eq!(r.unstable, 0);
}

/// The cantilever's shapes, `cosh βx − cos βx − σ (sinh βx − sin βx)` with
/// `σ = (cosh βL + cos βL) / (sinh βL + sin βL)`, each against its tip, on 2, 4 and 8
/// subintervals: within 2e-10.
#[test]
fn cantilever_shapes_against_the_closed_form_on_any_subintervals() {
    let exact = roots(|b| b.cos() * b.cosh() + 1.0, 16.0, 5);
    for subintervals in [2, 4, 8] {
        let r = modes(&beam(CLAMPED, FREE, subintervals, 0.001, ""), 5);
        for (m, bl) in r.modes.iter().zip(&exact) {
            let sh = &m.shapes[0];
            let sigma = (bl.cosh() + bl.cos()) / (bl.sinh() + bl.sin());
            let phi = |u: f64| (bl * u).cosh() - (bl * u).cos() - sigma * ((bl * u).sinh() - (bl * u).sin());
            let tip = *sh.dy.last().unwrap();
            let worst =
                sh.u.iter()
                    .zip(&sh.dy)
                    .map(|(u, dy)| (dy / tip - phi(*u) / phi(1.0)).abs())
                    .fold(0.0, f64::max);
            println!("N = {subintervals}, beta L = {bl:.4}: shape off by {worst:.1e} of its tip");
            assert!(worst < 1e-6, "N = {subintervals}, beta L = {bl}: {worst:.1e}");
        }
    }
}

/// Simply supported: pinned, and pinned on a roller along the beam.
#[test]
fn pinned_pinned_first_five_are_n_pi() {
    let r = modes(&beam(PINNED, ROLLER, 4, 0.001, ""), 5);
    let exact: Vec<f64> = (1..=5).map(|n| n as f64 * std::f64::consts::PI).collect();
    compare("pinned-pinned", &r, &exact, 1e-8);
}

/// With both ends fixed the axial force of an inextensible straight beam is indeterminate (the
/// shooting matrix is singular at every frequency, and the modes say so); with `axial = true`
/// it is not, and the bending frequencies are Euler–Bernoulli's (the axial ones are far above).
#[test]
fn clamped_clamped_first_five_against_cos_cosh_one() {
    let text = beam(CLAMPED, CLAMPED, 4, 0.001, "")
        .replace("start = [0.0, 0.0]", "start = [0.0, 0.0]\naxial = true");
    let r = modes(&text, 5);
    let exact = roots(|b| b.cos() * b.cosh() - 1.0, 18.0, 5);
    compare("clamped-clamped", &r, &exact, 1e-8);
    let model = gmsm_mechanism::scene::from_toml(&beam(CLAMPED, CLAMPED, 4, 0.001, ""), "<modes>").unwrap();
    let e = natural_modes(&model, 3).unwrap_err().to_string();
    assert!(e.contains("every frequency"), "{e}");
}

/// Pinned at one end, free at the other: one rigid-body mode (the swing about the pin), then
/// `tan βL = tanh βL`.
#[test]
fn pinned_free_has_one_rigid_mode_then_tan_equals_tanh() {
    let r = modes(&beam(PINNED, FREE, 4, 0.001, ""), 6);
    let rigid = r.modes.iter().filter(|m| m.kind == ModeKind::Rigid).count();
    assert_eq!(rigid, 1, "{:?}", r.frequencies());
    assert_eq!(r.modes[0].kind, ModeKind::Rigid);
    let exact = roots(|b| b.tan() - b.tanh(), 17.0, 10);
    // The scan also brackets tan's poles (sign changes through infinity): keep the true roots.
    let exact: Vec<f64> = exact.into_iter().filter(|b| (b.tan() - b.tanh()).abs() < 1e-6).take(5).collect();
    compare("pinned-free", &r, &exact, 1e-8);
    assert_eq!(r.unstable, 0);
}

/// Free at both ends, a floating beam: three rigid-body modes (two translations and the
/// rotation, at 0 Hz with independent shapes), then `cos βL cosh βL = 1` like clamped-clamped.
/// A load it cannot balance has no equilibrium, and a dynamic floating scene is refused.
#[test]
fn free_free_has_three_rigid_modes_then_cos_cosh_one() {
    let r = modes(&beam(FREE, FREE, 4, 0.001, ""), 8);
    let rigid: Vec<_> = r.modes.iter().filter(|m| m.kind == ModeKind::Rigid).collect();
    assert_eq!(rigid.len(), 3, "{:?}", r.frequencies());
    assert!(r.modes[..3].iter().all(|m| m.kind == ModeKind::Rigid));
    // Independent: the three shapes' (dx, dy, dpsi) at both ends span three dimensions.
    let ends = |m: &gmsm_mechanism::results::Mode| {
        let s = &m.shapes[0];
        let last = s.u.len() - 1;
        [s.dx[0], s.dy[0], s.dpsi[0] * L, s.dx[last], s.dy[last], s.dpsi[last] * L]
    };
    let v: Vec<[f64; 6]> = rigid.iter().map(|m| ends(m)).collect();
    let gram = |i: usize, j: usize| (0..6).map(|k| v[i][k] * v[j][k]).sum::<f64>();
    let g = [
        [gram(0, 0), gram(0, 1), gram(0, 2)],
        [gram(1, 0), gram(1, 1), gram(1, 2)],
        [gram(2, 0), gram(2, 1), gram(2, 2)],
    ];
    let det = g[0][0] * (g[1][1] * g[2][2] - g[1][2] * g[2][1])
        - g[0][1] * (g[1][0] * g[2][2] - g[1][2] * g[2][0])
        + g[0][2] * (g[1][0] * g[2][1] - g[1][1] * g[2][0]);
    let product = g[0][0] * g[1][1] * g[2][2];
    println!("free-free rigid shapes: Gram determinant {:.3} of the diagonal's product", det / product);
    assert!(det > 0.1 * product, "independent rigid shapes: {g:?}");
    let exact = roots(|b| b.cos() * b.cosh() - 1.0, 18.0, 5);
    compare("free-free", &r, &exact, 1e-8);
    assert_eq!(r.unstable, 0);

    let loaded = beam(FREE, &format!("{FREE}\nforce = [0.0, -1.0]"), 4, 0.001, "");
    let model = gmsm_mechanism::scene::from_toml(&loaded, "<modes>").unwrap_or_else(|e| panic!("{e}"));
    let e = natural_modes(&model, 3).unwrap_err().to_string();
    assert!(e.contains("not connected to ground") && e.contains("solved only unloaded"), "{e}");
    let dynamic = beam(FREE, FREE, 4, 0.001, "")
        .replace("kind = \"static\"", "kind = \"dynamic\"\nt_end = 0.1\ndt = 0.01");
    let e = gmsm_mechanism::scene::from_toml(&dynamic, "<modes>").unwrap_err().to_string();
    assert!(e.contains("not connected to ground"), "{e}");
}

/// A pinned column whose right end slides along x under a compressive force `P`: the first
/// frequency squared falls linearly, `ω₁²(P) = ω₁²(0) (1 − P/P_cr)`, `P_cr = π² EI / L²`, and
/// beyond `P_cr` the straight column has one unstable direction.
#[test]
fn column_first_frequency_squared_falls_linearly_to_buckling() {
    let p_cr = std::f64::consts::PI.powi(2) * ei() / (L * L);
    let slider = |p: f64| format!("{ROLLER}\nforce = {}", -p);
    let first = |p: f64| modes(&beam(PINNED, &slider(p), 4, 0.001, ""), 2);
    let w0 = first(0.0).modes[0].omega2;
    assert!((w0.sqrt() / std::f64::consts::TAU - hz(std::f64::consts::PI)).abs() < 1e-8 * w0.sqrt());
    for ratio in [0.25, 0.5, 0.75, 0.95] {
        let r = first(ratio * p_cr);
        let expected = w0 * (1.0 - ratio);
        let rel = (r.modes[0].omega2 - expected).abs() / w0;
        println!(
            "P/Pcr = {ratio}: ω₁² = {:.9e}, linear {expected:.9e}, difference {rel:.1e} of ω₁²(0)",
            r.modes[0].omega2
        );
        assert!(rel < 1e-8, "{ratio}: {rel:e}");
        assert_eq!(r.unstable, 0);
    }
    let r = first(1.2 * p_cr);
    let rel = (r.modes[0].omega2 - w0 * (1.0 - 1.2)).abs() / w0;
    println!(
        "P/Pcr = 1.2: ω₁² = {:.6e} ({:?}), unstable directions {}",
        r.modes[0].omega2, r.modes[0].kind, r.unstable
    );
    assert_eq!(r.modes[0].kind, ModeKind::Unstable);
    assert_eq!(r.unstable, 1);
    assert!(rel < 1e-8, "{rel:e}");
}

/// A cantilever with a tip mass `M`: `1 + cos βL cosh βL + (M/m) βL (cos βL sinh βL − sin βL
/// cosh βL) = 0`, `m = Aρ L` the beam's mass.
#[test]
fn cantilever_with_tip_mass_against_its_characteristic_equation() {
    let ratio = 0.5;
    let mass = ratio * rho_a() * L;
    let tip = format!("{FREE}\nmass = {mass}");
    let r = modes(&beam(CLAMPED, &tip, 4, 0.001, ""), 4);
    let exact =
        roots(|b| 1.0 + b.cos() * b.cosh() + ratio * b * (b.cos() * b.sinh() - b.sin() * b.cosh()), 14.0, 4);
    compare("tip mass", &r, &exact, 1e-8);
}

/// The shipped four-bar (two legs and a coupler, welded corners, clamped feet): its lowest
/// frequencies do not depend on the number of subintervals and converge at fourth order in
/// the RK4 step.
#[test]
fn four_bar_frequencies_converge_in_n_and_d() {
    let at = |subintervals: usize, step: f64| {
        let mut model = gmsm_mechanism::builtin::load("four_bar").unwrap();
        model.analysis.subintervals = gmsm_mechanism::model::Subintervals::Count(subintervals);
        model.analysis.step = step;
        natural_modes(&model, 3).unwrap_or_else(|e| panic!("{e}")).frequencies()
    };
    let coarse = at(4, 0.02);
    let half = at(4, 0.01);
    let quarter = at(4, 0.005);
    let more_n = at(8, 0.005);
    for k in 0..3 {
        let (d1, d2) = ((coarse[k] - half[k]).abs(), (half[k] - quarter[k]).abs());
        let order = (d1 / d2).log2();
        let n_change = (more_n[k] - quarter[k]).abs() / quarter[k];
        println!(
            "four-bar mode {}: {:.9} Hz (d = 0.005), changes {d1:.2e} and {d2:.2e} Hz as d halves (order {order:.2}), N 4 -> 8: {n_change:.1e}",
            k + 1,
            quarter[k]
        );
        assert!(order > 3.5, "mode {}: order {order}", k + 1);
        assert!(n_change < 1e-9, "mode {}: {n_change:e}", k + 1);
    }
}

/// The single static solve says when it lands on an unstable equilibrium: the straight column
/// above its buckling load is one (Newton finds it from the straight start), below it is not.
#[test]
fn a_static_solve_reports_an_unstable_equilibrium() {
    let p_cr = std::f64::consts::PI.powi(2) * ei() / (L * L);
    let solve = |ratio: f64| {
        let text = beam(PINNED, &format!("{ROLLER}\nforce = {}", -ratio * p_cr), 4, 0.002, "");
        let model = gmsm_mechanism::scene::from_toml(&text, "<column>").unwrap();
        gmsm_mechanism::statics::solve_static(&model).unwrap_or_else(|e| panic!("{e}")).unstable
    };
    assert_eq!(solve(0.9), Some(0));
    assert_eq!(solve(1.1), Some(1));
    assert_eq!(solve(4.5), Some(2), "past the second buckling load 4 P_cr");
    // `stability = false` skips the count; a value of the wrong type is a located error.
    let text = beam(PINNED, &format!("{ROLLER}\nforce = {}", -1.1 * p_cr), 4, 0.002, "");
    let unchecked = text.replacen("[analysis]", "[analysis]\nstability = false", 1);
    let model = gmsm_mechanism::scene::from_toml(&unchecked, "<column>").unwrap();
    assert_eq!(gmsm_mechanism::statics::solve_static(&model).unwrap().unstable, None);
    let wrong = text.replacen("[analysis]", "[analysis]\nstability = 1", 1);
    let e = gmsm_mechanism::scene::from_toml(&wrong, "col.toml").unwrap_err().to_string();
    assert!(e.contains("col.toml") && e.contains("stability"), "{e}");
}

/// Many subintervals: the pencil's size stays bounded (N = 300 counted in well under a second;
/// its pencil was 3606 unknowns, over a minute of dense Schur), and past the dense
/// determinant's bound the static solve still solves, says why stability is not counted, and
/// the modes are refused with the figure and the key.
#[test]
fn many_subintervals_keep_the_stability_count_bounded_or_say_why_not() {
    use gmsm_mechanism::model::Subintervals;
    use gmsm_mechanism::statics::solve_static;
    let mut m = gmsm_mechanism::builtin::load("cantilever").unwrap();
    let reference = solve_static(&m).unwrap();
    m.analysis.subintervals = Subintervals::Count(300);
    let r = solve_static(&m).unwrap();
    assert_eq!(r.unstable, Some(0));
    let tip = |r: &gmsm_mechanism::results::StaticResult| r.probes[0].1;
    assert!((tip(&r) - tip(&reference)).abs() < 1e-9, "{} vs {}", tip(&r), tip(&reference));
    m.analysis.subintervals = Subintervals::Count(2000);
    let r = solve_static(&m).unwrap();
    assert_eq!(r.unstable, None);
    let why = r.stability_note.unwrap();
    assert!(why.contains("12000 x 12000") && why.contains("analysis.subintervals to 666"), "{why}");
    let refused = natural_modes(&m, 3).unwrap_err().to_string();
    assert!(refused.contains("analysis.subintervals"), "{refused}");
}

/// A stiff bar hanging from a pin swings at `ω² = 3g/2L` (a uniform bar's pendulum): a rigid
/// motion restored by gravity, labelled "rigid", not "elastic"; its bending modes are elastic.
/// What the modes are about is stated, and a scene whose drive ends turning steadily is
/// linearised about that rotation.
#[test]
fn a_pendulum_swing_is_a_rigid_mode_and_a_spinning_scene_says_its_modes_are_about_rest() {
    let text = r#"
[scene]
name = "hanging"
[analysis]
kind = "static"
gravity = [0.0, -9.81]
[materials.steel]
E = 200e9
rho = 7850.0
[sections.bar]
rectangle = { b = 0.02, t = 0.01 }
[[links]]
name = "bar"
length = 0.5
material = "steel"
section = "bar"
start = [0.0, 0.0]
angle = -1.5707963267948966
[[joints]]
name = "pivot"
kind = "ground"
ends = ["bar.start"]
rotation = "free"
[[joints]]
name = "tip"
kind = "free"
ends = ["bar.end"]
"#;
    let r = natural_modes(&gmsm_mechanism::scene::from_toml(text, "<hanging>").unwrap(), 3).unwrap();
    let swing = 3.0 * 9.81 / (2.0 * 0.5);
    eprintln!("hanging bar: {:?}", r.modes.iter().map(|m| (m.omega2, m.kind)).collect::<Vec<_>>());
    assert_eq!(r.modes[0].kind, ModeKind::Rigid);
    assert!((r.modes[0].omega2 / swing - 1.0).abs() < 1e-4, "{} vs {swing}", r.modes[0].omega2);
    assert!(r.modes[1..].iter().all(|m| m.kind == ModeKind::Elastic));
    assert!(r.linearised_about.contains("static equilibrium at t = 0") && r.notes.is_empty());
    let spin = natural_modes(&gmsm_mechanism::builtin::load("spin_up").unwrap(), 2).unwrap();
    assert!(spin.linearised_about.contains("steady rotation at 2.000000 rad/s"), "{}", spin.linearised_about);
    let held = natural_modes(&gmsm_mechanism::builtin::load("four_bar").unwrap(), 1).unwrap();
    assert!(held.linearised_about.contains("holds"), "{}", held.linearised_about);
}

/// The shipped spin-up scene with its hub turning at `speed` rad/s from the start (a `ramp`
/// input in place of the spin-up's).
fn spin_up_turning_at(speed: f64) -> String {
    let base = gmsm_mechanism::builtin::text("spin_up").unwrap();
    let start = base.find("[inputs.phi]").unwrap();
    let end = start + base[start..].find("\n\n").unwrap();
    format!("{}[inputs.phi]\nkind = \"ramp\"\nrate = {speed}{}", &base[..start], &base[end..])
}

/// Modes about a steady rotation: the spin-up beam (the paper's Case 1 section) turned at a
/// constant speed from t = 0, its in-plane frequencies in the turning frame against the
/// textbook stiffened cantilever solved independently (`reference::rotating_beam`) at four
/// speeds, the last (100 rad/s, `λ = 121`) one where the tension needs five times the scene's
/// subintervals; a drive still accelerating at t_end has no steady state and is refused.
#[test]
fn a_spinning_beams_modes_are_the_stiffened_cantilevers() {
    use gmsm_mechanism::reference::rotating_beam::{Plane, rotating_cantilever_frequencies};
    let base = gmsm_mechanism::builtin::text("spin_up").unwrap();
    let (rho_a, ei, l) = (2766.67 * 7.299e-5, 6.895e10 * 8.214e-9, 8.0f64);
    let scale = f64::sqrt(rho_a * l.powi(4) / ei);
    for speed in [0.5, 2.0, 6.0, 100.0] {
        let text = spin_up_turning_at(speed);
        // Inextensible, as the textbook equation is (with stretch the two part by 2e-5 at 6 rad/s).
        let text = text
            .replace("axial = true", "axial = false")
            .replace("\"x_local\", \"y_local\", \"e\"", "\"x_local\", \"y_local\"");
        let r = natural_modes(&gmsm_mechanism::scene::from_toml(&text, "<spinning>").unwrap(), 3).unwrap();
        let reference = rotating_cantilever_frequencies(speed * scale, Plane::LeadLag, 3);
        for (m, w) in r.modes.iter().zip(&reference) {
            let exact = w / scale;
            let got = m.omega2.sqrt();
            eprintln!("at {speed} rad/s: {got:.6} rad/s against {exact:.6} ({:+.1e})", got / exact - 1.0);
            assert!((got / exact - 1.0).abs() < 1e-5, "{got} vs {exact}");
        }
        assert!(r.linearised_about.contains("steady rotation"), "{}", r.linearised_about);
        // At 100 rad/s the tension restores more than the stiffness: a string's modes, elastic.
        assert!(r.modes.iter().all(|m| m.kind == ModeKind::Elastic), "{speed} rad/s: {:?}", r.modes[0].kind);
    }
    let accelerating = base.replace("t_end = 20.0", "t_end = 10.0");
    let e =
        natural_modes(&gmsm_mechanism::scene::from_toml(&accelerating, "<spin-up>").unwrap(), 2).unwrap_err();
    assert!(e.to_string().contains("still changes speed"), "{e}");
}

/// The Coriolis force in modes about a steady rotation: the spin-up beam made soft in stretch
/// (`I` raised so that `EA L²/EI = 60`, its first axial frequency about 3.4 times its first
/// in-plane one), turned at `λ = Ω √(ρA L⁴/EI) = 1` and 3, with rotary inertia and without,
/// and at 2 with a tip mass of half the beam's:
/// its lowest two frequencies (an in-plane and an axial one) against the extensible beam solved
/// independently with the Coriolis force (`reference::rotating_beam`), which lowers the first
/// by 1.3 % and 11 % (without it they would be that far off). A run of the same beam spun up
/// in 0.05 s to λ = 3 rings at 40.726 Hz (zero crossings of the tip's hub-frame deflection,
/// 0.1-0.6 s, dt 1e-4), the modes' 40.743 Hz; 45.76 Hz without the Coriolis force.
#[test]
fn a_spinning_beam_soft_in_stretch_feels_the_coriolis_force() {
    use gmsm_mechanism::reference::rotating_beam::{Extensible, rotating_extensible_frequencies};
    let alpha = 60.0;
    let (rho_a, e, area, l) = (2766.67 * 7.299e-5, 6.895e10, 7.299e-5, 8.0f64);
    let inertia = area * l * l / alpha;
    let scale = f64::sqrt(rho_a * l.powi(4) / (e * inertia));
    // The tip mass as a share of the beam's.
    for (lambda, rotary_inertia, tip_mass) in
        [(1.0, false, 0.0), (3.0, false, 0.0), (3.0, true, 0.0), (2.0, false, 0.5)]
    {
        let speed = lambda / scale;
        let mut text = spin_up_turning_at(speed).replace("I = 8.214e-9", &format!("I = {inertia:e}"));
        if rotary_inertia {
            text = text.replace("axial = true", "axial = true\nrotary_inertia = true");
        }
        if tip_mass > 0.0 {
            let tip = "ends = [\"beam.end\"]";
            text = text.replacen(tip, &format!("{tip}\nmass = {}", tip_mass * rho_a * l), 1);
            assert!(text.contains("mass = "));
        }
        let r = natural_modes(&gmsm_mechanism::scene::from_toml(&text, "<soft>").unwrap(), 2).unwrap();
        let beam = Extensible { lambda, alpha, coriolis: true, rotary_inertia, tip_mass };
        let with = rotating_extensible_frequencies(beam, 2);
        let without = rotating_extensible_frequencies(Extensible { coriolis: false, ..beam }, 1)[0];
        for (m, w) in r.modes.iter().zip(&with) {
            let (got, exact) = (m.omega2.sqrt() * scale, *w);
            eprintln!(
                "lambda {lambda}, rotary inertia {rotary_inertia}, tip mass {tip_mass}: {got:.8} against {exact:.8} ({:+.1e}); \
                 without the Coriolis force {without:.6}",
                got / exact - 1.0
            );
            assert!((got / exact - 1.0).abs() < 1e-8, "{got} vs {exact}");
        }
        assert!(r.notes.iter().any(|n| n.contains("Coriolis force is counted")), "{:?}", r.notes);
        // The axial mode holds its energy in extension: elastic, not a rigid motion.
        assert!(r.modes.iter().all(|m| m.kind == ModeKind::Elastic), "{:?}", r.modes[1].kind);
    }
}

/// The same soft beam spun up in 0.05 s to `λ = 3` (a `spin_up` input), then ringing: its tip's
/// deflection in the hub frame crosses zero, 0.1-0.6 s at dt 1e-4, at the modes' first
/// frequency about the steady rotation (40.726 Hz against 40.743: the run's amplitude, 4 % of
/// the length, and its dt); without the Coriolis force the modes would say 45.76 Hz.
#[test]
fn a_spun_up_beam_rings_at_its_modes_about_the_rotation() {
    let base = gmsm_mechanism::builtin::text("spin_up").unwrap();
    let (area, l) = (7.299e-5, 8.0f64);
    let speed = 241.7;
    let text = base
        .replace("I = 8.214e-9", &format!("I = {:e}", area * l * l / 60.0))
        .replace("integrator = { kind = \"newmark\", a1 = 0.5, a2 = 0.5 }", "")
        .replace("t_end = 20.0", "t_end = 0.6")
        .replace("dt = 0.005", "dt = 1e-4")
        .replace("omega = 2.0", &format!("omega = {speed}"))
        .replace("ramp_time = 15.0", "ramp_time = 0.05");
    let model = gmsm_mechanism::scene::from_toml(&text, "<soft spin-up>").unwrap();
    let modes = natural_modes(&model, 1).unwrap();
    let expected = modes.modes[0].frequency;
    let run = gmsm_mechanism::stepping::Simulation::new(model).unwrap().run(None).unwrap();
    let (t, y) = (run.column("t").unwrap(), run.column("tip.y_local").unwrap());
    let ringing: Vec<(f64, f64)> =
        t.iter().copied().zip(y.iter().copied()).filter(|(t, _)| *t > 0.1).collect();
    let mean = ringing.iter().map(|(_, y)| y).sum::<f64>() / ringing.len() as f64;
    let crossings: Vec<f64> = ringing
        .windows(2)
        .filter(|w| (w[0].1 - mean) * (w[1].1 - mean) < 0.0)
        .map(|w| w[0].0 - (w[0].1 - mean) * (w[1].0 - w[0].0) / (w[1].1 - w[0].1))
        .collect();
    let rung = (crossings.len() - 1) as f64 / (2.0 * (crossings.last().unwrap() - crossings[0]));
    eprintln!(
        "the run rings at {rung:.4} Hz, the modes say {expected:.4} Hz ({} crossings)",
        crossings.len()
    );
    assert!((rung / expected - 1.0).abs() < 1e-3, "{rung} vs {expected}");
}

/// A spring between links turns with them: the spin-up beam cut at mid-span into two links
/// pinned with a torsional spring, turned at 2 rad/s (inextensible), has the whole beam's first
/// frequency (the textbook stiffened cantilever's) as the spring stiffens, and a lower one with a
/// soft spring; a spring to the ground does not turn with the hub and is refused, named.
#[test]
fn a_spring_between_spinning_links_counts_and_one_to_the_ground_is_refused() {
    use gmsm_mechanism::reference::rotating_beam::{Plane, rotating_cantilever_frequencies};
    let (rho_a, ei, l) = (2766.67 * 7.299e-5, 6.895e10 * 8.214e-9, 8.0f64);
    let scale = f64::sqrt(rho_a * l.powi(4) / ei);
    let whole = rotating_cantilever_frequencies(2.0 * scale, Plane::LeadLag, 1)[0] / scale;
    let scene = |stiffness: f64| {
        format!(
            r#"
[scene]
name = "hinged blade"
[analysis]
kind = "dynamic"
t_end = 1.0
dt = 0.01
[materials.beam]
E = 6.895e10
rho = 2766.67
[sections.beam]
A = 7.299e-5
I = 8.214e-9
[[links]]
name = "inner"
length = 4.0
material = "beam"
section = "beam"
start = [0.0, 0.0]
angle = 0.0
[[links]]
name = "outer"
length = 4.0
material = "beam"
section = "beam"
start = [4.0, 0.0]
angle = 0.0
[[joints]]
name = "hub"
kind = "ground"
ends = ["inner.start"]
rotation = {{ angle = "phi" }}
[[joints]]
name = "mid"
kind = "pin"
ends = ["inner.end", "outer.start"]
spring = {{ stiffness = {stiffness} }}
[[joints]]
name = "tip"
kind = "free"
ends = ["outer.end"]
[inputs.phi]
kind = "ramp"
rate = 2.0
"#
        )
    };
    let first = |text: &str| {
        let r = natural_modes(&gmsm_mechanism::scene::from_toml(text, "<hinged>").unwrap(), 1).unwrap();
        r.modes[0].omega2.sqrt()
    };
    let stiff = first(&scene(1e8));
    let soft = first(&scene(10.0));
    eprintln!(
        "hinged blade at 2 rad/s: {stiff:.8} rad/s with a stiff spring, {soft:.6} with a soft one; whole {whole:.8}"
    );
    assert!((stiff / whole - 1.0).abs() < 1e-5, "{stiff} vs {whole}");
    assert!(soft < 0.9 * whole, "{soft} vs {whole}");
    let grounded = format!(
        "{}\n[[springs]]\nname = \"tether\"\nfrom = \"outer.end\"\nanchor = [8.0, -1.0]\nstiffness = 5.0\n",
        scene(1e8)
    );
    let e = natural_modes(&gmsm_mechanism::scene::from_toml(&grounded, "<grounded>").unwrap(), 1);
    let e = e.map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("spring \"tether\"") && e.contains("anchored to the ground"), "{e}");
}
