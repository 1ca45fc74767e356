//! Stage 5: arc length and the u ↔ s lookup table (eq. 15–16).
//!
//! The paper tabulates, per segment, pairs `(u, s)` of the Bezier parameter and the arc length
//! from the curve's start (eq. 15), and inverts `s → u` by searching the table and
//! interpolating (eq. 16). Here the table's nodes are chosen adaptively: each interval's
//! length is an 8-point Gauss–Legendre integral of `|B′(u)|`, kept where the rule's a-priori
//! bound meets the caller's accuracy and else split until the estimated error does (kurbo's
//! `ParamCurveArclen` convention: every approximate operation takes an explicit `accuracy`, in
//! the curve's length unit). Inversion searches the table and then refines the interpolated
//! parameter with safeguarded Newton steps, so `locate` is exact to the same accuracy rather
//! than to the interpolation error; increasing arc lengths are marched (the plan's samples).

use nalgebra::Vector2;

use super::bezier::CubicBezier;
use super::quadrature::{GAUSS8_REL_ERROR, gauss_length, gauss_length_is_proven, short_length_at};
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
    let c = (seg.deriv2(1.0) - seg.deriv2(0.0)) * 0.5;
    for i in 0..MIN_INTERVALS {
        let (a, b) = (
            i as f64 / MIN_INTERVALS as f64,
            (i + 1) as f64 / MIN_INTERVALS as f64,
        );
        let whole = gauss_length(seg, a, b);
        // Where the rule's a-priori bound already meets the tolerance, the interval is one
        // entry: no estimate by halves needed (most intervals of a smooth curve).
        if gauss_length_is_proven(seg, c, a, b)
            && GAUSS8_REL_ERROR * whole <= tol.max(ROUNDING_FLOOR * whole)
        {
            visit(b, whole);
            continue;
        }
        scratch.clear();
        adapt(seg, a, b, whole, tol, 0, scratch);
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
    /// O(segments) for smooth curves: at the default accuracy most segments need only the 8
    /// initial intervals, each one entry where the 8-point rule's a-priori bound proves its
    /// length (one Gauss evaluation; else two more estimate its error by halves); a cusp costs
    /// up to `8·2¹⁸` entries in that segment. No interval is split once its error estimate is
    /// below the rounding of its own length (8 ε relative), so a fine accuracy shared among
    /// many segments does not multiply the table (about 17 entries per segment at 10⁵
    /// segments and `MIN_ACCURACY`, release build: 0.1 s).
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
            Some((seg, k)) => {
                let interval = [self.u[k], self.u[k + 1], self.s[k], self.s[k + 1]];
                let mut m = Marcher::at(self, seg, interval[0], Some(interval[2]));
                (seg, m.solve_in(interval, s))
            }
            None => (seg, 1.0),
        }
    }

    /// A locator for arc lengths in increasing order: [`ArcLengthTable::locate`]'s answers
    /// (the same segment, a parameter as exact), found by marching along the curve from the
    /// latest point instead of searching the table (eq. 15–16). This is how a path is sampled
    /// every centimetre.
    pub fn walker(&self) -> ArcLengthWalker<'_> {
        ArcLengthWalker {
            marcher: Marcher::new(self),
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
    marcher: Marcher<'a>,
}

impl ArcLengthWalker<'_> {
    /// The point at arc length `s`, as [`ArcLengthTable::locate`] finds it (the same segment,
    /// and a parameter whose arc length is within the table's accuracy of `s`).
    ///
    /// # Performance
    /// O(1) per call when consecutive calls are close (as the plan's 1 cm samples are): the
    /// Newton solve starts from u + δ/v − v′δ²/(2v³), the Taylor expansion of u(s) at the
    /// latest measured point (v = |B′(u)|, v′ = B′·B″/v, δ the arc-length step), and measures
    /// arc length from that point by a 4- or 5-point Gauss rule with a proven error bound; the
    /// bounds are summed per segment and kept within half the residual tolerance, so the
    /// measured arc lengths stay as exact as `locate`'s. Far steps, steps back past the
    /// segment's start and near-cusps cost what `locate` costs.
    pub fn locate(&mut self, s: f64) -> (usize, f64) {
        let (seg, u, _) = self.marcher.locate(s);
        (seg, u)
    }
}

