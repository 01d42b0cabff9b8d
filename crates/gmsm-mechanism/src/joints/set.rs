//! All joint equations of a mechanism as one [`BoundaryConditions`] for the stacked link
//! states, with right-hand sides that follow the inputs in time.

use gmsm_core::BoundaryConditions;
use nalgebra::{Point2, Vector2};

use super::constraint::{Constraint, EndSlot, columns_of, end_position, eval_constraint, get, scale_of};
use super::lumped::{Coordinate, Lumped, SpringPart, Term};
use super::lying::{LyingEnd, lift_off_balance};
use crate::inputs::Input;
use crate::integrator::{Field, StepCoefficients};
use crate::link::{DE, LinkProps, PSI, X, Y};
use crate::model::{Model, POINT_LOAD_SNAP, Shape};

/// What the right-hand side of an equation follows in time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Target {
    /// Constant part.
    pub base: f64,
    /// Multiplier of the driven part.
    pub scale: f64,
    /// Input driving it (`None`: the driven part is the constant 1).
    pub input: Option<usize>,
    /// Subtract the input's value at `t = 0` (angles measured from the assembly).
    pub from_start: bool,
    /// Scaled by the load factor in a continuation solve.
    pub is_load: bool,
    /// A load that a load path keeps at full value (not named by `[path] loads`).
    pub fixed: bool,
}

impl Target {
    /// A constant target.
    pub fn constant(base: f64) -> Self {
        Self { base, ..Default::default() }
    }
}

/// One equation of the mechanism with its origin for messages.
#[derive(Debug, Clone, PartialEq)]
pub struct Equation {
    /// The shape.
    pub constraint: Constraint,
    /// Its time-dependent right-hand side.
    pub target: Target,
    /// Index of the joint that contributed it.
    pub joint: usize,
    /// What it states, for messages (`"x fixed"`, `"force balance x"`, …).
    pub label: &'static str,
    /// What lumped bodies and springs add to its left-hand side (mostly none).
    pub terms: Vec<Term>,
    /// Stops on the coordinate this balance lets move (a free pin's angle, a slider's travel,
    /// a touching end's gap).
    pub stop: Option<Stop>,
    /// A touching end's force balance turned to the obstacle's frame.
    pub contact: Option<ContactRow>,
    /// Coulomb friction on a touching end's tangential balance (its partner, the next
    /// equation, the normal force).
    pub friction: Option<Friction>,
    /// The free fraction's stop of a lying end (joints/lying.rs), the equation after its
    /// contact's normal row: its balance is the angle at which the free part meets the surface.
    pub lift_off: bool,
}

/// One of the two force balances of a free end that touches an obstacle, turned to the
/// surface's frame at the end: the balance along x (this equation, `normal = false`; its
/// partner, the balance along y, next) becomes the balance along the tangent, which a
/// frictionless contact leaves unloaded; the balance along y (`normal = true`, its partner
/// before it) becomes the normal force, the reaction of the gap's stop ([`Stop`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactRow {
    /// The touching end.
    pub end: EndSlot,
    /// The obstacle where it is now ([`JointSet::set_time`] moves it).
    pub shape: Shape,
    /// The normal row (else the tangential one).
    pub normal: bool,
    /// The obstacle as the scene places it.
    pub base: Shape,
    /// Its move at full load ([`crate::model::Obstacle`]).
    pub shift: Vector2<f64>,
    /// Whether a load path keeps the move at full value.
    pub fixed: bool,
    /// Its displacement now: a friction's anchor is held in the obstacle's frame.
    pub offset: Vector2<f64>,
    /// The end may lie along the obstacle: its balances carry the lying part's load.
    pub lying: Option<LyingEnd>,
}

/// A stop or a friction's values at a solution ([`JointSet::unilaterals`]): what decides its
/// side and locates its switches along a load path.
#[derive(Debug, Clone, Copy)]
pub struct Unilateral {
    /// Its equation.
    pub equation: usize,
    /// A stop's coordinate; a friction's slide from its anchor, m.
    pub g: f64,
    /// The force (or moment) it exerts: a stop's reaction, a friction's tangential force.
    pub r: f64,
    /// A friction's `μ N` (0 for a stop).
    pub bound: f64,
}

