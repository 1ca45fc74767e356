//! The common tangents of two circles of equal radius (or of a point and a circle) in closed form.
//!
//! A path that wraps a circle turns left (counter-clockwise, centre on its left) or right; a
//! tangent segment leaves circle `a` in the sense of `a`'s turn and reaches circle `b` in the
//! sense of `b`'s. With signed radii (`turn · radius`, 0 for a point) all cases are one
//! formula: the segment direction `d` satisfies `w · d⊥ = σ` with `w = b − a` and
//! `σ = s_b r_b − s_a r_a`, so `d = u √(1 − σ²/D²) − u⊥ σ/D` (`D = |w|`, `u = w/D`), and the
//! tangent points are `a − s_a r_a d⊥` and `b − s_b r_b d⊥`. Same turns give the two outer
//! tangents of equal circles (σ = 0, parallel to the centre line), opposite turns the two
//! inner ones (σ = ±2r, length √(D² − 4r²)), and a point gives the point–circle tangents
//! (σ = ±r, length √(D² − r²)).

use nalgebra::{Point2, Vector2};

/// Which way a path turns around a circle: the sign of its signed radius.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Turn {
    /// Counter-clockwise: the centre is on the path's left.
    Left,
    /// Clockwise: the centre is on the path's right.
    Right,
}

impl Turn {
    /// +1 for [`Turn::Left`], −1 for [`Turn::Right`].
    pub(crate) fn sign(self) -> f64 {
        match self {
            Turn::Left => 1.0,
            Turn::Right => -1.0,
        }
    }

    /// Both turns, left first.
    pub(crate) const BOTH: [Turn; 2] = [Turn::Left, Turn::Right];

    /// 0 for left, 1 for right (an index).
    pub(crate) fn index(self) -> usize {
        match self {
            Turn::Left => 0,
            Turn::Right => 1,
        }
    }
}

/// A circle with a turn, or a point (`radius == 0`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Disc {
    pub centre: Point2<f64>,
    /// The signed radius: `turn.sign() · r`, or 0 for a point.
    pub signed_radius: f64,
}

/// A tangent segment from one [`Disc`] to another.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Tangent {
    /// The tangent point on the first disc.
    pub from: Point2<f64>,
    /// The tangent point on the second disc.
    pub to: Point2<f64>,
    /// The unit direction of the segment.
    pub direction: Vector2<f64>,
    /// Its length.
    pub length: f64,
}

/// The left normal `v⊥` (v rotated by +90°).
pub(crate) fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

