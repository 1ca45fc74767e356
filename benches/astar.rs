//! A\* on the MovingAI maps: c2path's A\* and JPS against the `pathfinding` crate's `astar`
//! (and `grid_pathfinding`'s JPS) on the same grids and queries, in the same run.
//!
//! Two modes per map:
//! - `point`: the MovingAI benchmark itself (point robot, one node per map cell);
//! - `window`: the paper's window search (`c = r`, `k = 2`) for a robot one map cell across:
//!   every map cell is 2 × 2 search cells, so the lattice has 4× the nodes, and the scenario
//!   cells' centres are lattice nodes.
//!
//! Every solver gets the same feasible grid (`SearchLattice::is_feasible`) and the same
//! queries; the setup checks that every solver returns the same optimal lengths before
//! anything is timed. One criterion iteration solves the whole query subset of a map, and the
//! throughput is reported in queries, so `1 / thrpt` is the time per query. The nodes each
//! solver expands over the subset are written to
//! `target/criterion/c2path-counts/astar.json` for `benches/summarize.py`.
//!
//! `grid_pathfinding` solves a slightly different problem (it lets diagonals cut corners and
//! uses integer costs 70/99), so its lengths are reported, not asserted.

use std::collections::BTreeMap;
use std::hint::black_box;

use c2path::{SearchAlgorithm, SearchLattice, Searcher, load_movingai_map, load_scenarios};
use c2path_suite::data;
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

#[path = "support/cpu.rs"]
mod cpu;

use cpu::ThreadCpu;

/// The maps, with the stride that keeps about a hundred queries spread over every bucket.
const MAPS: [(&str, usize); 4] = [
    ("arena.map", 1),
    ("lak304d.map", 8),
    ("64room_000.map", 20),
    ("maze512-4-0.map", 100),
];

/// Integer costs for `pathfinding::astar`: a straight move is 2²⁰, a diagonal √2·2²⁰ rounded.
const STRAIGHT: i64 = 1 << 20;
const DIAGONAL: i64 = 1_482_910; // round(√2 · 2²⁰)

/// One map in one mode: the lattice, its feasibility as a flat grid, and the queries.
struct Case {
    name: String,
    lattice: SearchLattice,
    free: Vec<bool>,
    queries: Vec<([usize; 2], [usize; 2])>,
    /// Lattice lengths in cells, from c2path's A\*.
    lengths: Vec<f64>,
}

impl Case {
    fn nx(&self) -> usize {
        self.lattice.dimensions().0
    }
    fn ny(&self) -> usize {
        self.lattice.dimensions().1
    }
}

/// The cases; `ASTAR_MAPS=lak,arena` keeps only maps whose name contains one of the words (the
/// setup of all eight cases takes a minute, which is long when profiling one).
fn cases() -> Vec<Case> {
    let only = std::env::var("ASTAR_MAPS").ok();
    let mut out = Vec::new();
    for (map, stride) in MAPS {
        if only
            .as_deref()
            .is_some_and(|o| !o.split(',').any(|w| map.contains(w)))
        {
            continue;
        }
        let grid = load_movingai_map(data(&format!("movingai/{map}"))).unwrap();
        let scen = load_scenarios(data(&format!("movingai/{map}.scen"))).unwrap();
        let cells: Vec<_> = scen
            .iter()
            .step_by(stride)
            .map(|s| s.cells().unwrap())
            .collect();
        let stem = map.trim_end_matches(".map");
        // point robot: the queries as they are.
        out.push(make_case(
            format!("{stem}/point"),
            SearchLattice::point_robot(&grid),
            cells.clone(),
        ));
        // window: the paper's c = r with a robot one map cell across (r = c = ½ cell, k = 2):
        // every map cell is 2 × 2 search cells; a scenario cell's centre is a lattice node.
        let lattice = SearchLattice::new(&grid, 0.5, 0.5).unwrap();
        let snap =
            |(x, y): (usize, usize)| lattice.snap(grid.cell_center(x, y)).map(|n| [n[0], n[1]]);
        let queries: Vec<_> = cells
            .iter()
            .map(|&(a, b)| (snap((a[0], a[1])).unwrap(), snap((b[0], b[1])).unwrap()))
            .collect();
        out.push(make_case(format!("{stem}/window"), lattice, queries));
    }
    out
}