/// Locates arc lengths in increasing order segment by segment: the plan's samples and
/// [`ArcLengthWalker`] (eq. 16). Each point from the latest measured one by the Taylor step
/// of u(s), the arc length to it measured by a short Gauss rule with a proven error bound,
/// then one Newton step whose residual is bounded by its Taylor remainder. The arc length is
/// measured from the segment's start in the table, not from every table entry (an earlier
/// walker did: the entries between are not needed for 1 cm steps, and setting up each of
/// them cost more than the steps through it). Anything the short steps cannot do (a
/// near-cusp, a long step, a step back past the segment's start) falls back to
/// [`ArcLengthTable::locate`], and a step without a bound to the table's arc length there.
///
/// Each point's arc length is within a tenth of the table's accuracy of the asked one, as
/// measured from the segment's start: the short rules' bounds, summed over the segment, are
/// kept within half of that, and the Newton step's remainder within it.
#[derive(Debug, Clone)]
pub(crate) struct Marcher<'a> {
    table: &'a ArcLengthTable,
    seg: usize,
    /// The segment's B(u) = p₀ + p₁u + p₂u² + p₃u³ and B′(u) = a₀ + a₁u + a₂u² (so
    /// B″ = a₁ + 2a₂u and ½B‴ = a₂).
    p: [Vector2<f64>; 4],
    a: [Vector2<f64>; 3],
    /// The arc length at the segment's end.
    end: f64,
    /// The latest measured point: its parameter, arc length, B′, B″, |B′|.
    u: f64,
    s: f64,
    d1: Vector2<f64>,
    d2: Vector2<f64>,
    speed: f64,
    /// The error bound accumulated in `s` since the segment's start (or the latest table
    /// arc length) by the short rules.
    err: f64,
    tol: f64,
}

/// The most Taylor steps [`Marcher::locate`] takes towards one arc length before it asks the
/// table (one, and its Newton step, is the rule on a smooth curve).
const MARCH_STEPS: usize = 4;

impl<'a> Marcher<'a> {
    /// A marcher from the start of `table`'s curve.
    pub(crate) fn new(table: &'a ArcLengthTable) -> Self {
        Self::at(table, 0, 0.0, Some(0.0))
    }

    /// A marcher measuring from parameter `u` of segment `seg`, as [`Marcher::enter`].
    fn at(table: &'a ArcLengthTable, seg: usize, u: f64, s: Option<f64>) -> Self {
        let mut m = Marcher {
            table,
            seg: 0,
            p: [Vector2::zeros(); 4],
            a: [Vector2::zeros(); 3],
            end: 0.0,
            u: 0.0,
            s: 0.0,
            d1: Vector2::zeros(),
            d2: Vector2::zeros(),
            speed: 0.0,
            err: 0.0,
            tol: table.accuracy * 0.1,
        };
        m.enter(seg, u, s);
        m
    }

    /// Starts measuring in segment `seg` at parameter `u`, whose arc length is `s` (the
    /// table's segment start for u = 0), or the table's `length_at` where `s` is `None`.
    fn enter(&mut self, seg: usize, u: f64, s: Option<f64>) {
        let t = self.table;
        let [p0, p1, p2, p3] = t.segments[seg].points.map(|p| p.coords);
        let (e0, e1, e2) = (p1 - p0, p2 - p1, p3 - p2);
        self.a = [e0 * 3.0, (e1 - e0) * 6.0, (e0 - e1 * 2.0 + e2) * 3.0];
        let [a0, a1, a2] = self.a;
        self.p = [p0, a0, a1 * 0.5, a2 * (1.0 / 3.0)];
        self.seg = seg;
        self.end = t.segment_start(seg + 1).unwrap_or(t.total_length());
        self.u = u;
        self.s = s.unwrap_or_else(|| t.length_at(seg, u).unwrap_or(0.0));
        self.d1 = self.deriv(u);
        self.d2 = self.deriv2(u);
        self.speed = self.d1.norm();
        self.err = 0.0;
    }

    #[inline]
    fn deriv(&self, u: f64) -> Vector2<f64> {
        let [a0, a1, a2] = self.a;
        a0 + (a1 + a2 * u) * u
    }

