//! The Coriolis force in the modes about a steady rotation.
//!
//! In the frame turning at `Ω` a perturbation `δr e^{iωt}` feels, besides the centrifugal force
//! that [`Linearised::spinning`](super::linearised::Linearised::spinning) puts in the harmonic
//! inertia, the Coriolis acceleration `2Ω ẑ × δṙ`, whose harmonic part `2iωΩ ẑ × δr` is
//! imaginary: the amplitude is complex, `δr = a + i b` (a mode moves its points on ellipses),
//! and the linearised problem couples the real parts `a` and the imaginary parts `b`:
//!
//! `a`'s material feels the added acceleration `−2ωΩ ẑ × b`, `b`'s `+2ωΩ ẑ × a`.
//!
//! Both are marched as two copies of each link ([`Pair`]: the state `[a, b]`), bound by two
//! copies of the joint equations ([`DoubledJoints`]). The doubled shooting matrix is the real
//! form `[[A, −B], [B, A]]` of the complex one `A + i B` (the RK4 map and the joint rows keep that
//! form), singular where `det (A + i B) = 0`: [`complex_entries`] gathers `A + i B` from it. On
//! a straight inextensible link in its centrifugal equilibrium the coupling acts along the
//! link and changes no frequency to first order; on stretching, curved or bent links it does.
//!
//! Counted for the links' distributed mass and the lumped bodies' centres of mass. For `ω² ≤ 0`
//! (an unstable or rigid direction) it is left out: the count of unstable directions is that of
//! the stiffness in the turning frame.

use faer::c64;
use gmsm_core::linalg::PatternMatrix;
use gmsm_core::{BoundaryConditions, OdeSystem};

use crate::joints::{JointSet, central_differences};
use crate::link::{LinkSystem, X, Y};

/// The most states a link has (with stretch).
const MAX_LINK_DIM: usize = 8;

/// One link as two copies, the real and the imaginary part of a complex amplitude, coupled by
/// the Coriolis force.
pub(crate) struct Pair {
    /// The real part's link and the imaginary part's, loaded with the same harmonic inertia.
    pub a: Box<dyn LinkSystem>,
    pub b: Box<dyn LinkSystem>,
    /// `2 ω Ω`.
    pub gain: f64,
    /// The equilibrium's x and y on the half-step grid (the perturbation is measured from them).
    x_eq: Vec<f64>,
    y_eq: Vec<f64>,
}

impl Pair {
    /// The pair of `a` and `b` (the same link, loaded alike) about the equilibrium positions
    /// `x_eq`, `y_eq` on the half-step grid.
    pub(crate) fn new(
        a: Box<dyn LinkSystem>,
        b: Box<dyn LinkSystem>,
        x_eq: Vec<f64>,
        y_eq: Vec<f64>,
    ) -> Self {
        Self { a, b, gain: 0.0, x_eq, y_eq }
    }

    /// The grid point at `u` (the marcher only evaluates there).
    fn index(&self, u: f64) -> usize {
        let per_unit = (self.x_eq.len() - 1) as f64;
        ((u * per_unit + 0.5).max(0.0) as usize).min(self.x_eq.len() - 1)
    }

    /// The Coriolis accelerations of `a`'s and `b`'s material at grid point `k`.
    fn accelerations(&self, k: usize, qa: &[f64], qb: &[f64]) -> ([f64; 2], [f64; 2]) {
        let (ax, ay) = (qa[X] - self.x_eq[k], qa[Y] - self.y_eq[k]);
        let (bx, by) = (qb[X] - self.x_eq[k], qb[Y] - self.y_eq[k]);
        // −g ẑ × b = g (b_y, −b_x);  +g ẑ × a = g (−a_y, a_x).
        ([self.gain * by, -self.gain * bx], [-self.gain * ay, self.gain * ax])
    }
}

impl OdeSystem for Pair {
    fn dim(&self) -> usize {
        2 * self.a.dim()
    }

