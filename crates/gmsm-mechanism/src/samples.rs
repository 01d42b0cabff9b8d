//! Small standard boundary value problems, written directly as state-space ODEs, shared by the
//! tests, examples and benchmarks (they are library code so that all three solve the same thing).
//!
//! - [`Timoshenko`]: the paper's Example 1, linear with shear, state `[w, w', ψ, ψ']`.
//! - [`Elastica`]: the inextensible cantilever with dead end loads, state `[ψ, ψ', x, y]`,
//!   the nonlinear problem on which fourth-order convergence is shown.

use gmsm_core::{BoundaryConditions, OdeSystem};

use crate::reference::TimoshenkoCantilever;

/// The Timoshenko cantilever as an ODE in `u = x / L` with derivatives in `x`:
/// `q = [w, dw/dx, ψ, dψ/dx]`, `dq/du = L · [w', ψ' − f/κGA, ψ', −(κGA/EI)(w' − ψ)]`.
///
/// The system matrix is nilpotent (`A⁴ = 0`) and the load constant, so the solution is a
/// quartic in `u` and RK4, whose update is the Taylor series to fourth order, is exact for any
/// step: only round-off separates it from Eq. 14.
#[derive(Debug, Clone, Copy)]
pub struct Timoshenko(pub TimoshenkoCantilever);

impl OdeSystem for Timoshenko {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _u: f64, q: &[f64], dq: &mut [f64]) {
        let b = &self.0;
        dq[0] = b.length * q[1];
        dq[1] = b.length * (q[3] - b.distributed_load / b.kga);
        dq[2] = b.length * q[3];
        dq[3] = -b.length * b.kga / b.ei * (q[1] - q[2]);
    }
    fn has_analytic_jacobian(&self) -> bool {
        true
    }
    fn jacobian(&self, _u: f64, _q: &[f64], jac: &mut [f64]) {
        let (l, c) = (self.0.length, self.0.length * self.0.kga / self.0.ei);
        #[rustfmt::skip]
        jac.copy_from_slice(&[
            0.0, l,   0.0, 0.0,
            0.0, 0.0, 0.0, l,
            0.0, 0.0, 0.0, l,
            0.0, -c,  c,   0.0,
        ]);
    }
}

impl BoundaryConditions for Timoshenko {
    fn len(&self) -> usize {
        4
    }
    /// Clamped root `w(0) = ψ(0) = 0`; moment-free tip `ψ'(L) = 0`; tip shear `κGA(w' − ψ) = F`.
    fn residual(&self, q0: &[f64], q1: &[f64], g: &mut [f64]) {
        g[0] = q0[0];
        g[1] = q0[2];
        g[2] = q1[3];
        g[3] = self.0.kga * (q1[1] - q1[2]) - self.0.tip_force;
    }
    fn pattern(&self) -> Vec<(usize, usize)> {
        vec![(0, 0), (1, 2), (2, 4 + 3), (3, 4 + 1), (3, 4 + 2)]
    }
    fn jacobian(&self, _q0: &[f64], _q1: &[f64], values: &mut [f64]) {
        values.copy_from_slice(&[1.0, 1.0, 1.0, self.0.kga, -self.0.kga]);
    }
}

/// The inextensible planar elastica of unit length, clamped at the origin along `+x`, with a dead
/// force `(f_x, f_y)` and a moment `m` at the free end, all nondimensional
/// (`f = F L² / EI`, `m = M L / EI`).
///
/// State `[ψ, ψ', x, y]` in `u ∈ [0, 1]` (lengths in units of `L`); statics of paper Eq. 8 with
/// constant internal force `(h, ν) = (f_x, f_y)`: `ψ'' = −(f_y cos ψ − f_x sin ψ)`,
/// `x' = cos ψ`, `y' = sin ψ`. Boundary conditions: `ψ(0) = x(0) = y(0) = 0`, `ψ'(1) = m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elastica {
    /// Tip force along `x`, `F_x L² / EI`.
    pub fx: f64,
    /// Tip force along `y`, `F_y L² / EI`.
    pub fy: f64,
    /// Tip moment, `M L / EI`.
    pub moment: f64,
    /// Use the finite-difference Jacobian instead of the analytic one (for tests and benches).
    pub finite_difference: bool,
}

impl Elastica {
    /// A perpendicular tip force `α = P L² / EI`, the Bisshopp–Drucker problem.
    pub fn tip_force(alpha: f64) -> Self {
        Self { fx: 0.0, fy: alpha, moment: 0.0, finite_difference: false }
    }

    /// A pure end moment `m = M L / EI` (the beam bends into a circular arc of angle `m`).
    pub fn end_moment(m: f64) -> Self {
        Self { fx: 0.0, fy: 0.0, moment: m, finite_difference: false }
    }
}

impl OdeSystem for Elastica {
    fn dim(&self) -> usize {
        4
    }
    fn rhs(&self, _u: f64, q: &[f64], dq: &mut [f64]) {
        let (s, c) = q[0].sin_cos();
        dq[0] = q[1];
        dq[1] = -(self.fy * c - self.fx * s);
        dq[2] = c;
        dq[3] = s;
    }
    fn has_analytic_jacobian(&self) -> bool {
        !self.finite_difference
    }
    fn jacobian(&self, u: f64, q: &[f64], jac: &mut [f64]) {
        if self.finite_difference {
            return gmsm_core::finite_difference_jacobian(self, u, q, jac);
        }
        let (s, c) = q[0].sin_cos();
        jac.fill(0.0);
        jac[1] = 1.0;
        jac[4] = self.fy * s + self.fx * c;
        jac[8] = -s;
        jac[12] = c;
    }
}

impl BoundaryConditions for Elastica {
    fn len(&self) -> usize {
        4
    }
    fn residual(&self, q0: &[f64], q1: &[f64], g: &mut [f64]) {
        g[0] = q0[0];
        g[1] = q0[2];
        g[2] = q0[3];
        g[3] = q1[1] - self.moment;
    }
    fn pattern(&self) -> Vec<(usize, usize)> {
        vec![(0, 0), (1, 2), (2, 3), (3, 4 + 1)]
    }
    fn jacobian(&self, _q0: &[f64], _q1: &[f64], values: &mut [f64]) {
        values.fill(1.0);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gmsm_core::testing::{check_boundary_jacobian, check_jacobian};

    #[test]
    fn analytic_jacobians_match_finite_differences() {
        let e = Elastica { fx: -1.3, fy: 4.0, moment: 0.2, finite_difference: false };
        let q = [0.8, -0.4, 0.3, 0.2];
        check_jacobian(&e, 0.3, &q, 1e-6).unwrap();
        let t = Timoshenko(TimoshenkoCantilever {
            length: 1.5,
            ei: 2.0,
            kga: 30.0,
            distributed_load: 1.0,
            tip_force: 2.0,
        });
        check_jacobian(&t, 0.3, &q, 1e-6).unwrap();
        let q1 = [0.1, 0.2, 0.3, 0.4];
        for bc in [&e as &dyn BoundaryConditions, &t] {
            check_boundary_jacobian(bc, &q, &q1, 1e-6).unwrap();
        }
    }
}
