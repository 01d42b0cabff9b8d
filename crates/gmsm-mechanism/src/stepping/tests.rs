//! The stepper's own decisions, checked from inside: naming too few subintervals, and a
//! refinement that keeps the grid.

use gmsm_core::Error as CoreError;

use super::*;
use crate::builtin;
use crate::error::SimError;
use crate::model::{Integrator, Subintervals};

#[test]
fn a_failure_with_fewer_subintervals_than_the_automatic_choice_says_which_to_use() {
    let mut model = builtin::load("spin_up").unwrap();
    model.analysis.integrator = Integrator::GeneralizedAlpha { rho_inf: 0.9 };
    model.analysis.dt = 1e-4;
    model.analysis.subintervals = Subintervals::Count(14); // λ = 155, λ / N = 11: kept
    let sim = Simulation::new(model).unwrap();
    assert_eq!(sim.stepper.stats.subintervals_raised_from, None);
    let source = CoreError::InvalidOption { field: "x", reason: "a stand-in failure".into() };
    let named = sim.classify_failure(SimError::StepFailed { t: 0.1, step: 1000, source });
    let SimError::TooFewSubintervals { subintervals, needed, .. } = &named else { panic!("{named}") };
    assert_eq!((*subintervals, *needed), (14, 52)); // ⌈λ / 3⌉
    assert!(named.to_string().contains("analysis.subintervals = \"auto\""), "{named}");
}

#[test]
fn refining_keeps_the_grid_and_the_run_goes_on_as_if_started_so() {
    let model = builtin::load("spin_up").unwrap();
    let mut refined = Simulation::new(model.clone()).unwrap();
    for _ in 0..10 {
        refined.step().unwrap();
    }
    let (dt, scheme) = (refined.problem.dt, refined.problem.scheme);
    assert!(refined.refine_subintervals(dt, scheme));
    // 20 x 10 RK4 steps become 40 x 5: the same grid.
    let grid = refined.state.grid;
    assert_eq!((grid.subintervals(), grid.steps_per_sub), (40, 5));
    assert_eq!(refined.state.mu.len(), 40 * model.state_dim());
    let mut from_start = model.clone();
    from_start.analysis.subintervals = Subintervals::Count(40);
    let mut direct = Simulation::new(from_start).unwrap();
    for _ in 0..10 {
        direct.step().unwrap();
    }
    for _ in 0..20 {
        refined.step().unwrap();
        direct.step().unwrap();
    }
    let (a, b) = (refined.state_at(0, 1.0), direct.state_at(0, 1.0));
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() <= 1e-9 * (1.0 + y.abs()), "{a:?} vs {b:?}");
    }
}
