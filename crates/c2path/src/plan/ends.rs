//! The ends of a path: along the requested headings (the paper's eq. 12–14), or after a turn
//! in place, which a differential drive (the paper's eq. 1) can make, when that is faster.
//!
//! The paper's end condition makes the curve leave the start along the start heading and
//! reach the goal along the goal heading. Where a heading points away from the way the path
//! goes, that forces a loop or a near-cusp within centimetres of the end. A differential
//! drive can instead turn on the spot: then the curve leaves along its own first leg and the
//! robot turns first ([`EndTurns::Rotate`]). [`EndTurns::Auto`] decides each end by the
//! time to drive it under the speed profile, the turn included.

use nalgebra::{Point2, Vector2};

use super::options::PlanOptions;
use super::taut;
use crate::clearance::Obstacles;
use crate::curve::{
    CubicBezier, Spline, distinct, gauss_length, heading_vector, quick_samples, turning_rate,
};
use crate::error::{End, Result};
use crate::profile::{ProfileOptions, speed_profile};

/// How the path meets the start and goal headings.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
#[non_exhaustive]
pub enum EndTurns {
    /// Each end separately, whichever is faster under the speed profile, the turn's duration
    /// included: the default of the safe method.
    Auto,
    /// The paper's ends (eq. 12–14): the curve leaves and arrives along the headings; no
    /// turn in place. The default of the paper's methods, so that they stay the paper's.
    Curve,
    /// Turns in place at both ends: the curve leaves along its first leg and arrives along
    /// its last, and the robot turns from the start heading to the curve's and from the
    /// curve's to the goal heading.
    Rotate,
}

impl EndTurns {
    /// Every mode.
    pub const ALL: [EndTurns; 3] = [EndTurns::Auto, EndTurns::Curve, EndTurns::Rotate];

    /// The lowercase name used by the CLI and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            EndTurns::Auto => "auto",
            EndTurns::Curve => "curve",
            EndTurns::Rotate => "rotate",
        }
    }
}

impl std::fmt::Display for EndTurns {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A turn in place at one end of the path.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Turn {
    /// Where: at the start (before the curve) or at the goal (after it).
    pub at: End,
    /// The heading turned from (rad): the start heading, or the curve's end tangent.
    pub from: f64,
    /// The heading turned to (rad): the curve's start tangent, or the goal heading.
    pub to: f64,
    /// Its duration (s): the fastest turn in place from rest to rest
    /// ([`ProfileOptions::turn_duration`]).
    pub duration: f64,
}

impl Turn {
    /// The turn from `from` to `to` at `at`, the short way round.
    pub(super) fn new(at: End, from: f64, to: f64, profile: &ProfileOptions) -> Turn {
        Turn {
            at,
            from,
            to,
            duration: profile.turn_duration(angle_between(from, to)),
        }
    }
}

/// The signed angle (rad, in (−π, π]) that turns heading `from` into heading `to`.
pub(super) fn angle_between(from: f64, to: f64) -> f64 {
    let (a, b) = (heading_vector(from), heading_vector(to));
    a.perp(&b).atan2(a.dot(&b))
}

/// The direction (rad) in which the polyline `pts` leaves its first point (`from_start`) or
/// reaches its last: along the chord to the point `reach` along it (its first or last leg
/// where that is longer), so that a short hook at the end does not set the direction.
pub(super) fn leg_heading(pts: &[Point2<f64>], from_start: bool, reach: f64) -> f64 {
    let mut own: Vec<Point2<f64>> = pts.to_vec();
    if !from_start {
        own.reverse();
    }
    let stretch = taut::prefix(&own, reach);
    let far = stretch[stretch.len() - 1];
    let d: Vector2<f64> = if from_start {
        far - own[0]
    } else {
        own[0] - far
    };
    d.y.atan2(d.x)
}

/// Headings closer than this (rad) are the same: no turn.
const SAME_HEADING: f64 = 1e-9;

/// The curve's end headings and the turns in place of a query.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Ends {
    /// The heading the curve leaves the start along (rad).
    pub start_heading: f64,
    /// The heading the curve reaches the goal along (rad).
    pub goal_heading: f64,
    /// The turns in place, start first.
    pub turns: Vec<Turn>,
}

