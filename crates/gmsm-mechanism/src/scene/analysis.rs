//! `[analysis]`: every setting by its rule in [`crate::model::rules`], defaults from the same
//! place.

use super::check::Validator;
use super::error::SceneError;
use super::schema::{AnalysisDef, ExtrapolateDef, IntegratorDef, SubintervalsDef};
use crate::model::{
    Analysis, DEFAULT_ENERGY_GUARD, DEFAULT_INTEGRATOR, DEFAULT_NEWMARK, DEFAULT_RHO_INF, DEFAULT_STABILITY,
    DEFAULT_STATIC_SUBINTERVALS, DEFAULT_STEP, DEFAULT_STEP_CUTS, Extrapolation, Model, SpaceMarch,
    Subintervals, Tolerance, rules,
};
use crate::observe::probe_columns;

impl Validator<'_> {
    pub(super) fn analysis(&self, a: &AnalysisDef) -> Result<Analysis, SceneError> {
        let t = "analysis";
        let dynamic = match a.kind.as_deref().unwrap_or("dynamic") {
            "dynamic" => true,
            "static" => false,
            other => {
                return Err(self.err(
                    t,
                    "kind",
                    format!("must be \"static\" or \"dynamic\", got \"{other}\""),
                ));
            }
        };
        let required = |field: &str| self.err(t, field, "is required for a dynamic analysis");
        let t_end = match a.t_end {
            Some(v) => rules::t_end(v).map_err(|e| self.setting(e))?,
            None if dynamic => return Err(required("t_end")),
            None => 0.0,
        };
        let dt = match a.dt {
            Some(v) => rules::dt(v).map_err(|e| self.setting(e))?,
            None if dynamic => return Err(required("dt")),
            None => 0.0,
        };
        let integrator = match &a.integrator {
            None => DEFAULT_INTEGRATOR,
            Some(IntegratorDef::Newmark { a1, a2 }) => {
                let (a1, a2) = (a1.unwrap_or(DEFAULT_NEWMARK.0), a2.unwrap_or(DEFAULT_NEWMARK.1));
                rules::newmark(a1, a2).map_err(|e| self.setting(e))?
            }
            Some(IntegratorDef::GeneralizedAlpha { rho_inf }) => {
                rules::generalized_alpha(rho_inf.unwrap_or(DEFAULT_RHO_INF)).map_err(|e| self.setting(e))?
            }
        };
        let subintervals = match &a.subintervals {
            None if dynamic => Subintervals::Auto,
            None => Subintervals::Count(DEFAULT_STATIC_SUBINTERVALS),
            Some(SubintervalsDef::Count(n)) => rules::subintervals(*n).map_err(|e| self.setting(e))?,
            Some(SubintervalsDef::Word(w)) => rules::subintervals_word(w).map_err(|e| self.setting(e))?,
        };
        let step = match a.step {
            Some(v) => rules::step(v).map_err(|e| self.setting(e))?,
            None => DEFAULT_STEP,
        };
        let gravity = a.gravity.map_or([0.0, 0.0], |g| g.0);
        for (k, g) in gravity.iter().enumerate() {
            self.finite(t, &format!("gravity[{k}]"), *g)?;
        }
        let step_cuts = match a.step_cuts {
            None => DEFAULT_STEP_CUTS,
            Some(n) => rules::step_cuts(n).map_err(|e| self.setting(e))?,
        };
        let energy_guard = match a.energy_guard {
            None => DEFAULT_ENERGY_GUARD,
            Some(g) => rules::energy_guard(g).map_err(|e| self.setting(e))?,
        };
        let stability = a.stability.unwrap_or(DEFAULT_STABILITY);
        let tolerance = self.tolerance(a, dynamic)?;
        let extrapolate = self.extrapolation(a.extrapolate.as_ref(), dynamic)?;
        let march = match a.march.as_deref() {
            None => SpaceMarch::default_for(dynamic),
            Some("plain") => SpaceMarch::Plain,
            Some("shifted") => SpaceMarch::shifted(),
            Some(other) => {
                return Err(self.err(
                    t,
                    "march",
                    format!("must be \"plain\" or \"shifted\", got \"{other}\""),
                ));
            }
        };
        if march != SpaceMarch::Plain && !dynamic {
            return Err(self.err(t, "march", "is for dynamic analyses (a static solve predicts no shape)"));
        }
        Ok(Analysis {
            dynamic,
            t_end,
            dt,
            integrator,
            subintervals,
            step,
            step_follows_dt: None,
            gravity,
            step_cuts,
            energy_guard,
            stability,
            tolerance,
            extrapolate,
            march,
        })
    }

    /// `tolerance` and the columns it is on (`tolerance_on`), in a dynamic analysis only.
    fn tolerance(&self, a: &AnalysisDef, dynamic: bool) -> Result<Option<Tolerance>, SceneError> {
        let t = "analysis";
        match (a.tolerance, &a.tolerance_on) {
            (None, None) => Ok(None),
            (None, Some(_)) => Err(self.err(t, "tolerance_on", "needs `tolerance`")),
            (Some(_), _) if !dynamic => {
                Err(self.err(t, "tolerance", "is for dynamic analyses (it picks dt, d and N)"))
            }
            (Some(v), on) => Ok(Some(Tolerance {
                value: rules::tolerance(v).map_err(|e| self.setting(e))?,
                columns: on.clone().unwrap_or_default(),
            })),
        }
    }

    /// `extrapolate = true | false | "space"`, in a dynamic analysis only.
    fn extrapolation(
        &self,
        given: Option<&ExtrapolateDef>,
        dynamic: bool,
    ) -> Result<Extrapolation, SceneError> {
        let t = "analysis";
        let extrapolation = match given {
            None | Some(ExtrapolateDef::Flag(false)) => Extrapolation::Off,
            Some(ExtrapolateDef::Flag(true)) => Extrapolation::TimeAndSpace,
            Some(ExtrapolateDef::Word(w)) if w == "space" => Extrapolation::Space,
            Some(ExtrapolateDef::Word(w)) => {
                let message = format!("must be true, false or \"space\", got \"{w}\"");
                return Err(self.err(t, "extrapolate", message));
            }
        };
        if extrapolation.is_on() && !dynamic {
            let message = "is for dynamic analyses (it combines time-stepped runs)";
            return Err(self.err(t, "extrapolate", message));
        }
        Ok(extrapolation)
    }

    /// `tolerance_on` names probe columns of the scene.
    pub(super) fn tolerance_columns(&self, model: &Model) -> Result<(), SceneError> {
        let Some(tolerance) = &model.analysis.tolerance else { return Ok(()) };
        let columns = probe_columns(model);
        if columns.is_empty() {
            return Err(self.err(
                "analysis",
                "tolerance",
                "needs a probe to measure the error on ([[probes]])",
            ));
        }
        for c in &tolerance.columns {
            if !columns.contains(c) {
                let msg = format!("no probe column \"{c}\"; probe columns: {}", columns.join(", "));
                return Err(self.err("analysis", "tolerance_on", msg));
            }
        }
        Ok(())
    }
}
