//! Stage 7: clearance — exact distances from the robot's centre to the map's obstacles, and a
//! certified collision check of a whole curve (issue #3).
//!
//! The robot is a disk of radius `r` whose centre follows the curve; it clears the obstacles
//! wherever the centre is at distance ≥ `r` from every blocked cell. [`Obstacles`] is built once
//! per map: the blocked (non-[`Free`](crate::Occupancy::Free)) pixels are merged into a few
//! disjoint axis-aligned rectangles held in a parry [`Bvh`], and the space outside the map is
//! blocked too (handled exactly, as the complement of the map's rectangle).
//!
//! **Touching counts as clear:** a point at distance `d` clears a disk of radius `r` iff
//! `d ≥ r − TOUCH_TOLERANCE` ([`TOUCH_TOLERANCE`] = 10⁻⁹ m), so a path that runs exactly at
//! distance `r` from a wall (a common case on a grid, where walls lie on cell borders) is clear
//! despite rounding.
//!
//! The curve check ([`Obstacles::check_spline`]) works on the convex-hull property of Bezier
//! curves: a cubic piece lies in the convex hull of its four control points, so if that hull
//! is at distance ≥ r from the obstacles the whole piece provably clears them. Otherwise the
//! piece is split (de Casteljau) and the halves are tried again. This is the conservative
//! counterpart of the paper's sampled check: a verdict of "certified" is a proof, never a
//! claim that a denser sampling could refute.
//!
//! Distances are exact up to floating-point rounding: point–rectangle distances by clamping
//! (parry's `Aabb` point query), hull–rectangle distances in closed form (see
//! [`Obstacles::segment_distance`]). parry's GJK distance is deliberately not used for the
//! certificate: it stops at a relative tolerance of ≈ 5·10⁻⁸ and may overestimate a distance by
//! that much, which is unsound at the 10⁻⁹ m touching tolerance.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use nalgebra::Point2;
use parry2d_f64::bounding_volume::{Aabb, BoundingVolume};
use parry2d_f64::math::Vector;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy, BvhNode};
use parry2d_f64::query::PointQuery;

use crate::curve::CubicBezier;
use crate::curve::Spline;
use crate::error::{Error, Result, finite, positive};
use crate::map::{Occupancy, OccupancyGrid};

/// Distance slack (m) under which touching still counts as clear: a point at distance `d` from
/// the obstacles clears a disk of radius `r` iff `d ≥ r − TOUCH_TOLERANCE`.
pub const TOUCH_TOLERANCE: f64 = 1e-9;

/// Default arc-length tolerance (m) of the ends of a reported [`Violation`]: 0.1 mm.
pub const DEFAULT_INTERVAL_TOLERANCE: f64 = 1e-4;

/// Default accuracy (m) of [`ClearanceReport::min_distance`] and [`Violation::min_distance`]:
/// 1 mm.
pub const DEFAULT_DISTANCE_ACCURACY: f64 = 1e-3;

/// Default budget of curve pieces one check may examine: 10⁶ (about a second of work).
pub const DEFAULT_MAX_PIECES: usize = 1_000_000;

// The largest |coordinate| (m) of a control point that the curve checks accept: 10¹², the
// bound of the fit (defined with it, the earlier stage).
use crate::curve::MAX_COORDINATE;

/// Deepest subdivision of one Bezier segment: pieces of 2⁻⁴⁰ of its parameter range.
const MAX_DEPTH: u32 = 40;

/// Relative accuracy of the local Gauss–Legendre arc length.
const ARCLEN_RELATIVE_ACCURACY: f64 = 1e-12;

// ---------------------------------------------------------------------------------------------
// Options and report
// ---------------------------------------------------------------------------------------------

/// Settings of the certified curve check ([`Obstacles::check_spline`]).
///
/// Private fields with consuming setters; `Default` gives [`DEFAULT_INTERVAL_TOLERANCE`],
/// [`DEFAULT_DISTANCE_ACCURACY`] and [`DEFAULT_MAX_PIECES`]. Values are validated when the
/// check runs.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ClearanceOptions {
    interval_tolerance: f64,
    distance_accuracy: f64,
    max_pieces: usize,
}

impl Default for ClearanceOptions {
    fn default() -> Self {
        ClearanceOptions {
            interval_tolerance: DEFAULT_INTERVAL_TOLERANCE,
            distance_accuracy: DEFAULT_DISTANCE_ACCURACY,
            max_pieces: DEFAULT_MAX_PIECES,
        }
    }
}

impl ClearanceOptions {
    /// The defaults; same as [`ClearanceOptions::default`].
    pub fn new() -> Self {
        Self::default()
    }

    /// Arc-length tolerance (m, finite, > 0) of the ends of each reported violation: a piece
    /// of the curve shorter than this that contains a violating point is reported whole.
    pub fn interval_tolerance(mut self, tolerance: f64) -> Self {
        self.interval_tolerance = tolerance;
        self
    }

    /// Accuracy (m, finite, > 0) of the reported minimum distances.
    pub fn distance_accuracy(mut self, accuracy: f64) -> Self {
        self.distance_accuracy = accuracy;
        self
    }

    /// The most curve pieces (≥ 1) one check may examine, counting every hull query; when the
    /// budget runs out the report is not [`certified`](ClearanceReport::certified).
    pub fn max_pieces(mut self, max_pieces: usize) -> Self {
        self.max_pieces = max_pieces;
        self
    }

    fn validate(&self) -> Result<()> {
        positive("interval tolerance", self.interval_tolerance)?;
        positive("distance accuracy", self.distance_accuracy)?;
        if self.max_pieces == 0 {
            return Err(Error::OutOfRange {
                name: "max pieces",
                value: 0.0,
                expected: "must be at least 1",
            });
        }
        Ok(())
    }
}

/// One stretch of the curve where the robot disk overlaps an obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Violation {
    /// Arc length (m, from the start of the checked curve) where the stretch begins.
    pub s_from: f64,
    /// Arc length (m) where the stretch ends; `s_from ≤ s_to`.
    pub s_to: f64,
    /// The smallest centre-line distance to the obstacles inside `[s_from, s_to]` (m), attained
    /// by a point of the curve and within the distance accuracy of the true minimum there;
    /// always `< robot_radius − TOUCH_TOLERANCE`.
    pub min_distance: f64,
}

/// The outcome of a certified curve check; see [`Obstacles::check_spline`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ClearanceReport {
    /// The robot radius `r` the curve was checked for (m).
    pub robot_radius: f64,
    /// The smallest distance from the curve (the robot's centre line) to the obstacles (m).
    ///
    /// A distance attained by a point of the curve, so an upper bound of the true minimum,
    /// and at most the distance accuracy above it unless the piece budget ran out (which
    /// always clears [`certified`](Self::certified)). 0 if the curve enters an obstacle or
    /// leaves the map.
    pub min_distance: f64,
    /// No violation was found: `violations` is empty.
    ///
    /// On its own this is not a proof: trust it only together with [`certified`](Self::certified).
    pub collision_free: bool,
    /// Every piece of the curve was proven clear (its control-point hull is at distance
    /// ≥ `r − TOUCH_TOLERANCE`), within the piece budget and subdivision depth.
    ///
    /// `certified` implies `collision_free`. `collision_free && !certified` means the budget
    /// or depth ran out on a piece that could be neither proven clear nor shown to collide: a
    /// near-tangency; treat it as not clear.
    pub certified: bool,
    /// The stretches where the disk overlaps an obstacle, in order along the curve.
    ///
    /// Each contains a point of the curve at distance `< r − TOUCH_TOLERANCE`; every such
    /// point (outside pieces left unresolved when the budget ran out) lies in one of them; and
    /// each end lies within the interval tolerance (arc length) of the true start or end of the
    /// overlap, on its outside. Overlaps separated by less than the tolerance may be reported
    /// as one.
    pub violations: Vec<Violation>,
}

