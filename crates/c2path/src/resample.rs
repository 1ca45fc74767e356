//! Stage 6: choosing the anchors that are fitted — the paper's reproduce-anchor-point-set
//! method (eq. 17–20) and the two baselines it is compared with.

use nalgebra::Point2;

use crate::clearance::{Obstacles, TOUCH_TOLERANCE};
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

/// [`regression_search`] with the planner's visibility — the robot disk of radius `r` swept
/// along the segment clears `obstacles` ([`Obstacles::segment_clear`]) — and the same output,
/// without scanning every later waypoint.
///
/// The scan of each jump skips whole index ranges of waypoints that no clear segment can
/// reach. A range whose waypoints lie in the disk of centre `c` and radius `ρ` around is
/// unseen from `a` if some point `q = a + s (c − a)`, `s ∈ [0, 1]`, has
/// `distance(q) < r − ρ s` (minus the touch tolerance and a rounding slack): for any `b` of
/// the range, the point `a + s (b − a)` of the segment `ab` is within `ρ s` of `q`, so it is
/// closer than `r` to an obstacle (the distance is 1-Lipschitz) and `ab` is not clear. The
/// ranges are the nodes of a binary tree over the waypoint indices, searched from the right;
/// a range that is not proven unseen is split, and single waypoints are tested with the
/// exact `segment_clear`. The farthest visible waypoint is therefore the one the full scan
/// finds, and the output is identical (`tests::fast_regression_matches_the_scan`).
///
/// # Performance
/// On the 1024² px serpentine of `c2path_suite::serpentine` (13 km, 515 637 waypoints at
/// r = 0.025 m) the regression plan took 17 s where the full scan took 127 s (release CLI,
/// both on the shared machine at load ≈ 9): the walls beside each kept waypoint prove far
/// ranges unseen. It is not O(n log n) in general: the worst case is still the scan's
/// `n(n−1)/2` visibility tests (a range is only skipped when proven unseen).
pub(crate) fn regression_search_clear(
    waypoints: &[Point2<f64>],
    obstacles: &Obstacles,
    r: f64,
) -> Vec<Point2<f64>> {
    let Some(&first) = waypoints.first() else {
        return Vec::new();
    };
    let tree = RangeTree::new(waypoints);
    let visible =
        |a: Point2<f64>, b: Point2<f64>| matches!(obstacles.segment_clear(a, b, r), Ok(true));
    let mut out = vec![first];
    let mut i = 0;
    let mut stack = Vec::new();
    while i + 1 < waypoints.len() {
        let a = waypoints[i];
        let mut next = i + 1;
        // Depth-first, right child on top: the first visible leaf is the farthest.
        stack.clear();
        stack.push(1usize);
        while let Some(node) = stack.pop() {
            let (lo, hi) = tree.range(node);
            if hi < i + 2 || lo >= waypoints.len() {
                continue;
            }
            if hi == lo {
                if visible(a, waypoints[lo]) {
                    next = lo;
                    break;
                }
                continue;
            }
            let (c, rho) = tree.circle(node);
            if unseen(obstacles, a, c, rho, r) {
                continue;
            }
            stack.push(2 * node);
            stack.push(2 * node + 1);
        }
        out.push(waypoints[next]);
        i = next;
    }
    out
}

/// A complete binary tree over the indices `0..n` (padded to a power of two), each node with
/// the bounding box of its waypoints.
struct RangeTree {
    /// Leaves (a power of two ≥ n).
    leaves: usize,
    /// Per node (1-based heap order): min and max corner of its waypoints' box (empty
    /// boxes for padding have min > max).
    boxes: Vec<[f64; 4]>,
}

impl RangeTree {
    fn new(points: &[Point2<f64>]) -> Self {
        let leaves = points.len().next_power_of_two().max(1);
        let empty = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut boxes = vec![empty; 2 * leaves];
        for (k, p) in points.iter().enumerate() {
            boxes[leaves + k] = [p.x, p.y, p.x, p.y];
        }
        for node in (1..leaves).rev() {
            let (l, r) = (boxes[2 * node], boxes[2 * node + 1]);
            boxes[node] = [
                l[0].min(r[0]),
                l[1].min(r[1]),
                l[2].max(r[2]),
                l[3].max(r[3]),
            ];
        }
        RangeTree { leaves, boxes }
    }

