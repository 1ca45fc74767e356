//! Stage 8: clearance-aware smoothing — the paper's reproduce method, refined locally until the
//! certified checker proves the robot disk clear.
//!
//! The lattice polyline of the window search keeps the disk inside free cells, but a C² curve
//! through its (or the reproduced) anchors cuts corners and may come closer to walls than the
//! robot radius. This method starts from the reproduce anchors (eq. 17–20) and, wherever the
//! certified check ([`Obstacles::check_spline`]) finds a violation, replaces the anchors around
//! it by points **on the lattice polyline**, halving their spacing in every round. A cubic
//! spline through ever denser points of a polyline converges to the polyline uniformly (the
//! influence of a knot decays by a factor 2 − √3 per knot), so if the polyline keeps a margin
//! δ > 0 beyond the radius, a few rounds suffice. The planner therefore searches the lattice
//! of the obstacles inflated by δ (see `PlanOptions::safety_margin`).
//!
//! # Guarantee
//! Always: the returned curve is C², interpolates the start and goal with the requested
//! headings, and comes with its certified [`ClearanceReport`]; it is collision-free **iff**
//! that report says `certified` (a proof, not a sampling).
//!
//! Certified whenever (a) the start and goal disks clear the obstacles by at least the safety
//! margin δ, or the robot turns in place there (at exactly r, a heading towards the wall
//! admits no clear C¹ curve at all; a turned end leaves along the wall or away from it, and
//! its taut leg gains the margin within 2δ, see `taut.rs`), and
//! (b) the lattice polyline — searched with margin δ or δ/4 where one connects the poses,
//! else the plain lattice with its waypoints recentred by [`push_from_walls`] — keeps some
//! slack beyond r. (b) fails only through a passage exactly as wide as the robot's window,
//! where just the straight centre line is clear and no interpolating C² spline can be proven
//! so. `tests/safe.rs` checks this on random poses on the bundled maze, the ROS map and every
//! MovingAI map (slack threshold 1 mm). When the rounds run out the last resort is a curve
//! through the whole polyline sampled at 1/8 of a lattice step; if even that is not
//! certified, the report says so (and [`SafeReport::fallback`] is set).

use std::sync::Arc;

use nalgebra::Point2;

use super::ends::{self, Turn};
use super::options::{PlanOptions, Pose};
use super::planner::Planner;
use super::report::SearchStats;
use super::taut;
use crate::clearance::{ClearanceOptions, ClearanceReport, Obstacles};
use crate::curve::{ArcLengthTable, DUPLICATE_TOLERANCE, MAX_ANCHORS, Spline, distinct};
use crate::error::Error;
use crate::error::{Result, positive};
use crate::geodesic::{GeodesicOptions, geodesic, geodesic_below};
use crate::resample::anchor_gaps;
use crate::search::{LatticePath, MAX_LATTICE_CELLS, SearchAlgorithm, SearchLattice};

/// How the safe method finds the path it smooths.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
#[non_exhaustive]
pub enum FrontEnd {
    /// The lattice path pulled taut (the default): Jump Point Search on the pixel-aligned
    /// window lattice inflated by the safety margin (one search cell per map pixel, so no
    /// passage the robot fits through is lost), then string pulling at clearance r + margin
    /// (`taut.rs`): the curve follows the shortest path of its homotopy class, not the
    /// lattice's staircase.
    #[default]
    Taut,
    /// The paper's lattice (cell size c) inflated by the margin, its staircase followed by the
    /// refined reproduce curve: the safe method before issue 13.
    Lattice,
}

impl FrontEnd {
    /// Every front end.
    pub const ALL: [FrontEnd; 2] = [FrontEnd::Taut, FrontEnd::Lattice];

    /// The lowercase name used by the CLI and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            FrontEnd::Taut => "taut",
            FrontEnd::Lattice => "lattice",
        }
    }
}

/// Default number of refinement rounds before the dense fallback.
pub const DEFAULT_MAX_REFINEMENTS: usize = 6;

/// The finest anchor spacing, in lattice steps (waypoint-index units), of the refinement.
const FINEST_STEP: f64 = 1.0 / 8.0;

/// What the clearance-aware smoothing changed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SafeReport {
    /// The front end that found the path the curve follows.
    pub front_end: FrontEnd,
    /// The extra clearance δ (m) the lattice was searched with (0 if the inflated map had no
    /// path and the plain lattice was used).
    pub margin: f64,
    /// Refinement rounds run (0 if the reproduce curve was certified as it was).
    pub rounds: usize,
    /// Stretches of the curve refined, summed over the rounds.
    pub refined_regions: usize,
    /// Anchors in the final curve minus anchors of the reproduce curve.
    pub added_anchors: isize,
    /// True if the dense-polyline fallback was used.
    pub fallback: bool,
    /// Waypoints moved away from walls (only when no inflated lattice connected the poses:
    /// see [`push_from_walls`]).
    pub pushed: usize,
    /// True if the curve follows the geodesic of a disk of radius r + `margin` through a gap
    /// that the robot's square window cannot pass (a diagonal gap between 2r and 2√2 r wide),
    /// because that route is more than 3 % shorter than the lattice's.
    pub through_gap: bool,
}

/// Moves interior waypoints away from the nearest obstacle until they clear it by
/// `r + target` (or no further gain is possible), keeping both polyline edges at each moved
/// waypoint clear for the disk. Returns how many waypoints moved.
///
/// On the plain lattice a window that fills a passage an odd number of cells wide sits off
/// centre, touching one wall at exactly r; this recentres it, so the polyline gains the
/// clearance slack the passage has. The direction is the numerical gradient of the exact
/// distance field; each step is at most `target`.
pub fn push_from_walls(
    waypoints: &mut [Point2<f64>],
    obstacles: &Obstacles,
    r: f64,
    target: f64,
) -> usize {
    let n = waypoints.len();
    if n < 3 || target.is_nan() || target <= 0.0 {
        return 0;
    }
    let clear =
        |a: Point2<f64>, b: Point2<f64>| matches!(obstacles.segment_clear(a, b, r), Ok(true));
    let h = 1e-4 * r;
    let mut moved = 0;
    for i in 1..n - 1 {
        let mut p = waypoints[i];
        // Neighbours stay apart: a move may not take the waypoint within half its distance
        // to either neighbour. Both neighbours of a waypoint in a corner are pushed towards
        // the same point of the passage; unguarded, the second landed on the first and the
        // fit refused the pair ("anchors coincide", issue 16).
        let (prev, next) = (waypoints[i - 1], waypoints[i + 1]);
        let keep = 0.5 * (p - prev).norm().min((next - p).norm());
        for _ in 0..8 {
            let d = obstacles.distance(p);
            if d >= r + target {
                break;
            }
            let dx = obstacles.distance(p + nalgebra::Vector2::new(h, 0.0))
                - obstacles.distance(p - nalgebra::Vector2::new(h, 0.0));
            let dy = obstacles.distance(p + nalgebra::Vector2::new(0.0, h))
                - obstacles.distance(p - nalgebra::Vector2::new(0.0, h));
            let g = nalgebra::Vector2::new(dx, dy) / (2.0 * h);
            if g.norm().is_nan() || g.norm() <= 0.5 {
                break; // on a ridge of the distance field: no direction gains
            }
            let q = p + g.normalize() * (r + target - d).min(target);
            if obstacles.distance(q) <= d
                || (q - prev).norm() < keep
                || (next - q).norm() < keep
                || !clear(prev, q)
                || !clear(q, next)
            {
                break;
            }
            p = q;
        }
        if p != waypoints[i] {
            waypoints[i] = p;
            moved += 1;
        }
    }
    moved
}