// ---------------------------------------------------------------------------------------------
// Obstacles
// ---------------------------------------------------------------------------------------------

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
const GROUP: usize = 8;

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
    fn with_leaves_of(grid: &OccupancyGrid, rects: Vec<[u32; 4]>, group: usize) -> Obstacles {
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

    /// True iff a disk of radius `r` swept along the segment `ab` clears every obstacle: every
    /// point of the segment is at distance ≥ `r − TOUCH_TOLERANCE` (touching counts as clear).
    ///
    /// This is the visibility test of the regression-search baseline and the pose check of the
    /// start and goal (pass `a == b`).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite coordinate or radius; [`Error::OutOfRange`]
    /// if `r ≤ 0`.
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
        Ok(self.hull_distance(&[v(a), v(b)], limit) >= limit)
    }

    /// Certified clearance check of a disk of radius `r` whose centre follows `spline`.
    ///
    /// # Behaviour
    /// Each Bezier segment is tested piece by piece. A piece is **proven clear** when the
    /// convex hull of its four control points (which contains the piece) is at distance
    /// ≥ `r − TOUCH_TOLERANCE` from the obstacles; it **collides** when a point of it is closer
    /// than that and it is shorter than the interval tolerance, or when every point of it is
    /// provably closer (a sampled point's distance plus the piece's reach from it is below the
    /// limit; or all four control points are closer than the limit to the obstacle nearest
    /// that point, whose grown shape is convex; or the piece lies outside the map); otherwise
    /// it is split in halves by de Casteljau's algorithm and the halves are tried again.
    /// Consecutive colliding pieces become one [`Violation`] whose arc lengths come from a
    /// Gauss–Legendre quadrature of |B′(u)|. Minimum distances are then refined by branch and
    /// bound (hull distance below, sampled point distance above) until they agree to the
    /// distance accuracy.
    ///
    /// The work is bounded: at most [`ClearanceOptions::max_pieces`] pieces are examined, and
    /// no segment is split deeper than 2⁻⁴⁰ of its parameter range; a piece left undecided
    /// makes the report not `certified` but never `collision_free` by mistake beyond that
    /// piece.
    ///
    /// # Arguments
    /// * `spline` – the centre line of the robot.
    /// * `r` – the robot's radius (m), finite and > 0.
    /// * `options` – tolerances and budget; [`ClearanceOptions::default`] suits paths in metres.
    ///
    /// # Returns
    /// A [`ClearanceReport`]: `certified` is a proof of clearance; otherwise the violations,
    /// each with its arc-length interval (to the interval tolerance, default 0.1 mm) and its
    /// smallest distance; and the curve's minimum distance to the obstacles (to the distance
    /// accuracy, default 1 mm). Arc lengths count from the start of the spline.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::OutOfRange`] for a bad radius or option, or a control
    /// point that is not finite or exceeds [`MAX_COORDINATE`].
    ///
    /// # Performance
    /// Far from obstacles a segment is proven clear by one hull query (a BVH descent that
    /// stops at the first rectangle nearer than `r`). Near an obstacle the subdivision is
    /// O(log(length / tolerance)) deep around each place where the disk starts or stops
    /// touching, and an overlap is covered by pieces of about the robot's size.
    ///
    /// # Example
    /// ```
    /// use c2path::nalgebra::Point2;
    /// use c2path::{ClearanceOptions, Obstacles, Occupancy, OccupancyGrid, Spline};
    ///
    /// // A 4 m × 2 m map (0.5 m cells) with one blocked cell at x ∈ [2, 2.5], y ∈ [1, 1.5].
    /// let mut grid = OccupancyGrid::filled(8, 4, 0.5, Point2::origin(), Occupancy::Free)?;
    /// grid.set(4, 2, Occupancy::Occupied);
    /// let obstacles = Obstacles::new(&grid);
    ///
    /// let line = |y: f64| Spline::fit(&[Point2::new(0.5, y), Point2::new(3.5, y)], 0.0, 0.0);
    /// let opts = ClearanceOptions::default();
    /// let clear = obstacles.check_spline(&line(0.5)?, 0.3, &opts)?;
    /// assert!(clear.certified && (clear.min_distance - 0.5).abs() < 1e-3);
    ///
    /// let hit = obstacles.check_spline(&line(1.25)?, 0.3, &opts)?;
    /// assert!(!hit.collision_free && hit.min_distance == 0.0);
    /// let v = hit.violations[0]; // the disk overlaps the cell for x ∈ [1.7, 2.8]
    /// assert!((v.s_from - 1.2).abs() < 1e-4 && (v.s_to - 2.3).abs() < 1e-4);
    /// # Ok::<(), c2path::Error>(())
    /// ```
    pub fn check_spline(
        &self,
        spline: &Spline,
        r: f64,
        options: &ClearanceOptions,
    ) -> Result<ClearanceReport> {
        self.check_segments(spline.segments(), r, options)
    }

    /// [`Obstacles::check_spline`] for one Bezier segment; arc lengths count from its start.
    ///
    /// # Errors
    /// As [`Obstacles::check_spline`].
    pub fn check_bezier(
        &self,
        segment: &CubicBezier,
        r: f64,
        options: &ClearanceOptions,
    ) -> Result<ClearanceReport> {
        self.check_segments(std::slice::from_ref(segment), r, options)
    }

    fn check_segments(
        &self,
        segments: &[CubicBezier],
        r: f64,
        options: &ClearanceOptions,
    ) -> Result<ClearanceReport> {
        positive("robot radius", r)?;
        options.validate()?;
        for p in segments.iter().flat_map(|s| s.points) {
            for c in [p.x, p.y] {
                finite("control point coordinate", c)?;
                if c.abs() > MAX_COORDINATE {
                    return Err(Error::OutOfRange {
                        name: "control point coordinate",
                        value: c,
                        expected: "must be at most 1e12 m in magnitude",
                    });
                }
            }
        }
        let mut checker = Checker {
            obstacles: self,
            segments,
            limit: r - TOUCH_TOLERANCE,
            options: *options,
            budget: options.max_pieces,
            incomplete: false,
            best_sample: f64::INFINITY,
        };
        Ok(checker.run(r))
    }

    /// Distance from `p` to the complement of the map's rectangle: 0 outside or on its border.
    fn border_distance(&self, p: Vector) -> f64 {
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
    fn point_nearest(&self, p: Vector, cap: f64) -> (f64, Option<u32>) {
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
    fn covers(&self, near: Option<u32>, pts: &[Vector], limit: f64) -> bool {
        let within = |a: &Aabb| {
            pts.iter()
                .all(|&q| aabb_point_distance(a.mins, a.maxs, q) < limit)
        };
        let Some(leaf) = near else {
            return (0..4).any(|side| pts.iter().all(|&q| self.side_distances(q)[side] < limit));
        };
        if self.starts.is_empty() {
            return self.rects.get(leaf as usize).is_some_and(within);
        }
        self.group(leaf)
            .is_some_and(|group| group.iter().any(|c| within(&self.world(c))))
    }

    /// `min(distance(conv(pts)), cap)` for 1 to 4 points.
    fn hull_distance(&self, pts: &[Vector], cap: f64) -> f64 {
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
    fn outside_map(&self, pts: &[Vector]) -> bool {
        let bb = Aabb::from_points(pts.iter().copied());
        let m = &self.map;
        bb.mins.x > m.maxs.x || bb.maxs.x < m.mins.x || bb.mins.y > m.maxs.y || bb.maxs.y < m.mins.y
    }
}

fn v(p: Point2<f64>) -> Vector {
    Vector::new(p.x, p.y)
}

/// Row runs of blocked cells, merged upward with identical runs of the next row.
fn merge_blocked(grid: &OccupancyGrid) -> Vec<[u32; 4]> {
    // Cell indices fit in u32: a map has at most MAX_MAP_CELLS = 2²⁴ cells.
    let (w, h) = (grid.width(), grid.height());
    let cells = grid.cells();
    let mut out = Vec::new();
    // Runs open from the previous row, sorted by x: [x0, x1, y0].
    let mut open: Vec<[u32; 3]> = Vec::new();
    let mut next: Vec<[u32; 3]> = Vec::new();
    for iy in 0..h {
        let row = &cells[iy * w..(iy + 1) * w];
        let iy = iy as u32;
        let mut j = 0;
        let mut ix = 0;
        while ix < w {
            if row[ix] == Occupancy::Free {
                ix += 1;
                continue;
            }
            let x0 = ix as u32;
            while ix < w && row[ix] != Occupancy::Free {
                ix += 1;
            }
            let x1 = ix as u32;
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

// ---------------------------------------------------------------------------------------------
// Closed-form distances
// ---------------------------------------------------------------------------------------------

// `sqrt(dx² + dy²)`, not `hypot`: the points reaching these are inside the map (the border
// distance is taken first) and maps lie within 10⁹ m of the origin, so the squares cannot
// overflow; glibc's `hypot`, which guards against that, was a fifth of a plan's time.
fn aabb_point_distance(mins: Vector, maxs: Vector, p: Vector) -> f64 {
    let dx = (mins.x - p.x).max(p.x - maxs.x).max(0.0);
    let dy = (mins.y - p.y).max(p.y - maxs.y).max(0.0);
    (dx * dx + dy * dy).sqrt()
}

fn aabb_aabb_distance(mins: Vector, maxs: Vector, b: &Aabb) -> f64 {
    let dx = (mins.x - b.maxs.x).max(b.mins.x - maxs.x).max(0.0);
    let dy = (mins.y - b.maxs.y).max(b.mins.y - maxs.y).max(0.0);
    (dx * dx + dy * dy).sqrt()
}

fn point_segment_distance(c: Vector, a: Vector, b: Vector) -> f64 {
    let d = b - a;
    let len2 = d.dot(d);
    let t = if len2 > 0.0 {
        ((c - a).dot(d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + d * t - c).length()
}

/// True if segment `ab` meets the closed rectangle (Liang–Barsky clipping).
fn segment_meets_rect(a: Vector, b: Vector, rect: &Aabb) -> bool {
    let d = b - a;
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (p, dp, lo, hi) in [
        (a.x, d.x, rect.mins.x, rect.maxs.x),
        (a.y, d.y, rect.mins.y, rect.maxs.y),
    ] {
        if dp == 0.0 {
            if p < lo || p > hi {
                return false;
            }
        } else {
            let (ta, tb) = ((lo - p) / dp, (hi - p) / dp);
            t0 = t0.max(ta.min(tb));
            t1 = t1.min(ta.max(tb));
            if t0 > t1 {
                return false;
            }
        }
    }
    true
}

fn segment_rect_distance(a: Vector, b: Vector, rect: &Aabb) -> f64 {
    if segment_meets_rect(a, b, rect) {
        return 0.0;
    }
    // Disjoint convex sets: the distance is attained at a vertex of one of them.
    let mut d = aabb_point_distance(rect.mins, rect.maxs, a)
        .min(aabb_point_distance(rect.mins, rect.maxs, b));
    for c in rect.vertices() {
        d = d.min(point_segment_distance(c, a, b));
    }
    d
}

fn orient(a: Vector, b: Vector, c: Vector) -> f64 {
    (b - a).perp_dot(c - a)
}

/// True if `c` lies in the non-degenerate triangle `abd` (borders included).
fn in_triangle(c: Vector, a: Vector, b: Vector, d: Vector) -> bool {
    if orient(a, b, d) == 0.0 {
        return false; // degenerate: covered by the segment tests
    }
    let (o1, o2, o3) = (orient(a, b, c), orient(b, d, c), orient(d, a, c));
    (o1 >= 0.0 && o2 >= 0.0 && o3 >= 0.0) || (o1 <= 0.0 && o2 <= 0.0 && o3 <= 0.0)
}

/// Exact distance from the convex hull of 1–4 points to a rectangle.
///
/// Degenerate hulls (coincident or collinear points) need no special case: the hull is the
/// union of the triangles and segments spanned by the points, so it meets the rectangle iff a
/// rectangle corner lies in one of those triangles or one of those segments meets it; and when
/// they are disjoint the distance is attained on a hull edge, which is one of the segments.
fn hull_rect_distance(pts: &[Vector], rect: &Aabb) -> f64 {
    let n = pts.len();
    if n == 1 {
        return aabb_point_distance(rect.mins, rect.maxs, pts[0]);
    }
    if n >= 3 {
        let corners = rect.vertices();
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    if corners
                        .iter()
                        .any(|&c| in_triangle(c, pts[i], pts[j], pts[k]))
                    {
                        return 0.0;
                    }
                }
            }
        }
    }
    let mut d = f64::INFINITY;
    for i in 0..n {
        for j in i + 1..n {
            d = d.min(segment_rect_distance(pts[i], pts[j], rect));
            if d == 0.0 {
                return 0.0;
            }
        }
    }
    d
}

// ---------------------------------------------------------------------------------------------
// Arc length: adaptive Gauss–Legendre quadrature of |B′(u)|
// ---------------------------------------------------------------------------------------------

/// 8-point Gauss–Legendre nodes on [−1, 1] (positive half) and their weights.
const GL_NODES: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_2,
];
const GL_WEIGHTS: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_26,
];

fn gauss_legendre(seg: &CubicBezier, a: f64, b: f64) -> f64 {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    let mut sum = 0.0;
    for (x, w) in GL_NODES.iter().zip(GL_WEIGHTS) {
        sum += w * (seg.deriv(mid - half * x).norm() + seg.deriv(mid + half * x).norm());
    }
    sum * half
}

/// Arc length of `seg` between parameters `a ≤ b`, to a relative accuracy of about 10⁻¹².
fn arc_length(seg: &CubicBezier, a: f64, b: f64) -> f64 {
    if b <= a {
        return 0.0;
    }
    let tol = ARCLEN_RELATIVE_ACCURACY * seg.control_polygon_length();
    adaptive_arc_length(seg, a, b, gauss_legendre(seg, a, b), tol, 0)
}

fn adaptive_arc_length(seg: &CubicBezier, a: f64, b: f64, whole: f64, tol: f64, depth: u32) -> f64 {
    let m = 0.5 * (a + b);
    let (left, right) = (gauss_legendre(seg, a, m), gauss_legendre(seg, m, b));
    // Only a zero of B′ (a kink of |B′|) makes this recurse deeply, and only around it.
    if depth >= 30 || (left + right - whole).abs() <= tol {
        left + right
    } else {
        adaptive_arc_length(seg, a, m, left, 0.5 * tol, depth + 1)
            + adaptive_arc_length(seg, m, b, right, 0.5 * tol, depth + 1)
    }
}

// ---------------------------------------------------------------------------------------------
// The certified check
// ---------------------------------------------------------------------------------------------

/// A piece `[u0, u1]` of segment `seg`, with the obstacle distances at its ends.
struct Piece {
    seg: usize,
    u0: f64,
    u1: f64,
    bez: CubicBezier,
    d0: f64,
    d1: f64,
    depth: u32,
}

enum Verdict {
    Clear,
    /// Collides; the smallest distance seen at a point of the piece.
    Collides(f64),
    Unresolved,
    Split,
}

/// A run of consecutive colliding pieces, becoming one [`Violation`].
struct Run {
    start: (usize, f64),
    end: (usize, f64),
    /// Parameter ranges `(seg, u0, u1)` of the run, merged per segment.
    ranges: Vec<(usize, f64, f64)>,
    witness: f64,
}

struct Checker<'a> {
    obstacles: &'a Obstacles,
    segments: &'a [CubicBezier],
    /// `r − TOUCH_TOLERANCE`: distances at least this are clear.
    limit: f64,
    options: ClearanceOptions,
    budget: usize,
    /// The budget or the depth ran out somewhere.
    incomplete: bool,
    /// The smallest distance seen at a point of the curve.
    best_sample: f64,
}

impl Checker<'_> {
    fn run(&mut self, r: f64) -> ClearanceReport {
        let runs = self.classify();
        let mut offsets = Vec::with_capacity(self.segments.len());
        let mut total = 0.0;
        for s in self.segments {
            offsets.push(total);
            total += arc_length(s, 0.0, 1.0);
        }
        let s_at = |(seg, u): (usize, f64)| {
            (offsets[seg] + arc_length(&self.segments[seg], 0.0, u)).clamp(0.0, total)
        };
        let mut violations = Vec::with_capacity(runs.len());
        for run in &runs {
            let min_distance = self.refine_min(&run.ranges, run.witness);
            let s_from = s_at(run.start);
            violations.push(Violation {
                s_from,
                s_to: s_at(run.end).max(s_from),
                min_distance,
            });
        }
        let all: Vec<_> = (0..self.segments.len()).map(|i| (i, 0.0, 1.0)).collect();
        let mut min_distance = self.refine_min(&all, self.best_sample);
        for v in &violations {
            min_distance = min_distance.min(v.min_distance);
        }
        let collision_free = violations.is_empty();
        ClearanceReport {
            robot_radius: r,
            min_distance,
            collision_free,
            certified: collision_free && !self.incomplete,
            violations,
        }
    }

    fn take_budget(&mut self) -> bool {
        if self.budget == 0 {
            self.incomplete = true;
            false
        } else {
            self.budget -= 1;
            true
        }
    }

    fn sample(&mut self, p: Point2<f64>) -> f64 {
        self.sample_nearest(p).0
    }

    /// [`Checker::sample`], and the obstacle attaining the distance (see
    /// [`Obstacles::point_nearest`]).
    fn sample_nearest(&mut self, p: Point2<f64>) -> (f64, Option<u32>) {
        let (d, near) = self.obstacles.point_nearest(v(p), f64::INFINITY);
        self.best_sample = self.best_sample.min(d);
        (d, near)
    }

    /// Phase 1: every piece proven clear, colliding or unresolved, in order along the curve;
    /// returns the runs of colliding pieces.
    fn classify(&mut self) -> Vec<Run> {
        let mut runs: Vec<Run> = Vec::new();
        let mut in_run = false;
        let mut stack = Vec::new();
        for (seg, bez) in self.segments.iter().enumerate() {
            let (d0, d1) = (self.sample(bez.start()), self.sample(bez.end()));
            stack.push(Piece {
                seg,
                u0: 0.0,
                u1: 1.0,
                bez: *bez,
                d0,
                d1,
                depth: 0,
            });
            while let Some(piece) = stack.pop() {
                match self.judge(&piece, &mut stack) {
                    Verdict::Split => {}
                    Verdict::Collides(witness) => {
                        let (seg, u0, u1) = (piece.seg, piece.u0, piece.u1);
                        match runs.last_mut() {
                            Some(run) if in_run => {
                                run.end = (seg, u1);
                                run.witness = run.witness.min(witness);
                                match run.ranges.last_mut() {
                                    Some(last) if last.0 == seg => last.2 = u1,
                                    _ => run.ranges.push((seg, u0, u1)),
                                }
                            }
                            _ => runs.push(Run {
                                start: (seg, u0),
                                end: (seg, u1),
                                ranges: vec![(seg, u0, u1)],
                                witness,
                            }),
                        }
                        in_run = true;
                    }
                    Verdict::Clear => in_run = false,
                    Verdict::Unresolved => {
                        self.incomplete = true;
                        in_run = false;
                    }
                }
            }
        }
        runs
    }

    fn judge(&mut self, p: &Piece, stack: &mut Vec<Piece>) -> Verdict {
        if !self.take_budget() {
            return Verdict::Unresolved;
        }
        let pts = p.bez.points.map(v);
        let limit = self.limit;
        if self.obstacles.hull_distance(&pts, limit) >= limit {
            return Verdict::Clear;
        }
        if self.obstacles.outside_map(&pts) {
            return Verdict::Collides(p.d0.min(p.d1));
        }
        let mid = p.bez.eval(0.5);
        let (dm, near) = self.sample_nearest(mid);
        // Distance is 1-Lipschitz and the piece lies in the hull of its control points.
        let reach = p
            .bez
            .points
            .iter()
            .map(|&q| (q - mid).norm())
            .fold(0.0, f64::max);
        let witness = p.d0.min(dm).min(p.d1);
        if dm + reach < limit {
            return Verdict::Collides(witness);
        }
        // Grazing an obstacle (the midpoint barely inside its limit), the Lipschitz bound needs
        // pieces as short as the overlap; the obstacle's grown shape holds long ones whole.
        if dm < limit && self.obstacles.covers(near, &pts, limit) {
            return Verdict::Collides(witness);
        }
        if witness < limit && p.bez.control_polygon_length() <= self.options.interval_tolerance {
            return Verdict::Collides(witness);
        }
        if p.depth >= MAX_DEPTH {
            return Verdict::Unresolved;
        }
        let (left, right) = p.bez.split(0.5);
        let um = 0.5 * (p.u0 + p.u1);
        stack.push(Piece {
            seg: p.seg,
            u0: um,
            u1: p.u1,
            bez: right,
            d0: dm,
            d1: p.d1,
            depth: p.depth + 1,
        });
        stack.push(Piece {
            seg: p.seg,
            u0: p.u0,
            u1: um,
            bez: left,
            d0: p.d0,
            d1: dm,
            depth: p.depth + 1,
        });
        Verdict::Split
    }

    /// Phase 2: the minimum distance over the parameter ranges by branch and bound, starting
    /// from `upper` (a distance attained on them). Returns a distance attained by a curve point,
    /// within the distance accuracy of the true minimum unless the budget runs out.
    fn refine_min(&mut self, ranges: &[(usize, f64, f64)], upper: f64) -> f64 {
        let acc = self.options.distance_accuracy;
        let mut ub = upper;
        let mut heap = BinaryHeap::new();
        let mut pieces = Vec::with_capacity(ranges.len());
        for &(seg, u0, u1) in ranges {
            let bez = self.segments[seg].subsegment(u0, u1);
            ub = ub
                .min(self.sample(bez.start()))
                .min(self.sample(bez.end()))
                .min(self.sample(bez.eval(0.5)));
            pieces.push(bez);
        }
        for bez in pieces {
            let lb = self.obstacles.hull_distance(&bez.points.map(v), ub);
            if lb < ub - acc {
                heap.push(Bound { lb, bez, depth: 0 });
            }
        }
        while let Some(top) = heap.pop() {
            if top.lb >= ub - acc {
                break;
            }
            if top.depth >= MAX_DEPTH {
                self.incomplete = true;
                break;
            }
            let (left, right) = top.bez.split(0.5);
            for bez in [left, right] {
                ub = ub.min(self.sample(bez.eval(0.5)));
            }
            for bez in [left, right] {
                if !self.take_budget() {
                    return ub;
                }
                let lb = self.obstacles.hull_distance(&bez.points.map(v), ub);
                if lb < ub - acc {
                    heap.push(Bound {
                        lb,
                        bez,
                        depth: top.depth + 1,
                    });
                }
            }
        }
        ub
    }
}

