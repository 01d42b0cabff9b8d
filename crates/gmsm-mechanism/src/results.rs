//! What a run or a static solve returns: time series with statistics, the partial result of a
//! run that stopped, static equilibria; and how each is written (CSV, JSON).

use std::io::{self, Write};

use serde::Serialize;
use serde::ser::SerializeMap;

mod csv;
mod modes;

pub use self::csv::csv_number;
pub use self::modes::{Mode, ModeKind, ModeShape, ModesResult};
use crate::error::SimError;
use crate::observe::energy::{DAMPING_COLUMN, Energy};

/// Statistics of a run.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct RunStats {
    /// Time steps taken.
    pub steps: usize,
    /// Newton iterations over all steps.
    pub newton_iterations: usize,
    /// Most Newton iterations in one step.
    pub max_iterations: usize,
    /// Jacobian evaluations over all steps.
    pub jacobian_evaluations: usize,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// Wall time of the stepping, s.
    pub wall_time: f64,
    /// Subintervals used.
    pub subintervals: usize,
    /// Failed steps that were redone, by halved steps or with more subintervals.
    pub recoveries: usize,
    /// Of those, the retries with more subintervals ([`subintervals`](Self::subintervals) is
    /// the count in force at the end).
    pub refinements: usize,
    /// The scene's `N` when it was raised at the start to the automatic one because the
    /// stiffness across a subinterval, `λ / N`, exceeded
    /// [`MAX_LAMBDA_PER_SUBINTERVAL`](crate::stepping::MAX_LAMBDA_PER_SUBINTERVAL) or across an
    /// RK4 step [`MAX_LAMBDA_PER_RK4_STEP`](crate::stepping::MAX_LAMBDA_PER_RK4_STEP).
    pub subintervals_raised_from: Option<usize>,
    /// The time step's stiffness exponent `λ` at the start
    /// ([`stiffness_exponent`](crate::stepping::stiffness_exponent)).
    pub stiffness_exponent: f64,
    /// The RK4 step `h` in `u` at the start (`d`, or a subinterval when shorter).
    pub rk4_step: f64,
}

impl RunStats {
    /// `λ h`: above [`COARSE_LAMBDA_PER_RK4_STEP`](crate::stepping::COARSE_LAMBDA_PER_RK4_STEP)
    /// the grid resolves the time step's fast solutions coarsely (the run summary warns).
    pub fn stiffness_per_rk4_step(&self) -> f64 {
        self.stiffness_exponent * self.rk4_step
    }

    /// Mean Newton iterations per step.
    pub fn mean_iterations(&self) -> f64 {
        self.newton_iterations as f64 / self.steps.max(1) as f64
    }
}

/// The result of a static solve.
#[derive(Debug, Clone)]
pub struct StaticResult {
    /// Converged shooting unknowns.
    pub unknowns: Vec<f64>,
    /// Probe values (`probe.quantity`, value).
    pub probes: Vec<(String, f64)>,
    /// Strain energy, J.
    pub strain_energy: f64,
    /// Wall time, s.
    pub wall_time: f64,
    /// Every link's deformed shape and section forces along it.
    pub shapes: Vec<LinkShape>,
    /// What each ground joint and slider exerts on the links.
    pub reactions: Vec<Reaction>,
    /// Newton's work: iterations summed over the load steps, and the load steps (1 when the
    /// full load converged at once).
    pub newton_iterations: usize,
    /// Load steps of the continuation.
    pub load_steps: usize,
    /// The equilibrium's unstable directions (eigenvalues `ω² < 0` of the linearised
    /// mechanism, [`crate::modes`]): 0 stable; `None` when they could not be counted.
    pub unstable: Option<usize>,
}

/// A link's deformed shape at the RK4 grid points (a point load's `u` twice: below, then above).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct LinkShape {
    /// The link's name.
    pub link: String,
    /// Arc-length parameter.
    pub u: Vec<f64>,
    /// Position, m.
    pub x: Vec<f64>,
    /// .
    pub y: Vec<f64>,
    /// Tangent angle, rad.
    pub psi: Vec<f64>,
    /// Axial force, N (tension positive).
    pub axial: Vec<f64>,
    /// Shear force along the left normal, N.
    pub shear: Vec<f64>,
    /// Bending moment, N m (counter-clockwise).
    pub moment: Vec<f64>,
    /// The larger outer-fibre stress magnitude, Pa (empty when the section has no fibre).
    pub stress: Vec<f64>,
    /// The unstressed position at the same `u`, m: the undeformed link to draw beside it.
    pub x0: Vec<f64>,
    /// .
    pub y0: Vec<f64>,
}

/// The force and moment a ground joint or slider exerts on the link ends it holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Reaction {
    /// The joint's name.
    pub joint: String,
    /// `[F_x, F_y]`, N.
    pub force: [f64; 2],
    /// `M`, N m (counter-clockwise).
    pub moment: f64,
}

impl StaticResult {
    /// A probe value by column name.
    pub fn probe(&self, name: &str) -> Option<f64> {
        self.probes.iter().find(|(n, _)| n == name).map(|(_, v)| *v)
    }

