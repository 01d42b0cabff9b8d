//! Stiff and extreme cases: each passes its physics check or stops with a typed error that
//! names what happened; none panics or returns NaN.

use crate::common;

use common::{assert_finite, col, rigid_slider_crank, run, scene};
use gmsm_mechanism::error::{InstabilityCheck, SimError};
use gmsm_mechanism::model::{Integrator, Model, Subintervals};
use gmsm_mechanism::stepping::Simulation;

fn torque(t: f64) -> f64 {
    if t < 1.2 { 0.01 * (std::f64::consts::PI * t / 1.2).sin() } else { 0.0 }
}

#[test]
fn near_rigid_slider_cranks_approach_the_rigid_solution() {
    // Stiffer links make the time-discrete u-ODE *less* stiff (λ ∝ EI^(-1/4)); what grows is
    // the force scale, which the residual and Jacobian scaling absorb: Newton needs 2 iterations
    // per step at every factor, with or without axial stretch (EA × 1e6 as well).
    let deviation = |factor: f64, axial: bool, dt: f64| {
        let mut model = scene("slider_crank", Some(dt), None);
        for l in &mut model.links {
            l.props.ei *= factor;
            l.props.ea *= factor;
            l.props.stretch = axial;
        }
        let r = run(model.clone());
        let x = col(&r, "slider.x");
        let every = 0.005;
        let rigid = rigid_slider_crank(0.2, 0.4, model.links[0].props.rho_a, 0.0, torque, every, 600, 50);
        let stride = (every / dt).round() as usize;
        let dev = rigid.iter().enumerate().fold(0.0f64, |m, (k, b)| m.max((x[k * stride] - b).abs())) / 0.4;
        eprintln!(
            "E x {factor:e}, axial {axial}, dt = {dt}: slider vs rigid {dev:.2e} of the stroke, Newton {:.2} / step",
            r.stats.mean_iterations()
        );
        assert!(r.stats.mean_iterations() <= 2.5);
        dev
    };
    let mut coarse = None;
    for factor in [1e3, 1e6] {
        for axial in [false, true] {
            let dev = deviation(factor, axial, 0.005);
            assert!(dev < 1e-3);
            if (factor, axial) == (1e6, true) {
                coarse = Some(dev);
            }
        }
    }
    // What is left is Newmark's error in time: it falls 4x per halving of dt.
    let (coarse, fine) = (coarse.unwrap(), deviation(1e6, true, 0.0025));
    assert!(coarse / fine > 3.5 && coarse / fine < 4.5, "{coarse:e} then {fine:e}");
}

fn spin_up_generalized_alpha(dt: f64, subintervals: Subintervals, t_end: f64) -> Model {
    let mut m = scene("spin_up", Some(dt), Some(t_end));
    m.analysis.integrator = Integrator::GeneralizedAlpha { rho_inf: 0.9 };
    m.analysis.subintervals = subintervals;
    m
}

#[test]
fn a_tiny_time_step_converges_with_the_automatic_subintervals() {
    // dt = 1e-4: λ ≈ 155 across the beam; "auto" takes N = ⌈λ/3⌉ = 52.
    let r = run(spin_up_generalized_alpha(1e-4, Subintervals::Auto, 0.2));
    eprintln!(
        "dt = 1e-4, auto N = {}: {} steps, Newton {:.2} / step",
        r.stats.subintervals,
        r.stats.steps,
        r.stats.mean_iterations()
    );
    assert_eq!(r.stats.subintervals, 52);
    assert!(col(&r, "tip.y_local").iter().all(|v| v.is_finite()));
    // Too few subintervals (N = 5, λ / N = 31): Newton still converges for a while, on a
    // solution off by 0.35 % (rounding amplified by exp(31) across a subinterval), so N is
    // raised at the start to the automatic 52, reported, and the run is the automatic one.
    let few = run(spin_up_generalized_alpha(1e-4, Subintervals::Count(5), 0.2));
    eprintln!(
        "dt = 1e-4, N = 5: raised from {:?} to {}",
        few.stats.subintervals_raised_from, few.stats.subintervals
    );
    assert_eq!((few.stats.subintervals_raised_from, few.stats.subintervals), (Some(5), 52));
    assert_eq!(col(&few, "tip.y_local"), col(&r, "tip.y_local"));
    // At 12 per subinterval (N = 13) the scene's N is kept and agrees with N = 100 to 1e-9.
    let kept = run(spin_up_generalized_alpha(1e-4, Subintervals::Count(13), 0.2));
    assert_eq!((kept.stats.subintervals_raised_from, kept.stats.subintervals), (None, 13));
    let dev = col(&kept, "tip.y_local")
        .iter()
        .zip(col(&r, "tip.y_local"))
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    let scale = col(&r, "tip.y_local").iter().fold(0.0f64, |m, v| m.max(v.abs()));
    eprintln!("N = 13 vs auto: {dev:.1e} of a deflection of {scale:.1e} m");
    assert!(dev < 1e-3 * scale, "{dev:e} of {scale:e}");
}

