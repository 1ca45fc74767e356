//! Stage 9: the whole pipeline in one call — map, start pose, goal pose, options → path.

use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

use nalgebra::Point2;

use super::safe::{DEFAULT_MAX_REFINEMENTS, SafeInputs, SafeReport, push_from_walls, safe_smooth};
use crate::clearance::{ClearanceOptions, ClearanceReport, Obstacles, TOUCH_TOLERANCE};
use crate::curve::{ArcLengthTable, DEFAULT_ACCURACY};
use crate::curve::{DUPLICATE_TOLERANCE, MAX_ANCHORS, Spline};
use crate::error::{End, Error, Result, finite, positive};
use crate::map::OccupancyGrid;
use crate::resample::{Method, regression_search, reproduce};
use crate::search::{LatticePath, SearchAlgorithm, SearchLattice};

/// The most samples a plan may ask for (`length / sample_step`): 10⁶, a 10 km path at 1 cm.
///
/// A plan costs a few hundred bytes per sample (samples, speed profile, JSON or typed arrays
/// downstream): at the former 10⁷ one CLI run took 52 s and 6.2 GB (issue #7); at 10⁶ the
/// worst case is about 3 s and 0.6 GB (release build).
pub const MAX_SAMPLES: usize = 1_000_000;

/// A robot pose: position (m) and heading (rad, counter-clockwise from the x axis).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Pose {
    /// World position, metres.
    pub position: Point2<f64>,
    /// Heading, radians.
    pub heading: f64,
}

impl Pose {
    /// A pose from coordinates (m) and a heading (rad).
    pub fn new(x: f64, y: f64, heading: f64) -> Self {
        Pose {
            position: Point2::new(x, y),
            heading,
        }
    }

    fn validate(&self, which: &'static str) -> Result<()> {
        let (x, y, h) = match which {
            "start" => ("start x", "start y", "start heading"),
            _ => ("goal x", "goal y", "goal heading"),
        };
        finite(x, self.position.x)?;
        finite(y, self.position.y)?;
        finite(h, self.heading)?;
        Ok(())
    }
}

/// Planner settings, with the paper's values as defaults.
///
/// | setting | default | meaning |
/// |---|---|---|
/// | `robot_radius` | 0.2 m | the disk robot (the paper's Ø 0.4 m) |
/// | `cell_size` | = robot radius | search cell side `c`; the window is `⌈2r/c⌉` cells |
/// | `spacing` | = 4 × robot radius | anchor spacing `h` of the reproduce method: the paper tuned h ≈ 4r as the best trade-off between smoothness (larger h) and fidelity to the collision-free lattice path (smaller h) |
/// | `method` | safe | how anchors are chosen; `Method::Reproduce` is the paper's |
/// | `search` | A\* | [`SearchAlgorithm::AStar`] (the paper's) or [`SearchAlgorithm::Jps`]: the same optimal lattice length, much faster on open maps, possibly another of the equally short lattice paths |
/// | `safety_margin` | ¼ r | extra clearance δ of the lattice searched by the safe method (with c, then c/2, then δ/4, then 0 if no path) |
/// | `max_refinements` | 6 | refinement rounds of the safe method |
/// | `clearance` | [`ClearanceOptions::default`] | settings of the certified check |
/// | `sample_step` | 0.01 m | arc-length step of the output samples |
/// | `accuracy` | [`DEFAULT_ACCURACY`] | arc-length table accuracy (m) |
/// | `curvature_accuracy` | 10⁻³ | unused: max \|κ\| is exact ([`Spline::max_abs_curvature`]) |
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct PlanOptions {
    robot_radius: f64,
    cell_size: Option<f64>,
    spacing: Option<f64>,
    method: Method,
    #[cfg_attr(feature = "serde", serde(default))]
    search: SearchAlgorithm,
    sample_step: f64,
    accuracy: f64,
    curvature_accuracy: f64,
    safety_margin: Option<f64>,
    max_refinements: usize,
    clearance: ClearanceOptions,
}

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            robot_radius: 0.2,
            cell_size: None,
            spacing: None,
            method: Method::default(),
            search: SearchAlgorithm::AStar,
            sample_step: 0.01,
            accuracy: DEFAULT_ACCURACY,
            curvature_accuracy: 1e-3,
            safety_margin: None,
            max_refinements: DEFAULT_MAX_REFINEMENTS,
            clearance: ClearanceOptions::default(),
        }
    }
}

