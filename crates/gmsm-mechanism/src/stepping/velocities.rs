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
use crate::integrator::Field;
use crate::joints::{Equation, JointSet, eval_constraint, is_kinematic};
use crate::link::{PSI, X, Y};
use crate::model::Model;
use crate::observe::Configuration;

/// A function of the boundary states `q0`, `q1` (a stop's coordinate).
pub(super) type BoundaryFn<'a> = dyn Fn(&[f64], &[f64]) -> f64 + 'a;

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
    let m = block_diagonal(
        &(0..model.links.len()).map(|i| link_mass_matrix(model, &q0, &q1, i)).collect::<Vec<_>>(),
    );
    let setup = |message: String| SimError::Setup(format!("initial velocities: {message}"));
    let (z, misfit, b_max) = least_norm_rows(&rows, unknowns, &m)
        .map_err(|e| setup(format!("the links' rigid-body mass matrix as the metric: {e}")))?;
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
    set_velocities(model, joints, state, z, |f, k, r| f.v[k] = r);
}

/// Adds the rigid velocities `dz` to the history's `part` (an impact's change: of the
/// velocities, or of the accelerations of a contact coming to rest).
pub(super) fn add_velocities(
    model: &Model,
    joints: &JointSet,
    state: &mut RunState,
    dz: &[RigidVelocity],
    part: Part,
) {
    set_velocities(model, joints, state, dz, |f, k, r| part.of_mut(f)[k] += r);
}

/// A part of the integrator's history that an impact changes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Part {
    /// The velocities `ẇ`.
    Velocity,
    /// The acceleration-like variables `a`.
    AccelerationLike,
    /// The accelerations `ẅ`.
    Acceleration,
}

impl Part {
    fn of(self, f: &Field) -> &Vec<f64> {
        match self {
            Part::Velocity => &f.v,
            Part::AccelerationLike => &f.a,
            Part::Acceleration => &f.acc,
        }
    }

    fn of_mut(self, f: &mut Field) -> &mut Vec<f64> {
        match self {
            Part::Velocity => &mut f.v,
            Part::AccelerationLike => &mut f.a,
            Part::Acceleration => &mut f.acc,
        }
    }
}

/// `put(field, k, r)` at every history point `k` of every field with the rigid motion `z`'s
/// rate `r` there.
fn set_velocities(
    model: &Model,
    joints: &JointSet,
    state: &mut RunState,
    z: &[RigidVelocity],
    put: impl Fn(&mut Field, usize, f64),
) {
    for (s, &[vx, vy, w]) in state.links.iter_mut().zip(z) {
        let (x0, y0) = (s.x.w[0], s.y.w[0]);
        for k in 0..s.x.w.len() {
            let (rx, ry) = (vx - w * (s.y.w[k] - y0), vy + w * (s.x.w[k] - x0));
            put(&mut s.x, k, rx);
            put(&mut s.y, k, ry);
            put(&mut s.psi, k, w);
        }
    }
    let rates = lumped_rates(model, joints, state, z);
    for (f, r) in state.lumped.iter_mut().zip(rates) {
        put(f, 0, r);
    }
}

/// Where a stop or contact comes to rest on an elastic link's end (`impacts.rs`): the end
/// points' history velocity and accelerations made to keep `f` of the boundary states
/// constant, by the smallest change along its gradient in the ends' x, y and ψ. An
/// Euler–Bernoulli link's end point carries no mass of its own, so this takes no impulse: it
/// only keeps the integrator's history at the held point from ringing (a held point moving in
/// the history makes the next steps' velocities there alternate in sign).
pub(super) fn hold_elastic_ends(model: &Model, state: &mut RunState, f: impl Fn(&[f64], &[f64]) -> f64) {
    let (q0, q1) = state.boundary_states(model.links.len());
    let offsets = model.offsets();
    // The gradient in the elastic ends' x, y, ψ: (link, at end, component, value).
    let mut gradient = Vec::new();
    for (i, _) in model.links.iter().enumerate().filter(|(_, l)| !l.props.rigid) {
        for (at_end, component) in [false, true].into_iter().flat_map(|e| [X, Y, PSI].map(|c| (e, c))) {
            let (mut d0, mut d1) = (vec![0.0; q0.len()], vec![0.0; q1.len()]);
            let d = if at_end { &mut d1 } else { &mut d0 };
            d[offsets[i] + component] = 1.0;
            let g = directional_rate(&q0, &q1, &d0, &d1, &f);
            if g != 0.0 {
                gradient.push((i, at_end, component, g));
            }
        }
    }
    let norm: f64 = gradient.iter().map(|(.., g)| g * g).sum();
    if norm == 0.0 {
        return;
    }
    for part in [Part::Velocity, Part::AccelerationLike, Part::Acceleration] {
        let along: f64 = gradient
            .iter()
            .map(|&(i, at_end, c, g)| {
                let values = part.of(link_field(state, i, c));
                g * values[if at_end { values.len() - 1 } else { 0 }]
            })
            .sum();
        for &(i, at_end, c, g) in &gradient {
            let values = part.of_mut(link_field_mut(state, i, c));
            let k = if at_end { values.len() - 1 } else { 0 };
            values[k] -= along / norm * g;
        }
    }
}