    #[inline]
    fn deriv2(&self, u: f64) -> Vector2<f64> {
        let [_, a1, a2] = self.a;
        a1 + a2 * (2.0 * u)
    }

    /// The Taylor step of u(s) from the measured point towards arc length `s`:
    /// u + δ/v − v′δ²/(2v³) with v′ = B′·B″/v (eq. 16), and how far the expansion is
    /// stretched (v′δ/v², useless near 1/2, e.g. near a cusp where v → 0; NaN there).
    #[inline]
    fn taylor_step(&self, s: f64) -> (f64, f64) {
        let inv = 1.0 / self.speed;
        let (step, curl) = ((s - self.s) * inv, self.d1.dot(&self.d2) * inv * inv);
        (self.u + step - 0.5 * curl * step * step, curl * step)
    }

    /// Moves the measured point to `u`, adding the arc length to it (eq. 15) by the short
    /// rules, their bounds summed in `err` within half the tolerance. Past that budget, or
    /// where no short rule has a bound (a sharp bend near, or a long step), the arc length is
    /// the table's at `u` (`from_table`, the bounds starting again) or the 8-point rule's
    /// over the step.
    #[inline]
    fn measure_to(&mut self, u: f64, from_table: bool) {
        let b = &self.table.segments[self.seg];
        let m = 0.5 * (self.u + u);
        let (l, bound) = short_length_at(b, self.a[2], self.u, u, self.deriv(m), self.deriv2(m));
        match bound {
            Some(rel) if self.err + rel * l.abs() <= 0.5 * self.tol => {
                self.err += rel * l.abs();
                self.s += l;
            }
            _ if from_table => {
                self.s = self.table.length_at(self.seg, u).unwrap_or(self.s + l);
                self.err = 0.0;
            }
            Some(_) => self.s += gauss_length(b, self.u, u),
            None => self.s += l,
        }
        self.u = u;
        self.d1 = self.deriv(u);
        self.d2 = self.deriv2(u);
        self.speed = self.d1.norm();
    }

    /// The point B(u) of the current segment (power form: within rounding of the Bernstein
    /// form of [`CubicBezier::eval`]).
    #[inline]
    pub(crate) fn point(&self, u: f64) -> Vector2<f64> {
        let [p0, p1, p2, p3] = self.p;
        p0 + (p1 + (p2 + p3 * u) * u) * u
    }

    /// The point at arc length `s` (clamped to the curve), with B′ and B″ there: as
    /// [`ArcLengthTable::locate`] finds it, to the same accuracy. Arc lengths are expected in
    /// increasing order; one below the current segment's start asks the table.
    #[inline]
    pub(crate) fn locate(&mut self, s: f64) -> (usize, f64, Derivatives) {
        let t = self.table;
        let s = t.clamp(s);
        let last = t.segments.len() - 1;
        if s < t.s[t.offsets[self.seg]] {
            return self.ask_table(s);
        }
        while self.seg < last && s >= self.end {
            self.enter(self.seg + 1, 0.0, Some(self.end));
        }
        let tol = self.tol;
        if s >= self.end - tol {
            return (self.seg, 1.0, (self.deriv(1.0), self.deriv2(1.0)));
        }
        for _ in 0..MARCH_STEPS {
            if (self.s - s).abs() <= tol {
                return (self.seg, self.u, (self.d1, self.d2));
            }
            let (u, stretch) = self.taylor_step(s);
            // (NaN fails the test.)
            if !(stretch.abs() < 0.5 && (0.0..=1.0).contains(&u)) {
                break;
            }
            self.measure_to(u, true);
            let f = self.s - s;
            if f.abs() <= tol {
                return (self.seg, u, (self.d1, self.d2));
            }
            // Newton: the step leaves a residual of ½ s″(ξ) du², |s″| ≤ |B″|, and B″ is
            // linear, so its largest norm between u and the step's end is at one of them
            // (compared squared: ½ |B″| du² ≤ tol ⟺ |B″|² du⁴ ≤ 4 tol²).
            let du = f / self.speed;
            let newton = u - du;
            if self.speed > 0.0 && (0.0..=1.0).contains(&newton) {
                let d2 = self.deriv2(newton);
                let bend = self.d2.norm_squared().max(d2.norm_squared());
                let du2 = du * du;
                if bend * du2 * du2 <= 4.0 * tol * tol {
                    return (self.seg, newton, (self.deriv(newton), d2));
                }
            }
        }
        self.ask_table(s)
    }

