//! Stage 4: the C² piecewise cubic Bezier curve (PCBC) through anchor points (eq. 6–14).
//!
//! Segment `v` is `(P_v, C1(v), C2(v), P_{v+1})`. Writing `D_v` for the derivative (with
//! respect to the local parameter `u`) at anchor `P_v`, the control points are
//! `C1(v) = P_v + D_v/3` and `C2(v) = P_{v+1} − D_{v+1}/3`, which makes the curve C¹
//! (eq. 10) by construction. Equal second derivatives at every inner joint (eq. 11) become
//! `D_{v−1} + 4 D_v + D_{v+1} = 3 (P_{v+1} − P_{v−1})`, and the heading conditions (eq. 12–14)
//! fix `D_0 = (cos ψs, sin ψs)·|P₁ − P₀|` and `D_n = (cos ψg, sin ψg)·|P_n − P_{n−1}|`.
//! That is a clamped cubic spline with unit knot spacing: one strictly diagonally dominant
//! tridiagonal system, solved in O(n) by the Thomas algorithm.

use nalgebra::{Point2, Vector2};

use super::bezier::CubicBezier;
use super::curvature::{CurvatureMax, SplineCurvatureMax};
use crate::error::{Error, Result, finite};

/// Anchors closer than this (in metres) count as the same point.
pub const DUPLICATE_TOLERANCE: f64 = 1e-9;

/// `points` without the ones within [`DUPLICATE_TOLERANCE`] of the point kept before them,
/// which [`Spline::fit`] would refuse as coinciding anchors; the first and the last point
/// are kept exactly (an interior point that coincides with the last goes instead).
pub(crate) fn distinct(points: &[Point2<f64>]) -> Vec<Point2<f64>> {
    let mut out: Vec<Point2<f64>> = Vec::with_capacity(points.len());
    for &p in points {
        match out.last() {
            Some(&q) if (p - q).norm() <= DUPLICATE_TOLERANCE => {}
            _ => out.push(p),
        }
    }
    let n = out.len();
    if let (true, Some(&last)) = (n > 1, points.last()) {
        out[n - 1] = last;
    }
    out
}

/// The largest number of anchors the fit accepts (10⁶): beyond any real path (800 km at the
/// paper's h = 0.8 m; every lattice path of a 4096² map at the paper's c = r), small enough
/// that a plan stays under about 1.2 GB and 13 s (release build; at the former 10⁷ it needed
/// some 12 GB, issue #7).
pub const MAX_ANCHORS: usize = 1_000_000;

/// The largest |coordinate| (m) of an anchor or control point: 10¹².
///
/// Far beyond any map (maps lie within 10⁹ m of the origin); it keeps every derivative of
/// the fitted curve finite (at 10²⁶⁰ the second derivative overflowed to ∞ while the control
/// points were finite) and is the bound the clearance check accepts.
pub const MAX_COORDINATE: f64 = 1e12;

/// A C² chain of cubic Bezier segments, end to end.
///
/// Serialised as the array of its segments; deserialised through
/// [`Spline::from_segments`], so a spline read from JSON keeps its invariants (at least one
/// finite segment, end to end) like one built in code.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "Vec<CubicBezier>", into = "Vec<CubicBezier>")
)]
pub struct Spline {
    segments: Vec<CubicBezier>,
}

impl Spline {
    /// Fits the C² PCBC through `anchors` with start heading `start_heading` and goal heading
    /// `goal_heading` (radians, from the x axis, counter-clockwise).
    ///
    /// The curve interpolates every anchor; first and second derivatives agree at every joint
    /// (eq. 10–11); the first control point leaves `P₀` along the start heading at distance
    /// `|P₁ − P₀|/3` and the last enters `P_n` along the goal heading at `|P_n − P_{n−1}|/3`
    /// (eq. 12–14). Two anchors give one segment.
    ///
    /// # Errors
    /// [`Error::BadAnchors`] for fewer than two anchors, more than [`MAX_ANCHORS`], or two
    /// consecutive anchors closer than [`DUPLICATE_TOLERANCE`]; [`Error::NonFinite`] for a NaN
    /// or infinite coordinate or heading; [`Error::OutOfRange`] for a coordinate beyond
    /// [`MAX_COORDINATE`].
    ///
    /// # Performance
    /// O(n) time: one pass to validate the anchors, one to solve and write each output
    /// segment once; allocates the output and one scratch buffer of at most 576 vectors
    /// (9 KiB).
    pub fn fit(anchors: &[Point2<f64>], start_heading: f64, goal_heading: f64) -> Result<Spline> {
        let mut spline = Spline {
            segments: Vec::new(),
        };
        spline.refit(anchors, start_heading, goal_heading)?;
        Ok(spline)
    }

