//! Jump Point Search against A\*: the same optimal costs on random grids and on every MovingAI
//! query, and a path that is a legal chain of unit moves of that cost.

use c2path::nalgebra::Point2;
use c2path::{
    Error, LatticePath, OccupancyGrid, SearchLattice, Searcher, load_movingai_map, load_scenarios,
};
use c2path_suite::{assert_optimal, data};
use proptest::prelude::*;

/// Asserts that `path` is a chain of feasible unit moves without corner cutting from `a` to
/// `b` whose length is its cost.
fn check_moves(lat: &SearchLattice, path: &LatticePath, a: [usize; 2], b: [usize; 2]) {
    assert_eq!(path.nodes.first(), Some(&a));
    assert_eq!(path.nodes.last(), Some(&b));
    assert_eq!(path.nodes.len(), path.positions.len());
    let mut walked = 0.0;
    for w in path.nodes.windows(2) {
        let (p, q) = (w[0], w[1]);
        assert!(lat.is_feasible(p) && lat.is_feasible(q));
        let (dx, dy) = (p[0].abs_diff(q[0]), p[1].abs_diff(q[1]));
        assert!(dx <= 1 && dy <= 1 && dx + dy > 0, "{p:?} → {q:?}");
        if dx + dy == 2 {
            assert!(lat.is_feasible([q[0], p[1]]) && lat.is_feasible([p[0], q[1]]));
            walked += std::f64::consts::SQRT_2;
        } else {
            walked += 1.0;
        }
    }
    let c = lat.cell_size();
    assert!((walked * c - path.cost).abs() < 1e-9 * path.cost.max(1.0));
}

