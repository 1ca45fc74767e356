//! Points of a curve at equal arc-length steps: what controllers, charts and metrics read.

use nalgebra::Vector2;

use super::arclength::{ArcLengthTable, Marcher};
use super::bezier::curvature_of;
use super::curvature::CurvatureMax;
use super::quadrature::gauss3_length;
use super::spline::Spline;
use crate::error::{Error, Result, finite, positive};

/// The most samples a plan may ask for (`length / sample_step`): 10⁶, a 10 km path at 1 cm.
///
/// A plan costs a few hundred bytes per sample (samples, speed profile, JSON or typed arrays
/// downstream): at the former 10⁷ one CLI run took 52 s and 6.2 GB (issue #7); at 10⁶ the
/// worst case is about 3 s and 0.6 GB (release build).
pub const MAX_SAMPLES: usize = 1_000_000;

/// One point of the sampled path.
///
/// Serialised as the array `[s, x, y, heading, curvature]`, the CLI's JSON layout.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(from = "[f64; 5]", into = "[f64; 5]"))]
pub struct Sample {
    /// Arc length from the start (m).
    pub s: f64,
    /// Position x (m).
    pub x: f64,
    /// Position y (m).
    pub y: f64,
    /// Tangent heading (rad).
    pub heading: f64,
    /// Signed curvature (1/m, left turns positive).
    pub curvature: f64,
}

impl From<[f64; 5]> for Sample {
    fn from([s, x, y, heading, curvature]: [f64; 5]) -> Self {
        Sample {
            s,
            x,
            y,
            heading,
            curvature,
        }
    }
}

impl From<Sample> for [f64; 5] {
    fn from(p: Sample) -> Self {
        [p.s, p.x, p.y, p.heading, p.curvature]
    }
}

/// The most the tangent may turn between two samples (rad) where [`sample`] adds samples
/// between the regular ones: 0.1 rad, so a curvature spike is seen by the measures that read
/// the samples (the speed profile, the charts) instead of falling between two of them.
pub const MAX_SAMPLE_TURN: f64 = 0.1;

/// The most samples [`sample`] adds inside one segment (a near-cusp turns through about π
/// within micrometres: it gets this many, and one at its exact peak).
const MAX_EXTRA_PER_SEGMENT: usize = 64;

/// Samples `spline` every `step` of arc length, plus its end point, plus — in every segment
/// whose largest |κ| (exact, [`CubicBezier::max_abs_curvature`]) would let the tangent turn
/// by more than [`MAX_SAMPLE_TURN`] within one step — samples every `MAX_SAMPLE_TURN / κ`
/// through that segment (at most 64 of them, spread evenly over it) and one at the segment's
/// exact maximum of |κ|. Arc lengths increase strictly.
///
/// # Errors
/// [`Error::NonFinite`] / [`Error::OutOfRange`] for a step that is not a positive number;
/// [`Error::OutOfRange`] if that makes more than [`MAX_SAMPLES`] samples.
///
/// [`CubicBezier::max_abs_curvature`]: crate::CubicBezier::max_abs_curvature
pub fn sample(spline: &Spline, table: &ArcLengthTable, step: f64) -> Result<Vec<Sample>> {
    sample_with_peaks(spline, table, step, &spline.segment_peaks())
}

