//! Modes about a steady rotation: a scene whose angle drive ends turning at a constant speed
//! `Ω` (a blade on a hub) vibrates, in the frame that turns with the hub, about the equilibrium
//! of its centrifugal load `Aρ Ω² (r − r_hub)`, and each perturbation `δr` feels
//! `Aρ (ω² + Ω²) δr` (the centrifugal force softens as well as its tension stiffens). Both
//! enter through the harmonic inertia of [`Linearised`](super::linearised::Linearised): a
//! link's translational inertia coefficient is `−(s + Ω²)` with its reference
//! `(s x_eq + Ω² x_hub) / (s + Ω²)`, so that at the equilibrium the inertia term is the
//! centrifugal load and its perturbation is `−Aρ (s + Ω²) δx`.
//!
//! The sections' turning feels no centrifugal force: rotary inertia keeps `−s`. The Coriolis
//! force `2Ω × δṙ` is counted by the linearised problem itself (coriolis.rs). A lumped body's
//! centre of mass is loaded like the links' material, its rotation like their sections'.
//! A spring between links turns with them; one to the ground is refused (no steady state).

use crate::equilibrium::Equilibrium;
use crate::error::SimError;
use crate::grid::{LinkProfile, march_profiles};
use crate::joints::JointSet;
use crate::link::build_link;
use crate::model::{GroundRotation, JointKind, Model};
use gmsm_core::{MultipleShooting, Newton, NewtonOptions};

/// A steady rotation about a hub.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Spin {
    /// `Ω`, rad/s.
    pub speed: f64,
    /// The hub's ground point.
    pub hub: [f64; 2],
    /// The input that turns it.
    pub input: String,
}

/// An angle-driven ground joint's drive: its input, hub and rates.
pub(crate) struct Drive<'m> {
    /// The input's name.
    pub name: &'m str,
    /// The joint's ground point.
    pub hub: [f64; 2],
    /// The rate at `t = 0`, and by central differences just before `t_end` and a step before.
    pub start: f64,
    pub end: f64,
    pub before: f64,
}

/// Every angle drive of a dynamic scene (none when `t_end` is 0).
pub(crate) fn drives(model: &Model) -> Vec<Drive<'_>> {
    let t_end = model.analysis.t_end;
    if t_end <= 0.0 {
        return Vec::new();
    }
    let h = 1e-4 * t_end;
    model
        .joints
        .iter()
        .filter_map(|j| {
            let JointKind::Ground { at, rotation: GroundRotation::Angle(i) } = j.kind else { return None };
            let input = &model.inputs[i];
            let rate = |t: f64| (input.value(t + 0.5 * h) - input.value(t - 0.5 * h)) / h;
            Some(Drive {
                name: &model.input_names[i],
                hub: [at.x, at.y],
                start: input.initial_rate(),
                end: rate(t_end - h),
                before: rate(t_end - 2.0 * h),
            })
        })
        .collect()
}

/// The steady rotation the scene's angle drive ends in: `None` when no drive moves or the
/// drive ends at rest; an error naming the input when it still accelerates at `t_end` (no
/// steady state to linearise about) or the scene holds what these modes cannot count yet.
pub(crate) fn steady_spin(model: &Model) -> Result<Option<Spin>, String> {
    let t_end = model.analysis.t_end;
    let mut spins = Vec::new();
    for Drive { name, hub, end, before, .. } in drives(model) {
        if end.abs() <= 1e-9 && before.abs() <= 1e-9 {
            continue;
        }
        if (end - before).abs() > 1e-6 * end.abs().max(1e-9) {
            return Err(format!(
                "input \"{name}\" still changes speed at t_end = {t_end} s ({before:.6} then {end:.6} rad/s): \
                 there is no steady rotation to linearise about; give a t_end where it turns at a constant speed"
            ));
        }
        spins.push(Spin { speed: end, hub, input: name.to_string() });
    }
    if spins.len() > 1 {
        return Err("more than one drive turns at t_end: modes about a steady rotation take one hub".into());
    }
    let Some(spin) = spins.pop() else { return Ok(None) };
    // A spring between two links turns with them; one to the ground does not.
    let grounded =
        |j: &&crate::model::JointSpec| j.spring.is_some() && (j.kind.is_grounding() || j.ends.len() < 2);
    if let Some(j) = model.joints.iter().find(grounded) {
        return Err(format!(
            "joint \"{}\" holds a torsional spring against the ground, which does not turn with the hub: \
             there is no steady rotation to linearise about",
            j.name
        ));
    }
    if let Some(s) = model.springs.iter().find(|s| matches!(s.to, crate::model::SpringEnd::Anchor(_))) {
        return Err(format!(
            "spring \"{}\" is anchored to the ground, which does not turn with the hub: there is no steady \
             rotation to linearise about",
            s.name
        ));
    }
    Ok(Some(spin))
}

