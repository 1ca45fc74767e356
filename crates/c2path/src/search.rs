//! Stage 2: A\* over the paper's searching window (section II.B).
//!
//! Search cells of side `c` are laid from the map origin; a cell is blocked if any map pixel
//! overlapping it with positive area is not free. The robot occupies a window of `k × k`
//! cells, `k = ⌈2r/c⌉` (k = 2 for the paper's `c = r`): the robot disk fits inside the
//! window. A window position is identified by its lower-left cell `(i, j)`; its world position
//! is `origin + c·(i + k/2, j + k/2)`: a lattice vertex for even `k`, a cell centre for odd
//! `k`. The window moves one cell at a time to its 8 neighbours (cost `c` straight, `c√2`
//! diagonal); a diagonal move also needs both orthogonal neighbour windows feasible, so the
//! window never cuts a corner and the swept disk stays inside free cells.
//!
//! The set of feasible windows is an erosion of the free cells by the window, computed once
//! per lattice in O(cells) with a summed-area table.

use nalgebra::{Point2, Vector2};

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
#[derive(Debug, Clone)]
pub struct SearchLattice {
    origin: Point2<f64>,
    map_size: Vector2<f64>,
    cell_size: f64,
    window: usize,
    /// Window positions along x and y.
    nx: usize,
    ny: usize,
    /// Feasibility with a one-cell blocked border: node `(i, j)` is at `(j + 1)·(nx + 2) + i + 1`,
    /// so the searches never test bounds.
    feasible: Vec<bool>,
    /// The same, packed 64 per word by rows and by columns, for the jump scans of JPS.
    rows: BitLines,
    cols: BitLines,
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
    fn index(&self, node: Node) -> usize {
        (node[1] + 1) * (self.nx + 2) + node[0] + 1
    }

    /// The node of a padded index.
    fn node(&self, index: usize) -> Node {
        let stride = self.nx + 2;
        [index % stride - 1, index / stride - 1]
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
        Searcher::new(self).search(algorithm, s, g)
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

/// A lattice path found by A\*.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LatticePath {
    /// The window positions from start to goal.
    pub nodes: Vec<Node>,
    /// Their world positions.
    pub positions: Vec<Point2<f64>>,
    /// The path cost (its length along the lattice), in metres.
    pub cost: f64,
    /// Nodes expanded by the search.
    pub expanded: usize,
}

impl LatticePath {
    /// The waypoint list for the smoother: `start`, the lattice positions, `goal`.
    ///
    /// A point equal to its predecessor is not repeated, and the first (last) lattice position
    /// is dropped if it is closer than `c/2` to `start` (`goal`): a tiny first or last chord
    /// would make a huge curvature spike.
    pub fn waypoints(
        &self,
        start: Point2<f64>,
        goal: Point2<f64>,
        cell_size: f64,
    ) -> Vec<Point2<f64>> {
        let mut inner: &[Point2<f64>] = &self.positions;
        if inner
            .first()
            .is_some_and(|p| (p - start).norm() < cell_size / 2.0)
        {
            inner = &inner[1..];
        }
        if inner
            .last()
            .is_some_and(|p| (p - goal).norm() < cell_size / 2.0)
        {
            inner = &inner[..inner.len() - 1];
        }
        let mut out: Vec<Point2<f64>> = Vec::with_capacity(inner.len() + 2);
        for &p in std::iter::once(&start)
            .chain(inner)
            .chain(std::iter::once(&goal))
        {
            if out.last() != Some(&p) {
                out.push(p);
            }
        }
        out
    }
}

/// Which search [`Searcher::search`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
#[non_exhaustive]
pub enum SearchAlgorithm {
    /// A\* over every window position (the paper's search).
    #[default]
    AStar,
    /// Jump Point Search.
    Jps,
}

impl SearchAlgorithm {
    /// Every algorithm.
    pub const ALL: [SearchAlgorithm; 2] = [SearchAlgorithm::AStar, SearchAlgorithm::Jps];

    /// The lowercase name used by the CLI and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            SearchAlgorithm::AStar => "astar",
            SearchAlgorithm::Jps => "jps",
        }
    }
}

/// Reusable search state for one lattice: one 16-byte record per window position (path cost
/// as exact move counts, the way back, generation stamp), reset in O(1) per query by a
/// generation counter, and open lists (A\*'s calendar queue, JPS's 4-ary heap) that keep their
/// allocations across queries.
///
/// Path costs are kept as the exact pair (straight moves, diagonal moves), so two paths of the
/// same real length always compare equal and ties are broken by the rule, not by rounding.
#[derive(Debug)]
pub struct Searcher<'a> {
    lattice: &'a SearchLattice,
    state: Vec<NodeState>,
    generation: u32,
    /// The open list of JPS, whose f steps are unbounded.
    heap: MinHeap,
    /// The open list of A\*.
    buckets: BucketQueue,
    /// Open nodes whose f equals the f being expanded: they are next anyway, so they skip the
    /// open list (a LIFO, so ties go depth-first).
    ties: Vec<u32>,
}

