//! Stage 5: arc length and the u ↔ s lookup table (eq. 15–16).
//!
//! The paper tabulates, per segment, pairs `(u, s)` of the Bezier parameter and the arc length
//! from the curve's start (eq. 15), and inverts `s → u` by searching the table and
//! interpolating (eq. 16). Here the table's nodes are chosen adaptively: each interval's
//! length is an 8-point Gauss–Legendre integral of `|B′(u)|`, split until the estimated error
//! meets the caller's accuracy (kurbo's `ParamCurveArclen` convention: every approximate
//! operation takes an explicit `accuracy`, in the curve's length unit). Inversion searches the
//! table and then refines the interpolated parameter with safeguarded Newton steps, so `locate`
//! is exact to the same accuracy rather than to the interpolation error.

use nalgebra::Vector2;

use super::bezier::CubicBezier;
use super::quadrature::{gauss_length, short_length_at};
use super::spline::Spline;
use crate::error::{Error, Result, finite};

/// The default accuracy (metres) of arc lengths: 1e-9 m, so the total length of any path
/// longer than a millimetre is good to 1e-6 relative with a wide margin.
pub const DEFAULT_ACCURACY: f64 = 1e-9;

/// The smallest accuracy accepted; finer requests are raised to this (double precision
/// cannot honour them on metre-scale curves anyway).
pub const MIN_ACCURACY: f64 = 1e-13;

/// Table intervals per segment before any adaptive splitting (the paper's uniform u-grid).
const MIN_INTERVALS: usize = 8;

/// Deepest adaptive split of one initial interval: bounds the table at
/// `MIN_INTERVALS · 2^MAX_DEPTH` entries per segment in the worst case (a cusp).
const MAX_DEPTH: u32 = 18;

/// The relative error estimate under which an interval is never split: a few ulps of its
/// length, the rounding of the 8-point sum itself.
const ROUNDING_FLOOR: f64 = 8.0 * f64::EPSILON;

/// Appends the adaptive subdivision of `[a, b]` to `out` as `(u_end, length)` pairs.
fn adapt(
    seg: &CubicBezier,
    a: f64,
    b: f64,
    whole: f64,
    tol: f64,
    depth: u32,
    out: &mut Vec<(f64, f64)>,
) {
    let m = 0.5 * (a + b);
    let (l, r) = (gauss_length(seg, a, m), gauss_length(seg, m, b));
    // An error estimate below the rounding of the interval's own length is noise: splitting
    // further cannot improve it. Without this floor a fine accuracy shared among many
    // segments (tol = accuracy / 8n) drove every interval to MAX_DEPTH (issue #7).
    let tol = tol.max(ROUNDING_FLOOR * whole.abs());
    if depth >= MAX_DEPTH || (l + r - whole).abs() <= tol {
        out.push((m, l));
        out.push((b, r));
    } else {
        adapt(seg, a, m, l, tol / 2.0, depth + 1, out);
        adapt(seg, m, b, r, tol / 2.0, depth + 1, out);
    }
}

fn clamp_accuracy(accuracy: f64) -> Result<f64> {
    finite("accuracy", accuracy)?;
    if accuracy <= 0.0 {
        return Err(Error::OutOfRange {
            name: "accuracy",
            value: accuracy,
            expected: "must be > 0",
        });
    }
    Ok(accuracy.max(MIN_ACCURACY))
}

/// The arc length of one segment, with an estimated absolute error ≤ `accuracy`.
///
/// # Errors
/// [`Error::NonFinite`] / [`Error::OutOfRange`] for an accuracy that is not a positive number.
pub fn segment_length(seg: &CubicBezier, accuracy: f64) -> Result<f64> {
    let accuracy = clamp_accuracy(accuracy)?;
    let mut total = 0.0;
    intervals(
        seg,
        accuracy / MIN_INTERVALS as f64,
        &mut Vec::new(),
        |_, l| {
            total += l;
        },
    );
    Ok(total)
}

