//! The shapes of joint equation, each evaluated from the link states at `u = 0` and `u = 1`:
//! left-hand side, natural unit (for Newton's scaled residual) and the state columns it reads.
//!
//! Sign convention: a link that *ends* at a joint (`u = 1`) contributes `+h(1)`, `+ν(1)`,
//! `+EI/L ψ'(1)`; one that *starts* there (`u = 0`) contributes `−h(0)`, `−ν(0)`, `−EI/L ψ'(0)`.
//! The signed sum at a joint equals the external load on it.

use nalgebra::{Point2, Unit, UnitComplex, Vector2};

use crate::model::Shape;

use crate::link::{DE, DPSI, E, H, NU, PSI, X, Y, arc_chord};

/// One link end as seen by the joint equations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndSlot {
    /// Link index.
    pub link: usize,
    /// `true` for `u = 1` (`LINK.end`), `false` for `u = 0` (`LINK.start`).
    pub at_end: bool,
    /// Offset of the link's state in the stacked state.
    pub offset: usize,
    /// `L`.
    pub length: f64,
    /// `EI`.
    pub ei: f64,
    /// `EA`.
    pub ea: f64,
    /// Mass per length `Aρ`.
    pub rho_a: f64,
    /// The internal moment per unit of the `ψ'` slot ([`crate::link::LinkProps::moment_factor`]).
    pub moment_factor: f64,
    /// A rigid link's end: its `ψ'` slot is a moment, measured against a moment scale.
    pub rigid: bool,
}

impl EndSlot {
    /// `+1` at `u = 1`, `−1` at `u = 0`.
    pub fn sign(&self) -> f64 {
        if self.at_end { 1.0 } else { -1.0 }
    }

    /// Column of state component `comp` in `∂g/∂[q0, q1]` (`n` = stacked dimension).
    pub fn col(&self, n: usize, comp: usize) -> usize {
        if self.at_end { n + self.offset + comp } else { self.offset + comp }
    }
}

/// The shapes of equation a joint can contribute; each evaluates to `lhs − target`.
#[derive(Debug, Clone, PartialEq)]
pub enum Constraint {
    /// `factor · q[comp]` at one end (position, angle, curvature conditions).
    Component {
        /// The end.
        end: EndSlot,
        /// State component index.
        comp: usize,
        /// Multiplier (`sign · EI/L` for a moment, 1 otherwise).
        factor: f64,
    },
    /// `Σ sᵢ q_i[comp]` over ends: force balance along x (`comp = H`) or y (`comp = NU`).
    ForceSum {
        /// The joint's ends.
        ends: Vec<EndSlot>,
        /// `H` or `NU`.
        comp: usize,
    },
    /// Moment balance about `ends[0]`: `Σ sᵢ EIᵢ/Lᵢ ψ'ᵢ + Σ [(xᵢ − x₀) sᵢ νᵢ − (yᵢ − y₀) sᵢ hᵢ]`.
    MomentSum {
        /// The joint's ends (the first is the reference point).
        ends: Vec<EndSlot>,
    },
    /// `e(0) = 0` at a link start.
    AxialStart {
        /// The end.
        end: EndSlot,
    },
    /// `EA e'(1) − L (h cos ψ + ν sin ψ)(1)` at a link end.
    AxialEnd {
        /// The end.
        end: EndSlot,
    },
    /// The end lies on the line through `point` along unit `dir`: `(P − point) × dir`.
    OnLine {
        /// The end.
        end: EndSlot,
        /// A point of the line.
        point: Point2<f64>,
        /// Unit direction.
        dir: Unit<Vector2<f64>>,
    },
    /// The end's travel along the line through `point` along unit `dir`: `(P − point) · dir`
    /// (what a slider's stops limit).
    Along {
        /// The end.
        end: EndSlot,
        /// A point of the line.
        point: Point2<f64>,
        /// Unit direction.
        dir: Unit<Vector2<f64>>,
    },
    /// The end's gap to an obstacle, positive on its free side ([`Shape::gap`]).
    Gap {
        /// The end.
        end: EndSlot,
        /// The obstacle's shape.
        shape: Shape,
    },
    /// Force on the joint along `dir`: `s (h, ν) · dir` (a frictionless guide).
    ForceAlong {
        /// The end.
        end: EndSlot,
        /// Unit direction.
        dir: Unit<Vector2<f64>>,
    },
    /// `ψ_end − ψ_reference` (angles kept by a clamped plate or hub).
    AngleDiff {
        /// The end.
        end: EndSlot,
        /// The reference end.
        reference: EndSlot,
    },
    /// Clamped rigid offset, component `axis` (0: x, 1: y):
    /// `P_end − P_ref − d (cos, sin)(ψ_ref + beta)`.
    RigidOffset {
        /// The end.
        end: EndSlot,
        /// The reference end.
        reference: EndSlot,
        /// Distance between the two attachment points.
        d: f64,
        /// Direction of the offset relative to the reference end's tangent.
        beta: f64,
        /// 0 for x, 1 for y.
        axis: usize,
    },
    /// Revolute plate: `|P_end − P_ref| − d`.
    Distance {
        /// The end.
        end: EndSlot,
        /// The reference end.
        reference: EndSlot,
        /// Distance kept.
        d: f64,
    },
    /// Revolute plate, third and further ends, component `axis`:
    /// `P_end − P_ref − ratio · R(theta) (P_frame − P_ref)`.
    RigidFrame {
        /// The end.
        end: EndSlot,
        /// The reference end.
        reference: EndSlot,
        /// The end that fixes the plate's orientation.
        frame: EndSlot,
        /// `d_end / d_frame`.
        ratio: f64,
        /// Angle from the frame direction to this end's direction.
        theta: f64,
        /// 0 for x, 1 for y.
        axis: usize,
    },
    /// A clamp its link may wrap from onto an obstacle ([`crate::link::Lying`]): component
    /// `comp` (x, y or ψ) of the end's state (the lift-off's) less the surface's there, at arc
    /// `±(1 − σ) L` from the clamp point `origin` (`+` from a link's start) along the arc that
    /// leaves it at `angle` with `curvature`.
    Wrapped {
        /// The end.
        end: EndSlot,
        /// `X`, `Y` or `PSI`.
        comp: usize,
        /// The clamp point.
        origin: Point2<f64>,
        /// The link's tangent angle there (towards rising `u`).
        angle: f64,
        /// The surface's curvature along the link, 1/m.
        curvature: f64,
        /// The free fraction's index in the link state.
        sigma: usize,
    },
    /// `τ (ψ' − L κ)`: how much faster the end's tangent turns towards the obstacle (on the
    /// side `τ = ±1`, `+` its left) than the surface's (curvature `κ`): positive where the
    /// link would cut into it.
    CurvatureExcess {
        /// The end.
        end: EndSlot,
        /// The surface's curvature along the link, 1/m.
        curvature: f64,
        /// `+1` where the obstacle is on the link's left, `−1` on its right.
        side: f64,
    },
}

