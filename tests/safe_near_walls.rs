//! Issue 16, item 1: the safe method on valid queries must plan whenever raw does —
//! certified, or with its violations reported — and never fail with an internal state such
//! as `Error::BadAnchors` ("anchors 93 and 94 coincide").
//!
//! The class of the report (`c2path_suite::near_wall_query`): a big robot (r = 0.7 m) on a
//! coarse map (0.2 m/px) with a fine cell size (0.1 m), start and goal within r/4 of a wall,
//! a door as wide as the robot, so that no lattice with a margin connects the ends and the
//! fallback path is pushed from the walls. The push moved two consecutive waypoints onto one
//! point in 37 of 1370 such paths (and closer than c/4 in 482): the fit refused the pair.
//! `near_wall_rates` (ignored; `cargo test --test safe_near_walls -- --ignored --nocapture`)
//! prints the figures of `docs/reliability.md` for 2000 seeds.

use c2path::nalgebra::Point2;
use c2path::{
    EndTurns, Error, FrontEnd, Method, OccupancyGrid, PlanOptions, Planner, Pose, SearchAlgorithm,
    SearchLattice, push_from_walls,
};
use c2path_suite::{NEAR_WALL_CELL, NEAR_WALL_RADIUS, near_wall_query};
use proptest::prelude::*;

fn options(method: Method, front_end: FrontEnd) -> PlanOptions {
    PlanOptions::default()
        .with_robot_radius(NEAR_WALL_RADIUS)
        .with_cell_size(NEAR_WALL_CELL)
        .with_method(method)
        .with_front_end(front_end)
}

/// The contract: if raw plans, safe plans (certified, or uncertified with the reason in its
/// report: violations, or a near-tangency of a collision-free curve).
fn assert_safe_plans_where_raw_does(planner: &Planner, s: Pose, g: Pose, base: &PlanOptions) {
    if planner
        .plan(s, g, &base.clone().with_method(Method::Raw))
        .is_err()
    {
        return;
    }
    match planner.plan(s, g, &base.clone().with_method(Method::Safe)) {
        Ok(p) => {
            let c = &p.clearance;
            assert!(
                c.certified || !c.violations.is_empty() || c.collision_free,
                "{s:?} → {g:?}: an uncertified plan must say why: {c:?}"
            );
            assert_eq!(c.collision_free, c.violations.is_empty(), "{c:?}");
        }
        Err(e) => panic!("{s:?} → {g:?} ({base:?}): raw plans, safe failed: {e}"),
    }
}

/// The lattice path the safe method falls back to, and the push of its waypoints.
fn pushed_paths(seed: u64) -> Vec<(f64, Vec<Point2<f64>>)> {
    let Some((planner, s, g)) = near_wall_query(seed) else {
        return Vec::new();
    };
    // The lattice front end's plain lattice (cell c, A*) and the taut one's (pixels, JPS).
    let lattices = [
        (NEAR_WALL_CELL, SearchAlgorithm::AStar),
        (planner.grid().resolution(), SearchAlgorithm::Jps),
    ];
    let mut out = Vec::new();
    for (cell, algorithm) in lattices {
        let lattice =
            SearchLattice::with_margin(planner.grid(), NEAR_WALL_RADIUS, cell, 0.0).unwrap();
        let Ok(path) = lattice.find_path_with(s.position, g.position, algorithm) else {
            continue;
        };
        let mut w = path.waypoints(s.position, g.position, cell);
        push_from_walls(
            &mut w,
            planner.obstacles(),
            NEAR_WALL_RADIUS,
            NEAR_WALL_RADIUS / 4.0,
        );
        out.push((cell, w));
    }
    out
}

/// The smallest gap between consecutive points.
fn min_gap(w: &[Point2<f64>]) -> f64 {
    w.windows(2)
        .map(|p| (p[1] - p[0]).norm())
        .fold(f64::INFINITY, f64::min)
}

/// The cause: the push kept neighbours apart. Before the fix 37 of 1370 pushed paths of the
/// first 2000 seeds had two waypoints on one point and 482 had two closer than c/4; now
/// every gap is at least half a lattice step (c/2 between lattice positions, the push keeps
/// half of it).
#[test]
fn the_push_keeps_neighbouring_waypoints_apart() {
    let mut paths = 0;
    for seed in 0..400 {
        for (cell, w) in pushed_paths(seed) {
            paths += 1;
            assert!(min_gap(&w) >= 0.25 * cell, "seed {seed}: {}", min_gap(&w));
        }
    }
    assert!(paths > 250, "{paths}");
}

/// A query of issue 16's sweep of random maps: r = 0.473 m on a 0.2 m/px map with the default
/// cell size. The taut front end's pixel lattice has a window of 5 px = 1 m, the paper's
/// lattice one of 2 × 0.473 m: raw plans, safe had no path. Now safe falls back to the paper's
/// lattice when its window is the narrower.
#[test]
fn safe_plans_where_only_the_papers_lattice_connects_the_ends() {
    let (planner, s, g, base) = random_query(248).unwrap();
    assert_eq!(
        (base.robot_radius(), planner.grid().resolution()),
        (0.47315765562945966, 0.2)
    );
    let raw = planner
        .plan(s, g, &base.clone().with_method(Method::Raw))
        .unwrap();
    let safe = planner.plan(s, g, &base).unwrap();
    assert_eq!(safe.safe.unwrap().margin, 0.0);
    assert_eq!(safe.search.cell_size, raw.search.cell_size);
    assert_safe_plans_where_raw_does(&planner, s, g, &base);
}

