//! The planner: a map prepared once (obstacles, a cache of search lattices), and the whole
//! pipeline in one call — start pose, goal pose, options → [`Plan`].

use std::sync::{Arc, Mutex, MutexGuard, OnceLock, PoisonError};

use nalgebra::Point2;

use super::ends::{self, Turn};
use super::options::{PlanOptions, Pose};
use super::report::{Plan, SearchStats};
use super::safe::safe_smooth_measured;
use crate::clearance::{ClearanceReport, Obstacles, TOUCH_TOLERANCE};
use crate::curve::{
    ArcLengthTable, DUPLICATE_TOLERANCE, MAX_ANCHORS, MAX_SAMPLES, Spline, peak_of,
    sample_with_peaks,
};
use crate::error::{End, Error, Result};
use crate::geodesic::{MapGraph, TANGENT_GRAPH_CACHE};
use crate::map::{Islands, OccupancyGrid};
use crate::profile::speed_profile;
use crate::resample::{Method, regression_search_clear, reproduce};
use crate::search::{LatticePath, SearchLattice};

/// A map prepared for planning: the grid and its obstacle structure, built once and reused
/// across queries, and the search lattices of the latest queries' settings.
#[derive(Debug)]
pub struct Planner {
    grid: OccupancyGrid,
    obstacles: Obstacles,
    /// The lattices used by the latest plans (see [`LATTICE_CACHE`]).
    lattices: RecentlyUsed<LatticeKey, SearchLattice>,
    /// The map's islands, found when a plan first compares two routes.
    islands: OnceLock<Islands>,
    /// The tangent graphs of the latest geodesics' radii (see `TANGENT_GRAPH_CACHE`).
    tangent_graphs: RecentlyUsed<u64, MapGraph>,
}

/// The values of the latest few keys used, most recent last, dropping the least recent past
/// `capacity`. A panic elsewhere while the list is held leaves it valid: every update is a
/// single push or removal.
#[derive(Debug)]
struct RecentlyUsed<K, V> {
    entries: Mutex<Vec<(K, Arc<V>)>>,
    capacity: usize,
}

impl<K: Copy + PartialEq, V> RecentlyUsed<K, V> {
    fn new(capacity: usize) -> Self {
        RecentlyUsed {
            entries: Mutex::new(Vec::new()),
            capacity,
        }
    }

    fn entries(&self) -> MutexGuard<'_, Vec<(K, Arc<V>)>> {
        self.entries.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// The value kept for `key`, if any.
    fn get(&self, key: K) -> Option<Arc<V>> {
        let entries = self.entries();
        entries
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| Arc::clone(v))
    }

    /// Keeps `value` for `key` as the most recently used.
    fn keep(&self, key: K, value: &Arc<V>) {
        let mut entries = self.entries();
        entries.retain(|(k, _)| *k != key);
        if entries.len() >= self.capacity {
            entries.remove(0);
        }
        entries.push((key, Arc::clone(value)));
    }

    /// A copy sharing the values kept.
    fn share(&self) -> Self {
        RecentlyUsed {
            entries: Mutex::new(self.entries().clone()),
            capacity: self.capacity,
        }
    }
}

/// How many search lattices a [`Planner`] keeps: a lattice depends only on the map, the robot
/// radius, the cell size and the safety margin, and building one (an erosion of the map, two
/// summed-area tables) was a quarter of a safe re-plan on the bundled maze. Four cover the
/// plain and the inflated lattice of two settings; only lattices a plan used are kept, so a
/// plan's peak memory is what it was without them, but for the search buffers a lattice of
/// at most 2²⁰ positions keeps for its next search (16 bytes a position, committed only where
/// a search went).
pub const LATTICE_CACHE: usize = 4;

/// A lattice's settings: robot radius, cell size and margin, as bits (equal iff identical).
pub(super) type LatticeKey = [u64; 3];

