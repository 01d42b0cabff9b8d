//! Initial velocities: a mechanism that starts moving (a crank driven at speed from `t = 0`,
//! links given a velocity in `[[initial.velocity]]`) starts with the velocity field its joints
//! imply, not at rest with a jump at the drive.
//!
//! Each link moves as a rigid body at `t = 0`: `v(u) = v₀ + ω × (r(u) − r₀)`, `ψ̇ = ω`, three
//! unknowns `z = (v₀x, v₀y, ω)` per link. The time derivative of every position and angle
//! condition of the joints, `∂g/∂q · q̇ = ṫarget` (an angle input's rate, zero otherwise), and
//! the velocities given are linear in `z`. Motions they leave free start as slowly as the joints
//! allow: `z` is the solution of least kinetic energy, `min zᵀ M z` subject to them (`M` the links'
//! rigid-body mass matrices), by the SVD of the constraints in the metric of `M`. Velocities given
//! that contradict the joints are an error.

use faer::Mat;
use gmsm_core::linalg::least_norm_solution;
use nalgebra::{Matrix3, Vector3};

use super::state::RunState;
use crate::error::SimError;
use crate::grid::{simpson, simpson_weight};
use crate::joints::{Equation, JointSet, eval_constraint, is_kinematic};
use crate::link::{PSI, X, Y};
use crate::model::Model;
use crate::observe::Configuration;

/// `(v₀x, v₀y, ω)` of one link at `t = 0`.
pub(super) type RigidVelocity = [f64; 3];

/// Whether the scene starts moving: an angle input with a rate at `t = 0`, or velocities given.
/// A torque or force input's rate is no motion: only position and angle conditions count (the
/// slider crank's sine torque must leave its start untouched).
pub(super) fn starts_moving(model: &Model, joints: &JointSet) -> bool {
    let driven_at_speed = |e: &Equation| {
        is_kinematic(&e.constraint) && e.target.input.is_some_and(|i| model.inputs[i].initial_rate() != 0.0)
    };
    !model.initial_velocities.is_empty() || joints.equations().iter().any(driven_at_speed)
}

/// The velocities at the boundaries, stacked like the states, of links moving as `z`.
fn boundary_velocities(model: &Model, q0: &[f64], q1: &[f64], z: &[RigidVelocity]) -> (Vec<f64>, Vec<f64>) {
    let offsets = model.offsets();
    let (mut v0, mut v1) = (vec![0.0; q0.len()], vec![0.0; q1.len()]);
    for (i, [vx, vy, w]) in z.iter().copied().enumerate() {
        let o = offsets[i];
        let (x0, y0) = (q0[o + X], q0[o + Y]);
        for (q, v) in [(q0, &mut v0), (q1, &mut v1)] {
            v[o + X] = vx - w * (q[o + Y] - y0);
            v[o + Y] = vy + w * (q[o + X] - x0);
            v[o + PSI] = w;
        }
    }
    (v0, v1)
}

/// The rigid-body mass matrix of link `i` in `z` (velocity of its start and ω), for the
/// kinetic energy `½ zᵀ M z`.
fn link_mass_matrix(model: &Model, q0: &[f64], q1: &[f64], i: usize) -> Matrix3<f64> {
    let (spec, o) = (&model.links[i], model.offsets()[i]);
    let p = &spec.props;
    let rot = if p.rotary_inertia { p.rho_i * p.length } else { 0.0 };
    // The mass, the centre from the start, and the inertia about the start: of the chord for a
    // straight uniform link; of the unstressed shape (and the section along it), turned with the
    // start's tangent, for a curved or tapered one.
    let (m, gx, gy, i0) = if p.curvature.is_straight() && p.taper.is_none() {
        let m = p.rho_a * p.length;
        let (gx, gy) = (0.5 * (q1[o + X] - q0[o + X]), 0.5 * (q1[o + Y] - q0[o + Y]));
        (m, gx, gy, m * p.length * p.length / 3.0 + rot)
    } else {
        let points = 129;
        let u = |k: usize| k as f64 / (points - 1) as f64;
        let r = |k: usize| spec.position(u(k)) - spec.start;
        let simpson = |f: &dyn Fn(usize) -> f64| simpson(points, f);
        // Mass and rotary inertia per length relative to u = 0.
        let (fa, fi) = (|k: usize| p.section_ratios(u(k)).0, |k: usize| p.section_ratios(u(k)).1);
        let per_length = p.rho_a * p.length;
        let m = per_length * simpson(&fa);
        let g = nalgebra::Vector2::new(simpson(&|k| fa(k) * r(k).x), simpson(&|k| fa(k) * r(k).y))
            * (per_length / m);
        let g = nalgebra::UnitComplex::new(q0[o + PSI] - spec.angle) * g;
        let i0 = per_length * simpson(&|k| fa(k) * r(k).norm_squared()) + rot * simpson(&fi);
        (m, g.x, g.y, i0)
    };
    Matrix3::new(m, 0.0, -m * gy, 0.0, m, m * gx, -m * gy, m * gx, i0)
}

