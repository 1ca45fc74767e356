//! Closed-form distances between points, segments, convex hulls and axis-aligned rectangles.

use nalgebra::Point2;
use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::math::Vector;

/// `p` as a parry vector.
pub(super) fn v(p: Point2<f64>) -> Vector {
    Vector::new(p.x, p.y)
}

// `sqrt(dx² + dy²)`, not `hypot`: the points reaching these are inside the map (the border
// distance is taken first) and maps lie within 10⁹ m of the origin, so the squares cannot
// overflow; glibc's `hypot`, which guards against that, was a fifth of a plan's time.

/// Distance from `p` to the closed box `[mins, maxs]`: the gap on each axis (0 inside), as
/// parry's `Aabb` point query clamps.
pub(super) fn aabb_point_distance(mins: Vector, maxs: Vector, p: Vector) -> f64 {
    aabb_point_distance_squared(mins, maxs, p).sqrt()
}

/// Distance between the closed boxes `[mins, maxs]` and `b`: the gap on each axis (0 where they
/// overlap).
pub(super) fn aabb_aabb_distance(mins: Vector, maxs: Vector, b: &Aabb) -> f64 {
    aabb_aabb_distance_squared(mins, maxs, b).sqrt()
}

/// The square of [`aabb_aabb_distance`].
pub(super) fn aabb_aabb_distance_squared(mins: Vector, maxs: Vector, b: &Aabb) -> f64 {
    let dx = (mins.x - b.maxs.x).max(b.mins.x - maxs.x).max(0.0);
    let dy = (mins.y - b.maxs.y).max(b.mins.y - maxs.y).max(0.0);
    dx * dx + dy * dy
}

/// Squared distance from `p` to the closed box `[mins, maxs]` (see [`aabb_point_distance`]).
fn aabb_point_distance_squared(mins: Vector, maxs: Vector, p: Vector) -> f64 {
    let dx = (mins.x - p.x).max(p.x - maxs.x).max(0.0);
    let dy = (mins.y - p.y).max(p.y - maxs.y).max(0.0);
    dx * dx + dy * dy
}

/// True if segment `ab` meets the closed rectangle.
///
/// Separating axes, without divisions: the segment's bounding box overlaps the rectangle, and
/// the rectangle's corners are not all strictly on one side of the segment's line (a point
/// segment: its line's sides are all 0, so it meets where it lies in the rectangle).
fn segment_meets_rect(a: Vector, b: Vector, rect: &Aabb) -> bool {
    let (lo, hi) = (a.min(b), a.max(b));
    let (mins, maxs) = (rect.mins, rect.maxs);
    if lo.x > maxs.x || hi.x < mins.x || lo.y > maxs.y || hi.y < mins.y {
        return false;
    }
    let d = b - a;
    let side = |x: f64, y: f64| d.perp_dot(Vector::new(x, y) - a);
    let sides = [
        side(mins.x, mins.y),
        side(maxs.x, mins.y),
        side(maxs.x, maxs.y),
        side(mins.x, maxs.y),
    ];
    sides.iter().any(|&s| s >= 0.0) && sides.iter().any(|&s| s <= 0.0)
}

/// Liang–Barsky clipping: narrows `t` to the parameters where `a + t d` lies in the closed
/// box `[lo, hi]` (infinite bounds allowed); false if none is left.
pub(super) fn clip(a: Vector, d: Vector, lo: Vector, hi: Vector, t: &mut (f64, f64)) -> bool {
    for (p, dp, lo, hi) in [(a.x, d.x, lo.x, hi.x), (a.y, d.y, lo.y, hi.y)] {
        if dp == 0.0 {
            if p < lo || p > hi {
                return false;
            }
        } else {
            let (ta, tb) = ((lo - p) / dp, (hi - p) / dp);
            t.0 = t.0.max(ta.min(tb));
            t.1 = t.1.min(ta.max(tb));
            if t.0 > t.1 {
                return false;
            }
        }
    }
    true
}

/// Distance from segment `ab` to the closed rectangle.
pub(super) fn segment_rect_distance(a: Vector, b: Vector, rect: &Aabb) -> f64 {
    if segment_meets_rect(a, b, rect) {
        return 0.0;
    }
    // Disjoint convex sets: the distance is attained at a vertex of one of them. (One square
    // root of the least square: the same value as the least root, the root being monotone
    // and correctly rounded.) A corner whose projection on the segment's line falls at or
    // beyond an end is no closer to the segment than that end is to the rectangle: only the
    // corners that project inside it are measured (one division each).
    let mut d2 = aabb_point_distance_squared(rect.mins, rect.maxs, a)
        .min(aabb_point_distance_squared(rect.mins, rect.maxs, b));
    let d = b - a;
    let len2 = d.dot(d);
    for c in rect.vertices() {
        let along = (c - a).dot(d);
        if along > 0.0 && along < len2 {
            d2 = d2.min((a + d * (along / len2) - c).length_squared());
        }
    }
    d2.sqrt()
}