impl Clone for Planner {
    fn clone(&self) -> Self {
        Planner {
            grid: self.grid.clone(),
            obstacles: self.obstacles.clone(),
            lattices: self.lattices.share(),
            islands: self.islands.clone(),
            tangent_graphs: RecentlyUsed::new(TANGENT_GRAPH_CACHE),
        }
    }
}

/// The curve a method produced, before it is measured and sampled.
pub(super) struct Smoothed {
    pub(super) search: SearchStats,
    pub(super) waypoints: Vec<Point2<f64>>,
    pub(super) spline: Spline,
    pub(super) clearance: ClearanceReport,
    pub(super) turns: Vec<Turn>,
}

impl Planner {
    /// Prepares `grid` for planning (builds its obstacle structure).
    pub fn new(grid: OccupancyGrid) -> Self {
        let obstacles = Obstacles::new(&grid);
        Planner {
            grid,
            obstacles,
            lattices: RecentlyUsed::new(LATTICE_CACHE),
            islands: OnceLock::new(),
            tangent_graphs: RecentlyUsed::new(TANGENT_GRAPH_CACHE),
        }
    }

    /// The lattice of these settings, from the cache if a recent plan used it.
    pub(super) fn lattice(
        &self,
        r: f64,
        cell: f64,
        margin: f64,
    ) -> Result<(LatticeKey, Arc<SearchLattice>)> {
        let key = [r.to_bits(), cell.to_bits(), margin.to_bits()];
        if let Some(l) = self.lattices.get(key) {
            return Ok((key, l));
        }
        let lattice = SearchLattice::with_margin(&self.grid, r, cell, margin)?;
        Ok((key, Arc::new(lattice)))
    }

    /// Keeps `lattice` as the most recently used, dropping the least recent past
    /// [`LATTICE_CACHE`].
    pub(super) fn keep(&self, key: LatticeKey, lattice: &Arc<SearchLattice>) {
        self.lattices.keep(key, lattice);
    }

    /// The tangent graph of radius bits `key`, if a recent geodesic made it.
    pub(crate) fn tangent_graph(&self, key: u64) -> Option<Arc<MapGraph>> {
        self.tangent_graphs.get(key)
    }

    /// Keeps `graph` as the most recent, dropping the least recent past
    /// `TANGENT_GRAPH_CACHE`.
    pub(crate) fn keep_tangent_graph(&self, key: u64, graph: &Arc<MapGraph>) {
        self.tangent_graphs.keep(key, graph);
    }

    /// The map.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// The obstacle structure of the map.
    pub fn obstacles(&self) -> &Obstacles {
        &self.obstacles
    }

    /// The map's islands (found once, on first use).
    pub(super) fn islands(&self) -> &Islands {
        self.islands.get_or_init(|| Islands::new(&self.grid))
    }

    /// Checks a query before any work: finite poses, valid options, distinct ends, each end
    /// inside the map with the robot disk clear of the obstacles.
    ///
    /// # Errors
    /// As [`Planner::plan`], before the search.
    pub(super) fn check_query(&self, start: Pose, goal: Pose, options: &PlanOptions) -> Result<()> {
        start.validate(End::Start)?;
        goal.validate(End::Goal)?;
        options.validate()?;
        if (goal.position - start.position).norm() <= DUPLICATE_TOLERANCE {
            return Err(Error::StartEqualsGoal);
        }
        let r = options.robot_radius();
        for (pose, end) in [(start, End::Start), (goal, End::Goal)] {
            let p = pose.position;
            if !self.grid.contains(p) {
                return Err(Error::OutsideMap {
                    end,
                    x: p.x,
                    y: p.y,
                });
            }
            let distance = self.obstacles.distance(p);
            if distance < r - TOUCH_TOLERANCE {
                return Err(Error::InCollision {
                    end,
                    x: p.x,
                    y: p.y,
                    distance,
                    radius: r,
                });
            }
        }
        Ok(())
    }

