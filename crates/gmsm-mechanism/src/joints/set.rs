//! All joint equations of a mechanism as one [`BoundaryConditions`] for the stacked link
//! states, with right-hand sides that follow the inputs in time.

use gmsm_core::BoundaryConditions;

use super::constraint::{Constraint, columns_of, eval_constraint, scale_of};
use crate::inputs::Input;

/// What the right-hand side of an equation follows in time.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Target {
    /// Constant part.
    pub base: f64,
    /// Multiplier of the driven part.
    pub scale: f64,
    /// Input driving it (`None`: the driven part is the constant 1).
    pub input: Option<usize>,
    /// Subtract the input's value at `t = 0` (angles measured from the assembly).
    pub from_start: bool,
    /// Scaled by the load factor in a continuation solve.
    pub is_load: bool,
}

impl Target {
    /// A constant target.
    pub fn constant(base: f64) -> Self {
        Self { base, ..Default::default() }
    }
}

/// One equation of the mechanism with its origin for messages.
#[derive(Debug, Clone, PartialEq)]
pub struct Equation {
    /// The shape.
    pub constraint: Constraint,
    /// Its time-dependent right-hand side.
    pub target: Target,
    /// Index of the joint that contributed it.
    pub joint: usize,
    /// What it states, for messages (`"x fixed"`, `"force balance x"`, …).
    pub label: &'static str,
}

/// All joint equations of a mechanism.
#[derive(Debug, Clone)]
pub struct JointSet {
    n: usize,
    equations: Vec<Equation>,
    values: Vec<f64>,
    columns: Vec<Vec<usize>>,
    ca: f64,
}

impl JointSet {
    /// Collects equations for a stacked state of dimension `n`.
    pub fn new(n: usize, equations: Vec<Equation>) -> Self {
        let columns = equations.iter().map(|e| columns_of(n, &e.constraint)).collect();
        let values = equations.iter().map(|e| e.target.base).collect();
        Self { n, equations, values, columns, ca: 0.0 }
    }

    /// The equations.
    pub fn equations(&self) -> &[Equation] {
        &self.equations
    }

    /// Evaluates every target at time `t` with load factor `lambda` (1 outside continuation).
    pub fn set_time(&mut self, t: f64, lambda: f64, inputs: &[Input]) {
        for (v, e) in self.values.iter_mut().zip(&self.equations) {
            let tg = &e.target;
            let driven = match tg.input {
                Some(i) => inputs[i].value(t) - if tg.from_start { inputs[i].value(0.0) } else { 0.0 },
                None => 1.0,
            };
            let factor = if tg.is_load { lambda } else { 1.0 };
            *v = tg.base + factor * tg.scale * driven;
        }
    }

    /// The acceleration coefficient `c_a` of the time step (0 in statics): force and moment
    /// equations are measured against the inertial force scale it implies.
    pub fn set_inertia(&mut self, ca: f64) {
        self.ca = ca;
    }

    /// Replaces the target of equation `index` (used by holds).
    pub fn set_target(&mut self, index: usize, target: Target, constraint: Constraint, label: &'static str) {
        let e = &mut self.equations[index];
        e.constraint = constraint;
        e.target = target;
        e.label = label;
        self.columns[index] = columns_of(self.n, &e.constraint);
    }

    fn eval(&self, k: usize, q0: &[f64], q1: &[f64]) -> f64 {
        eval_constraint(&self.equations[k].constraint, q0, q1) - self.values[k]
    }
}

impl BoundaryConditions for JointSet {
    fn len(&self) -> usize {
        self.equations.len()
    }

    fn row_scale(&self, i: usize) -> f64 {
        scale_of(&self.equations[i].constraint, self.ca)
    }

    fn residual(&self, q0: &[f64], q1: &[f64], g: &mut [f64]) {
        for (k, gk) in g.iter_mut().enumerate() {
            *gk = self.eval(k, q0, q1);
        }
    }

    fn pattern(&self) -> Vec<(usize, usize)> {
        self.columns.iter().enumerate().flat_map(|(r, cols)| cols.iter().map(move |&c| (r, c))).collect()
    }

    /// Central differences, equation by equation over its own few columns: cheap (each joint
    /// equation touches at most a few states) and accurate to about 1e-10.
    fn jacobian(&self, q0: &[f64], q1: &[f64], values: &mut [f64]) {
        let mut q = [q0.to_vec(), q1.to_vec()];
        let mut v = 0;
        for (k, cols) in self.columns.iter().enumerate() {
            for &c in cols {
                let (side, i) = (c / self.n, c % self.n);
                let base = q[side][i];
                let h = f64::EPSILON.cbrt() * base.abs().max(1.0);
                q[side][i] = base + h;
                let fp = self.eval(k, &q[0], &q[1]);
                q[side][i] = base - h;
                let fm = self.eval(k, &q[0], &q[1]);
                q[side][i] = base;
                values[v] = (fp - fm) / (2.0 * h);
                v += 1;
            }
        }
    }
}
