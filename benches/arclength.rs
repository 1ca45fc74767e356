//! Arc length (eq. 15–16): the u ↔ s table build and s → u queries, with kurbo's `arclen` on
//! the same segments as the peer, in the same run; and the exact max |κ| on the same splines,
//! with the sampled search it replaced (issue 14) as the peer.
//!
//! Accuracy is matched: the table's total length is good to `ACCURACY`, so the per-segment
//! peers (kurbo's `arclen`, c2path's `segment_length`) get `ACCURACY / n` per segment, which
//! gives the same bound on the total. The setup checks that all three totals agree.

use std::hint::black_box;

use c2path::nalgebra::Point2;
use c2path::{ArcLengthTable, CubicBezier, Spline, segment_length};
use c2path_suite::sampled_max_abs_curvature;
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use kurbo::{CubicBez, ParamCurveArclen};

#[path = "support/cpu.rs"]
mod cpu;

use cpu::ThreadCpu;

/// The accuracy (m) of every total length here: the default of the planner.
const ACCURACY: f64 = c2path::DEFAULT_ACCURACY;

/// A C² spline of `n` segments through wavy, irregularly spaced anchors.
fn spline(n: usize) -> Spline {
    let a: Vec<_> = (0..=n)
        .map(|i| {
            let t = i as f64;
            Point2::new(
                0.2 * t + 0.05 * (0.7 * t).sin(),
                (0.05 * t).sin() + 0.1 * (1.3 * t).cos(),
            )
        })
        .collect();
    Spline::fit(&a, 0.3, -0.2).unwrap()
}

fn kurbo_segments(s: &Spline) -> Vec<CubicBez> {
    let k = |p: Point2<f64>| kurbo::Point::new(p.x, p.y);
    s.segments()
        .iter()
        .map(|b| {
            CubicBez::new(
                k(b.points[0]),
                k(b.points[1]),
                k(b.points[2]),
                k(b.points[3]),
            )
        })
        .collect()
}

fn bench_arclength(c: &mut Criterion<ThreadCpu>) {
    let sizes = [1usize, 10, 100, 1_000, 10_000];
    let mut group = cpu::group(c, "arclength/total", 20, 2);
    for n in sizes {
        let s = spline(n);
        let ks = kurbo_segments(&s);
        let per = ACCURACY / n as f64;
        let table = ArcLengthTable::new(&s, ACCURACY).unwrap().total_length();
        let ours: f64 = s
            .segments()
            .iter()
            .map(|b| segment_length(b, per).unwrap())
            .sum();
        let kurbo: f64 = ks.iter().map(|b| b.arclen(per)).sum();
        assert!(
            (table - kurbo).abs() < 2.0 * ACCURACY,
            "{n}: {table} vs kurbo {kurbo}"
        );
        assert!(
            (ours - kurbo).abs() < 2.0 * ACCURACY,
            "{n}: {ours} vs kurbo {kurbo}"
        );
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::new("c2path-table", n), &s, |b, s| {
            b.iter(|| ArcLengthTable::new(black_box(s), ACCURACY).unwrap());
        });
        group.bench_with_input(BenchmarkId::new("c2path-segment_length", n), &s, |b, s| {
            b.iter(|| {
                s.segments()
                    .iter()
                    .map(|seg| segment_length(black_box(seg), per).unwrap())
                    .sum::<f64>()
            });
        });
        group.bench_with_input(BenchmarkId::new("kurbo-arclen", n), &ks, |b, ks| {
            b.iter(|| ks.iter().map(|seg| black_box(seg).arclen(per)).sum::<f64>());
        });
    }
    group.finish();

    // s → u: 1000 evenly spaced lengths per iteration, on tables of growing size, by
    // `locate` and (in increasing order, as `plan` samples a path) by one walker.
    let tables: Vec<_> = sizes
        .into_iter()
        .map(|n| (n, ArcLengthTable::new(&spline(n), ACCURACY).unwrap()))
        .collect();
    for (name, walk) in [("arclength/locate", false), ("arclength/walk", true)] {
        let mut group = cpu::group(c, name, 20, 2);
        group.throughput(Throughput::Elements(1000));
        for (n, table) in &tables {
            let total = table.total_length();
            group.bench_with_input(BenchmarkId::from_parameter(n), table, |b, t| {
                b.iter(|| {
                    let mut w = t.walker();
                    for i in 0..1000 {
                        let s = total * (f64::from(i) + 0.5) / 1000.0;
                        black_box(if walk { w.locate(s) } else { t.locate(s) });
                    }
                });
            });
        }
        group.finish();
    }
}

/// `n` sharp turns: the cusp of (0,0),(1,1),(0,1),(1,0) opened to min |B′| = 10⁻ᵏ,
/// k = 1…6 (the degenerate case: coefficients recomputed locally, double-double values).
fn near_cusps(n: usize) -> Vec<CubicBezier> {
    let p = |x: f64, y: f64| Point2::new(x, y);
    (0..n)
        .map(|i| {
            let m = 10f64.powi(-((i % 6) as i32 + 1));
            CubicBezier::new(p(0.0, 0.0), p(1.0, 1.0), p(0.0, 1.0), p(1.0 + 4.0 * m, 0.0))
        })
        .collect()
}

fn bench_curvature(c: &mut Criterion<ThreadCpu>) {
    let mut group = cpu::group(c, "curvature/max_abs", 20, 2);
    let cases = [10usize, 100, 1_000]
        .map(|n| (n.to_string(), spline(n).segments().to_vec()))
        .into_iter()
        .chain([("near-cusp-60".to_string(), near_cusps(60))]);
    for (name, segs) in cases {
        let exact = segs
            .iter()
            .map(|s| s.max_abs_curvature().value)
            .fold(0.0, f64::max);
        let old = segs
            .iter()
            .map(|s| sampled_max_abs_curvature(s, 1e-3))
            .fold(0.0, f64::max);
        // The sampled search evaluates |κ| in f64: within ~10⁻¹⁰ of the truth near the cusps.
        assert!(
            exact >= old * (1.0 - 1e-9),
            "{name}: {exact} vs sampled {old}"
        );
        group.throughput(Throughput::Elements(segs.len() as u64));
        group.bench_with_input(BenchmarkId::new("c2path-exact", &name), &segs, |b, segs| {
            b.iter(|| {
                segs.iter()
                    .map(|s| black_box(s).max_abs_curvature().value)
                    .fold(0.0, f64::max)
            });
        });
        group.bench_with_input(BenchmarkId::new("sampled-1e-3", &name), &segs, |b, segs| {
            b.iter(|| {
                segs.iter()
                    .map(|s| sampled_max_abs_curvature(black_box(s), 1e-3))
                    .fold(0.0, f64::max)
            });
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = cpu::config();
    targets = bench_arclength, bench_curvature
}
criterion_main!(benches);
