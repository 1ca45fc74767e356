//! Issue 16, item 3: a FIFO (or another file that is not a regular one) given as a map, as
//! the image of a ROS YAML map, or as a scenario file. Opening a FIFO for reading blocks
//! until a writer comes, forever on the command line; the loaders refuse anything but a
//! regular file (after following symlinks) before opening it: exit 2 with one line naming
//! the file. Every run has a deadline (the harness kills a hung child and fails).
#![cfg(unix)]

use std::time::Duration;

mod common;
use common::{c2path_within, pgm, repo, scratch, scratch_path};

/// A FIFO in the scratch folder (made with `mkfifo`), never opened by the test.
fn fifo(name: &str) -> String {
    let path = scratch_path(name);
    let _ = std::fs::remove_file(&path);
    let made = std::process::Command::new("mkfifo")
        .arg(&path)
        .status()
        .expect("mkfifo");
    assert!(made.success());
    path
}

/// Runs `args` (10 s deadline) and asserts exit 2 with one error line saying that `what`
/// is not a regular file.
fn refused(args: &[&str], what: &str, kind: &str) {
    let out = c2path_within(args, Duration::from_secs(10));
    let text = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {text}");
    assert_eq!(text.lines().count(), 1, "{text}");
    assert!(
        text.starts_with("error: bad map file: ")
            && text.contains(what)
            && text.contains(&format!("not a regular file (it is {kind})")),
        "{text}"
    );
}

const POSE: [&str; 4] = ["--start", "1,1,0", "--goal", "2,1,0"];

/// `c2path plan MAP` with a valid query is refused: [`refused`].
fn plan_refused(map: &str, what: &str, kind: &str) {
    let mut args = vec!["plan", map];
    args.extend(POSE);
    refused(&args, what, kind);
}

#[test]
fn fifo_maps_are_refused_before_opening() {
    for name in ["m.png", "m.pgm", "m.map", "m.yaml"] {
        let map = fifo(&format!("fifo-{name}"));
        plan_refused(map.as_str(), &map, "a FIFO");
        refused(
            &["geodesic", &map, "--start", "1,1", "--goal", "2,1"],
            &map,
            "a FIFO",
        );
    }
    // Through a symlink: the target decides.
    let target = fifo("fifo-target.png");
    let link = scratch_path("link-to-fifo.png");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(&target, &link).unwrap();
    plan_refused(link.as_str(), &link, "a FIFO");
    // A character device (reading never ends) and a directory.
    plan_refused("/dev/zero", "/dev/zero", "a device");
    let dir = std::env::temp_dir().display().to_string();
    plan_refused(dir.as_str(), &dir, "a directory");
}

#[test]
fn a_fifo_as_the_image_of_a_ros_yaml_map_is_refused() {
    let image = fifo("fifo-image.pgm");
    let yaml = scratch(
        "fifo-image.yaml",
        format!(
            "image: {image}\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
        )
        .as_bytes(),
    );
    plan_refused(yaml.as_str(), &image, "a FIFO");
}

#[test]
fn a_fifo_as_the_scenario_file_is_refused() {
    let scen = fifo("fifo.map.scen");
    let map = repo("tests/data/movingai/arena.map");
    refused(&["bench-scen", &map, &scen], &scen, "a FIFO");
    // The map of bench-scen too.
    let map = fifo("fifo-bench.map");
    let scen = repo("tests/data/movingai/arena.map.scen");
    refused(&["bench-scen", &map, &scen], &map, "a FIFO");
    // A regular file still loads (the check is not in the way).
    let ok = scratch("regular.pgm", &pgm(&["....", "....", "...."]));
    let out = c2path_within(
        &[
            "plan",
            &ok,
            "--resolution",
            "1",
            "--robot-radius",
            "0.3",
            "--start",
            "0.5,0.5,0",
            "--goal",
            "3.5,2.5,0",
        ],
        Duration::from_secs(30),
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
