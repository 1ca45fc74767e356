//! The planner's settings: the start and goal poses and [`PlanOptions`], with the paper's
//! values as defaults.

use nalgebra::Point2;

use crate::clearance::ClearanceOptions;
use crate::curve::DEFAULT_ACCURACY;
use crate::error::{End, Error, Result, finite, positive};
use crate::plan::{DEFAULT_MAX_REFINEMENTS, EndTurns, FrontEnd};
use crate::profile::ProfileOptions;
use crate::resample::Method;
use crate::search::SearchAlgorithm;

/// A robot pose: position (m) and heading (rad, counter-clockwise from the x axis).
///
/// Serialised as the array `[x, y, heading]`, the CLI's JSON layout.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(from = "[f64; 3]", into = "[f64; 3]"))]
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

    /// Checks that the pose is finite; `end` names it in the error.
    ///
    /// # Errors
    /// [`Error::NonFinite`] naming the coordinate (`"start x"`, `"goal heading"`, …).
    pub fn validate(&self, end: End) -> Result<()> {
        let (x, y, h) = match end {
            End::Start => ("start x", "start y", "start heading"),
            End::Goal => ("goal x", "goal y", "goal heading"),
        };
        finite(x, self.position.x)?;
        finite(y, self.position.y)?;
        finite(h, self.heading)?;
        Ok(())
    }
}

impl From<[f64; 3]> for Pose {
    fn from([x, y, heading]: [f64; 3]) -> Self {
        Pose::new(x, y, heading)
    }
}

impl From<Pose> for [f64; 3] {
    fn from(p: Pose) -> Self {
        [p.position.x, p.position.y, p.heading]
    }
}

/// Planner settings, with the paper's values as defaults.
///
/// | setting | default | meaning |
/// |---|---|---|
/// | `robot_radius` | 0.2 m | the disk robot (the paper's Ø 0.4 m) |
/// | `cell_size` | = robot radius (the safe method: one map pixel) | search cell side `c`; the window is `⌈2r/c⌉` cells |
/// | `spacing` | = 4 × robot radius | anchor spacing `h` of the reproduce method: the paper tuned h ≈ 4r as the best trade-off between smoothness (larger h) and fidelity to the collision-free lattice path (smaller h) |
/// | `method` | safe | how anchors are chosen; `Method::Reproduce` is the paper's |
/// | `search` | A\* | [`SearchAlgorithm::AStar`] (the paper's) or [`SearchAlgorithm::Jps`]: the same optimal lattice length, much faster on open maps, possibly another of the equally short lattice paths |
/// | `safety_margin` | ¼ r | extra clearance δ of the lattice searched by the safe method (with c, then c/2, then δ/4, then 0 if no path) |
/// | `max_refinements` | 6 | refinement rounds of the safe method |
/// | `front_end` | [`FrontEnd::Taut`] | how the safe method finds the path it smooths |
/// | `end_turns` | auto for safe, curve for the others | turns in place at the ends ([`EndTurns`]) |
/// | `max_curvature` | none | a proven bound K on \|κ\| (1/m) |
/// | `clearance` | [`ClearanceOptions::default`] | settings of the certified check |
/// | `sample_step` | 0.01 m, or length / 10⁵ on paths over 1 km ([`DEFAULT_SAMPLES`]) | arc-length step of the output samples (the plan reports the one used) |
/// | `accuracy` | [`DEFAULT_ACCURACY`] | arc-length table accuracy (m) |
/// | `profile` | [`ProfileOptions::default`] | the robot's limits for the speed profile |
///
/// Setters are `with_*` and consume the options (`PlanOptions::default().with_robot_radius(0.3)`);
/// getters have the plain names and give the effective value (`cell_size()` is the robot
/// radius unless set). Deserialised, every missing field takes its default and an unknown one
/// is an error; the values are checked by [`PlanOptions::validate`], which every plan runs.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct PlanOptions {
    robot_radius: f64,
    cell_size: Option<f64>,
    spacing: Option<f64>,
    method: Method,
    search: SearchAlgorithm,
    sample_step: Option<f64>,
    accuracy: f64,
    safety_margin: Option<f64>,
    max_refinements: usize,
    front_end: FrontEnd,
    end_turns: Option<EndTurns>,
    max_curvature: Option<f64>,
    clearance: ClearanceOptions,
    profile: ProfileOptions,
}

/// The default arc-length step of the output samples (m), on paths up to 1 km.
pub const DEFAULT_SAMPLE_STEP: f64 = 0.01;

