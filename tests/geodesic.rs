//! The geodesic lower bound on the project's maps (issue 13): it is below every path the
//! planner certifies, above the straight line, its own path is clear, and each query stays
//! well inside the time target (printed per map: CPU ms per query, nodes, edges).
//!
//! `C2PATH_GEODESIC_QUERIES` sets the random queries per map (default 12).

use std::time::Instant;

use c2path::nalgebra::{Point2, Vector2};
use c2path::{
    Error, Geodesic, GeodesicOptions, Method, OccupancyGrid, PlanOptions, Planner, Pose,
    TOUCH_TOLERANCE, Thresholds, geodesic, load_image, load_movingai_map, load_ros_map,
};
use c2path_suite::{asset, data};
use cpu_time::ThreadTime;

/// A fixed stream of uniform numbers in [0, 1), so the queries are the same on every run.
fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut rng = fastrand::Rng::with_seed(seed);
    move || rng.f64()
}

/// A random position where the disk of radius `r` is clear.
fn random_position(rng: &mut impl FnMut() -> f64, planner: &Planner, r: f64) -> Point2<f64> {
    let g = planner.grid();
    let size = g.size();
    loop {
        let p = g.origin() + Vector2::new(rng() * size.x, rng() * size.y);
        if planner.obstacles().distance(p) >= r {
            return p;
        }
    }
}