    fn rhs(&self, u: f64, q: &[f64], dq: &mut [f64]) {
        let n = self.a.dim();
        let (qa, qb) = q.split_at(n);
        let (da, db) = dq.split_at_mut(n);
        self.a.rhs(u, qa, da);
        self.b.rhs(u, qb, db);
        if self.gain == 0.0 {
            return;
        }
        let (acc_a, acc_b) = self.accelerations(self.index(u), qa, qb);
        let mut gain = [[0.0; 2]; MAX_LINK_DIM];
        let gain = &mut gain[..n];
        for (link, q, acc, d) in [(&self.a, qa, acc_a, da), (&self.b, qb, acc_b, db)] {
            link.acceleration_gain(u, q, gain);
            for (d, g) in d.iter_mut().zip(gain.iter()) {
                *d += g[0] * acc[0] + g[1] * acc[1];
            }
        }
    }

    fn has_analytic_jacobian(&self) -> bool {
        true
    }

    /// The copies' own Jacobians on the diagonal and the coupling off it. The gain's own change
    /// with the state (a stretching link's tangent turning) times the Coriolis acceleration is
    /// left out: that acceleration is zero on the equilibrium, where the problem is linearised.
    fn jacobian(&self, u: f64, q: &[f64], jac: &mut [f64]) {
        let n = self.a.dim();
        let m = 2 * n;
        jac[..m * m].fill(0.0);
        let mut block = vec![0.0; n * n];
        for (copy, link) in [&self.a, &self.b].into_iter().enumerate() {
            link.jacobian(u, &q[copy * n..(copy + 1) * n], &mut block);
            for i in 0..n {
                let row = (copy * n + i) * m + copy * n;
                jac[row..row + n].copy_from_slice(&block[i * n..(i + 1) * n]);
            }
        }
        if self.gain == 0.0 {
            return;
        }
        let mut gain = [[0.0; 2]; MAX_LINK_DIM];
        let gain = &mut gain[..n];
        // Row copy, its state, and d(acc_x, acc_y)/d(other's x, y) as [[∂x/∂x, ∂x/∂y], [∂y/∂x, ∂y/∂y]].
        let g = self.gain;
        for (copy, link, d_acc) in [(0, &self.a, [[0.0, g], [-g, 0.0]]), (1, &self.b, [[0.0, -g], [g, 0.0]])]
        {
            link.acceleration_gain(u, &q[copy * n..(copy + 1) * n], gain);
            let other = (1 - copy) * n;
            for (i, gi) in gain.iter().enumerate() {
                let row = (copy * n + i) * m + other;
                jac[row + X] += gi[0] * d_acc[0][0] + gi[1] * d_acc[1][0];
                jac[row + Y] += gi[0] * d_acc[0][1] + gi[1] * d_acc[1][1];
            }
        }
    }

    fn typical_magnitude(&self, i: usize) -> f64 {
        self.a.typical_magnitude(i % self.a.dim())
    }
}

/// Where each entry of the plain stacked state sits in the doubled one, whose links are
/// [`Pair`]s (`[a, b]` each, in link order).
#[derive(Debug, Clone)]
pub(crate) struct Layout {
    /// Plain stacked dimension `n`.
    pub n: usize,
    /// The doubled index of plain entry `k`, real part and imaginary part.
    pub a_of: Vec<usize>,
    pub b_of: Vec<usize>,
}

impl Layout {
    /// The layout for links of dimensions `dims`.
    pub(crate) fn new(dims: impl IntoIterator<Item = usize>) -> Self {
        let (mut a_of, mut b_of) = (Vec::new(), Vec::new());
        let mut offset = 0;
        for d in dims {
            a_of.extend(2 * offset..2 * offset + d);
            b_of.extend(2 * offset + d..2 * offset + 2 * d);
            offset += d;
        }
        Self { n: offset, a_of, b_of }
    }

    /// The plain stacked state of one copy (`imaginary`: `b`) from a doubled one.
    fn gather(&self, q: &[f64], imaginary: bool) -> Vec<f64> {
        let of = if imaginary { &self.b_of } else { &self.a_of };
        of.iter().map(|&k| q[k]).collect()
    }

    /// The doubled shooting unknowns `[μ, μ]` (real and imaginary parts both at the
    /// equilibrium) from the plain `mu`.
    pub(crate) fn doubled(&self, mu: &[f64]) -> Vec<f64> {
        let n = self.n;
        let mut out = vec![0.0; 2 * mu.len()];
        for (j, node) in mu.chunks_exact(n).enumerate() {
            for k in 0..n {
                out[2 * n * j + self.a_of[k]] = node[k];
                out[2 * n * j + self.b_of[k]] = node[k];
            }
        }
        out
    }

