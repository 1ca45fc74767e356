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
    use super::*;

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
