//! The module's analyses besides time stepping: a static solve, natural modes, a work-precision
//! report.

use gmsm_mechanism::accuracy::{PrecisionError, work_precision};
use gmsm_mechanism::modes::natural_modes;
use gmsm_mechanism::observe::{check_column, probe_columns};
use gmsm_mechanism::path::trace_path;
use gmsm_mechanism::results::RunResult;
use gmsm_mechanism::scene::SceneError;
use gmsm_mechanism::statics::solve_static as rust_static;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use pythonize::pythonize;

use crate::errors::{run_failure, sim_error, value_error};
use crate::scene::Scene;
use crate::static_result::PyStaticResult;

/// Static equilibrium of a static scene: a `StaticResult`, read like a dict of its outputs
/// (probe values, reactions, `energy.strain`) with `shape(link)`. A solve that fails raises
/// `SolverError` (`.t` is None).
#[pyfunction]
pub(crate) fn solve_static(py: Python<'_>, scene: &Scene) -> PyResult<PyStaticResult> {
    let model = scene.model.clone();
    let r =
        py.detach(move || rust_static(&model)).map_err(|e| sim_error(py, e, RunResult::default(), None))?;
    Ok(PyStaticResult::new(r))
}

/// The `count` lowest natural modes about the scene's static equilibrium (loads, holds and
/// gravity applied): `{"scene", "modes": [{"omega2", "frequency", "kind", "shapes": [{"link",
/// "u", "dx", "dy", "dpsi"}]}], "frequencies", "unstable", "complex", "linearised_about",
/// "notes" (when there are any), "wall_time"}`. Frequencies
/// in Hz (negative: an unstable direction's growth rate over 2π), `kind` "elastic", "rigid" or
/// "unstable", `unstable` the equilibrium's count of unstable directions.
#[pyfunction]
#[pyo3(signature = (scene, count=6))]
pub(crate) fn modes<'py>(py: Python<'py>, scene: &Scene, count: usize) -> PyResult<Bound<'py, PyDict>> {
    let model = scene.model.clone();
    let r = py
        .detach(move || natural_modes(&model, count))
        .map_err(|e| sim_error(py, e, RunResult::default(), None))?;
    if let Some(why) = &r.stopped {
        // The modes below are good and returned; that fewer came back than asked is said.
        let message =
            std::ffi::CString::new(format!("{why}: the {} lowest modes are returned", r.modes.len()))
                .unwrap_or_default();
        PyErr::warn(py, &py.get_type::<pyo3::exceptions::PyRuntimeWarning>(), &message, 1)?;
    }
    let d = pythonize(py, &r)?.cast_into::<PyDict>()?;
    d.set_item("frequencies", r.frequencies())?;
    Ok(d)
}

/// The equilibrium path of a static scene (its `[path]`, or the load factor from 0 to `to`):
/// `{"scene", "columns", "rows", "kinds", "unstable", "stop", "newton_iterations",
/// "wall_time"}`; `rows[i]` holds `lambda` then every output of point `i`, `kinds[i]` is
/// "start", "regular", "limit", "bifurcation", "contact" (a stop or contact closes or opens)
/// or "end".
#[pyfunction]
#[pyo3(signature = (scene, to=None, max_points=None))]
pub(crate) fn path<'py>(
    py: Python<'py>,
    scene: &Scene,
    to: Option<f64>,
    max_points: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let model = scene.model.clone();
    let mut settings = model.path.clone().unwrap_or_default();
    if let Some(to) = to {
        settings.to = to;
    }
    if let Some(n) = max_points {
        settings.max_points = n;
    }
    let settings =
        settings.checked().map_err(|e| value_error(SceneError::setting("path()", e).to_string()))?;
    let r = py
        .detach(move || trace_path(&model, &settings))
        .map_err(|e| sim_error(py, e, RunResult::default(), None))?;
    let doc: serde_json::Value =
        serde_json::from_str(&r.to_json()).map_err(|e| value_error(e.to_string()))?;
    Ok(pythonize(py, &doc)?)
}

/// Work-precision report of a dynamic scene for one column (default: the first probe column):
/// `{"column", "reference", "reference_error", "points": [{"knob", "value", "wall_time",
/// "max_error", "end_error", "mean_iterations", "failure"}]}`. A reference run that fails
/// raises `SolverError` with its rows in `.partial`.
#[pyfunction]
#[pyo3(signature = (scene, probe=None, t_end=None))]
pub(crate) fn precision<'py>(
    py: Python<'py>,
    scene: &Scene,
    probe: Option<String>,
    t_end: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let model = scene.model.clone();
    let column = probe
        .or_else(|| probe_columns(&model).into_iter().next())
        .ok_or_else(|| value_error("the scene has no probes; pass probe=\"energy.total\""))?;
    check_column(&model, &column).map_err(|e| value_error(format!("probe: {e}")))?;
    let report = py.detach(move || work_precision(&model, &column, t_end)).map_err(|e| {
        let message = e.to_string();
        match e {
            PrecisionError::Column(_) => value_error(message),
            PrecisionError::Reference { failure, .. } => run_failure(py, *failure, Vec::new(), Some(message)),
        }
    })?;
    let d = pythonize(py, &report)?.cast_into::<PyDict>()?;
    d.set_item("table", report.table())?;
    Ok(d)
}
