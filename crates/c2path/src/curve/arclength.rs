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

use super::bezier::CubicBezier;
use super::quadrature::gauss_length;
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
    /// search of the table, linear interpolation in the interval, then safeguarded Newton
    /// steps on `s(u) = s` until the residual is below a tenth of `accuracy` (measured, or
    /// bounded by the Taylor remainder ½ max|B″| Δu² of the last step). `s` is clamped to
    /// `[0, total_length]`; NaN counts as 0. For many arc lengths in increasing order,
    /// [`ArcLengthTable::walker`] gives the same points faster.
    pub fn locate(&self, s: f64) -> (usize, f64) {
        let s = self.clamp(s);
        let (seg, k) = self.search(s);
        match self.step_over_joint(seg, k) {
            Some((seg, k)) => (seg, self.solve(seg, k, s, None)),
            None => (seg, 1.0),
        }
    }

    /// A locator for arc lengths in increasing order: [`ArcLengthTable::locate`]'s answers,
    /// found by walking the table forward instead of searching it, with each Newton solve
    /// started from a second-order Taylor step from the previous point (eq. 16). This is how
    /// a path is sampled every centimetre.
    pub fn walker(&self) -> ArcLengthWalker<'_> {
        ArcLengthWalker {
            table: self,
            seg: 0,
            k: 0,
            prev: None,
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

    /// Solves `s(u) = s` in interval `k` of segment `seg` (eq. 16) by safeguarded Newton steps
    /// from `guess` when it lies inside the interval, else from the linear interpolation.
    fn solve(&self, seg: usize, k: usize, s: f64, guess: Option<f64>) -> f64 {
        let (u0, u1, s0, s1) = (self.u[k], self.u[k + 1], self.s[k], self.s[k + 1]);
        if s1 <= s0 || s <= s0 {
            return u0;
        }
        if s >= s1 {
            return u1;
        }
        let b = &self.segments[seg];
        let tol = self.accuracy * 0.1;
        // |s″(u)| = |B′·B″|/|B′| ≤ |B″|, and B″ is linear in u: its largest norm on the
        // interval is at an end.
        let bend = b.deriv2(u0).norm().max(b.deriv2(u1).norm());
        let (mut lo, mut hi) = (u0, u1);
        let mut u = match guess {
            Some(g) if g > u0 && g < u1 => g,
            _ => u0 + (s - s0) / (s1 - s0) * (u1 - u0),
        };
        for _ in 0..20 {
            let f = s0 + gauss_length(b, u0, u) - s;
            if f.abs() <= tol {
                break;
            }
            if f > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
            let speed = b.deriv(u).norm();
            let du = f / speed;
            let newton = u - du;
            if speed > 0.0 && newton > lo && newton < hi {
                // Taylor: the step leaves a residual of ½ s″(ξ) du², at most ½ |B″| du².
                if 0.5 * bend * du * du <= tol {
                    return newton;
                }
                u = newton;
            } else {
                u = 0.5 * (lo + hi);
            }
            if hi - lo <= f64::EPSILON {
                break;
            }
        }
        u
    }

    /// The segments the table was built for.
    pub fn segments(&self) -> &[CubicBezier] {
        &self.segments
    }
}

/// Locates arc lengths in increasing order along an [`ArcLengthTable`]; from
/// [`ArcLengthTable::walker`].
#[derive(Debug, Clone)]
pub struct ArcLengthWalker<'a> {
    table: &'a ArcLengthTable,
    /// The segment and table entry of the latest point's interval.
    seg: usize,
    k: usize,
    /// The latest point: segment, parameter and arc length.
    prev: Option<(usize, f64, f64)>,
}

impl ArcLengthWalker<'_> {
    /// The point at arc length `s`, as [`ArcLengthTable::locate`] finds it (the same interval
    /// of the table, and a parameter whose arc length is within the table's accuracy of `s`).
    ///
    /// # Performance
    /// O(1) table steps per call when consecutive calls are a few table intervals apart or
    /// less (as the plan's 1 cm samples are), a binary search otherwise or when `s` decreases;
    /// and usually one Newton step fewer than `locate`: the solve starts from
    /// u + δ/v − v′δ²/(2v³), the Taylor expansion of u(s) at the previous point
    /// (v = |B′(u)|, v′ = B′·B″/v, δ the arc-length step).
    pub fn locate(&mut self, s: f64) -> (usize, f64) {
        let t = self.table;
        let s = t.clamp(s);
        let last = t.s.len() - 2;
        if self.prev.is_some_and(|(_, _, ps)| s < ps) {
            // Backwards: start again from the search's interval.
            self.prev = None;
            (self.seg, self.k) = t.search(s);
        }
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
            self.prev = Some((self.seg, 1.0, s));
            return (self.seg, 1.0);
        };
        let guess = self.prev.and_then(|(ps, pu, pa)| {
            if ps != seg {
                return None;
            }
            let b = &t.segments[seg];
            let (d1, d2) = (b.deriv(pu), b.deriv2(pu));
            let v = d1.norm();
            let (step, bend) = ((s - pa) / v, d1.dot(&d2) / (v * v));
            // Near a cusp (v → 0) the expansion is useless and Newton converges slowly from
            // it: take the linear interpolation there, as locate does. NaN fails the test.
            ((bend * step).abs() < 0.5).then_some(pu + step - 0.5 * bend * step * step)
        });
        let u = t.solve(seg, k, s, guess);
        self.prev = Some((seg, u, s));
        (seg, u)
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
        /// increasing order: random steps, repeats, every joint, the ends, past the end, and
        /// a step back.
        #[test]
        fn walker_agrees_with_locate(
            pts in proptest::collection::vec((-5.0..5.0f64, -5.0..5.0f64), 3..7),
            headings in (-3.0..3.0f64, -3.0..3.0f64),
            // Mostly short steps, some over several table intervals.
            steps in proptest::collection::vec(
                proptest::prop_oneof![4 => 0.0..0.3f64, 1 => 0.3..4.0f64], 1..200),
            back in 0.0..1.0f64,
        ) {
            let anchors: Vec<_> = pts.iter().map(|&(x, y)| Point2::new(x, y)).collect();
            let Ok(spline) = Spline::fit(&anchors, headings.0, headings.1) else { return Ok(()) };
            let t = ArcLengthTable::new(&spline, 1e-9).unwrap();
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
                proptest::prop_assert!((back - sc).abs() <= 1e-9, "s = {}: {} at u = {} vs {}", s, back, u, want_u);
                let want = t.length_at(want_seg, want_u).unwrap();
                proptest::prop_assert!((want - sc).abs() <= 1e-9, "locate, s = {}: {}", s, want);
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
