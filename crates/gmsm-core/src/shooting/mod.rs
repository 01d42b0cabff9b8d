//! Multiple shooting for two-point boundary value problems on `u ∈ [0, 1]`.
//!
//! `ℓ` independent systems (`q_i' = f_i(u, q_i)`, stacked state of size `n = Σ n_i`) are coupled
//! only through boundary conditions `g(q(0), q(1)) = 0` (`n` equations). The span is cut into `N`
//! equal subintervals; the unknowns are the stacked states `μ_j = q(u_j)` at the subinterval
//! starts, `j = 0..N`, laid out as `x[j·n + offset_i + k]`. The residual is
//!
//! ```text
//! rows 0..n               g(μ_0, q(1; μ_{N-1}))                     boundary conditions
//! rows (j+1)·n..(j+2)·n   μ_{j+1} − q(u_{j+1}; μ_j) − J_{j+1},  j = 0..N-2     continuity
//! ```
//!
//! with `J` the jumps the boundary conditions put at interior nodes
//! ([`BoundaryConditions::jump`]: a point load's step in the internal force), usually none;
//! a part of it may depend on the arriving state `q(u_{j+1}; μ_j)`
//! ([`BoundaryConditions::state_jump`]).
//!
//! Each subinterval is marched on its own, so the Jacobian is block structured: identity blocks,
//! the state-transition matrices `Φ_{j,i}` (block diagonal over systems, `n_i × n_i` each), and
//! the boundary rows `∂g/∂q(0)` and `∂g/∂q(1) · Φ_{N-1}`. Only those blocks are in the pattern,
//! so the sparse LU sees `O(N n_i²)` nonzeros rather than `(N n)²`.
//!
//! Why more than one subinterval: a march from a poor guess can blow up before it reaches
//! `u = 1`, and stiff solutions grow like `exp(λ u)`; short subintervals bound that growth.
//! Accuracy depends on the RK4 step only, not on `N`.

use crate::error::Error;
use crate::march::{March, Rk4Workspace, Span, rk4_march, steps_for};
use crate::newton::NonlinearProblem;
use crate::ode::OdeSystem;
use crate::stats::MarchStats;

/// Boundary conditions `g(q(0), q(1)) = 0` on the stacked state.
pub trait BoundaryConditions {
    /// Number of equations; must equal the stacked state dimension.
    fn len(&self) -> usize;

    /// `true` when there are no equations.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Writes `g(q0, q1)` into `g`.
    fn residual(&self, q0: &[f64], q1: &[f64], g: &mut [f64]);

    /// Entries `(row, column)` of `∂g/∂[q0, q1]`: column `c < n` is `q0[c]`, column `n + c` is
    /// `q1[c]`. The default is dense; a mechanism states its few nonzeros. The pattern must
    /// hold every entry that can be nonzero anywhere, not only at the current point.
    fn pattern(&self) -> Vec<(usize, usize)> {
        let n = self.len();
        (0..n).flat_map(|r| (0..2 * n).map(move |c| (r, c))).collect()
    }

    /// Writes the Jacobian's values in the order of [`pattern`](Self::pattern). The default
    /// uses forward differences, column by column.
    fn jacobian(&self, q0: &[f64], q1: &[f64], values: &mut [f64]) {
        finite_difference_boundary_jacobian(self, q0, q1, &self.pattern(), values);
    }

    /// Typical magnitude of equation `i`, for Newton's scaled residual norm (default 1).
    fn row_scale(&self, i: usize) -> f64 {
        let _ = i;
        1.0
    }

    /// The jump the solution makes at the interior node `u` (a point load there, whose internal
    /// force steps by the load): continuity then reads `μ_{j+1} = q(u_{j+1}; μ_j) + jump`.
    /// Writes the stacked jump into `jump` (zeros on entry) and returns whether there is one;
    /// read once when the problem is set up. The default has none.
    fn jump(&self, u: f64, jump: &mut [f64]) -> bool {
        let _ = (u, jump);
        false
    }

