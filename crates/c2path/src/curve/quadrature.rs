//! The 8-point Gauss–Legendre rule, once: its nodes and weights and ∫|B′(u)| du of a cubic;
//! and the 4-point rule with an a-priori error bound, for the short intervals of a walk.

use nalgebra::Vector2;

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

/// The nodes and weights of the 3-point Gauss–Legendre rule on [−1, 1] (√(3/5); 5/9, 8/9).
const GAUSS3: [(f64, f64); 3] = [
    (-0.774_596_669_241_483_4, 5.0 / 9.0),
    (0.0, 8.0 / 9.0),
    (0.774_596_669_241_483_4, 5.0 / 9.0),
];

/// `∫_a^b |B′(u)| du` (eq. 15) by the 3-point Gauss–Legendre rule (exact where |B′| is a
/// polynomial of degree ≤ 5, so for a straight segment), without an error bound: for the
/// quick samples of decisions, not the plan's arc lengths.
pub(crate) fn gauss3_length(seg: &CubicBezier, a: f64, b: f64) -> f64 {
    let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
    h * GAUSS3
        .iter()
        .map(|&(x, w)| w * seg.deriv(m + h * x).norm())
        .sum::<f64>()
}

/// A shorter Gauss–Legendre rule for [`short_length_at`]: its nodes on [−1, 1] (positive half;
/// a 0 node has half its weight here, as it is counted twice), the Bernstein ellipse E_ρ
/// (foci at the interval's ends) inside which |B′| must be analytic, and the rule's error
/// bound relative to the arc length there.
struct ShortRule {
    nodes: &'static [f64],
    weights: &'static [f64],
    /// The semi-major axis (ρ + 1/ρ)/2 of E_ρ, in half-lengths of the interval.
    reach: f64,
    /// The n-point rule's error on [−1, 1] for f analytic in E_ρ with |f| ≤ M is at most
    /// 64 M / (15 (1 − ρ⁻²) ρ²ⁿ) (Trefethen, "Is Gauss quadrature better than
    /// Clenshaw–Curtis?", SIAM Rev. 50 (2008), Thm 4.5). The disk check of [`short_length_at`]
    /// gives M ≤ √1.5 |B′(m)| while the interval's arc length is at least 2h √0.5 |B′(m)|,
    /// so the error is at most that bound · √1.5 / (2 √0.5) of the arc length (rounded up).
    rel_error: f64,
}

/// The 4-point rule with ρ = 50: 64/(15 · 0.9996 · 50⁸) · 0.866 = 9.46e-14. Nodes and weights
/// correctly rounded from 0.3399810435848562648026658, 0.8611363115940525752239465 and
/// 0.6521451548625461426269361, 0.3478548451374538573730639 (Abramowitz & Stegun 25.4).
const GAUSS4: ShortRule = ShortRule {
    nodes: &[0.339_981_043_584_856_26, 0.861_136_311_594_052_6],
    weights: &[0.652_145_154_862_546_1, 0.347_854_845_137_453_85],
    reach: 25.01,
    rel_error: 9.5e-14,
};

/// The 5-point rule with ρ = 20: 64/(15 · 0.9975 · 20¹⁰) · 0.866 = 3.62e-13. Nodes 0,
/// 0.5384693101056830910363144, 0.9061798459386639927976269; weights 128/225,
/// 0.4786286704993664680412915, 0.2369268850561890875142640 (A&S 25.4), correctly rounded.
const GAUSS5: ShortRule = ShortRule {
    nodes: &[0.0, 0.538_469_310_105_683_1, 0.906_179_845_938_664],
    weights: &[
        0.5 * 0.568_888_888_888_888_9,
        0.478_628_670_499_366_47,
        0.236_926_885_056_189_08,
    ],
    reach: 10.025,
    rel_error: 3.7e-13,
};

/// |B′(m + t)|² = q(t) about a point m, as the sizes of its coefficients: B′(m + t) =
/// d1 + d2 t + c t² exactly (B′ is quadratic), so q(t) = |d1|² + 2 d1·d2 t +
/// (|d2|² + 2 d1·c) t² + 2 d2·c t³ + |c|² t⁴.
struct Quartic {
    q0: f64,
    /// |q₁| … |q₄|.
    q: [f64; 4],
}

impl Quartic {
    #[inline]
    fn new(d1: Vector2<f64>, d2: Vector2<f64>, c: Vector2<f64>) -> Self {
        Quartic {
            q0: d1.norm_squared(),
            q: [
                2.0 * d1.dot(&d2).abs(),
                (d2.norm_squared() + 2.0 * d1.dot(&c)).abs(),
                2.0 * d2.dot(&c).abs(),
                c.norm_squared(),
            ],
        }
    }

