//! Jump Point Search over the window lattice: its successor rules and block-based jumps.

use super::astar::{MOVES, NodeState, Searcher, heuristic, octile};
use super::lattice::{Node, SearchLattice};
use super::path::LatticePath;
use super::queue::key;
use crate::error::{Error, Result};

impl Searcher<'_> {
    /// An optimal path like [`Searcher::astar`]'s (the same cost; possibly a different one of
    /// the equally short paths), by Jump Point Search (Harabor & Grastien, "Online Graph Pruning
    /// for Pathfinding on Grid Maps", AAAI 2011), with the pruning rules of the no-corner-cutting
    /// move model (Harabor & Grastien, "Improving Jump Point Search", ICAPS 2014).
    ///
    /// The feasible-window lattice with the no-corner-cutting rule is an ordinary 8-connected
    /// uniform-cost grid, so JPS applies unchanged: among the many symmetric optimal paths it
    /// only follows diagonal-first ones, and it skips along straight and diagonal lines to the
    /// next *jump point* (a position with a forced neighbour, or the goal) without putting the
    /// positions in between on the open list. Straight jumps scan 64 positions per step on bit
    /// rows (the block-based scan of the 2014 paper).
    ///
    /// The returned [`LatticePath::nodes`] is still the full chain of unit moves (the jumps
    /// expanded), so its waypoints are one window step apart as with A\*;
    /// [`LatticePath::expanded`] counts expanded jump points.
    ///
    /// # Errors
    /// As [`Searcher::astar`].
    pub fn jps(&mut self, start: Node, goal: Node) -> Result<LatticePath> {
        let (s, t) = self.begin(start, goal)?;
        let lat = self.lattice;
        let stride = lat.nx + 2;
        let goal_xy = (t % stride, t / stride);
        let (open, closed) = (2 * self.generation, 2 * self.generation + 1);
        let (ha, hb) = heuristic(s % stride, s / stride, goal_xy);
        self.heap.clear();
        self.heap.push(key(octile(ha, hb), 0.0, s));
        let mut expanded = 0usize;
        while let Some(n) = self
            .ties
            .pop()
            .or_else(|| self.heap.pop().map(|k| k as u32))
        {
            let n = n as usize;
            if self.state[n].stamp == closed {
                continue;
            }
            self.state[n].stamp = closed;
            expanded += 1;
            if n == t {
                return Ok(self.path(s, t, expanded, true));
            }
            let NodeState {
                straight: a,
                diagonal: b,
                parent,
                ..
            } = self.state[n];
            let (x, y) = (n % stride, n / stride);
            let (ha, hb) = heuristic(x, y, goal_xy);
            let f = (a + ha, b + hb);
            let p = parent as usize;
            let (px, py) = (p % stride, p / stride);
            let dir = (sign(x, px), sign(y, py));
            for d in lat.successor_directions(x, y, dir) {
                let Some((mx, my)) = lat.jump(x, y, d, goal_xy) else {
                    continue;
                };
                let m = my * stride + mx;
                let st = self.state[m];
                if st.stamp == closed {
                    continue;
                }
                let len = mx.abs_diff(x).max(my.abs_diff(y)) as u32;
                let (na, nb) = if d.0 != 0 && d.1 != 0 {
                    (a, b + len)
                } else {
                    (a + len, b)
                };
                let ng = octile(na, nb);
                if st.stamp == open && ng >= octile(st.straight, st.diagonal) {
                    continue;
                }
                self.state[m] = NodeState {
                    straight: na,
                    diagonal: nb,
                    parent: n as u32,
                    stamp: open,
                };
                let (ha, hb) = heuristic(mx, my, goal_xy);
                let nf = (na + ha, nb + hb);
                if nf == f {
                    self.ties.push(m as u32);
                } else {
                    self.heap.push(key(octile(nf.0, nf.1), ng, m));
                }
            }
        }
        Err(Error::NoPath {
            expanded,
            finer: None,
        })
    }
}

/// The sign of `a − b`: −1, 0 or 1.
fn sign(a: usize, b: usize) -> isize {
    (a as isize - b as isize).signum()
}

/// Up to 8 directions (a small inline list: no allocation per expansion).
struct Directions {
    dirs: [(isize, isize); 8],
    len: usize,
}

impl Directions {
    fn push(&mut self, d: (isize, isize)) {
        self.dirs[self.len] = d;
        self.len += 1;
    }
}

impl IntoIterator for Directions {
    type Item = (isize, isize);
    type IntoIter = std::iter::Take<std::array::IntoIter<(isize, isize), 8>>;

