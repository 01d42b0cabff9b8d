//! Systems shared by the benchmarks.

use gmsm_core::OdeSystem;

/// A system shaped like one link of the mechanism model at one time step: the statics of paper
/// Eq. 8 plus a Newmark-like inertia term `c (x − x_hist(u))` in the force equations, with
/// (`n = 8`) or without (`n = 6`) axial stretch. Not a validated model, only the same
/// arithmetic per right-hand side as the real one.
pub struct BeamLike {
    pub stretch: bool,
    length: f64,
    ei: f64,
    ea: f64,
    inertia: f64,
}

impl BeamLike {
    pub fn new(stretch: bool) -> Self {
        Self { stretch, length: 0.4, ei: 30.0, ea: 5e6, inertia: 2e3 }
    }
}

impl OdeSystem for BeamLike {
    fn dim(&self) -> usize {
        if self.stretch { 8 } else { 6 }
    }
    fn rhs(&self, u: f64, q: &[f64], dq: &mut [f64]) {
        let l = self.length;
        let (s, c) = q[0].sin_cos();
        let (h, nu) = (q[2], q[3]);
        let de = if self.stretch { q[7] } else { 0.0 };
        let (xh, yh) = (l * u, 0.05 * (3.0 * u).sin());
        dq[0] = q[1];
        dq[1] = -l * l / self.ei * (1.0 + de / l) * (nu * c - h * s);
        dq[2] = l * self.inertia * (q[4] - xh);
        dq[3] = l * self.inertia * (q[5] - yh);
        dq[4] = (l + de) * c;
        dq[5] = (l + de) * s;
        if self.stretch {
            dq[6] = q[7];
            dq[7] = l / self.ea * (dq[2] * c - h * s * q[1] + dq[3] * s + nu * c * q[1]);
        }
    }
}