    /// The part of the jump at node `u` that depends on the state `q` arriving there: a point
    /// load on a stretching link steps its axial strain by the load's component along the
    /// tangent, which turns with the link. Adds that part to `jump` and pushes its derivative
    /// `∂J/∂q` as `(row, column, value)`, row and column in the same system. Called on every
    /// evaluation at each node where [`jump`](Self::jump) said there is one; the default adds
    /// nothing.
    fn state_jump(&self, u: f64, q: &[f64], jump: &mut [f64], derivative: &mut Vec<(usize, usize, f64)>) {
        let _ = (u, q, jump, derivative);
    }
}

/// Forward-difference boundary Jacobian at `pattern`'s positions.
pub fn finite_difference_boundary_jacobian<B: BoundaryConditions + ?Sized>(
    bc: &B,
    q0: &[f64],
    q1: &[f64],
    pattern: &[(usize, usize)],
    values: &mut [f64],
) {
    let n = bc.len();
    let (mut g0, mut g1) = (vec![0.0; n], vec![0.0; n]);
    let mut q = [q0.to_vec(), q1.to_vec()];
    bc.residual(q0, q1, &mut g0);
    let mut columns: Vec<usize> = pattern.iter().map(|&(_, c)| c).collect();
    columns.sort_unstable();
    columns.dedup();
    for c in columns {
        let (side, k) = (c / n, c % n);
        let base = q[side][k];
        let h = f64::EPSILON.sqrt() * base.abs().max(1.0);
        q[side][k] = base + h;
        let h = q[side][k] - base;
        bc.residual(&q[0], &q[1], &mut g1);
        q[side][k] = base;
        for (v, &(r, pc)) in values.iter_mut().zip(pattern) {
            if pc == c {
                *v = (g1[r] - g0[r]) / h;
            }
        }
    }
}

/// Shooting settings.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShootingOptions {
    /// Number of equal subintervals `N` (1 = single shooting). Default 1.
    pub subintervals: usize,
    /// Largest RK4 step in `u` (the paper's `d`); need not divide a subinterval. Default 0.005.
    pub max_step: f64,
}

impl Default for ShootingOptions {
    fn default() -> Self {
        Self { subintervals: 1, max_step: 0.005 }
    }
}

/// The storage of a [`MultipleShooting`] problem, handed from one problem to the next (time
/// steps set up a new problem per step) so that a sequence of solves allocates nothing.
#[derive(Debug, Default)]
pub struct ShootingBuffers {
    bc_values: Vec<f64>,
    phi: Vec<f64>,
    q_end: Vec<f64>,
    g: Vec<f64>,
    ws: Rk4Workspace,
    grid: Vec<f64>,
    grid_x: Vec<f64>,
    jumps: Vec<f64>,
}

/// The discretised boundary value problem, ready for [`Newton`](crate::Newton).
pub struct MultipleShooting<'a, S, B: ?Sized> {
    systems: &'a [S],
    bc: &'a B,
    options: ShootingOptions,
    offsets: Vec<usize>,
    n: usize,
    bc_pattern: Vec<(usize, usize)>,
    bc_values: Vec<f64>,
    /// State-transition blocks: subinterval-major, then system, each `n_i × n_i` row-major.
    phi: Vec<f64>,
    phi_offsets: Vec<usize>,
    q_end: Vec<f64>,
    g: Vec<f64>,
    ws: Rk4Workspace,
    stats: MarchStats,
    /// States on the RK4 grid from the last march (`points × n`), and the unknowns it was
    /// marched from: [`profile`](Self::profile) of a converged solution then costs nothing.
    grid: Vec<f64>,
    grid_x: Vec<f64>,
    grid_valid: bool,
    /// Jumps at the interior nodes `1..N` (`(N − 1) × n`), or empty when there are none.
    jumps: Vec<f64>,
    /// The nodes `j` (of `1..N`) with a jump, and the last evaluation's state-dependent part
    /// there: its value (`n` per node, in order) and its derivative's entries.
    jump_nodes: Vec<usize>,
    state_jumps: Vec<f64>,
    jump_derivatives: Vec<Vec<(usize, usize, f64)>>,
}

