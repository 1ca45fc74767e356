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
