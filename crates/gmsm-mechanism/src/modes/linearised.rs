//! The mechanism linearised about an equilibrium with harmonic inertia, `δw e^{iωt}`: the
//! inertia of every link and lumped body becomes `−s Aρ δx` (and `−s Iρ δψ`) with `s = ω²`,
//! a linear boundary value problem in `u` whose shooting matrix `J(s)` is singular exactly
//! at the eigenvalues `s`.
//!
//! Two views of it:
//! - [`Linearised::secular`] and [`Linearised::null_vector`] work with `J(s)` itself, the
//!   scene's own grid and RK4 step: the accurate one;
//! - [`Linearised::pencil`] discretises the same problem by three-point Lobatto collocation
//!   on a coarser sub-grid, which is affine in `s`: a generalized eigenproblem `K z = s M z` whose finite
//!   eigenvalues approximate the low spectrum, none missed.

use faer::Mat;
use faer::c64;
use gmsm_core::linalg::{DenseLu, PatternMatrix, dot, shooting_log_det};
use gmsm_core::{BoundaryConditions, Error as CoreError, LinearSolver, LinearSolverKind, MultipleShooting};
use gmsm_core::{NonlinearProblem, OdeSystem};

use super::coriolis::{DoubledJoints, Layout, Pair, complex_entries};
use crate::equilibrium::Equilibrium;
use crate::grid::{LinkProfile, fill_profiles, march_profiles};
use crate::joints::JointSet;
use crate::link::{LinkProps, LinkSystem, PSI, X, Y, build_link};
use crate::model::Model;

/// `det A` of the `m × m` matrix in pattern form as `(ln |det|, sign)` (sign 0 when singular),
/// from a dense LU.
pub(crate) fn log_det(m: usize, matrix: &PatternMatrix) -> (f64, f64) {
    DenseLu::new(matrix.dense(m).as_ref()).log_det()
}

/// The linearised problem about one equilibrium.
pub(crate) struct Linearised<'e> {
    eq: &'e Equilibrium,
    /// The links with inertia, their harmonic history loaded for the current shift.
    links: Vec<Box<dyn LinkSystem>>,
    joints: JointSet,
    /// Stacked states at `u = 0` and `u = 1` of the equilibrium.
    q0: Vec<f64>,
    q1: Vec<f64>,
    shift: f64,
    /// A steady rotation's `Ω²` and hub (rotation.rs): the translational inertia is that of
    /// `s + Ω²` about the centrifugal equilibrium.
    spin: Option<(f64, [f64; 2])>,
    /// About a steady rotation, the problem with the Coriolis force (coriolis.rs): every link
    /// as the real and imaginary parts of a complex amplitude. The collocation pencil (its
    /// estimates) leaves the force out; `J(s)`, its determinant and null vectors count it.
    coriolis: Option<Coriolis>,
    /// The start of inverse iteration: a fixed direction nothing is orthogonal to.
    probe: Vec<f64>,
}

/// The largest change of an unknown, relative to its typical size, in the central difference
/// of a mode's profile ([`Linearised::mode_profiles`]): its truncation error grows as its
/// square, its rounding error as its inverse.
const RELATIVE_STEP: f64 = 1e-5;

/// The doubled problem of the Coriolis force.
struct Coriolis {
    /// `Ω`.
    speed: f64,
    pairs: Vec<Pair>,
    layout: Layout,
    /// The equilibrium's doubled unknowns.
    mu: Vec<f64>,
    probe: Vec<f64>,
}

impl Coriolis {
    /// `2 ω Ω` at `s = ω²` (none for `s ≤ 0`).
    fn gain(&self, s: f64) -> f64 {
        2.0 * self.speed * s.max(0.0).sqrt()
    }
}

/// Deterministic entries in [0.5, 1.5): a fixed direction nothing in the problem is orthogonal to.
fn spread(len: usize, seed: u64) -> Vec<f64> {
    let mut x = seed;
    (0..len)
        .map(|_| {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            0.5 + (x >> 11) as f64 / (1u64 << 53) as f64
        })
        .collect()
}

impl<'e> Linearised<'e> {
    /// The linearisation of `model` about `eq`, whose joint set (holds and loads as in the
    /// static solve) is `joints`.
    pub(crate) fn new(model: &Model, eq: &'e Equilibrium, joints: JointSet) -> Self {
        Self::with_props(model.links.iter().map(|l| l.props.clone()).collect(), eq, joints)
    }