#[test]
fn a_large_time_step_still_tracks_the_spin_up() {
    let r = run(scene("spin_up", Some(0.05), None));
    let ymin = col(&r, "tip.y_local").iter().fold(f64::INFINITY, |m, v| m.min(*v));
    eprintln!("dt = 0.05: min tip deflection {ymin:.4} m (dt = 0.005: -0.2804)");
    assert!((ymin + 0.2804).abs() < 0.003, "{ymin}");
}

#[test]
fn undamped_newmark_instabilities_are_named() {
    // The rubber slider crank grows a sawtooth in the crank angle near 3.4-3.5 s.
    let mut sim = Simulation::new(scene("slider_crank_rubber", None, Some(10.0))).unwrap();
    let f = sim.run(None).unwrap_err();
    eprintln!("rubber, Newmark 0.5/0.5: {}", f.error);
    let SimError::Instability { t, check, .. } = &f.error else {
        panic!("expected an instability, got {}", f.error)
    };
    assert!((3.0..4.0).contains(t), "t = {t}");
    // The check run with dt/2 fails sooner: the integrator, and the message says what to use.
    assert!(matches!(check, Some(InstabilityCheck::Sooner { at, .. }) if at < t), "{check:?}");
    assert!(f.error.to_string().contains("generalized_alpha"), "{}", f.error);
    assert!(col(&f.partial, "t").last().unwrap() > &3.0, "steps before the failure are kept");
    assert_finite(&f.partial);
    // A smaller step makes it appear sooner: spin-up at dt = 1e-4 fails near 0.09 s, where the
    // oscillation already dominates the angle's motion (third differences above the first).
    let mut m = scene("spin_up", Some(1e-4), Some(0.3));
    m.analysis.subintervals = Subintervals::Auto;
    let f = Simulation::new(m).unwrap().run(None).unwrap_err();
    eprintln!("spin-up, Newmark, dt = 1e-4: {}", f.error);
    let SimError::Instability { t, .. } = f.error else { panic!("expected an instability, got {}", f.error) };
    assert!((0.05..0.15).contains(&t), "t = {t}");
    assert!(col(&f.partial, "t").last().unwrap() > &0.05);
}

#[test]
fn generalized_alpha_runs_the_rubber_crank_for_ten_seconds() {
    for rho_inf in [0.8, 0.6] {
        let mut m = scene("slider_crank_rubber", None, Some(10.0));
        m.analysis.integrator = Integrator::GeneralizedAlpha { rho_inf };
        let r = run(m);
        let (t, total, work) = (col(&r, "t"), col(&r, "energy.total"), col(&r, "energy.input_work"));
        let w12 = work[t.iter().position(|&x| x >= 1.2 - 1e-9).unwrap()];
        let lost = (total[0] - total[total.len() - 1]) / w12;
        eprintln!(
            "rubber 0-10 s, generalized-alpha rho_inf = {rho_inf}: dissipated {:.2} % of W(1.2 s)",
            100.0 * lost
        );
        assert!(lost > 0.0 && lost < 0.05, "{lost}");
    }
}

#[test]
fn long_aluminium_run_energy_guard_and_generalized_alpha() {
    // Undamped Newmark: the energy starts to grow near 4.6 s; the guard stops the run at 2 %
    // (5.6 s) instead of returning the growth as results (Newton alone failed only at 6.7 s).
    let mut sim = Simulation::new(scene("slider_crank", None, Some(20.0))).unwrap();
    let f = sim.run(None).unwrap_err();
    eprintln!("aluminium 0-20 s, Newmark: {}", f.error);
    let SimError::EnergyGrowth { t, .. } = f.error else { panic!("{}", f.error) };
    assert!((4.0..7.0).contains(&t));
    // Generalized-alpha 0.9 runs the 4000 steps; the energy after the pulse is kept to 1e-4.
    let mut m = scene("slider_crank", None, Some(20.0));
    m.analysis.integrator = Integrator::GeneralizedAlpha { rho_inf: 0.9 };
    let r = run(m);
    let (t, total, work) = (col(&r, "t"), col(&r, "energy.total"), col(&r, "energy.input_work"));
    let k = t.iter().position(|&x| x >= 1.2 - 1e-9).unwrap();
    let drift = (total[total.len() - 1] - total[k]) / work[k];
    eprintln!(
        "aluminium 0-20 s, generalized-alpha 0.9: energy change after the input stops {drift:.2e} of W"
    );
    assert_eq!(r.stats.steps, 4000);
    assert!(drift.abs() < 1e-3, "{drift}");
}

