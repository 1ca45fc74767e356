//! The corner circles: the convex corners of the blocked cells and the free arcs of their circles.
//!
//! The configuration-space obstacle of a blocked cell for a disk of radius r is the cell grown
//! by r, a rounded square; the union's boundary bends (convexly) only on circles of radius r
//! around the **convex corners** of the blocked region: lattice points with exactly one of
//! their four cells blocked (the map's outside counts as blocked, so a border adds none). Of
//! such a circle only the quarter facing away from the blocked cell can bound free space, and
//! of that quarter only the angles where the circle keeps distance r from every other blocked
//! cell and from the outside: its **free arcs**, each a node of the tangent graph.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Point2, Vector2};

use super::Work;
use super::index::{Buckets, Rect, rect_distance};
use crate::clearance::Obstacles;
use crate::error::Result;
use crate::map::OccupancyGrid;

/// A free arc of the circle of radius r around a convex corner: the angles
/// `quadrant · π/2 + [lo, hi]`, `0 ≤ lo < hi ≤ π/2`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CornerArc {
    pub centre: Point2<f64>,
    /// 0 = north-east (angles 0…π/2), 1 = north-west, 2 = south-west, 3 = south-east: the
    /// quarter opposite the corner's blocked cell.
    pub quadrant: u8,
    pub lo: f64,
    pub hi: f64,
    /// The unit vectors at `lo`, at `hi` and halfway.
    first: Vector2<f64>,
    last: Vector2<f64>,
    mid: Vector2<f64>,
    /// The cosine and sine of half the arc's angle.
    half: (f64, f64),
}

impl CornerArc {
    /// The arc `[lo, hi]` (relative angles) of `quadrant` around `centre`.
    pub(crate) fn new(centre: Point2<f64>, quadrant: u8, lo: f64, hi: f64) -> CornerArc {
        let q = f64::from(quadrant) * FRAC_PI_2;
        let unit = |a: f64| Vector2::new(a.cos(), a.sin());
        CornerArc {
            centre,
            quadrant,
            lo,
            hi,
            first: unit(q + lo),
            last: unit(q + hi),
            mid: unit(q + 0.5 * (lo + hi)),
            half: (0.5 * (hi - lo)).sin_cos(),
        }
    }

    /// The absolute angle (rad) of relative angle `t`.
    pub(crate) fn absolute(&self, t: f64) -> f64 {
        f64::from(self.quadrant) * FRAC_PI_2 + t
    }

    /// The angle of the unit vector `n` relative to the start of the arc's quadrant, in
    /// (−π, π].
    pub(crate) fn relative(&self, n: Vector2<f64>) -> f64 {
        let t = n.y.atan2(n.x) - f64::from(self.quadrant) * FRAC_PI_2;
        if t <= -std::f64::consts::PI {
            t + 2.0 * std::f64::consts::PI
        } else if t > std::f64::consts::PI {
            t - 2.0 * std::f64::consts::PI
        } else {
            t
        }
    }

    /// True if the unit vector `n` points into the arc, widened by about `tolerance` (rad)
    /// at both ends: between its end vectors by the cross products, on its side by the dot
    /// product (the arc spans at most a right angle).
    pub(crate) fn contains(&self, n: Vector2<f64>, tolerance: f64) -> bool {
        self.first.perp(&n) >= -tolerance
            && n.perp(&self.last) >= -tolerance
            && self.mid.dot(&n) > 0.0
    }