/// The most samples the default step gives a path: longer paths get a longer step
/// (`length / DEFAULT_SAMPLES`), well within [`MAX_SAMPLES`](crate::MAX_SAMPLES).
pub const DEFAULT_SAMPLES: usize = 100_000;

impl Default for PlanOptions {
    fn default() -> Self {
        PlanOptions {
            robot_radius: 0.2,
            cell_size: None,
            spacing: None,
            method: Method::default(),
            search: SearchAlgorithm::AStar,
            sample_step: None,
            accuracy: DEFAULT_ACCURACY,
            safety_margin: None,
            max_refinements: DEFAULT_MAX_REFINEMENTS,
            front_end: FrontEnd::default(),
            end_turns: None,
            max_curvature: None,
            clearance: ClearanceOptions::default(),
            profile: ProfileOptions::default(),
        }
    }
}

impl PlanOptions {
    /// Sets the robot radius (m). Cell size and spacing follow it unless set explicitly.
    pub fn with_robot_radius(mut self, r: f64) -> Self {
        self.robot_radius = r;
        self
    }

    /// Sets the search cell side `c` (m); `None` means the robot radius.
    pub fn with_cell_size(mut self, c: impl Into<Option<f64>>) -> Self {
        self.cell_size = c.into();
        self
    }

    /// Sets the anchor spacing `h` (m) of the reproduce method; `None` means 4 × radius.
    pub fn with_spacing(mut self, h: impl Into<Option<f64>>) -> Self {
        self.spacing = h.into();
        self
    }

    /// Sets the smoothing method.
    pub fn with_method(mut self, m: Method) -> Self {
        self.method = m;
        self
    }

    /// Sets the lattice search (A\* by default, as in the paper).
    pub fn with_search(mut self, algorithm: SearchAlgorithm) -> Self {
        self.search = algorithm;
        self
    }

    /// Sets the arc-length step of the output samples (m); `None` means
    /// [`DEFAULT_SAMPLE_STEP`], grown on long paths so that they get at most
    /// [`DEFAULT_SAMPLES`] samples (see [`PlanOptions::sample_step_for`]).
    pub fn with_sample_step(mut self, ds: impl Into<Option<f64>>) -> Self {
        self.sample_step = ds.into();
        self
    }

    /// Sets the arc-length accuracy (m).
    pub fn with_accuracy(mut self, a: f64) -> Self {
        self.accuracy = a;
        self
    }

    /// Sets the safe method's safety margin δ (m, in [0, r]); `None` means ¼ of the robot
    /// radius. The search cells are inflated by δ (see [`SearchLattice::with_margin`](crate::SearchLattice::with_margin)).
    pub fn with_safety_margin(mut self, delta: impl Into<Option<f64>>) -> Self {
        self.safety_margin = delta.into();
        self
    }

    /// Sets the safe method's refinement rounds before its dense fallback.
    pub fn with_max_refinements(mut self, rounds: usize) -> Self {
        self.max_refinements = rounds;
        self
    }

    /// Sets the safe method's front end (see [`FrontEnd`]).
    pub fn with_front_end(mut self, front_end: FrontEnd) -> Self {
        self.front_end = front_end;
        self
    }

    /// Sets how the path meets the start and goal headings; `None` means the method's
    /// default: [`EndTurns::Auto`] for the safe method, [`EndTurns::Curve`] (the paper's ends)
    /// for the paper's methods.
    pub fn with_end_turns(mut self, mode: impl Into<Option<EndTurns>>) -> Self {
        self.end_turns = mode.into();
        self
    }

    /// Sets a bound K (1/m) on the curvature: every returned curve then has |κ(s)| ≤ K
    /// everywhere, proven with the exact maximum ([`Spline::max_abs_curvature`]), with its
    /// clearance certified as well; `None` (the default): no bound. The safe method widens its
    /// turns and spaces its anchors out until both hold; a plan that cannot meet the bound
    /// fails with [`Error::CurvatureBound`].
    ///
    /// [`Spline::max_abs_curvature`]: crate::Spline::max_abs_curvature
    pub fn with_max_curvature(mut self, limit: impl Into<Option<f64>>) -> Self {
        self.max_curvature = limit.into();
        self
    }

    /// Sets the certified clearance check's settings.
    pub fn with_clearance(mut self, options: ClearanceOptions) -> Self {
        self.clearance = options;
        self
    }

