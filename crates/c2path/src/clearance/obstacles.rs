//! The map's obstacles: blocked pixels merged into rectangles in a parry BVH, and their queries.

use nalgebra::Point2;
use parry2d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry2d_f64::math::Vector;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy, BvhNode};
use parry2d_f64::query::PointQuery;

use super::TOUCH_TOLERANCE;
use super::distance::{
    aabb_aabb_distance, aabb_aabb_distance_squared, aabb_point_distance, clip, hull_rect_distance,
    v,
};
use crate::error::{Result, finite, positive};
use crate::map::OccupancyGrid;

/// The obstacles of an occupancy grid, prepared for distance queries: blocked pixels merged
/// into disjoint axis-aligned rectangles in a parry [`Bvh`]. Build once per map, query often.
///
/// Every cell that is not [`Free`](crate::Occupancy::Free) is an obstacle, and so is all the
/// space outside the map's rectangle.
#[derive(Debug, Clone)]
pub struct Obstacles {
    /// The merged rectangles in cell indices `[ix0, iy0, ix1, iy1)` (upper bounds exclusive),
    /// ordered so that each leaf of `bvh` holds consecutive ones.
    cells: Vec<[u32; 4]>,
    /// Ordinary maps: the same rectangles in world coordinates, leaf `g` of `bvh` being
    /// `rects[g]`. Empty for a grouped (noisy) map, which converts `cells` when queried.
    rects: Vec<Aabb>,
    /// Grouped maps: leaf `g` holds `cells[starts[g]..starts[g + 1]]`. Empty otherwise.
    starts: Vec<u32>,
    bvh: Bvh,
    /// The world position of cell corner (0, 0), and the cell side.
    origin: Vector,
    resolution: f64,
    /// The map's rectangle in world coordinates.
    map: Aabb,
}

/// Maps with more rectangles than this (noisy maps: ordinary maps have a few thousand) put
/// up to [`GROUP`] small rectangles in one BVH leaf; below it every rectangle is a leaf.
const GROUP_ABOVE: usize = 1 << 16;
/// Rectangles at most this many cells on both sides are grouped with the others whose
/// lower-left corner lies in the same `TILE × TILE` tile, up to [`GROUP`] per BVH leaf: a
/// noisy map (a checkerboard is the worst case) then needs a BVH of 1/8 the leaves, while
/// long walls stay leaves of their own.
const TILE: u32 = 8;
/// The most rectangles in one BVH leaf of a noisy map.
pub(super) const GROUP: usize = 8;

impl Obstacles {
    /// Prepares the obstacles of `grid`.
    ///
    /// Blocked pixels are merged row by row into maximal runs, and a run is extended upward
    /// while the next row has the identical run; the rectangles are disjoint and their union
    /// is exactly the blocked pixels. Small rectangles are grouped by map tile into BVH
    /// leaves of up to 8.
    ///
    /// # Performance
    /// O(cells) for the merge plus O(n log n) for the BVH of n rectangles; about a
    /// millisecond for a 200 × 170 map. A noisy map needs 16 bytes per rectangle plus a BVH
    /// of an eighth of them: a 4096² checkerboard (8.4 M rectangles, the most a map within
    /// [`MAX_MAP_CELLS`](crate::MAX_MAP_CELLS) can have) takes under 1 s and 0.5 GB.
    pub fn new(grid: &OccupancyGrid) -> Obstacles {
        let rects = merge_blocked(grid);
        let group = if rects.len() > GROUP_ABOVE { GROUP } else { 1 };
        Obstacles::with_leaves_of(grid, rects, group)
    }