    /// [`new`](Self::new) for links of properties `props` (a load step's, scaled).
    pub(crate) fn with_props(props: Vec<LinkProps>, eq: &'e Equilibrium, joints: JointSet) -> Self {
        let links = props.into_iter().map(|p| build_link(p, true)).collect();
        let (q0, q1) = eq.stacked_ends();
        let len = eq.mu.len();
        let mut me = Self {
            eq,
            links,
            joints,
            q0,
            q1,
            shift: f64::NAN,
            spin: None,
            coriolis: None,
            probe: spread(len, 1),
        };
        me.set_shift(0.0);
        me
    }

    /// The same about a steady rotation at `speed` about `hub`, `eq` its equilibrium in the
    /// turning frame (rotation.rs).
    pub(crate) fn spinning(mut self, speed: f64, hub: [f64; 2]) -> Self {
        self.spin = Some((speed * speed, hub));
        let layout = Layout::new(self.links.iter().map(|l| l.dim()));
        let pairs = self
            .links
            .iter()
            .zip(&self.eq.profiles)
            .map(|(l, p)| {
                let copy = || build_link(l.props().clone(), true);
                Pair::new(copy(), copy(), p.column(X), p.column(Y))
            })
            .collect();
        let mu = layout.doubled(&self.eq.mu);
        let probe = spread(mu.len(), 1);
        self.coriolis = Some(Coriolis { speed, pairs, layout, mu, probe });
        self.shift = f64::NAN;
        self.set_shift(0.0);
        self
    }

    /// Loads the harmonic history for `s = ω²` into links and joints.
    fn set_shift(&mut self, s: f64) {
        if s == self.shift {
            return;
        }
        let Some((omega2, hub)) = self.spin else {
            for (link, p) in self.links.iter_mut().zip(&self.eq.profiles) {
                link.load_harmonic(s, s, &p.column(X), &p.column(Y), &p.column(PSI));
            }
            self.joints.load_harmonic(s, &self.q0, &self.q1);
            self.shift = s;
            return;
        };
        // Coefficient −(s + Ω²) about (s x_eq + Ω² x_hub) / (s + Ω²): reference −s x_eq − Ω² x_hub;
        // the sections' turning feels no centrifugal force (−s about ψ_eq).
        let total = s + omega2;
        let total = if total == 0.0 { f64::MIN_POSITIVE.sqrt() } else { total };
        for (i, (link, p)) in self.links.iter_mut().zip(&self.eq.profiles).enumerate() {
            let about = |w: Vec<f64>, centre: f64| {
                w.iter().map(|w| (s * w + omega2 * centre) / total).collect::<Vec<_>>()
            };
            let (x, y, psi) = (about(p.column(X), hub[0]), about(p.column(Y), hub[1]), p.column(PSI));
            link.load_harmonic(total, s, &x, &y, &psi);
            if let Some(c) = &mut self.coriolis {
                let gain = c.gain(s);
                let pair = &mut c.pairs[i];
                pair.a.load_harmonic(total, s, &x, &y, &psi);
                pair.b.load_harmonic(total, s, &x, &y, &psi);
                pair.gain = gain;
            }
        }
        self.joints.load_spinning(s, omega2, hub, &self.q0, &self.q1);
        self.shift = s;
    }

    /// The number of unknowns of `J(s)`: doubled with the Coriolis force.
    fn size(&self) -> usize {
        self.coriolis.as_ref().map_or(self.eq.mu.len(), |c| c.mu.len())
    }

    /// The shooting matrix `J(s)` at the equilibrium: its pattern and values (doubled with the
    /// Coriolis force).
    pub(crate) fn jacobian(&mut self, s: f64) -> Result<PatternMatrix, CoreError> {
        self.set_shift(s);
        let shooting = self.eq.grid.shooting;
        fn evaluate<S: OdeSystem, B: BoundaryConditions>(
            mut problem: MultipleShooting<'_, S, B>,
            mu: &[f64],
        ) -> Result<PatternMatrix, CoreError> {
            let pattern = problem.jacobian_pattern();
            let (mut r, mut jac) = (vec![0.0; problem.len()], vec![0.0; pattern.len()]);
            problem.residual_and_jacobian(mu, &mut r, &mut jac)?;
            Ok(PatternMatrix { pattern, values: jac })
        }
        match &self.coriolis {
            None => evaluate(MultipleShooting::new(&self.links, &self.joints, shooting)?, &self.eq.mu),
            Some(c) => {
                let joints = DoubledJoints::new(&self.joints, &c.layout, c.gain(s));
                evaluate(MultipleShooting::new(&c.pairs, &joints, shooting)?, &c.mu)
            }
        }
    }