    /// Sets the robot's limits for the speed profile of the plan.
    pub fn with_profile(mut self, options: ProfileOptions) -> Self {
        self.profile = options;
        self
    }

    /// The robot radius.
    pub fn robot_radius(&self) -> f64 {
        self.robot_radius
    }

    /// The effective cell size.
    pub fn cell_size(&self) -> f64 {
        self.cell_size.unwrap_or(self.robot_radius)
    }

    /// The cell size as set (`None`: the default of the search that uses it).
    pub(crate) fn cell_size_set(&self) -> Option<f64> {
        self.cell_size
    }

    /// The effective spacing.
    pub fn spacing(&self) -> f64 {
        self.spacing.unwrap_or(4.0 * self.robot_radius)
    }

    /// The method.
    pub fn method(&self) -> Method {
        self.method
    }

    /// The lattice search.
    pub fn search(&self) -> SearchAlgorithm {
        self.search
    }

    /// The sample step as set, or [`DEFAULT_SAMPLE_STEP`] (the step of every path shorter
    /// than 1 km; a longer one gets [`PlanOptions::sample_step_for`] its length).
    pub fn sample_step(&self) -> f64 {
        self.sample_step.unwrap_or(DEFAULT_SAMPLE_STEP)
    }

    /// The sample step as set (`None`: the default, which grows with the length).
    pub fn sample_step_set(&self) -> Option<f64> {
        self.sample_step
    }

    /// The sample step of a path `length` metres long: as set, or the default
    /// [`DEFAULT_SAMPLE_STEP`] grown to `length / DEFAULT_SAMPLES` on paths over 1 km, so
    /// that the default works for any path (a 13 km path gets 13 cm, 10⁵ samples).
    pub fn sample_step_for(&self, length: f64) -> f64 {
        self.sample_step
            .unwrap_or_else(|| DEFAULT_SAMPLE_STEP.max(length / DEFAULT_SAMPLES as f64))
    }

    /// The arc-length accuracy (m).
    pub fn accuracy(&self) -> f64 {
        self.accuracy
    }

    /// The effective safety margin δ of the safe method (m): as set, or ¼ of the robot radius.
    pub fn safety_margin(&self) -> f64 {
        self.safety_margin
            .unwrap_or(self.robot_radius / 4.0)
            .min(self.robot_radius)
    }

    /// The safe method's refinement rounds.
    pub fn max_refinements(&self) -> usize {
        self.max_refinements
    }

    /// The safe method's front end.
    pub fn front_end(&self) -> FrontEnd {
        self.front_end
    }

    /// How far along the path the direction of a turned end is taken (m): the robot radius,
    /// so that a lattice snap or a short hook at the end does not set it.
    pub fn end_reach(&self) -> f64 {
        self.robot_radius
    }

    /// The tightest curvature (1/m) [`EndTurns::Auto`] accepts at an end before it turns in
    /// place instead: 2/r, a turning radius of half the robot's radius, or the curvature
    /// bound if that is tighter.
    pub fn end_curvature(&self) -> f64 {
        let own = 2.0 / self.robot_radius;
        self.max_curvature.map_or(own, |k| k.min(own))
    }

    /// How the path meets the headings, the method's default unless set.
    pub fn end_turns(&self) -> EndTurns {
        self.end_turns.unwrap_or(match self.method {
            Method::Safe => EndTurns::Auto,
            _ => EndTurns::Curve,
        })
    }

    /// The curvature bound (1/m), if one is set.
    pub fn max_curvature(&self) -> Option<f64> {
        self.max_curvature
    }

    /// The certified clearance check's settings.
    pub fn clearance(&self) -> &ClearanceOptions {
        &self.clearance
    }

    /// The robot's limits for the speed profile.
    pub fn profile(&self) -> &ProfileOptions {
        &self.profile
    }

    /// Checks every setting.
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::OutOfRange`] naming the first bad setting.
    pub fn validate(&self) -> Result<()> {
        positive("robot radius", self.robot_radius)?;
        positive("cell size", self.cell_size())?;
        positive("spacing", self.spacing())?;
        positive("sample step", self.sample_step())?;
        positive("accuracy", self.accuracy)?;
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
        if let Some(k) = self.max_curvature {
            positive("max curvature", k)?;
        }
        if self.max_refinements > 64 {
            return Err(Error::OutOfRange {
                name: "max refinements",
                value: self.max_refinements as f64,
                expected: "must be at most 64",
            });
        }
        self.profile.validate()
    }
}