    /// True if some direction of this arc, turned by half a turn when `opposite`, lies
    /// within `tolerance` (rad) of `other`'s arc: the tangents between two equal circles have
    /// the same normal at both ends (outer) or opposite ones (inner).
    ///
    /// In closed form: the angle between the arcs' middles is at most the sum A of their half
    /// angles plus the tolerance t, i.e. the middles' dot product is at least cos(A + t), which
    /// is at least cos A − t sin A − t² (both half angles are at most π/4, so A + t < π).
    pub(crate) fn faces(&self, other: &CornerArc, opposite: bool, tolerance: f64) -> bool {
        let dot = self.mid.dot(&other.mid);
        let dot = if opposite { -dot } else { dot };
        let ((s1, c1), (s2, c2)) = (self.half, other.half);
        let (cos_a, sin_a) = (c1 * c2 - s1 * s2, s1 * c2 + c1 * s2);
        dot >= cos_a - tolerance * sin_a - tolerance * tolerance
    }

    /// The relative angle of the unit vector `n`, clamped into `[lo, hi]`.
    pub(crate) fn angle_of(&self, n: Vector2<f64>) -> f64 {
        // an n a rounding error before the quadrant's start comes out near −0, not near 2π
        self.relative(n).clamp(self.lo, self.hi)
    }

    /// The point of the circle (radius `r`) at relative angle `t`.
    pub(crate) fn point(&self, r: f64, t: f64) -> Point2<f64> {
        let a = self.absolute(t);
        self.centre + Vector2::new(a.cos(), a.sin()) * r
    }
}

/// The free arcs of every convex corner of `grid`'s blocked cells for circles of radius `r`:
/// the angles where the circle's points are at distance ≥ `rho` from every other blocked cell
/// and from the outside of the map.
pub(crate) fn corner_arcs(
    grid: &OccupancyGrid,
    obstacles: &Obstacles,
    r: f64,
    rho: f64,
    work: &mut Work,
) -> Result<(Vec<CornerArc>, usize)> {
    let o = grid.origin();
    let size = grid.size();
    let map: Rect = [o.x, o.y, o.x + size.x, o.y + size.y];
    let rects: Vec<Rect> = obstacles
        .rects()
        .map(|(a, b)| [a.x, a.y, b.x, b.y])
        .collect();
    work.spend(rects.len())?;
    let index = Buckets::new(&rects, map, 2.0 * r);
    let blocked =
        |ix: isize, iy: isize| ix < 0 || iy < 0 || !grid.is_free(ix as usize, iy as usize);
    let mut arcs = Vec::new();
    let mut crit = Vec::new();
    let mut near = Vec::new();
    let mut convex = 0;
    for (cells, rect) in obstacles.cell_rects().zip(rects.iter()) {
        let [ix0, iy0, ix1, iy1] = cells.map(|i| i as isize);
        // each corner of the rectangle, the quadrant of its rectangle and the quadrant's arc
        let corners = [
            ((ix0, iy0), Point2::new(rect[0], rect[1]), 0u8),
            ((ix1, iy0), Point2::new(rect[2], rect[1]), 1),
            ((ix1, iy1), Point2::new(rect[2], rect[3]), 2),
            ((ix0, iy1), Point2::new(rect[0], rect[3]), 3),
        ];
        for ((i, j), centre, inside) in corners {
            // the cells NE, NW, SW, SE of lattice point (i, j)
            let around = [(i, j), (i - 1, j), (i - 1, j - 1), (i, j - 1)];
            if around.iter().filter(|&&(x, y)| blocked(x, y)).count() != 1 {
                continue;
            }
            convex += 1;
            let quadrant = (inside + 2) % 4;
            let reach = r + rho;
            near.clear();
            near.extend(
                index
                    .near([
                        centre.x - reach,
                        centre.y - reach,
                        centre.x + reach,
                        centre.y + reach,
                    ])
                    .map(|i| rects[i as usize])
                    .filter(|q| {
                        let d = rect_distance(centre, q);
                        d > 0.0 && d < reach
                    }),
            );
            work.spend(near.len() + 1)?;
            free_arcs(centre, quadrant, r, rho, &near, map, &mut crit, &mut arcs);
        }
    }
    Ok((arcs, convex))
}

