//! The output columns of a run, in the one order every writer uses: `t`, the probe columns in
//! scene order, the reactions in joint order, then the energies.

use super::energy::energy_columns;
use super::shape::reaction_columns;
use crate::model::Model;

/// The probe output columns, `probe.quantity`, in scene order.
pub fn probe_columns(model: &Model) -> Vec<String> {
    model.probes.iter().flat_map(|p| p.quantities.iter().map(move |&q| p.column(q))).collect()
}

/// Every output column of a run after `t`: the probe columns, the reactions
/// ([`reaction_columns`]), then `energy.*`.
pub fn output_columns(model: &Model) -> Vec<String> {
    let mut columns = probe_columns(model);
    columns.extend(reaction_columns(model));
    columns.extend(energy_columns(model).iter().map(|e| format!("energy.{e}")));
    columns
}

/// Checks that `column` is one of [`output_columns`]; the error lists them.
pub fn check_column(model: &Model, column: &str) -> Result<(), String> {
    let columns = output_columns(model);
    if columns.iter().any(|c| c == column) {
        Ok(())
    } else {
        Err(format!("no column \"{column}\"; columns: {}", columns.join(", ")))
    }
}