/// The tangent segment that leaves `a` turning its way and reaches `b` turning its way, if
/// there is one: none when the discs overlap too much (`D < |σ|`) or coincide.
pub(crate) fn tangent(a: Disc, b: Disc) -> Option<Tangent> {
    let w = b.centre - a.centre;
    let dist = w.norm();
    let sigma = b.signed_radius - a.signed_radius;
    if dist.is_nan() || dist <= 0.0 || dist < sigma.abs() {
        return None;
    }
    let u = w / dist;
    let sine = sigma / dist;
    let cosine = (1.0 - sine * sine).max(0.0).sqrt();
    let direction = u * cosine - perp(u) * sine;
    let normal = perp(direction);
    let from = a.centre - normal * a.signed_radius;
    let to = b.centre - normal * b.signed_radius;
    Some(Tangent {
        from,
        to,
        direction,
        length: dist * cosine,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn disc(x: f64, y: f64, signed_radius: f64) -> Disc {
        Disc {
            centre: Point2::new(x, y),
            signed_radius,
        }
    }

    /// The segment is tangent at both ends (perpendicular to the radius), leaves and arrives
    /// in each disc's sense of turning, and joins the two tangent points.
    fn assert_tangent(a: Disc, b: Disc, t: &Tangent) {
        assert!(((t.to - t.from).norm() - t.length).abs() < 1e-12);
        assert!((t.direction.norm() - 1.0).abs() < 1e-12);
        if t.length > 1e-9 {
            assert!(((t.to - t.from) / t.length - t.direction).norm() < 1e-12);
        }
        for (d, p) in [(a, t.from), (b, t.to)] {
            let radial = p - d.centre;
            assert!((radial.norm() - d.signed_radius.abs()).abs() < 1e-12);
            assert!(radial.dot(&t.direction).abs() < 1e-12);
            if d.signed_radius != 0.0 {
                // Turning left, the centre is on the left: cross(direction, centre − p) > 0.
                let to_centre = d.centre - p;
                let cross = t.direction.perp(&to_centre);
                assert!(cross * d.signed_radius > 0.0, "{a:?} {b:?} {t:?}");
            }
        }
    }

    #[test]
    fn outer_tangents_are_parallel_to_the_centre_line() {
        let (a, b) = (disc(0.0, 0.0, 1.0), disc(4.0, 0.0, 1.0));
        let t = tangent(a, b).unwrap();
        assert_tangent(a, b, &t);
        // Turning left with the centres on the left: the segment runs along y = −1.
        assert_eq!(t.from, Point2::new(0.0, -1.0));
        assert_eq!(t.to, Point2::new(4.0, -1.0));
        assert_eq!(t.length, 4.0);
        let (a, b) = (disc(0.0, 0.0, -1.0), disc(4.0, 0.0, -1.0));
        let t = tangent(a, b).unwrap();
        assert_eq!(t.from, Point2::new(0.0, 1.0));
    }

    #[test]
    fn inner_tangents_have_length_sqrt_d2_minus_4r2() {
        for (sa, sb) in [(1.0, -1.0), (-1.0, 1.0)] {
            let (a, b) = (disc(1.0, 2.0, sa), disc(4.0, 6.0, sb));
            let t = tangent(a, b).unwrap();
            assert_tangent(a, b, &t);
            assert!((t.length - (25.0f64 - 4.0).sqrt()).abs() < 1e-12);
        }
        // Touching circles: a tangent of length 0 through the contact point.
        let (a, b) = (disc(0.0, 0.0, 1.0), disc(2.0, 0.0, -1.0));
        let t = tangent(a, b).unwrap();
        assert_eq!(t.length, 0.0);
        assert_eq!(t.from, Point2::new(1.0, 0.0));
        // Overlapping circles have no inner tangent, but outer ones.
        assert!(tangent(disc(0.0, 0.0, 1.0), disc(1.5, 0.0, -1.0)).is_none());
        assert!(tangent(disc(0.0, 0.0, 1.0), disc(1.5, 0.0, 1.0)).is_some());
        assert!(tangent(disc(0.0, 0.0, 1.0), disc(0.0, 0.0, 1.0)).is_none());
    }

    #[test]
    fn point_circle_tangents_have_length_sqrt_d2_minus_r2() {
        for s in [1.0, -1.0] {
            let (p, c) = (disc(0.0, 0.0, 0.0), disc(3.0, 4.0, s));
            let t = tangent(p, c).unwrap();
            assert_tangent(p, c, &t);
            assert!((t.length - 24.0f64.sqrt()).abs() < 1e-12);
            assert_eq!(t.from, p.centre);
            let back = tangent(c, p).unwrap();
            assert_tangent(c, p, &back);
        }
        // A point inside the circle has no tangent; on it, one of length 0.
        assert!(tangent(disc(0.5, 0.0, 0.0), disc(0.0, 0.0, 1.0)).is_none());
        assert_eq!(
            tangent(disc(1.0, 0.0, 0.0), disc(0.0, 0.0, 1.0))
                .unwrap()
                .length,
            0.0
        );
    }

    #[test]
    fn every_sign_combination_is_tangent() {
        let mut uniform = super::super::tests::uniform(0x2545_F491_4F6C_DD1D);
        let mut next = move || uniform() * 10.0 - 5.0;
        for _ in 0..500 {
            let (ax, ay, bx, by) = (next(), next(), next(), next());
            let r = next().abs() / 5.0 + 0.01;
            for (sa, sb) in [(r, r), (r, -r), (-r, r), (-r, -r), (0.0, r), (-r, 0.0)] {
                let (a, b) = (disc(ax, ay, sa), disc(bx, by, sb));
                if let Some(t) = tangent(a, b) {
                    assert_tangent(a, b, &t);
                }
            }
        }
    }
}