    fn into_iter(self) -> Self::IntoIter {
        self.dirs.into_iter().take(self.len)
    }
}

impl SearchLattice {
    /// The JPS successor directions of the position `(x, y)` (padded) reached in direction
    /// `dir` (`(0, 0)` for the start: every direction). No corner cutting means a diagonal
    /// arrival has no forced neighbours: its successors are its two straight components and
    /// itself. A straight arrival, say east, has the natural successor east, and north and
    /// north-east become forced when the cell behind-above is blocked and the one above is
    /// free (likewise below).
    fn successor_directions(&self, x: usize, y: usize, dir: (isize, isize)) -> Directions {
        let mut out = Directions {
            dirs: [(0, 0); 8],
            len: 0,
        };
        let at = |dx: isize, dy: isize| {
            self.free_at(x.wrapping_add_signed(dx), y.wrapping_add_signed(dy))
        };
        match dir {
            (0, 0) => {
                out.dirs = MOVES; // all 8 at the start of a jump search
                out.len = 8;
            }
            (dx, 0) => {
                out.push((dx, 0));
                for s in [1, -1] {
                    if at(0, s) && !at(-dx, s) {
                        out.push((0, s));
                        out.push((dx, s));
                    }
                }
            }
            (0, dy) => {
                out.push((0, dy));
                for s in [1, -1] {
                    if at(s, 0) && !at(s, -dy) {
                        out.push((s, 0));
                        out.push((s, dy));
                    }
                }
            }
            (dx, dy) => {
                out.push((dx, 0));
                out.push((0, dy));
                out.push((dx, dy));
            }
        }
        out
    }

    /// Jumps from `(x, y)` (padded) in direction `d` to the next jump point: the goal, a
    /// position with a forced neighbour, or (for a diagonal run) a position from which a
    /// straight run finds one. `None` if the run hits an obstacle first.
    fn jump(
        &self,
        x: usize,
        y: usize,
        d: (isize, isize),
        goal: (usize, usize),
    ) -> Option<(usize, usize)> {
        match d {
            (0, 0) => None,
            (dx, 0) => self.jump_straight(x, y, dx, 0, goal),
            (0, dy) => self.jump_straight(x, y, 0, dy, goal),
            (dx, dy) => {
                let (mut x, mut y) = (x, y);
                loop {
                    let (nx, ny) = (x.wrapping_add_signed(dx), y.wrapping_add_signed(dy));
                    // No corner cutting: both straight neighbours must be feasible too.
                    if !(self.free_at(nx, y) && self.free_at(x, ny) && self.free_at(nx, ny)) {
                        return None;
                    }
                    (x, y) = (nx, ny);
                    if (x, y) == goal
                        || self.jump_straight(x, y, dx, 0, goal).is_some()
                        || self.jump_straight(x, y, 0, dy, goal).is_some()
                    {
                        return Some((x, y));
                    }
                }
            }
        }
    }

    /// A straight jump by bit scans: along a row for `dy = 0`, along a column for `dx = 0`.
    fn jump_straight(
        &self,
        x: usize,
        y: usize,
        dx: isize,
        dy: isize,
        goal: (usize, usize),
    ) -> Option<(usize, usize)> {
        if dy == 0 {
            let on_line = (goal.1 == y).then_some(goal.0);
            self.rows
                .scan(y, x, dx > 0, on_line)
                .map(|x_jump| (x_jump, y))
        } else {
            let on_line = (goal.0 == x).then_some(goal.1);
            self.cols
                .scan(x, y, dy > 0, on_line)
                .map(|y_jump| (x, y_jump))
        }
    }
}

/// Lines of bits, 1 = infeasible, for the block-based straight jumps of JPS: `lines × len`
/// positions (padded lattice rows, or columns), each line in whole 64-bit words whose bits past
/// `len` are set, so every scan meets a set bit.
#[derive(Debug, Clone)]
pub(super) struct BitLines {
    words: usize,
    bits: Vec<u64>,
}

impl BitLines {
    pub(super) fn new(lines: usize, len: usize, free: impl Fn(usize, usize) -> bool) -> Self {
        let words = len.div_ceil(64);
        let mut bits = vec![!0u64; lines * words];
        for line in 0..lines {
            for pos in 0..len {
                if free(line, pos) {
                    bits[line * words + pos / 64] &= !(1 << (pos % 64));
                }
            }
        }
        BitLines { words, bits }
    }

