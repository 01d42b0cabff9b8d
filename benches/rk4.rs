//! RK4 march throughput on a beam-like 6- and 8-state system: one march over `u ∈ [0, 1]` with
//! the paper's step `d = 0.005` (200 steps, 800 right-hand sides), plain and variational.
//! Criterion reports elements per second = right-hand-side evaluations per second.

mod common;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use gmsm_core::{Rk4Workspace, Span, rk4_march, rk4_march_variational};
use std::hint::black_box;

fn march(c: &mut Criterion) {
    let mut group = c.benchmark_group("rk4_march");
    group.throughput(Throughput::Elements(800));
    for stretch in [false, true] {
        let sys = common::BeamLike::new(stretch);
        let n = if stretch { 8 } else { 6 };
        let q0: Vec<f64> = (0..n).map(|i| 0.01 * i as f64).collect();
        let mut ws = Rk4Workspace::new();
        group.bench_with_input(BenchmarkId::new("state", n), &n, |b, _| {
            b.iter(|| {
                let mut q = q0.clone();
                rk4_march(&sys, Span::new(0.0, 1.0, 0.005), &mut q, &mut ws).unwrap();
                black_box(q)
            })
        });
        let mut phi = vec![0.0; n * n];
        group.bench_with_input(BenchmarkId::new("variational_fd", n), &n, |b, _| {
            b.iter(|| {
                let mut q = q0.clone();
                rk4_march_variational(&sys, Span::new(0.0, 1.0, 0.005), &mut q, &mut phi, &mut ws).unwrap();
                black_box(phi[0])
            })
        });
    }
    group.finish();
}

criterion_group!(benches, march);
criterion_main!(benches);
