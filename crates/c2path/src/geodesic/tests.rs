//! The geodesic against closed forms, its errors, and its invariants.

use super::*;

/// A fixed stream of uniform numbers in [0, 1) (xorshift64), for the randomised tests of
/// every file of the module.
pub(super) fn uniform(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Rotates `v` by `a` (rad).
fn rotate(v: Vector2<f64>, a: f64) -> Vector2<f64> {
    let (s, c) = a.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// A `w × h` free map of `res` m per cell with the cells `[x0, x1) × [y0, y1)` blocked.
fn map(w: usize, h: usize, res: f64, blocks: &[[usize; 4]]) -> Planner {
    Planner::new(OccupancyGrid::with_blocks(w, h, res, blocks))
}

fn run(planner: &Planner, s: (f64, f64), g: (f64, f64), r: f64) -> Result<Geodesic> {
    geodesic(
        planner,
        Point2::new(s.0, s.1),
        Point2::new(g.0, g.1),
        r,
        &GeodesicOptions::default(),
    )
}

/// Every chord of the path's polyline clears the obstacles at r − 2δ less the chords'
/// deviation from the arcs, and the polyline's length matches.
fn assert_clear(planner: &Planner, g: &Geodesic) {
    let dev = 1e-7;
    let poly = g.polyline(dev);
    let r = g.robot_radius - 2.0 * TOUCH_TOLERANCE - dev;
    for w in poly.windows(2) {
        assert!(
            planner.obstacles().segment_clear(w[0], w[1], r).unwrap(),
            "{w:?} collides: {:?}",
            planner.obstacles().segment_distance(w[0], w[1])
        );
    }
    // the drawn path (segments and arcs) is as long as reported, within the bound
    let mut drawn: f64 = g.arcs.iter().map(|a| a.radius * a.sweep.abs()).sum();
    for (i, w) in g.path.windows(2).enumerate() {
        if !g.arcs.iter().any(|a| a.from == i) {
            drawn += (w[1] - w[0]).norm();
        }
    }
    assert!(
        (drawn - g.length).abs() <= g.error_bound,
        "{drawn} vs {}",
        g.length
    );
    let chords: f64 = poly.windows(2).map(|w| (w[1] - w[0]).norm()).sum();
    assert!(
        chords <= g.length + 1e-9 && chords >= g.length - 1e-5,
        "{chords} vs {}",
        g.length
    );
}

#[test]
fn free_space_is_the_straight_line() {
    let planner = map(30, 20, 0.1, &[]);
    let g = run(&planner, (0.5, 0.5), (2.5, 1.5), 0.2).unwrap();
    assert_eq!(g.length, 2.0f64.hypot(1.0));
    assert_eq!(g.path, vec![Point2::new(0.5, 0.5), Point2::new(2.5, 1.5)]);
    assert!(g.arcs.is_empty());
    assert!(g.error_bound < 1e-8);
    let same = run(&planner, (0.5, 0.5), (0.5, 0.5), 0.2).unwrap();
    assert_eq!(same.length, 0.0);
}

/// Around one square: tangent, arc, the square's side, arc, tangent.
#[test]
fn one_square_in_closed_form() {
    // 4 m × 4 m, the square [1.8, 2.2]² blocked
    let planner = map(40, 40, 0.1, &[[18, 18, 22, 22]]);
    for (r, sy) in [(0.2, 2.0), (0.3, 2.0), (0.25, 1.9)] {
        let (s, goal) = ((0.5, sy), (3.5, 4.0 - sy));
        let g = run(&planner, s, goal, r).unwrap();
        // by symmetry over the top or below; the top for sy = 1.9 is longer, so take the
        // closed form of each way and the shorter
        let re = r - TOUCH_TOLERANCE;
        let way = |c1: Point2<f64>, c2: Point2<f64>, up: f64| {
            let (s, goal) = (Point2::new(s.0, s.1), Point2::new(goal.0, goal.1));
            let (d1, d2) = ((c1 - s).norm(), (goal - c2).norm());
            // heading along the tangent from the start, centre on the right going over the top
            let h1 = rotate((c1 - s) / d1, up * (re / d1).asin());
            let h2 = rotate((goal - c2) / d2, -up * (re / d2).asin());
            let turn = |a: Vector2<f64>, b: Vector2<f64>| a.perp(&b).atan2(a.dot(&b)).abs();
            let side = (c2 - c1).norm();
            (d1 * d1 - re * re).sqrt()
                + (d2 * d2 - re * re).sqrt()
                + side
                + re * (turn(h1, Vector2::x()) + turn(Vector2::x(), h2))
        };
        let top = way(Point2::new(1.8, 2.2), Point2::new(2.2, 2.2), 1.0);
        let bottom = way(Point2::new(1.8, 1.8), Point2::new(2.2, 1.8), -1.0);
        let expected = top.min(bottom);
        assert!(
            (g.length - expected).abs() < 1e-12,
            "r {r}: {} vs {expected}",
            g.length
        );
        assert_eq!(g.arcs.len(), 2);
        assert!(g.error_bound < 1e-8);
        assert_clear(&planner, &g);
    }
}

/// An L-shaped corridor: one arc around the inner corner.
#[test]
fn corridor_corner_in_closed_form() {
    // 3 m × 3 m free only in y < 1 and x > 2: blocked [0, 2) × [1, 3)
    let planner = map(30, 30, 0.1, &[[0, 10, 20, 30]]);
    let r: f64 = 0.2;
    let re = r - TOUCH_TOLERANCE;
    let (s, goal, c) = (
        Point2::new(0.5, 0.5),
        Point2::new(2.5, 2.5),
        Point2::new(2.0, 1.0),
    );
    let g = run(&planner, (s.x, s.y), (goal.x, goal.y), r).unwrap();
    let (d1, d2) = ((c - s).norm(), (goal - c).norm());
    // a left turn: the corner on the left of both tangents
    let h1 = rotate((c - s) / d1, -(re / d1).asin());
    let h2 = rotate((goal - c) / d2, (re / d2).asin());
    let alpha = h1.perp(&h2).atan2(h1.dot(&h2));
    let expected = (d1 * d1 - re * re).sqrt() + (d2 * d2 - re * re).sqrt() + re * alpha;
    assert!(
        (g.length - expected).abs() < 1e-12,
        "{} vs {expected}",
        g.length
    );
    assert_eq!(g.arcs.len(), 1);
    assert!((g.arcs[0].sweep - alpha).abs() < 1e-12);
    assert_eq!(g.arcs[0].centre, c);
    assert_clear(&planner, &g);
    // a straight corridor: the straight line
    let g = run(&planner, (0.3, 0.5), (1.9, 0.5), r).unwrap();
    assert_eq!(g.length, 1.9 - 0.3);
}

/// A wall with a gap of exactly 2r is passable (the disk touches both sides); 2r − ε is not.
#[test]
fn gap_of_exactly_the_robot_width() {
    // 4 m × 4 m, a wall x ∈ [2.0, 2.1] with a gap y ∈ [2.0, 2.4]
    let planner = map(40, 40, 0.1, &[[20, 0, 21, 20], [20, 24, 21, 40]]);
    let (s, goal) = (Point2::new(1.0, 1.0), Point2::new(3.0, 3.0));
    for r in [0.2, 0.2 + 0.5 * TOUCH_TOLERANCE] {
        let g = run(&planner, (s.x, s.y), (goal.x, goal.y), r).unwrap();
        let re = r - TOUCH_TOLERANCE;
        let (c1, c2) = (Point2::new(2.0, 2.0), Point2::new(2.1, 2.4));
        let (d1, d2) = ((c1 - s).norm(), (goal - c2).norm());
        // a right turn around the lower corner into the gap, a left turn out of it
        let h1 = rotate((c1 - s) / d1, (re / d1).asin());
        let h2 = rotate((goal - c2) / d2, (re / d2).asin());
        // the inner tangent crosses the centres' midpoint m, with c1 at distance r on its right
        let m = nalgebra::center(&c1, &c2);
        let dm = (m - c1).norm();
        let h = rotate((m - c1) / dm, -(re / dm).asin());
        let angle = |v: Vector2<f64>| v.y.atan2(v.x);
        let (a1, a2) = (angle(h1) - angle(h), angle(h2) - angle(h));
        let inner = 2.0 * (dm * dm - re * re).sqrt();
        let expected =
            (d1 * d1 - re * re).sqrt() + (d2 * d2 - re * re).sqrt() + inner + re * (a1 + a2);
        assert!(
            (g.length - expected).abs() < 1e-12,
            "{} vs {expected}",
            g.length
        );
        assert_eq!(g.arcs.len(), 2);
        assert_clear(&planner, &g);
    }
    for eps in [1e-7, 1e-4] {
        let e = run(&planner, (s.x, s.y), (goal.x, goal.y), 0.2 + eps).unwrap_err();
        assert!(matches!(e, Error::NoPath { .. }), "{e}");
    }
}

// ---------------------------------------------------------------------------------------------
// The oracle: polygonal robots that sandwich the disk
// ---------------------------------------------------------------------------------------------

/// The shortest path for a robot that is a regular `n`-gon instead of the disk (`n` a multiple
/// of 4, so it spans exactly r along both axes, as the disk does): **inscribed** in the disk
/// (vertices at radius r) its obstacles are smaller, so its geodesic is a lower bound of the
/// disk's; **circumscribed** (faces at distance r) an upper bound. Each is exact for its
/// polygons: the visibility graph of Lozano-Pérez & Wesley (1979) over the vertices of the
/// grown cells (cell ⊕ n-gon), brute force (every pair, every obstacle, separating axes),
/// Dijkstra. Shares no code with the tangent graph. `None` if the goal is unreachable.
fn polygon_oracle(
    blocked: &[[usize; 2]],
    size: [usize; 2],
    r: f64,
    n: usize,
    circumscribed: bool,
    s: Point2<f64>,
    g: Point2<f64>,
) -> Option<f64> {
    let tol = 1e-9;
    let (radius, phase) = if circumscribed {
        (
            r / (std::f64::consts::PI / n as f64).cos(),
            std::f64::consts::PI / n as f64,
        )
    } else {
        (r, 0.0)
    };
    // each grown cell as a convex polygon, counter-clockwise: the support point of the
    // n-gon's vertex k is the cell corner in that vertex's direction
    let polygons: Vec<Vec<Point2<f64>>> = blocked
        .iter()
        .map(|&[ix, iy]| {
            let (x0, y0) = (ix as f64, iy as f64);
            let mut poly = Vec::new();
            for k in 0..n {
                let a = phase + 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                let v = Vector2::new(a.cos(), a.sin()) * radius;
                // directions on an axis touch two corners: the cell's side between them
                let xs: &[f64] = if v.x.abs() < 1e-12 {
                    if v.y > 0.0 {
                        &[x0 + 1.0, x0]
                    } else {
                        &[x0, x0 + 1.0]
                    }
                } else if v.x > 0.0 {
                    &[x0 + 1.0]
                } else {
                    &[x0]
                };
                let ys: &[f64] = if v.y.abs() < 1e-12 {
                    if v.x > 0.0 {
                        &[y0, y0 + 1.0]
                    } else {
                        &[y0 + 1.0, y0]
                    }
                } else if v.y > 0.0 {
                    &[y0 + 1.0]
                } else {
                    &[y0]
                };
                for &x in xs {
                    for &y in ys {
                        poly.push(Point2::new(x, y) + v);
                    }
                }
            }
            poly
        })
        .collect();
    let (w, h) = (size[0] as f64, size[1] as f64);
    let in_map = |p: Point2<f64>| {
        p.x >= r - tol && p.y >= r - tol && p.x <= w - r + tol && p.y <= h - r + tol
    };
    let inside = |p: Point2<f64>, poly: &[Point2<f64>]| {
        (0..poly.len()).all(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            (b - a).perp(&(p - a)) > tol * (b - a).norm()
        })
    };
    // Cyrus–Beck: clip the segment to each edge's inner half-plane shrunk by tol; what
    // remains meets the polygon's interior (touching the border is allowed)
    let crosses = |a: Point2<f64>, b: Point2<f64>, poly: &[Point2<f64>]| {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for i in 0..poly.len() {
            let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
            let e = q - p;
            let outward = Vector2::new(e.y, -e.x) / e.norm();
            // inside: outward · (x − p) < −tol
            let (fa, fb) = (outward.dot(&(a - p)) + tol, outward.dot(&(b - p)) + tol);
            if fa >= 0.0 && fb >= 0.0 {
                return false;
            }
            if fa >= 0.0 {
                t0 = t0.max(fa / (fa - fb));
            } else if fb >= 0.0 {
                t1 = t1.min(fa / (fa - fb));
            }
            if t0 >= t1 {
                return false;
            }
        }
        true
    };
    let mut nodes = vec![s, g];
    for (i, poly) in polygons.iter().enumerate() {
        for &p in poly {
            let free = in_map(p)
                && polygons
                    .iter()
                    .enumerate()
                    .all(|(j, q)| j == i || !inside(p, q));
            if free {
                nodes.push(p);
            }
        }
    }
    let visible = |a: Point2<f64>, b: Point2<f64>| {
        in_map(a) && in_map(b) && polygons.iter().all(|poly| !crosses(a, b, poly))
    };
    // Dijkstra on the complete visibility graph, O(V²)
    let mut dist = vec![f64::INFINITY; nodes.len()];
    let mut done = vec![false; nodes.len()];
    dist[0] = 0.0;
    loop {
        let next = (0..nodes.len())
            .filter(|&i| !done[i] && dist[i].is_finite())
            .min_by(|&i, &j| dist[i].total_cmp(&dist[j]))?;
        if next == 1 {
            return Some(dist[1]);
        }
        done[next] = true;
        for j in 0..nodes.len() {
            if !done[j] {
                let d = dist[next] + (nodes[j] - nodes[next]).norm();
                if d < dist[j] && visible(nodes[next], nodes[j]) {
                    dist[j] = d;
                }
            }
        }
    }
}

/// On random small grids (1 m cells) the geodesic lies between the inscribed and the
/// circumscribed 16-gon's; it is unreachable only when the circumscribed one is.
#[test]
fn between_inscribed_and_circumscribed_polygons() {
    let mut next = uniform(0x9E37_79B9_7F4A_7C15);
    let n = 16;
    let (mut compared, mut unreachable, mut worst_gap) = (0, 0, 0.0f64);
    for case in 0..40 {
        let size = [5 + (next() * 4.0) as usize, 5 + (next() * 4.0) as usize];
        let density = 0.1 + 0.25 * next();
        let mut blocked = Vec::new();
        for iy in 0..size[1] {
            for ix in 0..size[0] {
                if next() < density {
                    blocked.push([ix, iy]);
                }
            }
        }
        let blocks: Vec<[usize; 4]> = blocked.iter().map(|&[x, y]| [x, y, x + 1, y + 1]).collect();
        let planner = map(size[0], size[1], 1.0, &blocks);
        let r = 0.2 + 0.35 * next();
        let mut pick = || loop {
            let p = Point2::new(next() * size[0] as f64, next() * size[1] as f64);
            if planner.obstacles().distance(p) >= r {
                return p;
            }
        };
        let Some((s, g)) = (0..100).map(|_| (pick(), pick())).next() else {
            continue;
        };
        let ours = geodesic(&planner, s, g, r, &GeodesicOptions::default());
        let lower = polygon_oracle(&blocked, size, r, n, false, s, g);
        let upper = polygon_oracle(&blocked, size, r, n, true, s, g);
        match (&ours, lower, upper) {
            (Ok(geo), Some(lo), up) => {
                assert!(
                    lo <= geo.length + 1e-8,
                    "case {case}: {} < inscribed {lo}",
                    geo.length
                );
                if let Some(up) = up {
                    assert!(
                        geo.length <= up + 1e-8,
                        "case {case}: {} > circumscribed {up}",
                        geo.length
                    );
                    worst_gap = worst_gap.max((up - lo) / r);
                }
                assert_clear(&planner, geo);
                compared += 1;
            }
            (Err(Error::NoPath { .. }), lo, None) => {
                unreachable += 1;
                let _ = lo;
            }
            (ours, lo, up) => {
                panic!("case {case}: ours {ours:?}, inscribed {lo:?}, circumscribed {up:?}")
            }
        }
    }
    eprintln!("{compared} compared, {unreachable} unreachable; widest sandwich {worst_gap:.4} r");
    assert!(compared >= 20, "{compared}");
}

// ---------------------------------------------------------------------------------------------
// Errors: every bad input is a typed error, none a panic
// ---------------------------------------------------------------------------------------------

/// The variant of a bad-input error and the parameter it names.
fn bad(e: Error) -> (&'static str, &'static str) {
    match e {
        Error::NonFinite { name, .. } => ("non-finite", name),
        Error::OutOfRange { name, .. } => ("out of range", name),
        e => panic!("unexpected {e}"),
    }
}

#[test]
fn bad_numbers_are_typed_errors() {
    let planner = map(30, 20, 0.1, &[[10, 0, 11, 15]]);
    let fails = |s, g, r| bad(run(&planner, s, g, r).unwrap_err());
    let (ok, other) = ((0.5, 0.5), (2.5, 0.5));
    for r in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(fails(ok, other, r), ("non-finite", "robot radius"));
    }
    for r in [0.0, -0.2, 1e-7, -f64::MIN_POSITIVE] {
        assert_eq!(fails(ok, other, r), ("out of range", "robot radius"));
    }
    assert_eq!(
        fails((f64::NAN, 0.5), other, 0.2),
        ("non-finite", "start x")
    );
    assert_eq!(
        fails((0.5, f64::INFINITY), other, 0.2),
        ("non-finite", "start y")
    );
    assert_eq!(fails(ok, (2.5, f64::NAN), 0.2), ("non-finite", "goal y"));
    let zero = GeodesicOptions::new().with_max_work(0);
    let e = geodesic(
        &planner,
        Point2::new(0.5, 0.5),
        Point2::new(2.5, 0.5),
        0.2,
        &zero,
    );
    assert_eq!(bad(e.unwrap_err()), ("out of range", "max work"));
}

