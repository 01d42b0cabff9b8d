//! A run's result: time series with statistics, the partial result of a run that stopped, the
//! energy audit; and how it is written (CSV, JSON).

use std::io::{self, Write};

use serde::Serialize;
use serde::ser::SerializeMap;

use super::csv::push_csv_row;
use crate::error::SimError;
use crate::observe::energy::{DAMPING_COLUMN, Energy, IMPACTS_COLUMN};

/// Statistics of a run.
#[derive(Debug, Clone, Default, PartialEq, Serialize, serde::Deserialize)]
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
    /// Time steps in which a link was marched shifted (`analysis.march = "shifted"`, the
    /// default: where the integrator damps its highest modes and `λ d` is within the limit); a
    /// step taken in sub-steps (a release, a recovery) counts once, as in `steps`.
    #[serde(default)]
    pub shifted_steps: usize,
    /// Every impact on a stop or an obstacle and every one that let go, in time order.
    #[serde(default)]
    pub contact_events: Vec<ContactEvent>,
}

/// A stop or a contact that switched during a run, at the instant located in its step.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct ContactEvent {
    /// When, s.
    pub t: f64,
    /// The joint.
    pub joint: String,
    /// What happened.
    pub kind: ContactEventKind,
    /// The rate of its coordinate (the gap, the angle, the travel) before, per s (positive
    /// opening).
    pub rate_before: f64,
    /// And after.
    pub rate_after: f64,
    /// The kinetic energy the impact took, J.
    pub loss: f64,
}

/// What a stop or a contact did at a [`ContactEvent`] (`"impact"`, `"rest"`, `"release"` in
/// the outputs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContactEventKind {
    /// It closed and rebounded, Newton's law acting on the rigid-body motion.
    Impact,
    /// It closed and stays closed (a restitution of 0, or an impact too slow to rebound).
    Rest,
    /// It opened, its reaction having fallen to zero.
    Release,
}

impl RunStats {
    /// The impacts among the [`contact_events`](Self::contact_events): each closing, rebounding
    /// or resting.
    pub fn impacts(&self) -> usize {
        self.contact_events.iter().filter(|e| e.kind != ContactEventKind::Release).count()
    }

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

/// Time series of a run: one row per recorded instant (the start included).
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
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
            push_csv_row(&mut s, r);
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
    /// Last minus first of the balance (`total + dissipated + impacts`), J.
    pub drift: f64,
    /// The largest energy in play over the run ([`Energy::in_play`]), J.
    pub in_play: f64,
    /// The energy dissipated by damping, for a damped scene, J.
    pub dissipated: Option<f64>,
    /// The kinetic energy lost in impacts, for a scene with stops or contacts, J.
    pub impacts: Option<f64>,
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
        let read = Energy::reader(col)?;
        Some(self.rows.iter().map(|r| read(r)).collect())
    }

    /// The drift of the energy balance over the run, against the energy in play.
    pub fn energy_drift(&self) -> Option<EnergyDrift> {
        let energies = self.energies()?;
        let (first, last) = (energies.first()?, energies.last()?);
        let in_play = energies.iter().map(|e| e.in_play(first)).fold(0.0, f64::max);
        let has = |name: &str| self.columns.iter().any(|c| c.strip_prefix("energy.") == Some(name));
        Some(EnergyDrift {
            drift: last.balance() - first.balance(),
            in_play,
            dissipated: has(DAMPING_COLUMN).then_some(last.dissipated),
            impacts: has(IMPACTS_COLUMN).then_some(last.impacts),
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
