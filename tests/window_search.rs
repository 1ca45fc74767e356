//! The window search against a brute-force oracle on random small grids: the feasible set
//! computed straight from the definition (every pixel of every cell of every window), and
//! Dijkstra over it.

use std::collections::BinaryHeap;

use c2path::nalgebra::Point2;
use c2path::{Error, OccupancyGrid, SearchLattice, Searcher};
use proptest::prelude::*;

/// Feasibility straight from the definition: window (i, j) covers cells i..i+k × j..j+k; a
/// cell is blocked if any pixel overlapping it with positive area is not free.
fn brute_feasible(grid: &OccupancyGrid, c: f64, k: usize, nx: usize, ny: usize) -> Vec<bool> {
    let res = grid.resolution();
    let overlaps = |a: usize, p: usize| {
        let (c0, c1) = (a as f64 * c, (a + 1) as f64 * c);
        let (p0, p1) = (p as f64 * res, (p + 1) as f64 * res);
        p0 < c1 - 1e-9 && p1 > c0 + 1e-9
    };
    let cell_blocked = |a: usize, b: usize| {
        (0..grid.width()).any(|px| {
            overlaps(a, px) && (0..grid.height()).any(|py| overlaps(b, py) && !grid.is_free(px, py))
        })
    };
    let mut f = vec![false; nx * ny];
    for j in 0..ny {
        for i in 0..nx {
            f[j * nx + i] = (0..k).all(|a| (0..k).all(|b| !cell_blocked(i + a, j + b)));
        }
    }
    f
}

/// Plain Dijkstra with the same move rules.
fn dijkstra(f: &[bool], nx: usize, ny: usize, s: usize, t: usize, c: f64) -> Option<f64> {
    #[derive(PartialEq)]
    struct E(f64, usize);
    impl Eq for E {}
    impl PartialOrd for E {
        fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
            Some(self.cmp(o))
        }
    }
    impl Ord for E {
        fn cmp(&self, o: &Self) -> std::cmp::Ordering {
            o.0.total_cmp(&self.0)
        }
    }
    let ok = |x: i64, y: i64| {
        x >= 0
            && y >= 0
            && (x as usize) < nx
            && (y as usize) < ny
            && f[y as usize * nx + x as usize]
    };
    let mut dist = vec![f64::INFINITY; nx * ny];
    dist[s] = 0.0;
    let mut heap = BinaryHeap::from([E(0.0, s)]);
    while let Some(E(d, n)) = heap.pop() {
        if d > dist[n] {
            continue;
        }
        if n == t {
            return Some(d);
        }
        let (x, y) = ((n % nx) as i64, (n / nx) as i64);
        for dx in -1..=1i64 {
            for dy in -1..=1i64 {
                if (dx, dy) == (0, 0) || !ok(x + dx, y + dy) {
                    continue;
                }
                if dx != 0 && dy != 0 && !(ok(x + dx, y) && ok(x, y + dy)) {
                    continue;
                }
                let m = (y + dy) as usize * nx + (x + dx) as usize;
                let nd = d + if dx != 0 && dy != 0 {
                    c * 2f64.sqrt()
                } else {
                    c
                };
                if nd < dist[m] {
                    dist[m] = nd;
                    heap.push(E(nd, m));
                }
            }
        }
    }
    None
}

fn arb_case() -> impl Strategy<Value = (OccupancyGrid, f64, f64, Vec<usize>)> {
    (6usize..20, 6usize..20, 0.0f64..0.35)
        .prop_flat_map(|(w, h, density)| {
            (
                Just((w, h)),
                proptest::collection::vec(proptest::bool::weighted(density), w * h),
                // robot radius and cell size, in pixels of 0.1 m
                prop_oneof![
                    Just((0.1, 0.1)),
                    Just((0.2, 0.2)),
                    Just((0.15, 0.1)),
                    Just((0.1, 0.15)),
                    Just((0.25, 0.2))
                ],
                proptest::collection::vec(0usize..10_000, 2),
            )
        })
        .prop_map(|((w, h), blocked, (r, c), picks)| {
            let g = OccupancyGrid::from_blocked(w, h, 0.1, Point2::origin(), blocked).unwrap();
            (g, r, c, picks)
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn window_astar_matches_brute_force((grid, r, c, picks) in arb_case()) {
        let lat = SearchLattice::new(&grid, r, c).unwrap();
        let k = lat.window();
        prop_assert_eq!(k, ((2.0 * r / c) - 1e-9).ceil() as usize);
        let (nx, ny) = lat.dimensions();
        let f = brute_feasible(&grid, c, k, nx, ny);
        for j in 0..ny {
            for i in 0..nx {
                prop_assert_eq!(lat.is_feasible([i, j]), f[j * nx + i], "window {:?}", [i, j]);
            }
        }
        let free: Vec<usize> = (0..nx * ny).filter(|&n| f[n]).collect();
        prop_assume!(!free.is_empty());
        let (s, t) = (free[picks[0] % free.len()], free[picks[1] % free.len()]);
        let expect = dijkstra(&f, nx, ny, s, t, c);
        let got = Searcher::new(&lat).astar([s % nx, s / nx], [t % nx, t / nx]);
        match (expect, got) {
            (Some(d), Ok(path)) => {
                prop_assert!((path.cost - d).abs() < 1e-9, "{} vs {}", path.cost, d);
                for w in path.nodes.windows(2) {
                    let (a, b) = (w[0], w[1]);
                    prop_assert!(lat.is_feasible(a) && lat.is_feasible(b));
                    let (dx, dy) = (b[0] as i64 - a[0] as i64, b[1] as i64 - a[1] as i64);
                    prop_assert!(dx.abs() <= 1 && dy.abs() <= 1 && (dx, dy) != (0, 0));
                    if dx != 0 && dy != 0 {
                        // no corner cutting: both orthogonal neighbours feasible
                        prop_assert!(lat.is_feasible([b[0], a[1]]) && lat.is_feasible([a[0], b[1]]));
                    }
                }
            }
            (None, Err(Error::NoPath { .. })) => {}
            (e, g) => prop_assert!(false, "oracle {:?}, search {:?}", e, g),
        }
    }
}
