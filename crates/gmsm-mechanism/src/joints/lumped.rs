//! Lumped elements at joints: bodies (a mass, a rotary inertia, a centre of mass off the joint
//! point) and torsional springs and dampers.
//!
//! Each needs quantities of the boundary states in time: a body's centre of mass and rotation,
//! a spring's relative angle. They are [`Coordinate`]s, each with its own integrator history,
//! discretised exactly like the links' field points (`ẅ = c_a w − r`, `ẇ = c_v w − s`,
//! [`crate::integrator`]), so a joint equation stays a function of the new boundary states
//! alone. The terms they add ([`Term`]) are zero in statics but for weights and spring moments.
//!
//! Signs (method notes §6): a body at a joint feels the links' end forces, its weight and the
//! applied load, so the balance `Σ s h = F_x` becomes `Σ s h + m (ẍ_G − g_x) = F_x`, and the
//! moment balance about the first end gains `J θ̈ + (G − P₀) × m (a_G − g)`. A spring of
//! moment `M = k (Δψ − Δψ₀) + c Δψ̇` with `Δψ = ψ_b − ψ_a` loads end `b` with `−M` and end `a`
//! with `+M`: `s_b EI_b/L_b ψ'_b + M = 0`, `s_a EI_a/L_a ψ'_a − M = 0`.

use nalgebra::{Point2, UnitComplex, Vector2};

use super::constraint::{EndSlot, get};
use crate::link::{PSI, X, Y};

/// How a body at a joint turns.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Rotation {
    /// It does not (a pin's point, a slider block).
    Fixed,
    /// With the tangent of `end` (a weld, a clamped plate, a free end, a hub), from `psi0`.
    End {
        /// The end.
        end: EndSlot,
        /// Its tangent angle at assembly.
        psi0: f64,
    },
    /// With the line from `reference` to `frame` (a revolute plate), from its angle `angle0`.
    Frame {
        /// The plate's first end.
        reference: EndSlot,
        /// The end that fixes the plate's orientation.
        frame: EndSlot,
        /// The line's angle at assembly.
        angle0: f64,
    },
}

fn pos(e: &EndSlot, q0: &[f64], q1: &[f64]) -> Point2<f64> {
    Point2::new(get(e, X, q0, q1), get(e, Y, q0, q1))
}

impl Rotation {
    /// The rotation from assembly; `near` picks the branch of a plate's `atan2` (the last value).
    fn angle(&self, q0: &[f64], q1: &[f64], near: f64) -> f64 {
        match self {
            Rotation::Fixed => 0.0,
            Rotation::End { end, psi0 } => get(end, PSI, q0, q1) - psi0,
            Rotation::Frame { reference, frame, angle0 } => {
                let d = pos(frame, q0, q1) - pos(reference, q0, q1);
                let turned = d.y.atan2(d.x) - angle0;
                let wrapped = (turned - near + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU);
                near + wrapped - std::f64::consts::PI
            }
        }
    }

    fn ends(&self) -> Vec<(EndSlot, &'static [usize])> {
        match self {
            Rotation::Fixed => vec![],
            Rotation::End { end, .. } => vec![(*end, &[PSI])],
            Rotation::Frame { reference, frame, .. } => vec![(*reference, &[X, Y]), (*frame, &[X, Y])],
        }
    }
}

/// A quantity of the boundary states with its own time history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Coordinate {
    /// Component `axis` (0: x, 1: y) of the body point `offset` (at assembly) from `reference`.
    Point {
        /// The joint's first end.
        reference: EndSlot,
        /// How the offset turns.
        rotation: Rotation,
        /// Centre of mass from the joint point at assembly.
        offset: Vector2<f64>,
        /// 0 or 1.
        axis: usize,
    },
    /// A body's rotation from assembly.
    Angle(Rotation),
    /// The distance from end `a` to end `b`, or to the ground point `anchor` (a linear spring).
    Length {
        /// The spring's first end.
        a: EndSlot,
        /// Its second end, or `None` for the anchor.
        b: Option<EndSlot>,
        /// The ground point when `b` is `None`.
        anchor: Point2<f64>,
    },
    /// `ψ_end − ψ_reference` less its value at assembly; against the ground when `reference` is
    /// `None`.
    Relative {
        /// The spring's end `b`.
        end: EndSlot,
        /// Its end `a`, or the ground.
        reference: Option<EndSlot>,
        /// `Δψ` at assembly.
        at_assembly: f64,
    },
}