    /// True if the disk |t| ≤ r provably holds no zero of q: Σ_{j≥1} |q_j| r^j ≤ q₀/2, so
    /// |q − q₀| ≤ q₀/2 there, √q is analytic with |√q| ≤ √(1.5 q₀), and on the real line
    /// |B′| ≥ √(0.5 q₀).
    #[inline]
    fn analytic_within(&self, r: f64) -> bool {
        let q = &self.q;
        r * (q[0] + r * (q[1] + r * (q[2] + r * q[3]))) <= 0.5 * self.q0
    }
}

/// The 8-point rule's error bound relative to the arc length where |B′| is analytic on the
/// Bernstein ellipse with ρ = 8 (the disk of [`GAUSS8_REACH`] half-lengths about the
/// interval's midpoint): 64/(15 (1 − 8⁻²) 8¹⁶) · √1.5 / (2 √0.5) = 1.334e-14, rounded up
/// (Trefethen's Thm 4.5 as for [`ShortRule::rel_error`]).
pub(crate) const GAUSS8_REL_ERROR: f64 = 1.34e-14;

/// (8 + 1/8)/2: the semi-major axis of E₈ in half-lengths of the interval.
const GAUSS8_REACH: f64 = 4.0625;

/// True if [`gauss_length`] of `seg` over `[a, b]` is proven within [`GAUSS8_REL_ERROR`] of
/// the arc length (relative): |B′| has no zero near the interval (see `Quartic`). `c` is
/// ½B‴ of the segment.
pub(crate) fn gauss_length_is_proven(seg: &CubicBezier, c: Vector2<f64>, a: f64, b: f64) -> bool {
    let m = 0.5 * (a + b);
    Quartic::new(seg.deriv(m), seg.deriv2(m), c).analytic_within(GAUSS8_REACH * 0.5 * (b - a).abs())
}

/// [`short_length_at`] with B′ and B″ at the midpoint evaluated (the tests' form).
#[cfg(test)]
pub(crate) fn short_length(
    seg: &CubicBezier,
    c: Vector2<f64>,
    a: f64,
    b: f64,
) -> (f64, Option<f64>) {
    let m = 0.5 * (a + b);
    short_length_at(seg, c, a, b, seg.deriv(m), seg.deriv2(m))
}

