//! The state of a run as one value: time, grid, every link's profile and integrator history,
//! the shooting unknowns with the predictor's history, the input work and the energy guard's
//! reference. A checkpoint is a clone.

use crate::grid::{Grid, LinkProfile, initial_unknowns};
use crate::integrator::Field;
use crate::joints::{Lumped, Side};
use crate::link::{LinkSystem, PSI, X, Y};
use crate::model::Model;
use crate::observe::{Configuration, Energy, LinkVelocity, energy};

/// One link: its state along `u`, and per field x, y, ψ the integrator's history.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub(super) struct LinkState {
    pub(super) profile: LinkProfile,
    pub(super) x: Field,
    pub(super) y: Field,
    pub(super) psi: Field,
}

impl LinkState {
    /// At rest in the configuration of `profile`.
    pub(super) fn at_rest(profile: LinkProfile) -> Self {
        let (x, y, psi) = (profile.column(X), profile.column(Y), profile.column(PSI));
        Self { profile, x: Field::at_rest(x), y: Field::at_rest(y), psi: Field::at_rest(psi) }
    }
}

/// The unknowns of the last steps, for the extrapolated guess of the next.
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub(super) struct Predictor {
    /// The unknowns one, two and three steps ago.
    prev: Option<Vec<f64>>,
    prev2: Option<Vec<f64>>,
    prev3: Option<Vec<f64>>,
}

impl Predictor {
    /// The guess from the current unknowns `mu`: cubic through the last four steps (linear,
    /// then quadratic while fewer are known), so that one Newton step from it usually meets
    /// the tolerance. Measured against the quadratic guess (`gmsm run --no-estimate`): the
    /// spin-up at dt = 0.005 took 1.00 Newton iterations per step instead of 1.66 and 1600
    /// right-hand sides per step instead of 2125 (0.63 → 0.51 s), at dt = 0.0025 1.08 instead of
    /// 1.71; the slider crank 1.00 instead of 1.04; the four-bar 5.5 instead of 5.3.
    pub(super) fn guess(&self, mu: &[f64]) -> Vec<f64> {
        let mut guess = mu.to_vec();
        match (&self.prev, &self.prev2, &self.prev3) {
            (Some(p1), Some(p2), Some(p3)) => {
                for (((g, a), b), c) in guess.iter_mut().zip(p1).zip(p2).zip(p3) {
                    *g = 4.0 * (*g + b) - 6.0 * a - c;
                }
            }
            (Some(p1), Some(p2), None) => {
                for ((g, a), b) in guess.iter_mut().zip(p1).zip(p2) {
                    *g = 3.0 * (*g - a) + b;
                }
            }
            (Some(p1), None, _) => {
                for (g, a) in guess.iter_mut().zip(p1) {
                    *g = 2.0 * *g - a;
                }
            }
            _ => {}
        }
        guess
    }

    /// After a step from the unknowns `old`.
    pub(super) fn push(&mut self, old: Vec<f64>) {
        self.prev3 = self.prev2.take();
        self.prev2 = self.prev.take();
        self.prev = Some(old);
    }

    /// Forgets the history (after steps of another length, or a new layout of the unknowns).
    pub(super) fn clear(&mut self) {
        *self = Self::default();
    }

    /// The history at half the step, from unknowns `mu` with this history at the full step:
    /// `μ(t − dt/2) = (3 μ(t) + 6 μ(t − dt) − μ(t − 2 dt)) / 8` (quadratic), `μ(t − dt)` as kept
    /// (the guesses at half the step are quadratic until a third half step is known).
    pub(super) fn halved(&self, mu: &[f64]) -> Self {
        let (Some(p1), Some(p2)) = (&self.prev, &self.prev2) else { return Self::default() };
        let half = mu.iter().zip(p1).zip(p2).map(|((a, b), c)| (3.0 * a + 6.0 * b - c) / 8.0).collect();
        Self { prev: Some(half), prev2: Some(p1.clone()), prev3: None }
    }
}