/// An anchor and where it came from: `t` is its waypoint parameter (segment index + u of the
/// curve through the waypoints, or of the polyline).
#[derive(Debug, Clone, Copy)]
struct Anchor {
    t: f64,
    p: Point2<f64>,
}

/// The point of the waypoint polyline at parameter `t ∈ [0, n]` (a vertex exactly at whole
/// `t`).
fn polyline_at(w: &[Point2<f64>], t: f64) -> Point2<f64> {
    let n = w.len() - 1;
    let t = t.clamp(0.0, n as f64);
    let v = (t.floor() as usize).min(n.saturating_sub(1));
    let u = t - v as f64;
    // The vertex itself at u = 1: `a + (b − a)` rounds away from `b` when their magnitudes
    // differ (a goal at x = 1.5e-57 after a vertex at 0.77 came out at 0; fuzz: plan).
    if u >= 1.0 {
        return w[v + 1];
    }
    w[v] + (w[v + 1] - w[v]) * u
}

/// Drops anchors that coincide with their predecessor, then fits the rest; afterwards anchor
/// `i` is the start of segment `i`.
fn fit(anchors: &mut Vec<Anchor>, hs: f64, hg: f64) -> Result<Spline> {
    anchors.dedup_by(|b, a| (b.p - a.p).norm() <= DUPLICATE_TOLERANCE);
    let pts: Vec<Point2<f64>> = anchors.iter().map(|a| a.p).collect();
    Spline::fit(&pts, hs, hg)
}

/// What the safe method produced: the search it used, the waypoints it refined, the curve
/// with its certified clearance report, and what it changed.
#[derive(Debug, Clone, PartialEq)]
pub struct SafeOutcome {
    /// The lattice search that gave the waypoints (with or without the safety margin).
    pub search: SearchStats,
    /// The waypoints the curve refines: the lattice path's, recentred in narrow passages
    /// (see [`push_from_walls`]) when no inflated lattice connected the poses.
    pub waypoints: Vec<Point2<f64>>,
    /// The final C² curve: it interpolates the start and goal with their headings.
    pub spline: Spline,
    /// Its certified clearance check.
    pub clearance: ClearanceReport,
    /// What the method changed, complete: margin, pushes, rounds, anchors, fallback.
    pub report: SafeReport,
    /// The turns in place at the ends.
    pub turns: Vec<Turn>,
}

/// The safe method, from the query to a certified curve (see the module docs for the method
/// and its guarantee): the lattice searched with the safety margin where one connects the
/// poses (else the plain lattice, its waypoints pushed from the walls), then the reproduce
/// curve refined until the clearance check proves it clear. [`Planner::plan`] runs it for
/// [`Method::Safe`](crate::Method::Safe) and then measures and samples the curve.
///
/// # Errors
/// As [`Planner::plan`]: bad poses or options, an end in collision or outside the map, no
/// lattice path, or a lattice too large.
pub fn safe_smooth(
    planner: &Planner,
    start: Pose,
    goal: Pose,
    options: &PlanOptions,
) -> Result<SafeOutcome> {
    safe_smooth_measured(planner, start, goal, options).map(|(outcome, _)| outcome)
}

