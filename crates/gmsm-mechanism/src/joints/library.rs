//! The joint library: each joint kind of a [`Model`] as its equations (paper Table 1 and Eq. 9),
//! the holds of a static start as replaced equations, and the count check that ties them to the
//! unknowns.

use super::constraint::{Constraint, EndSlot};
use super::lumped::{
    Coordinate, Lumped, LumpedBody, LumpedLinearSpring, LumpedSpring, Rotation, SpringForce, SpringPart, Term,
};
use super::lying::LyingEnd;
use super::set::{ContactRow, Equation, Friction, JointSet, Stop, Target};
use crate::link::{DPSI, H, NU, PSI, X, Y, lying_load_parts};
use crate::model::{
    COINCIDENT, EndRef, GroundRotation, Hold, JointKind, Load, Model, PlateRotation, SliderRotation,
    SpringEnd, length_scale, offsets_from_first,
};

/// A joint whose equations do not match its link ends (only reachable for models edited in
/// code: every joint kind of a scene brings its own count).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CountMismatch {
    /// Joint name.
    pub joint: String,
    /// Equations required by its ends.
    pub expected: usize,
    /// Equations it produced.
    pub found: usize,
}

impl CountMismatch {
    /// `over` or `under`.
    pub fn state(&self) -> &'static str {
        if self.found > self.expected { "over" } else { "under" }
    }
}

/// What a load contributes as a right-hand side: scaled by the load factor in continuation.
fn load_target(load: Load) -> Target {
    match load {
        Load::None => Target { is_load: true, ..Default::default() },
        Load::Constant(v) => Target { scale: v, is_load: true, ..Default::default() },
        Load::Input(i) => Target { scale: 1.0, input: Some(i), is_load: true, ..Default::default() },
    }
}

/// Collects the equations of one joint.
struct Builder<'a> {
    model: &'a Model,
    joint: usize,
    /// The joint's ends as the equations see them.
    slots: Vec<EndSlot>,
    /// Its body and spring, if any.
    body: Option<LumpedBody>,
    spring: Option<LumpedSpring>,
    /// The linear springs with an end at this joint: that end and the spring's other end.
    linear: Vec<(LumpedLinearSpring, EndSlot, Option<EndSlot>)>,
    out: Vec<Equation>,
}

