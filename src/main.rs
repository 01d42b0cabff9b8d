//! The `gmsm` command line (scene runner). The scene format and time stepper land with the
//! mechanism crate; until then this binary says so instead of pretending.

use std::process::ExitCode;

fn main() -> ExitCode {
    eprintln!(
        "gmsm {}: the scene runner (`gmsm run SCENE`) is not built yet.\n\
         What works today: the numerical core and its static validations, e.g.\n  \
         cargo run --release --example elastica",
        env!("CARGO_PKG_VERSION")
    );
    ExitCode::from(2)
}
