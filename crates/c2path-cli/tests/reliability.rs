//! Issue #7 through the CLI: every bad input class exits 2 with exactly one `error: …` line on
//! stderr (3 for a blocked start / goal or no path), never a panic, a hang or a crash.

use std::time::{Duration, Instant};

mod common;
use common::{c2path, pgm, repo, scratch};

/// Asserts exit `code` and one `error: …` line on stderr (no panic text), and returns it.
fn fails(args: &[&str], code: i32) -> String {
    let out = c2path(args);
    let text = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(code), "{args:?}: {text}");
    assert_eq!(
        text.lines().count(),
        1,
        "{args:?}: stderr must be one line: {text:?}"
    );
    assert!(text.starts_with("error: "), "{args:?}: {text:?}");
    assert!(!text.contains("panicked"), "{args:?}: {text:?}");
    assert!(out.stdout.is_empty(), "{args:?}: nothing on stdout");
    text
}

#[test]
fn non_finite_numbers_in_every_option_exit_2() {
    for bad in ["NaN", "inf", "-inf", "1e999"] {
        let pose = format!("1,{bad},0");
        let heading = format!("1,1,{bad}");
        let xy = format!("{bad},0");
        for args in [
            vec!["plan", "--start", pose.as_str()],
            vec!["plan", "--goal", pose.as_str()],
            vec!["plan", "--start", heading.as_str()],
            vec!["plan", "--goal", heading.as_str()],
            vec!["plan", "--robot-radius", bad],
            vec!["plan", "--cell-size", bad],
            vec!["plan", "--spacing", bad],
            vec!["plan", "--sample-step", bad],
            vec![
                "plan",
                "--resolution",
                bad,
                &repo("assets/maze.png"),
                "--start",
                "1,1,0",
                "--goal",
                "2,2,0",
            ],
            vec![
                "plan",
                "--origin",
                xy.as_str(),
                &repo("assets/maze.png"),
                "--start",
                "1,1,0",
                "--goal",
                "2,2,0",
            ],
        ] {
            fails(&args, 2);
        }
    }
}

#[test]
fn non_positive_and_absurd_sizes_exit_2() {
    for (flag, values) in [
        ("--robot-radius", &["0", "-0.2", "1e-9"][..]),
        ("--cell-size", &["0", "-1", "1e-6"]),
        ("--spacing", &["0", "-1", "1e-9"]),
        ("--sample-step", &["0", "-0.01", "1e-9"]),
    ] {
        for v in values {
            let t0 = Instant::now();
            let line = fails(&["plan", flag, v], 2);
            assert!(t0.elapsed() < Duration::from_secs(10), "{flag} {v}: {line}");
        }
    }
    // A robot larger than the map: the start is in collision with the border (3), and the
    // message shows the radius as 1e300, not as 301 digits.
    let line = fails(&["plan", "--robot-radius", "1e300"], 3);
    assert!(
        line.contains("radius 1e300 m") && line.len() < 200,
        "{line}"
    );
    let map = repo("assets/maze.png");
    for res in ["0", "-0.05", "1e300"] {
        fails(
            &[
                "plan",
                &map,
                "--resolution",
                res,
                "--start",
                "1,1,0",
                "--goal",
                "2,2,0",
            ],
            2,
        );
    }
}

#[test]
fn speed_profile_limits_outside_their_range_exit_2() {
    // Positive, but so small or large that a speed rounds to 0 or a square to ∞ (the travel
    // time was ∞, printed `inf` and written as JSON `null`): each is named, with its range.
    for (flag, name, v) in [
        ("--max-wheel-speed", "max wheel speed", "5e-324"),
        ("--wheel-radius", "wheel radius", "1e-7"),
        ("--wheel-separation", "wheel separation", "1e308"),
        ("--max-speed", "max speed", "2e6"),
        ("--max-accel", "max acceleration", "1e7"),
        ("--max-lateral-accel", "max lateral acceleration", "5e-324"),
        ("--max-angular-accel", "max angular acceleration", "1e-9"),
    ] {
        let line = fails(&["plan", flag, v], 2);
        assert!(
            line.contains(name) && line.contains("must be between 1e-6 and 1e6"),
            "{flag} {v}: {line}"
        );
    }
}