    /// The plain unknowns of the real and the imaginary part from doubled ones.
    pub(crate) fn split(&self, z: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = self.n;
        let nodes = z.chunks_exact(2 * n);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for node in nodes {
            a.extend(self.gather(node, false));
            b.extend(self.gather(node, true));
        }
        (a, b)
    }

    /// `(plain index, imaginary)` of each doubled state entry.
    fn plain_of(&self) -> Vec<(usize, bool)> {
        let mut out = vec![(0, false); 2 * self.n];
        for k in 0..self.n {
            out[self.a_of[k]] = (k, false);
            out[self.b_of[k]] = (k, true);
        }
        out
    }
}

/// The joint equations twice, once on the real parts and once on the imaginary parts: rows
/// `0..n` the first, `n..2n` the second. A lumped body's centre of mass feels the Coriolis
/// acceleration of the other part's displacement, as the links' material does ([`Pair`]).
pub(crate) struct DoubledJoints<'j> {
    joints: &'j JointSet,
    layout: &'j Layout,
    /// `2 ω Ω`.
    gain: f64,
    /// Per lumped coordinate, the other axis of the same body point and the sign of its
    /// coupling (`+1` for x, whose Coriolis acceleration in the real part is `+g δb_y`).
    partners: Vec<Option<(usize, f64)>>,
    /// The lumped coordinates at the equilibrium.
    at_rest: Vec<f64>,
    /// Per equation its plain columns, and the other part's columns its Coriolis terms read.
    cross: Vec<Vec<usize>>,
}

impl<'j> DoubledJoints<'j> {
    /// The doubled `joints` (their harmonic history loaded about the equilibrium) for the
    /// Coriolis gain `2 ω Ω`.
    pub(crate) fn new(joints: &'j JointSet, layout: &'j Layout, gain: f64) -> Self {
        let count = joints.loaded_coordinates().len();
        let mut partners = vec![None; count];
        for b in &joints.lumped().bodies {
            partners[b.x] = Some((b.y, 1.0));
            partners[b.y] = Some((b.x, -1.0));
        }
        let cross = (0..layout.n)
            .map(|k| {
                let mut c: Vec<usize> = joints
                    .equation_coordinates(k)
                    .into_iter()
                    .filter_map(|c| partners[c])
                    .flat_map(|(p, _)| joints.coordinate_columns(p))
                    .collect();
                c.sort_unstable();
                c.dedup();
                c
            })
            .collect();
        Self { joints, layout, gain, partners, at_rest: joints.loaded_coordinates().to_vec(), cross }
    }

    /// The acceleration the Coriolis force adds to each lumped coordinate of one part, from
    /// the other part's coordinates `other` (the real part's `−g ẑ × δb`, the imaginary part's
    /// `+g ẑ × δa`); `None` without bodies or gain.
    fn added(&self, imaginary: bool, other: &[f64]) -> Option<Vec<f64>> {
        if self.gain == 0.0 || self.partners.iter().all(Option::is_none) {
            return None;
        }
        let sign = if imaginary { -self.gain } else { self.gain };
        Some(
            self.partners
                .iter()
                .map(|p| p.map_or(0.0, |(c, s)| sign * s * (other[c] - self.at_rest[c])))
                .collect(),
        )
    }

    /// Equation `k` of one part at doubled end states `q0`, `q1`.
    fn eval(&self, imaginary: bool, k: usize, q0: &[f64], q1: &[f64]) -> f64 {
        let (p0, p1) = (self.layout.gather(q0, imaginary), self.layout.gather(q1, imaginary));
        let (o0, o1) = (self.layout.gather(q0, !imaginary), self.layout.gather(q1, !imaginary));
        let added = self.added(imaginary, &self.joints.coordinate_values(&o0, &o1));
        self.joints.eval_with(k, &p0, &p1, added.as_deref())
    }

