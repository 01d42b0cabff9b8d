//! Mechanisms that start moving: a crank driven at a constant 150 rad/s from t = 0 (the
//! flexible slider crank benchmark) starts with the velocity field its joints imply, and links
//! given a velocity in `[[initial.velocity]]` start with it.

use crate::common;

use std::f64::consts::PI;

use gmsm_mechanism::stepping::Simulation;

#[test]
fn a_crank_at_constant_speed_starts_with_the_velocities_its_joints_imply_and_balances_the_drive_work() {
    let r = common::run(common::scene("flexible_slider_crank", None, None));
    let (kinetic, total, work) = (
        common::col(&r, "energy.kinetic"),
        common::col(&r, "energy.total"),
        common::col(&r, "energy.input_work"),
    );
    // At the dead centre: the crank turns at 150 rad/s about the hub, the rod about the slider
    // at 150 r / l, the slider block is at rest.
    let (omega, r_c, l) = (150.0f64, 0.15f64, 0.30f64);
    let (m_crank, m_rod) = (7870.0 * 0.05 * 0.015 * r_c, 7870.0 * 2.8274334e-5 * l);
    let closed = 0.5 * m_crank * r_c * r_c / 3.0 * omega * omega
        + 0.5 * m_rod * l * l / 3.0 * (omega * r_c / l).powi(2);
    let input = work.iter().fold(0.0f64, |m, w| m.max(w.abs()));
    // Over the run (its end) and the largest departure along the way: the time error, 1.1e-4 and
    // 2.4e-4 at dt = 1e-4. Its largest part is the velocities' own: the crank, which the drive
    // turns, starts on the integrator's smooth solution (smooth_start.rs), whose velocities are
    // (omega dt)^2 / 12 low, so its kinetic energy reads 3.7e-5 of 74.7 J low from the first step.
    let balance = (total.last().unwrap() - total[0]).abs() / input;
    let departure = total.iter().map(|e| (e - total[0]).abs()).fold(0.0, f64::max) / input;
    let crank = common::col(&r, "crank.psi");
    let t = common::col(&r, "t");
    let speed = crank.iter().zip(&t).map(|(p, t)| (p - omega * t).abs()).fold(0.0, f64::max);
    let deflection = common::col(&r, "rod_mid.deflection").iter().fold(0.0f64, |m, v| m.max(v.abs()));
    eprintln!(
        "initial kinetic energy {:.6} J vs {closed:.6} J; largest input work {input:.4e} J, energy balance \
         {balance:.2e} of it at the end, {departure:.2e} at most; crank off 150 t by {speed:.1e} rad; mid-span deflection up to {:.3} mm; \
         Newton {:.2} per step",
        kinetic[0],
        deflection * 1e3,
        r.stats.mean_iterations()
    );
    assert!((kinetic[0] / closed - 1.0).abs() < 1e-9, "{} vs {closed}", kinetic[0]);
    assert!(balance < 2e-4, "energy balance {balance}");
    assert!(departure < 3e-4, "energy departure {departure}");
    assert!(speed < 1e-9);
    // Second order: a quarter of it at half the step, which moves the RK4 step along as `--dt`
    // does (the scene gives none). Kept at the one for dt = 1e-4, the step is past the shifted
    // march's limit at 5e-5 and the run marches plain on it, with a space error that fell short
    // of the quarter (departure 8.4e-5).
    let mut half = common::scene("flexible_slider_crank", None, None);
    let o = gmsm_mechanism::model::Overrides { dt: Some(5e-5), ..Default::default() };
    gmsm_mechanism::scene::apply_overrides(&mut half, &o, "test").unwrap();
    let r = common::run(half);
    let total = common::col(&r, "energy.total");
    let finer = total.iter().map(|e| (e - total[0]).abs()).fold(0.0, f64::max) / input;
    eprintln!("at dt = 5e-5: the largest departure {finer:.2e}");
    assert!(departure / finer > 3.0, "{departure} then {finer}");
    // The rod bends a few millimetres, not centimetres: no start-up jolt.
    assert!(deflection > 1e-3 && deflection < 1e-2, "{deflection}");
}