/// Stops on a coordinate `g` (`gap`) that a balance equation leaves free: the equation's
/// residual `r` (its left-hand side less its load: the force or moment the joint lacks) is the
/// stop's reaction, which may push only away from the limit it is at. The complementarity
/// `lower ≤ g ≤ upper`, `r ≥ 0` at `lower`, `r ≤ 0` at `upper`, `r = 0` between, is the one
/// equation `g − clamp(g − c r, lower, upper) = 0` (its natural residual, semismooth: Newton
/// converges on it as on the balance or the fixed coordinate it becomes), divided by `c` to keep
/// the balance's unit. `c` (the equation's coordinate unit over its force unit) weighs the two
/// alike; any positive value gives the same solution.
#[derive(Debug, Clone, PartialEq)]
pub struct Stop {
    /// The limited coordinate.
    pub gap: Constraint,
    /// Its value at assembly, from which the scene gives the limits.
    pub assembly: f64,
    /// Its limits (absolute: the value at assembly added).
    pub lower: f64,
    /// .
    pub upper: f64,
    /// `c`, coordinate per force.
    pub compliance: f64,
    /// Where the coordinate is held regardless of the complementarity: at a limit (a trial of
    /// which stops are closed), or open (its balance alone, one side of a path's switch point);
    /// [`JointSet::hold_stops`]. `None` for the complementarity.
    pub held: Option<Side>,
    /// Newton's coefficient of restitution of its impacts in a run (the joint's).
    pub restitution: f64,
}

/// Where a stop leaves its coordinate (free between its limits, or resting on one of them), or
/// how a frictional contact holds its end (stuck, or sliding one way or the other).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Side {
    /// Between the limits, the balance holding.
    Open,
    /// At the lower limit.
    Lower,
    /// At the upper limit.
    Upper,
    /// Stuck where it stuck (its anchor), the tangential force within `μ N`.
    Stick,
    /// Sliding along the surface's tangent, the friction force `−μ N` (free while apart).
    SlipForward,
    /// Sliding against it, the friction force `+μ N`.
    SlipBackward,
}

/// Coulomb friction at a touching end, rate-independent: the end sticks at its anchor while the
/// tangential force `r` the contact must supply stays within `μ N`, and slides with `r = ∓μ N`
/// otherwise. Without a held side it is one step of the incremental law from the anchor, the
/// natural residual `r − clamp(r − s/c, −μ N, μ N)` (`s` the slide from the anchor), which is
/// also free (`r = 0`) where the end is apart (`N = 0`). Along a load path the sides are held and
/// switched where the force reaches `μ N` (stick to slip) or the slide turns back (slip to
/// stick, the anchor moving to where it turned), so the history is followed exactly.
#[derive(Debug, Clone, PartialEq)]
pub struct Friction {
    /// Coulomb's coefficient.
    pub mu: f64,
    /// Where the end sticks (or would, from the start; on a held path, where it stuck last),
    /// in the obstacle's frame (as the scene places it).
    pub anchor: Point2<f64>,
    /// Where it touched the obstacle last (the slip's origin), m, in the obstacle's frame.
    pub touched: Point2<f64>,
    /// `c`, slide per force (as a stop's).
    pub compliance: f64,
    /// The side it is held on ([`JointSet::hold_stops`]); `None` for the incremental law.
    pub held: Option<Side>,
}

impl Friction {
    /// The equation's residual, in force units, from the slide `s` from the anchor, the
    /// tangential force `r` and the normal force `n`.
    pub fn residual(&self, s: f64, r: f64, n: f64) -> f64 {
        let bound = self.mu * n.max(0.0);
        match self.held {
            Some(Side::Stick) => s / self.compliance,
            Some(Side::SlipForward) => r + bound,
            Some(Side::SlipBackward) => r - bound,
            Some(Side::Open) => r,
            _ => r - (r - s / self.compliance).clamp(-bound, bound),
        }
    }
}

impl Stop {
    /// The equation's residual given the balance's residual `r` and the coordinate `g`.
    pub fn residual(&self, g: f64, r: f64) -> f64 {
        let c = self.compliance;
        match self.held {
            None | Some(Side::Stick | Side::SlipForward | Side::SlipBackward) => {
                (g - (g - c * r).clamp(self.lower, self.upper)) / c
            }
            Some(Side::Open) => r,
            Some(Side::Lower) => (g - self.lower) / c,
            Some(Side::Upper) => (g - self.upper) / c,
        }
    }