    /// Equation `k`'s doubled columns in one part: its own, then the other part's it reads.
    fn columns(&self, imaginary: bool, k: usize) -> Vec<usize> {
        let n = self.layout.n;
        let (own, other) = if imaginary {
            (&self.layout.b_of, &self.layout.a_of)
        } else {
            (&self.layout.a_of, &self.layout.b_of)
        };
        let map = |of: &[usize], c: usize| (c / n) * 2 * n + of[c % n];
        let mut out: Vec<usize> = self.joints.equation_columns(k).iter().map(|&c| map(own, c)).collect();
        out.extend(self.cross[k].iter().map(|&c| map(other, c)));
        out.sort_unstable();
        out.dedup();
        out
    }
}

impl BoundaryConditions for DoubledJoints<'_> {
    fn len(&self) -> usize {
        2 * self.layout.n
    }

    fn residual(&self, q0: &[f64], q1: &[f64], g: &mut [f64]) {
        let n = self.layout.n;
        for (row, v) in g.iter_mut().enumerate() {
            *v = self.eval(row >= n, row % n, q0, q1);
        }
    }

    fn pattern(&self) -> Vec<(usize, usize)> {
        let n = self.layout.n;
        (0..2 * n)
            .flat_map(|row| self.columns(row >= n, row % n).into_iter().map(move |c| (row, c)))
            .collect()
    }

    /// Central differences equation by equation over its few columns, as the plain joint set's.
    fn jacobian(&self, q0: &[f64], q1: &[f64], values: &mut [f64]) {
        let n = self.layout.n;
        let columns: Vec<Vec<usize>> = (0..2 * n).map(|row| self.columns(row >= n, row % n)).collect();
        central_differences(q0, q1, &columns, |row, a, b| self.eval(row >= n, row % n, a, b), values);
    }

    fn row_scale(&self, i: usize) -> f64 {
        self.joints.row_scale(i % self.layout.n)
    }

    fn jump(&self, u: f64, jump: &mut [f64]) -> bool {
        let mut plain = vec![0.0; self.layout.n];
        let has = self.joints.jump(u, &mut plain);
        for (k, v) in plain.iter().enumerate() {
            jump[self.layout.a_of[k]] = *v;
            jump[self.layout.b_of[k]] = *v;
        }
        has
    }

    fn state_jump(&self, u: f64, q: &[f64], jump: &mut [f64], derivative: &mut Vec<(usize, usize, f64)>) {
        for imaginary in [false, true] {
            let of = if imaginary { &self.layout.b_of } else { &self.layout.a_of };
            let p = self.layout.gather(q, imaginary);
            let (mut plain, mut d) = (vec![0.0; self.layout.n], Vec::new());
            self.joints.state_jump(u, &p, &mut plain, &mut d);
            for (k, v) in plain.iter().enumerate() {
                jump[of[k]] += v;
            }
            derivative.extend(d.into_iter().map(|(r, c, v)| (of[r], of[c], v)));
        }
    }
}

/// The entries of `A + i B` from the doubled shooting matrix `[[A, −B], [B, A]]` (its real
/// parts' columns: `A` in the real parts' rows, `B` in the imaginary parts'), in the plain
/// shooting matrix's rows and columns.
pub(crate) fn complex_entries(layout: &Layout, doubled: &PatternMatrix) -> Vec<(usize, usize, c64)> {
    let n = layout.n;
    let plain_of = layout.plain_of();
    // Rows 0..2n are the joint equations (real parts', then imaginary parts'); the rest follow
    // the state layout, as the columns do.
    let row = |r: usize| -> (usize, bool) {
        let (j, k) = (r / (2 * n), r % (2 * n));
        if j == 0 {
            (k % n, k >= n)
        } else {
            let (p, imaginary) = plain_of[k];
            (j * n + p, imaginary)
        }
    };
    let column = |c: usize| -> (usize, bool) {
        let (p, imaginary) = plain_of[c % (2 * n)];
        ((c / (2 * n)) * n + p, imaginary)
    };
    doubled
        .pattern
        .iter()
        .zip(&doubled.values)
        .filter_map(|(&(r, c), &v)| {
            let ((pr, row_imaginary), (pc, column_imaginary)) = (row(r), column(c));
            let value = if row_imaginary { c64::new(0.0, v) } else { c64::new(v, 0.0) };
            (!column_imaginary).then_some((pr, pc, value))
        })
        .collect()
}