    /// Plans a C² path from `start` to `goal`.
    ///
    /// Runs the paper's pipeline: A\* over the robot-sized window gives waypoints; the chosen
    /// [`Method`] picks the anchors (the safe method: see [`safe_smooth`](crate::safe_smooth)); the C² PCBC is
    /// fitted through them with the start and goal headings; the result is checked for
    /// clearance, measured, sampled and given its speed profile.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::OutOfRange`] for bad poses or options;
    /// [`Error::StartEqualsGoal`]; [`Error::InCollision`] if the robot disk at the start or
    /// goal overlaps an obstacle; [`Error::OutsideMap`], [`Error::Blocked`] and
    /// [`Error::NoPath`] from the search; [`Error::MapTooLarge`] if the cell size makes too
    /// many cells.
    pub fn plan(&self, start: Pose, goal: Pose, options: &PlanOptions) -> Result<Plan> {
        check_sample_step(start, goal, options)?;
        let (smoothed, safe, table) = match options.method() {
            Method::Safe => {
                let (outcome, table) = safe_smooth_measured(self, start, goal, options)?;
                let smoothed = Smoothed {
                    search: outcome.search,
                    waypoints: outcome.waypoints,
                    spline: outcome.spline,
                    clearance: outcome.clearance,
                    turns: outcome.turns,
                };
                (smoothed, Some(outcome.report), table)
            }
            method => (self.paper_method(method, start, goal, options)?, None, None),
        };
        let Smoothed {
            search,
            waypoints,
            spline,
            clearance,
            turns,
        } = smoothed;
        let table = match table {
            Some(table) => table,
            None => ArcLengthTable::new(&spline, options.accuracy())?,
        };
        // Each segment's exact max |κ| once: the bound, the samples and the report read it.
        let peaks = spline.segment_peaks();
        let peak = peak_of(peaks.iter().copied());
        if let Some(limit) = options.max_curvature()
            && (peak.value > limit || peak.value.is_nan())
        {
            return Err(Error::CurvatureBound {
                limit,
                best: peak.value,
                at: table.length_at(peak.segment, peak.u).unwrap_or(0.0),
            });
        }
        let sample_step = options.sample_step_for(table.total_length());
        let samples = sample_with_peaks(&spline, &table, sample_step, &peaks)?;
        let mut profile = speed_profile(&samples, options.profile())?;
        // The turns in place: the robot starts driving after the start turn and arrives
        // after the goal turn.
        let first = turns
            .iter()
            .filter(|t| t.at == End::Start)
            .map(|t| t.duration)
            .sum::<f64>();
        let all = turns.iter().map(|t| t.duration).sum::<f64>();
        profile.t.iter_mut().for_each(|t| *t += first);
        profile.travel_time += all;
        Ok(Plan {
            method: options.method(),
            robot_radius: options.robot_radius(),
            spacing: options.spacing(),
            start,
            goal,
            search,
            waypoints,
            anchors: spline.anchors(),
            max_abs_curvature: peak.value,
            length: table.total_length(),
            spline,
            sample_step,
            samples,
            clearance,
            safe,
            turns,
            profile,
        })
    }

    /// The paper's methods and its baselines: A\* on the plain lattice, then raw waypoints,
    /// regression search or the reproduce method (eq. 17–20).
    fn paper_method(
        &self,
        method: Method,
        start: Pose,
        goal: Pose,
        options: &PlanOptions,
    ) -> Result<Smoothed> {
        self.check_query(start, goal, options)?;
        let r = options.robot_radius();
        let (lattice, path) = self.paper_path(start, goal, options)?;
        let waypoints = path.waypoints(start.position, goal.position, lattice.cell_size());
        let (spline, ends) = ends::build(
            &waypoints,
            start.heading,
            goal.heading,
            options,
            &self.obstacles,
            |s| s,
            |s| (s, true),
            |ends| self.paper_curve(method, &waypoints, ends, options),
            Ok,
        )?;
        let clearance = self
            .obstacles
            .check_spline(&spline, r, options.clearance())?;
        Ok(Smoothed {
            search: SearchStats::of(options.search(), &lattice, &path),
            waypoints,
            spline,
            clearance,
            turns: ends.turns,
        })
    }