fn queries() -> usize {
    std::env::var("C2PATH_GEODESIC_QUERIES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(12)
}

/// The path's chords (arcs split to 0.1 µm) clear the obstacles at r − 2δ − 0.1 µm, and the
/// length is at least the straight line.
fn assert_valid(planner: &Planner, g: &Geodesic, s: Point2<f64>, t: Point2<f64>) {
    assert!(
        g.length >= (t - s).norm() - 1e-12,
        "{} < {}",
        g.length,
        (t - s).norm()
    );
    let dev = 1e-7;
    let r = g.robot_radius - 2.0 * TOUCH_TOLERANCE - dev;
    for w in g.polyline(dev).windows(2) {
        assert!(
            planner.obstacles().segment_clear(w[0], w[1], r).unwrap(),
            "{s:?} → {t:?}: chord {w:?} at {}",
            planner.obstacles().segment_distance(w[0], w[1])
        );
    }
}

/// Random queries on `grid` for radius `r`: prints the CPU time per query and the graph's
/// size, checks every answer, returns the geodesics found.
fn timing(name: &str, grid: OccupancyGrid, r: f64, seed: u64) -> Vec<Geodesic> {
    let planner = Planner::new(grid);
    let mut rng = uniform(seed);
    let (mut times, mut found, mut unreachable) = (Vec::new(), Vec::new(), 0);
    for _ in 0..queries() {
        let (s, t) = (
            random_position(&mut rng, &planner, r),
            random_position(&mut rng, &planner, r),
        );
        let cpu = ThreadTime::now();
        let result = geodesic(&planner, s, t, r, &GeodesicOptions::default());
        times.push(cpu.elapsed().as_secs_f64() * 1e3);
        match result {
            Ok(g) => {
                assert_valid(&planner, &g, s, t);
                found.push(g);
            }
            Err(Error::NoPath { .. }) => unreachable += 1,
            Err(e) => panic!("{name}: {s:?} → {t:?}: {e}"),
        }
    }
    let n = found.len().max(1) as f64;
    let mean = |f: &dyn Fn(&Geodesic) -> usize| found.iter().map(f).sum::<usize>() as f64 / n;
    let max = times.iter().copied().fold(0.0, f64::max);
    let ms = times.iter().sum::<f64>() / times.len().max(1) as f64;
    let ratio = found
        .iter()
        .map(|g| g.length / (g.path[g.path.len() - 1] - g.path[0]).norm())
        .fold(0.0, f64::max);
    eprintln!(
        "{name} r={r}: {} queries ({unreachable} unreachable), CPU {ms:.1} ms/query (max {max:.1}), corners {:.0}, nodes {:.0}, expanded {:.0}, candidates {:.0}, visibility tests {:.0}, exact {:.0}, edges {:.0}, work {:.0}; max length/straight {ratio:.2}",
        times.len(),
        mean(&|g| g.stats.corners),
        mean(&|g| g.stats.nodes),
        mean(&|g| g.stats.expanded),
        mean(&|g| g.stats.candidates),
        mean(&|g| g.stats.visibility_tests),
        mean(&|g| g.stats.exact_tests),
        mean(&|g| g.stats.edges),
        mean(&|g| g.stats.work),
    );
    found
}

fn maze() -> OccupancyGrid {
    load_image(
        asset("maze.png"),
        0.05,
        Point2::origin(),
        Thresholds::default(),
    )
    .unwrap()
}

/// A MovingAI map at `res` metres per cell.
fn movingai(name: &str, res: f64) -> OccupancyGrid {
    scaled(
        &load_movingai_map(data(&format!("movingai/{name}"))).unwrap(),
        res,
    )
}

/// `g` at `res` metres per cell.
fn scaled(g: &OccupancyGrid, res: f64) -> OccupancyGrid {
    OccupancyGrid::new(
        g.width(),
        g.height(),
        res,
        Point2::origin(),
        g.cells().to_vec(),
    )
    .unwrap()
}

#[test]
fn timing_on_the_bundled_maps() {
    let t0 = Instant::now();
    timing("maze", maze(), 0.2, 1);
    let ros = load_ros_map(asset("ros/turtlebot3_world.yaml")).unwrap();
    timing("turtlebot3_world", ros.clone(), 0.15, 2);
    timing("turtlebot3_world", ros, 0.2, 3);
    timing("arena", movingai("arena.map", 0.2), 0.2, 4);
    timing("lak304d at 0.2 m", movingai("lak304d.map", 0.2), 0.2, 5);
    timing("lak304d at 0.05 m", movingai("lak304d.map", 0.05), 0.2, 6);
    timing("64room at 0.5 m", movingai("64room_000.map", 0.5), 0.2, 7);
    timing("maze512 at 0.2 m", movingai("maze512-4-0.map", 0.2), 0.2, 8);
    timing("maze512 at 0.1 m", movingai("maze512-4-0.map", 0.1), 0.2, 9);
    eprintln!("all maps: {:.1} s wall", t0.elapsed().as_secs_f64());
}

/// Only the slowest map, for profiling (`cargo test --test geodesic -- --ignored maze512_only`).
#[test]
#[ignore]
fn maze512_only() {
    timing("maze512", movingai("maze512-4-0.map", 0.2), 0.2, 8);
}

/// The Bench-MR maps (Heiden et al. 2020) where the workspace has them: a noisy SLAM map of
/// 911 × 368 cells and two 256² street maps. `C2PATH_BENCH_MR` names their folder (default
/// `/work/shared/data/bench-mr`); without them the test says so and passes.
#[test]
fn timing_on_the_bench_mr_maps() {
    let dir = std::path::PathBuf::from(
        std::env::var("C2PATH_BENCH_MR").unwrap_or_else(|_| "/work/shared/data/bench-mr".into()),
    );
    if !dir.join("freiburg.yaml").exists() {
        eprintln!("no Bench-MR maps in {}: skipped", dir.display());
        return;
    }
    let freiburg = load_ros_map(dir.join("freiburg.yaml")).unwrap();
    timing("freiburg", freiburg.clone(), 0.2, 11);
    timing("freiburg", freiburg, 0.1, 12);
    for (name, seed) in [("Berlin_0_256.map", 13), ("Denver_1_256.map", 14)] {
        let g = load_movingai_map(dir.join(name)).unwrap();
        for res in [0.1, 0.2] {
            timing(&format!("{name} at {res} m"), scaled(&g, res), 0.2, seed);
        }
    }
}

/// The lower-bound property: for random queries, every method's plan whose clearance report
/// says collision-free is at least as long as the geodesic, and whenever a method finds a
/// collision-free path the geodesic exists.
fn below_every_certified_plan(name: &str, grid: OccupancyGrid, queries: usize, seed: u64) {
    let planner = Planner::new(grid);
    let options = PlanOptions::default();
    let r = options.robot_radius();
    let mut rng = uniform(seed);
    let (mut compared, mut ratios) = (0, Vec::new());
    for _ in 0..queries {
        // the safe method's precondition: the ends clear by a quarter radius
        let (s, t) = (
            random_position(&mut rng, &planner, 1.25 * r),
            random_position(&mut rng, &planner, 1.25 * r),
        );
        let heading = |u: f64| (2.0 * u - 1.0) * std::f64::consts::PI;
        let (a, b) = (
            Pose::new(s.x, s.y, heading(rng())),
            Pose::new(t.x, t.y, heading(rng())),
        );
        let geo = geodesic(&planner, s, t, r, &GeodesicOptions::default());
        for method in Method::ALL {
            let Ok(plan) = planner.plan(a, b, &options.clone().with_method(method)) else {
                continue;
            };
            if !plan.clearance.collision_free {
                continue;
            }
            let geo = geo
                .as_ref()
                .unwrap_or_else(|e| panic!("{name} {method}: a collision-free plan but {e}"));
            assert!(
                plan.length >= geo.length - 1e-9,
                "{name} {method} {s:?} → {t:?}: plan {} < geodesic {}",
                plan.length,
                geo.length
            );
            ratios.push(plan.length / geo.length);
            compared += 1;
        }
        if let Ok(geo) = &geo {
            assert_valid(&planner, geo, s, t);
        }
    }
    ratios.sort_by(f64::total_cmp);
    eprintln!(
        "{name}: {compared} collision-free plans ≥ the geodesic; plan / geodesic min {:.4}, median {:.4}",
        ratios.first().copied().unwrap_or(f64::NAN),
        ratios.get(ratios.len() / 2).copied().unwrap_or(f64::NAN)
    );
    assert!(
        compared >= queries,
        "{name}: only {compared} plans compared"
    );
}

#[test]
fn below_every_certified_plan_on_the_maze() {
    below_every_certified_plan("maze", maze(), 4 * queries(), 21);
}

#[test]
fn below_every_certified_plan_elsewhere() {
    let ros = load_ros_map(asset("ros/turtlebot3_world.yaml")).unwrap();
    below_every_certified_plan("turtlebot3_world", ros, queries(), 22);
    below_every_certified_plan("lak304d", movingai("lak304d.map", 0.2), queries(), 23);
}