    /// The side the complementarity puts the coordinate on at `g` with reaction `r`: the limit
    /// that `g − c r` lies beyond, else open.
    pub fn side(&self, g: f64, r: f64) -> Side {
        let v = g - self.compliance * r;
        if v < self.lower {
            Side::Lower
        } else if v > self.upper {
            Side::Upper
        } else {
            Side::Open
        }
    }

    /// The limit `g` rests on to rounding (1e-9 of the limit, or of 1 near 0: a solve holds a
    /// closed stop's coordinate there exactly), or open.
    pub fn resting(&self, g: f64) -> Side {
        let near = |limit: f64| limit.is_finite() && (g - limit).abs() <= 1e-9 * limit.abs().max(1.0);
        if near(self.lower) {
            Side::Lower
        } else if near(self.upper) {
            Side::Upper
        } else {
            Side::Open
        }
    }

    /// How far `g − c r` is inside the limit on the `upper` side or the other, in the
    /// coordinate's unit: continuous along a load path, positive where the stop is open at that
    /// limit, negative where it rests on it, zero where it closes or opens (the open side's
    /// `r = 0` leaves the gap to the limit, the closed side's `g` at it the reaction times `c`).
    pub fn switching(&self, g: f64, r: f64, upper: bool) -> f64 {
        let v = g - self.compliance * r;
        if upper { self.upper - v } else { v - self.lower }
    }

    /// Whether reaction `r` at coordinate `g` keeps the complementarity (zero between the
    /// limits, pushing away from the limit it rests on) to `tol` of `r` or of the force unit
    /// `1 / c`, whichever is larger: a reaction of the wrong sign leaves `r` as the residual.
    pub fn complementary(&self, g: f64, r: f64, tol: f64) -> bool {
        self.residual_open(g, r).abs() <= tol * r.abs().max(1.0 / self.compliance)
    }

    fn residual_open(&self, g: f64, r: f64) -> f64 {
        Stop { held: None, ..self.clone() }.residual(g, r)
    }
}

/// The time discretisation of the lumped coordinates in the step being solved: `ẅ = c_a w −
/// r`, `ẇ = c_v w − s`, and the last value of each (zero, and no history, in statics).
#[derive(Debug, Clone, Default)]
struct CoordinateHistory {
    /// `c_a` per coordinate: one value in a time step; about a steady rotation a point's
    /// differs from an angle's (the centrifugal force).
    ca: Vec<f64>,
    cv: f64,
    r: Vec<f64>,
    s: Vec<f64>,
    last: Vec<f64>,
}

/// All joint equations of a mechanism.
#[derive(Debug, Clone)]
pub struct JointSet {
    n: usize,
    equations: Vec<Equation>,
    values: Vec<f64>,
    columns: Vec<Vec<usize>>,
    ca: f64,
    lumped: Lumped,
    history: CoordinateHistory,
    /// Point loads inside links, and the load factor of the last [`Self::set_time`].
    point_loads: Vec<PointJump>,
    /// The point forces on stretching links, whose axial strain steps by an amount that turns
    /// with the link ([`LinkProps::axial_strain_step`]).
    axial_steps: Vec<AxialStep>,
    lambda: f64,
}

/// A point load inside a link as a jump of the stacked state: where, the state's step across
/// it (stacked index, value at unit load factor), and whether a load path keeps it at full
/// value.
#[derive(Debug, Clone)]
struct PointJump {
    u: f64,
    entries: Vec<(usize, f64)>,
    fixed: bool,
}

/// A point force on a stretching link: where, the link (and its offset in the stacked state),
/// and the force at unit load factor.
#[derive(Debug, Clone)]
struct AxialStep {
    u: f64,
    offset: usize,
    link: LinkProps,
    force: [f64; 2],
    fixed: bool,
}

/// The pattern columns of an equation: its constraint's and its terms' coordinates'.
fn equation_columns(n: usize, e: &Equation, lumped: &Lumped) -> Vec<usize> {
    let mut cols = columns_of(n, &e.constraint);
    if let Some(stop) = &e.stop {
        cols.extend(columns_of(n, &stop.gap));
    }
    for t in &e.terms {
        cols.extend(t.own_columns(n));
        for c in t.coordinates() {
            cols.extend(lumped.coordinates[c].columns(n));
        }
    }
    cols.sort_unstable();
    cols.dedup();
    cols
}