    /// The paper's lattice path: A\* on the lattice of cell size c (the robot radius unless
    /// set). A lattice aligned to the map's origin can miss a passage the robot fits
    /// through; with the default cell size, finer lattices are tried in turn (c/2, c/4, …,
    /// down to the map's resolution) before there is no path, and the plan's
    /// `search.cell_size` says which one found it. With a cell size set, only that one is
    /// searched, and its no-path error suggests a finer one.
    pub(super) fn paper_path(
        &self,
        start: Pose,
        goal: Pose,
        options: &PlanOptions,
    ) -> Result<(Arc<SearchLattice>, LatticePath)> {
        let r = options.robot_radius();
        let finest = self.grid.resolution();
        let mut cell = options.cell_size();
        loop {
            let (key, lattice) = self.lattice(r, cell, 0.0)?;
            match lattice.find_path_with(start.position, goal.position, options.search()) {
                Ok(path) => {
                    self.keep(key, &lattice);
                    return Ok((lattice, path));
                }
                Err(Error::NoPath { expanded, .. }) if cell > finest => {
                    if options.cell_size_set().is_some() {
                        let finer = Some((cell / 2.0).max(finest));
                        return Err(Error::NoPath { expanded, finer });
                    }
                    cell = (cell / 2.0).max(finest);
                }
                Err(Error::Blocked { .. })
                    if cell > finest && options.cell_size_set().is_none() =>
                {
                    cell = (cell / 2.0).max(finest);
                }
                Err(e) => return Err(e),
            }
        }
    }

    /// The curve of one of the paper's methods through `waypoints`, leaving and reaching
    /// them along the headings of `ends`.
    fn paper_curve(
        &self,
        method: Method,
        waypoints: &[Point2<f64>],
        ends: &ends::Ends,
        options: &PlanOptions,
    ) -> Result<Spline> {
        let r = options.robot_radius();
        let (sh, gh) = (ends.start_heading, ends.goal_heading);
        Ok(match method {
            Method::Raw => Spline::fit(waypoints, sh, gh)?,
            Method::Regression => {
                // The other methods fit the waypoints themselves and refuse more than
                // MAX_ANCHORS there; refuse them here too, before the search.
                if waypoints.len() > MAX_ANCHORS {
                    return Err(Error::BadAnchors {
                        reason: format!(
                            "{} waypoints exceed the limit of {MAX_ANCHORS}",
                            waypoints.len()
                        ),
                    });
                }
                // The scan of `regression_search` with this visibility, ranges of waypoints
                // proven out of sight skipped (same output).
                let kept = regression_search_clear(waypoints, &self.obstacles, r);
                Spline::fit(&kept, sh, gh)?
            }
            _ => reproduce(waypoints, sh, gh, options.spacing(), options.accuracy())?,
        })
    }
}

/// A sample step set too small for the query, refused before the work: every path is at
/// least as long as the straight line from start to goal, so a step that gives that line
/// [`MAX_SAMPLES`] samples fails for every path (the default step never does).
fn check_sample_step(start: Pose, goal: Pose, options: &PlanOptions) -> Result<()> {
    let Some(step) = options.sample_step_set() else {
        return Ok(());
    };
    let chord = (goal.position - start.position).norm();
    if chord / step >= MAX_SAMPLES as f64 {
        return Err(Error::OutOfRange {
            name: "sample step",
            value: step,
            expected: "too small for the distance from start to goal (more than 10⁶ samples): set a larger one, or leave it unset for the default",
        });
    }
    Ok(())
}

/// Plans on `grid` in one call; see [`Planner::plan`]. Build a [`Planner`] instead to reuse
/// the obstacle structure across queries.
///
/// # Errors
/// As [`Planner::plan`].
pub fn plan(grid: &OccupancyGrid, start: Pose, goal: Pose, options: &PlanOptions) -> Result<Plan> {
    Planner::new(grid.clone()).plan(start, goal, options)
}