/// [`sample`] with the segments' largest |κ| already known (`peaks[i]` is segment i's
/// [`CubicBezier::max_abs_curvature`](crate::CubicBezier::max_abs_curvature)): the planner
/// reports the curve's maximum from the same values.
pub(crate) fn sample_with_peaks(
    spline: &Spline,
    table: &ArcLengthTable,
    step: f64,
    peaks: &[CurvatureMax],
) -> Result<Vec<Sample>> {
    positive("sample step", step)?;
    let total = table.total_length();
    let n = (total / step).floor();
    if n >= MAX_SAMPLES as f64 {
        return Err(Error::OutOfRange {
            name: "sample step",
            value: step,
            expected: "too small for the path length (more than 10⁶ samples): set a larger one, or leave it unset for the default",
        });
    }
    let n = n as usize;
    let mut extra: Vec<(f64, usize, f64)> = Vec::new();
    for (seg, &peak) in peaks.iter().enumerate() {
        // (A NaN or infinite peak counts as sharp.)
        if peak.value * step <= MAX_SAMPLE_TURN {
            continue;
        }
        let (Some(s0), Some(s1)) = (table.segment_start(seg), table.segment_start(seg + 1)) else {
            continue;
        };
        let count = ((s1 - s0) * peak.value / MAX_SAMPLE_TURN)
            .min(MAX_EXTRA_PER_SEGMENT as f64)
            .ceil() as usize;
        if count + extra.len() + n >= MAX_SAMPLES {
            break;
        }
        extra.extend((1..count).map(|k| (s0 + (s1 - s0) * k as f64 / count as f64, seg, f64::NAN)));
        if let Some(sp) = table.length_at(seg, peak.u) {
            extra.push((sp, seg, peak.u));
        }
    }
    extra.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = Vec::with_capacity(n + 2);
    let mut marcher = Marcher::new(table);
    let mut headings = Headings::default();
    // Every point in increasing arc length through one marcher: the regular ones, and the
    // extra ones without a known parameter between them.
    let mut at = |s: f64, seg: usize, u: f64| {
        if u.is_nan() {
            let (_, u, (d1, d2)) = marcher.locate(s);
            sample_of(s, marcher.point(u), d1, d2, &mut headings)
        } else {
            point(spline, s, seg, u, &mut headings)
        }
    };
    let mut extra = extra.into_iter().peekable();
    for i in 0..=n {
        let s = i as f64 * step;
        while let Some(&(se, seg, u)) = extra.peek() {
            if se >= s {
                break;
            }
            extra.next();
            if out.last().is_some_and(|p: &Sample| se <= p.s + 1e-12) {
                continue;
            }
            out.push(at(se, seg, u));
        }
        if out.last().is_some_and(|p| s <= p.s + 1e-12) {
            continue;
        }
        out.push(at(s, 0, f64::NAN));
    }
    for (se, seg, u) in extra {
        if se < total - 1e-9 && out.last().is_none_or(|p| se > p.s + 1e-12) {
            out.push(at(se, seg, u));
        }
    }
    if total - out.last().map_or(0.0, |p| p.s) > 1e-9 {
        out.push(at(total, spline.len() - 1, 1.0));
    }
    Ok(out)
}

/// Samples of `spline` from its start while their arc length is at most `upto`, about every
/// `step` (`lengths[i]` is segment i's length): each segment at equal parameter steps of
/// about `step` of arc length — more where its largest |κ| (exact) would turn the tangent by
/// more than [`MAX_SAMPLE_TURN`] within one (at most 64 a segment) — and at that maximum,
/// the arc lengths summed over the steps by the 3-point Gauss rule (exact for a straight
/// segment; on the test's random curves, near-cusps included, each point lies within
/// 3 · 10⁻⁷ of the curve's length of the curve's point at its arc length).
///
/// For decisions that compare the times of speed profiles over a stretch (the end turns):
/// [`sample`] places the plan's samples at exact equal steps, solving for each parameter,
/// which costs several times more.
pub(crate) fn quick_samples(spline: &Spline, lengths: &[f64], upto: f64, step: f64) -> Vec<Sample> {
    let mut out = Vec::new();
    let mut headings = Headings::default();
    let mut s = 0.0;
    for (seg, (b, &len)) in spline.segments().iter().zip(lengths).enumerate() {
        let peak = b.max_abs_curvature();
        let regular = (len / step).ceil();
        let turns = (len * peak.value / MAX_SAMPLE_TURN).min(MAX_EXTRA_PER_SEGMENT as f64);
        // (NaN and infinite counts: one step, and the peak.)
        let n = regular.max(turns).clamp(1.0, MAX_SAMPLES as f64) as usize;
        if seg == 0 {
            out.push(point(spline, 0.0, 0, 0.0, &mut headings));
        }
        let mut from = 0.0;
        let mut stops = (1..=n).map(|j| j as f64 / n as f64).peekable();
        let mut peak_u = (peak.u > 0.0 && peak.u < 1.0).then_some(peak.u);
        while let Some(&grid_u) = stops.peek() {
            let u = match peak_u {
                Some(pu) if pu < grid_u => {
                    peak_u = None;
                    pu
                }
                _ => {
                    stops.next();
                    grid_u
                }
            };
            if u <= from {
                continue;
            }
            s += gauss3_length(b, from, u);
            if s > upto {
                return out;
            }
            out.push(point(spline, s, seg, u, &mut headings));
            from = u;
        }
    }
    out
}