impl Builder<'_> {
    fn push(&mut self, constraint: Constraint, target: Target, label: &'static str) {
        self.out.push(Equation {
            constraint,
            target,
            joint: self.joint,
            label,
            terms: Vec::new(),
            stop: None,
            contact: None,
            friction: None,
            lift_off: false,
        });
    }

    /// `q[comp] = value` at one end.
    fn fix(&mut self, end: EndSlot, comp: usize, target: Target, label: &'static str) {
        self.push(Constraint::Component { end, comp, factor: 1.0 }, target, label);
    }

    /// Initial tangent angle at end `k` of the joint.
    fn angle_at(&self, k: usize) -> f64 {
        let end = self.model.joints[self.joint].ends[k];
        self.model.links[end.link].end_angle(end.at_end)
    }

    fn ground(&mut self, at: nalgebra::Point2<f64>, rotation: GroundRotation) {
        for (k, s) in self.slots.clone().into_iter().enumerate() {
            self.fix(s, X, Target::constant(at.x), "x fixed");
            self.fix(s, Y, Target::constant(at.y), "y fixed");
            let psi0 = self.angle_at(k);
            match rotation {
                GroundRotation::Clamped => self.fix(s, PSI, Target::constant(psi0), "angle clamped"),
                // A hub of its own (inertia, a spring to ground), or stops: its moment balance.
                GroundRotation::Pinned if self.body.is_some() || self.spring.is_some() || self.stopped() => {
                    self.push(
                        Constraint::MomentSum { ends: vec![s] },
                        Target::constant(0.0),
                        "moment balance of the hub",
                    )
                }
                GroundRotation::Pinned => self.fix(s, DPSI, Target::constant(0.0), "no moment (pin)"),
                GroundRotation::Angle(i) => {
                    let target = Target {
                        base: psi0,
                        scale: 1.0,
                        input: Some(i),
                        from_start: true,
                        ..Default::default()
                    };
                    self.fix(s, PSI, target, "angle input")
                }
                GroundRotation::Torque(_) if k > 0 => self.push(
                    Constraint::AngleDiff { end: s, reference: self.slots[0] },
                    Target::constant(psi0 - self.angle_at(0)),
                    "angle kept on the hub",
                ),
                GroundRotation::Torque(i) => self.push(
                    Constraint::MomentSum { ends: self.slots.clone() },
                    load_target(Load::Input(i)),
                    "torque input",
                ),
            }
        }
    }

    /// Force balance along x and y of every end: `Σ s (h, ν) = force`.
    fn force_balance(&mut self, force: [Load; 2], labels: [&'static str; 2]) {
        for ((comp, load), label) in [H, NU].into_iter().zip(force).zip(labels) {
            self.push(Constraint::ForceSum { ends: self.slots.clone(), comp }, load_target(load), label);
        }
    }

    fn free(&mut self, force: [Load; 2], moment: Load, follower: [f64; 2]) {
        self.force_balance(force, ["force x", "force y"]);
        if follower != [0.0; 2] {
            let [tangential, normal] = follower;
            let end = self.slots[0];
            for axis in 0..2 {
                let k = self.out.len() - 2 + axis;
                self.out[k].terms.push(Term::Follower { end, axis, tangential, normal });
            }
        }
        self.push(Constraint::MomentSum { ends: self.slots.clone() }, load_target(moment), "moment");
    }

    fn slider(&mut self, kind: &JointKind) {
        let JointKind::Slider { at, axis, rotation, force } = kind else { return };
        let first = self.slots[0];
        self.push(
            Constraint::OnLine { end: first, point: *at, dir: *axis },
            Target::constant(0.0),
            "on the guide",
        );
        self.push(
            Constraint::ForceAlong { end: first, dir: *axis },
            load_target(*force),
            "force along the guide",
        );
        match rotation {
            SliderRotation::Pinned => self.fix(first, DPSI, Target::constant(0.0), "no moment (pin)"),
            SliderRotation::Clamped => {
                self.fix(first, PSI, Target::constant(self.angle_at(0)), "angle clamped")
            }
        }
    }

    /// A rigid plate (a point joint when its ends coincide): offsets kept (Eq. 9c), angles kept
    /// (9e) or every end pinned (9f), force balance (9a) and moment balance about the first end
    /// (9d).
    fn plate(&mut self, rotation: PlateRotation, force: [Load; 2], moment: Load) {
        let geometry = offsets_from_first(&self.model.links, &self.model.joints[self.joint].ends);
        let apart = COINCIDENT * length_scale(&self.model.links);
        // The first end away from the first: it fixes the orientation of a revolute plate.
        let frame = (1..self.slots.len()).find(|&k| geometry[k].0 > apart);
        let first = self.slots[0];
        let psi_ref = self.angle_at(0);
        match (rotation, frame) {
            (PlateRotation::Clamped, _) | (PlateRotation::Revolute, None) => {
                for k in 1..self.slots.len() {
                    let (d, a) = geometry[k];
                    let (d, beta) = if d > apart { (d, a - psi_ref) } else { (0.0, 0.0) };
                    for (axis, label) in [(0, "rigid offset x"), (1, "rigid offset y")] {
                        let c =
                            Constraint::RigidOffset { end: self.slots[k], reference: first, d, beta, axis };
                        self.push(c, Target::constant(0.0), label);
                    }
                }
            }
            (PlateRotation::Revolute, Some(f)) => {
                let c = Constraint::Distance { end: self.slots[f], reference: first, d: geometry[f].0 };
                self.push(c, Target::constant(0.0), "distance kept");
                for k in (1..self.slots.len()).filter(|&k| k != f) {
                    let (d, a) = geometry[k];
                    let (ratio, theta) = (d / geometry[f].0, a - geometry[f].1);
                    for (axis, label) in [(0, "rigid plate x"), (1, "rigid plate y")] {
                        let (end, frame) = (self.slots[k], self.slots[f]);
                        let c = Constraint::RigidFrame { end, reference: first, frame, ratio, theta, axis };
                        self.push(c, Target::constant(0.0), label);
                    }
                }
            }
        }
        match rotation {
            PlateRotation::Clamped => {
                for k in 1..self.slots.len() {
                    let c = Constraint::AngleDiff { end: self.slots[k], reference: first };
                    self.push(c, Target::constant(self.angle_at(k) - psi_ref), "angle kept");
                }
            }
            PlateRotation::Revolute => {
                for s in self.slots.clone() {
                    self.fix(s, DPSI, Target::constant(0.0), "no moment (pin)");
                }
            }
        }
        self.force_balance(force, ["force balance x", "force balance y"]);
        // A point pin has no moment equation: with every ψ' = 0 it would read 0 = 0.
        if rotation == PlateRotation::Clamped || frame.is_some() {
            self.push(
                Constraint::MomentSum { ends: self.slots.clone() },
                load_target(moment),
                "moment balance",
            );
        }
    }

    /// The terms of the joint's body and spring (module docs of [`super::lumped`]): inertia and
    /// weight in the force and moment balances, the spring's moment in the moment balance of a
    /// hub or in the moment conditions of a pin's two ends.
    fn lumped_terms(&mut self) {
        let gravity = self.model.analysis.gravity;
        let (body, spring) = (self.body, self.spring);
        let linear = self.linear.clone();
        // A spring at the moment balance's reference point has no arm there: it is left out.
        let spring_force = |part: SpringPart| {
            let at_reference = move |at: &EndSlot| matches!(part, SpringPart::Moment(r) if r == *at);
            linear.iter().filter(move |(_, at, _)| !at_reference(at)).map(move |(sp, at, other)| {
                Term::LinearSpring(SpringForce {
                    coord: sp.coord,
                    stiffness: sp.stiffness,
                    damping: sp.damping,
                    rest: sp.rest,
                    at: *at,
                    other: *other,
                    anchor: sp.anchor,
                    part,
                })
            })
        };
        for e in &mut self.out {
            match &mut e.constraint {
                Constraint::ForceSum { comp, .. } => {
                    e.terms.extend(spring_force(SpringPart::Force(if *comp == H { 0 } else { 1 })));
                    let Some(b) = body else { continue };
                    let (coord, axis) = if *comp == H { (b.x, 0) } else { (b.y, 1) };
                    e.terms.push(Term::Acceleration { coord, coef: b.mass });
                    e.target.base += b.mass * gravity[axis];
                }
                Constraint::ForceAlong { dir, .. } => {
                    e.terms.extend(spring_force(SpringPart::Along(dir.into_inner())));
                    let Some(b) = body else { continue };
                    e.terms.push(Term::Acceleration { coord: b.x, coef: b.mass * dir.x });
                    e.terms.push(Term::Acceleration { coord: b.y, coef: b.mass * dir.y });
                    e.target.base += b.mass * (gravity[0] * dir.x + gravity[1] * dir.y);
                }
                Constraint::MomentSum { ends } => {
                    let reference = ends[0];
                    e.terms.extend(spring_force(SpringPart::Moment(reference)));
                    if let Some(b) = body {
                        if let Some(angle) = b.angle {
                            e.terms.push(Term::Acceleration { coord: angle, coef: b.inertia });
                        }
                        let reference = ends[0];
                        e.terms.push(Term::BodyMoment { x: b.x, y: b.y, reference, mass: b.mass, gravity });
                    }
                    if let Some(sp) = spring {
                        e.terms.extend(spring_terms(&sp, 1.0));
                    }
                }
                // A pin's two ends: `+M` on the second, `−M` on the first.
                Constraint::Component { end, comp: DPSI, factor } if spring.is_some() => {
                    let sp = spring.unwrap();
                    let sign = if *end == self.slots[0] { -1.0 } else { 1.0 };
                    *factor = end.sign() * end.moment_factor;
                    e.terms.extend(spring_terms(&sp, sign));
                }
                _ => {}
            }
        }
    }

    /// Whether the joint has stops.
    fn stopped(&self) -> bool {
        self.model.joints[self.joint].stops.is_some()
    }

    /// The joint's stops on the balance of its free coordinate ([`Stop`]): a free ground
    /// joint's moment balance of each end against its angle, a slider's force along the guide
    /// against its travel, a pin's second end's moment against its rotation from the first
    /// (the first end's moment condition then becomes the pin's moment balance, the stop's
    /// moment acting on both ends). The scene admits stops on these kinds only.
    fn stops(&mut self) {
        let Some(stops) = self.model.joints[self.joint].stops else { return };
        let angle = |s: &EndSlot| self.model.links[s.link].end_angle(s.at_end);
        let moment_unit = |s: &EndSlot| s.ei / s.length;
        let limit = |at_assembly: f64, gap: Constraint, compliance: f64| Stop {
            gap,
            assembly: at_assembly,
            lower: at_assembly + stops.lower,
            upper: at_assembly + stops.upper,
            compliance,
            held: None,
            restitution: self.model.joints[self.joint].restitution,
        };
        match &self.model.joints[self.joint].kind {
            JointKind::Ground { .. } => {
                for e in &mut self.out {
                    if let Constraint::MomentSum { ends } = &e.constraint {
                        let s = ends[0];
                        let gap = Constraint::Component { end: s, comp: PSI, factor: 1.0 };
                        e.stop = Some(limit(angle(&s), gap, 1.0 / moment_unit(&s)));
                    }
                }
            }
            JointKind::Slider { at, axis, .. } => {
                let s = self.slots[0];
                let p0 = self.model.links[s.link].end_position(s.at_end);
                let travel = (p0 - at).dot(axis);
                let force_unit = s.ei / (s.length * s.length);
                for e in &mut self.out {
                    if matches!(e.constraint, Constraint::ForceAlong { .. }) {
                        let gap = Constraint::Along { end: s, point: *at, dir: *axis };
                        e.stop = Some(limit(travel, gap, s.length / force_unit));
                    }
                }
            }
            JointKind::Plate { .. } => {
                let (first, second) = (self.slots[0], self.slots[1]);
                let is_moment_of = |e: &Equation, s: &EndSlot| matches!(&e.constraint, Constraint::Component { end, comp: DPSI, .. } if end == s);
                for e in &mut self.out {
                    if is_moment_of(e, &first) {
                        // The pin's moment balance: the spring's and the stop's moments cancel.
                        e.constraint = Constraint::MomentSum { ends: vec![first, second] };
                        e.terms.clear();
                        e.label = "moment balance of the pin";
                    } else if is_moment_of(e, &second) {
                        e.constraint = Constraint::Component {
                            end: second,
                            comp: DPSI,
                            factor: second.sign() * second.moment_factor,
                        };
                        let gap = Constraint::AngleDiff { end: second, reference: first };
                        e.stop = Some(limit(angle(&second) - angle(&first), gap, 1.0 / moment_unit(&second)));
                    }
                }
            }
            JointKind::Free { .. } => {}
        }
    }

    /// A free end that touches an obstacle: its force balances along x and y turned to the
    /// surface's tangent (unloaded where frictionless, else Coulomb's [`Friction`], anchored
    /// where the end is assembled) and normal, the normal force the reaction of a stop on the
    /// gap, which may only push the end away ([`ContactRow`]).
    fn contact(&mut self) {
        let Some(o) = self.model.joints[self.joint].touches else { return };
        let obstacle = &self.model.obstacles[o];
        let (end, base, mu) = (self.slots[0], obstacle.shape, obstacle.friction);
        let (shift, fixed) = (obstacle.shift, obstacle.fixed);
        // Where the obstacle is before any load (moved already when a path keeps its move).
        let offset = obstacle.offset(0.0);
        let shape = base.moved(offset);
        let assembled = self.model.links[end.link].end_position(end.at_end) - offset;
        let force_unit = end.ei / (end.length * end.length);
        let lying = self.model.lies(self.joint).then(|| {
            let p = &self.model.links[end.link].props;
            let [weight, load] = lying_load_parts(p);
            LyingEnd { sigma: p.beam_dim(), weight: weight.into(), load: load.into(), fixed: p.fixed }
        });
        let mut normal_row = None;
        for (k, e) in self.out.iter_mut().enumerate() {
            let Constraint::ForceSum { comp, .. } = e.constraint else { continue };
            let normal = comp == NU;
            let lying = lying.clone();
            e.contact = Some(ContactRow { end, shape, normal, base, shift, fixed, offset, lying });
            if normal {
                normal_row = Some(k);
                e.label = "contact: gap and normal force";
                let gap = Constraint::Gap { end, shape };
                let compliance = end.length / force_unit;
                e.stop = Some(Stop {
                    gap,
                    assembly: 0.0,
                    lower: 0.0,
                    upper: f64::INFINITY,
                    compliance,
                    held: None,
                    restitution: self.model.joints[self.joint].restitution,
                });
            } else if mu > 0.0 {
                e.label = "contact: friction";
                e.friction = Some(Friction {
                    mu,
                    anchor: assembled,
                    touched: assembled,
                    compliance: end.length / force_unit,
                    held: None,
                });
            } else {
                e.label = "contact: no tangential force";
            }
        }
        if let (Some(l), Some(k)) = (&lying, normal_row) {
            let sigma = Constraint::Component { end, comp: l.sigma, factor: 1.0 };
            let row = Equation {
                constraint: sigma.clone(),
                target: Target::constant(0.0),
                joint: self.joint,
                label: "contact: where the link lifts off",
                terms: Vec::new(),
                stop: Some(free_fraction_stop(sigma)),
                contact: None,
                friction: None,
                lift_off: true,
            };
            self.out.insert(k + 1, row);
        }
    }

    /// A clamp its link may wrap from onto the obstacle it sits on (`wraps`, joints/lying.rs):
    /// its position and angle conditions hold the lift-off on the surface at the arc the
    /// lying part covers from the clamp, and a stop on the free fraction at 1 whose balance is
    /// how much faster the link turns towards the obstacle there than the surface: closed
    /// (nothing wraps) while it turns less, open with the surface's curvature at the lift-off.
    fn wrap(&mut self) {
        let (Some(o), true) = (self.model.joints[self.joint].wraps, self.model.lies(self.joint)) else {
            return;
        };
        let end = self.slots[0];
        let link = &self.model.links[end.link];
        let (origin, angle) = (link.end_position(end.at_end), link.end_angle(end.at_end));
        let (curvature, sigma) = (link.props.lying.map_or(0.0, |l| l.curvature), link.props.beam_dim());
        for e in &mut self.out {
            let Constraint::Component { comp, .. } = e.constraint else { continue };
            let label = match comp {
                X => "wrap: x on the obstacle",
                Y => "wrap: y on the obstacle",
                PSI => "wrap: angle along it",
                _ => continue,
            };
            e.constraint = Constraint::Wrapped { end, comp, origin, angle, curvature, sigma };
            (e.target, e.label) = (Target::constant(0.0), label);
        }
        let side = self.model.wrap_side(self.joint, o);
        let gap = Constraint::Component { end, comp: sigma, factor: 1.0 };
        self.push(
            Constraint::CurvatureExcess { end, curvature, side },
            Target::constant(0.0),
            "wrap: where the link leaves the obstacle",
        );
        self.out.last_mut().expect("just pushed").stop = Some(free_fraction_stop(gap));
    }

    /// With axial stretch, every link also gets `e(0) = 0` at its start and the axial force
    /// condition at its end.
    fn axial(&mut self) {
        for s in self.slots.clone() {
            if self.model.links[s.link].props.stretch {
                if s.at_end {
                    self.push(Constraint::AxialEnd { end: s }, Target::constant(0.0), "axial force");
                } else {
                    self.push(Constraint::AxialStart { end: s }, Target::constant(0.0), "e(0) = 0");
                }
            }
        }
    }
}

