//! Values that are valid but implausible in SI units, nearly always unit mistakes: a link of
//! 500 m (meant mm), `angle = 90` (meant degrees), E of 70 (meant GPa). They are warnings, not
//! errors: each names the table and field and says what was likely meant. A scene in numbers
//! without units (`[scene] units = "none"`) skips the SI scales.
//!
//! The bounds hold every real solid and planar mechanism, from foams and gels to tungsten, from a
//! micro-flexure to a crane boom, and no shipped or documented scene crosses them.

use std::f64::consts::TAU;

use super::check::Validator;
use super::schema::{LinkDef, MaterialDef, SceneFile, Units};
use crate::model::{LinkSpec, Model};

/// Link lengths, m: 10 µm to 100 m.
const LENGTH: (f64, f64) = (1e-5, 100.0);
/// Young's moduli, Pa: soft gels (1 kPa) to diamond (1.2 TPa).
const MODULUS: (f64, f64) = (1e3, 1.5e12);
/// Densities, kg/m³: foams (10) to osmium (22 600).
const DENSITY: (f64, f64) = (10.0, 25_000.0);
/// Gravity, m/s²: the Moon's 1.6 to a few g of a centrifuge rig.
const GRAVITY: (f64, f64) = (0.1, 100.0);

/// A warning of `table`'s `field`, as a scene's warnings are written.
fn warning(table: &str, field: &str, message: String) -> String {
    format!("[{table}] {field}: {message}")
}

impl Validator<'_> {
    /// The warnings of a scene that validated into `model`.
    pub(super) fn warnings(&self, raw: &SceneFile, model: &Model) -> Vec<String> {
        let si = raw.scene.units == Units::Si;
        let mut out = self.warnings_in(raw, model, si);
        // The last scale warning says how to skip them all, for numbers without units on purpose.
        let kept = if si { self.warnings_in(raw, model, false) } else { out.clone() };
        if let Some(w) = out.iter_mut().rev().find(|w| !kept.contains(w)) {
            w.push_str(
                " (numbers without units on purpose? `units = \"none\"` in [scene] skips these checks)",
            );
        }
        out
    }

    /// The warnings with the SI scale checks (`si`) or without.
    fn warnings_in(&self, raw: &SceneFile, model: &Model, si: bool) -> Vec<String> {
        let mut out = Vec::new();
        // Numbers without units have no SI scale to check; angles and slenderness still apply.
        for (i, (l, spec)) in raw.links.iter().zip(&model.links).enumerate() {
            link_warnings(&mut out, raw, i, l, spec, si);
        }
        if si {
            for (name, m) in &raw.materials {
                material_warnings(&mut out, name, m);
            }
        }
        let g = model.analysis.gravity;
        let magnitude = g[0].hypot(g[1]);
        if si && magnitude > 0.0 && !(GRAVITY.0..=GRAVITY.1).contains(&magnitude) {
            out.push(warning(
                "analysis",
                "gravity",
                format!(
                    "|g| = {magnitude} m/s² is outside {}..{} m/s²: gravity is in m/s² (9.81)",
                    GRAVITY.0, GRAVITY.1
                ),
            ));
        }
        out
    }
}

/// A link's warnings: a length in other units, an angle in degrees, a section too thick to be
/// slender.
fn link_warnings(out: &mut Vec<String>, raw: &SceneFile, i: usize, l: &LinkDef, spec: &LinkSpec, si: bool) {
    let t = format!("links[{i}] \"{}\"", l.name);
    if si && !(LENGTH.0..=LENGTH.1).contains(&l.length) {
        let meant = if l.length > LENGTH.1 { "a length in mm given as m?" } else { "a length in µm?" };
        out.push(warning(
            &t,
            "length",
            format!("{} m is outside {:e}..{} m: {meant} Lengths are in m", l.length, LENGTH.0, LENGTH.1),
        ));
    }
    if let Some(a) = l.angle.filter(|a| a.abs() > TAU) {
        out.push(warning(
            &t,
            "angle",
            format!("{a} rad is more than a turn: meant degrees? write angle_deg = {a}"),
        ));
    }
    // A rigid link need not be slender.
    let section = l.section.as_ref().filter(|_| !l.rigid);
    let thickness = section.and_then(|s| raw.sections.get(s)).and_then(|s| s.rectangle.as_ref()).map(|r| r.t);
    if let Some(th) = thickness.filter(|&th| th > 0.1 * spec.props.length) {
        let message = format!(
            "section \"{}\" is {th} m thick in the plane, over a tenth of the link's {} m: not a slender \
             beam (a thickness in mm given as m?)",
            l.section.as_deref().unwrap_or_default(),
            spec.props.length
        );
        out.push(warning(&t, "section", message));
    }
}

/// A material's warnings: a modulus or a density in other units.
fn material_warnings(out: &mut Vec<String>, name: &str, m: &MaterialDef) {
    let t = format!("materials.{name}");
    if !(MODULUS.0..=MODULUS.1).contains(&m.E) {
        let meant =
            if m.E < MODULUS.0 { "a modulus in MPa or GPa given as Pa?" } else { "a modulus in kPa or MPa?" };
        out.push(warning(
            &t,
            "E",
            format!(
                "{:e} Pa is outside what solids have ({:e}..{:e} Pa): {meant} E is in Pa (aluminium 70e9)",
                m.E, MODULUS.0, MODULUS.1
            ),
        ));
    }
    if !(DENSITY.0..=DENSITY.1).contains(&m.rho) {
        let meant = if m.rho < DENSITY.0 { "a density in g/cm³?" } else { "a density in g/m³?" };
        out.push(warning(
            &t,
            "rho",
            format!(
                "{} kg/m³ is outside what solids have ({}..{} kg/m³): {meant} rho is in kg/m³ (aluminium 2700)",
                m.rho, DENSITY.0, DENSITY.1
            ),
        ));
    }
}
