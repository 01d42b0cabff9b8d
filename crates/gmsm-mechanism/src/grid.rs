//! The arc-length grid shared by statics and time stepping: the shooting grid, each link's
//! state along `u` on the RK4 half-step grid, and its interpolation.
//!
//! A link's *profile* holds the full state at every point of the half-step grid (`2 m N + 1`
//! points for `N` subintervals of `m` RK4 steps): the grid points as marched, their derivatives
//! `f(u, q)`, and the half points by cubic Hermite interpolation, which is what the time
//! stepper's history needs (see [`crate::stepping`]) and what probes interpolate between.
//! Integrals along a link (energies, a pressure's work, a curved link's mass) are by Simpson's
//! rule on such a grid: [`simpson`], [`simpson_weight`].

use gmsm_core::{MultipleShooting, ShootingOptions, steps_for};

use crate::joints::JointSet;
use crate::link::{LinkSystem, Lying, PSI, free_fraction, lying_state};
use crate::model::Model;

/// Simpson's rule over `u ∈ [0, 1]` on `points` equally spaced points (an odd number, as the
/// half-step grid has), panel by panel: `Σ w_k f(k)` with the weights of [`simpson_weight`].
pub fn simpson(points: usize, f: &dyn Fn(usize) -> f64) -> f64 {
    let h = 1.0 / ((points - 1) / 2) as f64;
    (0..(points - 1) / 2).map(|g| h / 6.0 * (f(2 * g) + 4.0 * f(2 * g + 1) + f(2 * g + 2))).sum::<f64>()
}

/// Simpson's weight of point `k` of `points` equally spaced points over `u ∈ [0, 1]`
/// (`points` odd): `1, 4, 2, 4, …, 4, 1` over `3 (points − 1)`.
pub fn simpson_weight(k: usize, points: usize) -> f64 {
    let w = if k == 0 || k == points - 1 {
        1.0
    } else if k % 2 == 1 {
        4.0
    } else {
        2.0
    };
    w / (3 * (points - 1)) as f64
}

/// The shooting grid: `N` subintervals of `m` RK4 steps of at most `d`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Grid {
    /// `N` and `d`, as the shooting solver takes them.
    pub shooting: ShootingOptions,
    /// `m`, RK4 steps per subinterval.
    pub steps_per_sub: usize,
}

impl Grid {
    /// `subintervals` of the RK4 step `step`.
    pub fn new(subintervals: usize, step: f64) -> Self {
        let m = steps_for(1.0 / subintervals as f64, step);
        Self { shooting: ShootingOptions { subintervals, max_step: step }, steps_per_sub: m }
    }

    /// `N`.
    pub fn subintervals(&self) -> usize {
        self.shooting.subintervals
    }

    /// RK4 steps over a link, `N m`.
    pub fn steps(&self) -> usize {
        self.steps_per_sub * self.shooting.subintervals
    }

    /// Points of the half-step grid, `2 N m + 1`.
    pub fn points(&self) -> usize {
        2 * self.steps() + 1
    }

    /// The RK4 step in `u`, `1 / (N m)`.
    pub fn rk4_step(&self) -> f64 {
        1.0 / self.steps() as f64
    }

    /// The same `N` with every RK4 step cut into `k`: this grid's half-step points are the
    /// finer one's every `k`-th, so a state on it comes back exactly by
    /// [`LinkProfile::subsampled`].
    pub fn refined(&self, k: usize) -> Self {
        Self::of_steps(self.subintervals(), self.steps_per_sub * k)
    }

    /// The same `N` with every `f` RK4 steps made one (`f` divides `m`): the inverse of
    /// [`refined`](Self::refined).
    pub fn coarsened(&self, f: usize) -> Self {
        debug_assert_eq!(self.steps_per_sub % f, 0);
        Self::of_steps(self.subintervals(), self.steps_per_sub / f)
    }