    /// The typical size of each unknown (its state's, node after node).
    fn typical_unknowns(&self) -> Vec<f64> {
        let per_node: Vec<f64> = match &self.coriolis {
            None => self.links.iter().flat_map(|l| (0..l.dim()).map(|i| l.typical_magnitude(i))).collect(),
            Some(c) => c.pairs.iter().flat_map(|p| (0..p.dim()).map(|i| p.typical_magnitude(i))).collect(),
        };
        (0..self.size()).map(|j| per_node[j % per_node.len()]).collect()
    }

    /// The factorised shooting matrix `J(s)`; `Err` when it is singular.
    fn factored(&mut self, s: f64) -> Result<LinearSolver, CoreError> {
        let PatternMatrix { pattern, values: jac } = self.jacobian(s)?;
        let per_node = self.size() / self.eq.grid.subintervals();
        let mut solver =
            LinearSolver::with_blocks(LinearSolverKind::Auto, self.size(), &pattern, Some(per_node))?;
        solver.factor(&jac)?;
        Ok(solver)
    }

    /// `det J(s)` as `(ln |det|, arg det)` (the argument 0 or π but with the Coriolis force),
    /// by block elimination (`O(N n³)`, [`shooting_log_det`]); `ln |det| = −∞` where it is
    /// singular. Continuous in `s`, without the poles of `J(s)⁻¹`, through zero at every simple
    /// eigenvalue (a sign change, or with the Coriolis force a turn of the argument by π): what
    /// the polish brackets. A direction in which `J` is nearly singular at every `s` (the
    /// nearly indeterminate axial force of a shallow arch between clamps) only scales it.
    pub(crate) fn log_det(&mut self, s: f64) -> Result<(f64, f64), CoreError> {
        let (n, subintervals) = (self.eq.mu.len() / self.eq.grid.subintervals(), self.eq.grid.subintervals());
        let jac = self.jacobian(s)?;
        Ok(match &self.coriolis {
            None => {
                let entries =
                    jac.pattern.iter().zip(&jac.values).map(|(&(r, c), &v)| (r, c, c64::new(v, 0.0)));
                shooting_log_det(n, subintervals, entries)
            }
            Some(c) => shooting_log_det(n, subintervals, complex_entries(&c.layout, &jac)),
        })
    }

    /// An error when `J(s)` is singular at two unrelated trial values: then it is at every
    /// `s`, and no frequency is defined (an inextensible link between fixed points carries an
    /// indeterminate axial force).
    pub(crate) fn check_regular(&mut self, s_ref: f64) -> Result<(), String> {
        let singular =
            |me: &mut Self, s: f64| matches!(me.factored(s), Err(CoreError::SingularJacobian { .. }));
        if singular(self, 0.377 * s_ref) && singular(self, 2.71 * s_ref) {
            return Err("the linearised problem is singular at every frequency: a static indeterminacy \
                 the links cannot resolve, such as an inextensible link between two fixed points (its \
                 axial force); give such links `axial = true`"
                .into());
        }
        Ok(())
    }

