//! Finding a static equilibrium: the links without inertia, the joints with the holds in force,
//! solved directly or, when that fails, by ramping the loads (held displacements included) from
//! zero. What a static scene's solve ([`crate::statics`]), its modes ([`crate::modes`]) and its
//! load path ([`crate::path`]) start from, and the resting start of a dynamic scene with holds.

use gmsm_core::{Error as CoreError, MultipleShooting, Newton, NewtonOptions};

use crate::error::SimError;
use crate::grid::{Grid, LinkProfile, initial_unknowns, march_profiles, resample};
use crate::joints::{JointSet, Side, Stop, moving_joints, rigid_mobility};
use crate::link::{LinkProps, LinkSystem, PointLoad, build_link, free_fraction};
use crate::model::{DEFAULT_STATIC_SUBINTERVALS, Model, Subintervals};
use crate::observe::{Configuration, LinkVelocity};

/// The links' ODEs without inertia.
pub(crate) fn static_links(model: &Model) -> Vec<Box<dyn LinkSystem>> {
    model.links.iter().map(|l| build_link(l.props.clone(), false)).collect()
}

/// Newton's work in a static solve.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct StaticWork {
    /// Newton iterations, over every attempt.
    pub iterations: usize,
    /// Load steps that converged (1: the full load at once).
    pub load_steps: usize,
}

/// Every link's properties with its distributed loads, pressure, gravity and point loads scaled
/// by `lambda` (a load step of the continuation, a point of a load path), but those a load path
/// keeps at full value ([`crate::link::Fixed`], [`PointLoad::fixed`]).
pub(crate) fn ramped_props(model: &Model, lambda: f64) -> Vec<LinkProps> {
    let factor = |fixed: bool| if fixed { 1.0 } else { lambda };
    let scale = |v: [f64; 2], fixed: bool| [factor(fixed) * v[0], factor(fixed) * v[1]];
    // The point loads' jumps in the shooting come from the joint set (scaled by its own λ); the
    // links carry them for the profiles, which rebuild the state below each load from them.
    let ramp = |p: &LinkProps| LinkProps {
        load: [scale(p.load[0], p.fixed.load), scale(p.load[1], p.fixed.load)],
        gravity: scale(p.gravity, p.fixed.gravity),
        pressure: scale(p.pressure, p.fixed.load),
        point_loads: p
            .point_loads
            .iter()
            .map(|l| PointLoad { force: scale(l.force, l.fixed), moment: factor(l.fixed) * l.moment, ..*l })
            .collect(),
        ..p.clone()
    };
    model.links.iter().map(|l| ramp(&l.props)).collect()
}

/// The static links at load factor `lambda`, or `None` when they are those at 1 (λ = 1, or
/// nothing along the links to scale).
fn ramped_links(model: &Model, lambda: f64) -> Option<Vec<Box<dyn LinkSystem>>> {
    let along = |p: &LinkProps| p.load != [[0.0; 2]; 2] || p.gravity != [0.0; 2] || p.pressure != [0.0; 2];
    if lambda == 1.0 || !model.links.iter().any(|l| along(&l.props)) {
        return None;
    }
    Some(ramped_props(model, lambda).into_iter().map(|p| build_link(p, false)).collect())
}

