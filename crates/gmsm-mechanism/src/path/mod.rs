//! Equilibrium paths: the static equilibria of a scene as its load factor `λ` goes from a
//! start to an end value, by pseudo-arclength continuation, through limit points (snap-through
//! in load, snap-back in displacement), with every point's stability.
//!
//! `λ` multiplies every load of the scene, as the static continuation does: joint forces and
//! moments, followers, point loads, distributed loads, pressure, gravity, and held
//! displacements (`[[initial.hold]]`: a path over a held displacement alone is displacement
//! control); with `[path] loads`, only those it names, the others held at full value (their
//! `fixed` flags, set by the scene: [`crate::link::Fixed`]). Each step predicts along the unit
//! tangent `τ̂` (scaled unknowns, [`problem`]), corrects with Newton on the bordered system, and
//! takes the new tangent from the same bordered matrix (`[J R_λ; τ̂ᵀ] τ = e`, which keeps its
//! orientation). The step grows after an easy correction, shrinks after a hard one, and halves
//! when the corrector fails or the tangent turns by more than [`MAX_TURN`]. Between two points
//! where `dλ/ds` changes sign lies a limit point; where the unstable count changes without
//! that, a bifurcation. Both are located by regula falsi on the step from the point before,
//! and entered as points of their kind.
//!
//! A stop or a contact (a unilateral constraint, [`crate::joints::Stop`]) that closes or opens
//! gives the path a corner: the tangent jumps there, and so may the unstable count and the sign
//! of `det J`, with no limit or bifurcation point. Each point records which side of its limits
//! each stop is on; a step across which one changes is cut at the switch (where `g − c r`
//! crosses the limit, regula falsi on the step as for the other events), entered as a point of
//! kind `contact`, and the path goes on from there with the tangent and the count of the side it
//! enters (the stop held there). A closed stop is a constraint of the stability count.
//!
//! A step can also land on another branch: near `P_cr` an imperfect column's branch turns
//! within a small fraction of a step, and the corrector found the nearly straight, unstable
//! branch beyond it, as close in scaled unknowns as the turn. Its tangent had not turned and the
//! corrector had not moved far; what gives it away is that `dλ/ds` or the count changed sign
//! where the path has no singular point. So a located limit or bifurcation point must be one
//! (`J`'s smallest singular value a thousandth of the step start's, [`SINGULAR`]), and a step
//! across which the sign changes at none is rejected and retried shorter.

pub(crate) mod problem;

use std::time::Instant;

use self::problem::{PathProblem, links_at};
use crate::equilibrium::{failure_hint, marched, ramped_props, static_grid};
use crate::equilibrium_result::static_result;
use crate::error::SimError;
use crate::grid::Grid;
use crate::grid::initial_unknowns;
use crate::joints::{JointSet, Side, Unilateral};
use crate::model::{Model, PathSettings};
use crate::modes::unstable_directions;
use crate::observe::probe_columns;
use crate::results::{PathPoint, PathResult, PointKind, StaticResult};
use gmsm_core::NonlinearProblem;
use gmsm_core::linalg::{DenseLu, PatternMatrix, dot};
use gmsm_core::{
    Error as CoreError, Illinois, LinearSolver, LinearSolverKind, MultipleShooting, Newton, NewtonOptions,
};

/// Most the tangent may turn in one step, rad: more, and the corrector may have jumped to
/// another branch.
pub const MAX_TURN: f64 = 0.5;

/// A bracket of an event along a step this narrow, relative to the step, has located it even
/// when the corrector fails inside it (a bifurcation point's matrix is singular).
const NARROW: f64 = 1e-4;

/// A located limit or bifurcation point is one where `J`'s smallest singular value has fallen
/// to this fraction of its value at the step's start or below; a sign change of `dλ/ds` or of
/// `det J` located where it stays larger is a jump of the corrector to another branch.
const SINGULAR: f64 = 1e-3;

/// A converged point in unknowns `z = (μ, λ)` with its unit tangent (scaled) and the side of
/// its limits each stop is on (in equation order).
struct Point {
    z: Vec<f64>,
    tangent: Vec<f64>,
    sides: Vec<Side>,
}

/// The continuation's state: the bordered problem, Newton, the work done.
struct Tracer<'m> {
    model: &'m Model,
    grid: Grid,
    problem: PathProblem<'m>,
    newton: Newton,
    iterations: usize,
    /// Newton iterations of the last step.
    last: usize,
}