/// The adaptive intervals of `seg` in order of u: `visit(u_end, length)` for each, the
/// [`MIN_INTERVALS`] initial ones split until each length is within `tol` (eq. 15).
/// `scratch` is reused storage.
fn intervals(
    seg: &CubicBezier,
    tol: f64,
    scratch: &mut Vec<(f64, f64)>,
    mut visit: impl FnMut(f64, f64),
) {
    for i in 0..MIN_INTERVALS {
        let (a, b) = (
            i as f64 / MIN_INTERVALS as f64,
            (i + 1) as f64 / MIN_INTERVALS as f64,
        );
        scratch.clear();
        adapt(seg, a, b, gauss_length(seg, a, b), tol, 0, scratch);
        for &(ue, l) in scratch.iter() {
            visit(ue, l);
        }
    }
}

/// The u ↔ s lookup table of a whole spline (eq. 15–16).
#[derive(Debug, Clone)]
pub struct ArcLengthTable {
    segments: Vec<CubicBezier>,
    /// `offsets[i]..offsets[i+1]` are segment i's entries; each starts at u = 0, ends at u = 1.
    offsets: Vec<usize>,
    u: Vec<f64>,
    /// Arc length from the curve's start.
    s: Vec<f64>,
    accuracy: f64,
}

impl ArcLengthTable {
    /// Builds the table of `spline` (eq. 15): per segment, nodes `u` with the arc length `s`
    /// from the curve's start, every interval's length estimated to within its share of
    /// `accuracy`, so every tabulated `s` (and the total length) is within about `accuracy`
    /// metres of the exact value.
    ///
    /// # Errors
    /// [`Error::NonFinite`] / [`Error::OutOfRange`] for an accuracy that is not a positive
    /// number. Accuracies below [`MIN_ACCURACY`] are raised to it.
    ///
    /// # Performance
    /// O(segments) for smooth curves: most segments need only the 8 initial intervals at the
    /// default accuracy; a cusp costs up to `8·2¹⁸` entries in that segment. No interval is
    /// split once its error estimate is below the rounding of its own length (8 ε relative),
    /// so a fine accuracy shared among many segments does not multiply the table (about 17
    /// entries per segment at 10⁵ segments and `MIN_ACCURACY`, release build: 0.2 s).
    pub fn new(spline: &Spline, accuracy: f64) -> Result<Self> {
        let accuracy = clamp_accuracy(accuracy)?;
        let n = spline.len();
        let tol = accuracy / (n * MIN_INTERVALS) as f64;
        let mut offsets = Vec::with_capacity(n + 1);
        let mut u = Vec::with_capacity(n * (MIN_INTERVALS + 1));
        let mut s = Vec::with_capacity(n * (MIN_INTERVALS + 1));
        let mut scratch = Vec::new();
        let mut total = 0.0;
        for seg in spline.segments() {
            offsets.push(u.len());
            u.push(0.0);
            s.push(total);
            intervals(seg, tol, &mut scratch, |ue, l| {
                total += l;
                u.push(ue);
                s.push(total);
            });
        }
        offsets.push(u.len());
        Ok(ArcLengthTable {
            segments: spline.segments().to_vec(),
            offsets,
            u,
            s,
            accuracy,
        })
    }

    /// The curve's total arc length.
    pub fn total_length(&self) -> f64 {
        self.s.last().copied().unwrap_or(0.0)
    }

    /// Number of `(u, s)` entries.
    pub fn entries(&self) -> usize {
        self.u.len()
    }

    /// Arc length from the curve's start to the start of segment `i` (`i = len` gives the
    /// total); `None` past that.
    pub fn segment_start(&self, i: usize) -> Option<f64> {
        if i == self.segments.len() {
            Some(self.total_length())
        } else {
            self.offsets.get(i).map(|&k| self.s[k])
        }
    }

    /// The arc length from the curve's start to parameter `u` of segment `seg` (eq. 15),
    /// `None` for a segment index out of range. `u` is clamped to [0, 1].
    pub fn length_at(&self, seg: usize, u: f64) -> Option<f64> {
        let b = self.segments.get(seg)?;
        let u = if u.is_nan() { 0.0 } else { u.clamp(0.0, 1.0) };
        let (lo, hi) = (self.offsets[seg], self.offsets[seg + 1]);
        let us = &self.u[lo..hi];
        let k = us.partition_point(|&x| x <= u).clamp(1, us.len() - 1) - 1;
        Some(self.s[lo + k] + gauss_length(b, us[k], u))
    }