#[test]
fn high_spin_extension_matches_the_linear_estimate() {
    for omega in [4.0, 6.0, 10.0] {
        let mut m = scene("spin_up", None, None);
        m.analysis.integrator = Integrator::GeneralizedAlpha { rho_inf: 0.9 };
        m.inputs[0] = gmsm_mechanism::inputs::Input::SpinUp { omega, ramp_time: 15.0 };
        let r = run(m);
        let (t, e) = (col(&r, "t"), col(&r, "tip.e"));
        let late: Vec<f64> = t.iter().zip(&e).filter(|(t, _)| **t >= 15.0 - 1e-9).map(|(_, e)| *e).collect();
        let mean = late.iter().sum::<f64>() / late.len() as f64;
        let (rho, l, modulus): (f64, f64, f64) = (2766.67, 8.0, 6.895e10);
        let linear = rho * omega * omega * l.powi(3) / (3.0 * modulus);
        // The exact static bar gives tan(z)/z − 1 = z²/3 (1 + 2z²/5 + …), z² = ρω²L²/E.
        let nonlinear = 0.4 * rho * omega * omega * l * l / modulus;
        eprintln!(
            "omega = {omega}: mean extension {mean:.6e} m, linear {linear:.6e} ({:+.3} %), expected nonlinear \
             correction {:+.4} %",
            100.0 * (mean / linear - 1.0),
            100.0 * nonlinear
        );
        assert!((mean / linear - 1.0).abs() < 1e-3);
    }
}

#[test]
fn a_very_soft_crank_balances_energy_until_it_stops_with_a_typed_error() {
    // E = 0.3 MPa, a tenth of the rubber: the same torque pulse (M L / EI = 15 rad) winds the
    // crank's root 2.3 turns and drags the slider far past the rigid stroke [0.2, 0.6] m, to
    // x < -0.2 m; near t = 1.0 s the slider end accelerates like the tip of a whip and the step
    // fails. That time does not move with dt (0.005, 0.0025, 0.00125 all stop at 1.01 s), nor
    // with axial stretch or rho_inf: the mechanism, not the integrator, as the error's own
    // check run with dt/2 finds. Until then the energy balances, to second order in dt.
    let soft = |dt: f64| {
        let mut m = scene("slider_crank_rubber", Some(dt), Some(1.5));
        for l in &mut m.links {
            l.props.ei *= 0.1;
            l.props.ea *= 0.1;
        }
        m.analysis.integrator = Integrator::GeneralizedAlpha { rho_inf: 0.8 };
        m.analysis.subintervals = Subintervals::Auto;
        let f = Simulation::new(m).unwrap().run(None).unwrap_err();
        eprintln!("E = 0.3 MPa, dt = {dt}: {}", f.error);
        // Named as an instability, and the check run with dt/2 fails at the same time: the
        // message says it is the mechanism, not the integrator.
        let SimError::Instability { t: t_fail, check, .. } = &f.error else { panic!("{}", f.error) };
        let t_fail = *t_fail;
        let Some(InstabilityCheck::SameTime { from, at }) = check else { panic!("{check:?}") };
        assert!((at - t_fail).abs() <= 2.0 * dt && *from < at - 0.05, "{from} {at} vs {t_fail}");
        assert!(f.error.to_string().contains("does not move with the time step"), "{}", f.error);
        let r = &f.partial;
        assert_finite(r);
        let (t, total, work) = (col(r, "t"), col(r, "energy.total"), col(r, "energy.input_work"));
        let k = t.iter().position(|&x| x >= 0.99 - 1e-9).unwrap();
        let balance = (total[k] - total[0]).abs() / work[k];
        let slider_min = col(r, "slider.x").iter().fold(f64::INFINITY, |m, v| m.min(*v));
        let wound = col(r, "crank.psi").iter().fold(0.0f64, |m, v| m.max(*v));
        eprintln!(
            "  to 0.99 s: energy balance {balance:.1e} of the input work, slider down to {slider_min:.3} m, \
             crank root turned {wound:.2} rad"
        );
        assert!(slider_min < -0.1 && wound > 4.0 * std::f64::consts::PI, "{slider_min} {wound}");
        (t_fail, balance)
    };
    let (t1, b1) = soft(0.005);
    let (t2, b2) = soft(0.0025);
    assert!((0.95..1.1).contains(&t1) && (t1 - t2).abs() < 0.03, "{t1} vs {t2}");
    assert!(b1 < 3e-3 && b1 / b2 > 3.0, "{b1:e} then {b2:e}");
}

