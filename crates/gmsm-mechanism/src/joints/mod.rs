//! Joint equations: the terminal constraints `g(q(0), q(1)) = 0` of a mechanism (paper Eq. 9
//! and Table 1).
//!
//! | piece | file |
//! |---|---|
//! | the shapes of equation (position, angle, balance, rigid offsets), their units and columns | `constraint.rs` |
//! | the set of a mechanism's equations as one `BoundaryConditions`, targets that follow time | `set.rs` |
//! | the joint library: joint kind → equations, holds, the equation count check | `library.rs` |
//! | lumped bodies and springs at joints: their coordinates in time and the terms they add | `lumped.rs` |
//! | a touching end that lies along a flat obstacle: its carried load and its lift-off | `lying.rs` |
//!
//! Targets that move with time (an input angle, a torque, a held displacement) are refreshed by
//! [`JointSet::set_time`] before each solve.

mod constraint;
mod library;
mod lumped;
mod lying;
mod set;

pub use self::constraint::{Constraint, EndSlot, end_position, eval_constraint};
pub use self::library::{
    CountMismatch, check_equation_counts, is_kinematic, joint_equations, moving_joints, rigid_mobility,
};
pub use self::lumped::{
    Coordinate, Lumped, LumpedBody, LumpedLinearSpring, LumpedSpring, Rotation, SpringForce, SpringPart, Term,
};
pub use self::lying::LyingEnd;
pub(crate) use self::set::central_differences;
pub use self::set::{ContactRow, Equation, Friction, JointSet, Side, Stop, Target, Unilateral};
