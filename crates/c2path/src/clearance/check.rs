//! The certified collision check of a curve (issue #3): proven-clear pieces and violations.

use nalgebra::Point2;

use super::distance::v;
use super::length::arc_length;
use super::{ClearanceOptions, ClearanceReport, Obstacles, TOUCH_TOLERANCE, Violation};
use crate::curve::{CubicBezier, Spline};
use crate::error::{Error, Result, finite, positive};

// The largest |coordinate| (m) of a control point that the curve checks accept: 10¹², the
// bound of the fit (defined with it, the earlier stage).
use crate::curve::MAX_COORDINATE;

/// Deepest subdivision of one Bezier segment: pieces of 2⁻⁴⁰ of its parameter range.
pub(super) const MAX_DEPTH: u32 = 40;

impl Obstacles {
    /// Certified clearance check of a disk of radius `r` whose centre follows `spline`.
    ///
    /// # Behaviour
    /// Each Bezier segment is tested piece by piece. A piece is **proven clear** when the
    /// convex hull of its four control points (which contains the piece) is at distance
    /// ≥ `r − TOUCH_TOLERANCE` from the obstacles; it **collides** when a point of it is closer
    /// than that and it is shorter than the interval tolerance, or when every point of it is
    /// provably closer (a sampled point's distance plus the piece's reach from it is below the
    /// limit; or all four control points are closer than the limit to the obstacle nearest
    /// that point, whose grown shape is convex; or the piece lies outside the map); otherwise
    /// it is split in halves by de Casteljau's algorithm and the halves are tried again.
    /// Consecutive colliding pieces become one [`Violation`] whose arc lengths come from a
    /// Gauss–Legendre quadrature of |B′(u)|. Minimum distances are then refined by branch and
    /// bound (hull distance below, sampled point distance above) until they agree to the
    /// distance accuracy — the curve's only where no violation or sample settles it: once
    /// every piece is decided, the minimum lies in a violation if there is one, and a clear
    /// curve's sample within the accuracy of `r − TOUCH_TOLERANCE` (an end touching a wall)
    /// is within the accuracy of its minimum.
    ///
    /// The work is bounded: at most [`ClearanceOptions::with_max_pieces`] pieces are examined, and
    /// no segment is split deeper than 2⁻⁴⁰ of its parameter range; a piece left undecided
    /// makes the report not `certified` but never `collision_free` by mistake beyond that
    /// piece.
    ///
    /// # Arguments
    /// * `spline` – the centre line of the robot.
    /// * `r` – the robot's radius (m), finite and > 0.
    /// * `options` – tolerances and budget; [`ClearanceOptions::default`] suits paths in metres.
    ///
    /// # Returns
    /// A [`ClearanceReport`]: `certified` is a proof of clearance; otherwise the violations,
    /// each with its arc-length interval (to the interval tolerance, default 0.1 mm) and its
    /// smallest distance; and the curve's minimum distance to the obstacles (to the distance
    /// accuracy, default 1 mm). Arc lengths count from the start of the spline.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::OutOfRange`] for a bad radius or option, or a control
    /// point that is not finite or exceeds [`MAX_COORDINATE`].
    ///
    /// # Performance
    /// Far from obstacles a segment is proven clear by one hull query (a BVH descent that
    /// stops at the first rectangle nearer than `r`). Near an obstacle the subdivision is
    /// O(log(length / tolerance)) deep around each place where the disk starts or stops
    /// touching, and an overlap is covered by pieces of about the robot's size.
    ///
    /// # Example
    /// ```
    /// use c2path::nalgebra::Point2;
    /// use c2path::{ClearanceOptions, Obstacles, Occupancy, OccupancyGrid, Spline};
    ///
    /// // A 4 m × 2 m map (0.5 m cells) with one blocked cell at x ∈ [2, 2.5], y ∈ [1, 1.5].
    /// let mut grid = OccupancyGrid::filled(8, 4, 0.5, Point2::origin(), Occupancy::Free)?;
    /// grid.set(4, 2, Occupancy::Occupied);
    /// let obstacles = Obstacles::new(&grid);
    ///
    /// let line = |y: f64| Spline::fit(&[Point2::new(0.5, y), Point2::new(3.5, y)], 0.0, 0.0);
    /// let opts = ClearanceOptions::default();
    /// let clear = obstacles.check_spline(&line(0.5)?, 0.3, &opts)?;
    /// assert!(clear.certified && (clear.min_distance - 0.5).abs() < 1e-3);
    ///
    /// let hit = obstacles.check_spline(&line(1.25)?, 0.3, &opts)?;
    /// assert!(!hit.collision_free && hit.min_distance == 0.0);
    /// let v = hit.violations[0]; // the disk overlaps the cell for x ∈ [1.7, 2.8]
    /// assert!((v.s_from - 1.2).abs() < 1e-4 && (v.s_to - 2.3).abs() < 1e-4);
    /// # Ok::<(), c2path::Error>(())
    /// ```
    pub fn check_spline(
        &self,
        spline: &Spline,
        r: f64,
        options: &ClearanceOptions,
    ) -> Result<ClearanceReport> {
        self.check_segments(spline.segments(), r, options)
    }