impl PlanOptions {
    /// Sets the robot radius (m). Cell size and spacing follow it unless set explicitly.
    pub fn robot_radius(mut self, r: f64) -> Self {
        self.robot_radius = r;
        self
    }

    /// Sets the search cell side `c` (m); `None` means the robot radius.
    pub fn cell_size(mut self, c: impl Into<Option<f64>>) -> Self {
        self.cell_size = c.into();
        self
    }

    /// Sets the anchor spacing `h` (m) of the reproduce method; `None` means 4 × radius.
    pub fn spacing(mut self, h: impl Into<Option<f64>>) -> Self {
        self.spacing = h.into();
        self
    }

    /// Sets the smoothing method.
    pub fn method(mut self, m: Method) -> Self {
        self.method = m;
        self
    }

    /// Sets the lattice search (A\* by default, as in the paper).
    pub fn search(mut self, algorithm: SearchAlgorithm) -> Self {
        self.search = algorithm;
        self
    }

    /// Sets the arc-length step of the output samples (m).
    pub fn sample_step(mut self, ds: f64) -> Self {
        self.sample_step = ds;
        self
    }

    /// Sets the arc-length accuracy (m).
    pub fn accuracy(mut self, a: f64) -> Self {
        self.accuracy = a;
        self
    }

    /// Sets the former relative accuracy of the max |κ| search; unused (still validated):
    /// [`Spline::max_abs_curvature`] is now exact.
    pub fn curvature_accuracy(mut self, a: f64) -> Self {
        self.curvature_accuracy = a;
        self
    }

    /// Sets the safe method's safety margin δ (m, in [0, r]); `None` means ¼ of the robot
    /// radius. The search cells are inflated by δ (see [`SearchLattice::with_margin`]).
    pub fn safety_margin(mut self, delta: impl Into<Option<f64>>) -> Self {
        self.safety_margin = delta.into();
        self
    }

    /// Sets the safe method's refinement rounds before its dense fallback.
    pub fn max_refinements(mut self, rounds: usize) -> Self {
        self.max_refinements = rounds;
        self
    }

    /// Sets the certified clearance check's settings.
    pub fn clearance(mut self, options: ClearanceOptions) -> Self {
        self.clearance = options;
        self
    }

    /// The robot radius.
    pub fn get_robot_radius(&self) -> f64 {
        self.robot_radius
    }

    /// The effective cell size.
    pub fn get_cell_size(&self) -> f64 {
        self.cell_size.unwrap_or(self.robot_radius)
    }

    /// The effective spacing.
    pub fn get_spacing(&self) -> f64 {
        self.spacing.unwrap_or(4.0 * self.robot_radius)
    }

    /// The method.
    pub fn get_method(&self) -> Method {
        self.method
    }

    /// The lattice search.
    pub fn get_search(&self) -> SearchAlgorithm {
        self.search
    }

    /// The sample step.
    pub fn get_sample_step(&self) -> f64 {
        self.sample_step
    }

    /// Checks every setting.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::OutOfRange`] naming the first bad setting.
    pub fn validate(&self) -> Result<()> {
        positive("robot radius", self.robot_radius)?;
        positive("cell size", self.get_cell_size())?;
        positive("spacing", self.get_spacing())?;
        positive("sample step", self.sample_step)?;
        positive("accuracy", self.accuracy)?;
        positive("curvature accuracy", self.curvature_accuracy)?;
        if let Some(delta) = self.safety_margin {
            finite("safety margin", delta)?;
            if delta < 0.0 || delta > self.robot_radius {
                return Err(Error::OutOfRange {
                    name: "safety margin",
                    value: delta,
                    expected: "must be in [0, robot radius]",
                });
            }
        }
        if self.max_refinements > 64 {
            return Err(Error::OutOfRange {
                name: "max refinements",
                value: self.max_refinements as f64,
                expected: "must be at most 64",
            });
        }
        Ok(())
    }
}

