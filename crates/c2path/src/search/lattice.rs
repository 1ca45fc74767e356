//! The search lattice: which robot-window positions of a map are feasible, and snapping to them.

use std::sync::{Mutex, PoisonError};

use nalgebra::{Point2, Vector2};

use super::astar::Scratch;
use super::jps::BitLines;
use super::{LatticePath, SearchAlgorithm, Searcher};
use crate::error::{End, Error, Result, positive};
use crate::map::{MAX_MAP_CELLS, OccupancyGrid};

/// The largest number of search cells a lattice may have (the same bound as for maps).
pub const MAX_LATTICE_CELLS: usize = MAX_MAP_CELLS;

/// The largest window side `k` (cells); a larger one means a cell size absurdly small for
/// the robot.
pub const MAX_WINDOW: usize = 1024;

/// How far (in cells) a start or goal position may be from the window position it snaps to.
pub const SNAP_RADIUS_CELLS: f64 = 2.0;

/// A window position: its lower-left search cell `[i, j]`.
pub type Node = [usize; 2];

/// The search lattice of one map for one robot size: which window positions are feasible.
#[derive(Debug)]
pub struct SearchLattice {
    origin: Point2<f64>,
    map_size: Vector2<f64>,
    cell_size: f64,
    window: usize,
    /// Window positions along x and y.
    pub(super) nx: usize,
    pub(super) ny: usize,
    /// Feasibility with a one-cell blocked border: node `(i, j)` is at `(j + 1)·(nx + 2) + i + 1`,
    /// so the searches never test bounds.
    pub(super) feasible: Vec<bool>,
    /// The same, packed 64 per word by rows and by columns, for the jump scans of JPS.
    pub(super) rows: BitLines,
    pub(super) cols: BitLines,
    /// The buffers of the latest search, reused by the next (a planner re-plans on the same
    /// lattices: allocating and zeroing the state was 6 % of a safe re-plan); kept only for
    /// lattices of at most [`SCRATCH_NODES`] positions, so a big map's memory is as before.
    scratch: Mutex<Option<Scratch>>,
}

/// The most window positions of a lattice that keeps its search buffers between searches
/// (16 bytes each: 16 MiB).
const SCRATCH_NODES: usize = 1 << 20;

impl Clone for SearchLattice {
    fn clone(&self) -> Self {
        SearchLattice {
            origin: self.origin,
            map_size: self.map_size,
            cell_size: self.cell_size,
            window: self.window,
            nx: self.nx,
            ny: self.ny,
            feasible: self.feasible.clone(),
            rows: self.rows.clone(),
            cols: self.cols.clone(),
            scratch: Mutex::new(None),
        }
    }
}