impl<'a, S: OdeSystem, B: BoundaryConditions + ?Sized> MultipleShooting<'a, S, B> {
    /// Sets up the problem; checks sizes and options.
    pub fn new(systems: &'a [S], bc: &'a B, options: ShootingOptions) -> Result<Self, Error> {
        Self::with_buffers(systems, bc, options, ShootingBuffers::default())
    }

    /// [`new`](Self::new) reusing the storage of an earlier problem
    /// ([`into_buffers`](Self::into_buffers)).
    pub fn with_buffers(
        systems: &'a [S],
        bc: &'a B,
        options: ShootingOptions,
        buffers: ShootingBuffers,
    ) -> Result<Self, Error> {
        let Layout { offsets, phi_offsets, bc_pattern } = checked_layout(systems, bc, &options)?;
        let n = *offsets.last().unwrap();
        let per_sub = *phi_offsets.last().unwrap();
        let ShootingBuffers { mut bc_values, mut phi, mut q_end, mut g, ws, mut grid, mut grid_x, mut jumps } =
            buffers;
        let jump_nodes = jumps_at_nodes(bc, n, options.subintervals, &mut jumps);
        bc_values.resize(bc_pattern.len(), 0.0);
        phi.resize(per_sub * options.subintervals, 0.0);
        q_end.resize(n * options.subintervals, 0.0);
        g.resize(n, 0.0);
        let points =
            options.subintervals * steps_for(1.0 / options.subintervals as f64, options.max_step) + 1;
        grid.resize(points * n, 0.0);
        grid_x.clear();
        Ok(Self {
            systems,
            bc,
            options,
            bc_values,
            bc_pattern,
            phi,
            phi_offsets,
            offsets,
            n,
            q_end,
            g,
            ws,
            stats: MarchStats::default(),
            grid,
            grid_x,
            grid_valid: false,
            jumps,
            state_jumps: vec![0.0; n * jump_nodes.len()],
            jump_derivatives: vec![Vec::new(); jump_nodes.len()],
            jump_nodes,
        })
    }

    /// Gives the storage back for the next problem.
    pub fn into_buffers(self) -> ShootingBuffers {
        let Self { bc_values, phi, q_end, g, ws, grid, grid_x, jumps, .. } = self;
        ShootingBuffers { bc_values, phi, q_end, g, ws, grid, grid_x, jumps }
    }

    /// Stacked state dimension `n`.
    pub fn state_dim(&self) -> usize {
        self.n
    }

    /// Number of subintervals `N`.
    pub fn subintervals(&self) -> usize {
        self.options.subintervals
    }

    /// The start `u_j = j / N` of subinterval `j`.
    fn node(&self, j: usize) -> f64 {
        j as f64 / self.subintervals() as f64
    }

    /// Unknowns built from a stacked state as a function of `u`: `guess(u, q)` fills `q`.
    pub fn guess_from(&self, mut guess: impl FnMut(f64, &mut [f64])) -> Vec<f64> {
        let mut x = vec![0.0; self.n * self.subintervals()];
        for (j, mu) in x.chunks_mut(self.n).enumerate() {
            guess(self.node(j), mu);
        }
        x
    }

    /// The stacked state at `u = 1` for unknowns `x` (one march of the last subinterval).
    pub fn end_state(&mut self, x: &[f64]) -> Result<Vec<f64>, Error> {
        self.check_unknowns(x)?;
        let j = self.subintervals() - 1;
        let mut q = x[j * self.n..(j + 1) * self.n].to_vec();
        let (u0, u1) = (self.node(j), 1.0);
        for (i, sys) in self.systems.iter().enumerate() {
            let r = self.offsets[i]..self.offsets[i + 1];
            self.stats += rk4_march(sys, Span::new(u0, u1, self.options.max_step), &mut q[r], &mut self.ws)?;
        }
        Ok(q)
    }

