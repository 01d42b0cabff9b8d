//! What an equilibrium reads as a static result: probes, strain energy, shapes, reactions,
//! stops and contacts, the obstacles, and the stability count (one home for the static solve
//! and every point of a load path).

use crate::equilibrium::Equilibrium;
use crate::joints::{Constraint, EndSlot, JointSet, Side, Unilateral};
use crate::link::{H, NU, X, Y, lying_length, lying_load};
use nalgebra::Vector2;

use crate::model::{JointKind, Model, Obstacle, Shape};
use crate::observe::Configuration;
use crate::observe::{energy, link_shapes, probe_columns, probe_values, reactions};
use crate::results::{ContactState, ObstacleView, StaticResult, StopState};

/// Why a static result has no stability count when none was asked.
pub(crate) const NOT_ASKED: &str = "not asked (analysis.stability = false)";

/// What an equilibrium of the equations `joints` reads as a static result: probes, strain
/// energy, shapes, reactions, stops and contacts, and the stability count given, or why there
/// is none (Newton's work and the wall time left zero for the caller).
pub(crate) fn static_result(
    model: &Model,
    eq: Equilibrium,
    joints: &JointSet,
    unstable: Result<usize, String>,
) -> StaticResult {
    let (unstable, stability_note) = match unstable {
        Ok(n) => (Some(n), None),
        Err(why) => (None, Some(why)),
    };
    let (stops, contacts) = unilateral_states(model, &eq, joints);
    StaticResult {
        probes: probe_columns(model).into_iter().zip(probe_values(model, &eq, 0.0)).collect(),
        strain_energy: energy(model, &eq, 0.0, 0.0).strain,
        shapes: link_shapes(model, &eq),
        reactions: reactions(model, &eq),
        stops,
        contacts,
        obstacles: model.obstacles.iter().map(|o| obstacle_view(o, joints.load_factor())).collect(),
        newton_iterations: 0,
        load_steps: 0,
        unstable,
        stability_note,
        wall_time: 0.0,
        unknowns: eq.mu,
    }
}

/// Where each stop's coordinate came to rest at `eq` and what the stop exerts there; each
/// touching end's gap and normal force.
fn unilateral_states(
    model: &Model,
    eq: &Equilibrium,
    joints: &JointSet,
) -> (Vec<StopState>, Vec<ContactState>) {
    let (q0, q1) = eq.stacked_ends();
    let (mut stops, mut contacts) = (Vec::new(), Vec::new());
    let unilaterals = joints.unilaterals(&q0, &q1);
    for u in &unilaterals {
        let (k, g, reaction) = (u.equation, u.g, u.r);
        let e = &joints.equations()[k];
        // A friction is read with its contact's stop, a lying end's free fraction with its contact.
        let Some(stop) = &e.stop else { continue };
        if e.lift_off {
            continue;
        }
        let joint = &model.joints[e.joint];
        let resting = stop.resting(g);
        if let (Some(o), Constraint::Component { end, .. }) = (joint.wraps, &stop.gap) {
            contacts.push(wrap_state(model, eq, joints, (&q0, &q1), (e.joint, end), o, g));
            continue;
        }
        if let Some(c) = &e.contact {
            // A contact's gap rests on its lower limit, 0.
            let touching = resting == Side::Lower;
            let profile = eq.profile(c.end.link);
            // The end itself (a lying end's joint equations read its lift-off point).
            let end_state = profile.end(c.end.at_end);
            let p = nalgebra::Point2::new(end_state[X], end_state[Y]);
            let lift_off = c.lying.as_ref().and_then(|_| unilaterals.iter().find(|u| u.equation == k + 1));
            let (lying, lift_off_u) = match lift_off {
                Some(u) => {
                    let props = &model.links[c.end.link].props;
                    let lying = props.lying.expect("a lying contact's link lies");
                    (Some(lying_length(props, u.g)), Some(lying.lift_off_u(u.g)))
                }
                None => (None, None),
            };
            let penetration = penetration(eq, &c.end, &c.shape);
            let (mu, friction, slip, sticking) = friction_state(joints, &unilaterals, k, touching, p);
            contacts.push(ContactState {
                joint: joint.name.clone(),
                obstacle: joint.touches.map(|o| model.obstacles[o].name.clone()).unwrap_or_default(),
                gap: g,
                force: if touching { reaction } else { 0.0 },
                point: [p.x, p.y],
                touching,
                penetration,
                mu,
                friction,
                slip,
                sticking,
                lying,
                lift_off_u,
            });
            continue;
        }
        let at = match resting {
            Side::Lower => "lower",
            Side::Upper => "upper",
            _ => "open",
        };
        let reaction = if at == "open" { 0.0 } else { reaction };
        let angular = !matches!(joint.kind, JointKind::Slider { .. });
        stops.push(StopState { joint: joint.name.clone(), travel: g - stop.assembly, reaction, at, angular });
    }
    (stops, contacts)
}

