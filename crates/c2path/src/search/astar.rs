//! A\* over the window lattice: the reusable search state [`Searcher`] and A\*'s move pruning.

use nalgebra::Point2;

use super::lattice::{Node, SearchLattice};
use super::path::LatticePath;
use super::queue::{BucketQueue, MinHeap};
use crate::error::{End, Error, Result};

/// Which search [`Searcher::search`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "lowercase"))]
#[non_exhaustive]
pub enum SearchAlgorithm {
    /// A\* over every window position (the paper's search).
    #[default]
    AStar,
    /// Jump Point Search.
    Jps,
}

impl SearchAlgorithm {
    /// Every algorithm.
    pub const ALL: [SearchAlgorithm; 2] = [SearchAlgorithm::AStar, SearchAlgorithm::Jps];

    /// The lowercase name used by the CLI and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            SearchAlgorithm::AStar => "astar",
            SearchAlgorithm::Jps => "jps",
        }
    }
}

/// Reusable search state for one lattice: one 16-byte record per window position (path cost
/// as exact move counts, the way back, generation stamp), reset in O(1) per query by a
/// generation counter, and open lists (A\*'s calendar queue, JPS's 4-ary heap) that keep their
/// allocations across queries.
///
/// Path costs are kept as the exact pair (straight moves, diagonal moves), so two paths of the
/// same real length always compare equal and ties are broken by the rule, not by rounding.
#[derive(Debug)]
pub struct Searcher<'a> {
    pub(super) lattice: &'a SearchLattice,
    pub(super) state: Vec<NodeState>,
    pub(super) generation: u32,
    /// The open list of JPS, whose f steps are unbounded.
    pub(super) heap: MinHeap,
    /// The open list of A\*.
    buckets: BucketQueue,
    /// Open nodes whose f equals the f being expanded: they are next anyway, so they skip the
    /// open list (a LIFO, so ties go depth-first).
    pub(super) ties: Vec<u32>,
}

/// Search state of one node. All zeros (stamp 0: no generation yet) is the initial state,
/// so the states are allocated zeroed and a big lattice's pages are only touched where the
/// search goes.
#[derive(Debug, Clone, Copy, Default, bytemuck::Zeroable)]
pub(super) struct NodeState {
    /// Straight and diagonal moves of the best path found so far.
    pub(super) straight: u32,
    pub(super) diagonal: u32,
    /// The way back. A\*: the index in [`MOVES`] of the move that reached the node
    /// ([`NO_MOVE`] at the start); JPS: the padded index of the previous jump point.
    pub(super) parent: u32,
    /// `2·generation` = open (the other fields are valid), `2·generation + 1` = closed.
    pub(super) stamp: u32,
}

/// The node A\* is expanding, and what relaxing one of its moves needs.
struct Expanded {
    g: (u32, u32),
    f: (u32, u32),
    open: u32,
    closed: u32,
    goal: (usize, usize),
}

impl Expanded {
    /// Relaxes the unit move `MOVES[link]` to `m` (at padded coordinates `xy`).
    #[inline(always)]
    fn relax(
        &self,
        state: &mut [NodeState],
        queue: &mut BucketQueue,
        ties: &mut Vec<u32>,
        m: usize,
        xy: (usize, usize),
        link: u32,
    ) {
        let diagonal = link >= 4;
        let st = state[m];
        let (a, b) = self.g;
        let (na, nb) = if diagonal { (a, b + 1) } else { (a + 1, b) };
        let ng = octile(na, nb);
        // Open or closed in this generation (`closed = open | 1`): a closed node's g is already
        // optimal, so the same test rejects it.
        if st.stamp | 1 == self.closed && ng >= octile(st.straight, st.diagonal) {
            return;
        }
        state[m] = NodeState {
            straight: na,
            diagonal: nb,
            parent: link,
            stamp: self.open,
        };
        let (ha, hb) = heuristic(xy.0, xy.1, self.goal);
        let nf = (na + ha, nb + hb);
        if nf == self.f {
            ties.push(m as u32);
        } else {
            queue.push(octile(nf.0, nf.1), m as u32);
        }
    }
}