    /// At least `wanted` subintervals on the same RK4 points: each subinterval cut into the
    /// fewest equal whole parts that give enough (into its `m` steps when even that is too
    /// few). A solve on it samples back onto this grid exactly.
    pub fn split_to(&self, wanted: usize) -> Self {
        let (n, m) = (self.subintervals(), self.steps_per_sub);
        if wanted <= n {
            return *self;
        }
        let k = (1..=m).find(|k| m % k == 0 && n * k >= wanted).unwrap_or(m);
        Self::of_steps(n * k, m / k)
    }

    /// `N` subintervals of exactly `m` RK4 steps.
    pub fn of_steps(subintervals: usize, m: usize) -> Self {
        let max_step = 1.0 / (subintervals * m) as f64;
        Self { shooting: ShootingOptions { subintervals, max_step }, steps_per_sub: m }
    }
}

/// One link's state on the half-step grid.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct LinkProfile {
    /// State dimension.
    pub n: usize,
    /// Full state at every half-grid point, row-major (`points × n`).
    pub q: Vec<f64>,
    /// `dq/du` at the full grid points (even indices), row-major; odd rows unused.
    pub dq: Vec<f64>,
    /// At a point load the state steps: `(half-grid index, q(u⁻), dq/du(u⁻))` there, the limit
    /// from below (`q` holds the one from above), for what integrates or interpolates across.
    pub left: Vec<(usize, Vec<f64>, Vec<f64>)>,
}

impl LinkProfile {
    /// The state at half-grid point `k`.
    pub fn at(&self, k: usize) -> &[f64] {
        &self.q[k * self.n..(k + 1) * self.n]
    }

    /// Sets the state and its derivative at half-grid point `k`.
    pub fn set(&mut self, k: usize, q: &[f64], dq: &[f64]) {
        let n = self.n;
        self.q[k * n..(k + 1) * n].copy_from_slice(q);
        self.dq[k * n..(k + 1) * n].copy_from_slice(dq);
    }

    /// Number of half-grid points.
    pub fn points(&self) -> usize {
        self.q.len() / self.n
    }

    /// The state at `u = 0` or `u = 1`.
    pub fn end(&self, at_end: bool) -> &[f64] {
        self.at(if at_end { self.points() - 1 } else { 0 })
    }

    /// Component `c` at every half-grid point.
    pub fn column(&self, c: usize) -> Vec<f64> {
        (0..self.points()).map(|k| self.q[k * self.n + c]).collect()
    }

    /// A profile of `n` states on `points` half-grid points, all zero (to be filled).
    pub fn zeros(n: usize, points: usize) -> Self {
        Self { n, q: vec![0.0; points * n], dq: vec![0.0; points * n], left: Vec::new() }
    }

    /// The link straight and at rest, with the derivatives of `statics` at the grid points (at
    /// rest its kinematic rows are exact).
    pub fn at_rest(model: &Model, link: usize, grid: &Grid, statics: &dyn LinkSystem) -> Self {
        let spec = &model.links[link];
        let (n, points) = (spec.props.dim(), grid.points());
        let per_unit = (points - 1) as f64;
        let mut q = vec![0.0; points * n];
        for k in 0..points {
            spec.initial_state(k as f64 / per_unit, &mut q[k * n..(k + 1) * n]);
        }
        let mut dq = vec![0.0; points * n];
        for k in (0..points).step_by(2) {
            statics.rhs(k as f64 / per_unit, &q[k * n..(k + 1) * n], &mut dq[k * n..(k + 1) * n]);
        }
        Self { n, q, dq, left: Vec::new() }
    }

    /// The profile on the grid `f` times coarser (its RK4 steps `f` of this one's, the same `N`):
    /// every `f`-th half-grid point, which is exact there ([`Grid::refined`]).
    pub fn subsampled(&self, f: usize) -> Self {
        let n = self.n;
        let rows = |v: &[f64]| v.chunks_exact(n).step_by(f).flatten().copied().collect();
        let left = self.left.iter().map(|(k, q, dq)| (k / f, q.clone(), dq.clone())).collect();
        Self { n, q: rows(&self.q), dq: rows(&self.dq), left }
    }