/// How deep the link of `end` reaches into `shape` anywhere along it, m: 0 to rounding (1e-9 of its
/// length), where a touching end or a lying part sits on the surface.
fn penetration(eq: &Equilibrium, end: &EndSlot, shape: &Shape) -> f64 {
    let profile = eq.profile(end.link);
    let depth = (0..profile.points())
        .map(|k| -shape.gap(nalgebra::Point2::new(profile.at(k)[X], profile.at(k)[Y])))
        .fold(0.0, f64::max);
    if depth > 1e-9 * end.length { depth } else { 0.0 }
}

/// A clamp's wrap onto obstacle `o` (`wraps`) at free fraction `sigma`, as a contact: the
/// whole force the obstacle exerts on the wrapped part (its size, N), from that part's balance
/// between the clamp and the lift-off (`ends`, the joints' end states: the free side's force
/// there), with its own load; where it leaves the obstacle, and how much of the link lies on it.
fn wrap_state(
    model: &Model,
    eq: &Equilibrium,
    joints: &JointSet,
    ends: (&[f64], &[f64]),
    (joint, end): (usize, &EndSlot),
    o: usize,
    sigma: f64,
) -> ContactState {
    let props = &crate::equilibrium::ramped_props(model, joints.load_factor())[end.link];
    let lying = props.lying.expect("a wrapping link lies");
    // The lift-off, where the joint equations read the clamp's end.
    let q = &(if end.at_end { ends.1 } else { ends.0 })[end.offset..];
    let at = |q: &[f64]| Vector2::new(q[H], q[NU]);
    let (free, clamp) = (at(q), at(eq.profile(end.link).end(end.at_end)));
    let weight = Vector2::from(lying_load(props)) * lying_length(props, sigma);
    // The wrapped part's balance: the force beyond it less the one before, its load, and the
    // obstacle's.
    let force = if end.at_end { free - clamp - weight } else { clamp - free - weight };
    ContactState {
        joint: model.joints[joint].name.clone(),
        obstacle: model.obstacles[o].name.clone(),
        gap: 0.0,
        force: force.norm(),
        point: [q[X], q[Y]],
        touching: sigma < 1.0,
        penetration: penetration(eq, end, &model.obstacles[o].at(joints.load_factor())),
        mu: 0.0,
        friction: 0.0,
        slip: 0.0,
        sticking: false,
        lying: Some(lying_length(props, sigma)),
        lift_off_u: Some(lying.lift_off_u(sigma)),
    }
}

/// The friction at the touching end whose normal row is equation `k` (at `p`), from the
/// joint set's `unilaterals` there: `μ`, the tangential force, the slide from where it touched,
/// and whether it sticks (all 0 and false without friction).
fn friction_state(
    joints: &JointSet,
    unilaterals: &[Unilateral],
    k: usize,
    touching: bool,
    p: nalgebra::Point2<f64>,
) -> (f64, f64, f64, bool) {
    let Some(f) = joints.friction_before(k) else { return (0.0, 0.0, 0.0, false) };
    let e = &joints.equations()[f];
    let (Some(fr), Some(c)) = (&e.friction, &e.contact) else { return (0.0, 0.0, 0.0, false) };
    let u = unilaterals.iter().find(|u| u.equation == f);
    let force = if touching { u.map_or(0.0, |u| u.r) } else { 0.0 };
    let sticking = touching && u.is_some_and(|u| u.r.abs() < u.bound * (1.0 - 1e-9));
    (fr.mu, force, c.shape.slide(fr.touched + c.offset, p), sticking)
}

/// How the outputs give `o`, where it is at load factor `lambda`.
fn obstacle_view(o: &Obstacle, lambda: f64) -> ObstacleView {
    let name = o.name.clone();
    match o.at(lambda) {
        Shape::Line { point, normal } => {
            ObstacleView::Line { name, point: [point.x, point.y], normal: [normal.x, normal.y] }
        }
        Shape::Circle { center, radius } => {
            ObstacleView::Circle { name, center: [center.x, center.y], radius }
        }
    }
}