/// A stiff steel rod 0.5 m pinned at the origin, no gravity, given `extra` initial velocity
/// tables.
fn spinning_rod(extra: &str) -> String {
    let analysis =
        "t_end = 0.5\ndt = 1e-3\nintegrator = { kind = \"generalized_alpha\", rho_inf = 0.9 }".into();
    common::OneLink {
        tip_keys: "mass = 0.5".into(),
        tables: format!("[[probes]]\nname = \"root\"\nat = \"rod.start\"\nquantities = [\"psi\"]\n{extra}"),
        ..common::OneLink::pendulum("spinning_rod", analysis)
    }
    .toml()
}

#[test]
fn a_link_given_an_angular_velocity_spins_at_it_and_an_impossible_one_is_refused() {
    let omega = 4.0 * PI;
    let text = spinning_rod(&format!("[[initial.velocity]]\nlink = \"rod\"\nomega = {omega}\n"));
    let model = gmsm_mechanism::scene::from_toml(&text, "<spin>").unwrap();
    let r = common::run(model);
    let (t, psi, kinetic) =
        (common::col(&r, "t"), common::col(&r, "root.psi"), common::col(&r, "energy.kinetic"));
    let off = psi.iter().zip(&t).map(|(p, t)| (p - omega * t).abs()).fold(0.0, f64::max);
    let inertia = 7850.0 * 0.02 * 0.02 * 0.5 * 0.25 / 3.0 + 0.5 * 0.25;
    let drift = kinetic.iter().map(|k| (k - kinetic[0]).abs()).fold(0.0, f64::max) / kinetic[0];
    eprintln!(
        "spinning at {omega:.4} rad/s: angle off omega t by {off:.2e} rad over 0.5 s; kinetic {:.6} J vs \
         {:.6} J, drift {drift:.1e}",
        kinetic[0],
        0.5 * inertia * omega * omega
    );
    assert!((kinetic[0] / (0.5 * inertia * omega * omega) - 1.0).abs() < 1e-9);
    // Newmark acts on the Cartesian points of a turning link: a phase error of about
    // (omega dt)^2 / 12 per radian, 8e-5 over these 6.3 rad.
    assert!(off < 1.5e-4, "{off}");
    assert!(drift < 1e-5, "{drift}");
    // The pivot holds the rod's start: a start velocity across it cannot be.
    let text = spinning_rod("[[initial.velocity]]\nlink = \"rod\"\nvelocity = [0.0, 1.0]\n");
    let model = gmsm_mechanism::scene::from_toml(&text, "<impossible>").unwrap();
    let e = Simulation::new(model).err().expect("a velocity the pivot forbids").to_string();
    assert!(e.contains("initial velocities") && e.contains("contradict the joints"), "{e}");
}

#[test]
fn initial_velocity_mistakes_are_located() {
    for (extra, parts) in [
        (
            "[[initial.velocity]]\nlink = \"arm\"\nomega = 1.0\n",
            &["initial.velocity[0]", "link", "unknown link \"arm\""][..],
        ),
        ("[[initial.velocity]]\nlink = \"rod\"\n", &["initial.velocity[0]", "omega", "give omega"]),
        ("[[initial.velocity]]\nlink = \"rod\"\nomega = inf\n", &["initial.velocity[0]", "omega"]),
        ("[[initial.velocity]]\nlink = \"rod\"\nvelocity = [1.0]\n", &["velocity", "planar"]),
        (
            "[[initial.velocity]]\nlink = \"rod\"\nomega = 1.0\n[[initial.velocity]]\nlink = \"rod\"\nomega = 2.0\n",
            &["initial.velocity[1]", "already"],
        ),
    ] {
        let e =
            gmsm_mechanism::scene::from_toml(&spinning_rod(extra), "bad.toml").expect_err(extra).to_string();
        for p in parts {
            assert!(e.contains(p), "{e:?} should mention {p:?}");
        }
    }
}
