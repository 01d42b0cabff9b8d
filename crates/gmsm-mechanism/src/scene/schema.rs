//! The scene file as written: serde types, unknown keys rejected. Joints are read in two
//! stages ([`parse_joint`]): the keys every joint has, then the keys of its kind, so that a key
//! that does not apply to the kind is rejected by its schema.

use std::collections::BTreeMap;

use serde::Deserialize;
use toml::{Spanned, Table, Value};

/// A whole scene file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SceneFile {
    pub(super) scene: SceneMeta,
    #[serde(default)]
    pub(super) analysis: AnalysisDef,
    #[serde(default)]
    pub(super) materials: BTreeMap<String, MaterialDef>,
    #[serde(default)]
    pub(super) sections: BTreeMap<String, SectionDef>,
    #[serde(default)]
    pub(super) links: Vec<LinkDef>,
    #[serde(default)]
    pub(super) joints: Vec<Spanned<Table>>,
    #[serde(default)]
    pub(super) inputs: BTreeMap<String, InputDef>,
    #[serde(default)]
    pub(super) probes: Vec<ProbeDef>,
    #[serde(default)]
    pub(super) springs: Vec<SpringLinkDef>,
    #[serde(default)]
    pub(super) initial: InitialDef,
    #[serde(default)]
    pub(super) loads: Vec<PointLoadDef>,
    #[serde(default)]
    pub(super) path: Option<PathDef>,
    #[serde(default)]
    pub(super) obstacles: Vec<ObstacleDef>,
}

/// `[[obstacles]]`: a rigid shape that free link ends may touch (`touches` on the joint).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ObstacleDef {
    pub(super) name: String,
    pub(super) kind: String,
    pub(super) point: Option<Planar<f64>>,
    pub(super) normal: Option<Planar<f64>>,
    pub(super) center: Option<Planar<f64>>,
    pub(super) radius: Option<f64>,
    pub(super) friction: Option<f64>,
    #[serde(rename = "move")]
    pub(super) shift: Option<Planar<f64>>,
}

/// `[path]`: the load path of a static scene.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PathDef {
    pub(super) from: Option<f64>,
    pub(super) to: Option<f64>,
    pub(super) step: Option<f64>,
    pub(super) max_step: Option<f64>,
    pub(super) min_step: Option<f64>,
    pub(super) max_points: Option<usize>,
    pub(super) stop: Option<PathStopDef>,
    pub(super) stability: Option<bool>,
    pub(super) switch_branch: Option<bool>,
    pub(super) loads: Option<Vec<String>>,
}

/// `[path] stop = { output, min, max }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PathStopDef {
    pub(super) output: String,
    pub(super) min: Option<f64>,
    pub(super) max: Option<f64>,
}

/// `[[loads]]`: a dead point force and moment at `u` inside a link.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PointLoadDef {
    pub(super) name: String,
    pub(super) link: String,
    pub(super) u: f64,
    pub(super) force: Option<Planar<f64>>,
    pub(super) moment: Option<f64>,
}

/// `[[springs]]`: a linear spring and damper from a link end to another or to a ground point.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SpringLinkDef {
    pub(super) name: String,
    pub(super) from: String,
    pub(super) to: Option<String>,
    pub(super) anchor: Option<Planar<f64>>,
    pub(super) stiffness: f64,
    pub(super) damping: Option<f64>,
    pub(super) rest_length: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SceneMeta {
    pub(super) name: String,
    #[serde(default)]
    pub(super) description: String,
    #[serde(default)]
    pub(super) units: Units,
}