    /// [`Obstacles::new`] from the merged `rects`, with up to `group` small rectangles per
    /// BVH leaf.
    pub(super) fn with_leaves_of(
        grid: &OccupancyGrid,
        rects: Vec<[u32; 4]>,
        group: usize,
    ) -> Obstacles {
        let (cells, starts) = group_by_tile(rects, grid.width(), grid.height(), group);
        let o = grid.origin();
        let mut obstacles = Obstacles {
            cells,
            rects: Vec::new(),
            starts,
            bvh: Bvh::new(),
            origin: Vector::new(o.x, o.y),
            resolution: grid.resolution(),
            map: Aabb::new_invalid(),
        };
        let size = [grid.width(), grid.height()].map(|n| n as u32);
        obstacles.map = obstacles.world(&[0, 0, size[0], size[1]]);
        let cells = &obstacles.cells;
        if obstacles.starts.is_empty() {
            obstacles.rects = cells.iter().map(|c| obstacles.world(c)).collect();
            obstacles.bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &obstacles.rects);
        } else {
            let leaves: Vec<Aabb> = obstacles
                .starts
                .windows(2)
                .map(|w| {
                    let group = &cells[w[0] as usize..w[1] as usize];
                    let bounds = |a: Aabb, c| a.merged(&obstacles.world(c));
                    group.iter().fold(Aabb::new_invalid(), bounds)
                })
                .collect();
            obstacles.bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves);
        }
        obstacles
    }

    /// Number of merged obstacle rectangles inside the map (the outside is not counted).
    pub fn rect_count(&self) -> usize {
        self.cells.len()
    }

    /// The merged obstacle rectangles in world coordinates, as (bottom-left, top-right)
    /// corners; disjoint, and together exactly the blocked pixels.
    pub fn rects(&self) -> impl ExactSizeIterator<Item = (Point2<f64>, Point2<f64>)> + '_ {
        self.cells.iter().map(|c| {
            let a = self.world(c);
            (
                Point2::new(a.mins.x, a.mins.y),
                Point2::new(a.maxs.x, a.maxs.y),
            )
        })
    }

    /// The merged obstacle rectangles in cell indices, as `[ix0, iy0, ix1, iy1]` with
    /// exclusive upper bounds, in the same order as [`Obstacles::rects`].
    pub fn cell_rects(&self) -> impl ExactSizeIterator<Item = [usize; 4]> + '_ {
        self.cells.iter().map(|c| c.map(|i| i as usize))
    }

    /// The least `distance` to a rectangle of BVH leaf `leaf` of a grouped map (`None` for no
    /// rectangle).
    fn group_min(&self, leaf: u32, distance: impl Fn(&Aabb) -> f64) -> Option<f64> {
        self.group(leaf)?
            .iter()
            .map(|c| distance(&self.world(c)))
            .reduce(f64::min)
    }

    /// True if `f` holds for a rectangle of BVH leaf `leaf` (in world coordinates; one on an
    /// ordinary map, up to [`GROUP`] on a grouped one), tried in order until one does.
    fn any_rect_of(&self, leaf: u32, mut f: impl FnMut(&Aabb) -> bool) -> bool {
        if self.starts.is_empty() {
            self.rects.get(leaf as usize).is_some_and(f)
        } else {
            self.group(leaf)
                .is_some_and(|group| group.iter().any(|c| f(&self.world(c))))
        }
    }

    /// The rectangles (cell indices) of BVH leaf `leaf` of a grouped map.
    fn group(&self, leaf: u32) -> Option<&[[u32; 4]]> {
        let g = leaf as usize;
        let (a, b) = (*self.starts.get(g)?, *self.starts.get(g + 1)?);
        self.cells.get(a as usize..b as usize)
    }

    /// Rectangle `c` (cell indices) in world coordinates: corners at origin + i · resolution.
    fn world(&self, c: &[u32; 4]) -> Aabb {
        let x = |i: u32| self.origin.x + f64::from(i) * self.resolution;
        let y = |i: u32| self.origin.y + f64::from(i) * self.resolution;
        Aabb::new(Vector::new(x(c[0]), y(c[1])), Vector::new(x(c[2]), y(c[3])))
    }

    /// The exact distance (m) from `p` to the nearest obstacle.
    ///
    /// 0 inside an obstacle, on its border, or outside the map (an infinite coordinate is
    /// outside); NaN if a coordinate is NaN.
    ///
    /// # Performance
    /// A best-first BVH descent: O(log n) typical for n rectangles.
    pub fn distance(&self, p: Point2<f64>) -> f64 {
        if p.x.is_nan() || p.y.is_nan() {
            return f64::NAN;
        }
        self.point_distance(v(p), f64::INFINITY)
    }

    /// The exact minimum distance (m) from the segment `ab` to the obstacles.
    ///
    /// 0 if the segment touches an obstacle or leaves the map; NaN if a coordinate is NaN.
    ///
    /// # Performance
    /// A best-first BVH descent with a closed-form segment–rectangle distance at the leaves.
    pub fn segment_distance(&self, a: Point2<f64>, b: Point2<f64>) -> f64 {
        if [a.x, a.y, b.x, b.y].iter().any(|c| c.is_nan()) {
            return f64::NAN;
        }
        self.hull_distance(&[v(a), v(b)], f64::INFINITY)
    }

    /// `min(segment_distance(a, b), cap)`, faster than the full distance where the segment
    /// is farther than `cap` from everything (finite coordinates only).
    pub(crate) fn segment_distance_within(&self, a: Point2<f64>, b: Point2<f64>, cap: f64) -> f64 {
        self.hull_distance(&[v(a), v(b)], cap)
    }

    /// True iff a disk of radius `r` swept along the segment `ab` clears every obstacle: every
    /// point of the segment is at distance ≥ `r − TOUCH_TOLERANCE` (touching counts as clear).
    ///
    /// This is the visibility test of the regression-search baseline and the pose check of the
    /// start and goal (pass `a == b`).
    ///
    /// # Errors
    /// [`Error::NonFinite`](crate::Error::NonFinite) for a NaN or infinite coordinate or radius;
    /// [`Error::OutOfRange`](crate::Error::OutOfRange) if `r ≤ 0`.
    ///
    /// # Performance
    /// As [`Obstacles::segment_distance`], but stops as soon as an obstacle nearer than `r`
    /// is found.
    pub fn segment_clear(&self, a: Point2<f64>, b: Point2<f64>, r: f64) -> Result<bool> {
        positive("robot radius", r)?;
        for (name, c) in [("x", a.x), ("y", a.y), ("x", b.x), ("y", b.y)] {
            finite(name, c)?;
        }
        let limit = r - TOUCH_TOLERANCE;
        Ok(!self.hull_within(&[v(a), v(b)], limit))
    }

    /// True if something is closer than `limit` to conv(`pts`) (1 to 4 finite points): the
    /// map's outside, or a rectangle — the first one found, not the nearest. The same as
    /// `hull_distance(pts, limit) < limit`.
    pub(super) fn hull_within(&self, pts: &[Vector], limit: f64) -> bool {
        if pts.iter().any(|&p| self.border_distance(p) < limit) {
            return true;
        }
        if limit <= 0.0 {
            return false;
        }
        let bb = Aabb::from_points(pts.iter().copied());
        let limit2 = limit * limit;
        // (Squares on the way down prune only boxes at least `limit` away, rounding aside:
        // the exact distance decides at the leaves.)
        let mut leaves = self.bvh.leaves(|node| {
            aabb_aabb_distance_squared(node.mins(), node.maxs(), &bb) < limit2 * (1.0 + 1e-12)
        });
        leaves.any(|leaf| self.any_rect_of(leaf, |a| hull_rect_distance(pts, a) < limit))
    }

    /// [`Obstacles::distance`] of a finite point, and the obstacle attaining it: a BVH leaf,
    /// or `None` for the map's outside.
    pub(crate) fn nearest_obstacle(&self, p: Point2<f64>) -> (f64, Option<u32>) {
        self.point_nearest(v(p), f64::INFINITY)
    }

    /// True if no segment from `a` to a point of `conv(corners)` (a box) keeps a clearance
    /// above `limit` from the obstacle `near` (as [`Obstacles::nearest_obstacle`] names it),
    /// shown on convex sets inside the points within `limit` of it — a rectangle grown by
    /// `limit` along x, along y, or by `limit/√2` along both (each inside the rectangle grown
    /// by the disk), or the half-plane within `limit` of one side of the map's outside: some
    /// `s ∈ [0, 1]` puts the whole box `a + s (box − a)` inside one of them (four corners
    /// inside put the box inside), or every segment to a corner crosses one grown
    /// rectangle's side facing `a`.
    pub(crate) fn shadows(
        &self,
        near: Option<u32>,
        a: Point2<f64>,
        corners: &[Point2<f64>; 4],
        limit: f64,
    ) -> bool {
        let rays = corners.map(|c| v(c) - v(a));
        // The corners' rays all inside the closed box [lo, hi] for a common s (each ray
        // clipped, the intervals intersected).
        let inside = |lo: Vector, hi: Vector| {
            let mut s = (0.0, 1.0);
            rays.iter().all(|&d| clip(v(a), d, lo, hi, &mut s))
        };
        // Every segment from `a` to a corner crosses one side of the closed box [lo, hi]
        // that faces `a` (the corners beyond its line): then every segment to the box does,
        // since where a segment meets that line is a linear-fractional function of its end,
        // monotone in each coordinate, so extreme at the corners.
        let crosses = |lo: Vector, hi: Vector| {
            let a = v(a);
            (0..2).any(|axis| {
                let other = 1 - axis;
                [
                    (lo[axis], a[axis] < lo[axis]),
                    (hi[axis], a[axis] > hi[axis]),
                ]
                .into_iter()
                .any(|(line, faces)| {
                    faces
                        && corners.iter().all(|b| {
                            let b = v(*b);
                            let (da, db) = (line - a[axis], b[axis] - a[axis]);
                            let beyond = if da > 0.0 {
                                b[axis] >= line
                            } else {
                                b[axis] <= line
                            };
                            let at = a[other] + (b[other] - a[other]) * (da / db);
                            beyond && at >= lo[other] && at <= hi[other]
                        })
                })
            })
        };
        let grown = |r: &Aabb| {
            let e = limit * std::f64::consts::FRAC_1_SQRT_2;
            [(limit, 0.0), (0.0, limit), (e, e)].iter().any(|&(x, y)| {
                let g = Vector::new(x, y);
                let (lo, hi) = (r.mins - g, r.maxs + g);
                inside(lo, hi) || crosses(lo, hi)
            })
        };
        let Some(leaf) = near else {
            let (m, inf) = (&self.map, f64::INFINITY);
            return [
                (Vector::new(-inf, -inf), Vector::new(m.mins.x + limit, inf)),
                (Vector::new(m.maxs.x - limit, -inf), Vector::new(inf, inf)),
                (Vector::new(-inf, -inf), Vector::new(inf, m.mins.y + limit)),
                (Vector::new(-inf, m.maxs.y - limit), Vector::new(inf, inf)),
            ]
            .into_iter()
            .any(|(lo, hi)| inside(lo, hi));
        };
        self.any_rect_of(leaf, grown)
    }

    /// Calls `f` with every rectangle whose bounding-box distance to the box `bb` is below
    /// `cap` (a superset of those closer than `cap` to anything inside `bb`), in world
    /// coordinates.
    pub(super) fn for_rects_near(&self, bb: &Aabb, cap: f64, mut f: impl FnMut(Aabb)) {
        // (Squares, without a root per node: `cap` has the caller's margin for the rounding.)
        let cap2 = cap * cap;
        let leaves = self
            .bvh
            .leaves(|node| aabb_aabb_distance_squared(node.mins(), node.maxs(), bb) < cap2);
        for leaf in leaves {
            // (Every rectangle of the leaf visited: none stops the walk.)
            self.any_rect_of(leaf, |a| {
                if aabb_aabb_distance_squared(a.mins, a.maxs, bb) < cap2 {
                    f(*a);
                }
                false
            });
        }
    }

    /// Distance from `p` to the complement of the map's rectangle: 0 outside or on its border.
    pub(super) fn border_distance(&self, p: Vector) -> f64 {
        let [left, right, bottom, top] = self.side_distances(p);
        let d = left.min(right).min(bottom).min(top);
        // NaN (never reached from the public API) and outside both give 0.
        if d > 0.0 { d } else { 0.0 }
    }

    /// Signed distances from `p` to the four sides of the map's rectangle (left, right, bottom,
    /// top), positive inside.
    fn side_distances(&self, p: Vector) -> [f64; 4] {
        let m = &self.map;
        [
            p.x - m.mins.x,
            m.maxs.x - p.x,
            p.y - m.mins.y,
            m.maxs.y - p.y,
        ]
    }

    /// `min(distance(p), cap)`; a non-finite point counts as outside the map (0).
    fn point_distance(&self, p: Vector, cap: f64) -> f64 {
        self.point_nearest(p, cap).0
    }

    /// [`Obstacles::point_distance`], and the obstacle attaining it: the BVH leaf, or `None`
    /// for the map's outside (or the cap).
    pub(super) fn point_nearest(&self, p: Vector, cap: f64) -> (f64, Option<u32>) {
        let cap = cap.min(self.border_distance(p));
        if cap <= 0.0 {
            return (0.0, None);
        }
        self.nearest(
            cap,
            |node| aabb_point_distance(node.mins(), node.maxs(), p),
            |a| a.distance_to_local_point(p, true),
        )
    }

    /// True if every point of conv(`pts`) is closer than `limit` to the obstacle `near` (a
    /// BVH leaf as [`Obstacles::point_nearest`] names it, `None` for the map's outside). The
    /// points closer than `limit` to a rectangle form a convex set (the rectangle grown by a
    /// disk), and so do those closer than `limit` to one side of the outside (a half-plane):
    /// if it holds the control points it holds the whole curve piece.
    pub(super) fn covers(&self, near: Option<u32>, pts: &[Vector], limit: f64) -> bool {
        let within = |a: &Aabb| {
            pts.iter()
                .all(|&q| aabb_point_distance(a.mins, a.maxs, q) < limit)
        };
        let Some(leaf) = near else {
            return (0..4).any(|side| pts.iter().all(|&q| self.side_distances(q)[side] < limit));
        };
        self.any_rect_of(leaf, within)
    }

    /// `min(distance(conv(pts)), cap)` for 1 to 4 points.
    pub(super) fn hull_distance(&self, pts: &[Vector], cap: f64) -> f64 {
        let cap = pts.iter().fold(cap, |c, &p| c.min(self.border_distance(p)));
        if cap <= 0.0 {
            return 0.0;
        }
        // Every point is inside the map here, so all coordinates are bounded.
        let bb = Aabb::from_points(pts.iter().copied());
        self.nearest(
            cap,
            |node| aabb_aabb_distance(node.mins(), node.maxs(), &bb),
            |a| hull_rect_distance(pts, a),
        )
        .0
    }

    /// `min(cap, least rect_cost over the rectangles)` by a best-first BVH descent, pruned by
    /// `node_cost` (a lower bound of `rect_cost` over a node's box), with the leaf attaining
    /// it (`None` for the cap). One descent per leaf layout, so that the one-rectangle leaves
    /// of ordinary maps pay nothing for grouping.
    fn nearest(
        &self,
        cap: f64,
        node_cost: impl Fn(&BvhNode) -> f64,
        rect_cost: impl Fn(&Aabb) -> f64,
    ) -> (f64, Option<u32>) {
        let node_cost = |node: &BvhNode, _| node_cost(node);
        let best = if self.starts.is_empty() {
            self.bvh.find_best(cap, node_cost, |leaf, _| {
                Some(rect_cost(&self.rects[leaf as usize]))
            })
        } else {
            let group_cost = |leaf, _| self.group_min(leaf, &rect_cost);
            self.bvh.find_best(cap, node_cost, group_cost)
        };
        best.map_or((cap, None), |(leaf, d)| (d, Some(leaf)))
    }

    /// True if the AABB of `pts` misses the closed map rectangle: the hull is outside the map.
    pub(super) fn outside_map(&self, pts: &[Vector]) -> bool {
        let bb = Aabb::from_points(pts.iter().copied());
        let m = &self.map;
        bb.mins.x > m.maxs.x || bb.maxs.x < m.mins.x || bb.mins.y > m.maxs.y || bb.maxs.y < m.mins.y
    }
}