    /// [`Spline::fit`] into this spline, reusing its storage: a re-plan loop that refits
    /// every cycle allocates nothing but the 9 KiB scratch once the storage has grown (a
    /// fresh output of 10⁶ segments is 64 MB of new pages, whose page faults cost as much as
    /// the fit itself).
    ///
    /// # Errors
    /// As [`Spline::fit`]; on error the spline is unchanged.
    ///
    /// # Performance
    /// As [`Spline::fit`], without the output allocation.
    pub fn refit(
        &mut self,
        anchors: &[Point2<f64>],
        start_heading: f64,
        goal_heading: f64,
    ) -> Result<()> {
        finite("start heading", start_heading)?;
        finite("goal heading", goal_heading)?;
        validate_anchors(anchors)?;
        let n = anchors.len() - 1;
        let p = anchors;
        // eq. 12–14: end derivatives from the headings, magnitude = chord (so |C − P| = chord/3).
        let d0 = heading_vector(start_heading) * (p[1] - p[0]).norm();
        let dn = heading_vector(goal_heading) * (p[n] - p[n - 1]).norm();

        // eq. 11 for v = 1 … m (m = n − 1): D_{v−1} + 4 D_v + D_{v+1} = 3 (P_{v+1} − P_{v−1}),
        // with the known D_n moved to the right-hand side r_v. The Thomas algorithm runs from
        // the end, so that the substitution runs forwards and writes each segment once, in
        // order: eliminating from the end gives D_v = f_v − e_v D_{v−1} with
        // e_v = 1/(4 − e_{v+1}), f_v = (r_v − f_{v+1}) e_v and e_{m+1} = f_{m+1} = 0, and the
        // substitution starts from the known D_0.
        // e_v depends only on the distance m − v from the end, and the iteration reaches its
        // fixed point 2 − √3 in double precision after 14 steps: a table of 16 holds them all.
        let mut e_table = [0.0_f64; 16];
        let mut e = 0.0;
        for t in &mut e_table {
            e = 1.0 / (4.0 - e);
            *t = e;
        }
        let m = n - 1;
        let e_at = |v: usize| e_table[(m - v).min(15)];
        // Blocked, in one pass over anchors and output: f_v is a sum of r_w (w ≥ v) with
        // weights of at most e^(w − v), e ≤ 2 − √3 < 0.268, so eliminating a block of BLOCK
        // unknowns from LOOKAHEAD past its end (or from the true end, if nearer), starting
        // from f = 0 there, changes f by at most 0.268⁶⁴ ≈ 3·10⁻³⁷ of the largest |f|: twenty
        // orders of magnitude below rounding. The f of one block (at most 9 KiB, so in L1)
        // are the only scratch; nothing but the anchors and the output touches memory.
        const BLOCK: usize = 512;
        const LOOKAHEAD: usize = 64;
        let mut f_block = vec![Vector2::zeros(); m.min(BLOCK + LOOKAHEAD)];
        let segments = &mut self.segments;
        segments.clear();
        segments.reserve(n);
        let mut prev = d0;
        // Block v ∈ [first, last]; the windows of anchors make every index provably in bounds.
        for first in (1..=n).step_by(BLOCK) {
            let last = (first + BLOCK - 1).min(n);
            let top = (last + LOOKAHEAD).min(m);
            // f_v for v = top down to first (none if the block is only v = n > m).
            let mut f = Vector2::zeros();
            if first <= top {
                let unknowns = (first..top + 1).zip(p[first - 1..top + 2].windows(3));
                for (slot, (v, w)) in f_block.iter_mut().zip(unknowns).rev() {
                    let mut rhs = (w[2] - w[0]) * 3.0;
                    if v == m {
                        rhs -= dn;
                    }
                    f = (rhs - f) * e_at(v);
                    *slot = f;
                }
            }
            // Forward substitution; segment v − 1 is complete once D_v is known (control
            // points from the derivatives, eq. 6–9 with C¹ continuity, eq. 10). The last
            // segment ends at the known D_n.
            let inner = (first..last.min(m) + 1).zip(p[first - 1..].windows(2));
            segments.extend(f_block.iter().zip(inner).map(|(fv, (v, w))| {
                let dv = fv - prev * e_at(v);
                let seg = segment(w[0], prev, w[1], dv);
                prev = dv;
                seg
            }));
            if last == n {
                segments.push(segment(p[n - 1], prev, p[n], dn));
            }
        }
        Ok(())
    }

