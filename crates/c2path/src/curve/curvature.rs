//! The exact max |κ| of a cubic segment: κ = (B′×B″)/|B′|³ peaks where N = (B′×B‴)|B′|² − 3(B′×B″)(B′·B″) = 0.

// # The method
//
// Write `B′ = 3d`, `d(u) = Σ Dᵢ bᵢ²(u)` with `Dᵢ = Pᵢ₊₁ − Pᵢ` (a quadratic), so that
// `B″ = 3d′`, `B‴ = 3d″` and
//
//   κ = c / (3 f^{3/2}),   c = d × d′ (a quadratic),   f = |d|² (a quartic),
//   κ′ = N / (6 f^{5/2}),  N = 2c′f − 3cf′,
//
// where `c′ = d × d″` and `f′ = 2 d·d′`: N is 2/81 of (B′×B‴)|B′|² − 3(B′×B″)(B′·B″), of
// degree ≤ 5 (`c′` is linear, `c f′` quintic). Max |κ| on [0, 1] is at u = 0, u = 1 or a root
// of N; the ends have closed forms, κ(0) = 2 D₀×D₁ / (3|D₀|³), κ(1) = 2 D₁×D₂ / (3|D₂|³).
//
// ## Isolation: Bernstein subdivision (Lane & Riesenfeld 1981; Mourrain & Pavone 2009)
// N is built in the Bernstein basis of degree 5 on [0, 1] from the control points (better
// conditioned than the power basis for roots in [0, 1], Farouki & Rajan 1987), and its real
// roots there are isolated by recursive de Casteljau subdivision: an interval whose six
// coefficients share a sign holds no root (convex hull property), and one whose coefficient
// sequence has exactly one sign change holds exactly one simple root (Descartes' rule for the
// Bernstein basis, from variation diminishing). Chosen over Sturm sequences and power-basis
// Descartes because (1) it needs no leading coefficient, and the degree of N drops for lines,
// parabolas and symmetric segments; (2) every decision is a sign test of a coefficient whose
// rounding error is bounded (`tau`), so an interval is discarded only when N certainly has no
// root in it: no root is lost to rounding; (3) it allocates nothing (a fixed stack of at most
// 54 intervals). Split points avoid roots of N (½, else ⅜, ⅝, ¼, ¾: a symmetric segment has
// its extremum at ½) and stay on the 2⁻⁵³ grid, so that interval ends are exact.
//
// Near a cusp the coefficients are ill-conditioned: they are O(|D|⁴) while N is O(m |D|³)
// there (m = min |d|). An interval that the subdivided coefficients cannot decide gets fresh
// coefficients from the sub-segment on that interval, computed from blossoms of d, d′ and d″
// (each within a few ulps of |D|, no differences of nearly equal local values), which brings
// the error down to the local scale.
//
// ## Polishing
// Each isolated root is refined on the 2⁻⁵³ grid (where 1 − u is exact) by safeguarded Newton
// (Numerical Recipes' rtsafe) on N evaluated directly, c and c′ from the double-double cross
// products of the polygon (so that nearly straight segments keep their relative accuracy),
// f and f′ from d and d′, with a running error bound: a point moves the bracket only when the
// sign of N there is certain, and the polish ends with a bracket [lo, hi] on whose ends N has
// certified opposite signs (probing outwards from the noise band of N).
//
// ## The bound (why the result is never below the true maximum)
// * Evaluation: |κ| at the polished root is bounded above by (|c| + e_c) / (3 (f − e_f)^{3/2}),
//   the errors from a forward error analysis (Higham, *Accuracy and Stability of Numerical
//   Algorithms*, ch. 3). When that bound is looser than 10⁻¹² relative (near cusps,
//   `|D|/|d| ≳ 10³`), c and f are recomputed in double-double arithmetic (Joldes, Muller &
//   Popescu 2017, error ≤ 5u² per operation) from the exact differences `Dᵢ` (TwoSum), which
//   leaves about 10 ulps. The differences are exact, so the accuracy does not depend on how far
//   the segment is from the origin.
// * Location: N has a zero in [lo, hi] (width w), so |N| ≤ L w there (L bounds |N′|) and |κ|
//   exceeds its value at the polished point by at most L w² / (6 f_min^{5/2}), which is added;
//   f_min is the larger of two lower bounds of |d|² on [lo, hi]: from |d(u)| and a bound on
//   |d′|, and the distance from the origin to the hull of d's control points there. With
//   w ≈ 10⁻¹⁴ this is far below one ulp except at extreme near-cusps.
// * Intervals that cannot be decided down to 2⁻⁵⁰ (multiple roots, noise) are bounded over
//   their whole width: |κ′| ≤ max|N| / (6 f_min^{5/2}), max|N| from the convex hull of their
//   coefficients.
// * A bound whose f_min is not certainly positive means that B′ may vanish there: a cusp, +∞.
//
// Measured against an independent search (the tests' oracle: 10⁴ samples, golden refinement,
// zooms at speed minima, double-double κ; 19 000 random segments): never below; relative
// excess median 2·10⁻¹⁵, ≤ 10⁻¹² on ordinary segments and near-cusps down to min |B′| = 10⁻⁸
// of the polygon, ≤ 2·10⁻¹¹ on nearly collinear reversals, ≤ 1.4·10⁻⁹ at 10⁻¹⁰…10⁻⁸.

use super::bezier::CubicBezier;

/// The largest |κ| on one segment and where it is.
///
/// See [`CubicBezier::max_abs_curvature`] for what `value` bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct CurvatureMax {
    /// An upper bound of max |κ| over `u ∈ [0, 1]` (1/m), above it by ~10⁻¹⁵ relative (at
    /// most ~10⁻¹², see [`CubicBezier::max_abs_curvature`]); `+∞` at a cusp.
    pub value: f64,
    /// The parameter `u ∈ [0, 1]` at which |κ| reaches `value` (to the accuracy above).
    pub u: f64,
}

/// The largest |κ| along a spline and where it is.
///
/// See [`CubicBezier::max_abs_curvature`] for what `value` bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SplineCurvatureMax {
    /// An upper bound of max |κ| over the whole curve (1/m); `+∞` at a cusp.
    pub value: f64,
    /// The index of the segment where it is reached (the first one, on ties).
    pub segment: usize,
    /// The local parameter `u ∈ [0, 1]` of that segment.
    pub u: f64,
}

impl CubicBezier {
    /// The maximum of |κ| over `u ∈ [0, 1]`, computed exactly from the roots of the
    /// derivative's numerator N (see the module source for the method), and where it is.
    ///
    /// # Returns
    /// `value` is never below the true maximum of |κ| on the segment (the curve of these exact
    /// control points): it is rounded up by a margin that covers the rounding error of its
    /// evaluation at the polished root (a forward error bound computed along, so a few ulps
    /// scaled by the conditioning) and the root's location error. Measured against an
    /// independent dense search: ~2·10⁻¹⁵ relative above the maximum (median), at most 10⁻¹²
    /// on ordinary segments and on near-cusps down to min |B′| = 10⁻⁸ max |Pᵢ₊₁ − Pᵢ|, and
    /// nearly straight segments keep that relative accuracy (their cross products are computed
    /// in double-double); sharper near-cusps get a looser bound (10⁻⁹ at min |B′| = 10⁻¹⁰).
    ///
    /// * A straight segment (all control points exactly collinear) gives `0` (even with
    ///   coincident control points), unless its parametrisation reverses direction inside
    ///   the segment: that is a cusp (the heading jumps by π), `+∞`.
    /// * A cusp, `B′(u) = 0` at some `u ∈ [0, 1]` of a curved segment (including a first or
    ///   last control point on its neighbour), gives `+∞`: κ is unbounded near it. So does a
    ///   segment that is a single point, as [`CubicBezier::curvature`] does, and one whose
    ///   min |B′| is within rounding (≈ 10⁻¹⁵ of the polygon) of zero.
    /// * A non-finite control point gives `+∞` at `u = 0`: never NaN.
    ///
    /// `u` is the location of the maximum, on a grid of 2⁻⁵³.
    ///
    /// # Performance
    /// Allocation-free; about 0.1–1 µs per segment (more near a cusp, where the coefficients
    /// are recomputed locally and the final value in double-double arithmetic).
    pub fn max_abs_curvature(&self) -> CurvatureMax {
        match Prepared::new(self) {
            Ok(p) => p.max_abs_curvature(),
            Err(done) => done,
        }
    }
}

/// The unit roundoff of f64, 2⁻⁵³; also the step of the parameter grid.
const U: f64 = f64::EPSILON / 2.0;
/// 2⁵³.
const GRID_INV: f64 = 2.0 / f64::EPSILON;
/// The relative looseness above which a double-double evaluation replaces the f64 one.
const LOOSE: f64 = 1e-12;
/// The finest subdivision: intervals are multiples of 2⁻ᴮ with B ≤ 53 (so that their ends and
/// 1 − ends are exact); undecided intervals at B > 50 are bounded as a whole.
const MAX_BITS: u32 = 50;

type V2 = [f64; 2];

fn cross(a: V2, b: V2) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn dot(a: V2, b: V2) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}

fn abs2(a: V2) -> V2 {
    [a[0].abs(), a[1].abs()]
}

/// |a| within 2u (no `hypot`: the vectors here are normalised, |a| ≤ 3).
fn norm(a: V2) -> f64 {
    (a[0] * a[0] + a[1] * a[1]).sqrt()
}

/// Rounds `u ∈ [0, 1]` to the nearest multiple of 2⁻⁵³, where `1 − u` is exact.
fn snap(u: f64) -> f64 {
    (u.clamp(0.0, 1.0) * GRID_INV).round() / GRID_INV
}

/// 2ᵏ exactly, for k in [−1022, 1023].
fn pow2(k: i32) -> f64 {
    f64::from_bits(((k + 1023) as u64) << 52)
}

/// `x · 2ᵏ` for any k (two exact steps; rounding only where the result is subnormal).
fn mul_pow2(x: f64, k: i32) -> f64 {
    let k = k.clamp(-2100, 2100);
    let h = k / 2;
    x * pow2(h) * pow2(k - h)
}