impl SearchLattice {
    /// The paper's window lattice for a disk robot of radius `robot_radius` on cells of side
    /// `cell_size` (the paper uses `cell_size = robot_radius`).
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::OutOfRange`] for a radius or cell size that is not a
    /// positive number; [`Error::MapTooLarge`] if the cell size makes more than
    /// [`MAX_LATTICE_CELLS`] cells or a window wider than [`MAX_WINDOW`] cells;
    /// [`Error::EmptyMap`] if the robot does not fit in the map at all.
    pub fn new(grid: &OccupancyGrid, robot_radius: f64, cell_size: f64) -> Result<Self> {
        Self::with_margin(grid, robot_radius, cell_size, 0.0)
    }

    /// [`SearchLattice::new`] with every search cell inflated by `margin` metres on each side
    /// before the overlap test: a cell is blocked if any map pixel, or the outside of the map,
    /// comes within `margin` of it (in the max-norm, which contains the Euclidean disk). The
    /// robot disk at a feasible window position then clears the obstacles by at least
    /// `margin`, and so does the disk swept along every lattice move. `margin = 0` is the
    /// paper's lattice.
    ///
    /// # Errors
    /// As [`SearchLattice::new`], plus [`Error::OutOfRange`] for a negative or non-finite
    /// margin or one larger than the robot radius.
    pub fn with_margin(
        grid: &OccupancyGrid,
        robot_radius: f64,
        cell_size: f64,
        margin: f64,
    ) -> Result<Self> {
        crate::error::finite("safety margin", margin)?;
        if margin < 0.0 || margin > robot_radius.abs() {
            return Err(Error::OutOfRange {
                name: "safety margin",
                value: margin,
                expected: "must be in [0, robot radius]",
            });
        }
        positive("robot radius", robot_radius)?;
        positive("cell size", cell_size)?;
        let ratio = 2.0 * robot_radius / cell_size;
        if !ratio.is_finite() || ratio > MAX_WINDOW as f64 {
            return Err(Error::OutOfRange {
                name: "cell size",
                value: cell_size,
                expected: "the robot may span at most 1024 cells",
            });
        }
        // k = ⌈2r/c⌉, forgiving the rounding error of a ratio that is a whole number.
        let k = ((ratio - 1e-9).ceil() as usize).max(1);
        let res = grid.resolution();
        let count = |pixels: usize| (pixels as f64 * res / cell_size + 1e-9).floor();
        let (cx, cy) = (count(grid.width()), count(grid.height()));
        if cx * cy > MAX_LATTICE_CELLS as f64 {
            return Err(Error::MapTooLarge {
                cells: (cx * cy).min(u128::MAX as f64) as u128,
                limit: MAX_LATTICE_CELLS,
            });
        }
        let (cx, cy) = (cx as usize, cy as usize);
        // Blocked pixels → blocked search cells, through a summed-area table of the pixels.
        let pixels = SummedArea::new(grid.width(), grid.height(), |x, y| !grid.is_free(x, y));
        // The pixel range a cell overlaps with positive area, after inflating it by the margin;
        // `None` if the inflated cell reaches outside the map (which counts as blocked).
        let span = |i: usize, limit: usize| {
            let (a, b) = (
                i as f64 * cell_size - margin,
                (i + 1) as f64 * cell_size + margin,
            );
            if margin > 0.0 && (a < 0.0 || b > limit as f64 * res) {
                return None;
            }
            let lo = (a / res + 1e-9).floor().max(0.0) as usize;
            let hi = (b / res - 1e-9).ceil().max(0.0) as usize;
            Some((lo.min(limit), hi.clamp(lo.min(limit), limit)))
        };
        let xs: Vec<_> = (0..cx).map(|i| span(i, grid.width())).collect();
        let ys: Vec<_> = (0..cy).map(|j| span(j, grid.height())).collect();
        let cells = SummedArea::new(cx, cy, |i, j| match (xs[i], ys[j]) {
            (Some((x0, x1)), Some((y0, y1))) => pixels.sum(x0, y0, x1, y1) > 0,
            _ => true,
        });
        Self::from_cells(grid, cell_size, k, cx, cy, &cells)
    }

    /// The point-robot lattice of the MovingAI benchmarks: `k = 1`, one search cell per map
    /// cell, nodes at cell centres. Path costs are then octile lengths in map cells times the
    /// resolution.
    pub fn point_robot(grid: &OccupancyGrid) -> Self {
        let (w, h) = (grid.width(), grid.height());
        let cells = SummedArea::new(w, h, |x, y| !grid.is_free(x, y));
        Self::from_cells(grid, grid.resolution(), 1, w, h, &cells)
            .expect("a grid always has at least one cell")
    }

    fn from_cells(
        grid: &OccupancyGrid,
        cell_size: f64,
        k: usize,
        cx: usize,
        cy: usize,
        blocked: &SummedArea,
    ) -> Result<Self> {
        if cx < k || cy < k {
            return Err(Error::EmptyMap {
                reason: "the robot's search window is larger than the map",
            });
        }
        let (nx, ny) = (cx - k + 1, cy - k + 1);
        let stride = nx + 2;
        let mut feasible = vec![false; stride * (ny + 2)];
        for j in 0..ny {
            let row = &mut feasible[(j + 1) * stride + 1..(j + 1) * stride + 1 + nx];
            for (i, f) in row.iter_mut().enumerate() {
                *f = blocked.sum(i, j, i + k, j + k) == 0;
            }
        }
        let rows = BitLines::new(ny + 2, stride, |line, pos| feasible[line * stride + pos]);
        let cols = BitLines::new(stride, ny + 2, |line, pos| feasible[pos * stride + line]);
        Ok(SearchLattice {
            origin: grid.origin(),
            map_size: grid.size(),
            cell_size,
            window: k,
            nx,
            ny,
            feasible,
            rows,
            cols,
            scratch: Mutex::new(None),
        })
    }

    /// The search cell side `c`, in metres.
    pub fn cell_size(&self) -> f64 {
        self.cell_size
    }

    /// The window side `k`, in cells.
    pub fn window(&self) -> usize {
        self.window
    }

    /// Window positions along x and y.
    pub fn dimensions(&self) -> (usize, usize) {
        (self.nx, self.ny)
    }

    /// True if the window at `node` lies on free cells.
    pub fn is_feasible(&self, node: Node) -> bool {
        node[0] < self.nx && node[1] < self.ny && self.feasible[self.index(node)]
    }

    /// The padded index of an in-range node.
    pub(super) fn index(&self, node: Node) -> usize {
        (node[1] + 1) * (self.nx + 2) + node[0] + 1
    }

    /// The node of a padded index.
    pub(super) fn node(&self, index: usize) -> Node {
        let stride = self.nx + 2;
        [index % stride - 1, index / stride - 1]
    }

    /// Feasibility at padded coordinates (the border is infeasible).
    pub(super) fn free_at(&self, x: usize, y: usize) -> bool {
        self.feasible[y * (self.nx + 2) + x]
    }
    /// Number of feasible window positions.
    pub fn feasible_count(&self) -> usize {
        self.feasible.iter().filter(|&&f| f).count()
    }

    /// World position of the window at `node`: `origin + c·(i + k/2, j + k/2)`.
    pub fn position(&self, node: Node) -> Point2<f64> {
        let half = self.window as f64 / 2.0;
        self.origin
            + Vector2::new(
                (node[0] as f64 + half) * self.cell_size,
                (node[1] as f64 + half) * self.cell_size,
            )
    }

    /// The feasible window position nearest to `p`, if one lies within
    /// [`SNAP_RADIUS_CELLS`] cells (ties broken by lower `j`, then lower `i`).
    pub fn snap(&self, p: Point2<f64>) -> Option<Node> {
        if !(p.x.is_finite() && p.y.is_finite()) {
            return None;
        }
        let half = self.window as f64 / 2.0;
        let q = (p - self.origin) / self.cell_size - Vector2::new(half, half);
        let reach = SNAP_RADIUS_CELLS;
        let range = |v: f64, n: usize| {
            let lo = (v - reach).ceil().max(0.0);
            let hi = (v + reach).floor().min(n as f64 - 1.0);
            (lo as usize, hi as isize)
        };
        let ((i0, i1), (j0, j1)) = (range(q.x, self.nx), range(q.y, self.ny));
        let mut best: Option<(f64, Node)> = None;
        for j in j0..=j1.max(-1) as usize {
            if j1 < 0 {
                break;
            }
            for i in i0..=i1.max(-1) as usize {
                if i1 < 0 || !self.is_feasible([i, j]) {
                    continue;
                }
                let d = (q - Vector2::new(i as f64, j as f64)).norm();
                if d <= reach + 1e-9 && best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, [i, j]));
                }
            }
        }
        best.map(|(_, n)| n)
    }

    /// An optimal lattice path between two world positions: both are snapped to their
    /// nearest feasible window position, then [`Searcher::astar`] connects them.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite coordinate; [`Error::OutsideMap`] if a
    /// position is off the map; [`Error::Blocked`] if no feasible window lies within
    /// [`SNAP_RADIUS_CELLS`] of it; [`Error::NoPath`] if the goal is unreachable.
    pub fn find_path(&self, start: Point2<f64>, goal: Point2<f64>) -> Result<LatticePath> {
        self.find_path_with(start, goal, SearchAlgorithm::AStar)
    }

    /// [`SearchLattice::find_path`] by the search `algorithm`: the same snapping and errors,
    /// and the same optimal cost for either algorithm.
    ///
    /// # Errors
    /// As [`SearchLattice::find_path`].
    pub fn find_path_with(
        &self,
        start: Point2<f64>,
        goal: Point2<f64>,
        algorithm: SearchAlgorithm,
    ) -> Result<LatticePath> {
        let s = self.snap_end(start, End::Start)?;
        let g = self.snap_end(goal, End::Goal)?;
        // A search panicking elsewhere while holding the lock leaves no buffers to reuse.
        let taken = self
            .scratch
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .take();
        let mut searcher = Searcher::with_scratch(self, taken);
        let path = searcher.search(algorithm, s, g);
        if self.feasible.len() <= SCRATCH_NODES {
            *self.scratch.lock().unwrap_or_else(PoisonError::into_inner) =
                Some(searcher.into_scratch());
        }
        path
    }

    fn snap_end(&self, p: Point2<f64>, end: End) -> Result<Node> {
        let name = match end {
            End::Start => "start position",
            End::Goal => "goal position",
        };
        crate::error::finite(name, p.x)?;
        crate::error::finite(name, p.y)?;
        let d = p - self.origin;
        if d.x < 0.0 || d.y < 0.0 || d.x > self.map_size.x || d.y > self.map_size.y {
            return Err(Error::OutsideMap {
                end,
                x: p.x,
                y: p.y,
            });
        }
        self.snap(p).ok_or(Error::Blocked {
            end,
            x: p.x,
            y: p.y,
        })
    }
}

/// A summed-area table of a boolean grid: O(1) counts of true cells in any rectangle.
struct SummedArea {
    w: usize,
    sums: Vec<u32>,
}

impl SummedArea {
    fn new(w: usize, h: usize, f: impl Fn(usize, usize) -> bool) -> Self {
        let stride = w + 1;
        let mut sums = vec![0u32; stride * (h + 1)];
        for y in 0..h {
            let mut row = 0u32;
            for x in 0..w {
                row += u32::from(f(x, y));
                sums[(y + 1) * stride + x + 1] = sums[y * stride + x + 1] + row;
            }
        }
        SummedArea { w, sums }
    }

    /// Count of true cells in `[x0, x1) × [y0, y1)`.
    fn sum(&self, x0: usize, y0: usize, x1: usize, y1: usize) -> u32 {
        let s = self.w + 1;
        let at = |x: usize, y: usize| self.sums[y * s + x];
        at(x1, y1) + at(x0, y0) - at(x0, y1) - at(x1, y0)
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// A grid from rows of `.` (free) and `#` (blocked), the top row first.
    pub(crate) fn grid(rows: &[&str], res: f64) -> OccupancyGrid {
        let blocked = rows.iter().rev().flat_map(|r| r.chars().map(|c| c == '#'));
        OccupancyGrid::from_blocked(rows[0].len(), rows.len(), res, Point2::origin(), blocked)
            .unwrap()
    }