fn arb_grid() -> impl Strategy<Value = (OccupancyGrid, Vec<usize>)> {
    (1usize..40, 1usize..40, 0.0f64..0.5)
        .prop_flat_map(|(w, h, density)| {
            (
                Just((w, h)),
                proptest::collection::vec(proptest::bool::weighted(density), w * h),
                proptest::collection::vec(0usize..100_000, 8),
            )
        })
        .prop_map(|((w, h), blocked, picks)| {
            let grid = OccupancyGrid::from_blocked(w, h, 1.0, Point2::origin(), blocked);
            (grid.unwrap(), picks)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn jps_costs_equal_astar((grid, picks) in arb_grid()) {
        let lat = SearchLattice::point_robot(&grid);
        let (nx, ny) = lat.dimensions();
        let free: Vec<[usize; 2]> = (0..nx * ny)
            .map(|n| [n % nx, n / nx])
            .filter(|&n| lat.is_feasible(n))
            .collect();
        prop_assume!(!free.is_empty());
        let mut search = Searcher::new(&lat);
        for pair in picks.chunks(2) {
            let (a, b) = (free[pair[0] % free.len()], free[pair[1] % free.len()]);
            match (search.astar(a, b), search.jps(a, b)) {
                (Ok(p), Ok(q)) => {
                    prop_assert!((p.cost - q.cost).abs() < 1e-9, "{:?}→{:?}: {} vs {}", a, b, p.cost, q.cost);
                    check_moves(&lat, &q, a, b);
                }
                (Err(Error::NoPath { .. }), Err(Error::NoPath { .. })) => {}
                (p, q) => prop_assert!(false, "{:?}→{:?}: A* {:?}, JPS {:?}", a, b, p, q),
            }
        }
    }
}

/// Random grids with long open runs and wide lattices: several 64-bit words per row, so the
/// block scans cross word boundaries in both directions.
#[test]
fn wide_grids_cross_word_boundaries() {
    let mut rng = fastrand::Rng::with_seed(0x2545_f491_4f6c_dd1d);
    let mut rand = move || rng.u64(..);
    for round in 0..40 {
        let (w, h) = (60 + (rand() % 150) as usize, 60 + (rand() % 150) as usize);
        let density = [0.0, 0.02, 0.1, 0.3][round % 4];
        let blocked = (0..w * h).map(|_| (rand() % 1000) as f64 / 1000.0 < density);
        let grid = OccupancyGrid::from_blocked(w, h, 0.5, Point2::new(-3.0, 2.0), blocked).unwrap();
        let lat = SearchLattice::point_robot(&grid);
        let mut search = Searcher::new(&lat);
        for _ in 0..25 {
            let pick = |r: u64| [(r % w as u64) as usize, ((r >> 32) % h as u64) as usize];
            let (a, b) = (pick(rand()), pick(rand()));
            if !lat.is_feasible(a) || !lat.is_feasible(b) {
                continue;
            }
            match (search.astar(a, b), search.jps(a, b)) {
                (Ok(p), Ok(q)) => {
                    assert!(
                        (p.cost - q.cost).abs() < 1e-9,
                        "{a:?}→{b:?}: {} vs {}",
                        p.cost,
                        q.cost
                    );
                    check_moves(&lat, &q, a, b);
                }
                (Err(Error::NoPath { .. }), Err(Error::NoPath { .. })) => {}
                (p, q) => panic!("{a:?}→{b:?}: A* {p:?}, JPS {q:?}"),
            }
        }
    }
}

#[test]
fn window_lattice_and_trivial_queries() {
    // The paper's window (k = 2) on a small map with a wall and a gap.
    let rows = [
        "..............",
        "..............",
        "......##......",
        "......##......",
        "..............",
        "......##......",
        "......##......",
        "..............",
    ];
    let blocked = rows.iter().rev().flat_map(|r| r.chars().map(|c| c == '#'));
    let grid = OccupancyGrid::from_blocked(14, 8, 0.1, Point2::origin(), blocked).unwrap();
    let lat = SearchLattice::new(&grid, 0.1, 0.1).unwrap();
    let mut search = Searcher::new(&lat);
    let (nx, ny) = lat.dimensions();
    for a in 0..nx * ny {
        for b in (0..nx * ny).step_by(7) {
            let (a, b) = ([a % nx, a / nx], [b % nx, b / nx]);
            if !lat.is_feasible(a) || !lat.is_feasible(b) {
                assert!(matches!(search.jps(a, b), Err(Error::Blocked { .. })));
                continue;
            }
            let (p, q) = (search.astar(a, b).unwrap(), search.jps(a, b).unwrap());
            assert!((p.cost - q.cost).abs() < 1e-12);
            check_moves(&lat, &q, a, b);
        }
    }
    // start = goal: a one-node path of cost 0.
    let p = search.jps([0, 0], [0, 0]).unwrap();
    assert_eq!(p.nodes, vec![[0, 0]]);
    assert_eq!(p.cost, 0.0);
    // Off the lattice.
    assert!(matches!(
        search.jps([0, 0], [nx, 0]),
        Err(Error::Blocked { .. })
    ));
}

/// Every MovingAI query of the four maps, by JPS: the optimal length of the scenario file.
#[test]
fn movingai_every_query() {
    for map in [
        "arena.map",
        "lak304d.map",
        "64room_000.map",
        "maze512-4-0.map",
    ] {
        let grid = load_movingai_map(data(&format!("movingai/{map}"))).unwrap();
        let scen = load_scenarios(data(&format!("movingai/{map}.scen"))).unwrap();
        let lattice = SearchLattice::point_robot(&grid);
        let mut search = Searcher::new(&lattice);
        for s in &scen {
            let (a, b) = s.cells().unwrap();
            let path = search
                .jps(a, b)
                .unwrap_or_else(|e| panic!("{map} {s:?}: {e}"));
            assert_optimal(map, s, path.cost);
            check_moves(&lattice, &path, a, b);
        }
    }
}

/// The planner with JPS: on the bundled maze, for every method and both settings, the same
/// lattice length as with A* (the default), and a curve of the same kind.
#[test]
fn planner_with_jps_matches_astar_lengths() {
    use c2path::{Method, PlanOptions, Planner, Pose, SearchAlgorithm, Thresholds, load_image};
    let grid = load_image(
        c2path_suite::asset("maze.png"),
        0.05,
        Point2::origin(),
        Thresholds::default(),
    )
    .unwrap();
    let planner = Planner::new(grid);
    let settings = [
        (
            Pose::new(0.55, 7.925, 0.0),
            Pose::new(9.5, 0.575, -90f64.to_radians()),
        ),
        (Pose::new(0.55, 0.575, 0.0), Pose::new(9.5, 7.925, 0.0)),
    ];
    assert_eq!(PlanOptions::default().search(), SearchAlgorithm::AStar);
    for (start, goal) in settings {
        for method in Method::ALL {
            let opts = PlanOptions::default().with_method(method);
            let a = planner.plan(start, goal, &opts).unwrap();
            let j = planner
                .plan(start, goal, &opts.clone().with_search(SearchAlgorithm::Jps))
                .unwrap();
            assert!(
                (a.search.lattice_length - j.search.lattice_length).abs() < 1e-9,
                "{method}: {} vs {}",
                a.search.lattice_length,
                j.search.lattice_length
            );
            assert!(j.search.expanded <= a.search.expanded, "{method}");
            assert!((a.length - j.length).abs() < 0.1 * a.length, "{method}");
        }
    }
}
