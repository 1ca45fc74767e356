//! The taut front end of the safe method: the lattice path pulled tight (string pulling in
//! the robot's configuration space) around the obstacles grown by the robot radius and the
//! safety margin.
//!
//! A lattice path is a staircase of window positions; the shortest collision-free path is a
//! chain of straight segments tangent to the grown obstacles, joined by arcs around their
//! convex corners. Three steps pull one towards the other, each keeping every segment of the
//! polyline at distance ≥ ρ (the clearance asked for) from every obstacle, so the result is
//! as feasible as the lattice path it started from:
//!
//! 1. **Shortcuts.** From each kept vertex, the farthest later waypoint visible along a
//!    segment clear at ρ (a galloping search) — the regression search of the paper's
//!    comparison, but at the clearance ρ and in O(n log n) segment tests.
//! 2. **Sliding.** Each vertex moves towards the chord of its neighbours as far as both of
//!    its segments stay clear (bisection), or goes when the chord itself is clear; a vertex
//!    ends pressed against the corner it turns around.
//! 3. **Rounding.** A vertex that turns by more than [`SPLIT_ANGLE`] gets two more on its
//!    segments, and all slide again: after a few rounds the polyline hugs each corner's
//!    circle of radius ρ, within ρ(1 − cos(θ/2)) for a turn θ per vertex.
//!
//! The result is locally shortest in the lattice path's homotopy class up to those
//! tolerances: the geodesic itself when that class is the shortest one.

use nalgebra::Point2;

use crate::clearance::{Nearby, Obstacles};
use crate::curve::DUPLICATE_TOLERANCE;

/// A vertex turning by more than this (rad) is split in the rounding step: 15°, which
/// leaves the polygon within 0.9 % of ρ of the corner's circle.
const SPLIT_ANGLE: f64 = 15.0 * std::f64::consts::PI / 180.0;

/// Rounding rounds: each halves the turn per vertex (90° → 11°).
const ROUNDS: usize = 3;

/// Sliding passes over the polyline per round (each slides only what its last moves
/// unsettled).
const PASSES: usize = 4;

/// Bisection steps of one slide: the vertex is placed to 2⁻⁸ of its way to the chord.
const BISECTIONS: usize = 8;

/// A slide moving its vertex less than this times ρ (0.1 mm at ρ = 0.2 m) does not unsettle
/// the neighbours. On the bundled maze's setting 1, 696 of 1 057 slides moved their vertex
/// by at most 10⁻⁶ m and 206 by 10⁻⁶ to 10⁻⁴ m; the slides those moves caused were 9 % of a
/// safe re-plan's instructions, and the plans move by at most 7 · 10⁻⁵ of their length.
const SETTLE: f64 = 5e-4;

/// The slack a slide measures is capped at this times ρ: only its sign decides, its size
/// only guides the root search, and what lies farther from the triangle than the cap need not
/// be gathered (it was 1: on the TurtleBot3 map's ragged walls the gathers then held many
/// more rectangles; at 1/4 the bundled maze's and the TurtleBot3 queries' plans are the
/// same, with 5–9 % fewer instructions).
const SLACK_CAP: f64 = 0.25;

/// A point of the polyline with the clearance its segments must keep.
type Point = (Point2<f64>, f64);

/// The polyline clearance test: each point's required clearance is ρ unless the point is
/// itself closer (the start or the goal may be nearer a wall than ρ; a segment from it can
/// clear no more than it does). Such a segment must gain the clearance it lacks within
/// [`RAMP`] times that much of its length, and keep ρ beyond: otherwise a leg from a start
/// at exactly r, pulled taut along the wall, kept r (+ 4 mm) for 1.6 m, and the curve
/// along it had no room to round the next corner (174 1/m on the bundled maze).
#[derive(Clone, Copy)]
struct Clear<'a> {
    obstacles: &'a Obstacles,
    rho: f64,
    /// The obstacles gathered near the region every segment tested lies in (one vertex's
    /// slide), if any.
    near: Option<&'a Nearby<'a>>,
}

