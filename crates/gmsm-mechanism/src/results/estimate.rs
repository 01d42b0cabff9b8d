//! A run's error estimate ([`crate::accuracy::estimate`]): per column the space and time errors
//! and the extrapolated values' own; and how it is written (the `error_estimate` of a run's
//! JSON, which Python's `res.stats["error_estimate"]` is too, and a design study's columns).

use crate::model::Extrapolation;

/// Estimated errors of one output column.
#[derive(Debug, Clone, PartialEq)]
pub struct ColumnError {
    /// The column (`probe.quantity` or `energy.*`).
    pub column: String,
    /// Space (RK4 step) error: largest over time, and at the end.
    pub space: Option<(f64, f64)>,
    /// Time-stepping error: largest over time, and at the end.
    pub time: Option<(f64, f64)>,
    /// With `analysis.extrapolate`: the error of the extrapolated values, largest over time and
    /// at the end (from a `(d, 4Δt)` run, see [`crate::accuracy::extrapolate`]).
    pub extrapolated: Option<(f64, f64)>,
}

/// Which companion run the space estimate came from ([`crate::accuracy::estimate`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SpaceCompanion {
    /// `(2d, 2Δt)` against `(d, 2Δt)`, scaled by [`SPACE_ERROR_GROWTH_AT_HALF_DT`](crate::accuracy::SPACE_ERROR_GROWTH_AT_HALF_DT).
    #[default]
    AtDoubleDt,
    /// `(2d, Δt)` against the run itself, when a `2Δt` companion stopped.
    AtDt,
}

impl SpaceCompanion {
    /// How the summary names it.
    pub fn describe(self) -> &'static str {
        match self {
            SpaceCompanion::AtDoubleDt => "2d at 2dt for space, times 4",
            SpaceCompanion::AtDt => "2d at dt for space",
        }
    }

    /// Its key in the JSON output and in Python (`"2d_2dt"`, `"2d_dt"`).
    pub fn key(self) -> &'static str {
        match self {
            SpaceCompanion::AtDoubleDt => "2d_2dt",
            SpaceCompanion::AtDt => "2d_dt",
        }
    }
}

/// The estimates of a run.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ErrorEstimate {
    /// Per column, in the run's column order (without `t`).
    pub columns: Vec<ColumnError>,
    /// Order assumed for the time integrator.
    pub time_order: u32,
    /// The companion the space part came from.
    pub space_from: SpaceCompanion,
    /// Why an estimate is missing or partial, if one is.
    pub notes: Vec<String>,
    /// When a companion failed part-way: the last time its estimate covers (space, time).
    /// Then "largest" means over `[0, that time]`, and "end" is the value there.
    pub covered_until: (Option<f64>, Option<f64>),
    /// Whether the run's values were extrapolated with the companions (`analysis.extrapolate`;
    /// when asked and not done, a note says why).
    pub extrapolated: bool,
    /// Out of which errors, when they were ([`Extrapolation::Off`] when not).
    pub extrapolation: Extrapolation,
    /// Wall time of the run with its estimate, s: from its start until the companions are
    /// done (they run beside it on other threads).
    pub wall_time: f64,
    /// The companions' own stepping times added up, s: with the run's `stats.wall_time`, what
    /// the whole costs on one core.
    pub companions_wall_time: f64,
}

impl ErrorEstimate {
    /// The estimate as a run's JSON output carries it (`error_estimate`): per column
    /// `space_max`, `space_end`, `time_max`, `time_end`, `extrapolated_max`,
    /// `extrapolated_end` (null where there is none), then
    /// `notes`, `time_order`, `space_from`, the `space_until` / `time_until` of a companion
    /// that stopped part-way, `extrapolated`, `extrapolation`, `wall_time` and
    /// `companions_wall_time`. Python's `res.stats["error_estimate"]` is this same object.
    pub fn to_json_value(&self) -> serde_json::Value {
        let columns: serde_json::Map<String, serde_json::Value> = self
            .columns
            .iter()
            .map(|c| {
                let part = |p: Option<(f64, f64)>| (p.map(|v| v.0), p.map(|v| v.1));
                let ((space_max, space_end), (time_max, time_end)) = (part(c.space), part(c.time));
                let (extrapolated_max, extrapolated_end) = part(c.extrapolated);
                let entry = serde_json::json!({
                    "space_max": space_max, "space_end": space_end,
                    "time_max": time_max, "time_end": time_end,
                    "extrapolated_max": extrapolated_max, "extrapolated_end": extrapolated_end,
                });
                (c.column.clone(), entry)
            })
            .collect();
        serde_json::json!({
            "columns": columns,
            "notes": self.notes,
            "time_order": self.time_order,
            "space_from": self.space_from.key(),
            "space_until": self.covered_until.0,
            "time_until": self.covered_until.1,
            "extrapolated": self.extrapolated,
            "extrapolation": self.extrapolation.key(),
            "wall_time": self.wall_time,
            "companions_wall_time": self.companions_wall_time,
        })
    }

    /// The estimate of one column.
    pub fn column(&self, name: &str) -> Option<&ColumnError> {
        self.columns.iter().find(|c| c.column == name)
    }

    /// A design study's error columns: `COLUMN.error`, the largest space error plus the largest
    /// time error over the run, for every probe column with an estimate (a bound by the
    /// triangle inequality: the two parts need not peak together).
    pub fn summary(&self) -> Vec<(String, f64)> {
        self.columns
            .iter()
            .filter(|c| !c.column.starts_with("energy."))
            .filter(|c| c.space.is_some() || c.time.is_some())
            .map(|c| {
                let part = |p: Option<(f64, f64)>| p.map_or(0.0, |(largest, _)| largest);
                (format!("{}.error", c.column), part(c.space) + part(c.time))
            })
            .collect()
    }
}