/// The links' rigid velocities at `t = 0` in configuration `state` (module docs).
pub(super) fn initial_velocities(
    model: &Model,
    joints: &JointSet,
    state: &RunState,
) -> Result<Vec<RigidVelocity>, SimError> {
    let (q0, q1) = state.boundary_states(model.links.len());
    let unknowns = 3 * model.links.len();
    // Each row: a linear functional of z and its value.
    let mut rows = kinematic_rows(model, joints, &q0, &q1, true);
    for given in &model.initial_velocities {
        let mut pick = |k: usize, value: f64| {
            let mut row = vec![0.0; unknowns];
            row[3 * given.link + k] = 1.0;
            rows.push((row, value));
        };
        if let Some(v) = given.velocity {
            pick(0, v.x);
            pick(1, v.y);
        }
        if let Some(w) = given.omega {
            pick(2, w);
        }
    }
    let a = Mat::from_fn(rows.len(), unknowns, |r, c| rows[r].0[c]);
    let b: Vec<f64> = rows.iter().map(|r| r.1).collect();
    let m = block_diagonal(
        &(0..model.links.len()).map(|i| link_mass_matrix(model, &q0, &q1, i)).collect::<Vec<_>>(),
    );
    let setup = |message: String| SimError::Setup(format!("initial velocities: {message}"));
    let z = least_norm_solution(a.as_ref(), &b, m.as_ref())
        .map_err(|e| setup(format!("the links' rigid-body mass matrix as the metric: {e}")))?;
    let misfit = (0..rows.len())
        .map(|r| (rows[r].0.iter().zip(&z).map(|(a, z)| a * z).sum::<f64>() - b[r]).abs())
        .fold(0.0f64, f64::max);
    let b_max = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if misfit > 1e-8 * (1.0 + b_max) {
        return Err(setup(format!(
            "the velocities given contradict the joints (a joint condition is violated at a rate of {misfit:.3e}): \
             give fewer of them, or ones the joints allow"
        )));
    }
    Ok((0..model.links.len()).map(|i| [z[3 * i], z[3 * i + 1], z[3 * i + 2]]).collect())
}

/// Gives the run state's history the velocities `z`: every point of every link, and every
/// lumped coordinate (by its derivative along the motion).
pub(super) fn apply_velocities(model: &Model, joints: &JointSet, state: &mut RunState, z: &[RigidVelocity]) {
    for (s, &[vx, vy, w]) in state.links.iter_mut().zip(z) {
        let (x0, y0) = (s.x.w[0], s.y.w[0]);
        for k in 0..s.x.w.len() {
            s.x.v[k] = vx - w * (s.y.w[k] - y0);
            s.y.v[k] = vy + w * (s.x.w[k] - x0);
            s.psi.v[k] = w;
        }
    }
    let rates = lumped_rates(model, joints, state, z);
    for (f, r) in state.lumped.iter_mut().zip(rates) {
        f.v[0] = r;
    }
}

