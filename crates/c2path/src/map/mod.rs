//! Stage 1, the map: the occupancy grid and the loaders of map files (images, MovingAI, ROS).

mod file;
mod grid;
mod image;
mod islands;
mod load;
mod movingai;
#[cfg(feature = "ros")]
mod ros;

pub use file::MAX_FILE_BYTES;
pub use grid::{MAX_MAP_CELLS, Occupancy, OccupancyGrid, Thresholds};
pub use image::{MAX_IMAGE_SIDE, decode_image, load_image};
pub(crate) use islands::Islands;
pub use load::{DEFAULT_RESOLUTION, load_map};
pub use movingai::{
    Scenario, load_movingai_map, load_scenarios, movingai_cell, parse_movingai_map, parse_scenarios,
};
#[cfg(feature = "ros")]
pub use ros::{
    MAX_YAML_BYTES, MapMode, RosMapYaml, YAW_TOLERANCE, decode_ros_image, load_ros_map,
    parse_ros_yaml,
};
