//! `Simulation`: time stepping of a dynamic scene, step by step or whole runs without the GIL,
//! with progress, snapshots of the deformed shape and error estimates.

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::time::{Duration, Instant};

use gmsm_mechanism::accuracy::run_as_asked;
use gmsm_mechanism::error::SimError;
use gmsm_mechanism::interrupt;
use gmsm_mechanism::link::{X, Y};
use gmsm_mechanism::model::rules;
use gmsm_mechanism::observe::{EnergyColumns, Recorder, energy_columns};
use gmsm_mechanism::progress::TerminalProgress;
use gmsm_mechanism::results::RunResult;
use gmsm_mechanism::stepping::{Checkpoint, Simulation as RustSimulation};
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict};

use crate::arrays::profile_dict;
use crate::errors::{run_failure, sim_error, value_error};
use crate::result::{PyRunResult, Snapshot};
use crate::scene::Scene;

/// How often a run looks for a Ctrl-C: often enough to stop within a second.
const CHECK_SIGNALS_EVERY: Duration = Duration::from_millis(100);

/// What pickles a simulation: `Simulation.resume` and its arguments.
type Reduced<'py> = (Bound<'py, PyAny>, (Scene, Bound<'py, PyBytes>));

/// A time-stepping simulation of a dynamic scene.
#[pyclass(name = "Simulation", module = "gmsm")]
pub struct PySimulation {
    sim: RustSimulation,
    /// The scene's TOML text and origin, for pickling (`None`: changed in code).
    source: Option<(String, String)>,
    /// The rows of the last run, which a checkpoint taken where it ended carries.
    last_rows: Option<RunResult>,
}

/// The states along link `link` at `n` equally spaced `u`.
fn shape_of(sim: &RustSimulation, link: usize, n: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
    let us: Vec<f64> = (0..n).map(|k| k as f64 / (n - 1).max(1) as f64).collect();
    let states = us.iter().map(|&u| sim.state_at(link, u)).collect();
    (us, states)
}

impl PySimulation {
    fn link_index(&self, link: &str) -> PyResult<usize> {
        self.sim.model().link_index(link).ok_or_else(|| {
            let names: Vec<&str> = self.sim.model().links.iter().map(|l| l.name.as_str()).collect();
            PyKeyError::new_err(format!("no link {link:?}; links: {names:?}"))
        })
    }

    fn profile<'py>(&self, py: Python<'py>, link: usize, n: usize) -> PyResult<Bound<'py, PyDict>> {
        let (us, states) = shape_of(&self.sim, link, n);
        profile_dict(py, &self.sim.model().links[link].props, us, &states)
    }
}

#[pymethods]
impl PySimulation {
    /// Prepares a run of a dynamic scene (initial static solve and consistent start included).
    /// A start that fails raises `SolverError` (at `t = 0`, `.partial` without rows).
    #[new]
    fn new(py: Python<'_>, scene: &Scene) -> PyResult<Self> {
        let model = scene.model.clone();
        let empty = Recorder::new(&model).finish(Default::default());
        let sim =
            py.detach(move || RustSimulation::new(model)).map_err(|e| sim_error(py, e, empty, Some(0.0)))?;
        Ok(Self { sim, source: scene.source.clone(), last_rows: None })
    }