/// [`safe_smooth`], with the curve's arc-length table where the method measured the curve
/// (the planner measures it once, not twice).
pub(super) fn safe_smooth_measured(
    planner: &Planner,
    start: Pose,
    goal: Pose,
    options: &PlanOptions,
) -> Result<(SafeOutcome, Option<ArcLengthTable>)> {
    planner.check_query(start, goal, options)?;
    let r = options.robot_radius();
    let front_end = options.front_end();
    let delta = options.safety_margin();
    // `shortest`: the lowest lattice cost over the margins searched.
    let (lattice, path, margin, shortest, algorithm) = match front_end {
        FrontEnd::Taut => {
            match taut_search(planner, start, goal, options, &[delta, delta / 4.0, 0.0]) {
                Ok((lattice, path, margin, shortest)) => {
                    (lattice, path, margin, shortest, SearchAlgorithm::Jps)
                }
                // The pixel lattice's window (⌈2r / pixel⌉ pixels) can be wider than the
                // paper's (⌈2r / c⌉ cells of c): then the paper's lattice may connect poses
                // that the pixel lattice does not, and safe plans wherever raw does.
                Err(Error::NoPath { .. } | Error::Blocked { .. })
                    if paper_window_is_narrower(planner, options) =>
                {
                    let (lattice, path) = planner.paper_path(start, goal, options)?;
                    let cost = path.cost;
                    (lattice, path, 0.0, cost, options.search())
                }
                Err(e) => return Err(e),
            }
        }
        FrontEnd::Lattice => {
            let (lattice, path, margin) = search_with_margin(planner, start, goal, options)?;
            let cost = path.cost;
            (lattice, path, margin, cost, options.search())
        }
    };
    let mut waypoints = path.waypoints(start.position, goal.position, lattice.cell_size());
    // Without the full margin the lattice path may touch walls in narrow passages: recentre
    // it there first, so that the curve has the passage's slack to work with (the lattice
    // front end, as before issue 13, only without any margin).
    let push = match front_end {
        FrontEnd::Taut => margin < delta,
        FrontEnd::Lattice => margin == 0.0,
    };
    let mut pushed = if push {
        push_from_walls(&mut waypoints, planner.obstacles(), r, delta)
    } else {
        0
    };
    // The push keeps neighbours apart; a waypoint within rounding of its neighbour (a lattice
    // end snapped onto the start) would still be refused by the fit, and the polyline the
    // curve refines does not need it.
    let waypoints = distinct(&waypoints);
    let smooth = |widen: f64, known: f64, waypoints: &[Point2<f64>]| {
        Smoothing {
            planner,
            start,
            goal,
            options,
            cell: lattice.cell_size(),
            widen,
            known,
        }
        .run(waypoints)
    };
    let known = if pushed > 0 { 0.0 } else { r + margin };
    let mut best = smooth(1.0, known, &waypoints)?;
    // Through a gap the window lattice cannot pass, if that is shorter (and certified).
    let (mut margin, mut through_gap) = (margin, false);
    if front_end == FrontEnd::Taut {
        let length = best.length(options)?;
        let taut = taut::length(&best.waypoints);
        if let Some((route, rho)) = through_gaps(
            planner,
            start,
            goal,
            options,
            lattice.cell_size(),
            (length, taut),
            shortest,
        ) {
            let slack = rho - r;
            if let Ok(mut candidate) = smooth(1.0, rho - slack / 8.0, &route)
                && candidate.clearance.certified
                && candidate.length(options)? < (1.0 - MAX_DETOUR) * length
            {
                (best, margin, pushed, through_gap) = (candidate, slack, 0, true);
            }
        }
    }
    // A curvature bound: wider turns (the lattice searched, and its path pulled taut, with
    // 2δ, 4δ, 8δ, where the map allows) until the bound is proven, or none meets it; the
    // curve with the lowest peak is kept for the error. (Sparser anchors were tried too: they
    // cut the corners deeper, the refinement then packs anchors there, and the peaks rose.)
    if let (Some(limit), FrontEnd::Taut) = (options.max_curvature(), front_end) {
        for widen in [2.0, 4.0, 8.0] {
            if best.within(limit) {
                break;
            }
            let Ok((wide, path, ..)) = taut_search(planner, start, goal, options, &[widen * delta])
            else {
                break;
            };
            let wide = path.waypoints(start.position, goal.position, wide.cell_size());
            let wider = smooth(widen, r + widen * delta, &wide)?;
            if wider.clearance.certified
                && (!best.clearance.certified || wider.peak().value < best.peak().value)
            {
                best = wider;
            }
        }
    }
    let Smoothed {
        waypoints,
        spline,
        clearance,
        mut report,
        turns,
        table,
    } = best;
    report.front_end = front_end;
    report.margin = margin;
    report.pushed = pushed;
    report.through_gap = through_gap;
    let outcome = SafeOutcome {
        search: SearchStats::of(algorithm, &lattice, &path),
        waypoints,
        spline,
        clearance,
        report,
        turns,
    };
    Ok((outcome, table))
}

/// One smoothing of the safe method's path: taut at r + `widen` δ (the taut front end), the
/// ends decided, the curve refined until certified.
struct Smoothing<'a> {
    planner: &'a Planner,
    start: Pose,
    goal: Pose,
    options: &'a PlanOptions,
    /// The lattice's cell size.
    cell: f64,
    /// How many times the safety margin the taut path keeps (1 by default; more for wider
    /// turns under a curvature bound).
    widen: f64,
    /// The clearance every interior waypoint has: r + the lattice's margin (0 after a push,
    /// which moves them).
    known: f64,
}

/// What one [`Smoothing`] gives.
struct Smoothed {
    waypoints: Vec<Point2<f64>>,
    spline: Spline,
    clearance: ClearanceReport,
    report: SafeReport,
    turns: Vec<Turn>,
    /// The curve's arc-length table, once [`Smoothed::length`] has measured it.
    table: Option<ArcLengthTable>,
}

impl Smoothed {
    /// The curve's exact largest |κ| and where.
    fn peak(&self) -> crate::curve::SplineCurvatureMax {
        self.spline.max_abs_curvature_at()
    }

    /// The curve's length (m), to the options' accuracy (eq. 15–16).
    fn length(&mut self, options: &PlanOptions) -> Result<f64> {
        let table = match self.table.take() {
            Some(table) => table,
            None => ArcLengthTable::new(&self.spline, options.accuracy())?,
        };
        Ok(self.table.insert(table).total_length())
    }

    /// True if the curve is certified and its |κ| is at most `limit` everywhere.
    fn within(&self, limit: f64) -> bool {
        self.clearance.certified && self.peak().value <= limit
    }
}

impl Smoothing<'_> {
    fn run(&self, lattice_waypoints: &[Point2<f64>]) -> Result<Smoothed> {
        let (options, obstacles) = (self.options, self.planner.obstacles());
        let r = options.robot_radius();
        let front_end = options.front_end();
        let delta = options.safety_margin();
        let waypoints = match front_end {
            // Taut at r + δ wherever the lattice path had that much, and never less than it
            // had.
            FrontEnd::Taut => taut::pull(
                lattice_waypoints,
                obstacles,
                r + self.widen * delta,
                self.known,
            ),
            FrontEnd::Lattice => lattice_waypoints.to_vec(),
        };
        let base = Refinement {
            start_heading: self.start.heading,
            goal_heading: self.goal.heading,
            spacing: options.spacing(),
            robot_radius: r,
            accuracy: options.accuracy(),
            obstacles,
            clearance: options.clearance(),
            max_refinements: options.max_refinements(),
            along: (front_end == FrontEnd::Taut).then(|| taut_spacing(options)),
        };
        // The refinement fits through the polyline and refines towards it in steps of its
        // waypoints: a taut polyline is given evenly spaced points first, r/4 apart (or
        // closer, one per lattice cell), so that the steps are short and its rounded corners
        // kept.
        let polyline = match front_end {
            FrontEnd::Taut => {
                taut::resample_long(&waypoints, self.cell.min(r / 4.0), MAX_ANCHORS / 8)
            }
            FrontEnd::Lattice => waypoints.clone(),
        };
        let ((spline, clearance, report), ends) = ends::build(
            &waypoints,
            self.start.heading,
            self.goal.heading,
            options,
            obstacles,
            |first: &Sketch| &first.spline,
            |(spline, clearance, _): &(Spline, ClearanceReport, SafeReport)| {
                (spline, clearance.certified)
            },
            |ends| {
                let input = Refinement {
                    start_heading: ends.start_heading,
                    goal_heading: ends.goal_heading,
                    ..base
                };
                sketch(&polyline, input)
            },
            refine,
        )?;
        Ok(Smoothed {
            waypoints,
            spline,
            clearance,
            report,
            turns: ends.turns,
            table: None,
        })
    }
}