#[test]
fn start_equal_to_goal_exits_2() {
    let line = fails(
        &["plan", "--start", "0.55,7.925,0", "--goal", "0.55,7.925,90"],
        2,
    );
    assert!(line.contains("same position"), "{line}");
}

#[test]
fn bad_map_files_exit_2() {
    let pose = ["--start", "0.5,0.5,0", "--goal", "1.5,1.5,0"];
    let mut bomb =
        b"\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\x01\x86\xa0\0\x01\x86\xa0\x08\0\0\0\0".to_vec();
    bomb.extend(b"\x9a\x38\x6a\x4f\0\0\0\0IEND\xaeB`\x82"); // CRCs need not be right
    let files = [
        scratch("empty.png", b""),
        scratch("empty.pgm", b""),
        scratch("empty.map", b""),
        scratch("truncated.pgm", b"P5\n4 4\n255\n\xff\xff"),
        scratch("corrupt.pgm", b"P5\nfour four\n255\n"),
        scratch("truncated.png", b"\x89PNG\r\n\x1a\n\0\0\0\x0dIHDR\0\0"),
        scratch("bomb.png", &bomb),
        scratch("bomb.pgm", b"P5\n100000 100000\n255\n"),
        scratch("text.png", b"not an image at all"),
        scratch("header.map", b"type grid\nheight 1\nwidth 1\nmap\n.\n"),
        scratch(
            "ragged.map",
            b"type octile\nheight 2\nwidth 3\nmap\n...\n..\n",
        ),
        scratch("chars.map", b"type octile\nheight 1\nwidth 3\nmap\n.x.\n"),
        scratch(
            "huge.map",
            b"type octile\nheight 100000\nwidth 100000\nmap\n",
        ),
        scratch("binary.map", b"\xff\xfe\x00"),
        "/nonexistent/dir/map.png".to_owned(),
        std::env::temp_dir().display().to_string(), // a directory
    ];
    for f in &files {
        let t0 = Instant::now();
        let mut args = vec!["plan", f.as_str()];
        args.extend(pose);
        let line = fails(&args, 2);
        assert!(line.contains("map"), "{f}: {line}");
        assert!(t0.elapsed() < Duration::from_secs(5), "{f}");
    }
}

#[test]
fn maps_without_room_exit_2_or_3() {
    let pose = ["--robot-radius", "0.05", "--resolution", "0.1"];
    // No free cell: the start is blocked (3).
    let walls = scratch("walls.pgm", &pgm(&["####", "####", "####"]));
    let mut args = vec![
        "plan",
        walls.as_str(),
        "--start",
        "0.1,0.1,0",
        "--goal",
        "0.3,0.2,0",
    ];
    args.extend(pose);
    assert!(fails(&args, 3).contains("in collision"));
    // 1×1 free map: either a plan or a clean error.
    let one = scratch("one.pgm", &pgm(&["."]));
    let out = c2path(&[
        "plan",
        &one,
        "--resolution",
        "1",
        "--robot-radius",
        "0.1",
        "--start",
        "0.25,0.25,0",
        "--goal",
        "0.75,0.75,0",
    ]);
    if !out.status.success() {
        let text = String::from_utf8_lossy(&out.stderr);
        assert_eq!(text.lines().count(), 1, "{text}");
        assert!(matches!(out.status.code(), Some(2 | 3)));
    }
    // A robot larger than the map: its disk at the start leaves the map (3).
    let small = scratch("small.pgm", &pgm(&["...."]));
    let line = fails(
        &[
            "plan",
            &small,
            "--resolution",
            "0.1",
            "--robot-radius",
            "1",
            "--start",
            "0.05,0.05,0",
            "--goal",
            "0.35,0.05,0",
        ],
        3,
    );
    assert!(line.contains("in collision"), "{line}");
}