impl<'m> Tracer<'m> {
    /// The unit tangent at the converged `z`, oriented by the problem's current tangent (or by
    /// `dλ > 0` when that is `e_λ`).
    fn tangent(&mut self, z: &[f64]) -> Result<Vec<f64>, CoreError> {
        let n = self.problem.len();
        let pattern = self.problem.jacobian_pattern();
        let (mut r, mut jac) = (vec![0.0; n], vec![0.0; pattern.len()]);
        self.problem.residual_and_jacobian(z, &mut r, &mut jac)?;
        let mut solver = LinearSolver::new(LinearSolverKind::Auto, n, &pattern)?;
        solver.factor(&jac)?;
        let mut t = vec![0.0; n];
        t[n - 1] = 1.0;
        solver.solve_in_place(&mut t)?;
        for (i, v) in t.iter_mut().enumerate() {
            *v /= self.problem.scale(i);
        }
        let norm = t.iter().map(|v| v * v).sum::<f64>().sqrt();
        t.iter_mut().for_each(|v| *v /= norm);
        Ok(t)
    }

    /// Corrects the step `ds` from `from`: the new point and its tangent.
    fn step(&mut self, from: &Point, ds: f64) -> Result<Point, CoreError> {
        let n = self.problem.len();
        self.problem.anchor.clone_from(&from.z);
        self.problem.tangent.clone_from(&from.tangent);
        self.problem.ds = ds;
        self.hold(&from.sides);
        let mut z: Vec<f64> =
            (0..n).map(|i| from.z[i] + ds * from.tangent[i] * self.problem.scale(i)).collect();
        let solved = self.newton.solve(&mut self.problem, &mut z);
        self.last = match &solved {
            Ok(s) => s.iterations,
            Err(e) => e.not_converged().map_or(0, |nc| nc.iterations),
        };
        self.iterations += self.last;
        solved?;
        let tangent = self.tangent(&z)?;
        let sides = self.sides(&z, &tangent, &from.sides)?;
        Ok(Point { z, tangent, sides })
    }

    /// The joint set at `z`'s `λ` and the end states there.
    fn ends_at(&mut self, z: &[f64]) -> Result<(JointSet, Vec<f64>, Vec<f64>), CoreError> {
        let m = z.len() - 1;
        let joints = self.problem.joints_at(z[m]).clone();
        let links = links_at(self.model, z[m]);
        let (q0, q1) = marched(self.model, &links, &joints, self.grid, z[..m].to_vec())?.stacked_ends();
        Ok((joints, q0, q1))
    }

    /// Anchors the friction of equation `k` where its end is at `z` (and its touch point there
    /// too when `touched`): [`JointSet::anchor_friction`].
    fn anchor_at(&mut self, z: &[f64], k: usize, touched: bool) -> Result<(), CoreError> {
        let (_, q0, q1) = self.ends_at(z)?;
        self.problem.anchor_friction(k, &q0, &q1, touched);
        Ok(())
    }

    /// Each stop and friction at `z` (in equation order) with the rate of its coordinate along
    /// the path's unit `tangent` there (a friction's slide, by a difference along it; 0 for a
    /// stop), and the joint set.
    fn unilaterals_at(
        &mut self,
        z: &[f64],
        tangent: &[f64],
    ) -> Result<(Vec<(Unilateral, f64)>, JointSet), CoreError> {
        if !self.problem.joints_at(z[z.len() - 1]).has_stops() {
            return Ok((Vec::new(), self.problem.joints_at(z[z.len() - 1]).clone()));
        }
        let (joints, q0, q1) = self.ends_at(z)?;
        let here = joints.unilaterals(&q0, &q1);
        let mut rates = vec![0.0; here.len()];
        if here.iter().any(|u| joints.equations()[u.equation].friction.is_some()) {
            let eps = 1e-7;
            let ahead: Vec<f64> =
                z.iter().enumerate().map(|(i, v)| v + eps * tangent[i] * self.problem.scale(i)).collect();
            let (_, a0, a1) = self.ends_at(&ahead)?;
            for (rate, (u, v)) in rates.iter_mut().zip(here.iter().zip(joints.unilaterals(&a0, &a1))) {
                *rate = (v.g - u.g) / eps;
            }
        }
        Ok((here.into_iter().zip(rates).collect(), joints))
    }

    /// Holds each stop and friction on its side in `sides` (the path follows one side's smooth
    /// branch; a step that crosses a switch is cut there, [`Self::switch_between`]).
    fn hold(&mut self, sides: &[Side]) {
        let held: Vec<Option<Side>> = sides.iter().copied().map(Some).collect();
        self.problem.hold_stops(&held);
    }

    /// The side each stop and friction is on at `z` (tangent `tangent`), held on `held` until
    /// there: the side the complementarity would put it on (an open stop held past its limit is
    /// on the limit's side, a closed one pulling on its limit open, a stuck end whose force
    /// exceeds `μ N` sliding, a sliding one that turned back stuck).
    fn sides(&mut self, z: &[f64], tangent: &[f64], held: &[Side]) -> Result<Vec<Side>, CoreError> {
        if held.is_empty() {
            return Ok(Vec::new());
        }
        let (us, joints) = self.unilaterals_at(z, tangent)?;
        Ok(us.iter().zip(held).map(|((u, rate), h)| joints.side_of(u, *h, *rate)).collect())
    }