/// Search state of one node. All zeros (stamp 0: no generation yet) is the initial state,
/// so the states are allocated zeroed and a big lattice's pages are only touched where the
/// search goes.
#[derive(Debug, Clone, Copy, Default, bytemuck::Zeroable)]
struct NodeState {
    /// Straight and diagonal moves of the best path found so far.
    straight: u32,
    diagonal: u32,
    /// The way back. A\*: the index in [`MOVES`] of the move that reached the node
    /// ([`NO_MOVE`] at the start); JPS: the padded index of the previous jump point.
    parent: u32,
    /// `2·generation` = open (the other fields are valid), `2·generation + 1` = closed.
    stamp: u32,
}

/// The node A\* is expanding, and what relaxing one of its moves needs.
struct Expanded {
    g: (u32, u32),
    f: (u32, u32),
    open: u32,
    closed: u32,
    goal: (usize, usize),
}

impl Expanded {
    /// Relaxes the unit move `MOVES[link]` to `m` (at padded coordinates `xy`).
    #[inline(always)]
    fn relax(
        &self,
        state: &mut [NodeState],
        queue: &mut BucketQueue,
        ties: &mut Vec<u32>,
        m: usize,
        xy: (usize, usize),
        link: u32,
    ) {
        let diagonal = link >= 4;
        let st = state[m];
        let (a, b) = self.g;
        let (na, nb) = if diagonal { (a, b + 1) } else { (a + 1, b) };
        let ng = octile(na, nb);
        // Open or closed in this generation (`closed = open | 1`): a closed node's g is already
        // optimal, so the same test rejects it.
        if st.stamp | 1 == self.closed && ng >= octile(st.straight, st.diagonal) {
            return;
        }
        state[m] = NodeState {
            straight: na,
            diagonal: nb,
            parent: link,
            stamp: self.open,
        };
        let (ha, hb) = heuristic(xy.0, xy.1, self.goal);
        let nf = (na + ha, nb + hb);
        if nf == self.f {
            ties.push(m as u32);
        } else {
            queue.push(octile(nf.0, nf.1), m as u32);
        }
    }
}

/// The length `a + b√2` of `a` straight and `b` diagonal moves, in cells.
///
/// Exact comparisons: for move counts below 2²⁴ (the lattice bound) two different pairs differ
/// by more than 10⁻⁸ while the rounding error is below 10⁻⁸, and equal pairs give equal floats.
fn octile(a: u32, b: u32) -> f64 {
    f64::from(a) + f64::from(b) * SQRT2
}

/// The key of JPS's heap: smaller `f` first, then larger `g` (deeper nodes), then smaller
/// index.
fn key(f: f64, g: f64, node: usize) -> u128 {
    // f, g ≥ 0, so their bit patterns order like the values.
    (u128::from(f.to_bits()) << 64)
        | (u128::from(!(g as f32).to_bits()) << 32)
        | (node as u128 & 0xffff_ffff)
}

/// A 4-ary min-heap of `u128` keys (shallower and more cache-friendly than a binary heap).
#[derive(Debug, Default)]
struct MinHeap {
    v: Vec<u128>,
}

impl MinHeap {
    fn clear(&mut self) {
        self.v.clear();
    }

    fn push(&mut self, x: u128) {
        let mut i = self.v.len();
        self.v.push(x);
        while i > 0 {
            let p = (i - 1) / 4;
            if self.v[p] <= x {
                break;
            }
            self.v[i] = self.v[p];
            i = p;
        }
        self.v[i] = x;
    }

    fn pop(&mut self) -> Option<u128> {
        let last = self.v.pop()?;
        let n = self.v.len();
        if n == 0 {
            return Some(last);
        }
        let top = self.v[0];
        let mut i = 0;
        loop {
            let c = 4 * i + 1;
            if c >= n {
                break;
            }
            let end = (c + 4).min(n);
            let mut m = c;
            for j in c + 1..end {
                if self.v[j] < self.v[m] {
                    m = j;
                }
            }
            if self.v[m] >= last {
                break;
            }
            self.v[i] = self.v[m];
            i = m;
        }
        self.v[i] = last;
        Some(top)
    }
}

/// Buckets per cell of f in [`BucketQueue`].
const BUCKETS_PER_CELL: f64 = 64.0;

/// Buckets in the ring of [`BucketQueue`]: more than the `2√2 · 64 + 1` that A\* can have in
/// use at once.
const BUCKETS: usize = 256;

/// The open list of A\*: a ring of buckets of f (a calendar queue) whose entries of equal f
/// form a stack (last in, first out).
///
/// A move changes f by at most `2√2` cells (its cost plus the change of the consistent
/// heuristic, each at most `√2`), and f never decreases along the search, so every open f lies
/// in `[f_min, f_min + 2√2]`: a ring of buckets `1/64` cell wide covering that window holds the
/// whole open list. A bucket holds the few distinct f values that fall in it, in increasing
/// order, each with the stack of its entries (linked through one pool, whose freed entries
/// are reused, so it holds no more entries than the open list). Popping takes the top of the
/// lowest f's stack: f in exact order, and among equal f the last pushed, which on open
/// ground is the deepest (it goes on along the tie, as ordering by larger g would). Push and
/// pop are O(1) apart from passing empty buckets, without the comparisons of a heap.
#[derive(Debug)]
struct BucketQueue {
    ring: Vec<Vec<Group>>,
    /// Stack entries: (node, next entry of the same stack or of the free list).
    pool: Vec<(u32, u32)>,
    /// First free pool entry.
    free: u32,
    /// Absolute number (`⌊f · 64⌋`) of the lowest bucket that may be non-empty.
    low: usize,
    len: usize,
}

