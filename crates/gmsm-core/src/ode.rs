//! The state-space ODE abstraction: `q' = f(u, q)`.
//!
//! The marching variable is called `u` (arc length in gmsm's beams, but nothing here knows
//! that). A system supplies its dimension and an in-place right-hand side; everything else is
//! optional. The Jacobian `∂f/∂q` defaults to forward differences, so a system that provides an
//! analytic one (and says so through [`OdeSystem::has_analytic_jacobian`]) speeds up the
//! variational march without any other code changing.
//!
//! Several independent systems marched side by side (ℓ links, each with its own `f_i`) are
//! handed to the shooting solver as a slice, which exploits that their state-transition
//! matrices are block diagonal.

use crate::error::Error;
use crate::march::March;
use crate::stats::MarchStats;

/// The product `J(u, q) · Φ` one stage of the variational march asks for: `Φ` row-major
/// `n × n`, the product into `out`, and `n × n` of `scratch` for a system that forms `J`
/// densely.
pub struct TangentProduct<'a> {
    /// `Φ`.
    pub phi: &'a [f64],
    /// `J · Φ`, written.
    pub out: &'a mut [f64],
    /// Scratch (`n × n`).
    pub scratch: &'a mut [f64],
}

/// A first-order system `q' = f(u, q)` of fixed dimension.
pub trait OdeSystem {
    /// Number of states.
    fn dim(&self) -> usize;

    /// Writes `f(u, q)` into `dq`. Both slices have length [`dim`](Self::dim).
    fn rhs(&self, u: f64, q: &[f64], dq: &mut [f64]);

    /// `true` when [`jacobian`](Self::jacobian) is analytic rather than the finite-difference
    /// default. Only informational (statistics, reports).
    fn has_analytic_jacobian(&self) -> bool {
        false
    }

    /// Writes `∂f/∂q` at `(u, q)` into `jac`, row-major (`jac[i * dim + j] = ∂f_i/∂q_j`).
    ///
    /// The default uses forward differences with increments scaled per component by
    /// [`typical_magnitude`](Self::typical_magnitude).
    fn jacobian(&self, u: f64, q: &[f64], jac: &mut [f64]) {
        finite_difference_jacobian(self, u, q, jac);
    }

    /// `f(u, q)` and `∂f/∂q` together, as the variational march needs them. The default calls
    /// [`rhs`](Self::rhs) and [`jacobian`](Self::jacobian); a system whose two share work (the
    /// sine and cosine of an angle, say) overrides it.
    fn rhs_and_jacobian(&self, u: f64, q: &[f64], dq: &mut [f64], jac: &mut [f64]) {
        self.rhs(u, q, dq);
        self.jacobian(u, q, jac);
    }

    /// `f(u, q)` into `dq` and the product `J(u, q) · Φ` into `t.out`: one stage of the
    /// variational march. The default forms the dense Jacobian in `t.scratch`; a system with a
    /// sparse one overrides this.
    fn rhs_and_tangent(&self, u: f64, q: &[f64], dq: &mut [f64], t: TangentProduct<'_>) {
        self.rhs_and_jacobian(u, q, dq, t.scratch);
        mat_mul(self.dim(), t.scratch, t.phi, t.out);
    }

    /// Classical RK4 (with the variational equations when `job` carries a `Φ`), by
    /// [`rk4`](crate::march::rk4). Not meant to be overridden: the default is compiled for each
    /// implementing type, so the right-hand side inlines into the march loop and a caller
    /// holding a `dyn OdeSystem` pays one virtual call per march instead of four per RK4 step.
    fn march(&self, job: March<'_>) -> Result<MarchStats, Error> {
        crate::march::rk4(self, job)
    }

    /// Magnitude below which component `i` counts as "about zero" when choosing a
    /// finite-difference increment. The default 1 suits O(1) states; a component that lives
    /// around 1e-5 (an axial extension) should say so.
    fn typical_magnitude(&self, i: usize) -> f64 {
        let _ = i;
        1.0
    }
}

/// References and boxes of systems are systems (so a slice of `Box<dyn OdeSystem>` can be
/// shot as well as a slice of concrete systems).
macro_rules! delegate_ode_system {
    ($($ty:ty),*) => {$(
        impl<S: OdeSystem + ?Sized> OdeSystem for $ty {
            fn dim(&self) -> usize {
                (**self).dim()
            }
            fn rhs(&self, u: f64, q: &[f64], dq: &mut [f64]) {
                (**self).rhs(u, q, dq)
            }
            fn has_analytic_jacobian(&self) -> bool {
                (**self).has_analytic_jacobian()
            }
            fn jacobian(&self, u: f64, q: &[f64], jac: &mut [f64]) {
                (**self).jacobian(u, q, jac)
            }
            fn rhs_and_jacobian(&self, u: f64, q: &[f64], dq: &mut [f64], jac: &mut [f64]) {
                (**self).rhs_and_jacobian(u, q, dq, jac)
            }
            fn rhs_and_tangent(&self, u: f64, q: &[f64], dq: &mut [f64], t: TangentProduct<'_>) {
                (**self).rhs_and_tangent(u, q, dq, t)
            }
            fn march(&self, job: March<'_>) -> Result<MarchStats, Error> {
                (**self).march(job)
            }
            fn typical_magnitude(&self, i: usize) -> f64 {
                (**self).typical_magnitude(i)
            }
        }
    )*};
}