    /// Where a stop closes or opens, or a friction sticks or slides, on the step `ds` from
    /// `here` to `next` (both with the sides held as at `here`, so the step follows that side's
    /// branch past the switch), the first of those that do (by the linear guess from the ends):
    /// the point there, with the tangent and the unstable count of the side it goes on to, where
    /// it leaves them held; `None` when every one is on the same side at both ends. On the held
    /// branch the switching function ([`JointSet::switching`]) is smooth and so is the
    /// corrector's problem: regula falsi and Newton converge as fast as on a path without stops
    /// (the complementarity's corner cost the corrector 5-12 iterations per trial, and failures,
    /// on a tip pressed onto a flat). A contact that closes sticks where it touched (its
    /// friction's anchor moves there) and one that opens leaves its friction free; a friction
    /// that sticks is anchored where it stops sliding.
    fn switch_between(
        &mut self,
        here: &Point,
        ds: f64,
        next: &Point,
        stability: bool,
    ) -> Result<Option<(Point, PathPoint)>, CoreError> {
        if here.sides == next.sides {
            return Ok(None);
        }
        let m = self.problem.len() - 1;
        let (before, joints) = self.unilaterals_at(&here.z, &here.tangent)?;
        let (after, _) = self.unilaterals_at(&next.z, &next.tangent)?;
        let friction_of = |i: usize| joints.friction_before(before[i].0.equation).map(|_| i - 1);
        let mut first: Option<(usize, f64, f64)> = None;
        let mut earliest = f64::INFINITY;
        for (i, (a, b)) in here.sides.iter().zip(&next.sides).enumerate() {
            // A friction whose contact opens or closes follows the contact.
            let contact_switches = i + 1 < here.sides.len()
                && friction_of(i + 1) == Some(i)
                && here.sides[i + 1] != next.sides[i + 1];
            if a == b || contact_switches {
                continue;
            }
            let f = |(u, rate): &(Unilateral, f64)| joints.switching(u, *rate, *a, *b);
            let (f0, f1) = (f(&before[i]), f(&after[i]));
            let fraction = if f0 == f1 { 0.0 } else { f0 / (f0 - f1) };
            if fraction < earliest {
                earliest = fraction;
                first = Some((i, f0, f1));
            }
        }
        let Some((i, f0, f1)) = first else { return Ok(None) };
        let (from, to) = (here.sides[i], next.sides[i]);
        let switching = move |t: &mut Tracer, p: &Point| -> Result<f64, CoreError> {
            let (us, joints) = t.unilaterals_at(&p.z, &p.tangent)?;
            let (u, rate) = &us[i];
            Ok(joints.switching(u, *rate, from, to))
        };
        let mut p = self.locate(here, ds, (f0, f1), switching)?;
        let side = match (from, to) {
            // A stop leaves a limit (to open), or reaches one.
            (Side::Lower | Side::Upper, _) => Side::Open,
            (Side::Open, Side::Lower | Side::Upper) => to,
            // A friction.
            _ => to,
        };
        p.sides.clone_from(&here.sides);
        p.sides[i] = side;
        match friction_of(i) {
            Some(f) if side == Side::Lower => {
                p.sides[f] = Side::Stick;
                self.anchor_at(&p.z, before[f].0.equation, true)?;
            }
            Some(f) if side == Side::Open => p.sides[f] = Side::Open,
            _ if side == Side::Stick => self.anchor_at(&p.z, before[i].0.equation, false)?,
            _ => {}
        }
        // The tangent oriented as the step's (the problem's tangent is `here`'s after locate).
        self.hold(&p.sides);
        p.tangent = self.tangent(&p.z)?;
        let point = self.point(&p.z, PointKind::Contact, p.tangent[m], stability)?;
        Ok(Some((p, point)))
    }

    /// The path point at `z`: its equilibrium as a static result, with its unstable count
    /// when asked.
    fn point(
        &mut self,
        z: &[f64],
        kind: PointKind,
        slope: f64,
        stability: bool,
    ) -> Result<PathPoint, CoreError> {
        let m = z.len() - 1;
        let lambda = z[m];
        let model = self.model;
        let joints = self.problem.joints_at(lambda).clone();
        let links = links_at(model, lambda);
        let grid = self.grid;
        let eq = marched(model, &links, &joints, grid, z[..m].to_vec())?;
        let unstable = if stability {
            unstable_directions(model, ramped_props(model, lambda), &eq, joints.clone())
        } else {
            Err(crate::equilibrium_result::NOT_ASKED.into())
        };
        let equilibrium = static_result(model, eq, &joints, unstable);
        let unstable = equilibrium.unstable;
        Ok(PathPoint { lambda, kind, unstable, slope, equilibrium })
    }