/// Field `c` (x, y or ψ) of link `i`'s history.
fn link_field(state: &RunState, i: usize, c: usize) -> &Field {
    let s = &state.links[i];
    match c {
        X => &s.x,
        Y => &s.y,
        _ => &s.psi,
    }
}

/// [`link_field`], to change.
fn link_field_mut(state: &mut RunState, i: usize, c: usize) -> &mut Field {
    let s = &mut state.links[i];
    match c {
        X => &mut s.x,
        Y => &mut s.y,
        _ => &mut s.psi,
    }
}

/// The rate of the function `f` of the boundary states along the history's velocities now (by
/// central differences).
pub(super) fn history_rate(model: &Model, state: &RunState, f: impl Fn(&[f64], &[f64]) -> f64) -> f64 {
    history_rate_of(model, state, Part::Velocity, &f)
}

/// [`history_rate`] along the history's `part` (the second derivative along the
/// accelerations, less the velocities' part of it).
fn history_rate_of(model: &Model, state: &RunState, part: Part, f: &impl Fn(&[f64], &[f64]) -> f64) -> f64 {
    let (q0, q1) = state.boundary_states(model.links.len());
    let offsets = model.offsets();
    let (mut v0, mut v1) = (vec![0.0; q0.len()], vec![0.0; q1.len()]);
    for (i, s) in state.links.iter().enumerate() {
        let (o, last) = (offsets[i], s.x.v.len() - 1);
        for (v, k) in [(&mut v0, 0), (&mut v1, last)] {
            (v[o + X], v[o + Y], v[o + PSI]) = (part.of(&s.x)[k], part.of(&s.y)[k], part.of(&s.psi)[k]);
        }
    }
    directional_rate(&q0, &q1, &v0, &v1, f)
}

/// The derivative of `f` at `q0`, `q1` along `d0`, `d1`, by central differences.
fn directional_rate(
    q0: &[f64],
    q1: &[f64],
    d0: &[f64],
    d1: &[f64],
    f: &impl Fn(&[f64], &[f64]) -> f64,
) -> f64 {
    let h = 1e-7 * (1.0 + q0.iter().chain(q1).fold(0.0f64, |m, v| m.max(v.abs())));
    let shifted = |s: f64| {
        let a: Vec<f64> = q0.iter().zip(d0).map(|(q, d)| q + s * h * d).collect();
        let b: Vec<f64> = q1.iter().zip(d1).map(|(q, d)| q + s * h * d).collect();
        f(&a, &b)
    };
    (shifted(1.0) - shifted(-1.0)) / (2.0 * h)
}

/// The rate of `f` of the boundary states per unit of each rigid velocity (a row in `z`).
fn rigid_row(model: &Model, q0: &[f64], q1: &[f64], f: impl Fn(&[f64], &[f64]) -> f64) -> Vec<f64> {
    (0..3 * model.links.len())
        .map(|k| {
            let (d0, d1) = boundary_velocities(model, q0, q1, &unit_motion(model.links.len(), k));
            directional_rate(q0, q1, &d0, &d1, &f)
        })
        .collect()
}