/// The sample of `spline` at parameter `u` of segment `seg`, labelled with arc length `s`;
/// its heading from `headings` (the previous sample's, for a sequence).
#[inline]
fn point(spline: &Spline, s: f64, seg: usize, u: f64, headings: &mut Headings) -> Sample {
    let b = &spline.segments()[seg];
    sample_of(s, b.eval(u).coords, b.deriv(u), b.deriv2(u), headings)
}

/// The sample at arc length `s` of the point `p` where the curve has derivatives B′ = `d1`,
/// B″ = `d2`; its heading from `headings`.
#[inline]
fn sample_of(
    s: f64,
    p: Vector2<f64>,
    d1: Vector2<f64>,
    d2: Vector2<f64>,
    headings: &mut Headings,
) -> Sample {
    Sample {
        s,
        x: p.x,
        y: p.y,
        heading: headings.next(d1),
        curvature: curvature_of(d1, d2),
    }
}

/// The most consecutive headings [`Headings`] adds up before it takes atan2 again: the sum's
/// rounding (half an ulp of π per step) stays below 64 · 2.3e-16 = 1.5e-14 rad.
const HEADING_RUN: u32 = 64;

/// The largest |tan Δψ| between consecutive tangents that [`Headings`] adds up: 0.05, where
/// the series of atan, cut after x¹¹/11, is off by less than x¹³/13 = 1e-18.
const HEADING_STEP: f64 = 0.05;

/// Headings `atan2(y′, x′)` of a sequence of tangents B′, each within ~1e-14 rad of atan2:
/// the previous heading plus the turn atan(cross/dot) between the two tangents where that
/// turn is small (the series of atan, no atan2), else atan2 itself, and atan2 again at least
/// every [`HEADING_RUN`] headings and within 1e-9 rad of ±π (so the sum never lands on the
/// other side of the cut).
#[derive(Default)]
struct Headings {
    /// The previous tangent and its heading.
    prev: Option<(Vector2<f64>, f64)>,
    /// How many headings were added up since the last atan2.
    run: u32,
}

impl Headings {
    #[inline]
    fn next(&mut self, d1: Vector2<f64>) -> f64 {
        use std::f64::consts::PI;
        if let Some((p, h)) = self.prev
            && self.run < HEADING_RUN
        {
            let (cross, dot) = (p.perp(&d1), p.dot(&d1));
            let x = cross / dot;
            // (NaN at a cusp fails the test.)
            if dot > 0.0 && x.abs() <= HEADING_STEP {
                // atan x = x − x³/3 + x⁵/5 − … − x¹¹/11, in Horner form in x².
                let x2 = x * x;
                let turn = x
                    * (1.0
                        - x2 * (1.0 / 3.0
                            - x2 * (1.0 / 5.0
                                - x2 * (1.0 / 7.0 - x2 * (1.0 / 9.0 - x2 * (1.0 / 11.0))))));
                let h = h + turn;
                if h.abs() < PI - 1e-9 {
                    self.prev = Some((d1, h));
                    self.run += 1;
                    return h;
                }
            }
        }
        let h = d1.y.atan2(d1.x);
        self.prev = Some((d1, h));
        self.run = 0;
        h
    }
}

/// The point of `spline` at arc length `s` from its start (eq. 16, through
/// [`ArcLengthTable::locate`]): what [`sample`] gives at that arc length, for a controller
/// that wants points at its own rate. `table` must be the table of `spline`.
///
/// # Errors
/// [`Error::NonFinite`] for a NaN or infinite `s`; [`Error::OutOfRange`] outside
/// `[0, table.total_length()]`.
pub fn sample_at(spline: &Spline, table: &ArcLengthTable, s: f64) -> Result<Sample> {
    finite("arc length", s)?;
    if !(0.0..=table.total_length()).contains(&s) {
        return Err(Error::OutOfRange {
            name: "arc length",
            value: s,
            expected: "must be in [0, the path's length]",
        });
    }
    let (seg, u) = table.locate(s);
    Ok(point(spline, s, seg, u, &mut Headings::default()))
}

