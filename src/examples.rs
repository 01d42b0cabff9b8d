//! What the examples share: a scene run (or solved) with its summary printed and its columns
//! written.

use gmsm_mechanism::model::Model;
use gmsm_mechanism::results::{RunResult, write_run, write_static};
use gmsm_mechanism::statics::solve_static;
use gmsm_mechanism::stepping::Simulation;

use crate::report::{static_summary, summary};

/// Runs `model` (statics or dynamics), prints the summary and writes every column to `csv`.
/// A run that stops early prints where and why, writes what it computed, and returns the error.
pub fn run_scene(model: Model, csv: &str) -> Result<RunResult, Box<dyn std::error::Error>> {
    if !model.analysis.dynamic {
        let r = solve_static(&model)?;
        print!("{}", static_summary(&model.name, &r));
        for path in write_static(&r, csv)? {
            println!("  wrote {path}");
        }
        return Ok(RunResult::default());
    }
    let mut sim = Simulation::new(model)?;
    let outcome = sim.run(None);
    let res = match &outcome {
        Ok(r) => r.clone(),
        Err(f) => f.partial.clone(),
    };
    print!("{}", summary(sim.model(), sim.t(), &res));
    write_run(&res, csv, None, None)?;
    println!("  wrote {csv}");
    match outcome {
        Ok(r) => Ok(r),
        Err(f) => {
            println!("  stopped early: {}", f.error);
            Err(f)
        }
    }
}
