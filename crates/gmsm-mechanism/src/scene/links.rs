//! `[materials.NAME]`, `[sections.NAME]` and `[[links]]`: each link's properties as the model
//! uses them (the products `E·I`, `E·A`, `ρ·A`, `ρ·I`) and its placement.

use nalgebra::Point2;

use super::check::Validator;
use super::error::SceneError;
use super::schema::{LinkDef, SceneFile};
use crate::link::LinkProps;
use crate::model::{Analysis, LinkSpec};

/// Largest initial link angle accepted, rad (160 turns).
const MAX_ANGLE: f64 = 1e3;
/// Largest coordinate accepted for a link start, m.
const MAX_COORDINATE: f64 = 1e6;

impl Validator<'_> {
    pub(super) fn links(&self, raw: &SceneFile, analysis: &Analysis) -> Result<Vec<LinkSpec>, SceneError> {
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
            let props = self.link_props(&t, raw, l, analysis)?;
            let angle = match (l.angle, l.angle_deg) {
                (Some(_), Some(_)) => return Err(self.err(&t, "angle", "give angle or angle_deg, not both")),
                (Some(a), None) => self.bounded(&t, "angle", a, MAX_ANGLE, "rad")?,
                (None, Some(d)) => {
                    self.bounded(&t, "angle_deg", d, MAX_ANGLE.to_degrees(), "degrees")?.to_radians()
                }
                (None, None) => 0.0,
            };
            let start = Point2::new(
                self.bounded(&t, "start[0]", l.start.0[0], MAX_COORDINATE, "m")?,
                self.bounded(&t, "start[1]", l.start.0[1], MAX_COORDINATE, "m")?,
            );
            out.push(LinkSpec { name: l.name.clone(), start, angle, props });
        }
        Ok(out)
    }

    /// A link's properties from its material and section.
    fn link_props(
        &self,
        t: &str,
        raw: &SceneFile,
        l: &LinkDef,
        analysis: &Analysis,
    ) -> Result<LinkProps, SceneError> {
        let length = self.positive(t, "length", l.length)?;
        let mat = raw.materials.get(&l.material).ok_or_else(|| {
            let message = format!("unknown material \"{}\" (define [materials.{}])", l.material, l.material);
            self.err(t, "material", message)
        })?;
        let mt = format!("materials.{}", l.material);
        let (e, rho) = (self.positive(&mt, "E", mat.E)?, self.positive(&mt, "rho", mat.rho)?);
        let (a, inertia) = self.section(t, raw, &l.section)?;
        let damping = l.damping.map_or([0.0, 0.0], |d| d.0);
        for (k, d) in damping.iter().enumerate() {
            if !(d.is_finite() && *d >= 0.0) {
                return Err(self.err(t, &format!("damping[{k}]"), format!("must be non-negative, got {d}")));
            }
        }
        // Each input can be a fine number while a product over- or underflows (A = 1e308
        // makes Aρ infinite and every energy NaN): the products are what the model uses.
        let (ei, ea, rho_a, rho_i) = (e * inertia, e * a, rho * a, rho * inertia);
        for (what, v) in [("E·I", ei), ("E·A", ea), ("ρ·A", rho_a), ("ρ·I", rho_i), ("L", length)] {
            if !(v.is_finite() && v >= f64::MIN_POSITIVE) {
                let message = format!(
                    "{what} = {v:e} from material \"{}\" (E = {e:e}, rho = {rho:e}) and section \"{}\" \
                     (A = {a:e}, I = {inertia:e}) is out of floating-point range; use SI values of \
                     sensible size",
                    l.material, l.section
                );
                return Err(self.err(t, "section", message));
            }
        }
        Ok(LinkProps {
            length,
            ei,
            ea,
            rho_a,
            rho_i,
            damping,
            gravity: analysis.gravity,
            stretch: l.axial,
            rotary_inertia: l.rotary_inertia,
        })
    }

    /// `(A, I)` of the section named `name`, given directly or as a rectangle.
    fn section(&self, t: &str, raw: &SceneFile, name: &str) -> Result<(f64, f64), SceneError> {
        let sec = raw.sections.get(name).ok_or_else(|| {
            self.err(t, "section", format!("unknown section \"{name}\" (define [sections.{name}])"))
        })?;
        let st = format!("sections.{name}");
        let missing = "missing (give A and I, or rectangle = { b, t })";
        match (sec.A, sec.I, &sec.rectangle) {
            (Some(a), Some(i), None) => Ok((self.positive(&st, "A", a)?, self.positive(&st, "I", i)?)),
            (None, None, Some(r)) => {
                let b = self.positive(&st, "rectangle.b", r.b)?;
                let th = self.positive(&st, "rectangle.t", r.t)?;
                Ok((b * th, b * th.powi(3) / 12.0))
            }
            (None, _, None) => Err(self.err(&st, "A", missing)),
            (_, None, None) => Err(self.err(&st, "I", missing)),
            _ => Err(self.err(&st, "rectangle", "give either A and I or a rectangle, not both")),
        }
    }
}