// ---------------------------------------------------------------------------------------------
// Error-free transformations and double-double arithmetic (Dekker 1971; Joldes, Muller &
// Popescu 2017, Algorithms 6 and 12: relative error ≤ 3u² and ≤ 5u² with an FMA).
// ---------------------------------------------------------------------------------------------

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

/// The exact expansion (x₃, x₂, x₁, x₀) of `(a₁ + a₀) − (b₁ + b₀)`, nonoverlapping, most
/// significant first (Shewchuk 1997, Two-Two-Diff).
fn two_two_diff(a1: f64, a0: f64, b1: f64, b0: f64) -> [f64; 4] {
    let (i, x0) = two_sum(a0, -b0);
    let (j, r0) = two_sum(a1, i);
    let (k, x1) = two_sum(r0, -b1);
    let (x3, x2) = two_sum(j, k);
    [x3, x2, x1, x0]
}

/// The exact sign (−1, 0, 1) of `a·b − c·d`.
fn det_sign(a: f64, b: f64, c: f64, d: f64) -> f64 {
    let (p, e) = two_prod(a, b);
    let (q, f) = two_prod(c, d);
    two_two_diff(p, e, q, f)
        .into_iter()
        .find(|x| *x != 0.0)
        .map_or(0.0, f64::signum)
}

#[derive(Clone, Copy, Debug)]
struct Dd {
    hi: f64,
    lo: f64,
}

impl Dd {
    fn from(x: f64) -> Dd {
        Dd { hi: x, lo: 0.0 }
    }

    fn pair((hi, lo): (f64, f64)) -> Dd {
        let (hi, lo) = fast_two_sum(hi, lo);
        Dd { hi, lo }
    }

    fn add(self, y: Dd) -> Dd {
        let (sh, sl) = two_sum(self.hi, y.hi);
        let (th, tl) = two_sum(self.lo, y.lo);
        let (vh, vl) = fast_two_sum(sh, sl + th);
        Dd::pair((vh, tl + vl))
    }

    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }

    fn sub(self, y: Dd) -> Dd {
        self.add(y.neg())
    }

    fn mul(self, y: Dd) -> Dd {
        let (ch, cl1) = two_prod(self.hi, y.hi);
        let tl1 = self.hi.mul_add(y.lo, self.lo * y.lo);
        let cl2 = self.lo.mul_add(y.hi, tl1);
        Dd::pair((ch, cl1 + cl2))
    }

    fn mul_f(self, y: f64) -> Dd {
        let (ch, cl1) = two_prod(self.hi, y);
        Dd::pair((ch, self.lo.mul_add(y, cl1)))
    }

    fn scale(self, k: i32) -> Dd {
        Dd {
            hi: mul_pow2(self.hi, k),
            lo: mul_pow2(self.lo, k),
        }
    }
}

/// `a × b` for exact vectors `a = ah + al`, `b = bh + bl`, in double-double, and a bound on
/// its error: 8u² (|a_x b_y| + |a_y b_x|) (the high products are exact, the rest is at most
/// 4u of it and rounded twice).
fn cross_dd(ah: V2, al: V2, bh: V2, bl: V2) -> (Dd, f64) {
    let (p, e) = two_prod(ah[0], bh[1]);
    let (q, f) = two_prod(ah[1], bh[0]);
    let (s, t) = two_sum(p, -q);
    let mixed = ah[0] * bl[1] + al[0] * bh[1] - ah[1] * bl[0] - al[1] * bh[0];
    let low = al[0] * bl[1] - al[1] * bl[0];
    let rest = t + ((e - f) + (mixed + low));
    let mag = (ah[0] * bh[1]).abs() + (ah[1] * bh[0]).abs();
    (Dd::pair(two_sum(s, rest)), 8.0 * U * U * mag)
}

// ---------------------------------------------------------------------------------------------
// The segment, normalised
// ---------------------------------------------------------------------------------------------

/// The control polygon's differences, scaled by a power of two so that the largest component
/// is in [1, 2), exact as double-double pairs (`d + dl`).
struct Prepared {
    d: [V2; 3],
    dl: [V2; 3],
    /// `Eᵢ = Dᵢ₊₁ − Dᵢ` from the rounded `d`, and bounds on their magnitude (+ rounding).
    e: [V2; 2],
    emag: [V2; 2],
    /// `Eᵢ` in double-double (exact to 3u²).
    edd: [[Dd; 2]; 2],
    /// D₀×D₁, D₀×D₂, D₁×D₂ in double-double, and the bound on their errors.
    cr: [Dd; 3],
    cr_err: [f64; 3],
    /// The Bernstein coefficients of c = d × d′, (2a, b, 2c), and of c′, (2(b − 2a), 2(2c − b)),
    /// their magnitudes (sums of absolute values) and bounds on their errors.
    cc: [f64; 3],
    cc_mag: [f64; 3],
    cc_err: [f64; 3],
    ccp: [f64; 2],
    ccp_mag: [f64; 2],
    ccp_err: [f64; 2],
    /// Bounds on |d′| over [0, 1] and on |d″|.
    dp_max: f64,
    dpp: f64,
    /// κ of the input is κ of this one times 2^-shift.
    shift: i32,
}

const INFINITE_AT_0: CurvatureMax = CurvatureMax {
    value: f64::INFINITY,
    u: 0.0,
};

impl Prepared {
    /// The prepared segment, or the answer if it is already known (non-finite, a point, or
    /// exactly straight).
    fn new(seg: &CubicBezier) -> Result<Prepared, CurvatureMax> {
        if !seg.is_finite() {
            return Err(INFINITE_AT_0);
        }
        let big = seg
            .points
            .iter()
            .map(|p| p.x.abs().max(p.y.abs()))
            .fold(0.0, f64::max);
        // Differences of coordinates beyond 2^1020 could overflow: scale them down first
        // (exact, but for subnormal components, which are then 10⁻⁶⁰⁰ of the scale).
        let pre = if big > pow2(1020) { -8 } else { 0 };
        let p: [V2; 4] = seg.points.map(|p| [mul_pow2(p.x, pre), mul_pow2(p.y, pre)]);
        let mut d = [[0.0; 2]; 3];
        let mut dl = [[0.0; 2]; 3];
        for i in 0..3 {
            for k in 0..2 {
                (d[i][k], dl[i][k]) = two_sum(p[i + 1][k], -p[i][k]);
            }
        }
        let dmax = d.iter().flatten().fold(0.0_f64, |m, x| m.max(x.abs()));
        if dmax == 0.0 {
            // A single point: as `curvature`, +∞.
            return Err(INFINITE_AT_0);
        }
        // Normalise: the largest component into [1, 2).
        let mut k = if dmax >= f64::MIN_POSITIVE {
            ((dmax.to_bits() >> 52) & 0x7ff) as i32 - 1023
        } else {
            dmax.log2().floor() as i32
        };
        let m = mul_pow2(dmax, -k);
        if m >= 2.0 {
            k += 1;
        } else if m < 1.0 {
            k -= 1;
        }
        for i in 0..3 {
            for c in 0..2 {
                d[i][c] = mul_pow2(d[i][c], -k);
                dl[i][c] = mul_pow2(dl[i][c], -k);
            }
        }
        // Exactly collinear (exact differences, exact cross products; normalised, so that no
        // product overflows): κ ≡ 0 or a reversal.
        if dl.iter().flatten().all(|x| *x == 0.0) && is_straight(&d) {
            return Err(straight(&d));
        }
        let dd = |i: usize, c: usize| Dd {
            hi: d[i][c],
            lo: dl[i][c],
        };
        let e = [
            [d[1][0] - d[0][0], d[1][1] - d[0][1]],
            [d[2][0] - d[1][0], d[2][1] - d[1][1]],
        ];
        let up = 1.0 + 4.0 * U;
        let emag = [
            [
                (d[1][0].abs() + d[0][0].abs()) * up,
                (d[1][1].abs() + d[0][1].abs()) * up,
            ],
            [
                (d[2][0].abs() + d[1][0].abs()) * up,
                (d[2][1].abs() + d[1][1].abs()) * up,
            ],
        ];
        let edd = [
            [dd(1, 0).sub(dd(0, 0)), dd(1, 1).sub(dd(0, 1))],
            [dd(2, 0).sub(dd(1, 0)), dd(2, 1).sub(dd(1, 1))],
        ];
        let (a, ea) = cross_dd(d[0], dl[0], d[1], dl[1]);
        let (b, eb) = cross_dd(d[0], dl[0], d[2], dl[2]);
        let (c, ec) = cross_dd(d[1], dl[1], d[2], dl[2]);
        // |d′| ≤ 2 max |Eᵢ| (d′ is linear), |d″| = 2 |E₁ − E₀|; + the rounding of E from the
        // rounded differences (≤ 2u of |D| < 3).
        let dp_max = 2.0 * (norm(e[0]).max(norm(e[1])) * (1.0 + 8.0 * U) + 12.0 * U);
        let dpp = 2.0 * (norm([e[1][0] - e[0][0], e[1][1] - e[0][1]]) * (1.0 + 8.0 * U) + 24.0 * U);
        let up = 1.0 + 8.0 * U;
        let cc = [2.0 * a.hi, b.hi, 2.0 * c.hi];
        let cc_mag = cc.map(|x| x.abs() * up);
        // hi is within u of the double-double value, which is within `e` of the product.
        let cc_err = [0, 1, 2].map(|i| (U * cc_mag[i] + [2.0 * ea, eb, 2.0 * ec][i]) * up);
        // c′'s coefficients 2(C₁ − C₀), 2(C₂ − C₁): one more rounding of their magnitude.
        let ccp_mag = [2.0 * (cc_mag[1] + cc_mag[0]), 2.0 * (cc_mag[2] + cc_mag[1])];
        Ok(Prepared {
            cc,
            cc_mag,
            cc_err,
            ccp: [2.0 * (cc[1] - cc[0]), 2.0 * (cc[2] - cc[1])],
            ccp_mag,
            ccp_err: [
                (2.0 * (cc_err[1] + cc_err[0]) + U * ccp_mag[0]) * up,
                (2.0 * (cc_err[2] + cc_err[1]) + U * ccp_mag[1]) * up,
            ],
            d,
            dl,
            e,
            emag,
            edd,
            cr: [a, b, c],
            cr_err: [ea, eb, ec],
            dp_max,
            dpp,
            shift: k - pre,
        })
    }
}