/// The entries of one exact f: the top of their stack in [`BucketQueue::pool`].
#[derive(Debug, Clone, Copy)]
struct Group {
    f: f64,
    top: u32,
}

/// The end of a stack or of the free list.
const NIL: u32 = u32::MAX;

impl BucketQueue {
    fn new() -> Self {
        BucketQueue {
            ring: vec![Vec::new(); BUCKETS],
            pool: Vec::new(),
            free: NIL,
            low: 0,
            len: 0,
        }
    }

    fn bucket(f: f64) -> usize {
        // Through i64: 0 ≤ f < 2²⁶, and a signed conversion is one instruction where the
        // unsigned one is a branchy sequence.
        (f * BUCKETS_PER_CELL) as i64 as usize
    }

    fn clear(&mut self, f: f64) {
        if self.len > 0 {
            self.ring.iter_mut().for_each(Vec::clear);
        }
        self.pool.clear();
        self.free = NIL;
        self.len = 0;
        self.low = Self::bucket(f);
    }

    /// Adds `node` with value `f ≥` the last popped f.
    fn push(&mut self, f: f64, node: u32) {
        let b = Self::bucket(f);
        debug_assert!(
            b >= self.low && b < self.low + BUCKETS,
            "f outside the window"
        );
        let groups = &mut self.ring[b % BUCKETS];
        // Usually one group; equal f are equal floats (see `octile`).
        let i = groups.iter().position(|g| g.f >= f).unwrap_or(groups.len());
        let below = if i < groups.len() && groups[i].f == f {
            groups[i].top
        } else {
            groups.insert(i, Group { f, top: NIL });
            NIL
        };
        let e = if self.free == NIL {
            self.pool.push((node, below));
            (self.pool.len() - 1) as u32
        } else {
            let e = self.free;
            self.free = self.pool[e as usize].1;
            self.pool[e as usize] = (node, below);
            e
        };
        groups[i].top = e;
        self.len += 1;
    }

    fn pop(&mut self) -> Option<u32> {
        if self.len == 0 {
            return None;
        }
        loop {
            let groups = &mut self.ring[self.low % BUCKETS];
            if let Some(g) = groups.first_mut() {
                let e = g.top;
                let (node, below) = self.pool[e as usize];
                if below == NIL {
                    groups.remove(0);
                } else {
                    g.top = below;
                }
                self.pool[e as usize].1 = self.free;
                self.free = e;
                self.len -= 1;
                return Some(node);
            }
            self.low += 1;
        }
    }
}

const SQRT2: f64 = std::f64::consts::SQRT_2;

/// The unit moves `(dx, dy)`, in the order A\* relaxes them (it decides which of equal-f
/// successors goes first): east, west, north, south, then the diagonals NE, NW, SE, SW.
const MOVES: [(isize, isize); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (-1, 1),
    (1, -1),
    (-1, -1),
];

/// The A\* link of the start node: it was reached by no move.
const NO_MOVE: u32 = 8;

/// Moves out of a node that cannot improve what its parent already offered, by the move
/// that reached it.
///
/// A node `n` reached from `p` has `g(n) = g(p) + c(p, n)`, and `p` was expanded before `n`.
/// A neighbour `m` of `n` that is also a neighbour of `p` (or `p` itself) got at most
/// `g(p) + c(p, m)` then, which is strictly less than `g(n) + c(n, m)` by the triangle
/// inequality of the octile metric (`1 < √2 + 1`, `1 < 1 + 1`, `√2 < 1 + 1`), provided the move
/// `p → m` was allowed: always for a straight one (its target is feasible), and for a diagonal
/// one iff both straight neighbours it passes are feasible. Skipping these relaxations
/// changes nothing but the work: they would all be rejected.
#[derive(Clone, Copy)]
struct Pruning {
    /// Moves to skip in any case (bit `d` for `MOVES[d]`).
    always: u8,
    /// Moves to skip if both cells (padded offsets from `n`) are feasible: the diagonal
    /// `p → m` passes them. Unused entries have bit 0 and offset 0 (`n`, feasible).
    diagonal: [(u8, isize, isize); 2],
}

impl Pruning {
    /// The moves to skip from padded node `n` (bit `d` for `MOVES[d]`).
    fn skip(&self, feasible: &[bool], n: usize) -> u8 {
        let mut skip = self.always;
        for (bit, oa, ob) in self.diagonal {
            let passable =
                feasible[n.wrapping_add_signed(oa)] & feasible[n.wrapping_add_signed(ob)];
            skip |= bit * u8::from(passable);
        }
        skip
    }
}