    /// The state and its derivative at half-grid point `k` as the interval below it ends:
    /// the limit from below at a point load.
    pub fn from_below(&self, k: usize) -> (&[f64], &[f64]) {
        let n = self.n;
        match self.left.iter().find(|(at, _, _)| *at == k) {
            Some((_, q, dq)) => (q, dq),
            None => (&self.q[k * n..(k + 1) * n], &self.dq[k * n..(k + 1) * n]),
        }
    }

    /// The state at `u`, by cubic Hermite interpolation of the full grid (`steps` RK4 steps).
    pub fn interpolate(&self, u: f64, steps: usize) -> Vec<f64> {
        let n = self.n;
        let x = u.clamp(0.0, 1.0) * steps as f64;
        let g = (x.floor() as usize).min(steps.saturating_sub(1));
        let t = x - g as f64;
        let h = 1.0 / steps as f64;
        let (a, b) = (2 * g, 2 * g + 2);
        let (h00, h10, h01, h11) = (
            2.0 * t.powi(3) - 3.0 * t * t + 1.0,
            t.powi(3) - 2.0 * t * t + t,
            -2.0 * t.powi(3) + 3.0 * t * t,
            t.powi(3) - t * t,
        );
        let (qb, dqb) = self.from_below(b);
        (0..n)
            .map(|c| h00 * self.q[a * n + c] + h10 * h * self.dq[a * n + c] + h01 * qb[c] + h11 * h * dqb[c])
            .collect()
    }
}

/// Stores a solution (flat stacked states on the uniform RK4 grid, as
/// [`MultipleShooting::profile_states`](gmsm_core::MultipleShooting::profile_states) gives
/// them) in the links' profiles: grid points as marched, their derivatives, and the half points
/// by cubic Hermite interpolation.
pub fn fill_profiles<'a>(
    profiles: impl Iterator<Item = &'a mut LinkProfile>,
    links: &[Box<dyn LinkSystem>],
    states: &[f64],
) {
    let stride: usize = links.iter().map(|l| l.dim()).sum();
    let points = states.len() / stride;
    let h = 1.0 / (points - 1) as f64;
    let mut o = 0;
    for (s, link) in profiles.zip(links) {
        let n = s.n;
        for (g, q) in states.chunks_exact(stride).enumerate() {
            let k = 2 * g;
            let q = &q[o..o + n];
            s.q[k * n..(k + 1) * n].copy_from_slice(q);
            link.rhs(g as f64 * h, q, &mut s.dq[k * n..(k + 1) * n]);
        }
        s.left.clear();
        let loads = &link.props().point_loads;
        for (i, load) in loads.iter().enumerate() {
            let g = load.nearest_point(points);
            // Only at an interior point (the model's N puts a node there, Model::subintervals_fitting_loads).
            if g == 0 || g >= points - 1 || s.left.last().is_some_and(|(at, _, _)| *at == 2 * g) {
                continue;
            }
            // Every load at this point (they are sorted by u).
            let mut jump = vec![0.0; n];
            let mut q = s.q[2 * g * n..(2 * g + 1) * n].to_vec();
            for other in loads[i..].iter().take_while(|o| o.nearest_point(points) == g) {
                link.props().add_jump_at(other, q[PSI], &mut jump);
            }
            q.iter_mut().zip(&jump).for_each(|(v, j)| *v -= j);
            let mut dq = vec![0.0; n];
            link.rhs(load.u, &q, &mut dq);
            s.left.push((2 * g, q, dq));
        }
        // The cubic Hermite interpolant at the middle of [a, b]:
        // (q_a + q_b) / 2 + h (q'_a − q'_b) / 8.
        let midpoint = |qa: f64, dqa: f64, qb: f64, dqb: f64| 0.5 * (qa + qb) + h / 8.0 * (dqa - dqb);
        for g in 0..points - 1 {
            let (a, b, mid) = (2 * g, 2 * g + 2, 2 * g + 1);
            for c in 0..n {
                s.q[mid * n + c] = midpoint(s.q[a * n + c], s.dq[a * n + c], s.q[b * n + c], s.dq[b * n + c]);
            }
        }
        // Below a point load, from the limit there.
        for (b, qb, dqb) in &s.left {
            let (a, mid) = (b - 2, b - 1);
            for c in 0..n {
                s.q[mid * n + c] = midpoint(s.q[a * n + c], s.dq[a * n + c], qb[c], dqb[c]);
            }
        }
        o += n;
    }
}