/// A piece of a segment, from, to, with the clearance it must keep.
type Stretch = (Point2<f64>, Point2<f64>, f64);

/// A segment from a point with clearance ρ − g (g > 0) keeps only ρ − g within `RAMP` g of
/// it: it leaves the wall at ≥ 30° on average.
const RAMP: f64 = 2.0;

impl Clear<'_> {
    /// The clearance required at `p`: ρ, or less where `p` itself has less.
    fn need(&self, p: Point2<f64>) -> f64 {
        self.rho.min(self.obstacles.distance(p))
    }

    /// The segment `ab` as stretches with the clearance each must keep: the first (or last)
    /// `RAMP` g with the need of the lower end, the rest with the higher one; one stretch
    /// with the lower need where the needs are equal or the segment is shorter than that.
    fn stretches(a: Point, b: Point) -> [Option<Stretch>; 2] {
        let (low, high) = (a.1.min(b.1), a.1.max(b.1));
        let ab = b.0 - a.0;
        let len = ab.norm();
        let ramp = RAMP * (high - low);
        // (NaN lengths too: one stretch, as before the ramp.)
        if len.is_nan() || len <= ramp || high <= low {
            return [Some((a.0, b.0, low)), None];
        }
        let f = ramp / len;
        if a.1 < b.1 {
            let m = a.0 + ab * f;
            [Some((a.0, m, low)), Some((m, b.0, high))]
        } else {
            let m = b.0 - ab * f;
            [Some((a.0, m, high)), Some((m, b.0, low))]
        }
    }

    /// True if the segment `ab` keeps the required clearance of its ends.
    fn segment(&self, a: Point, b: Point) -> bool {
        Self::stretches(a, b).iter().flatten().all(|&(p, q, need)| {
            need > 0.0
                && match self.near {
                    Some(near) => near.segment_clear(p, q, need),
                    None => matches!(self.obstacles.segment_clear(p, q, need), Ok(true)),
                }
        })
    }

    /// `min(distance(pq), cap)`.
    fn distance_within(&self, p: Point2<f64>, q: Point2<f64>, cap: f64) -> f64 {
        match self.near {
            Some(near) => near.segment_distance_within(p, q, cap),
            None => self.obstacles.segment_distance_within(p, q, cap),
        }
    }

    /// How much more than its required clearance the segment `ab` keeps (negative where it
    /// comes too close), capped at `cap`.
    fn slack(&self, a: Point, b: Point, cap: f64) -> f64 {
        Self::stretches(a, b)
            .iter()
            .flatten()
            .map(|&(p, q, need)| self.distance_within(p, q, need + cap) - need)
            .fold(f64::INFINITY, f64::min)
    }

    /// `min(slack(a, q, cap), slack(q, b, cap))`, the segment that was the closer last time
    /// (`closer_b`, updated) measured first and the other only as far as it can still lower
    /// that (a smaller cap prunes more of the descent). The same value: a cap `x` with
    /// `x − need ≥ first` gives `min(d, x) − need ≥ first` exactly where the full cap gives a
    /// value ≥ `first` (subtraction rounds monotonically), and `d` itself wherever `d < x`.
    fn slack_pair(&self, a: Point, q: Point, b: Point, cap: f64, closer_b: &mut bool) -> f64 {
        let (near, far) = if *closer_b {
            ((q, b), (a, q))
        } else {
            ((a, q), (q, b))
        };
        let first = self.slack(near.0, near.1, cap);
        let need = far.0.1.min(far.1.1);
        let full = need + cap;
        let mut x = first + need;
        // (A segment with a ramp, ends of different needs, is measured in full.)
        let second = if x.is_finite() && x < full && far.0.1 == far.1.1 {
            while x - need < first {
                x = x.next_up();
            }
            self.distance_within(far.0.0, far.1.0, x.min(full)) - need
        } else {
            self.slack(far.0, far.1, cap)
        };
        if second < first {
            *closer_b = !*closer_b;
        }
        first.min(second)
    }
}