    /// The solution on the RK4 grid: `(u, states)` with `states[k]` the stacked state at `u[k]`,
    /// from `u = 0` to `u = 1` (each subinterval marched from its `μ_j`).
    pub fn profile(&mut self, x: &[f64]) -> Result<(Vec<f64>, Vec<Vec<f64>>), Error> {
        let n = self.n;
        let states = self.profile_states(x)?.chunks(n).map(<[f64]>::to_vec).collect();
        let big_n = self.subintervals();
        let steps = steps_for(1.0 / big_n as f64, self.options.max_step);
        let total = big_n * steps;
        let us = (0..=total)
            .map(|g| {
                let (j, k) = ((g / steps).min(big_n - 1), g - (g / steps).min(big_n - 1) * steps);
                let (u0, u1) = (self.node(j), self.node(j + 1));
                u0 + (u1 - u0) * k as f64 / steps as f64
            })
            .collect();
        Ok((us, states))
    }

    /// The states of [`profile`](Self::profile), flat (`points × n`, point `k` at
    /// `u = k / (points − 1)` up to rounding), borrowed: no copy when `x` was the last point
    /// marched, as it is after a converged Newton solve.
    pub fn profile_states(&mut self, x: &[f64]) -> Result<&[f64], Error> {
        self.check_unknowns(x)?;
        if !(self.grid_valid && self.grid_x == x) {
            self.march_all(x, false)?;
        }
        Ok(&self.grid)
    }

    fn check_unknowns(&self, x: &[f64]) -> Result<(), Error> {
        let expected = self.n * self.subintervals();
        if x.len() == expected {
            Ok(())
        } else {
            Err(Error::DimensionMismatch { what: "shooting unknowns", expected, found: x.len() })
        }
    }

    /// Marches every subinterval from its `μ_j`, storing end states (and `Φ` when asked).
    fn march_all(&mut self, x: &[f64], variational: bool) -> Result<(), Error> {
        let (n, big_n) = (self.n, self.subintervals());
        self.q_end.copy_from_slice(x);
        let per_sub = *self.phi_offsets.last().unwrap();
        let steps = steps_for(1.0 / big_n as f64, self.options.max_step);
        self.grid_valid = false;
        for j in 0..big_n {
            let (u0, u1) = (self.node(j), self.node(j + 1));
            for (i, sys) in self.systems.iter().enumerate() {
                let o = self.offsets[i];
                let r = j * n + o..j * n + self.offsets[i + 1];
                let q = &mut self.q_end[r];
                // Grid point j·steps + k; the node shared with subinterval j − 1 is written
                // again from μ_j, as the unknowns say.
                let (grid, m) = (&mut self.grid, sys.dim());
                let mut k = j * steps;
                let mut record = |_: f64, qk: &[f64]| {
                    grid[k * n + o..k * n + o + m].copy_from_slice(qk);
                    k += 1;
                };
                let span = Span::new(u0, u1, self.options.max_step);
                let p = j * per_sub + self.phi_offsets[i]..j * per_sub + self.phi_offsets[i + 1];
                let phi = variational.then(|| &mut self.phi[p]);
                self.stats += sys.march(March { span, q, phi, ws: &mut self.ws, observe: &mut record })?;
            }
        }
        self.grid_x.clear();
        self.grid_x.extend_from_slice(x);
        self.grid_valid = true;
        Ok(())
    }

    fn write_residual(&mut self, x: &[f64], r: &mut [f64]) {
        let (n, big_n) = (self.n, self.subintervals());
        let q1 = &self.q_end[(big_n - 1) * n..];
        self.bc.residual(&x[..n], q1, &mut self.g);
        r[..n].copy_from_slice(&self.g);
        for j in 0..big_n - 1 {
            for k in 0..n {
                r[(j + 1) * n + k] = x[(j + 1) * n + k] - self.q_end[j * n + k];
            }
            if !self.jumps.is_empty() {
                for k in 0..n {
                    r[(j + 1) * n + k] -= self.jumps[j * n + k];
                }
            }
        }
        for (p, &j) in self.jump_nodes.iter().enumerate() {
            let u = j as f64 / big_n as f64;
            let (state, derivative) =
                (&mut self.state_jumps[p * n..(p + 1) * n], &mut self.jump_derivatives[p]);
            state.fill(0.0);
            derivative.clear();
            let arriving = &self.q_end[(j - 1) * n..j * n];
            self.bc.state_jump(u, arriving, state, derivative);
            for k in 0..n {
                r[j * n + k] -= state[k];
            }
        }
    }