    /// The point at arc length `s` from the curve's start, as `(segment, u)` (eq. 16): binary
    /// search of the table, a second-order Taylor step from the interval's entry (the linear
    /// interpolation in the interval where that step leaves it), then safeguarded Newton
    /// steps on `s(u) = s` until the residual is below a tenth of `accuracy` (measured, or
    /// bounded by the Taylor remainder ½ max|B″| Δu² of the last step). `s` is clamped to
    /// `[0, total_length]`; NaN counts as 0. For many arc lengths in increasing order,
    /// [`ArcLengthTable::walker`] gives the same points faster.
    pub fn locate(&self, s: f64) -> (usize, f64) {
        let s = self.clamp(s);
        let (seg, k) = self.search(s);
        match self.step_over_joint(seg, k) {
            Some((seg, k)) => (seg, self.walk(seg, s, Mark::entry(self, seg, k)).0),
            None => (seg, 1.0),
        }
    }

    /// A locator for arc lengths in increasing order: [`ArcLengthTable::locate`]'s answers
    /// (the same interval, a parameter as exact), found by walking the table forward instead
    /// of searching it, and measuring arc length from the latest point the walk measured
    /// rather than from the table entry (eq. 15–16). This is how a path is sampled every
    /// centimetre.
    pub fn walker(&self) -> ArcLengthWalker<'_> {
        ArcLengthWalker {
            table: self,
            seg: 0,
            k: 0,
            last: None,
            mark: None,
        }
    }

    /// The segment and entry index of the table interval holding the clamped `s`, by binary
    /// search: the last entry before the final one with s[k] ≤ s (the last entry of a segment
    /// and the first of the next share their s, so this searches the interior of the flat
    /// list).
    fn search(&self, s: f64) -> (usize, usize) {
        let k = self
            .s
            .partition_point(|&x| x <= s)
            .clamp(1, self.s.len() - 1)
            - 1;
        (self.offsets.partition_point(|&o| o <= k) - 1, k)
    }

    fn clamp(&self, s: f64) -> f64 {
        if s.is_nan() {
            0.0
        } else {
            s.clamp(0.0, self.total_length())
        }
    }

    /// Entry `k` of segment `seg` as the start of an interval: a segment's last entry (u = 1,
    /// where an arc length equal to a joint lands) steps into the next segment; `None` past
    /// the last segment's end.
    fn step_over_joint(&self, seg: usize, k: usize) -> Option<(usize, usize)> {
        if k + 1 == self.offsets[seg + 1] {
            (seg + 1 < self.segments.len()).then_some((seg + 1, k + 1))
        } else {
            Some((seg, k))
        }
    }

    /// The segments the table was built for.
    pub fn segments(&self) -> &[CubicBezier] {
        &self.segments
    }
}

/// B′ and B″ at a point of a segment.
pub(crate) type Derivatives = (Vector2<f64>, Vector2<f64>);

/// Locates arc lengths in increasing order along an [`ArcLengthTable`]; from
/// [`ArcLengthTable::walker`].
#[derive(Debug, Clone)]
pub struct ArcLengthWalker<'a> {
    table: &'a ArcLengthTable,
    /// The segment and table entry of the latest point's interval.
    seg: usize,
    k: usize,
    /// The latest arc length asked for (clamped).
    last: Option<f64>,
    /// The latest point of the walk whose arc length was measured, in interval `k`.
    mark: Option<Mark>,
}

/// A point of a walk with a known arc length: where the next measurement starts.
#[derive(Debug, Clone, Copy)]
struct Mark {
    /// The table interval (its first entry) the point lies in.
    k: usize,
    u: f64,
    /// The arc length from the curve's start to `u`: the table entry's plus the lengths
    /// measured since.
    s: f64,
    /// B′(u), B″(u), |B′(u)|.
    d1: Vector2<f64>,
    d2: Vector2<f64>,
    speed: f64,
    /// The error bound accumulated in `s` since the table entry by the short rules.
    err: f64,
    /// The interval's bound on |s″(u)| = |B′·B″|/|B′| ≤ |B″|: B″ is linear in u, so its
    /// largest norm on the interval is at an end.
    bend: f64,
    /// ½B‴ of the segment (B″ is linear: (B″(1) − B″(0))/2).
    c: Vector2<f64>,
}

