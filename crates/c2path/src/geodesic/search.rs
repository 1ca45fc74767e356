//! A\* over the tangent graph, whose edges (the visible tangents) are made lazily.
//!
//! A search state is an arrival on a free arc: the arc, the turn the path makes around it
//! and the arrival angle. Leaving it, the path follows the arc in its turn's sense to a
//! departure angle and leaves along the tangent to the next arc (or to the goal). The tangents
//! leaving an arc with a turn do not depend on where the path arrived, so they are made (and
//! tested for visibility) once, when the first arrival there is expanded, and reused by later
//! ones. The heuristic is the straight-line distance to the goal (consistent), and with an
//! upper bound `U` (the best path to the goal found so far) only tangents that can lie on a
//! path shorter than `U` are made.

use std::cell::OnceCell;
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::f64::consts::{FRAC_PI_2, SQRT_2};

use nalgebra::{Point2, Vector2};

use super::arcs::CornerArc;
use super::index::{Buckets, Rect};
use super::sight::{DeepCells, Recent};
use super::tangent::{Disc, Tangent, Turn, tangent};
use super::{MapGraph, Work};
use crate::clearance::{Obstacles, TOUCH_TOLERANCE};
use crate::error::{Error, Result};
use crate::map::OccupancyGrid;

/// The tangent graph of one query: the free arcs of radius `r`, the start and the goal.
pub(crate) struct Graph<'a> {
    pub obstacles: &'a Obstacles,
    pub grid: &'a OccupancyGrid,
    /// The quick rejection of segments that meet a cell wholly inside the grown obstacles,
    /// made once the exact tests have cost about as much as making it.
    pub deep: OnceCell<&'a DeepCells>,
    pub arcs: &'a [CornerArc],
    pub buckets: &'a Buckets,
    /// Where `arcs` and `buckets` come from, with the exact tests between arcs made so far.
    pub map: &'a MapGraph,
    /// The circles' radius, and the radius segments are tested for.
    pub r: f64,
    /// Angular slack (rad) of the arcs' ends.
    pub tolerance: f64,
    pub start: Point2<f64>,
    pub goal: Point2<f64>,
}

/// What the search counted.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Counters {
    pub expanded: usize,
    pub candidates: usize,
    pub visibility_tests: usize,
    pub exact_tests: usize,
    pub walked: usize,
    pub edges: usize,
}

/// One arc on the shortest path: where the path arrives on it and where it leaves.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Step {
    pub arc: u32,
    pub turn: Turn,
    pub arrive: f64,
    pub depart: f64,
}

/// The work units of an exact visibility test (about 0.3 µs) and of a kept search state or
/// edge (about 50 bytes): so the budget bounds the memory too, to ~2 bytes per unit.
const HEAVY: usize = 32;

/// Node ids: the arcs are `0..n`; these two are the ends.
const START: u32 = u32::MAX - 1;
const GOAL: u32 = u32::MAX;

/// A tangent leaving an arc (or the start) with a turn.
#[derive(Debug, Clone, Copy)]
struct Edge {
    target: u32,
    turn: Turn,
    /// The departure angle on the source arc (relative), and the arrival angle on the target.
    depart: f64,
    arrive: f64,
    length: f64,
    /// Straight-line distance from the arrival point to the goal.
    h: f64,
}

#[derive(Debug, Clone, Copy)]
struct State {
    node: u32,
    turn: Turn,
    arrive: f64,
    g: f64,
    parent: u32,
    /// The departure angle on the parent's arc.
    depart: f64,
}