/// The broader sweep: random block maps of 0.05–0.5 m/px, r from half a pixel to 5 pixels,
/// any cell size, ends anywhere (half of them within r/4 of a wall), every end mode and
/// sometimes a curvature bound of 2/r. Returns the planner, the poses and the options
/// (method safe, the front end to set).
fn random_query(seed: u64) -> Option<(Planner, Pose, Pose, PlanOptions)> {
    let mut rng = fastrand::Rng::with_seed(seed ^ 0xab_cdef);
    let (w, h) = (rng.usize(10..60), rng.usize(10..60));
    let res = [0.05, 0.1, 0.2, 0.5][rng.usize(0..4)];
    let density = rng.f64() * 0.25;
    let blocked: Vec<bool> = (0..w * h).map(|_| rng.f64() < density).collect();
    let grid = OccupancyGrid::from_blocked(w, h, res, Point2::origin(), blocked).ok()?;
    let planner = Planner::new(grid);
    let r = res * (0.5 + rng.f64() * 4.5);
    let near = rng.bool();
    let size = planner.grid().size();
    let mut pose = || {
        (0..300).find_map(|_| {
            let p = Point2::new(rng.f64() * size.x, rng.f64() * size.y);
            let d = planner.obstacles().distance(p);
            (d >= r && (!near || d < 1.25 * r))
                .then(|| Pose::new(p.x, p.y, (rng.f64() * 2.0 - 1.0) * std::f64::consts::PI))
        })
    };
    let (s, g) = (pose()?, pose()?);
    let cell = [None, Some(res / 2.0), Some(res), Some(r / 2.0)][rng.usize(0..4)];
    let turns = [None, Some(EndTurns::Curve), Some(EndTurns::Rotate)][rng.usize(0..3)];
    let bound = (rng.usize(0..4) == 0).then_some(2.0 / r);
    let options = PlanOptions::default()
        .with_robot_radius(r)
        .with_cell_size(cell)
        .with_end_turns(turns)
        .with_max_curvature(bound);
    Some((planner, s, g, options))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Issue 16's class: whenever raw plans, safe plans — never `BadAnchors`.
    #[test]
    fn safe_plans_near_walls_whenever_raw_does(seed in any::<u64>()) {
        if let Some((planner, s, g)) = near_wall_query(seed) {
            for front_end in FrontEnd::ALL {
                assert_safe_plans_where_raw_does(&planner, s, g, &options(Method::Safe, front_end));
            }
        }
    }

    /// The same contract on the broader sweep (a curvature bound may fail: that is its
    /// documented error, `CurvatureBound`, not a missing plan).
    #[test]
    fn safe_plans_on_random_maps_whenever_raw_does(seed in any::<u64>()) {
        if let Some((planner, s, g, options)) = random_query(seed) {
            for front_end in FrontEnd::ALL {
                let base = options.clone().with_front_end(front_end);
                if base.max_curvature().is_some() {
                    let raw = planner.plan(s, g, &base.clone().with_method(Method::Raw).with_max_curvature(None));
                    let safe = planner.plan(s, g, &base);
                    prop_assert!(raw.is_err() || matches!(safe, Ok(_) | Err(Error::CurvatureBound { .. })), "{seed}: {safe:?}");
                } else {
                    assert_safe_plans_where_raw_does(&planner, s, g, &base);
                }
            }
        }
    }
}

/// The figures of `docs/reliability.md` for the first 2000 seeds of the class: plans of raw,
/// safe failures, pushed paths with coinciding or close neighbours.
#[test]
#[ignore]
fn near_wall_rates() {
    let n = 2000;
    for front_end in FrontEnd::ALL {
        let (mut cases, mut failed, mut pushed) = (0, 0, 0);
        for seed in 0..n {
            let Some((planner, s, g)) = near_wall_query(seed) else {
                continue;
            };
            if planner
                .plan(s, g, &options(Method::Raw, front_end))
                .is_err()
            {
                continue;
            }
            cases += 1;
            match planner.plan(s, g, &options(Method::Safe, front_end)) {
                Ok(p) => pushed += usize::from(p.safe.is_some_and(|r| r.pushed > 0)),
                Err(e) => {
                    failed += 1;
                    eprintln!("seed {seed}: {e}");
                }
            }
        }
        eprintln!("{front_end:?}: raw plans {cases}, safe fails {failed}, pushed {pushed}");
    }
    let (mut paths, mut coincide, mut close) = (0, 0, 0);
    for seed in 0..n {
        for (cell, w) in pushed_paths(seed) {
            paths += 1;
            coincide += usize::from(min_gap(&w) <= 1e-9);
            close += usize::from(min_gap(&w) < 0.25 * cell);
        }
    }
    eprintln!("pushed paths {paths}: neighbours coincide {coincide}, closer than c/4 {close}");
}
