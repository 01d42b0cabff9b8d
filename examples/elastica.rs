//! Static large-deflection cantilever (inextensible elastica) under a perpendicular dead tip
//! force, by multiple shooting, against the Bisshopp–Drucker elliptic-integral solution.
//!
//! `cargo run --release --example elastica [alpha] [subintervals] [step]`

use std::time::Instant;

use gmsm_core::{MultipleShooting, Newton, NewtonOptions, ShootingOptions};
use gmsm_mechanism::reference::elastica_tip_force;
use gmsm_mechanism::samples::Elastica;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: f64| args.get(i).map_or(Ok(default), |s| s.parse::<f64>());
    let alpha = arg(0, 10.0)?;
    let subintervals = arg(1, 5.0)? as usize;
    let max_step = arg(2, 0.005)?;

    let beam = Elastica::tip_force(alpha);
    let sys = [beam];
    let start = Instant::now();
    let mut problem = MultipleShooting::new(&sys, &beam, ShootingOptions { subintervals, max_step })?;
    let mut x = problem.guess_from(|u, q| q.copy_from_slice(&[0.0, 0.0, u, 0.0]));
    let stats = Newton::new(NewtonOptions::default())?.solve(&mut problem, &mut x)?;
    let tip = problem.end_state(&x)?;
    let wall = start.elapsed();

    println!("elastica, P L^2/EI = {alpha}, N = {subintervals}, d = {max_step}");
    println!("  tip x/L = {:.12}, y/L = {:.12}, angle = {:.12} rad", tip[2], tip[3], tip[0]);
    if let Some(exact) = elastica_tip_force(alpha) {
        println!("  exact   = {:.12},       {:.12},         {:.12}", exact.x, exact.y, exact.angle);
        println!("  error   = {:.2e}", (tip[2] - exact.x).hypot(tip[3] - exact.y));
    }
    println!(
        "  Newton: {} iterations, {} Jacobians, {} RHS evaluations, residual {:.1e}; {:.2?}",
        stats.iterations, stats.jacobian_evaluations, stats.rhs_evaluations, stats.residual, wall
    );
    Ok(())
}