/// A piece in the branch and bound, ordered so that the smallest lower bound pops first.
struct Bound {
    lb: f64,
    bez: CubicBezier,
    depth: u32,
}

impl PartialEq for Bound {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Bound {}

impl PartialOrd for Bound {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Bound {
    fn cmp(&self, other: &Self) -> Ordering {
        other.lb.total_cmp(&self.lb)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    // ----- Independent oracles, straight from the grid's pixels (no parry, no merging) -----

    fn pixel_rect(g: &OccupancyGrid, ix: usize, iy: usize) -> [f64; 4] {
        let (o, res) = (g.origin(), g.resolution());
        [
            o.x + ix as f64 * res,
            o.y + iy as f64 * res,
            o.x + (ix + 1) as f64 * res,
            o.y + (iy + 1) as f64 * res,
        ]
    }

    fn point_rect(p: Point2<f64>, [x0, y0, x1, y1]: [f64; 4]) -> f64 {
        let dx = if p.x < x0 {
            x0 - p.x
        } else if p.x > x1 {
            p.x - x1
        } else {
            0.0
        };
        let dy = if p.y < y0 {
            y0 - p.y
        } else if p.y > y1 {
            p.y - y1
        } else {
            0.0
        };
        (dx * dx + dy * dy).sqrt()
    }

    /// Brute-force distance to the blocked pixels and to the outside of the map.
    fn brute_distance(g: &OccupancyGrid, p: Point2<f64>) -> f64 {
        let [x0, y0, _, _] = pixel_rect(g, 0, 0);
        let [_, _, x1, y1] = pixel_rect(g, g.width() - 1, g.height() - 1);
        if p.x <= x0 || p.x >= x1 || p.y <= y0 || p.y >= y1 {
            return 0.0;
        }
        let mut d = (p.x - x0).min(x1 - p.x).min(p.y - y0).min(y1 - p.y);
        for iy in 0..g.height() {
            for ix in 0..g.width() {
                if !g.is_free(ix, iy) {
                    d = d.min(point_rect(p, pixel_rect(g, ix, iy)));
                }
            }
        }
        d
    }

    /// Exact segment distance: along a line the distance to a convex set is convex, so a
    /// golden-section search per pixel (and per map side) finds its minimum.
    fn brute_segment_distance(g: &OccupancyGrid, a: Point2<f64>, b: Point2<f64>) -> f64 {
        let at = |t: f64| a + (b - a) * t;
        let golden = |f: &dyn Fn(f64) -> f64| {
            let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
            for _ in 0..200 {
                let m1 = lo + (hi - lo) * 0.381_966_011_250_105;
                let m2 = hi - (hi - lo) * 0.381_966_011_250_105;
                if f(m1) <= f(m2) {
                    hi = m2;
                } else {
                    lo = m1;
                }
            }
            f(lo).min(f(hi)).min(f(0.0)).min(f(1.0))
        };
        let [x0, y0, _, _] = pixel_rect(g, 0, 0);
        let [_, _, x1, y1] = pixel_rect(g, g.width() - 1, g.height() - 1);
        // The outside of the map: the distance to it is concave inside, so check the ends.
        let mut d = brute_distance_outside(a, [x0, y0, x1, y1])
            .min(brute_distance_outside(b, [x0, y0, x1, y1]));
        for iy in 0..g.height() {
            for ix in 0..g.width() {
                if !g.is_free(ix, iy) {
                    let r = pixel_rect(g, ix, iy);
                    d = d.min(golden(&|t| point_rect(at(t), r)));
                }
            }
        }
        d
    }

    fn brute_distance_outside(p: Point2<f64>, [x0, y0, x1, y1]: [f64; 4]) -> f64 {
        (p.x - x0)
            .min(x1 - p.x)
            .min(p.y - y0)
            .min(y1 - p.y)
            .max(0.0)
    }

    fn grid_from(w: usize, h: usize, res: f64, origin: (f64, f64), bits: &[bool]) -> OccupancyGrid {
        let origin = Point2::new(origin.0, origin.1);
        OccupancyGrid::from_blocked(w, h, res, origin, bits.iter().copied()).unwrap()
    }

    fn arb_grid() -> impl Strategy<Value = OccupancyGrid> {
        (
            2usize..10,
            2usize..10,
            prop_oneof![Just(0.5), Just(0.3), Just(1.0)],
            -2.0..2.0f64,
        )
            .prop_flat_map(|(w, h, res, ox)| {
                let density = prop_oneof![Just(0.1), Just(0.3), Just(0.6)];
                (density, Just((w, h, res, ox))).prop_flat_map(|(p, (w, h, res, ox))| {
                    proptest::collection::vec(proptest::bool::weighted(p), w * h)
                        .prop_map(move |bits| grid_from(w, h, res, (ox, -ox * 0.5), &bits))
                })
            })
    }

    /// A point in or a little around the map, in units of the map's size.
    fn map_point(g: &OccupancyGrid, fx: f64, fy: f64) -> Point2<f64> {
        let s = g.size();
        g.origin() + nalgebra::Vector2::new(fx * s.x, fy * s.y)
    }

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
        // A 37 × 29 checkerboard (every pixel its own rectangle) with a long wall across
        // row 20 and a 10 × 3 block: 5 tiles by 4, the edge tiles partial.
        let (w, h) = (37, 29);
        let bits: Vec<bool> = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                y == 20
                    || ((20..30).contains(&x) && y < 3)
                    || (y != 19 && y != 21 && (x + y) % 2 == 0)
            })
            .collect();
        let g = grid_from(w, h, 0.25, (-1.0, 3.0), &bits);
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
        // The certified check on the grouped layout, against dense sampling: curves through
        // the checkerboard, along the wall and grazing it (its top is y = 8.25).
        let curves = [
            ((0.0, 4.0), (8.0, 9.5), 0.3, 0.1),
            ((-0.5, 8.5), (8.0, 8.5), 0.0, 0.0),
            ((-0.5, 8.5), (8.0, 8.4), 0.2, -0.2),
            ((2.0, 3.5), (6.0, 3.6), 1.0, -1.0),
        ];
        for ((a, b, h0, h1), r) in curves.into_iter().zip([0.05, 0.25, 0.2, 0.1]) {
            let anchors = [Point2::new(a.0, a.1), Point2::new(b.0, b.1)];
            let spline = Spline::fit(&anchors, h0, h1).unwrap();
            check_layout_against_dense(&g, &obs, &spline, r).unwrap();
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

        #[test]
        fn hull_distance_agrees_with_parry_gjk(
            g in arb_grid(),
            quad in proptest::collection::vec((-0.1..1.1f64, -0.1..1.1f64), 4),
        ) {
            use parry2d_f64::math::Pose;
            use parry2d_f64::shape::{ConvexPolygon, Cuboid};
            let pts: Vec<Vector> = quad.iter().map(|&(x, y)| v(map_point(&g, x, y))).collect();
            let Some(poly) = ConvexPolygon::from_convex_hull(&pts) else { return Ok(()) };
            let obs = Obstacles::new(&g);
            for rect in &obs.cells.iter().map(|c| obs.world(c)).collect::<Vec<_>>() {
                let cuboid = Cuboid::new(rect.half_extents());
                let want = parry2d_f64::query::distance(
                    &Pose::IDENTITY, &poly, &Pose::from_translation(rect.center()), &cuboid,
                ).unwrap().distance;
                let d = hull_rect_distance(&pts, rect);
                // parry's hull drops points within its collinearity tolerance of an edge, so
                // its polygon can be smaller than the true hull by up to `dropped`; the
                // distance differs by at most that (the Hausdorff distance of the hulls).
                let dropped = pts
                    .iter()
                    .map(|&p| poly.distance_to_local_point(p, true))
                    .fold(0.0, f64::max);
                let tol = 1e-7 * (1.0 + want);
                prop_assert!(
                    d <= want + tol && d >= want - dropped - tol,
                    "{} vs {} (dropped {})", d, want, dropped
                );
            }
        }
    }