    /// [`Obstacles::check_spline`] for one Bezier segment; arc lengths count from its start.
    ///
    /// # Errors
    /// As [`Obstacles::check_spline`].
    pub fn check_bezier(
        &self,
        segment: &CubicBezier,
        r: f64,
        options: &ClearanceOptions,
    ) -> Result<ClearanceReport> {
        self.check_segments(std::slice::from_ref(segment), r, options)
    }

    fn check_segments(
        &self,
        segments: &[CubicBezier],
        r: f64,
        options: &ClearanceOptions,
    ) -> Result<ClearanceReport> {
        positive("robot radius", r)?;
        options.validate()?;
        for p in segments.iter().flat_map(|s| s.points) {
            for c in [p.x, p.y] {
                finite("control point coordinate", c)?;
                if c.abs() > MAX_COORDINATE {
                    return Err(Error::OutOfRange {
                        name: "control point coordinate",
                        value: c,
                        expected: "must be at most 1e12 m in magnitude",
                    });
                }
            }
        }
        let mut checker = Checker {
            obstacles: self,
            segments,
            limit: r - TOUCH_TOLERANCE,
            options: *options,
            budget: options.max_pieces,
            incomplete: false,
            best_sample: f64::INFINITY,
        };
        Ok(checker.run(r))
    }
}

/// A piece `[u0, u1]` of segment `seg`, with the obstacle distances at its ends (capped at
/// [`Checker::sample_cap`]).
struct Piece {
    seg: usize,
    u0: f64,
    u1: f64,
    bez: CubicBezier,
    d0: f64,
    d1: f64,
    depth: u32,
}

enum Verdict {
    Clear,
    /// Collides; the smallest distance seen at a point of the piece.
    Collides(f64),
    Unresolved,
    Split,
}

/// A run of consecutive colliding pieces, becoming one [`Violation`].
struct Run {
    start: (usize, f64),
    end: (usize, f64),
    /// Parameter ranges `(seg, u0, u1)` of the run, merged per segment.
    ranges: Vec<(usize, f64, f64)>,
    witness: f64,
}

pub(super) struct Checker<'a> {
    pub(super) obstacles: &'a Obstacles,
    pub(super) segments: &'a [CubicBezier],
    /// `r − TOUCH_TOLERANCE`: distances at least this are clear.
    limit: f64,
    pub(super) options: ClearanceOptions,
    budget: usize,
    /// The budget or the depth ran out somewhere.
    pub(super) incomplete: bool,
    /// The smallest distance seen at a point of the curve, among those below `limit` plus
    /// the distance accuracy (∞ if none was): phase 1 samples capped there (see
    /// [`Checker::sample_nearest`]).
    best_sample: f64,
}

