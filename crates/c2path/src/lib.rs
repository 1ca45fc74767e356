//! # c2path
//!
//! Smooth, continuous-curvature paths for differential-drive robots, after
//! *"C² Piecewise Cubic Bezier Curve Based Smoothing Path for Mobile Robot"*
//! (Luan & Thinh, 2021).
//!
//! The pipeline, one folder or file per stage (each item below is re-exported at the crate
//! root):
//!
//! | stage | module | what |
//! |---|---|---|
//! | 1 | `map/` | the occupancy grid; PNG/PGM, MovingAI and ROS map_server loaders |
//! | 2 | `search/` | the paper's A\* over the robot-sized window lattice (and JPS) |
//! | 3–5 | `curve/` | one cubic Bezier, the C² PCBC fit (eq. 6–14), the u ↔ s table (eq. 15–16), samples and smoothness metrics |
//! | 6 | `resample.rs` | equidistant anchors (eq. 17–20), the regression-search baseline |
//! | 7 | `clearance/` | exact distances to the obstacles (parry BVH) and the certified curve check |
//! | 8 | `profile.rs` | the time-optimal speed profile and wheel speeds (eq. 1) |
//! | 9 | `plan/` | options, the planner, the safe method, and the plan (the one schema of every skin) |
//!
//! ```
//! use c2path::nalgebra::Point2;
//! use c2path::{Occupancy, OccupancyGrid, PlanOptions, Planner, Pose};
//!
//! // 3 m × 2 m of free space at 5 cm per pixel.
//! let grid = OccupancyGrid::filled(60, 40, 0.05, Point2::origin(), Occupancy::Free)?;
//! let plan = Planner::new(grid).plan(
//!     Pose::new(0.5, 0.5, 0.0),                          // x, y (m), heading (rad)
//!     Pose::new(2.5, 1.5, std::f64::consts::FRAC_PI_2),
//!     &PlanOptions::default(),                           // the paper's settings
//! )?;
//! assert_eq!(plan.anchors.first(), Some(&Point2::new(0.5, 0.5)));
//! assert!(plan.length > 2.0_f64.hypot(1.0));
//! # Ok::<(), c2path::Error>(())
//! ```
#![warn(missing_docs)]

mod clearance;
mod curve;
mod error;
mod geodesic;
mod map;
mod plan;
mod profile;
mod resample;
mod search;

pub use clearance::{
    ClearanceOptions, ClearanceReport, DEFAULT_DISTANCE_ACCURACY, DEFAULT_INTERVAL_TOLERANCE,
    DEFAULT_MAX_PIECES, Obstacles, TOUCH_TOLERANCE, Violation,
};
pub use curve::{
    ArcLengthTable, ArcLengthWalker, CubicBezier, CurvatureMax, CurveMetrics, DEFAULT_ACCURACY,
    DUPLICATE_TOLERANCE, MAX_ANCHORS, MAX_COORDINATE, MAX_SAMPLE_TURN, MAX_SAMPLES, MIN_ACCURACY,
    Sample, Spline, SplineCurvatureMax, curve_metrics, heading_vector, sample, sample_at,
    segment_length, turning_rate,
};
pub use error::{End, Error, Result};
pub use geodesic::{
    DEFAULT_MAX_WORK, Geodesic, GeodesicArc, GeodesicOptions, GeodesicStats, MIN_GEODESIC_RADIUS,
    geodesic,
};
pub use map::{
    DEFAULT_RESOLUTION, MAX_FILE_BYTES, MAX_IMAGE_SIDE, MAX_MAP_CELLS, Occupancy, OccupancyGrid,
    Scenario, Thresholds, decode_image, load_image, load_map, load_movingai_map, load_scenarios,
    movingai_cell, parse_movingai_map, parse_scenarios,
};
#[cfg(feature = "ros")]
pub use map::{
    MAX_YAML_BYTES, MapMode, RosMapYaml, YAW_TOLERANCE, decode_ros_image, load_ros_map,
    parse_ros_yaml,
};
#[cfg(feature = "serde")]
pub use plan::PlanReport;
pub use plan::{
    DEFAULT_MAX_REFINEMENTS, DEFAULT_SAMPLE_STEP, DEFAULT_SAMPLES, EndTurns, FrontEnd,
    LATTICE_CACHE, Plan, PlanOptions, Planner, Pose, SafeOutcome, SafeReport, SearchStats, Turn,
    plan, push_from_walls, safe_smooth,
};
pub use profile::{PROFILE_LIMITS, Profile, ProfileOptions, speed_profile};
pub use resample::{Method, equidistant_points, regression_search, reproduce};
pub use search::{
    LatticePath, MAX_LATTICE_CELLS, MAX_WINDOW, Node, SNAP_RADIUS_CELLS, SearchAlgorithm,
    SearchLattice, Searcher,
};

/// Re-export of the nalgebra version used in the public API.
pub use nalgebra;

/// The README's examples, compiled and run as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
pub struct ReadmeDoctests;