/// Appends to `arcs` the free arcs of the circle (`centre`, `r`) in `quadrant`: where it keeps
/// distance ≥ `rho` from the rectangles `near` and from the outside of `map`.
///
/// The blocked angles are the circle's points inside a rectangle grown by `rho`, whose
/// border lies on the four lines offset by `rho` and the four circles of radius `rho` around
/// its corners (and, for the map, on four lines). Between two consecutive crossings of the
/// circle with these curves a point is either free or not throughout, so one test at the
/// middle of each piece decides it exactly.
#[allow(clippy::too_many_arguments)]
fn free_arcs(
    centre: Point2<f64>,
    quadrant: u8,
    r: f64,
    rho: f64,
    near: &[Rect],
    map: Rect,
    crit: &mut Vec<f64>,
    arcs: &mut Vec<CornerArc>,
) {
    let arc = CornerArc::new(centre, quadrant, 0.0, FRAC_PI_2);
    crit.clear();
    let inner = [map[0] + rho, map[1] + rho, map[2] - rho, map[3] - rho];
    let mut angles = Vec::with_capacity(4);
    let verticals = near.iter().flat_map(|q| [q[0] - rho, q[2] + rho]);
    for x in verticals.chain([inner[0], inner[2]]) {
        let k = (x - centre.x) / r;
        if k.abs() <= 1.0 {
            angles.extend([k.acos(), -k.acos()]);
        }
    }
    let horizontals = near.iter().flat_map(|q| [q[1] - rho, q[3] + rho]);
    for y in horizontals.chain([inner[1], inner[3]]) {
        let k = (y - centre.y) / r;
        if k.abs() <= 1.0 {
            angles.extend([k.asin(), std::f64::consts::PI - k.asin()]);
        }
    }
    for q in near {
        for corner in [(q[0], q[1]), (q[2], q[1]), (q[2], q[3]), (q[0], q[3])] {
            let w = Point2::new(corner.0, corner.1) - centre;
            let d = w.norm();
            if d < r + rho && d > (r - rho).abs() {
                let cos = ((r * r + d * d - rho * rho) / (2.0 * r * d)).clamp(-1.0, 1.0);
                let (phi, alpha) = (w.y.atan2(w.x), cos.acos());
                angles.extend([phi - alpha, phi + alpha]);
            }
        }
    }
    crit.extend(
        angles
            .into_iter()
            .map(|a| arc.relative(Vector2::new(a.cos(), a.sin())))
            .filter(|t| *t > 0.0 && *t < FRAC_PI_2),
    );
    crit.push(0.0);
    crit.push(FRAC_PI_2);
    crit.sort_by(f64::total_cmp);
    let free = |t: f64| {
        let p = arc.point(r, t);
        p.x >= inner[0]
            && p.y >= inner[1]
            && p.x <= inner[2]
            && p.y <= inner[3]
            && near.iter().all(|q| rect_distance(p, q) >= rho)
    };
    let mut open: Option<f64> = None;
    for w in crit.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        if t1 <= t0 {
            continue;
        }
        match (free(0.5 * (t0 + t1)), open) {
            (true, None) => open = Some(t0),
            (false, Some(lo)) => {
                arcs.push(CornerArc::new(centre, quadrant, lo, t0));
                open = None;
            }
            _ => {}
        }
    }
    if let Some(lo) = open {
        arcs.push(CornerArc::new(centre, quadrant, lo, FRAC_PI_2));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On random grids: the convex corners are the lattice points with one blocked cell of
    /// four, and along each corner's quarter circle the free arcs are exactly the angles where
    /// `Obstacles::distance` (an independent exact distance) is at least ρ, sampled every
    /// 0.1° away from the arcs' ends.
    #[test]
    fn free_arcs_match_sampled_distances() {
        let mut next = super::super::tests::uniform(0xD1B5_4A32_D192_ED03);
        for case in 0..30 {
            let (w, h) = (4 + (next() * 8.0) as usize, 4 + (next() * 8.0) as usize);
            let res = 0.05 + next() * 0.2;
            let origin = Point2::new(next() * 4.0 - 2.0, next() * 4.0 - 2.0);
            let density = 0.1 + 0.4 * next();
            let blocked: Vec<bool> = (0..w * h).map(|_| next() < density).collect();
            let grid = OccupancyGrid::from_blocked(w, h, res, origin, blocked).unwrap();
            let obstacles = Obstacles::new(&grid);
            let r = res * (0.2 + 1.5 * next());
            let rho = r - 0.5e-9;
            let mut work = Work {
                used: 0,
                limit: usize::MAX,
            };
            let (arcs, convex) = corner_arcs(&grid, &obstacles, r, rho, &mut work).unwrap();
            let is_blocked =
                |i: isize, j: isize| i < 0 || j < 0 || !grid.is_free(i as usize, j as usize);
            let mut corners = Vec::new();
            for j in 0..=h as isize {
                for i in 0..=w as isize {
                    let around = [(i, j), (i - 1, j), (i - 1, j - 1), (i, j - 1)];
                    let b: Vec<usize> = (0..4)
                        .filter(|&k| is_blocked(around[k].0, around[k].1))
                        .collect();
                    if b.len() == 1 {
                        let c = origin + Vector2::new(i as f64 * res, j as f64 * res);
                        corners.push((c, ((b[0] + 2) % 4) as u8));
                    }
                }
            }
            assert_eq!(convex, corners.len(), "case {case}");
            for (c, q) in corners {
                let mine: Vec<&CornerArc> = arcs
                    .iter()
                    .filter(|a| a.quadrant == q && (a.centre - c).norm() < 1e-9 * res)
                    .collect();
                for k in 0..=900 {
                    let t = FRAC_PI_2 * f64::from(k) / 900.0;
                    let near_end = mine
                        .iter()
                        .any(|a| (t - a.lo).abs() < 1e-6 || (t - a.hi).abs() < 1e-6);
                    if near_end {
                        continue;
                    }
                    let a = f64::from(q) * FRAC_PI_2 + t;
                    let p = c + Vector2::new(a.cos(), a.sin()) * r;
                    let free = obstacles.distance(p) >= rho;
                    let inside = mine.iter().any(|a| a.lo <= t && t <= a.hi);
                    assert_eq!(
                        free, inside,
                        "case {case}: corner {c:?} q {q} at {t}: {mine:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn containment_and_facing() {
        let arc = CornerArc::new(Point2::origin(), 1, 0.2, 1.0);
        let at = |a: f64| Vector2::new(a.cos(), a.sin());
        let q = FRAC_PI_2;
        assert!(arc.contains(at(q + 0.5), 0.0));
        assert!(arc.contains(at(q + 0.2), 1e-12));
        assert!(arc.contains(at(q + 1.0), 1e-12));
        assert!(!arc.contains(at(q + 0.19), 1e-3));
        assert!(!arc.contains(at(q + 1.01), 1e-3));
        assert!(!arc.contains(at(q + 0.5 + std::f64::consts::PI), 1e-3));
        assert!((arc.angle_of(at(q + 0.7)) - 0.7).abs() < 1e-15);
        assert_eq!(arc.angle_of(at(q + 0.1)), 0.2);
        // NE [0, π/2] and SE [3π/2, 2π] meet at angle 0: they face each other only there
        let ne = CornerArc::new(Point2::origin(), 0, 0.0, FRAC_PI_2);
        let se = CornerArc::new(Point2::origin(), 3, 0.0, FRAC_PI_2);
        let sw = CornerArc::new(Point2::origin(), 2, 0.5, 1.0);
        assert!(ne.faces(&se, false, 1e-9));
        assert!(!ne.faces(&sw, false, 1e-9));
        assert!(ne.faces(&sw, true, 1e-9));
        let se_part = CornerArc::new(Point2::origin(), 3, 0.0, 1.0);
        assert!(!ne.faces(&se_part, false, 1e-3));
    }
}
