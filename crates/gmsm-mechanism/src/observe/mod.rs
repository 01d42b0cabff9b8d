//! What a run or a solve reports, as functions of (model, configuration, t): probe values,
//! energies and the input work, the output columns, and the recorder that collects rows.
//! Statics, time stepping and the Python bindings call the same functions.
//!
//! | piece | file |
//! |---|---|
//! | what the observables read of a configuration | `configuration.rs` |
//! | output column names and their order | `columns.rs` |
//! | probe values | `probes.rs` |
//! | energies, input work | `energy.rs` |
//! | rows of a run | `recorder.rs` |
//! | deformed shapes and reactions (statics) | `shape.rs` |

mod columns;
mod configuration;
pub mod energy;
mod probes;
mod recorder;
mod shape;

pub use self::columns::{check_column, output_columns, probe_columns};
pub use self::configuration::{Configuration, LinkVelocity};
pub use self::energy::{
    DAMPING_COLUMN, Energy, EnergyColumns, IMPACTS_COLUMN, damping_power, energy, energy_columns,
    generalized_loads,
};
pub use self::probes::probe_values;
pub use self::recorder::Recorder;
pub use self::shape::{link_shapes, reaction_columns, reaction_values, reactions};
