//! `[inputs.NAME]`: the time functions that drive joints.

use std::collections::BTreeMap;

use super::check::Validator;
use super::error::SceneError;
use super::schema::InputDef;
use crate::inputs::Input;

impl Validator<'_> {
    pub(super) fn inputs(&self, defs: &BTreeMap<String, InputDef>) -> Result<Vec<Input>, SceneError> {
        defs.iter()
            .map(|(name, d)| {
                let t = format!("inputs.{name}");
                Ok(match d {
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
                        if ts.len() != value.len() || ts.is_empty() {
                            return Err(self.err(
                                &t,
                                "value",
                                format!(
                                    "needs one value per time, got {} times and {} values",
                                    ts.len(),
                                    value.len()
                                ),
                            ));
                        }
                        for (k, w) in ts.windows(2).enumerate() {
                            if w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater) {
                                return Err(self.err(
                                    &t,
                                    &format!("t[{}]", k + 1),
                                    "times must increase strictly",
                                ));
                            }
                        }
                        for (k, v) in ts.iter().chain(value).enumerate() {
                            self.finite(&t, &format!("t/value entry {k}"), *v)?;
                        }
                        Input::Table { t: ts.clone(), value: value.clone() }
                    }
                })
            })
            .collect()
    }
}
