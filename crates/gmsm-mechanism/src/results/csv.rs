//! How every CSV of gmsm writes a number.

use std::fmt::Write;

/// A number as every CSV of gmsm writes it: 13 significant digits.
pub fn csv_number(v: f64) -> String {
    let mut s = String::new();
    push_csv_number(&mut s, v);
    s
}

/// Appends [`csv_number`]'s text of `v` to `out`, without a string of its own: a run writes a
/// row per step, so a cell allocates nothing.
pub fn push_csv_number(out: &mut String, v: f64) {
    // Writing to a String cannot fail.
    let _ = write!(out, "{v:.12e}");
}

/// Appends the CSV line of `row` (its cells joined by commas, then a newline) to `out`.
pub fn push_csv_row(out: &mut String, row: &[f64]) {
    for (k, v) in row.iter().enumerate() {
        if k > 0 {
            out.push(',');
        }
        push_csv_number(out, *v);
    }
    out.push('\n');
}