/// The pruning of every arrival move and of [`NO_MOVE`], for a padded row length `stride`.
fn pruning(stride: usize) -> [Pruning; 9] {
    let at = |(dx, dy): (isize, isize)| dy * stride as isize + dx;
    let mut out = [Pruning {
        always: 0,
        diagonal: [(0, 0, 0); 2],
    }; 9];
    for (d, &(dx, dy)) in MOVES.iter().enumerate() {
        let mut k = 0;
        for (e, &(ex, ey)) in MOVES.iter().enumerate() {
            // m − p, with n − p = (dx, dy) and m − n = (ex, ey).
            let (rx, ry) = (ex + dx, ey + dy);
            if rx.abs() > 1 || ry.abs() > 1 {
                continue;
            }
            if rx == 0 || ry == 0 {
                out[d].always |= 1 << e;
            } else {
                // The diagonal p → m passes p + (rx, 0) and p + (0, ry).
                out[d].diagonal[k] = (1 << e, at((rx - dx, -dy)), at((-dx, ry - dy)));
                k += 1;
            }
        }
    }
    out
}

/// The octile heuristic to `goal` from padded coordinates, as (straight, diagonal) moves.
fn heuristic(x: usize, y: usize, goal: (usize, usize)) -> (u32, u32) {
    let (dx, dy) = (x.abs_diff(goal.0) as u32, y.abs_diff(goal.1) as u32);
    (dx.max(dy) - dx.min(dy), dx.min(dy))
}

impl<'a> Searcher<'a> {
    /// Allocates the search state for `lattice` (16 bytes per window position, zeroed: on
    /// most systems the memory is only committed where a search goes).
    pub fn new(lattice: &'a SearchLattice) -> Self {
        Searcher {
            lattice,
            state: bytemuck::zeroed_vec(lattice.feasible.len()),
            generation: 0,
            heap: MinHeap::default(),
            buckets: BucketQueue::new(),
            ties: Vec::new(),
        }
    }

    /// [`Searcher::astar`] or [`Searcher::jps`], by `algorithm`.
    ///
    /// # Errors
    /// As [`Searcher::astar`].
    pub fn search(
        &mut self,
        algorithm: SearchAlgorithm,
        start: Node,
        goal: Node,
    ) -> Result<LatticePath> {
        match algorithm {
            SearchAlgorithm::AStar => self.astar(start, goal),
            SearchAlgorithm::Jps => self.jps(start, goal),
        }
    }

    /// An optimal 8-connected path from `start` to `goal` without corner cutting, by A\* with
    /// the octile heuristic (consistent, so the first expansion of the goal is optimal). Ties
    /// are broken deterministically, last in first out: the successors that have the f of
    /// the node just expanded go next, the last found first, and among the other open nodes
    /// of the lowest f the last pushed goes first (depth-first along a tie, so on open ground
    /// A\* walks straight to the goal and expands about as few nodes as ordering by larger g).
    ///
    /// # Errors
    /// [`Error::Blocked`] if `start` or `goal` is not a feasible window position;
    /// [`Error::NoPath`] if the goal is unreachable (the search stops after expanding every
    /// reachable position: it is bounded by the lattice size).
    ///
    /// # Performance
    /// O(V) for V expanded positions in practice: the open list is a calendar queue whose push
    /// and pop do not depend on its size. No allocation once the open list has grown.
    pub fn astar(&mut self, start: Node, goal: Node) -> Result<LatticePath> {
        let (s, t) = self.begin(start, goal)?;
        let lat = self.lattice;
        let stride = lat.nx + 2;
        let goal_xy = (t % stride, t / stride);
        let (open, closed) = (2 * self.generation, 2 * self.generation + 1);
        let free = &lat.feasible[..];
        let state = &mut self.state[..];
        let (heap, ties) = (&mut self.buckets, &mut self.ties);
        let (ha, hb) = heuristic(s % stride, s / stride, goal_xy);
        heap.clear(octile(ha, hb));
        heap.push(octile(ha, hb), s as u32);
        let mut expanded = 0usize;
        let prune = pruning(stride);
        state[s].parent = NO_MOVE;
        while let Some(n) = ties.pop().or_else(|| heap.pop()) {
            let n = n as usize;
            // With a consistent heuristic a stale entry always belongs to a closed node.
            if state[n].stamp == closed {
                continue;
            }
            state[n].stamp = closed;
            expanded += 1;
            if n == t {
                return Ok(self.path(s, t, expanded, false));
            }
            let NodeState {
                straight: a,
                diagonal: b,
                parent: link,
                ..
            } = state[n];
            let skip = prune[link as usize].skip(free, n);
            // u32 division: the padded lattice has fewer than 2³² nodes.
            let (x, y) = (
                (n as u32 % stride as u32) as usize,
                (n as u32 / stride as u32) as usize,
            );
            let (ha, hb) = heuristic(x, y, goal_xy);
            let f = (a + ha, b + hb);
            let (e, w, nth, sth) = (free[n + 1], free[n - 1], free[n + stride], free[n - stride]);
            let from = Expanded {
                g: (a, b),
                f,
                open,
                closed,
                goal: goal_xy,
            };
            let go = |d: u32| skip & (1 << d) == 0;
            if e && go(0) {
                from.relax(state, heap, ties, n + 1, (x + 1, y), 0);
            }
            if w && go(1) {
                from.relax(state, heap, ties, n - 1, (x - 1, y), 1);
            }
            if nth && go(2) {
                from.relax(state, heap, ties, n + stride, (x, y + 1), 2);
            }
            if sth && go(3) {
                from.relax(state, heap, ties, n - stride, (x, y - 1), 3);
            }
            if e && nth && go(4) && free[n + stride + 1] {
                from.relax(state, heap, ties, n + stride + 1, (x + 1, y + 1), 4);
            }
            if w && nth && go(5) && free[n + stride - 1] {
                from.relax(state, heap, ties, n + stride - 1, (x - 1, y + 1), 5);
            }
            if e && sth && go(6) && free[n - stride + 1] {
                from.relax(state, heap, ties, n - stride + 1, (x + 1, y - 1), 6);
            }
            if w && sth && go(7) && free[n - stride - 1] {
                from.relax(state, heap, ties, n - stride - 1, (x - 1, y - 1), 7);
            }
        }
        Err(Error::NoPath { expanded })
    }

