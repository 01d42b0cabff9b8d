//! `SolverError`, and the one conversion of a Rust failure to a Python exception that every
//! entry point uses: bad settings are a `ValueError`, everything else a `SolverError` carrying
//! when (`.t`), what (`.kind`, and for an instability the check run's `.verdict`), Newton's
//! `.iterations` and `.residual` where it failed, and what was computed before (`.partial`).

use gmsm_mechanism::error::{InstabilityCheck, SimError};
use gmsm_mechanism::results::{RunFailure, RunResult};
use gmsm_mechanism::scene::SceneError as RustSceneError;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;

use crate::result::{PyRunResult, Snapshot};

pyo3::create_exception!(
    gmsm,
    SolverError,
    PyRuntimeError,
    "A run or solve that stopped: `.t`, `.kind`, `.verdict`, `.iterations`, `.residual`, and what was computed before the failure in `.partial`."
);

pyo3::create_exception!(
    gmsm,
    SceneError,
    PyValueError,
    "A scene that is not valid: the message names the file, table and key; `.file`, `.table`, `.key` and `.line` (1-based) hold them, None where the error has none."
);

/// A scene that could not be read or validated: `SceneError` located in `text`, the source it
/// was read from (`None`: none at hand, no line).
pub(crate) fn scene_error(py: Python<'_>, e: &RustSceneError, text: Option<&str>) -> PyErr {
    let err = SceneError::new_err(e.to_string());
    let at = e.location(text.unwrap_or(""));
    let set = || -> PyResult<()> {
        let value = err.value(py);
        value.setattr("file", at.file)?;
        value.setattr("table", at.table)?;
        value.setattr("key", at.key)?;
        value.setattr("line", text.and(at.line))?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(failed) => failed,
    }
}

/// A user mistake: `ValueError` with the located message.
pub(crate) fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// What `.kind` says of an error.
fn kind(e: &SimError) -> &'static str {
    match e {
        SimError::StepFailed { .. } => "step_failed",
        SimError::TooFewSubintervals { .. } => "too_few_subintervals",
        SimError::Instability { .. } => "instability",
        SimError::EnergyGrowth { .. } => "energy_growth",
        SimError::Static { .. } | SimError::Start { .. } => "static_failed",
        SimError::Setup(_) => "setup",
        SimError::Interrupted { .. } => "interrupted",
    }
}

/// An error of `SimError` kind: `Setup` (settings that cannot be run) is a `ValueError`, any
/// other a `SolverError` with `partial` as what was computed before. `at` is the time of a
/// failure that has none of its own (a start-up at `t = 0`; `None` for statics).
pub(crate) fn sim_error(py: Python<'_>, e: SimError, partial: RunResult, at: Option<f64>) -> PyErr {
    if matches!(e, SimError::Setup(_)) {
        return value_error(&e);
    }
    let message = e.to_string();
    solver_error(py, &e, message, PyRunResult::new(partial, Vec::new()), at)
}

/// A run that stopped part-way: a `SolverError` with every row (and snapshot) recorded, and
/// `message` (the failure's own when `None`).
pub(crate) fn run_failure(
    py: Python<'_>,
    f: RunFailure,
    snapshots: Vec<Snapshot>,
    message: Option<String>,
) -> PyErr {
    let message = message.unwrap_or_else(|| f.to_string());
    solver_error(py, &f.error, message, PyRunResult::new(f.partial, snapshots), None)
}

fn solver_error(
    py: Python<'_>,
    e: &SimError,
    message: String,
    partial: PyRunResult,
    at: Option<f64>,
) -> PyErr {
    let newton = match e {
        SimError::StepFailed { source, .. }
        | SimError::TooFewSubintervals { source, .. }
        | SimError::Static { source, .. }
        | SimError::Start { source, .. } => source.not_converged(),
        _ => None,
    };
    let verdict = match e {
        SimError::Instability { check: Some(InstabilityCheck::SameTime { .. }), .. } => Some("mechanism"),
        SimError::Instability { check: Some(InstabilityCheck::Sooner { .. }), .. } => Some("integrator"),
        SimError::Instability {
            check: Some(InstabilityCheck::Passed { .. } | InstabilityCheck::Later { .. }),
            ..
        } => Some("time_step"),
        _ => None,
    };
    // A Ctrl-C is Python's own KeyboardInterrupt, with the same attributes.
    let err = match e {
        SimError::Interrupted { .. } => PyKeyboardInterrupt::new_err(message),
        _ => SolverError::new_err(message),
    };
    let set = || -> PyResult<()> {
        let value = err.value(py);
        value.setattr("t", e.time().or(at))?;
        value.setattr("iterations", newton.map(|n| n.iterations))?;
        value.setattr("residual", newton.map(|n| n.residual))?;
        value.setattr("partial", Py::new(py, partial)?)?;
        value.setattr("kind", kind(e))?;
        value.setattr("verdict", verdict)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(failed) => failed,
    }
}