impl Graph<'_> {
    fn disc(&self, node: u32, turn: Turn) -> Disc {
        match node {
            START => Disc {
                centre: self.start,
                signed_radius: 0.0,
            },
            GOAL => Disc {
                centre: self.goal,
                signed_radius: 0.0,
            },
            k => Disc {
                centre: self.arcs[k as usize].centre,
                signed_radius: turn.sign() * self.r,
            },
        }
    }

    /// True iff the disk swept along `a`–`b` clears the obstacles (touching counts as clear).
    /// `tangent`, for a tangent between two arcs, is its [`tangent_key`]: its exact test is
    /// made once per [`MapGraph`] and remembered.
    ///
    /// Costs one unit per grid cell walked, and [`HEAVY`] for an exact test (whose edge may
    /// be kept), remembered or not.
    fn visible(
        &self,
        [a, b]: [Point2<f64>; 2],
        tangent: Option<[u32; 2]>,
        recent: &mut Recent,
        work: &mut Work,
        counters: &mut Counters,
    ) -> Result<bool> {
        counters.visibility_tests += 1;
        let cells = self.grid.width() * self.grid.height();
        if self.deep.get().is_none() && counters.exact_tests >= cells / 64 {
            work.spend(cells)?;
            let _ = self.deep.set(
                self.map
                    .deep
                    .get_or_init(|| DeepCells::new(self.grid, self.r - TOUCH_TOLERANCE)),
            );
        }
        if let Some(deep) = self.deep.get() {
            let mut walked = 0;
            let blocked = deep.blocks(a, b, recent, &mut walked);
            counters.walked += walked;
            work.spend(walked)?;
            if blocked {
                return Ok(false);
            }
        }
        counters.exact_tests += 1;
        work.spend(HEAVY)?;
        if let Some([from, to]) = tangent {
            if let Some(clear) = self.map.remembered(from, to) {
                return Ok(clear);
            }
            let clear = self.obstacles.segment_clear(a, b, self.r)?;
            self.map.remember(from, to, clear);
            return Ok(clear);
        }
        self.obstacles.segment_clear(a, b, self.r)
    }

    /// The tangent from (`from`, `turn`) to (`to`, `to_turn`) if it leaves and arrives on the
    /// free arcs.
    fn arc_tangent(&self, from: u32, turn: Turn, to: u32, to_turn: Turn) -> Option<Tangent> {
        let t = tangent(self.disc(from, turn), self.disc(to, to_turn))?;
        let on_arc = |node: u32, p: Point2<f64>| match node {
            START | GOAL => true,
            k => {
                let arc = &self.arcs[k as usize];
                arc.contains((p - arc.centre) / self.r, self.tolerance)
            }
        };
        (on_arc(from, t.from) && on_arc(to, t.to)).then_some(t)
    }

    /// The relative angle of point `p` on the arc of `node` (0 at a point).
    fn angle(&self, node: u32, p: Point2<f64>) -> f64 {
        match node {
            START | GOAL => 0.0,
            k => {
                let arc = &self.arcs[k as usize];
                arc.angle_of((p - arc.centre) / self.r)
            }
        }
    }

    /// The tangents leaving `source` with `turn` that can lie on a path shorter than `upper`,
    /// given that the path reaches the source at cost ≥ `g_low`; each tested for visibility.
    fn edges(
        &self,
        source: u32,
        turn: Turn,
        g_low: f64,
        upper: f64,
        work: &mut Work,
        counters: &mut Counters,
    ) -> Result<Vec<Edge>> {
        let mut edges = Vec::new();
        let mut recent = Recent::default();
        let centre = self.disc(source, turn).centre;
        let r = self.r;
        // to the goal
        if let Some(t) = self.arc_tangent(source, turn, GOAL, Turn::Left) {
            counters.candidates += 1;
            if g_low + t.length < upper
                && self.visible([t.from, t.to], None, &mut recent, work, counters)?
            {
                edges.push(Edge {
                    target: GOAL,
                    turn: Turn::Left,
                    depart: self.angle(source, t.from),
                    arrive: 0.0,
                    length: t.length,
                    h: 0.0,
                });
            }
        }
        // the region of useful arc centres: |centre − c| + |c − goal| ≤ budget + 3r
        let budget = upper - g_low + 3.0 * r;
        let region: Rect = if budget.is_finite() {
            let mid = nalgebra::center(&centre, &self.goal);
            let half = 0.5 * budget;
            [mid.x - half, mid.y - half, mid.x + half, mid.y + half]
        } else {
            [
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::INFINITY,
            ]
        };
        // the directions the path can leave in: the arc's tangent directions
        let cones = match source {
            START => None,
            k => {
                let arc = &self.arcs[k as usize];
                let mid = arc.absolute(0.5 * (arc.lo + arc.hi)) + turn.sign() * FRAC_PI_2;
                let half = 0.5 * (arc.hi - arc.lo) + 2.0 * self.tolerance;
                Some(Cones::new(arc.centre, mid, half, r))
            }
        };
        let source_arc = self.arcs.get(source as usize);
        let [bx0, by0, bx1, by1] = self.buckets.range(region);
        for by in by0..=by1 {
            for bx in bx0..=bx1 {
                let items = self.buckets.bucket(bx, by);
                if items.is_empty() {
                    continue;
                }
                let (outer, inner) = match &cones {
                    Some(c) => c.meet(self.buckets.bucket_box(bx, by)),
                    None => (true, true),
                };
                if !outer && !inner {
                    continue;
                }
                work.spend(items.len())?;
                for &m in items {
                    if m == source {
                        continue;
                    }
                    let cm = self.arcs[m as usize].centre;
                    if upper.is_finite() {
                        let reach = (cm - centre).norm() + (cm - self.goal).norm();
                        if g_low + reach - 3.0 * r >= upper {
                            continue;
                        }
                    }
                    for to_turn in Turn::BOTH {
                        let same = to_turn == turn;
                        if !(if same { outer } else { inner }) {
                            continue;
                        }
                        if let Some(c) = &cones
                            && !c.admits(cm - centre, same)
                        {
                            continue;
                        }
                        if let Some(arc) = source_arc {
                            let target = &self.arcs[m as usize];
                            if !arc.faces(target, to_turn != turn, 4.0 * self.tolerance) {
                                continue;
                            }
                        }
                        counters.candidates += 1;
                        let Some(t) = self.arc_tangent(source, turn, m, to_turn) else {
                            continue;
                        };
                        let h = (t.to - self.goal).norm();
                        if g_low + t.length + h >= upper {
                            continue;
                        }
                        let key = (source != START).then(|| tangent_key(source, turn, m, to_turn));
                        if self.visible([t.from, t.to], key, &mut recent, work, counters)? {
                            edges.push(Edge {
                                target: m,
                                turn: to_turn,
                                depart: self.angle(source, t.from),
                                arrive: self.angle(m, t.to),
                                length: t.length,
                                h,
                            });
                        }
                    }
                }
            }
        }
        counters.edges += edges.len();
        Ok(edges)
    }

    /// The shortest path from the start to the goal shorter than `upper` (∞: any): its length
    /// (the sum of the closed-form tangent lengths and arc lengths) and the arcs it wraps, in
    /// order (none for the straight segment). A finite `upper` (the length of a path known to
    /// be feasible) prunes from the first expansion on what the search would otherwise only
    /// prune once it has reached the goal.
    ///
    /// # Errors
    /// [`Error::NoPath`] if no path to the goal is shorter than `upper`; the budget's error if
    /// `work` runs out.
    pub(crate) fn shortest(
        &self,
        upper: f64,
        work: &mut Work,
        counters: &mut Counters,
    ) -> Result<(f64, Vec<Step>)> {
        let mut recent = Recent::default();
        if self.visible([self.start, self.goal], None, &mut recent, work, counters)? {
            return Ok(((self.goal - self.start).norm(), Vec::new()));
        }
        let n = self.arcs.len();
        let r = self.r;
        let tol = self.tolerance;
        let mut lists: Vec<Option<Vec<Edge>>> = vec![None; 2 * n];
        // the arrivals expanded on each (arc, turn): (angle, cost)
        let mut expanded: Vec<Vec<(f64, f64)>> = vec![Vec::new(); 2 * n];
        let mut states: Vec<State> = Vec::new();
        let mut heap = BinaryHeap::new();
        let mut upper = upper;
        let mut best: Option<u32> = None;
        // (angle a, cost g) at (arc, turn) is dominated by an expanded arrival no later along
        // the arc that can follow it to a at no greater cost (exactly: every departure a can
        // take, the other can)
        let dominated = |list: &[(f64, f64)], turn: Turn, a: f64, g: f64| {
            list.iter().any(|&(a0, g0)| {
                let sweep = turn.sign() * (a - a0);
                sweep >= 0.0 && g0 + r * sweep <= g
            })
        };
        let start = State {
            node: START,
            turn: Turn::Left,
            arrive: 0.0,
            g: 0.0,
            parent: u32::MAX,
            depart: 0.0,
        };
        states.push(start);
        heap.push(Reverse((heap_key((self.start - self.goal).norm()), 0u32)));
        let mut start_edges = None;
        while let Some(Reverse((bits, id))) = heap.pop() {
            let f = f64::from_bits(bits);
            if f >= upper {
                break;
            }
            let state = states[id as usize];
            let edges: &[Edge] = if state.node == START {
                start_edges.get_or_insert(self.edges(
                    START,
                    Turn::Left,
                    0.0,
                    upper,
                    work,
                    counters,
                )?)
            } else {
                let key = 2 * state.node as usize + state.turn.index();
                if dominated(&expanded[key], state.turn, state.arrive, state.g) {
                    continue;
                }
                expanded[key].push((state.arrive, state.g));
                if lists[key].is_none() {
                    // every later arrival here costs ≥ g − √2 r (consistent heuristic, and
                    // arrival points on one quarter circle are at most √2 r apart)
                    let g_low = (state.g - SQRT_2 * r).max(0.0);
                    lists[key] =
                        Some(self.edges(state.node, state.turn, g_low, upper, work, counters)?);
                }
                lists[key].as_deref().unwrap_or_default()
            };
            counters.expanded += 1;
            let sign = state.turn.sign();
            for e in edges {
                let sweep = if state.node == START {
                    0.0
                } else {
                    let s = sign * (e.depart - state.arrive);
                    if s < -tol {
                        continue;
                    }
                    s.max(0.0)
                };
                let g = state.g + r * sweep + e.length;
                if g + e.h >= upper {
                    continue;
                }
                let next = State {
                    node: e.target,
                    turn: e.turn,
                    arrive: e.arrive,
                    g,
                    parent: id,
                    depart: e.depart,
                };
                if e.target == GOAL {
                    upper = g;
                    best = Some(states.len() as u32);
                    states.push(next);
                    continue;
                }
                let key = 2 * e.target as usize + e.turn.index();
                if dominated(&expanded[key], e.turn, e.arrive, g) {
                    continue;
                }
                work.spend(HEAVY)?;
                heap.push(Reverse((heap_key(g + e.h), states.len() as u32)));
                states.push(next);
            }
        }
        let Some(mut id) = best else {
            return Err(Error::NoPath {
                expanded: counters.expanded,
                finer: None,
            });
        };
        // walk back: each state knows where the path left its parent's arc
        let mut steps = Vec::new();
        let mut depart_here = 0.0;
        loop {
            let s = states[id as usize];
            if s.node != GOAL && s.node != START {
                steps.push(Step {
                    arc: s.node,
                    turn: s.turn,
                    arrive: s.arrive,
                    depart: depart_here,
                });
            }
            if s.node == START {
                break;
            }
            depart_here = s.depart;
            id = s.parent;
        }
        steps.reverse();
        Ok((upper, steps))
    }
}

