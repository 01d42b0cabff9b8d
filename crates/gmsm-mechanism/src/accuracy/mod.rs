//! How accurate is a run, and what does accuracy cost: the error estimate that comes with every
//! run ([`estimate`]), values extrapolated with the estimate's runs ([`extrapolate`]), runs that pick their own steps to meet a tolerance ([`target`]), and
//! work-precision sweeps against a fine reference ([`precision`]).

pub mod estimate;
pub mod extrapolate;
pub mod precision;
pub mod target;

pub use self::estimate::{SPACE_ERROR_GROWTH_AT_HALF_DT, run_with_error_estimate, time_order};
pub use self::precision::{PrecisionError, work_precision};
pub use self::target::{AskedRun, TargetedRun, run_as_asked, run_to_tolerance};
