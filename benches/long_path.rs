//! Issue 16's long path: every method on the 1024² px serpentine maze (a 13 km path, 515 637
//! lattice waypoints at c = r, `c2path_suite::serpentine`), on one planner (the lattice built
//! once). Each plan takes 0.1–1.5 s: few samples, over a long measurement.

use std::hint::black_box;

use c2path::{Method, PlanOptions, Planner};
use c2path_suite::{SERPENTINE_RADIUS, serpentine};
use criterion::{Criterion, criterion_group, criterion_main};

#[path = "support/cpu.rs"]
mod cpu;

use cpu::ThreadCpu;

fn bench_long_path(c: &mut Criterion<ThreadCpu>) {
    let (grid, start, goal) = serpentine(1024);
    let planner = Planner::new(grid);
    let mut group = cpu::group(c, "long-path/serpentine-1024", 10, 20);
    for method in Method::ALL {
        let opts = PlanOptions::default()
            .with_robot_radius(SERPENTINE_RADIUS)
            .with_method(method);
        let plan = planner.plan(start, goal, &opts).unwrap();
        eprintln!(
            "{method}: {} waypoints → {} anchors, length {:.1} m, {} samples every {:.3} m",
            plan.waypoints.len(),
            plan.anchors.len(),
            plan.length,
            plan.samples.len(),
            plan.sample_step
        );
        group.bench_function(method.name(), |b| {
            b.iter(|| planner.plan(black_box(start), goal, &opts).unwrap())
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = cpu::config();
    targets = bench_long_path
}
criterion_main!(benches);
