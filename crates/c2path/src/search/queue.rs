//! The open lists: A\*'s calendar queue of f buckets and JPS's 4-ary heap.

/// The key of JPS's heap: smaller `f` first, then larger `g` (deeper nodes), then smaller
/// index.
pub(super) fn key(f: f64, g: f64, node: usize) -> u128 {
    // f, g ≥ 0, so their bit patterns order like the values.
    (u128::from(f.to_bits()) << 64)
        | (u128::from(!(g as f32).to_bits()) << 32)
        | (node as u128 & 0xffff_ffff)
}

/// A 4-ary min-heap of `u128` keys (shallower and more cache-friendly than a binary heap).
#[derive(Debug, Default)]
pub(super) struct MinHeap {
    v: Vec<u128>,
}

impl MinHeap {
    pub(super) fn clear(&mut self) {
        self.v.clear();
    }

    pub(super) fn push(&mut self, x: u128) {
        let mut i = self.v.len();
        self.v.push(x);
        while i > 0 {
            let p = (i - 1) / 4;
            if self.v[p] <= x {
                break;
            }
            self.v[i] = self.v[p];
            i = p;
        }
        self.v[i] = x;
    }

    pub(super) fn pop(&mut self) -> Option<u128> {
        let last = self.v.pop()?;
        let n = self.v.len();
        if n == 0 {
            return Some(last);
        }
        let top = self.v[0];
        let mut i = 0;
        loop {
            let c = 4 * i + 1;
            if c >= n {
                break;
            }
            let end = (c + 4).min(n);
            let mut m = c;
            for j in c + 1..end {
                if self.v[j] < self.v[m] {
                    m = j;
                }
            }
            if self.v[m] >= last {
                break;
            }
            self.v[i] = self.v[m];
            i = m;
        }
        self.v[i] = last;
        Some(top)
    }
}

/// Buckets per cell of f in [`BucketQueue`].
const BUCKETS_PER_CELL: f64 = 64.0;

/// Buckets in the ring of [`BucketQueue`]: more than the `2√2 · 64 + 1` that A\* can have in
/// use at once.
const BUCKETS: usize = 256;

/// The open list of A\*: a ring of buckets of f (a calendar queue) whose entries of equal f
/// form a stack (last in, first out).
///
/// A move changes f by at most `2√2` cells (its cost plus the change of the consistent
/// heuristic, each at most `√2`), and f never decreases along the search, so every open f lies
/// in `[f_min, f_min + 2√2]`: a ring of buckets `1/64` cell wide covering that window holds the
/// whole open list. A bucket holds the few distinct f values that fall in it, in increasing
/// order, each with the stack of its entries (linked through one pool, whose freed entries
/// are reused, so it holds no more entries than the open list). Popping takes the top of the
/// lowest f's stack: f in exact order, and among equal f the last pushed, which on open
/// ground is the deepest (it goes on along the tie, as ordering by larger g would). Push and
/// pop are O(1) apart from passing empty buckets, without the comparisons of a heap.
#[derive(Debug)]
pub(super) struct BucketQueue {
    ring: Vec<Vec<Group>>,
    /// Stack entries: (node, next entry of the same stack or of the free list).
    pool: Vec<(u32, u32)>,
    /// First free pool entry.
    free: u32,
    /// Absolute number (`⌊f · 64⌋`) of the lowest bucket that may be non-empty.
    low: usize,
    len: usize,
}

/// The entries of one exact f: the top of their stack in [`BucketQueue::pool`].
#[derive(Debug, Clone, Copy)]
struct Group {
    f: f64,
    top: u32,
}

/// The end of a stack or of the free list.
const NIL: u32 = u32::MAX;

impl BucketQueue {
    pub(super) fn new() -> Self {
        BucketQueue {
            ring: vec![Vec::new(); BUCKETS],
            pool: Vec::new(),
            free: NIL,
            low: 0,
            len: 0,
        }
    }

    fn bucket(f: f64) -> usize {
        // Through i64: 0 ≤ f < 2²⁶, and a signed conversion is one instruction where the
        // unsigned one is a branchy sequence.
        (f * BUCKETS_PER_CELL) as i64 as usize
    }

    pub(super) fn clear(&mut self, f: f64) {
        if self.len > 0 {
            self.ring.iter_mut().for_each(Vec::clear);
        }
        self.pool.clear();
        self.free = NIL;
        self.len = 0;
        self.low = Self::bucket(f);
    }

