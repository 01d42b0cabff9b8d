//! A work-precision report ([`crate::accuracy::precision`]) and how it is written (CSV, a
//! table).

/// One setting of a work-precision sweep and what it bought.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PrecisionPoint {
    /// The knob swept: `"dt"`, `"step"` (RK4 `d`) or `"subintervals"` (`N`).
    pub knob: &'static str,
    /// Its value.
    pub value: f64,
    /// Wall time of the run, s.
    pub wall_time: f64,
    /// Largest error of the probe over the run, against the reference.
    pub max_error: f64,
    /// Error at the end.
    pub end_error: f64,
    /// Mean Newton iterations per step.
    pub mean_iterations: f64,
    /// Why the run failed, if it did (then the errors are NaN).
    pub failure: Option<String>,
}

impl PrecisionPoint {
    /// A setting whose run failed with `failure`: its figures NaN.
    pub(crate) fn failed(knob: &'static str, value: f64, failure: String) -> Self {
        Self {
            knob,
            value,
            wall_time: f64::NAN,
            max_error: f64::NAN,
            end_error: f64::NAN,
            mean_iterations: f64::NAN,
            failure: Some(failure),
        }
    }
}

/// A work-precision report for one probe column.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PrecisionReport {
    /// The probe column.
    pub column: String,
    /// The reference setting, in words.
    pub reference: String,
    /// Estimated error of the reference itself (against the same setting with `2 dt`, by
    /// Richardson): every reported error should be well above it.
    pub reference_error: f64,
    /// The sweep.
    pub points: Vec<PrecisionPoint>,
}

impl PrecisionReport {
    /// CSV: `knob,value,wall_time,max_error,end_error,mean_iterations,failure`.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("knob,value,wall_time,max_error,end_error,mean_iterations,failure\n");
        for p in &self.points {
            s.push_str(&format!(
                "{},{},{:.6e},{:.6e},{:.6e},{:.3},{}\n",
                p.knob,
                p.value,
                p.wall_time,
                p.max_error,
                p.end_error,
                p.mean_iterations,
                p.failure.as_deref().unwrap_or("").replace(',', ";")
            ));
        }
        s
    }

    /// A plain-text table.
    pub fn table(&self) -> String {
        let mut s = format!(
            "work-precision of {} (reference: {}, its own error ~{:.1e})\n{:<13} {:>10} {:>10} {:>11} {:>11} {:>8}\n",
            self.column,
            self.reference,
            self.reference_error,
            "knob",
            "value",
            "wall [s]",
            "max error",
            "end error",
            "Newton"
        );
        for p in &self.points {
            match &p.failure {
                None => s.push_str(&format!(
                    "{:<13} {:>10} {:>10.4} {:>11.3e} {:>11.3e} {:>8.2}\n",
                    p.knob, p.value, p.wall_time, p.max_error, p.end_error, p.mean_iterations
                )),
                Some(f) => s.push_str(&format!("{:<13} {:>10} failed: {f}\n", p.knob, p.value)),
            }
        }
        s
    }
}