/// The stop on a lying link's free fraction `σ` (the state `sigma` reads) at 1: nothing lies
/// while it is closed.
fn free_fraction_stop(sigma: Constraint) -> Stop {
    Stop { gap: sigma, assembly: 1.0, lower: 0.0, upper: 1.0, compliance: 1.0, held: None, restitution: 0.0 }
}

/// A spring's moment `sign · (k (Δψ − Δψ₀) + c Δψ̇)`.
fn spring_terms(sp: &LumpedSpring, sign: f64) -> Vec<Term> {
    let mut terms = vec![Term::Displacement { coord: sp.coord, coef: sign * sp.stiffness, rest: sp.rest }];
    if sp.damping != 0.0 {
        terms.push(Term::Velocity { coord: sp.coord, coef: sign * sp.damping });
    }
    terms
}

/// How the body at joint `j` turns (see [`Rotation`]).
fn body_rotation(model: &Model, j: usize, slots: &[EndSlot]) -> Rotation {
    let joint = &model.joints[j];
    let end_rotation =
        || Rotation::End { end: slots[0], psi0: model.links[slots[0].link].end_angle(slots[0].at_end) };
    match &joint.kind {
        JointKind::Ground { .. } | JointKind::Free { .. } => end_rotation(),
        JointKind::Plate { rotation: PlateRotation::Clamped, .. } => end_rotation(),
        JointKind::Slider { .. } => Rotation::Fixed,
        JointKind::Plate { rotation: PlateRotation::Revolute, .. } => {
            let geometry = offsets_from_first(&model.links, &joint.ends);
            let apart = COINCIDENT * length_scale(&model.links);
            match (1..slots.len()).find(|&k| geometry[k].0 > apart) {
                Some(f) => Rotation::Frame { reference: slots[0], frame: slots[f], angle0: geometry[f].1 },
                None => Rotation::Fixed,
            }
        }
    }
}

