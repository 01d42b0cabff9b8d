//! Rigid obstacles that link ends touch: their shapes, and the gap and normal of a point to
//! each, in one place for the contact equations, the outputs and the plots.

use nalgebra::{Point2, Unit, Vector2};

/// A fixed rigid obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Name, for messages and output columns.
    pub name: String,
    /// Its shape.
    pub shape: Shape,
    /// Coulomb's coefficient `μ` between it and the ends that touch it (0: frictionless).
    pub friction: f64,
    /// How far it is moved at full load, m: a load path scales the move with `λ` (unless its
    /// `[path] loads` leaves the obstacle out: then it is moved from the start), and a static
    /// solve ramps it in with the loads.
    pub shift: Vector2<f64>,
    /// Moved at full value all along a load path (`[path] loads` does not name it).
    pub fixed: bool,
}

impl Obstacle {
    /// Whether the scene moves it.
    pub fn is_moved(&self) -> bool {
        self.shift != Vector2::zeros()
    }

    /// Its displacement at load factor `lambda`.
    pub fn offset(&self, lambda: f64) -> Vector2<f64> {
        self.shift * if self.fixed { 1.0 } else { lambda }
    }

    /// Its shape at load factor `lambda`.
    pub fn at(&self, lambda: f64) -> Shape {
        self.shape.moved(self.offset(lambda))
    }
}

/// An obstacle's shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// The line through `point` with unit `normal`, bounding the half-plane a touching end
    /// stays on (the side the normal points to).
    Line {
        /// A point of the line.
        point: Point2<f64>,
        /// Unit normal, towards the free side.
        normal: Unit<Vector2<f64>>,
    },
    /// A circle (a peg, a cylinder seen end on) that a touching end stays outside of.
    Circle {
        /// Its centre.
        center: Point2<f64>,
        /// Its radius, m.
        radius: f64,
    },
}

impl Shape {
    /// The shape translated by `d`.
    pub fn moved(&self, d: Vector2<f64>) -> Shape {
        match *self {
            Shape::Line { point, normal } => Shape::Line { point: point + d, normal },
            Shape::Circle { center, radius } => Shape::Circle { center: center + d, radius },
        }
    }

    /// The signed distance of `p` from the obstacle's surface, positive on the free side, m.
    pub fn gap(&self, p: Point2<f64>) -> f64 {
        match *self {
            Shape::Line { point, normal } => (p - point).dot(&normal),
            Shape::Circle { center, radius } => (p - center).norm() - radius,
        }
    }

    /// The signed distance along the surface from `from` to `p` (both on or near it), in the
    /// direction of the tangent `(−n_y, n_x)` ([`Self::normal`] turned a quarter to the left),
    /// m: along a line the projection, around a circle the arc at its radius (the angle between
    /// the two radii, so no branch cut lies between nearby points).
    pub fn slide(&self, from: Point2<f64>, p: Point2<f64>) -> f64 {
        match *self {
            Shape::Line { normal, .. } => -(p - from).perp(&normal),
            Shape::Circle { center, radius } => {
                let (a, b) = (from - center, p - center);
                radius * a.perp(&b).atan2(a.dot(&b))
            }
        }
    }

    /// The unit normal of the surface nearest `p`, towards the free side (a circle's at its
    /// centre is taken along x: no point touching it sits there).
    pub fn normal(&self, p: Point2<f64>) -> Unit<Vector2<f64>> {
        match *self {
            Shape::Line { normal, .. } => normal,
            Shape::Circle { center, .. } => {
                Unit::try_new(p - center, 0.0).unwrap_or_else(|| Unit::new_unchecked(Vector2::x()))
            }
        }
    }
}