/// What the scene's numbers are in: SI (checked for the unit mistakes of
/// `plausibility.rs`), or consistent numbers without units (`E = 1`, `L = 1`: not checked).
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(super) enum Units {
    #[default]
    Si,
    None,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct AnalysisDef {
    pub(super) kind: Option<String>,
    pub(super) t_end: Option<f64>,
    pub(super) dt: Option<f64>,
    pub(super) integrator: Option<IntegratorDef>,
    pub(super) subintervals: Option<SubintervalsDef>,
    pub(super) step: Option<f64>,
    pub(super) gravity: Option<Planar<f64>>,
    pub(super) step_cuts: Option<i64>,
    pub(super) energy_guard: Option<f64>,
    pub(super) stability: Option<bool>,
    pub(super) tolerance: Option<f64>,
    pub(super) tolerance_on: Option<Vec<String>>,
    pub(super) extrapolate: Option<ExtrapolateDef>,
    pub(super) march: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub(super) enum IntegratorDef {
    Newmark { a1: Option<f64>, a2: Option<f64> },
    GeneralizedAlpha { rho_inf: Option<f64> },
}

/// `extrapolate = true | false | "space"`; a value of another type is refused with what is
/// expected (an untagged enum would only say that no variant matched).
#[derive(Debug)]
pub(super) enum ExtrapolateDef {
    Flag(bool),
    Word(String),
}

impl<'de> Deserialize<'de> for ExtrapolateDef {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Expected;
        impl serde::de::Visitor<'_> for Expected {
            type Value = ExtrapolateDef;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("true, false or \"space\"")
            }
            fn visit_bool<E>(self, v: bool) -> Result<ExtrapolateDef, E> {
                Ok(ExtrapolateDef::Flag(v))
            }
            fn visit_str<E>(self, v: &str) -> Result<ExtrapolateDef, E> {
                Ok(ExtrapolateDef::Word(v.to_owned()))
            }
        }
        deserializer.deserialize_any(Expected)
    }
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum SubintervalsDef {
    Count(i64),
    Word(String),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub(super) struct MaterialDef {
    pub(super) E: f64,
    pub(super) rho: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub(super) struct SectionDef {
    pub(super) A: Option<f64>,
    pub(super) I: Option<f64>,
    pub(super) c: Option<f64>,
    pub(super) rectangle: Option<RectangleDef>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RectangleDef {
    pub(super) b: f64,
    pub(super) t: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LinkDef {
    pub(super) name: String,
    pub(super) length: f64,
    pub(super) material: Option<String>,
    pub(super) section: Option<String>,
    pub(super) start: Planar<f64>,
    pub(super) angle: Option<f64>,
    pub(super) angle_deg: Option<f64>,
    #[serde(default)]
    pub(super) axial: bool,
    #[serde(default)]
    pub(super) rotary_inertia: bool,
    pub(super) damping: Option<Planar<f64>>,
    pub(super) load: Option<Planar<f64>>,
    pub(super) load_end: Option<Planar<f64>>,
    #[serde(default)]
    pub(super) rigid: bool,
    pub(super) mass: Option<f64>,
    pub(super) inertia: Option<f64>,
    pub(super) radius: Option<f64>,
    pub(super) arc_angle: Option<f64>,
    pub(super) arc_angle_deg: Option<f64>,
    pub(super) curvature: Option<CurvatureDef>,
    pub(super) curvature_table: Option<CurvatureTableDef>,
    pub(super) section_end: Option<String>,
    pub(super) pressure: Option<f64>,
    pub(super) pressure_end: Option<f64>,
}

/// `curvature`: a constant (1/m) or polynomial coefficients in `u`.
#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum CurvatureDef {
    Constant(f64),
    Polynomial(Vec<f64>),
}

/// `curvature_table = { u = [...], value = [...] }`: piecewise linear over `u`, 1/m.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct CurvatureTableDef {
    pub(super) u: Vec<f64>,
    pub(super) value: Vec<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub(super) enum InputDef {
    Constant { value: f64 },
    SpinUp { omega: f64, ramp_time: f64 },
    SinePulse { amplitude: f64, half_period: f64, until: Option<f64> },
    Table { t: Vec<f64>, value: Vec<f64> },
    Spline { t: Vec<f64>, value: Vec<f64> },
    Ramp { rate: f64, start: Option<f64> },
    Cycloidal { amplitude: f64, duration: f64, start: Option<f64> },
    Sum { of: Vec<String> },
    Expression { value: String },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ProbeDef {
    pub(super) name: String,
    pub(super) at: PointDef,
    pub(super) quantities: Option<Vec<String>>,
    pub(super) frame: Option<String>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
pub(super) enum PointDef {
    End(String),
    Inside { link: String, u: f64 },
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct InitialDef {
    #[serde(default)]
    pub(super) hold: Vec<HoldDef>,
    #[serde(default)]
    pub(super) velocity: Vec<VelocityDef>,
}

/// `[[initial.velocity]]`: a link's rigid-body velocity at `t = 0`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct VelocityDef {
    pub(super) link: String,
    pub(super) omega: Option<f64>,
    pub(super) velocity: Option<Planar<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct HoldDef {
    pub(super) at: String,
    pub(super) dx: Option<f64>,
    pub(super) dy: Option<f64>,
}

// The joints, kind by kind.

/// The keys every joint has.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct JointHead {
    pub(super) name: String,
    pub(super) kind: String,
    pub(super) ends: Vec<String>,
    /// `[lower, upper]` of the joint's free coordinate (where it has one: the rules say).
    pub(super) stops: Option<Planar<f64>>,
    /// Newton's coefficient of restitution of its stops' or its contact's impacts in a run.
    pub(super) restitution: Option<f64>,
}

/// The joint kinds, each with the keys it takes besides `name`, `kind` and `ends`.
#[derive(Debug)]
pub(super) enum JointDef {
    Ground(GroundDef),
    Free(FreeDef),
    Slider(SliderDef),
    Pin(LoadsDef),
    Weld(LoadsDef),
    Plate(PlateDef),
}

/// The kind names, for messages.
pub(super) const JOINT_KINDS: &str = "ground, pin, weld, plate, slider, free";

/// `ground`: fixed at `at`, with a rotation condition.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct GroundDef {
    pub(super) at: Option<Planar<f64>>,
    pub(super) rotation: Option<GroundRotationDef>,
    pub(super) wraps: Option<String>,
}

/// `free`, `pin`, `weld`: applied force and moment only.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LoadsDef {
    pub(super) force: Option<Planar<ValueDef>>,
    pub(super) moment: Option<ValueDef>,
}

/// `free`: the loads of a point joint, and a follower force in the end's frame.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct FreeDef {
    pub(super) force: Option<Planar<ValueDef>>,
    pub(super) moment: Option<ValueDef>,
    pub(super) follower: Option<Planar<f64>>,
    pub(super) touches: Option<String>,
}

/// `slider`: a guide through `at` along `axis`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SliderDef {
    pub(super) axis: Option<Planar<f64>>,
    pub(super) at: Option<Planar<f64>>,
    pub(super) rotation: Option<String>,
    pub(super) force: Option<ValueDef>,
}

/// `plate`: a rigid plate with its offsets.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct PlateDef {
    pub(super) rotation: Option<String>,
    pub(super) offsets: Option<Vec<Planar<f64>>>,
    pub(super) force: Option<Planar<ValueDef>>,
    pub(super) moment: Option<ValueDef>,
}

