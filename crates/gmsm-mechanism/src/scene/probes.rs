//! `[[probes]]` (points of links and what is recorded there), `[[initial.hold]]`
//! (displacements held before `t = 0`) and `[[initial.velocity]]` (link velocities at `t = 0`).

use super::check::Validator;
use super::error::SceneError;
use super::schema::{HoldDef, Planar, PointDef, ProbeDef, VelocityDef};
use crate::model::{
    FrameTurn, GroundRotation, Hold, InitialVelocity, JointKind, JointSpec, LinkSpec, Probe, ProbeFrame,
    ProbePoint, Quantity,
};

impl Validator<'_> {
    pub(super) fn holds(&self, defs: &[HoldDef], links: &[LinkSpec]) -> Result<Vec<Hold>, SceneError> {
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
                Ok(Hold { end, dx, dy, fixed: false })
            })
            .collect()
    }

    pub(super) fn initial_velocities(
        &self,
        defs: &[VelocityDef],
        links: &[LinkSpec],
    ) -> Result<Vec<InitialVelocity>, SceneError> {
        let mut out: Vec<InitialVelocity> = Vec::new();
        for (i, v) in defs.iter().enumerate() {
            let t = format!("initial.velocity[{i}]");
            let link = links
                .iter()
                .position(|l| l.name == v.link)
                .ok_or_else(|| self.err(&t, "link", format!("unknown link \"{}\"", v.link)))?;
            if out.iter().any(|o| o.link == link) {
                return Err(self.err(
                    &t,
                    "link",
                    format!("link \"{}\" has an initial velocity already", v.link),
                ));
            }
            if v.omega.is_none() && v.velocity.is_none() {
                return Err(self.err(&t, "omega", "give omega (rad/s) and/or velocity = [vx, vy] (m/s)"));
            }
            let omega = v.omega.map(|w| self.bounded(&t, "omega", w, 1e6, "rad/s")).transpose()?;
            let velocity = match v.velocity {
                None => None,
                Some(Planar([x, y])) => Some(nalgebra::Vector2::new(
                    self.bounded(&t, "velocity[0]", x, 1e6, "m/s")?,
                    self.bounded(&t, "velocity[1]", y, 1e6, "m/s")?,
                )),
            };
            out.push(InitialVelocity { link, omega, velocity });
        }
        Ok(out)
    }

    pub(super) fn probes(
        &self,
        defs: &[ProbeDef],
        links: &[LinkSpec],
        joints: &[JointSpec],
    ) -> Result<Vec<Probe>, SceneError> {
        let mut out: Vec<Probe> = Vec::new();
        for (i, p) in defs.iter().enumerate() {
            let t = format!("probes[{i}] \"{}\"", p.name);
            self.column_name(&t, &p.name)?;
            if p.name == "energy" || p.name == "t" {
                return Err(self.err(
                    &t,
                    "name",
                    "must not be \"t\" or \"energy\" (the columns of time and energies)",
                ));
            }
            if out.iter().any(|o| o.name == p.name) {
                return Err(self.err(&t, "name", format!("duplicate probe name \"{}\"", p.name)));
            }
            let point = match &p.at {
                PointDef::End(s) => {
                    let e = self.end_ref(&t, "at", s, links)?;
                    ProbePoint { link: e.link, u: e.u() }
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
                Some(name) => Some(self.frame(&t, name, joints, links)?),
            };
            let quantities = self.quantities(&t, p, frame.is_some(), &links[point.link])?;
            out.push(Probe { name: p.name.clone(), point, frame, quantities });
        }
        Ok(out)
    }

    /// The frame of the hub named `name`: a ground joint driven by an angle or a torque, or free
    /// with one end.
    fn frame(
        &self,
        t: &str,
        name: &str,
        joints: &[JointSpec],
        links: &[LinkSpec],
    ) -> Result<ProbeFrame, SceneError> {
        let j = joints
            .iter()
            .find(|j| j.name == name)
            .ok_or_else(|| self.err(t, "frame", format!("unknown joint \"{name}\"")))?;
        let end = j.ends[0];
        let with_end = || FrameTurn::End {
            link: end.link,
            at_end: end.at_end,
            psi0: links[end.link].end_angle(end.at_end),
        };
        let (origin, turn) = match j.kind {
            JointKind::Ground { at, rotation: GroundRotation::Angle(k) } => (at, FrameTurn::Input(k)),
            JointKind::Ground { at, rotation: GroundRotation::Torque(_) } => (at, with_end()),
            JointKind::Ground { at, rotation: GroundRotation::Pinned } if j.ends.len() == 1 => {
                (at, with_end())
            }
            _ => {
                let message = format!(
                    "joint \"{name}\" is not a hub to turn with (a ground joint driven by an angle or a torque, or free with one end)"
                );
                return Err(self.err(t, "frame", message));
            }
        };
        Ok(ProbeFrame { origin, turn })
    }

    /// The quantities of a probe on `link` (default `x`, `y`, `psi`), each checked to apply.
    fn quantities(
        &self,
        t: &str,
        p: &ProbeDef,
        framed: bool,
        link: &LinkSpec,
    ) -> Result<Vec<Quantity>, SceneError> {
        let words: Vec<String> =
            p.quantities.clone().unwrap_or_else(|| vec!["x".into(), "y".into(), "psi".into()]);
        if words.is_empty() {
            return Err(self.err(t, "quantities", "must list at least one quantity"));
        }
        let mut quantities = Vec::new();
        for (k, w) in words.iter().enumerate() {
            let field = format!("quantities[{k}]");
            let q = Quantity::parse(w).ok_or_else(|| {
                self.err(t, &field, format!("unknown quantity \"{w}\" ({})", Quantity::names()))
            })?;
            if q.needs_frame() && !framed {
                return Err(self.err(
                    t,
                    &field,
                    format!(
                        "\"{w}\" needs frame = JOINT (a hub: a ground joint driven by an angle or a torque)"
                    ),
                ));
            }
            if q.needs_fibre() && link.props.fibre.is_none() {
                let message = format!(
                    "\"{w}\" needs the link's outer fibre: a rectangle section, or c (m) with A and I"
                );
                return Err(self.err(t, &field, message));
            }
            if q == Quantity::E && !link.props.stretch {
                return Err(self.err(t, &field, "\"e\" needs a link with axial = true"));
            }
            quantities.push(q);
        }
        Ok(quantities)
    }
}