    /// The null vector of `J(s)` near an eigenvalue `s`, by two steps of inverse iteration
    /// (from a point a hair off `s`, where the factorisation exists), unit ∞-norm, and
    /// orthogonal to `others` (the null vectors already found of a multiple eigenvalue: a
    /// floating structure's three rigid-body motions).
    pub(crate) fn null_vector(
        &mut self,
        s: f64,
        scale: f64,
        others: &[&[f64]],
    ) -> Result<Vec<f64>, CoreError> {
        let deflate = |z: &mut Vec<f64>| {
            for o in others {
                let along = dot(z, o) / dot(o, o);
                z.iter_mut().zip(o.iter()).for_each(|(v, w)| *v -= along * w);
            }
        };
        let mut z = self.coriolis.as_ref().map_or(&self.probe, |c| &c.probe).clone();
        deflate(&mut z);
        let mut offset = 1e-12 * s.abs().max(scale);
        let mut solver = loop {
            match self.factored(s + offset) {
                Ok(solver) => break solver,
                Err(CoreError::SingularJacobian { .. }) if offset < 1e-6 * s.abs().max(scale) => {
                    offset *= 10.0
                }
                Err(e) => return Err(e),
            }
        };
        for _ in 0..2 {
            solver.solve_in_place(&mut z)?;
            deflate(&mut z);
            let big = z.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            z.iter_mut().for_each(|v| *v /= big);
        }
        Ok(z)
    }

    /// The states `δq` along each link of the linearised solution from the unknowns' change
    /// `z` at `s` (a mode shape when `z` is a null vector), by a central difference of two
    /// marches: the march is the exact map the shooting matrix linearises.
    pub(crate) fn mode_profiles(
        &mut self,
        s: f64,
        z: &[f64],
        unit: f64,
    ) -> Result<Vec<LinkProfile>, CoreError> {
        self.set_shift(s);
        // Each unknown moved by at most RELATIVE_STEP of its typical size (a force's, a
        // position's): measured in mixed units, a mode whose largest entry is a force moved the
        // positions so little that rounding showed in the shape.
        let typical = self.typical_unknowns();
        let largest =
            z.iter().zip(&typical).map(|(v, t)| v.abs() / t.max(f64::MIN_POSITIVE)).fold(0.0f64, f64::max);
        let eps = if largest > 0.0 { RELATIVE_STEP / largest } else { 1e-6 * unit };
        let difference = |plus: Vec<LinkProfile>, minus: Vec<LinkProfile>| -> Vec<LinkProfile> {
            plus.into_iter()
                .zip(minus)
                .map(|(mut p, m)| {
                    p.q.iter_mut().zip(&m.q).for_each(|(a, b)| *a = (*a - b) / (2.0 * eps));
                    p.dq.iter_mut().zip(&m.dq).for_each(|(a, b)| *a = (*a - b) / (2.0 * eps));
                    p.left.clear();
                    p
                })
                .collect()
        };
        let zeros =
            || self.eq.profiles.iter().map(|p| LinkProfile::zeros(p.n, p.points())).collect::<Vec<_>>();
        let Some(c) = &self.coriolis else {
            let march = |sign: f64| {
                let mu: Vec<f64> = self.eq.mu.iter().zip(z).map(|(m, d)| m + sign * eps * d).collect();
                let mut profiles = zeros();
                march_profiles(&self.links, &self.joints, &self.eq.grid, &mu, profiles.iter_mut())
                    .map(|()| profiles)
            };
            return Ok(difference(march(1.0)?, march(-1.0)?));
        };
        // Both parts' profiles from one doubled march each way, then the real motion at the
        // phase where the displacement is largest.
        let joints = DoubledJoints::new(&self.joints, &c.layout, c.gain(s));
        let mut problem = MultipleShooting::new(&c.pairs, &joints, self.eq.grid.shooting)?;
        let mut parts = |sign: f64| -> Result<[Vec<LinkProfile>; 2], CoreError> {
            let mu: Vec<f64> = c.mu.iter().zip(z).map(|(m, d)| m + sign * eps * d).collect();
            let (a, b) = c.layout.split(problem.profile_states(&mu)?);
            Ok([a, b].map(|states| {
                let mut profiles = zeros();
                fill_profiles(profiles.iter_mut(), &self.links, &states);
                profiles
            }))
        };
        let ([pa, pb], [ma, mb]) = (parts(1.0)?, parts(-1.0)?);
        let (a, b) = (difference(pa, ma), difference(pb, mb));
        let (mut aa, mut bb, mut ab) = (0.0, 0.0, 0.0);
        for (pa, pb) in a.iter().zip(&b) {
            for (qa, qb) in pa.q.chunks_exact(pa.n).zip(pb.q.chunks_exact(pb.n)) {
                for k in [X, Y] {
                    (aa, bb, ab) = (aa + qa[k] * qa[k], bb + qb[k] * qb[k], ab + qa[k] * qb[k]);
                }
            }
        }
        let (sin, cos) = (0.5 * (2.0 * ab).atan2(aa - bb)).sin_cos();
        Ok(a.into_iter()
            .zip(&b)
            .map(|(mut pa, pb)| {
                pa.q.iter_mut().zip(&pb.q).for_each(|(x, y)| *x = cos * *x + sin * y);
                pa.dq.iter_mut().zip(&pb.dq).for_each(|(x, y)| *x = cos * *x + sin * y);
                pa
            })
            .collect())
    }