/// The length `a + b√2` of `a` straight and `b` diagonal moves, in cells.
///
/// Exact comparisons: for move counts below 2²⁴ (the lattice bound) two different pairs differ
/// by more than 10⁻⁸ while the rounding error is below 10⁻⁸, and equal pairs give equal floats.
pub(super) fn octile(a: u32, b: u32) -> f64 {
    f64::from(a) + f64::from(b) * SQRT2
}

const SQRT2: f64 = std::f64::consts::SQRT_2;

/// The unit moves `(dx, dy)`, in the order A\* relaxes them (it decides which of equal-f
/// successors goes first): east, west, north, south, then the diagonals NE, NW, SE, SW.
pub(super) const MOVES: [(isize, isize); 8] = [
    (1, 0),
    (-1, 0),
    (0, 1),
    (0, -1),
    (1, 1),
    (-1, 1),
    (1, -1),
    (-1, -1),
];

/// The A\* link of the start node: it was reached by no move.
const NO_MOVE: u32 = 8;

/// Moves out of a node that cannot improve what its parent already offered, by the move
/// that reached it.
///
/// A node `n` reached from `p` has `g(n) = g(p) + c(p, n)`, and `p` was expanded before `n`.
/// A neighbour `m` of `n` that is also a neighbour of `p` (or `p` itself) got at most
/// `g(p) + c(p, m)` then, which is strictly less than `g(n) + c(n, m)` by the triangle
/// inequality of the octile metric (`1 < √2 + 1`, `1 < 1 + 1`, `√2 < 1 + 1`), provided the move
/// `p → m` was allowed: always for a straight one (its target is feasible), and for a diagonal
/// one iff both straight neighbours it passes are feasible. Skipping these relaxations
/// changes nothing but the work: they would all be rejected.
#[derive(Clone, Copy)]
struct Pruning {
    /// Moves to skip in any case (bit `d` for `MOVES[d]`).
    always: u8,
    /// Moves to skip if both cells (padded offsets from `n`) are feasible: the diagonal
    /// `p → m` passes them. Unused entries have bit 0 and offset 0 (`n`, feasible).
    diagonal: [(u8, isize, isize); 2],
}

impl Pruning {
    /// The moves to skip from padded node `n` (bit `d` for `MOVES[d]`).
    fn skip(&self, feasible: &[bool], n: usize) -> u8 {
        let mut skip = self.always;
        for (bit, oa, ob) in self.diagonal {
            let passable =
                feasible[n.wrapping_add_signed(oa)] & feasible[n.wrapping_add_signed(ob)];
            skip |= bit * u8::from(passable);
        }
        skip
    }
}

/// The pruning of every arrival move and of [`NO_MOVE`], for a padded row length `stride`.
fn pruning(stride: usize) -> [Pruning; 9] {
    let at = |(dx, dy): (isize, isize)| dy * stride as isize + dx;
    let mut out = [Pruning {
        always: 0,
        diagonal: [(0, 0, 0); 2],
    }; 9];
    for (d, &(dx, dy)) in MOVES.iter().enumerate() {
        let mut k = 0;
        for (e, &(ex, ey)) in MOVES.iter().enumerate() {
            // m − p, with n − p = (dx, dy) and m − n = (ex, ey).
            let (rx, ry) = (ex + dx, ey + dy);
            if rx.abs() > 1 || ry.abs() > 1 {
                continue;
            }
            if rx == 0 || ry == 0 {
                out[d].always |= 1 << e;
            } else {
                // The diagonal p → m passes p + (rx, 0) and p + (0, ry).
                out[d].diagonal[k] = (1 << e, at((rx - dx, -dy)), at((-dx, ry - dy)));
                k += 1;
            }
        }
    }
    out
}

/// The octile heuristic to `goal` from padded coordinates, as (straight, diagonal) moves.
pub(super) fn heuristic(x: usize, y: usize, goal: (usize, usize)) -> (u32, u32) {
    let (dx, dy) = (x.abs_diff(goal.0) as u32, y.abs_diff(goal.1) as u32);
    (dx.max(dy) - dx.min(dy), dx.min(dy))
}

