//! # gmsm-mechanism: planar elastic links, joints and scenes
//!
//! The beam model of Lan, Lee & Liou (2009) on top of [`gmsm_core`]. This first version ships
//! the validation problems the core is tested on:
//!
//! - [`reference`]: closed forms (Timoshenko cantilever, Bisshopp–Drucker elastica, elliptic
//!   integrals);
//! - [`samples`]: those problems written as [`gmsm_core::OdeSystem`]s with their boundary
//!   conditions.
//!
//! The geometrically exact link (paper Eq. 8), the joint library, TOML scenes and Newmark time
//! stepping follow.

pub mod accuracy;
pub mod builtin;
pub mod dynamics;
pub mod generate;
pub mod inputs;
pub mod joints;
pub mod link;
pub mod model;
#[cfg(feature = "progress")]
pub mod progress;
pub mod reference;
pub mod samples;
pub mod scene;
