//! Measurement: the geodesic, the shortest collision-free path of the robot disk (issue 13).
//!
//! The method and its accuracy are documented on [`geodesic`]; the files: `arcs.rs` (the
//! corner circles and their free arcs), `tangent.rs` (the tangents in closed form),
//! `search.rs` (lazy A\*), `sight.rs` (the quick visibility rejection), `index.rs` (buckets).

mod arcs;
mod index;
mod search;
mod sight;
mod tangent;

use std::sync::{Arc, Mutex, OnceLock, PoisonError};

use nalgebra::{Point2, Vector2};

use crate::clearance::{Obstacles, TOUCH_TOLERANCE};
use crate::error::{End, Error, Result, finite, positive};
use crate::map::OccupancyGrid;
use crate::plan::Planner;

use arcs::CornerArc;
use index::Buckets;
use search::{Counters, Graph};
use sight::DeepCells;
use tangent::Turn;

/// Default work budget of one geodesic: 10⁹ units (see [`GeodesicOptions::max_work`]), about
/// 10 s on one core and at most ~2 GB; the project's maps need at most ~5·10⁷.
pub const DEFAULT_MAX_WORK: usize = 1_000_000_000;

/// The smallest robot radius a geodesic accepts: 1 µm (the circles have radius r − 10⁻⁹ m).
pub const MIN_GEODESIC_RADIUS: f64 = 1e-6;

/// Settings of [`geodesic`].
///
/// Private fields with consuming setters; `Default` gives [`DEFAULT_MAX_WORK`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GeodesicOptions {
    max_work: usize,
}

impl Default for GeodesicOptions {
    fn default() -> Self {
        GeodesicOptions {
            max_work: DEFAULT_MAX_WORK,
        }
    }
}

impl GeodesicOptions {
    /// The defaults; same as [`GeodesicOptions::default`].
    pub fn new() -> Self {
        Self::default()
    }

    /// The most work (≥ 1) one geodesic may do, in units of about 10 ns: a map cell (the
    /// distance transform), an obstacle rectangle near a corner, a corner examined as a
    /// tangent's target and a grid cell walked by the quick visibility test count one unit
    /// each, an exact visibility test and a search state 32 (so the budget also bounds the
    /// memory, to about 2 bytes per unit). Past it [`geodesic`] fails with
    /// [`Error::BudgetExceeded`] instead of answering.
    pub fn with_max_work(mut self, units: usize) -> Self {
        self.max_work = units;
        self
    }

    /// The work budget.
    pub fn max_work(&self) -> usize {
        self.max_work
    }

    fn validate(&self) -> Result<()> {
        positive("max work", self.max_work as f64).map(|_| ())
    }
}

/// One arc of a [`Geodesic`]: the path turns around a convex corner of the obstacles.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GeodesicArc {
    /// The arc joins `path[from]` to `path[from + 1]`.
    pub from: usize,
    /// The corner it turns around.
    pub centre: Point2<f64>,
    /// Its radius (m): the robot radius less [`TOUCH_TOLERANCE`].
    pub radius: f64,
    /// The angle (rad) of `path[from]` seen from the centre.
    pub start_angle: f64,
    /// The signed angle (rad) it sweeps: positive counter-clockwise.
    pub sweep: f64,
}

/// What one geodesic cost.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GeodesicStats {
    /// Convex corners of the blocked region.
    pub corners: usize,
    /// Their free arcs: the nodes of the tangent graph.
    pub nodes: usize,
    /// A\* expansions.
    pub expanded: usize,
    /// Tangents computed (candidate edges).
    pub candidates: usize,
    /// Tangents tested for visibility.
    pub visibility_tests: usize,
    /// Of those, the ones the grid walk could not reject, tested exactly
    /// ([`Obstacles::segment_clear`]).
    pub exact_tests: usize,
    /// Visible tangents made: the edges of the graph that the search saw.
    pub edges: usize,
    /// Work units spent (see [`GeodesicOptions::max_work`]).
    pub work: usize,
}

