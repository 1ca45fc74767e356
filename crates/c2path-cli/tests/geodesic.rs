//! The `c2path geodesic` contract: the summary line, the JSON fields, exit codes.

mod common;
use common::{c2path, pgm, repo, scratch};

use std::process::Output;

use serde_json::Value;

/// Runs `c2path geodesic MAP --start START --goal GOAL EXTRA…`.
fn geodesic(map: &str, start: &str, goal: &str, extra: &[&str]) -> Output {
    let mut args = vec!["geodesic", map, "--start", start, "--goal", goal];
    args.extend_from_slice(extra);
    c2path(&args)
}

/// The JSON of a successful run with `--json -`.
fn json_of(out: Output) -> Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // the summary goes to stderr when the JSON goes to stdout
    let summary = String::from_utf8_lossy(&out.stderr);
    assert_eq!(summary.lines().count(), 1, "{summary}");
    assert!(
        summary.contains("geodesic") && summary.contains(" ms"),
        "{summary}"
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn bundled_maze_json_contract() {
    let maze = repo("assets/maze.png");
    // the paper's setting 1
    let j = json_of(geodesic(&maze, "0.55,7.925", "9.5,0.575", &["--json", "-"]));
    let length = j["length"].as_f64().unwrap();
    let straight = (9.5f64 - 0.55).hypot(0.575 - 7.925);
    assert!(length > straight && length < 3.0 * straight, "{length}");
    assert!(j["error_bound"].as_f64().unwrap() < 1e-6);
    assert_eq!(j["robot_radius"].as_f64(), Some(0.2));
    let path = j["path"].as_array().unwrap();
    assert_eq!(path[0], serde_json::json!([0.55, 7.925]));
    assert_eq!(path.last().unwrap(), &serde_json::json!([9.5, 0.575]));
    let arcs = j["arcs"].as_array().unwrap();
    assert!(!arcs.is_empty());
    for a in arcs {
        assert!(a["from"].as_u64().unwrap() < path.len() as u64 - 1);
        assert!(a["sweep"].as_f64().unwrap() != 0.0);
        assert!(a["centre"].as_array().unwrap().len() == 2);
    }
    assert!(j["turning"].as_f64().unwrap() > 0.0);
    assert!(j["stats"]["nodes"].as_u64().unwrap() > 10);
    assert!(j["stats"]["expanded"].as_u64().unwrap() > 0);
    assert!(j["time_ms"].as_f64().unwrap() >= 0.0);
    assert!(j["prepare_ms"].as_f64().unwrap() >= 0.0);
    assert_eq!(j["start"], serde_json::json!([0.55, 7.925]));
    // the geodesic is below the planner's certified path on the same query
    let plan = c2path(&["plan", "--json", "-"]);
    let plan: Value = serde_json::from_slice(&plan.stdout).unwrap();
    assert!(plan["length"].as_f64().unwrap() >= length);
}

#[test]
fn free_map_gives_the_straight_line_and_a_summary_on_stdout() {
    let map = scratch("geodesic-free.pgm", &pgm(&["..........", ".........."]));
    let file = scratch("geodesic-free.json", b"");
    let extra = ["--robot-radius", "0.05", "--json", &file];
    let out = geodesic(&map, "0.1,0.05", "0.4,0.05", &extra);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary = String::from_utf8_lossy(&out.stdout);
    assert!(
        summary.starts_with(&format!("{map}: geodesic 0.3000 m")),
        "{summary}"
    );
    let j: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    assert_eq!(j["length"].as_f64(), Some(0.4 - 0.1));
    assert_eq!(j["arcs"].as_array().map(Vec::len), Some(0));
}

#[test]
fn exit_codes() {
    // a wall splits the map: the right half is unreachable
    let map = scratch(
        "geodesic-split.pgm",
        &pgm(&["....#.....", "....#.....", "....#....."]),
    );
    let run = |start: &str, goal: &str, extra: &[&str]| {
        let out = geodesic(&map, start, goal, extra);
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.starts_with("error: "), "{err}");
        (out.status.code(), err)
    };
    let r = ["--robot-radius", "0.05"];
    let (code, err) = run("0.1,0.075", "0.4,0.075", &r);
    assert_eq!(code, Some(3), "{err}");
    assert!(err.contains("no path"), "{err}");
    let (code, err) = run("0.19,0.075", "0.1,0.075", &r);
    assert_eq!(code, Some(3), "{err}");
    assert!(err.contains("collision"), "{err}");
    let (code, err) = run("-1,0.075", "0.1,0.075", &r);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("outside the map"), "{err}");
    let (code, err) = run("0.1,0.075", "0.1,0.075", &["--robot-radius", "0"]);
    assert_eq!(code, Some(2), "{err}");
    let (code, err) = run("0.1,0.075", "0.1", &r);
    assert_eq!(code, Some(2), "{err}");
    let (code, err) = run("nan,0.075", "0.1,0.075", &r);
    assert_eq!(code, Some(2), "{err}");
    let (code, err) = run(
        "0.05,0.075",
        "0.1,0.075",
        &["--robot-radius", "0.05", "--max-work", "1"],
    );
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("budget"), "{err}");
}