/// The variant of an error and the end it is about, for compact assertions.
fn kind(e: Error) -> (&'static str, Option<End>) {
    match e {
        Error::OutsideMap { end, .. } => ("outside", Some(end)),
        Error::InCollision { end, .. } => ("collision", Some(end)),
        Error::NoPath { .. } => ("no path", None),
        e => panic!("unexpected {e}"),
    }
}

#[test]
fn ends_outside_in_collision_or_cut_off() {
    // 3 m × 2 m, a wall at x ∈ [1.0, 1.1] up to y = 1.5, a closed box around (2.5, 1.0)
    let boxed = [
        [10, 0, 11, 15],
        [20, 5, 30, 6],
        [20, 15, 30, 16],
        [20, 5, 21, 16],
    ];
    let planner = map(30, 20, 0.1, &boxed);
    let fails = |s, g, r| kind(run(&planner, s, g, r).unwrap_err());
    let (start, goal) = (Some(End::Start), Some(End::Goal));
    assert_eq!(fails((-0.1, 0.5), (0.5, 0.5), 0.2), ("outside", start));
    assert_eq!(fails((0.5, 0.5), (0.5, 2.01), 0.2), ("outside", goal));
    // the disk overlaps the wall, or leaves the map
    assert_eq!(fails((0.85, 0.5), (0.5, 0.5), 0.2), ("collision", start));
    assert_eq!(fails((0.5, 0.5), (0.1, 0.5), 0.2), ("collision", goal));
    // touching the wall is clear
    assert!(run(&planner, (0.8, 0.5), (0.5, 0.5), 0.2).is_ok());
    // the closed box
    assert_eq!(fails((0.5, 0.5), (2.55, 1.05), 0.2), ("no path", None));
    // a radius larger than the map: the start is in collision
    assert_eq!(fails((0.5, 0.5), (2.5, 0.5), 1e300), ("collision", start));
}

