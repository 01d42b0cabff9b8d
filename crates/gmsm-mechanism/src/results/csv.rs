//! How every CSV of gmsm writes a number.

/// A number as every CSV of gmsm writes it: 13 significant digits.
pub fn csv_number(v: f64) -> String {
    format!("{v:.12e}")
}