/// The directions (rad) the curve leaves the start along and reaches the goal along after
/// a turn, for the path `path` among `obstacles`: each end's chord of [`leg_heading`] over
/// [`PlanOptions::end_reach`], unless that end is within r + δ of a wall and the chord points
/// into it — then its projection on the wall's tangent. At an end with (almost) no slack, a
/// curve that leaves towards the wall is inside the clearance at once: on the TurtleBot3 map
/// a goal at exactly r reached along the chord, 9° into the wall, was reached from 0.08 mm
/// inside it. (0 for a path of fewer than two points.)
pub(super) fn end_legs(
    path: &[Point2<f64>],
    obstacles: &Obstacles,
    options: &PlanOptions,
) -> [f64; 2] {
    if path.len() < 2 {
        return [0.0; 2];
    }
    let r = options.robot_radius();
    let tight = r + options.safety_margin();
    end_points(path).map(|(p, sign)| {
        let leg = leg_heading(path, sign > 0.0, options.end_reach());
        let Some(n) = wall_normal(obstacles, p, tight, r) else {
            return leg;
        };
        let out = heading_vector(leg) * sign;
        let into = out.dot(&n);
        if into >= 0.0 {
            return leg;
        }
        let t = (out - n * into) * sign;
        if t.norm() > 0.0 { t.y.atan2(t.x) } else { leg }
    })
}

/// The start and the goal of `path` (two points or more), each with the sign that turns a
/// heading there into the way out of that end along the path: forwards at the start,
/// backwards at the goal.
fn end_points(path: &[Point2<f64>]) -> [(Point2<f64>, f64); 2] {
    [(path[0], 1.0), (path[path.len() - 1], -1.0)]
}

/// The unit normal (away from the wall) of the distance field at `p` if `p` is closer than
/// `tight` to a wall, by central differences of the exact distance at `r · 10⁻⁴` (smooth off
/// the medial axis); `None` farther (or for a NaN distance) or where the differences vanish.
fn wall_normal(obstacles: &Obstacles, p: Point2<f64>, tight: f64, r: f64) -> Option<Vector2<f64>> {
    if obstacles.distance(p).partial_cmp(&tight) != Some(std::cmp::Ordering::Less) {
        return None;
    }
    let h = r * 1e-4;
    let d = |dx: f64, dy: f64| obstacles.distance(p + Vector2::new(dx, dy));
    let g = Vector2::new(d(h, 0.0) - d(-h, 0.0), d(0.0, h) - d(0.0, -h));
    (g.norm() > 0.0 && g.norm().is_finite()).then(|| g / g.norm())
}

/// Slack (m) within which an end counts as exactly r from a wall for [`pinned_ends`].
const PINNED_SLACK: f64 = 1e-6;

/// Least `sin` of the angle into the wall for [`pinned_ends`]: 0.01 (0.57°).
const PINNED_INTO: f64 = 0.01;

/// The ends (start, goal) within [`PINNED_SLACK`] of exactly r from a wall whose requested
/// heading leaves (at the goal: arrives) into that wall by more than [`PINNED_INTO`]: a curve
/// along the heading is inside the clearance at once, and could only bend away within the
/// slack left, at a curvature of at least `PINNED_INTO² / (2 · PINNED_SLACK)` = 50 1/m (10/r
/// at r = 0.2 m). With [`EndTurns::Auto`] such an end turns in place without the curve being
/// tried: on the TurtleBot3 map, a goal at exactly r took six refinement rounds and the dense
/// fallback (0.8 ms of a 1.0 ms plan) before the turn was found faster.
fn pinned_ends(
    path: &[Point2<f64>],
    headings: [f64; 2],
    obstacles: &Obstacles,
    options: &PlanOptions,
) -> [bool; 2] {
    if path.len() < 2 {
        return [false; 2];
    }
    let r = options.robot_radius();
    let [start, goal] = end_points(path);
    [(start, headings[0]), (goal, headings[1])].map(|((p, sign), heading)| {
        wall_normal(obstacles, p, r + PINNED_SLACK, r)
            .is_some_and(|n| (heading_vector(heading) * sign).dot(&n) < -PINNED_INTO)
    })
}

/// The ends of a path along the polyline `path` (start to goal) with a turn in place at the
/// ends `turn` says (start, goal) — where the requested heading is not the leg's already —
/// each along its direction of `legs` ([`end_legs`]).
pub(super) fn with_turns(
    path: &[Point2<f64>],
    start_heading: f64,
    goal_heading: f64,
    turn: [bool; 2],
    legs: [f64; 2],
    profile: &ProfileOptions,
) -> Ends {
    let mut ends = Ends {
        start_heading,
        goal_heading,
        turns: Vec::new(),
    };
    if path.len() < 2 {
        return ends;
    }
    let leg = legs[0];
    if turn[0] && angle_between(start_heading, leg).abs() > SAME_HEADING {
        ends.start_heading = leg;
        ends.turns
            .push(Turn::new(End::Start, start_heading, leg, profile));
    }
    let leg = legs[1];
    if turn[1] && angle_between(leg, goal_heading).abs() > SAME_HEADING {
        ends.goal_heading = leg;
        ends.turns
            .push(Turn::new(End::Goal, leg, goal_heading, profile));
    }
    ends
}