/// The geodesic from start to goal; see [`geodesic`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Geodesic {
    /// Its length (m): a lower bound of every collision-free path's length.
    pub length: f64,
    /// `length ≤ ℓ(r) ≤ length + error_bound` (m), ℓ(r) the true geodesic (see [`geodesic`]
    /// for the derivation and the one degenerate exception).
    pub error_bound: f64,
    /// The robot radius (m) it is for.
    pub robot_radius: f64,
    /// The path's vertices: the start, the ends of each arc (one point for an arc of zero
    /// sweep), the goal. Consecutive vertices are joined by a straight segment unless an arc of
    /// `arcs` starts at the first.
    pub path: Vec<Point2<f64>>,
    /// The arcs, in order along the path.
    pub arcs: Vec<GeodesicArc>,
    /// The total turning Θ (rad): the sum of the arcs' |sweep|.
    pub turning: f64,
    /// Work counters.
    pub stats: GeodesicStats,
}

impl Geodesic {
    /// The path as a polyline, each arc replaced by chords that deviate from it by at most
    /// `max_deviation` (m, > 0; clamped below at 10⁻¹² of the radius).
    pub fn polyline(&self, max_deviation: f64) -> Vec<Point2<f64>> {
        let mut out = Vec::with_capacity(self.path.len());
        let mut arcs = self.arcs.iter().peekable();
        for (i, p) in self.path.iter().enumerate() {
            out.push(*p);
            if let Some(a) = arcs.next_if(|a| a.from == i) {
                // a chord of angle φ deviates r (1 − cos φ/2) from its arc
                let ratio = (max_deviation / a.radius).clamp(1e-12, 1.0);
                let step = 2.0 * (1.0 - ratio).acos();
                let pieces = (a.sweep.abs() / step).ceil().clamp(1.0, 1e6) as usize;
                for k in 1..pieces {
                    let t = a.start_angle + a.sweep * k as f64 / pieces as f64;
                    out.push(a.centre + Vector2::new(t.cos(), t.sin()) * a.radius);
                }
            }
        }
        out
    }
}

/// The work budget of one geodesic.
#[derive(Debug)]
pub(crate) struct Work {
    used: usize,
    limit: usize,
}

impl Work {
    /// Spends `units`, or fails when the budget is exceeded.
    pub(crate) fn spend(&mut self, units: usize) -> Result<()> {
        self.used = self.used.saturating_add(units);
        if self.used > self.limit {
            return Err(Error::BudgetExceeded {
                task: "geodesic",
                budget: self.limit,
            });
        }
        Ok(())
    }
}