/// The keys of a lumped body and spring, which any joint kind may carry (its rules say where
/// each applies).
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct LumpedDef {
    pub(super) mass: Option<f64>,
    pub(super) inertia: Option<f64>,
    pub(super) center_of_mass: Option<Planar<f64>>,
    pub(super) spring: Option<SpringDef>,
}

/// `spring = { stiffness, damping, rest_angle }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct SpringDef {
    pub(super) stiffness: Option<f64>,
    pub(super) damping: Option<f64>,
    pub(super) rest_angle: Option<f64>,
}

/// The keys of [`LumpedDef`].
const LUMPED_KEYS: [&str; 4] = ["mass", "inertia", "center_of_mass", "spring"];

/// A ground joint's rotation: `"clamped"`, `"free"`, `{ angle = INPUT }`, `{ torque = INPUT }`.
#[derive(Debug)]
pub(super) enum GroundRotationDef {
    Word(String),
    Driven(DrivenDef),
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct DrivenDef {
    pub(super) angle: Option<String>,
    pub(super) torque: Option<String>,
}

impl<'de> Deserialize<'de> for GroundRotationDef {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = GroundRotationDef;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("\"clamped\", \"free\", { angle = INPUT } or { torque = INPUT }")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(GroundRotationDef::Word(v.to_string()))
            }
            fn visit_map<M: serde::de::MapAccess<'de>>(self, m: M) -> Result<Self::Value, M::Error> {
                DrivenDef::deserialize(serde::de::value::MapAccessDeserializer::new(m))
                    .map(GroundRotationDef::Driven)
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// A vector of the plane, `[x, y]`: exactly two entries. A third (the `z` of a 3D habit, as
/// in `gravity = [0, 0, -9.81]`) is an error that says the model is planar, never an entry
/// dropped.
#[derive(Debug, Clone, Copy)]
pub(super) struct Planar<T>(pub(super) [T; 2]);

/// What the error says a planar vector must be.
const PLANAR: &str = "a planar vector [x, y] of exactly two entries (the model is planar: there is no z)";

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Planar<T> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> serde::de::Visitor<'de> for Visitor<T> {
            type Value = Planar<T>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str(PLANAR)
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut entries = Vec::new();
                while let Some(v) = seq.next_element::<T>()? {
                    entries.push(v);
                }
                let found = entries.len();
                <[T; 2]>::try_from(entries)
                    .map(Planar)
                    .map_err(|_| serde::de::Error::invalid_length(found, &PLANAR))
            }
        }
        d.deserialize_seq(Visitor(std::marker::PhantomData))
    }
}

