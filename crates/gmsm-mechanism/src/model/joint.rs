//! The joint kinds of a mechanism (paper Table 1 and Eq. 9) with their parameters and the
//! loads applied at joints, as a scene gives them; [`crate::joints`] turns each into its
//! equations.

use nalgebra::{Point2, Unit, Vector2};

use crate::inputs::Input;

/// A link end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EndRef {
    /// Link index.
    pub link: usize,
    /// `u = 1` when true.
    pub at_end: bool,
}

impl EndRef {
    /// Its arc-length parameter, 0 or 1.
    pub fn u(&self) -> f64 {
        if self.at_end { 1.0 } else { 0.0 }
    }
}

/// A value given in a scene: nothing, a constant, or an input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Load {
    /// Zero.
    None,
    /// A constant.
    Constant(f64),
    /// Input by index.
    Input(usize),
}

impl Load {
    /// Its value at time `t`.
    pub fn value(&self, inputs: &[Input], t: f64) -> f64 {
        match self {
            Load::None => 0.0,
            Load::Constant(v) => *v,
            Load::Input(i) => inputs[*i].value(t),
        }
    }
}

/// Rotation condition of a ground joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GroundRotation {
    /// Angle kept at its initial value.
    Clamped,
    /// Free rotation: no moment.
    Pinned,
    /// Angle driven by an input: `ψ = ψ_initial + φ(t) − φ(0)`.
    Angle(usize),
    /// Torque applied by an input.
    Torque(usize),
}

/// Rotation of the link end on a slider.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SliderRotation {
    /// Pin on the slider block.
    Pinned,
    /// Rigidly attached to the (non-rotating) block.
    Clamped,
}

/// How link ends sit on a rigid plate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlateRotation {
    /// Angles between the ends kept.
    Clamped,
    /// Each end pinned to the plate.
    Revolute,
}

/// Joint kinds (paper Table 1 and Eq. 9).
#[derive(Debug, Clone, PartialEq)]
pub enum JointKind {
    /// Fixed to ground at `at`.
    Ground {
        /// Ground point.
        at: Point2<f64>,
        /// Rotation condition.
        rotation: GroundRotation,
    },
    /// A free end with applied force and moment.
    Free {
        /// `[F_x, F_y]`.
        force: [Load; 2],
        /// Applied moment.
        moment: Load,
        /// A follower force `[F_t, F_n]` along the end's tangent and left normal, turning with
        /// them (N): not conservative.
        follower: [f64; 2],
    },
    /// A massless slider on the line through `at` along `axis`.
    Slider {
        /// A point of the guide.
        at: Point2<f64>,
        /// Guide direction.
        axis: Unit<Vector2<f64>>,
        /// Pin or clamp on the block.
        rotation: SliderRotation,
        /// Applied force along the axis.
        force: Load,
    },
    /// A massless rigid plate joining link ends (a point joint when the ends coincide).
    Plate {
        /// Clamped or revolute ends.
        rotation: PlateRotation,
        /// Applied force.
        force: [Load; 2],
        /// Applied moment.
        moment: Load,
    },
}

/// A rigid body lumped at a joint (a slider block, a payload, a hub, a plate's own mass): what
/// it adds to the joint's force and moment balance is its inertia and its weight.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Body {
    /// Mass, kg.
    pub mass: f64,
    /// Rotary inertia about the centre of mass, kg m².
    pub inertia: f64,
    /// The centre of mass at assembly, from the joint's point (its first end): it turns with the
    /// joint (the first end's tangent on a weld, plate or free end).
    pub center_of_mass: Vector2<f64>,
}

/// A torsional spring and viscous damper (the pseudo-rigid-body model of a flexure): between
/// the two ends of a pin, or between a ground joint's end and the ground.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TorsionSpring {
    /// Stiffness, N m/rad.
    pub stiffness: f64,
    /// Damping, N m s/rad.
    pub damping: f64,
    /// The relative rotation from assembly at which the spring is unloaded, rad.
    pub rest_angle: f64,
}

/// Where a linear spring's second end is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpringEnd {
    /// A link end.
    End(EndRef),
    /// A fixed point of the ground.
    Anchor(Point2<f64>),
}

/// A linear spring and viscous damper between a link end and another link end or a ground
/// point: the force `k (ℓ − ℓ₀) + c ℓ̇` along the line between them acts on the joints there.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearSpring {
    /// Name, for messages.
    pub name: String,
    /// The first end.
    pub from: EndRef,
    /// The second end.
    pub to: SpringEnd,
    /// Stiffness, N/m.
    pub stiffness: f64,
    /// Damping, N s/m.
    pub damping: f64,
    /// Unloaded length, m.
    pub rest_length: f64,
}

/// The limits of a joint's free coordinate, from its value at assembly: a free ground joint's
/// end angle (rad), a slider's travel along its axis (m), a pin's rotation of its second end
/// against its first (rad). Either may be infinite (one stop). Between them the joint is free;
/// at one, the stop pushes back with whatever force keeps the coordinate there, and only away
/// from the limit: a unilateral constraint, exact in the Newton solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stops {
    /// The lower limit (at most 0).
    pub lower: f64,
    /// The upper limit (at least 0).
    pub upper: f64,
}

/// A joint and the link ends it joins.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpec {
    /// Name.
    pub name: String,
    /// Kind and parameters.
    pub kind: JointKind,
    /// The link ends.
    pub ends: Vec<EndRef>,
    /// A lumped body at the joint.
    pub body: Option<Body>,
    /// A torsional spring at the joint.
    pub spring: Option<TorsionSpring>,
    /// Stops on its free coordinate.
    pub stops: Option<Stops>,
    /// The obstacle (index into [`crate::model::Model::obstacles`]) that a free joint's end may
    /// touch: a point contact, its gap and normal force complementary (and with the obstacle's
    /// friction, Coulomb's law along the surface).
    pub touches: Option<usize>,
    /// The obstacle a clamped ground joint holds its link on, and which the link may wrap
    /// onto from there in statics (`wraps`; [`crate::link::Lying`]).
    pub wraps: Option<usize>,
    /// Newton's coefficient of restitution of its stops' or its contact's impacts in a run
    /// (0: the impact stops the rigid-body motion against the limit; 1: it reverses it whole).
    pub restitution: f64,
    /// Its forces and moments act at full value all along a load path (not named by
    /// `[path] loads`).
    pub fixed_load: bool,
}

impl JointKind {
    /// Whether the joint holds its ends to the ground (a mechanism must reach one).
    pub fn is_grounding(&self) -> bool {
        matches!(self, JointKind::Ground { .. } | JointKind::Slider { .. })
    }
}