    /// The labelled scalar outputs: the probe columns, then `JOINT.Fx`, `JOINT.Fy`, `JOINT.M`
    /// of every reaction, then `energy.strain`.
    pub fn outputs(&self) -> Vec<(String, f64)> {
        let mut out = self.probes.clone();
        for r in &self.reactions {
            out.push((format!("{}.Fx", r.joint), r.force[0]));
            out.push((format!("{}.Fy", r.joint), r.force[1]));
            out.push((format!("{}.M", r.joint), r.moment));
        }
        out.push(("energy.strain".into(), self.strain_energy));
        out
    }

    /// CSV text: the labelled outputs ([`Self::outputs`]) as columns, then one row of values.
    pub fn to_csv(&self) -> String {
        let outputs = self.outputs();
        let header: Vec<&str> = outputs.iter().map(|(k, _)| k.as_str()).collect();
        let values: Vec<String> = outputs.iter().map(|(_, v)| csv_number(*v)).collect();
        format!("{}\n{}\n", header.join(","), values.join(","))
    }

    /// The deformed shapes as CSV: `link,u,x,y,psi,axial,shear,moment,stress` (stress empty
    /// where the section has no outer fibre), one line per point.
    pub fn shapes_csv(&self) -> String {
        let mut s = String::from("link,u,x,y,psi,axial,shear,moment,stress\n");
        for l in &self.shapes {
            for k in 0..l.u.len() {
                let values = [l.u[k], l.x[k], l.y[k], l.psi[k], l.axial[k], l.shear[k], l.moment[k]];
                let line: Vec<String> = values.iter().map(|v| csv_number(*v)).collect();
                let stress = l.stress.get(k).map_or(String::new(), |v| csv_number(*v));
                s.push_str(&format!("{},{},{stress}\n", l.link, line.join(",")));
            }
        }
        s
    }

    /// JSON: `{"outputs": {name: value}, "reactions": [...], "shapes": [...], "strain_energy",
    /// "newton_iterations", "load_steps", "wall_time"}`.
    pub fn to_json(&self) -> String {
        #[derive(Serialize)]
        struct Doc<'a> {
            outputs: serde_json::Map<String, serde_json::Value>,
            reactions: &'a [Reaction],
            shapes: &'a [LinkShape],
            strain_energy: f64,
            newton_iterations: usize,
            load_steps: usize,
            unstable: Option<usize>,
            wall_time: f64,
        }
        let outputs = self.outputs().into_iter().map(|(k, v)| (k, serde_json::json!(v))).collect();
        let doc = Doc {
            outputs,
            reactions: &self.reactions,
            shapes: &self.shapes,
            strain_energy: self.strain_energy,
            newton_iterations: self.newton_iterations,
            load_steps: self.load_steps,
            unstable: self.unstable,
            wall_time: self.wall_time,
        };
        let mut text = serde_json::to_string_pretty(&doc).expect("a static result serializes to JSON");
        text.push('\n');
        text
    }
}

/// Time series of a run: one row per recorded instant (the start included).
#[derive(Debug, Clone, Default)]
pub struct RunResult {
    /// Column names: `t`, probe columns, `energy.*`.
    pub columns: Vec<String>,
    /// Rows of values, same order as `columns`.
    pub rows: Vec<Vec<f64>>,
    /// Statistics.
    pub stats: RunStats,
}

impl RunResult {
    /// One column as a series.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }

    /// The run in a few numbers, a design study's row (`gmsm sweep`, Python `gmsm.sweep`): per
    /// probe column `COLUMN.min`, `.max`, `.final` and `.rms`; `energy.drift` (the total
    /// energy's change over the run); `newton.mean_iterations`, `newton.max_iterations` and
    /// `steps`.
    pub fn summary(&self) -> Vec<(String, f64)> {
        let mut out = Vec::new();
        for (k, name) in self.columns.iter().enumerate() {
            if name == "t" || name.starts_with("energy.") || self.rows.is_empty() {
                continue;
            }
            let v = || self.rows.iter().map(|r| r[k]);
            let rms = (v().map(|x| x * x).sum::<f64>() / self.rows.len() as f64).sqrt();
            out.push((format!("{name}.min"), v().fold(f64::INFINITY, f64::min)));
            out.push((format!("{name}.max"), v().fold(f64::NEG_INFINITY, f64::max)));
            out.push((format!("{name}.final"), self.rows.last().map_or(f64::NAN, |r| r[k])));
            out.push((format!("{name}.rms"), rms));
        }
        let total = self.column("energy.total").unwrap_or_default();
        let drift = match (total.first(), total.last()) {
            (Some(a), Some(b)) => b - a,
            _ => f64::NAN,
        };
        out.push(("energy.drift".into(), drift));
        let s = &self.stats;
        out.push(("newton.mean_iterations".into(), s.mean_iterations()));
        out.push(("newton.max_iterations".into(), s.max_iterations as f64));
        out.push(("steps".into(), s.steps as f64));
        out
    }

