//! Stops and contacts in a run: each step is solved with every stop and contact held on the
//! side it had at the step's start (closed: its coordinate at the limit, its reaction free;
//! open: its balance), as along a load path, so that every step's problem stays smooth. A
//! step at whose end one of them is on its other side (an open one past its limit, a closed one
//! pulling on it) is cut where it switched: the instant is located by regula falsi on the
//! sub-step's length, on the same switching function as a load path's ([`JointSet::switching`],
//! continuous across the switch). The step then goes on from there with the new side.
//!
//! # The impact law
//! Where a stop or a contact closes, Newton's law acts on the mechanism's rigid-body motion:
//! the rate of its coordinate `ġ⁻` turns into `ġ⁺ = −e ġ⁻` (`e` the joint's `restitution`) by
//! the impulse of least kinetic energy that keeps every joint condition
//! ([`impulsive_change`]): each link's velocity field changes by a rigid motion. For rigid links
//! and bodies that is the exact impact of rigid bodies. An elastic link's bending rates are
//! left as they are: the part of its motion that the impact does not reverse rings on in its
//! bending modes, which the run resolves (or generalized-α damps). With `e > 0` the contact
//! opens again at once; with `e = 0`, or an impact too slow to rebound within the step, it
//! stays closed while its reaction pushes, and opens where that falls to zero. The kinetic
//! energy the impact takes is counted in the balance (`energy.impacts`).

use gmsm_core::Illinois;

use super::simulation::Simulation;
use super::solver::{auto_subintervals_for, stiffness_exponent};
use super::velocities::{
    BoundaryFn, Part, add_velocities, history_rate, hold_elastic_ends, impulsive_change, rigid_part_rate,
};
use crate::error::SimError;
use crate::integrator::Scheme;
use crate::joints::{Side, Stop, Unilateral, eval_constraint};
use crate::observe::Configuration;
use crate::results::{ContactEvent, ContactEventKind};

/// Switches within one step after which an impact no longer rebounds: a contact that bounces
/// ever faster (a ball coming to rest, `e > 0`) rests instead of being located without end.
const BOUNCES_PER_STEP: usize = 8;

/// Switches within one step after which the step fails with the reason.
const SWITCHES_PER_STEP: usize = 64;

/// Regula falsi stops where the switching function is within this fraction of its change
/// over the step, or the bracket within this fraction of the step.
const LOCATE_TOL: f64 = 1e-11;

impl Simulation {
    /// The sides of the stops and contacts at the start: at a limit (to rounding) closed, else
    /// open. One closed with nothing pressing it opens at the first step's start.
    pub(super) fn initial_sides(&mut self) {
        let sides: Vec<Side> =
            self.unilaterals_now().iter().enumerate().map(|(i, u)| self.stop(i).1.resting(u.g)).collect();
        self.state.sides = sides;
    }

    /// Holds the stops and contacts on the state's sides.
    pub(super) fn hold_sides(&mut self) {
        let held: Vec<Option<Side>> = self.state.sides.iter().copied().map(Some).collect();
        self.problem.joints.hold_stops(&held);
    }

    /// The equation of unilateral `i` (the `i`-th stop or contact in equation order: a run's
    /// unilaterals are stops) and its stop.
    fn stop(&self, i: usize) -> (usize, &Stop) {
        let stops = self.problem.joints.equations().iter().enumerate();
        stops
            .filter_map(|(k, e)| e.stop.as_ref().map(|s| (k, s)))
            .nth(i)
            .expect("a run's unilaterals are stops")
    }

    /// The stops and contacts at the state, read with the joint equations of the step that
    /// reached it (their reactions are that step's).
    fn unilaterals_now(&self) -> Vec<Unilateral> {
        let (q0, q1) = self.state.boundary_states(self.problem.model.links.len());
        self.problem.joints.unilaterals(&q0, &q1)
    }

    /// A step of `h` through the switches of its stops and contacts (module docs); on failure
    /// the state is as before it.
    pub(super) fn step_through_contacts(&mut self, h: f64, scheme: Scheme) -> Result<(), SimError> {
        let (before_step, events) = (self.state.clone(), self.stepper.stats.contact_events.len());
        let result = self.switching_substeps(h, scheme);
        if result.is_err() {
            self.state = before_step;
            self.stepper.stats.contact_events.truncate(events);
        }
        result
    }