impl JointSet {
    /// Collects equations for a stacked state of dimension `n`, with the lumped elements their
    /// terms refer to.
    pub fn new(n: usize, equations: Vec<Equation>, lumped: Lumped) -> Self {
        let mut columns: Vec<Vec<usize>> =
            equations.iter().map(|e| equation_columns(n, e, &lumped)).collect();
        // A contact row reads both force balances of its end, and a lying end's free fraction
        // and angle; a lift-off row reads its normal row's columns, the angle and the fraction.
        for (k, e) in equations.iter().enumerate() {
            if let Some(c) = &e.contact {
                let partner = if c.normal { k - 1 } else { k + 1 };
                let mut merged = [columns[k].clone(), columns[partner].clone()].concat();
                if let Some(l) = &c.lying {
                    merged.push(c.end.col(n, l.sigma));
                }
                merged.sort_unstable();
                merged.dedup();
                columns[k] = merged;
            }
        }
        for (k, e) in equations.iter().enumerate() {
            if e.lift_off {
                let mut merged = [columns[k].clone(), columns[k - 1].clone()].concat();
                if let Some(c) = &equations[k - 1].contact {
                    merged.push(c.end.col(n, PSI));
                }
                merged.sort_unstable();
                merged.dedup();
                columns[k] = merged;
            }
        }
        let values = equations.iter().map(|e| e.target.base).collect();
        let k = lumped.coordinates.len();
        let history = CoordinateHistory {
            last: vec![0.0; k],
            r: vec![0.0; k],
            s: vec![0.0; k],
            ca: vec![0.0; k],
            cv: 0.0,
        };
        Self {
            n,
            equations,
            values,
            columns,
            ca: 0.0,
            lumped,
            history,
            point_loads: Vec::new(),
            axial_steps: Vec::new(),
            lambda: 1.0,
        }
    }

    /// The point loads inside the links of `model` as jumps of the stacked state.
    pub fn with_point_loads(mut self, model: &Model) -> Self {
        let offsets = model.offsets();
        for (i, l) in model.links.iter().enumerate() {
            for load in &l.props.point_loads {
                let mut jump = vec![0.0; l.props.dim()];
                l.props.add_jump(load, 1.0, &mut jump);
                let entries =
                    jump.iter().enumerate().filter(|(_, v)| **v != 0.0).map(|(k, v)| (offsets[i] + k, *v));
                self.point_loads.push(PointJump { u: load.u, entries: entries.collect(), fixed: load.fixed });
                if l.props.stretch && load.force != [0.0; 2] {
                    let (u, offset, force, fixed) = (load.u, offsets[i], load.force, load.fixed);
                    self.axial_steps.push(AxialStep { u, offset, link: l.props.clone(), force, fixed });
                }
            }
        }
        self
    }

    /// The lumped bodies and springs and their coordinates.
    pub fn lumped(&self) -> &Lumped {
        &self.lumped
    }

    /// The history of the lumped coordinates for a step with coefficients `c`: one field per
    /// coordinate, as the run keeps them.
    pub fn load_history(&mut self, c: &StepCoefficients, fields: &[Field]) {
        let h = &mut self.history;
        h.ca.fill(c.ca);
        h.cv = c.cv;
        for (k, f) in fields.iter().enumerate() {
            (h.r[k], h.s[k]) = f.terms(0, c);
            h.last[k] = f.w[0];
        }
    }

    /// Harmonic motion at `s = ω²` of the lumped coordinates about their values at the stacked
    /// end states `q0`, `q1` (an equilibrium): `ẅ = −s (w − w₀)`, undamped (see
    /// [`LinkSystem::load_harmonic`](crate::link::LinkSystem::load_harmonic)).
    pub fn load_harmonic(&mut self, s: f64, q0: &[f64], q1: &[f64]) {
        self.load_spinning(s, 0.0, [0.0; 2], q0, q1);
    }

    /// [`load_harmonic`](Self::load_harmonic) about a steady rotation at `Ω² = omega2` about
    /// `hub` (modes/rotation.rs): a body point's coordinate feels `−(s + Ω²)` about
    /// `(s w₀ + Ω² hub) / (s + Ω²)` (its centrifugal load at the equilibrium), an angle `−s`.
    pub fn load_spinning(&mut self, s: f64, omega2: f64, hub: [f64; 2], q0: &[f64], q1: &[f64]) {
        for k in 0..self.history.r.len() {
            let w = self.coordinate(k, q0, q1);
            let h = &mut self.history;
            let (ca, r) = match self.lumped.coordinates[k] {
                Coordinate::Point { axis, .. } => (-(s + omega2), -(s * w + omega2 * hub[axis])),
                _ => (-s, -s * w),
            };
            (h.last[k], h.ca[k], h.r[k], h.s[k]) = (w, ca, r, 0.0);
        }
        self.history.cv = 0.0;
    }