    /// The first and last index of `node`'s range.
    fn range(&self, node: usize) -> (usize, usize) {
        let depth = node.ilog2();
        let width = self.leaves >> depth;
        let lo = (node - (1 << depth)) * width;
        (lo, lo + width - 1)
    }

    /// A disk holding `node`'s waypoints: the centre of its box and half its diagonal.
    fn circle(&self, node: usize) -> (Point2<f64>, f64) {
        let [x0, y0, x1, y1] = self.boxes[node];
        let c = Point2::new(0.5 * (x0 + x1), 0.5 * (y0 + y1));
        (c, 0.5 * (x1 - x0).hypot(y1 - y0))
    }
}

/// True if no segment from `a` to a point of the disk (`c`, `rho`) clears the obstacles for
/// the robot disk of radius `r` (see [`regression_search_clear`]): a witness point
/// `q = a + s (c − a)` with `distance(q) < r − TOUCH_TOLERANCE − ρ s − slack`, looked for by
/// sphere tracing along `a → c` (a bounded number of steps; not finding one only costs time).
fn unseen(obstacles: &Obstacles, a: Point2<f64>, c: Point2<f64>, rho: f64, r: f64) -> bool {
    // The slack covers rounding in q and in the exact distances (far above both).
    let limit = r - TOUCH_TOLERANCE - 1e-7;
    if !(rho.is_finite() && limit > 0.0) {
        return false;
    }
    let d = c - a;
    let len = d.norm();
    // Beyond s = limit / ρ no witness can exist.
    let s_max = if rho > 0.0 {
        (limit / rho).min(1.0)
    } else {
        1.0
    };
    // f(s) = distance(q(s)) − (limit − ρ s) is Lipschitz with constant |c − a| + ρ.
    let lipschitz = len + rho;
    if lipschitz <= 0.0 {
        return false;
    }
    let mut s = 0.0;
    for _ in 0..48 {
        let q = a + d * s;
        let f = obstacles.distance(q) - (limit - rho * s);
        if f < 0.0 {
            return true;
        }
        // A step that cannot jump over a witness, but at least 1/64 of the way: missing one
        // only means the range is split and searched further.
        s += (f / lipschitz).max(s_max / 64.0);
        if s > s_max {
            return false;
        }
    }
    false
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

    /// The fast search against the full scan it replaced (the oracle): on random maps of
    /// blocks, random waypoint sequences (free points anywhere, so segments between them are
    /// visible or not in every pattern, far ones too) and several radii, the kept waypoints
    /// are identical.
    #[test]
    fn fast_regression_matches_the_scan() {
        use crate::map::OccupancyGrid;
        let mut rng = fastrand::Rng::with_seed(0x16_0004);
        let (mut kept_total, mut most) = (0, 0);
        for case in 0..200 {
            let (w, h) = (rng.usize(8..40), rng.usize(8..40));
            let res = [0.05, 0.1, 0.2][case % 3];
            let density = 0.1 + rng.f64() * 0.3;
            let grid = OccupancyGrid::from_blocked(
                w,
                h,
                res,
                Point2::origin(),
                (0..w * h).map(|_| rng.f64() < density),
            )
            .unwrap();
            let obstacles = Obstacles::new(&grid);
            let r = res * [0.3, 0.5, 1.0, 2.0][rng.usize(0..4)];
            let size = grid.size();
            let points: Vec<Point2<f64>> = (0..rng.usize(0..300))
                .map(|_| Point2::new(rng.f64() * size.x, rng.f64() * size.y))
                .filter(|&p| obstacles.distance(p) >= r)
                .collect();
            let scan = regression_search(&points, |a, b| {
                matches!(obstacles.segment_clear(a, b, r), Ok(true))
            });
            assert_eq!(
                regression_search_clear(&points, &obstacles, r),
                scan,
                "case {case}"
            );
            kept_total += scan.len();
            most = most.max(scan.len());
        }
        // The cases are not trivial: many waypoints kept, not only the ends.
        assert!(kept_total > 600 && most >= 10, "{kept_total} {most}");
    }
}