    /// An optimal path like [`Searcher::astar`]'s (the same cost; possibly a different one of
    /// the equally short paths), by Jump Point Search (Harabor & Grastien, "Online Graph Pruning
    /// for Pathfinding on Grid Maps", AAAI 2011), with the pruning rules of the no-corner-cutting
    /// move model (Harabor & Grastien, "Improving Jump Point Search", ICAPS 2014).
    ///
    /// The feasible-window lattice with the no-corner-cutting rule is an ordinary 8-connected
    /// uniform-cost grid, so JPS applies unchanged: among the many symmetric optimal paths it
    /// only follows diagonal-first ones, and it skips along straight and diagonal lines to the
    /// next *jump point* (a position with a forced neighbour, or the goal) without putting the
    /// positions in between on the open list. Straight jumps scan 64 positions per step on bit
    /// rows (the block-based scan of the 2014 paper).
    ///
    /// The returned [`LatticePath::nodes`] is still the full chain of unit moves (the jumps
    /// expanded), so its waypoints are one window step apart as with A\*;
    /// [`LatticePath::expanded`] counts expanded jump points.
    ///
    /// # Errors
    /// As [`Searcher::astar`].
    pub fn jps(&mut self, start: Node, goal: Node) -> Result<LatticePath> {
        let (s, t) = self.begin(start, goal)?;
        let lat = self.lattice;
        let stride = lat.nx + 2;
        let goal_xy = (t % stride, t / stride);
        let (open, closed) = (2 * self.generation, 2 * self.generation + 1);
        let (ha, hb) = heuristic(s % stride, s / stride, goal_xy);
        self.heap.clear();
        self.heap.push(key(octile(ha, hb), 0.0, s));
        let mut expanded = 0usize;
        while let Some(n) = self
            .ties
            .pop()
            .or_else(|| self.heap.pop().map(|k| k as u32))
        {
            let n = n as usize;
            if self.state[n].stamp == closed {
                continue;
            }
            self.state[n].stamp = closed;
            expanded += 1;
            if n == t {
                return Ok(self.path(s, t, expanded, true));
            }
            let NodeState {
                straight: a,
                diagonal: b,
                parent,
                ..
            } = self.state[n];
            let (x, y) = (n % stride, n / stride);
            let (ha, hb) = heuristic(x, y, goal_xy);
            let f = (a + ha, b + hb);
            let p = parent as usize;
            let (px, py) = (p % stride, p / stride);
            let dir = (sign(x, px), sign(y, py));
            for d in lat.successor_directions(x, y, dir) {
                let Some((mx, my)) = lat.jump(x, y, d, goal_xy) else {
                    continue;
                };
                let m = my * stride + mx;
                let st = self.state[m];
                if st.stamp == closed {
                    continue;
                }
                let len = mx.abs_diff(x).max(my.abs_diff(y)) as u32;
                let (na, nb) = if d.0 != 0 && d.1 != 0 {
                    (a, b + len)
                } else {
                    (a + len, b)
                };
                let ng = octile(na, nb);
                if st.stamp == open && ng >= octile(st.straight, st.diagonal) {
                    continue;
                }
                self.state[m] = NodeState {
                    straight: na,
                    diagonal: nb,
                    parent: n as u32,
                    stamp: open,
                };
                let (ha, hb) = heuristic(mx, my, goal_xy);
                let nf = (na + ha, nb + hb);
                if nf == f {
                    self.ties.push(m as u32);
                } else {
                    self.heap.push(key(octile(nf.0, nf.1), ng, m));
                }
            }
        }
        Err(Error::NoPath { expanded })
    }

