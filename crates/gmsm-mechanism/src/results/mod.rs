//! What every analysis returns, and how it is written: this module owns every output format.
//!
//! | result | file |
//! |---|---|
//! | a run: time series, statistics, a stopped run's partial result, the energy audit | `run.rs` |
//! | a static solve: outputs, shapes and section forces, reactions | `statics.rs` |
//! | natural modes and their shapes | `modes.rs` |
//! | an equilibrium path and its points | `path.rs` |
//! | a run's error estimate | `estimate.rs` |
//! | what a run to a tolerance reports | `tolerance.rs` |
//! | a work-precision report | `precision.rs` |
//! | how every CSV writes a number | `csv.rs` |
//! | which files a result goes to, by the output path's extension | `files.rs` |
//! | an output written whole or not at all, streamed while a run goes | `output.rs` |
//! | a design study's row of metrics for a case | `metrics.rs` |
//! | a design study's table (`gmsm sweep`) and its CSV | `sweep.rs` |
//!
//! The computations that make them live elsewhere (`statics`, `stepping`, `modes`, `path`,
//! `accuracy`); a result type here knows how it is written, and nothing about how it was made.

mod csv;
mod estimate;
mod files;
mod metrics;
mod modes;
mod output;
mod path;
mod precision;
mod run;
mod statics;
mod sweep;
mod tolerance;

pub use self::csv::csv_number;
pub use self::estimate::{ColumnError, ErrorEstimate, SpaceCompanion};
pub use self::files::{
    RunOutput, Shaped, ShapedOutput, run_text, write_csv, write_modes, write_path, write_run, write_static,
    write_text,
};
pub use self::metrics::{run_metrics, static_metrics};
pub use self::modes::{Mode, ModeKind, ModeShape, ModesResult};
pub use self::output::{Committed, OutputError, OutputFile, remove_empty_temporaries, write_atomically};
pub use self::path::{PathPoint, PathResult, PointKind};
pub use self::precision::{PrecisionPoint, PrecisionReport};
pub use self::run::{ContactEvent, ContactEventKind, EnergyDrift, RunFailure, RunResult, RunStats};
pub use self::statics::{ContactState, LinkShape, ObstacleView, Reaction, StaticResult, StopState};
pub use self::sweep::{SweepRow, sweep_csv};
pub use self::tolerance::{Attempt, ToleranceReport};