/// A number, or the name of an input.
#[derive(Debug)]
pub(super) enum ValueDef {
    Number(f64),
    Input(String),
}

impl<'de> Deserialize<'de> for ValueDef {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = ValueDef;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number or the name of an input")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Self::Value, E> {
                Ok(ValueDef::Number(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Ok(ValueDef::Number(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Self::Value, E> {
                Ok(ValueDef::Number(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Self::Value, E> {
                Ok(ValueDef::Input(v.to_string()))
            }
        }
        d.deserialize_any(Visitor)
    }
}

/// Why a `[[joints]]` table does not fit its schema.
#[derive(Debug)]
pub(super) enum JointError {
    /// The common keys (`name`, `kind`, `ends`) are missing or mistyped.
    Head(String),
    /// No such kind.
    UnknownKind(String),
    /// A key of the kind is mistyped, or a key does not apply to it.
    Keys {
        /// The kind.
        kind: String,
        /// serde's message (names the key).
        message: String,
    },
    /// A key that does not apply, with the advice that the schema cannot give.
    Misplaced {
        /// The key.
        field: &'static str,
        /// What to do instead.
        message: String,
    },
}

/// One `[[joints]]` table: its common keys, its lumped body and spring, then its kind's keys by
/// the kind's schema.
pub(super) fn parse_joint(mut table: Table) -> Result<(JointHead, LumpedDef, JointDef), JointError> {
    let text = |e: toml::de::Error| e.to_string().trim_end().replace('\n', " ");
    let mut head = Table::new();
    for key in ["name", "kind", "ends", "stops", "restitution"] {
        if let Some(v) = table.remove(key) {
            head.insert(key.into(), v);
        }
    }
    let head: JointHead = Value::Table(head).try_into().map_err(|e| JointError::Head(text(e)))?;
    let kind = head.kind.clone();
    if matches!(kind.as_str(), "pin" | "weld") && table.contains_key("rotation") {
        let message = format!("a \"{kind}\" joint fixes its rotation; use kind = \"plate\" to choose");
        return Err(JointError::Misplaced { field: "rotation", message });
    }
    let keys = |e: toml::de::Error| JointError::Keys { kind: kind.clone(), message: text(e) };
    let mut lumped = Table::new();
    for key in LUMPED_KEYS {
        if let Some(v) = table.remove(key) {
            lumped.insert(key.into(), v);
        }
    }
    let lumped: LumpedDef = Value::Table(lumped).try_into().map_err(keys)?;
    let rest = Value::Table(table);
    let def = match kind.as_str() {
        "ground" => JointDef::Ground(rest.try_into().map_err(keys)?),
        "free" => JointDef::Free(rest.try_into().map_err(keys)?),
        "slider" => JointDef::Slider(rest.try_into().map_err(keys)?),
        "pin" => JointDef::Pin(rest.try_into().map_err(keys)?),
        "weld" => JointDef::Weld(rest.try_into().map_err(keys)?),
        "plate" => JointDef::Plate(rest.try_into().map_err(keys)?),
        other => return Err(JointError::UnknownKind(other.to_string())),
    };
    Ok((head, lumped, def))
}
