//! TOML scene files: the schema (serde, unknown keys rejected) and its validation into a
//! [`Model`]. The format is documented in `docs/scene-format.md`.
//!
//! Errors name the file, the table and the field, and the line and column wherever the TOML
//! parser knows them; nothing here panics on any input.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::inputs::Input;
use crate::link::LinkProps;
use crate::model::{
    Analysis, EndRef, GroundRotation, Hold, Integrator, JointKind, JointSpec, LinkSpec, Load, Model,
    PlateRotation, Probe, ProbePoint, Quantity, SliderRotation, Subintervals,
};

/// Smallest RK4 step in `u` accepted: a million steps per link (the paper's is 0.005).
pub const MIN_STEP: f64 = 1e-6;
/// Largest initial link angle accepted, rad (160 turns).
const MAX_ANGLE: f64 = 1e3;
/// Largest coordinate accepted for a link start, m.
const MAX_COORDINATE: f64 = 1e6;
/// A scene that could not be read or is not a valid mechanism.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// The path.
        file: String,
        /// What the OS said.
        message: String,
    },
    /// Not valid TOML, or a key or value of the wrong shape (the message has line and column).
    #[error("{file}: {message}")]
    Parse {
        /// The path (or `<string>`).
        file: String,
        /// The parser's message, with line, column and the offending key.
        message: String,
    },
    /// A value breaks a rule.
    #[error("{file}: [{table}] {field}: {message}")]
    Invalid {
        /// The path (or `<string>`).
        file: String,
        /// The table, e.g. `links[1] "rod"` or `joints[0] "J1"`.
        table: String,
        /// The field, e.g. `length`.
        field: String,
        /// The broken rule with the offending value.
        message: String,
    },
    /// A joint's equations do not match its link ends.
    #[error(
        "{file}: [joints \"{joint}\"] contributes {found} equations for its link ends, expected {expected} \
         ({state}-constrained)"
    )]
    ConstraintCount {
        /// The path.
        file: String,
        /// Joint name.
        joint: String,
        /// Equations required by its ends.
        expected: usize,
        /// Equations it produced.
        found: usize,
        /// `over` or `under`.
        state: &'static str,
    },
}