    /// The next jump point from `pos` along `line` (forward: increasing positions), or `None`
    /// if the run meets an infeasible position first. A position `p` is a jump point if a
    /// neighbouring line is feasible at `p` but not at the position before `p` (a forced
    /// neighbour), or if it is `goal`. The padded border keeps `line ± 1` in range and
    /// guarantees an infeasible position at both ends.
    fn scan(&self, line: usize, pos: usize, forward: bool, goal: Option<usize>) -> Option<usize> {
        let w = self.words;
        let row = |l: usize| &self.bits[l * w..(l + 1) * w];
        let (cur, above, below) = (row(line), row(line + 1), row(line - 1));
        let hit = if forward {
            // bit p of `prev(v)` is bit p − 1 of v (a set bit shifted in before position 0).
            let prev = |v: &[u64], k: usize| (v[k] << 1) | if k > 0 { v[k - 1] >> 63 } else { 1 };
            let start = pos + 1;
            let mut k = start / 64;
            let mut mask = !0u64 << (start % 64);
            loop {
                let forced = (!above[k] & prev(above, k)) | (!below[k] & prev(below, k));
                let events = (cur[k] | forced) & mask;
                if events != 0 {
                    let p = k * 64 + events.trailing_zeros() as usize;
                    break (p, cur[k] >> (p % 64) & 1 == 1);
                }
                k += 1;
                mask = !0;
            }
        } else {
            // bit p of `next(v)` is bit p + 1 of v.
            let next = |v: &[u64], k: usize| {
                (v[k] >> 1) | if k + 1 < w { v[k + 1] << 63 } else { 1 << 63 }
            };
            let mut k = pos / 64;
            let mut mask = (1u64 << (pos % 64)) - 1;
            loop {
                let forced = (!above[k] & next(above, k)) | (!below[k] & next(below, k));
                let events = (cur[k] | forced) & mask;
                if events != 0 {
                    let p = k * 64 + 63 - events.leading_zeros() as usize;
                    break (p, cur[k] >> (p % 64) & 1 == 1);
                }
                // Position 0 is the infeasible border, so k never passes 0.
                k -= 1;
                mask = !0;
            }
        };
        let (p, blocked) = hit;
        // The goal lies on the line, strictly between pos and the first event.
        if let Some(g) = goal
            && (if forward {
                g > pos && g < p
            } else {
                g < pos && g > p
            })
        {
            return Some(g);
        }
        (!blocked).then_some(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The jump point [`BitLines::scan`] should find, by walking one position at a time.
    fn walk(
        free: &[Vec<bool>],
        line: usize,
        pos: usize,
        forward: bool,
        goal: Option<usize>,
    ) -> Option<usize> {
        let ahead = |p: usize| if forward { p + 1 } else { p - 1 };
        let behind = |p: usize| if forward { p - 1 } else { p + 1 };
        let mut p = ahead(pos);
        loop {
            if !free[line][p] {
                return None;
            }
            let forced = |l: usize| free[l][p] && !free[l][behind(p)];
            if goal == Some(p) || forced(line - 1) || forced(line + 1) {
                return Some(p);
            }
            p = ahead(p);
        }
    }

    /// Bit scans across word boundaries agree with the plain walk: random lines of 3 to 200
    /// positions with an infeasible border, from every feasible position, both ways, with
    /// and without a goal on the line.
    #[test]
    fn scan_finds_the_jump_points_of_a_plain_walk() {
        let mut rng = fastrand::Rng::with_seed(0x9e37_79b9_7f4a_7c15);
        let mut next = move || rng.u64(..);
        for _ in 0..300 {
            let (lines, len) = (5, 3 + (next() % 198) as usize);
            // One position in 2^k blocked, k = 1..=8: from short runs to runs past a word.
            let sparse = 1 + next() % 8;
            let free: Vec<Vec<bool>> = (0..lines)
                .map(|l| {
                    (0..len)
                        .map(|p| {
                            let inside = l > 0 && l < lines - 1 && p > 0 && p < len - 1;
                            inside && next() % (1 << sparse) != 0
                        })
                        .collect()
                })
                .collect();
            let bits = BitLines::new(lines, len, |l, p| free[l][p]);
            for line in 1..lines - 1 {
                let goal = (next() % len as u64) as usize;
                for pos in (1..len - 1).filter(|&p| free[line][p]) {
                    for forward in [true, false] {
                        for goal in [None, Some(goal)] {
                            assert_eq!(
                                bits.scan(line, pos, forward, goal),
                                walk(&free, line, pos, forward, goal),
                                "{free:?}: line {line}, pos {pos}, forward {forward}, goal {goal:?}"
                            );
                        }
                    }
                }
            }
        }
    }
}