/// True if D₀, D₁, D₂ are exactly parallel (all cross products exactly zero).
fn is_straight(d: &[V2; 3]) -> bool {
    let z = |a: V2, b: V2| det_sign(a[0], b[1], a[1], b[0]) == 0.0;
    z(d[0], d[1]) && z(d[0], d[2]) && z(d[1], d[2])
}

/// A straight segment: κ ≡ 0, unless the speed along the line changes sign inside (0, 1) (a
/// reversal, a cusp: +∞). `d` are exactly parallel and not all zero.
fn straight(d: &[V2; 3]) -> CurvatureMax {
    // The signed speed along the line, q(u) = p₀(1−u)² + 2p₁u(1−u) + p₂u², from the
    // dominant component of the largest Dᵢ (exact: the Dᵢ are multiples of one vector).
    let (i, c) = (0..3)
        .flat_map(|i| [(i, 0), (i, 1)])
        .max_by(|a, b| d[a.0][a.1].abs().total_cmp(&d[b.0][b.1].abs()))
        .unwrap_or((0, 0));
    let sgn = d[i][c].signum();
    let p = [d[0][c] * sgn, d[1][c] * sgn, d[2][c] * sgn];
    let zero = CurvatureMax { value: 0.0, u: 0.0 };
    let cusp = |u: f64| CurvatureMax {
        value: f64::INFINITY,
        u: snap(u),
    };
    // The root of q in (0, 1), from the power form q = p₀ + 2(p₁ − p₀)u + (p₀ − 2p₁ + p₂)u².
    let root = || {
        let (a, b, c0) = (p[0] - 2.0 * p[1] + p[2], 2.0 * (p[1] - p[0]), p[0]);
        let disc = (b * b - 4.0 * a * c0).max(0.0).sqrt();
        let q = -0.5 * (b + b.signum() * disc);
        [q / a, c0 / q]
            .into_iter()
            .filter(|r| r.is_finite() && *r > 0.0 && *r < 1.0)
            .fold(0.5, |_, r| r)
    };
    if p[0] * p[2] < 0.0 {
        return cusp(root());
    }
    let (s0, s2) = (p[0].signum(), p[2].signum());
    let reverses = match (p[0] == 0.0, p[2] == 0.0) {
        (true, true) => false,
        (true, false) => p[1] * s2 < 0.0,
        (false, true) => p[1] * s0 < 0.0,
        // Same signs at both ends: two interior roots iff p₁ is opposite and p₁² > p₀p₂.
        (false, false) => p[1] * s0 < 0.0 && det_sign(p[1], p[1], p[0], p[2]) > 0.0,
    };
    if reverses { cusp(root()) } else { zero }
}

// ---------------------------------------------------------------------------------------------
// The Bernstein coefficients of N
// ---------------------------------------------------------------------------------------------

/// The parts of N on an interval, in the Bernstein basis of that interval: c = d × d′
/// (degree 2), c′ = d × d″ (1), f = |d|² (4), f′ = 2 d·d′ (3).
struct Parts {
    c: [f64; 3],
    cp: [f64; 2],
    f: [f64; 5],
    fp: [f64; 4],
}

impl Parts {
    /// From the control points `d` of d, those `q` of d′ (q₀ = d′(0), q₁ = d′(1)) and d″ = `dpp`,
    /// with the cross products `cr = (d₀×d₁, d₀×d₂, d₁×d₂)` and `c′ = (c′(0), c′(1))` given
    /// (they are computed apart, to avoid cancellation). With absolute values as inputs, the
    /// magnitudes (every sum of absolute values) that bound the rounding errors.
    ///
    /// c has coefficients (2a, b, 2c) [B′×B″ of a cubic]; f has
    /// (D₀·D₀, D₀·D₁, (D₀·D₂ + 2D₁·D₁)/3, D₁·D₂, D₂·D₂); d·d′ has
    /// (D₀·q₀, (2D₁·q₀ + D₀·q₁)/3, (D₂·q₀ + 2D₁·q₁)/3, D₂·q₁) (Bernstein products).
    fn new(d: &[V2; 3], q: &[V2; 2], cr: &[f64; 3], cp: [f64; 2]) -> Parts {
        Parts {
            c: [2.0 * cr[0], cr[1], 2.0 * cr[2]],
            cp,
            f: [
                dot(d[0], d[0]),
                dot(d[0], d[1]),
                (dot(d[0], d[2]) + 2.0 * dot(d[1], d[1])) / 3.0,
                dot(d[1], d[2]),
                dot(d[2], d[2]),
            ],
            fp: [
                2.0 * dot(d[0], q[0]),
                2.0 * (2.0 * dot(d[1], q[0]) + dot(d[0], q[1])) / 3.0,
                2.0 * (dot(d[2], q[0]) + 2.0 * dot(d[1], q[1])) / 3.0,
                2.0 * dot(d[2], q[1]),
            ],
        }
    }

    /// The Bernstein coefficients (degree 5) of G = 10 N = 10 (2c′f − 3cf′), by
    /// (p q)ₖ = Σ C(m,i) C(n,j) / C(m+n,k) pᵢ qⱼ; `s = −1` for the values, `s = +1` for the
    /// magnitudes.
    fn g(&self, s: f64) -> [f64; 6] {
        let (c, cp, f, fp) = (self.c, self.cp, self.f, self.fp);
        let t = 3.0 * s;
        [
            10.0 * (2.0 * cp[0] * f[0] + t * c[0] * fp[0]),
            2.0 * (2.0 * (4.0 * cp[0] * f[1] + cp[1] * f[0])
                + t * (3.0 * c[0] * fp[1] + 2.0 * c[1] * fp[0])),
            2.0 * (6.0 * cp[0] * f[2] + 4.0 * cp[1] * f[1])
                + t * (3.0 * c[0] * fp[2] + 6.0 * c[1] * fp[1] + c[2] * fp[0]),
            2.0 * (4.0 * cp[0] * f[3] + 6.0 * cp[1] * f[2])
                + t * (c[0] * fp[3] + 6.0 * c[1] * fp[2] + 3.0 * c[2] * fp[1]),
            2.0 * (2.0 * (cp[0] * f[4] + 4.0 * cp[1] * f[3])
                + t * (2.0 * c[1] * fp[3] + 3.0 * c[2] * fp[2])),
            10.0 * (2.0 * cp[1] * f[4] + t * c[2] * fp[3]),
        ]
    }
}

/// Rounding bound of `Parts::g` relative to its magnitudes: at most ~20 roundings deep, each
/// input (differences, cross products) within 2u; 32u leaves room.
const G_GAMMA: f64 = 32.0 * U;