impl Lumped {
    /// The bodies and springs of `model`'s joints with their coordinates.
    pub fn of(model: &Model) -> Self {
        let mut lumped = Lumped::default();
        if !model.has_lumped() {
            return lumped;
        }
        let offsets = model.offsets();
        for (k, s) in model.springs.iter().enumerate() {
            let a = slot(model, s.from, &offsets);
            let (b, anchor) = match s.to {
                SpringEnd::End(e) => (Some(slot(model, e, &offsets)), nalgebra::Point2::origin()),
                SpringEnd::Anchor(p) => (None, p),
            };
            let coord = lumped.add(Coordinate::Length { a, b, anchor });
            lumped.linear.push(LumpedLinearSpring {
                spring: k,
                ends: (a, b),
                anchor,
                stiffness: s.stiffness,
                damping: s.damping,
                rest: s.rest_length,
                coord,
            });
        }
        for (j, joint) in model.joints.iter().enumerate() {
            let slots: Vec<EndSlot> = joint.ends.iter().map(|&e| slot(model, e, &offsets)).collect();
            if let Some(b) = joint.body {
                let rotation = body_rotation(model, j, &slots);
                let point = |axis| Coordinate::Point {
                    reference: slots[0],
                    rotation,
                    offset: b.center_of_mass,
                    axis,
                };
                let (x, y) = (lumped.add(point(0)), lumped.add(point(1)));
                let angle = (rotation != Rotation::Fixed).then(|| lumped.add(Coordinate::Angle(rotation)));
                lumped.bodies.push(LumpedBody { joint: j, mass: b.mass, inertia: b.inertia, x, y, angle });
            }
            if let Some(sp) = joint.spring {
                let angle = |s: &EndSlot| model.links[s.link].end_angle(s.at_end);
                let (end, reference) = match slots.len() {
                    1 => (slots[0], None),
                    _ => (slots[1], Some(slots[0])),
                };
                let at_assembly = angle(&end) - reference.map_or(0.0, |r| angle(&r));
                let coord = lumped.add(Coordinate::Relative { end, reference, at_assembly });
                lumped.springs.push(LumpedSpring {
                    joint: j,
                    stiffness: sp.stiffness,
                    damping: sp.damping,
                    rest: sp.rest_angle,
                    coord,
                });
            }
        }
        lumped
    }
}

