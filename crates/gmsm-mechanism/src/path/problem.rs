//! The corrector's system of pseudo-arclength continuation: the static shooting equations at
//! load factor `λ`, `R(μ, λ) = 0`, bordered by the arclength condition
//! `τ̂ · (ẑ − ẑ_k) = Δs` in scaled unknowns `ẑ = (μ_i / w_i, λ / Λ)`, where `w_i` are the
//! scales Newton already measures the unknowns in and `Λ` the load factor's characteristic
//! size (the load that moves the unknowns by one such scale at the start): unscaled, the
//! forces (thousands of newtons) would swamp the positions (millimetres) in the step length.

use gmsm_core::{Error as CoreError, MultipleShooting, NonlinearProblem};

use crate::equilibrium::ramped_props;
use crate::grid::Grid;
use crate::joints::JointSet;
use crate::link::{LinkSystem, build_link};
use crate::model::Model;

/// The static links at load factor `lambda`.
pub(crate) fn links_at(model: &Model, lambda: f64) -> Vec<Box<dyn LinkSystem>> {
    ramped_props(model, lambda).into_iter().map(|p| build_link(p, false)).collect()
}

/// `R(μ, λ) = 0` and the arclength row; unknowns `z = (μ, λ)`.
pub(crate) struct PathProblem<'m> {
    model: &'m Model,
    grid: Grid,
    joints: JointSet,
    /// Shooting unknowns `m`; `z` has `m + 1`.
    m: usize,
    /// Scales of the shooting unknowns and residual rows.
    w: Vec<f64>,
    row: Vec<f64>,
    /// The load factor's scale `Λ` (see [`crate::path`]).
    pub range: f64,
    /// The last point `z_k`, the unit tangent there in scaled unknowns, the step.
    pub anchor: Vec<f64>,
    pub tangent: Vec<f64>,
    pub ds: f64,
    pattern: Vec<(usize, usize)>,
    shooting_entries: usize,
}

impl<'m> PathProblem<'m> {
    pub(crate) fn new(model: &'m Model, grid: Grid, joints: JointSet, range: f64) -> Result<Self, CoreError> {
        let links = links_at(model, 1.0);
        let shooting = MultipleShooting::new(&links, &joints, grid.shooting)?;
        let m = shooting.len();
        let w = (0..m).map(|i| shooting.unknown_scale(i)).collect();
        let row = (0..m).map(|i| shooting.residual_scale(i)).collect();
        let mut pattern = shooting.jacobian_pattern();
        let shooting_entries = pattern.len();
        pattern.extend((0..m).map(|i| (i, m)));
        pattern.extend((0..=m).map(|j| (m, j)));
        drop(shooting);
        Ok(Self {
            model,
            grid,
            joints,
            m,
            w,
            row,
            range,
            anchor: vec![0.0; m + 1],
            tangent: vec![0.0; m + 1],
            ds: 0.0,
            pattern,
            shooting_entries,
        })
    }

    /// Scale of unknown `i` of `z`.
    pub(crate) fn scale(&self, i: usize) -> f64 {
        if i < self.m { self.w[i] } else { self.range }
    }

    /// The shooting residual at `(μ, λ)` into `r`, and its Jacobian into `jac` when given.
    fn shooting(&mut self, z: &[f64], r: &mut [f64], jac: Option<&mut [f64]>) -> Result<(), CoreError> {
        let lambda = z[self.m];
        self.joints.set_time(0.0, lambda, &self.model.inputs);
        let links = links_at(self.model, lambda);
        let mut problem = MultipleShooting::new(&links, &self.joints, self.grid.shooting)?;
        match jac {
            Some(jac) => problem.residual_and_jacobian(&z[..self.m], r, jac),
            None => problem.residual(&z[..self.m], r),
        }
    }

    /// The arclength row's residual.
    fn arclength(&self, z: &[f64]) -> f64 {
        (0..=self.m).map(|i| self.tangent[i] * (z[i] - self.anchor[i]) / self.scale(i)).sum::<f64>() - self.ds
    }

    /// Holds each stop on a side or releases it to the complementarity (`None`):
    /// [`JointSet::hold_stops`].
    pub(crate) fn hold_stops(&mut self, sides: &[Option<crate::joints::Side>]) {
        self.joints.hold_stops(sides);
    }

    /// Moves the anchor of equation `k`'s friction to its end at `q0`, `q1`
    /// ([`JointSet::anchor_friction`]).
    pub(crate) fn anchor_friction(&mut self, k: usize, q0: &[f64], q1: &[f64], touched: bool) {
        self.joints.anchor_friction(k, q0, q1, touched);
    }

    /// The joint set, with the targets of the last evaluation's `λ`.
    pub(crate) fn joints_at(&mut self, lambda: f64) -> &JointSet {
        self.joints.set_time(0.0, lambda, &self.model.inputs);
        &self.joints
    }
}

impl NonlinearProblem for PathProblem<'_> {
    fn len(&self) -> usize {
        self.m + 1
    }

    fn jacobian_pattern(&self) -> Vec<(usize, usize)> {
        self.pattern.clone()
    }

    fn residual(&mut self, z: &[f64], r: &mut [f64]) -> Result<(), CoreError> {
        let m = self.m;
        self.shooting(z, &mut r[..m], None)?;
        r[m] = self.arclength(z);
        Ok(())
    }

    fn residual_and_jacobian(&mut self, z: &[f64], r: &mut [f64], jac: &mut [f64]) -> Result<(), CoreError> {
        let m = self.m;
        let (shooting, border) = jac.split_at_mut(self.shooting_entries);
        self.shooting(z, &mut r[..m], Some(shooting))?;
        // ∂R/∂λ by a forward difference (the loads are linear in λ, the march of them is not).
        let delta = 1e-7 * self.range.max(z[m].abs());
        let mut up = z.to_vec();
        up[m] += delta;
        let mut r_up = vec![0.0; m];
        self.shooting(&up, &mut r_up, None)?;
        for i in 0..m {
            border[i] = (r_up[i] - r[i]) / delta;
        }
        for j in 0..=m {
            border[m + j] = self.tangent[j] / self.scale(j);
        }
        r[m] = self.arclength(z);
        Ok(())
    }

    fn residual_scale(&self, i: usize) -> f64 {
        if i < self.m { self.row[i] } else { 1.0 }
    }

    fn unknown_scale(&self, i: usize) -> f64 {
        self.scale(i)
    }
}