/// Everything that evolves during a run: a checkpoint ([`Simulation::checkpoint`]) is a clone,
/// and [`Simulation::set_state`] goes back to it.
///
/// [`Simulation::checkpoint`]: super::Simulation::checkpoint
/// [`Simulation::set_state`]: super::Simulation::set_state
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct RunState {
    /// Time.
    pub(super) t: f64,
    /// Steps taken (sub-steps of a release or a recovery count as their one step).
    pub(super) step: usize,
    /// The shooting grid in force (recovery may raise `N`).
    pub(super) grid: Grid,
    /// While a released start runs on a finer grid (`startup.rs`): the scene's grid, which the
    /// release's last sub-step hands the state back to.
    pub(super) scene_grid: Option<Grid>,
    pub(super) links: Vec<LinkState>,
    /// The integrator history of each lumped coordinate (a body's centre of mass and rotation, a
    /// spring's relative angle), one point each.
    pub(super) lumped: Vec<Field>,
    /// The shooting unknowns.
    pub(super) mu: Vec<f64>,
    pub(super) predictor: Predictor,
    /// Work of inputs and loads since `t = 0`, and the generalized loads at the last step.
    pub(super) work: f64,
    pub(super) loads_prev: Vec<(f64, f64)>,
    /// Energy dissipated by damping since `t = 0`, and the damping power now (trapezoidal in
    /// time, like the work).
    pub(super) dissipated: f64,
    pub(super) damping_power: f64,
    /// The kinetic energy lost in impacts since `t = 0` (`impacts.rs`).
    #[serde(default)]
    pub(super) impacts: f64,
    /// The side each stop and contact is held on, in equation order ([`JointSet::unilaterals`]):
    /// empty without them.
    ///
    /// [`JointSet::unilaterals`]: crate::joints::JointSet::unilaterals
    #[serde(default)]
    pub(super) sides: Vec<Side>,
    /// The energies now (computed once per step).
    pub(super) energy: Energy,
    /// The energies at `t = 0` and the largest energy in play so far, for the energy guard.
    pub(super) start: Energy,
    pub(super) energy_scale: f64,
}

impl RunState {
    /// `model` straight and at rest at `t = 0` on `grid`; `statics` are the links' ODEs
    /// without inertia (their derivatives start the interpolation).
    pub(super) fn at_rest(model: &Model, grid: Grid, statics: &[Box<dyn LinkSystem>]) -> Self {
        let links = (0..model.links.len())
            .map(|i| LinkState::at_rest(LinkProfile::at_rest(model, i, &grid, statics[i].as_ref())))
            .collect();
        let mut state = Self {
            t: 0.0,
            step: 0,
            grid,
            scene_grid: None,
            links,
            lumped: Vec::new(),
            mu: initial_unknowns(model, grid.subintervals()),
            predictor: Predictor::default(),
            work: 0.0,
            loads_prev: Vec::new(),
            dissipated: 0.0,
            damping_power: 0.0,
            impacts: 0.0,
            sides: Vec::new(),
            energy: Energy::default(),
            start: Energy::default(),
            energy_scale: 0.0,
        };
        state.lumped_at_rest(&Lumped::of(model));
        state
    }

    /// Onto `grid`, whose RK4 points are every `f`-th of the grid in force ([`Grid::refined`]):
    /// every `f`-th half-grid point of the profiles and the fields, exact there. The unknowns,
    /// the states at the subinterval starts, stay as they are: right for the same `N`; for
    /// another, `Simulation::adopt_subintervals` (recovery.rs) takes them anew.
    pub(super) fn coarsen(&mut self, grid: Grid, f: usize) {
        debug_assert_eq!(grid.refined(f).steps(), self.grid.steps());
        for s in &mut self.links {
            s.profile = s.profile.subsampled(f);
            (s.x, s.y, s.psi) = (s.x.subsampled(f), s.y.subsampled(f), s.psi.subsampled(f));
        }
        self.grid = grid;
    }

    /// The lumped coordinates at rest where the links are now.
    pub(super) fn lumped_at_rest(&mut self, lumped: &Lumped) {
        let (q0, q1) = self.boundary_states(self.links.len());
        self.lumped = lumped.values(&q0, &q1, &[]).into_iter().map(|w| Field::at_rest(vec![w])).collect();
    }

    /// Every history field: each link's x, y and ψ, then the lumped coordinates (the order of
    /// the start-up's history arrays).
    pub(super) fn fields(&self) -> impl Iterator<Item = &Field> {
        self.links.iter().flat_map(|s| [&s.x, &s.y, &s.psi]).chain(&self.lumped)
    }

    /// [`fields`](Self::fields), to change.
    pub(super) fn fields_mut(&mut self) -> impl Iterator<Item = &mut Field> {
        self.links.iter_mut().flat_map(|s| [&mut s.x, &mut s.y, &mut s.psi]).chain(self.lumped.iter_mut())
    }

    /// The energies now: the work done on the mechanism, the energy dissipated by damping and
    /// lost in impacts as accumulated.
    pub(super) fn energy_now(&self, model: &Model) -> Energy {
        Energy { impacts: self.impacts, ..energy(model, self, self.work, self.dissipated) }
    }

    /// The profiles, in link order.
    pub(super) fn profiles_mut(&mut self) -> impl Iterator<Item = &mut LinkProfile> {
        self.links.iter_mut().map(|s| &mut s.profile)
    }
}

impl Configuration for RunState {
    fn profile(&self, link: usize) -> &LinkProfile {
        &self.links[link].profile
    }

    fn velocity(&self, link: usize) -> Option<LinkVelocity<'_>> {
        let s = &self.links[link];
        Some(LinkVelocity { x: &s.x.v, y: &s.y.v, psi: &s.psi.v })
    }

    fn grid_steps(&self) -> usize {
        self.grid.steps()
    }

    fn lumped_velocities(&self) -> Vec<f64> {
        self.lumped.iter().map(|f| f.v[0]).collect()
    }
}