    /// The simulation now as bytes: its run state, statistics and the rows of the last run
    /// when it ended here (after a KeyboardInterrupt or a `SolverError` too). The bytes keep
    /// every value exactly; `Simulation.resume(scene, checkpoint)` goes on from them.
    fn checkpoint<'py>(&self, py: Python<'py>) -> Bound<'py, PyBytes> {
        let here = |r: &&RunResult| r.rows.last().is_some_and(|row| row[0] == self.sim.t());
        let rows = self.last_rows.as_ref().filter(here).cloned().unwrap_or_else(|| self.sim.current_row());
        PyBytes::new(py, &self.sim.checkpoint_with(&rows).to_bytes())
    }

    /// The simulation of `scene` at `checkpoint` (from `checkpoint()`): its next `run()` goes on
    /// from there, and its result starts with the rows the checkpoint carries, as if the run
    /// had never stopped. Raises ValueError for a checkpoint of another scene or other settings
    /// (only `t_end` may differ) or bytes that are no checkpoint.
    #[staticmethod]
    fn resume(scene: &Scene, checkpoint: &[u8]) -> PyResult<Self> {
        let c = Checkpoint::from_bytes(checkpoint, "checkpoint").map_err(value_error)?;
        let sim = RustSimulation::resume(scene.model.clone(), c).map_err(value_error)?;
        Ok(Self { sim, source: scene.source.clone(), last_rows: None })
    }

    /// Pickled as its scene's TOML and its checkpoint: it travels to worker processes and to
    /// disk, and goes on where it was.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Reduced<'py>> {
        let me = slf.borrow();
        let Some(source) = me.source.clone() else {
            return Err(value_error(
                "a simulation of a scene changed in code (with_params, with_input) cannot be pickled: \
                 it pickles as its scene's TOML",
            ));
        };
        let scene = Scene { model: me.sim.model().clone(), source: Some(source) };
        Ok((slf.get_type().getattr("resume")?, (scene, me.checkpoint(slf.py()))))
    }

    /// Current time, s.
    #[getter]
    fn t(&self) -> f64 {
        self.sim.t()
    }

    /// Advances one time step; returns the new time. A step that fails raises `SolverError`
    /// with the state reached (one row) in `.partial`.
    fn step(&mut self, py: Python<'_>) -> PyResult<f64> {
        let sim = &mut self.sim;
        match py.detach(|| sim.step()) {
            Ok(t) => Ok(t),
            Err(e) => Err(sim_error(py, e, self.sim.current_row(), None)),
        }
    }

    /// The state along a link at the RK4 grid points: numpy arrays `u`, `x`, `y`, `psi`,
    /// `psi_prime`, `h`, `nu`, `moment` (and `e` for stretching links).
    fn state<'py>(&self, py: Python<'py>, link: &str) -> PyResult<Bound<'py, PyDict>> {
        let i = self.link_index(link)?;
        self.profile(py, i, self.sim.grid_steps() + 1)
    }

    /// The deformed shape at `n` equally spaced points (cubic Hermite between grid points).
    #[pyo3(signature = (link, n=50))]
    fn shape<'py>(&self, py: Python<'py>, link: &str, n: usize) -> PyResult<Bound<'py, PyDict>> {
        let i = self.link_index(link)?;
        if n < 2 {
            return Err(value_error("n must be at least 2"));
        }
        self.profile(py, i, n)
    }

    /// Probe values now: `{"probe.quantity": value}`.
    fn probes(&self) -> BTreeMap<String, f64> {
        self.sim.probes().into_iter().collect()
    }

    /// Energies now, J: kinetic, strain, potential, input_work, total (and damping, the energy
    /// dissipated, in a damped scene).
    fn energy(&self) -> BTreeMap<String, f64> {
        let model = self.sim.model();
        let values = self.sim.energy().values(EnergyColumns::of(model));
        energy_columns(model).into_iter().map(String::from).zip(values).collect()
    }

    /// Runs to `t_end` (the scene's when None) without holding the GIL. `progress` shows a bar on
    /// runs longer than a second, in a terminal (stderr) or a Jupyter notebook (the cell's
    /// output), as the CLI does; elsewhere, or with `progress=False`, none. `snapshot_every`
    /// records the deformed shape every that many steps;
    /// `estimate_error` adds Richardson error estimates (companion runs with 2dt and with 2d and 2dt
    /// on another thread) to `res.stats["error_estimate"]`. A scene with `analysis.tolerance`
    /// picks its own dt, d and N (always with the estimate): the search is in
    /// `res.stats["tolerance"]`, and the simulation is left at the end of the chosen run. Raises
    /// `SolverError` (with `.partial`) when a step fails.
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
        check_run_arguments(t_end, snapshot_every, snapshot_points)?;
        let sim = &mut self.sim;
        let notebook = if progress && !std::io::stderr().is_terminal() { notebook_bar(py)? } else { None };
        let (outcome, errors, snapshots, report) = py.detach(move || {
            let mut bar = TerminalProgress::new(progress);
            let mut snaps = Vec::new();
            let take =
                |s: &RustSimulation, snaps: &mut Vec<Snapshot>| snaps.push(snapshot(s, snapshot_points));
            if snapshot_every.is_some() {
                take(sim, &mut snaps);
            }
            let mut k = 0usize;
            let mut last_t = sim.t();
            let mut signals_checked = Instant::now();
            let observe = |s: &RustSimulation, end: f64| {
                bar.update(s.t(), end);
                // Ctrl-C: Python's handler runs here (on the main thread), and the run stops
                // after this step with its rows, raised as KeyboardInterrupt below.
                if signals_checked.elapsed() >= CHECK_SIGNALS_EVERY {
                    signals_checked = Instant::now();
                    let stop = Python::attach(|py| {
                        if let Some(update) = &notebook {
                            // A bar that fails to draw is no reason to stop a run.
                            let _ = update.call1(py, (s.t(), end, false));
                        }
                        py.check_signals().is_err()
                    });
                    if stop {
                        interrupt::request(interrupt::SIGINT);
                    }
                }
                if s.t() < last_t {
                    // A tolerance search started its next attempt: its shapes replace these.
                    snaps.clear();
                    k = 0;
                }
                last_t = s.t();
                k += 1;
                if snapshot_every.is_some_and(|e| k % e == 0) {
                    take(s, &mut snaps);
                }
            };
            let run = run_as_asked(sim, t_end, estimate_error, observe);
            let (outcome, errors, report) = (run.outcome, run.estimate, run.tolerance);
            bar.finish();
            if let Some(update) = &notebook {
                let end = t_end.unwrap_or(sim.model().analysis.t_end);
                Python::attach(|py| update.call1(py, (sim.t(), end, true)).map(drop).ok());
            }
            (outcome, errors, snaps, report)
        });
        match outcome {
            Ok(inner) => {
                // Extrapolated rows are not the run's own: a checkpoint carries the state alone.
                let extrapolated = errors.as_ref().is_some_and(|e| e.extrapolated);
                self.last_rows = (!extrapolated).then(|| inner.clone());
                Ok(PyRunResult::new(inner, snapshots).with_estimate(errors).with_tolerance(report))
            }
            Err(f) => {
                self.last_rows = Some(f.partial.clone());
                if matches!(f.error, SimError::Interrupted { .. }) {
                    // Delivered: the next run is not interrupted by it.
                    interrupt::clear();
                }
                Err(run_failure(py, *f, snapshots, None))
            }
        }
    }

    fn __repr__(&self) -> String {
        format!("Simulation({:?}, t={})", self.sim.model().name, self.sim.t())
    }
}