    /// The statics' shooting matrix `J` at fixed `λ` at `z`.
    fn statics_jacobian(&mut self, z: &[f64]) -> Result<PatternMatrix, CoreError> {
        let m = z.len() - 1;
        let joints = self.problem.joints_at(z[m]).clone();
        let links = links_at(self.model, z[m]);
        let mut shooting = MultipleShooting::new(&links, &joints, self.grid.shooting)?;
        let pattern = shooting.jacobian_pattern();
        let (mut r, mut values) = (vec![0.0; m], vec![0.0; pattern.len()]);
        shooting.residual_and_jacobian(&z[..m], &mut r, &mut values)?;
        Ok(PatternMatrix { pattern, values })
    }

    /// Newton at fixed `λ = lambda` from `z` (its μ), in place.
    fn solve_at(&mut self, z: &mut [f64], lambda: f64) -> Result<(), CoreError> {
        let m = z.len() - 1;
        let joints = self.problem.joints_at(lambda).clone();
        let links = links_at(self.model, lambda);
        let mut shooting = MultipleShooting::new(&links, &joints, self.grid.shooting)?;
        let mut newton = Newton::new(NewtonOptions { max_iterations: 40, ..Default::default() })?;
        self.iterations += newton.solve(&mut shooting, &mut z[..m])?.iterations;
        z[m] = lambda;
        Ok(())
    }

    /// Locates where `f` (of a point reached from `from` by the step `ds`) changes sign
    /// between `from` (`f0`) and the point `ds` ahead (`f1`), by regula falsi on the step.
    fn locate(
        &mut self,
        from: &Point,
        ds: f64,
        (f0, f1): (f64, f64),
        f: impl Fn(&mut Self, &Point) -> Result<f64, CoreError>,
    ) -> Result<Point, CoreError> {
        let mut bracket = Illinois::new(0.0, f0, ds, f1);
        let mut best = None;
        for _ in 0..40 {
            let mut c = bracket.trial();
            // Right at a bifurcation the corrector does not converge (both branches cross
            // there, its matrix is singular): a failed trial is retried halfway along the
            // bracket, and when that fails too, the last converged trial, as close as the
            // corrector gets, is the answer if the bracket is already narrow. A wide one has
            // located nothing: where a branch turns sharply inside the step (an imperfect
            // column near P_cr), the corrector fails on the turn.
            let p = match self.step(from, c) {
                Ok(p) => p,
                Err(_) => {
                    c = bracket.midpoint();
                    match (self.step(from, c), best) {
                        (Ok(p), _) => p,
                        (Err(_), Some(p)) if bracket.width() <= NARROW * ds.abs() => return Ok(p),
                        (Err(e), _) => return Err(e),
                    }
                }
            };
            let fc = f(self, &p)?;
            // Relative to the ends' values: dλ/ds in scaled unknowns is small throughout when
            // λ's scale is large (a path to 1e3 found a maximum 1.3e-5 short of it at 1e-10).
            let done = fc.abs() <= 1e-10 * f0.abs().max(f1.abs()) || bracket.width() <= 1e-9 * ds.abs();
            best = Some(p);
            if done {
                break;
            }
            bracket.update(c, fc);
        }
        Ok(best.expect("at least one trial"))
    }

    /// An estimate of the smallest singular value of the statics' `J` at `z` (rows and
    /// unknowns in their scales): `1/|J⁻¹v|` for a fixed unit `v`, from above and within the
    /// factor `v`'s share of the left singular vector. Zero at a limit or bifurcation point, and
    /// not small at a point where a sign change was located only because the corrector jumped
    /// to another branch there. (Inverse iteration does not converge to `σ_min` here: the
    /// left and right null vectors of a shooting matrix can be nearly orthogonal, and the
    /// perfect column's second step gave 0.66 where the first gave 2e-12.)
    fn smallest_singular_value(&mut self, z: &[f64]) -> Result<f64, CoreError> {
        let m = z.len() - 1;
        let mut jac = self.statics_jacobian(z)?;
        for (v, &(i, j)) in jac.values.iter_mut().zip(&jac.pattern) {
            *v *= self.problem.scale(j) / self.problem.residual_scale(i);
        }
        let mut solver = LinearSolver::new(LinearSolverKind::Auto, m, &jac.pattern)?;
        if solver.factor(&jac.values).is_err() {
            return Ok(0.0);
        }
        let mut v: Vec<f64> = (0..m).map(|i| 1.0 + 0.37 * ((i * 7919) % 13) as f64).collect();
        let norm = dot(&v, &v).sqrt();
        v.iter_mut().for_each(|x| *x /= norm);
        if solver.solve_in_place(&mut v).is_err() {
            return Ok(0.0);
        }
        Ok(1.0 / dot(&v, &v).sqrt())
    }