/// The safe method's search: if the plain lattice connects the poses, the lattice inflated
/// by the safety margin δ, first with the cell size c, then with c/2 (which can centre the
/// window in a passage an odd number of cells wide), then both with δ/4; the plain lattice's
/// path (margin 0) if none connects them.
fn search_with_margin(
    planner: &Planner,
    start: Pose,
    goal: Pose,
    options: &PlanOptions,
) -> Result<(Arc<SearchLattice>, LatticePath, f64)> {
    let (a, b) = (start.position, goal.position);
    let r = options.robot_radius();
    // The paper's lattice first: safe plans exactly where it has a path (the inflated
    // lattices of its cell size are subsets of it), and an unreachable goal costs one
    // search per cell size, not five.
    let (plain, plain_path) = planner.paper_path(start, goal, options)?;
    let c = plain.cell_size();
    let delta = options.safety_margin();
    if delta > 0.0 {
        for (margin, cell) in [
            (delta, c),
            (delta, c / 2.0),
            (delta / 4.0, c),
            (delta / 4.0, c / 2.0),
        ] {
            // A finer lattice may exceed the size limit: then it is just not tried.
            let Ok((key, lattice)) = planner.lattice(r, cell, margin) else {
                continue;
            };
            if let Ok(path) = lattice.find_path_with(a, b, options.search()) {
                planner.keep(key, &lattice);
                return Ok((lattice, path, margin));
            }
        }
    }
    Ok((plain, plain_path, 0.0))
}

/// The taut front end's cell size: one map pixel, or the least whole number of pixels per
/// cell within the lattice size limit; or the cell size the caller set.
fn taut_cell(planner: &Planner, options: &PlanOptions) -> f64 {
    let grid = planner.grid();
    let cells = grid.width() as f64 * grid.height() as f64;
    let per_cell = (cells / MAX_LATTICE_CELLS as f64).sqrt().ceil().max(1.0);
    options
        .cell_size_set()
        .unwrap_or(grid.resolution() * per_cell)
}

/// True if the paper's lattice (cell size c) has a narrower window than the taut front
/// end's lattice of map pixels, so that it may connect poses that one does not (an
/// unreachable goal is otherwise not searched again).
fn paper_window_is_narrower(planner: &Planner, options: &PlanOptions) -> bool {
    let r = options.robot_radius();
    let window = |cell: f64| (2.0 * r / cell).ceil() * cell;
    window(options.cell_size()) < window(taut_cell(planner, options))
}

/// The taut front end's search: Jump Point Search on the window lattice of one cell per map
/// pixel (coarser only where that lattice would exceed its size limit, or the cell size set
/// in the options), inflated by the safety margin δ, then δ/4, then not at all.
fn taut_search(
    planner: &Planner,
    start: Pose,
    goal: Pose,
    options: &PlanOptions,
    margins: &[f64],
) -> Result<(Arc<SearchLattice>, LatticePath, f64, f64)> {
    let (a, b) = (start.position, goal.position);
    let r = options.robot_radius();
    let cell = taut_cell(planner, options);
    let mut last = None;
    let mut found: Vec<(Arc<SearchLattice>, LatticePath, f64)> = Vec::new();
    for (k, &margin) in margins.iter().enumerate() {
        if k > 0 && margin == margins[k - 1] {
            continue;
        }
        let (key, lattice) = planner.lattice(r, cell, margin)?;
        match lattice.find_path_with(a, b, SearchAlgorithm::Jps) {
            Ok(path) => {
                planner.keep(key, &lattice);
                found.push((lattice, path, margin));
            }
            Err(e) => last = Some(e),
        }
    }
    // The widest margin whose route is not a detour: a margin keeps the robot off the walls,
    // but where it closes a passage (or the lattice's rounding does) the route around may
    // be far longer than the geodesic. Lattice costs within MAX_DETOUR are the same route,
    // beyond LATTICE_DETOUR another; in between, the routes pulled taut at r decide.
    let shortest = found.iter().map(|f| f.1.cost).fold(f64::INFINITY, f64::min);
    let Some(k) = found.iter().position(|f| f.1.cost == shortest) else {
        // With a cell size the caller set (coarser than a pixel), a finer one may pass.
        let finest = planner.grid().resolution();
        return Err(match last {
            Some(Error::NoPath { expanded, .. })
                if options.cell_size_set().is_some() && cell > finest =>
            {
                let finer = Some((cell / 2.0).max(finest));
                Error::NoPath { expanded, finer }
            }
            Some(e) => e,
            None => Error::NoPath {
                expanded: 0,
                finer: None,
            },
        });
    };
    let waypoints =
        |f: &(Arc<SearchLattice>, LatticePath, f64)| f.1.waypoints(a, b, f.0.cell_size());
    let taut_length = |f: &(Arc<SearchLattice>, LatticePath, f64)| {
        taut::length(&taut::pull(&waypoints(f), planner.obstacles(), r, r + f.2))
    };
    let mut least = None;
    let i = (0..found.len())
        .find(|&i| {
            let cost = found[i].1.cost;
            i == k
                || cost <= (1.0 + MAX_DETOUR) * shortest
                || (cost < shortest / (1.0 - LATTICE_DETOUR) && {
                    // Routes that pass every island on the same side are one way round:
                    // pulled taut they are one path, no pull needed to know they are within
                    // MAX_DETOUR. (The pulls, stopping after their rounds, made 2 of the 60
                    // arena queries' margin routes look more than 3 % longer: the margin's
                    // curve is now kept there, 0.8 % shorter on one, the same on the other.)
                    let same = planner
                        .islands()
                        .same_side(&waypoints(&found[i]), &waypoints(&found[k]));
                    same == Some(true)
                })
                || (cost < shortest / (1.0 - LATTICE_DETOUR) && {
                    // The same test as `taut_length(i) ≤ (1 + MAX_DETOUR) · taut_length(k)`,
                    // decided as soon as a rounding round of the pull is within it.
                    let bound =
                        (1.0 + MAX_DETOUR) * *least.get_or_insert_with(|| taut_length(&found[k]));
                    let f = &found[i];
                    taut::length_below(&waypoints(f), planner.obstacles(), r, r + f.2, bound)
                        <= bound
                })
        })
        .unwrap_or(k);
    let (lattice, path, margin) = found.swap_remove(i);
    Ok((lattice, path, margin, shortest))
}