/// A [`Searcher`]'s buffers without the lattice: what a lattice keeps between its searches
/// (see [`SearchLattice::find_path_with`](super::SearchLattice::find_path_with)).
pub(super) struct Scratch {
    state: Vec<NodeState>,
    generation: u32,
    heap: MinHeap,
    buckets: BucketQueue,
    ties: Vec<u32>,
}

impl std::fmt::Debug for Scratch {
    /// The sizes only (a lattice's `Debug` need not list a million node states).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scratch")
            .field("states", &self.state.len())
            .field("generation", &self.generation)
            .finish_non_exhaustive()
    }
}

impl<'a> Searcher<'a> {
    /// A searcher for `lattice` on the buffers of an earlier one: the same results as
    /// [`Searcher::new`] (each search starts a new generation and clears its open lists),
    /// without allocating and zeroing the state again. Buffers of another size are dropped.
    pub(super) fn with_scratch(lattice: &'a SearchLattice, scratch: Option<Scratch>) -> Self {
        match scratch {
            Some(s) if s.state.len() == lattice.feasible.len() => Searcher {
                lattice,
                state: s.state,
                generation: s.generation,
                heap: s.heap,
                buckets: s.buckets,
                ties: s.ties,
            },
            _ => Searcher::new(lattice),
        }
    }

    /// The buffers, for the next [`Searcher::with_scratch`].
    pub(super) fn into_scratch(self) -> Scratch {
        Scratch {
            state: self.state,
            generation: self.generation,
            heap: self.heap,
            buckets: self.buckets,
            ties: self.ties,
        }
    }

    /// Allocates the search state for `lattice` (16 bytes per window position, zeroed: on
    /// most systems the memory is only committed where a search goes).
    pub fn new(lattice: &'a SearchLattice) -> Self {
        Searcher {
            lattice,
            state: bytemuck::zeroed_vec(lattice.feasible.len()),
            generation: 0,
            heap: MinHeap::default(),
            buckets: BucketQueue::new(),
            ties: Vec::new(),
        }
    }

    /// [`Searcher::astar`] or [`Searcher::jps`], by `algorithm`.
    ///
    /// # Errors
    /// As [`Searcher::astar`].
    pub fn search(
        &mut self,
        algorithm: SearchAlgorithm,
        start: Node,
        goal: Node,
    ) -> Result<LatticePath> {
        match algorithm {
            SearchAlgorithm::AStar => self.astar(start, goal),
            SearchAlgorithm::Jps => self.jps(start, goal),
        }
    }

