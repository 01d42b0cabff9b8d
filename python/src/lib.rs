//! Python bindings of gmsm: thin wrappers over the Rust scene, simulation and result types.
//! All numpy conversion goes through [`array`]; the module function only registers.

use std::collections::BTreeMap;

use gmsm_mechanism::accuracy::{ErrorEstimate, run_with_error_estimate, work_precision};
use gmsm_mechanism::builtin;
use gmsm_mechanism::dynamics::{
    InstabilityCheck, RunFailure, RunResult, SimError, Simulation as RustSimulation,
    solve_static as rust_static,
};
use gmsm_mechanism::link::{DE, DPSI, E, H, NU, PSI, X, Y};
use gmsm_mechanism::model::{Model, Subintervals};
use gmsm_mechanism::progress::TerminalProgress;
use gmsm_mechanism::scene::Overrides;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyKeyError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

pyo3::create_exception!(
    gmsm,
    SolverError,
    PyRuntimeError,
    "A run that stopped early: `.t`, `.iterations`, `.residual` and the rows computed before the failure in `.partial`."
);

/// The deformed shape at one instant: `(t, [(link, x, y)])`.
type Snapshot = (f64, Vec<(String, Vec<f64>, Vec<f64>)>);

fn array<'py>(py: Python<'py>, v: Vec<f64>) -> Bound<'py, PyArray1<f64>> {
    v.into_pyarray(py)
}

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// A validated scene (a mechanism and its analysis settings).
#[pyclass(name = "Scene", module = "gmsm", from_py_object)]
#[derive(Clone)]
pub struct Scene {
    model: Model,
}

#[pymethods]
impl Scene {
    /// Loads a scene from a TOML file path, or from TOML text.
    #[staticmethod]
    fn from_toml(path_or_text: &str) -> PyResult<Self> {
        let one_line = !path_or_text.contains('\n');
        let model = if one_line
            && (std::path::Path::new(path_or_text).is_file() || path_or_text.ends_with(".toml"))
        {
            // A path (a missing `*.toml` file is reported as such, not as bad TOML).
            Model::from_file(path_or_text)
        } else {
            Model::from_toml(path_or_text, "<string>")
        };
        model.map(|model| Scene { model }).map_err(value_error)
    }

    /// A shipped scene by name (see `gmsm.builtin_scenes()`).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        builtin::load(name).map(|model| Scene { model }).map_err(value_error)
    }

    /// A copy with analysis settings replaced (`subintervals=0` chooses automatically).
    #[pyo3(signature = (*, t_end=None, dt=None, subintervals=None, step=None))]
    fn with_params(
        &self,
        t_end: Option<f64>,
        dt: Option<f64>,
        subintervals: Option<usize>,
        step: Option<f64>,
    ) -> PyResult<Self> {
        let mut model = self.model.clone();
        model.apply(&Overrides { t_end, dt, subintervals, step }, "with_params").map_err(value_error)?;
        Ok(Scene { model })
    }

    /// Scene name.
    #[getter]
    fn name(&self) -> String {
        self.model.name.clone()
    }

    /// Scene description.
    #[getter]
    fn description(&self) -> String {
        self.model.description.clone()
    }

    /// `True` for a dynamic analysis.
    #[getter]
    fn dynamic(&self) -> bool {
        self.model.analysis.dynamic
    }

    /// End time, s.
    #[getter]
    fn t_end(&self) -> f64 {
        self.model.analysis.t_end
    }

    /// Time step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.model.analysis.dt
    }

    /// Shooting subintervals (0 when automatic).
    #[getter]
    fn subintervals(&self) -> usize {
        match self.model.analysis.subintervals {
            Subintervals::Count(n) => n,
            Subintervals::Auto => 0,
        }
    }

    /// RK4 step in u.
    #[getter]
    fn step(&self) -> f64 {
        self.model.analysis.step
    }

    /// Link names.
    #[getter]
    fn links(&self) -> Vec<String> {
        self.model.links.iter().map(|l| l.name.clone()).collect()
    }

    /// Probe columns (`probe.quantity`).
    #[getter]
    fn probe_columns(&self) -> Vec<String> {
        self.model.probe_columns()
    }

    fn __repr__(&self) -> String {
        let a = &self.model.analysis;
        format!(
            "Scene({:?}, {} links, {}, dt={}, t_end={}, subintervals={})",
            self.model.name,
            self.model.links.len(),
            if a.dynamic { "dynamic" } else { "static" },
            a.dt,
            a.t_end,
            self.subintervals()
        )
    }
}