impl Mark {
    /// Entry `k` of segment `seg`'s table, as the start of a walk through its interval.
    fn entry(t: &ArcLengthTable, seg: usize, k: usize) -> Mark {
        let b = &t.segments[seg];
        let u = t.u[k];
        let (d1, d2) = (b.deriv(u), b.deriv2(u));
        Mark {
            k,
            u,
            s: t.s[k],
            d1,
            d2,
            speed: d1.norm(),
            err: 0.0,
            bend: d2.norm().max(b.deriv2(t.u[k + 1]).norm()),
            c: (b.deriv2(1.0) - b.deriv2(0.0)) * 0.5,
        }
    }
}

impl Mark {
    /// B′ and B″ at parameter `mark.u + t`, from the mark's: B′ is quadratic and B″ linear,
    /// so B′(u + t) = B′ + (B″ + ½B‴ t) t and B″(u + t) = B″ + B‴ t (exact up to rounding).
    fn derivatives_at(&self, t: f64) -> Derivatives {
        let c = self.c;
        (self.d1 + (self.d2 + c * t) * t, self.d2 + c * (2.0 * t))
    }
}

impl ArcLengthWalker<'_> {
    /// The point at arc length `s`, as [`ArcLengthTable::locate`] finds it (the same interval
    /// of the table, and a parameter whose arc length is within the table's accuracy of `s`).
    ///
    /// # Performance
    /// O(1) table steps per call when consecutive calls are a few table intervals apart or
    /// less (as the plan's 1 cm samples are), a binary search otherwise or when `s` decreases.
    /// The Newton solve starts from u + δ/v − v′δ²/(2v³), the Taylor expansion of u(s) at the
    /// latest measured point (v = |B′(u)|, v′ = B′·B″/v, δ the arc-length step), and measures
    /// arc length from that point: over an interval that short a 4- or 5-point Gauss rule
    /// with a proven error bound usually replaces the 8-point rule over the interval from the
    /// table entry. The bounds of the short rules are summed per table interval and kept
    /// within half the residual tolerance, so the measured arc lengths stay as exact as
    /// `locate`'s.
    pub fn locate(&mut self, s: f64) -> (usize, f64) {
        let (seg, u, _) = self.locate_with_derivatives(s);
        (seg, u)
    }

    /// [`ArcLengthWalker::locate`], with B′ and B″ at the point where the walk has them (from
    /// the Taylor expansion of the point it measured, exact for the cubic up to rounding).
    pub(crate) fn locate_with_derivatives(&mut self, s: f64) -> (usize, f64, Option<Derivatives>) {
        let t = self.table;
        let s = t.clamp(s);
        let last = t.s.len() - 2;
        if self.last.is_some_and(|ps| s < ps) {
            // Backwards: start again from the search's interval.
            self.mark = None;
            (self.seg, self.k) = t.search(s);
        }
        self.last = Some(s);
        // The last entry k ≤ len − 2 with s[k] ≤ s, as locate's search finds it: a few steps
        // forward (the next point is usually in the same interval or the next), then the
        // search itself, so sparse queries cost what locate's do.
        let mut steps = 0;
        while self.k < last && t.s[self.k + 1] <= s {
            if steps == 4 {
                (self.seg, self.k) = t.search(s);
                break;
            }
            self.k += 1;
            steps += 1;
        }
        while t.offsets[self.seg + 1] <= self.k {
            self.seg += 1;
        }
        let Some((seg, k)) = t.step_over_joint(self.seg, self.k) else {
            return (self.seg, 1.0, None);
        };
        let mark = match self.mark {
            Some(m) if m.k == k => m,
            _ => Mark::entry(t, seg, k),
        };
        let (u, mark, derivatives) = t.walk(seg, s, mark);
        self.mark = Some(mark);
        (seg, u, derivatives)
    }
}

