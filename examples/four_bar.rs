//! The README's main job: the paper's elastic four-bar (Example 4), released from a 11 cm push.
//!
//! Not built yet: it needs the beam model, the joint library and Newmark stepping of the
//! mechanism crate. Until then this example says so and runs what exists: the large-deflection
//! cantilever through the same shooting and Newton solver.

fn main() {
    println!("four_bar: not available yet.");
    println!("  missing: the geometrically exact link (paper Eq. 8), rigid-plate joints,");
    println!("           TOML scenes and Newmark / generalized-alpha time stepping.");
    println!("  meanwhile: `cargo run --release --example elastica` solves the static");
    println!("           large-deflection cantilever with the same solver.");
}