/// The rate of the function `f` of the boundary states along the rigid-body part of the
/// history's velocities, the part an impact acts on (`impacts.rs`): the rigid motion `z` with
/// the momentum of the whole motion (`M z = p`, in the metric of [`impact_terms`]), projected in
/// that metric onto the motions with the joint conditions' rates the history has. An impact
/// that reverses this rate by `Δz` of [`impulsive_change`] changes the kinetic energy by
/// `−(1 − e²)/2`-like amounts only: `Δzᵀ p + ½ Δzᵀ M Δz = μ ġ (1 − e)/2 ≤ 0`.
pub(super) fn rigid_part_rate(
    model: &Model,
    joints: &JointSet,
    state: &RunState,
    part: Part,
    f: impl Fn(&[f64], &[f64]) -> f64,
) -> Result<f64, SimError> {
    let (q0, q1) = state.boundary_states(model.links.len());
    let (metric, momentum) = impact_terms(model, joints, state, part);
    let n = momentum.len();
    let m = nalgebra::DMatrix::from_fn(n, n, |r, c| metric[(r, c)]);
    let fit = m
        .cholesky()
        .ok_or_else(|| {
            impact_error(
                state,
                "the rigid-body mass matrix is not positive definite (a link without mass?)".into(),
            )
        })?
        .solve(&nalgebra::DVector::from_column_slice(&momentum));
    // Each joint condition's rate along the fit, less the rate the history has.
    let kinematic = joints.equations().iter().filter(|e| is_kinematic(&e.constraint));
    let rows: Vec<(Vec<f64>, f64)> = kinematic_rows(model, joints, &q0, &q1, false)
        .into_iter()
        .zip(kinematic)
        .map(|((row, _), e)| {
            let rate = history_rate_of(model, state, part, &|a: &[f64], b: &[f64]| {
                eval_constraint(&e.constraint, a, b)
            });
            let misfit = row.iter().zip(fit.iter()).map(|(a, z)| a * z).sum::<f64>() - rate;
            (row, misfit)
        })
        .collect();
    let z: Vec<f64> = if rows.is_empty() {
        fit.iter().copied().collect()
    } else {
        let (correction, ..) = least_norm_rows(&rows, n, &metric)
            .map_err(|e| impact_error(state, format!("the rigid-body motion's projection: {e}")))?;
        fit.iter().zip(&correction).map(|(f, c)| f - c).collect()
    };
    let z: Vec<RigidVelocity> = z.chunks(3).map(|c| [c[0], c[1], c[2]]).collect();
    let (d0, d1) = boundary_velocities(model, &q0, &q1, &z);
    Ok(directional_rate(&q0, &q1, &d0, &d1, &f))
}