/// Names of the shipped scenes.
#[pyfunction]
fn builtin_scenes() -> Vec<String> {
    builtin::names().map(String::from).collect()
}

/// The TOML text of a shipped scene.
#[pyfunction]
fn builtin_toml(name: &str) -> PyResult<String> {
    builtin::text(name).map(String::from).ok_or_else(|| value_error(format!("no built-in scene \"{name}\"")))
}

/// Static equilibrium of a static scene: probe values and `energy.strain`.
#[pyfunction]
fn solve_static(py: Python<'_>, scene: &Scene) -> PyResult<BTreeMap<String, f64>> {
    let model = scene.model.clone();
    let r = py.detach(move || rust_static(&model)).map_err(|e| match e {
        SimError::Setup(_) => value_error(&e),
        other => PyRuntimeError::new_err(other.to_string()),
    })?;
    let mut out: BTreeMap<String, f64> = r.probes.into_iter().collect();
    out.insert("energy.strain".into(), r.strain_energy);
    Ok(out)
}

/// Work-precision report of a dynamic scene for one column (default: the first probe column):
/// `{"column", "reference", "reference_error", "points": [{"knob", "value", "wall_time",
/// "max_error", "end_error", "mean_iterations", "failure"}]}`.
#[pyfunction]
#[pyo3(signature = (scene, probe=None, t_end=None))]
fn precision<'py>(
    py: Python<'py>,
    scene: &Scene,
    probe: Option<String>,
    t_end: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let model = scene.model.clone();
    let column = probe
        .or_else(|| model.probe_columns().into_iter().next())
        .ok_or_else(|| value_error("the scene has no probes; pass probe=\"energy.total\""))?;
    model.check_column(&column).map_err(|e| value_error(format!("probe: {e}")))?;
    let report =
        py.detach(move || work_precision(&model, &column, t_end)).map_err(PyRuntimeError::new_err)?;
    let d = PyDict::new(py);
    d.set_item("column", &report.column)?;
    d.set_item("reference", &report.reference)?;
    d.set_item("reference_error", report.reference_error)?;
    let points = report
        .points
        .iter()
        .map(|p| {
            let e = PyDict::new(py);
            e.set_item("knob", p.knob)?;
            e.set_item("value", p.value)?;
            e.set_item("wall_time", p.wall_time)?;
            e.set_item("max_error", p.max_error)?;
            e.set_item("end_error", p.end_error)?;
            e.set_item("mean_iterations", p.mean_iterations)?;
            e.set_item("failure", p.failure.clone())?;
            Ok(e)
        })
        .collect::<PyResult<Vec<_>>>()?;
    d.set_item("points", points)?;
    d.set_item("table", report.table())?;
    Ok(d)
}

/// A run's time series.
#[pyclass(name = "Result", module = "gmsm")]
pub struct PyRunResult {
    inner: RunResult,
    snapshots: Vec<Snapshot>,
    errors: Option<ErrorEstimate>,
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