    /// The lumped coordinates' values at `q0`, `q1`.
    pub(crate) fn coordinate_values(&self, q0: &[f64], q1: &[f64]) -> Vec<f64> {
        (0..self.history.r.len()).map(|k| self.coordinate(k, q0, q1)).collect()
    }

    /// The lumped coordinates' values when the harmonic history was loaded (an equilibrium's).
    pub(crate) fn loaded_coordinates(&self) -> &[f64] {
        &self.history.last
    }

    /// Equation `k`'s pattern columns.
    pub(crate) fn equation_columns(&self, k: usize) -> &[usize] {
        &self.columns[k]
    }

    /// The lumped coordinates equation `k`'s terms read.
    pub(crate) fn equation_coordinates(&self, k: usize) -> Vec<usize> {
        self.equations[k].terms.iter().flat_map(|t| t.coordinates()).collect()
    }

    /// The pattern columns of lumped coordinate `c`.
    pub(crate) fn coordinate_columns(&self, c: usize) -> Vec<usize> {
        self.lumped.coordinates[c].columns(self.n)
    }

    /// The equations.
    pub fn equations(&self) -> &[Equation] {
        &self.equations
    }

    /// Evaluates every target at time `t` with load factor `lambda` (1 outside continuation).
    pub fn set_time(&mut self, t: f64, lambda: f64, inputs: &[Input]) {
        self.lambda = lambda;
        for (v, e) in self.values.iter_mut().zip(&self.equations) {
            let tg = &e.target;
            let driven = match tg.input {
                Some(i) => inputs[i].value(t) - if tg.from_start { inputs[i].value(0.0) } else { 0.0 },
                None => 1.0,
            };
            let factor = if tg.is_load && !tg.fixed { lambda } else { 1.0 };
            *v = tg.base + factor * tg.scale * driven;
        }
        // Moving obstacles, the gap of each touching end to where its obstacle is now.
        for e in &mut self.equations {
            let Some(c) = &mut e.contact else { continue };
            if c.shift == Vector2::zeros() {
                continue;
            }
            c.offset = c.shift * if c.fixed { 1.0 } else { lambda };
            c.shape = c.base.moved(c.offset);
            if let Some(Stop { gap: Constraint::Gap { shape, .. }, .. }) = &mut e.stop {
                *shape = c.shape;
            }
        }
    }

    /// The load factor of the last [`Self::set_time`].
    pub fn load_factor(&self) -> f64 {
        self.lambda
    }

    /// The acceleration coefficient `c_a` of the time step (0 in statics): force and moment
    /// equations are measured against the inertial force scale it implies.
    pub fn set_inertia(&mut self, ca: f64) {
        self.ca = ca;
    }

    /// Replaces the target of equation `index` (used by holds).
    pub fn set_target(&mut self, index: usize, target: Target, constraint: Constraint, label: &'static str) {
        let e = &mut self.equations[index];
        e.constraint = constraint;
        e.target = target;
        e.label = label;
        e.terms.clear();
        e.stop = None;
        e.contact = None;
        e.friction = None;
        e.lift_off = false;
        self.columns[index] = equation_columns(self.n, e, &self.lumped);
    }

    /// The load factor of a load: `λ`, or 1 for one a load path keeps at full value.
    fn factor(&self, fixed: bool) -> f64 {
        if fixed { 1.0 } else { self.lambda }
    }

    fn eval(&self, k: usize, q0: &[f64], q1: &[f64]) -> f64 {
        self.eval_with(k, q0, q1, None)
    }

    /// Equation `k`'s residual with `added[c]` added to the acceleration of every lumped
    /// coordinate `c` (the Coriolis force on bodies in the modes about a steady rotation).
    pub(crate) fn eval_with(&self, k: usize, q0: &[f64], q1: &[f64], added: Option<&[f64]>) -> f64 {
        let balance = self.reaction(k, q0, q1, added);
        let e = &self.equations[k];
        if let Some(stop) = &e.stop {
            return stop.residual(eval_constraint(&stop.gap, q0, q1), balance);
        }
        match (&e.friction, &e.contact) {
            (Some(f), Some(c)) => {
                let slide = c.shape.slide(f.anchor + c.offset, end_position(&c.end, q0, q1));
                f.residual(slide, balance, self.reaction(k + 1, q0, q1, added))
            }
            _ => balance,
        }
    }

