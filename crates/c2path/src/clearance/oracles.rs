//! The clearance tests' shared oracles: brute-force pixel distances, dense curve samples, maps.

use nalgebra::Point2;
use proptest::prelude::*;

use super::{ClearanceOptions, DEFAULT_INTERVAL_TOLERANCE, Obstacles, TOUCH_TOLERANCE};
use crate::curve::{CubicBezier, Spline};
use crate::map::OccupancyGrid;

// ----- Independent oracles, straight from the grid's pixels (no parry, no merging) -----

pub(super) fn pixel_rect(g: &OccupancyGrid, ix: usize, iy: usize) -> [f64; 4] {
    let (o, res) = (g.origin(), g.resolution());
    [
        o.x + ix as f64 * res,
        o.y + iy as f64 * res,
        o.x + (ix + 1) as f64 * res,
        o.y + (iy + 1) as f64 * res,
    ]
}

fn point_rect(p: Point2<f64>, [x0, y0, x1, y1]: [f64; 4]) -> f64 {
    // The gap from `v` to `[lo, hi]` along one axis, 0 inside.
    let gap = |v: f64, lo: f64, hi: f64| {
        if v < lo {
            lo - v
        } else if v > hi {
            v - hi
        } else {
            0.0
        }
    };
    let (dx, dy) = (gap(p.x, x0, x1), gap(p.y, y0, y1));
    (dx * dx + dy * dy).sqrt()
}

/// Brute-force distance to the blocked pixels and to the outside of the map.
pub(super) fn brute_distance(g: &OccupancyGrid, p: Point2<f64>) -> f64 {
    let [x0, y0, _, _] = pixel_rect(g, 0, 0);
    let [_, _, x1, y1] = pixel_rect(g, g.width() - 1, g.height() - 1);
    if p.x <= x0 || p.x >= x1 || p.y <= y0 || p.y >= y1 {
        return 0.0;
    }
    let mut d = (p.x - x0).min(x1 - p.x).min(p.y - y0).min(y1 - p.y);
    for iy in 0..g.height() {
        for ix in 0..g.width() {
            if !g.is_free(ix, iy) {
                d = d.min(point_rect(p, pixel_rect(g, ix, iy)));
            }
        }
    }
    d
}