impl ArcLengthTable {
    /// Solves `s(u) = s` in interval `mark.k` of segment `seg` (eq. 16) by safeguarded Newton
    /// steps, measuring arc length from `mark` (a point of the interval with a known arc
    /// length) by [`short_length_at`]; returns the solution, the latest measured point and, where
    /// it has them, B′ and B″ at the solution.
    /// The first guess is the Taylor step from `mark`, or the interval's linear
    /// interpolation where that falls outside the interval.
    fn walk(&self, seg: usize, s: f64, mut mark: Mark) -> (f64, Mark, Option<Derivatives>) {
        let k = mark.k;
        let (u0, u1, s0, s1) = (self.u[k], self.u[k + 1], self.s[k], self.s[k + 1]);
        if s1 <= s0 || s <= s0 {
            return (u0, mark, None);
        }
        if s >= s1 {
            return (u1, mark, None);
        }
        let b = &self.segments[seg];
        let tol = self.accuracy * 0.1;
        // The short rules' bounds may use half the residual tolerance per table interval.
        let budget = 0.5 * tol;
        let (bend, c) = (mark.bend, mark.c);
        let (mut lo, mut hi) = (u0, u1);
        let v = mark.speed;
        let (step, curl) = ((s - mark.s) / v, mark.d1.dot(&mark.d2) / (v * v));
        // Near a cusp (v → 0) the expansion is useless: the linear interpolation of the
        // interval there, as locate does. NaN fails the tests.
        let mut u = mark.u + step - 0.5 * curl * step * step;
        if !((curl * step).abs() < 0.5 && u > u0 && u < u1) {
            u = u0 + (s - s0) / (s1 - s0) * (u1 - u0);
        }
        for _ in 0..20 {
            let h = 0.5 * (u - mark.u);
            let (d1m, d2m) = mark.derivatives_at(h);
            let (mut l, bound) = short_length_at(b, c, mark.u, u, d1m, d2m);
            let mut err = mark.err;
            match bound {
                Some(rel) if err + rel * l.abs() <= budget => err += rel * l.abs(),
                Some(_) => l = gauss_length(b, mark.u, u),
                None => {}
            }
            let (d1, d2) = mark.derivatives_at(2.0 * h);
            let speed = d1.norm();
            mark = Mark {
                u,
                s: mark.s + l,
                d1,
                d2,
                speed,
                err,
                ..mark
            };
            let f = mark.s - s;
            if f.abs() <= tol {
                return (u, mark, Some((mark.d1, mark.d2)));
            }
            if f > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
            let du = f / speed;
            let newton = u - du;
            if speed > 0.0 && newton > lo && newton < hi {
                // Taylor: the step leaves a residual of ½ s″(ξ) du², at most ½ |B″| du².
                if 0.5 * bend * du * du <= tol {
                    return (newton, mark, Some(mark.derivatives_at(-du)));
                }
                u = newton;
            } else {
                u = 0.5 * (lo + hi);
            }
            if hi - lo <= f64::EPSILON {
                break;
            }
        }
        (u, mark, None)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;

    /// The parabola y = x² for x ∈ [0, 1] as a cubic Bezier (degree-elevated quadratic
    /// with control points (0,0), (½,0), (1,1)), and its exact length.
    fn parabola() -> (CubicBezier, f64) {
        let q = [
            Point2::new(0.0, 0.0),
            Point2::new(0.5, 0.0),
            Point2::new(1.0, 1.0),
        ];
        let c1 = q[0] + (q[1] - q[0]) * (2.0 / 3.0);
        let c2 = q[2] + (q[1] - q[2]) * (2.0 / 3.0);
        let exact = 0.5 * 5f64.sqrt() + 0.25 * (2.0 + 5f64.sqrt()).ln();
        (CubicBezier::new(q[0], c1, c2, q[2]), exact)
    }

    #[test]
    fn parabola_length_for_every_accuracy() {
        let (b, exact) = parabola();
        for e in 0..=11 {
            let acc = 10f64.powi(-e);
            let l = segment_length(&b, acc).unwrap();
            assert!((l - exact).abs() <= acc, "accuracy {acc}: {l} vs {exact}");
        }
    }

    #[test]
    fn table_locates_its_own_lengths() {
        let (b, exact) = parabola();
        let (l, r) = b.split(0.4);
        let spline = Spline::from_segments(vec![l, r]).unwrap();
        let t = ArcLengthTable::new(&spline, 1e-10).unwrap();
        assert!((t.total_length() - exact).abs() < 1e-10);
        for i in 0..=50 {
            let s = exact * f64::from(i) / 50.0;
            let (seg, u) = t.locate(s);
            let back = t.length_at(seg, u).unwrap();
            assert!((back - s).abs() < 1e-10, "{s}: {back}");
        }
        assert_eq!(t.locate(-1.0), (0, 0.0));
        assert_eq!(t.locate(f64::NAN), (0, 0.0));
        assert_eq!(t.locate(1e9), (1, 1.0));
        assert!(ArcLengthTable::new(&spline, 0.0).is_err());
        assert!(ArcLengthTable::new(&spline, f64::NAN).is_err());
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]

        /// The walker finds locate's interval, and a point as exact, for arc lengths in
        /// increasing order: random steps (many per table interval, as the plan's 1 cm
        /// samples, where its short rules measure), repeats, every joint, the ends, past the
        /// end, and a step back; at accuracies from 10⁻⁶ to 10⁻¹².
        #[test]
        fn walker_agrees_with_locate(
            pts in proptest::collection::vec((-5.0..5.0f64, -5.0..5.0f64), 3..7),
            headings in (-3.0..3.0f64, -3.0..3.0f64),
            // Mostly short steps, some over several table intervals.
            steps in proptest::collection::vec(
                proptest::prop_oneof![
                    4 => 0.0..0.01f64, 4 => 0.0..0.3f64, 1 => 0.3..4.0f64
                ], 1..600),
            back in 0.0..1.0f64,
            digits in 6..=12i32,
        ) {
            let anchors: Vec<_> = pts.iter().map(|&(x, y)| Point2::new(x, y)).collect();
            let Ok(spline) = Spline::fit(&anchors, headings.0, headings.1) else { return Ok(()) };
            let accuracy = 10f64.powi(-digits);
            let t = ArcLengthTable::new(&spline, accuracy).unwrap();
            let total = t.total_length();
            let mut queries: Vec<f64> = steps
                .iter()
                .scan(0.0, |s, &d| { *s += d * total / 20.0; Some(*s) })
                .collect();
            queries.extend((0..=spline.len()).filter_map(|i| t.segment_start(i)));
            queries.sort_by(f64::total_cmp);
            queries.push(total);
            queries.push(total * 1.5);
            queries.push(total * back);
            queries.push(total);
            let mut w = t.walker();
            for &s in &queries {
                let (seg, u) = w.locate(s);
                let (want_seg, want_u) = t.locate(s);
                proptest::prop_assert_eq!(seg, want_seg, "s = {}", s);
                let sc = s.min(total);
                let back = t.length_at(seg, u).unwrap();
                proptest::prop_assert!((back - sc).abs() <= accuracy, "s = {}: {} at u = {} vs {}", s, back, u, want_u);
                let want = t.length_at(want_seg, want_u).unwrap();
                proptest::prop_assert!((want - sc).abs() <= accuracy, "locate, s = {}: {}", s, want);
            }
        }
    }

    #[test]
    fn cusp_is_bounded() {
        // A cubic with a cusp: B′ vanishes at u = ½.
        let b = CubicBezier::new(
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 1.0),
            Point2::new(0.0, 1.0),
            Point2::new(1.0, 0.0),
        );
        let spline = Spline::from_segments(vec![b]).unwrap();
        let t = ArcLengthTable::new(&spline, 1e-9).unwrap();
        assert!(t.entries() < 8 * (1 << MAX_DEPTH) + 1);
        let k = segment_length(&b, 1e-12).unwrap();
        assert!((t.total_length() - k).abs() < 1e-8);
    }
}