/// The lattice path `waypoints` (start, lattice positions, goal) pulled taut at clearance
/// `rho`; see the module docs. `known` is a clearance every interior waypoint is known to
/// have (r + the lattice's margin; 0 if nothing is known). The first and last points stay
/// the start and the goal; no two consecutive points coincide.
pub(super) fn pull(
    waypoints: &[Point2<f64>],
    obstacles: &Obstacles,
    rho: f64,
    known: f64,
) -> Vec<Point2<f64>> {
    pull_until(waypoints, obstacles, rho, known, |_| false)
}

/// The length of the lattice path `waypoints` pulled taut at `rho` (as [`pull`]), or, where
/// the pull gets below `bound` on the way (after the shortcuts or any sliding pass), the
/// length it had then: every step only shortens the polyline (a shortcut, a slide or a
/// removal shortens it, a split keeps it), so the result decides `taut length ≤ bound` (and
/// `< bound`) as the full pull would, without the remaining passes. The early length is below
/// `bound` by more than the rounding of the lengths.
pub(super) fn length_below(
    waypoints: &[Point2<f64>],
    obstacles: &Obstacles,
    rho: f64,
    known: f64,
    bound: f64,
) -> f64 {
    let early = bound * (1.0 - 1e-9);
    let mut below = None;
    let taut = pull_until(waypoints, obstacles, rho, known, |l| {
        below = (l <= early).then_some(l);
        below.is_some()
    });
    below.unwrap_or_else(|| length(&taut))
}

/// [`pull`], asking `stop` with the polyline's length after the shortcuts and after each
/// sliding pass; `true` ends the pull there.
fn pull_until(
    waypoints: &[Point2<f64>],
    obstacles: &Obstacles,
    rho: f64,
    known: f64,
    mut stop: impl FnMut(f64) -> bool,
) -> Vec<Point2<f64>> {
    let clear = Clear {
        obstacles,
        rho,
        near: None,
    };
    let last = waypoints.len().saturating_sub(1);
    // Straight runs of the lattice path are clear as they are: only where it turns do its
    // points matter.
    let mut pts: Vec<Point> = Vec::with_capacity(waypoints.len());
    for (i, &p) in waypoints.iter().enumerate() {
        let inner = i > 0 && i < last;
        if inner && i + 1 < waypoints.len() {
            let (u, w) = (p - waypoints[i - 1], waypoints[i + 1] - p);
            if u.perp(&w).abs() <= 1e-12 * u.norm() * w.norm() && u.dot(&w) > 0.0 {
                continue;
            }
        }
        let need = if inner && known >= rho {
            rho
        } else {
            clear.need(p)
        };
        pts.push((p, need));
    }
    pts.dedup_by(|b, a| (b.0 - a.0).norm() <= DUPLICATE_TOLERANCE);
    if pts.len() <= 2 {
        return pts.into_iter().map(|p| p.0).collect();
    }
    let mut path = shortcut(&pts, &clear);
    let mut stop = |path: &[Point]| stop(path.windows(2).map(|w| (w[1].0 - w[0].0).norm()).sum());
    if stop(&path) {
        return path.into_iter().map(|p| p.0).collect();
    }
    let mut flags = vec![Flag::Dirty; path.len()];
    'rounds: for round in 0..=ROUNDS {
        if round > 0 {
            // The split vertices slide first, towards their new neighbours' chord; only then
            // may the new neighbours (fresh for one pass) go.
            match split(&path, &clear) {
                Some((p, f)) => (path, flags) = (p, f),
                None => break,
            }
        }
        for _ in 0..PASSES {
            let more = slide(&mut path, &mut flags, &clear);
            if stop(&path) {
                break 'rounds;
            }
            if !more {
                break;
            }
        }
    }
    path.into_iter().map(|p| p.0).collect()
}