    /// What equation `k` balances, before a stop (which reads it as its reaction): its own
    /// balance, or at a touching end the two force balances turned to the obstacle's
    /// tangent or normal there ([`ContactRow`]).
    fn reaction(&self, k: usize, q0: &[f64], q1: &[f64], added: Option<&[f64]>) -> f64 {
        if self.equations[k].lift_off {
            return self.lift_off_reaction(k, q0, q1, added);
        }
        let Some(c) = &self.equations[k].contact else { return self.balance(k, q0, q1, added) };
        let x = if c.normal { k - 1 } else { k };
        let (mut rx, mut ry) = (self.balance(x, q0, q1, added), self.balance(x + 1, q0, q1, added));
        if let Some(l) = &c.lying {
            let carried = l.lying_part_load(&c.end, q0, q1, |fixed| self.factor(fixed));
            (rx, ry) = (rx - carried.x, ry - carried.y);
        }
        let n = c.shape.normal(end_position(&c.end, q0, q1));
        if c.normal { rx * n.x + ry * n.y } else { ry * n.x - rx * n.y }
    }

    /// The balance of lift-off row `k` ([`lift_off_balance`]), from its contact's normal row
    /// before it.
    fn lift_off_reaction(&self, k: usize, q0: &[f64], q1: &[f64], added: Option<&[f64]>) -> f64 {
        let normal = &self.equations[k - 1];
        let (Some(c), Some(stop)) = (&normal.contact, &normal.stop) else {
            unreachable!("a lift-off row follows its contact's normal row")
        };
        let w = eval_constraint(&stop.gap, q0, q1) - stop.compliance * self.reaction(k - 1, q0, q1, added);
        lift_off_balance(&c.end, &c.shape, q0, q1, w)
    }

    /// Equation `k`'s left-hand side less its target: the residual of its balance.
    fn balance(&self, k: usize, q0: &[f64], q1: &[f64], added: Option<&[f64]>) -> f64 {
        let e = &self.equations[k];
        let factor = self.factor(e.target.fixed);
        let terms: f64 = e.terms.iter().map(|t| self.term(t, q0, q1, factor, added)).sum();
        eval_constraint(&e.constraint, q0, q1) + terms - self.values[k]
    }

    /// Holds every stop's coordinate and every friction on a side, or releases it to the
    /// complementarity (`None`): `sides[i]` for the `i`-th of them in equation order
    /// ([`Self::unilaterals`]).
    pub fn hold_stops(&mut self, sides: &[Option<Side>]) {
        let mut sides = sides.iter();
        for e in &mut self.equations {
            let held = match (&mut e.stop, &mut e.friction) {
                (Some(s), _) => &mut s.held,
                (None, Some(f)) => &mut f.held,
                _ => continue,
            };
            match sides.next() {
                Some(side) => *held = *side,
                None => return,
            }
        }
    }

    /// Whether any equation has a stop (a joint stop or a contact) or friction.
    pub fn has_stops(&self) -> bool {
        self.equations.iter().any(|e| e.stop.is_some() || e.friction.is_some())
    }

    /// Every stop and friction at `q0`, `q1` (a solution's end states), in equation order. A
    /// stop's reaction is its equation's balance, the force or moment it exerts (0 where it is
    /// open).
    pub fn unilaterals(&self, q0: &[f64], q1: &[f64]) -> Vec<Unilateral> {
        (0..self.equations.len())
            .filter_map(|k| {
                let e = &self.equations[k];
                if let Some(stop) = &e.stop {
                    let g = eval_constraint(&stop.gap, q0, q1);
                    return Some(Unilateral {
                        equation: k,
                        g,
                        r: self.reaction(k, q0, q1, None),
                        bound: 0.0,
                    });
                }
                let (f, c) = (e.friction.as_ref()?, e.contact.as_ref()?);
                let p = end_position(&c.end, q0, q1);
                let bound = f.mu * self.reaction(k + 1, q0, q1, None).max(0.0);
                Some(Unilateral {
                    equation: k,
                    g: c.shape.slide(f.anchor + c.offset, p),
                    r: self.reaction(k, q0, q1, None),
                    bound,
                })
            })
            .collect()
    }