#[test]
fn poses_outside_blocked_and_unreachable() {
    // Outside the bundled maze (10 m × 8.5 m): bad input, 2.
    for args in [
        &["plan", "--start", "-0.1,1,0"][..],
        &["plan", "--goal", "100,1,0"],
        &["plan", "--goal", "1,-1e300,0"],
    ] {
        assert!(fails(args, 2).contains("outside the map"));
    }
    // A start in a wall band (3), a goal across a wall (3).
    let split = scratch(
        "split.pgm",
        &pgm(&["....#....", "....#....", "....#....", "....#...."]),
    );
    let base = ["--resolution", "0.1", "--robot-radius", "0.05"];
    let mut args = vec![
        "plan",
        split.as_str(),
        "--start",
        "0.15,0.25,0",
        "--goal",
        "0.75,0.25,0",
    ];
    args.extend(base);
    assert!(fails(&args, 3).contains("no path"));
}

#[test]
fn bad_scenario_files_exit_2() {
    let map = repo("tests/data/movingai/arena.map");
    for (name, text) in [
        ("v2.scen", "version 2\n"),
        ("empty.scen", ""),
        ("cols.scen", "version 1\n0\tarena.map\t49\t49\t1\t1\t2\n"),
        (
            "nan.scen",
            "version 1\n0\tarena.map\t49\t49\t1\t1\t2\t2\tNaN\n",
        ),
        (
            "outside.scen",
            "version 1\n0\tarena.map\t49\t49\t1\t1\t99\t2\t1\n",
        ),
        (
            "size.scen",
            "version 1\n0\tarena.map\t10\t10\t1\t1\t2\t2\t1\n",
        ),
    ] {
        let scen = scratch(name, text.as_bytes());
        if name == "empty.scen" || name == "v2.scen" {
            assert!(fails(&["bench-scen", &map, &scen], 2).contains("version"));
        } else {
            fails(&["bench-scen", &map, &scen], 2);
        }
    }
    fails(&["bench-scen", &map, "/nonexistent.scen"], 2);
    fails(
        &[
            "bench-scen",
            "/nonexistent.map",
            &repo("tests/data/movingai/arena.map.scen"),
        ],
        2,
    );
}

#[test]
fn bad_output_path_exits_2() {
    let line = fails(&["plan", "--json", "/nonexistent/dir/out.json"], 2);
    assert!(line.contains("out.json"), "{line}");
}

#[test]
fn bad_ros_yaml_maps_exit_2() {
    let pose = ["--start", "0.5,0.5,0", "--goal", "1.5,1.5,0"];
    let full = "image: m.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n\
                occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    let cases = [
        (
            "missing.yaml",
            full.replace("resolution: 0.05\n", ""),
            "resolution",
        ),
        ("negative.yaml", full.replace("0.05", "-0.05"), "resolution"),
        (
            "noimage.yaml",
            full.replace("m.pgm", "no-such.pgm"),
            "no-such.pgm",
        ),
        ("yaw.yaml", full.replace("[0, 0, 0]", "[0, 0, 1.57]"), "yaw"),
        (
            "mode.yaml",
            format!("{full}mode: \"\\e[2J\"\n"),
            "unknown mode",
        ),
        ("empty.yaml", String::new(), "map"),
    ];
    for (name, text, word) in cases {
        let yaml = scratch(name, text.as_bytes());
        let mut args = vec!["plan", yaml.as_str()];
        args.extend(pose);
        let line = fails(&args, 2);
        assert!(line.contains(word), "{name}: {line}");
        assert!(!line.contains('\u{1b}'), "{name}: {line:?}");
    }
}
