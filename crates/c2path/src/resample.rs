//! Stage 6: choosing the anchors that are fitted — the paper's reproduce-anchor-point-set
//! method (eq. 17–20) and the two baselines it is compared with.

use nalgebra::Point2;

use crate::curve::ArcLengthTable;
use crate::curve::{MAX_ANCHORS, Spline};
use crate::error::{Error, Result, positive};

/// How the anchors of the final curve are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
#[non_exhaustive]
pub enum Method {
    /// Fit the A\* waypoints as they are.
    Raw,
    /// "Regression search" waypoint reduction (the paper's reference \[11\]): from each kept
    /// waypoint jump to the farthest later one in straight-line sight for the robot disk.
    Regression,
    /// The paper's method: fit the waypoints, re-sample the curve at equal arc length with
    /// spacing ≤ h, and fit those anchors again (eq. 17–20).
    Reproduce,
    /// Reproduce, then refined where the certified clearance check finds a violation, on a
    /// lattice searched with a safety margin (see [`safe_smooth`](crate::safe_smooth)). The
    /// default.
    #[default]
    Safe,
}

impl Method {
    /// Every method, in the paper's order of presentation.
    pub const ALL: [Method; 4] = [
        Method::Raw,
        Method::Regression,
        Method::Reproduce,
        Method::Safe,
    ];

    /// The lowercase name used by the CLI and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Method::Raw => "raw",
            Method::Regression => "regression",
            Method::Reproduce => "reproduce",
            Method::Safe => "safe",
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Method {
    type Err = Error;

    fn from_str(s: &str) -> Result<Self> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| Error::UnknownMethod(s.to_owned(), "raw, regression, reproduce, safe"))
    }
}

/// The number of gaps m = ⌈L/h⌉ (eq. 17; at least 1) between equidistant anchors `spacing`
/// apart on a curve of length `total`.
///
/// # Errors
/// [`Error::NonFinite`] / [`Error::OutOfRange`] if `spacing` is not a positive number or would
/// make more than [`MAX_ANCHORS`] anchors (checked before anything is allocated, issue #7).
pub(crate) fn anchor_gaps(total: f64, spacing: f64) -> Result<usize> {
    positive("spacing", spacing)?;
    // The 1e-9 keeps an exact multiple of h from gaining a sliver of a last gap.
    let gaps = (total / spacing - 1e-9).ceil().max(1.0);
    if gaps >= MAX_ANCHORS as f64 {
        return Err(Error::OutOfRange {
            name: "spacing",
            value: spacing,
            expected: "too small for the path length (more than 10⁶ anchors)",
        });
    }
    Ok(gaps as usize)
}

/// The points at equal arc-length steps along the curve of `table` (eq. 17–20): with `L` the
/// total length, `m = ⌈L/h⌉` gaps of `L/m ≤ h`; the first point is the curve's start and the
/// last its end, exactly.
///
/// # Errors
/// [`Error::NonFinite`] / [`Error::OutOfRange`] if `spacing` is not a positive number or would
/// make more than [`MAX_ANCHORS`] points.
pub fn equidistant_points(table: &ArcLengthTable, spacing: f64) -> Result<Vec<Point2<f64>>> {
    let total = table.total_length();
    let m = anchor_gaps(total, spacing)?;
    let segs = table.segments();
    let mut out = Vec::with_capacity(m + 1);
    out.push(segs[0].start()); // eq. 19: the first anchor is the start
    for i in 1..m {
        let (seg, u) = table.locate(total * i as f64 / m as f64); // eq. 17–18
        out.push(segs[seg].eval(u));
    }
    out.push(segs[segs.len() - 1].end()); // eq. 20: the last anchor is the goal
    Ok(out)
}

/// The paper's method: fit `waypoints` (eq. 6–14), take equidistant points on that curve
/// with spacing ≤ `spacing` (eq. 17–20), and fit those again with the same headings.
///
/// `accuracy` is the arc-length table's accuracy (see [`ArcLengthTable::new`]).
///
/// # Errors
/// As [`Spline::fit`], [`ArcLengthTable::new`] and [`equidistant_points`].
pub fn reproduce(
    waypoints: &[Point2<f64>],
    start_heading: f64,
    goal_heading: f64,
    spacing: f64,
    accuracy: f64,
) -> Result<Spline> {
    positive("spacing", spacing)?;
    let first = Spline::fit(waypoints, start_heading, goal_heading)?;
    let table = ArcLengthTable::new(&first, accuracy)?;
    let anchors = equidistant_points(&table, spacing)?;
    Spline::fit(&anchors, start_heading, goal_heading)
}

/// The regression-search reduction: keeps the first waypoint, then repeatedly jumps from the
/// current waypoint to the farthest later waypoint `j` with `visible(current, waypoints[j])`,
/// or to the next one if none is visible. The result is a subsequence of `waypoints` that
/// keeps the first and the last.
///
/// # Performance
/// At most `n(n−1)/2` calls of `visible` (usually far fewer: each jump scans from the end).
pub fn regression_search(
    waypoints: &[Point2<f64>],
    mut visible: impl FnMut(Point2<f64>, Point2<f64>) -> bool,
) -> Vec<Point2<f64>> {
    let Some(&first) = waypoints.first() else {
        return Vec::new();
    };
    let mut out = vec![first];
    let mut i = 0;
    while i + 1 < waypoints.len() {
        let next = (i + 2..waypoints.len())
            .rev()
            .find(|&j| visible(waypoints[i], waypoints[j]))
            .unwrap_or(i + 1);
        out.push(waypoints[next]);
        i = next;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn method_names_round_trip() {
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>().unwrap(), m);
        }
        assert!("smooth".parse::<Method>().is_err());
    }

    #[test]
    fn equidistant_on_a_straight_line() {
        let s = Spline::fit(&[Point2::new(0.0, 0.0), Point2::new(10.0, 0.0)], 0.0, 0.0).unwrap();
        let t = ArcLengthTable::new(&s, 1e-12).unwrap();
        let p = equidistant_points(&t, 3.0).unwrap();
        // m = ⌈10/3⌉ = 4 gaps of 2.5
        assert_eq!(p.len(), 5);
        for (i, q) in p.iter().enumerate() {
            assert!(
                (q.x - 2.5 * i as f64).abs() < 1e-9 && q.y.abs() < 1e-12,
                "{q}"
            );
        }
        // exactly divisible: 10/2.5 = 4 gaps, not 5
        assert_eq!(equidistant_points(&t, 2.5).unwrap().len(), 5);
        assert_eq!(equidistant_points(&t, 100.0).unwrap().len(), 2);
        assert!(equidistant_points(&t, 1e-9).is_err());
        assert!(equidistant_points(&t, -1.0).is_err());
    }

    #[test]
    fn regression_keeps_ends_and_hops() {
        let w: Vec<_> = (0..6).map(|i| Point2::new(f64::from(i), 0.0)).collect();
        // Everything visible: one hop.
        assert_eq!(regression_search(&w, |_, _| true), vec![w[0], w[5]]);
        // Nothing visible: every waypoint.
        assert_eq!(regression_search(&w, |_, _| false), w);
        // Sight limited to 2 units: 0 → 2 → 4 → 5.
        let r = regression_search(&w, |a, b| (b - a).norm() <= 2.0);
        assert_eq!(r, vec![w[0], w[2], w[4], w[5]]);
        assert!(regression_search(&[], |_, _| true).is_empty());
    }
}