    /// Checks the ends, starts a new generation and opens `start` (the caller puts it on its
    /// open list); returns the padded indices of start and goal.
    fn begin(&mut self, start: Node, goal: Node) -> Result<(usize, usize)> {
        let lat = self.lattice;
        for (node, end) in [(start, End::Start), (goal, End::Goal)] {
            if !lat.is_feasible(node) {
                let p = if node[0] < lat.nx && node[1] < lat.ny {
                    lat.position(node)
                } else {
                    Point2::new(f64::NAN, f64::NAN)
                };
                return Err(Error::Blocked {
                    end,
                    x: p.x,
                    y: p.y,
                });
            }
        }
        if self.generation >= u32::MAX / 2 - 1 {
            for st in &mut self.state {
                st.stamp = 0;
            }
            self.generation = 0;
        }
        self.generation += 1;
        let (s, t) = (lat.index(start), lat.index(goal));
        self.state[s] = NodeState {
            straight: 0,
            diagonal: 0,
            parent: s as u32,
            stamp: 2 * self.generation,
        };
        self.ties.clear();
        Ok((s, t))
    }

    /// The path from `s` to `t` by the parent links; with `jumps`, each link is a straight or
    /// diagonal run that is expanded into unit moves.
    fn path(&self, s: usize, t: usize, expanded: usize, jumps: bool) -> LatticePath {
        let lat = self.lattice;
        let stride = lat.nx + 2;
        let mut nodes = vec![lat.node(t)];
        let mut n = t;
        while n != s {
            let link = self.state[n].parent as usize;
            let p = if jumps {
                link
            } else {
                let (dx, dy) = MOVES[link];
                n.wrapping_add_signed(-(dy * stride as isize + dx))
            };
            if jumps {
                // Walk back from n to p one unit move at a time.
                let step = |a: usize, b: usize| a as isize - b as isize;
                let (dx, dy) = (
                    step(p % stride, n % stride).signum(),
                    step(p / stride, n / stride).signum(),
                );
                let delta = dy * stride as isize + dx;
                let mut m = n;
                while m != p {
                    m = m.wrapping_add_signed(delta);
                    nodes.push(lat.node(m));
                }
            } else {
                nodes.push(lat.node(p));
            }
            n = p;
        }
        nodes.reverse();
        let positions = nodes.iter().map(|&n| lat.position(n)).collect();
        let st = self.state[t];
        LatticePath {
            nodes,
            positions,
            cost: octile(st.straight, st.diagonal) * lat.cell_size,
            expanded,
        }
    }
}

/// The sign of `a − b`: −1, 0 or 1.
fn sign(a: usize, b: usize) -> isize {
    (a as isize - b as isize).signum()
}

/// Up to 8 directions (a small inline list: no allocation per expansion).
struct Directions {
    dirs: [(isize, isize); 8],
    len: usize,
}

impl Directions {
    fn push(&mut self, d: (isize, isize)) {
        self.dirs[self.len] = d;
        self.len += 1;
    }
}

impl IntoIterator for Directions {
    type Item = (isize, isize);
    type IntoIter = std::iter::Take<std::array::IntoIter<(isize, isize), 8>>;

    fn into_iter(self) -> Self::IntoIter {
        self.dirs.into_iter().take(self.len)
    }
}

impl SearchLattice {
    /// Feasibility at padded coordinates (the border is infeasible).
    fn free_at(&self, x: usize, y: usize) -> bool {
        self.feasible[y * (self.nx + 2) + x]
    }

    /// The JPS successor directions of the position `(x, y)` (padded) reached in direction
    /// `dir` (`(0, 0)` for the start: every direction). No corner cutting means a diagonal
    /// arrival has no forced neighbours: its successors are its two straight components and
    /// itself. A straight arrival, say east, has the natural successor east, and north and
    /// north-east become forced when the cell behind-above is blocked and the one above is
    /// free (likewise below).
    fn successor_directions(&self, x: usize, y: usize, dir: (isize, isize)) -> Directions {
        let mut out = Directions {
            dirs: [(0, 0); 8],
            len: 0,
        };
        let at = |dx: isize, dy: isize| {
            self.free_at(x.wrapping_add_signed(dx), y.wrapping_add_signed(dy))
        };
        match dir {
            (0, 0) => {
                out.dirs = MOVES; // all 8 at the start of a jump search
                out.len = 8;
            }
            (dx, 0) => {
                out.push((dx, 0));
                for s in [1, -1] {
                    if at(0, s) && !at(-dx, s) {
                        out.push((0, s));
                        out.push((dx, s));
                    }
                }
            }
            (0, dy) => {
                out.push((0, dy));
                for s in [1, -1] {
                    if at(s, 0) && !at(s, -dy) {
                        out.push((s, 0));
                        out.push((s, dy));
                    }
                }
            }
            (dx, dy) => {
                out.push((dx, 0));
                out.push((0, dy));
                out.push((dx, dy));
            }
        }
        out
    }

