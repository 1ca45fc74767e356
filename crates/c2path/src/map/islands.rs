//! The map's islands: the connected sets of non-free cells that do not touch the map's
//! border, one point in each. Two paths between the same ends that pass every island on the
//! same side are homotopic (one can be deformed into the other without crossing an
//! obstacle): the loop of the one and the other reversed winds around no island. A path
//! cannot wind around an obstacle that touches the border, as it stays inside the map.

use nalgebra::Point2;

use super::grid::OccupancyGrid;

/// The most (island, loop edge) pairs [`Islands::same_side`] tests before it gives up.
const MAX_TESTS: usize = 1 << 20;

/// A row run of non-free cells: x from, x to (exclusive), its union–find index.
type Run = (usize, usize, u32);

/// One point inside each island of a map, sorted by x.
#[derive(Debug, Clone, Default)]
pub(crate) struct Islands {
    points: Vec<Point2<f64>>,
}

impl Islands {
    /// The islands of `grid`: its non-free cells joined where they share an edge or a
    /// corner (a disk passes neither between), found by union–find over the row runs of
    /// non-free cells (one index per run, at most half the cells).
    pub(crate) fn new(grid: &OccupancyGrid) -> Islands {
        let (w, h) = (grid.width(), grid.height());
        // Per run: its union–find parent, first cell and whether its set touches the border.
        let mut parent: Vec<u32> = Vec::new();
        let mut first: Vec<(u32, u32)> = Vec::new();
        let mut border: Vec<bool> = Vec::new();
        // The previous row's runs and this row's: [x0, x1) and the run index.
        let mut above: Vec<Run> = Vec::new();
        let mut row_runs: Vec<Run> = Vec::new();
        for iy in 0..h {
            row_runs.clear();
            let mut j = 0;
            for (x0, ix) in grid.blocked_runs(iy) {
                // (A map has at most 2²⁴ cells: run indices fit in u32.)
                let id = parent.len() as u32;
                parent.push(id);
                first.push((x0 as u32, iy as u32));
                border.push(x0 == 0 || ix == w || iy == 0 || iy + 1 == h);
                // The runs above that share an edge or a corner: x0' ≤ x1 and x1' ≥ x0.
                while j < above.len() && above[j].1 < x0 {
                    j += 1;
                }
                let mut k = j;
                while k < above.len() && above[k].0 <= ix {
                    union(&mut parent, &mut border, id, above[k].2);
                    k += 1;
                }
                // The last run above that touched this one may touch the next as well.
                j = k.saturating_sub(1).max(j);
                row_runs.push((x0, ix, id));
            }
            std::mem::swap(&mut above, &mut row_runs);
        }
        let (o, res) = (grid.origin(), grid.resolution());
        let mut points: Vec<Point2<f64>> = (0..parent.len() as u32)
            .filter(|&i| find(&mut parent, i) == i && !border[i as usize])
            .map(|i| {
                let (x, y) = first[i as usize];
                Point2::new(
                    o.x + (f64::from(x) + 0.5) * res,
                    o.y + (f64::from(y) + 0.5) * res,
                )
            })
            .collect();
        points.sort_by(|a, b| a.x.total_cmp(&b.x));
        Islands { points }
    }

    /// How many islands the map has.
    #[cfg(test)]
    pub(crate) fn len(&self) -> usize {
        self.points.len()
    }

    /// Whether the paths `p` and `q` (polylines with the same first and the same last point,
    /// both through free cells) pass every island on the same side: the loop `p`, then `q`
    /// backwards, winds around none. `None` where that would take more than [`MAX_TESTS`]
    /// tests (many islands within the loop's bounding box).
    pub(crate) fn same_side(&self, p: &[Point2<f64>], q: &[Point2<f64>]) -> Option<bool> {
        let edges = p.len() + q.len();
        let (mut lo, mut hi) = (Point2::new(f64::INFINITY, f64::INFINITY), Point2::origin());
        hi.x = f64::NEG_INFINITY;
        hi.y = f64::NEG_INFINITY;
        for v in p.iter().chain(q) {
            lo = lo.inf(v);
            hi = hi.sup(v);
        }
        let start = self.points.partition_point(|c| c.x < lo.x);
        let end = self.points.partition_point(|c| c.x <= hi.x);
        let inside = self.points[start..end]
            .iter()
            .filter(|c| c.y >= lo.y && c.y <= hi.y);
        let mut tests = 0usize;
        for c in inside {
            tests += edges;
            if tests > MAX_TESTS {
                return None;
            }
            let around = winding(p.windows(2).map(|e| (e[0], e[1])), *c)
                - winding(q.windows(2).map(|e| (e[0], e[1])), *c);
            if around != 0 {
                return Some(false);
            }
        }
        Some(true)
    }
}

