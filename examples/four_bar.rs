//! The README's main job: the paper's elastic four-bar (Example 4). The spring-steel frame is
//! pushed 11 cm at J3, held (static solve), released at t = 0 and simulated for 2 s with
//! generalized-α (ρ∞ = 0.9). Prints the x and y displacement range of the coupler midpoint B,
//! the energy drift and the wall time; writes `four_bar.csv`.
//!
//! `cargo run --release --example four_bar`

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = gmsm::mechanism::builtin::load("four_bar")?;
    gmsm::run_scene(model, "four_bar.csv")?;
    Ok(())
}