/// For [`EndTurns::Auto`]: at which ends (start, goal) of `curve` — a curve along `path`
/// that meets both requested headings — to turn in place instead.
///
/// At each end the stretch of the curve's first (or last) `2 × spacing` decides. If it turns
/// tighter than `max_curvature` somewhere, the robot turns in place: that is a near-cusp the
/// speed profile would crawl through and no controller follows. Otherwise the time to drive
/// the stretch from rest to full speed is compared with the time of the turn to the path's
/// own direction plus the time to drive the same stretch of the path leaving along that
/// direction (a curve through points of the path every `spacing`, which follows the path as
/// the turned curve does), and the faster wins.
pub(super) fn faster_to_turn(
    curve: &Spline,
    path: &[Point2<f64>],
    spacing: f64,
    legs: [f64; 2],
    max_curvature: f64,
    profile: &ProfileOptions,
) -> Result<[bool; 2]> {
    let flying = profile
        .clone()
        .with_start_speed(0.0)
        .with_end_speed(profile.max_speed());
    let segs = curve.segments();
    let span = end_span(segs, spacing);
    let mut turn = [false; 2];
    for (k, at) in [End::Start, End::Goal].into_iter().enumerate() {
        // The stretch from the end inwards (a goal stretch driven backwards: from rest to
        // speed it takes as long): the end's segments up to `span` of their control polygons
        // (at least as long as the curve), sampled on their own.
        let mut pts = path.to_vec();
        let count = end_count(segs.iter(), span);
        let part: Vec<CubicBezier> = match at {
            End::Start => segs[..count].to_vec(),
            End::Goal => {
                pts.reverse();
                segs[segs.len() - count..]
                    .iter()
                    .rev()
                    .map(|b| {
                        let [p0, p1, p2, p3] = b.points;
                        CubicBezier::new(p3, p2, p1, p0)
                    })
                    .collect()
            }
        };
        let part = Spline::from_segments(part)?;
        let heading = part.segments()[0].heading(0.0);
        // The path's direction at this end, seen from the end (backwards at the goal).
        let leg = if k == 0 {
            legs[0]
        } else {
            legs[1] + std::f64::consts::PI
        };
        let angle = angle_between(heading, leg);
        if angle.abs() <= SAME_HEADING {
            continue;
        }
        let lengths = lengths_of(&part);
        let stretch = lengths.iter().sum::<f64>().min(span);
        let mut ends = quick_samples(&part, &lengths, stretch, (stretch / 64.0).min(0.01));
        if ends.len() < 2 {
            continue;
        }
        ends.dedup_by(|b, a| b.s <= a.s);
        if ends
            .iter()
            .any(|p| p.curvature.abs() > max_curvature || p.curvature.is_nan())
            || ends
                .windows(2)
                .any(|w| turning_rate(w[0], w[1]) > max_curvature)
        {
            turn[k] = true;
            continue;
        }
        let as_asked = speed_profile(&ends, &flying)?.travel_time;
        let anchors = taut::resample(&taut::prefix(&pts, stretch), spacing, 64);
        // The turned stretch takes no less than a straight drive along its chord from rest at
        // the limits: where the turn with that already takes as long as the curve, the
        // turned curve is not built. (Its length is at least the chord, less the arc-length
        // accuracy.)
        let chord = (anchors[anchors.len() - 1] - anchors[0]).norm() * (1.0 - 1e-6);
        if profile.turn_duration(angle) + least_time(chord, &flying) >= as_asked {
            continue;
        }
        let far = leg_heading(&anchors[anchors.len() - 2..], true, f64::INFINITY);
        let turned = Spline::fit(&distinct(&anchors), leg, far)?;
        let lengths = lengths_of(&turned);
        let total = lengths.iter().sum::<f64>();
        let samples = quick_samples(&turned, &lengths, f64::INFINITY, (total / 64.0).min(0.01));
        let driven = speed_profile(&samples, &flying)?.travel_time;
        turn[k] = profile.turn_duration(angle) + driven < as_asked;
    }
    Ok(turn)
}