pub(super) fn get(e: &EndSlot, comp: usize, q0: &[f64], q1: &[f64]) -> f64 {
    if e.at_end { q1[e.offset + comp] } else { q0[e.offset + comp] }
}

/// End `e`'s position in the stacked end states `q0`, `q1`.
pub fn end_position(e: &EndSlot, q0: &[f64], q1: &[f64]) -> Point2<f64> {
    Point2::new(get(e, X, q0, q1), get(e, Y, q0, q1))
}

/// The left-hand side of a constraint.
pub fn eval_constraint(c: &Constraint, q0: &[f64], q1: &[f64]) -> f64 {
    match c {
        Constraint::Component { end, comp, factor } => factor * get(end, *comp, q0, q1),
        Constraint::ForceSum { ends, comp } => ends.iter().map(|e| e.sign() * get(e, *comp, q0, q1)).sum(),
        Constraint::MomentSum { ends } => {
            let r = end_position(&ends[0], q0, q1);
            ends.iter()
                .map(|e| {
                    let s = e.sign();
                    let arm = end_position(e, q0, q1) - r;
                    s * e.moment_factor * get(e, DPSI, q0, q1) + arm.x * s * get(e, NU, q0, q1)
                        - arm.y * s * get(e, H, q0, q1)
                })
                .sum()
        }
        Constraint::AxialStart { end } => get(end, E, q0, q1),
        Constraint::AxialEnd { end } => {
            let (s, c) = get(end, PSI, q0, q1).sin_cos();
            end.ea * get(end, DE, q0, q1) - end.length * (get(end, H, q0, q1) * c + get(end, NU, q0, q1) * s)
        }
        Constraint::OnLine { end, point, dir } => (end_position(end, q0, q1) - point).perp(dir),
        Constraint::Along { end, point, dir } => (end_position(end, q0, q1) - point).dot(dir),
        Constraint::Gap { end, shape } => shape.gap(end_position(end, q0, q1)),
        Constraint::ForceAlong { end, dir } => {
            end.sign() * (get(end, H, q0, q1) * dir.x + get(end, NU, q0, q1) * dir.y)
        }
        Constraint::AngleDiff { end, reference } => get(end, PSI, q0, q1) - get(reference, PSI, q0, q1),
        Constraint::RigidOffset { end, reference, d, beta, axis } => {
            let a = get(reference, PSI, q0, q1) + beta;
            let offset = if *axis == 0 { d * a.cos() } else { d * a.sin() };
            (end_position(end, q0, q1) - end_position(reference, q0, q1))[*axis] - offset
        }
        Constraint::Distance { end, reference, d } => {
            let v = end_position(end, q0, q1) - end_position(reference, q0, q1);
            v.x.hypot(v.y) - d
        }
        Constraint::RigidFrame { end, reference, frame, ratio, theta, axis } => {
            let r = end_position(reference, q0, q1);
            let rotated = UnitComplex::new(*theta) * (end_position(frame, q0, q1) - r);
            (end_position(end, q0, q1) - r)[*axis] - ratio * rotated[*axis]
        }
        Constraint::Wrapped { end, comp, origin, angle, curvature, sigma } => {
            let s = -end.sign() * (1.0 - get(end, *sigma, q0, q1)) * end.length;
            let surface = match *comp {
                PSI => angle + curvature * s,
                axis => origin[axis - X] + arc_chord(*angle, *curvature, s)[axis - X],
            };
            get(end, *comp, q0, q1) - surface
        }
        Constraint::CurvatureExcess { end, curvature, side } => {
            side * (get(end, DPSI, q0, q1) - curvature * end.length)
        }
    }
}