/// Exact segment distance: along a line the distance to a convex set is convex, so a
/// golden-section search per pixel (and per map side) finds its minimum.
pub(super) fn brute_segment_distance(g: &OccupancyGrid, a: Point2<f64>, b: Point2<f64>) -> f64 {
    let at = |t: f64| a + (b - a) * t;
    let golden = |f: &dyn Fn(f64) -> f64| {
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        for _ in 0..200 {
            let m1 = lo + (hi - lo) * 0.381_966_011_250_105;
            let m2 = hi - (hi - lo) * 0.381_966_011_250_105;
            if f(m1) <= f(m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        f(lo).min(f(hi)).min(f(0.0)).min(f(1.0))
    };
    let [x0, y0, _, _] = pixel_rect(g, 0, 0);
    let [_, _, x1, y1] = pixel_rect(g, g.width() - 1, g.height() - 1);
    // The outside of the map: the distance to it is concave inside, so check the ends.
    let mut d = brute_distance_outside(a, [x0, y0, x1, y1])
        .min(brute_distance_outside(b, [x0, y0, x1, y1]));
    for iy in 0..g.height() {
        for ix in 0..g.width() {
            if !g.is_free(ix, iy) {
                let r = pixel_rect(g, ix, iy);
                d = d.min(golden(&|t| point_rect(at(t), r)));
            }
        }
    }
    d
}

fn brute_distance_outside(p: Point2<f64>, [x0, y0, x1, y1]: [f64; 4]) -> f64 {
    (p.x - x0)
        .min(x1 - p.x)
        .min(p.y - y0)
        .min(y1 - p.y)
        .max(0.0)
}

fn grid_from(w: usize, h: usize, res: f64, origin: (f64, f64), bits: &[bool]) -> OccupancyGrid {
    let origin = Point2::new(origin.0, origin.1);
    OccupancyGrid::from_blocked(w, h, res, origin, bits.iter().copied()).unwrap()
}

pub(super) fn arb_grid() -> impl Strategy<Value = OccupancyGrid> {
    (
        2usize..10,
        2usize..10,
        prop_oneof![Just(0.5), Just(0.3), Just(1.0)],
        -2.0..2.0f64,
    )
        .prop_flat_map(|(w, h, res, ox)| {
            let density = prop_oneof![Just(0.1), Just(0.3), Just(0.6)];
            (density, Just((w, h, res, ox))).prop_flat_map(|(p, (w, h, res, ox))| {
                proptest::collection::vec(proptest::bool::weighted(p), w * h)
                    .prop_map(move |bits| grid_from(w, h, res, (ox, -ox * 0.5), &bits))
            })
        })
}

/// A point in or a little around the map, in units of the map's size.
pub(super) fn map_point(g: &OccupancyGrid, fx: f64, fy: f64) -> Point2<f64> {
    let s = g.size();
    g.origin() + nalgebra::Vector2::new(fx * s.x, fy * s.y)
}

/// A 37 × 29 checkerboard (every pixel its own rectangle) with a long wall across row 20
/// (its top is y = 8.25) and a 10 × 3 block, at 0.25 m per cell: a noisy map whose
/// rectangles group into leaves of many tiles.
pub(super) fn noisy_grid() -> OccupancyGrid {
    let (w, h) = (37, 29);
    let bits: Vec<bool> = (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            y == 20 || ((20..30).contains(&x) && y < 3) || (y != 19 && y != 21 && (x + y) % 2 == 0)
        })
        .collect();
    grid_from(w, h, 0.25, (-1.0, 3.0), &bits)
}

// ----- The certified check against dense sampling -----

const SAMPLES_PER_SEGMENT: usize = 3000;

pub(super) struct Dense {
    s: Vec<f64>,
    pub(super) d: Vec<f64>,
    /// (segment, u) of each sample.
    at: Vec<(usize, f64)>,
}

/// Dense samples of the curve with brute-force distances and kurbo arc lengths.
pub(super) fn dense(g: &OccupancyGrid, segs: &[CubicBezier]) -> Dense {
    use kurbo::ParamCurveArclen;
    let mut out = Dense {
        s: vec![],
        d: vec![],
        at: vec![],
    };
    let mut s0 = 0.0;
    for (i, b) in segs.iter().enumerate() {
        let p = b.points;
        let k = kurbo::CubicBez::new(
            (p[0].x, p[0].y),
            (p[1].x, p[1].y),
            (p[2].x, p[2].y),
            (p[3].x, p[3].y),
        );
        let mut s = s0;
        for j in 0..=SAMPLES_PER_SEGMENT {
            let u = j as f64 / SAMPLES_PER_SEGMENT as f64;
            if j > 0 {
                let u_prev = (j - 1) as f64 / SAMPLES_PER_SEGMENT as f64;
                s += kurbo::ParamCurve::subsegment(&k, u_prev..u).arclen(1e-12);
            }
            out.s.push(s);
            out.d.push(brute_distance(g, b.eval(u)));
            out.at.push((i, u));
        }
        s0 = s;
    }
    out
}

/// Brute-force minimum over arc lengths [s_a, s_b] sampled densely, with the largest
/// gap between samples: (min, gap).
fn dense_window(
    g: &OccupancyGrid,
    segs: &[CubicBezier],
    dn: &Dense,
    s_a: f64,
    s_b: f64,
) -> (f64, f64) {
    // Locate u for an arc length by linear interpolation in the dense table.
    let u_of = |s: f64| {
        let k = dn.s.partition_point(|&x| x < s).clamp(1, dn.s.len() - 1);
        let (sa, sb) = (dn.s[k - 1], dn.s[k]);
        let ((ia, ua), (ib, ub)) = (dn.at[k - 1], dn.at[k]);
        let t = if sb > sa {
            ((s - sa) / (sb - sa)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        if ia == ib {
            (ia, ua + (ub - ua) * t)
        } else {
            (ib, ub)
        }
    };
    let n = 400;
    let mut best = f64::INFINITY;
    // Any point of the window is within half a step (arc length) of a sample.
    let mut gap = (s_b - s_a) / n as f64;
    let mut prev: Option<Point2<f64>> = None;
    for j in 0..=n {
        let s = s_a + (s_b - s_a) * j as f64 / n as f64;
        let (i, u) = u_of(s);
        let p = segs[i].eval(u);
        best = best.min(brute_distance(g, p));
        if let Some(q) = prev {
            gap = gap.max((p - q).norm());
        }
        prev = Some(p);
    }
    (best, gap)
}

pub(super) fn check_against_dense(
    g: &OccupancyGrid,
    spline: &Spline,
    r: f64,
) -> std::result::Result<(), TestCaseError> {
    check_layout_against_dense(g, &Obstacles::new(g), spline, r)
}

/// [`check_against_dense`] with the obstacles of `g` in the given leaf layout.
pub(super) fn check_layout_against_dense(
    g: &OccupancyGrid,
    obs: &Obstacles,
    spline: &Spline,
    r: f64,
) -> std::result::Result<(), TestCaseError> {
    let opts = ClearanceOptions::default();
    let rep = obs.check_spline(spline, r, &opts).unwrap();
    let segs = spline.segments();
    let dn = dense(g, segs);
    let limit = r - TOUCH_TOLERANCE;
    let total = *dn.s.last().unwrap();
    prop_assert_eq!(rep.collision_free, rep.violations.is_empty());
    prop_assert_eq!(
        rep.certified,
        rep.collision_free,
        "undecided piece in a random case"
    );
    // 1. No sample that collides lies outside the reported violations.
    let slack = 1e-7 * (1.0 + total);
    for (k, &d) in dn.d.iter().enumerate() {
        if d < limit {
            let s = dn.s[k];
            let covered = rep
                .violations
                .iter()
                .any(|v| v.s_from - slack <= s && s <= v.s_to + slack);
            prop_assert!(
                covered,
                "sample at s = {} has d = {} < r = {}: {:?}",
                s,
                d,
                r,
                rep
            );
        }
    }
    // 2. Every violation is real, its ends are near real collisions, its minimum is right.
    let max_step = dn.s.windows(2).map(|w| w[1] - w[0]).fold(0.0, f64::max);
    let tol = DEFAULT_INTERVAL_TOLERANCE;
    for (i, viol) in rep.violations.iter().enumerate() {
        prop_assert!(0.0 <= viol.s_from && viol.s_from <= viol.s_to && viol.s_to <= total + slack);
        if i > 0 {
            prop_assert!(rep.violations[i - 1].s_to <= viol.s_from);
        }
        prop_assert!(viol.min_distance < limit);
        let (m, gap) = dense_window(g, segs, &dn, viol.s_from, viol.s_to);
        prop_assert!(
            m - gap < limit,
            "violation {:?} looks clear: {} (gap {})",
            viol,
            m,
            gap
        );
        prop_assert!(viol.min_distance <= m + opts.distance_accuracy + 1e-9);
        prop_assert!(viol.min_distance >= m - gap - 1e-9);
        for (a, b) in [
            (viol.s_from, viol.s_from + tol),
            (viol.s_to - tol, viol.s_to),
        ] {
            let (m, gap) = dense_window(g, segs, &dn, a.max(viol.s_from), b.min(viol.s_to));
            prop_assert!(m - gap < r, "end of {:?} is not near a collision", viol);
        }
    }
    // 3. The minimum distance: attained (up to the sampling) and accurate.
    let dense_min = dn.d.iter().copied().fold(f64::INFINITY, f64::min);
    prop_assert!(rep.min_distance <= dense_min + opts.distance_accuracy + 1e-12);
    prop_assert!(rep.min_distance >= dense_min - max_step - 1e-12);
    if rep.certified {
        prop_assert!(dense_min >= limit);
        prop_assert!(rep.min_distance >= limit);
    }
    Ok(())
}