/// The length of each segment of `spline` (the 8-point Gauss rule on the whole segment:
/// for the times [`faster_to_turn`] compares, not to the plan's accuracy).
fn lengths_of(spline: &Spline) -> Vec<f64> {
    spline
        .segments()
        .iter()
        .map(|b| gauss_length(b, 0.0, 1.0))
        .collect()
}

/// The least time (s) to drive `length` (m) from rest with the profile's acceleration and
/// speed limits, every other limit aside: a lower bound of any speed profile's time over it.
fn least_time(length: f64, profile: &ProfileOptions) -> f64 {
    let (v, a) = (profile.max_speed(), profile.max_accel());
    let ramp = v * v / (2.0 * a);
    if length <= ramp {
        (2.0 * length / a).sqrt()
    } else {
        v / a + (length - ramp) / v
    }
}

/// The length of control polygon from an end that [`faster_to_turn`] judges the end by:
/// `2 × spacing`, at most half the curve's.
fn end_span(segs: &[CubicBezier], spacing: f64) -> f64 {
    let total: f64 = segs.iter().map(|b| b.control_polygon_length()).sum();
    (2.0 * spacing).min(total / 2.0)
}

/// How many of the segments `end` (from one end of a curve inwards) start within `span` of
/// control polygon from that end: at least one.
fn end_count<'a>(end: impl Iterator<Item = &'a CubicBezier>, span: f64) -> usize {
    let mut taken = 0.0;
    end.take_while(|b| {
        let more = taken < span;
        taken += b.control_polygon_length();
        more
    })
    .count()
    .max(1)
}

/// The exact largest |κ| (1/m) of `curve` near its start and near its goal: over the
/// segments within [`end_span`] of each end ([`end_count`], counted from that end).
fn end_peaks(curve: &Spline, spacing: f64) -> [f64; 2] {
    let segs = curve.segments();
    let span = end_span(segs, spacing);
    let peak = |part: &[CubicBezier]| {
        part.iter()
            .map(|b| b.max_abs_curvature().value)
            .fold(0.0, f64::max)
    };
    let (first, last) = (
        end_count(segs.iter(), span),
        end_count(segs.iter().rev(), span),
    );
    [peak(&segs[..first]), peak(&segs[segs.len() - last..])]
}