/// Step 1: from each kept point, the farthest later point reachable by a clear segment
/// found by galloping (2, 4, 8, … ahead, then bisection between the last clear and the first
/// blocked). A lattice step is always kept, clear or not, so the result is never less
/// feasible than the lattice path.
fn shortcut(pts: &[Point], clear: &Clear) -> Vec<Point> {
    let n = pts.len();
    let mut out = vec![pts[0]];
    let mut i = 0;
    while i + 1 < n {
        let mut good = i + 1;
        let mut step = 2;
        let mut bad = n;
        while i + step < n {
            if clear.segment(pts[i], pts[i + step]) {
                good = i + step;
                step *= 2;
            } else {
                bad = i + step;
                break;
            }
        }
        if bad == n && good < n - 1 && clear.segment(pts[i], pts[n - 1]) {
            good = n - 1;
        } else {
            let mut hi = bad.min(n);
            while hi - good > 1 {
                let mid = (good + hi) / 2;
                if clear.segment(pts[i], pts[mid]) {
                    good = mid;
                } else {
                    hi = mid;
                }
            }
        }
        out.push(pts[good]);
        i = good;
    }
    out
}

/// What a vertex needs in the next sliding pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Flag {
    /// Just added by a split: left alone for one pass (its corner vertex moves first).
    Fresh,
    /// It or a neighbour moved: slide it again.
    Dirty,
    /// Neither it nor its neighbours moved since it last slid: nothing to gain.
    Settled,
}