/// The signed number of times the edges cross the horizontal ray from `c` towards +x,
/// upwards +1, downwards −1 (the winding number of a closed loop of them around `c`).
fn winding(edges: impl Iterator<Item = (Point2<f64>, Point2<f64>)>, c: Point2<f64>) -> i64 {
    let mut n = 0;
    for (a, b) in edges {
        let left = (b - a).perp(&(c - a));
        if a.y <= c.y {
            if b.y > c.y && left > 0.0 {
                n += 1;
            }
        } else if b.y <= c.y && left < 0.0 {
            n -= 1;
        }
    }
    n
}

/// The root of run `i`'s set (path halving).
fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        let up = parent[parent[i as usize] as usize];
        parent[i as usize] = up;
        i = up;
    }
    i
}

/// Joins the sets of runs `a` and `b`.
fn union(parent: &mut [u32], border: &mut [bool], a: u32, b: u32) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        let (keep, gone) = (ra.min(rb), ra.max(rb));
        parent[gone as usize] = keep;
        border[keep as usize] |= border[gone as usize];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Occupancy;

    /// A free 20 × 10 map of 1 m cells with the given cells blocked.
    fn map(blocked: &[(usize, usize)]) -> OccupancyGrid {
        let mut g =
            OccupancyGrid::new(20, 10, 1.0, Point2::origin(), vec![Occupancy::Free; 200]).unwrap();
        for &(x, y) in blocked {
            g.set(x, y, Occupancy::Occupied);
        }
        g
    }

    fn pts(v: &[(f64, f64)]) -> Vec<Point2<f64>> {
        v.iter().map(|&(x, y)| Point2::new(x, y)).collect()
    }

    #[test]
    fn islands_join_across_edges_and_corners_and_skip_the_border() {
        // Two cells touching at a corner are one island; a cell on the border is none; a
        // U of cells (rows joined only through the row below) is one.
        let g = map(&[
            (3, 3),
            (4, 4),
            (0, 5),
            (10, 3),
            (10, 4),
            (10, 5),
            (11, 3),
            (12, 3),
            (12, 4),
            (12, 5),
            (16, 7),
        ]);
        let islands = Islands::new(&g);
        assert_eq!(islands.len(), 3);
        assert_eq!(Islands::new(&map(&[])).len(), 0);
        // A diagonal chain from the border is joined to the border all along.
        let chain: Vec<(usize, usize)> = (0..6).map(|i| (5 + i, i)).collect();
        assert_eq!(Islands::new(&map(&chain)).len(), 0);
    }

    #[test]
    fn paths_on_the_same_side_of_every_island_and_on_opposite_sides() {
        // One island at cells (9..11, 4..6): [9, 11] × [4, 6] in metres.
        let blocked: Vec<(usize, usize)> =
            (9..11).flat_map(|x| (4..6).map(move |y| (x, y))).collect();
        let islands = Islands::new(&map(&blocked));
        assert_eq!(islands.len(), 1);
        let below = pts(&[(2.0, 5.0), (8.0, 2.0), (12.0, 2.0), (18.0, 5.0)]);
        let below_too = pts(&[(2.0, 5.0), (10.0, 1.0), (18.0, 5.0)]);
        let above = pts(&[(2.0, 5.0), (10.0, 8.0), (18.0, 5.0)]);
        assert_eq!(islands.same_side(&below, &below_too), Some(true));
        assert_eq!(islands.same_side(&below, &above), Some(false));
        assert_eq!(islands.same_side(&above, &below), Some(false));
        assert_eq!(islands.same_side(&above, &above), Some(true));
        // A path looping once round the island and back to where it started.
        let round = pts(&[
            (2.0, 5.0),
            (8.0, 2.0),
            (12.0, 2.0),
            (12.0, 8.0),
            (8.0, 8.0),
            (8.0, 3.0),
            (12.0, 2.5),
            (18.0, 5.0),
        ]);
        assert_eq!(islands.same_side(&below, &round), Some(false));
        // Both on the same side of a second island far from the loop's box.
        let blocked: Vec<(usize, usize)> = blocked.into_iter().chain([(16, 8)]).collect();
        let islands = Islands::new(&map(&blocked));
        assert_eq!(islands.len(), 2);
        assert_eq!(islands.same_side(&below, &below_too), Some(true));
        assert_eq!(islands.same_side(&below, &above), Some(false));
    }
}