/// Twice the signed area of triangle `abc`: > 0 counter-clockwise (the orientation predicate).
fn orient(a: Vector, b: Vector, c: Vector) -> f64 {
    (b - a).perp_dot(c - a)
}

/// True if `c` lies in the non-degenerate triangle `abd` (borders included).
fn in_triangle(c: Vector, a: Vector, b: Vector, d: Vector) -> bool {
    if orient(a, b, d) == 0.0 {
        return false; // degenerate: covered by the segment tests
    }
    let (o1, o2, o3) = (orient(a, b, c), orient(b, d, c), orient(d, a, c));
    (o1 >= 0.0 && o2 >= 0.0 && o3 >= 0.0) || (o1 <= 0.0 && o2 <= 0.0 && o3 <= 0.0)
}

/// Exact distance from the convex hull of 1–4 points to a rectangle.
///
/// Degenerate hulls (coincident or collinear points) need no special case: the hull is the
/// union of the triangles and segments spanned by the points, so it meets the rectangle iff a
/// rectangle corner lies in one of those triangles or one of those segments meets it; and when
/// they are disjoint the distance is attained on a hull edge, which is one of the segments.
pub(super) fn hull_rect_distance(pts: &[Vector], rect: &Aabb) -> f64 {
    let n = pts.len();
    match *pts {
        [p] => return aabb_point_distance(rect.mins, rect.maxs, p),
        [a, b] => return segment_rect_distance(a, b, rect),
        _ => {}
    }
    if n >= 3 {
        let corners = rect.vertices();
        for i in 0..n {
            for j in i + 1..n {
                for k in j + 1..n {
                    if corners
                        .iter()
                        .any(|&c| in_triangle(c, pts[i], pts[j], pts[k]))
                    {
                        return 0.0;
                    }
                }
            }
        }
    }
    let mut d = f64::INFINITY;
    for i in 0..n {
        for j in i + 1..n {
            d = d.min(segment_rect_distance(pts[i], pts[j], rect));
            if d == 0.0 {
                return 0.0;
            }
        }
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::clearance::Obstacles;
    use crate::clearance::oracles::{arb_grid, map_point};
    use parry2d_f64::query::PointQuery;
    use proptest::prelude::*;

    /// Squared distance from `c` to segment `ab`: its projection on the line, clamped to the
    /// segment.
    fn point_segment_distance_squared(c: Vector, a: Vector, b: Vector) -> f64 {
        let d = b - a;
        let len2 = d.dot(d);
        let t = if len2 > 0.0 {
            ((c - a).dot(d) / len2).clamp(0.0, 1.0)
        } else {
            0.0
        };
        (a + d * t - c).length_squared()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(300))]

        #[test]
        fn hull_distance_agrees_with_parry_gjk(
            g in arb_grid(),
            quad in proptest::collection::vec((-0.1..1.1f64, -0.1..1.1f64), 4),
        ) {
            use parry2d_f64::math::Pose;
            use parry2d_f64::shape::{ConvexPolygon, Cuboid};
            let pts: Vec<Vector> = quad.iter().map(|&(x, y)| v(map_point(&g, x, y))).collect();
            let Some(poly) = ConvexPolygon::from_convex_hull(&pts) else { return Ok(()) };
            let obs = Obstacles::new(&g);
            let rects: Vec<Aabb> = obs.rects().map(|(lo, hi)| Aabb::new(v(lo), v(hi))).collect();
            for rect in &rects {
                let cuboid = Cuboid::new(rect.half_extents());
                let want = parry2d_f64::query::distance(
                    &Pose::IDENTITY, &poly, &Pose::from_translation(rect.center()), &cuboid,
                ).unwrap().distance;
                let d = hull_rect_distance(&pts, rect);
                // parry's hull drops points within its collinearity tolerance of an edge, so
                // its polygon can be smaller than the true hull by up to `dropped`; the
                // distance differs by at most that (the Hausdorff distance of the hulls).
                let dropped = pts
                    .iter()
                    .map(|&p| poly.distance_to_local_point(p, true))
                    .fold(0.0, f64::max);
                let tol = 1e-7 * (1.0 + want);
                prop_assert!(
                    d <= want + tol && d >= want - dropped - tol,
                    "{} vs {} (dropped {})", d, want, dropped
                );
            }
        }
    }

    #[test]
    fn nearly_collinear_hull_vertex_counts() {
        // Found by proptest: (0.501, 0.351) lies 4.6e-5 outside the edge from (0.779, 0.105)
        // to (−0.044, 0.831), so it is a hull vertex (parry's hull drops it). The nearest
        // point to the corner (0.5, 0.5) is on its edge to (−0.044, 0.831); the closed form
        // of that point-segment distance, computed independently, is 0.111418770707919.
        let p = |x, y| Vector::new(x, y);
        let quad = [
            p(0.0, 0.0),
            p(0.779151980245218, 0.10536054987259542),
            p(0.5009482286692847, 0.35064607897811145),
            p(-0.04435119537760423, 0.8312576000090528),
        ];
        let rect = Aabb::new(Vector::new(0.5, 0.5), Vector::new(1.0, 1.0));
        assert!((hull_rect_distance(&quad, &rect) - 0.111418770707919).abs() < 1e-14);
    }

    #[test]
    fn degenerate_hulls() {
        let rect = Aabb::new(Vector::new(0.0, 0.0), Vector::new(1.0, 1.0));
        let p = |x, y| Vector::new(x, y);
        // Coincident points.
        assert_eq!(hull_rect_distance(&[p(2.0, 0.5); 4], &rect), 1.0);
        // Collinear points, the hull is the segment from (2, 3) to (5, 3) → corner (1, 1).
        let line = [p(3.0, 3.0), p(2.0, 3.0), p(5.0, 3.0), p(4.0, 3.0)];
        assert!((hull_rect_distance(&line, &rect) - 5f64.sqrt()).abs() < 1e-15);
        // A triangle swallowing the rectangle.
        let tri = [p(-5.0, -5.0), p(10.0, -5.0), p(-5.0, 10.0), p(-5.0, -5.0)];
        assert_eq!(hull_rect_distance(&tri, &rect), 0.0);
        // A quad around a corner but not touching it: distance to the corner (1, 1).
        let quad = [p(2.0, 1.5), p(1.5, 2.0), p(3.0, 3.0), p(3.0, 2.0)];
        let want = point_segment_distance_squared(p(1.0, 1.0), p(2.0, 1.5), p(1.5, 2.0)).sqrt();
        assert!((hull_rect_distance(&quad, &rect) - want).abs() < 1e-15);
    }

    /// `segment_rect_distance` against the formula it replaced (Liang–Barsky clipping for
    /// contact, then both ends to the rectangle and every corner to the segment, a corner
    /// beyond an end measured to `a + 1·(b − a)` rather than to `b`): within the rounding of
    /// the coordinates wherever they are apart, on random segments (points, axis-parallel
    /// ones, ones grazing a side or a corner) and rectangles; where only one reports contact,
    /// the other's distance is within rounding of 0.
    #[test]
    fn segment_rect_distance_is_the_clipping_formula() {
        let oracle = |a: Vector, b: Vector, rect: &Aabb| {
            if clip(a, b - a, rect.mins, rect.maxs, &mut (0.0, 1.0)) {
                return 0.0;
            }
            let mut d2 = aabb_point_distance_squared(rect.mins, rect.maxs, a)
                .min(aabb_point_distance_squared(rect.mins, rect.maxs, b));
            for c in rect.vertices() {
                d2 = d2.min(point_segment_distance_squared(c, a, b));
            }
            d2.sqrt()
        };
        let mut rng = fastrand::Rng::with_seed(31);
        let grid = |rng: &mut fastrand::Rng| {
            // On a coarse grid half the time: sides, corners and axis-parallel segments.
            if rng.bool() {
                f64::from(rng.i32(-8..8)) * 0.25
            } else {
                rng.f64() * 4.0 - 2.0
            }
        };
        let (mut apart, mut contact) = (0, 0);
        for _ in 0..200_000 {
            let (x0, y0) = (grid(&mut rng), grid(&mut rng));
            let rect = Aabb::new(
                Vector::new(x0, y0),
                Vector::new(x0 + rng.f64() * 1.5, y0 + rng.f64() * 1.5),
            );
            let a = Vector::new(grid(&mut rng), grid(&mut rng));
            let b = if rng.u8(0..8) == 0 {
                a
            } else {
                Vector::new(grid(&mut rng), grid(&mut rng))
            };
            let (got, want) = (segment_rect_distance(a, b, &rect), oracle(a, b, &rect));
            if got > 0.0 && want > 0.0 {
                apart += 1;
                assert!(
                    (got - want).abs() <= 16.0 * f64::EPSILON,
                    "{a} {b} {rect:?}: {got} vs {want}"
                );
            } else {
                contact += 1;
                assert!(got.max(want) <= 1e-12, "{a} {b} {rect:?}: {got} vs {want}");
            }
        }
        assert!(
            apart > 50_000 && contact > 20_000,
            "{apart} apart, {contact} in contact"
        );
    }
}