    #[test]
    fn window_of_the_paper_is_two_cells_on_vertices() {
        // 8×6 pixels of 0.1 m, robot r = 0.2, c = 0.2: 4×3 cells, k = 2.
        let g = grid(
            &[
                "........", "........", "....#...", "........", "........", "........",
            ],
            0.1,
        );
        let lat = SearchLattice::new(&g, 0.2, 0.2).unwrap();
        assert_eq!(lat.window(), 2);
        assert_eq!(lat.dimensions(), (3, 2));
        // The '#' is pixel (4, 3) → cell (2, 1). Windows containing it: i ∈ {1, 2}, j ∈ {0, 1}.
        for (node, ok) in [
            ([0, 0], true),
            ([0, 1], true),
            ([1, 0], false),
            ([2, 1], false),
        ] {
            assert_eq!(lat.is_feasible(node), ok, "{node:?}");
        }
        assert!((lat.position([0, 0]) - Point2::new(0.2, 0.2)).norm() < 1e-12);
        // Odd k puts the node on a cell centre.
        let lat3 = SearchLattice::new(&g, 0.25, 0.2).unwrap();
        assert_eq!(lat3.window(), 3);
        assert!((lat3.position([0, 0]) - Point2::new(0.3, 0.3)).norm() < 1e-12);
    }

