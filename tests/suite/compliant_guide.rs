//! The shipped parallel leaf-spring guide (`compliant_guide`): in the linear range its stiffness
//! is 24 EI / L^3 and its coupler sinks by the parasitic motion 0.6 δ² / L (two leaves bent into
//! an S, guided at both ends); the reactions balance the load.

/// The guide under a lateral force `f` (N): the coupler's (dx, dy) and the outputs by name.
fn guide(f: f64) -> (f64, f64, gmsm_mechanism::results::StaticResult) {
    let text = gmsm_mechanism::builtin::text("compliant_guide").unwrap();
    let text = text.replace("force = [10.0, 0.0]", &format!("force = [{f}, 0.0]"));
    let model = gmsm_mechanism::scene::from_toml(&text, "<guide>").unwrap_or_else(|e| panic!("{e}"));
    let r = gmsm_mechanism::statics::solve_static(&model).unwrap_or_else(|e| panic!("{e}"));
    (r.probe("coupler.dx").unwrap(), r.probe("coupler.dy").unwrap(), r)
}

const EI: f64 = 200e9 * 0.010 * 0.0005 * 0.0005 * 0.0005 / 12.0;
const L: f64 = 0.05;

#[test]
fn the_guide_is_24_ei_over_l3_stiff_and_sinks_by_0_6_delta_squared_over_l() {
    let f = 0.05;
    let ((ax, ay, _), (bx, by, _)) = (guide(f), guide(-f));
    // Odd part: the stiffness; even part: the parasitic motion.
    let (delta, sink) = (0.5 * (ax - bx), 0.5 * (ay + by));
    let (k, exact) = (f / delta, 24.0 * EI / L.powi(3));
    let parasitic = -0.6 * delta * delta / L;
    eprintln!(
        "guide: k = {k:.6} N/m vs 24EI/L^3 = {exact:.6} N/m ({:.1e}); sink {sink:.6e} m vs -0.6 delta^2/L = {parasitic:.6e} m ({:.1e})",
        k / exact - 1.0,
        sink / parasitic - 1.0
    );
    assert!((k / exact - 1.0).abs() < 1e-6);
    assert!((sink / parasitic - 1.0).abs() < 1e-3);
}

#[test]
fn at_its_rated_10_n_the_guide_strokes_2_5_mm_and_the_ground_holds_the_load() {
    let (dx, dy, r) = guide(10.0);
    let linear = 10.0 * L.powi(3) / (24.0 * EI);
    let fx: f64 = r.reactions.iter().map(|re| re.force[0]).sum();
    let fy: f64 = r.reactions.iter().map(|re| re.force[1]).sum();
    // Moments about the left base: the bases' moments, the right base's force at 5 mm, and
    // the load at the coupler, (dx, L + dy) from it.
    let right = &r.reactions[1];
    let moment: f64 = r.reactions.iter().map(|re| re.moment).sum::<f64>() + 0.005 * right.force[1];
    let load_moment = -(L + dy) * 10.0;
    eprintln!(
        "10 N: stroke {dx:.6e} m (linear {linear:.6e}), sink {dy:.6e} m (0.6 d^2/L = {:.6e}); reactions sum ({fx:.3e}, {fy:.3e}) N, moment {:.3e} N m",
        0.6 * dx * dx / L,
        moment + load_moment
    );
    assert!((dx / linear - 1.0).abs() < 0.01, "{dx}");
    assert!((fx + 10.0).abs() < 1e-9 && fy.abs() < 1e-9);
    assert!((moment + load_moment).abs() < 1e-9, "{moment} {load_moment}");
}