    /// The side unilateral `u` is on, held on `held` until now, where its coordinate moves at
    /// `rate` along the path: a stop's by the complementarity; a friction stuck slides the way
    /// the force it cannot hold pushes, and one sliding sticks where its slide turns back.
    pub fn side_of(&self, u: &Unilateral, held: Side, rate: f64) -> Side {
        let e = &self.equations[u.equation];
        if let Some(stop) = &e.stop {
            return stop.side(u.g, u.r);
        }
        match held {
            Side::SlipForward if rate < 0.0 => Side::Stick,
            Side::SlipBackward if rate > 0.0 => Side::Stick,
            // Apart: free until its contact closes (which sticks it, in the path).
            Side::Open => Side::Open,
            Side::Stick | Side::Lower | Side::Upper => {
                if u.r > u.bound {
                    Side::SlipBackward
                } else if u.r < -u.bound {
                    Side::SlipForward
                } else {
                    Side::Stick
                }
            }
            slipping => slipping,
        }
    }

    /// A function of unilateral `u` continuous along a load path, positive on side `from` and
    /// zero where it switches to `to` ([`Stop::switching`] for a stop, turned to be positive
    /// where it rests when it leaves a limit; a friction's margin `μ N ∓ r` while stuck, its
    /// slide's `rate` forward or back while sliding).
    pub fn switching(&self, u: &Unilateral, rate: f64, from: Side, to: Side) -> f64 {
        let e = &self.equations[u.equation];
        if let Some(stop) = &e.stop {
            let upper = from == Side::Upper || (from == Side::Open && to == Side::Upper);
            let f = stop.switching(u.g, u.r, upper);
            return if from == Side::Open { f } else { -f };
        }
        match (from, to) {
            (Side::SlipForward, _) => rate,
            (Side::SlipBackward, _) => -rate,
            (_, Side::SlipForward) => u.bound + u.r,
            _ => u.bound - u.r,
        }
    }

    /// The friction on the tangential balance before the normal row `k`, if any.
    pub fn friction_before(&self, k: usize) -> Option<usize> {
        let c = self.equations[k].contact.as_ref()?;
        (c.normal && self.equations[k - 1].friction.is_some()).then(|| k - 1)
    }

    /// Moves the anchor of the friction of equation `k` to its end's position in `q0`, `q1`
    /// (where it sticks from now), and its touch point too when `touched`.
    pub fn anchor_friction(&mut self, k: usize, q0: &[f64], q1: &[f64], touched: bool) {
        let e = &mut self.equations[k];
        if let (Some(f), Some(c)) = (&mut e.friction, &e.contact) {
            f.anchor = end_position(&c.end, q0, q1) - c.offset;
            if touched {
                f.touched = f.anchor;
            }
        }
    }

    fn coordinate(&self, k: usize, q0: &[f64], q1: &[f64]) -> f64 {
        self.lumped.coordinates[k].value(q0, q1, self.history.last[k])
    }

    /// Term `t`'s value; a follower force's scaled by `load_factor`.
    fn term(&self, t: &Term, q0: &[f64], q1: &[f64], load_factor: f64, added: Option<&[f64]>) -> f64 {
        let h = &self.history;
        let acc = |k: usize| h.ca[k] * self.coordinate(k, q0, q1) - h.r[k] + added.map_or(0.0, |a| a[k]);
        match *t {
            Term::Acceleration { coord, coef } => coef * acc(coord),
            Term::Velocity { coord, coef } => coef * (h.cv * self.coordinate(coord, q0, q1) - h.s[coord]),
            Term::Displacement { coord, coef, rest } => coef * (self.coordinate(coord, q0, q1) - rest),
            Term::BodyMoment { x, y, reference, mass, gravity } => {
                let arm_x = self.coordinate(x, q0, q1) - get(&reference, X, q0, q1);
                let arm_y = self.coordinate(y, q0, q1) - get(&reference, Y, q0, q1);
                let (fx, fy) = (mass * (acc(x) - gravity[0]), mass * (acc(y) - gravity[1]));
                arm_x * fy - arm_y * fx
            }
            Term::LinearSpring(f) => {
                let length = self.coordinate(f.coord, q0, q1);
                f.term(q0, q1, length, h.cv * length - h.s[f.coord])
            }
            Term::Follower { end, axis, tangential, normal } => {
                -load_factor * Term::follower_force(tangential, normal, get(&end, PSI, q0, q1))[axis]
            }
        }
    }

