//! Paper Example 3: the elastic slider crank driven by a torque pulse, aluminium links
//! (`rubber` as argument for the rubber ones). Writes `slider_crank.csv`.
//!
//! `cargo run --release --example slider_crank [rubber]`

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let rubber = std::env::args().nth(1).is_some_and(|a| a == "rubber");
    let name = if rubber { "slider_crank_rubber" } else { "slider_crank" };
    let model = gmsm::mechanism::builtin::load(name)?;
    gmsm::run_scene(model, &format!("{name}.csv"))?;
    Ok(())
}