    /// Solves `s(u) = s` in the table interval `[u0, u1, s0, s1]` (its parameters and arc
    /// lengths) of the current segment, from the measured point (inside it) by safeguarded
    /// Newton steps (eq. 16): the Taylor step first, or the interval's linear interpolation
    /// where that falls outside it; each step's arc length by the short rules' bounded sums
    /// (the 8-point rule on the interval where a bound fails), bisection where Newton leaves
    /// the bracket. An arc length within the tolerance of an entry is the entry (Newton's
    /// steps from inside can overshoot it by rounding, and bisecting towards it took more
    /// than the 20 steps).
    fn solve_in(&mut self, [u0, u1, s0, s1]: [f64; 4], s: f64) -> f64 {
        let tol = self.tol;
        if s1 <= s0 || s <= s0 + tol {
            return u0;
        }
        if s >= s1 - tol {
            return u1;
        }
        // |s″(u)| = |B′·B″|/|B′| ≤ |B″|, largest at an end of the interval (B″ is linear).
        let bend = self.deriv2(u0).norm().max(self.deriv2(u1).norm());
        let (mut lo, mut hi) = (u0, u1);
        // (NaN fails the test.)
        let (mut u, stretch) = self.taylor_step(s);
        if !(stretch.abs() < 0.5 && u > u0 && u < u1) {
            u = u0 + (s - s0) / (s1 - s0) * (u1 - u0);
        }
        for _ in 0..20 {
            self.measure_to(u, false);
            let f = self.s - s;
            if f.abs() <= tol {
                return u;
            }
            if f > 0.0 {
                hi = u;
            } else {
                lo = u;
            }
            let du = f / self.speed;
            let newton = u - du;
            if self.speed > 0.0 && newton > lo && newton < hi {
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

    /// The table's answer for `s`, and the march goes on from there.
    fn ask_table(&mut self, s: f64) -> (usize, f64, Derivatives) {
        let (seg, u) = self.table.locate(s);
        self.enter(seg, u, None);
        (seg, u, (self.d1, self.d2))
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

        /// The walker finds locate's interval, and the walker and the marcher a point as exact
        /// (oracle: the table's `length_at` within the accuracy; the marcher with B′ and B″ of
        /// the segment there), for arc lengths in increasing order: random steps (many per
        /// table interval, as the plan's 1 cm samples, where the short rules measure),
        /// repeats, every joint and a hair before it, the ends, past the end, and a step back;
        /// at accuracies from 10⁻⁶ to 10⁻¹², near-cusps among the curves.
        #[test]
        fn walker_and_marcher_agree_with_locate(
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
            for i in 0..=spline.len() {
                let joint = t.segment_start(i).unwrap();
                queries.extend([joint, joint.next_down(), joint - accuracy * 0.05]);
            }
            queries.sort_by(f64::total_cmp);
            queries.extend([total, total * 1.5, total * back, total]);
            let (mut w, mut m) = (t.walker(), Marcher::new(&t));
            for &s in &queries {
                let sc = s.clamp(0.0, total);
                let (want_seg, want_u) = t.locate(s);
                let want = t.length_at(want_seg, want_u).unwrap();
                proptest::prop_assert!((want - sc).abs() <= accuracy, "locate, s = {}: {}", s, want);
                let (seg, u) = w.locate(s);
                proptest::prop_assert_eq!(seg, want_seg, "s = {}", s);
                let got = t.length_at(seg, u).unwrap();
                proptest::prop_assert!((got - sc).abs() <= accuracy, "walker, s = {}: {} at u = {} vs {}", s, got, u, want_u);
                let (seg, u, (d1, d2)) = m.locate(s);
                let b = &spline.segments()[seg];
                let got = t.length_at(seg, u).unwrap();
                proptest::prop_assert!((got - sc).abs() <= accuracy, "marcher, s = {}: {} at u = {}", s, got, u);
                for (x, y) in [(d1, b.deriv(u)), (d2, b.deriv2(u))] {
                    proptest::prop_assert!((x - y).norm() <= 1e-12 * (1.0 + y.norm()), "s = {}: {} vs {}", s, x, y);
                }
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
