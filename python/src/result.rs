//! `Result`: a run's time series as numpy arrays, with its statistics and error estimate.
//!
//! It reads like a pandas `DataFrame`: `len()` is the number of rows (instants), while
//! iteration, `keys()`, `in` and `[]` go by column name. The rows are turned into one
//! column-major numpy array on the first access and kept: a column is a read-only view of it,
//! never a fresh copy, however often it is read.

use std::sync::OnceLock;

use gmsm_mechanism::results::{ErrorEstimate, RunResult, ToleranceReport, run_metrics, write_csv};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyImportError, PyKeyError, PyOSError};
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict, PyIterator, PyList};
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
    /// Every column, one row of this array each (read-only), made on first access.
    table: OnceLock<Py<PyArray2<f64>>>,
}

impl PyRunResult {
    pub(crate) fn new(inner: RunResult, snapshots: Vec<Snapshot>) -> Self {
        Self { inner, snapshots, errors: None, tolerance: None, table: OnceLock::new() }
    }

    /// The columns as one read-only array, column `k` in row `k`.
    fn table<'py>(&self, py: Python<'py>) -> PyResult<&Bound<'py, PyArray2<f64>>> {
        if self.table.get().is_none() {
            let (rows, cols) = (self.inner.rows.len(), self.inner.columns.len());
            let mut data = vec![0.0; rows * cols];
            for (i, row) in self.inner.rows.iter().enumerate() {
                for (k, v) in row.iter().enumerate().take(cols) {
                    data[k * rows + i] = *v;
                }
            }
            let a = PyArray1::from_vec(py, data).reshape([cols, rows])?;
            a.getattr("flags")?.setattr("writeable", false)?;
            // Another thread may have set it meanwhile: either is the same table.
            let _ = self.table.set(a.unbind());
        }
        Ok(self.table.get().map(|t| t.bind(py)).expect("set above"))
    }

    /// Column `name` as a read-only view of [`table`](Self::table).
    fn view<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        let k = self.inner.columns.iter().position(|c| c == name).ok_or_else(|| {
            PyKeyError::new_err(format!("no column {name:?}; columns: {:?}", self.inner.columns))
        })?;
        self.table(py)?.get_item(k)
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
    fn t<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.view(py, "t")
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

    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyAny>> {
        self.view(py, name)
    }

    /// The run as a pandas DataFrame: index `t` (s), one column per probe, energy and reaction
    /// column. Needs pandas (`pip install "gmsm[sweep]"`).
    fn to_frame<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas").map_err(|_| {
            PyImportError::new_err("Result.to_frame() needs pandas: pip install \"gmsm[sweep]\"")
        })?;
        let data = PyDict::new(py);
        for c in self.inner.columns.iter().filter(|c| *c != "t") {
            data.set_item(c, self.view(py, c)?)?;
        }
        let index = pandas
            .getattr("Index")?
            .call((self.view(py, "t")?,), Some(&[("name", "t")].into_py_dict(py)?))?;
        pandas.getattr("DataFrame")?.call((data,), Some(&[("index", index)].into_py_dict(py)?))
    }

    /// The error estimate as a run's JSON output carries it (`error_estimate`: the same fields
    /// by the same names), or None for a run without one.
    #[getter]
    fn error_estimate<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyAny>>> {
        self.errors.as_ref().map(|e| Ok(pythonize(py, &e.to_json_value())?)).transpose()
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
                d.set_item(k, self.view(py, c)?)?;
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
        for (k, v) in run_metrics(&self.inner, self.errors.as_ref(), self.tolerance.as_ref()) {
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
            // The object a run's JSON output carries as `error_estimate`, by the same names.
            d.set_item("error_estimate", pythonize(py, &e.to_json_value())?)?;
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
        write_csv(&self.inner, path).map_err(|e| PyOSError::new_err(e.to_string()))
    }

    fn __repr__(&self) -> String {
        format!("Result({} rows, columns {:?})", self.inner.rows.len(), self.inner.columns)
    }
}
