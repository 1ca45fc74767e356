//! Helpers shared by the integration tests and benchmarks: where the bundled data lives, and
//! the bundled maze with its settings.

use std::path::PathBuf;

use c2path::nalgebra::Point2;
use c2path::{CubicBezier, OccupancyGrid, Pose, Scenario, Thresholds, load_image};
use serde_json::Value;

/// The workspace root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A file under `tests/data/`.
pub fn data(name: &str) -> PathBuf {
    root().join("tests").join("data").join(name)
}

/// A file under `assets/`.
pub fn asset(name: &str) -> PathBuf {
    root().join("assets").join(name)
}

/// The bundled maze (`assets/maze.png`, 200 × 170 pixels of 5 cm) and the paper's Table I
/// settings 1 and 2 (`assets/maze.json`) as (start, goal) poses.
///
/// # Panics
/// If the shipped assets are missing or malformed (a broken checkout).
pub fn maze() -> (OccupancyGrid, Vec<(Pose, Pose)>) {
    let settings: Value =
        serde_json::from_str(&std::fs::read_to_string(asset("maze.json")).unwrap()).unwrap();
    let res = settings["resolution"].as_f64().unwrap();
    let grid = load_image(
        asset("maze.png"),
        res,
        Point2::origin(),
        Thresholds::default(),
    )
    .unwrap();
    let pose = |v: &Value| {
        let f = |i: usize| v[i].as_f64().unwrap();
        Pose::new(f(0), f(1), f(2).to_radians())
    };
    let poses = settings["settings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| (pose(&s["start"]), pose(&s["goal"])))
        .collect();
    (grid, poses)
}

/// Asserts that `cost` is scenario `s`'s optimal length (to 1e-4 relative) on `map`.
///
/// # Panics
/// If it is not.
pub fn assert_optimal(map: &str, s: &Scenario, cost: f64) {
    let tol = 1e-4 * s.optimal_length.max(1.0);
    assert!(
        (cost - s.optimal_length).abs() <= tol,
        "{map} {s:?}: got {cost}"
    );
}

/// The sampled max |κ| of `seg` that `Spline::max_abs_curvature(accuracy)` computed before
/// issue 14 (now exact): |κ| at 33 equal steps of u, every sampled local maximum refined by
/// golden-section search until its two probes agree to `accuracy` (relative). Kept as the
/// peer of `benches/arclength.rs` and the witness of `tests/curvature.rs`; it runs low when
/// the probes straddle a sharp peak.
pub fn sampled_max_abs_curvature(seg: &CubicBezier, accuracy: f64) -> f64 {
    const SAMPLES: usize = 32;
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let k = |u: f64| seg.curvature(u).abs();
    let vals: Vec<f64> = (0..=SAMPLES)
        .map(|i| k(i as f64 / SAMPLES as f64))
        .collect();
    let mut best = 0.0_f64;
    for i in 0..=SAMPLES {
        let left = if i > 0 {
            vals[i - 1]
        } else {
            f64::NEG_INFINITY
        };
        let right = if i < SAMPLES {
            vals[i + 1]
        } else {
            f64::NEG_INFINITY
        };
        if vals[i] < left || vals[i] < right {
            continue;
        }
        let mut a = i.saturating_sub(1) as f64 / SAMPLES as f64;
        let mut b = (i + 1).min(SAMPLES) as f64 / SAMPLES as f64;
        let mut c = b - (b - a) * INV_PHI;
        let mut d = a + (b - a) * INV_PHI;
        let (mut fc, mut fd) = (k(c), k(d));
        for _ in 0..200 {
            if !fc.is_finite() || !fd.is_finite() {
                return f64::INFINITY;
            }
            if (fc - fd).abs() <= accuracy * 0.25 * fc.max(fd) || (b - a) < 1e-14 {
                break;
            }
            if fc > fd {
                b = d;
                d = c;
                fd = fc;
                c = b - (b - a) * INV_PHI;
                fc = k(c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + (b - a) * INV_PHI;
                fd = k(d);
            }
        }
        best = best.max(vals[i]).max(fc.max(fd).max(k(a)).max(k(b)));
    }
    best
}

/// Issue 16's class of queries where the safe method reported "bad anchors": a big robot
/// (r = 0.7 m) on a coarse map (0.2 m per pixel, 48 × 36 pixels: walls on the border, up to
/// 5 random blocks, and a wall across with a door as wide as the robot or 0.2 m more) with
/// a fine cell size (0.1 m), start and goal on either side of the wall within r/4 of a wall
/// (their disks clear the obstacles by at least r and less than 1.25 r), random headings.
///
/// Returns the map, the options (method safe, the given front end) and the poses, or `None`
/// when no such pose was found in a few hundred tries (a map with no room near its walls).
/// The same seed gives the same query.
pub fn near_wall_query(seed: u64) -> Option<(c2path::Planner, Pose, Pose)> {
    const W: usize = 48;
    const H: usize = 36;
    const RES: f64 = 0.2;
    let r = NEAR_WALL_RADIUS;
    let mut rng = fastrand::Rng::with_seed(seed);
    let mut blocked = vec![false; W * H];
    for ix in 0..W {
        blocked[ix] = true;
        blocked[(H - 1) * W + ix] = true;
    }
    for iy in 0..H {
        blocked[iy * W] = true;
        blocked[iy * W + W - 1] = true;
    }
    for _ in 0..rng.usize(0..=5) {
        let (w, h) = (rng.usize(1..=8), rng.usize(1..=8));
        let (x0, y0) = (rng.usize(0..W - w), rng.usize(0..H - h));
        for iy in y0..y0 + h {
            for ix in x0..x0 + w {
                blocked[iy * W + ix] = true;
            }
        }
    }
    // A wall across the map with a door 7 or 8 px (1.4 or 1.6 m) wide: as wide as the robot
    // or 0.2 m more, so that the lattices with a margin find no way through and the safe
    // method falls back to the plain lattice, its waypoints pushed from the walls.
    let (x0, thick) = (rng.usize(16..W - 16), rng.usize(1..=3));
    let door = rng.usize(7..=8);
    let y0 = rng.usize(1..H - 1 - door);
    for iy in 1..H - 1 {
        if !(y0..y0 + door).contains(&iy) {
            for ix in x0..x0 + thick {
                blocked[iy * W + ix] = true;
            }
        }
    }
    let grid = OccupancyGrid::from_blocked(W, H, RES, Point2::origin(), blocked).ok()?;
    let planner = c2path::Planner::new(grid);
    let mut pose = || {
        for _ in 0..400 {
            let p = Point2::new(rng.f64() * W as f64 * RES, rng.f64() * H as f64 * RES);
            let d = planner.obstacles().distance(p);
            if (r..1.25 * r).contains(&d) {
                let heading = (rng.f64() * 2.0 - 1.0) * std::f64::consts::PI;
                return Some(Pose::new(p.x, p.y, heading));
            }
        }
        None
    };
    let (start, goal) = (pose()?, pose()?);
    // The ends on either side of the wall.
    let side = |p: &Pose| p.position.x < x0 as f64 * RES;
    if side(&start) == side(&goal) {
        return None;
    }
    Some((planner, start, goal))
}

/// The robot radius of [`near_wall_query`] (m).
pub const NEAR_WALL_RADIUS: f64 = 0.7;

/// The cell size of [`near_wall_query`] (m): half a map pixel.
pub const NEAR_WALL_CELL: f64 = 0.1;

/// Issue 16's long path: a `size` × `size` px serpentine maze of 5 cm pixels, a wall on
/// every 4th row (corridors 3 px = 15 cm wide) with a 6 px gap alternately at the right and
/// at the left end, and a query from the bottom-left corner to the top-left one for a robot
/// of radius [`SERPENTINE_RADIUS`]: the path runs the length of every corridor. At
/// `size = 1024` that is 254 corridors of 51 m, a path of about 13 km (515 637 lattice
/// waypoints at the default cell size c = r).
///
/// # Panics
/// If `size` is below 16 or the map exceeds `MAX_MAP_CELLS`.
pub fn serpentine(size: usize) -> (OccupancyGrid, Pose, Pose) {
    assert!(size >= 16, "a serpentine needs at least 16 px");
    let (w, h) = (size, size);
    let mut blocked = vec![false; w * h];
    for (k, iy) in (4..h - 4).step_by(4).enumerate() {
        for ix in 0..w {
            let gap = if k % 2 == 0 { ix >= w - 6 } else { ix < 6 };
            blocked[iy * w + ix] = !gap;
        }
    }
    let grid = OccupancyGrid::from_blocked(w, h, SERPENTINE_RESOLUTION, Point2::origin(), blocked)
        .expect("a serpentine within the map limits");
    let top = (h - 2) as f64 * SERPENTINE_RESOLUTION;
    (grid, Pose::new(0.1, 0.1, 0.0), Pose::new(0.1, top, 0.0))
}

/// The pixel size of [`serpentine`] (m).
pub const SERPENTINE_RESOLUTION: f64 = 0.05;

/// The robot radius of [`serpentine`] (m): half a corridor's width.
pub const SERPENTINE_RADIUS: f64 = 0.025;