/// One link end as the equations see it.
fn slot(model: &Model, e: EndRef, offsets: &[usize]) -> EndSlot {
    let p = &model.links[e.link].props;
    EndSlot {
        link: e.link,
        at_end: e.at_end,
        offset: offsets[e.link],
        length: p.length,
        ei: p.ei,
        moment_factor: p.moment_factor(),
        rigid: p.rigid,
        ea: p.ea,
        rho_a: p.rho_a,
    }
}

/// The equations joint `j` contributes (paper Table 1 and Eq. 9; the sign convention is in
/// [`super::constraint`]).
pub fn joint_equations(model: &Model, j: usize) -> Vec<Equation> {
    joint_equations_with(model, j, &Lumped::of(model))
}

/// [`joint_equations`] with the model's lumped elements built already.
fn joint_equations_with(model: &Model, j: usize, lumped: &Lumped) -> Vec<Equation> {
    let offsets = model.offsets();
    let joint = &model.joints[j];
    let slots = joint.ends.iter().map(|&e| slot(model, e, &offsets)).collect();
    let (body, spring) = (lumped.body_at(j).copied(), lumped.spring_at(j).copied());
    let linear = lumped
        .linear
        .iter()
        .flat_map(|sp| {
            let (a, b) = sp.ends;
            let here = |e: &EndSlot| joint.ends.iter().any(|r| r.link == e.link && r.at_end == e.at_end);
            let from_a = here(&a).then_some((*sp, a, b));
            let from_b = b.filter(|b| here(b)).map(|b| (*sp, b, Some(a)));
            from_a.into_iter().chain(from_b)
        })
        .collect();
    let mut b = Builder { model, joint: j, slots, body, spring, linear, out: Vec::new() };
    match &joint.kind {
        JointKind::Ground { at, rotation } => b.ground(*at, *rotation),
        JointKind::Free { force, moment, follower } => b.free(*force, *moment, *follower),
        kind @ JointKind::Slider { .. } => b.slider(kind),
        JointKind::Plate { rotation, force, moment } => b.plate(*rotation, *force, *moment),
    }
    b.lumped_terms();
    b.stops();
    b.contact();
    b.wrap();
    b.axial();
    b.out
}

