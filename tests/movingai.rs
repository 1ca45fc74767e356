//! Point-robot mode reproduces the optimal octile lengths of the MovingAI benchmarks
//! (no corner cutting), the independent oracle shipped with the maps.

use c2path::{SearchLattice, Searcher, load_movingai_map, load_scenarios};
use c2path_suite::{assert_optimal, data};

/// Solves every `step`-th query and checks the length against the scenario file (relative
/// tolerance 1e-4: older files round to about six significant digits). Returns the count.
fn check(map: &str, step: usize) -> usize {
    let grid = load_movingai_map(data(&format!("movingai/{map}"))).unwrap();
    let scen = load_scenarios(data(&format!("movingai/{map}.scen"))).unwrap();
    let lattice = SearchLattice::point_robot(&grid);
    let mut search = Searcher::new(&lattice);
    let mut checked = 0;
    for s in scen.iter().step_by(step) {
        let (a, b) = s.cells().unwrap();
        let path = search
            .astar(a, b)
            .unwrap_or_else(|e| panic!("{map} {s:?}: {e}"));
        assert_optimal(map, s, path.cost);
        // The path itself is a chain of legal moves of the right total length.
        let walked: f64 = path
            .nodes
            .windows(2)
            .map(|w| {
                let (dx, dy) = (w[0][0].abs_diff(w[1][0]), w[0][1].abs_diff(w[1][1]));
                assert!(dx <= 1 && dy <= 1 && dx + dy > 0);
                if dx + dy == 2 {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                }
            })
            .sum();
        assert!((walked - path.cost).abs() < 1e-9);
        assert!(path.nodes.iter().all(|&n| lattice.is_feasible(n)));
        checked += 1;
    }
    checked
}

#[test]
fn arena_every_query() {
    assert_eq!(check("arena.map", 1), 130);
}

#[test]
fn lak304d_every_query() {
    assert_eq!(check("lak304d.map", 1), 773);
}

#[test]
fn maze512_spread_queries() {
    // 10 510 queries; every 20th spans all buckets.
    assert!(check("maze512-4-0.map", 20) >= 500);
}

#[test]
fn room64_spread_queries() {
    // 2 030 queries; every 4th.
    assert!(check("64room_000.map", 4) >= 500);
}
