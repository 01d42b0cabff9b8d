//! `StaticResult`: a static equilibrium, read like a mapping of its labelled outputs (probe
//! values, `JOINT.Fx` / `.Fy` / `.M` reactions, `energy.strain`) with the deformed shapes.

use gmsm_mechanism::results::{StaticResult, static_metrics};
use pyo3::exceptions::PyKeyError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyIterator, PyList};

use crate::arrays::array;

/// A static equilibrium.
#[pyclass(name = "StaticResult", module = "gmsm")]
pub struct PyStaticResult {
    inner: StaticResult,
    outputs: Vec<(String, f64)>,
}

impl PyStaticResult {
    pub(crate) fn new(inner: StaticResult) -> Self {
        let outputs = inner.outputs();
        Self { inner, outputs }
    }
}

#[pymethods]
impl PyStaticResult {
    /// Output names: probe columns, reactions, `energy.strain`.
    fn keys(&self) -> Vec<String> {
        self.outputs.iter().map(|(k, _)| k.clone()).collect()
    }

    /// `(name, value)` pairs, as for a dict.
    fn items(&self) -> Vec<(String, f64)> {
        self.outputs.clone()
    }

    /// The solve in a few numbers, a design study's row: the outputs and
    /// `newton.iterations`. The same columns as ``gmsm sweep``'s.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (k, v) in static_metrics(&self.inner) {
            d.set_item(k, v)?;
        }
        Ok(d)
    }

    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyIterator>> {
        PyList::new(py, self.keys())?.try_iter()
    }

    fn __getitem__(&self, name: &str) -> PyResult<f64> {
        self.outputs
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| *v)
            .ok_or_else(|| PyKeyError::new_err(format!("no output {name:?}; outputs: {:?}", self.keys())))
    }

    fn __contains__(&self, name: &str) -> bool {
        self.outputs.iter().any(|(k, _)| k == name)
    }

    fn __len__(&self) -> usize {
        self.outputs.len()
    }

    /// The deformed shape of `link` at the RK4 grid points: `{"u", "x", "y", "psi", "axial",
    /// "shear", "moment", "x0", "y0"}` (`x0`, `y0`: the unstressed link) and `"stress"` when its section has an outer fibre, numpy arrays
    /// (a point load's `u` appears twice: below, then above).
    fn shape<'py>(&self, py: Python<'py>, link: &str) -> PyResult<Bound<'py, PyDict>> {
        let s = self.inner.shapes.iter().find(|s| s.link == link).ok_or_else(|| {
            let links: Vec<&str> = self.inner.shapes.iter().map(|s| s.link.as_str()).collect();
            PyKeyError::new_err(format!("no link {link:?}; links: {links:?}"))
        })?;
        let d = PyDict::new(py);
        for (name, v) in [
            ("u", &s.u),
            ("x", &s.x),
            ("y", &s.y),
            ("psi", &s.psi),
            ("axial", &s.axial),
            ("shear", &s.shear),
            ("moment", &s.moment),
            ("x0", &s.x0),
            ("y0", &s.y0),
        ] {
            d.set_item(name, array(py, v.clone()))?;
        }
        if !s.stress.is_empty() {
            d.set_item("stress", array(py, s.stress.clone()))?;
        }
        Ok(d)
    }

    /// The links' names, in scene order.
    #[getter]
    fn links(&self) -> Vec<String> {
        self.inner.shapes.iter().map(|s| s.link.clone()).collect()
    }

    /// `{joint: {"Fx", "Fy", "M"}}`: what each ground joint and slider exerts on the links.
    #[getter]
    fn reactions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for r in &self.inner.reactions {
            let e = PyDict::new(py);
            e.set_item("Fx", r.force[0])?;
            e.set_item("Fy", r.force[1])?;
            e.set_item("M", r.moment)?;
            d.set_item(&r.joint, e)?;
        }
        Ok(d)
    }

    /// `{joint: {"travel", "reaction", "at"}}` of every joint with stops: its coordinate from
    /// assembly (rad, or m along a slider's guide), what the stop exerts (N m or N; 0 while
    /// open) and `"lower"`, `"upper"` or `"open"`.
    #[getter]
    fn stops<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for s in &self.inner.stops {
            let e = PyDict::new(py);
            e.set_item("travel", s.travel)?;
            e.set_item("reaction", s.reaction)?;
            e.set_item("at", s.at)?;
            d.set_item(&s.joint, e)?;
        }
        Ok(d)
    }

    /// `{joint: {"obstacle", "gap", "force", "point", "touching", "penetration", "mu",
    /// "friction", "slip", "sticking"}}` of every free end that touches an obstacle (the fields
    /// of `ContactState`, as the JSON has them): the gap (m), the obstacle's normal force on it
    /// (N; 0 while apart), where the end is (m), whether it rests on the obstacle, how deep its
    /// link reaches into the obstacle along its length (m; only the end's contact is modelled),
    /// and with friction its coefficient, the force along the surface (N), the slide from where
    /// it touched (m) and whether it sticks.
    #[getter]
    fn contacts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for c in &self.inner.contacts {
            d.set_item(&c.joint, pythonize::pythonize(py, c)?)?;
        }
        Ok(d)
    }

    /// The scene's obstacles: `[{"name", "kind": "line", "point", "normal"}` or `{"name", "kind":
    /// "circle", "center", "radius"}, ...]`, m.
    #[getter]
    fn obstacles<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        use gmsm_mechanism::results::ObstacleView;
        self.inner
            .obstacles
            .iter()
            .map(|o| {
                let d = PyDict::new(py);
                match o {
                    ObstacleView::Line { name, point, normal } => {
                        d.set_item("name", name)?;
                        d.set_item("kind", "line")?;
                        d.set_item("point", point.to_vec())?;
                        d.set_item("normal", normal.to_vec())?;
                    }
                    ObstacleView::Circle { name, center, radius } => {
                        d.set_item("name", name)?;
                        d.set_item("kind", "circle")?;
                        d.set_item("center", center.to_vec())?;
                        d.set_item("radius", *radius)?;
                    }
                }
                Ok(d)
            })
            .collect()
    }

    /// Strain energy, J.
    #[getter]
    fn strain_energy(&self) -> f64 {
        self.inner.strain_energy
    }

    /// Newton iterations over every load step.
    #[getter]
    fn newton_iterations(&self) -> usize {
        self.inner.newton_iterations
    }

    /// Load steps of the continuation (1: the full load converged at once).
    #[getter]
    fn load_steps(&self) -> usize {
        self.inner.load_steps
    }

    /// The equilibrium's unstable directions (0: stable; None: not determined).
    #[getter]
    fn unstable(&self) -> Option<usize> {
        self.inner.unstable
    }

    /// Wall time, s.
    #[getter]
    fn wall_time(&self) -> f64 {
        self.inner.wall_time
    }

    /// Everything as JSON text (what `gmsm run` writes to a `.json` path).
    fn to_json(&self) -> String {
        self.inner.to_json()
    }

    fn __repr__(&self) -> String {
        format!("StaticResult({} outputs, links {:?})", self.outputs.len(), self.links())
    }
}
