//! The deformed shape of every link and the reactions at the ground: what a static solve
//! reports besides its probes, and a dynamic run as columns (a driven joint's moment is the
//! drive's torque).

use super::configuration::Configuration;
use crate::link::{PSI, X, Y};
use crate::model::{JointKind, Model};
use crate::results::{LinkShape, Reaction};

/// Every link's state and section forces at the RK4 grid points (`u = k / steps`), and at a
/// point load both sides (the limit from below first).
pub fn link_shapes(model: &Model, config: &impl Configuration) -> Vec<LinkShape> {
    let steps = config.grid_steps();
    model
        .links
        .iter()
        .enumerate()
        .map(|(i, spec)| {
            let (p, profile) = (&spec.props, config.profile(i));
            let mut shape = LinkShape { link: spec.name.clone(), ..Default::default() };
            let mut push = |u: f64, q: &[f64]| {
                let [n, v, m] = p.section_forces(q);
                let r0 = spec.position(u);
                shape.x0.push(r0.x);
                shape.y0.push(r0.y);
                shape.u.push(u);
                shape.x.push(q[X]);
                shape.y.push(q[Y]);
                shape.psi.push(q[PSI]);
                shape.axial.push(n);
                shape.shear.push(v);
                shape.moment.push(m);
                if let Some(f) = p.fibre_at(u) {
                    shape.stress.push(n.abs() / f.area + m.abs() * f.distance / f.inertia);
                }
            };
            for g in 0..=steps {
                let k = 2 * g;
                let u = g as f64 / steps as f64;
                if let Some((_, below, _)) = profile.left.iter().find(|(at, _, _)| *at == k) {
                    push(u, below);
                }
                push(u, profile.at(k));
            }
            shape
        })
        .collect()
}

/// What each ground joint and slider exerts on the link ends it holds: `Σ s (h, ν)` and
/// `Σ s m` (a torque drive's or a spring's moment included), in the global frame.
pub fn reactions(model: &Model, config: &impl Configuration) -> Vec<Reaction> {
    supports(model)
        .map(|j| {
            let mut r = Reaction { joint: j.name.clone(), force: [0.0; 2], moment: 0.0 };
            for e in &j.ends {
                let props = &model.links[e.link].props;
                let q = config.profile(e.link).end(e.at_end);
                let s = if e.at_end { 1.0 } else { -1.0 };
                let [_, _, m] = props.section_forces(q);
                r.force[0] += s * q[crate::link::H];
                r.force[1] += s * q[crate::link::NU];
                r.moment += s * m;
            }
            r
        })
        .collect()
}

/// Whether joint `j` of `model` can exert a moment on the ends it holds: clamped, driven or
/// torqued ground joints, clamped sliders, and any joint with a torsional spring or an angle
/// stop.
fn takes_moment(j: &crate::model::JointSpec) -> bool {
    use crate::model::{GroundRotation, SliderRotation};
    j.spring.is_some()
        || (j.stops.is_some() && matches!(j.kind, JointKind::Ground { .. }))
        || match &j.kind {
            JointKind::Ground { rotation, .. } => *rotation != GroundRotation::Pinned,
            JointKind::Slider { rotation, .. } => *rotation == SliderRotation::Clamped,
            _ => false,
        }
}

/// A dynamic run's reaction columns, in joint order: `JOINT.Fx`, `JOINT.Fy` of every ground
/// joint and slider ([`reactions`]), and `JOINT.M` of those that take a moment.
pub fn reaction_columns(model: &Model) -> Vec<String> {
    supports(model)
        .flat_map(|j| {
            let m = takes_moment(j).then(|| format!("{}.M", j.name));
            [format!("{}.Fx", j.name), format!("{}.Fy", j.name)].into_iter().chain(m)
        })
        .collect()
}

/// The values of [`reaction_columns`] in `config`.
pub fn reaction_values(model: &Model, config: &impl Configuration) -> Vec<f64> {
    supports(model)
        .zip(reactions(model, config))
        .flat_map(|(j, r)| [r.force[0], r.force[1]].into_iter().chain(takes_moment(j).then_some(r.moment)))
        .collect()
}

/// The joints that [`reactions`] reports, in its order.
fn supports(model: &Model) -> impl Iterator<Item = &crate::model::JointSpec> {
    model.joints.iter().filter(|j| matches!(j.kind, JointKind::Ground { .. } | JointKind::Slider { .. }))
}
