//! # gmsm-mechanism: planar elastic links, joints, scenes and time stepping
//!
//! The planar mechanism model of Lan, Lee & Liou (2009) on top of [`gmsm_core`]: every link is
//! a geometrically exact beam on arc length `u ∈ [0, 1]`, every time step a two-point boundary
//! value problem in `u` solved by multiple shooting.
//!
//! | piece | module |
//! |---|---|
//! | a validated mechanism: links, joints, probes, analysis settings with their defaults and ranges | [`model`] |
//! | TOML scenes: schema and validation per table | [`scene`] (format: `docs/scene-format.md`) |
//! | shipped scenes | [`builtin`] |
//! | the link ODE (paper Eq. 8), analytic Jacobian, its history terms | [`link`] |
//! | a link's unstressed shape: natural curvature, its geometry | [`shape`] |
//! | joint equations (paper Table 1, Eq. 9): constraints, the joint set, the joint library | [`joints`] |
//! | the `u` grid shared by statics and dynamics: link profiles, interpolation | [`grid`] |
//! | finding a static equilibrium: direct, or by ramping the loads | [`equilibrium`] |
//! | a static scene's solve and what it reports | [`statics`] |
//! | natural frequencies, mode shapes, the stability count | [`modes`] |
//! | equilibrium paths by arclength continuation, limit and bifurcation points | [`path`] |
//! | Newmark / generalized-α coefficients and fields | [`integrator`] |
//! | time stepping: run state, step, start-up, recovery, diagnostics | [`stepping`] |
//! | probes, energies, output columns, the recorder | [`observe`] |
//! | what runs return, CSV and JSON | [`results`], failures in [`error`] |
//! | error estimates and work-precision sweeps | [`accuracy`] |
//! | input time functions | [`inputs`] |
//! | closed forms and small validation problems | [`reference`](mod@reference), [`samples`] |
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
pub mod error;
pub mod generate;
pub mod grid;
pub mod inputs;
pub mod integrator;
pub mod joints;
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