    /// JSON text: `{"columns": [...], "data": {"t": [...], ...}, "stats": {...}}`, every
    /// statistic included, non-finite values as `null`.
    pub fn to_json(&self) -> String {
        self.to_json_with(serde_json::Map::new())
    }

    /// [`to_json`](Self::to_json) with more top-level entries after `stats` (the CLI adds the
    /// run's `error_estimate` and `tolerance` report).
    pub fn to_json_with(&self, extra: serde_json::Map<String, serde_json::Value>) -> String {
        let mut out = Vec::new();
        let mut ser = serde_json::Serializer::with_formatter(&mut out, Spaced);
        let doc = Document { columns: &self.columns, data: Data(self), stats: &self.stats, extra };
        // Writing to memory cannot fail, and every key is a string.
        doc.serialize(&mut ser).expect("a run serializes to JSON");
        out.push(b'\n');
        String::from_utf8(out).expect("serde_json writes UTF-8")
    }

    /// CSV text: a header line, then one line per row.
    pub fn to_csv(&self) -> String {
        let mut s = self.columns.join(",");
        s.push('\n');
        for r in &self.rows {
            let line: Vec<String> = r.iter().map(|v| csv_number(*v)).collect();
            s.push_str(&line.join(","));
            s.push('\n');
        }
        s
    }
}

#[derive(Serialize)]
struct Document<'a> {
    columns: &'a [String],
    data: Data<'a>,
    stats: &'a RunStats,
    #[serde(flatten)]
    extra: serde_json::Map<String, serde_json::Value>,
}

/// The columns of a run as a map from name to series.
struct Data<'a>(&'a RunResult);

impl Serialize for Data<'_> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let r = self.0;
        let mut map = s.serialize_map(Some(r.columns.len()))?;
        for (k, name) in r.columns.iter().enumerate() {
            let series: Vec<f64> = r.rows.iter().map(|row| row[k]).collect();
            map.serialize_entry(name, &series)?;
        }
        map.end()
    }
}

/// JSON on one line with a space after each `,` and `:` (`{"a": [1, 2]}`): readable, and what
/// the writer has always produced.
struct Spaced;

impl Spaced {
    /// `, ` before every element but the first.
    fn separate<W: ?Sized + Write>(w: &mut W, first: bool) -> io::Result<()> {
        if first { Ok(()) } else { w.write_all(b", ") }
    }
}

impl serde_json::ser::Formatter for Spaced {
    fn begin_array_value<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        Self::separate(w, first)
    }

    fn begin_object_key<W: ?Sized + Write>(&mut self, w: &mut W, first: bool) -> io::Result<()> {
        Self::separate(w, first)
    }

    fn begin_object_value<W: ?Sized + Write>(&mut self, w: &mut W) -> io::Result<()> {
        w.write_all(b": ")
    }
}

/// The energy audit of a run: how far the balance drifted, against the energy in play.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyDrift {
    /// Last minus first of the balance (`total + dissipated`), J.
    pub drift: f64,
    /// The largest energy in play over the run ([`Energy::in_play`]), J.
    pub in_play: f64,
    /// The energy dissipated by damping, for a damped scene, J.
    pub dissipated: Option<f64>,
}

impl EnergyDrift {
    /// `drift / in_play`, `None` when nothing was in play.
    pub fn relative(&self) -> Option<f64> {
        (self.in_play > 0.0).then(|| self.drift / self.in_play)
    }
}

impl RunResult {
    /// The energies of every row, from the `energy.*` columns.
    pub fn energies(&self) -> Option<Vec<Energy>> {
        let col = |name: &str| self.columns.iter().position(|c| c.strip_prefix("energy.") == Some(name));
        let (k, s, p, w, t) =
            (col("kinetic")?, col("strain")?, col("potential")?, col("input_work")?, col("total")?);
        let d = col(DAMPING_COLUMN);
        let energy = |r: &Vec<f64>| Energy {
            kinetic: r[k],
            strain: r[s],
            potential: r[p],
            input_work: r[w],
            dissipated: d.map_or(0.0, |d| r[d]),
            total: r[t],
        };
        Some(self.rows.iter().map(energy).collect())
    }

    /// The drift of the energy balance over the run, against the energy in play.
    pub fn energy_drift(&self) -> Option<EnergyDrift> {
        let energies = self.energies()?;
        let (first, last) = (energies.first()?, energies.last()?);
        let in_play = energies.iter().map(|e| e.in_play(first)).fold(0.0, f64::max);
        let damped = self.columns.iter().any(|c| c.strip_prefix("energy.") == Some(DAMPING_COLUMN));
        Some(EnergyDrift {
            drift: last.balance() - first.balance(),
            in_play,
            dissipated: damped.then_some(last.dissipated),
        })
    }
}

/// A run that stopped early, with everything computed before.
#[derive(Debug, Clone)]
pub struct RunFailure {
    /// Why.
    pub error: SimError,
    /// The rows up to the last converged step.
    pub partial: RunResult,
}

impl std::fmt::Display for RunFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} ({} steps completed)", self.error, self.partial.rows.len().saturating_sub(1))
    }
}

impl std::error::Error for RunFailure {}