    /// An optimal 8-connected path from `start` to `goal` without corner cutting, by A\* with
    /// the octile heuristic (consistent, so the first expansion of the goal is optimal). Ties
    /// are broken deterministically, last in first out: the successors that have the f of
    /// the node just expanded go next, the last found first, and among the other open nodes
    /// of the lowest f the last pushed goes first (depth-first along a tie, so on open ground
    /// A\* walks straight to the goal and expands about as few nodes as ordering by larger g).
    ///
    /// # Errors
    /// [`Error::Blocked`] if `start` or `goal` is not a feasible window position;
    /// [`Error::NoPath`] if the goal is unreachable (the search stops after expanding every
    /// reachable position: it is bounded by the lattice size).
    ///
    /// # Performance
    /// O(V) for V expanded positions in practice: the open list is a calendar queue whose push
    /// and pop do not depend on its size. No allocation once the open list has grown.
    pub fn astar(&mut self, start: Node, goal: Node) -> Result<LatticePath> {
        let (s, t) = self.begin(start, goal)?;
        let lat = self.lattice;
        let stride = lat.nx + 2;
        let goal_xy = (t % stride, t / stride);
        let (open, closed) = (2 * self.generation, 2 * self.generation + 1);
        let free = &lat.feasible[..];
        let state = &mut self.state[..];
        let (heap, ties) = (&mut self.buckets, &mut self.ties);
        let (ha, hb) = heuristic(s % stride, s / stride, goal_xy);
        heap.clear(octile(ha, hb));
        heap.push(octile(ha, hb), s as u32);
        let mut expanded = 0usize;
        let prune = pruning(stride);
        state[s].parent = NO_MOVE;
        while let Some(n) = ties.pop().or_else(|| heap.pop()) {
            let n = n as usize;
            // With a consistent heuristic a stale entry always belongs to a closed node.
            if state[n].stamp == closed {
                continue;
            }
            state[n].stamp = closed;
            expanded += 1;
            if n == t {
                return Ok(self.path(s, t, expanded, false));
            }
            let NodeState {
                straight: a,
                diagonal: b,
                parent: link,
                ..
            } = state[n];
            let skip = prune[link as usize].skip(free, n);
            // u32 division: the padded lattice has fewer than 2³² nodes.
            let (x, y) = (
                (n as u32 % stride as u32) as usize,
                (n as u32 / stride as u32) as usize,
            );
            let (ha, hb) = heuristic(x, y, goal_xy);
            let f = (a + ha, b + hb);
            let (e, w, nth, sth) = (free[n + 1], free[n - 1], free[n + stride], free[n - stride]);
            let from = Expanded {
                g: (a, b),
                f,
                open,
                closed,
                goal: goal_xy,
            };
            let go = |d: u32| skip & (1 << d) == 0;
            if e && go(0) {
                from.relax(state, heap, ties, n + 1, (x + 1, y), 0);
            }
            if w && go(1) {
                from.relax(state, heap, ties, n - 1, (x - 1, y), 1);
            }
            if nth && go(2) {
                from.relax(state, heap, ties, n + stride, (x, y + 1), 2);
            }
            if sth && go(3) {
                from.relax(state, heap, ties, n - stride, (x, y - 1), 3);
            }
            if e && nth && go(4) && free[n + stride + 1] {
                from.relax(state, heap, ties, n + stride + 1, (x + 1, y + 1), 4);
            }
            if w && nth && go(5) && free[n + stride - 1] {
                from.relax(state, heap, ties, n + stride - 1, (x - 1, y + 1), 5);
            }
            if e && sth && go(6) && free[n - stride + 1] {
                from.relax(state, heap, ties, n - stride + 1, (x + 1, y - 1), 6);
            }
            if w && sth && go(7) && free[n - stride - 1] {
                from.relax(state, heap, ties, n - stride - 1, (x - 1, y - 1), 7);
            }
        }
        Err(Error::NoPath {
            expanded,
            finer: None,
        })
    }

    /// Checks the ends, starts a new generation and opens `start` (the caller puts it on its
    /// open list); returns the padded indices of start and goal.
    pub(super) fn begin(&mut self, start: Node, goal: Node) -> Result<(usize, usize)> {
        let lat = self.lattice;
        for (node, end) in [(start, End::Start), (goal, End::Goal)] {
            if !lat.is_feasible(node) {
                let p = if node[0] < lat.nx && node[1] < lat.ny {
                    lat.position(node)
                } else {
                    Point2::new(f64::NAN, f64::NAN)
                };
                return Err(Error::Blocked {
                    end,
                    x: p.x,
                    y: p.y,
                });
            }
        }
        if self.generation >= u32::MAX / 2 - 1 {
            for st in &mut self.state {
                st.stamp = 0;
            }
            self.generation = 0;
        }
        self.generation += 1;
        let (s, t) = (lat.index(start), lat.index(goal));
        self.state[s] = NodeState {
            straight: 0,
            diagonal: 0,
            parent: s as u32,
            stamp: 2 * self.generation,
        };
        self.ties.clear();
        Ok((s, t))
    }

