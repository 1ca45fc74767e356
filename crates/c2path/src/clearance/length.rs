//! Arc lengths along the checked curve: adaptive Gauss–Legendre quadrature of |B′(u)|.

use crate::curve::CubicBezier;

/// Relative accuracy of the local Gauss–Legendre arc length.
const ARCLEN_RELATIVE_ACCURACY: f64 = 1e-12;

/// 8-point Gauss–Legendre nodes on [−1, 1] (positive half) and their weights.
const GL_NODES: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_2,
];
const GL_WEIGHTS: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_3,
    0.222_381_034_453_374_5,
    0.101_228_536_290_376_26,
];

fn gauss_legendre(seg: &CubicBezier, a: f64, b: f64) -> f64 {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    let mut sum = 0.0;
    for (x, w) in GL_NODES.iter().zip(GL_WEIGHTS) {
        sum += w * (seg.deriv(mid - half * x).norm() + seg.deriv(mid + half * x).norm());
    }
    sum * half
}

/// Arc length of `seg` between parameters `a ≤ b`, to a relative accuracy of about 10⁻¹².
pub(super) fn arc_length(seg: &CubicBezier, a: f64, b: f64) -> f64 {
    if b <= a {
        return 0.0;
    }
    let tol = ARCLEN_RELATIVE_ACCURACY * seg.control_polygon_length();
    adaptive_arc_length(seg, a, b, gauss_legendre(seg, a, b), tol, 0)
}

fn adaptive_arc_length(seg: &CubicBezier, a: f64, b: f64, whole: f64, tol: f64, depth: u32) -> f64 {
    let m = 0.5 * (a + b);
    let (left, right) = (gauss_legendre(seg, a, m), gauss_legendre(seg, m, b));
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

    #[test]
    fn gauss_legendre_is_exact_for_degree_15() {
        // ∫₀¹ |B′| for a straight uniform line is its length; the rule's weights sum to 2.
        assert!((GL_WEIGHTS.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        let moment = |k: i32| {
            GL_NODES
                .iter()
                .zip(GL_WEIGHTS)
                .map(|(x, w)| w * (x.powi(k) + (-x).powi(k)))
                .sum::<f64>()
        };
        for k in (0..16).step_by(2) {
            assert!((moment(k) - 2.0 / f64::from(k + 1)).abs() < 1e-14, "x^{k}");
        }
    }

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
