//! Checks for the implementors of the core's traits, for their tests: an analytic Jacobian
//! against forward differences ([`finite_difference_jacobian`],
//! [`finite_difference_boundary_jacobian`]), with the differences' own rounding allowed for.

use crate::ode::{OdeSystem, finite_difference_jacobian};
use crate::shooting::{BoundaryConditions, finite_difference_boundary_jacobian};

/// Whether `sys.jacobian` at `(u, q)` agrees with forward differences: every entry within
/// `rel · (1 + |J_ij|)`, plus what the difference itself rounds to, `4 ε |f_i| / h_j` (large in
/// the inertial rows of a time step, whose `f` is big and whose `J` is dominated by one entry).
/// `Err` names the first entry that does not.
pub fn check_jacobian<S: OdeSystem + ?Sized>(sys: &S, u: f64, q: &[f64], rel: f64) -> Result<(), String> {
    let n = sys.dim();
    let (mut analytic, mut differences, mut f) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n]);
    sys.jacobian(u, q, &mut analytic);
    finite_difference_jacobian(sys, u, q, &mut differences);
    sys.rhs(u, q, &mut f);
    for i in 0..n * n {
        let (row, col) = (i / n, i % n);
        let h = f64::EPSILON.sqrt() * q[col].abs().max(sys.typical_magnitude(col));
        let tol = rel * (1.0 + analytic[i].abs()) + 4.0 * f64::EPSILON * f[row].abs() / h;
        let off = (analytic[i] - differences[i]).abs();
        if off.is_nan() || off > tol {
            return Err(format!(
                "J[{row},{col}] = {} analytic, {} by differences",
                analytic[i], differences[i]
            ));
        }
    }
    Ok(())
}

/// Whether `bc.jacobian` at `(q0, q1)` agrees with forward differences on its pattern, every
/// entry within `rel · (1 + |J|)`. `Err` names the first entry that does not.
pub fn check_boundary_jacobian<B: BoundaryConditions + ?Sized>(
    bc: &B,
    q0: &[f64],
    q1: &[f64],
    rel: f64,
) -> Result<(), String> {
    let pattern = bc.pattern();
    let (mut analytic, mut differences) = (vec![0.0; pattern.len()], vec![0.0; pattern.len()]);
    bc.jacobian(q0, q1, &mut analytic);
    finite_difference_boundary_jacobian(bc, q0, q1, &pattern, &mut differences);
    for (k, &(r, c)) in pattern.iter().enumerate() {
        let off = (analytic[k] - differences[k]).abs();
        if off.is_nan() || off > rel * (1.0 + analytic[k].abs()) {
            return Err(format!("J[{r},{c}] = {} analytic, {} by differences", analytic[k], differences[k]));
        }
    }
    Ok(())
}