    #[test]
    fn nearly_collinear_hull_vertex_counts() {
        // Found by proptest: (0.501, 0.351) lies 4.6e-5 outside the edge from (0.779, 0.105)
        // to (−0.044, 0.831), so it is a hull vertex (parry's hull drops it). The nearest
        // point to the corner (0.5, 0.5) is on its edge to (−0.044, 0.831); the closed form
        // of that point-segment distance, computed independently, is 0.111418770707919.
        let p = |x, y| Vector::new(x, y);
        let quad = [
            p(0.0, 0.0),
            p(0.779151980245218, 0.10536054987259542),
            p(0.5009482286692847, 0.35064607897811145),
            p(-0.04435119537760423, 0.8312576000090528),
        ];
        let rect = Aabb::new(Vector::new(0.5, 0.5), Vector::new(1.0, 1.0));
        assert!((hull_rect_distance(&quad, &rect) - 0.111418770707919).abs() < 1e-14);
    }

    #[test]
    fn degenerate_hulls() {
        let rect = Aabb::new(Vector::new(0.0, 0.0), Vector::new(1.0, 1.0));
        let p = |x, y| Vector::new(x, y);
        // Coincident points.
        assert_eq!(hull_rect_distance(&[p(2.0, 0.5); 4], &rect), 1.0);
        // Collinear points, the hull is the segment from (2, 3) to (5, 3) → corner (1, 1).
        let line = [p(3.0, 3.0), p(2.0, 3.0), p(5.0, 3.0), p(4.0, 3.0)];
        assert!((hull_rect_distance(&line, &rect) - 5f64.sqrt()).abs() < 1e-15);
        // A triangle swallowing the rectangle.
        let tri = [p(-5.0, -5.0), p(10.0, -5.0), p(-5.0, 10.0), p(-5.0, -5.0)];
        assert_eq!(hull_rect_distance(&tri, &rect), 0.0);
        // A quad around a corner but not touching it: distance to the corner (1, 1).
        let quad = [p(2.0, 1.5), p(1.5, 2.0), p(3.0, 3.0), p(3.0, 2.0)];
        let want = point_segment_distance(p(1.0, 1.0), p(2.0, 1.5), p(1.5, 2.0));
        assert!((hull_rect_distance(&quad, &rect) - want).abs() < 1e-15);
    }

