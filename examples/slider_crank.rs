//! Paper Example 3: the elastic slider crank (aluminium; `rubber` as first argument for the
//! rubber links). Prints the slider stroke, the energy balance and the wall time, and writes a
//! CSV of probes and energies.
//!
//! `cargo run --release --example slider_crank [rubber] [out.csv]`

use gmsm_mechanism::dynamics::Simulation;
use gmsm_mechanism::model::Model;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let rubber = args.first().is_some_and(|a| a == "rubber");
    let path = if rubber { "scenes/slider_crank_rubber.toml" } else { "scenes/slider_crank.toml" };
    let csv = args.iter().find(|a| a.ends_with(".csv")).cloned().unwrap_or_else(|| "slider_crank.csv".into());
    let model = Model::from_file(path)?;
    let mut sim = Simulation::new(model)?;
    let res = sim.run(None)?;
    let x = res.column("slider.x").unwrap_or_default();
    let w = res.column("energy.input_work").unwrap_or_default();
    let total = res.column("energy.total").unwrap_or_default();
    let (lo, hi) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
    let drift = total.iter().fold(0.0f64, |m, v| m.max((v - total[0]).abs()));
    let s = &res.stats;
    println!("{path}: {} steps to t = {:.3} s in {:.3} s wall", s.steps, sim.t(), s.wall_time);
    println!("  slider x in [{lo:.6}, {hi:.6}] m");
    println!(
        "  input work {:.6e} J, max |energy drift| {drift:.3e} J ({:.2e} of the work)",
        w.last().unwrap_or(&0.0),
        drift / w.iter().fold(0.0f64, |m, v| m.max(v.abs()))
    );
    println!("  Newton iterations per step: mean {:.2}, max {}", s.mean_iterations(), s.max_iterations);
    std::fs::write(&csv, res.to_csv())?;
    println!("  wrote {csv}");
    Ok(())
}
