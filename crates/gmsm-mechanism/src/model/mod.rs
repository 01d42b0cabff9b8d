//! A validated mechanism: links, joints, inputs, probes and analysis settings. Built from a
//! scene file by [`crate::scene`]; the equations its joints imply come from [`crate::joints`].
//!
//! Geometry is in `nalgebra` terms: points of the plane are `Point2`, offsets and directions
//! `Vector2`, so that positions read as `start + L u t̂` rather than as pairs of components.

pub mod analysis;
pub mod joint;
pub mod obstacle;
pub mod path;
pub mod probe;

use nalgebra::{Point2, Vector2};

pub use self::analysis::{
    Analysis, DEFAULT_ENERGY_GUARD, DEFAULT_INTEGRATOR, DEFAULT_NEWMARK, DEFAULT_RHO_INF, DEFAULT_STABILITY,
    DEFAULT_STATIC_SUBINTERVALS, DEFAULT_STEP, DEFAULT_STEP_CUTS, Extrapolation, Integrator, MAX_STEP_CUTS,
    MAX_SUBINTERVALS, Overrides, SHIFTED_MAX_DEFAULT_STEP, SHIFTED_MAX_LAMBDA_STEP,
    SHIFTED_MIN_HIGH_MODE_DAMPING, SHIFTED_STEP_SHARE, STEP_PER_LINK_TIME, STEP_RANGE, SettingError,
    SpaceMarch, Subintervals, Tolerance, rules, step_following_dt,
};
pub use self::joint::{
    Body, EndRef, GroundRotation, JointKind, JointSpec, LinearSpring, Load, PlateRotation, SliderRotation,
    SpringEnd, Stops, TorsionSpring,
};
pub use self::obstacle::{Obstacle, Shape};
pub use self::path::{PathSettings, PathStop};
pub use self::probe::{FrameTurn, Probe, ProbeFrame, ProbePoint, Quantity};
use crate::inputs::Input;
use crate::link::{LinkProps, Lying, PSI, X, Y};
use crate::shape::Unstressed;

/// A link and its initial placement (unstressed, at rest).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkSpec {
    /// Name used in `LINK.start` / `LINK.end`.
    pub name: String,
    /// Position of `u = 0`.
    pub start: Point2<f64>,
    /// Initial tangent angle at `u = 0`, radians.
    pub angle: f64,
    /// Physical properties.
    pub props: LinkProps,
}

impl LinkSpec {
    /// The unstressed geometry ([`crate::shape`]).
    pub fn unstressed(&self) -> Unstressed<'_> {
        Unstressed {
            start: self.start,
            angle: self.angle,
            length: self.props.length,
            curvature: &self.props.curvature,
        }
    }

    /// Initial (unstressed) position of `u`.
    pub fn position(&self, u: f64) -> Point2<f64> {
        self.unstressed().position(u)
    }

    /// Initial (unstressed) tangent angle at `u`, rad.
    pub fn angle_at(&self, u: f64) -> f64 {
        self.unstressed().angle_at(u)
    }

    /// Initial position of the start (`false`) or end (`true`).
    pub fn end_position(&self, at_end: bool) -> Point2<f64> {
        self.position(if at_end { 1.0 } else { 0.0 })
    }

    /// Initial tangent angle at the start (`false`) or end (`true`), rad.
    pub fn end_angle(&self, at_end: bool) -> f64 {
        self.angle_at(if at_end { 1.0 } else { 0.0 })
    }

    /// The unloaded initial state at `u`: the unstressed shape, no internal force.
    pub fn initial_state(&self, u: f64, q: &mut [f64]) {
        q.fill(0.0);
        let p = self.position(u);
        q[PSI] = self.angle_at(u);
        q[X] = p.x;
        q[Y] = p.y;
        if self.props.lying.is_some() {
            // All of it free.
            q[self.props.beam_dim()] = 1.0;
        }
    }
}

/// The longest link: the length scale of coincidence tests.
pub fn length_scale(links: &[LinkSpec]) -> f64 {
    links.iter().map(|l| l.props.length).fold(0.0, f64::max)
}

/// Ends closer than this fraction of [`length_scale`] are coincident.
pub const COINCIDENT: f64 = 1e-9;

/// Where each of `ends` sits at assembly relative to the first: `(distance, global angle)`. A
/// plate keeps these (paper Eq. 9c); point joints need every distance below [`COINCIDENT`].
pub fn offsets_from_first(links: &[LinkSpec], ends: &[EndRef]) -> Vec<(f64, f64)> {
    let position = |e: &EndRef| links[e.link].end_position(e.at_end);
    let p0 = position(&ends[0]);
    ends.iter()
        .map(|e| {
            let d = position(e) - p0;
            (d.x.hypot(d.y), d.y.atan2(d.x))
        })
        .collect()
}

