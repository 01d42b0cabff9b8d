//! The time-discrete problem of a run: the model, its integrator and time step, and the link
//! ODEs and joint equations that every step solves, with each step's history loaded into them.

use super::state::RunState;
use crate::integrator::{Scheme, StepCoefficients};
use crate::joints::JointSet;
use crate::link::{LinkSystem, build_link};
use crate::model::Model;

/// The time-discrete problem: the model, its integrator, and the link ODEs and joint
/// equations that every step solves.
pub(super) struct Problem {
    pub(super) model: Model,
    pub(super) scheme: Scheme,
    pub(super) dt: f64,
    pub(super) links: Vec<Box<dyn LinkSystem>>,
    pub(super) joints: JointSet,
}

impl Problem {
    /// The problem of `model` at its own time step and integrator.
    pub(super) fn new(model: Model) -> Self {
        let scheme = Scheme::of(model.analysis.integrator);
        let dt = model.analysis.dt;
        let links = model.links.iter().map(|l| build_link(l.props.clone(), true)).collect();
        let joints = JointSet::of(&model);
        Self { model, scheme, dt, links, joints }
    }

    /// A step of `h` with `scheme` from `state`: its history into the link ODEs and the lumped
    /// coordinates, the joint targets at the new time; the integrator's coefficients.
    pub(super) fn load_step(&mut self, state: &RunState, h: f64, scheme: Scheme) -> StepCoefficients {
        let mut c = scheme.at(h);
        c.shifted_lambda_step = self.model.analysis.march.max_lambda_step();
        for (link, s) in self.links.iter_mut().zip(&state.links) {
            link.load_history(&c, &s.x, &s.y, &s.psi);
        }
        self.joints.set_time(state.t + h, 1.0, &self.model.inputs);
        self.joints.set_inertia(c.ca);
        self.joints.load_history(&c, &state.lumped);
        c
    }
}