/// The equilibrium in the frame that turns with the hub: the links under their centrifugal
/// load, by Newton from the equilibrium at rest `eq`; where that fails (a load far beyond what
/// one Newton solve from rest reaches), in steps of `Ω²` (4, 16, then 64 of them).
pub(crate) fn rotating_equilibrium(
    model: &Model,
    eq: &Equilibrium,
    joints: &JointSet,
    spin: &Spin,
) -> Result<Equilibrium, SimError> {
    let omega2 = spin.speed * spin.speed;
    let failed = |e: gmsm_core::Error| {
        SimError::Setup(format!(
            "the equilibrium turning at {} rad/s (input \"{}\"): {e}",
            spin.speed, spin.input
        ))
    };
    let grid = tension_grid(model, eq, spin);
    let start = crate::grid::unknowns_from_profiles(model, eq.profiles.iter(), &grid);
    let (q0, q1) = eq.stacked_ends();
    // The links and joints under the centrifugal load of `w2`.
    let loaded = |w2: f64| {
        let mut links: Vec<_> = model.links.iter().map(|l| build_link(l.props.clone(), true)).collect();
        for (link, p) in links.iter_mut().zip(&eq.profiles) {
            let n = p.points();
            let (x, y) = (vec![spin.hub[0]; n], vec![spin.hub[1]; n]);
            link.load_harmonic(w2, 0.0, &x, &y, &p.column(crate::link::PSI));
        }
        let mut joints = joints.clone();
        joints.load_spinning(0.0, w2, spin.hub, &q0, &q1);
        (links, joints)
    };
    let solve = |w2: f64, mu: &mut Vec<f64>| -> Result<(), gmsm_core::Error> {
        let (links, joints) = loaded(w2);
        let mut newton = Newton::new(NewtonOptions { max_iterations: 40, ..Default::default() })?;
        let mut problem = MultipleShooting::new(&links, &joints, grid.shooting)?;
        newton.solve(&mut problem, mu).map(|_| ())
    };
    let mut mu = start.clone();
    if let Err(direct) = solve(omega2, &mut mu) {
        let stepped = [4, 16, 64].into_iter().find_map(|count| {
            let mut mu = start.clone();
            (1..=count).try_for_each(|i| solve(omega2 * i as f64 / count as f64, &mut mu)).ok().map(|()| mu)
        });
        mu = stepped.ok_or_else(|| failed(direct))?;
    }
    let (links, joints) = loaded(omega2);
    let mut profiles: Vec<LinkProfile> =
        model.links.iter().map(|l| LinkProfile::zeros(l.props.dim(), grid.points())).collect();
    march_profiles(&links, &joints, &grid, &mu, profiles.iter_mut()).map_err(failed)?;
    Ok(Equilibrium { grid, mu, profiles, joint_ends: None })
}

/// The grid of the rest equilibrium `eq` with as many subintervals as the centrifugal tension
/// needs (the same RK4 steps; every old node still one, so point loads stay on nodes). The
/// tension `T` makes a flexible link's u-ODE grow as `exp(L √(T/EI) u)` (the boundary layer
/// where its bending meets the tension), which the rest's subintervals may not split: the
/// rotating equilibrium's Newton then fails (a curved blade at 300 rad/s did). `T` is bounded by
/// the whole mechanism's mass at its largest radius, and that `λ` sets `N` as in a time step.
fn tension_grid(model: &Model, eq: &Equilibrium, spin: &Spin) -> crate::grid::Grid {
    let radius = eq
        .profiles
        .iter()
        .flat_map(|p| p.column(crate::link::X).into_iter().zip(p.column(crate::link::Y)))
        .map(|(x, y)| (x - spin.hub[0]).hypot(y - spin.hub[1]))
        .fold(0.0, f64::max);
    let mass: f64 = model.links.iter().map(|l| l.props.rho_a * l.props.length).sum::<f64>()
        + model.joints.iter().filter_map(|j| j.body.as_ref()).map(|b| b.mass).sum::<f64>();
    let tension = mass * spin.speed * spin.speed * radius;
    let lambda = model
        .links
        .iter()
        .filter(|l| !l.props.rigid)
        .map(|l| l.props.length * (tension / l.props.ei).sqrt())
        .fold(0.0, f64::max);
    eq.grid.split_to(crate::stepping::subintervals_from_rest(lambda))
}