/// A point load sits on a shooting node `j / N` closer than this in `u`.
pub const POINT_LOAD_SNAP: f64 = 1e-9;

/// Whether `n` subintervals have an interior node (not an end: those are the joints') at `u`.
fn interior_node_at(u: f64, n: usize) -> bool {
    let x = u * n as f64;
    (x - x.round()).abs() < POINT_LOAD_SNAP * n as f64 && x.round() >= 1.0 && x.round() <= (n - 1) as f64
}

/// A displacement held during the initial static solve and released at `t = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold {
    /// The held link end.
    pub end: EndRef,
    /// Prescribed x displacement.
    pub dx: Option<f64>,
    /// Prescribed y displacement.
    pub dy: Option<f64>,
    /// At full value all along a load path (not named by `[path] loads`).
    pub fixed: bool,
}

/// A link's rigid-body velocity at `t = 0`, as given (what is not given follows from the
/// joints and the drives, see [`crate::stepping`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialVelocity {
    /// Link index.
    pub link: usize,
    /// Angular velocity, rad/s.
    pub omega: Option<f64>,
    /// Velocity of its start (`u = 0`), m/s.
    pub velocity: Option<Vector2<f64>>,
}

/// A validated mechanism.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Scene name.
    pub name: String,
    /// Scene description.
    pub description: String,
    /// Analysis settings.
    pub analysis: Analysis,
    /// Links.
    pub links: Vec<LinkSpec>,
    /// Joints.
    pub joints: Vec<JointSpec>,
    /// Inputs (time functions), referred to by index.
    pub inputs: Vec<Input>,
    /// Their names in the scene, in the same order.
    pub input_names: Vec<String>,
    /// Probes.
    pub probes: Vec<Probe>,
    /// Initial holds.
    pub holds: Vec<Hold>,
    /// Initial link velocities given.
    pub initial_velocities: Vec<InitialVelocity>,
    /// Linear springs between link ends or to the ground.
    pub springs: Vec<LinearSpring>,
    /// The load path of a static scene (`[path]`), when it names one.
    pub path: Option<PathSettings>,
    /// Rigid obstacles that free link ends touch ([`JointSpec::touches`]).
    pub obstacles: Vec<Obstacle>,
    /// What looked like a unit mistake when the scene was read (`[table] field: what was likely
    /// meant`): warnings, for `gmsm check`, the run summary and Python.
    pub warnings: Vec<String>,
}

impl Model {
    /// Offset of each link's state in the stacked state, and the total dimension last.
    pub fn offsets(&self) -> Vec<usize> {
        let mut o = vec![0];
        for l in &self.links {
            o.push(o.last().unwrap() + l.props.dim());
        }
        o
    }

    /// Stacked state dimension `Σ nᵢ`.
    pub fn state_dim(&self) -> usize {
        self.links.iter().map(|l| l.props.dim()).sum()
    }

    /// The links of groups that no grounding joint (ground or slider) reaches, by union-find
    /// over the links each joint joins: a floating structure.
    pub fn floating_links(&self) -> Vec<&str> {
        fn root(parent: &mut [usize], i: usize) -> usize {
            let mut r = i;
            while parent[r] != r {
                r = parent[r];
            }
            parent[i] = r;
            r
        }
        let mut parent: Vec<usize> = (0..self.links.len()).collect();
        let mut grounded = vec![false; self.links.len()];
        for j in &self.joints {
            let first = j.ends[0].link;
            for e in &j.ends[1..] {
                let (a, b) = (root(&mut parent, first), root(&mut parent, e.link));
                parent[a] = b;
            }
            grounded[first] |= j.kind.is_grounding();
        }
        let mut root_grounded = vec![false; self.links.len()];
        for i in (0..self.links.len()).filter(|&i| grounded[i]) {
            let r = root(&mut parent, i);
            root_grounded[r] = true;
        }
        (0..self.links.len())
            .filter(|&i| !root_grounded[root(&mut parent, i)])
            .map(|i| self.links[i].name.as_str())
            .collect()
    }

    /// Whether any link or spring has viscous damping (its runs then record the energy
    /// dissipated).
    pub fn is_damped(&self) -> bool {
        self.links.iter().any(|l| l.props.damping != [0.0, 0.0])
            || self.joints.iter().any(|j| j.spring.is_some_and(|s| s.damping != 0.0))
            || self.springs.iter().any(|s| s.damping != 0.0)
    }

    /// Whether any joint has stops or a contact.
    pub fn has_unilaterals(&self) -> bool {
        self.joints.iter().any(|j| j.stops.is_some() || j.touches.is_some())
    }