/// Step 2, one pass: every dirty interior vertex goes if its neighbours see each other, else
/// it slides towards the nearest point of their chord as far as its segments stay clear.
/// Returns whether any vertex is left to slide.
fn slide(path: &mut Vec<Point>, flags: &mut Vec<Flag>, clear: &Clear) -> bool {
    let mut nearby = Nearby::new(clear.obstacles);
    let mut i = 1;
    while i + 1 < path.len() {
        match flags[i] {
            Flag::Fresh => {
                flags[i] = Flag::Dirty;
                i += 1;
                continue;
            }
            Flag::Settled => {
                i += 1;
                continue;
            }
            Flag::Dirty => {}
        }
        let (a, v, b) = (path[i - 1], path[i], path[i + 1]);
        // Every segment tested below lies in the triangle a v b, and no test asks beyond
        // (1 + SLACK_CAP) ρ (a need of at most ρ, plus the slack cap).
        nearby.gather([a.0, v.0, b.0], (1.0 + SLACK_CAP) * clear.rho, v.0);
        let clear = &Clear {
            near: Some(&nearby),
            ..*clear
        };
        if clear.segment(a, b) {
            path.remove(i);
            flags.remove(i);
            flags[i - 1] = dirty(flags[i - 1]);
            flags[i] = dirty(flags[i]);
            continue;
        }
        // Towards the nearest point of the chord; where that is an end of the chord (the
        // path overshoots a neighbour and comes back), towards the chord's middle too.
        let ab = b.0 - a.0;
        let t = (v.0 - a.0).dot(&ab) / ab.norm_squared();
        let nearest = a.0 + ab * t.clamp(0.0, 1.0);
        let middle = a.0 + ab * 0.5;
        let targets = if (0.0..=1.0).contains(&t) {
            [Some(nearest), None]
        } else {
            [Some(nearest), Some(middle)]
        };
        let length = |p: Point2<f64>| (p - a.0).norm() + (b.0 - p).norm();
        let cap = SLACK_CAP * clear.rho;
        // The slack of the two segments with the vertex at `p`: ≥ 0 where it may go.
        let mut closer_b = false;
        let mut slack = |p: Point2<f64>| clear.slack_pair(a, (p, v.1), b, cap, &mut closer_b);
        let mut best = (length(v.0), v.0);
        for target in targets.into_iter().flatten() {
            // All the way if nothing is in between, else the last feasible point of a
            // bracketing root search (Illinois regula falsi) on the slack: where the
            // segments come to touch the corner they turn around.
            let s1 = slack(target);
            let lo = if s1 >= 0.0 {
                1.0
            } else {
                let (mut lo, mut hi) = ((0.0, slack(v.0).max(0.0)), (1.0, s1));
                for _ in 0..BISECTIONS {
                    let t = if lo.1 > hi.1 {
                        lo.0 + (hi.0 - lo.0) * lo.1 / (lo.1 - hi.1)
                    } else {
                        0.5 * (lo.0 + hi.0)
                    };
                    let t = t.clamp(lo.0 + 1e-3 * (hi.0 - lo.0), hi.0 - 1e-3 * (hi.0 - lo.0));
                    let st = slack(v.0 + (target - v.0) * t);
                    if st >= 0.0 {
                        lo = (t, st);
                        hi.1 *= 0.5;
                    } else {
                        hi = (t, st);
                        lo.1 *= 0.5;
                    }
                    if (hi.0 - lo.0) * (target - v.0).norm() < 1e-4 {
                        break;
                    }
                }
                lo.0
            };
            let p = v.0 + (target - v.0) * lo;
            if lo > 0.0 && length(p) < best.0 {
                best = (length(p), p);
            }
        }
        let moved = (best.1 - v.0).norm();
        if moved > 1e-6 {
            // The vertex keeps the clearance it had to keep: sliding never trades it away.
            path[i] = (best.1, v.1);
        }
        // A vertex that moved less than SETTLE ρ leaves its neighbours as they were: what
        // it opened for them is within that much of their length.
        if moved > SETTLE * clear.rho {
            flags[i - 1] = dirty(flags[i - 1]);
            flags[i + 1] = dirty(flags[i + 1]);
        } else {
            flags[i] = Flag::Settled;
        }
        i += 1;
    }
    // A vertex may have slid onto its neighbour: drop it (and its flag) like a cleared one.
    let mut k = 1;
    while k < path.len() {
        if (path[k].0 - path[k - 1].0).norm() <= DUPLICATE_TOLERANCE {
            let drop = if k + 1 == path.len() { k - 1 } else { k };
            path.remove(drop);
            flags.remove(drop);
        } else {
            k += 1;
        }
    }
    flags[1..flags.len().saturating_sub(1)]
        .iter()
        .any(|&f| f != Flag::Settled)
}

/// A neighbour of a vertex that moved: dirty, unless it waits its turn as fresh.
fn dirty(f: Flag) -> Flag {
    if f == Flag::Fresh { f } else { Flag::Dirty }
}

/// Step 3: gives every vertex turning by more than [`SPLIT_ANGLE`] two (fresh) neighbours on its
/// segments, a quarter of the shorter segment away (at most ρ/2): the polyline is unchanged
/// (so still clear), and the next slides round the corner with three vertices instead of
/// one. (At most ρ, a corner where two corridors with no slack meet kept its vertex: its new
/// neighbours lay inside the corridors, where a segment cannot tilt, and the curve turned
/// 90° within 6 cm, 5/r; at most ρ/2 they lie in the crossing. With a third round, so that
/// wide corners are still wrapped closely, the quality benchmark's largest max |κ| fell
/// from 5.0/r to 1.9/r, the largest length/geodesic from 1.058 to 1.047.) Returns whether
/// any vertex was split.
fn split(path: &[Point], clear: &Clear) -> Option<(Vec<Point>, Vec<Flag>)> {
    let mut out = Vec::with_capacity(3 * path.len());
    let mut fresh = Vec::with_capacity(3 * path.len());
    out.push(path[0]);
    fresh.push(Flag::Settled);
    let mut any = false;
    for w in path.windows(3) {
        let (a, v, b) = (w[0].0, w[1].0, w[2].0);
        let (u, t) = (v - a, b - v);
        let turn = u.perp(&t).atan2(u.dot(&t)).abs();
        if turn <= SPLIT_ANGLE {
            out.push(w[1]);
            fresh.push(Flag::Settled);
            continue;
        }
        let d = (0.25 * u.norm().min(t.norm())).min(0.5 * clear.rho);
        let p = v - u.normalize() * d;
        let q = v + t.normalize() * d;
        // On the segments, so they keep what those segments keep.
        out.extend([(p, w[0].1.min(w[1].1)), w[1], (q, w[1].1.min(w[2].1))]);
        fresh.extend([Flag::Fresh, Flag::Dirty, Flag::Fresh]);
        any = true;
    }
    out.push(path[path.len() - 1]);
    fresh.push(Flag::Settled);
    any.then_some((out, fresh))
}

