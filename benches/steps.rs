//! The pieces of a time step and whole runs at the paper's settings (N = 20, d = dt = 0.005):
//! one RK4 subinterval march of a dynamic link, one shooting residual of the slider crank's
//! time step, one Newmark step, and whole runs of the slider crank (3 s) and spin-up Case 1
//! (15 s), each also with its error estimate and at the steps a tolerance of 1e-4 on its first
//! probe column picks (issue 15). Targets (issue 5, single-threaded on this 2-core machine):
//! slider crank < 0.15 s, spin-up < 0.5 s; the estimate at most 25 % more wall time.
//!
//! `GMSM_BENCH_QUICK=1 cargo bench --bench steps` runs shortened runs (0.3 s / 1.5 s simulated).

use criterion::{Criterion, criterion_group, criterion_main};
use gmsm_core::{MultipleShooting, NonlinearProblem, Rk4Workspace, ShootingOptions, Span, rk4_march};
use gmsm_mechanism::accuracy::{run_to_tolerance, run_with_error_estimate};
use gmsm_mechanism::builtin;
use gmsm_mechanism::integrator::{Field, Scheme};
use gmsm_mechanism::joints::JointSet;
use gmsm_mechanism::link::{LinkSystem, PSI, X, Y, build_link};
use gmsm_mechanism::model::{Model, Tolerance};
use gmsm_mechanism::observe::probe_columns;
use gmsm_mechanism::stepping::Simulation;
use std::hint::black_box;

/// The slider crank's links as dynamic ODEs with the history of a mechanism at rest (N = 20,
/// 10 RK4 steps each).
fn resting_links(model: &Model) -> Vec<Box<dyn LinkSystem>> {
    let coefficients = Scheme::of(model.analysis.integrator).at(model.analysis.dt);
    let points = 2 * 10 * 20 + 1;
    model
        .links
        .iter()
        .map(|spec| {
            let mut link = build_link(spec.props.clone(), true);
            let mut q = vec![0.0; spec.props.dim()];
            let mut column = |c: usize| {
                let u = |k: usize| k as f64 / (points - 1) as f64;
                Field::at_rest(
                    (0..points)
                        .map(|k| {
                            spec.initial_state(u(k), &mut q);
                            q[c]
                        })
                        .collect(),
                )
            };
            let (x, y, psi) = (column(X), column(Y), column(PSI));
            link.load_history(&coefficients, &x, &y, &psi);
            link
        })
        .collect()
}

fn pieces(c: &mut Criterion) {
    let model = builtin::load("slider_crank").unwrap();
    let links = resting_links(&model);
    let mut ws = Rk4Workspace::new();
    let mut q0 = vec![0.0; 6];
    model.links[1].initial_state(0.0, &mut q0);
    c.bench_function("rk4_subinterval_dynamic_link", |b| {
        b.iter(|| {
            let mut q = q0.clone();
            rk4_march(&links[1], Span::new(0.0, 0.05, 0.005), &mut q, &mut ws).unwrap();
            black_box(q)
        })
    });

    let joints = JointSet::of(&model);
    let options = ShootingOptions { subintervals: 20, max_step: 0.005 };
    let mut problem = MultipleShooting::new(&links, &joints, options).unwrap();
    let offsets = model.offsets();
    let x = problem.guess_from(|u, q| {
        for (i, l) in model.links.iter().enumerate() {
            l.initial_state(u, &mut q[offsets[i]..offsets[i + 1]]);
        }
    });
    let mut r = vec![0.0; x.len()];
    c.bench_function("shooting_residual_slider_crank", |b| {
        b.iter(|| {
            problem.residual(&x, &mut r).unwrap();
            black_box(r[0])
        })
    });

    // Steps of the 3 s scene, restarted at its end (one restart per 600 steps is in the timing).
    let fresh = || Simulation::new(builtin::load("slider_crank").unwrap()).unwrap();
    let mut sim = fresh();
    c.bench_function("newmark_step_slider_crank", |b| {
        b.iter(|| {
            if sim.t() >= 3.0 {
                sim = fresh();
            }
            black_box(sim.step().unwrap())
        })
    });
}

fn runs(c: &mut Criterion) {
    let quick = std::env::var("GMSM_BENCH_QUICK").is_ok();
    let mut group = c.benchmark_group("runs");
    group.sample_size(10);
    // The four-bar has no run to a tolerance here: 1e-4 on it takes seconds a run.
    for (name, t_end, to_tolerance) in [
        ("slider_crank", if quick { 0.3 } else { 3.0 }, true),
        ("spin_up", if quick { 1.5 } else { 15.0 }, true),
        ("four_bar", if quick { 0.2 } else { 2.0 }, false),
    ] {
        let model = builtin::load(name).unwrap();
        group.bench_function(format!("{name}_{t_end}s"), |b| {
            b.iter(|| {
                let mut sim = Simulation::new(model.clone()).unwrap();
                black_box(sim.run(Some(t_end)).unwrap().rows.len())
            })
        });
        group.bench_function(format!("{name}_{t_end}s_with_estimate"), |b| {
            b.iter(|| {
                let mut sim = Simulation::new(model.clone()).unwrap();
                black_box(run_with_error_estimate(&mut sim, Some(t_end), |_, _| {}).0.unwrap().rows.len())
            })
        });
        let mut extrapolated = model.clone();
        extrapolated.analysis.extrapolate = gmsm_mechanism::model::Extrapolation::TimeAndSpace;
        group.bench_function(format!("{name}_{t_end}s_extrapolated"), |b| {
            b.iter(|| {
                let mut sim = Simulation::new(extrapolated.clone()).unwrap();
                black_box(run_with_error_estimate(&mut sim, Some(t_end), |_, _| {}).0.unwrap().rows.len())
            })
        });
        if !to_tolerance {
            continue;
        }
        let mut targeted = model.clone();
        targeted.analysis.t_end = t_end;
        let tolerance = Tolerance { value: 1e-4, columns: vec![probe_columns(&model)[0].clone()] };
        group.bench_function(format!("{name}_{t_end}s_to_tolerance_1e-4"), |b| {
            b.iter(|| {
                let mut sim = Simulation::new(targeted.clone()).unwrap();
                black_box(run_to_tolerance(&mut sim, &tolerance, None, |_, _| {}).outcome.unwrap().rows.len())
            })
        });
    }
    group.finish();
}

criterion_group!(benches, pieces, runs);
criterion_main!(benches);
