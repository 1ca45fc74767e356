//! Issue 3's acceptance test: on the bundled maze, every MovingAI map and the ROS map, for
//! random start and goal poses, the `safe` method is certified collision-free whenever the
//! lattice path exists. The same queries measure how often the other methods collide and the
//! curvature cost of `safe` against the paper's `reproduce`, and check issue 14's target for
//! the default options: no safe plan with max |κ| above 4/r.
//!
//! Start and goal poses are drawn where the robot disk clears the obstacles by the safety
//! margin δ = r/4 (the guarantee's precondition: a pose at exactly distance r whose heading
//! points at the wall admits no collision-free C¹ curve at all), with random headings.
//!
//! With the default 60 queries per map the figures (lattice paths, passages without slack,
//! certified plans, collisions of the other methods, the median curvature ratio) are asserted
//! exactly against the table in `docs/reliability.md` ("The safe method on random queries"):
//! the queries are seeded, so a change of any method shows here. `C2PATH_SAFE_QUERIES` sets
//! another count (then only the guarantee is asserted).

use c2path::nalgebra::Point2;
use c2path::{
    Error, Method, OccupancyGrid, PlanOptions, Planner, Pose, Thresholds, load_image,
    load_movingai_map, load_ros_map,
};
use c2path_suite::{asset, data};

#[derive(Default, Debug)]
struct Tally {
    queries: usize,
    lattice_paths: usize,
    plain_only: usize,
    no_slack: usize,
    safe_certified: usize,
    collide: [usize; 3],
    ratios: Vec<f64>,
    median_ratio: f64,
    failures: Vec<String>,
    failures_no_slack: Vec<String>,
    /// Safe plans with slack whose exact max |κ| exceeds 4/r (issue 14's target for the
    /// defaults).
    sharp: Vec<String>,
}

/// Polyline slack (m) below which a passage counts as exactly as wide as the robot.
const SLACK: f64 = 1e-3;

fn random_pose(rng: &mut fastrand::Rng, planner: &Planner, r: f64) -> Pose {
    let g = planner.grid();
    let size = g.size();
    loop {
        let p = g.origin() + c2path::nalgebra::Vector2::new(rng.f64() * size.x, rng.f64() * size.y);
        if planner.obstacles().distance(p) >= 1.25 * r {
            return Pose::new(p.x, p.y, (rng.f64() * 2.0 - 1.0) * std::f64::consts::PI);
        }
    }
}