/// `run`'s arguments, before anything runs.
fn check_run_arguments(
    t_end: Option<f64>,
    snapshot_every: Option<usize>,
    snapshot_points: usize,
) -> PyResult<()> {
    if let Some(t) = t_end {
        rules::t_end(t).map_err(|e| value_error(format!("t_end={t}: {e}")))?;
    }
    if snapshot_every == Some(0) || snapshot_points < 2 {
        return Err(value_error("snapshot_every must be at least 1 and snapshot_points at least 2"));
    }
    Ok(())
}

/// The notebook's progress bar (`gmsm._progress.notebook_bar`), or None outside a notebook.
fn notebook_bar(py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
    let bar = py.import("gmsm._progress")?.call_method0("notebook_bar")?;
    Ok((!bar.is_none()).then(|| bar.unbind()))
}

/// The deformed shape of every link now, at `points` points each.
fn snapshot(s: &RustSimulation, points: usize) -> Snapshot {
    let links = s
        .model()
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let (_, states) = shape_of(s, i, points);
            (l.name.clone(), states.iter().map(|q| q[X]).collect(), states.iter().map(|q| q[Y]).collect())
        })
        .collect();
    (s.t(), links)
}

/// Asks every run of the process to stop after its current step (what a Ctrl-C does):
/// `gmsm.sweep` calls it when interrupted, so that the cases running on its threads stop.
#[pyfunction]
pub(crate) fn _interrupt() {
    interrupt::request(interrupt::SIGINT);
}

/// Forgets a request to stop ([`_interrupt`]), once it has been delivered.
#[pyfunction]
pub(crate) fn _clear_interrupt() {
    interrupt::clear();
}
