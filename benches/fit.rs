//! The C² PCBC fit (eq. 6–14) for 10² … 10⁶ anchors, and a dense-solve reference for small n.
//!
//! The fit is one tridiagonal solve (Thomas algorithm, O(n)); the reference builds the same
//! system as a dense matrix and solves it by LU (O(n³)), which is what a direct transcription
//! of the paper's equations would do. The throughput is in anchors, so criterion reports the
//! time per anchor directly; the claim is that it stays flat from 10³ to 10⁶, and
//! `fit/output-floor` (writing the same output without solving) is the peer that shows how
//! much of the 10⁶ case is the memory traffic of the output alone.

use std::hint::black_box;

use c2path::nalgebra::{DMatrix, Point2, Vector2};
use c2path::{CubicBezier, Spline};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

#[path = "support/cpu.rs"]
mod cpu;

use cpu::ThreadCpu;

/// `n` anchors along a wavy line with irregular spacing (no two coincide).
fn anchors(n: usize) -> Vec<Point2<f64>> {
    (0..n)
        .map(|i| {
            let t = i as f64;
            Point2::new(
                0.2 * t + 0.05 * (0.7 * t).sin(),
                (0.05 * t).sin() + 0.1 * (1.3 * t).cos(),
            )
        })
        .collect()
}

/// The fit by a dense LU solve of the same system (eq. 11 with the end conditions 12–14).
fn dense_fit(p: &[Point2<f64>], sh: f64, gh: f64) -> Vec<CubicBezier> {
    let n = p.len() - 1;
    let heading = |a: f64| Vector2::new(a.cos(), a.sin());
    let d0 = heading(sh) * (p[1] - p[0]).norm();
    let dn = heading(gh) * (p[n] - p[n - 1]).norm();
    let m = n - 1;
    let mut d = vec![d0];
    if m > 0 {
        let a = DMatrix::from_fn(m, m, |i, j| match i.abs_diff(j) {
            0 => 4.0,
            1 => 1.0,
            _ => 0.0,
        });
        let mut rhs = DMatrix::from_fn(m, 2, |i, k| 3.0 * (p[i + 2][k] - p[i][k]));
        for k in 0..2 {
            rhs[(0, k)] -= d0[k];
            rhs[(m - 1, k)] -= dn[k];
        }
        let x = a.lu().solve(&rhs).expect("diagonally dominant");
        d.extend((0..m).map(|i| Vector2::new(x[(i, 0)], x[(i, 1)])));
    }
    d.push(dn);
    (0..n)
        .map(|v| CubicBezier::new(p[v], p[v] + d[v] / 3.0, p[v + 1] - d[v + 1] / 3.0, p[v + 1]))
        .collect()
}

fn bench_fit(c: &mut Criterion<ThreadCpu>) {
    let mut group = cpu::group(c, "fit/tridiagonal", 20, 3);
    // The degenerate case: two anchors, one segment, no system to solve.
    for n in [2usize, 100, 1_000, 10_000, 100_000, 1_000_000] {
        let a = anchors(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &a, |b, a| {
            b.iter(|| Spline::fit(black_box(a), 0.3, -0.2).unwrap());
        });
    }
    group.finish();

    // The same fits into one reused spline (`Spline::refit`), as a re-plan loop does: no
    // fresh output pages, so what is left is the solve itself.
    let mut group = cpu::group(c, "fit/refit", 20, 3);
    for n in [100usize, 1_000, 10_000, 100_000, 1_000_000] {
        let a = anchors(n);
        let mut spline = Spline::fit(&a, 0.3, -0.2).unwrap();
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &a, |b, a| {
            b.iter(|| spline.refit(black_box(a), 0.3, -0.2).unwrap());
        });
    }
    group.finish();

    // The floor any fit with this output pays: the same n − 1 segments written from the
    // anchors into reused storage, with no system solved (the memory traffic of `refit`
    // without its arithmetic). Above the caches, `refit` can be no faster than this.
    let mut group = cpu::group(c, "fit/output-floor", 20, 3);
    for n in [100usize, 1_000, 10_000, 100_000, 1_000_000] {
        let a = anchors(n);
        let mut out: Vec<CubicBezier> = Vec::with_capacity(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &a, |b, a| {
            b.iter(|| {
                out.clear();
                out.extend(
                    black_box(a)
                        .windows(2)
                        .map(|w| CubicBezier::new(w[0], w[0], w[1], w[1])),
                );
                black_box(&out);
            });
        });
    }
    group.finish();

    let mut group = cpu::group(c, "fit/dense-lu", 10, 3);
    for n in [10usize, 100, 1_000] {
        let a = anchors(n);
        // Same curve as the tridiagonal fit.
        let fast = Spline::fit(&a, 0.3, -0.2).unwrap();
        for (x, y) in fast.segments().iter().zip(dense_fit(&a, 0.3, -0.2)) {
            for k in 0..4 {
                assert!((x.points[k] - y.points[k]).norm() < 1e-9);
            }
        }
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::from_parameter(n), &a, |b, a| {
            b.iter(|| dense_fit(black_box(a), 0.3, -0.2));
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = cpu::config();
    targets = bench_fit
}
criterion_main!(benches);
