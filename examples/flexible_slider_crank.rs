//! The flexible slider crank benchmark: a crank at a constant 150 rad/s from t = 0 (it starts
//! with the velocities its joints imply), a steel rod 0.30 m of d = 6 mm, a slider block of half
//! the rod's mass. Writes `flexible_slider_crank.csv` with the rod's mid-span deflection from its
//! chord and the slider position over three revolutions.
//!
//! `cargo run --release --example flexible_slider_crank`

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let model = gmsm::mechanism::builtin::load("flexible_slider_crank")?;
    gmsm::run_scene(model, "flexible_slider_crank.csv")?;
    Ok(())
}
