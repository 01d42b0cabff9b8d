//! Optional link terms in dynamics: rotary inertia keeps the energy balance (its kinetic energy
//! is counted), viscous damping dissipates energy monotonically once the input stops.

use crate::common;

use common::{col, run};
use gmsm_mechanism::model::Model;

fn slider_crank_with(extra: &str) -> Model {
    let text = gmsm_mechanism::builtin::text("slider_crank")
        .unwrap()
        .replace("section = \"bar\"\n", &format!("section = \"bar\"\n{extra}\n"))
        .replace("t_end = 3.0", "t_end = 2.0");
    gmsm_mechanism::scene::from_toml(&text, "<slider crank variant>").unwrap()
}

fn w12(r: &gmsm_mechanism::results::RunResult) -> f64 {
    let t = col(r, "t");
    col(r, "energy.input_work")[t.iter().position(|&x| x >= 1.2 - 1e-9).unwrap()]
}

#[test]
fn rotary_inertia_keeps_the_energy_balance() {
    let model = slider_crank_with("rotary_inertia = true");
    assert!(model.links.iter().all(|l| l.props.rotary_inertia));
    let r = run(model);
    let total = col(&r, "energy.total");
    let bal = total.iter().fold(0.0f64, |m, v| m.max((v - total[0]).abs())) / w12(&r);
    eprintln!("rotary inertia: energy balance {bal:.2e} of W(1.2 s)");
    assert!(bal < 1e-3, "{bal:e}");
}

#[test]
fn damping_dissipates_energy_after_the_input_stops() {
    let r = run(slider_crank_with("damping = [0.05, 0.05]"));
    let (t, total) = (col(&r, "t"), col(&r, "energy.total"));
    let after: Vec<f64> = t.iter().zip(&total).filter(|(t, _)| **t > 1.25).map(|(_, e)| *e).collect();
    let rises = after.windows(2).filter(|w| w[1] > w[0] + 1e-12).count();
    let lost = (after[0] - after[after.len() - 1]) / w12(&r);
    eprintln!("damping: {lost:.3e} of W(1.2 s) dissipated in 0.75 s, {rises} rising steps");
    assert!(lost > 1e-3, "damping should dissipate a visible share: {lost:e}");
    assert_eq!(rises, 0, "energy must not rise once the input stops");
}