/// Row runs of blocked cells, merged upward with identical runs of the next row.
pub(super) fn merge_blocked(grid: &OccupancyGrid) -> Vec<[u32; 4]> {
    // Cell indices fit in u32: a map has at most MAX_MAP_CELLS = 2²⁴ cells.
    let h = grid.height();
    let mut out = Vec::new();
    // Runs open from the previous row, sorted by x: [x0, x1, y0].
    let mut open: Vec<[u32; 3]> = Vec::new();
    let mut next: Vec<[u32; 3]> = Vec::new();
    for iy in 0..h {
        let mut j = 0;
        for (x0, x1) in grid.blocked_runs(iy) {
            let iy = iy as u32;
            let (x0, x1) = (x0 as u32, x1 as u32);
            while j < open.len() && open[j][0] < x0 {
                let [a, b, y0] = open[j];
                out.push([a, y0, b, iy]);
                j += 1;
            }
            if j < open.len() && open[j][0] == x0 && open[j][1] == x1 {
                next.push([x0, x1, open[j][2]]);
                j += 1;
            } else {
                next.push([x0, x1, iy]);
            }
        }
        let iy = iy as u32;
        for &[a, b, y0] in &open[j..] {
            out.push([a, y0, b, iy]);
        }
        std::mem::swap(&mut open, &mut next);
        next.clear();
    }
    out.extend(open.iter().map(|&[a, b, y0]| [a, y0, b, h as u32]));
    out
}

