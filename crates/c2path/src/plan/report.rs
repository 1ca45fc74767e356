//! What a plan returns: the path and everything measured on it, the one schema of the plan
//! for every skin (CLI JSON, browser, Python).

use nalgebra::Point2;

#[cfg(doc)]
use super::options::PlanOptions;
use super::options::Pose;
use crate::clearance::ClearanceReport;
use crate::curve::{Sample, Spline};
use crate::plan::SafeReport;
use crate::profile::Profile;
use crate::resample::Method;
use crate::search::{LatticePath, SearchLattice};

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

impl SearchStats {
    /// The statistics of `path`, found on `lattice`.
    pub(crate) fn of(lattice: &SearchLattice, path: &LatticePath) -> Self {
        SearchStats {
            cell_size: lattice.cell_size(),
            window: lattice.window(),
            expanded: path.expanded,
            lattice_length: path.cost,
        }
    }
}

/// A planned path and what it took.
///
/// This is the schema of the plan as it leaves the library: serialised with serde, it is the
/// CLI's `--json` document (inside a [`PlanReport`], which adds the map's name and the time),
/// the browser binding's plan object and the Python package's `Plan.to_dict()`. Points are
/// `[x, y]` arrays, poses `[x, y, heading]`, samples `[s, x, y, heading, curvature]`; the
/// curve is written as `segments`, four control points each.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Plan {
    /// The method that chose the anchors.
    pub method: Method,
    /// The robot radius r (m) the plan was made and checked for.
    pub robot_radius: f64,
    /// The spacing `h` used (m).
    pub spacing: f64,
    /// The start pose asked for.
    pub start: Pose,
    /// The goal pose asked for.
    pub goal: Pose,
    /// Search statistics.
    pub search: SearchStats,
    /// The A\* waypoints: start, lattice positions, goal.
    pub waypoints: Vec<Point2<f64>>,
    /// The anchors of the final curve.
    pub anchors: Vec<Point2<f64>>,
    /// The final C² curve.
    #[cfg_attr(feature = "serde", serde(rename = "segments"))]
    pub spline: Spline,
    /// Its arc length (m).
    pub length: f64,
    /// Its largest |κ| (1/m).
    pub max_abs_curvature: f64,
    /// Samples every `sample_step` of arc length, plus the end.
    pub samples: Vec<Sample>,
    /// The certified clearance check of the final curve (for every method).
    pub clearance: ClearanceReport,
    /// What the safe method changed (`None` for the other methods).
    pub safe: Option<SafeReport>,
    /// The time-optimal speed profile along `samples` for the robot's limits
    /// ([`PlanOptions::with_profile`]).
    pub profile: Profile,
}

/// A plan with what the caller knows about it: the map's name and the time planning took.
/// Its serialisation is the CLI's `--json` document, key for key.
#[cfg(feature = "serde")]
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct PlanReport<'a> {
    /// The map's name (a file path, or what the caller calls it).
    pub map: &'a str,
    /// The plan.
    #[serde(flatten)]
    pub plan: &'a Plan,
    /// Wall-clock time of planning (ms), measured by the caller.
    pub time_ms: f64,
}
