//! The CLI contract: JSON field names, exit codes and one-line errors.

use std::process::Output;

mod common;
use common::{c2path, pgm, repo, scratch};

use serde_json::Value;

fn stderr_line(out: &Output) -> String {
    let text = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(text.lines().count(), 1, "stderr must be one line: {text:?}");
    assert!(text.starts_with("error: "), "{text:?}");
    text
}

fn pt(v: &Value) -> (f64, f64) {
    (v[0].as_f64().unwrap(), v[1].as_f64().unwrap())
}

#[test]
fn bundled_maze_json_contract() {
    let out = c2path(&["plan", "--json", "-"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    // the default method: safe, certified collision-free on the bundled maze
    assert_eq!(j["method"], "safe");
    assert_eq!(j["clearance"]["robot_radius"].as_f64(), Some(0.2));
    assert_eq!(j["clearance"]["certified"], true);
    assert_eq!(j["clearance"]["collision_free"], true);
    assert!(j["clearance"]["min_distance"].as_f64().unwrap() >= 0.2);
    assert_eq!(
        j["clearance"]["violations"].as_array().map(Vec::len),
        Some(0)
    );
    assert!(j["safe"]["rounds"].is_u64());
    assert_eq!(j["spacing"].as_f64(), Some(0.8));
    // The safe method's taut front end searches one cell per map pixel (0.05 m): a window of
    // ⌈2r/c⌉ = 8 cells.
    assert_eq!(j["search"]["cell_size"].as_f64(), Some(0.05));
    assert_eq!(j["search"]["window"].as_u64(), Some(8));
    assert_eq!(j["safe"]["front_end"], "taut");
    assert!(j["search"]["expanded"].as_u64().unwrap() > 10);
    let (wp, an, segs) = (
        j["waypoints"].as_array().unwrap(),
        j["anchors"].as_array().unwrap(),
        j["segments"].as_array().unwrap(),
    );
    // setting 1 of assets/maze.json: (0.55, 7.925, 0°) → (9.5, 0.575, −90°)
    assert_eq!(pt(&wp[0]), (0.55, 7.925));
    assert_eq!(pt(wp.last().unwrap()), (9.5, 0.575));
    assert_eq!(pt(&an[0]), (0.55, 7.925));
    assert_eq!(pt(an.last().unwrap()), (9.5, 0.575));
    assert_eq!(segs.len(), an.len() - 1);
    for (i, s) in segs.iter().enumerate() {
        assert_eq!(s.as_array().unwrap().len(), 4);
        assert_eq!(pt(&s[0]), pt(&an[i]));
        assert_eq!(pt(&s[3]), pt(&an[i + 1]));
    }
    // start heading 0°: first control point level with the start, ahead of it
    let (p0, p1) = (pt(&segs[0][0]), pt(&segs[0][1]));
    assert!((p1.1 - p0.1).abs() < 1e-12 && p1.0 > p0.0);
    // goal heading −90°: last inner control point straight above the goal
    let last = segs.last().unwrap();
    let (p2, p3) = (pt(&last[2]), pt(&last[3]));
    assert!((p2.0 - p3.0).abs() < 1e-12 && p2.1 > p3.1);
    let length = j["length"].as_f64().unwrap();
    assert!(length > 9.0 && length < 40.0, "{length}");
    let samples = j["samples"].as_array().unwrap();
    assert_eq!(samples[0][0].as_f64(), Some(0.0));
    assert!((samples.last().unwrap()[0].as_f64().unwrap() - length).abs() < 1e-9);
    assert_eq!(samples[0].as_array().unwrap().len(), 5);
    let kmax = j["max_abs_curvature"].as_f64().unwrap();
    let sampled = samples
        .iter()
        .map(|s| s[4].as_f64().unwrap().abs())
        .fold(0.0, f64::max);
    assert!(kmax >= sampled && kmax > 0.0);
    // the summary goes to stderr when JSON goes to stdout
    assert!(String::from_utf8_lossy(&out.stderr).contains("length"));
}

#[test]
fn clearance_is_reported_for_every_method() {
    for method in ["raw", "regression", "reproduce", "safe"] {
        let out = c2path(&["plan", "--method", method, "--json", "-"]);
        assert!(out.status.success(), "{method}");
        let j: Value = serde_json::from_slice(&out.stdout).unwrap();
        let c = &j["clearance"];
        let violations = c["violations"].as_array().unwrap();
        assert_eq!(
            c["collision_free"].as_bool(),
            Some(violations.is_empty()),
            "{method}"
        );
        for v in violations {
            let (a, b) = (v["s_from"].as_f64().unwrap(), v["s_to"].as_f64().unwrap());
            assert!(a <= b && v["min_distance"].as_f64().unwrap() < 0.2);
        }
        // the paper's reproduce curve cuts into the maze's walls (issue 3); safe does not
        assert_eq!(c["certified"].as_bool(), Some(method == "safe"), "{method}");
        assert_eq!(j["safe"].is_null(), method != "safe");
    }
}

#[test]
fn json_file_and_summary_on_stdout() {
    let file = std::env::temp_dir().join(format!("c2path-cli-{}-out.json", std::process::id()));
    let f = file.display().to_string();
    let out = c2path(&["plan", "--setting", "2", "--method", "raw", "--json", &f]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains("method raw"));
    let j: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    assert_eq!(j["method"], "raw");
    // raw fits the waypoints themselves
    assert_eq!(j["anchors"], j["waypoints"]);
}

#[test]
fn blocked_start_exits_3() {
    // The start lies in a wall band 0.3 m thick, farther than 2 cells from free space.
    let map = scratch(
        "blocked.pgm",
        &pgm(&[
            "##########",
            "##########",
            "##########",
            "..........",
            "..........",
        ]),
    );
    let out = plan_tiny(&map, "0.5,0.45,0", "0.9,0.1,0");
    assert_eq!(out.status.code(), Some(3));
    assert!(stderr_line(&out).contains("start"));
}

/// `c2path plan MAP` on a map of 0.1 m pixels for a robot of radius 0.05 m.
fn plan_tiny(map: &str, start: &str, goal: &str) -> Output {
    c2path(&[
        "plan",
        map,
        "--resolution",
        "0.1",
        "--robot-radius",
        "0.05",
        "--start",
        start,
        "--goal",
        goal,
    ])
}

#[test]
fn unreachable_goal_exits_3() {
    let map = scratch(
        "split.pgm",
        &pgm(&[
            "....#....",
            "....#....",
            "....#....",
            "....#....",
            "....#....",
        ]),
    );
    let out = plan_tiny(&map, "0.15,0.25,0", "0.75,0.25,0");
    assert_eq!(out.status.code(), Some(3));
    assert!(stderr_line(&out).contains("no path"));
}

#[test]
fn corrupt_and_missing_files_exit_2() {
    let bad = scratch("corrupt.png", b"\x89PNG\r\n\x1a\n\0\0\0\rIHDR garbage");
    for map in [bad.as_str(), "/nonexistent/map.png"] {
        let out = c2path(&["plan", map, "--start", "1,1,0", "--goal", "2,2,0"]);
        assert_eq!(out.status.code(), Some(2), "{map}");
        assert!(stderr_line(&out).contains("bad map file"));
    }
    let bad_map = scratch("bad.map", b"type octile\nheight 2\nwidth 2\nmap\n..\n.\n");
    let out = c2path(&[
        "plan",
        &bad_map,
        "--start",
        "0.5,0.5,0",
        "--goal",
        "1.5,1.5,0",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("line 6"));
}

#[test]
fn bad_usage_exits_2_with_one_line() {
    for args in [
        &["plan", "--robot-radius", "-1"][..],
        &["plan", "--robot-radius", "NaN"],
        &["plan", "--start", "1,2"],
        &["plan", "--start", "1,inf,0"],
        &["plan", "--method", "bogus"],
        &["plan", "--setting", "7"],
        &["plan", "--spacing", "0"],
        &["plan", "--start", "-5,1,0"],
        &["frobnicate"],
    ] {
        let out = c2path(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        stderr_line(&out);
    }
    let map = repo("assets/maze.png");
    let out = c2path(&["plan", &map]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr_line(&out).contains("--start"));
}

#[test]
fn bench_scen_summary_line() {
    let out = c2path(&[
        "bench-scen",
        &repo("tests/data/movingai/arena.map"),
        &repo("tests/data/movingai/arena.map.scen"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let last = text.lines().last().unwrap();
    let words: Vec<&str> = last.split(' ').collect();
    assert_eq!(
        words[..4],
        ["solved", "130/130", "optimal", "130/130"],
        "{last}"
    );
    assert_eq!(words[4], "mean");
    assert!(words[5].parse::<f64>().unwrap() > 0.0);
    assert_eq!(words[6], "us/query");
    assert_eq!(words.len(), 7);
}

#[test]
fn bench_scen_table_json_and_jps() {
    let (map, scen) = (
        repo("tests/data/movingai/arena.map"),
        repo("tests/data/movingai/arena.map.scen"),
    );
    // The per-bucket table precedes the summary line.
    let out = c2path(&["bench-scen", &map, &scen, "--algorithm", "jps"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = text.lines().collect();
    let header = "bucket queries optimal mean length mean expanded mean us";
    assert!(lines[0].split_whitespace().eq(header.split(' ')));
    let last = lines.last().unwrap();
    assert!(last.starts_with("solved 130/130 optimal 130/130"), "{last}");
    // --json -: the document on stdout, the table and summary on stderr.
    let jps = ["bench-scen", &map, &scen, "--algorithm", "jps"];
    let out = c2path(&[&jps[..], &["--json", "-"]].concat());
    assert!(out.status.success());
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(doc["algorithm"], "jps");
    assert_eq!(doc["optimal"], 130);
    let buckets = doc["buckets"].as_array().unwrap();
    let queries: u64 = buckets.iter().map(|b| b["queries"].as_u64().unwrap()).sum();
    assert_eq!(queries, 130);
    assert_eq!(doc["results"].as_array().unwrap().len(), 130);
    assert!(String::from_utf8_lossy(&out.stderr).contains("solved 130/130"));
    let bad = c2path(&["bench-scen", &map, &scen, "--algorithm", "dijkstra"]);
    assert_eq!(bad.status.code(), Some(2));
}