/// The rate (1/m) at which the heading turns between two samples, `|Δψ| / Δs` with the
/// angle difference taken the short way round (a cusp, where the tangent reverses between
/// them, turns by π).
pub fn turning_rate(a: Sample, b: Sample) -> f64 {
    use std::f64::consts::TAU;
    let d = b.heading - a.heading;
    // `rem_euclid` without its `%` where that is exact (|d| < 2π, as between two headings
    // of atan2): the same value, without the software fmod.
    let d = if d.abs() < TAU {
        if d < 0.0 { d + TAU } else { d }
    } else {
        d.rem_euclid(TAU)
    };
    let d = if d > std::f64::consts::PI {
        std::f64::consts::TAU - d
    } else {
        d
    };
    d / (b.s - a.s)
}

/// Checks samples for the measures that read them: between 2 and `max` samples (`expected`
/// says so in words), every arc length and curvature finite, and strictly increasing arc
/// lengths. Shared by [`curve_metrics`](crate::curve_metrics) and the speed profile.
pub(crate) fn check_samples(samples: &[Sample], max: usize, expected: &'static str) -> Result<()> {
    let n = samples.len();
    if !(2..=max).contains(&n) {
        return Err(Error::OutOfRange {
            name: "number of samples",
            value: n as f64,
            expected,
        });
    }
    for p in samples {
        crate::error::finite("arc length", p.s)?;
        crate::error::finite("curvature", p.curvature)?;
    }
    if let Some(w) = samples.windows(2).find(|w| w[1].s <= w[0].s) {
        return Err(Error::OutOfRange {
            name: "arc length",
            value: w[1].s,
            expected: "must increase strictly from sample to sample",
        });
    }
    Ok(())
}

/// Samples with arc lengths `s` and curvatures `curvature` (the other fields 0), for the tests
/// of the measures that read only those two.
#[cfg(test)]
pub(crate) fn samples_from(s: &[f64], curvature: &[f64]) -> Vec<Sample> {
    s.iter()
        .zip(curvature)
        .map(|(&s, &curvature)| Sample {
            s,
            curvature,
            ..Sample::from([0.0; 5])
        })
        .collect()
}

#[cfg(all(test, feature = "serde"))]
mod tests {
    use super::*;

    /// `turning_rate` takes the short way round exactly as `rem_euclid` does (oracle: the
    /// formula with `rem_euclid`), for heading differences inside and beyond ±2π.
    #[test]
    fn turning_rate_is_the_rem_euclid_formula() {
        use std::f64::consts::{PI, TAU};
        let oracle = |a: Sample, b: Sample| {
            let d = (b.heading - a.heading).rem_euclid(TAU);
            let d = if d > PI { TAU - d } else { d };
            d / (b.s - a.s)
        };
        let mut rng = fastrand::Rng::with_seed(16);
        let at = |s: f64, heading: f64| Sample::from([s, 0.0, 0.0, heading, 0.0]);
        let mut cases = vec![(0.0, TAU), (TAU, 0.0), (-PI, PI), (PI, -PI), (0.0, -0.0)];
        cases.extend(
            (0..10_000).map(|_| ((rng.f64() - 0.5) * 4.0 * PI, (rng.f64() - 0.5) * 4.0 * PI)),
        );
        for (h0, h1) in cases {
            let (a, b) = (at(0.0, h0), at(0.01, h1));
            assert_eq!(
                turning_rate(a, b).to_bits(),
                oracle(a, b).to_bits(),
                "{h0} {h1}"
            );
        }
    }