    /// The collocation pencil `(K, M)` on `intervals` equal intervals of `u` (a divisor of the
    /// grid's steps, and a multiple of the subintervals, so that every end and midpoint is a
    /// grid point and every shooting node, where a point load steps the state, an end):
    /// unknowns `δq` at every end, then at every midpoint; rows the joint equations, then per
    /// interval the two equations of Lobatto IIIA with three points (Simpson's rule and its
    /// midpoint stage, `A = ∂f/∂q` at `s` at the start `a`, midpoint `m` and end `b`):
    /// `δq_b − δq_a − h/6 (A_a δq_a + 4 A_m δq_m + A_b δq_b) = 0`,
    /// `δq_m − δq_a − h/24 (5 A_a δq_a + 8 A_m δq_m − A_b δq_b) = 0`.
    /// Fourth order in `h` (the trapezoidal rule this replaced, second order, put a bistable
    /// beam's lowest eigenvalues off by a quarter of its first one at 24 intervals, which
    /// muddled the stability count); A-stable like it, and still affine in `s`: `K + s D` with
    /// `D` the difference of the values at 1 and 0, and the pencil is `K z = s M z`, `M = −D`.
    pub(crate) fn pencil(&mut self, intervals: usize) -> (Mat<f64>, Mat<f64>) {
        let n: usize = self.links.iter().map(|l| l.dim()).sum();
        let size = (2 * intervals + 1) * n;
        let half_points = self.eq.profiles[0].points();
        let stride = (half_points - 1) / intervals;
        debug_assert!(stride % 2 == 0, "every interval's midpoint is a grid point");
        let h = 1.0 / intervals as f64;
        let grid = PencilGrid {
            intervals,
            stride,
            n,
            half_points,
            rules: [
                [(-1.0, h / 6.0), (0.0, 4.0 * h / 6.0), (1.0, h / 6.0)],
                [(-1.0, 5.0 * h / 24.0), (1.0, 8.0 * h / 24.0), (0.0, -h / 24.0)],
            ],
        };
        let turning = self.turning_jumps(&grid);
        let mut k = Mat::<f64>::zeros(size, size);
        let mut m = Mat::<f64>::zeros(size, size);
        self.pencil_at_shift(0.0, &grid, &turning, &mut k);
        self.pencil_at_shift(1.0, &grid, &turning, &mut m);
        // m holds K + D: M = −D = K − (K + D).
        for j in 0..size {
            for i in 0..size {
                m[(i, j)] = k[(i, j)] - m[(i, j)];
            }
        }
        let column_scale: Vec<f64> =
            self.links.iter().flat_map(|l| (0..l.dim()).map(|c| l.typical_magnitude(c))).collect();
        scale_pencil(&mut k, &mut m, &column_scale);
        (k, m)
    }

    /// Per interval, the derivative of the state jump at its start node (empty for the first,
    /// and where nothing there turns with the state): a point force on a stretching link makes
    /// the start of the interval after its node `(I + D) δq` of the arriving `δq`; `D` does not
    /// depend on `s`.
    fn turning_jumps(&mut self, grid: &PencilGrid) -> Vec<Vec<(usize, usize, f64)>> {
        (0..grid.intervals)
            .map(|i| {
                let point = i * grid.stride;
                let mut derivative = Vec::new();
                if i > 0 {
                    let arriving: Vec<f64> =
                        self.eq.profiles.iter().flat_map(|p| p.from_below(point).0.to_vec()).collect();
                    let u = grid.u_at(point);
                    self.joints.state_jump(u, &arriving, &mut vec![0.0; grid.n], &mut derivative);
                }
                derivative
            })
            .collect()
    }