    /// Jumps from `(x, y)` (padded) in direction `d` to the next jump point: the goal, a
    /// position with a forced neighbour, or (for a diagonal run) a position from which a
    /// straight run finds one. `None` if the run hits an obstacle first.
    fn jump(
        &self,
        x: usize,
        y: usize,
        d: (isize, isize),
        goal: (usize, usize),
    ) -> Option<(usize, usize)> {
        match d {
            (0, 0) => None,
            (dx, 0) => self.jump_straight(x, y, dx, 0, goal),
            (0, dy) => self.jump_straight(x, y, 0, dy, goal),
            (dx, dy) => {
                let (mut x, mut y) = (x, y);
                loop {
                    let (nx, ny) = (x.wrapping_add_signed(dx), y.wrapping_add_signed(dy));
                    // No corner cutting: both straight neighbours must be feasible too.
                    if !(self.free_at(nx, y) && self.free_at(x, ny) && self.free_at(nx, ny)) {
                        return None;
                    }
                    (x, y) = (nx, ny);
                    if (x, y) == goal
                        || self.jump_straight(x, y, dx, 0, goal).is_some()
                        || self.jump_straight(x, y, 0, dy, goal).is_some()
                    {
                        return Some((x, y));
                    }
                }
            }
        }
    }

    /// A straight jump by bit scans: along a row for `dy = 0`, along a column for `dx = 0`.
    fn jump_straight(
        &self,
        x: usize,
        y: usize,
        dx: isize,
        dy: isize,
        goal: (usize, usize),
    ) -> Option<(usize, usize)> {
        if dy == 0 {
            let on_line = (goal.1 == y).then_some(goal.0);
            self.rows
                .scan(y, x, dx > 0, on_line)
                .map(|x_jump| (x_jump, y))
        } else {
            let on_line = (goal.0 == x).then_some(goal.1);
            self.cols
                .scan(x, y, dy > 0, on_line)
                .map(|y_jump| (x, y_jump))
        }
    }
}

/// Lines of bits, 1 = infeasible, for the block-based straight jumps of JPS: `lines × len`
/// positions (padded lattice rows, or columns), each line in whole 64-bit words whose bits past
/// `len` are set, so every scan meets a set bit.
#[derive(Debug, Clone)]
struct BitLines {
    words: usize,
    bits: Vec<u64>,
}

impl BitLines {
    fn new(lines: usize, len: usize, free: impl Fn(usize, usize) -> bool) -> Self {
        let words = len.div_ceil(64);
        let mut bits = vec![!0u64; lines * words];
        for line in 0..lines {
            for pos in 0..len {
                if free(line, pos) {
                    bits[line * words + pos / 64] &= !(1 << (pos % 64));
                }
            }
        }
        BitLines { words, bits }
    }

