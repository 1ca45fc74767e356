//! A quick, sound line-of-sight rejection: the grid cells that lie wholly inside the grown
//! obstacles, and a walk along a segment's cells that stops at the first of them.
//!
//! Every point of a cell at lattice offset (dx, dy) from a blocked cell is within
//! `res · √(dx² + dy²)` of it, so a cell whose nearest blocked cell (or outside cell) is closer
//! than the test radius is **deep**: a segment that meets it collides. The lattice distances
//! come from the exact Euclidean distance transform of Felzenszwalb & Huttenlocher (2012,
//! "Distance transforms of sampled functions", Theory of Computing 8), O(cells). The walk
//! (Amanatides & Woo 1987) is only a shortcut to find a candidate cell: the rejection is proven
//! by an exact segment–box test, and a segment it does not reject is tested exactly.

use nalgebra::Point2;

use crate::map::OccupancyGrid;

/// The deep cells of a map (with a ring of outside cells around it).
pub(crate) struct DeepCells {
    /// Width and height including the ring.
    w: usize,
    h: usize,
    /// World position of the corner of ring cell (0, 0), and the cell side.
    origin: Point2<f64>,
    res: f64,
    deep: Vec<bool>,
}

impl DeepCells {
    /// The cells every point of which is at distance < `radius` from a blocked cell or the
    /// outside (with a margin of 10⁻⁶ of a cell or of the radius, for rounding).
    pub(crate) fn new(grid: &OccupancyGrid, radius: f64) -> DeepCells {
        let (w, h) = (grid.width() + 2, grid.height() + 2);
        let res = grid.resolution();
        let mut d2 = vec![f64::INFINITY; w * h];
        for iy in 0..h {
            for ix in 0..w {
                let inside = ix >= 1 && iy >= 1 && ix <= grid.width() && iy <= grid.height();
                if !inside || !grid.is_free(ix - 1, iy - 1) {
                    d2[iy * w + ix] = 0.0;
                }
            }
        }
        // squared lattice distances: rows, then columns
        let mut line = Vec::new();
        let mut out = Vec::new();
        for iy in 0..h {
            line.clear();
            line.extend_from_slice(&d2[iy * w..(iy + 1) * w]);
            edt_1d(&line, &mut out);
            d2[iy * w..(iy + 1) * w].copy_from_slice(&out);
        }
        for ix in 0..w {
            line.clear();
            line.extend((0..h).map(|iy| d2[iy * w + ix]));
            edt_1d(&line, &mut out);
            for (iy, v) in out.iter().enumerate() {
                d2[iy * w + ix] = *v;
            }
        }
        let limit = (radius - 1e-6 * res.min(radius)) / res;
        let deep = d2.iter().map(|&v| v.sqrt() < limit).collect();
        let o = grid.origin();
        DeepCells {
            w,
            h,
            origin: Point2::new(o.x - res, o.y - res),
            res,
            deep,
        }
    }

    /// True if the segment `ab` provably meets a deep cell, and so collides. The cells in
    /// `recent` (deep cells that stopped recent segments: tangents from one arc often meet the
    /// same wall) are tried before the walk, which adds the one it stops at. `steps` counts the
    /// cells tried.
    pub(crate) fn blocks(
        &self,
        a: Point2<f64>,
        b: Point2<f64>,
        recent: &mut Recent,
        steps: &mut usize,
    ) -> bool {
        let to_cells = |p: Point2<f64>| {
            (
                (p.x - self.origin.x) / self.res,
                (p.y - self.origin.y) / self.res,
            )
        };
        let (x0, y0) = to_cells(a);
        let (x1, y1) = to_cells(b);
        let (wf, hf) = (self.w as f64, self.h as f64);
        if !(x0 >= 0.0 && y0 >= 0.0 && x1 >= 0.0 && y1 >= 0.0)
            || !(x0 < wf && y0 < hf && x1 < wf && y1 < hf)
        {
            return false;
        }
        for &(ix, iy) in &recent.cells[..recent.len] {
            *steps += 1;
            if meets_box(x0, y0, x1, y1, ix, iy) {
                return true;
            }
        }
        let (mut ix, mut iy) = (x0 as usize, y0 as usize);
        let (jx, jy) = (x1 as usize, y1 as usize);
        let (dx, dy) = (x1 - x0, y1 - y0);
        let next_boundary = |p: f64, i: usize, d: f64| {
            if d > 0.0 {
                (i as f64 + 1.0 - p) / d
            } else if d < 0.0 {
                (p - i as f64) / -d
            } else {
                f64::INFINITY
            }
        };
        let (mut tx, mut ty) = (next_boundary(x0, ix, dx), next_boundary(y0, iy, dy));
        let (sx, sy) = (1.0 / dx.abs(), 1.0 / dy.abs());
        let limit = ix.abs_diff(jx) + iy.abs_diff(jy) + 2;
        for _ in 0..limit {
            *steps += 1;
            if self.deep[iy * self.w + ix] && meets_box(x0, y0, x1, y1, ix, iy) {
                recent.add((ix, iy));
                return true;
            }
            if (ix, iy) == (jx, jy) {
                break;
            }
            if tx < ty {
                ix = match (dx > 0.0, ix) {
                    (true, i) if i + 1 < self.w => i + 1,
                    (false, i) if i > 0 => i - 1,
                    _ => break,
                };
                tx += sx;
            } else {
                iy = match (dy > 0.0, iy) {
                    (true, i) if i + 1 < self.h => i + 1,
                    (false, i) if i > 0 => i - 1,
                    _ => break,
                };
                ty += sy;
            }
        }
        false
    }
}

/// The deep cells (ring coordinates) that stopped the latest segments, most recent last.
#[derive(Debug, Default)]
pub(crate) struct Recent {
    cells: [(usize, usize); RECENT],
    len: usize,
}