/// The time derivative of every position and angle condition of the joints as a row in `z`
/// (module docs), with its value: an angle input's rate at `t = 0` when `rates`, else 0.
fn kinematic_rows(
    model: &Model,
    joints: &JointSet,
    q0: &[f64],
    q1: &[f64],
    rates: bool,
) -> Vec<(Vec<f64>, f64)> {
    let unit = |k: usize| {
        let mut z = vec![[0.0; 3]; model.links.len()];
        z[k / 3][k % 3] = 1.0;
        boundary_velocities(model, q0, q1, &z)
    };
    let basis: Vec<(Vec<f64>, Vec<f64>)> = (0..3 * model.links.len()).map(unit).collect();
    let h = 1e-7 * (1.0 + q0.iter().chain(q1).fold(0.0f64, |m, v| m.max(v.abs())));
    joints
        .equations()
        .iter()
        .filter(|e| is_kinematic(&e.constraint))
        .map(|e| {
            // The directional derivative of the constraint along each unit motion.
            let row = basis
                .iter()
                .map(|(d0, d1)| {
                    let shifted = |s: f64| {
                        let a: Vec<f64> = q0.iter().zip(d0).map(|(q, d)| q + s * h * d).collect();
                        let b: Vec<f64> = q1.iter().zip(d1).map(|(q, d)| q + s * h * d).collect();
                        eval_constraint(&e.constraint, &a, &b)
                    };
                    (shifted(1.0) - shifted(-1.0)) / (2.0 * h)
                })
                .collect();
            let rate = match e.target.input {
                Some(i) if rates => e.target.scale * model.inputs[i].initial_rate(),
                _ => 0.0,
            };
            (row, rate)
        })
        .collect()
}

/// The 3 × 3 blocks on the diagonal of one matrix.
fn block_diagonal(blocks: &[Matrix3<f64>]) -> Mat<f64> {
    let mut m = Mat::<f64>::zeros(3 * blocks.len(), 3 * blocks.len());
    for (i, b) in blocks.iter().enumerate() {
        for (r, c) in (0..3).flat_map(|r| (0..3).map(move |c| (r, c))) {
            m[(3 * i + r, 3 * i + c)] = b[(r, c)];
        }
    }
    m
}

