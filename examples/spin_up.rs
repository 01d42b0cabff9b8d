//! Paper Example 2: the spin-up beam (`case2` as argument for Case 2). Prints the tip
//! deflection in the hub frame and the axial extension; writes `spin_up.csv`.
//!
//! `cargo run --release --example spin_up [case2]`

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let case2 = std::env::args().nth(1).is_some_and(|a| a == "case2");
    let name = if case2 { "spin_up_case2" } else { "spin_up" };
    let model = gmsm::mechanism::builtin::load(name)?;
    gmsm::run_scene(model, &format!("{name}.csv"))?;
    Ok(())
}