    /// Adds the pencil's matrix at shift `s`, `K + s D`, to `out`: the joint equations in the
    /// first rows, then every link's collocation equations.
    fn pencil_at_shift(
        &mut self,
        s: f64,
        grid: &PencilGrid,
        turning: &[Vec<(usize, usize, f64)>],
        out: &mut Mat<f64>,
    ) {
        let (n, intervals) = (grid.n, grid.intervals);
        self.set_shift(s);
        let pattern = self.joints.pattern();
        let mut values = vec![0.0; pattern.len()];
        self.joints.jacobian(&self.q0, &self.q1, &mut values);
        for (&(r, c), v) in pattern.iter().zip(&values) {
            let col = if c < n { c } else { intervals * n + c - n };
            out[(r, col)] += v;
        }
        let mut offset = 0;
        for (link, p) in self.links.iter().zip(&self.eq.profiles) {
            collocate_link(link.as_ref(), p, offset, grid, turning, out);
            offset += link.dim();
        }
    }
}

/// The collocation pencil's layout: `intervals` intervals of `stride` half-grid points each,
/// `n` stacked states, and the two Lobatto IIIA equations as (identity coefficient, weight of
/// `A`) at an interval's start, midpoint and end.
struct PencilGrid {
    intervals: usize,
    stride: usize,
    n: usize,
    half_points: usize,
    rules: [[(f64, f64); 3]; 2],
}

impl PencilGrid {
    /// `u` of half-grid point `point`.
    fn u_at(&self, point: usize) -> f64 {
        point as f64 / (self.half_points - 1) as f64
    }
}

/// Adds one link's collocation equations (at offset `offset` in the stacked state) to `out`.
fn collocate_link(
    link: &dyn LinkSystem,
    p: &LinkProfile,
    offset: usize,
    grid: &PencilGrid,
    turning: &[Vec<(usize, usize, f64)>],
    out: &mut Mat<f64>,
) {
    let (n, intervals, stride) = (grid.n, grid.intervals, grid.stride);
    let ni = link.dim();
    let mut jac = vec![0.0; ni * ni];
    for i in 0..intervals {
        let (a, mid, b) = (i * stride, i * stride + stride / 2, (i + 1) * stride);
        let columns = [i * n, (intervals + 1 + i) * n, (i + 1) * n];
        for (role, point) in [a, mid, b].into_iter().enumerate() {
            let q = if role == 2 { p.from_below(point).0 } else { p.at(point) };
            link.jacobian(grid.u_at(point), q, &mut jac);
            for (e, rule) in grid.rules.iter().enumerate() {
                let (identity, weight) = rule[role];
                let row = n + (2 * i + e) * n + offset;
                let col = columns[role] + offset;
                for x in 0..ni {
                    out[(row + x, col + x)] += identity;
                    for y in 0..ni {
                        out[(row + x, col + y)] -= weight * jac[x * ni + y];
                    }
                }
                if role == 0 {
                    let own = turning[i].iter().filter(|(r, _, _)| (offset..offset + ni).contains(r));
                    for &(r, c, d) in own {
                        let r = r - offset;
                        for x in 0..ni {
                            let coefficient =
                                identity * f64::from(u8::from(x == r)) - weight * jac[x * ni + r];
                            out[(row + x, i * n + c)] += coefficient * d;
                        }
                    }
                }
            }
        }
    }
}

/// Scales the pencil as `R (K − s M) C` (the same eigenvalues): columns by the unknowns'
/// typical magnitudes (`column_scale`, per stacked state), rows to unit size. Forces, angles and
/// positions differ by orders of magnitude, and unscaled the infinite eigenvalues' rounding
/// reached the low spectrum.
fn scale_pencil(k: &mut Mat<f64>, m: &mut Mat<f64>, column_scale: &[f64]) {
    let size = k.nrows();
    let n = column_scale.len();
    for j in 0..size {
        let c = column_scale[j % n];
        for i in 0..size {
            k[(i, j)] *= c;
            m[(i, j)] *= c;
        }
    }
    for i in 0..size {
        let r = (0..size).fold(0.0f64, |a, j| a.max(k[(i, j)].abs()).max(m[(i, j)].abs()));
        if r > 0.0 {
            for j in 0..size {
                k[(i, j)] /= r;
                m[(i, j)] /= r;
            }
        }
    }
}
