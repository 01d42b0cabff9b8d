//! The geometrically exact planar link (paper Eq. 8) as a state-space ODE in arc length.
//!
//! State, `n = 6` without axial stretch, `n = 8` with it:
//! `[ψ, ψ', h, ν, x, y, e, e']` (indices [`PSI`] … [`DE`]), primes `d/du` on `u ∈ [0, 1]`.
//!
//! ```text
//! ψ'' = (L²/EI) [ Iρ ψ̈ − (1 + e'/L)(ν cos ψ − h sin ψ) ]
//! h'  = L (Aρ ẍ + σ1 ẋ − Aρ g_x − f_x(u))
//! ν'  = L (Aρ ÿ + σ2 ẏ − Aρ g_y − f_y(u))
//! x'  = (L + e') cos ψ,   y' = (L + e') sin ψ
//! e'' = (L/EA) (h cos ψ + ν sin ψ)'                       (expanded with the lines above)
//! ```
//!
//! In a time step the accelerations and velocities are affine in the unknown new position,
//! `ẅ = c_a w − r_w(u)`, `ẇ = c_v w − s_w(u)` (see [`crate::stepping`]), with the history terms
//! `r_w`, `s_w` stored on the RK4 half-step grid ([`InertiaTerms`]), loaded by the link itself
//! from the integrator's fields ([`LinkSystem::load_history`]). Statics drops them.
//!
//! A curved link ([`LinkProps::curvature`]) carries the elastic curvature `ψ' − L κ₀(u)` in the
//! `ψ'` slot, so the first row reads `dψ/du = slot + L κ₀(u)` and nothing else changes
//! ([`crate::shape`]).
//!
//! A rigid link ([`LinkProps::rigid`]) is the limit `EI → ∞` written in the internal moment
//! `m = EI ψ'/L`: its `ψ'` slot holds `m`, with `ψ' = 0` and `m' = L [Iρ ψ̈ − (ν cos ψ − h sin ψ)]`.
//! Its states are then polynomials in `u` of degree 3 at most (positions linear, forces quadratic,
//! the moment cubic), which RK4 integrates exactly: its position and the balances along it are
//! exact, with no stiffness to resolve.
//!
//! Which terms exist is fixed when the link is built ([`build_link`]): stretch, rotary inertia,
//! damping, gravity and inertia are const generic switches, so a link pays only for what it uses.
//!
//! | piece | file |
//! |---|---|
//! | where each quantity sits in the state | `layout.rs` |
//! | the link's properties | `props.rs` |
//! | the trait the solvers see, the history terms | `system.rs` |
//! | the ODE, its Jacobian, the variants and their choice | `ode.rs` |
//! | a time step's march in the deviation from the predicted shape | `shifted.rs` |
//! | a link whose end lies along a flat obstacle (statics) | `lying.rs` |

mod layout;
mod lying;
mod ode;
mod props;
mod shifted;
mod system;

pub use self::layout::{DE, DPSI, E, H, NU, PSI, X, Y};
pub use self::lying::{arc_chord, free_fraction, lying_length, lying_load, lying_load_parts, lying_state};
pub use self::ode::{Link, build_link};
pub use self::props::{Fibre, Fixed, LinkProps, Lying, PointLoad, Taper};
pub use self::system::{InertiaTerms, LinkSystem};

#[cfg(test)]
mod tests;
