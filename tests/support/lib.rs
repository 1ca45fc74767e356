//! Helpers shared by the integration tests and benchmarks: where the bundled data lives, and
//! the bundled maze with its settings.

use std::path::PathBuf;

use c2path::nalgebra::Point2;
use c2path::{OccupancyGrid, Pose, Scenario, Thresholds, load_image};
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
