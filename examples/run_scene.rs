//! Runs any shipped scene by name, or a scene file: prints a summary and writes a CSV.
//!
//! `cargo run --release --example run_scene -- spin_up [out.csv]`

use gmsm_mechanism::builtin;
use gmsm_mechanism::dynamics::{Simulation, solve_static};
use gmsm_mechanism::model::Model;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let name = args.first().map(String::as_str).unwrap_or("slider_crank");
    let model = if name.ends_with(".toml") { Model::from_file(name)? } else { builtin::load(name)? };
    if !model.analysis.dynamic {
        let r = solve_static(&model)?;
        println!("{}: static solve in {:.3} ms", model.name, 1e3 * r.wall_time);
        for (k, v) in &r.probes {
            println!("  {k} = {v:.9}");
        }
        return Ok(());
    }
    let mut sim = Simulation::new(model)?;
    let res = match sim.run(None) {
        Ok(r) => r,
        Err(f) => {
            eprintln!("stopped: {}", f.error);
            f.partial
        }
    };
    let s = &res.stats;
    println!(
        "{}: {} steps, {:.3} s wall, Newton {:.2} mean / {} max",
        sim.model().name,
        s.steps,
        s.wall_time,
        s.mean_iterations(),
        s.max_iterations
    );
    for (k, c) in res.columns.iter().enumerate().skip(1) {
        let col: Vec<f64> = res.rows.iter().map(|r| r[k]).collect();
        let (lo, hi) =
            col.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
        println!("  {c:<22} [{lo:+.6e}, {hi:+.6e}] last {:+.6e}", col.last().unwrap_or(&0.0));
    }
    let out = args.get(1).cloned().unwrap_or_else(|| format!("{}.csv", sim.model().name));
    std::fs::write(&out, res.to_csv())?;
    println!("  wrote {out}");
    Ok(())
}