/// Solves statics with the given joint set at time `t` (for the inputs), from `guess` (the
/// unknowns of a nearby solution; the straight configuration when none, or when Newton fails
/// from it); on failure ramps the loads (held displacements, point loads, distributed loads and
/// gravity included) from zero, halving the increment when a step fails. The error is the last
/// failure.
pub(crate) fn solve_with_continuation(
    model: &Model,
    links: &[Box<dyn LinkSystem>],
    joints: &mut JointSet,
    grid: &Grid,
    t: f64,
    guess: Option<Vec<f64>>,
) -> Result<(Vec<f64>, StaticWork), CoreError> {
    let mut newton = Newton::new(NewtonOptions { max_iterations: 40, ..Default::default() })?;
    let straight = || initial_unknowns(model, grid.subintervals());
    let guessed = guess.is_some();
    let mut mu = guess.unwrap_or_else(straight);
    let mut work = StaticWork::default();
    let mut solve = |joints: &mut JointSet, lambda: f64, x: &mut Vec<f64>| -> Result<(), CoreError> {
        joints.set_time(t, lambda, &model.inputs);
        let ramped = ramped_links(model, lambda);
        let mut problem = MultipleShooting::new(ramped.as_deref().unwrap_or(links), &*joints, grid.shooting)?;
        let mut trial = x.clone();
        let solved = newton.solve(&mut problem, &mut trial);
        work.iterations += match &solved {
            Ok(s) => s.iterations,
            Err(e) => e.not_converged().map_or(0, |nc| nc.iterations),
        };
        solved?;
        work.load_steps += 1;
        *x = trial;
        Ok(())
    };
    if solve(joints, 1.0, &mut mu).is_ok() {
        return Ok((mu, work));
    }
    if guessed {
        mu = straight();
        if solve(joints, 1.0, &mut mu).is_ok() {
            return Ok((mu, work));
        }
    }
    let (mut lambda, mut inc) = (0.0f64, 0.125f64);
    while lambda < 1.0 {
        let next = (lambda + inc).min(1.0);
        match solve(joints, next, &mut mu) {
            Ok(()) => {
                lambda = next;
                inc = (inc * 1.5).min(0.25);
            }
            Err(e) => {
                inc *= 0.5;
                if inc < 1.0 / 4096.0 {
                    return Err(e);
                }
            }
        }
    }
    Ok((mu, work))
}

/// What a static solve's failure means for the mechanism: a free motion nothing holds (with
/// the joints it moves through), or equations that are dependent where they were solved.
/// Empty, or starting with ". ".
pub(crate) fn failure_hint(model: &Model, joints: &JointSet, e: &CoreError) -> String {
    let singular = matches!(e, CoreError::SingularJacobian { .. });
    let mobility = rigid_mobility(model, joints);
    if mobility > 0 && (singular || e.not_converged().is_some()) {
        let through = moving_joints(model);
        let through =
            if through.is_empty() { String::new() } else { format!(" through {}", through.join(", ")) };
        format!(
            ". The scene is a mechanism: taken as rigid links it has {mobility} free motion{}{through} (3 \
             per link less the joints' position and angle conditions), and a static solve finds an \
             equilibrium only where a load's stiffness holds each. Clamp the joint, hold a point with \
             [[initial.hold]], or run the scene dynamically",
            if mobility == 1 { "" } else { "s" }
        )
    } else if singular {
        ". The joint equations are dependent in this configuration (links aligned at a dead point, \
         or a joint condition that repeats another's)"
            .into()
    } else if !model.holds.is_empty() {
        ". The held displacements may be out of the mechanism's reach (its links do not stretch that \
         far) or need more load than the continuation could ramp in"
            .into()
    } else {
        String::new()
    }
}

/// An equilibrium on its grid: the unknowns, the links' states, what the observables read.
pub(crate) struct Equilibrium {
    pub grid: Grid,
    pub mu: Vec<f64>,
    pub profiles: Vec<LinkProfile>,
    /// The stacked end states the joint equations read, where they differ from the profiles'
    /// ends: a lying link's lift-off state stands for its lying end ([`crate::link::Lying`]).
    pub joint_ends: Option<(Vec<f64>, Vec<f64>)>,
}

impl Equilibrium {
    /// The stacked states of every link at `u = 0` and at `u = 1` (what the joint equations
    /// read).
    pub(crate) fn stacked_ends(&self) -> (Vec<f64>, Vec<f64>) {
        if let Some(ends) = &self.joint_ends {
            return ends.clone();
        }
        let stack =
            |at_end: bool| self.profiles.iter().flat_map(|p| p.end(at_end).to_vec()).collect::<Vec<_>>();
        (stack(false), stack(true))
    }