impl Coordinate {
    /// Its value for boundary states `q0`, `q1`; `near` is the last value (for the branch of an
    /// angle).
    pub fn value(&self, q0: &[f64], q1: &[f64], near: f64) -> f64 {
        match self {
            Coordinate::Point { reference, rotation, offset, axis } => {
                let turned = UnitComplex::new(rotation.angle(q0, q1, 0.0)) * offset;
                (pos(reference, q0, q1) + turned)[*axis]
            }
            Coordinate::Angle(rotation) => rotation.angle(q0, q1, near),
            Coordinate::Relative { end, reference, at_assembly } => {
                let base = reference.map_or(0.0, |r| get(&r, PSI, q0, q1));
                get(end, PSI, q0, q1) - base - at_assembly
            }
            Coordinate::Length { a, b, anchor } => {
                let other = b.map_or(*anchor, |b| pos(&b, q0, q1));
                (other - pos(a, q0, q1)).norm()
            }
        }
    }

    /// The pattern columns it reads (`n`: stacked dimension).
    pub fn columns(&self, n: usize) -> Vec<usize> {
        let mut ends: Vec<(EndSlot, &[usize])> = match self {
            Coordinate::Point { reference, rotation, .. } => {
                let mut e = rotation.ends();
                e.push((*reference, &[X, Y]));
                e
            }
            Coordinate::Angle(rotation) => rotation.ends(),
            Coordinate::Relative { end, reference, .. } => {
                let mut e: Vec<(EndSlot, &[usize])> = vec![(*end, &[PSI])];
                e.extend(reference.map(|r| (r, &[PSI][..])));
                e
            }
            Coordinate::Length { a, b, .. } => {
                let mut e: Vec<(EndSlot, &[usize])> = vec![(*a, &[X, Y])];
                e.extend(b.map(|b| (b, &[X, Y][..])));
                e
            }
        };
        ends.drain(..).flat_map(|(e, comps)| comps.iter().map(move |&c| e.col(n, c))).collect()
    }

    /// Its natural unit: a length for points and lengths, 1 for angles.
    pub fn unit(&self) -> f64 {
        match self {
            Coordinate::Point { reference, .. } => reference.length,
            Coordinate::Length { a, .. } => a.length,
            _ => 1.0,
        }
    }
}

/// Which balance of a joint a linear spring's force enters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpringPart {
    /// Force balance along x (0) or y (1).
    Force(usize),
    /// Force along a slider's guide.
    Along(Vector2<f64>),
    /// Moment balance about this end.
    Moment(EndSlot),
}

/// A linear spring's force on one of its ends, in one balance of that end's joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringForce {
    /// The spring's length coordinate.
    pub coord: usize,
    /// N/m.
    pub stiffness: f64,
    /// N s/m.
    pub damping: f64,
    /// Unloaded length, m.
    pub rest: f64,
    /// The end it acts on.
    pub at: EndSlot,
    /// The spring's other end, or `None` for its ground anchor.
    pub other: Option<EndSlot>,
    /// The anchor when `other` is `None`.
    pub anchor: Point2<f64>,
    /// The balance it enters.
    pub part: SpringPart,
}

impl SpringForce {
    /// Minus the spring's load on its end (the term of that end's balance), for length `length`
    /// and length rate `rate`: the tension `k (ℓ − ℓ₀) + c ℓ̇` pulls the end toward the other.
    pub fn term(&self, q0: &[f64], q1: &[f64], length: f64, rate: f64) -> f64 {
        let p = pos(&self.at, q0, q1);
        let other = self.other.map_or(self.anchor, |o| pos(&o, q0, q1));
        let tension = self.stiffness * (length - self.rest) + self.damping * rate;
        // The load on the end is tension · (other − p)/ℓ; the term is minus it.
        let pull = (p - other) * (tension / length.max(f64::MIN_POSITIVE));
        match self.part {
            SpringPart::Force(axis) => pull[axis],
            SpringPart::Along(dir) => pull.dot(&dir),
            SpringPart::Moment(reference) => (p - pos(&reference, q0, q1)).perp(&pull),
        }
    }