/// Builds the curve along `path` for the requested headings, its ends decided by the
/// options' [`EndTurns`]: turned or not as asked, or, for [`EndTurns::Auto`], sketched first
/// along both headings and then again with turns wherever [`faster_to_turn`] says so.
/// `sketch` gives the first curve for some ends (`curve` names it inside what `sketch`
/// returns), `finish` makes the plan's curve of it (the safe method refines it until
/// certified; `done` names that curve and says whether it is certified): only the ends
/// decided are finished. With [`EndTurns::Auto`], an end that was not turned but whose
/// finished curve turns tighter than [`PlanOptions::end_curvature`] there (the refinement
/// moves anchors near the end, which the sketch's test did not see) is turned too and
/// finished again, and that curve kept if it is no less certified and its ends' peak lower.
/// `obstacles` keep the turned ends off the walls ([`end_legs`]).
#[allow(clippy::too_many_arguments)]
pub(super) fn build<S, T>(
    path: &[Point2<f64>],
    start_heading: f64,
    goal_heading: f64,
    options: &PlanOptions,
    obstacles: &Obstacles,
    curve: impl Fn(&S) -> &Spline,
    done: impl Fn(&T) -> (&Spline, bool),
    mut sketch: impl FnMut(&Ends) -> Result<S>,
    mut finish: impl FnMut(S) -> Result<T>,
) -> Result<(T, Ends)> {
    let mode = options.end_turns();
    let legs = end_legs(path, obstacles, options);
    let profile = options.profile();
    let pinned = if mode == EndTurns::Auto {
        pinned_ends(path, [start_heading, goal_heading], obstacles, options)
    } else {
        [mode == EndTurns::Rotate; 2]
    };
    let ends = with_turns(path, start_heading, goal_heading, pinned, legs, profile);
    let first = sketch(&ends)?;
    if mode != EndTurns::Auto {
        return Ok((finish(first)?, ends));
    }
    let turn = faster_to_turn(
        curve(&first),
        path,
        options.spacing(),
        legs,
        options.end_curvature(),
        profile,
    )?;
    // (A pinned end is turned already: the curve leaves it along its leg, no turn there.)
    let turn = [turn[0] || pinned[0], turn[1] || pinned[1]];
    let (finished, ends) = if turn == pinned {
        (finish(first)?, ends)
    } else {
        let ends = with_turns(path, start_heading, goal_heading, turn, legs, profile);
        (finish(sketch(&ends)?)?, ends)
    };
    let (spline, certified) = done(&finished);
    let peaks = end_peaks(spline, options.spacing());
    let limit = options.end_curvature();
    let tight = [0, 1].map(|k| !turn[k] && peaks[k] > limit);
    if tight == [false; 2] {
        return Ok((finished, ends));
    }
    let again = [turn[0] || tight[0], turn[1] || tight[1]];
    let turned = with_turns(path, start_heading, goal_heading, again, legs, profile);
    let retried = finish(sketch(&turned)?)?;
    let (retried_spline, retried_certified) = done(&retried);
    let retried_peaks = end_peaks(retried_spline, options.spacing());
    let highest = |p: [f64; 2]| p[0].max(p[1]);
    if (retried_certified || !certified) && highest(retried_peaks) < highest(peaks) {
        Ok((retried, turned))
    } else {
        Ok((finished, ends))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::curve::samples_from;
    use crate::map::OccupancyGrid;

    /// An end exactly r from a wall is pinned where its heading leaves (at the goal: arrives)
    /// into the wall by more than 0.57°, and nowhere else: not along or away from the wall,
    /// nor 1 mm farther out.
    #[test]
    fn ends_pinned_exactly_where_the_heading_meets_the_wall() {
        // 4 m × 2 m at 0.05 m, a wall x ∈ [1, 1.5] across the lower metre.
        let obstacles = Obstacles::new(&OccupancyGrid::with_blocks(
            80,
            40,
            0.05,
            &[[20, 0, 30, 20]],
        ));
        let options = PlanOptions::default();
        let r = options.robot_radius();
        let (west, north, east) = (std::f64::consts::PI, std::f64::consts::FRAC_PI_2, 0.0);
        let far = Point2::new(3.5, 1.5);
        let pinned = |p: Point2<f64>, start: f64, goal: f64, at_start: bool| {
            let path = if at_start { [p, far] } else { [far, p] };
            pinned_ends(&path, [start, goal], &obstacles, &options)
        };
        let at_r = Point2::new(1.5 + r, 0.5);
        assert!((obstacles.distance(at_r) - r).abs() < 1e-12);
        assert_eq!(pinned(at_r, west, 0.0, true), [true, false]);
        assert_eq!(pinned(at_r, north, 0.0, true), [false, false]);
        assert_eq!(pinned(at_r, east, 0.0, true), [false, false]);
        // 1° into the wall is pinned, 0.3° is not.
        let deg = std::f64::consts::PI / 180.0;
        assert_eq!(pinned(at_r, north + deg, 0.0, true), [true, false]);
        assert_eq!(pinned(at_r, north + 0.3 * deg, 0.0, true), [false, false]);
        assert_eq!(
            pinned(Point2::new(1.5 + r + 1e-3, 0.5), west, 0.0, true),
            [false, false]
        );
        // The goal is arrived at: heading east there comes from the wall.
        assert_eq!(pinned(at_r, 0.0, east, false), [false, true]);
        assert_eq!(pinned(at_r, 0.0, west, false), [false, false]);
    }

    /// `least_time` is the speed profile's time for a straight drive from rest (both sides of
    /// the ramp), and below it wherever curvature slows the drive.
    #[test]
    fn least_time_bounds_the_profile_from_below() {
        let profile = ProfileOptions::default();
        let flying = profile
            .clone()
            .with_start_speed(0.0)
            .with_end_speed(profile.max_speed());
        let mut rng = fastrand::Rng::with_seed(14);
        for length in [0.01, 0.1, 0.25, 0.3, 1.6, 7.0] {
            let s: Vec<f64> = (0..=400).map(|i| length * f64::from(i) / 400.0).collect();
            let straight = speed_profile(&samples_from(&s, &vec![0.0; s.len()]), &flying).unwrap();
            let want = least_time(length, &flying);
            assert!(
                (straight.travel_time - want).abs() <= 1e-12 * want,
                "{length}: {} vs {want}",
                straight.travel_time
            );
            for _ in 0..20 {
                let k: Vec<f64> = s.iter().map(|_| rng.f64() * 8.0 - 4.0).collect();
                let curved = speed_profile(&samples_from(&s, &k), &flying).unwrap();
                assert!(curved.travel_time >= want * (1.0 - 1e-12));
            }
        }
    }
}