    /// The next jump point from `pos` along `line` (forward: increasing positions), or `None`
    /// if the run meets an infeasible position first. A position `p` is a jump point if a
    /// neighbouring line is feasible at `p` but not at the position before `p` (a forced
    /// neighbour), or if it is `goal`. The padded border keeps `line ± 1` in range and
    /// guarantees an infeasible position at both ends.
    fn scan(&self, line: usize, pos: usize, forward: bool, goal: Option<usize>) -> Option<usize> {
        let w = self.words;
        let row = |l: usize| &self.bits[l * w..(l + 1) * w];
        let (cur, above, below) = (row(line), row(line + 1), row(line - 1));
        let hit = if forward {
            // bit p of `prev(v)` is bit p − 1 of v (a set bit shifted in before position 0).
            let prev = |v: &[u64], k: usize| (v[k] << 1) | if k > 0 { v[k - 1] >> 63 } else { 1 };
            let start = pos + 1;
            let mut k = start / 64;
            let mut mask = !0u64 << (start % 64);
            loop {
                let forced = (!above[k] & prev(above, k)) | (!below[k] & prev(below, k));
                let events = (cur[k] | forced) & mask;
                if events != 0 {
                    let p = k * 64 + events.trailing_zeros() as usize;
                    break (p, cur[k] >> (p % 64) & 1 == 1);
                }
                k += 1;
                mask = !0;
            }
        } else {
            // bit p of `next(v)` is bit p + 1 of v.
            let next = |v: &[u64], k: usize| {
                (v[k] >> 1) | if k + 1 < w { v[k + 1] << 63 } else { 1 << 63 }
            };
            let mut k = pos / 64;
            let mut mask = (1u64 << (pos % 64)) - 1;
            loop {
                let forced = (!above[k] & next(above, k)) | (!below[k] & next(below, k));
                let events = (cur[k] | forced) & mask;
                if events != 0 {
                    let p = k * 64 + 63 - events.leading_zeros() as usize;
                    break (p, cur[k] >> (p % 64) & 1 == 1);
                }
                // Position 0 is the infeasible border, so k never passes 0.
                k -= 1;
                mask = !0;
            }
        };
        let (p, blocked) = hit;
        // The goal lies on the line, strictly between pos and the first event.
        if let Some(g) = goal
            && (if forward {
                g > pos && g < p
            } else {
                g < pos && g > p
            })
        {
            return Some(g);
        }
        (!blocked).then_some(p)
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
mod tests {
    use super::*;

    fn grid(rows: &[&str], res: f64) -> OccupancyGrid {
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
    fn straight_and_diagonal_costs() {
        let g = grid(&[".....", ".....", ".....", ".....", "....."], 1.0);
        let lat = SearchLattice::point_robot(&g);
        let p = Searcher::new(&lat).astar([0, 0], [4, 2]).unwrap();
        assert!((p.cost - (2.0 + 2.0 * SQRT2)).abs() < 1e-12);
        assert_eq!(p.nodes.first(), Some(&[0, 0]));
        assert_eq!(p.nodes.last(), Some(&[4, 2]));
    }

    #[test]
    fn no_corner_cutting() {
        // Diagonal neighbours separated by two blocked orthogonal cells are not connected.
        let g = grid(&[".#", "#."], 1.0);
        let lat = SearchLattice::point_robot(&g);
        assert!(matches!(
            Searcher::new(&lat).astar([1, 0], [0, 1]),
            Err(Error::NoPath { .. })
        ));
        // One blocked orthogonal cell is enough to forbid the diagonal.
        let g = grid(&["..", "#."], 1.0);
        let lat = SearchLattice::point_robot(&g);
        let p = Searcher::new(&lat).astar([1, 0], [0, 1]).unwrap();
        assert!((p.cost - 2.0).abs() < 1e-12);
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
    fn waypoints_drop_close_snaps_and_repeats() {
        let path = LatticePath {
            nodes: vec![[0, 0], [1, 0], [2, 0]],
            positions: vec![
                Point2::new(0.2, 0.0),
                Point2::new(1.0, 0.0),
                Point2::new(2.0, 0.0),
            ],
            cost: 2.0,
            expanded: 3,
        };
        let w = path.waypoints(Point2::new(0.0, 0.0), Point2::new(2.0, 0.0), 1.0);
        assert_eq!(
            w,
            vec![
                Point2::new(0.0, 0.0),
                Point2::new(1.0, 0.0),
                Point2::new(2.0, 0.0)
            ]
        );
    }

    proptest::proptest! {
        #[test]
        fn min_heap_pops_in_key_order(
            ops in proptest::collection::vec(proptest::option::of(0u128..40), 0..200),
        ) {
            // Some(k) pushes k (few distinct keys: many ties), None pops; against std's heap.
            let mut heap = MinHeap::default();
            let mut oracle = std::collections::BinaryHeap::new();
            for op in ops {
                match op {
                    Some(k) => {
                        heap.push(k);
                        oracle.push(std::cmp::Reverse(k));
                    }
                    None => proptest::prop_assert_eq!(heap.pop(), oracle.pop().map(|r| r.0)),
                }
            }
            while let Some(std::cmp::Reverse(k)) = oracle.pop() {
                proptest::prop_assert_eq!(heap.pop(), Some(k));
            }
            proptest::prop_assert_eq!(heap.pop(), None);
            heap.clear();
            proptest::prop_assert_eq!(heap.pop(), None);
        }
    }

    /// Every move A\* skips after an arrival could only have given a longer path than the
    /// parent's own move: checked on every 5 × 5 neighbourhood pattern of a random sample,
    /// with the move rules applied directly to the feasibility grid.
    #[test]
    fn pruned_moves_cannot_improve() {
        let mut seed = 0x2545_f491_4f6c_dd1d_u64;
        for _ in 0..3000 {
            let rows: Vec<String> = (0..5)
                .map(|_| {
                    (0..5)
                        .map(|_| {
                            seed ^= seed << 13;
                            seed ^= seed >> 7;
                            seed ^= seed << 17;
                            if seed.is_multiple_of(4) { '#' } else { '.' }
                        })
                        .collect()
                })
                .collect();
            let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
            let lat = SearchLattice::point_robot(&grid(&refs, 1.0));
            let stride = lat.nx + 2;
            let free = |x: isize, y: isize| lat.free_at(x as usize, y as usize);
            let allowed = |(x, y): (isize, isize), (dx, dy): (isize, isize)| {
                free(x + dx, y + dy) && (dx == 0 || dy == 0 || (free(x + dx, y) && free(x, y + dy)))
            };
            let cost = |(dx, dy): (isize, isize)| if dx != 0 && dy != 0 { SQRT2 } else { 1.0 };
            let prune = pruning(stride);
            // n is the centre; every arrival whose parent move was allowed.
            let n = (3isize, 3isize);
            if !free(n.0, n.1) {
                continue;
            }
            let idx = (n.1 as usize) * stride + n.0 as usize;
            for (d, &dv) in MOVES.iter().enumerate() {
                let p = (n.0 - dv.0, n.1 - dv.1);
                if !free(p.0, p.1) || !allowed(p, dv) {
                    continue;
                }
                let skip = prune[d].skip(&lat.feasible, idx);
                for (e, &ev) in MOVES.iter().enumerate() {
                    if skip & (1 << e) == 0 || !allowed(n, ev) {
                        continue;
                    }
                    let m = (n.0 + ev.0, n.1 + ev.1);
                    let pm = (m.0 - p.0, m.1 - p.1);
                    let via_n = cost(dv) + cost(ev);
                    assert!(
                        pm == (0, 0) || (allowed(p, pm) && cost(pm) < via_n),
                        "{rows:?}: arrival {dv:?}, move {ev:?}"
                    );
                }
            }
        }
        // The start has no parent: nothing is skipped.
        assert_eq!(pruning(7)[NO_MOVE as usize].always, 0);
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
}