/// A shorter route through gaps the window lattice cannot pass, if there is one: the
/// robot's square window (side 2r) is wider than its disk across a diagonal gap, so a gap
/// between 2r and 2√2 r wide is lost to it. The lattice of the square inscribed in the disk
/// (side r√2) passes every gap the disk does. Only if its lattice route is shorter than
/// `shortest` (the window lattice's) and passes between walls where the window cannot
/// ([`blocked_sides`]), and then its path pulled taut at r is more than [`MAX_DETOUR`]
/// shorter than `length` (the curve found so far), is
/// the geodesic of a disk slightly larger than the robot computed, ρ = r + δ/4 (then r + δ/16, and never more than the ends' clearance): the
/// shortest path with slack ρ − r for the curve to round its corners in. Returns its
/// polyline (arcs as chords within (ρ − r)/8) and ρ; `None` if no gap route is shorter, or
/// its geodesic exceeds [`GAP_WORK`].
fn through_gaps(
    planner: &Planner,
    start: Pose,
    goal: Pose,
    options: &PlanOptions,
    cell: f64,
    (length, taut): (f64, f64),
    shortest: f64,
) -> Option<(Vec<Point2<f64>>, f64)> {
    let r = options.robot_radius();
    let (a, b) = (start.position, goal.position);
    let (key, lattice) = planner
        .lattice(r / std::f64::consts::SQRT_2, cell, 0.0)
        .ok()?;
    let inscribed = lattice.find_path_with(a, b, SearchAlgorithm::Jps).ok()?;
    planner.keep(key, &lattice);
    if inscribed.cost >= shortest {
        return None;
    }
    // Around each corner the smaller square cuts closer (3.5–4.5 % shorter on the bundled
    // maze's settings) without passing any gap: only a route that is shorter and passes
    // between two walls the window cannot is pulled taut and compared.
    let w = inscribed.waypoints(a, b, lattice.cell_size());
    let grid = planner.grid();
    // Jump points: the route between them is straight, checked every map cell. Where the
    // window is blocked along a stretch of the route, the stretch passes between walls if
    // they lie on opposite diagonal sides of it (or it hairpins round a wall's end).
    let step = grid.resolution();
    let mut sides = 0u8;
    let passes_gap = w.windows(2).any(|s| {
        let n = ((s[1] - s[0]).norm() / step).ceil().clamp(1.0, 1e7) as usize;
        (0..n).any(|k| {
            let q = blocked_sides(grid, s[0] + (s[1] - s[0]) * (k as f64 / n as f64), r);
            sides = if q == 0 { 0 } else { sides | q };
            sides & 0b1001 == 0b1001 || sides & 0b0110 == 0b0110
        })
    });
    if !passes_gap {
        return None;
    }
    let obstacles = planner.obstacles();
    let bound = (1.0 - MAX_DETOUR) * length;
    let shorter = |l: f64| l < bound;
    // The route is taken where both its taut polyline at r and the geodesic at ρ are shorter
    // (the same answer in either order). The geodesic is asked first: on the bundled maze's
    // random queries the pull said yes to every route the geodesic said no to (and on the
    // quality benchmark's other maps to none the geodesic said yes to), so asked first it
    // spares the pull (setting 1: −8 % per re-plan; setting 2, where the pull was the
    // cheaper no, +9 %; 60 random queries −4.6 %).
    let taut_is_shorter = || shorter(taut::length_below(&w, obstacles, r, 0.0, bound));
    let ends = obstacles.distance(a).min(obstacles.distance(b));
    let delta = options.safety_margin();
    let budget = GeodesicOptions::default().with_max_work(GAP_WORK);
    // The tighter slack only where the wider one finds no way through the gap: a route
    // that is merely not shorter with δ/4 is not taken with δ/16 either (it was, on the
    // bundled maze's setting 1, once the lattice route's curve got 1 % shorter: 5 rounds of
    // refinement in 3 mm of slack, 174 anchors, 15 % more travel time).
    for slack in [delta / 4.0, delta / 16.0] {
        // The ends may leave too little slack for any curve to use.
        let rho = (r + slack).min(ends);
        if rho - r <= delta / 64.0 {
            return None;
        }
        // The lattice route's taut polyline (pulled at r + δ, where the lattice allowed) is
        // usually a feasible path at ρ: the search below its length finds the same geodesic
        // with a fraction of the tangents; where it finds none, the search without it.
        let below = (taut * (1.0 + 1e-9)).max(taut + 1e-9);
        let found = geodesic_below(planner, a, b, rho, &budget, below)
            .or_else(|_| geodesic(planner, a, b, rho, &budget));
        if let Ok(g) = found {
            return (shorter(g.length) && taut_is_shorter())
                .then(|| (g.polyline((rho - r) / 8.0), rho));
        }
    }
    None
}

/// The columns and rows of the cells that the square of side 2r centred at `p` overlaps
/// (grid indices, possibly outside the grid); `None` if it spans more than 64 cells.
fn window(
    grid: &crate::map::OccupancyGrid,
    p: Point2<f64>,
    r: f64,
) -> Option<(std::ops::Range<i64>, std::ops::Range<i64>)> {
    let res = grid.resolution();
    let o = grid.origin();
    let span = |c: f64, o: f64| ((c - r - o) / res).floor()..((c + r - o) / res).ceil();
    let (xs, ys) = (span(p.x, o.x), span(p.y, o.y));
    if xs.end - xs.start > 64.0 || ys.end - ys.start > 64.0 {
        return None;
    }
    Some((
        xs.start as i64..xs.end as i64,
        ys.start as i64..ys.end as i64,
    ))
}

