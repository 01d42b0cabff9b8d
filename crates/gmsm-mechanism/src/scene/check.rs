//! The checks that every table's validation uses, each producing an error located by file,
//! table and field.

use super::error::SceneError;
use super::schema::ValueDef;
use crate::model::{EndRef, LinkSpec, Load, SettingError};

/// Validates one scene; `file` names it in messages, `text` is its source (for line numbers).
pub(super) struct Validator<'a> {
    pub(super) file: &'a str,
    pub(super) text: &'a str,
}

impl Validator<'_> {
    pub(super) fn err(
        &self,
        table: impl Into<String>,
        field: &str,
        message: impl Into<String>,
    ) -> SceneError {
        SceneError::Invalid {
            file: self.file.to_string(),
            table: table.into(),
            field: field.to_string(),
            message: message.into(),
        }
    }

    /// A link, joint or probe name, which heads output columns (`NAME.quantity`) and names
    /// overrides (`links.NAME.length`): non-empty, without `.`, `,`, quotes, `#`, control
    /// characters (a newline) or spaces at its ends, so that every CSV header stays one field
    /// per column.
    pub(super) fn column_name(&self, table: &str, name: &str) -> Result<(), SceneError> {
        let bad = name.chars().find(|c| matches!(c, '.' | ',' | '"' | '\'' | '#') || c.is_control());
        if name.trim().is_empty() || name.trim() != name || bad.is_some() {
            let got = bad.map_or(String::new(), |c| format!(" (it has {c:?})"));
            return Err(self.err(
                table,
                "name",
                format!("must be non-empty, without spaces at its ends, and free of . , \" ' # and control characters{got}"),
            ));
        }
        Ok(())
    }

    /// A setting of `[analysis]` that breaks its rule.
    pub(super) fn setting(&self, e: SettingError) -> SceneError {
        SceneError::setting(self.file, e)
    }

    /// The line of byte offset `at` of the source.
    pub(super) fn line(&self, at: usize) -> usize {
        self.text.get(..at).map_or(0, |s| s.matches('\n').count()) + 1
    }

    /// Positive, finite and normal: a subnormal value (below 2.2e-308, a section's area of
    /// 1e-308 m²) has lost its digits, and what is divided by it overflows (a stress of inf).
    pub(super) fn positive(&self, table: &str, field: &str, v: f64) -> Result<f64, SceneError> {
        if v.is_normal() && v > 0.0 {
            Ok(v)
        } else if v > 0.0 && v.is_finite() {
            Err(self.err(table, field, format!("must be at least {:e}, got {v:e}", f64::MIN_POSITIVE)))
        } else {
            Err(self.err(table, field, format!("must be positive and finite, got {v}")))
        }
    }

    pub(super) fn finite(&self, table: &str, field: &str, v: f64) -> Result<f64, SceneError> {
        if v.is_finite() { Ok(v) } else { Err(self.err(table, field, format!("must be finite, got {v}"))) }
    }

    /// Finite and at most `limit` in magnitude: inputs far beyond any mechanism (an angle of
    /// 1e308 rad, a link at 1e300 m) lose every digit the time stepping needs and end in NaN.
    pub(super) fn bounded(
        &self,
        table: &str,
        field: &str,
        v: f64,
        limit: f64,
        unit: &str,
    ) -> Result<f64, SceneError> {
        let v = self.finite(table, field, v)?;
        if v.abs() <= limit {
            Ok(v)
        } else {
            Err(self.err(table, field, format!("must lie within ±{limit:e} {unit}, got {v:e}")))
        }
    }

    /// A point `[x, y]` with finite coordinates.
    pub(super) fn point(
        &self,
        table: &str,
        field: &str,
        p: [f64; 2],
    ) -> Result<nalgebra::Point2<f64>, SceneError> {
        let x = self.finite(table, &format!("{field}[0]"), p[0])?;
        let y = self.finite(table, &format!("{field}[1]"), p[1])?;
        Ok(nalgebra::Point2::new(x, y))
    }

    /// A link end written `LINK.start` or `LINK.end`.
    pub(super) fn end_ref(
        &self,
        table: &str,
        field: &str,
        s: &str,
        links: &[LinkSpec],
    ) -> Result<EndRef, SceneError> {
        let (name, which) = s.rsplit_once('.').ok_or_else(|| {
            self.err(table, field, format!("\"{s}\" is not a link end: write \"LINK.start\" or \"LINK.end\""))
        })?;
        let link = links
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| self.err(table, field, format!("unknown link \"{name}\" in \"{s}\"")))?;
        let at_end = match which {
            "start" => false,
            "end" => true,
            _ => {
                return Err(self.err(table, field, format!("\"{s}\": the end must be \"start\" or \"end\"")));
            }
        };
        Ok(EndRef { link, at_end })
    }

    /// A number or a named input.
    pub(super) fn value(
        &self,
        table: &str,
        field: &str,
        v: &ValueDef,
        inputs: &[String],
    ) -> Result<Load, SceneError> {
        match v {
            ValueDef::Number(x) => Ok(Load::Constant(self.finite(table, field, *x)?)),
            ValueDef::Input(name) => self.input(table, field, name, inputs).map(Load::Input),
        }
    }

    /// The index of the input named `name`.
    pub(super) fn input(
        &self,
        table: &str,
        field: &str,
        name: &str,
        inputs: &[String],
    ) -> Result<usize, SceneError> {
        inputs.iter().position(|n| n == name).ok_or_else(|| {
            self.err(table, field, format!("unknown input \"{name}\" (define [inputs.{name}])"))
        })
    }
}