    /// Column names (a mapping's keys).
    fn keys(&self) -> Vec<String> {
        self.inner.columns.clone()
    }

    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.inner.column(name).map(|c| array(py, c)).ok_or_else(|| {
            PyKeyError::new_err(format!("no column {name:?}; columns: {:?}", self.inner.columns))
        })
    }

    fn __contains__(&self, name: &str) -> bool {
        self.inner.columns.iter().any(|c| c == name)
    }

    fn __len__(&self) -> usize {
        self.inner.rows.len()
    }

    /// Energies: `kinetic`, `strain`, `potential`, `input_work`, `total` (numpy arrays).
    #[getter]
    fn energy<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for k in ["kinetic", "strain", "potential", "input_work", "total"] {
            d.set_item(k, array(py, self.inner.column(&format!("energy.{k}")).unwrap_or_default()))?;
        }
        Ok(d)
    }

    /// Run statistics: steps, Newton iterations (total, mean, max), Jacobians, wall time, N.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.inner.stats;
        let d = PyDict::new(py);
        d.set_item("steps", s.steps)?;
        d.set_item("newton_iterations", s.newton_iterations)?;
        d.set_item("mean_iterations", s.mean_iterations())?;
        d.set_item("max_iterations", s.max_iterations)?;
        d.set_item("jacobian_evaluations", s.jacobian_evaluations)?;
        d.set_item("rhs_evaluations", s.rhs_evaluations)?;
        d.set_item("wall_time", s.wall_time)?;
        d.set_item("subintervals", s.subintervals)?;
        d.set_item("recoveries", s.recoveries)?;
        d.set_item("refinements", s.refinements)?;
        d.set_item("subintervals_raised_from", s.subintervals_raised_from)?;
        if let Some(e) = &self.errors {
            let est = PyDict::new(py);
            for c in &e.columns {
                let item = PyDict::new(py);
                item.set_item("space_max", c.space.map(|v| v.0))?;
                item.set_item("space_end", c.space.map(|v| v.1))?;
                item.set_item("time_max", c.time.map(|v| v.0))?;
                item.set_item("time_end", c.time.map(|v| v.1))?;
                est.set_item(&c.column, item)?;
            }
            d.set_item("error_estimate", est)?;
            d.set_item("error_notes", e.notes.clone())?;
            d.set_item("time_order", e.time_order)?;
            // When a companion failed part-way, its estimate covers t <= this only.
            d.set_item("space_estimate_until", e.covered_until.0)?;
            d.set_item("time_estimate_until", e.covered_until.1)?;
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

/// A time-stepping simulation of a dynamic scene.
#[pyclass(name = "Simulation", module = "gmsm")]
pub struct PySimulation {
    sim: RustSimulation,
}

fn shape_of(sim: &RustSimulation, link: usize, n: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
    let us: Vec<f64> = (0..n).map(|k| k as f64 / (n - 1).max(1) as f64).collect();
    let states = us.iter().map(|&u| sim.state_at(link, u)).collect();
    (us, states)
}

impl PySimulation {
    fn link_index(&self, link: &str) -> PyResult<usize> {
        self.sim.model().links.iter().position(|l| l.name == link).ok_or_else(|| {
            let names: Vec<&str> = self.sim.model().links.iter().map(|l| l.name.as_str()).collect();
            PyKeyError::new_err(format!("no link {link:?}; links: {names:?}"))
        })
    }
}

fn failure_to_py(py: Python<'_>, f: RunFailure, snapshots: Vec<Snapshot>) -> PyErr {
    let (t, iterations, residual) = match &f.error {
        SimError::StepFailed { t, source, .. } | SimError::TooFewSubintervals { t, source, .. } => {
            let nc = source.not_converged();
            (*t, nc.map(|n| n.iterations), nc.map(|n| n.residual))
        }
        SimError::Instability { t, .. } | SimError::EnergyGrowth { t, .. } => (*t, None, None),
        _ => (f64::NAN, None, None),
    };
    let kind = match &f.error {
        SimError::StepFailed { .. } => "step_failed",
        SimError::TooFewSubintervals { .. } => "too_few_subintervals",
        SimError::Instability { .. } => "instability",
        SimError::EnergyGrowth { .. } => "energy_growth",
        SimError::Static(_) => "static_failed",
        SimError::Setup(_) => "setup",
    };
    let verdict = match &f.error {
        SimError::Instability { check: Some(InstabilityCheck::SameTime { .. }), .. } => Some("mechanism"),
        SimError::Instability { check: Some(InstabilityCheck::Sooner { .. }), .. } => Some("integrator"),
        SimError::Instability { check: Some(InstabilityCheck::Passed { .. }), .. } => Some("time_step"),
        _ => None,
    };
    let err = SolverError::new_err(f.to_string());
    let value = err.value(py);
    let partial = Py::new(py, PyRunResult { inner: f.partial, snapshots, errors: None });
    let set = || -> PyResult<()> {
        value.setattr("t", t)?;
        value.setattr("iterations", iterations)?;
        value.setattr("residual", residual)?;
        value.setattr("partial", partial?)?;
        value.setattr("kind", kind)?;
        value.setattr("verdict", verdict)?;
        Ok(())
    };
    match set() {
        Ok(()) => err,
        Err(e) => e,
    }
}

#[pymethods]
impl PySimulation {
    /// Prepares a run of a dynamic scene (initial static solve and consistent start included).
    #[new]
    fn new(py: Python<'_>, scene: &Scene) -> PyResult<Self> {
        let model = scene.model.clone();
        let sim = py.detach(move || RustSimulation::new(model)).map_err(|e| match e {
            SimError::Setup(_) => value_error(&e),
            other => SolverError::new_err(other.to_string()),
        })?;
        Ok(Self { sim })
    }

    /// Current time, s.
    #[getter]
    fn t(&self) -> f64 {
        self.sim.t()
    }

    /// Advances one time step; returns the new time.
    fn step(&mut self, py: Python<'_>) -> PyResult<f64> {
        let sim = &mut self.sim;
        py.detach(|| sim.step()).map_err(|e| SolverError::new_err(e.to_string()))
    }

    /// The state along a link at the RK4 grid points: numpy arrays `u`, `x`, `y`, `psi`,
    /// `psi_prime`, `h`, `nu`, `moment` (and `e` for stretching links).
    fn state<'py>(&self, py: Python<'py>, link: &str) -> PyResult<Bound<'py, PyDict>> {
        let i = self.link_index(link)?;
        let n = self.sim.grid_steps() + 1;
        self.profile_dict(py, i, n)
    }

    /// The deformed shape at `n` equally spaced points (cubic Hermite between grid points).
    #[pyo3(signature = (link, n=50))]
    fn shape<'py>(&self, py: Python<'py>, link: &str, n: usize) -> PyResult<Bound<'py, PyDict>> {
        let i = self.link_index(link)?;
        if n < 2 {
            return Err(value_error("n must be at least 2"));
        }
        self.profile_dict(py, i, n)
    }

    /// Probe values now: `{"probe.quantity": value}`.
    fn probes(&self) -> BTreeMap<String, f64> {
        self.sim.probes().into_iter().collect()
    }

    /// Energies now, J: kinetic, strain, potential, input_work, total.
    fn energy(&self) -> BTreeMap<String, f64> {
        let e = self.sim.energy();
        [
            ("kinetic", e.kinetic),
            ("strain", e.strain),
            ("potential", e.potential),
            ("input_work", e.input_work),
            ("total", e.total),
        ]
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect()
    }

    /// Runs to `t_end` (the scene's when None) without holding the GIL. `progress` shows a bar on
    /// long runs in a terminal; `snapshot_every` records the deformed shape every that many steps;
    /// `estimate_error` adds Richardson error estimates (companion runs with 2d and 2dt on other
    /// threads) to `res.stats["error_estimate"]`. Raises `SolverError` (with `.partial`) when a
    /// step fails.
    #[pyo3(signature = (t_end=None, progress=true, snapshot_every=None, snapshot_points=40, estimate_error=true))]
    fn run(
        &mut self,
        py: Python<'_>,
        t_end: Option<f64>,
        progress: bool,
        snapshot_every: Option<usize>,
        snapshot_points: usize,
        estimate_error: bool,
    ) -> PyResult<PyRunResult> {
        if let Some(t) = t_end {
            if !(t.is_finite() && t >= 0.0) {
                return Err(value_error(format!("t_end must be non-negative and finite, got {t}")));
            }
        }
        if snapshot_every == Some(0) || snapshot_points < 2 {
            return Err(value_error("snapshot_every must be at least 1 and snapshot_points at least 2"));
        }
        let sim = &mut self.sim;
        let (outcome, errors, snapshots) = py.detach(move || {
            let mut bar = TerminalProgress::new(progress);
            let mut snaps = Vec::new();
            let names: Vec<String> = sim.model().links.iter().map(|l| l.name.clone()).collect();
            let mut take = |s: &RustSimulation| {
                let links = (0..names.len())
                    .map(|i| {
                        let (_, states) = shape_of(s, i, snapshot_points);
                        (
                            names[i].clone(),
                            states.iter().map(|q| q[X]).collect(),
                            states.iter().map(|q| q[Y]).collect(),
                        )
                    })
                    .collect();
                snaps.push((s.t(), links));
            };
            if snapshot_every.is_some() {
                take(sim);
            }
            let mut k = 0usize;
            let observe = |s: &RustSimulation, end: f64| {
                bar.update(s.t(), end);
                k += 1;
                if snapshot_every.is_some_and(|e| k % e == 0) {
                    take(s);
                }
            };
            let (outcome, errors) = if estimate_error {
                run_with_error_estimate(sim, t_end, observe)
            } else {
                (sim.run_with(t_end, observe), None)
            };
            bar.finish();
            (outcome, errors, snaps)
        });
        match outcome {
            Ok(inner) => Ok(PyRunResult { inner, snapshots, errors }),
            Err(f) => Err(failure_to_py(py, *f, snapshots)),
        }
    }

    fn __repr__(&self) -> String {
        format!("Simulation({:?}, t={})", self.sim.model().name, self.sim.t())
    }
}

