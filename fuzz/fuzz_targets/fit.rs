//! Anchors given directly to the fit, then the arc-length table, equidistant resampling,
//! sampling and max |κ| with arbitrary accuracies.
//!
//! Invariant: a typed error, or a curve that interpolates the anchors, leaves and enters along
//! the headings and is C²; never a panic, hang or huge allocation.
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
    // The end tangents point along the headings (eq. 12–14).
    for (d, hd) in [
        (segs[0].deriv(0.0), sh),
        (segs[segs.len() - 1].deriv(1.0), gh),
    ] {
        let u = d.normalize();
        assert!((u.x - hd.cos()).abs() < 1e-6 && (u.y - hd.sin()).abs() < 1e-6);
    }
    let k = spline.max_abs_curvature_at();
    assert!(!k.value.is_nan() && k.value >= 0.0 && k.segment < segs.len());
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