/// Shooting unknowns of the straight initial configuration on `n_sub` subintervals.
pub fn initial_unknowns(model: &Model, n_sub: usize) -> Vec<f64> {
    let offsets = model.offsets();
    let n = model.state_dim();
    let mut mu = vec![0.0; n * n_sub];
    for j in 0..n_sub {
        let u = j as f64 / n_sub as f64;
        for (i, l) in model.links.iter().enumerate() {
            let o = j * n + offsets[i];
            l.initial_state(u, &mut mu[o..o + l.props.dim()]);
        }
    }
    mu
}

/// Shooting unknowns read off the profiles at the subinterval starts of `grid`.
pub fn unknowns_from_profiles<'a>(
    model: &Model,
    profiles: impl Iterator<Item = &'a LinkProfile>,
    grid: &Grid,
) -> Vec<f64> {
    let n = model.state_dim();
    let offsets = model.offsets();
    let n_sub = grid.subintervals();
    let mut mu = vec![0.0; n * n_sub];
    for (i, s) in profiles.enumerate() {
        for j in 0..n_sub {
            let k = 2 * j * grid.steps_per_sub;
            mu[j * n + offsets[i]..j * n + offsets[i] + s.n].copy_from_slice(s.at(k));
        }
    }
    mu
}

/// Marches the converged unknowns `mu` once more on `grid` and stores the solution in the
/// profiles ([`fill_profiles`]). The joint equations only shape the problem; the march reads the
/// unknowns alone.
pub fn march_profiles<'a>(
    links: &[Box<dyn LinkSystem>],
    joints: &JointSet,
    grid: &Grid,
    mu: &[f64],
    profiles: impl Iterator<Item = &'a mut LinkProfile>,
) -> Result<(), gmsm_core::Error> {
    let mut problem = MultipleShooting::new(links, joints, grid.shooting)?;
    fill_profiles(profiles, links, problem.profile_states(mu)?);
    Ok(())
}

/// A lying link's solution put back on its own grid of `points` half-step points: the free part
/// interpolated from `marched` (its profile in `v`, on the same number of points), the lying
/// part from [`lying_state`]. `link` is the free part's ODE, for the derivatives.
pub fn resample(marched: &LinkProfile, link: &dyn LinkSystem, lying: Lying) -> LinkProfile {
    let props = link.props();
    let (n, points) = (props.dim(), marched.points());
    let steps = (points - 1) / 2;
    let lift_off = marched.end(lying.at_end);
    let sigma = free_fraction(props, lift_off);
    let mut out = LinkProfile::zeros(n, points);
    let beam = props.beam_dim();
    for k in 0..points {
        let u = k as f64 / (points - 1) as f64;
        let v = if lying.at_end { u / sigma } else { (u - (1.0 - sigma)) / sigma };
        let (q, dq) = if (0.0..=1.0).contains(&v) {
            let q = marched.interpolate(v, steps);
            let mut dq = vec![0.0; n];
            // The free part's rate in v is σ times the link's rate in u.
            link.rhs(v, &q, &mut dq);
            dq[..beam].iter_mut().for_each(|d| *d /= sigma);
            (q, dq)
        } else {
            lying_state(props, lying, lift_off, u)
        };
        out.set(k, &q, &dq);
    }
    out
}