/// The sides of the robot's square window (side 2r) centred at `p` on which it overlaps
/// blocked cells (or the outside of the map), one bit per diagonal quadrant: 1 lower left,
/// 2 upper left, 4 lower right, 8 upper right (cells straddling p's row or column count for
/// none). A window more than 64 cells wide counts as blocked on every side.
fn blocked_sides(grid: &crate::map::OccupancyGrid, p: Point2<f64>, r: f64) -> u8 {
    let Some((xs, ys)) = window(grid, p, r) else {
        return 0b1111;
    };
    let res = grid.resolution();
    let o = grid.origin();
    // The columns left of p (a cell's right edge at or before p.x) come first in the window,
    // those right of it (its left edge at or after) last; the rows below and above likewise.
    let first = |range: &std::ops::Range<i64>, o: f64, test: &dyn Fn(f64) -> bool| {
        range
            .clone()
            .find(|&i| test(o + i as f64 * res))
            .unwrap_or(range.end)
    };
    let left_end = first(&xs, o.x, &|x0| x0 + res > p.x);
    let right_start = first(&xs, o.x, &|x0| x0 >= p.x);
    let below_end = first(&ys, o.y, &|y0| y0 + res > p.y);
    let above_start = first(&ys, o.y, &|y0| y0 >= p.y);
    let (w, h) = (grid.width() as i64, grid.height() as i64);
    let cells = grid.cells();
    // Any blocked cell (or one outside the map) in row iy, columns [a, b).
    let blocked = |iy: i64, a: i64, b: i64| {
        if a >= b {
            return false;
        }
        if iy < 0 || iy >= h || a < 0 || b > w {
            return true;
        }
        let row = (iy * w) as usize;
        cells[row + a as usize..row + b as usize]
            .iter()
            .any(|&c| c != crate::map::Occupancy::Free)
    };
    let mut sides = 0;
    for iy in ys.clone() {
        let above = if iy < below_end {
            0
        } else if iy >= above_start {
            1
        } else {
            continue;
        };
        if blocked(iy, xs.start, left_end) {
            sides |= 1 << above;
        }
        if blocked(iy, right_start, xs.end) {
            sides |= 1 << (2 + above);
        }
        if sides == 0b1111 {
            break;
        }
    }
    sides
}

/// The work budget of [`through_gaps`]' geodesic (see [`GeodesicOptions::with_max_work`]):
/// 2·10⁷ units, about 0.2 s; the project's maps need at most 5·10⁷ for a path across maze512,
/// most at most 10⁶.
const GAP_WORK: usize = 20_000_000;

/// How much shorter (relative) one lattice route must be than another to count as another
/// way round for certain: 8 % (between 3 and 8 %, their taut lengths decide). Lattice costs
/// differ more than lengths do — a window kept further from the walls (a margin), or a larger
/// one, goes round each corner wider on the lattice, 3.5–4.5 % in all on the bundled maze's
/// settings — so routes of the same homotopy stay within it, where a closed passage or a gap
/// usually makes tens of per cent.
const LATTICE_DETOUR: f64 = 0.08;

/// How much shorter (relative) a route must be to count as another: 3 % (taut lengths, or
/// the curves through a gap); lattice costs this close count as the same route.
const MAX_DETOUR: f64 = 0.03;

/// The anchor spacing along a taut path: `h/2` (2r by default). A C² curve through evenly
/// spaced points of a path of straight legs and arcs of radius ρ strays from it mostly where
/// an arc meets a leg (the curvature jumps by 1/ρ), by about `h²/(12ρ)`: for r = 0.2 m that
/// is 4 cm at h/2 = 0.4 m, inside the margin δ = r/4 the taut path keeps.
fn taut_spacing(options: &PlanOptions) -> f64 {
    options.spacing() / 2.0
}

/// The settings of the refinement, from the plan's options.
#[derive(Debug, Clone, Copy)]
struct Refinement<'a> {
    start_heading: f64,
    goal_heading: f64,
    /// Reproduce spacing h (m).
    spacing: f64,
    robot_radius: f64,
    /// Arc-length accuracy (m).
    accuracy: f64,
    obstacles: &'a Obstacles,
    clearance: &'a ClearanceOptions,
    max_refinements: usize,
    /// Anchors every this much along the polyline itself (the taut front end), instead of
    /// the reproduce anchors of a curve through it.
    along: Option<f64>,
}

/// The first curve of a [`refine`]ment: its anchors and their fit, before any check.
struct Sketch<'a> {
    input: Refinement<'a>,
    /// The polyline the anchors lie on, without coinciding vertices.
    waypoints: Vec<Point2<f64>>,
    anchors: Vec<Anchor>,
    spline: Spline,
}

/// The reproduce curve of `waypoints` (or the curve through anchors along them, for the
/// taut front end): where [`refine`] starts.
fn sketch<'a>(waypoints: &[Point2<f64>], input: Refinement<'a>) -> Result<Sketch<'a>> {
    positive("spacing", input.spacing)?;
    positive("robot radius", input.robot_radius)?;
    // Every curve below is fitted through points of this polyline (the reproduce curve
    // through its vertices): without coinciding vertices, no fit refuses its anchors.
    let waypoints = distinct(waypoints);
    let mut anchors = match input.along {
        Some(spacing) => polyline_anchors(&waypoints, spacing)?,
        None => reproduce_anchors(&waypoints, &input)?,
    };
    let spline = fit(&mut anchors, input.start_heading, input.goal_heading)?;
    Ok(Sketch {
        input,
        waypoints,
        anchors,
        spline,
    })
}

/// Clearance-aware smoothing (see the module docs): the `first` curve, refined around every
/// violation until certified or out of rounds, then the dense fallback. Returns the curve,
/// its certified clearance report and what was changed (margin and pushes left for the
/// caller, who did the search).
fn refine(first: Sketch<'_>) -> Result<(Spline, ClearanceReport, SafeReport)> {
    let Sketch {
        input,
        waypoints,
        mut anchors,
        mut spline,
    } = first;
    let waypoints = &waypoints;
    let (hs, hg, r) = (input.start_heading, input.goal_heading, input.robot_radius);
    let check = |s: &Spline| input.obstacles.check_spline(s, r, input.clearance);
    let n = waypoints.len() - 1;
    let initial = anchors.len() as isize;
    let mut report = SafeReport::default();
    let mut clearance = check(&spline)?;
    while !clearance.certified && report.rounds < input.max_refinements {
        report.rounds += 1;
        // Regions of t to refine: around each violation, one anchor beyond on each side. A
        // report that is clear but not certified (a near-tangency) gives no location: refine
        // everywhere.
        let knots = spline_knots(&spline, input.accuracy)?;
        let mut regions: Vec<(usize, usize)> = if clearance.violations.is_empty() {
            vec![(0, anchors.len() - 1)]
        } else {
            clearance
                .violations
                .iter()
                .map(|v| {
                    let a = knots.partition_point(|&s| s <= v.s_from).saturating_sub(2);
                    let b = (knots.partition_point(|&s| s < v.s_to) + 1).min(anchors.len() - 1);
                    (a, b)
                })
                .collect()
        };
        regions.sort_unstable();
        let mut merged: Vec<(usize, usize)> = Vec::new();
        for (a, b) in regions {
            match merged.last_mut() {
                Some(last) if a <= last.1 => last.1 = last.1.max(b),
                _ => merged.push((a, b)),
            }
        }
        report.refined_regions += merged.len();
        let mut next: Vec<Anchor> = Vec::with_capacity(anchors.len() * 2);
        let mut k = 0;
        for &(a, b) in &merged {
            next.extend_from_slice(&anchors[k..a]);
            let (ta, tb) = (anchors[a].t, anchors[b].t);
            let gap = (tb - ta) / (b - a).max(1) as f64;
            let step = (gap / 2.0).max(FINEST_STEP);
            let count = ((tb - ta) / step).ceil().max(1.0) as usize;
            next.push(anchors[a]);
            for j in 1..count {
                let t = ta + (tb - ta) * j as f64 / count as f64;
                next.push(Anchor {
                    t,
                    p: polyline_at(waypoints, t),
                });
            }
            next.push(anchors[b]);
            k = b + 1;
        }
        next.extend_from_slice(&anchors[k.min(anchors.len())..]);
        if next.len() > MAX_ANCHORS {
            // A long path refined everywhere: the fit would refuse the anchors (a valid
            // query must not fail with "bad anchors"); the fallback below is bounded.
            break;
        }
        grade(&mut next, waypoints);
        anchors = next;
        spline = fit(&mut anchors, hs, hg)?;
        clearance = check(&spline)?;
    }
    if !clearance.certified {
        // The last resort: the whole polyline, densely.
        report.fallback = true;
        // At most MAX_ANCHORS anchors: a 13 km polyline of 1.4 × 10⁵ vertices asked for
        // 1 000 001 at 1/8 of a step (issue 16).
        let count = ((n as f64 / FINEST_STEP).round() as usize).min(MAX_ANCHORS - 1);
        anchors = (0..=count)
            .map(|j| {
                let t = n as f64 * j as f64 / count as f64;
                Anchor {
                    t,
                    p: polyline_at(waypoints, t),
                }
            })
            .collect();
        grade(&mut anchors, waypoints);
        let dense = fit(&mut anchors, hs, hg)?;
        let dense_clearance = check(&dense)?;
        if dense_clearance.certified || dense_clearance.min_distance > clearance.min_distance {
            spline = dense;
            clearance = dense_clearance;
        }
    }
    report.added_anchors = spline.len() as isize + 1 - initial;
    Ok((spline, clearance, report))
}

