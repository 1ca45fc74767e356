//! Issue 16, item 2: a reader that goes away. Every command is run with stdout, then stderr,
//! connected to a pipe whose read end is closed (`c2path … | head` after `head` exited): the
//! command must stop quietly — exit 0 and nothing on the other stream when stdout is gone
//! (the ripgrep convention, documented in the CLI's module docs), its normal output and exit
//! code when stderr is gone — never the panic "failed printing to stdout" (exit 101).

mod common;
use common::{Closed, c2path_closed, pgm, repo, scratch, scratch_dir};

/// Asserts that `args` with a closed stdout exits 0 with an empty stderr.
fn quiet_without_stdout(args: &[&str]) {
    let (status, stderr) = c2path_closed(args, Closed::Stdout);
    assert_eq!(status.code(), Some(0), "{args:?}: {stderr}");
    assert_eq!(stderr, "", "{args:?}");
}

/// Asserts that `args` with a closed stderr exits `code` and writes `stdout_lines` lines
/// (the summary, or the JSON) to stdout; returns stdout.
fn normal_without_stderr(args: &[&str], code: i32, stdout_lines: usize) -> String {
    let (status, stdout) = c2path_closed(args, Closed::Stderr);
    assert_eq!(status.code(), Some(code), "{args:?}: {stdout}");
    assert_eq!(stdout.lines().count(), stdout_lines, "{args:?}: {stdout}");
    stdout
}

fn small_map() -> String {
    scratch(
        "pipes.pgm",
        &pgm(&[
            "..........",
            "..........",
            "....##....",
            "..........",
            "..........",
        ]),
    )
}

#[test]
fn plan_with_a_closed_stdout_or_stderr() {
    let map = small_map();
    let query = [
        "--resolution",
        "0.1",
        "--robot-radius",
        "0.1",
        "--start",
        "0.15,0.15,0",
        "--goal",
        "0.85,0.35,0",
    ];
    let plain: Vec<&str> = ["plan", map.as_str()].into_iter().chain(query).collect();
    let mut json = plain.clone();
    json.extend(["--json", "-"]);
    // The summary (stdout), the JSON (stdout, summary on stderr), the bundled maze.
    for args in [
        plain.as_slice(),
        json.as_slice(),
        &["plan"],
        &["plan", "--json", "-"],
    ] {
        quiet_without_stdout(args);
    }
    assert!(normal_without_stderr(&plain, 0, 1).contains("method safe, length"));
    let doc = normal_without_stderr(&json, 0, 1);
    let doc: serde_json::Value = serde_json::from_str(&doc).unwrap();
    assert_eq!(doc["method"], "safe");
    // The error line (exit 2, 3) lost with stderr; the exit code kept.
    normal_without_stderr(&["plan", "/nonexistent/map.png", "--start", "1,1,0"], 2, 0);
    let blocked: Vec<&str> = plain
        .iter()
        .map(|&a| if a == "0.85,0.35,0" { "0.45,0.25,0" } else { a }) // inside the block
        .collect();
    normal_without_stderr(&blocked, 3, 0);
}

#[test]
fn usage_help_and_version_with_a_closed_stream() {
    normal_without_stderr(&["plan", "--no-such-option"], 2, 0);
    normal_without_stderr(&[], 2, 0);
    quiet_without_stdout(&["--help"]);
    quiet_without_stdout(&["plan", "--help"]);
    quiet_without_stdout(&["--version"]);
}

#[test]
fn bench_scen_with_a_closed_stdout_or_stderr() {
    let (map, scen) = (
        repo("tests/data/movingai/arena.map"),
        repo("tests/data/movingai/arena.map.scen"),
    );
    let plain = ["bench-scen", map.as_str(), scen.as_str()];
    let json = ["bench-scen", map.as_str(), scen.as_str(), "--json", "-"];
    quiet_without_stdout(&plain);
    quiet_without_stdout(&json);
    // The table: a header, one row per bucket of the file, the solved line.
    let buckets = std::fs::read_to_string(&scen)
        .unwrap()
        .lines()
        .skip(1)
        .filter_map(|l| l.split('\t').next())
        .collect::<std::collections::BTreeSet<_>>()
        .len();
    let table = normal_without_stderr(&plain, 0, buckets + 2);
    assert!(table.contains("solved"), "{table}");
    let doc = normal_without_stderr(&json, 0, 1);
    assert!(serde_json::from_str::<serde_json::Value>(&doc).unwrap()["results"].is_array());
}

#[test]
fn geodesic_with_a_closed_stdout_or_stderr() {
    let map = small_map();
    let plain = [
        "geodesic",
        map.as_str(),
        "--resolution",
        "0.1",
        "--robot-radius",
        "0.1",
        "--start",
        "0.15,0.15",
        "--goal",
        "0.85,0.35",
    ];
    let mut json = plain.to_vec();
    json.extend(["--json", "-"]);
    quiet_without_stdout(&plain);
    quiet_without_stdout(&json);
    assert!(normal_without_stderr(&plain, 0, 1).contains("geodesic"));
    let doc = normal_without_stderr(&json, 0, 1);
    assert!(serde_json::from_str::<serde_json::Value>(&doc).unwrap()["length"].is_number());
}

#[test]
fn paper_with_a_closed_stdout_or_stderr() {
    let dir = scratch_dir().join("paper-pipes");
    let dir = dir.to_str().unwrap();
    quiet_without_stdout(&["paper", "--out", dir, "--json", "-"]);
    let doc = normal_without_stderr(&["paper", "--out", dir, "--json", "-"], 0, 1);
    assert!(serde_json::from_str::<serde_json::Value>(&doc).unwrap()["settings"].is_array());
}