impl JointSet {
    /// All joint equations of `model`.
    pub fn of(model: &Model) -> Self {
        let lumped = Lumped::of(model);
        let eqs = (0..model.joints.len())
            .flat_map(|j| {
                let mut equations = joint_equations_with(model, j, &lumped);
                equations.iter_mut().for_each(|e| e.target.fixed = model.joints[j].fixed_load);
                equations
            })
            .collect();
        JointSet::new(model.state_dim(), eqs, lumped).with_point_loads(model)
    }

    /// The joint set with the initial holds in force, each held displacement by the joint at
    /// that end: a free or point joint's force balance in that direction becomes the held
    /// position; a slider's end moves along its guide, its force along the guide becoming the
    /// held position; a ground joint's support moves (static scenes only: a dynamic run
    /// releases its holds at `t = 0`, which a support cannot follow), every end with it. An
    /// error says why a hold does not fit its joint.
    pub fn held(model: &Model) -> Result<Self, String> {
        let mut set = Self::of(model);
        for h in &model.holds {
            let j = model
                .joints
                .iter()
                .position(|j| j.ends.contains(&h.end))
                .ok_or_else(|| "held end is not attached to a joint".to_string())?;
            match &model.joints[j].kind {
                JointKind::Slider { axis, .. } => hold_slider(&mut set, model, h, j, *axis)?,
                JointKind::Ground { .. } => hold_support(&mut set, model, h, j)?,
                _ => hold_balance(&mut set, model, h, j)?,
            }
        }
        Ok(set)
    }
}