    /// Each lying link with part of it on its obstacle: its index and free fraction `σ < 1`.
    pub(crate) fn lying_links(&self, model: &Model) -> Vec<(usize, f64)> {
        let (q0, q1) = self.stacked_ends();
        let offsets = model.offsets();
        model
            .links
            .iter()
            .enumerate()
            .filter_map(|(i, l)| {
                let lying = l.props.lying?;
                let q = if lying.at_end { &q1 } else { &q0 };
                let sigma = free_fraction(&l.props, &q[offsets[i]..]);
                (sigma < 1.0).then_some((i, sigma))
            })
            .collect()
    }
}

impl Configuration for Equilibrium {
    fn profile(&self, link: usize) -> &LinkProfile {
        &self.profiles[link]
    }

    fn velocity(&self, _link: usize) -> Option<LinkVelocity<'_>> {
        None
    }

    fn grid_steps(&self) -> usize {
        self.grid.steps()
    }
}

/// The shooting grid of a static solve of `model`.
pub(crate) fn static_grid(model: &Model) -> Result<Grid, SimError> {
    let n_sub = match model.analysis.subintervals {
        Subintervals::Count(n) => n,
        Subintervals::Auto => DEFAULT_STATIC_SUBINTERVALS,
    };
    let n_sub = model.subintervals_fitting_loads(n_sub).map_err(SimError::Setup)?;
    Ok(Grid::new(n_sub, model.analysis.step))
}

/// The static equilibrium of `model` with its holds, loads and gravity (of a dynamic scene too,
/// at t = 0), with Newton's work and the joint set it satisfies. With `unstressed_if_balanced`
/// the unstressed configuration is taken as it is when it already balances: an unloaded
/// mechanism or a free body has a singular Jacobian there (a static run reports that as a
/// mechanism; its modes are rigid-body modes).
pub(crate) fn find_equilibrium(
    model: &Model,
    unstressed_if_balanced: bool,
) -> Result<(Equilibrium, StaticWork, JointSet), SimError> {
    let grid = static_grid(model)?;
    let links = static_links(model);
    // Held displacements are prescribed displacements in statics.
    let mut joints = JointSet::held(model).map_err(SimError::Setup)?;
    // The loads at full value: what the equilibrium balances, and what its stops and contacts
    // read their reactions from.
    joints.set_time(0.0, 1.0, &model.inputs);
    let failed =
        |joints: &JointSet, source| SimError::Static { hint: failure_hint(model, joints, &source), source };
    let floating = model.floating_links();
    let balanced = if unstressed_if_balanced || !floating.is_empty() {
        unstressed_balances(model, &links, &mut joints, &grid)
    } else {
        Ok(None)
    };
    let (mu, work) = match balanced {
        Ok(Some(mu)) => (mu, StaticWork::default()),
        Ok(None) if !floating.is_empty() => {
            return Err(SimError::Setup(format!(
                "links {floating:?} are not connected to ground, and the scene's loads or holds move it \
                 from its unstressed shape: a floating structure is solved only unloaded (for its modes: \
                 gmsm modes); add a ground or slider joint"
            )));
        }
        Ok(None) => match solve_with_continuation(model, &links, &mut joints.clone(), &grid, 0.0, None) {
            Ok(solved) => solved,
            Err(e) => solve_on_stops(model, &links, &joints, &grid).ok_or_else(|| failed(&joints, e))?,
        },
        Err(e) => return Err(failed(&joints, e)),
    };
    let eq = marched(model, &links, &joints, grid, mu).map_err(|e| failed(&joints, e))?;
    Ok((eq, work, joints))
}