delegate_ode_system!(&S, Box<S>);

/// `c = a b` for row-major `n × n` matrices, skipping the zeros of `a` (Jacobians are sparse).
#[inline]
pub(crate) fn mat_mul(n: usize, a: &[f64], b: &[f64], c: &mut [f64]) {
    c[..n * n].fill(0.0);
    for i in 0..n {
        for k in 0..n {
            let aik = a[i * n + k];
            if aik != 0.0 {
                let (brow, crow) = (&b[k * n..(k + 1) * n], &mut c[i * n..(i + 1) * n]);
                for (cj, bj) in crow.iter_mut().zip(brow) {
                    *cj += aik * bj;
                }
            }
        }
    }
}

/// Forward-difference Jacobian of `sys` at `(u, q)`, row-major into `jac`.
///
/// The increment for component `j` is `√ε · max(|q_j|, typical_magnitude(j))`, the usual
/// compromise between truncation and cancellation error (about 8 correct digits).
pub fn finite_difference_jacobian<S: OdeSystem + ?Sized>(sys: &S, u: f64, q: &[f64], jac: &mut [f64]) {
    let n = sys.dim();
    let mut f0 = vec![0.0; n];
    let mut f1 = vec![0.0; n];
    let mut qp = q.to_vec();
    sys.rhs(u, q, &mut f0);
    for j in 0..n {
        let h = f64::EPSILON.sqrt() * q[j].abs().max(sys.typical_magnitude(j));
        qp[j] = q[j] + h;
        // The representable increment, not the intended one, is what the difference divides by.
        let h = qp[j] - q[j];
        sys.rhs(u, &qp, &mut f1);
        for i in 0..n {
            jac[i * n + j] = (f1[i] - f0[i]) / h;
        }
        qp[j] = q[j];
    }
}

/// A system from a closure, for users who would rather not implement [`OdeSystem`].
///
/// ```
/// use gmsm_core::{FnSystem, OdeSystem};
/// // Harmonic oscillator q = [x, v].
/// let sys = FnSystem::new(2, |_u, q: &[f64], dq: &mut [f64]| {
///     dq[0] = q[1];
///     dq[1] = -q[0];
/// });
/// let mut dq = [0.0; 2];
/// sys.rhs(0.0, &[1.0, 0.0], &mut dq);
/// assert_eq!(dq, [0.0, -1.0]);
/// ```
pub struct FnSystem<F> {
    dim: usize,
    f: F,
}

impl<F: Fn(f64, &[f64], &mut [f64])> FnSystem<F> {
    /// A system of `dim` states with right-hand side `f(u, q, dq)`.
    pub fn new(dim: usize, f: F) -> Self {
        Self { dim, f }
    }

    /// Adds an analytic Jacobian `j(u, q, jac)` (row-major).
    pub fn with_jacobian<J: Fn(f64, &[f64], &mut [f64])>(self, j: J) -> FnSystemWithJacobian<F, J> {
        FnSystemWithJacobian { inner: self, j }
    }
}

impl<F: Fn(f64, &[f64], &mut [f64])> OdeSystem for FnSystem<F> {
    fn dim(&self) -> usize {
        self.dim
    }
    fn rhs(&self, u: f64, q: &[f64], dq: &mut [f64]) {
        (self.f)(u, q, dq)
    }
}

/// A closure system with an analytic Jacobian; built by [`FnSystem::with_jacobian`].
pub struct FnSystemWithJacobian<F, J> {
    inner: FnSystem<F>,
    j: J,
}

impl<F, J> OdeSystem for FnSystemWithJacobian<F, J>
where
    F: Fn(f64, &[f64], &mut [f64]),
    J: Fn(f64, &[f64], &mut [f64]),
{
    fn dim(&self) -> usize {
        self.inner.dim
    }
    fn rhs(&self, u: f64, q: &[f64], dq: &mut [f64]) {
        (self.inner.f)(u, q, dq)
    }
    fn has_analytic_jacobian(&self) -> bool {
        true
    }
    fn jacobian(&self, u: f64, q: &[f64], jac: &mut [f64]) {
        (self.j)(u, q, jac)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finite_differences_match_an_analytic_jacobian() {
        let f = |_u: f64, q: &[f64], dq: &mut [f64]| {
            dq[0] = q[0].sin() * q[1];
            dq[1] = q[1] * q[1] - 1e-5 * q[0];
        };
        let j = |_u: f64, q: &[f64], jac: &mut [f64]| {
            jac.copy_from_slice(&[q[0].cos() * q[1], q[0].sin(), -1e-5, 2.0 * q[1]]);
        };
        let sys = FnSystem::new(2, f).with_jacobian(j);
        let q = [0.7, -1.3];
        let (mut exact, mut fd) = ([0.0; 4], [0.0; 4]);
        sys.jacobian(0.0, &q, &mut exact);
        finite_difference_jacobian(&sys, 0.0, &q, &mut fd);
        for (a, b) in exact.iter().zip(&fd) {
            assert!((a - b).abs() < 1e-7 * (1.0 + a.abs()), "{a} vs {b}");
        }
        assert!(sys.has_analytic_jacobian());
    }
}