/// A held displacement's target: from `base`, `delta` at unit load factor (it ramps with the
/// loads, and a load path scales it).
fn held_target(base: f64, delta: f64, h: &Hold) -> Target {
    Target { base, scale: delta, input: None, from_start: false, is_load: true, fixed: h.fixed }
}

/// Holds `h` on joint `j`'s end by replacing its force balance along each held direction.
fn hold_balance(set: &mut JointSet, model: &Model, h: &Hold, j: usize) -> Result<(), String> {
    if let Some(o) = model.joints[j].touches {
        return Err(format!(
            "joint \"{}\" touches obstacle \"{}\": a held end's position is prescribed, so the contact \
             would not act; hold another point, or drop touches",
            model.joints[j].name, model.obstacles[o].name
        ));
    }
    let offsets = model.offsets();
    let p0 = model.links[h.end.link].end_position(h.end.at_end);
    for (delta, comp, pos, label) in [(h.dx, H, X, "held x"), (h.dy, NU, Y, "held y")] {
        let Some(delta) = delta else { continue };
        let is_balance = |e: &Equation| {
            e.joint == j && matches!(&e.constraint, Constraint::ForceSum { comp: c, .. } if *c == comp)
        };
        let k = set.equations().iter().position(is_balance).ok_or_else(|| {
            format!(
                "joint \"{}\" has no force balance along {} to replace with a held displacement",
                model.joints[j].name,
                if comp == H { "x" } else { "y" }
            )
        })?;
        let base = if comp == H { p0.x } else { p0.y };
        let held = Constraint::Component { end: slot(model, h.end, &offsets), comp: pos, factor: 1.0 };
        set.set_target(k, held_target(base, delta, h), held, label);
    }
    Ok(())
}

/// Holds a slider's end `h` along its guide `axis`: the force along the guide becomes the held
/// coordinate (x, or y on a guide nearer the vertical; the end stays on the guide). A
/// displacement across the guide is an error.
fn hold_slider(
    set: &mut JointSet,
    model: &Model,
    h: &Hold,
    j: usize,
    dir: nalgebra::Unit<nalgebra::Vector2<f64>>,
) -> Result<(), String> {
    let name = &model.joints[j].name;
    if model.joints[j].stops.is_some() {
        return Err(format!(
            "the end of slider \"{name}\" is held, which prescribes its travel: its stops would not act; \
             remove them, or hold a point the slider's link carries"
        ));
    }
    let (dx, dy) = (h.dx.unwrap_or(0.0), h.dy.unwrap_or(0.0));
    let across = (dx * dir.y - dy * dir.x).abs();
    if across > 1e-9 * dx.hypot(dy) {
        return Err(format!(
            "the end of slider \"{name}\" moves along its guide, axis [{}, {}]: hold a displacement along \
             it (given dx = {dx}, dy = {dy})",
            dir.x, dir.y
        ));
    }
    let offsets = model.offsets();
    let p0 = model.links[h.end.link].end_position(h.end.at_end);
    let (comp, base, delta, label) =
        if dir.x.abs() >= dir.y.abs() { (X, p0.x, dx, "held x") } else { (Y, p0.y, dy, "held y") };
    let is_along = |e: &Equation| e.joint == j && matches!(&e.constraint, Constraint::ForceAlong { .. });
    let k = set.equations().iter().position(is_along).expect("a slider balances the force along its guide");
    let held = Constraint::Component { end: slot(model, h.end, &offsets), comp, factor: 1.0 };
    set.set_target(k, held_target(base, delta, h), held, label);
    Ok(())
}

