//! A flexible robot arm with a 0.2 kg payload on a hub with inertia: driven by a torque
//! profile and left free (`robot_arm_payload`), then by a rest-to-rest prescribed move and held
//! (`robot_arm_payload_move`). Writes both CSVs (the tip in the hub frame) and prints the period
//! of the residual vibration after the drive, from the zero crossings of the tip deflection.
//!
//! `cargo run --release --example robot_arm`

fn main() -> Result<(), Box<dyn std::error::Error>> {
    for name in ["robot_arm_payload", "robot_arm_payload_move"] {
        let model = gmsm::mechanism::builtin::load(name)?;
        let r = gmsm::run_scene(model, &format!("{name}.csv"))?;
        let (t, y) = (r.column("t").unwrap_or_default(), r.column("tip.y_local").unwrap_or_default());
        // Zero crossings after the drive (1 s), two per period.
        let c: Vec<f64> = (1..t.len())
            .filter(|&i| t[i - 1] > 1.2 && y[i - 1] * y[i] < 0.0)
            .map(|i| t[i - 1] + (t[i] - t[i - 1]) * y[i - 1] / (y[i - 1] - y[i]))
            .collect();
        if c.len() >= 3 {
            let periods = (c.len() - 1) / 2;
            let period = (c[2 * periods] - c[0]) / periods as f64;
            let amplitude =
                y.iter().zip(&t).filter(|(_, t)| **t > 1.2).fold(0.0f64, |m, (v, _)| m.max(v.abs()));
            println!(
                "{name}: residual vibration period {period:.5} s ({:.3} Hz), tip deflection amplitude {:.1} mm",
                1.0 / period,
                amplitude * 1e3
            );
        }
    }
    Ok(())
}
