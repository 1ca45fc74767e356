//! The ROS map_server loader on the real TurtleBot3 world map (`assets/ros/`), against facts
//! read off the PGM independently (a byte histogram and individual pixels).

use c2path::nalgebra::Point2;
use c2path::{Error, Occupancy, load_ros_map};
use c2path_suite::asset;

#[test]
fn turtlebot3_world_loads_with_map_server_semantics() {
    let g = load_ros_map(asset("ros/turtlebot3_world.yaml")).unwrap();
    assert_eq!((g.width(), g.height()), (384, 384));
    assert_eq!(g.resolution(), 0.05);
    assert_eq!(g.origin(), Point2::new(-10.0, -10.0));
    // The PGM holds exactly three grey levels: 254 (free) ×7939, 0 (occupied) ×795 and
    // 205 (unknown) ×138722.
    let count = |state| g.cells().iter().filter(|&&c| c == state).count();
    assert_eq!(count(Occupancy::Free), 7939);
    assert_eq!(count(Occupancy::Occupied), 795);
    assert_eq!(count(Occupancy::Unknown), 138_722);
    let at = |x: f64, y: f64| {
        let (ix, iy) = g.world_to_cell(Point2::new(x, y)).unwrap();
        g.get(ix, iy).unwrap()
    };
    // Free floor between the pillars and the outer wall.
    for (x, y) in [
        (0.5, 0.5),
        (-0.5, 0.025),
        (-2.0, 0.0),
        (-1.6, 0.5),
        (1.6, -0.6),
    ] {
        assert_eq!(at(x, y), Occupancy::Free, "({x}, {y})");
    }
    // The rim of the central pillar (pixels 197 and 203 of row 200) and the outer wall
    // (pixel 247).
    for (x, y) in [(-0.125, 0.025), (0.175, 0.025), (2.375, 0.025)] {
        assert_eq!(at(x, y), Occupancy::Occupied, "({x}, {y})");
    }
    // Inside a pillar and outside the arena: never seen by the scanner.
    for (x, y) in [(0.025, 0.025), (3.0, 3.0), (-9.9, -9.9)] {
        assert_eq!(at(x, y), Occupancy::Unknown, "({x}, {y})");
    }
}

#[test]
fn loader_errors_name_the_file() {
    let dir = std::env::temp_dir().join(format!("c2path-rosmap-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A map_server YAML in `dir` whose image is missing, with the given origin.
    let yaml_with_origin = |name: &str, origin: &str| {
        let path = dir.join(name);
        let text = format!(
            "image: nowhere.pgm\nresolution: 0.05\norigin: {origin}\nnegate: 0\n\
             occupied_thresh: 0.65\nfree_thresh: 0.196\n"
        );
        std::fs::write(&path, text).unwrap();
        path
    };
    let yaml = yaml_with_origin("missing_image.yaml", "[0, 0, 0]");
    match load_ros_map(&yaml) {
        Err(Error::BadMap { reason }) => assert!(reason.contains("nowhere.pgm"), "{reason}"),
        other => panic!("{other:?}"),
    }
    let rotated = yaml_with_origin("rotated.yaml", "[0, 0, 1.57]");
    match load_ros_map(&rotated) {
        Err(Error::BadMap { reason }) => {
            assert!(
                reason.contains("rotated.yaml") && reason.contains("yaw"),
                "{reason}"
            )
        }
        other => panic!("{other:?}"),
    }
    std::fs::remove_dir_all(&dir).ok();
}
