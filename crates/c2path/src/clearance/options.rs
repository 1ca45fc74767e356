//! The settings of the certified check with their defaults, and its report of violations.

use crate::error::{Error, Result, positive};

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

/// Settings of the certified curve check
/// ([`Obstacles::check_spline`](crate::Obstacles::check_spline)).
///
/// Private fields with consuming setters; `Default` gives [`DEFAULT_INTERVAL_TOLERANCE`],
/// [`DEFAULT_DISTANCE_ACCURACY`] and [`DEFAULT_MAX_PIECES`]. Values are validated when the
/// check runs. Deserialised, every missing field takes its default and an unknown one is an
/// error.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(default, deny_unknown_fields))]
pub struct ClearanceOptions {
    pub(super) interval_tolerance: f64,
    pub(super) distance_accuracy: f64,
    pub(super) max_pieces: usize,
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
    pub fn with_interval_tolerance(mut self, tolerance: f64) -> Self {
        self.interval_tolerance = tolerance;
        self
    }

    /// Accuracy (m, finite, > 0) of the reported minimum distances.
    pub fn with_distance_accuracy(mut self, accuracy: f64) -> Self {
        self.distance_accuracy = accuracy;
        self
    }

    /// The most curve pieces (≥ 1) one check may examine, counting every hull query; when the
    /// budget runs out the report is not [`certified`](ClearanceReport::certified).
    pub fn with_max_pieces(mut self, max_pieces: usize) -> Self {
        self.max_pieces = max_pieces;
        self
    }

    pub(super) fn validate(&self) -> Result<()> {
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

/// The outcome of a certified curve check; see
/// [`Obstacles::check_spline`](crate::Obstacles::check_spline).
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
