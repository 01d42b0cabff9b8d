//! The energy audit: kinetic, strain and gravity potential energy by Simpson's rule on the
//! half-step grid, and the generalized (force, displacement) pairs whose work the inputs do.

use super::configuration::Configuration;
use crate::grid::{simpson, simpson_weight};
use crate::joints::{Lumped, Term};
use crate::link::{DE, DPSI, PSI, X, Y};
use crate::model::{EndRef, GroundRotation, JointKind, Load, Model};

/// Where an energy column's value lives in an [`Energy`].
type Field = fn(&mut Energy) -> &mut f64;

/// The energy columns of every run, `energy.NAME`, in output order, with the field each
/// holds; a damped scene adds [`DAMPING_COLUMN`] after them, a scene with stops or contacts
/// [`IMPACTS_COLUMN`] last. The one place of the names and
/// their order: [`energy_columns`], [`Energy::values`] and [`Energy::reader`] read it.
const COLUMNS: [(&str, Field); 5] = [
    ("kinetic", |e| &mut e.kinetic),
    ("strain", |e| &mut e.strain),
    ("potential", |e| &mut e.potential),
    ("input_work", |e| &mut e.input_work),
    ("total", |e| &mut e.total),
];

/// The column of the energy dissipated by viscous damping since `t = 0`, in damped scenes.
pub const DAMPING_COLUMN: &str = "damping";

/// The column of the kinetic energy lost in impacts since `t = 0`, in scenes with stops or
/// contacts.
pub const IMPACTS_COLUMN: &str = "impacts";

/// Which of the optional energy columns a scene's runs have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EnergyColumns {
    /// [`DAMPING_COLUMN`]: the scene is damped.
    pub damped: bool,
    /// [`IMPACTS_COLUMN`]: it has stops or contacts.
    pub impacts: bool,
}

impl EnergyColumns {
    /// Those of `model`.
    pub fn of(model: &Model) -> Self {
        Self { damped: model.is_damped(), impacts: model.has_unilaterals() }
    }

    /// Every optional column.
    const ALL: Self = Self { damped: true, impacts: true };
}

/// The energy columns and their fields, the optional ones last as `extra` has them.
fn columns(extra: EnergyColumns) -> impl Iterator<Item = (&'static str, Field)> {
    let damping: (&str, Field) = (DAMPING_COLUMN, |e| &mut e.dissipated);
    let impacts: (&str, Field) = (IMPACTS_COLUMN, |e| &mut e.impacts);
    COLUMNS.into_iter().chain(extra.damped.then_some(damping)).chain(extra.impacts.then_some(impacts))
}

/// The energy columns of `model`'s runs, in output order.
pub fn energy_columns(model: &Model) -> Vec<&'static str> {
    columns(EnergyColumns::of(model)).map(|(name, _)| name).collect()
}

/// Energies at one instant, J.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Energy {
    /// Kinetic.
    pub kinetic: f64,
    /// Strain (bending + axial).
    pub strain: f64,
    /// Gravity potential.
    pub potential: f64,
    /// Work done on the mechanism by inputs and applied loads since `t = 0`.
    pub input_work: f64,
    /// Energy dissipated by viscous damping since `t = 0` (0 without damping).
    pub dissipated: f64,
    /// Kinetic energy lost in impacts on stops and obstacles since `t = 0` (0 without them).
    #[serde(default)]
    pub impacts: f64,
    /// `kinetic + strain + potential − input_work`: constant for an exact undamped solution;
    /// with damping it falls by [`dissipated`](Self::dissipated), with impacts by
    /// [`impacts`](Self::impacts).
    pub total: f64,
}

impl Energy {
    /// The values in the order of [`energy_columns`], with the optional columns `extra`.
    pub fn values(&self, extra: EnergyColumns) -> Vec<f64> {
        let mut e = *self;
        columns(extra).map(|(_, field)| *field(&mut e)).collect()
    }

    /// How to read energies off rows of output columns, `index(name)` the position of
    /// `energy.NAME`: `None` when a column is missing, but for the damping and the impacts
    /// columns, which read as 0 when absent (a scene's without damping or stops).
    pub fn reader(index: impl Fn(&str) -> Option<usize>) -> Option<impl Fn(&[f64]) -> Energy> {
        let mut at = Vec::new();
        for (name, field) in columns(EnergyColumns::ALL) {
            match index(name) {
                Some(k) => at.push((k, field)),
                None if name == DAMPING_COLUMN || name == IMPACTS_COLUMN => {}
                None => return None,
            }
        }
        Some(move |row: &[f64]| {
            let mut e = Energy::default();
            for (k, field) in &at {
                *field(&mut e) = row[*k];
            }
            e
        })
    }