    /// The natural unit of a term (what its residual is measured against, with its
    /// equation's).
    fn term_scale(&self, t: &Term) -> f64 {
        let h = &self.history;
        let unit = |k: usize| self.lumped.coordinates[k].unit();
        match *t {
            Term::Acceleration { coord, coef } => coef.abs() * h.ca[coord].abs() * unit(coord),
            Term::Velocity { coord, coef } => coef.abs() * h.cv * unit(coord),
            Term::Displacement { coord, coef, .. } => coef.abs() * unit(coord),
            Term::BodyMoment { x, reference, mass, gravity, .. } => {
                let l = reference.length;
                mass * l * (h.ca[x].abs() * l).max(gravity[0].hypot(gravity[1]))
            }
            Term::Follower { tangential, normal, .. } => tangential.hypot(normal),
            Term::LinearSpring(f) => {
                let moment_arm = if matches!(f.part, SpringPart::Moment(_)) { f.at.length } else { 1.0 };
                (f.stiffness + f.damping * h.cv) * f.at.length * moment_arm
            }
        }
    }
}

impl BoundaryConditions for JointSet {
    fn len(&self) -> usize {
        self.equations.len()
    }

    fn row_scale(&self, i: usize) -> f64 {
        let e = &self.equations[i];
        e.terms.iter().map(|t| self.term_scale(t)).fold(scale_of(&e.constraint, self.ca), f64::max)
    }

    fn residual(&self, q0: &[f64], q1: &[f64], g: &mut [f64]) {
        for (k, gk) in g.iter_mut().enumerate() {
            *gk = self.eval(k, q0, q1);
        }
    }

    /// The point loads at node `u` (the grid puts a node at each, [`Model::subintervals_fitting_loads`]).
    fn jump(&self, u: f64, jump: &mut [f64]) -> bool {
        let mut any = false;
        for p in &self.point_loads {
            if (u - p.u).abs() < POINT_LOAD_SNAP {
                let factor = self.factor(p.fixed);
                for &(k, v) in &p.entries {
                    jump[k] += factor * v;
                }
                any = true;
            }
        }
        any
    }

    fn state_jump(&self, u: f64, q: &[f64], jump: &mut [f64], derivative: &mut Vec<(usize, usize, f64)>) {
        for step in self.axial_steps.iter().filter(|s| (u - s.u).abs() < POINT_LOAD_SNAP) {
            let (psi, de) = (step.offset + PSI, step.offset + DE);
            let (value, slope) = step.link.axial_strain_step(step.force, q[psi]);
            let factor = self.factor(step.fixed);
            jump[de] += factor * value;
            derivative.push((de, psi, factor * slope));
        }
    }

    fn pattern(&self) -> Vec<(usize, usize)> {
        self.columns.iter().enumerate().flat_map(|(r, cols)| cols.iter().map(move |&c| (r, c))).collect()
    }

    /// Central differences over each equation's own few columns ([`central_differences`]).
    fn jacobian(&self, q0: &[f64], q1: &[f64], values: &mut [f64]) {
        central_differences(q0, q1, &self.columns, |k, a, b| self.eval(k, a, b), values);
    }
}

/// Central differences of equations over their own columns: `values` in pattern order (equation
/// `k`'s `columns[k]` in turn), column `c < n` the start state `q0[c]`, `n + c` the end state
/// `q1[c]` (`n = q0.len()`); `eval(k, q0, q1)` is equation `k`. Accurate to about 1e-10 for
/// the joint equations, and cheap: each touches a few states.
pub(crate) fn central_differences(
    q0: &[f64],
    q1: &[f64],
    columns: &[Vec<usize>],
    eval: impl Fn(usize, &[f64], &[f64]) -> f64,
    values: &mut [f64],
) {
    let n = q0.len();
    let mut q = [q0.to_vec(), q1.to_vec()];
    let mut v = 0;
    for (k, cols) in columns.iter().enumerate() {
        for &c in cols {
            let (side, i) = (c / n, c % n);
            let base = q[side][i];
            let h = f64::EPSILON.cbrt() * base.abs().max(1.0);
            q[side][i] = base + h;
            let fp = eval(k, &q[0], &q[1]);
            q[side][i] = base - h;
            let fm = eval(k, &q[0], &q[1]);
            q[side][i] = base;
            values[v] = (fp - fm) / (2.0 * h);
            v += 1;
        }
    }
}
