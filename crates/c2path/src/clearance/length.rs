//! Arc lengths along the checked curve: adaptive Gauss–Legendre quadrature of |B′(u)|.

use crate::curve::{CubicBezier, gauss_length};

/// Relative accuracy of the local Gauss–Legendre arc length.
const ARCLEN_RELATIVE_ACCURACY: f64 = 1e-12;

/// Arc length of `seg` between parameters `a ≤ b`, to a relative accuracy of about 10⁻¹².
pub(super) fn arc_length(seg: &CubicBezier, a: f64, b: f64) -> f64 {
    if b <= a {
        return 0.0;
    }
    let tol = ARCLEN_RELATIVE_ACCURACY * seg.control_polygon_length();
    adaptive_arc_length(seg, a, b, gauss_length(seg, a, b), tol, 0)
}

/// `∫_a^b |B′(u)| du` by adaptive bisection: the halves are accepted when their sum agrees with
/// `whole` (the rule on `[a, b]`) to `tol`, which halves with each level (the classic adaptive
/// quadrature test).
fn adaptive_arc_length(seg: &CubicBezier, a: f64, b: f64, whole: f64, tol: f64, depth: u32) -> f64 {
    let m = 0.5 * (a + b);
    let (left, right) = (gauss_length(seg, a, m), gauss_length(seg, m, b));
    // Only a zero of B′ (a kink of |B′|) makes this recurse deeply, and only around it.
    if depth >= 30 || (left + right - whole).abs() <= tol {
        left + right
    } else {
        adaptive_arc_length(seg, a, m, left, 0.5 * tol, depth + 1)
            + adaptive_arc_length(seg, m, b, right, 0.5 * tol, depth + 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(100))]

        #[test]
        fn arc_length_matches_kurbo(c in proptest::collection::vec(-5.0..5.0f64, 8), u in 0.0..1.0f64) {
            use kurbo::ParamCurveArclen;
            let b = CubicBezier::new(
                Point2::new(c[0], c[1]), Point2::new(c[2], c[3]),
                Point2::new(c[4], c[5]), Point2::new(c[6], c[7]),
            );
            let k = kurbo::CubicBez::new((c[0], c[1]), (c[2], c[3]), (c[4], c[5]), (c[6], c[7]));
            let want = k.arclen(1e-11);
            prop_assert!((arc_length(&b, 0.0, 1.0) - want).abs() < 1e-9 * (1.0 + want));
            let want = kurbo::ParamCurve::subsegment(&k, 0.0..u).arclen(1e-11);
            prop_assert!((arc_length(&b, 0.0, u) - want).abs() < 1e-9 * (1.0 + want));
        }
    }

    #[test]
    fn arc_length_through_a_cusp() {
        // B(u) = (0,0),(1,0),(0,0),(1,0)... use a symmetric cusp: P1 = P2 gives B′(1/2) = 0
        // when P0 = P3. Its length equals kurbo's.
        use kurbo::ParamCurveArclen;
        let [p0, p1, p2, p3] = [(0.0, 0.0), (2.0, 1.0), (2.0, 1.0), (0.0, 0.0)];
        let points = [p0, p1, p2, p3].map(|(x, y)| Point2::new(x, y));
        let b = CubicBezier { points };
        let k = kurbo::CubicBez::new(p0, p1, p2, p3);
        assert!((arc_length(&b, 0.0, 1.0) - k.arclen(1e-12)).abs() < 1e-9);
    }
}