    /// `Headings` is atan2 to 1e-13 rad (oracle: atan2 of every tangent) along random
    /// sequences of tangents: small turns that it adds up, larger ones and reversals where
    /// it takes atan2, lengths from 10⁻⁶ to 10³, and runs across ±π.
    #[test]
    fn headings_are_atan2() {
        let mut rng = fastrand::Rng::with_seed(17);
        for _ in 0..200 {
            let mut angle = (rng.f64() - 0.5) * 7.0;
            let mut h = Headings::default();
            for _ in 0..2_000 {
                angle += match rng.u8(0..10) {
                    0 => (rng.f64() - 0.5) * 6.0,
                    1 => std::f64::consts::PI,
                    _ => (rng.f64() - 0.5) * 0.12,
                };
                let len = 10f64.powf(rng.f64() * 9.0 - 6.0);
                let d = Vector2::new(angle.cos(), angle.sin()) * len;
                let (got, want) = (h.next(d), d.y.atan2(d.x));
                assert!((got - want).abs() <= 1e-13, "{got} vs {want}");
            }
        }
        // A cusp (B′ = 0) is atan2's 0, and the tangent after it atan2's too.
        let mut h = Headings::default();
        assert_eq!(h.next(Vector2::new(1.0, 1.0)), std::f64::consts::FRAC_PI_4);
        assert_eq!(h.next(Vector2::zeros()), 0.0);
        assert_eq!(h.next(Vector2::new(-1.0, 0.0)), std::f64::consts::PI);
    }