/// The tangent from arc `from` turning `turn` to arc `to` turning `to_turn`, as the nodes
/// `2 · arc + turn` it joins: it is one segment of the map, whatever the query. (Arc indices
/// are below 2³¹: an arc takes over 80 bytes.)
fn tangent_key(from: u32, turn: Turn, to: u32, to_turn: Turn) -> [u32; 2] {
    let node = |k: u32, t: Turn| 2 * k + t.index() as u32;
    [node(from, turn), node(to, to_turn)]
}

/// The heap key of a cost: non-negative floats order as their bits.
fn heap_key(f: f64) -> u64 {
    f.max(0.0).to_bits()
}

/// The directions within `half` (< π/2) of a middle direction, from an apex: a convex wedge.
#[derive(Debug, Clone, Copy)]
struct Wedge {
    apex: Point2<f64>,
    /// The clockwise and the counter-clockwise boundary's unit vectors.
    lo: Vector2<f64>,
    hi: Vector2<f64>,
}

impl Wedge {
    /// The wedge of the directions within `half` of angle `mid` (rad) at `apex`; `None` (every
    /// direction) if `half` ≥ π/2.
    fn new(apex: Point2<f64>, mid: f64, half: f64) -> Option<Wedge> {
        let unit = |a: f64| Vector2::new(a.cos(), a.sin());
        (half < FRAC_PI_2).then(|| Wedge {
            apex,
            lo: unit(mid - half),
            hi: unit(mid + half),
        })
    }

