//! A joint's lumped body (`mass`, `inertia`, `center_of_mass`) and torsional `spring`: their
//! values, and where each applies (a slider block does not turn, a pin's ends turn on their own,
//! an angle input prescribes its hub).

use nalgebra::Vector2;

use super::check::Validator;
use super::error::SceneError;
use super::schema::{LumpedDef, Planar, SpringDef, SpringLinkDef};
use crate::model::{
    Body, COINCIDENT, EndRef, GroundRotation, JointKind, LinearSpring, LinkSpec, PlateRotation, SpringEnd,
    TorsionSpring, length_scale, offsets_from_first,
};

/// How a joint kind can carry a body: whether it turns, whether it moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Carrier {
    /// Moves and turns (weld, clamped or revolute plate with distinct ends, free end).
    Turning,
    /// Moves without turning (pin, slider block).
    Translating,
    /// Turns about a fixed point (a torque hub, a ground pin with one end).
    Hub,
    /// Neither: a clamped ground, an angle-driven hub.
    Fixed(&'static str),
}

fn carrier(kind: &JointKind, ends: &[EndRef], links: &[LinkSpec]) -> Carrier {
    match kind {
        JointKind::Ground { rotation: GroundRotation::Clamped, .. } => {
            Carrier::Fixed("a clamped ground joint does not move")
        }
        JointKind::Ground { rotation: GroundRotation::Angle(_), .. } => Carrier::Fixed(
            "an angle input prescribes this hub's rotation, so a body or spring on it would change only the \
             drive's moment (not modelled); leave them out, or drive the hub with a torque",
        ),
        JointKind::Ground { rotation: GroundRotation::Pinned, .. } if ends.len() > 1 => Carrier::Fixed(
            "the ends of a ground pin turn each on its own: put the body or spring on a ground joint with \
             one end, or on a torque hub (rotation = { torque = INPUT }), which turns its ends together",
        ),
        JointKind::Ground { .. } => Carrier::Hub,
        JointKind::Slider { .. } => Carrier::Translating,
        JointKind::Free { .. } | JointKind::Plate { rotation: PlateRotation::Clamped, .. } => {
            Carrier::Turning
        }
        JointKind::Plate { rotation: PlateRotation::Revolute, .. } => {
            let apart = COINCIDENT * length_scale(links);
            if offsets_from_first(links, ends).iter().any(|(d, _)| *d > apart) {
                Carrier::Turning
            } else {
                Carrier::Translating
            }
        }
    }
}