    #[test]
    fn partial_pixel_overlap_blocks_a_cell() {
        // Cells of 0.15 m over pixels of 0.1 m: cell 0 = [0, 0.15) overlaps pixels 0 and 1,
        // cell 1 = [0.15, 0.30) overlaps pixels 1 and 2; the partial cell [0.30, 0.40) is
        // dropped. Pixel 3 touches no kept cell; pixel 2 blocks cell 1.
        let lat = |row: &str| SearchLattice::new(&grid(&[row, row, row], 0.1), 0.05, 0.15);
        let free_end = lat("...#").unwrap();
        assert_eq!(free_end.window(), 1);
        assert_eq!(free_end.dimensions(), (2, 2));
        assert!(free_end.is_feasible([0, 0]) && free_end.is_feasible([1, 0]));
        let blocked = lat("..#.").unwrap();
        assert!(blocked.is_feasible([0, 0]) && !blocked.is_feasible([1, 0]));
    }

    #[test]
    fn margin_inflates_cells_and_blocks_the_border() {
        // 14×10 pixels of 0.1 m; r = c = 0.2: 7×5 cells, 6×4 windows.
        let free = vec![".............."; 10];
        let mut walled = free.clone();
        walled[4] = ".......#......"; // pixel (7, 5): cell (3, 2)
        let count = |rows: &[&str], m: f64| {
            SearchLattice::with_margin(&grid(rows, 0.1), 0.2, 0.2, m)
                .unwrap()
                .feasible_count()
        };
        assert_eq!(count(&free, 0.0), 24);
        // With a 5 cm margin the border cells leave the map: windows over cells 1..=5 × 1..=3.
        assert_eq!(count(&free, 0.05), 8);
        // The wall blocks 4 windows of the plain lattice; inflated, cells (3|4, 2|3) overlap
        // it, which leaves windows (1, 1) and (1, 2).
        assert_eq!(count(&walled, 0.0), 20);
        assert_eq!(count(&walled, 0.05), 2);
        let lat = SearchLattice::with_margin(&grid(&walled, 0.1), 0.2, 0.2, 0.05).unwrap();
        assert!(lat.is_feasible([1, 1]) && lat.is_feasible([1, 2]) && !lat.is_feasible([2, 1]));
        let g = grid(&free, 0.1);
        assert!(SearchLattice::with_margin(&g, 0.2, 0.2, -0.1).is_err());
        assert!(SearchLattice::with_margin(&g, 0.2, 0.2, 0.3).is_err());
        assert!(SearchLattice::with_margin(&g, 0.2, 0.2, f64::NAN).is_err());
    }

