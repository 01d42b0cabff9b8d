//! `gmsm check`'s report of a scene: the analysis settings, every link's stiffness and mass,
//! every joint's equations (and those before a release), springs, initial velocities, and the
//! count of equations against states.

use std::fmt::Write as _;

use gmsm_mechanism::integrator::Scheme;
use gmsm_mechanism::joints::{JointSet, joint_equations};
use gmsm_mechanism::model::{
    Analysis, DEFAULT_STEP, JointKind, JointSpec, Model, SHIFTED_MAX_DEFAULT_STEP, SHIFTED_STEP_SHARE,
    STEP_PER_LINK_TIME, Shape, SpaceMarch, SpringEnd, Subintervals, step_following_dt,
};
use gmsm_mechanism::stepping::{bending_exponent, shifted_step_limit};

use crate::report::warnings;

/// How a dynamic scene's steps are marched in `u`, with the step's bending exponent `λ` at its
/// `dt` (the fastest-bending link) and the largest `d` the shifted march takes.
fn march(model: &Model) -> String {
    let a = &model.analysis;
    let lambda = bending_exponent(model, Scheme::of(a.integrator).ca(a.dt));
    let at = format!("λ = {lambda:.4} at this dt, λ d = {:.3}", lambda * a.step);
    match (a.march, shifted_step_limit(model, a.dt)) {
        (SpaceMarch::Plain, _) => format!("plain ({at})"),
        (SpaceMarch::Shifted { .. }, None) if lambda == 0.0 => "plain: every link is rigid".into(),
        (SpaceMarch::Shifted { .. }, None) => format!(
            "plain: the integrator leaves its highest modes undamped (shifted needs generalized-alpha with rho_inf <= 0.95 or Newmark with a1 >= 0.526; {at})"
        ),
        (SpaceMarch::Shifted { max_lambda_step }, Some(largest)) => {
            let verdict = if a.step <= largest { "shifted" } else { "plain, the step is too coarse" };
            format!(
                "{verdict} ({at}; shifted where λ d <= {max_lambda_step:.3}, a step of at most d = {largest:.4} here)"
            )
        }
    }
}