impl Validator<'_> {
    /// `[[springs]]`: each from a link end to another or to a ground `anchor`.
    pub(super) fn springs(
        &self,
        defs: &[SpringLinkDef],
        links: &[LinkSpec],
    ) -> Result<Vec<LinearSpring>, SceneError> {
        let mut out: Vec<LinearSpring> = Vec::new();
        for (i, d) in defs.iter().enumerate() {
            let t = format!("springs[{i}] \"{}\"", d.name);
            if d.name.is_empty() || out.iter().any(|s| s.name == d.name) {
                return Err(self.err(&t, "name", "must be non-empty and unique"));
            }
            let from = self.end_ref(&t, "from", &d.from, links)?;
            let to = match (&d.to, d.anchor) {
                (Some(e), None) => SpringEnd::End(self.end_ref(&t, "to", e, links)?),
                (None, Some(Planar(p))) => SpringEnd::Anchor(self.point(&t, "anchor", p)?),
                _ => {
                    return Err(self.err(
                        &t,
                        "to",
                        "give the other end: to = \"LINK.END\" or anchor = [x, y], one of them",
                    ));
                }
            };
            let start = links[from.link].end_position(from.at_end);
            let other = match to {
                SpringEnd::End(e) => links[e.link].end_position(e.at_end),
                SpringEnd::Anchor(p) => p,
            };
            let assembled = (other - start).norm();
            if assembled < COINCIDENT * length_scale(links).max(1.0) {
                let message = "its ends coincide at assembly: a spring needs a direction (give ends apart)";
                return Err(self.err(&t, "to", message));
            }
            let rest_length = match d.rest_length {
                Some(l) => self.non_negative(&t, "rest_length", l, 1e6, "m")?,
                None => assembled,
            };
            out.push(LinearSpring {
                name: d.name.clone(),
                from,
                to,
                stiffness: self.non_negative(&t, "stiffness", d.stiffness, 1e15, "N/m")?,
                damping: self.non_negative(&t, "damping", d.damping.unwrap_or(0.0), 1e15, "N s/m")?,
                rest_length,
            });
        }
        Ok(out)
    }

    /// The body and spring of a joint of `kind` joining `ends`.
    pub(super) fn lumped(
        &self,
        table: &str,
        kind: &JointKind,
        ends: &[EndRef],
        links: &[LinkSpec],
        def: LumpedDef,
    ) -> Result<(Option<Body>, Option<TorsionSpring>), SceneError> {
        let carrier = carrier(kind, ends, links);
        let body = self.body(table, carrier, &def)?;
        let spring = match def.spring {
            None => None,
            Some(s) => Some(self.spring(table, kind, carrier, ends, s)?),
        };
        Ok((body, spring))
    }

    fn body(&self, table: &str, carrier: Carrier, def: &LumpedDef) -> Result<Option<Body>, SceneError> {
        if def.mass.is_none() && def.inertia.is_none() && def.center_of_mass.is_none() {
            return Ok(None);
        }
        let field = if def.mass.is_some() {
            "mass"
        } else if def.inertia.is_some() {
            "inertia"
        } else {
            "center_of_mass"
        };
        let turns_only = "a slider block and a pin's point move without turning: give a rotating body on \
                          a weld, a plate or a free end";
        match carrier {
            Carrier::Fixed(why) => return Err(self.err(table, field, why)),
            Carrier::Translating if def.inertia.is_some() => {
                return Err(self.err(table, "inertia", turns_only));
            }
            Carrier::Translating if def.center_of_mass.is_some() => {
                return Err(self.err(table, "center_of_mass", turns_only));
            }
            _ => {}
        }
        let mass = self.non_negative(table, "mass", def.mass.unwrap_or(0.0), 1e9, "kg")?;
        let inertia = self.non_negative(table, "inertia", def.inertia.unwrap_or(0.0), 1e9, "kg m^2")?;
        let center_of_mass = match def.center_of_mass {
            None => Vector2::zeros(),
            Some(Planar([x, y])) => Vector2::new(
                self.bounded(table, "center_of_mass[0]", x, 1e6, "m")?,
                self.bounded(table, "center_of_mass[1]", y, 1e6, "m")?,
            ),
        };
        if carrier == Carrier::Hub && mass > 0.0 && center_of_mass == Vector2::zeros() {
            let message = "a mass on the axis of a ground hub is carried by the ground and does nothing: \
                           give its center_of_mass off the axis (an eccentric hub), or leave it out";
            return Err(self.err(table, "mass", message));
        }
        Ok(Some(Body { mass, inertia, center_of_mass }))
    }

    fn spring(
        &self,
        table: &str,
        kind: &JointKind,
        carrier: Carrier,
        ends: &[EndRef],
        s: SpringDef,
    ) -> Result<TorsionSpring, SceneError> {
        let pin = matches!(kind, JointKind::Plate { rotation: PlateRotation::Revolute, .. })
            && carrier == Carrier::Translating;
        match carrier {
            Carrier::Fixed(why) => return Err(self.err(table, "spring", why)),
            Carrier::Hub => {}
            _ if pin && ends.len() == 2 => {}
            _ if pin => {
                let message = format!(
                    "a torsional spring joins the two ends of a pin; this pin has {} ends (split it, or \
                     weld the links that turn together)",
                    ends.len()
                );
                return Err(self.err(table, "spring", message));
            }
            _ => {
                let message = "a torsional spring goes on a pin (between its two ends) or on a ground joint \
                               (between its end and the ground)";
                return Err(self.err(table, "spring", message));
            }
        }
        let stiffness = s
            .stiffness
            .ok_or_else(|| self.err(table, "spring.stiffness", "missing: the spring's stiffness, N m/rad"))?;
        Ok(TorsionSpring {
            stiffness: self.non_negative(table, "spring.stiffness", stiffness, 1e12, "N m/rad")?,
            damping: self.non_negative(
                table,
                "spring.damping",
                s.damping.unwrap_or(0.0),
                1e12,
                "N m s/rad",
            )?,
            rest_angle: self.bounded(
                table,
                "spring.rest_angle",
                s.rest_angle.unwrap_or(0.0),
                100.0,
                "rad",
            )?,
        })
    }

    /// Finite, at least zero and at most `limit`.
    fn non_negative(
        &self,
        table: &str,
        field: &str,
        v: f64,
        limit: f64,
        unit: &str,
    ) -> Result<f64, SceneError> {
        let v = self.bounded(table, field, v, limit, unit)?;
        if v < 0.0 {
            return Err(self.err(table, field, format!("must not be negative, got {v} {unit}")));
        }
        Ok(v)
    }
}