/// `∫_a^b |B′(u)| du` (eq. 15) over a short interval, and a bound on its error relative to
/// its absolute value (`None`: no bound, the 8-point [`gauss_length`] was used). `d1`, `d2`
/// are B′ and B″ at the midpoint m (the walker has them from the Taylor expansion of the
/// point it measures from, exact for the cubic up to rounding).
///
/// With t = u − m about the midpoint, |B′|² = q(t) is a quartic. Where the disk
/// |t| ≤ reach · h provably holds no zero of q (Σ_{j≥1} |q_j| r^j ≤ q₀/2, so |q − q₀| ≤ q₀/2
/// and Re q > 0 there), |B′| = √q is analytic on the Bernstein ellipse inside it and at most
/// √(1.5 q₀): the 4-point rule (ρ = 50) or else the 5-point rule (ρ = 20) then has the
/// bound [`ShortRule::rel_error`]. Else (a sharp bend within a few interval lengths) the
/// 8-point rule. `a > b` gives the negated length. `c` is ½B‴ of the segment.
#[inline]
pub(crate) fn short_length_at(
    seg: &CubicBezier,
    c: Vector2<f64>,
    a: f64,
    b: f64,
    d1: Vector2<f64>,
    d2: Vector2<f64>,
) -> (f64, Option<f64>) {
    let h = 0.5 * (b - a);
    let q = Quartic::new(d1, d2, c);
    for rule in [&GAUSS4, &GAUSS5] {
        if q.analytic_within(rule.reach * h.abs()) {
            // B′ at the nodes m ± h x from its expansion about m.
            let mut sum = 0.0;
            for (x, w) in rule.nodes.iter().zip(rule.weights) {
                let (even, odd) = (d1 + c * (h * x * h * x), d2 * (h * x));
                sum += w * ((even - odd).norm() + (even + odd).norm());
            }
            return (sum * h, Some(rule.rel_error));
        }
    }
    (gauss_length(seg, a, b), None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;

    /// A random cubic in [−2, 2]², and its ½B‴.
    fn random_cubic(rng: &mut fastrand::Rng) -> CubicBezier {
        let mut p = || Point2::new(rng.f64() * 4.0 - 2.0, rng.f64() * 4.0 - 2.0);
        CubicBezier::new(p(), p(), p(), p())
    }

    fn half_jerk(seg: &CubicBezier) -> Vector2<f64> {
        (seg.deriv2(1.0) - seg.deriv2(0.0)) * 0.5
    }

    /// The 8-point rule summed over `pieces` equal pieces of [a, b]: exact to rounding for
    /// the short pieces of the tests.
    fn oracle(seg: &CubicBezier, a: f64, b: f64, pieces: i32) -> f64 {
        let t = |i: i32| a + (b - a) * f64::from(i) / f64::from(pieces);
        (0..pieces).map(|i| gauss_length(seg, t(i), t(i + 1))).sum()
    }

    /// The cusp of (0,0),(1,1),(0,1),(1,0): B′(½) = 0.
    fn cusp() -> CubicBezier {
        CubicBezier::new(
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 1.0),
            Point2::new(0.0, 1.0),
            Point2::new(1.0, 0.0),
        )
    }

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

    /// The short rules meet their bound (oracle: the 8-point rule on sixteenths of the
    /// interval, exact to rounding there) on random cubics and intervals of 10⁻⁶ … 10⁻¹ of
    /// the parameter range; they are taken on most short intervals of a smooth curve, and
    /// refused next to a cusp.
    #[test]
    fn short_rules_meet_their_bound() {
        let mut rng = fastrand::Rng::with_seed(15);
        let mut bounded = 0;
        let cases = 20_000;
        for _ in 0..cases {
            let seg = random_cubic(&mut rng);
            let c = half_jerk(&seg);
            let len = 10f64.powf(-1.0 - 5.0 * rng.f64());
            let a = rng.f64() * (1.0 - len);
            let (a, b) = if rng.bool() {
                (a, a + len)
            } else {
                (a + len, a)
            };
            let (l, bound) = short_length(&seg, c, a, b);
            let oracle = oracle(&seg, a, b, 16);
            let Some(rel) = bound else {
                // No bound: the 8-point rule over the whole interval.
                assert_eq!(l, gauss_length(&seg, a, b));
                continue;
            };
            bounded += 1;
            assert!(
                (l - oracle).abs() <= (rel + 16.0 * f64::EPSILON) * oracle.abs(),
                "{seg:?} [{a}, {b}]: {l} vs {oracle} (bound {rel})"
            );
        }
        assert!(bounded > cases * 3 / 4, "{bounded} of {cases}");
        // The cusp's B′(½) = 0 lies within reach of [0.49, 0.51].
        let cusp = cusp();
        let c = half_jerk(&cusp);
        assert_eq!(short_length(&cusp, c, 0.49, 0.51).1, None);
        assert!(short_length(&cusp, c, 0.1, 0.1001).1.is_some());
    }

    /// Where `gauss_length_is_proven`, the 8-point rule is within its bound (oracle: the
    /// 8-point rule on 64ths of the interval) on random cubics and intervals of 10⁻³ … 1 of
    /// the parameter range, near-cusps among them; most of the table's eighths of a smooth
    /// segment are proven, and an interval around a cusp is not.
    #[test]
    fn the_eight_point_bound_holds_where_proven() {
        let mut rng = fastrand::Rng::with_seed(29);
        let (mut proven, cases) = (0, 20_000);
        for case in 0..cases {
            let mut seg = random_cubic(&mut rng);
            if case % 4 == 0 {
                // Near-cusps: the inner control points crossed close to each other.
                seg.points[2] = seg.points[1] + (seg.points[0] - seg.points[3]) * 0.3;
            }
            let c = half_jerk(&seg);
            let len = 10f64.powf(-3.0 * rng.f64());
            let a = rng.f64() * (1.0 - len);
            let b = a + len;
            if !gauss_length_is_proven(&seg, c, a, b) {
                continue;
            }
            proven += 1;
            let l = gauss_length(&seg, a, b);
            let oracle = oracle(&seg, a, b, 64);
            assert!(
                (l - oracle).abs() <= (GAUSS8_REL_ERROR + 64.0 * f64::EPSILON) * oracle,
                "{seg:?} [{a}, {b}]: {l} vs {oracle}"
            );
        }
        assert!(proven > cases / 4, "{proven} of {cases}");
        // The eighths of a gentle arc-like segment are all proven.
        let arc = CubicBezier::new(
            Point2::new(0.0, 0.0),
            Point2::new(0.2, 0.0),
            Point2::new(0.4, 0.05),
            Point2::new(0.55, 0.2),
        );
        let c = half_jerk(&arc);
        for i in 0..8 {
            let (a, b) = (f64::from(i) / 8.0, f64::from(i + 1) / 8.0);
            assert!(gauss_length_is_proven(&arc, c, a, b), "eighth {i}");
        }
        let cusp = cusp();
        let c = half_jerk(&cusp);
        assert!(!gauss_length_is_proven(&cusp, c, 0.375, 0.5));
        assert!(!gauss_length_is_proven(&cusp, c, 0.5, 0.625));
    }
}