fn run(name: &str, grid: OccupancyGrid, queries: usize, seed: u64) -> Tally {
    let planner = Planner::new(grid);
    let opts = PlanOptions::default();
    let r = opts.robot_radius();
    let mut rng = fastrand::Rng::with_seed(seed);
    let mut t = Tally::default();
    while t.queries < queries {
        let (start, goal) = (
            random_pose(&mut rng, &planner, r),
            random_pose(&mut rng, &planner, r),
        );
        t.queries += 1;
        let safe = match planner.plan(start, goal, &opts) {
            Ok(p) => p,
            Err(Error::NoPath { .. } | Error::Blocked { .. }) => {
                // No lattice path: then the paper's method has none either.
                let repro = planner.plan(start, goal, &opts.clone().with_method(Method::Reproduce));
                assert!(
                    repro.is_err(),
                    "{name}: reproduce found a path where safe did not"
                );
                continue;
            }
            Err(e) => panic!("{name}: {e}"),
        };
        t.lattice_paths += 1;
        if safe.safe.is_some_and(|s| s.margin == 0.0) {
            t.plain_only += 1;
        }
        // The slack of the polyline the safe curve refines: how much clearance beyond r its
        // lattice (or recentred) waypoints leave. A passage exactly as wide as the robot
        // leaves none, and then no smooth curve but the straight centre line can be proven
        // clear.
        let slack = safe
            .waypoints
            .windows(2)
            .map(|w| planner.obstacles().segment_distance(w[0], w[1]))
            .fold(f64::INFINITY, f64::min)
            - r;
        if slack < SLACK {
            t.no_slack += 1;
        }
        if safe.clearance.certified {
            t.safe_certified += 1;
        } else if slack < SLACK {
            t.failures_no_slack.push(format!("slack {slack:.2e}"));
        } else {
            t.failures.push(format!(
                "{start:?} → {goal:?}: min {:.4}, {:?}",
                safe.clearance.min_distance, safe.safe
            ));
        }
        // Issue 14: with the defaults no safe plan turns tighter than 4/r anywhere, where the
        // polyline has slack (as for the certificate: through a passage exactly as wide as
        // the robot the dense fallback follows the lattice's staircase, uncertified).
        let within = safe.max_abs_curvature <= 4.0 / r; // false for NaN too
        if !within && slack >= SLACK {
            t.sharp.push(format!(
                "{start:?} → {goal:?}: max |κ| {} 1/m, {:?}",
                safe.max_abs_curvature, safe.safe
            ));
        }
        // the guarantee: the curve joins the exact poses
        assert_eq!(safe.spline.start(), start.position);
        assert_eq!(safe.spline.end(), goal.position);
        for (i, m) in [Method::Raw, Method::Regression, Method::Reproduce]
            .into_iter()
            .enumerate()
        {
            let p = planner
                .plan(start, goal, &opts.clone().with_method(m))
                .unwrap();
            if !p.clearance.collision_free {
                t.collide[i] += 1;
            }
            if m == Method::Reproduce && p.max_abs_curvature > 0.0 {
                t.ratios.push(safe.max_abs_curvature / p.max_abs_curvature);
            }
        }
    }
    t.ratios.sort_by(f64::total_cmp);
    t.median_ratio = t
        .ratios
        .get(t.ratios.len() / 2)
        .copied()
        .unwrap_or(f64::NAN);
    let median = t.median_ratio;
    eprintln!(
        "{name}: {} queries, {} with a lattice path ({} only without margin, {} through a passage with no slack); safe certified {} ({} of the no-slack ones not); collisions raw {} regression {} reproduce {}; median max|κ| safe/reproduce {median:.3}",
        t.queries,
        t.lattice_paths,
        t.plain_only,
        t.no_slack,
        t.safe_certified,
        t.failures_no_slack.len(),
        t.collide[0],
        t.collide[1],
        t.collide[2]
    );
    for f in &t.failures {
        eprintln!("  not certified: {f}");
    }
    for f in &t.sharp {
        eprintln!("  above 4/r: {f}");
    }
    t
}

