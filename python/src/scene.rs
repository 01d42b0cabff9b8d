//! `Scene`: a validated scene, loaded from a file, text or the shipped ones, with analysis
//! settings overridden by the same rules as the file.

use gmsm_mechanism::builtin;
use gmsm_mechanism::inputs::Input;
use gmsm_mechanism::model::{Model, Overrides, Subintervals};
use gmsm_mechanism::observe::probe_columns;
use gmsm_mechanism::scene::{apply_overrides, from_file, from_toml};
use pyo3::prelude::*;

use crate::errors::value_error;

/// A validated scene (a mechanism and its analysis settings).
#[pyclass(name = "Scene", module = "gmsm", from_py_object)]
#[derive(Clone)]
pub struct Scene {
    pub(crate) model: Model,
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
            from_file(path_or_text)
        } else {
            from_toml(path_or_text, "<string>")
        };
        model.map(|model| Scene { model }).map_err(value_error)
    }

    /// A shipped scene by name (see `gmsm.builtin_scenes()`).
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        builtin::load(name).map(|model| Scene { model }).map_err(value_error)
    }

    /// A copy with analysis settings replaced (`subintervals="auto"`, or 0, chooses
    /// automatically). `t_end` and `dt` of a static scene are errors.
    #[pyo3(signature = (*, t_end=None, dt=None, subintervals=None, step=None))]
    fn with_params(
        &self,
        t_end: Option<f64>,
        dt: Option<f64>,
        subintervals: Option<SubintervalsArg>,
        step: Option<f64>,
    ) -> PyResult<Self> {
        let subintervals = match subintervals {
            None => None,
            Some(SubintervalsArg::Count(n)) => Some(n),
            Some(SubintervalsArg::Word(w)) if w == "auto" => Some(0),
            Some(SubintervalsArg::Word(w)) => {
                return Err(value_error(format!(
                    "subintervals must be a whole number or \"auto\", got {w:?}"
                )));
            }
        };
        let mut model = self.model.clone();
        apply_overrides(&mut model, &Overrides { t_end, dt, subintervals, step }, "with_params")
            .map_err(value_error)?;
        Ok(Scene { model })
    }

    /// A copy with the input `name` given as samples `(t, value)`: a natural cubic spline
    /// through them (`smooth=True`, continuous speed and acceleration, continued along its end
    /// tangents: what an angle input needs) or piecewise linear, held constant outside
    /// (`smooth=False`, a scene's `table`). Every joint that refers to the input follows it.
    #[pyo3(signature = (name, t, value, *, smooth=true))]
    fn with_input(&self, name: &str, t: Vec<f64>, value: Vec<f64>, smooth: bool) -> PyResult<Self> {
        let input = Input::from_samples(&t, &value, smooth)
            .map_err(|e| value_error(format!("with_input(\"{name}\"): {}: {}", e.field, e.message)))?;
        let mut model = self.model.clone();
        model.replace_input(name, input).map_err(value_error)?;
        Ok(Scene { model })
    }

    /// The names of the scene's inputs (`[inputs.NAME]`), for `with_input`.
    #[getter]
    fn inputs(&self) -> Vec<String> {
        self.model.input_names.clone()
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

    /// Shooting subintervals: a number, or `"auto"` (the N a run used is in its
    /// `stats["subintervals"]`).
    #[getter]
    fn subintervals<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        match self.model.analysis.subintervals {
            Subintervals::Count(n) => Ok(n.into_pyobject(py)?.into_any()),
            Subintervals::Auto => Ok("auto".into_pyobject(py)?.into_any()),
        }
    }

    /// RK4 step in u.
    #[getter]
    fn step(&self) -> f64 {
        self.model.analysis.step
    }

    /// Values that look like unit mistakes (`[table] field: what was likely meant`): the scene
    /// runs as given.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.model.warnings.clone()
    }

    /// Link names.
    #[getter]
    fn links(&self) -> Vec<String> {
        self.model.links.iter().map(|l| l.name.clone()).collect()
    }

    /// Probe columns (`probe.quantity`).
    #[getter]
    fn probe_columns(&self) -> Vec<String> {
        probe_columns(&self.model)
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
            match a.subintervals {
                Subintervals::Count(n) => n.to_string(),
                Subintervals::Auto => "\"auto\"".into(),
            }
        )
    }
}

/// `subintervals=` of `with_params`: a count, or a word (`"auto"`).
#[derive(FromPyObject)]
pub(crate) enum SubintervalsArg {
    Count(usize),
    Word(String),
}

/// Names of the shipped scenes.
#[pyfunction]
pub(crate) fn builtin_scenes() -> Vec<String> {
    builtin::names().map(String::from).collect()
}

/// The TOML text of a shipped scene.
#[pyfunction]
pub(crate) fn builtin_toml(name: &str) -> PyResult<String> {
    builtin::text(name).map(String::from).ok_or_else(|| value_error(builtin::not_found(name)))
}