    /// Whether `located`, where a sign change along the step from `from` was narrowed down,
    /// is a singular point of the path: its `J`'s smallest singular value [`SINGULAR`] times
    /// `from`'s or less.
    fn is_singular(&mut self, from: &Point, located: &Point) -> Result<bool, CoreError> {
        let reference = self.smallest_singular_value(&from.z)?;
        Ok(self.smallest_singular_value(&located.z)? <= SINGULAR * reference)
    }
}

/// The value of output `name` in `r`.
fn output(r: &StaticResult, name: &str) -> Option<f64> {
    r.outputs().into_iter().find(|(k, _)| k == name).map(|(_, v)| v)
}

/// The scene's load path with its settings `path` (its own `[path]`, or the defaults).
pub fn trace_path(model: &Model, path: &PathSettings) -> Result<PathResult, SimError> {
    let path = &checked_settings(model, path)?;
    let start = Instant::now();
    let grid = static_grid(model)?;
    let joints = JointSet::held(model).map_err(SimError::Setup)?;
    let failed =
        |joints: &JointSet, source| SimError::Static { hint: failure_hint(model, joints, &source), source };
    let range = (path.to - path.from).abs();
    let problem = PathProblem::new(model, grid, joints.clone(), range).map_err(|e| failed(&joints, e))?;
    let newton = Newton::new(NewtonOptions { max_iterations: 12, ..Default::default() })
        .map_err(|e| failed(&joints, e))?;
    let mut tracer = Tracer { model, grid, problem, newton, iterations: 0, last: 0 };
    let (points, stop) = tracer.trace(path).map_err(|e| failed(&joints, e))?;
    Ok(PathResult {
        scene: model.name.clone(),
        points,
        stop,
        newton_iterations: tracer.iterations,
        wall_time: start.elapsed().as_secs_f64(),
    })
}

/// The settings by their rules, for a static scene held to ground whose stop bound names an
/// output it has.
fn checked_settings(model: &Model, path: &PathSettings) -> Result<PathSettings, SimError> {
    if model.analysis.dynamic {
        return Err(SimError::Setup(format!(
            "scene \"{}\" is dynamic: a load path is of a static scene",
            model.name
        )));
    }
    let floating = model.floating_links();
    if !floating.is_empty() {
        return Err(SimError::Setup(format!(
            "links {floating:?} are not connected to ground: a load path needs a ground or slider joint"
        )));
    }
    let path = path.clone().checked().map_err(|e| SimError::Setup(e.to_string()))?;
    if let Some(stop) = &path.stop {
        let columns: Vec<String> = probe_columns(model);
        let known = columns.contains(&stop.output)
            || stop.output == "energy.strain"
            || model
                .joints
                .iter()
                .any(|j| ["Fx", "Fy", "M"].iter().any(|q| format!("{}.{q}", j.name) == stop.output));
        if !known {
            return Err(SimError::Setup(format!("[path] stop: no output \"{}\"", stop.output)));
        }
    }
    Ok(path)
}

/// The next path step after a correction that took `iterations`: longer after an easy one
/// (up to `max_step`), shorter after a hard one.
fn next_step(ds: f64, iterations: usize, max_step: f64) -> f64 {
    if iterations <= 3 {
        (ds * 1.5).min(max_step)
    } else if iterations >= 7 {
        ds * 0.6
    } else {
        ds
    }
}

/// What a corrected step came to.
enum Advance {
    /// The step left the path or could not be followed: why (it is retried shorter).
    Rejected(String),
    /// The path ends here: why.
    Ended(String),
    /// It goes on from this point after a correction that took this many iterations.
    On(Point, usize),
    /// It switched onto the branch crossing a bifurcation: its first point.
    Switched(Point),
    /// A stop closed or opened on the step: the point there (it goes on from there).
    Contact(Point, Box<PathPoint>),
}

/// Whether the unstable count changed along a step, and where.
enum Crossing {
    /// It did not (or the counts are not known).
    None,
    /// At this point, where `det J` crosses zero on the path.
    At(Point),
    /// Nowhere on the path: why.
    Unlocated(String),
}