#[test]
fn degenerate_maps() {
    // every cell blocked: no position is clear
    let full = map(4, 4, 1.0, &[[0, 0, 4, 4]]);
    let e = run(&full, (1.5, 1.5), (2.5, 2.5), 0.2).unwrap_err();
    assert_eq!(kind(e), ("collision", Some(End::Start)));
    // one free cell: start equals goal, or a goal beyond the cell's reach
    let one = map(1, 1, 1.0, &[]);
    assert_eq!(run(&one, (0.5, 0.5), (0.5, 0.5), 0.5).unwrap().length, 0.0);
    let e = run(&one, (0.5, 0.5), (0.6, 0.5), 0.5).unwrap_err();
    assert!(
        matches!(e, Error::InCollision { end: End::Goal, .. }),
        "{e}"
    );
    // a checkerboard: each free cell is clear at its centre, but they meet only at pinch
    // points, where no convex corner has a free arc
    let cells: Vec<[usize; 4]> = (0..64)
        .filter(|i| (i % 8 + i / 8) % 2 == 0)
        .map(|i| [i % 8, i / 8, i % 8 + 1, i / 8 + 1])
        .collect();
    let board = map(8, 8, 1.0, &cells);
    let e = run(&board, (1.5, 0.5), (3.5, 0.5), 0.3).unwrap_err();
    assert_eq!(kind(e), ("no path", None));
}