    /// The columns it reads besides its coordinate's.
    fn columns(&self, n: usize) -> Vec<usize> {
        let mut c = vec![self.at.col(n, X), self.at.col(n, Y)];
        if let Some(o) = self.other {
            c.extend([o.col(n, X), o.col(n, Y)]);
        }
        if let SpringPart::Moment(r) = self.part {
            c.extend([r.col(n, X), r.col(n, Y)]);
        }
        c
    }
}

/// A term a lumped element adds to the left-hand side of a joint equation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Term {
    /// `coef · ẅ` of a coordinate (an inertia force or moment): `coef (c_a w − r)`.
    Acceleration {
        /// Coordinate index.
        coord: usize,
        /// Mass or rotary inertia, times a direction cosine on a slider.
        coef: f64,
    },
    /// `coef · ẇ` (a damper): `coef (c_v w − s)`.
    Velocity {
        /// Coordinate index.
        coord: usize,
        /// Damping, signed for the end it loads.
        coef: f64,
    },
    /// `coef · (w − rest)` (a spring).
    Displacement {
        /// Coordinate index.
        coord: usize,
        /// Stiffness, signed for the end it loads.
        coef: f64,
        /// Unloaded value.
        rest: f64,
    },
    /// `(G − P_ref) × m (a_G − g)`: the moment of a body's inertia force and weight about the
    /// joint's first end.
    BodyMoment {
        /// Coordinates of `G`.
        x: usize,
        /// .
        y: usize,
        /// The joint's first end.
        reference: EndSlot,
        /// Mass.
        mass: f64,
        /// Gravity `[g_x, g_y]`.
        gravity: [f64; 2],
    },
    /// A linear spring's force on an end of the joint.
    LinearSpring(SpringForce),
    /// Minus component `axis` of a follower force `F_t t̂ + F_n n̂` at a free end (scaled by
    /// the load factor): `t̂ = (cos ψ, sin ψ)`, `n̂ = (−sin ψ, cos ψ)` there.
    Follower {
        /// The end.
        end: EndSlot,
        /// 0: x, 1: y.
        axis: usize,
        /// `F_t`, N.
        tangential: f64,
        /// `F_n`, N.
        normal: f64,
    },
}

impl Term {
    /// A follower force's global components at tangent angle `psi`.
    pub fn follower_force(tangential: f64, normal: f64, psi: f64) -> [f64; 2] {
        let (s, c) = psi.sin_cos();
        [tangential * c - normal * s, tangential * s + normal * c]
    }
}

impl Term {
    /// The coordinates it reads.
    pub fn coordinates(&self) -> Vec<usize> {
        match self {
            Term::Acceleration { coord, .. }
            | Term::Velocity { coord, .. }
            | Term::Displacement { coord, .. } => {
                vec![*coord]
            }
            Term::BodyMoment { x, y, .. } => vec![*x, *y],
            Term::LinearSpring(f) => vec![f.coord],
            Term::Follower { .. } => vec![],
        }
    }

    /// Extra pattern columns besides its coordinates'.
    pub fn own_columns(&self, n: usize) -> Vec<usize> {
        match self {
            Term::BodyMoment { reference, .. } => vec![reference.col(n, X), reference.col(n, Y)],
            Term::LinearSpring(f) => f.columns(n),
            Term::Follower { end, .. } => vec![end.col(n, PSI)],
            _ => vec![],
        }
    }
}

/// A body at a joint, by its coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LumpedBody {
    /// The joint.
    pub joint: usize,
    /// Mass, kg.
    pub mass: f64,
    /// Rotary inertia about the centre of mass, kg m².
    pub inertia: f64,
    /// Coordinates of its centre of mass.
    pub x: usize,
    /// .
    pub y: usize,
    /// Coordinate of its rotation (`None` when it does not turn).
    pub angle: Option<usize>,
}

