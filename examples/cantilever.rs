//! Static large deflection: the spring-steel cantilever under a dead tip force
//! P L²/EI = 10, through the full link model and joint library, against Bisshopp–Drucker.
//!
//! `cargo run --release --example cantilever`

use gmsm::mechanism::reference::elastica_tip_force;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = gmsm::mechanism::builtin::load("cantilever")?;
    let length = model.links[0].props.length;
    gmsm::run_scene(model, "cantilever.csv")?;
    if let Some(exact) = elastica_tip_force(10.0) {
        println!(
            "  exact tip      x = {:+.9}, y = {:+.9} (Bisshopp & Drucker)",
            exact.x * length,
            exact.y * length
        );
    }
    Ok(())
}