    /// The path from `s` to `t` by the parent links; with `jumps`, each link is a straight or
    /// diagonal run that is expanded into unit moves.
    pub(super) fn path(&self, s: usize, t: usize, expanded: usize, jumps: bool) -> LatticePath {
        let lat = self.lattice;
        let stride = lat.nx + 2;
        let mut nodes = vec![lat.node(t)];
        let mut n = t;
        while n != s {
            let link = self.state[n].parent as usize;
            let p = if jumps {
                link
            } else {
                let (dx, dy) = MOVES[link];
                n.wrapping_add_signed(-(dy * stride as isize + dx))
            };
            if jumps {
                // Walk back from n to p one unit move at a time.
                let step = |a: usize, b: usize| a as isize - b as isize;
                let (dx, dy) = (
                    step(p % stride, n % stride).signum(),
                    step(p / stride, n / stride).signum(),
                );
                let delta = dy * stride as isize + dx;
                let mut m = n;
                while m != p {
                    m = m.wrapping_add_signed(delta);
                    nodes.push(lat.node(m));
                }
            } else {
                nodes.push(lat.node(p));
            }
            n = p;
        }
        nodes.reverse();
        let positions = nodes.iter().map(|&n| lat.position(n)).collect();
        let st = self.state[t];
        LatticePath {
            nodes,
            positions,
            cost: octile(st.straight, st.diagonal) * lat.cell_size(),
            expanded,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::lattice::tests::grid;
    use super::*;

    #[test]
    fn straight_and_diagonal_costs() {
        let g = grid(&[".....", ".....", ".....", ".....", "....."], 1.0);
        let lat = SearchLattice::point_robot(&g);
        let p = Searcher::new(&lat).astar([0, 0], [4, 2]).unwrap();
        assert!((p.cost - (2.0 + 2.0 * SQRT2)).abs() < 1e-12);
        assert_eq!(p.nodes.first(), Some(&[0, 0]));
        assert_eq!(p.nodes.last(), Some(&[4, 2]));
    }

    #[test]
    fn no_corner_cutting() {
        // Diagonal neighbours separated by two blocked orthogonal cells are not connected.
        let g = grid(&[".#", "#."], 1.0);
        let lat = SearchLattice::point_robot(&g);
        assert!(matches!(
            Searcher::new(&lat).astar([1, 0], [0, 1]),
            Err(Error::NoPath { .. })
        ));
        // One blocked orthogonal cell is enough to forbid the diagonal.
        let g = grid(&["..", "#."], 1.0);
        let lat = SearchLattice::point_robot(&g);
        let p = Searcher::new(&lat).astar([1, 0], [0, 1]).unwrap();
        assert!((p.cost - 2.0).abs() < 1e-12);
    }

    /// Every move A\* skips after an arrival could only have given a longer path than the
    /// parent's own move: checked on every 5 × 5 neighbourhood pattern of a random sample,
    /// with the move rules applied directly to the feasibility grid.
    #[test]
    fn pruned_moves_cannot_improve() {
        let mut rng = fastrand::Rng::with_seed(0x2545_f491_4f6c_dd1d);
        for _ in 0..3000 {
            let rows: Vec<String> = (0..5)
                .map(|_| {
                    (0..5)
                        .map(|_| if rng.u32(..4) == 0 { '#' } else { '.' })
                        .collect()
                })
                .collect();
            let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
            let lat = SearchLattice::point_robot(&grid(&refs, 1.0));
            let stride = lat.nx + 2;
            let free = |x: isize, y: isize| lat.free_at(x as usize, y as usize);
            let allowed = |(x, y): (isize, isize), (dx, dy): (isize, isize)| {
                free(x + dx, y + dy) && (dx == 0 || dy == 0 || (free(x + dx, y) && free(x, y + dy)))
            };
            let cost = |(dx, dy): (isize, isize)| if dx != 0 && dy != 0 { SQRT2 } else { 1.0 };
            let prune = pruning(stride);
            // n is the centre; every arrival whose parent move was allowed.
            let n = (3isize, 3isize);
            if !free(n.0, n.1) {
                continue;
            }
            let idx = (n.1 as usize) * stride + n.0 as usize;
            for (d, &dv) in MOVES.iter().enumerate() {
                let p = (n.0 - dv.0, n.1 - dv.1);
                if !free(p.0, p.1) || !allowed(p, dv) {
                    continue;
                }
                let skip = prune[d].skip(&lat.feasible, idx);
                for (e, &ev) in MOVES.iter().enumerate() {
                    if skip & (1 << e) == 0 || !allowed(n, ev) {
                        continue;
                    }
                    let m = (n.0 + ev.0, n.1 + ev.1);
                    let pm = (m.0 - p.0, m.1 - p.1);
                    let via_n = cost(dv) + cost(ev);
                    assert!(
                        pm == (0, 0) || (allowed(p, pm) && cost(pm) < via_n),
                        "{rows:?}: arrival {dv:?}, move {ev:?}"
                    );
                }
            }
        }
        // The start has no parent: nothing is skipped.
        assert_eq!(pruning(7)[NO_MOVE as usize].always, 0);
    }
}
