//! # gmsm: highly elastic planar mechanisms by the generalized multiple shooting method
//!
//! The root package: the `gmsm` command line and the examples, tests and benchmarks of the
//! workspace. The library lives in two crates, re-exported here:
//!
//! - [`core`] (`gmsm-core`): ODE trait, RK4 marchers, multiple shooting, Newton on faer;
//! - [`mechanism`] (`gmsm-mechanism`): the beam model, joints, scenes and time stepping.
//!
//! What the CLI and the examples share lives here, a file each: finding a scene by path or name
//! (`scene_arg.rs`), the summaries they print (`report.rs`), the examples' run (`examples.rs`),
//! `gmsm check`'s report ([`check`]), a run's checkpoint file ([`checkpoints`]) and `gmsm sweep`'s
//! cases and rows ([`sweep`]).

pub use gmsm_core as core;
pub use gmsm_mechanism as mechanism;

pub mod check;
pub mod checkpoints;
mod examples;
mod report;
mod scene_arg;
pub mod sweep;

pub use self::examples::run_scene;
pub use self::report::{
    error_summary, modes_summary, path_summary, range, static_summary, summary, warnings,
};
pub use self::scene_arg::{load_scene_with, output_stem, scene_text};
