//! Every link variant's analytic Jacobian against finite differences, its `rhs_and_jacobian`
//! and tangent products against the plain ones, and statics without inertia.

use gmsm_core::{OdeSystem, TangentProduct};

use super::*;
use crate::integrator::{Field, Scheme};
use crate::model::Integrator;
use crate::shape::Curvature;
use gmsm_core::testing::check_jacobian;

fn props(stretch: bool, rotary: bool, damping: f64, gravity: f64) -> LinkProps {
    // A rigid link for the inextensible variants with gravity, so that both kinds are checked.
    LinkProps {
        rigid: !stretch && gravity != 0.0 && damping == 0.0,
        load: [[0.0, 0.1 * gravity], [0.2 * gravity, -0.3 * gravity]],
        length: 0.4,
        ei: 30.0,
        ea: 5e6,
        rho_a: 0.2,
        rho_i: 1e-6,
        damping: [damping, 0.5 * damping],
        gravity: [0.3 * gravity, gravity],
        stretch,
        rotary_inertia: rotary,
        curvature: if stretch { Curvature::Polynomial(vec![0.5, -1.0]) } else { Curvature::Straight },
        fibre: None,
        fixed: Default::default(),
        lying: None,
        point_loads: Vec::new(),
        pressure: [0.4 * gravity, -0.2 * gravity],
        taper: (!stretch && gravity != 0.0 && damping != 0.0)
            .then_some(Taper { b: [0.02, 0.01], t: [0.002, 0.0015] }),
    }
}

#[test]
fn analytic_jacobian_matches_finite_differences_for_every_variant() {
    for stretch in [false, true] {
        for rotary in [false, true] {
            for damping in [0.0, 0.7] {
                for gravity in [0.0, -9.81] {
                    for dynamic in [false, true] {
                        let mut link = build_link(props(stretch, rotary, damping, gravity), dynamic);
                        // A history on 11 points (u = k / 10) with c_a = 4e4, c_v = 200.
                        let ramp = |a: f64| (0..11).map(|k| a + 0.1 * k as f64).collect::<Vec<_>>();
                        let field =
                            |a: f64| Field { w: ramp(a), v: ramp(3.0 * a), a: ramp(0.2), acc: ramp(-0.1) };
                        let c = Scheme::of(Integrator::Newmark { a1: 0.5, a2: 0.5 }).at(0.01);
                        link.load_history(&c, &field(1.0), &field(-2.0), &field(0.5));
                        let n = link.dim();
                        let q: Vec<f64> =
                            [0.7, -0.3, 12.0, -4.0, 0.2, 0.1, 1e-5, 2e-5].into_iter().take(n).collect();
                        let mut a = vec![0.0; n * n];
                        link.jacobian(0.3, &q, &mut a);
                        check_jacobian(&link, 0.3, &q, 1e-6).unwrap_or_else(|e| {
                            panic!("S{stretch} R{rotary} D{damping} G{gravity} Y{dynamic}: {e}")
                        });
                        let (mut dq, mut dq2, mut a2) = (vec![0.0; n], vec![0.0; n], vec![0.0; n * n]);
                        link.rhs(0.3, &q, &mut dq);
                        link.rhs_and_jacobian(0.3, &q, &mut dq2, &mut a2);
                        assert_eq!((&dq, &a), (&dq2, &a2), "rhs_and_jacobian must equal rhs + jacobian");
                        let phi: Vec<f64> = (0..n * n).map(|k| ((k * 7919) % 23) as f64 - 11.0).collect();
                        let (mut dq3, mut tangent, mut scratch) =
                            (vec![0.0; n], vec![0.0; n * n], vec![0.0; n * n]);
                        let product = TangentProduct { phi: &phi, out: &mut tangent, scratch: &mut scratch };
                        link.rhs_and_tangent(0.3, &q, &mut dq3, product);
                        assert_eq!(dq3, dq, "rhs_and_tangent's rhs");
                        for i in 0..n {
                            for j in 0..n {
                                let dense: f64 = (0..n).map(|k| a[i * n + k] * phi[k * n + j]).sum();
                                let t = tangent[i * n + j];
                                assert!((t - dense).abs() <= 1e-12 * (1.0 + dense.abs()), "J·Φ[{i},{j}]");
                            }
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn statics_ignores_inertia_and_history() {
    let link = build_link(props(false, true, 0.7, 0.0), false);
    assert!(link.inertia().is_none());
    let mut dq = [0.0; 6];
    link.rhs(0.5, &[0.0, 0.0, 1.0, 2.0, 0.0, 0.0], &mut dq);
    assert_eq!((dq[H], dq[NU]), (0.0, 0.0));
}