    /// Whether any touching end has friction with its obstacle (its equilibrium then depends
    /// on the loading history).
    pub fn has_friction(&self) -> bool {
        self.joints.iter().any(|j| j.touches.is_some_and(|o| self.obstacles[o].friction > 0.0))
    }

    /// Whether any joint carries a body or a spring (their terms cost nothing otherwise).
    pub fn has_lumped(&self) -> bool {
        !self.springs.is_empty() || self.joints.iter().any(|j| j.body.is_some() || j.spring.is_some())
    }

    /// The index of the link named `name`.
    pub fn link_index(&self, name: &str) -> Option<usize> {
        self.links.iter().position(|l| l.name == name)
    }

    /// Replaces the input named `name` (keeping every joint and probe that refers to it): a
    /// scene's torque or angle given as samples from Python. The error names the inputs there
    /// are.
    pub fn replace_input(&mut self, name: &str, input: Input) -> Result<(), String> {
        let Some(k) = self.input_names.iter().position(|n| n == name) else {
            let known =
                if self.input_names.is_empty() { "none".to_string() } else { self.input_names.join(", ") };
            return Err(format!("scene \"{}\" has no input \"{name}\" (its inputs: {known})", self.name));
        };
        self.inputs[k] = input;
        Ok(())
    }

    /// Whether every point load inside a link sits on a node of `n` subintervals.
    pub fn fits_point_loads(&self, n: usize) -> bool {
        self.links.iter().flat_map(|l| &l.props.point_loads).all(|p| interior_node_at(p.u, n))
    }

    /// The fewest subintervals, at least `n`, that put a node at every point load (a load at
    /// `u = 0.3` needs a multiple of 10), searched up to `max(n, 1000)`. The error names a load
    /// no such `N` fits.
    pub fn subintervals_fitting_loads(&self, n: usize) -> Result<usize, String> {
        let cap = n.max(1000);
        if let Some(k) = (n..=cap).find(|&k| self.fits_point_loads(k)) {
            return Ok(k);
        }
        let fits = |u: f64| (1..=cap).any(|k| interior_node_at(u, k));
        let named = self.links.iter().flat_map(|l| l.props.point_loads.iter().map(move |p| (&l.name, p.u)));
        let (link, u) =
            named.clone().find(|&(_, u)| !fits(u)).or_else(|| named.last()).unwrap_or((&self.name, 0.0));
        Err(format!(
            "the point loads need a shooting node at each of their u (the load at u = {u} on link \"{link}\"), and \
             no N from {n} to {cap} has them all: give u as fractions of small denominator (0.3, 0.25, 0.6666666667)"
        ))
    }

    /// The length of linear spring `s` at assembly.
    pub fn assembled_length(&self, s: &LinearSpring) -> f64 {
        let at = |e: EndRef| self.links[e.link].end_position(e.at_end);
        let other = match s.to {
            SpringEnd::End(e) => at(e),
            SpringEnd::Anchor(p) => p,
        };
        (other - at(s.from)).norm()
    }

    /// The name of a link end, `LINK.start` or `LINK.end`.
    pub fn end_name(&self, e: EndRef) -> String {
        format!("{}.{}", self.links[e.link].name, if e.at_end { "end" } else { "start" })
    }
}

