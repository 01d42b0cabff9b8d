//! `[materials.NAME]`, `[sections.NAME]` and `[[links]]`: each link's properties as the model
//! uses them (the products `E·I`, `E·A`, `ρ·A`, `ρ·I`) and its placement.

use nalgebra::Point2;

use super::check::Validator;
use super::error::SceneError;
use super::schema::{CurvatureDef, CurvatureTableDef, LinkDef, Planar, PointLoadDef, SceneFile};
use crate::link::{Fibre, LinkProps, PointLoad, Taper};
use crate::model::{Analysis, LinkSpec};
use crate::shape::Curvature;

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
            self.column_name(&t, &l.name)?;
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
        set_rigid_reference_stiffness(&mut out);
        Ok(out)
    }

    /// A link's properties from its material and section (a rigid link's from its mass and
    /// inertia, or from the material's density and the section).
    fn link_props(
        &self,
        t: &str,
        raw: &SceneFile,
        l: &LinkDef,
        analysis: &Analysis,
    ) -> Result<LinkProps, SceneError> {
        let length = self.positive(t, "length", l.length)?;
        let damping = l.damping.map_or([0.0, 0.0], |d| d.0);
        for (k, d) in damping.iter().enumerate() {
            if !(d.is_finite() && *d >= 0.0) {
                return Err(self.err(t, &format!("damping[{k}]"), format!("must be non-negative, got {d}")));
            }
        }
        let load = self.distributed_load(t, l)?;
        let curvature = self.natural_curvature(t, l, length)?;
        let base = LinkProps {
            length,
            ei: 1.0,
            ea: 1.0,
            rho_a: 1.0,
            rho_i: 0.0,
            damping,
            gravity: analysis.gravity,
            load,
            stretch: l.axial,
            rotary_inertia: l.rotary_inertia,
            rigid: l.rigid,
            curvature,
            fibre: None,
            point_loads: Vec::new(),
            fixed: Default::default(),
            lying: None,
            taper: None,
            pressure: self.pressure(t, l)?,
        };
        if l.rigid {
            return self.rigid_props(t, raw, l, base);
        }
        for (key, v) in [("mass", l.mass), ("inertia", l.inertia)] {
            if v.is_some() {
                let message = "an elastic link's mass and inertia come from its material and section; \
                               mass and inertia are for rigid links (rigid = true)";
                return Err(self.err(t, key, message));
            }
        }
        let (material, section) =
            (self.named(t, "material", &l.material)?, self.named(t, "section", &l.section)?);
        let (e, rho) = self.material(t, raw, material)?;
        let (a, inertia, fibre) = self.section(t, raw, section)?;
        // Each input can be a fine number while a product over- or underflows (A = 1e308
        // makes Aρ infinite and every energy NaN): the products are what the model uses.
        let (ei, ea, rho_a, rho_i) = (e * inertia, e * a, rho * a, rho * inertia);
        for (what, v) in [("E·I", ei), ("E·A", ea), ("ρ·A", rho_a), ("ρ·I", rho_i), ("L", length)] {
            if !(v.is_finite() && v >= f64::MIN_POSITIVE) {
                let message = format!(
                    "{what} = {v:e} from material \"{material}\" (E = {e:e}, rho = {rho:e}) and section \
                     \"{section}\" (A = {a:e}, I = {inertia:e}) is out of floating-point range; use SI values \
                     of sensible size"
                );
                return Err(self.err(t, "section", message));
            }
        }
        let fibre = fibre.map(|distance| Fibre { area: a, inertia, distance });
        let taper = match &l.section_end {
            None => None,
            Some(end) => Some(self.taper(t, raw, l, section, end)?),
        };
        Ok(LinkProps { ei, ea, rho_a, rho_i, fibre, taper, ..base })
    }

    /// A rigid link: `mass` (and `inertia` about its centre, at least that of a uniform bar,
    /// `m L²/12`; the rest is rotary inertia along it), or `ρ A` (and `ρ I`) of its material and
    /// section. Its `ei` is set by [`Self::links`] to a reference for the solver's scales.
    fn rigid_props(
        &self,
        t: &str,
        raw: &SceneFile,
        l: &LinkDef,
        base: LinkProps,
    ) -> Result<LinkProps, SceneError> {
        if l.axial {
            return Err(self.err(t, "axial", "a rigid link does not stretch: leave axial out"));
        }
        if l.section_end.is_some() {
            return Err(self.err(t, "section_end", "a rigid link has no section to taper"));
        }
        if !base.curvature.is_straight() {
            let message = "a rigid link is straight: model a curved rigid part as an elastic link of a stiff \
                           material, or as a plate joint between straight rigid links";
            return Err(self.err(t, curvature_key(l), message));
        }
        let length = base.length;
        match (l.mass, l.inertia) {
            (None, Some(_)) => Err(self.err(t, "inertia", "give the rigid link's mass with its inertia")),
            (Some(m), j) => {
                let m = self.positive(t, "mass", m)?;
                let bar = m * length * length / 12.0;
                let j = match j {
                    None => bar,
                    Some(j) => self.positive(t, "inertia", j)?,
                };
                if j < bar * (1.0 - 1e-9) {
                    let message = format!(
                        "{j} kg m^2 is below m L^2/12 = {bar:e} kg m^2 of a uniform bar of that mass and \
                         length: a rigid link's mass lies along it (put a concentrated mass on a joint)"
                    );
                    return Err(self.err(t, "inertia", message));
                }
                let rho_i = ((j - bar) / length).max(0.0);
                Ok(LinkProps { rho_a: m / length, rho_i, rotary_inertia: rho_i > 0.0, ..base })
            }
            (None, None) => {
                let material = self.named(t, "material", &l.material)?;
                let section = self.named(t, "section", &l.section)?;
                let (_, rho) = self.material(t, raw, material)?;
                let (a, inertia, _) = self.section(t, raw, section)?;
                let (rho_a, rho_i) = (rho * a, rho * inertia);
                if !(rho_a.is_finite() && rho_a >= f64::MIN_POSITIVE && rho_i.is_finite()) {
                    let message = format!("ρ·A = {rho_a:e} is out of floating-point range; use SI values");
                    return Err(self.err(t, "section", message));
                }
                Ok(LinkProps { rho_a, rho_i, ..base })
            }
        }
    }

    /// The natural curvature from one of `radius`, `arc_angle`, `arc_angle_deg`, `curvature`
    /// (a constant or polynomial coefficients in `u`) and `curvature_table`; straight without.
    fn natural_curvature(&self, t: &str, l: &LinkDef, length: f64) -> Result<Curvature, SceneError> {
        let given: Vec<&str> = [
            ("radius", l.radius.is_some()),
            ("arc_angle", l.arc_angle.is_some()),
            ("arc_angle_deg", l.arc_angle_deg.is_some()),
            ("curvature", l.curvature.is_some()),
            ("curvature_table", l.curvature_table.is_some()),
        ]
        .into_iter()
        .filter_map(|(k, g)| g.then_some(k))
        .collect();
        if given.len() > 1 {
            let message = format!("give one of {} to shape the link, not several", given.join(", "));
            return Err(self.err(t, given[1], message));
        }
        let turn = |field: &str, kappa: f64| self.within_turns(t, field, kappa, length);
        if let Some(r) = l.radius {
            let r = self.finite(t, "radius", r)?;
            if r == 0.0 {
                return Err(self.err(t, "radius", "must be non-zero (leave it out for a straight link)"));
            }
            return Ok(Curvature::arc(turn("radius", 1.0 / r)?));
        }
        if let Some(a) = l.arc_angle {
            return Ok(Curvature::arc(self.bounded(t, "arc_angle", a, MAX_ANGLE, "rad")? / length));
        }
        if let Some(a) = l.arc_angle_deg {
            let a = self.bounded(t, "arc_angle_deg", a, MAX_ANGLE.to_degrees(), "degrees")?;
            return Ok(Curvature::arc(a.to_radians() / length));
        }
        match (&l.curvature, &l.curvature_table) {
            (Some(CurvatureDef::Constant(k)), _) => {
                Ok(Curvature::arc(turn("curvature", self.finite(t, "curvature", *k)?)?))
            }
            (Some(CurvatureDef::Polynomial(c)), _) => {
                if c.is_empty() || c.len() > 16 {
                    return Err(self.err(
                        t,
                        "curvature",
                        format!("give 1 to 16 coefficients, got {}", c.len()),
                    ));
                }
                for (k, &ck) in c.iter().enumerate() {
                    turn(&format!("curvature[{k}]"), self.finite(t, &format!("curvature[{k}]"), ck)?)?;
                }
                Ok(if c.iter().all(|&ck| ck == 0.0) {
                    Curvature::Straight
                } else {
                    Curvature::Polynomial(c.clone())
                })
            }
            (None, Some(table)) => self.curvature_table(t, table, length),
            (None, None) => Ok(Curvature::Straight),
        }
    }

    /// A curvature `kappa` of the link `t` of `length`, if it turns the link by at most 160
    /// turns ([`MAX_ANGLE`], as for angles).
    fn within_turns(&self, t: &str, field: &str, kappa: f64, length: f64) -> Result<f64, SceneError> {
        if (kappa * length).abs() > MAX_ANGLE {
            let message = format!(
                "turns the link by {:e} rad (at most {MAX_ANGLE:e}); check the units",
                kappa * length
            );
            return Err(self.err(t, field, message));
        }
        Ok(kappa)
    }

    /// `curvature_table = { u = [...], value = [...] }`: `u` rising strictly from 0 to 1, a
    /// finite curvature at each, linear between them.
    fn curvature_table(
        &self,
        t: &str,
        table: &CurvatureTableDef,
        length: f64,
    ) -> Result<Curvature, SceneError> {
        let field = "curvature_table";
        let (u, k) = (&table.u, &table.value);
        if u.len() < 2 || u.len() != k.len() {
            let message =
                format!("u and value need the same length, at least 2 (got {} and {})", u.len(), k.len());
            return Err(self.err(t, field, message));
        }
        if u[0] != 0.0
            || u[u.len() - 1] != 1.0
            || u.iter().any(|x| !x.is_finite())
            || u.windows(2).any(|w| w[1] <= w[0])
        {
            let message = "u must rise strictly from 0 to 1 (the link's arc-length coordinate)";
            return Err(self.err(t, &format!("{field}.u"), message));
        }
        for (i, &ki) in k.iter().enumerate() {
            let at = format!("{field}.value[{i}]");
            self.within_turns(t, &at, self.finite(t, &at, ki)?, length)?;
        }
        Ok(Curvature::Table { u: u.clone(), kappa: k.clone() })
    }

    /// A linear taper from the rectangle `section` at `u = 0` to the rectangle `end` at `u = 1`.
    fn taper(
        &self,
        t: &str,
        raw: &SceneFile,
        l: &LinkDef,
        section: &str,
        end: &str,
    ) -> Result<Taper, SceneError> {
        let rectangle = |name: &str| -> Result<Option<(f64, f64)>, SceneError> {
            let (a, _, c) = self.section(t, raw, name)?;
            let is_rectangle = raw.sections.get(name).is_some_and(|s| s.rectangle.is_some());
            Ok(c.filter(|_| is_rectangle).map(|c| (a / (2.0 * c), 2.0 * c)))
        };
        let field = "section_end";
        if l.axial {
            let message = "a tapered link does not stretch yet (axial = true): leave one of them out";
            return Err(self.err(t, field, message));
        }
        let Some((b0, t0)) = rectangle(section)? else {
            return Err(self.err(
                t,
                field,
                format!("a taper runs between rectangles: section \"{section}\" is not one"),
            ));
        };
        if !raw.sections.contains_key(end) {
            return Err(self.err(t, field, format!("unknown section \"{end}\" (define [sections.{end}])")));
        }
        let Some((b1, t1)) = rectangle(end)? else {
            return Err(self.err(
                t,
                field,
                format!("a taper runs between rectangles: section \"{end}\" is not one"),
            ));
        };
        Ok(Taper { b: [b0, b1], t: [t0, t1] })
    }

    /// `[[loads]]`: each a force and moment at `0 < u < 1` of a link, onto its props (by rising
    /// `u`), fixed along a load path unless `path_loads` (`[path] loads`) names it. A load at
    /// an end belongs on the joint there.
    pub(super) fn point_loads(
        &self,
        defs: &[PointLoadDef],
        links: &mut [LinkSpec],
        path_loads: Option<&[String]>,
    ) -> Result<(), SceneError> {
        let mut names: Vec<&str> = Vec::new();
        for (i, d) in defs.iter().enumerate() {
            let t = format!("loads[{i}] \"{}\"", d.name);
            if d.name.is_empty() || names.contains(&d.name.as_str()) {
                return Err(self.err(&t, "name", "must be non-empty and unique"));
            }
            names.push(&d.name);
            let Some(link) = links.iter_mut().find(|l| l.name == d.link) else {
                return Err(self.err(&t, "link", format!("unknown link \"{}\"", d.link)));
            };
            let u = self.finite(&t, "u", d.u)?;
            // Within 1e-6 of an end it is the joint's load (and no interior node is that close).
            if !(1e-6..=1.0 - 1e-6).contains(&u) {
                let message = format!(
                    "must lie inside the link, 1e-6 <= u <= 1 - 1e-6, got {u}: a load at an end goes on the \
                     joint there (force, moment)"
                );
                return Err(self.err(&t, "u", message));
            }
            let [fx, fy] = d.force.map_or([0.0; 2], |f| f.0);
            let force =
                [self.bounded(&t, "force[0]", fx, 1e12, "N")?, self.bounded(&t, "force[1]", fy, 1e12, "N")?];
            let moment = self.bounded(&t, "moment", d.moment.unwrap_or(0.0), 1e12, "N m")?;
            if d.force.is_none() && d.moment.is_none() {
                return Err(self.err(&t, "force", "give a force = [Fx, Fy] (N), a moment (N m), or both"));
            }
            let loads = &mut link.props.point_loads;
            let fixed = path_loads.is_some_and(|names| !names.contains(&d.name));
            loads.push(PointLoad { u, force, moment, fixed });
            loads.sort_by(|a, b| a.u.total_cmp(&b.u));
        }
        Ok(())
    }

    /// `pressure` (N/m at `u = 0`, along the left normal) and `pressure_end` (at `u = 1`,
    /// default `pressure`).
    fn pressure(&self, t: &str, l: &LinkDef) -> Result<[f64; 2], SceneError> {
        let p0 = l.pressure.map(|p| self.bounded(t, "pressure", p, 1e12, "N/m")).transpose()?;
        let p1 = l.pressure_end.map(|p| self.bounded(t, "pressure_end", p, 1e12, "N/m")).transpose()?;
        let p0 = p0.unwrap_or(0.0);
        Ok([p0, p1.unwrap_or(p0)])
    }

    /// `load` (N/m at `u = 0`, global x and y) and `load_end` (at `u = 1`, default `load`).
    fn distributed_load(&self, t: &str, l: &LinkDef) -> Result<[[f64; 2]; 2], SceneError> {
        let mut out = [[0.0; 2]; 2];
        for (k, (field, v)) in [("load", l.load), ("load_end", l.load_end.or(l.load))].into_iter().enumerate()
        {
            if let Some(Planar([x, y])) = v {
                out[k] = [
                    self.bounded(t, &format!("{field}[0]"), x, 1e12, "N/m")?,
                    self.bounded(t, &format!("{field}[1]"), y, 1e12, "N/m")?,
                ];
            }
        }
        Ok(out)
    }

    /// A required name (`material`, `section`).
    fn named<'n>(&self, t: &str, field: &str, v: &'n Option<String>) -> Result<&'n str, SceneError> {
        v.as_deref().ok_or_else(|| {
            let message =
                format!("missing: the name of a [{field}s.NAME] table (or rigid = true with a mass)");
            self.err(t, field, message)
        })
    }

    /// `(E, ρ)` of the material named `name`.
    fn material(&self, t: &str, raw: &SceneFile, name: &str) -> Result<(f64, f64), SceneError> {
        let mat = raw.materials.get(name).ok_or_else(|| {
            let message = format!("unknown material \"{name}\" (define [materials.{name}])");
            self.err(t, "material", message)
        })?;
        let mt = format!("materials.{name}");
        Ok((self.positive(&mt, "E", mat.E)?, self.positive(&mt, "rho", mat.rho)?))
    }

    /// `(A, I, c)` of the section named `name`, given directly (`c`, the outer fibre's distance,
    /// optional) or as a rectangle (`c = t/2`).
    fn section(&self, t: &str, raw: &SceneFile, name: &str) -> Result<(f64, f64, Option<f64>), SceneError> {
        let sec = raw.sections.get(name).ok_or_else(|| {
            self.err(t, "section", format!("unknown section \"{name}\" (define [sections.{name}])"))
        })?;
        let st = format!("sections.{name}");
        let missing = "missing (give A and I, or rectangle = { b, t })";
        match (sec.A, sec.I, &sec.rectangle) {
            (Some(a), Some(i), None) => {
                let c = sec.c.map(|c| self.positive(&st, "c", c)).transpose()?;
                Ok((self.positive(&st, "A", a)?, self.positive(&st, "I", i)?, c))
            }
            (None, None, Some(r)) => {
                if sec.c.is_some() {
                    return Err(self.err(&st, "c", "a rectangle's outer fibre is at t/2: leave c out"));
                }
                let b = self.positive(&st, "rectangle.b", r.b)?;
                let th = self.positive(&st, "rectangle.t", r.t)?;
                Ok((b * th, b * th.powi(3) / 12.0, Some(0.5 * th)))
            }
            (None, _, None) => Err(self.err(&st, "A", missing)),
            (_, None, None) => Err(self.err(&st, "I", missing)),
            _ => Err(self.err(&st, "rectangle", "give either A and I or a rectangle, not both")),
        }
    }
}

/// The key that shaped a link (for errors about its shape).
fn curvature_key(l: &LinkDef) -> &'static str {
    match () {
        _ if l.radius.is_some() => "radius",
        _ if l.arc_angle.is_some() => "arc_angle",
        _ if l.arc_angle_deg.is_some() => "arc_angle_deg",
        _ if l.curvature_table.is_some() => "curvature_table",
        _ => "curvature",
    }
}

/// A rigid link's `ei` (and `ea`): the stiffest elastic link's `EI`, or, in a mechanism of rigid
/// links only, `ρA L³ · 1 m/s²`. Used only where the solver measures forces and moments
/// (residual and increment scales, the energy guard's floor): a rigid link's moment is its state.
fn set_rigid_reference_stiffness(links: &mut [LinkSpec]) {
    let elastic = links.iter().filter(|l| !l.props.rigid).map(|l| l.props.ei).fold(0.0, f64::max);
    for l in links.iter_mut().filter(|l| l.props.rigid) {
        let p = &mut l.props;
        let reference = if elastic > 0.0 { elastic } else { p.rho_a * p.length.powi(3) };
        (p.ei, p.ea) = (reference, reference);
    }
}