/// What the search stage did.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SearchStats {
    /// Search cell side `c` (m).
    pub cell_size: f64,
    /// Window side `k` (cells).
    pub window: usize,
    /// Nodes expanded by A\*.
    pub expanded: usize,
    /// Length of the lattice path (m).
    pub lattice_length: f64,
}

/// One point of the sampled path.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Sample {
    /// Arc length from the start (m).
    pub s: f64,
    /// Position x (m).
    pub x: f64,
    /// Position y (m).
    pub y: f64,
    /// Tangent heading (rad).
    pub heading: f64,
    /// Signed curvature (1/m, left turns positive).
    pub curvature: f64,
}

/// A planned path and what it took.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Plan {
    /// The method that chose the anchors.
    pub method: Method,
    /// The spacing `h` used (m).
    pub spacing: f64,
    /// Search statistics.
    pub search: SearchStats,
    /// The A\* waypoints: start, lattice positions, goal.
    pub waypoints: Vec<Point2<f64>>,
    /// The anchors of the final curve.
    pub anchors: Vec<Point2<f64>>,
    /// The final C² curve.
    pub spline: Spline,
    /// Its arc length (m).
    pub length: f64,
    /// Its largest |κ| (1/m): the exact maximum ([`Spline::max_abs_curvature`]), an upper
    /// bound within ~10⁻¹⁵ relative.
    pub max_abs_curvature: f64,
    /// Samples every `sample_step` of arc length, plus the end.
    pub samples: Vec<Sample>,
    /// The certified clearance check of the final curve (for every method).
    pub clearance: ClearanceReport,
    /// What the safe method changed (`None` for the other methods).
    pub safe: Option<SafeReport>,
}

/// A map prepared for planning: the grid and its obstacle structure, built once and reused
/// across queries, and the search lattices of the latest queries' settings.
#[derive(Debug)]
pub struct Planner {
    grid: OccupancyGrid,
    obstacles: Obstacles,
    /// The lattices used by the latest plans, most recent last (see [`LATTICE_CACHE`]).
    lattices: Mutex<Vec<(LatticeKey, Arc<SearchLattice>)>>,
}

/// How many search lattices a [`Planner`] keeps: a lattice depends only on the map, the robot
/// radius, the cell size and the safety margin, and building one (an erosion of the map, two
/// summed-area tables) was a quarter of a safe re-plan on the bundled maze. Four cover the
/// plain and the inflated lattice of two settings; only lattices a plan used are kept, so a
/// plan's peak memory is what it was without them.
pub const LATTICE_CACHE: usize = 4;

/// A lattice's settings: robot radius, cell size and margin, as bits (equal iff identical).
type LatticeKey = [u64; 3];

impl Clone for Planner {
    fn clone(&self) -> Self {
        Planner {
            grid: self.grid.clone(),
            obstacles: self.obstacles.clone(),
            lattices: Mutex::new(self.cached().clone()),
        }
    }
}

impl Planner {
    /// Prepares `grid` for planning (builds its obstacle structure).
    pub fn new(grid: OccupancyGrid) -> Self {
        let obstacles = Obstacles::new(&grid);
        Planner {
            grid,
            obstacles,
            lattices: Mutex::new(Vec::new()),
        }
    }

    /// The lattice cache (a panic elsewhere while it was held leaves it valid: every update
    /// is a single push or removal).
    fn cached(&self) -> MutexGuard<'_, Vec<(LatticeKey, Arc<SearchLattice>)>> {
        self.lattices.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// The lattice of these settings, from the cache if a recent plan used it.
    fn lattice(&self, r: f64, cell: f64, margin: f64) -> Result<(LatticeKey, Arc<SearchLattice>)> {
        let key = [r.to_bits(), cell.to_bits(), margin.to_bits()];
        if let Some((_, l)) = self.cached().iter().find(|(k, _)| *k == key) {
            return Ok((key, Arc::clone(l)));
        }
        let lattice = SearchLattice::with_margin(&self.grid, r, cell, margin)?;
        Ok((key, Arc::new(lattice)))
    }