/// The first `length` of the polyline `pts` (all of it if it is shorter).
pub(super) fn prefix(pts: &[Point2<f64>], length: f64) -> Vec<Point2<f64>> {
    let mut out = vec![pts[0]];
    let mut walked = 0.0;
    for w in pts.windows(2) {
        let seg = (w[1] - w[0]).norm();
        if walked + seg >= length {
            out.push(w[0] + (w[1] - w[0]) * ((length - walked) / seg));
            return out;
        }
        walked += seg;
        out.push(w[1]);
    }
    out
}

/// The length of the polyline `pts` (m).
pub(super) fn length(pts: &[Point2<f64>]) -> f64 {
    pts.windows(2).map(|w| (w[1] - w[0]).norm()).sum()
}

/// Points of the polyline `pts` at equal arc-length steps of at most `spacing` — but never
/// more than `max_gaps` steps — from its first point to its last (both included, exactly).
pub(super) fn resample(pts: &[Point2<f64>], spacing: f64, max_gaps: usize) -> Vec<Point2<f64>> {
    let total = length(pts);
    let gaps = (total / spacing - 1e-9).ceil().clamp(1.0, max_gaps as f64) as usize;
    let step = total / gaps as f64;
    let mut out = Vec::with_capacity(gaps + 1);
    out.push(pts[0]);
    let (mut walked, mut next) = (0.0, step);
    for w in pts.windows(2) {
        let seg = (w[1] - w[0]).norm();
        while out.len() < gaps && next <= walked + seg {
            out.push(w[0] + (w[1] - w[0]) * ((next - walked) / seg));
            next += step;
        }
        walked += seg;
    }
    out.push(pts[pts.len() - 1]);
    out
}