    /// Adds `node` with value `f ≥` the last popped f.
    pub(super) fn push(&mut self, f: f64, node: u32) {
        let b = Self::bucket(f);
        debug_assert!(
            b >= self.low && b < self.low + BUCKETS,
            "f outside the window"
        );
        let groups = &mut self.ring[b % BUCKETS];
        // Usually one group; equal f are equal floats (see `octile`).
        let i = groups.iter().position(|g| g.f >= f).unwrap_or(groups.len());
        let below = if i < groups.len() && groups[i].f == f {
            groups[i].top
        } else {
            groups.insert(i, Group { f, top: NIL });
            NIL
        };
        let e = if self.free == NIL {
            self.pool.push((node, below));
            (self.pool.len() - 1) as u32
        } else {
            let e = self.free;
            self.free = self.pool[e as usize].1;
            self.pool[e as usize] = (node, below);
            e
        };
        groups[i].top = e;
        self.len += 1;
    }

    pub(super) fn pop(&mut self) -> Option<u32> {
        if self.len == 0 {
            return None;
        }
        loop {
            let groups = &mut self.ring[self.low % BUCKETS];
            if let Some(g) = groups.first_mut() {
                let e = g.top;
                let (node, below) = self.pool[e as usize];
                if below == NIL {
                    groups.remove(0);
                } else {
                    g.top = below;
                }
                self.pool[e as usize].1 = self.free;
                self.free = e;
                self.len -= 1;
                return Some(node);
            }
            self.low += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;

    use proptest::prelude::*;

    use super::*;

    /// How far above the last popped f [`BucketQueue`] promises to take pushes, in cells: a
    /// move's cost plus the change of the consistent heuristic, each at most √2.
    const WINDOW: f64 = 2.0 * std::f64::consts::SQRT_2;

    /// The f that a clear starts from: 0 or an f of A\*'s lattice, up to about 10⁶ cells.
    fn start_f(x: u32, y: u32) -> f64 {
        if x.is_multiple_of(4) {
            0.0
        } else {
            f64::from(x % 1_000_000) + f64::from(y % 100) * std::f64::consts::SQRT_2
        }
    }

    /// An f in the window `[last, last + 2√2]`, by `kind`: the last popped f itself, an f
    /// still open (an exact tie), one of A\*'s steps, a bucket boundary, the float just below
    /// one, the top of the window, or anywhere in it.
    fn pick_f(kind: u8, x: u32, last: f64, open: &BinaryHeap<(Reverse<u64>, u32)>) -> f64 {
        let boundary = (last * BUCKETS_PER_CELL).ceil() / BUCKETS_PER_CELL;
        let steps = f64::from(x % 182) / BUCKETS_PER_CELL;
        let f = match kind {
            0 => last,
            1 => open
                .iter()
                .nth(x as usize % open.len().max(1))
                .map_or(last, |&(Reverse(bits), _)| f64::from_bits(bits)),
            2 => {
                let s = std::f64::consts::SQRT_2;
                last + [0.0, 1.0, s, 2.0, 1.0 + s, 2.0 * s][x as usize % 6]
            }
            3 => boundary + steps,
            4 => (boundary + steps).next_down(),
            5 => last + WINDOW,
            _ => last + WINDOW * f64::from(x) / f64::from(u32::MAX),
        };
        f.clamp(last, last + WINDOW)
    }

    /// Drives a [`BucketQueue`] and a `BinaryHeap` model through the same operations within
    /// the queue's contract: `(op, x, y)` pushes for `op < 127`, pops for `op < 253`, clears
    /// otherwise. The model's key (lower f, later push) is the documented order: f exactly,
    /// then last in first out. Node ids are the push numbers, so every pop checks both.
    fn drive(f0: f64, ops: &[(u8, u32, u32)]) -> std::result::Result<(), TestCaseError> {
        let mut queue = BucketQueue::new();
        let mut model: BinaryHeap<(Reverse<u64>, u32)> = BinaryHeap::new();
        let (mut last, mut pushes, mut peak) = (f0, 0u32, 0usize);
        queue.clear(f0);
        for &(op, x, y) in ops {
            if op < 127 {
                let f = pick_f(op % 8, x, last, &model);
                queue.push(f, pushes);
                model.push((Reverse(f.to_bits()), pushes));
                pushes += 1;
            } else if op < 253 {
                let want = model.pop();
                prop_assert_eq!(queue.pop(), want.map(|(_, node)| node));
                if let Some((Reverse(bits), _)) = want {
                    last = f64::from_bits(bits);
                }
            } else {
                last = start_f(x, y);
                queue.clear(last);
                model.clear();
                peak = 0;
            }
            peak = peak.max(model.len());
            prop_assert_eq!(queue.len, model.len());
            // Freed entries are reused: the pool is exactly as large as the largest open list
            // since the last clear.
            prop_assert_eq!(queue.pool.len(), peak);
        }
        let rest: Vec<u32> = std::iter::from_fn(|| queue.pop()).collect();
        let want: Vec<u32> = model.into_sorted_vec().iter().rev().map(|e| e.1).collect();
        prop_assert_eq!(rest, want);
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]
        #[test]
        fn bucket_queue_pops_like_a_heap_model(
            f0 in (any::<u32>(), any::<u32>()).prop_map(|(x, y)| start_f(x, y)),
            ops in proptest::collection::vec(any::<(u8, u32, u32)>(), 0..1500),
        ) {
            drive(f0, &ops)?;
        }
    }

    #[test]
    fn bucket_queue_orders_ties_and_near_values_across_the_wrap() {
        // Bucket 511 is the ring's last slot and bucket 512 (f = 8) its first again.
        let mut q = BucketQueue::new();
        q.clear(7.0);
        let edge = 8.0 - 1.0 / BUCKETS_PER_CELL;
        let pushes = [8.0, edge, 8.001, 8.0, edge.next_down(), edge, 8.0];
        for (node, f) in pushes.into_iter().enumerate() {
            q.push(f, node as u32);
        }
        assert_eq!(
            (
                BucketQueue::bucket(edge) % BUCKETS,
                BucketQueue::bucket(8.0) % BUCKETS
            ),
            (255, 0)
        );
        let order: Vec<u32> = std::iter::from_fn(|| q.pop()).collect();
        assert_eq!(order, [4, 5, 1, 6, 3, 0, 2]);
        assert!(q.ring.iter().all(Vec::is_empty));
        // The seven freed entries serve seven more pushes.
        for node in 0..7 {
            q.push(8.001 + f64::from(node) / 8.0, node);
        }
        assert_eq!(q.pool.len(), 7);
        assert_eq!(std::iter::from_fn(|| q.pop()).count(), 7);
        q.clear(0.0);
        assert_eq!((q.pool.len(), q.pop()), (0, None));
    }

    #[test]
    fn bucket_queue_slides_around_the_ring_on_four_entries() {
        // A sliding open list as on open ground: pop the lowest, push one 2.8 cells above it.
        let f0 = 1000.0 - 0.3;
        let f = |i: u32| f0 + f64::from(i) * 0.7;
        let mut q = BucketQueue::new();
        q.clear(f0);
        for node in 0..4 {
            q.push(f(node), node);
        }
        for node in 4..400 {
            assert_eq!(q.pop(), Some(node - 4));
            q.push(f(node), node);
        }
        let rest: Vec<u32> = std::iter::from_fn(|| q.pop()).collect();
        assert_eq!(rest, [396, 397, 398, 399]);
        // f rose by 279.3 cells: the ring of 4 cells went round 69 whole times, on the same
        // 4 pool entries.
        let turns = (q.low - BucketQueue::bucket(f0)) / BUCKETS;
        assert_eq!((turns, q.pool.len()), (69, 4));
        assert_eq!(q.pop(), None);
    }

    proptest::proptest! {
        #[test]
        fn min_heap_pops_in_key_order(
            ops in proptest::collection::vec(proptest::option::of(0u128..40), 0..200),
        ) {
            // Some(k) pushes k (few distinct keys: many ties), None pops; against std's heap.
            let mut heap = MinHeap::default();
            let mut oracle = std::collections::BinaryHeap::new();
            for op in ops {
                match op {
                    Some(k) => {
                        heap.push(k);
                        oracle.push(std::cmp::Reverse(k));
                    }
                    None => proptest::prop_assert_eq!(heap.pop(), oracle.pop().map(|r| r.0)),
                }
            }
            while let Some(std::cmp::Reverse(k)) = oracle.pop() {
                proptest::prop_assert_eq!(heap.pop(), Some(k));
            }
            proptest::prop_assert_eq!(heap.pop(), None);
            heap.clear();
            proptest::prop_assert_eq!(heap.pop(), None);
        }
    }
}
