//! `Scene`: a validated scene, loaded from a file, text or the shipped ones, with analysis
//! settings overridden by the same rules as the file.

use gmsm_mechanism::builtin;
use gmsm_mechanism::inputs::Input;
use gmsm_mechanism::model::{Model, Overrides, Subintervals, rules};
use gmsm_mechanism::observe::probe_columns;
use gmsm_mechanism::scene::{
    apply_overrides, from_toml, from_toml_with_values, read_file, with_input_samples, with_values,
};
use pyo3::prelude::*;

use std::path::{Path, PathBuf};

use pyo3::exceptions::{PyFileNotFoundError, PyIsADirectoryError, PyOSError, PyPermissionError};

use crate::errors::{scene_error, value_error};

/// A validated scene (a mechanism and its analysis settings).
#[pyclass(name = "Scene", module = "gmsm", from_py_object)]
#[derive(Clone)]
pub struct Scene {
    pub(crate) model: Model,
    /// The TOML it was read from and where from (a path, `<string>`, `builtin:NAME`), with
    /// every change made in code written into it (`with_params`, `with_input`), for
    /// `with_values`, sweeps and pickling. `Option` for a simulation's scene, which is always
    /// one read this way.
    pub(crate) source: Option<(String, String)>,
}

impl Scene {
    /// A scene read from `text` (from `origin`).
    fn read(py: Python<'_>, text: String, origin: String) -> PyResult<Self> {
        let model = from_toml(&text, &origin).map_err(|e| scene_error(py, &e, Some(&text)))?;
        Ok(Scene { model, source: Some((text, origin)) })
    }

    /// The scene as `edit` rewrites its TOML, once `checked` (the same change made on the
    /// model, whose errors say it in the caller's words) has passed.
    fn changed(
        &self,
        py: Python<'_>,
        checked: PyResult<Model>,
        edit: impl FnOnce(&str, &str) -> Result<String, gmsm_mechanism::scene::SceneError>,
    ) -> PyResult<Self> {
        let model = checked?;
        let Some((text, origin)) = &self.source else {
            return Ok(Scene { model, source: None });
        };
        let edited = edit(text, origin).map_err(|e| scene_error(py, &e, Some(text)))?;
        Scene::read(py, edited, origin.clone())
    }
}

/// A file that cannot be opened as Python's own `OSError` subclass for it
/// (`FileNotFoundError`, `IsADirectoryError`, `PermissionError`), with errno and filename.
fn os_error(path: &Path) -> Option<PyErr> {
    let name = path.display().to_string();
    if path.is_dir() {
        // Linux opens a directory for reading; a scene is never one.
        return Some(PyIsADirectoryError::new_err((21, "Is a directory: give a scene file (.toml)", name)));
    }
    let e = std::fs::File::open(path).err()?;
    let errno = e.raw_os_error().unwrap_or(0);
    // The OS's own words ("No such file or directory"), as Python's open() gives them.
    let message = e.to_string();
    let message = message.split(" (os error").next().unwrap_or(&message).to_string();
    Some(match e.kind() {
        std::io::ErrorKind::NotFound => PyFileNotFoundError::new_err((errno, message, name)),
        std::io::ErrorKind::PermissionDenied => PyPermissionError::new_err((errno, message, name)),
        _ => PyOSError::new_err((errno, message, name)),
    })
}