    /// Keeps `lattice` as the most recently used, dropping the least recent past
    /// [`LATTICE_CACHE`].
    fn keep(&self, key: LatticeKey, lattice: &Arc<SearchLattice>) {
        let mut cache = self.cached();
        cache.retain(|(k, _)| *k != key);
        if cache.len() >= LATTICE_CACHE {
            cache.remove(0);
        }
        cache.push((key, Arc::clone(lattice)));
    }

    /// The map.
    pub fn grid(&self) -> &OccupancyGrid {
        &self.grid
    }

    /// The obstacle structure of the map.
    pub fn obstacles(&self) -> &Obstacles {
        &self.obstacles
    }

    /// Plans a C² path from `start` to `goal`.
    ///
    /// Runs the paper's pipeline: A\* over the robot-sized window gives waypoints; the chosen
    /// [`Method`] picks the anchors; the C² PCBC is fitted through them with the start and
    /// goal headings; the result is measured and sampled.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::OutOfRange`] for bad poses or options;
    /// [`Error::StartEqualsGoal`]; [`Error::InCollision`] if the robot disk at the start or
    /// goal overlaps an obstacle; [`Error::OutsideMap`], [`Error::Blocked`] and
    /// [`Error::NoPath`] from the search; [`Error::MapTooLarge`] if the cell size makes too
    /// many cells.
    pub fn plan(&self, start: Pose, goal: Pose, options: &PlanOptions) -> Result<Plan> {
        start.validate("start")?;
        goal.validate("goal")?;
        options.validate()?;
        if (goal.position - start.position).norm() <= DUPLICATE_TOLERANCE {
            return Err(Error::StartEqualsGoal);
        }
        let r = options.robot_radius;
        let c = options.get_cell_size();
        let h = options.get_spacing();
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
        let (plain_key, plain) = self.lattice(r, c, 0.0)?;
        self.keep(plain_key, &plain);
        let (lattice, path, margin) = match options.method {
            Method::Safe => self.search_with_margin(&plain, start, goal, options)?,
            _ => {
                let path = plain.find_path_with(start.position, goal.position, options.search)?;
                (plain, path, 0.0)
            }
        };
        let mut waypoints = path.waypoints(start.position, goal.position, lattice.cell_size());
        let pushed = if options.method == Method::Safe && margin == 0.0 {
            let target = options.safety_margin.unwrap_or(r / 4.0).min(r);
            push_from_walls(&mut waypoints, &self.obstacles, r, target)
        } else {
            0
        };
        let (sh, gh) = (start.heading, goal.heading);
        let mut safe = None;
        let (spline, clearance) = match options.method {
            Method::Safe => {
                let input = SafeInputs {
                    start_heading: sh,
                    goal_heading: gh,
                    spacing: h,
                    robot_radius: r,
                    accuracy: options.accuracy,
                    obstacles: &self.obstacles,
                    clearance: options.clearance,
                    max_refinements: options.max_refinements,
                };
                let (spline, clearance, mut report) = safe_smooth(&waypoints, &input)?;
                report.margin = margin;
                report.pushed = pushed;
                safe = Some(report);
                (spline, clearance)
            }
            method => {
                let spline = match method {
                    Method::Raw => Spline::fit(&waypoints, sh, gh)?,
                    Method::Regression => {
                        // The other methods fit the waypoints themselves and refuse more than
                        // MAX_ANCHORS there; refuse them here too, before the O(n²) scan.
                        if waypoints.len() > MAX_ANCHORS {
                            return Err(Error::BadAnchors {
                                reason: format!(
                                    "{} waypoints exceed the limit of {MAX_ANCHORS}",
                                    waypoints.len()
                                ),
                            });
                        }
                        // r was validated above, so the visibility test cannot fail.
                        let kept = regression_search(&waypoints, |a, b| {
                            matches!(self.obstacles.segment_clear(a, b, r), Ok(true))
                        });
                        Spline::fit(&kept, sh, gh)?
                    }
                    _ => reproduce(&waypoints, sh, gh, h, options.accuracy)?,
                };
                let clearance = self
                    .obstacles
                    .check_spline(&spline, r, &options.clearance)?;
                (spline, clearance)
            }
        };
        let table = ArcLengthTable::new(&spline, options.accuracy)?;
        let length = table.total_length();
        let samples = sample(&spline, &table, options.sample_step)?;
        Ok(Plan {
            method: options.method,
            spacing: h,
            search: SearchStats {
                cell_size: lattice.cell_size(),
                window: lattice.window(),
                expanded: path.expanded,
                lattice_length: path.cost,
            },
            waypoints,
            anchors: spline.anchors(),
            max_abs_curvature: spline.max_abs_curvature(),
            spline,
            length,
            samples,
            clearance,
            safe,
        })
    }