#[test]
fn a_budget_stops_the_search() {
    // a comb of walls: the path winds through every gap
    let walls: Vec<[usize; 4]> = (0..10)
        .map(|i| {
            let x = 4 + 6 * i;
            if i % 2 == 0 {
                [x, 0, x + 1, 30]
            } else {
                [x, 10, x + 1, 40]
            }
        })
        .collect();
    let planner = map(64, 40, 0.1, &walls);
    let (s, g) = (Point2::new(0.2, 0.2), Point2::new(6.2, 3.8));
    let full = geodesic(&planner, s, g, 0.1, &GeodesicOptions::default()).unwrap();
    assert!(full.arcs.len() >= 10, "{:?}", full.arcs.len());
    assert_clear(&planner, &full);
    let small = GeodesicOptions::new().with_max_work(full.stats.work / 2);
    let e = geodesic(&planner, s, g, 0.1, &small).unwrap_err();
    assert!(
        matches!(
            e,
            Error::BudgetExceeded {
                task: "geodesic",
                ..
            }
        ),
        "{e}"
    );
    // exactly enough is enough
    let enough = GeodesicOptions::new().with_max_work(full.stats.work);
    assert_eq!(geodesic(&planner, s, g, 0.1, &enough).unwrap(), full);
}

/// The sandwich closes on the geodesic as the polygons approach the disk: the inscribed
/// n-gon's obstacles contain those of the disk of radius r cos(π/n), the circumscribed one's
/// lie inside those of radius r / cos(π/n), and a taut path's length grows with the radius at
/// the rate of its turning Θ, so the gap is about r (1/cos(π/n) − cos(π/n)) Θ ≈ r π² Θ / n².
#[test]
fn polygon_sandwich_converges_on_the_geodesic() {
    let grids: [&[[usize; 2]]; 3] = [
        &[[2, 1], [2, 2], [2, 3], [4, 3], [4, 4], [4, 5], [1, 5]],
        &[[1, 1], [3, 2], [2, 4], [5, 3], [4, 1]],
        &[[3, 0], [3, 1], [3, 2], [3, 4], [3, 5]],
    ];
    for (case, blocked) in grids.iter().enumerate() {
        let size = [7, 7];
        let blocks: Vec<[usize; 4]> = blocked.iter().map(|&[x, y]| [x, y, x + 1, y + 1]).collect();
        let planner = map(size[0], size[1], 1.0, &blocks);
        let (s, g, r) = (Point2::new(0.6, 0.6), Point2::new(6.3, 6.2), 0.35);
        let ours = geodesic(&planner, s, g, r, &GeodesicOptions::default()).unwrap();
        let mut last_gap = f64::INFINITY;
        for n in [8, 16, 32, 64] {
            let lower = polygon_oracle(blocked, size, r, n, false, s, g).unwrap();
            let upper = polygon_oracle(blocked, size, r, n, true, s, g).unwrap();
            let a = std::f64::consts::PI / n as f64;
            let predicted = r * (1.0 / a.cos() - a.cos()) * (ours.turning + 1.0);
            assert!(
                lower <= ours.length + 1e-9 && ours.length <= upper + 1e-9,
                "case {case} n {n}"
            );
            assert!(
                upper - lower <= predicted,
                "case {case} n {n}: {} > {predicted}",
                upper - lower
            );
            // about a quarter per doubling of n
            assert!(upper - lower <= 0.3 * last_gap + 1e-9, "case {case} n {n}");
            eprintln!(
                "case {case} n {n}: {lower:.6} ≤ {:.6} ≤ {upper:.6}, predicted gap {predicted:.2e}",
                ours.length
            );
            last_gap = upper - lower;
        }
        assert!(last_gap < 2e-3 * r, "case {case}: {last_gap}");
    }
}

