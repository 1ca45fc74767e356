//! `c2path geodesic`: the length of the shortest collision-free path (the lower bound that
//! planners are reported against), for benchmark scripts.

use std::path::PathBuf;
use std::time::Instant;

use c2path::nalgebra::Point2;
use c2path::{GeodesicOptions, PlanOptions, Planner};
use serde_json::json;

use crate::{Failure, fail, parse_xy, write_outputs};

/// Arguments of `c2path geodesic`.
#[derive(clap::Args, Debug)]
pub struct GeodesicArgs {
    /// Map: a .png / .pgm image, a MovingAI .map file or a ROS map_server .yaml.
    map: PathBuf,
    /// Start position X,Y (metres).
    #[arg(long, value_parser = parse_xy, allow_hyphen_values = true)]
    start: Point2<f64>,
    /// Goal position X,Y (metres).
    #[arg(long, value_parser = parse_xy, allow_hyphen_values = true)]
    goal: Point2<f64>,
    /// Robot radius r (m).
    #[arg(long, default_value_t = PlanOptions::default().robot_radius(), allow_hyphen_values = true)]
    robot_radius: f64,
    /// Metres per pixel of an image map.
    #[arg(long, default_value_t = c2path::DEFAULT_RESOLUTION, allow_hyphen_values = true)]
    resolution: f64,
    /// World position X,Y of the image's bottom-left corner (m).
    #[arg(long, value_parser = parse_xy, allow_hyphen_values = true)]
    origin: Option<Point2<f64>>,
    /// Work budget (units of about 10 ns); past it the command fails instead of answering.
    #[arg(long, default_value_t = c2path::DEFAULT_MAX_WORK)]
    max_work: usize,
    /// Write the result as JSON to FILE, or to stdout with `-`.
    #[arg(long, value_name = "FILE|-")]
    json: Option<String>,
}

/// Runs `c2path geodesic`: one summary line, and the JSON of the [`c2path::Geodesic`] with
/// the map, the query, the query's time (`time_ms`) and the time to prepare the map's
/// obstacles (`prepare_ms`, once per map in a library caller).
pub fn run(args: &GeodesicArgs) -> Result<(), Failure> {
    let origin = args.origin.unwrap_or_else(Point2::origin);
    let grid = c2path::load_map(&args.map, args.resolution, origin)?;
    let options = GeodesicOptions::new().with_max_work(args.max_work);
    let t0 = Instant::now();
    let planner = Planner::new(grid);
    let prepare_ms = t0.elapsed().as_secs_f64() * 1e3;
    let t1 = Instant::now();
    let g = c2path::geodesic(&planner, args.start, args.goal, args.robot_radius, &options)?;
    let ms = t1.elapsed().as_secs_f64() * 1e3;
    let name = args.map.display().to_string();
    let summary = format!(
        "{name}: geodesic {:.4} m (error bound {:.1e} m; straight line {:.4} m), {} arcs, {} corners → {} nodes, {} expanded, {} visibility tests, {ms:.2} ms (+ {prepare_ms:.2} ms to prepare the map)",
        g.length,
        g.error_bound,
        (args.goal - args.start).norm(),
        g.arcs.len(),
        g.stats.corners,
        g.stats.nodes,
        g.stats.expanded,
        g.stats.visibility_tests,
    );
    let mut doc = serde_json::to_value(&g).map_err(|e| fail(e.to_string()))?;
    doc["map"] = json!(name);
    doc["start"] = json!([args.start.x, args.start.y]);
    doc["goal"] = json!([args.goal.x, args.goal.y]);
    doc["time_ms"] = json!(ms);
    doc["prepare_ms"] = json!(prepare_ms);
    write_outputs(args.json.as_deref(), &doc, &summary)
}