impl Tracer<'_> {
    /// The whole path: its points in order and why it ended.
    fn trace(&mut self, path: &PathSettings) -> Result<(Vec<PathPoint>, String), CoreError> {
        let m = self.problem.len() - 1;
        let direction = (path.to - path.from).signum();
        let mut here = self.first(path, direction)?;
        let mut points = vec![self.point(&here.z, PointKind::Start, here.tangent[m], path.stability)?];
        let mut ds = path.step;
        let mut switched = false;
        // Switches in a row at one point: a few where several stops switch together, without
        // end where none of their sides holds beyond it.
        let (mut last_switch, mut repeats): (Option<Vec<f64>>, usize) = (None, 0);
        let most_repeats = 2 * here.sides.len();
        loop {
            if let Some(signal) = crate::interrupt::requested() {
                return Ok((points, format!("a {} that interrupted it", crate::interrupt::name(signal))));
            }
            if points.len() >= path.max_points {
                return Ok((points, format!("the most points, {}", path.max_points)));
            }
            let advance = match self.step(&here, ds) {
                Ok(next) => match self.switch_between(&here, ds, &next, path.stability) {
                    // A switch beyond the end value: the shorter steps to it do not cross it.
                    Ok(Some((p, point))) if (p.z[m] - path.to) * direction < 0.0 => {
                        Advance::Contact(p, Box::new(point))
                    }
                    Err(e) => Advance::Rejected(format!("a stop closed or opened at no located point ({e})")),
                    _ => match self.left_path(&here, &next) {
                        Some(why) => Advance::Rejected(why),
                        None => self.advance(&here, ds, next, &mut points, path, !switched)?,
                    },
                },
                Err(e) => Advance::Rejected(e.to_string()),
            };
            match advance {
                Advance::Rejected(why) => {
                    ds *= 0.5;
                    if ds < path.min_step {
                        let stop = format!(
                            "the corrector failed at λ = {:.6} with the path step at its minimum: {why}",
                            here.z[m]
                        );
                        return Ok((points, stop));
                    }
                }
                Advance::Ended(why) => return Ok((points, why)),
                Advance::On(next, iterations) => {
                    here = next;
                    ds = next_step(ds, iterations, path.max_step);
                }
                Advance::Switched(first) => {
                    here = first;
                    ds = path.step;
                    switched = true;
                }
                Advance::Contact(p, point) => {
                    let same = last_switch.as_ref().is_some_and(|z| {
                        let apart =
                            (0..=m).map(|i| ((p.z[i] - z[i]) / self.problem.scale(i)).powi(2)).sum::<f64>();
                        apart.sqrt() <= 1e-9
                    });
                    repeats = if same { repeats + 1 } else { 0 };
                    last_switch = Some(p.z.clone());
                    points.push(*point);
                    if repeats > most_repeats {
                        let stop = format!(
                            "stops or contacts switching back and forth at λ = {:.6} without the path moving on: \
                             no side of theirs holds beyond it (a contact that can neither stick nor slide: \
                             an inextensible link drawn straight against its stuck end, or a link lying \
                             along the obstacle, whose contact along its length is not modelled)",
                            p.z[m]
                        );
                        return Ok((points, stop));
                    }
                    here = p;
                }
            }
        }
    }

    /// Why the corrected point `next`, the step `ds` from `here`, is not on `here`'s branch,
    /// if its tangent turned by more than [`MAX_TURN`]. (The corrector's distance from the
    /// predictor tells nothing more: an imperfect column's jump to the nearly straight branch
    /// moved the point by 0.01-0.4 of the step, as on the path itself, and next to a
    /// bifurcation, where the tangent is ill-determined, a point on the path moved by up to 38
    /// times a step of 1e-6.)
    fn left_path(&self, here: &Point, next: &Point) -> Option<String> {
        (dot(&next.tangent, &here.tangent) < MAX_TURN.cos()).then(|| "the tangent turned too sharply".into())
    }

    /// The path from `here` to `next`, the step `ds` ahead: the points it adds to `points` (a
    /// limit point, a bifurcation, the end value, `next` itself) and how it goes on. A step
    /// across which `dλ/ds` or the unstable count changes sign where no point of the path
    /// makes it change (the corrector jumped to another branch) is rejected.
    fn advance(
        &mut self,
        here: &Point,
        ds: f64,
        next: Point,
        points: &mut Vec<PathPoint>,
        path: &PathSettings,
        may_switch: bool,
    ) -> Result<Advance, CoreError> {
        let m = self.problem.len() - 1;
        let iterations = self.last;
        let passed_end = (next.z[m] - path.to) * (path.to - path.from).signum() >= 0.0;
        // A limit point between: dλ/ds changed sign.
        let mut limit = None;
        if next.tangent[m] * here.tangent[m] < 0.0 && !passed_end {
            let f = |_: &mut Tracer, p: &Point| Ok(p.tangent[m]);
            let located = self.locate(here, ds, (here.tangent[m], next.tangent[m]), f);
            match located {
                Ok(p) if self.is_singular(here, &p)? => {
                    limit = Some(self.point(&p.z, PointKind::Limit, 0.0, path.stability)?);
                }
                Ok(_) => {
                    return Ok(Advance::Rejected("dλ/ds changed sign by a jump to another branch".into()));
                }
                Err(e) => {
                    return Ok(Advance::Rejected(format!(
                        "dλ/ds changed sign at no located limit point ({e})"
                    )));
                }
            }
        }
        if passed_end {
            points.push(self.end_point(here, ds, &next, path)?);
            return Ok(Advance::Ended(format!("the end value λ = {}", path.to)));
        }
        let point = self.point(&next.z, PointKind::Regular, next.tangent[m], path.stability)?;
        let before = limit.as_ref().or(points.last()).and_then(|p| p.unstable);
        let crossing = match (before, point.unstable) {
            (Some(a), Some(b)) if a != b && limit.is_none() => {
                self.bifurcation_between(here, ds, &next, (a, b))
            }
            _ => Crossing::None,
        };
        points.extend(limit);
        match crossing {
            Crossing::Unlocated(why) => return Ok(Advance::Rejected(why)),
            Crossing::At(p) => {
                points.push(self.point(&p.z, PointKind::Bifurcation, p.tangent[m], path.stability)?);
                if path.switch_branch && may_switch {
                    let first = self.onto_crossing_branch(p, path)?;
                    points.push(self.point(
                        &first.z,
                        PointKind::Regular,
                        first.tangent[m],
                        path.stability,
                    )?);
                    return Ok(Advance::Switched(first));
                }
            }
            Crossing::None => {}
        }
        let bound = path.stop.as_ref().and_then(|s| {
            let v = output(&point.equilibrium, &s.output)?;
            (!(s.min..=s.max).contains(&v))
                .then(|| format!("{} = {v:e} left [{:e}, {:e}]", s.output, s.min, s.max))
        });
        points.push(point);
        if let Some(why) = bound {
            points.last_mut().expect("pushed").kind = PointKind::End;
            return Ok(Advance::Ended(why));
        }
        Ok(Advance::On(next, iterations))
    }

    /// Where the unstable count, `a` at `here` and `b` at `next` (the step `ds` ahead), changes
    /// on the path between: the bifurcation, located on `det J` of the statics at fixed λ.
    fn bifurcation_between(
        &mut self,
        here: &Point,
        ds: f64,
        next: &Point,
        (a, b): (usize, usize),
    ) -> Crossing {
        let sign_det = |t: &mut Tracer, p: &Point| -> Result<f64, CoreError> {
            let jac = t.statics_jacobian(&p.z)?;
            Ok(crate::modes::signed_det(p.z.len() - 1, &jac))
        };
        let unlocated = |why: String| {
            Crossing::Unlocated(format!(
                "the unstable count changed from {a} to {b} at no point of the path ({why})"
            ))
        };
        let located = sign_det(self, here)
            .and_then(|f0| Ok((f0, sign_det(self, next)?)))
            .and_then(|f| self.locate(here, ds, f, sign_det));
        match located.and_then(|p| Ok((self.is_singular(here, &p)?, p))) {
            Ok((true, p)) => Crossing::At(p),
            Ok((false, _)) => unlocated("the step jumped to another branch".into()),
            Err(e) => unlocated(e.to_string()),
        }
    }

    /// The first point: the equilibrium at `from` (the unstressed one at 0), by Newton at fixed
    /// λ, with its tangent of the path's `direction` in λ, after λ's scale is set.
    fn first(&mut self, path: &PathSettings, direction: f64) -> Result<Point, CoreError> {
        let m = self.problem.len() - 1;
        let mut z = initial_unknowns(self.model, self.grid.subintervals());
        z.push(path.from);
        let sides = self.start_sides(&mut z, path.from)?;
        self.problem.tangent = vec![0.0; m + 1];
        self.problem.tangent[m] = direction;
        self.problem.anchor.clone_from(&z);
        let mut tangent = self.tangent(&z)?;
        // λ's scale: the load that moves the unknowns by one typical magnitude at the start, so
        // that a path step weighs load and deformation alike whatever the load's units; but no
        // smaller than a twentieth of the range per longest step, else a path that hardly moves
        // the unknowns (a hold of microns) would crawl to its end value.
        let response = (tangent[..m].iter().map(|v| v * v).sum::<f64>()).sqrt() / tangent[m].abs();
        let response = response.max(1.0 / (20.0 * path.max_step));
        if response.is_finite() && response > 0.0 {
            self.problem.range *= response;
            tangent = self.tangent(&z)?;
        }
        if tangent[m] * direction < 0.0 {
            tangent.iter_mut().for_each(|v| *v = -*v);
        }
        Ok(Point { z, tangent, sides })
    }

    /// Solves the start at `lambda` from `z` (its μ) and returns each stop's and friction's
    /// side there, holding them so. The start is solved frictionless: a contact closed there
    /// sticks where it rests (its friction anchored there), as it would after a frictionless
    /// approach, and the others' friction is free until they touch.
    fn start_sides(&mut self, z: &mut [f64], lambda: f64) -> Result<Vec<Side>, CoreError> {
        let (us, joints) = self.unilaterals_at(z, &vec![0.0; z.len()])?;
        let free: Vec<Option<Side>> = us
            .iter()
            .map(|(u, _)| joints.equations()[u.equation].friction.as_ref().map(|_| Side::Open))
            .collect();
        self.problem.hold_stops(&free);
        self.solve_at(z, lambda)?;
        let (us, joints) = self.unilaterals_at(z, &vec![0.0; z.len()])?;
        let mut sides: Vec<Side> = us.iter().map(|(u, _)| joints.side_of(u, Side::Open, 0.0)).collect();
        for (i, (u, _)) in us.iter().enumerate() {
            if let Some(f) = joints.friction_before(u.equation)
                && sides[i] == Side::Lower
            {
                self.anchor_at(z, f, true)?;
                sides[i - 1] = Side::Stick;
            }
        }
        self.hold(&sides);
        Ok(sides)
    }

    /// The end value itself, between `here` and `next` (the step `ds` that passed it): regula
    /// falsi on `λ − to` along the step, then exactly at `to` (regula falsi stops within 1e-10).
    fn end_point(
        &mut self,
        here: &Point,
        ds: f64,
        next: &Point,
        path: &PathSettings,
    ) -> Result<PathPoint, CoreError> {
        let m = self.problem.len() - 1;
        let f = |_: &mut Tracer, p: &Point| Ok(p.z[m] - path.to);
        let mut end = self.locate(here, ds, (here.z[m] - path.to, next.z[m] - path.to), f)?;
        self.solve_at(&mut end.z, path.to)?;
        self.point(&end.z, PointKind::End, end.tangent[m], path.stability)
    }

    /// From the bifurcation point `p` onto the branch that crosses there, along the null vector
    /// of `J`: the first point on it, with the secant from `p` as its tangent.
    fn onto_crossing_branch(&mut self, p: Point, path: &PathSettings) -> Result<Point, CoreError> {
        let m = self.problem.len() - 1;
        let tangent = branch_tangent(self, &p)?;
        let start = Point { z: p.z, tangent, sides: p.sides };
        // The first step's own tangent is ill-determined so near the bifurcation (the bordered
        // matrix is nearly singular in the old branch's direction): the secant from the
        // bifurcation replaces it.
        let mut first = self.step(&start, path.step)?;
        let mut secant: Vec<f64> =
            (0..=m).map(|i| (first.z[i] - start.z[i]) / self.problem.scale(i)).collect();
        let norm = dot(&secant, &secant).sqrt();
        secant.iter_mut().for_each(|v| *v /= norm);
        first.tangent = secant;
        Ok(first)
    }
}