/// The geodesic from `start` to `goal` for a robot disk of radius `robot_radius` on the map of
/// `planner`: the shortest path along which the disk clears every blocked cell and stays in
/// the map (touching counts as clear), ignoring headings and curvature. No collision-free path
/// is shorter, so a planner's length divided by it measures what the planner gives away.
///
/// # Method: the tangent graph
/// The configuration-space obstacles are the blocked cells grown by r (rounded squares) and
/// the outside of the map shrunk by r. A shortest path among them is taut: straight segments
/// tangent to the circles of radius r around the **convex corners** of the blocked region
/// (lattice points with exactly one of their four cells blocked) and arcs of those circles,
/// each within the circle's *free arc* (the part of the quarter circle facing away from the
/// corner's cell that keeps distance r from every other cell and from the map's outside).
/// This is the visibility graph of Lozano-Pérez & Wesley (1979, "An algorithm for planning
/// collision-free paths among polyhedral obstacles", CACM 22(10)) for curved obstacles: the
/// *tangent graph* of Liu & Arimoto (1992, "Path planning using a tangent graph for mobile
/// robots among polygonal and curved obstacles", IJRR 11(4)). With equal radii each pair of
/// circles has two outer and two inner tangents, and the start and goal two tangents to each
/// circle, all in closed form. A\* with the straight-line heuristic searches it; the tangents
/// leaving an arc are made and tested when the arc is first expanded, only in the directions
/// the arc can turn into and, once a path to the goal of length U is known, only those that
/// can lie on a path shorter than U. A tangent is tested first by a walk over the grid cells
/// that lie wholly inside the grown obstacles (from an exact distance transform) and then, if
/// that cannot reject it, by the exact [`Obstacles::segment_clear`].
///
/// # Accuracy
/// The search is exact and every length is a closed form, so what remains is the touching
/// tolerance δ = [`TOUCH_TOLERANCE`] (10⁻⁹ m) and rounding. Write ℓ(ρ) for the length of the
/// shortest path whose every point is at distance ≥ ρ from the obstacles (ℓ(r) is the true
/// geodesic). The circles have radius r − δ and the tests accept distances ≥ r − 2δ, so:
///
/// * `length ≤ ℓ(r − δ) ≤ ℓ(r)`: every path the project's clearance check calls collision-free
///   keeps distance ≥ r − δ and pulls taut into a path of the graph, so `length` is a
///   **certified lower bound** of all of them;
/// * `length ≥ ℓ(r − 2δ)`: the reported path keeps distance ≥ r − 2δ;
/// * `ℓ(r) ≤ length + error_bound`, `error_bound = δ (2Θ + 2 + arcs)` plus rounding (about
///   10⁻⁸ m), Θ the path's total turning: a taut path's length grows with the radius at the
///   rate of its turning, dℓ/dρ = Θ (the envelope theorem), and each arc's ends may lie δ/2
///   outside its free part. This needs the passages on the path to be more than 2δ wider than
///   the robot; one narrower than 2r by less than 2δ counts as passable.
///
/// Replacing the disk by an inscribed regular n-gon instead (a polygonal visibility graph)
/// would give a lower bound with error about r (1 − cos(π/n)) Θ, 2·10⁻⁴ m per radian of turning
/// at n = 64 and r = 0.2 m, with n/4 graph nodes per corner; the tangent graph has one per free
/// arc and an error of 10⁻⁸ m.
///
/// # Arguments
/// * `planner` – the map and its obstacle structure ([`Planner::new`]); reuse it across queries:
///   it keeps the free arcs of the latest four radii and the exact visibility tests between
///   them, so a later query on the same map tests only its own start's and goal's tangents
///   exactly again (its answer, work and counters stay those of a fresh planner).
/// * `start`, `goal` – world positions (m), inside the map, each with the disk clear.
/// * `robot_radius` – r (m), finite and ≥ [`MIN_GEODESIC_RADIUS`].
/// * `options` – the work budget.
///
/// # Returns
/// A [`Geodesic`] with `length ≤ ℓ(r) ≤ length + error_bound` (ℓ the true geodesic;
/// `error_bound` about 10⁻⁸ m on ordinary paths), so `length` is a certified lower bound of
/// every collision-free path. Start equal to goal gives length 0.
///
/// # Errors
/// [`Error::NonFinite`] / [`Error::OutOfRange`] for a bad position, radius or budget;
/// [`Error::OutsideMap`] for a position outside the map; [`Error::InCollision`] if the disk at
/// the start or goal overlaps an obstacle; [`Error::NoPath`] if the goal cannot be reached;
/// [`Error::BudgetExceeded`] past [`GeodesicOptions::max_work`].
///
/// # Performance
/// Building the graph is O(corners · rectangles within 2r of a corner). The search expands
/// each free arc at most a few times and makes the tangents of an expanded arc once. Release
/// build, one shared core, random queries:
/// * the bundled maze: 0.4 ms;
/// * the ROS, MovingAI and Bench-MR maps: 0.1–100 ms;
/// * maze512 (8 000 corners, paths up to 4 km): 0.6 s, at most 2 s.
///
/// `stats` says where the time went; `docs/geodesic.md` has the table.
///
/// ```
/// use c2path::nalgebra::Point2;
/// use c2path::{GeodesicOptions, Occupancy, OccupancyGrid, Planner, geodesic};
///
/// // 4 m × 2 m at 10 cm per cell, with a wall of one cell from x = 2 m up to y = 1.5 m.
/// let mut grid = OccupancyGrid::filled(40, 20, 0.1, Point2::origin(), Occupancy::Free)?;
/// for iy in 0..15 {
///     grid.set(20, iy, Occupancy::Occupied);
/// }
/// let planner = Planner::new(grid);
/// let (start, goal) = (Point2::new(1.0, 0.5), Point2::new(3.0, 0.5));
/// let g = geodesic(&planner, start, goal, 0.2, &GeodesicOptions::default())?;
/// assert!(g.length > (goal - start).norm());
/// assert_eq!(g.arcs.len(), 2); // around the wall's two top corners
/// # Ok::<(), c2path::Error>(())
/// ```
pub fn geodesic(
    planner: &Planner,
    start: Point2<f64>,
    goal: Point2<f64>,
    robot_radius: f64,
    options: &GeodesicOptions,
) -> Result<Geodesic> {
    geodesic_below(planner, start, goal, robot_radius, options, f64::INFINITY)
}