/// The largest ratio of neighbouring anchor gaps that [`grade`] leaves: 2.5, above the 2 of
/// a gap halved beside an unsplit one (a split must not make its neighbour split in turn,
/// along the whole path, by a rounding), and low enough that a segment's tangent handles
/// ((2.5 + 1)/6 of its chord, about) stay shorter than its chord.
const MAX_GAP_RATIO: f64 = 2.5;

/// Splits every gap between anchors (at its middle in t, on the polyline) that is more than
/// [`MAX_GAP_RATIO`] times as long as a neighbouring gap, until none is (or the anchors
/// reach [`MAX_ANCHORS`]).
///
/// The PCBC gives every segment one unit of parameter (eq. 6–11), so a segment's end
/// tangents are about the mean of its neighbours' chords: a short segment beside one six
/// times longer gets tangent handles longer than its own chord, and folds. The refinement
/// halves gaps only around violations, so after a few rounds such jumps appear where a
/// refined stretch meets an unrefined one (a curve through a diagonal gap of the bundled
/// maze reached |κ| = 3·10¹⁰ 1/m with gaps of 3.2 cm beside 19.9 cm). Each round of
/// splitting halves the worst ratio, so a jump of ratio q costs about log₂ q anchors.
fn grade(anchors: &mut Vec<Anchor>, waypoints: &[Point2<f64>]) {
    // A gap this short in t is not split further (the polyline may double back on itself).
    const FINEST_T: f64 = FINEST_STEP / 64.0;
    for _ in 0..64 {
        let gaps: Vec<f64> = anchors
            .windows(2)
            .map(|w| (w[1].p - w[0].p).norm())
            .collect();
        let mut graded = Vec::with_capacity(anchors.len());
        for (i, w) in anchors.windows(2).enumerate() {
            graded.push(w[0]);
            let left = if i > 0 { gaps[i - 1] } else { f64::INFINITY };
            let right = gaps.get(i + 1).copied().unwrap_or(f64::INFINITY);
            if gaps[i] > MAX_GAP_RATIO * left.min(right) && w[1].t - w[0].t > FINEST_T {
                let t = 0.5 * (w[0].t + w[1].t);
                graded.push(Anchor {
                    t,
                    p: polyline_at(waypoints, t),
                });
            }
        }
        graded.extend(anchors.last().copied());
        if graded.len() == anchors.len() || graded.len() > MAX_ANCHORS {
            return;
        }
        *anchors = graded;
    }
}

/// The reproduce anchors (eq. 17–20) of a curve through `waypoints`, each with its
/// waypoint parameter t = segment + u.
fn reproduce_anchors(waypoints: &[Point2<f64>], input: &Refinement<'_>) -> Result<Vec<Anchor>> {
    let (hs, hg) = (input.start_heading, input.goal_heading);
    let first = Spline::fit(waypoints, hs, hg)?;
    let table = ArcLengthTable::new(&first, input.accuracy)?;
    let total = table.total_length();
    let m = anchor_gaps(total, input.spacing)?;
    let n = waypoints.len() - 1;
    Ok((0..=m)
        .map(|i| {
            if i == 0 {
                return Anchor {
                    t: 0.0,
                    p: waypoints[0],
                };
            }
            if i == m {
                return Anchor {
                    t: n as f64,
                    p: waypoints[n],
                };
            }
            let (seg, u) = table.locate(total * i as f64 / m as f64);
            Anchor {
                t: seg as f64 + u,
                p: first.segments()[seg].eval(u),
            }
        })
        .collect())
}