/// The change of every link's rigid velocity in an impact (`impacts.rs`): the one of least
/// kinetic energy `½ Δzᵀ M Δz` (`M` the links' rigid-body masses in their shapes now and the
/// bodies' at the joints) that keeps the rate of every joint condition and changes the rate of
/// each function `f` of `rows` by its value. That is Newton's impulse on the rigid-body motion:
/// `M Δz = Aᵀ μ`, the impulses `μ` of the joints and of the stops in `rows`. Fails when a row's
/// change cannot be made (its coordinate is fixed by the joints).
pub(super) fn impulsive_change(
    model: &Model,
    joints: &JointSet,
    state: &RunState,
    rows: &[(&BoundaryFn<'_>, f64)],
) -> Result<Vec<RigidVelocity>, SimError> {
    let (q0, q1) = state.boundary_states(model.links.len());
    let mut all = kinematic_rows(model, joints, &q0, &q1, false);
    all.extend(rows.iter().map(|(f, change)| (rigid_row(model, &q0, &q1, f), *change)));
    let (metric, _) = impact_terms(model, joints, state, Part::Velocity);
    let (dz, misfit, b_max) = least_norm_rows(&all, 3 * model.links.len(), &metric)
        .map_err(|e| impact_error(state, format!("the rigid-body mass matrix as the metric: {e}")))?;
    if misfit > 1e-6 * b_max {
        return Err(impact_error(
            state,
            format!(
                "the joints leave no rigid-body motion that changes the rate of the closing stop (misfit {misfit:.3e} of \
             {b_max:.3e})"
            ),
        ));
    }
    Ok(dz.chunks(3).map(|c| [c[0], c[1], c[2]]).collect())
}

/// The motion `z` (of `unknowns` values) of least `zᵀ M z` that meets every row `(a, b)`,
/// `a · z = b` (in the least-squares sense where they contradict), with the largest misfit
/// `|a · z − b|` it leaves and the largest `|b|`.
fn least_norm_rows(
    rows: &[(Vec<f64>, f64)],
    unknowns: usize,
    metric: &Mat<f64>,
) -> Result<(Vec<f64>, f64, f64), String> {
    let a = Mat::from_fn(rows.len(), unknowns, |r, c| rows[r].0[c]);
    let b: Vec<f64> = rows.iter().map(|r| r.1).collect();
    let z = least_norm_solution(a.as_ref(), &b, metric.as_ref()).map_err(|e| e.to_string())?;
    let misfit = rows
        .iter()
        .map(|(row, value)| (row.iter().zip(&z).map(|(a, z)| a * z).sum::<f64>() - value).abs())
        .fold(0.0f64, f64::max);
    let b_max = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    Ok((z, misfit, b_max))
}

/// An impact's failure at the state's time.
fn impact_error(state: &RunState, message: String) -> SimError {
    SimError::Setup(format!("an impact at t = {:.6} s: {message}", state.t))
}

/// The unit rigid motion `k` of `links` links: component `k % 3` of link `k / 3`.
fn unit_motion(links: usize, k: usize) -> Vec<RigidVelocity> {
    let mut z = vec![[0.0; 3]; links];
    z[k / 3][k % 3] = 1.0;
    z
}

/// The kinetic energy's metric in `z` and the history's momentum in it (`p` with `pᵀ z` the
/// work of the velocities on a rigid motion `z`): each link's rigid-body mass matrix from the
/// points of its history ([`rigid_points`]), and each body's mass and rotary inertia by its
/// coordinates' rates along the unit motions.
fn impact_terms(model: &Model, joints: &JointSet, state: &RunState, part: Part) -> (Mat<f64>, Vec<f64>) {
    let mut blocks = Vec::new();
    let mut momentum = Vec::new();
    for (i, s) in state.links.iter().enumerate() {
        let (mut m, mut p) = (Matrix3::<f64>::zeros(), Vector3::<f64>::zeros());
        for (k, (g, weights)) in rigid_points(model, s, i).into_iter().enumerate() {
            let v = [part.of(&s.x)[k], part.of(&s.y)[k], part.of(&s.psi)[k]];
            for (g, (weight, v)) in g.iter().zip(weights.into_iter().zip(v)) {
                m += weight * g * g.transpose();
                p += weight * g * v;
            }
        }
        blocks.push(m);
        momentum.extend(p.iter().copied());
    }
    let mut m = block_diagonal(&blocks);
    let bodies = &joints.lumped().bodies;
    if bodies.is_empty() {
        return (m, momentum);
    }
    let n = 3 * model.links.len();
    let rates: Vec<Vec<f64>> =
        (0..n).map(|k| lumped_rates(model, joints, state, &unit_motion(model.links.len(), k))).collect();
    for b in bodies {
        let mut add = |coordinate: usize, inertia: f64| {
            let v = part.of(&state.lumped[coordinate])[0];
            for r in 0..n {
                momentum[r] += inertia * rates[r][coordinate] * v;
                for c in 0..n {
                    m[(r, c)] += inertia * rates[r][coordinate] * rates[c][coordinate];
                }
            }
        };
        add(b.x, b.mass);
        add(b.y, b.mass);
        if let Some(a) = b.angle {
            add(a, b.inertia);
        }
    }
    (m, momentum)
}

/// Link `i`'s rigid-body mass matrix in `z` in its shape now, and per point of its history the
/// rigid field per unit of `z` (x, y, ψ rows) with the mass and rotary inertia there (Simpson's
/// weights, the quadrature of the energy audit: a rigid motion's kinetic energy is exact).
fn rigid_points(model: &Model, s: &super::state::LinkState, i: usize) -> Vec<([Vector3<f64>; 3], [f64; 3])> {
    let p = &model.links[i].props;
    let (x0, y0, n) = (s.x.w[0], s.y.w[0], s.x.w.len());
    (0..n)
        .map(|k| {
            let u = k as f64 / (n - 1) as f64;
            let (fa, fi) = p.section_ratios(u);
            let w = simpson_weight(k, n) * p.length;
            let (mass, rot) = (w * p.rho_a * fa, if p.rotary_inertia { w * p.rho_i * fi } else { 0.0 });
            let g = [
                Vector3::new(1.0, 0.0, -(s.y.w[k] - y0)),
                Vector3::new(0.0, 1.0, s.x.w[k] - x0),
                Vector3::new(0.0, 0.0, 1.0),
            ];
            (g, [mass, mass, rot])
        })
        .collect()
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
    joints
        .equations()
        .iter()
        .filter(|e| is_kinematic(&e.constraint))
        .map(|e| {
            // The directional derivative of the constraint along each unit motion.
            let row = rigid_row(model, q0, q1, |a, b| eval_constraint(&e.constraint, a, b));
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
        let (mut m, mut momentum) = (Matrix3::<f64>::zeros(), Vector3::<f64>::zeros());
        for (k, (g, weights)) in rigid_points(model, s, i).into_iter().enumerate() {
            for (f, (g, weight)) in g.iter().zip(weights).enumerate() {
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