/// Moves ground joint `j`'s support by the hold `h` (a support settlement): every end's fixed
/// position shifts with it.
fn hold_support(set: &mut JointSet, model: &Model, h: &Hold, j: usize) -> Result<(), String> {
    if model.analysis.dynamic {
        return Err(format!(
            "joint \"{}\" is a ground joint: holding it moves its support, which a dynamic run cannot \
             release at t = 0; hold it in a static scene, or hold a free end",
            model.joints[j].name
        ));
    }
    for (delta, comp) in [(h.dx, X), (h.dy, Y)] {
        let Some(delta) = delta else { continue };
        let fixed: Vec<usize> = (0..set.equations().len())
            .filter(|&k| {
                let e = &set.equations()[k];
                e.joint == j && matches!(&e.constraint, Constraint::Component { comp: c, .. } if *c == comp)
            })
            .collect();
        for k in fixed {
            let e = &set.equations()[k];
            let (constraint, base, label) = (e.constraint.clone(), e.target.base, e.label);
            set.set_target(k, held_target(base, delta, h), constraint, label);
        }
    }
    Ok(())
}

/// Checks that every joint contributes as many equations as its link ends need (3 per end, 4
/// with axial stretch), so that the total is `Σ nᵢ`; names the first joint that is over- or
/// under-constrained. Scenes are checked on load; call this after editing a model in code.
pub fn check_equation_counts(model: &Model) -> Result<(), CountMismatch> {
    for (j, joint) in model.joints.iter().enumerate() {
        let found = joint_equations(model, j).len();
        let expected = joint.ends.iter().map(|e| if model.links[e.link].props.stretch { 4 } else { 3 }).sum();
        if found != expected {
            return Err(CountMismatch { joint: joint.name.clone(), expected, found });
        }
    }
    Ok(())
}

/// Whether a constraint fixes a motion (a position or an angle) rather than balancing a load.
pub fn is_kinematic(c: &Constraint) -> bool {
    match c {
        Constraint::Component { comp, .. } => [X, Y, PSI].contains(comp),
        Constraint::Wrapped { .. }
        | Constraint::OnLine { .. }
        | Constraint::AngleDiff { .. }
        | Constraint::RigidOffset { .. }
        | Constraint::Distance { .. }
        | Constraint::RigidFrame { .. } => true,
        _ => false,
    }
}

/// The free motions of the mechanism taken as rigid links: 3 per link, less every position and
/// angle condition among `set`'s equations (balances and moment-free ends fix no motion). A
/// positive count is a mechanism: statics then finds an equilibrium only where a load's
/// stiffness holds each motion (a pendulum hanging down), and a free motion left unheld makes
/// the static Jacobian singular.
pub fn rigid_mobility(model: &Model, set: &JointSet) -> i64 {
    let kinematic = set.equations().iter().filter(|e| is_kinematic(&e.constraint)).count();
    3 * model.links.len() as i64 - kinematic as i64
}

/// The joints through which a mechanism moves relative to ground: ground joints that leave the
/// rotation free (a pin, a torque hub) and sliders.
pub fn moving_joints(model: &Model) -> Vec<String> {
    model
        .joints
        .iter()
        .filter_map(|j| {
            let how = match &j.kind {
                JointKind::Ground { rotation: GroundRotation::Pinned, .. } => "ground, free rotation",
                JointKind::Ground { rotation: GroundRotation::Torque(_), .. } => "ground, torque hub",
                JointKind::Slider { .. } => "slider",
                _ => return None,
            };
            Some(format!("\"{}\" ({how})", j.name))
        })
        .collect()
}
