//! One loader for every map file the crate reads, chosen by the file's extension: what the
//! CLI's `MAP` argument and the Python package's `load_map` accept.

use std::path::Path;

use nalgebra::Point2;

use super::grid::{OccupancyGrid, Thresholds};
use super::image::load_image;
use super::movingai::load_movingai_map;
use crate::error::Result;

/// Metres per pixel of an image map when the caller gives none: 5 cm, the usual resolution of
/// ROS map_server maps (and of the bundled maze).
pub const DEFAULT_RESOLUTION: f64 = 0.05;

/// Loads a map file by its extension (case-insensitive): `.map` is a MovingAI map
/// ([`load_movingai_map`]: 1 m cells, origin 0), `.yaml` / `.yml` a ROS map_server map
/// (`load_ros_map`: its own resolution and origin), anything else a PNG / PGM image
/// ([`load_image`] with `resolution` (m/px), the image's bottom-left corner at `origin`, and
/// map_server's default thresholds). `resolution` and `origin` are read for images only.
///
/// # Errors
/// As the loader chosen; a `.yaml` map without the `ros` feature is [`Error::BadMap`](crate::Error::BadMap).
pub fn load_map(
    path: impl AsRef<Path>,
    resolution: f64,
    origin: Point2<f64>,
) -> Result<OccupancyGrid> {
    let path = path.as_ref();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("map") => load_movingai_map(path),
        Some("yaml" | "yml") => ros_map(path),
        _ => load_image(path, resolution, origin, Thresholds::default()),
    }
}

#[cfg(feature = "ros")]
fn ros_map(path: &Path) -> Result<OccupancyGrid> {
    super::ros::load_ros_map(path)
}

#[cfg(not(feature = "ros"))]
fn ros_map(path: &Path) -> Result<OccupancyGrid> {
    Err(crate::Error::BadMap {
        reason: format!(
            "{}: ROS maps need c2path's `ros` feature",
            super::file::shown(path)
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn asset(name: &str) -> std::path::PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../assets")
            .join(name)
    }

    /// Each extension reaches its loader: the maze image at the resolution given, the ROS map
    /// at its YAML's, a MovingAI map at 1 m; a missing file names itself.
    #[test]
    fn the_extension_picks_the_loader() {
        let maze = load_map(asset("maze.png"), 0.1, Point2::new(1.0, 2.0)).unwrap();
        assert_eq!(
            (maze.resolution(), maze.origin()),
            (0.1, Point2::new(1.0, 2.0))
        );
        let direct = load_image(
            asset("maze.png"),
            0.1,
            Point2::new(1.0, 2.0),
            Thresholds::default(),
        );
        assert_eq!(maze, direct.unwrap());
        let ros = load_map(asset("ros/turtlebot3_world.yaml"), 1.0, Point2::origin()).unwrap();
        assert_eq!((ros.width(), ros.resolution()), (384, 0.05));
        assert_eq!(ros.origin(), Point2::new(-10.0, -10.0));
        let movingai =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/data/movingai/arena.map");
        let m = load_map(&movingai, 0.05, Point2::origin()).unwrap();
        assert_eq!(m, load_movingai_map(&movingai).unwrap());
        let e = load_map(asset("missing.PNG"), 0.05, Point2::origin()).unwrap_err();
        assert_eq!(e.kind(), "bad-map");
        assert!(e.to_string().contains("missing.PNG"), "{e}");
    }
}