#[test]
fn a_failure_that_moves_later_with_half_the_step_is_the_steps() {
    // Undamped Newmark on the rubber crank at dt = 0.009 fails at 2.67 s; from its checkpoint at
    // 2.25 s the check run with dt/2 fails later, at 2.90 s, short of its end: the sawtooth was
    // already under way at the checkpoint. That was the verdict "the mechanism", yet the
    // scene's own dt = 0.005 runs to 3 s: the failure moves with the step. (Where such a
    // growing sawtooth ends depends on rounding: at dt = 0.01 the check run failed three steps
    // later until the Newton iteration changed, and now fails at 2.61 s, sooner.)
    let f = Simulation::new(scene("slider_crank_rubber", Some(0.009), None)).unwrap().run(None).unwrap_err();
    let SimError::Instability { t, check, .. } = &f.error else { panic!("{}", f.error) };
    assert!(matches!(check, Some(InstabilityCheck::Later { at, .. }) if at > t), "{check:?}");
    assert!(f.error.to_string().contains("fails later"), "{}", f.error);
    let r = run(scene("slider_crank_rubber", Some(0.005), None));
    assert!((col(&r, "t").last().unwrap() - 3.0).abs() < 1e-9);
}

/// The very soft crank with a slider block of mass `block_mass` kg: a short, heavy, stiff link
/// between the rod's end and the slider (the slider then holds the block's angle), the stand-in
/// for a lumped slider mass until joints carry masses.
fn very_soft_crank_with_a_slider_block(block_mass: f64) -> Model {
    let section_area = 7.225e-5;
    let rho = block_mass / (section_area * 0.01);
    let original = gmsm_mechanism::builtin::text("slider_crank_rubber").unwrap();
    let mut text = original.to_string();
    for (from, to) in [
        ("E = 3e6", "E = 3e5".to_string()),
        (
            "integrator = { kind = \"newmark\", a1 = 0.5, a2 = 0.5 }",
            "integrator = { kind = \"generalized_alpha\", rho_inf = 0.8 }".into(),
        ),
        ("subintervals = 20", "subintervals = \"auto\"".into()),
        (
            "[[links]]\nname = \"crank\"",
            format!(
                "[materials.block]\nE = 2e11\nrho = {rho}\n\n[[links]]\nname = \"block\"\nlength = 0.01\nmaterial = \"block\"\n\
             section = \"bar\"\nstart = [0.59, 0.0]\n\n[[links]]\nname = \"crank\""
            ),
        ),
        (
            "ends = [\"rod.start\"]\naxis = [1.0, 0.0]",
            "ends = [\"block.start\"]\naxis = [1.0, 0.0]\nrotation = \"clamped\"\n\n\
          [[joints]]\nname = \"J4\"\nkind = \"pin\"\nends = [\"block.end\", \"rod.start\"]"
                .into(),
        ),
    ] {
        assert!(text.contains(from), "the rubber crank scene no longer has {from:?}");
        text = text.replace(from, &to);
    }
    gmsm_mechanism::scene::from_toml(&text, "soft crank with a slider block")
        .unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_slider_mass_carries_the_very_soft_crank_past_its_stop() {
    // Why the very soft crank stops at 1.01 s (the test above): its slider end is massless, and
    // there the model has a finite-time singularity, not the method. Approaching the stop the
    // slider's speed grows as (t* - t)^(-1/2) (-1.78, -2.14, -2.90, -3.92 m/s at 0.98, 0.99,
    // 1.00, 1.005 s, the same to 3 digits at dt = 0.0025, 0.00125, 0.000625) while the kinetic
    // energy stays at 0.087 J: a point without mass can reach any speed with finite energy. Give
    // the end a mass and the stop moves, then goes: 1 % of the rod's mass stops at 1.015 s, 10 %
    // at 1.035 s, 100 % at 1.28 s (another whip, at the crank), 10 times the rod's mass runs.
    let rod_mass = 2550.0 * 7.225e-5 * 0.4;
    let mut m = very_soft_crank_with_a_slider_block(10.0 * rod_mass);
    m.analysis.t_end = 1.5;
    let r = run(m);
    let (t, total, work) = (col(&r, "t"), col(&r, "energy.total"), col(&r, "energy.input_work"));
    let end = *work.last().unwrap();
    let balance = (total.last().unwrap() - total[0]).abs() / end;
    let slider_min = col(&r, "slider.x").iter().fold(f64::INFINITY, |m, v| m.min(*v));
    eprintln!(
        "slider block of 10 rod masses: to t = {:.2} s, balance {balance:.1e} of the input work, slider down to {slider_min:.3} m",
        t.last().unwrap()
    );
    assert!((t.last().unwrap() - 1.5).abs() < 1e-9 && balance < 1e-3, "{balance}");
}