/// The report, as `gmsm check` prints it.
pub fn report(model: &Model) -> String {
    let mut text = String::new();
    let out = &mut text;
    let _ = writeln!(out, "{}: {}", model.name, model.description);
    out.push_str(&warnings(model));
    let a = &model.analysis;
    if a.dynamic {
        let plain_rule = Analysis { march: SpaceMarch::Plain, ..a.clone() };
        let follows = match a.step_follows_dt {
            Some(omega) if step_following_dt(&plain_rule, omega) != a.step => format!(
                " (no analysis.step: it follows dt for the shifted march, {SHIFTED_STEP_SHARE} of its largest step at this dt, at most {SHIFTED_MAX_DEFAULT_STEP})"
            ),
            Some(omega) => format!(
                " (no analysis.step: it follows dt, {STEP_PER_LINK_TIME} x dt x {omega:.4} 1/s, the fastest link's sqrt(EI / (rho A L^4)), at most {DEFAULT_STEP})"
            ),
            None => String::new(),
        };
        let _ = writeln!(
            out,
            "  dynamic: t_end = {} s, dt = {} s, {:?}, N = {:?}, d = {}{follows}",
            a.t_end, a.dt, a.integrator, a.subintervals, a.step
        );
        let _ = writeln!(out, "  march: {}", march(model));
    } else {
        let n = match a.subintervals {
            Subintervals::Count(n) => n,
            Subintervals::Auto => gmsm_mechanism::model::DEFAULT_STATIC_SUBINTERVALS,
        };
        let shown = match model.subintervals_fitting_loads(n) {
            Ok(k) if k != n => format!("{k} (raised from {n} for a node at every point load)"),
            Ok(_) => n.to_string(),
            Err(e) => format!("{n} ({e})"),
        };
        let _ = writeln!(out, "  static: N = {shown}, d = {}", a.step);
    }
    links(out, model);
    let _ = writeln!(out, "  joints:");
    // The equations before t = 0 when holds replace some (a validated scene's holds fit).
    let held = JointSet::held(model).ok().filter(|_| !model.holds.is_empty());
    let mut total = 0;
    for (j, joint) in model.joints.iter().enumerate() {
        let eqs = joint_equations(model, j);
        total += eqs.len();
        let ends: Vec<String> = joint.ends.iter().map(|&e| model.end_name(e)).collect();
        let before: Vec<&str> =
            held.iter().flat_map(|h| h.equations()).filter(|e| e.joint == j).map(|e| e.label).collect();
        let labels: Vec<String> = eqs
            .iter()
            .enumerate()
            .map(|(k, e)| match before.get(k) {
                Some(&b) if b != e.label => format!("{} (before t = 0: {b})", e.label),
                _ => e.label.to_string(),
            })
            .collect();
        let _ = writeln!(
            out,
            "    {:<8} {} equations on {}: {}",
            joint.name,
            eqs.len(),
            ends.join(", "),
            labels.join("; ")
        );
        lumped(out, joint);
        if let Some(o) = joint.touches {
            let o = &model.obstacles[o];
            let kind = if o.friction > 0.0 {
                format!("point contact with friction {}", o.friction)
            } else if model.lies(j) {
                "frictionless, at the end or along the link from it".to_string()
            } else {
                "frictionless point contact".to_string()
            };
            let _ = writeln!(out, "             touches obstacle {} ({kind})", o.name);
        }
        if let Some(o) = joint.wraps {
            let _ = writeln!(
                out,
                "             wraps onto obstacle {} from the clamp (frictionless, in statics and paths)",
                model.obstacles[o].name
            );
        }
        if model.analysis.dynamic && (joint.stops.is_some() || joint.touches.is_some()) {
            let _ = writeln!(
                out,
                "             impacts: restitution {} (the rigid-body rate towards the limit reversed times it)",
                joint.restitution
            );
        }
    }
    obstacles(out, model);
    springs_and_velocities(out, model);
    let n = model.state_dim();
    let _ =
        writeln!(out, "  equations {total} = states {n} (per subinterval start); unknowns n x N = {n} x N");
    text
}

/// `gmsm check`'s lines of the links: stiffness and mass, or a rigid link's mass and inertia.
fn links(out: &mut String, model: &Model) {
    let _ = writeln!(out, "  links:");
    for l in &model.links {
        let p = &l.props;
        if p.rigid {
            let (m, l2) = (p.rho_a * p.length, p.length * p.length);
            let _ = writeln!(
                out,
                "    {:<12} L = {} m, rigid: m = {:.4e} kg, J about its centre = {:.4e} kg m², {} states",
                l.name,
                p.length,
                m,
                m * l2 / 12.0 + if p.rotary_inertia { p.rho_i * p.length } else { 0.0 },
                p.dim()
            );
            continue;
        }
        let _ = writeln!(
            out,
            "    {:<12} L = {} m, EI = {:.4e} N m², EA = {:.4e} N, rho A = {:.4e} kg/m, {} states",
            l.name,
            p.length,
            p.ei,
            p.ea,
            p.rho_a,
            p.dim()
        );
        if let Some(t) = p.taper {
            let _ = writeln!(
                out,
                "    {:<12} tapered: b {} -> {} m, t {} -> {} m (EI at the end {:.4e} N m²)",
                "",
                t.b[0],
                t.b[1],
                t.t[0],
                t.t[1],
                p.ei * t.inertia_ratio(1.0)
            );
        }
        if !p.curvature.is_straight() {
            let end = l.end_position(true);
            let _ = writeln!(
                out,
                "    {:<12} curved: turns {:+.4} rad (start to end), ends at ({:.6}, {:.6}) m at {:+.4} rad",
                "",
                l.end_angle(true) - l.angle,
                end.x,
                end.y,
                l.end_angle(true)
            );
        }
    }
}