/// Orders `rects` into BVH leaves and returns them with the leaves' starts (one more than
/// the leaves). With `group` = 1 every rectangle is a leaf, in the given order, and the
/// starts are empty. Otherwise each rectangle larger than [`TILE`] on a side is a leaf of its
/// own (first, in the given order); the others follow grouped by the tile of their lower-left
/// corner (a stable counting sort, O(n + tiles)), at most `group` per leaf, so a leaf's
/// bounding box is within 2 × 2 tiles.
fn group_by_tile(
    rects: Vec<[u32; 4]>,
    width: usize,
    height: usize,
    group: usize,
) -> (Vec<[u32; 4]>, Vec<u32>) {
    if group <= 1 {
        return (rects, Vec::new());
    }
    let small = |c: &[u32; 4]| c[2] - c[0] <= TILE && c[3] - c[1] <= TILE;
    let tiles_x = width.div_ceil(TILE as usize);
    let tiles = tiles_x * height.div_ceil(TILE as usize);
    let tile = |c: &[u32; 4]| (c[1] / TILE) as usize * tiles_x + (c[0] / TILE) as usize;
    // next[t]: where the next small rectangle of tile t goes, after the large ones.
    let mut next = vec![0u32; tiles + 1];
    for c in rects.iter().filter(|c| small(c)) {
        next[tile(c) + 1] += 1;
    }
    let large = rects.len() as u32 - next.iter().sum::<u32>();
    next[0] = large;
    for t in 1..=tiles {
        next[t] += next[t - 1];
    }
    // After the pass, next[t] is where tile t's rectangles end.
    let mut ordered = vec![[0u32; 4]; rects.len()];
    let mut starts = Vec::with_capacity(large as usize + 1 + rects.len() / group + tiles);
    let mut k = 0;
    for c in rects {
        if small(&c) {
            let t = tile(&c);
            ordered[next[t] as usize] = c;
            next[t] += 1;
        } else {
            ordered[k] = c;
            starts.push(k as u32);
            k += 1;
        }
    }
    let mut from = large;
    for &end in &next[..tiles] {
        while from < end {
            starts.push(from);
            from = (from + group as u32).min(end);
        }
    }
    starts.push(ordered.len() as u32);
    (ordered, starts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clearance::oracles::{
        arb_grid, brute_distance, brute_segment_distance, map_point, noisy_grid, pixel_rect,
    };
    use crate::map::Occupancy;
    use proptest::prelude::*;

    // ----- Rectangle merging -----

    #[test]
    fn merging_simple_maps() {
        let o = Point2::origin();
        let free = OccupancyGrid::filled(5, 4, 1.0, o, Occupancy::Free).unwrap();
        assert_eq!(Obstacles::new(&free).rect_count(), 0);
        let full = OccupancyGrid::filled(5, 4, 1.0, o, Occupancy::Unknown).unwrap();
        assert_eq!(
            Obstacles::new(&full).cell_rects().collect::<Vec<_>>(),
            [[0, 0, 5, 4]]
        );
        // An L: column x = 0 for all rows plus the bottom row → 2 rectangles.
        let mut g =
            OccupancyGrid::filled(4, 3, 0.5, Point2::new(1.0, 2.0), Occupancy::Free).unwrap();
        for iy in 0..3 {
            g.set(0, iy, Occupancy::Occupied);
        }
        for ix in 0..4 {
            g.set(ix, 0, Occupancy::Occupied);
        }
        let obs = Obstacles::new(&g);
        assert_eq!(
            obs.cell_rects().collect::<Vec<_>>(),
            [[0, 0, 4, 1], [0, 1, 1, 3]]
        );
        let (lo, hi) = obs.rects().nth(1).unwrap();
        assert_eq!((lo, hi), (Point2::new(1.0, 2.5), Point2::new(1.5, 3.5)));
    }

    #[test]
    fn noisy_maps_group_into_small_leaves_with_exact_distances() {
        // The 37 × 29 checkerboard with a wall and a block: 5 tiles by 4, the edge ones partial.
        let g = noisy_grid();
        let obs = Obstacles::with_leaves_of(&g, merge_blocked(&g), GROUP);
        let (starts, cells) = (&obs.starts, &obs.cells);
        assert_eq!(
            (starts[0], *starts.last().unwrap()),
            (0, cells.len() as u32)
        );
        for leaf in 0..starts.len() - 1 {
            let group = &cells[starts[leaf] as usize..starts[leaf + 1] as usize];
            assert!(!group.is_empty() && group.len() <= GROUP);
            let tile = |c: &[u32; 4]| [c[0] / TILE, c[1] / TILE];
            let large = group
                .iter()
                .any(|c| c[2] - c[0] > TILE || c[3] - c[1] > TILE);
            if large {
                assert_eq!(group.len(), 1, "a large rectangle is a leaf of its own");
            } else {
                assert!(
                    group.iter().all(|c| tile(c) == tile(&group[0])),
                    "leaf {leaf}"
                );
            }
        }
        // Large: the wall (37 × 1) and the block's three rows, which do not merge upward
        // because each row's run takes in a different checkerboard pixel beside the block.
        let large = cells.iter().filter(|c| c[2] - c[0] > TILE).count();
        assert_eq!(large, 4);
        assert!(starts.len() - 1 <= large + cells.len().div_ceil(GROUP) + 20);
        for i in 0..400 {
            let p = map_point(
                &g,
                (i % 23) as f64 / 22.0 * 1.2 - 0.1,
                (i / 23) as f64 / 17.0,
            );
            let (d, want) = (obs.distance(p), brute_distance(&g, p));
            assert!((d - want).abs() < 1e-12, "{p:?}: {d} vs {want}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        #[test]
        fn merged_rects_are_exactly_the_blocked_pixels(g in arb_grid()) {
            let obs = Obstacles::new(&g);
            let mut cover = vec![0u32; g.width() * g.height()];
            for [x0, y0, x1, y1] in obs.cell_rects() {
                prop_assert!(x0 < x1 && x1 <= g.width() && y0 < y1 && y1 <= g.height());
                for iy in y0..y1 {
                    for ix in x0..x1 {
                        cover[iy * g.width() + ix] += 1;
                    }
                }
            }
            for iy in 0..g.height() {
                for ix in 0..g.width() {
                    let want = u32::from(!g.is_free(ix, iy));
                    prop_assert_eq!(cover[iy * g.width() + ix], want, "cell {} {}", ix, iy);
                }
            }
            for ((lo, hi), [x0, y0, x1, y1]) in obs.rects().zip(obs.cell_rects()) {
                prop_assert_eq!([lo.x, lo.y], [pixel_rect(&g, x0, y0)[0], pixel_rect(&g, x0, y0)[1]]);
                prop_assert_eq!([hi.x, hi.y], [pixel_rect(&g, x1 - 1, y1 - 1)[2], pixel_rect(&g, x1 - 1, y1 - 1)[3]]);
            }
        }

        #[test]
        fn distance_matches_brute_force(
            g in arb_grid(),
            pts in proptest::collection::vec((-0.2..1.2f64, -0.2..1.2f64), 20),
        ) {
            let obs = Obstacles::new(&g);
            let grouped = Obstacles::with_leaves_of(&g, merge_blocked(&g), GROUP);
            for (fx, fy) in pts {
                let p = map_point(&g, fx, fy);
                let want = brute_distance(&g, p);
                for d in [obs.distance(p), grouped.distance(p)] {
                    prop_assert!((d - want).abs() < 1e-12, "{:?}: {} vs {}", p, d, want);
                }
            }
            // Pixel centres: 0 on blocked pixels.
            for iy in 0..g.height() {
                for ix in 0..g.width() {
                    let d = obs.distance(g.cell_center(ix, iy));
                    prop_assert_eq!(d == 0.0, !g.is_free(ix, iy));
                }
            }
        }

        #[test]
        fn segment_distance_matches_brute_force(
            g in arb_grid(),
            segs in proptest::collection::vec((-0.1..1.1f64, -0.1..1.1f64, -0.1..1.1f64, -0.1..1.1f64), 10),
            r in 0.05..1.0f64,
        ) {
            let obs = Obstacles::new(&g);
            let grouped = Obstacles::with_leaves_of(&g, merge_blocked(&g), GROUP);
            for (ax, ay, bx, by) in segs {
                let (a, b) = (map_point(&g, ax, ay), map_point(&g, bx, by));
                let (d, want) = (obs.segment_distance(a, b), brute_segment_distance(&g, a, b));
                prop_assert!((d - want).abs() < 1e-9, "{:?} {:?}: {} vs {}", a, b, d, want);
                let dg = grouped.segment_distance(a, b);
                prop_assert!((dg - want).abs() < 1e-9, "grouped {:?} {:?}: {} vs {}", a, b, dg, want);
                let clear = obs.segment_clear(a, b, r).unwrap();
                prop_assert_eq!(clear, d >= r - TOUCH_TOLERANCE);
                // A point segment is a point query.
                prop_assert!((obs.segment_distance(a, a) - obs.distance(a)).abs() < 1e-15);
            }
        }
    }

    /// `shadows` against brute force: wherever it says no segment from `a` to a box keeps a
    /// clearance above `limit`, the exact distance of segments from `a` to the box's corners,
    /// edges and inside (computed pixel by pixel) is at most `limit`. Random maps and the
    /// noisy map in both leaf layouts, random boxes (points to whole map halves), the
    /// obstacle nearest a random point or the map's outside; the cases are not trivial.
    #[test]
    fn shadows_is_sound_against_brute_force() {
        use crate::map::OccupancyGrid;
        let mut rng = fastrand::Rng::with_seed(0x16_0405);
        let (mut shadowed, mut tried) = (0, 0);
        for case in 0..120 {
            let g = if case % 8 == 7 {
                noisy_grid()
            } else {
                let (w, h) = (rng.usize(6..30), rng.usize(6..30));
                let density = 0.05 + rng.f64() * 0.3;
                OccupancyGrid::from_blocked(
                    w,
                    h,
                    [0.05, 0.1, 0.5][case % 3],
                    Point2::new(rng.f64() - 0.5, rng.f64() - 0.5),
                    (0..w * h).map(|_| rng.f64() < density),
                )
                .unwrap()
            };
            let layouts = [
                Obstacles::new(&g),
                Obstacles::with_leaves_of(&g, merge_blocked(&g), GROUP),
            ];
            let point = |rng: &mut fastrand::Rng| map_point(&g, rng.f64(), rng.f64());
            for obs in &layouts {
                for _ in 0..40 {
                    let a = point(&mut rng);
                    let limit = g.resolution() * [0.2, 0.5, 1.0, 1.5][rng.usize(0..4)];
                    let (p, q) = (point(&mut rng), point(&mut rng));
                    let shrink = [1.0, 0.3, 0.05, 0.0][rng.usize(0..4)];
                    let q = p + (q - p) * shrink;
                    let (lo, hi) = (p.inf(&q), p.sup(&q));
                    let corners = [(lo.x, lo.y), (hi.x, lo.y), (lo.x, hi.y), (hi.x, hi.y)]
                        .map(|(x, y)| Point2::new(x, y));
                    let near = if rng.u8(0..8) == 0 {
                        None
                    } else {
                        obs.nearest_obstacle(point(&mut rng)).1
                    };
                    tried += 1;
                    if !obs.shadows(near, a, &corners, limit) {
                        continue;
                    }
                    shadowed += 1;
                    for k in 0..12 {
                        let (fx, fy) = match k {
                            0..4 => ((k % 2) as f64, (k / 2) as f64),
                            4..8 => (rng.f64(), f64::from(u8::from(k < 6))),
                            _ => (rng.f64(), rng.f64()),
                        };
                        let b = Point2::new(lo.x + fx * (hi.x - lo.x), lo.y + fy * (hi.y - lo.y));
                        let d = brute_segment_distance(&g, a, b);
                        assert!(d <= limit + 1e-12, "case {case}: {a} → {b}: {d} > {limit}");
                    }
                }
            }
        }
        assert!(shadowed > 1000 && shadowed < tried, "{shadowed} of {tried}");
    }

    #[test]
    fn maze_build_is_small() {
        // The bundled maze merges into fewer than a tenth as many rectangles as blocked pixels.
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/maze.png");
        let g =
            crate::load_image(path, 0.05, Point2::origin(), crate::Thresholds::default()).unwrap();
        let obs = Obstacles::new(&g);
        let blocked = g.cells().len() - g.free_count();
        assert!(
            obs.rect_count() * 10 < blocked,
            "{}×{} map: {blocked} blocked pixels → {} rectangles",
            g.width(),
            g.height(),
            obs.rect_count()
        );
    }
}
