//! `plan --png`, `--compare`, the speed profile in the JSON, and ROS maps on the command line.

use serde_json::Value;

mod common;
use common::{c2path, repo, scratch_path as scratch};

#[test]
fn plan_json_has_the_speed_profile() {
    let out = c2path(&["plan", "--method", "reproduce", "--json", "-"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let n = doc["samples"].as_array().unwrap().len();
    let p = &doc["profile"];
    let t = p["travel_time"].as_f64().unwrap();
    // At most 0.5 m/s: the time is at least length / v_max, plus braking and starting.
    let length = doc["length"].as_f64().unwrap();
    assert!(t > length / 0.5 + 0.5, "{t} for {length} m");
    for key in ["v", "t", "omega", "omega_left", "omega_right"] {
        assert_eq!(p[key].as_array().unwrap().len(), n, "{key}");
    }
    let v: Vec<f64> = p["v"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(v[0], 0.0);
    assert_eq!(v[n - 1], 0.0);
    assert!(v.iter().all(|&x| (0.0..=0.5).contains(&x)));
    for w in ["omega_left", "omega_right"] {
        assert!(
            p[w].as_array()
                .unwrap()
                .iter()
                .all(|x| x.as_f64().unwrap().abs() <= 12.0 * (1.0 + 1e-12))
        );
    }
    assert_eq!(p["options"]["max_speed"], 0.5);
    assert_eq!(p["t"][n - 1].as_f64().unwrap(), t);
    // The limits are flags.
    let out = c2path(&["plan", "--max-speed", "0.25", "--json", "-"]);
    let slow: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(slow["profile"]["travel_time"].as_f64().unwrap() > t);
    let out = c2path(&["plan", "--max-accel", "-1"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn png_single_and_compare() {
    let single = scratch("single.png");
    let out = c2path(&["plan", "--png", &single]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&single).unwrap().to_rgb8();
    assert_eq!(img.width(), 1200);
    // Not blank: walls (dark grey) and the |κ|-coloured path are drawn.
    let dark = img.pixels().filter(|p| p.0 == [64, 64, 64]).count();
    assert!(dark > 10_000, "{dark} wall pixels");
    let compare = scratch("compare.png");
    let out = c2path(&["plan", "--setting", "2", "--png", &compare, "--compare"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&compare).unwrap();
    assert_eq!(img.width(), 1400);
    // --compare needs --png; an unwritable file is a one-line error.
    assert_eq!(c2path(&["plan", "--compare"]).status.code(), Some(2));
    let out = c2path(&["plan", "--png", "/nonexistent/dir/x.png"]);
    assert_eq!(out.status.code(), Some(2));
    std::fs::remove_file(single).ok();
    std::fs::remove_file(compare).ok();
}

#[test]
fn ros_yaml_maps_plan_from_the_command_line() {
    let out = c2path(&[
        "plan",
        &repo("assets/ros/turtlebot3_world.yaml"),
        "--start",
        "-1.6,0.5,0",
        "--goal",
        "1.6,-0.6,0",
        "--robot-radius",
        "0.1",
        "--json",
        "-",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(doc["length"].as_f64().unwrap() > 3.2);
    assert!(doc["profile"]["travel_time"].as_f64().unwrap() > 0.0);
}