/// How many deep cells a [`Recent`] keeps.
const RECENT: usize = 6;

impl Recent {
    /// Keeps `cell`, dropping the oldest one when full.
    fn add(&mut self, cell: (usize, usize)) {
        if self.len == RECENT {
            self.cells.copy_within(1..RECENT, 0);
            self.len -= 1;
        }
        self.cells[self.len] = cell;
        self.len += 1;
    }
}

/// True if the segment (x0, y0)–(x1, y1) meets the closed unit box of cell (ix, iy): no
/// separating axis among the box's two and the segment's normal.
fn meets_box(x0: f64, y0: f64, x1: f64, y1: f64, ix: usize, iy: usize) -> bool {
    let (lx, ly) = (ix as f64, iy as f64);
    let apart_x = x0.max(x1) < lx || x0.min(x1) > lx + 1.0;
    let apart_y = y0.max(y1) < ly || y0.min(y1) > ly + 1.0;
    if apart_x || apart_y {
        return false;
    }
    // the box's corners on both sides of the segment's line (or on it)
    let (dx, dy) = (x1 - x0, y1 - y0);
    let side = |x: f64, y: f64| dx * (y - y0) - dy * (x - x0);
    let sides = [
        side(lx, ly),
        side(lx + 1.0, ly),
        side(lx + 1.0, ly + 1.0),
        side(lx, ly + 1.0),
    ];
    sides.iter().any(|&v| v >= 0.0) && sides.iter().any(|&v| v <= 0.0)
}

/// The squared distance transform of one line of `f` (0 at sites, ∞ elsewhere) into `out`:
/// the lower envelope of the parabolas (q − i)² + f(i).
fn edt_1d(f: &[f64], out: &mut Vec<f64>) {
    let n = f.len();
    out.clear();
    out.resize(n, f64::INFINITY);
    let sites: Vec<usize> = (0..n).filter(|&i| f[i].is_finite()).collect();
    if sites.is_empty() {
        return;
    }
    // v: parabola apexes of the envelope, z: where each takes over
    let mut v: Vec<usize> = Vec::with_capacity(sites.len());
    let mut z: Vec<f64> = Vec::with_capacity(sites.len() + 1);
    let meet = |q: usize, p: usize| {
        let (q, p) = (q as f64, p as f64);
        ((f[q as usize] + q * q) - (f[p as usize] + p * p)) / (2.0 * (q - p))
    };
    for &q in &sites {
        while let Some(&p) = v.last() {
            let s = meet(q, p);
            if s <= z[z.len() - 1] {
                v.pop();
                z.pop();
            } else {
                break;
            }
        }
        if v.is_empty() {
            z.clear();
            z.push(f64::NEG_INFINITY);
        } else {
            let s = meet(q, v[v.len() - 1]);
            z.push(s);
        }
        v.push(q);
    }
    let mut k = 0;
    for (q, o) in out.iter_mut().enumerate() {
        while k + 1 < v.len() && z[k + 1] < q as f64 {
            k += 1;
        }
        let d = q as f64 - v[k] as f64;
        *o = d * d + f[v[k]];
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::Occupancy;

    #[test]
    fn edt_matches_brute_force() {
        for pattern in 1..60usize {
            // sites where a pattern's multiples hit 0 mod 7: sparse, dense or none
            let f: Vec<f64> = (0..20)
                .map(|i| match (i * pattern + pattern / 3) % 7 {
                    0 => 0.0,
                    _ => f64::INFINITY,
                })
                .collect();
            let mut out = Vec::new();
            edt_1d(&f, &mut out);
            for (q, &got) in out.iter().enumerate() {
                let brute = (0..f.len())
                    .filter(|&i| f[i] == 0.0)
                    .map(|i| (q as f64 - i as f64).powi(2))
                    .fold(f64::INFINITY, f64::min);
                assert_eq!(got, brute);
            }
        }
    }

    /// Deep cells are exactly those whose nearest blocked cell (or the outside) is nearer than
    /// the radius on the lattice; a segment through one is rejected, one beside it is not.
    #[test]
    fn deep_cells_and_the_walk() {
        let mut grid =
            OccupancyGrid::filled(12, 10, 0.5, Point2::new(-1.0, 2.0), Occupancy::Free).unwrap();
        grid.set(6, 5, Occupancy::Occupied);
        let deep = DeepCells::new(&grid, 0.8);
        for iy in 0..10 {
            for ix in 0..12 {
                let (x, y) = (ix as f64, iy as f64);
                let to_block = (x - 6.0).hypot(y - 5.0);
                let to_outside = (x + 1.0).min(y + 1.0).min(12.0 - x).min(10.0 - y);
                let expected = to_block.min(to_outside) * 0.5 < 0.8 - 1e-6 * 0.5;
                assert_eq!(deep.deep[(iy + 1) * deep.w + ix + 1], expected, "{ix} {iy}");
            }
        }
        let mut steps = 0;
        let mut recent = Recent::default();
        let at = |ix: f64, iy: f64| Point2::new(-1.0 + 0.5 * ix, 2.0 + 0.5 * iy);
        // through the blocked cell, and through its deep neighbourhood
        assert!(deep.blocks(at(3.5, 5.5), at(9.5, 5.5), &mut recent, &mut steps));
        assert!(deep.blocks(at(3.5, 4.5), at(9.5, 4.6), &mut recent, &mut steps));
        // two rows away from it, and away from the border
        assert!(!deep.blocks(at(1.5, 7.5), at(9.5, 7.9), &mut recent, &mut steps));
        assert!(!deep.blocks(at(2.5, 1.1), at(9.5, 3.9), &mut recent, &mut steps));
        assert!(steps > 0);
    }
}