    /// Adds `−(∂J/∂q) Φ` of the state-dependent jumps to the continuity blocks of `jac`
    /// (the arriving state is `q(u_j; μ_{j−1})`, so the derivative reaches `μ_{j−1}` through
    /// `Φ_{j−1}`, within the pattern's blocks).
    fn add_jump_derivatives(&self, jac: &mut [f64]) -> Result<(), Error> {
        let (n, per_sub) = (self.n, *self.phi_offsets.last().unwrap());
        let boundary_entries = jac.len() - (self.subintervals() - 1) * (n + per_sub);
        for (&j, derivative) in self.jump_nodes.iter().zip(&self.jump_derivatives) {
            let block = boundary_entries + (j - 1) * (n + per_sub) + n;
            let phi = &self.phi[(j - 1) * per_sub..j * per_sub];
            for &(row, column, d) in derivative {
                let ((i, a), (i_c, c)) = (self.owner(row), self.owner(column));
                if i != i_c || row >= n || column >= n {
                    return Err(Error::DimensionMismatch {
                        what: "state jump derivative: row and column in one system",
                        expected: i,
                        found: i_c,
                    });
                }
                let (m, o) = (self.offsets[i + 1] - self.offsets[i], self.phi_offsets[i]);
                for b in 0..m {
                    jac[block + o + a * m + b] -= d * phi[o + c * m + b];
                }
            }
        }
        Ok(())
    }

    /// The system that owns stacked-state index `c`, and the index within it.
    fn owner(&self, c: usize) -> (usize, usize) {
        let i = self.offsets.partition_point(|&o| o <= c) - 1;
        (i, c - self.offsets[i])
    }
}

impl<S: OdeSystem, B: BoundaryConditions + ?Sized> NonlinearProblem for MultipleShooting<'_, S, B> {
    fn len(&self) -> usize {
        self.n * self.subintervals()
    }

    fn jacobian_pattern(&self) -> Vec<(usize, usize)> {
        let (n, big_n) = (self.n, self.subintervals());
        let last = (big_n - 1) * n;
        let mut p = Vec::new();
        for &(r, c) in &self.bc_pattern {
            if c < n {
                p.push((r, c));
            } else {
                // ∂g/∂q1 · Φ_{N-1}: the entry spreads over its system's columns.
                let (i, _) = self.owner(c - n);
                p.extend((self.offsets[i]..self.offsets[i + 1]).map(|k| (r, last + k)));
            }
        }
        for j in 0..big_n - 1 {
            let (row, col) = ((j + 1) * n, j * n);
            p.extend((0..n).map(|k| (row + k, row + k)));
            for i in 0..self.systems.len() {
                let o = self.offsets[i];
                let m = self.offsets[i + 1] - o;
                for a in 0..m {
                    p.extend((0..m).map(|b| (row + o + a, col + o + b)));
                }
            }
        }
        p
    }

    fn residual(&mut self, x: &[f64], r: &mut [f64]) -> Result<(), Error> {
        self.check_unknowns(x)?;
        self.march_all(x, false)?;
        self.write_residual(x, r);
        Ok(())
    }

    fn residual_and_jacobian(&mut self, x: &[f64], r: &mut [f64], jac: &mut [f64]) -> Result<(), Error> {
        self.check_unknowns(x)?;
        self.march_all(x, true)?;
        self.write_residual(x, r);
        let (n, big_n) = (self.n, self.subintervals());
        let q1 = &self.q_end[(big_n - 1) * n..];
        self.bc.jacobian(&x[..n], q1, &mut self.bc_values);
        let per_sub = *self.phi_offsets.last().unwrap();
        let mut v = 0;
        for (&(_, c), &g) in self.bc_pattern.iter().zip(&self.bc_values) {
            if c < n {
                jac[v] = g;
                v += 1;
            } else {
                let (i, a) = self.owner(c - n);
                let m = self.offsets[i + 1] - self.offsets[i];
                let phi = &self.phi[(big_n - 1) * per_sub + self.phi_offsets[i]..];
                for b in 0..m {
                    jac[v] = g * phi[a * m + b];
                    v += 1;
                }
            }
        }
        for j in 0..big_n - 1 {
            jac[v..v + n].fill(1.0);
            v += n;
            let phi = &self.phi[j * per_sub..(j + 1) * per_sub];
            for p in phi {
                jac[v] = -p;
                v += 1;
            }
        }
        debug_assert_eq!(v, jac.len());
        self.add_jump_derivatives(jac)
    }

    fn residual_scale(&self, row: usize) -> f64 {
        if row < self.n {
            self.bc.row_scale(row)
        } else {
            // Continuity rows are differences of states: measured like the states.
            self.unknown_scale(row)
        }
    }

    fn unknown_scale(&self, idx: usize) -> f64 {
        let (i, k) = self.owner(idx % self.n);
        self.systems[i].typical_magnitude(k)
    }

    fn rhs_evaluations(&self) -> u64 {
        self.stats.rhs_evaluations
    }

    fn block_size(&self) -> Option<usize> {
        Some(self.n)
    }
}