// ---------------------------------------------------------------------------------------------
// The schema, as written in a file.

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneFile {
    scene: SceneMeta,
    #[serde(default)]
    analysis: AnalysisDef,
    #[serde(default)]
    materials: BTreeMap<String, MaterialDef>,
    #[serde(default)]
    sections: BTreeMap<String, SectionDef>,
    #[serde(default)]
    links: Vec<LinkDef>,
    #[serde(default)]
    joints: Vec<JointDef>,
    #[serde(default)]
    inputs: BTreeMap<String, InputDef>,
    #[serde(default)]
    probes: Vec<ProbeDef>,
    #[serde(default)]
    initial: InitialDef,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SceneMeta {
    name: String,
    #[serde(default)]
    description: String,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct AnalysisDef {
    kind: Option<String>,
    t_end: Option<f64>,
    dt: Option<f64>,
    integrator: Option<IntegratorDef>,
    subintervals: Option<SubintervalsDef>,
    step: Option<f64>,
    gravity: Option<[f64; 2]>,
    step_cuts: Option<i64>,
    energy_guard: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum IntegratorDef {
    Newmark {
        #[serde(default = "half")]
        a1: f64,
        #[serde(default = "half")]
        a2: f64,
    },
    GeneralizedAlpha {
        #[serde(default = "default_rho_inf")]
        rho_inf: f64,
    },
}

fn half() -> f64 {
    0.5
}

fn default_rho_inf() -> f64 {
    0.9
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum SubintervalsDef {
    Count(i64),
    Word(String),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
struct MaterialDef {
    E: f64,
    rho: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
struct SectionDef {
    A: Option<f64>,
    I: Option<f64>,
    rectangle: Option<RectangleDef>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RectangleDef {
    b: f64,
    t: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct LinkDef {
    name: String,
    length: f64,
    material: String,
    section: String,
    start: [f64; 2],
    angle: Option<f64>,
    angle_deg: Option<f64>,
    #[serde(default)]
    axial: bool,
    #[serde(default)]
    rotary_inertia: bool,
    damping: Option<[f64; 2]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct JointDef {
    name: String,
    kind: String,
    ends: Vec<String>,
    rotation: Option<RotationDef>,
    at: Option<[f64; 2]>,
    axis: Option<[f64; 2]>,
    force: Option<ForceDef>,
    moment: Option<ValueDef>,
    offsets: Option<Vec<[f64; 2]>>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum RotationDef {
    Word(String),
    Driven(DrivenDef),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct DrivenDef {
    angle: Option<String>,
    torque: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum ValueDef {
    Number(f64),
    Input(String),
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum ForceDef {
    Vector([ValueDef; 2]),
    Along(ValueDef),
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
enum InputDef {
    Constant { value: f64 },
    SpinUp { omega: f64, ramp_time: f64 },
    SinePulse { amplitude: f64, half_period: f64, until: Option<f64> },
    Table { t: Vec<f64>, value: Vec<f64> },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ProbeDef {
    name: String,
    at: PointDef,
    quantities: Option<Vec<String>>,
    frame: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum PointDef {
    End(String),
    Inside { link: String, u: f64 },
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct InitialDef {
    #[serde(default)]
    hold: Vec<HoldDef>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct HoldDef {
    at: String,
    dx: Option<f64>,
    dy: Option<f64>,
}

// ---------------------------------------------------------------------------------------------
// Loading and validation.

/// Analysis settings to override after loading (CLI flags, Python keyword arguments); `None`
/// keeps the scene's value. Checked by the same rules as the scene file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    /// End time, s.
    pub t_end: Option<f64>,
    /// Time step, s.
    pub dt: Option<f64>,
    /// Shooting subintervals (0 means "auto").
    pub subintervals: Option<usize>,
    /// RK4 step in `u`.
    pub step: Option<f64>,
}

impl Model {
    /// Applies `o`; `origin` names the source in messages (e.g. `command line`).
    pub fn apply(&mut self, o: &Overrides, origin: &str) -> Result<(), SceneError> {
        let v = Validator { file: origin.to_string() };
        if let Some(t) = o.t_end {
            if !(t.is_finite() && t >= 0.0) {
                return Err(v.err("analysis", "t_end", format!("must be non-negative and finite, got {t}")));
            }
            self.analysis.t_end = t;
        }
        if let Some(dt) = o.dt {
            self.analysis.dt = v.positive("analysis", "dt", dt)?;
        }
        if let Some(n) = o.subintervals {
            self.analysis.subintervals = match n {
                0 => Subintervals::Auto,
                n if n <= 100_000 => Subintervals::Count(n),
                n => {
                    return Err(v.err(
                        "analysis",
                        "subintervals",
                        format!("must be at most 100000, got {n}"),
                    ));
                }
            };
        }
        if let Some(d) = o.step {
            if !(d.is_finite() && (MIN_STEP..=1.0).contains(&d)) {
                return Err(v.err(
                    "analysis",
                    "step",
                    format!("the RK4 step in u must lie in [{MIN_STEP:e}, 1], got {d}"),
                ));
            }
            self.analysis.step = d;
        }
        Ok(())
    }

    /// Checks that every joint contributes as many equations as its link ends need (3 per end,
    /// 4 with axial stretch), so that the total is `Σ nᵢ`; names the joint that is over- or
    /// under-constrained. Scenes are checked on load; call this after editing a model in code.
    pub fn check_equation_counts(&self, origin: &str) -> Result<(), SceneError> {
        for (j, joint) in self.joints.iter().enumerate() {
            let found = self.joint_equations(j).len();
            let expected: usize =
                joint.ends.iter().map(|e| if self.links[e.link].props.stretch { 4 } else { 3 }).sum();
            if found != expected {
                return Err(SceneError::ConstraintCount {
                    file: origin.to_string(),
                    joint: joint.name.clone(),
                    expected,
                    found,
                    state: if found > expected { "over" } else { "under" },
                });
            }
        }
        Ok(())
    }

    /// Reads and validates a scene file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Model, SceneError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path)
            .map_err(|e| SceneError::Io { file: file.clone(), message: e.to_string() })?;
        Self::from_toml(&text, &file)
    }

    /// Parses and validates scene text; `origin` names it in messages (a path or `<string>`).
    pub fn from_toml(text: &str, origin: &str) -> Result<Model, SceneError> {
        let raw: SceneFile = toml::from_str(text).map_err(|e| SceneError::Parse {
            file: origin.to_string(),
            message: e.to_string().trim_end().into(),
        })?;
        Validator { file: origin.to_string() }.model(raw)
    }
}

struct Validator {
    file: String,
}

impl Validator {
    fn err(&self, table: impl Into<String>, field: &str, message: impl Into<String>) -> SceneError {
        SceneError::Invalid {
            file: self.file.clone(),
            table: table.into(),
            field: field.to_string(),
            message: message.into(),
        }
    }

    fn positive(&self, table: &str, field: &str, v: f64) -> Result<f64, SceneError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(table, field, format!("must be positive and finite, got {v}")))
        }
    }

    fn finite(&self, table: &str, field: &str, v: f64) -> Result<f64, SceneError> {
        if v.is_finite() { Ok(v) } else { Err(self.err(table, field, format!("must be finite, got {v}"))) }
    }

    /// Finite and at most `limit` in magnitude: inputs far beyond any mechanism (an angle of
    /// 1e308 rad, a link at 1e300 m) lose every digit the time stepping needs and end in NaN.
    fn bounded(&self, table: &str, field: &str, v: f64, limit: f64, unit: &str) -> Result<f64, SceneError> {
        let v = self.finite(table, field, v)?;
        if v.abs() <= limit {
            Ok(v)
        } else {
            Err(self.err(table, field, format!("must lie within ±{limit:e} {unit}, got {v:e}")))
        }
    }

    fn model(&self, raw: SceneFile) -> Result<Model, SceneError> {
        if raw.scene.name.trim().is_empty() {
            return Err(self.err("scene", "name", "must not be empty"));
        }
        let analysis = self.analysis(&raw.analysis)?;
        let inputs = self.inputs(&raw.inputs)?;
        let input_names: Vec<String> = raw.inputs.keys().cloned().collect();
        let links = self.links(&raw, &analysis)?;
        let joints = self.joints(&raw.joints, &links, &input_names)?;
        let holds = self.holds(&raw.initial.hold, &links)?;
        let probes = self.probes(&raw.probes, &links, &joints)?;
        let model = Model {
            name: raw.scene.name.clone(),
            description: raw.scene.description.clone(),
            analysis,
            links,
            joints,
            inputs,
            input_names,
            probes,
            holds,
        };
        self.topology(&model)?;
        model.check_equation_counts(&self.file)?;
        if let Err(message) = model.held_joint_set() {
            return Err(self.err("initial.hold", "at", message));
        }
        Ok(model)
    }

    fn analysis(&self, a: &AnalysisDef) -> Result<Analysis, SceneError> {
        let t = "analysis";
        let dynamic = match a.kind.as_deref().unwrap_or("dynamic") {
            "dynamic" => true,
            "static" => false,
            other => {
                return Err(self.err(
                    t,
                    "kind",
                    format!("must be \"static\" or \"dynamic\", got \"{other}\""),
                ));
            }
        };
        let t_end = match a.t_end {
            Some(v) if !(v.is_finite() && v >= 0.0) => {
                return Err(self.err(t, "t_end", format!("must be non-negative and finite, got {v}")));
            }
            Some(v) => v,
            None if dynamic => return Err(self.err(t, "t_end", "is required for a dynamic analysis")),
            None => 0.0,
        };
        let dt = match a.dt {
            Some(v) => self.positive(t, "dt", v)?,
            None if dynamic => return Err(self.err(t, "dt", "is required for a dynamic analysis")),
            None => 0.0,
        };
        let integrator = match &a.integrator {
            None => Integrator::Newmark { a1: 0.5, a2: 0.5 },
            Some(IntegratorDef::Newmark { a1, a2 }) => {
                if !(a1.is_finite() && *a1 >= 0.5) {
                    return Err(self.err(t, "integrator.a1", format!("must be at least 0.5, got {a1}")));
                }
                if !(a2.is_finite() && *a2 > 0.0) {
                    return Err(self.err(t, "integrator.a2", format!("must be positive, got {a2}")));
                }
                Integrator::Newmark { a1: *a1, a2: *a2 }
            }
            Some(IntegratorDef::GeneralizedAlpha { rho_inf }) => {
                if !(rho_inf.is_finite() && (0.0..=1.0).contains(rho_inf)) {
                    return Err(self.err(
                        t,
                        "integrator.rho_inf",
                        format!("must lie in [0, 1], got {rho_inf}"),
                    ));
                }
                Integrator::GeneralizedAlpha { rho_inf: *rho_inf }
            }
        };
        let subintervals = match &a.subintervals {
            None if dynamic => Subintervals::Auto,
            None => Subintervals::Count(2),
            Some(SubintervalsDef::Count(n)) if *n >= 1 && *n <= 100_000 => Subintervals::Count(*n as usize),
            Some(SubintervalsDef::Count(n)) => {
                return Err(self.err(t, "subintervals", format!("must be between 1 and 100000, got {n}")));
            }
            Some(SubintervalsDef::Word(w)) if w == "auto" => Subintervals::Auto,
            Some(SubintervalsDef::Word(w)) => {
                return Err(self.err(
                    t,
                    "subintervals",
                    format!("must be a whole number or \"auto\", got \"{w}\""),
                ));
            }
        };
        let step = match a.step {
            Some(v) if !(v.is_finite() && (MIN_STEP..=1.0).contains(&v)) => {
                return Err(self.err(
                    t,
                    "step",
                    format!("the RK4 step in u must lie in [{MIN_STEP:e}, 1], got {v}"),
                ));
            }
            Some(v) => v,
            None => 0.005,
        };
        let gravity = a.gravity.unwrap_or([0.0, 0.0]);
        for (k, g) in gravity.iter().enumerate() {
            self.finite(t, &format!("gravity[{k}]"), *g)?;
        }
        let step_cuts = match a.step_cuts {
            None => 3,
            Some(n) if (0..=10).contains(&n) => n as usize,
            Some(n) => return Err(self.err(t, "step_cuts", format!("must be between 0 and 10, got {n}"))),
        };
        let energy_guard = match a.energy_guard {
            None => 0.02,
            Some(g) if g.is_finite() && g >= 0.0 => g,
            Some(g) => {
                return Err(self.err(t, "energy_guard", format!("must be non-negative and finite, got {g}")));
            }
        };
        Ok(Analysis { dynamic, t_end, dt, integrator, subintervals, step, gravity, step_cuts, energy_guard })
    }

    fn inputs(&self, defs: &BTreeMap<String, InputDef>) -> Result<Vec<Input>, SceneError> {
        defs.iter()
            .map(|(name, d)| {
                let t = format!("inputs.{name}");
                Ok(match d {
                    InputDef::Constant { value } => Input::Constant(self.finite(&t, "value", *value)?),
                    InputDef::SpinUp { omega, ramp_time } => Input::SpinUp {
                        omega: self.finite(&t, "omega", *omega)?,
                        ramp_time: self.positive(&t, "ramp_time", *ramp_time)?,
                    },
                    InputDef::SinePulse { amplitude, half_period, until } => Input::SinePulse {
                        amplitude: self.finite(&t, "amplitude", *amplitude)?,
                        half_period: self.positive(&t, "half_period", *half_period)?,
                        until: match until {
                            Some(u) => self.finite(&t, "until", *u)?,
                            None => f64::INFINITY,
                        },
                    },
                    InputDef::Table { t: ts, value } => {
                        if ts.len() != value.len() || ts.is_empty() {
                            return Err(self.err(
                                &t,
                                "value",
                                format!(
                                    "needs one value per time, got {} times and {} values",
                                    ts.len(),
                                    value.len()
                                ),
                            ));
                        }
                        for (k, w) in ts.windows(2).enumerate() {
                            if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
                                return Err(self.err(
                                    &t,
                                    &format!("t[{}]", k + 1),
                                    "times must increase strictly",
                                ));
                            }
                        }
                        for (k, v) in ts.iter().chain(value).enumerate() {
                            self.finite(&t, &format!("t/value entry {k}"), *v)?;
                        }
                        Input::Table { t: ts.clone(), value: value.clone() }
                    }
                })
            })
            .collect()
    }

    fn links(&self, raw: &SceneFile, analysis: &Analysis) -> Result<Vec<LinkSpec>, SceneError> {
        if raw.links.is_empty() {
            return Err(self.err("links", "", "a scene needs at least one link"));
        }
        let mut out: Vec<LinkSpec> = Vec::new();
        for (i, l) in raw.links.iter().enumerate() {
            let t = format!("links[{i}] \"{}\"", l.name);
            if l.name.is_empty() || l.name.contains('.') {
                return Err(self.err(&t, "name", "must be non-empty and contain no '.'"));
            }
            if out.iter().any(|o| o.name == l.name) {
                return Err(self.err(&t, "name", format!("duplicate link name \"{}\"", l.name)));
            }
            let length = self.positive(&t, "length", l.length)?;
            let mat = raw.materials.get(&l.material).ok_or_else(|| {
                self.err(
                    &t,
                    "material",
                    format!("unknown material \"{}\" (define [materials.{}])", l.material, l.material),
                )
            })?;
            let mt = format!("materials.{}", l.material);
            let e = self.positive(&mt, "E", mat.E)?;
            let rho = self.positive(&mt, "rho", mat.rho)?;
            let sec = raw.sections.get(&l.section).ok_or_else(|| {
                self.err(
                    &t,
                    "section",
                    format!("unknown section \"{}\" (define [sections.{}])", l.section, l.section),
                )
            })?;
            let st = format!("sections.{}", l.section);
            let (a, inertia) = match (sec.A, sec.I, &sec.rectangle) {
                (Some(a), Some(i), None) => (self.positive(&st, "A", a)?, self.positive(&st, "I", i)?),
                (None, None, Some(r)) => {
                    let b = self.positive(&st, "rectangle.b", r.b)?;
                    let th = self.positive(&st, "rectangle.t", r.t)?;
                    (b * th, b * th.powi(3) / 12.0)
                }
                (None, _, None) => {
                    return Err(self.err(&st, "A", "missing (give A and I, or rectangle = { b, t })"));
                }
                (_, None, None) => {
                    return Err(self.err(&st, "I", "missing (give A and I, or rectangle = { b, t })"));
                }
                _ => return Err(self.err(&st, "rectangle", "give either A and I or a rectangle, not both")),
            };
            let angle = match (l.angle, l.angle_deg) {
                (Some(_), Some(_)) => return Err(self.err(&t, "angle", "give angle or angle_deg, not both")),
                (Some(a), None) => self.bounded(&t, "angle", a, MAX_ANGLE, "rad")?,
                (None, Some(d)) => {
                    self.bounded(&t, "angle_deg", d, MAX_ANGLE.to_degrees(), "degrees")?.to_radians()
                }
                (None, None) => 0.0,
            };
            let start = [
                self.bounded(&t, "start[0]", l.start[0], MAX_COORDINATE, "m")?,
                self.bounded(&t, "start[1]", l.start[1], MAX_COORDINATE, "m")?,
            ];
            let damping = l.damping.unwrap_or([0.0, 0.0]);
            for (k, d) in damping.iter().enumerate() {
                if !(d.is_finite() && *d >= 0.0) {
                    return Err(self.err(
                        &t,
                        &format!("damping[{k}]"),
                        format!("must be non-negative, got {d}"),
                    ));
                }
            }
            // Each input can be a fine number while a product over- or underflows (A = 1e308
            // makes Aρ infinite and every energy NaN): the products are what the model uses.
            let (ei, ea, rho_a, rho_i) = (e * inertia, e * a, rho * a, rho * inertia);
            for (what, v) in [("E·I", ei), ("E·A", ea), ("ρ·A", rho_a), ("ρ·I", rho_i), ("L", length)] {
                if !(v.is_finite() && v >= f64::MIN_POSITIVE) {
                    return Err(self.err(
                        &t,
                        "section",
                        format!(
                            "{what} = {v:e} from material \"{}\" (E = {e:e}, rho = {rho:e}) and section \"{}\" \
                             (A = {a:e}, I = {inertia:e}) is out of floating-point range; use SI values of \
                             sensible size",
                            l.material, l.section
                        ),
                    ));
                }
            }
            out.push(LinkSpec {
                name: l.name.clone(),
                start,
                angle,
                props: LinkProps {
                    length,
                    ei,
                    ea,
                    rho_a,
                    rho_i,
                    damping,
                    gravity: analysis.gravity,
                    stretch: l.axial,
                    rotary_inertia: l.rotary_inertia,
                },
            });
        }
        Ok(out)
    }

    fn end_ref(&self, table: &str, field: &str, s: &str, links: &[LinkSpec]) -> Result<EndRef, SceneError> {
        let (name, which) = s.rsplit_once('.').ok_or_else(|| {
            self.err(table, field, format!("\"{s}\" is not a link end: write \"LINK.start\" or \"LINK.end\""))
        })?;
        let link = links
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| self.err(table, field, format!("unknown link \"{name}\" in \"{s}\"")))?;
        let at_end = match which {
            "start" => false,
            "end" => true,
            _ => {
                return Err(self.err(table, field, format!("\"{s}\": the end must be \"start\" or \"end\"")));
            }
        };
        Ok(EndRef { link, at_end })
    }

    fn value(&self, table: &str, field: &str, v: &ValueDef, inputs: &[String]) -> Result<Load, SceneError> {
        match v {
            ValueDef::Number(x) => Ok(Load::Constant(self.finite(table, field, *x)?)),
            ValueDef::Input(name) => {
                inputs.iter().position(|n| n == name).map(Load::Input).ok_or_else(|| {
                    self.err(table, field, format!("unknown input \"{name}\" (define [inputs.{name}])"))
                })
            }
        }
    }

    fn joints(
        &self,
        defs: &[JointDef],
        links: &[LinkSpec],
        inputs: &[String],
    ) -> Result<Vec<JointSpec>, SceneError> {
        let mut out: Vec<JointSpec> = Vec::new();
        let mut used: BTreeMap<(usize, bool), String> = BTreeMap::new();
        for (i, j) in defs.iter().enumerate() {
            let t = format!("joints[{i}] \"{}\"", j.name);
            if out.iter().any(|o| o.name == j.name) {
                return Err(self.err(&t, "name", format!("duplicate joint name \"{}\"", j.name)));
            }
            if j.ends.is_empty() {
                return Err(self.err(&t, "ends", "a joint needs at least one link end"));
            }
            let mut ends = Vec::new();
            for (k, s) in j.ends.iter().enumerate() {
                let e = self.end_ref(&t, &format!("ends[{k}]"), s, links)?;
                if let Some(other) = used.insert((e.link, e.at_end), j.name.clone()) {
                    return Err(self.err(
                        &t,
                        "ends",
                        format!("link end \"{s}\" is already used by joint \"{other}\""),
                    ));
                }
                ends.push(e);
            }
            let single = |what: &str| -> Result<(), SceneError> {
                if ends.len() == 1 {
                    Ok(())
                } else {
                    Err(self.err(
                        &t,
                        "ends",
                        format!("a {what} joint takes exactly one link end, got {}", ends.len()),
                    ))
                }
            };
            let no = |field: &str, present: bool| -> Result<(), SceneError> {
                if present {
                    Err(self.err(&t, field, format!("does not apply to a \"{}\" joint", j.kind)))
                } else {
                    Ok(())
                }
            };
            let load_pair = |f: &Option<ForceDef>| -> Result<[Load; 2], SceneError> {
                match f {
                    None => Ok([Load::None, Load::None]),
                    Some(ForceDef::Vector([a, b])) => {
                        Ok([self.value(&t, "force[0]", a, inputs)?, self.value(&t, "force[1]", b, inputs)?])
                    }
                    Some(ForceDef::Along(_)) => Err(self.err(&t, "force", "must be a pair [Fx, Fy]")),
                }
            };
            let moment = match &j.moment {
                None => Load::None,
                Some(m) => self.value(&t, "moment", m, inputs)?,
            };
            let point = |p: [f64; 2], f: &str| -> Result<[f64; 2], SceneError> {
                Ok([self.finite(&t, &format!("{f}[0]"), p[0])?, self.finite(&t, &format!("{f}[1]"), p[1])?])
            };
            let kind = match j.kind.as_str() {
                "ground" => {
                    no("axis", j.axis.is_some())?;
                    no("force", j.force.is_some())?;
                    no("moment", j.moment.is_some())?;
                    no("offsets", j.offsets.is_some())?;
                    let rotation = match &j.rotation {
                        None => return Err(self.err(&t, "rotation", "missing: \"clamped\", \"free\", { angle = INPUT } or { torque = INPUT }")),
                        Some(RotationDef::Word(w)) => match w.as_str() {
                            "clamped" => GroundRotation::Clamped,
                            "free" | "pinned" => GroundRotation::Pinned,
                            other => return Err(self.err(&t, "rotation", format!("unknown rotation \"{other}\" (\"clamped\", \"free\", {{ angle = INPUT }}, {{ torque = INPUT }})"))),
                        },
                        Some(RotationDef::Driven(d)) => match (&d.angle, &d.torque) {
                            (Some(a), None) => match self.value(&t, "rotation.angle", &ValueDef::Input(a.clone()), inputs)? {
                                Load::Input(k) => GroundRotation::Angle(k),
                                _ => unreachable!("an input name resolves to an input"),
                            },
                            (None, Some(m)) => match self.value(&t, "rotation.torque", &ValueDef::Input(m.clone()), inputs)? {
                                Load::Input(k) => GroundRotation::Torque(k),
                                _ => unreachable!("an input name resolves to an input"),
                            },
                            _ => return Err(self.err(&t, "rotation", "give exactly one of angle = INPUT or torque = INPUT")),
                        },
                    };
                    let at = match j.at {
                        Some(p) => point(p, "at")?,
                        None => links[ends[0].link].end_position(ends[0].at_end),
                    };
                    JointKind::Ground { at, rotation }
                }
                "free" => {
                    single("free")?;
                    no("rotation", j.rotation.is_some())?;
                    no("axis", j.axis.is_some())?;
                    no("at", j.at.is_some())?;
                    no("offsets", j.offsets.is_some())?;
                    JointKind::Free { force: load_pair(&j.force)?, moment }
                }
                "slider" => {
                    single("slider")?;
                    no("moment", j.moment.is_some())?;
                    no("offsets", j.offsets.is_some())?;
                    let axis = j
                        .axis
                        .ok_or_else(|| self.err(&t, "axis", "missing: the guide direction [ax, ay]"))?;
                    let norm = axis[0].hypot(axis[1]);
                    if !(norm.is_finite() && norm > 0.0) {
                        return Err(self.err(
                            &t,
                            "axis",
                            format!("must be a non-zero finite vector, got {axis:?}"),
                        ));
                    }
                    let rotation = match &j.rotation {
                        None => SliderRotation::Pinned,
                        Some(RotationDef::Word(w)) if w == "free" || w == "pinned" => SliderRotation::Pinned,
                        Some(RotationDef::Word(w)) if w == "clamped" => SliderRotation::Clamped,
                        _ => {
                            return Err(self.err(
                                &t,
                                "rotation",
                                "a slider's rotation is \"free\" (pin on the slider) or \"clamped\"",
                            ));
                        }
                    };
                    let force = match &j.force {
                        None => Load::None,
                        Some(ForceDef::Along(v)) => self.value(&t, "force", v, inputs)?,
                        Some(ForceDef::Vector(_)) => {
                            return Err(self.err(
                                &t,
                                "force",
                                "a slider takes one force along its axis, a number or an input",
                            ));
                        }
                    };
                    let at = match j.at {
                        Some(p) => point(p, "at")?,
                        None => links[ends[0].link].end_position(ends[0].at_end),
                    };
                    JointKind::Slider { at, axis: [axis[0] / norm, axis[1] / norm], rotation, force }
                }
                "plate" | "pin" | "weld" => {
                    no("axis", j.axis.is_some())?;
                    no("at", j.at.is_some())?;
                    let rotation = match (j.kind.as_str(), &j.rotation) {
                        ("pin", None) => PlateRotation::Revolute,
                        ("weld", None) => PlateRotation::Clamped,
                        ("plate", None) => {
                            return Err(self.err(&t, "rotation", "missing: \"clamped\" or \"free\""));
                        }
                        ("plate", Some(RotationDef::Word(w))) if w == "clamped" => PlateRotation::Clamped,
                        ("plate", Some(RotationDef::Word(w))) if w == "free" || w == "revolute" => {
                            PlateRotation::Revolute
                        }
                        ("plate", Some(_)) => {
                            return Err(self.err(
                                &t,
                                "rotation",
                                "a plate's rotation is \"clamped\" or \"free\"",
                            ));
                        }
                        _ => {
                            return Err(self.err(
                                &t,
                                "rotation",
                                format!(
                                    "a \"{}\" joint fixes its rotation; use kind = \"plate\" to choose",
                                    j.kind
                                ),
                            ));
                        }
                    };
                    if j.kind != "plate" {
                        no("offsets", j.offsets.is_some())?;
                    }
                    // Offsets follow from the links' initial geometry; given ones must agree.
                    let p0 = links[ends[0].link].end_position(ends[0].at_end);
                    let scale = links.iter().map(|l| l.props.length).fold(0.0, f64::max);
                    for (k, e) in ends.iter().enumerate() {
                        let p = links[e.link].end_position(e.at_end);
                        let (d, a) = ((p[0] - p0[0]).hypot(p[1] - p0[1]), (p[1] - p0[1]).atan2(p[0] - p0[0]));
                        match &j.offsets {
                            Some(offs) if offs.len() != ends.len() => {
                                return Err(self.err(
                                    &t,
                                    "offsets",
                                    format!(
                                        "needs one [distance, angle] per end: {} ends, {} offsets",
                                        ends.len(),
                                        offs.len()
                                    ),
                                ));
                            }
                            Some(offs) => {
                                let [od, oa] = offs[k];
                                let (ex, ey) = (p0[0] + od * oa.cos() - p[0], p0[1] + od * oa.sin() - p[1]);
                                if ex.hypot(ey) > 1e-6 * scale {
                                    return Err(self.err(&t, &format!("offsets[{k}]"), format!("[{od}, {oa}] places {} at ({:.6}, {:.6}), but the link puts it at ({:.6}, {:.6}) (distance {d:.6}, angle {a:.6} from the first end)", j.ends[k], p0[0] + od * oa.cos(), p0[1] + od * oa.sin(), p[0], p[1])));
                                }
                            }
                            None if j.kind != "plate" && d > 1e-9 * scale => {
                                return Err(self.err(&t, "ends", format!("a \"{}\" joint joins coincident ends, but {} is {d:.6} m from {}; use kind = \"plate\" for offsets", j.kind, j.ends[k], j.ends[0])));
                            }
                            None => {}
                        }
                    }
                    JointKind::Plate { rotation, force: load_pair(&j.force)?, moment }
                }
                other => {
                    return Err(self.err(
                        &t,
                        "kind",
                        format!("unknown joint type \"{other}\" (ground, pin, weld, plate, slider, free)"),
                    ));
                }
            };
            if let JointKind::Ground { at, .. } = &kind {
                let scale = links.iter().map(|l| l.props.length).fold(0.0, f64::max);
                for (k, e) in ends.iter().enumerate() {
                    let p = links[e.link].end_position(e.at_end);
                    if (p[0] - at[0]).hypot(p[1] - at[1]) > 1e-9 * scale.max(1.0) {
                        return Err(self.err(
                            &t,
                            "at",
                            format!(
                                "{} starts at ({}, {}), not at the ground point ({}, {})",
                                j.ends[k], p[0], p[1], at[0], at[1]
                            ),
                        ));
                    }
                }
            }
            out.push(JointSpec { name: j.name.clone(), kind, ends });
        }
        for (li, l) in links.iter().enumerate() {
            for (at_end, word) in [(false, "start"), (true, "end")] {
                if !used.contains_key(&(li, at_end)) {
                    return Err(self.err("joints", "ends", format!("link end \"{}.{word}\" is not attached to any joint (use kind = \"free\" for a free end)", l.name)));
                }
            }
        }
        Ok(out)
    }

    fn holds(&self, defs: &[HoldDef], links: &[LinkSpec]) -> Result<Vec<Hold>, SceneError> {
        defs.iter()
            .enumerate()
            .map(|(i, h)| {
                let t = format!("initial.hold[{i}]");
                let end = self.end_ref(&t, "at", &h.at, links)?;
                if h.dx.is_none() && h.dy.is_none() {
                    return Err(self.err(&t, "dx", "give dx and/or dy"));
                }
                let dx = h.dx.map(|v| self.finite(&t, "dx", v)).transpose()?;
                let dy = h.dy.map(|v| self.finite(&t, "dy", v)).transpose()?;
                Ok(Hold { end, dx, dy })
            })
            .collect()
    }

    fn probes(
        &self,
        defs: &[ProbeDef],
        links: &[LinkSpec],
        joints: &[JointSpec],
    ) -> Result<Vec<Probe>, SceneError> {
        let mut out: Vec<Probe> = Vec::new();
        for (i, p) in defs.iter().enumerate() {
            let t = format!("probes[{i}] \"{}\"", p.name);
            if p.name.is_empty() || p.name.contains('.') || p.name == "energy" || p.name == "t" {
                return Err(self.err(
                    &t,
                    "name",
                    "must be non-empty, contain no '.', and not be \"t\" or \"energy\"",
                ));
            }
            if out.iter().any(|o| o.name == p.name) {
                return Err(self.err(&t, "name", format!("duplicate probe name \"{}\"", p.name)));
            }
            let point = match &p.at {
                PointDef::End(s) => {
                    let e = self.end_ref(&t, "at", s, links)?;
                    ProbePoint { link: e.link, u: if e.at_end { 1.0 } else { 0.0 } }
                }
                PointDef::Inside { link, u } => {
                    let l = links
                        .iter()
                        .position(|l| &l.name == link)
                        .ok_or_else(|| self.err(&t, "at.link", format!("unknown link \"{link}\"")))?;
                    if !(u.is_finite() && (0.0..=1.0).contains(u)) {
                        return Err(self.err(&t, "at.u", format!("must lie in [0, 1], got {u}")));
                    }
                    ProbePoint { link: l, u: *u }
                }
            };
            let frame = match &p.frame {
                None => None,
                Some(name) => {
                    let j = joints
                        .iter()
                        .position(|j| &j.name == name)
                        .ok_or_else(|| self.err(&t, "frame", format!("unknown joint \"{name}\"")))?;
                    match joints[j].kind {
                        JointKind::Ground { rotation: GroundRotation::Angle(k), .. } => Some(k),
                        _ => {
                            return Err(self.err(
                                &t,
                                "frame",
                                format!("joint \"{name}\" has no input angle to rotate with"),
                            ));
                        }
                    }
                }
            };
            let words: Vec<String> =
                p.quantities.clone().unwrap_or_else(|| vec!["x".into(), "y".into(), "psi".into()]);
            if words.is_empty() {
                return Err(self.err(&t, "quantities", "must list at least one quantity"));
            }
            let mut quantities = Vec::new();
            for (k, w) in words.iter().enumerate() {
                let q = Quantity::parse(w).ok_or_else(|| {
                    self.err(
                        &t,
                        &format!("quantities[{k}]"),
                        format!("unknown quantity \"{w}\" ({})", Quantity::NAMES),
                    )
                })?;
                if q.needs_frame() && frame.is_none() {
                    return Err(self.err(
                        &t,
                        &format!("quantities[{k}]"),
                        format!("\"{w}\" needs frame = JOINT (a joint with an input angle)"),
                    ));
                }
                if q == Quantity::E && !links[point.link].props.stretch {
                    return Err(self.err(
                        &t,
                        &format!("quantities[{k}]"),
                        "\"e\" needs a link with axial = true",
                    ));
                }
                quantities.push(q);
            }
            out.push(Probe { name: p.name.clone(), point, frame, quantities });
        }
        Ok(out)
    }

    fn topology(&self, m: &Model) -> Result<(), SceneError> {
        // Union-find over links; a component must touch a grounding joint (ground or slider).
        let mut parent: Vec<usize> = (0..m.links.len()).collect();
        fn find(p: &mut [usize], i: usize) -> usize {
            let mut r = i;
            while p[r] != r {
                r = p[r];
            }
            p[i] = r;
            r
        }
        let mut grounded = vec![false; m.links.len()];
        for j in &m.joints {
            let first = j.ends[0].link;
            for e in &j.ends[1..] {
                let (a, b) = (find(&mut parent, first), find(&mut parent, e.link));
                parent[a] = b;
            }
            if matches!(j.kind, JointKind::Ground { .. } | JointKind::Slider { .. }) {
                grounded[first] = true;
            }
        }
        let mut root_grounded = vec![false; m.links.len()];
        for i in 0..m.links.len() {
            if grounded[i] {
                let r = find(&mut parent, i);
                root_grounded[r] = true;
            }
        }
        let floating: Vec<&str> = (0..m.links.len())
            .filter(|&i| {
                let r = find(&mut parent, i);
                !root_grounded[r]
            })
            .map(|i| m.links[i].name.as_str())
            .collect();
        if floating.is_empty() {
            Ok(())
        } else {
            Err(self.err(
                "joints",
                "kind",
                format!("links {floating:?} are not connected to ground (add a ground or slider joint)"),
            ))
        }
    }
}

#[cfg(test)]
mod tests;
