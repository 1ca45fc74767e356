//! A uniform bucket grid over boxes (obstacle rectangles, corner circles), to find those near
//! a region.

use nalgebra::Point2;

/// An axis-aligned box `[x0, y0, x1, y1]` in world coordinates.
pub(crate) type Rect = [f64; 4];

/// The most buckets of one index: 2²², 16 MB of bucket starts.
const MAX_BUCKETS: usize = 1 << 22;

/// Items (indices of boxes) in the buckets of a uniform grid over an area; a box is in every
/// bucket it overlaps (boxes outside the area in the border buckets).
#[derive(Debug, Clone)]
pub(crate) struct Buckets {
    origin: Point2<f64>,
    side: f64,
    nx: usize,
    ny: usize,
    /// Bucket `b` holds `items[starts[b]..starts[b + 1]]`.
    starts: Vec<u32>,
    items: Vec<u32>,
}

impl Buckets {
    /// Buckets of about `side` (widened so that there are at most 2²² of them) over `area`.
    pub(crate) fn new(boxes: &[Rect], area: Rect, side: f64) -> Buckets {
        let (w, h) = (area[2] - area[0], area[3] - area[1]);
        let side = side
            .max((w * h / MAX_BUCKETS as f64).sqrt())
            .max(w.max(h) / MAX_BUCKETS as f64)
            .max(f64::MIN_POSITIVE);
        let nx = ((w / side).ceil() as usize).clamp(1, MAX_BUCKETS);
        let ny = ((h / side).ceil() as usize).clamp(1, (MAX_BUCKETS / nx).max(1));
        let mut index = Buckets {
            origin: Point2::new(area[0], area[1]),
            side,
            nx,
            ny,
            starts: vec![0; nx * ny + 1],
            items: Vec::new(),
        };
        // a counting sort of the (bucket, box) pairs: count, prefix sums, fill
        for b in boxes {
            for bucket in index.buckets_of(*b) {
                index.starts[bucket + 1] += 1;
            }
        }
        for b in 0..nx * ny {
            index.starts[b + 1] += index.starts[b];
        }
        index.items = vec![0; index.starts[nx * ny] as usize];
        let mut fill = index.starts.clone();
        for (i, b) in boxes.iter().enumerate() {
            for bucket in index.buckets_of(*b) {
                index.items[fill[bucket] as usize] = i as u32;
                fill[bucket] += 1;
            }
        }
        index
    }

    /// The buckets that box `r` overlaps, as indices.
    fn buckets_of(&self, r: Rect) -> impl Iterator<Item = usize> + use<> {
        let [bx0, by0, bx1, by1] = self.range(r);
        let nx = self.nx;
        (by0..=by1).flat_map(move |by| (bx0..=bx1).map(move |bx| by * nx + bx))
    }

    /// The buckets `[bx0, by0, bx1, by1]` (inclusive) that box `r` overlaps.
    pub(crate) fn range(&self, r: Rect) -> [usize; 4] {
        let cell = |v: f64, o: f64, n: usize| {
            let i = ((v - o) / self.side).floor();
            if i.is_nan() || i < 0.0 {
                0
            } else {
                (i as usize).min(n - 1)
            }
        };
        [
            cell(r[0], self.origin.x, self.nx),
            cell(r[1], self.origin.y, self.ny),
            cell(r[2], self.origin.x, self.nx),
            cell(r[3], self.origin.y, self.ny),
        ]
    }

    /// The items of bucket (`bx`, `by`).
    pub(crate) fn bucket(&self, bx: usize, by: usize) -> &[u32] {
        let b = by * self.nx + bx;
        &self.items[self.starts[b] as usize..self.starts[b + 1] as usize]
    }

    /// The box of bucket (`bx`, `by`) (the border buckets also hold what lies beyond).
    pub(crate) fn bucket_box(&self, bx: usize, by: usize) -> Rect {
        let x = |i: usize| self.origin.x + i as f64 * self.side;
        let y = |i: usize| self.origin.y + i as f64 * self.side;
        let x0 = if bx == 0 { f64::NEG_INFINITY } else { x(bx) };
        let y0 = if by == 0 { f64::NEG_INFINITY } else { y(by) };
        let x1 = if bx + 1 == self.nx {
            f64::INFINITY
        } else {
            x(bx + 1)
        };
        let y1 = if by + 1 == self.ny {
            f64::INFINITY
        } else {
            y(by + 1)
        };
        [x0, y0, x1, y1]
    }

    /// The items of every bucket that box `r` overlaps (an item may come more than once).
    pub(crate) fn near(&self, r: Rect) -> impl Iterator<Item = u32> + '_ {
        let [bx0, by0, bx1, by1] = self.range(r);
        (by0..=by1).flat_map(move |by| {
            let b0 = by * self.nx;
            let (s, e) = (self.starts[b0 + bx0], self.starts[b0 + bx1 + 1]);
            self.items[s as usize..e as usize].iter().copied()
        })
    }
}

/// Distance from `p` to box `r`.
pub(crate) fn rect_distance(p: Point2<f64>, r: &Rect) -> f64 {
    let dx = (r[0] - p.x).max(p.x - r[2]).max(0.0);
    let dy = (r[1] - p.y).max(p.y - r[3]).max(0.0);
    dx.hypot(dy)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn near_finds_every_overlapping_box() {
        let boxes: Vec<Rect> = (0..50)
            .map(|i| {
                let x = f64::from(i % 10) * 1.3;
                let y = f64::from(i / 10) * 0.7;
                [x, y, x + f64::from(i % 3) * 0.9, y + 0.2]
            })
            .collect();
        let index = Buckets::new(&boxes, [0.0, 0.0, 14.0, 4.0], 0.5);
        for q in [
            [1.0, 0.1, 2.0, 0.3],
            [-5.0, -5.0, 0.1, 0.1],
            [13.0, 3.0, 20.0, 9.0],
        ] {
            let found: std::collections::BTreeSet<u32> = index.near(q).collect();
            for (i, b) in boxes.iter().enumerate() {
                let overlaps = b[0] <= q[2] && q[0] <= b[2] && b[1] <= q[3] && q[1] <= b[3];
                if overlaps {
                    assert!(found.contains(&(i as u32)), "{q:?} misses {b:?}");
                }
            }
        }
    }
}