/// [`geodesic`], if it is shorter than `upper`: the same path (only paths shorter than
/// `upper` are searched, so with the length of any feasible path as `upper` the search prunes
/// from its first expansion), else [`Error::NoPath`].
pub(crate) fn geodesic_below(
    planner: &Planner,
    start: Point2<f64>,
    goal: Point2<f64>,
    robot_radius: f64,
    options: &GeodesicOptions,
    upper: f64,
) -> Result<Geodesic> {
    finite("robot radius", robot_radius)?;
    if robot_radius < MIN_GEODESIC_RADIUS {
        return Err(Error::OutOfRange {
            name: "robot radius",
            value: robot_radius,
            expected: "must be at least 1e-6 m",
        });
    }
    for (name, v) in [
        ("start x", start.x),
        ("start y", start.y),
        ("goal x", goal.x),
        ("goal y", goal.y),
    ] {
        finite(name, v)?;
    }
    options.validate()?;
    let grid = planner.grid();
    let obstacles = planner.obstacles();
    for (p, end) in [(start, End::Start), (goal, End::Goal)] {
        let (x, y) = (p.x, p.y);
        if !grid.contains(p) {
            return Err(Error::OutsideMap { end, x, y });
        }
        let distance = obstacles.distance(p);
        if distance < robot_radius - TOUCH_TOLERANCE {
            let radius = robot_radius;
            return Err(Error::InCollision {
                end,
                x,
                y,
                distance,
                radius,
            });
        }
    }
    let mut work = Work {
        used: 0,
        limit: options.max_work,
    };
    let r = robot_radius - TOUCH_TOLERANCE;
    let scale = map_scale(grid);
    // The arcs' ends may overshoot by this angle: δ/2 of distance, plus rounding.
    let tolerance = (0.5 * TOUCH_TOLERANCE + 16.0 * f64::EPSILON * scale) / r;
    let mut stats = GeodesicStats::default();
    let mut counters = Counters::default();
    let map = map_graph(planner, r, &mut work)?;
    let graph = build(planner, &map, r, tolerance, [start, goal], &mut stats);
    let steps = graph.shortest(upper, &mut work, &mut counters);
    stats.expanded = counters.expanded;
    stats.candidates = counters.candidates;
    stats.visibility_tests = counters.visibility_tests;
    stats.exact_tests = counters.exact_tests;
    stats.edges = counters.edges;
    stats.work = work.used;
    let (length, steps) = steps?;
    Ok(assemble(&graph, length, &steps, robot_radius, scale, stats))
}