    // ----- Arc length -----

    #[test]
    fn gauss_legendre_is_exact_for_degree_15() {
        // ∫₀¹ |B′| for a straight uniform line is its length; the rule's weights sum to 2.
        assert!((GL_WEIGHTS.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        let moment = |k: i32| {
            GL_NODES
                .iter()
                .zip(GL_WEIGHTS)
                .map(|(x, w)| w * (x.powi(k) + (-x).powi(k)))
                .sum::<f64>()
        };
        for k in (0..16).step_by(2) {
            assert!((moment(k) - 2.0 / f64::from(k + 1)).abs() < 1e-14, "x^{k}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100))]

        #[test]
        fn arc_length_matches_kurbo(c in proptest::collection::vec(-5.0..5.0f64, 8), u in 0.0..1.0f64) {
            use kurbo::ParamCurveArclen;
            let b = CubicBezier::new(
                Point2::new(c[0], c[1]), Point2::new(c[2], c[3]),
                Point2::new(c[4], c[5]), Point2::new(c[6], c[7]),
            );
            let k = kurbo::CubicBez::new((c[0], c[1]), (c[2], c[3]), (c[4], c[5]), (c[6], c[7]));
            let want = k.arclen(1e-11);
            prop_assert!((arc_length(&b, 0.0, 1.0) - want).abs() < 1e-9 * (1.0 + want));
            let want = kurbo::ParamCurve::subsegment(&k, 0.0..u).arclen(1e-11);
            prop_assert!((arc_length(&b, 0.0, u) - want).abs() < 1e-9 * (1.0 + want));
        }
    }

    #[test]
    fn arc_length_through_a_cusp() {
        // B(u) = (0,0),(1,0),(0,0),(1,0)... use a symmetric cusp: P1 = P2 gives B′(1/2) = 0
        // when P0 = P3. Its length equals kurbo's.
        use kurbo::ParamCurveArclen;
        let b = CubicBezier::new(
            Point2::new(0.0, 0.0),
            Point2::new(2.0, 1.0),
            Point2::new(2.0, 1.0),
            Point2::new(0.0, 0.0),
        );
        let k = kurbo::CubicBez::new((0.0, 0.0), (2.0, 1.0), (2.0, 1.0), (0.0, 0.0));
        assert!((arc_length(&b, 0.0, 1.0) - k.arclen(1e-12)).abs() < 1e-9);
    }

    // ----- The certified check against dense sampling -----

    const SAMPLES_PER_SEGMENT: usize = 3000;

    struct Dense {
        s: Vec<f64>,
        d: Vec<f64>,
        /// (segment, u) of each sample.
        at: Vec<(usize, f64)>,
    }

    /// Dense samples of the curve with brute-force distances and kurbo arc lengths.
    fn dense(g: &OccupancyGrid, segs: &[CubicBezier]) -> Dense {
        use kurbo::ParamCurveArclen;
        let mut out = Dense {
            s: vec![],
            d: vec![],
            at: vec![],
        };
        let mut s0 = 0.0;
        for (i, b) in segs.iter().enumerate() {
            let p = b.points;
            let k = kurbo::CubicBez::new(
                (p[0].x, p[0].y),
                (p[1].x, p[1].y),
                (p[2].x, p[2].y),
                (p[3].x, p[3].y),
            );
            let mut s = s0;
            for j in 0..=SAMPLES_PER_SEGMENT {
                let u = j as f64 / SAMPLES_PER_SEGMENT as f64;
                if j > 0 {
                    let u_prev = (j - 1) as f64 / SAMPLES_PER_SEGMENT as f64;
                    s += kurbo::ParamCurve::subsegment(&k, u_prev..u).arclen(1e-12);
                }
                out.s.push(s);
                out.d.push(brute_distance(g, b.eval(u)));
                out.at.push((i, u));
            }
            s0 = s;
        }
        out
    }

    /// Brute-force minimum over arc lengths [s_a, s_b] sampled densely, with the largest
    /// gap between samples: (min, gap).
    fn dense_window(
        g: &OccupancyGrid,
        segs: &[CubicBezier],
        dn: &Dense,
        s_a: f64,
        s_b: f64,
    ) -> (f64, f64) {
        // Locate u for an arc length by linear interpolation in the dense table.
        let u_of = |s: f64| {
            let k = dn.s.partition_point(|&x| x < s).clamp(1, dn.s.len() - 1);
            let (sa, sb) = (dn.s[k - 1], dn.s[k]);
            let ((ia, ua), (ib, ub)) = (dn.at[k - 1], dn.at[k]);
            let t = if sb > sa {
                ((s - sa) / (sb - sa)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            if ia == ib {
                (ia, ua + (ub - ua) * t)
            } else {
                (ib, ub)
            }
        };
        let n = 400;
        let mut best = f64::INFINITY;
        // Any point of the window is within half a step (arc length) of a sample.
        let mut gap = (s_b - s_a) / n as f64;
        let mut prev: Option<Point2<f64>> = None;
        for j in 0..=n {
            let s = s_a + (s_b - s_a) * j as f64 / n as f64;
            let (i, u) = u_of(s);
            let p = segs[i].eval(u);
            best = best.min(brute_distance(g, p));
            if let Some(q) = prev {
                gap = gap.max((p - q).norm());
            }
            prev = Some(p);
        }
        (best, gap)
    }

    fn check_against_dense(
        g: &OccupancyGrid,
        spline: &Spline,
        r: f64,
    ) -> std::result::Result<(), TestCaseError> {
        check_layout_against_dense(g, &Obstacles::new(g), spline, r)
    }

    /// [`check_against_dense`] with the obstacles of `g` in the given leaf layout.
    fn check_layout_against_dense(
        g: &OccupancyGrid,
        obs: &Obstacles,
        spline: &Spline,
        r: f64,
    ) -> std::result::Result<(), TestCaseError> {
        let opts = ClearanceOptions::default();
        let rep = obs.check_spline(spline, r, &opts).unwrap();
        let segs = spline.segments();
        let dn = dense(g, segs);
        let limit = r - TOUCH_TOLERANCE;
        let total = *dn.s.last().unwrap();
        prop_assert_eq!(rep.collision_free, rep.violations.is_empty());
        prop_assert_eq!(
            rep.certified,
            rep.collision_free,
            "undecided piece in a random case"
        );
        // 1. No sample that collides lies outside the reported violations.
        let slack = 1e-7 * (1.0 + total);
        for (k, &d) in dn.d.iter().enumerate() {
            if d < limit {
                let s = dn.s[k];
                let covered = rep
                    .violations
                    .iter()
                    .any(|v| v.s_from - slack <= s && s <= v.s_to + slack);
                prop_assert!(
                    covered,
                    "sample at s = {} has d = {} < r = {}: {:?}",
                    s,
                    d,
                    r,
                    rep
                );
            }
        }
        // 2. Every violation is real, its ends are near real collisions, its minimum is right.
        let max_step = dn.s.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
        let tol = DEFAULT_INTERVAL_TOLERANCE;
        for (i, viol) in rep.violations.iter().enumerate() {
            prop_assert!(
                0.0 <= viol.s_from && viol.s_from <= viol.s_to && viol.s_to <= total + slack
            );
            if i > 0 {
                prop_assert!(rep.violations[i - 1].s_to <= viol.s_from);
            }
            prop_assert!(viol.min_distance < limit);
            let (m, gap) = dense_window(g, segs, &dn, viol.s_from, viol.s_to);
            prop_assert!(
                m - gap < limit,
                "violation {:?} looks clear: {} (gap {})",
                viol,
                m,
                gap
            );
            prop_assert!(viol.min_distance <= m + opts.distance_accuracy + 1e-9);
            prop_assert!(viol.min_distance >= m - gap - 1e-9);
            for (a, b) in [
                (viol.s_from, viol.s_from + tol),
                (viol.s_to - tol, viol.s_to),
            ] {
                let (m, gap) = dense_window(g, segs, &dn, a.max(viol.s_from), b.min(viol.s_to));
                prop_assert!(m - gap < r, "end of {:?} is not near a collision", viol);
            }
        }
        // 3. The minimum distance: attained (up to the sampling) and accurate.
        let dense_min = dn.d.iter().copied().fold(f64::INFINITY, f64::min);
        prop_assert!(rep.min_distance <= dense_min + opts.distance_accuracy + 1e-12);
        prop_assert!(rep.min_distance >= dense_min - max_step - 1e-12);
        if rep.certified {
            prop_assert!(dense_min >= limit);
            prop_assert!(rep.min_distance >= limit);
        }
        Ok(())
    }

    /// A cubic with control points in `[lo, hi]²` in units of the map's size.
    fn arb_bezier(
        g: &OccupancyGrid,
        lo: f64,
        hi: f64,
    ) -> impl Strategy<Value = CubicBezier> + use<> {
        let (o, s) = (g.origin(), g.size());
        proptest::collection::vec((lo..hi, lo..hi), 4).prop_map(move |c| {
            let p = |i: usize| Point2::new(o.x + c[i].0 * s.x, o.y + c[i].1 * s.y);
            CubicBezier::new(p(0), p(1), p(2), p(3))
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(1000))]

        #[test]
        fn random_bezier_never_contradicted_by_dense_sampling(
            (g, bez) in arb_grid().prop_flat_map(|g| { let b = arb_bezier(&g, -0.1, 1.1); (Just(g), b) }),
            r in 0.02..0.6f64,
        ) {
            let spline = Spline::from_segments(vec![bez]).unwrap();
            check_against_dense(&g, &spline, r)?;
        }

        #[test]
        fn radius_near_the_minimum_never_contradicted_by_dense_sampling(
            (g, bez) in arb_grid().prop_flat_map(|g| { let b = arb_bezier(&g, 0.05, 0.95); (Just(g), b) }),
            f in 0.99..1.01f64,
        ) {
            // Near-tangencies and shallow violations: r close to the curve's minimum distance.
            let dn = dense(&g, &[bez]);
            let dmin = dn.d.iter().copied().fold(f64::INFINITY, f64::min);
            if dmin > 1e-3 {
                let spline = Spline::from_segments(vec![bez]).unwrap();
                check_against_dense(&g, &spline, dmin * f)?;
            }
        }

        #[test]
        fn random_spline_never_contradicted_by_dense_sampling(
            (g, anchors) in arb_grid().prop_flat_map(|g| {
                let (o, s) = (g.origin(), g.size());
                let a = proptest::collection::vec((0.05..0.95f64, 0.05..0.95f64), 2..5)
                    .prop_map(move |v| v.into_iter()
                        .map(|(x, y)| Point2::new(o.x + x * s.x, o.y + y * s.y))
                        .collect::<Vec<_>>());
                (Just(g), a)
            }),
            headings in (-3.0..3.0f64, -3.0..3.0f64),
            r in 0.02..0.6f64,
        ) {
            let Ok(spline) = Spline::fit(&anchors, headings.0, headings.1) else { return Ok(()) };
            check_against_dense(&g, &spline, r)?;
        }
    }

    // ----- Fixed cases -----

    fn wall_map() -> OccupancyGrid {
        // 10 × 6 cells of 0.5 m; a wall at column 10 (x ∈ [5, 5.5]) for rows 0..4 (y < 2).
        let mut g = OccupancyGrid::filled(20, 6, 0.5, Point2::origin(), Occupancy::Free).unwrap();
        for iy in 0..4 {
            g.set(10, iy, Occupancy::Occupied);
        }
        g
    }

    fn line(a: (f64, f64), b: (f64, f64)) -> Spline {
        Spline::fit(&[Point2::new(a.0, a.1), Point2::new(b.0, b.1)], 0.0, 0.0).unwrap()
    }

    #[test]
    fn straight_line_through_a_wall() {
        let obs = Obstacles::new(&wall_map());
        let rep = obs
            .check_spline(
                &line((1.0, 1.0), (9.0, 1.0)),
                0.25,
                &ClearanceOptions::default(),
            )
            .unwrap();
        assert!(!rep.collision_free && !rep.certified);
        assert_eq!(rep.violations.len(), 1);
        let v = rep.violations[0];
        // The disk touches the wall from x = 4.75 to x = 5.75; s = x − 1.
        assert!(
            (v.s_from - 3.75).abs() <= DEFAULT_INTERVAL_TOLERANCE,
            "{v:?}"
        );
        assert!((v.s_to - 4.75).abs() <= DEFAULT_INTERVAL_TOLERANCE, "{v:?}");
        assert!(v.s_from <= 3.75 && v.s_to >= 4.75);
        assert_eq!(v.min_distance, 0.0);
        assert_eq!(rep.min_distance, 0.0);
    }

    #[test]
    fn touching_counts_as_clear() {
        let obs = Obstacles::new(&wall_map());
        // Runs at y = 2.25, exactly 0.25 above the wall's top (y = 2) and 0.75 below the map's
        // top border (y = 3).
        let rep = obs
            .check_spline(
                &line((1.0, 2.25), (9.0, 2.25)),
                0.25,
                &ClearanceOptions::default(),
            )
            .unwrap();
        assert!(rep.certified && rep.collision_free, "{rep:?}");
        assert!((rep.min_distance - 0.25).abs() < 1e-12);
        assert!(
            obs.segment_clear(Point2::new(1.0, 2.25), Point2::new(9.0, 2.25), 0.25)
                .unwrap()
        );
        assert!(
            !obs.segment_clear(Point2::new(1.0, 2.25), Point2::new(9.0, 2.25), 0.2501)
                .unwrap()
        );
        // Slightly deeper is a violation, even though it is shallow (0.1 mm).
        let rep = obs
            .check_spline(
                &line((1.0, 2.2499), (9.0, 2.2499)),
                0.25,
                &ClearanceOptions::default(),
            )
            .unwrap();
        assert_eq!(rep.violations.len(), 1, "{rep:?}");
        let v = rep.violations[0];
        // The disk overlaps the wall's top for x ∈ [5 − w, 5.5 + w] with
        // w = √(0.25² − 0.2499²) ≈ 0.0071 (beyond the top edge, the corners are nearest).
        assert!(
            v.s_from <= 4.0 && v.s_from > 3.99 && v.s_to >= 4.5 && v.s_to < 4.51,
            "{v:?}"
        );
        assert!((v.min_distance - 0.2499).abs() < 1e-3);
    }

    /// 20 × 6 cells of 0.5 m, the bottom two rows blocked: a wall whose top is y = 1.
    fn long_wall_map() -> OccupancyGrid {
        let mut g = OccupancyGrid::filled(20, 6, 0.5, Point2::origin(), Occupancy::Free).unwrap();
        for ix in 0..20 {
            for iy in 0..2 {
                g.set(ix, iy, Occupancy::Occupied);
            }
        }
        g
    }

    #[test]
    fn grazing_stretches_are_proved_in_few_pieces() {
        use kurbo::ParamCurveArclen;
        let obs = Obstacles::new(&long_wall_map());
        let r = 0.25;
        // 8 m parallel to the wall's top, 1 µm too close: the Lipschitz bound alone would need
        // pieces of 2 µm (80 000 pieces at the interval tolerance); the wall's grown rectangle
        // holds the whole line.
        let few = ClearanceOptions::default().max_pieces(4);
        let y = 1.0 + r - 1e-6;
        let rep = obs
            .check_spline(&line((1.0, y), (9.0, y)), r, &few)
            .unwrap();
        assert_eq!(rep.violations.len(), 1, "{rep:?}");
        let v = rep.violations[0];
        assert_eq!((v.s_from, v.s_to), (0.0, 8.0));
        assert!((v.min_distance - (r - 1e-6)).abs() < 1e-12, "{v:?}");
        // The same along the map's top border (y = 3): the outside is an obstacle too.
        let y = 3.0 - r + 1e-6;
        let rep = obs
            .check_spline(&line((1.0, y), (9.0, y)), r, &few)
            .unwrap();
        assert_eq!(rep.violations.len(), 1, "{rep:?}");
        assert_eq!(
            (rep.violations[0].s_from, rep.violations[0].s_to),
            (0.0, 8.0)
        );
        // A cubic dipping 1 µm below the limit at u = ½: y(u) = y₂ + (y₁ − y₂)(1 − 3u + 3u²)
        // collides for 3(y₁ − y₂)(u − ½)² < 10⁻⁶ − 10⁻⁹ (the touch tolerance), about 17 mm.
        let (y1, dip) = (1.45, 1.0 + r - 1e-6);
        let y2 = (dip - 0.25 * y1) / 0.75;
        let b = CubicBezier::new(
            Point2::new(1.0, y1),
            Point2::new(4.0, y2),
            Point2::new(6.0, y2),
            Point2::new(9.0, y1),
        );
        let rep = obs
            .check_bezier(&b, r, &ClearanceOptions::default().max_pieces(200))
            .unwrap();
        assert_eq!(rep.violations.len(), 1, "{rep:?}");
        let v = rep.violations[0];
        let w = ((1e-6 - TOUCH_TOLERANCE) / (3.0 * (y1 - y2))).sqrt();
        let k = kurbo::CubicBez::new((1.0, y1), (4.0, y2), (6.0, y2), (9.0, y1));
        let s = |u: f64| kurbo::ParamCurve::subsegment(&k, 0.0..u).arclen(1e-12);
        let (s_from, s_to) = (s(0.5 - w), s(0.5 + w));
        let tol = DEFAULT_INTERVAL_TOLERANCE;
        assert!(
            v.s_from <= s_from && v.s_from >= s_from - tol,
            "{v:?} vs {s_from}"
        );
        assert!(v.s_to >= s_to && v.s_to <= s_to + tol, "{v:?} vs {s_to}");
        assert!((v.min_distance - (r - 1e-6)).abs() < 1e-3, "{v:?}");
    }

    #[test]
    fn leaving_the_map_is_a_violation() {
        let obs = Obstacles::new(&wall_map());
        let rep = obs
            .check_spline(
                &line((8.0, 2.5), (12.0, 2.5)),
                0.25,
                &ClearanceOptions::default(),
            )
            .unwrap();
        assert_eq!(rep.violations.len(), 1);
        let v = rep.violations[0];
        // The map ends at x = 10; the disk reaches it at x = 9.75 (s = 1.75) and stays out.
        assert!((v.s_from - 1.75).abs() <= DEFAULT_INTERVAL_TOLERANCE && v.s_from <= 1.75);
        assert!((v.s_to - 4.0).abs() < 1e-9);
        assert_eq!(obs.distance(Point2::new(11.0, 1.0)), 0.0);
        assert_eq!(obs.distance(Point2::new(f64::INFINITY, 1.0)), 0.0);
    }

    #[test]
    fn tiny_budget_is_not_certified() {
        let obs = Obstacles::new(&wall_map());
        // Clear by 0.3 m above the wall's top (y = 2) at x = 5.25, but the control points reach
        // down to y = 2.2, so the hull must be split to prove it.
        let b = CubicBezier::new(
            Point2::new(3.0, 2.6),
            Point2::new(4.5, 2.2),
            Point2::new(6.0, 2.2),
            Point2::new(7.5, 2.6),
        );
        let full = obs
            .check_bezier(&b, 0.25, &ClearanceOptions::default())
            .unwrap();
        assert!(full.certified, "{full:?}");
        assert!((full.min_distance - 0.3).abs() < 1e-3, "{full:?}");
        let tiny = obs
            .check_bezier(&b, 0.25, &ClearanceOptions::default().max_pieces(1))
            .unwrap();
        assert!(!tiny.certified && tiny.collision_free, "{tiny:?}");
        assert!(tiny.min_distance >= full.min_distance - 1e-3);
    }

    #[test]
    fn bad_inputs_are_errors_not_panics() {
        let obs = Obstacles::new(&wall_map());
        let s = line((1.0, 1.0), (2.0, 1.0));
        let o = ClearanceOptions::default();
        for r in [f64::NAN, f64::INFINITY, 0.0, -1.0] {
            assert!(obs.check_spline(&s, r, &o).is_err());
            assert!(
                obs.segment_clear(Point2::origin(), Point2::origin(), r)
                    .is_err()
            );
        }
        for bad in [
            o.interval_tolerance(0.0),
            o.distance_accuracy(f64::NAN),
            o.max_pieces(0),
        ] {
            assert!(obs.check_spline(&s, 0.2, &bad).is_err());
        }
        let nan = Point2::new(f64::NAN, 1.0);
        let b = CubicBezier::new(nan, nan, nan, nan);
        assert!(matches!(
            obs.check_bezier(&b, 0.2, &o),
            Err(Error::NonFinite { .. })
        ));
        let far = Point2::new(1e300, 1.0);
        let b = CubicBezier::new(Point2::origin(), far, far, Point2::origin());
        assert!(matches!(
            obs.check_bezier(&b, 0.2, &o),
            Err(Error::OutOfRange { .. })
        ));
        assert!(obs.distance(nan).is_nan());
        assert!(obs.segment_distance(nan, Point2::origin()).is_nan());
        assert!(obs.segment_clear(nan, Point2::origin(), 0.2).is_err());
        assert_eq!(obs.segment_distance(far, Point2::origin()), 0.0);
        // Far but allowed: the curve is mostly outside the map; the check finishes.
        let far = Point2::new(1e6, 1e6);
        let b = CubicBezier::new(Point2::new(1.0, 1.0), far, far, Point2::new(2.0, 1.0));
        let rep = obs.check_bezier(&b, 0.2, &o).unwrap();
        assert!(!rep.collision_free && rep.min_distance == 0.0);
    }

    #[test]
    fn maze_build_is_small_and_fast() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/maze.png");
        let g =
            crate::load_image(path, 0.05, Point2::origin(), crate::Thresholds::default()).unwrap();
        let t = std::time::Instant::now();
        let obs = Obstacles::new(&g);
        let elapsed = t.elapsed();
        let blocked = g.cells().len() - g.free_count();
        eprintln!(
            "{}×{} map: {} blocked pixels → {} rectangles in {:?}",
            g.width(),
            g.height(),
            blocked,
            obs.rect_count(),
            elapsed
        );
        assert!(obs.rect_count() * 10 < blocked);
    }
}