impl PySimulation {
    fn profile_dict<'py>(&self, py: Python<'py>, link: usize, n: usize) -> PyResult<Bound<'py, PyDict>> {
        let (us, states) = shape_of(&self.sim, link, n);
        let props = &self.sim.model().links[link].props;
        let col = |c: usize| states.iter().map(|q| q[c]).collect::<Vec<f64>>();
        let d = PyDict::new(py);
        d.set_item("u", array(py, us))?;
        for (name, c) in [("x", X), ("y", Y), ("psi", PSI), ("psi_prime", DPSI), ("h", H), ("nu", NU)] {
            d.set_item(name, array(py, col(c)))?;
        }
        let m: Vec<f64> = states.iter().map(|q| props.ei / props.length * q[DPSI]).collect();
        d.set_item("moment", array(py, m))?;
        if props.stretch {
            d.set_item("e", array(py, col(E)))?;
            d.set_item("e_prime", array(py, col(DE)))?;
        }
        Ok(d)
    }
}

/// The native module; `gmsm/__init__.py` re-exports it.
#[pymodule]
fn _gmsm(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Scene>()?;
    m.add_class::<PySimulation>()?;
    m.add_class::<PyRunResult>()?;
    m.add_function(wrap_pyfunction!(builtin_scenes, m)?)?;
    m.add_function(wrap_pyfunction!(builtin_toml, m)?)?;
    m.add_function(wrap_pyfunction!(solve_static, m)?)?;
    m.add_function(wrap_pyfunction!(precision, m)?)?;
    m.add("SolverError", m.py().get_type::<SolverError>())?;
    Ok(())
}