/// `gmsm check`'s lines of a joint's body, torsional spring and stops.
fn lumped(out: &mut String, joint: &JointSpec) {
    if let Some(b) = joint.body {
        let (gx, gy) = (b.center_of_mass.x, b.center_of_mass.y);
        let _ = writeln!(
            out,
            "             body: m = {} kg, J = {} kg m², centre at [{gx}, {gy}] m",
            b.mass, b.inertia
        );
    }
    if let Some(sp) = joint.spring {
        let _ = writeln!(
            out,
            "             torsional spring: k = {} N m/rad, c = {} N m s/rad, rest angle {} rad",
            sp.stiffness, sp.damping, sp.rest_angle
        );
    }
    if let Some(s) = joint.stops {
        let what = match joint.kind {
            JointKind::Slider { .. } => "travel along the guide, m",
            JointKind::Ground { .. } => "end angle, rad",
            _ => "rotation of the second end against the first, rad",
        };
        let _ = writeln!(out, "             stops: [{}, {}] ({what}, from assembly)", s.lower, s.upper);
    }
}

/// `gmsm check`'s lines of the obstacles and the ends that may touch each.
fn obstacles(out: &mut String, model: &Model) {
    for (k, o) in model.obstacles.iter().enumerate() {
        let shape = match o.shape {
            Shape::Line { point, normal } => {
                format!(
                    "line through ({}, {}) m, free side towards ({}, {})",
                    point.x, point.y, normal.x, normal.y
                )
            }
            Shape::Circle { center, radius } => {
                format!("circle at ({}, {}) m, radius {radius} m", center.x, center.y)
            }
        };
        let ends: Vec<String> = model
            .joints
            .iter()
            .filter(|j| j.touches == Some(k) || j.wraps == Some(k))
            .flat_map(|j| j.ends.iter().map(|&e| model.end_name(e)))
            .collect();
        let ends = if ends.is_empty() {
            "no end touches it".to_string()
        } else {
            format!("touched by {}", ends.join(", "))
        };
        let mut extra = String::new();
        if o.is_moved() {
            let when = if o.fixed { "from the start" } else { "at full load" };
            extra += &format!("; moved by ({}, {}) m {when}", o.shift.x, o.shift.y);
        }
        if o.friction > 0.0 {
            extra += &format!("; friction {}", o.friction);
        }
        let _ = writeln!(out, "  obstacle {}: {shape}{extra}; {ends}", o.name);
        for j in (0..model.joints.len()).filter(|&j| model.joints[j].touches == Some(k)) {
            let how = if model.lies(j) {
                "may lie along it (contact along the link from its end, in statics and paths)".to_string()
            } else {
                match model.lying_end(j) {
                    // Eligible, but its link's other end lies already.
                    Ok(_) => "point contact only: its link's other end lies along an obstacle".to_string(),
                    Err(why) => format!("point contact only: {why}"),
                }
            };
            let _ = writeln!(out, "           {}: {how}", model.end_name(model.joints[j].ends[0]));
        }
    }
}

/// `gmsm check`'s lines of the linear springs and the initial velocities.
fn springs_and_velocities(out: &mut String, model: &Model) {
    for sp in &model.springs {
        let to = match sp.to {
            SpringEnd::End(e) => model.end_name(e),
            SpringEnd::Anchor(p) => format!("the ground at [{}, {}]", p.x, p.y),
        };
        let _ = writeln!(
            out,
            "  spring {}: {} to {to}, k = {} N/m, c = {} N s/m, rest length {} m (at assembly {:.6} m)",
            sp.name,
            model.end_name(sp.from),
            sp.stiffness,
            sp.damping,
            sp.rest_length,
            model.assembled_length(sp)
        );
    }
    for v in &model.initial_velocities {
        let omega = v.omega.map_or(String::new(), |w| format!(" omega = {w} rad/s"));
        let speed =
            v.velocity.map_or(String::new(), |u| format!(" velocity of its start = [{}, {}] m/s", u.x, u.y));
        let _ = writeln!(out, "  initial velocity of {}:{omega}{speed}", model.links[v.link].name);
    }
}