    /// True if the direction of `v` lies in the wedge.
    fn contains(&self, v: Vector2<f64>) -> bool {
        self.lo.perp(&v) >= 0.0 && v.perp(&self.hi) >= 0.0
    }

    /// True if box `b` meets the wedge: no separating axis among the wedge's two boundary
    /// normals and the box's two (the separating axis theorem for convex polygons).
    fn meets(&self, b: Rect) -> bool {
        let big = |v: f64| v.clamp(-1e300, 1e300);
        let (x0, y0) = (big(b[0]) - self.apex.x, big(b[1]) - self.apex.y);
        let (x1, y1) = (big(b[2]) - self.apex.x, big(b[3]) - self.apex.y);
        let corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
        let cross = |u: Vector2<f64>, (x, y): (f64, f64)| u.x * y - u.y * x;
        if corners.iter().all(|&p| cross(self.lo, p) < 0.0)
            || corners.iter().all(|&p| cross(self.hi, p) > 0.0)
        {
            return false;
        }
        // the wedge's extent along x and y: one-sided where both boundaries point one way
        let (lo, hi) = (self.lo, self.hi);
        let apart_x =
            (lo.x >= 0.0 && hi.x >= 0.0 && x1 < 0.0) || (lo.x <= 0.0 && hi.x <= 0.0 && x0 > 0.0);
        let apart_y =
            (lo.y >= 0.0 && hi.y >= 0.0 && y1 < 0.0) || (lo.y <= 0.0 && hi.y <= 0.0 && y0 > 0.0);
        !(apart_x || apart_y)
    }
}

