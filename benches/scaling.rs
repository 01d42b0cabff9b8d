//! Scaling of the time per step with the number of links ℓ (N = 20) and of subintervals N
//! (ℓ = 4), on a generated chain of welded links. Prints the table and the fitted exponents of
//! `time ∝ ℓ^a` and `time ∝ N^b` (least squares in log-log). Plain timing, not criterion: each
//! point is the best of three short runs.
//!
//! `cargo bench --bench scaling`; `GMSM_BENCH_QUICK=1` (CI, with the tests under cargo-nextest)
//! runs a few small points only, to show the bench still works.

use std::time::Instant;

use gmsm_mechanism::generate::chain_toml;
use gmsm_mechanism::stepping::Simulation;

fn quick() -> bool {
    std::env::var_os("GMSM_BENCH_QUICK").is_some()
}

/// Seconds per time step: best of three runs of 20 steps (3 when quick).
fn time_per_step(links: usize, subintervals: usize) -> f64 {
    let steps = if quick() { 3 } else { 20 };
    let model =
        gmsm_mechanism::scene::from_toml(&chain_toml(links, subintervals, steps as f64 * 0.005), "<chain>")
            .unwrap();
    (0..3)
        .map(|_| {
            let mut sim = Simulation::new(model.clone()).unwrap();
            let start = Instant::now();
            sim.run(None).unwrap();
            start.elapsed().as_secs_f64() / steps as f64
        })
        .fold(f64::INFINITY, f64::min)
}

/// Slope of log y against log x.
fn exponent(points: &[(f64, f64)]) -> f64 {
    let n = points.len() as f64;
    let (lx, ly): (Vec<f64>, Vec<f64>) = points.iter().map(|(x, y)| (x.ln(), y.ln())).unzip();
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let cov: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let var: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    cov / var
}

/// Answers a test runner's `--list` as a harness with one test, `scaling`, would (cargo-nextest
/// lists every binary it runs this way; criterion's benches answer it themselves). Any other
/// invocation runs the table.
fn listed_only() -> bool {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if !args.iter().any(|a| a == "--list") {
        return false;
    }
    if !args.iter().any(|a| a == "--ignored") {
        println!("scaling: test");
    }
    true
}

fn main() {
    if listed_only() {
        return;
    }
    let mut by_links = Vec::new();
    println!("links  N   ms/step");
    let (link_counts, subinterval_counts): (&[usize], &[usize]) =
        if quick() { (&[1, 2, 4], &[10, 20]) } else { (&[1, 2, 4, 8, 16, 32, 64], &[10, 20, 50, 100, 200]) };
    for &links in link_counts {
        let t = time_per_step(links, 20);
        println!("{links:>5} 20 {:>9.3}", 1e3 * t);
        by_links.push((links as f64, t));
    }
    let mut by_n = Vec::new();
    for &n in subinterval_counts {
        let t = time_per_step(4, n);
        println!("    4 {n:>3} {:>9.3}", 1e3 * t);
        by_n.push((n as f64, t));
    }
    println!(
        "fitted exponents: time per step ∝ links^{:.2} (N = 20), ∝ N^{:.2} (4 links)",
        exponent(&by_links),
        exponent(&by_n)
    );
}
