//! The 8-point Gauss–Legendre rule, once: its nodes and weights and ∫|B′(u)| du of a cubic.

use super::bezier::CubicBezier;

/// Nodes of the 8-point Gauss–Legendre rule on [−1, 1], positive half (the rule is symmetric):
/// the roots of P₈, computed to 25 digits (mpmath; Abramowitz & Stegun table 25.4 agrees) and
/// correctly rounded to f64: 0.1834346424956498049394761, 0.5255324099163289858177390,
/// 0.7966664774136267395915539, 0.9602898564975362316835609.
const NODES: [f64; 4] = [
    0.183_434_642_495_649_8,
    0.525_532_409_916_329,
    0.796_666_477_413_626_7,
    0.960_289_856_497_536_3,
];

/// The weights of [`NODES`], `2 / ((1 − x²) P₈′(x)²)`, likewise correctly rounded from
/// 0.3626837833783619829651504, 0.3137066458778872873379622, 0.2223810344533744705443560,
/// 0.1012285362903762591525314.
const WEIGHTS: [f64; 4] = [
    0.362_683_783_378_362,
    0.313_706_645_877_887_27,
    0.222_381_034_453_374_48,
    0.101_228_536_290_376_26,
];

/// `∫_a^b |B′(u)| du`, the arc length of `seg` over `[a, b]` (the paper's eq. 15), by the
/// 8-point Gauss–Legendre rule: exact where |B′| is a polynomial of degree ≤ 15.
pub(crate) fn gauss_length(seg: &CubicBezier, a: f64, b: f64) -> f64 {
    let (mid, half) = (0.5 * (a + b), 0.5 * (b - a));
    let mut sum = 0.0;
    for (x, w) in NODES.iter().zip(WEIGHTS) {
        sum += w * (seg.deriv(mid - half * x).norm() + seg.deriv(mid + half * x).norm());
    }
    sum * half
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;

    #[test]
    fn gauss_legendre_is_exact_for_degree_15() {
        // ∫₀¹ |B′| for a straight uniform line is its length; the rule's weights sum to 2.
        assert!((WEIGHTS.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        let moment = |k: i32| {
            NODES
                .iter()
                .zip(WEIGHTS)
                .map(|(x, w)| w * (x.powi(k) + (-x).powi(k)))
                .sum::<f64>()
        };
        for k in (0..16).step_by(2) {
            assert!((moment(k) - 2.0 / f64::from(k + 1)).abs() < 1e-14, "x^{k}");
        }
    }

    #[test]
    fn length_of_a_uniform_line() {
        // B(u) = (3u, 4u): |B′| = 5, so every interval has length 5 (b − a).
        let p = |t: f64| Point2::new(3.0 * t, 4.0 * t);
        let line = CubicBezier::new(p(0.0), p(1.0 / 3.0), p(2.0 / 3.0), p(1.0));
        assert!((gauss_length(&line, 0.0, 1.0) - 5.0).abs() < 1e-14);
        assert!((gauss_length(&line, 0.25, 0.75) - 2.5).abs() < 1e-14);
    }
}