// Which touching ends may lie along their obstacle in statics and load paths
// ([`crate::link::Lying`]): a free end on a flat, frictionless obstacle, at the end of a uniform,
// straight, inextensible elastic link with nothing else attached there. Every other touching
// end keeps its point contact, and `gmsm check` says why.
impl Model {
    /// Why joint `j`'s touching end cannot lie along its obstacle (`Ok`: it can, at the end it
    /// names); `Err` also for a joint that touches nothing.
    pub fn lying_end(&self, j: usize) -> Result<Lying, String> {
        let joint = &self.joints[j];
        let end = joint.ends[0];
        let p = &self.links[end.link].props;
        let (o, free) = match (joint.touches, joint.wraps) {
            (Some(o), _) => (o, true),
            (None, Some(o)) => (o, false),
            _ => return Err("it touches no obstacle".into()),
        };
        let obstacle = &self.obstacles[o];
        let springs = self.springs.iter().any(|s| s.from == end || s.to == SpringEnd::End(end));
        let mut refusal = vec![
            (
                self.analysis.dynamic,
                "contact along a link is static only (a run keeps an end's point contact)",
            ),
            (obstacle.friction > 0.0, "the obstacle has friction (contact along a link is frictionless)"),
            (p.rigid, "the link is rigid"),
            (p.stretch, "the link stretches (axial = true)"),
            (p.taper.is_some(), "the link is tapered"),
            (!p.curvature.is_straight(), "the link is curved"),
            (!p.point_loads.is_empty(), "the link carries point loads"),
            (p.load[0] != p.load[1], "the link's distributed load varies along it"),
            (p.pressure != [0.0; 2], "the link carries a pressure"),
            (springs, "a spring is attached at the end"),
        ];
        let curvature = if free {
            let JointKind::Free { moment, follower, .. } = &joint.kind else {
                return Err("only a free end lies along an obstacle".into());
            };
            // Its other end on the surface too: the whole link would lie, nothing left to bend.
            let other = self.links[end.link].end_position(!end.at_end);
            let on_it = obstacle.shape.gap(other).abs() <= COINCIDENT * length_scale(&self.links).max(1.0);
            refusal.extend([
                (on_it, "the link's other end is on the obstacle too (all of it would lie there)"),
                (
                    !matches!(obstacle.shape, Shape::Line { .. }),
                    "only a line is flat: a free end cannot lie on a circle (its moment is zero, the circle's curvature is not)",
                ),
                (*moment != Load::None || *follower != [0.0; 2], "the end carries a moment or a follower force"),
                (joint.body.is_some(), "the end carries a body"),
            ]);
            0.0
        } else {
            self.wrap_curvature(j, o)
        };
        match refusal.iter().find(|(refused, _)| *refused) {
            Some((_, why)) => Err((*why).into()),
            None => Ok(Lying { at_end: end.at_end, curvature }),
        }
    }

    /// The curvature along the link (towards rising `u`, 1/m) of the surface of obstacle `o`
    /// where joint `j` clamps its link on it: 0 on a line, `±1/R` on a circle, positive where
    /// the circle is on the link's left ([`Self::wrap_side`]).
    fn wrap_curvature(&self, j: usize, o: usize) -> f64 {
        match self.obstacles[o].shape {
            Shape::Circle { radius, .. } => self.wrap_side(j, o) / radius,
            Shape::Line { .. } => 0.0,
        }
    }

    /// On which side of its link, towards rising `u`, obstacle `o` lies where joint `j` clamps
    /// the link on it: `+1` on the left, `−1` on the right.
    pub(crate) fn wrap_side(&self, j: usize, o: usize) -> f64 {
        let end = self.joints[j].ends[0];
        let link = &self.links[end.link];
        let normal = self.obstacles[o].shape.normal(link.end_position(end.at_end));
        let (s, c) = link.end_angle(end.at_end).sin_cos();
        // The outward normal points to the link's right where the obstacle is on its left.
        if normal.dot(&Vector2::new(-s, c)) < 0.0 { 1.0 } else { -1.0 }
    }

    /// Marks every link whose touching end may lie along its obstacle, or that may wrap onto
    /// the one its clamp holds it on ([`Self::lying_end`]); one end per link (a second
    /// touching end of it keeps its point contact). A wrap that cannot be modelled is refused,
    /// with the joint and why: its link would cross the obstacle unseen.
    pub(crate) fn assign_lying(&mut self) -> Result<(), (usize, String)> {
        for j in 0..self.joints.len() {
            let lying = match self.lying_end(j) {
                Ok(lying) => lying,
                Err(why) if self.joints[j].wraps.is_some() => return Err((j, why)),
                Err(_) => continue,
            };
            let props = &mut self.links[self.joints[j].ends[0].link].props;
            match props.lying {
                None => props.lying = Some(lying),
                Some(_) if self.joints[j].wraps.is_some() => {
                    return Err((j, "the link's other end lies along an obstacle already".into()));
                }
                Some(_) => {}
            }
        }
        Ok(())
    }

    /// The model with every end in point contact: what runs, modes and the stability count
    /// analyse (the lying end's free fraction is a state of the static solve only).
    pub fn point_contacts_only(&self) -> std::borrow::Cow<'_, Model> {
        if self.links.iter().all(|l| l.props.lying.is_none()) {
            return std::borrow::Cow::Borrowed(self);
        }
        let mut model = self.clone();
        model.links.iter_mut().for_each(|l| l.props.lying = None);
        std::borrow::Cow::Owned(model)
    }

    /// Whether joint `j`'s end is the lying end of its link: a touching free end that may lie
    /// along its obstacle, or a clamp the link may wrap from.
    pub fn lies(&self, j: usize) -> bool {
        let joint = &self.joints[j];
        let end = joint.ends[0];
        let kind_fits = match joint.kind {
            JointKind::Free { .. } => joint.touches.is_some(),
            JointKind::Ground { .. } => joint.wraps.is_some(),
            _ => false,
        };
        kind_fits && self.links[end.link].props.lying.is_some_and(|l| l.at_end == end.at_end)
    }
}
