//! Python bindings of gmsm: thin wrappers over the Rust scene, simulation and result types.
//!
//! | piece | file |
//! |---|---|
//! | `Scene`, `builtin_scenes`, `builtin_toml` | `scene.rs` |
//! | `Simulation` | `simulation.rs` |
//! | `Result` | `result.rs` |
//! | `solve_static`, `modes`, `path`, `precision` | `analyses.rs` |
//! | `StaticResult` | `static_result.rs` |
//! | `SolverError` and the one conversion of every Rust failure to Python | `errors.rs` |
//! | numpy conversion | `arrays.rs` |
//!
//! The module function only registers.

mod analyses;
mod arrays;
mod errors;
mod result;
mod scene;
mod simulation;
mod static_result;

use pyo3::prelude::*;

/// The native module; `gmsm/__init__.py` re-exports it.
#[pymodule]
fn _gmsm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<scene::Scene>()?;
    m.add_class::<simulation::PySimulation>()?;
    m.add_class::<result::PyRunResult>()?;
    m.add_class::<static_result::PyStaticResult>()?;
    m.add_function(wrap_pyfunction!(scene::builtin_scenes, m)?)?;
    m.add_function(wrap_pyfunction!(scene::builtin_toml, m)?)?;
    m.add_function(wrap_pyfunction!(analyses::solve_static, m)?)?;
    m.add_function(wrap_pyfunction!(analyses::precision, m)?)?;
    m.add_function(wrap_pyfunction!(analyses::modes, m)?)?;
    m.add_function(wrap_pyfunction!(analyses::path, m)?)?;
    m.add("SolverError", m.py().get_type::<errors::SolverError>())?;
    m.add("SceneError", m.py().get_type::<errors::SceneError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(simulation::_interrupt, m)?)?;
    m.add_function(wrap_pyfunction!(simulation::_clear_interrupt, m)?)?;
    Ok(())
}
