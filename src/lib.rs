//! # gmsm: highly elastic planar mechanisms by the generalized multiple shooting method
//!
//! The root package: the `gmsm` command line and the examples, tests and benchmarks of the
//! workspace. The library lives in two crates, re-exported here:
//!
//! - [`core`] (`gmsm-core`): ODE trait, RK4 marchers, multiple shooting, Newton on faer;
//! - [`mechanism`] (`gmsm-mechanism`): the beam model, joints, scenes and time stepping.
//!
//! [`run_scene`] is what the examples share: run a scene, print a summary, write a CSV.

pub use gmsm_core as core;
pub use gmsm_mechanism as mechanism;

use gmsm_mechanism::dynamics::{RunResult, Simulation, solve_static};
use gmsm_mechanism::model::Model;

/// Smallest and largest value of a series.
pub fn range(v: &[f64]) -> (f64, f64) {
    v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(*x), b.max(*x)))
}

/// Runs `model` (statics or dynamics), prints a summary with the ranges of `highlight`
/// columns, the energy balance and the wall time, and writes every column to `csv`.
///
/// A run that stops early prints where and why, writes what it computed, and returns the error.
pub fn run_scene(
    model: Model,
    highlight: &[&str],
    csv: &str,
) -> Result<RunResult, Box<dyn std::error::Error>> {
    if !model.analysis.dynamic {
        let r = solve_static(&model)?;
        println!("{}: static equilibrium in {:.2} ms", model.name, 1e3 * r.wall_time);
        for (k, v) in &r.probes {
            println!("  {k:<14} {v:+.9}");
        }
        println!("  strain energy  {:.6e} J", r.strain_energy);
        let header: Vec<&str> = r.probes.iter().map(|(k, _)| k.as_str()).collect();
        let values: Vec<String> = r.probes.iter().map(|(_, v)| format!("{v:.12e}")).collect();
        std::fs::write(csv, format!("{}\n{}\n", header.join(","), values.join(",")))?;
        println!("  wrote {csv}");
        return Ok(RunResult::default());
    }
    let name = model.name.clone();
    let mut sim = Simulation::new(model)?;
    let (res, failure) = match sim.run(None) {
        Ok(r) => (r, None),
        Err(f) => (f.partial.clone(), Some(f)),
    };
    let s = &res.stats;
    println!(
        "{name}: {} steps of {} s to t = {:.3} s, N = {} subintervals, {:.3} s wall",
        s.steps,
        sim.dt(),
        sim.t(),
        s.subintervals,
        s.wall_time
    );
    for &h in highlight {
        if let Some(c) = res.column(h) {
            let (lo, hi) = range(&c);
            println!("  {h:<18} from {lo:+.6e} to {hi:+.6e}");
        }
    }
    if let (Some(total), Some(strain), Some(work)) =
        (res.column("energy.total"), res.column("energy.strain"), res.column("energy.input_work"))
    {
        let drift = total.last().unwrap_or(&0.0) - total[0];
        let scale = total[0].abs().max(strain[0]).max(range(&work).1.abs()).max(f64::MIN_POSITIVE);
        println!("  energy drift       {drift:+.3e} J ({:+.2e} of {scale:.4e} J)", drift / scale);
    }
    println!(
        "  Newton iterations  {:.2} per step on average, {} at most",
        s.mean_iterations(),
        s.max_iterations
    );
    std::fs::write(csv, res.to_csv())?;
    println!("  wrote {csv}");
    match failure {
        Some(f) => Err(Box::new(*f)),
        None => Ok(res),
    }
}