/// The stacked layout of a shooting problem's systems under its boundary conditions.
struct Layout {
    /// Where each system's state starts in the stacked state (and, last, its size).
    offsets: Vec<usize>,
    /// Where each system's state-transition block starts in a subinterval's.
    phi_offsets: Vec<usize>,
    /// The boundary Jacobian's pattern.
    bc_pattern: Vec<(usize, usize)>,
}

/// The layout of `systems` under `bc`, its sizes checked against each other and `options`.
fn checked_layout<S: OdeSystem, B: BoundaryConditions + ?Sized>(
    systems: &[S],
    bc: &B,
    options: &ShootingOptions,
) -> Result<Layout, Error> {
    if options.subintervals == 0 {
        return Err(Error::InvalidOption {
            field: "subintervals",
            reason: "must be at least 1, got 0".into(),
        });
    }
    crate::march::check_step(0.0, 1.0 / options.subintervals as f64, options.max_step)?;
    if systems.is_empty() {
        return Err(Error::DimensionMismatch { what: "number of systems", expected: 1, found: 0 });
    }
    let mut offsets = vec![0];
    let mut phi_offsets = vec![0];
    for s in systems {
        offsets.push(offsets.last().unwrap() + s.dim());
        phi_offsets.push(phi_offsets.last().unwrap() + s.dim() * s.dim());
    }
    let n = *offsets.last().unwrap();
    if n == 0 {
        return Err(Error::DimensionMismatch { what: "stacked state dimension", expected: 1, found: 0 });
    }
    if bc.len() != n {
        return Err(Error::DimensionMismatch {
            what: "boundary conditions (equations vs stacked states)",
            expected: n,
            found: bc.len(),
        });
    }
    let bc_pattern = bc.pattern();
    if let Some(&(r, c)) = bc_pattern.iter().find(|&&(r, c)| r >= n || c >= 2 * n) {
        return Err(Error::DimensionMismatch {
            what: "boundary Jacobian pattern entry",
            expected: 2 * n,
            found: r.max(c),
        });
    }
    Ok(Layout { offsets, phi_offsets, bc_pattern })
}

/// The interior nodes (of `subintervals`) where `bc` makes the state jump, with the jumps at
/// every interior node in `jumps` (emptied when there is none).
fn jumps_at_nodes<B: BoundaryConditions + ?Sized>(
    bc: &B,
    n: usize,
    subintervals: usize,
    jumps: &mut Vec<f64>,
) -> Vec<usize> {
    jumps.clear();
    jumps.resize(n * (subintervals - 1), 0.0);
    let mut jump_nodes = Vec::new();
    for j in 1..subintervals {
        let u = j as f64 / subintervals as f64;
        if bc.jump(u, &mut jumps[(j - 1) * n..j * n]) {
            jump_nodes.push(j);
        }
    }
    if jump_nodes.is_empty() {
        jumps.clear();
    }
    jump_nodes
}

#[cfg(test)]
mod tests;