/// The equilibrium of the unknowns `mu`: every link's states marched along the grid.
pub(crate) fn marched(
    model: &Model,
    links: &[Box<dyn LinkSystem>],
    joints: &JointSet,
    grid: Grid,
    mu: Vec<f64>,
) -> Result<Equilibrium, CoreError> {
    let profiles = model.links.iter().map(|l| LinkProfile::zeros(l.props.dim(), grid.points())).collect();
    let mut eq = Equilibrium { grid, mu, profiles, joint_ends: None };
    march_profiles(links, joints, &grid, &eq.mu, eq.profiles.iter_mut())?;
    if model.links.iter().any(|l| l.props.lying.is_some()) {
        // The joints read the lift-off states; the outputs the links on their own grid.
        eq.joint_ends = Some(eq.stacked_ends());
        for ((spec, profile), link) in model.links.iter().zip(&mut eq.profiles).zip(links) {
            if let Some(lying) = spec.props.lying {
                *profile = resample(profile, link.as_ref(), lying);
            }
        }
    }
    Ok(eq)
}

/// Most stops whose closings [`solve_on_stops`] tries in every combination (`3^k` solves at
/// worst).
const MAX_STOPS_TRIED: usize = 4;

/// An equilibrium that rests on stops, found when the solve from the straight shape failed:
/// a mechanism held only by its stops (a pin without a spring loaded into its stop) has a
/// singular Jacobian off them, where that solve starts. Each stop is tried open, at its lower
/// and at its upper limit (finite ones), each combination solved with the closed stops held
/// there; the first solution whose reactions push away from their limits is the equilibrium
/// (the complementarity holds there, so it solves the scene's equations as they are). `None`
/// when no combination does, or with more than [`MAX_STOPS_TRIED`] stops.
fn solve_on_stops(
    model: &Model,
    links: &[Box<dyn LinkSystem>],
    joints: &JointSet,
    grid: &Grid,
) -> Option<(Vec<f64>, StaticWork)> {
    let stops: Vec<&Stop> = joints.equations().iter().filter_map(|e| e.stop.as_ref()).collect();
    if stops.is_empty() || stops.len() > MAX_STOPS_TRIED {
        return None;
    }
    let choices = |s: &Stop| {
        let mut c = vec![None];
        c.extend(
            [(Side::Lower, s.lower), (Side::Upper, s.upper)]
                .into_iter()
                .filter(|(_, v)| v.is_finite())
                .map(|(u, _)| Some(u)),
        );
        c
    };
    let mut combinations: Vec<Vec<Option<Side>>> = vec![Vec::new()];
    for s in &stops {
        combinations = combinations
            .into_iter()
            .flat_map(|prefix| choices(s).into_iter().map(move |c| [prefix.clone(), vec![c]].concat()))
            .collect();
    }
    let mut work = StaticWork::default();
    for sides in combinations.into_iter().filter(|c| c.iter().any(Option::is_some)) {
        let mut trial = joints.clone();
        trial.hold_stops(&sides);
        let Ok((mu, w)) = solve_with_continuation(model, links, &mut trial, grid, 0.0, None) else {
            continue;
        };
        work.iterations += w.iterations;
        work.load_steps += w.load_steps;
        let Ok(eq) = marched(model, links, joints, *grid, mu) else { continue };
        let (q0, q1) = eq.stacked_ends();
        let holds = joints.unilaterals(&q0, &q1).iter().all(|u| {
            joints.equations()[u.equation].stop.as_ref().is_none_or(|s| s.complementary(u.g, u.r, 1e-8))
        });
        if holds {
            return Some((eq.mu, work));
        }
    }
    None
}

/// The unstressed configuration's unknowns when its residual is within Newton's tolerance.
fn unstressed_balances(
    model: &Model,
    links: &[Box<dyn LinkSystem>],
    joints: &mut JointSet,
    grid: &Grid,
) -> Result<Option<Vec<f64>>, CoreError> {
    use gmsm_core::NonlinearProblem;
    joints.set_time(0.0, 1.0, &model.inputs);
    let mu = initial_unknowns(model, grid.subintervals());
    let mut problem = MultipleShooting::new(links, &*joints, grid.shooting)?;
    let mut r = vec![0.0; mu.len()];
    problem.residual(&mu, &mut r)?;
    let tol = NewtonOptions::default().residual_tol;
    let balanced = r.iter().enumerate().all(|(i, v)| (v / problem.residual_scale(i)).abs() <= tol);
    Ok(balanced.then_some(mu))
}
