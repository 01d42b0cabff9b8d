//! # gmsm: highly elastic planar mechanisms by the generalized multiple shooting method
//!
//! The root package: the `gmsm` command line and the examples, tests and benchmarks of the
//! workspace. The library lives in two crates, re-exported here:
//!
//! - [`core`] (`gmsm-core`): ODE trait, RK4 marchers, multiple shooting, Newton on faer;
//! - [`mechanism`] (`gmsm-mechanism`): the beam model, joints, scenes and reference solutions.

pub use gmsm_core as core;
pub use gmsm_mechanism as mechanism;