/// The largest |coordinate| of the map's corners (m), for rounding bounds.
fn map_scale(grid: &OccupancyGrid) -> f64 {
    let (o, s) = (grid.origin(), grid.size());
    [o.x, o.y, o.x + s.x, o.y + s.y]
        .iter()
        .fold(1.0, |m: f64, v| m.max(v.abs()))
}

/// The part of the tangent graph that depends only on the map and the radius: the free arcs,
/// their buckets and the exact visibility tests of the tangents between them. A [`Planner`]
/// keeps the latest few (see `TANGENT_GRAPH_CACHE`), so a re-plan on the same map does not
/// find the corners again nor test a tangent between two arcs exactly twice; the start's and
/// the goal's tangents change with the query and are always tested.
pub(crate) struct MapGraph {
    arcs: Vec<CornerArc>,
    /// Convex corners found.
    corners: usize,
    buckets: Buckets,
    /// The work units finding the arcs cost: each query that reuses them is charged them
    /// again, so whether a budget suffices does not depend on the planner's history.
    work: usize,
    /// Exact visibility tests already made: per source (arc and turn, `2 · arc + turn`), the
    /// targets (likewise) of the tangents tested from it, and true if clear. A source makes
    /// a few dozen tangents at most, so a scan of its list is cheaper than hashing.
    clear: Mutex<Tested>,
    /// The quick rejection's deep cells, once a query has needed them (each query that
    /// starts using them is charged for making them, as if it made them).
    deep: OnceLock<DeepCells>,
}

/// The exact tests a [`MapGraph`] remembers, and how many.
#[derive(Default)]
struct Tested {
    from: Vec<Vec<(u32, bool)>>,
    count: usize,
}

/// How many [`MapGraph`]s a [`Planner`] keeps (one per radius; the safe method's gap routes
/// use one or two radii per setting).
pub(crate) const TANGENT_GRAPH_CACHE: usize = 4;

/// The most exact visibility tests one [`MapGraph`] remembers: 2¹⁸, 2 MB (each test it
/// remembers saves one [`Obstacles::segment_clear`], about 1 µs).
const MAX_REMEMBERED_TESTS: usize = 1 << 18;

impl std::fmt::Debug for MapGraph {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let tests = self.clear.lock().map_or(0, |m| m.count);
        f.debug_struct("MapGraph")
            .field("corners", &self.corners)
            .field("arcs", &self.arcs.len())
            .field("remembered_tests", &tests)
            .field("deep_cells", &self.deep.get().is_some())
            .finish()
    }
}

impl MapGraph {
    /// Finds the free arcs of radius `r` and their buckets, charging `work`.
    fn new(
        grid: &OccupancyGrid,
        obstacles: &Obstacles,
        r: f64,
        work: &mut Work,
    ) -> Result<MapGraph> {
        let before = work.used;
        let (arcs, corners) =
            arcs::corner_arcs(grid, obstacles, r, r - 0.5 * TOUCH_TOLERANCE, work)?;
        let o = grid.origin();
        let size = grid.size();
        let area = [o.x, o.y, o.x + size.x, o.y + size.y];
        let boxes: Vec<index::Rect> = arcs
            .iter()
            .map(|a| [a.centre.x, a.centre.y, a.centre.x, a.centre.y])
            .collect();
        // about 8 corners per bucket, and buckets no smaller than a cell
        let side = (size.x * size.y * 8.0 / boxes.len().max(1) as f64)
            .sqrt()
            .max(grid.resolution());
        let buckets = Buckets::new(&boxes, area, side);
        Ok(MapGraph {
            arcs,
            corners,
            buckets,
            work: work.used - before,
            clear: Mutex::new(Tested::default()),
            deep: OnceLock::new(),
        })
    }

    /// The remembered exact test of the tangent from `source` to `target` (each
    /// `2 · arc + turn`), if any.
    pub(crate) fn remembered(&self, source: u32, target: u32) -> Option<bool> {
        let tested = self.clear.lock().unwrap_or_else(PoisonError::into_inner);
        let list = tested.from.get(source as usize)?;
        list.iter()
            .find(|&&(t, _)| t == target)
            .map(|&(_, clear)| clear)
    }