/// Points of the polyline `waypoints` at equal arc-length steps of at most `spacing`, each
/// with its waypoint parameter t.
fn polyline_anchors(waypoints: &[Point2<f64>], spacing: f64) -> Result<Vec<Anchor>> {
    let cumulative: Vec<f64> = std::iter::once(0.0)
        .chain(waypoints.windows(2).scan(0.0, |acc, w| {
            *acc += (w[1] - w[0]).norm();
            Some(*acc)
        }))
        .collect();
    let total = cumulative[cumulative.len() - 1];
    let m = anchor_gaps(total, spacing)?;
    let mut seg = 0;
    Ok((0..=m)
        .map(|i| {
            let s = total * i as f64 / m as f64;
            while seg + 2 < cumulative.len() && cumulative[seg + 1] < s {
                seg += 1;
            }
            let len = cumulative[seg + 1] - cumulative[seg];
            let u = if len > 0.0 {
                ((s - cumulative[seg]) / len).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let t = if i == m {
                (waypoints.len() - 1) as f64
            } else {
                seg as f64 + u
            };
            Anchor {
                t,
                p: polyline_at(waypoints, t),
            }
        })
        .collect())
}

/// Arc length at every anchor of `spline`.
fn spline_knots(spline: &Spline, accuracy: f64) -> Result<Vec<f64>> {
    let table = ArcLengthTable::new(spline, accuracy)?;
    Ok((0..=spline.len())
        .map(|i| table.segment_start(i).unwrap_or(0.0))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `grade` leaves no gap more than 2.5 times a neighbour's, every new anchor on the polyline
    /// between its neighbours in t, the old anchors kept, and costs about log₂ of the jump:
    /// a refined stretch (gaps of 1/32 of a leg) beside unrefined legs of a bent polyline.
    #[test]
    fn grading_bounds_the_ratio_of_neighbouring_gaps() {
        let waypoints: Vec<Point2<f64>> = (0..=12)
            .map(|i| {
                Point2::new(
                    0.2 * f64::from(i),
                    if i > 6 { 0.1 * f64::from(i - 6) } else { 0.0 },
                )
            })
            .collect();
        let mut t: Vec<f64> = (0..=4).map(f64::from).collect();
        t.extend((1..=64).map(|k| 4.0 + f64::from(k) / 32.0));
        t.extend((7..=12).map(f64::from));
        let before: Vec<Anchor> = t
            .iter()
            .map(|&t| Anchor {
                t,
                p: polyline_at(&waypoints, t),
            })
            .collect();
        let mut anchors = before.clone();
        grade(&mut anchors, &waypoints);
        let gaps: Vec<f64> = anchors
            .windows(2)
            .map(|w| (w[1].p - w[0].p).norm())
            .collect();
        for w in gaps.windows(2) {
            assert!(w[0] <= 2.5 * w[1] && w[1] <= 2.5 * w[0], "{w:?}");
        }
        assert!(anchors.windows(2).all(|w| w[0].t < w[1].t));
        for a in &anchors {
            assert!((a.p - polyline_at(&waypoints, a.t)).norm() == 0.0);
        }
        assert!(
            before
                .iter()
                .all(|b| anchors.iter().any(|a| a.t == b.t && a.p == b.p))
        );
        // Jumps of 32 and 35.8 on the two sides of the stretch: 4 halvings of the leg beside
        // each, one anchor each (1/2, 1/4, 1/8, 1/16 of the leg: 2 and 2.24 times the
        // stretch's gap), and the stretch itself untouched.
        assert_eq!(anchors.len(), before.len() + 8);
        // Even gaps are left as they are.
        let mut even: Vec<Anchor> = (0..=12)
            .map(|i| Anchor {
                t: f64::from(i),
                p: waypoints[i as usize],
            })
            .collect();
        let copy = even.clone();
        grade(&mut even, &waypoints);
        assert_eq!(even.len(), copy.len());
    }

    /// `blocked_sides` (rows and column ranges) equals the cell-by-cell scan it replaced
    /// (the oracle below, over the same `window`) on random maps, points (inside, near and outside the map, on cell
    /// edges) and radii.
    #[test]
    fn blocked_sides_equal_the_cell_by_cell_scan() {
        fn oracle(grid: &crate::map::OccupancyGrid, p: Point2<f64>, r: f64) -> u8 {
            let Some((xs, ys)) = window(grid, p, r) else {
                return 0b1111;
            };
            let (res, o) = (grid.resolution(), grid.origin());
            let mut sides = 0;
            for iy in ys {
                for ix in xs.clone() {
                    let blocked = usize::try_from(ix)
                        .ok()
                        .zip(usize::try_from(iy).ok())
                        .is_none_or(|(ix, iy)| !grid.is_free(ix, iy));
                    let (x0, y0) = (o.x + ix as f64 * res, o.y + iy as f64 * res);
                    let (left, right) = (x0 + res <= p.x, x0 >= p.x);
                    let (below, above) = (y0 + res <= p.y, y0 >= p.y);
                    if blocked && (left || right) && (below || above) {
                        sides |= 1 << (usize::from(right) * 2 + usize::from(above));
                    }
                }
            }
            sides
        }
        let mut rng = fastrand::Rng::with_seed(31);
        for _ in 0..300 {
            let (w, h) = (1 + rng.usize(0..30), 1 + rng.usize(0..30));
            let res = [0.05, 0.1, 0.25][rng.usize(0..3)];
            let density = rng.f64() * 0.5;
            let blocked: Vec<bool> = (0..w * h).map(|_| rng.f64() < density).collect();
            let origin = Point2::new(rng.f64() - 0.5, rng.f64() - 0.5);
            let grid = crate::map::OccupancyGrid::from_blocked(w, h, res, origin, blocked).unwrap();
            for _ in 0..100 {
                let on_edge = |v: f64, o: f64| ((v - o) / res).round() * res + o;
                let mut p = Point2::new(
                    origin.x + (rng.f64() * 1.4 - 0.2) * w as f64 * res,
                    origin.y + (rng.f64() * 1.4 - 0.2) * h as f64 * res,
                );
                if rng.bool() {
                    p.x = on_edge(p.x, origin.x);
                }
                if rng.bool() {
                    p.y = on_edge(p.y, origin.y);
                }
                let r = res * (0.3 + rng.f64() * 8.0);
                assert_eq!(blocked_sides(&grid, p, r), oracle(&grid, p, r), "{p} {r}");
            }
        }
    }

    /// Fuzz (plan) regression: the last anchor of a taut curve is the polyline's last vertex
    /// exactly, even where `a + (b − a)` rounds (a goal at x = 1.5e-57 after a vertex at 0.77
    /// ended the curve at x = 0, not at the goal). The whole input is
    /// `fuzz/corpus/plan/seed-regression-tiny-goal-coordinate`.
    #[test]
    fn the_polyline_ends_exactly_at_its_vertices() {
        let w = [
            Point2::new(0.77, -3.634),
            Point2::new(0.3, -3.634),
            Point2::new(1.516_630_635_615_966e-57, -3.634_239_130_434_782_5),
        ];
        assert_eq!(polyline_at(&w, 2.0), w[2]);
        assert_eq!(polyline_at(&w, 1.0), w[1]);
        assert_eq!(polyline_at(&w, 0.0), w[0]);
        let anchors = polyline_anchors(&w, 0.05).unwrap();
        assert_eq!(anchors.last().map(|a| a.p), Some(w[2]));
        assert_eq!(anchors[0].p, w[0]);
    }
}