/// The unit tangent (scaled unknowns) of the branch crossing the bifurcation point `p`: the
/// null vector of the statics' `J` at fixed λ (two steps of inverse iteration), less its part
/// along the branch arrived on, oriented so that its largest component is positive.
fn branch_tangent(tracer: &mut Tracer, p: &Point) -> Result<Vec<f64>, CoreError> {
    let m = p.z.len() - 1;
    let mut a = tracer.statics_jacobian(&p.z)?.dense(m);
    // A hair off the singular point, so that the factorisation exists.
    let big = (0..m).map(|i| a[(i, i)].abs()).fold(0.0f64, f64::max).max(1.0);
    for i in 0..m {
        a[(i, i)] += 1e-12 * big;
    }
    let lu = DenseLu::new(a.as_ref());
    let mut v = faer::Mat::<f64>::from_fn(m, 1, |i, _| 1.0 + 0.37 * ((i * 7919) % 13) as f64);
    for _ in 0..2 {
        v = lu.solve(v.as_ref());
        let n = (0..m).map(|i| v[(i, 0)].abs()).fold(0.0f64, f64::max);
        v = faer::Mat::from_fn(m, 1, |i, _| v[(i, 0)] / n);
    }
    let mut t: Vec<f64> = (0..m).map(|i| v[(i, 0)] / tracer.problem.scale(i)).collect();
    t.push(0.0);
    // The bordered system's null space there is spanned by the branch arrived on and by the
    // null vector: the new branch's direction is the part orthogonal to the old one (else the
    // arclength plane can cut the old branch first, and the corrector goes back to it).
    let along = dot(&t, &p.tangent);
    t.iter_mut().zip(&p.tangent).for_each(|(x, o)| *x -= along * o);
    let norm = dot(&t, &t).sqrt();
    let largest = t.iter().copied().fold(0.0f64, |a, b| if b.abs() > a.abs() { b } else { a });
    let sign = largest.signum() / norm;
    Ok(t.iter().map(|x| x * sign).collect())
}