/// [`resample`] where its steps fit in `max_gaps`; beyond (a long path: issue 16's 13 km
/// serpentine asked for 2 × 10⁶ points at r/4), every vertex of `pts` is kept and each
/// segment split into equal pieces of at most the least step ≥ `spacing` that keeps the
/// count within `max_gaps` (or none if the vertices alone exceed it). Coarse equal steps
/// would drop the vertices: at 10 cm they cut the rounded corners of a taut path hugging
/// each wall end at ρ = r + δ by more than δ, and no curve through them could be certified.
pub(super) fn resample_long(
    pts: &[Point2<f64>],
    spacing: f64,
    max_gaps: usize,
) -> Vec<Point2<f64>> {
    let total = length(pts);
    if total / spacing - 1e-9 <= max_gaps as f64 || pts.len() < 2 {
        return resample(pts, spacing, max_gaps);
    }
    let lengths: Vec<f64> = pts.windows(2).map(|w| (w[1] - w[0]).norm()).collect();
    let pieces = |step: f64, len: f64| (len / step - 1e-9).ceil().max(1.0);
    let count = |step: f64| lengths.iter().map(|&l| pieces(step, l)).sum::<f64>();
    // The count falls as the step grows: bisect for the least step that fits.
    let (mut lo, mut hi) = (spacing, total.max(spacing));
    if count(hi) <= max_gaps as f64 {
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if count(mid) <= max_gaps as f64 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
    }
    let mut out = Vec::with_capacity(count(hi) as usize + 1);
    out.push(pts[0]);
    for (w, &len) in pts.windows(2).zip(&lengths) {
        let k = pieces(hi, len) as usize;
        out.extend((1..k).map(|j| w[0] + (w[1] - w[0]) * (j as f64 / k as f64)));
        out.push(w[1]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::OccupancyGrid;

    /// Within the gap limit `resample_long` is `resample`; beyond it, every vertex is kept,
    /// each segment is split into equal pieces no longer than one common step, the count
    /// stays within the limit, and a step 1 % shorter would exceed it.
    #[test]
    fn resample_long_keeps_the_vertices_of_a_long_polyline() {
        let mut rng = fastrand::Rng::with_seed(0x16_0407);
        let pts: Vec<Point2<f64>> = (0..200)
            .map(|i| Point2::new(f64::from(i) * 3.0 + rng.f64(), rng.f64() * 5.0))
            .collect();
        let total = length(&pts);
        assert_eq!(resample_long(&pts, 1.0, 4000), resample(&pts, 1.0, 4000));
        for max_gaps in [250, 400, 1000] {
            let out = resample_long(&pts, 0.01, max_gaps);
            assert!(out.len() - 1 <= max_gaps, "{}", out.len());
            let mut k = 0;
            let mut longest: f64 = 0.0;
            for w in pts.windows(2) {
                assert_eq!(out[k], w[0]);
                let j = k + 1 + out[k + 1..].iter().position(|&p| p == w[1]).unwrap();
                let piece = (w[1] - w[0]).norm() / (j - k) as f64;
                for m in k..j {
                    assert!(((out[m + 1] - out[m]).norm() - piece).abs() < 1e-9);
                }
                longest = longest.max(piece);
                k = j;
            }
            assert_eq!(k, out.len() - 1);
            let finer: usize = pts
                .windows(2)
                .map(|w| ((w[1] - w[0]).norm() / (0.99 * longest)).ceil().max(1.0) as usize)
                .sum();
            assert!(finer > max_gaps, "{max_gaps}: {finer}");
            assert!(longest < total / 10.0);
        }
    }

    /// Around one square obstacle between start and goal, the taut path is the closed-form
    /// geodesic (tangent, arc of radius ρ, tangent) up to the polygon's tolerance, and it
    /// stays clear.
    #[test]
    fn one_square_is_wrapped_by_its_circles() {
        // 4 m × 2 m at 0.05 m; a 0.4 m square centred at (2, 1).
        let obstacles = Obstacles::new(&OccupancyGrid::with_blocks(
            80,
            40,
            0.05,
            &[[36, 16, 44, 24]],
        ));
        let rho: f64 = 0.25;
        // A staircase around the top of the square: up, across, down.
        let w = [
            Point2::new(0.5, 1.0),
            Point2::new(1.0, 1.5),
            Point2::new(2.0, 1.6),
            Point2::new(3.0, 1.5),
            Point2::new(3.5, 1.0),
        ];
        let taut = pull(&w, &obstacles, rho, 0.0);
        assert_eq!(taut.first(), w.first());
        assert_eq!(taut.last(), w.last());
        for s in taut.windows(2) {
            let d = obstacles.segment_distance(s[0], s[1]);
            assert!(d >= rho - 1e-9, "{d} {s:?} in {taut:?}");
        }
        // Closed form: from (0.5, 1) to the circle of radius ρ around the corner (1.8, 1.2),
        // along the top edge (offset ρ) to the corner (2.2, 1.2), down to (3.5, 1).
        let (a, c) = (Point2::new(0.5_f64, 1.0), Point2::new(1.8_f64, 1.2));
        let d = (c - a).norm();
        let tangent = (d * d - rho * rho).sqrt();
        // The tangent point is α = acos(ρ/d) from the direction c → a, towards the top; the
        // arc runs from there to the top of the circle (π/2).
        let alpha = (rho / d).acos();
        let to_a = (a - c).y.atan2((a - c).x).rem_euclid(std::f64::consts::TAU);
        let arc = to_a - alpha - std::f64::consts::FRAC_PI_2;
        let geodesic = 2.0 * (tangent + rho * arc) + 0.4;
        let got = length(&taut);
        assert!(got >= geodesic - 1e-6, "{got} < {geodesic}");
        // The polygon keeps each corner's circle within ρ(1 − cos(θ/2)) for a turn θ per
        // vertex (11° after three rounds): a few millimetres in all.
        assert!(
            got <= geodesic + 0.02 * rho,
            "{got} vs {geodesic}: {taut:?}"
        );
    }

    /// A map of a few blocks, 4 m × 2 m at 0.05 m.
    fn blocks() -> Obstacles {
        let blocks = [
            [10, 5, 16, 30],
            [30, 12, 44, 20],
            [55, 0, 58, 22],
            [60, 28, 70, 34],
        ];
        Obstacles::new(&OccupancyGrid::with_blocks(80, 40, 0.05, &blocks))
    }

    /// The pair slack with the shortened second search is bit for bit the minimum of the two
    /// slacks (oracle: both measured with the full cap), whichever segment goes first.
    #[test]
    fn the_pair_slack_is_the_least_of_both() {
        let obstacles = blocks();
        let clear = Clear {
            obstacles: &obstacles,
            rho: 0.25,
            near: None,
        };
        let mut rng = fastrand::Rng::with_seed(13);
        let mut point = || {
            let p = Point2::new(rng.f64() * 4.0, rng.f64() * 2.0);
            (p, clear.need(p))
        };
        for k in 0..3000 {
            let (a, q, b) = (point(), point(), point());
            let oracle = clear.slack(a, q, 0.25).min(clear.slack(q, b, 0.25));
            let mut closer_b = k % 2 == 0;
            let got = clear.slack_pair(a, q, b, 0.25, &mut closer_b);
            assert_eq!(got.to_bits(), oracle.to_bits(), "{a:?} {q:?} {b:?}");
        }
    }

    /// `length_below` decides `taut length ≤ bound` (and `<`) as the full pull does (oracle:
    /// `length(pull(…))`), and is that length wherever it is not below the bound.
    #[test]
    fn length_below_decides_as_the_full_pull() {
        let obstacles = blocks();
        let mut rng = fastrand::Rng::with_seed(15);
        for _ in 0..60 {
            // A random staircase between two points, on a 0.05 m lattice.
            let mut p = Point2::new(0.2 + rng.f64() * 0.2, 0.2 + rng.f64() * 1.6);
            let mut w = vec![p];
            for _ in 0..rng.usize(20..80) {
                let step = [(0.05, 0.0), (0.05, 0.05), (0.05, -0.05), (0.0, 0.05)][rng.usize(0..4)];
                p = Point2::new((p.x + step.0).min(3.9), (p.y + step.1).clamp(0.1, 1.9));
                w.push(p);
            }
            let full = length(&pull(&w, &obstacles, 0.1, 0.0));
            for scale in [0.9, 0.99, 0.999, 1.0, 1.001, 1.01, 1.1] {
                let bound = full * scale;
                let got = length_below(&w, &obstacles, 0.1, 0.0, bound);
                assert_eq!(got <= bound, full <= bound, "{scale}");
                assert_eq!(got < bound, full < bound, "{scale}");
                if got >= bound {
                    assert_eq!(got.to_bits(), full.to_bits());
                }
            }
        }
    }
}