    /// `quick_samples` (oracle: the arc-length table at 10⁻¹²): on random splines through
    /// random points, with random end headings, the curve's point at each sample's arc length
    /// is the sample's within 10⁻⁶ of the length (and its heading, where |κ| < 100), the
    /// gaps are within the bound of equal parameter steps, the whole curve is covered, each
    /// segment's exact peak of |κ| is a sample, and nothing past `upto` is.
    #[test]
    fn quick_samples_are_points_of_the_curve_at_their_arc_length() {
        use nalgebra::Point2;
        let mut rng = fastrand::Rng::with_seed(23);
        for case in 0..200 {
            let n = 3 + rng.usize(0..5);
            let pts: Vec<Point2<f64>> = (0..n)
                .map(|_| Point2::new(rng.f64() * 4.0, rng.f64() * 4.0))
                .collect();
            let (hs, hg) = ((rng.f64() - 0.5) * 6.0, (rng.f64() - 0.5) * 6.0);
            let Ok(spline) = Spline::fit(&crate::curve::distinct(&pts), hs, hg) else {
                continue;
            };
            let table = ArcLengthTable::new(&spline, 1e-12).unwrap();
            let lengths: Vec<f64> = (0..spline.len())
                .map(|i| table.segment_start(i + 1).unwrap() - table.segment_start(i).unwrap())
                .collect();
            let total = table.total_length();
            let upto = if case % 2 == 0 {
                f64::INFINITY
            } else {
                total * rng.f64()
            };
            let step = 0.01 + 0.05 * rng.f64();
            let got = quick_samples(&spline, &lengths, upto, step);
            assert_eq!((got[0].s, got[0].x, got[0].y), (0.0, pts[0].x, pts[0].y));
            // Equal parameter steps of at most `step` of the segment's length: a gap is at
            // most `step` times the segment's largest speed over its mean, and that is at
            // most 3 × its longest control-polygon edge over its length.
            for w in got.windows(2) {
                assert!(w[1].s > w[0].s && w[1].s <= upto, "case {case}");
                // (A sample at a joint belongs to either segment.)
                let ratio = [w[0].s, w[1].s]
                    .map(|x| {
                        let (seg, _) = table.locate(x);
                        let b = &spline.segments()[seg];
                        let edge = (0..3)
                            .map(|i| (b.points[i + 1] - b.points[i]).norm())
                            .fold(0.0, f64::max);
                        3.0 * edge / lengths[seg]
                    })
                    .into_iter()
                    .fold(0.0, f64::max);
                let gap = w[1].s - w[0].s;
                assert!(
                    gap <= step * ratio * (1.0 + 1e-9) + 1e-9,
                    "case {case}: a gap of {gap}"
                );
            }
            if upto.is_infinite() {
                assert!(
                    got.len() as f64 >= total / step,
                    "case {case}: too few samples"
                );
            }
            for p in &got[1..] {
                // The curve's point at the sample's arc length is the sample's point, to
                // the arc lengths' accuracy.
                let (seg, u) = table.locate(p.s);
                let b = &spline.segments()[seg];
                let q = b.eval(u);
                let off = (q - Point2::new(p.x, p.y)).norm();
                assert!(
                    off < 1e-6 * total,
                    "case {case}: {off} off the curve at s = {}",
                    p.s
                );
                let d1 = b.deriv(u);
                let turn = (d1.y.atan2(d1.x) - p.heading).rem_euclid(std::f64::consts::TAU);
                // (The heading turns by about κ times the distance along.)
                if p.curvature.abs() < 100.0 {
                    let bound = 1e-9 + 4.0 * (p.curvature.abs() + 1.0) * off;
                    let off = turn.min(std::f64::consts::TAU - turn);
                    assert!(off <= bound, "case {case}: heading {off} off");
                }
            }
            if upto.is_infinite() {
                let last = got[got.len() - 1];
                assert!(
                    (last.s - total).abs() < 1e-6 * total,
                    "case {case}: ends at {} of {total}",
                    last.s
                );
                // Every segment's peak of |κ| inside it is among the samples.
                for b in spline.segments() {
                    let peak = b.max_abs_curvature();
                    if peak.u > 0.0 && peak.u < 1.0 && peak.value.is_finite() {
                        let q = b.eval(peak.u);
                        assert!(
                            got.iter()
                                .any(|p| (Point2::new(p.x, p.y) - q).norm() < 1e-12),
                            "case {case}: no sample at the peak"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn a_sample_is_the_cli_array() {
        let p = Sample::from([1.0, 2.0, 3.0, 0.5, -2.0]);
        assert_eq!(p.heading, 0.5);
        assert_eq!(<[f64; 5]>::from(p), [1.0, 2.0, 3.0, 0.5, -2.0]);
    }

    /// `sample_at` is the point of a straight segment at its arc length (closed form), agrees
    /// with `sample` on a curved spline, and refuses arc lengths off the curve.
    #[test]
    fn sample_at_is_the_point_at_that_arc_length() {
        use crate::curve::DEFAULT_ACCURACY;
        use nalgebra::Point2;
        let line = Spline::fit(
            &[Point2::new(1.0, 2.0), Point2::new(4.0, 6.0)],
            0.927_295_218_001_612_2,
            0.927_295_218_001_612_2,
        )
        .unwrap();
        let table = ArcLengthTable::new(&line, DEFAULT_ACCURACY).unwrap();
        assert!((table.total_length() - 5.0).abs() < 1e-9);
        let p = sample_at(&line, &table, 2.5).unwrap();
        assert!(
            (p.x - 2.5).abs() < 1e-9 && (p.y - 4.0).abs() < 1e-9,
            "{p:?}"
        );
        assert!(p.curvature.abs() < 1e-9 && (p.heading - 0.927_295_218_001_612_2).abs() < 1e-9);
        let anchors = [
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 1.0),
            Point2::new(2.0, 0.0),
            Point2::new(3.0, 1.5),
        ];
        let curve = Spline::fit(&anchors, 0.0, 1.0).unwrap();
        let table = ArcLengthTable::new(&curve, DEFAULT_ACCURACY).unwrap();
        let samples = sample(&curve, &table, 0.05).unwrap();
        for q in &samples {
            let p = sample_at(&curve, &table, q.s).unwrap();
            assert_eq!(p.s, q.s);
            for (a, b) in [
                (p.x, q.x),
                (p.y, q.y),
                (p.heading, q.heading),
                (p.curvature, q.curvature),
            ] {
                assert!((a - b).abs() < 1e-6, "{p:?} {q:?}");
            }
        }
        let end = table.total_length();
        assert!(sample_at(&curve, &table, end).is_ok());
        for (s, kind) in [
            (f64::NAN, "non-finite"),
            (-1e-9, "out-of-range"),
            (end + 1e-6, "out-of-range"),
        ] {
            assert_eq!(sample_at(&curve, &table, s).unwrap_err().kind(), kind);
        }
    }
}