/// A planner keeps each radius' tangent graph and the exact tests between its arcs: a warm
/// planner answers every query exactly as a fresh one does, its work and every counter
/// included, so a budget that stops the fresh one stops it too.
#[test]
fn a_warm_planner_answers_as_a_fresh_one() {
    let mut next = uniform(0x5eed_2026);
    let blocks: Vec<[usize; 4]> = (0..40)
        .map(|_| {
            let (x, y) = ((next() * 44.0) as usize, (next() * 30.0) as usize);
            [
                x,
                y,
                x + 1 + (next() * 3.0) as usize,
                y + 1 + (next() * 3.0) as usize,
            ]
        })
        .collect();
    let warm = map(48, 34, 0.1, &blocks);
    let (mut answered, mut deep) = (0, 0);
    for query in 0..30 {
        // two radii in turn, and a third now and then
        let r = [0.1, 0.14, 0.1, 0.14, 0.1, 0.07][query % 6];
        let mut free = || loop {
            let p = Point2::new(0.2 + next() * 4.4, 0.2 + next() * 3.0);
            if warm.obstacles().distance(p) >= r {
                return p;
            }
        };
        let (s, g) = (free(), free());
        let fresh = map(48, 34, 0.1, &blocks);
        let options = GeodesicOptions::default();
        let cold = geodesic(&fresh, s, g, r, &options);
        let hot = geodesic(&warm, s, g, r, &options);
        assert_eq!(hot, cold, "query {query}: {s} → {g}, r = {r}");
        let Ok(cold) = cold else { continue };
        answered += 1;
        deep += usize::from(cold.stats.exact_tests >= 48 * 34 / 64);
        if cold.stats.work > 1 {
            let short = GeodesicOptions::new().with_max_work(cold.stats.work - 1);
            assert!(matches!(
                geodesic(&warm, s, g, r, &short),
                Err(Error::BudgetExceeded { .. })
            ));
        }
    }
    // most queries found a path, and some used the deep cells kept by the planner
    assert!(
        answered >= 25 && deep >= 5,
        "{answered} answered, {deep} with deep cells"
    );
}
