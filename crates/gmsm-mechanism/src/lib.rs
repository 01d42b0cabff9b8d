//! # gmsm-mechanism: planar elastic links, joints, scenes and time stepping
//!
//! The planar mechanism model of Lan, Lee & Liou (2009) on top of [`gmsm_core`]: every link is
//! a geometrically exact beam on arc length `u ∈ [0, 1]`, every time step a two-point boundary
//! value problem in `u` solved by multiple shooting.
//!
//! | piece | module |
//! |---|---|
//! | the link ODE (paper Eq. 8), analytic Jacobian | [`link`] |
//! | joint equations (paper Table 1, Eq. 9) | [`joints`], built per joint kind in [`model`] |
//! | TOML scenes and their validation | [`scene`] (format: `docs/scene-format.md`) |
//! | shipped scenes | [`builtin`] |
//! | Newmark / generalized-α coefficients | [`integrator`] |
//! | time stepping, energies, probes, statics | [`dynamics`] |
//! | results | [`results`] |
//! | error estimates and work-precision sweeps | [`accuracy`] |
//! | input time functions | [`inputs`] |
//! | closed forms and small validation problems | [`reference`](mod@reference), [`samples`] |
//!
//! ```
//! use gmsm_mechanism::{builtin, dynamics::Simulation};
//! let mut model = builtin::load("slider_crank")?;
//! model.analysis.t_end = 0.05;
//! let result = Simulation::new(model)?.run(None)?;
//! assert_eq!(result.rows.len(), 11); // t = 0 and ten steps
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod accuracy;
pub mod builtin;
pub mod dynamics;
pub mod generate;
pub mod inputs;
pub mod integrator;
pub mod joints;
pub mod link;
pub mod model;
#[cfg(feature = "progress")]
pub mod progress;
pub mod reference;
pub mod results;
pub mod samples;
pub mod scene;