/// The wedges of one arc's tangent directions (`mid` ± `half`, rad) at its centre `c`: the
/// outer tangents' targets lie in it exactly; an inner tangent's target at distance D lies
/// within asin(2r/D) more, so three wider wedges serve targets beyond 16r, 8r and 4r (nearer
/// ones are all kept).
#[derive(Debug, Clone, Copy)]
struct Cones {
    apex: Point2<f64>,
    outer: Option<Wedge>,
    inner: [(f64, Option<Wedge>); 3],
}

impl Cones {
    fn new(c: Point2<f64>, mid: f64, half: f64, r: f64) -> Cones {
        let band = |k: f64| (k * r, Wedge::new(c, mid, half + (2.0 / k).asin()));
        Cones {
            apex: c,
            outer: Wedge::new(c, mid, half),
            inner: [band(16.0), band(8.0), band(4.0)],
        }
    }

    /// Whether a target centre at `v` from the apex may be reached by an outer (`outer`) or
    /// an inner tangent.
    fn admits(&self, v: Vector2<f64>, outer: bool) -> bool {
        if outer {
            return self.outer.is_none_or(|w| w.contains(v));
        }
        let d2 = v.norm_squared();
        match self.inner.iter().find(|(d, _)| d2 >= d * d) {
            Some((_, wedge)) => wedge.is_none_or(|w| w.contains(v)),
            None => true,
        }
    }

    /// Whether box `b` may hold targets of outer and of inner tangents.
    fn meet(&self, b: Rect) -> (bool, bool) {
        let outer = self.outer.is_none_or(|w| w.meets(b));
        let dmin = super::index::rect_distance(self.apex, &b);
        let inner = match self.inner.iter().find(|(d, _)| dmin >= *d) {
            Some((_, wedge)) => wedge.is_none_or(|w| w.meets(b)),
            None => true,
        };
        (outer, inner)
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::uniform;
    use super::*;

    /// A wedge meets every box that holds one of its points (sampled on a 24 × 24 grid), and
    /// no box clearly outside it (a box of side ≤ 1 seen from more than 2 away spans less than
    /// ±0.36 rad around its centre's direction).
    #[test]
    fn wedge_meets_the_boxes_it_overlaps() {
        let mut next = uniform(0x5851_F42D_4C95_7F2D);
        for _ in 0..3000 {
            let apex = Point2::new(next() * 4.0 - 2.0, next() * 4.0 - 2.0);
            let (mid, half) = (next() * 7.0 - 3.5, next() * 1.5);
            let w = Wedge::new(apex, mid, half).unwrap();
            let (x, y, sx, sy) = (next() * 6.0 - 3.0, next() * 6.0 - 3.0, next(), next());
            let b = [x, y, x + sx, y + sy];
            let inside = |n: usize| {
                (0..=n).any(|i| {
                    (0..=n).any(|j| {
                        let p = Point2::new(
                            b[0] + sx * i as f64 / n as f64,
                            b[1] + sy * j as f64 / n as f64,
                        );
                        let v = p - apex;
                        let a = v.y.atan2(v.x) - mid;
                        let a = (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
                            - std::f64::consts::PI;
                        a.abs() <= half || v.norm() == 0.0
                    })
                })
            };
            if inside(24) {
                assert!(w.meets(b), "{apex:?} {mid} {half} {b:?}");
            } else {
                let centre = Point2::new(x + 0.5 * sx, y + 0.5 * sy);
                let v = centre - apex;
                let a = v.y.atan2(v.x) - mid;
                let a = (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
                    - std::f64::consts::PI;
                if a.abs() > half + 0.4 && v.norm() > 2.0 {
                    assert!(!w.meets(b), "{apex:?} {mid} {half} {b:?}");
                }
            }
        }
        // a border bucket reaching to infinity
        let w = Wedge::new(Point2::origin(), 0.0, 0.1).unwrap();
        assert!(w.meets([5.0, f64::NEG_INFINITY, f64::INFINITY, -0.1]));
        assert!(!w.meets([f64::NEG_INFINITY, f64::NEG_INFINITY, -1.0, f64::INFINITY]));
    }
}