fn make_case(name: String, lattice: SearchLattice, queries: Vec<([usize; 2], [usize; 2])>) -> Case {
    let (nx, ny) = lattice.dimensions();
    let free = (0..nx * ny)
        .map(|n| lattice.is_feasible([n % nx, n / nx]))
        .collect();
    let c = lattice.cell_size();
    let mut search = Searcher::new(&lattice);
    let lengths = queries
        .iter()
        .map(|&(a, b)| search.astar(a, b).unwrap().cost / c)
        .collect();
    Case {
        name,
        lattice,
        free,
        queries,
        lengths,
    }
}

/// `pathfinding::astar` on the flat feasibility grid, with the same move rules (8-connected,
/// no corner cutting). Returns the length in cells and the nodes expanded.
fn peer_astar(case: &Case, a: [usize; 2], b: [usize; 2]) -> Option<(f64, usize)> {
    let (nx, ny) = (case.nx() as isize, case.ny() as isize);
    let free = &case.free;
    let ok =
        |x: isize, y: isize| x >= 0 && y >= 0 && x < nx && y < ny && free[(y * nx + x) as usize];
    let (gx, gy) = (b[0] as isize, b[1] as isize);
    let goal = (gy * nx + gx) as usize;
    let mut expanded = 0usize;
    let (_, cost) = pathfinding::directed::astar::astar(
        &((a[1] * case.nx() + a[0]) as u32),
        |&n| {
            expanded += 1;
            let (x, y) = ((n as isize) % nx, (n as isize) / nx);
            let (e, w, nth, s) = (ok(x + 1, y), ok(x - 1, y), ok(x, y + 1), ok(x, y - 1));
            let moves = [
                (1, 0, e, STRAIGHT),
                (-1, 0, w, STRAIGHT),
                (0, 1, nth, STRAIGHT),
                (0, -1, s, STRAIGHT),
                (1, 1, e && nth && ok(x + 1, y + 1), DIAGONAL),
                (-1, 1, w && nth && ok(x - 1, y + 1), DIAGONAL),
                (1, -1, e && s && ok(x + 1, y - 1), DIAGONAL),
                (-1, -1, w && s && ok(x - 1, y - 1), DIAGONAL),
            ];
            moves
                .into_iter()
                .filter(|m| m.2)
                .map(move |(dx, dy, _, c)| (((y + dy) * nx + x + dx) as u32, c))
        },
        |&n| {
            let (x, y) = ((n as isize) % nx, (n as isize) / nx);
            let (dx, dy) = ((x - gx).abs() as i64, (y - gy).abs() as i64);
            dx.max(dy) * STRAIGHT + dx.min(dy) * (DIAGONAL - STRAIGHT)
        },
        |&n| n as usize == goal,
    )?;
    Some((cost as f64 / STRAIGHT as f64, expanded + 1))
}

/// `grid_pathfinding`'s JPS grid of the same feasibility (blocked = true).
fn peer_grid(case: &Case) -> grid_pathfinding::PathingGrid {
    use grid_util::grid::ValueGrid;
    let mut g = grid_pathfinding::PathingGrid::new(case.nx(), case.ny(), false);
    for (n, &f) in case.free.iter().enumerate() {
        if !f {
            g.set((n % case.nx()) as i32, (n / case.nx()) as i32, true);
        }
    }
    g.generate_components();
    g
}

fn peer_jps(g: &grid_pathfinding::PathingGrid, a: [usize; 2], b: [usize; 2]) -> Option<f64> {
    use grid_util::point::Point;
    let p = |n: [usize; 2]| Point::new(n[0] as i32, n[1] as i32);
    let path = g.get_path_single_goal(p(a), p(b), false)?;
    Some(
        path.windows(2)
            .map(|w| {
                if w[0].x != w[1].x && w[0].y != w[1].y {
                    std::f64::consts::SQRT_2
                } else {
                    1.0
                }
            })
            .sum(),
    )
}

fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * b.max(1.0)
}

fn bench_astar(c: &mut Criterion<ThreadCpu>) {
    let mut counts = BTreeMap::new();
    for case in cases() {
        let n = case.queries.len();
        let cell = case.lattice.cell_size();
        let grid = peer_grid(&case);
        // Check the lengths and count expansions before timing anything.
        let mut search = Searcher::new(&case.lattice);
        let mut expanded = BTreeMap::new();
        for algorithm in [SearchAlgorithm::AStar, SearchAlgorithm::Jps] {
            let mut total = 0;
            for (q, &(a, b)) in case.queries.iter().enumerate() {
                let p = search.search(algorithm, a, b).unwrap();
                assert!(
                    same(p.cost / cell, case.lengths[q]),
                    "{} {algorithm:?} {q}",
                    case.name
                );
                total += p.expanded;
            }
            expanded.insert(format!("c2path-{}", algorithm.name()), total);
        }
        let mut total = 0;
        for (q, &(a, b)) in case.queries.iter().enumerate() {
            let (len, e) = peer_astar(&case, a, b).unwrap();
            assert!(same(len, case.lengths[q]), "{} pathfinding {q}", case.name);
            total += e;
        }
        expanded.insert("pathfinding-astar".into(), total);
        let jps_same = case
            .queries
            .iter()
            .zip(&case.lengths)
            .filter(|&(&(a, b), &l)| peer_jps(&grid, a, b).is_some_and(|j| same(j, l)))
            .count();
        eprintln!(
            "{}: {n} queries; grid_pathfinding has the optimal length on {jps_same}",
            case.name
        );
        counts.insert(
            case.name.clone(),
            serde_json::json!({ "queries": n, "expanded": expanded, "grid_pathfinding_same_length": jps_same }),
        );

        let mut group = cpu::group(c, format!("astar/{}", case.name), 10, 3);
        group.throughput(Throughput::Elements(n as u64));
        for algorithm in [SearchAlgorithm::AStar, SearchAlgorithm::Jps] {
            group.bench_function(format!("c2path-{}", algorithm.name()), |bench| {
                let mut search = Searcher::new(&case.lattice);
                bench.iter(|| {
                    for &(a, b) in &case.queries {
                        black_box(search.search(algorithm, a, b).unwrap().cost);
                    }
                });
            });
        }
        group.bench_function("pathfinding-astar", |bench| {
            bench.iter(|| {
                for &(a, b) in &case.queries {
                    black_box(peer_astar(&case, a, b));
                }
            });
        });
        group.bench_function("grid_pathfinding-jps", |bench| {
            bench.iter(|| {
                for &(a, b) in &case.queries {
                    black_box(peer_jps(&grid, a, b));
                }
            });
        });
        group.finish();
    }
    write_counts(
        "astar",
        &serde_json::Value::Object(counts.into_iter().collect()),
    );
}

/// Merges the expansion counts into `target/criterion/c2path-counts/NAME.json`, beside
/// criterion's results (a run of some maps keeps the others' counts).
fn write_counts(name: &str, value: &serde_json::Value) {
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| c2path_suite::root().join("target"));
    let dir = target.join("criterion").join("c2path-counts");
    let file = dir.join(format!("{name}.json"));
    let mut all: serde_json::Map<String, serde_json::Value> = std::fs::read_to_string(&file)
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default();
    if let Some(new) = value.as_object() {
        all.extend(new.clone());
    }
    if std::fs::create_dir_all(&dir).is_ok() {
        let _ = std::fs::write(file, serde_json::Value::Object(all).to_string());
    }
}

criterion_group! {
    name = benches;
    config = cpu::config();
    targets = bench_astar
}
criterion_main!(benches);
