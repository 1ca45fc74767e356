//! Anchors given directly to the fit, then the arc-length table, equidistant resampling,
//! sampling and max |κ| with arbitrary accuracies.
//!
//! Invariant: a typed error, or a curve that interpolates the anchors, leaves and enters along
//! the headings and is C², whose reported max |κ| is never below |κ| anywhere on it (checked
//! at 65 points a segment, where f64 evaluates κ to better than 10⁻¹¹); never a panic, hang or
//! huge allocation.
#![no_main]

use c2path::nalgebra::Point2;
use c2path::{ArcLengthTable, Spline, equidistant_points, sample};
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;

mod num;

/// A number: usually a nice `i8` scaled by this target, sometimes any f64.
type Num = num::Num<i8>;

#[derive(Arbitrary, Debug)]
struct Input {
    anchors: Vec<(Num, Num)>,
    start_heading: Num,
    goal_heading: Num,
    accuracy: Num,
    spacing: Num,
    step: Num,
}

fuzz_target!(|input: Input| {
    let anchors: Vec<Point2<f64>> = input
        .anchors
        .iter()
        .map(|&(x, y)| Point2::new(x.get(|v| v / 4.0), y.get(|v| v / 4.0)))
        .collect();
    let angle = |v: f64| v * std::f64::consts::PI / 64.0;
    let (sh, gh) = (
        input.start_heading.get(angle),
        input.goal_heading.get(angle),
    );
    let Ok(spline) = Spline::fit(&anchors, sh, gh) else {
        return;
    };
    assert_eq!(spline.anchors(), anchors);
    let segs = spline.segments();
    let scale = anchors.iter().map(|p| p.coords.amax()).fold(1.0, f64::max);
    for w in segs.windows(2) {
        let d1 = (w[0].deriv(1.0) - w[1].deriv(0.0)).norm();
        let d2 = (w[0].deriv2(1.0) - w[1].deriv2(0.0)).norm();
        let dscale = scale
            .max(w[0].deriv(1.0).amax())
            .max(w[0].deriv2(1.0).amax());
        assert!(d1 <= 1e-9 * dscale, "C1 gap {d1} at scale {dscale}");
        assert!(d2 <= 1e-6 * dscale, "C2 gap {d2} at scale {dscale}");
    }
    // The end tangents point along the headings (eq. 12–14), as far as the coordinates can
    // say: the control point chord/3 from the end is rounded to the grid of its coordinates
    // (two anchors 2.5·10⁻⁸ m apart at x = −8577 m leave its direction 2·10⁻⁴ rad off).
    for (d, hd) in [
        (segs[0].deriv(0.0), sh),
        (segs[segs.len() - 1].deriv(1.0), gh),
    ] {
        let u = d.normalize();
        let tol = 1e-6 + 8.0 * f64::EPSILON * scale / (d.norm() / 3.0);
        assert!(
            (u.x - hd.cos()).abs() < tol && (u.y - hd.sin()).abs() < tol,
            "end tangent {u:?} against heading {hd} (tolerance {tol})"
        );
    }
    let k = spline.max_abs_curvature_at();
    assert!(!k.value.is_nan() && k.value >= 0.0 && k.segment < segs.len());
    for seg in segs {
        let m = seg.max_abs_curvature().value;
        assert!(
            m <= k.value,
            "a segment's max {m} above the curve's {}",
            k.value
        );
        never_below(seg, m);
    }
    let acc = input.accuracy.get(|v| 10f64.powf(v / 8.0));
    let Ok(table) = ArcLengthTable::new(&spline, acc) else {
        return;
    };
    let total = table.total_length();
    assert!(total.is_finite() && total >= 0.0);
    if let Ok(points) = equidistant_points(&table, input.spacing.get(|v| v.abs() / 8.0)) {
        assert_eq!(points.first(), anchors.first());
        assert_eq!(points.last(), anchors.last());
    }
    if let Ok(samples) = sample(&spline, &table, input.step.get(|v| v.abs() / 16.0)) {
        for s in samples {
            assert!(s.s.is_finite() && s.x.is_finite() && s.y.is_finite());
            assert!(!s.curvature.is_nan());
        }
    }
});

/// |κ| at 65 points of `seg` (f64, from the control points) is at most `max` (10⁻⁹ relative),
/// wherever that evaluation is well conditioned: the control polygon's differences at least
/// 10⁻² of its coordinates, |B′| at least 10⁻² of them, |B″| at least 10⁻⁴ of them (B″ is a
/// second difference of the control points, rounded to about 24 ε of their coordinates: a
/// straight segment 45° from (−8577.5, −8577.5) to the origin had a B″ of rounding alone and
/// κ ≈ 7·10⁻¹⁶ 1/m, evaluated 4·10⁻⁵ apart by the two formulas), and B′ × B″ not cancelling
/// by more than 10⁴ (then κ is within about 10⁻¹¹ of the exact curve's).
fn never_below(seg: &c2path::CubicBezier, max: f64) {
    let p = seg.points;
    let scale = p.iter().map(|q| q.coords.amax()).fold(0.0, f64::max);
    let size = p
        .windows(2)
        .map(|w| (w[1] - w[0]).amax())
        .fold(0.0, f64::max);
    if !(size > 1e-2 * scale) || !scale.is_finite() {
        return;
    }
    for j in 0..=64 {
        let u = f64::from(j) / 64.0;
        let (d1, d2) = (seg.deriv(u), seg.deriv2(u));
        let cross = d1.perp(&d2).abs();
        let speed = d1.norm();
        let kappa = cross / (speed * speed * speed);
        let cancel = speed * d2.norm() / cross;
        if kappa.is_finite() && cancel < 1e4 && speed > 1e-2 * size && d2.norm() > 1e-4 * scale {
            assert!(
                kappa <= max * (1.0 + 1e-9),
                "|κ({u})| = {kappa} above the max {max}"
            );
        }
    }
}