impl Checker<'_> {
    fn run(&mut self, r: f64) -> ClearanceReport {
        let runs = self.classify();
        // Every piece was proven clear or colliding (none left undecided).
        let classified = !self.incomplete;
        // The arc length of every segment up to the last one with a violation to place (a
        // tenth of a long certified plan's time went into these 10⁻¹² lengths).
        let placed = runs.last().map_or(0, |run| run.end.0 + 1);
        let mut offsets = Vec::with_capacity(placed);
        let mut total = 0.0;
        for s in &self.segments[..placed] {
            offsets.push(total);
            total += arc_length(s, 0.0, 1.0);
        }
        let s_at = |(seg, u): (usize, f64)| {
            (offsets[seg] + arc_length(&self.segments[seg], 0.0, u)).clamp(0.0, total)
        };
        let mut violations = Vec::with_capacity(runs.len());
        for run in &runs {
            let min_distance = self.refine_min(&run.ranges, run.witness);
            let s_from = s_at(run.start);
            violations.push(Violation {
                s_from,
                s_to: s_at(run.end).max(s_from),
                min_distance,
            });
        }
        let mut min_distance = self.curve_min(classified, &violations);
        for v in &violations {
            min_distance = min_distance.min(v.min_distance);
        }
        let collision_free = violations.is_empty();
        ClearanceReport {
            robot_radius: r,
            min_distance,
            collision_free,
            certified: collision_free && !self.incomplete,
            violations,
        }
    }

    pub(super) fn take_budget(&mut self) -> bool {
        if self.budget == 0 {
            self.incomplete = true;
            false
        } else {
            self.budget -= 1;
            true
        }
    }

    /// The smallest distance at a point of the curve, to the distance accuracy (unless the
    /// budget runs out), given phase 1's `violations`; `classified` if phase 1 left no piece
    /// undecided.
    ///
    /// Then every point outside the violations' pieces is proven at distance ≥ `limit`, so
    /// with a violation (whose minimum is below `limit`, to the accuracy) the violations hold
    /// the minimum; and without one, a sample below `limit` plus the accuracy is within the
    /// accuracy of it — in particular a curve end exactly `r` from a wall needs no
    /// refinement. Otherwise: branch and bound over the whole curve.
    fn curve_min(&mut self, classified: bool, violations: &[Violation]) -> f64 {
        let near_limit = self.best_sample < self.sample_cap();
        if classified && (!violations.is_empty() || near_limit) {
            return self.best_sample;
        }
        let all: Vec<_> = (0..self.segments.len()).map(|i| (i, 0.0, 1.0)).collect();
        self.refine_min(&all, self.best_sample)
    }

    /// Phase 1's cap of the sampled distances: `limit` plus the distance accuracy. Its
    /// verdicts and witnesses only need distances below `limit`, and a sample below the cap
    /// settles the minimum of a clear curve (see [`Checker::curve_min`]).
    fn sample_cap(&self) -> f64 {
        self.limit + self.options.distance_accuracy
    }

    /// `min(d, cap)` for the distance `d` of the curve point `p`, which is cheaper to find
    /// the smaller the cap; `d` joins the best sample where it is below the cap.
    pub(super) fn sample_below(&mut self, p: Point2<f64>, cap: f64) -> f64 {
        self.sample_nearest(p, cap).0
    }

    /// [`Checker::sample_below`], and the obstacle attaining the distance (see
    /// [`Obstacles::point_nearest`]; `None` also where it is the cap).
    fn sample_nearest(&mut self, p: Point2<f64>, cap: f64) -> (f64, Option<u32>) {
        let (d, near) = self.obstacles.point_nearest(v(p), cap);
        if d < cap {
            self.best_sample = self.best_sample.min(d);
        }
        (d, near)
    }

    /// Phase 1: every piece proven clear, colliding or unresolved, in order along the curve;
    /// returns the runs of colliding pieces.
    fn classify(&mut self) -> Vec<Run> {
        let mut runs: Vec<Run> = Vec::new();
        let mut in_run = false;
        let mut stack = Vec::new();
        let cap = self.sample_cap();
        // The previous segment's end and its distance: a spline's segments share their ends.
        let mut joint = None;
        for (seg, bez) in self.segments.iter().enumerate() {
            let d0 = match joint {
                Some((p, d)) if p == bez.start() => d,
                _ => self.sample_below(bez.start(), cap),
            };
            let d1 = self.sample_below(bez.end(), cap);
            joint = Some((bez.end(), d1));
            stack.push(Piece {
                seg,
                u0: 0.0,
                u1: 1.0,
                bez: *bez,
                d0,
                d1,
                depth: 0,
            });
            while let Some(piece) = stack.pop() {
                match self.judge(&piece, &mut stack) {
                    Verdict::Split => {}
                    Verdict::Collides(witness) => {
                        let (seg, u0, u1) = (piece.seg, piece.u0, piece.u1);
                        match runs.last_mut() {
                            Some(run) if in_run => {
                                run.end = (seg, u1);
                                run.witness = run.witness.min(witness);
                                match run.ranges.last_mut() {
                                    Some(last) if last.0 == seg => last.2 = u1,
                                    _ => run.ranges.push((seg, u0, u1)),
                                }
                            }
                            _ => runs.push(Run {
                                start: (seg, u0),
                                end: (seg, u1),
                                ranges: vec![(seg, u0, u1)],
                                witness,
                            }),
                        }
                        in_run = true;
                    }
                    Verdict::Clear => in_run = false,
                    Verdict::Unresolved => {
                        self.incomplete = true;
                        in_run = false;
                    }
                }
            }
        }
        runs
    }

    fn judge(&mut self, p: &Piece, stack: &mut Vec<Piece>) -> Verdict {
        if !self.take_budget() {
            return Verdict::Unresolved;
        }
        let pts = p.bez.points.map(v);
        let limit = self.limit;
        if self.obstacles.hull_distance(&pts, limit) >= limit {
            return Verdict::Clear;
        }
        if self.obstacles.outside_map(&pts) {
            return Verdict::Collides(p.d0.min(p.d1));
        }
        let mid = p.bez.eval(0.5);
        // Capped above `limit`: the tests below only decide on distances under it.
        let (dm, near) = self.sample_nearest(mid, self.sample_cap());
        // Distance is 1-Lipschitz and the piece lies in the hull of its control points.
        let reach = p
            .bez
            .points
            .iter()
            .map(|&q| (q - mid).norm())
            .fold(0.0, f64::max);
        let witness = p.d0.min(dm).min(p.d1);
        if dm + reach < limit {
            return Verdict::Collides(witness);
        }
        // Grazing an obstacle (the midpoint barely inside its limit), the Lipschitz bound needs
        // pieces as short as the overlap; the obstacle's grown shape holds long ones whole.
        if dm < limit && self.obstacles.covers(near, &pts, limit) {
            return Verdict::Collides(witness);
        }
        if witness < limit && p.bez.control_polygon_length() <= self.options.interval_tolerance {
            return Verdict::Collides(witness);
        }
        if p.depth >= MAX_DEPTH {
            return Verdict::Unresolved;
        }
        let (left, right) = p.bez.split(0.5);
        let um = 0.5 * (p.u0 + p.u1);
        stack.push(Piece {
            seg: p.seg,
            u0: um,
            u1: p.u1,
            bez: right,
            d0: dm,
            d1: p.d1,
            depth: p.depth + 1,
        });
        stack.push(Piece {
            seg: p.seg,
            u0: p.u0,
            u1: um,
            bez: left,
            d0: p.d0,
            d1: dm,
            depth: p.depth + 1,
        });
        Verdict::Split
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clearance::DEFAULT_INTERVAL_TOLERANCE;
    use crate::clearance::obstacles::{GROUP, merge_blocked};
    use crate::clearance::oracles::{
        arb_grid, brute_distance, check_against_dense, check_layout_against_dense, dense,
        noisy_grid,
    };
    use crate::map::{Occupancy, OccupancyGrid};
    use proptest::prelude::*;

    /// A cubic with control points in `[lo, hi]²` in units of the map's size.
    fn arb_bezier(
        g: &OccupancyGrid,
        lo: f64,
        hi: f64,
    ) -> impl Strategy<Value = CubicBezier> + use<> {
        let (o, s) = (g.origin(), g.size());
        proptest::collection::vec((lo..hi, lo..hi), 4).prop_map(move |c| {
            let p = |i: usize| Point2::new(o.x + c[i].0 * s.x, o.y + c[i].1 * s.y);
            CubicBezier::new(p(0), p(1), p(2), p(3))
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(1000))]

        #[test]
        fn random_bezier_never_contradicted_by_dense_sampling(
            (g, bez) in arb_grid().prop_flat_map(|g| { let b = arb_bezier(&g, -0.1, 1.1); (Just(g), b) }),
            r in 0.02..0.6f64,
        ) {
            let spline = Spline::from_segments(vec![bez]).unwrap();
            check_against_dense(&g, &spline, r)?;
        }

        #[test]
        fn radius_near_the_minimum_never_contradicted_by_dense_sampling(
            (g, bez) in arb_grid().prop_flat_map(|g| { let b = arb_bezier(&g, 0.05, 0.95); (Just(g), b) }),
            f in 0.99..1.01f64,
        ) {
            // Near-tangencies and shallow violations: r close to the curve's minimum distance.
            let dn = dense(&g, &[bez]);
            let dmin = dn.d.iter().copied().fold(f64::INFINITY, f64::min);
            if dmin > 1e-3 {
                let spline = Spline::from_segments(vec![bez]).unwrap();
                check_against_dense(&g, &spline, dmin * f)?;
            }
        }

        #[test]
        fn random_spline_never_contradicted_by_dense_sampling(
            (g, anchors) in arb_grid().prop_flat_map(|g| {
                let (o, s) = (g.origin(), g.size());
                let a = proptest::collection::vec((0.05..0.95f64, 0.05..0.95f64), 2..5)
                    .prop_map(move |v| v.into_iter()
                        .map(|(x, y)| Point2::new(o.x + x * s.x, o.y + y * s.y))
                        .collect::<Vec<_>>());
                (Just(g), a)
            }),
            headings in (-3.0..3.0f64, -3.0..3.0f64),
            r in 0.02..0.6f64,
        ) {
            let Ok(spline) = Spline::fit(&anchors, headings.0, headings.1) else { return Ok(()) };
            check_against_dense(&g, &spline, r)?;
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        #[test]
        fn end_exactly_at_r_never_contradicted_by_dense_sampling(
            (g, bez) in arb_grid().prop_flat_map(|g| { let b = arb_bezier(&g, 0.05, 0.95); (Just(g), b) }),
        ) {
            // The robot's radius is the end point's distance: the minimum is often attained
            // there, exactly at r, which settles it without refinement (Checker::curve_min).
            let r = brute_distance(&g, bez.end());
            if r > 1e-3 {
                let spline = Spline::from_segments(vec![bez]).unwrap();
                check_against_dense(&g, &spline, r)?;
            }
        }
    }

    #[test]
    fn grouped_layout_never_contradicted_by_dense_sampling() {
        // The certified check on the grouped layout of the noisy map, against dense sampling:
        // curves through the checkerboard, along the wall and grazing it (its top is y = 8.25).
        let g = noisy_grid();
        let obs = Obstacles::with_leaves_of(&g, merge_blocked(&g), GROUP);
        let curves = [
            ((0.0, 4.0), (8.0, 9.5), 0.3, 0.1),
            ((-0.5, 8.5), (8.0, 8.5), 0.0, 0.0),
            ((-0.5, 8.5), (8.0, 8.4), 0.2, -0.2),
            ((2.0, 3.5), (6.0, 3.6), 1.0, -1.0),
        ];
        for ((a, b, h0, h1), r) in curves.into_iter().zip([0.05, 0.25, 0.2, 0.1]) {
            let anchors = [Point2::new(a.0, a.1), Point2::new(b.0, b.1)];
            let spline = Spline::fit(&anchors, h0, h1).unwrap();
            check_layout_against_dense(&g, &obs, &spline, r).unwrap();
        }
    }

    // ----- Fixed cases -----

    fn wall_map() -> OccupancyGrid {
        // 10 × 6 cells of 0.5 m; a wall at column 10 (x ∈ [5, 5.5]) for rows 0..4 (y < 2).
        let mut g = OccupancyGrid::filled(20, 6, 0.5, Point2::origin(), Occupancy::Free).unwrap();
        for iy in 0..4 {
            g.set(10, iy, Occupancy::Occupied);
        }
        g
    }

    fn line(a: (f64, f64), b: (f64, f64)) -> Spline {
        Spline::fit(&[Point2::new(a.0, a.1), Point2::new(b.0, b.1)], 0.0, 0.0).unwrap()
    }

    /// The default check of the straight line from `a` to `b` for a disk of radius `r`.
    fn check_line(obs: &Obstacles, a: (f64, f64), b: (f64, f64), r: f64) -> ClearanceReport {
        obs.check_spline(&line(a, b), r, &ClearanceOptions::default())
            .unwrap()
    }

    #[test]
    fn straight_line_through_a_wall() {
        let obs = Obstacles::new(&wall_map());
        let rep = check_line(&obs, (1.0, 1.0), (9.0, 1.0), 0.25);
        assert!(!rep.collision_free && !rep.certified);
        assert_eq!(rep.violations.len(), 1);
        let v = rep.violations[0];
        // The disk touches the wall from x = 4.75 to x = 5.75; s = x − 1.
        assert!(
            (v.s_from - 3.75).abs() <= DEFAULT_INTERVAL_TOLERANCE,
            "{v:?}"
        );
        assert!((v.s_to - 4.75).abs() <= DEFAULT_INTERVAL_TOLERANCE, "{v:?}");
        assert!(v.s_from <= 3.75 && v.s_to >= 4.75);
        assert_eq!(v.min_distance, 0.0);
        assert_eq!(rep.min_distance, 0.0);
    }

    #[test]
    fn touching_counts_as_clear() {
        let obs = Obstacles::new(&wall_map());
        // Runs at y = 2.25, exactly 0.25 above the wall's top (y = 2) and 0.75 below the map's
        // top border (y = 3).
        let rep = check_line(&obs, (1.0, 2.25), (9.0, 2.25), 0.25);
        assert!(rep.certified && rep.collision_free, "{rep:?}");
        assert!((rep.min_distance - 0.25).abs() < 1e-12);
        assert!(
            obs.segment_clear(Point2::new(1.0, 2.25), Point2::new(9.0, 2.25), 0.25)
                .unwrap()
        );
        assert!(
            !obs.segment_clear(Point2::new(1.0, 2.25), Point2::new(9.0, 2.25), 0.2501)
                .unwrap()
        );
        // Slightly deeper is a violation, even though it is shallow (0.1 mm).
        let rep = check_line(&obs, (1.0, 2.2499), (9.0, 2.2499), 0.25);
        assert_eq!(rep.violations.len(), 1, "{rep:?}");
        let v = rep.violations[0];
        // The disk overlaps the wall's top for x ∈ [5 − w, 5.5 + w] with
        // w = √(0.25² − 0.2499²) ≈ 0.0071 (beyond the top edge, the corners are nearest).
        assert!(
            v.s_from <= 4.0 && v.s_from > 3.99 && v.s_to >= 4.5 && v.s_to < 4.51,
            "{v:?}"
        );
        assert!((v.min_distance - 0.2499).abs() < 1e-3);
    }

    #[test]
    fn curve_ending_exactly_r_from_a_wall_is_certified_in_few_pieces() {
        // The wall x ∈ [5, 5.5], y ∈ [0, 2]; its corner (5, 2). Each curve ends exactly r from
        // the wall (binary fractions: the distances are exact), nearer than anywhere before:
        // towards its side, along its side (touching from y = 2 down), towards its corner
        // (r = 5/16 = |(3/16, 4/16)|). The minimum is the end's distance, found without
        // refining the curve (a handful of pieces), and dense sampling agrees.
        let g = wall_map();
        let obs = Obstacles::new(&g);
        let curves = [
            ((1.0, 1.5), (4.75, 1.0), 0.0, 0.25),
            ((4.75, 2.5), (4.75, 1.0), -std::f64::consts::FRAC_PI_2, 0.25),
            ((1.0, 2.5), (4.8125, 2.25), -0.1, 0.3125),
        ];
        for ((a, b, heading, r), budget) in curves.into_iter().zip([8, 8, 8]) {
            let anchors = [Point2::new(a.0, a.1), Point2::new(b.0, b.1)];
            let spline = Spline::fit(&anchors, heading, heading).unwrap();
            assert_eq!(brute_distance(&g, spline.end()), r);
            let few = ClearanceOptions::default().with_max_pieces(budget);
            let rep = obs.check_spline(&spline, r, &few).unwrap();
            assert!(rep.certified, "{a:?} → {b:?}: {rep:?}");
            let m = rep.min_distance;
            assert!(m <= r && m >= r - 1e-12, "{a:?} → {b:?}: {m}");
            check_against_dense(&g, &spline, r).unwrap();
        }
    }

    /// 20 × 6 cells of 0.5 m, the bottom two rows blocked: a wall whose top is y = 1.
    fn long_wall_map() -> OccupancyGrid {
        let mut g = OccupancyGrid::filled(20, 6, 0.5, Point2::origin(), Occupancy::Free).unwrap();
        for ix in 0..20 {
            for iy in 0..2 {
                g.set(ix, iy, Occupancy::Occupied);
            }
        }
        g
    }

    #[test]
    fn grazing_stretches_are_proved_in_few_pieces() {
        use kurbo::ParamCurveArclen;
        let obs = Obstacles::new(&long_wall_map());
        let r = 0.25;
        // 8 m parallel to the wall's top, 1 µm too close: the Lipschitz bound alone would need
        // pieces of 2 µm (80 000 pieces at the interval tolerance); the wall's grown rectangle
        // holds the whole line.
        let few = ClearanceOptions::default().with_max_pieces(4);
        let y = 1.0 + r - 1e-6;
        let rep = obs
            .check_spline(&line((1.0, y), (9.0, y)), r, &few)
            .unwrap();
        assert_eq!(rep.violations.len(), 1, "{rep:?}");
        let v = rep.violations[0];
        assert_eq!((v.s_from, v.s_to), (0.0, 8.0));
        assert!((v.min_distance - (r - 1e-6)).abs() < 1e-12, "{v:?}");
        // The same along the map's top border (y = 3): the outside is an obstacle too.
        let y = 3.0 - r + 1e-6;
        let rep = obs
            .check_spline(&line((1.0, y), (9.0, y)), r, &few)
            .unwrap();
        assert_eq!(rep.violations.len(), 1, "{rep:?}");
        assert_eq!(
            (rep.violations[0].s_from, rep.violations[0].s_to),
            (0.0, 8.0)
        );
        // A cubic dipping 1 µm below the limit at u = ½: y(u) = y₂ + (y₁ − y₂)(1 − 3u + 3u²)
        // collides for 3(y₁ − y₂)(u − ½)² < 10⁻⁶ − 10⁻⁹ (the touch tolerance), about 17 mm.
        let (y1, dip) = (1.45, 1.0 + r - 1e-6);
        let y2 = (dip - 0.25 * y1) / 0.75;
        let b = CubicBezier::new(
            Point2::new(1.0, y1),
            Point2::new(4.0, y2),
            Point2::new(6.0, y2),
            Point2::new(9.0, y1),
        );
        let rep = obs
            .check_bezier(&b, r, &ClearanceOptions::default().with_max_pieces(200))
            .unwrap();
        assert_eq!(rep.violations.len(), 1, "{rep:?}");
        let v = rep.violations[0];
        let w = ((1e-6 - TOUCH_TOLERANCE) / (3.0 * (y1 - y2))).sqrt();
        let k = kurbo::CubicBez::new((1.0, y1), (4.0, y2), (6.0, y2), (9.0, y1));
        let s = |u: f64| kurbo::ParamCurve::subsegment(&k, 0.0..u).arclen(1e-12);
        let (s_from, s_to) = (s(0.5 - w), s(0.5 + w));
        let tol = DEFAULT_INTERVAL_TOLERANCE;
        assert!(
            v.s_from <= s_from && v.s_from >= s_from - tol,
            "{v:?} vs {s_from}"
        );
        assert!(v.s_to >= s_to && v.s_to <= s_to + tol, "{v:?} vs {s_to}");
        assert!((v.min_distance - (r - 1e-6)).abs() < 1e-3, "{v:?}");
    }

    #[test]
    fn leaving_the_map_is_a_violation() {
        let obs = Obstacles::new(&wall_map());
        let rep = check_line(&obs, (8.0, 2.5), (12.0, 2.5), 0.25);
        assert_eq!(rep.violations.len(), 1);
        let v = rep.violations[0];
        // The map ends at x = 10; the disk reaches it at x = 9.75 (s = 1.75) and stays out.
        assert!((v.s_from - 1.75).abs() <= DEFAULT_INTERVAL_TOLERANCE && v.s_from <= 1.75);
        assert!((v.s_to - 4.0).abs() < 1e-9);
        assert_eq!(obs.distance(Point2::new(11.0, 1.0)), 0.0);
        assert_eq!(obs.distance(Point2::new(f64::INFINITY, 1.0)), 0.0);
    }

    #[test]
    fn tiny_budget_is_not_certified() {
        let obs = Obstacles::new(&wall_map());
        // Clear by 0.3 m above the wall's top (y = 2) at x = 5.25, but the control points reach
        // down to y = 2.2, so the hull must be split to prove it.
        let b = CubicBezier::new(
            Point2::new(3.0, 2.6),
            Point2::new(4.5, 2.2),
            Point2::new(6.0, 2.2),
            Point2::new(7.5, 2.6),
        );
        let full = obs
            .check_bezier(&b, 0.25, &ClearanceOptions::default())
            .unwrap();
        assert!(full.certified, "{full:?}");
        assert!((full.min_distance - 0.3).abs() < 1e-3, "{full:?}");
        let tiny = obs
            .check_bezier(&b, 0.25, &ClearanceOptions::default().with_max_pieces(1))
            .unwrap();
        assert!(!tiny.certified && tiny.collision_free, "{tiny:?}");
        assert!(tiny.min_distance >= full.min_distance - 1e-3);
    }

    #[test]
    fn bad_inputs_are_errors_not_panics() {
        let obs = Obstacles::new(&wall_map());
        let s = line((1.0, 1.0), (2.0, 1.0));
        let o = ClearanceOptions::default();
        for r in [f64::NAN, f64::INFINITY, 0.0, -1.0] {
            assert!(obs.check_spline(&s, r, &o).is_err());
            assert!(
                obs.segment_clear(Point2::origin(), Point2::origin(), r)
                    .is_err()
            );
        }
        for bad in [
            o.with_interval_tolerance(0.0),
            o.with_distance_accuracy(f64::NAN),
            o.with_max_pieces(0),
        ] {
            assert!(obs.check_spline(&s, 0.2, &bad).is_err());
        }
        let nan = Point2::new(f64::NAN, 1.0);
        let b = CubicBezier::new(nan, nan, nan, nan);
        assert!(matches!(
            obs.check_bezier(&b, 0.2, &o),
            Err(Error::NonFinite { .. })
        ));
        let far = Point2::new(1e300, 1.0);
        let b = CubicBezier::new(Point2::origin(), far, far, Point2::origin());
        assert!(matches!(
            obs.check_bezier(&b, 0.2, &o),
            Err(Error::OutOfRange { .. })
        ));
        assert!(obs.distance(nan).is_nan());
        assert!(obs.segment_distance(nan, Point2::origin()).is_nan());
        assert!(obs.segment_clear(nan, Point2::origin(), 0.2).is_err());
        assert_eq!(obs.segment_distance(far, Point2::origin()), 0.0);
        // Far but allowed: the curve is mostly outside the map; the check finishes.
        let far = Point2::new(1e6, 1e6);
        let b = CubicBezier::new(Point2::new(1.0, 1.0), far, far, Point2::new(2.0, 1.0));
        let rep = obs.check_bezier(&b, 0.2, &o).unwrap();
        assert!(!rep.collision_free && rep.min_distance == 0.0);
    }
}
