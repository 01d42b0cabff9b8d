//! `[inputs.NAME]`: the time functions that drive joints.

use std::collections::BTreeMap;

use super::check::Validator;
use super::error::SceneError;
use super::schema::InputDef;
use crate::inputs::{Expression, Input};

impl Validator<'_> {
    pub(super) fn inputs(&self, defs: &BTreeMap<String, InputDef>) -> Result<Vec<Input>, SceneError> {
        defs.keys().map(|name| self.input_def(defs, name, &mut Vec::new())).collect()
    }

    /// The input `name`; `within` lists the sums being resolved, to name a cycle.
    fn input_def<'d>(
        &self,
        defs: &'d BTreeMap<String, InputDef>,
        name: &'d str,
        within: &mut Vec<&'d str>,
    ) -> Result<Input, SceneError> {
        let t = format!("inputs.{name}");
        let start = |s: &Option<f64>| s.map_or(Ok(0.0), |v| self.finite(&t, "start", v));
        Ok(match &defs[name] {
            InputDef::Constant { value } => Input::Constant(self.finite(&t, "value", *value)?),
            InputDef::SpinUp { omega, ramp_time } => Input::SpinUp {
                omega: self.finite(&t, "omega", *omega)?,
                ramp_time: self.positive(&t, "ramp_time", *ramp_time)?,
            },
            InputDef::SinePulse { amplitude, half_period, until } => Input::SinePulse {
                amplitude: self.finite(&t, "amplitude", *amplitude)?,
                half_period: self.positive(&t, "half_period", *half_period)?,
                until: match until {
                    Some(u) => self.finite(&t, "until", *u)?,
                    None => f64::INFINITY,
                },
            },
            InputDef::Table { t: ts, value } => {
                Input::from_samples(ts, value, false).map_err(|e| self.err(&t, &e.field, e.message))?
            }
            InputDef::Spline { t: ts, value } => {
                Input::from_samples(ts, value, true).map_err(|e| self.err(&t, &e.field, e.message))?
            }
            InputDef::Ramp { rate, start: s } => {
                Input::Ramp { rate: self.finite(&t, "rate", *rate)?, start: start(s)? }
            }
            InputDef::Cycloidal { amplitude, duration, start: s } => Input::Cycloidal {
                amplitude: self.finite(&t, "amplitude", *amplitude)?,
                duration: self.positive(&t, "duration", *duration)?,
                start: start(s)?,
            },
            InputDef::Expression { value } => {
                Input::Expression(Expression::parse(value).map_err(|e| self.err(&t, "value", e))?)
            }
            InputDef::Sum { of } => {
                if of.is_empty() {
                    return Err(self.err(&t, "of", "names no input to add"));
                }
                within.push(name);
                let mut parts = Vec::with_capacity(of.len());
                for part in of {
                    let Some((key, _)) = defs.get_key_value(part.as_str()) else {
                        let known: Vec<&str> = defs.keys().map(String::as_str).collect();
                        return Err(self.err(
                            &t,
                            "of",
                            format!("no input \"{part}\" (inputs: {})", known.join(", ")),
                        ));
                    };
                    if within.contains(&key.as_str()) {
                        return Err(self.err(
                            &t,
                            "of",
                            format!("\"{part}\" sums itself: {} -> {part}", within.join(" -> ")),
                        ));
                    }
                    parts.push(self.input_def(defs, key, within)?);
                }
                within.pop();
                Input::Sum(parts)
            }
        })
    }
}