    /// A spline from segments that already join end to end (no continuity is checked beyond
    /// that).
    ///
    /// # Errors
    /// [`Error::BadAnchors`] if `segments` is empty, a segment has a non-finite coordinate or
    /// one beyond [`MAX_COORDINATE`], or a segment does not start where the previous one ends.
    pub fn from_segments(segments: Vec<CubicBezier>) -> Result<Spline> {
        if segments.is_empty() {
            return Err(Error::BadAnchors {
                reason: "a spline needs at least one segment".into(),
            });
        }
        if !segments.iter().all(CubicBezier::is_finite) {
            return Err(Error::BadAnchors {
                reason: "a segment has a non-finite coordinate".into(),
            });
        }
        if segments
            .iter()
            .flat_map(|s| s.points)
            .any(|p| p.x.abs() > MAX_COORDINATE || p.y.abs() > MAX_COORDINATE)
        {
            return Err(Error::BadAnchors {
                reason: "a control point is farther than 1e12 m from the origin".into(),
            });
        }
        if let Some(i) = segments.windows(2).position(|w| w[0].end() != w[1].start()) {
            return Err(Error::BadAnchors {
                reason: format!("segment {} does not start where segment {i} ends", i + 1),
            });
        }
        Ok(Spline { segments })
    }

    /// The segments, in order.
    pub fn segments(&self) -> &[CubicBezier] {
        &self.segments
    }

    /// Number of segments (anchors − 1).
    pub fn len(&self) -> usize {
        self.segments.len()
    }

    /// Always false: a spline has at least one segment.
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// The anchors the curve interpolates: every segment's start, then the last end.
    pub fn anchors(&self) -> Vec<Point2<f64>> {
        let mut a: Vec<_> = self.segments.iter().map(CubicBezier::start).collect();
        a.extend(self.segments.last().map(CubicBezier::end));
        a
    }

    /// The curve's start point.
    pub fn start(&self) -> Point2<f64> {
        self.segments[0].start()
    }

    /// The curve's end point.
    pub fn end(&self) -> Point2<f64> {
        self.segments[self.segments.len() - 1].end()
    }

    /// The largest |κ| along the curve, in 1/m: [`Spline::max_abs_curvature_at`]'s value.
    pub fn max_abs_curvature(&self) -> f64 {
        self.max_abs_curvature_at().value
    }

    /// The largest |κ| along the curve (1/m) and where it is: the maximum over the segments of
    /// [`CubicBezier::max_abs_curvature`] (exact, never below the true maximum, ~10⁻¹⁵
    /// relative above it on ordinary segments; `+∞` at a cusp), the first segment on ties.
    ///
    /// # Performance
    /// O(n), allocation-free; about 0.1–1 µs per segment.
    pub fn max_abs_curvature_at(&self) -> SplineCurvatureMax {
        peak_of(self.segments.iter().map(CubicBezier::max_abs_curvature))
    }

    /// Every segment's [`CubicBezier::max_abs_curvature`], in order: what
    /// [`peak_of`] and the sampler read, computed once for both.
    pub(crate) fn segment_peaks(&self) -> Vec<CurvatureMax> {
        self.segments
            .iter()
            .map(CubicBezier::max_abs_curvature)
            .collect()
    }
}

/// The largest of the segments' `peaks` (in order) as [`Spline::max_abs_curvature_at`] gives
/// it: the first segment on ties, `+∞` ends the scan.
pub(crate) fn peak_of(peaks: impl IntoIterator<Item = CurvatureMax>) -> SplineCurvatureMax {
    let mut best = SplineCurvatureMax {
        value: 0.0,
        segment: 0,
        u: 0.0,
    };
    for (segment, m) in peaks.into_iter().enumerate() {
        if m.value > best.value {
            best = SplineCurvatureMax {
                value: m.value,
                segment,
                u: m.u,
            };
            if m.value == f64::INFINITY {
                break;
            }
        }
    }
    best
}

impl TryFrom<Vec<CubicBezier>> for Spline {
    type Error = Error;

    fn try_from(segments: Vec<CubicBezier>) -> Result<Self> {
        Spline::from_segments(segments)
    }
}