    fn switching_substeps(&mut self, h: f64, scheme: Scheme) -> Result<(), SimError> {
        let (t_end, dt) = (self.state.t + h, self.problem.dt);
        let shortest = self.shortest_substep(scheme);
        let (mut switches, mut just) = (0, None);
        // The unilateral that switched at the instant now and how often; one held over a sub-step.
        let (mut instant, mut ignore): (Option<(usize, usize)>, Option<usize>) = (None, None);
        loop {
            let left = t_end - self.state.t;
            if left <= LOCATE_TOL * dt {
                return Ok(());
            }
            self.hold_sides();
            let start = self.state.clone();
            let before = self.unilaterals_now();
            self.stepper.take_step(&mut self.problem, &mut self.state, left, scheme)?;
            let after = self.unilaterals_now();
            let found = self.first_switch(&before, &after, just, ignore.take());
            let Some((i, to, f0, f1)) = found else { return Ok(()) };
            let end = self.state.clone();
            let from = self.state.sides[i];
            let floor = (shortest / left).min(1.0);
            let theta = self.locate(&start, left, scheme, i, (from, to), (f0, f1), floor)?;
            if theta == 1.0 {
                self.state = end;
            }
            switches += 1;
            if switches > SWITCHES_PER_STEP {
                return Err(SimError::Setup(format!(
                    "{} switched {switches} times in the step to t = {t_end:.6} s: it neither rests nor \
                     leaves (a stop or contact chattering); a smaller dt, or a restitution of 0, may settle it",
                    self.joint_name(i)
                )));
            }
            if theta == 0.0 {
                self.state = start;
                let repeats = match instant {
                    Some((j, n)) if j == i => n + 1,
                    _ => 1,
                };
                instant = Some((i, repeats));
                if repeats >= 3 && from != Side::Open {
                    // It would leave the limit at the instant it came to rest there, and come
                    // back at once: an elastic end that the held end pulls on while free it
                    // moves in. Held over the next sub-step, its reaction settles.
                    ignore = Some(i);
                    instant = None;
                    continue;
                }
            } else {
                instant = None;
            }
            self.switch(i, from, to, switches > BOUNCES_PER_STEP)?;
            just = Some(i);
            self.restart_after_substeps();
        }
    }

    /// The shortest sub-step that the grid in force resolves (a sub-step stiffens the u-ODE as
    /// `λ ∝ h^{-1/2}`): halved from `dt` while the automatic `N` for it is within twice the grid's,
    /// down to `LOCATE_TOL dt` (rigid links have no u-ODE to stiffen).
    fn shortest_substep(&self, scheme: Scheme) -> f64 {
        let (model, dt) = (&self.problem.model, self.problem.dt);
        let n = self.state.grid.subintervals();
        let mut h = dt;
        let resolves = |h: f64| {
            let lambda = stiffness_exponent(model, scheme.ca(h));
            lambda == 0.0 || auto_subintervals_for(lambda) <= 2 * n
        };
        while h > LOCATE_TOL * dt && resolves(0.5 * h) {
            h *= 0.5;
        }
        h
    }

    /// The stop or contact that switches first on the step from `before` to `after` (by the
    /// linear guess between its switching function's values there), with the side it goes to
    /// and those values, `ignore` left out. The one `just` switched at the step's start has a switching function
    /// there of the side it left (its reaction is unknown until a step on its new side): it is
    /// taken as just inside the new side.
    fn first_switch(
        &self,
        before: &[Unilateral],
        after: &[Unilateral],
        just: Option<usize>,
        ignore: Option<usize>,
    ) -> Option<(usize, Side, f64, f64)> {
        let joints = &self.problem.joints;
        let mut first: Option<(usize, Side, f64, f64)> = None;
        let mut earliest = f64::INFINITY;
        for (i, (a, b)) in before.iter().zip(after).enumerate() {
            let held = self.state.sides[i];
            let to = joints.side_of(b, held, 0.0);
            if to == held || ignore == Some(i) {
                continue;
            }
            let f1 = joints.switching(b, 0.0, held, to);
            let f0 = match joints.switching(a, 0.0, held, to) {
                f if just == Some(i) && f <= 0.0 => f64::MIN_POSITIVE,
                f => f,
            };
            let fraction = if f0 <= 0.0 { 0.0 } else { f0 / (f0 - f1) };
            if fraction < earliest {
                earliest = fraction;
                first = Some((i, to, f0, f1));
            }
        }
        first
    }

    /// The fraction `θ` of the step `left` from `start` where unilateral `i` switches `from` →
    /// `to`, by regula falsi (Illinois) on its switching function, `f` the values at the step's
    /// two ends; the state is left at the sub-step `θ left`. Sub-steps, and what is left of
    /// the step after them, are at least `floor` of the step: a switch before that is placed at
    /// the start (`θ = 0`), one after `1 − floor` at the end (`θ = 1`); the caller puts the
    /// state back at either.
    #[allow(clippy::too_many_arguments)]
    fn locate(
        &mut self,
        start: &super::state::RunState,
        left: f64,
        scheme: Scheme,
        i: usize,
        (from, to): (Side, Side),
        (f0, f1): (f64, f64),
        floor: f64,
    ) -> Result<f64, SimError> {
        if f0 <= 0.0 || floor >= 0.5 {
            return Ok(0.0);
        }
        let dt = self.problem.dt;
        let tol = LOCATE_TOL * (f0 - f1).abs();
        let mut bracket = Illinois::new(0.0, f0, 1.0, f1);
        let mut theta_last = 0.0;
        for _ in 0..60 {
            let (lo, hi) = (bracket.a.min(bracket.b), bracket.a.max(bracket.b));
            let guess = bracket.trial();
            let theta =
                if guess.is_finite() && guess > lo && guess < hi { guess } else { bracket.midpoint() };
            let theta = theta.clamp(floor, 1.0 - floor);
            if theta >= hi {
                // The switch lies within the shortest sub-step from the start.
                return Ok(0.0);
            }
            if theta <= lo {
                // Or from the end: it switches at the end, late by less than the shortest
                // sub-step (a contact closing there is that much inside its obstacle: drawing it
                // onto the limit from an earlier instant would do work on the mechanism).
                return Ok(1.0);
            }
            self.state = start.clone();
            self.hold_sides();
            self.stepper.take_step(&mut self.problem, &mut self.state, theta * left, scheme)?;
            theta_last = theta;
            let u = self.unilaterals_now()[i];
            let f = self.problem.joints.switching(&u, 0.0, from, to);
            if f.abs() <= tol || bracket.width() * left <= LOCATE_TOL * dt {
                return Ok(theta);
            }
            bracket.update(theta, f);
        }
        Ok(theta_last)
    }

