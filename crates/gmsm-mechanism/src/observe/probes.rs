//! Probe values: positions, angles, displacements, forces and moments at points of links.

use nalgebra::{UnitComplex, Vector2};

use super::configuration::Configuration;
use crate::link::{DPSI, E, H, NU, PSI, X, Y};
use crate::model::{FrameTurn, Model, Quantity};

/// The value of every probe quantity at time `t`, in the order of
/// [`probe_columns`](super::probe_columns).
pub fn probe_values(model: &Model, config: &impl Configuration, t: f64) -> Vec<f64> {
    let mut out = Vec::new();
    for p in &model.probes {
        let q = config.profile(p.point.link).interpolate(p.point.u, config.grid_steps());
        let spec = &model.links[p.point.link];
        // The hub's frame: about its ground point, turned since t = 0 by its input angle or with
        // its link.
        let local = || {
            let Some(f) = p.frame else { return Vector2::new(q[X], q[Y]) };
            let turned = match f.turn {
                FrameTurn::Input(i) => model.inputs[i].value(t) - model.inputs[i].value(0.0),
                FrameTurn::End { link, at_end, psi0 } => config.profile(link).end(at_end)[PSI] - psi0,
            };
            UnitComplex::new(turned)
                .inverse_transform_vector(&Vector2::new(q[X] - f.origin.x, q[Y] - f.origin.y))
        };
        for &quantity in &p.quantities {
            out.push(match quantity {
                Quantity::X => q[X],
                Quantity::Y => q[Y],
                Quantity::Psi => q[PSI],
                Quantity::Dx => q[X] - spec.position(p.point.u).x,
                Quantity::Dy => q[Y] - spec.position(p.point.u).y,
                Quantity::XLocal => local().x,
                Quantity::YLocal => local().y,
                Quantity::E => q[E],
                Quantity::H => q[H],
                Quantity::Nu => q[NU],
                Quantity::Moment => spec.props.moment_factor() * q[DPSI],
                Quantity::Axial => spec.props.section_forces(&q)[0],
                Quantity::Shear => spec.props.section_forces(&q)[1],
                Quantity::Stress | Quantity::StressLeft | Quantity::StressRight => {
                    let [n, _, m] = spec.props.section_forces(&q);
                    let f =
                        spec.props.fibre_at(p.point.u).expect("stress probes are checked to have a fibre");
                    let (axial, bending) = (n / f.area, m * f.distance / f.inertia);
                    match quantity {
                        Quantity::StressLeft => axial - bending,
                        Quantity::StressRight => axial + bending,
                        _ => axial.abs() + bending.abs(),
                    }
                }
                Quantity::Deflection => {
                    let profile = config.profile(p.point.link);
                    let a = profile.end(false);
                    let from_start = Vector2::new(q[X] - a[X], q[Y] - a[Y]);
                    let deflection = deflection_line(profile, spec.props.length).perp(&from_start);
                    // A curved link's unstressed rise above its chord is shape, not deflection.
                    if spec.props.curvature.is_straight() {
                        deflection
                    } else {
                        deflection - unstressed_rise(spec, p.point.u)
                    }
                }
            });
        }
    }
    out
}

/// Below this many link lengths apart, a link's ends no longer define the `deflection` probe's
/// line alone ([`deflection_line`]); below a tenth of it not at all.
const CHORD_DEFINES_LINE: f64 = 0.1;

/// The unit direction of the line through a link's start that `deflection` measures from: the
/// chord from its start to its end, turned end for end where it points against the link's mean
/// tangent `t̄ = (cos ψ̄, sin ψ̄)`, `ψ̄ = ∫ψ du` (a link curled past a half turn keeps its left
/// side), and blended into `t̄` as the ends come within [`CHORD_DEFINES_LINE`] of a length of
/// each other (where they meet the chord has no direction; the mean tangent always has one).
fn deflection_line(profile: &crate::grid::LinkProfile, length: f64) -> Vector2<f64> {
    let (a, b) = (profile.end(false), profile.end(true));
    let chord = Vector2::new(b[X] - a[X], b[Y] - a[Y]);
    let psi = profile.column(PSI);
    let mean = crate::grid::simpson(psi.len(), &|k| psi[k]);
    let tangent = Vector2::new(mean.cos(), mean.sin());
    let along = if chord.dot(&tangent) < 0.0 { -chord } else { chord };
    let apart = chord.norm() / length;
    let full = CHORD_DEFINES_LINE;
    if apart >= full {
        return along / chord.norm();
    }
    let w = ((apart - 0.1 * full) / (0.9 * full)).clamp(0.0, 1.0);
    let w = w * w * (3.0 - 2.0 * w);
    let blended = w * along / chord.norm().max(f64::MIN_POSITIVE) + (1.0 - w) * tangent;
    blended / blended.norm().max(f64::MIN_POSITIVE)
}

/// How far `u` of `spec`'s unstressed shape lies off the line through its ends (left positive).
fn unstressed_rise(spec: &crate::model::LinkSpec, u: f64) -> f64 {
    let (a, b, r) = (spec.end_position(false), spec.end_position(true), spec.position(u));
    let chord = b - a;
    chord.perp(&(r - a)) / chord.norm().max(f64::MIN_POSITIVE)
}