    /// Remembers the exact test of the tangent from `source` to `target` (until
    /// [`MAX_REMEMBERED_TESTS`]).
    pub(crate) fn remember(&self, source: u32, target: u32, clear: bool) {
        let mut tested = self.clear.lock().unwrap_or_else(PoisonError::into_inner);
        let source = source as usize;
        if tested.count >= MAX_REMEMBERED_TESTS || source >= 2 * self.arcs.len() {
            return;
        }
        if tested.from.len() <= source {
            tested.from.resize_with(2 * self.arcs.len(), Vec::new);
        }
        tested.from[source].push((target, clear));
        tested.count += 1;
    }
}

/// The map graph of radius `r` (the circles') from `planner`'s cache, or found and kept.
fn map_graph(planner: &Planner, r: f64, work: &mut Work) -> Result<Arc<MapGraph>> {
    let key = r.to_bits();
    if let Some(graph) = planner.tangent_graph(key) {
        work.spend(graph.work)?;
        planner.keep_tangent_graph(key, &graph);
        return Ok(graph);
    }
    let graph = Arc::new(MapGraph::new(planner.grid(), planner.obstacles(), r, work)?);
    planner.keep_tangent_graph(key, &graph);
    Ok(graph)
}

/// The tangent graph of one query.
fn build<'a>(
    planner: &'a Planner,
    map: &'a MapGraph,
    r: f64,
    tolerance: f64,
    [start, goal]: [Point2<f64>; 2],
    stats: &mut GeodesicStats,
) -> Graph<'a> {
    stats.corners = map.corners;
    stats.nodes = map.arcs.len();
    Graph {
        obstacles: planner.obstacles(),
        grid: planner.grid(),
        deep: std::cell::OnceCell::new(),
        arcs: &map.arcs,
        buckets: &map.buckets,
        map,
        r,
        tolerance,
        start,
        goal,
    }
}

/// The [`Geodesic`] of length `length` (the search's) wrapping the arcs `steps`.
///
/// The path is drawn through the arcs' ends clamped into their free parts, which may move a
/// tangent's end by the angular tolerance (δ/2 of distance): the drawn path's length is within
/// δ per arc of `length`.
fn assemble(
    graph: &Graph<'_>,
    length: f64,
    steps: &[search::Step],
    robot_radius: f64,
    scale: f64,
    stats: GeodesicStats,
) -> Geodesic {
    let r = graph.r;
    let mut path = vec![graph.start];
    let mut arcs = Vec::new();
    let mut turning = 0.0;
    for s in steps {
        let arc = &graph.arcs[s.arc as usize];
        let (a, b) = (arc.point(r, s.arrive), arc.point(r, s.depart));
        let sweep = match s.turn {
            Turn::Left => (s.depart - s.arrive).max(0.0),
            Turn::Right => (s.depart - s.arrive).min(0.0),
        };
        path.push(a);
        if sweep != 0.0 {
            arcs.push(GeodesicArc {
                from: path.len() - 1,
                centre: arc.centre,
                radius: r,
                start_angle: arc.absolute(s.arrive),
                sweep,
            });
            path.push(b);
            turning += sweep.abs();
        }
    }
    path.push(graph.goal);
    // rounding: each vertex is within a few ulps of the coordinates' scale
    let rounding =
        path.len() as f64 * 16.0 * f64::EPSILON * (scale + r) + 4.0 * f64::EPSILON * length;
    Geodesic {
        length,
        error_bound: TOUCH_TOLERANCE * (2.0 * turning + 2.0 + arcs.len() as f64) + rounding,
        robot_radius,
        path,
        arcs,
        turning,
        stats,
    }
}

#[cfg(test)]
mod tests;