    /// `total + dissipated + impacts`: constant for an exact solution, damped or not, with
    /// impacts or not. What it loses or gains is the integrator's (numerical damping, drift).
    pub fn balance(&self) -> f64 {
        self.total + self.dissipated + self.impacts
    }

    /// The energy in play now, against the energies `start` at `t = 0`: the largest of the
    /// energy the links hold (kinetic + strain), the change of the potential (not its
    /// datum-dependent value), the work of the inputs and the energy dissipated. Each measures
    /// the same energy passing through (a pendulum's kinetic energy is its loss of potential, a
    /// driven crank holds the work put in), so their largest is what is in play, counted once.
    /// The energy guard and the drift report are measured against its largest value over a run.
    pub fn in_play(&self, start: &Energy) -> f64 {
        (self.kinetic + self.strain)
            .max((self.potential - start.potential).abs())
            .max(self.input_work.abs())
            .max(self.dissipated)
            .max(self.impacts)
    }
}

/// The viscous damping power `Σ L ∫ (σ1 ẋ² + σ2 ẏ²) du` of a configuration, W (0 at rest).
pub fn damping_power(model: &Model, config: &impl Configuration) -> f64 {
    let mut power = 0.0;
    for (i, spec) in model.links.iter().enumerate() {
        let (p, Some(v)) = (&spec.props, config.velocity(i)) else { continue };
        if p.damping == [0.0, 0.0] {
            continue;
        }
        let points = config.profile(i).points();
        power +=
            p.length * simpson(points, &|k| p.damping[0] * v.x[k].powi(2) + p.damping[1] * v.y[k].powi(2));
    }
    if model.has_lumped() {
        let v = config.lumped_velocities();
        if !v.is_empty() {
            let lumped = Lumped::of(model);
            power += lumped.springs.iter().map(|s| s.damping * v[s.coord].powi(2)).sum::<f64>();
            power += lumped.linear.iter().map(|s| s.damping * v[s.coord].powi(2)).sum::<f64>();
        }
    }
    power
}

/// What the lumped bodies and springs hold: kinetic `½ m |v_G|² + ½ J θ̇²`, strain
/// `½ k (Δψ − Δψ₀)²` and the bodies' gravity potential `−m g · G`.
fn lumped_energy(model: &Model, config: &impl Configuration) -> Energy {
    let lumped = Lumped::of(model);
    let (q0, q1) = config.boundary_states(model.links.len());
    let w = lumped.values(&q0, &q1, &[]);
    let v = config.lumped_velocities();
    let speed = |k: usize| v.get(k).copied().unwrap_or(0.0);
    let g = model.analysis.gravity;
    let mut e = Energy::default();
    for b in &lumped.bodies {
        let spin = b.angle.map_or(0.0, speed);
        e.kinetic += 0.5 * b.mass * (speed(b.x).powi(2) + speed(b.y).powi(2)) + 0.5 * b.inertia * spin * spin;
        e.potential -= b.mass * (g[0] * w[b.x] + g[1] * w[b.y]);
    }
    for s in &lumped.springs {
        e.strain += 0.5 * s.stiffness * (w[s.coord] - s.rest).powi(2);
    }
    for s in &lumped.linear {
        e.strain += 0.5 * s.stiffness * (w[s.coord] - s.rest).powi(2);
    }
    e
}