fn queries() -> usize {
    std::env::var("C2PATH_SAFE_QUERIES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(60)
}

/// The figures of one map at the default 60 queries, as `docs/reliability.md` states them:
/// lattice paths, only without margin, no slack, safe certified, collisions of raw /
/// regression / reproduce, and the median of max |κ| safe / reproduce (3 decimals).
struct Documented {
    lattice_paths: usize,
    plain_only: usize,
    no_slack: usize,
    certified: usize,
    collide: [usize; 3],
    median_ratio: f64,
}

/// Every query with a lattice path whose polyline has slack is certified; at the default
/// query count, every figure is the documented one.
fn assert_all_certified(t: &Tally, want: Documented) {
    assert!(t.lattice_paths > 0);
    assert!(t.failures.is_empty(), "{:#?}", t.failures);
    assert!(t.sharp.is_empty(), "{:#?}", t.sharp);
    if queries() != 60 {
        return;
    }
    let got = (
        t.lattice_paths,
        t.plain_only,
        t.no_slack,
        t.safe_certified,
        t.collide,
        (t.median_ratio * 1e3).round() / 1e3,
    );
    let want = (
        want.lattice_paths,
        want.plain_only,
        want.no_slack,
        want.certified,
        want.collide,
        want.median_ratio,
    );
    assert_eq!(
        got, want,
        "(lattice paths, plain only, no slack, certified, collisions raw/regression/reproduce, \
         median max|κ| safe/reproduce) differ from docs/reliability.md"
    );
}

#[test]
fn maze() {
    let g = load_image(
        asset("maze.png"),
        0.05,
        Point2::origin(),
        Thresholds::default(),
    )
    .unwrap();
    assert_all_certified(
        &run("maze", g, queries(), 1),
        Documented {
            lattice_paths: 60,
            plain_only: 2,
            no_slack: 0,
            certified: 60,
            collide: [48, 42, 46],
            median_ratio: 0.126,
        },
    );
}

#[test]
fn turtlebot3_world() {
    let g = load_ros_map(asset("ros/turtlebot3_world.yaml")).unwrap();
    assert_all_certified(
        &run("turtlebot3_world", g, queries(), 2),
        Documented {
            lattice_paths: 60,
            plain_only: 1,
            no_slack: 0,
            certified: 60,
            collide: [6, 31, 10],
            median_ratio: 0.12,
        },
    );
}

/// A MovingAI map at `res` metres per cell (the Ø 0.4 m robot needs passages of at least
/// 0.4 m: maze512-4-0's corridors are 4 cells, 64room's doors 1 cell wide).
fn movingai(name: &str, res: f64, seed: u64, want: Documented) {
    let g = load_movingai_map(data(&format!("movingai/{name}"))).unwrap();
    let g = OccupancyGrid::new(
        g.width(),
        g.height(),
        res,
        Point2::origin(),
        g.cells().to_vec(),
    )
    .unwrap();
    assert_all_certified(&run(name, g, queries(), seed), want);
}

#[test]
fn arena() {
    movingai(
        "arena.map",
        0.2,
        3,
        Documented {
            lattice_paths: 60,
            plain_only: 4,
            no_slack: 0,
            certified: 60,
            collide: [32, 22, 25],
            median_ratio: 0.062,
        },
    );
}

#[test]
fn lak304d() {
    movingai(
        "lak304d.map",
        0.2,
        4,
        Documented {
            lattice_paths: 60,
            plain_only: 55,
            no_slack: 2,
            certified: 58,
            collide: [57, 54, 57],
            median_ratio: 0.083,
        },
    );
}

#[test]
fn maze512() {
    movingai(
        "maze512-4-0.map",
        0.2,
        5,
        Documented {
            lattice_paths: 47,
            plain_only: 47,
            no_slack: 0,
            certified: 47,
            collide: [47, 46, 47],
            median_ratio: 0.215,
        },
    );
}

#[test]
fn room64() {
    movingai(
        "64room_000.map",
        0.5,
        6,
        Documented {
            lattice_paths: 60,
            plain_only: 59,
            no_slack: 0,
            certified: 60,
            collide: [59, 59, 57],
            median_ratio: 0.068,
        },
    );
}

/// Issue 13: a diagonal gap 0.495 m wide between two walls' corners, wider than the robot
/// (2r = 0.4 m) but narrower than its square window across the diagonal (2√2 r = 0.566 m),
/// so no window lattice passes it and the way round the right wall's end is ~3× longer. The
/// safe method takes the gap (the geodesic of r + δ/4), certified, within 3 % of the
/// geodesic lower bound.
#[test]
fn diagonal_gap_the_window_cannot_pass() {
    use c2path::{GeodesicOptions, Occupancy, geodesic};
    // 6 m × 5 m at 5 cm: the left wall from x = 0 to 2 m (y 2.0–2.2 m), the right wall from
    // x = 2.35 to 5 m (y 2.55–2.75 m); their corners (2.0, 2.2) and (2.35, 2.55) are
    // 0.35·√2 = 0.495 m apart, and the map is open right of x = 5 m.
    let mut grid =
        OccupancyGrid::filled(120, 100, 0.05, Point2::origin(), Occupancy::Free).unwrap();
    for ix in 0..40 {
        for iy in 40..44 {
            grid.set(ix, iy, Occupancy::Occupied);
        }
    }
    for ix in 47..100 {
        for iy in 51..55 {
            grid.set(ix, iy, Occupancy::Occupied);
        }
    }
    let planner = Planner::new(grid);
    let (start, goal) = (
        Pose::new(1.0, 1.0, 0.0),
        Pose::new(1.0, 4.0, std::f64::consts::PI),
    );
    let opts = PlanOptions::default();
    let plan = planner.plan(start, goal, &opts).unwrap();
    let bound = geodesic(
        &planner,
        start.position,
        goal.position,
        opts.robot_radius(),
        &GeodesicOptions::default(),
    )
    .unwrap();
    let safe = plan.safe.unwrap();
    assert!(safe.through_gap, "{safe:?}");
    assert!(plan.clearance.certified);
    // the geodesic of r + δ/4 through the gap, and the lattice's detour round x = 5 m
    let delta = opts.safety_margin();
    assert!((safe.margin - delta / 4.0).abs() < 1e-12, "{}", safe.margin);
    assert!(
        plan.length >= bound.length,
        "{} < {}",
        plan.length,
        bound.length
    );
    assert!(
        plan.length <= 1.03 * bound.length,
        "{} vs {}",
        plan.length,
        bound.length
    );
    let lattice = planner
        .plan(
            start,
            goal,
            &opts.clone().with_front_end(c2path::FrontEnd::Lattice),
        )
        .unwrap();
    assert!(lattice.length > 2.0 * bound.length, "{}", lattice.length);
}