#[pymethods]
impl Scene {
    /// Loads a scene file (a `str` or `os.PathLike`). A file that cannot be opened raises the
    /// matching `OSError` (`FileNotFoundError`, `IsADirectoryError`, `PermissionError`); one
    /// that is not a valid scene raises `SceneError`.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        if let Some(e) = os_error(&path) {
            return Err(e);
        }
        let text = read_file(&path).map_err(|e| scene_error(py, &e, None))?;
        Scene::read(py, text, path.display().to_string())
    }

    /// Loads a scene from TOML text (a file: `Scene.from_file`). Text that is not a valid
    /// scene raises `SceneError`.
    #[staticmethod]
    fn from_toml(py: Python<'_>, text: &str) -> PyResult<Self> {
        let trimmed = text.trim();
        if !trimmed.contains(['\n', '=', '[']) && trimmed.ends_with(".toml") {
            return Err(value_error(format!(
                "{trimmed:?} looks like a path, and from_toml reads TOML text: use Scene.from_file({trimmed:?})"
            )));
        }
        Scene::read(py, text.to_string(), "<string>".to_string())
    }

    /// A shipped scene by name (see `gmsm.builtin_scenes()`).
    #[staticmethod]
    fn builtin(py: Python<'_>, name: &str) -> PyResult<Self> {
        let text = builtin::text(name).ok_or_else(|| value_error(builtin::not_found(name)))?;
        Scene::read(py, text.to_string(), builtin::origin(name))
    }

    /// A copy with scene values replaced by dotted path: `{"materials.aluminium.E": 3e6,
    /// "links.rod.length": 0.45, "joints.J3.mass": 0.1, "analysis.dt": 0.0025}` (array tables
    /// by their entries' `name`). Validated like a file: a path that names nothing, or a value
    /// of the wrong type or range, is a `ValueError` that says where.
    fn with_values(&self, py: Python<'_>, values: &Bound<'_, pyo3::types::PyDict>) -> PyResult<Self> {
        let Some((text, origin)) = &self.source else {
            return Err(value_error("with_values edits the scene's TOML, and this one has none"));
        };
        let mut pairs = Vec::new();
        for (key, value) in values.iter() {
            let key: String = key.extract()?;
            let value = toml_value(&value).map_err(|m| value_error(format!("with_values[{key:?}]: {m}")))?;
            pairs.push((key, value));
        }
        // Located in the file as written: the edit keeps its layout, and a key it added has no
        // line there (its table's is given).
        let (edited, model) =
            from_toml_with_values(text, origin, &pairs).map_err(|e| scene_error(py, &e, Some(text)))?;
        Ok(Scene { model, source: Some((edited, origin.clone())) })
    }

    /// The scene's TOML text, with every `with_values`, `with_params` and `with_input` applied.
    #[getter]
    fn toml(&self) -> Option<String> {
        self.source.as_ref().map(|(text, _)| text.clone())
    }

    /// Pickled as its TOML text, so that it travels to worker processes (Dask, Ray).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let me = slf.borrow();
        let Some((text, _)) = &me.source else {
            return Err(value_error("a scene without its TOML cannot be pickled: it pickles as its TOML"));
        };
        let from_toml = slf.get_type().getattr("from_toml")?;
        Ok((from_toml, (text.clone(),)))
    }

    /// A copy with analysis settings replaced (`subintervals="auto"`, or 0, chooses
    /// automatically). `t_end` and `dt` of a static scene are errors.
    #[pyo3(signature = (*, t_end=None, dt=None, subintervals=None, step=None))]
    fn with_params(
        &self,
        py: Python<'_>,
        t_end: Option<f64>,
        dt: Option<f64>,
        subintervals: Option<SubintervalsArg>,
        step: Option<f64>,
    ) -> PyResult<Self> {
        let subintervals = match subintervals {
            None => None,
            Some(SubintervalsArg::Count(0)) => Some(Subintervals::Auto),
            Some(SubintervalsArg::Count(n)) => Some(Subintervals::Count(n)),
            Some(SubintervalsArg::Word(w)) => {
                Some(rules::subintervals_word(&w).map_err(|e| value_error(e.to_string()))?)
            }
        };
        let mut model = self.model.clone();
        let checked =
            apply_overrides(&mut model, &Overrides { t_end, dt, subintervals, step }, "with_params")
                .map_err(|e| scene_error(py, &e, None))
                .map(|()| model);
        let mut pairs: Vec<(String, toml_edit::Value)> = Vec::new();
        for (key, v) in [("t_end", t_end), ("dt", dt), ("step", step)] {
            if let Some(v) = v {
                pairs.push((format!("analysis.{key}"), v.into()));
            }
        }
        match subintervals {
            Some(Subintervals::Auto) => pairs.push(("analysis.subintervals".into(), "auto".into())),
            Some(Subintervals::Count(n)) => pairs.push(("analysis.subintervals".into(), (n as i64).into())),
            None => {}
        }
        self.changed(py, checked, |text, origin| with_values(text, origin, &pairs))
    }

    /// A copy with the input `name` given as samples `(t, value)`: a natural cubic spline
    /// through them (`smooth=True`, continuous speed and acceleration, continued along its end
    /// tangents: what an angle input needs) or piecewise linear, held constant outside
    /// (`smooth=False`, a scene's `table`). Every joint that refers to the input follows it.
    #[pyo3(signature = (name, t, value, *, smooth=true))]
    fn with_input(
        &self,
        py: Python<'_>,
        name: &str,
        t: Vec<f64>,
        value: Vec<f64>,
        smooth: bool,
    ) -> PyResult<Self> {
        let checked = Input::from_samples(&t, &value, smooth)
            .map_err(|e| value_error(format!("with_input(\"{name}\"): {}: {}", e.field, e.message)))
            .and_then(|input| {
                let mut model = self.model.clone();
                model.replace_input(name, input).map_err(value_error)?;
                Ok(model)
            });
        self.changed(py, checked, |text, origin| with_input_samples(text, origin, name, smooth, &t, &value))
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

/// A Python value as a TOML value: a bool, int, float, str, or a list or dict of them.
fn toml_value(v: &Bound<'_, PyAny>) -> Result<toml_edit::Value, String> {
    use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
    if v.is_instance_of::<PyBool>() {
        return Ok(toml_edit::Value::from(v.extract::<bool>().map_err(|e| e.to_string())?));
    }
    if v.is_instance_of::<PyInt>() {
        return v.extract::<i64>().map(toml_edit::Value::from).map_err(|e| e.to_string());
    }
    if v.is_instance_of::<PyFloat>() {
        return v.extract::<f64>().map(toml_edit::Value::from).map_err(|e| e.to_string());
    }
    if v.is_instance_of::<PyString>() {
        return Ok(toml_edit::Value::from(v.extract::<String>().map_err(|e| e.to_string())?));
    }
    if v.is_instance_of::<PyList>() || v.is_instance_of::<PyTuple>() {
        let mut array = toml_edit::Array::new();
        for item in v.try_iter().map_err(|e| e.to_string())? {
            array.push(toml_value(&item.map_err(|e| e.to_string())?)?);
        }
        return Ok(toml_edit::Value::Array(array));
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let mut table = toml_edit::InlineTable::new();
        for (k, item) in d.iter() {
            table.insert(&k.extract::<String>().map_err(|e| e.to_string())?, toml_value(&item)?);
        }
        return Ok(toml_edit::Value::InlineTable(table));
    }
    // numpy scalars and the like: as a float when they convert to one.
    v.extract::<f64>().map(toml_edit::Value::from).map_err(|_| {
        format!("a {} is not a scene value (give a number, str, bool, list or dict)", v.get_type())
    })
}