/// The energies of a configuration that has received `input_work` and dissipated `dissipated`
/// by damping since `t = 0`.
pub fn energy(model: &Model, config: &impl Configuration, input_work: f64, dissipated: f64) -> Energy {
    let mut e = Energy { input_work, dissipated, ..Default::default() };
    for (i, spec) in model.links.iter().enumerate() {
        let (p, s) = (&spec.props, config.profile(i));
        let (l, n, points) = (p.length, s.n, s.points());
        let simpson = |f: &dyn Fn(usize) -> f64| simpson(points, f);
        let u = |k: usize| k as f64 / (points - 1) as f64;
        // A tapered section's area and inertia relative to those at u = 0 (1 when uniform).
        let ratios = |k: usize| p.section_ratios(u(k));
        if let Some(v) = config.velocity(i) {
            let rot = if p.rotary_inertia { p.rho_i } else { 0.0 };
            e.kinetic += 0.5
                * l
                * simpson(&|k| {
                    let (fa, fi) = if p.taper.is_some() { ratios(k) } else { (1.0, 1.0) };
                    fi * rot * v.psi[k].powi(2) + fa * p.rho_a * (v.x[k].powi(2) + v.y[k].powi(2))
                });
        }
        // The slot is m L / EI(0): the bending energy density is EI(0)² slot² / EI(u).
        let density = |q: &[f64], k: usize| {
            // A rigid link holds no strain energy (its slot is the moment).
            let bend = match (p.rigid, p.taper) {
                (true, _) => 0.0,
                (false, None) => p.ei * q[DPSI].powi(2),
                (false, Some(_)) => p.ei * q[DPSI].powi(2) / ratios(k).1,
            };
            if p.stretch { bend + p.ea * q[DE].powi(2) } else { bend }
        };
        e.strain += 0.5 / l
            * simpson(&|k| {
                let above = density(&s.q[k * n..(k + 1) * n], k);
                // At a point load the moment steps: the panels below and above meet there.
                match s.left.iter().find(|(at, _, _)| *at == k) {
                    Some((_, below, _)) => 0.5 * (above + density(below, k)),
                    None => above,
                }
            });
        for load in &p.point_loads {
            // Dead, hence conservative: the potential is minus the work, −(F · r + M ψ) at u.
            let k = load.nearest_point(points);
            let q = &s.q[k * n..(k + 1) * n];
            e.potential -= load.force[0] * q[X] + load.force[1] * q[Y] + load.moment * q[PSI];
        }
        if p.load != [[0.0; 2]; 2] {
            // A dead load is conservative: its potential is minus its work, −L ∫ f(u) · r(u) du.
            let [f0, f1] = p.load;
            let f = |k: usize, axis: usize| f0[axis] + (f1[axis] - f0[axis]) * u(k);
            e.potential -= l * simpson(&|k| f(k, 0) * s.q[k * n + X] + f(k, 1) * s.q[k * n + Y]);
        }
        if p.gravity != [0.0, 0.0] {
            let weight = |k: usize| p.gravity[0] * s.q[k * n + X] + p.gravity[1] * s.q[k * n + Y];
            e.potential -= l
                * p.rho_a
                * match p.taper {
                    None => simpson(&weight),
                    Some(_) => simpson(&|k| ratios(k).0 * weight(k)),
                };
        }
    }
    if model.has_lumped() {
        let l = lumped_energy(model, config);
        (e.kinetic, e.strain, e.potential) =
            (e.kinetic + l.kinetic, e.strain + l.strain, e.potential + l.potential);
    }
    e.total = e.kinetic + e.strain + e.potential - e.input_work;
    e
}

/// The generalized (force, displacement) pair of every loaded or driven joint at time `t`: the
/// input work is their trapezoidal sum over time.
pub fn generalized_loads(model: &Model, config: &impl Configuration, t: f64) -> Vec<(f64, f64)> {
    let value = |l: &Load| l.value(&model.inputs, t);
    let end_state = |e: &EndRef| config.profile(e.link).end(e.at_end);
    let mut out = Vec::new();
    // A pressure turns with the link: not conservative, its work summed along the path, point
    // by point with Simpson's weights.
    for (i, spec) in model.links.iter().enumerate().filter(|(_, s)| s.props.pressure != [0.0; 2]) {
        let (p, s) = (&spec.props, config.profile(i));
        let (n, points) = (s.n, s.points());
        for k in 0..points {
            let u = k as f64 / (points - 1) as f64;
            let q = &s.q[k * n..(k + 1) * n];
            let pn = p.pressure[0] + (p.pressure[1] - p.pressure[0]) * u;
            let w = p.length * simpson_weight(k, points) * pn;
            out.push((-w * q[PSI].sin(), q[X]));
            out.push((w * q[PSI].cos(), q[Y]));
        }
    }
    for j in &model.joints {
        let q = end_state(&j.ends[0]);
        match &j.kind {
            JointKind::Ground { rotation: GroundRotation::Angle(_), .. } => {
                // The drive's moment: what the links' ends carry at the hub.
                let moment: f64 = j
                    .ends
                    .iter()
                    .map(|e| {
                        let p = &model.links[e.link].props;
                        let s = if e.at_end { 1.0 } else { -1.0 };
                        s * p.moment_factor() * end_state(e)[DPSI]
                    })
                    .sum();
                out.push((moment, q[PSI]));
            }
            JointKind::Ground { rotation: GroundRotation::Torque(i), .. } => {
                out.push((value(&Load::Input(*i)), q[PSI]));
            }
            JointKind::Ground { .. } => {}
            JointKind::Free { force, moment, .. } | JointKind::Plate { force, moment, .. } => {
                out.push((value(&force[0]), q[X]));
                out.push((value(&force[1]), q[Y]));
                out.push((value(moment), q[PSI]));
                if let JointKind::Free { follower: [t, n], .. } = j.kind {
                    // Not conservative: its work along the path, by the same trapezoidal sum.
                    let [fx, fy] = Term::follower_force(t, n, q[PSI]);
                    out.push((fx, q[X]));
                    out.push((fy, q[Y]));
                }
            }
            JointKind::Slider { axis, force, .. } => out.push((value(force), q[X] * axis.x + q[Y] * axis.y)),
        }
    }
    out
}