    /// Puts unilateral `i` on its side after switching `from` → `to` at the state: a stop or
    /// contact that opens is open; one that closes takes the impact (module docs), without a
    /// rebound when `resting`.
    fn switch(&mut self, i: usize, from: Side, to: Side, resting: bool) -> Result<(), SimError> {
        let model = &self.problem.model;
        let stop = self.stop(i).1.clone();
        let gap = |q0: &[f64], q1: &[f64]| eval_constraint(&stop.gap, q0, q1);
        let rate_before = history_rate(model, &self.state, gap);
        let mut event = ContactEvent {
            t: self.state.t,
            joint: self.joint_name(i),
            kind: ContactEventKind::Release,
            rate_before,
            rate_after: rate_before,
            loss: 0.0,
        };
        if from != Side::Open {
            self.state.sides[i] = Side::Open;
            self.stepper.stats.contact_events.push(event);
            return Ok(());
        }
        // Closing: the rate towards the limit (the lower one's coordinate falls) of the whole
        // motion and of its rigid-body part, which the impact reverses.
        let sign = if to == Side::Upper { 1.0 } else { -1.0 };
        let rigid = rigid_part_rate(model, &self.problem.joints, &self.state, Part::Velocity, gap)?;
        let e = if resting { 0.0 } else { stop.restitution };
        let joints = &self.problem.joints;
        let kinetic = self.state.energy_now(model).kinetic;
        let strikes = sign * rigid > 0.0;
        if strikes {
            // The other closed stops and contacts keep their rates, as the joints do.
            let others: Vec<Stop> = (0..self.state.sides.len())
                .filter(|&j| j != i && self.state.sides[j] != Side::Open)
                .map(|j| self.stop(j).1.clone())
                .collect();
            let other_gaps: Vec<_> = others
                .iter()
                .map(|o| move |q0: &[f64], q1: &[f64]| eval_constraint(&o.gap, q0, q1))
                .collect();
            let mut rows: Vec<(&BoundaryFn<'_>, f64)> = vec![(&gap, -(1.0 + e) * rigid)];
            rows.extend(other_gaps.iter().map(|f| (f as &BoundaryFn<'_>, 0.0)));
            let dz = impulsive_change(model, joints, &self.state, &rows)?;
            add_velocities(model, joints, &mut self.state, &dz, Part::Velocity);
        }
        // It leaves the limit again where it rebounds; otherwise it rests on it, elastic ends
        // held there in the history too.
        let rebounds = strikes && e > 0.0 && sign * history_rate(model, &self.state, gap) < 0.0;
        if !rebounds {
            // At rest there, a rigid mechanism's acceleration towards the limit goes too (what
            // the integrator's history keeps of the motion before would press on it). An
            // elastic link's accelerations are its bending's: measured, changing them by a rigid
            // motion rings the link harder than leaving them.
            let rigid_only = model.links.iter().all(|l| l.props.rigid);
            for part in [Part::AccelerationLike, Part::Acceleration].into_iter().filter(|_| rigid_only) {
                let towards = rigid_part_rate(model, joints, &self.state, part, gap)?;
                let dz = impulsive_change(model, joints, &self.state, &[(&gap, -towards)])?;
                add_velocities(model, joints, &mut self.state, &dz, part);
            }
            hold_elastic_ends(model, &mut self.state, gap);
        }
        let rate_after = history_rate(model, &self.state, gap);
        let loss = kinetic - self.state.energy_now(model).kinetic;
        self.state.impacts += loss;
        self.state.sides[i] = if rebounds { Side::Open } else { to };
        event.kind = if rebounds { ContactEventKind::Impact } else { ContactEventKind::Rest };
        (event.rate_after, event.loss) = (rate_after, loss);
        self.stepper.stats.contact_events.push(event);
        Ok(())
    }

    /// The name of the joint of unilateral `i`.
    fn joint_name(&self, i: usize) -> String {
        let k = self.stop(i).0;
        self.problem.model.joints[self.problem.joints.equations()[k].joint].name.clone()
    }
}