/// The part of a history offset `d` (the jerk of `Simulation::initial_jerk`: the links' x, y,
/// ψ arrays on the half-step grid, then one per lumped coordinate) that the constraints act on
/// (smooth_start.rs), in the same layout. Per link the best rigid fit of `d` in the metric of the
/// link's kinetic energy (one quadrature for the fit and the metric, so that an offset that is a
/// rigid motion is fitted whole); the fits projected in that metric onto the rigid motions that
/// keep every joint condition with the inputs held are free. What remains of a rigid link's
/// offset is constrained, and a lumped coordinate's offset less its rate along the free motion.
/// An elastic link's is taken as free whole: the dynamics decide its bending, and which part of
/// its motion its ends and its inextensibility fix is not a rigid fit's to say (a cantilever's
/// ringing has a rigid fit, yet the clamp fixes every rigid motion).
pub(super) fn constrained_part(
    model: &Model,
    joints: &JointSet,
    state: &RunState,
    d: &[Vec<f64>],
) -> Result<Vec<Vec<f64>>, SimError> {
    let (q0, q1) = state.boundary_states(model.links.len());
    let mut blocks = Vec::new();
    let mut fit = Vec::new();
    for (i, s) in state.links.iter().enumerate() {
        let p = &model.links[i].props;
        let (x0, y0, n) = (s.x.w[0], s.y.w[0], s.x.w.len());
        let (mut m, mut momentum) = (Matrix3::<f64>::zeros(), Vector3::<f64>::zeros());
        for k in 0..n {
            let u = k as f64 / (n - 1) as f64;
            let (fa, fi) = p.section_ratios(u);
            let w = simpson_weight(k, n) * p.length;
            let (mass, rot) = (w * p.rho_a * fa, if p.rotary_inertia { w * p.rho_i * fi } else { 0.0 });
            // The rigid field at the point per unit of (v0x, v0y, ω): x, y, then ψ.
            let g = [
                Vector3::new(1.0, 0.0, -(s.y.w[k] - y0)),
                Vector3::new(0.0, 1.0, s.x.w[k] - x0),
                Vector3::new(0.0, 0.0, 1.0),
            ];
            for (f, (g, weight)) in g.iter().zip([mass, mass, rot]).enumerate() {
                m += weight * g * g.transpose();
                momentum += weight * g * d[3 * i + f][k];
            }
        }
        fit.extend(m.try_inverse().map_or(Vector3::zeros(), |inv| inv * momentum).iter().copied());
        blocks.push(m);
    }
    let rows = kinematic_rows(model, joints, &q0, &q1, false);
    let free: Vec<f64> = if rows.is_empty() {
        fit.clone()
    } else {
        let a = Mat::from_fn(rows.len(), fit.len(), |r, c| rows[r].0[c]);
        let violation: Vec<f64> =
            rows.iter().map(|(row, _)| row.iter().zip(&fit).map(|(a, z)| a * z).sum()).collect();
        let correction = least_norm_solution(a.as_ref(), &violation, block_diagonal(&blocks).as_ref())
            .map_err(|e| SimError::Setup(format!("smooth start: the free motions' projection: {e}")))?;
        fit.iter().zip(&correction).map(|(f, c)| f - c).collect()
    };
    let rigid = |z: &[f64], s: &super::state::LinkState, k: usize| -> [f64; 3] {
        let (rx, ry) = (s.x.w[k] - s.x.w[0], s.y.w[k] - s.y.w[0]);
        [z[0] - z[2] * ry, z[1] + z[2] * rx, z[2]]
    };
    let mut out = Vec::with_capacity(d.len());
    for (i, s) in state.links.iter().enumerate() {
        let (fit, free) = (&fit[3 * i..3 * i + 3], &free[3 * i..3 * i + 3]);
        for f in 0..3 {
            out.push(
                (0..s.x.w.len())
                    .map(|k| {
                        let whole =
                            if model.links[i].props.rigid { d[3 * i + f][k] } else { rigid(fit, s, k)[f] };
                        whole - rigid(free, s, k)[f]
                    })
                    .collect(),
            );
        }
    }
    let free: Vec<RigidVelocity> = free.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    let rates = lumped_rates(model, joints, state, &free);
    out.extend(d[3 * model.links.len()..].iter().zip(rates).map(|(d, r)| vec![d[0] - r]));
    Ok(out)
}

/// Every lumped coordinate's rate along the links' rigid motion `z` (by central differences).
fn lumped_rates(model: &Model, joints: &JointSet, state: &RunState, z: &[RigidVelocity]) -> Vec<f64> {
    if state.lumped.is_empty() {
        return Vec::new();
    }
    let (q0, q1) = state.boundary_states(model.links.len());
    let (d0, d1) = boundary_velocities(model, &q0, &q1, z);
    let h = 1e-7;
    let near: Vec<f64> = state.lumped.iter().map(|f| f.w[0]).collect();
    let at = |s: f64| {
        let a: Vec<f64> = q0.iter().zip(&d0).map(|(q, d)| q + s * h * d).collect();
        let b: Vec<f64> = q1.iter().zip(&d1).map(|(q, d)| q + s * h * d).collect();
        joints.lumped().values(&a, &b, &near)
    };
    let (plus, minus) = (at(1.0), at(-1.0));
    plus.iter().zip(&minus).map(|(p, m)| (p - m) / (2.0 * h)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builtin;

    #[test]
    fn only_a_drive_at_speed_or_a_velocity_given_starts_a_mechanism_moving() {
        // The slider crank's sine torque has a rate at t = 0, but a torque is no motion: its
        // start must stay the paper's (bit for bit: scripts/compare_outputs.py).
        for (name, moving) in [("slider_crank", false), ("chain", false), ("flexible_slider_crank", true)] {
            let model = builtin::load(name).unwrap();
            assert_eq!(starts_moving(&model, &JointSet::of(&model)), moving, "{name}");
        }
    }
}