/// The natural unit of a constraint's residual: a length for positions, 1 for angles, and for
/// forces `max(EI/L², Aρ L² c_a)` (elastic or, in a time step, inertial), that times `L` for
/// moments.
pub(super) fn scale_of(c: &Constraint, ca: f64) -> f64 {
    let force = |e: &EndSlot| (e.ei / (e.length * e.length)).max(e.rho_a * e.length * e.length * ca);
    let moment = |e: &EndSlot| force(e) * e.length;
    match c {
        Constraint::Component { end, comp, factor } => {
            let unit = match *comp {
                X | Y | E => end.length,
                H | NU => force(end),
                DPSI if end.rigid => force(end) * end.length,
                _ => 1.0, // ψ and ψ' (= L/EI times a moment) are dimensionless
            };
            unit * factor.abs().max(f64::MIN_POSITIVE)
        }
        Constraint::ForceSum { ends, .. } => force(&ends[0]),
        Constraint::MomentSum { ends } => moment(&ends[0]),
        Constraint::AxialStart { end } => end.length,
        Constraint::AxialEnd { end } => moment(end),
        Constraint::ForceAlong { end, .. } => force(end),
        Constraint::AngleDiff { .. } | Constraint::CurvatureExcess { .. } => 1.0,
        Constraint::Wrapped { end, comp, .. } => {
            if *comp == PSI {
                1.0
            } else {
                end.length
            }
        }
        Constraint::OnLine { end, .. }
        | Constraint::Along { end, .. }
        | Constraint::Gap { end, .. }
        | Constraint::RigidOffset { end, .. }
        | Constraint::Distance { end, .. }
        | Constraint::RigidFrame { end, .. } => end.length,
    }
}

/// The pattern columns a constraint can depend on.
pub(super) fn columns_of(n: usize, c: &Constraint) -> Vec<usize> {
    let mut cols = match c {
        Constraint::Component { end, comp, .. } => vec![end.col(n, *comp)],
        Constraint::ForceSum { ends, comp } => ends.iter().map(|e| e.col(n, *comp)).collect(),
        Constraint::MomentSum { ends } => {
            ends.iter().flat_map(|e| [DPSI, H, NU, X, Y].into_iter().map(move |k| e.col(n, k))).collect()
        }
        Constraint::AxialStart { end } => vec![end.col(n, E)],
        Constraint::AxialEnd { end } => [PSI, H, NU, DE].iter().map(|&k| end.col(n, k)).collect(),
        Constraint::OnLine { end, .. } | Constraint::Along { end, .. } | Constraint::Gap { end, .. } => {
            vec![end.col(n, X), end.col(n, Y)]
        }
        Constraint::ForceAlong { end, .. } => vec![end.col(n, H), end.col(n, NU)],
        Constraint::AngleDiff { end, reference } => vec![end.col(n, PSI), reference.col(n, PSI)],
        Constraint::Wrapped { end, comp, sigma, .. } => vec![end.col(n, *comp), end.col(n, *sigma)],
        Constraint::CurvatureExcess { end, .. } => vec![end.col(n, DPSI)],
        Constraint::RigidOffset { end, reference, .. } => {
            vec![
                end.col(n, X),
                end.col(n, Y),
                reference.col(n, X),
                reference.col(n, Y),
                reference.col(n, PSI),
            ]
        }
        Constraint::Distance { end, reference, .. } => {
            vec![end.col(n, X), end.col(n, Y), reference.col(n, X), reference.col(n, Y)]
        }
        Constraint::RigidFrame { end, reference, frame, .. } => {
            [end, reference, frame].iter().flat_map(|e| [e.col(n, X), e.col(n, Y)]).collect()
        }
    };
    cols.sort_unstable();
    cols.dedup();
    cols
}