fn max_abs(g: &[f64; 6]) -> f64 {
    g.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// de Casteljau subdivision of `g` at ratio `r`: the coefficients on [0, r] and [r, 1].
fn split(g: &[f64; 6], r: f64) -> ([f64; 6], [f64; 6]) {
    let mut w = *g;
    let mut left = [0.0; 6];
    let mut right = [0.0; 6];
    left[0] = w[0];
    right[5] = w[5];
    for k in 1..6 {
        for i in 0..6 - k {
            w[i] += r * (w[i + 1] - w[i]);
        }
        left[k] = w[0];
        right[5 - k] = w[5 - k];
    }
    (left, right)
}

/// The error added to a coefficient by one `split`: five levels of `a + r(b − a)`, each within
/// 3u of the largest coefficient; 24u leaves room.
const SPLIT_GAMMA: f64 = 24.0 * U;

/// Split ratios, tried in order, and the bits each adds to the interval ends.
const RATIOS: [(f64, u32); 5] = [(0.5, 1), (0.375, 3), (0.625, 3), (0.25, 2), (0.75, 2)];

enum Class {
    Exclude,
    Isolated,
    Undecided { uncertain: bool, noise: bool },
}

fn classify(g: &[f64; 6], tau: f64) -> Class {
    let s = g.map(|x| {
        if x > tau {
            1
        } else if x < -tau {
            -1
        } else {
            0
        }
    });
    if s.iter().all(|&x| x == 1) || s.iter().all(|&x| x == -1) {
        return Class::Exclude;
    }
    let zeros = s.iter().filter(|&&x| x == 0).count();
    if s[0] != 0 && s[5] == -s[0] {
        // s₀ᵏ, at most one uncertain, then (−s₀)ʲ: one sign change whatever the uncertain is.
        let first = s.iter().position(|&x| x != s[0]).unwrap_or(6);
        let mid = s[first..].iter().take_while(|&&x| x == 0).count();
        if mid <= 1 && s[first + mid..].iter().all(|&x| x == -s[0]) {
            return Class::Isolated;
        }
    }
    Class::Undecided {
        uncertain: zeros > 0,
        noise: zeros == 6,
    }
}

/// An interval [lo, hi] (multiples of 2^-bits) with the Bernstein coefficients `g` of
/// `G / to_g` on it (to_g = 1 for coefficients subdivided from [0, 1]; 1/w² for those
/// recomputed from the sub-segment, which are w² G) and their error bound `tau`.
#[derive(Clone, Copy)]
struct Node {
    lo: f64,
    hi: f64,
    bits: u32,
    g: [f64; 6],
    tau: f64,
    fresh: bool,
    to_g: f64,
}

/// f64 values of d, d′, d″ at u with componentwise error bounds.
/// c = d × d′ and c′ = d × d″ come from the double-double cross products of the polygon
/// (not from the rounded d, d′), so that nearly straight segments keep their relative accuracy.
struct Local {
    u: f64,
    d: V2,
    ed: V2,
    d1: V2,
    ed1: V2,
    d2: V2,
    ed2: V2,
    c: f64,
    ec: f64,
    cp: f64,
    ecp: f64,
}

/// A bound on the error of x·y given bounds on the errors of x and y.
fn mul_err(x: f64, ex: f64, y: f64, ey: f64) -> f64 {
    x.abs() * ey + ex * y.abs() + ex * ey
}

/// `a · b` of computed vectors with componentwise error bounds, and a bound on its error
/// (propagated, plus the three roundings: 2u of the two products' magnitudes).
fn dot_err(a: V2, ea: V2, b: V2, eb: V2) -> (f64, f64) {
    let err = mul_err(a[0], ea[0], b[0], eb[0])
        + mul_err(a[1], ea[1], b[1], eb[1])
        + 2.0 * U * ((a[0] * b[0]).abs() + (a[1] * b[1]).abs());
    (dot(a, b), err)
}

/// Running state of the search: the best bound so far.
struct Best {
    value: f64,
    u: f64,
}

impl Best {
    fn offer(&mut self, value: f64, u: f64) {
        if value > self.value || value.is_nan() {
            self.value = if value.is_nan() { f64::INFINITY } else { value };
            self.u = u;
        }
    }
}

impl Prepared {
    fn max_abs_curvature(&self) -> CurvatureMax {
        let mut best = Best { value: 0.0, u: 0.0 };
        best.offer(self.end_bound(0), 0.0);
        best.offer(self.end_bound(1), 1.0);
        if best.value.is_finite() {
            self.search(&mut best);
        }
        let mut value = mul_pow2(best.value, -self.shift);
        if value < f64::MIN_POSITIVE && best.value > 0.0 {
            value = value.next_up();
        }
        CurvatureMax { value, u: best.u }
    }

    /// |κ| at u = 0 or 1 (closed forms 2|D₀×D₁|/(3|D₀|³), 2|D₁×D₂|/(3|D₂|³) with the cross
    /// product in double-double and the exact differences): an upper bound within ~10u.
    fn end_bound(&self, end: usize) -> f64 {
        let (i, ci) = if end == 0 { (0, 0) } else { (2, 2) };
        let (h, l) = (self.d[i], self.dl[i]);
        let f = dot(h, h) + 2.0 * dot(h, l);
        let num = 2.0 * (self.cr[ci].hi.abs() * (1.0 + U) + self.cr_err[ci]) * (1.0 + 2.0 * U);
        let den = f * (1.0 - 8.0 * U);
        kappa_up(num, den)
    }

    fn local(&self, u: f64) -> Local {
        let v = 1.0 - u;
        let w = [v * v, 2.0 * u * v, u * u];
        let [d0, d1, d2] = self.d;
        let m = self.d.map(abs2);
        let (cc, cm, ce) = (&self.cc, &self.cc_mag, &self.cc_err);
        let mut l = Local {
            u,
            d: [0.0; 2],
            ed: [0.0; 2],
            d1: [0.0; 2],
            ed1: [0.0; 2],
            d2: [0.0; 2],
            ed2: [0.0; 2],
            c: cc[0] * w[0] + cc[1] * w[1] + cc[2] * w[2],
            // Rounding (weights, products, sums: ≤ 5u of the magnitudes) + the inputs' errors.
            ec: 6.0 * U * (cm[0] * w[0] + cm[1] * w[1] + cm[2] * w[2])
                + (ce[0] * w[0] + ce[1] * w[1] + ce[2] * w[2]),
            cp: self.ccp[0] * v + self.ccp[1] * u,
            ecp: 4.0 * U * (self.ccp_mag[0] * v + self.ccp_mag[1] * u)
                + (self.ccp_err[0] * v + self.ccp_err[1] * u),
        };
        for c in 0..2 {
            l.d[c] = d0[c] * w[0] + d1[c] * w[1] + d2[c] * w[2];
            l.ed[c] = 6.0 * U * (m[0][c] * w[0] + m[1][c] * w[1] + m[2][c] * w[2]);
            l.d1[c] = 2.0 * (self.e[0][c] * v + self.e[1][c] * u);
            l.ed1[c] = 8.0 * U * (self.emag[0][c] * v + self.emag[1][c] * u);
            l.d2[c] = 2.0 * (self.e[1][c] - self.e[0][c]);
            l.ed2[c] = 8.0 * U * (self.emag[0][c] + self.emag[1][c]);
        }
        l
    }

    /// N(u) = 2c′f − 3cf′ from d, d′, d″ at u, a bound on its error, and N′(u).
    fn n_direct(&self, l: &Local) -> (f64, f64, f64) {
        let (d, d1) = (l.d, l.d1);
        let (c, ec, cp, ecp) = (l.c, l.ec, l.cp, l.ecp);
        let (f, ef) = dot_err(d, l.ed, d, l.ed);
        let (fp, efp) = dot_err(d, l.ed, d1, l.ed1);
        let (fp, efp) = (2.0 * fp, 2.0 * efp);
        let n = 2.0 * cp * f - 3.0 * c * fp;
        let en = (2.0 * mul_err(cp, ecp, f, ef)
            + 3.0 * mul_err(c, ec, fp, efp)
            + 3.0 * U * (2.0 * (cp * f).abs() + 3.0 * (c * fp).abs()))
            * (1.0 + 16.0 * U);
        // N′ = 2c″f − c′f′ − 3cf″, f″ = 2(|d′|² + d·d″).
        let cpp = self.ccp[1] - self.ccp[0];
        let fpp = 2.0 * (dot(d1, d1) + dot(d, l.d2));
        let dn = 2.0 * cpp * f - cp * fp - 3.0 * c * fpp;
        (n, en, dn)
    }

    /// |κ| at u from the f64 values: (estimate, upper bound).
    fn kappa_f64(l: &Local) -> (f64, f64) {
        let (c, ec) = (l.c, l.ec);
        let (f, ef) = dot_err(l.d, l.ed, l.d, l.ed);
        let est = c.abs() / (3.0 * f * f.sqrt());
        (
            est,
            kappa_up((c.abs() + ec) * (1.0 + 2.0 * U), (f - ef) * (1.0 - 2.0 * U)),
        )
    }

    /// |κ| at a grid point u in double-double from the exact differences: an upper bound.
    fn kappa_dd(&self, u: f64) -> f64 {
        let v = 1.0 - u; // exact on the grid
        let w = [
            Dd::pair(two_prod(v, v)),
            Dd::pair(two_prod(u, v)).scale(1),
            Dd::pair(two_prod(u, u)),
        ];
        let dd = |i: usize, c: usize| Dd {
            hi: self.d[i][c],
            lo: self.dl[i][c],
        };
        let mut d = [Dd::from(0.0); 2];
        let mut d1 = [Dd::from(0.0); 2];
        let mut dmag = [0.0; 2];
        let mut d1mag = [0.0; 2];
        for c in 0..2 {
            d[c] = w[0]
                .mul(dd(0, c))
                .add(w[1].mul(dd(1, c)))
                .add(w[2].mul(dd(2, c)));
            dmag[c] = (w[0].hi * self.d[0][c].abs()
                + w[1].hi * self.d[1][c].abs()
                + w[2].hi * self.d[2][c].abs())
                * (1.0 + 8.0 * U);
            d1[c] = self.edd[0][c]
                .mul_f(v)
                .add(self.edd[1][c].mul_f(u))
                .scale(1);
            d1mag[c] = 2.0 * (self.emag[0][c] * v + self.emag[1][c] * u);
        }
        let c = d[0].mul(d1[1]).sub(d[1].mul(d1[0]));
        let f = d[0].mul(d[0]).add(d[1].mul(d[1]));
        // Errors (JMP 2017 bounds, generously rounded up): each d component ≤ 12u² of its
        // magnitude (three products ≤ 5u², two sums ≤ 3u²), d′ ≤ 12u² (E from a sum, two
        // products, a sum), one more product and sum for c and f.
        let ed = dmag.map(|m| 12.0 * U * U * m);
        let ed1 = d1mag.map(|m| 12.0 * U * U * m);
        let (dh, d1h) = ([d[0].hi, d[1].hi], [d1[0].hi, d1[1].hi]);
        let ec = mul_err(dh[0], ed[0], d1h[1], ed1[1])
            + mul_err(dh[1], ed[1], d1h[0], ed1[0])
            + 10.0 * U * U * (dmag[0] * d1mag[1] + dmag[1] * d1mag[0]);
        let ef = mul_err(dh[0], ed[0], dh[0], ed[0])
            + mul_err(dh[1], ed[1], dh[1], ed[1])
            + 10.0 * U * U * f.hi.abs();
        // hi is within u of the double-double value; one more rounding in each sum below.
        kappa_up(
            (c.hi.abs() * (1.0 + U) + ec) * (1.0 + 2.0 * U),
            (f.hi * (1.0 - U) - ef) * (1.0 - 2.0 * U),
        )
    }

    /// The best upper bound of |κ| at grid point u (f64, or double-double if that is loose),
    /// given the f64 values there; skips the double-double work if `floor` already exceeds it.
    fn kappa_at(&self, u: f64, l: &Local, floor: f64) -> f64 {
        let (est, up) = Self::kappa_f64(l);
        if up <= est * (1.0 + LOOSE) || up <= floor {
            return up;
        }
        up.min(self.kappa_dd(u))
    }

    /// The isolation (see the module comment), offering each root's and cluster's bound.
    fn search(&self, best: &mut Best) {
        let (g, gmag) = self.global_g();
        let tau = G_GAMMA * max_abs(&gmag);
        let mut stack = [Node {
            lo: 0.0,
            hi: 1.0,
            bits: 0,
            g,
            tau,
            fresh: true,
            to_g: 1.0,
        }; 64];
        let mut len = 1;
        // A run of adjacent undecided intervals: (lo, hi, bound on |G| over it).
        let mut cluster: Option<(f64, f64, f64)> = None;
        while len > 0 {
            len -= 1;
            let mut n = stack[len];
            let mut class = classify(&n.g, n.tau);
            if let Class::Undecided {
                uncertain: true, ..
            } = class
                && !n.fresh
            {
                n = self.recompute(&n);
                class = classify(&n.g, n.tau);
            }
            match class {
                Class::Exclude => {}
                Class::Isolated => self.root(&n, best),
                Class::Undecided { noise, .. } => {
                    let children = if noise || n.bits > MAX_BITS {
                        None
                    } else {
                        Self::subdivide(&n)
                    };
                    match children {
                        Some((l, r)) => {
                            stack[len] = r;
                            stack[len + 1] = l;
                            len += 2;
                        }
                        None => {
                            let gmax = (max_abs(&n.g) + n.tau) * n.to_g;
                            cluster = match cluster {
                                Some((a, b, m)) if b == n.lo => Some((a, n.hi, m.max(gmax))),
                                Some(c) => {
                                    self.cluster(c, best);
                                    Some((n.lo, n.hi, gmax))
                                }
                                None => Some((n.lo, n.hi, gmax)),
                            };
                        }
                    }
                }
            }
            if best.value == f64::INFINITY {
                return;
            }
        }
        if let Some(c) = cluster {
            self.cluster(c, best);
        }
    }

    /// Splits at the first ratio whose split value is certainly nonzero (so that no root sits
    /// on the new end), or at ½; `None` if the grid is exhausted.
    fn subdivide(n: &Node) -> Option<(Node, Node)> {
        let mut fallback = None;
        for (r, bits) in RATIOS {
            if n.bits + bits > 53 {
                continue;
            }
            let (l, rr) = split(&n.g, r);
            let tau = n.tau * (1.0 + 8.0 * U) + SPLIT_GAMMA * max_abs(&n.g);
            let x = n.lo + r * (n.hi - n.lo);
            let mk = |lo: f64, hi: f64, g: [f64; 6]| Node {
                lo,
                hi,
                bits: n.bits + bits,
                g,
                tau,
                fresh: false,
                to_g: n.to_g,
            };
            let pair = (mk(n.lo, x, l), mk(x, n.hi, rr));
            if l[5].abs() > tau {
                return Some(pair);
            }
            fallback.get_or_insert(pair);
        }
        fallback
    }

    /// The coefficients of G on [0, 1] and their magnitudes. The cross products are the
    /// double-double ones (so that nearly straight segments keep their relative accuracy);
    /// c′ = (2(b − 2a), 2(2c − b)).
    fn global_g(&self) -> ([f64; 6], [f64; 6]) {
        let cr = self.cr.map(|x| x.hi);
        let crm = [0, 1, 2].map(|i| cr[i].abs() + self.cr_err[i] * 2.0);
        let q = self.e.map(|e| [2.0 * e[0], 2.0 * e[1]]);
        let qm = self.emag.map(|e| [2.0 * e[0], 2.0 * e[1]]);
        let cp = [2.0 * (cr[1] - 2.0 * cr[0]), 2.0 * (2.0 * cr[2] - cr[1])];
        let cpm = [2.0 * (crm[1] + 2.0 * crm[0]), 2.0 * (2.0 * crm[2] + crm[1])];
        let g = Parts::new(&self.d, &q, &cr, cp).g(-1.0);
        let gm = Parts::new(&self.d.map(abs2), &qm, &crm, cpm).g(1.0);
        (g, gm)
    }

    /// Fresh coefficients on [lo, hi] (width w) from the sub-segment, free of cancellation:
    /// d's control points are the blossom values d(lo, lo), d(lo, hi), d(hi, hi); d′'s are
    /// w d′(lo), w d′(hi) and d″ is w² d″, so that the cross products are
    /// ½ d₀ × q₀, ½ d₀ × (q₀ + q₁), ½ d₂ × q₁ and c′ = (d₀ × d″, d₂ × d″). Every input is
    /// within a few u of its magnitude; the propagated error is bounded by the growth of the
    /// magnitude sums when every input grows by its error bound.
    fn recompute(&self, n: &Node) -> Node {
        let (x, y) = (n.lo, n.hi);
        let w = y - x;
        let deriv = |a: f64| -> (V2, V2) {
            let l = self.local(a);
            (
                [w * l.d1[0], w * l.d1[1]],
                [
                    w * l.ed1[0] * (1.0 + 2.0 * U),
                    w * l.ed1[1] * (1.0 + 2.0 * U),
                ],
            )
        };
        let (p0, e0) = self.blossom(x, x);
        let (p1, e1) = self.blossom(x, y);
        let (p2, e2) = self.blossom(y, y);
        let (q0, eq0) = deriv(x);
        let (q1, eq1) = deriv(y);
        let l = self.local(x);
        let w2 = w * w;
        let h = [w2 * l.d2[0], w2 * l.d2[1]];
        let eh = [
            w2 * l.ed2[0] * (1.0 + 2.0 * U),
            w2 * l.ed2[1] * (1.0 + 2.0 * U),
        ];
        let parts = |d: &[V2; 3], q: &[V2; 2], h: V2, s: f64| {
            let cr = |a: V2, b: V2| {
                if s < 0.0 {
                    cross(a, b)
                } else {
                    a[0] * b[1] + a[1] * b[0]
                }
            };
            let q01 = [q[0][0] - s * q[1][0], q[0][1] - s * q[1][1]];
            let crs = [
                0.5 * cr(d[0], q[0]),
                0.5 * cr(d[0], q01),
                0.5 * cr(d[2], q[1]),
            ];
            Parts::new(d, q, &crs, [cr(d[0], h), cr(d[2], h)]).g(s)
        };
        let g = parts(&[p0, p1, p2], &[q0, q1], h, -1.0);
        let add = |a: V2, e: V2| [a[0].abs() + e[0], a[1].abs() + e[1]];
        let lo_m = parts(&[p0, p1, p2].map(abs2), &[q0, q1].map(abs2), abs2(h), 1.0);
        let hi_m = parts(
            &[add(p0, e0), add(p1, e1), add(p2, e2)],
            &[add(q0, eq0), add(q1, eq1)],
            add(h, eh),
            1.0,
        );
        let tau = (0..6)
            .map(|k| (hi_m[k] - lo_m[k]) * (1.0 + 64.0 * U) + G_GAMMA * hi_m[k])
            .fold(0.0, f64::max);
        Node {
            g,
            tau,
            fresh: true,
            to_g: 1.0 / w2,
            ..*n
        }
    }

    /// An upper bound of |κ| on [lo, hi]: the largest |coefficient| of c there (blossoms of
    /// c, + their error) over 3 (min |d|)³ from the hull of d's control points.
    fn interval_bound(&self, lo: f64, hi: f64) -> f64 {
        let (va, vb) = (1.0 - lo, 1.0 - hi);
        let (cc, cm, ce) = (&self.cc, &self.cc_mag, &self.cc_err);
        let blossom = |wt: [f64; 3]| {
            let v = cc[0] * wt[0] + cc[1] * wt[1] + cc[2] * wt[2];
            let e = 6.0 * U * (cm[0] * wt[0] + cm[1] * wt[1] + cm[2] * wt[2])
                + (ce[0] * wt[0] + ce[1] * wt[1] + ce[2] * wt[2]);
            v.abs() + e
        };
        let cmax = blossom([va * va, 2.0 * va * lo, lo * lo])
            .max(blossom([va * vb, va * hi + lo * vb, lo * hi]))
            .max(blossom([vb * vb, 2.0 * vb * hi, hi * hi]));
        let (dmin, _) = self.speed_bounds(lo, hi);
        kappa_up(cmax, dmin * dmin * (1.0 - 4.0 * U))
    }

    /// Polishes the one root of N in the isolated `n` and offers its bound (unless |κ| on `n`
    /// cannot exceed the best so far).
    fn root(&self, n: &Node, best: &mut Best) {
        if self.interval_bound(n.lo, n.hi) <= best.value {
            return;
        }
        let s_lo = n.g[0].signum();
        let (mut lo, mut hi) = (n.lo, n.hi);
        // Regula falsi start.
        let (g0, g5) = (n.g[0], n.g[5]);
        let mut x = snap(lo + (hi - lo) * (g0 / (g0 - g5)));
        let mut dx_old = hi - lo;
        let mut uncertain_at = None;
        for _ in 0..100 {
            if hi - lo <= 2.0 * U {
                break;
            }
            if x <= lo || x >= hi {
                x = snap(0.5 * (lo + hi));
            }
            let l = self.local(x);
            let (nv, en, dn) = self.n_direct(&l);
            if nv.abs() <= en {
                uncertain_at = Some((x, en, dn));
                break;
            }
            if nv.signum() == s_lo {
                lo = x;
            } else {
                hi = x;
            }
            let newton = x - nv / dn;
            let next = if newton > lo && newton < hi && (2.0 * nv).abs() <= (dx_old * dn).abs() {
                newton
            } else {
                0.5 * (lo + hi)
            };
            dx_old = (next - x).abs();
            x = snap(next);
        }
        let u = match uncertain_at {
            None => snap(0.5 * (lo + hi)).clamp(lo, hi),
            Some((x, en, dn)) => {
                // In the noise band of N: probe outwards for certified signs on both sides.
                let k0 = (2.0 * en / (dn.abs() * U)).ceil();
                let k0 = if k0.is_finite() { k0.max(1.0) } else { 1.0 };
                let certified = |t: f64| {
                    let (nv, en, _) = self.n_direct(&self.local(t));
                    (nv.abs() > en).then_some(nv.signum())
                };
                let mut k = [k0, k0];
                let mut done = [false, false];
                for _ in 0..120 {
                    for (side, dir) in [(0, -1.0), (1, 1.0)] {
                        if done[side] {
                            continue;
                        }
                        let t = snap(x + dir * k[side] * U).clamp(lo, hi);
                        if t <= lo || t >= hi {
                            done[side] = true;
                            continue;
                        }
                        // A certified sign moves the end of that sign (the root lies between).
                        match certified(t) {
                            Some(sg) if sg == s_lo => {
                                lo = t;
                                done[0] = true;
                            }
                            Some(_) => {
                                hi = t;
                                done[1] = true;
                            }
                            None => k[side] *= 2.0,
                        }
                    }
                    if done == [true, true] {
                        break;
                    }
                }
                if x >= lo && x <= hi {
                    x
                } else {
                    snap(0.5 * (lo + hi)).clamp(lo, hi)
                }
            }
        };
        let l = self.local(u);
        let loss = self.loss(&l, lo, hi, None);
        let floor = best.value - loss;
        let k = self.kappa_at(u, &l, floor);
        best.offer(k + loss, u);
    }

    /// How much |κ| can exceed its value at u (f64 values `l`) on [lo, hi] ∋ u, if N has a
    /// zero there (`gmax = None`: |N| ≤ L (hi − lo), L a bound on |N′|) or if |G| ≤ gmax
    /// there: |κ′| = |N| / (6 f^{5/2}) times the distance from u.
    fn loss(&self, l: &Local, lo: f64, hi: f64, gmax: Option<f64>) -> f64 {
        let u = l.u;
        let r = (u - lo).max(hi - u);
        let (hull_min, hull_max) = self.speed_bounds(lo, hi);
        let (dn, en) = (norm(l.d), norm(l.ed) * (1.0 + 4.0 * U));
        let dmin = (dn * (1.0 - 4.0 * U) - en - self.dp_max * r).max(hull_min);
        let dmax = (dn * (1.0 + 4.0 * U) + en + self.dp_max * r).min(hull_max);
        if dmin <= 0.0 || !dmin.is_finite() {
            return f64::INFINITY;
        }
        let nmax = match gmax {
            Some(g) => g / 10.0,
            None => {
                let (dp, dpp) = (self.dp_max, self.dpp);
                // |c|, |c′|, |c″| from |d| |d′| …, or from the convex hulls of their
                // Bernstein coefficients (small on nearly straight segments), and sharper:
                // |g| ≤ |g(u)| + max |g′| r on [lo, hi] for g = c, c′, f′ (near a cusp the
                // local values are far below the global bounds).
                let sum = |m: &[f64], e: &[f64]| -> f64 { m.iter().chain(e).sum() };
                let cpp = (dp * dpp).min(sum(&self.ccp_mag, &self.ccp_err));
                let cp = (dmax * dpp).min(sum(&self.ccp_mag, &self.ccp_err));
                let (f, fpp) = (dmax * dmax, 2.0 * (dp * dp + dmax * dpp));
                let c = (dmax * dp)
                    .min(sum(&self.cc_mag, &self.cc_err))
                    .min((l.c.abs() + l.ec + cp * r) * (1.0 + 4.0 * U));
                let cp = cp.min((l.cp.abs() + l.ecp + cpp * r) * (1.0 + 4.0 * U));
                let (dd1, edd1) = dot_err(l.d, l.ed, l.d1, l.ed1);
                let fp = (2.0 * dmax * dp).min(2.0 * (dd1.abs() + edd1) + fpp * r);
                (2.0 * cpp * f + cp * fp + 3.0 * c * fpp) * (hi - lo) * (1.0 + 16.0 * U)
            }
        };
        let d2 = dmin * dmin;
        nmax * r / (6.0 * d2 * d2 * dmin) * (1.0 + 1e-6)
    }

    /// Bounds on |d| over [lo, hi]: the distance from the origin to the triangle of d's
    /// control points there (0 if it holds the origin) and their largest norm, widened by
    /// their error.
    fn speed_bounds(&self, lo: f64, hi: f64) -> (f64, f64) {
        let (p0, e0) = self.blossom(lo, lo);
        let (p1, e1) = self.blossom(lo, hi);
        let (p2, e2) = self.blossom(hi, hi);
        let e = norm(e0).max(norm(e1)).max(norm(e2)) * (1.0 + 6.0 * U);
        let pts = [p0, p1, p2];
        let max = pts.iter().map(|p| norm(*p)).fold(0.0, f64::max) * (1.0 + 6.0 * U) + e;
        let side = |a: V2, b: V2| cross([b[0] - a[0], b[1] - a[1]], [-a[0], -a[1]]);
        let s = [side(p0, p1), side(p1, p2), side(p2, p0)];
        if s.iter().all(|x| *x >= 0.0) || s.iter().all(|x| *x <= 0.0) {
            return (0.0, max);
        }
        let seg = |a: V2, b: V2| {
            let ab = [b[0] - a[0], b[1] - a[1]];
            let t = (-dot(a, ab) / dot(ab, ab)).clamp(0.0, 1.0);
            let t = if t.is_nan() { 0.0 } else { t };
            norm([a[0] + t * ab[0], a[1] + t * ab[1]])
        };
        let min = seg(p0, p1).min(seg(p1, p2)).min(seg(p2, p0));
        ((min * (1.0 - 16.0 * U) - e - 4.0 * U * max).max(0.0), max)
    }

    /// The blossom d(a, b) of d, with a componentwise error bound (6u of the magnitudes): the
    /// control points of d on [a, b] are d(a, a), d(a, b), d(b, b).
    fn blossom(&self, a: f64, b: f64) -> (V2, V2) {
        let (va, vb) = (1.0 - a, 1.0 - b);
        let wt = [va * vb, va * b + a * vb, a * b];
        let mut p = [0.0; 2];
        let mut e = [0.0; 2];
        for c in 0..2 {
            let m = self.d.map(|d| d[c].abs());
            p[c] = self.d[0][c] * wt[0] + self.d[1][c] * wt[1] + self.d[2][c] * wt[2];
            e[c] = 6.0 * U * (m[0] * wt[0] + m[1] * wt[1] + m[2] * wt[2]);
        }
        (p, e)
    }

    /// Offers the bound over a run of undecided intervals [a, b] on which |G| ≤ gmax.
    fn cluster(&self, (a, b, gmax): (f64, f64, f64), best: &mut Best) {
        if self.interval_bound(a, b) <= best.value {
            return;
        }
        let u = snap(0.5 * (a + b));
        let l = self.local(u);
        let loss = self.loss(&l, a, b, Some(gmax));
        let k = self.kappa_at(u, &l, best.value - loss);
        best.offer(k + loss, u);
    }
}

/// `num / (3 den^{3/2})` rounded up (four roundings covered by 6u); +∞ if `den ≤ 0`.
fn kappa_up(num: f64, den: f64) -> f64 {
    if den.is_nan() || den <= 0.0 {
        return f64::INFINITY;
    }
    let k = num / (3.0 * den * den.sqrt()) * (1.0 + 6.0 * U);
    if k.is_nan() { f64::INFINITY } else { k }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Point2;
    use proptest::prelude::*;

    fn bez(p: [(f64, f64); 4]) -> CubicBezier {
        let p = p.map(|(x, y)| Point2::new(x, y));
        CubicBezier::new(p[0], p[1], p[2], p[3])
    }

    // --- The oracle: its own double-double (Dekker), κ from the raw control points ----------

    #[derive(Clone, Copy)]
    struct W(f64, f64);

    fn w_add(a: W, b: W) -> W {
        let s = a.0 + b.0;
        let v = s - a.0;
        let e = (a.0 - (s - v)) + (b.0 - v) + a.1 + b.1;
        let h = s + e;
        W(h, e - (h - s))
    }

    fn w_mul(a: W, b: W) -> W {
        let p = a.0 * b.0;
        let e = a.0.mul_add(b.0, -p) + a.0 * b.1 + a.1 * b.0;
        let h = p + e;
        W(h, e - (h - p))
    }

    fn w(x: f64) -> W {
        W(x, 0.0)
    }

    /// |κ(u)| of `b`, in double-double from B′ = 3Σ bᵢ²(u)(Pᵢ₊₁ − Pᵢ), B″ = 6Σ bᵢ¹(u)(…).
    fn oracle_kappa(b: &CubicBezier, u: f64) -> f64 {
        let uu = w(u);
        let vv = w_add(w(1.0), w(-u));
        let p = b.points;
        let diff = |i: usize, c: usize| w_add(w(p[i + 1][c]), w(-p[i][c]));
        let mut d1 = [w(0.0); 2];
        let mut d2 = [w(0.0); 2];
        for c in 0..2 {
            let (a, bb, cc) = (diff(0, c), diff(1, c), diff(2, c));
            let t0 = w_mul(w_mul(vv, vv), a);
            let t1 = w_mul(w_mul(w_mul(uu, vv), w(2.0)), bb);
            let t2 = w_mul(w_mul(uu, uu), cc);
            d1[c] = w_add(w_add(t0, t1), t2);
            let s0 = w_add(bb, W(-a.0, -a.1));
            let s1 = w_add(cc, W(-bb.0, -bb.1));
            d2[c] = w_add(w_mul(vv, s0), w_mul(uu, s1));
        }
        // κ = (3d × 6e)/(27|d|³) = 2 (d × e)/(3 |d|³), d = B′/3, e = B″/6.
        let cr = w_add(w_mul(d1[0], d2[1]), w_mul(W(-d1[1].0, -d1[1].1), d2[0]));
        let f = w_add(w_mul(d1[0], d1[0]), w_mul(d1[1], d1[1]));
        let fr = f.0 + f.1;
        let k = 2.0 * (cr.0 + cr.1).abs() / (3.0 * fr * fr.sqrt());
        if k.is_nan() { f64::INFINITY } else { k }
    }

    /// |B′(u)|² (f64, from the control points; only to locate speed minima).
    fn speed2(b: &CubicBezier, u: f64) -> f64 {
        b.deriv(u).norm_squared()
    }

    /// max |κ|: 10⁴ samples, then golden-section search around every sampled local maximum
    /// (and the ends) down to 10⁻¹⁷ in u; and, since the spike of a near-cusp can be narrower
    /// than the samples and sit beside an inflection (no unimodal bracket), a zoom at every
    /// sampled local minimum of |B′|: golden search for the minimum, then 2000 samples over
    /// ±8 peak widths (|B′|/|B″|) and a golden search around the best. Independent of the
    /// module: no N, no roots.
    fn oracle(b: &CubicBezier) -> f64 {
        const N: usize = 10_000;
        let at = |i: usize| i as f64 / N as f64;
        let k: Vec<f64> = (0..=N).map(|i| oracle_kappa(b, at(i))).collect();
        let sp: Vec<f64> = (0..=N).map(|i| speed2(b, at(i))).collect();
        let mut best = k[0].max(k[N]);
        for i in 0..=N {
            let (lo, hi) = (at(i.saturating_sub(1)), at((i + 1).min(N)));
            let l = if i > 0 { k[i - 1] } else { -1.0 };
            let r = if i < N { k[i + 1] } else { -1.0 };
            if k[i] >= l && k[i] >= r {
                best = best.max(golden(b, lo, hi));
            }
            let l = if i > 0 { sp[i - 1] } else { f64::INFINITY };
            let r = if i < N { sp[i + 1] } else { f64::INFINITY };
            if sp[i] <= l && sp[i] <= r {
                best = best.max(zoom(b, lo, hi));
            }
        }
        best
    }

    fn zoom(b: &CubicBezier, mut lo: f64, mut hi: f64) -> f64 {
        let (a, z) = (lo, hi);
        for _ in 0..200 {
            let (m1, m2) = (lo + (hi - lo) / 3.0, hi - (hi - lo) / 3.0);
            if speed2(b, m1) < speed2(b, m2) {
                hi = m2;
            } else {
                lo = m1;
            }
        }
        let um = 0.5 * (lo + hi);
        let h = 8.0 * speed2(b, um).sqrt() / b.deriv2(um).norm().max(1e-300);
        let (s0, s1) = ((um - h).max(a), (um + h).min(z));
        const M: usize = 2000;
        let pt = |j: usize| s0 + (s1 - s0) * j as f64 / M as f64;
        let (j, _) = (0..=M)
            .map(|j| (j, oracle_kappa(b, pt(j))))
            .fold((0, -1.0), |m, x| if x.1 > m.1 { x } else { m });
        golden(b, pt(j.saturating_sub(1)), pt((j + 1).min(M)))
    }

    fn golden(b: &CubicBezier, mut lo: f64, mut hi: f64) -> f64 {
        let g = 0.618_033_988_749_894_8;
        let mut c = hi - g * (hi - lo);
        let mut d = lo + g * (hi - lo);
        let (mut fc, mut fd) = (oracle_kappa(b, c), oracle_kappa(b, d));
        let mut best = oracle_kappa(b, lo).max(oracle_kappa(b, hi)).max(fc).max(fd);
        for _ in 0..200 {
            if hi - lo < 1e-17 {
                break;
            }
            if fc > fd {
                hi = d;
                d = c;
                fd = fc;
                c = hi - g * (hi - lo);
                fc = oracle_kappa(b, c);
            } else {
                lo = c;
                c = d;
                fc = fd;
                d = lo + g * (hi - lo);
                fd = oracle_kappa(b, d);
            }
            best = best.max(fc).max(fd);
        }
        best
    }

    /// Checks `b` against the oracle: never below; within `rel` above.
    fn check(b: &CubicBezier, rel: f64) -> std::result::Result<(), String> {
        let m = b.max_abs_curvature();
        let o = oracle(b);
        if m.value < o || m.value.is_nan() {
            return Err(format!("{b:?}: reported {} below oracle {o}", m.value));
        }
        if o.is_finite() && o > 0.0 && (m.value - o) / o > rel {
            return Err(format!(
                "{b:?}: reported {} vs oracle {o}: +{:e}",
                m.value,
                (m.value - o) / o
            ));
        }
        if o.is_finite() && !(0.0..=1.0).contains(&m.u) {
            return Err(format!("u = {}", m.u));
        }
        // The location: |κ| there is the maximum (to the oracle's evaluation).
        let at = oracle_kappa(b, m.u);
        if o.is_finite() && o > 0.0 && (o - at) / o > rel.max(1e-9) {
            return Err(format!("{b:?}: |κ({})| = {at} but max {o}", m.u));
        }
        Ok(())
    }

    // --- Closed forms ----------------------------------------------------------------------

    #[test]
    fn parabola_vertex_in_the_middle_and_at_the_end() {
        // y = x² with x = 3u − 1.5: control points exact in binary; κ = 2/(1 + 4x²)^{3/2},
        // max 2 at the vertex u = ½ (a root of N on the first split point).
        let b = bez([(-1.5, 2.25), (-0.5, -0.75), (0.5, -0.75), (1.5, 2.25)]);
        let m = b.max_abs_curvature();
        assert!(m.value >= 2.0 && m.value - 2.0 <= 2e-14, "{m:?}");
        assert_eq!(m.u, 0.5);
        // x = 3u, y = 9u²: the vertex at u = 0, a root of N at the end.
        let b = bez([(0.0, 0.0), (1.0, 0.0), (2.0, 3.0), (3.0, 9.0)]);
        let m = b.max_abs_curvature();
        assert!(m.value >= 2.0 && m.value - 2.0 <= 2e-14, "{m:?}");
        assert!(m.u < 1e-15, "{m:?}");
        // Scaled by 2⁻²⁰ and moved 10⁶ m away: κ scales by 2²⁰ exactly.
        let s = 2f64.powi(-20);
        let far = bez([(0.0, 0.0), (1.0, 0.0), (2.0, 3.0), (3.0, 9.0)]
            .map(|(x, y)| (1e6 + x * s, -1e6 + y * s)));
        let m = far.max_abs_curvature();
        let k = 2.0 / s;
        assert!(m.value >= k && (m.value - k) / k <= 2e-14, "{m:?}");
    }

    #[test]
    fn a_peak_too_sharp_for_dense_sampling() {
        // (0,0),(1,1),(0,1),(1,10⁻⁶): the x speed (1 − 2u)² has a double root at ½ and the
        // y speed a root at u₀ = 1/(1 + √(1 − 10⁻⁶)): min |B′| ≈ 3 (1 − 2u₀)² ≈ 2·10⁻¹³, a
        // peak of width 10⁻¹³ in u that 10⁴ samples miss (they find 1.03·10⁶).
        let b = bez([(0.0, 0.0), (1.0, 1.0), (0.0, 1.0), (1.0, 1e-6)]);
        let m = b.max_abs_curvature();
        let u0 = 1.0 / (1.0 + (1.0 - 1e-6_f64).sqrt());
        let at = golden(&b, u0 - 1e-12, u0 + 1e-12);
        assert!(at > 1.6e26, "{at}");
        assert!(m.value >= at && m.value <= at * 1.1, "{m:?} vs {at}");
        assert!((m.u - u0).abs() < 1e-15, "{m:?} {u0}");
    }

    #[test]
    fn cusps_are_infinite() {
        // B′(½) = 0 exactly.
        let b = bez([(0.0, 0.0), (1.0, 1.0), (0.0, 1.0), (1.0, 0.0)]);
        assert_eq!(b.max_abs_curvature().value, f64::INFINITY);
        assert!((b.max_abs_curvature().u - 0.5).abs() < 1e-6);
        // B′(⅓) = 0: D = (1, 1), (−1, 0), (0, −4); ⅓ is not a binary number.
        let b = bez([(0.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.0, -3.0)]);
        assert_eq!(b.max_abs_curvature().value, f64::INFINITY);
        // A first control point on the start: κ ~ 1/u at u = 0.
        let b = bez([(0.0, 0.0), (0.0, 0.0), (1.0, 1.0), (2.0, 0.0)]);
        assert_eq!(b.max_abs_curvature().value, f64::INFINITY);
        let b = bez([(0.0, 0.0), (1.0, 1.0), (2.0, 0.0), (2.0, 0.0)]);
        assert_eq!(b.max_abs_curvature().value, f64::INFINITY);
        // A point.
        let b = bez([(1.0, 2.0); 4]);
        assert_eq!(b.max_abs_curvature().value, f64::INFINITY);
    }

    #[test]
    fn straight_segments_are_zero_unless_they_reverse() {
        for p in [
            [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (3.0, 0.0)],
            [(0.0, 0.0), (0.0, 0.0), (2.0, 2.0), (3.0, 3.0)],
            [(0.0, 0.0), (0.0, 0.0), (0.0, 0.0), (3.0, -1.5)],
            [(0.5, 0.25), (1.0, 0.5), (1.0, 0.5), (4.0, 2.0)],
            // Stops at u = ½ (B′ = 0, a double root of the speed) and goes on: no reversal.
            [(0.0, 0.0), (1.0, 0.0), (0.0, 0.0), (1.0, 0.0)],
            [
                (1e6, 1e6),
                (1e6 + 1.0, 1e6 + 2.0),
                (1e6 + 2.0, 1e6 + 4.0),
                (1e6 + 4.0, 1e6 + 8.0),
            ],
        ] {
            assert_eq!(
                bez(p).max_abs_curvature(),
                CurvatureMax { value: 0.0, u: 0.0 },
                "{p:?}"
            );
        }
        for p in [
            [(0.0, 0.0), (2.0, 0.0), (-1.0, 0.0), (1.0, 0.0)],
            [(0.0, 0.0), (1.0, 1.0), (-1.0, -1.0), (-2.0, -2.0)],
            [(0.0, 0.0), (0.0, 0.0), (2.0, 0.0), (1.0, 0.0)],
        ] {
            let m = bez(p).max_abs_curvature();
            assert_eq!(m.value, f64::INFINITY, "{p:?}");
            assert!(m.u > 0.0 && m.u < 1.0, "{p:?}: {m:?}");
        }
    }

    #[test]
    fn non_finite_control_points_give_infinity_not_nan() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let b = bez([(0.0, 0.0), (1.0, bad), (2.0, 0.0), (3.0, 1.0)]);
            assert_eq!(b.max_abs_curvature(), INFINITE_AT_0);
        }
        // Huge but finite: differences would overflow.
        let h = f64::MAX / 2.0;
        let b = bez([(-h, -h), (h, -h), (h, h), (-h, h)]);
        let m = b.max_abs_curvature();
        assert!(
            m.value > 0.0 && m.value.is_finite() && m.value < 1e-300,
            "{m:?}"
        );
        // Tiny: κ overflows to +∞ (an upper bound); subnormal spans.
        let t = 1e-310;
        let b = bez([(0.0, 0.0), (t, t), (2.0 * t, 0.0), (3.0 * t, t)]);
        assert_eq!(b.max_abs_curvature().value, f64::INFINITY);
    }

    #[test]
    fn coefficients_of_n_match_its_direct_evaluation() {
        let b = bez([(0.0, 0.0), (1.0, 2.0), (3.0, -1.0), (4.0, 1.0)]);
        let p = Prepared::new(&b).ok().unwrap();
        let (g, _) = p.global_g();
        // The recomputed coefficients on [⅛, ¾] are w² times the subdivided ones.
        let whole = Node {
            lo: 0.0,
            hi: 1.0,
            bits: 0,
            g,
            tau: 0.0,
            fresh: true,
            to_g: 1.0,
        };
        let (_, right) = split(&g, 0.125);
        let (mid, _) = split(&right, (0.75 - 0.125) / 0.875);
        let local = p.recompute(&Node {
            lo: 0.125,
            hi: 0.75,
            bits: 3,
            ..whole
        });
        for (k, (l, m)) in local.g.iter().zip(mid).enumerate() {
            assert!((l - 0.625 * 0.625 * m).abs() <= 1e-12 * max_abs(&g), "{k}");
        }
        for i in 0..=16 {
            let u = f64::from(i) / 16.0;
            let (mut w, mut val) = (g, 0.0);
            for k in 1..6 {
                for j in 0..6 - k {
                    w[j] += u * (w[j + 1] - w[j]);
                }
                val = w[0];
            }
            let (n, en, _) = p.n_direct(&p.local(u));
            assert!(
                (val / 10.0 - n).abs() <= 1e-12 * max_abs(&g),
                "{u}: {val} {n} {en}"
            );
        }
    }

    #[test]
    fn a_sharp_turn_between_the_old_samples() {
        // A sharp turn (|κ| ≈ 145 on a unit polygon) whose peak lies between 32 samples: the
        // sampled search this module replaced reported 2.6 % low (`tests/curvature.rs`).
        let b = bez([
            (0.0, 0.0),
            (1.0, 0.0),
            (0.157_75, 0.028_5),
            (0.027_7, 0.437_3),
        ]);
        let exact = b.max_abs_curvature().value;
        let o = oracle(&b);
        assert!(exact >= o && (exact - o) / o < 1e-12, "{exact} {o}");
    }

    #[test]
    fn fixed_cases_against_the_oracle() {
        let cases = [
            // the standard quarter circle
            [
                (1.0, 0.0),
                (1.0, 0.552_284_749_831),
                (0.552_284_749_831, 1.0),
                (0.0, 1.0),
            ],
            // S-curve (an inflection)
            [(0.0, 0.0), (1.0, 1.0), (2.0, -1.0), (3.0, 0.0)],
            // symmetric arc
            [(-1.0, 0.0), (-0.5, 0.8), (0.5, 0.8), (1.0, 0.0)],
            // loop
            [(0.0, 0.0), (2.0, 1.0), (-1.0, 1.0), (1.0, 0.0)],
            // near-cusps: the cusp of (0,0),(1,1),(0,1),(1,0) opened to min |d| = 10⁻⁶, 10⁻⁴
            [(0.0, 0.0), (1.0, 1.0), (0.0, 1.0), (1.000_004, 0.0)],
            [(0.0, 0.0), (1.0, 1.0), (0.0, 1.0), (1.0004, 0.0)],
            // nearly straight ones (the second: collinear up to the rounding of a rotation,
            // a speed minimum of 0.03 and |κ| ≤ 4·10⁻¹⁵, found by the proptest below)
            [
                (0.0, -0.0),
                (-0.473_900_052_637_153_35, -0.098_990_445_225_351_04),
                (0.072_915_614_828_234_42, 0.015_230_952_466_792_895),
                (-0.693_255_548_239_379_1, -0.144_810_440_499_581_33),
            ],
            [(0.0, 0.0), (1.0, 1e-9), (2.0, -1e-9), (3.0, 0.0)],
            // A nearly collinear reversal with its peak (3.8·10¹⁵) in a wide noise band of N:
            // the location loss from global bounds on N′ was 2.1·10⁻⁹ relative.
            [
                (0.0, 0.0),
                (0.209_362_558_773_123_49, -5.424_046_589_804_413e-7),
                (-0.227_563_545_198_675_72, -1.392_069_949_226_041_8e-7),
                (0.669_333_573_123_952_7, 1.003_428_408_965_099e-6),
            ],
            [(0.0, 0.0), (1.0, 0.0), (1.05, 0.9), (1.1, 1.8)],
        ];
        for p in cases {
            check(&bez(p), 1e-9).unwrap();
        }
    }

    // --- Random segments -------------------------------------------------------------------

    fn coord() -> impl Strategy<Value = f64> {
        -1.0..1.0_f64
    }

    /// Scale 10^e, e ∈ [−6, 6], and an offset of up to 10⁶ scales... or 10⁶ m.
    fn placed(p: [(f64, f64); 4], e: i32, off: (f64, f64)) -> CubicBezier {
        let s = 10f64.powi(e);
        bez(p.map(|(x, y)| (off.0 + x * s, off.1 + y * s)))
    }

    fn generic() -> impl Strategy<Value = CubicBezier> {
        (
            [
                (coord(), coord()),
                (coord(), coord()),
                (coord(), coord()),
                (coord(), coord()),
            ],
            -6..=6_i32,
            (-1e6..1e6_f64, -1e6..1e6_f64),
            0..3_usize,
        )
            .prop_map(|(p, e, off, far)| {
                // Far from the origin only for spans ≥ 1 mm (below that the coordinates
                // cannot hold the shape: the spacing of f64 at 10⁶ is 1.2·10⁻¹⁰).
                let off = if far == 0 && e >= -3 { off } else { (0.0, 0.0) };
                placed(p, e, off)
            })
    }

    /// A near-cusp: d(u) = (u − u₀) g + m n + (u − u₀)² h with |g| = 1 and n ⊥ g: min |B′|
    /// ≈ 3m of a unit-size polygon, m ∈ [10⁻⁸, 10⁻¹].
    fn near_cusp() -> impl Strategy<Value = CubicBezier> {
        (
            0.05..0.95_f64,
            0.0..std::f64::consts::TAU,
            -8.0..-1.0_f64,
            (coord(), coord()),
            -6..=3_i32,
        )
            .prop_map(|(u0, ang, lm, h, e)| {
                let g = [ang.cos(), ang.sin()];
                let n = [-g[1], g[0]];
                let m = 10f64.powf(lm);
                let at = |t: f64| [0, 1].map(|c| t * g[c] + m * n[c] + t * t * [h.0, h.1][c]);
                let d0 = at(-u0);
                let d2 = at(1.0 - u0);
                // blossom d(0, 1)
                let t0 = -u0;
                let t1 = 1.0 - u0;
                let d1 =
                    [0, 1].map(|c| 0.5 * (t0 + t1) * g[c] + m * n[c] + t0 * t1 * [h.0, h.1][c]);
                let p0 = (0.0, 0.0);
                let p1 = (p0.0 + d0[0], p0.1 + d0[1]);
                let p2 = (p1.0 + d1[0], p1.1 + d1[1]);
                let p3 = (p2.0 + d2[0], p2.1 + d2[1]);
                placed([p0, p1, p2, p3], e, (0.0, 0.0))
            })
    }

    /// Collinear control polygon with a reversal, then pushed off the line by 10⁻⁶…10⁻²: a
    /// near-cusp from an almost straight segment.
    fn nearly_collinear_reversal() -> impl Strategy<Value = CubicBezier> {
        (
            [-1.0..1.0_f64, -1.0..1.0, -1.0..1.0],
            [coord(), coord(), coord()],
            -6.0..-2.0_f64,
            0.0..std::f64::consts::TAU,
        )
            .prop_map(|(t, perp, le, ang)| {
                let (c, s) = (ang.cos(), ang.sin());
                let eps = 10f64.powf(le);
                let along = [0.0, t[0], t[0] + t[1], t[0] + t[1] + t[2]];
                let off = [0.0, perp[0], perp[1], perp[2]];
                let p = [0, 1, 2, 3].map(|i| {
                    let (a, o) = (along[i], eps * off[i]);
                    (a * c - o * s, a * s + o * c)
                });
                bez(p)
            })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        #[test]
        fn generic_segments_match_the_oracle(b in generic()) {
            check(&b, 1e-9).map_err(TestCaseError::fail)?;
        }

        #[test]
        fn near_cusps_match_the_oracle(b in near_cusp()) {
            check(&b, 1e-9).map_err(TestCaseError::fail)?;
        }

        #[test]
        fn nearly_collinear_reversals_match_the_oracle(b in nearly_collinear_reversal()) {
            check(&b, 1e-9).map_err(TestCaseError::fail)?;
        }

        /// Exactly collinear (integer coordinates on a line through the origin): 0, or +∞ if
        /// the speed changes sign inside; never anything else.
        #[test]
        fn collinear_segments_are_zero_or_infinite(
            t in [-8..8_i32, -8..8, -8..8, -8..8], dir in (-4..=4_i32, -4..=4_i32)
        ) {
            prop_assume!(dir != (0, 0));
            let p = t.map(|t| (f64::from(t * dir.0), f64::from(t * dir.1)));
            let m = bez(p).max_abs_curvature();
            // Reversal: the speed q(u) along the line changes sign in (0, 1).
            // Exactly, in integers: 1000² q(i/1000) at 999 points; two roots of these small
            // integer quadratics are at least 1/32 apart, so no sign change hides between.
            let d = [t[1] - t[0], t[2] - t[1], t[3] - t[2]].map(i64::from);
            let q = |i: i64| d[0] * (1000 - i).pow(2) + 2 * d[1] * i * (1000 - i) + d[2] * i * i;
            let signs: Vec<i64> = (1..1000).map(q).filter(|x| *x != 0).map(i64::signum).collect();
            let reverses = signs.windows(2).any(|w| w[0] != w[1]);
            if d == [0; 3] || reverses {
                prop_assert_eq!(m.value, f64::INFINITY);
            } else {
                prop_assert_eq!(m.value, 0.0);
            }
        }

        /// Any bits at all: no panic, never NaN.
        #[test]
        fn any_input_is_not_nan(v in prop::array::uniform8(prop::num::f64::ANY)) {
            let b = bez([(v[0], v[1]), (v[2], v[3]), (v[4], v[5]), (v[6], v[7])]);
            let m = b.max_abs_curvature();
            prop_assert!(!m.value.is_nan() && m.value >= 0.0 && !m.u.is_nan());
        }
    }
}
