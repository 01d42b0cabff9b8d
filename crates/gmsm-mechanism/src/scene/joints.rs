//! `[[joints]]`: each table by the schema of its kind (keys that do not apply are rejected
//! there), then the rules serde cannot state: ends that exist and are used once, the number of
//! ends a kind takes, geometry that agrees with the links.

use std::collections::BTreeMap;

use nalgebra::{Point2, Unit, Vector2};
use toml::{Spanned, Table};

use super::check::Validator;
use super::error::SceneError;
use super::schema::{
    GroundDef, GroundRotationDef, JOINT_KINDS, JointDef, JointError, LoadsDef, Planar, PlateDef, SliderDef,
    ValueDef, parse_joint,
};
use crate::model::{
    COINCIDENT, EndRef, GroundRotation, JointKind, JointSpec, LinkSpec, Load, Obstacle, PlateRotation,
    SliderRotation, Stops, length_scale, offsets_from_first,
};

/// What the rules of one joint see: its table label, its ends as written and resolved, the
/// links and the input names.
struct JointContext<'a> {
    table: String,
    names: &'a [String],
    ends: Vec<EndRef>,
    links: &'a [LinkSpec],
    inputs: &'a [String],
}

impl Validator<'_> {
    pub(super) fn joints(
        &self,
        defs: &[Spanned<Table>],
        links: &[LinkSpec],
        inputs: &[String],
        obstacles: &[Obstacle],
    ) -> Result<Vec<JointSpec>, SceneError> {
        let mut out: Vec<JointSpec> = Vec::new();
        let mut used: BTreeMap<(usize, bool), String> = BTreeMap::new();
        for (i, def) in defs.iter().enumerate() {
            let name = def.get_ref().get("name").and_then(|v| v.as_str());
            let t = name.map_or(format!("joints[{i}]"), |n| format!("joints[{i}] \"{n}\""));
            let (head, lumped, kind) =
                parse_joint(def.get_ref().clone()).map_err(|e| self.joint_schema(&t, def.span().start, e))?;
            self.column_name(&t, &head.name)?;
            if out.iter().any(|o| o.name == head.name) {
                return Err(self.err(&t, "name", format!("duplicate joint name \"{}\"", head.name)));
            }
            if head.ends.is_empty() {
                return Err(self.err(&t, "ends", "a joint needs at least one link end"));
            }
            let mut ends = Vec::new();
            for (k, s) in head.ends.iter().enumerate() {
                let e = self.end_ref(&t, &format!("ends[{k}]"), s, links)?;
                if let Some(other) = used.insert((e.link, e.at_end), head.name.clone()) {
                    return Err(self.err(
                        &t,
                        "ends",
                        format!("link end \"{s}\" is already used by joint \"{other}\""),
                    ));
                }
                ends.push(e);
            }
            let cx = JointContext { table: t, names: &head.ends, ends, links, inputs };
            let (mut touches, mut wraps) = (None, None);
            let kind = match kind {
                JointDef::Ground(mut g) => {
                    let wrapped = g.wraps.take();
                    let kind = self.ground(&cx, g)?;
                    wraps = wrapped.map(|o| self.wraps(&cx, &kind, &o, obstacles)).transpose()?;
                    kind
                }
                JointDef::Free(l) => {
                    self.single(&cx, "free")?;
                    touches = l.touches.as_deref().map(|o| self.touches(&cx, o, obstacles)).transpose()?;
                    let follower = match l.follower {
                        None => [0.0; 2],
                        Some(Planar([t, n])) => [
                            self.bounded(&cx.table, "follower[0]", t, 1e12, "N")?,
                            self.bounded(&cx.table, "follower[1]", n, 1e12, "N")?,
                        ],
                    };
                    JointKind::Free {
                        force: self.load_pair(&cx, &l.force)?,
                        moment: self.moment(&cx, &l.moment)?,
                        follower,
                    }
                }
                JointDef::Slider(s) => self.slider(&cx, s)?,
                JointDef::Pin(l) => self.point_joint(&cx, "pin", PlateRotation::Revolute, l)?,
                JointDef::Weld(l) => self.point_joint(&cx, "weld", PlateRotation::Clamped, l)?,
                JointDef::Plate(p) => self.plate(&cx, p)?,
            };
            let (body, spring) = self.lumped(&cx.table, &kind, &cx.ends, links, lumped)?;
            let stops = head.stops.map(|s| self.stops(&cx, &kind, &head.kind, s.0)).transpose()?;
            let restitution =
                self.restitution(&cx, head.restitution, stops.is_some() || touches.is_some())?;
            out.push(JointSpec {
                name: head.name,
                kind,
                ends: cx.ends,
                body,
                spring,
                stops,
                touches,
                wraps,
                restitution,
                fixed_load: false,
            });
        }
        for (li, l) in links.iter().enumerate() {
            for (at_end, word) in [(false, "start"), (true, "end")] {
                if !used.contains_key(&(li, at_end)) {
                    let message = format!(
                        "link end \"{}.{word}\" is not attached to any joint (use kind = \"free\" for a free end)",
                        l.name
                    );
                    return Err(self.err("joints", "ends", message));
                }
            }
        }
        Ok(out)
    }

    /// `stops = [lower, upper]`: on a free ground joint's angle, a slider's travel or a pin's
    /// rotation (of two ends), from assembly, with the assembly between them.
    fn stops(
        &self,
        cx: &JointContext,
        kind: &JointKind,
        word: &str,
        [lower, upper]: [f64; 2],
    ) -> Result<Stops, SceneError> {
        let t = &cx.table;
        let free_ground = matches!(kind, JointKind::Ground { rotation: GroundRotation::Pinned, .. });
        let pin = word == "pin" && cx.ends.len() == 2;
        if !(free_ground || pin || matches!(kind, JointKind::Slider { .. })) {
            let message = "limits a free coordinate: a ground joint's with rotation = \"free\" (its angle), a \
                           slider's (its travel) or a pin's of two ends (their relative rotation)";
            return Err(self.err(t, "stops", message));
        }
        if free_ground && cx.ends.len() != 1 {
            return Err(self.err(t, "stops", "a ground joint with stops holds one link end"));
        }
        let (unit, limit) = if matches!(kind, JointKind::Slider { .. }) { ("m", 1e6) } else { ("rad", 1e3) };
        for (k, v) in [lower, upper].into_iter().enumerate() {
            if v.is_nan() || (v.is_finite() && v.abs() > limit) {
                let message =
                    format!("must be a number of at most {limit:e} {unit} or ±inf (no stop), got {v}");
                return Err(self.err(t, &format!("stops[{k}]"), message));
            }
        }
        if !(lower <= 0.0 && 0.0 <= upper && lower < upper) {
            let message = format!(
                "[{lower}, {upper}] must hold the assembly between them: lower <= 0 <= upper, lower < upper \
                 ({unit} from the assembled position)"
            );
            return Err(self.err(t, "stops", message));
        }
        Ok(Stops { lower, upper })
    }

    /// `restitution = e` (default 0) of a joint with stops or a contact: `0 <= e <= 1`.
    fn restitution(&self, cx: &JointContext, e: Option<f64>, unilateral: bool) -> Result<f64, SceneError> {
        let Some(e) = e else { return Ok(0.0) };
        if !unilateral {
            let message = "is the impact law of a joint's stops or contact: give stops (or touches on a free \
                           joint), or leave restitution out";
            return Err(self.err(&cx.table, "restitution", message));
        }
        if !(0.0..=1.0).contains(&e) {
            let message = format!(
                "must be between 0 (the impact stops the motion against the limit) and 1 (it reverses it \
                 whole), got {e}"
            );
            return Err(self.err(&cx.table, "restitution", message));
        }
        Ok(e)
    }

    /// `touches = "OBSTACLE"` of a free joint: the obstacle's index; the end must start on its
    /// free side.
    fn touches(&self, cx: &JointContext, name: &str, obstacles: &[Obstacle]) -> Result<usize, SceneError> {
        let k = self.obstacle(cx, "touches", name, obstacles)?;
        let p = cx.links[cx.ends[0].link].end_position(cx.ends[0].at_end);
        let gap = obstacles[k].shape.gap(p);
        if gap < -COINCIDENT * length_scale(cx.links).max(1.0) {
            let message = format!(
                "{} starts {:.6} m inside obstacle \"{name}\" (at ({}, {})): assemble it on the free side",
                cx.names[0], -gap, p.x, p.y
            );
            return Err(self.err(&cx.table, "touches", message));
        }
        Ok(k)
    }

    /// The index of the obstacle `name` that field `key` names; the error lists the obstacles.
    fn obstacle(
        &self,
        cx: &JointContext,
        key: &str,
        name: &str,
        obstacles: &[Obstacle],
    ) -> Result<usize, SceneError> {
        obstacles.iter().position(|o| o.name == name).ok_or_else(|| {
            let known: Vec<&str> = obstacles.iter().map(|o| o.name.as_str()).collect();
            let known = if known.is_empty() { "none".into() } else { known.join(", ") };
            self.err(&cx.table, key, format!("no obstacle \"{name}\" (obstacles: {known})"))
        })
    }

    /// `wraps = "OBSTACLE"` of a clamped ground joint of one end: the obstacle's index; the
    /// clamp must sit on its surface with the link's tangent along it.
    fn wraps(
        &self,
        cx: &JointContext,
        kind: &JointKind,
        name: &str,
        obstacles: &[Obstacle],
    ) -> Result<usize, SceneError> {
        let t = &cx.table;
        if !matches!(kind, JointKind::Ground { rotation: GroundRotation::Clamped, .. }) || cx.ends.len() != 1
        {
            let message = "is for a clamped ground joint of one link end, which holds the link on the obstacle \
                           it may wrap onto";
            return Err(self.err(t, "wraps", message));
        }
        let k = self.obstacle(cx, "wraps", name, obstacles)?;
        let (e, link) = (cx.ends[0], &cx.links[cx.ends[0].link]);
        let p = link.end_position(e.at_end);
        let tol = COINCIDENT * length_scale(cx.links).max(1.0);
        let shape = &obstacles[k].shape;
        let gap = shape.gap(p);
        if gap.abs() > tol {
            let message = format!(
                "the clamp at ({}, {}) is {gap:.6e} m off obstacle \"{name}\": put it on the surface",
                p.x, p.y
            );
            return Err(self.err(t, "wraps", message));
        }
        let (s, c) = link.end_angle(e.at_end).sin_cos();
        let across = shape.normal(p).dot(&Vector2::new(c, s));
        if across.abs() > 1e-9 {
            let message = format!(
                "{} leaves the clamp at {:.6} rad to obstacle \"{name}\"'s surface: the link must start along it",
                cx.names[0],
                across.asin()
            );
            return Err(self.err(t, "wraps", message));
        }
        if obstacles[k].is_moved() || obstacles[k].friction > 0.0 {
            let message =
                format!("obstacle \"{name}\" is moved or rough: a link wraps onto a fixed, frictionless one");
            return Err(self.err(t, "wraps", message));
        }
        Ok(k)
    }

    /// Friction acts in statics so far (equilibria and load paths): a run whose ends touch a
    /// rough obstacle is refused at the first joint that does.
    pub(super) fn friction_supported(
        &self,
        joints: &[JointSpec],
        obstacles: &[Obstacle],
        dynamic: bool,
    ) -> Result<(), SceneError> {
        if !dynamic {
            return Ok(());
        }
        let rough = |j: &JointSpec| j.touches.is_some_and(|o| obstacles[o].friction > 0.0);
        match joints.iter().position(rough) {
            None => Ok(()),
            Some(i) => {
                let message = "friction acts in statics (analysis.kind = \"static\": equilibria and load paths) \
                               so far; a run with it is not supported yet: set the obstacle's friction to 0 \
                               (frictionless contact and stops run, with impacts)";
                Err(self.err(format!("joints[{i}] \"{}\"", joints[i].name), "touches", message))
            }
        }
    }

    /// A joint table that does not fit its schema, at byte `at` of the source.
    fn joint_schema(&self, table: &str, at: usize, e: JointError) -> SceneError {
        let schema = |message: String| SceneError::Schema {
            file: self.file.to_string(),
            table: table.to_string(),
            line: self.line(at),
            message,
        };
        match e {
            JointError::Head(message) => schema(message),
            JointError::Keys { kind, message } => schema(format!("a \"{kind}\" joint: {message}")),
            JointError::UnknownKind(kind) => {
                self.err(table, "kind", format!("unknown joint type \"{kind}\" ({JOINT_KINDS})"))
            }
            JointError::Misplaced { field, message } => self.err(table, field, message),
        }
    }

    /// Kinds that take exactly one link end.
    fn single(&self, cx: &JointContext, what: &str) -> Result<(), SceneError> {
        if cx.ends.len() == 1 {
            Ok(())
        } else {
            let message = format!("a {what} joint takes exactly one link end, got {}", cx.ends.len());
            Err(self.err(&cx.table, "ends", message))
        }
    }

    fn load_pair(&self, cx: &JointContext, f: &Option<Planar<ValueDef>>) -> Result<[Load; 2], SceneError> {
        match f {
            None => Ok([Load::None, Load::None]),
            Some(Planar([a, b])) => Ok([
                self.value(&cx.table, "force[0]", a, cx.inputs)?,
                self.value(&cx.table, "force[1]", b, cx.inputs)?,
            ]),
        }
    }

    fn moment(&self, cx: &JointContext, m: &Option<ValueDef>) -> Result<Load, SceneError> {
        m.as_ref().map_or(Ok(Load::None), |m| self.value(&cx.table, "moment", m, cx.inputs))
    }

    /// The point of a ground or slider joint: `at`, or where its first end starts.
    fn anchor(&self, cx: &JointContext, at: Option<Planar<f64>>) -> Result<Point2<f64>, SceneError> {
        match at {
            Some(p) => self.point(&cx.table, "at", p.0),
            None => Ok(cx.links[cx.ends[0].link].end_position(cx.ends[0].at_end)),
        }
    }

    fn ground(&self, cx: &JointContext, g: GroundDef) -> Result<JointKind, SceneError> {
        let t = &cx.table;
        let words = "\"clamped\", \"free\", { angle = INPUT } or { torque = INPUT }";
        let rotation = match g.rotation {
            None => return Err(self.err(t, "rotation", format!("missing: {words}"))),
            Some(GroundRotationDef::Word(w)) => match w.as_str() {
                "clamped" => GroundRotation::Clamped,
                "free" | "pinned" => GroundRotation::Pinned,
                other => {
                    return Err(self.err(t, "rotation", format!("unknown rotation \"{other}\" ({words})")));
                }
            },
            Some(GroundRotationDef::Driven(d)) => match (&d.angle, &d.torque) {
                (Some(a), None) => GroundRotation::Angle(self.input(t, "rotation.angle", a, cx.inputs)?),
                (None, Some(m)) => GroundRotation::Torque(self.input(t, "rotation.torque", m, cx.inputs)?),
                _ => {
                    return Err(self.err(
                        t,
                        "rotation",
                        "give exactly one of angle = INPUT or torque = INPUT",
                    ));
                }
            },
        };
        let at = self.anchor(cx, g.at)?;
        let scale = length_scale(cx.links);
        for (k, e) in cx.ends.iter().enumerate() {
            let p = cx.links[e.link].end_position(e.at_end);
            if (p.x - at.x).hypot(p.y - at.y) > COINCIDENT * scale.max(1.0) {
                let message = format!(
                    "{} starts at ({}, {}), not at the ground point ({}, {})",
                    cx.names[k], p.x, p.y, at.x, at.y
                );
                return Err(self.err(t, "at", message));
            }
        }
        Ok(JointKind::Ground { at, rotation })
    }

    fn slider(&self, cx: &JointContext, s: SliderDef) -> Result<JointKind, SceneError> {
        let t = &cx.table;
        self.single(cx, "slider")?;
        let axis = s.axis.ok_or_else(|| self.err(t, "axis", "missing: the guide direction [ax, ay]"))?.0;
        let norm = axis[0].hypot(axis[1]);
        if !(norm.is_finite() && norm > 0.0) {
            return Err(self.err(t, "axis", format!("must be a non-zero finite vector, got {axis:?}")));
        }
        let rotation = match s.rotation.as_deref() {
            None | Some("free" | "pinned") => SliderRotation::Pinned,
            Some("clamped") => SliderRotation::Clamped,
            Some(_) => {
                let message = "a slider's rotation is \"free\" (pin on the slider) or \"clamped\"";
                return Err(self.err(t, "rotation", message));
            }
        };
        let force = s.force.as_ref().map_or(Ok(Load::None), |f| self.value(t, "force", f, cx.inputs))?;
        let at = self.anchor(cx, s.at)?;
        let axis = Unit::new_unchecked(Vector2::new(axis[0] / norm, axis[1] / norm));
        Ok(JointKind::Slider { at, axis, rotation, force })
    }

    /// A pin or weld: a plate whose ends coincide.
    fn point_joint(
        &self,
        cx: &JointContext,
        kind: &str,
        rotation: PlateRotation,
        l: LoadsDef,
    ) -> Result<JointKind, SceneError> {
        let apart = COINCIDENT * length_scale(cx.links);
        for (k, (d, _)) in offsets_from_first(cx.links, &cx.ends).into_iter().enumerate() {
            if d > apart {
                let message = format!(
                    "a \"{kind}\" joint joins coincident ends, but {} is {d:.6} m from {}; use kind = \"plate\" for offsets",
                    cx.names[k], cx.names[0]
                );
                return Err(self.err(&cx.table, "ends", message));
            }
        }
        Ok(JointKind::Plate {
            rotation,
            force: self.load_pair(cx, &l.force)?,
            moment: self.moment(cx, &l.moment)?,
        })
    }

    /// A plate: its rotation, and its offsets, which follow from the links' geometry (given ones
    /// must agree with it).
    fn plate(&self, cx: &JointContext, p: PlateDef) -> Result<JointKind, SceneError> {
        let t = &cx.table;
        let rotation = match p.rotation.as_deref() {
            None => return Err(self.err(t, "rotation", "missing: \"clamped\" or \"free\"")),
            Some("clamped") => PlateRotation::Clamped,
            Some("free" | "revolute") => PlateRotation::Revolute,
            Some(_) => return Err(self.err(t, "rotation", "a plate's rotation is \"clamped\" or \"free\"")),
        };
        if let Some(offs) = &p.offsets {
            if offs.len() != cx.ends.len() {
                let message = format!(
                    "needs one [distance, angle] per end: {} ends, {} offsets",
                    cx.ends.len(),
                    offs.len()
                );
                return Err(self.err(t, "offsets", message));
            }
            let p0 = cx.links[cx.ends[0].link].end_position(cx.ends[0].at_end);
            let geometry = offsets_from_first(cx.links, &cx.ends);
            for (k, (e, &Planar([od, oa]))) in cx.ends.iter().zip(offs).enumerate() {
                let at = cx.links[e.link].end_position(e.at_end);
                let given = p0 + Vector2::new(od * oa.cos(), od * oa.sin());
                if (given - at).norm() > 1e-6 * length_scale(cx.links) {
                    let (d, a) = geometry[k];
                    let message = format!(
                        "[{od}, {oa}] places {} at ({:.6}, {:.6}), but the link puts it at ({:.6}, {:.6}) \
                         (distance {d:.6}, angle {a:.6} from the first end)",
                        cx.names[k], given.x, given.y, at.x, at.y
                    );
                    return Err(self.err(t, &format!("offsets[{k}]"), message));
                }
            }
        }
        Ok(JointKind::Plate {
            rotation,
            force: self.load_pair(cx, &p.force)?,
            moment: self.moment(cx, &p.moment)?,
        })
    }
}
