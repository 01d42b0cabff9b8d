//! # gmsm-mechanism: planar elastic links, joints, scenes and time stepping
//!
//! The planar mechanism model of Lan, Lee & Liou (2009) on top of [`gmsm_core`]: every link is
//! a geometrically exact beam on arc length `u ∈ [0, 1]`, every time step a two-point boundary
//! value problem in `u` solved by multiple shooting.
//!
//! The modules below each say in a line what they hold: a scene ([`scene`]) becomes a
//! [`model::Model`]; [`statics`], [`modes`], [`path`] and [`stepping::Simulation`] solve it;
//! [`accuracy`] says how accurate a run is; [`results`] holds what they return and writes it.
//! `docs/architecture.md` in the repository maps every job to its file.
//!
//! ```
//! use gmsm_mechanism::{builtin, stepping::Simulation};
//! let mut model = builtin::load("slider_crank")?;
//! model.analysis.t_end = 0.05;
//! let result = Simulation::new(model)?.run(None)?;
//! assert_eq!(result.rows.len(), 11); // t = 0 and ten steps
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod accuracy;
pub mod builtin;
pub mod equilibrium;
pub(crate) mod equilibrium_result;
pub mod error;
pub mod generate;
pub mod grid;
pub mod inputs;
pub mod integrator;
pub mod interrupt;
pub mod joints;
pub mod limits;
pub mod link;
pub mod model;
pub mod modes;
pub mod observe;
pub mod path;
#[cfg(feature = "progress")]
pub mod progress;
pub mod reference;
pub mod results;
pub mod samples;
pub mod scene;
pub mod shape;
pub mod statics;
pub mod stepping;