/// A torsional spring at a joint, by its coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LumpedSpring {
    /// The joint.
    pub joint: usize,
    /// N m/rad.
    pub stiffness: f64,
    /// N m s/rad.
    pub damping: f64,
    /// Unloaded relative rotation, rad.
    pub rest: f64,
    /// Its relative angle.
    pub coord: usize,
}

/// A linear spring, by its coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LumpedLinearSpring {
    /// Index in the model's springs.
    pub spring: usize,
    /// Its first end and its second (`None`: the anchor).
    pub ends: (EndSlot, Option<EndSlot>),
    /// The anchor when the second end is `None`.
    pub anchor: Point2<f64>,
    /// N/m.
    pub stiffness: f64,
    /// N s/m.
    pub damping: f64,
    /// Unloaded length, m.
    pub rest: f64,
    /// Its length.
    pub coord: usize,
}

/// Every lumped element of a mechanism and the coordinates they need, in joint order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Lumped {
    /// The coordinates; the run keeps a history for each.
    pub coordinates: Vec<Coordinate>,
    /// Bodies.
    pub bodies: Vec<LumpedBody>,
    /// Torsional springs.
    pub springs: Vec<LumpedSpring>,
    /// Linear springs.
    pub linear: Vec<LumpedLinearSpring>,
}

impl Lumped {
    /// Adds a coordinate; its index.
    pub(super) fn add(&mut self, c: Coordinate) -> usize {
        self.coordinates.push(c);
        self.coordinates.len() - 1
    }

    /// The body at joint `j`.
    pub fn body_at(&self, j: usize) -> Option<&LumpedBody> {
        self.bodies.iter().find(|b| b.joint == j)
    }

    /// The spring at joint `j`.
    pub fn spring_at(&self, j: usize) -> Option<&LumpedSpring> {
        self.springs.iter().find(|s| s.joint == j)
    }

    /// Every coordinate's value for boundary states `q0`, `q1`, each near its last value.
    pub fn values(&self, q0: &[f64], q1: &[f64], near: &[f64]) -> Vec<f64> {
        self.coordinates
            .iter()
            .enumerate()
            .map(|(k, c)| c.value(q0, q1, near.get(k).copied().unwrap_or(0.0)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn end(link: usize, at_end: bool) -> EndSlot {
        EndSlot {
            link,
            at_end,
            offset: 6 * link,
            length: 1.0,
            ei: 1.0,
            ea: 1.0,
            rho_a: 1.0,
            moment_factor: 1.0,
            rigid: false,
        }
    }

    #[test]
    fn a_revolute_plate_s_angle_follows_its_frame_line_across_the_branch_cut() {
        // Link 0 ends at the plate's first point, link 1 starts at its second, 1 m along +x at
        // assembly; the plate turned by `a` puts the second point at (cos a, sin a).
        let rotation = Rotation::Frame { reference: end(0, true), frame: end(1, false), angle0: 0.0 };
        let at = |a: f64| {
            let (mut q0, mut q1) = (vec![0.0; 12], vec![0.0; 12]);
            (q1[X], q1[Y]) = (0.0, 0.0);
            (q0[6 + X], q0[6 + Y]) = (a.cos(), a.sin());
            (q0, q1)
        };
        // Turning on past pi stays continuous with the last value.
        let mut near = 0.0;
        for k in 0..=40 {
            let a = 0.2 * k as f64;
            let (q0, q1) = at(a);
            let got = Coordinate::Angle(rotation).value(&q0, &q1, near);
            assert!((got - a).abs() < 1e-12, "{got} vs {a}");
            near = got;
        }
        // The centre of mass at (0.5, 0.2) from the first point turns with it.
        let (q0, q1) = at(std::f64::consts::FRAC_PI_2);
        let point = |axis| Coordinate::Point {
            reference: end(0, true),
            rotation,
            offset: Vector2::new(0.5, 0.2),
            axis,
        };
        let (x, y) = (point(0).value(&q0, &q1, 0.0), point(1).value(&q0, &q1, 0.0));
        assert!((x + 0.2).abs() < 1e-12 && (y - 0.5).abs() < 1e-12, "({x}, {y})");
    }
}
