//! `[[obstacles]]`: each rigid shape by its kind's keys, finite and of a size a mechanism has.

use nalgebra::{Unit, Vector2};

use super::check::Validator;
use super::error::SceneError;
use super::schema::{ObstacleDef, Planar};
use crate::model::{Obstacle, Shape};

/// The obstacle kinds, for messages.
const KINDS: &str = "\"line\" (point, normal) or \"circle\" (center, radius)";

impl Validator<'_> {
    pub(super) fn obstacles(&self, defs: &[ObstacleDef]) -> Result<Vec<Obstacle>, SceneError> {
        let mut out: Vec<Obstacle> = Vec::new();
        for (i, d) in defs.iter().enumerate() {
            let t = format!("obstacles[{i}] \"{}\"", d.name);
            self.column_name(&t, &d.name)?;
            if out.iter().any(|o| o.name == d.name) {
                return Err(self.err(&t, "name", format!("duplicate obstacle name \"{}\"", d.name)));
            }
            let required = |field: &str, what: &str| self.err(&t, field, format!("missing: {what}"));
            let misplaced =
                |field: &str| self.err(&t, field, format!("a \"{}\" obstacle has no {field}", d.kind));
            let shape = match d.kind.as_str() {
                "line" => {
                    if d.center.is_some() {
                        return Err(misplaced("center"));
                    }
                    if d.radius.is_some() {
                        return Err(misplaced("radius"));
                    }
                    let Planar(p) = d.point.ok_or_else(|| required("point", "a point of the line [x, y]"))?;
                    let Planar(n) = d
                        .normal
                        .ok_or_else(|| required("normal", "the normal towards the free side [nx, ny]"))?;
                    let point = self.point(&t, "point", p)?;
                    let n = Vector2::new(
                        self.finite(&t, "normal[0]", n[0])?,
                        self.finite(&t, "normal[1]", n[1])?,
                    );
                    let normal = Unit::try_new(n, 0.0)
                        .ok_or_else(|| self.err(&t, "normal", "must be a non-zero vector"))?;
                    Shape::Line { point, normal }
                }
                "circle" => {
                    if d.point.is_some() {
                        return Err(misplaced("point"));
                    }
                    if d.normal.is_some() {
                        return Err(misplaced("normal"));
                    }
                    let Planar(c) = d.center.ok_or_else(|| required("center", "the centre [x, y]"))?;
                    let radius = d.radius.ok_or_else(|| required("radius", "the radius, m"))?;
                    let radius = self.bounded(&t, "radius", radius, 1e6, "m")?;
                    if radius <= 0.0 {
                        return Err(self.err(&t, "radius", format!("must be positive, got {radius}")));
                    }
                    Shape::Circle { center: self.point(&t, "center", c)?, radius }
                }
                other => {
                    return Err(self.err(&t, "kind", format!("unknown obstacle kind \"{other}\" ({KINDS})")));
                }
            };
            let friction = match d.friction {
                None => 0.0,
                Some(mu) => {
                    let mu = self.bounded(&t, "friction", mu, 100.0, "")?;
                    if mu < 0.0 {
                        return Err(self.err(&t, "friction", format!("must be 0 or more, got {mu}")));
                    }
                    mu
                }
            };
            let shift = match d.shift {
                None => Vector2::zeros(),
                Some(Planar([dx, dy])) => Vector2::new(
                    self.bounded(&t, "move[0]", dx, 1e6, "m")?,
                    self.bounded(&t, "move[1]", dy, 1e6, "m")?,
                ),
            };
            out.push(Obstacle { name: d.name.clone(), shape, friction, shift, fixed: false });
        }
        Ok(out)
    }
}