impl From<Spline> for Vec<CubicBezier> {
    fn from(spline: Spline) -> Self {
        spline.segments
    }
}

/// Segment `(P_v, P_v + D_v/3, P_{v+1} − D_{v+1}/3, P_{v+1})` (eq. 6–9 with eq. 10).
fn segment(p: Point2<f64>, dp: Vector2<f64>, q: Point2<f64>, dq: Vector2<f64>) -> CubicBezier {
    let seg = CubicBezier::new(p, p + dp / 3.0, q - dq / 3.0, q);
    // Cannot overflow in a fit: anchors are within MAX_COORDINATE, so every right-hand side
    // is below 10¹⁴ and, the system being diagonally dominant (4 > 1 + 1), so is every D.
    debug_assert!(seg.is_finite());
    seg
}

/// The unit vector at `angle` radians.
pub fn heading_vector(angle: f64) -> Vector2<f64> {
    Vector2::new(angle.cos(), angle.sin())
}

fn validate_anchors(anchors: &[Point2<f64>]) -> Result<()> {
    if anchors.len() < 2 {
        return Err(Error::BadAnchors {
            reason: format!("at least 2 anchors are needed, got {}", anchors.len()),
        });
    }
    if anchors.len() > MAX_ANCHORS {
        return Err(Error::BadAnchors {
            reason: format!(
                "{} anchors exceed the limit of {MAX_ANCHORS}",
                anchors.len()
            ),
        });
    }
    // The common case in one branch-free pass (false for NaN, ±∞, too far, or coincident);
    // only a rejected input is searched again for the first offending anchor.
    let in_range = |p: &Point2<f64>| p.x.abs() <= MAX_COORDINATE && p.y.abs() <= MAX_COORDINATE;
    let apart = |w: &[Point2<f64>]| (w[1] - w[0]).norm() > DUPLICATE_TOLERANCE;
    let all_fine = anchors.iter().fold(true, |ok, p| ok & in_range(p))
        && anchors.windows(2).fold(true, |ok, w| ok & apart(w));
    if all_fine {
        return Ok(());
    }
    for p in anchors {
        for (name, v) in [("anchor x", p.x), ("anchor y", p.y)] {
            finite(name, v)?;
            if v.abs() > MAX_COORDINATE {
                return Err(Error::OutOfRange {
                    name,
                    value: v,
                    expected: "must be at most 1e12 m in magnitude",
                });
            }
        }
    }
    match anchors.windows(2).position(|w| !apart(w)) {
        Some(i) => Err(Error::BadAnchors {
            reason: format!("anchors {i} and {} coincide", i + 1),
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pts(v: &[(f64, f64)]) -> Vec<Point2<f64>> {
        v.iter().map(|&(x, y)| Point2::new(x, y)).collect()
    }

    #[test]
    fn two_anchors_make_one_segment_with_chord_thirds() {
        let s = Spline::fit(&pts(&[(0.0, 0.0), (3.0, 0.0)]), 0.0, 0.0).unwrap();
        assert_eq!(s.len(), 1);
        let p = s.segments()[0].points;
        assert!((p[1] - Point2::new(1.0, 0.0)).norm() < 1e-15);
        assert!((p[2] - Point2::new(2.0, 0.0)).norm() < 1e-15);
        assert_eq!(s.max_abs_curvature(), 0.0);
    }

    #[test]
    fn collinear_equal_spacing_gives_straight_uniform_line() {
        // Anchors on a line at unit spacing with headings along it: D_v = (1, 0) everywhere.
        let a: Vec<_> = (0..6).map(|i| Point2::new(f64::from(i), 0.0)).collect();
        let s = Spline::fit(&a, 0.0, 0.0).unwrap();
        for seg in s.segments() {
            let d = seg.points[1] - seg.points[0];
            assert!((d - Vector2::new(1.0 / 3.0, 0.0)).norm() < 1e-14);
        }
        assert!(s.max_abs_curvature() < 1e-12);
    }

    #[test]
    fn errors_for_bad_anchors() {
        assert!(matches!(
            Spline::fit(&pts(&[(0.0, 0.0)]), 0.0, 0.0),
            Err(Error::BadAnchors { .. })
        ));
        assert!(matches!(
            Spline::fit(&pts(&[(0.0, 0.0), (1.0, 0.0), (1.0, 0.0)]), 0.0, 0.0),
            Err(Error::BadAnchors { .. })
        ));
        assert!(matches!(
            Spline::fit(&pts(&[(0.0, f64::NAN), (1.0, 0.0)]), 0.0, 0.0),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            Spline::fit(&pts(&[(0.0, 0.0), (1.0, 0.0)]), f64::INFINITY, 0.0),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            Spline::fit(
                &pts(&[(0.0, 0.0), (1e300, 1e300), (-1e300, 1e300)]),
                0.0,
                0.0
            ),
            Err(Error::OutOfRange { .. })
        ));
        // Found by fuzzing (fit target): finite control points, infinite second derivative.
        let big = pts(&[(-1.0e262, 3.0e261), (2.5e262, 0.0), (0.0, -2.5e262)]);
        assert!(matches!(
            Spline::fit(&big, 0.0, 1.0),
            Err(Error::OutOfRange { .. })
        ));
        let s = Spline::fit(&pts(&[(-1e12, 1e12), (1e12, -1e12), (0.0, 1e12)]), 0.0, 3.0);
        let s = s.unwrap();
        for seg in s.segments() {
            assert!(seg.deriv2(1.0).norm().is_finite());
        }
    }

    #[test]
    fn refit_equals_fit_and_keeps_the_curve_on_error() {
        let a = pts(&[(0.0, 0.0), (1.0, 0.5), (2.0, -0.3), (3.5, 0.2), (4.0, 1.0)]);
        let b = pts(&[(0.0, 0.0), (0.0, 2.0), (1.0, 3.0)]);
        let mut s = Spline::fit(&a, 0.4, -1.0).unwrap();
        // Shrinking and growing the storage give bit-identical curves.
        s.refit(&b, 1.0, 0.0).unwrap();
        assert_eq!(s, Spline::fit(&b, 1.0, 0.0).unwrap());
        s.refit(&a, 0.4, -1.0).unwrap();
        assert_eq!(s, Spline::fit(&a, 0.4, -1.0).unwrap());
        let before = s.clone();
        assert!(s.refit(&b[..1], 0.0, 0.0).is_err());
        assert!(s.refit(&b, f64::NAN, 0.0).is_err());
        assert_eq!(s, before);
    }

    #[test]
    fn max_curvature_is_at_least_every_dense_sample() {
        // A sharp turn: the max lies between samples; the exact value must be at least the
        // best of a very dense sampling, and within its resolution.
        let s = Spline::fit(&pts(&[(0.0, 0.0), (1.0, 0.0), (1.05, 0.9)]), 0.0, 1.5).unwrap();
        let k = s.max_abs_curvature();
        let dense = s
            .segments()
            .iter()
            .flat_map(|seg| (0..=100_000).map(move |i| seg.curvature(f64::from(i) / 1e5).abs()))
            .fold(0.0, f64::max);
        assert!(k >= dense, "{k} vs {dense}");
        assert!(k <= dense * (1.0 + 1e-6), "{k} vs {dense}");
        let at = s.max_abs_curvature_at();
        assert_eq!(at.value, k);
        let seg = &s.segments()[at.segment];
        assert!((seg.curvature(at.u).abs() - k).abs() <= 1e-12 * k);
    }

    /// A spline read from JSON goes through `from_segments`: `[]` (which deserialised into a
    /// spline whose `start()` panicked), segments that do not join, and far-away control
    /// points are errors.
    #[cfg(feature = "serde")]
    #[test]
    fn deserialising_goes_through_from_segments() {
        let s = Spline::fit(&pts(&[(0.0, 0.0), (1.0, 0.5), (2.0, 0.0)]), 0.0, 0.0).unwrap();
        let json = serde_json::to_string(&s).unwrap();
        assert!(json.starts_with("[[[0.0,0.0],"), "{json}");
        assert_eq!(serde_json::from_str::<Spline>(&json).unwrap(), s);
        for (bad, why) in [
            ("[]", "at least one segment"),
            (
                "[[[0,0],[1,0],[2,0],[3,0]],[[4,0],[5,0],[6,0],[7,0]]]",
                "does not start where",
            ),
            ("[[[0,0],[1,0],[2,0],[3e13,0]]]", "1e12 m"),
            ("[[[0,0],[1,0],[2,0]]]", "invalid length"),
            (r#"{"segments":[]}"#, "invalid type"),
        ] {
            let e = serde_json::from_str::<Spline>(bad).unwrap_err().to_string();
            assert!(e.contains(why), "{bad}: {e}");
        }
    }
}
