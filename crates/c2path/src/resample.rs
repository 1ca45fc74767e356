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
/// reach. The ranges are the nodes of a binary tree over the waypoint indices, each with the
/// bounding box of its waypoints, searched depth-first from the right; a range is skipped
/// when [`unseen`] proves that no segment from the current waypoint `a` to its box keeps
/// the clearance `r` (a point near the ray to the box's centre closer to an obstacle than
/// the box is wide, or one obstacle that every segment to the box passes within `r` of),
/// else it is split, and single waypoints are tested with the exact `segment_clear`. Only
/// ranges proven unseen are skipped, so the first visible leaf is the farthest visible
/// waypoint, the one the full scan finds, and the output is identical
/// (`tests::fast_regression_matches_the_scan`, on random maps, points and radii).
///
/// # Performance
/// O(log n) nodes per range the jump must rule out, plus a bounded number of distance
/// queries per node. On the 1024² px serpentine of `c2path_suite::serpentine` (13 km,
/// 515 637 waypoints at r = 0.025 m) the search visits 15 467 nodes for its 508 jumps and
/// takes 84 ms (the full scan: 127 s; the disk witness alone: 2.9 M nodes, 10 s): the wall
/// beyond each corridor, remembered as a blocker for the jump, rules out everything behind
/// it at once. No exact method can promise O(n log n) on every map: the output depends on
/// every later waypoint, and a map can hide each of them from each kept one behind a
/// different obstacle, so the worst case stays the scan's `n(n−1)/2` segment tests.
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
    let mut blockers = Vec::new();
    while i + 1 < waypoints.len() {
        let a = waypoints[i];
        blockers.clear();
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
            if unseen(obstacles, a, &tree.corners(node), r, &mut blockers) {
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

    /// The corners of the box of `node`'s waypoints: lower left, lower right, upper left,
    /// upper right (not finite for an empty node).
    fn corners(&self, node: usize) -> [Point2<f64>; 4] {
        let [x0, y0, x1, y1] = self.boxes[node];
        [(x0, y0), (x1, y0), (x0, y1), (x1, y1)].map(|(x, y)| Point2::new(x, y))
    }
}

/// True if no segment from `a` to a point of the box `corners` (a node's waypoints) clears
/// the obstacles for the robot disk of radius `r` (see [`regression_search_clear`]): one of
/// `blockers` (obstacles that shadowed other nodes from `a`) shadows it, or a witness is
/// found along the ray `a → c` (`c` the centre of the box, `ρ` half its diagonal) by
/// sphere tracing (a bounded number of steps; not finding one only costs time):
///
/// * a point `q = a + s (c − a)` with `distance(q) < r − TOUCH_TOLERANCE − ρ s − slack`:
///   for any waypoint `b` of the node, `a + s (b − a)` is within `ρ s` of `q`, so closer
///   than `r` to an obstacle (the distance is 1-Lipschitz);
/// * the obstacle nearest such a `q` shadows the whole box ([`Obstacles::shadows`]): some
///   `a + s (box − a)` lies within `r − TOUCH_TOLERANCE − slack` of it. A wall between `a`
///   and a node stretched along it (a corridor's waypoints) proves the node unseen at once,
///   where the disk around it would be far too large.
fn unseen(
    obstacles: &Obstacles,
    a: Point2<f64>,
    corners: &[Point2<f64>; 4],
    r: f64,
    blockers: &mut Vec<Option<u32>>,
) -> bool {
    // The slack covers rounding in q and in the exact distances (far above both).
    let limit = r - TOUCH_TOLERANCE - 1e-7;
    let [lo, _, _, hi] = *corners;
    let c = Point2::new(0.5 * (lo.x + hi.x), 0.5 * (lo.y + hi.y));
    let rho = 0.5 * (hi - lo).norm();
    if !(rho.is_finite() && limit > 0.0) {
        return false;
    }
    // The obstacles that shadowed other nodes from `a` first, most recent first.
    if let Some(k) = blockers
        .iter()
        .rposition(|&near| obstacles.shadows(near, a, corners, limit))
    {
        let near = blockers.remove(k);
        blockers.push(near);
        return true;
    }
    let d = c - a;
    let len = d.norm();
    // Beyond s = limit / ρ no point witness can exist.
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
    let mut tried = None;
    for _ in 0..48 {
        let q = a + d * s;
        let (distance, near) = obstacles.nearest_obstacle(q);
        let f = distance - (limit - rho * s);
        if s <= s_max && f < 0.0 {
            return true;
        }
        if distance < limit && tried != Some(near) && !blockers.contains(&near) {
            if obstacles.shadows(near, a, corners, limit) {
                if blockers.len() == BLOCKERS {
                    blockers.remove(0);
                }
                blockers.push(near);
                return true;
            }
            tried = Some(near);
        }
        // Within s_max a step that cannot jump over a point witness, but at least 1/64 of
        // the way; beyond, sphere tracing of the ray (at least limit/2 a step) for the
        // obstacles it passes.
        let step = if s < s_max {
            (f / lipschitz).max(s_max / 64.0)
        } else {
            distance.max(0.5 * limit) / len.max(f64::MIN_POSITIVE)
        };
        s += step;
        if s > 1.0 {
            return false;
        }
    }
    false
}

/// How many obstacles that shadowed nodes from the current waypoint [`unseen`] tries on the
/// next nodes before it looks for others.
const BLOCKERS: usize = 8;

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

    /// Asserts that the fast search keeps the waypoints the full scan keeps; their count.
    fn matches_the_scan(
        points: &[Point2<f64>],
        obstacles: &Obstacles,
        r: f64,
        case: usize,
    ) -> usize {
        let scan = regression_search(points, |a, b| {
            matches!(obstacles.segment_clear(a, b, r), Ok(true))
        });
        assert_eq!(
            regression_search_clear(points, obstacles, r),
            scan,
            "case {case}"
        );
        scan.len()
    }

    /// A `w` × `h` map of pixels `res` wide, each blocked with probability `density`.
    fn noise(
        rng: &mut fastrand::Rng,
        w: usize,
        h: usize,
        res: f64,
        density: f64,
    ) -> crate::map::OccupancyGrid {
        let blocked: Vec<bool> = (0..w * h).map(|_| rng.f64() < density).collect();
        crate::map::OccupancyGrid::from_blocked(w, h, res, Point2::origin(), blocked).unwrap()
    }

    /// The fast search against the full scan it replaced (the oracle): on random maps of
    /// blocks, random waypoint sequences (free points anywhere, so segments between them are
    /// visible or not in every pattern, far ones too) and several radii, the kept waypoints
    /// are identical.
    #[test]
    fn fast_regression_matches_the_scan() {
        let mut rng = fastrand::Rng::with_seed(0x16_0004);
        let (mut kept_total, mut most) = (0, 0);
        for case in 0..200 {
            let (w, h) = (rng.usize(8..40), rng.usize(8..40));
            let res = [0.05, 0.1, 0.2][case % 3];
            let density = 0.1 + rng.f64() * 0.3;
            let grid = noise(&mut rng, w, h, res, density);
            let obstacles = Obstacles::new(&grid);
            let r = res * [0.3, 0.5, 1.0, 2.0][rng.usize(0..4)];
            let size = grid.size();
            let points: Vec<Point2<f64>> = (0..rng.usize(0..300))
                .map(|_| Point2::new(rng.f64() * size.x, rng.f64() * size.y))
                .filter(|&p| obstacles.distance(p) >= r)
                .collect();
            let kept = matches_the_scan(&points, &obstacles, r, case);
            kept_total += kept;
            most = most.max(kept);
        }
        // The cases are not trivial: many waypoints kept, not only the ends.
        assert!(kept_total > 600 && most >= 10, "{kept_total} {most}");
    }

    /// The same on lattice-like paths (random 8-neighbour walks through the free space, as
    /// A\* gives them, the walls beside them proving whole ranges unseen) and on a noisy map
    /// (more than 2¹⁶ rectangles: grouped BVH leaves): identical to the full scan.
    #[test]
    fn fast_regression_matches_the_scan_on_walks_and_noisy_maps() {
        let mut rng = fastrand::Rng::with_seed(0x16_0406);
        let (mut kept_total, mut most) = (0, 0);
        for case in 0..41 {
            let noisy = case == 40;
            let (w, h) = if noisy {
                (700, 700)
            } else {
                (rng.usize(10..60), rng.usize(10..60))
            };
            let res = [0.05, 0.1, 0.2][case % 3];
            let density = if noisy { 0.3 } else { 0.15 + rng.f64() * 0.3 };
            let grid = noise(&mut rng, w, h, res, density);
            let obstacles = Obstacles::new(&grid);
            if noisy {
                assert!(
                    obstacles.rect_count() > 1 << 16,
                    "{}",
                    obstacles.rect_count()
                );
            }
            let r = res * [0.2, 0.4, 0.5][rng.usize(0..3)];
            let free = |p: Point2<f64>| grid.contains(p) && obstacles.distance(p) >= r;
            let size = grid.size();
            let Some(mut p) = (0..1000)
                .map(|_| Point2::new(rng.f64() * size.x, rng.f64() * size.y))
                .find(|&p| free(p))
            else {
                continue;
            };
            let mut walk = vec![p];
            let mut heading = rng.usize(0..8);
            for _ in 0..rng.usize(50..600) {
                // Mostly straight on, sometimes a turn, as a lattice path runs.
                if rng.u8(0..6) == 0 {
                    heading = (heading + [1, 7, 2, 6][rng.usize(0..4)]) % 8;
                }
                let angle = heading as f64 * std::f64::consts::FRAC_PI_4;
                let q = p + nalgebra::Vector2::new(angle.cos(), angle.sin()) * res * 0.5;
                if free(q) {
                    walk.push(q);
                    p = q;
                } else {
                    heading = rng.usize(0..8);
                }
            }
            let kept = matches_the_scan(&walk, &obstacles, r, case);
            kept_total += kept;
            most = most.max(kept);
        }
        // Not trivial: walks of 50 to 500 steps wander round the blocks.
        assert!(kept_total > 150 && most >= 8, "{kept_total} {most}");
    }
}