    /// The safe method's search: if the plain lattice connects the poses, the lattice
    /// inflated by the safety margin δ, first with the cell size c, then with c/2 (which can
    /// centre the window in a passage an odd number of cells wide), then both with δ/4; the
    /// plain lattice's path (margin 0) if none connects them.
    fn search_with_margin(
        &self,
        plain: &Arc<SearchLattice>,
        start: Pose,
        goal: Pose,
        options: &PlanOptions,
    ) -> Result<(Arc<SearchLattice>, LatticePath, f64)> {
        // The paper's lattice first: safe plans exactly where it has a path (the inflated
        // lattices of cell size c are subsets of it), and an unreachable goal costs one
        // search, not five.
        let plain_path = plain.find_path_with(start.position, goal.position, options.search)?;
        let r = options.robot_radius;
        let c = options.get_cell_size();
        let delta = options.safety_margin.unwrap_or(r / 4.0).min(r);
        if delta > 0.0 {
            for (margin, cell) in [
                (delta, c),
                (delta, c / 2.0),
                (delta / 4.0, c),
                (delta / 4.0, c / 2.0),
            ] {
                // A finer lattice may exceed the size limit: then it is just not tried.
                let Ok((key, lattice)) = self.lattice(r, cell, margin) else {
                    continue;
                };
                let (a, b) = (start.position, goal.position);
                if let Ok(path) = lattice.find_path_with(a, b, options.search) {
                    self.keep(key, &lattice);
                    return Ok((lattice, path, margin));
                }
            }
        }
        Ok((Arc::clone(plain), plain_path, 0.0))
    }
}

/// Plans on `grid` in one call; see [`Planner::plan`]. Build a [`Planner`] instead to reuse
/// the obstacle structure across queries.
///
/// # Errors
/// As [`Planner::plan`].
pub fn plan(grid: &OccupancyGrid, start: Pose, goal: Pose, options: &PlanOptions) -> Result<Plan> {
    Planner::new(grid.clone()).plan(start, goal, options)
}

/// Samples `spline` every `step` of arc length, plus its end point.
///
/// # Errors
/// [`Error::OutOfRange`] if that makes more than [`MAX_SAMPLES`] samples.
pub fn sample(spline: &Spline, table: &ArcLengthTable, step: f64) -> Result<Vec<Sample>> {
    positive("sample step", step)?;
    let total = table.total_length();
    let n = (total / step).floor();
    if n >= MAX_SAMPLES as f64 {
        return Err(Error::OutOfRange {
            name: "sample step",
            value: step,
            expected: "too small for the path length (more than 10⁶ samples)",
        });
    }
    let n = n as usize;
    let mut out = Vec::with_capacity(n + 2);
    let mut push = |s: f64, seg: usize, u: f64| {
        let b = &spline.segments()[seg];
        let p = b.eval(u);
        out.push(Sample {
            s,
            x: p.x,
            y: p.y,
            heading: b.heading(u),
            curvature: b.curvature(u),
        });
    };
    let mut walker = table.walker();
    for i in 0..=n {
        let s = i as f64 * step;
        let (seg, u) = walker.locate(s);
        push(s, seg, u);
    }
    if total - n as f64 * step > 1e-9 {
        push(total, spline.len() - 1, 1.0);
    }
    Ok(out)
}
