//! One multiple-shooting solve of the elastica (α = P L²/EI = 10, from the straight guess,
//! d = 0.005) for N = 10..200 subintervals: dense LU, sparse LU and the block-column LU of the
//! shooting structure. The marching work is the same for every N (200 RK4 steps per march); what
//! grows is the linear algebra: O((4N)³) dense, about O(N) sparse and block.

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use gmsm_core::{LinearSolverKind, MultipleShooting, Newton, NewtonOptions, ShootingOptions};
use gmsm_mechanism::samples::Elastica;
use std::hint::black_box;

fn solve(c: &mut Criterion) {
    let beam = Elastica::tip_force(10.0);
    let sys = [beam];
    let mut group = c.benchmark_group("elastica_solve");
    group.sample_size(10);
    for n in [10usize, 20, 50, 100, 200] {
        for (name, kind) in [
            ("dense", LinearSolverKind::Dense),
            ("sparse", LinearSolverKind::Sparse),
            ("block", LinearSolverKind::Bordered),
        ] {
            let options = ShootingOptions { subintervals: n, max_step: 0.005 };
            let mut problem = MultipleShooting::new(&sys, &beam, options).unwrap();
            let guess = problem.guess_from(|u, q| q.copy_from_slice(&[0.0, 0.0, u, 0.0]));
            let opts = NewtonOptions { linear_solver: kind, ..Default::default() };
            group.bench_with_input(BenchmarkId::new(name, n), &n, |b, _| {
                b.iter(|| {
                    let mut x = guess.clone();
                    let mut newton = Newton::new(opts.clone()).unwrap();
                    black_box(newton.solve(&mut problem, &mut x).unwrap())
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, solve);
criterion_main!(benches);