    #[test]
    fn snapping_and_end_errors() {
        let g = grid(&["....", "....", "....", "...#"], 1.0);
        let lat = SearchLattice::point_robot(&g);
        assert_eq!(lat.snap(Point2::new(0.4, 0.4)), Some([0, 0]));
        // The blocked corner cell snaps to a free neighbour within 2 cells.
        let n = lat.snap(Point2::new(3.5, 0.5)).unwrap();
        assert!(lat.is_feasible(n));
        assert!(matches!(
            lat.find_path(Point2::new(-1.0, 0.5), Point2::new(1.5, 1.5)),
            Err(Error::OutsideMap {
                end: End::Start,
                ..
            })
        ));
        assert!(matches!(
            lat.find_path(Point2::new(0.5, 0.5), Point2::new(f64::NAN, 1.5)),
            Err(Error::NonFinite { .. })
        ));
        let walls = grid(&["#####", "#####", "#####", "#####", "....."], 1.0);
        let lat = SearchLattice::point_robot(&walls);
        assert!(matches!(
            lat.find_path(Point2::new(2.5, 0.5), Point2::new(2.5, 4.5)),
            Err(Error::Blocked { end: End::Goal, .. })
        ));
    }

    #[test]
    fn bad_parameters() {
        let g = grid(&["...."], 1.0);
        assert!(SearchLattice::new(&g, 0.0, 1.0).is_err());
        assert!(SearchLattice::new(&g, 1.0, f64::NAN).is_err());
        assert!(matches!(
            SearchLattice::new(&g, 1.0, 1e-9),
            Err(Error::OutOfRange { .. })
        ));
        assert!(matches!(
            SearchLattice::new(&g, 1e-9, 1e-9),
            Err(Error::MapTooLarge { .. })
        ));
        assert!(matches!(
            SearchLattice::new(&g, 5.0, 1.0),
            Err(Error::EmptyMap { .. })
        ));
    }

    /// A lattice reuses its search buffers: every search on it, in any order, with either
    /// algorithm, finds exactly the path of a fresh searcher (oracle: `Searcher::new` on the
    /// same lattice), including after failures (blocked ends, no path).
    #[test]
    fn reused_buffers_find_what_fresh_ones_do() {
        let g = grid(
            &[
                "..........#.........",
                "..####....#...###...",
                "..#.......#.....#...",
                "..#...#########.#...",
                "......#.........#...",
                "####..#..######.....",
                "......#.......#..##.",
                "..#####..###..#.####",
                "..........#.....#...",
                "######....#..####...",
            ],
            0.1,
        );
        let lat = SearchLattice::point_robot(&g);
        let mut rng = fastrand::Rng::with_seed(14);
        let mut found = 0;
        for _ in 0..400 {
            let mut p = || Point2::new(rng.f64() * 2.0, rng.f64() * 1.0);
            let (a, b) = (p(), p());
            let algorithm = if rng.bool() {
                SearchAlgorithm::Jps
            } else {
                SearchAlgorithm::AStar
            };
            let reused = lat.find_path_with(a, b, algorithm);
            let fresh = match (lat.snap_end(a, End::Start), lat.snap_end(b, End::Goal)) {
                (Ok(s), Ok(t)) => Searcher::new(&lat).search(algorithm, s, t),
                (Err(e), _) | (_, Err(e)) => Err(e),
            };
            found += usize::from(fresh.is_ok());
            assert_eq!(format!("{reused:?}"), format!("{fresh:?}"), "{a} → {b}");
        }
        // Both outcomes occur (the pocket at the bottom right is closed).
        assert!(found > 100 && found < 400, "{found}");
    }
}
