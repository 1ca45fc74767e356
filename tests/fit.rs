//! The C² PCBC fit (eq. 6–14) and the arc-length table (eq. 15–16) against independent
//! oracles: the continuity conditions themselves, a dense solve of the paper's control-point
//! equations, and kurbo's arc length.

use c2path::nalgebra::{DMatrix, DVector, Point2, Vector2};
use c2path::{ArcLengthTable, CubicBezier, Spline, equidistant_points, heading_vector};
use kurbo::ParamCurveArclen;
use proptest::prelude::*;

fn arb_anchors() -> impl Strategy<Value = Vec<Point2<f64>>> {
    proptest::collection::vec((-10.0f64..10.0, -10.0f64..10.0), 2..40).prop_map(|v| {
        let mut out: Vec<Point2<f64>> = Vec::new();
        for (x, y) in v {
            let p = Point2::new(x, y);
            if out.last().is_none_or(|q| (p - q).norm() > 1e-3) {
                out.push(p);
            }
        }
        if out.len() < 2 {
            out = vec![Point2::new(0.0, 0.0), Point2::new(1.0, 0.5)];
        }
        out
    })
}

/// The paper's equations solved densely for the 2n inner control points (per coordinate):
/// C1 at joints (eq. 10): C2(v−1) + C1(v) = 2 P_v; C2 at joints (eq. 11):
/// C1(v−1) − 2 C2(v−1) + 2 C1(v) − C2(v) = 0; ends (eq. 12–14).
fn dense_fit(p: &[Point2<f64>], hs: f64, hg: f64) -> Vec<[Point2<f64>; 2]> {
    let n = p.len() - 1;
    let m = 2 * n; // unknowns: C1(0), C2(0), C1(1), C2(1), …
    let mut a = DMatrix::<f64>::zeros(m, m);
    let mut bx = DVector::<f64>::zeros(m);
    let mut by = DVector::<f64>::zeros(m);
    let c1 = |v: usize| 2 * v;
    let c2 = |v: usize| 2 * v + 1;
    let mut row = 0;
    let s = heading_vector(hs) * (p[1] - p[0]).norm() / 3.0 + p[0].coords;
    a[(row, c1(0))] = 1.0;
    bx[row] = s.x;
    by[row] = s.y;
    row += 1;
    for v in 1..n {
        a[(row, c2(v - 1))] = 1.0;
        a[(row, c1(v))] = 1.0;
        bx[row] = 2.0 * p[v].x;
        by[row] = 2.0 * p[v].y;
        row += 1;
        a[(row, c1(v - 1))] = 1.0;
        a[(row, c2(v - 1))] = -2.0;
        a[(row, c1(v))] = 2.0;
        a[(row, c2(v))] = -1.0;
        row += 1;
    }
    let g = p[n].coords - heading_vector(hg) * (p[n] - p[n - 1]).norm() / 3.0;
    a[(row, c2(n - 1))] = 1.0;
    bx[row] = g.x;
    by[row] = g.y;
    let lu = a.lu();
    let (x, y) = (lu.solve(&bx).unwrap(), lu.solve(&by).unwrap());
    (0..n)
        .map(|v| {
            [
                Point2::new(x[c1(v)], y[c1(v)]),
                Point2::new(x[c2(v)], y[c2(v)]),
            ]
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn c2_at_every_joint_and_exact_ends(anchors in arb_anchors(), hs in -7.0f64..7.0, hg in -7.0f64..7.0) {
        let s = Spline::fit(&anchors, hs, hg).unwrap();
        let segs = s.segments();
        prop_assert_eq!(segs.len(), anchors.len() - 1);
        // interpolation of every anchor, exactly (the anchors are copied)
        for (v, seg) in segs.iter().enumerate() {
            prop_assert_eq!(seg.start(), anchors[v]);
            prop_assert_eq!(seg.end(), anchors[v + 1]);
        }
        // C1 and C2 at every joint, relative to the derivative magnitudes
        for w in segs.windows(2) {
            let (d1a, d1b) = (w[0].deriv(1.0), w[1].deriv(0.0));
            let (d2a, d2b) = (w[0].deriv2(1.0), w[1].deriv2(0.0));
            let scale1 = 1.0 + d1a.norm().max(d1b.norm());
            let scale2 = 1.0 + d2a.norm().max(d2b.norm());
            prop_assert!((d1a - d1b).norm() <= 1e-9 * scale1, "C1 {} {}", d1a, d1b);
            prop_assert!((d2a - d2b).norm() <= 1e-9 * scale2, "C2 {} {}", d2a, d2b);
        }
        // eq. 12–14: end control points along the headings at chord/3
        let n = anchors.len() - 1;
        let first = segs[0].points[1] - anchors[0];
        let chord0 = (anchors[1] - anchors[0]).norm();
        prop_assert!((first - heading_vector(hs) * chord0 / 3.0).norm() <= 1e-12 * (1.0 + chord0));
        let last = anchors[n] - segs[n - 1].points[2];
        let chordn = (anchors[n] - anchors[n - 1]).norm();
        prop_assert!((last - heading_vector(hg) * chordn / 3.0).norm() <= 1e-12 * (1.0 + chordn));
    }

    #[test]
    fn equals_a_dense_solve_of_the_papers_equations(anchors in arb_anchors(), hs in -3.2f64..3.2, hg in -3.2f64..3.2) {
        let anchors = &anchors[..anchors.len().min(15)];
        let s = Spline::fit(anchors, hs, hg).unwrap();
        let dense = dense_fit(anchors, hs, hg);
        for (seg, d) in s.segments().iter().zip(&dense) {
            let scale = 1.0 + seg.control_polygon_length();
            prop_assert!((seg.points[1] - d[0]).norm() <= 1e-9 * scale);
            prop_assert!((seg.points[2] - d[1]).norm() <= 1e-9 * scale);
        }
    }

    #[test]
    fn arc_length_matches_kurbo(anchors in arb_anchors(), hs in -3.2f64..3.2, hg in -3.2f64..3.2) {
        let s = Spline::fit(&anchors, hs, hg).unwrap();
        let t = ArcLengthTable::new(&s, 1e-10).unwrap();
        let k: f64 = s.segments().iter().map(|b| kurbo_bez(b).arclen(1e-11)).sum();
        prop_assert!((t.total_length() - k).abs() <= 1e-8 * (1.0 + k), "{} vs {}", t.total_length(), k);
    }
}

fn kurbo_bez(b: &CubicBezier) -> kurbo::CubicBez {
    let p = b.points.map(|p| kurbo::Point::new(p.x, p.y));
    kurbo::CubicBez::new(p[0], p[1], p[2], p[3])
}

#[test]
fn default_accuracy_gives_one_in_a_million_relative() {
    let anchors: Vec<_> = (0..30)
        .map(|i| {
            let t = f64::from(i) * 0.4;
            Point2::new(t, (t * 1.3).sin() * 2.0)
        })
        .collect();
    let s = Spline::fit(&anchors, 0.3, -1.0).unwrap();
    let t = ArcLengthTable::new(&s, c2path::DEFAULT_ACCURACY).unwrap();
    let k: f64 = s
        .segments()
        .iter()
        .map(|b| kurbo_bez(b).arclen(1e-12))
        .sum();
    assert!((t.total_length() - k).abs() <= 1e-6 * k);
}

#[test]
fn circle_arc_closed_form() {
    // Anchors on a circle of radius 3 every 10°: the C² spline hugs the circle, and its
    // length approaches the arc length 3·θ; the lookup table measures it to kurbo's value.
    let pts: Vec<_> = (0..=9)
        .map(|i| {
            let a = f64::from(i).to_radians() * 10.0;
            Point2::new(3.0 * a.cos(), 3.0 * a.sin())
        })
        .collect();
    let s = Spline::fit(&pts, 90f64.to_radians(), 180f64.to_radians()).unwrap();
    let t = ArcLengthTable::new(&s, 1e-12).unwrap();
    let exact = 3.0 * 90f64.to_radians();
    assert!(
        (t.total_length() - exact).abs() < 1e-4 * exact,
        "{}",
        t.total_length()
    );
    let k: f64 = s
        .segments()
        .iter()
        .map(|b| kurbo_bez(b).arclen(1e-12))
        .sum();
    assert!((t.total_length() - k).abs() < 1e-10);
}

#[test]
fn equidistant_anchors_have_equal_gaps_by_kurbo() {
    // Measure the gaps of the reproduced anchors with kurbo, independent of our table.
    let pts: Vec<_> = [
        (0.0, 0.0),
        (1.0, 0.2),
        (2.0, 1.5),
        (2.2, 3.0),
        (4.0, 3.1),
        (5.0, 1.0),
    ]
    .iter()
    .map(|&(x, y)| Point2::new(x, y))
    .collect();
    let s = Spline::fit(&pts, 0.0, -1.2).unwrap();
    let t = ArcLengthTable::new(&s, c2path::DEFAULT_ACCURACY).unwrap();
    let h = 0.8;
    let anchors = equidistant_points(&t, h).unwrap();
    let total: f64 = s
        .segments()
        .iter()
        .map(|b| kurbo_bez(b).arclen(1e-12))
        .sum();
    let m = (total / h).ceil() as usize;
    assert_eq!(anchors.len(), m + 1);
    assert_eq!(anchors[0], pts[0]);
    assert_eq!(*anchors.last().unwrap(), *pts.last().unwrap());
    // kurbo arc length from the start to each anchor, located by projecting on the segment
    // found by the table
    for (i, a) in anchors.iter().enumerate().skip(1).take(m - 1) {
        let (seg, u) = t.locate(total * i as f64 / m as f64);
        assert!((s.segments()[seg].eval(u) - a).norm() < 1e-12);
        let before: f64 = s.segments()[..seg]
            .iter()
            .map(|b| kurbo_bez(b).arclen(1e-12))
            .sum();
        let part = kurbo_bez(&s.segments()[seg].subsegment(0.0, u)).arclen(1e-12);
        let expect = total * i as f64 / m as f64;
        assert!(
            ((before + part) - expect).abs() <= 1e-6 * (total / m as f64),
            "anchor {i}"
        );
    }
    let _ = Vector2::<f64>::zeros();
}

/// eq. 11–14 solved by the plain Thomas algorithm over the whole system (the textbook
/// forward elimination and back substitution, with a buffer of n): the inner derivatives D_v.
fn thomas_derivatives(p: &[Point2<f64>], hs: f64, hg: f64) -> Vec<Vector2<f64>> {
    let n = p.len() - 1;
    let d0 = heading_vector(hs) * (p[1] - p[0]).norm();
    let dn = heading_vector(hg) * (p[n] - p[n - 1]).norm();
    let m = n - 1;
    let (mut c, mut d) = (vec![0.0; m + 1], vec![Vector2::zeros(); m + 1]);
    for v in 1..=m {
        let mut r = (p[v + 1] - p[v - 1]) * 3.0;
        if v == 1 {
            r -= d0;
        }
        if v == m {
            r -= dn;
        }
        let denom = 4.0 - c[v - 1];
        c[v] = 1.0 / denom;
        d[v] = (r - d[v - 1]) / denom;
    }
    let mut out = vec![Vector2::zeros(); n + 1];
    out[0] = d0;
    out[n] = dn;
    // D_n is already on the right-hand side of the last equation: x_m = d′_m.
    for v in (1..=m).rev() {
        out[v] = if v == m {
            d[v]
        } else {
            d[v] - out[v + 1] * c[v]
        };
    }
    out
}

#[test]
fn long_fits_equal_a_plain_thomas_solve() {
    // Long fits (beyond the 15 anchors of the dense oracle) with anchors whose spacing swings
    // over twelve orders of magnitude, and 180° turn-backs (r_v = 0); the lengths straddle
    // the solver's blocks of 512 unknowns and their 64-unknown lookahead.
    let mut rng = fastrand::Rng::with_seed(0x9e37_79b9_7f4a_7c15);
    let mut rand = move || rng.f64();
    for n in [
        100, 511, 512, 513, 514, 576, 577, 578, 1023, 1024, 1025, 3000, 5000,
    ] {
        let mut p = vec![Point2::new(0.0, 0.0)];
        while p.len() <= n {
            let last = *p.last().unwrap();
            let k = p.len();
            let step = match k % 7 {
                0 => 1e-6,
                3 => 1e6,
                _ => 0.1 + rand(),
            };
            let a = rand() * std::f64::consts::TAU;
            let q = if k % 11 == 0 && k >= 2 {
                p[k - 2] // turn back onto the previous anchor
            } else {
                last + Vector2::new(a.cos(), a.sin()) * step
            };
            p.push(q);
        }
        let s = Spline::fit(&p, 0.7, -2.0).unwrap();
        let want = thomas_derivatives(&p, 0.7, -2.0);
        for (v, seg) in s.segments().iter().enumerate() {
            let (dv, dw) = (seg.deriv(0.0), seg.deriv(1.0));
            // Rounding errors are relative to the nearby derivatives (their influence decays
            // by 2 − √3 per anchor), not to the local one, which may be 10¹² times smaller.
            let near = &want[v.saturating_sub(40)..(v + 41).min(want.len())];
            let scale = 1.0 + near.iter().map(|d| d.norm()).fold(0.0, f64::max);
            assert!(
                (dv - want[v]).norm() <= 1e-12 * scale,
                "n {n}, D_{v}: {dv} vs {} (scale {scale})",
                want[v]
            );
            assert!(
                (dw - want[v + 1]).norm() <= 1e-12 * scale,
                "n {n}, D_{}: {dw} vs {} (scale {scale})",
                v + 1,
                want[v + 1]
            );
        }
    }
}
