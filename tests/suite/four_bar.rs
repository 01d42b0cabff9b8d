//! Paper Example 4: the spring-steel four-bar released from an 11 cm push (generalized-α).

use crate::common;

use common::{col, run, scene};
use gmsm_mechanism::error::SimError;
use gmsm_mechanism::model::{Integrator, SpaceMarch, Subintervals};
use gmsm_mechanism::stepping::Simulation;

/// Mean period from the downward zero crossings of `v`.
fn period(t: &[f64], v: &[f64]) -> f64 {
    let crossings: Vec<f64> = (1..v.len())
        .filter(|&k| v[k - 1] > 0.0 && v[k] <= 0.0)
        .map(|k| t[k - 1] + (t[k] - t[k - 1]) * v[k - 1] / (v[k - 1] - v[k]))
        .collect();
    (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64
}

#[test]
fn released_four_bar_sways_at_the_portal_frame_period_and_loses_little_energy() {
    let model = scene("four_bar", None, None);
    let (leg, coupler) = (&model.links[0].props, &model.links[1].props);
    // Linear portal frame, fixed bases, rigid joints: k = 24 EI_c/h³ · (6ρ + 1)/(6ρ + 4),
    // ρ = (I_b/L_b)/(I_c/h); the legs move with a fixed-guided shape (13/35 of their mass).
    let (h, lb) = (leg.length, coupler.length);
    let rho = (coupler.ei / lb) / (leg.ei / h);
    let k = 24.0 * leg.ei / h.powi(3) * (6.0 * rho + 1.0) / (6.0 * rho + 4.0);
    let mass = coupler.rho_a * lb + 2.0 * 13.0 / 35.0 * leg.rho_a * h;
    let t_linear = std::f64::consts::TAU * (mass / k).sqrt();

    let r = run(model);
    let t = col(&r, "t");
    let bx = col(&r, "B.dx");
    let by = col(&r, "B.dy");
    let total = col(&r, "energy.total");
    let strain0 = col(&r, "energy.strain")[0];
    let t_sim = period(&t, &bx);
    let lost = (total[0] - total[total.len() - 1]) / strain0;
    // Bending shortens a fixed-guided leg with tip offset δ by 0.6 δ²/h.
    let shortening = 0.6 * 0.11f64.powi(2) / h;
    let dy_max = by.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    eprintln!(
        "four-bar: sway period {t_sim:.4} s (linear portal {t_linear:.4} s, {:+.2}%); max |B.dy| {dy_max:.5} m \
         (0.6 δ²/h = {shortening:.5} m); energy lost {lost:.3e} of the initial strain energy {strain0:.4} J; \
         Newton {:.2} mean / {} max; {:.2} s wall",
        100.0 * (t_sim / t_linear - 1.0),
        r.stats.mean_iterations(),
        r.stats.max_iterations,
        r.stats.wall_time
    );
    assert!((t_sim / t_linear - 1.0).abs() <= 0.05);
    assert!(dy_max > 0.5 * shortening && dy_max < 2.0 * shortening, "B.dy {dy_max}");
    assert!((0.0..3e-2).contains(&lost), "energy lost {lost:e}");

    let r2 = run(scene("four_bar", Some(0.0025), None));
    let total2 = col(&r2, "energy.total");
    let lost2 = (total2[0] - total2[total2.len() - 1]) / strain0;
    eprintln!("four-bar dt = 0.0025: energy lost {lost2:.3e} (ratio {:.2})", lost / lost2);
    assert!((2.5..=8.0).contains(&(lost / lost2)), "ratio {}", lost / lost2);
}

#[test]
fn undamped_newmark_on_the_four_bar_runs_or_names_the_instability() {
    let mut model = scene("four_bar", None, None);
    model.analysis.integrator = Integrator::Newmark { a1: 0.5, a2: 0.5 };
    let mut sim = Simulation::new(model).unwrap();
    match sim.run(None) {
        Ok(r) => eprintln!("undamped Newmark ran to {} s", col(&r, "t").last().unwrap()),
        Err(f) => {
            eprintln!("undamped Newmark: {}", f.error);
            assert!(
                matches!(f.error, SimError::Instability { .. } | SimError::EnergyGrowth { .. }),
                "{}",
                f.error
            );
            assert!(f.partial.rows.len() > 10, "the steps before the failure are kept");
            assert!(f.error.to_string().contains("generalized_alpha"));
        }
    }
}

/// At dt = 6.25e-4 with N automatic (12, when it was `⌈λ/2⌉`) and d = 0.0025 the first release
/// sub-step (dt/32) did not converge on 12 subintervals while the start-up ran on the scene's
/// RK4 grid, and was recovered with more (N = 68 from then on). On the start-up's own finer grid
/// it converges there, and the run keeps its automatic 8 subintervals (`⌈λ/3⌉`, λ = 23) and the
/// energy it started with. (A sub-step
/// that fails is still recovered like any step: the release takes its sub-steps through the
/// same `advance` as every step.)
#[test]
fn the_release_at_a_fine_step_on_automatic_subintervals_keeps_its_grid_and_energy() {
    let mut model = scene("four_bar", Some(6.25e-4), Some(0.02));
    model.analysis.subintervals = Subintervals::Auto;
    model.analysis.step = 0.0025;
    model.analysis.integrator = Integrator::GeneralizedAlpha { rho_inf: 0.9 };
    let r = run(model);
    let total = col(&r, "energy.total");
    let strain0 = col(&r, "energy.strain")[0];
    let drift = (total[total.len() - 1] - total[0]).abs() / strain0;
    eprintln!(
        "N {} ({} refinements), energy drift {drift:.2e} of the initial strain energy",
        r.stats.subintervals, r.stats.refinements
    );
    assert_eq!((r.stats.refinements, r.stats.subintervals), (0, 8), "{:?}", r.stats);
    assert!(drift < 1e-4, "energy drift {drift:e} of the initial strain energy");
}

/// A recovery in the release sub-steps raises `N` on their finer grid; after them the run is
/// still put back on the scene's RK4 steps. At dt = 7.8125e-5, d = 0.00125, N automatic (33
/// subintervals of 25 steps) the recovery raised N to 200, whose 33 steps each the scene's
/// grid did not divide, and the run went on on the sub-steps' grid (8 times the scene's steps,
/// 12 times the time); the hand-back then gave N = 165 of 5 steps, the scene's 825. Since chord
/// steps are kept while they cut the residual threefold (`CHORD_CONTRACTION`), that case's
/// sub-steps converge without a recovery; at d = 0.001 (33 subintervals of 31 steps) one still
/// recovers, and the run goes on with N = 93 of 11 steps, the scene's 1023. (33 was the
/// automatic `⌈λ/2⌉`; the automatic 22 of `⌈λ/3⌉` converges without a recovery, in up to 14
/// iterations, so the case gives its 33. Marched plain: shifted, the sub-steps converge without
/// a recovery, in up to 7 iterations.)
#[test]
fn a_recovery_in_the_release_still_hands_the_run_the_scenes_rk4_steps() {
    let mut model = scene("four_bar", Some(7.8125e-5), Some(0.002));
    model.analysis.march = SpaceMarch::Plain;
    model.analysis.subintervals = Subintervals::Count(33);
    model.analysis.step = 0.001;
    model.analysis.integrator = Integrator::GeneralizedAlpha { rho_inf: 0.9 };
    let r = run(model);
    eprintln!(
        "N {}, RK4 step {:.3e}, {} recoveries",
        r.stats.subintervals, r.stats.rk4_step, r.stats.recoveries
    );
    assert!(r.stats.recoveries >= 1, "the case recovers a sub-step: {:?}", r.stats);
    assert!((r.stats.rk4_step * 1023.0 - 1.0).abs() < 1e-9, "{:?}", r.stats);
    assert!(r.stats.subintervals > 33 && 1023 % r.stats.subintervals == 0, "{:?}", r.stats);
}

/// The released four-bar over its first 0.02 s at dt = 3.125e-4 on RK4 steps d = 0.005 and
/// 0.0025 against d = 3.125e-4, marched plain and shifted. The start's short steps (the pre-step Δt/512 that gives the
/// initial accelerations, the release sub-steps from Δt/32) are solved on grids that resolve
/// them as the run's grid resolves Δt, so the start adds nothing to the space error. When they
/// ran on the run's grid, d = 0.0025 was off by 5.7e-5 m after 0.01 s, and at d ≤ 0.00125 the
/// pre-step met its tolerance at rest and left the initial accelerations zero (the first step
/// then differed by 8.2e-8 m between the two sides of d = 0.002).
#[test]
fn the_released_start_is_resolved_as_finely_as_the_run() {
    let at = |d: f64, march: SpaceMarch| {
        let mut model = scene("four_bar", Some(3.125e-4), Some(0.02));
        model.analysis.step = d;
        model.analysis.integrator = Integrator::GeneralizedAlpha { rho_inf: 0.9 };
        model.analysis.march = march;
        let r = run(model);
        (col(&r, "J3.dx"), col(&r, "B.dx"))
    };
    for march in [SpaceMarch::Plain, SpaceMarch::shifted()] {
        let (j_ref, b_ref) = at(3.125e-4, march);
        let apart: Vec<f64> = [0.005, 0.0025]
            .into_iter()
            .map(|d| {
                let (j, b) = at(d, march);
                let first = (j[1] - j_ref[1]).abs();
                let apart = b.iter().zip(&b_ref).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
                eprintln!("{march:?}, d = {d}: J3 after the first step {first:.1e} m from d = 3.125e-4, B over 0.02 s {apart:.1e} m");
                // The start adds nothing: after the first step a hundredth of the run's own
                // error (measured 2e-4 of it plain, 2e-3 shifted at d = 0.005).
                assert!(first < 1e-2 * apart, "{first} of {apart}");
                apart
            })
            .collect();
        // The run's own space error, falling as d^4: 7.6e-8 and 5.3e-9 m measured plain, 5.5e-8
        // and 2.4e-9 shifted.
        assert!(apart[0] < 3e-7 && apart[1] < 2e-8, "{apart:?}");
        assert!(apart[0] / apart[1] > 8.0, "{apart:?}");
    }
}

/// While the released start runs on its finer grid, the simulation shows the scene's: the
/// state along a link at `t = 0` has the points it has after the first step (Python's
/// `Simulation.state`), and they are grid values of the finer grid.
#[test]
fn the_start_on_a_finer_grid_shows_the_scenes_grid() {
    let mut sim = Simulation::new(scene("four_bar", None, None)).unwrap();
    let steps = sim.grid_steps();
    let u = 7.0 / steps as f64;
    let at_rest = sim.state_at(0, u);
    sim.step().unwrap();
    assert_eq!(sim.grid_steps(), steps);
    assert_eq!(steps, 20 * 10, "the scene's N 20 and d 0.005");
    // At rest the leg's x at u is the held equilibrium's, bent towards the push.
    assert!(at_rest[4] > 0.0 && at_rest[4] < 0.11, "{at_rest:?}");
}
