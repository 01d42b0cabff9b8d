//! `Result`: a run's time series as numpy arrays, with its statistics and error estimate.
//!
//! It reads like a pandas `DataFrame`: `len()` is the number of rows (instants), while
//! iteration, `keys()`, `in` and `[]` go by column name.

use gmsm_mechanism::accuracy::{ErrorEstimate, ToleranceReport};
use gmsm_mechanism::results::RunResult;
use numpy::PyArray1;
use pyo3::exceptions::{PyKeyError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyIterator, PyList};
use pythonize::pythonize;

use crate::arrays::array;

/// The deformed shape at one instant: `(t, [(link, x, y)])`.
pub(crate) type Snapshot = (f64, Vec<(String, Vec<f64>, Vec<f64>)>);

/// A run's time series.
#[pyclass(name = "Result", module = "gmsm")]
pub struct PyRunResult {
    inner: RunResult,
    snapshots: Vec<Snapshot>,
    errors: Option<ErrorEstimate>,
    tolerance: Option<ToleranceReport>,
}

impl PyRunResult {
    pub(crate) fn new(inner: RunResult, snapshots: Vec<Snapshot>) -> Self {
        Self { inner, snapshots, errors: None, tolerance: None }
    }

    /// With the report of the tolerance search that chose its steps.
    pub(crate) fn with_tolerance(mut self, report: Option<ToleranceReport>) -> Self {
        self.tolerance = report;
        self
    }

    pub(crate) fn with_estimate(mut self, errors: Option<ErrorEstimate>) -> Self {
        self.errors = errors;
        self
    }
}

#[pymethods]
impl PyRunResult {
    /// Times, s.
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array(py, self.inner.column("t").unwrap_or_default())
    }

    /// Every column name.
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.inner.columns.clone()
    }

    /// Column names (as for a mapping or a DataFrame).
    fn keys(&self) -> Vec<String> {
        self.inner.columns.clone()
    }

    /// Iterates over the column names (as a DataFrame does).
    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyIterator>> {
        PyList::new(py, &self.inner.columns)?.try_iter()
    }

    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.inner.column(name).map(|c| array(py, c)).ok_or_else(|| {
            PyKeyError::new_err(format!("no column {name:?}; columns: {:?}", self.inner.columns))
        })
    }

    fn __contains__(&self, name: &str) -> bool {
        self.inner.columns.iter().any(|c| c == name)
    }

    /// The number of rows (recorded instants), as for a DataFrame.
    fn __len__(&self) -> usize {
        self.inner.rows.len()
    }

    /// Energies: `kinetic`, `strain`, `potential`, `input_work`, `total`, and in a damped scene
    /// `damping` (dissipated since t = 0), as numpy arrays.
    #[getter]
    fn energy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for c in &self.inner.columns {
            if let Some(k) = c.strip_prefix("energy.") {
                d.set_item(k, array(py, self.inner.column(c).unwrap_or_default()))?;
            }
        }
        Ok(d)
    }

    /// The run in a few numbers, a design study's row: per probe column ``COLUMN.min``,
    /// ``.max``, ``.final``, ``.rms``; ``energy.drift``; ``newton.mean_iterations``,
    /// ``newton.max_iterations``, ``steps``; with an error estimate ``COLUMN.error`` (its space
    /// and time parts' maxima added). The same columns as ``gmsm sweep``'s.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in self.inner.summary() {
            d.set_item(k, v)?;
        }
        if let Some(e) = &self.errors {
            for (k, v) in e.summary() {
                d.set_item(k, v)?;
            }
        }
        for (k, v) in self.tolerance.iter().flat_map(ToleranceReport::summary) {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    /// Run statistics: steps, Newton iterations (total, mean, max), Jacobians, wall time, N.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.inner.stats;
        // Every field of RunStats by its own name, and the mean the Rust side computes.
        let d = pythonize(py, s)?.cast_into::<PyDict>()?;
        d.set_item("mean_iterations", s.mean_iterations())?;
        if let Some(e) = &self.errors {
            let est = PyDict::new(py);
            for c in &e.columns {
                let item = PyDict::new(py);
                item.set_item("space_max", c.space.map(|v| v.0))?;
                item.set_item("space_end", c.space.map(|v| v.1))?;
                item.set_item("time_max", c.time.map(|v| v.0))?;
                item.set_item("time_end", c.time.map(|v| v.1))?;
                item.set_item("extrapolated_max", c.extrapolated.map(|v| v.0))?;
                item.set_item("extrapolated_end", c.extrapolated.map(|v| v.1))?;
                est.set_item(&c.column, item)?;
            }
            d.set_item("error_estimate", est)?;
            d.set_item("error_notes", e.notes.clone())?;
            d.set_item("time_order", e.time_order)?;
            d.set_item("space_from", e.space_from.key())?;
            // When a companion failed part-way, its estimate covers t <= this only.
            d.set_item("space_estimate_until", e.covered_until.0)?;
            d.set_item("time_estimate_until", e.covered_until.1)?;
            // Whether the values are Richardson-extrapolated (analysis.extrapolate).
            d.set_item("extrapolated", e.extrapolated)?;
            // Out of which errors: "time_and_space", "space", or "off" when not extrapolated.
            d.set_item("extrapolation", e.extrapolation.key())?;
            // The run with its estimate from start to finish, and what the companions took.
            d.set_item("estimate_wall_time", e.wall_time)?;
            d.set_item("companions_wall_time", e.companions_wall_time)?;
        }
        if let Some(r) = &self.tolerance {
            d.set_item("tolerance", pythonize(py, r)?)?;
        }
        Ok(d)
    }

    /// Deformed shapes recorded during the run: a list of `(t, {link: (x, y)})`.
    #[getter]
    fn snapshots<'py>(&self, py: Python<'py>) -> PyResult<Vec<(f64, Bound<'py, PyDict>)>> {
        self.snapshots
            .iter()
            .map(|(t, links)| {
                let d = PyDict::new(py);
                for (name, x, y) in links {
                    d.set_item(name, (array(py, x.clone()), array(py, y.clone())))?;
                }
                Ok((*t, d))
            })
            .collect()
    }

    /// Writes the CSV (header `t`, probe columns, `energy.*`).
    fn to_csv(&self, path: &str) -> PyResult<()> {
        std::fs::write(path, self.inner.to_csv())
            .map_err(|e| PyRuntimeError::new_err(format!("cannot write {path}: {e}")))
    }

    fn __repr__(&self) -> String {
        format!("Result({} rows, columns {:?})", self.inner.rows.len(), self.inner.columns)
    }
}
